/* IK jobs: two-bone, aim and CCD chain. Expectations are computed here
 * independently of the solvers (in double): the end joint on a reachable
 * target, a straight chain toward an unreachable one, the soft-limit
 * distance, the limits, and positions read back from the skeleton's own
 * forward pass (amx_skeleton_instance_compute) after each solve. */
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

/* ---- small double maths ---- */

typedef struct dvec {
    double x, y, z;
} dvec;

static dvec dsub(dvec a, dvec b) { return (dvec){a.x - b.x, a.y - b.y, a.z - b.z}; }
static dvec dadd(dvec a, dvec b) { return (dvec){a.x + b.x, a.y + b.y, a.z + b.z}; }
static dvec dscale(dvec a, double s) { return (dvec){a.x * s, a.y * s, a.z * s}; }
static double ddot(dvec a, dvec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static dvec dcross(dvec a, dvec b) { return (dvec){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
static double dlen(dvec a) { return sqrt(ddot(a, a)); }
static double ddist(dvec a, dvec b) { return dlen(dsub(a, b)); }
static dvec dnorm(dvec a) { return dscale(a, 1.0 / dlen(a)); }

/* Rotation of deg degrees about a unit axis. */
static amx_quat qaxis(double ax, double ay, double az, double deg)
{
    double half = deg * 3.14159265358979323846 / 360.0, s = sin(half);
    return amx_quat_make((float)(ax * s), (float)(ay * s), (float)(az * s), (float)cos(half));
}

static double qdot(amx_quat a, amx_quat b)
{
    return (double)a.x * (double)b.x + (double)a.y * (double)b.y + (double)a.z * (double)b.z + (double)a.w * (double)b.w;
}

static double quat_angle_between(amx_quat a, amx_quat b)
{
    double d = fabs(qdot(a, b)) / sqrt(qdot(a, a) * qdot(b, b));
    return 2.0 * acos(d > 1.0 ? 1.0 : d);
}

/* ---- fixtures ---- */

/* Root (turned 30 deg about z) -> Shoulder (scaled 1.2, turned 20 deg about x)
 * -> Upper -> Lower (length 1 before scale, bent 30 deg) -> Hand (0.8). */
enum { ROOT, SHOULDER, UPPER, LOWER, HAND, ARM_BONES };

typedef struct rig {
    amx_skeleton *skeleton;
    amx_skeleton_instance *inst;
} rig;

static void rig_create(rig *r, const amx_bone_desc *bones, uint32_t count)
{
    amx_error err;
    memset(r, 0, sizeof *r);
    amx_result res = amx_skeleton_create(bones, count, NULL, &r->skeleton, &err);
    CHECK_MSG(res == AMX_OK, "skeleton: %s", res == AMX_OK ? "" : err.message);
    CHECK_RESULT(amx_skeleton_instance_create(r->skeleton, NULL, NULL, &r->inst), AMX_OK);
}

static void rig_free(rig *r)
{
    amx_skeleton_instance_free(r->inst);
    amx_skeleton_free(r->skeleton);
}

static void arm_bones(amx_bone_desc b[ARM_BONES], float lower_length, bool straight)
{
    static const char *const names[ARM_BONES] = {"Root", "Shoulder", "Upper", "Lower", "Hand"};
    memset(b, 0, sizeof(amx_bone_desc) * ARM_BONES);
    for (int i = 0; i < ARM_BONES; i++) {
        b[i].name = names[i];
        b[i].parent = i - 1;
    }
    b[ROOT].rot = qaxis(0, 0, 1, 30);
    b[SHOULDER].pos = amx_vec3_make(0.0f, 0.0f, 1.5f);
    b[SHOULDER].rot = qaxis(1, 0, 0, 20);
    b[SHOULDER].scale = amx_vec3_make(1.2f, 1.2f, 1.2f);
    b[UPPER].pos = amx_vec3_make(0.2f, 0.0f, 0.0f);
    b[UPPER].rot = qaxis(0, 1, 0, -10);
    b[LOWER].pos = amx_vec3_make(lower_length, 0.0f, 0.0f);
    b[LOWER].rot = straight ? amx_quat_identity() : qaxis(0, 0, 1, 30);
    b[HAND].pos = amx_vec3_make(0.8f, 0.0f, 0.0f);
}

static void arm_rig(rig *r, float lower_length, bool straight)
{
    amx_bone_desc b[ARM_BONES];
    arm_bones(b, lower_length, straight);
    rig_create(r, b, ARM_BONES);
}

static dvec joint_of(const rig *r, uint32_t bone)
{
    const amx_mat34 *m = &amx_skeleton_instance_model_matrices(r->inst)[bone];
    return (dvec){(double)m->m[9], (double)m->m[10], (double)m->m[11]};
}

static amx_quat rot_of(const rig *r, uint32_t bone)
{
    return amx_transform_rot_quat(amx_skeleton_instance_bone(r->inst, bone));
}

static bool pose_finite(const rig *r)
{
    const amx_mat34 *m = amx_skeleton_instance_model_matrices(r->inst);
    uint32_t n = amx_skeleton_bone_count(r->skeleton);
    for (uint32_t b = 0; b < n; b++)
        for (int e = 0; e < 12; e++)
            if (!isfinite(m[b].m[e]))
                return false;
    return true;
}

static amx_vec3 fv(dvec v) { return amx_vec3_make((float)v.x, (float)v.y, (float)v.z); }

static amx_ik_two_bone_job arm_job(rig *r, dvec target, dvec pole)
{
    amx_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    job.instance = r->inst;
    job.start_bone = UPPER;
    job.mid_bone = LOWER;
    job.end_bone = HAND;
    job.target = fv(target);
    job.pole = fv(pole);
    job.weight = 1.0f;
    return job;
}

/* A random unit vector. */
static dvec random_direction(uint64_t *rng)
{
    for (;;) {
        dvec v = {(double)amx_test_rand_float(rng, -1.0f, 1.0f), (double)amx_test_rand_float(rng, -1.0f, 1.0f),
                  (double)amx_test_rand_float(rng, -1.0f, 1.0f)};
        double l = dlen(v);
        if (l > 0.1 && l <= 1.0)
            return dscale(v, 1.0 / l);
    }
}

/* The lengths of the arm in model space (the shoulder's 1.2 scale included). */
static void arm_lengths(const rig *r, double *l1, double *l2)
{
    *l1 = ddist(joint_of(r, UPPER), joint_of(r, LOWER));
    *l2 = ddist(joint_of(r, LOWER), joint_of(r, HAND));
}

/* ---- two-bone ---- */

TEST(two_bone_reaches_targets)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    double l1, l2;
    arm_lengths(&r, &l1, &l2);
    CHECK_NEAR(l1, 1.2, 1e-5);
    CHECK_NEAR(l2, 0.96, 1e-5);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 200; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec a = joint_of(&r, UPPER);
        double d = (double)amx_test_rand_float(&rng, (float)(l1 - l2) + 0.02f, (float)(l1 + l2) - 0.02f);
        dvec target = dadd(a, dscale(random_direction(&rng), d));
        dvec pole = random_direction(&rng);
        amx_ik_two_bone_job job = arm_job(&r, target, pole);
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK_MSG(ddist(joint_of(&r, HAND), target) <= 1e-4, "case %d: hand %.7f from the target", i,
                  ddist(joint_of(&r, HAND), target));
        /* rigid bones, start joint fixed */
        CHECK_NEAR(ddist(joint_of(&r, UPPER), a), 0.0, 1e-5);
        CHECK_NEAR(ddist(joint_of(&r, UPPER), joint_of(&r, LOWER)), l1, 1e-4);
        CHECK_NEAR(ddist(joint_of(&r, LOWER), joint_of(&r, HAND)), l2, 1e-4);
        /* the elbow lies in the plane of (A, T, pole), on the pole's side */
        dvec u = dnorm(dsub(target, a)), m = dsub(joint_of(&r, LOWER), a);
        dvec pole_perp = dsub(pole, dscale(u, ddot(pole, u)));
        if (dlen(pole_perp) > 0.05) {
            dvec m_perp = dsub(m, dscale(u, ddot(m, u)));
            if (dlen(m_perp) > 1e-3) {
                CHECK(ddot(m_perp, pole_perp) > 0.0);
                CHECK_NEAR(dlen(dcross(dnorm(m_perp), dnorm(pole_perp))), 0.0, 1e-3);
            }
        }
    }
    rig_free(&r);
}

TEST(two_bone_unreachable_extends_toward_target)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    double l1, l2;
    arm_lengths(&r, &l1, &l2);
    uint64_t rng = amx_test_seed() ^ 77u;
    for (int i = 0; i < 50; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec a = joint_of(&r, UPPER);
        dvec u = random_direction(&rng);
        dvec target = dadd(a, dscale(u, (l1 + l2) * (1.05 + i * 0.1)));
        amx_ik_two_bone_job job = arm_job(&r, target, random_direction(&rng));
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        CHECK(!job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK(ddist(joint_of(&r, LOWER), dadd(a, dscale(u, l1))) <= 1e-4);
        CHECK(ddist(joint_of(&r, HAND), dadd(a, dscale(u, l1 + l2))) <= 1e-4);
    }
    rig_free(&r);
}

/* d' = d_a + (L - d_a)(1 - exp(-(d - d_a) / (L - d_a))), d_a = (1 - s) L. */
static double soft_distance(double d, double full, double s)
{
    double da = (1.0 - s) * full, ds = full - da;
    return d <= da ? d : da + ds * (1.0 - exp(-(d - da) / ds));
}

TEST(two_bone_soft_limit)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    double l1, l2;
    arm_lengths(&r, &l1, &l2);
    double full = l1 + l2;
    const double ratios[] = {0.5, 0.85, 0.89, 0.95, 1.0, 1.1, 2.0};
    double previous = 0.0;
    for (size_t i = 0; i < sizeof ratios / sizeof ratios[0]; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec a = joint_of(&r, UPPER), u = dnorm((dvec){0.3, -0.5, 0.8});
        dvec target = dadd(a, dscale(u, ratios[i] * full));
        amx_ik_two_bone_job job = arm_job(&r, target, (dvec){0, 0, 1});
        job.softness = 0.1f;
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        amx_skeleton_instance_compute(r.inst, NULL);
        double expect = soft_distance(ratios[i] * full, full, 0.1);
        dvec hand = joint_of(&r, HAND);
        CHECK_NEAR(ddist(hand, a), expect, 1e-4);
        CHECK(ddist(hand, dadd(a, dscale(u, expect))) <= 1e-4);
        CHECK(job.reached == (ratios[i] < 0.9));
        CHECK(ddist(hand, a) >= previous); /* monotonic, never past full extension */
        CHECK(ddist(hand, a) < full + 1e-5);
        previous = ddist(hand, a);
    }
    rig_free(&r);
}

