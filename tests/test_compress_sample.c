/* Sampling of compressed clips with a context (compress_sample.c): the
 * 4-wide kernels it adds (per-lane nlerp, quaternion product, parameter,
 * set4) against their scalar forms bit for bit, and the sampled poses
 * against an independent reference (each channel's key found by a linear
 * scan of its key times, decoded by the scalar amx__cdecode, interpolated by
 * amx__cinterp, static channels from the rest pose and the clip's constants)
 * at forward, backward and random times, with and without a context, on
 * clips with quantised, raw, step, constant and rest channels, uniform grids
 * and time tables, looping or not. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/compress.h"
#include "compress/compress_internal.h"
#include "harness.h"
#include "track_helpers.h"

#define BONES 11u

static bool same_bits(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

static amx_quat random_unit(uint64_t *rng)
{
    amx_quat q;
    float n2;
    do {
        q.x = amx_test_rand_float(rng, -1.0f, 1.0f), q.y = amx_test_rand_float(rng, -1.0f, 1.0f);
        q.z = amx_test_rand_float(rng, -1.0f, 1.0f), q.w = amx_test_rand_float(rng, -1.0f, 1.0f);
        n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    } while (n2 < 0.01f || n2 > 1.0f);
    float inv = 1.0f / sqrtf(n2);
    amx_quat r = {q.x * inv, q.y * inv, q.z * inv, q.w * inv};
    return r;
}

/* b: a turned by up to `angle` radians about a random axis, maybe negated. */
static amx_quat near_unit(uint64_t *rng, amx_quat a, float angle)
{
    amx_vec3 axis = amx_vec3_make(amx_test_rand_float(rng, -1.0f, 1.0f), amx_test_rand_float(rng, -1.0f, 1.0f),
                                  amx_test_rand_float(rng, -1.0f, 1.0f) + 0.01f);
    amx_quat d = amx_quat_from_angle_axis(axis, amx_test_rand_float(rng, -angle, angle));
    amx_quat b = amx_quat_mul(a, d);
    if (amx_test_rand_u32(rng) & 1u)
        b.x = -b.x, b.y = -b.y, b.z = -b.z, b.w = -b.w;
    return b;
}

/* ---- the 4-wide kernels ---- */

