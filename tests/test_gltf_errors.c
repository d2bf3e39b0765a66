/* glTF importer on bad input: every failure returns its specific code with a
 * message, leaves *out untouched and leaks nothing. Also truncated and
 * corrupted GLB files, and allocation failure at every allocation. */
#include <math.h>
#include <string.h>

#include "test_gltf_common.h"

static const float T2[] = {0.0f, 1.0f};
static const float V2[] = {0, 0, 0, 1, 2, 3};

static int raw_accessor(doc_builder *b, const char *json)
{
    doc_append(b->accessors, "%s%s", b->accessor_count ? "," : "", json);
    return b->accessor_count++;
}

static int raw_view(doc_builder *b, const char *json)
{
    doc_append(b->views, "%s%s", b->view_count ? "," : "", json);
    return b->view_count++;
}

/* Nodes N and M; animation A whose sampler 0 is (input, output, sampler_extra)
 * and whose channels are `channels` (default: sampler 0 -> N translation). */
static char *anim_doc(const doc_builder *b, int input, int output, const char *sampler_extra, const char *channels)
{
    char rest[2048];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"},{\"name\":\"M\"}],\"animations\":[{\"name\":\"A\",\"samplers\":["
             "{\"input\":%d,\"output\":%d%s}],\"channels\":[%s]}]",
             input, output, sampler_extra,
             channels ? channels : "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}");
    return doc_gltf(b, rest);
}

/* A document animating N's translation with the given key data. */
static char *keys_doc(const float *times, size_t keys, const float *values, size_t count, const char *type,
                      size_t per, const char *sampler_extra, const char *channels)
{
    static doc_builder b;
    doc_init(&b);
    int in = doc_floats(&b, times, keys, "SCALAR", 1), out = doc_floats(&b, values, count, type, per);
    return anim_doc(&b, in, out, sampler_extra, channels);
}

static void expect_doc(char *json, amx_result code, const char *part, int line)
{
    expect_failure_opts(json, strlen(json), NULL, code, part, line);
    free(json);
}

#define EXPECT_DOC(json, code, part) expect_doc((json), (code), (part), __LINE__)

TEST(gltf_baseline_document_loads)
{
    char *json = keys_doc(T2, 2, V2, 2, "VEC3", 3, "", NULL);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
    free(json);
}

TEST(gltf_bad_json_and_asset)
{
    expect_failure_opts("", 0, NULL, AMX_ERR_TRUNCATED, NULL, __LINE__);
    EXPECT_FAIL("{\"asset\":", AMX_ERR_PARSE, "syntax");
    EXPECT_FAIL("   ", AMX_ERR_PARSE, NULL);
    EXPECT_FAIL("hello", AMX_ERR_BAD_MAGIC, NULL);
    EXPECT_FAIL("[1]", AMX_ERR_BAD_MAGIC, NULL);
    EXPECT_FAIL("{}", AMX_ERR_INVALID_DATA, "asset");
    EXPECT_FAIL("{\"asset\":{}}", AMX_ERR_INVALID_DATA, "version");
    EXPECT_FAIL("{\"asset\":{\"version\":2}}", AMX_ERR_INVALID_DATA, "version");
    EXPECT_FAIL("{\"asset\":{\"version\":\"1.0\"}}", AMX_ERR_BAD_VERSION, "1.0");
    EXPECT_FAIL("{\"asset\":{\"version\":1}}", AMX_ERR_BAD_VERSION, "glTF version 1 (a number, as glTF 1.0 wrote it)");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\",\"minVersion\":\"2.1\"}}", AMX_ERR_BAD_VERSION, "minVersion");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"nodes\":{}}", AMX_ERR_INVALID_DATA, "nodes");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"nodes\":[1]}", AMX_ERR_INVALID_DATA, "nodes[0]");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"animations\":[{\"channels\":{}}]}", AMX_ERR_INVALID_DATA,
                "animation 0");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"animations\":[{\"name\":7}]}", AMX_ERR_INVALID_DATA,
                "animation 0");
    EXPECT_FAIL("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":0}]}", AMX_ERR_INVALID_DATA,
                "buffer 0");
}

#define NODES_DOC(nodes) "{\"asset\":{\"version\":\"2.0\"},\"nodes\":" nodes "}"

