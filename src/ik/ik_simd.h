/* 4-float vectors for the two-bone and aim solvers: a vec3 in lanes x, y, z
 * (lane w: don't care), a quaternion in x, y, z, w. SSE2 on x86 (__m128),
 * else a struct of 4 floats with the same operations lane by lane. The
 * operations round as the scalar helpers of ik_math.h do, in the same order
 * (dot products ((x + y) + z), ik_cross, ik_qmul's sums), so both back ends
 * compute the same numbers; the SSE2 one in about half the instructions of
 * scalar code, which moves 3-float structs between registers. Not installed. */
#ifndef AMX_IK_SIMD_H
#define AMX_IK_SIMD_H

#include <math.h>
#include <stdbool.h>

#include "animix/math.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define AMX__IK_SSE2 1
typedef __m128 ik4;

static inline ik4 ik4_set(float x, float y, float z, float w) { return _mm_setr_ps(x, y, z, w); }
static inline ik4 ik4_splat(float a) { return _mm_set1_ps(a); }
/* 3 floats (lane w 0) and 4 floats, unaligned. */
static inline ik4 ik4_load3(const float *p)
{
    return _mm_movelh_ps(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(const void *)p), _mm_load_ss(p + 2));
}
static inline ik4 ik4_load4(const float *p) { return _mm_loadu_ps(p); }
static inline void ik4_store4(float *p, ik4 a) { _mm_storeu_ps(p, a); }
static inline float ik4_x(ik4 a) { return _mm_cvtss_f32(a); }
static inline float ik4_y(ik4 a) { return _mm_cvtss_f32(_mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 1, 1, 1))); }
static inline float ik4_z(ik4 a) { return _mm_cvtss_f32(_mm_movehl_ps(a, a)); }
static inline float ik4_w(ik4 a) { return _mm_cvtss_f32(_mm_shuffle_ps(a, a, _MM_SHUFFLE(3, 3, 3, 3))); }
static inline ik4 ik4_add(ik4 a, ik4 b) { return _mm_add_ps(a, b); }
static inline ik4 ik4_sub(ik4 a, ik4 b) { return _mm_sub_ps(a, b); }
static inline ik4 ik4_mul(ik4 a, ik4 b) { return _mm_mul_ps(a, b); }
static inline ik4 ik4_scale(ik4 a, float s) { return _mm_mul_ps(a, _mm_set1_ps(s)); }
static inline ik4 ik4_div(ik4 a, ik4 b) { return _mm_div_ps(a, b); }
static inline ik4 ik4_sqrt(ik4 a) { return _mm_sqrt_ps(a); }
/* Bit l set when lane l of a > b (false for NaN). */
static inline int ik4_gt_bits(ik4 a, ik4 b) { return _mm_movemask_ps(_mm_cmpgt_ps(a, b)); }
/* Lane l of a where lane l of c > d, else 0. */
static inline ik4 ik4_keep_gt(ik4 a, ik4 c, ik4 d) { return _mm_and_ps(a, _mm_cmpgt_ps(c, d)); }
/* Some lane of a is NaN. */
static inline bool ik4_any_nan(ik4 a) { return _mm_movemask_ps(_mm_cmpunord_ps(a, a)) != 0; }
/* Lane l of a in every lane; lanes x, y, z, w of a in lanes 0..3. */
#define IK4_LANE(a, l) _mm_shuffle_ps((a), (a), _MM_SHUFFLE(l, l, l, l))
#define IK4_SWIZZLE(a, x, y, z, w) _mm_shuffle_ps((a), (a), _MM_SHUFFLE(w, z, y, x))
/* (a.x b.x + a.y b.y) + a.z b.z. */
static inline float ik4_dot3(ik4 a, ik4 b)
{
    __m128 m = _mm_mul_ps(a, b);
    __m128 s = _mm_add_ss(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 1, 1, 1)));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_movehl_ps(m, m)));
}
/* ((x + y) + z) + w of a * b. */
static inline float ik4_dot4(ik4 a, ik4 b)
{
    __m128 m = _mm_mul_ps(a, b);
    __m128 s = _mm_add_ss(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 1, 1, 1)));
    s = _mm_add_ss(s, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_shuffle_ps(m, m, _MM_SHUFFLE(3, 3, 3, 3))));
}
/* a x b (ik_cross: x = a.y b.z - a.z b.y, ...); lane w 0 - 0 of finite lanes. */
static inline ik4 ik4_cross(ik4 a, ik4 b)
{
    __m128 a_yzx = _mm_shuffle_ps(a, a, _MM_SHUFFLE(3, 0, 2, 1)), b_yzx = _mm_shuffle_ps(b, b, _MM_SHUFFLE(3, 0, 2, 1));
    __m128 c = _mm_sub_ps(_mm_mul_ps(a, b_yzx), _mm_mul_ps(a_yzx, b)); /* (z, x, y) of the cross product */
    return _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 0, 2, 1));
}
/* The quaternion product of ik_qmul, its sums in its order. */
static inline ik4 ik4_qmul(ik4 a, ik4 b)
{
    const __m128 s1 = _mm_castsi128_ps(_mm_setr_epi32(0, (int)0x80000000u, 0, (int)0x80000000u));
    const __m128 s2 = _mm_castsi128_ps(_mm_setr_epi32(0, 0, (int)0x80000000u, (int)0x80000000u));
    const __m128 s3 = _mm_castsi128_ps(_mm_setr_epi32((int)0x80000000u, 0, 0, (int)0x80000000u));
    __m128 r = _mm_mul_ps(IK4_LANE(a, 3), b);
    r = _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(IK4_LANE(a, 0), _mm_shuffle_ps(b, b, _MM_SHUFFLE(0, 1, 2, 3))), s1));
    r = _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(IK4_LANE(a, 1), _mm_shuffle_ps(b, b, _MM_SHUFFLE(1, 0, 3, 2))), s2));
    return _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(IK4_LANE(a, 2), _mm_shuffle_ps(b, b, _MM_SHUFFLE(2, 3, 0, 1))), s3));
}
/* (v.x, v.y, v.z, w). */
static inline ik4 ik4_with_w(ik4 v, float w)
{
    __m128 zw = _mm_unpacklo_ps(_mm_movehl_ps(v, v), _mm_set_ss(w)); /* (z, w, ., .) */
    return _mm_movelh_ps(v, zw);
}
/* Lanes x, y, z of a, b, c, d as rows: *x = (a.x, b.x, c.x, d.x), *y likewise,
 * *z likewise. */
