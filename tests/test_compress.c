/* Compressed clips (compress.h): the stated quantisation bounds, the
 * tolerances on synthetic and real data measured independently (float pose
 * path: amx_pose_sample_reference and amx__pose_to_model_scalar, not the
 * builder's double code), exact constant and rest channels, the chain
 * criterion of keyframe reduction, forward / backward / random sampling
 * giving identical poses, loops, grids, bad options and allocation failures,
 * and what the loader refuses. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/compress.h"
#include "animix/gltf.h"
#include "compress/compress_internal.h"
#include "demo_character.h"
#include "animix/load.h"
#include "harness.h"
#include "pose/pose_internal.h" /* the scalar references */
#include "io/binary_internal.h"

#define PI_F 3.14159265f
#define DEG_PER_RAD 57.29577951308232
/* Slack of the float measure (float model matrices) against the builder's double one. */
#define SLACK_MM 0.003
#define SLACK_DEG 1e-4

/* ---- an independent measure ---- */

typedef struct measured {
    double mm, deg;
} measured;

/* q / |q| in double. */
static void unit_d(amx_quat q, double *out)
{
    double v[4] = {(double)q.x, (double)q.y, (double)q.z, (double)q.w};
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    for (int k = 0; k < 4; k++)
        out[k] = v[k] / n;
}

static void model_rotations(const amx_skeleton *s, const amx_pose *p, double (*q)[4])
{
    for (uint32_t b = 0; b < p->bone_count; b++) {
        double l[4];
        unit_d(p->rotations[b], l);
        int32_t parent = amx_skeleton_bone_parent(s, b);
        if (parent < 0) {
            memcpy(q[b], l, sizeof l);
            continue;
        }
        const double *a = q[parent];
        q[b][0] = a[3] * l[0] + a[0] * l[3] + a[1] * l[2] - a[2] * l[1];
        q[b][1] = a[3] * l[1] - a[0] * l[2] + a[1] * l[3] + a[2] * l[0];
        q[b][2] = a[3] * l[2] + a[0] * l[1] - a[1] * l[0] + a[2] * l[3];
        q[b][3] = a[3] * l[3] - a[0] * l[0] - a[1] * l[1] - a[2] * l[2];
    }
}

/* Rotation angle between unit quaternions a and b: 2 atan2(|v|, |w|) of conj(a) b
 * (well conditioned at small angles, unlike acos of the dot product). */
static double angle_between(const double *a, const double *b)
{
    double x = a[3] * b[0] - a[0] * b[3] - a[1] * b[2] + a[2] * b[1];
    double y = a[3] * b[1] + a[0] * b[2] - a[1] * b[3] - a[2] * b[0];
    double z = a[3] * b[2] - a[0] * b[1] + a[1] * b[0] - a[2] * b[3];
    double w = a[3] * b[3] + a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return 2.0 * atan2(sqrt(x * x + y * y + z * z), fabs(w));
}

static double quat_angle(amx_quat a, amx_quat b)
{
    double da[4], db[4];
    unit_d(a, da), unit_d(b, db);
    return angle_between(da, db);
}

/* Largest error (mm at origins and at tips tip_units away along the
 * normalised model axes, degrees of model rotation) at `count` times. */
static measured measure(const amx_skeleton *s, const amx_animation *a, const amx_compressed_clip *c,
                        double units_per_mm, double tip_units, const float *times, uint32_t count)
{
    measured m = {0.0, 0.0};
    uint32_t n = amx_skeleton_bone_count(s);
    amx_pose_clip *pc = NULL;
    amx_pose *ref = NULL, *got = NULL;
    CHECK_RESULT(amx_pose_clip_create(s, a, NULL, NULL, &pc, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_create(n, s, NULL, &ref), AMX_OK);
    CHECK_RESULT(amx_pose_create(n, s, NULL, &got), AMX_OK);
    amx_mat34 *mr = (amx_mat34 *)calloc(2u * n, sizeof *mr), *mg = mr + n;
    double(*qr)[4] = (double(*)[4])calloc(2u * n, sizeof *qr), (*qg)[4] = qr + n;
    for (uint32_t i = 0; i < count; i++) {
        amx_pose_sample_reference(pc, times[i], ref);
        amx_compressed_clip_sample(c, times[i], NULL, got);
        amx__pose_to_model_scalar(s, ref, mr);
        amx__pose_to_model_scalar(s, got, mg);
        model_rotations(s, ref, qr);
        model_rotations(s, got, qg);
        for (uint32_t b = 0; b < n; b++) {
            double worst = 0.0;
            for (int k = -1; k < 3; k++) {
                double e2 = 0.0;
                for (int r = 0; r < 3; r++) {
                    double pr = (double)mr[b].m[9 + r], pg = (double)mg[b].m[9 + r];
                    if (k >= 0) {
                        const float *cr = &mr[b].m[3 * k], *cg = &mg[b].m[3 * k];
                        double nr = sqrt((double)(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]));
                        double ng = sqrt((double)(cg[0] * cg[0] + cg[1] * cg[1] + cg[2] * cg[2]));
                        pr += tip_units * (double)cr[r] / nr, pg += tip_units * (double)cg[r] / ng;
                    }
                    e2 += (pr - pg) * (pr - pg);
                }
                worst = sqrt(e2) > worst ? sqrt(e2) : worst;
            }
            double mm = worst / units_per_mm, deg = angle_between(qr[b], qg[b]) * DEG_PER_RAD;
            m.mm = mm > m.mm ? mm : m.mm;
            m.deg = deg > m.deg ? deg : m.deg;
        }
    }
    free(mr), free(qr);
    amx_pose_free(ref), amx_pose_free(got);
    amx_pose_clip_free(pc);
    return m;
}

/* Every frame time of the clip and `between` points between consecutive frames. */
static float *clip_times(const amx_compressed_clip *c, uint32_t between, uint32_t *count)
{
    uint32_t last = c->frame_count - 1u, n = 0;
    float *t = (float *)malloc(((size_t)last * (between + 1u) + 1u) * sizeof *t);
    for (uint32_t f = 0; f <= last; f++) {
        float t0 = amx__cframe_time(c, f), t1 = f < last ? amx__cframe_time(c, f + 1u) : t0;
        for (uint32_t i = 0; i <= (f < last ? between : 0u); i++)
            t[n++] = (float)((double)t0 + ((double)t1 - (double)t0) * (double)i / (double)(between + 1u));
    }
    *count = n;
    return t;
}

/* ---- a synthetic rig: a 6-bone chain plus a branch, metres ---- */

enum { RIG_BONES = 8, RIG_KEYS = 61 };

static amx_skeleton *rig_skeleton(void)
{
    amx_bone_desc bones[RIG_BONES];
    char names[RIG_BONES][8];
    memset(bones, 0, sizeof bones);
    for (unsigned b = 0; b < RIG_BONES; b++) {
        snprintf(names[b], sizeof names[b], "b%u", b);
        bones[b].name = names[b];
        bones[b].parent = b == 0 ? -1 : b == 6 ? 2 : (int32_t)b - 1;
        bones[b].pos = b == 0 ? amx_vec3_make(0.0f, 1.0f, 0.0f) : amx_vec3_make(0.0f, 0.3f, 0.02f);
        bones[b].rot = amx_quat_from_angle_axis(amx_vec3_make(1, 0, 0), 0.05f * (float)b);
    }
    bones[4].pivot = amx_vec3_make(0.02f, 0.01f, 0.0f);
    bones[5].no_inherit_scale = true;
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, RIG_BONES, NULL, &s, NULL), AMX_OK);
    return s;
}

typedef enum rig_shape { SHAPE_SMOOTH, SHAPE_CONSTANT, SHAPE_REST } rig_shape;

