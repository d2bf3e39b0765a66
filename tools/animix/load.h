/* load.h - reading an input file of any supported format into an asset. */
#ifndef ANIMIX_LOAD_H
#define ANIMIX_LOAD_H

#include "animix/animix.h"

/* Largest input file read, in bytes. */
#define CLI_MAX_INPUT_SIZE ((size_t)1 << 30)

/* Loads path, choosing the reader by content and extension (.amx, .json,
 * .gltf, .glb, .bvh, else Assimp when available). On success *out owns the
 * asset (amx_asset_free) and *format (may be NULL) tells the format read.
 * Returns CLI_EXIT_OK, or CLI_EXIT_DATA after printing "animix: path: ...". */
int cli_load_asset(const char *path, amx_asset **out, amx_format *format);

/* message without a leading "<path>: " or "<file name of path>: " (the
 * library's messages name the file; the tool's error lines name it first). */
const char *cli_without_path(const char *message, const char *path);

/* An asset of anims[count] and skels[skel_count] named skel_names (all
 * taken: owned by the asset, or freed on failure); the library's errors. */
amx_result cli_make_asset(amx_animation **anims, uint32_t count, amx_skeleton **skels, const char *const *skel_names,
                          uint32_t skel_count, amx_asset **out, amx_error *err);

#endif /* ANIMIX_LOAD_H */
