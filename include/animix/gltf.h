/* animix/gltf.h - glTF 2.0 importer (.gltf with embedded or external buffers, .glb).
 *
 * Reads the animations and skins of a glTF document into an amx_asset:
 * - each animation becomes an animation of the same name ("animation<i>" when
 *   unnamed; "#<index>" appended to names used by several animations); its
 *   channels are named "<node>.pos", "<node>.rotquat", "<node>.scale" and
 *   "<node>.morph<i>" (morph target weights, float), where <node> is the
 *   node's name, "node<index>" when unnamed, with "#<index>" appended to names
 *   used by more than one node (each of them);
 * - samplers keep glTF's exact semantics: STEP -> CONSTANT tracks, LINEAR ->
 *   LINEAR (rotations: shortest-arc slerp), CUBICSPLINE -> BEZIER tracks with
 *   the in/out tangents (the glTF Hermite curve; rotations normalised). Tracks
 *   hold their first / last value outside their keys and do not loop;
 * - channels without a target node and KHR_animation_pointer channels are skipped;
 * - each skin becomes a skeleton of the skin's name ("skin<i>", deduplicated
 *   like nodes): its joints in their skin order except that parents come
 *   first, the parent of a joint being its nearest ancestor node that is a
 *   joint of the same skin; rest pose from the nodes' TRS (or decomposed
 *   matrix), inverse bind matrices from the skin (identity when absent); bones
 *   are named like the nodes, so the channels above drive them.
 * A document without animations or skins gives an asset whose set has no
 * animations.
 *
 * Accepted data: key times FLOAT SCALAR; outputs FLOAT or normalised 8/16-bit
 * integers (c/255, max(c/127, -1), c/65535, max(c/32767, -1)), plus plain
 * 8/16-bit integers for translation and scale (KHR_mesh_quantization); inverse
 * bind matrices FLOAT MAT4. Buffer URIs: base64 data: URIs, or relative paths
 * (percent-decoded, subdirectories and ".." allowed) read through
 * options->read_file, else under options->base_dir; other schemes and
 * absolute paths are refused (AMX_ERR_UNSUPPORTED), and so is meshopt
 * compression. Buffers are loaded only when an animation or a skin uses them.
 *
 * Validation, with its codes: GLB header and chunks (AMX_ERR_BAD_MAGIC, _BAD_VERSION,
 * _TRUNCATED for a cut file or a chunk longer than the file, _INVALID_DATA for
 * chunk order); JSON syntax (_PARSE); input that is neither JSON nor GLB
 * (_BAD_MAGIC); asset.version not 2.x (_BAD_VERSION); schema violations,
 * accessor and buffer-view bounds, component types and counts, sparse data,
 * sampler input/output count agreement, two parents (_INVALID_DATA); indices
 * out of range, sparse indices >= count (_INDEX_RANGE); key times not finite
 * (_NON_FINITE) or not strictly increasing (_KEYS_NOT_INCREASING); node cycles
 * (_CYCLE); the limits below (_LIMIT); files (_IO). Errors of the track,
 * animation and skeleton builders keep their codes (e.g. AMX_ERR_VALUE_RANGE
 * for a zero quaternion key). Every failure returns its code and an amx_error
 * message naming the object ("animation 2 channel 5: key times not strictly
 * increasing at key 17"); no partial asset is returned and *out is untouched.
 *
 * The JSON is parsed with cJSON, which allocates with malloc (its hooks are
 * process-global, so animix leaves them alone); everything animix builds uses
 * the given allocator. Thread-safe for distinct calls (cJSON records the
 * position of a syntax error in a global variable animix never reads). */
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
    /* Optional reader for external URIs, used instead of base_dir when set: gets
     * the percent-decoded relative URI and returns AMX_OK and a buffer the
     * importer releases with amx_buffer_free (a zero allocator in it means the
     * C library's), or an error code that the load returns. */
    amx_result (*read_file)(void *user, const char *uri, amx_buffer *out);
    void *user;
    uint32_t max_nodes;     /* default (0) 65536 */
    uint32_t max_keys;      /* keys per sampler, default (0) 2^24 */
    size_t max_file_size;   /* per file and per accessor's data, default (0) 1 GiB */
} amx_gltf_options;

/* Loads a .gltf (JSON) or .glb (binary) document from memory (size bytes;
 * no NUL terminator needed). options and err may be NULL. On success *out owns
 * a new asset (free with amx_asset_free). AMX_ERR_INVALID_ARGUMENT for NULL
 * out or data, a half-set allocator; AMX_ERR_OUT_OF_MEMORY. */
amx_result amx_gltf_load(const void *data, size_t size, const amx_gltf_options *options,
                         const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path and loads it, resolving external buffers next to it (base_dir is
 * the file's directory, whatever options->base_dir says; read_file, when set,
 * still takes precedence). Messages are prefixed with the path. */
amx_result amx_gltf_load_file(const char *path, const amx_gltf_options *options, const amx_allocator *allocator,
                              amx_asset **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_GLTF_H */
