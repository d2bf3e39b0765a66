/* Tests of the math module. Expected values come from worked examples (hand
 * computed sin/cos, elementary matrices written out here) and from reference
 * formulas evaluated in double in this file, never from the code under test. */
#include <math.h>
#include <string.h>

#include "animix/math.h"
#include "harness.h"

#define PI_D 3.14159265358979323846
#define HALF_PI_F (0.5f * AMX_PI)
#define UNIT_EPS 1e-6

/* ---- double-precision reference helpers (independent of src/math) ---- */

typedef struct ref_quat {
    double x, y, z, w;
} ref_quat;

static ref_quat ref_of(amx_quat q)
{
    ref_quat r = {(double)q.x, (double)q.y, (double)q.z, (double)q.w};
    return r;
}

static double ref_dot(ref_quat a, ref_quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

static double ref_len(ref_quat a) { return sqrt(ref_dot(a, a)); }

static ref_quat ref_unit(ref_quat a)
{
    double l = ref_len(a);
    ref_quat r = {a.x / l, a.y / l, a.z / l, a.w / l};
    return r;
}

static ref_quat ref_mul(ref_quat a, ref_quat b)
{
    ref_quat r = {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                  a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return r;
}

/* q (v, 0) conj(q) / |q|^2 */
static amx_vec3 ref_rotate(amx_quat q, amx_vec3 v)
{
    ref_quat u = ref_unit(ref_of(q));
    ref_quat p = {(double)v.x, (double)v.y, (double)v.z, 0.0};
    ref_quat c = {-u.x, -u.y, -u.z, u.w};
    ref_quat r = ref_mul(ref_mul(u, p), c);
    return amx_vec3_make((float)r.x, (float)r.y, (float)r.z);
}

/* Angle in 4D between the directions of a and b: 2 atan2(|a - b|, |a + b|) on units. */
static double ref_angle(amx_quat a, amx_quat b)
{
    ref_quat ua = ref_unit(ref_of(a)), ub = ref_unit(ref_of(b));
    ref_quat d = {ua.x - ub.x, ua.y - ub.y, ua.z - ub.z, ua.w - ub.w};
    ref_quat s = {ua.x + ub.x, ua.y + ub.y, ua.z + ub.z, ua.w + ub.w};
    return 2.0 * atan2(ref_len(d), ref_len(s));
}

static bool is_finite_quat(amx_quat q) { return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w); }

static bool is_unit(amx_quat q) { return is_finite_quat(q) && fabs(ref_len(ref_of(q)) - 1.0) <= UNIT_EPS; }

/* max |a_i - b_i| */
static double quat_diff(amx_quat a, amx_quat b)
{
    double d = fabs((double)a.x - (double)b.x);
    d = fmax(d, fabs((double)a.y - (double)b.y));
    d = fmax(d, fabs((double)a.z - (double)b.z));
    return fmax(d, fabs((double)a.w - (double)b.w));
}

static amx_quat negated(amx_quat q) { return amx_quat_make(-q.x, -q.y, -q.z, -q.w); }

/* Same rotation: q = +-r. */
static double rotation_diff(amx_quat a, amx_quat b) { return fmin(quat_diff(a, b), quat_diff(a, negated(b))); }

static double vec_diff(amx_vec3 a, amx_vec3 b)
{
    return fmax(fabs((double)a.x - (double)b.x), fmax(fabs((double)a.y - (double)b.y), fabs((double)a.z - (double)b.z)));
}

static amx_quat ref_to_quat(ref_quat r) { return amx_quat_make((float)r.x, (float)r.y, (float)r.z, (float)r.w); }

static amx_quat rand_quat(uint64_t *s)
{
    for (;;) {
        ref_quat r;
        r.x = (double)amx_test_rand_float(s, -1.0f, 1.0f);
        r.y = (double)amx_test_rand_float(s, -1.0f, 1.0f);
        r.z = (double)amx_test_rand_float(s, -1.0f, 1.0f);
        r.w = (double)amx_test_rand_float(s, -1.0f, 1.0f);
        double l = ref_len(r);
        if (l > 0.1 && l <= 1.0)
            return ref_to_quat(ref_unit(r));
    }
}

static amx_vec3 rand_vec(uint64_t *s, float lo, float hi)
{
    /* one call per statement: argument evaluation order is unspecified */
    float x = amx_test_rand_float(s, lo, hi);
    float y = amx_test_rand_float(s, lo, hi);
    float z = amx_test_rand_float(s, lo, hi);
    return amx_vec3_make(x, y, z);
}

static amx_vec3 rand_axis(uint64_t *s)
{
    for (;;) {
        amx_vec3 v = rand_vec(s, -1.0f, 1.0f);
        double l = sqrt((double)v.x * (double)v.x + (double)v.y * (double)v.y + (double)v.z * (double)v.z);
        if (l > 0.1 && l <= 1.0)
            return amx_vec3_make((float)((double)v.x / l), (float)((double)v.y / l), (float)((double)v.z / l));
    }
}

/* (axis/|axis| sin(angle/2), cos(angle/2)) computed here. */
static amx_quat hand_angle_axis(amx_vec3 axis, double angle)
{
    double x = (double)axis.x, y = (double)axis.y, z = (double)axis.z;
    double k = sin(0.5 * angle) / sqrt(x * x + y * y + z * z);
    return amx_quat_make((float)(x * k), (float)(y * k), (float)(z * k), (float)cos(0.5 * angle));
}

static amx_quat scaled(amx_quat q, float k) { return amx_quat_make(q.x * k, q.y * k, q.z * k, q.w * k); }

/* ---- vec3 ---- */

TEST(vec3_basics)
{
    amx_vec3 a = amx_vec3_make(1.0f, 2.0f, 3.0f), b = amx_vec3_make(-4.0f, 0.5f, 2.0f);
    CHECK(vec_diff(amx_vec3_add(a, b), amx_vec3_make(-3.0f, 2.5f, 5.0f)) == 0.0);
    CHECK(vec_diff(amx_vec3_sub(a, b), amx_vec3_make(5.0f, 1.5f, 1.0f)) == 0.0);
    CHECK(vec_diff(amx_vec3_scale(a, -2.0f), amx_vec3_make(-2.0f, -4.0f, -6.0f)) == 0.0);
    CHECK(vec_diff(amx_vec3_mul(a, b), amx_vec3_make(-4.0f, 1.0f, 6.0f)) == 0.0);
    CHECK_NEAR(amx_vec3_dot(a, b), -4.0 + 1.0 + 6.0, 0.0);
    /* (2*2 - 3*0.5, 3*-4 - 1*2, 1*0.5 - 2*-4) */
    CHECK(vec_diff(amx_vec3_cross(a, b), amx_vec3_make(2.5f, -14.0f, 8.5f)) == 0.0);
    CHECK(vec_diff(amx_vec3_cross(amx_vec3_make(1, 0, 0), amx_vec3_make(0, 1, 0)), amx_vec3_make(0, 0, 1)) == 0.0);
    CHECK_NEAR(amx_vec3_length(amx_vec3_make(3.0f, 0.0f, -4.0f)), 5.0, 0.0);
    CHECK_NEAR(amx_vec3_length(amx_vec3_make(3e30f, 4e30f, 0.0f)), 5e30, 1e24);
    CHECK_NEAR(amx_vec3_length(amx_vec3_make(3e-30f, 4e-30f, 0.0f)), 5e-30, 1e-36);
    CHECK(vec_diff(amx_vec3_normalize(amx_vec3_make(0.0f, 3.0f, -4.0f)), amx_vec3_make(0.0f, 0.6f, -0.8f)) < 1e-7);
    CHECK(vec_diff(amx_vec3_normalize(amx_vec3_make(0.0f, 0.0f, 0.0f)), amx_vec3_make(0.0f, 0.0f, 0.0f)) == 0.0);
    CHECK(vec_diff(amx_vec3_normalize(amx_vec3_make(0.0f, 3e-30f, 4e-30f)), amx_vec3_make(0.0f, 0.6f, 0.8f)) < 1e-7);
    CHECK(vec_diff(amx_vec3_normalize(amx_vec3_make(3e30f, 0.0f, 4e30f)), amx_vec3_make(0.6f, 0.0f, 0.8f)) < 1e-7);
    CHECK(vec_diff(amx_vec3_lerp(a, b, 0.25f), amx_vec3_make(-0.25f, 1.625f, 2.75f)) < 1e-7);
    CHECK(vec_diff(amx_vec3_lerp(a, b, 0.0f), a) == 0.0);
    CHECK(vec_diff(amx_vec3_lerp(a, b, 2.0f), amx_vec3_make(-9.0f, -1.0f, 1.0f)) < 1e-6);
}

/* ---- quaternion algebra ---- */

TEST(quat_hamilton_product)
{
    amx_quat i = amx_quat_make(1, 0, 0, 0), j = amx_quat_make(0, 1, 0, 0), k = amx_quat_make(0, 0, 1, 0);
    CHECK(quat_diff(amx_quat_mul(i, j), k) == 0.0);
    CHECK(quat_diff(amx_quat_mul(j, k), i) == 0.0);
    CHECK(quat_diff(amx_quat_mul(k, i), j) == 0.0);
    CHECK(quat_diff(amx_quat_mul(j, i), negated(k)) == 0.0);
    CHECK(quat_diff(amx_quat_mul(i, i), amx_quat_make(0, 0, 0, -1)) == 0.0);
    CHECK(quat_diff(amx_quat_mul(amx_quat_identity(), j), j) == 0.0);
    /* (1,2,3,4) * (5,6,7,8): w = 32 - 5 - 12 - 21, v = 4*(5,6,7) + 8*(1,2,3) + (1,2,3)x(5,6,7) */
    amx_quat p = amx_quat_mul(amx_quat_make(1, 2, 3, 4), amx_quat_make(5, 6, 7, 8));
    CHECK(quat_diff(p, amx_quat_make(20 + 8 - 4, 24 + 16 + 8, 28 + 24 - 4, -6)) == 0.0);

    uint64_t s = amx_test_seed();
    for (int n = 0; n < 2000; n++) {
        amx_quat a = rand_quat(&s), b = rand_quat(&s);
        amx_vec3 v = rand_vec(&s, -10.0f, 10.0f);
        /* a * b applies b first */
        amx_vec3 two_steps = ref_rotate(a, ref_rotate(b, v));
        CHECK(vec_diff(amx_quat_rotate(amx_quat_mul(a, b), v), two_steps) < 1e-5);
        CHECK(quat_diff(amx_quat_mul(a, b), ref_to_quat(ref_mul(ref_of(a), ref_of(b)))) < 1e-6);
    }
}

TEST(quat_conjugate_inverse_dot)
{
    amx_quat q = amx_quat_make(1.0f, -2.0f, 3.0f, 4.0f);
    CHECK(quat_diff(amx_quat_conjugate(q), amx_quat_make(-1.0f, 2.0f, -3.0f, 4.0f)) == 0.0);
    CHECK(quat_diff(amx_quat_inverse(q), amx_quat_make(-1.0f / 30, 2.0f / 30, -3.0f / 30, 4.0f / 30)) < 1e-7);
    CHECK_NEAR(amx_quat_dot(q, amx_quat_make(2, 1, 1, 0.5f)), 2 - 2 + 3 + 2, 0.0);
    CHECK_NEAR(amx_quat_length(q), sqrt(30.0), 1e-6);
    CHECK(quat_diff(amx_quat_inverse(amx_quat_make(0, 0, 0, 0)), amx_quat_identity()) == 0.0);
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 2000; n++) {
        amx_quat a = rand_quat(&s);
        a = scaled(a, amx_test_rand_float(&s, 0.01f, 100.0f));
        CHECK(quat_diff(amx_quat_mul(amx_quat_inverse(a), a), amx_quat_identity()) < 1e-6);
        CHECK(quat_diff(amx_quat_mul(a, amx_quat_inverse(a)), amx_quat_identity()) < 1e-6);
    }
    /* huge and tiny quaternions: |q|^2 in float would overflow / underflow */
    CHECK(quat_diff(amx_quat_mul(amx_quat_inverse(amx_quat_make(0, 0, 3e25f, 4e25f)), amx_quat_make(0, 0, 3e25f, 4e25f)),
                    amx_quat_identity()) < 1e-6);
    CHECK(quat_diff(amx_quat_inverse(amx_quat_make(0, 0, 0, 1e-30f)), amx_quat_make(0, 0, 0, 1e30f)) < 1e24);
}

