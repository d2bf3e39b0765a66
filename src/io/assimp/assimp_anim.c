/* Assimp aiAnimation -> amx_animation. Each aiNodeAnim gives up to three
 * LINEAR tracks "<node>.pos", "<node>.rotquat", "<node>.scale" (node: the
 * skeleton's bone name for the node, else the channel's node name), key times
 * = ticks / ticks per second (25 when the file gives 0). Quaternions (Assimp
 * stores w, x, y, z) are normalised and hemisphere-aligned key to key. A key
 * with the same tick and the same value as the previous one is dropped (Assimp
 * repeats keys); any other key not strictly after the previous one (in ticks
 * or once converted to float seconds) is AMX_ERR_KEYS_NOT_INCREASING naming
 * the track. Mesh and morph channels are ignored. The declared duration is
 * kept as the animation's minimum end time. */
#if AMX_HAVE_ASSIMP

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "animix/math.h"
#include "animix/track.h"
#include "assimp_internal.h"
#include "internal.h"

#define AI_DEFAULT_TICKS_PER_SECOND 25.0

/* Scratch and results of one animation's conversion. */
typedef struct ai_anim_build {
    const ai_scene_map *map;
    const struct aiAnimation *anim;
    const char *anim_name;
    double ticks_per_second;
    unsigned char *block; /* one allocation for everything below */
    size_t block_size;
    float *times;         /* [max_keys] */
    amx_quat *values;     /* [max_keys], also used as amx_vec3 */
    amx_track **tracks;   /* [3 channels] */
    const char **track_names;
    char *names;          /* "<node>.pos\0<node>.rotquat\0<node>.scale\0" per channel */
    uint32_t track_count;
} ai_anim_build;

static uint32_t max_keys_of(const struct aiNodeAnim *ch)
{
    uint32_t n = ch->mNumPositionKeys;
    if (ch->mNumRotationKeys > n)
        n = ch->mNumRotationKeys;
    if (ch->mNumScalingKeys > n)
        n = ch->mNumScalingKeys;
    return n;
}

static const struct aiNodeAnim *channel_at(const struct aiAnimation *anim, uint32_t c)
{
    return anim->mChannels ? anim->mChannels[c] : NULL;
}

