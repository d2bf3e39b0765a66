/* Transforms: local and world matrices against the formulas multiplied out
 * here with explicit elementary 4x4 matrices (in double), Euler orders,
 * lazy rebuilds (versions), hierarchy, setters, errors, mixer registration. */
#include <stdint.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/mixer.h"
#include "animix/result.h"
#include "animix/track.h"
#include "animix/transform.h"
#include "harness.h"

/* ---- reference matrices: row-major 4x4 doubles, column vectors ---- */

typedef struct mat4 {
    double m[4][4]; /* [row][column] */
} mat4;

static mat4 mat4_identity(void)
{
    mat4 r;
    memset(&r, 0, sizeof r);
    for (int i = 0; i < 4; i++)
        r.m[i][i] = 1.0;
    return r;
}

static mat4 mat4_mul(mat4 a, mat4 b)
{
    mat4 r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a.m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

static mat4 mul3(mat4 a, mat4 b, mat4 c) { return mat4_mul(mat4_mul(a, b), c); }

static mat4 T(double x, double y, double z)
{
    mat4 r = mat4_identity();
    r.m[0][3] = x;
    r.m[1][3] = y;
    r.m[2][3] = z;
    return r;
}

static mat4 S(double x, double y, double z)
{
    mat4 r = mat4_identity();
    r.m[0][0] = x;
    r.m[1][1] = y;
    r.m[2][2] = z;
    return r;
}

/* Right-handed elementary rotations. */
static mat4 Rx(double a)
{
    mat4 r = mat4_identity();
    r.m[1][1] = cos(a);
    r.m[1][2] = -sin(a);
    r.m[2][1] = sin(a);
    r.m[2][2] = cos(a);
    return r;
}

static mat4 Ry(double a)
{
    mat4 r = mat4_identity();
    r.m[0][0] = cos(a);
    r.m[0][2] = sin(a);
    r.m[2][0] = -sin(a);
    r.m[2][2] = cos(a);
    return r;
}

static mat4 Rz(double a)
{
    mat4 r = mat4_identity();
    r.m[0][0] = cos(a);
    r.m[0][1] = -sin(a);
    r.m[1][0] = sin(a);
    r.m[1][1] = cos(a);
    return r;
}

/* Rotation matrix of a unit quaternion (x, y, z, w). */
static mat4 Rq(double x, double y, double z, double w)
{
    mat4 r = mat4_identity();
    r.m[0][0] = 1.0 - 2.0 * (y * y + z * z);
    r.m[0][1] = 2.0 * (x * y - z * w);
    r.m[0][2] = 2.0 * (x * z + y * w);
    r.m[1][0] = 2.0 * (x * y + z * w);
    r.m[1][1] = 1.0 - 2.0 * (x * x + z * z);
    r.m[1][2] = 2.0 * (y * z - x * w);
    r.m[2][0] = 2.0 * (x * z - y * w);
    r.m[2][1] = 2.0 * (y * z + x * w);
    r.m[2][2] = 1.0 - 2.0 * (x * x + y * y);
    return r;
}

/* Every element of the 3x4 part; got is column-major, element (r, c) at m[3c + r]. */
static void check_matrix(const amx_mat34 *got, mat4 want, double eps, int line)
{
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 3; r++) {
            double g = (double)got->m[3 * c + r];
            CHECK_MSG(fabs(g - want.m[r][c]) <= eps, "line %d: element (%d,%d) = %.9g, expected %.9g", line, r, c, g,
                      want.m[r][c]);
        }
}
#define CHECK_MATRIX(got, want, eps) check_matrix((got), (want), (eps), __LINE__)

/* ---- a sample pose, as floats for the API and doubles for the reference ---- */

typedef struct pose {
    double pos[3], axis[3], angle, scale[3], pivot[3];
} pose;

static amx_quat pose_quat(const pose *p)
{
    double h = p->angle / 2.0;
    return amx_quat_make((float)(p->axis[0] * sin(h)), (float)(p->axis[1] * sin(h)), (float)(p->axis[2] * sin(h)),
                         (float)cos(h));
}

static amx_vec3 vec3_of(const double v[3]) { return amx_vec3_make((float)v[0], (float)v[1], (float)v[2]); }

/* The reference uses the float-rounded inputs the API received. */
static double f(double x) { return (double)(float)x; }

static mat4 pose_rotation(const pose *p)
{
    amx_quat q = pose_quat(p);
    return Rq((double)q.x, (double)q.y, (double)q.z, (double)q.w);
}

