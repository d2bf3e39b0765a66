/* glTF importer on hand-made documents: interpolation values computed by
 * hand, byteStride, normalised integers, sparse accessors, names, skins,
 * external buffers, GLB. Bad input and allocation failures are in
 * test_gltf_errors.c, the real files in test_gltf_data.c. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir */
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <unistd.h> /* symlink, alarm */

#include "test_gltf_common.h"

static const float T01[] = {0.0f, 1.0f};
static const float T02[] = {0.0f, 2.0f};

/* Hermite basis on [0, 1]. */
static double hermite(double v0, double m0, double v1, double m1, double d, double s)
{
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * d * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * d * m1;
}

static amx_vec3 eval_vec3(const amx_asset *asset, const char *anim, const char *name, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    bool found = eval_channel(asset, anim, name, t, &v);
    CHECK_MSG(found && v.type == AMX_TYPE_VEC3, "no vec3 track %s in %s", name, anim);
    return found ? v.as.v3 : amx_vec3_make(NAN, NAN, NAN);
}

static amx_quat eval_quat(const amx_asset *asset, const char *anim, const char *name, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    bool found = eval_channel(asset, anim, name, t, &v);
    CHECK_MSG(found && v.type == AMX_TYPE_QUAT, "no quat track %s in %s", name, anim);
    return found ? v.as.q : amx_quat_make(NAN, NAN, NAN, NAN);
}

static float eval_float(const amx_asset *asset, const char *anim, const char *name, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    bool found = eval_channel(asset, anim, name, t, &v);
    CHECK_MSG(found && v.type == AMX_TYPE_FLOAT, "no float track %s in %s", name, anim);
    return found ? v.as.f : NAN;
}

static const amx_track *find_track(const amx_asset *asset, const char *anim, const char *name)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t a, c;
    if (amx_animation_set_find_animation(set, anim, &a) != AMX_OK ||
        amx_animation_set_find_channel(set, name, &c) != AMX_OK)
        return NULL;
    return amx_animation_set_track(set, a, c);
}

static int track_kind(const amx_asset *asset, const char *anim, const char *name)
{
    const amx_track *track = find_track(asset, anim, name);
    return track ? (int)amx_track_get_kind(track) : -1;
}

/* ---- interpolation ---- */

static char *interpolation_doc(void)
{
    static doc_builder b;
    doc_init(&b);
    static const float lin[] = {0, 0, 0, 1, 2, 3};
    /* CUBICSPLINE keys: in-tangent, value, out-tangent. */
    static const float cub0[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
    static const float cub1[] = {0, 0, 0, 0, 0, 0, 2, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0};
    int in01 = doc_floats(&b, T01, 2, "SCALAR", 1), in02 = doc_floats(&b, T02, 2, "SCALAR", 1);
    int o_lin = doc_floats(&b, lin, 2, "VEC3", 3), o_cub0 = doc_floats(&b, cub0, 6, "VEC3", 3);
    int o_cub1 = doc_floats(&b, cub1, 6, "VEC3", 3);
    char rest[2048];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"Lin\"},{\"name\":\"Step\"},{\"name\":\"Cub0\"},{\"name\":\"Cub1\"}],"
             "\"animations\":[{\"name\":\"A\",\"samplers\":["
             "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}],\"channels\":["
             "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
             "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"translation\"}},"
             "{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"translation\"}},"
             "{\"sampler\":3,\"target\":{\"node\":3,\"path\":\"translation\"}}]}]",
             in01, o_lin, in01, o_lin, in01, o_cub0, in02, o_cub1);
    return doc_gltf(&b, rest);
}

