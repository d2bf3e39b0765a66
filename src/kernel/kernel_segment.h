/* Segment search of keyframe times (internal, not installed): the one binary
 * search and the one cursor walk of every sampler (tracks, pose clips,
 * compressed clips).
 *
 * Contract: key times are read through time(keys, k), non-decreasing in k
 * (a float array: amx__key_times_floats; a compressed channel: its frame
 * times). All comparisons are made in double against the query w, so a
 * float query converted to double compares as in float. The result is the
 * unique index defined by the ordering, whatever path (cursor, forward
 * steps, bisection) finds it: no rounding, no error bound needed.
 * Pure functions, no state besides the caller's cursor. */
#ifndef AMX_KERNEL_SEGMENT_H
#define AMX_KERNEL_SEGMENT_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/track.h"

/* Time of key k of a key list (keys: the list, opaque to the search). */
typedef double (*amx__key_time_fn)(const void *keys, uint32_t k);

/* Key times stored as a float array. */
static inline double amx__key_times_floats(const void *keys, uint32_t k)
{
    return (double)((const float *)keys)[k];
}

/* Binary search: the first k in [lo, hi) with time(k) > w (strict) or
 * time(k) >= w (not strict); hi when there is none. O(log(hi - lo)). The
 * remaining count halves whatever the comparisons give, and each comparison
 * only moves the start by arithmetic (no branch for random times to
 * mispredict at every step): with b = 1 when key lo + half is before the
 * answer, lo += b (half + 1), count = half + b (count - 2 half - 1) (unsigned
 * wrap-around: count - half - 1 when b = 1). */
static inline uint32_t amx__kernel_search(const void *keys, amx__key_time_fn time, uint32_t lo, uint32_t hi,
                                          double w, bool strict)
{
    uint32_t count = hi > lo ? hi - lo : 0;
    while (count > 0) {
        uint32_t half = count / 2;
        double tm = time(keys, lo + half);
        uint32_t before = (uint32_t)(strict ? tm <= w : tm < w);
        lo += before * (half + 1u);
        count = half + before * (count - 2u * half - 1u);
    }
    return lo;
}

/* The last k in [from, last] with time(k) <= w, given time(from) <= w: up to
 * `steps` forward steps from `from` (forward playback touches only the keys
 * whose time has passed), then a binary search of the rest. */
static inline uint32_t amx__kernel_seek(const void *keys, amx__key_time_fn time, uint32_t from, uint32_t last,
                                        double w, uint32_t steps)
{
    uint32_t k = from;
    for (uint32_t step = 0; step < steps && k < last && time(keys, k + 1u) <= w; step++)
        k++;
    if (k < last && time(keys, k + 1u) <= w)
        k = amx__kernel_search(keys, time, k + 1u, last + 1u, w, true) - 1u;
    return k;
}

/* Segment k of float key times with times[k] <= w < times[k + 1], for
 * times[0] <= w < times[key_count - 1], key_count >= 2. Uses and updates
 * cursor (may be NULL): its segment or the next one, else a binary search. */
static inline uint32_t amx__kernel_find_segment(const float *times, uint32_t key_count, double w,
                                                amx_track_cursor *cursor)
{
    uint32_t last_segment = key_count - 2u, k;
    if (cursor && cursor->key <= last_segment && (double)times[cursor->key] <= w)
        k = amx__kernel_seek(times, amx__key_times_floats, cursor->key, last_segment, w, 1u);
    else
        k = amx__kernel_search(times, amx__key_times_floats, 0u, key_count, w, true) - 1u; /* in [0, last] */
    if (cursor)
        cursor->key = k;
    return k;
}

/* s clamped to [0, 1] and rounded to float once (NaN stays NaN). */
static inline float amx__kernel_clamp01(double s) { return s <= 0.0 ? 0.0f : s >= 1.0 ? 1.0f : (float)s; }

/* The interpolation parameter of w in float segment k:
 * clamp01((w - t_k) / (t_(k+1) - t_k)), computed in double. */
static inline float amx__kernel_segment_param(const float *times, uint32_t k, double w)
{
    double ta = (double)times[k];
    return amx__kernel_clamp01((w - ta) / ((double)times[k + 1u] - ta));
}

#endif /* AMX_KERNEL_SEGMENT_H */
