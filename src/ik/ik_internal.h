/* Internal helpers of the IK jobs: the rig a solver core reads (either
 * form), reading a bone's rotation, frame and joint, writing a weighted
 * result, small vector geometry (float, and 4-float vectors from
 * ik_simd.h), the validators' checks and the pose form's sub-tree update.
 * The per-solve ones are inline and read the skeleton's, the instance's or
 * the pose's arrays directly (skeleton_internal.h), so an instance solve
 * makes no call into the skeleton or transform modules except
 * amx_animatable_touch per written bone. Not installed. */
#ifndef AMX_IK_INTERNAL_H
#define AMX_IK_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "animix/ik.h"
#include "ik/ik_math.h"
#include "ik/ik_simd.h"
#include "skeleton/skeleton_internal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* A solver core shared by the instance and the pose form: inlined into each
 * form's run function (GCC / Clang), so the form's rig is known there and the
 * job's fields are read in place rather than copied for a call. */
#if defined(__GNUC__)
#define AMX__IK_CORE static inline __attribute__((always_inline))
#else
#define AMX__IK_CORE static inline
#endif

/* Squared lengths below this count as zero. */
#define AMX__IK_TINY2 1e-24f

/* Where a solve reads the animated pose, whichever form holds it: the model
 * matrices, the skeleton's bones (parents; rest rotations for the chain's
 * limits) and per bone its animated local rotation and pivot - from the
 * transforms' rotquat and pivot values in the instance form, from the pose's
 * rotations and the skeleton's rest pivots in the pose form. The solvers
 * (amx__ik_*_solve) read only through this and return rotations; the forms
 * differ in where they write them. */
typedef struct amx__ik_rig {
    const amx_bone_desc *bones;      /* [bone_count] the skeleton's */
    const amx_mat34 *model;          /* [bone_count] model matrices of the animated pose */
    const amx_transform *transforms; /* instance form, else NULL */
    const amx_quat *rotations;       /* pose form: the pose's local rotations */
} amx__ik_rig;

/* A solved bone: its animated local rotation R (normalised) and the solution. */
typedef struct amx__ik_solved {
    amx_quat local, solved;
} amx__ik_solved;

/* An orthonormal right-handed basis: the columns of a rotation matrix. */
typedef struct amx__ik_basis {
    amx_vec3 x, y, z;
} amx__ik_basis;

/* A bone as the CCD chain sees it (ik.h): its animated local rotation R
 * (normalised), the rotation P of the frame R acts in, and its joint J. */
typedef struct amx__ik_bone {
    amx_quat local;
    amx_quat frame;
    amx_vec3 joint;
} amx__ik_bone;

/* Gram-Schmidt on the X and Y columns of a model matrix's 3x3 part, Z = X x Y;
 * false when they are degenerate (a zero, non-finite or parallel column). */
static inline bool amx__ik_orthonormal(const amx_mat34 *m, amx__ik_basis *out)
{
    amx_vec3 cx = ik_v(m->m[0], m->m[1], m->m[2]), cy = ik_v(m->m[3], m->m[4], m->m[5]);
    float lx2 = ik_dot(cx, cx), ly2 = ik_dot(cy, cy);
    if (!(lx2 > 1e-20f) || !(ly2 > 1e-20f) || !isfinite(lx2) || !isfinite(ly2))
        return false;
    amx_vec3 x = ik_scale(cx, 1.0f / sqrtf(lx2));
    amx_vec3 y = ik_sub(cy, ik_scale(x, ik_dot(cy, x)));
    float oy2 = ik_dot(y, y);
    if (!(oy2 > 1e-8f * ly2))
        return false;
    out->x = x;
    out->y = ik_scale(y, 1.0f / sqrtf(oy2));
    out->z = ik_cross(out->x, out->y);
    return true;
}
/* The basis of amx_quat_from_mat34(m), for the degenerate matrices. */
void amx__ik_basis_fallback(const amx_mat34 *m, amx__ik_basis *out);
/* The rotation of a model matrix's orthonormalised 3x3 part, as a quaternion
 * (amx_quat_from_mat34 when degenerate). */
