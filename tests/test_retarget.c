/* Retargeting: a walk built for one skeleton, converted for skeletons of the
 * same topology with other proportions, bone names, local axes and an extra
 * root. Expectations are independent of the conversion: the target skeleton
 * is built as the source scaled by 2 (and rotated by its extra root), with
 * every bone's local axes turned by a known X_b, so at every time the
 * target's joints, played through a mixer and computed by the skeleton, must
 * sit at the source's joints scaled by 2 (then moved by the root) and its bone
 * frames must be the source's turned by X_b. */
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

/* ---- double helpers ---- */

typedef struct dvec {
    double x, y, z;
} dvec;

static dvec dsub(dvec a, dvec b) { return (dvec){a.x - b.x, a.y - b.y, a.z - b.z}; }
static double dlen(dvec a) { return sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

static amx_quat qaxis(double ax, double ay, double az, double deg)
{
    double n = sqrt(ax * ax + ay * ay + az * az), half = deg * 3.14159265358979323846 / 360.0, s = sin(half) / n;
    return amx_quat_make((float)(ax * s), (float)(ay * s), (float)(az * s), (float)cos(half));
}

static double qdot(amx_quat a, amx_quat b)
{
    return (double)a.x * (double)b.x + (double)a.y * (double)b.y + (double)a.z * (double)b.z + (double)a.w * (double)b.w;
}

/* Angle between two rotations (radians). */
static double rotation_distance(amx_quat a, amx_quat b)
{
    double d = fabs(qdot(a, b)) / sqrt(qdot(a, a) * qdot(b, b));
    return 2.0 * acos(d > 1.0 ? 1.0 : d);
}

static dvec mat_translation(const amx_mat34 *m) { return (dvec){(double)m->m[9], (double)m->m[10], (double)m->m[11]}; }

/* ---- the source skeleton ---- */

enum { HIPS, SPINE, LUPLEG, LLEG, LFOOT, RUPLEG, RLEG, RFOOT, BONES };

static const char *const bone_names[BONES] = {"Hips", "Spine", "LeftUpLeg", "LeftLeg",
                                              "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot"};
static const int32_t bone_parents[BONES] = {-1, HIPS, HIPS, LUPLEG, LLEG, HIPS, RUPLEG, RLEG};

static amx_vec3 source_pos(int b)
{
    static const float p[BONES][3] = {{0, 0, 1},      {0, 0, 0.2f},   {0.1f, 0, -0.05f}, {0, 0, -0.45f},
                                      {0, 0, -0.45f}, {-0.1f, 0, -0.05f}, {0, 0, -0.45f}, {0, 0, -0.45f}};
    return amx_vec3_make(p[b][0], p[b][1], p[b][2]);
}

static amx_quat source_rot(int b)
{
    switch (b) {
    case HIPS: return qaxis(0, 0, 1, 10);
    case SPINE: return qaxis(1, 0, 0, 5);
    case LUPLEG: return qaxis(0, 1, 0, 8);
    case LFOOT: return qaxis(1, 0, 0, -20);
    case RUPLEG: return qaxis(0, 1, 0, -8);
    default: return amx_quat_identity();
    }
}

static amx_skeleton *make_skeleton(const amx_bone_desc *b, uint32_t n)
{
    amx_skeleton *s = NULL;
    amx_error err;
    amx_result r = amx_skeleton_create(b, n, NULL, &s, &err);
    CHECK_MSG(r == AMX_OK, "skeleton: %s", r == AMX_OK ? "" : err.message);
    return s;
}

/* scale 1: the source; 2: the plain doubled target (same names and axes). */
static amx_skeleton *plain_skeleton(float scale)
{
    amx_bone_desc b[BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < BONES; i++) {
        b[i].name = bone_names[i];
        b[i].parent = bone_parents[i];
        b[i].pos = amx_vec3_scale(source_pos(i), scale);
        b[i].rot = source_rot(i);
    }
    return make_skeleton(b, BONES);
}

/* X_b: how much each target bone's local axes are turned from the source's. */
static amx_quat roll(int b)
{
    return qaxis(0.3 + 0.1 * b, 1.0 - 0.2 * b, 0.5, 25.0 * b - 70.0);
}

#define ARMATURE_ROT qaxis(0, 0, 1, 90)
#define ARMATURE_POS amx_vec3_make(3.0f, -1.0f, 0.5f)

/* "Armature" (turned 90 deg about z, moved) -> "mixamorig:<bone>" for every
 * source bone, twice as big, with local axes turned by X_b:
 * rest_rot = X_parent^-1 source_rot X_b, pos = 2 X_parent^-1 source_pos. */
static char rig_names[BONES][32];

static amx_skeleton *rig_skeleton(void)
{
    amx_bone_desc b[BONES + 1];
    memset(b, 0, sizeof b);
    b[0].name = "Armature";
    b[0].parent = -1;
    b[0].pos = ARMATURE_POS;
    b[0].rot = ARMATURE_ROT;
    for (int i = 0; i < BONES; i++) {
        snprintf(rig_names[i], sizeof rig_names[i], "mixamorig:%s", bone_names[i]);
        amx_quat xp = bone_parents[i] < 0 ? amx_quat_identity() : roll(bone_parents[i]);
        amx_quat xp_inv = amx_quat_conjugate(xp);
        b[i + 1].name = rig_names[i];
        b[i + 1].parent = bone_parents[i] < 0 ? 0 : bone_parents[i] + 1;
        b[i + 1].rot = amx_quat_normalize(amx_quat_mul(xp_inv, amx_quat_mul(source_rot(i), roll(i))));
        b[i + 1].pos = amx_vec3_scale(amx_quat_rotate(xp_inv, source_pos(i)), 2.0f);
    }
    return make_skeleton(b, BONES + 1);
}

/* ---- the walk ---- */

typedef struct track_list {
    const char *names[24];
    amx_track *tracks[24];
    uint32_t count;
} track_list;

static void add_track(track_list *l, const char *name, const amx_track_desc *d)
{
    amx_track *t = NULL;
    amx_error err;
    amx_result r = amx_track_create(d, NULL, &t, &err);
    CHECK_MSG(r == AMX_OK, "track %s: %s", name, r == AMX_OK ? "" : err.message);
    l->names[l->count] = name;
    l->tracks[l->count++] = t;
}

static amx_track_desc keyed(amx_track_kind kind, amx_type type, uint32_t n, const float *times)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = type;
    d.key_count = n;
    d.times = times;
    return d;
}