TEST(quat_normalize_align)
{
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(0, 0, 0, 0)), amx_quat_identity()) == 0.0);
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(0, 3, 0, -4)), amx_quat_make(0, 0.6f, 0, -0.8f)) < 1e-7);
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(3e30f, 0, 4e30f, 0)), amx_quat_make(0.6f, 0, 0.8f, 0)) < 1e-7);
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(0, 3e-30f, 0, 4e-30f)), amx_quat_make(0, 0.6f, 0, 0.8f)) < 1e-7);
    CHECK(is_unit(amx_quat_normalize(amx_quat_make(1e-45f, 0, 0, 0))));
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(INFINITY, 0, 0, 1)), amx_quat_identity()) == 0.0);
    CHECK(quat_diff(amx_quat_normalize(amx_quat_make(NAN, 0, 0, 1)), amx_quat_identity()) == 0.0);
    amx_quat q = amx_quat_make(0.5f, 0.5f, -0.5f, -0.5f), ref = amx_quat_identity();
    CHECK(quat_diff(amx_quat_align(q, ref), negated(q)) == 0.0);
    CHECK(quat_diff(amx_quat_align(negated(q), ref), negated(q)) == 0.0);
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 2000; n++) {
        amx_quat a = rand_quat(&s);
        a = scaled(a, amx_test_rand_float(&s, 1e-3f, 1e3f));
        CHECK(is_unit(amx_quat_normalize(a)));
        amx_quat r = rand_quat(&s), al = amx_quat_align(a, r);
        /* +-a, in r's hemisphere */
        CHECK(quat_diff(al, a) == 0.0 || quat_diff(al, negated(a)) == 0.0);
        CHECK(ref_dot(ref_of(al), ref_of(r)) >= 0.0);
    }
}

/* ---- angle-axis and rotation of vectors ---- */

TEST(quat_rotate_worked_examples)
{
    amx_vec3 x = amx_vec3_make(1, 0, 0), y = amx_vec3_make(0, 1, 0), z = amx_vec3_make(0, 0, 1);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_angle_axis(z, HALF_PI_F), x), y) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_angle_axis(x, HALF_PI_F), y), z) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_angle_axis(y, HALF_PI_F), z), x) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_angle_axis(z, -HALF_PI_F), x), amx_vec3_scale(y, -1.0f)) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_angle_axis(z, AMX_PI), amx_vec3_make(1, 2, 3)),
                   amx_vec3_make(-1, -2, 3)) < 1e-6);
    /* 120 degrees about (1,1,1) cycles the axes x -> y -> z */
    amx_quat cyc = amx_quat_from_angle_axis(amx_vec3_make(1, 1, 1), 2.0f * AMX_PI / 3.0f);
    CHECK(vec_diff(amx_quat_rotate(cyc, x), y) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(cyc, y), z) < 1e-6);
    /* rotate normalises q */
    CHECK(vec_diff(amx_quat_rotate(scaled(amx_quat_from_angle_axis(z, HALF_PI_F), 7.0f), x), y) < 1e-6);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_make(0, 0, 0, 0), x), x) == 0.0);
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 3000; n++) {
        amx_quat q = rand_quat(&s);
        q = scaled(q, amx_test_rand_float(&s, 0.01f, 10.0f));
        amx_vec3 v = rand_vec(&s, -10.0f, 10.0f);
        CHECK(vec_diff(amx_quat_rotate(q, v), ref_rotate(q, v)) < 1e-5);
    }
}

TEST(quat_from_angle_axis_hand_computed)
{
    /* axis (0, 0, 2) normalised, 90 degrees: (0, 0, sin 45, cos 45) */
    double h = sqrt(0.5);
    CHECK(quat_diff(amx_quat_from_angle_axis(amx_vec3_make(0, 0, 2), HALF_PI_F), amx_quat_make(0, 0, (float)h, (float)h)) < 1e-7);
    /* axis (3, 0, 4)/5, 60 degrees: sin 30 = 0.5, cos 30 = sqrt(3)/2 */
    CHECK(quat_diff(amx_quat_from_angle_axis(amx_vec3_make(3, 0, 4), AMX_PI / 3.0f),
                    amx_quat_make(0.3f, 0.0f, 0.4f, (float)(sqrt(3.0) / 2))) < 1e-7);
    CHECK(quat_diff(amx_quat_from_angle_axis(amx_vec3_make(0, 0, 0), 1.0f), amx_quat_identity()) == 0.0);
    CHECK(quat_diff(amx_quat_from_angle_axis(amx_vec3_make(1e-30f, 0, 0), 1.0f), hand_angle_axis(amx_vec3_make(1, 0, 0), 1.0)) < 1e-7);
    CHECK(quat_diff(amx_quat_from_angle_axis(amx_vec3_make(0, 1, 0), 0.0f), amx_quat_identity()) == 0.0);
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 3000; n++) {
        amx_vec3 axis = rand_axis(&s);
        float angle = amx_test_rand_float(&s, -4.0f * AMX_PI, 4.0f * AMX_PI);
        amx_quat q = amx_quat_from_angle_axis(amx_vec3_scale(axis, amx_test_rand_float(&s, 0.01f, 100.0f)), angle);
        CHECK(is_unit(q));
        CHECK(quat_diff(q, hand_angle_axis(axis, (double)angle)) < 2e-6);
    }
}

TEST(angle_axis_beyond_full_turn)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 2000; n++) {
        amx_vec3 axis = rand_axis(&s);
        float x = amx_test_rand_float(&s, -AMX_PI, AMX_PI);
        amx_quat q = amx_quat_from_angle_axis(axis, x);
        /* 2 pi + x: same rotation, opposite quaternion; 4 pi + x: the same quaternion */
        amx_quat q2 = amx_quat_from_angle_axis(axis, 2.0f * AMX_PI + x);
        amx_quat q4 = amx_quat_from_angle_axis(axis, 4.0f * AMX_PI + x);
        CHECK(quat_diff(q2, negated(q)) < 2e-6);
        CHECK(quat_diff(q4, q) < 4e-6);
        amx_vec3 v = rand_vec(&s, -1.0f, 1.0f);
        CHECK(vec_diff(amx_quat_rotate(q2, v), amx_quat_rotate(q, v)) < 1e-5);
        /* to_angle_axis folds into [0, pi] */
        amx_vec3 out_axis;
        float out_angle;
        amx_quat_to_angle_axis(q2, &out_axis, &out_angle);
        CHECK_NEAR(out_angle, fabs((double)x), 1e-5);
    }
    amx_quat big = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 1000.0f * AMX_PI + 0.5f);
    CHECK(is_unit(big));
    CHECK(is_unit(amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 3e38f)));
}