TEST(kernels_4_wide_match_scalar)
{
#if AMX__SIMD
    uint64_t rng = amx_test_seed();
    int wrong = 0, slow_lanes = 0;
    for (int round = 0; round < 20000; round++) {
        amx_quat a[4], b[4], out[4], prod[4];
        float t[4];
        for (int l = 0; l < 4; l++) {
            a[l] = random_unit(&rng);
            b[l] = near_unit(&rng, a[l], round % 3 == 0 ? 3.0f : 0.6f); /* some beyond 36 degrees */
            t[l] = (round + l) % 7 == 0 ? 0.0f : (round + l) % 11 == 0 ? 1.0f : amx_test_rand_float(&rng, 0.0f, 1.0f);
        }
        amx__v4 t4 = amx__v4_set4(t[0], t[1], t[2], t[3]);
        float lanes[4];
        amx__v4_storeu(lanes, t4);
        wrong += !same_bits(lanes, t, sizeof t); /* set4: lane l = argument l */
        int slow = amx__kernel_nlerp4_lanes(a, b, t4, amx__kernel_nlerp_shape4(t4), out);
        amx__v4 qa[4], qb[4], qp[4];
        amx__v4_load_quat4(a, &qa[0], &qa[1], &qa[2], &qa[3]);
        amx__v4_load_quat4(b, &qb[0], &qb[1], &qb[2], &qb[3]);
        amx__kernel_quat_mul4(qa, qb, qp);
        AMX__V4_STORE_QUAT4(prod, 0, qp[0], qp[1], qp[2], qp[3]);
        for (int l = 0; l < 4; l++) {
            float d = amx__kernel_quat_dot(a[l], b[l]);
            bool is_slow = fabsf(d) < AMX__KERNEL_NLERP_DOT;
            wrong += is_slow != ((slow >> l) & 1);
            slow_lanes += is_slow;
            if (!is_slow) {
                amx_quat want = amx__kernel_nlerp_dot(a[l], b[l], t[l], amx__kernel_nlerp_shape(t[l]), d);
                wrong += !same_bits(&want, &out[l], sizeof want);
            }
            amx_quat m = amx__kernel_quat_mul(a[l], b[l]);
            wrong += !same_bits(&m, &prod[l], sizeof m);
        }
    }
    CHECK_EQ_INT(wrong, 0);
    CHECK(slow_lanes > 1000); /* both paths exercised */
    /* The parameter: every edge the sampler meets (holds: inv 0; padding: ta -inf; keys closer than 1 / FLT_MAX: inv inf). */
    static const float ts[] = {0.0f, 0.25f, 1.0f, -1.0f, 1e-30f};
    static const float tas[] = {0.0f, 0.25f, 0.5f, -INFINITY, 1e-30f, -0.0f};
    static const float invs[] = {0.0f, 4.0f, 1e-3f, INFINITY, 1e30f, 2.0f};
    int bad = 0;
    for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++)
        for (size_t j = 0; j < sizeof tas / sizeof tas[0]; j++)
            for (size_t k = 0; k < sizeof invs / sizeof invs[0]; k++) {
                float got[4];
                amx__v4_storeu(got, amx__cparam4(amx__v4_set1(ts[i]), amx__v4_set1(tas[j]), amx__v4_set1(invs[k])));
                float want = amx__cparam(ts[i], tas[j], invs[k]);
                bad += !same_bits(&got[0], &want, sizeof want) || !same_bits(&got[3], &want, sizeof want);
                bad += !(want >= 0.0f && want <= 1.0f); /* never NaN */
            }
    CHECK_EQ_INT(bad, 0);
#else
    CHECK(true); /* scalar-only build: no 4-wide kernels */
#endif
}

/* ---- clips ---- */

static amx_skeleton *test_skeleton(void)
{
    amx_bone_desc desc[BONES];
    static const char *const names[BONES] = {"root", "spine", "chest", "neck", "head", "arm_l",
                                             "hand_l", "arm_r", "hand_r", "leg", "foot"};
    static const int32_t parents[BONES] = {-1, 0, 1, 2, 3, 2, 5, 2, 7, 0, 9};
    memset(desc, 0, sizeof desc);
    for (uint32_t b = 0; b < BONES; b++) {
        desc[b].name = names[b];
        desc[b].parent = parents[b];
        desc[b].pos = amx_vec3_make(0.01f * (float)b, 0.1f, 0.0f);
        desc[b].rot = amx_quat_from_angle_axis(amx_vec3_make(0.0f, 0.0f, 1.0f), 0.05f * (float)b);
        desc[b].scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
    }
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(desc, BONES, NULL, &s, NULL), AMX_OK);
    return s;
}

/* Key times: n keys at 30 Hz, or (irregular) with uneven gaps (a time table). */
static void key_times(float *times, unsigned n, bool irregular)
{
    for (unsigned k = 0; k < n; k++)
        times[k] = irregular ? (float)k / 30.0f + ((k % 3u) == 1u ? 0.011f : 0.0f) : (float)k / 30.0f;
}

static amx_track *make_track(amx_type type, amx_track_kind kind, const float *times, unsigned n, const void *values)
{
    amx_track_desc d = keyed(kind, type, n, times);
    if (type == AMX_TYPE_QUAT)
        d.values.q = (const amx_quat *)values;
    else
        d.values.v3 = (const amx_vec3 *)values;
    return make(&d);
}

/* Tracks of every kind of channel: rotations of most bones (one spinning a
 * full turn: a raw channel; one constant; "foot" none: rest), a moving root,
 * a step (CONSTANT) position on "neck", a scale on "head". */