amx_quat amx__ik_frame_of(const amx_mat34 *m);
/* Reads bone `bone` (valid index) as the chain sees it. */
void amx__ik_bone_read(const amx__ik_rig *rig, uint32_t bone, amx__ik_bone *out);

/* The animated local rotation of bone `bone` (valid index), normalised. */
static inline amx_quat amx__ik_rig_rotation(const amx__ik_rig *rig, uint32_t bone)
{
    return ik_qnormalize(rig->transforms ? rig->transforms[bone].values[AMX_TRANSFORM_ROTQUAT].as.q
                                         : rig->rotations[bone]);
}
/* Its pivot: the transform's value, or the skeleton's rest pivot. */
static inline amx_vec3 amx__ik_rig_pivot(const amx__ik_rig *rig, uint32_t bone)
{
    return rig->transforms ? rig->transforms[bone].values[AMX_TRANSFORM_PIVOT].as.v3 : rig->bones[bone].pivot;
}
/* Joint of bone `bone` (valid index): M * pivot. */
static inline amx_vec3 amx__ik_joint(const amx__ik_rig *rig, uint32_t bone)
{
    return ik_transform_point(&rig->model[bone], amx__ik_rig_pivot(rig, bone));
}

/* A bone as the latency-arranged solvers read it: its rotation R as stored
 * (any non-zero length; a zero or non-finite one reads as the identity) with
 * 1 / |R|^2 and 1 / |R|, its frame P and its joint. */
typedef struct amx__ik_raw_bone {
    amx_quat rotation;
    float inv_norm2, inv_norm;
    amx__ik_basis frame;
    amx_vec3 joint;
} amx__ik_raw_bone;

/* Reads bone `bone` (valid index) so, without its joint; _bone_read with it. */
static inline void amx__ik_raw_frame_read(const amx__ik_rig *rig, uint32_t bone, amx__ik_raw_bone *out)
{
    int32_t parent = rig->bones[bone].parent;
    amx_quat q = rig->transforms ? rig->transforms[bone].values[AMX_TRANSFORM_ROTQUAT].as.q : rig->rotations[bone];
    float n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (!(n2 > 1e-30f) || !isfinite(n2)) { /* as ik_qnormalize */
        q = ik_qidentity();
        n2 = 1.0f;
    }
    out->rotation = q;
    out->inv_norm2 = 1.0f / n2;
    out->inv_norm = 1.0f / sqrtf(n2);
    if (parent < 0) {
        out->frame.x = ik_v(1.0f, 0.0f, 0.0f);
        out->frame.y = ik_v(0.0f, 1.0f, 0.0f);
        out->frame.z = ik_v(0.0f, 0.0f, 1.0f);
    } else if (!amx__ik_orthonormal(&rig->model[parent], &out->frame)) {
        amx__ik_basis_fallback(&rig->model[parent], &out->frame);
    }
}
/* Stores the rotation written for a solved bone, slerp(R, solved, weight)
 * (weight > 0), at dst: weight 1 gives solved in R's hemisphere, computed on
 * 4-float vectors and stored with one 16-byte store (a solve that reads it
 * back with one 16-byte load, as the next frame's or the next job's does,
 * then has it forwarded from the store). */
static inline void amx__ik_store_blend(amx_quat *dst, const amx__ik_solved *s, float weight)
{
    if (weight < 1.0f) {
        *dst = amx_quat_slerp(s->local, s->solved, weight);
        return;
    }
    ik4 q = ik4_from_quat(s->solved);
    if (ik4_dot4(q, ik4_from_quat(s->local)) < 0.0f)
        q = ik4_sub(ik4_splat(0.0f), q);
    ik4_store4(&dst->x, q);
}

/* Instance form: writes amx__ik_store_blend as the bone's rotquat, as
 * amx_transform_set_rot_quat does (value, then touch) without its finiteness
 * check: a solved or slerped unit quaternion is finite. Weight 0 writes
 * nothing. */
