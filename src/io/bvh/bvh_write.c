/* The BVH writer (bvh.h, "writing"): the hierarchy from a skeleton, the
 * frames from an animation sampled at the frame rate, rotations as Euler
 * angles that read back (amx__bvh_rotation, the importer's formula) to the
 * quaternions they came from. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/bvh.h"
#include "animix/skeleton.h"
#include "animix/track.h"
#include "bvh_internal.h"
#include "internal.h"
#include "io/text_out.h"

#define DEFAULT_FRAME_RATE 30.0
#define MAX_FRAME_RATE 1e6

/* ---- text ---- */

typedef amx__text text;

static void put(text *t, const char *s) { amx__text_puts(t, s); }

/* v with `digits` significant digits into buf, '.' as the decimal point
 * whatever the locale, "0" for -0. */
static void format_number(char *buf, size_t size, int digits, double v)
{
    snprintf(buf, size, "%.*g", digits, v == 0.0 ? 0.0 : v);
    for (char *c = buf; *c; c++)
        if (*c == ',')
            *c = '.';
}

/* A number with 9 significant digits (a float exactly). */
static void put_number(text *t, double v)
{
    char buf[40];
    format_number(buf, sizeof buf, 9, v);
    put(t, buf);
}

/* Indentation: one tab per level, at most BVH_MAX_INDENT (a deeper joint is
 * indented like one at that level, so the text grows linearly with the number
 * of joints however deep the hierarchy). */
#define BVH_MAX_INDENT 64u

static void put_tabs(text *t, uint32_t depth)
{
    for (uint32_t i = 0; i < depth && i < BVH_MAX_INDENT; i++)
        put(t, "\t");
}

/* ---- Euler angles ---- */

typedef struct euler_order {
    uint8_t axis[3];       /* 0 X, 1 Y, 2 Z: R = R_axis0 R_axis1 R_axis2 */
    uint8_t channels[3];   /* the same as bvh_channel */
    double sign;           /* +1 for an even permutation of (X, Y, Z), -1 for an odd one */
} euler_order;

static bool parse_order(const char *s, euler_order *out)
{
    if (!s)
        s = "ZXY";
    if (strlen(s) != 3)
        return false;
    unsigned seen = 0;
    for (int i = 0; i < 3; i++) {
        char c = (char)(s[i] & ~0x20);
        if (c < 'X' || c > 'Z' || (seen & (1u << (c - 'X'))))
            return false;
        seen |= 1u << (c - 'X');
        out->axis[i] = (uint8_t)(c - 'X');
        out->channels[i] = (uint8_t)(BVH_CHANNEL_XROT + out->axis[i]);
    }
    int i = out->axis[0], j = out->axis[1];
    out->sign = (j - i + 3) % 3 == 1 ? 1.0 : -1.0; /* XYZ, YZX, ZXY even */
    return true;
}

/* Angles (degrees) a with R_i(a0) R_j(a1) R_k(a2) = the rotation of q: with
 * the rotation matrix M of q and s the permutation's sign,
 * sin a1 = s M[i][k], a0 = atan2(-s M[j][k], M[k][k]),
 * a2 = atan2(-s M[i][j], M[i][i]); at gimbal lock (|cos a1| ~ 0) a2 = 0 and
 * a0 from the column of axis j. In double. */
static void euler_of(const double q[4], const euler_order *o, double out[3])
{
    double x = q[0], y = q[1], z = q[2], w = q[3], n = x * x + y * y + z * z + w * w, k = n > 0.0 ? 2.0 / n : 0.0;
    double m[3][3] = {{1.0 - k * (y * y + z * z), k * (x * y - w * z), k * (x * z + w * y)},
                      {k * (x * y + w * z), 1.0 - k * (x * x + z * z), k * (y * z - w * x)},
                      {k * (x * z - w * y), k * (y * z + w * x), 1.0 - k * (x * x + y * y)}};
    int i = o->axis[0], j = o->axis[1], l = o->axis[2];
    double s = o->sign, sb = s * m[i][l];
    sb = sb > 1.0 ? 1.0 : sb < -1.0 ? -1.0 : sb;
    double to_degrees = 180.0 / 3.14159265358979323846;
    out[1] = asin(sb) * to_degrees;
    if (fabs(sb) < 1.0 - 1e-12) {
        out[0] = atan2(-s * m[j][l], m[l][l]) * to_degrees;
        out[2] = atan2(-s * m[i][j], m[i][i]) * to_degrees;
    } else { /* R = R_i(a0 +- a2) R_j(+-90): a2 = 0, a0 from M's column j */
        out[0] = atan2(s * m[l][j], m[j][j]) * to_degrees;
        out[2] = 0.0;
    }
}

