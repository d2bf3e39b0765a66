/* amx_retarget_animation: classify each track of the source animation by its
 * name (bone value of a paired bone, of an unpaired bone, or anything else),
 * convert or copy it, and build the new animation (rules in animix/retarget.h). */
#include <math.h>
#include <string.h>

#include "retarget/retarget_internal.h"

/* ---- the output under construction ---- */

typedef struct output {
    const amx_allocator *allocator;
    void *block;
    size_t block_size;
    amx_track **tracks;  /* [capacity] */
    char **names;        /* [capacity] allocated names */
    size_t *name_sizes;  /* [capacity] */
    char *parse;         /* bone-name buffer, longest track name + 1 */
    size_t parse_size;
    uint32_t count;
} output;

static size_t longest_track_name(const amx_animation *anim)
{
    size_t longest = 0;
    for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
        size_t n = strlen(amx_animation_track_name(anim, i));
        longest = n > longest ? n : longest;
    }
    return longest;
}

static amx_result output_alloc(output *o, const amx_allocator *allocator, const amx_animation *anim)
{
    size_t n = amx_animation_track_count(anim), offset = 0, bytes, at_tracks, at_names, at_sizes, at_parse;
    memset(o, 0, sizeof *o);
    o->allocator = allocator;
    o->parse_size = longest_track_name(anim) + 1u;
    bool ok = amx__size_mad(n, sizeof(amx_track *), 0, &bytes) &&
              amx__size_carve(&offset, bytes, _Alignof(amx_track *), &at_tracks) &&
              amx__size_mad(n, sizeof(char *), 0, &bytes) &&
              amx__size_carve(&offset, bytes, _Alignof(char *), &at_names) &&
              amx__size_mad(n, sizeof(size_t), 0, &bytes) &&
              amx__size_carve(&offset, bytes, _Alignof(size_t), &at_sizes) &&
              amx__size_carve(&offset, o->parse_size, 1, &at_parse);
    unsigned char *block = ok ? (unsigned char *)amx__alloc(allocator, offset, _Alignof(max_align_t)) : NULL;
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    o->block = block;
    o->block_size = offset;
    o->tracks = (amx_track **)(block + at_tracks);
    o->names = (char **)(block + at_names);
    o->name_sizes = (size_t *)(block + at_sizes);
    o->parse = (char *)(block + at_parse);
    return AMX_OK;
}

/* Frees the names, the block and (unless given away) the tracks. */
static void output_free(output *o, bool free_tracks)
{
    for (uint32_t i = 0; i < o->count; i++) {
        if (free_tracks)
            amx_track_free(o->tracks[i]);
        amx__free(o->allocator, o->names[i], o->name_sizes[i]);
    }
    if (o->block)
        amx__free(o->allocator, o->block, o->block_size);
}

/* Takes the track; the name is prefix + bone + "." + value (bone NULL: prefix alone). */
static amx_result output_add(output *o, amx_track *track, const char *prefix, const char *bone, const char *value)
{
    size_t lp = strlen(prefix), lb = bone ? strlen(bone) : 0u, lv = value ? strlen(value) : 0u;
    size_t size = lp + (bone ? lb + 1u + lv : 0u) + 1u;
    char *name = (char *)amx__alloc(o->allocator, size, 1);
    if (!name) {
        amx_track_free(track);
        return AMX_ERR_OUT_OF_MEMORY;
    }
    memcpy(name, prefix, lp);
    if (bone) {
        memcpy(name + lp, bone, lb);
        name[lp + lb] = '.';
        memcpy(name + lp + lb + 1u, value, lv);
    }
    name[size - 1u] = '\0';
    o->tracks[o->count] = track;
    o->names[o->count] = name;
    o->name_sizes[o->count] = size;
    o->count++;
    return AMX_OK;
}

/* ---- track names ---- */

/* "<prefix><bone>.<value>" naming a source bone value: *bone and *value set. */
static bool parse_bone_value(const amx_retarget_desc *desc, output *o, const char *name, uint32_t *bone,
                             amx_transform_value *value)
{
    const char *prefix = desc->source_prefix ? desc->source_prefix : "";
    size_t lp = strlen(prefix);
    if (strncmp(name, prefix, lp) != 0)
        return false;
    const char *rest = name + lp, *dot = strrchr(rest, '.');
    if (!dot || dot == rest)
        return false;
    int v = 0;
    while (v < AMX_TRANSFORM_VALUE_COUNT && strcmp(dot + 1, amx_transform_value_name((amx_transform_value)v)) != 0)
        v++;
    if (v == AMX_TRANSFORM_VALUE_COUNT)
        return false;
    size_t lb = (size_t)(dot - rest);
    memcpy(o->parse, rest, lb);
    o->parse[lb] = '\0';
    *value = (amx_transform_value)v;
    return amx_skeleton_find_bone(desc->source, o->parse, bone) == AMX_OK;
}

