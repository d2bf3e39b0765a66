/* Clips bound to a skeleton and their batched sampling (pose.h).
 *
 * Sampling = one segment search per distinct timeline (forward cursor, else
 * binary search), then a tight loop over the bones interpolating every LINEAR
 * track on its timeline's segment; other tracks go through amx_track_eval.
 * The segment and its parameter are computed exactly as track_eval.c does for
 * a non-looping track (in double), so vectors on their own timeline are
 * bit-identical to it.
 *
 * Merged timelines (the default, pose.h): when the LINEAR tracks have several
 * distinct key timelines, the clip keeps one timeline, the union of their key
 * times, and stores every track at every union time: its own key where it has
 * one, else amx_track_eval there (a point of the original segment: exact for
 * vectors up to rounding, the double-precision slerp for rotations). */
#include <stdio.h>
#include <string.h>

#include "pose/pose_internal.h"
#include "skeleton/skeleton_internal.h"
#include "kernel/kernel_segment.h"
#include "track/track_internal.h"

#define NAME_CAPACITY 256

static const char *const channel_suffix[3] = {"pos", "rotquat", "scale"};
static const amx_type channel_type[3] = {AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_VEC3};

/* The animation's track for bone b, channel c, or NULL. */
static amx_result find_track(const amx_skeleton *s, const amx_animation *a, const char *prefix, uint32_t b,
                             int c, const amx_track **out, amx_error *err)
{
    char name[NAME_CAPACITY];
    int n = snprintf(name, sizeof name, "%s%s.%s", prefix ? prefix : "", s->bones[b].name, channel_suffix[c]);
    if (n < 0 || (size_t)n >= sizeof name)
        return amx__fail(err, AMX_ERR_LIMIT, "bone %u '%s': channel name too long", (unsigned)b,
                         s->bones[b].name);
    uint32_t index;
    *out = NULL;
    if (amx_animation_find_track(a, name, &index) != AMX_OK)
        return AMX_OK;
    const amx_track *t = amx_animation_track(a, index);
    if (t->type != channel_type[c])
        return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "track '%s': type %s, expected %s", name,
                         amx_type_name(t->type), amx_type_name(channel_type[c]));
    *out = t;
    return AMX_OK;
}

static bool is_fast(const amx_track *t)
{
    return t->kind == AMX_TRACK_KIND_LINEAR && !t->loop && t->key_count >= 1;
}

/* Index of the timeline with t's key times, added when new. */
static uint32_t timeline_of(amx_pose_clip *clip, const amx_track *t)
{
    for (uint32_t i = 0; i < clip->timeline_count; i++) {
        const amx__pose_timeline *tl = &clip->timelines[i];
        if (tl->key_count == t->key_count &&
            (tl->times == t->times || memcmp(tl->times, t->times, t->key_count * sizeof(float)) == 0))
            return i;
    }
    amx__pose_timeline *tl = &clip->timelines[clip->timeline_count];
    memset(tl, 0, sizeof *tl);
    tl->times = t->times;
    tl->key_count = t->key_count;
    return clip->timeline_count++;
}

static void bind_channel(amx_pose_clip *clip, amx__pose_channel *ch, const amx_track *t, uint32_t *generic)
{
    ch->track = t;
    if (!t) {
        ch->mode = AMX__POSE_REST;
        ch->index = 0;
    } else if (is_fast(t)) {
        ch->mode = AMX__POSE_LINEAR;
        ch->index = timeline_of(clip, t);
    } else {
        ch->mode = AMX__POSE_GENERIC;
        ch->index = (*generic)++;
    }
}

/* Bytes of the rows block: the merged key times (merged_keys floats, 0 when
 * not merged), per timeline its bone lists and rows, the GENERIC list, then per
 * kind the REST bones and values (counts from the clip). */
