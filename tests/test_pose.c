/* The fast skeleton path (pose.h): its slerp's error bound against the exact
 * amx_quat_slerp, sampling against amx_track_eval, the SSE2 path against the
 * scalar reference (bit-identical), blending and model matrices against the
 * generic mixer + skeleton instance, errors and allocation failures. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/pose.h"
#include "animix/pose_character.h"
#include "harness.h"
#include "pose/pose_internal.h" /* the scalar references */
#include "kernel/kernel_simd.h" /* AMX__SIMD_NAME: the SIMD path under test */

/* Which SIMD path amx_pose_sample / _blend / _to_model take on this build
 * (SSE2 on x86, NEON on AArch64; else the scalar reference: nothing to compare). */
static const char *simd_path(void) { return AMX__SIMD_NAME; }

/* Stated bound of amx_pose_slerp (pose.h): arc angle on the unit 4-sphere
 * between the result and amx_quat_slerp (the rotation angle error is twice it). */
#define SLERP_BOUND 2e-6

/* Arc angle between unit quaternions p and +-q, in double. */
static double arc_between(amx_quat p, amx_quat q)
{
    const double a[4] = {(double)p.x, (double)p.y, (double)p.z, (double)p.w};
    const double b[4] = {(double)q.x, (double)q.y, (double)q.z, (double)q.w};
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], s = d < 0.0 ? -1.0 : 1.0, c2 = 0.0;
    for (int i = 0; i < 4; i++)
        c2 += (a[i] - s * b[i]) * (a[i] - s * b[i]);
    double chord = sqrt(c2);
    return 2.0 * asin(chord > 2.0 ? 1.0 : chord / 2.0);
}

static amx_quat random_unit(uint64_t *rng)
{
    amx_quat q = {amx_test_rand_float(rng, -1, 1), amx_test_rand_float(rng, -1, 1), amx_test_rand_float(rng, -1, 1),
                  amx_test_rand_float(rng, -1, 1)};
    return amx_quat_normalize(q);
}

/* b at a 4D arc angle `angle` from a (random direction). */
static amx_quat rotated_from(amx_quat a, float angle, uint64_t *rng)
{
    amx_vec3 axis = {amx_test_rand_float(rng, -1, 1), amx_test_rand_float(rng, -1, 1), amx_test_rand_float(rng, -1, 1)};
    amx_quat r = amx_quat_from_angle_axis(axis, 2.0f * angle);
    return amx_quat_normalize(amx_quat_mul(r, a));
}

TEST(slerp_within_bound)
{
    uint64_t rng = amx_test_seed();
    double worst = 0.0, worst_unit = 0.0;
    for (int i = 0; i < 200000; i++) {
        amx_quat a = random_unit(&rng);
        /* Angles from 0 to pi/2 (shortest arc), dense near 0 as key data is. */
        float u = amx_test_rand_float(&rng, 0, 1);
        float angle = (i % 2 ? u * u * u : u) * 1.5707963f;
        amx_quat b = rotated_from(a, angle, &rng);
        if (i % 3 == 0)
            b = amx_quat_make(-b.x, -b.y, -b.z, -b.w);
        float t = i % 17 == 0 ? 0.0f : i % 19 == 0 ? 1.0f : amx_test_rand_float(&rng, 0, 1);
        amx_quat fast = amx_pose_slerp(a, b, t), exact = amx_quat_slerp(a, b, t);
        double e = arc_between(fast, exact);
        double len = (double)amx_quat_length(fast);
        if (e > worst)
            worst = e;
        if (fabs(len - 1.0) > worst_unit)
            worst_unit = fabs(len - 1.0);
    }
    printf("amx_pose_slerp: max arc error %.3g rad (bound %.1g), max | |q| - 1 | %.3g\n", worst, SLERP_BOUND,
           worst_unit);
    CHECK(worst <= SLERP_BOUND);
    CHECK(worst_unit <= 1e-6);
}

/* ---- a small rig: bones with LINEAR tracks on two timelines, a TCB track, a bone without tracks ---- */

enum { BONES = 9, KEYS = 12 };

