/* bench_ik: nanoseconds per IK solve - two-bone (arm), aim (head), the
 * two-bone job followed by the skeleton's recompute of the touched bones, and
 * a 5-bone chain, in the instance form (workloads 0-3) and in the pose form
 * (4-8: the same jobs on an amx_pose and its model matrices) - as medians
 * over repeated runs of many solves, targets cycling through a fixed set
 * (reachable and unreachable ones). Times are process CPU time, so other load
 * on the machine does not inflate them.
 *
 *   bench_ik [--runs 21] [--solves 100000] [--only 0..10]
 *
 * A timed two-bone or aim solve is one amx_ik_*_run call, all of it: the
 * job's validation (bone indices, parent order, rotation modes or the pose
 * form's finite matrices and rotations, finite numbers), reading the model
 * matrices and animated local rotations (and orthonormalising the parent
 * frames), the solve, and writing the rotations (instance form: value +
 * touch, as amx_transform_set_rot_quat; pose form: into the pose). The model
 * matrices are not recomputed between solves (except in the "+ recompute"
 * and "+ sub-tree matrices" rows: the pose form's own recompute of the
 * solved bones' sub-tree, without AMX_IK_POSE_KEEP_MODEL), so every solve
 * starts from the same joints and the rotation the previous one wrote.
 *
 * Reference: ozz-animation's two-bone and aim IK jobs, 133 ns and 64 ns on
 * this kind of machine (docs: /work/shared/reference/ecosystem.md). They take
 * model-space matrices and output correction quaternions: comparable to the
 * pose form with AMX_IK_POSE_KEEP_MODEL (rows 4 and 5); our validation and
 * write-back have no counterpart there, ozz's LocalToModelJob after the
 * correction is our sub-tree recompute (rows 6 and 7). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "animix/animix.h"
#include "bench_stats.h"

#define TARGETS 64u

typedef struct options {
    unsigned runs, solves;
    int only; /* -1: all, else one benchmark */
} options;

/* ---- timing ---- */

/* CPU time of this process: a loaded machine slows the wall clock, not this. */
static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- rigs ---- */

static amx_quat about(float x, float y, float z, float degrees)
{
    return amx_quat_from_angle_axis(amx_vec3_make(x, y, z), degrees * AMX_PI / 180.0f);
}

/* Root -> Shoulder -> Upper -> Lower -> Hand -> Head-like tip, bent at rest. */
static amx_skeleton *make_rig(void)
{
    static const char *const names[6] = {"Root", "Shoulder", "Upper", "Lower", "Hand", "Finger"};
    amx_bone_desc b[6];
    memset(b, 0, sizeof b);
    for (int i = 0; i < 6; i++) {
        b[i].name = names[i];
        b[i].parent = i - 1;
        b[i].pos = amx_vec3_make(i >= 2 ? 0.5f : 0.0f, 0.0f, i == 1 ? 1.5f : 0.0f);
        b[i].rot = about(0.0f, i % 2 ? 1.0f : 0.3f, 1.0f, 12.0f + 3.0f * (float)i);
    }
    amx_skeleton *s = NULL;
    if (amx_skeleton_create(b, 6, NULL, &s, NULL) != AMX_OK) {
        fprintf(stderr, "bench_ik: cannot build the skeleton\n");
        exit(1);
    }
    return s;
}

/* Pseudo-random targets around the shoulder, 0.2 to 1.4 units away (reach 1.0-1.5). */
static void make_targets(amx_vec3 *targets, amx_vec3 centre)
{
    uint32_t state = 12345u;
    for (unsigned i = 0; i < TARGETS; i++) {
        float c[3];
        for (int k = 0; k < 3; k++) {
            state = state * 1664525u + 1013904223u;
            c[k] = (float)(state >> 8) / 16777216.0f * 2.0f - 1.0f;
        }
        amx_vec3 dir = amx_vec3_normalize(amx_vec3_make(c[0], c[1], c[2] + 0.01f));
        targets[i] = amx_vec3_add(centre, amx_vec3_scale(dir, 0.2f + 1.2f * (float)i / (float)TARGETS));
    }
}

/* ---- benchmarks: each returns seconds for `solves` solves ---- */

typedef struct bench_state {
    amx_skeleton_instance *inst;
    const amx_skeleton *skeleton;
    amx_pose *pose;       /* the pose form's pose and matrices */
    amx_mat34 model[6];
    amx_vec3 targets[TARGETS];
    unsigned solves;
} bench_state;