static bool same_rotation(amx_quat a, amx_quat b)
{
    return (a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w) ||
           (a.x == -b.x && a.y == -b.y && a.z == -b.z && a.w == -b.w);
}

/* A unit quaternion (double) that rounds to q component by component: q is
 * the float rounding of a unit quaternion (the importer's), so its rounding
 * box holds unit points; normalising q alone may leave the box (|q| is 1
 * only to float precision). Alternating projections: clamp into the box
 * (with a margin), normalise. */
static void unit_in_box(amx_quat q, double out[4])
{
    const float f[4] = {q.x, q.y, q.z, q.w};
    double lo[4], hi[4], u[4], n = 0.0;
    for (int c = 0; c < 4; c++) {
        double down = (double)nextafterf(f[c], -INFINITY), up = (double)nextafterf(f[c], INFINITY);
        lo[c] = (double)f[c] - 0.4 * ((double)f[c] - down);
        hi[c] = (double)f[c] + 0.4 * (up - (double)f[c]);
        u[c] = (double)f[c];
        n += u[c] * u[c];
    }
    for (int iteration = 0; iteration < 8 && n > 0.0; iteration++) {
        double inv = 1.0 / sqrt(n);
        bool inside = true;
        n = 0.0;
        for (int c = 0; c < 4; c++) {
            u[c] *= inv;
            inside = inside && u[c] >= lo[c] && u[c] <= hi[c];
            u[c] = u[c] < lo[c] ? lo[c] : u[c] > hi[c] ? hi[c] : u[c];
            n += u[c] * u[c];
        }
        if (inside)
            break;
    }
    memcpy(out, u, sizeof u);
}

/* a stepped `steps` floats up (down when negative). */
static float float_step(float a, int steps)
{
    for (int i = 0; i < (steps < 0 ? -steps : steps); i++)
        a = nextafterf(a, steps < 0 ? -INFINITY : INFINITY);
    return a;
}

/* Whether a (float angles) reads back to q up to sign. */
static bool reads_back(const euler_order *o, const float a[3], amx_quat q)
{
    return same_rotation(amx__bvh_rotation(o->channels, 3, a), q);
}

/* The rotations of the slots before and after slot `which` at angles a:
 * R_o0(a0) R_o1(a1) R_o2(a2) = before R_which(a_which) after. */
static void slot_neighbours(const euler_order *o, int which, const float a[3], amx__dquat *before, amx__dquat *after)
{
    *before = *after = amx__dquat_make(0.0, 0.0, 0.0, 1.0);
    for (int c = 0; c < which; c++)
        *before = amx__dquat_mul(*before, amx__bvh_channel_rotation(o->channels[c], (double)a[c]));
    for (int c = which + 1; c < 3; c++)
        *after = amx__dquat_mul(*after, amx__bvh_channel_rotation(o->channels[c], (double)a[c]));
}

/* Q(angle) = before R_axis(angle) after and its derivative per degree. */
static void slot_rotation(amx__dquat before, amx__dquat after, int axis, double angle, amx__dquat *q, amx__dquat *dq)
{
    const double k = 3.14159265358979323846 / 360.0; /* half angle per degree */
    double h = angle * k, c = cos(h), s = sin(h);
    amx__dquat r = amx__dquat_make(axis == 0 ? s : 0.0, axis == 1 ? s : 0.0, axis == 2 ? s : 0.0, c);
    amx__dquat dr = amx__dquat_make(axis == 0 ? k * c : 0.0, axis == 1 ? k * c : 0.0, axis == 2 ? k * c : 0.0, -k * s);
    *q = amx__dquat_mul(amx__dquat_mul(before, r), after);
    *dq = amx__dquat_mul(amx__dquat_mul(before, dr), after);
}

/* The angle of slot `which` (the others as in a) that makes Q = before R
 * after read back to q: first the angle with R = conj(before) q conj(after),
 * then, Q being linear in the angle at that scale, the interval of angles
 * where every component of +-Q rounds to q's (its float's rounding box), and
 * the floats in it tried. true with the angle in a[which]. */
