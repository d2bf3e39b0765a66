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

#endif /* ANIMIX_LOAD_H */