TEST(two_bone_degenerate_inputs_stay_finite)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    double l1, l2;
    arm_lengths(&r, &l1, &l2);
    /* target at the start joint: folded to |l1 - l2| */
    dvec a = joint_of(&r, UPPER);
    amx_ik_two_bone_job job = arm_job(&r, a, (dvec){0, 0, 1});
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    CHECK(!job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    CHECK_NEAR(ddist(joint_of(&r, HAND), a), fabs(l1 - l2), 1e-4);

    /* pole along the start -> target axis: still reaches */
    amx_skeleton_instance_reset_pose(r.inst);
    amx_skeleton_instance_compute(r.inst, NULL);
    dvec target = dadd(a, (dvec){0.3, 0.9, -0.6});
    job = arm_job(&r, target, dsub(target, a));
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    CHECK(job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    CHECK(ddist(joint_of(&r, HAND), target) <= 1e-4);

    /* zero pole and zero-length target vector at once */
    job = arm_job(&r, joint_of(&r, UPPER), (dvec){0, 0, 0});
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    rig_free(&r);

    /* zero-length upper bone: the chain is one bone of length l2 */
    arm_rig(&r, 0.0f, false);
    a = joint_of(&r, UPPER);
    target = dadd(a, dscale(dnorm((dvec){1, 2, 3}), 0.96));
    job = arm_job(&r, target, (dvec){0, 1, 0});
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    CHECK(ddist(joint_of(&r, HAND), target) <= 1e-4);
    job = arm_job(&r, a, (dvec){0, 1, 0});
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    rig_free(&r);
}

TEST(two_bone_straight_chain_bends)
{
    rig r;
    arm_rig(&r, 1.0f, true);
    dvec a = joint_of(&r, UPPER);
    CHECK_NEAR(ddist(joint_of(&r, HAND), a), 2.16, 1e-5); /* straight at rest */
    const dvec poles[3] = {{0, 0, 1}, {0, 0, 0}, {1, 0, 0}};
    for (int i = 0; i < 3; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec target = dadd(a, (dvec){0.9, 0.8, 0.1});
        amx_ik_two_bone_job job = arm_job(&r, target, poles[i]);
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK(pose_finite(&r));
        CHECK_MSG(ddist(joint_of(&r, HAND), target) <= 1e-4, "pole %d: %g", i, ddist(joint_of(&r, HAND), target));
    }
    rig_free(&r);
}

TEST(two_bone_hinge_axis)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    uint64_t rng = amx_test_seed() ^ 5u;
    double l1, l2;
    arm_lengths(&r, &l1, &l2);
    for (int i = 0; i < 50; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        amx_quat before = rot_of(&r, LOWER);
        dvec a = joint_of(&r, UPPER);
        double d = (double)amx_test_rand_float(&rng, (float)(l1 - l2) + 0.05f, (float)(l1 + l2) - 0.05f);
        dvec target = dadd(a, dscale(random_direction(&rng), d));
        amx_ik_two_bone_job job = arm_job(&r, target, random_direction(&rng));
        job.mid_axis = amx_vec3_make(0.0f, 0.0f, 2.0f); /* the elbow's hinge: local z */
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK(ddist(joint_of(&r, HAND), target) <= 1e-4);
        /* R_before^-1 R_after turns about z only */
        amx_quat delta = amx_quat_mul(amx_quat_conjugate(before), rot_of(&r, LOWER));
        CHECK_NEAR(delta.x, 0.0, 1e-5);
        CHECK_NEAR(delta.y, 0.0, 1e-5);
    }
    rig_free(&r);
}

