/* Root motion: extraction, deltas across loops and backward play, yaw in the
 * character's frame, play-list blending, errors. Expected values come from the
 * keys written here (closed-form strides, circles), not from the code. */
#include <math.h>
#include <string.h>

#include "animix/animix.h"
#include "animix/root_motion.h"
#include "harness.h"

#define PI_D 3.14159265358979323846

static amx_track *vec3_track(uint32_t n, const float *times, const amx_vec3 *v, amx_track_kind kind)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = AMX_TYPE_VEC3;
    d.key_count = n;
    d.times = times;
    d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

static amx_track *quat_track(uint32_t n, const float *times, const amx_quat *q)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_QUAT;
    d.key_count = n;
    d.times = times;
    d.values.q = q;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

static amx_animation *animation(const char *name, uint32_t n, const char **names, amx_track **tracks)
{
    amx_animation_desc d;
    memset(&d, 0, sizeof d);
    d.name = name;
    d.track_names = names;
    d.tracks = tracks;
    d.track_count = n;
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&d, NULL, &a, NULL), AMX_OK);
    return a;
}

/* A 1 s walk: Hips moves `stride` along +Z (linearly, 5 keys) and bobs in Y. */
static amx_animation *walk(const char *name, float stride)
{
    static const float times[5] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    amx_vec3 pos[5];
    for (int k = 0; k < 5; k++)
        pos[k] = amx_vec3_make(0.5f, (k % 2) ? 0.1f : 0.0f, stride * (float)k / 4.0f);
    const char *names[1] = {"Hips.pos"};
    amx_track *tracks[1] = {vec3_track(5, times, pos, AMX_TRACK_KIND_LINEAR)};
    return animation(name, 1, names, tracks);
}

static amx_animation *extract(const amx_animation *src, uint32_t axes, bool yaw)
{
    amx_root_motion_desc d;
    memset(&d, 0, sizeof d);
    d.source = src;
    d.root = "Hips";
    d.axes = axes;
    d.yaw = yaw;
    amx_animation *out = NULL;
    amx_error err;
    amx_result r = amx_root_motion_extract(&d, NULL, &out, &err);
    CHECK_MSG(r == AMX_OK, "extract: %s", r == AMX_OK ? "" : err.message);
    return out;
}

static amx_value eval(const amx_animation *a, const char *track, float t)
{
    uint32_t i = 0;
    amx_value v;
    memset(&v, 0, sizeof v);
    CHECK_RESULT(amx_animation_find_track(a, track, &i), AMX_OK);
    CHECK_RESULT(amx_track_eval(amx_animation_track(a, i), t, NULL, &v), AMX_OK);
    return v;
}

TEST(extraction_splits_the_chosen_axes)
{
    amx_animation *src = walk("walk", 2.0f), *rm = extract(src, AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Z, false);
    CHECK_EQ_INT(amx_animation_track_count(rm), 2);
    for (int s = 0; s <= 20; s++) {
        float t = (float)s / 20.0f;
        amx_vec3 orig = eval(src, "Hips.pos", t).as.v3, res = eval(rm, "Hips.pos", t).as.v3;
        amx_vec3 mot = eval(rm, "Hips.motion_pos", t).as.v3;
        CHECK_NEAR(res.x, 0.5, 0.0);       /* held at the first key */
        CHECK_NEAR(res.z, 0.0, 0.0);
        CHECK_NEAR(res.y, orig.y, 1e-7);   /* bob kept */
        CHECK_NEAR(mot.y, 0.0, 0.0);
        CHECK_NEAR(mot.z, 2.0 * (double)t, 1e-6); /* stride * t */
        CHECK_NEAR(res.z + mot.z, orig.z, 1e-6);
    }
    CHECK(strcmp(amx_animation_name(rm), "walk") == 0);
    amx_animation_free(rm);
    amx_animation_free(src);
}

/* Sum of per-frame deltas from a to b (frame dt, either direction). */
static double summed_z(const amx_animation *rm, bool loop, double a, double b, double dt)
{
    double sum = 0.0, step = b > a ? dt : -dt;
    for (double t = a; (step > 0 ? t < b - 1e-12 : t > b + 1e-12); t += step) {
        double next = step > 0 ? fmin(t + step, b) : fmax(t + step, b);
        amx_vec3 d;
        float yaw = 1.0f;
        CHECK_RESULT(amx_root_motion_delta(rm, "Hips", amx_vec3_make(0, 0, 0), loop, t, next, &d, &yaw), AMX_OK);
        CHECK_NEAR(yaw, 0.0, 0.0);
        sum += (double)d.z;
    }
    return sum;
}