static amx_track *linear_track(amx_type type, unsigned bone, unsigned keys, float step, float speed)
{
    float times[64];
    amx_vec3 v[64];
    amx_quat q[64];
    for (unsigned k = 0; k < keys; k++) {
        float t = (float)k * step, ph = (float)bone * 0.7f + t * speed;
        times[k] = t;
        v[k] = amx_vec3_make(sinf(ph), 0.5f + cosf(ph) * 0.25f, (float)bone * 0.1f);
        q[k] = amx_quat_from_angle_axis(amx_vec3_make(0.2f, 1.0f, 0.3f * (float)bone), 1.4f * sinf(ph));
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = keys;
    d.times = times;
    if (type == AMX_TYPE_QUAT)
        d.values.q = q;
    else
        d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

static amx_track *tcb_vec3_track(void)
{
    float times[4] = {0.0f, 0.2f, 0.5f, 0.9f};
    amx_vec3 v[4] = {{0, 0, 0}, {0.1f, 0.2f, 0}, {0.3f, 0.1f, 0.2f}, {0, 0, 0.5f}};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_TCB;
    d.type = AMX_TYPE_VEC3;
    d.key_count = 4;
    d.times = times;
    d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* Animation `name`: bones 0..BONES-2 animated (bone BONES-1 has no track);
 * odd bones' rotations on a second timeline; bone 2's position is TCB.
 * uniform: every bone animated on one timeline (dense rows, the SSE2 path). */
static amx_animation *rig_animation(const char *name, float speed, bool uniform)
{
    static const char *const suffix[3] = {"pos", "rotquat", "scale"};
    char names[BONES * 3][24];
    const char *ptrs[BONES * 3];
    amx_track *tracks[BONES * 3];
    uint32_t n = 0;
    for (unsigned b = 0; b + (uniform ? 0u : 1u) < BONES; b++)
        for (int c = 0; c < 3; c++) {
            snprintf(names[n], sizeof names[n], "b%u.%s", b, suffix[c]);
            ptrs[n] = names[n];
            if (uniform)
                tracks[n] = linear_track(c == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3, b, KEYS, 0.1f, speed);
            else if (c == 0 && b == 2)
                tracks[n] = tcb_vec3_track();
            else if (c == 1 && b % 2)
                tracks[n] = linear_track(AMX_TYPE_QUAT, b, KEYS + 3, 0.07f, speed);
            else
                tracks[n] = linear_track(c == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3, b, KEYS, 0.1f, speed);
            n++;
        }
    amx_animation_desc ad = {name, ptrs, tracks, n, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

/* Chain-and-branch skeleton with a pivot and a bone without scale inheritance. */
static amx_skeleton *rig_skeleton(void)
{
    amx_bone_desc bones[BONES];
    char names[BONES][8];
    memset(bones, 0, sizeof bones);
    for (unsigned b = 0; b < BONES; b++) {
        snprintf(names[b], sizeof names[b], "b%u", b);
        bones[b].name = names[b];
        bones[b].parent = b == 0 ? -1 : b == 5 ? 1 : (int32_t)b - 1;
        bones[b].pos = amx_vec3_make(0.0f, 0.3f, 0.1f);
        bones[b].rot = amx_quat_from_angle_axis(amx_vec3_make(1, 0, 0), 0.1f * (float)b);
        bones[b].scale = amx_vec3_make(1.0f, 1.0f + 0.05f * (float)b, 1.0f);
    }
    bones[3].pivot = amx_vec3_make(0.1f, 0.05f, -0.2f);
    bones[6].no_inherit_scale = true;
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, BONES, NULL, &s, NULL), AMX_OK);
    return s;
}

static amx_animation_set *rig_set(void)
{
    amx_animation *anims[4] = {rig_animation("walk", 3.0f, false), rig_animation("jog", 5.0f, false),
                               rig_animation("run", 9.0f, false), rig_animation("dense", 9.0f, true)};
    amx_animation_set_desc sd = {anims, 4, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    return set;
}

static bool vec3_equal(amx_vec3 a, amx_vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

TEST(sample_matches_track_eval)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation_set *set = rig_set();
    amx_pose_clip *clip = NULL;
    amx_pose *fast = NULL, *ref = NULL;
    /* Separate timelines: vectors bit-identical at every time. */
    amx_pose_clip_options separate = {NULL, AMX_POSE_CLIP_SEPARATE_TIMELINES, 0};
    CHECK_RESULT(amx_pose_clip_create_with_options(s, amx_animation_set_animation(set, 2), &separate, NULL, &clip,
                                                   NULL),
                 AMX_OK);
    CHECK_EQ_INT(amx_pose_clip_timeline_count(clip), 2);
    CHECK_EQ_INT(amx_pose_clip_cursor_count(clip), 3); /* 2 timelines + the TCB track */
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &fast), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &ref), AMX_OK);
    amx_track_cursor cursors[3] = {{0}, {0}, {0}};
    uint64_t rng = amx_test_seed();
    int vec_mismatch = 0;
    double worst = 0.0;
    for (int i = 0; i < 3000; i++) {
        /* forward playback, then random times, with times before and after the keys */
        float t = i < 1500 ? -0.1f + (float)i * 0.001f : amx_test_rand_float(&rng, -0.5f, 1.6f);
        amx_pose_sample(clip, t, cursors, fast);
        amx_pose_sample_reference(clip, t, ref);
        for (unsigned b = 0; b < BONES; b++) {
            vec_mismatch += !vec3_equal(fast->translations[b], ref->translations[b]);
            vec_mismatch += !vec3_equal(fast->scales[b], ref->scales[b]);
            double e = arc_between(fast->rotations[b], ref->rotations[b]);
            worst = e > worst ? e : worst;
        }
    }
    CHECK_EQ_INT(vec_mismatch, 0);
    CHECK(worst <= SLERP_BOUND);
    /* The bone without tracks is at rest. */
    amx_bone_desc last;
    amx_skeleton_bone(s, BONES - 1, &last);
    CHECK(vec3_equal(fast->translations[BONES - 1], last.pos));
    amx_pose_free(fast);
    amx_pose_free(ref);
    amx_pose_clip_free(clip);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}

TEST(simd_matches_scalar)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation_set *set = rig_set();
    amx_pose_clip *clip = NULL;
    amx_pose *a = NULL, *b = NULL;
    amx_mat34 ma[BONES], mb[BONES];
    CHECK_RESULT(amx_pose_clip_create(s, amx_animation_set_animation(set, 3), NULL, NULL, &clip, NULL), AMX_OK);
    CHECK_EQ_INT(amx_pose_clip_timeline_count(clip), 1);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &a), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &b), AMX_OK);
    int differ = 0;
    double worst = 0.0;
    for (int i = 0; i < 2000; i++) {
        float t = (float)i * 0.00071f;
        amx_pose_sample(clip, t, NULL, a);
        amx__pose_sample_scalar(clip, t, NULL, b);
        differ += memcmp(a->rotations, b->rotations, BONES * sizeof(amx_quat)) != 0;
        differ += memcmp(a->translations, b->translations, BONES * sizeof(amx_vec3)) != 0;
        amx_pose_sample_reference(clip, t, b);
        for (unsigned k = 0; k < BONES; k++)
            worst = fmax(worst, arc_between(a->rotations[k], b->rotations[k]));
        amx_pose_to_model(s, a, ma);
        amx__pose_to_model_scalar(s, a, mb);
        differ += memcmp(ma, mb, sizeof ma) != 0;
    }
    printf("simd_matches_scalar: %s == scalar (amx_pose_sample, amx_pose_to_model) at 2000 times: %d differ\n",
           simd_path(), differ);
    CHECK_EQ_INT(differ, 0);
    CHECK(worst <= SLERP_BOUND);
    amx_pose_free(a);
    amx_pose_free(b);
    amx_pose_clip_free(clip);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}

static float bone_weight(uint32_t slot, uint32_t bone) { return 0.5f + 0.5f * sinf((float)bone * 0.9f + (float)slot); }

/* 3 slots with per-bone weights: pose path vs mixer (weighted sum) + skeleton instance. */
TEST(blend_and_model_match_mixer)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation_set *set = rig_set();
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    amx_mixer_desc md = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    amx_pose_clip *clips[3];
    amx_pose *poses[3], *rest = NULL, *out = NULL;
    float weights[3][BONES];
    const float slot_w[3] = {0.5f, 0.3f, 0.2f};
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &rest), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &out), AMX_OK);
    amx_pose *out_scalar = NULL;
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &out_scalar), AMX_OK);
    int differ = 0;
    for (uint32_t k = 0; k < 3; k++) {
        CHECK_RESULT(amx_pose_clip_create(s, amx_animation_set_animation(set, k), NULL, NULL, &clips[k], NULL), AMX_OK);
        CHECK_RESULT(amx_pose_create(BONES, s, NULL, &poses[k]), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_animation(mixer, k, k), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_weight(mixer, k, slot_w[k]), AMX_OK);
        for (uint32_t b = 0; b < BONES; b++) {
            weights[k][b] = k == 1 && b == 4 ? 0.0f : bone_weight(k, b);
            for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
                int32_t ch = amx_skeleton_instance_channel(inst, b, (amx_transform_value)v);
                if (ch >= 0)
                    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, k, (uint32_t)ch, weights[k][b]), AMX_OK);
            }
        }
    }
    double worst = 0.0;
    amx_mat34 model[BONES];
    for (int i = 0; i < 200; i++) {
        float t = (float)i * 0.006f;
        amx_pose_layer layers[3];
        for (uint32_t k = 0; k < 3; k++) {
            CHECK_RESULT(amx_mixer_set_slot_time(mixer, k, t), AMX_OK);
            amx_pose_sample_reference(clips[k], t, poses[k]);
            layers[k] = (amx_pose_layer){poses[k], slot_w[k], weights[k]};
        }
        amx_mixer_eval(mixer, AMX_EVAL_DETAIL);
        amx_skeleton_instance_compute(inst, NULL);
        amx_pose_blend(layers, 3, rest, out);
        amx__pose_blend_scalar(layers, 3, rest, out_scalar);
        differ += memcmp(out->rotations, out_scalar->rotations, BONES * sizeof(amx_quat)) != 0;
        differ += memcmp(out->translations, out_scalar->translations, BONES * sizeof(amx_vec3)) != 0;
        amx_pose_to_model(s, out, model);
        const amx_mat34 *ref = amx_skeleton_instance_model_matrices(inst);
        for (uint32_t b = 0; b < BONES; b++)
            for (int e = 0; e < 12; e++) {
                double d = fabs((double)model[b].m[e] - (double)ref[b].m[e]);
                worst = d > worst ? d : worst;
            }
    }
    printf("pose blend + model vs mixer + instance: max matrix element difference %.3g\n", worst);
    CHECK(worst <= 2e-5);
    printf("blend_and_model_match_mixer: %s == scalar (amx_pose_blend) over 200 frames: %d differ\n", simd_path(),
           differ);
    CHECK_EQ_INT(differ, 0); /* SSE2 blend == scalar blend */
    /* No layer with weight: the rest pose. */
    amx_pose_layer none = {poses[0], 0.0f, NULL};
    amx_pose_blend(&none, 1, rest, out);
    CHECK(vec3_equal(out->translations[3], rest->translations[3]));
    for (uint32_t k = 0; k < 3; k++) {
        amx_pose_clip_free(clips[k]);
        amx_pose_free(poses[k]);
    }
    amx_pose_free(rest);
    amx_pose_free(out);
    amx_pose_free(out_scalar);
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}

