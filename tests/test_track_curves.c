/* Curved tracks: Bezier (values and quaternions), Kochanek-Bartels TCB
 * (values and angle-axis rotations), loop gaps of curved tracks, and their
 * validation rules. Expected values come from independent formulas written
 * here (Catmull-Rom, the glTF Hermite form, hand-worked examples), never from
 * values printed by the code under test. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animix/track.h"
#include "harness.h"
#include "track_helpers.h"

#define PI_D 3.14159265358979323846

/* ---- helpers ---- */

/* Rotation angle about Z of q, from the image of (1, 0, 0), in (-pi, pi]. */
static double z_angle(amx_quat q)
{
    amx_vec3 x = amx_quat_rotate(q, amx_vec3_make(1.0f, 0.0f, 0.0f));
    return atan2((double)x.y, (double)x.x);
}

static double deg(double d) { return d * PI_D / 180.0; }

/* |a - b| modulo 2 pi. */
static double angle_diff(double a, double b)
{
    double d = fmod(fabs(a - b), 2.0 * PI_D);
    return d > PI_D ? 2.0 * PI_D - d : d;
}

#define CHECK_ANGLE(a, b, eps) CHECK_NEAR(angle_diff((a), (b)), 0.0, (eps))

/* True when a and b are the same rotation (q or -q). */
static bool same_rotation(amx_quat a, amx_quat b, double eps)
{
    double d = fabs((double)amx_quat_dot(a, b));
    return d > 1.0 - eps;
}

static amx_quat rot_z(double degrees)
{
    return amx_quat_make(0.0f, 0.0f, (float)sin(deg(degrees) / 2.0), (float)cos(deg(degrees) / 2.0));
}

/* Catmull-Rom through p1 (s = 0) and p2 (s = 1). */
static double catmull_rom(float f0, float f1, float f2, float f3, double s)
{
    double p0 = (double)f0, p1 = (double)f1, p2 = (double)f2, p3 = (double)f3;
    return 0.5 * (2.0 * p1 + (-p0 + p2) * s + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s * s +
                  (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * s * s * s);
}

/* glTF CUBICSPLINE: p(s) = h00 v0 + h10 d out0 + h01 v1 + h11 d in1. */
static double hermite(float fv0, float fout0, float fv1, float fin1, double d, double s)
{
    double v0 = (double)fv0, out0 = (double)fout0, v1 = (double)fv1, in1 = (double)fin1;
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * d * out0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * d * in1;
}

/* ---- Bezier, values ---- */

TEST(bezier_chord_tangents_are_linear)
{
    const float times[2] = {0.0f, 2.0f}, v[2] = {0.0f, 4.0f}, slope[2] = {2.0f, 2.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.in_tangents = d.out_tangents = slope;
    amx_track *t = make(&d);
    for (float time = 0.0f; time <= 2.0f; time += 0.125f)
        CHECK_NEAR(eval_f(t, time), 2.0 * (double)time, 1e-5);
    amx_track_free(t);
}

TEST(bezier_hand_computed)
{
    /* D = 1: P0 = 0, P1 = 0 + 3/3 = 1, P2 = 1 - 0 = 1, P3 = 1:
     * B(0.5) = 3 * 1 * 0.25 * 0.5 + 3 * 1 * 0.5 * 0.25 + 0.125 = 0.875 */
    const float times[2] = {0.0f, 1.0f}, v[2] = {0.0f, 1.0f};
    float in[2] = {0.0f, 0.0f}, out[2] = {3.0f, 0.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.in_tangents = in;
    d.out_tangents = out;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.5f), 0.875, 1e-6);
    amx_track_free(t);
    /* in_1 = 3 (derivative convention: P2 = V_b - in_b D/3 = 0): B(0.5) = 0.375 + 0.125 = 0.5 */
    in[1] = 3.0f;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 0.5f), 0.5, 1e-6);
    amx_track_free(t);
    /* D = 2 with out_0 = 1.5 gives the same handle P1 = 1: the same curve in s. */
    const float times2[2] = {0.0f, 2.0f};
    in[1] = 0.0f;
    out[0] = 1.5f;
    d.times = times2;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 1.0f), 0.875, 1e-6);
    amx_track_free(t);
}

TEST(bezier_equals_gltf_hermite)
{
    uint64_t rng = amx_test_seed();
    const float times[4] = {0.0f, 0.5f, 2.0f, 2.25f};
    float v[4 * 3], in[4 * 3], out[4 * 3];
    for (int i = 0; i < 12; i++) {
        v[i] = amx_test_rand_float(&rng, -5.0f, 5.0f);
        in[i] = amx_test_rand_float(&rng, -10.0f, 10.0f);
        out[i] = amx_test_rand_float(&rng, -10.0f, 10.0f);
    }
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_VEC3, 4, times);
    d.values.v3 = (const amx_vec3 *)(const void *)v;
    d.in_tangents = in;
    d.out_tangents = out;
    amx_track *t = make(&d);
    for (int k = 0; k < 3; k++) {
        double dur = (double)times[k + 1] - (double)times[k];
        for (double s = 0.0; s <= 1.0; s += 0.1) {
            amx_value val = eval_at(t, (float)((double)times[k] + s * dur));
            float got[3] = {val.as.v3.x, val.as.v3.y, val.as.v3.z};
            for (int c = 0; c < 3; c++) {
                double want = hermite(v[k * 3 + c], out[k * 3 + c], v[(k + 1) * 3 + c], in[(k + 1) * 3 + c], dur, s);
                CHECK_NEAR(got[c], want, 2e-4);
            }
        }
    }
    amx_track_free(t);
}