TEST(deltas_sum_to_the_displacement_across_loops)
{
    amx_animation *src = walk("walk", 2.0f), *rm = extract(src, AMX_ROOT_MOTION_Z, false);
    /* one loop: the loop's displacement */
    CHECK_NEAR(summed_z(rm, true, 0.0, 1.0, 1.0 / 60.0), 2.0, 1e-4);
    /* 3.3 loops at 60 Hz: 3 strides + 0.3 of one, wraps included */
    CHECK_NEAR(summed_z(rm, true, 0.0, 3.3, 1.0 / 60.0), 3.0 * 2.0 + 0.3 * 2.0, 1e-4);
    /* backward play gives the opposite */
    CHECK_NEAR(summed_z(rm, true, 3.3, 0.0, 1.0 / 60.0), -6.6, 1e-4);
    /* starting mid-loop, negative times */
    CHECK_NEAR(summed_z(rm, true, -1.25, 0.75, 1.0 / 30.0), 4.0, 1e-4);
    /* clamped play stops at the end */
    CHECK_NEAR(summed_z(rm, false, 0.0, 3.3, 1.0 / 60.0), 2.0, 1e-4);
    amx_animation_free(rm);
    amx_animation_free(src);
}

/* A 1 s circle of radius 1 about +Y, the root facing along its path. */
static amx_animation *circle(void)
{
    float times[17];
    amx_vec3 pos[17];
    amx_quat rot[17];
    for (int k = 0; k <= 16; k++) {
        double a = 2.0 * PI_D * k / 16.0;
        times[k] = (float)k / 16.0f;
        pos[k] = amx_vec3_make((float)sin(a), 0.9f, (float)cos(a) - 1.0f);
        rot[k] = amx_quat_from_angle_axis(amx_vec3_make(0, 1, 0), (float)a + 0.3f); /* a tilt-free yaw */
    }
    const char *names[2] = {"Hips.pos", "Hips.rotquat"};
    amx_track *tracks[2] = {vec3_track(17, times, pos, AMX_TRACK_KIND_LINEAR), quat_track(17, times, rot)};
    return animation("circle", 2, names, tracks);
}

TEST(yaw_is_extracted_and_deltas_are_in_the_character_frame)
{
    amx_animation *src = circle(), *rm = extract(src, AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Z, true);
    /* the residual rotation keeps the first key's yaw (0.3 rad) at every key */
    for (int k = 0; k <= 16; k++) {
        amx_quat q = eval(rm, "Hips.rotquat", (float)k / 16.0f).as.q;
        CHECK_NEAR(fabs(2.0 * atan2((double)q.y, (double)q.w)), 0.3, 1e-5);
        CHECK_NEAR(eval(rm, "Hips.motion_yaw", (float)k / 16.0f).as.f, 2.0 * PI_D * k / 16.0, 1e-5);
    }
    /* integrate like a game: position += R(heading) delta, heading += yaw */
    double px = 0.0, pz = 0.0, heading = 0.0, dt = 1.0 / 60.0;
    amx_vec3 up = amx_vec3_make(0, 1, 0);
    for (int f = 0; f < 90; f++) {
        amx_vec3 d;
        float yaw;
        CHECK_RESULT(amx_root_motion_delta(rm, "Hips", up, true, f * dt, (f + 1) * dt, &d, &yaw), AMX_OK);
        px += cos(heading) * (double)d.x + sin(heading) * (double)d.z;
        pz += -sin(heading) * (double)d.x + cos(heading) * (double)d.z;
        heading += (double)yaw;
        double t = (f + 1) * dt;
        if (f + 1 == 60) { /* one full circle: back at the start, turned once */
            CHECK_NEAR(px, 0.0, 1e-3);
            CHECK_NEAR(pz, 0.0, 1e-3);
            CHECK_NEAR(heading, 2.0 * PI_D, 1e-4);
        }
        if (f + 1 == 90) { /* half a loop more: the animation's own position after half a circle */
            amx_vec3 m = eval(rm, "Hips.motion_pos", (float)(t - 1.0)).as.v3;
            CHECK_NEAR(px, m.x, 1e-3);
            CHECK_NEAR(pz, m.z, 1e-3);
            CHECK_NEAR(heading, 3.0 * PI_D, 1e-4);
        }
    }
    amx_animation_free(rm);
    amx_animation_free(src);
}

