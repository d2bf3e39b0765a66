/* animix/playlist.h - play lists (temporal blend), transitions, phase-synchronised
 * layers, and a manager that drives many (play list, mixer) pairs.
 *
 * A play list has AMX_PLAYLIST_SLOT_COUNT slots (as many as the mixer's
 * AMX_MIXER_SLOT_COUNT; a static assertion keeps them equal). Each slot has an
 * animation (index in the set, or -1), a skeleton weight template (index or -1)
 * with an invert flag, a time origin (double seconds), a speed factor, a start
 * and an end weight with their (global) times, a weight smoothness and a wrap
 * mode. amx_playlist_evaluate() computes every slot's state at a global time
 * (amx_playlist_slot_state: animation, local time, weight, additive flag,
 * template), which a mixer (amx_playlist_apply_to_mixer, or both steps in one
 * with amx_playlist_setup_mixer), a pose character
 * (amx_pose_character_apply_states, pose_character.h) or user code consume:
 *
 *   local time   t = begin + (global - origin) * speed (in double), then wrapped:
 *                CLAMP   to [begin, end]
 *                REPEAT  begin + ((t - begin) mod (end - begin)), mod >= 0, so
 *                        t lies in [begin, end) (an exact negative multiple
 *                        gives begin; an animation of zero length plays its begin)
 *                DISABLE the slot is emptied while t is outside [begin, end]
 *   weight       w = w0 when global <= t0 (checked first), w1 when global >= t1,
 *                between them, with x = (global - t0) / (t1 - t0):
 *                lin = w0 + (w1 - w0) x, smooth = w0 + (w1 - w0)(3x^2 - 2x^3),
 *                w = lin + smoothness (smooth - lin), smoothness in [0, 1]
 *                (below 1e-4 the fade is exactly linear)
 *
 * Fading to rest: the mixer normalises the slot weights, so a lone slot plays
 * its full pose whatever its weight, and fading it out changes nothing until
 * the weight reaches 0 (then the mixer stops writing: the pose freezes). To
 * fade a lone slot toward the rest pose, create the mixer with
 * AMX_MIXER_FILL_REST: when the weights sum to less than 1, the rest value
 * fills the remainder. A pose character normalises the same way (it has no
 * FILL_REST) and gives the rest pose once no layer has a weight > 0.
 *
 * Sync groups: slots with the same sync group (>= 0) play at one normalised
 * phase p in [0, 1). The group's cycle length is the weighted mean of its
 * non-empty slots' lengths L_i = end_i - begin_i over the slots of weight
 * w_i > 0, L = sum(w_i L_i) / sum(w_i) (the plain mean when no weight is > 0),
 * and the phase advances by (global - previous global) * speed / L at each
 * evaluation (amx_playlist_evaluate or setup_mixer), so a walk (1.0 s) at 25% and a run (0.7 s) at 75% keep their feet in
 * step (cycle 0.775 s); each slot's local time is begin_i + p * L_i. Speed is
 * that of the group's first (lowest) non-empty slot. When a group starts (at
 * the first evaluation where it has a non-empty slot) p is taken from its first
 * slot's unwrapped local time, (t - begin) / L_1 mod 1. A slot in a group
 * plays cyclically whatever its wrap mode, and its time origin only matters
 * when the group starts. A group without a non-empty slot stops (restarts
 * from its first slot's time when it gets one again).
 *
 * Additive slots (amx_playlist_set_additive) drive additive mixer slots (or
 * additive layers of a pose character): their animations' deltas go on top
 * of the other slots' blend (mixer.h, pose.h), faded by their weight.
 *
 * Transitions: amx_playlist_transition() starts an animation in a free slot
 * (or the normal one of lowest current weight, whose animation is then cut)
 * fading in linearly from 0 to 1 over `duration` while every other playing
 * normal (not additive) slot fades linearly from its current weight to 0; a
 * new transition during one starts from the weights of that moment, so
 * nothing pops, and weights that summed to 1 keep summing to 1. The slots a
 * transition fades out are marked `release`:
 * evaluation (amx_playlist_evaluate, setup_mixer) empties them (they become
 * free) once their end time has passed.
 * Slots faded to 0 by the setters are never emptied automatically.
 *
 * A play list is a plain struct (no allocation; init it in place); the
 * manager allocates its pair array when pairs are added. Not thread-safe:
 * a play list and its mixer belong to one thread at a time; different pairs
 * may run on different threads. Slot states are plain values owned by the
 * caller: evaluate on one thread, consume anywhere. The play list module uses
 * the mixer only in amx_playlist_apply_to_mixer, setup_mixer and the manager
 * (declared with an incomplete amx_mixer; include mixer.h to call them). Functions given a NULL play list, mixer or
 * manager return AMX_ERR_INVALID_ARGUMENT (the float queries return 0). */
