/* Base and io helpers: result codes, version, allocators, assets, files,
 * format detection. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "animix/animix.h"
#include "harness.h"

static const amx_result all_results[] = {
#define AMX_TEST_RESULT_(name, value, text) name,
    AMX_RESULT_LIST(AMX_TEST_RESULT_)
#undef AMX_TEST_RESULT_
};
#define RESULT_COUNT (sizeof all_results / sizeof all_results[0])

TEST(result_codes_have_distinct_strings_and_names)
{
    CHECK_EQ_INT(AMX_OK, 0);
    for (size_t i = 0; i < RESULT_COUNT; i++) {
        const char *text = amx_result_str(all_results[i]), *name = amx_result_name(all_results[i]);
        CHECK(text && text[0] && strcmp(text, "unknown result") != 0);
        CHECK(name && strncmp(name, "AMX_", 4) == 0);
        if (i > 0)
            CHECK_MSG((int)all_results[i] == -(int)i, "codes are dense and pinned: %s", name);
        for (size_t j = 0; j < i; j++) {
            CHECK(strcmp(text, amx_result_str(all_results[j])) != 0);
            CHECK(strcmp(name, amx_result_name(all_results[j])) != 0);
        }
    }
    CHECK_EQ_INT(AMX_RESULT_MIN_, all_results[RESULT_COUNT - 1]);
    CHECK(strcmp(amx_result_str((amx_result)-1000), "unknown result") == 0);
    CHECK(strcmp(amx_result_name((amx_result)5), "AMX_UNKNOWN") == 0);
}

TEST(version_macros_match_the_library)
{
    CHECK_EQ_INT(amx_version(), AMX_VERSION_MAJOR * 10000 + AMX_VERSION_MINOR * 100 + AMX_VERSION_PATCH);
    char expected[32];
    snprintf(expected, sizeof expected, "%d.%d.%d", AMX_VERSION_MAJOR, AMX_VERSION_MINOR, AMX_VERSION_PATCH);
    CHECK(strcmp(amx_version_string(), expected) == 0);
}

static amx_track *one_track(const amx_allocator *a)
{
    amx_value v = amx_value_float(1.0f);
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create_default(&v, a, &t), AMX_OK);
    return t;
}

/* A set holding one animation with one track, through allocator a. */
static amx_animation_set *tiny_set(const amx_allocator *a)
{
    const char *names[1] = {"x"};
    amx_track *tracks[1] = {one_track(a)};
    amx_animation_desc ad = {"clip", names, tracks, 1, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, a, &anim, NULL), AMX_OK);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, a, &set, NULL), AMX_OK);
    return set;
}

static amx_skeleton *tiny_skeleton(const amx_allocator *a)
{
    amx_bone_desc bone;
    memset(&bone, 0, sizeof bone);
    bone.name = "root";
    bone.parent = -1;
    amx_skeleton *sk = NULL;
    CHECK_RESULT(amx_skeleton_create(&bone, 1, a, &sk, NULL), AMX_OK);
    return sk;
}

TEST(partial_allocator_is_rejected)
{
    amx_allocator half = {0};
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    half.alloc = ta.allocator.alloc;
    half.user = &ta;
    amx_mixer *m = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, &half, &m), AMX_ERR_INVALID_ARGUMENT);
    CHECK(m == NULL);
    amx_value v = amx_value_float(0.0f);
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create_default(&v, &half, &t), AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(ta.attempts, 0);
}

TEST(asset_owns_its_set_and_skeletons)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_animation_set *set = tiny_set(&ta.allocator);
    amx_skeleton *sks[2] = {tiny_skeleton(&ta.allocator), tiny_skeleton(&ta.allocator)};
    const char *names[2] = {"body", "prop"};
    amx_asset_desc d = {set, sks, names, 2};
    amx_asset *asset = NULL;
    amx_error err;
    CHECK_RESULT(amx_asset_create(&d, &ta.allocator, &asset, &err), AMX_OK);
    CHECK(amx_asset_animation_set(asset) == set);
    CHECK_EQ_INT(amx_asset_skeleton_count(asset), 2);
    CHECK(amx_asset_skeleton(asset, 1) == sks[1]);
    CHECK(amx_asset_skeleton(asset, 2) == NULL);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), "body") == 0);
    uint32_t index = 99;
    CHECK_RESULT(amx_asset_find_skeleton(asset, "prop", &index), AMX_OK);
    CHECK_EQ_INT(index, 1);
    CHECK_RESULT(amx_asset_find_skeleton(asset, "nope", &index), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(index, 1);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
    amx_asset_free(NULL);
}

