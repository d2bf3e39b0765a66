/* animix/mixer.h - the channel mixer: up to 8 animations layered per channel.
 *
 * Setup: create a mixer, select an animation set, and let objects add their
 * values as channels (amx_animatable_register, or amx_mixer_add_channel). A
 * value whose name no animation of the set animates is not added
 * (AMX_ERR_NOT_FOUND): it is never driven by this mixer.
 *
 * Each of the AMX_MIXER_SLOT_COUNT slots holds an animation, a local time and a
 * weight; each channel has a weight per slot (1 by default), set directly or
 * from a skeleton weight template (upper body, ...). The list of channels used
 * by the current slots is rebuilt only when a slot's animation or the channels
 * change, so eval() touches only those channels. A channel that no slot
 * animates is reset to its default value when it leaves the list.
 *
 * Evaluation of one channel with the active slots s (animation set, weight > 0),
 * in slot order, with contributions b_s = channel_weight[s] * slot_weight[s]:
 * - slots with b_s == 0 are skipped; a slot whose animation lacks the channel
 *   contributes the channel's default value (its default track at t = 0);
 * - linear types: the seed's normalised formula, dst = v_0, then
 *   blend(dst, v_k, S/(S + b_k)), S += b_k - the weighted mean sum(b v)/sum(b);
 * - bool and string: the contributor whose weight exceeds the sum of all the
 *   earlier ones wins (ties keep the earlier);
 * - quaternions: every contributor is first moved to the hemisphere of the
 *   result so far; AMX_QUAT_BLEND_WEIGHTED_SUM (the default) then normalises the
 *   weighted sum (order-independent); AMX_QUAT_BLEND_CHAINED_SLERP chains slerps
 *   with the seed's factors (order-dependent, as the original engine);
 * - a lone contributor gives its value unchanged, whatever its weight;
 * - when every b_s is 0 the channel takes its default value;
 * - with AMX_MIXER_FILL_REST and sum(b) < 1, the default (rest) value is
 *   blended in with weight 1 - sum(b), so a lone slot fading out goes to rest.
 * Additive slots (amx_mixer_set_slot_additive; their animations hold deltas,
 * additive.h) take no part in the above: they never count in sum(b) or in
 * AMX_MIXER_FILL_REST. After the normal blend of the other slots (so a channel
 * that only additive slots animate starts from its default value), each active
 * additive slot, in slot order, with b_s = channel_weight[s] * slot_weight[s]
 * (b_s == 0 skipped, any b_s > 0 allowed: above 1 extrapolates) applies its
 * delta d at its time: float/vec3 v += b d; multiplicative vec3 (scale) v *=
 * 1 + b (d - 1) per axis; quaternion q = normalise(q slerp(identity, d, b));
 * int and rgba rounded and clamped (additive.h). A slot whose animation lacks
 * the channel adds nothing; bool and string channels ignore additive slots.
 * Which vec3 channels multiply: amx_channel_desc.delta (default: the channel
 * name rule of amx_delta_op_of, so transform and bone "scale" values do).
 * Written values are touched on their animatable (once per evaluation). No
 * active slot (normal or additive): nothing is written (values keep their
 * last state).
 *
 * Skeleton bones (amx_skeleton_instance_register) run on the pose path (the
 * float kernels of pose.h); their values differ from the above evaluated
 * exactly by rounding only: a rotation by at most 2e-6 rad of arc on the unit
 * quaternion sphere (the angle between q and the exact +-q; the rotation angle
 * between them is twice it, at most 4e-6 rad: amx_pose_slerp's bound on the
 * samples plus the blend's rounding), a vec3 by at most 1e-6 times max(1, the
 * largest |component| of the values blended: the slots' samples, and the rest
 * value when it takes part). Where two contributions are rotations ~180
 * degrees apart (quaternions within ~1e-5 of orthogonal) the hemisphere choice
 * is ill-conditioned: either side may be taken, on either path.
 * tests/test_mixer_reference_data.c checks this on every file of ../shared/data.
 *
 * Weights: slot weights must be finite (negative or 0 means inactive); channel
 * weights must be finite and >= 0. Other values are rejected with an error and
 * leave the mixer unchanged.
 *
 * Channels are "global" (transforms of scene nodes) or "detail" (bones,
 * materials): eval() takes which lists to evaluate. Each channel has a user and
 * a LOD enable flag; a disabled channel is not evaluated and keeps its value.
 *
 * Skeleton bones run on the pose path (pose.h). When a skeleton instance
 * registers (amx_skeleton_instance_register), its bones' pos, rotquat and
 * scale channels are bound to it: each slot's animation is bound to the
 * skeleton once (an amx_pose_clip, made when the animation first plays in a
 * slot, cached per animation), and a frame samples every active slot into a
 * pose, blends with b = slot weight x the bone's channel weight (weight
 * templates and per-channel weights resolve to per-bone weights when they
 * change), applies the additive slots and writes the bones whose values
 * changed into the instance's pose, with the semantics above. Other channels
 * (roteuler, pivot, floats, colours, ints, bools, strings, morph weights, any
 * animatable) keep the per-channel path in the same amx_mixer_eval. A slot
 * whose bone weights differ between a bone's pos, rotquat and scale, or whose
 * animation could not be bound, makes that skeleton use the per-channel path
 * for the frame. Both paths follow the rules above; the bone path samples
 * LINEAR rotations with amx_pose_slerp and blends in float, within the bound
 * stated above (measured at 10 000 random times on every real file of
 * ../shared/data); a lone contributor, and LINEAR vectors at keys, are
 * bit-identical to what their clips sample.
 *
 * Memory: selecting a set allocates per-channel state once; registering a
 * skeleton instance allocates its binding once, and a slot's animation its
 * clip the first time it plays with that skeleton (set_slot_animation then
 * returns AMX_ERR_OUT_OF_MEMORY when that fails, leaving the slot as it was);
 * adding channels, setting times and weights and evaluating never allocate.
 * Threading: a mixer and the values it drives belong to one thread at a time; the animation set it reads is
 * immutable and may be shared by mixers on other threads.
 * Ownership: the mixer borrows the set, the values, the default tracks and the
 * animatables; they must outlive it (or be removed / the set replaced). */
