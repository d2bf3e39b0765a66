/* Additive layers (additive.h, mixer.h, pose.h, playlist.h): making delta
 * animations (keys worked out by hand, every track kind checked between keys
 * against the source's own evaluation), additive mixer slots (weight 0
 * changes nothing, weight 1 on a base playing the reference reproduces the
 * source, weight 0.5 against hand-worked values), channel weights, channels
 * only additive slots animate, the fast pose path against the mixer, play
 * lists, and bad inputs.
 *
 * Tolerances (stated where used):
 * - VEC_TOL = 8 float roundings of the largest magnitude involved (8
 *   FLT_EPSILON |v|): the delta of a vector track and the base + delta sums
 *   are the same few float operations on shifted values (subtraction,
 *   interpolation, addition), each exact to half an ulp;
 * - ARC_TOL = 2e-6 rad on the unit 4-sphere for rotations: the delta keys
 *   c q are float products (a few 1e-7 each), then interpolated and
 *   renormalised in float; TCB tracks chain one normalisation per key;
 * - ints and colours exact at the times used (none falls on a .5 rounding
 *   boundary, where the shifted interpolation may round the other way). */
#include <float.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

#define VEC_TOL(m) (8.0 * (double)FLT_EPSILON * ((m) > 1.0 ? (m) : 1.0))
#define ARC_TOL 2e-6
#define PI 3.14159265358979323846

/* ---- independent quaternion arithmetic (double) ---- */

typedef struct dquat {
    double x, y, z, w;
} dquat;

static dquat dq(amx_quat q) { return (dquat){(double)q.x, (double)q.y, (double)q.z, (double)q.w}; }

static dquat dq_mul(dquat a, dquat b)
{
    return (dquat){a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                   a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

static dquat dq_conj(dquat q) { return (dquat){-q.x, -q.y, -q.z, q.w}; }

/* Rotation of `angle` radians about the unit axis (x, y, z). */
static dquat dq_axis(double x, double y, double z, double angle)
{
    double s = sin(angle / 2.0);
    return (dquat){x * s, y * s, z * s, cos(angle / 2.0)};
}

/* Arc angle between p and +-q on the 4-sphere (chord formula: accurate near
 * 0), plus how far p is from unit length. */
static double arc(dquat p, dquat q)
{
    double nq = sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    double np = sqrt(p.x * p.x + p.y * p.y + p.z * p.z + p.w * p.w);
    double d = p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w, sign = d < 0.0 ? -1.0 : 1.0;
    double cx = p.x / np - sign * q.x / nq, cy = p.y / np - sign * q.y / nq, cz = p.z / np - sign * q.z / nq,
           cw = p.w / np - sign * q.w / nq;
    double chord = sqrt(cx * cx + cy * cy + cz * cz + cw * cw);
    return 2.0 * asin(chord > 2.0 ? 1.0 : chord / 2.0) + fabs(np - 1.0);
}

static amx_quat fq(dquat q) { return amx_quat_make((float)q.x, (float)q.y, (float)q.z, (float)q.w); }

static double vec_diff(amx_vec3 a, amx_vec3 b)
{
    double dx = fabs((double)a.x - (double)b.x), dy = fabs((double)a.y - (double)b.y),
           dz = fabs((double)a.z - (double)b.z);
    return fmax(dx, fmax(dy, dz));
}

static double vec_mag(amx_vec3 a) { return fmax(fabs((double)a.x), fmax(fabs((double)a.y), fabs((double)a.z))); }

/* ---- tracks and animations ---- */

static const float times3[3] = {0.0f, 1.0f, 2.0f};

static amx_track *build(amx_track_desc *d)
{
    amx_track *t = NULL;
    amx_error e;
    amx_result r = amx_track_create(d, NULL, &t, &e);
    CHECK_MSG(r == AMX_OK, "track: %s (%s)", amx_result_name(r), r == AMX_OK ? "" : e.message);
    return t;
}

static amx_track_desc desc3(amx_track_kind kind, amx_type type)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = type;
    d.key_count = 3;
    d.times = times3;
    return d;
}

static amx_track *vec3_track(amx_track_kind kind, amx_vec3 a, amx_vec3 b, amx_vec3 c)
{
    amx_vec3 v[3] = {a, b, c};
    amx_track_desc d = desc3(kind, AMX_TYPE_VEC3);
    d.values.v3 = v;
    return build(&d);
}

static amx_track *quat_track(amx_track_kind kind, amx_quat a, amx_quat b, amx_quat c)
{
    amx_quat v[3] = {a, b, c};
    amx_track_desc d = desc3(kind, AMX_TYPE_QUAT);
    d.values.q = v;
    return build(&d);
}

static amx_track *const_value(amx_value v)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = v.type;
    d.key_count = 1;
    d.times = times3;
    switch (v.type) {
    case AMX_TYPE_FLOAT: d.values.f = &v.as.f; break;
    case AMX_TYPE_VEC3: d.values.v3 = &v.as.v3; break;
    case AMX_TYPE_QUAT: d.values.q = &v.as.q; break;
    case AMX_TYPE_INT: d.values.i = &v.as.i; break;
    case AMX_TYPE_RGBA: d.values.c = &v.as.c; break;
    case AMX_TYPE_BOOL: d.values.b = &v.as.b; break;
    case AMX_TYPE_STRING: d.values.s = &v.as.s; break;
    case AMX_TYPE_COUNT: break;
    }
    return build(&d);
}

static amx_animation *animation(const char *name, uint32_t n, const char *const *names, amx_track *const *tracks)
{
    amx_animation_desc d = {name, names, tracks, n, false, 0.0f};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&d, NULL, &a, NULL), AMX_OK);
    return a;
}

static amx_rgba rgba(int r, int g, int b, int a)
{
    amx_rgba c = {(uint8_t)r, (uint8_t)g, (uint8_t)b, (uint8_t)a};
    return c;
}

static amx_quat rz(double degrees) { return fq(dq_axis(0, 0, 1, degrees * PI / 180.0)); }

/* The source animation "walk" with every kind and type (names sorted below). */
#define WALK_TRACKS 15
static const char *const walk_names[WALK_TRACKS] = {
    "Arm.rotquat",  "Arm.scale",   "Hips.pos",   "Hips.rotquat", "Hips.scale",
    "Leg.rotquat",  "Spine.pos",   "Spine.rotquat", "events",     "fx.alpha",
    "fx.color",     "fx.count",    "fx.gain",    "fx.visible",   "Leg.scale"};

