/* IK jobs, pose form (ik.h): two-bone, aim and chain on an amx_pose and its
 * model matrices. Expectations are computed here independently of the
 * solvers: distances and directions in double from model matrices recomputed
 * from scratch with amx_pose_to_model (not the job's own matrices), the
 * sub-tree the job recomputed compared bit for bit with that full pass, and
 * the instance form run on the same pose as the reference of "one core". */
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
static double dlen(dvec a) { return sqrt(ddot(a, a)); }
static double ddist(dvec a, dvec b) { return dlen(dsub(a, b)); }
static dvec dnorm(dvec a) { return dscale(a, 1.0 / dlen(a)); }
static amx_vec3 fv(dvec v) { return amx_vec3_make((float)v.x, (float)v.y, (float)v.z); }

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

static amx_quat random_rotation(uint64_t *rng, double max_deg)
{
    dvec a = random_direction(rng);
    return qaxis(a.x, a.y, a.z, (double)amx_test_rand_float(rng, -(float)max_deg, (float)max_deg));
}

/* ---- fixture: the arm of test_ik.c, with a finger below the hand (a pivot,
 * no scale inheritance, the hand scaled per axis) and a second branch off
 * the shoulder (not below the chain) ---- */

enum { ROOT, SHOULDER, UPPER, LOWER, HAND, OTHER, FINGER, BONES };

typedef struct prig {
    amx_skeleton *skeleton;
    amx_pose *pose;
    amx_mat34 model[BONES];
} prig;

static void prig_open(prig *r)
{
    static const char *const names[BONES] = {"Root", "Shoulder", "Upper", "Lower", "Hand", "Other", "Finger"};
    static const int32_t parents[BONES] = {-1, ROOT, SHOULDER, UPPER, LOWER, SHOULDER, HAND};
    amx_bone_desc b[BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < BONES; i++) {
        b[i].name = names[i];
        b[i].parent = parents[i];
    }
    b[ROOT].rot = qaxis(0, 0, 1, 30);
    b[SHOULDER].pos = amx_vec3_make(0.0f, 0.0f, 1.5f);
    b[SHOULDER].rot = qaxis(1, 0, 0, 20);
    b[SHOULDER].scale = amx_vec3_make(1.2f, 1.2f, 1.2f);
    b[UPPER].pos = amx_vec3_make(0.2f, 0.0f, 0.0f);
    b[UPPER].rot = qaxis(0, 1, 0, -10);
    b[LOWER].pos = amx_vec3_make(1.0f, 0.0f, 0.0f);
    b[LOWER].rot = qaxis(0, 0, 1, 30);
    b[HAND].pos = amx_vec3_make(0.8f, 0.0f, 0.0f);
    b[OTHER].pos = amx_vec3_make(-0.2f, 0.1f, 0.0f);
    b[HAND].scale = amx_vec3_make(1.1f, 0.9f, 1.0f); /* per axis: the finger's frame is scaled */
    b[FINGER].pos = amx_vec3_make(0.1f, 0.05f, 0.0f);
    b[FINGER].pivot = amx_vec3_make(0.02f, 0.0f, 0.01f);
    b[FINGER].no_inherit_scale = true; /* the sub-tree recompute's other formula */
    memset(r, 0, sizeof *r);
    amx_error err;
    amx_result res = amx_skeleton_create(b, BONES, NULL, &r->skeleton, &err);
    CHECK_MSG(res == AMX_OK, "skeleton: %s", res == AMX_OK ? "" : err.message);
    CHECK_RESULT(amx_pose_create(BONES, r->skeleton, NULL, &r->pose), AMX_OK);
    amx_pose_to_model(r->skeleton, r->pose, r->model);
}

static void prig_close(prig *r)
{
    amx_pose_free(r->pose);
    amx_skeleton_free(r->skeleton);
}

/* Rest pose with the chain's rotations turned at random (an "animated" pose), matrices current. */
static void prig_animate(prig *r, uint64_t *rng, double max_deg)
{
    amx_pose_set_rest(r->pose, r->skeleton);
    for (uint32_t b = UPPER; b < BONES; b++)
        r->pose->rotations[b] = amx_quat_mul(r->pose->rotations[b], random_rotation(rng, max_deg));
    amx_pose_to_model(r->skeleton, r->pose, r->model);
}

