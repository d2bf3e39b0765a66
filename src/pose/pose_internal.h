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

#include "internal.h"

/* ---- 4-wide SIMD primitives of the pose kernels ----
 * The kernels (nlerp of 4 channels, the blend's accumulation and finish of 4
 * bones, the local rotation-scale parts and parent products of to_model) are
 * written once on amx__v4 and these primitives: SSE2 on x86 (the intrinsics
 * the kernels always used), AArch64 Advanced SIMD (NEON) on ARM. Every
 * arithmetic primitive is one correctly rounded IEEE operation per lane
 * (add, sub, mul, div, sqrt; never a fused multiply-add: the build has
 * -ffp-contract=off), so a kernel doing the scalar reference's operations in
 * its order is bit-identical to it (tests/test_pose.c compares them).
 * Comparisons give all-ones / all-zeros lanes, false for NaN operands;
 * amx__v4_max is maxps's `a > b ? a : b` (b when either is NaN, b for
 * max(-0, +0)), not NEON's vmaxq (which propagates NaN). */
#if defined(__SSE2__)
#include <emmintrin.h>
#define AMX__POSE_SSE2 1
#define AMX__POSE_NEON 0
#define AMX__POSE_SIMD_NAME "SSE2"
#elif defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#define AMX__POSE_SSE2 0
#define AMX__POSE_NEON 1
#define AMX__POSE_SIMD_NAME "NEON"
#else
#define AMX__POSE_SSE2 0
#define AMX__POSE_NEON 0
#define AMX__POSE_SIMD_NAME "scalar only"
#endif
/* amx_pose_sample / _blend / _to_model use the amx__v4 kernels (else they are
 * the scalar reference). */
#define AMX__POSE_SIMD (AMX__POSE_SSE2 || AMX__POSE_NEON)

#if AMX__POSE_SSE2
typedef __m128 amx__v4;
static inline amx__v4 amx__v4_set1(float a) { return _mm_set1_ps(a); }
static inline amx__v4 amx__v4_zero(void) { return _mm_setzero_ps(); }
static inline amx__v4 amx__v4_load(const float *p) { return _mm_load_ps(p); } /* 16-byte aligned */
static inline amx__v4 amx__v4_loadu(const float *p) { return _mm_loadu_ps(p); }
static inline amx__v4 amx__v4_load1(const float *p) { return _mm_load1_ps(p); } /* *p in every lane */
static inline void amx__v4_store(float *p, amx__v4 a) { _mm_store_ps(p, a); }  /* 16-byte aligned */
static inline void amx__v4_storeu(float *p, amx__v4 a) { _mm_storeu_ps(p, a); }
static inline amx__v4 amx__v4_add(amx__v4 a, amx__v4 b) { return _mm_add_ps(a, b); }
static inline amx__v4 amx__v4_sub(amx__v4 a, amx__v4 b) { return _mm_sub_ps(a, b); }
static inline amx__v4 amx__v4_mul(amx__v4 a, amx__v4 b) { return _mm_mul_ps(a, b); }
static inline amx__v4 amx__v4_div(amx__v4 a, amx__v4 b) { return _mm_div_ps(a, b); }
static inline amx__v4 amx__v4_sqrt(amx__v4 a) { return _mm_sqrt_ps(a); }
static inline amx__v4 amx__v4_max(amx__v4 a, amx__v4 b) { return _mm_max_ps(a, b); }
static inline amx__v4 amx__v4_lt(amx__v4 a, amx__v4 b) { return _mm_cmplt_ps(a, b); }
static inline amx__v4 amx__v4_gt(amx__v4 a, amx__v4 b) { return _mm_cmpgt_ps(a, b); }
static inline amx__v4 amx__v4_and(amx__v4 a, amx__v4 b) { return _mm_and_ps(a, b); }
static inline amx__v4 amx__v4_andnot(amx__v4 a, amx__v4 b) { return _mm_andnot_ps(a, b); } /* ~a & b */
static inline amx__v4 amx__v4_xor(amx__v4 a, amx__v4 b) { return _mm_xor_ps(a, b); }
/* Bit l = the sign bit of lane l. */
static inline int amx__v4_movemask(amx__v4 a) { return _mm_movemask_ps(a); }
/* 4 consecutive quaternions as x, y, z, w of 4 lanes, and back. */
static inline void amx__v4_load_quat4(const amx_quat *q, amx__v4 *x, amx__v4 *y, amx__v4 *z, amx__v4 *w)
{
    __m128 a = _mm_loadu_ps(&q[0].x), b = _mm_loadu_ps(&q[1].x), c = _mm_loadu_ps(&q[2].x),
           d = _mm_loadu_ps(&q[3].x);
    _MM_TRANSPOSE4_PS(a, b, c, d);
    *x = a, *y = b, *z = c, *w = d;
}
/* AMX__V4_STORE_QUAT4(q, i, vx, vy, vz, vw): stores q[i..i+3]. On SSE2 a
 * macro that transposes the variables vx..vw in place (their values are
 * lost), with the address expressions the SSE2 kernels always had, so that
 * gcc generates the same code as before the NEON port. */