static bool fit_angle(const euler_order *o, int which, float a[3], amx_quat q)
{
    amx__dquat target = amx__dquat_unit(q), Q, dQ, before, after;
    slot_neighbours(o, which, a, &before, &after);
    amx__dquat rr = amx__dquat_mul(amx__dquat_mul(amx__dquat_conj(before), target), amx__dquat_conj(after));
    int axis = o->axis[which];
    double comp = axis == 0 ? rr.x : axis == 1 ? rr.y : rr.z;
    double angle0 = 2.0 * atan2(comp, rr.w) * (180.0 / 3.14159265358979323846); /* (-360, 360] */
    angle0 = angle0 > 180.0 ? angle0 - 360.0 : angle0 <= -180.0 ? angle0 + 360.0 : angle0; /* -R is R */
    slot_rotation(before, after, axis, angle0, &Q, &dQ);
    const float f[4] = {q.x, q.y, q.z, q.w};
    const double v[4] = {Q.x, Q.y, Q.z, Q.w}, d[4] = {dQ.x, dQ.y, dQ.z, dQ.w};
    double sign = v[0] * (double)f[0] + v[1] * (double)f[1] + v[2] * (double)f[2] + v[3] * (double)f[3] < 0.0 ? -1.0
                                                                                                            : 1.0;
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    for (int c = 0; c < 4; c++) {
        double up = (double)nextafterf(f[c], INFINITY) - (double)f[c];
        double down = (double)f[c] - (double)nextafterf(f[c], -INFINITY);
        double upper = (double)f[c] + 0.5 * up, lower = (double)f[c] - 0.5 * down; /* reads_back decides */
        double x = sign * v[c], dx = sign * d[c];
        if (fabs(dx) < 1e-300) {
            if (x < lower || x > upper)
                return false;
            continue;
        }
        double t1 = (lower - x) / dx, t2 = (upper - x) / dx;
        lo = fmax(lo, fmin(t1, t2));
        hi = fmin(hi, fmax(t1, t2));
    }
    if (!(lo <= hi))
        return false;
    float mid = (float)(angle0 + 0.5 * (lo + hi));
    for (int step = 0; step <= 4; step++) {
        a[which] = float_step(mid, step % 2 ? (step + 1) / 2 : -(step / 2));
        if (reads_back(o, a, q))
            return true;
    }
    return false;
}

/* The float angles near exact[3]: the two angles of the larger float steps
 * moved by up to `radius` steps each, the third fitted (fit_angle). */
static bool search_angles(const euler_order *o, const double exact[3], amx_quat q, int radius, float out[3])
{
    int small = 0; /* the angle with the smallest float step: fitted, not searched */
    for (int c = 1; c < 3; c++)
        if (fabs(exact[c]) < fabs(exact[small]))
            small = c;
    int first = small == 0 ? 1 : 0, second = small == 2 ? 1 : 2;
    float base[3] = {(float)exact[0], (float)exact[1], (float)exact[2]};
    for (int d0 = 0; d0 <= 2 * radius; d0++)
        for (int d1 = 0; d1 <= 2 * radius; d1++) {
            float a[3];
            memcpy(a, base, sizeof a);
            a[first] = float_step(base[first], d0 % 2 ? (d0 + 1) / 2 : -(d0 / 2)); /* 0, 1, -1, 2, ... */
            a[second] = float_step(base[second], d1 % 2 ? (d1 + 1) / 2 : -(d1 / 2));
            if (fit_angle(o, small, a, q)) {
                memcpy(out, a, sizeof a);
                return true;
            }
        }
    return false;
}

/* The other Euler solution of the same rotation: (a0 + 180, 180 - a1, a2 + 180)
 * for the middle angle's sign convention, wrapped into (-180, 180]. */
static void other_branch(const double e[3], double out[3])
{
    double a[3] = {e[0] + 180.0, 180.0 - e[1], e[2] + 180.0};
    for (int c = 0; c < 3; c++)
        out[c] = a[c] > 180.0 ? a[c] - 360.0 : a[c] <= -180.0 ? a[c] + 360.0 : a[c];
}

/* Float angles that read back (amx__bvh_rotation) to q up to sign: the
 * rounded conversion of a unit quaternion in q's rounding box, else (with
 * `search`) the nearby floats of search_angles, on the solution with the
 * smaller middle angle and then on the other (a source's angles may be
 * either). false (the rounded conversion in out) when none was found. */
static bool angles_of(amx_quat q, const euler_order *o, bool search, float out[3])
{
    double u[4], exact[3], other[3];
    unit_in_box(q, u);
    euler_of(u, o, exact);
    float base[3] = {(float)exact[0], (float)exact[1], (float)exact[2]};
    memcpy(out, base, sizeof base);
    if (reads_back(o, base, q))
        return true;
    if (!search)
        return false;
    other_branch(exact, other);
    float keep[3];
    memcpy(keep, out, sizeof keep);
    if (search_angles(o, exact, q, 3, out) || search_angles(o, other, q, 3, out))
        return true;
    memcpy(out, keep, sizeof keep);
    return false;
}

/* ---- what is written ---- */