#ifndef AMX_MIXER_H
#define AMX_MIXER_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "additive.h"
#include "alloc.h"
#include "animatable.h"
#include "animation_set.h"
#include "result.h"
#include "track.h"
#include "value.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMX_MIXER_SLOT_COUNT 8

typedef struct amx_mixer amx_mixer;

typedef enum amx_quat_blend {
    AMX_QUAT_BLEND_WEIGHTED_SUM,  /* default: sum of hemisphere-aligned b*q, normalised */
    AMX_QUAT_BLEND_CHAINED_SLERP, /* the seed: slerp(dst, q_k, b_k / (S + b_k)) in slot order */
    AMX_QUAT_BLEND_COUNT
} amx_quat_blend;

/* Flags of amx_mixer_desc.flags. */
#define AMX_MIXER_FILL_REST 1u /* blend toward the default value when sum(b) < 1 */

typedef struct amx_mixer_desc {
    const amx_animation_set *set; /* may be NULL: select one later */
    amx_quat_blend quat_blend;    /* default AMX_QUAT_BLEND_WEIGHTED_SUM */
    uint32_t flags;               /* AMX_MIXER_* flags, default 0 */
} amx_mixer_desc;

/* desc may be NULL (all defaults). On success *out owns a new mixer.
 * AMX_ERR_INVALID_ARGUMENT for an unknown quat_blend or flag; slots start empty
 * with time 0 and weight 1. */
AMX_API amx_result amx_mixer_create(const amx_mixer_desc *desc, const amx_allocator *allocator, amx_mixer **out);
AMX_API void amx_mixer_free(amx_mixer *mixer);

/* Selects a set (NULL: none): removes every channel and empties every slot.
 * Allocates the per-channel state (AMX_ERR_OUT_OF_MEMORY leaves the mixer as it was). */
AMX_API amx_result amx_mixer_set_animation_set(amx_mixer *mixer, const amx_animation_set *set);
AMX_API const amx_animation_set *amx_mixer_animation_set(const amx_mixer *mixer);

typedef struct amx_channel_desc {
    const char *prefix;             /* may be NULL; channel name = prefix + name */
    const char *name;
    amx_value *value;               /* driven value; its type must be the channel's */
    const amx_track *default_track; /* rest value, same type */
    amx_animatable *owner;          /* may be NULL; touched as owner[value_index] */
    uint32_t value_index;
    bool detail;                    /* detail list (true) or global list (false) */
    amx_delta_op delta;             /* additive slots: default AUTO, the rule of amx_delta_op_of */
} amx_channel_desc;

/* Adds a channel: *out_id (may be NULL) receives the set's channel id. The value is set to the
 * default track's value and touched. A channel of the same id is replaced.
 * AMX_ERR_NO_ANIMATION_SET, AMX_ERR_NOT_FOUND (no animation of the set animates
 * the name: nothing added), AMX_ERR_TYPE_MISMATCH (value or default track type
 * differs from the channel's, or delta MULTIPLY on a channel that is not vec3),
 * AMX_ERR_INVALID_ARGUMENT (NULL value/track/name, unknown delta). */
