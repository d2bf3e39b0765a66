/* Values: constructors, affect, blend per type (hand-computed expectations),
 * errors, equality, and the seed's chained three-value blend. */
#include <stdint.h>
#include <string.h>

#include "animix/result.h"
#include "animix/value.h"
#include "harness.h"

static const double PI_D = 3.14159265358979323846;

static amx_rgba rgba(uint8_t r, uint8_t g, uint8_t b, uint8_t a)
{
    amx_rgba c = {r, g, b, a};
    return c;
}

static amx_value sample_of_type(amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
        return amx_value_float(1.5f);
    case AMX_TYPE_VEC3:
        return amx_value_vec3(amx_vec3_make(1.0f, 2.0f, 3.0f));
    case AMX_TYPE_QUAT:
        return amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.6f, 0.8f));
    case AMX_TYPE_INT:
        return amx_value_int(-42);
    case AMX_TYPE_RGBA:
        return amx_value_rgba(rgba(1, 2, 3, 4));
    case AMX_TYPE_BOOL:
        return amx_value_bool(true);
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return amx_value_string("sample");
}

/* ---- types and constructors ---- */

TEST(type_names_and_blendability)
{
    CHECK(strcmp(amx_type_name(AMX_TYPE_FLOAT), "float") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_VEC3), "vec3") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_QUAT), "quat") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_INT), "int") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_RGBA), "rgba") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_BOOL), "bool") == 0);
    CHECK(strcmp(amx_type_name(AMX_TYPE_STRING), "string") == 0);
    CHECK(amx_type_name(AMX_TYPE_COUNT) == NULL);
    CHECK(amx_type_name((amx_type)-1) == NULL);
    CHECK(amx_type_is_blendable(AMX_TYPE_FLOAT));
    CHECK(amx_type_is_blendable(AMX_TYPE_VEC3));
    CHECK(amx_type_is_blendable(AMX_TYPE_QUAT));
    CHECK(amx_type_is_blendable(AMX_TYPE_INT));
    CHECK(amx_type_is_blendable(AMX_TYPE_RGBA));
    CHECK(!amx_type_is_blendable(AMX_TYPE_BOOL));
    CHECK(!amx_type_is_blendable(AMX_TYPE_STRING));
    CHECK(!amx_type_is_blendable(AMX_TYPE_COUNT));
}

TEST(constructors_set_type_and_value)
{
    amx_value v = amx_value_float(2.5f);
    CHECK(v.type == AMX_TYPE_FLOAT && v.as.f == 2.5f);
    v = amx_value_vec3(amx_vec3_make(1.0f, -2.0f, 3.0f));
    CHECK(v.type == AMX_TYPE_VEC3 && v.as.v3.x == 1.0f && v.as.v3.y == -2.0f && v.as.v3.z == 3.0f);
    v = amx_value_quat(amx_quat_make(0.0f, 1.0f, 0.0f, 0.0f));
    CHECK(v.type == AMX_TYPE_QUAT && v.as.q.y == 1.0f && v.as.q.w == 0.0f);
    v = amx_value_int(-7);
    CHECK(v.type == AMX_TYPE_INT && v.as.i == -7);
    v = amx_value_rgba(rgba(10, 20, 30, 40));
    CHECK(v.type == AMX_TYPE_RGBA && v.as.c.r == 10 && v.as.c.g == 20 && v.as.c.b == 30 && v.as.c.a == 40);
    v = amx_value_bool(true);
    CHECK(v.type == AMX_TYPE_BOOL && v.as.b);
    v = amx_value_string("walk");
    CHECK(v.type == AMX_TYPE_STRING && strcmp(v.as.s, "walk") == 0);
    v = amx_value_string(NULL);
    CHECK(v.type == AMX_TYPE_STRING && v.as.s != NULL && v.as.s[0] == '\0');
}

/* ---- affect ---- */

TEST(affect_copies_same_type)
{
    amx_value dst = amx_value_float(1.0f);
    amx_value src = amx_value_float(9.0f);
    CHECK_RESULT(amx_value_affect(&dst, &src), AMX_OK);
    CHECK(dst.as.f == 9.0f);
    amx_value s1 = amx_value_string("a"), s2 = amx_value_string("b");
    CHECK_RESULT(amx_value_affect(&s1, &s2), AMX_OK);
    CHECK(strcmp(s1.as.s, "b") == 0);
}

