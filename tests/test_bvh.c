/* BVH importer: the CMU file against three.js's sampled reference, the shared
 * files, hand-made files with rotations composed by hand, every channel
 * order, malformed input (codes, line numbers, no leak, output untouched),
 * truncation at every byte and allocation-failure injection. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/asset.h"
#include "animix/bvh.h"
#include "animix/math.h"
#include "animix/skeleton.h"
#include "animix/track.h"
#include "harness.h"

static int sentinel_object;
#define SENTINEL ((amx_asset *)(void *)&sentinel_object)

/* Two joints, position channels on the root, an End Site; 2 frames at 0.5 s.
 * Frame 0: Hips at (10, 20, 30) rotated Rz(90) Rx(90), Arm at rest;
 * frame 1: Hips at (-1, -2, -3) unrotated, Arm rotated Rz(90) Rx(90). */
static const char k_two_joints[] = "HIERARCHY\n"
                                   "ROOT Hips\n"
                                   "{\n"
                                   "  OFFSET 1 2 3\n"
                                   "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                   "  JOINT Arm\n"
                                   "  {\n"
                                   "    OFFSET 0 5 0\n"
                                   "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                                   "    End Site\n"
                                   "    {\n"
                                   "      OFFSET 0 1 0\n"
                                   "    }\n"
                                   "  }\n"
                                   "}\n"
                                   "MOTION\n"
                                   "Frames: 2\n"
                                   "Frame Time: 0.5\n"
                                   "10 20 30 90 90 0 0 0 0\n"
                                   "-1 -2 -3 0 0 0 90 90 0\n";

/* Loads `size` bytes from an exact-size heap copy (no NUL after them, so a
 * read past the end is caught by the address sanitizer). */
static amx_result load_bytes(const char *text, size_t size, const amx_bvh_options *options,
                             const amx_allocator *allocator, amx_asset **out, amx_error *err)
{
    char *copy = (char *)malloc(size ? size : 1);
    if (!copy)
        return AMX_ERR_OUT_OF_MEMORY;
    if (size)
        memcpy(copy, text, size);
    amx_result r = amx_bvh_load(copy, size, "clip", options, allocator, out, err);
    free(copy);
    return r;
}

static amx_asset *load_ok(const char *text, amx_test_allocator *ta)
{
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = load_bytes(text, strlen(text), NULL, &ta->allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "load: %s (%s)", amx_result_name(r), r == AMX_OK ? "" : err.message);
    return r == AMX_OK ? asset : NULL;
}

static const amx_animation *first_animation(const amx_asset *asset)
{
    return amx_animation_set_animation(amx_asset_animation_set(asset), 0);
}

static const amx_track *find_track(const amx_animation *anim, const char *name)
{
    uint32_t index = 0;
    if (amx_animation_find_track(anim, name, &index) != AMX_OK)
        return NULL;
    return amx_animation_track(anim, index);
}

static amx_value eval_at(const amx_track *track, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    amx_result r = amx_track_eval(track, t, NULL, &v);
    CHECK_RESULT(r, AMX_OK);
    return v;
}

static void check_quat_near(amx_quat got, amx_quat want, double eps)
{
    if (amx_quat_dot(got, want) < 0.0f)
        got = amx_quat_make(-got.x, -got.y, -got.z, -got.w);
    CHECK_NEAR(got.x, want.x, eps);
    CHECK_NEAR(got.y, want.y, eps);
    CHECK_NEAR(got.z, want.z, eps);
    CHECK_NEAR(got.w, want.w, eps);
}

static void check_vec3_near(amx_vec3 got, amx_vec3 want, double eps)
{
    CHECK_NEAR(got.x, want.x, eps);
    CHECK_NEAR(got.y, want.y, eps);
    CHECK_NEAR(got.z, want.z, eps);
}

/* ---- the three.js reference ----
 * three.js keys are at float32(k * dt), as ours, but the reference was sampled
 * at the double time k * float32(dt) (fitted on the root's raw positions: it
 * predicts the reference's offsets from the keys, 0 to 2.3e-4 of a frame, to
 * within 1e-5 of a frame). That offset moves fast joints by up to ~2e-5, so
 * the reference is compared twice: with our keys exactly, and with our keys
 * interpolated (in double) to that sampling time; the acceptance bound 1e-5
 * applies to the latter. */

typedef struct worst_error {
    double value;
    long frame;
    char joint[64];
    const char *what;
    double got, want;
} worst_error;

typedef struct reference_errors {
    worst_error at_key_t, at_key_q;     /* our keys as they are */
    worst_error sampled_t, sampled_q;   /* our keys at three.js's sampling time */
    long rows;
} reference_errors;

static void note_error(worst_error *w, double e, long frame, const char *joint, const char *what, double got,
                       double want)
{
    if (e > w->value) {
        w->value = e;
        w->frame = frame;
        snprintf(w->joint, sizeof w->joint, "%s", joint);
        w->what = what;
        w->got = got;
        w->want = want;
    }
}

/* Translation error relative to magnitude, quaternion error after sign alignment. */
static void note_row_errors(worst_error *wt, worst_error *wq, long frame, const char *joint, const double p[3],
                            const double r[4], const double t[3], const double q[4])
{
    static const char *const t_names[3] = {"tx", "ty", "tz"};
    static const char *const q_names[4] = {"qx", "qy", "qz", "qw"};
    for (int i = 0; i < 3; i++)
        note_error(wt, fabs(p[i] - t[i]) / (fabs(t[i]) > 1.0 ? fabs(t[i]) : 1.0), frame, joint, t_names[i], p[i], t[i]);
    double dot = r[0] * q[0] + r[1] * q[1] + r[2] * q[2] + r[3] * q[3];
    double s = dot < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; i++)
        note_error(wq, fabs(s * r[i] - q[i]), frame, joint, q_names[i], s * r[i], q[i]);
}