/* A fresh, full amx_pose_to_model of the pose: the independent reference. */
static void full_model(const prig *r, amx_mat34 out[BONES]) { amx_pose_to_model(r->skeleton, r->pose, out); }

static dvec joint(const amx_mat34 *m, uint32_t bone)
{
    return (dvec){(double)m[bone].m[9], (double)m[bone].m[10], (double)m[bone].m[11]};
}

static bool model_equal(const amx_mat34 *a, const amx_mat34 *b, uint32_t count)
{
    return memcmp(a, b, sizeof(amx_mat34) * count) == 0;
}

static amx_ik_two_bone_pose_job arm_job(prig *r, dvec target, dvec pole)
{
    amx_ik_two_bone_pose_job job;
    memset(&job, 0, sizeof job);
    job.skeleton = r->skeleton;
    job.pose = r->pose;
    job.model = r->model;
    job.start_bone = UPPER;
    job.mid_bone = LOWER;
    job.end_bone = HAND;
    job.target = fv(target);
    job.pole = fv(pole);
    job.weight = 1.0f;
    return job;
}

/* ---- two-bone ---- */

TEST(two_bone_pose_reaches_targets)
{
    prig r;
    prig_open(&r);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 300; i++) {
        prig_animate(&r, &rng, 40.0);
        dvec a = joint(r.model, UPPER);
        double l1 = ddist(a, joint(r.model, LOWER)), l2 = ddist(joint(r.model, LOWER), joint(r.model, HAND));
        double d = (double)amx_test_rand_float(&rng, (float)fabs(l1 - l2) + 0.02f, (float)(l1 + l2) - 0.02f);
        dvec target = dadd(a, dscale(random_direction(&rng), d));
        amx_ik_two_bone_pose_job job = arm_job(&r, target, random_direction(&rng));
        job.softness = i % 3 == 0 ? 0.0f : 0.001f; /* the soft zone starts beyond these targets */
        amx_mat34 before[BONES];
        memcpy(before, r.model, sizeof before);
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK_MSG(ddist(joint(ref, HAND), target) <= 1e-4, "case %d: hand %.7f from the target", i,
                  ddist(joint(ref, HAND), target));
        CHECK_NEAR(ddist(joint(ref, UPPER), a), 0.0, 1e-6);
        CHECK_NEAR(ddist(joint(ref, UPPER), joint(ref, LOWER)), l1, 1e-4);
        CHECK_NEAR(ddist(joint(ref, LOWER), joint(ref, HAND)), l2, 1e-4);
        /* the sub-tree recomputed equals a full pass bit for bit; the rest untouched */
        CHECK_MSG(model_equal(r.model, ref, BONES), "case %d: sub-tree matrices differ from amx_pose_to_model", i);
        CHECK(model_equal(&r.model[ROOT], &before[ROOT], 2) && model_equal(&r.model[OTHER], &before[OTHER], 1));
        for (uint32_t b = 0; b < BONES; b++)
            CHECK_NEAR(qdot(r.pose->rotations[b], r.pose->rotations[b]), 1.0, 1e-5);
    }
    prig_close(&r);
}

TEST(two_bone_pose_unreachable_and_soft)
{
    prig r;
    prig_open(&r);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 100; i++) {
        prig_animate(&r, &rng, 30.0);
        dvec a = joint(r.model, UPPER);
        double l1 = ddist(a, joint(r.model, LOWER)), l2 = ddist(joint(r.model, LOWER), joint(r.model, HAND));
        dvec dir = random_direction(&rng);
        double d = (l1 + l2) * (double)amx_test_rand_float(&rng, 1.05f, 2.0f);
        amx_ik_two_bone_pose_job job = arm_job(&r, dadd(a, dscale(dir, d)), random_direction(&rng));
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        CHECK(!job.reached);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        /* fully extended along A -> T */
        dvec hand = joint(ref, HAND);
        CHECK_NEAR(ddist(hand, a), l1 + l2, 1e-4);
        CHECK_NEAR(ddot(dnorm(dsub(hand, a)), dir), 1.0, 1e-5);
        CHECK(model_equal(r.model, ref, BONES));
    }
    /* soft limit: d' = d_a + (L - d_a)(1 - exp(-(d - d_a) / (L - d_a))) */
    for (int i = 0; i < 50; i++) {
        prig_animate(&r, &rng, 30.0);
        dvec a = joint(r.model, UPPER);
        double l1 = ddist(a, joint(r.model, LOWER)), l2 = ddist(joint(r.model, LOWER), joint(r.model, HAND));
        double full = l1 + l2, s = 0.2, da = (1.0 - s) * full;
        double d = full * (double)amx_test_rand_float(&rng, 0.85f, 1.3f);
        double expect = d <= da ? d : da + (full - da) * (1.0 - exp(-(d - da) / (full - da)));
        amx_ik_two_bone_pose_job job = arm_job(&r, dadd(a, dscale(random_direction(&rng), d)), random_direction(&rng));
        job.softness = (float)s;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK_NEAR(ddist(joint(ref, HAND), a), expect, 2e-4);
        CHECK(job.reached == (d <= da));
    }
    prig_close(&r);
}

