/* N-bone chain IK: FABRIK passes with CCD sweeps, or CCD alone with cone and
 * hinge limits (algorithms in animix/ik.h). The chain's joints, frames and effector live in
 * a fixed-size state on the stack; no allocation. */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- validation ---- */

static amx_result check_limit(const amx_ik_joint_limit *l)
{
    switch (l->type) {
    case AMX_IK_LIMIT_NONE:
        return AMX_OK;
    case AMX_IK_LIMIT_CONE:
        if (!isfinite(l->max_angle))
            return AMX_ERR_NON_FINITE;
        return l->max_angle >= 0.0f && l->max_angle <= AMX_PI ? AMX_OK : AMX_ERR_VALUE_RANGE;
    case AMX_IK_LIMIT_HINGE:
        if (!amx__ik_finite3(l->axis) || !isfinite(l->min_angle) || !isfinite(l->max_angle))
            return AMX_ERR_NON_FINITE;
        if (amx__ik_is_zero3(l->axis) || !(l->min_angle >= -AMX_PI && l->min_angle <= l->max_angle &&
                                            l->max_angle <= AMX_PI))
            return AMX_ERR_VALUE_RANGE;
        return AMX_OK;
    case AMX_IK_LIMIT_TYPE_COUNT:
        break;
    }
    return AMX_ERR_INVALID_ARGUMENT;
}

/* Limit errors ranked like the job's: INVALID_ARGUMENT, NON_FINITE, VALUE_RANGE. */
static int limit_rank(amx_result r)
{
    return r == AMX_ERR_INVALID_ARGUMENT ? 0 : r == AMX_ERR_NON_FINITE ? 1 : 2;
}

/* The first error of the highest rank over every limit. */
static amx_result check_limits(const amx_ik_joint_limit *limits, uint32_t count)
{
    amx_result worst = AMX_OK;
    for (uint32_t j = 0; limits && j + 1 < count; j++) {
        amx_result r = check_limit(&limits[j]);
        if (r != AMX_OK && (worst == AMX_OK || limit_rank(r) < limit_rank(worst)))
            worst = r;
    }
    return worst;
}

static amx_result check_chain_bones(const amx_skeleton *s, const uint32_t *bones, uint32_t count)
{
    for (uint32_t j = 0; j < count; j++)
        if (amx__ik_check_index(s, bones[j]) != AMX_OK)
            return AMX_ERR_INDEX_RANGE;
    for (uint32_t j = 1; j < count; j++)
        if (amx__ik_check_below(s, bones[j], bones[j - 1]) != AMX_OK)
            return AMX_ERR_PARENT_ORDER;
    return AMX_OK;
}

static amx_result check_chain_quat_modes(const amx_ik_chain_job *job)
{
    for (uint32_t j = 0; j + 1 < job->bone_count; j++)
        if (amx__ik_check_quat_mode(job->instance, job->bones[j]) != AMX_OK)
            return AMX_ERR_UNSUPPORTED;
    return AMX_OK;
}

/* The numbers; data_nan: the NaN-if-not-finite sum of the pose data the job
 * reads (0 in the instance form). */
static amx_result check_chain_numbers(amx_vec3 target, amx_vec3 effector_offset, float tolerance, float weight,
                                      amx_result limits, float data_nan)
{
    if (!amx__ik_finite3(target) || !amx__ik_finite3(effector_offset) || !isfinite(tolerance) ||
        !isfinite(weight) || limits == AMX_ERR_NON_FINITE || data_nan != 0.0f)
        return AMX_ERR_NON_FINITE;
    if (tolerance < 0.0f || limits == AMX_ERR_VALUE_RANGE)
        return AMX_ERR_VALUE_RANGE;
    return amx__ik_check_weight(weight);
}

/* Count, then limit types: the checks before the bones. */
static amx_result check_chain_shape(const amx_ik_joint_limit *limits, uint32_t count, amx_result *limit_result)
{
    if (count > AMX_IK_CHAIN_MAX_BONES) /* before reading limits[bone_count - 2] */
        return AMX_ERR_LIMIT;
    *limit_result = check_limits(limits, count);
    return *limit_result == AMX_ERR_INVALID_ARGUMENT ? AMX_ERR_INVALID_ARGUMENT : AMX_OK;
}