TEST(bezier_step_holds_the_key)
{
    const float times[3] = {0.0f, 1.0f, 2.0f}, v[3] = {0.0f, 10.0f, 0.0f}, tan[3] = {0.0f, 0.0f, 0.0f};
    const bool step[3] = {true, false, true};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 3, times);
    d.values.f = v;
    d.in_tangents = d.out_tangents = tan;
    d.step = step;
    amx_track *t = make(&d);
    CHECK(eval_f(t, 0.5f) == 0.0f);
    CHECK(eval_f(t, 0.999f) == 0.0f);
    CHECK(eval_f(t, 1.0f) == 10.0f);
    CHECK_NEAR(eval_f(t, 1.5f), 5.0, 1e-6); /* zero tangents: 10 + (0 - 10) (3s^2 - 2s^3) */
    CHECK(eval_f(t, 3.0f) == 0.0f);
    amx_track_free(t);
}

TEST(bezier_int_and_rgba_round_and_clamp)
{
    const float times[2] = {0.0f, 1.0f};
    const int32_t iv[2] = {0, 10};
    float slope[2] = {10.0f, 10.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_INT, 2, times);
    d.values.i = iv;
    d.in_tangents = d.out_tangents = slope;
    amx_track *t = make(&d);
    CHECK_EQ_INT(eval_at(t, 0.25f).as.i, 3); /* 2.5 -> 3 */
    CHECK_EQ_INT(eval_at(t, 0.24f).as.i, 2);
    amx_track_free(t);
    /* A huge overshoot saturates instead of overflowing the int. */
    float big_in[2] = {0.0f, 0.0f}, big_out[2] = {1e12f, 0.0f};
    d.in_tangents = big_in;
    d.out_tangents = big_out;
    t = make(&d);
    CHECK_EQ_INT(eval_at(t, 0.5f).as.i, INT32_MAX);
    amx_track_free(t);

    /* rgba: linear tangents 255/s on every channel, alpha included */
    const amx_rgba c[2] = {{0, 0, 0, 0}, {255, 255, 255, 255}};
    float ctan[8] = {255, 255, 255, 255, 255, 255, 255, 255};
    d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_RGBA, 2, times);
    d.values.c = c;
    d.in_tangents = d.out_tangents = ctan;
    t = make(&d);
    amx_value v = eval_at(t, 0.5f); /* 127.5 -> 128 */
    CHECK(v.as.c.r == 128 && v.as.c.g == 128 && v.as.c.b == 128 && v.as.c.a == 128);
    amx_track_free(t);
    /* 200 -> 250 with out_0 = 1000: B(0.5) = 25 + 200 + 93.75 + 31.25 = 350 -> 255;
     * the negated curve 55 -> 5 gives -95 -> 0. */
    const amx_rgba c2[2] = {{200, 55, 200, 55}, {250, 5, 250, 5}};
    float in2[8] = {0}, out2[8] = {1000, -1000, 1000, -1000, 0, 0, 0, 0};
    d.values.c = c2;
    d.in_tangents = in2;
    d.out_tangents = out2;
    t = make(&d);
    v = eval_at(t, 0.5f);
    CHECK(v.as.c.r == 255 && v.as.c.g == 0 && v.as.c.b == 255 && v.as.c.a == 0);
    amx_track_free(t);
}

TEST(bezier_loop_gap)
{
    /* keys 0 @0, 1 @1, out_1 = 3, range [0, 2]: the gap segment 1 -> 0 has
     * D = 1, P0 = 1, P1 = 1 + 3/3 = 2, P2 = 0 - 0, P3 = 0: B(0.5) = 0.125 + 0.75 = 0.875 */
    const float times[2] = {0.0f, 1.0f}, v[2] = {0.0f, 1.0f}, in[2] = {0.0f, 0.0f}, out[2] = {0.0f, 3.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.in_tangents = in;
    d.out_tangents = out;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 2.0f;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.5f), 0.5, 1e-6); /* P = 0, 0, 1, 1 */
    CHECK_NEAR(eval_f(t, 1.5f), 0.875, 1e-6);
    CHECK_NEAR(eval_f(t, -0.5f), 0.875, 1e-6);
    amx_track_free(t);
    /* range [0, 3]: D = 2, P1 = 1 + 3 * 2/3 = 3: B(0.5) = 0.125 + 9 * 0.125 = 1.25 at t = 2 */
    d.range_end = 3.0f;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 2.0f), 1.25, 1e-6);
    amx_track_free(t);
}

/* ---- Bezier, quaternions ---- */

TEST(bezier_quat_with_tangents_is_normalised_hermite)
{
    float h = sqrtf(0.5f);
    const float times[2] = {0.0f, 2.0f};
    const amx_quat q[2] = {{0, 0, 0, 1}, {0, 0, h, h}};
    const float in[8] = {0, 0, 0, 0, 0.0f, -0.2f, 0.25f, 0.05f}, out[8] = {0.1f, 0.0f, 0.3f, 0.0f, 0, 0, 0, 0};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 2, times);
    d.values.q = q;
    d.in_tangents = in;
    d.out_tangents = out;
    amx_track *t = make(&d);
    const float q0[4] = {q[0].x, q[0].y, q[0].z, q[0].w}, q1[4] = {q[1].x, q[1].y, q[1].z, q[1].w};
    for (double s = 0.0; s <= 1.0; s += 0.125) {
        double p[4], n = 0.0;
        for (int c = 0; c < 4; c++) {
            p[c] = hermite(q0[c], out[c], q1[c], in[4 + c], 2.0, s);
            n += p[c] * p[c];
        }
        n = sqrt(n);
        amx_quat got = eval_q(t, (float)(2.0 * s));
        CHECK_NEAR(got.x, p[0] / n, 1e-5);
        CHECK_NEAR(got.y, p[1] / n, 1e-5);
        CHECK_NEAR(got.z, p[2] / n, 1e-5);
        CHECK_NEAR(got.w, p[3] / n, 1e-5);
    }
    amx_track_free(t);
}

