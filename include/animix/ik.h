/* animix/ik.h - inverse kinematics jobs: two-bone (arm, leg), aim / look-at,
 * and an N-bone CCD chain with per-joint angle limits.
 *
 * Each job has two forms with one solver core: the pose form works on a
 * local pose and its model matrices, as the pose path does (pose.h), the
 * instance form on a skeleton instance's bone values. Both give the same
 * rotations from the same animated rotations, pivots and matrices, bit for
 * bit.
 *
 * The pose form (amx_ik_*_pose_job): in, the skeleton, the pose (amx_pose:
 * SoA translations, rotations, scales) and its model matrices (bone_count
 * amx_mat34, parents first, as amx_pose_to_model gives them), plus the
 * target and parameters; out, the corrected local rotations written into the
 * pose, then the model matrices of the solved bones' sub-tree recomputed
 * (amx_pose_to_model's own formulas, bit-identical to a full pass; flag
 * AMX_IK_POSE_KEEP_MODEL skips this). It runs after a mixer's or a pose
 * character's pose:
 *
 *     amx_pose_character_evaluate(ch, ws);           blended pose + matrices
 *     copy amx_pose_workspace_pose(ws) into pose, amx_pose_character_model(ch)
 *     into model (or blend into your own pose and amx_pose_to_model it)
 *     amx_ik_two_bone_pose_run(&left_leg);           reads model, writes pose
 *     amx_ik_two_bone_pose_run(&right_leg);          and the leg's matrices
 *     amx_ik_chain_pose_run(&spine);                 then the head aim sees
 *     amx_ik_aim_pose_run(&head);                    the spine's matrices
 *
 * A pose job's pivots are the skeleton's rest pivots (a pose has none).
 * Because each job recomputes its sub-tree, a later job sees the matrices of
 * an earlier one (a spine chain, then a head aim).
 *
 * The instance form (amx_ik_*_job): after mixing, on a skeleton instance's
 * bone values, between two amx_skeleton_instance_compute() calls:
 *
 *     amx_mixer_eval(mixer, AMX_EVAL_DETAIL);        animated pose
 *     amx_skeleton_instance_compute(inst, NULL);     model matrices of that pose
 *     amx_ik_two_bone_run(&left_leg);                IK jobs read the model
 *     amx_ik_two_bone_run(&right_leg);               matrices, write rotquat values
 *     amx_skeleton_instance_compute(inst, world);    rebuilds the touched bones only
 *
 * An instance job reads the instance's model matrices and assumes they are
 * current for its bones and their ancestors: run compute again before a job
 * whose bones (or ancestors) an earlier job changed (two legs can share one
 * compute; a spine chain then a head aim cannot). In both forms targets,
 * poles and directions are in the skeleton's model space (the space of the
 * model matrices, before root_world); bring a world-space target there with
 * the inverse of root_world.
 *
 * Jobs (ozz style): a plain struct of inputs, parameters and outputs.
 * amx_ik_*_validate() checks every field and returns the first error in the
 * order listed; amx_ik_*_run() validates first and on failure changes neither
 * the pose (nor, pose form, the matrices) nor the outputs. Run never
 * allocates. Degenerate geometry (target at the start joint, zero-length
 * bones, a pole along the chain, a straight chain) is not an error: the
 * solver skips the undefined step and the pose stays finite.
 *
 * Writing the result: each solved bone's rotation (the rotquat value, set as
 * amx_transform_set_rot_quat does, touching the bone; or the pose's rotation)
 * becomes
 *     R = slerp(R_animated, R_solved, weight)
 * weight 0 writes nothing, so the pose (and, pose form, the matrices) is bit
 * for bit unchanged. A solved rotation is the animated local rotation
 * corrected by a model-space rotation D about the bone's joint: with P the
 * rotation of the frame the bone's rotation acts in
 * (the orthonormalised model matrix of its parent, identity for a root),
 *     R_solved = P^-1 D P R_animated.
 * This is exact when the parent's model matrix is a rotation times a scale
 * given per axis of its own frame (the usual case); a sheared parent frame is
 * approximated by its rotation. A bone's joint is the point its rotation turns
 * about: J = M * pivot (M its model matrix; the origin of its frame when the
 * pivot is zero). The instance form's bones must be in quaternion rotation
 * mode (the default for skeleton instances).
 *
 * Precision: the solvers work in float (the weighted write's slerp is
 * amx_quat_slerp); on the same inputs the two forms agree bit for bit, and a
 * result differs from the exact formulas by rounding (the tests check end
 * joints to 1e-4 on unit-size chains). The aim solve uses 4-float vectors
 * (SSE2 on x86; the same operations on floats elsewhere).
 *
 * Fading: the weight is any number in [0, 1] the caller picks each frame. To
 * fade IK in and out with the play list, take it from a slot's fade,
 * amx_ik_playlist_weight() below: either the slot of the animation the IK
 * belongs to (foot IK follows the walk's cross-fades), or a slot of a play list
 * kept only for fades (amx_playlist_init(&fades, NULL), then
 * amx_playlist_set_start_weight / set_end_weight on slot k: 8 fade curves).
 *
 * A bone the mixer does not drive keeps the IK result from one frame to the
 * next; with weight < 1 the next frame blends from that result. Put such bones
 * back to their rest (or a reference) rotation before the IK when this matters.
 * Threading: a job touches only its instance, or its pose and matrices, which
 * belong to one thread; the skeleton may be shared. */