static bool rows_layout(const amx_pose_clip *clip, const amx__pose_timeline *timelines, uint32_t timeline_count,
                        uint32_t merged_keys, size_t *total)
{
    static const size_t row_bytes[3] = {sizeof(amx_vec3), sizeof(amx_quat), sizeof(amx_vec3)};
    size_t off = 0, start, bytes;
    if (!amx__size_carve(&off, (size_t)merged_keys * sizeof(float), _Alignof(float), &start))
        return false;
    for (uint32_t i = 0; i < timeline_count; i++) {
        const amx__pose_timeline *tl = &timelines[i];
        for (int c = 0; c < 3; c++)
            if (!amx__size_mad(tl->counts[c], sizeof(uint32_t), 0, &bytes) ||
                !amx__size_carve(&off, bytes, _Alignof(uint32_t), &start))
                return false;
        for (int c = 0; c < 3; c++)
            if (!amx__size_mad((size_t)tl->key_count * tl->counts[c], row_bytes[c], 0, &bytes) ||
                !amx__size_carve(&off, bytes, 16, &start))
                return false;
    }
    if (!amx__size_mad(clip->other_count, sizeof(uint32_t), 0, &bytes) ||
        !amx__size_carve(&off, bytes, _Alignof(uint32_t), &start))
        return false;
    for (int c = 0; c < 3; c++)
        if (!amx__size_carve(&off, (size_t)clip->rest_counts[c] * sizeof(uint32_t), _Alignof(uint32_t), &start) ||
            !amx__size_carve(&off, (size_t)clip->rest_counts[c] * row_bytes[c], 16, &start))
            return false;
    *total = off > 0 ? off : 1;
    return true;
}

/* Points the timelines' arrays into the rows block (same walk as rows_layout). */
static void carve_rows(amx_pose_clip *clip, uint32_t merged_keys, unsigned char *block)
{
    static const size_t row_bytes[3] = {sizeof(amx_vec3), sizeof(amx_quat), sizeof(amx_vec3)};
    size_t off = 0, start;
    (void)amx__size_carve(&off, (size_t)merged_keys * sizeof(float), _Alignof(float), &start);
    for (uint32_t i = 0; i < clip->timeline_count; i++) {
        amx__pose_timeline *tl = &clip->timelines[i];
        for (int c = 0; c < 3; c++) {
            (void)amx__size_carve(&off, tl->counts[c] * sizeof(uint32_t), _Alignof(uint32_t), &start);
            tl->bones[c] = (uint32_t *)(void *)(block + start);
        }
        (void)amx__size_carve(&off, (size_t)tl->key_count * tl->counts[0] * sizeof(amx_vec3), 16, &start);
        tl->pos_rows = (amx_vec3 *)(void *)(block + start);
        (void)amx__size_carve(&off, (size_t)tl->key_count * tl->counts[1] * sizeof(amx_quat), 16, &start);
        tl->rot_rows = (amx_quat *)(void *)(block + start);
        (void)amx__size_carve(&off, (size_t)tl->key_count * tl->counts[2] * sizeof(amx_vec3), 16, &start);
        tl->scale_rows = (amx_vec3 *)(void *)(block + start);
    }
    (void)amx__size_carve(&off, clip->other_count * sizeof(uint32_t), _Alignof(uint32_t), &start);
    clip->others = (uint32_t *)(void *)(block + start);
    void *values[3];
    for (int c = 0; c < 3; c++) {
        (void)amx__size_carve(&off, clip->rest_counts[c] * sizeof(uint32_t), _Alignof(uint32_t), &start);
        clip->rest_bones[c] = (uint32_t *)(void *)(block + start);
        (void)amx__size_carve(&off, clip->rest_counts[c] * row_bytes[c], 16, &start);
        values[c] = block + start;
    }
    clip->rest_pos = (amx_vec3 *)values[0];
    clip->rest_rot = (amx_quat *)values[1];
    clip->rest_scale = (amx_vec3 *)values[2];
}

/* Copies every LINEAR channel's keys into its timeline's rows (channels in
 * bone order) and lists the other channels. counts[] are rebuilt here. */