TEST(to_angle_axis_round_trip)
{
    amx_vec3 axis;
    float angle;
    amx_quat_to_angle_axis(amx_quat_identity(), &axis, &angle);
    CHECK(vec_diff(axis, amx_vec3_make(1, 0, 0)) == 0.0);
    CHECK(angle == 0.0f);
    amx_quat_to_angle_axis(amx_quat_make(0, 0, 0, 0), &axis, &angle);
    CHECK(vec_diff(axis, amx_vec3_make(1, 0, 0)) == 0.0 && angle == 0.0f);
    amx_quat_to_angle_axis(amx_quat_make(0, 0, 0, -3), &axis, &angle);
    CHECK(vec_diff(axis, amx_vec3_make(1, 0, 0)) == 0.0 && angle == 0.0f);
    /* 90 degrees about -y, scaled */
    amx_quat_to_angle_axis(amx_quat_make(0, -2, 0, 2), &axis, &angle);
    CHECK(vec_diff(axis, amx_vec3_make(0, -1, 0)) < 1e-7);
    CHECK_NEAR(angle, PI_D / 2, 1e-6);
    amx_quat_to_angle_axis(amx_quat_make(0, 0, 1, 0), &axis, &angle);
    CHECK(vec_diff(axis, amx_vec3_make(0, 0, 1)) < 1e-7);
    CHECK_NEAR(angle, PI_D, 1e-6);

    static const double special[] = {1e-6, 1e-4, 1e-2, 1.0, 3.0, PI_D - 1e-4, PI_D - 1e-6};
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 3000; n++) {
        amx_vec3 a = rand_axis(&s);
        double ang = n < 7 * 100 ? special[n % 7] : (double)amx_test_rand_float(&s, 0.0f, AMX_PI);
        amx_quat q = hand_angle_axis(a, ang);
        amx_quat_to_angle_axis(n % 2 ? negated(q) : q, &axis, &angle);
        CHECK_NEAR(angle, ang, 3e-7 + 1e-6 * ang);
        /* the axis is ill-defined only at angle 0 and (up to sign) at pi */
        if (ang < PI_D - 1e-3)
            CHECK(vec_diff(axis, a) < 2e-6 / ang + 1e-6);
        CHECK(rotation_diff(amx_quat_from_angle_axis(axis, angle), q) < 2e-6);
        /* angle in (pi, 2 pi) folds to 2 pi - angle about -axis */
        amx_quat_to_angle_axis(hand_angle_axis(a, 2.0 * PI_D - ang), &axis, &angle);
        CHECK_NEAR(angle, ang, 1e-6 + 1e-6 * ang);
        if (ang > 1e-3 && ang < PI_D - 1e-3)
            CHECK(vec_diff(axis, amx_vec3_scale(a, -1.0f)) < 1e-5);
    }
    amx_quat_to_angle_axis(hand_angle_axis(amx_vec3_make(0, 1, 0), 0.5), NULL, &angle);
    CHECK_NEAR(angle, 0.5, 1e-6);
    amx_quat_to_angle_axis(hand_angle_axis(amx_vec3_make(0, 1, 0), 0.5), &axis, NULL);
    CHECK(vec_diff(axis, amx_vec3_make(0, 1, 0)) < 1e-6);
}

/* ---- slerp ---- */

/* sin((1 - t) theta) / sin(theta) a + sin(t theta) / sin(theta) b: the textbook
 * formula, accurate when theta is well away from 0 and pi. */
static amx_quat ref_slerp(amx_quat a, amx_quat b, double t)
{
    ref_quat ua = ref_unit(ref_of(a)), ub = ref_unit(ref_of(b));
    double theta = acos(fmax(-1.0, fmin(1.0, ref_dot(ua, ub))));
    double ka = sin((1.0 - t) * theta) / sin(theta), kb = sin(t * theta) / sin(theta);
    ref_quat r = {ka * ua.x + kb * ub.x, ka * ua.y + kb * ub.y, ka * ua.z + kb * ub.z, ka * ua.w + kb * ub.w};
    return ref_to_quat(r);
}

/* |component of r outside span(a, b)|, all normalised (0 on the great circle). */
static double off_plane(amx_quat a, amx_quat b, amx_quat r)
{
    ref_quat ua = ref_unit(ref_of(a)), ub = ref_unit(ref_of(b)), ur = ref_unit(ref_of(r));
    double d = ref_dot(ua, ub);
    ref_quat e = {ub.x - d * ua.x, ub.y - d * ua.y, ub.z - d * ua.z, ub.w - d * ua.w};
    double el = ref_len(e);
    if (el < 1e-3)
        return 0.0; /* plane ill-defined */
    e.x /= el, e.y /= el, e.z /= el, e.w /= el;
    double ca = ref_dot(ur, ua), ce = ref_dot(ur, e);
    return sqrt(fmax(0.0, 1.0 - ca * ca - ce * ce));
}

TEST(slerp_worked_examples)
{
    /* a = identity, b = (0, 0, sin h, cos h) with h = 2 (dot < 0): the shortest
     * arc goes to -b = (0, 0, sin(h - pi), cos(h - pi)), so slerp(t) has half
     * angle t (h - pi); slerp_direct keeps half angle t h. */
    const double h = 2.0;
    amx_quat a = amx_quat_identity(), b = amx_quat_make(0, 0, (float)sin(h), (float)cos(h));
    static const float ts[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    for (int n = 0; n < 5; n++) {
        double t = (double)ts[n];
        CHECK(quat_diff(amx_quat_slerp(a, b, ts[n]), amx_quat_make(0, 0, (float)sin(t * (h - PI_D)), (float)cos(t * (h - PI_D)))) < 1e-6);
        CHECK(quat_diff(amx_quat_slerp_direct(a, b, ts[n]), amx_quat_make(0, 0, (float)sin(t * h), (float)cos(t * h))) < 1e-6);
    }
    /* halfway between 0 and 90 degrees about x is 45 degrees */
    amx_quat q90 = hand_angle_axis(amx_vec3_make(1, 0, 0), PI_D / 2);
    CHECK(quat_diff(amx_quat_slerp(a, q90, 0.5f), hand_angle_axis(amx_vec3_make(1, 0, 0), PI_D / 4)) < 1e-6);
    CHECK(quat_diff(amx_quat_slerp(negated(a), q90, 0.5f), negated(hand_angle_axis(amx_vec3_make(1, 0, 0), PI_D / 4))) < 1e-6);
}

TEST(slerp_random_properties)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 5000; n++) {
        amx_quat a = rand_quat(&s), b = rand_quat(&s);
        float t = amx_test_rand_float(&s, 0.0f, 1.0f);
        amx_quat r = amx_quat_slerp(a, b, t);
        CHECK(is_unit(r));
        amx_quat bb = amx_quat_dot(a, b) < 0.0f ? negated(b) : b;
        double total = ref_angle(a, bb);
        /* shortest arc: at most pi/2 between the quaternions */
        CHECK(total <= PI_D / 2 + 1e-6);
        CHECK(ref_angle(a, r) <= PI_D / 2 + 1e-6);
        /* constant speed along the great circle through a and b' */
        CHECK_NEAR(ref_angle(a, r), (double)t * total, 2e-6);
        CHECK_NEAR(ref_angle(r, bb), (1.0 - (double)t) * total, 2e-6);
        CHECK(off_plane(a, bb, r) < 1e-5);
        if (total > 0.05)
            CHECK(quat_diff(r, ref_slerp(a, bb, (double)t)) < 2e-6);
        /* endpoints */
        CHECK(quat_diff(amx_quat_slerp(a, b, 0.0f), a) < 1e-6);
        CHECK(quat_diff(amx_quat_slerp(a, b, 1.0f), bb) < 1e-6);
        /* non-unit inputs are normalised first */
        amx_quat rs = amx_quat_slerp(scaled(a, 1e-3f), scaled(b, 1e3f), t);
        CHECK(quat_diff(rs, r) < 1e-6);
    }
}

