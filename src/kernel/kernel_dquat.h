/* Double-precision quaternion helpers (internal, not installed): the one
 * definition of the double arithmetic that math.h's quaternion functions,
 * the additive deltas, the compressed clips' builder and error measure, and
 * the mixer's quaternion blend compute with.
 *
 * Contract: amx__dquat holds x, y, z, w in double; conversions from float are
 * exact, amx__dquat_to_quat rounds each component to float once. Each
 * function states its formula; its operations are made in that order (with
 * -ffp-contract=off), so results are reproducible bit for bit. Error bound:
 * double rounding (about 1e-16 relative per operation) before the final
 * rounding to float. Pure functions. */
#ifndef AMX_KERNEL_DQUAT_H
#define AMX_KERNEL_DQUAT_H

#include <math.h>
#include <stdint.h>

#include "animix/math.h"

typedef struct amx__dquat {
    double x, y, z, w;
} amx__dquat;

static inline amx__dquat amx__dquat_make(double x, double y, double z, double w)
{
    amx__dquat r = {x, y, z, w};
    return r;
}

/* q widened to double (exact). */
static inline amx__dquat amx__dquat_of(amx_quat q)
{
    return amx__dquat_make((double)q.x, (double)q.y, (double)q.z, (double)q.w);
}

/* Each component rounded to float. */
static inline amx_quat amx__dquat_to_quat(amx__dquat q)
{
    amx_quat r = {(float)q.x, (float)q.y, (float)q.z, (float)q.w};
    return r;
}

/* ((ax bx + ay by) + az bz) + aw bw */
static inline double amx__dquat_dot(amx__dquat a, amx__dquat b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

/* k q */
static inline amx__dquat amx__dquat_scale(amx__dquat q, double k)
{
    return amx__dquat_make(k * q.x, k * q.y, k * q.z, k * q.w);
}

/* sa a + sb b */
static inline amx__dquat amx__dquat_combine(amx__dquat a, double sa, amx__dquat b, double sb)
{
    return amx__dquat_make(sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z, sa * a.w + sb * b.w);
}

static inline amx__dquat amx__dquat_conj(amx__dquat q) { return amx__dquat_make(-q.x, -q.y, -q.z, q.w); }

/* Hamilton product a b = (aw bv + bw av + av x bv, aw bw - av . bv), each
 * component summed in the order written. */
static inline amx__dquat amx__dquat_mul(amx__dquat a, amx__dquat b)
{
    return amx__dquat_make(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                           a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                           a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
                           a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}

/* q / |q| in double (each component divided by sqrt(n2)); a zero or
 * non-finite n2 gives the identity. amx__dquat_to_quat of it is
 * amx_quat_normalize(q). */
static inline amx__dquat amx__dquat_unit(amx_quat q)
{
    amx__dquat d = amx__dquat_of(q);
    double n2 = amx__dquat_dot(d, d);
    if (!(n2 > 0.0) || !isfinite(n2))
        return amx__dquat_make(0.0, 0.0, 0.0, 1.0);
    double len = sqrt(n2);
    return amx__dquat_make(d.x / len, d.y / len, d.z / len, d.w / len);
}

/* Angle in radians, in [0, pi], between unit a and b as rotations:
 * 2 atan2(|v|, |w|) of conj(a) b (q and -q are the same rotation). */
static inline double amx__dquat_angle(amx__dquat a, amx__dquat b)
{
    amx__dquat d = amx__dquat_mul(amx__dquat_conj(a), b);
    double v = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return 2.0 * atan2(v, fabs(d.w));
}

/* ---- weighted accumulate / finish in double (order-independent blend) ----
 * sum = sum of b_l q_l', q_l' = q_l or -q_l in the hemisphere of the sum so
 * far (of the first contributor while the sum is ~zero: |sum|^2 <= 1e-24
 * (sum of |b|)^2); result = normalise(sum) in double, one rounding to float.
 * A single contributor gives itself unchanged (amx__dquat_sum_result). */
typedef struct amx__dquat_sum {
    double x, y, z, w, weight; /* the sum and the sum of |b| */
    amx_quat first;            /* the first contributor */
    uint32_t count;
} amx__dquat_sum;

/* An empty sum. */
static inline amx__dquat_sum amx__dquat_sum_empty(void)
{
    amx__dquat_sum s = {0.0, 0.0, 0.0, 0.0, 0.0, {0.0f, 0.0f, 0.0f, 1.0f}, 0u};
    return s;
}

/* Adds b q, q moved to the hemisphere of the sum so far. */
static inline void amx__dquat_sum_add(amx__dquat_sum *acc, amx_quat q, double b)
{
    if (acc->count == 0)
        acc->first = q;
    double norm2 = acc->x * acc->x + acc->y * acc->y + acc->z * acc->z + acc->w * acc->w;
    double dot = acc->x * (double)q.x + acc->y * (double)q.y + acc->z * (double)q.z + acc->w * (double)q.w;
    if (!(norm2 > 1e-24 * acc->weight * acc->weight)) {
        amx_quat f = acc->first;
        dot = (double)(f.x * q.x + f.y * q.y + f.z * q.z + f.w * q.w); /* amx_quat_dot, in float */
    }
    if (dot < 0.0)
        b = -b;
    acc->x += b * (double)q.x;
    acc->y += b * (double)q.y;
    acc->z += b * (double)q.z;
    acc->w += b * (double)q.w;
    acc->weight += fabs(b);
    acc->count++;
}

/* The blend: the first contributor alone when count is 1, else normalise(sum)
 * in double; a zero or non-finite sum gives the identity. */
static inline amx_quat amx__dquat_sum_result(const amx__dquat_sum *acc)
{
    if (acc->count == 1)
        return acc->first;
    double norm2 = acc->x * acc->x + acc->y * acc->y + acc->z * acc->z + acc->w * acc->w;
    if (!(norm2 > 0.0) || !isfinite(norm2)) {
        amx_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
        return identity;
    }
    double inv = 1.0 / sqrt(norm2);
    amx_quat q = {(float)(acc->x * inv), (float)(acc->y * inv), (float)(acc->z * inv), (float)(acc->w * inv)};
    return q;
}

#endif /* AMX_KERNEL_DQUAT_H */
