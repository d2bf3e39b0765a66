/* animix/markers.h - events and markers: named instants in an animation.
 *
 * Markers are stored as a keyframe track of type string (kind CONSTANT), by
 * convention named "events" (or "<object>.events"): key k is a marker at
 * time t_k named value_k. Being a track, a marker track needs no format of
 * its own (it goes through .amx, JSON and the mixer like any channel). An
 * optional payload is any other track keyed at the same times (e.g. a float
 * "events.volume" or a vec3 "events.offset"): evaluate it at the marker's key
 * time.
 *
 * Crossing rule, for local times going from t0 to t1 (unwrapped: begin +
 * (global - origin) * speed, before wrapping):
 *   forward (t0 < t1):  markers at times in (t0, t1], in increasing time;
 *   backward (t1 < t0): markers at times in [t1, t0), in decreasing time;
 *   t0 == t1: none.
 * So consecutive frames (t0, t1], (t1, t2], ... report every marker exactly
 * once per crossing. Played looping (period = end - begin > 0) the markers
 * repeat in every period: marker m is crossed at m + k * period for every
 * integer k inside the interval. Played clamped, only [begin, end] counts.
 *
 * Pure functions over immutable tracks: thread-safe, no allocation. */
#ifndef AMX_MARKERS_H
#define AMX_MARKERS_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "playlist.h"
#include "result.h"
#include "track.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_marker {
    double time;      /* unwrapped local time of the crossing */
    float key_time;   /* the marker's time in the animation (evaluate payloads here) */
    uint32_t key;     /* key index in the marker track */
    const char *name; /* the key's string (owned by the track) */
} amx_marker;

/* Markers of `track` crossed between t0 and t1 in an animation of range
 * [begin, end], looping or clamped. Writes the first min(capacity, total)
 * crossings in order into out[] and the total into *count (so a caller sees
 * when out was too small). AMX_ERR_INVALID_ARGUMENT (NULL track or count, NULL
 * out with a capacity above 0), AMX_ERR_TYPE_MISMATCH (not a string track),
 * AMX_ERR_NON_FINITE (NaN/inf times), AMX_ERR_INVALID_RANGE (end < begin),
 * AMX_ERR_LIMIT (the interval spans more than a million periods); outputs
 * untouched on failure (out may hold partial results). */
AMX_API amx_result amx_markers_crossed(const amx_track *track, float begin, float end, bool loop, double t0, double t1,
                                       amx_marker *out, size_t capacity, size_t *count);

typedef struct amx_playlist_marker {
    uint32_t slot;
    uint32_t animation;
    amx_marker marker;
} amx_playlist_marker;

/* Markers crossed by every play list slot with an animation between global
 * times g0 and g1, from the animation's track `track_name` (animations
 * without it report nothing); looping when the slot wraps with REPEAT,
 * clamped otherwise. Ordered by slot, then by crossing. Same buffer rule and
 * errors as amx_markers_crossed (AMX_ERR_INVALID_ARGUMENT also for a NULL play
 * list or track name), plus AMX_ERR_NO_ANIMATION_SET. */
AMX_API amx_result amx_playlist_markers(const amx_playlist *pl, const char *track_name, double g0, double g1,
                                        amx_playlist_marker *out, size_t capacity, size_t *count);

#ifdef __cplusplus
}
#endif

#endif /* AMX_MARKERS_H */