/* Key k of a vec3 (dim 3) or quat (dim 4) track as doubles; the rest value
 * when there is no track. */
static void key_values(const amx_track *track, uint32_t k, const double rest[4], int dim, double out[4])
{
    if (!track) {
        memcpy(out, rest, 4 * sizeof(double));
        return;
    }
    amx_value v = eval_at(track, amx_track_key_time(track, k));
    const float *f = dim == 3 ? &v.as.v3.x : &v.as.q.x;
    for (int i = 0; i < dim; i++)
        out[i] = (double)f[i];
}

/* a + (b - a) f for vectors (dim 3); slerp on the shortest arc for quaternions (dim 4). */
static void lerp_values(const double a[4], const double b[4], double f, int dim, double out[4])
{
    double wa = 1.0 - f, wb = f;
    if (dim == 4) {
        double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        double sign = dot < 0.0 ? -1.0 : 1.0;
        double omega = acos(fabs(dot) < 1.0 ? fabs(dot) : 1.0);
        if (omega > 1e-9) {
            wa = sin((1.0 - f) * omega) / sin(omega);
            wb = sin(f * omega) / sin(omega);
        }
        wb *= sign;
    }
    for (int i = 0; i < dim; i++)
        out[i] = a[i] * wa + b[i] * wb;
}

/* Compares one CSV row (frame, joint, translation, rotation) with the asset. */
static void compare_reference_row(const amx_asset *asset, long frame, double csv_time, const char *joint,
                                  const double t[3], const double q[4], reference_errors *e)
{
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = first_animation(asset);
    uint32_t bone = 0;
    if (amx_skeleton_find_bone(skel, joint, &bone) != AMX_OK) {
        CHECK_MSG(0, "reference joint '%s' not in the skeleton", joint);
        return;
    }
    amx_bone_desc rest;
    amx_skeleton_bone(skel, bone, &rest);
    char name[96];
    snprintf(name, sizeof name, "%s.pos", joint);
    const amx_track *pos_track = find_track(anim, name);
    snprintf(name, sizeof name, "%s.rotquat", joint);
    const amx_track *rot_track = find_track(anim, name);
    uint32_t k = (uint32_t)frame;
    if (!rot_track || k + 1 >= amx_track_key_count(rot_track)) {
        CHECK_MSG(0, "no rotation keys %u and %u for '%s'", k, k + 1, joint);
        return;
    }
    double tk = (double)amx_track_key_time(rot_track, k);
    CHECK_NEAR(tk, csv_time, 2e-6 * (csv_time > 1.0 ? csv_time : 1.0));
    const double rest_pos[4] = {(double)rest.pos.x, (double)rest.pos.y, (double)rest.pos.z, 0.0};
    const double identity[4] = {0.0, 0.0, 0.0, 1.0};
    double pk[4], rk[4];
    key_values(pos_track, k, rest_pos, 3, pk);
    key_values(rot_track, k, identity, 4, rk);
    note_row_errors(&e->at_key_t, &e->at_key_q, frame, joint, pk, rk, t, q);
    /* three.js's sampling time, and the key segment [a, a + 1] holding it */
    double ts = (double)frame * (double)0.0083333f;
    uint32_t a = ts < tk && k > 0 ? k - 1 : k;
    double ta = (double)amx_track_key_time(rot_track, a), tb = (double)amx_track_key_time(rot_track, a + 1);
    double pa[4], pb[4], ra[4], rb[4], p[4], r[4];
    key_values(pos_track, a, rest_pos, 3, pa);
    key_values(pos_track, a + 1, rest_pos, 3, pb);
    key_values(rot_track, a, identity, 4, ra);
    key_values(rot_track, a + 1, identity, 4, rb);
    double f = (ts - ta) / (tb - ta);
    lerp_values(pa, pb, f, 3, p);
    lerp_values(ra, rb, f, 4, r);
    note_row_errors(&e->sampled_t, &e->sampled_q, frame, joint, p, r, t, q);
    e->rows++;
}

static void report_worst(const char *label, const worst_error *w)
{
    printf("  worst %s error %.3g: frame %ld joint %s %s = %.9g, reference %.9g\n", label, w->value, w->frame,
           w->joint[0] ? w->joint : "-", w->what ? w->what : "-", w->got, w->want);
}