/* T(pos) * T(pivot) * R * S(scale) * T(-pivot) */
static mat4 pose_local(const pose *p, mat4 rotation)
{
    mat4 tp = T(f(p->pos[0]), f(p->pos[1]), f(p->pos[2]));
    mat4 tv = T(f(p->pivot[0]), f(p->pivot[1]), f(p->pivot[2]));
    mat4 sc = S(f(p->scale[0]), f(p->scale[1]), f(p->scale[2]));
    mat4 tnv = T(-f(p->pivot[0]), -f(p->pivot[1]), -f(p->pivot[2]));
    return mat4_mul(mul3(tp, tv, rotation), mat4_mul(sc, tnv));
}

static void apply_pose(amx_transform *t, const pose *p)
{
    CHECK_RESULT(amx_transform_set_pos(t, vec3_of(p->pos)), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_quat(t, pose_quat(p)), AMX_OK);
    CHECK_RESULT(amx_transform_set_scale(t, vec3_of(p->scale)), AMX_OK);
    CHECK_RESULT(amx_transform_set_pivot(t, vec3_of(p->pivot)), AMX_OK);
}

/* axis (1,2,2)/3 */
static const pose child_pose = {
    {1.0, 2.0, 3.0}, {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0}, 0.7, {2.0, 3.0, 0.5}, {0.5, -1.0, 2.0}};
/* scale (2,3,4), 0.5 rad about Z */
static const pose parent_pose = {{1.0, -2.0, 0.5}, {0.0, 0.0, 1.0}, 0.5, {2.0, 3.0, 4.0}, {0.0, 0.0, 0.0}};

/* ---- init and defaults ---- */

TEST(init_defaults_and_names)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    CHECK(t.mode == AMX_ROTATION_MODE_QUAT);
    CHECK(t.order == AMX_EULER_ORDER_XYZ);
    CHECK(t.inherit_scale);
    CHECK(t.parent == NULL);
    const amx_value *v = t.values;
    CHECK(v[AMX_TRANSFORM_POS].type == AMX_TYPE_VEC3 && v[AMX_TRANSFORM_POS].as.v3.x == 0.0f &&
          v[AMX_TRANSFORM_POS].as.v3.y == 0.0f && v[AMX_TRANSFORM_POS].as.v3.z == 0.0f);
    CHECK(v[AMX_TRANSFORM_ROTEULER].type == AMX_TYPE_VEC3 && v[AMX_TRANSFORM_ROTEULER].as.v3.y == 0.0f);
    CHECK(v[AMX_TRANSFORM_ROTQUAT].type == AMX_TYPE_QUAT && v[AMX_TRANSFORM_ROTQUAT].as.q.x == 0.0f &&
          v[AMX_TRANSFORM_ROTQUAT].as.q.w == 1.0f);
    CHECK(v[AMX_TRANSFORM_SCALE].type == AMX_TYPE_VEC3 && v[AMX_TRANSFORM_SCALE].as.v3.x == 1.0f &&
          v[AMX_TRANSFORM_SCALE].as.v3.y == 1.0f && v[AMX_TRANSFORM_SCALE].as.v3.z == 1.0f);
    CHECK(v[AMX_TRANSFORM_PIVOT].type == AMX_TYPE_VEC3 && v[AMX_TRANSFORM_PIVOT].as.v3.z == 0.0f);
    CHECK(t.defaults[AMX_TRANSFORM_POS] == amx_track_default_zero_vec3());
    CHECK(t.defaults[AMX_TRANSFORM_ROTEULER] == amx_track_default_zero_vec3());
    CHECK(t.defaults[AMX_TRANSFORM_ROTQUAT] == amx_track_default_identity_quat());
    CHECK(t.defaults[AMX_TRANSFORM_SCALE] == amx_track_default_one_vec3());
    CHECK(t.defaults[AMX_TRANSFORM_PIVOT] == amx_track_default_zero_vec3());
    CHECK_MATRIX(amx_transform_local_matrix(&t), mat4_identity(), 0.0);
    CHECK_MATRIX(amx_transform_world_matrix(&t), mat4_identity(), 0.0);
    CHECK(!amx_animatable_any_touched(&t.animatable));

    CHECK(strcmp(amx_transform_value_name(AMX_TRANSFORM_POS), "pos") == 0);
    CHECK(strcmp(amx_transform_value_name(AMX_TRANSFORM_ROTEULER), "roteuler") == 0);
    CHECK(strcmp(amx_transform_value_name(AMX_TRANSFORM_ROTQUAT), "rotquat") == 0);
    CHECK(strcmp(amx_transform_value_name(AMX_TRANSFORM_SCALE), "scale") == 0);
    CHECK(strcmp(amx_transform_value_name(AMX_TRANSFORM_PIVOT), "pivot") == 0);
    CHECK(amx_transform_value_name(AMX_TRANSFORM_VALUE_COUNT) == NULL);
    CHECK(strcmp(t.animatable.value_names[AMX_TRANSFORM_SCALE], "scale") == 0);
}

