/* Skeleton instances driven by a mixer: registration, the "upper body shoots,
 * lower body runs" weight-template blend, bone LOD (channels, followed skin
 * matrices, blend without pop) and allocation-free frames. */
#include <stdlib.h>
#include <string.h>

#include "test_skeleton_common.h"

/* ---- fixture: humanoid + "run" / "shoot" animating every bone's rotquat ---- */

static const float key_times[3] = {0.0f, 0.5f, 1.0f};

/* run: about X by (10 + 3 i) * {-1, 1, -0.5} degrees (LINEAR);
 * shoot: about Y by (5 + 2 i) * {0.5, -1, 1} degrees (LINEAR for even bones, CONSTANT for odd). */
static amx_quat run_key(int bone, int k)
{
    static const double f[3] = {-1.0, 1.0, -0.5};
    return axis_angle(1, 0, 0, (10.0 + 3.0 * bone) * f[k]);
}

static amx_quat shoot_key(int bone, int k)
{
    static const double f[3] = {0.5, -1.0, 1.0};
    return axis_angle(0, 1, 0, (5.0 + 2.0 * bone) * f[k]);
}

static bool is_upper(int bone) { return bone >= SPINE && bone <= RHAND; }

typedef struct fixture {
    amx_skeleton *skeleton;
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_skeleton_instance *inst;
    uint32_t run, shoot, upper, lower;
} fixture;

static amx_track *quat_track(amx_track_kind kind, const amx_quat *keys, const amx_allocator *a)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = AMX_TYPE_QUAT;
    d.key_count = 3;
    d.times = key_times;
    d.values.q = keys;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, a, &t, NULL), AMX_OK);
    return t;
}

static amx_animation *make_animation(const char *name, const char *prefix, bool shoot, const amx_allocator *a)
{
    char names[HUMANOID_BONES][64];
    const char *name_ptrs[HUMANOID_BONES];
    amx_track *tracks[HUMANOID_BONES];
    for (int i = 0; i < HUMANOID_BONES; i++) {
        amx_quat keys[3];
        for (int k = 0; k < 3; k++)
            keys[k] = shoot ? shoot_key(i, k) : run_key(i, k);
        amx_track_kind kind = shoot && i % 2 ? AMX_TRACK_KIND_CONSTANT : AMX_TRACK_KIND_LINEAR;
        tracks[i] = quat_track(kind, keys, a);
        snprintf(names[i], sizeof names[i], "%s%s.rotquat", prefix, humanoid_names[i]);
        name_ptrs[i] = names[i];
    }
    amx_animation_desc d;
    memset(&d, 0, sizeof d);
    d.name = name;
    d.track_names = name_ptrs;
    d.tracks = tracks;
    d.track_count = HUMANOID_BONES;
    amx_animation *anim = NULL;
    amx_error err;
    amx_result r = amx_animation_create(&d, a, &anim, &err);
    CHECK_MSG(r == AMX_OK, "animation_create: %s", r == AMX_OK ? "" : err.message);
    return anim;
}

/* bones NULL: the plain humanoid. lod_blend_distance 0: the default. */
static void fixture_init(fixture *f, const char *prefix, const amx_bone_desc *bones, float lod_blend_distance,
                         const amx_allocator *a)
{
    amx_bone_desc plain[HUMANOID_BONES];
    humanoid(plain);
    memset(f, 0, sizeof *f);
    amx_error err;
    CHECK_RESULT(amx_skeleton_create(bones ? bones : plain, HUMANOID_BONES, a, &f->skeleton, &err), AMX_OK);
    amx_weight_template *templates[2] = {NULL, NULL};
    CHECK_RESULT(amx_weight_template_from_subtree(f->skeleton, "upper_body", prefix, "Spine", 1.0f, 0.0f, 0, a,
                                                  &templates[0], &err),
                 AMX_OK);
    CHECK_RESULT(amx_weight_template_invert(templates[0], "lower_body", a, &templates[1], &err), AMX_OK);
    amx_animation *anims[2] = {make_animation("run", prefix, false, a), make_animation("shoot", prefix, true, a)};
    amx_animation_set_desc sd = {anims, 2, templates, 2};
    CHECK_RESULT(amx_animation_set_create(&sd, a, &f->set, &err), AMX_OK);
    amx_mixer_desc md;
    memset(&md, 0, sizeof md);
    md.set = f->set;
    CHECK_RESULT(amx_mixer_create(&md, a, &f->mixer), AMX_OK);
    amx_skeleton_instance_desc id = {lod_blend_distance, 0u};
    CHECK_RESULT(amx_skeleton_instance_create(f->skeleton, &id, a, &f->inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(f->inst, f->mixer, prefix), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(f->set, "run", &f->run), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(f->set, "shoot", &f->shoot), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_template(f->set, "upper_body", &f->upper), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_template(f->set, "lower_body", &f->lower), AMX_OK);
}

static void fixture_free(fixture *f)
{
    amx_mixer_free(f->mixer);
    amx_skeleton_instance_free(f->inst);
    amx_animation_set_free(f->set);
    amx_skeleton_free(f->skeleton);
}

static amx_quat bone_rot(fixture *f, uint32_t bone)
{
    return amx_transform_rot_quat(amx_skeleton_instance_bone(f->inst, bone));
}

/* Model matrices composed by hand from the transforms' current values (all bones inherit scale). */
static void hand_models(amx_skeleton_instance *inst, hmat out[HUMANOID_BONES])
{
    const amx_skeleton *s = amx_skeleton_instance_skeleton(inst);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        const amx_value *v = amx_skeleton_instance_bone(inst, i)->animatable.values;
        hmat local = h_local(v[AMX_TRANSFORM_POS].as.v3, v[AMX_TRANSFORM_ROTQUAT].as.q, v[AMX_TRANSFORM_SCALE].as.v3,
                             v[AMX_TRANSFORM_PIVOT].as.v3);
        int32_t p = amx_skeleton_bone_parent(s, i);
        out[i] = p < 0 ? local : h_mul(out[p], local);
    }
}

/* ---- registration ---- */

TEST(register_channels)
{
    fixture f;
    fixture_init(&f, "Hero:", NULL, 0.0f, NULL);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        char name[64];
        uint32_t id = 0;
        snprintf(name, sizeof name, "Hero:%s.rotquat", humanoid_names[i]);
        CHECK_RESULT(amx_animation_set_find_channel(f.set, name, &id), AMX_OK);
        CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_ROTQUAT), id);
        CHECK(amx_mixer_has_channel(f.mixer, id));
        /* Not animated by any animation: not added. */
        CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_POS), -1);
        CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_ROTEULER), -1);
        CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_SCALE), -1);
        CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_PIVOT), -1);
        CHECK(amx_mixer_is_channel_lod_enabled(f.mixer, id));
    }
    CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, HUMANOID_BONES, AMX_TRANSFORM_ROTQUAT), -1);
    CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, 0, AMX_TRANSFORM_VALUE_COUNT), -1);
    /* Bones are detail channels. */
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 0, f.run), AMX_OK);
    const uint32_t *ids = NULL;
    size_t count = 0;
    amx_mixer_used_channels(f.mixer, AMX_EVAL_DETAIL, &ids, &count);
    CHECK_EQ_INT(count, HUMANOID_BONES);
    amx_mixer_used_channels(f.mixer, AMX_EVAL_GLOBAL, &ids, &count);
    CHECK_EQ_INT(count, 0);

    char long_prefix[AMX_SKELETON_MAX_PREFIX + 2];
    memset(long_prefix, 'p', sizeof long_prefix);
    long_prefix[AMX_SKELETON_MAX_PREFIX + 1] = '\0';
    int32_t hips_channel = amx_skeleton_instance_channel(f.inst, HIPS, AMX_TRANSFORM_ROTQUAT);
    CHECK_RESULT(amx_skeleton_instance_register(f.inst, f.mixer, long_prefix), AMX_ERR_LIMIT);
    CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, HIPS, AMX_TRANSFORM_ROTQUAT), hips_channel); /* unchanged */
    CHECK(hips_channel >= 0);
    long_prefix[AMX_SKELETON_MAX_PREFIX] = '\0'; /* exactly the limit: accepted, nothing matches */
    CHECK_RESULT(amx_skeleton_instance_register(f.inst, f.mixer, long_prefix), AMX_OK);
    CHECK_EQ_INT(amx_skeleton_instance_channel(f.inst, HIPS, AMX_TRANSFORM_ROTQUAT), -1);
    CHECK_RESULT(amx_skeleton_instance_register(NULL, f.mixer, ""), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_skeleton_instance_register(f.inst, NULL, ""), AMX_ERR_INVALID_ARGUMENT);
    fixture_free(&f);
}