TEST(two_bone_weight)
{
    rig r, full;
    arm_rig(&r, 1.0f, false);
    arm_rig(&full, 1.0f, false);
    dvec a = joint_of(&r, UPPER), target = dadd(a, (dvec){0.5, 1.0, 0.4});
    amx_quat upper0 = rot_of(&r, UPPER), lower0 = rot_of(&r, LOWER);
    amx_mat34 hand0 = amx_skeleton_instance_model_matrices(r.inst)[HAND];

    amx_ik_two_bone_job job = arm_job(&r, target, (dvec){0, 0, 1});
    job.weight = 0.0f;
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    CHECK(job.reached);
    amx_quat upper1 = rot_of(&r, UPPER), lower1 = rot_of(&r, LOWER);
    CHECK(memcmp(&upper0, &upper1, sizeof upper0) == 0);
    CHECK(memcmp(&lower0, &lower1, sizeof lower0) == 0);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(amx_skeleton_instance_rebuilt_count(r.inst) == 0);
    CHECK(memcmp(&amx_skeleton_instance_model_matrices(r.inst)[HAND], &hand0, sizeof hand0) == 0);

    amx_ik_two_bone_job fj = arm_job(&full, target, (dvec){0, 0, 1});
    CHECK_RESULT(amx_ik_two_bone_run(&fj), AMX_OK);
    amx_skeleton_instance_compute(full.inst, NULL);
    CHECK(ddist(joint_of(&full, HAND), target) <= 1e-4);

    job.weight = 0.25f;
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    /* a quarter of the way along the arc from the animated to the solved rotation */
    double whole = quat_angle_between(upper0, rot_of(&full, UPPER));
    CHECK_NEAR(quat_angle_between(upper0, rot_of(&r, UPPER)), 0.25 * whole, 1e-4);
    CHECK_NEAR(quat_angle_between(rot_of(&r, UPPER), rot_of(&full, UPPER)), 0.75 * whole, 1e-4);
    whole = quat_angle_between(lower0, rot_of(&full, LOWER));
    CHECK_NEAR(quat_angle_between(lower0, rot_of(&r, LOWER)), 0.25 * whole, 1e-4);
    rig_free(&r);
    rig_free(&full);
}