#define AMX__V4_STORE_QUAT4(q, i, vx, vy, vz, vw)                                                                \
    do {                                                                                                         \
        _MM_TRANSPOSE4_PS(vx, vy, vz, vw);                                                                       \
        _mm_storeu_ps(&(q)[i].x, vx), _mm_storeu_ps(&(q)[(i) + 1].x, vy);                                        \
        _mm_storeu_ps(&(q)[(i) + 2].x, vz), _mm_storeu_ps(&(q)[(i) + 3].x, vw);                                  \
    } while (0)
/* 4 consecutive vec3 (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3) as x, y, z of 4 lanes. */
static inline void amx__v4_load_vec3x4(const amx_vec3 *v, amx__v4 *x, amx__v4 *y, amx__v4 *z)
{
    const float *f = &v[0].x;
    __m128 v0 = _mm_loadu_ps(f), v1 = _mm_loadu_ps(f + 4), v2 = _mm_loadu_ps(f + 8);
    *x = _mm_shuffle_ps(v0, _mm_shuffle_ps(v1, v2, _MM_SHUFFLE(1, 0, 0, 2)), _MM_SHUFFLE(3, 0, 3, 0));
    *y = _mm_shuffle_ps(_mm_shuffle_ps(v0, v1, _MM_SHUFFLE(0, 0, 1, 1)),
                        _mm_shuffle_ps(v1, v2, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
    *z = _mm_shuffle_ps(_mm_shuffle_ps(v0, v1, _MM_SHUFFLE(1, 1, 2, 2)), v2, _MM_SHUFFLE(3, 0, 2, 0));
}
/* Lane weights b0..b3 spread over 4 consecutive vec3 (12 floats):
 * b0 b0 b0 b1 | b1 b1 b2 b2 | b2 b3 b3 b3. */
static inline void amx__v4_spread3(amx__v4 b, amx__v4 out[3])
{
    out[0] = _mm_shuffle_ps(b, b, _MM_SHUFFLE(1, 0, 0, 0));
    out[1] = _mm_shuffle_ps(b, b, _MM_SHUFFLE(2, 2, 1, 1));
    out[2] = _mm_shuffle_ps(b, b, _MM_SHUFFLE(3, 3, 3, 2));
}
/* (a2, b0, b1, b2): the last 4 floats of a 3x4 matrix from its columns 2 and 3. */
static inline amx__v4 amx__v4_tail(amx__v4 a, amx__v4 b)
{
    __m128 z3 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 2, 2));
    return _mm_shuffle_ps(z3, b, _MM_SHUFFLE(2, 1, 2, 0));
}
#elif AMX__POSE_NEON
typedef float32x4_t amx__v4;
static inline uint32x4_t amx__v4_bits(amx__v4 a) { return vreinterpretq_u32_f32(a); }
static inline amx__v4 amx__v4_of_bits(uint32x4_t a) { return vreinterpretq_f32_u32(a); }
static inline amx__v4 amx__v4_set1(float a) { return vdupq_n_f32(a); }
static inline amx__v4 amx__v4_zero(void) { return vdupq_n_f32(0.0f); }
static inline amx__v4 amx__v4_load(const float *p) { return vld1q_f32(p); }
static inline amx__v4 amx__v4_loadu(const float *p) { return vld1q_f32(p); }
static inline amx__v4 amx__v4_load1(const float *p) { return vld1q_dup_f32(p); }
static inline void amx__v4_store(float *p, amx__v4 a) { vst1q_f32(p, a); }
static inline void amx__v4_storeu(float *p, amx__v4 a) { vst1q_f32(p, a); }
static inline amx__v4 amx__v4_add(amx__v4 a, amx__v4 b) { return vaddq_f32(a, b); }
static inline amx__v4 amx__v4_sub(amx__v4 a, amx__v4 b) { return vsubq_f32(a, b); }
static inline amx__v4 amx__v4_mul(amx__v4 a, amx__v4 b) { return vmulq_f32(a, b); }
static inline amx__v4 amx__v4_div(amx__v4 a, amx__v4 b) { return vdivq_f32(a, b); }
static inline amx__v4 amx__v4_sqrt(amx__v4 a) { return vsqrtq_f32(a); }
/* maxps semantics (see above): a select, not vmaxq_f32. */
static inline amx__v4 amx__v4_max(amx__v4 a, amx__v4 b) { return vbslq_f32(vcgtq_f32(a, b), a, b); }
static inline amx__v4 amx__v4_lt(amx__v4 a, amx__v4 b) { return amx__v4_of_bits(vcltq_f32(a, b)); }
static inline amx__v4 amx__v4_gt(amx__v4 a, amx__v4 b) { return amx__v4_of_bits(vcgtq_f32(a, b)); }
static inline amx__v4 amx__v4_and(amx__v4 a, amx__v4 b)
{
    return amx__v4_of_bits(vandq_u32(amx__v4_bits(a), amx__v4_bits(b)));
}
static inline amx__v4 amx__v4_andnot(amx__v4 a, amx__v4 b) /* ~a & b */
{
    return amx__v4_of_bits(vbicq_u32(amx__v4_bits(b), amx__v4_bits(a)));
}
static inline amx__v4 amx__v4_xor(amx__v4 a, amx__v4 b)
{
    return amx__v4_of_bits(veorq_u32(amx__v4_bits(a), amx__v4_bits(b)));
}
static inline int amx__v4_movemask(amx__v4 a)
{
    static const int32_t lane_shift[4] = {0, 1, 2, 3};
    uint32x4_t sign = vshrq_n_u32(amx__v4_bits(a), 31);
    return (int)vaddvq_u32(vshlq_u32(sign, vld1q_s32(lane_shift)));
}
static inline void amx__v4_load_quat4(const amx_quat *q, amx__v4 *x, amx__v4 *y, amx__v4 *z, amx__v4 *w)
{
    float32x4x4_t v = vld4q_f32(&q[0].x); /* de-interleaving load: the transpose */
    *x = v.val[0], *y = v.val[1], *z = v.val[2], *w = v.val[3];
}
static inline void amx__v4_store_quat4(amx_quat *q, amx__v4 x, amx__v4 y, amx__v4 z, amx__v4 w)
{
    float32x4x4_t v = {{x, y, z, w}};
    vst4q_f32(&q[0].x, v); /* interleaving store: the transpose */
}
#define AMX__V4_STORE_QUAT4(q, i, vx, vy, vz, vw) amx__v4_store_quat4(&(q)[i], vx, vy, vz, vw)
static inline void amx__v4_load_vec3x4(const amx_vec3 *v, amx__v4 *x, amx__v4 *y, amx__v4 *z)
{
    float32x4x3_t s = vld3q_f32(&v[0].x);
    *x = s.val[0], *y = s.val[1], *z = s.val[2];
}
static inline void amx__v4_spread3(amx__v4 b, amx__v4 out[3])
{
    float32x4_t lo = vzip1q_f32(b, b), hi = vzip2q_f32(b, b); /* b0 b0 b1 b1, b2 b2 b3 b3 */
    out[0] = vcopyq_laneq_f32(lo, 2, b, 0);
    out[1] = vextq_f32(lo, hi, 2);
    out[2] = vcopyq_laneq_f32(hi, 1, b, 3);
}
static inline amx__v4 amx__v4_tail(amx__v4 a, amx__v4 b)
{
    return vcopyq_laneq_f32(vextq_f32(b, b, 3), 0, a, 2);
}
#endif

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

/* L = T(pos) T(pivot) R S T(-pivot) of bone i of the pose, R from the
 * rotation scaled by 2 / |q|^2 (a non-unit q is normalised without a square
 * root; a zero q gives the identity rotation). */
void amx__pose_local_matrix(const amx_pose *pose, amx_vec3 pivot, uint32_t i, amx_mat34 *out);

/* Model matrix of bone i of the pose into model[i], from model[parent]
 * (which must be current): the scalar reference of amx_pose_to_model for one
 * bone (skeleton.h's formulas), bit-identical to it when pivot is the bone's
 * rest pivot. For incremental updates (skeleton instances, IK sub-trees). */
void amx__pose_bone_model(const amx_skeleton *skeleton, const amx_pose *pose, uint32_t i, amx_vec3 pivot,
                          amx_mat34 *model);

#endif /* AMX_POSE_INTERNAL_H */