TEST(slerp_antipodal_and_identical)
{
    uint64_t s = amx_test_seed();
    /* the case that breaks implementations whose small-angle fallback uses the un-negated b */
    amx_quat p = amx_quat_normalize(amx_quat_make(0, 0, 0.0008f, -1.0f)), id = amx_quat_identity();
    for (int k = 0; k <= 20; k++) {
        float t = (float)k / 20.0f;
        amx_quat r = amx_quat_slerp(p, id, t);
        CHECK(is_unit(r));
        CHECK(ref_angle(p, amx_quat_align(r, p)) < 1e-3);
        CHECK(is_unit(amx_quat_slerp(id, p, t)));
        CHECK(rotation_diff(amx_quat_slerp(id, p, t), hand_angle_axis(amx_vec3_make(0, 0, 1), -2.0 * atan2(0.0008, 1.0) * (double)t)) < 1e-6);
    }
    for (int n = 0; n < 3000; n++) {
        amx_quat a = rand_quat(&s);
        float t = amx_test_rand_float(&s, 0.0f, 1.0f);
        /* b = -a: the same rotation, slerp stays on it */
        amx_quat r = amx_quat_slerp(a, negated(a), t);
        CHECK(is_unit(r));
        CHECK(rotation_diff(r, a) < 1e-6);
        /* b = -a slightly perturbed: unit, and between a and -b */
        float eps = n % 3 == 0 ? 1e-7f : n % 3 == 1 ? 1e-5f : 1e-3f;
        amx_quat b = amx_quat_normalize(amx_quat_make(-a.x + eps, -a.y - eps, -a.z, -a.w + eps));
        r = amx_quat_slerp(a, b, t);
        CHECK(is_unit(r));
        CHECK(ref_angle(a, r) <= ref_angle(a, negated(b)) + 1e-6);
        CHECK(is_unit(amx_quat_slerp(b, a, t)));
        /* identical and nearly identical (dot > 1 - 1e-7) */
        CHECK(quat_diff(amx_quat_slerp(a, a, t), a) < 1e-6);
        amx_quat c = amx_quat_normalize(amx_quat_make(a.x + 1e-7f, a.y, a.z - 1e-7f, a.w));
        CHECK(ref_dot(ref_of(a), ref_of(c)) > 1.0 - 1e-7);
        r = amx_quat_slerp(a, c, t);
        CHECK(is_unit(r));
        CHECK(quat_diff(r, a) < 1e-6 && quat_diff(r, c) < 1e-6);
        CHECK(is_unit(amx_quat_slerp_direct(a, c, t)));
        CHECK(is_unit(amx_quat_nlerp(a, c, t)));
    }
}

TEST(slerp_zero_and_non_unit_inputs)
{
    amx_quat zero = amx_quat_make(0, 0, 0, 0), q = hand_angle_axis(amx_vec3_make(0, 1, 0), 1.0);
    CHECK(quat_diff(amx_quat_slerp(zero, zero, 0.3f), amx_quat_identity()) < 1e-7);
    /* zero counts as the identity */
    CHECK(quat_diff(amx_quat_slerp(zero, q, 0.5f), hand_angle_axis(amx_vec3_make(0, 1, 0), 0.5)) < 1e-6);
    CHECK(quat_diff(amx_quat_slerp(q, zero, 0.5f), hand_angle_axis(amx_vec3_make(0, 1, 0), 0.5)) < 1e-6);
    /* zero vs a quaternion in the other hemisphere of the identity */
    CHECK(quat_diff(amx_quat_slerp(zero, negated(q), 1.0f), q) < 1e-6);
    CHECK(quat_diff(amx_quat_slerp(scaled(q, 1e-30f), scaled(q, 1e30f), 0.5f), q) < 1e-6);
    CHECK(quat_diff(amx_quat_slerp_direct(zero, zero, 2.5f), amx_quat_identity()) < 1e-7);
    CHECK(quat_diff(amx_quat_nlerp(zero, zero, 0.5f), amx_quat_identity()) < 1e-7);
    CHECK(is_unit(amx_quat_squad(zero, zero, zero, zero, 0.5f)));
}

TEST(slerp_direct_long_arc_and_extrapolation)
{
    /* single-axis worked example: half angles 0.3 -> 1.1, extrapolated */
    amx_vec3 z = amx_vec3_make(0, 0, 1);
    amx_quat a = hand_angle_axis(z, 0.6), b = hand_angle_axis(z, 2.2);
    static const float ts[] = {-2.0f, -1.0f, -0.5f, 0.0f, 0.5f, 1.0f, 1.5f, 3.0f, 7.0f};
    for (int n = 0; n < 9; n++)
        CHECK(quat_diff(amx_quat_slerp_direct(a, b, ts[n]), hand_angle_axis(z, 0.6 + (double)ts[n] * 1.6)) < 2e-6);
    /* multi-revolution: 1 rad steps extrapolated 10 times */
    CHECK(quat_diff(amx_quat_slerp_direct(amx_quat_identity(), hand_angle_axis(z, 1.0), 10.0f), hand_angle_axis(z, 10.0)) < 4e-6);
    /* long arc: from identity to (0, 0, sin 2.5, cos 2.5) the direct path passes through (0, 0, 1, 0) */
    amx_quat far = amx_quat_make(0, 0, (float)sin(2.5), (float)cos(2.5));
    CHECK(quat_diff(amx_quat_slerp_direct(amx_quat_identity(), far, (float)(PI_D / 2 / 2.5)), amx_quat_make(0, 0, 1, 0)) < 1e-6);
    /* exactly antipodal: any great circle, but unit, finite, endpoints kept and at pi/2 * t from a */
    amx_quat q = hand_angle_axis(amx_vec3_make(1, 2, 3), 0.7);
    for (int k = -4; k <= 8; k++) {
        float t = (float)k / 4.0f;
        amx_quat r = amx_quat_slerp_direct(q, negated(q), t);
        CHECK(is_unit(r));
        double expected = fmod(fabs((double)t) * PI_D, 2.0 * PI_D);
        expected = expected > PI_D ? 2.0 * PI_D - expected : expected;
        CHECK_NEAR(ref_angle(q, r), expected, 2e-6);
    }
    CHECK(quat_diff(amx_quat_slerp_direct(q, negated(q), 1.0f), negated(q)) < 1e-6);
    CHECK(quat_diff(amx_quat_slerp_direct(q, negated(q), 0.0f), q) < 1e-7);

    uint64_t s = amx_test_seed();
    for (int n = 0; n < 5000; n++) {
        amx_quat qa = rand_quat(&s), qb = rand_quat(&s);
        float t = amx_test_rand_float(&s, -3.0f, 4.0f);
        amx_quat r = amx_quat_slerp_direct(qa, qb, t);
        CHECK(is_unit(r));
        double total = ref_angle(qa, qb);
        CHECK(off_plane(qa, qb, r) < 1e-5);
        /* constant speed: the angle from a is |t| theta folded into [0, pi] */
        double expected = fmod(fabs((double)t) * total, 2.0 * PI_D);
        expected = expected > PI_D ? 2.0 * PI_D - expected : expected;
        CHECK_NEAR(ref_angle(qa, r), expected, 1e-5);
        if (total > 0.05 && total < PI_D - 0.05 && t >= 0.0f && t <= 1.0f)
            CHECK(quat_diff(r, ref_slerp(qa, qb, (double)t)) < 2e-6);
        CHECK(quat_diff(amx_quat_slerp_direct(qa, qb, 1.0f), qb) < 1e-6);
        /* nearly antipodal */
        amx_quat nb = amx_quat_normalize(amx_quat_make(-qa.x, -qa.y + 1e-6f, -qa.z, -qa.w));
        CHECK(is_unit(amx_quat_slerp_direct(qa, nb, t)));
    }
}

TEST(nlerp_properties)
{
    amx_quat a = amx_quat_identity(), b = hand_angle_axis(amx_vec3_make(0, 1, 0), 1.2);
    /* normalize(((0, s, 0, c) + (0, 0, 0, 1)) / 2) is the half angle by symmetry */
    CHECK(quat_diff(amx_quat_nlerp(a, b, 0.5f), hand_angle_axis(amx_vec3_make(0, 1, 0), 0.6)) < 1e-6);
    CHECK(quat_diff(amx_quat_nlerp(a, negated(b), 0.5f), hand_angle_axis(amx_vec3_make(0, 1, 0), 0.6)) < 1e-6);
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 5000; n++) {
        amx_quat qa = rand_quat(&s), qb = rand_quat(&s);
        float t = amx_test_rand_float(&s, 0.0f, 1.0f);
        amx_quat r = amx_quat_nlerp(scaled(qa, 3.0f), qb, t);
        CHECK(is_unit(r));
        ref_quat ra = ref_of(qa), rb = ref_of(qb);
        if (ref_dot(ra, rb) < 0.0)
            rb.x = -rb.x, rb.y = -rb.y, rb.z = -rb.z, rb.w = -rb.w;
        double td = (double)t;
        ref_quat lin = {ra.x + (rb.x - ra.x) * td, ra.y + (rb.y - ra.y) * td, ra.z + (rb.z - ra.z) * td, ra.w + (rb.w - ra.w) * td};
        CHECK(quat_diff(r, ref_to_quat(ref_unit(lin))) < 1e-6);
        CHECK(ref_dot(ref_of(r), ra) >= 0.0);
        CHECK(quat_diff(amx_quat_nlerp(qa, qb, 0.0f), qa) < 1e-6);
        CHECK(is_unit(amx_quat_nlerp(qa, negated(qa), t)));
        CHECK(rotation_diff(amx_quat_nlerp(qa, negated(qa), t), qa) < 1e-6);
    }
}