static double time_two_bone(bench_state *b, bool recompute)
{
    amx_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    job.instance = b->inst;
    job.start_bone = 2;
    job.mid_bone = 3;
    job.end_bone = 4;
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.softness = 0.05f;
    job.weight = 1.0f;
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        (void)amx_ik_two_bone_run(&job);
        if (recompute)
            amx_skeleton_instance_compute(b->inst, NULL);
    }
    return now_seconds() - t0;
}

static double time_aim(bench_state *b)
{
    amx_ik_aim_job job;
    memset(&job, 0, sizeof job);
    job.instance = b->inst;
    job.bone = 5;
    job.forward = amx_vec3_make(1.0f, 0.0f, 0.0f);
    job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.offset = amx_vec3_make(0.05f, 0.1f, 0.0f);
    job.weight = 1.0f;
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        (void)amx_ik_aim_run(&job);
    }
    return now_seconds() - t0;
}

static double time_chain(bench_state *b)
{
    static const uint32_t bones[5] = {1, 2, 3, 4, 5};
    amx_ik_chain_job job;
    memset(&job, 0, sizeof job);
    job.instance = b->inst;
    job.bones = bones;
    job.bone_count = 5;
    job.tolerance = 1e-4f;
    job.weight = 1.0f;
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        (void)amx_ik_chain_run(&job);
        amx_skeleton_instance_compute(b->inst, NULL);
    }
    return now_seconds() - t0;
}

/* ---- the pose form: the same jobs on an amx_pose and its matrices ---- */

/* fresh: each solve starts from the animated (rest) rotations, restored
 * before it as a frame's animation writes them, so solves do not chain. */
static double time_two_bone_pose(bench_state *b, uint32_t flags, bool fresh)
{
    amx_ik_two_bone_pose_job job;
    memset(&job, 0, sizeof job);
    job.skeleton = b->skeleton;
    job.pose = b->pose;
    job.model = b->model;
    job.start_bone = 2;
    job.mid_bone = 3;
    job.end_bone = 4;
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.softness = 0.05f;
    job.weight = 1.0f;
    job.flags = flags;
    amx_quat start = b->pose->rotations[2], mid = b->pose->rotations[3];
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        if (fresh)
            b->pose->rotations[2] = start, b->pose->rotations[3] = mid;
        (void)amx_ik_two_bone_pose_run(&job);
    }
    return now_seconds() - t0;
}

static double time_aim_pose(bench_state *b, uint32_t flags, bool fresh)
{
    amx_ik_aim_pose_job job;
    memset(&job, 0, sizeof job);
    job.skeleton = b->skeleton;
    job.pose = b->pose;
    job.model = b->model;
    job.bone = 5;
    job.forward = amx_vec3_make(1.0f, 0.0f, 0.0f);
    job.up = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.offset = amx_vec3_make(0.05f, 0.1f, 0.0f);
    job.weight = 1.0f;
    job.flags = flags;
    amx_quat animated = b->pose->rotations[5];
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        if (fresh)
            b->pose->rotations[5] = animated;
        (void)amx_ik_aim_pose_run(&job);
    }
    return now_seconds() - t0;
}

static double time_chain_pose(bench_state *b)
{
    static const uint32_t bones[5] = {1, 2, 3, 4, 5};
    amx_ik_chain_pose_job job;
    memset(&job, 0, sizeof job);
    job.skeleton = b->skeleton;
    job.pose = b->pose;
    job.model = b->model;
    job.bones = bones;
    job.bone_count = 5;
    job.tolerance = 1e-4f;
    job.weight = 1.0f;
    double t0 = now_seconds();
    for (unsigned i = 0; i < b->solves; i++) {
        job.target = b->targets[i % TARGETS];
        (void)amx_ik_chain_pose_run(&job);
    }
    return now_seconds() - t0;
}

/* ---- main ---- */

typedef enum which {
    TWO_BONE,
    AIM,
    TWO_BONE_COMPUTE,
    CHAIN,
    POSE_TWO_BONE,
    POSE_AIM,
    POSE_TWO_BONE_MODEL,
    POSE_AIM_MODEL,
    POSE_CHAIN_MODEL,
    POSE_TWO_BONE_FRESH,
    POSE_AIM_FRESH,
    WHICH_COUNT
} which;