TEST(two_bone_pose_weight)
{
    prig r;
    prig_open(&r);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 50; i++) {
        prig_animate(&r, &rng, 30.0);
        amx_quat rot[BONES];
        amx_mat34 model[BONES];
        memcpy(rot, r.pose->rotations, sizeof rot);
        memcpy(model, r.model, sizeof model);
        dvec a = joint(r.model, UPPER);
        amx_ik_two_bone_pose_job job = arm_job(&r, dadd(a, dscale(random_direction(&rng), 1.5)), random_direction(&rng));
        /* weight 0: pose and matrices bit for bit unchanged, reached still reported */
        job.weight = 0.0f;
        job.reached = false;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        CHECK(job.reached);
        CHECK(memcmp(rot, r.pose->rotations, sizeof rot) == 0);
        CHECK(model_equal(model, r.model, BONES));
        /* weight w: R = slerp(R_animated, R_solved, w) */
        job.weight = 1.0f;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        amx_quat solved[2] = {r.pose->rotations[UPPER], r.pose->rotations[LOWER]};
        memcpy(r.pose->rotations, rot, sizeof rot);
        memcpy(r.model, model, sizeof model);
        float w = amx_test_rand_float(&rng, 0.05f, 0.95f);
        job.weight = w;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        for (int k = 0; k < 2; k++) {
            uint32_t b = k == 0 ? UPPER : LOWER;
            double total = quat_angle_between(rot[b], solved[k]);
            CHECK_NEAR(quat_angle_between(rot[b], r.pose->rotations[b]), (double)w * total, 1e-4);
            CHECK_NEAR(quat_angle_between(r.pose->rotations[b], solved[k]), (1.0 - (double)w) * total, 1e-4);
        }
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK(model_equal(r.model, ref, BONES));
    }
    prig_close(&r);
}

/* The pose form and the instance form are one solver: on the same animated
 * rotations and the same model matrices they write the same rotations, bit
 * for bit; on the pose's own matrices (amx_pose_to_model, which rounds
 * differently from amx_skeleton_instance_compute) within rounding. */
