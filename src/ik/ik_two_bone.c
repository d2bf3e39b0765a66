/* Two-bone IK (geometry in animix/ik.h): soft reach, the mid joint's hinge
 * angle from the law of cosines, then the start joint's aim and pole twist. */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- validation ---- */

static amx_result check_bones(const amx_ik_two_bone_job *job)
{
    amx_skeleton_instance *inst = job->instance;
    amx_result r = amx__ik_check_index(inst, job->start_bone);
    if (r == AMX_OK)
        r = amx__ik_check_index(inst, job->mid_bone);
    if (r == AMX_OK)
        r = amx__ik_check_index(inst, job->end_bone);
    if (r == AMX_OK)
        r = amx__ik_check_below(inst, job->mid_bone, job->start_bone);
    if (r == AMX_OK)
        r = amx__ik_check_below(inst, job->end_bone, job->mid_bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(inst, job->start_bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(inst, job->mid_bone);
    return r;
}

static amx_result check_numbers(const amx_ik_two_bone_job *job)
{
    if (!amx__ik_finite3(job->target) || !amx__ik_finite3(job->pole) || !amx__ik_finite3(job->mid_axis) ||
        !isfinite(job->twist) || !isfinite(job->softness) || !isfinite(job->weight))
        return AMX_ERR_NON_FINITE;
    if (job->softness < 0.0f || job->softness > 1.0f)
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(job->weight);
}

amx_result amx_ik_two_bone_validate(const amx_ik_two_bone_job *job)
{
    if (!job || !job->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = check_bones(job);
    return r == AMX_OK ? check_numbers(job) : r;
}

/* ---- solver ---- */

/* Model-space joints and lengths of the chain. */
typedef struct chain3 {
    amx_vec3 a, b, c, t;
    float l1, l2;
} chain3;

/* Step 1: the distance the end joint is placed at, and whether it is d itself. */
static float reach_distance(const chain3 *ch, float d, float softness, bool *reached)
{
    float full = ch->l1 + ch->l2, shortest = fabsf(ch->l1 - ch->l2), slack = 1e-6f * full;
    float soft_start = (1.0f - softness) * full, soft_span = full - soft_start;
    float e = d;
    *reached = d >= shortest - slack && d <= full + slack;
    if (softness > 0.0f && d > soft_start && soft_span > 0.0f) {
        e = soft_start + soft_span * (1.0f - expf(-(d - soft_start) / soft_span));
        *reached = false;
    }
    return fminf(fmaxf(e, shortest), full);
}

/* Step 2's axis n in model space (unit). */
static amx_vec3 hinge_axis(const amx_ik_two_bone_job *job, const amx__ik_bone *mid, amx_vec3 e1, amx_vec3 e2)
{
    if (!amx__ik_is_zero3(job->mid_axis)) {
        amx_quat model_rot = ik_qmul(mid->frame, mid->local);
        return ik_normalize(ik_rotate(model_rot, job->mid_axis));
    }
    amx_vec3 n = ik_cross(e1, e2);
    float scale2 = ik_dot(e1, e1) * ik_dot(e2, e2);
    if (ik_dot(n, n) > 1e-12f * scale2 && !amx__ik_is_zero3(n))
        return ik_normalize(n);
    n = ik_cross(e1, job->pole);
    if (!amx__ik_is_zero3(n) && ik_dot(n, n) > 1e-12f * ik_dot(e1, e1) * ik_dot(job->pole, job->pole))
        return ik_normalize(n);
    return amx__ik_is_zero3(e1) ? ik_v(1.0f, 0.0f, 0.0f) : amx__ik_perpendicular(e1);
}

/* Interior angle at B of the triangle (l1, l2, d) in its stable half-angle
 * form: tan(theta / 2)^2 = (d - l1 + l2)(d + l1 - l2) / ((L - d)(L + d)), exact
 * (pi) at full extension where acos of the law of cosines loses half the
 * digits. d lies in [|l1 - l2|, L]. */
static float interior_angle(float l1, float l2, float d)
{
    float full = l1 + l2;
    float open = fmaxf((d - l1 + l2) * (d + l1 - l2), 0.0f), closed = fmaxf((full - d) * (full + d), 0.0f);
    return 2.0f * atan2f(sqrtf(open), sqrtf(closed));
}

/* Step 2's angle: e1 . Rot(n, phi) e2 = k, i.e. lin + b cos(phi) + c sin(phi) = k;
 * phi = atan2(c, b) +- acos((k - lin) / rho), rho = |(b, c)|. When n is
 * perpendicular to both bones (the default axes), lin = 0, rho = l1 l2 and the
 * acos is the triangle's interior angle, taken from interior_angle(). *feasible
 * when |k - lin| <= rho (the closest angle otherwise). */
static float hinge_angle(const chain3 *ch, amx_vec3 e1, amx_vec3 e2, amx_vec3 n, bool in_plane, float d,
                         bool *feasible)
{
    float k = 0.5f * (ch->l1 * ch->l1 + ch->l2 * ch->l2 - d * d);
    float e2n = ik_dot(e2, n);
    amx_vec3 e2p = ik_sub(e2, ik_scale(n, e2n));
    float lin = ik_dot(e1, n) * e2n;
    float b = ik_dot(e1, e2p), c = ik_dot(e1, ik_cross(n, e2p));
    float rho = sqrtf(b * b + c * c), scale = ik_dot(e1, e1) + ik_dot(e2, e2);
    if (rho <= 1e-7f * scale) {
        *feasible = fabsf(k - lin) <= 1e-6f * scale;
        return 0.0f;
    }
    float x = (k - lin) / rho, spread;
    if (in_plane) {
        *feasible = true;
        spread = interior_angle(ch->l1, ch->l2, d);
    } else {
        *feasible = fabsf(x) <= 1.0f + 1e-5f;
        spread = acosf(fminf(fmaxf(x, -1.0f), 1.0f));
    }
    float psi = atan2f(c, b);
    float p1 = amx__ik_wrap_angle(psi + spread), p2 = amx__ik_wrap_angle(psi - spread);
    if (fabsf(fabsf(p1) - fabsf(p2)) < 1e-4f)
        return fmaxf(p1, p2);
    return fabsf(p1) < fabsf(p2) ? p1 : p2;
}

/* Step 3: aim C' at T about A, then turn the mid joint toward the pole. */
static amx_quat start_rotation(const amx_ik_two_bone_job *job, const chain3 *ch, amx_vec3 c1)
{
    amx_vec3 to_target = ik_sub(ch->t, ch->a);
    if (amx__ik_is_zero3(to_target))
        return ik_qidentity();
    amx_vec3 u = ik_normalize(to_target);
    amx_quat aim = amx__ik_rotation_between(ik_sub(c1, ch->a), to_target);
    amx_vec3 mid_offset = ik_rotate(aim, ik_sub(ch->b, ch->a));
    float angle = 0.0f;
    if (!amx__ik_is_zero3(job->pole))
        (void)amx__ik_angle_about(mid_offset, job->pole, u, &angle);
    amx_quat twist = ik_axis_angle(u, angle + job->twist);
    return ik_qnormalize(ik_qmul(twist, aim));
}

amx_result amx_ik_two_bone_run(amx_ik_two_bone_job *job)
{
    amx_result r = amx_ik_two_bone_validate(job);
    if (r != AMX_OK)
        return r;
    amx_skeleton_instance *inst = job->instance;
    if (!amx_skeleton_instance_bone_computed(inst, job->start_bone) ||
        !amx_skeleton_instance_bone_computed(inst, job->mid_bone) ||
        !amx_skeleton_instance_bone_computed(inst, job->end_bone)) {
        job->reached = false;
        return AMX_OK;
    }
    amx__ik_bone start, mid;
    amx__ik_bone_read(inst, job->start_bone, &start);
    amx__ik_bone_read(inst, job->mid_bone, &mid);
    chain3 ch = {start.joint, mid.joint, amx__ik_joint(inst, job->end_bone), job->target, 0.0f, 0.0f};
    amx_vec3 e1 = ik_sub(ch.a, ch.b), e2 = ik_sub(ch.c, ch.b);
    ch.l1 = ik_length(e1);
    ch.l2 = ik_length(e2);

    bool reach_ok, hinge_ok;
    float d = reach_distance(&ch, ik_length(ik_sub(ch.t, ch.a)), job->softness, &reach_ok);
    amx_vec3 n = hinge_axis(job, &mid, e1, e2);
    bool in_plane = amx__ik_is_zero3(job->mid_axis);
    amx_quat bend = ik_axis_angle(n, hinge_angle(&ch, e1, e2, n, in_plane, d, &hinge_ok));
    amx_vec3 c1 = ik_add(ch.b, ik_rotate(bend, e2));
    amx_quat aim = start_rotation(job, &ch, c1);

    amx_quat start_solved = amx__ik_corrected(&start, aim), mid_solved = amx__ik_corrected(&mid, bend);
    amx__ik_write(&start, start_solved, job->weight);
    amx__ik_write(&mid, mid_solved, job->weight);
    job->reached = reach_ok && hinge_ok;
    return AMX_OK;
}
