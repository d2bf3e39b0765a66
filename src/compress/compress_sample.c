/* Sampling of compressed clips (compress.h): the time wrapped or clamped,
 * static channels written, then per animated channel its segment of kept keys
 * (the context's decoded segment when the time is still inside it, else a
 * short forward walk or a binary search), decoded and interpolated (step
 * channels: held, a segment whose interpolation parameter is always 0). */
#include "compress/compress_internal.h"
#include "kernel/kernel_segment.h"
#include "skeleton/skeleton_internal.h"

/* Forward steps tried before a binary search. */
#define FORWARD_STEPS 4u

/* ---- accessors ---- */

void amx_compressed_clip_free(amx_compressed_clip *clip)
{
    if (!clip)
        return;
    amx_allocator alloc = clip->allocator;
    amx__free(&alloc, clip, clip->size);
}

uint32_t amx_compressed_clip_bone_count(const amx_compressed_clip *clip) { return clip ? clip->bone_count : 0u; }
size_t amx_compressed_clip_size(const amx_compressed_clip *clip) { return clip ? clip->size : 0u; }
float amx_compressed_clip_begin(const amx_compressed_clip *clip) { return clip ? clip->begin : 0.0f; }
float amx_compressed_clip_end(const amx_compressed_clip *clip) { return clip ? clip->end : 0.0f; }
bool amx_compressed_clip_loops(const amx_compressed_clip *clip) { return clip && clip->loops; }

double amx_compressed_clip_sample_rate(const amx_compressed_clip *clip)
{
    return clip && clip->delta > 0.0 ? 1.0 / clip->delta : 0.0;
}

void amx_compressed_clip_stats(const amx_compressed_clip *clip, amx_compressed_stats *out)
{
    if (!clip || !out)
        return;
    memset(out, 0, sizeof *out);
    out->bytes = clip->size;
    out->source_keys = clip->source_keys;
    out->stored_keys = clip->stored_keys;
    out->frame_count = clip->frame_count;
    out->animated_channels = clip->channel_count;
    out->constant_channels = clip->const_count;
    out->rest_channels = clip->rest_count;
    out->raw_channels = clip->raw_count;
    out->bytes_per_source_key = clip->source_keys ? (double)clip->size / (double)clip->source_keys : 0.0;
    out->bytes_per_stored_key = clip->stored_keys ? (double)clip->size / (double)clip->stored_keys : 0.0;
}

/* ---- the block ---- */

bool amx__clayout_compute(uint32_t channels, uint32_t rots, uint32_t consts, uint32_t times, uint32_t rests,
                          uint64_t listed, size_t stream_bytes, amx__clayout *out)
{
    size_t off = sizeof(amx_compressed_clip), bytes;
    if (listed > SIZE_MAX / sizeof(uint16_t))
        return false;
    bool ok = amx__size_mad(channels, sizeof(amx__cchannel), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(amx__cchannel), &out->channels) &&
              amx__size_mad(rots, sizeof(amx_quat), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(amx_quat), &out->refs) &&
              amx__size_mad(consts, sizeof(amx__cconst), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(amx__cconst), &out->consts) &&
              amx__size_mad(times, sizeof(float), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(float), &out->times) &&
              amx__size_mad(rests, sizeof(uint16_t), 0, &bytes) &&
              amx__size_carve(&off, bytes, _Alignof(uint16_t), &out->rests) &&
              amx__size_carve(&off, (size_t)listed * sizeof(uint16_t), _Alignof(uint16_t), &out->frames) &&
              amx__size_carve(&off, stream_bytes, 1, &out->stream);
    out->size = off;
    return ok;
}

void amx__clayout_apply(amx_compressed_clip *clip, const amx__clayout *l, bool table, amx__cblock *out)
{
    unsigned char *block = (unsigned char *)clip;
    out->channels = (amx__cchannel *)(void *)(block + l->channels);
    out->refs = (amx_quat *)(void *)(block + l->refs);
    out->consts = (amx__cconst *)(void *)(block + l->consts);
    out->times = table ? (float *)(void *)(block + l->times) : NULL;
    out->rests = (uint16_t *)(void *)(block + l->rests);
    out->frames = (uint16_t *)(void *)(block + l->frames);
    out->stream = block + l->stream;
    clip->channels = out->channels, clip->refs = out->refs, clip->consts = out->consts;
    clip->times = out->times, clip->rests = out->rests, clip->key_frames = out->frames;
    clip->stream = out->stream;
}

