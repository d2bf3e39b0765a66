/* GLB container: a 12-byte header (magic "glTF", version 2, total length)
 * followed by chunks (length, type, data): the JSON chunk first, then an
 * optional BIN chunk; chunks of other types are skipped. All fields are
 * little-endian and read byte by byte; every bound is checked by subtraction. */
#include <string.h>

#include "gltf_internal.h"

#define GLB_MAGIC 0x46546C67u      /* "glTF" */
#define GLB_CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define GLB_CHUNK_BIN 0x004E4942u  /* "BIN\0" */
#define GLB_HEADER_SIZE 12u
#define GLB_CHUNK_HEADER_SIZE 8u

bool amx__gltf_looks_glb(const unsigned char *data, size_t size)
{
    size_t n = size < 4 ? size : 4;
    return n > 0 && memcmp(data, "glTF", n) == 0;
}

static amx_result check_header(const unsigned char *data, size_t size, size_t *total, amx_error *err)
{
    if (size < 4)
        return amx__fail(err, AMX_ERR_TRUNCATED, "GLB: %zu bytes, shorter than the magic", size);
    if (amx__gltf_u32le(data) != GLB_MAGIC)
        return amx__fail(err, AMX_ERR_BAD_MAGIC, "GLB: bad magic (not \"glTF\")");
    if (size < GLB_HEADER_SIZE)
        return amx__fail(err, AMX_ERR_TRUNCATED, "GLB: %zu bytes, shorter than the 12-byte header", size);
    uint32_t version = amx__gltf_u32le(data + 4);
    if (version != 2)
        return amx__fail(err, AMX_ERR_BAD_VERSION, "GLB: container version %u, only 2 is supported", version);
    uint32_t length = amx__gltf_u32le(data + 8);
    if (length > size)
        return amx__fail(err, AMX_ERR_TRUNCATED, "GLB: header length %u, but only %zu bytes", length, size);
    if (length < GLB_HEADER_SIZE + GLB_CHUNK_HEADER_SIZE)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "GLB: header length %u leaves no room for the JSON chunk",
                         length);
    *total = length;
    return AMX_OK;
}

/* Records chunk number `index` of `type` (data at p, len bytes). */
static amx_result take_chunk(uint32_t index, uint32_t type, const unsigned char *p, uint32_t len,
                             amx_gltf_glb *out, amx_error *err)
{
    if (index == 0) {
        if (type != GLB_CHUNK_JSON)
            return amx__fail(err, AMX_ERR_INVALID_DATA, "GLB: the first chunk is not JSON (type 0x%08x)", type);
        if (len == 0)
            return amx__fail(err, AMX_ERR_INVALID_DATA, "GLB: empty JSON chunk");
        out->json = p;
        out->json_size = len;
        return AMX_OK;
    }
    if (type == GLB_CHUNK_JSON)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "GLB: chunk %u: a second JSON chunk", index);
    if (type == GLB_CHUNK_BIN) {
        if (out->bin)
            return amx__fail(err, AMX_ERR_INVALID_DATA, "GLB: chunk %u: a second BIN chunk", index);
        out->bin = p;
        out->bin_size = len;
    }
    return AMX_OK; /* other chunk types are skipped */
}

amx_result amx__gltf_glb_parse(const unsigned char *data, size_t size, amx_gltf_glb *out, amx_error *err)
{
    size_t total = 0;
    amx_result r = check_header(data, size, &total, err);
    if (r != AMX_OK)
        return r;
    amx_gltf_glb glb = {0};
    size_t at = GLB_HEADER_SIZE;
    for (uint32_t index = 0; at < total; index++) {
        if (total - at < GLB_CHUNK_HEADER_SIZE)
            return amx__fail(err, AMX_ERR_TRUNCATED, "GLB: chunk %u: header cut at byte %zu", index, at);
        uint32_t len = amx__gltf_u32le(data + at), type = amx__gltf_u32le(data + at + 4);
        at += GLB_CHUNK_HEADER_SIZE;
        if (len > total - at)
            return amx__fail(err, AMX_ERR_TRUNCATED, "GLB: chunk %u: length %u exceeds the %zu bytes left",
                             index, len, total - at);
        r = take_chunk(index, type, data + at, len, &glb, err);
        if (r != AMX_OK)
            return r;
        at += len;
    }
    *out = glb;
    return AMX_OK;
}
