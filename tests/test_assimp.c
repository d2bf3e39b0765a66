/* Assimp importer (skipped when the library was built without Assimp): the
 * shared FBX and COLLADA walks (animations, skeleton, finite values), a small
 * BVH through Assimp checked by value, glTF refusal, garbage input, argument
 * checks and allocation-failure injection. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/asset.h"
#include "animix/assimp.h"
#include "animix/math.h"
#include "animix/skeleton.h"
#include "animix/track.h"
#include "harness.h"

/* LeakSanitizer (AMX_SANITIZE builds): Assimp 5.2.5's BVH reader leaks the
 * aiNode objects (1144 bytes each) it built before a parse error, e.g. for the
 * cut BVH of assimp_garbage_and_arguments. Leaks allocated inside libassimp
 * are suppressed here (LSAN_OPTIONS=print_suppressions=1 lists them at exit);
 * leaks from animix's own code are still reported. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libassimp.so\n"; }

static int sentinel_object;
#define SENTINEL ((amx_asset *)(void *)&sentinel_object)

static bool assimp_missing(void)
{
    if (amx_assimp_available())
        return false;
    amx_test_skip("built without Assimp");
    return true;
}

static const char *shared_data_or_skip(void)
{
    return amx_test_shared_data();
}

static const amx_track *find_track(const amx_animation *anim, const char *name)
{
    uint32_t index = 0;
    if (amx_animation_find_track(anim, name, &index) != AMX_OK)
        return NULL;
    return amx_animation_track(anim, index);
}

static bool value_finite(const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT:
        return isfinite(v->as.f);
    case AMX_TYPE_VEC3:
        return isfinite(v->as.v3.x) && isfinite(v->as.v3.y) && isfinite(v->as.v3.z);
    case AMX_TYPE_QUAT:
        return isfinite(v->as.q.x) && isfinite(v->as.q.y) && isfinite(v->as.q.z) && isfinite(v->as.q.w) &&
               fabsf(amx_quat_length(v->as.q) - 1.0f) < 1e-4f;
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return false;
}

/* Every track of every animation: LINEAR vec3/quat, named "<bone>.pos",
 * ".rotquat" or ".scale", finite (unit quaternions) at 50 times over the
 * animation; quaternion keys hemisphere-aligned. */
static void check_animations(const amx_asset *asset, const amx_skeleton *skel)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        float begin = amx_animation_begin(anim), end = amx_animation_end(anim);
        uint32_t tracks = amx_animation_track_count(anim), bad = 0, unknown = 0, misaligned = 0;
        for (uint32_t i = 0; i < tracks; i++) {
            const amx_track *track = amx_animation_track(anim, i);
            const char *name = amx_animation_track_name(anim, i);
            const char *dot = strrchr(name, '.');
            CHECK(dot && (strcmp(dot, ".pos") == 0 || strcmp(dot, ".rotquat") == 0 || strcmp(dot, ".scale") == 0));
            CHECK(amx_track_get_kind(track) == AMX_TRACK_KIND_LINEAR);
            char bone[256];
            snprintf(bone, sizeof bone, "%.*s", dot ? (int)(dot - name) : 0, name);
            uint32_t index = 0;
            if (skel && amx_skeleton_find_bone(skel, bone, &index) != AMX_OK)
                unknown++;
            for (int s = 0; s < 50; s++) {
                float t = begin + (end - begin) * (float)s / 49.0f;
                amx_value v;
                if (amx_track_eval(track, t, NULL, &v) != AMX_OK || !value_finite(&v))
                    bad++;
            }
            amx_track_desc desc;
            amx_track_get_desc(track, &desc);
            for (uint32_t k = 1; desc.type == AMX_TYPE_QUAT && k < desc.key_count; k++)
                if (amx_quat_dot(desc.values.q[k - 1], desc.values.q[k]) < 0.0f)
                    misaligned++;
        }
        CHECK_EQ_INT(bad, 0);
        CHECK_EQ_INT(unknown, 0);
        CHECK_EQ_INT(misaligned, 0);
        printf("    animation '%s': %u tracks, %.4f .. %.4f s\n", amx_animation_name(anim), tracks, (double)begin,
               (double)end);
    }
}