static amx_track *walk_track(uint32_t i)
{
    amx_track_desc d;
    switch (i) {
    case 0: /* smooth Bezier rotation (squad, no tangents) */
        return quat_track(AMX_TRACK_KIND_BEZIER, fq(dq_axis(1, 0, 0, 0.4)), fq(dq_axis(0, 1, 0, 1.2)),
                          fq(dq_axis(0, 0.6, 0.8, -0.7)));
    case 1: { /* TCB scale with parameters */
        static const amx_vec3 v[3] = {{2.0f, 0.5f, 4.0f}, {3.0f, 1.0f, 2.0f}, {1.0f, 2.0f, 8.0f}};
        static const amx_tcb tcb[3] = {{0.3f, 0, 0, 0, 0.2f}, {0, -0.4f, 0.5f, 0.1f, 0}, {0, 0, 0, 0, 0}};
        d = desc3(AMX_TRACK_KIND_TCB, AMX_TYPE_VEC3);
        d.values.v3 = v;
        d.tcb = tcb;
        return build(&d);
    }
    case 2:
        return vec3_track(AMX_TRACK_KIND_LINEAR, amx_vec3_make(1, 2, 3), amx_vec3_make(4, 6, 8),
                          amx_vec3_make(1, 0, -1));
    case 3: return quat_track(AMX_TRACK_KIND_LINEAR, rz(20), rz(110), rz(-40));
    case 4:
        return vec3_track(AMX_TRACK_KIND_LINEAR, amx_vec3_make(2, 4, 0.5f), amx_vec3_make(4, 1, 1),
                          amx_vec3_make(1, 4, 2));
    case 5: { /* Bezier rotation with tangents, looping */
        static const float tin[12] = {0.1f, 0, 0, 0, 0, 0.2f, 0, -0.1f, 0, 0, 0.3f, 0};
        static const float tout[12] = {0.1f, 0, 0, 0, 0, -0.2f, 0.1f, 0, 0.2f, 0, 0, 0};
        amx_quat v[3] = {fq(dq_axis(1, 0, 0, 0.3)), fq(dq_axis(0, 0, 1, 0.9)), fq(dq_axis(0, 1, 0, -0.5))};
        d = desc3(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT);
        d.values.q = v;
        d.in_tangents = tin;
        d.out_tangents = tout;
        d.loop = true;
        return build(&d);
    }
    case 6: { /* Bezier vector with tangents and a step key */
        static const amx_vec3 v[3] = {{0, 1, 2}, {3, -1, 0.5f}, {-2, 0, 1}};
        static const float tin[9] = {0, 0, 0, 1, 2, -1, 0.5f, 0, 0};
        static const float tout[9] = {2, 0, 1, -1, 0, 0, 0, 0, 0};
        static const bool step[3] = {false, false, true};
        d = desc3(AMX_TRACK_KIND_BEZIER, AMX_TYPE_VEC3);
        d.values.v3 = v;
        d.in_tangents = tin;
        d.out_tangents = tout;
        d.step = step;
        return build(&d);
    }
    case 7: { /* TCB rotation, world axes, a multi-turn key */
        static const amx_angle_axis aa[3] = {{{0, 1, 0}, 0.3f}, {{1, 0, 0}, 0.5f}, {{0, 0, 1}, 7.0f}};
        d = desc3(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT);
        d.values.aa = aa;
        return build(&d);
    }
    case 8: {
        static const char *const s[3] = {"left", "right", "left"};
        d = desc3(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING);
        d.values.s = s;
        return build(&d);
    }
    case 9: {
        static const float f[3] = {0.5f, 2.0f, -1.0f};
        d = desc3(AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT);
        d.values.f = f;
        return build(&d);
    }
    case 10: {
        amx_rgba c[3] = {rgba(100, 100, 100, 255), rgba(150, 49, 227, 127), rgba(0, 180, 100, 255)};
        d = desc3(AMX_TRACK_KIND_LINEAR, AMX_TYPE_RGBA);
        d.values.c = c;
        return build(&d);
    }
    case 11: {
        static const int32_t v[3] = {10, 25, -3};
        d = desc3(AMX_TRACK_KIND_LINEAR, AMX_TYPE_INT);
        d.values.i = v;
        return build(&d);
    }
    case 12: {
        amx_track *t = NULL;
        amx_value v = amx_value_float(0.75f);
        CHECK_RESULT(amx_track_create_default(&v, NULL, &t), AMX_OK);
        return t;
    }
    case 13: {
        static const bool b[3] = {true, false, true};
        d = desc3(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_BOOL);
        d.values.b = b;
        return build(&d);
    }
    default: /* a scale that does not start at 1 on every axis, CONSTANT */
        return vec3_track(AMX_TRACK_KIND_CONSTANT, amx_vec3_make(0.5f, 1, 2), amx_vec3_make(1, 1, 1),
                          amx_vec3_make(2, 2, 2));
    }
}

static amx_animation *walk_animation(const char *name)
{
    amx_track *tracks[WALK_TRACKS];
    for (uint32_t i = 0; i < WALK_TRACKS; i++)
        tracks[i] = walk_track(i);
    return animation(name, WALK_TRACKS, walk_names, tracks);
}

static amx_animation *make_additive(const amx_animation *src, const amx_animation *ref, bool has_time, float time)
{
    amx_additive_desc d;
    memset(&d, 0, sizeof d);
    d.source = src;
    d.reference = ref;
    d.has_reference_time = has_time;
    d.reference_time = time;
    amx_animation *out = NULL;
    amx_error e;
    amx_result r = amx_additive_animation(&d, NULL, &out, &e);
    CHECK_MSG(r == AMX_OK, "amx_additive_animation: %s (%s)", amx_result_name(r), r == AMX_OK ? "" : e.message);
    return out;
}

static const amx_track *track_of(const amx_animation *a, const char *name)
{
    uint32_t index = 0;
    CHECK_RESULT(amx_animation_find_track(a, name, &index), AMX_OK);
    return amx_animation_track(a, index);
}

static amx_value value_at(const amx_animation *a, const char *name, float t)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    CHECK_RESULT(amx_track_eval(track_of(a, name), t, NULL, &v), AMX_OK);
    return v;
}

/* ---- the channel rule ---- */

TEST(delta_op_rule)
{
    CHECK_EQ_INT(amx_delta_op_of("scale", AMX_TYPE_VEC3), AMX_DELTA_OP_MULTIPLY);
    CHECK_EQ_INT(amx_delta_op_of("Hips.scale", AMX_TYPE_VEC3), AMX_DELTA_OP_MULTIPLY);
    CHECK_EQ_INT(amx_delta_op_of("char.Hips.scale", AMX_TYPE_VEC3), AMX_DELTA_OP_MULTIPLY);
    CHECK_EQ_INT(amx_delta_op_of("Hips.rescale", AMX_TYPE_VEC3), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of("node_scale", AMX_TYPE_VEC3), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of("Hips.scale.x", AMX_TYPE_VEC3), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of("Hips.scale", AMX_TYPE_FLOAT), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of("Hips.pos", AMX_TYPE_VEC3), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of(NULL, AMX_TYPE_VEC3), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_delta_op_of("scale", AMX_TYPE_COUNT), AMX_DELTA_OP_ADD);
}

/* ---- making additive animations ---- */

static bool vec3_is(amx_vec3 v, float x, float y, float z) { return v.x == x && v.y == y && v.z == z; }

/* Keys of the delta tracks, worked out by hand from the source keys and the
 * reference (the source at its begin, t = 0). */
