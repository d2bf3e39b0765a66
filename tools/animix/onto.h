/* onto.h - what `animix convert ANIMS --onto CHARACTER.glb` does to ANIMS
 * before the glTF writer binds its tracks to the character's nodes by name:
 *
 * --map FILE renames bones. The file holds one pair a line, "SOURCE TARGET"
 * (two words separated by spaces or tabs; names with spaces cannot be
 * mapped); blank lines and lines whose first non-blank character is '#' are
 * ignored (a '#' later in a line is part of a name: glTF names such as
 * "Arm#3" keep it). Every track "<SOURCE>.<value>" of every animation and the
 * bone SOURCE of every skeleton are renamed TARGET. Checked, each error naming
 * FILE:LINE: two words a line; SOURCE is a bone or a track's node in ANIMS;
 * TARGET is a node of the character; no SOURCE or TARGET twice; no TARGET
 * that ANIMS already uses for a bone or node the map leaves as it is.
 *
 * --retarget then gives every animation to amx_retarget_animation (model
 * mode, bone-length ratios): from ANIMS's skeleton (the one its animations
 * animate most, after renaming) to the character's (the skin with the most
 * bones of the same names, read by amx_gltf_load), bones paired by name.
 * Tracks of source bones the character's skin lacks are dropped; tracks of
 * other nodes (morph weights) pass unchanged. ANIMS without a skeleton, a
 * character without a skin, or no bone in common are errors. */
#ifndef ANIMIX_ONTO_H
#define ANIMIX_ONTO_H

#include <stdbool.h>

#include "animix/animix.h"

/* *out: ANIMS renamed by the map (map_path may be NULL) and retargeted when
 * `retarget`, a new asset (amx_asset_free) whose skeletons are the renamed
 * ones. Returns CLI_EXIT_OK or, after one error line, CLI_EXIT_DATA. */
int cli_onto_prepare(const char *anims_path, const amx_asset *anims, const char *character_path,
                     const char *map_path, bool retarget, amx_asset **out);

#endif /* ANIMIX_ONTO_H */