TEST(two_bone_validation)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    amx_quat upper0 = rot_of(&r, UPPER);
    amx_ik_two_bone_job good = arm_job(&r, (dvec){0.5, 0.5, 1.5}, (dvec){0, 0, 1});
    CHECK_RESULT(amx_ik_two_bone_validate(&good), AMX_OK);
    CHECK_RESULT(amx_ik_two_bone_validate(NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_ik_two_bone_run(NULL), AMX_ERR_INVALID_ARGUMENT);
    struct {
        amx_ik_two_bone_job job;
        amx_result expected;
    } cases[16];
    int n = 0;
    for (int i = 0; i < 16; i++)
        cases[i].job = good;
    cases[n].job.instance = NULL, cases[n++].expected = AMX_ERR_INVALID_ARGUMENT;
    cases[n].job.start_bone = 99, cases[n++].expected = AMX_ERR_INDEX_RANGE;
    cases[n].job.end_bone = ARM_BONES, cases[n++].expected = AMX_ERR_INDEX_RANGE;
    cases[n].job.mid_bone = UPPER, cases[n++].expected = AMX_ERR_PARENT_ORDER;            /* mid == start */
    cases[n].job.start_bone = LOWER, cases[n].job.mid_bone = UPPER, cases[n++].expected = AMX_ERR_PARENT_ORDER;
    cases[n].job.end_bone = ROOT, cases[n++].expected = AMX_ERR_PARENT_ORDER;
    cases[n].job.target.y = NAN, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.pole.z = INFINITY, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.mid_axis.x = NAN, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.twist = NAN, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.softness = NAN, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.weight = INFINITY, cases[n++].expected = AMX_ERR_NON_FINITE;
    cases[n].job.softness = 1.5f, cases[n++].expected = AMX_ERR_VALUE_RANGE;
    cases[n].job.softness = -0.1f, cases[n++].expected = AMX_ERR_VALUE_RANGE;
    cases[n].job.weight = 1.01f, cases[n++].expected = AMX_ERR_INVALID_WEIGHT;
    cases[n].job.weight = -0.5f, cases[n++].expected = AMX_ERR_INVALID_WEIGHT;
    for (int i = 0; i < n; i++) {
        cases[i].job.reached = true; /* sentinel: outputs untouched on failure */
        CHECK_RESULT(amx_ik_two_bone_validate(&cases[i].job), cases[i].expected);
        CHECK_RESULT(amx_ik_two_bone_run(&cases[i].job), cases[i].expected);
        CHECK(cases[i].job.reached);
    }
    amx_quat upper1 = rot_of(&r, UPPER);
    CHECK(memcmp(&upper0, &upper1, sizeof upper0) == 0);
    /* Euler mode is not supported */
    CHECK_RESULT(amx_transform_set_mode(amx_skeleton_instance_bone(r.inst, LOWER), AMX_ROTATION_MODE_EULER,
                                        AMX_EULER_ORDER_XYZ),
                 AMX_OK);
    CHECK_RESULT(amx_ik_two_bone_run(&good), AMX_ERR_UNSUPPORTED);
    rig_free(&r);
}

