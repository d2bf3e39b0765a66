/* Shared by the glTF tests: a tiny builder of glTF documents (binary data,
 * buffer views and accessors, then JSON with a base64 data: URI or a GLB
 * container), load helpers and the failure check (specific code, a message,
 * *out untouched, nothing leaked). */
#ifndef AMX_TEST_GLTF_COMMON_H
#define AMX_TEST_GLTF_COMMON_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/gltf.h"
#include "harness.h"

#define DOC_BIN_MAX 16384
#define DOC_JSON_MAX 16384

typedef struct doc_builder {
    unsigned char bin[DOC_BIN_MAX];
    size_t bin_size;
    char views[DOC_JSON_MAX];
    int view_count;
    char accessors[DOC_JSON_MAX];
    int accessor_count;
} doc_builder;

static inline void doc_init(doc_builder *b) { memset(b, 0, sizeof *b); }

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
static inline void doc_append(char *dst, const char *fmt, ...)
{
    size_t len = strlen(dst);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(dst + len, DOC_JSON_MAX - len, fmt, ap);
    va_end(ap);
}

/* Appends raw bytes (4-byte aligned) and a buffer view over them (stride 0 = none). */
static inline int doc_view(doc_builder *b, const void *data, size_t bytes, int stride)
{
    size_t at = (b->bin_size + 3u) & ~(size_t)3u;
    memset(b->bin + b->bin_size, 0, at - b->bin_size);
    memcpy(b->bin + at, data, bytes);
    b->bin_size = at + bytes;
    doc_append(b->views, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu", b->view_count ? "," : "", at,
               bytes);
    if (stride)
        doc_append(b->views, ",\"byteStride\":%d", stride);
    doc_append(b->views, "}");
    return b->view_count++;
}

/* An accessor over view `view`; `extra` is appended inside the object (may be ""). */
static inline int doc_accessor(doc_builder *b, int view, size_t offset, int component_type, const char *type,
                               size_t count, const char *extra)
{
    doc_append(b->accessors, "%s{", b->accessor_count ? "," : "");
    if (view >= 0)
        doc_append(b->accessors, "\"bufferView\":%d,\"byteOffset\":%zu,", view, offset);
    doc_append(b->accessors, "\"componentType\":%d,\"type\":\"%s\",\"count\":%zu%s}", component_type, type, count,
               extra);
    return b->accessor_count++;
}

/* Floats in their own view; returns the accessor. */
static inline int doc_floats(doc_builder *b, const float *v, size_t count, const char *type, size_t per)
{
    int view = doc_view(b, v, count * per * sizeof(float), 0);
    return doc_accessor(b, view, 0, 5126, type, count, "");
}

static inline void base64_encode(const unsigned char *src, size_t n, char *dst)
{
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)src[i] << 16;
        if (i + 1 < n)
            v |= (uint32_t)src[i + 1] << 8;
        if (i + 2 < n)
            v |= src[i + 2];
        dst[o++] = alphabet[(v >> 18) & 63];
        dst[o++] = alphabet[(v >> 12) & 63];
        dst[o++] = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        dst[o++] = i + 2 < n ? alphabet[v & 63] : '=';
    }
    dst[o] = 0;
}

/* The JSON body shared by both containers; `buffer` is the buffers entry. */
static inline char *doc_json(const doc_builder *b, const char *buffer, const char *rest)
{
    size_t cap = strlen(buffer) + strlen(rest) + strlen(b->views) + strlen(b->accessors) + 256;
    char *json = (char *)malloc(cap);
    snprintf(json, cap,
             "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[%s],\"bufferViews\":[%s],\"accessors\":[%s]%s%s}",
             buffer, b->views, b->accessors, rest[0] ? "," : "", rest);
    return json;
}

/* A .gltf text with the binary data as a data: URI; `rest` holds the other
 * root properties ("\"nodes\":[...],\"animations\":[...]"). malloc'd. */
static inline char *doc_gltf(const doc_builder *b, const char *rest)
{
    char *b64 = (char *)malloc(b->bin_size / 3 * 4 + 8);
    base64_encode(b->bin, b->bin_size, b64);
    size_t cap = strlen(b64) + 128;
    char *buffer = (char *)malloc(cap);
    snprintf(buffer, cap, "{\"byteLength\":%zu,\"uri\":\"data:application/octet-stream;base64,%s\"}",
             b->bin_size ? b->bin_size : 1, b64);
    char *json = doc_json(b, buffer, rest);
    free(b64);
    free(buffer);
    return json;
}