TEST(bvh_matches_three_reference)
{
    const char *data = amx_test_shared_data();
    if (!data) {
        printf("  SKIP: ../shared/data not found\n");
        return;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/bvh/01_01.bvh", data);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = amx_bvh_load_file(path, NULL, &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s", amx_result_name(r), r == AMX_OK ? "" : err.message);
    if (r != AMX_OK)
        return;
    snprintf(path, sizeof path, "%s/reference/01_01_bvh_sampled_three.csv", data);
    FILE *f = fopen(path, "r");
    CHECK_MSG(f != NULL, "cannot open %s", path);
    reference_errors e;
    memset(&e, 0, sizeof e);
    long frames_seen = 0, last_frame = -1;
    char line[512];
    while (f && fgets(line, sizeof line, f)) {
        long frame = 0;
        double time = 0.0, t[3], q[4];
        char joint[64];
        if (sscanf(line, "%ld,%lf,%63[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf", &frame, &time, joint, &t[0], &t[1], &t[2],
                   &q[0], &q[1], &q[2], &q[3]) != 10)
            continue; /* the header */
        if (strcmp(joint, "ENDSITE") == 0)
            continue; /* end sites are not joints */
        if (frame != last_frame)
            frames_seen++;
        last_frame = frame;
        compare_reference_row(asset, frame, time, joint, t, q, &e);
    }
    if (f)
        fclose(f);
    printf("  %ld reference rows over %ld frames\n", e.rows, frames_seen);
    report_worst("translation (relative), at our keys", &e.at_key_t);
    report_worst("quaternion, at our keys", &e.at_key_q);
    report_worst("translation (relative), at three.js's time", &e.sampled_t);
    report_worst("quaternion, at three.js's time", &e.sampled_q);
    CHECK(e.rows == 31 * frames_seen && frames_seen == 276);
    CHECK_MSG(e.sampled_t.value <= 1e-5, "translation error %g at frame %ld joint %s %s", e.sampled_t.value,
              e.sampled_t.frame, e.sampled_t.joint, e.sampled_t.what);
    CHECK_MSG(e.sampled_q.value <= 1e-5, "quaternion error %g at frame %ld joint %s %s", e.sampled_q.value,
              e.sampled_q.frame, e.sampled_q.joint, e.sampled_q.what);
    /* the keys themselves differ only by the sampling offset (< 2.3e-4 frame) */
    CHECK(e.at_key_t.value <= 5e-5 && e.at_key_q.value <= 5e-5);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* ---- the shared files ---- */

typedef struct shared_bvh {
    const char *file, *stem, *root;
    uint32_t joints, frames;
    double frame_time;
} shared_bvh;

static void check_shared_file(const char *data, const shared_bvh *expect)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/bvh/%s", data, expect->file);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = amx_bvh_load_file(path, NULL, &ta.allocator, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s", amx_result_name(r), r == AMX_OK ? "" : err.message);
    if (r != AMX_OK)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = first_animation(asset);
    CHECK_EQ_INT(amx_asset_skeleton_count(asset), 1);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), expect->stem) == 0);
    CHECK(strcmp(amx_animation_name(anim), expect->stem) == 0);
    CHECK_EQ_INT(amx_skeleton_bone_count(skel), expect->joints);
    CHECK(strcmp(amx_skeleton_bone_name(skel, 0), expect->root) == 0);
    CHECK_EQ_INT(amx_skeleton_bone_parent(skel, 0), -1);
    for (uint32_t b = 1; b < amx_skeleton_bone_count(skel); b++)
        CHECK(amx_skeleton_bone_parent(skel, b) >= 0 && amx_skeleton_bone_parent(skel, b) < (int32_t)b);
    /* the root has pos + rotquat, every other joint rotquat */
    CHECK_EQ_INT(amx_animation_track_count(anim), expect->joints + 1);
    for (uint32_t i = 0; i < amx_animation_track_count(anim); i++)
        CHECK_EQ_INT(amx_track_key_count(amx_animation_track(anim, i)), expect->frames);
    double duration = (double)(expect->frames - 1) * expect->frame_time;
    CHECK_NEAR(amx_animation_begin(anim), 0.0, 0.0);
    CHECK_NEAR(amx_animation_end(anim), duration, 1e-6 * duration);
    printf("  %s: %u joints, %u frames, %.4f s\n", expect->file, amx_skeleton_bone_count(skel), expect->frames,
           (double)amx_animation_end(anim));
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(bvh_shared_files_load)
{
    const char *data = amx_test_shared_data();
    if (!data) {
        printf("  SKIP: ../shared/data not found\n");
        return;
    }
    static const shared_bvh files[] = {
        {"01_01.bvh", "01_01", "Hips", 31, 2752, 0.0083333},
        {"01_03.bvh", "01_03", "Hips", 31, 4511, 0.0083333},
        {"Boxing_Toes.bvh", "Boxing_Toes", "Hips", 21, 3069, 0.01},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        check_shared_file(data, &files[i]);
}

/* ---- hand-made files ---- */

TEST(bvh_two_joints_by_hand)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(k_two_joints, &ta);
    if (!asset)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = first_animation(asset);
    CHECK(strcmp(amx_asset_skeleton_name(asset, 0), "clip") == 0);
    CHECK(strcmp(amx_animation_name(anim), "clip") == 0);
    CHECK_EQ_INT(amx_skeleton_bone_count(skel), 2); /* the End Site is not a bone */
    CHECK(strcmp(amx_skeleton_bone_name(skel, 1), "Arm") == 0);
    CHECK_EQ_INT(amx_skeleton_bone_parent(skel, 1), 0);
    amx_bone_desc rest;
    amx_skeleton_bone(skel, 0, &rest);
    check_vec3_near(rest.pos, amx_vec3_make(1.0f, 2.0f, 3.0f), 0.0);
    check_quat_near(rest.rot, amx_quat_identity(), 0.0);
    amx_skeleton_bone(skel, 1, &rest);
    check_vec3_near(rest.pos, amx_vec3_make(0.0f, 5.0f, 0.0f), 0.0);

    CHECK_EQ_INT(amx_animation_track_count(anim), 3);
    const amx_track *hips_pos = find_track(anim, "Hips.pos");
    const amx_track *hips_rot = find_track(anim, "Hips.rotquat");
    const amx_track *arm_rot = find_track(anim, "Arm.rotquat");
    CHECK(hips_pos && hips_rot && arm_rot && !find_track(anim, "Arm.pos"));
    if (!hips_pos || !hips_rot || !arm_rot) {
        amx_asset_free(asset);
        return;
    }
    CHECK(amx_track_get_kind(hips_rot) == AMX_TRACK_KIND_LINEAR && amx_track_get_kind(hips_pos) == AMX_TRACK_KIND_LINEAR);
    CHECK_NEAR(amx_track_key_time(hips_rot, 1), 0.5, 0.0);
    CHECK_NEAR(amx_animation_end(anim), 0.5, 0.0);
    /* the position channels replace the OFFSET (1 2 3) */
    check_vec3_near(eval_at(hips_pos, 0.0f).as.v3, amx_vec3_make(10.0f, 20.0f, 30.0f), 0.0);
    check_vec3_near(eval_at(hips_pos, 0.25f).as.v3, amx_vec3_make(4.5f, 9.0f, 13.5f), 1e-6);
    /* Rz(90) Rx(90): with s = c = sqrt(1/2), (0,0,s,c)(s,0,0,c) = (cs, s^2, sc, c^2) = (1/2, 1/2, 1/2, 1/2),
     * 120 degrees about (1,1,1): x -> y -> z -> x */
    amx_quat half = amx_quat_make(0.5f, 0.5f, 0.5f, 0.5f);
    check_quat_near(eval_at(hips_rot, 0.0f).as.q, half, 1e-7);
    check_quat_near(eval_at(hips_rot, 0.5f).as.q, amx_quat_identity(), 1e-7);
    check_quat_near(eval_at(arm_rot, 0.0f).as.q, amx_quat_identity(), 1e-7);
    check_quat_near(eval_at(arm_rot, 0.5f).as.q, half, 1e-7);
    check_vec3_near(amx_quat_rotate(eval_at(arm_rot, 0.5f).as.q, amx_vec3_make(1.0f, 0.0f, 0.0f)),
                    amx_vec3_make(0.0f, 1.0f, 0.0f), 1e-6);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* One joint with the three rotation channels in `order` (e.g. "YXZ") and
 * angles by axis; the quaternion must be R_A R_B R_C as in math.h. */
static void check_rotation_order(const char *order, amx_euler_order euler, const double degrees[3])
{
    char text[512];
    char channels[128] = "", values[128] = "";
    for (int i = 0; i < 3; i++) {
        int axis = order[i] - 'X';
        char part[40];
        snprintf(part, sizeof part, " %crotation", order[i]);
        strcat(channels, part);
        snprintf(part, sizeof part, " %.17g", degrees[axis]);
        strcat(values, part);
    }
    snprintf(text, sizeof text,
             "HIERARCHY\nROOT J\n{\nOFFSET 0 0 0\nCHANNELS 3%s\n}\nMOTION\nFrames: 1\nFrame Time: 1\n%s\n", channels,
             values);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(text, &ta);
    if (!asset)
        return;
    const amx_track *rot = find_track(first_animation(asset), "J.rotquat");
    CHECK(rot != NULL);
    const float to_rad = AMX_PI / 180.0f;
    amx_vec3 angles = amx_vec3_make((float)degrees[0] * to_rad, (float)degrees[1] * to_rad, (float)degrees[2] * to_rad);
    if (rot)
        check_quat_near(eval_at(rot, 0.0f).as.q, amx_quat_from_euler(angles, euler), 2e-6);
    amx_asset_free(asset);
}

TEST(bvh_every_channel_order)
{
    static const struct {
        const char *name;
        amx_euler_order order;
    } orders[] = {{"XYZ", AMX_EULER_ORDER_XYZ}, {"XZY", AMX_EULER_ORDER_XZY}, {"YXZ", AMX_EULER_ORDER_YXZ},
                  {"YZX", AMX_EULER_ORDER_YZX}, {"ZXY", AMX_EULER_ORDER_ZXY}, {"ZYX", AMX_EULER_ORDER_ZYX}};
    static const double angle_sets[][3] = {{30.0, -50.0, 70.0}, {90.0, 90.0, 0.0}, {-170.0, 89.0, 181.0},
                                           {0.0, 0.0, 0.0},     {720.0, -45.0, 10.0}};
    for (size_t o = 0; o < sizeof orders / sizeof orders[0]; o++)
        for (size_t s = 0; s < sizeof angle_sets / sizeof angle_sets[0]; s++)
            check_rotation_order(orders[o].name, orders[o].order, angle_sets[s]);
}

/* Non-standard channel lists: two rotations, a single one, positions mixed
 * in between, missing position components keep the OFFSET. */
TEST(bvh_partial_and_mixed_channels)
{
    static const char text[] = "HIERARCHY\n"
                               "ROOT Body {\n" /* brace on the name's line */
                               "  OFFSET 7 8 9\n"
                               "  CHANNELS 4 Yrotation Zposition Xrotation Xposition\n"
                               "  JOINT Left  Arm\n" /* a name with a space */
                               "  {\n"
                               "    OFFSET 1 0 0\n"
                               "    CHANNELS 1 Yrotation\n"
                               "  }\n"
                               "}\n"
                               "ROOT Prop\n" /* a second root */
                               "{\n"
                               "  OFFSET 0 0 0\n"
                               "  CHANNELS 0\n"
                               "}\n"
                               "MOTION\n"
                               "Frames: 1\n"
                               "Frame Time: 0.1\n"
                               "90 -4 90 -6 45\n";
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(text, &ta);
    if (!asset)
        return;
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *anim = first_animation(asset);
    CHECK_EQ_INT(amx_skeleton_bone_count(skel), 3);
    CHECK(strcmp(amx_skeleton_bone_name(skel, 1), "Left  Arm") == 0);
    CHECK_EQ_INT(amx_skeleton_bone_parent(skel, 2), -1);
    CHECK_EQ_INT(amx_animation_track_count(anim), 3); /* Body.pos, Body.rotquat, Left  Arm.rotquat */
    const amx_track *pos = find_track(anim, "Body.pos");
    const amx_track *rot = find_track(anim, "Body.rotquat");
    const amx_track *arm = find_track(anim, "Left  Arm.rotquat");
    CHECK(pos && rot && arm && !find_track(anim, "Prop.rotquat"));
    if (pos)
        check_vec3_near(eval_at(pos, 0.0f).as.v3, amx_vec3_make(-6.0f, 8.0f, -4.0f), 0.0);
    /* Ry(90) Rx(90) = (0,s,0,c)(s,0,0,c) = (cs, sc, -s^2, c^2) = (1/2, 1/2, -1/2, 1/2) */
    if (rot)
        check_quat_near(eval_at(rot, 0.0f).as.q, amx_quat_make(0.5f, 0.5f, -0.5f, 0.5f), 1e-7);
    if (arm)
        check_quat_near(eval_at(arm, 0.0f).as.q, amx_quat_from_angle_axis(amx_vec3_make(0, 1, 0), AMX_PI / 4.0f), 1e-7);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* Keys are hemisphere-aligned: a rotation channel sweeping past 180 degrees
 * gives consecutive keys with a non-negative dot product. */
TEST(bvh_quaternions_hemisphere_aligned)
{
    char text[4096];
    size_t n = (size_t)snprintf(text, sizeof text,
                                "HIERARCHY\nROOT J\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n}\nMOTION\nFrames: 73\n"
                                "Frame Time: 0.01\n");
    for (int k = 0; k < 73; k++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d\n", k * 10);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(text, &ta);
    if (!asset)
        return;
    const amx_track *rot = find_track(first_animation(asset), "J.rotquat");
    CHECK(rot != NULL);
    for (uint32_t k = 1; rot && k < amx_track_key_count(rot); k++) {
        amx_quat a = eval_at(rot, amx_track_key_time(rot, k - 1)).as.q;
        amx_quat b = eval_at(rot, amx_track_key_time(rot, k)).as.q;
        CHECK(amx_quat_dot(a, b) > 0.0f);
        float angle = (float)(k * 10) * AMX_PI / 180.0f;
        check_quat_near(b, amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), angle), 2e-6);
    }
    amx_asset_free(asset);
}

TEST(bvh_line_endings_and_numbers)
{
    /* CRLF, a lone CR, tabs, glued "Frames:1", numbers like .5, 5., 1e1, +3 */
    static const char text[] = "HIERARCHY\r\nROOT\tA\r{\r\n OFFSET .5 5. -1e1\r\n CHANNELS 3 Xposition Yposition "
                               "Zposition\r\n}\r\nMOTION\r\nFrames:1\r\nFrame Time:\t.0083333\r\n+3 -0.25e+1 1E-1";
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(text, &ta);
    if (!asset)
        return;
    amx_bone_desc rest;
    amx_skeleton_bone(amx_asset_skeleton(asset, 0), 0, &rest);
    check_vec3_near(rest.pos, amx_vec3_make(0.5f, 5.0f, -10.0f), 0.0);
    const amx_track *pos = find_track(first_animation(asset), "A.pos");
    if (pos)
        check_vec3_near(eval_at(pos, 0.0f).as.v3, amx_vec3_make(3.0f, -2.5f, 0.1f), 0.0);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

/* Numbers: many digits, leading zeros, exponents, signs; read exactly as a
 * correctly rounded double would be, then as float. */
TEST(bvh_number_formats)
{
    static const struct {
        const char *text;
        float value;
    } numbers[] = {{"123456789012345678901234567890e-29", 1.23456789f}, {"-00012.5000", -12.5f},
                   {"0.000000000000000000000000000001234", 1.234e-30f}, {"+.25E+2", 25.0f},
                   {"-0", 0.0f}, {"3.4028234e38", 3.4028234e38f}, {"7.", 7.0f}, {"1E-45", 1e-45f}};
    for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Yposition\n}\nMOTION\nFrames: 1\nFrame Time: 1\n%s\n",
                 numbers[i].text);
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *asset = load_ok(text, &ta);
        if (!asset)
            continue;
        const amx_track *pos = find_track(first_animation(asset), "A.pos");
        float y = pos ? eval_at(pos, 0.0f).as.v3.y : -1.0f;
        CHECK_MSG(y == numbers[i].value, "'%s' read as %.9g, expected %.9g", numbers[i].text, (double)y,
                  (double)numbers[i].value);
        amx_asset_free(asset);
    }
}