TEST(gltf_step_linear_cubic_by_hand)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    char *json = interpolation_doc();
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    CHECK_EQ_INT(track_kind(asset, "A", "Lin.pos"), AMX_TRACK_KIND_LINEAR);
    CHECK_EQ_INT(track_kind(asset, "A", "Step.pos"), AMX_TRACK_KIND_CONSTANT);
    CHECK_EQ_INT(track_kind(asset, "A", "Cub0.pos"), AMX_TRACK_KIND_BEZIER);
    const amx_track *lin = find_track(asset, "A", "Lin.pos");
    CHECK(lin && !amx_track_loops(lin));
    amx_vec3 v = eval_vec3(asset, "A", "Lin.pos", 0.25f);
    CHECK_NEAR(v.x, 0.25, 1e-6);
    CHECK_NEAR(v.y, 0.5, 1e-6);
    CHECK_NEAR(v.z, 0.75, 1e-6);
    CHECK_NEAR(eval_vec3(asset, "A", "Lin.pos", -1.0f).z, 0.0, 0.0); /* clamped before the keys */
    CHECK_NEAR(eval_vec3(asset, "A", "Lin.pos", 7.0f).z, 3.0, 0.0);  /* and after */
    CHECK_NEAR(eval_vec3(asset, "A", "Step.pos", 0.999f).y, 0.0, 0.0);
    CHECK_NEAR(eval_vec3(asset, "A", "Step.pos", 1.0f).y, 2.0, 0.0);
    for (int i = 0; i <= 10; i++) {
        double t = i / 10.0;
        /* zero tangents: x(t) = 3t^2 - 2t^3 */
        CHECK_NEAR(eval_vec3(asset, "A", "Cub0.pos", (float)t).x, 3 * t * t - 2 * t * t * t, 1e-6);
        /* tangents scaled by the segment duration d = 2: out_0 = 2, in_1 = -1 */
        CHECK_NEAR(eval_vec3(asset, "A", "Cub1.pos", (float)(2 * t)).x, hermite(0, 2, 1, -1, 2, t), 1e-5);
    }
    CHECK_NEAR(eval_vec3(asset, "A", "Cub1.pos", 1.0f).x, 1.25, 1e-6);
    const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    CHECK_NEAR(amx_animation_end(anim), 2.0, 0.0);
    CHECK(!amx_animation_loops(anim));
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_rotation_slerp_and_cubic)
{
    doc_builder b;
    doc_init(&b);
    const float h = 0.70710678f;
    const float rot[] = {0, 0, 0, 1, 0, 0, h, h};
    const float rot_far[] = {0, 0, 0, 1, 0, 0, -h, -h}; /* same rotation, other hemisphere */
    const float rot_cub[] = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0};
    int in = doc_floats(&b, T01, 2, "SCALAR", 1), o1 = doc_floats(&b, rot, 2, "VEC4", 4);
    int o2 = doc_floats(&b, rot_far, 2, "VEC4", 4), o3 = doc_floats(&b, rot_cub, 6, "VEC4", 4);
    char rest[1024];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"R\"},{\"name\":\"F\"},{\"name\":\"C\"}],\"animations\":[{\"name\":\"A\","
             "\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}],\"channels\":["
             "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}},"
             "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
             "{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"rotation\"}}]}]",
             in, o1, in, o2, in, o3);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    double s8 = sin((double)AMX_PI / 8), c8 = cos((double)AMX_PI / 8);
    amx_quat q = eval_quat(asset, "A", "R.rotquat", 0.5f);
    CHECK_NEAR(q.z, s8, 1e-6);
    CHECK_NEAR(q.w, c8, 1e-6);
    q = amx_quat_align(eval_quat(asset, "A", "F.rotquat", 0.5f), amx_quat_identity());
    CHECK_NEAR(q.z, s8, 1e-6); /* shortest arc: 45 degrees, not 225 */
    CHECK_NEAR(q.w, c8, 1e-6);
    for (int i = 0; i <= 8; i++) {
        double t = i / 8.0, k = 3 * t * t - 2 * t * t * t;
        double z = k * (double)h, w = (1 - k) + k * (double)h, n = sqrt(z * z + w * w);
        q = eval_quat(asset, "A", "C.rotquat", (float)t);
        CHECK_NEAR(q.z, z / n, 1e-6); /* component-wise cubic, then normalised */
        CHECK_NEAR(q.w, w / n, 1e-6);
    }
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* ---- accessors ---- */

TEST(gltf_byte_stride_interleaved)
{
    doc_builder b;
    doc_init(&b);
    /* Each 16-byte element: x, y, z, t. Times at byteOffset 12, values at 0. */
    const float data[] = {1, 2, 3, 0.0f, 4, 5, 6, 0.5f, 7, 8, 9, 2.0f};
    int view = doc_view(&b, data, sizeof data, 16);
    int times = doc_accessor(&b, view, 12, 5126, "SCALAR", 3, "");
    int values = doc_accessor(&b, view, 0, 5126, "VEC3", 3, "");
    char rest[512];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d,\"interpolation\":\"STEP\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,"
             "\"path\":\"scale\"}}]}]",
             times, values);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    const amx_track *track = find_track(asset, "A", "N.scale");
    CHECK(track && amx_track_key_count(track) == 3);
    if (track) {
        CHECK_NEAR(amx_track_key_time(track, 1), 0.5, 0.0);
        CHECK_NEAR(amx_track_key_time(track, 2), 2.0, 0.0);
    }
    amx_vec3 v = eval_vec3(asset, "A", "N.scale", 0.5f);
    CHECK(v.x == 4.0f && v.y == 5.0f && v.z == 6.0f);
    v = eval_vec3(asset, "A", "N.scale", 2.0f);
    CHECK(v.x == 7.0f && v.y == 8.0f && v.z == 9.0f);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_normalized_integers)
{
    doc_builder b;
    doc_init(&b);
    const float times[] = {0, 1, 2};
    const uint16_t us[] = {0, 65535, 32768};
    const int8_t sb[] = {-128, -127, 127};
    const uint8_t ub[] = {0, 255, 128};
    const int16_t ss[] = {-32768, 0, 32767};
    const uint8_t quant[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};    /* translation, not normalised */
    const int16_t rot[] = {0, 0, 0, 32767, 0, 0, 32767, 0, 0, 0, -32768, 0}; /* identity, 180 z, 180 z */
    int in = doc_floats(&b, times, 3, "SCALAR", 1);
    const char *norm = ",\"normalized\":true";
    int a_us = doc_accessor(&b, doc_view(&b, us, sizeof us, 0), 0, 5123, "SCALAR", 3, norm);
    int a_sb = doc_accessor(&b, doc_view(&b, sb, sizeof sb, 0), 0, 5120, "SCALAR", 3, norm);
    int a_ub = doc_accessor(&b, doc_view(&b, ub, sizeof ub, 0), 0, 5121, "SCALAR", 3, norm);
    int a_ss = doc_accessor(&b, doc_view(&b, ss, sizeof ss, 0), 0, 5122, "SCALAR", 3, norm);
    int a_q = doc_accessor(&b, doc_view(&b, quant, sizeof quant, 0), 0, 5121, "VEC3", 3, "");
    int a_r = doc_accessor(&b, doc_view(&b, rot, sizeof rot, 0), 0, 5122, "VEC4", 3, norm);
    char rest[2048];
    snprintf(rest, sizeof rest,
             "\"meshes\":[{\"weights\":[0]}],\"nodes\":[{\"name\":\"US\",\"mesh\":0},{\"name\":\"SB\",\"mesh\":0},"
             "{\"name\":\"UB\",\"mesh\":0},{\"name\":\"SS\",\"mesh\":0}],"
             "\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"}],\"channels\":["
             "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}},"
             "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"weights\"}},"
             "{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"weights\"}},"
             "{\"sampler\":3,\"target\":{\"node\":3,\"path\":\"weights\"}},"
             "{\"sampler\":4,\"target\":{\"node\":0,\"path\":\"translation\"}},"
             "{\"sampler\":5,\"target\":{\"node\":0,\"path\":\"rotation\"}}]}]",
             in, a_us, in, a_sb, in, a_ub, in, a_ss, in, a_q, in, a_r);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    CHECK(eval_float(asset, "A", "US.morph0", 0) == 0.0f);
    CHECK(eval_float(asset, "A", "US.morph0", 1) == 1.0f); /* 65535 -> 1.0 */
    CHECK_NEAR(eval_float(asset, "A", "US.morph0", 2), 32768.0 / 65535.0, 1e-7);
    CHECK(eval_float(asset, "A", "SB.morph0", 0) == -1.0f); /* -128 -> max(-128/127, -1) = -1 */
    CHECK(eval_float(asset, "A", "SB.morph0", 1) == -1.0f);
    CHECK(eval_float(asset, "A", "SB.morph0", 2) == 1.0f);
    CHECK(eval_float(asset, "A", "UB.morph0", 1) == 1.0f);
    CHECK_NEAR(eval_float(asset, "A", "UB.morph0", 2), 128.0 / 255.0, 1e-7);
    CHECK(eval_float(asset, "A", "SS.morph0", 0) == -1.0f);
    CHECK(eval_float(asset, "A", "SS.morph0", 1) == 0.0f);
    CHECK(eval_float(asset, "A", "SS.morph0", 2) == 1.0f);
    amx_vec3 p = eval_vec3(asset, "A", "US.pos", 1);
    CHECK(p.x == 4.0f && p.y == 5.0f && p.z == 6.0f); /* KHR_mesh_quantization integers */
    amx_quat q = eval_quat(asset, "A", "US.rotquat", 0);
    CHECK(q.w == 1.0f && q.z == 0.0f);
    q = eval_quat(asset, "A", "US.rotquat", 2); /* (0, 0, -32768) -> z = -1 */
    CHECK_MSG(fabsf(q.z) == 1.0f && q.w == 0.0f, "%g %g %g %g", (double)q.x, (double)q.y, (double)q.z, (double)q.w);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* Output of 4 vec3 keys, all (1, 1, 1), with sparse substitutions. */