/* Intermediate bones (a twist bone between upper and lower) ride along. */
TEST(two_bone_with_intermediate_bone)
{
    amx_bone_desc b[6];
    arm_bones(b, 1.0f, false);
    b[5] = b[HAND];
    b[HAND] = b[LOWER];
    b[LOWER].name = "UpperTwist";
    b[LOWER].pos = amx_vec3_make(0.5f, 0.0f, 0.0f);
    b[LOWER].rot = qaxis(1, 0, 0, 40);
    b[HAND].pos = amx_vec3_make(0.5f, 0.0f, 0.0f);
    b[5].parent = 4;
    rig r;
    rig_create(&r, b, 6);
    dvec a = joint_of(&r, UPPER), target = dadd(a, (dvec){-0.4, 0.9, 0.7});
    amx_ik_two_bone_job job = arm_job(&r, target, (dvec){0, 1, 0});
    job.mid_bone = 4;
    job.end_bone = 5;
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    CHECK(job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(ddist(joint_of(&r, 5), target) <= 1e-4);
    rig_free(&r);
}

/* Mixed pose -> compute -> IK -> compute, with the weight faded by a play list. */
TEST(two_bone_after_mixer_faded_by_playlist)
{
    rig r;
    arm_rig(&r, 1.0f, false);
    static const float times[2] = {0.0f, 1.0f};
    amx_quat keys[2] = {qaxis(0, 0, 1, 10), qaxis(0, 0, 1, 60)};
    amx_track_desc td;
    memset(&td, 0, sizeof td);
    td.kind = AMX_TRACK_KIND_LINEAR;
    td.type = AMX_TYPE_QUAT;
    td.key_count = 2;
    td.times = times;
    td.values.q = keys;
    amx_track *track = NULL;
    CHECK_RESULT(amx_track_create(&td, NULL, &track, NULL), AMX_OK);
    const char *names[1] = {"Lower.rotquat"};
    amx_animation_desc ad = {"wave", names, &track, 1, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_mixer *mixer = NULL;
    amx_mixer_desc md = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(r.inst, mixer, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_OK);

    amx_playlist fades;
    amx_playlist_init(&fades, NULL);
    CHECK_RESULT(amx_playlist_set_start_weight(&fades, 3, 0.0f, 0.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&fades, 3, 1.0f, 1.0), AMX_OK);
    CHECK_NEAR(amx_ik_playlist_weight(&fades, 3, -1.0), 0.0, 0.0);
    CHECK_NEAR(amx_ik_playlist_weight(&fades, 3, 0.5), 0.5, 1e-6);
    CHECK_NEAR(amx_ik_playlist_weight(&fades, 3, 2.0), 1.0, 0.0);
    CHECK_NEAR(amx_ik_playlist_weight(NULL, 3, 2.0), 0.0, 0.0);
    CHECK_NEAR(amx_ik_playlist_weight(&fades, 99, 2.0), 0.0, 0.0);

    dvec target = dadd(joint_of(&r, UPPER), (dvec){0.2, 1.1, 0.6});
    for (int frame = 0; frame <= 10; frame++) {
        double now = frame * 0.1;
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, (float)now), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec animated_hand = joint_of(&r, HAND);
        amx_ik_two_bone_job job = arm_job(&r, target, (dvec){0, 0, 1});
        job.weight = amx_ik_playlist_weight(&fades, 3, now);
        CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
        amx_skeleton_instance_compute(r.inst, NULL);
        if (frame == 0)
            CHECK(ddist(joint_of(&r, HAND), animated_hand) == 0.0);
        if (frame == 10)
            CHECK(ddist(joint_of(&r, HAND), target) <= 1e-4);
    }
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    rig_free(&r);
}

/* ---- aim ---- */

enum { A_ROOT, A_NECK, A_HEAD, AIM_BONES };

static void aim_rig(rig *r)
{
    static const char *const names[AIM_BONES] = {"Root", "Neck", "Head"};
    amx_bone_desc b[AIM_BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < AIM_BONES; i++) {
        b[i].name = names[i];
        b[i].parent = i - 1;
    }
    b[A_ROOT].rot = qaxis(0, 0, 1, -25);
    b[A_NECK].pos = amx_vec3_make(0.0f, 0.0f, 1.6f);
    b[A_NECK].rot = qaxis(1, 0, 0, 15);
    b[A_HEAD].pos = amx_vec3_make(0.0f, 0.0f, 0.1f);
    b[A_HEAD].rot = qaxis(0, 1, 0, 35);
    rig_create(r, b, AIM_BONES);
}

static amx_ik_aim_job head_job(rig *r, dvec target)
{
    amx_ik_aim_job job;
    memset(&job, 0, sizeof job);
    job.instance = r->inst;
    job.bone = A_HEAD;
    job.target = fv(target);
    job.forward = amx_vec3_make(0.0f, 1.0f, 0.0f);
    job.weight = 1.0f;
    return job;
}

/* Model-space direction of a bone-frame axis (after compute). */
static dvec model_axis(const rig *r, uint32_t bone, dvec axis)
{
    const amx_mat34 *m = &amx_skeleton_instance_model_matrices(r->inst)[bone];
    dvec v = {(double)m->m[0] * axis.x + (double)m->m[3] * axis.y + (double)m->m[6] * axis.z,
              (double)m->m[1] * axis.x + (double)m->m[4] * axis.y + (double)m->m[7] * axis.z,
              (double)m->m[2] * axis.x + (double)m->m[5] * axis.y + (double)m->m[8] * axis.z};
    return v;
}

static dvec model_point(const rig *r, uint32_t bone, dvec p)
{
    return dadd(joint_of(r, bone), model_axis(r, bone, p));
}

TEST(aim_points_forward_at_target_with_up_toward_pole)
{
    rig r;
    aim_rig(&r);
    uint64_t rng = amx_test_seed() ^ 11u;
    for (int i = 0; i < 200; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec j = joint_of(&r, A_HEAD);
        dvec target = dadd(j, dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.1f, 10.0f)));
        dvec pole = random_direction(&rng);
        amx_ik_aim_job job = head_job(&r, target);
        job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
        job.pole = fv(pole);
        CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec f = dnorm(model_axis(&r, A_HEAD, (dvec){0, 1, 0})), u = dnorm(dsub(target, j));
        CHECK_MSG(dlen(dcross(f, u)) <= 1e-4 && ddot(f, u) > 0.0, "case %d: forward off by %g", i, dlen(dcross(f, u)));
        /* up lies in the plane of (u, pole), on the pole's side */
        dvec up = model_axis(&r, A_HEAD, (dvec){0, 0, 1});
        dvec pp = dsub(pole, dscale(u, ddot(pole, u)));
        if (dlen(pp) > 0.05) {
            CHECK(ddot(up, pp) > 0.0);
            CHECK_NEAR(ddot(dcross(up, pp), u), 0.0, 1e-4);
        }
    }
    rig_free(&r);
}

TEST(aim_with_offset_puts_target_on_the_ray)
{
    rig r;
    aim_rig(&r);
    uint64_t rng = amx_test_seed() ^ 13u;
    dvec offset = {0.03, 0.1, 0.08}, forward = dnorm((dvec){0.2, 1.0, 0.1});
    for (int i = 0; i < 100; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec target = dadd(joint_of(&r, A_HEAD), dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.5f, 5.0f)));
        amx_ik_aim_job job = head_job(&r, target);
        job.offset = fv(offset);
        job.forward = fv(dscale(forward, 3.0));
        CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec o = model_point(&r, A_HEAD, offset), f = dnorm(model_axis(&r, A_HEAD, forward));
        dvec to = dsub(target, o);
        double along = ddot(to, f);
        CHECK(along > 0.0);
        CHECK_MSG(dlen(dsub(to, dscale(f, along))) <= 1e-4, "case %d: target %g off the ray", i,
                  dlen(dsub(to, dscale(f, along))));
    }
    rig_free(&r);
}