static options parse(int argc, char **argv)
{
    options o = {21u, 100000u, -1};
    for (int i = 1; i + 1 < argc; i += 2) {
        unsigned long v = strtoul(argv[i + 1], NULL, 10);
        if (strcmp(argv[i], "--runs") == 0 && v > 0)
            o.runs = (unsigned)v;
        else if (strcmp(argv[i], "--solves") == 0 && v > 0)
            o.solves = (unsigned)v;
        else if (strcmp(argv[i], "--only") == 0 && v < (unsigned long)WHICH_COUNT)
            o.only = (int)v;
        else {
            fprintf(stderr, "usage: bench_ik [--runs 21] [--solves 100000] [--only 0..%d]\n", (int)WHICH_COUNT - 1);
            exit(2);
        }
    }
    return o;
}


static double run_once(bench_state *b, which w)
{
    amx_skeleton_instance_reset_pose(b->inst);
    amx_skeleton_instance_compute(b->inst, NULL);
    amx_pose_set_rest(b->pose, b->skeleton);
    amx_pose_to_model(b->skeleton, b->pose, b->model);
    switch (w) {
    case TWO_BONE: return time_two_bone(b, false);
    case AIM: return time_aim(b);
    case TWO_BONE_COMPUTE: return time_two_bone(b, true);
    case CHAIN: return time_chain(b);
    case POSE_TWO_BONE: return time_two_bone_pose(b, AMX_IK_POSE_KEEP_MODEL, false);
    case POSE_AIM: return time_aim_pose(b, AMX_IK_POSE_KEEP_MODEL, false);
    case POSE_TWO_BONE_MODEL: return time_two_bone_pose(b, 0u, false);
    case POSE_AIM_MODEL: return time_aim_pose(b, 0u, false);
    case POSE_TWO_BONE_FRESH: return time_two_bone_pose(b, AMX_IK_POSE_KEEP_MODEL, true);
    case POSE_AIM_FRESH: return time_aim_pose(b, AMX_IK_POSE_KEEP_MODEL, true);
    case POSE_CHAIN_MODEL: return time_chain_pose(b);
    case WHICH_COUNT: break;
    }
    return 0.0;
}

int main(int argc, char **argv)
{
    options o = parse(argc, argv);
    printf("command: bench_ik --runs %u --solves %u\n", o.runs, o.solves);
    amx_skeleton *s = make_rig();
    bench_state b;
    memset(&b, 0, sizeof b);
    b.solves = o.solves;
    if (amx_skeleton_instance_create(s, NULL, NULL, &b.inst) != AMX_OK ||
        amx_pose_create(6, s, NULL, &b.pose) != AMX_OK)
        return 1;
    b.skeleton = s;
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(b.inst);
    make_targets(b.targets, amx_vec3_make(model[2].m[9], model[2].m[10], model[2].m[11]));
    static const char *const labels[WHICH_COUNT] = {
        "two-bone IK (solve + write 2 bones)", "aim IK (solve + write 1 bone)",
        "two-bone IK + skeleton recompute", "5-bone chain (FABRIK+CCD, tol 1e-4) + recompute",
        "pose two-bone IK (solve + write 2 bones)", "pose aim IK (solve + write 1 bone)",
        "pose two-bone IK + sub-tree matrices (4 bones)", "pose aim IK + sub-tree matrices (1 bone)",
        "pose 5-bone chain + sub-tree matrices (5 bones)", "pose two-bone IK, from the animated pose",
        "pose aim IK, from the animated pose"};
    static const char *const reference[WHICH_COUNT] = {"ozz 133 ns", "ozz 64 ns", "", "",          "ozz 133 ns",
                                                       "ozz 64 ns",  "",          "", "", "ozz 133 ns", "ozz 64 ns"};
    double *times = (double *)malloc(sizeof(double) * o.runs);
    if (!times)
        return 1;
    for (int w = 0; w < WHICH_COUNT; w++) {
        if (o.only >= 0 && o.only != w)
            continue;
        (void)run_once(&b, (which)w); /* warm-up */
        for (unsigned r = 0; r < o.runs; r++)
            times[r] = run_once(&b, (which)w);
        double lo = times[0], hi = times[0];
        for (unsigned r = 1; r < o.runs; r++) {
            lo = times[r] < lo ? times[r] : lo;
            hi = times[r] > hi ? times[r] : hi;
        }
        double med = median(times, o.runs);
        printf("%-48s median %7.1f ns/solve  (min %.1f, max %.1f over %u runs)  %s\n", labels[w],
               med * 1e9 / o.solves, lo * 1e9 / o.solves, hi * 1e9 / o.solves, o.runs, reference[w]);
    }
    free(times);
    amx_pose_free(b.pose);
    amx_skeleton_instance_free(b.inst);
    amx_skeleton_free(s);
    return 0;
}
