/* Skeleton assets (validation, lookups, LOD clamping, inverse binds), instance
 * matrices against hand formulas, incremental rebuilds, and weight templates
 * built from the hierarchy. Mixer, LOD and allocation-free frames are in
 * test_skeleton_mixer.c. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_skeleton_common.h"

static amx_skeleton *make_skeleton(const amx_bone_desc *bones, uint32_t count)
{
    amx_skeleton *s = NULL;
    amx_error err;
    amx_result r = amx_skeleton_create(bones, count, NULL, &s, &err);
    CHECK_MSG(r == AMX_OK, "skeleton_create: %s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    return s;
}

static amx_skeleton *make_humanoid(void)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    return make_skeleton(b, HUMANOID_BONES);
}

/* ---- validation ---- */

static int sentinel_object;
#define SENTINEL ((amx_skeleton *)(void *)&sentinel_object)

/* Creates with a counting allocator; checks the code, that *out is untouched,
 * nothing leaked, and (when given) the message. */
static void expect_create_error(const amx_bone_desc *b, uint32_t count, amx_result code, const char *message)
{
    amx_test_allocator a;
    amx_test_allocator_init(&a, 0);
    amx_skeleton *out = SENTINEL;
    amx_error err;
    memset(&err, 0, sizeof err);
    CHECK_RESULT(amx_skeleton_create(b, count, &a.allocator, &out, &err), code);
    CHECK(out == SENTINEL);
    CHECK_EQ_INT(err.code, code);
    CHECK(err.message[0] != '\0');
    CHECK_EQ_INT(a.live_blocks, 0);
    if (message)
        CHECK_MSG(strcmp(err.message, message) == 0, "message '%s', expected '%s'", err.message, message);
}

TEST(validation_parents)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    b[LHAND].parent = LUPLEG; /* 9: after LeftHand */
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_PARENT_ORDER, "bone 6 'LeftHand': parent 9 does not precede it");
    humanoid(b);
    b[NECK].parent = NECK;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_CYCLE, "bone 3 'Neck': is its own parent");
    humanoid(b);
    b[CHEST].parent = -2;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_PARENT_ORDER, "bone 2 'Chest': parent -2 does not precede it");
    humanoid(b);
    b[HIPS].parent = 0; /* the first bone its own parent */
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_CYCLE, NULL);
}

TEST(validation_names)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    b[LLEG].name = "Spine";
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_DUPLICATE_NAME, "bone 10 'Spine': name already used by bone 1");
    humanoid(b);
    b[HEAD].name = "";
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_INVALID_ARGUMENT, "bone 4: empty name");
    humanoid(b);
    b[HEAD].name = NULL;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_INVALID_ARGUMENT, "bone 4: missing name");
}

TEST(validation_numbers)
{
    amx_bone_desc b[HUMANOID_BONES];
    float nan = nanf(""), inf = INFINITY;
    humanoid(b);
    b[CHEST].pos.y = nan;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 2 'Chest': non-finite pos");
    humanoid(b);
    b[CHEST].rot.w = nan;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 2 'Chest': non-finite rot");
    humanoid(b);
    b[HEAD].scale.z = inf;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 4 'Head': non-finite scale");
    humanoid(b);
    b[HEAD].pivot.x = -inf;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 4 'Head': non-finite pivot");
    humanoid(b);
    amx_mat34 ib = amx_mat34_identity();
    ib.m[10] = nan;
    b[RLEG].inverse_bind = &ib;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 12 'RightLeg': non-finite inverse_bind");
    humanoid(b);
    b[LARM].lod_distance = nan;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, "bone 5 'LeftArm': non-finite lod_distance");
    humanoid(b);
    b[LARM].lod_distance = inf;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_NON_FINITE, NULL);
    humanoid(b);
    b[LARM].lod_distance = -1.0f;
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_VALUE_RANGE, "bone 5 'LeftArm': negative LOD distance -1");
    /* A singular rest matrix needs an explicit inverse bind. */
    humanoid(b);
    b[SPINE].scale = amx_vec3_make(1.0f, 0.0f, 1.0f);
    expect_create_error(b, HUMANOID_BONES, AMX_ERR_VALUE_RANGE,
                        "bone 1 'Spine': singular rest matrix (no inverse bind)");
    amx_mat34 given = amx_mat34_identity();
    for (int i = SPINE; i < LUPLEG; i++) /* the Spine subtree is singular too */
        b[i].inverse_bind = &given;
    amx_skeleton *s = make_skeleton(b, HUMANOID_BONES);
    amx_skeleton_free(s);
}

TEST(validation_arguments)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    amx_skeleton *out = SENTINEL;
    amx_error err;
    CHECK_RESULT(amx_skeleton_create(b, 0, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_skeleton_create(NULL, 3, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, NULL, NULL, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_skeleton_create(b, AMX_SKELETON_MAX_BONES + 1u, NULL, &out, &err), AMX_ERR_LIMIT);
    amx_test_allocator a;
    amx_test_allocator_init(&a, 0);
    amx_allocator half = a.allocator;
    half.free = NULL; /* alloc without free */
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, &half, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == SENTINEL);
    CHECK_RESULT(amx_skeleton_create(b, HUMANOID_BONES, NULL, &out, NULL), AMX_OK); /* err may be NULL */
    amx_skeleton_free(out);
    amx_skeleton_free(NULL);
}