TEST(gltf_bad_nodes)
{
    EXPECT_FAIL(NODES_DOC("[{\"children\":[1]},{\"children\":[0]}]"), AMX_ERR_CYCLE, "cycle");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[1]},{\"children\":[2]},{\"children\":[0]},{}]"), AMX_ERR_CYCLE, "cycle");
    EXPECT_FAIL(NODES_DOC("[{},{\"children\":[1]}]"), AMX_ERR_CYCLE, "node 1");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[2]},{\"children\":[2]},{}]"), AMX_ERR_INVALID_DATA, "child of both");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[5]}]"), AMX_ERR_INDEX_RANGE, "node 0 children[0]");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[-1]}]"), AMX_ERR_INVALID_DATA, "node 0");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[0.5]}]"), AMX_ERR_INVALID_DATA, "node 0");
    EXPECT_FAIL(NODES_DOC("[{\"children\":[\"1\"]},{}]"), AMX_ERR_INVALID_DATA, "node 0");
    EXPECT_FAIL(NODES_DOC("[{\"children\":1}]"), AMX_ERR_INVALID_DATA, "children");
    EXPECT_FAIL(NODES_DOC("[{\"translation\":[1,2]}]"), AMX_ERR_INVALID_DATA, "translation");
    EXPECT_FAIL(NODES_DOC("[{\"rotation\":[0,0,0,\"1\"]}]"), AMX_ERR_INVALID_DATA, "rotation");
    EXPECT_FAIL(NODES_DOC("[{\"scale\":[1,1e39,1]}]"), AMX_ERR_NON_FINITE, "scale");
    EXPECT_FAIL(NODES_DOC("[{\"matrix\":[1,0,0,0]}]"), AMX_ERR_INVALID_DATA, "matrix");
    EXPECT_FAIL(NODES_DOC("[{\"name\":3}]"), AMX_ERR_INVALID_DATA, "name");
    EXPECT_FAIL(NODES_DOC("[{\"mesh\":0}]"), AMX_ERR_INDEX_RANGE, "mesh");
    const char *three = NODES_DOC("[{},{},{}]");
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.max_nodes = 2;
    expect_failure_opts(three, strlen(three), &opt, AMX_ERR_LIMIT, "max_nodes", __LINE__);
}

TEST(gltf_bad_indices)
{
#define PATH_N "{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"translation\"}}"
    char channel[128];
    snprintf(channel, sizeof channel, PATH_N, 3, 0);
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", channel), AMX_ERR_INDEX_RANGE, "animation 0 channel 0");
    snprintf(channel, sizeof channel, PATH_N, 0, 9);
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", channel), AMX_ERR_INDEX_RANGE, "'node' 9");
    snprintf(channel, sizeof channel, PATH_N, -1, 0);
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", channel), AMX_ERR_INVALID_DATA, "sampler");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", "{\"target\":{\"node\":0,\"path\":\"scale\"}}"),
               AMX_ERR_INVALID_DATA, "'sampler' is missing");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", "{\"sampler\":0}"), AMX_ERR_INVALID_DATA, "target");
    doc_builder *b = (doc_builder *)calloc(1, sizeof *b);
    doc_init(b);
    int in = doc_floats(b, T2, 2, "SCALAR", 1);
    EXPECT_DOC(anim_doc(b, in, 99, "", NULL), AMX_ERR_INDEX_RANGE, "'output' 99");
    doc_init(b);
    int view = raw_view(b, "{\"buffer\":5,\"byteLength\":8}");
    in = doc_accessor(b, view, 0, 5126, "SCALAR", 2, "");
    EXPECT_DOC(anim_doc(b, in, in, "", NULL), AMX_ERR_INDEX_RANGE, "buffer view 0");
    doc_init(b);
    in = raw_accessor(b, "{\"bufferView\":4,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}");
    EXPECT_DOC(anim_doc(b, in, in, "", NULL), AMX_ERR_INDEX_RANGE, "bufferView");
    free(b);
}