/* ---- bad input ---- */

/* Loads text (exact-size copy) and checks the code, the line in the message
 * ("line N:" when line > 0), *out untouched and nothing leaked. */
static void expect_error_opt(const char *text, size_t size, const amx_bvh_options *options, amx_result code,
                             unsigned line, const char *fragment)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *out = SENTINEL;
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_result r = load_bytes(text, size, options, &ta.allocator, &out, &err);
    CHECK_MSG(r == code, "got %s, expected %s (%s)", amx_result_name(r), amx_result_name(code), err.message);
    CHECK(out == SENTINEL);
    CHECK_EQ_INT(err.code, code);
    CHECK_EQ_INT(ta.live_blocks, 0);
    if (line > 0) {
        char prefix[32];
        snprintf(prefix, sizeof prefix, "line %u:", line);
        CHECK_MSG(strncmp(err.message, prefix, strlen(prefix)) == 0, "message '%s', expected '%s ...'", err.message,
                  prefix);
    }
    if (fragment)
        CHECK_MSG(strstr(err.message, fragment) != NULL, "message '%s' lacks '%s'", err.message, fragment);
}

static void expect_error(const char *text, amx_result code, unsigned line, const char *fragment)
{
    expect_error_opt(text, strlen(text), NULL, code, line, fragment);
}