TEST(two_bone_pose_agrees_with_instance_form)
{
    prig r;
    prig_open(&r);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    uint64_t rng = amx_test_seed();
    double worst = 0.0;
    for (int i = 0; i < 200; i++) {
        prig_animate(&r, &rng, 40.0);
        for (uint32_t b = 0; b < BONES; b++)
            CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, b), r.pose->rotations[b]), AMX_OK);
        amx_skeleton_instance_compute(inst, NULL);
        dvec a = joint(r.model, UPPER);
        dvec target = dadd(a, dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.3f, 2.6f)));
        dvec pole = random_direction(&rng);
        amx_ik_two_bone_job ij;
        memset(&ij, 0, sizeof ij);
        ij.instance = inst, ij.start_bone = UPPER, ij.mid_bone = LOWER, ij.end_bone = HAND;
        ij.target = fv(target), ij.pole = fv(pole), ij.softness = 0.1f, ij.weight = i % 4 == 0 ? 0.6f : 1.0f;
        if (i % 5 == 0)
            ij.mid_axis = amx_vec3_make(0.0f, 0.0f, 1.0f);
        ij.twist = i % 7 == 0 ? 0.3f : 0.0f;

        /* same matrices: bit-identical */
        amx_quat rot[BONES];
        memcpy(rot, r.pose->rotations, sizeof rot);
        amx_mat34 inst_model[BONES];
        memcpy(inst_model, amx_skeleton_instance_model_matrices(inst), sizeof inst_model);
        amx_ik_two_bone_pose_job pj = arm_job(&r, target, pole);
        pj.model = inst_model, pj.softness = ij.softness, pj.weight = ij.weight, pj.mid_axis = ij.mid_axis;
        pj.twist = ij.twist, pj.flags = AMX_IK_POSE_KEEP_MODEL;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&pj), AMX_OK);
        CHECK_RESULT(amx_ik_two_bone_run(&ij), AMX_OK);
        CHECK(pj.reached == ij.reached);
        for (uint32_t b = UPPER; b <= LOWER; b++) {
            amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, b));
            CHECK_MSG(memcmp(&q, &r.pose->rotations[b], sizeof q) == 0, "case %d bone %u: forms differ", i, b);
        }
        /* the pose's own matrices: within rounding */
        memcpy(r.pose->rotations, rot, sizeof rot);
        pj.model = r.model, pj.flags = 0;
        CHECK_RESULT(amx_ik_two_bone_pose_run(&pj), AMX_OK);
        for (uint32_t b = UPPER; b <= LOWER; b++) {
            amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, b));
            double e = quat_angle_between(q, r.pose->rotations[b]);
            worst = e > worst ? e : worst;
        }
    }
    CHECK_MSG(worst < 1e-3, "pose form vs instance form: %.3g rad", worst);
    amx_skeleton_instance_free(inst);
    prig_close(&r);
}

/* A two-bone job after a pose character: its blended pose and matrices in,
 * the corrected pose and matrices out. */
TEST(two_bone_pose_after_pose_character)
{
    prig r;
    prig_open(&r);
    float times[2] = {0.0f, 1.0f};
    amx_quat upper[2] = {qaxis(0, 1, 0, -10), qaxis(0, 0.6, 0.8, 35)};
    amx_quat lower[2] = {qaxis(0, 0, 1, 30), qaxis(0, 0, 1, 70)};
    amx_track *tracks[2] = {NULL, NULL};
    for (int k = 0; k < 2; k++) {
        amx_track_desc d;
        memset(&d, 0, sizeof d);
        d.kind = AMX_TRACK_KIND_LINEAR, d.type = AMX_TYPE_QUAT, d.key_count = 2, d.times = times;
        d.values.q = k == 0 ? upper : lower;
        CHECK_RESULT(amx_track_create(&d, NULL, &tracks[k], NULL), AMX_OK);
    }
    const char *names[2] = {"Upper.rotquat", "Lower.rotquat"};
    amx_animation_desc ad = {"reach", names, tracks, 2, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_pose_clip *clip = NULL;
    CHECK_RESULT(amx_pose_clip_create(r.skeleton, anim, NULL, NULL, &clip, NULL), AMX_OK);
    const amx_pose_clip *clips[1] = {clip};
    amx_pose_character_desc cd = {r.skeleton, 1, clips};
    amx_pose_character *ch = NULL;
    amx_pose_workspace *ws = NULL;
    CHECK_RESULT(amx_pose_character_create(&cd, NULL, &ch), AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(BONES, NULL, &ws), AMX_OK);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 20; i++) {
        CHECK_RESULT(amx_pose_character_set_layer(ch, 0, 0.05f * (float)i, 1.0f, NULL), AMX_OK);
        amx_pose_character_evaluate(ch, ws);
        const amx_pose *blended = amx_pose_workspace_pose(ws);
        memcpy(r.pose->translations, blended->translations, sizeof(amx_vec3) * BONES);
        memcpy(r.pose->rotations, blended->rotations, sizeof(amx_quat) * BONES);
        memcpy(r.pose->scales, blended->scales, sizeof(amx_vec3) * BONES);
        memcpy(r.model, amx_pose_character_model(ch), sizeof r.model);
        dvec a = joint(r.model, UPPER);
        dvec target = dadd(a, dscale(random_direction(&rng), 1.4));
        amx_ik_two_bone_pose_job job = arm_job(&r, target, random_direction(&rng));
        CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK_NEAR(ddist(joint(ref, HAND), target), 0.0, 1e-4);
        CHECK(model_equal(r.model, ref, BONES));
    }
    amx_pose_workspace_free(ws);
    amx_pose_character_free(ch);
    amx_pose_clip_free(clip);
    amx_animation_free(anim); /* with its tracks */
    prig_close(&r);
}

