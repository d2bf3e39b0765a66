/* Two-bone IK (geometry in animix/ik.h): soft reach, the mid joint's hinge
 * angle from the law of cosines, then the start joint's aim and pole twist.
 * Angles are carried as half-angle pairs (cos, sin)(angle / 2), which are the
 * quaternions' own components: no atan2, acos, sin or cos per solve (expf only
 * in the soft zone, sinf / cosf only for a non-zero twist). */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- validation ---- */

/* Bone indices and order, against the skeleton: both forms. */
static amx_result check_bones(const amx_skeleton *s, uint32_t start, uint32_t mid, uint32_t end)
{
    amx_result r = amx__ik_check_index(s, start);
    if (r == AMX_OK)
        r = amx__ik_check_index(s, mid);
    if (r == AMX_OK)
        r = amx__ik_check_index(s, end);
    if (r == AMX_OK)
        r = amx__ik_check_below(s, mid, start);
    if (r == AMX_OK)
        r = amx__ik_check_below(s, end, mid);
    return r;
}

/* The numbers, given whether the job's numbers and the pose data it reads
 * (none in the instance form) are finite. */
static inline amx_result check_numbers(bool finite, float softness, float weight)
{
    if (!finite)
        return AMX_ERR_NON_FINITE;
    if (softness < 0.0f || softness > 1.0f)
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(weight);
}

/* The job's numbers (either job type): target, pole, mid_axis, twist,
 * softness and weight. */
#define ADD_JOB_NUMBERS(f, job)                                                                                  \
    (amx__ik_finite_add_vec3((f), &(job)->target), amx__ik_finite_add_vec3((f), &(job)->pole),                   \
     amx__ik_finite_add_vec3((f), &(job)->mid_axis),                                                             \
     amx__ik_finite_add_floats((f), (job)->twist, (job)->softness, (job)->weight))