/* ---- the issue: upper body shoots, lower body runs ---- */

static void check_upper_shoots_lower_runs(fixture *f)
{
    static const float times[] = {0.0f, 0.2f, 0.5f, 0.77f, 1.0f};
    for (size_t n = 0; n < sizeof times / sizeof times[0]; n++) {
        float t = times[n];
        CHECK_RESULT(amx_mixer_set_slot_time(f->mixer, 0, t), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(f->mixer, 1, t), AMX_OK);
        amx_mixer_eval(f->mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(f->inst, NULL);
        hmat expected_model[HUMANOID_BONES];
        for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
            uint32_t channel = (uint32_t)amx_skeleton_instance_channel(f->inst, i, AMX_TRANSFORM_ROTQUAT);
            uint32_t anim = is_upper((int)i) ? f->shoot : f->run;
            amx_value v;
            CHECK_RESULT(amx_track_eval(amx_animation_set_track(f->set, anim, channel), t, NULL, &v), AMX_OK);
            amx_quat q = bone_rot(f, i);
            amx_value got = amx_value_quat(q);
            double err = 0.0; /* the mixer's bone path: within mixer.h's bound of the exact track value */
            CHECK_MSG(amx_test_within_mixer_bound(&got, &v, &err),
                      "t %g bone %s: (%g %g %g %g) %g rad from %s's (%g %g %g %g)", (double)t, humanoid_names[i],
                      (double)q.x, (double)q.y, (double)q.z, (double)q.w, err, is_upper((int)i) ? "shoot" : "run",
                      (double)v.as.q.x, (double)v.as.q.y, (double)v.as.q.z, (double)v.as.q.w);
            int key = t == 0.0f ? 0 : t == 0.5f ? 1 : t == 1.0f ? 2 : -1;
            if (key >= 0) {
                amx_quat k = is_upper((int)i) ? shoot_key((int)i, key) : run_key((int)i, key);
                CHECK_NEAR(q.x, k.x, 1e-6);
                CHECK_NEAR(q.y, k.y, 1e-6);
                CHECK_NEAR(q.z, k.z, 1e-6);
                CHECK_NEAR(q.w, k.w, 1e-6);
            }
            /* The local matrix uses that rotation; the model composes the chain. */
            amx_bone_desc b;
            amx_skeleton_bone(f->skeleton, i, &b);
            hmat local = h_local(b.pos, v.as.q, amx_vec3_make(1, 1, 1), amx_vec3_make(0, 0, 0));
            int32_t p = b.parent;
            expected_model[i] = p < 0 ? local : h_mul(expected_model[p], local);
            /* The rotation is within the mixer's 2e-6 rad of arc of v (a
             * rotation angle of 4e-6: a unit-scale matrix element within
             * 4e-6), plus float rounding (1e-6). */
            CHECK_MAT(&amx_skeleton_instance_local_matrices(f->inst)[i], local,
                      2.0 * AMX_TEST_MIXER_ROT_BOUND + AMX_TEST_MIXER_VEC_BOUND);
            CHECK_MAT(&amx_skeleton_instance_model_matrices(f->inst)[i], expected_model[i], 1e-5);
        }
    }
}

TEST(upper_body_shoots_lower_body_runs)
{
    fixture f;
    fixture_init(&f, "", NULL, 0.0f, NULL);
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 0, f.run), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 1, f.shoot), AMX_OK);
    CHECK_RESULT(amx_mixer_apply_template(f.mixer, 1, f.upper, false), AMX_OK);
    CHECK_RESULT(amx_mixer_apply_template(f.mixer, 0, f.upper, true), AMX_OK); /* its inverse */
    check_upper_shoots_lower_runs(&f);

    /* Same with the inverted template object instead of the invert flag. */
    CHECK_RESULT(amx_mixer_reset_template(f.mixer, 0), AMX_OK);
    CHECK_RESULT(amx_mixer_apply_template(f.mixer, 0, f.lower, false), AMX_OK);
    check_upper_shoots_lower_runs(&f);

    /* Sanity: without templates both contribute, so the legs are not the run's. */
    CHECK_RESULT(amx_mixer_reset_template(f.mixer, 0), AMX_OK);
    CHECK_RESULT(amx_mixer_reset_template(f.mixer, 1), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 0, 0.5f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 1, 0.5f), AMX_OK);
    amx_mixer_eval(f.mixer, AMX_EVAL_ALL);
    amx_quat q = bone_rot(&f, LLEG), run = run_key(LLEG, 1);
    CHECK(fabs((double)q.x - (double)run.x) > 0.01);
    fixture_free(&f);
}

/* ---- LOD ---- */

static void lod_bones(amx_bone_desc b[HUMANOID_BONES])
{
    humanoid(b);
    b[LARM].lod_distance = 15.0f; /* LeftHand -> 15 */
    b[RARM].lod_distance = 12.0f;
    b[RHAND].lod_distance = 30.0f; /* -> 12 */
    b[HEAD].lod_distance = 20.0f;
    b[RUPLEG].lod_distance = 9.0f;
    b[RLEG].lod_distance = 3.0f;
}

static const float lod_expected[HUMANOID_BONES] = {0, 0, 0, 0, 20, 15, 15, 12, 12, 0, 0, 9, 3};

static bool expected_computed(uint32_t bone, float distance)
{
    return lod_expected[bone] == 0.0f || distance < lod_expected[bone];
}

static uint32_t nearest_computed_ancestor(const amx_skeleton_instance *inst, uint32_t bone)
{
    int32_t b = (int32_t)bone;
    while (!amx_skeleton_instance_bone_computed(inst, (uint32_t)b))
        b = amx_skeleton_bone_parent(amx_skeleton_instance_skeleton(inst), (uint32_t)b);
    return (uint32_t)b;
}