amx_result amx_ik_chain_validate(const amx_ik_chain_job *job)
{
    if (!job || !job->instance || !job->bones || job->bone_count < 2)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result limits = AMX_OK;
    amx_result r = check_chain_shape(job->limits, job->bone_count, &limits);
    if (r == AMX_OK)
        r = check_chain_bones(job->instance->skeleton, job->bones, job->bone_count);
    if (r == AMX_OK)
        r = check_chain_quat_modes(job);
    return r == AMX_OK ? check_chain_numbers(job->target, job->effector_offset, job->tolerance, job->weight, limits,
                                             0.0f)
                       : r;
}

amx_result amx_ik_chain_pose_validate(const amx_ik_chain_pose_job *job)
{
    if (!job || !job->bones || job->bone_count < 2)
        return AMX_ERR_INVALID_ARGUMENT;
    const amx_skeleton *s = job->skeleton;
    amx_result r = amx__ik_check_pose_form(s, job->pose, job->model, job->flags), limits = AMX_OK;
    if (r == AMX_OK)
        r = check_chain_shape(job->limits, job->bone_count, &limits);
    if (r == AMX_OK)
        r = check_chain_bones(s, job->bones, job->bone_count);
    if (r != AMX_OK)
        return r;
    amx__ik_finite f = amx__ik_finite_start();
    for (uint32_t j = 0; j < job->bone_count; j++) {
        amx__ik_finite_add_frame(&f, s, job->model, job->bones[j]);
        if (j + 1 < job->bone_count)
            amx__ik_finite_add_quat(&f, &job->pose->rotations[job->bones[j]]);
    }
    return check_chain_numbers(job->target, job->effector_offset, job->tolerance, job->weight, limits,
                               amx__ik_finite_end(&f));
}

/* ---- limits ---- */

/* d = R_rest^-1 R in the w >= 0 hemisphere, limited, then R = R_rest d. */
static amx_quat limit_rotation(amx_quat local, amx_quat rest, const amx_ik_joint_limit *l)
{
    amx_quat d = ik_qnormalize(ik_qmul(ik_qconj(rest), local));
    if (d.w < 0.0f)
        d = ik_q(-d.x, -d.y, -d.z, -d.w);
    amx_vec3 v = ik_v(d.x, d.y, d.z);
    if (l->type == AMX_IK_LIMIT_CONE) {
        float angle = 2.0f * atan2f(ik_length(v), d.w);
        if (angle <= l->max_angle)
            return local;
        d = ik_axis_angle(ik_normalize(v), l->max_angle);
    } else {
        amx_vec3 axis = ik_normalize(l->axis);
        float theta = 2.0f * atan2f(ik_dot(axis, v), d.w);
        d = ik_axis_angle(axis, fminf(fmaxf(theta, l->min_angle), l->max_angle));
    }
    return ik_qnormalize(ik_qmul(rest, d));
}

/* ---- chain state ---- */

/* What a solve reads besides the rig: the fields shared by both jobs. */
typedef struct params {
    const uint32_t *bones;
    uint32_t bone_count;
    const amx_ik_joint_limit *limits;
    amx_vec3 target, effector_offset;
    uint32_t iterations;
    float tolerance;
} params;

#define JOB_PARAMS(job)                                                                                          \
    {(job)->bones, (job)->bone_count, (job)->limits, (job)->target, (job)->effector_offset, (job)->iterations,   \
     (job)->tolerance}

typedef struct chain_state {
    uint32_t count;                            /* bones in the chain */
    amx__ik_bone joints[AMX_IK_CHAIN_MAX_BONES]; /* [count - 1] rotating joints, as animated */
    amx_quat local[AMX_IK_CHAIN_MAX_BONES];    /* [count - 1] solved local rotations */
    amx_quat frame[AMX_IK_CHAIN_MAX_BONES];    /* [count - 1] current frames P */
    amx_quat rest[AMX_IK_CHAIN_MAX_BONES];     /* [count - 1] rest rotations */
    amx_vec3 pos[AMX_IK_CHAIN_MAX_BONES];      /* [count] current joints */
    amx_vec3 effector;
} chain_state;

