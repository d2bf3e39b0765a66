/* animix/assimp.h - importer for FBX, COLLADA and the other formats Assimp
 * reads (optional: built when Debian's libassimp-dev is found; then
 * AMX_HAVE_ASSIMP is 1 in the library and amx_assimp_available() is true).
 *
 * Each aiAnimation becomes an animation (its name, or "animation<i>"); each
 * aiNodeAnim channel gives "<node>.pos" (LINEAR vec3), "<node>.rotquat"
 * (LINEAR quat, shortest arc; Assimp stores w first) and "<node>.scale";
 * key times are converted from ticks with mTicksPerSecond (25 when 0). The node
 * hierarchy under the animated nodes' common root becomes one skeleton
 * ("skeleton"), rest pose from the nodes' transforms; bone offset matrices give
 * the inverse binds where meshes define them. glTF files are refused here:
 * Assimp 5.2 loses glTF interpolation modes, use gltf.h.
 * Thread-safe for distinct calls. */
#ifndef AMX_ASSIMP_H
#define AMX_ASSIMP_H

#include <stdbool.h>
#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* True when the library was built with Assimp. */
bool amx_assimp_available(void);

/* Imports from memory; hint is the file extension ("fbx", "dae", ...).
 * AMX_ERR_UNSUPPORTED when built without Assimp or for glTF. */
amx_result amx_assimp_load(const void *data, size_t size, const char *hint, const amx_allocator *allocator,
                           amx_asset **out, amx_error *err);
amx_result amx_assimp_load_file(const char *path, const amx_allocator *allocator, amx_asset **out,
                                amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ASSIMP_H */