/* A LINEAR track of n keys at 30 Hz (times * scale), smooth values of phase `bone`. */
static amx_track *rig_track(amx_type type, unsigned bone, rig_shape shape, unsigned n, bool loop,
                            const amx_skeleton *s)
{
    float times[RIG_KEYS];
    amx_vec3 v[RIG_KEYS];
    amx_quat q[RIG_KEYS];
    amx_bone_desc rest;
    amx_skeleton_bone(s, bone, &rest);
    for (unsigned k = 0; k < n; k++) {
        float t = (float)k / 30.0f, ph = 2.0f * PI_F * t / ((float)(n - 1u) / 30.0f) + (float)bone;
        times[k] = t;
        v[k] = amx_vec3_make(0.1f * sinf(ph), 1.0f + 0.05f * cosf(ph), 0.02f * sinf(2.0f * ph));
        q[k] = amx_quat_normalize(amx_quat_mul(rest.rot, amx_quat_from_angle_axis(amx_vec3_make(0.3f, 1.0f, 0.2f),
                                                                                 0.6f * sinf(ph))));
        if (shape == SHAPE_CONSTANT)
            v[k] = amx_vec3_make(1.0f, 2.0f, 3.0f), q[k] = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 1.0f);
        if (shape == SHAPE_REST)
            v[k] = rest.pos, q[k] = rest.rot;
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = n;
    d.times = times;
    d.loop = loop;
    if (type == AMX_TYPE_QUAT)
        d.values.q = q;
    else
        d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* Rotations of every bone, root and b3 positions, b2 scale; b6 constant
 * position, b7 rotation equal to its rest value. */
static amx_animation *rig_animation(const amx_skeleton *s, bool loop)
{
    char names[RIG_BONES + 4][24];
    const char *ptrs[RIG_BONES + 4];
    amx_track *tracks[RIG_BONES + 4];
    uint32_t n = 0;
    for (unsigned b = 0; b < RIG_BONES; b++, n++) {
        snprintf(names[n], sizeof names[n], "b%u.rotquat", b);
        tracks[n] = rig_track(AMX_TYPE_QUAT, b, b == 7 ? SHAPE_REST : SHAPE_SMOOTH, RIG_KEYS, loop, s);
    }
    snprintf(names[n], sizeof names[n], "b0.pos");
    tracks[n++] = rig_track(AMX_TYPE_VEC3, 0, SHAPE_SMOOTH, RIG_KEYS, loop, s);
    snprintf(names[n], sizeof names[n], "b3.pos");
    tracks[n++] = rig_track(AMX_TYPE_VEC3, 3, SHAPE_SMOOTH, RIG_KEYS, loop, s);
    snprintf(names[n], sizeof names[n], "b2.scale");
    tracks[n++] = rig_track(AMX_TYPE_VEC3, 2, SHAPE_SMOOTH, RIG_KEYS, loop, s);
    snprintf(names[n], sizeof names[n], "b6.pos");
    tracks[n++] = rig_track(AMX_TYPE_VEC3, 6, SHAPE_CONSTANT, RIG_KEYS, loop, s);
    for (uint32_t i = 0; i < n; i++)
        ptrs[i] = names[i];
    amx_animation_desc ad = {"clip", ptrs, tracks, n, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

static uint64_t source_keys(const amx_animation *a)
{
    uint64_t k = 0;
    for (uint32_t i = 0; i < amx_animation_track_count(a); i++)
        k += amx_track_key_count(amx_animation_track(a, i));
    return k;
}

/* ---- tests ---- */

static void no_free(void *user, void *ptr, size_t size) { (void)user, (void)ptr, (void)size; }

TEST(defaults_and_bad_options)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, false);
    amx_compressed_clip *sentinel = (amx_compressed_clip *)(uintptr_t)0x5EED, *clip = sentinel;
    amx_compress_report rep, fresh;
    memset(&rep, 0xAB, sizeof rep);
    memcpy(&fresh, &rep, sizeof rep);
    amx_error e;
    struct {
        amx_compress_options o;
        amx_result code;
        const char *field;
    } cases[] = {
        {{0.0f, -0.1f, 0.0f, 0.0f, 0.0f, false}, AMX_ERR_VALUE_RANGE, "max_position_error_mm"},
        {{0.0f, NAN, 0.0f, 0.0f, 0.0f, false}, AMX_ERR_NON_FINITE, "max_position_error_mm"},
        {{0.0f, 0.0f, -1.0f, 0.0f, 0.0f, false}, AMX_ERR_VALUE_RANGE, "max_rotation_error_deg"},
        {{0.0f, 0.0f, INFINITY, 0.0f, 0.0f, false}, AMX_ERR_NON_FINITE, "max_rotation_error_deg"},
        {{-100.0f, 0.0f, 0.0f, 0.0f, 0.0f, false}, AMX_ERR_VALUE_RANGE, "units_per_meter"},
        {{NAN, 0.0f, 0.0f, 0.0f, 0.0f, false}, AMX_ERR_NON_FINITE, "units_per_meter"},
        {{0.0f, 0.0f, 0.0f, -5.0f, 0.0f, false}, AMX_ERR_VALUE_RANGE, "tip_distance_mm"},
        {{0.0f, 0.0f, 0.0f, 0.0f, -30.0f, false}, AMX_ERR_VALUE_RANGE, "sample_rate"},
        {{0.0f, 0.0f, 0.0f, 0.0f, NAN, false}, AMX_ERR_NON_FINITE, "sample_rate"},
        {{0.0f, 0.0f, 0.0f, 0.0f, 1e6f, false}, AMX_ERR_VALUE_RANGE, "sample_rate"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        e.code = AMX_OK;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &cases[i].o, NULL, &clip, &rep, &e), cases[i].code);
        CHECK(e.code == cases[i].code && strstr(e.message, cases[i].field) != NULL);
        CHECK(clip == sentinel && memcmp(&rep, &fresh, sizeof rep) == 0);
    }
    CHECK_RESULT(amx_compressed_clip_create(NULL, a, NULL, NULL, NULL, &clip, NULL, &e), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_compressed_clip_create(s, NULL, NULL, NULL, NULL, &clip, NULL, &e), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, NULL, NULL, &e), AMX_ERR_INVALID_ARGUMENT);
    amx_allocator half = {NULL, no_free, NULL}; /* only one of the two set */
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, &half, &clip, NULL, &e), AMX_ERR_INVALID_ARGUMENT);
    CHECK(clip == sentinel);
    /* Zero-initialised options (and NULL) are the defaults: identical clips. */
    amx_compress_options zero;
    memset(&zero, 0, sizeof zero);
    amx_compressed_clip *c1 = NULL, *c2 = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &zero, NULL, &c1, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c2, NULL, NULL), AMX_OK);
    CHECK(c1 && c2 && amx_compressed_clip_size(c1) == amx_compressed_clip_size(c2));
    CHECK(memcmp(c1->stream, c2->stream, c1->stream_bytes) == 0);
    CHECK_NEAR(amx_compressed_clip_sample_rate(c1), 30.0, 1e-3); /* the source's key rate */
    amx_compressed_stats st1;
    amx_compressed_clip_stats(c1, &st1);
    for (uint32_t f = 0; f < st1.frame_count; f += 7) /* begin + f / 30 */
        CHECK_NEAR(amx_compressed_clip_frame_time(c1, f), (double)amx_compressed_clip_begin(c1) + f / 30.0, 1e-6);
    CHECK_NEAR(amx_compressed_clip_frame_time(c1, st1.frame_count - 1), amx_compressed_clip_end(c1), 1e-6);
    amx_compressed_clip_free(c1), amx_compressed_clip_free(c2);
    /* A track of the wrong type, a prefix making names too long. */
    amx_track *wrong = rig_track(AMX_TYPE_QUAT, 0, SHAPE_SMOOTH, 5, false, s);
    const char *wrong_name = "b1.pos";
    amx_animation_desc ad = {"wrong", &wrong_name, &wrong, 1, false, 0.0f};
    amx_animation *bad = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &bad, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, bad, NULL, NULL, NULL, &clip, &rep, &e), AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(e.message, "b1.pos") != NULL);
    char prefix[300];
    memset(prefix, 'p', sizeof prefix - 1);
    prefix[sizeof prefix - 1] = '\0';
    CHECK_RESULT(amx_compressed_clip_create(s, a, prefix, NULL, NULL, &clip, &rep, &e), AMX_ERR_LIMIT);
    /* Too many frames: 2 s at 40 kHz is refused by the rate limit, at 10 kHz by the frame limit. */
    amx_compress_options fast = {0.0f, 0.0f, 0.0f, 0.0f, AMX_COMPRESS_MAX_SAMPLE_RATE, false};
    amx_track *long_track = rig_track(AMX_TYPE_QUAT, 0, SHAPE_SMOOTH, RIG_KEYS, false, s);
    const char *long_name = "b0.rotquat";
    amx_animation_desc ld = {"long", &long_name, &long_track, 1, true, 30.0f};
    amx_animation *longer = NULL;
    CHECK_RESULT(amx_animation_create(&ld, NULL, &longer, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, longer, NULL, &fast, NULL, &clip, &rep, &e), AMX_ERR_LIMIT);
    CHECK(strstr(e.message, "sample_rate") != NULL);
    CHECK(clip == sentinel && memcmp(&rep, &fresh, sizeof rep) == 0);
    amx_animation_free(longer);
    amx_animation_free(bad);
    amx_compressed_clip_free(NULL);
    amx_compressed_context_free(NULL);
    amx_compressed_context_reset(NULL);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

TEST(constant_and_rest_channels_exact)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, false);
    amx_compressed_clip *c = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
    amx_pose *p = NULL;
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
    amx_bone_desc b7;
    amx_skeleton_bone(s, 7, &b7);
    for (unsigned k = 0; k < RIG_KEYS; k++) {
        memset(p->translations, 0xFF, RIG_BONES * sizeof *p->translations);
        memset(p->rotations, 0xFF, RIG_BONES * sizeof *p->rotations);
        amx_compressed_clip_sample(c, (float)k / 30.0f, NULL, p);
        /* b6.pos constant (1, 2, 3), exact; b7's rotation track equals its rest value, exact. */
        CHECK(p->translations[6].x == 1.0f && p->translations[6].y == 2.0f && p->translations[6].z == 3.0f);
        CHECK(memcmp(&p->rotations[7], &b7.rot, sizeof b7.rot) == 0);
        /* b1 has no position track: its rest value. */
        amx_bone_desc b1;
        amx_skeleton_bone(s, 1, &b1);
        CHECK(memcmp(&p->translations[1], &b1.pos, sizeof b1.pos) == 0);
    }
    amx_compressed_stats st;
    amx_compressed_clip_stats(c, &st);
    CHECK(st.constant_channels >= 1);
    CHECK(st.rest_channels >= 3u * RIG_BONES - 12u);
    CHECK(st.animated_channels + st.constant_channels + st.rest_channels == 3u * RIG_BONES);
    amx_pose_free(p);
    amx_compressed_clip_free(c);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* Half steps of channel ch: sqrt(sum_c (s_c / 2)^2). */
static double half_step_norm(const amx__cchannel *ch)
{
    double h = 0.0;
    for (int k = 0; k < 3; k++)
        h += 0.25 * (double)ch->step[k] * (double)ch->step[k];
    return sqrt(h);
}