AMX_API amx_result amx_mixer_add_channel(amx_mixer *mixer, const amx_channel_desc *desc, uint32_t *out_id);
/* Removes a channel (its value keeps its last state). AMX_ERR_NOT_FOUND if absent. */
AMX_API amx_result amx_mixer_remove_channel(amx_mixer *mixer, uint32_t channel);
/* Removes every channel. */
AMX_API void amx_mixer_reset_channels(amx_mixer *mixer);
AMX_API bool amx_mixer_has_channel(const amx_mixer *mixer, uint32_t channel);

/* User / LOD enable flags (both default true). AMX_ERR_NOT_FOUND for an absent channel. */
AMX_API amx_result amx_mixer_enable_channel(amx_mixer *mixer, uint32_t channel, bool enable);
AMX_API amx_result amx_mixer_lod_enable_channel(amx_mixer *mixer, uint32_t channel, bool enable);
AMX_API bool amx_mixer_is_channel_enabled(const amx_mixer *mixer, uint32_t channel);
AMX_API bool amx_mixer_is_channel_lod_enabled(const amx_mixer *mixer, uint32_t channel);
/* How additive slots apply to the channel: AMX_DELTA_OP_ADD or
 * AMX_DELTA_OP_MULTIPLY (resolved), AMX_DELTA_OP_AUTO for an absent channel. */
AMX_API amx_delta_op amx_mixer_channel_delta_op(const amx_mixer *mixer, uint32_t channel);

/* Slots. Every function returns AMX_ERR_INDEX_RANGE for slot >= AMX_MIXER_SLOT_COUNT. */
/* animation: an index in the set (AMX_ERR_INDEX_RANGE otherwise, AMX_ERR_NO_ANIMATION_SET).
 * AMX_ERR_OUT_OF_MEMORY when the animation's clip for a registered skeleton
 * cannot be made (the first time it plays; the slot is unchanged). */
AMX_API amx_result amx_mixer_set_slot_animation(amx_mixer *mixer, uint32_t slot, uint32_t animation);
/* Removes the slot's animation; its time, weight and channel weights are kept. */
AMX_API amx_result amx_mixer_empty_slot(amx_mixer *mixer, uint32_t slot);
/* Every slot back to its state in a new mixer: empty, time 0, weight 1, not
 * additive, every channel weight 1 and no template (nothing of a slot is
 * kept, unlike amx_mixer_empty_slot). NULL mixer: no-op. */
AMX_API void amx_mixer_reset_slots(amx_mixer *mixer);
/* -1 when empty or out of range. */
AMX_API int32_t amx_mixer_slot_animation(const amx_mixer *mixer, uint32_t slot);
/* Local time of the slot's animation (seconds). AMX_ERR_NON_FINITE for NaN/inf. */
AMX_API amx_result amx_mixer_set_slot_time(amx_mixer *mixer, uint32_t slot, float time);
/* AMX_ERR_NON_FINITE for NaN/inf; <= 0 makes the slot inactive. Default 1. */
AMX_API amx_result amx_mixer_set_slot_weight(amx_mixer *mixer, uint32_t slot, float weight);
/* Makes the slot additive (its animation's tracks are deltas, applied after
 * the normal blend; semantics above) or normal again. Default false; kept
 * when the slot is emptied or the set changes, like its time and weight. */
AMX_API amx_result amx_mixer_set_slot_additive(amx_mixer *mixer, uint32_t slot, bool additive);
/* False for a bad slot. */
AMX_API bool amx_mixer_slot_additive(const amx_mixer *mixer, uint32_t slot);
AMX_API float amx_mixer_slot_time(const amx_mixer *mixer, uint32_t slot);
AMX_API float amx_mixer_slot_weight(const amx_mixer *mixer, uint32_t slot);

/* Per-channel weights of a slot. AMX_ERR_INVALID_WEIGHT for NaN/inf/negative,
 * AMX_ERR_NOT_FOUND for an absent channel. */
AMX_API amx_result amx_mixer_set_channel_weight(amx_mixer *mixer, uint32_t slot, uint32_t channel, float weight);
/* The weight, or 0 for an absent channel or bad slot. */
AMX_API float amx_mixer_channel_weight(const amx_mixer *mixer, uint32_t slot, uint32_t channel);
/* Sets the slot's channel weights from template `tpl` of the set: w for each
 * listed channel present in the mixer (1 - w when invert), 1 for the others.
 * AMX_ERR_INDEX_RANGE for a bad template index. */