TEST(lod_disables_bones)
{
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    fixture f;
    fixture_init(&f, "", b, -1.0f, NULL); /* no blend: disabled bones follow exactly */
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 0, f.run), AMX_OK);
    static const float distances[] = {0.0f, 2.9f, 3.0f, 4.0f, 5.0f, 8.99f, 9.0f, 12.0f, 14.99f,
                                      15.0f, 19.0f, 20.0f, 100.0f, 13.0f, 0.0f};
    float t = 0.0f;
    for (size_t n = 0; n < sizeof distances / sizeof distances[0]; n++) {
        float d = distances[n];
        CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, d), AMX_OK);
        amx_quat before[HUMANOID_BONES];
        for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
            bool computed = expected_computed(i, d);
            uint32_t channel = (uint32_t)amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_ROTQUAT);
            CHECK_MSG(amx_skeleton_instance_bone_computed(f.inst, i) == computed, "distance %g bone %s", (double)d,
                      humanoid_names[i]);
            CHECK_MSG(amx_mixer_is_channel_lod_enabled(f.mixer, channel) == computed, "distance %g bone %s",
                      (double)d, humanoid_names[i]);
            before[i] = bone_rot(&f, i);
        }
        t = 0.05f + 0.06f * (float)n; /* inside the keys, a new time every step */
        CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 0, t), AMX_OK);
        amx_mixer_eval(f.mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(f.inst, NULL);
        const amx_mat34 *M = amx_skeleton_instance_model_matrices(f.inst);
        const amx_mat34 *W = amx_skeleton_instance_world_matrices(f.inst);
        const amx_mat34 *K = amx_skeleton_instance_skin_matrices(f.inst);
        for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
            amx_quat q = bone_rot(&f, i);
            bool moved = memcmp(&q, &before[i], sizeof q) != 0;
            if (expected_computed(i, d)) {
                CHECK_MSG(moved, "distance %g: computed bone %s not evaluated", (double)d, humanoid_names[i]);
                amx_bone_desc bd;
                amx_skeleton_bone(f.skeleton, i, &bd);
                CHECK_MAT(&K[i], h_mul(h_from(&M[i]), h_from(bd.inverse_bind)), 1e-6);
                continue;
            }
            CHECK_MSG(!moved, "distance %g: disabled bone %s evaluated", (double)d, humanoid_names[i]);
            uint32_t a = nearest_computed_ancestor(f.inst, i);
            CHECK_MSG(mat_equal(&K[i], &K[a]) && mat_equal(&M[i], &M[a]) && mat_equal(&W[i], &W[a]),
                      "distance %g: bone %s does not follow %s", (double)d, humanoid_names[i], humanoid_names[a]);
        }
    }
    /* Back at distance 0 everything is re-enabled and rebuilt from the current values. */
    hmat expected[HUMANOID_BONES];
    hand_models(f.inst, expected);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        CHECK_MAT(&amx_skeleton_instance_model_matrices(f.inst)[i], expected[i], 1e-5);

    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, nanf("")), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, 100.0f), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, -5.0f), AMX_OK); /* counts as 0 */
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        CHECK(amx_skeleton_instance_bone_computed(f.inst, i));
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, INFINITY), AMX_OK);
    CHECK(!amx_skeleton_instance_bone_computed(f.inst, HEAD) && amx_skeleton_instance_bone_computed(f.inst, NECK));
    fixture_free(&f);
}

/* Registering after the distance is set LOD-disables the far bones' channels at once. */
TEST(lod_before_register)
{
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    fixture f;
    fixture_init(&f, "", b, 0.0f, NULL);
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, 16.0f), AMX_OK);
    amx_mixer_reset_channels(f.mixer);
    CHECK_RESULT(amx_skeleton_instance_register(f.inst, f.mixer, ""), AMX_OK);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        uint32_t channel = (uint32_t)amx_skeleton_instance_channel(f.inst, i, AMX_TRANSFORM_ROTQUAT);
        CHECK(amx_mixer_is_channel_lod_enabled(f.mixer, channel) == expected_computed(i, 16.0f));
    }
    fixture_free(&f);
}

/* Within the blend distance, K = lerp(K_parent, K_own, k), k = (d_switch - distance) / blend. */
TEST(lod_blend_formula)
{
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    fixture f;
    fixture_init(&f, "", b, 0.5f, NULL);
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 0, f.run), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 0, 0.3f), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, 14.8f), AMX_OK);
    amx_mixer_eval(f.mixer, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(f.inst, NULL);
    const amx_mat34 *M = amx_skeleton_instance_model_matrices(f.inst);
    const amx_mat34 *K = amx_skeleton_instance_skin_matrices(f.inst);
    double k = (15.0 - (double)14.8f) / 0.5;
    hmat own[HUMANOID_BONES];
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        amx_bone_desc bd;
        amx_skeleton_bone(f.skeleton, i, &bd);
        own[i] = h_mul(h_from(&M[i]), h_from(bd.inverse_bind));
    }
    hmat arm, hand;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            arm.m[r][c] = own[CHEST].m[r][c] * (1 - k) + own[LARM].m[r][c] * k;
            hand.m[r][c] = arm.m[r][c] * (1 - k) + own[LHAND].m[r][c] * k;
        }
    CHECK(h_max_diff(&K[LARM], own[LARM]) > 1e-3); /* really blended */
    CHECK_MAT(&K[LARM], arm, 1e-5);
    CHECK_MAT(&K[LHAND], hand, 1e-5);
    CHECK_MAT(&K[HEAD], own[HEAD], 1e-6);   /* switches at 20: not blended yet */
    CHECK(mat_equal(&K[RARM], &K[CHEST])); /* disabled since 12 */
    CHECK(mat_equal(&K[RHAND], &K[CHEST]));
    /* World matrices are not blended. */
    CHECK(mat_equal(&amx_skeleton_instance_world_matrices(f.inst)[LARM], &M[LARM]));

    /* Farther than the blend distance from the switch: no blend, own skin again. */
    CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, 13.0f), AMX_OK);
    amx_skeleton_instance_compute(f.inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(f.inst), 0);
    CHECK_MAT(&K[LARM], own[LARM], 1e-6);
    CHECK_MAT(&K[LHAND], own[LHAND], 1e-6);
    fixture_free(&f);
}

/* A disabled root keeps its model and skin; its children follow it. */
TEST(lod_disabled_root)
{
    amx_bone_desc b[2];
    memset(b, 0, sizeof b);
    b[0].name = "Root";
    b[0].parent = -1;
    b[0].lod_distance = 5.0f;
    b[1].name = "Child";
    b[1].parent = 0;
    b[1].pos = amx_vec3_make(0, 1, 0);
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(b, 2, NULL, &s, NULL), AMX_OK);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_set_distance(inst, 6.0f), AMX_OK);
    CHECK(!amx_skeleton_instance_bone_computed(inst, 0) && !amx_skeleton_instance_bone_computed(inst, 1));
    amx_quat q = axis_angle(0, 0, 1, 90);
    CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, 0), q), AMX_OK);
    amx_mat34 rw = amx_mat34_translation(amx_vec3_make(0, 0, 7));
    amx_skeleton_instance_compute(inst, &rw);
    const amx_mat34 *M = amx_skeleton_instance_model_matrices(inst);
    const amx_mat34 *W = amx_skeleton_instance_world_matrices(inst);
    const amx_mat34 *K = amx_skeleton_instance_skin_matrices(inst);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0);
    CHECK_MAT(&M[0], h_identity(), 0);
    CHECK_MAT(&K[0], h_identity(), 0);
    CHECK_MAT(&W[0], h_translation(0, 0, 7), 0);
    CHECK(mat_equal(&K[1], &K[0]) && mat_equal(&W[1], &W[0]));
    /* Re-enabled: the rotation set while disabled is picked up. */
    CHECK_RESULT(amx_skeleton_instance_set_distance(inst, 1.0f), AMX_OK);
    amx_skeleton_instance_compute(inst, &rw);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 2);
    CHECK_MAT(&M[0], h_rotation(q), 1e-6);
    CHECK_MAT(&M[1], h_mul(h_rotation(q), h_translation(0, 1, 0)), 1e-6);
    CHECK_MAT(&K[1], h_mul(h_mul(h_rotation(q), h_translation(0, 1, 0)), h_translation(0, -1, 0)), 1e-6);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* Largest element change of any skin matrix over a distance sweep 0 -> 25. */