static amx_animation *make_animation(track_list *l, const char *name)
{
    amx_animation_desc d;
    memset(&d, 0, sizeof d);
    d.name = name;
    d.track_names = l->names;
    d.tracks = l->tracks;
    d.track_count = l->count;
    amx_animation *a = NULL;
    amx_error err;
    amx_result r = amx_animation_create(&d, NULL, &a, &err);
    CHECK_MSG(r == AMX_OK, "animation: %s", r == AMX_OK ? "" : err.message);
    return a;
}

static const float t3[3] = {0.0f, 0.5f, 1.0f};
static const float t4[4] = {0.0f, 0.3f, 0.6f, 1.0f};

static amx_quat rest_times(int bone, amx_quat q) { return amx_quat_normalize(amx_quat_mul(source_rot(bone), q)); }

/* One stride per second (Hips.pos x: 0 -> 1), every track kind. */
static amx_animation *make_walk(void)
{
    track_list l;
    memset(&l, 0, sizeof l);
    amx_track_desc d;

    static amx_vec3 hips_pos[3];
    hips_pos[0] = amx_vec3_make(0.0f, 0.0f, 1.0f);
    hips_pos[1] = amx_vec3_make(0.5f, 0.0f, 1.03f);
    hips_pos[2] = amx_vec3_make(1.0f, 0.0f, 1.0f);
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, 3, t3);
    d.values.v3 = hips_pos;
    add_track(&l, "Hips.pos", &d);

    amx_quat hips_rot[3] = {rest_times(HIPS, qaxis(0, 0, 1, -5)), rest_times(HIPS, qaxis(0, 0, 1, 5)),
                            rest_times(HIPS, qaxis(0, 0, 1, -5))};
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_QUAT, 3, t3);
    d.values.q = hips_rot;
    add_track(&l, "Hips.rotquat", &d);

    amx_vec3 spine_pos[3] = {{0, 0, 0.2f}, {0.01f, 0, 0.21f}, {0, 0.005f, 0.2f}};
    float spine_in[9] = {0.1f, 0, 0.05f, 0, 0.02f, 0, -0.1f, 0, 0}, spine_out[9] = {0.05f, 0.01f, 0, 0, 0, 0.03f, 0, 0, 0.1f};
    d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_VEC3, 3, t3);
    d.values.v3 = spine_pos;
    d.in_tangents = spine_in;
    d.out_tangents = spine_out;
    add_track(&l, "Spine.pos", &d);

    amx_quat spine_rot[3] = {rest_times(SPINE, qaxis(1, 0, 0, 3)), rest_times(SPINE, qaxis(1, 0, 0, -3)),
                             rest_times(SPINE, qaxis(0, 1, 0, 3))};
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_QUAT, 3, t3);
    d.values.q = spine_rot;
    add_track(&l, "Spine.rotquat", &d);

    amx_vec3 spine_scale[3] = {{1, 1, 1}, {1.1f, 1.1f, 1.1f}, {1, 1, 1}};
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, 3, t3);
    d.values.v3 = spine_scale;
    add_track(&l, "Spine.scale", &d);

    amx_quat lupleg[3] = {rest_times(LUPLEG, qaxis(1, 0, 0, 30)), rest_times(LUPLEG, qaxis(1, 0.1, 0, -30)),
                          rest_times(LUPLEG, qaxis(1, 0, 0, 30))};
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_QUAT, 3, t3);
    d.values.q = lupleg;
    d.loop = true;
    add_track(&l, "LeftUpLeg.rotquat", &d);

    amx_quat lleg[4] = {qaxis(1, 0, 0, 10), qaxis(1, 0, 0, 50), qaxis(1, 0.2, 0, 25), qaxis(1, 0, 0, 10)};
    d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 4, t4);
    d.values.q = lleg;
    add_track(&l, "LeftLeg.rotquat", &d);

    d = keyed(AMX_TRACK_KIND_DEFAULT, AMX_TYPE_QUAT, 0, NULL);
    d.default_value = amx_value_quat(rest_times(LFOOT, qaxis(1, 0, 0, 15)));
    add_track(&l, "LeftFoot.rotquat", &d);

    amx_angle_axis rupleg[4] = {{{1, 0, 0}, 0.5f}, {{1, 0.2f, 0}, -1.0f}, {{0, 1, 0}, 0.3f}, {{0, 0, 1}, 7.0f}};
    amx_tcb tcb[4] = {{0, 0, 0, 0, 0}, {0.3f, -0.2f, 0.1f, 0.2f, 0}, {0, 0.5f, 0, 0, 0.3f}, {0, 0, 0, 0, 0}};
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, 4, t4);
    d.values.aa = rupleg;
    d.tcb = tcb;
    add_track(&l, "RightUpLeg.rotquat", &d);

    amx_quat rleg[3] = {qaxis(1, 0, 0, 20), qaxis(1, 0, 0, 60), qaxis(1, 0, 0.3, 20)};
    float rleg_in[12] = {0.1f, 0, 0, 0, 0.5f, 0.1f, 0, -0.1f, 0, 0, 0.2f, 0};
    float rleg_out[12] = {0.2f, 0, 0.1f, 0, -0.3f, 0, 0, 0.1f, 0, 0.1f, 0, 0};
    d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 3, t3);
    d.values.q = rleg;
    d.in_tangents = rleg_in;
    d.out_tangents = rleg_out;
    add_track(&l, "RightLeg.rotquat", &d);

    amx_vec3 rfoot[4] = {{0, 0, -0.45f}, {0.02f, 0, -0.44f}, {0, 0.01f, -0.45f}, {0, 0, -0.46f}};
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_VEC3, 4, t4);
    d.values.v3 = rfoot;
    add_track(&l, "RightFoot.pos", &d);

    float smile[2] = {0.0f, 1.0f};
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, t3 + 1);
    d.values.f = smile;
    add_track(&l, "Face.smile", &d);
    return make_animation(&l, "walk");
}