#ifndef AMX_IK_H
#define AMX_IK_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "math.h"
#include "playlist.h"
#include "pose.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Pose-form flags. KEEP_MODEL: write the pose rotations only and leave model
 * as it is (stale below the solved bones): for several jobs on disjoint
 * chains followed by one amx_pose_to_model, or a caller that recomputes. */
#define AMX_IK_POSE_KEEP_MODEL 1u

/* ---- two-bone IK ------------------------------------------------------------
 * Joints A (start), B (mid), C (end), target T, lengths l1 = |B - A|,
 * l2 = |C - B|, distance d = |T - A|.
 * 1. Soft limit: with softness s > 0 the reachable distance approaches the full
 *    length L = l1 + l2 smoothly: from d_a = (1 - s) L on,
 *        d' = d_a + (L - d_a) (1 - exp(-(d - d_a) / (L - d_a)));
 *    then d' is clamped to [|l1 - l2|, L].
 * 2. Mid joint: the mid bone turns about the hinge axis n through B so that
 *    |C' - A| = d'. With e1 = A - B, e2 = C - B, the angle phi solves
 *        e1 . Rot(n, phi) e2 = (l1^2 + l2^2 - d'^2) / 2,
 *    i.e. (e1.n)(e2.n) + b cos(phi) + c sin(phi) = k with e2p = e2 - (e2.n) n,
 *    b = e1.e2p, c = e1.(n x e2p): phi = atan2(c, b) +- acos(...); of the two
 *    solutions the smaller rotation is taken (a near tie, as from a straight
 *    chain, takes the positive one). For the default axes (perpendicular to
 *    both bones) the acos is the triangle's interior angle at B, computed as
 *    2 atan2(sqrt((d' - l1 + l2)(d' + l1 - l2)), sqrt((L - d')(L + d'))), exact
 *    at full extension.
 *    n = the mid bone's mid_axis in model space when given, else the current
 *    bend-plane normal e1 x e2 / |e1 x e2|, else (straight chain) e1 x pole,
 *    else any axis perpendicular to e1.
 * 3. Start joint: the shortest rotation about A taking C' - A onto T - A, then
 *    a rotation about the axis u = (T - A) / d by the signed angle from the
 *    mid joint's offset from that axis to the pole's (both projected on the
 *    plane perpendicular to u), plus `twist`. So the mid joint points toward
 *    the pole. A pole along u, or a mid joint on the axis (a straight chain),
 *    skips the pole alignment.
 * Unreachable targets (d > L) give a fully extended chain pointing at T.
 * reached = the solver put C on T: |l1 - l2| <= d <= L (to 1e-6 L), d not in
 * the soft zone (d <= d_a when s > 0), and the hinge can reach that angle
 * (always true for the default axes). Reported for weight 1, whatever weight.
 * Bones between start and mid, or between mid and end, ride along. */