static double sweep_max_jump(const amx_skeleton *s, float blend, const amx_quat *pose, float step)
{
    amx_skeleton_instance *inst = NULL;
    amx_skeleton_instance_desc desc = {blend, 0u};
    CHECK_RESULT(amx_skeleton_instance_create(s, &desc, NULL, &inst), AMX_OK);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, i), pose[i]), AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    amx_mat34 prev[HUMANOID_BONES];
    memcpy(prev, amx_skeleton_instance_skin_matrices(inst), sizeof prev);
    double worst = 0.0;
    for (int n = 1; (float)n * step <= 25.0f; n++) {
        CHECK_RESULT(amx_skeleton_instance_set_distance(inst, (float)n * step), AMX_OK);
        amx_skeleton_instance_compute(inst, NULL);
        const amx_mat34 *K = amx_skeleton_instance_skin_matrices(inst);
        for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
            double jump = h_max_diff(&K[i], h_from(&prev[i]));
            worst = jump > worst ? jump : worst;
        }
        memcpy(prev, K, sizeof prev);
    }
    amx_skeleton_instance_free(inst);
    return worst;
}

TEST(lod_sweep_has_no_pop)
{
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, NULL, &s, NULL), AMX_OK);
    uint64_t rng = amx_test_seed();
    amx_quat pose[HUMANOID_BONES];
    for (int i = 0; i < HUMANOID_BONES; i++)
        pose[i] = amx_quat_normalize(amx_quat_make(amx_test_rand_float(&rng, -1, 1), amx_test_rand_float(&rng, -1, 1),
                                                   amx_test_rand_float(&rng, -1, 1), amx_test_rand_float(&rng, -1, 1)));
    /* Own skins K_own (everything computed, distance 0) and the largest
     * difference D between a bone's and any ancestor's. */
    amx_skeleton_instance *ref = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &ref), AMX_OK);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(ref, i), pose[i]), AMX_OK);
    amx_skeleton_instance_compute(ref, NULL);
    const amx_mat34 *own = amx_skeleton_instance_skin_matrices(ref);
    double d_max = 0.0;
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        for (int32_t a = amx_skeleton_bone_parent(s, i); a >= 0; a = amx_skeleton_bone_parent(s, (uint32_t)a)) {
            double d = h_max_diff(&own[i], h_from(&own[a]));
            d_max = d > d_max ? d : d_max;
        }
    CHECK(d_max > 0.1);
    /* S_i = (1-k) S_parent + k K_own with up to two blended levels (arm and
     * hand switch together): |dS/dk| <= 3 D, and k moves by step / blend. */
    const float step = 0.01f, blend = 0.5f;
    double bound = (double)(step / blend) * 3.0 * d_max + 1e-5;
    double blended = sweep_max_jump(s, blend, pose, step);
    double popping = sweep_max_jump(s, -1.0f, pose, step);
    CHECK_MSG(blended <= bound, "largest skin change per step %g > bound %g", blended, bound);
    CHECK_MSG(popping > bound, "without the blend the switch pops: %g vs bound %g", popping, bound);
    amx_skeleton_instance_free(ref);
    amx_skeleton_free(s);
}

/* ---- per-frame evaluation allocates nothing ---- */

TEST(frames_do_not_allocate)
{
    amx_test_allocator a;
    amx_test_allocator_init(&a, 0);
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    fixture f;
    fixture_init(&f, "", b, 0.0f, &a.allocator);
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 0, f.run), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(f.mixer, 1, f.shoot), AMX_OK);
    CHECK_RESULT(amx_mixer_apply_template(f.mixer, 1, f.upper, false), AMX_OK);
    CHECK_RESULT(amx_mixer_apply_template(f.mixer, 0, f.upper, true), AMX_OK);
    /* Registering binds the bones to the pose path: it makes the clips of the
     * slots' animations (once per animation); frames allocate nothing. */
    CHECK_RESULT(amx_skeleton_instance_register(f.inst, f.mixer, ""), AMX_OK);
    long attempts = a.attempts, live = a.live_blocks;
    uint32_t rebuilt = 0;
    for (int frame = 0; frame < 1000; frame++) {
        float t = (float)frame / 60.0f;
        CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 0, t), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(f.mixer, 1, t * 0.5f), AMX_OK);
        CHECK_RESULT(amx_skeleton_instance_set_distance(f.inst, (float)(frame % 250) * 0.1f), AMX_OK);
        amx_mixer_eval(f.mixer, AMX_EVAL_ALL);
        amx_mat34 rw = amx_mat34_translation(amx_vec3_make(t, 0, 0));
        amx_skeleton_instance_compute(f.inst, &rw);
        rebuilt += amx_skeleton_instance_rebuilt_count(f.inst);
    }
    CHECK(rebuilt > 0);
    CHECK_EQ_INT(a.attempts, attempts);
    CHECK_EQ_INT(a.live_blocks, live);
    fixture_free(&f);
    CHECK_EQ_INT(a.live_blocks, 0);
    CHECK_EQ_INT(a.live_bytes, 0);
}

/* ==== the mixer's bone path: edge cases ====
 * A "rich" fixture: the humanoid, animations animating pos, rotquat and
 * scale under one or two prefixes, an additive delta animation, and helpers
 * computing the expected values from the tracks (amx_track_eval) or from the
 * generic path (a mixer with no skeleton registered, driving plain values). */

static const float rich_times[3] = {0.0f, 0.5f, 1.0f};

static amx_track *rich_track(amx_type type, const void *keys)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = 3;
    d.times = rich_times;
    if (type == AMX_TYPE_QUAT)
        d.values.q = (const amx_quat *)keys;
    else
        d.values.v3 = (const amx_vec3 *)keys;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* Keys of bone i, value kind k (0 pos, 1 rotquat, 2 scale) in animation `variant`
 * (0 walk, 1 wave, 2 delta: small deltas / scale ratios near 1). */
static void rich_keys(int variant, int i, int k, amx_vec3 v[3], amx_quat q[3])
{
    for (int n = 0; n < 3; n++) {
        double f = (double)(n + 1) * (variant == 1 ? -0.7 : 1.0) + 0.1 * i;
        if (k == 0)
            v[n] = variant == 2 ? amx_vec3_make((float)(0.01 * f), (float)(-0.02 * f), 0.005f)
                                : amx_vec3_make((float)(0.1 * f), (float)(1.0 + 0.05 * f), (float)(-0.2 * f));
        else if (k == 2)
            v[n] = variant == 2 ? amx_vec3_make((float)(1.0 + 0.05 * f), 1.0f, (float)(1.0 - 0.03 * f))
                                : amx_vec3_make((float)(1.0 + 0.1 * f), (float)(1.0 - 0.05 * f), 1.0f);
        else
            q[n] = variant == 2 ? axis_angle(0, 0, 1, 3.0 * f)
                                : axis_angle(variant ? 0 : 1, variant ? 1 : 0, 0.3, 12.0 * f + 5.0 * i);
    }
}

