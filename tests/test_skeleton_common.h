/* Shared by the skeleton tests: a hand-built humanoid and independent matrix
 * maths in double (row r, column c), used to compute expected values by hand. */
#ifndef AMX_TEST_SKELETON_COMMON_H
#define AMX_TEST_SKELETON_COMMON_H

#include <math.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

/* Hips -> Spine -> Chest -> {Neck -> Head, LeftArm -> LeftHand, RightArm -> RightHand},
 * Hips -> {LeftUpLeg -> LeftLeg, RightUpLeg -> RightLeg}. */
enum {
    HIPS, SPINE, CHEST, NECK, HEAD, LARM, LHAND, RARM, RHAND, LUPLEG, LLEG, RUPLEG, RLEG, HUMANOID_BONES
};

static const char *const humanoid_names[HUMANOID_BONES] = {
    "Hips", "Spine", "Chest", "Neck", "Head", "LeftArm", "LeftHand", "RightArm", "RightHand",
    "LeftUpLeg", "LeftLeg", "RightUpLeg", "RightLeg",
};

static inline void humanoid(amx_bone_desc b[HUMANOID_BONES])
{
    static const int32_t parents[HUMANOID_BONES] = {-1, HIPS, SPINE, CHEST, NECK, CHEST, LARM, CHEST, RARM,
                                                    HIPS, LUPLEG, HIPS, RUPLEG};
    static const float pos[HUMANOID_BONES][3] = {
        {0, 0, 1},     {0, 0, 0.1f}, {0, 0, 0.25f}, {0, 0, 0.25f},   {0, 0, 0.1f},
        {0.2f, 0, 0.2f}, {0.3f, 0, 0}, {-0.2f, 0, 0.2f}, {-0.3f, 0, 0}, {0.1f, 0, -0.05f},
        {0, 0, -0.45f}, {-0.1f, 0, -0.05f}, {0, 0, -0.45f},
    };
    memset(b, 0, sizeof(amx_bone_desc) * HUMANOID_BONES);
    for (int i = 0; i < HUMANOID_BONES; i++) {
        b[i].name = humanoid_names[i];
        b[i].parent = parents[i];
        b[i].pos = amx_vec3_make(pos[i][0], pos[i][1], pos[i][2]);
        /* rot and scale all zero: identity and (1, 1, 1) */
    }
}

/* ---- hand maths in double ---- */

typedef struct hmat {
    double m[3][4];
} hmat;

static inline hmat h_identity(void)
{
    hmat r;
    memset(&r, 0, sizeof r);
    r.m[0][0] = r.m[1][1] = r.m[2][2] = 1.0;
    return r;
}

/* a * b for affine matrices (implicit last row 0 0 0 1). */
static inline hmat h_mul(hmat a, hmat b)
{
    hmat r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            double s = j == 3 ? a.m[i][3] : 0.0;
            for (int k = 0; k < 3; k++)
                s += a.m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

static inline hmat h_translation(double x, double y, double z)
{
    hmat r = h_identity();
    r.m[0][3] = x, r.m[1][3] = y, r.m[2][3] = z;
    return r;
}

static inline hmat h_translation_v(amx_vec3 v) { return h_translation((double)v.x, (double)v.y, (double)v.z); }

static inline hmat h_scaling(double x, double y, double z)
{
    hmat r = h_identity();
    r.m[0][0] = x, r.m[1][1] = y, r.m[2][2] = z;
    return r;
}

/* Rotation matrix of a quaternion (normalised here). */
static inline hmat h_rotation(amx_quat q)
{
    double x = (double)q.x, y = (double)q.y, z = (double)q.z, w = (double)q.w;
    double n = sqrt(x * x + y * y + z * z + w * w);
    x /= n, y /= n, z /= n, w /= n;
    hmat r = h_identity();
    r.m[0][0] = 1 - 2 * (y * y + z * z), r.m[0][1] = 2 * (x * y - z * w), r.m[0][2] = 2 * (x * z + y * w);
    r.m[1][0] = 2 * (x * y + z * w), r.m[1][1] = 1 - 2 * (x * x + z * z), r.m[1][2] = 2 * (y * z - x * w);
    r.m[2][0] = 2 * (x * z - y * w), r.m[2][1] = 2 * (y * z + x * w), r.m[2][2] = 1 - 2 * (x * x + y * y);
    return r;
}

/* L = T(pos) T(pivot) R S T(-pivot) */
static inline hmat h_local(amx_vec3 pos, amx_quat rot, amx_vec3 scale, amx_vec3 pivot)
{
    hmat m = h_mul(h_translation_v(pos), h_translation_v(pivot));
    m = h_mul(m, h_rotation(rot));
    m = h_mul(m, h_scaling((double)scale.x, (double)scale.y, (double)scale.z));
    return h_mul(m, h_translation(-(double)pivot.x, -(double)pivot.y, -(double)pivot.z));
}

/* Inverse of an affine matrix by cofactors. */
static inline hmat h_inverse(hmat a)
{
    double c[3][3];
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++) {
            int r1 = (r + 1) % 3, r2 = (r + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            c[r][k] = a.m[r1][k1] * a.m[r2][k2] - a.m[r1][k2] * a.m[r2][k1];
        }
    double det = a.m[0][0] * c[0][0] + a.m[0][1] * c[0][1] + a.m[0][2] * c[0][2];
    hmat inv;
    for (int r = 0; r < 3; r++) {
        double t = 0.0;
        for (int k = 0; k < 3; k++) {
            inv.m[r][k] = c[k][r] / det;
            t -= inv.m[r][k] * a.m[k][3];
        }
        inv.m[r][3] = t;
    }
    return inv;
}

static inline hmat h_from(const amx_mat34 *a)
{
    hmat r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            r.m[i][j] = (double)a->m[3 * j + i];
    return r;
}

static inline double h_max_diff(const amx_mat34 *a, hmat b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            double e = fabs((double)a->m[3 * j + i] - b.m[i][j]);
            if (!(e <= d))
                d = e; /* NaN propagates */
        }
    return d;
}

#define CHECK_MAT(a, h, eps)                                                                             \
    do {                                                                                                 \
        double d_ = h_max_diff((a), (h));                                                                \
        CHECK_MSG(d_ <= (eps), "%s ~= %s: max difference %g (eps %g)", #a, #h, d_, (double)(eps));        \
    } while (0)

/* Rotation of deg degrees about (ax, ay, az) (unit axis), computed in double. */
static inline amx_quat axis_angle(double ax, double ay, double az, double deg)
{
    double half = deg * 3.14159265358979323846 / 360.0, s = sin(half);
    return amx_quat_make((float)(ax * s), (float)(ay * s), (float)(az * s), (float)cos(half));
}

static inline bool mat_equal(const amx_mat34 *a, const amx_mat34 *b) { return memcmp(a, b, sizeof *a) == 0; }

#endif /* AMX_TEST_SKELETON_COMMON_H */