static char *sparse_doc(int index_type, const void *indices, size_t index_bytes, bool dense)
{
    static doc_builder b;
    doc_init(&b);
    const float times[] = {0, 1, 2, 3};
    const float ones[] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    const float subst[] = {5, 5, 5, 7, 7, 7};
    int in = doc_floats(&b, times, 4, "SCALAR", 1);
    int base = dense ? doc_view(&b, ones, sizeof ones, 0) : -1;
    int iv = doc_view(&b, indices, index_bytes, 0), vv = doc_view(&b, subst, sizeof subst, 0);
    char sparse[256];
    snprintf(sparse, sizeof sparse,
             ",\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":%d,\"componentType\":%d},"
             "\"values\":{\"bufferView\":%d}}",
             iv, index_type, vv);
    int out = doc_accessor(&b, base, 0, 5126, "VEC3", 4, sparse);
    char rest[512];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d,\"interpolation\":\"STEP\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,"
             "\"path\":\"translation\"}}]}]",
             in, out);
    return doc_gltf(&b, rest);
}

TEST(gltf_sparse_accessors)
{
    const uint8_t idx8[] = {1, 3};
    const uint16_t idx16[] = {0, 2};
    const uint32_t idx32[] = {2, 3};
    struct {
        int type;
        const void *idx;
        size_t bytes;
        bool dense;
        float expect[4];
    } cases[] = {
        {5121, idx8, sizeof idx8, true, {1, 5, 1, 7}},
        {5123, idx16, sizeof idx16, false, {5, 0, 7, 0}}, /* no bufferView: zeros + substitutions */
        {5125, idx32, sizeof idx32, true, {1, 1, 5, 7}},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char *json = sparse_doc(cases[c].type, cases[c].idx, cases[c].bytes, cases[c].dense);
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *asset = LOAD_OK(json, &ta);
        free(json);
        if (!asset)
            continue;
        for (int k = 0; k < 4; k++) {
            amx_vec3 v = eval_vec3(asset, "A", "N.pos", (float)k);
            CHECK_MSG(v.x == cases[c].expect[k] && v.z == cases[c].expect[k], "case %zu key %d: %g", c, k,
                      (double)v.x);
        }
        amx_asset_free(asset);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    /* A sparse index out of range, then indices not increasing. */
    const uint8_t bad_range[] = {1, 4}, bad_order[] = {3, 1};
    char *json = sparse_doc(5121, bad_range, 2, true);
    EXPECT_FAIL(json, AMX_ERR_INDEX_RANGE, "sparse index 4");
    free(json);
    json = sparse_doc(5121, bad_order, 2, true);
    EXPECT_FAIL(json, AMX_ERR_INVALID_DATA, "strictly increasing");
    free(json);
    json = sparse_doc(5120, idx8, 2, true); /* signed index type */
    EXPECT_FAIL(json, AMX_ERR_INVALID_DATA, "sparse indices");
    free(json);
}

/* ---- names ---- */

static bool has_channel(const amx_asset *asset, const char *name)
{
    uint32_t c;
    return amx_animation_set_find_channel(amx_asset_animation_set(asset), name, &c) == AMX_OK;
}

TEST(gltf_node_and_animation_names)
{
    doc_builder b;
    doc_init(&b);
    const float v[] = {0, 0, 0, 1, 1, 1};
    int in = doc_floats(&b, T01, 2, "SCALAR", 1), out = doc_floats(&b, v, 2, "VEC3", 3);
    char sampler[64], channels[1024] = "";
    snprintf(sampler, sizeof sampler, "{\"input\":%d,\"output\":%d}", in, out);
    for (int n = 0; n < 7; n++)
        doc_append(channels, "%s{\"sampler\":0,\"target\":{\"node\":%d,\"path\":\"translation\"}}", n ? "," : "", n);
    char rest[4096];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"A\"},{},{\"name\":\"A\"},{\"name\":\"B\"},{\"name\":\"\"},"
             "{\"name\":\"node6\"},{}],"
             "\"animations\":[{\"name\":\"Run\",\"samplers\":[%s],\"channels\":[%s]},"
             "{\"name\":\"Run\",\"samplers\":[%s],\"channels\":[%s]},{\"samplers\":[%s],\"channels\":[%s]}]",
             sampler, channels, sampler, channels, sampler, channels);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    /* amx_gltf_node_names gives the same names, in node order, NUL after each */
    static const char listed[] = "A#0\0node1\0A#2\0B\0node4\0node6#5\0node6#6\0";
    amx_buffer names = {0};
    uint32_t count = 0;
    CHECK_RESULT(amx_gltf_node_names(json, strlen(json), &ta.allocator, &names, &count, NULL), AMX_OK);
    CHECK_EQ_INT(count, 7);
    CHECK(names.size == sizeof listed - 1 && memcmp(names.data, listed, sizeof listed - 1) == 0);
    amx_buffer_free(&names);
    CHECK_RESULT(amx_gltf_node_names("{", 1, NULL, &names, &count, NULL), AMX_ERR_PARSE);
    CHECK_RESULT(amx_gltf_node_names(json, strlen(json), NULL, NULL, &count, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    static const char *const expected[] = {"A#0.pos", "node1.pos", "A#2.pos", "B.pos", "node4.pos",
                                           "node6#5.pos", "node6#6.pos"};
    for (int i = 0; i < 7; i++)
        CHECK_MSG(has_channel(asset, expected[i]), "no channel %s", expected[i]);
    CHECK(!has_channel(asset, "A.pos"));
    const amx_animation_set *set = amx_asset_animation_set(asset);
    CHECK_EQ_INT(amx_animation_set_animation_count(set), 3);
    CHECK_EQ_INT(amx_animation_set_channel_count(set), 7);
    uint32_t index = 99;
    CHECK_RESULT(amx_animation_set_find_animation(set, "Run#0", &index), AMX_OK);
    CHECK_EQ_INT(index, 0);
    CHECK_RESULT(amx_animation_set_find_animation(set, "Run#1", &index), AMX_OK);
    CHECK_EQ_INT(index, 1);
    CHECK_RESULT(amx_animation_set_find_animation(set, "animation2", &index), AMX_OK);
    CHECK_EQ_INT(index, 2);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_morph_weights_targets)
{
    doc_builder b;
    doc_init(&b);
    /* 2 keys x 3 targets; the mesh declares 3 targets. */
    const float w[] = {0, 0.5f, 1, 1, 0.25f, 0};
    const float wc[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 0, 0}; /* CUBICSPLINE, 2 targets from the mesh's weights */
    int in = doc_floats(&b, T01, 2, "SCALAR", 1), out = doc_floats(&b, w, 6, "SCALAR", 1);
    int outc = doc_floats(&b, wc, 12, "SCALAR", 1);
    char rest[1024];
    snprintf(rest, sizeof rest,
             "\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[{},{},{}]}]},{\"weights\":[0,0]}],"
             "\"nodes\":[{\"name\":\"M\",\"mesh\":0},{\"name\":\"K\",\"mesh\":1}],\"animations\":[{\"name\":\"A\",\"samplers\":["
             "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}],"
             "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}},"
             "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"weights\"}}]}]",
             in, out, in, outc);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    CHECK_NEAR(eval_float(asset, "A", "M.morph0", 0.5f), 0.5, 1e-6);
    CHECK_NEAR(eval_float(asset, "A", "M.morph1", 0.5f), 0.375, 1e-6);
    CHECK_NEAR(eval_float(asset, "A", "M.morph2", 0.5f), 0.5, 1e-6);
    CHECK(!has_channel(asset, "M.morph3"));
    CHECK_NEAR(eval_float(asset, "A", "K.morph0", 0.5f), 0.5, 1e-6); /* 3s^2 - 2s^3 at 0.5 */
    CHECK_NEAR(eval_float(asset, "A", "K.morph1", 0.5f), 1.0, 1e-6);
    CHECK(!has_channel(asset, "K.morph2"));
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* ---- documents without animations ---- */

TEST(gltf_no_animations)
{
    static const char *const docs[] = {
        "{\"asset\":{\"version\":\"2.0\"}}",
        "\xEF\xBB\xBF  {\"asset\":{\"version\":\"2.1\",\"generator\":\"x\"},\"nodes\":[{\"name\":\"a\"},{}],"
        "\"scenes\":[{\"nodes\":[0,1]}],\"animations\":[]}",
    };
    for (size_t i = 0; i < 2; i++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *asset = LOAD_OK(docs[i], &ta);
        if (!asset)
            continue;
        CHECK_EQ_INT(amx_animation_set_animation_count(amx_asset_animation_set(asset)), 0);
        CHECK_EQ_INT(amx_animation_set_channel_count(amx_asset_animation_set(asset)), 0);
        CHECK_EQ_INT(amx_asset_skeleton_count(asset), 0);
        amx_asset_free(asset);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
}

TEST(gltf_channels_skipped)
{
    doc_builder b;
    doc_init(&b);
    const float v[] = {0, 0, 0, 1, 1, 1};
    int in = doc_floats(&b, T01, 2, "SCALAR", 1), out = doc_floats(&b, v, 2, "VEC3", 3);
    char rest[1024];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"path\":\"translation\"}},"
             "{\"sampler\":0,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
             "{\"pointer\":\"/nodes/0/translation\"}}}},{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]",
             in, out);
    char *json = doc_gltf(&b, rest);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    const amx_animation *anim = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
    CHECK_EQ_INT(amx_animation_track_count(anim), 1);
    CHECK(has_channel(asset, "N.scale"));
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* ---- skins ---- */

static amx_mat34 test_matrix(int k)
{
    amx_mat34 m = amx_mat34_identity();
    m.m[9] = (float)k;
    m.m[10] = (float)(10 * k);
    m.m[11] = -1.0f;
    return m;
}

static char *skin_doc(const char *skins)
{
    static doc_builder b;
    doc_init(&b);
    float ibm[3 * 16];
    for (int k = 0; k < 3; k++) {
        amx_mat34 t = test_matrix(k + 1);
        amx_mat44 m = amx_mat44_from_mat34(&t);
        memcpy(ibm + 16 * k, m.m, sizeof m.m);
    }
    int acc = doc_floats(&b, ibm, 3, "MAT4", 16);
    char rest[2048];
    /* Armature(0) -> Hips(1) -> Mid(2) -> Spine(3) -> Head(4); Mirror(5) under Hips. */
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"Armature\",\"children\":[1]},"
             "{\"name\":\"Hips\",\"children\":[2,5],\"translation\":[0,1,0]},"
             "{\"name\":\"Mid\",\"children\":[3]},{\"name\":\"Spine\",\"children\":[4],\"rotation\":[0,0,1,0]},"
             "{\"name\":\"Head\",\"matrix\":[0,2,0,0, -2,0,0,0, 0,0,2,0, 0,1,0,1]},"
             "{\"name\":\"Mirror\",\"matrix\":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 3,0,0,1]}],"
             "\"skins\":[%s]",
             skins);
    (void)acc; /* accessor 0 */
    return doc_gltf(&b, rest);
}

TEST(gltf_skin_to_skeleton)
{
    char *json = skin_doc("{\"joints\":[4,3,1],\"inverseBindMatrices\":0},{\"name\":\"Rig\",\"joints\":[1,5]},"
                          "{\"name\":\"Rig\",\"joints\":[3]}");
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    free(json);
    if (!asset)
        return;
    CHECK_EQ_INT(amx_asset_skeleton_count(asset), 3);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), "skin0") == 0);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 1), "Rig#1") == 0);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 2), "Rig#2") == 0);
    const amx_skeleton *sk = amx_asset_skeleton(asset, 0);
    CHECK_EQ_INT(amx_skeleton_bone_count(sk), 3);
    static const char *const names[] = {"Hips", "Spine", "Head"};
    static const int parents[] = {-1, 0, 1};
    static const int ibm_of[] = {3, 2, 1}; /* joints [4,3,1]: Hips is joint 2 -> matrix 3 */
    for (uint32_t i = 0; i < 3 && amx_skeleton_bone_count(sk) == 3; i++) {
        amx_bone_desc bone;
        amx_skeleton_bone(sk, i, &bone);
        CHECK_MSG(strcmp(bone.name, names[i]) == 0, "bone %u is %s", i, bone.name);
        CHECK_EQ_INT(bone.parent, parents[i]);
        amx_mat34 expect = test_matrix(ibm_of[i]);
        CHECK_MSG(bone.inverse_bind && amx_mat34_near(bone.inverse_bind, &expect, 0.0f), "bone %u inverse bind", i);
    }
    amx_bone_desc head, spine, hips;
    amx_skeleton_bone(sk, 0, &hips);
    amx_skeleton_bone(sk, 1, &spine);
    amx_skeleton_bone(sk, 2, &head);
    CHECK(hips.pos.y == 1.0f);
    CHECK(spine.rot.z == 1.0f);
    /* Head: 90 degrees about z, uniform scale 2, translation (0, 1, 0). */
    CHECK_NEAR(head.pos.y, 1.0, 0.0);
    CHECK_NEAR(head.scale.x, 2.0, 1e-6);
    CHECK_NEAR(head.scale.z, 2.0, 1e-6);
    CHECK_NEAR(fabsf(head.rot.z), sqrt(0.5), 1e-6);
    CHECK_NEAR(fabsf(head.rot.w), sqrt(0.5), 1e-6);
    /* Rig#1: Hips and Mirror; the mirror decomposes to a negative z scale. */
    const amx_skeleton *rig = amx_asset_skeleton(asset, 1);
    amx_bone_desc mirror;
    amx_skeleton_bone(rig, 1, &mirror);
    CHECK_EQ_INT(mirror.parent, 0);
    amx_mat34 rebuilt = amx_mat34_from_trs(mirror.pos, mirror.rot, mirror.scale);
    amx_mat34 original = amx_mat34_identity();
    original.m[0] = -1.0f;
    original.m[9] = 3.0f;
    CHECK(amx_mat34_near(&rebuilt, &original, 1e-6f));
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(gltf_skin_errors)
{
    char *json = skin_doc("{\"joints\":[1,3,1]}");
    EXPECT_FAIL(json, AMX_ERR_INVALID_DATA, "listed twice");
    free(json);
    json = skin_doc("{\"joints\":[1,3,4,5],\"inverseBindMatrices\":0}");
    EXPECT_FAIL(json, AMX_ERR_INVALID_DATA, "3 matrices for 4 joints");
    free(json);
    json = skin_doc("{\"joints\":[]}");
    EXPECT_FAIL(json, AMX_ERR_INVALID_DATA, "skin 0");
    free(json);
    json = skin_doc("{\"joints\":[9]}");
    EXPECT_FAIL(json, AMX_ERR_INDEX_RANGE, "skin 0 joints[0]");
    free(json);
    json = skin_doc("{\"joints\":[1],\"inverseBindMatrices\":4}");
    EXPECT_FAIL(json, AMX_ERR_INDEX_RANGE, "inverseBindMatrices");
    free(json);
    /* glTF's hierarchy rules: joints with a common root; skin.skeleton an
     * ancestor (or one) of every joint. Preorder of skin_doc: Armature 0,
     * Hips 1, Mid 2, Spine 3, Head 4, Mirror 5 (Spine's subtree: Spine, Head). */
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[1]},{},{}],"
                "\"skins\":[{\"joints\":[1,2]}]}",
                AMX_ERR_INVALID_DATA, "skin 0: joints 0 and 1 (nodes 1 and 2) have no common root");
    static const struct {
        const char *skin, *message; /* NULL: loads */
    } skeletons[] = {
        {"{\"joints\":[3,4],\"skeleton\":0}", NULL},  /* Armature: an ancestor, no joint */
        {"{\"joints\":[3,4],\"skeleton\":3}", NULL},  /* the first joint itself */
        {"{\"joints\":[3,5],\"skeleton\":1}", NULL},  /* Hips holds Spine and Mirror */
        {"{\"joints\":[3,4],\"skeleton\":5}", "skeleton node 5 is not an ancestor of joint 0 (node 3)"},
        {"{\"joints\":[4,1],\"skeleton\":3}", "skeleton node 3 is not an ancestor of joint 1 (node 1)"},
        {"{\"joints\":[3,5],\"skeleton\":3}", "skeleton node 3 is not an ancestor of joint 1 (node 5)"},
        {"{\"joints\":[3],\"skeleton\":9}", "skeleton"},
    };
    for (size_t i = 0; i < sizeof skeletons / sizeof skeletons[0]; i++) {
        json = skin_doc(skeletons[i].skin);
        if (skeletons[i].message) {
            EXPECT_FAIL(json, i + 1 < sizeof skeletons / sizeof skeletons[0] ? AMX_ERR_INVALID_DATA : AMX_ERR_INDEX_RANGE,
                        skeletons[i].message);
        } else {
            amx_test_allocator ta;
            amx_test_allocator_init(&ta, 0);
            amx_asset_free(LOAD_OK(json, &ta));
        }
        free(json);
    }
}