/* Animation `name` of the variant for the bones of `prefix` (and of prefix2 when non-NULL). */
static amx_animation *rich_animation(const char *name, int variant, const char *prefix, const char *prefix2)
{
    static const char *const suffix[3] = {"pos", "rotquat", "scale"};
    char names[2 * HUMANOID_BONES * 3][64];
    const char *ptrs[2 * HUMANOID_BONES * 3];
    amx_track *tracks[2 * HUMANOID_BONES * 3];
    uint32_t n = 0;
    for (int p = 0; p < (prefix2 ? 2 : 1); p++)
        for (int i = 0; i < HUMANOID_BONES; i++)
            for (int k = 0; k < 3; k++) {
                if (variant == 1 && k != 1 && i != HIPS) /* wave: rotations, and the hips' pos / scale */
                    continue;
                if (variant == 2 && i % 3 != 0) /* delta: every third bone */
                    continue;
                amx_vec3 v[3];
                amx_quat q[3];
                rich_keys(variant, i + 7 * p, k, v, q);
                tracks[n] = rich_track(k == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3, k == 1 ? (const void *)q : (const void *)v);
                snprintf(names[n], sizeof names[n], "%s%s.%s", p ? prefix2 : prefix, humanoid_names[i], suffix[k]);
                ptrs[n] = names[n];
                n++;
            }
    amx_animation_desc d;
    memset(&d, 0, sizeof d);
    d.name = name;
    d.track_names = ptrs;
    d.tracks = tracks;
    d.track_count = n;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&d, NULL, &anim, NULL), AMX_OK);
    return anim;
}

typedef struct rich {
    amx_skeleton *skeleton;
    amx_animation_set *set;
    uint32_t walk, wave, delta;
} rich;

/* prefix2 non-NULL: every animation animates both prefixes' bones. */
static void rich_init(rich *r, const char *prefix, const char *prefix2)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    memset(r, 0, sizeof *r);
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, NULL, &r->skeleton, NULL), AMX_OK);
    amx_animation *anims[3] = {rich_animation("walk", 0, prefix, prefix2), rich_animation("wave", 1, prefix, prefix2),
                               rich_animation("delta", 2, prefix, prefix2)};
    amx_animation_set_desc sd = {anims, 3, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &r->set, NULL), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(r->set, "walk", &r->walk), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(r->set, "wave", &r->wave), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(r->set, "delta", &r->delta), AMX_OK);
}

static void rich_free(rich *r)
{
    amx_animation_set_free(r->set);
    amx_skeleton_free(r->skeleton);
}

static const amx_transform_value bone_kinds[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};

/* The generic path: plain values of the bones' channel names on a mixer with no skeleton. */
typedef struct generic_rig {
    amx_mixer *mixer;
    amx_value values[HUMANOID_BONES][3];
    uint32_t ids[HUMANOID_BONES][3];
    bool present[HUMANOID_BONES][3];
} generic_rig;

static void generic_init(generic_rig *g, const rich *r, const char *prefix, const amx_mixer_desc *desc)
{
    static const char *const suffix[3] = {".pos", ".rotquat", ".scale"};
    memset(g, 0, sizeof *g);
    CHECK_RESULT(amx_mixer_create(desc, NULL, &g->mixer), AMX_OK);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        for (int k = 0; k < 3; k++) {
            char name[64];
            snprintf(name, sizeof name, "%s%s", humanoid_names[i], suffix[k]);
            g->values[i][k].type = k == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3;
            amx_channel_desc c = {prefix, name, &g->values[i][k], amx_skeleton_default_track(r->skeleton, i, bone_kinds[k]),
                                  NULL, 0, true, AMX_DELTA_OP_AUTO};
            amx_result res = amx_mixer_add_channel(g->mixer, &c, &g->ids[i][k]);
            CHECK(res == AMX_OK || res == AMX_ERR_NOT_FOUND);
            g->present[i][k] = res == AMX_OK;
        }
}

/* Every bone value of inst within mixer.h's bound of the generic rig's; returns the worst error. */
static double check_against_generic(amx_skeleton_instance *inst, const generic_rig *g, const char *what)
{
    double worst = 0.0;
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        for (int k = 0; k < 3; k++) {
            if (!g->present[i][k])
                continue;
            const amx_value *got = &amx_skeleton_instance_bone(inst, i)->values[bone_kinds[k]];
            double err = 0.0;
            CHECK_MSG(amx_test_within_mixer_bound(got, &g->values[i][k], &err), "%s: bone %s value %d: %g", what,
                      humanoid_names[i], (int)bone_kinds[k], err);
            worst = err > worst ? err : worst;
        }
    return worst;
}

/* The same slot setup on both mixers. */
static void both_slot(amx_mixer *a, amx_mixer *b, uint32_t slot, uint32_t anim, float t, float w, bool additive)
{
    amx_mixer *m[2] = {a, b};
    for (int n = 0; n < 2; n++) {
        CHECK_RESULT(amx_mixer_set_slot_animation(m[n], slot, anim), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(m[n], slot, t), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_weight(m[n], slot, w), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_additive(m[n], slot, additive), AMX_OK);
    }
}

static amx_mat34 local_of(amx_skeleton_instance *inst, uint32_t bone)
{
    return amx_skeleton_instance_local_matrices(inst)[bone];
}

/* LOD-disabled bones keep their values and are not written, whatever the frame. */
TEST(bone_path_lod_disabled_bones_keep_values)
{
    rich r;
    rich_init(&r, "", NULL);
    amx_bone_desc b[HUMANOID_BONES];
    lod_bones(b);
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, NULL, &s, NULL), AMX_OK);
    amx_mixer *m = NULL;
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
    amx_skeleton_instance *inst = NULL;
    amx_skeleton_instance_desc id = {-1.0f, 0u};
    CHECK_RESULT(amx_skeleton_instance_create(s, &id, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 0, r.walk), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 1, r.wave), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(m, 1, 0.4f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.2f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_RESULT(amx_skeleton_instance_set_distance(inst, 13.0f), AMX_OK); /* RARM, RHAND, RUPLEG, RLEG off */
    amx_value before[HUMANOID_BONES][3];
    for (uint32_t i = 0; i < HUMANOID_BONES; i++)
        for (int k = 0; k < 3; k++)
            before[i][k] = amx_skeleton_instance_bone(inst, i)->values[bone_kinds[k]];
    for (int frame = 1; frame <= 4; frame++) {
        CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.2f + 0.15f * (float)frame), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(m, 1, 0.1f * (float)frame), AMX_OK);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, NULL);
        for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
            bool computed = amx_skeleton_instance_bone_computed(inst, i);
            CHECK(computed == expected_computed(i, 13.0f));
            for (int k = 0; k < 3; k++) {
                const amx_value *v = &amx_skeleton_instance_bone(inst, i)->values[bone_kinds[k]];
                bool same = amx_value_equal(v, &before[i][k]);
                CHECK_MSG(computed ? !same : same, "frame %d bone %s value %d: %s", frame, humanoid_names[i],
                          (int)bone_kinds[k], computed ? "not evaluated" : "written while LOD-disabled");
                before[i][k] = *v;
            }
        }
    }
    amx_mixer_free(m);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
    rich_free(&r);
}

/* The later write wins: a user's rotation set after the eval stays (through
 * amx_skeleton_instance_bone and in the matrices), one set before the eval is
 * overwritten - also when the mixer's value did not change since the last frame. */
/* `wave` animates every bone's rotation but only the hips' pos and scale (a
 * binding whose write list is partial), `walk` every kind of every bone. */
