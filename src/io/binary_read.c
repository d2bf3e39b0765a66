/* Reader of the binary .amx format (docs/format.md).
 *
 * The same functions walk the file twice:
 * 1. plan (building false): checks the structure - every count against the
 *    bytes left, kinds, types, flags, strings, name order - and adds up the
 *    size of every object and of the scratch space, allocating nothing;
 * 2. build: after the one allocation, decodes each track's arrays straight
 *    into its place in the block and the other objects' descriptions into
 *    scratch space, validates them with the create functions' validators and
 *    builds every object in place with their build_at functions.
 *
 * The block: [objects, each aligned to max_align_t: tracks, animations,
 * templates, the set, skeletons, the asset last] [persistent scratch: the
 * set's and the asset's arrays of objects and skeleton names] [transient
 * scratch: the description of the object being read]. Scratch is dead once
 * loaded; everything is freed at once by amx_asset_free.
 *
 * This file reads the objects around the tracks and drives the passes;
 * binary_read_track.c reads tracks, binary_read_util.c holds the primitives. */
#include <stdalign.h>
#include <string.h>

#include "animix/amx_format.h"
#include "io/asset_internal.h"
#include "io/binary_internal.h"
#include "io/binary_reader.h"
#include "skeleton/skeleton_internal.h"
#include "track/track_internal.h"

/* ---- animations ---- */

/* The tracks of an animation: names and tracks into the scratch arrays. */
static amx_result read_animation_tracks(amx__bin_loader *ld, uint32_t index, amx__bin_string_ref anim_name,
                                        uint32_t count, const char **names, amx_track **tracks, size_t *string_bytes)
{
    amx__bin_string_ref prev = {NULL, 0};
    bool ok = true;
    for (uint32_t i = 0; i < count; i++) {
        amx__bin_string_ref name = {NULL, 0};
        amx__bin_at_track(ld, i, (amx__bin_string_ref){NULL, 0});
        AMX__TRY(amx__bin_string(ld, &name, "track name"));
        amx__bin_at_track(ld, i, name);
        if (i > 0)
            AMX__TRY(amx__bin_check_order(ld, prev, name, "tracks"));
        amx_track *track = NULL;
        AMX__TRY(amx__bin_read_track(ld, &track));
        const char *stashed = amx__bin_stash(ld, name, &ok);
        if (!ok || !amx__bin_add_string(string_bytes, name))
            return amx__bin_fail(ld, AMX_ERR_LIMIT, "names too large");
        if (ld->building) {
            names[i] = stashed;
            tracks[i] = track;
        }
        prev = name;
    }
    amx__bin_at(ld, "animation", index, anim_name);
    return AMX_OK;
}

static amx_result read_animation(amx__bin_loader *ld, uint32_t index, amx_animation **out)
{
    amx_animation_desc d;
    amx__bin_string_ref name = {NULL, 0};
    uint8_t flags = 0;
    bool ok = true;
    memset(&d, 0, sizeof d);
    ld->transient_used = 0;
    amx__bin_at(ld, "animation", index, (amx__bin_string_ref){NULL, 0});
    AMX__TRY(amx__bin_string(ld, &name, "animation name"));
    amx__bin_at(ld, "animation", index, name);
    AMX__TRY(amx__bin_u8(ld, &flags, "animation flags"));
    if (flags & ~(unsigned)AMX__ANIMATION_FLAGS_ALL)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "unknown animation flags 0x%02x", (unsigned)flags);
    d.has_min_end_time = (flags & AMX__ANIMATION_FLAG_MIN_END) != 0;
    if (d.has_min_end_time)
        AMX__TRY(amx__bin_f32(ld, &d.min_end_time, "minimum end time"));
    AMX__TRY(amx__bin_u32(ld, &d.track_count, "track count"));
    if (d.track_count > AMX_ANIMATION_MAX_TRACKS)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "%u tracks (limit %u)", d.track_count, AMX_ANIMATION_MAX_TRACKS);
    AMX__TRY(amx__bin_fits(ld, d.track_count, 8, "tracks"));

    const char **names =
        (const char **)amx__bin_take_transient(ld, d.track_count, sizeof(char *), alignof(char *), &ok);
    amx_track **tracks =
        (amx_track **)amx__bin_take_transient(ld, d.track_count, sizeof(amx_track *), alignof(void *), &ok);
    d.name = amx__bin_stash(ld, name, &ok);
    size_t strings = 0;
    if (!ok || !amx__bin_add_string(&strings, name))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "animation too large");
    AMX__TRY(read_animation_tracks(ld, index, name, d.track_count, names, tracks, &strings));
    ld->set.tracks += d.track_count;

    amx__entries_layout l;
    unsigned char *mem = NULL;
    if (!amx__animation_layout_compute(d.track_count, strings, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "animation too large");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));
    if (!ld->building)
        return AMX_OK;
    d.track_names = names;
    d.tracks = tracks;
    amx_error inner = {AMX_OK, ""};
    AMX__TRY(amx__bin_rethrow(ld, amx__animation_validate(&d, &inner), &inner));
    return amx__bin_rethrow(ld, amx__animation_build_at(mem, &d, &l, NULL, out, &inner), &inner);
}

