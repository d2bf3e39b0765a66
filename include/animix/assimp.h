/* animix/assimp.h - importer for FBX, COLLADA and the other formats Assimp
 * reads (optional: built when Debian's libassimp-dev is found; then
 * AMX_HAVE_ASSIMP is 1 in the library and amx_assimp_available() is true).
 *
 * Import settings: FBX pivot helper nodes are folded into the nodes (no
 * "<node>_$AssimpFbx$_..." names), Assimp adds no placeholder skeleton mesh,
 * no post-processing.
 *
 * Animations: each aiAnimation becomes an animation named after it, or
 * "animation<i>" when unnamed, or "<name>#<i>" when an earlier one has the
 * name (i: its index). Each aiNodeAnim channel gives LINEAR tracks
 * "<node>.pos" (vec3), "<node>.rotquat" (quat: Assimp stores w first;
 * normalised, hemisphere-aligned key to key) and "<node>.scale" (vec3), where
 * <node> is the node's bone name in the skeleton (else the channel's node
 * name). Key times are ticks / mTicksPerSecond (25 when 0); a key repeating
 * the previous one (same tick, same value) is dropped, any other key not
 * strictly after the previous one is AMX_ERR_KEYS_NOT_INCREASING naming the
 * animation, the track and the key. The declared duration is kept as the
 * animation's minimum end time. Mesh and morph animation channels are ignored.
 *
 * Skeleton ("skeleton", absent when nothing is animated or skinned): the
 * scene's root node and every node on a path from it to an animated node or
 * a mesh bone, parents first. Rooting it at the scene root keeps every
 * ancestor's transform (model space = scene space). Rest pose: each node's
 * local transform decomposed to T R S (shear dropped, a mirror becomes a
 * negative x scale). Inverse bind: the mesh bone's mOffsetMatrix (mesh space
 * to bone space) for nodes that are mesh bones, else the inverse of the rest
 * model matrix. Bone names are node names; an unnamed node is "node<i>", a
 * repeated name "<name>#<i>" (i: the node's pre-order index).
 *
 * glTF is refused (AMX_ERR_UNSUPPORTED) by hint/extension ("gltf", "glb"),
 * by the "glTF" magic or when the data is JSON: Assimp 5.2 loses glTF
 * interpolation modes, use gltf.h. Errors: AMX_ERR_PARSE with Assimp's
 * message when Assimp cannot read the data, AMX_ERR_TRUNCATED for empty data,
 * AMX_ERR_LIMIT beyond 4 GiB, the track / skeleton / animation codes for bad
 * content (messages name the object), AMX_ERR_IO for files. On failure *out is
 * untouched and nothing stays allocated.
 *
 * Memory: what animix keeps goes through the allocator; Assimp's own
 * temporary scene uses Assimp's allocator (C++ new) and is released before
 * returning. Distinct calls may run on distinct threads, but Assimp keeps the
 * text of its last error in a process-wide string, so under concurrent
 * failures a message may report another call's Assimp error. */
#ifndef AMX_ASSIMP_H
#define AMX_ASSIMP_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* True when the library was built with Assimp. */
AMX_API bool amx_assimp_available(void);

/* Imports from memory; hint is the file extension ("fbx", ".dae", or a file
 * name; may be NULL) used to pick Assimp's reader and to name the data in
 * messages. AMX_ERR_UNSUPPORTED when built without Assimp or for glTF. */
AMX_API amx_result amx_assimp_load(const void *data, size_t size, const char *hint, const amx_allocator *allocator,
                                   amx_asset **out, amx_error *err);
AMX_API amx_result amx_assimp_load_file(const char *path, const amx_allocator *allocator, amx_asset **out,
                                        amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ASSIMP_H */
