/* load.h - reading an input file of any supported format into an asset. */
#ifndef ANIMIX_LOAD_H
#define ANIMIX_LOAD_H

#include <stdbool.h>

#include "animix/animix.h"

/* Largest input file read, in bytes. */
#define CLI_MAX_INPUT_SIZE ((size_t)1 << 30)

/* Loads path, choosing the reader by content and extension (.amx, .json,
 * .gltf, .glb, .bvh, else Assimp when available). On success *out owns the
 * asset (amx_asset_free) and *format (may be NULL) tells the format read.
 * Returns CLI_EXIT_OK, or CLI_EXIT_DATA after printing "animix: path: ...". */
int cli_load_asset(const char *path, amx_asset **out, amx_format *format);

/* The file-access policy of the glTF buffers cli_load_asset reads (see
 * amx_gltf_options.allow_outside_paths): refused outside the file's folder
 * unless --allow-outside-paths, which sets it before any file is loaded.
 * The tool's one process-wide setting. */
void cli_load_allow_outside_paths(bool allow);

/* message without a leading "<path>: " or "<file name of path>: " (the
 * library's messages name the file; the tool's error lines name it first). */
const char *cli_without_path(const char *message, const char *path);

/* An asset of anims[count] and skels[skel_count] named skel_names (all
 * taken: owned by the asset, or freed on failure); the library's errors. */
amx_result cli_make_asset(amx_animation **anims, uint32_t count, amx_skeleton **skels, const char *const *skel_names,
                          uint32_t skel_count, amx_asset **out, amx_error *err);

/* True when path is a compressed clip (magic "AMXC", or a name ending in .amxc). */
bool cli_is_clip_file(const char *path);
/* A compressed clip (animix compress) decoded: its file holds no skeleton, so
 * it is loaded on a skeleton of rig_path (the one named `skeleton`, else the
 * first it was compressed for) and sampled at each of its frames
 * (amx_compressed_clip_frame_time); *out holds a copy of that skeleton and
 * one animation named like the file's stem with those poses as LINEAR keys
 * (bake.h's tracks: exact at the frames; between them glTF's slerp instead of
 * the clip's corrected nlerp, within 2e-6 rad, and step channels
 * interpolated). Returns an exit status. */
int cli_load_clip(const char *path, const char *rig_path, const char *skeleton, amx_asset **out);

#endif /* ANIMIX_LOAD_H */