static void chain_read(const amx__ik_rig *rig, const params *job, chain_state *st)
{
    st->count = job->bone_count;
    for (uint32_t j = 0; j + 1 < st->count; j++) {
        amx__ik_bone_read(rig, job->bones[j], &st->joints[j]);
        st->local[j] = st->joints[j].local;
        st->frame[j] = st->joints[j].frame;
        st->rest[j] = rig->bones[job->bones[j]].rot;
        st->pos[j] = st->joints[j].joint;
    }
    uint32_t tip = job->bones[st->count - 1];
    amx_vec3 at = ik_add(amx__ik_rig_pivot(rig, tip), job->effector_offset);
    st->pos[st->count - 1] = amx__ik_joint(rig, tip);
    st->effector = ik_transform_point(&rig->model[tip], at);
}

/* Sets joint j's local rotation; the joints, frames and effector below it
 * turn about J_j by D = P_j R_new R_old^-1 P_j^-1. */
static void chain_set_local(chain_state *st, uint32_t j, amx_quat local)
{
    amx_quat change = ik_qmul(local, ik_qconj(st->local[j]));
    amx_quat d = ik_qnormalize(ik_qmul(st->frame[j], ik_qmul(change, ik_qconj(st->frame[j]))));
    st->local[j] = local;
    for (uint32_t k = j + 1; k < st->count; k++) {
        st->pos[k] = amx__ik_rotate_about(d, st->pos[j], st->pos[k]);
        if (k + 1 < st->count)
            st->frame[k] = ik_qnormalize(ik_qmul(d, st->frame[k]));
    }
    st->effector = amx__ik_rotate_about(d, st->pos[j], st->effector);
}

static amx_quat limited(const params *job, const chain_state *st, uint32_t j, amx_quat local)
{
    if (!job->limits || job->limits[j].type == AMX_IK_LIMIT_NONE)
        return local;
    return limit_rotation(local, st->rest[j], &job->limits[j]);
}

/* One CCD step at joint j: the rotation about J_j bringing E - J_j closest to
 * T - J_j - the shortest arc for a free or cone joint, the signed angle about
 * the hinge's model-space axis (Q h, Q = P R) for a hinge - then limited. */
static void ccd_step(const params *job, chain_state *st, uint32_t j)
{
    amx_vec3 to_effector = ik_sub(st->effector, st->pos[j]), to_target = ik_sub(job->target, st->pos[j]);
    amx_quat local;
    if (job->limits && job->limits[j].type == AMX_IK_LIMIT_HINGE) {
        amx_vec3 h = ik_normalize(job->limits[j].axis);
        amx_vec3 axis = ik_normalize(ik_rotate(ik_qmul(st->frame[j], st->local[j]), h));
        float angle;
        if (!amx__ik_angle_about(to_effector, to_target, axis, &angle))
            return;
        local = ik_qnormalize(ik_qmul(st->local[j], ik_axis_angle(h, angle)));
    } else {
        amx_quat d = amx__ik_rotation_between(to_effector, to_target);
        amx_quat in_frame = ik_in_frame(st->frame[j], d);
        local = ik_qnormalize(ik_qmul(in_frame, st->local[j]));
    }
    chain_set_local(st, j, limited(job, st, j, local));
}

static float effector_distance(const params *job, const chain_state *st)
{
    return ik_length(ik_sub(st->effector, job->target));
}

static bool chain_has_limits(const params *job)
{
    for (uint32_t j = 0; job->limits && j + 1 < job->bone_count; j++)
        if (job->limits[j].type != AMX_IK_LIMIT_NONE)
            return true;
    return false;
}

/* ---- FABRIK (chains without limits) ---- */

/* Points q_0 .. q_m of the rigid segments: the rotating joints, then the
 * effector (the tip's joint rides on the last segment). */