/* Smooth squad of rotations about one axis: every quaternion in the slerps
 * lies on one great circle, so with rotation angles (degrees) a0, a1 of the
 * keys and b0, b1 of the tangents:
 * angle(s) = o + (i - o) 2 s (1 - s), o = a0 + (a1 - a0) s, i = b0 + (b1 - b0) s. */
static double coaxial_squad(double a0, double b0, double b1, double a1, double s)
{
    double o = a0 + (a1 - a0) * s, i = b0 + (b1 - b0) * s;
    return o + (i - o) * 2.0 * s * (1.0 - s);
}

TEST(smooth_bezier_quat_hand_computed)
{
    /* 0, 60, 120 degrees about Z, given with mixed signs. A_i = Q_i rot(-(d_prev + d_next)/4)
     * with d the rotation angles to the neighbours (ends mirror the single neighbour):
     * A_0 = -30, A_1 = 60, A_2 = 150 degrees. */
    const float times[3] = {0.0f, 1.0f, 2.0f};
    amx_quat q60 = rot_z(60.0), q120 = rot_z(120.0);
    const amx_quat q[3] = {{0, 0, 0, -1}, {-q60.x, -q60.y, -q60.z, -q60.w}, q120};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 3, times);
    d.values.q = q;
    amx_track *t = make(&d);
    for (double s = 0.0; s <= 1.0; s += 0.125) {
        CHECK_ANGLE(z_angle(eval_q(t, (float)s)), deg(coaxial_squad(0, -30, 60, 60, s)), 1e-5);
        CHECK_ANGLE(z_angle(eval_q(t, (float)(1.0 + s))), deg(coaxial_squad(60, 60, 150, 120, s)), 1e-5);
    }
    CHECK_ANGLE(z_angle(eval_q(t, 0.5f)), deg(22.5), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 1.5f)), deg(97.5), 1e-5);
    amx_track_free(t);
}

TEST(smooth_bezier_quat_passes_through_keys_and_is_unit)
{
    const float times[5] = {0.0f, 1.0f, 1.5f, 3.0f, 4.0f};
    amx_quat q[5];
    q[0] = amx_quat_make(0, 0, 0, 1);
    q[1] = amx_quat_make(-0.5f, 0.0f, 0.0f, -0.8660254f); /* -(60 deg about X) */
    q[2] = amx_quat_make(0.3f, 0.5f, -0.1f, 0.8f);        /* not unit */
    q[3] = amx_quat_make(0.0f, -0.7071068f, 0.0f, -0.7071068f);
    q[4] = amx_quat_make(0.2f, 0.2f, 0.9f, -0.1f);
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 5, times);
    d.values.q = q;
    amx_track *t = make(&d);
    for (int k = 0; k < 5; k++)
        CHECK(same_rotation(eval_q(t, times[k]), amx_quat_normalize(q[k]), 1e-6));
    amx_quat prev = eval_q(t, -0.01f);
    for (float time = 0.0f; time <= 4.01f; time += 0.01f) {
        amx_quat cur = eval_q(t, time);
        CHECK_NEAR(amx_quat_length(cur), 1.0, 1e-5);
        CHECK(same_rotation(cur, prev, 2e-3)); /* no jumps */
        prev = cur;
    }
    /* Between identity and 60 deg about X, the curve never turns past the key. */
    amx_vec3 axis;
    float angle;
    amx_quat_to_angle_axis(eval_q(t, 0.5f), &axis, &angle);
    CHECK(angle < (float)deg(60.0));
    amx_track_free(t);
}

TEST(smooth_bezier_quat_loop_gap)
{
    /* 0, 60, 120 deg at 0, 1, 2, range [0, 3], loop: cyclic neighbours give
     * A_2 = 120 - (-60 - 120)/4 = 165 and A_0 = 0 - (120 + 60)/4 = -45; the gap
     * segment squad(120, 165, -45, 0) is 98.4375 deg at s = 0.25. */
    const float times[3] = {0.0f, 1.0f, 2.0f};
    const amx_quat q[3] = {rot_z(0.0), rot_z(60.0), rot_z(120.0)};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 3, times);
    d.values.q = q;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 3.0f;
    amx_track *t = make(&d);
    CHECK_ANGLE(z_angle(eval_q(t, 2.25f)), deg(98.4375), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 2.5f)), deg(60.0), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 2.999f)), deg(0.0), 1e-2);
    CHECK_ANGLE(z_angle(eval_q(t, 3.0f)), deg(0.0), 1e-6);
    amx_track_free(t);
}

/* ---- TCB, values ---- */

TEST(tcb_zero_params_equal_catmull_rom)
{
    const float times[5] = {0, 1, 2, 3, 4}, v[5] = {0, 1, 3, 2, 5};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 5, times);
    d.values.f = v;
    amx_track *t = make(&d);
    for (double s = 0.0; s <= 1.0; s += 0.0625) {
        CHECK_NEAR(eval_f(t, (float)(1.0 + s)), catmull_rom(v[0], v[1], v[2], v[3], s), 1e-5);
        CHECK_NEAR(eval_f(t, (float)(2.0 + s)), catmull_rom(v[1], v[2], v[3], v[4], s), 1e-5);
    }
    amx_track_free(t);
}

TEST(tcb_tension_one_gives_zero_tangents)
{
    const float times[4] = {0, 1, 2, 3}, v[4] = {0, 1, 3, 2};
    const amx_tcb p = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    const amx_tcb tcb[4] = {p, p, p, p};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 4, times);
    d.values.f = v;
    d.tcb = tcb;
    amx_track *t = make(&d);
    /* V_a + (V_b - V_a)(3s^2 - 2s^3): s = 0.25 -> 0.15625 */
    CHECK_NEAR(eval_f(t, 1.25f), 1.0 + 2.0 * 0.15625, 1e-6);
    CHECK_NEAR(eval_f(t, 0.5f), 0.5, 1e-6);
    CHECK_NEAR(eval_f(t, 2.75f), 3.0 - 0.84375, 1e-6);
    amx_track_free(t);
}