static amx_retarget_desc retarget_desc(const amx_skeleton *source, const amx_skeleton *target,
                                       const amx_animation *anim)
{
    amx_retarget_desc d;
    memset(&d, 0, sizeof d);
    d.source = source;
    d.target = target;
    d.animation = anim;
    return d;
}

static amx_animation *retarget(const amx_retarget_desc *d)
{
    amx_animation *out = NULL;
    amx_error err;
    amx_result r = amx_retarget_animation(d, NULL, &out, &err);
    CHECK_MSG(r == AMX_OK, "retarget: %s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    return out;
}

static const amx_track *track_named(const amx_animation *a, const char *name)
{
    uint32_t i;
    if (amx_animation_find_track(a, name, &i) != AMX_OK)
        return NULL;
    return amx_animation_track(a, i);
}

static amx_value eval(const amx_track *t, float time)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    CHECK_RESULT(amx_track_eval(t, time, NULL, &v), AMX_OK);
    return v;
}

/* ---- tests ---- */

TEST(doubled_skeleton_doubles_the_stride)
{
    amx_skeleton *source = plain_skeleton(1.0f), *target = plain_skeleton(2.0f);
    amx_animation *walk = make_walk();
    amx_retarget_desc d = retarget_desc(source, target, walk);
    amx_animation *out = retarget(&d);
    CHECK(strcmp(amx_animation_name(out), "walk") == 0);
    CHECK_EQ_INT(amx_animation_track_count(out), amx_animation_track_count(walk));
    const amx_track *src = track_named(walk, "Hips.pos"), *dst = track_named(out, "Hips.pos");
    CHECK(dst != NULL);
    amx_vec3 s0 = eval(src, 0.0f).as.v3, s1 = eval(src, 1.0f).as.v3, d0 = eval(dst, 0.0f).as.v3,
             d1 = eval(dst, 1.0f).as.v3;
    CHECK_NEAR(d1.x - d0.x, 2.0 * (double)(s1.x - s0.x), 1e-5);
    CHECK_NEAR(d1.x - d0.x, 2.0, 1e-5);
    CHECK_NEAR(d0.z, 2.0, 1e-5);
    for (float t = 0.0f; t <= 1.0f; t += 0.125f) {
        amx_vec3 s = eval(src, t).as.v3, v = eval(dst, t).as.v3;
        CHECK_NEAR(v.x, 2.0 * (double)s.x, 1e-5);
        CHECK_NEAR(v.z, 2.0 * (double)s.z, 1e-5);
    }
    /* same rest orientations: rotations unchanged, in both modes; others copied */
    amx_retarget_desc dl = d;
    dl.rotation = AMX_RETARGET_ROTATION_LOCAL;
    amx_animation *local = retarget(&dl);
    for (uint32_t i = 0; i < amx_animation_track_count(walk); i++) {
        const char *name = amx_animation_track_name(walk, i);
        const amx_track *a = amx_animation_track(walk, i), *b = track_named(out, name), *c = track_named(local, name);
        CHECK_MSG(b && c, "missing %s", name);
        if (!b || !c || amx_track_get_type(a) != AMX_TYPE_QUAT)
            continue;
        CHECK_EQ_INT(amx_track_get_kind(b), amx_track_get_kind(a));
        for (float t = -0.25f; t <= 1.25f; t += 0.05f) {
            CHECK_NEAR(rotation_distance(eval(a, t).as.q, eval(b, t).as.q), 0.0, 2e-4);
            CHECK_NEAR(rotation_distance(eval(a, t).as.q, eval(c, t).as.q), 0.0, 2e-4);
        }
    }
    CHECK_NEAR(eval(track_named(out, "Face.smile"), 0.75f).as.f, 0.5, 1e-6);
    CHECK_NEAR(eval(track_named(out, "Spine.scale"), 0.5f).as.v3.y, 1.1, 1e-6);
    /* translation_scale replaces the bone-length ratios */
    d.translation_scale = 3.0f;
    d.name = "walk3";
    amx_animation *triple = retarget(&d);
    CHECK(strcmp(amx_animation_name(triple), "walk3") == 0);
    amx_vec3 e0 = eval(track_named(triple, "Hips.pos"), 0.0f).as.v3, e1 = eval(track_named(triple, "Hips.pos"), 1.0f).as.v3;
    CHECK_NEAR(e1.x - e0.x, 3.0, 1e-5);
    CHECK_NEAR(e0.z, 2.0, 1e-5); /* offsets from the target's rest: 2 + 3 * 0 */
    amx_animation_free(triple);
    amx_animation_free(local);
    amx_animation_free(out);
    amx_animation_free(walk);
    amx_skeleton_free(source);
    amx_skeleton_free(target);
}

