/* animix/playlist.h - play lists (temporal blend), transitions, phase-synchronised
 * layers, and a manager that drives many (play list, mixer) pairs.
 *
 * A play list mirrors the mixer's AMX_MIXER_SLOT_COUNT slots. Each slot has an
 * animation (index in the set, or -1), a skeleton weight template (index or -1)
 * with an invert flag, a time origin (double seconds), a speed factor, a start
 * and an end weight with their (global) times, a weight smoothness and a wrap
 * mode. amx_playlist_setup_mixer() sets the mixer's slots for a global time:
 *
 *   local time   t = begin + (global - origin) * speed, then wrapped:
 *                CLAMP   to [begin, end]
 *                REPEAT  begin + ((t - begin) mod (end - begin)), mod >= 0
 *                        (an animation of zero length plays its begin time)
 *                DISABLE the slot is emptied while t is outside [begin, end]
 *   weight       w = w0 before t0, w1 after t1, between them
 *                lin = w0 + (w1 - w0) x with x = (global - t0) / (t1 - t0),
 *                smooth = w0 + (w1 - w0)(3x^2 - 2x^3),
 *                w = lin + smoothness (smooth - lin), smoothness in [0, 1]
 *
 * Sync groups: slots with the same sync group (>= 0) play at one normalised
 * phase p in [0, 1). The group's cycle length is the weighted mean of its
 * slots' lengths, L = sum(w_i L_i) / sum(w_i), and the phase advances by
 * (global - previous global) * speed / L at each setup, so a walk (1.0 s) at
 * 25% and a run (0.7 s) at 75% keep their feet in step; each slot's local time
 * is begin_i + p * L_i. (Speed is that of the group's first slot.)
 *
 * Transitions: amx_playlist_transition() starts an animation in a free slot
 * (or the weakest one) fading in from 0 to 1 over `duration` while every other
 * playing slot fades from its current weight to 0; a new transition during one
 * starts from the weights of that moment, so nothing pops. Slots whose weight
 * has reached 0 for good are emptied.
 *
 * A play list is a plain struct (no allocation; init it in place); the
 * manager allocates its pair array when pairs are added. Not thread-safe:
 * a play list and its mixer belong to one thread at a time; different pairs
 * may run on different threads. */
#ifndef AMX_PLAYLIST_H
#define AMX_PLAYLIST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "animation_set.h"
#include "mixer.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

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
    float smoothness;      /* 0 linear .. 1 smoothstep */
    amx_wrap_mode wrap;    /* default CLAMP */
    int32_t sync_group;    /* -1 = none */
} amx_playlist_slot;

typedef struct amx_playlist {
    const amx_animation_set *set;
    amx_playlist_slot slots[AMX_MIXER_SLOT_COUNT];
    double group_phase[AMX_MIXER_SLOT_COUNT]; /* per sync group (group ids < slot count) */
    double last_global_time;
    bool has_last_time;
} amx_playlist;

/* Initialises every slot empty with the defaults above. set may be NULL. */
void amx_playlist_init(amx_playlist *pl, const amx_animation_set *set);
/* Empties every slot (wrap modes and sync groups are reset too). */
void amx_playlist_clear(amx_playlist *pl);

/* Setters: AMX_ERR_INDEX_RANGE for a bad slot (or a bad animation/template index,
 * -1 meaning none), AMX_ERR_NON_FINITE for NaN/inf numbers, AMX_ERR_INVALID_ARGUMENT
 * for a bad wrap mode or sync group (>= AMX_MIXER_SLOT_COUNT). */
amx_result amx_playlist_set_animation(amx_playlist *pl, uint32_t slot, int32_t animation);
amx_result amx_playlist_set_template(amx_playlist *pl, uint32_t slot, int32_t weight_template, bool invert);
amx_result amx_playlist_set_time_origin(amx_playlist *pl, uint32_t slot, double origin);
amx_result amx_playlist_set_speed(amx_playlist *pl, uint32_t slot, float speed);
amx_result amx_playlist_set_start_weight(amx_playlist *pl, uint32_t slot, float weight, double time);
amx_result amx_playlist_set_end_weight(amx_playlist *pl, uint32_t slot, float weight, double time);
/* Constant weight: start and end weight w at time 0. */
amx_result amx_playlist_set_weight(amx_playlist *pl, uint32_t slot, float weight);
amx_result amx_playlist_set_smoothness(amx_playlist *pl, uint32_t slot, float smoothness);
amx_result amx_playlist_set_wrap_mode(amx_playlist *pl, uint32_t slot, amx_wrap_mode mode);
amx_result amx_playlist_set_sync_group(amx_playlist *pl, uint32_t slot, int32_t group);

/* Local time of a slot's animation at a global time (unsynchronised formula,
 * before DISABLE's emptying). 0 for an empty slot. */
float amx_playlist_local_time(const amx_playlist *pl, uint32_t slot, double global_time);
/* The slot's weight at a global time. */
float amx_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time);

/* Sets the mixer's slots (animation or empty, template or reset, time,
 * weight) for the global time, advancing sync-group phases. The mixer must use
 * the play list's set (AMX_ERR_INVALID_ARGUMENT otherwise). */
amx_result amx_playlist_setup_mixer(amx_playlist *pl, amx_mixer *mixer, double global_time);

/* Cross-fades from whatever is playing to `animation` over `duration` seconds
 * starting at global_time (duration 0 = cut). The new slot starts the animation
 * at its begin (time origin = global_time), with the given wrap mode.
 * *out_slot (may be NULL) receives its slot. */
amx_result amx_playlist_transition(amx_playlist *pl, uint32_t animation, double global_time, float duration,
                                   amx_wrap_mode wrap, uint32_t *out_slot);

/* ---- manager ---- */
typedef struct amx_playlist_manager amx_playlist_manager;

amx_result amx_playlist_manager_create(const amx_allocator *allocator, amx_playlist_manager **out);
void amx_playlist_manager_free(amx_playlist_manager *mgr);
/* Adds (or, for a play list already added, rebinds) a pair. Both are borrowed. */
amx_result amx_playlist_manager_add(amx_playlist_manager *mgr, amx_playlist *pl, amx_mixer *mixer);
/* AMX_ERR_NOT_FOUND when the play list was not added. */
amx_result amx_playlist_manager_remove(amx_playlist_manager *mgr, const amx_playlist *pl);
size_t amx_playlist_manager_count(const amx_playlist_manager *mgr);
/* setup_mixer + amx_mixer_eval(lists) for every pair, in the order added.
 * Returns the first error (the other pairs are still animated). */
amx_result amx_playlist_manager_animate(amx_playlist_manager *mgr, double global_time, uint32_t lists);
/* setup_mixer only. */
amx_result amx_playlist_manager_setup(amx_playlist_manager *mgr, double global_time);

#ifdef __cplusplus
}
#endif

#endif /* AMX_PLAYLIST_H */
