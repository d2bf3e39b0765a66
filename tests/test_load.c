/* amx_asset_load_file / amx_asset_load_memory (animix/load.h): every format
 * through the one call, read back as the same asset; the format's choices
 * (BVH name, glTF folder, the policy option, a .json holding glTF); the
 * failures with their codes and the path in the message. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "animix/load.h"
#include "harness.h"

/* A one-bone BVH: Hips with a Zrotation channel, 2 frames, 90 degrees at the second. */
static const char bvh_text[] = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
                               "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n"
                               "0 0 0\n90 0 0\n";

/* glTF: node N translated from (0,0,0) to (1,2,3) over a second; its 32-byte
 * buffer (times 0, 1; two vec3) base64-encoded or in "buf.bin". */
static const char gltf_head[] = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":32,\"uri\":\"";
static const char gltf_tail[] =
    "\"}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":24}],"
    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2},{\"bufferView\":1,"
    "\"componentType\":5126,\"type\":\"VEC3\",\"count\":2}],\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":"
    "\"A\",\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":"
    "\"translation\"}}]}]}";
static const float gltf_bin[8] = {0, 1, 0, 0, 0, 1, 2, 3};
static const char gltf_data_uri[] = "data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAQAAAQEA=";

static char tmp_dir[64];

static void write_file(const char *name, const void *data, size_t size)
{
    char path[160];
    snprintf(path, sizeof path, "%s/%s", tmp_dir, name);
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        CHECK(fwrite(data, 1, size, f) == size);
        fclose(f);
    }
}

static void write_gltf(const char *name, const char *uri)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s%s", gltf_head, uri, gltf_tail);
    write_file(name, text, strlen(text));
}

/* Loads tmp_dir/name through amx_asset_load_file; NULL (and a failed check) on failure. */
static amx_asset *load(const char *name, const amx_load_options *options, amx_test_allocator *ta)
{
    char path[160];
    snprintf(path, sizeof path, "%s/%s", tmp_dir, name);
    amx_load_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    o.allocator = &ta->allocator;
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    amx_result r = amx_asset_load_file(path, &o, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s: %s", name, amx_result_name(r), err.message);
    return r == AMX_OK ? asset : NULL;
}

static amx_vec3 pos_at(const amx_asset *asset, const char *anim, const char *track_name, float t)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t a = 0, k = 0;
    amx_vec3 v = {-99, -99, -99};
    if (amx_animation_set_find_animation(set, anim, &a) != AMX_OK)
        return v;
    const amx_animation *animation = amx_animation_set_animation(set, a);
    if (amx_animation_find_track(animation, track_name, &k) != AMX_OK)
        return v;
    amx_value value;
    if (amx_track_eval(amx_animation_track(animation, k), t, NULL, &value) == AMX_OK && value.type == AMX_TYPE_VEC3)
        v = value.as.v3;
    return v;
}

