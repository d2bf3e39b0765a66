/* Applying a delta of an additive animation with a weight (additive.h): the
 * one definition of the formulas, shared by the mixer's additive slots
 * (mixer_eval.c) and amx_pose_add (pose_additive.c), so both paths give
 * bit-identical results from the same inputs. Computed in double, rounded to
 * float once. Pure functions, no allocation. Not installed. */
#ifndef AMX_ADDITIVE_INTERNAL_H
#define AMX_ADDITIVE_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "animix/additive.h"
#include "animix/math.h"
#include "animix/value.h"
#include "kernel/kernel_dquat.h"

/* Bias of the rgba deltas: byte = d + 128. */
#define AMX__ADDITIVE_RGBA_BIAS 128

/* v + b d. */
static inline float amx__additive_float(float v, float d, double b) { return (float)((double)v + b * (double)d); }

static inline amx_vec3 amx__additive_vec3(amx_vec3 v, amx_vec3 d, double b)
{
    amx_vec3 r = {amx__additive_float(v.x, d.x, b), amx__additive_float(v.y, d.y, b),
                  amx__additive_float(v.z, d.z, b)};
    return r;
}

/* s (1 + b (ds - 1)), per axis. */
static inline float amx__additive_ratio(float s, float ds, double b)
{
    return (float)((double)s * (1.0 + b * ((double)ds - 1.0)));
}

static inline amx_vec3 amx__additive_scale(amx_vec3 s, amx_vec3 ds, double b)
{
    amx_vec3 r = {amx__additive_ratio(s.x, ds.x, b), amx__additive_ratio(s.y, ds.y, b),
                  amx__additive_ratio(s.z, ds.z, b)};
    return r;
}

/* normalise(q dq^b) with dq^b = slerp(identity, dq, b): dq in the w >= 0
 * hemisphere, half angle h = atan2(|xyz|, w), dq^b = (axis sin(b h), cos(b h)).
 * A zero or non-finite product gives q unchanged. */
static inline amx_quat amx__additive_quat(amx_quat q, amx_quat dq, double b)
{
    double x = (double)dq.x, y = (double)dq.y, z = (double)dq.z, w = (double)dq.w;
    if (w < 0.0)
        x = -x, y = -y, z = -z, w = -w;
    double s = sqrt(x * x + y * y + z * z);
    double px = 0.0, py = 0.0, pz = 0.0, pw = 1.0;
    if (s > 0.0) {
        double h = atan2(s, w) * b, k = sin(h) / s;
        px = x * k, py = y * k, pz = z * k, pw = cos(h);
    }
    amx__dquat r = amx__dquat_mul(amx__dquat_of(q), amx__dquat_make(px, py, pz, pw));
    double n2 = amx__dquat_dot(r, r);
    if (!(n2 > 0.0) || !isfinite(n2))
        return q;
    return amx__dquat_to_quat(amx__dquat_scale(r, 1.0 / sqrt(n2)));
}

/* floor(v + b d + 0.5) clamped to the int32 range. */
static inline int32_t amx__additive_int(int32_t v, int32_t d, double b)
{
    double r = floor((double)v + b * (double)d + 0.5);
    if (!(r > (double)INT32_MIN))
        return INT32_MIN;
    return r >= (double)INT32_MAX ? INT32_MAX : (int32_t)r;
}

/* clamp(floor(c + b (byte - 128) + 0.5), 0, 255). */
static inline uint8_t amx__additive_channel(uint8_t c, uint8_t byte, double b)
{
    double r = floor((double)c + b * (double)((int)byte - AMX__ADDITIVE_RGBA_BIAS) + 0.5);
    if (!(r > 0.0))
        return 0;
    return r >= 255.0 ? (uint8_t)255 : (uint8_t)r;
}

static inline amx_rgba amx__additive_rgba(amx_rgba c, amx_rgba d, double b)
{
    amx_rgba r = {amx__additive_channel(c.r, d.r, b), amx__additive_channel(c.g, d.g, b),
                  amx__additive_channel(c.b, d.b, b), amx__additive_channel(c.a, d.a, b)};
    return r;
}

/* Applies delta d (same type as v) to v with weight b by op (ADD or MULTIPLY,
 * resolved); bool and string values are left as they are. */
static inline void amx__additive_apply(amx_value *v, const amx_value *d, amx_delta_op op, double b)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: v->as.f = amx__additive_float(v->as.f, d->as.f, b); break;
    case AMX_TYPE_VEC3:
        v->as.v3 = op == AMX_DELTA_OP_MULTIPLY ? amx__additive_scale(v->as.v3, d->as.v3, b)
                                               : amx__additive_vec3(v->as.v3, d->as.v3, b);
        break;
    case AMX_TYPE_QUAT: v->as.q = amx__additive_quat(v->as.q, d->as.q, b); break;
    case AMX_TYPE_INT: v->as.i = amx__additive_int(v->as.i, d->as.i, b); break;
    case AMX_TYPE_RGBA: v->as.c = amx__additive_rgba(v->as.c, d->as.c, b); break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
}

#endif /* AMX_ADDITIVE_INTERNAL_H */