static void fill_rows(amx_pose_clip *clip)
{
    uint32_t others = 0, rests[3] = {0, 0, 0};
    for (uint32_t i = 0; i < clip->timeline_count; i++)
        clip->timelines[i].counts[0] = clip->timelines[i].counts[1] = clip->timelines[i].counts[2] = 0;
    for (uint32_t ci = 0; ci < 3u * clip->bone_count; ci++) {
        const amx__pose_channel *ch = &clip->channels[ci];
        const amx_bone_desc *bone = &clip->skeleton->bones[ci / 3u];
        uint32_t kind = ci % 3u;
        if (ch->mode == AMX__POSE_GENERIC) {
            clip->others[others++] = ci;
            continue;
        }
        if (ch->mode == AMX__POSE_REST) {
            uint32_t j = rests[kind]++;
            clip->rest_bones[kind][j] = ci / 3u;
            if (kind == AMX__POSE_POS)
                clip->rest_pos[j] = bone->pos;
            else if (kind == AMX__POSE_ROT)
                clip->rest_rot[j] = bone->rot;
            else
                clip->rest_scale[j] = bone->scale;
            continue;
        }
        amx__pose_timeline *tl = &clip->timelines[ch->index];
        uint32_t j = tl->counts[kind]++;
        tl->bones[kind][j] = ci / 3u;
    }
    for (uint32_t i = 0; i < clip->timeline_count; i++)
        for (int c = 0; c < 3; c++) {
            amx__pose_timeline *tl = &clip->timelines[i];
            bool dense = true;
            for (uint32_t j = 0; j < tl->counts[c] && dense; j++)
                dense = tl->bones[c][j] == j;
            tl->dense[c] = dense;
        }
    for (uint32_t ci = 0; ci < 3u * clip->bone_count; ci++) {
        const amx__pose_channel *ch = &clip->channels[ci];
        if (ch->mode != AMX__POSE_LINEAR)
            continue;
        amx__pose_timeline *tl = &clip->timelines[ch->index];
        uint32_t kind = ci % 3u, stride = tl->counts[kind], j = 0, own = 0;
        while (tl->bones[kind][j] != ci / 3u) /* build time only */
            j++;
        const amx_track *t = ch->track;
        for (uint32_t k = 0; k < tl->key_count; k++) {
            /* The track's own key at this time, else its value there (merged timelines only). */
            while (own < t->key_count && t->times[own] < tl->times[k])
                own++;
            amx_value v;
            memset(&v, 0, sizeof v);
            bool key = own < t->key_count && t->times[own] == tl->times[k];
            if (!key && amx_track_eval(t, tl->times[k], NULL, &v) != AMX_OK) {
                key = true; /* not reached: key times are finite */
                own = own < t->key_count ? own : t->key_count - 1;
            }
            size_t at = (size_t)k * stride + j;
            if (kind == AMX__POSE_ROT)
                tl->rot_rows[at] = key ? t->keys.q[own] : v.as.q;
            else if (kind == AMX__POSE_POS)
                tl->pos_rows[at] = key ? t->keys.v3[own] : v.as.v3;
            else
                tl->scale_rows[at] = key ? t->keys.v3[own] : v.as.v3;
        }
    }
}

/* The union of the timelines' key times in increasing order into out (NULL:
 * only counted); UINT32_MAX when it has more than cap times. A k-way merge of
 * the sorted time arrays, O(union * timelines), bounded by the cap. */
static uint32_t union_times(amx_pose_clip *clip, uint32_t cap, float *out)
{
    uint32_t count = 0;
    for (uint32_t i = 0; i < clip->timeline_count; i++)
        clip->timelines[i].walk = 0;
    for (;;) {
        bool any = false;
        float m = 0.0f;
        for (uint32_t i = 0; i < clip->timeline_count; i++) {
            const amx__pose_timeline *tl = &clip->timelines[i];
            if (tl->walk < tl->key_count && (!any || tl->times[tl->walk] < m))
                m = tl->times[tl->walk], any = true;
        }
        if (!any)
            return count;
        if (count == cap)
            return UINT32_MAX;
        if (out)
            out[count] = m;
        count++;
        for (uint32_t i = 0; i < clip->timeline_count; i++) { /* strictly increasing times: one step at most */
            amx__pose_timeline *tl = &clip->timelines[i];
            if (tl->walk < tl->key_count && tl->times[tl->walk] == m)
                tl->walk++;
        }
    }
}

