/* Internal helpers of the IK jobs: reading a bone's rotation frame and joint,
 * writing a weighted result, and small vector geometry. Not installed. */
#ifndef AMX_IK_INTERNAL_H
#define AMX_IK_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/ik.h"
#include "ik/ik_math.h"

/* Squared lengths below this count as zero. */
#define AMX__IK_TINY2 1e-24f

/* A bone as an IK job sees it (ik.h): its transform, animated local rotation
 * R (normalised), the rotation P of the frame R acts in, and its joint J. */
typedef struct amx__ik_bone {
    amx_transform *transform;
    amx_quat local;
    amx_quat frame;
    amx_vec3 joint;
} amx__ik_bone;

/* Rotation of a model matrix's orthonormalised 3x3 part (Gram-Schmidt on the
 * X and Y columns, Z = X x Y); amx_quat_from_mat34 when they are degenerate. */
amx_quat amx__ik_frame_of(const amx_mat34 *m);
/* Reads bone `bone` of inst (valid index) from its values and model matrices. */
void amx__ik_bone_read(amx_skeleton_instance *inst, uint32_t bone, amx__ik_bone *out);
/* Joint of bone `bone`: M * pivot. */
amx_vec3 amx__ik_joint(amx_skeleton_instance *inst, uint32_t bone);
/* Writes slerp(R, solved, weight) as the bone's rotquat; weight 0 writes nothing. */
void amx__ik_write(const amx__ik_bone *b, amx_quat solved, float weight);

/* Shortest rotation taking the direction of `from` onto that of `to`;
 * identity when either is (nearly) zero; a half turn about a perpendicular
 * axis when they are opposite. */
amx_quat amx__ik_rotation_between(amx_vec3 from, amx_vec3 to);
/* Signed angle about the unit axis u from p to q, both projected on the plane
 * perpendicular to u; false (angle 0) when a projection is (nearly) zero. */
bool amx__ik_angle_about(amx_vec3 p, amx_vec3 q, amx_vec3 u, float *angle);
/* A unit vector perpendicular to the non-zero v. */
amx_vec3 amx__ik_perpendicular(amx_vec3 v);

/* R_solved = P^-1 D P R for a model-space correction D about the joint. */
static inline amx_quat amx__ik_corrected(const amx__ik_bone *b, amx_quat d)
{
    return ik_qnormalize(ik_qmul(ik_in_frame(b->frame, d), b->local));
}

/* Angle wrapped to (-pi, pi], for |a| < 3 pi. */
static inline float amx__ik_wrap_angle(float a)
{
    if (a > AMX_PI)
        return a - 2.0f * AMX_PI;
    return a <= -AMX_PI ? a + 2.0f * AMX_PI : a;
}

/* p rotated by q about the centre c. */
static inline amx_vec3 amx__ik_rotate_about(amx_quat q, amx_vec3 c, amx_vec3 p)
{
    return ik_add(c, ik_rotate(q, ik_sub(p, c)));
}

static inline bool amx__ik_finite3(amx_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static inline bool amx__ik_is_zero3(amx_vec3 v) { return ik_dot(v, v) <= AMX__IK_TINY2; }

/* Checks shared by the validators: AMX_ERR_INDEX_RANGE for a bad index. */
amx_result amx__ik_check_index(const amx_skeleton_instance *inst, uint32_t bone);
/* AMX_ERR_PARENT_ORDER unless `bone` is strictly below `ancestor`. */
amx_result amx__ik_check_below(const amx_skeleton_instance *inst, uint32_t bone, uint32_t ancestor);
/* AMX_ERR_UNSUPPORTED for a bone in Euler rotation mode. */
amx_result amx__ik_check_quat_mode(amx_skeleton_instance *inst, uint32_t bone);
/* AMX_ERR_NON_FINITE for NaN/inf, AMX_ERR_INVALID_WEIGHT outside [0, 1]. */
amx_result amx__ik_check_weight(float weight);

#endif /* AMX_IK_INTERNAL_H */