/* ---- contexts ---- */

static void reset_slots(amx__cslot *slots, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++) {
        slots[i].key = UINT32_MAX;
        slots[i].ta = INFINITY; /* never contains a time */
        slots[i].tb = -INFINITY;
    }
}

amx_result amx_compressed_context_create(const amx_compressed_clip *clip, const amx_allocator *allocator,
                                         amx_compressed_context **out)
{
    amx_allocator alloc;
    if (!clip || !out || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    size_t off = sizeof(amx_compressed_context), start, bytes;
    if (!amx__size_mad(clip->channel_count, sizeof(amx__cslot), 0, &bytes) ||
        !amx__size_carve(&off, bytes, _Alignof(amx__cslot), &start))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, off, _Alignof(max_align_t));
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    amx_compressed_context *ctx = (amx_compressed_context *)(void *)block;
    ctx->allocator = alloc;
    ctx->size = off;
    ctx->clip = clip;
    ctx->slots = (amx__cslot *)(void *)(block + start);
    reset_slots(ctx->slots, clip->channel_count);
    *out = ctx;
    return AMX_OK;
}

void amx_compressed_context_free(amx_compressed_context *ctx)
{
    if (!ctx)
        return;
    amx_allocator alloc = ctx->allocator;
    amx__free(&alloc, ctx, ctx->size);
}

void amx_compressed_context_reset(amx_compressed_context *ctx)
{
    if (ctx)
        reset_slots(ctx->slots, ctx->clip->channel_count);
}

/* ---- sampling ---- */

/* t wrapped into [begin, end) (looping clips, in double as track_eval.c) or clamped to [begin, end]. */
static float clip_time(const amx_compressed_clip *c, float time)
{
    double w = (double)time, start = (double)c->begin, end = (double)c->end;
    if (!c->loops)
        return w <= start ? c->begin : w >= end ? c->end : time;
    if (w >= start && w < end)
        return time;
    double period = end - start, r = w - floor((w - start) / period) * period;
    float f = (float)r;
    return r >= start && r < end && f < c->end ? f : c->begin;
}

static float key_time(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t k)
{
    return amx__cframe_time(c, amx__ckey_frame(c, ch, k));
}

/* The key times of one channel, for the kernels' segment search. */
typedef struct key_list {
    const amx_compressed_clip *clip;
    const amx__cchannel *ch;
} key_list;

static double key_list_time(const void *keys, uint32_t k)
{
    const key_list *l = (const key_list *)keys;
    return (double)key_time(l->clip, l->ch, k);
}

/* Largest key index k in [0, last] of channel ch with time(key k) <= t
 * (time(key 0) <= t): directly for a dense channel on a uniform grid, else
 * the kernels' binary search. */
#if defined(__GNUC__)
__attribute__((noinline)) /* off the forward path's code (measured: 1% faster forward sampling) */
#endif
static uint32_t find_key(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t last, float t)
{
    if (ch->dense && c->delta > 0.0) {
        double u = ((double)t - (double)c->begin) / c->delta;
        uint32_t k = u <= 0.0 ? 0 : u >= (double)last ? last : (uint32_t)u;
        while (k > 0 && key_time(c, ch, k) > t)
            k--;
        while (k < last && key_time(c, ch, k + 1u) <= t)
            k++;
        return k;
    }
    key_list keys = {c, ch};
    return amx__kernel_search(&keys, key_list_time, 1u, last + 1u, (double)t, true) - 1u;
}

/* Points slot at channel i's segment containing t (begin <= t <= end): from
 * the slot's segment when t is past it, FORWARD_STEPS forward steps then a
 * binary search (amx__kernel_seek), else find_key. */
