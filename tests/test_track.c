/* Tracks: creation, validation (one test per rule), DEFAULT / CONSTANT /
 * LINEAR evaluation, ranges, loop wrapping, cursors, accessors, allocation
 * failures. Bezier, TCB and quaternion curves are in test_track_curves.c.
 * Expected values are worked by hand from the formulas in the comments. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animix/track.h"
#include "harness.h"
#include "track_helpers.h"

/* ---- helpers ---- */

static const float times3[3] = {0.0f, 1.0f, 2.0f};

/* ---- DEFAULT ---- */

TEST(static_default_tracks)
{
    amx_value v = eval_at(amx_track_default_zero_vec3(), 12.0f);
    CHECK_EQ_INT(v.type, AMX_TYPE_VEC3);
    CHECK(v.as.v3.x == 0.0f && v.as.v3.y == 0.0f && v.as.v3.z == 0.0f);
    v = eval_at(amx_track_default_one_vec3(), -3.0f);
    CHECK(v.as.v3.x == 1.0f && v.as.v3.y == 1.0f && v.as.v3.z == 1.0f);
    v = eval_at(amx_track_default_identity_quat(), 0.0f);
    CHECK_EQ_INT(v.type, AMX_TYPE_QUAT);
    CHECK(v.as.q.x == 0.0f && v.as.q.y == 0.0f && v.as.q.z == 0.0f && v.as.q.w == 1.0f);
    CHECK(eval_f(amx_track_default_zero_float(), 1e30f) == 0.0f);
    const amx_track *t = amx_track_default_zero_float();
    CHECK_EQ_INT(amx_track_get_kind(t), AMX_TRACK_KIND_DEFAULT);
    CHECK_EQ_INT(amx_track_key_count(t), 0);
    CHECK(amx_track_begin(t) == 0.0f && amx_track_end(t) == 0.0f);
    CHECK(amx_track_loops(t)); /* the original engine's default tracks loop */
    CHECK(amx_track_default_zero_vec3() == amx_track_default_zero_vec3());
}

TEST(default_track_copies_string_and_normalises_quat)
{
    char text[8] = "walk";
    amx_value sv = {AMX_TYPE_STRING, {.s = text}};
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create_default(&sv, NULL, &t), AMX_OK);
    text[0] = 't';
    amx_value v = eval_at(t, 0.0f);
    CHECK_EQ_INT(v.type, AMX_TYPE_STRING);
    CHECK(strcmp(v.as.s, "walk") == 0);
    CHECK(v.as.s != text);
    amx_track_desc d;
    amx_track_get_desc(t, &d);
    CHECK(strcmp(d.default_value.as.s, "walk") == 0);
    amx_track_free(t);

    amx_value qv = {AMX_TYPE_QUAT, {.q = {0.0f, 0.0f, 0.0f, -2.0f}}};
    CHECK_RESULT(amx_track_create_default(&qv, NULL, &t), AMX_OK);
    v = eval_at(t, 5.0f);
    CHECK_NEAR(v.as.q.w, -1.0, 1e-7);
    amx_track_free(t);

    amx_value iv = {AMX_TYPE_INT, {.i = INT32_MIN}};
    CHECK_RESULT(amx_track_create_default(&iv, NULL, &t), AMX_OK);
    CHECK_EQ_INT(eval_i(t, 1.0f), INT32_MIN);
    amx_track_free(t);
    amx_track_free(NULL);
}