TEST(gltf_bad_samplers)
{
    const float v3[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    EXPECT_DOC(keys_doc(T2, 2, v3, 3, "VEC3", 3, "", NULL), AMX_ERR_INVALID_DATA, "expected 2");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, ",\"interpolation\":\"CUBICSPLINE\"", NULL), AMX_ERR_INVALID_DATA,
               "expected 6");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, ",\"interpolation\":\"SMOOTH\"", NULL), AMX_ERR_INVALID_DATA,
               "interpolation");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"color\"}}"),
               AMX_ERR_INVALID_DATA, "path");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "",
                        "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"scale\"}},"
                        "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"scale\"}}"),
               AMX_ERR_INVALID_DATA, "animation 0 channel 1");
    /* Weights need a mesh with morph targets: their count is the mesh's, not
     * what the output count implies (2^20 tracks from a 600-byte file). */
    const float w3[] = {0, 1, 2};
    EXPECT_DOC(keys_doc(T2, 2, w3, 3, "SCALAR", 1, "", "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}"),
               AMX_ERR_INVALID_DATA, "weights of node 0, which has no mesh");
    const float quats[] = {0, 0, 0, 1, 0, 0, 0, 0};
    EXPECT_DOC(keys_doc(T2, 2, quats, 2, "VEC4", 4, "",
                        "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}}"),
               AMX_ERR_VALUE_RANGE, "animation 0 channel 0");
    EXPECT_DOC(keys_doc(T2, 2, V2, 2, "VEC3", 3, "", "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}}"),
               AMX_ERR_INVALID_DATA, "expected VEC4");
}