#ifndef AMX_PLAYLIST_H
#define AMX_PLAYLIST_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "animation_set.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Slots of a play list; equal to AMX_MIXER_SLOT_COUNT (mixer.h). */
#define AMX_PLAYLIST_SLOT_COUNT 8

/* The mixer (mixer.h) that amx_playlist_apply_to_mixer, amx_playlist_setup_mixer
 * and the manager drive; this header does not need its definition. */
typedef struct amx_mixer amx_mixer;

typedef enum amx_wrap_mode {
    AMX_WRAP_MODE_CLAMP,
    AMX_WRAP_MODE_REPEAT,
    AMX_WRAP_MODE_DISABLE,
    AMX_WRAP_MODE_COUNT
} amx_wrap_mode;

typedef struct amx_playlist_slot {
    int32_t animation;     /* index in the set, -1 = empty */
    int32_t weight_template; /* index in the set, -1 = none */
    bool invert_template;
    double time_origin;    /* global time at which the animation's begin plays */
    float speed;           /* default 1 */
    float start_weight;    /* default 1 */
    double start_time;
    float end_weight;      /* default 1 */
    double end_time;
    float smoothness;      /* 0 linear .. 1 smoothstep, default 0 */
    amx_wrap_mode wrap;    /* default CLAMP */
    int32_t sync_group;    /* -1 = none */
    bool release;          /* emptied by evaluation once end_time has passed; set by
                              amx_playlist_transition on the slots it fades out, cleared
                              by set_animation, set_end_weight and set_weight */
    bool additive;         /* default false: the mixer slot is made additive (additive.h) */
} amx_playlist_slot;

typedef struct amx_playlist {
    const amx_animation_set *set;
    amx_playlist_slot slots[AMX_PLAYLIST_SLOT_COUNT];
    double group_phase[AMX_PLAYLIST_SLOT_COUNT]; /* per sync group (ids < slot count), -1 = stopped */
    double last_global_time;
    bool has_last_time;
} amx_playlist;

/* Initialises every slot empty with the defaults above. set may be NULL. */
AMX_API void amx_playlist_init(amx_playlist *pl, const amx_animation_set *set);
/* Empties every slot and resets all its fields to the defaults above (wrap
 * modes and sync groups too); stops every sync group. */
AMX_API void amx_playlist_clear(amx_playlist *pl);

/* Setters: AMX_ERR_INDEX_RANGE for a bad slot (or a bad animation/template index,
 * -1 meaning none; without a set only -1 is valid), AMX_ERR_NON_FINITE for NaN/inf
 * numbers, AMX_ERR_VALUE_RANGE for a smoothness outside [0, 1],
 * AMX_ERR_INVALID_ARGUMENT for a bad wrap mode or sync group (< -1 or
 * >= AMX_PLAYLIST_SLOT_COUNT). A failing setter changes nothing. Speeds and
 * weights may be any finite number (a weight <= 0 makes the mixer slot inactive). */
AMX_API amx_result amx_playlist_set_animation(amx_playlist *pl, uint32_t slot, int32_t animation);
AMX_API amx_result amx_playlist_set_template(amx_playlist *pl, uint32_t slot, int32_t weight_template, bool invert);
AMX_API amx_result amx_playlist_set_time_origin(amx_playlist *pl, uint32_t slot, double origin);
AMX_API amx_result amx_playlist_set_speed(amx_playlist *pl, uint32_t slot, float speed);
AMX_API amx_result amx_playlist_set_start_weight(amx_playlist *pl, uint32_t slot, float weight, double time);
AMX_API amx_result amx_playlist_set_end_weight(amx_playlist *pl, uint32_t slot, float weight, double time);
/* Constant weight: start and end weight w at time 0. */
AMX_API amx_result amx_playlist_set_weight(amx_playlist *pl, uint32_t slot, float weight);
AMX_API amx_result amx_playlist_set_smoothness(amx_playlist *pl, uint32_t slot, float smoothness);
AMX_API amx_result amx_playlist_set_wrap_mode(amx_playlist *pl, uint32_t slot, amx_wrap_mode mode);
AMX_API amx_result amx_playlist_set_sync_group(amx_playlist *pl, uint32_t slot, int32_t group);
/* Marks the slot additive: setup_mixer makes the mixer slot additive
 * (amx_mixer_set_slot_additive), so its animation's deltas are applied on top
 * of the other slots' blend, faded by the slot's weight like any slot.
 * Transitions leave additive slots alone: they neither fade them out nor take
 * their slot while a normal one (or a free one) is left. */