static inline void amx__ik_write(amx_transform *t, const amx__ik_solved *s, float weight)
{
    if (weight <= 0.0f)
        return;
    amx__ik_store_blend(&t->values[AMX_TRANSFORM_ROTQUAT].as.q, s, weight);
    amx_animatable_touch(&t->animatable, AMX_TRANSFORM_ROTQUAT);
}

/* The instance form's rig: instance `inst`'s values and model matrices.
 * The caller first reads every bone the solve reads through
 * amx_skeleton_instance_bone (amx__ik_instance_sync), the accessor that
 * brings a bone's transform up to date wherever the instance keeps newer
 * values, so the rig may then read the transforms directly. */
static inline void amx__ik_instance_sync(amx_skeleton_instance *inst, uint32_t bone)
{
    (void)amx_skeleton_instance_bone(inst, bone);
}
/* The instance form's rig: instance `inst`'s values and model matrices. */
static inline amx__ik_rig amx__ik_instance_rig(const amx_skeleton_instance *inst)
{
    amx__ik_rig rig = {inst->skeleton->bones, inst->model, inst->bones, NULL};
    return rig;
}

/* A unit vector perpendicular to the non-zero v. */
amx_vec3 amx__ik_perpendicular(amx_vec3 v);

/* Shortest rotation taking the direction of `from` onto that of `to`:
 * q = (a x b, |a||b| + a.b) normalised, the rotation of the angle between a
 * and b about a x b (half-angle form, no trigonometry); identity when either
 * is (nearly) zero; a half turn about a perpendicular axis when they are
 * opposite. */
static inline amx_quat amx__ik_rotation_between(amx_vec3 from, amx_vec3 to)
{
    float f2 = ik_dot(from, from), t2 = ik_dot(to, to);
    if (f2 <= AMX__IK_TINY2 || t2 <= AMX__IK_TINY2)
        return ik_qidentity();
    float lengths = sqrtf(f2 * t2), w = lengths + ik_dot(from, to);
    if (w < 1e-6f * lengths) {
        amx_vec3 axis = amx__ik_perpendicular(from);
        return ik_q(axis.x, axis.y, axis.z, 0.0f);
    }
    amx_vec3 c = ik_cross(from, to);
    return ik_qnormalize(ik_q(c.x, c.y, c.z, w));
}

/* The shortest rotation of amx__ik_rotation_between, unnormalised, from the
 * squared lengths and lengths = |from||to| the caller has: q = (a x b,
 * |a||b| + a.b), or the identity / the half turn as there; *norm2 = |q|^2
 * (> 0). A caller rotating with it uses ik_rotate_scaled and divides by
 * *norm2, or normalises q by 1 / sqrt(*norm2) off its critical path. */
static inline amx_quat amx__ik_arc(amx_vec3 from, amx_vec3 to, float from2, float to2, float lengths, float *norm2)
{
    *norm2 = 1.0f;
    if (from2 <= AMX__IK_TINY2 || to2 <= AMX__IK_TINY2)
        return ik_qidentity();
    float w = lengths + ik_dot(from, to);
    if (w < 1e-6f * lengths) {
        amx_vec3 axis = amx__ik_perpendicular(from);
        return ik_q(axis.x, axis.y, axis.z, 0.0f);
    }
    amx_vec3 c = ik_cross(from, to);
    *norm2 = w * w + ik_dot(c, c);
    return ik_q(c.x, c.y, c.z, w);
}

/* The signed angle about the unit axis u from p to q (both projected on the
 * plane perpendicular to u, as amx__ik_angle_about) as an unnormalised
 * half-angle pair: a positive multiple of (cos, sin)(angle / 2), of length
 * sqrt(2 r (r + |d|)) with r = |pp| |qp| <= |p| |q| (pp, qp the projections,
 * d = pp.qp, s = u.(pp x qp)): (r + d, s) for d >= 0, else
 * (|s|, sign(s) (r - d)), each free of cancellation. For p and q of length
 * <= 1 with defined projections (longer than 1e-5 of their vector) the
 * pair's squared length lies in [2e-20 |p|^2 |q|^2, 4]: the caller's final
 * normalisation then needs no range check. (1, 0) and false when a
 * projection is (nearly) zero. */
