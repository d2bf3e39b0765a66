/* animix/track.h - keyframe tracks: a value as a function of time.
 *
 * A track is built once from keys (amx_track_create), validated, and is then
 * immutable: any number of mixers and threads may evaluate it at once.
 *
 * Kinds and the types they support:
 *   DEFAULT   every type     a constant value, no keys, no evaluation cost
 *   CONSTANT  every type     step: the value of the key at or before t
 *   LINEAR    float vec3 int rgba quat    lerp; quat: slerp on the shortest arc
 *   BEZIER    float vec3 int rgba quat    cubic Bezier in value, uniform in time;
 *                                         quat without tangents: smooth squad,
 *                                         quat with tangents: component-wise cubic, normalised
 *   TCB       float vec3 int rgba quat    Kochanek-Bartels (tension, continuity, bias, ease);
 *                                         quat keys are angle-axis rotations relative to the
 *                                         previous key (world axis), of any angle (>= 360 deg)
 *
 * Int and rgba keys are interpolated as floats (rgba: 4 channels 0..255, alpha
 * included) and rounded to the nearest integer (rgba clamped to 0..255); int
 * keys of interpolating kinds must lie within +-2^24 (exact in float).
 *
 * Time: keys at strictly increasing finite times (seconds). The range is
 * [first key, last key] ("locked", the default) or an explicit [begin, end]
 * that contains the keys. Outside the keys the track holds the first / last
 * key's value. In loop mode the track repeats with period (range end - range
 * begin) over [first key, first key + period) (anchored at the first key, as
 * the original engine); between the last key and the first key of the next
 * period (the loop gap, when the range is unlocked and longer than the keys)
 * it interpolates from the last key to the first one. DEFAULT tracks have
 * range (0, 0) and report loop mode true.
 *
 * Evaluation never allocates. A caller-owned amx_track_cursor makes evaluation
 * at increasing times O(1) amortised; without one (or at random times) a key
 * lookup is a binary search, O(log keys).
 *
 * Ownership: amx_track_create returns a track the caller owns until it is given
 * to an animation (which then owns it) or freed with amx_track_free. */
#ifndef AMX_TRACK_H
#define AMX_TRACK_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "result.h"
#include "value.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_track amx_track;

typedef enum amx_track_kind {
    AMX_TRACK_KIND_DEFAULT,
    AMX_TRACK_KIND_CONSTANT,
    AMX_TRACK_KIND_LINEAR,
    AMX_TRACK_KIND_BEZIER,
    AMX_TRACK_KIND_TCB,
    AMX_TRACK_KIND_COUNT
} amx_track_kind;

/* Kochanek-Bartels parameters of one key. All zero = Catmull-Rom with no ease.
 * tension, continuity, bias in [-1, 1]; ease_to, ease_from in [0, 1] (fractions
 * of the segment spent accelerating from / decelerating to the key). */
typedef struct amx_tcb {
    float tension, continuity, bias, ease_to, ease_from;
} amx_tcb;

/* A rotation of `angle` radians (any value, several turns allowed) about `axis`. */
typedef struct amx_angle_axis {
    amx_vec3 axis;
    float angle;
} amx_angle_axis;

/* Keys of a track. Arrays are read during amx_track_create only (copied). */
typedef struct amx_track_desc {
    amx_track_kind kind;
    amx_type type;
    uint32_t key_count;
    const float *times; /* [key_count], strictly increasing, finite */
    union {             /* [key_count] values, the member matching type */
        const float *f;
        const amx_vec3 *v3;
        const amx_quat *q;        /* all kinds but TCB; normalised on build */
        const amx_angle_axis *aa; /* TCB quat */
        const int32_t *i;
        const amx_rgba *c;
        const bool *b;
        const char *const *s;
    } values;
    /* BEZIER: derivatives (value units per second) arriving at and leaving each
     * key, dim floats per key (float/int 1, vec3 3, rgba 4, quat 4 - optional
     * for quat). Handles of segment a->b (D = t_b - t_a):
     * P1 = V_a + out_a * D/3, P2 = V_b - in_b * D/3. A smooth key has in == out. */
    const float *in_tangents;
    const float *out_tangents;
    const bool *step;   /* BEZIER: [key_count] or NULL; step[k] holds V_k until key k+1 */
    const amx_tcb *tcb; /* TCB: [key_count] or NULL (all zero) */
    amx_value default_value; /* DEFAULT: the value (its type must equal type) */
    bool loop;               /* repeat over the range */
    bool range_unlocked;     /* use [range_begin, range_end] instead of the key span */
    float range_begin, range_end;
} amx_track_desc;