static void seek(const amx_compressed_clip *c, uint32_t i, float t, amx__cslot *slot)
{
    const amx__cchannel *ch = &c->channels[i];
    uint32_t last = ch->key_count - 1u, k, old = slot->key;
    if (old != UINT32_MAX && old < last && t >= slot->tb) {
        key_list keys = {c, ch};
        k = amx__kernel_seek(&keys, key_list_time, old + 1u, last, (double)t, FORWARD_STEPS);
    } else {
        k = find_key(c, ch, last, t);
    }
    if (!ch->hold && old != UINT32_MAX && old + 1u == k && old < last)
        memcpy(slot->a, slot->b, sizeof slot->a); /* key k was the old segment's b */
    else
        amx__cdecode(c, i, k, slot->a);
    slot->key = k;
    slot->ta = key_time(c, ch, k);
    if (k == last || ch->hold) { /* a hold: s = 0, key a until tb */
        memcpy(slot->b, slot->a, sizeof slot->b);
        slot->tb = k == last ? INFINITY : key_time(c, ch, k + 1u);
        slot->inv = 0.0f;
        return;
    }
    amx__cdecode(c, i, k + 1u, slot->b);
    slot->tb = key_time(c, ch, k + 1u);
    slot->inv = 1.0f / (slot->tb - slot->ta);
}

static void write_value(amx_pose *pose, uint32_t bone, uint8_t channel, const float *v)
{
    if (channel == AMX__CC_ROT) {
        amx_quat q = {v[0], v[1], v[2], v[3]};
        pose->rotations[bone] = q;
    } else {
        amx_vec3 x = {v[0], v[1], v[2]};
        (channel == AMX__CC_POS ? pose->translations : pose->scales)[bone] = x;
    }
}

static void write_static(const amx_compressed_clip *c, amx_pose *pose)
{
    const amx_bone_desc *bones = c->skeleton->bones;
    const uint16_t *r = c->rests;
    for (uint32_t i = 0; i < c->rest_counts[AMX__CC_POS]; i++, r++)
        pose->translations[*r] = bones[*r].pos;
    for (uint32_t i = 0; i < c->rest_counts[AMX__CC_ROT]; i++, r++)
        pose->rotations[*r] = bones[*r].rot;
    for (uint32_t i = 0; i < c->rest_counts[AMX__CC_SCALE]; i++, r++)
        pose->scales[*r] = bones[*r].scale;
    for (uint32_t i = 0; i < c->const_count; i++)
        write_value(pose, c->consts[i].channel / 3u, (uint8_t)(c->consts[i].channel % 3u), c->consts[i].v);
}

/* The slot of channel i at t (seeking when t left its segment). */
static const amx__cslot *slot_at(const amx_compressed_clip *c, uint32_t i, float t, amx__cslot *slots,
                                 amx__cslot *local)
{
    amx__cslot *slot = slots ? &slots[i] : local;
    if (!slots)
        reset_slots(local, 1);
    if (!(t >= slot->ta && t < slot->tb))
        seek(c, i, t, slot);
    return slot;
}

void amx_compressed_clip_sample(const amx_compressed_clip *clip, float time, amx_compressed_context *ctx,
                                amx_pose *pose)
{
    if (!clip || !pose || pose->bone_count != clip->bone_count || !isfinite(time))
        return;
    float t = clip_time(clip, time);
    write_static(clip, pose);
    amx__cslot *slots = ctx && ctx->clip == clip ? ctx->slots : NULL, local;
    uint32_t i = 0;
    for (; i < clip->rot_count; i++) {
        const amx__cslot *slot = slot_at(clip, i, t, slots, &local);
        float s = amx__cparam(t, slot->ta, slot->inv);
        pose->rotations[clip->channels[i].bone] = amx__cslerp(slot->a, slot->b, s);
    }
    for (; i < clip->channel_count; i++) {
        const amx__cslot *slot = slot_at(clip, i, t, slots, &local);
        float s = amx__cparam(t, slot->ta, slot->inv), v[4];
        amx__cinterp(AMX__CC_POS, slot->a, slot->b, s, v);
        write_value(pose, clip->channels[i].bone, clip->channels[i].channel, v);
    }
}