typedef struct shared_expect {
    const char *file;
    const char *animation; /* the first animation's name */
    uint32_t bones;        /* expected skeleton size */
    const char *root;      /* the skeleton's root bone */
    double end;            /* the first animation's end time */
} shared_expect;

static void check_shared_file(const char *data, const shared_expect *expect)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", data, expect->file);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = amx_assimp_load_file(path, &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s (%s)", expect->file, amx_result_name(r), r == AMX_OK ? "" : err.message);
    if (r != AMX_OK)
        return;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    CHECK(amx_animation_set_animation_count(set) >= 1);
    CHECK_EQ_INT(amx_asset_skeleton_count(asset), 1);
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    if (!skel || amx_animation_set_animation_count(set) == 0) {
        amx_asset_free(asset);
        return;
    }
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), "skeleton") == 0);
    uint32_t bones = amx_skeleton_bone_count(skel), hips = 0;
    printf("  %s: %u animation(s), skeleton of %u bones rooted at '%s'\n", expect->file,
           amx_animation_set_animation_count(set), bones, amx_skeleton_bone_name(skel, 0));
    CHECK_EQ_INT(bones, expect->bones);
    CHECK(strcmp(amx_skeleton_bone_name(skel, 0), expect->root) == 0);
    /* the character: Hips and its 67 descendants */
    CHECK_RESULT(amx_skeleton_find_bone(skel, "Hips", &hips), AMX_OK);
    uint32_t under_hips = 0;
    for (uint32_t b = 0; b < bones; b++)
        under_hips += amx_skeleton_is_descendant(skel, b, hips) ? 1u : 0u;
    CHECK_EQ_INT(under_hips, 68);
    printf("    'Hips' subtree: %u bones\n", under_hips);
    const amx_animation *anim = amx_animation_set_animation(set, 0);
    CHECK(strcmp(amx_animation_name(anim), expect->animation) == 0);
    CHECK_NEAR(amx_animation_end(anim), expect->end, 1e-4);
    CHECK(find_track(anim, "Hips.pos") && find_track(anim, "Hips.rotquat") && find_track(anim, "LeftFoot.rotquat"));
    check_animations(asset, skel);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(assimp_shared_fbx_and_collada)
{
    if (assimp_missing())
        return;
    const char *data = shared_data_or_skip();
    if (!data)
        return;
    /* The scene root, 7 animated cameras / targets / sky and the character
     * (Hips and 67 joints below it); Sky01.Target is not animated. */
    static const shared_expect files[] = {
        {"fbx/walk.fbx", "walk", 76, "RootNode", 40.0 / 30.0},
        {"collada/pab_walk.dae", "Camera01", 76, "KFbxScene", 1.9},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        check_shared_file(data, &files[i]);
}

/* Model-space position of a bone at time t: the bones' local T R S from the
 * first animation's tracks (rest values where there is none), composed
 * root to bone. */
static amx_vec3 bone_model_position(const amx_asset *asset, const char *bone_name, float t)
{
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    uint32_t count = amx_skeleton_bone_count(skel), target = 0;
    if (amx_skeleton_find_bone(skel, bone_name, &target) != AMX_OK || count > 256) {
        CHECK_MSG(0, "no bone '%s'", bone_name);
        return amx_vec3_make(0, 0, 0);
    }
    amx_mat34 model[256];
    for (uint32_t b = 0; b <= target; b++) {
        amx_bone_desc d;
        amx_skeleton_bone(skel, b, &d);
        static const char *const suffixes[3] = {".pos", ".rotquat", ".scale"};
        amx_value v[3];
        bool have[3];
        for (int k = 0; k < 3; k++) {
            char name[300];
            snprintf(name, sizeof name, "%s%s", d.name, suffixes[k]);
            const amx_track *track = find_track(anim, name);
            have[k] = track && amx_track_eval(track, t, NULL, &v[k]) == AMX_OK;
        }
        amx_mat34 local = amx_mat34_from_trs(have[0] ? v[0].as.v3 : d.pos, have[1] ? v[1].as.q : d.rot,
                                             have[2] ? v[2].as.v3 : d.scale);
        model[b] = d.parent < 0 ? local : amx_mat34_mul(&model[d.parent], &local);
    }
    return amx_vec3_make(model[target].m[9], model[target].m[10], model[target].m[11]);
}

/* walk.fbx (centimetres) and pab_walk.dae (its root scales by 0.01) are the
 * same clip read by two different Assimp readers: the bones' model-space
 * positions agree, FBX = 100 x COLLADA, over the whole walk. */
TEST(assimp_fbx_and_collada_agree)
{
    if (assimp_missing())
        return;
    const char *data = shared_data_or_skip();
    if (!data)
        return;
    char path[4096];
    amx_asset *fbx = NULL, *dae = NULL;
    amx_error err;
    snprintf(path, sizeof path, "%s/fbx/walk.fbx", data);
    CHECK_RESULT(amx_assimp_load_file(path, NULL, &fbx, &err), AMX_OK);
    snprintf(path, sizeof path, "%s/collada/pab_walk.dae", data);
    CHECK_RESULT(amx_assimp_load_file(path, NULL, &dae, &err), AMX_OK);
    if (fbx && dae) {
        static const char *const bones[] = {"Hips", "LeftFoot", "RightHand", "Head", "LeftHandIndex3"};
        double worst = 0.0;
        for (size_t i = 0; i < sizeof bones / sizeof bones[0]; i++) {
            for (int s = 0; s <= 40; s++) {
                float t = (float)s / 30.0f;
                amx_vec3 a = bone_model_position(fbx, bones[i], t), b = bone_model_position(dae, bones[i], t);
                const float pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z};
                for (int c = 0; c < 3; c++) {
                    double e = fabs((double)pa[c] - 100.0 * (double)pb[c]);
                    worst = e > worst ? e : worst;
                }
            }
        }
        printf("  worst model-space position difference: %.3g cm\n", worst);
        CHECK(worst < 0.01);
    }
    amx_asset_free(fbx);
    amx_asset_free(dae);
}

