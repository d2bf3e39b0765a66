/* Internal layout of the channel mixer, shared by mixer.c (setup, slots,
 * channels) and mixer_eval.c (used-channel lists and blending). Not installed.
 *
 * Channels are a flat array indexed by the set's channel id, allocated once per
 * animation set together with the four id lists (used / to-evaluate, global /
 * detail) in a single block. Each channel keeps, per slot, the resolved track
 * (NULL: the slot's animation lacks the channel, it contributes the rest
 * value), a track cursor and the channel weight, so evaluation is a loop over
 * flat data that never allocates. */
#ifndef AMX_MIXER_INTERNAL_H
#define AMX_MIXER_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/mixer.h"
#include "internal.h"

enum {
    AMX__CHANNEL_PRESENT = 1u << 0,  /* added to the mixer */
    AMX__CHANNEL_DETAIL = 1u << 1,   /* detail list (else global) */
    AMX__CHANNEL_ENABLED = 1u << 2,  /* user enable flag */
    AMX__CHANNEL_LOD = 1u << 3,      /* LOD enable flag */
    AMX__CHANNEL_LISTED = 1u << 4,   /* in a used-channel list */
    AMX__CHANNEL_QUAT_SUM = 1u << 5, /* quaternion blended as a normalised weighted sum */
    AMX__CHANNEL_MULTIPLY = 1u << 6, /* additive slots multiply (scale ratios); else they add */
    AMX__CHANNEL_BONE = 1u << 7      /* a bone's pos / rotquat / scale, evaluated by its amx__mixer_bones */
};

/* What a slot's channel weights hold, so that re-applying the same template or
 * resetting untouched weights (a play list does both every frame) costs nothing. */
enum {
    AMX__WEIGHTS_DEFAULT = 0,  /* every weight is 1 */
    AMX__WEIGHTS_TEMPLATE = 1, /* exactly slot_template (inverted or not) */
    AMX__WEIGHTS_CUSTOM = 2    /* changed by amx_mixer_set_channel_weight */
};

/* List indices: 0 global, 1 detail (AMX_EVAL_GLOBAL / AMX_EVAL_DETAIL bits). */
#define AMX__LIST_COUNT 2

typedef struct amx__mixer_bones amx__mixer_bones;
typedef struct amx_skeleton amx_skeleton; /* skeleton.h */
typedef struct amx_pose amx_pose;         /* pose.h */
typedef struct amx_compressed_clip amx_compressed_clip; /* compress.h */

typedef struct amx__mixer_channel {
    const amx_track *tracks[AMX_MIXER_SLOT_COUNT]; /* per slot; NULL: contributes rest */
    amx_track_cursor cursors[AMX_MIXER_SLOT_COUNT];
    float weights[AMX_MIXER_SLOT_COUNT];           /* per-slot channel weights, >= 0 */
    amx_value *value;                              /* driven value */
    amx_animatable *owner;                         /* may be NULL */
    uint32_t value_index;
    uint32_t flags;                                /* AMX__CHANNEL_* */
    amx_value rest;                                /* default track evaluated at t = 0 */
    amx__mixer_bones *bones;                       /* BONE channels: their skeleton binding */
    uint32_t bone;                                 /* BONE channels: bone index */
    uint32_t kind;                                 /* BONE channels: AMX__POSE_POS / ROT / SCALE */
} amx__mixer_channel;

struct amx_mixer {
    amx_allocator allocator;
    const amx_animation_set *set;
    amx_quat_blend quat_blend;
    uint32_t flags;                              /* AMX_MIXER_* */
    uint32_t channel_count;                      /* the set's */
    size_t block_size;
    amx__mixer_channel *channels;                /* [channel_count]; start of the block */
    uint32_t *used[AMX__LIST_COUNT];             /* [channel_count] each, channel-id order */
    uint32_t *to_eval[AMX__LIST_COUNT];          /* listed and enabled subset of used */
    uint32_t used_count[AMX__LIST_COUNT];
    uint32_t to_eval_count[AMX__LIST_COUNT];
    int32_t slot_animation[AMX_MIXER_SLOT_COUNT]; /* animation index, -1 when empty */
    float slot_time[AMX_MIXER_SLOT_COUNT];
    float slot_weight[AMX_MIXER_SLOT_COUNT];
    int32_t slot_template[AMX_MIXER_SLOT_COUNT];  /* template applied last, -1 none */
    bool slot_template_invert[AMX_MIXER_SLOT_COUNT];
    uint8_t slot_weights_state[AMX_MIXER_SLOT_COUNT]; /* AMX__WEIGHTS_* */
    bool slot_additive[AMX_MIXER_SLOT_COUNT];    /* applied after the normal blend (additive.h) */
    uint32_t slot_weights_version[AMX_MIXER_SLOT_COUNT]; /* bumped when a channel weight of the slot changes */
    amx__mixer_bones *bones;                     /* skeleton bindings (mixer_pose.c), a list */
    const amx_compressed_clip **compressed;      /* [the set's animation count] or NULL (mixer_pose.c) */
    bool lists_dirty;                            /* slot animations or channels changed */
    bool to_eval_dirty;                          /* enable flags changed */
    bool has_detail_frame;
    int64_t detail_frame;
};

