/* animix/asset.h - a loaded file's content: an animation set and skeletons.
 *
 * Importers (glTF, BVH, Assimp) and the native readers (binary .amx, JSON)
 * produce an amx_asset: one animation set (possibly without animations) and
 * zero or more named skeletons. Immutable once created; share it freely across
 * threads.
 *
 * Ownership: amx_asset_create takes ownership of the set and skeletons on
 * success (freed with the asset); on failure the caller keeps them. */
#ifndef AMX_ASSET_H
#define AMX_ASSET_H

#include "api.h"

#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "animation_set.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_asset amx_asset;

typedef struct amx_asset_desc {
    amx_animation_set *set;              /* required */
    amx_skeleton *const *skeletons;      /* [skeleton_count] */
    const char *const *skeleton_names;   /* [skeleton_count], unique, copied */
    uint32_t skeleton_count;
} amx_asset_desc;

/* AMX_ERR_INVALID_ARGUMENT (NULL set or entries), AMX_ERR_DUPLICATE_NAME. */
AMX_API amx_result amx_asset_create(const amx_asset_desc *desc, const amx_allocator *allocator, amx_asset **out,
                                    amx_error *err);
AMX_API void amx_asset_free(amx_asset *asset);

/* A new asset holding deep copies of base's animations, templates and
 * skeletons (same names, same order) followed by copies of extra[extra_count]
 * (e.g. animations made at run time with amx_additive_animation or
 * amx_retarget_animation), for saving or playing them together. The inputs
 * are only read (the caller still owns and frees extra). Errors:
 * AMX_ERR_INVALID_ARGUMENT (NULL base or out, NULL extra entries, half-set
 * allocator), AMX_ERR_DUPLICATE_NAME (an extra animation named like another
 * one), AMX_ERR_TYPE_MISMATCH (an extra track of another type than the
 * base's channel of that name), AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. */
AMX_API amx_result amx_asset_add_animations(const amx_asset *base, const amx_animation *const *extra,
                                            uint32_t extra_count, const amx_allocator *allocator, amx_asset **out,
                                            amx_error *err);

AMX_API const amx_animation_set *amx_asset_animation_set(const amx_asset *asset);
AMX_API uint32_t amx_asset_skeleton_count(const amx_asset *asset);
AMX_API const amx_skeleton *amx_asset_skeleton(const amx_asset *asset, uint32_t index);
AMX_API const char *amx_asset_skeleton_name(const amx_asset *asset, uint32_t index);
AMX_API amx_result amx_asset_find_skeleton(const amx_asset *asset, const char *name, uint32_t *index);

/* A block of bytes produced by a writer; free it with amx_buffer_free. */
typedef struct amx_buffer {
    void *data;
    size_t size;             /* bytes of content */
    size_t capacity;         /* bytes allocated (>= size) */
    amx_allocator allocator; /* the one it was allocated with */
} amx_buffer;

AMX_API void amx_buffer_free(amx_buffer *buffer);

/* Reads a whole regular file into a buffer (one NUL byte follows the
 * content, not counted in size, so text parsers may rely on it). The file is
 * opened without blocking; a directory, FIFO, socket or device is refused
 * with AMX_ERR_IO before any byte is read. AMX_ERR_IO with the path and the
 * system's reason; AMX_ERR_LIMIT when larger than max_size (0 = no limit). */
AMX_API amx_result amx_read_file(const char *path, size_t max_size, const amx_allocator *allocator, amx_buffer *out,
                                 amx_error *err);

/* Writes size bytes to path through a temporary file "<path>.partial" renamed
 * over path at the end, so that a failure leaves path as it was and no
 * partial file (AMX_ERR_IO with the path and the system's reason;
 * AMX_ERR_INVALID_ARGUMENT for NULL path, or NULL data with size > 0). */
AMX_API amx_result amx_write_file(const char *path, const void *data, size_t size, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ASSET_H */