TEST(errors_and_allocation_failures)
{
    amx_skeleton *s = rig_skeleton();
    amx_animation_set *set = rig_set();
    const amx_animation *anim = amx_animation_set_animation(set, 0);
    amx_pose_clip *clip = NULL;
    amx_pose *pose = NULL;
    CHECK_RESULT(amx_pose_clip_create(NULL, anim, NULL, NULL, &clip, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_create(0, NULL, NULL, &pose), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_create(3, s, NULL, &pose), AMX_ERR_INVALID_ARGUMENT); /* count differs */
    CHECK(pose == NULL && clip == NULL);
    for (long fail = 1; fail <= 3; fail++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, fail);
        amx_result r = amx_pose_clip_create(s, anim, NULL, &ta.allocator, &clip, NULL);
        if (r == AMX_OK) {
            amx_pose_clip_free(clip);
            clip = NULL;
        } else {
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        }
        r = amx_pose_create(BONES, s, &ta.allocator, &pose);
        if (r == AMX_OK) {
            amx_pose_free(pose);
            pose = NULL;
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    /* A position track of the wrong type. */
    amx_track *wrong = linear_track(AMX_TYPE_QUAT, 0, KEYS, 0.1f, 1.0f);
    const char *wrong_name = "b0.pos";
    amx_animation_desc ad = {"wrong", &wrong_name, &wrong, 1, false, 0.0f};
    amx_animation *bad = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &bad, NULL), AMX_OK);
    amx_error e;
    CHECK_RESULT(amx_pose_clip_create(s, bad, NULL, NULL, &clip, &e), AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(e.message, "b0.pos") != NULL);
    CHECK(clip == NULL);
    amx_animation_free(bad);
    amx_pose_clip_free(NULL);
    amx_pose_free(NULL);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}


/* ---- merged timelines: keyframe-reduced tracks, each on its own key times ---- */

enum { REDUCED_BONES = 11 };

/* Largest |component| of every track's keys, per bone and channel (the scale
 * of the rounding bound of merged vectors). */
static double g_reduced_magnitude[REDUCED_BONES][3];

/* A LINEAR track on key times from frame `first` to about `last` (60 fps) in
 * random steps of 1/4 to 4 frames (fractional frames, as a keyframe reducer
 * leaves them); vectors a random walk of size `size`, rotations turning up to
 * max_turn rad between keys, with random sign flips (other hemisphere). */
static amx_track *reduced_track(int c, float first, float last, float size, float max_turn, uint64_t *rng,
                                double *magnitude)
{
    static const float steps[6] = {0.25f, 0.5f, 1.0f, 2.0f, 3.0f, 4.0f};
    float times[256];
    amx_vec3 v[256];
    amx_quat q[256];
    unsigned n = 0;
    amx_vec3 p = {amx_test_rand_float(rng, -size, size), amx_test_rand_float(rng, -size, size),
                  amx_test_rand_float(rng, -size, size)};
    amx_quat r = random_unit(rng);
    *magnitude = 0.0;
    for (float f = first; n < 256; f += steps[amx_test_rand_u32(rng) % 6]) {
        times[n] = f / 60.0f;
        p.x += amx_test_rand_float(rng, -0.2f, 0.2f) * size, p.y += amx_test_rand_float(rng, -0.2f, 0.2f) * size;
        p.z += amx_test_rand_float(rng, -0.2f, 0.2f) * size;
        v[n] = c == 2 ? amx_vec3_make(1.0f + 0.1f * p.x / size, 1.0f, 1.0f - 0.1f * p.z / size) : p;
        r = rotated_from(r, 0.5f * amx_test_rand_float(rng, 0.0f, max_turn), rng);
        q[n] = amx_test_rand_u32(rng) % 4 == 0 ? amx_quat_make(-r.x, -r.y, -r.z, -r.w) : r;
        *magnitude = fmax(*magnitude, fmax(fabs((double)v[n].x), fmax(fabs((double)v[n].y), fabs((double)v[n].z))));
        n++;
        if (f >= last)
            break;
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = c == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3;
    d.key_count = n;
    d.times = times;
    if (c == 1)
        d.values.q = q;
    else
        d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* Bones 0..9 animated on their own timelines (bone 10 at rest): bone 3's
 * position has one key, bone 4's rotation ends early, bone 5's scale starts
 * late, bone 6's position is TCB (a generic track); odd bones turn up to
 * 1.4 rad between keys (the slerp branch), the others 0.3 rad. */
static amx_animation *reduced_animation(uint64_t *rng)
{
    static const char *const suffix[3] = {"pos", "rotquat", "scale"};
    char names[REDUCED_BONES * 3][24];
    const char *ptrs[REDUCED_BONES * 3];
    amx_track *tracks[REDUCED_BONES * 3];
    uint32_t n = 0;
    memset(g_reduced_magnitude, 0, sizeof g_reduced_magnitude);
    for (unsigned b = 0; b + 1 < REDUCED_BONES; b++)
        for (int c = 0; c < 3; c++) {
            snprintf(names[n], sizeof names[n], "r%u.%s", b, suffix[c]);
            ptrs[n] = names[n];
            float first = b == 5 && c == 2 ? 12.0f : 0.0f, last = b == 4 && c == 1 ? 30.0f : 48.0f;
            if (b == 3 && c == 0)
                last = first;
            if (b == 6 && c == 0)
                tracks[n] = tcb_vec3_track();
            else
                tracks[n] = reduced_track(c, first, last, b % 3 == 0 ? 100.0f : 1.0f, b % 2 ? 1.4f : 0.3f, rng,
                                          &g_reduced_magnitude[b][c]);
            n++;
        }
    amx_animation_desc ad = {"reduced", ptrs, tracks, n, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &a, NULL), AMX_OK);
    return a;
}

static amx_skeleton *reduced_skeleton(void)
{
    amx_bone_desc bones[REDUCED_BONES];
    char names[REDUCED_BONES][8];
    memset(bones, 0, sizeof bones);
    for (unsigned b = 0; b < REDUCED_BONES; b++) {
        snprintf(names[b], sizeof names[b], "r%u", b);
        bones[b].name = names[b];
        bones[b].parent = (int32_t)b - 1;
        bones[b].pos = amx_vec3_make(0.0f, 0.2f, 0.0f);
        bones[b].rot = amx_quat_identity();
    }
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, REDUCED_BONES, NULL, &s, NULL), AMX_OK);
    return s;
}

/* Worst vector error (in FLT_EPSILON * the track's magnitude) and rotation arc
 * of pose `fast` against `ref`; counts vectors not bit-identical. */
static void compare_reduced(const amx_pose *fast, const amx_pose *ref, double *vec_ulps, double *arc, int *differ)
{
    for (unsigned b = 0; b < REDUCED_BONES; b++) {
        const amx_vec3 *fv[2] = {&fast->translations[b], &fast->scales[b]};
        const amx_vec3 *rv[2] = {&ref->translations[b], &ref->scales[b]};
        for (int k = 0; k < 2; k++) {
            double m = g_reduced_magnitude[b][k == 0 ? 0 : 2];
            double e = fmax(fabs((double)fv[k]->x - (double)rv[k]->x),
                            fmax(fabs((double)fv[k]->y - (double)rv[k]->y), fabs((double)fv[k]->z - (double)rv[k]->z)));
            *differ += !vec3_equal(*fv[k], *rv[k]);
            if (m > 0.0)
                *vec_ulps = fmax(*vec_ulps, e / (m * (double)FLT_EPSILON));
        }
        *arc = fmax(*arc, arc_between(fast->rotations[b], ref->rotations[b]));
    }
}

