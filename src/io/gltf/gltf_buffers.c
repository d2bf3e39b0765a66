/* Buffers, loaded on first use: the GLB BIN chunk (buffer 0 without a URI), a
 * base64 data: URI, or an external file (options->read_file, else a path
 * relative to options->base_dir). Other schemes and absolute paths are
 * refused (AMX_ERR_UNSUPPORTED). A buffer holds at least its byteLength. */
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"

amx_result amx__gltf_buffers_init(amx_gltf_doc *d)
{
    const cJSON **table = NULL;
    uint32_t count = 0;
    amx_result r = amx__gltf_table(d, "buffers", &table, &count);
    if (r != AMX_OK || count == 0)
        return r;
    d->buffers = (amx_gltf_buffer *)amx__gltf_alloc_array(d, count, sizeof *d->buffers);
    if (!d->buffers) {
        amx__gltf_free_array(d, (void *)table, count, sizeof *table);
        return amx__gltf_oom(d, "buffers");
    }
    memset(d->buffers, 0, count * sizeof *d->buffers);
    d->buffer_count = count;
    for (uint32_t i = 0; i < count && r == AMX_OK; i++) {
        char what[AMX_GLTF_WHAT_SIZE];
        uint64_t length = 0;
        snprintf(what, sizeof what, "buffer %u", i);
        r = amx__gltf_uint(d, table[i], "byteLength", true, 0, 1, SIZE_MAX, &length, what);
        if (r == AMX_OK)
            r = amx__gltf_string(d, table[i], "uri", &d->buffers[i].uri, what);
        d->buffers[i].size = (size_t)length;
    }
    amx__gltf_free_array(d, (void *)table, count, sizeof *table);
    return r;
}

static amx_result load_bin_chunk(amx_gltf_doc *d, uint32_t index, amx_gltf_buffer *b)
{
    if (!d->is_glb || index != 0 || !d->bin)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: no uri%s", index,
                         d->is_glb ? " (only buffer 0 may use the GLB BIN chunk, and there is none)" : "");
    if (d->bin_size < b->size)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: byteLength %zu, but the BIN chunk has %zu bytes",
                         index, b->size, d->bin_size);
    b->data = d->bin;
    return AMX_OK;
}

static amx_result load_data_uri(amx_gltf_doc *d, uint32_t index, amx_gltf_buffer *b)
{
    const char *payload;
    size_t len, size;
    if (!amx__gltf_data_uri_payload(b->uri, &payload, &len))
        return amx__fail(d->err, AMX_ERR_UNSUPPORTED, "buffer %u: data URI is not base64-encoded", index);
    if (!amx__gltf_base64_size(payload, len, &size))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: base64 payload of invalid length", index);
    if (size < b->size)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: byteLength %zu, but the data URI holds %zu bytes",
                         index, b->size, size);
    unsigned char *bytes = (unsigned char *)amx__alloc(&d->alloc, size, 16);
    if (!bytes)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "buffer %u: out of memory (%zu bytes)", index, size);
    if (!amx__gltf_base64_decode(payload, len, bytes)) {
        amx__free(&d->alloc, bytes, size);
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: invalid base64 character", index);
    }
    b->decoded = bytes;
    b->decoded_size = size;
    b->data = bytes;
    return AMX_OK;
}