typedef struct writer {
    amx_allocator alloc;
    amx_error *err;
    amx_bvh_write_options options;
    amx_bvh_write_report report;
    euler_order order;           /* every joint's rotation channels: the options', or chosen (choose_order) */
    bool choose_order;           /* no order given: the one that reads back best */
    bool *search;                /* [bones] search for angles that read back exactly */
    const amx_skeleton *skeleton;
    const amx_animation *anim; /* NULL: the rest pose */
    uint32_t bones;
    const amx_track **pos, **rot; /* [bones] each, NULL when not animated */
    float *own_scale, *factor;    /* [bones] each: the bone's uniform scale, its ancestors' product */
    bool *has_position;          /* [bones]: position channels */
    uint32_t frames;
    double frame_time;
    float begin;
} writer;

#define SCALE_TOLERANCE 1e-5f

static bool near(float a, float b) { return fabsf(a - b) <= SCALE_TOLERANCE * fmaxf(1.0f, fabsf(b)); }

/* A bone's scale as one positive factor (components within 1e-5 of each
 * other: float noise such as 0.99999994 counts as 1), or 0 when it is not
 * uniform or not positive. */
static float uniform_scale(amx_vec3 s)
{
    float m = (s.x + s.y + s.z) / 3.0f;
    if (!(m > 0.0f) || !near(s.x, m) || !near(s.y, m) || !near(s.z, m))
        return 0.0f;
    return near(m, 1.0f) ? 1.0f : m;
}

/* BVH has no scale or pivot: a uniform rest scale is baked into the
 * descendants' offsets and positions (factor[]); a pivot or a non-uniform or
 * negative scale is refused, or left out with drop_unsupported (counted). */
static amx_result check_bones(writer *w)
{
    for (uint32_t i = 0; i < w->bones; i++) {
        amx_bone_desc b;
        amx_skeleton_bone(w->skeleton, i, &b);
        float own = uniform_scale(b.scale);
        bool pivot = b.pivot.x != 0.0f || b.pivot.y != 0.0f || b.pivot.z != 0.0f;
        if ((own == 0.0f || pivot) && !w->options.drop_unsupported)
            return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "BVH write: bone '%s' has %s, which BVH cannot hold "
                             "(drop_unsupported leaves it out)", b.name,
                             pivot ? "a pivot" : "a scale that is not uniform and positive");
        w->report.ignored_bones += own == 0.0f || pivot;
        w->own_scale[i] = own == 0.0f ? 1.0f : own;
        w->factor[i] = b.parent < 0 ? 1.0f : w->factor[b.parent] * w->own_scale[b.parent];
    }
    return AMX_OK;
}

/* A ".scale" track that holds the bone's rest scale at every key (within
 * float noise): nothing to write. */
static bool constant_rest_scale(const writer *w, uint32_t bone, const amx_track *t)
{
    amx_track_desc d;
    amx_track_get_desc(t, &d);
    amx_bone_desc b;
    amx_skeleton_bone(w->skeleton, bone, &b);
    if (d.kind == AMX_TRACK_KIND_DEFAULT)
        return near(d.default_value.as.v3.x, b.scale.x) && near(d.default_value.as.v3.y, b.scale.y) &&
               near(d.default_value.as.v3.z, b.scale.z);
    for (uint32_t k = 0; k < d.key_count; k++)
        if (!near(d.values.v3[k].x, b.scale.x) || !near(d.values.v3[k].y, b.scale.y) ||
            !near(d.values.v3[k].z, b.scale.z))
            return false;
    return d.kind != AMX_TRACK_KIND_BEZIER && d.kind != AMX_TRACK_KIND_TCB; /* curves may leave the keys' values */
}

/* Track `index` of the animation: a bone's pos or rotquat, else unsupported. */
static amx_result bind_track(writer *w, uint32_t index)
{
    const char *name = amx_animation_track_name(w->anim, index);
    const amx_track *t = amx_animation_track(w->anim, index);
    const char *dot = strrchr(name, '.');
    uint32_t bone = UINT32_MAX;
    if (dot && dot != name) {
        char buf[512];
        size_t n = (size_t)(dot - name);
        if (n < sizeof buf) {
            memcpy(buf, name, n);
            buf[n] = '\0';
            if (amx_skeleton_find_bone(w->skeleton, buf, &bone) != AMX_OK)
                bone = UINT32_MAX;
        }
    }
    amx_type type = amx_track_get_type(t);
    if (bone != UINT32_MAX && strcmp(dot, ".pos") == 0 && type == AMX_TYPE_VEC3) {
        w->pos[bone] = t;
        return AMX_OK;
    }
    if (bone != UINT32_MAX && strcmp(dot, ".rotquat") == 0 && type == AMX_TYPE_QUAT) {
        w->rot[bone] = t;
        return AMX_OK;
    }
    if (bone != UINT32_MAX && strcmp(dot, ".scale") == 0 && type == AMX_TYPE_VEC3 && constant_rest_scale(w, bone, t))
        return AMX_OK;
    if (!w->options.drop_unsupported)
        return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "BVH write: animation '%s' track '%s': BVH holds only the "
                         "translation and rotation of the skeleton's bones (drop_unsupported leaves such tracks out)",
                         amx_animation_name(w->anim), name);
    if (w->report.dropped_tracks++ == 0)
        snprintf(w->report.first_dropped, sizeof w->report.first_dropped, "%s", name);
    return AMX_OK;
}