/* Keys of the merged timeline (0: keep the timelines): the union's size when
 * its rows take at most `growth` times the bytes of the separate rows. */
static uint32_t merged_key_count(amx_pose_clip *clip, uint32_t growth)
{
    static const double row_bytes[3] = {sizeof(amx_vec3), sizeof(amx_quat), sizeof(amx_vec3)};
    if (growth == 0 || clip->timeline_count < 2)
        return 0;
    double separate = 0.0, per_key = 0.0;
    for (uint32_t i = 0; i < clip->timeline_count; i++)
        for (int c = 0; c < 3; c++) {
            separate += (double)clip->timelines[i].key_count * (double)clip->timelines[i].counts[c] * row_bytes[c];
            per_key += (double)clip->timelines[i].counts[c] * row_bytes[c];
        }
    double cap = floor((double)growth * separate / per_key);
    uint32_t n = union_times(clip, cap < 4294967294.0 ? (uint32_t)cap : 4294967294u, NULL);
    return n == UINT32_MAX ? 0 : n;
}

/* Counts per timeline and kind, the others, the merge decision, then the rows
 * block. Merging replaces the timelines by one (index 0) whose times are the
 * union, stored at the front of the rows block. */
static amx_result bake_rows(amx_pose_clip *clip, uint32_t growth, amx_error *err)
{
    clip->other_count = 0;
    for (uint32_t ci = 0; ci < 3u * clip->bone_count; ci++) {
        const amx__pose_channel *ch = &clip->channels[ci];
        if (ch->mode == AMX__POSE_LINEAR)
            clip->timelines[ch->index].counts[ci % 3u]++;
        else if (ch->mode == AMX__POSE_REST)
            clip->rest_counts[ci % 3u]++;
        else
            clip->other_count++;
    }
    uint32_t merged = merged_key_count(clip, growth);
    amx__pose_timeline one;
    memset(&one, 0, sizeof one);
    one.key_count = merged;
    for (uint32_t i = 0; merged && i < clip->timeline_count; i++)
        for (int c = 0; c < 3; c++)
            one.counts[c] += clip->timelines[i].counts[c];
    size_t size;
    bool sized = merged ? rows_layout(clip, &one, 1, merged, &size)
                        : rows_layout(clip, clip->timelines, clip->timeline_count, 0, &size);
    if (!sized)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_pose_clip_create: size overflow");
    unsigned char *block = (unsigned char *)amx__alloc(&clip->allocator, size, 16);
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_pose_clip_create: out of memory");
    clip->rows_block = block;
    clip->rows_size = size;
    if (merged) {
        float *times = (float *)(void *)block;
        (void)union_times(clip, merged, times);
        uint32_t dropped = clip->timeline_count - 1;
        one.times = times;
        clip->timelines[0] = one;
        clip->timeline_count = 1;
        clip->cursor_count -= dropped;
        for (uint32_t ci = 0; ci < 3u * clip->bone_count; ci++) {
            amx__pose_channel *ch = &clip->channels[ci];
            if (ch->mode == AMX__POSE_LINEAR)
                ch->index = 0;
            else if (ch->mode == AMX__POSE_GENERIC)
                ch->index -= dropped;
        }
    }
    carve_rows(clip, merged, block);
    fill_rows(clip);
    return AMX_OK;
}

amx_result amx_pose_clip_create(const amx_skeleton *skeleton, const amx_animation *animation, const char *prefix,
                                const amx_allocator *allocator, amx_pose_clip **out, amx_error *err)
{
    amx_pose_clip_options options;
    memset(&options, 0, sizeof options);
    options.prefix = prefix;
    return amx_pose_clip_create_with_options(skeleton, animation, &options, allocator, out, err);
}