TEST(squad_properties)
{
    /* all four about z: every slerp_direct adds half angles linearly */
    amx_vec3 z = amx_vec3_make(0, 0, 1);
    const double h0 = 0.1, ha0 = 0.5, ha1 = 0.2, h1 = 0.9;
    for (int k = 0; k <= 10; k++) {
        double t = k / 10.0;
        double outer = h0 + t * (h1 - h0), inner = ha0 + t * (ha1 - ha0);
        double half = outer + 2.0 * t * (1.0 - t) * (inner - outer);
        amx_quat r = amx_quat_squad(hand_angle_axis(z, 2 * h0), hand_angle_axis(z, 2 * ha0), hand_angle_axis(z, 2 * ha1),
                                    hand_angle_axis(z, 2 * h1), (float)t);
        CHECK(quat_diff(r, hand_angle_axis(z, 2 * half)) < 2e-6);
    }
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 3000; n++) {
        amx_quat q0 = rand_quat(&s), a0 = rand_quat(&s), a1 = rand_quat(&s), q1 = rand_quat(&s);
        float t = amx_test_rand_float(&s, 0.0f, 1.0f);
        CHECK(is_unit(amx_quat_squad(q0, a0, a1, q1, t)));
        CHECK(is_unit(amx_quat_squad(q0, negated(q0), a1, scaled(q1, 0.0f), t)));
        CHECK(quat_diff(amx_quat_squad(q0, a0, a1, q1, 0.0f), q0) < 1e-6);
        CHECK(quat_diff(amx_quat_squad(q0, a0, a1, q1, 1.0f), q1) < 1e-6);
        /* a0 = q0, a1 = q1: plain slerp_direct, i.e. the great circle at speed t */
        amx_quat r = amx_quat_squad(q0, q0, q1, q1, t);
        CHECK(quat_diff(r, amx_quat_slerp_direct(q0, q1, t)) < 2e-6);
        double total = ref_angle(q0, q1);
        CHECK_NEAR(ref_angle(q0, r), (double)t * total, 1e-5);
    }
}

/* ---- log and exp ---- */

TEST(log_exp)
{
    CHECK(quat_diff(amx_quat_log(amx_quat_identity()), amx_quat_make(0, 0, 0, 0)) == 0.0);
    CHECK(quat_diff(amx_quat_exp(amx_quat_make(0, 0, 0, 0)), amx_quat_identity()) == 0.0);
    CHECK(quat_diff(amx_quat_exp(amx_quat_make(5e-7f, 0, 0, 0)), amx_quat_identity()) == 0.0);
    CHECK(quat_diff(amx_quat_log(amx_quat_make(5e-7f, 0, 0, 1)), amx_quat_make(0, 0, 0, 0)) == 0.0);
    /* log((0,0,1,0)) = (0, 0, pi/2, 0); exp((pi/2, 0, 0, 0)) = (1, 0, 0, 0) */
    CHECK(quat_diff(amx_quat_log(amx_quat_make(0, 0, 1, 0)), amx_quat_make(0, 0, HALF_PI_F, 0)) < 1e-6);
    CHECK(quat_diff(amx_quat_exp(amx_quat_make(HALF_PI_F, 0, 0, 0)), amx_quat_make(1, 0, 0, 0)) < 1e-6);
    /* exp ignores w */
    CHECK(quat_diff(amx_quat_exp(amx_quat_make(HALF_PI_F, 0, 0, 5.0f)), amx_quat_make(1, 0, 0, 0)) < 1e-6);
    /* log normalises: log(2 q) = log(q) */
    amx_quat q = hand_angle_axis(amx_vec3_make(0, 1, 0), 1.0);
    CHECK(quat_diff(amx_quat_log(scaled(q, 2.0f)), amx_quat_make(0, 0.5f, 0, 0)) < 1e-6);
    /* -identity: same rotation as the identity, log within the threshold is zero */
    CHECK(rotation_diff(amx_quat_exp(amx_quat_log(amx_quat_make(0, 0, 0, -1))), amx_quat_identity()) == 0.0);

    static const double angles[] = {3e-6, 1e-5, 1e-4, 1e-3, 0.1, 1.0, 2.0, 3.0, PI_D - 1e-3, PI_D - 1e-5, PI_D};
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 4000; n++) {
        amx_vec3 axis = rand_axis(&s);
        double ang = n < 11 * 50 ? angles[n % 11] : (double)amx_test_rand_float(&s, 0.0f, 2.0f * AMX_PI);
        amx_quat r = hand_angle_axis(axis, ang);
        amx_quat l = amx_quat_log(r);
        /* log = axis * angle / 2 */
        CHECK(l.w == 0.0f);
        CHECK(vec_diff(amx_vec3_make(l.x, l.y, l.z), amx_vec3_scale(axis, (float)(ang / 2))) < 1e-6 * (1.0 + ang));
        CHECK(quat_diff(amx_quat_exp(l), r) < 1e-6);
        /* exp(axis * angle / 2) = angle-axis rotation */
        amx_quat e = amx_quat_exp(amx_quat_make((float)((double)axis.x * ang / 2), (float)((double)axis.y * ang / 2),
                                                (float)((double)axis.z * ang / 2), 0.0f));
        CHECK(quat_diff(e, r) < 1e-6);
        CHECK(is_unit(e));
        /* log(exp(v)) = v for |v| < pi */
        if (ang / 2 < PI_D - 1e-3) {
            amx_quat le = amx_quat_log(e);
            CHECK(vec_diff(amx_vec3_make(le.x, le.y, le.z), amx_vec3_make(l.x, l.y, l.z)) < 2e-6);
        }
        /* random quaternion, both hemispheres */
        amx_quat g = rand_quat(&s);
        CHECK(quat_diff(amx_quat_exp(amx_quat_log(g)), g) < 1e-6);
    }
    CHECK(is_unit(amx_quat_exp(amx_quat_make(3e30f, -3e30f, 1e30f, 0))));
    CHECK(is_unit(amx_quat_exp(amx_quat_make(1e3f, 2e3f, 0, 0))));
}

/* ---- Euler angles ---- */

typedef double mat3[3][3]; /* [row][col] */

/* Right-handed elementary rotations, written out. */
static void elementary(int axis, double angle, mat3 out)
{
    double c = cos(angle), s = sin(angle);
    memset(out, 0, sizeof(mat3));
    if (axis == 0) { /* [[1,0,0],[0,c,-s],[0,s,c]] */
        out[0][0] = 1, out[1][1] = c, out[1][2] = -s, out[2][1] = s, out[2][2] = c;
    } else if (axis == 1) { /* [[c,0,s],[0,1,0],[-s,0,c]] */
        out[0][0] = c, out[0][2] = s, out[1][1] = 1, out[2][0] = -s, out[2][2] = c;
    } else { /* [[c,-s,0],[s,c,0],[0,0,1]] */
        out[0][0] = c, out[0][1] = -s, out[1][0] = s, out[1][1] = c, out[2][2] = 1;
    }
}

static void mat3_mul(mat3 a, mat3 b, mat3 out)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            out[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
}

/* Axes of each order, spelled out: "ABC" -> R_A R_B R_C. */
static const int order_axes[AMX_EULER_ORDER_COUNT][3] = {
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0},
};

static double component(amx_vec3 v, int axis) { return (double)(axis == 0 ? v.x : axis == 1 ? v.y : v.z); }

static void ref_euler_matrix(amx_vec3 angles, int order, mat3 out)
{
    mat3 ra, rb, rc, bc;
    const int *ax = order_axes[order];
    elementary(ax[0], component(angles, ax[0]), ra);
    elementary(ax[1], component(angles, ax[1]), rb);
    elementary(ax[2], component(angles, ax[2]), rc);
    mat3_mul(rb, rc, bc);
    mat3_mul(ra, bc, out);
}

static amx_vec3 mat3_apply(mat3 m, amx_vec3 v)
{
    double x = (double)v.x, y = (double)v.y, z = (double)v.z;
    return amx_vec3_make((float)(m[0][0] * x + m[0][1] * y + m[0][2] * z), (float)(m[1][0] * x + m[1][1] * y + m[1][2] * z),
                         (float)(m[2][0] * x + m[2][1] * y + m[2][2] * z));
}

/* Max difference of the images of the three axes under two rotations. */
static double rotations_apart(amx_quat a, amx_quat b)
{
    static const amx_vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        d = fmax(d, vec_diff(ref_rotate(a, axes[i]), ref_rotate(b, axes[i])));
    return d;
}

