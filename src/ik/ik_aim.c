/* Aim / look-at IK for one bone (geometry in animix/ik.h): turn the offset
 * ray onto the target, then turn the up axis toward the pole about the
 * joint-to-target axis; the pole angle as a half-angle pair (no atan2 or
 * sin / cos unless there is a twist). One solver core, aim_solve, for the
 * instance and the pose form. */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- validation ---- */

/* The numbers, given the NaN-if-not-finite sum of the job's numbers and of
 * the pose data it reads (0 in the instance form). */
static amx_result check_numbers(float nan, amx_vec3 forward, float weight)
{
    if (nan != 0.0f)
        return AMX_ERR_NON_FINITE;
    if (amx__ik_is_zero3(forward))
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(weight);
}

amx_result amx_ik_aim_validate(const amx_ik_aim_job *job)
{
    if (!job || !job->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = amx__ik_check_index(job->instance->skeleton, job->bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(job->instance, job->bone);
    return r == AMX_OK ? check_numbers(AMX__IK_FIELDS_NAN(job, amx_ik_aim_job, target, weight), job->forward,
                                       job->weight)
                       : r;
}

amx_result amx_ik_aim_pose_validate(const amx_ik_aim_pose_job *job)
{
    if (!job)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = amx__ik_check_pose_form(job->skeleton, job->pose, job->model, job->flags);
    if (r == AMX_OK)
        r = amx__ik_check_index(job->skeleton, job->bone);
    if (r != AMX_OK)
        return r;
    float nan = AMX__IK_FIELDS_NAN(job, amx_ik_aim_pose_job, target, weight) +
                amx__ik_nan_if_not_finite_quat(job->pose->rotations[job->bone]) +
                amx__ik_nan_if_not_finite_frame(job->skeleton, job->model, job->bone);
    return check_numbers(nan, job->forward, job->weight);
}

/* ---- solver ---- */

/* What a solve reads besides the rig: the fields shared by both jobs. */
typedef struct params {
    uint32_t bone;
    amx_vec3 target, forward, up, pole, offset;
    float twist;
} params;

#define JOB_PARAMS(job)                                                                                          \
    {(job)->bone, (job)->target, (job)->forward, (job)->up, (job)->pole, (job)->offset, (job)->twist}

/* The solver core of both forms: the bone's animated and solved rotations
 * into *out; false (nothing to write, not reached) for a target at the
 * joint. In a sequence of solves on one bone each starts from the rotation
 * the previous one wrote, so the time of a solve is the latency of the chain
 * of operations from R to the result; the long operations (square roots,
 * divisions) are arranged to stay off that chain: R is used as stored
 * (R v R* / |R|^2), the unit vectors the solve needs (forward, up, pole, the
 * joint-to-target axis) are scaled by inverse lengths computed from the
 * inputs, D1 stays unnormalised (its inverse squared length rescales the up
 * axis it turns), and the result is normalised by the product of the inverse
 * lengths of its factors (R, D1, the pole angle's half-angle pair), each
 * computed beside the chain. */
static bool aim_solve(const amx__ik_rig *rig, const params *job, amx__ik_solved *out, bool *reached)
{
    uint32_t bone = job->bone;
    amx__ik_raw_bone b;
    amx__ik_raw_bone_read(rig, bone, &b);
    amx_vec3 t = ik_sub(job->target, b.joint);
    float t2 = ik_dot(t, t);
    *reached = false;
    if (t2 <= AMX__IK_TINY2)
        return false;
    float t_length = sqrtf(t2);
    amx_vec3 u = ik_scale(t, 1.0f / t_length);
    /* Q v = P (R v), Q = P R the bone's model-space rotation; |Q v| = |v| */
    amx_vec3 forward = ik_scale(job->forward, amx__ik_inv_length(job->forward) * b.inv_norm2);
    amx_vec3 f = amx__ik_basis_apply(&b.frame, ik_rotate_scaled(b.rotation, forward));

    /* D1: p = o_p + sqrt(max(|t|^2 - r^2, 0)) f onto t; |p|^2 = max(|t|^2, r^2) */
    amx_vec3 o = ik_transform_vector(&rig->model[bone], job->offset);
    amx_vec3 o_p = ik_sub(o, ik_scale(f, ik_dot(o, f)));
    float r2 = ik_dot(o_p, o_p), p2 = ik_maxf(t2, r2);
    *reached = t2 >= r2;
    amx_vec3 p = ik_add(o_p, ik_scale(f, sqrtf(ik_maxf(t2 - r2, 0.0f))));
    float n2;
    amx_quat aim = amx__ik_arc(p, t, p2, t2, sqrtf(p2) * t_length, &n2);

    float hc = 1.0f, hs = 0.0f; /* half the up angle, unnormalised */
    if (!amx__ik_is_zero3(job->up) && !amx__ik_is_zero3(job->pole)) {
        amx_vec3 up = ik_scale(job->up, amx__ik_inv_length(job->up) * b.inv_norm2);
        amx_vec3 pole = ik_scale(job->pole, amx__ik_inv_length(job->pole));
        amx_vec3 up_m = amx__ik_basis_apply(&b.frame, ik_rotate_scaled(b.rotation, up));
        (void)amx__ik_half_pair_about(ik_scale(ik_rotate_scaled(aim, up_m), 1.0f / n2), pole, u, &hc, &hs);
    }
    amx__ik_half_angle_add(job->twist, &hc, &hs);
    float scale = b.inv_norm * (1.0f / sqrtf(n2 * (hc * hc + hs * hs)));
    amx_quat turn = ik_qmul(amx__ik_half_angle_quat(u, hc, hs), aim);
    out->local = ik_qscale(b.rotation, b.inv_norm);
    out->solved = ik_qscale(amx__ik_basis_corrected_raw(&b.frame, b.rotation, turn), scale);
    return true;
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
    amx__ik_rig rig = amx__ik_instance_rig(inst);
    params p = JOB_PARAMS(job);
    amx__ik_solved out;
    bool reached;
    if (aim_solve(&rig, &p, &out, &reached))
        amx__ik_write(&inst->bones[job->bone], &out, job->weight);
    job->reached = reached;
    return AMX_OK;
}

amx_result amx_ik_aim_pose_run(amx_ik_aim_pose_job *job)
{
    amx_result r = amx_ik_aim_pose_validate(job);
    if (r != AMX_OK)
        return r;
    amx__ik_rig rig = amx__ik_pose_rig(job->skeleton, job->pose, job->model);
    params p = JOB_PARAMS(job);
    amx__ik_solved out;
    bool reached;
    if (aim_solve(&rig, &p, &out, &reached) && job->weight > 0.0f) {
        amx__ik_pose_write(job->pose, job->bone, &out, job->weight);
        if (!(job->flags & AMX_IK_POSE_KEEP_MODEL))
            amx__ik_pose_update_model(job->skeleton, job->pose, job->bone, job->model);
    }
    job->reached = reached;
    return AMX_OK;
}