TEST(affect_type_mismatch_leaves_dst)
{
    for (int a = 0; a < AMX_TYPE_COUNT; a++) {
        for (int b = 0; b < AMX_TYPE_COUNT; b++) {
            if (a == b)
                continue;
            amx_value dst = sample_of_type((amx_type)a);
            amx_value before = dst;
            amx_value src = sample_of_type((amx_type)b);
            CHECK_RESULT(amx_value_affect(&dst, &src), AMX_ERR_TYPE_MISMATCH);
            CHECK(amx_value_equal(&dst, &before));
        }
    }
    amx_value v = amx_value_int(1);
    CHECK_RESULT(amx_value_affect(NULL, &v), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_value_affect(&v, NULL), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- blend per type ---- */

TEST(blend_float_hand_numbers)
{
    /* 2 * 0.25 + 10 * 0.75 = 8 */
    amx_value dst = amx_value_float(2.0f), src = amx_value_float(10.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.25f), AMX_OK);
    CHECK_NEAR(dst.as.f, 8.0, 1e-6);
    /* -4 * 0.5 + 6 * 0.5 = 1 */
    dst = amx_value_float(-4.0f);
    src = amx_value_float(6.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK_NEAR(dst.as.f, 1.0, 1e-6);
    /* f = 1 keeps dst exactly, f = 0 takes src exactly, even with very different magnitudes. */
    dst = amx_value_float(1.0f);
    src = amx_value_float(1e8f);
    CHECK_RESULT(amx_value_blend(&dst, &src, 1.0f), AMX_OK);
    CHECK(dst.as.f == 1.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.0f), AMX_OK);
    CHECK(dst.as.f == 1e8f);
}

TEST(blend_clamps_f)
{
    amx_value dst = amx_value_float(2.0f), src = amx_value_float(10.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, 3.0f), AMX_OK); /* clamped to 1: keep */
    CHECK(dst.as.f == 2.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, -0.5f), AMX_OK); /* clamped to 0: take */
    CHECK(dst.as.f == 10.0f);
    dst = amx_value_float(2.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, (float)INFINITY), AMX_OK);
    CHECK(dst.as.f == 2.0f);
    CHECK_RESULT(amx_value_blend(&dst, &src, -(float)INFINITY), AMX_OK);
    CHECK(dst.as.f == 10.0f);
    amx_value c = amx_value_rgba(rgba(0, 0, 0, 0)), d = amx_value_rgba(rgba(255, 255, 255, 255));
    CHECK_RESULT(amx_value_blend(&d, &c, 7.0f), AMX_OK); /* c = 256: dst kept */
    CHECK(d.as.c.r == 255 && d.as.c.a == 255);
}

TEST(blend_vec3_hand_numbers)
{
    /* (1,2,3) * 0.25 + (5,6,7) * 0.75 = (4, 5, 6) */
    amx_value dst = amx_value_vec3(amx_vec3_make(1.0f, 2.0f, 3.0f));
    amx_value src = amx_value_vec3(amx_vec3_make(5.0f, 6.0f, 7.0f));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.25f), AMX_OK);
    CHECK_NEAR(dst.as.v3.x, 4.0, 1e-6);
    CHECK_NEAR(dst.as.v3.y, 5.0, 1e-6);
    CHECK_NEAR(dst.as.v3.z, 6.0, 1e-6);
    /* (0,-8,100) * 0.75 + (4,8,-100) * 0.25 = (1, -4, 50) */
    dst = amx_value_vec3(amx_vec3_make(0.0f, -8.0f, 100.0f));
    src = amx_value_vec3(amx_vec3_make(4.0f, 8.0f, -100.0f));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.75f), AMX_OK);
    CHECK_NEAR(dst.as.v3.x, 1.0, 1e-5);
    CHECK_NEAR(dst.as.v3.y, -4.0, 1e-5);
    CHECK_NEAR(dst.as.v3.z, 50.0, 1e-4);
}

TEST(blend_int_truncates_toward_zero)
{
    /* 10 * 0.37 + 0 * 0.63 = 3.7 -> 3 */
    amx_value dst = amx_value_int(10), src = amx_value_int(0);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.37f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, 3);
    /* -10 * 0.37 = -3.7 -> -3 */
    dst = amx_value_int(-10);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.37f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, -3);
    /* 0 * 0.63 + 10 * 0.37 = 3.7 -> 3 (the weight on the incoming value) */
    dst = amx_value_int(0);
    src = amx_value_int(10);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.63f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, 3);
    /* 1 * 0.5 + 2 * 0.5 = 1.5 -> 1; -1 and -2 -> -1.5 -> -1 */
    dst = amx_value_int(1);
    src = amx_value_int(2);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, 1);
    dst = amx_value_int(-1);
    src = amx_value_int(-2);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, -1);
}