amx_result amx_pose_clip_create_with_options(const amx_skeleton *skeleton, const amx_animation *animation,
                                             const amx_pose_clip_options *options, const amx_allocator *allocator,
                                             amx_pose_clip **out, amx_error *err)
{
    amx_allocator alloc;
    if (!skeleton || !animation || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_pose_clip_create: NULL argument");
    if (options && (options->flags & ~AMX_POSE_CLIP_SEPARATE_TIMELINES) != 0)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_pose_clip_create: unknown flags 0x%x",
                         (unsigned)options->flags);
    const char *prefix = options ? options->prefix : NULL;
    uint32_t growth = options && (options->flags & AMX_POSE_CLIP_SEPARATE_TIMELINES) ? 0u
                      : options && options->max_merge_growth > 0 ? options->max_merge_growth
                                                                  : AMX_POSE_CLIP_DEFAULT_MERGE_GROWTH;
    size_t n = (size_t)skeleton->bone_count * 3u, offset = sizeof(amx_pose_clip), tl_off, ch_off, bytes;
    if (!amx__size_mad(n, sizeof(amx__pose_timeline), 0, &bytes) ||
        !amx__size_carve(&offset, bytes, _Alignof(amx__pose_timeline), &tl_off) ||
        !amx__size_mad(n, sizeof(amx__pose_channel), 0, &bytes) ||
        !amx__size_carve(&offset, bytes, _Alignof(amx__pose_channel), &ch_off))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_pose_clip_create: size overflow");
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, offset, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "amx_pose_clip_create: out of memory");
    amx_pose_clip *clip = (amx_pose_clip *)block;
    memset(clip, 0, sizeof *clip);
    clip->allocator = alloc;
    clip->block_size = offset;
    clip->skeleton = skeleton;
    clip->bone_count = skeleton->bone_count;
    clip->timelines = (amx__pose_timeline *)(block + tl_off);
    clip->channels = (amx__pose_channel *)(block + ch_off);
    uint32_t generic = 0;
    for (uint32_t b = 0; b < skeleton->bone_count; b++) {
        for (int c = 0; c < 3; c++) {
            const amx_track *t = NULL;
            amx_result r = find_track(skeleton, animation, prefix, b, c, &t, err);
            if (r != AMX_OK) {
                amx__free(&alloc, block, offset);
                return r;
            }
            bind_channel(clip, &clip->channels[3u * b + (uint32_t)c], t, &generic);
        }
    }
    /* Generic cursors follow the timeline cursors. */
    for (size_t i = 0; i < n; i++)
        if (clip->channels[i].mode == AMX__POSE_GENERIC)
            clip->channels[i].index += clip->timeline_count;
    clip->cursor_count = clip->timeline_count + generic;
    amx_result r = bake_rows(clip, growth, err);
    if (r != AMX_OK) {
        amx__free(&alloc, block, offset);
        return r;
    }
    *out = clip;
    return AMX_OK;
}

void amx_pose_clip_free(amx_pose_clip *clip)
{
    if (!clip)
        return;
    amx_allocator alloc = clip->allocator;
    amx__free(&alloc, clip->rows_block, clip->rows_size);
    amx__free(&alloc, clip, clip->block_size);
}

uint32_t amx_pose_clip_bone_count(const amx_pose_clip *clip) { return clip ? clip->bone_count : 0u; }
uint32_t amx_pose_clip_cursor_count(const amx_pose_clip *clip) { return clip ? clip->cursor_count : 0u; }
uint32_t amx_pose_clip_timeline_count(const amx_pose_clip *clip) { return clip ? clip->timeline_count : 0u; }
size_t amx_pose_clip_size(const amx_pose_clip *clip) { return clip ? clip->block_size + clip->rows_size : 0u; }

/* ---- sampling ---- */

/* Segment of a non-looping track at w (track_eval.c's locate): keys a, b and
 * parameter s; a hold of key k is a = b = k, s = 0. */