TEST(asset_validation_leaves_ownership_with_caller)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_animation_set *set = tiny_set(&ta.allocator);
    amx_skeleton *sks[2] = {tiny_skeleton(&ta.allocator), tiny_skeleton(&ta.allocator)};
    const char *same[2] = {"body", "body"}, *empty[2] = {"body", ""};
    amx_asset *asset = NULL;
    amx_error err;
    amx_asset_desc d = {set, sks, same, 2};
    CHECK_RESULT(amx_asset_create(&d, &ta.allocator, &asset, &err), AMX_ERR_DUPLICATE_NAME);
    CHECK(strstr(err.message, "body") != NULL);
    d.skeleton_names = empty;
    CHECK_RESULT(amx_asset_create(&d, &ta.allocator, &asset, &err), AMX_ERR_INVALID_ARGUMENT);
    d.set = NULL;
    CHECK_RESULT(amx_asset_create(&d, &ta.allocator, &asset, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(asset == NULL);
    /* allocation failures: every one reported, nothing taken */
    d.set = set;
    d.skeleton_names = (const char *[]){"a", "b"};
    amx_test_allocator fail;
    amx_test_allocator_init(&fail, 1);
    CHECK_RESULT(amx_asset_create(&d, &fail.allocator, &asset, &err), AMX_ERR_OUT_OF_MEMORY);
    CHECK_EQ_INT(fail.live_blocks, 0);
    amx_skeleton_free(sks[0]);
    amx_skeleton_free(sks[1]);
    amx_animation_set_free(set);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(read_file_reads_and_reports)
{
    char path[] = "/tmp/amx_test_read_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    const char content[] = "hello animix";
    CHECK(write(fd, content, sizeof content - 1) == (ssize_t)(sizeof content - 1));
    close(fd);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_buffer buf;
    memset(&buf, 0, sizeof buf);
    amx_error err;
    CHECK_RESULT(amx_read_file(path, 0, &ta.allocator, &buf, &err), AMX_OK);
    CHECK_EQ_INT(buf.size, sizeof content - 1);
    CHECK(buf.capacity > buf.size && ((const char *)buf.data)[buf.size] == 0);
    CHECK(memcmp(buf.data, content, buf.size) == 0);
    amx_buffer_free(&buf);
    CHECK(buf.data == NULL);
    CHECK_EQ_INT(ta.live_blocks, 0);
    /* limit, missing file, out of memory: codes and messages naming the path */
    CHECK_RESULT(amx_read_file(path, 4, &ta.allocator, &buf, &err), AMX_ERR_LIMIT);
    CHECK(strstr(err.message, path) != NULL);
    amx_test_allocator fail;
    amx_test_allocator_init(&fail, 1);
    CHECK_RESULT(amx_read_file(path, 0, &fail.allocator, &buf, &err), AMX_ERR_OUT_OF_MEMORY);
    unlink(path);
    CHECK_RESULT(amx_read_file(path, 0, &ta.allocator, &buf, &err), AMX_ERR_IO);
    CHECK(strstr(err.message, path) != NULL);
    CHECK(buf.data == NULL);
    CHECK_RESULT(amx_read_file("/tmp", 0, &ta.allocator, &buf, &err), AMX_ERR_IO);
    CHECK(strstr(err.message, "directory") != NULL);
    CHECK_EQ_INT(ta.live_blocks, 0);
    amx_buffer_free(NULL);
}

TEST(format_detection_by_content_then_name)
{
    CHECK_EQ_INT(amx_format_detect("AMX\0rest", 8, "x.json"), AMX_FORMAT_BINARY);
    CHECK_EQ_INT(amx_format_detect("glTF\2\0\0\0", 8, NULL), AMX_FORMAT_GLB);
    CHECK_EQ_INT(amx_format_detect("HIERARCHY\nROOT", 14, NULL), AMX_FORMAT_BVH);
    CHECK_EQ_INT(amx_format_detect("{}", 2, "scene.GLTF"), AMX_FORMAT_GLTF);
    CHECK_EQ_INT(amx_format_detect("{}", 2, "a/b/walk.json"), AMX_FORMAT_JSON);
    CHECK_EQ_INT(amx_format_detect("  \n{\"a\":1}", 10, NULL), AMX_FORMAT_JSON);
    CHECK_EQ_INT(amx_format_detect("xyz", 3, "file.bvh"), AMX_FORMAT_BVH);
    CHECK_EQ_INT(amx_format_detect("xyz", 3, "file.txt"), AMX_FORMAT_UNKNOWN);
    CHECK_EQ_INT(amx_format_detect(NULL, 0, NULL), AMX_FORMAT_UNKNOWN);
    CHECK_EQ_INT(amx_format_detect("AM", 2, NULL), AMX_FORMAT_UNKNOWN);
    CHECK(strcmp(amx_format_name(AMX_FORMAT_GLB), "glb") == 0);
    CHECK(strcmp(amx_format_name(AMX_FORMAT_COUNT), "unknown") == 0);
}

TEST_MAIN(TEST_ENTRY(result_codes_have_distinct_strings_and_names), TEST_ENTRY(version_macros_match_the_library),
          TEST_ENTRY(partial_allocator_is_rejected), TEST_ENTRY(asset_owns_its_set_and_skeletons),
          TEST_ENTRY(asset_validation_leaves_ownership_with_caller), TEST_ENTRY(read_file_reads_and_reports),
          TEST_ENTRY(format_detection_by_content_then_name))