TEST(playlist_blends_slot_deltas_by_weight)
{
    amx_animation *slow_src = walk("slow", 1.0f), *fast_src = walk("fast", 3.0f);
    amx_animation *anims[2] = {extract(slow_src, AMX_ROOT_MOTION_Z, false), extract(fast_src, AMX_ROOT_MOTION_Z, false)};
    amx_animation_free(slow_src);
    amx_animation_free(fast_src);
    amx_animation_set_desc sd = {anims, 2, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_playlist pl;
    amx_playlist_init(&pl, set);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 1, 1), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pl, 0, 0.25f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pl, 1, 0.75f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 1, AMX_WRAP_MODE_REPEAT), AMX_OK);
    amx_vec3 d;
    float yaw;
    CHECK_RESULT(amx_playlist_root_motion(&pl, "Hips", amx_vec3_make(0, 0, 0), 0.5, 2.5, &d, &yaw), AMX_OK);
    CHECK_NEAR(d.z, 0.25 * 2.0 * 1.0 + 0.75 * 2.0 * 3.0, 1e-4); /* two seconds of each, by weight */
    /* no playing slot: no motion */
    amx_playlist_clear(&pl);
    CHECK_RESULT(amx_playlist_root_motion(&pl, "Hips", amx_vec3_make(0, 0, 0), 0.5, 2.5, &d, &yaw), AMX_OK);
    CHECK_NEAR(d.z, 0.0, 0.0);
    CHECK_RESULT(amx_playlist_root_motion(&pl, "Hips", amx_vec3_make(0, 0, 0), (double)NAN, 2.5, &d, &yaw),
                 AMX_ERR_NON_FINITE);
    amx_animation_set_free(set);
}

TEST(extraction_errors_and_allocation_failures)
{
    amx_animation *src = walk("walk", 2.0f);
    amx_root_motion_desc d;
    memset(&d, 0, sizeof d);
    d.source = src;
    d.root = "Hips";
    amx_animation *out = NULL;
    amx_error err;
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT); /* nothing asked */
    d.axes = 8u;
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &out, &err), AMX_ERR_INVALID_ARGUMENT);
    d.axes = AMX_ROOT_MOTION_Z;
    d.yaw = true; /* no rotation track */
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &out, &err), AMX_ERR_NOT_FOUND);
    CHECK(strstr(err.message, "Hips.rotquat") != NULL);
    d.yaw = false;
    d.root = "Spine";
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &out, &err), AMX_ERR_NOT_FOUND);
    CHECK(out == NULL);
    d.root = "Hips";
    amx_animation *once = extract(src, AMX_ROOT_MOTION_Z, false);
    d.source = once; /* extracting twice */
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &out, &err), AMX_ERR_DUPLICATE_NAME);
    d.source = src;
    amx_vec3 delta;
    CHECK_RESULT(amx_root_motion_delta(once, "Hips", amx_vec3_make(0, 0, 0), true, 0.0, (double)INFINITY, &delta, NULL),
                 AMX_ERR_NON_FINITE);
    /* a missing motion track contributes zero */
    CHECK_RESULT(amx_root_motion_delta(src, "Hips", amx_vec3_make(0, 0, 0), true, 0.0, 0.5, &delta, NULL), AMX_OK);
    CHECK_NEAR(delta.z, 0.0, 0.0);
    long points = 0;
    for (long n = 1;; n++, points++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        out = NULL;
        amx_result r = amx_root_motion_extract(&d, &ta.allocator, &out, &err);
        if (r == AMX_OK) {
            amx_animation_free(out);
            CHECK_EQ_INT(ta.live_blocks, 0);
            break;
        }
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(out == NULL);
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK(points > 3);
    amx_animation_free(once);
    amx_animation_free(src);
}

TEST_MAIN(TEST_ENTRY(extraction_splits_the_chosen_axes), TEST_ENTRY(deltas_sum_to_the_displacement_across_loops),
          TEST_ENTRY(yaw_is_extracted_and_deltas_are_in_the_character_frame),
          TEST_ENTRY(playlist_blends_slot_deltas_by_weight), TEST_ENTRY(extraction_errors_and_allocation_failures))