/* k_two_joints with the first occurrence of `from` replaced by `to`. */
static void edited(char *out, size_t cap, const char *from, const char *to)
{
    const char *at = strstr(k_two_joints, from);
    if (!at) {
        CHECK_MSG(0, "'%s' not in the test file", from);
        snprintf(out, cap, "%s", k_two_joints);
        return;
    }
    snprintf(out, cap, "%.*s%s%s", (int)(at - k_two_joints), k_two_joints, to, at + strlen(from));
}

static void expect_edit_error(const char *from, const char *to, amx_result code, unsigned line, const char *fragment)
{
    char text[2048];
    edited(text, sizeof text, from, to);
    expect_error(text, code, line, fragment);
}

/* Lines after the announced frames are ignored (Boxing_Toes.bvh has one). */
TEST(bvh_extra_frame_lines_ignored)
{
    char text[2048];
    edited(text, sizeof text, "-1 -2 -3 0 0 0 90 90 0\n", "-1 -2 -3 0 0 0 90 90 0\n1 2 3\nnot numbers\n");
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = load_ok(text, &ta);
    if (!asset)
        return;
    const amx_track *pos = find_track(first_animation(asset), "Hips.pos");
    CHECK(pos && amx_track_key_count(pos) == 2);
    amx_asset_free(asset);
    CHECK_EQ_INT(ta.live_blocks, 0);
}

