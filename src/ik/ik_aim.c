/* Aim / look-at IK for one bone (geometry in animix/ik.h): turn the offset
 * ray onto the target, then turn the up axis toward the pole about the
 * joint-to-target axis; the pole angle as a half-angle pair (no atan2 or
 * sin / cos unless there is a twist). */
#include <math.h>

#include "ik/ik_internal.h"

amx_result amx_ik_aim_validate(const amx_ik_aim_job *job)
{
    if (!job || !job->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = amx__ik_check_index(job->instance, job->bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(job->instance, job->bone);
    if (r != AMX_OK)
        return r;
    float nan = amx__ik_nan_if_not_finite3(job->target) + amx__ik_nan_if_not_finite3(job->forward) +
                amx__ik_nan_if_not_finite3(job->up) + amx__ik_nan_if_not_finite3(job->pole) +
                amx__ik_nan_if_not_finite3(job->offset) + amx__ik_nan_if_not_finite(job->twist) +
                amx__ik_nan_if_not_finite(job->weight);
    if (nan != 0.0f)
        return AMX_ERR_NON_FINITE;
    if (amx__ik_is_zero3(job->forward))
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(job->weight);
}

/* D1: p = o_p + sqrt(max(|t|^2 - r^2, 0)) f onto t. *reached when |t| >= r. */
static amx_quat ray_onto_target(amx_vec3 f, amx_vec3 o, amx_vec3 t, bool *reached)
{
    amx_vec3 o_p = ik_sub(o, ik_scale(f, ik_dot(o, f)));
    float t2 = ik_dot(t, t), r2 = ik_dot(o_p, o_p);
    *reached = t2 >= r2;
    amx_vec3 p = ik_add(o_p, ik_scale(f, sqrtf(ik_maxf(t2 - r2, 0.0f))));
    return amx__ik_rotation_between(p, t);
}

amx_result amx_ik_aim_run(amx_ik_aim_job *job)
{
    amx_result r = amx_ik_aim_validate(job);
    if (r != AMX_OK)
        return r;
    amx_skeleton_instance *inst = job->instance;
    if (!amx__ik_computed(inst, job->bone)) {
        job->reached = false;
        return AMX_OK;
    }
    amx__ik_basis_bone b;
    amx__ik_basis_bone_read(inst, job->bone, &b);
    amx_vec3 t = ik_sub(job->target, b.joint);
    if (amx__ik_is_zero3(t)) {
        job->reached = false;
        return AMX_OK;
    }
    /* Q v = P (R v), Q = P R the bone's model-space rotation */
    amx_vec3 f = ik_normalize(amx__ik_basis_apply(&b.frame, ik_rotate(b.local, job->forward)));
    bool reached;
    amx_quat aim = ray_onto_target(f, ik_transform_vector(&inst->model[job->bone], job->offset), t, &reached);

    amx_vec3 u = ik_normalize(t);
    float hc = 1.0f, hs = 0.0f; /* (cos, sin) of half the up angle */
    if (!amx__ik_is_zero3(job->up) && !amx__ik_is_zero3(job->pole)) {
        amx_vec3 up = ik_rotate(aim, amx__ik_basis_apply(&b.frame, ik_rotate(b.local, job->up)));
        (void)amx__ik_half_angle_about(up, job->pole, u, &hc, &hs);
    }
    amx__ik_half_angle_add(job->twist, &hc, &hs);
    amx_quat turn = ik_qmul(amx__ik_half_angle_quat(u, hc, hs), aim);
    amx__ik_write(b.transform, b.local, amx__ik_basis_corrected(&b, turn), job->weight);
    job->reached = reached;
    return AMX_OK;
}