/* Writes v into the channel's value and touches it on its animatable. */
static inline void amx__mixer_write(amx__mixer_channel *ch, const amx_value *v)
{
    *ch->value = *v;
    if (ch->owner)
        amx_animatable_touch(ch->owner, ch->value_index);
}

/* ---- the pose path for skeleton bones (mixer_pose.c) ----
 * A skeleton instance that registers its bones binds them (amx__mixer_bind_bones):
 * each slot's animation is then bound to the skeleton once (an amx_pose_clip,
 * cached per animation), and a frame samples every active slot into a pose,
 * blends them with layer weight x per-bone weight (resolved from the channel
 * weights when they change), applies the additive slots and writes the bone
 * channels that changed. Channels keep their tracks and cursors, so the
 * generic per-channel blend remains the fallback (a slot whose clip could not
 * be made, a bone whose pos / rotquat / scale weights differ in a slot). */

/* Where the bone path writes (skeleton_internal.h): the instance's pose, its
 * newer[] kind bits, its per-bone changed[] marks and its pose_changed flag.
 * A written value goes into the pose, sets its kind in newer[b], changed[b]
 * and *pose_changed, and clears the value's bit in the bone's own flags (the
 * channel's owner: the transform's older write is superseded). */
typedef struct amx__mixer_bones_target {
    amx_pose *pose;
    uint8_t *newer;
    uint8_t *changed;
    bool *pose_changed;
    bool *all_changed;             /* set with pose_changed when every bone counts as changed */
    uint8_t *gathered;             /* [bone count] 1: the instance wrote the bone's pose from its transform */
    bool *any_gathered;            /* some gathered[] is set */
    const amx_animatable *touched; /* the instance's: child bit b = bone b's transform written since its last compute */
} amx__mixer_bones_target;

/* Binds the bone channels ids[bone * AMX_TRANSFORM_VALUE_COUNT + value] (-1:
 * none) of `owner` (replacing an earlier binding of the same owner), writing
 * into target (borrowed, as the channels' values are). Allocates the binding
 * and the clips of the slots' current animations; AMX_ERR_OUT_OF_MEMORY leaves
 * the channels on the generic path (no binding), or, when a slot's clip could
 * not be made, that slot on it until its animation changes. */
amx_result amx__mixer_bind_bones(amx_mixer *mixer, const void *owner, const amx_skeleton *skeleton,
                                 const char *prefix, const int32_t *ids, const amx__mixer_bones_target *target);
/* Makes the clips of animation `animation` for every binding (once) and sizes
 * slot `slot`'s cursors; AMX_ERR_OUT_OF_MEMORY changes nothing visible. */
amx_result amx__mixer_bones_prepare_slot(amx_mixer *mixer, uint32_t slot, uint32_t animation);
/* Frees every binding (the set changed, the channels were reset, the mixer is freed). */
void amx__mixer_unbind_all(amx_mixer *mixer);
/* Frees the compressed-clip table (the set changed, the mixer is freed). */
void amx__mixer_forget_compressed(amx_mixer *mixer);
/* Rebuilds each binding's list of channels to evaluate (after refresh_eval_lists). */
void amx__mixer_bones_refresh(amx_mixer *mixer);
/* Active slots of one kind (animation set, weight > 0), in index order. */
typedef struct amx__slot_list {
    uint32_t count;
    uint32_t slot[AMX_MIXER_SLOT_COUNT];
    float time[AMX_MIXER_SLOT_COUNT];
    double weight[AMX_MIXER_SLOT_COUNT];
} amx__slot_list;

/* The active slots of one evaluation: normal ones (blended), additive ones (applied after). */
typedef struct amx__active_slots {
    amx__slot_list normal, additive;
} amx__active_slots;

/* The generic evaluation of one channel (mixer.h's semantics), written and touched. */
void amx__mixer_blend_channel(amx__mixer_channel *ch, const amx__active_slots *act, bool fill_rest);
/* Evaluates every binding's bones for this frame's active slots. */
void amx__mixer_bones_eval(amx_mixer *mixer, const amx__active_slots *act);

/* Rebuilds whatever is dirty: used-channel lists (resolving per-slot tracks and
 * resetting channels that leave the lists), then the to-evaluate lists. */
void amx__mixer_refresh(amx_mixer *mixer);

#endif /* AMX_MIXER_INTERNAL_H */