TEST(gltf_bad_key_times)
{
    const float nan_t[] = {0, NAN, 2}, inf_t[] = {0, 1, INFINITY}, down[] = {0, 1, 0.5f}, same[] = {0, 1, 1};
    const float v[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    const char *two = "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
                      "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}";
    EXPECT_DOC(keys_doc(nan_t, 3, v, 3, "VEC3", 3, "", NULL), AMX_ERR_NON_FINITE,
               "animation 0 channel 0: key time 1 is not finite");
    EXPECT_DOC(keys_doc(inf_t, 3, v, 3, "VEC3", 3, "", NULL), AMX_ERR_NON_FINITE, "key time 2");
    EXPECT_DOC(keys_doc(down, 3, v, 3, "VEC3", 3, "", NULL), AMX_ERR_KEYS_NOT_INCREASING,
               "animation 0 channel 0: key times not strictly increasing at key 2");
    EXPECT_DOC(keys_doc(same, 3, v, 3, "VEC3", 3, "", two), AMX_ERR_KEYS_NOT_INCREASING, "at key 2");
    const float nan_v[] = {0, 0, 0, 1, NAN, 1, 2, 2, 2}, t3[] = {0, 1, 2};
    EXPECT_DOC(keys_doc(t3, 3, nan_v, 3, "VEC3", 3, "", NULL), AMX_ERR_NON_FINITE, "output element 1");
    const float negative[] = {-0.5f, 0, 1};
    EXPECT_DOC(keys_doc(negative, 3, v, 3, "VEC3", 3, "", NULL), AMX_ERR_INVALID_DATA,
               "animation 0 channel 0: key time 0 is negative (-0.5)");
    /* Accessors without data: zeros, so 16 M key times cannot increase; the
     * 700-byte file is refused before its 64 MB (and 192 MB of outputs) are
     * allocated. Weights: the output count is checked against the mesh's
     * targets before the output is read. */
    static const char *const dataless[] = {
        "{\"asset\":{\"version\":\"2.0\"},\"accessors\":[{\"componentType\":5126,\"type\":\"SCALAR\","
        "\"count\":16000000},{\"componentType\":5126,\"type\":\"VEC3\",\"count\":16000000}],\"nodes\":[{}],"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{\"sampler\":0,"
        "\"target\":{\"node\":0,\"path\":\"translation\"}}]}]}",
        "{\"asset\":{\"version\":\"2.0\"},\"accessors\":[{\"componentType\":5126,\"type\":\"SCALAR\","
        "\"count\":1},{\"componentType\":5126,\"type\":\"SCALAR\",\"count\":268435456}],"
        "\"meshes\":[{\"weights\":[0]}],\"nodes\":[{\"mesh\":0}],"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{\"sampler\":0,"
        "\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}",
        "{\"asset\":{\"version\":\"2.0\"},\"accessors\":[{\"componentType\":5126,\"type\":\"SCALAR\","
        "\"count\":1}],\"meshes\":[{\"primitives\":[{\"attributes\":{}}]}],\"nodes\":[{\"mesh\":0}],"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":0}],\"channels\":[{\"sampler\":0,"
        "\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}",
    };
    static const amx_result dataless_codes[] = {AMX_ERR_KEYS_NOT_INCREASING, AMX_ERR_INVALID_DATA,
                                                AMX_ERR_INVALID_DATA};
    static const char *const dataless_parts[] = {"16000000 elements without a bufferView", "expected 1 (1 keys",
                                                 "mesh 0 has no morph targets"};
    for (size_t i = 0; i < 3; i++) {
        amx_test_allocator small;
        amx_test_allocator_init(&small, 0);
        amx_asset *none = NULL;
        amx_error err = {AMX_OK, ""};
        CHECK_RESULT(amx_gltf_load(dataless[i], strlen(dataless[i]), NULL, &small.allocator, &none, &err),
                     dataless_codes[i]);
        CHECK_MSG(strstr(err.message, dataless_parts[i]) != NULL, "'%s' lacks '%s'", err.message, dataless_parts[i]);
        CHECK_MSG(small.peak_bytes < (1 << 20), "case %zu: peak %lld bytes", i, small.peak_bytes);
    }
    /* max_keys */
    char *json = keys_doc(t3, 3, v, 3, "VEC3", 3, "", NULL);
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.max_keys = 2;
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_LIMIT, "limit of 2", __LINE__);
    opt.max_keys = 0;
    opt.max_file_size = strlen(json) - 1;
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_LIMIT, "max_file_size", __LINE__);
    free(json);
}

/* A document whose accessor 0 (times) is `times_json` and accessor 1 the outputs. */
static char *accessor_doc2(const char *view_json, const char *times_json, const char *output_json)
{
    static doc_builder b;
    doc_init(&b);
    doc_view(&b, T2, sizeof T2, 0); /* view 0: the two times */
    if (view_json)
        raw_view(&b, view_json); /* view 1 */
    int in = raw_accessor(&b, times_json);
    int out = output_json ? raw_accessor(&b, output_json) : doc_floats(&b, V2, 2, "VEC3", 3);
    return anim_doc(&b, in, out, "", NULL);
}

static char *accessor_doc(const char *view_json, const char *times_json)
{
    return accessor_doc2(view_json, times_json, NULL);
}

TEST(gltf_bad_accessors)
{
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"VEC2\",\"count\":1}"),
               AMX_ERR_INVALID_DATA, "type VEC2, expected SCALAR");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5123,\"type\":\"SCALAR\",\"count\":2,"
                                  "\"normalized\":true}"),
               AMX_ERR_INVALID_DATA, "componentType 5123");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2,"
                                  "\"normalized\":true}"),
               AMX_ERR_INVALID_DATA, "normalized");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5124,\"type\":\"SCALAR\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "componentType 5124");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"VEC5\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "VEC5");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":0}"),
               AMX_ERR_INVALID_DATA, "count");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\"}"),
               AMX_ERR_INVALID_DATA, "'count' is missing");
    /* Out of bounds: offset 4 + 2 floats > 8 bytes of view 0. */
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"byteOffset\":4,\"componentType\":5126,\"type\":\"SCALAR\","
                                  "\"count\":2}"),
               AMX_ERR_INVALID_DATA, "exceed its buffer view");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"byteOffset\":4000000000,\"componentType\":5126,"
                                  "\"type\":\"SCALAR\",\"count\":1}"),
               AMX_ERR_INVALID_DATA, "exceed");
    EXPECT_DOC(accessor_doc("{\"buffer\":0,\"byteOffset\":16,\"byteLength\":64}",
                            "{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "outside buffer 0");
    EXPECT_DOC(accessor_doc("{\"buffer\":0,\"byteOffset\":18446744073709551615,\"byteLength\":1}",
                            "{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":1}"),
               AMX_ERR_INVALID_DATA, "buffer view 1");
    EXPECT_DOC(accessor_doc("{\"buffer\":0,\"byteLength\":8,\"byteStride\":6}",
                            "{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "byteStride");
    EXPECT_DOC(accessor_doc("{\"buffer\":0,\"byteLength\":8,\"byteStride\":256}",
                            "{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "byteStride");
    EXPECT_DOC(accessor_doc2("{\"buffer\":0,\"byteLength\":8,\"byteStride\":4}",
                             "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}",
                             "{\"bufferView\":1,\"componentType\":5126,\"type\":\"VEC3\",\"count\":2}"),
               AMX_ERR_INVALID_DATA, "below");
    EXPECT_DOC(accessor_doc("{\"buffer\":0,\"byteLength\":8,\"extensions\":{\"EXT_meshopt_compression\":{}}}",
                            "{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"),
               AMX_ERR_UNSUPPORTED, "meshopt");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2,"
                                  "\"sparse\":{\"count\":3,\"indices\":{\"bufferView\":0,\"componentType\":5121},"
                                  "\"values\":{\"bufferView\":0}}}"),
               AMX_ERR_INVALID_DATA, "'count'");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2,"
                                  "\"sparse\":{\"count\":1,\"values\":{\"bufferView\":0}}}"),
               AMX_ERR_INVALID_DATA, "indices");
    EXPECT_DOC(accessor_doc(NULL, "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2,"
                                  "\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":0,\"byteOffset\":4,"
                                  "\"componentType\":5125},\"values\":{\"bufferView\":0}}}"),
               AMX_ERR_INVALID_DATA, "sparse indices");
}

/* A document whose buffer 0 is `buffer_json`, used by the first accessor. */
static char *buffer_doc(const char *buffer_json)
{
    static doc_builder b;
    doc_init(&b);
    int in = doc_floats(&b, T2, 2, "SCALAR", 1), out = doc_floats(&b, V2, 2, "VEC3", 3);
    char rest[512];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\"}],\"animations\":[{\"name\":\"A\",\"samplers\":[{\"input\":%d,"
             "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
             in, out);
    return doc_json(&b, buffer_json, rest);
}