/* ---- weight templates ---- */

static amx_result read_template_entries(amx__bin_loader *ld, amx_weight_template_desc *d, const char **names,
                                        float *weights, size_t *string_bytes)
{
    amx__bin_string_ref prev = {NULL, 0};
    bool ok = true;
    for (uint32_t i = 0; i < d->count; i++) {
        amx__bin_string_ref channel = {NULL, 0};
        float w = 0.0f;
        AMX__TRY(amx__bin_string(ld, &channel, "channel name"));
        if (i > 0)
            AMX__TRY(amx__bin_check_order(ld, prev, channel, "template entries"));
        AMX__TRY(amx__bin_f32(ld, &w, "weight"));
        const char *stashed = amx__bin_stash(ld, channel, &ok);
        if (!ok || !amx__bin_add_string(string_bytes, channel))
            return amx__bin_fail(ld, AMX_ERR_LIMIT, "names too large");
        if (ld->building) {
            names[i] = stashed;
            weights[i] = w;
        }
        prev = channel;
    }
    return AMX_OK;
}

static amx_result read_template(amx__bin_loader *ld, uint32_t index, amx_weight_template **out)
{
    amx_weight_template_desc d;
    amx__bin_string_ref name = {NULL, 0};
    bool ok = true;
    memset(&d, 0, sizeof d);
    ld->transient_used = 0;
    amx__bin_at(ld, "template", index, (amx__bin_string_ref){NULL, 0});
    AMX__TRY(amx__bin_string(ld, &name, "template name"));
    amx__bin_at(ld, "template", index, name);
    AMX__TRY(amx__bin_u32(ld, &d.count, "entry count"));
    AMX__TRY(amx__bin_fits(ld, d.count, 8, "template entries"));
    const char **names = (const char **)amx__bin_take_transient(ld, d.count, sizeof(char *), alignof(char *), &ok);
    float *weights = (float *)amx__bin_take_transient(ld, d.count, sizeof(float), alignof(float), &ok);
    d.name = amx__bin_stash(ld, name, &ok);
    size_t strings = 0;
    if (!ok || !amx__bin_add_string(&strings, name))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "template too large");
    AMX__TRY(read_template_entries(ld, &d, names, weights, &strings));
    ld->set.template_entries += d.count;

    amx__entries_layout l;
    unsigned char *mem = NULL;
    if (!amx__weight_template_layout_compute(d.count, strings, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "template too large");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));
    if (!ld->building)
        return AMX_OK;
    d.channel_names = names;
    d.weights = weights;
    amx_error inner = {AMX_OK, ""};
    AMX__TRY(amx__bin_rethrow(ld, amx__weight_template_validate(&d, &inner), &inner));
    return amx__bin_rethrow(ld, amx__weight_template_build_at(mem, &d, &l, NULL, out, &inner), &inner);
}

/* ---- the animation set ---- */