/* ---- external buffers ---- */

typedef struct reader {
    amx_test_allocator *ta;
    const unsigned char *bin;
    size_t size;
    int calls;
    char last_uri[128];
    amx_result fail_with;
    size_t last_length;
} reader;

static amx_result read_cb(void *user, const char *uri, size_t byte_length, amx_buffer *out)
{
    reader *r = (reader *)user;
    r->calls++;
    snprintf(r->last_uri, sizeof r->last_uri, "%s", uri);
    r->last_length = byte_length;
    if (r->fail_with != AMX_OK)
        return r->fail_with;
    void *p = r->ta->allocator.alloc(r->ta->allocator.user, r->size, 16);
    if (!p)
        return AMX_ERR_OUT_OF_MEMORY;
    memcpy(p, r->bin, r->size);
    out->data = p;
    out->size = r->size;
    out->capacity = r->size;
    out->allocator = r->ta->allocator;
    return AMX_OK;
}

static char *external_doc(doc_builder *b, const char *uri)
{
    doc_init(b);
    const float v[] = {0, 0, 0, 2, 4, 6};
    int in = doc_floats(b, T01, 2, "SCALAR", 1), out = doc_floats(b, v, 2, "VEC3", 3);
    char buffer[256], rest[512];
    snprintf(buffer, sizeof buffer, "{\"byteLength\":%zu,\"uri\":\"%s\"}", b->bin_size, uri);
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
             in, out);
    return doc_json(b, buffer, rest);
}