/* skeleton.fbx is skinned: its bones' inverse binds are the mesh bones'
 * offset matrices, so at the rest pose (= bind pose for the body) every skin
 * matrix is the mesh node's transform (a -90 degree X rotation from the
 * Z-up export), the same for all body bones and far from the identity the
 * rest pose alone would give. */
TEST(assimp_inverse_binds_from_mesh_bones)
{
    if (assimp_missing())
        return;
    const char *data = shared_data_or_skip();
    if (!data)
        return;
    char path[4096];
    snprintf(path, sizeof path, "%s/fbx/skeleton.fbx", data);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = amx_assimp_load_file(path, &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    if (r != AMX_OK)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    printf("  skeleton.fbx: %u animation(s), skeleton of %u bones rooted at '%s'\n",
           amx_animation_set_animation_count(amx_asset_animation_set(asset)), amx_skeleton_bone_count(skel),
           amx_skeleton_bone_name(skel, 0));
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(skel, NULL, &ta.allocator, &inst), AMX_OK);
    if (inst) {
        amx_skeleton_instance_compute(inst, NULL);
        const amx_mat34 *skin = amx_skeleton_instance_skin_matrices(inst);
        static const char *const body[] = {"Pelvis", "Spine", "Neck", "Head", "LeftArm", "RightForeArm",
                                           "LeftFoot", "RightUpLeg"};
        uint32_t pelvis = 0;
        CHECK_RESULT(amx_skeleton_find_bone(skel, "Pelvis", &pelvis), AMX_OK);
        amx_mat34 identity = amx_mat34_identity();
        CHECK(!amx_mat34_near(&skin[pelvis], &identity, 0.5f));
        for (size_t i = 0; i < sizeof body / sizeof body[0]; i++) {
            uint32_t b = 0;
            CHECK_RESULT(amx_skeleton_find_bone(skel, body[i], &b), AMX_OK);
            for (int e = 0; e < 9; e++)
                CHECK_NEAR(skin[b].m[e], skin[pelvis].m[e], 2e-3);
            for (int e = 9; e < 12; e++)
                CHECK_NEAR(skin[b].m[e], skin[pelvis].m[e], 0.2);
        }
        amx_skeleton_instance_free(inst);
    }
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* Two joints through Assimp's BVH reader: a known rotation and translation. */
static const char k_bvh[] = "HIERARCHY\n"
                            "ROOT Hips\n"
                            "{\n"
                            "  OFFSET 0 0 0\n"
                            "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                            "  JOINT Arm\n"
                            "  {\n"
                            "    OFFSET 0 5 0\n"
                            "    CHANNELS 3 Zrotation Yrotation Xrotation\n"
                            "    End Site\n"
                            "    {\n"
                            "      OFFSET 0 1 0\n"
                            "    }\n"
                            "  }\n"
                            "}\n"
                            "MOTION\n"
                            "Frames: 3\n"
                            "Frame Time: 0.5\n"
                            "1 2 3 0 0 0 0 0 0\n"
                            "4 5 6 90 0 0 0 0 0\n"
                            "7 8 9 0 0 0 0 0 90\n";

static amx_result load_text(const char *text, size_t size, const char *hint, const amx_allocator *allocator,
                            amx_asset **out, amx_error *err)
{
    char *copy = (char *)malloc(size ? size : 1);
    if (!copy)
        return AMX_ERR_OUT_OF_MEMORY;
    if (size)
        memcpy(copy, text, size);
    amx_result r = amx_assimp_load(copy, size, hint, allocator, out, err);
    free(copy);
    return r;
}

static amx_value eval_at(const amx_track *track, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    CHECK_RESULT(amx_track_eval(track, t, NULL, &v), AMX_OK);
    return v;
}

static void check_quat_near(amx_quat got, amx_quat want, double eps)
{
    if (amx_quat_dot(got, want) < 0.0f)
        got = amx_quat_make(-got.x, -got.y, -got.z, -got.w);
    CHECK_NEAR(got.x, want.x, eps);
    CHECK_NEAR(got.y, want.y, eps);
    CHECK_NEAR(got.z, want.z, eps);
    CHECK_NEAR(got.w, want.w, eps);
}

TEST(assimp_small_bvh_by_value)
{
    if (assimp_missing())
        return;
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = load_text(k_bvh, strlen(k_bvh), "bvh", &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    if (r != AMX_OK)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    CHECK(skel != NULL && anim != NULL);
    if (!skel || !anim) {
        amx_asset_free(asset);
        return;
    }
    printf("  skeleton of %u bones:", amx_skeleton_bone_count(skel));
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++)
        printf(" %s(%d)", amx_skeleton_bone_name(skel, b), amx_skeleton_bone_parent(skel, b));
    printf("\n  animation '%s', %u tracks, end %.3f s\n", amx_animation_name(anim), amx_animation_track_count(anim),
           (double)amx_animation_end(anim));
    uint32_t hips = 0, arm = 0;
    CHECK_RESULT(amx_skeleton_find_bone(skel, "Hips", &hips), AMX_OK);
    CHECK_RESULT(amx_skeleton_find_bone(skel, "Arm", &arm), AMX_OK);
    CHECK_EQ_INT(amx_skeleton_bone_parent(skel, arm), (int32_t)hips);
    const amx_track *pos = find_track(anim, "Hips.pos");
    const amx_track *hips_rot = find_track(anim, "Hips.rotquat");
    const amx_track *arm_rot = find_track(anim, "Arm.rotquat");
    CHECK(pos && hips_rot && arm_rot);
    if (pos && hips_rot && arm_rot) {
        CHECK_NEAR(amx_animation_end(anim), 1.0, 1e-5);
        amx_vec3 p = eval_at(pos, 0.5f).as.v3;
        CHECK_NEAR(p.x, 4.0, 1e-5);
        CHECK_NEAR(p.y, 5.0, 1e-5);
        CHECK_NEAR(p.z, 6.0, 1e-5);
        amx_quat z90 = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), AMX_PI / 2.0f);
        amx_quat x90 = amx_quat_from_angle_axis(amx_vec3_make(1, 0, 0), AMX_PI / 2.0f);
        check_quat_near(eval_at(hips_rot, 0.5f).as.q, z90, 1e-5);
        check_quat_near(eval_at(arm_rot, 1.0f).as.q, x90, 1e-5);
        check_quat_near(eval_at(arm_rot, 0.0f).as.q, amx_quat_identity(), 1e-5);
    }
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* DirectX .x text keeps keys as written: a repeated key, ticks per second. */
static const char k_x_header[] =
    "xof 0303txt 0032\n"
    "Frame Root {\n"
    "  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; }\n"
    "  Frame Child {\n"
    "    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,2.0,0.0,1.0;; }\n"
    "  }\n"
    "}\n";