static void locate(const amx__pose_timeline *tl, double w, amx_track_cursor *cursor, uint32_t *a, float *s)
{
    uint32_t last = tl->key_count - 1;
    *s = 0.0f;
    if (last == 0 || w < (double)tl->times[0]) {
        *a = 0;
        return;
    }
    if (w >= (double)tl->times[last]) {
        *a = last;
        return;
    }
    uint32_t k = amx__kernel_find_segment(tl->times, tl->key_count, w, cursor);
    *a = k;
    *s = amx__kernel_segment_param(tl->times, k, w);
}

/* dst[bones[j]] = lerp(row_a[j], row_b[j], s) for every channel of a kind
 * (row_b NULL: a hold, dst = row_a). Formula of track_eval.c: a + (b - a) s.
 * Dense rows are one flat float loop (vectorised by the compiler). */
static void lerp_rows(const amx_vec3 *row_a, const amx_vec3 *row_b, float s, const uint32_t *bones, uint32_t n,
                      bool dense, amx_vec3 *dst)
{
    if (!row_b) {
        if (dense)
            memcpy(dst, row_a, n * sizeof *dst);
        else
            for (uint32_t j = 0; j < n; j++)
                dst[bones[j]] = row_a[j];
        return;
    }
    if (dense) {
        const float *a = &row_a[0].x, *b = &row_b[0].x;
        float *o = &dst[0].x;
        for (size_t i = 0; i < 3u * (size_t)n; i++)
            o[i] = a[i] + (b[i] - a[i]) * s;
        return;
    }
    for (uint32_t j = 0; j < n; j++)
        dst[bones[j]] = amx__kernel_lerp3(row_a[j], row_b[j], s);
}

/* dst[bones[j]] = amx__kernel_slerp(row_a[j], row_b[j], s); with simd, four
 * channels at a time through the SSE2 / NEON nlerp (identical results), written in
 * place for dense rows, else through a 4-entry buffer. */
static void slerp_rows(const amx_quat *row_a, const amx_quat *row_b, float s, const uint32_t *bones, uint32_t n,
                       bool dense, bool simd, amx_quat *dst)
{
    uint32_t j = 0;
    if (!row_b) {
        if (dense)
            memcpy(dst, row_a, n * sizeof *dst);
        else
            for (; j < n; j++)
                dst[bones[j]] = row_a[j];
        return;
    }
#if AMX__SIMD
    float c = amx__kernel_nlerp_shape(s);
    for (; simd && j + 4 <= n; j += 4) {
        amx_quat four[4] = {{0.0f, 0.0f, 0.0f, 1.0f}}; /* written by amx__kernel_nlerp4; initialised for the analyzer */
        amx_quat *out = dense ? &dst[j] : four;
        int slow = amx__kernel_nlerp4(&row_a[j], &row_b[j], s, c, out);
        for (uint32_t lane = 0; slow && lane < 4; lane++)
            if (slow & (1 << lane))
                out[lane] = amx__kernel_slerp_at(&row_a[j + lane].x, &row_b[j + lane].x, s);
        if (!dense)
            for (uint32_t lane = 0; lane < 4; lane++)
                dst[bones[j + lane]] = four[lane];
    }
#else
    (void)simd;
#endif
    for (; j < n; j++)
        dst[bones[j]] = amx__kernel_slerp_at(&row_a[j].x, &row_b[j].x, s);
}

/* Every channel of one timeline at w. */
static void sample_timeline(const amx__pose_timeline *tl, double w, amx_track_cursor *cursor, bool simd,
                            amx_pose *pose)
{
    uint32_t k;
    float s;
    locate(tl, w, cursor, &k, &s);
    bool hold = s == 0.0f || k + 1 >= tl->key_count;
    const uint32_t *n = tl->counts;
    lerp_rows(tl->pos_rows + (size_t)k * n[0], hold ? NULL : tl->pos_rows + (size_t)(k + 1) * n[0], s,
              tl->bones[0], n[0], tl->dense[0], pose->translations);
    slerp_rows(tl->rot_rows + (size_t)k * n[1], hold ? NULL : tl->rot_rows + (size_t)(k + 1) * n[1], s,
               tl->bones[1], n[1], tl->dense[1], simd, pose->rotations);
    lerp_rows(tl->scale_rows + (size_t)k * n[2], hold ? NULL : tl->scale_rows + (size_t)(k + 1) * n[2], s,
              tl->bones[2], n[2], tl->dense[2], pose->scales);
}

