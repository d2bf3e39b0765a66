/* Round trips of real files (../shared/data): every glTF/GLB and BVH file is
 * (and, with Assimp, every FBX and COLLADA file) is imported, saved as .amx, loaded, saved as JSON, loaded, saved as .amx again.
 * The two .amx files must be byte-identical, the JSON text must survive its
 * own round trip, and every track of the final asset must sample bit-identically
 * to the imported one. Skips (with a message) when ../shared/data is absent. */
#include <stdio.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "animix/load.h"
#include "harness.h"

static amx_asset *import(const char *path, amx_error *err)
{
    amx_asset *asset = NULL;
    amx_result r = amx_asset_load_file(path, NULL, &asset, err);
    CHECK_MSG(r == AMX_OK, "%s: %s", path, err->message);
    return r == AMX_OK ? asset : NULL;
}

/* Every track of both sets at 20 times spread over the animation (and beyond). */
static void check_same_samples(const amx_asset *a, const amx_asset *b, const char *path)
{
    const amx_animation_set *sa = amx_asset_animation_set(a), *sb = amx_asset_animation_set(b);
    CHECK_EQ_INT(amx_animation_set_animation_count(sa), amx_animation_set_animation_count(sb));
    uint32_t mismatches = 0;
    for (uint32_t i = 0; i < amx_animation_set_animation_count(sa); i++) {
        const amx_animation *x = amx_animation_set_animation(sa, i), *y = amx_animation_set_animation(sb, i);
        float begin = amx_animation_begin(x), span = amx_animation_end(x) - begin;
        for (uint32_t k = 0; k < amx_animation_track_count(x); k++) {
            const amx_track *tx = amx_animation_track(x, k), *ty = amx_animation_track(y, k);
            for (int s = -2; s < 18; s++) {
                float t = begin + span * (float)s / 15.0f;
                amx_value vx, vy;
                memset(&vx, 0, sizeof vx);
                memset(&vy, 0, sizeof vy);
                amx_track_eval(tx, t, NULL, &vx);
                amx_track_eval(ty, t, NULL, &vy);
                if (!amx_value_equal(&vx, &vy))
                    mismatches++;
            }
        }
    }
    CHECK_MSG(mismatches == 0, "%s: %u samples differ after the round trip", path, mismatches);
}

static void round_trip(const char *path)
{
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_asset *imported = import(path, &err), *from_bin = NULL, *from_json = NULL;
    amx_buffer bin1, json1, json2, bin2;
    memset(&bin1, 0, sizeof bin1), memset(&bin2, 0, sizeof bin2);
    memset(&json1, 0, sizeof json1), memset(&json2, 0, sizeof json2);
    if (!imported)
        return;
    CHECK_RESULT(amx_asset_save_binary(imported, NULL, &bin1, &err), AMX_OK);
    CHECK_RESULT(amx_asset_load_binary(bin1.data, bin1.size, NULL, &from_bin, &err), AMX_OK);
    if (from_bin)
        CHECK_RESULT(amx_asset_save_json(from_bin, NULL, &json1, &err), AMX_OK);
    if (json1.data)
        CHECK_RESULT(amx_asset_load_json((const char *)json1.data, json1.size, NULL, &from_json, &err), AMX_OK);
    if (from_json) {
        CHECK_RESULT(amx_asset_save_binary(from_json, NULL, &bin2, &err), AMX_OK);
        CHECK_RESULT(amx_asset_save_json(from_json, NULL, &json2, &err), AMX_OK);
        CHECK_MSG(bin1.size == bin2.size && memcmp(bin1.data, bin2.data, bin1.size) == 0,
                  "%s: binary -> JSON -> binary changed the bytes", path);
        CHECK_MSG(json1.size == json2.size && memcmp(json1.data, json2.data, json1.size) == 0,
                  "%s: JSON -> binary -> JSON changed the text", path);
        check_same_samples(imported, from_json, path);
        check_same_samples(imported, from_bin, path);
    }
    printf("  %s: %zu bytes .amx, %zu bytes JSON\n", path, bin1.size, json1.size);
    amx_buffer_free(&bin1), amx_buffer_free(&bin2), amx_buffer_free(&json1), amx_buffer_free(&json2);
    amx_asset_free(imported), amx_asset_free(from_bin), amx_asset_free(from_json);
}

static void round_trip_entry(const char *path, const char *name, void *user)
{
    (void)name, (void)user;
    round_trip(path);
}

/* Runs round_trip on every file of data/<folder> with one of the suffixes. */
static void round_trip_folder(const char *folder, const char *suffix1, const char *suffix2)
{
    (void)amx_test_each_data_file(folder, suffix1, suffix2, round_trip_entry, NULL);
}

TEST(gltf_files_round_trip_exactly) { round_trip_folder("gltf", ".gltf", ".glb"); }

TEST(bvh_files_round_trip_exactly) { round_trip_folder("bvh", ".bvh", NULL); }

TEST(assimp_files_round_trip_exactly)
{
    if (!amx_assimp_available()) {
        amx_test_skip("built without Assimp");
        return;
    }
    round_trip_folder("fbx", ".fbx", NULL);
    round_trip_folder("collada", ".dae", NULL);
}

TEST_MAIN(TEST_ENTRY(gltf_files_round_trip_exactly), TEST_ENTRY(bvh_files_round_trip_exactly),
          TEST_ENTRY(assimp_files_round_trip_exactly))