static amx_result never_called(void *user, const char *uri, size_t byte_length, amx_buffer *out)
{
    (void)uri;
    (void)byte_length;
    (void)out;
    ++*(int *)user;
    return AMX_ERR_IO;
}

TEST(gltf_bad_uris)
{
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":\"http://example.com/a.bin\"}"), AMX_ERR_INVALID_DATA, "scheme");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":\"file:///tmp/a.bin\"}"), AMX_ERR_INVALID_DATA, "scheme");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":\"C:/models/a.bin\"}"), AMX_ERR_INVALID_DATA, "buffer 0");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":\"/tmp/a.bin\"}"), AMX_ERR_INVALID_DATA, "absolute");
    EXPECT_DOC(buffer_doc("{\"byteLength\":3,\"uri\":\"data:application/octet-stream,abc\"}"), AMX_ERR_UNSUPPORTED,
               "base64");
    EXPECT_DOC(buffer_doc("{\"byteLength\":3,\"uri\":\"data:application/octet-stream;base64,AB$D\"}"),
               AMX_ERR_INVALID_DATA, "base64");
    EXPECT_DOC(buffer_doc("{\"byteLength\":3,\"uri\":\"data:application/octet-stream;base64,ABCDE\"}"),
               AMX_ERR_INVALID_DATA, "base64");
    EXPECT_DOC(buffer_doc("{\"byteLength\":4,\"uri\":\"data:application/octet-stream;base64,AAAA\"}"),
               AMX_ERR_INVALID_DATA, "byteLength 4");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32}"), AMX_ERR_INVALID_DATA, "no uri");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":7}"), AMX_ERR_INVALID_DATA, "uri");
    EXPECT_DOC(buffer_doc("{\"byteLength\":32,\"uri\":\"a.bin\"}"), AMX_ERR_IO, "base_dir");
    int calls = 0;
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.read_file = never_called;
    opt.user = &calls;
    char *json = buffer_doc("{\"byteLength\":32,\"uri\":\"a%zz.bin\"}");
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_INVALID_DATA, "percent", __LINE__);
    free(json);
    json = buffer_doc("{\"byteLength\":32,\"uri\":\"a%00.bin\"}");
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_INVALID_DATA, "percent", __LINE__);
    free(json);
    CHECK_EQ_INT(calls, 0);
    json = buffer_doc("{\"byteLength\":32,\"uri\":\"missing.bin\"}");
    opt.read_file = NULL;
    opt.base_dir = "/nonexistent-dir-of-animix";
    expect_failure_opts(json, strlen(json), &opt, AMX_ERR_IO, "missing.bin", __LINE__);
    free(json);
}