TEST(stated_quantisation_bounds)
{
    /* Without reduction every frame is a key: sampling at frame f gives the
     * decoded key, whose error must satisfy compress.h's formulas. */
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, false);
    const float tolerances[3][2] = {{0.1f, 0.01f}, {1.0f, 0.1f}, {0.01f, 0.001f}};
    for (int ti = 0; ti < 3; ti++) {
        amx_compress_options o = {0.0f, tolerances[ti][0], tolerances[ti][1], 0.0f, 0.0f, true};
        amx_compressed_clip *c = NULL;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &o, NULL, &c, NULL, NULL), AMX_OK);
        amx_pose *p = NULL;
        CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
        double worst_ratio = 0.0;
        for (uint32_t f = 0; f < c->frame_count; f++) {
            float t = amx__cframe_time(c, f);
            amx_compressed_clip_sample(c, t, NULL, p);
            for (uint32_t i = 0; i < c->channel_count; i++) {
                const amx__cchannel *ch = &c->channels[i];
                CHECK(ch->key_count == c->frame_count);
                if (ch->mode != AMX__CM_QUANT)
                    continue;
                char name[32];
                static const char *const suffix[3] = {"pos", "rotquat", "scale"};
                snprintf(name, sizeof name, "b%u.%s", (unsigned)ch->bone, suffix[ch->channel]);
                uint32_t idx;
                CHECK_RESULT(amx_animation_find_track(a, name, &idx), AMX_OK);
                amx_value src;
                CHECK_RESULT(amx_track_eval(amx_animation_track(a, idx), t, NULL, &src), AMX_OK);
                double bound, err;
                if (ch->channel == AMX__CC_ROT) {
                    /* w_min over the frames of r = conj(ref) q, computed here. */
                    double w_min = 1.0;
                    for (uint32_t g = 0; g < c->frame_count; g++) {
                        amx_value v;
                        amx_track_eval(amx_animation_track(a, idx), amx__cframe_time(c, g), NULL, &v);
                        double w = fabs((double)amx_quat_dot(c->refs[i], v.as.q));
                        w_min = w < w_min ? w : w_min;
                    }
                    bound = 2.0 * half_step_norm(ch) / w_min * 1.05 + 2e-6;
                    err = quat_angle(p->rotations[ch->bone], src.as.q);
                } else {
                    amx_vec3 v = ch->channel == AMX__CC_POS ? p->translations[ch->bone] : p->scales[ch->bone];
                    double dx = (double)v.x - (double)src.as.v3.x, dy = (double)v.y - (double)src.as.v3.y,
                           dz = (double)v.z - (double)src.as.v3.z;
                    bound = half_step_norm(ch) * (1.0 + 1e-5) + 1e-6 * (1.0 + (double)amx_vec3_length(src.as.v3));
                    err = sqrt(dx * dx + dy * dy + dz * dz);
                }
                CHECK_MSG(err <= bound, "tolerance %g mm: channel %u frame %u: error %.3g above bound %.3g",
                          (double)tolerances[ti][0], (unsigned)i, (unsigned)f, err, bound);
                worst_ratio = err / bound > worst_ratio ? err / bound : worst_ratio;
            }
        }
        printf("tolerance %g mm / %g deg: worst error / stated bound %.3f over %u frames\n",
               (double)tolerances[ti][0], (double)tolerances[ti][1], worst_ratio, c->frame_count);
        amx_pose_free(p);
        amx_compressed_clip_free(c);
    }
    amx_animation_free(a);
    amx_skeleton_free(s);
}

TEST(synthetic_within_tolerance)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, false);
    const float tolerances[3][2] = {{0.1f, 0.01f}, {1.0f, 0.1f}, {0.02f, 0.002f}};
    size_t previous = 0;
    for (int ti = 0; ti < 3; ti++) {
        amx_compress_options o = {0.0f, tolerances[ti][0], tolerances[ti][1], 0.0f, 0.0f, false};
        amx_compressed_clip *c = NULL;
        amx_compress_report rep;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &o, NULL, &c, &rep, NULL), AMX_OK);
        uint32_t count;
        float *times = clip_times(c, 3, &count);
        measured m = measure(s, a, c, 1e-3, 0.1, times, count);
        printf("tolerance %g mm / %g deg: measured %.4f mm %.5f deg, report %.4f mm %.5f deg, %zu bytes\n",
               (double)tolerances[ti][0], (double)tolerances[ti][1], m.mm, m.deg, rep.max_position_error_mm,
               rep.max_rotation_error_deg, amx_compressed_clip_size(c));
        CHECK(m.mm <= (double)tolerances[ti][0] + SLACK_MM);
        CHECK(m.deg <= (double)tolerances[ti][1] + SLACK_DEG);
        CHECK_NEAR(m.mm, rep.max_position_error_mm, SLACK_MM);
        CHECK_NEAR(m.deg, rep.max_rotation_error_deg, SLACK_DEG);
        CHECK_EQ_INT(rep.samples, count);
        /* Bytes: the whole block, per source key and per stored key. */
        amx_compressed_stats st;
        amx_compressed_clip_stats(c, &st);
        CHECK_EQ_INT(st.bytes, amx_compressed_clip_size(c));
        CHECK_EQ_INT(st.source_keys, source_keys(a));
        CHECK_NEAR(st.bytes_per_source_key, (double)st.bytes / (double)source_keys(a), 1e-12);
        CHECK(st.stored_keys > 0 && st.stored_keys < st.source_keys);
        if (ti == 1)
            CHECK(st.bytes < previous); /* a looser tolerance gives a smaller clip */
        previous = st.bytes;
        free(times);
        amx_compressed_clip_free(c);
    }
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* A root rotating a child at distance `arm` (metres): the root's track is
 * identity except key 15, rotated by 0.005 degree about z. */
static void bump_rig(float arm, amx_skeleton **s, amx_animation **a)
{
    amx_bone_desc bones[2];
    memset(bones, 0, sizeof bones);
    bones[0].name = "root", bones[0].parent = -1;
    bones[1].name = "hand", bones[1].parent = 0, bones[1].pos = amx_vec3_make(arm, 0.0f, 0.0f);
    CHECK_RESULT(amx_skeleton_create(bones, 2, NULL, s, NULL), AMX_OK);
    float times[31];
    amx_quat q[31];
    for (int k = 0; k < 31; k++) {
        times[k] = (float)k / 30.0f;
        q[k] = k == 15 ? amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 0.005f / 57.29578f) : amx_quat_identity();
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR, d.type = AMX_TYPE_QUAT, d.key_count = 31, d.times = times, d.values.q = q;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    const char *name = "root.rotquat";
    amx_animation_desc ad = {"bump", &name, &t, 1, false, 0.0f};
    CHECK_RESULT(amx_animation_create(&ad, NULL, a, NULL), AMX_OK);
}

TEST(chain_error_rejects_removal)
{
    /* Removing key 15 changes the root by 0.005 degree: within the 0.01 degree
     * tolerance, and the root's own tips (100 mm) move 0.0087 mm, within
     * 0.1 mm - a per-joint criterion accepts it. With the hand 10 m away the
     * hand moves 2 * 10 m * sin(0.0025 deg) = 0.87 mm: the chain criterion
     * must keep the key. With the hand 5 cm away, the key may go. */
    double theta = 0.005 / DEG_PER_RAD;
    CHECK(theta * DEG_PER_RAD < 0.01 && 0.1 * theta * 1e3 < 0.1); /* per joint: accepted */
    CHECK(2.0 * 10.0 * sin(theta / 2.0) * 1e3 > 0.8);             /* the far child: 0.87 mm */
    const float arms[2] = {10.0f, 0.05f};
    for (int i = 0; i < 2; i++) {
        amx_skeleton *s = NULL;
        amx_animation *a = NULL;
        bump_rig(arms[i], &s, &a);
        amx_compressed_clip *c = NULL;
        amx_compress_report rep;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, &rep, NULL), AMX_OK);
        amx_compressed_stats st;
        amx_compressed_clip_stats(c, &st);
        uint32_t count;
        float *times = clip_times(c, 3, &count);
        measured m = measure(s, a, c, 1e-3, 0.1, times, count);
        amx_pose *p = NULL;
        CHECK_RESULT(amx_pose_create(2, s, NULL, &p), AMX_OK);
        amx_compressed_clip_sample(c, 0.5f, NULL, p);
        double kept_angle = quat_angle(amx_quat_identity(), p->rotations[0]) * DEG_PER_RAD;
        printf("hand at %g m: %llu stored keys, root at the bump %.5f deg, max error %.4f mm %.5f deg\n",
               (double)arms[i], (unsigned long long)st.stored_keys, kept_angle, m.mm, m.deg);
        CHECK(m.mm <= 0.1 + SLACK_MM && m.deg <= 0.01 + SLACK_DEG);
        if (i == 0) {
            CHECK(st.stored_keys >= 3);           /* the bump is kept */
            CHECK_NEAR(kept_angle, 0.005, 0.0006); /* at its value, within the quantisation share */
        } else {
            CHECK_EQ_INT(st.stored_keys, 0); /* held at the rest value */
        }
        free(times);
        amx_pose_free(p);
        amx_compressed_clip_free(c);
        amx_animation_free(a);
        amx_skeleton_free(s);
    }
}