/* A skeleton instance playing one animation through its own mixer. */
typedef struct player {
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_skeleton_instance *inst;
} player;

static void player_init(player *p, const amx_skeleton *s, amx_animation *anim)
{
    memset(p, 0, sizeof *p);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_error err;
    amx_result r = amx_animation_set_create(&sd, NULL, &p->set, &err);
    CHECK_MSG(r == AMX_OK, "set: %s", r == AMX_OK ? "" : err.message);
    amx_mixer_desc md = {p->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &p->mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &p->inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(p->inst, p->mixer, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(p->mixer, 0, 0), AMX_OK);
}

static const amx_mat34 *player_pose(player *p, float time)
{
    CHECK_RESULT(amx_mixer_set_slot_time(p->mixer, 0, time), AMX_OK);
    amx_mixer_eval(p->mixer, AMX_EVAL_ALL);
    amx_skeleton_instance_compute(p->inst, NULL);
    return amx_skeleton_instance_model_matrices(p->inst);
}

static void player_free(player *p)
{
    amx_mixer_free(p->mixer);
    amx_skeleton_instance_free(p->inst);
    amx_animation_set_free(p->set);
}

TEST(rig_with_other_names_axes_and_root_moves_alike)
{
    amx_skeleton *source = plain_skeleton(1.0f), *target = rig_skeleton();
    amx_animation *walk = make_walk();
    amx_retarget_bone_pair pairs[BONES];
    for (int i = 0; i < BONES; i++) {
        pairs[i].source = bone_names[i];
        pairs[i].target = rig_names[i];
    }
    amx_retarget_desc d = retarget_desc(source, target, walk);
    d.bone_map = pairs;
    d.bone_map_count = BONES;
    amx_animation *out = retarget(&d);
    CHECK_EQ_INT(amx_animation_track_count(out), amx_animation_track_count(walk));
    CHECK(track_named(out, "mixamorig:RightUpLeg.rotquat") != NULL);
    CHECK(track_named(out, "Face.smile") != NULL);
    d.rotation = AMX_RETARGET_ROTATION_LOCAL;
    amx_animation *local = retarget(&d);
    player ps, pt; /* the sets own their animations */
    player_init(&ps, source, make_walk());
    player_init(&pt, target, out);
    amx_mat34 armature = amx_mat34_from_trs(ARMATURE_POS, ARMATURE_ROT, amx_vec3_make(1.0f, 1.0f, 1.0f));
    double worst_pos = 0.0, worst_rot = 0.0;
    for (float t = 0.0f; t <= 1.0f; t += 1.0f / 32.0f) {
        amx_mat34 src[BONES];
        memcpy(src, player_pose(&ps, t), sizeof src);
        const amx_mat34 *dst = player_pose(&pt, t);
        for (int b = 0; b < BONES; b++) {
            /* joint: Armature * (2 * source joint) */
            amx_vec3 p = amx_vec3_make(2.0f * src[b].m[9], 2.0f * src[b].m[10], 2.0f * src[b].m[11]);
            amx_vec3 e = amx_mat34_transform_point(&armature, p);
            dvec expect = {(double)e.x, (double)e.y, (double)e.z}, got = mat_translation(&dst[b + 1]);
            double dp = dlen(dsub(expect, got));
            worst_pos = dp > worst_pos ? dp : worst_pos;
            /* frame: Armature_rot * source frame * X_b (scale removed) */
            amx_quat qs = amx_quat_from_mat34(&src[b]), qt = amx_quat_from_mat34(&dst[b + 1]);
            amx_quat want = amx_quat_mul(ARMATURE_ROT, amx_quat_mul(qs, roll(b)));
            double dr = rotation_distance(want, qt);
            worst_rot = dr > worst_rot ? dr : worst_rot;
        }
    }
    CHECK_MSG(worst_pos <= 1e-4, "joints differ by %g", worst_pos);
    CHECK_MSG(worst_rot <= 1e-4, "frames differ by %g rad", worst_rot);
    player_free(&pt);
    player_free(&ps);
    /* the plain formula (LOCAL) ignores the axes: it cannot match this rig */
    player_init(&ps, source, make_walk());
    player_init(&pt, target, local);
    const amx_mat34 *a = player_pose(&ps, 0.5f);
    amx_vec3 foot = amx_mat34_transform_point(&armature, amx_vec3_make(2.0f * a[LFOOT].m[9], 2.0f * a[LFOOT].m[10],
                                                                       2.0f * a[LFOOT].m[11]));
    const amx_mat34 *b = player_pose(&pt, 0.5f);
    CHECK(dlen(dsub((dvec){(double)foot.x, (double)foot.y, (double)foot.z}, mat_translation(&b[LFOOT + 1]))) > 1e-2);
    player_free(&pt);
    player_free(&ps);
    amx_animation_free(walk);
    amx_skeleton_free(source);
    amx_skeleton_free(target);
}

TEST(names_prefixes_and_dropped_bones)
{
    amx_skeleton *source = plain_skeleton(1.0f), *target = plain_skeleton(2.0f);
    amx_animation *walk = make_walk();
    /* map_only with a partial map: only the Hips and Spine tracks (and other objects') stay */
    amx_retarget_bone_pair pairs[2] = {{"Hips", "Hips"}, {"Spine", "Spine"}};
    amx_retarget_desc d = retarget_desc(source, target, walk);
    d.bone_map = pairs;
    d.bone_map_count = 2;
    d.map_only = true;
    amx_animation *out = retarget(&d);
    CHECK_EQ_INT(amx_animation_track_count(out), 6);
    CHECK(track_named(out, "LeftLeg.rotquat") == NULL);
    CHECK(track_named(out, "Spine.scale") != NULL);
    CHECK(track_named(out, "Face.smile") != NULL);
    amx_animation_free(out);

    /* prefixes: "src:" tracks renamed "dst:", another prefix copied as it is */
    track_list l;
    memset(&l, 0, sizeof l);
    amx_vec3 pos[2] = {{0, 0, 1}, {1, 0, 1}};
    amx_track_desc td = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, 2, t3 + 1);
    td.values.v3 = pos;
    add_track(&l, "src:Hips.pos", &td);
    add_track(&l, "other:Hips.pos", &td);
    add_track(&l, "src:Nobody.pos", &td);
    add_track(&l, "src:Hips.color", &td);
    add_track(&l, "src:Hips", &td);
    amx_animation *anim = make_animation(&l, "prefixed");
    d = retarget_desc(source, target, anim);
    d.source_prefix = "src:";
    d.target_prefix = "dst:";
    out = retarget(&d);
    CHECK_EQ_INT(amx_animation_track_count(out), 5);
    const amx_track *moved = track_named(out, "dst:Hips.pos");
    CHECK(moved != NULL);
    if (moved)
        CHECK_NEAR(eval(moved, 1.0f).as.v3.x, 2.0, 1e-5);
    CHECK(track_named(out, "other:Hips.pos") != NULL);
    CHECK(track_named(out, "src:Nobody.pos") != NULL);
    CHECK(track_named(out, "src:Hips.color") != NULL);
    CHECK(track_named(out, "src:Hips") != NULL);
    CHECK_NEAR(eval(track_named(out, "other:Hips.pos"), 1.0f).as.v3.x, 1.0, 0.0);
    amx_animation_free(out);
    amx_animation_free(anim);
    amx_animation_free(walk);
    amx_skeleton_free(source);
    amx_skeleton_free(target);
}