TEST(tcb_ease_hand_computed)
{
    /* Two keys, no loop, T = 0: straight-line tangents V1 - V0, so the value
     * is V0 + (V1 - V0) ease(s). */
    const float times[2] = {0.0f, 1.0f}, v[2] = {0.0f, 10.0f};
    amx_tcb tcb[2] = {{0, 0, 0, 0, 0.5f}, {0, 0, 0, 0, 0}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.tcb = tcb;
    /* e0 = 0.5, e1 = 0, K = 1/1.5: s < 0.5: (K/e0) s^2; else K (2s - e0) */
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.25f), 10.0 * (4.0 / 3.0) * 0.0625, 1e-5);
    CHECK_NEAR(eval_f(t, 0.75f), 10.0 * (2.0 / 3.0), 1e-5);
    amx_track_free(t);
    /* e0 = e1 = 1: renormalised to 0.5 each, K = 1: 2 s^2, then 1 - 2 (1-s)^2 */
    tcb[0].ease_from = 1.0f;
    tcb[1].ease_to = 1.0f;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 0.25f), 1.25, 1e-5);
    CHECK_NEAR(eval_f(t, 0.75f), 8.75, 1e-5);
    amx_track_free(t);
    /* e0 = 0.2, e1 = 0.3, K = 1/1.5: 0.01/0.3, K (1 - 0.2), 1 - 0.01/0.45 */
    tcb[0].ease_from = 0.2f;
    tcb[1].ease_to = 0.3f;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 0.1f), 10.0 * 0.01 / 0.3, 1e-5);
    CHECK_NEAR(eval_f(t, 0.5f), 10.0 * 0.8 / 1.5, 1e-5);
    CHECK_NEAR(eval_f(t, 0.9f), 10.0 * (1.0 - 0.01 / 0.45), 1e-5);
    amx_track_free(t);
}

TEST(tcb_continuity_bias_hand_computed)
{
    /* Keys 0 @0, 2 @1, 3 @3; key 1 has T = 0.2, C = 0.5, B = -0.5.
     * Key 1: h = 1.5, fp = 1/1.5 -> 5/6 and fn = 2/1.5 -> 7/6 after the
     * continuity blend; tm = 0.4, cm = 0.5, cp = 1.5, bm = 1.5, bp = 0.5:
     * ksm = 1/12, ksp = 0.75, kdm = kdp = 0.35; D- = 2, D+ = 1:
     * TanTo_1 = 11/12, TanFrom_1 = 1.05. Ends: TanFrom_0 = 0.5 (3*2 - 11/12) = 61/24,
     * TanTo_2 = 0.5 (3*1 - 1.05) = 0.975.
     * s = 0.5: V_a/2 + V_b/2 + (TanFrom_a - TanTo_b)/8. */
    const float times[3] = {0.0f, 1.0f, 3.0f}, v[3] = {0.0f, 2.0f, 3.0f};
    const amx_tcb tcb[3] = {{0, 0, 0, 0, 0}, {0.2f, 0.5f, -0.5f, 0, 0}, {0, 0, 0, 0, 0}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 3, times);
    d.values.f = v;
    d.tcb = tcb;
    amx_track *t = make(&d);
    CHECK_NEAR(eval_f(t, 0.5f), 1.0 + (61.0 / 24.0 - 11.0 / 12.0) / 8.0, 1e-5); /* 1.203125 */
    CHECK_NEAR(eval_f(t, 2.0f), 2.5 + (1.05 - 0.975) / 8.0, 1e-5);             /* 2.509375 */
    /* s = 0.25: h00 = 0.84375, h01 = 0.15625, h10 = 0.140625, h11 = -0.046875 */
    CHECK_NEAR(eval_f(t, 0.25f), 2.0 * 0.15625 + 61.0 / 24.0 * 0.140625 - 11.0 / 12.0 * 0.046875, 1e-5);
    amx_track_free(t);
}

TEST(tcb_locked_loop_wraps_neighbours)
{
    /* Locked loop: keys 0 and 4 coincide; key 0's predecessor is key 3, key 4's
     * successor key 1, so both end segments are Catmull-Rom. */
    const float times[5] = {0, 1, 2, 3, 4}, v[5] = {0, 2, 1, -1, 0};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 5, times);
    d.values.f = v;
    d.loop = true;
    amx_track *t = make(&d);
    for (double s = 0.0; s < 1.0; s += 0.125) {
        CHECK_NEAR(eval_f(t, (float)s), catmull_rom(v[3], v[0], v[1], v[2], s), 1e-5);
        CHECK_NEAR(eval_f(t, (float)(3.0 + s)), catmull_rom(v[2], v[3], v[4], v[1], s), 1e-5);
        CHECK_NEAR(eval_f(t, (float)(-4.0 + s)), catmull_rom(v[3], v[0], v[1], v[2], s), 1e-5);
    }
    amx_track_free(t);
}

TEST(tcb_loop_gap_interpolates)
{
    /* Keys 0 @0, 2 @1, 1 @2, range [0, 3]: evenly spaced and cyclic, the gap
     * segment 2 -> 0 is Catmull-Rom of (V1, V2, V0, V1). */
    const float times[3] = {0, 1, 2}, v[3] = {0, 2, 1};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 3, times);
    d.values.f = v;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 3.0f;
    amx_track *t = make(&d);
    for (double s = 0.0; s < 1.0; s += 0.125) {
        CHECK_NEAR(eval_f(t, (float)(2.0 + s)), catmull_rom(v[1], v[2], v[0], v[1], s), 1e-5);
        CHECK_NEAR(eval_f(t, (float)s), catmull_rom(v[2], v[0], v[1], v[2], s), 1e-5);
    }
    amx_track_free(t);
    /* Range [0, 4] (gap 2). Last key: in 1, out 2 -> fp = 2/3, fn = 4/3 (the
     * original swapped them); D- = D+ = -1: TanFrom_2 = (2/3)(-1 - 1) = -4/3.
     * Key 0: in 2, out 1 -> ksm = ksp = 2/3 ... kdm = kdp = 1/3; D- = -1, D+ = 2:
     * TanTo_0 = 2/3. At t = 3 (s = 0.5): 0.5 + 0 + (-4/3 - 2/3)/8 = 0.25. */
    d.range_end = 4.0f;
    t = make(&d);
    CHECK_NEAR(eval_f(t, 3.0f), 0.25, 1e-5);
    amx_track_free(t);
}