TEST(skeleton_allocation_failures)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    for (long n = 1;; n++) {
        amx_test_allocator a;
        amx_test_allocator_init(&a, n);
        amx_skeleton *s = SENTINEL;
        amx_result r = amx_skeleton_create(b, HUMANOID_BONES, &a.allocator, &s, NULL);
        if (r == AMX_OK) {
            CHECK_EQ_INT(a.live_blocks, 1); /* one allocation for the whole skeleton */
            amx_skeleton_free(s);
            CHECK_EQ_INT(a.live_blocks, 0);
            CHECK_EQ_INT(a.live_bytes, 0);
            break;
        }
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(s == SENTINEL);
        CHECK_EQ_INT(a.live_blocks, 0);
        if (n > 10) {
            CHECK_MSG(false, "never succeeded");
            break;
        }
    }
}

TEST(instance_allocation_failures)
{
    amx_skeleton *s = make_humanoid();
    for (long n = 1;; n++) {
        amx_test_allocator a;
        amx_test_allocator_init(&a, n);
        amx_skeleton_instance *inst = (amx_skeleton_instance *)(void *)&sentinel_object;
        amx_result r = amx_skeleton_instance_create(s, NULL, &a.allocator, &inst);
        if (r == AMX_OK) {
            CHECK_EQ_INT(a.live_blocks, 1);
            amx_skeleton_instance_free(inst);
            CHECK_EQ_INT(a.live_blocks, 0);
            break;
        }
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(inst == (amx_skeleton_instance *)(void *)&sentinel_object);
        CHECK_EQ_INT(a.live_blocks, 0);
        if (n > 10) {
            CHECK_MSG(false, "never succeeded");
            break;
        }
    }
    amx_skeleton_instance *inst = NULL;
    amx_skeleton_instance_desc desc = {nanf(""), 0u};
    CHECK_RESULT(amx_skeleton_instance_create(s, &desc, NULL, &inst), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_skeleton_instance_create(NULL, NULL, NULL, &inst), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(inst == NULL);
    amx_skeleton_instance_free(NULL);
    amx_skeleton_free(s);
}

/* ---- asset queries ---- */

TEST(lookups)
{
    amx_skeleton *s = make_humanoid();
    CHECK_EQ_INT(amx_skeleton_bone_count(s), HUMANOID_BONES);
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        uint32_t found = 999;
        CHECK(strcmp(amx_skeleton_bone_name(s, i), humanoid_names[i]) == 0);
        CHECK_RESULT(amx_skeleton_find_bone(s, humanoid_names[i], &found), AMX_OK);
        CHECK_EQ_INT(found, i);
    }
    uint32_t found = 77;
    CHECK_RESULT(amx_skeleton_find_bone(s, "Tail", &found), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_skeleton_find_bone(s, "", &found), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(found, 77);
    CHECK(amx_skeleton_bone_name(s, HUMANOID_BONES) == NULL);
    CHECK_EQ_INT(amx_skeleton_bone_parent(s, HIPS), -1);
    CHECK_EQ_INT(amx_skeleton_bone_parent(s, LHAND), LARM);
    CHECK_EQ_INT(amx_skeleton_bone_parent(s, RLEG), RUPLEG);

    CHECK(amx_skeleton_is_descendant(s, LHAND, SPINE));
    CHECK(amx_skeleton_is_descendant(s, SPINE, SPINE));
    CHECK(amx_skeleton_is_descendant(s, RLEG, HIPS));
    CHECK(!amx_skeleton_is_descendant(s, LLEG, SPINE));
    CHECK(!amx_skeleton_is_descendant(s, SPINE, LHAND));
    CHECK(!amx_skeleton_is_descendant(s, RHAND, LARM));
    CHECK(!amx_skeleton_is_descendant(s, HUMANOID_BONES, HIPS));
    amx_skeleton_free(s);
}

TEST(stored_bones_and_default_tracks)
{
    amx_bone_desc b[3];
    memset(b, 0, sizeof b);
    amx_mat34 given = amx_mat34_translation(amx_vec3_make(1.0f, 2.0f, 3.0f));
    b[0].name = "Root";
    b[0].parent = -1;
    b[0].pos = amx_vec3_make(1.0f, 2.0f, 3.0f);
    b[0].rot = amx_quat_make(0.0f, 0.0f, 2.0f, 0.0f); /* not unit: stored normalised */
    b[1].name = "Mid";
    b[1].parent = 0;
    b[1].scale = amx_vec3_make(2.0f, 1.0f, 0.5f);
    b[1].pivot = amx_vec3_make(0.1f, 0.2f, 0.3f);
    b[1].no_inherit_scale = true;
    b[1].inverse_bind = &given;
    b[2].name = "Tip";
    b[2].parent = 1;
    amx_skeleton *s = make_skeleton(b, 3);

    amx_bone_desc got;
    amx_skeleton_bone(s, 0, &got);
    CHECK(strcmp(got.name, "Root") == 0 && got.name != b[0].name); /* copied */
    CHECK_EQ_INT(got.parent, -1);
    CHECK(got.rot.x == 0.0f && got.rot.y == 0.0f && got.rot.z == 1.0f && got.rot.w == 0.0f);
    CHECK(got.scale.x == 1.0f && got.scale.y == 1.0f && got.scale.z == 1.0f); /* all zero = 1 */
    CHECK(got.inverse_bind != NULL);
    amx_skeleton_bone(s, 1, &got);
    CHECK(got.no_inherit_scale);
    CHECK(got.scale.x == 2.0f && got.scale.y == 1.0f && got.scale.z == 0.5f);
    CHECK(got.inverse_bind != &given && mat_equal(got.inverse_bind, &given));

    /* Default tracks hold the rest values. */
    amx_value v;
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 0, AMX_TRANSFORM_POS), 3.0f, NULL, &v), AMX_OK);
    CHECK(v.type == AMX_TYPE_VEC3 && v.as.v3.x == 1.0f && v.as.v3.y == 2.0f && v.as.v3.z == 3.0f);
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 0, AMX_TRANSFORM_ROTQUAT), 0.0f, NULL, &v), AMX_OK);
    CHECK(v.type == AMX_TYPE_QUAT && v.as.q.z == 1.0f && v.as.q.w == 0.0f);
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 1, AMX_TRANSFORM_SCALE), 0.0f, NULL, &v), AMX_OK);
    CHECK(v.as.v3.x == 2.0f && v.as.v3.y == 1.0f && v.as.v3.z == 0.5f);
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 1, AMX_TRANSFORM_PIVOT), 0.0f, NULL, &v), AMX_OK);
    CHECK(v.as.v3.x == 0.1f && v.as.v3.y == 0.2f && v.as.v3.z == 0.3f);
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 2, AMX_TRANSFORM_ROTEULER), 0.0f, NULL, &v), AMX_OK);
    CHECK(v.as.v3.x == 0.0f && v.as.v3.y == 0.0f && v.as.v3.z == 0.0f);
    CHECK_RESULT(amx_track_eval(amx_skeleton_default_track(s, 2, AMX_TRANSFORM_SCALE), 0.0f, NULL, &v), AMX_OK);
    CHECK(v.as.v3.x == 1.0f && v.as.v3.y == 1.0f && v.as.v3.z == 1.0f);
    for (int k = 0; k < AMX_TRANSFORM_VALUE_COUNT; k++)
        CHECK(amx_track_get_kind(amx_skeleton_default_track(s, 2, (amx_transform_value)k)) == AMX_TRACK_KIND_DEFAULT);
    CHECK(amx_skeleton_default_track(s, 3, AMX_TRANSFORM_POS) == NULL);
    CHECK(amx_skeleton_default_track(s, 0, AMX_TRANSFORM_VALUE_COUNT) == NULL);
    amx_track_free((amx_track *)(uintptr_t)amx_skeleton_default_track(s, 0, AMX_TRANSFORM_POS)); /* no-op */

    /* Inverse bind default: inverse of the rest model, here of L_root then L_root * C_tip. */
    hmat root = h_local(b[0].pos, amx_quat_make(0, 0, 1, 0), amx_vec3_make(1, 1, 1), amx_vec3_make(0, 0, 0));
    amx_skeleton_bone(s, 0, &got);
    CHECK_MAT(got.inverse_bind, h_inverse(root), 1e-6);
    amx_skeleton_free(s);
}