/* A GENERIC channel (amx_track_eval; the rest value when failing). */
static void sample_other(const amx_pose_clip *clip, uint32_t ci, float time, amx_track_cursor *cursors,
                         amx_pose *pose)
{
    const amx__pose_channel *ch = &clip->channels[ci];
    const amx_bone_desc *bone = &clip->skeleton->bones[ci / 3u];
    amx_value v;
    bool ok = ch->mode == AMX__POSE_GENERIC &&
              amx_track_eval(ch->track, time, cursors ? &cursors[ch->index] : NULL, &v) == AMX_OK;
    switch (ci % 3u) {
    case AMX__POSE_POS:
        pose->translations[ci / 3u] = ok ? v.as.v3 : bone->pos;
        break;
    case AMX__POSE_ROT:
        pose->rotations[ci / 3u] = ok ? v.as.q : bone->rot;
        break;
    default:
        pose->scales[ci / 3u] = ok ? v.as.v3 : bone->scale;
        break;
    }
}

static void sample(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, bool simd, amx_pose *pose)
{
    if (!clip || !pose || pose->bone_count != clip->bone_count || !isfinite(time))
        return;
    for (uint32_t i = 0; i < clip->timeline_count; i++)
        sample_timeline(&clip->timelines[i], (double)time, cursors ? &cursors[i] : NULL, simd, pose);
    for (uint32_t j = 0; j < clip->rest_counts[AMX__POSE_POS]; j++)
        pose->translations[clip->rest_bones[AMX__POSE_POS][j]] = clip->rest_pos[j];
    for (uint32_t j = 0; j < clip->rest_counts[AMX__POSE_ROT]; j++)
        pose->rotations[clip->rest_bones[AMX__POSE_ROT][j]] = clip->rest_rot[j];
    for (uint32_t j = 0; j < clip->rest_counts[AMX__POSE_SCALE]; j++)
        pose->scales[clip->rest_bones[AMX__POSE_SCALE][j]] = clip->rest_scale[j];
    for (uint32_t i = 0; i < clip->other_count; i++)
        sample_other(clip, clip->others[i], time, cursors, pose);
}

void amx_pose_sample(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, amx_pose *pose)
{
    sample(clip, time, cursors, true, pose);
}

void amx__pose_sample_scalar(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, amx_pose *pose)
{
    sample(clip, time, cursors, false, pose);
}

void amx_pose_sample_reference(const amx_pose_clip *clip, float time, amx_pose *pose)
{
    if (!clip || !pose || pose->bone_count != clip->bone_count)
        return;
    const amx_bone_desc *bones = clip->skeleton->bones;
    for (uint32_t b = 0; b < clip->bone_count; b++) {
        const amx__pose_channel *ch = &clip->channels[3u * b];
        amx_value v;
        pose->translations[b] = bones[b].pos;
        pose->rotations[b] = bones[b].rot;
        pose->scales[b] = bones[b].scale;
        if (ch[0].track && amx_track_eval(ch[0].track, time, NULL, &v) == AMX_OK)
            pose->translations[b] = v.as.v3;
        if (ch[1].track && amx_track_eval(ch[1].track, time, NULL, &v) == AMX_OK)
            pose->rotations[b] = v.as.q;
        if (ch[2].track && amx_track_eval(ch[2].track, time, NULL, &v) == AMX_OK)
            pose->scales[b] = v.as.v3;
    }
}

amx_quat amx_pose_slerp(amx_quat a, amx_quat b, float t) { return amx__kernel_slerp(a, b, t); }