static amx_result read_set(amx__bin_loader *ld, amx_animation_set **out)
{
    amx__set_counts c = ld->set;
    amx__set_layout l;
    unsigned char *mem = NULL;
    size_t scratch_size;
    bool ok = true;
    amx__bin_at(ld, "animation set", AMX__BIN_NO_INDEX, (amx__bin_string_ref){NULL, 0});
    c.animations = ld->plan.animations;
    c.templates = ld->plan.templates;
    c.channels = ld->plan.channels;
    if (c.channels > c.tracks) /* bounds the set's size before anything is allocated */
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "%u channels for %zu tracks", c.channels, c.tracks);
    ld->transient_used = 0;
    if (!amx__animation_set_scratch_size(&c, &scratch_size))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "animation set too large");
    void *scratch = amx__bin_take_transient(ld, scratch_size, 1, alignof(max_align_t), &ok);
    if (!ok || !amx__animation_set_layout_compute(&c, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "animation set too large");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));
    if (!ld->building)
        return AMX_OK;
    amx_animation_set_desc d = {ld->animations, c.animations, ld->templates, c.templates};
    amx_error inner = {AMX_OK, ""};
    uint32_t channels = 0;
    AMX__TRY(amx__bin_rethrow(ld, amx__animation_set_validate(&d, &inner), &inner));
    AMX__TRY(amx__bin_rethrow(ld, amx__animation_set_plan(&d, &c, scratch, &channels, &inner), &inner));
    if (channels != c.channels)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "the header says %u channels, the animations have %u",
                             c.channels, channels);
    return amx__bin_rethrow(ld, amx__animation_set_build_at(mem, &d, &c, &l, scratch, NULL, out, &inner), &inner);
}

/* ---- skeletons ---- */

static amx_result read_bone(amx__bin_loader *ld, amx_bone_desc *b, amx_mat34 *inverse_bind, amx__bin_string_ref *name)
{
    uint8_t flags = 0;
    memset(b, 0, sizeof *b);
    AMX__TRY(amx__bin_string(ld, name, "bone name"));
    if (!amx__cur_i32(&ld->cur, &b->parent) || !amx__cur_words(&ld->cur, &b->pos, 3) ||
        !amx__cur_words(&ld->cur, &b->rot, 4) || !amx__cur_words(&ld->cur, &b->scale, 3) ||
        !amx__cur_words(&ld->cur, &b->pivot, 3) || !amx__cur_words(&ld->cur, inverse_bind->m, 12) ||
        !amx__cur_f32(&ld->cur, &b->lod_distance) || !amx__cur_u8(&ld->cur, &flags))
        return amx__bin_truncated(ld, "bone");
    if (flags & ~(unsigned)AMX__BONE_FLAGS_ALL)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "unknown bone flags 0x%02x", (unsigned)flags);
    b->no_inherit_scale = (flags & AMX__BONE_FLAG_NO_INHERIT_SCALE) != 0;
    return AMX_OK;
}

/* Bones are stored as amx_skeleton_create stores them: unit rotation, scale
 * not all zero, LOD distance clamped to the parent's (validated bones). */
static amx_result check_stored_bones(amx__bin_loader *ld, const amx_bone_desc *bones, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++) {
        const amx_bone_desc *b = &bones[i];
        if (!amx__quat_is_unit(b->rot))
            return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "bone %u '%s': rotation not normalised", i, b->name);
        if (b->scale.x == 0.0f && b->scale.y == 0.0f && b->scale.z == 0.0f)
            return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "bone %u '%s': zero scale", i, b->name);
        float parent_d = b->parent >= 0 ? bones[b->parent].lod_distance : 0.0f;
        if (parent_d != 0.0f && (b->lod_distance == 0.0f || b->lod_distance > parent_d))
            return amx__bin_fail(ld, AMX_ERR_INVALID_DATA,
                                 "bone %u '%s': LOD distance %.9g not clamped to its parent's %.9g", i, b->name,
                                 (double)b->lod_distance, (double)parent_d);
    }
    return AMX_OK;
}

/* The skeleton's name, kept for the asset in the persistent scratch. */
static void keep_skeleton_name(amx__bin_loader *ld, uint32_t index, amx__bin_string_ref name)
{
    if (ld->building) {
        char *copy = ld->skeleton_name_bytes + ld->skeleton_name_used;
        memcpy(copy, name.bytes, name.len);
        copy[name.len] = '\0';
        ld->skeleton_names[index] = copy;
    }
    ld->skeleton_name_used += (size_t)name.len + 1u;
}