TEST(euler_order_names)
{
    static const char *names[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
    for (int o = 0; o < AMX_EULER_ORDER_COUNT; o++) {
        const char *nm = amx_euler_order_name((amx_euler_order)o);
        CHECK(nm && strcmp(nm, names[o]) == 0);
    }
    CHECK(amx_euler_order_name(AMX_EULER_ORDER_COUNT) == NULL);
    CHECK(amx_euler_order_name((amx_euler_order)-1) == NULL);
    CHECK(quat_diff(amx_quat_from_euler(amx_vec3_make(1, 2, 3), AMX_EULER_ORDER_COUNT), amx_quat_identity()) == 0.0);
    CHECK(vec_diff(amx_quat_to_euler(amx_quat_make(1, 2, 3, 4), AMX_EULER_ORDER_COUNT), amx_vec3_make(0, 0, 0)) == 0.0);
}

TEST(euler_worked_examples)
{
    amx_vec3 x = amx_vec3_make(1, 0, 0), y = amx_vec3_make(0, 1, 0), z = amx_vec3_make(0, 0, 1);
    /* XYZ: R = Rx(90) Rz(90): x -> (Rz) y -> (Rx) z */
    amx_vec3 ang = amx_vec3_make(HALF_PI_F, 0, HALF_PI_F);
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_euler(ang, AMX_EULER_ORDER_XYZ), x), z) < 1e-6);
    /* ZYX: R = Rz(90) Rx(90): x -> (Rx) x -> (Rz) y */
    CHECK(vec_diff(amx_quat_rotate(amx_quat_from_euler(ang, AMX_EULER_ORDER_ZYX), x), y) < 1e-6);
    /* single angles agree with the elementary quaternions whatever the order */
    for (int o = 0; o < AMX_EULER_ORDER_COUNT; o++) {
        amx_euler_order order = (amx_euler_order)o;
        CHECK(quat_diff(amx_quat_from_euler(amx_vec3_make(0.7f, 0, 0), order), hand_angle_axis(x, 0.7)) < 1e-6);
        CHECK(quat_diff(amx_quat_from_euler(amx_vec3_make(0, -0.4f, 0), order), hand_angle_axis(y, -0.4)) < 1e-6);
        CHECK(quat_diff(amx_quat_from_euler(amx_vec3_make(0, 0, 2.5f), order), hand_angle_axis(z, 2.5)) < 1e-6);
        CHECK(vec_diff(amx_quat_to_euler(hand_angle_axis(y, -0.4), order), amx_vec3_make(0, -0.4f, 0)) < 1e-6);
        CHECK(vec_diff(amx_quat_to_euler(amx_quat_identity(), order), amx_vec3_make(0, 0, 0)) == 0.0);
    }
    /* YXZ (0.3, 0.2, 0.1) = qy(0.2) qx(0.3) qz(0.1) */
    ref_quat expected = ref_mul(ref_of(hand_angle_axis(y, 0.2)), ref_mul(ref_of(hand_angle_axis(x, 0.3)), ref_of(hand_angle_axis(z, 0.1))));
    CHECK(quat_diff(amx_quat_from_euler(amx_vec3_make(0.3f, 0.2f, 0.1f), AMX_EULER_ORDER_YXZ), ref_to_quat(expected)) < 1e-6);
}

TEST(euler_matches_elementary_matrices)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 3000; n++) {
        int o = n % AMX_EULER_ORDER_COUNT;
        amx_vec3 ang = rand_vec(&s, -2.0f * AMX_PI, 2.0f * AMX_PI);
        mat3 ref;
        ref_euler_matrix(ang, o, ref);
        amx_quat q = amx_quat_from_euler(ang, (amx_euler_order)o);
        amx_mat34 m = amx_mat34_from_euler(ang, (amx_euler_order)o);
        CHECK(is_unit(q));
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                CHECK_NEAR(m.m[3 * c + r], ref[r][c], 2e-6);
        amx_vec3 v = rand_vec(&s, -1.0f, 1.0f);
        CHECK(vec_diff(amx_quat_rotate(q, v), mat3_apply(ref, v)) < 4e-6);
    }
}

/* First and last in (-pi, pi], middle in [-pi/2, pi/2]. */
static bool euler_in_range(amx_vec3 e, int o)
{
    const int *ax = order_axes[o];
    double a = component(e, ax[0]), b = component(e, ax[1]), c = component(e, ax[2]);
    double pi = (double)AMX_PI, hp = (double)HALF_PI_F;
    return a > -pi && a <= pi && c > -pi && c <= pi && b >= -hp && b <= hp;
}

TEST(euler_round_trip_random)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 6000; n++) {
        int o = n % AMX_EULER_ORDER_COUNT;
        amx_euler_order order = (amx_euler_order)o;
        amx_quat q = rand_quat(&s);
        amx_vec3 e = amx_quat_to_euler(q, order);
        CHECK(euler_in_range(e, o));
        CHECK(rotation_diff(amx_quat_from_euler(e, order), q) < 2e-6);
        CHECK(vec_diff(amx_quat_to_euler(scaled(q, -5.0f), order), e) < 1e-5);
        /* canonical angles come back unchanged */
        const int *ax = order_axes[o];
        float canon[3];
        canon[ax[0]] = amx_test_rand_float(&s, -AMX_PI + 0.01f, AMX_PI - 0.01f);
        canon[ax[1]] = amx_test_rand_float(&s, -HALF_PI_F + 0.01f, HALF_PI_F - 0.01f);
        canon[ax[2]] = amx_test_rand_float(&s, -AMX_PI + 0.01f, AMX_PI - 0.01f);
        amx_vec3 ang = amx_vec3_make(canon[0], canon[1], canon[2]);
        CHECK(vec_diff(amx_quat_to_euler(amx_quat_from_euler(ang, order), order), ang) < 2e-4);
    }
}

/* First/last angle a hair above -pi in double must not round to float -pi. */
TEST(euler_range_after_float_rounding)
{
    const amx_quat near_minus_pi[] = {{-1.0f, 0, 0, 5e-10f}, {0, -1.0f, 0, 5e-10f}, {0, 0, -1.0f, 5e-10f},
                                      {-1.0f, 0, 0, 3e-8f}, {0, 0, 1.0f, -5e-10f}};
    for (size_t n = 0; n < sizeof near_minus_pi / sizeof near_minus_pi[0]; n++)
        for (int o = 0; o < AMX_EULER_ORDER_COUNT; o++) {
            amx_vec3 e = amx_quat_to_euler(near_minus_pi[n], (amx_euler_order)o);
            CHECK_MSG(euler_in_range(e, o), "order %d quat %d: (%.9g, %.9g, %.9g)", o, (int)n, (double)e.x,
                      (double)e.y, (double)e.z);
            CHECK(rotation_diff(amx_quat_from_euler(e, (amx_euler_order)o), near_minus_pi[n]) < 2e-6);
        }
}

TEST(euler_round_trip_gimbal_lock)
{
    static const double offsets[] = {0.0, 1e-4, -1e-4, 1e-6, -1e-6, 1e-3};
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 6000; n++) {
        int o = n % AMX_EULER_ORDER_COUNT;
        amx_euler_order order = (amx_euler_order)o;
        const int *ax = order_axes[o];
        double middle = ((n / 6) % 2 ? -1.0 : 1.0) * (PI_D / 2 + offsets[(n / 12) % 6]);
        float ang[3];
        ang[ax[0]] = amx_test_rand_float(&s, -AMX_PI, AMX_PI);
        ang[ax[1]] = (n / 72) % 2 ? (float)middle : ((n / 6) % 2 ? -HALF_PI_F : HALF_PI_F);
        ang[ax[2]] = amx_test_rand_float(&s, -AMX_PI, AMX_PI);
        amx_vec3 in = amx_vec3_make(ang[0], ang[1], ang[2]);
        amx_quat q = amx_quat_from_euler(in, order);
        amx_vec3 e = amx_quat_to_euler(q, order);
        CHECK(euler_in_range(e, o));
        amx_quat back = amx_quat_from_euler(e, order);
        CHECK(rotation_diff(back, q) < 2e-6);
        CHECK(rotations_apart(back, q) < 4e-6);
        mat3 ref;
        ref_euler_matrix(e, o, ref);
        CHECK(vec_diff(mat3_apply(ref, amx_vec3_make(0.3f, -0.5f, 0.8f)), ref_rotate(q, amx_vec3_make(0.3f, -0.5f, 0.8f))) < 4e-6);
    }
    /* exact lock: Ry(90) = (0, sqrt 1/2, 0, sqrt 1/2) in XYZ gives (0, pi/2, 0), last angle 0 */
    float h = (float)sqrt(0.5);
    amx_vec3 e = amx_quat_to_euler(amx_quat_make(0, h, 0, h), AMX_EULER_ORDER_XYZ);
    CHECK(vec_diff(e, amx_vec3_make(0, HALF_PI_F, 0)) < 1e-6);
    CHECK(e.z == 0.0f);
    /* Rx(0.5) Ry(90): locked, so the whole first/last rotation goes to x */
    amx_quat locked = ref_to_quat(ref_mul(ref_of(hand_angle_axis(amx_vec3_make(1, 0, 0), 0.5)), ref_of(amx_quat_make(0, h, 0, h))));
    e = amx_quat_to_euler(locked, AMX_EULER_ORDER_XYZ);
    CHECK(rotation_diff(amx_quat_from_euler(e, AMX_EULER_ORDER_XYZ), locked) < 2e-6);
    CHECK_NEAR(e.y, PI_D / 2, 1e-6);
}

/* ---- matrices ---- */

static amx_mat34 rand_affine(uint64_t *s, float lo, float hi)
{
    amx_mat34 m;
    for (int i = 0; i < 12; i++)
        m.m[i] = amx_test_rand_float(s, lo, hi);
    return m;
}

/* Reference product in double. */
static amx_mat34 ref_mat_mul(const amx_mat34 *a, const amx_mat34 *b)
{
    amx_mat34 out;
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 3; r++) {
            double sum = c == 3 ? (double)a->m[9 + r] : 0.0;
            for (int k = 0; k < 3; k++)
                sum += (double)a->m[3 * k + r] * (double)b->m[3 * c + k];
            out.m[3 * c + r] = (float)sum;
        }
    return out;
}

static double mat_diff(const amx_mat34 *a, const amx_mat34 *b)
{
    double d = 0.0;
    for (int i = 0; i < 12; i++)
        d = fmax(d, fabs((double)a->m[i] - (double)b->m[i]));
    return d;
}