/* A target whose LeftLeg hangs from the Hips: not the same topology. */
static amx_skeleton *other_topology(void)
{
    amx_bone_desc b[BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < BONES; i++) {
        b[i].name = bone_names[i];
        b[i].parent = bone_parents[i];
        b[i].pos = source_pos(i);
    }
    b[LLEG].parent = HIPS;
    return make_skeleton(b, BONES);
}

TEST(errors)
{
    amx_skeleton *source = plain_skeleton(1.0f), *target = plain_skeleton(2.0f), *other = other_topology();
    amx_animation *walk = make_walk();
    amx_animation *sentinel = (amx_animation *)(uintptr_t)0x1234, *out = sentinel;
    amx_retarget_desc good = retarget_desc(source, target, walk), d;
    amx_error err;
    CHECK_RESULT(amx_retarget_animation(NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_retarget_animation(&good, NULL, NULL, &err), AMX_ERR_INVALID_ARGUMENT);
    d = good, d.source = NULL;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    d = good, d.animation = NULL;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    d = good, d.bone_map_count = 1;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    d = good, d.rotation = AMX_RETARGET_ROTATION_COUNT;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    d = good, d.translation_scale = NAN;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_NON_FINITE);
    d = good, d.translation_scale = -1.0f;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_VALUE_RANGE);
    amx_retarget_bone_pair bad[2] = {{"Hips", NULL}, {"Hips", "Hips"}};
    d = good, d.bone_map = bad, d.bone_map_count = 1;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    amx_retarget_bone_pair unknown[1] = {{"Hips", "Pelvis"}};
    d = good, d.bone_map = unknown, d.bone_map_count = 1;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_NOT_FOUND);
    CHECK(strstr(err.message, "Pelvis") != NULL);
    amx_retarget_bone_pair twice[2] = {{"Hips", "Hips"}, {"Hips", "Spine"}};
    d = good, d.bone_map = twice, d.bone_map_count = 2;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_DUPLICATE_NAME);
    d = good, d.target = other;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_INVALID_DATA);
    CHECK(strstr(err.message, "LeftLeg") != NULL);
    /* a float "Hips.pos" */
    track_list l;
    memset(&l, 0, sizeof l);
    float f[1] = {1.0f};
    amx_track_desc td = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 1, t3);
    td.values.f = f;
    add_track(&l, "Hips.pos", &td);
    amx_animation *wrong = make_animation(&l, "wrong");
    d = good, d.animation = wrong;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &out, &err), AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(err.message, "Hips.pos") != NULL);
    CHECK(out == sentinel);
    amx_animation_free(wrong);
    amx_animation_free(walk);
    amx_skeleton_free(source);
    amx_skeleton_free(target);
    amx_skeleton_free(other);
}