TEST(getters_read_what_setters_stored)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    /* The defaults: pos 0, euler 0, identity, scale 1, pivot 0. */
    CHECK(amx_transform_pos(&t).x == 0.0f && amx_transform_rot_quat(&t).w == 1.0f);
    CHECK(amx_transform_scale(&t).y == 1.0f && amx_transform_pivot(&t).z == 0.0f);
    CHECK_RESULT(amx_transform_set_pos(&t, amx_vec3_make(1.0f, 2.0f, 3.0f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_euler(&t, amx_vec3_make(0.1f, 0.2f, 0.3f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_quat(&t, amx_quat_make(0.0f, 0.0f, 2.0f, 0.0f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_scale(&t, amx_vec3_make(4.0f, 5.0f, 6.0f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_pivot(&t, amx_vec3_make(7.0f, 8.0f, 9.0f)), AMX_OK);
    amx_vec3 p = amx_transform_pos(&t), e = amx_transform_rot_euler(&t), s = amx_transform_scale(&t);
    amx_vec3 v = amx_transform_pivot(&t);
    amx_quat q = amx_transform_rot_quat(&t);
    CHECK(p.x == 1.0f && p.y == 2.0f && p.z == 3.0f);
    CHECK(e.x == 0.1f && e.y == 0.2f && e.z == 0.3f);
    CHECK(q.x == 0.0f && q.y == 0.0f && q.z == 2.0f && q.w == 0.0f); /* stored as given, not normalised */
    CHECK(s.x == 4.0f && s.y == 5.0f && s.z == 6.0f);
    CHECK(v.x == 7.0f && v.y == 8.0f && v.z == 9.0f);
}

TEST(init_with_custom_default_tracks)
{
    amx_value pos = amx_value_vec3(amx_vec3_make(5.0f, 6.0f, 7.0f));
    amx_track *track = NULL;
    CHECK_RESULT(amx_track_create_default(&pos, NULL, &track), AMX_OK);
    amx_transform_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.default_tracks[AMX_TRANSFORM_POS] = track;
    desc.no_inherit_scale = true;
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, &desc, NULL), AMX_OK);
    CHECK(!t.inherit_scale);
    CHECK(t.defaults[AMX_TRANSFORM_POS] == track);
    CHECK(amx_transform_pos(&t).y == 6.0f);
    CHECK_MATRIX(amx_transform_local_matrix(&t), T(5.0, 6.0, 7.0), 0.0);
    amx_track_free(track);
}

TEST(init_rejects_bad_desc)
{
    amx_transform t, before;
    memset(&before, 0x5a, sizeof before);
    amx_transform_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.default_tracks[AMX_TRANSFORM_ROTQUAT] = amx_track_default_zero_vec3(); /* wrong type */
    amx_error err;
    memset(&err, 0, sizeof err);
    t = before;
    CHECK_RESULT(amx_transform_init(&t, &desc, &err), AMX_ERR_TYPE_MISMATCH);
    CHECK_RESULT(err.code, AMX_ERR_TYPE_MISMATCH);
    CHECK(strstr(err.message, "rotquat") != NULL);
    CHECK(memcmp(&t, &before, sizeof t) == 0);
    memset(&desc, 0, sizeof desc);
    desc.default_tracks[AMX_TRANSFORM_SCALE] = amx_track_default_identity_quat();
    CHECK_RESULT(amx_transform_init(&t, &desc, NULL), AMX_ERR_TYPE_MISMATCH);
    memset(&desc, 0, sizeof desc);
    desc.mode = AMX_ROTATION_MODE_COUNT;
    CHECK_RESULT(amx_transform_init(&t, &desc, &err), AMX_ERR_INVALID_ARGUMENT);
    memset(&desc, 0, sizeof desc);
    desc.order = AMX_EULER_ORDER_COUNT;
    CHECK_RESULT(amx_transform_init(&t, &desc, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(memcmp(&t, &before, sizeof t) == 0);
    CHECK_RESULT(amx_transform_init(NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- local matrix ---- */

TEST(local_matrix_quat_mode_with_pivot)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    apply_pose(&t, &child_pose);
    mat4 want = pose_local(&child_pose, pose_rotation(&child_pose));
    CHECK_MATRIX(amx_transform_local_matrix(&t), want, 1e-5);
    /* A point: p -> pos + pivot + R S (p - pivot). The pivot itself maps to pos + pivot. */
    amx_vec3 moved = amx_mat34_transform_point(amx_transform_local_matrix(&t), vec3_of(child_pose.pivot));
    CHECK_NEAR(moved.x, 1.5, 1e-5);
    CHECK_NEAR(moved.y, 1.0, 1e-5);
    CHECK_NEAR(moved.z, 5.0, 1e-5);
    /* No touch since: the world matrix of a root is the local one. */
    CHECK_MATRIX(amx_transform_world_matrix(&t), want, 1e-5);
}

TEST(local_matrix_non_unit_quat_is_normalised)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    amx_quat q = pose_quat(&child_pose);
    CHECK_RESULT(amx_transform_set_rot_quat(&t, amx_quat_make(3.0f * q.x, 3.0f * q.y, 3.0f * q.z, 3.0f * q.w)),
                 AMX_OK);
    CHECK_MATRIX(amx_transform_local_matrix(&t), pose_rotation(&child_pose), 1e-5);
}

/* Euler order "ABC" => R = R_A(a) * R_B(b) * R_C(c), angles stored by axis. */
static mat4 euler_reference(const char *order, double ax, double ay, double az)
{
    mat4 r = mat4_identity();
    for (int i = 0; i < 3; i++) {
        switch (order[i]) {
        case 'X':
            r = mat4_mul(r, Rx(ax));
            break;
        case 'Y':
            r = mat4_mul(r, Ry(ay));
            break;
        default:
            r = mat4_mul(r, Rz(az));
            break;
        }
    }
    return r;
}

TEST(local_matrix_euler_all_orders)
{
    static const struct {
        amx_euler_order order;
        const char *axes;
    } orders[] = {
        {AMX_EULER_ORDER_XYZ, "XYZ"}, {AMX_EULER_ORDER_XZY, "XZY"}, {AMX_EULER_ORDER_YXZ, "YXZ"},
        {AMX_EULER_ORDER_YZX, "YZX"}, {AMX_EULER_ORDER_ZXY, "ZXY"}, {AMX_EULER_ORDER_ZYX, "ZYX"},
    };
    const float ax = 0.3f, ay = -0.7f, az = 1.1f;
    mat4 first = mat4_identity();
    for (size_t i = 0; i < sizeof orders / sizeof orders[0]; i++) {
        /* Through the desc ... */
        amx_transform_desc desc;
        memset(&desc, 0, sizeof desc);
        desc.mode = AMX_ROTATION_MODE_EULER;
        desc.order = orders[i].order;
        amx_transform t;
        CHECK_RESULT(amx_transform_init(&t, &desc, NULL), AMX_OK);
        CHECK_RESULT(amx_transform_set_rot_euler(&t, amx_vec3_make(ax, ay, az)), AMX_OK);
        mat4 rotation = euler_reference(orders[i].axes, (double)ax, (double)ay, (double)az);
        CHECK_MATRIX(amx_transform_local_matrix(&t), rotation, 1e-5);
        /* ... with pos, scale and pivot. */
        CHECK_RESULT(amx_transform_set_pos(&t, vec3_of(child_pose.pos)), AMX_OK);
        CHECK_RESULT(amx_transform_set_scale(&t, vec3_of(child_pose.scale)), AMX_OK);
        CHECK_RESULT(amx_transform_set_pivot(&t, vec3_of(child_pose.pivot)), AMX_OK);
        CHECK_MATRIX(amx_transform_local_matrix(&t), pose_local(&child_pose, rotation), 1e-5);
        /* ... and through set_mode from quaternion mode. */
        amx_transform u;
        CHECK_RESULT(amx_transform_init(&u, NULL, NULL), AMX_OK);
        CHECK_RESULT(amx_transform_set_rot_euler(&u, amx_vec3_make(ax, ay, az)), AMX_OK);
        CHECK_MATRIX(amx_transform_local_matrix(&u), mat4_identity(), 0.0); /* quat mode: identity */
        CHECK_RESULT(amx_transform_set_mode(&u, AMX_ROTATION_MODE_EULER, orders[i].order), AMX_OK);
        CHECK_MATRIX(amx_transform_local_matrix(&u), rotation, 1e-5);
        if (i == 0)
            first = rotation;
    }
    /* The orders really differ for these angles. */
    mat4 zyx = euler_reference("ZYX", (double)ax, (double)ay, (double)az);
    CHECK(fabs(first.m[0][1] - zyx.m[0][1]) > 0.1 || fabs(first.m[0][2] - zyx.m[0][2]) > 0.1);
}

TEST(set_mode_switches_rotation_and_keeps_components)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_quat(&t, pose_quat(&child_pose)), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_euler(&t, amx_vec3_make(0.0f, 0.0f, 0.5f)), AMX_OK);
    CHECK_MATRIX(amx_transform_local_matrix(&t), pose_rotation(&child_pose), 1e-5);
    uint64_t version = t.local_version;
    CHECK_RESULT(amx_transform_set_mode(&t, AMX_ROTATION_MODE_EULER, AMX_EULER_ORDER_ZXY), AMX_OK);
    CHECK_MATRIX(amx_transform_local_matrix(&t), Rz((double)0.5f), 1e-6);
    CHECK(t.local_version == version + 1);
    CHECK_RESULT(amx_transform_set_mode(&t, AMX_ROTATION_MODE_QUAT, AMX_EULER_ORDER_ZXY), AMX_OK);
    CHECK_MATRIX(amx_transform_local_matrix(&t), pose_rotation(&child_pose), 1e-5);
    CHECK_RESULT(amx_transform_set_mode(&t, AMX_ROTATION_MODE_COUNT, AMX_EULER_ORDER_XYZ), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_transform_set_mode(&t, AMX_ROTATION_MODE_EULER, AMX_EULER_ORDER_COUNT), AMX_ERR_INVALID_ARGUMENT);
    CHECK(t.mode == AMX_ROTATION_MODE_QUAT);
    CHECK_RESULT(amx_transform_set_mode(NULL, AMX_ROTATION_MODE_QUAT, AMX_EULER_ORDER_XYZ), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- world matrix ---- */

static void init_pair(amx_transform *parent, amx_transform *child, bool child_inherits)
{
    amx_transform_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.no_inherit_scale = !child_inherits;
    CHECK_RESULT(amx_transform_init(parent, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_init(child, &desc, NULL), AMX_OK);
    apply_pose(parent, &parent_pose);
    apply_pose(child, &child_pose);
    CHECK_RESULT(amx_transform_set_parent(child, parent), AMX_OK);
}

TEST(world_matrix_inherit_scale)
{
    amx_transform parent, child;
    init_pair(&parent, &child, true);
    mat4 w_parent = pose_local(&parent_pose, pose_rotation(&parent_pose));
    mat4 want = mat4_mul(w_parent, pose_local(&child_pose, pose_rotation(&child_pose)));
    CHECK_MATRIX(amx_transform_world_matrix(&child), want, 1e-4);
    CHECK_MATRIX(&parent.world, w_parent, 1e-5); /* the parent chain was updated first */
}

/* W_parent * T(pos) * S(parent scale)^-1 * T(pivot) * R * S * T(-pivot) */
static mat4 no_inherit_reference(mat4 w_parent, const double parent_inverse_scale[3])
{
    const pose *c = &child_pose;
    mat4 tp = T(f(c->pos[0]), f(c->pos[1]), f(c->pos[2]));
    mat4 unscale = S(parent_inverse_scale[0], parent_inverse_scale[1], parent_inverse_scale[2]);
    mat4 tv = T(f(c->pivot[0]), f(c->pivot[1]), f(c->pivot[2]));
    mat4 sc = S(f(c->scale[0]), f(c->scale[1]), f(c->scale[2]));
    mat4 tnv = T(-f(c->pivot[0]), -f(c->pivot[1]), -f(c->pivot[2]));
    mat4 left = mul3(w_parent, tp, unscale);
    return mat4_mul(mul3(left, tv, pose_rotation(c)), mat4_mul(sc, tnv));
}

TEST(world_matrix_no_inherit_scale)
{
    amx_transform parent, child;
    init_pair(&parent, &child, false);
    mat4 w_parent = pose_local(&parent_pose, pose_rotation(&parent_pose));
    const double inverse[3] = {1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0};
    CHECK_MATRIX(amx_transform_world_matrix(&child), no_inherit_reference(w_parent, inverse), 1e-4);
    /* The parent's scale is undone: the child's axes have lengths child scale (2, 3, 0.5). */
    const amx_mat34 *w = &child.world;
    for (int c = 0; c < 3; c++) {
        double len = sqrt((double)w->m[3 * c] * (double)w->m[3 * c] + (double)w->m[3 * c + 1] * (double)w->m[3 * c + 1] +
                          (double)w->m[3 * c + 2] * (double)w->m[3 * c + 2]);
        CHECK_NEAR(len, child_pose.scale[c], 1e-4);
    }
    /* A zero parent scale component inverts to 0. */
    CHECK_RESULT(amx_transform_set_scale(&parent, amx_vec3_make(2.0f, 0.0f, 4.0f)), AMX_OK);
    mat4 w_parent0 = mul3(T(f(parent_pose.pos[0]), f(parent_pose.pos[1]), f(parent_pose.pos[2])),
                          pose_rotation(&parent_pose), S(2.0, 0.0, 4.0)); /* parent pivot is 0 */
    const double inverse0[3] = {0.5, 0.0, 0.25};
    CHECK_MATRIX(amx_transform_world_matrix(&child), no_inherit_reference(w_parent0, inverse0), 1e-4);
}

TEST(world_matrix_three_levels)
{
    amx_transform a, b, c;
    init_pair(&a, &b, true);
    CHECK_RESULT(amx_transform_init(&c, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_set_pos(&c, amx_vec3_make(0.0f, 0.0f, 1.0f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&c, &b), AMX_OK);
    mat4 want = mul3(pose_local(&parent_pose, pose_rotation(&parent_pose)),
                     pose_local(&child_pose, pose_rotation(&child_pose)), T(0.0, 0.0, 1.0));
    CHECK_MATRIX(amx_transform_world_matrix(&c), want, 1e-4);
    CHECK(c.parent == &b && b.parent == &a && a.parent == NULL); /* links intact */
}

TEST(world_matrix_long_chain)
{
    enum { N = 2000 };
    static amx_transform chain[N];
    for (int i = 0; i < N; i++) {
        CHECK_RESULT(amx_transform_init(&chain[i], NULL, NULL), AMX_OK);
        CHECK_RESULT(amx_transform_set_pos(&chain[i], amx_vec3_make(1.0f, 0.0f, 0.0f)), AMX_OK);
        if (i > 0)
            CHECK_RESULT(amx_transform_set_parent(&chain[i], &chain[i - 1]), AMX_OK);
    }
    const amx_mat34 *w = amx_transform_world_matrix(&chain[N - 1]);
    CHECK_NEAR(w->m[9], (double)N, 0.0);
    CHECK_NEAR(w->m[10], 0.0, 0.0);
    CHECK_NEAR(chain[N / 2].world.m[9], (double)(N / 2 + 1), 0.0);
    int links_ok = 1;
    for (int i = 0; i < N; i++)
        links_ok &= chain[i].parent == (i > 0 ? &chain[i - 1] : NULL);
    CHECK(links_ok);
}

/* ---- lazy rebuilds ---- */

TEST(local_rebuilt_only_when_touched)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    uint64_t v0 = t.local_version;
    amx_transform_local_matrix(&t);
    amx_transform_local_matrix(&t);
    CHECK(t.local_version == v0);
    CHECK_RESULT(amx_transform_set_pos(&t, amx_vec3_make(1.0f, 2.0f, 3.0f)), AMX_OK);
    CHECK(amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_POS));
    CHECK(t.local_version == v0); /* lazy: nothing built yet */
    CHECK_MATRIX(amx_transform_local_matrix(&t), T(1.0, 2.0, 3.0), 0.0);
    CHECK(t.local_version == v0 + 1);
    CHECK(!amx_animatable_any_touched(&t.animatable)); /* flags cleared by the rebuild */
    CHECK(!amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_POS));
    amx_transform_local_matrix(&t);
    CHECK(t.local_version == v0 + 1);
    /* Several touches, one rebuild. */
    CHECK_RESULT(amx_transform_set_scale(&t, amx_vec3_make(2.0f, 2.0f, 2.0f)), AMX_OK);
    CHECK_RESULT(amx_transform_set_pivot(&t, amx_vec3_make(1.0f, 0.0f, 0.0f)), AMX_OK);
    amx_transform_local_matrix(&t);
    CHECK(t.local_version == v0 + 2);
    /* A value written directly and touched, as the mixer does. */
    t.values[AMX_TRANSFORM_POS].as.v3 = amx_vec3_make(-1.0f, 0.0f, 0.0f);
    amx_transform_local_matrix(&t);
    CHECK(t.local_version == v0 + 2);
    CHECK_NEAR(t.local.m[10], 2.0, 0.0); /* stale y of pos (1,2,3): not touched */
    amx_animatable_touch(&t.animatable, AMX_TRANSFORM_POS);
    /* L = T(-1,0,0) T(1,0,0) S(2) T(-1,0,0): translation -2 on x */
    mat4 want = mul3(T(-1.0, 0.0, 0.0), T(1.0, 0.0, 0.0), mat4_mul(S(2.0, 2.0, 2.0), T(-1.0, 0.0, 0.0)));
    CHECK_MATRIX(amx_transform_local_matrix(&t), want, 0.0);
    CHECK(t.local_version == v0 + 3);
}

TEST(world_rebuilt_only_when_local_or_parent_changes)
{
    amx_transform parent, child;
    init_pair(&parent, &child, true);
    amx_transform_world_matrix(&child);
    uint64_t cw = child.world_version, pw = parent.world_version;
    amx_transform_world_matrix(&child);
    amx_transform_world_matrix(&parent);
    CHECK(child.world_version == cw && parent.world_version == pw);

    /* The parent moves: querying the child rebuilds both. */
    CHECK_RESULT(amx_transform_set_pos(&parent, amx_vec3_make(10.0f, 0.0f, 0.0f)), AMX_OK);
    const amx_mat34 *w = amx_transform_world_matrix(&child);
    CHECK(parent.world_version == pw + 1 && child.world_version == cw + 1);
    pose moved = parent_pose;
    moved.pos[0] = 10.0;
    moved.pos[1] = 0.0;
    moved.pos[2] = 0.0;
    mat4 want = mat4_mul(pose_local(&moved, pose_rotation(&moved)), pose_local(&child_pose, pose_rotation(&child_pose)));
    CHECK_MATRIX(w, want, 1e-4);

    /* The child alone changes: the parent is not rebuilt. */
    CHECK_RESULT(amx_transform_set_scale(&child, amx_vec3_make(1.0f, 1.0f, 1.0f)), AMX_OK);
    amx_transform_world_matrix(&child);
    CHECK(parent.world_version == pw + 1 && child.world_version == cw + 2);

    /* The parent's world is queried first (its own rebuild), then the child
     * notices the new parent version. */
    CHECK_RESULT(amx_transform_set_pos(&parent, amx_vec3_make(0.0f, 0.0f, 0.0f)), AMX_OK);
    amx_transform_world_matrix(&parent);
    CHECK(parent.world_version == pw + 2 && child.world_version == cw + 2);
    amx_transform_world_matrix(&child);
    CHECK(child.world_version == cw + 3);

    /* Detaching rebuilds: the world is then the local matrix. */
    CHECK_RESULT(amx_transform_set_parent(&child, NULL), AMX_OK);
    w = amx_transform_world_matrix(&child);
    CHECK(child.world_version == cw + 4);
    CHECK(memcmp(w, &child.local, sizeof *w) == 0);
    /* Re-attaching too, even to a parent whose version happens to match. */
    CHECK_RESULT(amx_transform_set_parent(&child, &parent), AMX_OK);
    amx_transform_world_matrix(&child);
    CHECK(child.world_version == cw + 5);
}

TEST(set_parent_rejects_cycles)
{
    amx_transform a, b, c;
    CHECK_RESULT(amx_transform_init(&a, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_init(&b, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_init(&c, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&b, &a), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&c, &b), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&a, &a), AMX_ERR_CYCLE);
    CHECK_RESULT(amx_transform_set_parent(&a, &b), AMX_ERR_CYCLE);
    CHECK_RESULT(amx_transform_set_parent(&a, &c), AMX_ERR_CYCLE);
    CHECK(a.parent == NULL);
    CHECK_RESULT(amx_transform_set_parent(&c, &a), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&b, &c), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&c, &b), AMX_ERR_CYCLE);
    CHECK(c.parent == &a);
    CHECK_RESULT(amx_transform_set_parent(NULL, &a), AMX_ERR_INVALID_ARGUMENT);
}

/* ---- setters ---- */

TEST(setters_reject_non_finite)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    const float bad[3] = {(float)NAN, (float)INFINITY, -(float)INFINITY};
    for (int i = 0; i < 3; i++) {
        CHECK_RESULT(amx_transform_set_pos(&t, amx_vec3_make(0.0f, bad[i], 0.0f)), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_transform_set_rot_euler(&t, amx_vec3_make(bad[i], 0.0f, 0.0f)), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_transform_set_rot_quat(&t, amx_quat_make(0.0f, 0.0f, 0.0f, bad[i])), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_transform_set_scale(&t, amx_vec3_make(1.0f, 1.0f, bad[i])), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_transform_set_pivot(&t, amx_vec3_make(bad[i], bad[i], bad[i])), AMX_ERR_NON_FINITE);
    }
    CHECK(!amx_animatable_any_touched(&t.animatable));
    CHECK(amx_transform_pos(&t).y == 0.0f);
    CHECK(amx_transform_rot_quat(&t).w == 1.0f);
    CHECK(amx_transform_scale(&t).z == 1.0f);
    CHECK_RESULT(amx_transform_set_pos(NULL, amx_vec3_make(0.0f, 0.0f, 0.0f)), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_transform_set_rot_quat(NULL, amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f)), AMX_ERR_INVALID_ARGUMENT);
}

TEST(setters_touch_their_value)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_set_rot_euler(&t, amx_vec3_make(0.1f, 0.2f, 0.3f)), AMX_OK);
    CHECK(amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_ROTEULER));
    CHECK(!amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_POS));
    CHECK_RESULT(amx_transform_set_rot_quat(&t, amx_quat_make(0.0f, 0.0f, 0.0f, 1.0f)), AMX_OK);
    CHECK(amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_ROTQUAT));
    CHECK_RESULT(amx_transform_set_pivot(&t, amx_vec3_make(0.0f, 1.0f, 0.0f)), AMX_OK);
    CHECK(amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_PIVOT));
    CHECK(!amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_SCALE));
    CHECK(amx_transform_rot_euler(&t).z == 0.3f);
}

