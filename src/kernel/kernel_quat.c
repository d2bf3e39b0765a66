/* The out-of-line part of the kernels' fast slerp (kernel_quat.h). */
#include "kernel/kernel_quat.h"

amx_quat amx__kernel_slerp_long(const float *pa, const float *pb, float t)
{
    amx_quat a = {pa[0], pa[1], pa[2], pa[3]}, b = {pb[0], pb[1], pb[2], pb[3]};
    float d = amx__kernel_quat_dot(a, b);
    if (d < 0.0f) {
        b.x = -b.x, b.y = -b.y, b.z = -b.z, b.w = -b.w;
        d = -d;
    }
    for (int halvings = 0; !(d >= AMX__KERNEL_NLERP_DOT) && halvings < 8; halvings++) {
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
    return amx__kernel_nlerp(a, b, t, amx__kernel_nlerp_shape(t));
}