typedef struct amx_ik_two_bone_job {
    amx_skeleton_instance *instance; /* [in/out] pose to correct */
    uint32_t start_bone;             /* e.g. UpperArm / Thigh */
    uint32_t mid_bone;               /* below start_bone (ForeArm / Shin) */
    uint32_t end_bone;               /* below mid_bone (Hand / Foot); not rotated */
    amx_vec3 target;                 /* model-space position for the end joint */
    amx_vec3 pole;                   /* model-space direction the mid joint points to; zero: none */
    amx_vec3 mid_axis;               /* hinge axis in the mid bone's frame; zero: bend plane (see 2.) */
    float twist;                     /* extra rotation about A -> T, radians; default 0 */
    float softness;                  /* in [0, 1]; 0 (default): hard limit at full extension */
    float weight;                    /* in [0, 1]: 0 keeps the pose, 1 applies the solution */
    bool reached;                    /* [out] see above */
} amx_ik_two_bone_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job or instance),
 * AMX_ERR_INDEX_RANGE (a bone index >= bone count), AMX_ERR_PARENT_ORDER (the
 * bones do not form a chain: mid not strictly below start, or end not strictly
 * below mid), AMX_ERR_UNSUPPORTED (start or mid bone in Euler rotation mode),
 * AMX_ERR_NON_FINITE (target, pole, mid_axis, twist, softness or weight NaN or
 * infinite), AMX_ERR_VALUE_RANGE (softness outside [0, 1]),
 * AMX_ERR_INVALID_WEIGHT (weight outside [0, 1]). */
AMX_API amx_result amx_ik_two_bone_validate(const amx_ik_two_bone_job *job);
/* Validates, then solves and writes the start and mid bones' rotations.
 * Bones not computed at the current LOD distance: nothing written, reached false. */
AMX_API amx_result amx_ik_two_bone_run(amx_ik_two_bone_job *job);

/* The pose form (see "The pose form" above): the same solve on a pose and its
 * model matrices. */