TEST(lod_distances_clamped)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    b[LARM].lod_distance = 15.0f;  /* LeftHand 0 -> 15 */
    b[RARM].lod_distance = 12.0f;
    b[RHAND].lod_distance = 30.0f; /* -> min(30, 12) */
    b[HEAD].lod_distance = 20.0f;  /* Neck 0: stays 20 */
    b[RUPLEG].lod_distance = 9.0f;
    b[RLEG].lod_distance = 3.0f;   /* smaller than its parent's: stays */
    amx_skeleton *s = make_skeleton(b, HUMANOID_BONES);
    const float expected[HUMANOID_BONES] = {0, 0, 0, 0, 20, 15, 15, 12, 12, 0, 0, 9, 3};
    for (uint32_t i = 0; i < HUMANOID_BONES; i++) {
        amx_bone_desc got;
        amx_skeleton_bone(s, i, &got);
        CHECK_MSG(got.lod_distance == expected[i], "bone %u: %g, expected %g", (unsigned)i,
                  (double)got.lod_distance, (double)expected[i]);
    }
    amx_skeleton_free(s);
}

/* ---- matrices ---- */

/* Root -> Mid -> Tip with rotations, a pivot and scales. */
static void chain(amx_bone_desc b[3])
{
    memset(b, 0, sizeof(amx_bone_desc) * 3);
    b[0].name = "Root";
    b[0].parent = -1;
    b[0].pos = amx_vec3_make(1.0f, 2.0f, 3.0f);
    b[0].rot = axis_angle(0, 0, 1, 90);
    b[1].name = "Mid";
    b[1].parent = 0;
    b[1].pos = amx_vec3_make(0.0f, 2.0f, 0.0f);
    b[1].rot = axis_angle(1, 0, 0, 90);
    b[1].scale = amx_vec3_make(1.0f, 2.0f, 1.0f);
    b[1].pivot = amx_vec3_make(0.5f, 0.0f, 0.0f);
    b[2].name = "Tip";
    b[2].parent = 1;
    b[2].pos = amx_vec3_make(0.0f, 0.0f, 1.5f);
    b[2].rot = axis_angle(0, 1, 0, 30);
    b[2].scale = amx_vec3_make(2.0f, 2.0f, 2.0f);
}