/* ---- mixer registration ---- */

/* A one-key CONSTANT track. */
static amx_track *constant_vec3(amx_vec3 v)
{
    const float times[1] = {0.0f};
    const amx_vec3 values[1] = {v};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = AMX_TYPE_VEC3;
    d.key_count = 1;
    d.times = times;
    d.values.v3 = values;
    amx_track *track = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &track, NULL), AMX_OK);
    return track;
}

static amx_track *constant_quat(amx_quat q)
{
    const float times[1] = {0.0f};
    const amx_quat values[1] = {q};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = AMX_TYPE_QUAT;
    d.key_count = 1;
    d.times = times;
    d.values.q = values;
    amx_track *track = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &track, NULL), AMX_OK);
    return track;
}

/* One animation animating node.pos, node.rotquat and node.pivot. */
static amx_animation_set *make_node_set(void)
{
    amx_track *tracks[3];
    tracks[0] = constant_vec3(amx_vec3_make(4.0f, 5.0f, 6.0f));
    tracks[1] = constant_quat(pose_quat(&child_pose));
    tracks[2] = constant_vec3(amx_vec3_make(0.0f, 0.0f, 0.0f));
    const char *const names[3] = {"node.pos", "node.rotquat", "node.pivot"};
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = "clip";
    ad.track_names = names;
    ad.tracks = tracks;
    ad.track_count = 3;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation *const anims[1] = {anim};
    amx_animation_set_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.animations = anims;
    sd.animation_count = 1;
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    return set;
}