static void later_write_wins(bool wave)
{
    rich r;
    rich_init(&r, "", NULL);
    amx_mixer *m = NULL;
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 0, wave ? r.wave : r.walk), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.3f), AMX_OK);
    amx_transform *chest = amx_skeleton_instance_bone(inst, CHEST); /* a pointer kept across frames */
    amx_quat user = axis_angle(0, 0, 1, 77.0);
    amx_vec3 pos = amx_transform_pos(chest), scale = amx_transform_scale(chest);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    pos = amx_transform_pos(amx_skeleton_instance_bone(inst, CHEST));
    scale = amx_transform_scale(amx_skeleton_instance_bone(inst, CHEST));
    hmat user_local = h_local(pos, user, scale, amx_vec3_make(0, 0, 0));
    hmat mixed_local;

    /* 1. After the eval, through the kept pointer (no amx_skeleton_instance_bone in between). */
    amx_mixer_eval(m, AMX_EVAL_ALL); /* the same frame again: nothing new */
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.3001f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL); /* a new value, not synced into the transform yet */
    (void)amx_skeleton_instance_bone(inst, HIPS); /* another bone read */
    CHECK_RESULT(amx_transform_set_rot_quat(chest, user), AMX_OK);
    amx_quat got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
    pos = amx_transform_pos(amx_skeleton_instance_bone(inst, CHEST));
    scale = amx_transform_scale(amx_skeleton_instance_bone(inst, CHEST));
    user_local = h_local(pos, user, scale, amx_vec3_make(0, 0, 0));
    CHECK_MSG(memcmp(&got, &user, sizeof got) == 0, "user's write after the eval lost: (%g %g %g %g)", (double)got.x,
              (double)got.y, (double)got.z, (double)got.w);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_MAT(&amx_skeleton_instance_local_matrices(inst)[CHEST], user_local, 1e-5);
    got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
    CHECK(memcmp(&got, &user, sizeof got) == 0);

    /* 2. Before the eval, with a new mixer value: the mixer's wins. */
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.3f), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_quat(chest, user), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_quat want = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
    pos = amx_transform_pos(amx_skeleton_instance_bone(inst, CHEST));
    scale = amx_transform_scale(amx_skeleton_instance_bone(inst, CHEST));
    CHECK(memcmp(&want, &user, sizeof want) != 0);
    amx_skeleton_instance_compute(inst, NULL);
    mixed_local = h_local(pos, want, scale, amx_vec3_make(0, 0, 0));
    CHECK_MAT(&amx_skeleton_instance_local_matrices(inst)[CHEST], mixed_local, 1e-5);

    /* 3. Before the eval, the mixer's value unchanged since the last frame: still the mixer's. */
    CHECK_RESULT(amx_transform_set_rot_quat(chest, user), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
    CHECK_MSG(memcmp(&got, &want, sizeof got) == 0, "a write before the eval survived it (unchanged mixer value)");
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_MAT(&amx_skeleton_instance_local_matrices(inst)[CHEST], mixed_local, 1e-5);
    /* 3b. The same without reading through amx_skeleton_instance_bone before the compute. */
    CHECK_RESULT(amx_transform_set_rot_quat(chest, user), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_MAT(&amx_skeleton_instance_local_matrices(inst)[CHEST], mixed_local, 1e-5);
    got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
    CHECK(memcmp(&got, &want, sizeof got) == 0);
    /* 4. Written and computed (the pose holds the user's value), then an eval
     * whose mixer value is unchanged: the mixer's value again, as every eval
     * writes its channels. */
    user_local = h_local(pos, user, scale, amx_vec3_make(0, 0, 0)); /* pos and scale of case 2 */
    for (int round = 0; round < 2; round++) {
        CHECK_RESULT(amx_transform_set_rot_quat(chest, user), AMX_OK);
        amx_skeleton_instance_compute(inst, NULL);
        CHECK_MAT(&amx_skeleton_instance_local_matrices(inst)[CHEST], user_local, 1e-5);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, NULL);
        CHECK_MSG(h_max_diff(&amx_skeleton_instance_local_matrices(inst)[CHEST], mixed_local) < 1e-5,
                  "%s, round %d: the user's gathered value survived an eval", wave ? "wave" : "walk", round);
        got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, CHEST));
        CHECK(memcmp(&got, &want, sizeof got) == 0);
    }
    amx_mixer_free(m);
    amx_skeleton_instance_free(inst);
    rich_free(&r);
}

TEST(bone_path_later_write_wins)
{
    later_write_wins(false);
    later_write_wins(true);
}

/* A frame whose inputs change no bone value rebuilds no matrix (reads through
 * amx_skeleton_instance_bone in between included). */
TEST(bone_path_unchanged_frame_rebuilds_nothing)
{
    rich r;
    rich_init(&r, "", NULL);
    amx_mixer *m = NULL;
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, AMX_MIXER_FILL_REST};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 0, r.walk), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 1, r.wave), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 2, r.delta), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_additive(m, 2, true), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(m, 0, 0.5f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(m, 1, 0.3f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.4f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 1, 0.7f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK(amx_skeleton_instance_rebuilt_count(inst) > 0);
    for (int frame = 0; frame < 3; frame++) {
        if (frame == 1)
            for (uint32_t i = 0; i < HUMANOID_BONES; i++)
                (void)amx_skeleton_instance_bone(inst, i); /* syncs the transforms */
        if (frame == 2) /* the same time set again, a channel weight set to its value */
            CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.4f), AMX_OK);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, NULL);
        CHECK_MSG(amx_skeleton_instance_rebuilt_count(inst) == 0, "frame %d: %u matrices rebuilt", frame,
                  amx_skeleton_instance_rebuilt_count(inst));
    }
    /* One slot's time moves: only the bones it animates (wave: rotations, hips) change. */
    CHECK_RESULT(amx_mixer_set_slot_time(m, 1, 0.71f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK(amx_skeleton_instance_rebuilt_count(inst) > 0);
    amx_mixer_free(m);
    amx_skeleton_instance_free(inst);
    rich_free(&r);
}

/* Two instances with different prefixes on one mixer: each gets its own bones. */
TEST(bone_path_two_instances_with_prefixes)
{
    rich r;
    rich_init(&r, "A:", "B:");
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *m = NULL;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
    generic_rig ga, gb;
    generic_init(&ga, &r, "A:", &md);
    generic_init(&gb, &r, "B:", &md);
    amx_skeleton_instance *a = NULL, *b = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &a), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &b), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(a, m, "A:"), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(b, m, "B:"), AMX_OK);
    CHECK(amx_skeleton_instance_channel(a, HEAD, AMX_TRANSFORM_ROTQUAT) !=
          amx_skeleton_instance_channel(b, HEAD, AMX_TRANSFORM_ROTQUAT));
    for (int frame = 0; frame < 5; frame++) {
        float t = 0.13f + 0.2f * (float)frame;
        both_slot(m, ga.mixer, 0, r.walk, t, 0.7f, false);
        both_slot(m, ga.mixer, 1, r.wave, 1.0f - t, 0.4f, false);
        both_slot(gb.mixer, gb.mixer, 0, r.walk, t, 0.7f, false);
        both_slot(gb.mixer, gb.mixer, 1, r.wave, 1.0f - t, 0.4f, false);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_mixer_eval(ga.mixer, AMX_EVAL_ALL);
        amx_mixer_eval(gb.mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(a, NULL);
        amx_skeleton_instance_compute(b, NULL);
        check_against_generic(a, &ga, "instance A:");
        check_against_generic(b, &gb, "instance B:");
    }
    /* The two prefixes' keys differ: so do the instances. */
    amx_quat qa = amx_transform_rot_quat(amx_skeleton_instance_bone(a, HEAD));
    amx_quat qb = amx_transform_rot_quat(amx_skeleton_instance_bone(b, HEAD));
    CHECK(fabs((double)qa.x - (double)qb.x) + fabs((double)qa.y - (double)qb.y) > 1e-3);
    amx_mixer_free(m);
    amx_mixer_free(ga.mixer);
    amx_mixer_free(gb.mixer);
    amx_skeleton_instance_free(a);
    amx_skeleton_instance_free(b);
    rich_free(&r);
}

/* Re-registering (same mixer, other prefix, back), amx_mixer_set_animation_set and
 * amx_mixer_reset_channels after registering: no crash, no leak, the documented
 * behaviour (the set / reset removes every channel: bones keep their values;
 * registering again binds again and the values follow the mixer). */