TEST(blend_int_equal_values_stay_exact)
{
    const int32_t values[] = {0, 1, -1, 7, 16777217, -16777217, 2147483647, (-2147483647 - 1)};
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
        for (int k = 0; k <= 100; k++) {
            float f = (float)k / 100.0f;
            amx_value dst = amx_value_int(values[i]), src = amx_value_int(values[i]);
            CHECK_RESULT(amx_value_blend(&dst, &src, f), AMX_OK);
            CHECK_EQ_INT(dst.as.i, values[i]);
        }
    }
    /* Extremes at the end points. */
    amx_value dst = amx_value_int(2147483647), src = amx_value_int(-2147483647 - 1);
    CHECK_RESULT(amx_value_blend(&dst, &src, 1.0f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, 2147483647);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.0f), AMX_OK);
    CHECK_EQ_INT(dst.as.i, -2147483647 - 1);
}

TEST(blend_rgba_fixed_point)
{
    /* f = 0.5: c = 128; each channel (s*128 + v*128) >> 8, alpha included. */
    amx_value dst = amx_value_rgba(rgba(200, 100, 0, 255));
    amx_value src = amx_value_rgba(rgba(100, 50, 255, 0));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK_EQ_INT(dst.as.c.r, (100 * 128 + 200 * 128) >> 8); /* 150 */
    CHECK_EQ_INT(dst.as.c.g, (50 * 128 + 100 * 128) >> 8);  /* 75 */
    CHECK_EQ_INT(dst.as.c.b, (255 * 128 + 0 * 128) >> 8);   /* 127 */
    CHECK_EQ_INT(dst.as.c.a, (0 * 128 + 255 * 128) >> 8);   /* 127 */
    CHECK_EQ_INT(dst.as.c.r, 150);
    CHECK_EQ_INT(dst.as.c.b, 127);
    /* f = 0.3: c = floor(76.8) = 76; r = (100*180 + 200*76) >> 8 = 33200 >> 8 = 129 */
    dst = amx_value_rgba(rgba(200, 10, 255, 128));
    src = amx_value_rgba(rgba(100, 250, 0, 64));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.3f), AMX_OK);
    CHECK_EQ_INT(dst.as.c.r, 129);
    CHECK_EQ_INT(dst.as.c.g, (250 * 180 + 10 * 76) >> 8); /* 178 */
    CHECK_EQ_INT(dst.as.c.b, (0 * 180 + 255 * 76) >> 8);  /* 75 */
    CHECK_EQ_INT(dst.as.c.a, (64 * 180 + 128 * 76) >> 8); /* 83 */
    /* f = 1: c = 256 keeps dst; f = 0 takes src. */
    dst = amx_value_rgba(rgba(1, 2, 3, 4));
    src = amx_value_rgba(rgba(250, 251, 252, 253));
    CHECK_RESULT(amx_value_blend(&dst, &src, 1.0f), AMX_OK);
    CHECK(dst.as.c.r == 1 && dst.as.c.g == 2 && dst.as.c.b == 3 && dst.as.c.a == 4);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.0f), AMX_OK);
    CHECK(dst.as.c.r == 250 && dst.as.c.g == 251 && dst.as.c.b == 252 && dst.as.c.a == 253);
    /* Equal channels of 255 stay 255 for every c. */
    for (int k = 0; k <= 64; k++) {
        amx_value w = amx_value_rgba(rgba(255, 255, 255, 255)), x = w;
        CHECK_RESULT(amx_value_blend(&w, &x, (float)k / 64.0f), AMX_OK);
        CHECK(w.as.c.r == 255 && w.as.c.a == 255);
    }
}

/* Quaternions equal as rotations: |dot| = 1. */
static double quat_rotation_distance(amx_quat a, amx_quat b)
{
    double d = (double)a.x * (double)b.x + (double)a.y * (double)b.y + (double)a.z * (double)b.z +
               (double)a.w * (double)b.w;
    return 1.0 - fabs(d);
}