TEST(tcb_loop_gap_uses_ease)
{
    /* Keys 0 @0, 10 @1, range [0, 2]: every tangent is 0 (symmetric
     * neighbours). Key 1 ease_from = 0.5: the gap segment is eased with
     * e0 = 0.5, e1 = 0 -> e = (4/3) s^2 at s = 0.25 = 1/12; 10 - 10 (3e^2 - 2e^3). */
    const float times[2] = {0, 1}, v[2] = {0, 10};
    const amx_tcb tcb[2] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0.5f}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.tcb = tcb;
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 2.0f;
    amx_track *t = make(&d);
    double e = 1.0 / 12.0;
    CHECK_NEAR(eval_f(t, 1.25f), 10.0 - 10.0 * (3 * e * e - 2 * e * e * e), 1e-5);
    CHECK_NEAR(eval_f(t, 0.5f), 5.0, 1e-5); /* 0 -> 10, not eased, zero tangents */
    amx_track_free(t);
}

TEST(tcb_int_rgba_vec3)
{
    const float times[2] = {0.0f, 1.0f};
    const int32_t iv[2] = {0, 10};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_INT, 2, times);
    d.values.i = iv;
    amx_track *t = make(&d);
    CHECK_EQ_INT(eval_at(t, 0.25f).as.i, 3); /* straight line: 2.5 -> 3 */
    amx_track_free(t);
    const amx_rgba c[2] = {{0, 10, 20, 0}, {100, 10, 30, 100}};
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_RGBA, 2, times);
    d.values.c = c;
    t = make(&d);
    amx_value v = eval_at(t, 0.5f);
    CHECK(v.as.c.r == 50 && v.as.c.g == 10 && v.as.c.b == 25 && v.as.c.a == 50); /* alpha interpolated */
    amx_track_free(t);
    const float times5[5] = {0, 1, 2, 3, 4};
    const amx_vec3 vv[5] = {{0, 0, 1}, {1, 2, 1}, {3, -1, 1}, {2, 0, 1}, {5, 1, 1}};
    d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_VEC3, 5, times5);
    d.values.v3 = vv;
    t = make(&d);
    v = eval_at(t, 1.5f);
    CHECK_NEAR(v.as.v3.x, catmull_rom(0, 1, 3, 2, 0.5), 1e-5);
    CHECK_NEAR(v.as.v3.y, catmull_rom(0, 2, -1, 0, 0.5), 1e-5);
    CHECK_NEAR(v.as.v3.z, 1.0, 1e-6);
    amx_track_free(t);
}

/* ---- TCB, rotations ---- */

static amx_track_desc tcb_quat(uint32_t n, const float *times, const amx_angle_axis *aa)
{
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, n, times);
    d.values.aa = aa;
    return d;
}

TEST(tcb_quat_passes_through_world_axis_keys)
{
    /* Keys relative to the previous one, axes in world space: Q_k = R(k) Q_(k-1). */
    const float times[3] = {0.0f, 1.0f, 2.5f};
    const amx_angle_axis aa[3] = {{{0, 0, 1}, 0.5f}, {{2, 0, 0}, 0.7f}, {{0, 1, 0}, -0.4f}};
    amx_track_desc d = tcb_quat(3, times, aa);
    amx_track *t = make(&d);
    amx_quat q0 = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 0.5f);
    amx_quat q1 = amx_quat_mul(amx_quat_from_angle_axis(amx_vec3_make(1, 0, 0), 0.7f), q0);
    amx_quat q2 = amx_quat_mul(amx_quat_from_angle_axis(amx_vec3_make(0, 1, 0), -0.4f), q1);
    CHECK(same_rotation(eval_q(t, 0.0f), q0, 1e-6));
    CHECK(same_rotation(eval_q(t, 1.0f), q1, 1e-6));
    CHECK(same_rotation(eval_q(t, 2.5f), q2, 1e-6));
    CHECK(same_rotation(eval_q(t, 9.0f), q2, 1e-6));
    for (float time = 0.0f; time < 2.5f; time += 0.05f)
        CHECK_NEAR(amx_quat_length(eval_q(t, time)), 1.0, 1e-5);
    amx_track_free(t);

    /* 90 deg about world X, then 90 deg about world Z: x -> y, y -> z (worked by hand). */
    const amx_angle_axis aa2[2] = {{{1, 0, 0}, (float)(PI_D / 2)}, {{0, 0, 1}, (float)(PI_D / 2)}};
    d = tcb_quat(2, times, aa2);
    t = make(&d);
    amx_quat q = eval_q(t, 1.0f);
    amx_vec3 x = amx_quat_rotate(q, amx_vec3_make(1, 0, 0)), y = amx_quat_rotate(q, amx_vec3_make(0, 1, 0));
    CHECK_NEAR(x.x, 0.0, 1e-6);
    CHECK_NEAR(x.y, 1.0, 1e-6);
    CHECK_NEAR(x.z, 0.0, 1e-6);
    CHECK_NEAR(y.x, 0.0, 1e-6);
    CHECK_NEAR(y.y, 0.0, 1e-6);
    CHECK_NEAR(y.z, 1.0, 1e-6);
    amx_track_free(t);
}

