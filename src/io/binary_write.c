/* Writer of the binary .amx format (docs/format.md). One function walks the
 * asset twice: first with a counting writer to get the exact size, then into
 * the one buffer it allocates. Everything is written in a fixed order from the
 * stored objects, with no padding, so the output is deterministic. */
#include <stdalign.h>
#include <string.h>

#include "animix/amx_format.h"
#include "io/binary_internal.h"
#include "io/byte_cursor.h"
#include "track/track_internal.h"

/* The writer copies key arrays as runs of 32-bit words (or bytes for rgba). */
_Static_assert(sizeof(float) == 4 && sizeof(int32_t) == 4, "32-bit words");
_Static_assert(sizeof(amx_vec3) == 12 && sizeof(amx_quat) == 16, "packed vectors");
_Static_assert(sizeof(amx_angle_axis) == 16 && offsetof(amx_angle_axis, angle) == 12, "packed angle-axis");
_Static_assert(sizeof(amx_tcb) == 20 && sizeof(amx_rgba) == 4 && sizeof(amx_mat34) == 48, "packed keys");

typedef struct bin_writer {
    amx__writer out;
    bool too_long; /* a string of 2^32 bytes or more */
} bin_writer;

static void put_string(bin_writer *w, const char *s)
{
    size_t len = strlen(s);
    if (len > UINT32_MAX) {
        w->too_long = true;
        return;
    }
    amx__put_u32(&w->out, (uint32_t)len);
    amx__put_bytes(&w->out, s, len);
}

static void put_bools(bin_writer *w, const bool *b, size_t count)
{
    for (size_t i = 0; i < count; i++)
        amx__put_u8(&w->out, b[i] ? 1u : 0u);
}

/* A value of the track's type (DEFAULT tracks). */
static void put_value(bin_writer *w, const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT:
        amx__put_f32(&w->out, v->as.f);
        break;
    case AMX_TYPE_VEC3:
        amx__put_words(&w->out, &v->as.v3, 3);
        break;
    case AMX_TYPE_QUAT:
        amx__put_words(&w->out, &v->as.q, 4);
        break;
    case AMX_TYPE_INT:
        amx__put_i32(&w->out, v->as.i);
        break;
    case AMX_TYPE_RGBA:
        amx__put_bytes(&w->out, &v->as.c, 4);
        break;
    case AMX_TYPE_BOOL:
        put_bools(w, &v->as.b, 1);
        break;
    case AMX_TYPE_STRING:
        put_string(w, v->as.s);
        break;
    case AMX_TYPE_COUNT:
        break;
    }
}

/* The key values of a keyed track, key after key. */
static void put_key_values(bin_writer *w, const amx_track_desc *d)
{
    size_t n = d->key_count;
    switch (d->type) {
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
        amx__put_words(&w->out, d->values.f, n);
        break;
    case AMX_TYPE_VEC3:
        amx__put_words(&w->out, d->values.v3, 3 * n);
        break;
    case AMX_TYPE_QUAT:
        amx__put_words(&w->out, d->values.q, 4 * n); /* amx_quat or amx_angle_axis */
        break;
    case AMX_TYPE_RGBA:
        amx__put_bytes(&w->out, d->values.c, 4 * n);
        break;
    case AMX_TYPE_BOOL:
        put_bools(w, d->values.b, n);
        break;
    case AMX_TYPE_STRING:
        for (size_t k = 0; k < n; k++)
            put_string(w, d->values.s[k]);
        break;
    case AMX_TYPE_COUNT:
        break;
    }
}

static uint8_t track_flags(const amx_track_desc *d)
{
    if (d->kind == AMX_TRACK_KIND_DEFAULT)
        return 0;
    unsigned f = (d->loop ? AMX__TRACK_FLAG_LOOP : 0u) | (d->range_unlocked ? AMX__TRACK_FLAG_RANGE : 0u) |
                 (d->in_tangents ? AMX__TRACK_FLAG_TANGENTS : 0u) | (d->step ? AMX__TRACK_FLAG_STEP : 0u) |
                 (d->tcb ? AMX__TRACK_FLAG_TCB : 0u);
    return (uint8_t)f;
}

static void put_track(bin_writer *w, const amx_track *t)
{
    amx_track_desc d;
    amx_track_get_desc(t, &d);
    amx__put_u8(&w->out, (uint8_t)d.kind);
    amx__put_u8(&w->out, (uint8_t)d.type);
    amx__put_u8(&w->out, track_flags(&d));
    if (d.kind == AMX_TRACK_KIND_DEFAULT) {
        put_value(w, &d.default_value);
        return;
    }
    size_t n = d.key_count, dim = amx__track_type_dim(d.type);
    amx__put_u32(&w->out, d.key_count);
    if (d.range_unlocked) {
        amx__put_f32(&w->out, d.range_begin);
        amx__put_f32(&w->out, d.range_end);
    }
    amx__put_words(&w->out, d.times, n);
    put_key_values(w, &d);
    if (d.in_tangents) {
        amx__put_words(&w->out, d.in_tangents, n * dim);
        amx__put_words(&w->out, d.out_tangents, n * dim);
    }
    if (d.step)
        put_bools(w, d.step, n);
    if (d.tcb)
        amx__put_words(&w->out, d.tcb, 5 * n);
}