TEST(default_track_errors)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_DEFAULT;
    d.type = AMX_TYPE_FLOAT;
    d.default_value.type = AMX_TYPE_VEC3;
    expect_fail(&d, AMX_ERR_TYPE_MISMATCH, NULL);
    d.default_value.type = AMX_TYPE_FLOAT;
    d.default_value.as.f = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, NULL);
    d.default_value.as.f = 1.0f;
    d.key_count = 2;
    d.times = times3;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
    d.key_count = 0;
    d.type = d.default_value.type = AMX_TYPE_QUAT;
    d.default_value.as.q = amx_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    expect_fail(&d, AMX_ERR_VALUE_RANGE, NULL);
    d.type = d.default_value.type = AMX_TYPE_STRING;
    d.default_value.as.s = NULL;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
    CHECK_RESULT(amx_track_create_default(NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- CONSTANT: a step for every type ---- */

/* Key k holds on [t_k, t_(k+1)); the first key before, the last key after. */
static const float step_probe_times[7] = {-1.0f, 0.0f, 0.5f, 1.0f, 1.999f, 2.0f, 7.0f};
static const int step_probe_key[7] = {0, 0, 0, 1, 1, 2, 2};

TEST(constant_float_vec3_int)
{
    const float fv[3] = {1.5f, -2.0f, 4.0f};
    const amx_vec3 vv[3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    const int32_t iv[3] = {INT32_MAX, -7, INT32_MIN}; /* CONSTANT ints are exact, no +-2^24 limit */
    amx_track_desc d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    amx_track *tf = make(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_VEC3, 3, times3);
    d.values.v3 = vv;
    amx_track *tv = make(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_INT, 3, times3);
    d.values.i = iv;
    amx_track *ti = make(&d);
    for (int p = 0; p < 7; p++) {
        int k = step_probe_key[p];
        float t = step_probe_times[p];
        CHECK(eval_f(tf, t) == fv[k]);
        amx_value v = eval_at(tv, t);
        CHECK(v.as.v3.x == vv[k].x && v.as.v3.y == vv[k].y && v.as.v3.z == vv[k].z);
        CHECK_EQ_INT(eval_i(ti, t), iv[k]);
    }
    amx_track_free(tf);
    amx_track_free(tv);
    amx_track_free(ti);
}

TEST(constant_quat_rgba_bool_string)
{
    const amx_quat qv[3] = {{0, 0, 0, 2}, {0, 1, 0, 0}, {0.6f, 0, 0, 0.8f}};
    const amx_rgba cv[3] = {{1, 2, 3, 4}, {255, 0, 128, 7}, {9, 9, 9, 9}};
    const bool bv[3] = {true, false, true};
    char s0[] = "idle", s1[] = "run", s2[] = "";
    const char *const sv[3] = {s0, s1, s2};
    amx_track_desc d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_QUAT, 3, times3);
    d.values.q = qv;
    amx_track *tq = make(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_RGBA, 3, times3);
    d.values.c = cv;
    amx_track *tc = make(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_BOOL, 3, times3);
    d.values.b = bv;
    amx_track *tb = make(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING, 3, times3);
    d.values.s = sv;
    amx_track *ts = make(&d);
    s1[0] = 'X'; /* the track keeps its own copy */
    const char *expect_s[3] = {"idle", "run", ""};
    const amx_quat unit_q[3] = {{0, 0, 0, 1}, {0, 1, 0, 0}, {0.6f, 0, 0, 0.8f}};
    for (int p = 0; p < 7; p++) {
        int k = step_probe_key[p];
        float t = step_probe_times[p];
        amx_value v = eval_at(tq, t);
        CHECK_EQ_INT(v.type, AMX_TYPE_QUAT);
        CHECK_NEAR(v.as.q.x, unit_q[k].x, 1e-7);
        CHECK_NEAR(v.as.q.y, unit_q[k].y, 1e-7);
        CHECK_NEAR(v.as.q.w, unit_q[k].w, 1e-7);
        v = eval_at(tc, t);
        CHECK_EQ_INT(v.type, AMX_TYPE_RGBA);
        CHECK(memcmp(&v.as.c, &cv[k], sizeof(amx_rgba)) == 0);
        v = eval_at(tb, t);
        CHECK_EQ_INT(v.type, AMX_TYPE_BOOL);
        CHECK(v.as.b == bv[k]);
        v = eval_at(ts, t);
        CHECK_EQ_INT(v.type, AMX_TYPE_STRING);
        CHECK(strcmp(v.as.s, expect_s[k]) == 0);
    }
    amx_track_free(tq);
    amx_track_free(tc);
    amx_track_free(tb);
    amx_track_free(ts);
}

/* ---- LINEAR ---- */

TEST(linear_float_and_vec3)
{
    const float times[2] = {0.0f, 2.0f}, fv[2] = {1.0f, 5.0f};
    const amx_vec3 vv[2] = {{0, 10, -4}, {2, 0, 4}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    amx_track *tf = make(&d);
    /* 1 + (5 - 1) t / 2 */
    CHECK_NEAR(eval_f(tf, 0.5f), 2.0, 1e-6);
    CHECK_NEAR(eval_f(tf, 1.0f), 3.0, 1e-6);
    CHECK_NEAR(eval_f(tf, 1.5f), 4.0, 1e-6);
    CHECK(eval_f(tf, 0.0f) == 1.0f);
    CHECK(eval_f(tf, 2.0f) == 5.0f);
    d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, 2, times);
    d.values.v3 = vv;
    amx_track *tv = make(&d);
    amx_value v = eval_at(tv, 0.5f); /* s = 0.25 */
    CHECK_NEAR(v.as.v3.x, 0.5, 1e-6);
    CHECK_NEAR(v.as.v3.y, 7.5, 1e-6);
    CHECK_NEAR(v.as.v3.z, -2.0, 1e-6);
    amx_track_free(tf);
    amx_track_free(tv);
}

TEST(linear_int_rounds_to_nearest)
{
    const float times[2] = {0.0f, 1.0f};
    const int32_t up[2] = {0, 3}, down[2] = {0, -3}, big[2] = {-(1 << 24), 1 << 24};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_INT, 2, times);
    d.values.i = up;
    amx_track *t = make(&d);
    CHECK_EQ_INT(eval_i(t, 0.5f), 2);   /* 1.5 -> floor(2.0) */
    CHECK_EQ_INT(eval_i(t, 0.1f), 0);   /* 0.3 */
    CHECK_EQ_INT(eval_i(t, 0.25f), 1);  /* 0.75 */
    CHECK_EQ_INT(eval_i(t, 1.0f), 3);
    amx_track_free(t);
    d.values.i = down;
    t = make(&d);
    CHECK_EQ_INT(eval_i(t, 0.5f), -1);  /* -1.5 -> floor(-1.0) */
    CHECK_EQ_INT(eval_i(t, 0.25f), -1); /* -0.75 -> floor(-0.25) */
    amx_track_free(t);
    d.values.i = big; /* the +-2^24 limits are accepted */
    t = make(&d);
    CHECK_EQ_INT(eval_i(t, 0.0f), -(1 << 24));
    CHECK_EQ_INT(eval_i(t, 1.0f), 1 << 24);
    CHECK_EQ_INT(eval_i(t, 0.5f), 0);
    amx_track_free(t);
}

TEST(linear_rgba_all_channels)
{
    const float times[2] = {0.0f, 1.0f};
    const amx_rgba c[2] = {{10, 200, 0, 255}, {20, 100, 255, 0}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_RGBA, 2, times);
    d.values.c = c;
    amx_track *t = make(&d);
    /* s = 0.25: 12.5 -> 13, 175, 63.75 -> 64, 191.25 -> 191 (alpha interpolated too) */
    amx_value v = eval_at(t, 0.25f);
    CHECK_EQ_INT(v.type, AMX_TYPE_RGBA);
    CHECK_EQ_INT(v.as.c.r, 13);
    CHECK_EQ_INT(v.as.c.g, 175);
    CHECK_EQ_INT(v.as.c.b, 64);
    CHECK_EQ_INT(v.as.c.a, 191);
    v = eval_at(t, 1.0f);
    CHECK(memcmp(&v.as.c, &c[1], sizeof(amx_rgba)) == 0);
    amx_track_free(t);
}

/* Angle of the rotation of (1, 0, 0) about Z by q. */
static double z_angle(amx_quat q)
{
    amx_vec3 x = amx_quat_rotate(q, amx_vec3_make(1.0f, 0.0f, 0.0f));
    return atan2((double)x.y, (double)x.x);
}

TEST(linear_quat_takes_shortest_arc)
{
    const float times[3] = {0.0f, 1.0f, 2.0f};
    float h = sqrtf(0.5f);
    /* identity, then -(90 deg about Z), then 180 deg about Z: each step is a
     * 90 degree rotation even though the second key is in the far hemisphere. */
    const amx_quat q[3] = {{0, 0, 0, 3}, {0, 0, -h, -h}, {0, 0, 1, 0}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_QUAT, 3, times);
    d.values.q = q;
    amx_track *t = make(&d);
    amx_value v = eval_at(t, 0.0f);
    CHECK_NEAR(v.as.q.w, 1.0, 1e-7); /* normalised at build */
    CHECK_NEAR(z_angle(eval_at(t, 0.5f).as.q), (double)AMX_PI / 4.0, 1e-5);
    CHECK_NEAR(z_angle(eval_at(t, 0.25f).as.q), (double)AMX_PI / 8.0, 1e-5);
    CHECK_NEAR(z_angle(eval_at(t, 1.5f).as.q), 3.0 * (double)AMX_PI / 4.0, 1e-5);
    for (float s = 0.0f; s <= 2.0f; s += 0.125f)
        CHECK_NEAR(amx_quat_length(eval_at(t, s).as.q), 1.0, 1e-6);
    amx_track_free(t);
}

/* ---- outside the range, loops ---- */

TEST(outside_the_keys_holds_end_values)
{
    const float times[2] = {1.0f, 3.0f}, fv[2] = {-1.0f, 7.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    amx_track *t = make(&d);
    CHECK(eval_f(t, 0.999f) == -1.0f);
    CHECK(eval_f(t, -1e30f) == -1.0f);
    CHECK(eval_f(t, 3.0f) == 7.0f);
    CHECK(eval_f(t, 1e30f) == 7.0f);
    amx_track_free(t);
    /* An unlocked range does not change the hold outside the keys. */
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 10.0f;
    t = make(&d);
    CHECK(eval_f(t, 0.5f) == -1.0f);
    CHECK(eval_f(t, 5.0f) == 7.0f);
    CHECK(amx_track_begin(t) == 0.0f && amx_track_end(t) == 10.0f);
    CHECK(!amx_track_range_locked(t));
    amx_track_free(t);
}

TEST(loop_wraps_locked_range)
{
    const float times[2] = {0.0f, 1.0f}, fv[2] = {0.0f, 10.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    d.loop = true;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.25f), 2.5, 1e-6);
    CHECK_NEAR(eval_f(t, 1.25f), 2.5, 1e-6);
    CHECK_NEAR(eval_f(t, -0.75f), 2.5, 1e-6);
    CHECK_NEAR(eval_f(t, -10.75f), 2.5, 1e-6);
    CHECK_NEAR(eval_f(t, 1048576.25f), 2.5, 1e-6); /* 2^20 + 0.25 is exact in float */
    CHECK(eval_f(t, 1.0f) == 0.0f);                /* exact period multiples: the first key */
    CHECK(eval_f(t, 3.0f) == 0.0f);
    CHECK(eval_f(t, -2.0f) == 0.0f);
    CHECK_NEAR(eval_f(t, 0.999f), 9.99, 1e-4);
    float huge[4] = {1e30f, -1e30f, FLT_MAX, -FLT_MAX};
    for (int i = 0; i < 4; i++) {
        float v = eval_f(t, huge[i]);
        CHECK(v >= 0.0f && v <= 10.0f);
    }
    amx_track_free(t);
}

TEST(loop_interval_is_anchored_at_the_first_key)
{
    /* keys at 1 and 2, locked: period 1, loop interval [1, 2) */
    const float times[2] = {1.0f, 2.0f}, fv[2] = {0.0f, 10.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    d.loop = true;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.25f), 2.5, 1e-6);
    CHECK_NEAR(eval_f(t, 2.5f), 5.0, 1e-6);
    amx_track_free(t);
}

