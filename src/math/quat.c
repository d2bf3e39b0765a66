/* Quaternion algebra, angle-axis conversion, rotation of vectors, log and exp.
 * Normalisations are computed in double. */
#include <math.h>

#include "animix/math.h"
#include "kernel/kernel_dquat.h"
#include "kernel/kernel_quat.h"

amx_quat amx_quat_identity(void) { return amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f); }

amx_quat amx_quat_make(float x, float y, float z, float w)
{
    amx_quat q = {x, y, z, w};
    return q;
}

/* Hamilton product: (aw bv + bw av + av x bv, aw bw - av . bv). */
amx_quat amx_quat_mul(amx_quat a, amx_quat b) { return amx__kernel_quat_mul(a, b); }

amx_quat amx_quat_conjugate(amx_quat q) { return amx_quat_make(-q.x, -q.y, -q.z, q.w); }

static double quat_norm2_d(amx_quat q)
{
    amx__dquat d = amx__dquat_of(q);
    return amx__dquat_dot(d, d);
}

static bool usable_norm2(double n2) { return n2 > 0.0 && isfinite(n2); }

amx_quat amx_quat_inverse(amx_quat q)
{
    double n2 = quat_norm2_d(q);
    if (!usable_norm2(n2))
        return amx_quat_identity();
    return amx_quat_make((float)(-(double)q.x / n2), (float)(-(double)q.y / n2),
                         (float)(-(double)q.z / n2), (float)((double)q.w / n2));
}

float amx_quat_dot(amx_quat a, amx_quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

float amx_quat_length(amx_quat q) { return (float)sqrt(quat_norm2_d(q)); }

amx_quat amx_quat_normalize(amx_quat q) { return amx__dquat_to_quat(amx__dquat_unit(q)); }

amx_quat amx_quat_align(amx_quat q, amx_quat ref)
{
    if (amx_quat_dot(q, ref) < 0.0f)
        return amx_quat_make(-q.x, -q.y, -q.z, -q.w);
    return q;
}

/* (axis sin(angle/2), cos(angle/2)) with a unit axis. */
amx_quat amx_quat_from_angle_axis(amx_vec3 axis, float angle)
{
    double ax = (double)axis.x, ay = (double)axis.y, az = (double)axis.z;
    double len = sqrt(ax * ax + ay * ay + az * az);
    if (!(len > 0.0) || !isfinite(len))
        return amx_quat_identity();
    double half = 0.5 * (double)angle;
    double s = sin(half) / len;
    return amx_quat_normalize(amx_quat_make((float)(ax * s), (float)(ay * s), (float)(az * s),
                                            (float)cos(half)));
}

/* angle = 2 atan2(|v|, |w|) in [0, pi]; the axis takes the sign of w so that
 * q and -q give the same answer. */
void amx_quat_to_angle_axis(amx_quat q, amx_vec3 *axis, float *angle)
{
    amx_quat n = amx_quat_normalize(q);
    double x = (double)n.x, y = (double)n.y, z = (double)n.z, w = (double)n.w;
    double s = sqrt(x * x + y * y + z * z);
    amx_vec3 out_axis = amx_vec3_make(1.0f, 0.0f, 0.0f);
    float out_angle = 0.0f;
    if (s > 0.0) {
        double sign = w < 0.0 ? -1.0 : 1.0;
        out_axis = amx_vec3_make((float)(sign * x / s), (float)(sign * y / s), (float)(sign * z / s));
        out_angle = (float)(2.0 * atan2(s, fabs(w)));
    }
    if (axis)
        *axis = out_axis;
    if (angle)
        *angle = out_angle;
}

/* With q = (u, w) unit: v' = v + 2w (u x v) + 2 u x (u x v). */
amx_vec3 amx_quat_rotate(amx_quat q, amx_vec3 v) { return amx__kernel_quat_rotate(amx_quat_normalize(q), v); }

#define AMX_LOG_EXP_EPS 1e-6

/* log(u sin(h) + cos(h)) = (u h, 0), h = atan2(|v|, w) (= acos(w) for a unit q,
 * but accurate near w = +-1 where acos loses half the digits). */
amx_quat amx_quat_log(amx_quat q)
{
    amx_quat n = amx_quat_normalize(q);
    double x = (double)n.x, y = (double)n.y, z = (double)n.z, w = (double)n.w;
    double s = sqrt(x * x + y * y + z * z);
    if (s < AMX_LOG_EXP_EPS)
        return amx_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    double k = atan2(s, w) / s;
    return amx_quat_make((float)(x * k), (float)(y * k), (float)(z * k), 0.0f);
}

/* exp((v, 0)) = (v/|v| sin|v|, cos|v|); the w of the input is ignored. */
amx_quat amx_quat_exp(amx_quat q)
{
    double x = (double)q.x, y = (double)q.y, z = (double)q.z;
    double len = sqrt(x * x + y * y + z * z);
    if (len < AMX_LOG_EXP_EPS || !isfinite(len))
        return amx_quat_identity();
    double k = sin(len) / len;
    return amx_quat_normalize(amx_quat_make((float)(x * k), (float)(y * k), (float)(z * k),
                                            (float)cos(len)));
}