TEST(merged_timelines_match_track_eval)
{
    uint64_t rng = amx_test_seed();
    amx_skeleton *s = reduced_skeleton();
    amx_animation *anim = reduced_animation(&rng);
    amx_pose_clip *merged = NULL, *separate = NULL;
    amx_pose_clip_options keep = {NULL, AMX_POSE_CLIP_SEPARATE_TIMELINES, 0};
    CHECK_RESULT(amx_pose_clip_create(s, anim, NULL, NULL, &merged, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create_with_options(s, anim, &keep, NULL, &separate, NULL), AMX_OK);
    CHECK_EQ_INT(amx_pose_clip_timeline_count(merged), 1);
    CHECK_EQ_INT(amx_pose_clip_cursor_count(merged), 2); /* the timeline + the TCB track */
    CHECK(amx_pose_clip_timeline_count(separate) >= 25); /* 29 tracks on random times */
    amx_pose *fast = NULL, *scalar = NULL, *ref = NULL;
    CHECK_RESULT(amx_pose_create(REDUCED_BONES, s, NULL, &fast), AMX_OK);
    CHECK_RESULT(amx_pose_create(REDUCED_BONES, s, NULL, &scalar), AMX_OK);
    CHECK_RESULT(amx_pose_create(REDUCED_BONES, s, NULL, &ref), AMX_OK);
    /* 1. At every key time of every track: vectors bit-identical, rotations within the bound. */
    int at_keys_differ = 0, simd_differ = 0, between_differ = 0;
    double at_keys_arc = 0.0, at_keys_ulps = 0.0;
    for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
        amx_track_desc d;
        amx_track_get_desc(amx_animation_track(anim, i), &d);
        for (uint32_t k = 0; k < d.key_count; k++) {
            amx_pose_sample(merged, d.times[k], NULL, fast);
            amx_pose_sample_reference(merged, d.times[k], ref);
            compare_reduced(fast, ref, &at_keys_ulps, &at_keys_arc, &at_keys_differ);
        }
    }
    CHECK_EQ_INT(at_keys_differ, 0);
    CHECK(at_keys_arc <= SLERP_BOUND);
    /* 2. Forward (cursors), random (cursors kept), random without cursors; SSE2 == scalar. */
    amx_track_cursor cursors[2] = {{0}, {0}}, scalar_cursors[2] = {{0}, {0}};
    double ulps = 0.0, arc = 0.0;
    for (int i = 0; i < 9000; i++) {
        float t = i < 3000 ? -0.05f + (float)i * 0.0003f : amx_test_rand_float(&rng, -0.1f, 0.9f);
        bool no_cursor = i >= 6000;
        amx_pose_sample(merged, t, no_cursor ? NULL : cursors, fast);
        amx__pose_sample_scalar(merged, t, no_cursor ? NULL : scalar_cursors, scalar);
        simd_differ += memcmp(fast->rotations, scalar->rotations, REDUCED_BONES * sizeof(amx_quat)) != 0;
        simd_differ += memcmp(fast->translations, scalar->translations, REDUCED_BONES * sizeof(amx_vec3)) != 0;
        simd_differ += memcmp(fast->scales, scalar->scales, REDUCED_BONES * sizeof(amx_vec3)) != 0;
        amx_pose_sample_reference(merged, t, ref);
        compare_reduced(fast, ref, &ulps, &arc, &between_differ);
    }
    printf("merged timelines (from %u) vs amx_track_eval: vectors max %.2f FLT_EPSILON x |track| (%d of %d vectors "
           "not bit-identical), rotations max arc %.3g rad\n",
           (unsigned)amx_pose_clip_timeline_count(separate), ulps, between_differ, 9000 * REDUCED_BONES * 2, arc);
    printf("merged timelines: %s == scalar (amx_pose_sample) at 9000 times: %d differ\n", simd_path(), simd_differ);
    CHECK_EQ_INT(simd_differ, 0);
    CHECK(ulps <= 8.0);
    CHECK(arc <= SLERP_BOUND);
    amx_pose_free(fast);
    amx_pose_free(scalar);
    amx_pose_free(ref);
    amx_pose_clip_free(merged);
    amx_pose_clip_free(separate);
    amx_animation_free(anim);
    amx_skeleton_free(s);
}

/* Two bones on disjoint key times: merging doubles the rows (growth 2). */
TEST(merge_growth_cap_and_options)
{
    amx_skeleton *s = reduced_skeleton();
    float ta[50], tb[50];
    amx_vec3 v[50];
    for (int k = 0; k < 50; k++) {
        ta[k] = (float)k * 0.02f, tb[k] = (float)k * 0.02f + 0.01f;
        v[k] = amx_vec3_make((float)k, 0.0f, 0.0f);
    }
    amx_track *tracks[2] = {NULL, NULL};
    const float *times[2] = {ta, tb};
    for (int i = 0; i < 2; i++) {
        amx_track_desc d;
        memset(&d, 0, sizeof d);
        d.kind = AMX_TRACK_KIND_LINEAR;
        d.type = AMX_TYPE_VEC3;
        d.key_count = 50;
        d.times = times[i];
        d.values.v3 = v;
        CHECK_RESULT(amx_track_create(&d, NULL, &tracks[i], NULL), AMX_OK);
    }
    const char *names[2] = {"r0.pos", "r1.pos"};
    amx_animation_desc ad = {"disjoint", names, tracks, 2, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    const uint32_t growth[4] = {1, 2, 0, 0};
    const uint32_t flags[4] = {0, 0, 0, AMX_POSE_CLIP_SEPARATE_TIMELINES};
    const uint32_t expected[4] = {2, 1, 1, 2};
    for (int i = 0; i < 4; i++) {
        amx_pose_clip_options o = {NULL, flags[i], growth[i]};
        amx_pose_clip *clip = NULL;
        CHECK_RESULT(amx_pose_clip_create_with_options(s, anim, &o, NULL, &clip, NULL), AMX_OK);
        CHECK_EQ_INT(amx_pose_clip_timeline_count(clip), expected[i]);
        amx_pose *p = NULL;
        CHECK_RESULT(amx_pose_create(REDUCED_BONES, s, NULL, &p), AMX_OK);
        amx_pose_sample(clip, 0.515f, NULL, p); /* r0: key 25.75, r1: 25.25 */
        CHECK_NEAR(p->translations[0].x, 25.75f, 1e-4);
        CHECK_NEAR(p->translations[1].x, 25.25f, 1e-4);
        amx_pose_free(p);
        amx_pose_clip_free(clip);
    }
    amx_pose_clip *clip = NULL;
    amx_pose_clip_options bad = {NULL, 0x80u, 0};
    amx_error e;
    CHECK_RESULT(amx_pose_clip_create_with_options(s, anim, &bad, NULL, &clip, &e), AMX_ERR_INVALID_ARGUMENT);
    CHECK(clip == NULL);
    CHECK_RESULT(amx_pose_clip_create_with_options(s, anim, NULL, NULL, &clip, NULL), AMX_OK);
    CHECK_EQ_INT(amx_pose_clip_timeline_count(clip), 1);
    amx_pose_clip_free(clip);
    amx_animation_free(anim);
    amx_skeleton_free(s);
}

/* ---- model matrices on a large tree: SSE2 (4-bone blocks) == scalar ---- */

TEST(model_simd_matches_scalar_large)
{
    enum { N = 103 }; /* not a multiple of 4: a partial last block */
    uint64_t rng = amx_test_seed();
    amx_bone_desc bones[N];
    char names[N][8];
    memset(bones, 0, sizeof bones);
    for (unsigned b = 0; b < N; b++) {
        snprintf(names[b], sizeof names[b], "m%u", b);
        bones[b].name = names[b];
        /* chains mostly, branches to random earlier bones, a second root */
        bones[b].parent = b == 0 || b == 50 ? -1
                          : amx_test_rand_u32(&rng) % 3 ? (int32_t)b - 1
                                                        : (int32_t)(amx_test_rand_u32(&rng) % b);
        bones[b].pos = amx_vec3_make(0.0f, 0.1f, 0.0f);
        bones[b].rot = amx_quat_identity();
    }
    bones[17].pivot = amx_vec3_make(0.1f, -0.2f, 0.05f);
    bones[42].pivot = amx_vec3_make(0.0f, 0.0f, 0.3f);
    bones[33].no_inherit_scale = true;
    bones[70].no_inherit_scale = true;
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, N, NULL, &s, NULL), AMX_OK);
    amx_pose *pose = NULL;
    CHECK_RESULT(amx_pose_create(N, s, NULL, &pose), AMX_OK);
    amx_mat34 simd[N], scalar[N];
    int differ = 0;
    double worst = 0.0;
    for (int round = 0; round < 200; round++) {
        for (unsigned b = 0; b < N; b++) {
            /* non-unit rotations (normalised by the matrix), negative scales, a zero rotation */
            amx_quat q = random_unit(&rng);
            float len = amx_test_rand_float(&rng, 0.5f, 2.0f);
            pose->rotations[b] = b == 9 ? amx_quat_make(0, 0, 0, 0)
                                        : amx_quat_make(q.x * len, q.y * len, q.z * len, q.w * len);
            float sx = amx_test_rand_float(&rng, 0.5f, 1.5f), sy = amx_test_rand_float(&rng, 0.5f, 1.5f);
            pose->scales[b] = amx_vec3_make(sx, sy, round % 2 ? -1.0f : amx_test_rand_float(&rng, 0.5f, 1.5f));
            pose->translations[b] = amx_vec3_make(amx_test_rand_float(&rng, -1, 1), amx_test_rand_float(&rng, -1, 1),
                                                  amx_test_rand_float(&rng, -1, 1));
        }
        memset(simd, 0xff, sizeof simd); /* NaN patterns: every element must be written */
        amx_pose_to_model(s, pose, simd);
        amx__pose_to_model_scalar(s, pose, scalar);
        differ += memcmp(simd, scalar, sizeof simd) != 0;
        /* Independent check of ordinary bones: M_parent * TRS with amx_mat34_from_trs / amx_mat34_mul. */
        for (unsigned b = 1; b < N; b++) {
            if (bones[b].parent < 0 || b == 9 || b == 17 || b == 42 || b == 33 || b == 70)
                continue;
            amx_mat34 local = amx_mat34_from_trs(pose->translations[b], amx_quat_normalize(pose->rotations[b]),
                                                 pose->scales[b]);
            amx_mat34 expect = amx_mat34_mul(&scalar[bones[b].parent], &local);
            for (int e = 0; e < 12; e++) {
                double m = fmax(1.0, fabs((double)expect.m[e]));
                worst = fmax(worst, fabs((double)simd[b].m[e] - (double)expect.m[e]) / m);
            }
        }
    }
    printf("model_simd_matches_scalar_large: %s == scalar (amx_pose_to_model, 103 bones) in 200 rounds: %d differ\n",
           simd_path(), differ);
    CHECK_EQ_INT(differ, 0);
    CHECK(worst <= 1e-5);
    amx_pose_free(pose);
    amx_skeleton_free(s);
}