TEST(loop_gap_is_interpolated)
{
    /* keys 0 @1 and 10 @2, range [0, 4]: period 4, loop interval [1, 5), the
     * gap [2, 5) runs from 10 back to 0 over 3 s (the original held 0 there). */
    const float times[2] = {1.0f, 2.0f}, fv[2] = {0.0f, 10.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 4.0f;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 1.5f), 5.0, 1e-6);
    CHECK(eval_f(t, 2.0f) == 10.0f);
    CHECK_NEAR(eval_f(t, 3.5f), 5.0, 1e-5);            /* s = 1.5 / 3 */
    CHECK_NEAR(eval_f(t, 0.5f), 10.0 - 25.0 / 3.0, 1e-5); /* wraps to 4.5: s = 2.5 / 3 */
    CHECK_NEAR(eval_f(t, 4.999f), 10.0 * 0.001 / 3.0, 1e-4);
    CHECK(eval_f(t, 5.0f) == 0.0f);
    CHECK(amx_track_begin(t) == 0.0f && amx_track_end(t) == 4.0f);
    amx_track_free(t);
    /* CONSTANT: the step holds the last key through the gap. */
    d.kind = AMX_TRACK_KIND_CONSTANT;
    t = make(&d);
    CHECK(eval_f(t, 3.5f) == 10.0f);
    CHECK(eval_f(t, 0.5f) == 10.0f);
    CHECK(eval_f(t, 1.5f) == 0.0f);
    amx_track_free(t);
}