AMX_API amx_result amx_playlist_set_additive(amx_playlist *pl, uint32_t slot, bool additive);

/* Local time of a slot's animation at a global time (unsynchronised formula,
 * before DISABLE's emptying; DISABLE returns t unwrapped). 0 for an empty slot
 * or an animation index outside the set. */
AMX_API float amx_playlist_local_time(const amx_playlist *pl, uint32_t slot, double global_time);
/* The slot's weight at a global time (the formula above; 0 for a bad slot). */
AMX_API float amx_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time);

/* ---- slot states: what a play list plays at one global time ---- */

/* Why a slot state plays or not. */
typedef enum amx_playlist_slot_status {
    AMX_PLAYLIST_SLOT_STATUS_EMPTY,    /* the slot has no animation */
    AMX_PLAYLIST_SLOT_STATUS_PLAYING,  /* animation plays at time with weight */
    AMX_PLAYLIST_SLOT_STATUS_DISABLED, /* DISABLE wrap mode, local time outside [begin, end]: emptied */
    AMX_PLAYLIST_SLOT_STATUS_INVALID,  /* animation or template index outside the set: emptied */
    AMX_PLAYLIST_SLOT_STATUS_COUNT
} amx_playlist_slot_status;

/* One slot at one global time, as a consumer plays it. Only `animation` says
 * whether the slot plays (>= 0) or is empty (-1); status tells why. A
 * playing state has a valid animation index, a finite time and weight, and a
 * template index that is -1 or valid, all for the play list's set. A state
 * that does not play has animation -1, time 0 and template -1; its weight and
 * additive flag are still the slot's. Plain value: copy it freely (a state
 * built by hand from {0} plays animation 0 at weight 0, i.e. is inactive; set
 * animation to -1 for an empty slot). */
typedef struct amx_playlist_slot_state {
    int32_t animation;               /* index in the set, -1: the slot plays nothing */
    float time;                      /* local time (seconds): wrapped, or from the sync group */
    float weight;                    /* fade weight at the global time; <= 0: the slot is inactive */
    int32_t weight_template;         /* index in the set, -1: none (every channel / bone at 1) */
    bool invert_template;            /* weights 1 - w for the template's channels */
    bool additive;                   /* the slot's animation is a delta (additive.h) */
    bool synced;                     /* time came from the slot's sync group */
    amx_playlist_slot_status status; /* why it plays or not */
} amx_playlist_slot_state;

/* Evaluates the play list at global_time into states[0 .. AMX_PLAYLIST_SLOT_COUNT)
 * (state_count >= AMX_PLAYLIST_SLOT_COUNT; entries beyond are not written),
 * advancing it as a frame: first empties the released slots whose end time
 * has passed, then advances the sync groups (from the previous evaluation's
 * global time), then computes each slot's state with the formulas above.
 * AMX_ERR_INVALID_ARGUMENT (NULL pl or states, state_count too small),
 * AMX_ERR_NON_FINITE (NaN/inf global time), AMX_ERR_NO_ANIMATION_SET (the play
 * list has none): on these, nothing changes (play list and states). A slot
 * whose animation or template index is outside the set (changed behind the
 * setters' back) gets an INVALID state and the call returns
 * AMX_ERR_INDEX_RANGE; every state is still written and the play list
 * advanced. Never allocates; the states depend only on the play list and
 * the global times it was evaluated at. */
AMX_API amx_result amx_playlist_evaluate(amx_playlist *pl, double global_time, amx_playlist_slot_state *states,
                                         size_t state_count);