static amx_result read_bones(amx__bin_loader *ld, uint32_t count, amx_bone_desc *bones, amx_mat34 *inverse_binds,
                             size_t *name_bytes)
{
    bool ok = true;
    for (uint32_t i = 0; i < count; i++) {
        amx_bone_desc b;
        amx_mat34 m;
        amx__bin_string_ref name = {NULL, 0};
        AMX__TRY(read_bone(ld, &b, &m, &name));
        b.name = amx__bin_stash(ld, name, &ok);
        if (!ok || !amx__bin_add_string(name_bytes, name))
            return amx__bin_fail(ld, AMX_ERR_LIMIT, "names too large");
        if (ld->building) {
            inverse_binds[i] = m;
            b.inverse_bind = &inverse_binds[i];
            bones[i] = b;
        }
    }
    return AMX_OK;
}

static amx_result read_skeleton(amx__bin_loader *ld, uint32_t index, amx_skeleton **out)
{
    amx__bin_string_ref name = {NULL, 0};
    uint32_t count = 0;
    bool ok = true;
    ld->transient_used = 0;
    amx__bin_at(ld, "skeleton", index, (amx__bin_string_ref){NULL, 0});
    AMX__TRY(amx__bin_string(ld, &name, "skeleton name"));
    amx__bin_at(ld, "skeleton", index, name);
    keep_skeleton_name(ld, index, name);
    AMX__TRY(amx__bin_u32(ld, &count, "bone count"));
    if (count > AMX_SKELETON_MAX_BONES)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "%u bones (limit %u)", count, AMX_SKELETON_MAX_BONES);
    AMX__TRY(amx__bin_fits(ld, count, 4 + AMX__BIN_BONE_BYTES, "bones"));
    amx_bone_desc *bones =
        (amx_bone_desc *)amx__bin_take_transient(ld, count, sizeof(amx_bone_desc), alignof(amx_bone_desc), &ok);
    amx_mat34 *inverse_binds =
        (amx_mat34 *)amx__bin_take_transient(ld, count, sizeof(amx_mat34), alignof(amx_mat34), &ok);
    size_t names = 0;
    if (!ok)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "skeleton too large");
    AMX__TRY(read_bones(ld, count, bones, inverse_binds, &names));

    amx__skeleton_layout l;
    unsigned char *mem = NULL;
    if (!amx__skeleton_layout_compute(count, names, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "skeleton too large");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));
    if (!ld->building)
        return AMX_OK;
    amx_error inner = {AMX_OK, ""};
    AMX__TRY(amx__bin_rethrow(ld, amx__skeleton_validate(bones, count, &inner), &inner));
    AMX__TRY(check_stored_bones(ld, bones, count));
    return amx__bin_rethrow(ld, amx__skeleton_build_at(mem, bones, count, &l, NULL, out, &inner), &inner);
}

/* ---- the asset ---- */

static amx_result read_asset(amx__bin_loader *ld, amx_animation_set *set, amx_asset **out)
{
    amx__asset_layout l;
    unsigned char *mem = NULL;
    bool ok = true;
    ld->transient_used = 0;
    amx__bin_at(ld, "asset", AMX__BIN_NO_INDEX, (amx__bin_string_ref){NULL, 0});
    amx__name_ref *scratch = (amx__name_ref *)amx__bin_take_transient(ld, ld->plan.skeletons, sizeof *scratch,
                                                                      alignof(amx__name_ref), &ok);
    if (!ok)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "asset too large");
    if (!amx__asset_layout_compute(ld->plan.skeletons, ld->skeleton_name_used, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "asset too large");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));
    if (!ld->building)
        return AMX_OK;
    amx_asset_desc d = {set, ld->skeletons, ld->skeleton_names, ld->plan.skeletons};
    amx_error inner = {AMX_OK, ""};
    AMX__TRY(amx__bin_rethrow(ld, amx__asset_validate(&d, scratch, &inner), &inner));
    *out = amx__asset_build_at(mem, &d, &l, ld->alloc, ld->block, ld->block_size);
    return AMX_OK;
}