typedef struct fabrik_points {
    uint32_t m;
    amx_vec3 q[AMX_IK_CHAIN_MAX_BONES];
    amx_vec3 dir[AMX_IK_CHAIN_MAX_BONES]; /* [m] initial unit directions, for coincident points */
    float len[AMX_IK_CHAIN_MAX_BONES];    /* [m] */
    float total;
} fabrik_points;

static void fabrik_init(const chain_state *st, fabrik_points *f)
{
    f->m = st->count - 1;
    f->total = 0.0f;
    for (uint32_t i = 0; i <= f->m; i++)
        f->q[i] = i < f->m ? st->pos[i] : st->effector;
    for (uint32_t i = 0; i < f->m; i++) {
        amx_vec3 seg = ik_sub(f->q[i + 1], f->q[i]);
        f->len[i] = ik_length(seg);
        f->dir[i] = amx__ik_is_zero3(seg) ? ik_v(1.0f, 0.0f, 0.0f) : ik_normalize(seg);
        f->total += f->len[i];
    }
}

/* Places q_to at len from q_from along q_to - q_from (the initial direction
 * `fallback` of the segment, signed, when the points coincide). */
static amx_vec3 fabrik_place(amx_vec3 from, amx_vec3 to, float len, amx_vec3 fallback)
{
    amx_vec3 d = ik_sub(to, from);
    amx_vec3 u = amx__ik_is_zero3(d) ? fallback : ik_normalize(d);
    return ik_add(from, ik_scale(u, len));
}

/* One pass back from the target to the root, then forward from the root. */
static void fabrik_pass(fabrik_points *f, amx_vec3 target)
{
    amx_vec3 root = f->q[0];
    f->q[f->m] = target;
    for (uint32_t i = f->m; i-- > 0;)
        f->q[i] = fabrik_place(f->q[i + 1], f->q[i], f->len[i], ik_scale(f->dir[i], -1.0f));
    f->q[0] = root;
    for (uint32_t i = 0; i < f->m; i++)
        f->q[i + 1] = fabrik_place(f->q[i], f->q[i + 1], f->len[i], f->dir[i]);
}

/* Target beyond reach: every segment straight along root -> target. */
static void fabrik_stretch(fabrik_points *f, amx_vec3 target)
{
    amx_vec3 u = ik_normalize(ik_sub(target, f->q[0]));
    for (uint32_t i = 0; i < f->m; i++)
        f->q[i + 1] = ik_add(f->q[i], ik_scale(u, f->len[i]));
}

/* Turns joint j (root to tip) by the shortest arc taking its next point onto q_(j+1). */
static void fabrik_apply(chain_state *st, const fabrik_points *f)
{
    for (uint32_t j = 0; j < f->m; j++) {
        amx_vec3 next = j + 1 < f->m ? st->pos[j + 1] : st->effector;
        amx_quat d = amx__ik_rotation_between(ik_sub(next, st->pos[j]), ik_sub(f->q[j + 1], st->pos[j]));
        amx_quat in_frame = ik_in_frame(st->frame[j], d);
        chain_set_local(st, j, ik_qnormalize(ik_qmul(in_frame, st->local[j])));
    }
}

/* ---- solvers ---- */

static void ccd_sweep(const params *job, chain_state *st)
{
    for (uint32_t j = st->count - 1; j-- > 0;)
        ccd_step(job, st, j);
}

/* With limits: every joint clamped into its limit, then CCD sweeps. */
static uint32_t ccd_solve(const params *job, chain_state *st, uint32_t max_iterations, float tolerance)
{
    uint32_t used = 0;
    for (uint32_t j = 0; j + 1 < st->count; j++)
        chain_set_local(st, j, limited(job, st, j, st->local[j]));
    while (used < max_iterations && effector_distance(job, st) > tolerance) {
        ccd_sweep(job, st);
        used++;
    }
    return used;
}

/* Without limits: stretched at once beyond reach, else iterations of one
 * FABRIK pass (turned into rotations) and one CCD sweep. */
