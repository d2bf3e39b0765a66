/* The pose comparison shared by test_playlist_pose.c and
 * test_playlist_pose_data.c: a mixer + skeleton instance's bone values against
 * a pose character's blended pose, within the bounds of pose.h (2e-6 rad for
 * rotations, 1e-6 relative for translations and scales). */
#ifndef AMX_TEST_PLAYLIST_POSE_COMMON_H
#define AMX_TEST_PLAYLIST_POSE_COMMON_H

#include <math.h>

#include "animix/animix.h"

/* Angle between two unit quaternions (double, robust near 0). */
static inline double quat_angle(amx_quat a, amx_quat b)
{
    double dot = (double)a.x * (double)b.x + (double)a.y * (double)b.y + (double)a.z * (double)b.z +
                 (double)a.w * (double)b.w;
    double s = dot < 0.0 ? -1.0 : 1.0, d2 = 0.0, p2 = 0.0;
    const float qa[4] = {a.x, a.y, a.z, a.w}, qb[4] = {b.x, b.y, b.z, b.w};
    for (int i = 0; i < 4; i++) {
        double d = (double)qa[i] - s * (double)qb[i], p = (double)qa[i] + s * (double)qb[i];
        d2 += d * d;
        p2 += p * p;
    }
    return 4.0 * atan2(sqrt(d2), sqrt(p2));
}

static inline double vec_diff(amx_vec3 a, amx_vec3 b)
{
    double dx = fabs((double)a.x - (double)b.x), dy = fabs((double)a.y - (double)b.y),
           dz = fabs((double)a.z - (double)b.z);
    return fmax(dx, fmax(dy, dz));
}

static inline double vec_mag(amx_vec3 a) { return fmax(fabs((double)a.x), fmax(fabs((double)a.y), fabs((double)a.z))); }

typedef struct pose_diff {
    double rad, rel; /* worst rotation angle; worst |d| / max(1, |v|) of translations and scales */
} pose_diff;

/* The mixer's bone values (amx_transform values) against the character's blended pose. */
static inline void compare_pose(amx_skeleton_instance *inst, const amx_pose *pose, pose_diff *worst)
{
    for (uint32_t b = 0; b < pose->bone_count; b++) {
        const amx_transform *t = amx_skeleton_instance_bone(inst, b);
        amx_quat q = t->values[AMX_TRANSFORM_ROTQUAT].as.q;
        amx_vec3 p = t->values[AMX_TRANSFORM_POS].as.v3, s = t->values[AMX_TRANSFORM_SCALE].as.v3;
        double rad = quat_angle(q, pose->rotations[b]);
        double rp = vec_diff(p, pose->translations[b]) / fmax(1.0, vec_mag(p));
        double rs = vec_diff(s, pose->scales[b]) / fmax(1.0, vec_mag(s));
        worst->rad = fmax(worst->rad, rad);
        worst->rel = fmax(worst->rel, fmax(rp, rs));
    }
}

#endif /* AMX_TEST_PLAYLIST_POSE_COMMON_H */