/* ---- SIMD (SSE2 / NEON) == scalar on edge values, every bone count 1..13
 * (full 4-lane blocks and every remainder) ---- */

enum { EDGE_MAX_BONES = 13 };

/* A float from a small set of edge values (zeros of both signs, a subnormal,
 * tiny, large) or random in [lo, hi]. */
static float edge_float(uint64_t *rng, float lo, float hi)
{
    static const float edges[6] = {0.0f, -0.0f, 1e-40f, 1e-20f, 1.0f, 1e3f};
    uint32_t r = amx_test_rand_u32(rng) % 16;
    return r < 6 ? edges[r] : amx_test_rand_float(rng, lo, hi);
}

/* A rotation: random unit, scaled (non-unit), zero, huge (|q|^2 overflows
 * float), tiny (|q|^2 subnormal or zero) or one component only. */
static amx_quat edge_quat(uint64_t *rng)
{
    amx_quat q = random_unit(rng);
    float k;
    switch (amx_test_rand_u32(rng) % 8) {
    case 0:
        return amx_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    case 1:
        k = 1e19f;
        break;
    case 2:
        k = 1e-20f;
        break;
    case 3:
        k = 1e-23f;
        break;
    case 4:
        return amx_quat_make(0.0f, -1.0f, 0.0f, 0.0f);
    default:
        k = amx_test_rand_float(rng, 0.5f, 2.0f);
        break;
    }
    return amx_quat_make(q.x * k, q.y * k, q.z * k, q.w * k);
}

static bool same_pose(const amx_pose *a, const amx_pose *b)
{
    size_t n = a->bone_count;
    return memcmp(a->translations, b->translations, n * sizeof(amx_vec3)) == 0 &&
           memcmp(a->rotations, b->rotations, n * sizeof(amx_quat)) == 0 &&
           memcmp(a->scales, b->scales, n * sizeof(amx_vec3)) == 0;
}

/* Blend: 3 layers with edge bone weights (0, -0, NaN, subnormal, large; NaN
 * and -0 must count as 0 as in the scalar code), edge rotations (zero and
 * overflowing sums take the per-lane redo path), bones no layer weights. */
TEST(simd_blend_edge_cases_match_scalar)
{
    uint64_t rng = amx_test_seed();
    int differ = 0, cases = 0;
    for (uint32_t n = 1; n <= EDGE_MAX_BONES; n++) {
        amx_pose *layer_pose[3], *rest = NULL, *out = NULL, *out_scalar = NULL;
        float bone_w[3][EDGE_MAX_BONES];
        for (int l = 0; l < 3; l++)
            CHECK_RESULT(amx_pose_create(n, NULL, NULL, &layer_pose[l]), AMX_OK);
        CHECK_RESULT(amx_pose_create(n, NULL, NULL, &rest), AMX_OK);
        CHECK_RESULT(amx_pose_create(n, NULL, NULL, &out), AMX_OK);
        CHECK_RESULT(amx_pose_create(n, NULL, NULL, &out_scalar), AMX_OK);
        for (uint32_t b = 0; b < n; b++)
            rest->rotations[b] = random_unit(&rng), rest->translations[b] = amx_vec3_make(1.0f, 2.0f, 3.0f);
        for (int round = 0; round < 60; round++) {
            for (int l = 0; l < 3; l++)
                for (uint32_t b = 0; b < n; b++) {
                    amx_pose *p = layer_pose[l];
                    p->translations[b] = amx_vec3_make(edge_float(&rng, -5, 5), edge_float(&rng, -5, 5),
                                                       edge_float(&rng, -5, 5));
                    p->scales[b] = amx_vec3_make(edge_float(&rng, 0, 2), edge_float(&rng, -2, 2), 1.0f);
                    p->rotations[b] = edge_quat(&rng);
                    uint32_t r = amx_test_rand_u32(&rng) % 10;
                    bone_w[l][b] = r == 0 ? NAN : r == 1 ? -0.0f : edge_float(&rng, 0, 1);
                }
            /* the second layer sometimes without bone weights, the third sometimes with a zero layer weight */
            const float layer_w[3] = {round % 5 == 0 ? 1e-30f : 0.6f, 0.3f, round % 4 == 0 ? 0.0f : 0.25f};
            amx_pose_layer layers[3];
            for (int l = 0; l < 3; l++)
                layers[l] = (amx_pose_layer){layer_pose[l], layer_w[l], l == 1 && round % 3 == 0 ? NULL : bone_w[l]};
            amx_pose_blend(layers, 3, rest, out);
            amx__pose_blend_scalar(layers, 3, rest, out_scalar);
            differ += !same_pose(out, out_scalar);
            cases++;
        }
        for (int l = 0; l < 3; l++)
            amx_pose_free(layer_pose[l]);
        amx_pose_free(rest);
        amx_pose_free(out);
        amx_pose_free(out_scalar);
    }
    printf("simd_blend_edge_cases: %s == scalar (amx_pose_blend, 1..%d bones) in %d blends: %d differ\n",
           simd_path(), EDGE_MAX_BONES, cases, differ);
    CHECK_EQ_INT(differ, 0);
}