TEST(gltf_external_buffer_read_file)
{
    static doc_builder b;
    char *json = external_doc(&b, "sub/my%20data.bin");
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    reader rd = {&ta, b.bin, b.bin_size, 0, "", AMX_OK, 0};
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.read_file = read_cb;
    opt.user = &rd;
    amx_asset *asset = load_ok(json, strlen(json), &opt, &ta, __LINE__);
    CHECK_EQ_INT(rd.calls, 1);
    CHECK(strcmp(rd.last_uri, "sub/my data.bin") == 0); /* percent-decoded */
    CHECK_EQ_INT((long long)rd.last_length, (long long)b.bin_size); /* the buffer's byteLength */
    if (asset) {
        CHECK(eval_vec3(asset, "A", "N.pos", 0.5f).z == 3.0f);
        amx_asset_free(asset);
    }
    CHECK_EQ_INT(ta.live_blocks, 0);
    /* The reader's failure code comes back with the buffer named. */
    rd.fail_with = AMX_ERR_IO;
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_IO, "buffer 0", __LINE__);
    /* A file shorter than byteLength. */
    rd.fail_with = AMX_OK;
    rd.size = b.bin_size - 1;
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_INVALID_DATA, "byteLength", __LINE__);
    /* Neither base_dir nor read_file. */
    expect_failure_opts(json, strlen(json), NULL, AMX_ERR_IO, "base_dir", __LINE__);
    free(json);
}