TEST(tcb_quat_coaxial_catmull_rom_is_uniform)
{
    /* 60 deg steps about Z every second: all log-differences are equal, so
     * A = B = Q and the rotation is uniform (30 deg at t = 0.5, ...). */
    const float times[3] = {0, 1, 2};
    const amx_angle_axis aa[3] = {{{0, 0, 1}, 0.0f}, {{0, 0, 1}, (float)deg(60)}, {{0, 0, 1}, (float)deg(60)}};
    amx_track_desc d = tcb_quat(3, times, aa);
    amx_track *t = make(&d);
    for (float time = 0.0f; time <= 2.0f; time += 0.125f)
        CHECK_ANGLE(z_angle(eval_q(t, time)), deg(60.0 * (double)time), 1e-5);
    amx_track_free(t);
}

TEST(tcb_quat_ease)
{
    /* 0 -> 90 deg, ease_from_0 = 1: e0 = 1, K = 1, ease(s) = s^2. */
    const float times[2] = {0, 1};
    const amx_angle_axis aa[2] = {{{0, 0, 1}, 0.0f}, {{0, 0, 1}, (float)deg(90)}};
    const amx_tcb tcb[2] = {{0, 0, 0, 0, 1.0f}, {0, 0, 0, 0, 0}};
    amx_track_desc d = tcb_quat(2, times, aa);
    d.tcb = tcb;
    amx_track *t = make(&d);
    CHECK_ANGLE(z_angle(eval_q(t, 0.5f)), deg(22.5), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 0.75f)), deg(90.0 * 0.5625), 1e-5);
    amx_track_free(t);
}

/* Unwrapped rotation angle about Z from time 0 to 1 in steps; checks monotonic growth. */
static double unwrapped_turn(const amx_track *t, int steps)
{
    double total = 0.0, prev = z_angle(eval_q(t, 0.0f));
    for (int i = 1; i <= steps; i++) {
        amx_quat q = eval_q(t, (float)i / (float)steps);
        amx_vec3 x = amx_quat_rotate(q, amx_vec3_make(1, 0, 0));
        CHECK_NEAR(x.z, 0.0, 1e-5); /* stays a rotation about Z */
        double a = z_angle(q), step = a - prev;
        while (step <= -PI_D)
            step += 2.0 * PI_D;
        while (step > PI_D)
            step -= 2.0 * PI_D;
        CHECK_MSG(step >= -1e-6, "rotation goes back by %g rad at step %d", step, i);
        total += step;
        prev = a;
    }
    return total;
}

TEST(tcb_quat_multi_revolution)
{
    const float times[2] = {0, 1};
    amx_angle_axis aa[2] = {{{0, 0, 1}, 0.0f}, {{0, 0, 1}, (float)(5.0 * PI_D)}}; /* 2.5 turns */
    amx_track_desc d = tcb_quat(2, times, aa);
    amx_track *t = make(&d);
    CHECK_NEAR(unwrapped_turn(t, 2000), 5.0 * PI_D, 1e-3);
    CHECK_ANGLE(z_angle(eval_q(t, 1.0f)), PI_D, 1e-5);
    amx_track_free(t);
    float turns[4] = {(float)(2.0 * PI_D), (float)(3.0 * PI_D), (float)(1.5 * PI_D), (float)(4.6 * PI_D)};
    for (int i = 0; i < 4; i++) {
        aa[1].angle = turns[i];
        t = make(&d);
        CHECK_NEAR(unwrapped_turn(t, 2000), (double)turns[i], 1e-3);
        amx_track_free(t);
    }
    /* A negative angle turns the other way: axis and angle are negated. */
    aa[1].angle = (float)(-3.0 * PI_D);
    aa[1].axis = amx_vec3_make(0, 0, -1);
    t = make(&d);
    CHECK_NEAR(unwrapped_turn(t, 2000), 3.0 * PI_D, 1e-3);
    amx_track_free(t);
}

TEST(tcb_quat_loop_gap)
{
    /* 0 and 90 deg about Z at 0 and 1, range [0, 2]. Cyclic neighbours:
     * A_0 = B_0 = -45, A_1 = B_1 = 135 deg; squad(0, -45, 135, 90) at s = 0.25
     * is 14.0625 deg, the gap squad(90, 135, -45, 0) 75.9375 deg. */
    const float times[2] = {0, 1};
    const amx_angle_axis aa[2] = {{{0, 0, 1}, 0.0f}, {{0, 0, 1}, (float)deg(90)}};
    amx_track_desc d = tcb_quat(2, times, aa);
    d.loop = true;
    d.range_unlocked = true;
    d.range_begin = 0.0f;
    d.range_end = 2.0f;
    amx_track *t = make(&d);
    CHECK_ANGLE(z_angle(eval_q(t, 0.25f)), deg(coaxial_squad(0, -45, 135, 90, 0.25)), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 1.25f)), deg(coaxial_squad(90, 135, -45, 0, 0.25)), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 1.5f)), deg(45.0), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 0.5f)), deg(45.0), 1e-5);
    CHECK_ANGLE(z_angle(eval_q(t, 2.0f)), 0.0, 1e-6);
    amx_track_free(t);
}