TEST(every_format_through_one_call)
{
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/amx_load_XXXXXX");
    CHECK(mkdtemp(tmp_dir) != NULL);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    /* glTF with a data URI, then its .amx, .json and .glb forms made by the writers. */
    write_gltf("a.gltf", gltf_data_uri);
    amx_asset *gltf = load("a.gltf", NULL, &ta);
    if (!gltf)
        return;
    amx_vec3 half = pos_at(gltf, "A", "N.pos", 0.5f);
    CHECK(half.x == 0.5f && half.y == 1.0f && half.z == 1.5f);
    amx_buffer bin = {0}, json = {0};
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_asset_save_binary(gltf, NULL, &bin, &err), AMX_OK);
    CHECK_RESULT(amx_asset_save_json(gltf, NULL, &json, &err), AMX_OK);
    write_file("a.amx", bin.data, bin.size);
    write_file("native.json", json.data, json.size);
    amx_buffer_free(&bin);
    amx_buffer_free(&json);
    amx_gltf_write_options glb_options;
    memset(&glb_options, 0, sizeof glb_options);
    glb_options.binary = true;
    CHECK_RESULT(amx_gltf_write(gltf, &glb_options, NULL, &bin, NULL, NULL, &err), AMX_OK);
    write_file("a.glb", bin.data, bin.size);
    amx_buffer_free(&bin);
    const char *const names[] = {"a.amx", "native.json", "a.glb"};
    for (int i = 0; i < 3; i++) {
        amx_asset *a = load(names[i], NULL, &ta);
        if (a) {
            amx_vec3 v = pos_at(a, "A", "N.pos", 0.5f);
            CHECK_MSG(v.x == 0.5f && v.y == 1.0f && v.z == 1.5f, "%s", names[i]);
            amx_asset_free(a);
        }
    }
    amx_asset_free(gltf);
    /* A .json holding a glTF document, and external buffers beside the file. */
    write_file("buf.bin", gltf_bin, sizeof gltf_bin);
    write_gltf("gltf.json", "buf.bin");
    write_gltf("external.gltf", "buf.bin");
    const char *const gltfs[] = {"gltf.json", "external.gltf"};
    for (int i = 0; i < 2; i++) {
        amx_asset *a = load(gltfs[i], NULL, &ta);
        if (a) {
            CHECK_MSG(pos_at(a, "A", "N.pos", 1.0f).z == 3.0f, "%s", gltfs[i]);
            amx_asset_free(a);
        }
    }
    /* BVH: named after the file's stem, or options->name. */
    write_file("01_01.bvh", bvh_text, sizeof bvh_text - 1);
    amx_asset *bvh = load("01_01.bvh", NULL, &ta);
    uint32_t index = 9;
    if (bvh) {
        CHECK_RESULT(amx_animation_set_find_animation(amx_asset_animation_set(bvh), "01_01", &index), AMX_OK);
        amx_asset_free(bvh);
    }
    amx_load_options named = {NULL, NULL, "walk", false, 0};
    bvh = load("01_01.bvh", &named, &ta);
    if (bvh) {
        CHECK_RESULT(amx_animation_set_find_animation(amx_asset_animation_set(bvh), "walk", &index), AMX_OK);
        amx_asset_free(bvh);
    }
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(failures_name_the_file)
{
    amx_asset *asset = (amx_asset *)&tmp_dir; /* a sentinel: must stay */
    amx_error err = {AMX_OK, ""};
    char path[160];
    write_file("notes.txt", "hello world\n", 12);
    snprintf(path, sizeof path, "%s/notes.txt", tmp_dir);
    CHECK_RESULT(amx_asset_load_file(path, NULL, &asset, &err), AMX_ERR_BAD_MAGIC);
    CHECK_MSG(strncmp(err.message, path, strlen(path)) == 0 && strstr(err.message, ": not a file animix reads"), "%s",
              err.message);
    write_file("empty.bvh", "", 0);
    snprintf(path, sizeof path, "%s/empty.bvh", tmp_dir);
    CHECK_RESULT(amx_asset_load_file(path, NULL, &asset, &err), AMX_ERR_TRUNCATED);
    snprintf(path, sizeof path, "%s/missing.glb", tmp_dir);
    CHECK_RESULT(amx_asset_load_file(path, NULL, &asset, &err), AMX_ERR_IO);
    CHECK(strstr(err.message, "missing.glb") != NULL);
    /* The policy reaches the glTF reader: "../" refused, then allowed. */
    char sub[160];
    snprintf(sub, sizeof sub, "%s/sub", tmp_dir);
    CHECK(mkdir(sub, 0700) == 0);
    write_gltf("sub/up.gltf", "../buf.bin");
    snprintf(path, sizeof path, "%s/sub/up.gltf", tmp_dir);
    CHECK_RESULT(amx_asset_load_file(path, NULL, &asset, &err), AMX_ERR_INVALID_DATA);
    CHECK(strstr(err.message, "leads outside the folder") != NULL);
    CHECK(asset == (amx_asset *)&tmp_dir);
    amx_load_options allow = {NULL, NULL, NULL, true, 0};
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    allow.allocator = &ta.allocator;
    amx_asset *up = load("sub/up.gltf", &allow, &ta);
    amx_asset_free(up);
    /* A file above max_file_size. */
    amx_load_options small = {NULL, NULL, NULL, false, 16};
    CHECK_RESULT(amx_asset_load_file(path, &small, &asset, &err), AMX_ERR_LIMIT);
    CHECK_RESULT(amx_asset_load_memory(NULL, 4, NULL, &asset, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_load_file(NULL, NULL, &asset, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(asset == (amx_asset *)&tmp_dir);
    CHECK_EQ_INT(ta.live_blocks, 0);
    const char *const files[] = {"a.gltf", "a.amx", "a.glb", "native.json", "buf.bin", "gltf.json", "external.gltf",
                                 "01_01.bvh", "notes.txt", "empty.bvh", "sub/up.gltf", "sub"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", tmp_dir, files[i]);
        remove(path);
    }
    remove(tmp_dir);
}

TEST_MAIN(TEST_ENTRY(every_format_through_one_call), TEST_ENTRY(failures_name_the_file))
