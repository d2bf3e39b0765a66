/* animix/gltf.h - glTF 2.0 importer (.gltf with embedded or external buffers, .glb)
 * and writer (below: amx_gltf_write).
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
 * (percent-decoded, subdirectories and ".." inside the folder allowed) read
 * through options->read_file, else under options->base_dir, by the access
 * policy of amx_gltf_options; other schemes are refused (AMX_ERR_INVALID_DATA),
 * and meshopt compression (AMX_ERR_UNSUPPORTED). Buffers are loaded only when
 * an animation or a skin uses them, and only their byteLength bytes are read,
 * from regular files only (a FIFO or a device is refused, AMX_ERR_IO).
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

#include "api.h"

#include <stdbool.h>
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
    /* Optional resolver for external URIs, used instead of base_dir when set:
     * gets the percent-decoded, normalised relative path (after the policy's
     * checks below) and the byteLength the document declares for it, and
     * returns AMX_OK and a buffer of at least that many bytes, which the
     * importer releases with amx_buffer_free (a zero allocator in it means
     * the C library's), or an error code that the load returns. */
    amx_result (*read_file)(void *user, const char *path, size_t byte_length, amx_buffer *out);
    void *user;
    /* The file-access policy, off by default: an external uri is refused
     * (AMX_ERR_INVALID_DATA naming it) when it is an absolute path, when its
     * ".." segments lead out of base_dir, or when, symbolic links resolved,
     * the file lies outside base_dir. true lifts the three checks. */
    bool allow_outside_paths;
    uint32_t max_nodes;     /* default (0) 65536 */
    uint32_t max_keys;      /* keys per sampler, default (0) 2^24 */
    size_t max_file_size;   /* per file and per accessor's data, default (0) 4 GiB */
    uint32_t max_json_depth; /* nesting of JSON arrays and objects, default (0) 128 */
    size_t max_extras_size;  /* bytes of one "extras" value kept, default (0) 1 MiB; larger ones are skipped */
} amx_gltf_options;

/* Loads a .gltf (JSON) or .glb (binary) document from memory (size bytes;
 * no NUL terminator needed). options and err may be NULL. On success *out owns
 * a new asset (free with amx_asset_free). AMX_ERR_INVALID_ARGUMENT for NULL
 * out or data, a half-set allocator; AMX_ERR_OUT_OF_MEMORY. */