static void put_animation(bin_writer *w, const amx_animation *a)
{
    float min_end = 0.0f;
    bool has_min_end = amx_animation_min_end_time(a, &min_end);
    uint32_t count = amx_animation_track_count(a);
    put_string(w, amx_animation_name(a));
    amx__put_u8(&w->out, has_min_end ? AMX__ANIMATION_FLAG_MIN_END : 0u);
    if (has_min_end)
        amx__put_f32(&w->out, min_end);
    amx__put_u32(&w->out, count);
    for (uint32_t i = 0; i < count; i++) {
        put_string(w, amx_animation_track_name(a, i));
        put_track(w, amx_animation_track(a, i));
    }
}

static void put_template(bin_writer *w, const amx_weight_template *tpl)
{
    uint32_t count = amx_weight_template_count(tpl);
    put_string(w, amx_weight_template_name(tpl));
    amx__put_u32(&w->out, count);
    for (uint32_t i = 0; i < count; i++) {
        put_string(w, amx_weight_template_channel(tpl, i));
        amx__put_f32(&w->out, amx_weight_template_weight(tpl, i));
    }
}

static void put_bone(bin_writer *w, const amx_bone_desc *b)
{
    put_string(w, b->name);
    amx__put_i32(&w->out, b->parent);
    amx__put_words(&w->out, &b->pos, 3);
    amx__put_words(&w->out, &b->rot, 4);
    amx__put_words(&w->out, &b->scale, 3);
    amx__put_words(&w->out, &b->pivot, 3);
    amx__put_words(&w->out, b->inverse_bind->m, 12);
    amx__put_f32(&w->out, b->lod_distance);
    amx__put_u8(&w->out, b->no_inherit_scale ? AMX__BONE_FLAG_NO_INHERIT_SCALE : 0u);
}

static void put_skeleton(bin_writer *w, const char *name, const amx_skeleton *s)
{
    uint32_t count = amx_skeleton_bone_count(s);
    put_string(w, name);
    amx__put_u32(&w->out, count);
    for (uint32_t i = 0; i < count; i++) {
        amx_bone_desc b;
        amx_skeleton_bone(s, i, &b);
        put_bone(w, &b);
    }
}

/* Header (CRC left 0, patched once the body is written) and body. */
static void put_file(bin_writer *w, const amx_asset *asset, uint64_t file_size)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t animations = amx_animation_set_animation_count(set), templates = amx_animation_set_template_count(set);
    uint32_t skeletons = amx_asset_skeleton_count(asset);
    amx__put_bytes(&w->out, AMX__BIN_MAGIC, 4);
    amx__put_u32(&w->out, AMX_BINARY_FORMAT_VERSION);
    amx__put_u64(&w->out, file_size);
    amx__put_u32(&w->out, 0u); /* CRC */
    amx__put_u32(&w->out, 0u); /* flags */
    amx__put_u32(&w->out, animations);
    amx__put_u32(&w->out, templates);
    amx__put_u32(&w->out, skeletons);
    amx__put_u32(&w->out, amx_animation_set_channel_count(set));
    for (uint32_t i = 0; i < animations; i++)
        put_animation(w, amx_animation_set_animation(set, i));
    for (uint32_t i = 0; i < templates; i++)
        put_template(w, amx_animation_set_template(set, i));
    for (uint32_t i = 0; i < skeletons; i++)
        put_skeleton(w, amx_asset_skeleton_name(asset, i), amx_asset_skeleton(asset, i));
}

amx_result amx_asset_save_binary(const amx_asset *asset, const amx_allocator *allocator, amx_buffer *out,
                                 amx_error *err)
{
    amx_allocator a;
    if (!asset || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "save binary: NULL asset or out");
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "save binary: allocator needs both alloc and free");
    bin_writer measure = {{NULL, 0}, false};
    put_file(&measure, asset, 0);
    if (measure.too_long)
        return amx__fail(err, AMX_ERR_LIMIT, "save binary: a string of 2^32 bytes or more");
    size_t size = measure.out.at;
    unsigned char *data = (unsigned char *)amx__alloc(&a, size, alignof(max_align_t));
    if (!data)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "save binary: out of memory (%zu bytes)", size);
    bin_writer w = {{data, 0}, false};
    put_file(&w, asset, (uint64_t)size);
    uint32_t crc = amx__crc32(0, data + AMX__BIN_CRC_FROM, size - AMX__BIN_CRC_FROM);
    amx__writer patch = {data, AMX__BIN_OFFSET_CRC};
    amx__put_u32(&patch, crc);
    out->data = data;
    out->size = size;
    out->capacity = size;
    out->allocator = a;
    return AMX_OK;
}