typedef struct amx_ik_two_bone_pose_job {
    const amx_skeleton *skeleton; /* parents, rest pivots, scale inheritance */
    amx_pose *pose;               /* [in/out] local pose (the skeleton's bone count) */
    amx_mat34 *model;             /* [in/out] pose's model matrices, [bone count]; sub-tree recomputed */
    uint32_t start_bone, mid_bone, end_bone; /* as amx_ik_two_bone_job */
    amx_vec3 target;
    amx_vec3 pole;
    amx_vec3 mid_axis;
    float twist;
    float softness;
    float weight;
    uint32_t flags;               /* AMX_IK_POSE_*; default 0 */
    bool reached;                 /* [out] */
} amx_ik_two_bone_pose_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job, skeleton, pose,
 * pose rotations or model; a pose of another bone count; unknown flags),
 * AMX_ERR_INDEX_RANGE, AMX_ERR_PARENT_ORDER (as amx_ik_two_bone_validate),
 * AMX_ERR_NON_FINITE (target, pole, mid_axis, twist, softness, weight, the
 * start and mid bones' pose rotations, or a number of the model matrices of
 * the three bones and of the start and mid bones' parents),
 * AMX_ERR_VALUE_RANGE (softness outside [0, 1]), AMX_ERR_INVALID_WEIGHT. */
AMX_API amx_result amx_ik_two_bone_pose_validate(const amx_ik_two_bone_pose_job *job);
/* Validates, then solves, writes the start and mid bones' pose rotations and
 * recomputes the model matrices of start_bone's sub-tree. */
AMX_API amx_result amx_ik_two_bone_pose_run(amx_ik_two_bone_pose_job *job);

/* ---- aim / look-at ----------------------------------------------------------
 * One bone turns about its joint J so that the ray from its offset point along
 * its forward axis passes through the target, and its up axis turns toward the
 * pole. In model space, with Q the bone's rotation (P R), f = Q forward
 * (normalised), o = the offset (bone frame, scaled with the bone) relative to
 * J, t = T - J:
 *     o_p = o - (o.f) f     (the ray's closest point to J; r = |o_p|)
 *     p   = o_p + sqrt(max(|t|^2 - r^2, 0)) f     (the ray's point at |t| from J)
 *     D1  = the shortest rotation taking p onto t,
 *     D2  = the rotation about t / |t| by the signed angle from D1 Q up to the
 *           pole (both projected on the plane perpendicular to t), plus twist;
 *     D   = D2 D1.
 * D2 turns about the joint-to-target axis, so the target stays on the ray.
 * reached = |t| > 0 and |t| >= r (a target inside the offset's circle cannot
 * be on the ray: the offset point is turned toward it instead). A zero up or
 * pole skips the up alignment (twist still applies); a target at the joint
 * changes nothing. */
typedef struct amx_ik_aim_job {
    amx_skeleton_instance *instance; /* [in/out] */
    uint32_t bone;                   /* e.g. Head */
    amx_vec3 target;                 /* model-space point to look at */
    amx_vec3 forward;                /* axis in the bone's frame to aim; non-zero (normalised here) */
    amx_vec3 up;                     /* axis in the bone's frame to turn toward pole; zero: none */
    amx_vec3 pole;                   /* model-space up direction; zero: none */
    amx_vec3 offset;                 /* start of the aim ray in the bone's frame (e.g. the eyes); default 0 */
    float twist;                     /* extra rotation about the joint-to-target axis, radians */
    float weight;                    /* in [0, 1] */
    bool reached;                    /* [out] see above */
} amx_ik_aim_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job or instance),
 * AMX_ERR_INDEX_RANGE (bad bone), AMX_ERR_UNSUPPORTED (Euler rotation mode),
 * AMX_ERR_NON_FINITE (target, forward, up, pole, offset, twist or weight),
 * AMX_ERR_VALUE_RANGE (zero forward axis), AMX_ERR_INVALID_WEIGHT (weight
 * outside [0, 1]). */
AMX_API amx_result amx_ik_aim_validate(const amx_ik_aim_job *job);
/* Validates, then solves and writes the bone's rotation (LOD-disabled bone:
 * nothing written, reached false). */
AMX_API amx_result amx_ik_aim_run(amx_ik_aim_job *job);

/* The pose form. */
typedef struct amx_ik_aim_pose_job {
    const amx_skeleton *skeleton; /* parents, rest pivots, scale inheritance */
    amx_pose *pose;               /* [in/out] local pose (the skeleton's bone count) */
    amx_mat34 *model;             /* [in/out] pose's model matrices, [bone count]; sub-tree recomputed */
    uint32_t bone;                /* as amx_ik_aim_job */
    amx_vec3 target;
    amx_vec3 forward;
    amx_vec3 up;
    amx_vec3 pole;
    amx_vec3 offset;
    float twist;
    float weight;
    uint32_t flags;               /* AMX_IK_POSE_*; default 0 */
    bool reached;                 /* [out] */
} amx_ik_aim_pose_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job, skeleton, pose,
 * pose rotations or model; a pose of another bone count; unknown flags),
 * AMX_ERR_INDEX_RANGE (bad bone), AMX_ERR_NON_FINITE (target, forward, up,
 * pole, offset, twist, weight, the bone's pose rotation, or a number of the
 * model matrices of the bone and its parent), AMX_ERR_VALUE_RANGE (zero
 * forward axis), AMX_ERR_INVALID_WEIGHT. */