/* ---- frames ---- */

/* Whether key times t[n] are begin + float(k * ft) for k = 0 .. n-1 (the
 * importer's times when begin is 0). */
static bool uniform_with(const amx_track *t, float begin, double ft)
{
    uint32_t n = amx_track_key_count(t);
    for (uint32_t k = 0; k < n; k++) {
        float want = begin == 0.0f ? (float)((double)k * ft) : (float)((double)begin + (double)k * ft);
        if (amx_track_key_time(t, k) != want)
            return false;
    }
    return true;
}

/* The spacing of the animation's bone tracks when they share uniformly spaced
 * keys (the shortest decimal that gives them exactly), else 0. */
static double key_spacing(const writer *w)
{
    const amx_track *first = NULL;
    for (uint32_t i = 0; i < w->bones && !first; i++)
        first = w->rot[i] && amx_track_key_count(w->rot[i]) >= 2   ? w->rot[i]
                : w->pos[i] && amx_track_key_count(w->pos[i]) >= 2 ? w->pos[i]
                                                                   : NULL;
    if (!first)
        return 0.0;
    uint32_t n = amx_track_key_count(first);
    double estimate = ((double)amx_track_key_time(first, n - 1) - (double)w->begin) / (double)(n - 1);
    for (int digits = 1; digits <= 17; digits++) {
        char buf[40];
        format_number(buf, sizeof buf, digits, estimate);
        double ft = 0.0;
        if (!amx__bvh_parse_double(buf, strlen(buf), &ft) || !(ft > 0.0))
            continue;
        bool all = true;
        for (uint32_t i = 0; i < w->bones && all; i++)
            all = (!w->rot[i] || amx_track_key_count(w->rot[i]) < 2 || uniform_with(w->rot[i], w->begin, ft)) &&
                  (!w->pos[i] || amx_track_key_count(w->pos[i]) < 2 || uniform_with(w->pos[i], w->begin, ft));
        if (all)
            return ft;
    }
    return 0.0;
}

static amx_result plan_frames(writer *w)
{
    if (!w->anim) {
        w->frames = 1;
        w->frame_time = 1.0 / DEFAULT_FRAME_RATE;
        return AMX_OK;
    }
    w->begin = amx_animation_begin(w->anim);
    double ft = w->options.frame_rate > 0.0 ? 1.0 / w->options.frame_rate : key_spacing(w);
    w->frame_time = ft > 0.0 ? ft : 1.0 / DEFAULT_FRAME_RATE;
    double span = (double)amx_animation_end(w->anim) - (double)w->begin, frames = floor(span / w->frame_time + 0.5) + 1.0;
    if (!(frames <= (double)AMX_TRACK_MAX_KEYS))
        return amx__fail(w->err, AMX_ERR_LIMIT, "BVH write: %.0f frames at %g Hz, more than %u", frames,
                         1.0 / w->frame_time, AMX_TRACK_MAX_KEYS);
    w->frames = (uint32_t)frames;
    return AMX_OK;
}

static float frame_time_of(const writer *w, uint32_t k)
{
    return w->begin == 0.0f ? (float)((double)k * w->frame_time)
                            : (float)((double)w->begin + (double)k * w->frame_time);
}

/* A track's value at time t: the stored key when one is at t (evaluating
 * between keys at a key's time may round differently), else evaluated. */
static bool value_at(const amx_track *track, float t, amx_value *out)
{
    uint32_t first = 0, count = 0;
    amx_track_keys_in_range(track, t, t, &first, &count);
    if (count == 1 && amx_track_get_kind(track) != AMX_TRACK_KIND_DEFAULT) {
        amx_track_desc d;
        amx_track_get_desc(track, &d);
        *out = d.type == AMX_TYPE_QUAT ? amx_value_quat(d.values.q[first]) : amx_value_vec3(d.values.v3[first]);
        return true;
    }
    return amx_track_eval(track, t, NULL, out) == AMX_OK;
}

/* ---- rotation channels ---- */

#define ORDER_TEST_FRAMES 8u