static inline bool amx__ik_half_pair_about(amx_vec3 p, amx_vec3 q, amx_vec3 u, float *c, float *s)
{
    amx_vec3 pp = ik_sub(p, ik_scale(u, ik_dot(p, u))), qp = ik_sub(q, ik_scale(u, ik_dot(q, u)));
    float p2 = ik_dot(pp, pp), q2 = ik_dot(qp, qp);
    *c = 1.0f;
    *s = 0.0f;
    if (!(p2 > AMX__IK_TINY2 && p2 > 1e-10f * ik_dot(p, p)) || !(q2 > AMX__IK_TINY2 && q2 > 1e-10f * ik_dot(q, q)))
        return false;
    float d = ik_dot(pp, qp), sn = ik_dot(u, ik_cross(pp, qp)), r = sqrtf(d * d + sn * sn);
    *c = d >= 0.0f ? r + d : fabsf(sn);
    *s = d >= 0.0f ? sn : copysignf(r - d, sn);
    return true;
}

/* 1 / |v| for a vector, 0 for a (nearly) zero one. */
static inline float amx__ik_inv_length(amx_vec3 v)
{
    float l2 = ik_dot(v, v);
    return l2 > AMX__IK_TINY2 ? 1.0f / sqrtf(l2) : 0.0f;
}

/* Signed angle about the unit axis u from p to q, both projected on the plane
 * perpendicular to u; false (angle 0) when a projection is (nearly) zero. */
bool amx__ik_angle_about(amx_vec3 p, amx_vec3 q, amx_vec3 u, float *angle);
/* P v and P^-1 v. */
static inline amx_vec3 amx__ik_basis_apply(const amx__ik_basis *p, amx_vec3 v)
{
    return ik_add(ik_add(ik_scale(p->x, v.x), ik_scale(p->y, v.y)), ik_scale(p->z, v.z));
}
static inline amx_vec3 amx__ik_basis_unapply(const amx__ik_basis *p, amx_vec3 v)
{
    return ik_v(ik_dot(p->x, v), ik_dot(p->y, v), ik_dot(p->z, v));
}

/* (P^-1 D.xyz, D.w) R, not normalised: R_solved up to its length. */
static inline amx_quat amx__ik_basis_corrected_raw(const amx__ik_basis *frame, amx_quat rotation, amx_quat d)
{
    amx_vec3 v = amx__ik_basis_unapply(frame, ik_v(d.x, d.y, d.z));
    return ik_qmul(ik_q(v.x, v.y, v.z, d.w), rotation);
}

/* Rotation about the unit axis u by the angle of the unit half-angle pair
 * (c, s) = (cos, sin)(angle / 2). */
static inline amx_quat amx__ik_half_angle_quat(amx_vec3 u, float c, float s)
{
    return ik_q(u.x * s, u.y * s, u.z * s, c);
}

/* (c, s) turned further by `angle` (half-angle pairs multiply as complex
 * numbers); no trigonometry when the angle is 0. */
static inline void amx__ik_half_angle_add(float angle, float *c, float *s)
{
    if (angle == 0.0f)
        return;
    float ca = cosf(0.5f * angle), sa = sinf(0.5f * angle), c0 = *c;
    *c = c0 * ca - *s * sa;
    *s = *s * ca + c0 * sa;
}


/* p rotated by q about the centre c. */
static inline amx_vec3 amx__ik_rotate_about(amx_quat q, amx_vec3 c, amx_vec3 p)
{
    return ik_add(c, ik_rotate(q, ik_sub(p, c)));
}

