/* The embedded demo character: a skeleton, walk / run / shoot, upper_body. */
#include "demo_character.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define KEYS 9          /* keys per cycle of walk and run: phases 0, 1/8, ..., 1 */
#define MAX_TRACKS 32

/* ---- skeleton ---- */

typedef struct bone_def {
    const char *name;
    int parent;
    float x, y, z; /* rest position relative to the parent */
} bone_def;

static const bone_def bone_defs[] = {
    {"Hips", -1, 0.0f, 0.95f, 0.0f},           /* 0 */
    {"Spine", 0, 0.0f, 0.10f, 0.0f},           /* 1 */
    {"Spine1", 1, 0.0f, 0.12f, 0.0f},          /* 2 */
    {"Chest", 2, 0.0f, 0.12f, 0.0f},           /* 3 */
    {"Neck", 3, 0.0f, 0.16f, 0.0f},            /* 4 */
    {"Head", 4, 0.0f, 0.08f, 0.0f},            /* 5 */
    {"HeadTop", 5, 0.0f, 0.20f, 0.0f},         /* 6 */
    {"LeftShoulder", 3, 0.04f, 0.12f, 0.0f},   /* 7 */
    {"LeftArm", 7, 0.14f, 0.0f, 0.0f},         /* 8 */
    {"LeftForeArm", 8, 0.0f, -0.28f, 0.0f},    /* 9 */
    {"LeftHand", 9, 0.0f, -0.25f, 0.0f},       /* 10 */
    {"LeftHandEnd", 10, 0.0f, -0.08f, 0.0f},   /* 11 */
    {"RightShoulder", 3, -0.04f, 0.12f, 0.0f}, /* 12 */
    {"RightArm", 12, -0.14f, 0.0f, 0.0f},      /* 13 */
    {"RightForeArm", 13, 0.0f, -0.28f, 0.0f},  /* 14 */
    {"RightHand", 14, 0.0f, -0.25f, 0.0f},     /* 15 */
    {"RightHandEnd", 15, 0.0f, -0.08f, 0.0f},  /* 16 */
    {"Gun", 15, 0.0f, -0.20f, 0.03f},          /* 17: the barrel's tip */
    {"LeftUpLeg", 0, 0.10f, -0.05f, 0.0f},     /* 18 */
    {"LeftLeg", 18, 0.0f, -0.42f, 0.0f},       /* 19 */
    {"LeftFoot", 19, 0.0f, -0.42f, 0.0f},      /* 20 */
    {"LeftToe", 20, 0.0f, -0.06f, 0.12f},      /* 21 */
    {"LeftToeEnd", 21, 0.0f, 0.0f, 0.06f},     /* 22 */
    {"RightUpLeg", 0, -0.10f, -0.05f, 0.0f},   /* 23 */
    {"RightLeg", 23, 0.0f, -0.42f, 0.0f},      /* 24 */
    {"RightFoot", 24, 0.0f, -0.42f, 0.0f},     /* 25 */
    {"RightToe", 25, 0.0f, -0.06f, 0.12f},     /* 26 */
    {"RightToeEnd", 26, 0.0f, 0.0f, 0.06f},    /* 27 */
};

#define BONE_COUNT (sizeof bone_defs / sizeof bone_defs[0])

static amx_result create_skeleton(amx_skeleton **out, amx_error *err)
{
    amx_bone_desc bones[BONE_COUNT];
    memset(bones, 0, sizeof bones);
    for (size_t i = 0; i < BONE_COUNT; i++) {
        bones[i].name = bone_defs[i].name;
        bones[i].parent = bone_defs[i].parent;
        bones[i].pos = amx_vec3_make(bone_defs[i].x, bone_defs[i].y, bone_defs[i].z);
    }
    return amx_skeleton_create(bones, (uint32_t)BONE_COUNT, NULL, out, err);
}

/* ---- gaits: joint angles (degrees, about X) as functions of the phase ---- */

typedef struct gait {
    double period;                               /* seconds per cycle */
    double hip_swing;                            /* thigh amplitude; the left leg is forward at phase 0 */
    double knee_base, knee_load, knee_swing;     /* knee flexion: always, at loading, mid-swing */
    double ankle_push;                           /* toe-off */
    double arm_swing, elbow_base, elbow_swing;   /* arms swing against the legs */
    double lean;                                 /* spine pitch forward */
} gait;

static const gait walk_gait = {1.0, 24.0, 5.0, 12.0, 55.0, 15.0, 20.0, 10.0, 15.0, 3.0};
static const gait run_gait = {0.7, 38.0, 18.0, 15.0, 85.0, 20.0, 35.0, 80.0, 15.0, 12.0};