TEST(loop_single_key_returns_the_key)
{
    const float time = 1.0f, fv = 3.5f;
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 1, &time);
    d.values.f = &fv;
    d.loop = true;
    amx_track *t = make(&d);
    CHECK(eval_f(t, 0.0f) == 3.5f);
    CHECK(eval_f(t, 1.0f) == 3.5f);
    CHECK(eval_f(t, 9.0f) == 3.5f);
    amx_track_free(t);
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 2.0f;
    t = make(&d);
    CHECK(eval_f(t, 1.5f) == 3.5f);
    CHECK(eval_f(t, -7.25f) == 3.5f);
    amx_track_free(t);
}

/* ---- cursor ---- */

static amx_track *random_linear_track(uint64_t *rng, uint32_t n, bool loop)
{
    float *times = malloc(n * sizeof(float)), *values = malloc(n * sizeof(float));
    float t = amx_test_rand_float(rng, -5.0f, 5.0f);
    for (uint32_t k = 0; k < n; k++) {
        times[k] = t;
        values[k] = amx_test_rand_float(rng, -100.0f, 100.0f);
        t += amx_test_rand_float(rng, 0.001f, 0.5f);
    }
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, n, times);
    d.values.f = values;
    d.loop = loop;
    amx_track *track = make(&d);
    free(times);
    free(values);
    return track;
}