/* ---- GLB ---- */

static unsigned char *small_glb(size_t *size)
{
    static doc_builder b;
    doc_init(&b);
    int in = doc_floats(&b, T2, 2, "SCALAR", 1), out = doc_floats(&b, V2, 2, "VEC3", 3);
    char rest[512];
    snprintf(rest, sizeof rest,
             "\"nodes\":[{\"name\":\"N\",\"children\":[1]},{}],\"skins\":[{\"joints\":[0,1]}],"
             "\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[{\"sampler\":0,"
             "\"target\":{\"node\":1,\"path\":\"translation\"}}]}]",
             in, out);
    return doc_glb(&b, rest, size);
}

TEST(gltf_glb_truncated_at_every_byte)
{
    size_t size;
    unsigned char *glb = small_glb(&size);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(glb, size, NULL, &ta, __LINE__);
    amx_asset_free(asset);
    for (size_t n = 0; n < size; n++) {
        unsigned char *copy = (unsigned char *)malloc(n + 1); /* exactly n readable bytes for ASan */
        memcpy(copy, glb, n);
        expect_failure_opts(n ? copy : NULL, n, NULL, AMX_ERR_TRUNCATED, NULL, __LINE__);
        free(copy);
    }
    free(glb);
}

/* Two buffers of 4 bytes; the view reads buffer `buffer`. */
static void two_buffers_json(char *text, size_t size, int buffer)
{
    snprintf(text, size,
             "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4},{\"byteLength\":4}],"
             "\"bufferViews\":[{\"buffer\":%d,\"byteLength\":4}],\"accessors\":[{\"bufferView\":0,"
             "\"componentType\":5126,\"type\":\"SCALAR\",\"count\":1}],\"nodes\":[{\"mesh\":0}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[{}]}]}],\"animations\":[{"
             "\"samplers\":[{\"input\":0,\"output\":0}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,"
             "\"path\":\"weights\"}}]}]}",
             buffer);
}

TEST(gltf_glb_bad_headers)
{
    size_t size;
    unsigned char *glb = small_glb(&size);
    unsigned char *copy = (unsigned char *)malloc(size);
#define WITH(patch, code, part)                                                                                      \
    do {                                                                                                             \
        memcpy(copy, glb, size);                                                                                     \
        patch;                                                                                                       \
        expect_failure_opts(copy, size, NULL, (code), (part), __LINE__);                                            \
    } while (0)
    WITH(copy[3] = 'X', AMX_ERR_BAD_MAGIC, NULL);
    WITH(copy[0] = 0, AMX_ERR_BAD_MAGIC, NULL);
    WITH(put_u32(copy + 4, 1), AMX_ERR_BAD_VERSION, "version 1");
    WITH(put_u32(copy + 4, 3), AMX_ERR_BAD_VERSION, NULL);
    WITH(put_u32(copy + 8, (uint32_t)size + 1), AMX_ERR_TRUNCATED, "header length");
    WITH(put_u32(copy + 8, 0xFFFFFFFFu), AMX_ERR_TRUNCATED, NULL);
    WITH(put_u32(copy + 8, 16), AMX_ERR_INVALID_DATA, "JSON chunk");
    WITH(put_u32(copy + 12, 0xFFFFFFF0u), AMX_ERR_TRUNCATED, "chunk 0: length");
    WITH(put_u32(copy + 12, 0), AMX_ERR_INVALID_DATA, "empty JSON");
    WITH(memcpy(copy + 16, "BIN\0", 4), AMX_ERR_INVALID_DATA, "first chunk");
    uint32_t jlen = (uint32_t)copy[12] | (uint32_t)copy[13] << 8;
    WITH(put_u32(copy + 20 + jlen, 0xFFFFFFF0u), AMX_ERR_TRUNCATED, "chunk 1");
    WITH(memcpy(copy + 24 + jlen, "JSON", 4), AMX_ERR_INVALID_DATA, "second JSON");
    WITH(memcpy(copy + 24 + jlen, "XTRA", 4), AMX_ERR_INVALID_DATA, "BIN chunk"); /* buffer 0 has no BIN */
#undef WITH
    free(copy);
    free(glb);
    /* A second buffer without uri, and a BIN chunk shorter than byteLength. */
    char text[1024];
    const unsigned char bin[4] = {0, 0, 0, 0};
    two_buffers_json(text, sizeof text, 1);
    unsigned char *g = make_glb(text, bin, 4, &size);
    expect_failure_opts(g, size, NULL, AMX_ERR_INVALID_DATA, "buffer 1: no uri", __LINE__);
    free(g);
    two_buffers_json(text, sizeof text, 0);
    g = make_glb(text, bin, 4, &size);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset_free(load_ok(g, size, NULL, &ta, __LINE__));
    free(g);
    char *bigger = strstr(text, "\"byteLength\":4}");
    bigger[13] = '8';
    g = make_glb(text, bin, 4, &size);
    expect_failure_opts(g, size, NULL, AMX_ERR_INVALID_DATA, "BIN chunk has 4 bytes", __LINE__);
    free(g);
}