AMX_API amx_result amx_ik_aim_pose_validate(const amx_ik_aim_pose_job *job);
/* Validates, then solves, writes the bone's pose rotation and recomputes the
 * model matrices of its sub-tree. */
AMX_API amx_result amx_ik_aim_pose_run(amx_ik_aim_pose_job *job);

/* ---- N-bone chain (FABRIK + CCD) with joint limits --------------------------
 * bones[0 .. n-1] from the chain root to the tip, each strictly below the
 * previous; the joints bones[0 .. n-2] rotate, bones[n-1] carries the effector
 * E = M_tip (pivot + effector_offset). The solver stops when |E - T| <=
 * tolerance or after `iterations`:
 * - Without limits: a target beyond the chain's reach (|T - J_0| >= the sum
 *   of the segment lengths |J_1 - J_0|, ..., |E - J_(n-2)|) stretches the
 *   chain straight toward it at once. Otherwise each iteration is one FABRIK
 *   pass on the points J_0 .. J_(n-2), E (backward: E := T, then each point
 *   put back at its segment's length from the next one; forward: J_0 put
 *   back, each next point at its length from the previous one), turned into
 *   rotations root to tip (each joint by the shortest arc taking its next
 *   point onto the pass's), then one CCD sweep (below).
 * - With limits: every limited joint is first clamped into its limit, then
 *   each iteration is one CCD sweep: the joints from the tip's parent down to
 *   the root, joint j turning by the shortest arc taking E - J_j onto T - J_j
 *   (a hinge: by the signed angle between them about its model-space axis),
 *   clamped to its limit, the joints and the effector below it following. So
 *   at weight 1 the pose respects every limit whatever the animation. CCD
 *   converges slowly while a joint sits at its limit: give it more iterations.
 *
 * Limits are on the rotation relative to the bone's rest rotation (skeleton),
 * d = R_rest^-1 R, taken with w >= 0 (its axis is in the bone's rest frame):
 *   CONE:  angle(d) <= max_angle (a larger rotation is cut to max_angle about
 *          the same axis);
 *   HINGE: d becomes a rotation about `axis` only: its twist about the axis,
 *          angle theta = 2 atan2(axis.v, w) (v the vector part of d), clamped
 *          to [min_angle, max_angle]; the swing is dropped.
 * An unreachable target gives the chain stretched toward it as far as the
 * limits allow. */
#define AMX_IK_CHAIN_MAX_BONES 32u
#define AMX_IK_CHAIN_DEFAULT_ITERATIONS 16u
#define AMX_IK_CHAIN_DEFAULT_TOLERANCE 1e-5f

typedef enum amx_ik_limit_type {
    AMX_IK_LIMIT_NONE,  /* default: free ball joint */
    AMX_IK_LIMIT_CONE,  /* max_angle in [0, pi] */
    AMX_IK_LIMIT_HINGE, /* axis non-zero; -pi <= min_angle <= max_angle <= pi */
    AMX_IK_LIMIT_TYPE_COUNT
} amx_ik_limit_type;

typedef struct amx_ik_joint_limit {
    amx_ik_limit_type type;
    amx_vec3 axis;   /* HINGE: axis in the bone's rest frame (normalised here) */
    float min_angle; /* HINGE, radians */
    float max_angle; /* CONE and HINGE, radians */
} amx_ik_joint_limit;