static amx_animation *test_animation(const amx_skeleton *s, bool loop, bool irregular)
{
    enum { N = 31 };
    float times[N];
    key_times(times, N, irregular);
    amx_quat q[N];
    amx_vec3 v[N];
    const char *names[3 * BONES];
    char storage[3 * BONES][32];
    amx_track *tracks[3 * BONES];
    uint32_t count = 0;
    for (uint32_t b = 0; b < BONES; b++) {
        if (b == 10)
            continue; /* foot: rest */
        for (unsigned k = 0; k < N; k++) {
            float phase = times[k] * 6.2831853f * (0.7f + 0.1f * (float)b);
            float angle = b == 6 ? 6.2831853f * (float)k / (float)(N - 1) /* a full turn */
                          : b == 4 ? 0.3f                                /* constant */
                                   : 0.4f * sinf(phase + (float)b);
            q[k] = amx_quat_from_angle_axis(amx_vec3_make(0.2f, 1.0f, 0.1f * (float)b), angle);
        }
        snprintf(storage[count], sizeof storage[count], "%s.rotquat", amx_skeleton_bone_name(s, b));
        names[count] = storage[count];
        tracks[count++] = make_track(AMX_TYPE_QUAT, AMX_TRACK_KIND_LINEAR, times, N, q);
    }
    for (unsigned k = 0; k < N; k++)
        v[k] = amx_vec3_make(0.3f * sinf(times[k] * 4.0f), 0.9f + 0.02f * cosf(times[k] * 7.0f), times[k] * 0.5f);
    snprintf(storage[count], sizeof storage[count], "root.pos");
    names[count] = storage[count];
    tracks[count++] = make_track(AMX_TYPE_VEC3, AMX_TRACK_KIND_LINEAR, times, N, v);
    for (unsigned k = 0; k < N; k++)
        v[k] = amx_vec3_make(0.0f, 0.1f + 0.01f * (float)((k / 4u) % 3u), 0.0f); /* held steps */
    snprintf(storage[count], sizeof storage[count], "neck.pos");
    names[count] = storage[count];
    tracks[count++] = make_track(AMX_TYPE_VEC3, AMX_TRACK_KIND_CONSTANT, times, N, v);
    for (unsigned k = 0; k < N; k++)
        v[k] = amx_vec3_make(1.0f + 0.1f * sinf(times[k] * 5.0f), 1.0f, 1.0f - 0.05f * sinf(times[k] * 3.0f));
    snprintf(storage[count], sizeof storage[count], "head.scale");
    names[count] = storage[count];
    tracks[count++] = make_track(AMX_TYPE_VEC3, AMX_TRACK_KIND_LINEAR, times, N, v);
    amx_animation_desc ad = {"test", names, tracks, count, loop, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

/* The reference pose at t (begin <= t <= end): rest, constants, then each
 * animated channel's key k (the last with time <= t, by a linear scan)
 * decoded by amx__cdecode and interpolated with key k + 1 by amx__cinterp
 * (held: key k alone). */
static void reference_pose(const amx_compressed_clip *c, const amx_skeleton *s, float t, amx_pose *out)
{
    amx_pose_set_rest(out, s);
    for (uint32_t i = 0; i < c->const_count; i++) {
        const amx__cconst *k = &c->consts[i];
        uint32_t b = k->channel / 3u;
        if (k->channel % 3u == AMX__CC_ROT)
            out->rotations[b] = (amx_quat){k->v[0], k->v[1], k->v[2], k->v[3]};
        else
            (k->channel % 3u == AMX__CC_POS ? out->translations : out->scales)[b] =
                amx_vec3_make(k->v[0], k->v[1], k->v[2]);
    }
    for (uint32_t i = 0; i < c->channel_count; i++) {
        const amx__cchannel *ch = &c->channels[i];
        uint32_t k = 0;
        while (k + 1u < ch->key_count && amx__cframe_time(c, amx__ckey_frame(c, ch, k + 1u)) <= t)
            k++;
        float a[4], b[4], v[4];
        amx__cdecode(c, i, k, a);
        if (ch->hold || k + 1u == ch->key_count) {
            amx__cinterp(ch->channel, a, a, 0.0f, v);
        } else {
            amx__cdecode(c, i, k + 1u, b);
            float ta = amx__cframe_time(c, amx__ckey_frame(c, ch, k));
            float tb = amx__cframe_time(c, amx__ckey_frame(c, ch, k + 1u));
            amx__cinterp(ch->channel, a, b, amx__cparam(t, ta, 1.0f / (tb - ta)), v);
        }
        if (ch->channel == AMX__CC_ROT)
            out->rotations[ch->bone] = (amx_quat){v[0], v[1], v[2], v[3]};
        else
            (ch->channel == AMX__CC_POS ? out->translations : out->scales)[ch->bone] = amx_vec3_make(v[0], v[1], v[2]);
    }
}

static bool poses_equal(const amx_pose *a, const amx_pose *b)
{
    size_t n = a->bone_count;
    return same_bits(a->translations, b->translations, n * sizeof(amx_vec3)) &&
           same_bits(a->rotations, b->rotations, n * sizeof(amx_quat)) &&
           same_bits(a->scales, b->scales, n * sizeof(amx_vec3));
}

/* Forward (60 Hz and 240 Hz), backward and random times in [begin, end]
 * (every frame time and its neighbours among them): the context's poses, a
 * second context's, the context-free ones and the reference, all equal. */
static int check_clip(const amx_compressed_clip *c, const amx_skeleton *s, uint64_t *rng)
{
    float begin = amx_compressed_clip_begin(c), end = amx_compressed_clip_end(c);
    enum { M = 1200 };
    float *times = (float *)malloc(M * sizeof *times);
    uint32_t m = 0;
    for (uint32_t f = 0; f < c->frame_count && m + 3u <= M / 2u; f++) {
        float ft = amx__cframe_time(c, f);
        times[m++] = nextafterf(ft, -INFINITY) < begin ? begin : nextafterf(ft, -INFINITY);
        times[m++] = ft;
        times[m++] = nextafterf(ft, INFINITY) > end ? end : nextafterf(ft, INFINITY);
    }
    uint32_t frames = m;
    for (; m < M; m++) /* forward at 240 Hz */
        times[m] = begin + (float)(m - frames) / 240.0f;
    for (uint32_t k = 0; k < M; k++)
        times[k] = times[k] < begin ? begin : times[k] > end ? end : times[k];
    amx_compressed_context *ctx = NULL, *other = NULL;
    amx_pose *p = NULL, *q = NULL, *want = NULL;
    CHECK_RESULT(amx_compressed_context_create(c, NULL, &ctx), AMX_OK);
    CHECK_RESULT(amx_compressed_context_create(c, NULL, &other), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &p), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &q), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &want), AMX_OK);
    int mismatches = 0;
    for (int pass = 0; pass < 4; pass++) { /* sorted forward, 60 Hz forward, backward, random */
        for (uint32_t i = 0; i < M; i++) {
            float t = pass == 0   ? times[i]
                      : pass == 1 ? begin + fmodf((float)i / 60.0f, end - begin)
                      : pass == 2 ? times[M - 1u - i]
                                  : times[amx_test_rand_u32(rng) % M];
            if (pass == 0 && i > 0 && times[i] < times[i - 1u])
                continue; /* the frame list then the 240 Hz run: both increasing */
            reference_pose(c, s, t, want);
            amx_compressed_clip_sample(c, t, ctx, p);
            mismatches += !poses_equal(p, want);
            amx_compressed_clip_sample(c, t, NULL, q);
            mismatches += !poses_equal(q, want);
            amx_compressed_clip_sample(c, t, other, q); /* a second user, random order */
            mismatches += !poses_equal(q, want);
            if (pass == 3 && i % 97u == 0)
                amx_compressed_context_reset(ctx);
        }
        amx_compressed_context_reset(other);
    }
    amx_pose_free(p), amx_pose_free(q), amx_pose_free(want);
    amx_compressed_context_free(ctx), amx_compressed_context_free(other);
    free(times);
    return mismatches;
}