static inline void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

/* A GLB of a JSON text and optional BIN bytes: header, JSON chunk
 * (space-padded), BIN chunk (zero-padded). malloc'd. */
static inline unsigned char *make_glb(const char *json, const unsigned char *bin, size_t bin_size, size_t *size)
{
    size_t jlen = strlen(json), jpad = (jlen + 3u) & ~(size_t)3u, bpad = (bin_size + 3u) & ~(size_t)3u;
    size_t total = 12 + 8 + jpad + (bin_size ? 8 + bpad : 0);
    unsigned char *glb = (unsigned char *)calloc(1, total);
    memcpy(glb, "glTF", 4);
    put_u32(glb + 4, 2);
    put_u32(glb + 8, (uint32_t)total);
    put_u32(glb + 12, (uint32_t)jpad);
    memcpy(glb + 16, "JSON", 4);
    memcpy(glb + 20, json, jlen);
    memset(glb + 20 + jlen, ' ', jpad - jlen);
    if (bin_size) {
        unsigned char *c = glb + 20 + jpad;
        put_u32(c, (uint32_t)bpad);
        memcpy(c + 4, "BIN\0", 4);
        memcpy(c + 8, bin, bin_size);
    }
    *size = total;
    return glb;
}

/* The builder's document as a GLB (buffer 0 = the BIN chunk). malloc'd. */
static inline unsigned char *doc_glb(const doc_builder *b, const char *rest, size_t *size)
{
    char buffer[64];
    snprintf(buffer, sizeof buffer, "{\"byteLength\":%zu}", b->bin_size);
    char *json = doc_json(b, buffer, rest);
    unsigned char *glb = make_glb(json, b->bin, b->bin_size, size);
    free(json);
    return glb;
}

/* Sentinel for "output untouched". */
#define UNTOUCHED_ASSET ((amx_asset *)(uintptr_t)0x1234)

/* Loads data expecting failure with `code`: checks err, a message, *out
 * untouched and no live allocation. */
static inline void expect_failure_opts(const void *data, size_t size, const amx_gltf_options *opt, amx_result code,
                                       const char *message_part, int line)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = UNTOUCHED_ASSET;
    amx_error err = {AMX_OK, ""};
    amx_result r = amx_gltf_load(data, size, opt, &ta.allocator, &asset, &err);
    CHECK_MSG(r == code, "line %d: got %s, expected %s (%s)", line, amx_result_name(r), amx_result_name(code),
              err.message);
    CHECK_MSG(err.code == code, "line %d: err.code %s", line, amx_result_name(err.code));
    CHECK_MSG(err.message[0] != 0, "line %d: empty message", line);
    CHECK_MSG(!message_part || strstr(err.message, message_part), "line %d: message '%s' lacks '%s'", line,
              err.message, message_part ? message_part : "");
    CHECK_MSG(asset == UNTOUCHED_ASSET, "line %d: output pointer changed", line);
    CHECK_MSG(ta.live_blocks == 0, "line %d: %ld blocks leaked", line, ta.live_blocks);
    if (r == AMX_OK && asset != UNTOUCHED_ASSET)
        amx_asset_free(asset);
}

#define EXPECT_FAIL(json, code, part) expect_failure_opts((json), strlen(json), NULL, (code), (part), __LINE__)

/* Loads a text document that must succeed (counting allocator in ta). */
static inline amx_asset *load_ok(const void *data, size_t size, const amx_gltf_options *opt, amx_test_allocator *ta,
                                 int line)
{
    amx_asset *asset = NULL;
    amx_error err = {AMX_OK, ""};
    amx_result r = amx_gltf_load(data, size, opt, &ta->allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "line %d: load failed: %s: %s", line, amx_result_name(r), err.message);
    return r == AMX_OK ? asset : NULL;
}

#define LOAD_OK(text, ta) load_ok((text), strlen(text), NULL, (ta), __LINE__)

/* Evaluates channel `name` of animation `anim` at t; false when there is no such track. */
static inline bool eval_channel(const amx_asset *asset, const char *anim, const char *name, float t, amx_value *out)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t a, c;
    if (amx_animation_set_find_animation(set, anim, &a) != AMX_OK ||
        amx_animation_set_find_channel(set, name, &c) != AMX_OK)
        return false;
    const amx_track *track = amx_animation_set_track(set, a, c);
    return track && amx_track_eval(track, t, NULL, out) == AMX_OK;
}

#endif /* AMX_TEST_GLTF_COMMON_H */
