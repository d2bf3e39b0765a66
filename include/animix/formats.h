/* animix/formats.h - file formats animix reads and writes, and their detection.
 * Part of the core library. Pure functions: thread-safe, no allocation. */
#ifndef AMX_FORMATS_H
#define AMX_FORMATS_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum amx_format {
    AMX_FORMAT_UNKNOWN,
    AMX_FORMAT_BINARY, /* native .amx */
    AMX_FORMAT_JSON,   /* native JSON text */
    AMX_FORMAT_GLTF,   /* glTF 2.0 JSON */
    AMX_FORMAT_GLB,    /* glTF 2.0 binary container */
    AMX_FORMAT_BVH,    /* Biovision hierarchy */
    AMX_FORMAT_ASSIMP, /* anything Assimp reads (FBX, COLLADA, ...) */
    AMX_FORMAT_COUNT
} amx_format;

/* The format of a file from its first bytes (magic numbers), then from its
 * name's extension (path may be NULL), then a '{' means JSON.
 * A .json file holding a glTF document is told apart by the reader. */
AMX_API amx_format amx_format_detect(const void *data, size_t size, const char *path);
/* "amx", "json", "gltf", "glb", "bvh", "assimp" or "unknown". */
AMX_API const char *amx_format_name(amx_format format);

#ifdef __cplusplus
}
#endif

#endif /* AMX_FORMATS_H */
