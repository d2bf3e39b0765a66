/* Aim / look-at IK for one bone (geometry in animix/ik.h): turn the offset
 * ray onto the target, then turn the up axis toward the pole about the
 * joint-to-target axis; the pole angle as a half-angle pair (no atan2 or
 * sin / cos unless there is a twist). One solver core, aim_solve, for the
 * instance and the pose form. */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- validation ---- */

/* The numbers, given whether the job's numbers and the pose data it reads
 * (none in the instance form) are finite. */
static inline amx_result check_numbers(bool finite, amx_vec3 forward, float weight)
{
    if (!finite)
        return AMX_ERR_NON_FINITE;
    if (amx__ik_is_zero3(forward))
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(weight);
}

/* The job's numbers (either job type): target, forward, up, pole, offset,
 * twist and weight. */
#define ADD_JOB_NUMBERS(f, job)                                                                                  \
    (amx__ik_finite_add_vec3((f), &(job)->target), amx__ik_finite_add_vec3((f), &(job)->forward),                \
     amx__ik_finite_add_vec3((f), &(job)->up), amx__ik_finite_add_vec3((f), &(job)->pole),                       \
     amx__ik_finite_add_vec3((f), &(job)->offset), amx__ik_finite_add_floats((f), (job)->twist, (job)->weight, 0.0f))

