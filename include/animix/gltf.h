/* animix/gltf.h - glTF 2.0 importer (.gltf with embedded or external buffers, .glb).
 *
 * Reads the animations and skins of a glTF document into an amx_asset:
 * - each animation becomes an animation of the same name ("animation<i>" when
 *   unnamed); its channels are named "<node>.pos", "<node>.rotquat",
 *   "<node>.scale" and "<node>.morph<i>" (morph target weights, float), where
 *   <node> is the node's name, "node<index>" when unnamed, with "#<index>"
 *   appended to names used by more than one node;
 * - samplers keep glTF's exact semantics: STEP -> CONSTANT tracks, LINEAR ->
 *   LINEAR (rotations: shortest-arc slerp), CUBICSPLINE -> BEZIER tracks with
 *   the in/out tangents (the glTF Hermite curve; rotations normalised);
 * - each skin becomes a skeleton of the skin's name ("skin<i>"): its joints in
 *   an order where parents precede children, parents from the node hierarchy,
 *   rest pose from the nodes' TRS, inverse bind matrices from the skin.
 *
 * Validation: GLB header and chunks, JSON syntax, accessor and buffer-view
 * bounds, component types and counts, sparse accessors, sampler input/output
 * count agreement, finite and strictly increasing key times, node cycles, and
 * the limits below. Every failure returns a specific code and an amx_error
 * message naming the object ("animation 2 channel 5: key times not strictly
 * increasing at key 17"); no partial asset is returned.
 *
 * The JSON is parsed with cJSON, which allocates with malloc (its hooks are
 * process-global, so animix leaves them alone); everything animix builds uses
 * the given allocator. Thread-safe for distinct calls. */
#ifndef AMX_GLTF_H
#define AMX_GLTF_H

#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_gltf_options {
    /* Directory against which relative buffer URIs are resolved (NULL: external
     * buffers are refused with AMX_ERR_IO unless read_file is set). */
    const char *base_dir;
    /* Optional reader for external URIs; returns AMX_OK and a buffer to release. */
    amx_result (*read_file)(void *user, const char *uri, amx_buffer *out);
    void *user;
    uint32_t max_nodes;     /* default 65536 */
    uint32_t max_keys;      /* per sampler, default 2^24 */
    size_t max_file_size;   /* per file, default 1 GiB */
} amx_gltf_options;

/* Loads a .gltf (JSON) or .glb (binary) document from memory. options may be NULL. */
amx_result amx_gltf_load(const void *data, size_t size, const amx_gltf_options *options,
                         const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path and loads it, resolving external buffers next to it. */
amx_result amx_gltf_load_file(const char *path, const amx_gltf_options *options, const amx_allocator *allocator,
                              amx_asset **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_GLTF_H */