static bool poses_equal(const amx_pose *a, const amx_pose *b)
{
    size_t n = a->bone_count;
    return memcmp(a->translations, b->translations, n * sizeof(amx_vec3)) == 0 &&
           memcmp(a->rotations, b->rotations, n * sizeof(amx_quat)) == 0 &&
           memcmp(a->scales, b->scales, n * sizeof(amx_vec3)) == 0;
}

TEST(forward_backward_random_identical)
{
    amx_skeleton *s = rig_skeleton();
    for (int loop = 0; loop < 2; loop++) {
        amx_animation *a = rig_animation(s, loop != 0);
        amx_compressed_clip *c = NULL;
        amx_compressed_context *ctx = NULL, *other = NULL;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
        CHECK_RESULT(amx_compressed_context_create(c, NULL, &ctx), AMX_OK);
        CHECK_RESULT(amx_compressed_context_create(c, NULL, &other), AMX_OK);
        amx_pose *p = NULL, *q = NULL;
        CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
        CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &q), AMX_OK);
        enum { N = 700 };
        float times[N];
        uint64_t rng = amx_test_seed();
        for (int i = 0; i < N; i++) /* forward at 60 Hz from before the start to past two periods */
            times[i] = -0.2f + (float)i / 60.0f;
        int mismatches = 0;
        for (int pass = 0; pass < 3; pass++) { /* forward, backward, random */
            for (int i = 0; i < N; i++) {
                int j = pass == 0 ? i : pass == 1 ? N - 1 - i : (int)(amx_test_rand_u32(&rng) % N);
                amx_compressed_clip_sample(c, times[j], ctx, p);
                amx_compressed_clip_sample(c, times[j], NULL, q);
                mismatches += !poses_equal(p, q);
                amx_compressed_clip_sample(c, times[j], other, q); /* a second user, random order */
                mismatches += !poses_equal(p, q);
            }
            amx_compressed_context_reset(other);
        }
        CHECK_EQ_INT(mismatches, 0);
        /* Non-finite time or a pose of another size: nothing written. */
        amx_pose *small = NULL;
        CHECK_RESULT(amx_pose_create(2, NULL, NULL, &small), AMX_OK);
        amx_pose_set_rest(q, s);
        memcpy(p->translations, q->translations, RIG_BONES * sizeof(amx_vec3));
        memcpy(p->rotations, q->rotations, RIG_BONES * sizeof(amx_quat));
        memcpy(p->scales, q->scales, RIG_BONES * sizeof(amx_vec3));
        amx_compressed_clip_sample(c, NAN, ctx, p);
        amx_compressed_clip_sample(c, INFINITY, NULL, p);
        CHECK(poses_equal(p, q));
        amx_compressed_clip_sample(c, 0.5f, NULL, small);
        CHECK(small->translations[0].x == 0.0f);
        amx_pose_free(small);
        amx_pose_free(p), amx_pose_free(q);
        amx_compressed_context_free(ctx), amx_compressed_context_free(other);
        amx_compressed_clip_free(c);
        amx_animation_free(a);
    }
    amx_skeleton_free(s);
}

TEST(loop_clip)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, true);
    amx_compressed_clip *c = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
    CHECK(amx_compressed_clip_loops(c));
    float period = amx_compressed_clip_end(c) - amx_compressed_clip_begin(c);
    CHECK_NEAR(period, 2.0, 1e-6);
    /* Times over three periods and before the start, against the looping source. */
    enum { N = 400 };
    float times[N];
    for (int i = 0; i < N; i++)
        times[i] = -1.0f + (float)i * 7.0f / (float)N;
    measured m = measure(s, a, c, 1e-3, 0.1, times, N);
    printf("loop clip over [-1, 6] s: max %.4f mm %.5f deg\n", m.mm, m.deg);
    CHECK(m.mm <= 0.1 + SLACK_MM && m.deg <= 0.01 + SLACK_DEG);
    amx_pose *p = NULL, *q = NULL;
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &q), AMX_OK);
    amx_compressed_clip_sample(c, 0.0f, NULL, p); /* the end wraps to the start */
    amx_compressed_clip_sample(c, 2.0f, NULL, q);
    CHECK(poses_equal(p, q));
    amx_compressed_clip_sample(c, 0.25f, NULL, p);
    amx_compressed_clip_sample(c, 4.25f, NULL, q);
    CHECK(poses_equal(p, q));
    amx_pose_free(p), amx_pose_free(q);
    amx_compressed_clip_free(c);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* One-track animation of b0's rotation at the given key times (kind LINEAR or BEZIER). */
static amx_animation *times_animation(const float *times, uint32_t n, amx_track_kind kind)
{
    amx_quat q[8];
    for (uint32_t k = 0; k < n; k++)
        q[k] = amx_quat_from_angle_axis(amx_vec3_make(0, 1, 0), 0.3f * (float)k);
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind, d.type = AMX_TYPE_QUAT, d.key_count = n, d.times = times, d.values.q = q;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    const char *name = "b0.rotquat";
    amx_animation_desc ad = {"t", &name, &t, 1, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

TEST(frame_grids)
{
    amx_skeleton *s = rig_skeleton();
    static const float uniform[5] = {0.0f, 0.04f, 0.08f, 0.12f, 0.16f};   /* 25 Hz */
    static const float irregular[5] = {0.0f, 0.1f, 0.25f, 0.7f, 1.0f};    /* a time table */
    struct {
        const float *times;
        amx_track_kind kind;
        float option;
        double rate;
        uint32_t frames;
    } cases[] = {
        {uniform, AMX_TRACK_KIND_LINEAR, 0.0f, 25.0, 5},
        {irregular, AMX_TRACK_KIND_LINEAR, 0.0f, 0.0, 5},
        {irregular, AMX_TRACK_KIND_BEZIER, 0.0f, 480.0, 481}, /* curves: 30..240 Hz depart between frames */
        {irregular, AMX_TRACK_KIND_LINEAR, 50.0f, 50.0, 51},
        {irregular, AMX_TRACK_KIND_LINEAR, 33.0f, 33.0, 34},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        amx_animation *a = times_animation(cases[i].times, 5, cases[i].kind);
        amx_compress_options o = {0.0f, 0.0f, 0.0f, 0.0f, cases[i].option, false};
        amx_compressed_clip *c = NULL;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &o, NULL, &c, NULL, NULL), AMX_OK);
        amx_compressed_stats st;
        amx_compressed_clip_stats(c, &st);
        CHECK_NEAR(amx_compressed_clip_sample_rate(c), cases[i].rate, 1e-3);
        CHECK_EQ_INT(st.frame_count, cases[i].frames);
        /* The time table reproduces the keys: exact at every key. */
        if (cases[i].rate == 0.0)
            for (uint32_t k = 0; k < 5; k++)
                CHECK(amx__cframe_time(c, k) == cases[i].times[k]);
        amx_compressed_clip_free(c);
        amx_animation_free(a);
    }
    /* An animation without any bound track: one frame, every channel at rest. */
    amx_animation_desc ad = {"empty", NULL, NULL, 0, true, 1.0f};
    amx_animation *empty = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &empty, NULL), AMX_OK);
    amx_compressed_clip *c = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, empty, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
    amx_compressed_stats st;
    amx_compressed_clip_stats(c, &st);
    CHECK(st.rest_channels == 3u * RIG_BONES && st.frame_count == 1 && st.bytes_per_source_key == 0.0);
    amx_compressed_clip_free(c);
    amx_animation_free(empty);
    amx_skeleton_free(s);
}

static amx_animation *step_animation(const amx_skeleton *s, amx_track **tracks);

/* Every allocation failure of a build: LINEAR tracks, step tracks (a time
 * table from their key times), a curve (several builds and measures: the
 * automatic curve rate). */
TEST(allocation_failures)
{
    amx_skeleton *s = rig_skeleton();
    static const float irregular[5] = {0.0f, 0.1f, 0.25f, 0.7f, 1.0f};
    amx_track *step_tracks[4];
    amx_animation *anims[3] = {rig_animation(s, false), step_animation(s, step_tracks),
                               times_animation(irregular, 5, AMX_TRACK_KIND_BEZIER)};
    long points = 0, all = 0;
    for (int which = 0; which < 3; which++, all += points, points = 0) {
        const amx_animation *a = anims[which];
        for (int persistent = 0; persistent < 2; persistent++)
            for (long fail = 1;; fail++) {
                amx_test_allocator ta;
                amx_test_allocator_init(&ta, fail);
                ta.persistent = persistent;
                amx_compressed_clip *sentinel = (amx_compressed_clip *)(uintptr_t)0x5EED, *c = sentinel;
                amx_compress_report rep, fresh;
                memset(&rep, 0xAB, sizeof rep);
                memcpy(&fresh, &rep, sizeof rep);
                amx_error e;
                amx_result r = amx_compressed_clip_create(s, a, NULL, NULL, &ta.allocator, &c, &rep, &e);
                if (r == AMX_OK) {
                    amx_compressed_context *ctx = NULL;
                    amx_test_allocator tb;
                    amx_test_allocator_init(&tb, 1);
                    CHECK_RESULT(amx_compressed_context_create(c, &tb.allocator, &ctx), AMX_ERR_OUT_OF_MEMORY);
                    CHECK(ctx == NULL && tb.live_blocks == 0);
                    amx_compressed_clip_free(c);
                    CHECK_EQ_INT(ta.live_blocks, 0);
                    break;
                }
                points++;
                CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
                CHECK(e.code == AMX_ERR_OUT_OF_MEMORY && e.message[0]);
                CHECK(c == sentinel && memcmp(&rep, &fresh, sizeof rep) == 0);
                CHECK_EQ_INT(ta.live_blocks, 0);
            }
        printf("animation %d: %ld allocation failure points\n", which, points);
        CHECK(points >= 8);
    }
    CHECK(all >= 24);
    for (int which = 0; which < 3; which++)
        amx_animation_free(anims[which]);
    amx_skeleton_free(s);
}