/* Reads `path` (already percent-decoded) through read_file or under base_dir. */
static amx_result read_external(amx_gltf_doc *d, uint32_t index, const char *path, amx_buffer *file)
{
    amx_error inner = {AMX_OK, ""};
    char what[AMX_GLTF_WHAT_SIZE + 64];
    snprintf(what, sizeof what, "buffer %u ('%.60s')", index, path);
    if (d->opt.read_file) {
        amx_result r = d->opt.read_file(d->opt.user, path, file);
        if (r != AMX_OK)
            return amx__fail(d->err, r, "%s: read_file failed: %s", what, amx_result_str(r));
        if (!file->allocator.alloc && !file->allocator.free) /* zero allocator: the C library's */
            amx__allocator_resolve(NULL, &file->allocator);
        if (d->opt.max_file_size && file->size > d->opt.max_file_size) {
            amx_buffer_free(file);
            return amx__fail(d->err, AMX_ERR_LIMIT, "%s: more than %zu bytes", what, d->opt.max_file_size);
        }
        return AMX_OK;
    }
    if (!d->opt.base_dir)
        return amx__fail(d->err, AMX_ERR_IO, "%s: an external buffer needs options->base_dir or read_file", what);
    size_t dir_len = strlen(d->opt.base_dir), path_len = strlen(path), full_size;
    bool slash = dir_len > 0 && d->opt.base_dir[dir_len - 1] != '/';
    if (!amx__size_mad(1, dir_len + path_len, (size_t)slash + 1, &full_size))
        return amx__fail(d->err, AMX_ERR_LIMIT, "%s: path too long", what);
    char *full = (char *)amx__alloc(&d->alloc, full_size, 1);
    if (!full)
        return amx__gltf_oom(d, what);
    memcpy(full, d->opt.base_dir, dir_len);
    if (slash)
        full[dir_len] = '/';
    memcpy(full + dir_len + (size_t)slash, path, path_len + 1);
    amx_result r = amx_read_file(full, d->opt.max_file_size, &d->alloc, file, &inner);
    amx__free(&d->alloc, full, full_size);
    return r == AMX_OK ? AMX_OK : amx__gltf_wrap(d, r, &inner, what);
}

static amx_result load_external(amx_gltf_doc *d, uint32_t index, amx_gltf_buffer *b)
{
    size_t size = strlen(b->uri) + 1;
    char *path = (char *)amx__alloc(&d->alloc, size, 1);
    if (!path)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "buffer %u: out of memory", index);
    amx_result r = AMX_OK;
    if (!amx__gltf_percent_decode(b->uri, path))
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: malformed percent-encoding in its uri", index);
    amx_buffer file = {0};
    if (r == AMX_OK)
        r = read_external(d, index, path, &file);
    if (r == AMX_OK && file.size < b->size) {
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u ('%.60s'): byteLength %zu, but the file has %zu bytes",
                      index, path, b->size, file.size);
        amx_buffer_free(&file);
    }
    amx__free(&d->alloc, path, size);
    if (r != AMX_OK)
        return r;
    b->file = file;
    b->data = (const unsigned char *)file.data;
    return AMX_OK;
}

static amx_result load_buffer(amx_gltf_doc *d, uint32_t index, amx_gltf_buffer *b)
{
    if (!b->uri)
        return load_bin_chunk(d, index, b);
    switch (amx__gltf_uri_kind(b->uri)) {
    case AMX_GLTF_URI_DATA:
        return load_data_uri(d, index, b);
    case AMX_GLTF_URI_RELATIVE:
        return load_external(d, index, b);
    case AMX_GLTF_URI_ABSOLUTE:
        return amx__fail(d->err, AMX_ERR_UNSUPPORTED, "buffer %u: absolute path '%.60s' not supported", index,
                         b->uri);
    case AMX_GLTF_URI_SCHEME:
    case AMX_GLTF_URI_COUNT:
        break;
    }
    return amx__fail(d->err, AMX_ERR_UNSUPPORTED, "buffer %u: URI scheme of '%.60s' not supported", index, b->uri);
}

amx_result amx__gltf_buffer_get(amx_gltf_doc *d, uint32_t index, const unsigned char **data, size_t *size)
{
    if (index >= d->buffer_count)
        return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "buffer %u: out of range (%u buffers)", index,
                         d->buffer_count);
    amx_gltf_buffer *b = &d->buffers[index];
    if (!b->loaded) {
        amx_result r = load_buffer(d, index, b);
        if (r != AMX_OK)
            return r;
        b->loaded = true;
    }
    *data = b->data;
    *size = b->size;
    return AMX_OK;
}

void amx__gltf_buffers_free(amx_gltf_doc *d)
{
    for (uint32_t i = 0; i < d->buffer_count; i++) {
        amx__free(&d->alloc, d->buffers[i].decoded, d->buffers[i].decoded_size);
        amx_buffer_free(&d->buffers[i].file);
    }
    amx__gltf_free_array(d, d->buffers, d->buffer_count, sizeof *d->buffers);
    d->buffers = NULL;
    d->buffer_count = 0;
}