TEST(gltf_external_buffer_files)
{
    char dir[64] = "/tmp/amx_gltf_XXXXXX", sub[300], bin_path[400], gltf_path[400];
    if (!mkdtemp(dir)) {
        CHECK_MSG(0, "mkdtemp failed");
        return;
    }
    snprintf(sub, sizeof sub, "%s/sub dir", dir);
    snprintf(bin_path, sizeof bin_path, "%s/data.bin", sub);
    snprintf(gltf_path, sizeof gltf_path, "%s/model.gltf", dir);
    static doc_builder b;
    char *json = external_doc(&b, "sub%20dir/data.bin");
    CHECK(mkdir(sub, 0700) == 0);
    FILE *f = fopen(bin_path, "wb");
    FILE *g = fopen(gltf_path, "wb");
    CHECK(f && g);
    if (f) {
        fwrite(b.bin, 1, b.bin_size, f);
        fclose(f);
    }
    if (g) {
        fputs(json, g);
        fclose(g);
    }
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    CHECK_RESULT(amx_gltf_load_file(gltf_path, NULL, &ta.allocator, &asset, &err), AMX_OK);
    if (asset) {
        CHECK(eval_vec3(asset, "A", "N.pos", 1.0f).y == 4.0f);
        amx_asset_free(asset);
    }
    CHECK_EQ_INT(ta.live_blocks, 0);
    /* base_dir with amx_gltf_load. */
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.base_dir = dir;
    asset = load_ok(json, strlen(json), &opt, &ta, __LINE__);
    amx_asset_free(asset);
    /* A missing file: AMX_ERR_IO naming the buffer. */
    remove(bin_path);
    asset = UNTOUCHED_ASSET;
    CHECK_RESULT(amx_gltf_load_file(gltf_path, NULL, &ta.allocator, &asset, &err), AMX_ERR_IO);
    CHECK(strstr(err.message, "buffer 0") != NULL);
    CHECK(asset == UNTOUCHED_ASSET);
    CHECK_EQ_INT(ta.live_blocks, 0);
    remove(gltf_path);
    CHECK_RESULT(amx_gltf_load_file(gltf_path, NULL, &ta.allocator, &asset, &err), AMX_ERR_IO);
    remove(sub);
    remove(dir);
    free(json);
}