TEST(make_delta_keys)
{
    amx_animation *walk = walk_animation("walk");
    amx_animation *add = make_additive(walk, NULL, false, 0.0f);
    CHECK(strcmp(amx_animation_name(add), "walk_additive") == 0);
    CHECK_EQ_INT(amx_animation_track_count(add), WALK_TRACKS);
    CHECK(amx_animation_begin(add) == amx_animation_begin(walk) && amx_animation_end(add) == amx_animation_end(walk));
    amx_track_desc d;
    /* positions: v - (1, 2, 3) */
    amx_track_get_desc(track_of(add, "Hips.pos"), &d);
    CHECK(d.kind == AMX_TRACK_KIND_LINEAR && d.key_count == 3 && d.times[1] == 1.0f && d.times[2] == 2.0f);
    CHECK(vec3_is(d.values.v3[0], 0, 0, 0) && vec3_is(d.values.v3[1], 3, 4, 5) && vec3_is(d.values.v3[2], 0, -2, -4));
    /* scales: v / (2, 4, 0.5), powers of two so exact */
    amx_track_get_desc(track_of(add, "Hips.scale"), &d);
    CHECK(vec3_is(d.values.v3[0], 1, 1, 1) && vec3_is(d.values.v3[1], 2, 0.25f, 2) &&
          vec3_is(d.values.v3[2], 0.5f, 1, 4));
    /* rotations about z of 20, 110, -40 degrees: deltas of 0, 90, -60 degrees */
    amx_track_get_desc(track_of(add, "Hips.rotquat"), &d);
    const double expected[3] = {0.0, 90.0, -60.0};
    for (int k = 0; k < 3; k++)
        CHECK_NEAR(arc(dq(d.values.q[k]), dq_axis(0, 0, 1, expected[k] * PI / 180.0)), 0.0, ARC_TOL);
    /* ints: v - 10 */
    amx_track_get_desc(track_of(add, "fx.count"), &d);
    CHECK(d.values.i[0] == 0 && d.values.i[1] == 15 && d.values.i[2] == -13);
    /* colours: v - (100, 100, 100, 255) + 128 */
    amx_track_get_desc(track_of(add, "fx.color"), &d);
    const amx_rgba c1 = d.values.c[1], c2 = d.values.c[2];
    CHECK(d.values.c[0].r == 128 && d.values.c[0].g == 128 && d.values.c[0].b == 128 && d.values.c[0].a == 128);
    CHECK(c1.r == 178 && c1.g == 77 && c1.b == 255 && c1.a == 0);
    CHECK(c2.r == 28 && c2.g == 208 && c2.b == 128 && c2.a == 128);
    /* a default track: 0.75 - 0.75 */
    amx_track_get_desc(track_of(add, "fx.gain"), &d);
    CHECK(d.kind == AMX_TRACK_KIND_DEFAULT && d.default_value.as.f == 0.0f);
    /* bool and string tracks copied */
    amx_track_get_desc(track_of(add, "events"), &d);
    CHECK(d.key_count == 3 && strcmp(d.values.s[1], "right") == 0);
    amx_track_get_desc(track_of(add, "fx.visible"), &d);
    CHECK(d.key_count == 3 && d.values.b[0] && !d.values.b[1] && d.values.b[2]);
    /* the looping Bezier rotation stays looping */
    CHECK(amx_track_loops(track_of(add, "Leg.rotquat")));
    amx_animation_free(add);
    amx_animation_free(walk);
}

/* Between keys too, for every kind: delta(t) = source(t) (-) reference, the
 * expectation from the source track's own evaluation and double arithmetic. */
static void check_deltas_everywhere(const amx_animation *src, const amx_animation *ref, float ref_time,
                                    const amx_animation *add, double *worst_vec, double *worst_arc)
{
    for (uint32_t i = 0; i < amx_animation_track_count(src); i++) {
        const char *name = amx_animation_track_name(src, i);
        amx_value r = value_at(ref, name, ref_time);
        for (int k = 0; k <= 40; k++) {
            float t = -0.2f + 0.06f * (float)k;
            amx_value s = value_at(src, name, t), d = value_at(add, name, t);
            CHECK(d.type == s.type);
            if (s.type == AMX_TYPE_VEC3 && amx_delta_op_of(name, s.type) == AMX_DELTA_OP_MULTIPLY) {
                amx_vec3 e = {s.as.v3.x / r.as.v3.x, s.as.v3.y / r.as.v3.y, s.as.v3.z / r.as.v3.z};
                double err = vec_diff(d.as.v3, e) / VEC_TOL(vec_mag(e));
                *worst_vec = fmax(*worst_vec, err);
                CHECK_MSG(err <= 1.0, "%s at %g: scale ratio off by %g tolerances", name, (double)t, err);
            } else if (s.type == AMX_TYPE_VEC3) {
                amx_vec3 e = amx_vec3_sub(s.as.v3, r.as.v3);
                double err = vec_diff(d.as.v3, e) / VEC_TOL(fmax(vec_mag(s.as.v3), vec_mag(r.as.v3)));
                *worst_vec = fmax(*worst_vec, err);
                CHECK_MSG(err <= 1.0, "%s at %g: delta off by %g tolerances", name, (double)t, err);
            } else if (s.type == AMX_TYPE_FLOAT) {
                double e = (double)s.as.f - (double)r.as.f;
                double err = fabs((double)d.as.f - e) / VEC_TOL(fmax(fabs((double)s.as.f), fabs((double)r.as.f)));
                *worst_vec = fmax(*worst_vec, err);
                CHECK_MSG(err <= 1.0, "%s at %g: delta off by %g tolerances", name, (double)t, err);
            } else if (s.type == AMX_TYPE_QUAT) {
                double e = arc(dq(d.as.q), dq_mul(dq_conj(dq(r.as.q)), dq(s.as.q)));
                *worst_arc = fmax(*worst_arc, e);
                CHECK_MSG(e <= ARC_TOL, "%s at %g: delta rotation off by %g rad", name, (double)t, e);
            } else if (s.type == AMX_TYPE_BOOL || s.type == AMX_TYPE_STRING) {
                CHECK(amx_value_equal(&s, &d));
            }
        }
    }
}

TEST(make_deltas_between_keys)
{
    amx_animation *walk = walk_animation("walk");
    double worst_vec = 0.0, worst_arc = 0.0;
    /* own first frame, own pose at another time (a looping track wraps), another animation */
    amx_animation *add = make_additive(walk, NULL, false, 0.0f);
    check_deltas_everywhere(walk, walk, 0.0f, add, &worst_vec, &worst_arc);
    amx_animation_free(add);
    add = make_additive(walk, NULL, true, 1.3f);
    check_deltas_everywhere(walk, walk, 1.3f, add, &worst_vec, &worst_arc);
    amx_animation_free(add);
    amx_animation *ref = walk_animation("idle");
    add = make_additive(walk, ref, true, 0.55f);
    check_deltas_everywhere(walk, ref, 0.55f, add, &worst_vec, &worst_arc);
    amx_animation_free(add);
    printf("delta tracks vs source: worst vector error %.3g of the tolerance, worst arc %.3g rad\n", worst_vec,
           worst_arc);
    amx_animation_free(ref);
    amx_animation_free(walk);
}