/* Model matrices: random trees (roots, chains, branches, pivots, bones
 * without scale inheritance) with edge rotations (zero, overflowing and
 * subnormal |q|^2) and scales (zeros, subnormal, negative). */
TEST(simd_model_edge_cases_match_scalar)
{
    uint64_t rng = amx_test_seed();
    int differ = 0, cases = 0;
    for (uint32_t n = 1; n <= EDGE_MAX_BONES; n++) {
        amx_bone_desc bones[EDGE_MAX_BONES];
        char names[EDGE_MAX_BONES][8];
        memset(bones, 0, sizeof bones);
        for (uint32_t b = 0; b < n; b++) {
            snprintf(names[b], sizeof names[b], "e%u", (unsigned)b);
            bones[b].name = names[b];
            uint32_t r = amx_test_rand_u32(&rng) % 8;
            bones[b].parent = b == 0 || r == 0 ? -1 : r < 5 ? (int32_t)b - 1 : (int32_t)(amx_test_rand_u32(&rng) % b);
            bones[b].rot = amx_quat_identity();
            bones[b].scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
            if (amx_test_rand_u32(&rng) % 5 == 0)
                bones[b].pivot = amx_vec3_make(amx_test_rand_float(&rng, -1, 1), 0.0f, -0.0f);
            bones[b].no_inherit_scale = amx_test_rand_u32(&rng) % 6 == 0;
        }
        amx_skeleton *s = NULL;
        amx_pose *pose = NULL;
        CHECK_RESULT(amx_skeleton_create(bones, n, NULL, &s, NULL), AMX_OK);
        CHECK_RESULT(amx_pose_create(n, s, NULL, &pose), AMX_OK);
        amx_mat34 simd[EDGE_MAX_BONES], scalar[EDGE_MAX_BONES];
        for (int round = 0; round < 60; round++) {
            for (uint32_t b = 0; b < n; b++) {
                pose->rotations[b] = edge_quat(&rng);
                pose->scales[b] = amx_vec3_make(edge_float(&rng, -2, 2), edge_float(&rng, 0.5f, 2), -1.5f);
                pose->translations[b] = amx_vec3_make(edge_float(&rng, -3, 3), 0.5f, edge_float(&rng, -3, 3));
            }
            memset(simd, 0xff, sizeof simd);
            memset(scalar, 0xff, sizeof scalar);
            amx_pose_to_model(s, pose, simd);
            amx__pose_to_model_scalar(s, pose, scalar);
            differ += memcmp(simd, scalar, n * sizeof(amx_mat34)) != 0;
            cases++;
        }
        amx_pose_free(pose);
        amx_skeleton_free(s);
    }
    printf("simd_model_edge_cases: %s == scalar (amx_pose_to_model, 1..%d bones) in %d poses: %d differ\n",
           simd_path(), EDGE_MAX_BONES, cases, differ);
    CHECK_EQ_INT(differ, 0);
}

/* Sampling: every bone's rotation a LINEAR track whose keys turn by up to 90
 * degrees (lanes on both sides of the nlerp threshold, redone exactly) with
 * sign flips; even and odd bones on different key times, so merged clips
 * sample one dense timeline and separate ones two sparse ones (the 4-entry
 * buffer path). */
TEST(simd_sample_edge_cases_match_scalar)
{
    uint64_t rng = amx_test_seed();
    int differ = 0, cases = 0;
    for (uint32_t n = 1; n <= EDGE_MAX_BONES; n++) {
        amx_bone_desc bones[EDGE_MAX_BONES];
        char bone_names[EDGE_MAX_BONES][8], names[EDGE_MAX_BONES][16];
        const char *ptrs[EDGE_MAX_BONES];
        amx_track *tracks[EDGE_MAX_BONES];
        memset(bones, 0, sizeof bones);
        for (uint32_t b = 0; b < n; b++) {
            snprintf(bone_names[b], sizeof bone_names[b], "e%u", (unsigned)b);
            bones[b].name = bone_names[b];
            bones[b].parent = (int32_t)b - 1;
            bones[b].rot = amx_quat_identity();
            bones[b].scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
            enum { EDGE_KEYS = 24 };
            float times[EDGE_KEYS];
            amx_quat q[EDGE_KEYS];
            q[0] = random_unit(&rng);
            for (uint32_t k = 0; k < EDGE_KEYS; k++) {
                times[k] = (float)k * (b % 2 ? 0.13f : 0.1f);
                if (k > 0) {
                    float u = amx_test_rand_float(&rng, 0, 1);
                    q[k] = rotated_from(q[k - 1], u * u * 1.5707963f, &rng);
                }
                if (amx_test_rand_u32(&rng) % 3 == 0)
                    q[k] = amx_quat_make(-q[k].x, -q[k].y, -q[k].z, -q[k].w);
            }
            amx_track_desc d;
            memset(&d, 0, sizeof d);
            d.kind = AMX_TRACK_KIND_LINEAR;
            d.type = AMX_TYPE_QUAT;
            d.key_count = EDGE_KEYS;
            d.times = times;
            d.values.q = q;
            tracks[b] = NULL;
            CHECK_RESULT(amx_track_create(&d, NULL, &tracks[b], NULL), AMX_OK);
            snprintf(names[b], sizeof names[b], "e%u.rotquat", (unsigned)b);
            ptrs[b] = names[b];
        }
        amx_animation_desc ad = {"edge", ptrs, tracks, n, false, 0.0f};
        amx_animation *anim = NULL;
        amx_skeleton *s = NULL;
        CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
        CHECK_RESULT(amx_skeleton_create(bones, n, NULL, &s, NULL), AMX_OK);
        amx_pose *fast = NULL, *scalar = NULL;
        CHECK_RESULT(amx_pose_create(n, s, NULL, &fast), AMX_OK);
        CHECK_RESULT(amx_pose_create(n, s, NULL, &scalar), AMX_OK);
        for (int separate = 0; separate < 2; separate++) {
            amx_pose_clip_options o = {NULL, separate ? AMX_POSE_CLIP_SEPARATE_TIMELINES : 0u, 0};
            amx_pose_clip *clip = NULL;
            CHECK_RESULT(amx_pose_clip_create_with_options(s, anim, &o, NULL, &clip, NULL), AMX_OK);
            for (int i = 0; i < 300; i++) {
                float t = i < 100 ? (float)i * 0.031f : amx_test_rand_float(&rng, -0.2f, 3.2f);
                amx_pose_sample(clip, t, NULL, fast);
                amx__pose_sample_scalar(clip, t, NULL, scalar);
                differ += !same_pose(fast, scalar);
                cases++;
            }
            amx_pose_clip_free(clip);
        }
        amx_pose_free(fast);
        amx_pose_free(scalar);
        amx_animation_free(anim);
        amx_skeleton_free(s);
    }
    printf("simd_sample_edge_cases: %s == scalar (amx_pose_sample, 1..%d bones, merged and separate timelines) at "
           "%d times: %d differ\n",
           simd_path(), EDGE_MAX_BONES, cases, differ);
    CHECK_EQ_INT(differ, 0);
}


/* ---- quaternion blending: chained slerp (the mixer's AMX_QUAT_BLEND_CHAINED_SLERP)
 * against the weighted normalised sum (amx_pose_blend, the mixer's default) ---- */

typedef struct dquat {
    double w, x, y, z;
} dquat;

static dquat dq_of(amx_quat q)
{
    dquat r = {(double)q.w, (double)q.x, (double)q.y, (double)q.z};
    return r;
}