TEST(bvh_syntax_errors)
{
    expect_error("", AMX_ERR_TRUNCATED, 1, "expected 'HIERARCHY'");
    expect_error("HIERARCHIE\n", AMX_ERR_PARSE, 1, "expected 'HIERARCHY', found 'HIERARCHIE'");
    expect_edit_error("ROOT Hips\n{", "ROOT Hips\n", AMX_ERR_PARSE, 4, "expected '{', found 'OFFSET'");
    expect_edit_error("    OFFSET 0 5 0", "    OFFSE 0 5 0", AMX_ERR_PARSE, 8, "expected 'OFFSET'");
    expect_edit_error("    OFFSET 0 5 0", "    OFFSET 0 x 0", AMX_ERR_PARSE, 8, "'x'");
    expect_edit_error("    OFFSET 0 5 0", "    OFFSET 0 nan 0", AMX_ERR_NON_FINITE, 8, "OFFSET");
    expect_edit_error("CHANNELS 3", "CHANNELS 7", AMX_ERR_INVALID_DATA, 9, "7 channels");
    expect_edit_error("CHANNELS 3", "CHANNELS x", AMX_ERR_PARSE, 9, NULL);
    expect_edit_error("Zrotation Xrotation Yrotation\n    End", "Zrotation Xrotation Wrotation\n    End",
                      AMX_ERR_PARSE, 9, "unknown channel 'Wrotation'");
    expect_edit_error("Zrotation Xrotation Yrotation\n    End", "Zrotation Xrotation Zrotation\n    End",
                      AMX_ERR_INVALID_DATA, 9, "listed twice");
    expect_edit_error("JOINT Arm", "JOINT Hips", AMX_ERR_DUPLICATE_NAME, 6, "'Hips' (first on line 2)");
    expect_edit_error("JOINT Arm", "JOINT {", AMX_ERR_PARSE, 6, "without a joint name");
    expect_edit_error("JOINT Arm", "BONE Arm", AMX_ERR_PARSE, 6, "expected 'JOINT', 'End Site' or '}'");
    expect_edit_error("End Site", "End Sight", AMX_ERR_PARSE, 10, "'Site'");
    /* a missing closing brace: MOTION arrives inside Hips */
    expect_edit_error("  }\n}\nMOTION", "  }\nMOTION", AMX_ERR_PARSE, 15, "found 'MOTION'");
    /* one brace too many */
    expect_edit_error("}\nMOTION", "}\n}\nMOTION", AMX_ERR_PARSE, 16, "expected 'ROOT' or 'MOTION'");
    expect_edit_error("    }\n  }", "    }", AMX_ERR_PARSE, 15, NULL);
    expect_edit_error("MOTION", "MOTIONS", AMX_ERR_PARSE, 16, NULL);
    expect_edit_error("Frames: 2", "Frame: 2", AMX_ERR_PARSE, 17, "expected 'Frames:'");
    expect_edit_error("Frames: 2", "Frames: two", AMX_ERR_PARSE, 17, "not a whole number");
    expect_edit_error("Frames: 2", "Frames: -2", AMX_ERR_PARSE, 17, NULL);
    expect_edit_error("Frame Time: 0.5", "Frame Rate: 0.5", AMX_ERR_PARSE, 18, "expected 'Time:'");
    expect_edit_error("Frame Time: 0.5", "Frame Time: 0.5 s", AMX_ERR_PARSE, 18, "'s'");
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 9O 0", AMX_ERR_PARSE, 20, "frame 1 value 7 '9O'");
    /* a NUL byte inside the data is not whitespace */
    static const char with_nul[] = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\n"
                                   "Frame Time: 1\n1\0002\n";
    expect_error_opt(with_nul, sizeof with_nul - 1, NULL, AMX_ERR_PARSE, 10, NULL);
}