/* An explicit name, the minimum end time, a listed multiplicative channel. */
TEST(make_options)
{
    amx_track *tracks[2] = {vec3_track(AMX_TRACK_KIND_LINEAR, amx_vec3_make(2, 2, 2), amx_vec3_make(4, 1, 6),
                                       amx_vec3_make(1, 1, 1)),
                            vec3_track(AMX_TRACK_KIND_LINEAR, amx_vec3_make(2, 2, 2), amx_vec3_make(4, 1, 6),
                                       amx_vec3_make(1, 1, 1))};
    const char *names[2] = {"fx.size", "fx.offset"};
    amx_animation_desc ad = {"grow", names, tracks, 2, true, 5.0f};
    amx_animation *src = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &src, NULL), AMX_OK);
    static const char *const mult[2] = {"fx.size", "not.a.track"};
    amx_additive_desc d;
    memset(&d, 0, sizeof d);
    d.source = src;
    d.multiplicative = mult;
    d.multiplicative_count = 2;
    d.name = "grow delta";
    amx_animation *add = NULL;
    CHECK_RESULT(amx_additive_animation(&d, NULL, &add, NULL), AMX_OK);
    CHECK(strcmp(amx_animation_name(add), "grow delta") == 0);
    float min_end = 0.0f;
    CHECK(amx_animation_min_end_time(add, &min_end) && min_end == 5.0f);
    amx_track_desc td;
    amx_track_get_desc(track_of(add, "fx.size"), &td);
    CHECK(vec3_is(td.values.v3[1], 2, 0.5f, 3)); /* ratio */
    amx_track_get_desc(track_of(add, "fx.offset"), &td);
    CHECK(vec3_is(td.values.v3[1], 2, -1, 4)); /* difference */
    amx_animation_free(add);
    amx_animation_free(src);
}

/* ---- additive mixer slots ---- */

#define RIG_MAX 32

/* A mixer driving one value per channel of a set, with library default tracks
 * as rest values (vectors 0, scales 1, identity, 0, "", false). */
typedef struct rig {
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_value values[RIG_MAX];
    amx_track *rests[RIG_MAX];
    uint32_t count;
} rig;

static amx_value rest_value(const char *name, amx_type type)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    v.type = type;
    if (type == AMX_TYPE_QUAT)
        v.as.q = amx_quat_identity();
    else if (type == AMX_TYPE_STRING)
        v.as.s = "";
    else if (type == AMX_TYPE_VEC3 && amx_delta_op_of(name, type) == AMX_DELTA_OP_MULTIPLY)
        v.as.v3 = amx_vec3_make(1, 1, 1);
    return v;
}

static void rig_open(rig *r, amx_animation *const *anims, uint32_t n, uint32_t flags)
{
    memset(r, 0, sizeof *r);
    amx_animation_set_desc sd = {anims, n, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &r->set, NULL), AMX_OK);
    amx_mixer_desc md = {r->set, AMX_QUAT_BLEND_WEIGHTED_SUM, flags};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &r->mixer), AMX_OK);
    r->count = amx_animation_set_channel_count(r->set);
    CHECK(r->count <= RIG_MAX);
    for (uint32_t c = 0; c < r->count && c < RIG_MAX; c++) {
        const char *name = amx_animation_set_channel_name(r->set, c);
        amx_value rest = rest_value(name, amx_animation_set_channel_type(r->set, c));
        CHECK_RESULT(amx_track_create_default(&rest, NULL, &r->rests[c]), AMX_OK);
        r->values[c].type = rest.type;
        amx_channel_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.name = name;
        cd.value = &r->values[c];
        cd.default_track = r->rests[c];
        uint32_t id = 0;
        CHECK_RESULT(amx_mixer_add_channel(r->mixer, &cd, &id), AMX_OK);
        CHECK(id == c);
    }
}

static void rig_close(rig *r)
{
    amx_mixer_free(r->mixer);
    amx_animation_set_free(r->set);
    for (uint32_t c = 0; c < r->count && c < RIG_MAX; c++)
        amx_track_free(r->rests[c]);
}

static uint32_t rig_channel(const rig *r, const char *name)
{
    uint32_t c = 0;
    CHECK_RESULT(amx_animation_set_find_channel(r->set, name, &c), AMX_OK);
    return c < RIG_MAX ? c : 0;
}

static const amx_value *rig_value(const rig *r, const char *name) { return &r->values[rig_channel(r, name)]; }

static void play(rig *r, uint32_t slot, uint32_t anim, float time, float weight, bool additive)
{
    CHECK_RESULT(amx_mixer_set_slot_animation(r->mixer, slot, anim), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(r->mixer, slot, time), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(r->mixer, slot, weight), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_additive(r->mixer, slot, additive), AMX_OK);
}

/* The set {walk, walk_additive (reference: walk at ref_time), run}. */
static void walk_rig(rig *r, float ref_time, uint32_t flags)
{
    amx_animation *walk = walk_animation("walk");
    amx_animation *anims[3] = {walk, make_additive(walk, NULL, true, ref_time), walk_animation("run")};
    rig_open(r, anims, 3, flags);
}

TEST(mixer_weight_zero_changes_nothing)
{
    rig a, b;
    walk_rig(&a, 0.0f, 0u);
    walk_rig(&b, 0.0f, 0u);
    CHECK_EQ_INT(amx_mixer_channel_delta_op(a.mixer, rig_channel(&a, "Hips.scale")), AMX_DELTA_OP_MULTIPLY);
    CHECK_EQ_INT(amx_mixer_channel_delta_op(a.mixer, rig_channel(&a, "Hips.pos")), AMX_DELTA_OP_ADD);
    CHECK_EQ_INT(amx_mixer_channel_delta_op(a.mixer, 999), AMX_DELTA_OP_AUTO);
    int differ = 0;
    for (int k = 0; k < 25; k++) {
        float t = 0.083f * (float)k;
        play(&a, 0, 0, t, 0.7f, false);
        play(&a, 2, 2, 2.0f - t, 0.3f, false);
        play(&b, 0, 0, t, 0.7f, false);
        play(&b, 2, 2, 2.0f - t, 0.3f, false);
        /* b: an additive slot of weight 0 (inactive), then one with every channel weight 0 */
        play(&b, 1, 1, t * 0.5f, 0.0f, true);
        play(&b, 3, 1, t, 1.0f, true);
        for (uint32_t c = 0; c < b.count; c++)
            CHECK_RESULT(amx_mixer_set_channel_weight(b.mixer, 3, c, 0.0f), AMX_OK);
        amx_mixer_eval(a.mixer, AMX_EVAL_ALL);
        amx_mixer_eval(b.mixer, AMX_EVAL_ALL);
        for (uint32_t c = 0; c < a.count; c++)
            differ += !amx_value_equal(&a.values[c], &b.values[c]);
    }
    CHECK_EQ_INT(differ, 0);
    rig_close(&a);
    rig_close(&b);
}

/* A base slot playing the reference pose (walk at the reference time) and the
 * additive slot at weight 1 give the source at the additive slot's time. */