/* A periodic bell of the phase around centre. */
static double bump(double phase, double centre, double width)
{
    double d = phase - centre;
    d -= floor(d + 0.5);
    return exp(-(d / width) * (d / width));
}

static double hip_angle(const gait *g, double p) { return -g->hip_swing * cos(2.0 * PI * p); }

static double knee_angle(const gait *g, double p)
{
    return g->knee_base + g->knee_load * bump(p, 0.12, 0.10) + g->knee_swing * bump(p, 0.72, 0.15);
}

/* Keeps the foot level, then pushes off with the toes. */
static double ankle_angle(const gait *g, double p)
{
    return -(hip_angle(g, p) + knee_angle(g, p)) + g->ankle_push * bump(p, 0.5, 0.07);
}

static double arm_angle(const gait *g, double p) { return g->arm_swing * cos(2.0 * PI * p); }

static double elbow_angle(const gait *g, double p)
{
    return -(g->elbow_base + g->elbow_swing * 0.5 * (1.0 - cos(2.0 * PI * p)));
}

static double radians(double degrees) { return degrees * PI / 180.0; }

/* Lowest point of the foot below the hip joint (negative metres) for one leg. */
static double foot_lowest(const gait *g, double p)
{
    double a1 = radians(hip_angle(g, p)), a2 = a1 + radians(knee_angle(g, p));
    double a3 = a2 + radians(ankle_angle(g, p));
    double ankle = -0.42 * cos(a1) - 0.42 * cos(a2);
    double toe = ankle - 0.06 * cos(a3) - 0.12 * sin(a3);
    double toe_end = toe - 0.06 * sin(a3);
    double heel = ankle - 0.06 * cos(a3) + 0.02 * sin(a3);
    return fmin(fmin(toe, toe_end), heel);
}

/* Hips height putting the lower foot on the ground (the hip joints are 5 cm below the hips). */
static double hips_height(const gait *g, double p)
{
    return 0.05 - fmin(foot_lowest(g, p), foot_lowest(g, p + 0.5));
}

/* ---- tracks ---- */

typedef struct anim_builder {
    char names[MAX_TRACKS][40];
    const char *name_ptrs[MAX_TRACKS];
    amx_track *tracks[MAX_TRACKS];
    uint32_t count;
    amx_result status;
    amx_error *err;
} anim_builder;

static void add_track(anim_builder *b, const char *bone, const char *value, const amx_track_desc *desc)
{
    if (b->status != AMX_OK)
        return;
    if (b->count == MAX_TRACKS) {
        b->status = AMX_ERR_LIMIT;
        return;
    }
    amx_track *track = NULL;
    b->status = amx_track_create(desc, NULL, &track, b->err);
    if (b->status != AMX_OK)
        return;
    snprintf(b->names[b->count], sizeof b->names[0], "%s.%s", bone, value);
    b->name_ptrs[b->count] = b->names[b->count];
    b->tracks[b->count++] = track;
}

static void cycle_times(double period, float *times)
{
    for (int k = 0; k < KEYS; k++)
        times[k] = (float)(period * k / (KEYS - 1));
}

/* A looping rotation about X through degrees[n] at times[n]; TCB keys are
 * relative to the previous key, the other kinds absolute. */
static void add_rotation(anim_builder *b, const char *bone, amx_track_kind kind, const float *times,
                         const double *degrees, uint32_t n)
{
    amx_quat quats[KEYS];
    amx_angle_axis relative[KEYS];
    amx_vec3 x_axis = amx_vec3_make(1.0f, 0.0f, 0.0f);
    for (uint32_t k = 0; k < n && k < KEYS; k++) {
        quats[k] = amx_quat_from_angle_axis(x_axis, (float)radians(degrees[k]));
        relative[k].axis = x_axis;
        relative[k].angle = (float)radians(k ? degrees[k] - degrees[k - 1] : degrees[0]);
    }
    amx_track_desc desc = {0};
    desc.kind = kind;
    desc.type = AMX_TYPE_QUAT;
    desc.key_count = n;
    desc.times = times;
    if (kind == AMX_TRACK_KIND_TCB)
        desc.values.aa = relative;
    else
        desc.values.q = quats;
    desc.loop = true;
    add_track(b, bone, "rotquat", &desc);
}

typedef double (*joint_fn)(const gait *g, double phase);