TEST(cursor_with_curved_loops)
{
    uint64_t rng = amx_test_seed() ^ 77u;
    enum { N = 60 };
    float times[N], in[N * 4], out[N * 4];
    amx_angle_axis aa[N];
    amx_quat q[N];
    float t0 = 0.0f;
    for (int k = 0; k < N; k++) {
        times[k] = t0;
        t0 += amx_test_rand_float(&rng, 0.01f, 0.3f);
        aa[k].axis = amx_vec3_make(amx_test_rand_float(&rng, -1, 1), amx_test_rand_float(&rng, -1, 1), 1.0f);
        aa[k].angle = amx_test_rand_float(&rng, -7.0f, 7.0f);
        q[k] = amx_quat_make(amx_test_rand_float(&rng, -1, 1), amx_test_rand_float(&rng, -1, 1),
                             amx_test_rand_float(&rng, -1, 1), 1.0f);
        for (int c = 0; c < 4; c++) {
            in[k * 4 + c] = amx_test_rand_float(&rng, -2, 2);
            out[k * 4 + c] = amx_test_rand_float(&rng, -2, 2);
        }
    }
    amx_track_desc descs[3];
    descs[0] = tcb_quat(N, times, aa);
    descs[1] = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, N, times);
    descs[1].values.q = q;
    descs[2] = descs[1];
    descs[2].in_tangents = in;
    descs[2].out_tangents = out;
    for (int i = 0; i < 3; i++) {
        descs[i].loop = true;
        descs[i].range_unlocked = i != 1;
        descs[i].range_begin = -0.5f;
        descs[i].range_end = t0 + 1.0f;
        amx_track *t = make(&descs[i]);
        amx_track_cursor cur = {0};
        for (float time = -3.0f; time < 2.0f * t0; time += amx_test_rand_float(&rng, 0.0f, 0.07f)) {
            amx_value a, b;
            CHECK_RESULT(amx_track_eval(t, time, &cur, &a), AMX_OK);
            CHECK_RESULT(amx_track_eval(t, time, NULL, &b), AMX_OK);
            CHECK(amx_value_equal(&a, &b));
            CHECK_NEAR(amx_quat_length(a.as.q), 1.0, 1e-5);
        }
        amx_track_free(t);
    }
}

/* Random keys of every interpolating kind and type: every evaluation gives a
 * finite value of the track's type (unit for quaternions). */
static void fill_random_desc(uint64_t *rng, amx_track_desc *d, float *times, float *vals, amx_tcb *tcb,
                             float *tan_in, float *tan_out, bool *step)
{
    float t = amx_test_rand_float(rng, -10.0f, 10.0f);
    for (uint32_t k = 0; k < d->key_count; k++) {
        times[k] = t;
        t += amx_test_rand_float(rng, 0.001f, 2.0f);
        tcb[k].tension = amx_test_rand_float(rng, -1, 1);
        tcb[k].continuity = amx_test_rand_float(rng, -1, 1);
        tcb[k].bias = amx_test_rand_float(rng, -1, 1);
        tcb[k].ease_to = amx_test_rand_float(rng, 0, 1);
        tcb[k].ease_from = amx_test_rand_float(rng, 0, 1);
        step[k] = (amx_test_rand_u32(rng) & 3) == 0;
    }
    for (uint32_t i = 0; i < d->key_count * 4; i++) {
        vals[i] = amx_test_rand_float(rng, -1000.0f, 1000.0f);
        tan_in[i] = amx_test_rand_float(rng, -50.0f, 50.0f);
        tan_out[i] = amx_test_rand_float(rng, -50.0f, 50.0f);
    }
    d->times = times;
    d->tcb = tcb;
    d->step = step;
    d->in_tangents = tan_in;
    d->out_tangents = tan_out;
    d->loop = amx_test_rand_u32(rng) & 1;
    d->range_unlocked = amx_test_rand_u32(rng) & 1;
    d->range_begin = times[0] - amx_test_rand_float(rng, 0.0f, 3.0f);
    d->range_end = t + amx_test_rand_float(rng, 0.0f, 3.0f);
}

static void check_finite_value(const amx_value *v, amx_type type)
{
    CHECK_EQ_INT(v->type, type);
    if (type == AMX_TYPE_FLOAT)
        CHECK(isfinite(v->as.f));
    if (type == AMX_TYPE_VEC3)
        CHECK(isfinite(v->as.v3.x) && isfinite(v->as.v3.y) && isfinite(v->as.v3.z));
    if (type == AMX_TYPE_QUAT)
        CHECK_NEAR(amx_quat_length(v->as.q), 1.0, 1e-5);
}

TEST(random_tracks_give_finite_values)
{
    uint64_t rng = amx_test_seed() ^ 0xC0FFEEu;
    const amx_track_kind kinds[4] = {AMX_TRACK_KIND_CONSTANT, AMX_TRACK_KIND_LINEAR, AMX_TRACK_KIND_BEZIER,
                                     AMX_TRACK_KIND_TCB};
    const amx_type types[5] = {AMX_TYPE_FLOAT, AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_INT, AMX_TYPE_RGBA};
    enum { MAXK = 9 };
    float times[MAXK], vals[MAXK * 4], tin[MAXK * 4], tout[MAXK * 4];
    amx_tcb tcb[MAXK];
    bool step[MAXK];
    int32_t ints[MAXK];
    amx_rgba cols[MAXK];
    amx_angle_axis aa[MAXK];
    amx_quat q[MAXK];
    for (int round = 0; round < 300; round++) {
        amx_track_desc d = keyed(kinds[round % 4], types[(round / 4) % 5], 1 + amx_test_rand_u32(&rng) % MAXK, NULL);
        fill_random_desc(&rng, &d, times, vals, tcb, tin, tout, step);
        for (uint32_t k = 0; k < d.key_count; k++) {
            ints[k] = (int32_t)vals[k * 4];
            cols[k].r = (uint8_t)amx_test_rand_u32(&rng), cols[k].g = (uint8_t)amx_test_rand_u32(&rng);
            cols[k].b = (uint8_t)amx_test_rand_u32(&rng), cols[k].a = (uint8_t)amx_test_rand_u32(&rng);
            aa[k].axis = amx_vec3_make(vals[k * 4], vals[k * 4 + 1], vals[k * 4 + 2]);
            aa[k].angle = vals[k * 4 + 3] * 0.05f;
            q[k] = amx_quat_make(vals[k * 4], vals[k * 4 + 1], vals[k * 4 + 2], vals[k * 4 + 3]);
        }
        d.values.f = vals; /* float and vec3 read the same array */
        if (d.type == AMX_TYPE_INT)
            d.values.i = ints;
        if (d.type == AMX_TYPE_RGBA)
            d.values.c = cols;
        if (d.type == AMX_TYPE_QUAT)
            d.values.q = q;
        if (d.type == AMX_TYPE_QUAT && d.kind == AMX_TRACK_KIND_TCB)
            d.values.aa = aa;
        if (d.type == AMX_TYPE_QUAT && d.kind == AMX_TRACK_KIND_BEZIER && (round & 8))
            d.in_tangents = d.out_tangents = NULL; /* smooth */
        if (d.type == AMX_TYPE_VEC3)
            d.values.v3 = (const amx_vec3 *)(const void *)vals;
        amx_track *t = make(&d);
        if (!t)
            continue;
        amx_track_cursor cur = {0};
        for (int i = 0; i < 200; i++) {
            float time = i < 4 ? (float[4]){1e30f, -1e30f, 3e38f, -3e38f}[i] : amx_test_rand_float(&rng, -40, 40);
            amx_value v;
            CHECK_RESULT(amx_track_eval(t, time, (i & 1) ? &cur : NULL, &v), AMX_OK);
            check_finite_value(&v, d.type);
        }
        amx_track_free(t);
    }
}

