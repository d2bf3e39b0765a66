/* Float quaternion kernels (internal, not installed): the one fast slerp of
 * every sampler (pose clips, compressed clips), its 4-wide form, the
 * weighted accumulate / finish of the pose blend, scalar and 4-wide, and the
 * float normalise, Hamilton product and rotation of a vector (math.h's
 * amx_quat_mul and amx_quat_rotate are these).
 *
 * Contract: inputs are unit quaternions (keys, decoded keys) except where
 * stated; every function is pure. Each 4-wide kernel performs its scalar
 * kernel's operations in the same order lane by lane (kernel_simd.h), so the
 * two are bit-identical (tests/test_pose.c checks it).
 *
 * Error bound of the fast slerp (amx__kernel_slerp, amx_pose_slerp): within
 * 2e-6 rad of the exact shortest-arc slerp for unit inputs, any angle
 * (derivation at AMX__KERNEL_NLERP_DOT, measured in tests/test_pose.c). */
#ifndef AMX_KERNEL_QUAT_H
#define AMX_KERNEL_QUAT_H

#include <math.h>

#include "kernel/kernel_simd.h"

/* a + (b - a) s per component (the generic path's lerp formula). */
static inline amx_vec3 amx__kernel_lerp3(amx_vec3 a, amx_vec3 b, float s)
{
    amx_vec3 r = {a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s, a.z + (b.z - a.z) * s};
    return r;
}

/* q / |q| in float: n2 = x x + y y + z z + w w, q * (1 / sqrtf(n2)); a zero
 * or non-finite n2 gives the identity. */
static inline amx_quat amx__kernel_quat_normalize(amx_quat q)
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

/* Hamilton product a b in float (amx_quat_mul): (aw bv + bw av + av x bv,
 * aw bw - av . bv), each component summed in the order written. */