TEST(out_of_memory_leaves_nothing)
{
    amx_skeleton *source = plain_skeleton(1.0f), *target = rig_skeleton();
    amx_animation *walk = make_walk();
    amx_retarget_bone_pair pairs[BONES];
    for (int i = 0; i < BONES; i++) {
        pairs[i].source = bone_names[i];
        pairs[i].target = rig_names[i];
    }
    amx_retarget_desc d = retarget_desc(source, target, walk);
    d.bone_map = pairs;
    d.bone_map_count = BONES;
    int failures = 0;
    for (long n = 1; n < 200; n++) {
        amx_test_allocator a;
        amx_test_allocator_init(&a, n);
        amx_animation *out = NULL;
        amx_result r = amx_retarget_animation(&d, &a.allocator, &out, NULL);
        if (r == AMX_OK) {
            amx_animation_free(out);
            CHECK_EQ_INT(a.live_blocks, 0);
            break;
        }
        failures++;
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(out == NULL);
        CHECK_EQ_INT(a.live_blocks, 0);
    }
    CHECK(failures > 10);
    amx_animation_free(walk);
    amx_skeleton_free(source);
    amx_skeleton_free(target);
}

TEST_MAIN(TEST_ENTRY(doubled_skeleton_doubles_the_stride), TEST_ENTRY(rig_with_other_names_axes_and_root_moves_alike),
          TEST_ENTRY(names_prefixes_and_dropped_bones), TEST_ENTRY(errors), TEST_ENTRY(out_of_memory_leaves_nothing))
