/* amx_asset_load_file / _memory: the one dispatch from a detected format to
 * its reader (animix/load.h). */
#include <stdio.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/formats.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "animix/load.h"
#include "internal.h"
#include "io/file_internal.h"

#define DEFAULT_MAX_FILE_SIZE ((size_t)1 << 30)

/* The last component of path. */
static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* The BVH name: options->name, else the path's stem, else "animation". */
static void bvh_name(const amx_load_options *o, char *out, size_t size)
{
    const char *stem = "";
    size_t len = 0;
    if (o->name)
        stem = o->name, len = strlen(o->name);
    else if (o->path)
        amx__path_stem(o->path, &stem, &len);
    if (len == 0)
        stem = "animation", len = strlen(stem);
    snprintf(out, size, "%.*s", (int)(len < size ? len : size - 1), stem);
}

/* glTF with external buffers resolved in path's folder (the current one
 * without a path). */
static amx_result load_gltf(const void *data, size_t size, const amx_load_options *o, amx_asset **out,
                            amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(o->allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "load: allocator needs both alloc and free");
    size_t dir_size = 0;
    char *dir = amx__path_directory(&a, o->path ? o->path : "", &dir_size);
    if (!dir)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "glTF: out of memory");
    amx_gltf_options g;
    memset(&g, 0, sizeof g);
    g.allow_outside_paths = o->allow_outside_paths;
    g.base_dir = dir;
    amx_result r = amx_gltf_load(data, size, &g, o->allocator, out, err);
    amx__free(&a, dir, dir_size);
    return r;
}

/* True when the text has an "asset" key, which every glTF document has. */
static bool mentions_gltf_asset(const void *data, size_t size)
{
    static const char key[] = "\"asset\"";
    size_t n = sizeof key - 1;
    for (size_t i = 0; i + n <= size; i++)
        if (memcmp((const char *)data + i, key, n) == 0)
            return true;
    return false;
}

/* A JSON text is the native format or a glTF document. */
static amx_result load_json(const void *data, size_t size, const amx_load_options *o, amx_asset **out,
                            amx_error *err)
{
    amx_result r = amx_asset_load_json((const char *)data, size, o->allocator, out, err);
    if (r != AMX_ERR_BAD_MAGIC || !mentions_gltf_asset(data, size))
        return r;
    if (err)
        memset(err, 0, sizeof *err);
    return load_gltf(data, size, o, out, err);
}

static amx_result not_readable(amx_error *err)
{
    return amx__fail(err, AMX_ERR_BAD_MAGIC, "not a file animix reads: neither .amx, .json, .gltf, .glb nor .bvh%s",
                     amx_assimp_available() ? ", nor a format of Assimp's (FBX, COLLADA, OBJ, ...)"
                                            : " (animix was built without Assimp, which reads FBX and COLLADA)");
}

amx_result amx_asset_load_memory(const void *data, size_t size, const amx_load_options *options, amx_asset **out,
                                 amx_error *err)
{
    amx_load_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    if (!out || (!data && size))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "load: NULL data or out");
    if (size == 0)
        return amx__fail(err, AMX_ERR_TRUNCATED, "empty file");
    char name[256];
    switch (amx_format_detect(data, size, o.path)) {
    case AMX_FORMAT_BINARY:
        return amx_asset_load_binary(data, size, o.allocator, out, err);
    case AMX_FORMAT_JSON:
        return load_json(data, size, &o, out, err);
    case AMX_FORMAT_GLTF:
    case AMX_FORMAT_GLB:
        return load_gltf(data, size, &o, out, err);
    case AMX_FORMAT_BVH:
        bvh_name(&o, name, sizeof name);
        return amx_bvh_load(data, size, name, NULL, o.allocator, out, err);
    case AMX_FORMAT_ASSIMP:
    case AMX_FORMAT_UNKNOWN:
    case AMX_FORMAT_COUNT:
        break;
    }
    if (!amx_assimp_available())
        return not_readable(err);
    return amx_assimp_load(data, size, o.path ? base_name(o.path) : NULL, o.allocator, out, err);
}

amx_result amx_asset_load_file(const char *path, const amx_load_options *options, amx_asset **out, amx_error *err)
{
    if (!path || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "load: NULL path or out");
    amx_load_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    o.path = path;
    amx_buffer file = {0};
    amx_result r = amx_read_file(path, o.max_file_size ? o.max_file_size : DEFAULT_MAX_FILE_SIZE, o.allocator,
                                 &file, err);
    if (r != AMX_OK)
        return r; /* amx_read_file's messages name the path */
    amx_error inner = {AMX_OK, ""};
    r = amx_asset_load_memory(file.data, file.size, &o, out, &inner);
    amx_buffer_free(&file);
    if (r == AMX_OK)
        return AMX_OK;
    size_t n = strlen(path);
    bool named = strncmp(inner.message, path, n) == 0 && inner.message[n] == ':';
    return named ? amx__fail(err, r, "%s", inner.message) : amx__fail(err, r, "%s: %s", path, inner.message);
}