TEST(bone_path_rebinding)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    rich r;
    rich_init(&r, "", NULL);
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *m = NULL;
    CHECK_RESULT(amx_mixer_create(&md, &ta.allocator, &m), AMX_OK);
    generic_rig g;
    generic_init(&g, &r, "", &md);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    both_slot(m, g.mixer, 0, r.walk, 0.3f, 0.8f, false);
    both_slot(m, g.mixer, 1, r.wave, 0.6f, 0.5f, false);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    long live = ta.live_blocks;
    for (int round = 0; round < 3; round++) {
        CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK); /* the same again */
        CHECK_EQ_INT(ta.live_blocks, live);
        CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.3f + 0.1f * (float)round), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(g.mixer, 0, 0.3f + 0.1f * (float)round), AMX_OK);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, NULL);
        check_against_generic(inst, &g, "re-registered");
    }
    /* Another prefix: nothing matches, the bones are not channels any more. */
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, "Nobody:"), AMX_OK);
    CHECK_EQ_INT(amx_skeleton_instance_channel(inst, HEAD, AMX_TRANSFORM_ROTQUAT), -1);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    check_against_generic(inst, &g, "registered again");

    /* The set again: every channel and binding goes, slots empty; values stay. */
    amx_value kept = amx_skeleton_instance_bone(inst, HEAD)->values[AMX_TRANSFORM_ROTQUAT];
    CHECK_RESULT(amx_mixer_set_animation_set(m, r.set), AMX_OK);
    CHECK(!amx_mixer_has_channel(m, (uint32_t)amx_skeleton_instance_channel(inst, HEAD, AMX_TRANSFORM_ROTQUAT)));
    CHECK_RESULT(amx_mixer_set_slot_animation(m, 0, r.walk), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.9f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK(amx_value_equal(&amx_skeleton_instance_bone(inst, HEAD)->values[AMX_TRANSFORM_ROTQUAT], &kept));
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    both_slot(m, g.mixer, 0, r.walk, 0.9f, 0.8f, false);
    both_slot(m, g.mixer, 1, r.wave, 0.6f, 0.5f, false);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    check_against_generic(inst, &g, "after set_animation_set + register");

    /* reset_channels: the same. */
    kept = amx_skeleton_instance_bone(inst, HEAD)->values[AMX_TRANSFORM_ROTQUAT];
    amx_mixer_reset_channels(m);
    CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.1f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK(amx_value_equal(&amx_skeleton_instance_bone(inst, HEAD)->values[AMX_TRANSFORM_ROTQUAT], &kept));
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(g.mixer, 0, 0.1f), AMX_OK);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(inst, NULL);
    check_against_generic(inst, &g, "after reset_channels + register");
    /* No set at all, then the set back. */
    CHECK_RESULT(amx_mixer_set_animation_set(m, NULL), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_ERR_NO_ANIMATION_SET);
    amx_mixer_eval(m, AMX_EVAL_ALL);
    CHECK_RESULT(amx_mixer_set_animation_set(m, r.set), AMX_OK);
    amx_mixer_free(m);
    CHECK_EQ_INT(ta.live_blocks, 0);
    amx_mixer_free(g.mixer);
    amx_skeleton_instance_free(inst);
    rich_free(&r);
}

/* A bone in Euler rotation mode: the mixer writes its rotquat value (as the
 * generic path does), its matrices use its Euler angles (the transform's mode). */
TEST(bone_path_euler_mode_bone)
{
    rich r;
    rich_init(&r, "", NULL);
    amx_mixer_desc md = {r.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *m = NULL;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
    generic_rig g;
    generic_init(&g, &r, "", &md);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
    amx_vec3 angles = amx_vec3_make(0.0f, 0.0f, 0.5f);
    amx_transform *t = amx_skeleton_instance_bone(inst, NECK);
    CHECK_RESULT(amx_transform_set_mode(t, AMX_ROTATION_MODE_EULER, AMX_EULER_ORDER_XYZ), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_euler(t, angles), AMX_OK);
    for (int frame = 0; frame < 3; frame++) {
        both_slot(m, g.mixer, 0, r.walk, 0.2f + 0.3f * (float)frame, 1.0f, false);
        amx_mixer_eval(m, AMX_EVAL_ALL);
        amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, NULL);
        check_against_generic(inst, &g, "euler bone");
        const amx_value *v = amx_skeleton_instance_bone(inst, NECK)->values;
        hmat want = h_local(v[AMX_TRANSFORM_POS].as.v3, amx_quat_from_euler(angles, AMX_EULER_ORDER_XYZ),
                            v[AMX_TRANSFORM_SCALE].as.v3, amx_vec3_make(0, 0, 0));
        amx_mat34 got = local_of(inst, NECK);
        CHECK_MSG(h_max_diff(&got, want) < 1e-5, "frame %d: Euler bone's local matrix off by %g (rotquat used?)", frame,
                  h_max_diff(&got, want));
        /* its own matrix (the transform's) agrees */
        CHECK(h_max_diff(amx_transform_local_matrix(amx_skeleton_instance_bone(inst, NECK)), want) < 1e-5);
    }
    amx_mixer_free(m);
    amx_mixer_free(g.mixer);
    amx_skeleton_instance_free(inst);
    rich_free(&r);
}

/* Per-bone weights that differ between a bone's pos and rotquat: the generic
 * fallback, still mixer.h's values (the generic rig has the same weights). */
TEST(bone_path_weights_differ_per_kind)
{
    rich r;
    rich_init(&r, "", NULL);
    for (int mode = 0; mode < 2; mode++) {
        amx_mixer_desc md = {r.set, mode ? AMX_QUAT_BLEND_CHAINED_SLERP : AMX_QUAT_BLEND_WEIGHTED_SUM,
                             mode ? AMX_MIXER_FILL_REST : 0u};
        amx_mixer *m = NULL;
        CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
        generic_rig g;
        generic_init(&g, &r, "", &md);
        amx_skeleton_instance *inst = NULL;
        CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
        CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
        both_slot(m, g.mixer, 0, r.walk, 0.35f, 0.6f, false);
        both_slot(m, g.mixer, 3, r.wave, 0.8f, 0.3f, false);
        for (int frame = 0; frame < 4; frame++) {
            /* frame 0: uniform per bone (the bone path); 1, 2: pos and rotquat differ (the fallback); 3: uniform again */
            for (uint32_t i = 0; i < HUMANOID_BONES; i++)
                for (int k = 0; k < 3; k++) {
                    float w = frame == 1 || frame == 2 ? (k == 0 ? 0.25f : 0.9f) : 0.5f + 0.03f * (float)i;
                    int32_t id = amx_skeleton_instance_channel(inst, i, bone_kinds[k]);
                    if (id >= 0)
                        CHECK_RESULT(amx_mixer_set_channel_weight(m, 3, (uint32_t)id, w), AMX_OK);
                    if (g.present[i][k])
                        CHECK_RESULT(amx_mixer_set_channel_weight(g.mixer, 3, g.ids[i][k], w), AMX_OK);
                }
            CHECK_RESULT(amx_mixer_set_slot_time(m, 0, 0.35f + 0.1f * (float)frame), AMX_OK);
            CHECK_RESULT(amx_mixer_set_slot_time(g.mixer, 0, 0.35f + 0.1f * (float)frame), AMX_OK);
            amx_mixer_eval(m, AMX_EVAL_ALL);
            amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
            amx_skeleton_instance_compute(inst, NULL);
            char what[64];
            snprintf(what, sizeof what, "mode %d frame %d", mode, frame);
            check_against_generic(inst, &g, what);
            /* the matrices follow the values */
            hmat expected[HUMANOID_BONES];
            hand_models(inst, expected);
            for (uint32_t i = 0; i < HUMANOID_BONES; i++)
                CHECK_MAT(&amx_skeleton_instance_model_matrices(inst)[i], expected[i], 1e-5);
        }
        amx_mixer_free(m);
        amx_mixer_free(g.mixer);
        amx_skeleton_instance_free(inst);
    }
    rich_free(&r);
}