typedef struct amx_ik_chain_job {
    amx_skeleton_instance *instance;  /* [in/out] */
    const uint32_t *bones;            /* [bone_count], root to tip */
    uint32_t bone_count;              /* 2 .. AMX_IK_CHAIN_MAX_BONES */
    const amx_ik_joint_limit *limits; /* NULL (no limits) or [bone_count - 1], one per rotating joint */
    amx_vec3 target;                  /* model space */
    amx_vec3 effector_offset;         /* in the tip bone's frame; default 0: the tip's joint */
    uint32_t iterations;              /* 0: AMX_IK_CHAIN_DEFAULT_ITERATIONS */
    float tolerance;                  /* model-space units; 0: AMX_IK_CHAIN_DEFAULT_TOLERANCE */
    float weight;                     /* in [0, 1] */
    bool reached;                     /* [out] |E - T| <= tolerance at weight 1 */
    float distance;                   /* [out] |E - T| at weight 1 */
    uint32_t iterations_used;         /* [out] */
} amx_ik_chain_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job, instance or
 * bones; bone_count < 2), AMX_ERR_LIMIT (bone_count > AMX_IK_CHAIN_MAX_BONES;
 * checked before the limits array is read), AMX_ERR_INVALID_ARGUMENT (an
 * unknown limit type), AMX_ERR_INDEX_RANGE (a bone index), AMX_ERR_PARENT_ORDER
 * (a bone not strictly below the previous one), AMX_ERR_UNSUPPORTED (a rotating
 * joint in Euler mode), AMX_ERR_NON_FINITE (target, effector_offset, tolerance,
 * weight or a limit's numbers), AMX_ERR_VALUE_RANGE (negative tolerance, a cone
 * angle outside [0, pi], a hinge with a zero axis or angles outside
 * -pi <= min <= max <= pi), AMX_ERR_INVALID_WEIGHT (weight outside [0, 1]). */
AMX_API amx_result amx_ik_chain_validate(const amx_ik_chain_job *job);
/* Validates, then solves and writes the rotating joints' rotations
 * (any LOD-disabled chain bone: nothing written, reached false). */
AMX_API amx_result amx_ik_chain_run(amx_ik_chain_job *job);

/* The pose form. */
typedef struct amx_ik_chain_pose_job {
    const amx_skeleton *skeleton;     /* parents, rest pivots and rotations, scale inheritance */
    amx_pose *pose;                   /* [in/out] local pose (the skeleton's bone count) */
    amx_mat34 *model;                 /* [in/out] pose's model matrices, [bone count]; sub-tree recomputed */
    const uint32_t *bones;            /* as amx_ik_chain_job */
    uint32_t bone_count;
    const amx_ik_joint_limit *limits;
    amx_vec3 target;
    amx_vec3 effector_offset;
    uint32_t iterations;
    float tolerance;
    float weight;
    uint32_t flags;                   /* AMX_IK_POSE_*; default 0 */
    bool reached;                     /* [out] */
    float distance;                   /* [out] */
    uint32_t iterations_used;         /* [out] */
} amx_ik_chain_pose_job;

/* Errors, in this order: AMX_ERR_INVALID_ARGUMENT (NULL job, skeleton, pose,
 * pose rotations, model or bones; a pose of another bone count; unknown flags;
 * bone_count < 2), then as amx_ik_chain_validate from AMX_ERR_LIMIT on,
 * without AMX_ERR_UNSUPPORTED; AMX_ERR_NON_FINITE also for the rotating
 * joints' pose rotations and the numbers of the model matrices of the chain's
 * bones and their parents. */
AMX_API amx_result amx_ik_chain_pose_validate(const amx_ik_chain_pose_job *job);
/* Validates, then solves, writes the rotating joints' pose rotations and
 * recomputes the model matrices of bones[0]'s sub-tree. */
AMX_API amx_result amx_ik_chain_pose_run(amx_ik_chain_pose_job *job);

/* ---- fading -------------------------------------------------------------- */

/* IK weight from a play-list slot's fade: amx_playlist_weight(pl, slot, time)
 * clamped to [0, 1] (0 for a NULL play list or a bad slot). */
AMX_API float amx_ik_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time);

#ifdef __cplusplus
}
#endif

#endif /* AMX_IK_H */