/* ---- aim ---- */

static amx_ik_aim_pose_job hand_aim(prig *r, dvec target)
{
    amx_ik_aim_pose_job job;
    memset(&job, 0, sizeof job);
    job.skeleton = r->skeleton;
    job.pose = r->pose;
    job.model = r->model;
    job.bone = HAND;
    job.target = fv(target);
    job.forward = amx_vec3_make(1.0f, 0.0f, 0.0f);
    job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.weight = 1.0f;
    return job;
}

/* Model-space direction of a bone-frame axis from a matrix (normalised). */
static dvec axis_of(const amx_mat34 *m, uint32_t bone, amx_vec3 v)
{
    double e[9];
    for (int k = 0; k < 9; k++)
        e[k] = (double)m[bone].m[k];
    dvec r = {e[0] * (double)v.x + e[3] * (double)v.y + e[6] * (double)v.z,
              e[1] * (double)v.x + e[4] * (double)v.y + e[7] * (double)v.z,
              e[2] * (double)v.x + e[5] * (double)v.y + e[8] * (double)v.z};
    return dnorm(r);
}

TEST(aim_pose_points_at_target)
{
    prig r;
    prig_open(&r);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    uint64_t rng = amx_test_seed();
    for (int i = 0; i < 300; i++) {
        prig_animate(&r, &rng, 60.0);
        dvec j = joint(r.model, HAND);
        dvec target = dadd(j, dscale(random_direction(&rng), (double)amx_test_rand_float(&rng, 0.2f, 3.0f)));
        amx_ik_aim_pose_job job = hand_aim(&r, target);
        if (i % 2)
            job.offset = amx_vec3_make(0.0f, 0.05f, 0.02f);
        amx_quat rot[BONES];
        memcpy(rot, r.pose->rotations, sizeof rot);
        CHECK_RESULT(amx_ik_aim_pose_run(&job), AMX_OK);
        CHECK(job.reached);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK(model_equal(r.model, ref, BONES));
        CHECK_NEAR(ddist(joint(ref, HAND), j), 0.0, 1e-6);
        /* the target is on the ray from the offset point along the forward axis */
        double e[12];
        for (int k = 0; k < 12; k++)
            e[k] = (double)ref[HAND].m[k];
        amx_vec3 o = job.offset;
        dvec origin = {e[0] * (double)o.x + e[3] * (double)o.y + e[6] * (double)o.z + e[9],
                       e[1] * (double)o.x + e[4] * (double)o.y + e[7] * (double)o.z + e[10],
                       e[2] * (double)o.x + e[5] * (double)o.y + e[8] * (double)o.z + e[11]};
        dvec f = axis_of(ref, HAND, job.forward), to = dsub(target, origin);
        CHECK_MSG(dlen(dsub(to, dscale(f, ddot(to, f)))) <= 2e-5 * (1.0 + dlen(to)) && ddot(to, f) > 0.0,
                  "case %d: target %.3g off the ray", i, dlen(dsub(to, dscale(f, ddot(to, f)))));
        /* the up axis is in the plane of the ray and the pole, on the pole's side */
        dvec up = axis_of(ref, HAND, job.up), pole = {0.0, 0.0, 1.0}, u = dnorm(dsub(target, j));
        dvec pole_perp = dsub(pole, dscale(u, ddot(pole, u)));
        if (dlen(pole_perp) > 0.05) {
            dvec up_perp = dsub(up, dscale(u, ddot(up, u)));
            CHECK(ddot(dnorm(up_perp), dnorm(pole_perp)) > 1.0 - 1e-4);
        }
        /* one core: the instance form on the same rotations and matrices writes the same rotation */
        for (uint32_t b = 0; b < BONES; b++)
            CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, b), rot[b]), AMX_OK);
        amx_skeleton_instance_compute(inst, NULL);
        amx_quat pose_solved = r.pose->rotations[HAND];
        memcpy(r.pose->rotations, rot, sizeof rot);
        amx_mat34 inst_model[BONES];
        memcpy(inst_model, amx_skeleton_instance_model_matrices(inst), sizeof inst_model);
        job.model = inst_model;
        job.flags = AMX_IK_POSE_KEEP_MODEL;
        CHECK_RESULT(amx_ik_aim_pose_run(&job), AMX_OK);
        amx_ik_aim_job ij;
        memset(&ij, 0, sizeof ij);
        ij.instance = inst, ij.bone = HAND, ij.target = job.target, ij.forward = job.forward, ij.up = job.up;
        ij.pole = job.pole, ij.offset = job.offset, ij.weight = 1.0f;
        CHECK_RESULT(amx_ik_aim_run(&ij), AMX_OK);
        amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, HAND));
        CHECK(memcmp(&q, &r.pose->rotations[HAND], sizeof q) == 0);
        CHECK(quat_angle_between(q, pose_solved) < 1e-4);
    }
    amx_skeleton_instance_free(inst);
    prig_close(&r);
}