/* Loads corrupted copies: any code, but no crash, no leak, *out untouched on failure. */
static void corrupt_and_load(const unsigned char *data, size_t size, uint64_t *rng, int *ok, int *failed)
{
    unsigned char *copy = (unsigned char *)malloc(size);
    for (size_t i = 0; i < size; i++) {
        for (int pass = 0; pass < 2; pass++) {
            memcpy(copy, data, size);
            copy[i] = pass == 0 ? (unsigned char)(copy[i] ^ 0xFF) : (unsigned char)amx_test_rand_u32(rng);
            amx_test_allocator ta;
            amx_test_allocator_init(&ta, 0);
            amx_asset *asset = UNTOUCHED_ASSET;
            amx_error err = {AMX_OK, ""};
            amx_result r = amx_gltf_load(copy, size, NULL, &ta.allocator, &asset, &err);
            if (r == AMX_OK) {
                (*ok)++;
                amx_asset_free(asset);
            } else {
                (*failed)++;
                CHECK_MSG(asset == UNTOUCHED_ASSET && err.code == r && err.message[0], "byte %zu: %s", i,
                          amx_result_name(r));
            }
            CHECK_MSG(ta.live_blocks == 0, "byte %zu: %ld blocks leaked", i, ta.live_blocks);
        }
    }
    free(copy);
}

TEST(gltf_corrupted_bytes)
{
    uint64_t rng = amx_test_seed();
    int ok = 0, failed = 0;
    size_t size;
    unsigned char *glb = small_glb(&size);
    corrupt_and_load(glb, size, &rng, &ok, &failed);
    free(glb);
    char *json = keys_doc(T2, 2, V2, 2, "VEC3", 3, ",\"interpolation\":\"STEP\"", NULL);
    corrupt_and_load((const unsigned char *)json, strlen(json), &rng, &ok, &failed);
    free(json);
    printf("  corrupted documents: %d loaded, %d refused\n", ok, failed);
    CHECK(failed > 0);
}

/* ---- allocation failures ---- */

/* A document using every feature: names, hierarchy, skin with inverse binds,
 * STEP / LINEAR / CUBICSPLINE, weights, sparse, normalised integers. */