static dquat dq_mul(dquat a, dquat b)
{
    dquat r = {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
               a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
    return r;
}

/* The weighted geodesic (Karcher) mean of unit q[n] in double, by Newton
 * steps m <- m exp(sum w log(m^-1 q) / sum w) from the first quaternion. */
static dquat karcher_mean(const amx_quat *q, const float *w, int n)
{
    dquat m = dq_of(q[0]);
    for (int iter = 0; iter < 100; iter++) {
        double sx = 0.0, sy = 0.0, sz = 0.0, sw = 0.0;
        for (int k = 0; k < n; k++) {
            dquat c = {m.w, -m.x, -m.y, -m.z}, d = dq_mul(c, dq_of(q[k]));
            if (d.w < 0.0)
                d.w = -d.w, d.x = -d.x, d.y = -d.y, d.z = -d.z;
            double v = sqrt(d.x * d.x + d.y * d.y + d.z * d.z), a = atan2(v, d.w), f = v > 1e-300 ? a / v : 1.0;
            sx += (double)w[k] * d.x * f, sy += (double)w[k] * d.y * f, sz += (double)w[k] * d.z * f;
            sw += (double)w[k];
        }
        sx /= sw, sy /= sw, sz /= sw;
        double a = sqrt(sx * sx + sy * sy + sz * sz), f = a > 1e-300 ? sin(a) / a : 1.0;
        dquat e = {cos(a), sx * f, sy * f, sz * f};
        m = dq_mul(m, e);
        double len = sqrt(m.w * m.w + m.x * m.x + m.y * m.y + m.z * m.z);
        m.w /= len, m.x /= len, m.y /= len, m.z /= len;
        if (a < 1e-15)
            break;
    }
    return m;
}

/* Rotation angle between p and +-q in degrees (twice the arc on the 4-sphere). */
static double rotation_degrees(amx_quat p, dquat q)
{
    amx_quat qf = {(float)q.x, (float)q.y, (float)q.z, (float)q.w};
    return 2.0 * arc_between(p, qf) * 57.29577951308232;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

TEST(quat_blend_error_table)
{
    enum { TRIALS = 20000 };
    static const int layer_counts[3] = {2, 3, 8};
    static const float spreads[4] = {10.0f, 30.0f, 60.0f, 90.0f};
    uint64_t rng = amx_test_seed();
    static double e_cs[TRIALS], e_ck[TRIALS], e_sk[TRIALS]; /* 480 KB: not on the stack */
    amx_pose *poses[8], *rest = NULL, *out = NULL;
    for (int k = 0; k < 8; k++)
        CHECK_RESULT(amx_pose_create(1, NULL, NULL, &poses[k]), AMX_OK);
    CHECK_RESULT(amx_pose_create(1, NULL, NULL, &rest), AMX_OK);
    CHECK_RESULT(amx_pose_create(1, NULL, NULL, &out), AMX_OK);
    printf("quaternion blend, rotation angle differences in degrees over %d random trials (median / max):\n"
           "layers spread | chained vs sum | chained vs mean | sum vs mean\n",
           TRIALS);
    for (int li = 0; li < 3; li++)
        for (int si = 0; si < 4; si++) {
            int n = layer_counts[li];
            for (int trial = 0; trial < TRIALS; trial++) {
                amx_quat q[8];
                float w[8];
                amx_pose_layer layers[8];
                q[0] = random_unit(&rng);
                for (int k = 0; k < n; k++) {
                    /* each layer within `spread` degrees of rotation of the first, either sign */
                    float angle = amx_test_rand_float(&rng, 0.0f, spreads[si]) * 0.017453292f;
                    if (k > 0)
                        q[k] = rotated_from(q[0], 0.5f * angle, &rng);
                    if (amx_test_rand_u32(&rng) % 2)
                        q[k] = amx_quat_make(-q[k].x, -q[k].y, -q[k].z, -q[k].w);
                    w[k] = amx_test_rand_float(&rng, 0.05f, 1.0f);
                    poses[k]->rotations[0] = q[k];
                    layers[k] = (amx_pose_layer){poses[k], w[k], NULL};
                }
                /* The mixer's blend_chain: acc = slerp(q_k, acc, S / (S + b_k)) (amx_value_blend). */
                amx_quat chained = q[0];
                double sum = (double)w[0];
                for (int k = 1; k < n; k++) {
                    chained = amx_quat_slerp(q[k], chained, (float)(sum / (sum + (double)w[k])));
                    sum += (double)w[k];
                }
                amx_pose_blend(layers, (uint32_t)n, rest, out);
                amx_quat weighted = out->rotations[0];
                dquat mean = karcher_mean(q, w, n);
                e_cs[trial] = rotation_degrees(chained, dq_of(weighted));
                e_ck[trial] = rotation_degrees(chained, mean);
                e_sk[trial] = rotation_degrees(weighted, mean);
            }
            qsort(e_cs, TRIALS, sizeof(double), compare_double);
            qsort(e_ck, TRIALS, sizeof(double), compare_double);
            qsort(e_sk, TRIALS, sizeof(double), compare_double);
            printf("%6d %5.0f  | %6.4f / %6.4f | %6.4f / %6.4f | %6.4f / %6.4f\n", n, (double)spreads[si],
                   e_cs[TRIALS / 2], e_cs[TRIALS - 1], e_ck[TRIALS / 2], e_ck[TRIALS - 1], e_sk[TRIALS / 2],
                   e_sk[TRIALS - 1]);
            /* Two layers: the chained slerp is the exact weighted geodesic mean. */
            if (n == 2)
                CHECK(e_ck[TRIALS - 1] < 1e-3);
            /* The sum stays within a few degrees of the mean at 90 degrees of spread. */
            CHECK(e_sk[TRIALS - 1] < 5.0);
        }
    for (int k = 0; k < 8; k++)
        amx_pose_free(poses[k]);
    amx_pose_free(rest);
    amx_pose_free(out);
}


/* ---- characters and the crowd hook (pose_character.h) ---- */

TEST(character_matches_pipeline_and_ranges)
{
    enum { CROWD = 10 };
    amx_skeleton *s = rig_skeleton();
    amx_animation_set *set = rig_set();
    amx_pose_clip *clips[3];
    for (uint32_t k = 0; k < 3; k++)
        CHECK_RESULT(amx_pose_clip_create(s, amx_animation_set_animation(set, k), NULL, NULL, &clips[k], NULL), AMX_OK);
    const amx_pose_clip *const list[3] = {clips[0], clips[1], clips[2]};
    amx_pose_character_desc desc = {s, 3, list};
    amx_pose_character *crowd[CROWD], *twin[CROWD];
    for (int i = 0; i < CROWD; i++) {
        CHECK_RESULT(amx_pose_character_create(&desc, NULL, &crowd[i]), AMX_OK);
        CHECK_RESULT(amx_pose_character_create(&desc, NULL, &twin[i]), AMX_OK);
        CHECK(((uintptr_t)(void *)crowd[i] & 63u) == 0); /* own cache lines */
        CHECK(amx_pose_character_size(crowd[i]) % 64u == 0);
    }
    amx_pose_workspace *ws[2] = {NULL, NULL};
    CHECK_RESULT(amx_pose_workspace_create(BONES, NULL, &ws[0]), AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(BONES + 5, NULL, &ws[1]), AMX_OK);
    /* The manual pipeline with poses and cursors of its own. */
    amx_pose *poses[3], *rest = NULL, *out = NULL;
    amx_track_cursor cursors[3][8];
    memset(cursors, 0, sizeof cursors);
    for (int k = 0; k < 3; k++)
        CHECK_RESULT(amx_pose_create(BONES, s, NULL, &poses[k]), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &rest), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &out), AMX_OK);
    amx_mat34 model[BONES];
    float weights[BONES];
    for (uint32_t b = 0; b < BONES; b++)
        weights[b] = bone_weight(1, b);
    int differ = 0;
    for (int frame = 0; frame < 120; frame++) {
        for (int i = 0; i < CROWD; i++)
            for (uint32_t k = 0; k < 3; k++) {
                float t = (float)(frame + i) / 60.0f + 0.1f * (float)k;
                float w = k == 2 && frame % 7 == 0 ? 0.0f : 0.2f + 0.1f * (float)k;
                CHECK_RESULT(amx_pose_character_set_layer(crowd[i], k, t, w, k == 1 ? weights : NULL), AMX_OK);
                CHECK_RESULT(amx_pose_character_set_layer(twin[i], k, t, w, k == 1 ? weights : NULL), AMX_OK);
            }
        /* crowd: two ranges, two workspaces; twins: one range, one workspace */
        uint32_t b0, e0, b1, e1;
        amx_pose_range_split(CROWD, 2, 0, &b0, &e0);
        amx_pose_range_split(CROWD, 2, 1, &b1, &e1);
        amx_pose_character_evaluate_range(crowd, b1, e1, ws[1]);
        amx_pose_character_evaluate_range(crowd, b0, e0, ws[0]);
        amx_pose_character_evaluate_range(twin, 0, CROWD, ws[0]);
        for (int i = 0; i < CROWD; i++)
            differ += memcmp(amx_pose_character_model(crowd[i]), amx_pose_character_model(twin[i]), sizeof model) != 0;
        /* character 3 against the pipeline */
        amx_pose_layer layers[3];
        uint32_t n = 0;
        for (uint32_t k = 0; k < 3; k++) {
            float t = (float)(frame + 3) / 60.0f + 0.1f * (float)k;
            float w = k == 2 && frame % 7 == 0 ? 0.0f : 0.2f + 0.1f * (float)k;
            if (w > 0.0f) {
                amx_pose_sample(clips[k], t, cursors[k], poses[k]);
                layers[n++] = (amx_pose_layer){poses[k], w, k == 1 ? weights : NULL};
            }
        }
        amx_pose_blend(layers, n, rest, out);
        amx_pose_to_model(s, out, model);
        differ += memcmp(model, amx_pose_character_model(crowd[3]), sizeof model) != 0;
        /* The workspace's pose is the blended pose of the last character it served. */
        amx_pose_character_evaluate(crowd[3], ws[1]);
        differ += memcmp(out->rotations, amx_pose_workspace_pose(ws[1])->rotations, BONES * sizeof(amx_quat)) != 0;
    }
    CHECK_EQ_INT(differ, 0);
    CHECK_EQ_INT(amx_pose_workspace_pose(ws[1])->bone_count, BONES);
    /* Errors. */
    amx_pose_character *c = NULL;
    amx_pose_character_desc bad = desc;
    bad.layer_count = 0;
    CHECK_RESULT(amx_pose_character_create(&bad, NULL, &c), AMX_ERR_INVALID_ARGUMENT);
    bad.layer_count = AMX_POSE_CHARACTER_MAX_LAYERS + 1;
    CHECK_RESULT(amx_pose_character_create(&bad, NULL, &c), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_create(NULL, NULL, &c), AMX_ERR_INVALID_ARGUMENT);
    const amx_pose_clip *holes[3] = {clips[0], NULL, clips[2]};
    bad.layer_count = 3;
    bad.clips = holes;
    CHECK_RESULT(amx_pose_character_create(&bad, NULL, &c), AMX_ERR_INVALID_ARGUMENT);
    CHECK(c == NULL);
    CHECK_RESULT(amx_pose_character_set_layer(crowd[0], 3, 0.0f, 1.0f, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_set_layer(crowd[0], 0, NAN, 1.0f, NULL), AMX_ERR_NON_FINITE);
    amx_pose_workspace *none = NULL;
    CHECK_RESULT(amx_pose_workspace_create(0, NULL, &none), AMX_ERR_INVALID_ARGUMENT);
    CHECK(none == NULL);
    /* A workspace too small: nothing is evaluated (the matrices stay the identities of creation). */
    amx_pose_workspace *small = NULL;
    CHECK_RESULT(amx_pose_workspace_create(BONES - 1, NULL, &small), AMX_OK);
    CHECK_RESULT(amx_pose_character_create(&desc, NULL, &c), AMX_OK);
    CHECK_RESULT(amx_pose_character_set_layer(c, 0, 0.3f, 1.0f, NULL), AMX_OK);
    amx_pose_character_evaluate(c, small);
    amx_mat34 identity = amx_mat34_identity();
    CHECK(memcmp(&amx_pose_character_model(c)[4], &identity, sizeof identity) == 0);
    amx_pose_character_free(c);
    amx_pose_workspace_free(small);
    /* Allocation failures: every one reported, nothing leaked. */
    for (long fail = 1; fail <= 2; fail++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, fail);
        amx_result r = amx_pose_character_create(&desc, &ta.allocator, &c);
        if (r == AMX_OK)
            amx_pose_character_free(c);
        else
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        amx_pose_workspace *w = NULL;
        r = amx_pose_workspace_create(BONES, &ta.allocator, &w);
        if (r == AMX_OK)
            amx_pose_workspace_free(w);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    for (int i = 0; i < CROWD; i++) {
        amx_pose_character_free(crowd[i]);
        amx_pose_character_free(twin[i]);
    }
    amx_pose_character_free(NULL);
    amx_pose_workspace_free(NULL);
    amx_pose_workspace_free(ws[0]);
    amx_pose_workspace_free(ws[1]);
    for (int k = 0; k < 3; k++) {
        amx_pose_free(poses[k]);
        amx_pose_clip_free(clips[k]);
    }
    amx_pose_free(rest);
    amx_pose_free(out);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}

TEST(range_split_covers_evenly)
{
    const uint32_t counts[5] = {0, 1, 7, 1000, 4294967295u};
    const uint32_t parts[5] = {1, 2, 3, 8, 64};
    for (int ci = 0; ci < 5; ci++)
        for (int pi = 0; pi < 5; pi++) {
            uint32_t expect = 0, smallest = UINT32_MAX, largest = 0;
            int gaps = 0;
            for (uint32_t p = 0; p < parts[pi]; p++) {
                uint32_t b, e;
                amx_pose_range_split(counts[ci], parts[pi], p, &b, &e);
                gaps += b != expect || e < b;
                expect = e;
                smallest = e - b < smallest ? e - b : smallest;
                largest = e - b > largest ? e - b : largest;
            }
            CHECK_EQ_INT(gaps, 0);
            CHECK(expect == counts[ci]);
            CHECK(largest - smallest <= 1);
        }
    uint32_t b = 5, e = 5;
    amx_pose_range_split(10, 0, 0, &b, &e);
    CHECK(b == 0 && e == 0);
    amx_pose_range_split(10, 2, 2, &b, &e);
    CHECK(b == 0 && e == 0);
}

TEST_MAIN(TEST_ENTRY(slerp_within_bound), TEST_ENTRY(sample_matches_track_eval), TEST_ENTRY(simd_matches_scalar),
          TEST_ENTRY(blend_and_model_match_mixer), TEST_ENTRY(errors_and_allocation_failures),
          TEST_ENTRY(merged_timelines_match_track_eval), TEST_ENTRY(merge_growth_cap_and_options),
          TEST_ENTRY(model_simd_matches_scalar_large), TEST_ENTRY(quat_blend_error_table),
          TEST_ENTRY(character_matches_pipeline_and_ranges), TEST_ENTRY(range_split_covers_evenly),
          TEST_ENTRY(simd_blend_edge_cases_match_scalar), TEST_ENTRY(simd_model_edge_cases_match_scalar),
          TEST_ENTRY(simd_sample_edge_cases_match_scalar))
