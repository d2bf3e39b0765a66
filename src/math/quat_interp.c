/* Quaternion interpolation: slerp (shortest arc), nlerp, slerp_direct (arc as
 * given, extrapolating) and squad. Computed in double on normalised inputs and
 * normalised again at the end, so every result is a unit quaternion. */
#include <math.h>

#include "animix/math.h"
#include "kernel/kernel_dquat.h"

/* Rounds a unit double quaternion to float and renormalises, so the float
 * result is unit to float precision. */
static amx_quat dquat_to_unit_float(amx__dquat q)
{
    return amx_quat_normalize(amx__dquat_to_quat(q));
}

/* A unit quaternion orthogonal to q in 4D: (-y, x, -w, z). */
static amx__dquat dquat_perpendicular(amx__dquat q)
{
    amx__dquat p = {-q.y, q.x, -q.w, q.z};
    return p;
}

/* Great-circle interpolation between unit a and b, any t:
 *   e = normalize(b - (a.b) a),  theta = atan2(|b - (a.b) a|, a.b)  in [0, pi]
 *   r(t) = cos(t theta) a + sin(t theta) e
 * r(1) = b, constant angular speed, and no division by sin(theta). e is
 * orthogonalised twice so that rounding cannot leave it parallel to a. When b is
 * within 1e-12 of the line of a: b ~ a gives a, b ~ -a follows the circle
 * through dquat_perpendicular(a). */
static amx_quat great_circle(amx__dquat a, amx__dquat b, double t)
{
    double d = amx__dquat_dot(a, b);
    amx__dquat e = amx__dquat_combine(b, 1.0, a, -d);
    e = amx__dquat_combine(e, 1.0, a, -amx__dquat_dot(a, e));
    double s = sqrt(amx__dquat_dot(e, e));
    double theta;
    if (s > 1e-12) {
        e = amx__dquat_scale(e, 1.0 / s);
        theta = atan2(s, d);
    } else if (d > 0.0) {
        return dquat_to_unit_float(a);
    } else {
        e = dquat_perpendicular(a);
        theta = 3.14159265358979323846;
    }
    double angle = t * theta;
    return dquat_to_unit_float(amx__dquat_combine(a, cos(angle), e, sin(angle)));
}

/* b in a's hemisphere. */
static amx__dquat dquat_align(amx__dquat b, amx__dquat a)
{
    return amx__dquat_dot(a, b) < 0.0 ? amx__dquat_scale(b, -1.0) : b;
}

amx_quat amx_quat_slerp(amx_quat a, amx_quat b, float t)
{
    amx__dquat ua = amx__dquat_unit(a);
    amx__dquat ub = dquat_align(amx__dquat_unit(b), ua);
    return great_circle(ua, ub, (double)t);
}

amx_quat amx_quat_slerp_direct(amx_quat a, amx_quat b, float t)
{
    return great_circle(amx__dquat_unit(a), amx__dquat_unit(b), (double)t);
}

/* normalize(a + (b' - a) t), b' = b aligned to a. */
amx_quat amx_quat_nlerp(amx_quat a, amx_quat b, float t)
{
    amx__dquat ua = amx__dquat_unit(a);
    amx__dquat ub = dquat_align(amx__dquat_unit(b), ua);
    double td = (double)t;
    amx__dquat r = amx__dquat_combine(ua, 1.0 - td, ub, td);
    double n2 = amx__dquat_dot(r, r);
    if (!(n2 > 1e-24))
        return amx_quat_identity();
    return dquat_to_unit_float(amx__dquat_scale(r, 1.0 / sqrt(n2)));
}

amx_quat amx_quat_squad(amx_quat q0, amx_quat a0, amx_quat a1, amx_quat q1, float t)
{
    amx_quat outer = amx_quat_slerp_direct(q0, q1, t);
    amx_quat inner = amx_quat_slerp_direct(a0, a1, t);
    return amx_quat_slerp_direct(outer, inner, 2.0f * t * (1.0f - t));
}