static hmat desc_local(const amx_bone_desc *b)
{
    amx_vec3 scale = b->scale;
    if (scale.x == 0.0f && scale.y == 0.0f && scale.z == 0.0f)
        scale = amx_vec3_make(1, 1, 1);
    amx_quat rot = b->rot;
    if (rot.x == 0.0f && rot.y == 0.0f && rot.z == 0.0f && rot.w == 0.0f)
        rot = amx_quat_identity();
    return h_local(b->pos, rot, scale, b->pivot);
}

TEST(chain_matrices)
{
    amx_bone_desc b[3];
    chain(b);
    amx_skeleton *s = make_skeleton(b, 3);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    hmat rest[3];
    rest[0] = desc_local(&b[0]);
    rest[1] = h_mul(rest[0], desc_local(&b[1]));
    rest[2] = h_mul(rest[1], desc_local(&b[2]));

    /* Pose: Mid rotated 45 deg about X instead of 90, Tip moved. */
    amx_quat mid_rot = axis_angle(1, 0, 0, 45);
    amx_vec3 tip_pos = amx_vec3_make(0.0f, 0.5f, 2.0f);
    CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, 1), mid_rot), AMX_OK);
    CHECK_RESULT(amx_transform_set_pos(amx_skeleton_instance_bone(inst, 2), tip_pos), AMX_OK);
    amx_mat34 root_world = amx_mat34_from_trs(amx_vec3_make(10.0f, 0.0f, -1.0f), axis_angle(0, 0, 1, 30),
                                              amx_vec3_make(1.0f, 1.0f, 1.0f));
    amx_skeleton_instance_compute(inst, &root_world);

    hmat local[3] = {desc_local(&b[0]), h_local(b[1].pos, mid_rot, b[1].scale, b[1].pivot),
                     h_local(tip_pos, b[2].rot, b[2].scale, b[2].pivot)};
    hmat model[3];
    model[0] = local[0];
    model[1] = h_mul(model[0], local[1]);
    model[2] = h_mul(model[1], local[2]);
    hmat rw = h_mul(h_translation(10, 0, -1), h_rotation(axis_angle(0, 0, 1, 30)));
    const amx_mat34 *L = amx_skeleton_instance_local_matrices(inst);
    const amx_mat34 *M = amx_skeleton_instance_model_matrices(inst);
    const amx_mat34 *W = amx_skeleton_instance_world_matrices(inst);
    const amx_mat34 *K = amx_skeleton_instance_skin_matrices(inst);
    for (int i = 0; i < 3; i++) {
        CHECK_MAT(&L[i], local[i], 1e-5);
        CHECK_MAT(&M[i], model[i], 1e-5);
        CHECK_MAT(&W[i], h_mul(rw, model[i]), 1e-5);
        CHECK_MAT(&K[i], h_mul(model[i], h_inverse(rest[i])), 1e-5);
    }
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 2); /* Mid and Tip */
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

TEST(given_inverse_bind)
{
    amx_bone_desc b[3];
    chain(b);
    amx_mat34 ib = amx_mat34_from_trs(amx_vec3_make(-1.0f, 0.5f, 2.0f), axis_angle(0, 1, 0, 10),
                                      amx_vec3_make(1.0f, 1.0f, 1.0f));
    b[2].inverse_bind = &ib;
    amx_skeleton *s = make_skeleton(b, 3);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    hmat model = h_mul(h_mul(desc_local(&b[0]), desc_local(&b[1])), desc_local(&b[2]));
    CHECK_MAT(&amx_skeleton_instance_skin_matrices(inst)[2], h_mul(model, h_from(&ib)), 1e-5);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* Parent scale (2, 3, 4), children with a non-zero pivot: the seed's two formulas. */
TEST(inherit_scale_formulas)
{
    amx_bone_desc b[3];
    memset(b, 0, sizeof b);
    b[0].name = "Parent";
    b[0].parent = -1;
    b[0].pos = amx_vec3_make(1.0f, 0.0f, 0.5f);
    b[0].rot = axis_angle(0, 0, 1, 30);
    b[0].scale = amx_vec3_make(2.0f, 3.0f, 4.0f);
    for (int i = 1; i < 3; i++) {
        b[i].parent = 0;
        b[i].pos = amx_vec3_make(1.0f, 2.0f, 3.0f);
        b[i].rot = axis_angle(0.6, 0, 0.8, 40);
        b[i].scale = amx_vec3_make(0.5f, 1.0f, 2.0f);
        b[i].pivot = amx_vec3_make(0.3f, -0.2f, 0.7f);
    }
    b[1].name = "Inherits";
    b[2].name = "Unscaled";
    b[2].no_inherit_scale = true;
    amx_skeleton *s = make_skeleton(b, 3);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);

    hmat parent = desc_local(&b[0]);
    hmat pivoted = h_mul(h_mul(h_mul(h_translation_v(b[1].pivot), h_rotation(b[1].rot)),
                               h_scaling(0.5, 1.0, 2.0)),
                         h_translation(-0.3, 0.2, -0.7));
    hmat inherit = h_mul(parent, h_mul(h_translation_v(b[1].pos), pivoted));
    hmat unscaled = h_mul(parent, h_mul(h_mul(h_translation_v(b[2].pos), h_scaling(1 / 2.0, 1 / 3.0, 1 / 4.0)),
                                        pivoted));
    const amx_mat34 *M = amx_skeleton_instance_model_matrices(inst);
    CHECK_MAT(&M[0], parent, 1e-5);
    CHECK_MAT(&M[1], inherit, 1e-5);
    CHECK_MAT(&M[2], unscaled, 1e-5);
    /* Rest pose: skin = model * inverse(rest model) = identity for both formulas. */
    for (int i = 0; i < 3; i++)
        CHECK_MAT(&amx_skeleton_instance_skin_matrices(inst)[i], h_identity(), 1e-5);

    /* S_parent is the parent's current scale value; a zero component inverts to 0. */
    CHECK_RESULT(amx_transform_set_scale(amx_skeleton_instance_bone(inst, 0), amx_vec3_make(1.0f, 0.0f, 0.5f)),
                 AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 3);
    parent = h_local(b[0].pos, b[0].rot, amx_vec3_make(1.0f, 0.0f, 0.5f), b[0].pivot);
    unscaled = h_mul(parent, h_mul(h_mul(h_translation_v(b[2].pos), h_scaling(1.0, 0.0, 2.0)), pivoted));
    CHECK_MAT(&M[1], h_mul(parent, h_mul(h_translation_v(b[1].pos), pivoted)), 1e-5);
    CHECK_MAT(&M[2], unscaled, 1e-5);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* A humanoid with a non-trivial rest pose: every skin matrix is the identity at rest. */
TEST(rest_skin_is_identity)
{
    amx_bone_desc b[HUMANOID_BONES];
    humanoid(b);
    for (int i = 0; i < HUMANOID_BONES; i++) {
        b[i].rot = axis_angle(0, 0.6, 0.8, 13.0 * i);
        b[i].scale = amx_vec3_make(1.0f + 0.1f * (float)(i % 3), 1.0f, 0.9f);
        b[i].pivot = amx_vec3_make(0.01f * (float)i, -0.02f, 0.03f);
        b[i].no_inherit_scale = i % 2 == 1;
    }
    amx_skeleton *s = make_skeleton(b, HUMANOID_BONES);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    const amx_mat34 *K = amx_skeleton_instance_skin_matrices(inst);
    for (int i = 0; i < HUMANOID_BONES; i++)
        CHECK_MAT(&K[i], h_identity(), 1e-5);

    /* reset_pose after a procedural pose brings the rest back. */
    CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, CHEST), axis_angle(1, 0, 0, 50)),
                 AMX_OK);
    CHECK_RESULT(amx_transform_set_pos(amx_skeleton_instance_bone(inst, HIPS), amx_vec3_make(3, 4, 5)), AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK(h_max_diff(&K[HEAD], h_identity()) > 0.1);
    amx_skeleton_instance_reset_pose(inst);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), HUMANOID_BONES);
    for (int i = 0; i < HUMANOID_BONES; i++)
        CHECK_MAT(&K[i], h_identity(), 1e-5);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* ---- incremental rebuilds ---- */