AMX_API amx_result amx_mixer_apply_template(amx_mixer *mixer, uint32_t slot, uint32_t tpl, bool invert);
/* Same as apply_template for a template that is not in the mixer's set (one
 * built at run time, e.g. with amx_weight_template_from_subtree): its channels
 * are looked up by name (O(entries log channels); not for every frame). The
 * template is only read during the call. */
AMX_API amx_result amx_mixer_apply_weights(amx_mixer *mixer, uint32_t slot, const amx_weight_template *tpl,
                                           bool invert);
/* The entries of tpl (not necessarily in the set) that name channels of the
 * mixer, as channel ids and weights (1 - w when invert), in template order:
 * what amx_mixer_apply_weights sets, resolved once so that a caller can set
 * them every frame with amx_mixer_set_channel_weight. Writes at most capacity
 * entries (capacity >= amx_weight_template_count(tpl) always suffices; channels
 * and weights may be NULL when capacity is 0); *count receives the number of
 * matching entries. AMX_ERR_INVALID_ARGUMENT (NULL mixer, tpl or count, NULL
 * arrays with capacity > 0), AMX_ERR_NO_ANIMATION_SET. */
AMX_API amx_result amx_mixer_template_channels(const amx_mixer *mixer, const amx_weight_template *tpl, bool invert,
                                               uint32_t *channels, float *weights, size_t capacity, size_t *count);
/* Sets every channel weight of the slot back to 1 (and forgets the template). */
AMX_API amx_result amx_mixer_reset_template(amx_mixer *mixer, uint32_t slot);
/* The template applied to the slot (-1: none; *invert receives its flag when
 * invert is non-NULL). Applying the same template again, or resetting weights
 * that are all 1, does nothing (a play list does both every frame); a channel
 * added while a template is applied takes its template weight.
 * amx_mixer_set_channel_weight makes the next apply or reset rewrite the weights. */
AMX_API int32_t amx_mixer_slot_template(const amx_mixer *mixer, uint32_t slot, bool *invert);

/* Compressed clips (compress.h) in slots: when animation `animation` plays
 * in a normal slot, the bones of every registered skeleton instance whose
 * skeleton has the clip's bone count (the clip's skeleton, or one with the
 * same bones in the same order) are sampled from `clip` instead of the
 * animation's tracks (within the clip's stated error of them); the
 * animation's other channels still play from its tracks, and an additive slot
 * plays its tracks. clip NULL: the tracks again. The clip is borrowed (it
 * must outlive its use here). Allocates the mixer's table of clips on the
 * first call and one sampling context per slot the first time the clip plays
 * in it (AMX_ERR_OUT_OF_MEMORY leaves the mixer as it was).
 * AMX_ERR_NO_ANIMATION_SET, AMX_ERR_INDEX_RANGE (animation outside the set). */
typedef struct amx_compressed_clip amx_compressed_clip;
AMX_API amx_result amx_mixer_set_compressed_clip(amx_mixer *mixer, uint32_t animation, const amx_compressed_clip *clip);

/* Which channel lists amx_mixer_eval evaluates. */
#define AMX_EVAL_GLOBAL 1u
#define AMX_EVAL_DETAIL 2u
#define AMX_EVAL_ALL 3u

/* Evaluates the enabled channels of the chosen lists (refreshing the list of
 * used channels first if a slot or channel changed). */
AMX_API void amx_mixer_eval(amx_mixer *mixer, uint32_t lists);
/* Evaluates the detail list once per frame: does nothing when frame equals the
 * frame of the previous call (so several objects sharing a mixer evaluate it
 * once). A negative frame always evaluates and forgets the previous frame. */
AMX_API void amx_mixer_eval_detail(amx_mixer *mixer, int64_t frame);
/* Forces the blended evaluation of the given channels, ignoring enable flags
 * and lists. AMX_ERR_NOT_FOUND (nothing evaluated) if an id is absent. */
AMX_API amx_result amx_mixer_eval_channels(amx_mixer *mixer, const uint32_t *channels, size_t count);

/* The channels the current slots animate in one list (AMX_EVAL_GLOBAL or
 * AMX_EVAL_DETAIL), in channel-id order, enabled or not. The array belongs to
 * the mixer and changes with it. Refreshes the lists first, as eval does (a
 * channel leaving them is reset then); any other list value gives an empty list. */
AMX_API void amx_mixer_used_channels(amx_mixer *mixer, uint32_t list, const uint32_t **channels, size_t *count);

#ifdef __cplusplus
}
#endif

#endif /* AMX_MIXER_H */