static double quat_norm(amx_quat q)
{
    return sqrt((double)q.x * (double)q.x + (double)q.y * (double)q.y + (double)q.z * (double)q.z +
                (double)q.w * (double)q.w);
}

TEST(blend_quat_slerp_from_src_toward_dst)
{
    const double s45 = sin(PI_D / 4.0), c45 = cos(PI_D / 4.0);
    amx_quat rot_z90 = amx_quat_make(0.0f, 0.0f, (float)s45, (float)c45);
    /* f = 0.25 of dst (90 deg about Z) and 0.75 of src (identity): 22.5 deg about Z. */
    amx_value dst = amx_value_quat(rot_z90);
    amx_value src = amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.25f), AMX_OK);
    double half = (22.5 * PI_D / 180.0) / 2.0;
    CHECK_NEAR(quat_norm(dst.as.q), 1.0, 1e-6);
    CHECK_NEAR(fabsf(dst.as.q.z), sin(half), 1e-6);
    CHECK_NEAR(fabsf(dst.as.q.w), cos(half), 1e-6);
    CHECK_NEAR(quat_rotation_distance(dst.as.q, amx_quat_make(0.0f, 0.0f, (float)sin(half), (float)cos(half))), 0.0,
               1e-6);
    /* f = 1 gives dst, f = 0 gives src (as rotations). */
    dst = amx_value_quat(rot_z90);
    CHECK_RESULT(amx_value_blend(&dst, &src, 1.0f), AMX_OK);
    CHECK_NEAR(quat_rotation_distance(dst.as.q, rot_z90), 0.0, 1e-6);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.0f), AMX_OK);
    CHECK_NEAR(quat_rotation_distance(dst.as.q, src.as.q), 0.0, 1e-6);
}

TEST(blend_quat_shortest_arc_and_unit)
{
    const double s45 = sin(PI_D / 4.0), c45 = cos(PI_D / 4.0);
    /* -q90 is the same rotation as q90: the blend must still give 22.5 deg, not the long way. */
    amx_value dst = amx_value_quat(amx_quat_make(0.0f, 0.0f, (float)-s45, (float)-c45));
    amx_value src = amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.25f), AMX_OK);
    double half = (22.5 * PI_D / 180.0) / 2.0;
    CHECK_NEAR(quat_norm(dst.as.q), 1.0, 1e-6);
    CHECK_NEAR(quat_rotation_distance(dst.as.q, amx_quat_make(0.0f, 0.0f, (float)sin(half), (float)cos(half))), 0.0,
               1e-6);
    /* Non-unit inputs give a unit result: 2*q90 and 0.5*identity at f = 0.5 -> 45 deg about Z. */
    dst = amx_value_quat(amx_quat_make(0.0f, 0.0f, (float)(2.0 * s45), (float)(2.0 * c45)));
    src = amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.0f, 0.5f));
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    half = (45.0 * PI_D / 180.0) / 2.0;
    CHECK_NEAR(quat_norm(dst.as.q), 1.0, 1e-6);
    CHECK_NEAR(quat_rotation_distance(dst.as.q, amx_quat_make(0.0f, 0.0f, (float)sin(half), (float)cos(half))), 0.0,
               1e-6);
}

TEST(blend_bool_threshold)
{
    amx_value dst = amx_value_bool(false), src = amx_value_bool(true);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.49f), AMX_OK);
    CHECK(dst.as.b == true); /* f < 0.5: take src */
    dst = amx_value_bool(false);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK(dst.as.b == false); /* f = 0.5: keep */
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.51f), AMX_OK);
    CHECK(dst.as.b == false);
}

TEST(blend_string_threshold)
{
    amx_value dst = amx_value_string("held"), src = amx_value_string("incoming");
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.51f), AMX_OK);
    CHECK(strcmp(dst.as.s, "held") == 0);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.5f), AMX_OK);
    CHECK(strcmp(dst.as.s, "held") == 0);
    CHECK_RESULT(amx_value_blend(&dst, &src, 0.49f), AMX_OK);
    CHECK(strcmp(dst.as.s, "incoming") == 0);
}

/* ---- blend errors ---- */