/* One joint over a cycle, at phase + shift (0.5 for the right side). */
static void add_joint(anim_builder *b, const char *bone, amx_track_kind kind, const gait *g, joint_fn f,
                      double shift)
{
    float times[KEYS];
    double degrees[KEYS];
    cycle_times(g->period, times);
    for (int k = 0; k < KEYS; k++)
        degrees[k] = f(g, (double)k / (KEYS - 1) + shift);
    add_rotation(b, bone, kind, times, degrees, KEYS);
}

/* Hips height over a cycle: TCB keys, or Bezier keys with Catmull-Rom tangents. */
static void add_hips(anim_builder *b, amx_track_kind kind, const gait *g)
{
    float times[KEYS], in[3 * KEYS], out[3 * KEYS];
    amx_vec3 pos[KEYS];
    cycle_times(g->period, times);
    for (int k = 0; k < KEYS; k++)
        pos[k] = amx_vec3_make(0.0f, (float)hips_height(g, (double)k / (KEYS - 1)), 0.0f);
    double dt = g->period / (KEYS - 1);
    for (int k = 0; k < KEYS; k++) {
        int prev = k == 0 ? KEYS - 2 : k - 1, next = k == KEYS - 1 ? 1 : k + 1; /* key KEYS-1 = key 0 */
        float slope = (float)(((double)pos[next].y - (double)pos[prev].y) / (2.0 * dt));
        in[3 * k] = out[3 * k] = 0.0f;
        in[3 * k + 1] = out[3 * k + 1] = slope;
        in[3 * k + 2] = out[3 * k + 2] = 0.0f;
    }
    amx_track_desc desc = {0};
    desc.kind = kind;
    desc.type = AMX_TYPE_VEC3;
    desc.key_count = KEYS;
    desc.times = times;
    desc.values.v3 = pos;
    if (kind == AMX_TRACK_KIND_BEZIER) {
        desc.in_tangents = in;
        desc.out_tangents = out;
    }
    desc.loop = true;
    add_track(b, "Hips", "pos", &desc);
}

static double lean_angle(const gait *g, double p) { return g->lean + 1.5 * cos(4.0 * PI * p); }
static double neck_angle(const gait *g, double p) { return -0.6 * lean_angle(g, p); }

/* Legs with leg_kind, arms with linear keys, the hips and the spine. */
static void add_gait(anim_builder *b, const gait *g, amx_track_kind leg_kind)
{
    static const char *const sides[2][5] = {{"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftArm", "LeftForeArm"},
                                            {"RightUpLeg", "RightLeg", "RightFoot", "RightArm", "RightForeArm"}};
    for (int s = 0; s < 2; s++) {
        double shift = s * 0.5;
        add_joint(b, sides[s][0], leg_kind, g, hip_angle, shift);
        add_joint(b, sides[s][1], leg_kind, g, knee_angle, shift);
        add_joint(b, sides[s][2], leg_kind, g, ankle_angle, shift);
        add_joint(b, sides[s][3], AMX_TRACK_KIND_LINEAR, g, arm_angle, shift);
        add_joint(b, sides[s][4], AMX_TRACK_KIND_LINEAR, g, elbow_angle, shift);
    }
    add_hips(b, leg_kind, g);
    add_joint(b, "Spine", leg_kind, g, lean_angle, 0.0);
    add_joint(b, "Neck", leg_kind, g, neck_angle, 0.0);
}

/* Shoot: the right arm aims forward, recoils three times a cycle (stepped
 * constant keys), the left arm supports it, the head looks along the sights. */
static void add_shoot(anim_builder *b)
{
    static const float sway_times[] = {0.0f, 0.6f, 1.2f};
    static const double right_arm[] = {-84, -87, -84}, left_arm[] = {-62, -65, -62}, left_fore[] = {-38, -36, -38};
    static const double head[] = {8, 9, 8}, spine[] = {2, 3, 2};
    add_rotation(b, "RightArm", AMX_TRACK_KIND_LINEAR, sway_times, right_arm, 3);
    add_rotation(b, "LeftArm", AMX_TRACK_KIND_LINEAR, sway_times, left_arm, 3);
    add_rotation(b, "LeftForeArm", AMX_TRACK_KIND_LINEAR, sway_times, left_fore, 3);
    add_rotation(b, "Head", AMX_TRACK_KIND_LINEAR, sway_times, head, 3);
    add_rotation(b, "Spine", AMX_TRACK_KIND_LINEAR, sway_times, spine, 3);

    static const float recoil_times[] = {0.0f, 0.08f, 0.4f, 0.48f, 0.8f, 0.88f};
    static const double recoil[] = {-24, -3, -24, -3, -24, -3};
    amx_quat keys[6];
    for (int k = 0; k < 6; k++)
        keys[k] = amx_quat_from_angle_axis(amx_vec3_make(1.0f, 0.0f, 0.0f), (float)radians(recoil[k]));
    amx_track_desc desc = {0};
    desc.kind = AMX_TRACK_KIND_CONSTANT;
    desc.type = AMX_TYPE_QUAT;
    desc.key_count = 6;
    desc.times = recoil_times;
    desc.values.q = keys;
    desc.loop = true;
    desc.range_unlocked = true;
    desc.range_begin = 0.0f;
    desc.range_end = 1.2f;
    add_track(b, "RightForeArm", "rotquat", &desc);
}

