/* The BVH writer (bvh.h, "writing"): every BVH file of ../shared/data is
 * written and read back with the same frames (count, times bit for bit),
 * positions bit for bit and rotations within 1e-6 degrees (all but the few
 * joint-frames the report counts, within float precision); then the rules on
 * hand-made assets with hand-computed text: Euler angles of known
 * rotations, channel orders, baked uniform scales, frame rates, refusals and
 * dropping. The outputs stay in AMX_BVH_OUT for three.js's BVHLoader
 * (tests/node/three_bvh.mjs) with <name>.expect.json. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/bvh.h"
#include "harness.h"

#ifndef AMX_BVH_OUT
#define AMX_BVH_OUT "bvh_write_out"
#endif

static bool has_suffix(const char *name, const char *suffix)
{
    size_t n = strlen(name), m = strlen(suffix);
    return n >= m && strcmp(name + n - m, suffix) == 0;
}

/* Rotation angle between two quaternions (as rotations), degrees, in double. */
static double angle_degrees(amx_quat pf, amx_quat qf)
{
    const double p[4] = {(double)pf.x, (double)pf.y, (double)pf.z, (double)pf.w},
                 q[4] = {(double)qf.x, (double)qf.y, (double)qf.z, (double)qf.w};
    double np = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
    double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double c = (p[3] * q[3] + p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / (np * nq);
    double x = p[3] * q[0] - p[0] * q[3] - p[1] * q[2] + p[2] * q[1]; /* the vector part of conj(p) q */
    double y = p[3] * q[1] - p[1] * q[3] - p[2] * q[0] + p[0] * q[2];
    double z = p[3] * q[2] - p[2] * q[3] - p[0] * q[1] + p[1] * q[0];
    double s = sqrt(x * x + y * y + z * z) / (np * nq);
    return 2.0 * atan2(s, fabs(c)) * 180.0 / 3.14159265358979323846;
}

/* Three.js expectations: per bone with a rotation track, its quaternions at
 * up to 40 frames of the source (what any BVH reader must give). */
static void write_expectations(const amx_asset *src, const char *out_name, const char *path)
{
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(src), 0);
    fprintf(f, "{\"file\":\"%s\",\"tracks\":[", out_name);
    bool first = true;
    for (uint32_t k = 0; k < amx_animation_track_count(a); k++) {
        const char *name = amx_animation_track_name(a, k);
        const amx_track *t = amx_animation_track(a, k);
        bool rot = has_suffix(name, ".rotquat");
        amx_track_desc d;
        amx_track_get_desc(t, &d);
        uint32_t step = d.key_count > 40 ? d.key_count / 40 : 1;
        fprintf(f, "%s{\"bone\":\"%.*s\",\"path\":\"%s\",\"times\":[", first ? "" : ",",
                (int)(strrchr(name, '.') - name), name, rot ? "quaternion" : "position");
        for (uint32_t i = 0; i < d.key_count; i += step)
            fprintf(f, "%s%.17g", i ? "," : "", (double)d.times[i]);
        fprintf(f, "],\"values\":[");
        for (uint32_t i = 0; i < d.key_count; i += step) {
            if (rot)
                fprintf(f, "%s[%.9g,%.9g,%.9g,%.9g]", i ? "," : "", (double)d.values.q[i].x, (double)d.values.q[i].y,
                        (double)d.values.q[i].z, (double)d.values.q[i].w);
            else
                fprintf(f, "%s[%.9g,%.9g,%.9g]", i ? "," : "", (double)d.values.v3[i].x, (double)d.values.v3[i].y,
                        (double)d.values.v3[i].z);
        }
        fprintf(f, "]}");
        first = false;
    }
    fprintf(f, "]}\n");
    CHECK(fclose(f) == 0);
}

/* The BVH of src read back: same tracks, key times and positions bit for
 * bit, rotations within 1e-6 degrees but for `allowed` within 2e-5. */
