/* Aim / look-at IK for one bone (geometry in animix/ik.h): turn the offset
 * ray onto the target, then turn the up axis toward the pole about the
 * joint-to-target axis. */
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
    if (!amx__ik_finite3(job->target) || !amx__ik_finite3(job->forward) || !amx__ik_finite3(job->up) ||
        !amx__ik_finite3(job->pole) || !amx__ik_finite3(job->offset) || !isfinite(job->twist) ||
        !isfinite(job->weight))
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
    amx_vec3 p = ik_add(o_p, ik_scale(f, sqrtf(fmaxf(t2 - r2, 0.0f))));
    return amx__ik_rotation_between(p, t);
}

amx_result amx_ik_aim_run(amx_ik_aim_job *job)
{
    amx_result r = amx_ik_aim_validate(job);
    if (r != AMX_OK)
        return r;
    amx_skeleton_instance *inst = job->instance;
    if (!amx_skeleton_instance_bone_computed(inst, job->bone)) {
        job->reached = false;
        return AMX_OK;
    }
    amx__ik_bone b;
    amx__ik_bone_read(inst, job->bone, &b);
    amx_vec3 t = ik_sub(job->target, b.joint);
    if (amx__ik_is_zero3(t)) {
        job->reached = false;
        return AMX_OK;
    }
    const amx_mat34 *model = &amx_skeleton_instance_model_matrices(inst)[job->bone];
    amx_quat q = ik_qmul(b.frame, b.local);
    amx_vec3 f = ik_normalize(ik_rotate(q, job->forward));
    bool reached;
    amx_quat aim = ray_onto_target(f, ik_transform_vector(model, job->offset), t, &reached);

    amx_vec3 u = ik_normalize(t);
    float angle = 0.0f;
    if (!amx__ik_is_zero3(job->up) && !amx__ik_is_zero3(job->pole)) {
        amx_vec3 up = ik_rotate(ik_qmul(aim, q), job->up);
        (void)amx__ik_angle_about(up, job->pole, u, &angle);
    }
    amx_quat turn = ik_qmul(ik_axis_angle(u, angle + job->twist), aim);
    amx__ik_write(&b, amx__ik_corrected(&b, ik_qnormalize(turn)), job->weight);
    job->reached = reached;
    return AMX_OK;
}