TEST(aim_pose_weight_zero_and_target_at_joint)
{
    prig r;
    prig_open(&r);
    uint64_t rng = amx_test_seed();
    prig_animate(&r, &rng, 30.0);
    amx_quat rot[BONES];
    amx_mat34 model[BONES];
    memcpy(rot, r.pose->rotations, sizeof rot);
    memcpy(model, r.model, sizeof model);
    amx_ik_aim_pose_job job = hand_aim(&r, dadd(joint(r.model, HAND), (dvec){0.3, 0.5, 0.1}));
    job.weight = 0.0f;
    CHECK_RESULT(amx_ik_aim_pose_run(&job), AMX_OK);
    CHECK(job.reached);
    CHECK(memcmp(rot, r.pose->rotations, sizeof rot) == 0 && model_equal(model, r.model, BONES));
    job = hand_aim(&r, joint(r.model, HAND));
    job.target = amx_vec3_make(r.model[HAND].m[9], r.model[HAND].m[10], r.model[HAND].m[11]);
    job.reached = true;
    CHECK_RESULT(amx_ik_aim_pose_run(&job), AMX_OK);
    CHECK(!job.reached);
    CHECK(memcmp(rot, r.pose->rotations, sizeof rot) == 0 && model_equal(model, r.model, BONES));
    /* KEEP_MODEL: the pose is written, the matrices are not */
    job = hand_aim(&r, dadd(joint(r.model, HAND), (dvec){0.3, 0.5, 0.1}));
    job.flags = AMX_IK_POSE_KEEP_MODEL;
    CHECK_RESULT(amx_ik_aim_pose_run(&job), AMX_OK);
    CHECK(memcmp(rot, r.pose->rotations, sizeof rot) != 0 && model_equal(model, r.model, BONES));
    prig_close(&r);
}

/* ---- chain ---- */

TEST(chain_pose_reaches_and_agrees_with_instance_form)
{
    prig r;
    prig_open(&r);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(r.skeleton, NULL, NULL, &inst), AMX_OK);
    static const uint32_t bones[4] = {SHOULDER, UPPER, LOWER, HAND};
    amx_ik_joint_limit limits[3];
    memset(limits, 0, sizeof limits);
    limits[1].type = AMX_IK_LIMIT_CONE, limits[1].max_angle = 1.2f;
    uint64_t rng = amx_test_seed();
    int reached = 0;
    for (int i = 0; i < 100; i++) {
        prig_animate(&r, &rng, 20.0);
        amx_quat rot[BONES];
        memcpy(rot, r.pose->rotations, sizeof rot);
        dvec target = dadd(joint(r.model, SHOULDER), dscale(random_direction(&rng), 1.4));
        amx_ik_chain_pose_job job;
        memset(&job, 0, sizeof job);
        job.skeleton = r.skeleton, job.pose = r.pose, job.model = r.model, job.bones = bones, job.bone_count = 4;
        job.limits = i % 2 ? limits : NULL, job.target = fv(target), job.tolerance = 1e-4f, job.weight = 1.0f;
        job.iterations = 64;
        CHECK_RESULT(amx_ik_chain_pose_run(&job), AMX_OK);
        amx_mat34 ref[BONES];
        full_model(&r, ref);
        CHECK(model_equal(r.model, ref, BONES));
        CHECK_NEAR(ddist(joint(ref, HAND), target), (double)job.distance, 2e-5);
        reached += job.reached;
        /* the instance form on the same rotations and matrices */
        for (uint32_t b = 0; b < BONES; b++)
            CHECK_RESULT(amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, b), rot[b]), AMX_OK);
        amx_skeleton_instance_compute(inst, NULL);
        amx_mat34 inst_model[BONES];
        memcpy(inst_model, amx_skeleton_instance_model_matrices(inst), sizeof inst_model);
        memcpy(r.pose->rotations, rot, sizeof rot);
        job.model = inst_model, job.flags = AMX_IK_POSE_KEEP_MODEL;
        CHECK_RESULT(amx_ik_chain_pose_run(&job), AMX_OK);
        amx_ik_chain_job ij;
        memset(&ij, 0, sizeof ij);
        ij.instance = inst, ij.bones = bones, ij.bone_count = 4, ij.limits = job.limits, ij.target = job.target;
        ij.tolerance = job.tolerance, ij.weight = 1.0f, ij.iterations = job.iterations;
        CHECK_RESULT(amx_ik_chain_run(&ij), AMX_OK);
        CHECK(ij.reached == job.reached && ij.distance == job.distance && ij.iterations_used == job.iterations_used);
        for (uint32_t k = 0; k < 3; k++) {
            amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, bones[k]));
            CHECK(memcmp(&q, &r.pose->rotations[bones[k]], sizeof q) == 0);
        }
    }
    CHECK_MSG(reached >= 90, "%d of 100 reached", reached);
    amx_skeleton_instance_free(inst);
    prig_close(&r);
}

