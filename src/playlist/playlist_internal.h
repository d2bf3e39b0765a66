/* Play list internals shared by its source files (state and formulas in
 * playlist.c, sync groups in playlist_sync.c, slot states and
 * the mixer in playlist_setup.c). Not installed. */
#ifndef AMX_PLAYLIST_INTERNAL_H
#define AMX_PLAYLIST_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/playlist.h"

/* Time range [begin, end] of animation index `animation` of the play list's
 * set; false when there is no set or the index is outside it. */
bool amx__playlist_anim_range(const amx_playlist *pl, int32_t animation, float *begin, float *end);

/* Unwrapped offset from the animation's begin: (global - origin) * speed. */
double amx__playlist_slot_offset(const amx_playlist_slot *slot, double global_time);

/* x mod 1 in [0, 1); 0 for a non-finite x. */
double amx__playlist_wrap_unit(double x);

/* begin + offset wrapped into [begin, end) (begin when end <= begin or the
 * offset is not finite). */
float amx__playlist_repeat_time(float begin, float end, double offset);

/* Resets one slot to the defaults of amx_playlist_init (empty). */
void amx__playlist_slot_reset(amx_playlist_slot *slot);

/* Advances every sync group to global_time (weights[s]: slot weights at that
 * time) and writes the local time of each synced slot to times[s], setting
 * synced[s]; other slots get synced[s] = false. Uses pl->last_global_time when
 * pl->has_last_time (the caller updates both afterwards). */
void amx__playlist_sync_times(amx_playlist *pl, double global_time, const float *weights, float *times,
                              bool *synced);

#endif /* AMX_PLAYLIST_INTERNAL_H */