TEST(only_touched_bones_rebuilt)
{
    amx_skeleton *s = make_humanoid();
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0); /* built at creation */
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0);

    amx_mat34 before[HUMANOID_BONES];
    memcpy(before, amx_skeleton_instance_model_matrices(inst), sizeof before);
    CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, SPINE), axis_angle(1, 0, 0, 20)),
                 AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 8); /* Spine's subtree: Spine .. RightHand */
    const amx_mat34 *M = amx_skeleton_instance_model_matrices(inst);
    for (int i = 0; i < HUMANOID_BONES; i++) {
        bool in_subtree = i >= SPINE && i <= RHAND;
        CHECK_MSG(mat_equal(&M[i], &before[i]) != in_subtree, "bone %d", i);
    }
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0);

    CHECK_RESULT(amx_transform_set_pos(amx_skeleton_instance_bone(inst, LHAND), amx_vec3_make(0.4f, 0, 0)), AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 1);

    CHECK_RESULT(amx_transform_set_scale(amx_skeleton_instance_bone(inst, NECK), amx_vec3_make(2, 2, 2)), AMX_OK);
    CHECK_RESULT(amx_transform_set_pivot(amx_skeleton_instance_bone(inst, LUPLEG), amx_vec3_make(0, 0, 0.1f)),
                 AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 4); /* Neck, Head, LeftUpLeg, LeftLeg */

    /* A new root_world recomputes every world matrix but no model matrix. */
    amx_mat34 rw = amx_mat34_translation(amx_vec3_make(0, 5, 0));
    amx_skeleton_instance_compute(inst, &rw);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0);
    const amx_mat34 *W = amx_skeleton_instance_world_matrices(inst);
    for (int i = 0; i < HUMANOID_BONES; i++)
        CHECK_MAT(&W[i], h_mul(h_translation(0, 5, 0), h_from(&M[i])), 1e-6);
    amx_skeleton_instance_compute(inst, &rw);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), 0);
    amx_skeleton_instance_compute(inst, NULL); /* back to identity */
    for (int i = 0; i < HUMANOID_BONES; i++)
        CHECK(mat_equal(&W[i], &M[i]));

    CHECK_RESULT(amx_transform_set_rot_euler(amx_skeleton_instance_bone(inst, HIPS), amx_vec3_make(1, 0, 0)),
                 AMX_OK);
    amx_skeleton_instance_compute(inst, NULL);
    CHECK_EQ_INT(amx_skeleton_instance_rebuilt_count(inst), HUMANOID_BONES); /* touched, even if unused */
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* Incremental rebuilds (a few bones touched: their sub-trees only, four at a
 * time) give the bits of a full amx_pose_to_model of the same values, and
 * leave the other matrices as they were, on random trees with roots, chains,
 * branches, rest pivots and bones without scale inheritance. */