TEST(aim_degenerate_and_weight)
{
    rig r;
    aim_rig(&r);
    amx_quat head0 = rot_of(&r, A_HEAD);
    /* target at the joint: nothing changes */
    amx_ik_aim_job job = head_job(&r, joint_of(&r, A_HEAD));
    job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
    CHECK(!job.reached);
    amx_quat head1 = rot_of(&r, A_HEAD);
    CHECK(memcmp(&head0, &head1, sizeof head0) == 0);
    /* pole along the aim direction: aims, finite */
    dvec target = dadd(joint_of(&r, A_HEAD), (dvec){0, 0, 2});
    job = head_job(&r, target);
    job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.pole = amx_vec3_make(0.0f, 0.0f, 5.0f);
    CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    CHECK(dlen(dcross(dnorm(model_axis(&r, A_HEAD, (dvec){0, 1, 0})), (dvec){0, 0, 1})) <= 1e-4);
    /* target inside the offset's circle: not reached, finite */
    amx_skeleton_instance_reset_pose(r.inst);
    amx_skeleton_instance_compute(r.inst, NULL);
    job = head_job(&r, dadd(joint_of(&r, A_HEAD), (dvec){0.01, 0, 0}));
    job.offset = amx_vec3_make(0.0f, 0.0f, 0.5f);
    CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
    CHECK(!job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    /* weight 0 leaves the pose as it was */
    amx_skeleton_instance_reset_pose(r.inst);
    amx_skeleton_instance_compute(r.inst, NULL);
    head0 = rot_of(&r, A_HEAD);
    job = head_job(&r, (dvec){3, 1, 2});
    job.weight = 0.0f;
    CHECK_RESULT(amx_ik_aim_run(&job), AMX_OK);
    head1 = rot_of(&r, A_HEAD);
    CHECK(memcmp(&head0, &head1, sizeof head0) == 0);
    rig_free(&r);
}

TEST(aim_validation)
{
    rig r;
    aim_rig(&r);
    amx_ik_aim_job good = head_job(&r, (dvec){1, 2, 3});
    CHECK_RESULT(amx_ik_aim_validate(&good), AMX_OK);
    CHECK_RESULT(amx_ik_aim_validate(NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_ik_aim_job j;
    j = good, j.instance = NULL;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_INVALID_ARGUMENT);
    j = good, j.bone = AIM_BONES;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_INDEX_RANGE);
    j = good, j.target.x = NAN;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_NON_FINITE);
    j = good, j.offset.z = INFINITY;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_NON_FINITE);
    j = good, j.up.y = NAN;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_NON_FINITE);
    j = good, j.twist = NAN;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_NON_FINITE);
    j = good, j.forward = amx_vec3_make(0.0f, 0.0f, 0.0f);
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_VALUE_RANGE);
    j = good, j.weight = 2.0f, j.reached = true;
    CHECK_RESULT(amx_ik_aim_run(&j), AMX_ERR_INVALID_WEIGHT);
    CHECK(j.reached);
    rig_free(&r);
}

/* ---- chain ---- */

#define CHAIN_BONES 6

/* Base -> B1 .. B5, each 0.5 long along its x, bent 20 deg about z and 10 about y. */
static void chain_rig(rig *r, bool zero_length_bone)
{
    static const char *const names[CHAIN_BONES] = {"Base", "B1", "B2", "B3", "B4", "B5"};
    amx_bone_desc b[CHAIN_BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < CHAIN_BONES; i++) {
        b[i].name = names[i];
        b[i].parent = i - 1;
        if (i > 0) {
            b[i].pos = amx_vec3_make(i == 1 ? 0.0f : 0.5f, 0.0f, i == 1 ? 1.0f : 0.0f);
            b[i].rot = amx_quat_mul(qaxis(0, 0, 1, 20), qaxis(0, 1, 0, 10));
        }
    }
    if (zero_length_bone)
        b[3].pos = amx_vec3_make(0.0f, 0.0f, 0.0f);
    rig_create(r, b, CHAIN_BONES);
}

static const uint32_t chain_ids[5] = {1, 2, 3, 4, 5};

static amx_ik_chain_job chain_job(rig *r, dvec target)
{
    amx_ik_chain_job job;
    memset(&job, 0, sizeof job);
    job.instance = r->inst;
    job.bones = chain_ids;
    job.bone_count = 5;
    job.target = fv(target);
    job.iterations = 500;
    job.weight = 1.0f;
    return job;
}

TEST(chain_reaches_targets)
{
    rig r;
    chain_rig(&r, false);
    uint64_t rng = amx_test_seed() ^ 17u;
    int reached = 0;
    for (int i = 0; i < 100; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec a = joint_of(&r, 1);
        dvec target = dadd(a, dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.3f, 1.9f)));
        amx_ik_chain_job job = chain_job(&r, target);
        CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
        reached += job.reached;
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK(pose_finite(&r));
        CHECK_NEAR(ddist(joint_of(&r, 5), target), (double)job.distance, 1e-4);
        if (job.reached)
            CHECK_MSG(ddist(joint_of(&r, 5), target) <= 1e-4, "case %d: %g", i, ddist(joint_of(&r, 5), target));
        for (int k = 2; k <= 5; k++)
            CHECK_NEAR(ddist(joint_of(&r, (uint32_t)k), joint_of(&r, (uint32_t)k - 1)), 0.5, 1e-4);
    }
    CHECK_MSG(reached == 100, "reached %d of 100 reachable targets", reached);
    rig_free(&r);
}

