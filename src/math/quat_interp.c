/* Quaternion interpolation: slerp (shortest arc), nlerp, slerp_direct (arc as
 * given, extrapolating) and squad. Computed in double on normalised inputs and
 * normalised again at the end, so every result is a unit quaternion. */
#include <math.h>

#include "animix/math.h"

typedef struct dquat {
    double x, y, z, w;
} dquat;

/* normalize(q) in double; zero or non-finite gives the identity. */
static dquat dquat_unit(amx_quat q)
{
    dquat d = {(double)q.x, (double)q.y, (double)q.z, (double)q.w};
    double n2 = d.x * d.x + d.y * d.y + d.z * d.z + d.w * d.w;
    if (!(n2 > 0.0) || !isfinite(n2)) {
        dquat identity = {0.0, 0.0, 0.0, 1.0};
        return identity;
    }
    double len = sqrt(n2);
    dquat u = {d.x / len, d.y / len, d.z / len, d.w / len};
    return u;
}

static double dquat_dot(dquat a, dquat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

/* sa * a + sb * b */
static dquat dquat_combine(dquat a, double sa, dquat b, double sb)
{
    dquat r = {sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z, sa * a.w + sb * b.w};
    return r;
}

static dquat dquat_scale(dquat q, double k)
{
    dquat r = {k * q.x, k * q.y, k * q.z, k * q.w};
    return r;
}

/* Rounds a unit double quaternion to float and renormalises, so the float
 * result is unit to float precision. */
static amx_quat dquat_to_unit_float(dquat q)
{
    return amx_quat_normalize(amx_quat_make((float)q.x, (float)q.y, (float)q.z, (float)q.w));
}

/* A unit quaternion orthogonal to q in 4D: (-y, x, -w, z). */
static dquat dquat_perpendicular(dquat q)
{
    dquat p = {-q.y, q.x, -q.w, q.z};
    return p;
}

/* Great-circle interpolation between unit a and b, any t:
 *   e = normalize(b - (a.b) a),  theta = atan2(|b - (a.b) a|, a.b)  in [0, pi]
 *   r(t) = cos(t theta) a + sin(t theta) e
 * r(1) = b, constant angular speed, and no division by sin(theta). e is
 * orthogonalised twice so that rounding cannot leave it parallel to a. When b is
 * within 1e-12 of the line of a: b ~ a gives a, b ~ -a follows the circle
 * through dquat_perpendicular(a). */
static amx_quat great_circle(dquat a, dquat b, double t)
{
    double d = dquat_dot(a, b);
    dquat e = dquat_combine(b, 1.0, a, -d);
    e = dquat_combine(e, 1.0, a, -dquat_dot(a, e));
    double s = sqrt(dquat_dot(e, e));
    double theta;
    if (s > 1e-12) {
        e = dquat_scale(e, 1.0 / s);
        theta = atan2(s, d);
    } else if (d > 0.0) {
        return dquat_to_unit_float(a);
    } else {
        e = dquat_perpendicular(a);
        theta = 3.14159265358979323846;
    }
    double angle = t * theta;
    return dquat_to_unit_float(dquat_combine(a, cos(angle), e, sin(angle)));
}

/* b in a's hemisphere. */
static dquat dquat_align(dquat b, dquat a) { return dquat_dot(a, b) < 0.0 ? dquat_scale(b, -1.0) : b; }

amx_quat amx_quat_slerp(amx_quat a, amx_quat b, float t)
{
    dquat ua = dquat_unit(a);
    dquat ub = dquat_align(dquat_unit(b), ua);
    return great_circle(ua, ub, (double)t);
}

amx_quat amx_quat_slerp_direct(amx_quat a, amx_quat b, float t)
{
    return great_circle(dquat_unit(a), dquat_unit(b), (double)t);
}

/* normalize(a + (b' - a) t), b' = b aligned to a. */
amx_quat amx_quat_nlerp(amx_quat a, amx_quat b, float t)
{
    dquat ua = dquat_unit(a);
    dquat ub = dquat_align(dquat_unit(b), ua);
    double td = (double)t;
    dquat r = dquat_combine(ua, 1.0 - td, ub, td);
    double n2 = dquat_dot(r, r);
    if (!(n2 > 1e-24))
        return amx_quat_identity();
    return dquat_to_unit_float(dquat_scale(r, 1.0 / sqrt(n2)));
}

amx_quat amx_quat_squad(amx_quat q0, amx_quat a0, amx_quat a1, amx_quat q1, float t)
{
    amx_quat outer = amx_quat_slerp_direct(q0, q1, t);
    amx_quat inner = amx_quat_slerp_direct(a0, a1, t);
    return amx_quat_slerp_direct(outer, inner, 2.0f * t * (1.0f - t));
}