static inline void ik4_transpose4x3(ik4 a, ik4 b, ik4 c, ik4 d, ik4 *x, ik4 *y, ik4 *z)
{
    __m128 ab_lo = _mm_unpacklo_ps(a, b), cd_lo = _mm_unpacklo_ps(c, d); /* (a.x, b.x, a.y, b.y), (c.x, d.x, ...) */
    __m128 ab_hi = _mm_unpackhi_ps(a, b), cd_hi = _mm_unpackhi_ps(c, d); /* (a.z, b.z, ., .), (c.z, d.z, ., .) */
    *x = _mm_movelh_ps(ab_lo, cd_lo);
    *y = _mm_movehl_ps(cd_lo, ab_lo);
    *z = _mm_movelh_ps(ab_hi, cd_hi);
}
#else
#define AMX__IK_SSE2 0
typedef struct ik4 {
    float v[4];
} ik4;

static inline ik4 ik4_set(float x, float y, float z, float w)
{
    ik4 r = {{x, y, z, w}};
    return r;
}
static inline ik4 ik4_splat(float a) { return ik4_set(a, a, a, a); }
static inline ik4 ik4_load3(const float *p) { return ik4_set(p[0], p[1], p[2], 0.0f); }
static inline ik4 ik4_load4(const float *p) { return ik4_set(p[0], p[1], p[2], p[3]); }
static inline void ik4_store4(float *p, ik4 a)
{
    for (int l = 0; l < 4; l++)
        p[l] = a.v[l];
}
static inline float ik4_x(ik4 a) { return a.v[0]; }
static inline float ik4_y(ik4 a) { return a.v[1]; }
static inline float ik4_z(ik4 a) { return a.v[2]; }
static inline float ik4_w(ik4 a) { return a.v[3]; }
static inline ik4 ik4_add(ik4 a, ik4 b) { return ik4_set(a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]); }
static inline ik4 ik4_sub(ik4 a, ik4 b) { return ik4_set(a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]); }
static inline ik4 ik4_mul(ik4 a, ik4 b) { return ik4_set(a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]); }
static inline ik4 ik4_scale(ik4 a, float s) { return ik4_mul(a, ik4_splat(s)); }
static inline ik4 ik4_div(ik4 a, ik4 b) { return ik4_set(a.v[0] / b.v[0], a.v[1] / b.v[1], a.v[2] / b.v[2], a.v[3] / b.v[3]); }
static inline ik4 ik4_sqrt(ik4 a) { return ik4_set(sqrtf(a.v[0]), sqrtf(a.v[1]), sqrtf(a.v[2]), sqrtf(a.v[3])); }
static inline int ik4_gt_bits(ik4 a, ik4 b)
{
    int bits = 0;
    for (int l = 0; l < 4; l++)
        bits |= (a.v[l] > b.v[l]) << l;
    return bits;
}
static inline ik4 ik4_keep_gt(ik4 a, ik4 c, ik4 d)
{
    for (int l = 0; l < 4; l++)
        a.v[l] = c.v[l] > d.v[l] ? a.v[l] : 0.0f;
    return a;
}
static inline bool ik4_any_nan(ik4 a) { return isnan(a.v[0]) || isnan(a.v[1]) || isnan(a.v[2]) || isnan(a.v[3]); }
#define IK4_LANE(a, l) ik4_splat((a).v[l])
#define IK4_SWIZZLE(a, x, y, z, w) ik4_set((a).v[x], (a).v[y], (a).v[z], (a).v[w])
static inline float ik4_dot3(ik4 a, ik4 b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
static inline float ik4_dot4(ik4 a, ik4 b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2] + a.v[3] * b.v[3]; }
static inline ik4 ik4_cross(ik4 a, ik4 b)
{
    return ik4_set(a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
                   a.v[0] * b.v[1] - a.v[1] * b.v[0], 0.0f);
}
static inline ik4 ik4_qmul(ik4 a, ik4 b)
{
    const float ax = a.v[0], ay = a.v[1], az = a.v[2], aw = a.v[3], bx = b.v[0], by = b.v[1], bz = b.v[2], bw = b.v[3];
    return ik4_set(aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                   aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz);
}
static inline ik4 ik4_with_w(ik4 v, float w) { return ik4_set(v.v[0], v.v[1], v.v[2], w); }
static inline void ik4_transpose4x3(ik4 a, ik4 b, ik4 c, ik4 d, ik4 *x, ik4 *y, ik4 *z)
{
    *x = ik4_set(a.v[0], b.v[0], c.v[0], d.v[0]);
    *y = ik4_set(a.v[1], b.v[1], c.v[1], d.v[1]);
    *z = ik4_set(a.v[2], b.v[2], c.v[2], d.v[2]);
}
#endif