/* An additive slot on the bone path against the generic path (plain values of
 * the same names on a mixer with no skeleton). */
TEST(bone_path_additive_matches_generic)
{
    rich r;
    rich_init(&r, "", NULL);
    for (int mode = 0; mode < 3; mode++) {
        amx_mixer_desc md = {r.set, mode == 1 ? AMX_QUAT_BLEND_CHAINED_SLERP : AMX_QUAT_BLEND_WEIGHTED_SUM,
                             mode == 2 ? AMX_MIXER_FILL_REST : 0u};
        amx_mixer *m = NULL;
        CHECK_RESULT(amx_mixer_create(&md, NULL, &m), AMX_OK);
        generic_rig g;
        generic_init(&g, &r, "", &md);
        amx_skeleton_instance *inst = NULL;
        CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
        CHECK_RESULT(amx_skeleton_instance_register(inst, m, ""), AMX_OK);
        double worst = 0.0;
        for (int frame = 0; frame < 6; frame++) {
            float t = 0.1f + 0.17f * (float)frame;
            both_slot(m, g.mixer, 0, r.walk, t, mode == 2 ? 0.4f : 0.7f, false);
            both_slot(m, g.mixer, 1, r.wave, 1.0f - t, 0.3f, false);
            both_slot(m, g.mixer, 2, r.delta, t * 0.5f, frame == 5 ? 1.5f : 0.8f, true); /* 1.5: extrapolates */
            if (frame >= 3) /* per-bone weights on the additive slot, uniform per bone */
                for (uint32_t i = 0; i < HUMANOID_BONES; i++)
                    for (int k = 0; k < 3; k++) {
                        float w = i % 2 ? 0.0f : 0.6f;
                        int32_t id = amx_skeleton_instance_channel(inst, i, bone_kinds[k]);
                        if (id >= 0)
                            CHECK_RESULT(amx_mixer_set_channel_weight(m, 2, (uint32_t)id, w), AMX_OK);
                        if (g.present[i][k])
                            CHECK_RESULT(amx_mixer_set_channel_weight(g.mixer, 2, g.ids[i][k], w), AMX_OK);
                    }
            if (frame == 4) { /* only the additive slot: it starts from the rest values */
                CHECK_RESULT(amx_mixer_empty_slot(m, 0), AMX_OK);
                CHECK_RESULT(amx_mixer_empty_slot(g.mixer, 0), AMX_OK);
                CHECK_RESULT(amx_mixer_empty_slot(m, 1), AMX_OK);
                CHECK_RESULT(amx_mixer_empty_slot(g.mixer, 1), AMX_OK);
            }
            amx_mixer_eval(m, AMX_EVAL_ALL);
            amx_mixer_eval(g.mixer, AMX_EVAL_ALL);
            amx_skeleton_instance_compute(inst, NULL);
            char what[64];
            snprintf(what, sizeof what, "additive, mode %d frame %d", mode, frame);
            double e = check_against_generic(inst, &g, what);
            worst = e > worst ? e : worst;
        }
        printf("  additive on the bone path vs generic, mode %d: worst %.3g\n", mode, worst);
        amx_mixer_free(m);
        amx_mixer_free(g.mixer);
        amx_skeleton_instance_free(inst);
    }
    rich_free(&r);
}

/* Bones "A" and "A.q": the set's sorted channel ids interleave them (A.pos,
 * A.q.pos, A.q.rotquat, A.rotquat), so a bone's channels are not adjacent:
 * the bone path's write list takes more entries than bones (a BVH the fuzzer
 * made: fuzz/corpus/bvh/regress-split-bone-channels.bvh). Values exact. */
TEST(bone_path_interleaved_channel_names)
{
    amx_bone_desc b[2];
    memset(b, 0, sizeof b);
    b[0].name = "A", b[0].parent = -1;
    b[1].name = "A.q", b[1].parent = 0, b[1].pos = amx_vec3_make(0, 1, 0);
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(b, 2, NULL, &s, NULL), AMX_OK);
    static const float times[2] = {0.0f, 1.0f};
    const char *names[4] = {"A.pos", "A.rotquat", "A.q.pos", "A.q.rotquat"};
    amx_vec3 pos[2][2] = {{{0, 0, 0}, {1, 2, 3}}, {{0, 1, 0}, {0, 2, 0}}};
    amx_quat rot[2][2] = {{axis_angle(1, 0, 0, 0), axis_angle(1, 0, 0, 30)},
                          {axis_angle(0, 1, 0, 10), axis_angle(0, 1, 0, 50)}};
    amx_track *tracks[4];
    for (int k = 0; k < 4; k++) {
        amx_track_desc d;
        memset(&d, 0, sizeof d);
        d.kind = AMX_TRACK_KIND_LINEAR;
        d.key_count = 2;
        d.times = times;
        if (k % 2 == 0)
            d.type = AMX_TYPE_VEC3, d.values.v3 = pos[k / 2];
        else
            d.type = AMX_TYPE_QUAT, d.values.q = rot[k / 2];
        CHECK_RESULT(amx_track_create(&d, NULL, &tracks[k], NULL), AMX_OK);
    }
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = "both";
    ad.track_names = names;
    ad.tracks = tracks;
    ad.track_count = 4;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation_set *set = NULL;
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_mixer_desc md = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_OK);
    for (int f = 0; f <= 4; f++) {
        float t = 0.25f * (float)f;
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, t), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        for (uint32_t bone = 0; bone < 2; bone++) {
            const amx_value *v = amx_skeleton_instance_bone(inst, bone)->values;
            amx_value want_pos, want_rot;
            CHECK_RESULT(amx_track_eval(tracks[2 * bone], t, NULL, &want_pos), AMX_OK);
            CHECK_RESULT(amx_track_eval(tracks[2 * bone + 1], t, NULL, &want_rot), AMX_OK);
            CHECK(amx_value_equal(&v[AMX_TRANSFORM_POS], &want_pos)); /* LINEAR vectors: exact */
            CHECK(amx_test_within_mixer_bound(&v[AMX_TRANSFORM_ROTQUAT], &want_rot, NULL));
        }
    }
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_skeleton_free(s);
}

TEST_MAIN(TEST_ENTRY(register_channels), TEST_ENTRY(upper_body_shoots_lower_body_runs), TEST_ENTRY(lod_disables_bones),
          TEST_ENTRY(lod_before_register), TEST_ENTRY(lod_blend_formula), TEST_ENTRY(lod_disabled_root),
          TEST_ENTRY(lod_sweep_has_no_pop), TEST_ENTRY(frames_do_not_allocate),
          TEST_ENTRY(bone_path_lod_disabled_bones_keep_values), TEST_ENTRY(bone_path_later_write_wins),
          TEST_ENTRY(bone_path_unchanged_frame_rebuilds_nothing), TEST_ENTRY(bone_path_two_instances_with_prefixes),
          TEST_ENTRY(bone_path_rebinding), TEST_ENTRY(bone_path_euler_mode_bone),
          TEST_ENTRY(bone_path_weights_differ_per_kind), TEST_ENTRY(bone_path_additive_matches_generic),
          TEST_ENTRY(bone_path_interleaved_channel_names))