TEST(context_sampling_matches_scalar_reference)
{
    amx_skeleton *s = test_skeleton();
    uint64_t rng = amx_test_seed();
    int kinds_seen[4] = {0, 0, 0, 0}; /* raw, step, dense, time table */
    for (int variant = 0; variant < 8; variant++) {
        bool loop = variant & 1, irregular = (variant >> 1) & 1, no_reduction = (variant >> 2) & 1;
        amx_animation *a = test_animation(s, loop, irregular);
        amx_compress_options o;
        memset(&o, 0, sizeof o);
        o.no_reduction = no_reduction;
        o.max_position_error_mm = variant == 6 ? 1.0f : 0.0f; /* the ozz-like 1 mm setting too */
        amx_compressed_clip *c = NULL;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &o, NULL, &c, NULL, NULL), AMX_OK);
        if (!c) {
            amx_animation_free(a);
            continue;
        }
        CHECK(c->rot_count >= 4 && c->channel_count > c->rot_count); /* 4-wide groups, then vectors */
        kinds_seen[0] += c->raw_count > 0;
        kinds_seen[3] += c->times != NULL;
        for (uint32_t i = 0; i < c->channel_count; i++)
            kinds_seen[1] += c->channels[i].hold, kinds_seen[2] += c->channels[i].dense;
        CHECK(c->rest_count > 0 && c->const_count > 0);
        int mismatches = check_clip(c, s, &rng);
        CHECK_MSG(mismatches == 0, "variant %d: %d mismatching poses", variant, mismatches);
        amx_compressed_clip_free(c);
        amx_animation_free(a);
    }
    CHECK(kinds_seen[0] > 0 && kinds_seen[1] > 0 && kinds_seen[2] > 0 && kinds_seen[3] > 0);
    amx_skeleton_free(s);
}