static void compare_cursor(const amx_track *t, amx_track_cursor *cur, float time)
{
    amx_value a, b;
    CHECK_RESULT(amx_track_eval(t, time, cur, &a), AMX_OK);
    CHECK_RESULT(amx_track_eval(t, time, NULL, &b), AMX_OK);
    CHECK_MSG(a.as.f == b.as.f, "cursor %.9g vs %.9g at t=%.9g", (double)a.as.f, (double)b.as.f, (double)time);
}

TEST(cursor_matches_binary_search)
{
    uint64_t rng = amx_test_seed();
    for (int round = 0; round < 4; round++) {
        amx_track *t = random_linear_track(&rng, 200, round & 1);
        float begin = amx_track_begin(t), end = amx_track_end(t);
        amx_track_cursor cur = {0};
        /* forward playback with small, sometimes zero, steps, past the end */
        for (float time = begin - 1.0f; time < end + (end - begin); time += amx_test_rand_float(&rng, 0.0f, 0.05f))
            compare_cursor(t, &cur, time);
        /* random jumps */
        for (int i = 0; i < 2000; i++)
            compare_cursor(t, &cur, amx_test_rand_float(&rng, begin - 2.0f, end + 2.0f));
        amx_track_free(t);
    }
}

TEST(garbage_cursor_is_safe)
{
    uint64_t rng = amx_test_seed() ^ 0x1234u;
    amx_track *t = random_linear_track(&rng, 50, false);
    const uint32_t garbage[5] = {0xFFFFFFFFu, 49, 48, 50, 123456};
    for (int i = 0; i < 5; i++) {
        amx_track_cursor cur = {garbage[i]};
        compare_cursor(t, &cur, amx_track_key_time(t, 10) + 0.001f);
        cur.key = garbage[i];
        compare_cursor(t, &cur, amx_track_begin(t) - 1.0f);
        cur.key = garbage[i];
        compare_cursor(t, &cur, amx_track_end(t) + 1.0f);
    }
    /* a cursor used with another (shorter) track */
    const float times[2] = {0.0f, 1.0f}, fv[2] = {0.0f, 1.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, times);
    d.values.f = fv;
    amx_track *small = make(&d);
    amx_track_cursor cur = {40};
    compare_cursor(small, &cur, 0.5f);
    amx_track_free(small);
    amx_track_free(t);
}

/* ---- eval errors ---- */

