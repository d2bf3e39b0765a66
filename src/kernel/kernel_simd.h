/* 4-wide SIMD primitives of the kernels (internal, not installed).
 *
 * Contract: the kernels of src/kernel/ (nlerp of 4 channels, the blend's
 * accumulation and finish of 4 bones, the local rotation-scale parts and the
 * parent products of local-to-model) are written once on amx__v4 and these
 * primitives: SSE2 on x86, AArch64 Advanced SIMD (NEON) on ARM, none
 * elsewhere (AMX__SIMD 0: callers use the scalar kernels only).
 *
 * Error bound: none added. Every arithmetic primitive is one correctly
 * rounded IEEE operation per lane (add, sub, mul, div, sqrt; never a fused
 * multiply-add: the build has -ffp-contract=off), so a kernel doing the scalar
 * reference's operations in its order is bit-identical to it
 * (tests/test_pose.c compares them). Comparisons give all-ones / all-zeros
 * lanes, false for NaN operands; amx__v4_max is maxps's `a > b ? a : b` (b
 * when either is NaN, b for max(-0, +0)), not NEON's vmaxq (which propagates
 * NaN). */
#ifndef AMX_KERNEL_SIMD_H
#define AMX_KERNEL_SIMD_H

#include <stdint.h>

#include "animix/math.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define AMX__SIMD_SSE2 1
#define AMX__SIMD_NEON 0
#define AMX__SIMD_NAME "SSE2"
#elif defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#define AMX__SIMD_SSE2 0
#define AMX__SIMD_NEON 1
#define AMX__SIMD_NAME "NEON"
#else
#define AMX__SIMD_SSE2 0
#define AMX__SIMD_NEON 0
#define AMX__SIMD_NAME "scalar only"
#endif
/* The amx__v4 type and primitives exist (else every kernel is its scalar reference). */
#define AMX__SIMD (AMX__SIMD_SSE2 || AMX__SIMD_NEON)

#if AMX__SIMD_SSE2
typedef __m128 amx__v4;
/* AMX__V4_ISA(sse2, neon): the SSE2 or the NEON form of a primitive, so that
 * each primitive is written once with both forms side by side. */
#define AMX__V4_ISA(sse2, neon) sse2
#elif AMX__SIMD_NEON
typedef float32x4_t amx__v4;
#define AMX__V4_ISA(sse2, neon) neon
static inline uint32x4_t amx__v4_bits(amx__v4 a) { return vreinterpretq_u32_f32(a); }
static inline amx__v4 amx__v4_of_bits(uint32x4_t a) { return vreinterpretq_f32_u32(a); }
#endif

#if AMX__SIMD
static inline amx__v4 amx__v4_set1(float a) { return AMX__V4_ISA(_mm_set1_ps, vdupq_n_f32)(a); }
static inline amx__v4 amx__v4_zero(void) { return AMX__V4_ISA(_mm_setzero_ps(), vdupq_n_f32(0.0f)); }
/* (a, b, c, d) in lanes 0..3, built in registers (4 scalar stores read back as one vector would stall
 * store forwarding). */
static inline amx__v4 amx__v4_set4(float a, float b, float c, float d)
{
    return AMX__V4_ISA(_mm_setr_ps(a, b, c, d), ((float32x4_t){a, b, c, d}));
}
/* p 16-byte aligned (load, store) or not (loadu, storeu); load1: *p in every lane. */
static inline amx__v4 amx__v4_load(const float *p) { return AMX__V4_ISA(_mm_load_ps, vld1q_f32)(p); }
static inline amx__v4 amx__v4_loadu(const float *p) { return AMX__V4_ISA(_mm_loadu_ps, vld1q_f32)(p); }
static inline amx__v4 amx__v4_load1(const float *p) { return AMX__V4_ISA(_mm_load1_ps, vld1q_dup_f32)(p); }
static inline void amx__v4_store(float *p, amx__v4 a) { AMX__V4_ISA(_mm_store_ps, vst1q_f32)(p, a); }
static inline void amx__v4_storeu(float *p, amx__v4 a) { AMX__V4_ISA(_mm_storeu_ps, vst1q_f32)(p, a); }
static inline amx__v4 amx__v4_add(amx__v4 a, amx__v4 b) { return AMX__V4_ISA(_mm_add_ps, vaddq_f32)(a, b); }
static inline amx__v4 amx__v4_sub(amx__v4 a, amx__v4 b) { return AMX__V4_ISA(_mm_sub_ps, vsubq_f32)(a, b); }
static inline amx__v4 amx__v4_mul(amx__v4 a, amx__v4 b) { return AMX__V4_ISA(_mm_mul_ps, vmulq_f32)(a, b); }
static inline amx__v4 amx__v4_div(amx__v4 a, amx__v4 b) { return AMX__V4_ISA(_mm_div_ps, vdivq_f32)(a, b); }
static inline amx__v4 amx__v4_sqrt(amx__v4 a) { return AMX__V4_ISA(_mm_sqrt_ps, vsqrtq_f32)(a); }
/* maxps semantics (see above); on NEON a select, not vmaxq_f32. */
static inline amx__v4 amx__v4_max(amx__v4 a, amx__v4 b)
{
    return AMX__V4_ISA(_mm_max_ps(a, b), vbslq_f32(vcgtq_f32(a, b), a, b));
}
static inline amx__v4 amx__v4_lt(amx__v4 a, amx__v4 b)
{
    return AMX__V4_ISA(_mm_cmplt_ps(a, b), amx__v4_of_bits(vcltq_f32(a, b)));
}
static inline amx__v4 amx__v4_gt(amx__v4 a, amx__v4 b)
{
    return AMX__V4_ISA(_mm_cmpgt_ps(a, b), amx__v4_of_bits(vcgtq_f32(a, b)));
}
static inline amx__v4 amx__v4_and(amx__v4 a, amx__v4 b)
{
    return AMX__V4_ISA(_mm_and_ps(a, b), amx__v4_of_bits(vandq_u32(amx__v4_bits(a), amx__v4_bits(b))));
}
static inline amx__v4 amx__v4_andnot(amx__v4 a, amx__v4 b) /* ~a & b */
{
    return AMX__V4_ISA(_mm_andnot_ps(a, b), amx__v4_of_bits(vbicq_u32(amx__v4_bits(b), amx__v4_bits(a))));
}
static inline amx__v4 amx__v4_xor(amx__v4 a, amx__v4 b)
{
    return AMX__V4_ISA(_mm_xor_ps(a, b), amx__v4_of_bits(veorq_u32(amx__v4_bits(a), amx__v4_bits(b))));
}
#endif

/* The primitives whose two forms differ in shape. */
#if AMX__SIMD_SSE2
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
#elif AMX__SIMD_NEON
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

#if AMX__SIMD
/* ((ax bx + ay by) + az bz) + aw bw per lane: the 4-component dot product in
 * the scalar kernels' order. */
static inline amx__v4 amx__v4_dot4(amx__v4 ax, amx__v4 ay, amx__v4 az, amx__v4 aw, amx__v4 bx, amx__v4 by,
                                   amx__v4 bz, amx__v4 bw)
{
    return amx__v4_add(amx__v4_add(amx__v4_add(amx__v4_mul(ax, bx), amx__v4_mul(ay, by)), amx__v4_mul(az, bz)),
                       amx__v4_mul(aw, bw));
}
#endif

#endif /* AMX_KERNEL_SIMD_H */