/* Bow: 2 s, the spine bends forward by up to 3 x 12 degrees and back while
 * the neck keeps the head up; linear keys, rest at the first key (so made
 * additive against its first frame it is a pure bow). */
static void add_bow(anim_builder *b)
{
    static const char *const spine[] = {"Spine", "Spine1", "Chest"};
    float times[KEYS];
    double bend[KEYS], neck[KEYS];
    cycle_times(2.0, times);
    for (int k = 0; k < KEYS; k++) {
        double amount = 0.5 * (1.0 - cos(2.0 * PI * k / (KEYS - 1)));
        bend[k] = 12.0 * amount;
        neck[k] = -18.0 * amount;
    }
    for (int i = 0; i < 3; i++)
        add_rotation(b, spine[i], AMX_TRACK_KIND_LINEAR, times, bend, KEYS);
    add_rotation(b, "Neck", AMX_TRACK_KIND_LINEAR, times, neck, KEYS);
}

/* ---- animations, set, asset ---- */

static amx_result finish_animation(anim_builder *b, const char *name, amx_animation **out)
{
    if (b->status == AMX_OK) {
        amx_animation_desc desc = {0};
        desc.name = name;
        desc.track_names = b->name_ptrs;
        desc.tracks = b->tracks;
        desc.track_count = b->count;
        b->status = amx_animation_create(&desc, NULL, out, b->err);
        if (b->status == AMX_OK)
            return AMX_OK;
    }
    for (uint32_t i = 0; i < b->count; i++)
        amx_track_free(b->tracks[i]);
    return b->status;
}

static amx_result build_animation(int which, amx_animation **out, amx_error *err)
{
    static const char *const names[] = {"walk", "run", "shoot", "bow"};
    anim_builder b;
    memset(&b, 0, sizeof b);
    b.err = err;
    if (which == 0)
        add_gait(&b, &walk_gait, AMX_TRACK_KIND_TCB);
    else if (which == 1)
        add_gait(&b, &run_gait, AMX_TRACK_KIND_BEZIER);
    else if (which == 2)
        add_shoot(&b);
    else
        add_bow(&b);
    return finish_animation(&b, names[which], out);
}

static amx_result build_set(const amx_skeleton *skel, amx_animation_set **out, amx_error *err)
{
    amx_animation *anims[4] = {NULL, NULL, NULL, NULL};
    amx_weight_template *upper = NULL;
    amx_result r = AMX_OK;
    for (int i = 0; i < 4 && r == AMX_OK; i++)
        r = build_animation(i, &anims[i], err);
    if (r == AMX_OK)
        r = amx_weight_template_from_subtree(skel, "upper_body", "", CLI_DEMO_UPPER_BONE, 1.0f, 0.0f, 0, NULL,
                                             &upper, err);
    if (r == AMX_OK) {
        amx_animation_set_desc desc = {anims, 4, &upper, 1};
        r = amx_animation_set_create(&desc, NULL, out, err);
    }
    if (r != AMX_OK) {
        for (int i = 0; i < 4; i++)
            amx_animation_free(anims[i]);
        amx_weight_template_free(upper);
    }
    return r;
}

amx_result cli_demo_character_create(amx_asset **out, amx_error *err)
{
    amx_skeleton *skel = NULL;
    amx_animation_set *set = NULL;
    amx_result r = create_skeleton(&skel, err);
    if (r == AMX_OK)
        r = build_set(skel, &set, err);
    if (r == AMX_OK) {
        const char *names[] = {CLI_DEMO_SKELETON};
        amx_asset_desc desc = {set, &skel, names, 1};
        r = amx_asset_create(&desc, NULL, out, err);
    }
    if (r != AMX_OK) {
        amx_animation_set_free(set);
        amx_skeleton_free(skel);
    }
    return r;
}