static uint32_t fabrik_ccd_solve(const params *job, chain_state *st, uint32_t max_iterations,
                                 float tolerance)
{
    fabrik_points f;
    fabrik_init(st, &f);
    if (ik_length(ik_sub(job->target, f.q[0])) >= f.total) {
        fabrik_stretch(&f, job->target);
        fabrik_apply(st, &f);
        return 1;
    }
    uint32_t used = 0;
    while (used < max_iterations && effector_distance(job, st) > tolerance) {
        fabrik_init(st, &f);
        fabrik_pass(&f, job->target);
        fabrik_apply(st, &f);
        ccd_sweep(job, st);
        used++;
    }
    return used;
}

/* The solver core of both forms: the rotating joints' animated and solved
 * rotations into out[bone_count - 1]; the distance |E - T|, the tolerance
 * used and the iterations into the outputs. */
static void chain_solve(const amx__ik_rig *rig, const params *job, amx__ik_solved *out, float *distance,
                        float *tolerance_used, uint32_t *used)
{
    chain_state st;
    chain_read(rig, job, &st);
    uint32_t iterations = job->iterations ? job->iterations : AMX_IK_CHAIN_DEFAULT_ITERATIONS;
    float tolerance = job->tolerance > 0.0f ? job->tolerance : AMX_IK_CHAIN_DEFAULT_TOLERANCE;
    *used = chain_has_limits(job) ? ccd_solve(job, &st, iterations, tolerance)
                                  : fabrik_ccd_solve(job, &st, iterations, tolerance);
    for (uint32_t j = 0; j + 1 < st.count; j++) {
        out[j].local = st.joints[j].local;
        out[j].solved = st.local[j];
    }
    *distance = effector_distance(job, &st);
    *tolerance_used = tolerance;
}

static bool chain_computed(const amx_ik_chain_job *job)
{
    for (uint32_t j = 0; j < job->bone_count; j++)
        if (!amx_skeleton_instance_bone_computed(job->instance, job->bones[j]))
            return false;
    return true;
}

amx_result amx_ik_chain_run(amx_ik_chain_job *job)
{
    amx_result r = amx_ik_chain_validate(job);
    if (r != AMX_OK)
        return r;
    if (!chain_computed(job)) {
        job->reached = false;
        job->iterations_used = 0;
        job->distance = 0.0f;
        return AMX_OK;
    }
    for (uint32_t j = 0; j < job->bone_count; j++)
        amx__ik_instance_sync(job->instance, job->bones[j]);
    amx__ik_rig rig = amx__ik_instance_rig(job->instance);
    params p = JOB_PARAMS(job);
    amx__ik_solved out[AMX_IK_CHAIN_MAX_BONES];
    float distance, tolerance;
    uint32_t used;
    chain_solve(&rig, &p, out, &distance, &tolerance, &used);
    for (uint32_t j = 0; j + 1 < job->bone_count; j++)
        amx__ik_write(&job->instance->bones[job->bones[j]], &out[j], job->weight);
    job->distance = distance;
    job->reached = distance <= tolerance;
    job->iterations_used = used;
    return AMX_OK;
}

amx_result amx_ik_chain_pose_run(amx_ik_chain_pose_job *job)
{
    amx_result r = amx_ik_chain_pose_validate(job);
    if (r != AMX_OK)
        return r;
    amx__ik_rig rig = amx__ik_pose_rig(job->skeleton, job->pose, job->model);
    params p = JOB_PARAMS(job);
    amx__ik_solved out[AMX_IK_CHAIN_MAX_BONES];
    float distance, tolerance;
    uint32_t used;
    chain_solve(&rig, &p, out, &distance, &tolerance, &used);
    if (job->weight > 0.0f) {
        for (uint32_t j = 0; j + 1 < job->bone_count; j++)
            amx__ik_pose_write(job->pose, job->bones[j], &out[j], job->weight);
        if (!(job->flags & AMX_IK_POSE_KEEP_MODEL))
            amx__ik_pose_update_model(job->skeleton, job->pose, job->bones[0], job->model);
    }
    job->distance = distance;
    job->reached = distance <= tolerance;
    job->iterations_used = used;
    return AMX_OK;
}