/* Sizes the block from the channels; fails for a channel without node name. */
static amx_result build_begin(ai_anim_build *b, amx_error *err)
{
    const struct aiAnimation *anim = b->anim;
    uint32_t channels = anim->mChannels ? anim->mNumChannels : 0, max_keys = 1;
    size_t text = 0;
    for (uint32_t c = 0; c < channels; c++) {
        const struct aiNodeAnim *ch = channel_at(anim, c);
        if (!ch)
            continue;
        if (ch->mNodeName.length == 0 && amx__assimp_map_find(b->map, &ch->mNodeName) < 0)
            return amx__fail(err, AMX_ERR_INVALID_DATA, "animation '%s': channel %u names no node", b->anim_name, c);
        if (max_keys_of(ch) > AMX_TRACK_MAX_KEYS)
            return amx__fail(err, AMX_ERR_LIMIT, "animation '%s': channel '%s' has %u keys, more than %u",
                             b->anim_name, ch->mNodeName.data, max_keys_of(ch), AMX_TRACK_MAX_KEYS);
        if (max_keys_of(ch) > max_keys)
            max_keys = max_keys_of(ch);
        text += 3u * (strlen(amx__assimp_map_channel_node_name(b->map, &ch->mNodeName)) + sizeof(".rotquat"));
    }
    size_t offset = 0, times_at = 0, values_at = 0, tracks_at = 0, names_at = 0, text_at = 0;
    if (!amx__size_carve(&offset, (size_t)max_keys * sizeof(float), 16, &times_at) ||
        !amx__size_carve(&offset, (size_t)max_keys * sizeof(amx_quat), 16, &values_at) ||
        !amx__size_carve(&offset, 3u * (size_t)channels * sizeof(amx_track *), 16, &tracks_at) ||
        !amx__size_carve(&offset, 3u * (size_t)channels * sizeof(char *), 16, &names_at) ||
        !amx__size_carve(&offset, text + 1u, 1, &text_at))
        return amx__fail(err, AMX_ERR_LIMIT, "animation '%s': size overflow", b->anim_name);
    b->block = (unsigned char *)amx__alloc(&b->map->allocator, offset, 16);
    if (!b->block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation '%s': out of memory (%zu bytes)", b->anim_name, offset);
    b->block_size = offset;
    b->times = (float *)(void *)(b->block + times_at);
    b->values = (amx_quat *)(void *)(b->block + values_at);
    b->tracks = (amx_track **)(void *)(b->block + tracks_at);
    b->track_names = (const char **)(void *)(b->block + names_at);
    b->names = (char *)(b->block + text_at);
    return AMX_OK;
}

static void build_end(ai_anim_build *b)
{
    for (uint32_t i = 0; i < b->track_count; i++)
        amx_track_free(b->tracks[i]);
    amx__free(&b->map->allocator, b->block, b->block_size);
}

/* Whether key k (tick `ticks`, converted `time`) follows the last kept key:
 * *drop for an exact repeat, else an error unless strictly later. */
static amx_result check_key(const ai_anim_build *b, const char *track, uint32_t k, double prev_ticks,
                            double ticks, float prev_time, float time, bool same_value, bool *drop,
                            amx_error *err)
{
    *drop = false;
    if (!isfinite(time))
        return amx__fail(err, AMX_ERR_NON_FINITE, "animation '%s': track '%s': key %u at %g ticks is not finite",
                         b->anim_name, track, k, ticks);
    if (k == 0)
        return AMX_OK;
    if (ticks == prev_ticks && same_value) {
        *drop = true;
        return AMX_OK;
    }
    if (!(ticks > prev_ticks) || !(time > prev_time))
        return amx__fail(err, AMX_ERR_KEYS_NOT_INCREASING,
                         "animation '%s': track '%s': key %u at %.9g ticks does not follow the previous key at %.9g",
                         b->anim_name, track, k, ticks, prev_ticks);
    return AMX_OK;
}

static bool same_vector(const struct aiVector3D *a, const struct aiVector3D *b)
{
    return a->x == b->x && a->y == b->y && a->z == b->z;
}

static bool same_quaternion(const struct aiQuaternion *a, const struct aiQuaternion *b)
{
    return a->w == b->w && a->x == b->x && a->y == b->y && a->z == b->z;
}

/* Normalised (when its length is positive and finite; else left for the track
 * checks to reject) and aligned to the previous key. */
static amx_quat quat_from_ai(const struct aiQuaternion *v, const amx_quat *previous)
{
    amx_quat q = amx_quat_make((float)v->x, (float)v->y, (float)v->z, (float)v->w);
    float n = amx_quat_length(q);
    if (n > 0.0f && isfinite(n))
        q = amx_quat_make(q.x / n, q.y / n, q.z / n, q.w / n);
    return previous ? amx_quat_align(q, *previous) : q;
}

/* Creates a LINEAR track from the first `count` scratch keys. */
static amx_result add_track(ai_anim_build *b, const char *name, amx_type type, uint32_t count, amx_error *err)
{
    amx_track_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.kind = AMX_TRACK_KIND_LINEAR;
    desc.type = type;
    desc.key_count = count;
    desc.times = b->times;
    if (type == AMX_TYPE_QUAT)
        desc.values.q = b->values;
    else
        desc.values.v3 = (const amx_vec3 *)(const void *)b->values;
    amx_track *track = NULL;
    amx_error inner;
    amx_result r = amx_track_create(&desc, &b->map->allocator, &track, &inner);
    if (r != AMX_OK)
        return amx__fail(err, r, "animation '%s': track '%s': %s", b->anim_name, name, inner.message);
    b->track_names[b->track_count] = name;
    b->tracks[b->track_count++] = track;
    return AMX_OK;
}

static amx_result add_vector_track(ai_anim_build *b, const char *name, const struct aiVectorKey *keys,
                                   uint32_t count, amx_error *err)
{
    amx_vec3 *values = (amx_vec3 *)(void *)b->values;
    uint32_t kept = 0;
    for (uint32_t k = 0; k < count; k++) {
        const struct aiVectorKey *key = &keys[k];
        float time = (float)(key->mTime / b->ticks_per_second);
        bool drop = false;
        const struct aiVectorKey *prev = k > 0 ? &keys[k - 1] : key;
        amx_result r = check_key(b, name, k, prev->mTime, key->mTime, kept ? b->times[kept - 1] : 0.0f, time,
                                 same_vector(&prev->mValue, &key->mValue), &drop, err);
        if (r != AMX_OK)
            return r;
        if (drop)
            continue;
        b->times[kept] = time;
        values[kept++] = amx_vec3_make((float)key->mValue.x, (float)key->mValue.y, (float)key->mValue.z);
    }
    return add_track(b, name, AMX_TYPE_VEC3, kept, err);
}

static amx_result add_rotation_track(ai_anim_build *b, const char *name, const struct aiQuatKey *keys,
                                     uint32_t count, amx_error *err)
{
    uint32_t kept = 0;
    for (uint32_t k = 0; k < count; k++) {
        const struct aiQuatKey *key = &keys[k];
        float time = (float)(key->mTime / b->ticks_per_second);
        bool drop = false;
        const struct aiQuatKey *prev = k > 0 ? &keys[k - 1] : key;
        amx_result r = check_key(b, name, k, prev->mTime, key->mTime, kept ? b->times[kept - 1] : 0.0f, time,
                                 same_quaternion(&prev->mValue, &key->mValue), &drop, err);
        if (r != AMX_OK)
            return r;
        if (drop)
            continue;
        b->times[kept] = time;
        b->values[kept] = quat_from_ai(&key->mValue, kept ? &b->values[kept - 1] : NULL);
        kept++;
    }
    return add_track(b, name, AMX_TYPE_QUAT, kept, err);
}

/* Writes "<node><suffix>\0" at *cursor and returns it. */
static const char *put_name(char **cursor, const char *node, const char *suffix)
{
    char *start = *cursor;
    size_t n = strlen(node), m = strlen(suffix);
    memcpy(start, node, n);
    memcpy(start + n, suffix, m + 1);
    *cursor = start + n + m + 1;
    return start;
}

static amx_result add_channel(ai_anim_build *b, const struct aiNodeAnim *ch, char **cursor, amx_error *err)
{
    const char *node = amx__assimp_map_channel_node_name(b->map, &ch->mNodeName);
    const char *pos = put_name(cursor, node, ".pos");
    const char *rot = put_name(cursor, node, ".rotquat");
    const char *scale = put_name(cursor, node, ".scale");
    amx_result r = AMX_OK;
    if (ch->mNumPositionKeys && ch->mPositionKeys)
        r = add_vector_track(b, pos, ch->mPositionKeys, ch->mNumPositionKeys, err);
    if (r == AMX_OK && ch->mNumRotationKeys && ch->mRotationKeys)
        r = add_rotation_track(b, rot, ch->mRotationKeys, ch->mNumRotationKeys, err);
    if (r == AMX_OK && ch->mNumScalingKeys && ch->mScalingKeys)
        r = add_vector_track(b, scale, ch->mScalingKeys, ch->mNumScalingKeys, err);
    return r;
}

static amx_result create_animation(ai_anim_build *b, amx_animation **out, amx_error *err)
{
    amx_animation_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.name = b->anim_name;
    desc.track_names = b->track_names;
    desc.tracks = b->tracks;
    desc.track_count = b->track_count;
    double duration = b->anim->mDuration / b->ticks_per_second;
    if (isfinite(duration) && duration > 0.0 && isfinite((float)duration)) {
        desc.has_min_end_time = true;
        desc.min_end_time = (float)duration;
    }
    amx_result r = amx_animation_create(&desc, &b->map->allocator, out, err);
    if (r == AMX_OK)
        b->track_count = 0; /* owned by the animation */
    return r;
}

amx_result amx__assimp_build_animation(const ai_scene_map *map, uint32_t index, const char *name, amx_animation **out,
                              amx_error *err)
{
    ai_anim_build b;
    memset(&b, 0, sizeof b);
    b.map = map;
    b.anim = map->scene->mAnimations[index];
    b.anim_name = name;
    double tps = b.anim->mTicksPerSecond;
    b.ticks_per_second = isfinite(tps) && tps > 0.0 ? tps : AI_DEFAULT_TICKS_PER_SECOND;
    amx_result r = build_begin(&b, err);
    if (r != AMX_OK)
        return r;
    char *cursor = b.names;
    uint32_t channels = b.anim->mChannels ? b.anim->mNumChannels : 0;
    for (uint32_t c = 0; c < channels && r == AMX_OK; c++)
        if (channel_at(b.anim, c))
            r = add_channel(&b, channel_at(b.anim, c), &cursor, err);
    if (r == AMX_OK)
        r = create_animation(&b, out, err);
    build_end(&b);
    return r;
}

#else
typedef int amx_assimp_anim_disabled; /* keeps the translation unit non-empty */
#endif