static inline amx_quat amx__kernel_quat_mul(amx_quat a, amx_quat b)
{
    amx_quat r = {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                  a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return r;
}

/* v rotated by the unit q = (u, w), in float: v + ((2w) (u x v) + 2 (u x (u x v)))
 * (amx_quat_rotate after its normalisation), cross products
 * (a.y b.z - a.z b.y, a.z b.x - a.x b.z, a.x b.y - a.y b.x). */
static inline amx_vec3 amx__kernel_quat_rotate(amx_quat q, amx_vec3 v)
{
    amx_vec3 uv = {q.y * v.z - q.z * v.y, q.z * v.x - q.x * v.z, q.x * v.y - q.y * v.x};
    amx_vec3 uuv = {q.y * uv.z - q.z * uv.y, q.z * uv.x - q.x * uv.z, q.x * uv.y - q.y * uv.x};
    float w2 = 2.0f * q.w;
    amx_vec3 r = {v.x + (uv.x * w2 + uuv.x * 2.0f), v.y + (uv.y * w2 + uuv.y * 2.0f),
                  v.z + (uv.z * w2 + uuv.z * 2.0f)};
    return r;
}

/* ---- fast slerp ---- */

/* Corrected nlerp ("onlerp"): for unit a, b' (b in a's hemisphere) with
 * d = dot(a, b') = cos(theta), the normalised lerp at a reparameterised time
 *   t' = t + t (t - 1/2) (t - 1) k(d),   k(d) = e (2/3 + 0.19 e),  e = 1 - d
 * follows the slerp angle t theta within 1.2e-6 rad for d >= 0.95 (rotations
 * up to 36 degrees apart; derivation: 2/3 e is the small-angle limit of the
 * best k, 0.19 fitted by minimax in double over d in [0.95, 1]), plus float
 * rounding (measured total <= 2e-6 rad in tests/test_pose.c). Below 0.95
 * amx__kernel_slerp first halves the arc (no transcendental function). */
#define AMX__KERNEL_NLERP_DOT 0.95f

/* t (t - 1/2) (t - 1), the shape of the time correction (one per sample). */
static inline float amx__kernel_nlerp_shape(float t) { return t * (t - 0.5f) * (t - 1.0f); }

/* ((ax bx + ay by) + az bz) + aw bw */
static inline float amx__kernel_quat_dot(amx_quat a, amx_quat b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

/* amx__kernel_nlerp with d = amx__kernel_quat_dot(a, b) already computed. */
static inline amx_quat amx__kernel_nlerp_dot(amx_quat a, amx_quat b, float t, float c, float d)
{
    float ad = fabsf(d), e = 1.0f - ad;
    float tc = t + c * (e * (0.6666667f + 0.19f * e));
    float ka = 1.0f - tc, kb = d < 0.0f ? -tc : tc;
    amx_quat r = {ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z, ka * a.w + kb * b.w};
    float n2 = r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w;
    float inv = 1.0f / sqrtf(n2);
    amx_quat u = {r.x * inv, r.y * inv, r.z * inv, r.w * inv};
    return u;
}

/* The corrected nlerp of a, b at t with shape c = amx__kernel_nlerp_shape(t),
 * for |dot(a, b)| >= AMX__KERNEL_NLERP_DOT: |r|^2 >= 0.97, no zero check. */
static inline amx_quat amx__kernel_nlerp(amx_quat a, amx_quat b, float t, float c)
{
    return amx__kernel_nlerp_dot(a, b, t, c, amx__kernel_quat_dot(a, b));
}

/* The long-arc part of the fast slerp (|dot(a, b)| < AMX__KERNEL_NLERP_DOT or
 * not finite; a, b: x y z w), kernel_quat.c: out of line, so that the
 * short-arc path the samplers take for nearly every pair stays small and in
 * registers in their loops. */
amx_quat amx__kernel_slerp_long(const float *a, const float *b, float t);

/* Shortest-arc slerp of unit a, b at t in [0, 1] (amx_pose_slerp), a and b
 * read as x y z w from memory (the samplers' key rows and decoded keys).
 * Below the nlerp threshold the arc is halved until it is short enough:
 * m = (a + b') / |a + b'| is the arc's midpoint (exact up to rounding), t
 * selects the half ([a, m] at 2t or [m, b'] at 2t - 1, both exact in float)
 * and the new cos = (1 + d) / |a + b'|; arcs of 90 degrees (d = 0) take 3
 * halvings to reach d >= 0.95, then amx__kernel_nlerp. Each halving adds a
 * rounding error of about 1e-7 rad; the total stays within the 2e-6 bound.
 * Opposite or non-finite inputs (no defined arc) stop the halving. Short
 * arcs (the common case) compute the dot product once: amx__kernel_nlerp of
 * a and the unflipped b is bit-identical to it on b' = -b (negations are
 * exact). */
static inline amx_quat amx__kernel_slerp_at(const float *a, const float *b, float t)
{
    amx_quat qa = {a[0], a[1], a[2], a[3]}, qb = {b[0], b[1], b[2], b[3]};
    float d = amx__kernel_quat_dot(qa, qb);
    if (fabsf(d) >= AMX__KERNEL_NLERP_DOT)
        return amx__kernel_nlerp_dot(qa, qb, t, amx__kernel_nlerp_shape(t), d);
    return amx__kernel_slerp_long(a, b, t);
}

/* amx__kernel_slerp_at on values. */
static inline amx_quat amx__kernel_slerp(amx_quat a, amx_quat b, float t)
{
    return amx__kernel_slerp_at(&a.x, &b.x, t);
}

/* ---- weighted accumulate / finish (the pose blend, float) ----
 * A blend of rotations q_l with weights b_l >= 0 is
 *   acc = 0; for each l: acc += (dot(acc, q_l) < 0 ? -b_l : b_l) q_l;
 *   result = amx__kernel_quat_normalize(acc)
 * (dot summed x, y, z, w in that order): float sums, the hemisphere of each
 * q_l chosen against the sum so far. No error bound beyond float rounding of
 * these operations; the mixer's double-precision sum is amx__dquat_sum
 * (kernel_dquat.h). */
static inline amx_quat amx__kernel_quat_accumulate(amx_quat acc, amx_quat q, float b)
{
    float d = acc.x * q.x + acc.y * q.y + acc.z * q.z + acc.w * q.w;
    float bq = d < 0.0f ? -b : b;
    acc.x += bq * q.x, acc.y += bq * q.y, acc.z += bq * q.z, acc.w += bq * q.w;
    return acc;
}

#if AMX__SIMD
/* 4 lanes of amx__kernel_quat_accumulate: a[0..3] = x, y, z, w of 4 sums (in
 * place), q[0..3] the 4 quaternions (SoA), b the 4 weights. */
static inline void amx__kernel_quat_accumulate4(amx__v4 a[4], const amx__v4 q[4], amx__v4 b)
{
    amx__v4 d = amx__v4_dot4(a[0], a[1], a[2], a[3], q[0], q[1], q[2], q[3]);
    amx__v4 flip = amx__v4_and(amx__v4_lt(d, amx__v4_zero()), amx__v4_set1(-0.0f));
    amx__v4 bq = amx__v4_xor(b, flip);
    for (int c = 0; c < 4; c++)
        a[c] = amx__v4_add(a[c], amx__v4_mul(bq, q[c]));
}

/* 4 lanes of amx__kernel_quat_mul: out = a b, a[0..3], b[0..3] and out[0..3]
 * x, y, z, w of 4 quaternions (SoA), each component summed in the scalar's order. */
static inline void amx__kernel_quat_mul4(const amx__v4 a[4], const amx__v4 b[4], amx__v4 out[4])
{
    amx__v4 x = amx__v4_sub(
        amx__v4_add(amx__v4_add(amx__v4_mul(a[3], b[0]), amx__v4_mul(a[0], b[3])), amx__v4_mul(a[1], b[2])),
        amx__v4_mul(a[2], b[1]));
    amx__v4 y = amx__v4_add(
        amx__v4_add(amx__v4_sub(amx__v4_mul(a[3], b[1]), amx__v4_mul(a[0], b[2])), amx__v4_mul(a[1], b[3])),
        amx__v4_mul(a[2], b[0]));
    amx__v4 z = amx__v4_add(
        amx__v4_sub(amx__v4_add(amx__v4_mul(a[3], b[2]), amx__v4_mul(a[0], b[1])), amx__v4_mul(a[1], b[0])),
        amx__v4_mul(a[2], b[3]));
    amx__v4 w = amx__v4_sub(
        amx__v4_sub(amx__v4_sub(amx__v4_mul(a[3], b[3]), amx__v4_mul(a[0], b[0])), amx__v4_mul(a[1], b[1])),
        amx__v4_mul(a[2], b[2]));
    out[0] = x, out[1] = y, out[2] = z, out[3] = w;
}

/* 4 lanes of amx__kernel_quat_normalize's arithmetic (q in place, SoA);
 * returns n2: the caller redoes the lanes where !(n2 > 0) or !(n2 < inf). */
static inline amx__v4 amx__kernel_quat_normalize4(amx__v4 q[4])
{
    amx__v4 n2 = amx__v4_dot4(q[0], q[1], q[2], q[3], q[0], q[1], q[2], q[3]);
    amx__v4 inv = amx__v4_div(amx__v4_set1(1.0f), amx__v4_sqrt(n2));
    for (int c = 0; c < 4; c++)
        q[c] = amx__v4_mul(q[c], inv);
    return n2;
}

/* amx__kernel_nlerp_shape of 4 lanes: (t (t - 1/2)) (t - 1), the scalar's order. */
static inline amx__v4 amx__kernel_nlerp_shape4(amx__v4 t)
{
    return amx__v4_mul(amx__v4_mul(t, amx__v4_sub(t, amx__v4_set1(0.5f))), amx__v4_sub(t, amx__v4_set1(1.0f)));
}

/* Four amx__kernel_nlerp at once, lane l at its own time: a[0..3], b[0..3]
 * consecutive quaternions, t and c = amx__kernel_nlerp_shape4(t) per lane, the
 * results into out[0..3]. Returns a 4-bit mask of the lanes whose |dot| is
 * below AMX__KERNEL_NLERP_DOT: the caller redoes them with amx__kernel_slerp
 * (exact same result as the scalar path). */
static inline int amx__kernel_nlerp4_lanes(const amx_quat *a, const amx_quat *b, amx__v4 t, amx__v4 c,
                                           amx_quat *out)
{
    amx__v4 ax, ay, az, aw, bx, by, bz, bw;
    amx__v4_load_quat4(a, &ax, &ay, &az, &aw);
    amx__v4_load_quat4(b, &bx, &by, &bz, &bw);
    amx__v4 d = amx__v4_dot4(ax, ay, az, aw, bx, by, bz, bw);
    amx__v4 sign_bit = amx__v4_set1(-0.0f);
    amx__v4 negative = amx__v4_lt(d, amx__v4_zero());
    amx__v4 abs_d = amx__v4_andnot(sign_bit, d); /* fabsf */
    amx__v4 e = amx__v4_sub(amx__v4_set1(1.0f), abs_d);
    amx__v4 k = amx__v4_mul(e, amx__v4_add(amx__v4_set1(0.6666667f), amx__v4_mul(amx__v4_set1(0.19f), e)));
    amx__v4 tc = amx__v4_add(t, amx__v4_mul(c, k));
    amx__v4 kb = amx__v4_xor(tc, amx__v4_and(negative, sign_bit)); /* d < 0 ? -tc : tc */
    amx__v4 ka = amx__v4_sub(amx__v4_set1(1.0f), tc);
    amx__v4 rx = amx__v4_add(amx__v4_mul(ka, ax), amx__v4_mul(kb, bx));
    amx__v4 ry = amx__v4_add(amx__v4_mul(ka, ay), amx__v4_mul(kb, by));
    amx__v4 rz = amx__v4_add(amx__v4_mul(ka, az), amx__v4_mul(kb, bz));
    amx__v4 rw = amx__v4_add(amx__v4_mul(ka, aw), amx__v4_mul(kb, bw));
    amx__v4 n2 = amx__v4_dot4(rx, ry, rz, rw, rx, ry, rz, rw);
    amx__v4 inv = amx__v4_div(amx__v4_set1(1.0f), amx__v4_sqrt(n2));
    rx = amx__v4_mul(rx, inv), ry = amx__v4_mul(ry, inv), rz = amx__v4_mul(rz, inv), rw = amx__v4_mul(rw, inv);
    AMX__V4_STORE_QUAT4(out, 0, rx, ry, rz, rw);
    return amx__v4_movemask(amx__v4_lt(abs_d, amx__v4_set1(AMX__KERNEL_NLERP_DOT)));
}

/* amx__kernel_nlerp4_lanes with one t (and c = amx__kernel_nlerp_shape(t)) for the 4 lanes. */
static inline int amx__kernel_nlerp4(const amx_quat *a, const amx_quat *b, float t, float c, amx_quat *out)
{
    return amx__kernel_nlerp4_lanes(a, b, amx__v4_set1(t), amx__v4_set1(c), out);
}
#endif

#endif /* AMX_KERNEL_QUAT_H */