TEST(eval_rejects_non_finite_time)
{
    const float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    amx_track *t = make(&d);
    amx_value v = {AMX_TYPE_BOOL, {.b = true}};
    float bad[3] = {NAN, INFINITY, -INFINITY};
    for (int i = 0; i < 3; i++) {
        CHECK_RESULT(amx_track_eval(t, bad[i], NULL, &v), AMX_ERR_NON_FINITE);
        CHECK(v.type == AMX_TYPE_BOOL && v.as.b);
        CHECK_RESULT(amx_track_eval(amx_track_default_zero_float(), bad[i], NULL, &v), AMX_ERR_NON_FINITE);
        CHECK(v.type == AMX_TYPE_BOOL && v.as.b);
    }
    CHECK_RESULT(amx_track_eval(t, 0.0f, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_track_eval(NULL, 0.0f, NULL, &v), AMX_ERR_INVALID_ARGUMENT);
    amx_track_free(t);
}

/* ---- validation: one test per rule ---- */

TEST(validate_arguments_and_kind)
{
    const float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    amx_track *out = SENTINEL;
    CHECK_RESULT(amx_track_create(NULL, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_track_create(&d, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_test_allocator half;
    amx_test_allocator_init(&half, 0);
    half.allocator.free = NULL;
    CHECK_RESULT(amx_track_create(&d, &half.allocator, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out == SENTINEL);
    d.kind = (amx_track_kind)99;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = (amx_type)-1;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
}

TEST(validate_unsupported_kind_type)
{
    const bool bv[3] = {true, false, true};
    const char *const sv[3] = {"a", "b", "c"};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_BOOL, 3, times3);
    d.values.b = bv;
    expect_fail(&d, AMX_ERR_UNSUPPORTED, "tcb");
    d.kind = AMX_TRACK_KIND_LINEAR;
    expect_fail(&d, AMX_ERR_UNSUPPORTED, "bool");
    d.kind = AMX_TRACK_KIND_BEZIER;
    d.type = AMX_TYPE_STRING;
    d.values.s = sv;
    expect_fail(&d, AMX_ERR_UNSUPPORTED, "string");
}

TEST(validate_key_count_and_arrays)
{
    const float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 0, times3);
    d.values.f = fv;
    expect_fail(&d, AMX_ERR_NO_KEYS, NULL);
    d.key_count = AMX_TRACK_MAX_KEYS + 1;
    expect_fail(&d, AMX_ERR_LIMIT, NULL);
    d.key_count = 3;
    d.times = NULL;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
    d.times = times3;
    d.values.f = NULL;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
}

TEST(validate_times)
{
    const float fv[4] = {1, 2, 3, 4};
    float times[4] = {0.0f, 1.0f, 2.0f, 3.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_FLOAT, 4, times);
    d.values.f = fv;
    times[2] = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 2");
    times[2] = INFINITY;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 2");
    times[2] = 0.5f; /* unsorted */
    expect_fail(&d, AMX_ERR_KEYS_NOT_INCREASING, "at key 2 (0.5 after 1)");
    times[2] = 1.5f;
    times[1] = 1.5f; /* duplicate */
    expect_fail(&d, AMX_ERR_KEYS_NOT_INCREASING, "at key 2 (1.5 after 1.5)");
}

TEST(validate_values)
{
    float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    fv[1] = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 1");
    amx_vec3 vv[3] = {{0, 0, 0}, {0, 0, 0}, {0, INFINITY, 0}};
    d.type = AMX_TYPE_VEC3;
    d.values.v3 = vv;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 2");
    amx_quat qv[3] = {{0, 0, 0, 1}, {0, 0, 0, 0}, {0, 0, 0, 1}};
    d.type = AMX_TYPE_QUAT;
    d.values.q = qv;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "zero quaternion at key 1");
    qv[1].w = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 1");
    d.kind = AMX_TRACK_KIND_CONSTANT;
    qv[1].w = 0.0f;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, NULL); /* zero quats are rejected by every kind */
    const char *sv[3] = {"a", NULL, "c"};
    d.type = AMX_TYPE_STRING;
    d.values.s = sv;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, "key 1");
}

TEST(validate_int_range)
{
    int32_t iv[3] = {0, (1 << 24) + 1, 0};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_INT, 3, times3);
    d.values.i = iv;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 1");
    iv[1] = -(1 << 24) - 1;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 1");
    d.kind = AMX_TRACK_KIND_TCB;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 1");
    d.kind = AMX_TRACK_KIND_CONSTANT; /* exact ints: no limit */
    amx_track *t = make(&d);
    CHECK_EQ_INT(eval_i(t, 1.0f), -(1 << 24) - 1);
    amx_track_free(t);
}

TEST(validate_range)
{
    const float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    d.range_unlocked = true;
    d.range_begin = 2.0f;
    d.range_end = 2.0f;
    expect_fail(&d, AMX_ERR_INVALID_RANGE, NULL);
    d.range_begin = 3.0f;
    expect_fail(&d, AMX_ERR_INVALID_RANGE, NULL);
    d.range_begin = 0.5f; /* does not contain key 0 */
    d.range_end = 5.0f;
    expect_fail(&d, AMX_ERR_INVALID_RANGE, "contain");
    d.range_begin = 0.0f;
    d.range_end = 1.5f; /* does not contain key 2 */
    expect_fail(&d, AMX_ERR_INVALID_RANGE, "contain");
    d.range_end = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, NULL);
    d.range_end = INFINITY;
    expect_fail(&d, AMX_ERR_NON_FINITE, NULL);
    d.range_begin = -3e38f; /* length overflows a float */
    d.range_end = 3e38f;
    expect_fail(&d, AMX_ERR_INVALID_RANGE, "overflows");
    d.range_begin = 0.0f;
    d.range_end = 2.0f; /* exactly the keys: accepted */
    amx_track *t = make(&d);
    amx_track_free(t);
    const float wide[2] = {-3e38f, 3e38f}; /* key span overflows a float */
    amx_track_desc w = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 2, wide);
    w.values.f = fv;
    expect_fail(&w, AMX_ERR_INVALID_RANGE, "overflows");
    /* a locked range ignores the range fields */
    d.range_unlocked = false;
    d.range_end = NAN;
    t = make(&d);
    CHECK(amx_track_begin(t) == 0.0f && amx_track_end(t) == 2.0f && amx_track_range_locked(t));
    amx_track_free(t);
}