#define PARTIAL_BONES 37
TEST(partial_rebuilds_match_full_pass)
{
    uint64_t rng = amx_test_seed();
    amx_bone_desc bones[PARTIAL_BONES];
    char names[PARTIAL_BONES][8];
    int differ = 0, clobbered = 0, partial = 0;
    for (int tree = 0; tree < 20; tree++) {
        memset(bones, 0, sizeof bones);
        for (uint32_t b = 0; b < PARTIAL_BONES; b++) {
            snprintf(names[b], sizeof names[b], "p%u", (unsigned)b);
            bones[b].name = names[b];
            uint32_t r = amx_test_rand_u32(&rng) % 8;
            bones[b].parent = b == 0 || r == 0 ? -1 : r < 5 ? (int32_t)b - 1 : (int32_t)(amx_test_rand_u32(&rng) % b);
            bones[b].pos = amx_vec3_make(amx_test_rand_float(&rng, -1, 1), 0.5f, amx_test_rand_float(&rng, -1, 1));
            bones[b].rot = amx_quat_identity();
            bones[b].scale = amx_vec3_make(1.0f, amx_test_rand_float(&rng, 0.5f, 2), 1.0f);
            if (amx_test_rand_u32(&rng) % 5 == 0)
                bones[b].pivot = amx_vec3_make(amx_test_rand_float(&rng, -1, 1), 0.0f, 0.25f);
            bones[b].no_inherit_scale = amx_test_rand_u32(&rng) % 6 == 0;
        }
        amx_skeleton *s = make_skeleton(bones, PARTIAL_BONES);
        amx_skeleton_instance *inst = NULL;
        amx_pose *ref = NULL;
        CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
        CHECK_RESULT(amx_pose_create(PARTIAL_BONES, s, NULL, &ref), AMX_OK);
        amx_mat34 want[PARTIAL_BONES], before[PARTIAL_BONES];
        for (int round = 0; round < 30; round++) {
            memcpy(before, amx_skeleton_instance_model_matrices(inst), sizeof before);
            uint32_t touched = 1u + amx_test_rand_u32(&rng) % 3;
            for (uint32_t k = 0; k < touched; k++) {
                uint32_t b = amx_test_rand_u32(&rng) % PARTIAL_BONES;
                amx_quat q = amx_quat_normalize(amx_quat_make(amx_test_rand_float(&rng, -1, 1),
                                                              amx_test_rand_float(&rng, -1, 1),
                                                              amx_test_rand_float(&rng, -1, 1), 1.0f));
                amx_vec3 sc = amx_vec3_make(amx_test_rand_float(&rng, 0.5f, 2), 1.0f, amx_test_rand_float(&rng, 0.5f, 2));
                CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, b), q), AMX_OK);
                CHECK_RESULT(amx_transform_set_scale(amx_skeleton_instance_bone(inst, b), sc), AMX_OK);
                ref->rotations[b] = q;
                ref->scales[b] = sc;
            }
            amx_skeleton_instance_compute(inst, NULL);
            uint32_t rebuilt = amx_skeleton_instance_rebuilt_count(inst);
            partial += 2u * rebuilt < PARTIAL_BONES;
            const amx_mat34 *M = amx_skeleton_instance_model_matrices(inst);
            amx_pose_to_model(s, ref, want);
            differ += memcmp(M, want, sizeof want) != 0;
            /* Bones outside the rebuilt sub-trees keep their bits (nothing spilled into them). */
            uint32_t same = 0;
            for (uint32_t b = 0; b < PARTIAL_BONES; b++)
                same += memcmp(&M[b], &before[b], sizeof M[b]) == 0;
            clobbered += same + rebuilt < PARTIAL_BONES;
        }
        amx_pose_free(ref);
        amx_skeleton_instance_free(inst);
        amx_skeleton_free(s);
    }
    printf("partial_rebuilds: 600 incremental computes (%d partial): %d differ from amx_pose_to_model, %d clobbered\n",
           partial, differ, clobbered);
    CHECK(partial > 300);
    CHECK_EQ_INT(differ, 0);
    CHECK_EQ_INT(clobbered, 0);
}

/* ---- weight templates ---- */

/* Weight of a channel in a template, or -1 when absent. */
static float template_weight(const amx_weight_template *tpl, const char *channel)
{
    for (uint32_t i = 0; i < amx_weight_template_count(tpl); i++)
        if (strcmp(amx_weight_template_channel(tpl, i), channel) == 0)
            return amx_weight_template_weight(tpl, i);
    return -1.0f;
}

static const char *const value_names[AMX_TRANSFORM_VALUE_COUNT] = {"pos", "roteuler", "rotquat", "scale",
                                                                    "pivot"};

/* Every channel of every bone with the weight expected[bone]. */
static void check_bone_weights(const amx_weight_template *tpl, const char *prefix, const float *expected)
{
    CHECK_EQ_INT(amx_weight_template_count(tpl), HUMANOID_BONES * AMX_TRANSFORM_VALUE_COUNT);
    for (int i = 0; i < HUMANOID_BONES; i++)
        for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
            char name[64];
            snprintf(name, sizeof name, "%s%s.%s", prefix, humanoid_names[i], value_names[v]);
            float w = template_weight(tpl, name);
            CHECK_MSG(fabs((double)w - (double)expected[i]) <= 1e-6, "%s: %g, expected %g", name, (double)w,
                      (double)expected[i]);
        }
}