/* ---- serialised clips ---- */

static void check_same_samples(const amx_compressed_clip *a, const amx_compressed_clip *b, const amx_skeleton *s)
{
    uint32_t n = amx_skeleton_bone_count(s);
    amx_pose *p = NULL, *q = NULL;
    CHECK_RESULT(amx_pose_create(n, s, NULL, &p), AMX_OK);
    CHECK_RESULT(amx_pose_create(n, s, NULL, &q), AMX_OK);
    float begin = amx_compressed_clip_begin(a), span = amx_compressed_clip_end(a) - begin;
    int mismatches = 0;
    for (int i = -5; i < 305; i++) {
        float t = begin + span * (float)i / 300.0f;
        amx_compressed_clip_sample(a, t, NULL, p);
        amx_compressed_clip_sample(b, t, NULL, q);
        mismatches += !poses_equal(p, q);
    }
    CHECK_EQ_INT(mismatches, 0);
    amx_pose_free(p), amx_pose_free(q);
}

/* Saves c, loads it back, checks the copy, and returns the bytes (caller frees). */
static amx_buffer round_trip(const amx_compressed_clip *c, const amx_skeleton *s)
{
    amx_buffer bytes, again;
    amx_compressed_clip *loaded = NULL;
    amx_error e;
    CHECK_RESULT(amx_compressed_clip_save(c, NULL, &bytes, &e), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_load(bytes.data, bytes.size, s, NULL, &loaded, &e), AMX_OK);
    if (!loaded)
        return bytes;
    amx_compressed_stats x, y;
    amx_compressed_clip_stats(c, &x);
    amx_compressed_clip_stats(loaded, &y);
    CHECK(memcmp(&x, &y, sizeof x) == 0);
    CHECK(amx_compressed_clip_loops(c) == amx_compressed_clip_loops(loaded));
    check_same_samples(c, loaded, s);
    CHECK_RESULT(amx_compressed_clip_save(loaded, NULL, &again, &e), AMX_OK);
    CHECK(again.size == bytes.size && memcmp(again.data, bytes.data, bytes.size) == 0); /* deterministic */
    amx_buffer_free(&again);
    amx_compressed_clip_free(loaded);
    return bytes;
}

static void reseal(unsigned char *p, size_t size)
{
    uint32_t crc = amx__crc32(0, p + 20, size - 20);
    for (int k = 0; k < 4; k++)
        p[16 + k] = (unsigned char)(crc >> (8 * k));
}

TEST(save_load)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *looped = rig_animation(s, true);
    static const float irregular[5] = {0.0f, 0.1f, 0.25f, 0.7f, 1.0f};
    amx_animation *table = times_animation(irregular, 5, AMX_TRACK_KIND_LINEAR);
    amx_compress_options dense = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, true};
    amx_compressed_clip *clips[3] = {NULL, NULL, NULL};
    CHECK_RESULT(amx_compressed_clip_create(s, looped, NULL, NULL, NULL, &clips[0], NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, table, NULL, NULL, NULL, &clips[1], NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, looped, NULL, &dense, NULL, &clips[2], NULL, NULL), AMX_OK);
    for (int i = 0; i < 3; i++) {
        amx_buffer b = round_trip(clips[i], s);
        amx_buffer_free(&b);
    }
    amx_buffer bytes = round_trip(clips[0], s);
    unsigned char *p = (unsigned char *)bytes.data, *copy = (unsigned char *)malloc(bytes.size + 1);
    amx_compressed_clip *sentinel = (amx_compressed_clip *)(uintptr_t)0x5EED, *out = sentinel;
    amx_error e;
    /* Every truncation, a byte too many, magic, version, checksum. */
    int wrong = 0;
    for (size_t n = 0; n < bytes.size; n++) {
        amx_result r = amx_compressed_clip_load(p, n, s, NULL, &out, &e);
        wrong += r != AMX_ERR_TRUNCATED && !(n == 0 && r == AMX_ERR_TRUNCATED);
    }
    CHECK_EQ_INT(wrong, 0);
    memcpy(copy, p, bytes.size);
    copy[bytes.size] = 0;
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size + 1, s, NULL, &out, &e), AMX_ERR_INVALID_DATA);
    copy[0] = 'X';
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size, s, NULL, &out, &e), AMX_ERR_BAD_MAGIC);
    memcpy(copy, p, bytes.size);
    copy[4] = 3;
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size, s, NULL, &out, &e), AMX_ERR_BAD_VERSION);
    copy[4] = 0;
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size, s, NULL, &out, &e), AMX_ERR_BAD_VERSION);
    /* Version 1 (no step channels) is still read. */
    copy[4] = 1;
    amx_compressed_clip *v1 = NULL;
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size, s, NULL, &v1, &e), AMX_OK);
    if (v1)
        check_same_samples(clips[0], v1, s);
    amx_compressed_clip_free(v1);
    memcpy(copy, p, bytes.size);
    copy[bytes.size / 2] ^= 0x10;
    CHECK_RESULT(amx_compressed_clip_load(copy, bytes.size, s, NULL, &out, &e), AMX_ERR_CHECKSUM);
    CHECK(out == sentinel);
    /* Another skeleton (same bone count, other names). */
    amx_bone_desc bones[RIG_BONES];
    memset(bones, 0, sizeof bones);
    char names[RIG_BONES][8];
    for (unsigned b = 0; b < RIG_BONES; b++) {
        snprintf(names[b], sizeof names[b], "x%u", b);
        bones[b].name = names[b], bones[b].parent = (int32_t)b - 1;
    }
    amx_skeleton *other = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, RIG_BONES, NULL, &other, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_load(p, bytes.size, other, NULL, &out, &e), AMX_ERR_INVALID_DATA);
    CHECK(strstr(e.message, "another skeleton") != NULL && out == sentinel);
    /* Random changes behind a valid checksum: rejected with INVALID_DATA or
     * LIMIT, or a valid clip that samples safely (ASan and UBSan watch). */
    uint64_t rng = amx_test_seed();
    size_t structured = bytes.size - clips[0]->stream_bytes;
    int rejected = 0, accepted = 0, other_codes = 0;
    amx_pose *pose = NULL;
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &pose), AMX_OK);
    for (int i = 0; i < 3000; i++) {
        memcpy(copy, p, bytes.size);
        int changes = 1 + (int)(amx_test_rand_u32(&rng) % 4u);
        for (int k = 0; k < changes; k++) { /* in the fields before the bit stream (any stream bits are valid) */
            size_t at = 20u + amx_test_rand_u32(&rng) % (uint32_t)(structured - 20u);
            unsigned value = k % 2 ? amx_test_rand_u32(&rng) : (unsigned)copy[at] ^ (1u << (k % 8));
            copy[at] = (unsigned char)(value & 0xFFu);
        }
        reseal(copy, bytes.size);
        amx_compressed_clip *c = NULL;
        amx_result r = amx_compressed_clip_load(copy, bytes.size, s, NULL, &c, &e);
        if (r == AMX_OK) {
            for (int k = -2; k < 40; k++)
                amx_compressed_clip_sample(c, (float)k * 0.06f, NULL, pose);
            amx_compressed_clip_free(c);
            accepted++;
        } else {
            rejected++;
            other_codes += r != AMX_ERR_INVALID_DATA && r != AMX_ERR_LIMIT;
        }
    }
    printf("3000 resealed mutations: %d rejected, %d accepted (sampled safely)\n", rejected, accepted);
    CHECK_EQ_INT(other_codes, 0);
    CHECK(rejected > 1000);
    /* Allocation failures of save and load. */
    for (long fail = 1; fail <= 3; fail++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, fail);
        amx_buffer b;
        amx_result r = amx_compressed_clip_save(clips[0], &ta.allocator, &b, &e);
        if (r == AMX_OK)
            amx_buffer_free(&b);
        else
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        amx_compressed_clip *c = NULL;
        r = amx_compressed_clip_load(p, bytes.size, s, &ta.allocator, &c, &e);
        if (r == AMX_OK)
            amx_compressed_clip_free(c);
        else
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK_RESULT(amx_compressed_clip_load(NULL, 10, s, NULL, &out, &e), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_compressed_clip_save(NULL, NULL, &bytes, &e), AMX_ERR_INVALID_ARGUMENT);
    amx_pose_free(pose);
    amx_skeleton_free(other);
    free(copy);
    amx_buffer_free(&bytes);
    for (int i = 0; i < 3; i++)
        amx_compressed_clip_free(clips[i]);
    amx_animation_free(table);
    amx_animation_free(looped);
    amx_skeleton_free(s);
}

/* Little-endian 32-bit field at byte p and 32 bits at bit position pos of a stream. */
static void put_u32_at(unsigned char *p, uint32_t v)
{
    for (int k = 0; k < 4; k++)
        p[k] = (unsigned char)(v >> (8 * k));
}