static void check_reproduces(float ref_time)
{
    rig r;
    walk_rig(&r, ref_time, 0u);
    const amx_animation *walk = amx_animation_set_animation(r.set, 0);
    double worst_vec = 0.0, worst_arc = 0.0;
    static const float times[6] = {0.0f, 0.37f, 0.81f, 1.0f, 1.43f, 1.96f};
    for (int k = 0; k < 6; k++) {
        float t = times[k];
        play(&r, 0, 0, ref_time, 0.8f, false);
        play(&r, 1, 1, t, 1.0f, true);
        amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
        for (uint32_t i = 0; i < amx_animation_track_count(walk); i++) {
            const char *name = amx_animation_track_name(walk, i);
            amx_value s = value_at(walk, name, t), base = value_at(walk, name, ref_time);
            const amx_value *v = rig_value(&r, name);
            switch (s.type) {
            case AMX_TYPE_VEC3: {
                double m = fmax(vec_mag(s.as.v3), vec_mag(base.as.v3));
                double e = vec_diff(v->as.v3, s.as.v3) / VEC_TOL(m);
                worst_vec = fmax(worst_vec, e);
                CHECK_MSG(e <= 1.0, "%s at %g (ref %g): %g tolerances", name, (double)t, (double)ref_time, e);
                break;
            }
            case AMX_TYPE_FLOAT: {
                double m = fmax(fabs((double)s.as.f), fabs((double)base.as.f));
                double e = fabs((double)v->as.f - (double)s.as.f) / VEC_TOL(m);
                worst_vec = fmax(worst_vec, e);
                CHECK_MSG(e <= 1.0, "%s at %g: %g tolerances", name, (double)t, e);
                break;
            }
            case AMX_TYPE_QUAT: {
                double e = arc(dq(v->as.q), dq(s.as.q));
                worst_arc = fmax(worst_arc, e);
                CHECK_MSG(e <= ARC_TOL, "%s at %g (ref %g): %g rad", name, (double)t, (double)ref_time, e);
                break;
            }
            case AMX_TYPE_INT: CHECK_EQ_INT(v->as.i, s.as.i); break;
            case AMX_TYPE_RGBA:
                CHECK_MSG(memcmp(&v->as.c, &s.as.c, sizeof s.as.c) == 0, "%s at %g: (%d %d %d %d) vs (%d %d %d %d)",
                          name, (double)t, v->as.c.r, v->as.c.g, v->as.c.b, v->as.c.a, s.as.c.r, s.as.c.g,
                          s.as.c.b, s.as.c.a);
                break;
            case AMX_TYPE_BOOL:
            case AMX_TYPE_STRING: /* additive slots ignore them: the base's value */
                CHECK(amx_value_equal(v, &base));
                break;
            case AMX_TYPE_COUNT: break;
            }
        }
    }
    printf("weight 1 on the reference (t_ref %g): worst vector error %.3g of the tolerance, worst arc %.3g rad\n",
           (double)ref_time, worst_vec, worst_arc);
    rig_close(&r);
}

TEST(mixer_weight_one_reproduces_source)
{
    check_reproduces(0.0f);
    check_reproduces(1.25f);
}

/* Hand-built animations of CONSTANT tracks: "base" and the delta "layer". */
#define HAND_TRACKS 6
static const char *const hand_names[HAND_TRACKS] = {"b.pos", "b.rotquat", "b.scale", "fx.count", "fx.color",
                                                    "fx.visible"};

static amx_animation *hand_animation(const char *name, const amx_value *values)
{
    amx_track *tracks[HAND_TRACKS];
    for (uint32_t i = 0; i < HAND_TRACKS; i++)
        tracks[i] = const_value(values[i]);
    return animation(name, HAND_TRACKS, hand_names, tracks);
}

static void hand_rig(rig *r, uint32_t flags)
{
    const amx_value base[HAND_TRACKS] = {amx_value_vec3(amx_vec3_make(1, 2, 3)),
                                         amx_value_quat(fq(dq_axis(1, 0, 0, PI / 6.0))),
                                         amx_value_vec3(amx_vec3_make(2, 2, 2)), amx_value_int(10),
                                         amx_value_rgba(rgba(100, 100, 100, 255)), amx_value_bool(true)};
    /* deltas: (2, -4, 6), 90 degrees about z, ratio (3, 0.5, 1), +5, (+50, -51, 0, -128) biased, false */
    const amx_value layer[HAND_TRACKS] = {amx_value_vec3(amx_vec3_make(2, -4, 6)),
                                          amx_value_quat(fq(dq_axis(0, 0, 1, PI / 2.0))),
                                          amx_value_vec3(amx_vec3_make(3, 0.5f, 1)), amx_value_int(5),
                                          amx_value_rgba(rgba(178, 77, 128, 0)), amx_value_bool(false)};
    amx_animation *anims[2] = {hand_animation("base", base), hand_animation("layer", layer)};
    rig_open(r, anims, 2, flags);
}

/* Weight 0.5, against values worked out by hand. */
TEST(mixer_half_weight_by_hand)
{
    rig r;
    hand_rig(&r, 0u);
    play(&r, 0, 0, 0.0f, 1.0f, false);
    play(&r, 1, 1, 0.0f, 0.5f, true);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    /* (1, 2, 3) + 0.5 (2, -4, 6) */
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 2, 0, 6));
    /* 2 (1 + 0.5 (3 - 1)), 2 (1 + 0.5 (0.5 - 1)), 2 (1 + 0.5 (1 - 1)) */
    CHECK(vec3_is(rig_value(&r, "b.scale")->as.v3, 4, 1.5f, 2));
    /* Rx(30) Rz(45): (sin 15 cos 22.5, -sin 15 sin 22.5, cos 15 sin 22.5, cos 15 cos 22.5) */
    double s15 = sin(PI / 12.0), c15 = cos(PI / 12.0), s22 = sin(PI / 8.0), c22 = cos(PI / 8.0);
    dquat expected = {s15 * c22, -s15 * s22, c15 * s22, c15 * c22};
    CHECK_NEAR(arc(dq(rig_value(&r, "b.rotquat")->as.q), expected), 0.0, ARC_TOL);
    /* floor(10 + 2.5 + 0.5) */
    CHECK_EQ_INT(rig_value(&r, "fx.count")->as.i, 13);
    /* 100 + 25, floor(100 - 25.5 + 0.5), 100, floor(255 - 64 + 0.5) */
    amx_rgba c = rig_value(&r, "fx.color")->as.c;
    CHECK(c.r == 125 && c.g == 75 && c.b == 100 && c.a == 191);
    /* bool: the base's value */
    CHECK(rig_value(&r, "fx.visible")->as.b);
    /* Weight 2 extrapolates: 180 degrees about z on top of Rx(30); int 20; red 200, green
     * 100 - 102 and alpha 255 - 256 clamped to 0. */
    play(&r, 1, 1, 0.0f, 2.0f, true);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(arc(dq(rig_value(&r, "b.rotquat")->as.q), dq_mul(dq_axis(1, 0, 0, PI / 6.0), dq_axis(0, 0, 1, PI))),
               0.0, ARC_TOL);
    CHECK_EQ_INT(rig_value(&r, "fx.count")->as.i, 20);
    c = rig_value(&r, "fx.color")->as.c;
    CHECK(c.r == 200 && c.g == 0 && c.b == 100 && c.a == 0);
    rig_close(&r);
}

/* Channel weights scale the delta exactly as the slot weight does (b is their
 * product), per channel: a channel weight of 0 leaves the base value. */