AMX_API amx_result amx_gltf_load(const void *data, size_t size, const amx_gltf_options *options,
                                 const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path and loads it, resolving external buffers next to it (base_dir is
 * the file's directory, whatever options->base_dir says; read_file, when set,
 * still takes precedence). Messages are prefixed with the path. */
AMX_API amx_result amx_gltf_load_file(const char *path, const amx_gltf_options *options, const amx_allocator *allocator,
                                      amx_asset **out, amx_error *err);

/* The names amx_gltf_load gives the document's nodes (the node part of its
 * channel and bone names), in node order, each followed by a NUL byte, in
 * *out (free with amx_buffer_free; size counts the NULs), and their number
 * in *count. Buffers are not read. Errors: amx_gltf_load's for the container,
 * JSON and nodes, AMX_ERR_INVALID_ARGUMENT (NULL out or count, a half-set
 * allocator); outputs untouched on failure. */
AMX_API amx_result amx_gltf_node_names(const void *data, size_t size, const amx_allocator *allocator, amx_buffer *out,
                                       uint32_t *count, amx_error *err);

/* ---- writing (glTF 2.0: .gltf + .bin, or .glb) ----
 *
 * amx_gltf_write turns an asset into a glTF document:
 * - every bone of every skeleton becomes a node (named like the bone; a bone
 *   name shared by several skeletons is one node) with its rest translation,
 *   rotation and scale, children under their parents; each skeleton becomes a
 *   skin (named like the skeleton) with its bones as joints, in bone order,
 *   and its inverse bind matrices (a skeleton with several roots gets a
 *   common parent node "<skeleton>.root", as glTF wants skins to have one);
 * - every animation with at least one written channel becomes an animation
 *   of the same name; a track "<node>.pos" / ".rotquat" / ".scale" animates
 *   the node's translation / rotation / scale (a node that is no bone is
 *   added as a root node with the identity rest pose). Exact samplers, key
 *   for key: CONSTANT -> STEP, LINEAR -> LINEAR, BEZIER without step keys (a
 *   rotation: with tangents) -> CUBICSPLINE with the same tangents, DEFAULT
 *   -> one LINEAR key, BEZIER with one key -> one LINEAR key. Other tracks
 *   (TCB, BEZIER with step keys, rotation BEZIER without tangents) are sampled
 *   every 1 / sample_rate seconds from the track's first to its last key
 *   (both included) into LINEAR samplers; the report gives the largest
 *   difference between track and sampler at the quarter points of every
 *   sampled segment. Loop flags and explicit ranges are not kept (glTF holds
 *   the first and last values outside the keys); an animation whose first
 *   key is before 0 has all its times shifted so that it starts at 0 (glTF
 *   key times are >= 0), counted in the report.
 * - what glTF cannot hold is refused with AMX_ERR_UNSUPPORTED and a message
 *   naming it, unless drop_unsupported leaves it out (counted in the report):
 *   tracks of other values or types (".roteuler", colours, strings, ...),
 *   ".morph<i>" weights (glTF puts them on a mesh, which an asset has none
 *   of), root motion tracks ".motion_pos" / ".motion_yaw" (root_motion.h:
 *   they move the character; dropped, the animation plays in place), bones
 *   with a pivot or without scale inheritance (never dropped).
 * The output is deterministic: writing an asset read from amx_gltf_write's
 * own output gives the same bytes. Errors: AMX_ERR_INVALID_ARGUMENT (NULL
 * asset or out, a half-set allocator, a non-finite or negative sample_rate),
 * AMX_ERR_UNSUPPORTED, AMX_ERR_LIMIT (more than 2^32 - 1 bytes of buffer or
 * document), AMX_ERR_OUT_OF_MEMORY; outputs untouched on failure. */
typedef struct amx_gltf_write_options {
    bool binary;             /* one GLB container in *out; else the JSON text in *out, the buffer in *bin */
    const char *bin_uri;     /* JSON form: buffers[0].uri, stored as given (NULL: "buffer.bin") */
    float sample_rate;       /* Hz for the sampled tracks (0: 30) */
    bool drop_unsupported;   /* leave out the tracks glTF cannot hold instead of failing */
    const char *generator;   /* asset.generator (NULL: "animix <AMX_VERSION_STRING>") */
} amx_gltf_write_options;

typedef struct amx_gltf_write_report {
    uint32_t nodes, skins, animations, channels; /* written */
    uint32_t exact_channels;    /* written key for key */
    uint32_t sampled_channels;  /* sampled at sample_rate */
    uint32_t dropped_tracks;    /* left out by drop_unsupported */
    uint32_t empty_animations;  /* left out: no track could be written */
    uint32_t shifted_animations; /* started before 0, shifted */
    double max_vector_error;    /* sampled translations and scales, largest component difference */
    double max_rotation_error;  /* sampled rotations, radians of rotation angle */
    char first_dropped[128];    /* "<animation>: <track>" of the first dropped track, else "" */
} amx_gltf_write_report;

/* Writes the asset as glTF into *out (and, without options->binary, its
 * buffer into *bin, which may then not be NULL): buffers owned by the caller
 * (amx_buffer_free). options, report and err may be NULL. */
AMX_API amx_result amx_gltf_write(const amx_asset *asset, const amx_gltf_write_options *options,
                                  const amx_allocator *allocator, amx_buffer *out, amx_buffer *bin,
                                  amx_gltf_write_report *report, amx_error *err);
/* amx_gltf_write to path: a .glb path (case-insensitive) gets the GLB form;
 * any other gets the JSON form and its buffer beside it, named like path with
 * its extension replaced by ".bin" (options->bin_uri ignored: the buffer's
 * file name, percent-encoded). Each file is
 * written to "<file>.partial" and renamed at the end: a failure leaves no
 * file behind (AMX_ERR_IO naming the path and the system's reason). */
AMX_API amx_result amx_gltf_write_file(const amx_asset *asset, const char *path, const amx_gltf_write_options *options,
                                       const amx_allocator *allocator, amx_gltf_write_report *report, amx_error *err);

/* Onto a character: the glTF document `character` (size bytes, a GLB or a
 * .gltf with one buffer) with the asset's animations added, as one GLB in
 * *out. The character's JSON is kept (nodes, meshes, materials, textures,
 * skins, scenes, its animations) and its buffer byte for byte, the new keys
 * appended after it (a .gltf's buffer becomes the BIN chunk). The asset's
 * tracks bind to the character's nodes by name (the names amx_gltf_load gives
 * them, "<node>.pos" etc.); a node's ".morph<i>" tracks become one "weights"
 * channel over its mesh's morph targets (key for key when they share LINEAR
 * or CONSTANT keys, else sampled at sample_rate; the mesh's default weight
 * where a target has no track). The asset's skeletons are not written. A
 * track whose node the character does not have, or a morph target its mesh
 * does not have, is unsupported (refused, or left out with
 * drop_unsupported). options->binary and bin_uri are ignored. Errors besides
 * amx_gltf_write's: the character's, as amx_gltf_load reports them (an
 * external buffer needs amx_gltf_write_onto_file); AMX_ERR_UNSUPPORTED for a
 * character with several buffers. */
AMX_API amx_result amx_gltf_write_onto(const amx_asset *asset, const void *character, size_t size,
                                       const amx_gltf_write_options *options, const amx_allocator *allocator,
                                       amx_buffer *out, amx_gltf_write_report *report, amx_error *err);
/* amx_gltf_write_onto with the character read from character_path, written
 * to out_path through amx_write_file. */
AMX_API amx_result amx_gltf_write_onto_file(const amx_asset *asset, const char *character_path, const char *out_path,
                                            const amx_gltf_write_options *options, const amx_allocator *allocator,
                                            amx_gltf_write_report *report, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_GLTF_H */