/* The validators, inlined into the run functions too. */
AMX__IK_CORE amx_result validate(const amx_ik_aim_job *job)
{
    if (!job || !job->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = amx__ik_check_index(job->instance->skeleton, job->bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(job->instance, job->bone);
    if (r != AMX_OK)
        return r;
    amx__ik_finite f = amx__ik_finite_start();
    ADD_JOB_NUMBERS(&f, job);
    return check_numbers(amx__ik_finite_ok(&f), job->forward, job->weight);
}

AMX__IK_CORE amx_result validate_pose(const amx_ik_aim_pose_job *job)
{
    if (!job)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = amx__ik_check_pose_form(job->skeleton, job->pose, job->model, job->flags);
    if (r == AMX_OK)
        r = amx__ik_check_index(job->skeleton, job->bone);
    if (r != AMX_OK)
        return r;
    amx__ik_finite f = amx__ik_finite_start();
    ADD_JOB_NUMBERS(&f, job);
    amx__ik_finite_add_quat(&f, &job->pose->rotations[job->bone]);
    amx__ik_finite_add_frame(&f, job->skeleton, job->model, job->bone);
    return check_numbers(amx__ik_finite_ok(&f), job->forward, job->weight);
}

amx_result amx_ik_aim_validate(const amx_ik_aim_job *job) { return validate(job); }

amx_result amx_ik_aim_pose_validate(const amx_ik_aim_pose_job *job) { return validate_pose(job); }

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
 * joint.
 *
 * The solve runs in the frame P of the bone's parent: with D' = P^-1 D P and
 * v' = P^-1 v, R_solved = P^-1 D2 D1 P R = D2' D1' R, where D1' takes
 * p' = P^-1 p onto t' and D2' turns about u' (rotations preserve the
 * geometry). Q v = P (R v), so in that frame the forward and up axes are
 * R v and P is applied only to what does not depend on R (t, the offset
 * o = M offset, the pole).
 *
 * A solve takes about the latency of its chain of dependent operations
 * (consecutive solves overlap little, and in a sequence of solves on one bone
 * each starts from the rotation R the previous one wrote); it is kept short:
 * - P^-1 is S B^T (amx__ik_frame_inverse4): t, o and the pole are multiplied
 *   by the unnormalised B^T while S's square roots are taken;
 * - |t| and the inverse lengths of forward, up and pole come from one
 *   sqrtps / divps; the axes are rotated as given, R v R*, and scaled after
 *   by 1 / (|R|^2 |v|), which is found beside the rotation;
 * - with f the forward axis, p = o_p + s f = o + k f, k = s - o.f, so
 *   r^2 = o.o - (o.f)^2, p.t = o.t + k f.t, p x t = o x t + k (f x t) and
 *   |p|^2 = max(|t|^2, r^2): D1 = (p x t, |p||t| + p.t), unnormalised, of
 *   squared length n2 = 2 |p||t| (|p||t| + p.t), from dot products with f;
 * - D1' (R / |R|) is multiplied while the up angle is found, so one product
 *   follows it;
 * - the up angle's half-angle pair stays unnormalised and the result is
 *   divided once by the product of its length and |D1|. */
AMX__IK_CORE bool aim_solve(const amx__ik_rig *rig, const params *job, amx__ik_solved *out, bool *reached)
{
    uint32_t bone = job->bone;
    const amx_mat34 *m = &rig->model[bone];
    ik4 m0 = amx__ik_col(m, 0), m1 = amx__ik_col(m, 1), m2 = amx__ik_col(m, 2);
    ik4 joint = ik4_add(ik4_combine3(m0, m1, m2, ik4_from_vec3(amx__ik_rig_pivot(rig, bone))), amx__ik_col(m, 3));
    ik4 t_m = ik4_sub(ik4_from_vec3(job->target), joint);
    ik4 forward = ik4_from_vec3(job->forward), up = ik4_from_vec3(job->up), pole = ik4_from_vec3(job->pole);
    ik4 l2 = ik4_lengths2(t_m, forward, up, pole), tiny2 = ik4_splat(AMX__IK_TINY2);
    float t2 = ik4_x(l2);
    *reached = false;
    if (t2 <= AMX__IK_TINY2)
        return false;
    /* |t|, and 1 / |v| of t and the axes (0 for a zero axis: amx__ik_inv_length) */
    ik4 roots = ik4_sqrt(l2), inv = ik4_keep_gt(ik4_div(ik4_splat(1.0f), roots), l2, tiny2);
    bool turn_up = (ik4_gt_bits(l2, tiny2) & 12) == 12; /* up and pole not zero */
    amx__ik_raw4 b;
    amx__ik_raw4_read(rig, bone, &b);
    float t_length = ik4_x(roots);
    ik4 t = amx__ik_unapply4(&b.frame_inverse, t_m), u = ik4_mul(t, IK4_LANE(inv, 0));
    ik4 o = amx__ik_unapply4(&b.frame_inverse, ik4_combine3(m0, m1, m2, ik4_from_vec3(job->offset)));
    float o2 = ik4_dot3(o, o), ot = ik4_dot3(o, t);
    ik4 o_cross_t = ik4_cross(o, t);

    /* f = R forward / |forward|, up_r likewise: rotated, then scaled by
     * 1 / (|R|^2 |axis|), which runs beside the rotation */
    ik4 factors = ik4_scale(inv, b.inv_norm2), local = ik4_scale(b.rotation, b.inv_norm);
    ik4 f = ik4_mul(ik4_rotate_scaled(b.rotation, forward), IK4_LANE(factors, 1));
    float of = ik4_dot3(o, f), ft = ik4_dot3(f, t);
    float r2 = ik_maxf(o2 - of * of, 0.0f), p2 = ik_maxf(t2, r2);
    *reached = t2 >= r2;
    float k = sqrtf(ik_maxf((t2 - o2) + of * of, 0.0f)) - of, lengths = sqrtf(p2) * t_length; /* t2 - r2 */
    float w = (lengths + ot) + k * ft, n2 = 1.0f;
    ik4 aim;
    if (w < 1e-6f * lengths) { /* p opposite t: a half turn */
        amx_vec3 axis = amx__ik_perpendicular(ik4_to_vec3(ik4_add(o, ik4_scale(f, k))));
        aim = ik4_set(axis.x, axis.y, axis.z, 0.0f);
    } else {
        aim = ik4_with_w(ik4_add(o_cross_t, ik4_scale(ik4_cross(f, t), k)), w);
        n2 = 2.0f * lengths * w;
    }
    ik4 aim_r = ik4_qmul(aim, local);

    float hc = 1.0f, hs = 0.0f; /* half the up angle, unnormalised */
    if (turn_up) {
        ik4 up_r = ik4_mul(ik4_rotate_scaled(b.rotation, up), IK4_LANE(factors, 2));
        ik4 q = amx__ik_unapply4(&b.frame_inverse, ik4_mul(pole, IK4_LANE(inv, 3)));
        float qu = ik4_dot3(q, u), qq = ik4_dot3(q, q), ww = ik4_w(aim) * ik4_w(aim);
        /* p = D1' up_r / n2 = ((w^2 - a.a) up_r + 2w (a x up_r) + 2 (a.up_r) a) / n2
         * (D1 = (a, w), a.a = n2 - w^2), dotted with v = u, q - (q.u) u, q x u
         * and up_r: p.v from a.v and (a x up_r).v, the fixed v transposed once */
        ik4 vx, vy, vz;
        ik4_transpose4x3(u, ik4_sub(q, ik4_scale(u, qu)), ik4_cross(q, u), up_r, &vx, &vy, &vz);
        ik4 up_v = ik4_combine3(vx, vy, vz, up_r), a_v = ik4_combine3(vx, vy, vz, aim);
        ik4 c_v = ik4_combine3(vx, vy, vz, ik4_cross(aim, up_r));
        ik4 p_v = ik4_add(ik4_add(ik4_scale(up_v, ww - (n2 - ww)), ik4_scale(c_v, 2.0f * ik4_w(aim))),
                          ik4_mul(a_v, ik4_scale(IK4_LANE(a_v, 3), 2.0f)));
        p_v = ik4_scale(p_v, 1.0f / n2); /* (p.u, d, sn, .) */
        (void)amx__ik_half_pair_of_dots(ik4_x(p_v), ik4_w(up_v), qu, qq, ik4_y(p_v), ik4_z(p_v), &hc, &hs);
    }
    amx__ik_half_angle_add(job->twist, &hc, &hs);
    ik4 turn = ik4_with_w(ik4_scale(u, hs), hc);
    out->local = ik4_to_quat(local);
    out->solved = ik4_to_quat(ik4_div(ik4_qmul(turn, aim_r), ik4_splat(sqrtf(n2 * (hc * hc + hs * hs)))));
    return true;
}

amx_result amx_ik_aim_run(amx_ik_aim_job *job)
{
    amx_result r = validate(job);
    if (r != AMX_OK)
        return r;
    amx_skeleton_instance *inst = job->instance;
    if (!amx__ik_computed(inst, job->bone)) {
        job->reached = false;
        return AMX_OK;
    }
    amx__ik_instance_sync(inst, job->bone);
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
    amx_result r = validate_pose(job);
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