static double det3(const amx_mat34 *m)
{
    const float *e = m->m; /* e[3c + r] */
    double a = (double)e[0], b = (double)e[3], c = (double)e[6];
    double d = (double)e[1], f = (double)e[4], g = (double)e[7];
    double h = (double)e[2], i = (double)e[5], j = (double)e[8];
    return a * (f * j - g * i) - b * (d * j - g * h) + c * (d * i - f * h);
}

TEST(mat34_layout_and_transform)
{
    amx_mat34 id = amx_mat34_identity();
    static const float expect_id[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    CHECK(memcmp(id.m, expect_id, sizeof expect_id) == 0);
    /* columns: X -> (0,1,0), Y -> (-1,0,0), Z -> (0,0,2), translation (1,2,3) */
    amx_mat34 m = {{0, 1, 0, -1, 0, 0, 0, 0, 2, 1, 2, 3}};
    CHECK(vec_diff(amx_mat34_transform_point(&m, amx_vec3_make(1, 0, 0)), amx_vec3_make(1, 3, 3)) == 0.0);
    CHECK(vec_diff(amx_mat34_transform_point(&m, amx_vec3_make(1, 2, 3)), amx_vec3_make(-1, 3, 9)) == 0.0);
    CHECK(vec_diff(amx_mat34_transform_vector(&m, amx_vec3_make(1, 2, 3)), amx_vec3_make(-2, 1, 6)) == 0.0);
    amx_mat34 t = amx_mat34_translation(amx_vec3_make(1, 2, 3));
    CHECK(vec_diff(amx_mat34_transform_point(&t, amx_vec3_make(1, 0, 0)), amx_vec3_make(2, 2, 3)) == 0.0);
    CHECK(vec_diff(amx_mat34_transform_vector(&t, amx_vec3_make(1, 0, 0)), amx_vec3_make(1, 0, 0)) == 0.0);
    amx_mat34 sc = amx_mat34_scaling(amx_vec3_make(2, -3, 4));
    static const float expect_sc[12] = {2, 0, 0, 0, -3, 0, 0, 0, 4, 0, 0, 0};
    CHECK(memcmp(sc.m, expect_sc, sizeof expect_sc) == 0);
    /* from_quat of 90 degrees about z maps columns X -> Y, Y -> -X */
    amx_mat34 rz = amx_mat34_from_quat(hand_angle_axis(amx_vec3_make(0, 0, 1), PI_D / 2));
    amx_mat34 expect_rz = {{0, 1, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0}};
    CHECK(amx_mat34_near(&rz, &expect_rz, 1e-6f));
    amx_mat44 m44 = amx_mat44_from_mat34(&m);
    static const float expect44[16] = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1};
    CHECK(memcmp(m44.m, expect44, sizeof expect44) == 0);
    amx_mat34 n = m;
    CHECK(amx_mat34_near(&m, &n, 0.0f));
    n.m[7] += 0.01f;
    CHECK(!amx_mat34_near(&m, &n, 0.001f));
    CHECK(amx_mat34_near(&m, &n, 0.02f));
    n.m[7] = NAN;
    CHECK(!amx_mat34_near(&m, &n, 1e30f));
}

TEST(mat34_mul_and_trs)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 2000; n++) {
        amx_mat34 a = rand_affine(&s, -2.0f, 2.0f), b = rand_affine(&s, -2.0f, 2.0f), c = rand_affine(&s, -2.0f, 2.0f);
        amx_mat34 ab = amx_mat34_mul(&a, &b), ref_ab = ref_mat_mul(&a, &b);
        CHECK(mat_diff(&ab, &ref_ab) < 1e-5);
        amx_mat34 ab_c = amx_mat34_mul(&ab, &c), bc = amx_mat34_mul(&b, &c), a_bc = amx_mat34_mul(&a, &bc);
        CHECK(mat_diff(&ab_c, &a_bc) < 1e-4);
        amx_vec3 p = rand_vec(&s, -3.0f, 3.0f);
        /* a * b applies b first */
        CHECK(vec_diff(amx_mat34_transform_point(&ab, p), amx_mat34_transform_point(&a, amx_mat34_transform_point(&b, p))) < 1e-4);
        CHECK(vec_diff(amx_mat34_transform_vector(&ab, p), amx_mat34_transform_vector(&a, amx_mat34_transform_vector(&b, p))) < 1e-4);
        /* from_trs = T R S, and applied to p: t + R (s * p) */
        amx_vec3 t = rand_vec(&s, -10.0f, 10.0f), sc = rand_vec(&s, -3.0f, 3.0f);
        amx_quat q = rand_quat(&s);
        amx_mat34 tm = amx_mat34_translation(t), rm = amx_mat34_from_quat(q), sm = amx_mat34_scaling(sc);
        amx_mat34 rs = amx_mat34_mul(&rm, &sm), trs = amx_mat34_mul(&tm, &rs), got = amx_mat34_from_trs(t, q, sc);
        CHECK(mat_diff(&got, &trs) < 1e-5);
        amx_vec3 expected = amx_vec3_add(t, ref_rotate(q, amx_vec3_mul(sc, p)));
        CHECK(vec_diff(amx_mat34_transform_point(&got, p), expected) < 1e-4);
        CHECK(vec_diff(amx_mat34_transform_vector(&got, p), ref_rotate(q, amx_vec3_mul(sc, p))) < 1e-4);
    }
}

TEST(mat34_inverse)
{
    uint64_t s = amx_test_seed();
    amx_mat34 id = amx_mat34_identity(), out;
    for (int n = 0; n < 3000; n++) {
        amx_vec3 t = rand_vec(&s, -10.0f, 10.0f), sc = rand_vec(&s, 0.2f, 3.0f);
        amx_quat q = rand_quat(&s);
        amx_mat34 m = n % 2 ? rand_affine(&s, -2.0f, 2.0f) : amx_mat34_from_trs(t, q, sc);
        if (fabs(det3(&m)) < 0.05)
            continue; /* keep the conditioning reasonable for float tolerances */
        CHECK(amx_mat34_inverse(&m, &out));
        amx_mat34 l = amx_mat34_mul(&out, &m), r = amx_mat34_mul(&m, &out);
        double tol = n % 2 ? 2e-3 : 1e-4;
        CHECK(mat_diff(&l, &id) < tol);
        CHECK(mat_diff(&r, &id) < tol);
        amx_vec3 p = rand_vec(&s, -5.0f, 5.0f);
        CHECK(vec_diff(amx_mat34_transform_point(&out, amx_mat34_transform_point(&m, p)), p) < tol * 10);
    }
    /* worked: T(1,2,3) S(2,4,8) -> S(1/2,1/4,1/8) T(-1,-2,-3) */
    amx_mat34 m = amx_mat34_from_trs(amx_vec3_make(1, 2, 3), amx_quat_identity(), amx_vec3_make(2, 4, 8));
    amx_mat34 expect = {{0.5f, 0, 0, 0, 0.25f, 0, 0, 0, 0.125f, -0.5f, -0.5f, -0.375f}};
    CHECK(amx_mat34_inverse(&m, &out));
    CHECK(amx_mat34_near(&out, &expect, 1e-7f));
    /* singular cases give false and the identity */
    amx_mat34 zero_col = amx_mat34_scaling(amx_vec3_make(1, 0, 1));
    out = m;
    CHECK(!amx_mat34_inverse(&zero_col, &out));
    CHECK(amx_mat34_near(&out, &id, 0.0f));
    amx_mat34 rank2 = {{1, 2, 3, 2, 4, 6, 0, 1, 0, 5, 5, 5}};
    CHECK(!amx_mat34_inverse(&rank2, &out));
    amx_mat34 tiny = amx_mat34_scaling(amx_vec3_make(1e-7f, 1e-7f, 1e-7f));
    CHECK(!amx_mat34_inverse(&tiny, &out));
    amx_mat34 small = amx_mat34_scaling(amx_vec3_make(1e-6f, 1e-6f, 1e-6f)); /* det 1e-18: invertible */
    CHECK(amx_mat34_inverse(&small, &out));
    CHECK_NEAR(out.m[0], 1e6, 1.0);
    amx_mat34 bad = id;
    bad.m[4] = NAN;
    CHECK(!amx_mat34_inverse(&bad, &out));
    bad.m[4] = INFINITY;
    CHECK(!amx_mat34_inverse(&bad, &out));
    CHECK(amx_mat34_near(&out, &id, 0.0f));
}

