/* Internal layout of the fast skeleton path (pose.h). Not installed.
 *
 * A clip is two allocations: the struct with its timelines and channels
 * (sized for the worst case, 3 per bone), then the rows block (the merged key
 * times when the timelines were merged, per timeline its bone lists and
 * frame-major key rows, the list of GENERIC channels, and the REST channels'
 * bones and values per kind).
 * Channel 3 i + c is bone i's position (c = 0), rotation (1) or scale (2). */
#ifndef AMX_POSE_INTERNAL_H
#define AMX_POSE_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "animix/pose.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define AMX__POSE_SSE2 1
#else
#define AMX__POSE_SSE2 0
#endif
#include "internal.h"

/* How a channel is sampled. */
enum {
    AMX__POSE_REST = 0,   /* no track: the bone's rest value */
    AMX__POSE_LINEAR = 1, /* non-looping LINEAR track: interpolated here on its timeline */
    AMX__POSE_GENERIC = 2 /* any other track: amx_track_eval with its own cursor */
};

/* Channel kinds of a bone. */
enum { AMX__POSE_POS = 0, AMX__POSE_ROT = 1, AMX__POSE_SCALE = 2 };

/* Distinct key times shared by one or more LINEAR tracks, with their keys
 * copied frame-major: row k holds key k of every channel of a kind, so a sample
 * reads two contiguous rows per kind (the tracks stay the reference). A merged
 * timeline (the union of the clip's key times, pose_clip.c) holds every LINEAR
 * channel, its rows the tracks' values at the union times. */
typedef struct amx__pose_timeline {
    const float *times;     /* a track's times, or the merged times in the rows block */
    uint32_t key_count;
    uint32_t walk;          /* build time only: position in the union of the times */
    uint32_t counts[3];     /* channels of each kind on this timeline */
    uint32_t *bones[3];     /* [counts[c]] destination bone of each channel */
    bool dense[3];          /* bones[c][j] == j for every j: rows map onto the pose arrays */
    amx_vec3 *pos_rows;     /* [key_count][counts[POS]] */
    amx_quat *rot_rows;     /* [key_count][counts[ROT]] */
    amx_vec3 *scale_rows;   /* [key_count][counts[SCALE]] */
} amx__pose_timeline;

typedef struct amx__pose_channel {
    const amx_track *track; /* NULL for REST */
    uint32_t mode;          /* AMX__POSE_* */
    uint32_t index;         /* LINEAR: timeline; GENERIC: cursor index */
} amx__pose_channel;

struct amx_pose_clip {
    amx_allocator allocator;
    size_t block_size;
    const amx_skeleton *skeleton;
    uint32_t bone_count;
    uint32_t timeline_count;
    uint32_t cursor_count;           /* timeline_count + generic channels */
    amx__pose_timeline *timelines;   /* [timeline_count] */
    amx__pose_channel *channels;     /* [3 * bone_count] */
    uint32_t other_count;            /* GENERIC channels */
    uint32_t *others;                /* [other_count] their channel indices */
    uint32_t rest_counts[3];         /* REST channels of each kind */
    uint32_t *rest_bones[3];         /* [rest_counts[c]] their bones */
    amx_vec3 *rest_pos;              /* [rest_counts[POS]] the skeleton's rest values */
    amx_quat *rest_rot;              /* [rest_counts[ROT]] */
    amx_vec3 *rest_scale;            /* [rest_counts[SCALE]] */
    void *rows_block;                /* second allocation: the rows, bones and others */
    size_t rows_size;
};

/* a * (1 - ...) written as the generic path does: a + (b - a) s, per component. */
static inline amx_vec3 amx__pose_lerp3(amx_vec3 a, amx_vec3 b, float s)
{
    amx_vec3 r = {a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s, a.z + (b.z - a.z) * s};
    return r;
}