TEST(chain_unreachable_points_at_target)
{
    rig r;
    chain_rig(&r, false);
    uint64_t rng = amx_test_seed() ^ 19u;
    for (int i = 0; i < 20; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec a = joint_of(&r, 1), u = random_direction(&rng);
        amx_ik_chain_job job = chain_job(&r, dadd(a, dscale(u, 4.0)));
        job.iterations = 200;
        CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
        CHECK(!job.reached);
        amx_skeleton_instance_compute(r.inst, NULL);
        for (uint32_t k = 2; k <= 5; k++)
            CHECK_MSG(ddist(joint_of(&r, k), dadd(a, dscale(u, 0.5 * (k - 1)))) <= 1e-3, "case %d joint %u: %g", i,
                      (unsigned)k, ddist(joint_of(&r, k), dadd(a, dscale(u, 0.5 * (k - 1)))));
    }
    rig_free(&r);
}

/* d = R_rest^-1 R with w >= 0. */
static amx_quat rest_relative(const rig *r, uint32_t bone)
{
    amx_bone_desc b;
    amx_skeleton_bone(r->skeleton, bone, &b);
    amx_quat d = amx_quat_normalize(amx_quat_mul(amx_quat_conjugate(b.rot), rot_of(r, bone)));
    return d.w < 0.0f ? amx_quat_make(-d.x, -d.y, -d.z, -d.w) : d;
}

TEST(chain_respects_limits)
{
    rig r;
    chain_rig(&r, false);
    amx_ik_joint_limit limits[4];
    memset(limits, 0, sizeof limits);
    limits[0].type = AMX_IK_LIMIT_CONE;
    limits[0].max_angle = 0.6f;
    limits[1].type = AMX_IK_LIMIT_HINGE;
    limits[1].axis = amx_vec3_make(0.0f, 0.0f, 3.0f);
    limits[1].min_angle = -0.2f;
    limits[1].max_angle = 0.9f;
    limits[2].type = AMX_IK_LIMIT_HINGE;
    limits[2].axis = amx_vec3_make(0.0f, 1.0f, 0.0f);
    limits[2].min_angle = 0.0f;
    limits[2].max_angle = 0.5f;
    limits[3].type = AMX_IK_LIMIT_CONE;
    limits[3].max_angle = 0.3f;
    uint64_t rng = amx_test_seed() ^ 23u;
    for (int i = 0; i < 100; i++) {
        amx_skeleton_instance_reset_pose(r.inst);
        amx_skeleton_instance_compute(r.inst, NULL);
        dvec target = dadd(joint_of(&r, 1), dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.3f, 2.5f)));
        amx_ik_chain_job job = chain_job(&r, target);
        job.limits = limits;
        CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
        amx_skeleton_instance_compute(r.inst, NULL);
        CHECK(pose_finite(&r));
        amx_quat d1 = rest_relative(&r, 1), d2 = rest_relative(&r, 2), d3 = rest_relative(&r, 3),
                 d4 = rest_relative(&r, 4);
        CHECK(2.0 * acos(fmin(1.0, (double)d1.w)) <= 0.6 + 1e-4);
        CHECK_NEAR(d2.x, 0.0, 1e-5);
        CHECK_NEAR(d2.y, 0.0, 1e-5);
        double t2 = 2.0 * atan2((double)d2.z, (double)d2.w);
        CHECK(t2 >= -0.2 - 1e-4 && t2 <= 0.9 + 1e-4);
        CHECK_NEAR(d3.x, 0.0, 1e-5);
        CHECK_NEAR(d3.z, 0.0, 1e-5);
        double t3 = 2.0 * atan2((double)d3.y, (double)d3.w);
        CHECK(t3 >= -1e-4 && t3 <= 0.5 + 1e-4);
        CHECK(2.0 * acos(fmin(1.0, (double)d4.w)) <= 0.3 + 1e-4);
        if (job.reached)
            CHECK(ddist(joint_of(&r, 5), target) <= 1e-4);
    }
    /* a reachable target inside the limits is still met */
    amx_skeleton_instance_reset_pose(r.inst);
    amx_skeleton_instance_compute(r.inst, NULL);
    dvec target = joint_of(&r, 5);
    amx_ik_chain_job job = chain_job(&r, dadd(target, (dvec){0.0, 0.05, -0.05}));
    job.limits = limits;
    job.iterations = 400; /* CCD is slow while a joint sits at its limit */
    CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
    CHECK(job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(ddist(joint_of(&r, 5), dadd(target, (dvec){0.0, 0.05, -0.05})) <= 1e-4);
    rig_free(&r);
}

TEST(chain_degenerate_and_weight)
{
    rig r;
    chain_rig(&r, true);
    dvec a = joint_of(&r, 1);
    amx_ik_chain_job job = chain_job(&r, a); /* target at the root joint */
    CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    job = chain_job(&r, dadd(a, (dvec){0.3, 0.4, 0.5}));
    CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
    CHECK(job.reached);
    amx_skeleton_instance_compute(r.inst, NULL);
    CHECK(pose_finite(&r));
    CHECK(ddist(joint_of(&r, 5), dadd(a, (dvec){0.3, 0.4, 0.5})) <= 1e-4);
    rig_free(&r);

    chain_rig(&r, false);
    amx_quat before[6], after[6];
    for (uint32_t k = 0; k < 6; k++)
        before[k] = rot_of(&r, k);
    job = chain_job(&r, (dvec){1, 1, 1});
    job.weight = 0.0f;
    CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
    for (uint32_t k = 0; k < 6; k++)
        after[k] = rot_of(&r, k);
    CHECK(memcmp(before, after, sizeof before) == 0);
    /* default iterations and tolerance */
    job.weight = 1.0f;
    job.iterations = 0;
    CHECK_RESULT(amx_ik_chain_run(&job), AMX_OK);
    CHECK(job.iterations_used <= AMX_IK_CHAIN_DEFAULT_ITERATIONS);
    rig_free(&r);
}