static void compare_round_trip(const amx_asset *src, const amx_asset *back, uint32_t allowed, const char *what)
{
    const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(src), 0);
    const amx_animation *b = amx_animation_set_animation(amx_asset_animation_set(back), 0);
    CHECK_EQ_INT(amx_animation_track_count(b), amx_animation_track_count(a));
    uint32_t beyond = 0, times = 0, positions = 0, far = 0;
    double worst = 0.0;
    for (uint32_t k = 0; k < amx_animation_track_count(a); k++) {
        const char *name = amx_animation_track_name(a, k);
        uint32_t j;
        if (amx_animation_find_track(b, name, &j) != AMX_OK) {
            CHECK_MSG(false, "%s: track %s missing", what, name);
            continue;
        }
        amx_track_desc x, y;
        amx_track_get_desc(amx_animation_track(a, k), &x);
        amx_track_get_desc(amx_animation_track(b, j), &y);
        CHECK_EQ_INT(y.key_count, x.key_count);
        for (uint32_t i = 0; i < x.key_count && i < y.key_count; i++) {
            times += memcmp(&x.times[i], &y.times[i], sizeof(float)) != 0;
            if (x.type == AMX_TYPE_VEC3) {
                positions += memcmp(&x.values.v3[i], &y.values.v3[i], sizeof(amx_vec3)) != 0;
                continue;
            }
            double d = angle_degrees(x.values.q[i], y.values.q[i]);
            worst = fmax(worst, d);
            beyond += d > 1e-6;
            far += d > 2e-5;
        }
    }
    printf("  %s: worst rotation %.3g degrees, %u beyond 1e-6 (%u allowed)\n", what, worst, beyond, allowed);
    CHECK_EQ_INT(times, 0);
    CHECK_EQ_INT(positions, 0);
    CHECK_EQ_INT(far, 0);
    CHECK_MSG(beyond <= allowed, "%s: %u rotations beyond 1e-6 degrees, the report counted %u", what, beyond, allowed);
}

static void round_trip_file(const char *path, const char *name)
{
    amx_asset *src = NULL, *back = NULL;
    amx_error err = {0};
    CHECK_MSG(amx_bvh_load_file(path, NULL, NULL, &src, &err) == AMX_OK, "%s: %s", path, err.message);
    if (!src)
        return;
    char out[4352], expect[4352];
    snprintf(out, sizeof out, "%s/%s", AMX_BVH_OUT, name);
    amx_bvh_write_report rep;
    CHECK_MSG(amx_bvh_write_file(src, out, NULL, NULL, &rep, &err) == AMX_OK, "%s: %s", out, err.message);
    CHECK_MSG(amx_bvh_load_file(out, NULL, NULL, &back, &err) == AMX_OK, "%s: %s", out, err.message);
    const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(src), 0);
    uint32_t keys = amx_track_key_count(amx_animation_track(a, 0)), joint_frames = rep.joints * rep.frames;
    CHECK_EQ_INT(rep.frames, keys);
    printf("  %s: %u joints, %u frames at %.9g s, %u of %u rotations not bit for bit\n", name, rep.joints, rep.frames,
           rep.frame_time, rep.inexact_rotations, joint_frames);
    CHECK_MSG(rep.inexact_rotations * 500u <= joint_frames, "%s: %u of %u rotations not bit for bit (> 0.2%%)", name,
              rep.inexact_rotations, joint_frames);
    if (back)
        compare_round_trip(src, back, rep.inexact_rotations, name);
    snprintf(expect, sizeof expect, "%s/%s.expect.json", AMX_BVH_OUT, name);
    write_expectations(src, name, expect);
    amx_asset_free(src);
    amx_asset_free(back);
}

static void round_trip_entry(const char *path, const char *name, void *user)
{
    (void)user;
    round_trip_file(path, name);
}

TEST(bvh_files_round_trip) { (void)amx_test_each_data_file("bvh", ".bvh", NULL, round_trip_entry, NULL); }

/* ---- hand-made assets ---- */

static amx_quat about(int axis, double degrees)
{
    double h = degrees * 3.14159265358979323846 / 360.0;
    return amx_quat_make(axis == 0 ? (float)sin(h) : 0.0f, axis == 1 ? (float)sin(h) : 0.0f,
                         axis == 2 ? (float)sin(h) : 0.0f, (float)cos(h));
}