/* The joint's rotation at frame k (its track's value, else its rest). */
static amx_quat joint_rotation(const writer *w, uint32_t bone, uint32_t k)
{
    amx_value v;
    if (w->rot[bone] && value_at(w->rot[bone], frame_time_of(w, k), &v))
        return v.as.q;
    amx_bone_desc b;
    amx_skeleton_bone(w->skeleton, bone, &b);
    return b.rot;
}

/* How many of up to ORDER_TEST_FRAMES frames (spread over the animation)
 * the order writes as angles that read back exactly. */
static uint32_t exact_frames(const writer *w, uint32_t bone, const euler_order *o, uint32_t *tested)
{
    uint32_t n = w->frames < ORDER_TEST_FRAMES ? w->frames : ORDER_TEST_FRAMES, exact = 0;
    for (uint32_t i = 0; i < n; i++) {
        float a[3];
        exact += angles_of(joint_rotation(w, bone, n > 1 ? i * (w->frames - 1u) / (n - 1u) : 0u), o, true, a);
    }
    *tested = n;
    return exact;
}

/* The options' order for every joint, or (none given) the order among the
 * six whose angles read back exactly most often over every joint's test
 * frames (ZXY first, so it wins ties: a BVH source's own order reads back
 * exactly; other sources' rotations rarely do in any order). The exact
 * search stays on for the joints where that order read back at least half
 * of their test frames. */
static void choose_order(writer *w)
{
    static const char *const candidates[6] = {"ZXY", "ZYX", "XYZ", "XZY", "YXZ", "YZX"};
    euler_order best = w->order;
    uint32_t best_exact = 0, tested = 0;
    for (int c = 0; w->choose_order && c < 6; c++) {
        euler_order o;
        (void)parse_order(candidates[c], &o);
        uint32_t exact = 0, all = 0;
        for (uint32_t bone = 0; bone < w->bones; bone++) {
            exact += exact_frames(w, bone, &o, &tested);
            all += tested;
        }
        if (c == 0 || exact > best_exact)
            best = o, best_exact = exact;
        if (best_exact == all)
            break;
    }
    w->order = best;
    for (uint32_t bone = 0; bone < w->bones; bone++)
        w->search[bone] = 2u * exact_frames(w, bone, &best, &tested) >= tested;
}

/* ---- output ---- */

static const char *const axis_names[3] = {"X", "Y", "Z"};

static void put_joint_header(writer *w, text *t, uint32_t bone, uint32_t depth)
{
    amx_bone_desc b;
    amx_skeleton_bone(w->skeleton, bone, &b);
    put_tabs(t, depth);
    put(t, b.parent < 0 ? "ROOT " : "JOINT ");
    put(t, b.name);
    put(t, "\n");
    put_tabs(t, depth);
    put(t, "{\n");
    put_tabs(t, depth + 1);
    put(t, "OFFSET ");
    float k = w->factor[bone];
    put_number(t, (double)(b.pos.x * k)), put(t, " "), put_number(t, (double)(b.pos.y * k)), put(t, " ");
    put_number(t, (double)(b.pos.z * k)), put(t, "\n");
    put_tabs(t, depth + 1);
    put(t, w->has_position[bone] ? "CHANNELS 6 Xposition Yposition Zposition" : "CHANNELS 3");
    for (int c = 0; c < 3; c++) {
        put(t, " ");
        put(t, axis_names[w->order.axis[c]]);
        put(t, "rotation");
    }
    put(t, "\n");
}

/* Per-bone scratch of the hierarchy walk: first child and next sibling (in
 * bone order; NO_BONE for none) and depth. */
#define NO_BONE UINT32_MAX

typedef struct joint_tree {
    uint32_t *first_child, *next_sibling, *depth;
} joint_tree;

/* Children lists in one pass from the last bone down (parents precede
 * children, so each list comes out in bone order). */
static void build_tree(const writer *w, joint_tree *tree)
{
    for (uint32_t b = 0; b < w->bones; b++)
        tree->first_child[b] = tree->next_sibling[b] = NO_BONE;
    for (uint32_t b = w->bones; b-- > 0;) {
        int32_t p = amx_skeleton_bone_parent(w->skeleton, b);
        if (p >= 0) {
            tree->next_sibling[b] = tree->first_child[p];
            tree->first_child[p] = b;
        }
    }
}

/* The next bone of root's tree in depth-first order after b, or NO_BONE. */
static uint32_t next_in_tree(const writer *w, const joint_tree *tree, uint32_t root, uint32_t b)
{
    if (tree->first_child[b] != NO_BONE)
        return tree->first_child[b];
    while (b != root && tree->next_sibling[b] == NO_BONE)
        b = (uint32_t)amx_skeleton_bone_parent(w->skeleton, b);
    return b == root ? NO_BONE : tree->next_sibling[b];
}

