/* animix/load.h - loading a file of any supported format (libanimix_io).
 *
 * One call reads an asset from any file animix reads: the native .amx and
 * JSON formats, glTF 2.0 (.gltf, .glb, or a .json holding a glTF document),
 * BVH, and, when built with Assimp, Assimp's formats (FBX, COLLADA, ...).
 * The format comes from amx_format_detect (magic bytes, then the name's
 * extension); bytes no reader knows are AMX_ERR_BAD_MAGIC with a message
 * listing what animix reads. Each format's own options keep their defaults
 * except the few below; for anything finer call the format's loader
 * (gltf.h, bvh.h, assimp.h, json_format.h, amx_format.h).
 *
 * Ownership: on success *out owns a new asset (amx_asset_free); on failure
 * *out is untouched and nothing stays allocated. Thread-safe for distinct
 * calls (see each reader's header). */
#ifndef AMX_LOAD_H
#define AMX_LOAD_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_load_options {
    const amx_allocator *allocator; /* NULL: the C library's */
    /* Memory loads: the file's path or name, for the detection by extension,
     * the folder of glTF external buffers (none without a '/' in it: the
     * current folder) and the BVH name; amx_asset_load_file sets it. */
    const char *path;
    /* BVH: the animation's (and skeleton's) name (NULL: path's stem, else
     * "animation"). */
    const char *name;
    bool allow_outside_paths; /* glTF: amx_gltf_options.allow_outside_paths */
    size_t max_file_size;     /* amx_asset_load_file: largest file read (0: 1 GiB) */
} amx_load_options;

/* Reads path and loads it; messages are prefixed with the path. Errors: the
 * reader's, AMX_ERR_IO / AMX_ERR_LIMIT for the file (amx_read_file),
 * AMX_ERR_BAD_MAGIC for a format animix does not read, AMX_ERR_TRUNCATED
 * for an empty file, AMX_ERR_INVALID_ARGUMENT for NULL path or out. */
AMX_API amx_result amx_asset_load_file(const char *path, const amx_load_options *options, amx_asset **out,
                                       amx_error *err);
/* Loads size bytes at data, the format detected from them and options->path. */
AMX_API amx_result amx_asset_load_memory(const void *data, size_t size, const amx_load_options *options,
                                         amx_asset **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_LOAD_H */