TEST(bvh_value_errors)
{
    /* wrong value counts */
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 90", AMX_ERR_INVALID_DATA, 20,
                      "frame 1 has 8 values, expected 9");
    expect_edit_error("10 20 30 90 90 0 0 0 0", "10 20 30 90 90 0 0 0 0 1", AMX_ERR_INVALID_DATA, 19,
                      "frame 0 has 10 values, expected 9");
    expect_edit_error("10 20 30 90 90 0 0 0 0\n", "10 20 30 90 90\n0 0 0 0\n", AMX_ERR_INVALID_DATA, 19,
                      "frame 0 has 5 values");
    /* non-finite values */
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 NaN 0 90 90 0", AMX_ERR_NON_FINITE, 20,
                      "frame 1 value 4 'NaN'");
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 -inf 0", AMX_ERR_NON_FINITE, 20, "-inf");
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 1e39 0", AMX_ERR_NON_FINITE, 20, "1e39");
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 -1e99999999 0", AMX_ERR_NON_FINITE, 20, NULL);
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 1e 0", AMX_ERR_PARSE, 20, "'1e'");
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 . 0", AMX_ERR_PARSE, 20, NULL);
    expect_edit_error("-1 -2 -3 0 0 0 90 90 0", "-1 -2 -3 0 0 0 90 1,5 0", AMX_ERR_PARSE, 20, "'1,5'");
    /* frame counts and limits */
    expect_edit_error("Frames: 2", "Frames: 0", AMX_ERR_NO_KEYS, 17, "no frames");
    expect_edit_error("Frames: 2", "Frames: 5000000", AMX_ERR_LIMIT, 17, "5000000 frames, more than the limit of 4194304");
    expect_edit_error("Frames: 2", "Frames: 99999999999999999999999999", AMX_ERR_LIMIT, 17, NULL);
    expect_edit_error("Frames: 2", "Frames: 3", AMX_ERR_TRUNCATED, 21, "after 2 of 3 frames");
    /* a count within the limit that the data cannot hold fails without allocating for it */
    expect_edit_error("Frames: 2", "Frames: 4000000", AMX_ERR_TRUNCATED, 21, "after 2 of 4000000 frames");
    amx_bvh_options options = {0, 1};
    expect_error_opt(k_two_joints, strlen(k_two_joints), &options, AMX_ERR_LIMIT, 17, "limit of 1");
    options.max_frames = 0;
    options.max_joints = 1;
    expect_error_opt(k_two_joints, strlen(k_two_joints), &options, AMX_ERR_LIMIT, 6, "more than 1 joints");
    /* frame times */
    expect_edit_error("Frame Time: 0.5", "Frame Time: 0", AMX_ERR_VALUE_RANGE, 18, "not positive");
    expect_edit_error("Frame Time: 0.5", "Frame Time: -0.01", AMX_ERR_VALUE_RANGE, 18, "not positive");
    expect_edit_error("Frame Time: 0.5", "Frame Time: nan", AMX_ERR_NON_FINITE, 18, NULL);
    expect_edit_error("Frame Time: 0.5", "Frame Time: inf", AMX_ERR_NON_FINITE, 18, NULL);
    expect_edit_error("Frame Time: 0.5", "Frame Time: 1e-300", AMX_ERR_VALUE_RANGE, 18, "same float time");
    expect_edit_error("Frame Time: 0.5", "Frame Time: 1e300", AMX_ERR_NON_FINITE, 18, "infinite time");
    /* a file without any channel */
    expect_error("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n",
                 AMX_ERR_INVALID_DATA, 7, "no joint has channels");
}

TEST(bvh_huge_frame_count_allocates_little)
{
    char text[2048];
    edited(text, sizeof text, "Frames: 2", "Frames: 4194304");
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *out = SENTINEL;
    amx_error err;
    CHECK_RESULT(load_bytes(text, strlen(text), NULL, &ta.allocator, &out, &err), AMX_ERR_TRUNCATED);
    /* the joint array and the name check only: far below 4194304 * 9 floats */
    CHECK(ta.allocations <= 3);
    CHECK_EQ_INT(ta.live_blocks, 0);
    CHECK(out == SENTINEL);
}