/* ---- validation: the specific code, outputs untouched ---- */

TEST(pose_jobs_validation)
{
    prig r;
    prig_open(&r);
    amx_quat rot[BONES];
    amx_mat34 model[BONES];
    memcpy(rot, r.pose->rotations, sizeof rot);
    memcpy(model, r.model, sizeof model);
    amx_ik_two_bone_pose_job job = arm_job(&r, (dvec){0.5, 0.5, 1.5}, (dvec){0, 0, 1});
    job.reached = true;
    amx_ik_two_bone_pose_job bad = job;
    bad.pose = NULL;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_INVALID_ARGUMENT);
    bad = job, bad.flags = 2u;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_INVALID_ARGUMENT);
    amx_pose *small = NULL;
    CHECK_RESULT(amx_pose_create(3, NULL, NULL, &small), AMX_OK);
    bad = job, bad.pose = small;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_INVALID_ARGUMENT);
    amx_pose_free(small);
    bad = job, bad.end_bone = OTHER;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_PARENT_ORDER);
    bad = job, bad.mid_bone = BONES;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_INDEX_RANGE);
    r.model[SHOULDER].m[4] = NAN; /* the start bone's parent */
    CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_ERR_NON_FINITE);
    r.model[SHOULDER] = model[SHOULDER];
    r.model[HAND].m[10] = INFINITY;
    CHECK_RESULT(amx_ik_two_bone_pose_validate(&job), AMX_ERR_NON_FINITE);
    r.model[HAND] = model[HAND];
    r.pose->rotations[LOWER].y = NAN;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&job), AMX_ERR_NON_FINITE);
    r.pose->rotations[LOWER] = rot[LOWER];
    bad = job, bad.softness = 1.5f;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_VALUE_RANGE);
    bad = job, bad.weight = -0.1f;
    CHECK_RESULT(amx_ik_two_bone_pose_run(&bad), AMX_ERR_INVALID_WEIGHT);
    CHECK(job.reached && memcmp(rot, r.pose->rotations, sizeof rot) == 0 && model_equal(model, r.model, BONES));
    CHECK_RESULT(amx_ik_two_bone_pose_run(NULL), AMX_ERR_INVALID_ARGUMENT);
    prig_close(&r);
}

TEST_MAIN(TEST_ENTRY(two_bone_pose_reaches_targets), TEST_ENTRY(two_bone_pose_unreachable_and_soft),
          TEST_ENTRY(two_bone_pose_weight), TEST_ENTRY(two_bone_pose_agrees_with_instance_form),
          TEST_ENTRY(two_bone_pose_after_pose_character), TEST_ENTRY(aim_pose_points_at_target),
          TEST_ENTRY(aim_pose_weight_zero_and_target_at_joint),
          TEST_ENTRY(chain_pose_reaches_and_agrees_with_instance_form), TEST_ENTRY(pose_jobs_validation))