/* Closes the joints open above `until` (an open joint or NO_BONE: all) down from `open`. */
static uint32_t close_joints(const writer *w, const joint_tree *tree, text *t, uint32_t open, uint32_t until)
{
    while (open != until) {
        put_tabs(t, tree->depth[open]);
        put(t, "}\n");
        int32_t p = amx_skeleton_bone_parent(w->skeleton, open);
        open = p < 0 ? NO_BONE : (uint32_t)p;
    }
    return open;
}

/* The tree of root as ROOT / JOINT blocks, depth first with children in bone
 * order (as a recursive walk writes them, without the recursion: a 65 535-deep
 * chain costs what a flat list does), its bones appended to order[*n]. */
static void put_tree(writer *w, const joint_tree *tree, text *t, uint32_t root, uint32_t *order, uint32_t *n)
{
    uint32_t open = NO_BONE; /* the innermost joint whose block is open */
    for (uint32_t b = root; b != NO_BONE; b = next_in_tree(w, tree, root, b)) {
        int32_t p = amx_skeleton_bone_parent(w->skeleton, b);
        uint32_t parent = b == root || p < 0 ? NO_BONE : (uint32_t)p;
        open = close_joints(w, tree, t, open, parent);
        tree->depth[b] = parent == NO_BONE ? 0 : tree->depth[parent] + 1u;
        put_joint_header(w, t, b, tree->depth[b]);
        order[(*n)++] = b;
        open = b;
    }
    close_joints(w, tree, t, open, NO_BONE);
}

static void put_frame(writer *w, text *t, const uint32_t *order, uint32_t k)
{
    float time = frame_time_of(w, k);
    for (uint32_t j = 0; j < w->bones; j++) {
        uint32_t bone = order[j];
        amx_bone_desc b;
        amx_skeleton_bone(w->skeleton, bone, &b);
        amx_value v;
        amx_vec3 p = b.pos;
        amx_quat q = b.rot;
        if (w->pos[bone] && value_at(w->pos[bone], time, &v))
            p = v.as.v3;
        if (w->rot[bone] && value_at(w->rot[bone], time, &v))
            q = v.as.q;
        if (w->has_position[bone]) {
            float f = w->factor[bone];
            put_number(t, (double)(p.x * f)), put(t, " "), put_number(t, (double)(p.y * f)), put(t, " ");
            put_number(t, (double)(p.z * f)), put(t, " ");
        }
        float a[3];
        w->report.inexact_rotations += !angles_of(q, &w->order, w->search[bone], a);
        put_number(t, (double)a[0]), put(t, " "), put_number(t, (double)a[1]), put(t, " ");
        put_number(t, (double)a[2]);
        put(t, j + 1 < w->bones ? " " : "\n");
    }
}

/* order: [bones] for the joints' order; tree: its scratch. */
static void put_document(writer *w, text *t, uint32_t *order, joint_tree *tree)
{
    put(t, "HIERARCHY\n");
    uint32_t n = 0;
    build_tree(w, tree);
    for (uint32_t i = 0; i < w->bones; i++)
        if (amx_skeleton_bone_parent(w->skeleton, i) < 0)
            put_tree(w, tree, t, i, order, &n);
    char buf[96];
    snprintf(buf, sizeof buf, "MOTION\nFrames: %u\nFrame Time: ", w->frames);
    put(t, buf);
    put_number(t, w->frame_time);
    put(t, "\n");
    for (uint32_t k = 0; k < w->frames && !t->failed; k++)
        put_frame(w, t, order, k);
}

/* ---- entry points ---- */

static amx_result find_inputs(writer *w, const amx_asset *asset)
{
    uint32_t s = 0;
    if (amx_asset_skeleton_count(asset) == 0)
        return amx__fail(w->err, AMX_ERR_NOT_FOUND, "BVH write: the asset has no skeleton");
    if (w->options.skeleton && amx_asset_find_skeleton(asset, w->options.skeleton, &s) != AMX_OK)
        return amx__fail(w->err, AMX_ERR_NOT_FOUND, "BVH write: no skeleton '%s'", w->options.skeleton);
    w->skeleton = amx_asset_skeleton(asset, s);
    w->bones = amx_skeleton_bone_count(w->skeleton);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t a = 0;
    if (w->options.animation && amx_animation_set_find_animation(set, w->options.animation, &a) != AMX_OK)
        return amx__fail(w->err, AMX_ERR_NOT_FOUND, "BVH write: no animation '%s'", w->options.animation);
    w->anim = amx_animation_set_animation_count(set) > 0 ? amx_animation_set_animation(set, a) : NULL;
    return AMX_OK;
}