static inline bool amx__ik_finite3(amx_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static inline bool amx__ik_is_zero3(amx_vec3 v) { return ik_dot(v, v) <= AMX__IK_TINY2; }

/* Checks shared by the validators, inline on the skeleton's own arrays
 * (skeleton_internal.h): AMX_ERR_INDEX_RANGE for a bad index. */
static inline amx_result amx__ik_check_index(const amx_skeleton *s, uint32_t bone)
{
    return bone < s->bone_count ? AMX_OK : AMX_ERR_INDEX_RANGE;
}
/* AMX_ERR_PARENT_ORDER unless `bone` is strictly below `ancestor` (valid
 * indices; parents precede children, so the walk up stops below the ancestor's index). */
static inline amx_result amx__ik_check_below(const amx_skeleton *s, uint32_t bone, uint32_t ancestor)
{
    if (bone <= ancestor)
        return AMX_ERR_PARENT_ORDER;
    const amx_bone_desc *bones = s->bones;
    int32_t b = (int32_t)bone;
    while (b > (int32_t)ancestor)
        b = bones[b].parent;
    return b == (int32_t)ancestor ? AMX_OK : AMX_ERR_PARENT_ORDER;
}
/* AMX_ERR_UNSUPPORTED for a bone (valid index) in Euler rotation mode. */
static inline amx_result amx__ik_check_quat_mode(const amx_skeleton_instance *inst, uint32_t bone)
{
    return inst->bones[bone].mode == AMX_ROTATION_MODE_QUAT ? AMX_OK : AMX_ERR_UNSUPPORTED;
}
/* AMX_ERR_NON_FINITE for NaN/inf, AMX_ERR_INVALID_WEIGHT outside [0, 1]. */
static inline amx_result amx__ik_check_weight(float weight)
{
    if (!isfinite(weight))
        return AMX_ERR_NON_FINITE;
    return weight >= 0.0f && weight <= 1.0f ? AMX_OK : AMX_ERR_INVALID_WEIGHT;
}
/* Bone (valid index) computed at the current LOD distance. */
static inline bool amx__ik_computed(const amx_skeleton_instance *inst, uint32_t bone)
{
    return (inst->state[bone] & AMX__BONE_COMPUTED) != 0;
}

/* ---- the solvers' 4-float forms (ik_simd.h) ---- */

/* Column c (0..3) of a 3x4 matrix (lane w 0). */
static inline ik4 amx__ik_col(const amx_mat34 *m, int c) { return ik4_load3(&m->m[3 * c]); }

/* The inverse of a parent frame P = [x y z] (amx__ik_orthonormal's basis)
 * in a form that needs no normalisation before use: P^-1 = S B^T with
 * B = [c_x, y', c_x x y'] unnormalised and S = diag(1 / |c_x|, 1 / |y'|,
 * 1 / (|c_x| |y'|)). col0..col2 hold B^T's columns (B's rows, lane w 0),
 * scale the diagonal of S (lane w 1). */
typedef struct amx__ik_inverse4 {
    ik4 col0, col1, col2, scale;
} amx__ik_inverse4;

/* amx__ik_orthonormal's Gram-Schmidt as an amx__ik_inverse4: with
 * a = (c_y.c_x) / |c_x|^2, y' = c_y - a c_x (= c_y - (c_y.x) x for
 * x = c_x / |c_x|) and z' = c_x x y', so P^-1 v needs only the one
 * normalisation S after the products with B^T, which do not wait for the
 * square roots. false when the columns are degenerate (amx__ik_orthonormal's
 * tests: a zero, non-finite or parallel column). */
static inline bool amx__ik_frame_inverse4(const amx_mat34 *m, amx__ik_inverse4 *out)
{
    ik4 cx = amx__ik_col(m, 0), cy = amx__ik_col(m, 1);
    float lx2 = ik4_dot3(cx, cx), ly2 = ik4_dot3(cy, cy), xy = ik4_dot3(cx, cy);
    if (!(lx2 > 1e-20f) || !(ly2 > 1e-20f) || !isfinite(lx2) || !isfinite(ly2))
        return false;
    ik4 y = ik4_sub(cy, ik4_scale(cx, xy / lx2));
    float oy2 = ik4_dot3(y, y);
    if (!(oy2 > 1e-8f * ly2))
        return false;
    ik4 inv = ik4_div(ik4_splat(1.0f), ik4_sqrt(ik4_set(lx2, oy2, lx2, 1.0f))); /* 1 / |c_x|, 1 / |y'|, 1 / |c_x|, 1 */
    out->scale = ik4_mul(inv, IK4_SWIZZLE(inv, 3, 3, 1, 3));                        /* lane w 1 */
    ik4_transpose3(cx, y, ik4_cross(cx, y), &out->col0, &out->col1, &out->col2);
    return true;
}

/* amx__ik_raw_bone on 4-float vectors, the frame as its inverse. */
typedef struct amx__ik_raw4 {
    ik4 rotation;
    float inv_norm2, inv_norm;
    amx__ik_inverse4 frame_inverse;
} amx__ik_raw4;

static inline void amx__ik_raw4_read(const amx__ik_rig *rig, uint32_t bone, amx__ik_raw4 *out)
{
    int32_t parent = rig->bones[bone].parent;
    ik4 q = ik4_load4(rig->transforms ? &rig->transforms[bone].values[AMX_TRANSFORM_ROTQUAT].as.q.x
                                      : &rig->rotations[bone].x);
    float n2 = ik4_dot4(q, q);
    if (!(n2 > 1e-30f) || !isfinite(n2)) { /* as ik_qnormalize */
        q = ik4_set(0.0f, 0.0f, 0.0f, 1.0f);
        n2 = 1.0f;
    }
    out->rotation = q;
    out->inv_norm2 = 1.0f / n2;
    out->inv_norm = 1.0f / sqrtf(n2);
    amx__ik_inverse4 *inv = &out->frame_inverse;
    if (parent >= 0 && amx__ik_frame_inverse4(&rig->model[parent], inv))
        return;
    amx__ik_basis b = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
    if (parent >= 0)
        amx__ik_basis_fallback(&rig->model[parent], &b);
    ik4_transpose3(ik4_from_vec3(b.x), ik4_from_vec3(b.y), ik4_from_vec3(b.z), &inv->col0, &inv->col1, &inv->col2);
    inv->scale = ik4_splat(1.0f);
}
/* P^-1 v = S (B^T v) (amx__ik_inverse4; lane w +-0 for finite v). */
static inline ik4 amx__ik_unapply4(const amx__ik_inverse4 *p, ik4 v)
{
    return ik4_mul(p->scale, ik4_combine3(p->col0, p->col1, p->col2, v));
}
/* amx__ik_half_pair_about from dot products instead of the projections (a
 * shorter chain of dependent operations; the projections' lengths then
 * cancel, so the 1e-5 test is only as fine as the rounding of
 * |p|^2 - (p.u)^2 allows): with pp = p - (p.u) u, qp likewise,
 * |pp|^2 = p.p - (p.u)^2, |qp|^2 likewise, and the caller's
 * d = pp.qp = p.(q - (q.u) u) and sn = u.(pp x qp) = p.(q x u). */
static inline bool amx__ik_half_pair_of_dots(float pu, float pp, float qu, float qq, float d, float sn, float *c,
                                             float *s)
{
    float p2 = pp - pu * pu, q2 = qq - qu * qu;
    *c = 1.0f;
    *s = 0.0f;
    if (!(p2 > AMX__IK_TINY2 && p2 > 1e-10f * pp) || !(q2 > AMX__IK_TINY2 && q2 > 1e-10f * qq))
        return false;
    float r = sqrtf(d * d + sn * sn);
    *c = d >= 0.0f ? r + d : fabsf(sn);
    *s = d >= 0.0f ? sn : copysignf(r - d, sn);
    return true;
}

/* ---- the pose form ---- */

/* AMX_ERR_INVALID_ARGUMENT unless skeleton, pose and model are set, the pose
 * has the skeleton's bone count and flags holds only AMX_IK_POSE_* bits. */
static inline amx_result amx__ik_check_pose_form(const amx_skeleton *s, const amx_pose *pose,
                                                 const amx_mat34 *model, uint32_t flags)
{
    if (!s || !pose || !model || !pose->rotations || pose->bone_count != s->bone_count ||
        (flags & ~AMX_IK_POSE_KEEP_MODEL) != 0)
        return AMX_ERR_INVALID_ARGUMENT;
    return AMX_OK;
}
/* A running finiteness check of many floats, 4 at a time: the lanes of
 * sum(x - x), 0 while every x is finite, NaN once one is NaN or infinite (x - x
 * is not folded without -ffinite-math-only). One reduction at the end. */
typedef struct amx__ik_finite {
    ik4 sum;
} amx__ik_finite;

static inline amx__ik_finite amx__ik_finite_start(void)
{
    amx__ik_finite f = {ik4_splat(0.0f)};
    return f;
}
/* 4 floats at p (unaligned). */
static inline void amx__ik_finite_add4(amx__ik_finite *f, const float *p)
{
    ik4 v = ik4_load4(p);
    f->sum = ik4_add(f->sum, ik4_sub(v, v));
}
static inline void amx__ik_finite_add_quat(amx__ik_finite *f, const amx_quat *q) { amx__ik_finite_add4(f, &q->x); }
static inline void amx__ik_finite_add_mat(amx__ik_finite *f, const amx_mat34 *m)
{
    amx__ik_finite_add4(f, m->m);
    amx__ik_finite_add4(f, m->m + 4);
    amx__ik_finite_add4(f, m->m + 8);
}
/* The model matrix of `bone` and (when it has one) its parent's. */
static inline void amx__ik_finite_add_frame(amx__ik_finite *f, const amx_skeleton *s, const amx_mat34 *model,
                                            uint32_t bone)
{
    int32_t parent = s->bones[bone].parent;
    amx__ik_finite_add_mat(f, &model[bone]);
    if (parent >= 0)
        amx__ik_finite_add_mat(f, &model[parent]);
}
/* The vec3 fields and float fields of a job, each read as it is typically
 * written (a vec3 by an 8- and a 4-byte access, a float by a 4-byte one):
 * a caller that has just stored them then has the loads forwarded from its
 * stores, where 16-byte reads across several fields would wait for them to
 * reach the cache. */
static inline void amx__ik_finite_add_vec3(amx__ik_finite *f, const amx_vec3 *v)
{
    ik4 a = ik4_load3(&v->x);
    f->sum = ik4_add(f->sum, ik4_sub(a, a));
}
static inline void amx__ik_finite_add_floats(amx__ik_finite *f, float a, float b, float c)
{
    ik4 v = ik4_set(a, b, c, 0.0f);
    f->sum = ik4_add(f->sum, ik4_sub(v, v));
}
/* Every float added was finite. */
static inline bool amx__ik_finite_ok(const amx__ik_finite *f) { return !ik4_any_nan(f->sum); }
/* 0 when every float added was finite, else NaN. */
static inline float amx__ik_finite_end(const amx__ik_finite *f) { return amx__ik_finite_ok(f) ? 0.0f : NAN; }
/* The pose form's rig. */
static inline amx__ik_rig amx__ik_pose_rig(const amx_skeleton *s, const amx_pose *pose, const amx_mat34 *model)
{
    amx__ik_rig rig = {s->bones, model, NULL, pose->rotations};
    return rig;
}
/* Pose form: writes amx__ik_store_blend into the pose's rotation of `bone`
 * (weight > 0). */
static inline void amx__ik_pose_write(amx_pose *pose, uint32_t bone, const amx__ik_solved *s, float weight)
{
    amx__ik_store_blend(&pose->rotations[bone], s, weight);
}
/* Recomputes the model matrices of bone `first` and of every bone below it
 * (amx__pose_bone_model in index order, a bone when its parent was
 * recomputed): bit-identical to amx_pose_to_model for the sub-tree when the
 * other matrices are current. */
void amx__ik_pose_update_model(const amx_skeleton *s, const amx_pose *pose, uint32_t first, amx_mat34 *model);

#endif /* AMX_IK_INTERNAL_H */