TEST(mixer_channel_weights)
{
    rig a, b;
    hand_rig(&a, 0u);
    hand_rig(&b, 0u);
    play(&a, 0, 0, 0.0f, 1.0f, false);
    play(&a, 1, 1, 0.0f, 0.25f, true);
    play(&b, 0, 0, 0.0f, 1.0f, false);
    play(&b, 1, 1, 0.0f, 0.5f, true);
    for (uint32_t c = 0; c < b.count; c++)
        CHECK_RESULT(amx_mixer_set_channel_weight(b.mixer, 1, c, 0.5f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_channel_weight(b.mixer, 1, rig_channel(&b, "b.scale"), 0.0f), AMX_OK);
    amx_mixer_eval(a.mixer, AMX_EVAL_ALL);
    amx_mixer_eval(b.mixer, AMX_EVAL_ALL);
    for (uint32_t c = 0; c < a.count; c++) {
        const char *name = amx_animation_set_channel_name(a.set, c);
        if (strcmp(name, "b.scale") != 0)
            CHECK_MSG(amx_value_equal(&a.values[c], &b.values[c]), "%s: 0.25 x 1 differs from 0.5 x 0.5", name);
    }
    CHECK(vec3_is(rig_value(&b, "b.scale")->as.v3, 2, 2, 2));
    /* 0.25 by hand: (1, 2, 3) + 0.25 (2, -4, 6) */
    CHECK(vec3_is(rig_value(&a, "b.pos")->as.v3, 1.5f, 1, 4.5f));
    rig_close(&a);
    rig_close(&b);
}

/* Two additive slots apply in slot order: q = base dq1^b1 dq2^b2. */
TEST(mixer_additive_order)
{
    amx_value base[HAND_TRACKS] = {amx_value_vec3(amx_vec3_make(0, 0, 0)), amx_value_quat(amx_quat_identity()),
                                   amx_value_vec3(amx_vec3_make(1, 1, 1)), amx_value_int(0),
                                   amx_value_rgba(rgba(0, 0, 0, 0)), amx_value_bool(false)};
    amx_value l1[HAND_TRACKS], l2[HAND_TRACKS];
    memcpy(l1, base, sizeof l1);
    memcpy(l2, base, sizeof l2);
    l1[1] = amx_value_quat(fq(dq_axis(1, 0, 0, PI / 2.0)));
    l2[1] = amx_value_quat(fq(dq_axis(0, 1, 0, PI / 2.0)));
    l1[4] = l2[4] = amx_value_rgba(rgba(128, 128, 128, 128));
    amx_animation *anims[3] = {hand_animation("base", base), hand_animation("x90", l1), hand_animation("y90", l2)};
    rig r;
    rig_open(&r, anims, 3, 0u);
    play(&r, 0, 0, 0.0f, 1.0f, false);
    play(&r, 3, 1, 0.0f, 1.0f, true);
    play(&r, 5, 2, 0.0f, 0.5f, true);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    dquat expected = dq_mul(dq_axis(1, 0, 0, PI / 2.0), dq_axis(0, 1, 0, PI / 4.0));
    CHECK_NEAR(arc(dq(rig_value(&r, "b.rotquat")->as.q), expected), 0.0, ARC_TOL);
    /* swapped slots: the other order */
    play(&r, 3, 2, 0.0f, 0.5f, true);
    play(&r, 5, 1, 0.0f, 1.0f, true);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    expected = dq_mul(dq_axis(0, 1, 0, PI / 4.0), dq_axis(1, 0, 0, PI / 2.0));
    CHECK_NEAR(arc(dq(rig_value(&r, "b.rotquat")->as.q), expected), 0.0, ARC_TOL);
    rig_close(&r);
}

/* A channel only additive slots animate starts from its default value; with
 * no normal slot at all every channel does; additive slots do not count in
 * AMX_MIXER_FILL_REST. */
TEST(mixer_additive_only_channels)
{
    amx_track *tracks[2] = {const_value(amx_value_vec3(amx_vec3_make(1, 1, 1))),
                            const_value(amx_value_vec3(amx_vec3_make(5, 5, 5)))};
    const char *names[2] = {"b.pos", "fx.offset"};
    amx_animation *layer = animation("layer", 2, names, tracks);
    amx_track *base_tracks[1] = {const_value(amx_value_vec3(amx_vec3_make(4, 4, 4)))};
    amx_animation *base = animation("base", 1, names, base_tracks);
    amx_animation *anims[2] = {base, layer};
    rig r;
    rig_open(&r, anims, 2, AMX_MIXER_FILL_REST);
    /* only the additive slot: rest (0) + 0.5 delta */
    play(&r, 1, 1, 0.0f, 0.5f, true);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 0.5f, 0.5f, 0.5f));
    CHECK(vec3_is(rig_value(&r, "fx.offset")->as.v3, 2.5f, 2.5f, 2.5f));
    /* a normal slot of weight 0.5 on b.pos: FILL_REST blends rest in with 1 - 0.5
     * (the additive 0.5 does not fill the sum), then the delta */
    play(&r, 0, 0, 0.0f, 0.5f, false);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 2.5f, 2.5f, 2.5f));
    /* fx.offset: the base lacks it, so it contributes its rest value */
    CHECK(vec3_is(rig_value(&r, "fx.offset")->as.v3, 2.5f, 2.5f, 2.5f));
    /* the additive slot emptied: b.pos = 0.5 * 4 + 0.5 * 0, fx.offset leaves the lists (reset to rest) */
    CHECK_RESULT(amx_mixer_empty_slot(r.mixer, 1), AMX_OK);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 2, 2, 2));
    CHECK(vec3_is(rig_value(&r, "fx.offset")->as.v3, 0, 0, 0));
    CHECK(amx_mixer_slot_additive(r.mixer, 1)); /* the flag stays with the slot */
    rig_close(&r);
}

/* ---- the fast pose path against the mixer ---- */

#define BONES 4

static amx_skeleton *chain_skeleton(void)
{
    static const char *const names[BONES] = {"b0", "b1", "b2", "b3"};
    amx_bone_desc bones[BONES];
    memset(bones, 0, sizeof bones);
    for (uint32_t b = 0; b < BONES; b++) {
        bones[b].name = names[b];
        bones[b].parent = (int32_t)b - 1;
        bones[b].pos = amx_vec3_make(0.1f * (float)b, 0.5f, 0.0f);
        bones[b].rot = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 0.2f * (float)b);
        bones[b].scale = amx_vec3_make(1.0f, 1.0f + 0.25f * (float)b, 2.0f);
    }
    amx_skeleton *s = NULL;
    CHECK_RESULT(amx_skeleton_create(bones, BONES, NULL, &s, NULL), AMX_OK);
    return s;
}

/* base: CONSTANT tracks on b0 and b1. source: b0..b2 animated (one key
 * timeline), rotations LINEAR or smooth BEZIER; b3 never animated. */
static amx_animation *pose_animation(const char *name, bool base, amx_track_kind rot_kind)
{
    static const char *const all[9] = {"b0.pos", "b0.rotquat", "b0.scale", "b1.pos", "b1.rotquat",
                                       "b1.scale", "b2.pos", "b2.rotquat", "b2.scale"};
    amx_track *tracks[9];
    uint32_t n = base ? 6u : 9u;
    for (uint32_t i = 0; i < n; i++) {
        float f = (float)(i + 1);
        if (base && i < 6)
            tracks[i] = i % 3 == 1 ? const_value(amx_value_quat(fq(dq_axis(0, 1, 0, 0.1 * (double)f))))
                                   : const_value(amx_value_vec3(amx_vec3_make(0.5f * f, 1, 1.5f)));
        else if (i % 3 == 1)
            tracks[i] = quat_track(rot_kind, fq(dq_axis(1, 0, 0, 0.1 * (double)f)), fq(dq_axis(0, 1, 0, 0.3)),
                                   fq(dq_axis(0, 0, 1, -0.2 * (double)f)));
        else
            tracks[i] = vec3_track(AMX_TRACK_KIND_LINEAR, amx_vec3_make(f, 1, 2), amx_vec3_make(2, f, 0.5f),
                                   amx_vec3_make(0.25f, 4, f));
    }
    return animation(name, n, all, tracks);
}

