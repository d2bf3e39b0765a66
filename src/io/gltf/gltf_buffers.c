/* Buffers, loaded on first use: the GLB BIN chunk (buffer 0 without a URI), a
 * base64 data: URI, or an external file (options->read_file, else a path
 * relative to options->base_dir) under the access policy below. Other
 * schemes are refused (AMX_ERR_INVALID_DATA). A buffer holds at least its
 * byteLength. */
#if defined(__unix__) || defined(__APPLE__)
#define _XOPEN_SOURCE 700
#include <limits.h>
#include <stdlib.h>
#define AMX_HAVE_REALPATH 1
#endif
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"
#include "io/file_internal.h"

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

/* ---- external files: the access policy ----
 * By default a uri may name only a regular file inside the folder of the
 * document (base_dir): its percent-decoded path must be relative, may not
 * climb out with "..", and, once symbolic links are resolved, must still lie
 * inside the folder. allow_outside_paths lifts the three checks. read_file,
 * when set, gets the path after the first two checks (links are its own
 * business). Only byteLength bytes are read. */

/* A buffer's uri in messages. */
typedef struct uri_scope {
    amx_gltf_doc *d;
    uint32_t index;
    const char *uri;
} uri_scope;

static amx_result refuse(const uri_scope *u, const char *why)
{
    return amx__fail(u->d->err, AMX_ERR_INVALID_DATA,
                     "buffer %u: uri '%.60s' %s, refused (allow_outside_paths lifts this)", u->index, u->uri, why);
}

#ifdef AMX_HAVE_REALPATH
/* Refuses a file whose real path (links resolved) is outside base_dir's. */
static amx_result check_inside(const uri_scope *u, const char *base_dir, const char *full, char real[PATH_MAX])
{
    char dir[PATH_MAX];
    if (!realpath(base_dir, dir))
        return amx__fail(u->d->err, AMX_ERR_IO, "buffer %u ('%.60s'): folder '%.60s': %s", u->index, u->uri, base_dir,
                         strerror(errno));
    if (!realpath(full, real))
        return amx__fail(u->d->err, AMX_ERR_IO, "buffer %u ('%.60s'): %s", u->index, u->uri, strerror(errno));
    size_t n = strlen(dir);
    bool inside = strncmp(real, dir, n) == 0 && (real[n] == '/' || (n == 1 && dir[0] == '/'));
    return inside ? AMX_OK : refuse(u, "leads outside the folder of the file through a symbolic link");
}
#endif

/* "<base_dir>/<path>" (path alone when absolute), allocated. */
static char *join_path(amx_gltf_doc *d, const char *base_dir, const char *path, size_t *size)
{
    bool absolute = path[0] == '/';
    size_t dir_len = absolute ? 0 : strlen(base_dir), path_len = strlen(path);
    bool slash = dir_len > 0 && base_dir[dir_len - 1] != '/';
    if (!amx__size_mad(1, dir_len + path_len, (size_t)slash + 1, size))
        return NULL;
    char *full = (char *)amx__alloc(&d->alloc, *size, 1);
    if (!full)
        return NULL;
    memcpy(full, base_dir, dir_len);
    if (slash)
        full[dir_len] = '/';
    memcpy(full + dir_len + (size_t)slash, path, path_len + 1);
    return full;
}

/* Reads the first `length` bytes of path (relative to base_dir) under the policy. */
static amx_result read_under_base(const uri_scope *u, const char *path, size_t length, amx_buffer *file)
{
    amx_gltf_doc *d = u->d;
    if (!d->opt.base_dir)
        return amx__fail(d->err, AMX_ERR_IO,
                         "buffer %u ('%.60s'): an external buffer needs options->base_dir or read_file", u->index,
                         u->uri);
    size_t full_size = 0;
    char *full = join_path(d, d->opt.base_dir, path, &full_size);
    if (!full)
        return amx__gltf_oom(d, "buffer path");
    const char *open_path = full;
    amx_result r = AMX_OK;
#ifdef AMX_HAVE_REALPATH
    char real[PATH_MAX];
    if (!d->opt.allow_outside_paths) {
        r = check_inside(u, d->opt.base_dir, full, real);
        open_path = real;
    }
#endif
    amx_error inner = {AMX_OK, ""};
    if (r == AMX_OK && (r = amx__read_file_part(open_path, length, d->opt.max_file_size, &d->alloc, file, &inner)) !=
                           AMX_OK) {
        char what[AMX_GLTF_WHAT_SIZE + 64];
        snprintf(what, sizeof what, "buffer %u ('%.60s')", u->index, u->uri);
        r = amx__gltf_wrap(d, r, &inner, what);
    }
    amx__free(&d->alloc, full, full_size);
    return r;
}

static amx_result read_with_callback(const uri_scope *u, const char *path, size_t length, amx_buffer *file)
{
    amx_gltf_doc *d = u->d;
    amx_result r = d->opt.read_file(d->opt.user, path, length, file);
    if (r != AMX_OK)
        return amx__fail(d->err, r, "buffer %u ('%.60s'): read_file failed: %s", u->index, u->uri,
                         amx_result_str(r));
    if (!file->allocator.alloc && !file->allocator.free) /* zero allocator: the C library's */
        amx__allocator_resolve(NULL, &file->allocator);
    if (d->opt.max_file_size && file->size > d->opt.max_file_size) {
        amx_buffer_free(file);
        return amx__fail(d->err, AMX_ERR_LIMIT, "buffer %u ('%.60s'): more than %zu bytes", u->index, u->uri,
                         d->opt.max_file_size);
    }
    return AMX_OK;
}

/* Applies the policy to the decoded path (normalised in place) and reads it. */
static amx_result read_external(const uri_scope *u, char *path, size_t length, amx_buffer *file)
{
    if (!u->d->opt.allow_outside_paths) {
        if (path[0] == '/' || path[0] == '\\')
            return refuse(u, "is an absolute path");
        if (!amx__gltf_normalize_relative(path, path))
            return refuse(u, "leads outside the folder of the file");
    }
    return u->d->opt.read_file ? read_with_callback(u, path, length, file) : read_under_base(u, path, length, file);
}

static amx_result load_external(amx_gltf_doc *d, uint32_t index, amx_gltf_buffer *b)
{
    size_t size = strlen(b->uri) + 1;
    char *path = (char *)amx__alloc(&d->alloc, size, 1);
    if (!path)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "buffer %u: out of memory", index);
    uri_scope u = {d, index, b->uri};
    amx_result r = AMX_OK;
    if (!amx__gltf_percent_decode(b->uri, path))
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: malformed percent-encoding in its uri", index);
    amx_buffer file = {0};
    if (r == AMX_OK)
        r = read_external(&u, path, b->size, &file);
    if (r == AMX_OK && file.size < b->size) {
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u ('%.60s'): byteLength %zu, but the file has %zu bytes",
                      index, b->uri, b->size, file.size);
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
    case AMX_GLTF_URI_ABSOLUTE:
        return load_external(d, index, b);
    case AMX_GLTF_URI_SCHEME:
    case AMX_GLTF_URI_COUNT:
        break;
    }
    return amx__fail(d->err, AMX_ERR_INVALID_DATA, "buffer %u: uri '%.60s': its scheme is not read (only data: URIs and paths)",
                     index, b->uri);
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