TEST(chain_validation)
{
    rig r;
    chain_rig(&r, false);
    amx_ik_chain_job good = chain_job(&r, (dvec){1, 0, 1});
    CHECK_RESULT(amx_ik_chain_validate(&good), AMX_OK);
    amx_ik_joint_limit limits[4];
    memset(limits, 0, sizeof limits);
    uint32_t bad_order[3] = {2, 1, 3}, bad_index[2] = {1, 42}, long_chain[AMX_IK_CHAIN_MAX_BONES + 1];
    memset(long_chain, 0, sizeof long_chain);
    amx_ik_chain_job j;
    CHECK_RESULT(amx_ik_chain_validate(NULL), AMX_ERR_INVALID_ARGUMENT);
    j = good, j.bones = NULL;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INVALID_ARGUMENT);
    j = good, j.bone_count = 1;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INVALID_ARGUMENT);
    j = good, j.bones = long_chain, j.bone_count = AMX_IK_CHAIN_MAX_BONES + 1;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_LIMIT);
    /* a huge count with a short limits array: refused before the limits are read (ASan checks) */
    amx_ik_joint_limit few[1] = {{AMX_IK_LIMIT_CONE, {0.0f, 0.0f, 0.0f}, 0.0f, 1.0f}};
    j = good, j.bones = long_chain, j.bone_count = UINT32_MAX, j.limits = few;
    CHECK_RESULT(amx_ik_chain_validate(&j), AMX_ERR_LIMIT);
    j = good, j.bones = bad_index, j.bone_count = 2;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INDEX_RANGE);
    j = good, j.bones = bad_order, j.bone_count = 3;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_PARENT_ORDER);
    j = good, j.target.z = NAN;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_NON_FINITE);
    j = good, j.tolerance = -1.0f;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_VALUE_RANGE);
    j = good, j.weight = -0.1f;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INVALID_WEIGHT);
    j = good, j.limits = limits;
    limits[2].type = AMX_IK_LIMIT_TYPE_COUNT;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INVALID_ARGUMENT);
    limits[2].type = AMX_IK_LIMIT_CONE, limits[2].max_angle = 4.0f;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_VALUE_RANGE);
    limits[2].max_angle = NAN;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_NON_FINITE);
    limits[2].type = AMX_IK_LIMIT_HINGE, limits[2].max_angle = 0.5f, limits[2].min_angle = 0.0f;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_VALUE_RANGE); /* zero axis */
    limits[2].axis = amx_vec3_make(1.0f, 0.0f, 0.0f), limits[2].min_angle = 0.6f;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_VALUE_RANGE); /* min > max */
    limits[2].min_angle = -0.6f;
    j.reached = true, j.iterations_used = 777;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_OK);
    CHECK(j.iterations_used != 777);
    j.weight = 5.0f, j.iterations_used = 777;
    CHECK_RESULT(amx_ik_chain_run(&j), AMX_ERR_INVALID_WEIGHT);
    CHECK(j.iterations_used == 777);
    rig_free(&r);
}

/* LOD-disabled bones: nothing written. */
TEST(ik_skips_lod_disabled_bones)
{
    amx_bone_desc b[ARM_BONES];
    arm_bones(b, 1.0f, false);
    b[HAND].lod_distance = 10.0f;
    rig r;
    rig_create(&r, b, ARM_BONES);
    CHECK_RESULT(amx_skeleton_instance_set_distance(r.inst, 20.0f), AMX_OK);
    amx_skeleton_instance_compute(r.inst, NULL);
    amx_quat upper0 = rot_of(&r, UPPER);
    amx_ik_two_bone_job job = arm_job(&r, (dvec){0.5, 0.5, 1.0}, (dvec){0, 0, 1});
    job.reached = true;
    CHECK_RESULT(amx_ik_two_bone_run(&job), AMX_OK);
    CHECK(!job.reached);
    amx_quat upper1 = rot_of(&r, UPPER);
    CHECK(memcmp(&upper0, &upper1, sizeof upper0) == 0);
    rig_free(&r);
}

TEST_MAIN(TEST_ENTRY(two_bone_reaches_targets), TEST_ENTRY(two_bone_unreachable_extends_toward_target),
          TEST_ENTRY(two_bone_soft_limit), TEST_ENTRY(two_bone_degenerate_inputs_stay_finite),
          TEST_ENTRY(two_bone_straight_chain_bends), TEST_ENTRY(two_bone_hinge_axis), TEST_ENTRY(two_bone_weight),
          TEST_ENTRY(two_bone_validation), TEST_ENTRY(two_bone_with_intermediate_bone),
          TEST_ENTRY(two_bone_after_mixer_faded_by_playlist),
          TEST_ENTRY(aim_points_forward_at_target_with_up_toward_pole),
          TEST_ENTRY(aim_with_offset_puts_target_on_the_ray), TEST_ENTRY(aim_degenerate_and_weight),
          TEST_ENTRY(aim_validation), TEST_ENTRY(chain_reaches_targets), TEST_ENTRY(chain_unreachable_points_at_target),
          TEST_ENTRY(chain_respects_limits), TEST_ENTRY(chain_degenerate_and_weight), TEST_ENTRY(chain_validation),
          TEST_ENTRY(ik_skips_lod_disabled_bones))