/* Bone b of the pose is at the skeleton's rest. */
static bool vec3_equal_rest(const amx_skeleton *s, const amx_pose *pose, uint32_t b)
{
    amx_pose *rest = NULL;
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &rest), AMX_OK);
    bool same = rest && memcmp(&rest->translations[b], &pose->translations[b], sizeof(amx_vec3)) == 0 &&
                memcmp(&rest->rotations[b], &pose->rotations[b], sizeof(amx_quat)) == 0 &&
                memcmp(&rest->scales[b], &pose->scales[b], sizeof(amx_vec3)) == 0;
    amx_pose_free(rest);
    return same;
}

/* Returns the number of bone values that differ bitwise; *worst_arc the
 * largest rotation difference. */
static int compare_pose_with_mixer(amx_track_kind rot_kind, double *worst_arc)
{
    amx_skeleton *s = chain_skeleton();
    amx_animation *src = pose_animation("src", false, rot_kind);
    amx_animation *anims[2] = {pose_animation("base", true, rot_kind), make_additive(src, NULL, false, 0.0f)};
    amx_animation_set_desc sd = {anims, 2, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_mixer *mixer = NULL;
    amx_mixer_desc md = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_skeleton_instance_create(s, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    const float bone_w[BONES] = {1.0f, 0.5f, 0.0f, 1.0f}, w = 0.8f;
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 1, 1), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 1, w), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_additive(mixer, 1, true), AMX_OK);
    for (uint32_t b = 0; b < BONES; b++)
        for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
            int32_t ch = amx_skeleton_instance_channel(inst, b, (amx_transform_value)v);
            if (ch >= 0)
                CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 1, (uint32_t)ch, bone_w[b]), AMX_OK);
        }
    amx_pose_clip *base_clip = NULL, *delta_clip = NULL;
    amx_pose *pose = NULL, *delta = NULL;
    CHECK_RESULT(amx_pose_clip_create(s, anims[0], NULL, NULL, &base_clip, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create(s, anims[1], NULL, NULL, &delta_clip, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &pose), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s, NULL, &delta), AMX_OK);
    int differ = 0;
    for (int k = 0; k < 30; k++) {
        float t = 0.07f * (float)k;
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 1, t), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_pose_sample_reference(base_clip, 0.0f, pose);
        amx_pose_sample_additive(delta_clip, t, NULL, delta);
        amx_pose_add(pose, delta, w, bone_w);
        for (uint32_t b = 0; b < BONES; b++) {
            const amx_value *v = amx_skeleton_instance_bone(inst, b)->values;
            differ += memcmp(&v[AMX_TRANSFORM_POS].as.v3, &pose->translations[b], sizeof(amx_vec3)) != 0;
            differ += memcmp(&v[AMX_TRANSFORM_SCALE].as.v3, &pose->scales[b], sizeof(amx_vec3)) != 0;
            differ += memcmp(&v[AMX_TRANSFORM_ROTQUAT].as.q, &pose->rotations[b], sizeof(amx_quat)) != 0;
            *worst_arc = fmax(*worst_arc, arc(dq(v[AMX_TRANSFORM_ROTQUAT].as.q), dq(pose->rotations[b])));
        }
    }
    /* b2 (bone weight 0) and b3 (never animated) keep the rest pose; b3's delta is the identity */
    CHECK(vec3_equal_rest(s, pose, 2) && vec3_equal_rest(s, pose, 3));
    CHECK(vec3_is(delta->translations[3], 0, 0, 0) && vec3_is(delta->scales[3], 1, 1, 1) &&
          delta->rotations[3].w == 1.0f);
    amx_pose_free(pose);
    amx_pose_free(delta);
    amx_pose_clip_free(base_clip);
    amx_pose_clip_free(delta_clip);
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_animation_free(src);
    amx_skeleton_free(s);
    return differ;
}

TEST(pose_add_matches_mixer)
{
    /* Every track sampled through amx_track_eval on both paths (LINEAR vectors
     * on one timeline are bit-identical to it, smooth Bezier rotations use it):
     * the same inputs and the shared formulas give bit-identical poses. */
    double worst = 0.0;
    CHECK_EQ_INT(compare_pose_with_mixer(AMX_TRACK_KIND_BEZIER, &worst), 0);
    /* LINEAR rotations: the pose path's amx_pose_slerp is within its stated
     * 2e-6 rad of the exact slerp (pose.h); 1e-6 more for the product. */
    double worst_linear = 0.0;
    (void)compare_pose_with_mixer(AMX_TRACK_KIND_LINEAR, &worst_linear);
    printf("pose path vs mixer: Bezier rotations bit-identical (%.3g from unit length), linear %.3g rad\n", worst,
           worst_linear);
    CHECK(worst_linear <= 3e-6);
}

/* ---- play lists ---- */

TEST(playlist_additive_slot)
{
    rig r;
    hand_rig(&r, 0u);
    amx_playlist pl;
    amx_playlist_init(&pl, r.set);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 1, 1), AMX_OK);
    CHECK_RESULT(amx_playlist_set_additive(&pl, 1, true), AMX_OK);
    CHECK_RESULT(amx_playlist_set_start_weight(&pl, 1, 0.0f, 0.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&pl, 1, 1.0f, 1.0), AMX_OK);
    /* half-way through the fade in: the hand-worked weight 0.5 values */
    CHECK_RESULT(amx_playlist_setup_mixer(&pl, r.mixer, 0.5), AMX_OK);
    CHECK(amx_mixer_slot_additive(r.mixer, 1) && !amx_mixer_slot_additive(r.mixer, 0));
    CHECK(amx_mixer_slot_weight(r.mixer, 1) == 0.5f);
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 2, 0, 6));
    /* a transition leaves the additive slot playing and takes another slot */
    uint32_t target = 99;
    CHECK_RESULT(amx_playlist_transition(&pl, 0, 2.0, 1.0f, AMX_WRAP_MODE_CLAMP, &target), AMX_OK);
    CHECK(target != 1 && target != 0);
    CHECK(!pl.slots[1].release && pl.slots[1].additive && pl.slots[0].release);
    CHECK_RESULT(amx_playlist_setup_mixer(&pl, r.mixer, 3.5), AMX_OK);
    CHECK(amx_mixer_slot_animation(r.mixer, 1) == 1 && amx_mixer_slot_weight(r.mixer, 1) == 1.0f);
    CHECK(amx_mixer_slot_animation(r.mixer, 0) == -1); /* released once faded out */
    amx_mixer_eval(r.mixer, AMX_EVAL_ALL);
    CHECK(vec3_is(rig_value(&r, "b.pos")->as.v3, 3, -2, 9));
    /* not additive any more: the mixer slot follows */
    CHECK_RESULT(amx_playlist_set_additive(&pl, 1, false), AMX_OK);
    CHECK_RESULT(amx_playlist_setup_mixer(&pl, r.mixer, 3.6), AMX_OK);
    CHECK(!amx_mixer_slot_additive(r.mixer, 1));
    amx_playlist_clear(&pl);
    CHECK(!pl.slots[1].additive);
    CHECK_RESULT(amx_playlist_set_additive(&pl, AMX_MIXER_SLOT_COUNT, true), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_additive(NULL, 0, true), AMX_ERR_INVALID_ARGUMENT);
    rig_close(&r);
}