/* ---- allocation ---- */

static amx_result create_with(const amx_track_desc *d, amx_test_allocator *ta, amx_track **out)
{
    amx_error err;
    return amx_track_create(d, &ta->allocator, out, &err);
}

static void check_oom_loop(const amx_track_desc *d)
{
    for (long n = 1;; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_track *out = SENTINEL;
        amx_result r = create_with(d, &ta, &out);
        if (r == AMX_OK) {
            CHECK_EQ_INT(ta.allocations, 1); /* one block per track */
            CHECK_EQ_INT(ta.live_blocks, 1);
            amx_value v;
            CHECK_RESULT(amx_track_eval(out, 0.5f, NULL, &v), AMX_OK);
            amx_track_free(out);
            CHECK_EQ_INT(ta.live_blocks, 0);
            CHECK_EQ_INT(ta.live_bytes, 0);
            CHECK_EQ_INT(n, 2);
            break;
        }
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(out == SENTINEL);
        CHECK_EQ_INT(ta.live_blocks, 0);
        if (n > 10)
            break;
    }
}

TEST(allocation_failures_leak_nothing)
{
    const float fv[3] = {1, 2, 3};
    const char *const sv[3] = {"alpha", "", "gamma"};
    const amx_angle_axis aa[3] = {{{0, 0, 1}, 1.0f}, {{1, 0, 0}, 7.0f}, {{0, 1, 0}, -0.5f}};
    const amx_tcb tcb[3] = {{0.1f, 0.2f, 0.3f, 0.4f, 0.5f}, {0, 0, 0, 0, 0}, {0, 0, 0, 1, 1}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    check_oom_loop(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING, 3, times3);
    d.values.s = sv;
    check_oom_loop(&d);
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, 3, times3);
    d.values.aa = aa;
    d.tcb = tcb;
    d.loop = true;
    check_oom_loop(&d);
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    d.tcb = tcb;
    check_oom_loop(&d);
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_DEFAULT;
    d.type = AMX_TYPE_STRING;
    d.default_value.type = AMX_TYPE_STRING;
    d.default_value.as.s = "rest";
    check_oom_loop(&d);
}

TEST(free_uses_the_track_allocator)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    const float fv[3] = {1, 2, 3};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 3, times3);
    d.values.f = fv;
    amx_track *t = NULL;
    CHECK_RESULT(create_with(&d, &ta, &t), AMX_OK);
    CHECK(ta.live_bytes > 0);
    amx_track_free(t);
    CHECK_EQ_INT(ta.frees, 1);
    CHECK_EQ_INT(ta.live_bytes, 0);
}

/* ---- accessors ---- */

TEST(accessors_and_keys_in_range)
{
    const float times[4] = {0.0f, 1.0f, 2.0f, 3.0f}, fv[4] = {1, 2, 3, 4};
    amx_track_desc d = keyed(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 4, times);
    d.values.f = fv;
    d.loop = true;
    amx_track *t = make(&d);
    CHECK_EQ_INT(amx_track_get_kind(t), AMX_TRACK_KIND_LINEAR);
    CHECK_EQ_INT(amx_track_get_type(t), AMX_TYPE_FLOAT);
    CHECK_EQ_INT(amx_track_key_count(t), 4);
    CHECK(amx_track_begin(t) == 0.0f && amx_track_end(t) == 3.0f);
    CHECK(amx_track_loops(t) && amx_track_range_locked(t));
    CHECK(amx_track_key_time(t, 2) == 2.0f);
    uint32_t first = 99, count = 99;
    amx_track_keys_in_range(t, 1.0f, 2.0f, &first, &count); /* closed interval */
    CHECK(first == 1 && count == 2);
    amx_track_keys_in_range(t, 0.5f, 0.7f, &first, &count);
    CHECK(count == 0);
    amx_track_keys_in_range(t, -5.0f, 10.0f, &first, &count);
    CHECK(first == 0 && count == 4);
    amx_track_keys_in_range(t, 3.0f, 3.0f, &first, &count);
    CHECK(first == 3 && count == 1);
    amx_track_keys_in_range(t, 2.5f, 1.0f, &first, &count);
    CHECK(count == 0);
    amx_track_keys_in_range(t, 4.0f, 5.0f, &first, &count);
    CHECK(first == 4 && count == 0);
    amx_track_free(t);
    CHECK(strcmp(amx_track_kind_name(AMX_TRACK_KIND_DEFAULT), "default") == 0);
    CHECK(strcmp(amx_track_kind_name(AMX_TRACK_KIND_CONSTANT), "constant") == 0);
    CHECK(strcmp(amx_track_kind_name(AMX_TRACK_KIND_LINEAR), "linear") == 0);
    CHECK(strcmp(amx_track_kind_name(AMX_TRACK_KIND_BEZIER), "bezier") == 0);
    CHECK(strcmp(amx_track_kind_name(AMX_TRACK_KIND_TCB), "tcb") == 0);
    CHECK(amx_track_kind_name(AMX_TRACK_KIND_COUNT) == NULL);
}