/* Out of range times (clamped or wrapped) and a clip without animated
 * channels: the context's poses equal the context-free ones. */
TEST(context_edges)
{
    amx_skeleton *s = test_skeleton();
    amx_pose *p = NULL, *q = NULL;
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &p), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &q), AMX_OK);
    for (int loop = 0; loop < 2; loop++) {
        amx_animation *a = test_animation(s, loop != 0, false);
        amx_compressed_clip *c = NULL;
        amx_compressed_context *ctx = NULL;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
        CHECK_RESULT(amx_compressed_context_create(c, NULL, &ctx), AMX_OK);
        static const float ts[] = {-5.0f, -0.001f, 0.0f, 0.5f, 1.0f, 1.0001f, 2.3f, 17.0f, -3.3f, 0.999f};
        int mismatches = 0;
        for (int rep = 0; rep < 3; rep++)
            for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++) {
                amx_compressed_clip_sample(c, ts[i], ctx, p);
                amx_compressed_clip_sample(c, ts[i], NULL, q);
                mismatches += !poses_equal(p, q);
            }
        CHECK_EQ_INT(mismatches, 0);
        amx_compressed_context_free(ctx);
        amx_compressed_clip_free(c);
        amx_animation_free(a);
    }
    /* A prefix no track has: every channel REST, no animated channel. */
    amx_animation *a = test_animation(s, false, false);
    amx_compressed_clip *c = NULL;
    amx_compressed_context *ctx = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, "none_", NULL, NULL, &c, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_context_create(c, NULL, &ctx), AMX_OK);
    CHECK_EQ_INT(c->channel_count, 0);
    memset(p->rotations, 0, BONES * sizeof(amx_quat));
    amx_compressed_clip_sample(c, 0.5f, ctx, p);
    amx_pose_set_rest(q, s);
    CHECK(poses_equal(p, q));
    amx_compressed_context_free(ctx);
    amx_compressed_clip_free(c);
    amx_animation_free(a);
    amx_pose_free(p), amx_pose_free(q);
    amx_skeleton_free(s);
}

TEST_MAIN(TEST_ENTRY(kernels_4_wide_match_scalar), TEST_ENTRY(context_sampling_matches_scalar_reference),
          TEST_ENTRY(context_edges))