/* ---- shared compositions ---- */

/* The 3x3 transpose of the columns a, b, c (lanes x, y, z): *r0 = (a.x, b.x, c.x, 0),
 * *r1 = (a.y, b.y, c.y, 0), *r2 = (a.z, b.z, c.z, 0). */
static inline void ik4_transpose3(ik4 a, ik4 b, ik4 c, ik4 *r0, ik4 *r1, ik4 *r2)
{
    ik4_transpose4x3(a, b, c, ik4_splat(0.0f), r0, r1, r2);
}
/* (a.a, b.b, c.c, d.d), each summed as ik4_dot3 ((x + y) + z): the 3 x 4
 * transpose, then lane-wise products. */
static inline ik4 ik4_lengths2(ik4 a, ik4 b, ik4 c, ik4 d)
{
    ik4 x, y, z;
    ik4_transpose4x3(a, b, c, d, &x, &y, &z);
    return ik4_add(ik4_add(ik4_mul(x, x), ik4_mul(y, y)), ik4_mul(z, z));
}

static inline ik4 ik4_from_vec3(amx_vec3 v) { return ik4_load3(&v.x); }
static inline ik4 ik4_from_quat(amx_quat q) { return ik4_load4(&q.x); }
static inline amx_vec3 ik4_to_vec3(ik4 a)
{
    amx_vec3 r = {ik4_x(a), ik4_y(a), ik4_z(a)};
    return r;
}
static inline amx_quat ik4_to_quat(ik4 a)
{
    amx_quat r;
    ik4_store4(&r.x, a);
    return r;
}
/* c0 v.x + c1 v.y + c2 v.z (+ c3): a 3x4 matrix's columns times a vector / point. */
static inline ik4 ik4_combine3(ik4 c0, ik4 c1, ik4 c2, ik4 v)
{
    return ik4_add(ik4_add(ik4_mul(c0, IK4_LANE(v, 0)), ik4_mul(c1, IK4_LANE(v, 1))), ik4_mul(c2, IK4_LANE(v, 2)));
}
/* v rotated by q = (u, w) times |q|^2 (ik_rotate_scaled's formula, summed in
 * another order): (w^2 - u.u) v + 2w (u x v) + 2 (u.v) u, the last term (the
 * last one ready) added last. */
static inline ik4 ik4_rotate_scaled(ik4 q, ik4 v)
{
    float w = ik4_w(q), uu = ik4_dot3(q, q), uv = ik4_dot3(q, v);
    return ik4_add(ik4_add(ik4_scale(v, w * w - uu), ik4_scale(ik4_cross(q, v), 2.0f * w)), ik4_scale(q, 2.0f * uv));
}

#endif /* AMX_IK_SIMD_H */