/* A folder <root>/doc holding the documents, a secret file beside it. */
typedef struct policy_dirs {
    char root[64], doc[128], secret[160];
} policy_dirs;

static bool write_bytes(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    bool ok = f && fwrite(data, 1, size, f) == size;
    return f && fclose(f) == 0 && ok;
}

/* Writes <doc>/<name> as a document whose buffer uri is `uri` and loads it. */
static amx_result load_with_uri(const policy_dirs *p, doc_builder *b, const char *uri, const amx_gltf_options *opt,
                                amx_test_allocator *ta, amx_error *err)
{
    char path[200];
    snprintf(path, sizeof path, "%s/model.gltf", p->doc);
    char *json = external_doc(b, uri);
    bool written = write_bytes(path, json, strlen(json));
    free(json);
    CHECK(written);
    amx_asset *asset = UNTOUCHED_ASSET;
    amx_result r = amx_gltf_load_file(path, opt, &ta->allocator, &asset, err);
    if (r == AMX_OK) {
        CHECK(eval_vec3(asset, "A", "N.pos", 1.0f).y == 4.0f);
        amx_asset_free(asset);
    } else {
        CHECK(asset == UNTOUCHED_ASSET);
    }
    CHECK_EQ_INT(ta->live_blocks, 0);
    remove(path);
    return r;
}

#define EXPECT_URI(uri, opt, code, part)                                                   \
    do {                                                                                   \
        amx_error uri_err = {AMX_OK, ""};                                                    \
        CHECK_RESULT(load_with_uri(&dirs, &b, (uri), (opt), &ta, &uri_err), (code));          \
        CHECK_MSG(strstr(uri_err.message, (part)) != NULL, "'%s': message '%s' lacks '%s'", (uri), \
                  uri_err.message, (part));                                                   \
    } while (0)