/* Applies states[0 .. count) to mixer slots 0 .. count-1 (count <=
 * AMX_MIXER_SLOT_COUNT; later slots untouched), in the original's order, per
 * slot: additive flag (always), then for a playing state time, animation,
 * template (apply it, or reset the slot's weights when the state has none and
 * the mixer slot has one; channel weights set by hand on a template-less slot
 * stay) and weight; a state with animation -1 empties the slot (its time,
 * weight and channel weights kept). States are checked first and a failure
 * changes nothing: AMX_ERR_INVALID_ARGUMENT (NULL mixer, NULL states with
 * count > 0, count > AMX_MIXER_SLOT_COUNT), AMX_ERR_NO_ANIMATION_SET (a
 * playing state and a mixer without a set), AMX_ERR_INDEX_RANGE (animation <
 * -1, or an animation / template index outside the mixer's set),
 * AMX_ERR_NON_FINITE (time or weight of a playing state). Never allocates
 * (the mixer rebuilds its channel lists when a slot's animation changes, as
 * amx_mixer_set_slot_animation does). */
AMX_API amx_result amx_playlist_apply_to_mixer(const amx_playlist_slot_state *states, size_t count, amx_mixer *mixer);

/* amx_playlist_evaluate + amx_playlist_apply_to_mixer: sets the mixer's slots
 * for the global time, every slot every frame. The mixer must use the play
 * list's set (AMX_ERR_INVALID_ARGUMENT otherwise; AMX_ERR_NO_ANIMATION_SET
 * when the play list has none), AMX_ERR_NON_FINITE for a NaN/inf global time
 * (nothing changed). A slot whose animation or template index is outside the
 * set is emptied in the mixer and gives AMX_ERR_INDEX_RANGE; the other slots
 * are still set up. */
AMX_API amx_result amx_playlist_setup_mixer(amx_playlist *pl, amx_mixer *mixer, double global_time);

/* Cross-fades from whatever is playing to `animation` over `duration` seconds
 * starting at global_time (duration 0 = cut: the new slot has weight 1 and the
 * others 0 at once). The new slot is reset to the defaults (no template, speed
 * 1, no sync group, not additive) and starts the animation at its begin (time
 * origin = global_time) with the given wrap mode: weight 0 at global_time, 1 at
 * global_time + duration. The slot is a free one, else the normal slot of
 * lowest current weight (an additive one only when all 8 are additive). Every
 * other non-empty normal slot (additive slots keep playing): its current weight at
 * global_time, 0 at global_time + duration, smoothness 0, released. Set a
 * template, speed or sync group on *out_slot afterwards if needed.
 * *out_slot (may be NULL) receives the slot. AMX_ERR_NO_ANIMATION_SET (no
 * set), AMX_ERR_INDEX_RANGE (animation outside the set), AMX_ERR_NON_FINITE,
 * AMX_ERR_VALUE_RANGE (negative duration), AMX_ERR_INVALID_ARGUMENT (bad wrap
 * mode); nothing changes on failure. */
AMX_API amx_result amx_playlist_transition(amx_playlist *pl, uint32_t animation, double global_time, float duration,
                                           amx_wrap_mode wrap, uint32_t *out_slot);

/* ---- manager ---- */
typedef struct amx_playlist_manager amx_playlist_manager;

AMX_API amx_result amx_playlist_manager_create(const amx_allocator *allocator, amx_playlist_manager **out);
AMX_API void amx_playlist_manager_free(amx_playlist_manager *mgr);
/* Adds (or, for a play list already added, rebinds to `mixer`) a pair. Both are
 * borrowed: remove the pair before freeing either. Allocates when the pair
 * array grows (AMX_ERR_OUT_OF_MEMORY leaves the manager unchanged). */
AMX_API amx_result amx_playlist_manager_add(amx_playlist_manager *mgr, amx_playlist *pl, amx_mixer *mixer);
/* AMX_ERR_NOT_FOUND when the play list was not added. */
AMX_API amx_result amx_playlist_manager_remove(amx_playlist_manager *mgr, const amx_playlist *pl);
AMX_API size_t amx_playlist_manager_count(const amx_playlist_manager *mgr);
/* setup_mixer + amx_mixer_eval(lists) for every pair, in the order added.
 * Returns the first error; a pair whose setup fails is not evaluated, the
 * other pairs are still animated. AMX_ERR_INVALID_ARGUMENT for lists outside
 * AMX_EVAL_ALL, AMX_ERR_NON_FINITE for a NaN/inf time (nothing done). Never
 * allocates. */
AMX_API amx_result amx_playlist_manager_animate(amx_playlist_manager *mgr, double global_time, uint32_t lists);
/* setup_mixer only, for every pair (same errors as animate). */
AMX_API amx_result amx_playlist_manager_setup(amx_playlist_manager *mgr, double global_time);

#ifdef __cplusplus
}
#endif

#endif /* AMX_PLAYLIST_H */