TEST(mat34_from_quat)
{
    uint64_t s = amx_test_seed();
    amx_mat34 id = amx_mat34_identity();
    amx_mat34 z = amx_mat34_from_quat(amx_quat_make(0, 0, 0, 0));
    CHECK(amx_mat34_near(&z, &id, 0.0f));
    for (int n = 0; n < 3000; n++) {
        amx_quat q = rand_quat(&s);
        float k = n % 3 == 0 ? 1.0f : n % 3 == 1 ? 5.0f : 0.01f;
        amx_mat34 m = amx_mat34_from_quat(scaled(q, k));
        amx_vec3 v = rand_vec(&s, -10.0f, 10.0f);
        CHECK(vec_diff(amx_mat34_transform_vector(&m, v), ref_rotate(q, v)) < 1e-5);
        CHECK(vec_diff(amx_mat34_transform_point(&m, v), amx_quat_rotate(q, v)) < 1e-5);
        /* no scale or shear: orthonormal columns, det 1, no translation */
        for (int c = 0; c < 3; c++) {
            amx_vec3 col = amx_vec3_make(m.m[3 * c], m.m[3 * c + 1], m.m[3 * c + 2]);
            CHECK_NEAR(sqrt((double)amx_vec3_dot(col, col)), 1.0, 1e-6);
            amx_vec3 next = amx_vec3_make(m.m[3 * ((c + 1) % 3)], m.m[3 * ((c + 1) % 3) + 1], m.m[3 * ((c + 1) % 3) + 2]);
            CHECK_NEAR(amx_vec3_dot(col, next), 0.0, 1e-6);
        }
        CHECK_NEAR(det3(&m), 1.0, 1e-5);
        CHECK(m.m[9] == 0.0f && m.m[10] == 0.0f && m.m[11] == 0.0f);
    }
}

TEST(quat_from_mat34)
{
    uint64_t s = amx_test_seed();
    for (int n = 0; n < 4000; n++) {
        amx_quat q = rand_quat(&s);
        amx_mat34 m = amx_mat34_from_quat(q);
        CHECK(rotation_diff(amx_quat_from_mat34(&m), q) < 2e-6);
        CHECK(is_unit(amx_quat_from_mat34(&m)));
        /* positive scale and translation are removed */
        amx_vec3 t = rand_vec(&s, -100.0f, 100.0f), sc = rand_vec(&s, 0.01f, 100.0f);
        amx_mat34 trs = amx_mat34_from_trs(t, q, sc);
        CHECK(rotation_diff(amx_quat_from_mat34(&trs), q) < 4e-6);
        /* arbitrary matrices still give a unit quaternion */
        amx_mat34 g = rand_affine(&s, -5.0f, 5.0f);
        CHECK(is_unit(amx_quat_from_mat34(&g)));
    }
    /* 180 degree rotations (trace -1) about each axis and a diagonal */
    static const amx_vec3 axes[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6f, 0, -0.8f}};
    for (int i = 0; i < 4; i++) {
        amx_quat q = hand_angle_axis(axes[i], PI_D);
        amx_mat34 m = amx_mat34_from_quat(q);
        CHECK(rotation_diff(amx_quat_from_mat34(&m), q) < 1e-6);
    }
    /* a sheared rotation: X column exact, Y column leaning on X -> Gram-Schmidt keeps R */
    amx_quat q = hand_angle_axis(amx_vec3_make(1.0f / 3, 2.0f / 3, 2.0f / 3), 1.0);
    amx_mat34 r = amx_mat34_from_quat(q);
    amx_mat34 sh = {{1, 0, 0, 0.5f, 1, 0, 0, 0, 1, 0, 0, 0}}; /* Y -> Y + X/2 */
    amx_mat34 rsh = amx_mat34_mul(&r, &sh);
    CHECK(rotation_diff(amx_quat_from_mat34(&rsh), q) < 2e-6);
    /* degenerate: zero matrix, one zero column, rank 1, mirrored, non-finite */
    amx_mat34 zero = {{0}};
    CHECK(quat_diff(amx_quat_from_mat34(&zero), amx_quat_identity()) == 0.0);
    amx_mat34 no_x = r;
    no_x.m[0] = no_x.m[1] = no_x.m[2] = 0.0f;
    CHECK(rotation_diff(amx_quat_from_mat34(&no_x), q) < 2e-6);
    amx_mat34 no_y = r;
    no_y.m[3] = no_y.m[4] = no_y.m[5] = 0.0f;
    CHECK(rotation_diff(amx_quat_from_mat34(&no_y), q) < 2e-6);
    amx_mat34 rank1 = {{1, 2, 3, 2, 4, 6, -1, -2, -3, 0, 0, 0}};
    CHECK(is_unit(amx_quat_from_mat34(&rank1)));
    amx_mat34 mirror = amx_mat34_scaling(amx_vec3_make(1, 1, -1));
    CHECK(is_unit(amx_quat_from_mat34(&mirror)));
    amx_mat34 huge = amx_mat34_scaling(amx_vec3_make(3e38f, 3e38f, 3e38f));
    CHECK(quat_diff(amx_quat_from_mat34(&huge), amx_quat_identity()) < 1e-7);
    amx_mat34 tinym = amx_mat34_scaling(amx_vec3_make(1e-38f, 1e-38f, 1e-38f));
    CHECK(quat_diff(amx_quat_from_mat34(&tinym), amx_quat_identity()) < 1e-7);
    /* non-finite columns count as zero */
    amx_mat34 nan = r;
    nan.m[4] = NAN;
    CHECK(rotation_diff(amx_quat_from_mat34(&nan), q) < 2e-6);
    nan.m[4] = INFINITY;
    CHECK(rotation_diff(amx_quat_from_mat34(&nan), q) < 2e-6);
    amx_mat34 all_inf = amx_mat34_scaling(amx_vec3_make(INFINITY, INFINITY, INFINITY));
    CHECK(quat_diff(amx_quat_from_mat34(&all_inf), amx_quat_identity()) == 0.0);
}

/* ---- every rotation-valued function on degenerate inputs ---- */

TEST(robustness_degenerate_inputs)
{
    const float h = (float)sqrt(0.5);
    const amx_quat qs[] = {
        {0, 0, 0, 0}, {0, 0, 0, 1}, {0, 0, 0, -1}, {1e-30f, 0, 0, 0}, {1e30f, -1e30f, 1e30f, 1e30f},
        {1e-45f, 0, 0, 1e-45f}, {0, h, 0, h}, {0, 0, 0.0008f, -1}, {1, 0, 0, 0}, {0.5f, 0.5f, 0.5f, -0.5f},
        {3e38f, 3e38f, 3e38f, 3e38f}, {0, 0, 1e-7f, 1},
    };
    const float ts[] = {0.0f, 1e-7f, 0.5f, 1.0f - 1e-7f, 1.0f, -1.0f, 2.0f, 100.0f};
    const size_t nq = sizeof qs / sizeof qs[0], nt = sizeof ts / sizeof ts[0];
    for (size_t i = 0; i < nq; i++) {
        CHECK(is_unit(amx_quat_normalize(qs[i])));
        CHECK(is_unit(amx_quat_exp(amx_quat_log(qs[i]))));
        CHECK(is_unit(amx_quat_exp(qs[i])));
        CHECK(is_unit(amx_quat_from_angle_axis(amx_vec3_make(qs[i].x, qs[i].y, qs[i].z), qs[i].w)));
        amx_mat34 m = amx_mat34_from_quat(qs[i]);
        CHECK(is_unit(amx_quat_from_mat34(&m)));
        CHECK(rotation_diff(amx_quat_from_mat34(&m), amx_quat_normalize(qs[i])) < 2e-6);
        for (int o = 0; o < AMX_EULER_ORDER_COUNT; o++) {
            amx_vec3 e = amx_quat_to_euler(qs[i], (amx_euler_order)o);
            CHECK(euler_in_range(e, o));
            CHECK(rotation_diff(amx_quat_from_euler(e, (amx_euler_order)o), amx_quat_normalize(qs[i])) < 2e-6);
        }
        for (size_t j = 0; j < nq; j++)
            for (size_t k = 0; k < nt; k++) {
                float t = ts[k];
                CHECK(is_unit(amx_quat_slerp(qs[i], qs[j], t)));
                CHECK(is_unit(amx_quat_slerp_direct(qs[i], qs[j], t)));
                CHECK(is_unit(amx_quat_nlerp(qs[i], qs[j], t)));
                CHECK(is_unit(amx_quat_squad(qs[i], qs[j], qs[(i + j) % nq], qs[(i + 2 * j + 1) % nq], t)));
            }
    }
}

TEST_MAIN(TEST_ENTRY(vec3_basics), TEST_ENTRY(quat_hamilton_product), TEST_ENTRY(quat_conjugate_inverse_dot),
          TEST_ENTRY(quat_normalize_align), TEST_ENTRY(quat_rotate_worked_examples),
          TEST_ENTRY(quat_from_angle_axis_hand_computed), TEST_ENTRY(angle_axis_beyond_full_turn),
          TEST_ENTRY(to_angle_axis_round_trip), TEST_ENTRY(slerp_worked_examples), TEST_ENTRY(slerp_random_properties),
          TEST_ENTRY(slerp_antipodal_and_identical), TEST_ENTRY(slerp_zero_and_non_unit_inputs),
          TEST_ENTRY(slerp_direct_long_arc_and_extrapolation), TEST_ENTRY(nlerp_properties), TEST_ENTRY(squad_properties),
          TEST_ENTRY(log_exp), TEST_ENTRY(euler_order_names), TEST_ENTRY(euler_worked_examples),
          TEST_ENTRY(euler_matches_elementary_matrices), TEST_ENTRY(euler_round_trip_random),
          TEST_ENTRY(euler_range_after_float_rounding), TEST_ENTRY(euler_round_trip_gimbal_lock), TEST_ENTRY(mat34_layout_and_transform), TEST_ENTRY(mat34_mul_and_trs),
          TEST_ENTRY(mat34_inverse), TEST_ENTRY(mat34_from_quat), TEST_ENTRY(quat_from_mat34),
          TEST_ENTRY(robustness_degenerate_inputs))
