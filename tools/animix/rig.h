/* rig.h - the runtime objects behind every command: a mixer driven by a
 * play list, with either one value per channel of the animation set (sample,
 * mix, plot) or, for a skeleton, the library's character (character.h: mixer,
 * play list, skeleton instance and IK in one object; render, bench, demo).
 *
 * Each frame, cli_rig_eval sets the mixer up from the play list at a global
 * time (slot i plays begin_i + (t - origin_i), wrapped; synchronised slots
 * share one phase), applies the bone masks, evaluates every channel and, with
 * a skeleton, computes its matrices. So what the tool shows is what the
 * runtime computes. */
#ifndef ANIMIX_RIG_H
#define ANIMIX_RIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/animix.h"

/* One mixer slot: an animation of the set and how it plays. */
typedef struct cli_slot {
    uint32_t animation;
    float weight;                     /* constant slot weight */
    double origin;                    /* global time at which the animation's begin plays */
    int32_t template_index;           /* template of the set applied to the slot, -1: none */
    bool template_invert;
    const amx_weight_template *mask;  /* channel weights from a template outside the set; borrowed */
    bool additive;                    /* the animation holds deltas (additive.h): an additive slot */
    double fade_from, fade_to;        /* fade_to > fade_from: the weight rises from 0 at global time
                                         fade_from to `weight` at fade_to; else constant */
} cli_slot;

/* Two-bone IK after the mix: the joint of end_bone is put on target (model
 * space of the skeleton, file units); its parent is the mid bone and its
 * grandparent the start bone (a leg: thigh, shin, foot). The weight is
 * constant when fade_to <= fade_from, else it rises from 0 at global time
 * fade_from to `weight` at fade_to (through a fade play list and
 * amx_ik_playlist_weight). */
#define CLI_MAX_IK 4
typedef struct cli_ik {
    const char *end_bone; /* borrowed */
    amx_vec3 target;
    float weight;
    double fade_from, fade_to;
    /* follow_bone >= 0: the target moves with that bone's joint J, along the
     * axes where follow_axes is 1: target + follow_axes * (J - follow_origin)
     * (a step that travels with a character whose root moves). */
    int32_t follow_bone;
    amx_vec3 follow_origin, follow_axes;
} cli_ik;

/* A normal slot of constant weight playing anim from global time origin. */
static inline cli_slot cli_slot_of(uint32_t animation, float weight, double origin)
{
    cli_slot slot = {0};
    slot.animation = animation;
    slot.weight = weight;
    slot.origin = origin;
    slot.template_index = -1;
    return slot;
}

typedef struct cli_mix {
    cli_slot slots[AMX_MIXER_SLOT_COUNT];
    uint32_t slot_count;
    amx_wrap_mode wrap;
    bool sync; /* every slot in sync group 0 */
    cli_ik ik[CLI_MAX_IK];
    uint32_t ik_count; /* needs a rig with a skeleton */
} cli_mix;

/* Channel weights of one slot taken from a mask, resolved to channel ids. */
typedef struct cli_slot_mask {
    uint32_t *channels;
    float *weights;
    size_t count;
} cli_slot_mask;

typedef struct cli_rig {
    const amx_animation_set *set;
    amx_character *character;  /* with a skeleton, else NULL */
    amx_mixer *mixer;          /* the character's, or the rig's own */
    amx_playlist *playlist;    /* the character's, or own_playlist */
    amx_playlist own_playlist;
    amx_value *values;        /* [channel count] without a skeleton, else NULL */
    amx_track **owned_tracks; /* default tracks made here, [channel count] (entries may be NULL) */
    amx_skeleton_instance *instance; /* the character's, else NULL */
    cli_slot_mask masks[AMX_MIXER_SLOT_COUNT]; /* rigs without a skeleton (a character keeps its own) */
    amx_ik_two_bone_job *ik[CLI_MAX_IK]; /* resolved cli_mix.ik: the character's jobs, run by cli_rig_eval */
    cli_ik ik_specs[CLI_MAX_IK];
    uint32_t ik_count;
    amx_playlist ik_fades;              /* slot i: the weight curve of ik[i] */
} cli_rig;

/* A rig for asset's set. skeleton NULL: every channel of the set gets a value
 * (rest values from a bone of one of the asset's skeletons when the channel is
 * "<bone>.<pos|rotquat|...>", else zero / identity / one for scales); else the
 * skeleton's bones are the channels. Returns AMX_OK or an error code. */
amx_result cli_rig_create(const amx_asset *asset, const amx_skeleton *skeleton, cli_rig **out);
/* A rig for another set than an asset's (e.g. one holding an additive
 * animation made at run time) posing `skeleton` (required). */
amx_result cli_rig_create_with_set(const amx_animation_set *set, const amx_skeleton *skeleton, cli_rig **out);
void cli_rig_free(cli_rig *rig);

/* Puts the mix into the play list (and resolves the masks and the IK bones:
 * AMX_ERR_NOT_FOUND for an unknown bone, AMX_ERR_PARENT_ORDER for a bone
 * without a grandparent, AMX_ERR_INVALID_ARGUMENT for IK without a skeleton). */
amx_result cli_rig_set_mix(cli_rig *rig, const cli_mix *mix);
/* Sets the mixer up for global time t, evaluates it, computes the skeleton,
 * then runs the IK jobs and computes the skeleton again (results in rig->ik).
 * Times must not decrease between calls when slots are synchronised. */
amx_result cli_rig_eval(cli_rig *rig, double t);
/* The same without computing the skeleton's matrices (sampling and blending only). */
amx_result cli_rig_mix(cli_rig *rig, double t);
/* Computes the skeleton's matrices (nothing without a skeleton). */
void cli_rig_compute(cli_rig *rig);

/* The value of a channel after cli_rig_eval (rigs without a skeleton). */
const amx_value *cli_rig_value(const cli_rig *rig, uint32_t channel);
/* Channels the current slots animate, in id (= name) order. */
void cli_rig_used_channels(cli_rig *rig, const uint32_t **channels, size_t *count);
/* Weight with which slot contributes to channel after the last eval:
 * slot weight * channel weight (0 for an empty or inactive slot). */
float cli_rig_contribution(const cli_rig *rig, uint32_t slot, uint32_t channel);

/* The skeleton of the asset that the set animates best: named `name` when
 * given (NULL if absent), else the one with the most animated bones (ties:
 * the first), NULL when the asset has none. */
const amx_skeleton *cli_pick_skeleton(const amx_asset *asset, const char *name);
/* Number of bones of skeleton with a channel in set. */
uint32_t cli_animated_bone_count(const amx_skeleton *skeleton, const amx_animation_set *set);

/* A copy of src whose bone b is named names[b] (names NULL, or a NULL entry:
 * the same name), owned by the caller; amx_skeleton_create's errors. */
amx_result cli_copy_skeleton(const amx_skeleton *src, const char *const *names, amx_skeleton **out, amx_error *err);

#endif /* ANIMIX_RIG_H */