/* Limits checked by amx_track_create. */
#define AMX_TRACK_MAX_KEYS (1u << 24)

/* Builds a track. Checks, with their codes:
 * - kind/type valid (INVALID_ARGUMENT) and supported together (UNSUPPORTED);
 * - key_count >= 1 (NO_KEYS), <= AMX_TRACK_MAX_KEYS (LIMIT); DEFAULT: 0 keys
 *   (INVALID_ARGUMENT) and default_value of the track's type (TYPE_MISMATCH);
 * - times/values arrays non-NULL, strings non-NULL, BEZIER non-quat tangents
 *   both present, quat tangents both or none (INVALID_ARGUMENT);
 * - times, values, tangents, angle-axis keys, TCB parameters and explicit range
 *   bounds finite (NON_FINITE); times strictly increasing (KEYS_NOT_INCREASING);
 * - a non-empty explicit range containing the keys, key span and range length
 *   finite as floats (INVALID_RANGE);
 * - VALUE_RANGE: zero quaternions, zero axis with a nonzero angle, int keys
 *   beyond +-2^24 for interpolating kinds, TCB ease outside [0, 1], Bezier
 *   handles or TCB tangents that overflow a float.
 * On failure returns the specific code, fills err (may be NULL; the message
 * names the key) and leaves *out untouched, nothing left allocated. On success
 * *out owns a new track (one allocation from allocator). */
AMX_API amx_result amx_track_create(const amx_track_desc *desc, const amx_allocator *allocator, amx_track **out,
                                    amx_error *err);

/* Shortcut for a DEFAULT track holding value (a string is copied). */
AMX_API amx_result amx_track_create_default(const amx_value *value, const amx_allocator *allocator, amx_track **out);

/* Frees a track created by amx_track_create*; NULL is a no-op. Never free a
 * track owned by an animation or a loaded file. */
AMX_API void amx_track_free(amx_track *track);

/* Library-owned constant DEFAULT tracks (static storage, never freed). */
AMX_API const amx_track *amx_track_default_zero_vec3(void);     /* (0, 0, 0) */
AMX_API const amx_track *amx_track_default_one_vec3(void);      /* (1, 1, 1) */
AMX_API const amx_track *amx_track_default_identity_quat(void); /* (0, 0, 0, 1) */
AMX_API const amx_track *amx_track_default_zero_float(void);    /* 0 */

/* Caller-owned evaluation state for forward playback; zero-initialise it. One
 * cursor per (track, user); any cursor value is safe with any track. */
typedef struct amx_track_cursor {
    uint32_t key;
} amx_track_cursor;

/* Evaluates the track at time t into *out (type and value). cursor may be NULL.
 * AMX_ERR_NON_FINITE (out untouched) when t is NaN or infinite. */
AMX_API amx_result amx_track_eval(const amx_track *track, float t, amx_track_cursor *cursor, amx_value *out);

AMX_API amx_track_kind amx_track_get_kind(const amx_track *track);
AMX_API amx_type amx_track_get_type(const amx_track *track);
AMX_API uint32_t amx_track_key_count(const amx_track *track);
/* Range begin / end (0, 0 for DEFAULT tracks). */
AMX_API float amx_track_begin(const amx_track *track);
AMX_API float amx_track_end(const amx_track *track);
AMX_API bool amx_track_loops(const amx_track *track);
AMX_API bool amx_track_range_locked(const amx_track *track);
/* Time of key k (< key_count). */
AMX_API float amx_track_key_time(const amx_track *track, uint32_t k);
/* Key times t with t0 <= t <= t1 (closed interval): first index and count. */
AMX_API void amx_track_keys_in_range(const amx_track *track, float t0, float t1, uint32_t *first, uint32_t *count);
/* Reads back the key data the track was built from into a desc whose arrays
 * point into the track (valid while it lives); for serialisation and tools. */
AMX_API void amx_track_get_desc(const amx_track *track, amx_track_desc *out);
/* "default", "constant", "linear", "bezier", "tcb"; NULL for an invalid value. */
AMX_API const char *amx_track_kind_name(amx_track_kind kind);

#ifdef __cplusplus
}
#endif

#endif /* AMX_TRACK_H */