TEST(register_names_and_mixer_drive)
{
    amx_animation_set *set = make_node_set();
    amx_mixer *mixer = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, set), AMX_OK);
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    int32_t ids[AMX_TRANSFORM_VALUE_COUNT] = {9, 9, 9, 9, 9};
    CHECK_RESULT(amx_transform_register(&t, mixer, "node.", false, ids), AMX_OK);
    uint32_t pos = 0, rot = 0, pivot = 0;
    CHECK_RESULT(amx_animation_set_find_channel(set, "node.pos", &pos), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_channel(set, "node.rotquat", &rot), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_channel(set, "node.pivot", &pivot), AMX_OK);
    CHECK_EQ_INT(ids[AMX_TRANSFORM_POS], pos);
    CHECK_EQ_INT(ids[AMX_TRANSFORM_ROTEULER], -1);
    CHECK_EQ_INT(ids[AMX_TRANSFORM_ROTQUAT], rot);
    CHECK_EQ_INT(ids[AMX_TRANSFORM_SCALE], -1);
    CHECK_EQ_INT(ids[AMX_TRANSFORM_PIVOT], pivot);

    /* Play the clip: the values are written and touched, the matrix follows. */
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, 0.0f), AMX_OK);
    amx_transform_local_matrix(&t);
    uint64_t version = t.local_version;
    amx_mixer_eval(mixer, AMX_EVAL_GLOBAL);
    CHECK(amx_animatable_is_touched(&t.animatable, AMX_TRANSFORM_POS));
    CHECK(amx_transform_pos(&t).x == 4.0f);
    mat4 want = mat4_mul(T(4.0, 5.0, 6.0), pose_rotation(&child_pose));
    CHECK_MATRIX(amx_transform_local_matrix(&t), want, 1e-5);
    CHECK(t.local_version == version + 1);

    /* Without a prefix no name matches. */
    amx_transform u;
    CHECK_RESULT(amx_transform_init(&u, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_register(&u, mixer, NULL, true, ids), AMX_OK);
    for (int i = 0; i < AMX_TRANSFORM_VALUE_COUNT; i++)
        CHECK_EQ_INT(ids[i], -1);
    CHECK_RESULT(amx_transform_register(NULL, mixer, "node.", false, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST_MAIN(TEST_ENTRY(init_defaults_and_names), TEST_ENTRY(getters_read_what_setters_stored), TEST_ENTRY(init_with_custom_default_tracks),
          TEST_ENTRY(init_rejects_bad_desc), TEST_ENTRY(local_matrix_quat_mode_with_pivot),
          TEST_ENTRY(local_matrix_non_unit_quat_is_normalised), TEST_ENTRY(local_matrix_euler_all_orders),
          TEST_ENTRY(set_mode_switches_rotation_and_keeps_components), TEST_ENTRY(world_matrix_inherit_scale),
          TEST_ENTRY(world_matrix_no_inherit_scale), TEST_ENTRY(world_matrix_three_levels),
          TEST_ENTRY(world_matrix_long_chain), TEST_ENTRY(local_rebuilt_only_when_touched),
          TEST_ENTRY(world_rebuilt_only_when_local_or_parent_changes), TEST_ENTRY(set_parent_rejects_cycles),
          TEST_ENTRY(setters_reject_non_finite), TEST_ENTRY(setters_touch_their_value),
          TEST_ENTRY(register_names_and_mixer_drive))
