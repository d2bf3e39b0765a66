/* Float vector and quaternion helpers for the IK solvers, inlined: the
 * public math.h functions are robust to any input (double intermediates,
 * normalisation everywhere) and cost a call each; the solvers use these on
 * unit quaternions and finite vectors instead. Not installed. */
#ifndef AMX_IK_MATH_H
#define AMX_IK_MATH_H

#include <math.h>

#include "animix/math.h"
#include "kernel/kernel_quat.h"

static inline amx_vec3 ik_v(float x, float y, float z)
{
    amx_vec3 r = {x, y, z};
    return r;
}
static inline amx_vec3 ik_add(amx_vec3 a, amx_vec3 b) { return ik_v(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline amx_vec3 ik_sub(amx_vec3 a, amx_vec3 b) { return ik_v(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline amx_vec3 ik_scale(amx_vec3 a, float s) { return ik_v(a.x * s, a.y * s, a.z * s); }
static inline float ik_dot(amx_vec3 a, amx_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline amx_vec3 ik_cross(amx_vec3 a, amx_vec3 b)
{
    return ik_v(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* Min, max and clamp of numbers (not NaN; no libm call as fminf / fmaxf are). */
static inline float ik_minf(float a, float b) { return a < b ? a : b; }
static inline float ik_maxf(float a, float b) { return a > b ? a : b; }
static inline float ik_clampf(float v, float lo, float hi) { return ik_minf(ik_maxf(v, lo), hi); }
static inline float ik_length(amx_vec3 a) { return sqrtf(ik_dot(a, a)); }
/* a / |a|; zero (or a denormal length) stays zero. */
static inline amx_vec3 ik_normalize(amx_vec3 a)
{
    float l2 = ik_dot(a, a);
    return l2 > 1e-30f ? ik_scale(a, 1.0f / sqrtf(l2)) : ik_v(0.0f, 0.0f, 0.0f);
}

static inline amx_quat ik_q(float x, float y, float z, float w)
{
    amx_quat r = {x, y, z, w};
    return r;
}
static inline amx_quat ik_qidentity(void) { return ik_q(0.0f, 0.0f, 0.0f, 1.0f); }
static inline amx_quat ik_qmul(amx_quat a, amx_quat b) { return amx__kernel_quat_mul(a, b); }
static inline amx_quat ik_qscale(amx_quat q, float s) { return ik_q(q.x * s, q.y * s, q.z * s, q.w * s); }
static inline amx_quat ik_qconj(amx_quat q) { return ik_q(-q.x, -q.y, -q.z, q.w); }
/* q or -q, whichever is in ref's hemisphere (amx_quat_align's formula, inline). */
static inline amx_quat ik_qalign(amx_quat q, amx_quat ref)
{
    float d = q.x * ref.x + q.y * ref.y + q.z * ref.z + q.w * ref.w;
    return d < 0.0f ? ik_q(-q.x, -q.y, -q.z, -q.w) : q;
}
/* q / |q|; zero or non-finite gives the identity. */
static inline amx_quat ik_qnormalize(amx_quat q)
{
    float n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (!(n2 > 1e-30f) || !isfinite(n2))
        return ik_q(0.0f, 0.0f, 0.0f, 1.0f);
    float s = 1.0f / sqrtf(n2);
    return ik_q(q.x * s, q.y * s, q.z * s, q.w * s);
}
/* v rotated by the unit q: v + 2w (u x v) + 2 u x (u x v) (the kernel's). */
static inline amx_vec3 ik_rotate(amx_quat q, amx_vec3 v) { return amx__kernel_quat_rotate(q, v); }
/* q v q* for any quaternion q: |q|^2 times v rotated by q / |q|,
 * (w^2 - u.u) v + 2 (u.v) u + 2w (u x v). */
static inline amx_vec3 ik_rotate_scaled(amx_quat q, amx_vec3 v)
{
    amx_vec3 u = ik_v(q.x, q.y, q.z);
    float uu = ik_dot(u, u), uv = ik_dot(u, v);
    return ik_add(ik_add(ik_scale(v, q.w * q.w - uu), ik_scale(u, 2.0f * uv)), ik_scale(ik_cross(u, v), 2.0f * q.w));
}
/* Rotation of `angle` radians about the unit axis. */
static inline amx_quat ik_axis_angle(amx_vec3 unit_axis, float angle)
{
    float s = sinf(0.5f * angle);
    return ik_q(unit_axis.x * s, unit_axis.y * s, unit_axis.z * s, cosf(0.5f * angle));
}
/* P^-1 d P: the model-space rotation d seen in the frame of P. */
static inline amx_quat ik_in_frame(amx_quat frame, amx_quat d) { return ik_qmul(ik_qconj(frame), ik_qmul(d, frame)); }

static inline amx_vec3 ik_transform_point(const amx_mat34 *m, amx_vec3 p)
{
    const float *e = m->m;
    return ik_v(e[0] * p.x + e[3] * p.y + e[6] * p.z + e[9], e[1] * p.x + e[4] * p.y + e[7] * p.z + e[10],
                e[2] * p.x + e[5] * p.y + e[8] * p.z + e[11]);
}
#endif /* AMX_IK_MATH_H */
