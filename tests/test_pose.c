/* The fast skeleton path (pose.h): its slerp's error bound against the exact
 * amx_quat_slerp, sampling against amx_track_eval, the SSE2 path against the
 * scalar reference (bit-identical), blending and model matrices against the
 * generic mixer + skeleton instance, errors and allocation failures. */
#include <string.h>

#include "animix/animix.h"
#include "animix/pose.h"
#include "harness.h"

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
    CHECK_RESULT(amx_pose_clip_create(s, amx_animation_set_animation(set, 2), NULL, NULL, &clip, NULL), AMX_OK);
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
        amx_pose_sample_scalar(clip, t, NULL, b);
        differ += memcmp(a->rotations, b->rotations, BONES * sizeof(amx_quat)) != 0;
        differ += memcmp(a->translations, b->translations, BONES * sizeof(amx_vec3)) != 0;
        amx_pose_sample_reference(clip, t, b);
        for (unsigned k = 0; k < BONES; k++)
            worst = fmax(worst, arc_between(a->rotations[k], b->rotations[k]));
        amx_pose_to_model(s, a, ma);
        amx_pose_to_model_scalar(s, a, mb);
        differ += memcmp(ma, mb, sizeof ma) != 0;
    }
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
        amx_pose_blend_scalar(layers, 3, rest, out_scalar);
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

TEST_MAIN(TEST_ENTRY(slerp_within_bound), TEST_ENTRY(sample_matches_track_eval), TEST_ENTRY(simd_matches_scalar),
          TEST_ENTRY(blend_and_model_match_mixer), TEST_ENTRY(errors_and_allocation_failures))