TEST(blend_type_mismatch_every_pair)
{
    for (int a = 0; a < AMX_TYPE_COUNT; a++) {
        for (int b = 0; b < AMX_TYPE_COUNT; b++) {
            if (a == b)
                continue;
            amx_value dst = sample_of_type((amx_type)a);
            amx_value before = dst;
            amx_value src = sample_of_type((amx_type)b);
            CHECK_RESULT(amx_value_blend(&dst, &src, 0.25f), AMX_ERR_TYPE_MISMATCH);
            CHECK(amx_value_equal(&dst, &before));
            /* The type check comes first, even with a NaN factor. */
            CHECK_RESULT(amx_value_blend(&dst, &src, (float)NAN), AMX_ERR_TYPE_MISMATCH);
            CHECK(amx_value_equal(&dst, &before));
        }
    }
}

TEST(blend_nan_factor_every_type)
{
    for (int a = 0; a < AMX_TYPE_COUNT; a++) {
        amx_value dst = sample_of_type((amx_type)a);
        amx_value before = dst;
        amx_value src = sample_of_type((amx_type)a);
        CHECK_RESULT(amx_value_blend(&dst, &src, (float)NAN), AMX_ERR_NON_FINITE);
        CHECK(amx_value_equal(&dst, &before));
    }
    amx_value v = amx_value_float(1.0f);
    CHECK_RESULT(amx_value_blend(NULL, &v, 0.5f), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_value_blend(&v, NULL, 0.5f), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- equality ---- */

TEST(equal_by_type_and_content)
{
    amx_value a = amx_value_float(0.0f), b = amx_value_float(-0.0f);
    CHECK(!amx_value_equal(&a, &b)); /* bitwise */
    b = amx_value_float(0.0f);
    CHECK(amx_value_equal(&a, &b));
    amx_value n1 = amx_value_float((float)NAN), n2 = n1;
    CHECK(amx_value_equal(&n1, &n2)); /* same bits */
    amx_value i = amx_value_int(0);
    CHECK(!amx_value_equal(&a, &i)); /* types differ */
    char buf1[] = "walk", buf2[] = "walk";
    amx_value s1 = amx_value_string(buf1), s2 = amx_value_string(buf2);
    CHECK(amx_value_equal(&s1, &s2)); /* by content */
    s2 = amx_value_string("run");
    CHECK(!amx_value_equal(&s1, &s2));
    amx_value c1 = amx_value_rgba(rgba(1, 2, 3, 4)), c2 = amx_value_rgba(rgba(1, 2, 3, 5));
    CHECK(!amx_value_equal(&c1, &c2));
    amx_value q1 = amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f));
    amx_value q2 = amx_value_quat(amx_quat_make(0.0f, 0.0f, 0.0f, -1.0f));
    CHECK(!amx_value_equal(&q1, &q2)); /* same rotation, different value */
    amx_value v1 = amx_value_vec3(amx_vec3_make(1.0f, 2.0f, 3.0f)), v2 = v1;
    CHECK(amx_value_equal(&v1, &v2));
    v2.as.v3.z = 3.5f;
    CHECK(!amx_value_equal(&v1, &v2));
    amx_value t = amx_value_bool(true), f = amx_value_bool(false);
    CHECK(!amx_value_equal(&t, &f));
    CHECK(!amx_value_equal(NULL, &t));
}

/* ---- the seed's chained blend of three values ---- */

/* dest.affect(v0); dest.blend(v1, f0/(f0+f1)); dest.blend(v2, (f0+f1)/(f0+f1+f2)) */
static amx_value seed_blend3(const amx_value v[3], const float w[3])
{
    amx_value dest = v[0];
    CHECK_RESULT(amx_value_affect(&dest, &v[0]), AMX_OK);
    CHECK_RESULT(amx_value_blend(&dest, &v[1], w[0] / (w[0] + w[1])), AMX_OK);
    CHECK_RESULT(amx_value_blend(&dest, &v[2], (w[0] + w[1]) / (w[0] + w[1] + w[2])), AMX_OK);
    return dest;
}

TEST(seed_three_value_blend_float_is_weighted_mean)
{
    /* (1*1 + 2*4 + 3*10) / 6 = 39/6 = 6.5 */
    const amx_value v[3] = {amx_value_float(1.0f), amx_value_float(4.0f), amx_value_float(10.0f)};
    const float w[3] = {1.0f, 2.0f, 3.0f};
    amx_value r = seed_blend3(v, w);
    CHECK_NEAR(r.as.f, 6.5, 1e-5);
    /* (0.5*-2 + 0.25*6 + 0.25*0) / 1 = 0.5 */
    const amx_value u[3] = {amx_value_float(-2.0f), amx_value_float(6.0f), amx_value_float(0.0f)};
    const float wu[3] = {0.5f, 0.25f, 0.25f};
    r = seed_blend3(u, wu);
    CHECK_NEAR(r.as.f, 0.5, 1e-5);
}