static amx_result read_counts(amx__bin_loader *ld)
{
    amx__bin_at(ld, "header", AMX__BIN_NO_INDEX, (amx__bin_string_ref){NULL, 0});
    AMX__TRY(amx__bin_u32(ld, &ld->plan.animations, "animation count"));
    AMX__TRY(amx__bin_u32(ld, &ld->plan.templates, "template count"));
    AMX__TRY(amx__bin_u32(ld, &ld->plan.skeletons, "skeleton count"));
    AMX__TRY(amx__bin_u32(ld, &ld->plan.channels, "channel count"));
    if (ld->plan.channels > AMX_ANIMATION_SET_MAX_CHANNELS)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "%u channels (limit %u)", ld->plan.channels,
                             AMX_ANIMATION_SET_MAX_CHANNELS);
    AMX__TRY(amx__bin_fits(ld, ld->plan.animations, 9, "animations"));
    AMX__TRY(amx__bin_fits(ld, ld->plan.templates, 8, "templates"));
    return amx__bin_fits(ld, ld->plan.skeletons, 8, "skeletons");
}

/* The body after the file header, in either pass. */
static amx_result read_body(amx__bin_loader *ld, amx_asset **out)
{
    amx_animation_set *set = NULL;
    AMX__TRY(read_counts(ld));
    for (uint32_t i = 0; i < ld->plan.animations; i++) {
        amx_animation *anim = NULL;
        AMX__TRY(read_animation(ld, i, &anim));
        if (ld->building)
            ld->animations[i] = anim;
    }
    for (uint32_t i = 0; i < ld->plan.templates; i++) {
        amx_weight_template *tpl = NULL;
        AMX__TRY(read_template(ld, i, &tpl));
        if (ld->building)
            ld->templates[i] = tpl;
    }
    AMX__TRY(read_set(ld, &set));
    for (uint32_t i = 0; i < ld->plan.skeletons; i++) {
        amx_skeleton *skeleton = NULL;
        AMX__TRY(read_skeleton(ld, i, &skeleton));
        if (ld->building)
            ld->skeletons[i] = skeleton;
    }
    amx__bin_at(ld, "file", AMX__BIN_NO_INDEX, (amx__bin_string_ref){NULL, 0});
    if (ld->cur.left > 0)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "%zu bytes after the last object", ld->cur.left);
    AMX__TRY(read_asset(ld, set, out));
    ld->plan.objects = ld->at;
    return AMX_OK;
}

/* ---- header ---- */

static amx_result check_header(const unsigned char *p, size_t size, amx_error *err)
{
    if (size < 4 || memcmp(p, AMX__BIN_MAGIC, 4) != 0)
        return size < 4 && memcmp(p, AMX__BIN_MAGIC, size) == 0
                   ? amx__fail(err, AMX_ERR_TRUNCATED, "amx: %zu bytes, not even the magic", size)
                   : amx__fail(err, AMX_ERR_BAD_MAGIC, "amx: not a .amx file (no \"AMX\\0\" magic)");
    if (size < AMX_BINARY_HEADER_SIZE)
        return amx__fail(err, AMX_ERR_TRUNCATED, "amx: header truncated (%zu of %u bytes)", size,
                         AMX_BINARY_HEADER_SIZE);
    uint32_t version = amx__le32(p + AMX__BIN_OFFSET_VERSION);
    if (version != AMX_BINARY_FORMAT_VERSION)
        return amx__fail(err, AMX_ERR_BAD_VERSION, "amx: format version %u (this library reads version %u)", version,
                         AMX_BINARY_FORMAT_VERSION);
    uint64_t file_size = (uint64_t)amx__le32(p + AMX__BIN_OFFSET_SIZE + 4) << 32 | amx__le32(p + AMX__BIN_OFFSET_SIZE);
    if (file_size > size)
        return amx__fail(err, AMX_ERR_TRUNCATED, "amx: %zu bytes of a %llu-byte file", size,
                         (unsigned long long)file_size);
    if (file_size < size)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "amx: %zu bytes, the header says %llu", size,
                         (unsigned long long)file_size);
    uint32_t stored = amx__le32(p + AMX__BIN_OFFSET_CRC),
             actual = amx__crc32(0, p + AMX__BIN_CRC_FROM, size - AMX__BIN_CRC_FROM);
    if (stored != actual)
        return amx__fail(err, AMX_ERR_CHECKSUM, "amx: CRC-32 0x%08x in the header, 0x%08x computed", stored, actual);
    uint32_t flags = amx__le32(p + AMX__BIN_CRC_FROM);
    if (flags != 0)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "amx: unknown header flags 0x%08x", flags);
    return AMX_OK;
}

