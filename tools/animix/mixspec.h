/* mixspec.h - from command-line options to a cli_mix on a loaded asset:
 * --slot ANIM[:WEIGHT[:OFFSET]], --template NAME@SLOT, --mask BONE@SLOT,
 * --mask-invert BONE@SLOT, --additive SLOT, --sync, --wrap, --ik and --anim. */
#ifndef ANIMIX_MIXSPEC_H
#define ANIMIX_MIXSPEC_H

#include "animix/animix.h"
#include "args.h"
#include "rig.h"

/* Masks made for a mix (weight templates outside the set), one per slot. */
typedef struct cli_mix_masks {
    amx_weight_template *slot[AMX_MIXER_SLOT_COUNT];
} cli_mix_masks;

/* Index of the animation called name, or CLI_EXIT_DATA after
 * "animix: path: animation 'NAME' not found". */
int cli_find_animation(const char *path, const amx_animation_set *set, const char *name, uint32_t *index);
/* --anim NAME, or the first animation when name is NULL (error when there is none). */
int cli_anim_or_first(const char *path, const amx_animation_set *set, const char *name, uint32_t *index);
/* --wrap clamp|repeat, or fallback when absent. */
int cli_parse_wrap(const char *command, const char *text, amx_wrap_mode fallback, amx_wrap_mode *out);

/* Fills mix from opts->slots (at least one needed unless allow_empty), the
 * targets, --additive (a slot number beyond the --slot options is a usage
 * error), --sync and --wrap (default repeat). Masks are built on the
 * skeleton holding the bone; *masks owns them (cli_mix_masks_free).
 * CLI_EXIT_USAGE for option errors, CLI_EXIT_DATA for unknown names. */
int cli_mix_from_opts(const char *command, const char *path, const amx_asset *asset, const cli_opts *opts,
                      cli_mix *mix, cli_mix_masks *masks);
void cli_mix_masks_free(cli_mix_masks *masks);

/* Copies the --ik options into mix (constant weights; names borrowed from
 * opts). CLI_EXIT_DATA when no skeleton of the asset has the bone. */
int cli_mix_add_ik(const char *path, const amx_asset *asset, const cli_opts *opts, cli_mix *mix);

/* A mask of slot `slot`: the subtree of `bone` at weight 1 and the rest at 0
 * (inverted: the subtree at 0, the rest at 1), multiplied into *mask when one
 * is already there. CLI_EXIT_DATA when no skeleton has the bone. */
int cli_add_bone_mask(const char *path, const amx_asset *asset, const char *bone, bool invert,
                      amx_weight_template **mask);

#endif /* ANIMIX_MIXSPEC_H */