static amx_result check_options(const amx_bvh_write_options *o, euler_order *order, amx_error *err)
{
    if (!parse_order(o ? o->euler_order : NULL, order))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "BVH write: Euler order '%s' is not X, Y and Z in some order",
                         o->euler_order);
    if (o && (o->frame_rate < 0.0 || o->frame_rate > MAX_FRAME_RATE || isnan(o->frame_rate)))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "BVH write: frame rate %g Hz is not in (0, %g]", o->frame_rate,
                         MAX_FRAME_RATE);
    return AMX_OK;
}

/* Bytes of the per-bone arrays (one block: pos, rot, own_scale, factor, has_position, search). */
static size_t bone_bytes(uint32_t bones)
{
    return (size_t)bones * (2u * sizeof(const amx_track *) + 2u * sizeof(float) + 2u * sizeof(bool));
}

static amx_result bind_animation(writer *w)
{
    w->pos = (const amx_track **)amx__calloc(&w->alloc, bone_bytes(w->bones), _Alignof(const amx_track *));
    if (!w->pos)
        return amx__fail(w->err, AMX_ERR_OUT_OF_MEMORY, "BVH write: out of memory");
    w->rot = w->pos + w->bones;
    w->own_scale = (float *)(void *)(w->rot + w->bones);
    w->factor = w->own_scale + w->bones;
    w->has_position = (bool *)(void *)(w->factor + w->bones);
    w->search = w->has_position + w->bones;
    amx_result r = AMX_OK;
    for (uint32_t i = 0; w->anim && r == AMX_OK && i < amx_animation_track_count(w->anim); i++)
        r = bind_track(w, i);
    for (uint32_t i = 0; i < w->bones; i++)
        w->has_position[i] = w->pos[i] || amx_skeleton_bone_parent(w->skeleton, i) < 0;
    return r;
}

amx_result amx_bvh_write(const amx_asset *asset, const amx_bvh_write_options *options, const amx_allocator *allocator,
                         amx_buffer *out, amx_bvh_write_report *report, amx_error *err)
{
    writer w;
    memset(&w, 0, sizeof w);
    if (!asset || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "BVH write: NULL asset or output buffer");
    if (!amx__allocator_resolve(allocator, &w.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "BVH write: allocator with only one of alloc / free");
    amx_result r = check_options(options, &w.order, err);
    if (r != AMX_OK)
        return r;
    if (options)
        w.options = *options;
    w.choose_order = !w.options.euler_order;
    w.err = err;
    r = find_inputs(&w, asset);
    if (r == AMX_OK)
        r = bind_animation(&w);
    if (r == AMX_OK)
        r = check_bones(&w);
    if (r == AMX_OK)
        r = plan_frames(&w);
    if (r == AMX_OK)
        choose_order(&w);
    text t = {w.alloc, NULL, 0, 0, false};
    size_t order_bytes = (size_t)w.bones * 4u * sizeof(uint32_t); /* order, then the tree's three arrays */
    uint32_t *order = r == AMX_OK ? (uint32_t *)amx__alloc(&w.alloc, order_bytes, 4) : NULL;
    if (r == AMX_OK && !order)
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "BVH write: out of memory");
    if (r == AMX_OK) {
        joint_tree tree = {order + w.bones, order + 2u * (size_t)w.bones, order + 3u * (size_t)w.bones};
        put_document(&w, &t, order, &tree);
    }
    if (r == AMX_OK && t.failed)
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "BVH write: out of memory (%zu bytes of text)", t.size);
    if (r == AMX_OK) {
        w.report.joints = w.bones;
        w.report.frames = w.frames;
        w.report.frame_time = w.frame_time;
        *out = (amx_buffer){t.data, t.size, t.capacity, w.alloc};
        t.data = NULL;
        if (report)
            *report = w.report;
    }
    amx__free(&w.alloc, t.data, t.capacity);
    amx__free(&w.alloc, order, order_bytes);
    amx__free(&w.alloc, (void *)w.pos, bone_bytes(w.bones));
    return r;
}

amx_result amx_bvh_write_file(const amx_asset *asset, const char *path, const amx_bvh_write_options *options,
                              const amx_allocator *allocator, amx_bvh_write_report *report, amx_error *err)
{
    if (!path)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "BVH write: NULL path");
    amx_buffer b = {0};
    amx_result r = amx_bvh_write(asset, options, allocator, &b, report, err);
    if (r == AMX_OK)
        r = amx_write_file(path, b.data, b.size, err);
    amx_buffer_free(&b);
    return r;
}