static amx_result check_type(const amx_track *t, amx_type expected, const char *name, amx_error *err)
{
    if (amx_track_get_type(t) == expected)
        return AMX_OK;
    return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "track '%s': %s expected, found %s", name, amx_type_name(expected),
                     amx_type_name(amx_track_get_type(t)));
}

/* Converts (or copies) the track of a paired bone's value. */
static amx_result convert_bone_track(const amx__retarget_bone *b, amx_transform_value value, const amx_track *src,
                                     const char *name, const amx_allocator *allocator, amx_track **out,
                                     amx_error *err)
{
    amx_result r;
    switch (value) {
    case AMX_TRANSFORM_ROTQUAT:
        r = check_type(src, AMX_TYPE_QUAT, name, err);
        return r == AMX_OK ? amx__retarget_track_quat(src, &b->rotation, allocator, out, err) : r;
    case AMX_TRANSFORM_POS:
        r = check_type(src, AMX_TYPE_VEC3, name, err);
        return r == AMX_OK ? amx__retarget_track_vec3(src, &b->translation, allocator, out, err) : r;
    case AMX_TRANSFORM_ROTEULER:
    case AMX_TRANSFORM_SCALE:
    case AMX_TRANSFORM_PIVOT:
    case AMX_TRANSFORM_VALUE_COUNT:
        break;
    }
    return amx__retarget_track_copy(src, allocator, out, err);
}

static amx_result convert_track(const amx_retarget_desc *desc, const amx__retarget_plan *plan, output *o,
                                uint32_t index, amx_error *err)
{
    const char *name = amx_animation_track_name(desc->animation, index);
    const amx_track *src = amx_animation_track(desc->animation, index);
    uint32_t bone;
    amx_transform_value value;
    amx_track *track = NULL;
    amx_result r;
    if (!parse_bone_value(desc, o, name, &bone, &value)) {
        r = amx__retarget_track_copy(src, o->allocator, &track, err);
        return r == AMX_OK ? output_add(o, track, name, NULL, NULL) : r;
    }
    const amx__retarget_bone *b = &plan->bones[bone];
    if (b->target < 0)
        return AMX_OK;
    r = convert_bone_track(b, value, src, name, o->allocator, &track, err);
    if (r != AMX_OK)
        return r;
    return output_add(o, track, desc->target_prefix ? desc->target_prefix : "",
                      amx_skeleton_bone_name(desc->target, (uint32_t)b->target), amx_transform_value_name(value));
}

/* ---- entry point ---- */

static amx_result check_desc(const amx_retarget_desc *desc, amx_error *err)
{
    if (!desc->source || !desc->target || !desc->animation || (desc->bone_map_count && !desc->bone_map) ||
        (unsigned)desc->rotation >= (unsigned)AMX_RETARGET_ROTATION_COUNT)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "retarget: missing skeleton, animation or bone map, or bad rotation mode");
    if (!isfinite(desc->translation_scale))
        return amx__fail(err, AMX_ERR_NON_FINITE, "retarget: translation_scale is not finite");
    if (desc->translation_scale < 0.0f)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "retarget: negative translation_scale");
    return AMX_OK;
}

static amx_result build_animation(const amx_retarget_desc *desc, output *o, amx_animation **out, amx_error *err)
{
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = desc->name ? desc->name : amx_animation_name(desc->animation);
    ad.track_names = (const char *const *)o->names;
    ad.tracks = o->tracks;
    ad.track_count = o->count;
    ad.has_min_end_time = amx_animation_min_end_time(desc->animation, &ad.min_end_time);
    return amx_animation_create(&ad, o->allocator, out, err);
}

amx_result amx_retarget_animation(const amx_retarget_desc *desc, const amx_allocator *allocator,
                                  amx_animation **out, amx_error *err)
{
    amx_allocator alloc;
    if (!desc || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "retarget: NULL desc or out, or a half-set allocator");
    amx_result r = check_desc(desc, err);
    if (r != AMX_OK)
        return r;
    amx__retarget_plan plan;
    r = amx__retarget_plan_build(desc, &alloc, &plan, err);
    if (r != AMX_OK)
        return r;
    output o;
    r = output_alloc(&o, &alloc, desc->animation);
    if (r != AMX_OK) {
        amx__retarget_plan_free(&plan);
        return amx__fail(err, r, "retarget: cannot allocate the track list");
    }
    uint32_t n = amx_animation_track_count(desc->animation);
    for (uint32_t i = 0; r == AMX_OK && i < n; i++)
        r = convert_track(desc, &plan, &o, i, err);
    if (r == AMX_ERR_OUT_OF_MEMORY)
        r = amx__fail(err, r, "retarget: out of memory converting the tracks");
    if (r == AMX_OK)
        r = build_animation(desc, &o, out, err);
    output_free(&o, r != AMX_OK);
    amx__retarget_plan_free(&plan);
    return r;
}