/* ---- bad inputs: specific codes, outputs untouched, nothing leaked ---- */

#define SENTINEL ((amx_animation *)(uintptr_t)0xBAD)

static void expect_make_fails(const amx_additive_desc *d, amx_result code, const char *what)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_animation *out = SENTINEL;
    amx_error err;
    memset(&err, 0, sizeof err);
    amx_result r = amx_additive_animation(d, &ta.allocator, &out, &err);
    CHECK_MSG(r == code, "%s: got %s, expected %s", what, amx_result_name(r), amx_result_name(code));
    CHECK_MSG(err.code == code && err.message[0], "%s: amx_error not filled", what);
    CHECK_MSG(out == SENTINEL, "%s: output written", what);
    CHECK_MSG(ta.live_blocks == 0, "%s: %ld blocks leaked", what, ta.live_blocks);
}

static amx_animation *one_track(const char *name, const char *track_name, amx_value v)
{
    amx_track *t = const_value(v);
    return animation(name, 1, &track_name, &t);
}

TEST(bad_inputs)
{
    amx_animation *walk = walk_animation("walk");
    amx_additive_desc d;
    memset(&d, 0, sizeof d);
    d.source = walk;
    /* NULL desc, source, out */
    expect_make_fails(NULL, AMX_ERR_INVALID_ARGUMENT, "NULL desc");
    amx_additive_desc none = d;
    none.source = NULL;
    expect_make_fails(&none, AMX_ERR_INVALID_ARGUMENT, "NULL source");
    CHECK_RESULT(amx_additive_animation(&d, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    /* NaN and infinite reference times */
    amx_additive_desc bad = d;
    bad.has_reference_time = true;
    bad.reference_time = NAN;
    expect_make_fails(&bad, AMX_ERR_NON_FINITE, "NaN reference time");
    bad.reference_time = -INFINITY;
    expect_make_fails(&bad, AMX_ERR_NON_FINITE, "infinite reference time");
    /* multiplicative list: NULL array, NULL entry, a quaternion channel */
    bad = d;
    bad.multiplicative_count = 1;
    expect_make_fails(&bad, AMX_ERR_INVALID_ARGUMENT, "NULL multiplicative list");
    const char *const null_name[1] = {NULL};
    bad.multiplicative = null_name;
    expect_make_fails(&bad, AMX_ERR_INVALID_ARGUMENT, "NULL multiplicative name");
    const char *const quat_name[1] = {"Hips.rotquat"};
    bad.multiplicative = quat_name;
    expect_make_fails(&bad, AMX_ERR_TYPE_MISMATCH, "multiplicative quaternion");
    /* zero reference scale */
    amx_animation *flat = one_track("flat", "Hips.scale", amx_value_vec3(amx_vec3_make(1, 0, 1)));
    amx_additive_desc zero = d;
    zero.source = flat;
    expect_make_fails(&zero, AMX_ERR_VALUE_RANGE, "zero reference scale");
    zero.source = walk;
    zero.reference = flat;
    expect_make_fails(&zero, AMX_ERR_NOT_FOUND, "reference without the source's tracks");
    /* mismatched types: the reference's "Hips.pos" is a float */
    amx_animation *wrong = one_track("wrong", "fx.count", amx_value_float(1.0f));
    amx_animation *count = one_track("count", "fx.count", amx_value_int(INT32_MAX));
    amx_additive_desc mismatch = d;
    mismatch.source = count;
    mismatch.reference = wrong;
    expect_make_fails(&mismatch, AMX_ERR_TYPE_MISMATCH, "reference track of another type");
    /* int delta beyond int32: INT32_MAX - INT32_MIN */
    amx_animation *low = one_track("low", "fx.count", amx_value_int(INT32_MIN));
    mismatch.reference = low;
    expect_make_fails(&mismatch, AMX_ERR_VALUE_RANGE, "int delta beyond int32");
    /* rgba delta outside [-128, 127]: alpha 255 - 0 */
    amx_animation *bright = one_track("bright", "fx.color", amx_value_rgba(rgba(10, 10, 10, 255)));
    amx_animation *dark = one_track("dark", "fx.color", amx_value_rgba(rgba(10, 10, 10, 0)));
    mismatch.source = bright;
    mismatch.reference = dark;
    expect_make_fails(&mismatch, AMX_ERR_VALUE_RANGE, "rgba delta beyond 127");
    /* a delta overflowing a float */
    amx_animation *huge = one_track("huge", "fx.alpha", amx_value_float(3e38f));
    amx_animation *neg = one_track("neg", "fx.alpha", amx_value_float(-3e38f));
    mismatch.source = huge;
    mismatch.reference = neg;
    expect_make_fails(&mismatch, AMX_ERR_NON_FINITE, "delta overflowing a float");
    /* mixer */
    rig r;
    hand_rig(&r, 0u);
    CHECK_RESULT(amx_mixer_set_slot_additive(r.mixer, AMX_MIXER_SLOT_COUNT, true), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_set_slot_additive(NULL, 0, true), AMX_ERR_INVALID_ARGUMENT);
    CHECK(!amx_mixer_slot_additive(r.mixer, AMX_MIXER_SLOT_COUNT) && !amx_mixer_slot_additive(NULL, 0));
    amx_value v = amx_value_int(7);
    amx_channel_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.name = "fx.count";
    cd.value = &v;
    cd.default_track = r.rests[rig_channel(&r, "fx.count")];
    cd.delta = AMX_DELTA_OP_MULTIPLY;
    CHECK_RESULT(amx_mixer_add_channel(r.mixer, &cd, NULL), AMX_ERR_TYPE_MISMATCH);
    cd.delta = AMX_DELTA_OP_COUNT;
    CHECK_RESULT(amx_mixer_add_channel(r.mixer, &cd, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(v.as.i == 7 && r.values[rig_channel(&r, "fx.count")].as.i == 0);
    /* an explicit override: b.pos multiplies */
    cd.name = "b.pos";
    cd.value = &r.values[rig_channel(&r, "b.pos")];
    cd.default_track = r.rests[rig_channel(&r, "b.pos")];
    cd.delta = AMX_DELTA_OP_MULTIPLY;
    CHECK_RESULT(amx_mixer_add_channel(r.mixer, &cd, NULL), AMX_OK);
    CHECK_EQ_INT(amx_mixer_channel_delta_op(r.mixer, rig_channel(&r, "b.pos")), AMX_DELTA_OP_MULTIPLY);
    rig_close(&r);
    amx_animation *frees[10] = {walk, flat, wrong, count, low, bright, dark, huge, neg, NULL};
    for (int i = 0; frees[i]; i++)
        amx_animation_free(frees[i]);
}

TEST_MAIN(TEST_ENTRY(delta_op_rule), TEST_ENTRY(make_delta_keys), TEST_ENTRY(make_deltas_between_keys),
          TEST_ENTRY(make_options), TEST_ENTRY(mixer_weight_zero_changes_nothing),
          TEST_ENTRY(mixer_weight_one_reproduces_source), TEST_ENTRY(mixer_half_weight_by_hand),
          TEST_ENTRY(mixer_channel_weights), TEST_ENTRY(mixer_additive_order),
          TEST_ENTRY(mixer_additive_only_channels), TEST_ENTRY(pose_add_matches_mixer),
          TEST_ENTRY(playlist_additive_slot), TEST_ENTRY(bad_inputs))