TEST(bvh_invalid_arguments)
{
    amx_asset *out = SENTINEL;
    amx_error err;
    size_t n = strlen(k_two_joints);
    CHECK_RESULT(amx_bvh_load(k_two_joints, n, NULL, NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_load(k_two_joints, n, "", NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_load(k_two_joints, n, "a", NULL, NULL, NULL, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_load(NULL, 5, "a", NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_load(NULL, 0, "a", NULL, NULL, &out, &err), AMX_ERR_TRUNCATED);
    amx_allocator half = {0};
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    half.alloc = ta.allocator.alloc;
    CHECK_RESULT(amx_bvh_load(k_two_joints, n, "a", NULL, &half, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_load_file("/nonexistent/dir/x.bvh", NULL, NULL, &out, &err), AMX_ERR_IO);
    CHECK(strstr(err.message, "/nonexistent/dir/x.bvh") != NULL);
    CHECK_RESULT(amx_bvh_load_file(NULL, NULL, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == SENTINEL);
    /* success with err NULL and the default allocator */
    CHECK_RESULT(amx_bvh_load(k_two_joints, n, "a", NULL, NULL, &out, NULL), AMX_OK);
    CHECK(out != SENTINEL);
    amx_asset_free(out);
}

/* Codes a cut file may give: mostly TRUNCATED or PARSE ("HIERAR"), INVALID_DATA
 * (a frame line cut short before a line break cannot happen, but a CHANNELS
 * count can), VALUE_RANGE ("Frame Time: 0" cut from "0.5"). */
static bool is_cut_code(amx_result r)
{
    return r == AMX_ERR_TRUNCATED || r == AMX_ERR_PARSE || r == AMX_ERR_INVALID_DATA || r == AMX_ERR_VALUE_RANGE;
}

/* Every prefix fails with a specific code and a line number, except those
 * that end inside or after the last value (still a complete file). */
static void check_all_prefixes(const char *text, size_t size, size_t last_value_at)
{
    int codes[4] = {0, 0, 0, 0};
    for (size_t cut = 0; cut < size; cut++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *out = SENTINEL;
        amx_error err;
        memset(&err, 0, sizeof err);
        amx_result r = load_bytes(text, cut, NULL, &ta.allocator, &out, &err);
        if (cut > last_value_at && r == AMX_OK) {
            amx_asset_free(out);
        } else {
            CHECK_MSG(is_cut_code(r), "cut at %zu: %s (%s)", cut, amx_result_name(r), err.message);
            CHECK_MSG(strncmp(err.message, "line ", 5) == 0, "cut at %zu: '%s'", cut, err.message);
            CHECK(out == SENTINEL);
            codes[r == AMX_ERR_TRUNCATED ? 0 : r == AMX_ERR_PARSE ? 1 : r == AMX_ERR_INVALID_DATA ? 2 : 3]++;
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    printf("  %zu cuts: %d truncated, %d parse, %d invalid data, %d other (frame time 0)\n", size, codes[0],
           codes[1], codes[2], codes[3]);
}

TEST(bvh_truncated_everywhere)
{
    size_t size = strlen(k_two_joints);
    size_t last_value_at = size - 2; /* the final "0" */
    check_all_prefixes(k_two_joints, size, last_value_at);
}

TEST(bvh_truncated_shared_file)
{
    const char *data = amx_test_shared_data();
    if (!data) {
        printf("  SKIP: ../shared/data not found\n");
        return;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/bvh/Boxing_Toes.bvh", data);
    amx_buffer buffer;
    amx_error err;
    amx_result r = amx_read_file(path, 0, NULL, &buffer, &err);
    CHECK_RESULT(r, AMX_OK);
    if (r != AMX_OK)
        return;
    const char *text = (const char *)buffer.data;
    /* every byte of the hierarchy and the start of the motion, then a stride;
     * the file announces 3069 frames and has 3070 lines (the last is ignored) */
    size_t dense = 5000 < buffer.size ? 5000 : buffer.size;
    size_t last_line = buffer.size - 1;
    while (last_line > 0 && text[last_line - 1] != '\n')
        last_line--;
    for (size_t cut = 0; cut < buffer.size - 2; cut += cut < dense ? 1 : 65521) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, 0);
        amx_asset *out = SENTINEL;
        memset(&err, 0, sizeof err);
        r = load_bytes(text, cut, NULL, &ta.allocator, &out, &err);
        if (r == AMX_OK && cut >= last_line) { /* the file's extra frame line (ignored) */
            amx_asset_free(out);
        } else {
            CHECK_MSG(is_cut_code(r), "cut at %zu: %s (%s)", cut, amx_result_name(r), err.message);
            CHECK_MSG(strncmp(err.message, "line ", 5) == 0, "cut at %zu: '%s'", cut, err.message);
            CHECK(out == SENTINEL);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    amx_buffer_free(&buffer);
}

/* Fails the n-th allocation for n = 1, 2, ... until the load succeeds. */
static void check_allocation_failures(const char *label, const char *text, size_t size, const char *path)
{
    long n = 1;
    for (;; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_asset *out = SENTINEL;
        amx_error err;
        memset(&err, 0, sizeof err);
        amx_result r = path ? amx_bvh_load_file(path, NULL, &ta.allocator, &out, &err)
                            : load_bytes(text, size, NULL, &ta.allocator, &out, &err);
        if (r == AMX_OK) {
            CHECK(ta.attempts < n); /* no allocation failed */
            amx_asset_free(out);
            CHECK_EQ_INT(ta.live_blocks, 0);
            break;
        }
        CHECK_MSG(r == AMX_ERR_OUT_OF_MEMORY, "%s: failing allocation %ld gave %s (%s)", label, n,
                  amx_result_name(r), err.message);
        CHECK(out == SENTINEL);
        CHECK_EQ_INT(ta.live_blocks, 0);
        if (n > 10000 || r != AMX_ERR_OUT_OF_MEMORY)
            break;
    }
    printf("  %s: succeeds with %ld allocations\n", label, n - 1);
}

TEST(bvh_allocation_failures)
{
    check_allocation_failures("two joints", k_two_joints, strlen(k_two_joints), NULL);
    const char *data = amx_test_shared_data();
    if (!data) {
        printf("  SKIP (shared file part): ../shared/data not found\n");
        return;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/bvh/Boxing_Toes.bvh", data);
    check_allocation_failures("Boxing_Toes.bvh", NULL, 0, path);
}

TEST_MAIN(TEST_ENTRY(bvh_matches_three_reference), TEST_ENTRY(bvh_shared_files_load),
          TEST_ENTRY(bvh_two_joints_by_hand), TEST_ENTRY(bvh_every_channel_order),
          TEST_ENTRY(bvh_partial_and_mixed_channels), TEST_ENTRY(bvh_quaternions_hemisphere_aligned),
          TEST_ENTRY(bvh_extra_frame_lines_ignored), TEST_ENTRY(bvh_line_endings_and_numbers),
          TEST_ENTRY(bvh_number_formats), TEST_ENTRY(bvh_syntax_errors), TEST_ENTRY(bvh_value_errors),
          TEST_ENTRY(bvh_huge_frame_count_allocates_little), TEST_ENTRY(bvh_invalid_arguments),
          TEST_ENTRY(bvh_truncated_everywhere), TEST_ENTRY(bvh_truncated_shared_file),
          TEST_ENTRY(bvh_allocation_failures))