TEST(gltf_external_buffer_policy)
{
    policy_dirs dirs;
    snprintf(dirs.root, sizeof dirs.root, "/tmp/amx_policy_XXXXXX");
    if (!mkdtemp(dirs.root)) {
        CHECK_MSG(0, "mkdtemp failed");
        return;
    }
    snprintf(dirs.doc, sizeof dirs.doc, "%s/doc", dirs.root);
    snprintf(dirs.secret, sizeof dirs.secret, "%s/secret.bin", dirs.root);
    char inside[200], link[200], fifo[200], big[200], sub[200];
    snprintf(inside, sizeof inside, "%s/inside.bin", dirs.doc);
    snprintf(link, sizeof link, "%s/link.bin", dirs.doc);
    snprintf(fifo, sizeof fifo, "%s/fifo.bin", dirs.doc);
    snprintf(big, sizeof big, "%s/big.bin", dirs.doc);
    snprintf(sub, sizeof sub, "%s/sub", dirs.doc);
    static doc_builder b;
    free(external_doc(&b, "x")); /* fills b.bin */
    CHECK(mkdir(dirs.doc, 0700) == 0 && mkdir(sub, 0700) == 0);
    CHECK(write_bytes(dirs.secret, b.bin, b.bin_size) && write_bytes(inside, b.bin, b.bin_size));
    CHECK(symlink("../secret.bin", link) == 0);
    CHECK(mkfifo(fifo, 0600) == 0);
    /* A 4 MiB file of which the buffer declares the first bin_size bytes. */
    size_t big_size = (size_t)4 << 20;
    unsigned char *big_bytes = (unsigned char *)calloc(big_size, 1);
    CHECK(big_bytes != NULL);
    if (big_bytes) {
        memcpy(big_bytes, b.bin, b.bin_size);
        CHECK(write_bytes(big, big_bytes, big_size));
        free(big_bytes);
    }
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    char absolute[200];
    snprintf(absolute, sizeof absolute, "%s", dirs.secret);
    alarm(20); /* a FIFO that blocked would hang here: fail loudly instead */
    /* Refused by default, naming the uri. */
    EXPECT_URI("../secret.bin", NULL, AMX_ERR_INVALID_DATA, "'../secret.bin' leads outside the folder");
    EXPECT_URI("..%2Fsecret.bin", NULL, AMX_ERR_INVALID_DATA, "'..%2Fsecret.bin' leads outside");
    EXPECT_URI("sub/../../secret.bin", NULL, AMX_ERR_INVALID_DATA, "outside");
    EXPECT_URI(absolute, NULL, AMX_ERR_INVALID_DATA, "absolute path");
    EXPECT_URI("%2Ftmp%2Fx.bin", NULL, AMX_ERR_INVALID_DATA, "absolute path");
    EXPECT_URI("link.bin", NULL, AMX_ERR_INVALID_DATA, "symbolic link");
    EXPECT_URI("fifo.bin", NULL, AMX_ERR_IO, "not a regular file");
    EXPECT_URI("sub", NULL, AMX_ERR_IO, "directory");
    EXPECT_URI("file:///etc/passwd", NULL, AMX_ERR_INVALID_DATA, "scheme");
    /* Inside the folder: ".." that stays inside is fine. */
    EXPECT_URI("sub/../inside.bin", NULL, AMX_OK, "");
    EXPECT_URI("./sub/..//inside.bin", NULL, AMX_OK, "");
    /* Only byteLength bytes of a larger file are read. */
    ta.peak_bytes = 0;
    EXPECT_URI("big.bin", NULL, AMX_OK, "");
    CHECK_MSG(ta.peak_bytes < (long long)big_size / 4, "peak %lld bytes for a %zu-byte buffer of a 4 MiB file",
              ta.peak_bytes, b.bin_size);
    /* allow_outside_paths lifts the policy (but a FIFO is still no file). */
    amx_gltf_options allow;
    memset(&allow, 0, sizeof allow);
    allow.allow_outside_paths = true;
    EXPECT_URI("../secret.bin", &allow, AMX_OK, "");
    EXPECT_URI("..%2Fsecret.bin", &allow, AMX_OK, "");
    EXPECT_URI(absolute, &allow, AMX_OK, "");
    EXPECT_URI("link.bin", &allow, AMX_OK, "");
    EXPECT_URI("fifo.bin", &allow, AMX_ERR_IO, "not a regular file");
    alarm(0);
    /* read_file gets the normalised path, after the same checks. */
    reader rd = {&ta, b.bin, b.bin_size, 0, "", AMX_OK, 0};
    amx_gltf_options cb;
    memset(&cb, 0, sizeof cb);
    cb.read_file = read_cb;
    cb.user = &rd;
    EXPECT_URI("sub/./..//inside.bin", &cb, AMX_OK, "");
    CHECK(strcmp(rd.last_uri, "inside.bin") == 0);
    EXPECT_URI("../secret.bin", &cb, AMX_ERR_INVALID_DATA, "outside");
    EXPECT_URI("/etc/passwd", &cb, AMX_ERR_INVALID_DATA, "absolute");
    CHECK_EQ_INT(rd.calls, 1);
    remove(big);
    remove(fifo);
    remove(link);
    remove(inside);
    remove(sub);
    remove(dirs.doc);
    remove(dirs.secret);
    remove(dirs.root);
}

/* ---- GLB ---- */

TEST(gltf_glb_container)
{
    doc_builder b;
    doc_init(&b);
    const float v[] = {1, 1, 1, 3, 5, 7};
    int in = doc_floats(&b, T01, 2, "SCALAR", 1), out = doc_floats(&b, v, 2, "VEC3", 3);
    char rest[512];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]",
             in, out);
    size_t size;
    unsigned char *glb = doc_glb(&b, rest, &size);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(glb, size, NULL, &ta, __LINE__);
    if (asset) {
        amx_vec3 s = eval_vec3(asset, "A", "N.scale", 0.5f);
        CHECK(s.x == 2.0f && s.y == 3.0f && s.z == 4.0f);
        amx_asset_free(asset);
    }
    CHECK_EQ_INT(ta.live_blocks, 0);
    /* An unknown chunk after BIN is skipped. */
    unsigned char *longer = (unsigned char *)calloc(1, size + 12);
    memcpy(longer, glb, size);
    put_u32(longer + 8, (uint32_t)(size + 12));
    put_u32(longer + size, 4);
    memcpy(longer + size + 4, "XTRA", 4);
    asset = load_ok(longer, size + 12, NULL, &ta, __LINE__);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
    free(longer);
    free(glb);
}

TEST_MAIN(TEST_ENTRY(gltf_step_linear_cubic_by_hand), TEST_ENTRY(gltf_rotation_slerp_and_cubic),
          TEST_ENTRY(gltf_byte_stride_interleaved), TEST_ENTRY(gltf_normalized_integers),
          TEST_ENTRY(gltf_sparse_accessors), TEST_ENTRY(gltf_node_and_animation_names),
          TEST_ENTRY(gltf_morph_weights_targets), TEST_ENTRY(gltf_no_animations), TEST_ENTRY(gltf_channels_skipped),
          TEST_ENTRY(gltf_skin_to_skeleton), TEST_ENTRY(gltf_skin_errors), TEST_ENTRY(gltf_external_buffer_read_file),
          TEST_ENTRY(gltf_external_buffer_files), TEST_ENTRY(gltf_external_buffer_policy),
          TEST_ENTRY(gltf_glb_container))