/* q / |q| in float; a zero or non-finite length gives the identity. */
static inline amx_quat amx__pose_normalize(amx_quat q)
{
    float n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (!(n2 > 0.0f) || !(n2 < INFINITY)) {
        amx_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
        return identity;
    }
    float inv = 1.0f / sqrtf(n2);
    amx_quat r = {q.x * inv, q.y * inv, q.z * inv, q.w * inv};
    return r;
}

/* Corrected nlerp ("onlerp"): for unit a, b' (b in a's hemisphere) with
 * d = dot(a, b') = cos(theta), the normalised lerp at a reparameterised time
 *   t' = t + t (t - 1/2) (t - 1) k(d),   k(d) = e (2/3 + 0.19 e),  e = 1 - d
 * follows the slerp angle t theta within 1.2e-6 rad for d >= 0.95 (rotations
 * up to 36 degrees apart; derivation: 2/3 e is the small-angle limit of the
 * best k, 0.19 fitted by minimax in double over d in [0.95, 1]), plus float
 * rounding (measured total <= 2e-6 rad in tests/test_pose.c). Below 0.95
 * amx__pose_slerp first halves the arc (no transcendental function). */
#define AMX__POSE_NLERP_DOT 0.95f

/* t (t - 1/2) (t - 1), the shape of the time correction (one per sample). */
static inline float amx__pose_nlerp_shape(float t) { return t * (t - 0.5f) * (t - 1.0f); }

/* The corrected nlerp of a, b at t with shape c = amx__pose_nlerp_shape(t).
 * The SSE2 rows path performs the same operations in the same order
 * (bit-identical). |r|^2 >= 0.97 for d >= 0.95: no zero check needed. */
static inline amx_quat amx__pose_nlerp(amx_quat a, amx_quat b, float t, float c)
{
    float d = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
    float ad = fabsf(d), e = 1.0f - ad;
    float tc = t + c * (e * (0.6666667f + 0.19f * e));
    float ka = 1.0f - tc, kb = d < 0.0f ? -tc : tc;
    amx_quat r = {ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z, ka * a.w + kb * b.w};
    float n2 = r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w;
    float inv = 1.0f / sqrtf(n2);
    amx_quat u = {r.x * inv, r.y * inv, r.z * inv, r.w * inv};
    return u;
}

/* Shortest-arc slerp of unit a, b (see amx_pose_slerp in pose.h). Below the
 * nlerp threshold the arc is halved until it is short enough: m = (a + b') /
 * |a + b'| is the arc's midpoint (exact up to rounding), t selects the half
 * ([a, m] at 2t or [m, b'] at 2t - 1, both exact in float) and the new
 * cos = (1 + d) / |a + b'|; arcs of 90 degrees (d = 0) take 3 halvings to reach
 * d >= 0.95, then amx__pose_nlerp. Each halving adds a rounding error of about
 * 1e-7 rad; the total stays within the 2e-6 bound (tests/test_pose.c). */
static inline amx_quat amx__pose_slerp(amx_quat a, amx_quat b, float t)
{
    float d = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
    if (d < 0.0f) {
        b.x = -b.x, b.y = -b.y, b.z = -b.z, b.w = -b.w;
        d = -d;
    }
    for (int halvings = 0; !(d >= AMX__POSE_NLERP_DOT) && halvings < 8; halvings++) {
        amx_quat m = {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
        float len = sqrtf(m.x * m.x + m.y * m.y + m.z * m.z + m.w * m.w);
        if (!(len > 1e-6f)) /* opposite or non-finite: no defined arc */
            break;
        float inv = 1.0f / len;
        m.x *= inv, m.y *= inv, m.z *= inv, m.w *= inv;
        d = (1.0f + d) * inv;
        if (t < 0.5f) {
            b = m;
            t = 2.0f * t;
        } else {
            a = m;
            t = 2.0f * t - 1.0f;
        }
    }
    return amx__pose_nlerp(a, b, t, amx__pose_nlerp_shape(t));
}

#endif /* AMX_POSE_INTERNAL_H */
