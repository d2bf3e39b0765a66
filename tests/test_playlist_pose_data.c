/* A pose character driven by a play list against a mixer + skeleton instance
 * driven by the same play list, on a real file of ../shared/data (Fox.glb:
 * Walk -> Run in one sync group, Survey beside at 0.3); skipped with a message
 * when the data is absent. The synthetic cases are in test_playlist_pose.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/gltf.h"
#include "harness.h"
#include "test_playlist_pose_common.h"

/* ---- a real file: Fox.glb, Walk -> Run in one sync group, Survey beside ---- */

TEST(real_file_character_matches_mixer)
{
    const char *dir = amx_test_shared_data();
    if (!dir) {
        printf("  SKIP: ../shared/data not found\n");
        return;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/gltf/Fox.glb", dir);
    amx_asset *asset = NULL;
    amx_error e;
    if (amx_gltf_load_file(path, NULL, NULL, &asset, &e) != AMX_OK) {
        printf("  SKIP: %s: %s\n", path, e.message);
        return;
    }
    const amx_animation_set *set = amx_asset_animation_set(asset);
    const amx_skeleton *skeleton = amx_asset_skeleton(asset, 0);
    uint32_t n = amx_animation_set_animation_count(set), bones = amx_skeleton_bone_count(skeleton);
    uint32_t walk = 0, run = 0, survey = 0;
    CHECK_RESULT(amx_animation_set_find_animation(set, "Walk", &walk), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(set, "Run", &run), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(set, "Survey", &survey), AMX_OK);
    amx_pose_clip *clips[8] = {NULL};
    CHECK(n <= 8);
    for (uint32_t i = 0; i < n && i < 8; i++)
        CHECK_RESULT(amx_pose_clip_create(skeleton, amx_animation_set_animation(set, i), NULL, NULL, &clips[i], &e),
                     AMX_OK);
    amx_pose_character_playlist_desc d = {skeleton, set, (const amx_pose_clip *const *)clips, n, NULL};
    amx_pose_character *c = NULL;
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&d, NULL, &c), AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(bones, NULL, &w), AMX_OK);
    amx_mixer_desc md = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    amx_playlist pm, pc;
    memset(&pm, 0, sizeof pm);
    amx_playlist_init(&pm, set);
    CHECK_RESULT(amx_playlist_set_animation(&pm, 0, (int32_t)walk), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pm, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&pm, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pm, 1, (int32_t)survey), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pm, 1, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pm, 1, 0.3f), AMX_OK);
    memcpy(&pc, &pm, sizeof pm);
    pose_diff worst = {0.0, 0.0};
    for (int k = 0; k <= 300; k++) {
        double g = (double)k / 60.0;
        if (k == 60) { /* walk -> run over 1.5 s, run joins walk's group */
            for (int i = 0; i < 2; i++) {
                amx_playlist *pl = i ? &pc : &pm;
                uint32_t slot = 0;
                CHECK_RESULT(amx_playlist_transition(pl, run, g, 1.5f, AMX_WRAP_MODE_REPEAT, &slot), AMX_OK);
                CHECK_RESULT(amx_playlist_set_sync_group(pl, slot, 0), AMX_OK);
            }
        }
        CHECK_RESULT(amx_playlist_setup_mixer(&pm, mixer, g), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
        CHECK_RESULT(amx_playlist_evaluate(&pc, g, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        amx_pose_character_evaluate(c, w);
        compare_pose(inst, amx_pose_workspace_pose(w), &worst);
    }
    printf("Fox.glb character vs mixer over 301 frames: %.3g rad, %.3g relative\n", worst.rad, worst.rel);
    CHECK_MSG(worst.rad <= 2e-6, "rotation %.3g rad", worst.rad);
    CHECK_MSG(worst.rel <= 1e-6, "translation / scale %.3g relative", worst.rel);
    amx_mixer_free(mixer);
    amx_skeleton_instance_free(inst);
    amx_pose_workspace_free(w);
    amx_pose_character_free(c);
    for (uint32_t i = 0; i < 8; i++)
        amx_pose_clip_free(clips[i]);
    amx_asset_free(asset);
}

TEST_MAIN(TEST_ENTRY(real_file_character_matches_mixer))