static void put_bits32(unsigned char *stream, uint64_t pos, uint32_t v)
{
    for (unsigned k = 0; k < 32; k++, pos++) {
        unsigned char bit = (unsigned char)(1u << (pos & 7u));
        stream[pos >> 3] = (unsigned char)((v >> k) & 1u ? stream[pos >> 3] | bit : stream[pos >> 3] & ~bit);
    }
}

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Index of the first channel of clip c with the given mode and kind (rotation or not), or -1. */
static int find_channel(const amx_compressed_clip *c, uint8_t mode, bool rotation)
{
    for (uint32_t i = 0; i < c->channel_count; i++)
        if (c->channels[i].mode == mode && (c->channels[i].channel == AMX__CC_ROT) == rotation)
            return (int)i;
    return -1;
}

/* Loads bytes[size] after resealing; the result, *out untouched on failure. */
static amx_result load_resealed(unsigned char *bytes, size_t size, const amx_skeleton *s, amx_test_allocator *ta)
{
    amx_compressed_clip *sentinel = (amx_compressed_clip *)(uintptr_t)0x5EED, *out = sentinel;
    amx_error e;
    reseal(bytes, size);
    amx_result r = amx_compressed_clip_load(bytes, size, s, ta ? &ta->allocator : NULL, &out, &e);
    if (r == AMX_OK)
        amx_compressed_clip_free(out);
    else
        CHECK(out == sentinel && e.message[0] != 0);
    return r;
}

/* Values a loaded clip could decode but not sample into a finite pose (found
 * by fuzz_compressed): raw keys of the stream that are not finite, not unit
 * rotations, or so large that interpolating them overflows; quantised ranges
 * whose codes decode beyond the float range (or, for rotations, beyond unit
 * components); and counts announcing more array bytes than the input holds,
 * which once made the loader allocate gigabytes for a 132-byte input. Field
 * offsets from docs/format.md: channel descriptors of 47 bytes from byte 100
 * (min x3 then step x3), the stream last, the stream byte count at byte 80. */
TEST(load_rejects_unsafe_values)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation *a = rig_animation(s, false);
    amx_compress_options tight = {0.0f, 1e-6f, 1e-6f, 0.0f, 0.0f, true};
    amx_compressed_clip *raw = NULL, *quant = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &tight, NULL, &raw, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &quant, NULL, NULL), AMX_OK);
    int raw_rot = find_channel(raw, AMX__CM_RAW, true), raw_vec = find_channel(raw, AMX__CM_RAW, false);
    int q_rot = find_channel(quant, AMX__CM_QUANT, true), q_vec = find_channel(quant, AMX__CM_QUANT, false);
    CHECK(raw_rot >= 0 && raw_vec >= 0 && q_rot >= 0 && q_vec >= 0);
    amx_buffer rb = round_trip(raw, s), qb = round_trip(quant, s);
    unsigned char *copy = (unsigned char *)malloc(rb.size > qb.size ? rb.size : qb.size);
    size_t stream_at = rb.size - raw->stream_bytes;
    if (raw_rot >= 0 && raw_vec >= 0) {
        const amx__cchannel *rot = &raw->channels[raw_rot], *vec = &raw->channels[raw_vec];
        struct {
            const amx__cchannel *ch;
            uint32_t key, component;
            float value;
        } cases[] = {
            {vec, 0, 0, NAN},          {vec, 3, 1, INFINITY},     {vec, 1, 2, 3e38f},  {vec, 2, 0, -2e38f},
            {rot, 0, 3, NAN},          {rot, 1, 0, 0.5f},         {rot, 2, 3, 0.0f},   {rot, 1, 1, 1e30f},
        };
        for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
            memcpy(copy, rb.data, rb.size);
            uint64_t pos = cases[i].ch->bit_offset + (uint64_t)cases[i].key * cases[i].ch->key_bits +
                           32u * cases[i].component;
            put_bits32(copy + stream_at, pos, float_bits(cases[i].value));
            CHECK_RESULT(load_resealed(copy, rb.size, s, NULL), AMX_ERR_INVALID_DATA);
        }
        /* The same change to a value that is still valid loads. */
        memcpy(copy, rb.data, rb.size);
        put_bits32(copy + stream_at, vec->bit_offset, float_bits(1e37f));
        CHECK_RESULT(load_resealed(copy, rb.size, s, NULL), AMX_OK);
    }
    if (q_rot >= 0 && q_vec >= 0) {
        struct {
            int channel;
            uint32_t field; /* 0..2 min, 3..5 step */
            float value;
        } cases[] = {
            {q_vec, 3, 1e38f}, {q_vec, 0, 2e38f}, {q_vec, 4, -1e37f}, {q_rot, 0, 1.5f}, {q_rot, 3, 1.0f},
        };
        for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
            memcpy(copy, qb.data, qb.size);
            const amx__cchannel *ch = &quant->channels[cases[i].channel];
            uint32_t field = cases[i].field, k = field % 3u;
            /* The decoded range of component k: min .. min + (2^bits - 1) step. */
            double min = field < 3u ? (double)cases[i].value : (double)ch->min[k];
            double step = field < 3u ? (double)ch->step[k] : (double)cases[i].value;
            double top = min + (double)((1u << ch->bits[k]) - 1u) * step;
            double limit = cases[i].channel == q_rot ? 1.01 : 1e38;
            bool bad = fabs(min) > limit || fabs(top) > limit;
            CHECK(bad); /* every case leaves the range */
            put_u32_at(copy + 100u + 47u * (uint32_t)cases[i].channel + 4u * field, float_bits(cases[i].value));
            CHECK_RESULT(load_resealed(copy, qb.size, s, NULL), bad ? AMX_ERR_INVALID_DATA : AMX_OK);
        }
        /* Stream byte count of 4 GB: rejected before any allocation. */
        memcpy(copy, qb.data, qb.size);
        put_u32_at(copy + 80u, 0xFFFFFFF0u);
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        CHECK_RESULT(load_resealed(copy, qb.size, s, &ta), AMX_ERR_INVALID_DATA);
        CHECK_EQ_INT(ta.allocations, 0);
    }
    free(copy);
    amx_buffer_free(&rb);
    amx_buffer_free(&qb);
    amx_compressed_clip_free(raw);
    amx_compressed_clip_free(quant);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* Keys 1e-41 s apart in a time table (1 / 1e-41 overflows to inf): the
 * interpolation parameter at the first key was 0 * inf = NaN, a NaN pose
 * (found by fuzz_compressed on a loaded clip; a built one had it too). By hand:
 * b0.pos goes 0 -> 0.5 in x at once, linearly to 0.6 at t = 0.3337 (a time no
 * uniform grid up to 1000 Hz holds: a time table), then to 1 at t = 1. */
TEST(keys_closer_than_float_inverse)
{
    amx_skeleton *s = rig_skeleton();
    const float times[4] = {0.0f, 1e-41f, 0.3337f, 1.0f};
    const amx_vec3 v[4] = {{0.0f, 1.0f, 0.0f}, {0.5f, 1.0f, 0.0f}, {0.6f, 1.0f, 0.0f}, {1.0f, 1.0f, 0.0f}};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR, d.type = AMX_TYPE_VEC3, d.key_count = 4, d.times = times, d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    const char *name = "b0.pos";
    amx_animation_desc ad = {"jump", &name, &t, 1, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    amx_compressed_clip *c = NULL;
    amx_compress_report rep;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, &rep, NULL), AMX_OK);
    amx_pose *p = NULL;
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
    if (c && p) {
        CHECK(amx_compressed_clip_sample_rate(c) == 0.0); /* a time table */
        amx_compressed_stats st;
        amx_compressed_clip_stats(c, &st);
        CHECK_EQ_INT(st.frame_count, 4); /* its frames: the key times */
        for (uint32_t f = 0; f < 4 && st.frame_count == 4; f++)
            CHECK(amx_compressed_clip_frame_time(c, f) == times[f]);
        CHECK(amx_compressed_clip_frame_time(c, 4) == 0.0f);
        CHECK(isfinite(rep.max_position_error_mm));
        const float at[5] = {0.0f, 1e-41f, 0.3337f, 0.66685f, 1.0f}, x[5] = {0.0f, 0.5f, 0.6f, 0.8f, 1.0f};
        amx_buffer bytes = round_trip(c, s);
        for (int i = 0; i < 5; i++) {
            amx_compressed_clip_sample(c, at[i], NULL, p);
            CHECK_NEAR(p->translations[0].x, x[i], 1e-4);
            CHECK_NEAR(p->translations[0].y, 1.0, 1e-4);
        }
        amx_buffer_free(&bytes);
    }
    amx_pose_free(p);
    amx_compressed_clip_free(c);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* ---- step tracks ---- */

/* A hold track: CONSTANT, or BEZIER with every key a step (vec3: zero
 * tangents); rotations about (0.3, 1, 0.2) after the rest rotation, angles
 * `values`, or positions (values, 1, -values). */