static char *rich_doc(void)
{
    static doc_builder b;
    doc_init(&b);
    const float t3[] = {0, 0.5f, 1};
    const float cub[] = {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2, 2, 0, 0, 0, 0, 0, 0, 3, 3, 3, 0, 0, 0};
    const uint16_t rot[] = {0, 0, 0, 65535, 0, 0, 46341, 46341, 0, 0, 65535, 0};
    const float w[] = {0, 1, 0.5f, 0.5f, 1, 0};
    const uint8_t idx[] = {2};
    const float subst[] = {9, 9, 9};
    float ibm[32] = {0};
    for (int k = 0; k < 2; k++)
        ibm[16 * k] = ibm[16 * k + 5] = ibm[16 * k + 10] = ibm[16 * k + 15] = 1;
    int in = doc_floats(&b, t3, 3, "SCALAR", 1), out_c = doc_floats(&b, cub, 9, "VEC3", 3);
    int out_r = doc_accessor(&b, doc_view(&b, rot, sizeof rot, 0), 0, 5123, "VEC4", 3, ",\"normalized\":true");
    int out_w = doc_floats(&b, w, 6, "SCALAR", 1);
    char sparse[160];
    snprintf(sparse, sizeof sparse,
             ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":%d,\"componentType\":5121},"
             "\"values\":{\"bufferView\":%d}}",
             doc_view(&b, idx, 1, 0), doc_view(&b, subst, sizeof subst, 0));
    int out_s = doc_accessor(&b, -1, 0, 5126, "VEC3", 3, sparse);
    int a_ibm = doc_floats(&b, ibm, 2, "MAT4", 16);
    char rest[2048];
    snprintf(rest, sizeof rest,
             "\"meshes\":[{\"weights\":[0,0]}],"
             "\"nodes\":[{\"name\":\"Root\",\"children\":[1,2]},{\"name\":\"Dup\",\"children\":[3]},{\"name\":\"Dup\",\"mesh\":0},"
             "{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,1,2,3,1]}],"
             "\"skins\":[{\"joints\":[3,1],\"inverseBindMatrices\":%d},{\"name\":\"S\",\"joints\":[0,2]}],"
             "\"animations\":[{\"name\":\"Go\",\"samplers\":["
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},"
             "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
             "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
             "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
             "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
             "{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"weights\"}},"
             "{\"sampler\":3,\"target\":{\"node\":3,\"path\":\"scale\"}}]},"
             "{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,"
             "\"path\":\"translation\"}}]}]",
             a_ibm, in, out_c, in, out_r, in, out_w, in, out_s, in, out_s);
    return doc_gltf(&b, rest);
}

/* Fails allocation n = 1, 2, ... until the load succeeds. Returns the count. */
static long oom_loop(const void *data, size_t size, const amx_gltf_options *opt, int persistent)
{
    for (long n = 1; n < 100000; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        ta.persistent = persistent;
        amx_asset *asset = UNTOUCHED_ASSET;
        amx_error err = {AMX_OK, ""};
        amx_result r = amx_gltf_load(data, size, opt, &ta.allocator, &asset, &err);
        if (r == AMX_OK) {
            CHECK(ta.attempts < n); /* success only once no allocation failed */
            amx_asset_free(asset);
            CHECK_EQ_INT(ta.live_blocks, 0);
            return n - 1;
        }
        CHECK_MSG(r == AMX_ERR_OUT_OF_MEMORY, "allocation %ld: %s: %s", n, amx_result_name(r), err.message);
        CHECK_MSG(asset == UNTOUCHED_ASSET, "allocation %ld: output changed", n);
        CHECK_MSG(ta.live_blocks == 0, "allocation %ld: %ld blocks leaked", n, ta.live_blocks);
        if (r != AMX_ERR_OUT_OF_MEMORY)
            break;
    }
    return -1;
}

TEST(gltf_allocation_failures)
{
    char *json = rich_doc();
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = LOAD_OK(json, &ta);
    if (asset) {
        CHECK_EQ_INT(amx_asset_skeleton_count(asset), 2);
        CHECK_EQ_INT(amx_animation_set_animation_count(amx_asset_animation_set(asset)), 2);
        amx_asset_free(asset);
    }
    long n = oom_loop(json, strlen(json), NULL, 0);
    long p = oom_loop(json, strlen(json), NULL, 1);
    printf("  rich document: %ld allocations, every one failed once and persistently\n", n);
    CHECK(n > 20);
    CHECK_EQ_INT(n, p);
    free(json);
    size_t size;
    unsigned char *glb = small_glb(&size);
    CHECK(oom_loop(glb, size, NULL, 0) > 5);
    free(glb);
}

TEST_MAIN(TEST_ENTRY(gltf_baseline_document_loads), TEST_ENTRY(gltf_bad_json_and_asset), TEST_ENTRY(gltf_bad_nodes),
          TEST_ENTRY(gltf_bad_indices), TEST_ENTRY(gltf_bad_samplers), TEST_ENTRY(gltf_bad_key_times),
          TEST_ENTRY(gltf_bad_accessors), TEST_ENTRY(gltf_bad_uris), TEST_ENTRY(gltf_glb_truncated_at_every_byte),
          TEST_ENTRY(gltf_glb_bad_headers), TEST_ENTRY(gltf_corrupted_bytes), TEST_ENTRY(gltf_allocation_failures))