TEST(template_upper_body)
{
    amx_skeleton *s = make_humanoid();
    amx_weight_template *tpl = NULL;
    amx_error err;
    CHECK_RESULT(amx_weight_template_from_subtree(s, "upper_body", "", "Spine", 1.0f, 0.0f, 0, NULL, &tpl, &err),
                 AMX_OK);
    CHECK(strcmp(amx_weight_template_name(tpl), "upper_body") == 0);
    float expected[HUMANOID_BONES];
    for (int i = 0; i < HUMANOID_BONES; i++)
        expected[i] = i >= SPINE && i <= RHAND ? 1.0f : 0.0f;
    check_bone_weights(tpl, "", expected);
    amx_weight_template_free(tpl);

    /* NULL prefix = "". */
    CHECK_RESULT(amx_weight_template_from_subtree(s, "u", NULL, "Spine", 1.0f, 0.0f, 0, NULL, &tpl, &err), AMX_OK);
    check_bone_weights(tpl, "", expected);
    amx_weight_template_free(tpl);
    amx_skeleton_free(s);
}

TEST(template_falloff)
{
    amx_skeleton *s = make_humanoid();
    amx_weight_template *tpl = NULL;
    amx_error err;
    /* Chest subtree with falloff 2: depth 0 -> o + (i - o) * 1/3, depth 1 -> o + (i - o) * 2/3, depth >= 2 -> i. */
    const double in = 0.9, out = 0.1;
    CHECK_RESULT(amx_weight_template_from_subtree(s, "arms", "P:", "Chest", 0.9f, 0.1f, 2, NULL, &tpl, &err),
                 AMX_OK);
    float expected[HUMANOID_BONES];
    for (int i = 0; i < HUMANOID_BONES; i++)
        expected[i] = (float)out;
    expected[CHEST] = (float)(out + (in - out) / 3.0);
    expected[NECK] = expected[LARM] = expected[RARM] = (float)(out + (in - out) * 2.0 / 3.0);
    expected[HEAD] = expected[LHAND] = expected[RHAND] = (float)in;
    check_bone_weights(tpl, "P:", expected);
    amx_weight_template_free(tpl);

    /* Whole skeleton, falloff 1: the root at half way, everything else inside. */
    CHECK_RESULT(amx_weight_template_from_subtree(s, "all", "", "Hips", 1.0f, 0.0f, 1, NULL, &tpl, &err), AMX_OK);
    for (int i = 0; i < HUMANOID_BONES; i++)
        expected[i] = i == HIPS ? 0.5f : 1.0f;
    check_bone_weights(tpl, "", expected);
    amx_weight_template_free(tpl);

    amx_weight_template *untouched = (amx_weight_template *)(void *)&sentinel_object;
    tpl = untouched;
    CHECK_RESULT(amx_weight_template_from_subtree(s, "x", "", "Tail", 1.0f, 0.0f, 0, NULL, &tpl, &err),
                 AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_weight_template_from_subtree(s, "x", "", "Spine", 1.5f, 0.0f, 0, NULL, &tpl, &err),
                 AMX_ERR_INVALID_WEIGHT);
    CHECK_RESULT(amx_weight_template_from_subtree(s, "x", "", "Spine", 1.0f, nanf(""), 0, NULL, &tpl, &err),
                 AMX_ERR_INVALID_WEIGHT);
    CHECK_RESULT(amx_weight_template_from_subtree(s, "x", "", "Spine", 1.0f, -0.1f, 0, NULL, &tpl, &err),
                 AMX_ERR_INVALID_WEIGHT);
    CHECK_RESULT(amx_weight_template_from_subtree(s, NULL, "", "Spine", 1.0f, 0.0f, 0, NULL, &tpl, &err),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_from_subtree(NULL, "x", "", "Spine", 1.0f, 0.0f, 0, NULL, &tpl, &err),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK(tpl == untouched);
    amx_skeleton_free(s);
}

static amx_weight_template *hand_template(const char *name, const char *const *channels, const float *weights,
                                          uint32_t count)
{
    amx_weight_template_desc d = {name, channels, weights, count};
    amx_weight_template *tpl = NULL;
    CHECK_RESULT(amx_weight_template_create(&d, NULL, &tpl, NULL), AMX_OK);
    return tpl;
}

TEST(template_combine_invert)
{
    const char *ca[] = {"y", "x"};
    const float wa[] = {0.8f, 0.2f};
    const char *cb[] = {"z", "y"};
    const float wb[] = {0.3f, 0.5f};
    amx_weight_template *a = hand_template("a", ca, wa, 2), *b = hand_template("b", cb, wb, 2);
    amx_weight_template *c = NULL;
    amx_error err;
    /* Absent channels count as 1: x = (0.2, 1), y = (0.8, 0.5), z = (1, 0.3). */
    CHECK_RESULT(amx_weight_template_combine(a, b, AMX_TEMPLATE_OP_MIN, "min", NULL, &c, &err), AMX_OK);
    CHECK_EQ_INT(amx_weight_template_count(c), 3);
    CHECK(template_weight(c, "x") == 0.2f && template_weight(c, "y") == 0.5f && template_weight(c, "z") == 0.3f);
    CHECK(strcmp(amx_weight_template_name(c), "min") == 0);
    amx_weight_template_free(c);
    CHECK_RESULT(amx_weight_template_combine(a, b, AMX_TEMPLATE_OP_MAX, "max", NULL, &c, &err), AMX_OK);
    CHECK(template_weight(c, "x") == 1.0f && template_weight(c, "y") == 0.8f && template_weight(c, "z") == 1.0f);
    amx_weight_template_free(c);
    CHECK_RESULT(amx_weight_template_combine(a, b, AMX_TEMPLATE_OP_MULTIPLY, "mul", NULL, &c, &err), AMX_OK);
    CHECK(template_weight(c, "x") == 0.2f && template_weight(c, "z") == 0.3f);
    CHECK_NEAR(template_weight(c, "y"), 0.4, 1e-7);
    amx_weight_template_free(c);

    CHECK_RESULT(amx_weight_template_invert(a, "not_a", NULL, &c, &err), AMX_OK);
    CHECK_EQ_INT(amx_weight_template_count(c), 2);
    CHECK(template_weight(c, "x") == 1.0f - 0.2f && template_weight(c, "y") == 1.0f - 0.8f);
    CHECK(strcmp(amx_weight_template_name(c), "not_a") == 0);
    amx_weight_template_free(c);

    amx_weight_template *untouched = (amx_weight_template *)(void *)&sentinel_object;
    c = untouched;
    CHECK_RESULT(amx_weight_template_combine(a, b, AMX_TEMPLATE_OP_COUNT, "bad", NULL, &c, &err),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_combine(a, NULL, AMX_TEMPLATE_OP_MIN, "bad", NULL, &c, &err),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_combine(a, b, AMX_TEMPLATE_OP_MIN, "", NULL, &c, &err),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_invert(NULL, "bad", NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(c == untouched);

    /* On skeleton templates: head = upper body AND NOT arms region. */
    amx_skeleton *s = make_humanoid();
    amx_weight_template *upper = NULL, *arms = NULL, *not_arms = NULL, *mix = NULL;
    CHECK_RESULT(amx_weight_template_from_subtree(s, "upper", "", "Spine", 1, 0, 0, NULL, &upper, &err), AMX_OK);
    CHECK_RESULT(amx_weight_template_from_subtree(s, "larm", "", "LeftArm", 1, 0, 0, NULL, &arms, &err), AMX_OK);
    CHECK_RESULT(amx_weight_template_invert(arms, "not_larm", NULL, &not_arms, &err), AMX_OK);
    CHECK_RESULT(amx_weight_template_combine(upper, not_arms, AMX_TEMPLATE_OP_MIN, "mix", NULL, &mix, &err),
                 AMX_OK);
    float expected[HUMANOID_BONES];
    for (int i = 0; i < HUMANOID_BONES; i++)
        expected[i] = i >= SPINE && i <= RHAND && i != LARM && i != LHAND ? 1.0f : 0.0f;
    check_bone_weights(mix, "", expected);
    amx_weight_template_free(upper);
    amx_weight_template_free(arms);
    amx_weight_template_free(not_arms);
    amx_weight_template_free(mix);
    amx_skeleton_free(s);
    amx_weight_template_free(a);
    amx_weight_template_free(b);
}

TEST(template_allocation_failures)
{
    amx_skeleton *s = make_humanoid();
    amx_weight_template *upper = NULL;
    CHECK_RESULT(amx_weight_template_from_subtree(s, "upper", "", "Spine", 1, 0, 0, NULL, &upper, NULL), AMX_OK);
    for (int op = 0; op < 3; op++) {
        for (long n = 1; n < 10; n++) {
            amx_test_allocator a;
            amx_test_allocator_init(&a, n);
            amx_weight_template *t = NULL;
            amx_result r = op == 0   ? amx_weight_template_from_subtree(s, "u", "", "Spine", 1, 0, 0, &a.allocator,
                                                                      &t, NULL)
                           : op == 1 ? amx_weight_template_invert(upper, "i", &a.allocator, &t, NULL)
                                     : amx_weight_template_combine(upper, upper, AMX_TEMPLATE_OP_MAX, "c",
                                                                   &a.allocator, &t, NULL);
            if (r == AMX_OK) {
                CHECK_EQ_INT(a.live_blocks, 1); /* the temporary list is gone */
                amx_weight_template_free(t);
                CHECK_EQ_INT(a.live_blocks, 0);
                break;
            }
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
            CHECK(t == NULL);
            CHECK_EQ_INT(a.live_blocks, 0);
        }
    }
    amx_weight_template_free(upper);
    amx_skeleton_free(s);
}

TEST_MAIN(TEST_ENTRY(validation_parents), TEST_ENTRY(validation_names), TEST_ENTRY(validation_numbers),
          TEST_ENTRY(validation_arguments), TEST_ENTRY(skeleton_allocation_failures),
          TEST_ENTRY(instance_allocation_failures), TEST_ENTRY(lookups), TEST_ENTRY(stored_bones_and_default_tracks),
          TEST_ENTRY(lod_distances_clamped), TEST_ENTRY(chain_matrices), TEST_ENTRY(given_inverse_bind),
          TEST_ENTRY(inherit_scale_formulas), TEST_ENTRY(rest_skin_is_identity),
          TEST_ENTRY(only_touched_bones_rebuilt), TEST_ENTRY(partial_rebuilds_match_full_pass),
          TEST_ENTRY(template_upper_body), TEST_ENTRY(template_falloff),
          TEST_ENTRY(template_combine_invert), TEST_ENTRY(template_allocation_failures))