static amx_track *step_track(amx_type type, bool bezier, const float *times, const float *values, uint32_t n,
                             bool loop, float range_end, const amx_skeleton *s, uint32_t bone)
{
    amx_vec3 v[8];
    amx_quat q[8];
    float tangents[3 * 8];
    bool steps[8];
    amx_bone_desc rest;
    amx_skeleton_bone(s, bone, &rest);
    for (uint32_t k = 0; k < n; k++) {
        v[k] = amx_vec3_make(values[k], 1.0f, -values[k]);
        q[k] = amx_quat_normalize(
            amx_quat_mul(rest.rot, amx_quat_from_angle_axis(amx_vec3_make(0.3f, 1.0f, 0.2f), values[k])));
        steps[k] = true;
    }
    memset(tangents, 0, sizeof tangents);
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = bezier ? AMX_TRACK_KIND_BEZIER : AMX_TRACK_KIND_CONSTANT;
    d.type = type, d.key_count = n, d.times = times, d.loop = loop;
    if (type == AMX_TYPE_QUAT)
        d.values.q = q;
    else
        d.values.v3 = v;
    if (bezier) {
        d.step = steps;
        d.in_tangents = d.out_tangents = type == AMX_TYPE_QUAT ? NULL : tangents;
    }
    if (range_end > 0.0f)
        d.range_unlocked = true, d.range_begin = 0.0f, d.range_end = range_end;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* b1 rotation CONSTANT (keys at 0, 0.13, 0.4, 0.41, 0.9 s), b0 position
 * BEZIER steps (0, 0.25, 0.5, 0.77), b3 rotation CONSTANT looping over
 * [0, 0.3) (keys 0, 0.1, 0.2: changes every 0.1 s up to 1 s), b2 rotation
 * LINEAR at 30 Hz over [0, 1]. */
static amx_animation *step_animation(const amx_skeleton *s, amx_track **tracks)
{
    static const float t1[5] = {0.0f, 0.13f, 0.4f, 0.41f, 0.9f}, v1[5] = {0.1f, -0.4f, 0.7f, 0.2f, -0.3f};
    static const float t0[4] = {0.0f, 0.25f, 0.5f, 0.77f}, v0[4] = {0.05f, -0.08f, 0.12f, 0.0f};
    static const float t3[3] = {0.0f, 0.1f, 0.2f}, v3[3] = {0.3f, -0.2f, 0.5f};
    static const char *const names[4] = {"b1.rotquat", "b0.pos", "b3.rotquat", "b2.rotquat"};
    tracks[0] = step_track(AMX_TYPE_QUAT, false, t1, v1, 5, false, 0.0f, s, 1);
    tracks[1] = step_track(AMX_TYPE_VEC3, true, t0, v0, 4, false, 0.0f, s, 0);
    tracks[2] = step_track(AMX_TYPE_QUAT, false, t3, v3, 3, true, 0.3f, s, 3);
    tracks[3] = rig_track(AMX_TYPE_QUAT, 2, SHAPE_SMOOTH, 31, false, s);
    amx_animation_desc ad = {"steps", names, tracks, 4, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

/* Every frame time, its float neighbours and 7 points between frames, and
 * extra[n] with 2 floats on each side, within [begin, end]. */
static float *dense_times(const amx_compressed_clip *c, const float *extra, uint32_t n, uint32_t *count)
{
    uint32_t between, m = 0;
    float *t = clip_times(c, 7, &between);
    float *all = (float *)malloc((size_t)(between + 2u * c->frame_count + 5u * n) * sizeof *all);
    for (uint32_t i = 0; i < between; i++)
        all[m++] = t[i];
    for (uint32_t f = 0; f < c->frame_count; f++) {
        all[m++] = nextafterf(amx__cframe_time(c, f), -INFINITY);
        all[m++] = nextafterf(amx__cframe_time(c, f), INFINITY);
    }
    for (uint32_t i = 0; i < n; i++) {
        float x = nextafterf(nextafterf(extra[i], -INFINITY), -INFINITY);
        for (int k = 0; k < 5; k++, x = nextafterf(x, INFINITY))
            all[m++] = x;
    }
    free(t);
    uint32_t kept = 0;
    for (uint32_t i = 0; i < m; i++)
        if (all[i] >= c->begin && all[i] <= c->end)
            all[kept++] = all[i];
    *count = kept;
    return all;
}

static const amx__cchannel *channel_of(const amx_compressed_clip *c, uint32_t bone, uint8_t kind)
{
    for (uint32_t i = 0; i < c->channel_count; i++)
        if (c->channels[i].bone == bone && c->channels[i].channel == kind)
            return &c->channels[i];
    return NULL;
}

/* Step tracks are held, not interpolated: with raw channels (tolerances of
 * 1e-6) the sampled values are the source's amx_track_eval bit for bit at
 * every frame, just before and after it and between frames, loaded or not;
 * reduction keeps the first frame, the frames where the value changes and
 * the last one (by hand: 6 keys for b1, 5 for b0, 11 for b3); with the default
 * tolerances the independent measure holds at the same times. The grid: the
 * union of the key times (35 frames: 31 at 30 Hz and 0.13, 0.25, 0.41, 0.77),
 * and with sample_rate 30 the same times (the step times off the 30 Hz grid
 * are added as a time table). */
TEST(step_tracks_exact)
{
    amx_skeleton *s = rig_skeleton();
    amx_track *tracks[4];
    amx_animation *a = step_animation(s, tracks);
    amx_pose *p = NULL;
    CHECK_RESULT(amx_pose_create(RIG_BONES, s, NULL, &p), AMX_OK);
    /* Where the step tracks may change: their keys, the loop's repeated every 0.3 s. */
    static const float loop_keys[3] = {0.0f, 0.1f, 0.2f};
    float changes[16] = {0.13f, 0.4f, 0.41f, 0.9f, 0.25f, 0.5f, 0.77f};
    for (int n = 1; n <= 9; n++)
        changes[6 + n] = (float)((double)loop_keys[n % 3] + (double)(n / 3) * (double)0.3f);
    static const struct {
        uint32_t bone;
        uint8_t kind;
        uint32_t track, keys;
    } steps[3] = {{1, AMX__CC_ROT, 0, 6}, {0, AMX__CC_POS, 1, 5}, {3, AMX__CC_ROT, 2, 11}};
    for (int rate = 0; rate < 2; rate++) {
        amx_compress_options tight = {0.0f, 1e-6f, 1e-6f, 0.0f, rate ? 30.0f : 0.0f, false};
        amx_compressed_clip *c = NULL, *loaded = NULL;
        amx_error e;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &tight, NULL, &c, NULL, &e), AMX_OK);
        if (!c)
            continue;
        amx_buffer bytes = round_trip(c, s);
        CHECK_RESULT(amx_compressed_clip_load(bytes.data, bytes.size, s, NULL, &loaded, &e), AMX_OK);
        /* The 31 frames at 30 Hz, the 4 key times off them, the loop's changes
         * where they are not bit-equal to k / 30. */
        CHECK(amx_compressed_clip_sample_rate(c) == 0.0);
        CHECK_MSG(c->frame_count >= 35u && c->frame_count <= 35u + 9u, "%u frames", c->frame_count);
        for (int k = 0; k < 3; k++) {
            const amx__cchannel *ch = channel_of(c, steps[k].bone, steps[k].kind);
            CHECK(ch && ch->hold && ch->mode == AMX__CM_RAW);
            CHECK_MSG(ch && ch->key_count == steps[k].keys, "step channel %d: %u keys, expected %u", k,
                      ch ? ch->key_count : 0u, steps[k].keys);
        }
        const amx__cchannel *linear = channel_of(c, 2, AMX__CC_ROT);
        CHECK(linear && !linear->hold);
        uint32_t count;
        float *times = dense_times(c, changes, 16, &count);
        int mismatches = 0;
        for (uint32_t i = 0; i < count; i++)
            for (int which = 0; which < 2; which++) {
                amx_compressed_clip_sample(which ? loaded : c, times[i], NULL, p);
                for (int k = 0; k < 3; k++) {
                    amx_value v;
                    CHECK_RESULT(amx_track_eval(tracks[steps[k].track], times[i], NULL, &v), AMX_OK);
                    if (steps[k].kind == AMX__CC_ROT) {
                        amx_quat q = p->rotations[steps[k].bone];
                        mismatches += q.x != v.as.q.x || q.y != v.as.q.y || q.z != v.as.q.z || q.w != v.as.q.w;
                    } else {
                        amx_vec3 x = p->translations[steps[k].bone];
                        mismatches += x.x != v.as.v3.x || x.y != v.as.v3.y || x.z != v.as.v3.z;
                    }
                }
            }
        CHECK_EQ_INT(mismatches, 0);
        /* Default tolerances: the chain within them at the same times. */
        amx_compress_options defaults = {0.0f, 0.0f, 0.0f, 0.0f, rate ? 30.0f : 0.0f, false};
        amx_compressed_clip *d = NULL;
        amx_compress_report rep;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &defaults, NULL, &d, &rep, &e), AMX_OK);
        if (d) {
            measured m = measure(s, a, d, 1e-3, 0.1, times, count);
            printf("steps (%s): %u frames, measured %.4f mm %.5f deg, report %.4f mm %.5f deg\n",
                   rate ? "30 Hz + step times" : "key times", d->frame_count, m.mm, m.deg,
                   rep.max_position_error_mm, rep.max_rotation_error_deg);
            CHECK(m.mm <= 0.1 + SLACK_MM && m.deg <= 0.01 + SLACK_DEG);
            CHECK(rep.within_tolerance);
            amx_compressed_clip_free(d);
        }
        free(times);
        amx_buffer_free(&bytes);
        amx_compressed_clip_free(loaded);
        amx_compressed_clip_free(c);
    }
    amx_pose_free(p);
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* A step channel in a version 1 file, or an unknown channel flag, is refused
 * (docs/format.md: the last byte of the 47-byte descriptors from byte 100). */
