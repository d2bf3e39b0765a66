/* convert.h - the writers of animix convert, shared with animix mix --bake. */
#ifndef ANIMIX_CONVERT_H
#define ANIMIX_CONVERT_H

#include <stdbool.h>

#include "animix/animix.h"
#include "args.h"

typedef enum out_kind { OUT_AMX, OUT_JSON, OUT_GLTF, OUT_BVH } out_kind;

/* The output kind of a path by its extension (.amx, .json, .gltf or .glb, .bvh); false for another. */
bool cli_out_kind_of(const char *path, out_kind *kind);
/* Writes asset to path as `kind` (glTF: --onto, --rate, --drop-unsupported of opts; BVH: --rate, --euler,
 * --anim, --skeleton, --drop-unsupported) and prints what was written. Returns an exit status. */
int cli_save_as(const char *path, out_kind kind, const cli_opts *opts, const amx_asset *asset);

#endif /* ANIMIX_CONVERT_H */