/* The validators, inlined into the run functions too. */
AMX__IK_CORE amx_result validate(const amx_ik_two_bone_job *job)
{
    if (!job || !job->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    const amx_skeleton_instance *inst = job->instance;
    amx_result r = check_bones(inst->skeleton, job->start_bone, job->mid_bone, job->end_bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(inst, job->start_bone);
    if (r == AMX_OK)
        r = amx__ik_check_quat_mode(inst, job->mid_bone);
    if (r != AMX_OK)
        return r;
    amx__ik_finite f = amx__ik_finite_start();
    ADD_JOB_NUMBERS(&f, job);
    return check_numbers(amx__ik_finite_ok(&f), job->softness, job->weight);
}

AMX__IK_CORE amx_result validate_pose(const amx_ik_two_bone_pose_job *job)
{
    if (!job)
        return AMX_ERR_INVALID_ARGUMENT;
    const amx_skeleton *s = job->skeleton;
    amx_result r = amx__ik_check_pose_form(s, job->pose, job->model, job->flags);
    if (r == AMX_OK)
        r = check_bones(s, job->start_bone, job->mid_bone, job->end_bone);
    if (r != AMX_OK)
        return r;
    const amx_quat *rot = job->pose->rotations;
    amx__ik_finite f = amx__ik_finite_start();
    ADD_JOB_NUMBERS(&f, job);
    amx__ik_finite_add_quat(&f, &rot[job->start_bone]);
    amx__ik_finite_add_quat(&f, &rot[job->mid_bone]);
    amx__ik_finite_add_frame(&f, s, job->model, job->start_bone);
    amx__ik_finite_add_frame(&f, s, job->model, job->mid_bone);
    amx__ik_finite_add_mat(&f, &job->model[job->end_bone]);
    return check_numbers(amx__ik_finite_ok(&f), job->softness, job->weight);
}

amx_result amx_ik_two_bone_validate(const amx_ik_two_bone_job *job) { return validate(job); }

amx_result amx_ik_two_bone_pose_validate(const amx_ik_two_bone_pose_job *job) { return validate_pose(job); }

/* ---- solver ---- */

/* What a solve reads besides the rig: the fields shared by both jobs. */
typedef struct params {
    uint32_t start, mid, end;
    amx_vec3 target, pole, mid_axis;
    float twist, softness;
} params;

/* Model-space joints, the bones e1 = A - B and e2 = C - B, their squared
 * lengths and lengths. */
typedef struct chain3 {
    amx_vec3 a, b, c, t, e1, e2;
    float l1_2, l2_2, l1, l2;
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
    return ik_clampf(e, shortest, full);
}

/* Step 2's hinge: the unit axis n and the terms of
 * e1 . Rot(n, phi) e2 = lin + b cos(phi) + c sin(phi), with e2p = e2 - (e2.n) n,
 * lin = (e1.n)(e2.n), b = e1.e2p, c = e1.(n x e2p). in_plane: the default
 * axes (perpendicular to both bones). */
typedef struct hinge {
    amx_vec3 n;
    float lin, b, c;
    bool in_plane;
} hinge;

static void hinge_terms(const chain3 *ch, hinge *h)
{
    float e2n = ik_dot(ch->e2, h->n);
    amx_vec3 e2p = ik_sub(ch->e2, ik_scale(h->n, e2n));
    h->lin = ik_dot(ch->e1, h->n) * e2n;
    h->b = ik_dot(ch->e1, e2p);
    h->c = ik_dot(ch->e1, ik_cross(h->n, e2p));
}

/* n = the mid bone's mid_axis in model space (Q mid_axis, Q = P R of the
 * mid bone, read into *mid), else the bend-plane normal e1 x e2 / |e1 x e2|
 * (then e2.n = 0, b = e1.e2 and c = -|e1 x e2| exactly), else e1 x pole,
 * else any axis perpendicular to e1. */
static void hinge_setup(const params *job, const chain3 *ch, const amx__ik_raw_bone *mid, hinge *h)
{
    h->in_plane = amx__ik_is_zero3(job->mid_axis);
    if (!h->in_plane) {
        amx_vec3 axis = ik_rotate_scaled(mid->rotation, ik_scale(job->mid_axis, mid->inv_norm2));
        h->n = ik_normalize(amx__ik_basis_apply(&mid->frame, axis));
        hinge_terms(ch, h);
        return;
    }
    amx_vec3 cross = ik_cross(ch->e1, ch->e2);
    float c2 = ik_dot(cross, cross);
    if (c2 > 1e-12f * ch->l1_2 * ch->l2_2 && c2 > AMX__IK_TINY2) {
        float length = sqrtf(c2);
        h->n = ik_scale(cross, 1.0f / length);
        h->lin = 0.0f;
        h->b = ik_dot(ch->e1, ch->e2);
        h->c = -length;
        return;
    }
    amx_vec3 n = ik_cross(ch->e1, job->pole);
    if (!amx__ik_is_zero3(n) && ik_dot(n, n) > 1e-12f * ch->l1_2 * ik_dot(job->pole, job->pole))
        h->n = ik_normalize(n);
    else
        h->n = amx__ik_is_zero3(ch->e1) ? ik_v(1.0f, 0.0f, 0.0f) : amx__ik_perpendicular(ch->e1);
    hinge_terms(ch, h);
}

/* Half of the interior angle theta at B of the triangle (l1, l2, d), as a
 * positive multiple of (cos, sin)(theta / 2), from its stable half-angle form
 * tan(theta / 2)^2 = (d - l1 + l2)(d + l1 - l2) / ((L - d)(L + d)): exact
 * (theta = pi) at full extension, where acos of the law of cosines loses half
 * the digits. d lies in [|l1 - l2|, L]. (1, 0) when degenerate. */
static void half_interior_angle(float l1, float l2, float d, float *c, float *s)
{
    float full = l1 + l2;
    float open = ik_maxf((d - l1 + l2) * (d + l1 - l2), 0.0f), closed = ik_maxf((full - d) * (full + d), 0.0f);
    if (!(open + closed > 0.0f)) { /* 4 l1 l2 */
        *c = 1.0f, *s = 0.0f;
        return;
    }
    *c = sqrtf(closed);
    *s = sqrtf(open);
}

/* A half-angle pair (c, s) with c >= 0 (the rotation's angle in [-pi, pi]);
 * c = 0 takes s = 1 (the angle pi, not -pi). */
static void canonical_half(float *c, float *s)
{
    if (*c < 0.0f || (*c == 0.0f && *s < 0.0f)) {
        *c = -*c;
        *s = -*s;
    }
}

/* Step 2's rotation: lin + b cos(phi) + c sin(phi) = k;
 * phi = psi +- spread, psi = atan2(c, b), spread = acos((k - lin) / rho),
 * rho = |(b, c)|. For the default axes lin = 0, rho = l1 l2 and the spread is
 * the triangle's interior angle, from half_interior_angle(). No
 * trigonometry: both candidates are built from the half-angle pairs of psi
 * and the spread (their product and quotient as complex numbers), the smaller
 * rotation being the one with the larger |cos(phi / 2)|. A near tie (|p1| and
 * |p2| within 1e-4: psi or the spread within 5e-5 of 0 or pi, i.e. |sin psi|
 * or |sin spread| below 5e-5) takes the larger (positive) angle. *feasible
 * when |k - lin| <= rho (the closest angle otherwise). Returned unnormalised
 * (|n| = 1), *norm2 its squared length: a caller rotating with it divides
 * by *norm2 beside the rotation. *exact: the default axes' interior angle,
 * which puts C' at distance d from A. */
static amx_quat hinge_rotation(const chain3 *ch, const hinge *h, float d, bool *feasible, float *norm2,
                               bool *exact)
{
    float k = 0.5f * (ch->l1_2 + ch->l2_2 - d * d);
    float rho = sqrtf(h->b * h->b + h->c * h->c), scale = ch->l1_2 + ch->l2_2;
    *norm2 = 1.0f;
    *exact = false;
    if (rho <= 1e-7f * scale) {
        *feasible = fabsf(k - h->lin) <= 1e-6f * scale;
        return ik_qidentity();
    }
    float sc, ss; /* (cos, sin)(spread / 2), up to a positive factor */
    if (h->in_plane) {
        *feasible = *exact = true;
        half_interior_angle(ch->l1, ch->l2, d, &sc, &ss);
    } else {
        float x = (k - h->lin) / rho;
        *feasible = fabsf(x) <= 1.0f + 1e-5f;
        x = ik_clampf(x, -1.0f, 1.0f);
        sc = sqrtf(0.5f * (1.0f + x));
        ss = sqrtf(0.5f * (1.0f - x));
    }
    /* (cos, sin)(psi / 2) up to a positive factor: (rho + b, c), or for b < 0
     * (|c|, sign(c) (rho - b)), free of cancellation */
    float pc = h->b >= 0.0f ? rho + h->b : fabsf(h->c), ps = h->b >= 0.0f ? h->c : copysignf(rho - h->b, h->c);
    float c1 = pc * sc - ps * ss, s1 = ps * sc + pc * ss; /* psi + spread */
    float c2 = pc * sc + ps * ss, s2 = ps * sc - pc * ss; /* psi - spread */
    canonical_half(&c1, &s1);
    canonical_half(&c2, &s2);
    bool tie = fabsf(h->c) < 5e-5f * rho || fabsf(2.0f * sc * ss) < 5e-5f * (sc * sc + ss * ss);
    bool first = tie ? s1 >= s2 : c1 >= c2;
    float c = first ? c1 : c2, sn = first ? s1 : s2;
    *norm2 = c * c + sn * sn;
    return amx__ik_half_angle_quat(h->n, c, sn);
}

/* Step 3: aim C' at T about A, then turn the mid joint toward the pole:
 * D = D2 D1, returned as D1 (*aim, unnormalised, squared length *aim_norm2),
 * the axis *u and the unnormalised half-angle pair (*hc, *hs) of D2 (of unit
 * inputs). distance = |T - A| (> 0); d = |C' - A| when known (the default
 * axes: the hinge reaches d exactly), else negative. D1's inverse squared
 * length rescales B - A, which it turns; its length and the pair's are
 * taken beside the chain of dependent operations. */
static void start_rotation(const params *job, const chain3 *ch, amx_vec3 c1, float distance, float d,
                           amx_quat *aim, float *aim_norm2, amx_vec3 *u, float *hc, float *hs)
{
    amx_vec3 to_target = ik_sub(ch->t, ch->a), from = ik_sub(c1, ch->a);
    float from2 = d >= 0.0f ? d * d : ik_dot(from, from), from_length = d >= 0.0f ? d : sqrtf(from2);
    *u = ik_scale(to_target, 1.0f / distance);
    *aim = amx__ik_arc(from, to_target, from2, distance * distance, from_length * distance, aim_norm2);
    *hc = 1.0f, *hs = 0.0f;
    if (!amx__ik_is_zero3(job->pole)) {
        float inv_l1 = ch->l1_2 > AMX__IK_TINY2 ? 1.0f / ch->l1 : 0.0f;
        amx_vec3 pole = ik_scale(job->pole, amx__ik_inv_length(job->pole));
        amx_vec3 mid = ik_scale(ik_rotate_scaled(*aim, ik_sub(ch->b, ch->a)), inv_l1 / *aim_norm2); /* unit */
        (void)amx__ik_half_pair_about(mid, pole, *u, hc, hs);
    }
    amx__ik_half_angle_add(job->twist, hc, hs);
}

/* The solver core of both forms: the start and mid bones' animated and
 * solved rotations into out[0], out[1]; returns `reached`. The bones'
 * rotations are used as stored, the results scaled to unit length by the
 * product of their factors' inverse lengths (as in ik_aim.c). */
static bool two_bone_solve(const amx__ik_rig *rig, const params *job, amx__ik_solved out[2])
{
    chain3 ch;
    ch.a = amx__ik_joint(rig, job->start);
    ch.b = amx__ik_joint(rig, job->mid);
    ch.c = amx__ik_joint(rig, job->end);
    ch.t = job->target;
    ch.e1 = ik_sub(ch.a, ch.b);
    ch.e2 = ik_sub(ch.c, ch.b);
    ch.l1_2 = ik_dot(ch.e1, ch.e1);
    ch.l2_2 = ik_dot(ch.e2, ch.e2);
    ch.l1 = sqrtf(ch.l1_2);
    ch.l2 = sqrtf(ch.l2_2);
    amx__ik_raw_bone start, mid;
    amx__ik_raw_frame_read(rig, job->start, &start);
    amx__ik_raw_frame_read(rig, job->mid, &mid);

    bool reach_ok, hinge_ok;
    amx_vec3 to_target = ik_sub(ch.t, ch.a);
    float distance2 = ik_dot(to_target, to_target), distance = sqrtf(distance2);
    float d = reach_distance(&ch, distance, job->softness, &reach_ok);
    hinge h;
    hinge_setup(job, &ch, &mid, &h);
    float bend_norm2;
    bool exact;
    amx_quat bend = hinge_rotation(&ch, &h, d, &hinge_ok, &bend_norm2, &exact);
    amx_vec3 c1 = ik_add(ch.b, ik_scale(ik_rotate_scaled(bend, ch.e2), 1.0f / bend_norm2));
    out[1].local = ik_qscale(mid.rotation, mid.inv_norm);
    out[1].solved = ik_qscale(amx__ik_basis_corrected_raw(&mid.frame, mid.rotation, bend),
                              mid.inv_norm / sqrtf(bend_norm2));
    out[0].local = ik_qscale(start.rotation, start.inv_norm);
    if (distance2 <= AMX__IK_TINY2) {
        out[0].solved = ik_qalign(out[0].local, out[0].local);
        return reach_ok && hinge_ok;
    }
    /* P^-1 D2 D1 P R = (P^-1 D2 P)(P^-1 D1 P) R: the last two factors are
     * multiplied while D2 is found */
    amx_quat aim;
    amx_vec3 u;
    float aim_norm2, hc, hs;
    start_rotation(job, &ch, c1, distance, exact ? d : -1.0f, &aim, &aim_norm2, &u, &hc, &hs);
    amx_quat aim_r = amx__ik_basis_corrected_raw(&start.frame, start.rotation, aim);
    amx_vec3 u_p = amx__ik_basis_unapply(&start.frame, u);
    float scale = start.inv_norm / sqrtf(aim_norm2 * (hc * hc + hs * hs));
    out[0].solved = ik_qscale(ik_qmul(amx__ik_half_angle_quat(u_p, hc, hs), aim_r), scale);
    return reach_ok && hinge_ok;
}

#define JOB_PARAMS(job)                                                                                          \
    {(job)->start_bone, (job)->mid_bone, (job)->end_bone, (job)->target, (job)->pole, (job)->mid_axis,           \
     (job)->twist, (job)->softness}

amx_result amx_ik_two_bone_run(amx_ik_two_bone_job *job)
{
    amx_result r = validate(job);
    if (r != AMX_OK)
        return r;
    amx_skeleton_instance *inst = job->instance;
    if (!amx__ik_computed(inst, job->start_bone) || !amx__ik_computed(inst, job->mid_bone) ||
        !amx__ik_computed(inst, job->end_bone)) {
        job->reached = false;
        return AMX_OK;
    }
    amx__ik_instance_sync(inst, job->start_bone);
    amx__ik_instance_sync(inst, job->mid_bone);
    amx__ik_instance_sync(inst, job->end_bone);
    amx__ik_rig rig = amx__ik_instance_rig(inst);
    params p = JOB_PARAMS(job);
    amx__ik_solved out[2];
    bool reached = two_bone_solve(&rig, &p, out);
    amx__ik_write(&inst->bones[job->start_bone], &out[0], job->weight);
    amx__ik_write(&inst->bones[job->mid_bone], &out[1], job->weight);
    job->reached = reached;
    return AMX_OK;
}

amx_result amx_ik_two_bone_pose_run(amx_ik_two_bone_pose_job *job)
{
    amx_result r = validate_pose(job);
    if (r != AMX_OK)
        return r;
    amx__ik_rig rig = amx__ik_pose_rig(job->skeleton, job->pose, job->model);
    params p = JOB_PARAMS(job);
    amx__ik_solved out[2];
    bool reached = two_bone_solve(&rig, &p, out);
    if (job->weight > 0.0f) {
        amx__ik_pose_write(job->pose, job->start_bone, &out[0], job->weight);
        amx__ik_pose_write(job->pose, job->mid_bone, &out[1], job->weight);
        if (!(job->flags & AMX_IK_POSE_KEEP_MODEL))
            amx__ik_pose_update_model(job->skeleton, job->pose, job->start_bone, job->model);
    }
    job->reached = reached;
    return AMX_OK;
}