TEST(load_rejects_step_flags)
{
    amx_skeleton *s = rig_skeleton();
    amx_track *tracks[4];
    amx_animation *a = step_animation(s, tracks);
    amx_compressed_clip *c = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, NULL, NULL), AMX_OK);
    if (c) {
        amx_buffer bytes = round_trip(c, s);
        unsigned char *copy = (unsigned char *)malloc(bytes.size);
        int hold = -1, moving = -1;
        for (uint32_t i = 0; i < c->channel_count; i++) {
            if (c->channels[i].hold && hold < 0)
                hold = (int)i;
            if (!c->channels[i].hold && moving < 0)
                moving = (int)i;
        }
        CHECK(hold >= 0 && moving >= 0);
        size_t at = 100u + 47u * (size_t)hold + 46u, at_moving = 100u + 47u * (size_t)moving + 46u;
        CHECK(((const unsigned char *)bytes.data)[at] == 2u || ((const unsigned char *)bytes.data)[at] == 3u);
        memcpy(copy, bytes.data, bytes.size);
        copy[4] = 1; /* version 1 has no step flag */
        CHECK_RESULT(load_resealed(copy, bytes.size, s, NULL), AMX_ERR_INVALID_DATA);
        for (unsigned bit = 2; bit < 8; bit++) {
            memcpy(copy, bytes.data, bytes.size);
            copy[at_moving] = (unsigned char)(copy[at_moving] | (1u << bit));
            CHECK_RESULT(load_resealed(copy, bytes.size, s, NULL), AMX_ERR_INVALID_DATA);
        }
        /* The step flag set on an interpolated channel is valid: it samples as a hold. */
        memcpy(copy, bytes.data, bytes.size);
        copy[at_moving] = (unsigned char)(copy[at_moving] | 2u);
        CHECK_RESULT(load_resealed(copy, bytes.size, s, NULL), AMX_OK);
        free(copy);
        amx_buffer_free(&bytes);
        amx_compressed_clip_free(c);
    }
    amx_animation_free(a);
    amx_skeleton_free(s);
}

/* ---- the embedded character of `animix demo` ---- */

/* shoot (a CONSTANT recoil on the right forearm) and walk (TCB legs) at the
 * default tolerances: the report within them, and the independent measure at
 * every frame, its neighbours and 7 points between frames agreeing. walk is
 * a curve source: its grid is the first automatic rate within the tolerances,
 * and the independent measure finds the rate below it outside them. */
TEST(embedded_character)
{
    amx_asset *asset = NULL;
    amx_error e;
    CHECK_RESULT(cli_demo_character_create(&asset, &e), AMX_OK);
    if (!asset)
        return;
    const amx_skeleton *s = amx_asset_skeleton(asset, 0);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    static const struct {
        const char *name;
        double rate; /* 0: a time table */
    } cases[2] = {{"shoot", 0.0}, {"walk", 480.0}};
    for (int i = 0; i < 2; i++) {
        uint32_t index = 0;
        CHECK_RESULT(amx_animation_set_find_animation(set, cases[i].name, &index), AMX_OK);
        const amx_animation *a = amx_animation_set_animation(set, index);
        amx_compressed_clip *c = NULL;
        amx_compress_report rep;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, NULL, NULL, &c, &rep, &e), AMX_OK);
        if (!c)
            continue;
        uint32_t count;
        float *times = dense_times(c, NULL, 0, &count);
        measured m = measure(s, a, c, 1e-3, 0.1, times, count);
        printf("%s: %u frames at %g Hz, %zu bytes, measured %.4f mm %.5f deg, report %.4f mm %.5f deg\n",
               cases[i].name, c->frame_count, amx_compressed_clip_sample_rate(c), amx_compressed_clip_size(c), m.mm,
               m.deg, rep.max_position_error_mm, rep.max_rotation_error_deg);
        CHECK(rep.within_tolerance && rep.max_position_error_mm <= 0.1 && rep.max_rotation_error_deg <= 0.01);
        CHECK(m.mm <= 0.1 + SLACK_MM && m.deg <= 0.01 + SLACK_DEG);
        CHECK_NEAR(amx_compressed_clip_sample_rate(c), cases[i].rate, 1e-6);
        uint32_t holds = 0;
        for (uint32_t k = 0; k < c->channel_count; k++)
            holds += c->channels[k].hold;
        CHECK_EQ_INT(holds, i == 0 ? 1 : 0); /* shoot: RightForeArm's rotation */
        amx_buffer bytes = round_trip(c, s);
        amx_buffer_free(&bytes);
        free(times);
        if (cases[i].rate > 0.0) { /* the rate below the one chosen departs between frames */
            amx_compress_options lower = {0.0f, 0.0f, 0.0f, 0.0f, (float)(cases[i].rate / 2.0), false};
            amx_compressed_clip *l = NULL;
            CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &lower, NULL, &l, &rep, &e), AMX_OK);
            if (l) {
                times = dense_times(l, NULL, 0, &count);
                m = measure(s, a, l, 1e-3, 0.1, times, count);
                printf("%s at %g Hz: measured %.4f mm %.5f deg, report %.4f mm (within: %s)\n", cases[i].name,
                       cases[i].rate / 2.0, m.mm, m.deg, rep.max_position_error_mm,
                       rep.within_tolerance ? "yes" : "no");
                CHECK(!rep.within_tolerance && (m.mm > 0.1 || m.deg > 0.01));
                free(times);
                amx_compressed_clip_free(l);
            }
        }
        amx_compressed_clip_free(c);
    }
    amx_asset_free(asset);
}

/* ---- the files of ../shared/data ---- */

typedef struct real_file {
    const char *path;
    float units_per_meter;
    int animation; /* -1: every animation */
} real_file;

static void check_file(const char *dir, const real_file *rf)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, rf->path);
    size_t n = strlen(path);
    amx_asset *asset = NULL;
    amx_error e;
    amx_result r;
    bool fbx_or_dae = strcmp(path + n - 4, ".bvh") != 0 && strcmp(path + n - 4, ".glb") != 0 &&
                      strcmp(path + n - 5, ".gltf") != 0;
    if (fbx_or_dae && !amx_assimp_available()) {
        amx_test_skip("built without Assimp (FBX / COLLADA files)");
        return;
    }
    r = amx_asset_load_file(path, NULL, &asset, &e);
    CHECK_MSG(r == AMX_OK, "%s: %s", rf->path, e.message);
    if (r != AMX_OK)
        return;
    const amx_skeleton *s = amx_asset_skeleton(asset, 0);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    double units_per_mm = (double)rf->units_per_meter / 1000.0;
    for (uint32_t i = 0; i < amx_animation_set_animation_count(set); i++) {
        if (rf->animation >= 0 && (uint32_t)rf->animation != i)
            continue;
        const amx_animation *a = amx_animation_set_animation(set, i);
        amx_compress_options o = {rf->units_per_meter, 0.0f, 0.0f, 0.0f, 0.0f, false};
        amx_compressed_clip *c = NULL;
        amx_compress_report rep;
        CHECK_RESULT(amx_compressed_clip_create(s, a, NULL, &o, NULL, &c, &rep, &e), AMX_OK);
        if (!c)
            continue;
        uint32_t count;
        float *times = clip_times(c, 1, &count);
        measured m = measure(s, a, c, units_per_mm, 100.0 * units_per_mm, times, count);
        amx_compressed_stats st;
        amx_compressed_clip_stats(c, &st);
        printf("%s %s: %.2f bytes/source key, %.2f bytes/stored key, measured %.4f mm %.5f deg (report %.4f mm "
               "%.5f deg)\n",
               rf->path, amx_animation_name(a), st.bytes_per_source_key, st.bytes_per_stored_key, m.mm, m.deg,
               rep.max_position_error_mm, rep.max_rotation_error_deg);
        CHECK_MSG(m.mm <= 0.1 + SLACK_MM && m.deg <= 0.01 + SLACK_DEG, "%s %s: %.4f mm %.5f deg", rf->path,
                  amx_animation_name(a), m.mm, m.deg);
        CHECK(rep.max_position_error_mm <= 0.1 && rep.max_rotation_error_deg <= 0.01);
        CHECK(st.bytes_per_source_key <= 8.0);
        amx_buffer bytes = round_trip(c, s);
        CHECK(bytes.size < st.bytes); /* the serialised form is smaller than the clip in memory */
        amx_buffer_free(&bytes);
        free(times);
        amx_compressed_clip_free(c);
    }
    amx_asset_free(asset);
}

TEST(real_files_within_tolerance)
{
    const char *dir = amx_test_shared_data();
    if (!dir)
        return;
    static const real_file files[] = {
        {"gltf/Fox.glb", 100.0f, -1},   {"gltf/robot.glb", 1.0f, 10},     {"gltf/cesium_man.gltf", 1.0f, -1},
        {"bvh/01_01.bvh", 17.7165f, -1}, {"fbx/walk.fbx", 100.0f, -1},     {"fbx/jog.fbx", 100.0f, -1},
        {"collada/astro_max.dae", 1.0f, -1},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        check_file(dir, &files[i]);
}

TEST_MAIN(TEST_ENTRY(defaults_and_bad_options), TEST_ENTRY(constant_and_rest_channels_exact),
          TEST_ENTRY(stated_quantisation_bounds), TEST_ENTRY(synthetic_within_tolerance),
          TEST_ENTRY(chain_error_rejects_removal), TEST_ENTRY(forward_backward_random_identical),
          TEST_ENTRY(loop_clip), TEST_ENTRY(frame_grids), TEST_ENTRY(allocation_failures), TEST_ENTRY(save_load),
          TEST_ENTRY(load_rejects_unsafe_values), TEST_ENTRY(keys_closer_than_float_inverse),
          TEST_ENTRY(step_tracks_exact), TEST_ENTRY(load_rejects_step_flags), TEST_ENTRY(embedded_character),
          TEST_ENTRY(real_files_within_tolerance))
