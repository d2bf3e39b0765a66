/* Euler angles <-> quaternions for the 6 orders of three distinct axes.
 * Order "ABC": R = R_A(a) R_B(b) R_C(c); angles stored by axis (x, y, z). */
#include <math.h>
#include <stddef.h>

#include "animix/math.h"

/* Axis indices (0 = x, 1 = y, 2 = z) of the first, middle and last factor, and
 * the parity of the permutation: +1 for XYZ, YZX, ZXY, -1 for the others. */
typedef struct euler_axes {
    int first, middle, last;
    double parity;
} euler_axes;

static bool euler_axes_of(amx_euler_order order, euler_axes *out)
{
    static const euler_axes table[AMX_EULER_ORDER_COUNT] = {
        {0, 1, 2, 1.0},  /* XYZ */
        {0, 2, 1, -1.0}, /* XZY */
        {1, 0, 2, -1.0}, /* YXZ */
        {1, 2, 0, 1.0},  /* YZX */
        {2, 0, 1, 1.0},  /* ZXY */
        {2, 1, 0, -1.0}, /* ZYX */
    };
    if ((unsigned)order >= (unsigned)AMX_EULER_ORDER_COUNT)
        return false;
    *out = table[order];
    return true;
}

const char *amx_euler_order_name(amx_euler_order order)
{
    switch (order) {
    case AMX_EULER_ORDER_XYZ:
        return "XYZ";
    case AMX_EULER_ORDER_XZY:
        return "XZY";
    case AMX_EULER_ORDER_YXZ:
        return "YXZ";
    case AMX_EULER_ORDER_YZX:
        return "YZX";
    case AMX_EULER_ORDER_ZXY:
        return "ZXY";
    case AMX_EULER_ORDER_ZYX:
        return "ZYX";
    case AMX_EULER_ORDER_COUNT:
    default:
        return NULL;
    }
}

/* Quaternion in double: v[0..2] = x, y, z, v[3] = w. */
typedef struct euler_dquat {
    double v[4];
} euler_dquat;

/* Rotation of angle about coordinate axis: sin(angle/2) on that axis, w = cos(angle/2). */
static euler_dquat axis_rotation(int axis, double angle)
{
    euler_dquat q = {{0.0, 0.0, 0.0, cos(0.5 * angle)}};
    q.v[axis] = sin(0.5 * angle);
    return q;
}

/* Hamilton product a * b. */
static euler_dquat dquat_mul(euler_dquat a, euler_dquat b)
{
    const double *p = a.v, *q = b.v;
    euler_dquat r = {{
        p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1],
        p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0],
        p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3],
        p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2],
    }};
    return r;
}

static double vec3_component(amx_vec3 v, int axis) { return (double)(axis == 0 ? v.x : axis == 1 ? v.y : v.z); }

amx_quat amx_quat_from_euler(amx_vec3 angles, amx_euler_order order)
{
    euler_axes ax;
    if (!euler_axes_of(order, &ax))
        return amx_quat_identity();
    euler_dquat q = dquat_mul(axis_rotation(ax.first, vec3_component(angles, ax.first)),
                              dquat_mul(axis_rotation(ax.middle, vec3_component(angles, ax.middle)),
                                        axis_rotation(ax.last, vec3_component(angles, ax.last))));
    return amx_quat_normalize(amx_quat_make((float)q.v[0], (float)q.v[1], (float)q.v[2], (float)q.v[3]));
}

/* Rotation matrix r[row][col] of normalize(q), in double: with s = 2 / |q|^2,
 * r = I + s * (w [v]x + [v]x^2) written out; zero or non-finite q gives I. */
static void rotation_matrix(amx_quat q, double r[3][3])
{
    double x = (double)q.x, y = (double)q.y, z = (double)q.z, w = (double)q.w;
    double n2 = x * x + y * y + z * z + w * w;
    if (!(n2 > 0.0) || !isfinite(n2)) {
        x = y = z = 0.0;
        w = n2 = 1.0;
    }
    double s = 2.0 / n2;
    r[0][0] = 1.0 - s * (y * y + z * z);
    r[0][1] = s * (x * y - z * w);
    r[0][2] = s * (x * z + y * w);
    r[1][0] = s * (x * y + z * w);
    r[1][1] = 1.0 - s * (x * x + z * z);
    r[1][2] = s * (y * z - x * w);
    r[2][0] = s * (x * z - y * w);
    r[2][1] = s * (y * z + x * w);
    r[2][2] = 1.0 - s * (x * x + y * y);
}

/* An atan2 result in [-pi, pi] as a float in (-AMX_PI, AMX_PI]; the test is made
 * after rounding, since angles a hair above -pi round to -AMX_PI. */
static float angle_half_open(double angle)
{
    float f = (float)angle;
    return f <= -AMX_PI ? AMX_PI : f;
}

/* Below this cos(middle) the first and last axes are treated as aligned. Either
 * branch then reproduces the rotation to about this accuracy. */
#define EULER_GIMBAL_COS 1e-9

/* With axes i, j, k (first, middle, last) and parity p, R = R_i(a) R_j(b) R_k(c) has
 *   R[i][k] = p sin b,  R[i][i] = cos b cos c,  R[i][j] = -p cos b sin c,
 *   R[k][k] = cos a cos b,  R[j][k] = -p sin a cos b,
 * and at cos b = 0 (with c = 0): R[k][j] = p sin a, R[j][j] = cos a. */
amx_vec3 amx_quat_to_euler(amx_quat q, amx_euler_order order)
{
    euler_axes ax;
    if (!euler_axes_of(order, &ax))
        return amx_vec3_make(0.0f, 0.0f, 0.0f);
    const int i = ax.first, j = ax.middle, k = ax.last;
    const double p = ax.parity;
    double r[3][3];
    rotation_matrix(q, r);
    double cos_b = sqrt(r[i][i] * r[i][i] + r[i][j] * r[i][j]);
    double b = atan2(p * r[i][k], cos_b);
    double a, c;
    if (cos_b > EULER_GIMBAL_COS) {
        a = atan2(-p * r[j][k], r[k][k]);
        c = atan2(-p * r[i][j], r[i][i]);
    } else {
        a = atan2(p * r[k][j], r[j][j]);
        c = 0.0;
    }
    float by_axis[3];
    by_axis[i] = angle_half_open(a);
    by_axis[j] = (float)b;
    by_axis[k] = angle_half_open(c);
    return amx_vec3_make(by_axis[0], by_axis[1], by_axis[2]);
}