/* Root (scale `root_scale`) -> Arm at (1, 0, 0), the arm rotated by
 * R = Rz(30) Rx(45) Ry(60) at t = 0 and Rz(-20) Rx(10) Ry(5) at t = 1, the
 * root moving from (0, 0, 0) to (0, 2, 0); extra: an ".roteuler" track. */
static amx_asset *arm_asset(float root_scale, bool extra, amx_vec3 arm_scale)
{
    amx_bone_desc b[2];
    memset(b, 0, sizeof b);
    b[0].name = "Root", b[0].parent = -1, b[0].rot = amx_quat_identity();
    b[0].scale = amx_vec3_make(root_scale, root_scale, root_scale);
    b[1].name = "Arm", b[1].parent = 0, b[1].pos = amx_vec3_make(1, 0, 0), b[1].rot = amx_quat_identity();
    b[1].scale = arm_scale;
    amx_skeleton *skel = NULL;
    CHECK_RESULT(amx_skeleton_create(b, 2, NULL, &skel, NULL), AMX_OK);
    static const float t[2] = {0.0f, 1.0f};
    amx_quat q[2] = {amx_quat_mul(amx_quat_mul(about(2, 30), about(0, 45)), about(1, 60)),
                     amx_quat_mul(amx_quat_mul(about(2, -20), about(0, 10)), about(1, 5))};
    amx_vec3 p[2] = {{0, 0, 0}, {0, 2, 0}};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR, d.key_count = 2, d.times = t;
    amx_track *tracks[3] = {NULL};
    d.type = AMX_TYPE_QUAT, d.values.q = q;
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[0], NULL), AMX_OK);
    d.type = AMX_TYPE_VEC3, d.values.v3 = p;
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[1], NULL), AMX_OK);
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[2], NULL), AMX_OK);
    const char *names[3] = {"Arm.rotquat", "Root.pos", "Arm.roteuler"};
    amx_animation_desc ad = {"wave", names, tracks, extra ? 3u : 2u, false, 0.0f};
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    if (!extra)
        amx_track_free(tracks[2]);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    const char *sname = "arm";
    amx_asset_desc desc = {set, &skel, &sname, 1};
    amx_asset *asset = NULL;
    CHECK_RESULT(amx_asset_create(&desc, NULL, &asset, NULL), AMX_OK);
    return asset;
}

static char *write_text(const amx_asset *asset, const amx_bvh_write_options *o, amx_bvh_write_report *rep)
{
    amx_buffer b = {0};
    amx_error err = {0};
    amx_result r = amx_bvh_write(asset, o, NULL, &b, rep, &err);
    CHECK_MSG(r == AMX_OK, "write: %s", err.message);
    char *text = (char *)calloc(b.size + 1, 1);
    if (text && b.size)
        memcpy(text, b.data, b.size);
    amx_buffer_free(&b);
    return text;
}

/* The frame lines' numbers (after "Frame Time:"), up to max. */
static int frame_numbers(const char *text, float *out, int max)
{
    const char *p = strstr(text, "Frame Time:");
    int n = 0;
    if (!p)
        return 0;
    p = strchr(p, '\n');
    while (p && n < max) {
        char *end;
        float v = strtof(p, &end);
        if (end == p)
            break;
        out[n++] = v;
        p = end;
    }
    return n;
}

/* ZXY (Z outermost) writes the angles the rotations were built from; the
 * root gets position channels, the arm not; 2 keys 1 s apart give 2 frames
 * at 1 s. Worked values: frame 0 = root (0 0 0), arm (30 45 60); frame 1 =
 * root (0 2 0), arm (-20 10 5). */