/* ---- validation of curved kinds ---- */

TEST(validate_bezier)
{
    const float times[2] = {0.0f, 10.0f}, v[2] = {0.0f, 1.0f};
    float in[2] = {0.0f, 0.0f}, out[2] = {0.0f, 0.0f};
    amx_track_desc d = keyed(AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT, 2, times);
    d.values.f = v;
    d.out_tangents = out;
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, "in tangents"); /* tangents required */
    d.in_tangents = in;
    in[1] = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 1");
    in[1] = 0.0f;
    out[0] = 3e38f; /* P1 = 0 + 3e38 * 10/3 overflows */
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "keys 0 and 1");
    out[0] = 0.0f;
    const amx_quat q[2] = {{0, 0, 0, 1}, {0, 0, 1, 0}};
    d.type = AMX_TYPE_QUAT;
    d.values.q = q;
    d.in_tangents = NULL;
    d.out_tangents = NULL;
    amx_track *t = make(&d); /* quaternions without tangents: smooth */
    amx_track_free(t);
    float qin[8] = {0};
    d.in_tangents = qin; /* only one of the two */
    expect_fail(&d, AMX_ERR_INVALID_ARGUMENT, NULL);
}

TEST(validate_tcb)
{
    const float times[3] = {0, 1, 2}, v[3] = {0, 1, 2};
    amx_tcb tcb[3] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
    amx_track_desc d = keyed(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT, 3, times);
    d.values.f = v;
    d.tcb = tcb;
    tcb[1].bias = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 1");
    tcb[1].bias = 0.0f;
    tcb[2].ease_to = 1.5f;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 2");
    tcb[2].ease_to = 0.0f;
    tcb[0].ease_from = -0.1f;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 0");
    tcb[0].ease_from = 0.0f;
    const float huge[3] = {-3e38f, 3e38f, -3e38f}; /* V_1 - V_0 overflows */
    d.values.f = huge;
    expect_fail(&d, AMX_ERR_VALUE_RANGE, NULL);
    /* rotations */
    amx_angle_axis aa[3] = {{{0, 0, 1}, 0.0f}, {{0, 0, 0}, 1.0f}, {{1, 0, 0}, 1.0f}};
    d = tcb_quat(3, times, aa);
    expect_fail(&d, AMX_ERR_VALUE_RANGE, "key 1");
    aa[1].angle = 0.0f; /* zero axis, zero angle: the identity step */
    amx_track *t = make(&d);
    amx_track_free(t);
    aa[2].angle = INFINITY;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 2");
    aa[2].angle = 1.0f;
    aa[2].axis.y = NAN;
    expect_fail(&d, AMX_ERR_NON_FINITE, "key 2");
}

TEST_MAIN(TEST_ENTRY(bezier_chord_tangents_are_linear), TEST_ENTRY(bezier_hand_computed),
          TEST_ENTRY(bezier_equals_gltf_hermite), TEST_ENTRY(bezier_step_holds_the_key),
          TEST_ENTRY(bezier_int_and_rgba_round_and_clamp), TEST_ENTRY(bezier_loop_gap),
          TEST_ENTRY(bezier_quat_with_tangents_is_normalised_hermite), TEST_ENTRY(smooth_bezier_quat_hand_computed),
          TEST_ENTRY(smooth_bezier_quat_passes_through_keys_and_is_unit), TEST_ENTRY(smooth_bezier_quat_loop_gap),
          TEST_ENTRY(tcb_zero_params_equal_catmull_rom), TEST_ENTRY(tcb_tension_one_gives_zero_tangents),
          TEST_ENTRY(tcb_ease_hand_computed), TEST_ENTRY(tcb_continuity_bias_hand_computed),
          TEST_ENTRY(tcb_locked_loop_wraps_neighbours), TEST_ENTRY(tcb_loop_gap_interpolates),
          TEST_ENTRY(tcb_loop_gap_uses_ease), TEST_ENTRY(tcb_int_rgba_vec3),
          TEST_ENTRY(tcb_quat_passes_through_world_axis_keys), TEST_ENTRY(tcb_quat_coaxial_catmull_rom_is_uniform),
          TEST_ENTRY(tcb_quat_ease), TEST_ENTRY(tcb_quat_multi_revolution), TEST_ENTRY(tcb_quat_loop_gap),
          TEST_ENTRY(cursor_with_curved_loops), TEST_ENTRY(random_tracks_give_finite_values), TEST_ENTRY(validate_bezier), TEST_ENTRY(validate_tcb))