TEST(seed_three_value_blend_vec3_is_weighted_mean)
{
    /* weights 1, 2, 3: x = (1 + 8 + 30)/6 = 6.5, y = (0 + 6 - 18)/6 = -2, z = (2 - 2 + 15)/6 = 2.5 */
    const amx_value v[3] = {amx_value_vec3(amx_vec3_make(1.0f, 0.0f, 2.0f)),
                            amx_value_vec3(amx_vec3_make(4.0f, 3.0f, -1.0f)),
                            amx_value_vec3(amx_vec3_make(10.0f, -6.0f, 5.0f))};
    const float w[3] = {1.0f, 2.0f, 3.0f};
    amx_value r = seed_blend3(v, w);
    CHECK_NEAR(r.as.v3.x, 6.5, 1e-5);
    CHECK_NEAR(r.as.v3.y, -2.0, 1e-5);
    CHECK_NEAR(r.as.v3.z, 2.5, 1e-5);
}

/* The winner of a non-blendable chain: the last value whose weight exceeds the sum of the earlier ones. */
static const char *seed_blend3_string(float w0, float w1, float w2)
{
    const amx_value v[3] = {amx_value_string("a"), amx_value_string("b"), amx_value_string("c")};
    const float w[3] = {w0, w1, w2};
    return seed_blend3(v, w).as.s;
}

TEST(seed_three_value_blend_string_and_bool_pick)
{
    CHECK(strcmp(seed_blend3_string(1.0f, 2.0f, 4.0f), "c") == 0); /* 2 > 1, 4 > 3 */
    CHECK(strcmp(seed_blend3_string(1.0f, 2.0f, 2.0f), "b") == 0); /* 2 > 1, 2 < 3 */
    CHECK(strcmp(seed_blend3_string(3.0f, 1.0f, 1.0f), "a") == 0); /* 1 < 3, 1 < 4 */
    CHECK(strcmp(seed_blend3_string(1.0f, 2.0f, 3.0f), "b") == 0); /* 3 == 3: tie keeps */
    CHECK(strcmp(seed_blend3_string(1.0f, 1.0f, 3.0f), "c") == 0); /* 1 == 1 keeps a, 3 > 2 */
    CHECK(strcmp(seed_blend3_string(1.0f, 1.0f, 1.0f), "a") == 0);
    const amx_value b[3] = {amx_value_bool(false), amx_value_bool(true), amx_value_bool(false)};
    const float wb1[3] = {1.0f, 2.0f, 2.5f}; /* true wins (2 > 1), then 2.5 < 3 keeps it */
    CHECK(seed_blend3(b, wb1).as.b == true);
    const float wb2[3] = {1.0f, 2.0f, 3.5f}; /* 3.5 > 3: the last false wins */
    CHECK(seed_blend3(b, wb2).as.b == false);
}

TEST_MAIN(TEST_ENTRY(type_names_and_blendability), TEST_ENTRY(constructors_set_type_and_value),
          TEST_ENTRY(affect_copies_same_type), TEST_ENTRY(affect_type_mismatch_leaves_dst),
          TEST_ENTRY(blend_float_hand_numbers), TEST_ENTRY(blend_clamps_f), TEST_ENTRY(blend_vec3_hand_numbers),
          TEST_ENTRY(blend_int_truncates_toward_zero), TEST_ENTRY(blend_int_equal_values_stay_exact),
          TEST_ENTRY(blend_rgba_fixed_point), TEST_ENTRY(blend_quat_slerp_from_src_toward_dst),
          TEST_ENTRY(blend_quat_shortest_arc_and_unit), TEST_ENTRY(blend_bool_threshold),
          TEST_ENTRY(blend_string_threshold), TEST_ENTRY(blend_type_mismatch_every_pair),
          TEST_ENTRY(blend_nan_factor_every_type), TEST_ENTRY(equal_by_type_and_content),
          TEST_ENTRY(seed_three_value_blend_float_is_weighted_mean),
          TEST_ENTRY(seed_three_value_blend_vec3_is_weighted_mean),
          TEST_ENTRY(seed_three_value_blend_string_and_bool_pick))