TEST(euler_angles_of_known_rotations)
{
    amx_asset *asset = arm_asset(1.0f, false, amx_vec3_make(1, 1, 1));
    amx_bvh_write_options o = {0};
    o.euler_order = "ZXY";
    amx_bvh_write_report rep;
    char *text = write_text(asset, &o, &rep);
    CHECK(text && strstr(text, "ROOT Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
                                "Xrotation Yrotation\n\tJOINT Arm\n\t{\n\t\tOFFSET 1 0 0\n\t\tCHANNELS 3 Zrotation "
                                "Xrotation Yrotation\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 1\n"));
    float v[20];
    int n = text ? frame_numbers(text, v, 20) : 0;
    CHECK_EQ_INT(n, 18);
    const float want[18] = {0, 0, 0, 0, 0, 0, 30, 45, 60, 0, 2, 0, 0, 0, 0, -20, 10, 5};
    for (int i = 0; i < n && i < 18; i++)
        CHECK_MSG(fabsf(v[i] - want[i]) <= 2e-5f * fmaxf(1.0f, fabsf(want[i])), "number %d: %.9g, expected %g", i,
                  (double)v[i], (double)want[i]);
    CHECK_EQ_INT(rep.frames, 2);
    free(text);
    /* another order: the channel lines follow it */
    o.euler_order = "xyz";
    text = write_text(asset, &o, NULL);
    CHECK(text && strstr(text, "CHANNELS 3 Xrotation Yrotation Zrotation"));
    free(text);
    /* a frame rate: 10 Hz over 1 s is 11 frames */
    o.frame_rate = 10.0;
    text = write_text(asset, &o, &rep);
    CHECK(text && strstr(text, "Frames: 11\nFrame Time: 0.1\n"));
    free(text);
    amx_asset_free(asset);
}

/* A uniform rest scale is baked into the descendants: root scale 2 puts the
 * arm's OFFSET at 2 0 0 and the root's own positions are unscaled. */
TEST(uniform_scale_is_baked)
{
    amx_asset *asset = arm_asset(2.0f, false, amx_vec3_make(1, 1, 1));
    char *text = write_text(asset, NULL, NULL);
    CHECK(text && strstr(text, "JOINT Arm\n\t{\n\t\tOFFSET 2 0 0\n"));
    float v[20];
    CHECK(text && frame_numbers(text, v, 20) == 18 && v[10] == 2.0f);
    free(text);
    amx_asset_free(asset);
}

TEST(refusals_and_dropping)
{
    amx_asset *asset = arm_asset(1.0f, true, amx_vec3_make(1, 1, 1));
    amx_buffer b = {0};
    amx_error err = {0};
    amx_bvh_write_report rep;
    CHECK_RESULT(amx_bvh_write(asset, NULL, NULL, &b, NULL, &err), AMX_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err.message, "Arm.roteuler") != NULL, "message: %s", err.message);
    amx_bvh_write_options o = {0};
    o.drop_unsupported = true;
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, &rep, &err), AMX_OK);
    CHECK_EQ_INT(rep.dropped_tracks, 1);
    CHECK(strcmp(rep.first_dropped, "Arm.roteuler") == 0);
    amx_buffer_free(&b);
    o.euler_order = "XXY";
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    o.euler_order = NULL, o.frame_rate = -1.0;
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    o.frame_rate = 0.0, o.animation = "nope";
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, NULL, &err), AMX_ERR_NOT_FOUND);
    o.animation = NULL, o.skeleton = "nope";
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, NULL, &err), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_bvh_write(NULL, NULL, NULL, &b, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_bvh_write(asset, NULL, NULL, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(b.data == NULL);
    amx_asset_free(asset);
    /* a non-uniform scale: refused, or left out */
    asset = arm_asset(1.0f, false, amx_vec3_make(1, 2, 1));
    CHECK_RESULT(amx_bvh_write(asset, NULL, NULL, &b, NULL, &err), AMX_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err.message, "'Arm'") != NULL, "message: %s", err.message);
    o.skeleton = NULL, o.drop_unsupported = true;
    CHECK_RESULT(amx_bvh_write(asset, &o, NULL, &b, &rep, &err), AMX_OK);
    CHECK_EQ_INT(rep.ignored_bones, 1);
    amx_buffer_free(&b);
    amx_asset_free(asset);
}

TEST_MAIN(TEST_ENTRY(bvh_files_round_trip), TEST_ENTRY(euler_angles_of_known_rotations),
          TEST_ENTRY(uniform_scale_is_baked), TEST_ENTRY(refusals_and_dropping))