/* get_desc hands back the key data; a track rebuilt from it evaluates the same. */
static void check_desc_round_trip(const amx_track_desc *d)
{
    amx_track *t = make(d);
    amx_track_desc back;
    amx_track_get_desc(t, &back);
    CHECK_EQ_INT(back.kind, d->kind);
    CHECK_EQ_INT(back.type, d->type);
    CHECK_EQ_INT(back.key_count, d->key_count);
    CHECK(back.loop == d->loop && back.range_unlocked == d->range_unlocked);
    CHECK(memcmp(back.times, d->times, d->key_count * sizeof(float)) == 0);
    CHECK((back.tcb != NULL) == (d->tcb != NULL));
    CHECK((back.step != NULL) == (d->step != NULL));
    CHECK((back.in_tangents != NULL) == (d->in_tangents != NULL));
    amx_track *u = make(&back);
    for (float time = -1.0f; time < 6.0f; time += 0.0625f) {
        amx_value a = eval_at(t, time), b = eval_at(u, time);
        CHECK(amx_value_equal(&a, &b));
    }
    amx_track_free(t);
    amx_track_free(u);
}

TEST(get_desc_round_trips)
{
    const float times[3] = {0.0f, 1.0f, 2.5f}, fv[3] = {1, -2, 3}, tan[3] = {0.5f, 1, -1};
    const bool step[3] = {false, true, false};
    const amx_tcb tcb[3] = {{0.1f, 0.2f, 0.3f, 0.4f, 0.5f}, {0, 0, 0, 0, 0}, {0, 0.5f, 0, 1, 1}};
    const amx_angle_axis aa[3] = {{{0, 0, 1}, 1.0f}, {{1, 0, 0}, 7.0f}, {{0, 1, 0}, -0.5f}};
    const char *const sv[3] = {"a", "bb", "ccc"};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 3, times);
    d.values.f = fv;
    d.in_tangents = d.out_tangents = tan;
    d.step = step;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = -1.0f;
    d.range_end = 4.0f;
    check_desc_round_trip(&d);
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, 3, times);
    d.values.aa = aa;
    d.tcb = tcb;
    check_desc_round_trip(&d);
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 3, times);
    d.values.f = fv;
    d.loop = true;
    check_desc_round_trip(&d);
    d = keyed(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING, 3, times);
    d.values.s = sv;
    check_desc_round_trip(&d);
}

TEST_MAIN(TEST_ENTRY(static_default_tracks), TEST_ENTRY(default_track_copies_string_and_normalises_quat),
          TEST_ENTRY(default_track_errors), TEST_ENTRY(constant_float_vec3_int),
          TEST_ENTRY(constant_quat_rgba_bool_string), TEST_ENTRY(linear_float_and_vec3),
          TEST_ENTRY(linear_int_rounds_to_nearest), TEST_ENTRY(linear_rgba_all_channels),
          TEST_ENTRY(linear_quat_takes_shortest_arc), TEST_ENTRY(outside_the_keys_holds_end_values),
          TEST_ENTRY(loop_wraps_locked_range), TEST_ENTRY(loop_interval_is_anchored_at_the_first_key),
          TEST_ENTRY(loop_gap_is_interpolated), TEST_ENTRY(loop_single_key_returns_the_key),
          TEST_ENTRY(cursor_matches_binary_search), TEST_ENTRY(garbage_cursor_is_safe),
          TEST_ENTRY(eval_rejects_non_finite_time), TEST_ENTRY(validate_arguments_and_kind),
          TEST_ENTRY(validate_unsupported_kind_type), TEST_ENTRY(validate_key_count_and_arrays),
          TEST_ENTRY(validate_times), TEST_ENTRY(validate_values), TEST_ENTRY(validate_int_range),
          TEST_ENTRY(validate_range), TEST_ENTRY(allocation_failures_leak_nothing),
          TEST_ENTRY(free_uses_the_track_allocator), TEST_ENTRY(accessors_and_keys_in_range),
          TEST_ENTRY(get_desc_round_trips))