/* header + optional "AnimTicksPerSecond" + one AnimationSet per body. */
static void x_file(char *out, size_t cap, const char *ticks, const char *const *sets, size_t set_count)
{
    size_t n = (size_t)snprintf(out, cap, "%s%s", k_x_header, ticks ? ticks : "");
    for (size_t i = 0; i < set_count && n < cap; i++)
        n += (size_t)snprintf(out + n, cap - n, "%s\n", sets[i]);
}

static amx_asset *load_x(const char *text, amx_test_allocator *ta)
{
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = load_text(text, strlen(text), "x", &ta->allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    return r == AMX_OK ? asset : NULL;
}

TEST(assimp_repeated_keys_and_ticks)
{
    if (assimp_missing())
        return;
    static const char *const set[] = {"AnimationSet Walk { Animation { { Child }\n"
                                      "  AnimationKey { 2; 4; 0;3;0.0,0.0,0.0;;, 5;3;1.0,0.0,0.0;;, 5;3;1.0,0.0,0.0;;,"
                                      " 10;3;2.0,0.0,0.0;;; } } }"};
    char text[4096];
    x_file(text, sizeof text, "AnimTicksPerSecond { 10; }\n", set, 1);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_x(text, &ta);
    if (asset) {
        const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
        const amx_track *pos = find_track(anim, "Child.pos");
        CHECK(pos != NULL);
        if (pos) {
            CHECK_EQ_INT(amx_track_key_count(pos), 3); /* the repeated key is dropped */
            CHECK_NEAR(amx_track_key_time(pos, 1), 0.5, 1e-7);
            CHECK_NEAR(eval_at(pos, 0.75f).as.v3.x, 1.5, 1e-6);
        }
        CHECK_NEAR(amx_animation_end(anim), 1.0, 1e-7);
        /* the skeleton: the scene root and the animated node, rest pose from the matrices */
        const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
        uint32_t child = 0;
        CHECK(skel && amx_skeleton_bone_count(skel) == 2 && strcmp(amx_skeleton_bone_name(skel, 0), "Root") == 0);
        if (skel && amx_skeleton_find_bone(skel, "Child", &child) == AMX_OK) {
            amx_bone_desc rest;
            amx_skeleton_bone(skel, child, &rest);
            CHECK_EQ_INT(rest.parent, 0);
            CHECK_NEAR(rest.pos.y, 2.0, 0.0);
            CHECK_NEAR(rest.scale.x, 1.0, 1e-6);
        } else {
            CHECK_MSG(0, "no bone 'Child'");
        }
        amx_asset_free(asset);
    }
    /* no ticks per second (0): 25 */
    x_file(text, sizeof text, NULL, set, 1);
    asset = load_x(text, &ta);
    if (asset) {
        const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
        CHECK_NEAR(amx_animation_end(anim), 10.0 / 25.0, 1e-6);
        amx_asset_free(asset);
    }
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(assimp_keys_not_increasing)
{
    if (assimp_missing())
        return;
    static const char *const bodies[] = {
        /* same tick, another value */
        "AnimationSet Walk { Animation { { Child }\n"
        "  AnimationKey { 2; 3; 0;3;0.0,0.0,0.0;;, 5;3;1.0,0.0,0.0;;, 5;3;1.5,0.0,0.0;;; } } }",
        /* going back in time */
        "AnimationSet Walk { Animation { { Child }\n"
        "  AnimationKey { 2; 3; 0;3;0.0,0.0,0.0;;, 5;3;1.0,0.0,0.0;;, 4;3;1.0,0.0,0.0;;; } } }",
    };
    for (size_t i = 0; i < 2; i++) {
        char text[4096];
        x_file(text, sizeof text, "AnimTicksPerSecond { 10; }\n", &bodies[i], 1);
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *out = SENTINEL;
        amx_error err;
        CHECK_RESULT(load_text(text, strlen(text), "x", &ta.allocator, &out, &err), AMX_ERR_KEYS_NOT_INCREASING);
        CHECK_MSG(strstr(err.message, "'Child.pos'") && strstr(err.message, "key 2") && strstr(err.message, "'Walk'"),
                  "message '%s'", err.message);
        CHECK(out == SENTINEL);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
}

TEST(assimp_animation_names)
{
    if (assimp_missing())
        return;
    static const char *const sets[] = {
        "AnimationSet Walk { Animation { { Child } AnimationKey { 2; 2; 0;3;0.0,0.0,0.0;;, 10;3;2.0,0.0,0.0;;; } } }",
        "AnimationSet Walk { Animation { { Root } AnimationKey { 2; 2; 0;3;0.0,0.0,0.0;;, 10;3;2.0,0.0,0.0;;; } } }",
        "AnimationSet { Animation { { Child } AnimationKey { 2; 2; 0;3;0.0,0.0,0.0;;, 10;3;1.0,0.0,0.0;;; } } }",
    };
    char text[4096];
    x_file(text, sizeof text, NULL, sets, 3);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_x(text, &ta);
    if (!asset)
        return;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    CHECK_EQ_INT(amx_animation_set_animation_count(set), 3);
    if (amx_animation_set_animation_count(set) == 3) {
        CHECK(strcmp(amx_animation_name(amx_animation_set_animation(set, 0)), "Walk") == 0);
        CHECK(strcmp(amx_animation_name(amx_animation_set_animation(set, 1)), "Walk#1") == 0);
        CHECK(strcmp(amx_animation_name(amx_animation_set_animation(set, 2)), "animation2") == 0);
    }
    /* the skeleton is Root -> Child */
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    CHECK(skel && amx_skeleton_bone_count(skel) == 2);
    if (skel && amx_skeleton_bone_count(skel) == 2) {
        CHECK(strcmp(amx_skeleton_bone_name(skel, 0), "Root") == 0);
        CHECK_EQ_INT(amx_skeleton_bone_parent(skel, 1), 0);
    }
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* A repeated node name becomes "<name>#<i>", an unnamed node "node<i>"; the
 * skeleton holds the path from the scene root to the animated node. */
TEST(assimp_bone_names)
{
    if (assimp_missing())
        return;
    static const char text[] =
        "xof 0303txt 0032\n"
        "Frame Root { FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; }\n"
        " Frame Bone { FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,2.0,0.0,1.0;; }\n"
        "  Frame Bone { FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,3.0,0.0,1.0;; }\n"
        "   Frame { FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,4.0,0.0,1.0;; }\n"
        "    Frame Tip { FrameTransformMatrix { 2.0,0.0,0.0,0.0, 0.0,-1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,5.0,0.0,1.0;; } }\n"
        "   }\n"
        "  }\n"
        " }\n"
        " Frame Unused { FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; } }\n"
        "}\n"
        "AnimationSet Walk { Animation { { Tip } AnimationKey { 2; 2; 0;3;0.0,0.0,0.0;;, 10;3;2.0,0.0,0.0;;; } } }\n";
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_x(text, &ta);
    if (!asset)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    static const char *const names[] = {"Root", "Bone", "Bone#2", "node3", "Tip"};
    CHECK_EQ_INT(amx_skeleton_bone_count(skel), 5); /* "Unused" is not on a path to Tip */
    for (uint32_t b = 0; b < 5 && b < amx_skeleton_bone_count(skel); b++) {
        CHECK_MSG(strcmp(amx_skeleton_bone_name(skel, b), names[b]) == 0, "bone %u '%s', expected '%s'", b,
                  amx_skeleton_bone_name(skel, b), names[b]);
        CHECK_EQ_INT(amx_skeleton_bone_parent(skel, b), (int32_t)b - 1);
    }
    /* Tip's matrix: scale (2, 1, 1) with Y mirrored = a mirror: x scale -2 and a
     * 180 degree turn about Z, translation (0, 5, 0) */
    amx_bone_desc tip;
    amx_skeleton_bone(skel, 4, &tip);
    CHECK_NEAR(tip.pos.y, 5.0, 0.0);
    CHECK_NEAR(tip.scale.x, -2.0, 1e-6);
    CHECK_NEAR(tip.scale.y, 1.0, 1e-6);
    amx_mat34 rebuilt = amx_mat34_from_trs(tip.pos, tip.rot, tip.scale);
    static const float want[12] = {2, 0, 0, 0, -1, 0, 0, 0, 1, 0, 5, 0};
    for (int e = 0; e < 12; e++)
        CHECK_NEAR(rebuilt.m[e], want[e], 1e-6);
    CHECK(find_track(amx_animation_set_animation(amx_asset_animation_set(asset), 0), "Tip.pos") != NULL);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

static void expect_load_error(const void *data, size_t size, const char *hint, amx_result code)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *out = SENTINEL;
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_result r = load_text((const char *)data, size, hint, &ta.allocator, &out, &err);
    CHECK_MSG(r == code, "hint %s: got %s, expected %s (%s)", hint ? hint : "NULL", amx_result_name(r),
              amx_result_name(code), err.message);
    CHECK(out == SENTINEL);
    CHECK(err.message[0] != '\0');
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(assimp_refuses_gltf)
{
    if (assimp_missing())
        return;
    static const char gltf_json[] = "  {\"asset\": {\"version\": \"2.0\"}}";
    expect_load_error(gltf_json, strlen(gltf_json), NULL, AMX_ERR_UNSUPPORTED);
    expect_load_error(gltf_json, strlen(gltf_json), "gltf", AMX_ERR_UNSUPPORTED);
    expect_load_error(k_bvh, strlen(k_bvh), "GLTF", AMX_ERR_UNSUPPORTED);
    expect_load_error(k_bvh, strlen(k_bvh), ".glb", AMX_ERR_UNSUPPORTED);
    static const char glb[] = "glTF\002\000\000\000\024\000\000\000";
    expect_load_error(glb, sizeof glb - 1, "bin", AMX_ERR_UNSUPPORTED);
    const char *data = shared_data_or_skip();
    if (!data)
        return;
    static const char *const files[] = {"gltf/box_animated.gltf", "gltf/Fox.glb"};
    for (size_t i = 0; i < 2; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", data, files[i]);
        amx_asset *out = SENTINEL;
        amx_error err;
        CHECK_RESULT(amx_assimp_load_file(path, NULL, &out, &err), AMX_ERR_UNSUPPORTED);
        CHECK(strstr(err.message, files[i]) != NULL && strstr(err.message, "glTF") != NULL);
        CHECK(out == SENTINEL);
    }
}

TEST(assimp_garbage_and_arguments)
{
    if (assimp_missing())
        return;
    uint64_t state = amx_test_seed();
    unsigned char bytes[4096];
    for (size_t i = 0; i < sizeof bytes; i++)
        bytes[i] = (unsigned char)amx_test_rand_u32(&state);
    bytes[0] = 'x'; /* not '{' or "glTF" */
    expect_load_error(bytes, sizeof bytes, NULL, AMX_ERR_BAD_MAGIC); /* no importer of Assimp's knows it */
    expect_load_error(bytes, sizeof bytes, "fbx", AMX_ERR_PARSE);
    expect_load_error(bytes, sizeof bytes, "dae", AMX_ERR_PARSE);
    expect_load_error("Kaydara FBX Binary  \0garbage", 28, "fbx", AMX_ERR_PARSE);
    expect_load_error("<?xml version=\"1.0\"?><COLLADA>", 30, "dae", AMX_ERR_PARSE);
    /* a cut BVH: Assimp's reader rejects it (and leaks its nodes, see the top) */
    expect_load_error(k_bvh, strlen(k_bvh) / 2, "bvh", AMX_ERR_PARSE);
    expect_load_error(k_bvh, 0, "bvh", AMX_ERR_TRUNCATED);

    amx_asset *out = SENTINEL;
    amx_error err;
    CHECK_RESULT(amx_assimp_load(NULL, 10, "fbx", NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_assimp_load(k_bvh, strlen(k_bvh), "bvh", NULL, NULL, &err), AMX_ERR_INVALID_ARGUMENT);
    amx_allocator half = {0};
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    half.free = ta.allocator.free;
    CHECK_RESULT(amx_assimp_load(k_bvh, strlen(k_bvh), "bvh", &half, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_assimp_load_file("/nonexistent/walk.fbx", NULL, &out, &err), AMX_ERR_IO);
    CHECK_RESULT(amx_assimp_load_file(NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == SENTINEL);
}

/* Fails the n-th allocation for n = 1, 2, ... until the import succeeds. */
TEST(assimp_allocation_failures)
{
    if (assimp_missing())
        return;
    long n = 1;
    for (; n < 10000; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_asset *out = SENTINEL;
        amx_error err;
        memset(&err, 0, sizeof err);
        amx_result r = load_text(k_bvh, strlen(k_bvh), "bvh", &ta.allocator, &out, &err);
        if (r == AMX_OK) {
            CHECK(ta.attempts < n);
            amx_asset_free(out);
            CHECK_EQ_INT(ta.live_blocks, 0);
            break;
        }
        CHECK_MSG(r == AMX_ERR_OUT_OF_MEMORY, "failing allocation %ld gave %s (%s)", n, amx_result_name(r),
                  err.message);
        CHECK(out == SENTINEL);
        CHECK_EQ_INT(ta.live_blocks, 0);
        if (r != AMX_ERR_OUT_OF_MEMORY)
            break;
    }
    printf("  succeeds with %ld allocations\n", n - 1);
}

TEST(assimp_unavailable_refuses)
{
    if (amx_assimp_available()) {
        printf("  (Assimp available: the refusal path is not built)\n");
        return;
    }
    amx_asset *out = SENTINEL;
    amx_error err;
    CHECK_RESULT(amx_assimp_load(k_bvh, strlen(k_bvh), "bvh", NULL, &out, &err), AMX_ERR_UNSUPPORTED);
    CHECK(out == SENTINEL);
}

TEST_MAIN(TEST_ENTRY(assimp_shared_fbx_and_collada), TEST_ENTRY(assimp_fbx_and_collada_agree),
          TEST_ENTRY(assimp_inverse_binds_from_mesh_bones),
          TEST_ENTRY(assimp_small_bvh_by_value),
          TEST_ENTRY(assimp_repeated_keys_and_ticks), TEST_ENTRY(assimp_keys_not_increasing),
          TEST_ENTRY(assimp_animation_names), TEST_ENTRY(assimp_bone_names), TEST_ENTRY(assimp_refuses_gltf), TEST_ENTRY(assimp_garbage_and_arguments),
          TEST_ENTRY(assimp_allocation_failures), TEST_ENTRY(assimp_unavailable_refuses))
