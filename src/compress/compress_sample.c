/* Sampling of compressed clips (compress.h): the time wrapped or clamped,
 * static channels written, then per animated channel its segment of kept keys
 * (the context's decoded segment when the time is still inside it, else a
 * short forward walk or a binary search), decoded and interpolated (step
 * channels: held, a segment whose interpolation parameter is always 0).
 *
 * With a context (sample_context): the static image copied whole, one pass
 * over the segment times 4 channels at a time seeking only the channels whose
 * segment does not contain the time, the keys they need decoded together
 * (quantised rotations 4 at a time), then the rotations 4 at a time through
 * the kernels' nlerp (amx__kernel_nlerp4_lanes, a time per lane) and the
 * vectors in one loop, each channel written to its precomputed destination:
 * no branch on a channel's kind or mode outside the seeks. Without one (sample_alone): every channel searched and decoded, the
 * same scalar formulas. Both give the same bits (the 4-wide kernels do the
 * scalar operations in the same order; lanes at s = 0 or on a long arc are
 * redone with amx__cslerp). */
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

float amx_compressed_clip_frame_time(const amx_compressed_clip *clip, uint32_t frame)
{
    return clip && frame < clip->frame_count ? amx__cframe_time(clip, frame) : 0.0f;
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

static void reset_slots(const amx__cslots *x, uint32_t from, uint32_t to)
{
    for (uint32_t i = from; i < to; i++) {
        x->key[i] = UINT32_MAX;
        x->ta[i] = INFINITY; /* never contains a time */
        x->tb[i] = -INFINITY;
        x->inv[i] = 0.0f;
    }
}

/* Padding entries [from, to): always inside, parameter 0. */
static void pad_slots(const amx__cslots *x, uint32_t from, uint32_t to)
{
    amx_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
    for (uint32_t i = from; i < to; i++) {
        x->key[i] = UINT32_MAX;
        x->ta[i] = -INFINITY, x->tb[i] = INFINITY, x->inv[i] = 0.0f;
        x->a[i] = identity, x->b[i] = identity;
    }
}

/* Offsets of a context's arrays in its block. */
typedef struct context_layout {
    size_t ta, tb, inv, key, a, b, target, image_t, image_r, image_s, pending_rot, pending_other, size;
} context_layout;

static bool context_layout_of(uint32_t padded, uint32_t channels, uint32_t bones, context_layout *l)
{
    size_t off = sizeof(amx_compressed_context);
    size_t *floats[3] = {&l->ta, &l->tb, &l->inv};
    for (int k = 0; k < 3; k++)
        if (!amx__size_carve(&off, (size_t)padded * sizeof(float), 16, floats[k]))
            return false;
    return amx__size_carve(&off, (size_t)padded * sizeof(uint32_t), 16, &l->key) &&
           amx__size_carve(&off, (size_t)padded * sizeof(amx_quat), 16, &l->a) &&
           amx__size_carve(&off, (size_t)padded * sizeof(amx_quat), 16, &l->b) &&
           amx__size_carve(&off, (size_t)channels * sizeof(uint32_t), 16, &l->target) &&
           amx__size_carve(&off, (size_t)bones * sizeof(amx_vec3), 16, &l->image_t) &&
           amx__size_carve(&off, (size_t)bones * sizeof(amx_quat), 16, &l->image_r) &&
           amx__size_carve(&off, (size_t)bones * sizeof(amx_vec3), 16, &l->image_s) &&
           amx__size_carve(&off, 2u * (size_t)channels * sizeof(amx__cpending), 16, &l->pending_rot) &&
           amx__size_carve(&off, 2u * (size_t)channels * sizeof(amx__cpending), 16, &l->pending_other) &&
           (l->size = off, true);
}

static void write_static(const amx_compressed_clip *c, amx_pose *pose);

/* The static image: the rest pose, then the clip's REST and CONSTANT values
 * written over it (write_static), so that it holds what write_static writes. */
static void fill_image(const amx_compressed_clip *c, amx_compressed_context *ctx)
{
    amx_pose image = {c->bone_count, ctx->image_translations, ctx->image_rotations, ctx->image_scales, NULL};
    amx_pose_set_rest(&image, c->skeleton);
    write_static(c, &image);
    for (uint32_t i = 0; i < c->channel_count; i++) {
        const amx__cchannel *ch = &c->channels[i];
        ctx->target[i] = i < c->rot_count ? ch->bone : 2u * ch->bone + (ch->channel == AMX__CC_SCALE ? 1u : 0u);
    }
}

amx_result amx_compressed_context_create(const amx_compressed_clip *clip, const amx_allocator *allocator,
                                         amx_compressed_context **out)
{
    amx_allocator alloc;
    if (!clip || !out || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t padded = (clip->channel_count + 3u) & ~3u;
    context_layout l;
    if (padded < clip->channel_count || !context_layout_of(padded, clip->channel_count, clip->bone_count, &l))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, l.size, 16);
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    amx_compressed_context *ctx = (amx_compressed_context *)(void *)block;
    ctx->allocator = alloc;
    ctx->size = l.size;
    ctx->clip = clip;
    ctx->padded = padded;
    ctx->slots.ta = (float *)(void *)(block + l.ta);
    ctx->slots.tb = (float *)(void *)(block + l.tb);
    ctx->slots.inv = (float *)(void *)(block + l.inv);
    ctx->slots.key = (uint32_t *)(void *)(block + l.key);
    ctx->slots.a = (amx_quat *)(void *)(block + l.a);
    ctx->slots.b = (amx_quat *)(void *)(block + l.b);
    ctx->target = (uint32_t *)(void *)(block + l.target);
    ctx->image_translations = (amx_vec3 *)(void *)(block + l.image_t);
    ctx->image_rotations = (amx_quat *)(void *)(block + l.image_r);
    ctx->image_scales = (amx_vec3 *)(void *)(block + l.image_s);
    ctx->pending_rot = (amx__cpending *)(void *)(block + l.pending_rot);
    ctx->pending_other = (amx__cpending *)(void *)(block + l.pending_other);
    reset_slots(&ctx->slots, 0, clip->channel_count);
    pad_slots(&ctx->slots, clip->channel_count, padded);
    fill_image(clip, ctx);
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
        reset_slots(&ctx->slots, 0, ctx->clip->channel_count);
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

/* The key frames of one channel, for the kernels' segment search. */
typedef struct key_list {
    const amx_compressed_clip *clip;
    const amx__cchannel *ch;
} key_list;

static double key_list_frame(const void *keys, uint32_t k)
{
    const key_list *l = (const key_list *)keys;
    return (double)amx__ckey_frame(l->clip, l->ch, k);
}

/* The last frame f of the grid with time(f) <= t (begin <= t; time(0) =
 * begin): directly on a uniform grid (then corrected against the frame
 * times), else the kernels' binary search of the time table. Frame times do
 * not decrease, so for any key, time(key) <= t exactly when frame(key) <= f:
 * the channels search their frame numbers (integers) for this f, once per
 * sample, instead of comparing times. */
static uint32_t frame_at(const amx_compressed_clip *c, float t)
{
    uint32_t last = c->frame_count - 1u;
    if (c->times)
        return amx__kernel_search(c->times, amx__key_times_floats, 1u, c->frame_count, (double)t, true) - 1u;
    if (last == 0 || !(c->delta > 0.0))
        return 0;
    double u = ((double)t - (double)c->begin) / c->delta;
    uint32_t f = u <= 0.0 ? 0 : u >= (double)last ? last : (uint32_t)u;
    while (f > 0 && amx__cframe_time(c, f) > t)
        f--;
    while (f < last && amx__cframe_time(c, f + 1u) <= t)
        f++;
    return f;
}

/* frame_at(t), computed by the first seek_search of a sample that needs it. */
typedef struct frame_cache {
    float t;
    uint32_t frame; /* UINT32_MAX: not yet */
} frame_cache;

static uint32_t cached_frame(const amx_compressed_clip *c, frame_cache *fc)
{
    if (fc->frame == UINT32_MAX)
        fc->frame = frame_at(c, fc->t);
    return fc->frame;
}

/* Keys waiting to be decoded (the context's lists); NULL: decode at once. */
typedef struct queue {
    amx__cpending *rot, *other;
    uint32_t rot_count, other_count;
} queue;

/* Key k of channel i into *dst, now (q NULL) or queued: quantised rotations
 * on q->rot (decode_rotations4), the others on q->other. */
static void decode_key(const amx_compressed_clip *c, uint32_t i, uint32_t k, amx_quat *dst, queue *q)
{
    if (!q) {
        amx__cdecode(c, i, k, &dst->x);
        return;
    }
    amx__cpending p = {i, k, dst};
    if (i < c->rot_count && c->channels[i].mode == AMX__CM_QUANT)
        q->rot[q->rot_count++] = p;
    else
        q->other[q->other_count++] = p;
}

/* The last key k of non-dense channel ch with frame(k) <= f (frame(0) = 0,
 * frame(last) = F - 1): from the guess g = f last / (F - 1) (keys spread
 * evenly), steps of 1, 2, 4, ... away from it until [lo, hi) brackets the
 * answer (frame(lo) <= f, hi = last + 1 or frame(hi) > f), then the kernels'
 * binary search of the bracket. The same key as a search of every key, in
 * O(log distance from the guess) reads of nearby frame numbers, so random
 * access stays about flat in clip length. */
static uint32_t key_near_guess(const amx_compressed_clip *c, const amx__cchannel *ch, uint32_t f)
{
    uint32_t last = ch->key_count - 1u, frames = c->frame_count - 1u, step = 1u, lo, hi;
    uint32_t g = frames > 0 ? (uint32_t)((uint64_t)(f < frames ? f : frames) * last / frames) : 0u;
    if (amx__ckey_frame(c, ch, g) <= f) {
        lo = g, hi = g + 1u;
        while (hi <= last && amx__ckey_frame(c, ch, hi) <= f) {
            lo = hi;
            hi = last + 1u - hi > step ? hi + step : last + 1u;
            step *= 2u;
        }
    } else { /* g >= 1: frame(0) = 0 <= f */
        hi = g, lo = g - 1u;
        while (amx__ckey_frame(c, ch, lo) > f) {
            hi = lo;
            lo = lo > step ? lo - step : 0u;
            step *= 2u;
        }
    }
    key_list keys = {c, ch};
    return amx__kernel_search(&keys, key_list_frame, lo + 1u, hi, (double)f, true) - 1u;
}

/* Points entry j of x at channel i's segment containing t = fc->t (begin <=
 * t <= end): its last key k with frame(k) <= f = frame_at(t) (the same key
 * as time(k) <= t): directly for a dense channel (key k at frame k), else
 * from the entry's segment when t is past it, FORWARD_STEPS forward steps
 * then a binary search (amx__kernel_seek), or key_near_guess, on the frame
 * numbers. Key a is the old key b when the
 * segment is the next one (not decoded again); the keys to decode go through
 * decode_key (q). */
#if defined(__GNUC__)
__attribute__((noinline)) /* off the forward path's code (seek) */
#endif
static void seek_search(const amx_compressed_clip *c, uint32_t i, frame_cache *fc, const amx__cslots *x,
                        uint32_t j, queue *q)
{
    const amx__cchannel *ch = &c->channels[i];
    uint32_t last = ch->key_count - 1u, k, old = x->key[j], f = cached_frame(c, fc);
    float t = fc->t;
    key_list keys = {c, ch};
    if (ch->dense)
        k = f < last ? f : last;
    else if (old != UINT32_MAX && old < last && t >= x->tb[j])
        k = amx__kernel_seek(&keys, key_list_frame, old + 1u, last, (double)f, FORWARD_STEPS);
    else
        k = key_near_guess(c, ch, f);
    bool hold = k == last || ch->hold; /* s = 0: key a until tb */
    if (!ch->hold && old != UINT32_MAX && old + 1u == k && old < last)
        x->a[j] = x->b[j]; /* key k was the old segment's b (decoded, or queued before it) */
    else
        decode_key(c, i, k, &x->a[j], hold ? NULL : q); /* a hold copies key a to b below */
    x->key[j] = k;
    x->ta[j] = key_time(c, ch, k);
    if (hold) {
        x->b[j] = x->a[j];
        x->tb[j] = k == last ? INFINITY : key_time(c, ch, k + 1u);
        x->inv[j] = 0.0f;
        return;
    }
    decode_key(c, i, k + 1u, &x->b[j], q);
    x->tb[j] = key_time(c, ch, k + 1u);
    x->inv[j] = 1.0f / (x->tb[j] - x->ta[j]);
}

/* seek_search, with forward playback's common case first: t in the next
 * segment, what seek_search does then (amx__kernel_seek stops at old + 1,
 * whose time the entry holds as tb) without its searches. */
static inline void seek(const amx_compressed_clip *c, uint32_t i, frame_cache *fc, const amx__cslots *x, uint32_t j,
                        queue *q)
{
    float t = fc->t;
    const amx__cchannel *ch = &c->channels[i];
    uint32_t old = x->key[j];
    if (old != UINT32_MAX && old + 2u < ch->key_count && !ch->hold && t >= x->tb[j]) {
        float next = key_time(c, ch, old + 2u), ta = x->tb[j];
        if (t < next) {
            x->a[j] = x->b[j];
            x->key[j] = old + 1u;
            x->ta[j] = ta;
            x->tb[j] = next;
            x->inv[j] = 1.0f / (next - ta);
            decode_key(c, i, old + 2u, &x->b[j], q);
            return;
        }
    }
    seek_search(c, i, fc, x, j, q);
}

/* Decodes the queued keys: quantised rotations 4 at a time (the scalar
 * decode's operations lane by lane, amx__cdecode_codes: relative x, y, z =
 * min + code step, w = sqrt(1 - n2) when n2 < 1 else 0, q = ref r, q / |q|;
 * a lane with |q|^2 not > 0 is decoded again by the scalar), the others with
 * amx__cdecode. */
static void decode_queue(const amx_compressed_clip *c, const queue *q)
{
    uint32_t n = 0;
#if AMX__SIMD
    for (; n + 4u <= q->rot_count; n += 4) {
        const amx__cpending *p = &q->rot[n];
        float rel[4][3];
        amx_quat refs[4];
        for (uint32_t lane = 0; lane < 4; lane++) {
            const amx__cchannel *ch = &c->channels[p[lane].channel];
            uint32_t codes[3];
            amx__ccodes_n(c, ch, p[lane].key, 3, codes); /* quantised rotations: 3 components */
            for (unsigned m = 0; m < 3; m++)
                rel[lane][m] = ch->min[m] + (float)codes[m] * ch->step[m];
            refs[lane] = c->refs[p[lane].channel];
        }
        amx__v4 g[4], r[4], out[4];
        for (unsigned m = 0; m < 3; m++) /* in registers: no store-forwarding stall */
            r[m] = amx__v4_set4(rel[0][m], rel[1][m], rel[2][m], rel[3][m]);
        amx__v4 n2 = amx__v4_add(amx__v4_add(amx__v4_mul(r[0], r[0]), amx__v4_mul(r[1], r[1])), amx__v4_mul(r[2], r[2]));
        amx__v4 one = amx__v4_set1(1.0f);
        r[3] = amx__v4_and(amx__v4_lt(n2, one), amx__v4_sqrt(amx__v4_sub(one, n2))); /* NaN lanes masked to 0 */
        amx__v4_load_quat4(refs, &g[0], &g[1], &g[2], &g[3]);
        amx__kernel_quat_mul4(g, r, out);
        int redo = amx__v4_movemask(amx__v4_gt(amx__kernel_quat_normalize4(out), amx__v4_zero())) ^ 0xF;
        amx_quat four[4] = {{0.0f, 0.0f, 0.0f, 1.0f}}; /* written by the store; initialised for the analyzer */
        AMX__V4_STORE_QUAT4(four, 0, out[0], out[1], out[2], out[3]);
        for (uint32_t lane = 0; lane < 4; lane++)
            *p[lane].dst = four[lane];
        for (uint32_t lane = 0; redo; lane++, redo >>= 1)
            if (redo & 1)
                amx__cdecode(c, p[lane].channel, p[lane].key, &p[lane].dst->x);
    }
#endif
    for (; n < q->rot_count; n++)
        amx__cdecode(c, q->rot[n].channel, q->rot[n].key, &q->rot[n].dst->x);
    for (uint32_t m = 0; m < q->other_count; m++) {
        const amx__cpending *p = &q->other[m];
        const amx__cchannel *ch = &c->channels[p->channel];
        if (ch->mode != AMX__CM_QUANT || p->channel < c->rot_count) {
            amx__cdecode(c, p->channel, p->key, &p->dst->x);
            continue;
        }
        /* a quantised vector: amx__cdecode_codes' min + code step, written whole
         * (not through a buffer of partial writes: no store-forwarding stall) */
        uint32_t codes[3];
        amx__ccodes_n(c, ch, p->key, 3, codes);
        amx_quat v = {ch->min[0] + (float)codes[0] * ch->step[0], ch->min[1] + (float)codes[1] * ch->step[1],
                      ch->min[2] + (float)codes[2] * ch->step[2], 0.0f};
        *p->dst = v;
    }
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

/* Without a context: the static channels, then every animated channel
 * searched, decoded and interpolated on its own (one local entry). */
static void sample_alone(const amx_compressed_clip *c, float t, amx_pose *pose)
{
    float ta, tb, inv;
    uint32_t key;
    amx_quat a, b;
    amx__cslots local = {&ta, &tb, &inv, &key, &a, &b};
    frame_cache fc = {t, UINT32_MAX};
    write_static(c, pose);
    for (uint32_t i = 0; i < c->channel_count; i++) {
        reset_slots(&local, 0, 1);
        seek_search(c, i, &fc, &local, 0, NULL);
        float s = amx__cparam(t, ta, inv), v[4];
        amx__cinterp(c->channels[i].channel, &a.x, &b.x, s, v);
        write_value(pose, c->channels[i].bone, c->channels[i].channel, v);
    }
}

/* Every entry's segment made to contain t (seek where it does not: forward
 * playback touches only the channels whose segment ended), then the new keys
 * decoded (decode_queue). */
static void seek_all(const amx_compressed_clip *c, float t, amx_compressed_context *ctx)
{
    const amx__cslots *x = &ctx->slots;
    queue q = {ctx->pending_rot, ctx->pending_other, 0, 0};
    frame_cache fc = {t, UINT32_MAX};
#if AMX__SIMD
    amx__v4 t4 = amx__v4_set1(t);
    for (uint32_t i = 0; i < ctx->padded; i += 4) {
        amx__v4 inside = amx__v4_andnot(amx__v4_lt(t4, amx__v4_load(&x->ta[i])), amx__v4_lt(t4, amx__v4_load(&x->tb[i])));
        int outside = amx__v4_movemask(inside) ^ 0xF;
        for (uint32_t lane = 0; outside; lane++, outside >>= 1)
            if (outside & 1)
                seek(c, i + lane, &fc, x, i + lane, &q); /* padding lanes are always inside */
    }
#else
    for (uint32_t i = 0; i < c->channel_count; i++)
        if (!(t >= x->ta[i] && t < x->tb[i]))
            seek(c, i, &fc, x, i, &q);
#endif
    decode_queue(c, &q);
}

/* The rotation channels [0, rot_count) at t, 4 at a time (parameters
 * amx__cparam4, the kernels' nlerp with a time per lane); lanes at s = 0
 * (key a itself) or on a long arc are amx__cslerp's. The parameters are
 * computed here, not stored by seek_all: vector loads of the times a seek has
 * just written one by one would stall store forwarding. */
static void sample_rotations(const amx_compressed_clip *c, const amx_compressed_context *ctx, float t,
                             amx_pose *pose)
{
    const amx__cslots *x = &ctx->slots;
    const amx_quat *a = x->a, *b = x->b;
    const uint32_t *bone = ctx->target;
    uint32_t i = 0;
#if AMX__SIMD
    amx__v4 t4 = amx__v4_set1(t);
    for (; i + 4u <= c->rot_count; i += 4) {
        amx_quat four[4] = {{0.0f, 0.0f, 0.0f, 1.0f}}; /* written by the kernel; initialised for the analyzer */
        amx__v4 s4 = amx__cparam4(t4, amx__v4_load(&x->ta[i]), amx__v4_load(&x->inv[i]));
        int redo = amx__kernel_nlerp4_lanes(&a[i], &b[i], s4, amx__kernel_nlerp_shape4(s4), four) |
                   (amx__v4_movemask(amx__v4_gt(s4, amx__v4_zero())) ^ 0xF);
        for (uint32_t lane = 0; redo; lane++, redo >>= 1)
            if (redo & 1)
                four[lane] = amx__cslerp(&a[i + lane].x, &b[i + lane].x, amx__cparam(t, x->ta[i + lane], x->inv[i + lane]));
        for (uint32_t lane = 0; lane < 4; lane++)
            pose->rotations[bone[i + lane]] = four[lane];
    }
#endif
    for (; i < c->rot_count; i++)
        pose->rotations[bone[i]] = amx__cslerp(&a[i].x, &b[i].x, amx__cparam(t, x->ta[i], x->inv[i]));
}

/* The vector channels [rot_count, channel_count) at t: a + (b - a) s to
 * translations or scales (target[i] = 2 bone + 1 for a scale). */
static void sample_vectors(const amx_compressed_clip *c, const amx_compressed_context *ctx, float t,
                           amx_pose *pose)
{
    const amx__cslots *x = &ctx->slots;
    const amx_quat *a = x->a, *b = x->b;
    amx_vec3 *const dst[2] = {pose->translations, pose->scales};
    for (uint32_t i = c->rot_count; i < c->channel_count; i++) {
        uint32_t target = ctx->target[i];
        amx_vec3 *v = &dst[target & 1u][target >> 1];
        float s = amx__cparam(t, x->ta[i], x->inv[i]);
        v->x = a[i].x + (b[i].x - a[i].x) * s;
        v->y = a[i].y + (b[i].y - a[i].y) * s;
        v->z = a[i].z + (b[i].z - a[i].z) * s;
    }
}

static void sample_context(const amx_compressed_clip *c, float t, amx_compressed_context *ctx, amx_pose *pose)
{
    memcpy(pose->translations, ctx->image_translations, c->bone_count * sizeof(amx_vec3));
    memcpy(pose->rotations, ctx->image_rotations, c->bone_count * sizeof(amx_quat));
    memcpy(pose->scales, ctx->image_scales, c->bone_count * sizeof(amx_vec3));
    seek_all(c, t, ctx);
    sample_rotations(c, ctx, t, pose);
    sample_vectors(c, ctx, t, pose);
}

void amx_compressed_clip_sample(const amx_compressed_clip *clip, float time, amx_compressed_context *ctx,
                                amx_pose *pose)
{
    if (!clip || !pose || pose->bone_count != clip->bone_count || !isfinite(time))
        return;
    float t = clip_time(clip, time);
    if (ctx && ctx->clip == clip)
        sample_context(clip, t, ctx, pose);
    else
        sample_alone(clip, t, pose);
}