/* ---- the one block ---- */

typedef struct block_layout {
    size_t animations, templates, skeletons, skeleton_names, skeleton_name_bytes, transient, size;
} block_layout;

static bool carve_pointers(size_t *at, uint32_t count, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, sizeof(void *), 0, &bytes) && amx__size_carve(at, bytes, alignof(void *), start);
}

/* The objects the plan pass measured, then the persistent and transient scratch. */
static bool layout_block(const amx__bin_loader *planned, block_layout *l)
{
    const amx__bin_plan *p = &planned->plan;
    size_t at = p->objects;
    if (!carve_pointers(&at, p->animations, &l->animations) || !carve_pointers(&at, p->templates, &l->templates) ||
        !carve_pointers(&at, p->skeletons, &l->skeletons) || !carve_pointers(&at, p->skeletons, &l->skeleton_names) ||
        !amx__size_carve(&at, planned->skeleton_name_used, 1, &l->skeleton_name_bytes) ||
        !amx__size_carve(&at, p->transient, alignof(max_align_t), &l->transient))
        return false;
    l->size = at;
    return true;
}

static void start_loader(amx__bin_loader *ld, const unsigned char *file, size_t size, const amx_allocator *alloc,
                         amx_error *err)
{
    memset(ld, 0, sizeof *ld);
    ld->file = file;
    ld->cur.p = file + AMX_BINARY_HEADER_SIZE;
    ld->cur.left = size - AMX_BINARY_HEADER_SIZE;
    ld->alloc = alloc;
    ld->err = err;
}

/* Second pass into the block laid out by l. */
static amx_result build_in_block(amx__bin_loader *ld, const amx__bin_plan *plan, unsigned char *block,
                                 const block_layout *l, amx_asset **out)
{
    ld->building = true;
    ld->plan = *plan;
    ld->block = block;
    ld->block_size = l->size;
    ld->animations = (amx_animation **)(void *)(block + l->animations);
    ld->templates = (amx_weight_template **)(void *)(block + l->templates);
    ld->skeletons = (amx_skeleton **)(void *)(block + l->skeletons);
    ld->skeleton_names = (const char **)(void *)(block + l->skeleton_names);
    ld->skeleton_name_bytes = (char *)(block + l->skeleton_name_bytes);
    ld->transient = block + l->transient;
    return read_body(ld, out);
}

amx_result amx_asset_load_binary(const void *data, size_t size, const amx_allocator *allocator, amx_asset **out,
                                 amx_error *err)
{
    amx_allocator a;
    amx__bin_loader ld;
    block_layout l;
    amx_asset *asset = NULL;
    if (!data || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx: NULL data or out");
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx: allocator needs both alloc and free");
    const unsigned char *file = (const unsigned char *)data;
    AMX__TRY(check_header(file, size, err));
    start_loader(&ld, file, size, &a, err);
    AMX__TRY(read_body(&ld, &asset));
    if (!layout_block(&ld, &l))
        return amx__fail(err, AMX_ERR_LIMIT, "amx: the asset is too large for the address space");
    amx__bin_plan plan = ld.plan;
    unsigned char *block = (unsigned char *)amx__alloc(&a, l.size, alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx: out of memory (%zu bytes)", l.size);
    start_loader(&ld, file, size, &a, err);
    amx_result r = build_in_block(&ld, &plan, block, &l, &asset);
    if (r != AMX_OK) {
        amx__free(&a, block, l.size);
        return r;
    }
    *out = asset;
    return AMX_OK;
}
