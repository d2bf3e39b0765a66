/* Shared IK helpers: bone frames and joints, weighted writes, vector geometry
 * and the checks the validators share. */
#include <math.h>

#include "ik/ik_internal.h"

/* ---- bones ---- */

/* Unit quaternion of the rotation matrix with columns x, y, z (Shepperd:
 * divide by the largest of 4w^2, 4x^2, 4y^2, 4z^2). */
static amx_quat quat_of_basis(amx_vec3 x, amx_vec3 y, amx_vec3 z)
{
    float trace = x.x + y.y + z.z, s, r;
    amx_quat q;
    if (trace > 0.0f) {
        s = 2.0f * sqrtf(trace + 1.0f), r = 1.0f / s;
        q = ik_q((y.z - z.y) * r, (z.x - x.z) * r, (x.y - y.x) * r, 0.25f * s);
    } else if (x.x > y.y && x.x > z.z) {
        s = 2.0f * sqrtf(1.0f + x.x - y.y - z.z), r = 1.0f / s;
        q = ik_q(0.25f * s, (y.x + x.y) * r, (z.x + x.z) * r, (y.z - z.y) * r);
    } else if (y.y > z.z) {
        s = 2.0f * sqrtf(1.0f + y.y - x.x - z.z), r = 1.0f / s;
        q = ik_q((y.x + x.y) * r, 0.25f * s, (z.y + y.z) * r, (z.x - x.z) * r);
    } else {
        s = 2.0f * sqrtf(1.0f + z.z - x.x - y.y), r = 1.0f / s;
        q = ik_q((z.x + x.z) * r, (z.y + y.z) * r, 0.25f * s, (x.y - y.x) * r);
    }
    return ik_qnormalize(q);
}

amx_quat amx__ik_frame_of(const amx_mat34 *m)
{
    amx_vec3 cx = ik_v(m->m[0], m->m[1], m->m[2]), cy = ik_v(m->m[3], m->m[4], m->m[5]);
    float lx2 = ik_dot(cx, cx), ly2 = ik_dot(cy, cy);
    if (!(lx2 > 1e-20f) || !(ly2 > 1e-20f) || !isfinite(lx2) || !isfinite(ly2))
        return amx_quat_from_mat34(m);
    amx_vec3 x = ik_scale(cx, 1.0f / sqrtf(lx2));
    amx_vec3 y = ik_sub(cy, ik_scale(x, ik_dot(cy, x)));
    float oy2 = ik_dot(y, y);
    if (!(oy2 > 1e-8f * ly2))
        return amx_quat_from_mat34(m);
    y = ik_scale(y, 1.0f / sqrtf(oy2));
    return quat_of_basis(x, y, ik_cross(x, y));
}

amx_vec3 amx__ik_joint(amx_skeleton_instance *inst, uint32_t bone)
{
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(inst);
    const amx_transform *t = amx_skeleton_instance_bone(inst, bone);
    return ik_transform_point(&model[bone], t->values[AMX_TRANSFORM_PIVOT].as.v3);
}

void amx__ik_bone_read(amx_skeleton_instance *inst, uint32_t bone, amx__ik_bone *out)
{
    const amx_skeleton *s = amx_skeleton_instance_skeleton(inst);
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(inst);
    int32_t parent = amx_skeleton_bone_parent(s, bone);
    out->transform = amx_skeleton_instance_bone(inst, bone);
    out->local = ik_qnormalize(out->transform->values[AMX_TRANSFORM_ROTQUAT].as.q);
    out->frame = parent < 0 ? ik_qidentity() : amx__ik_frame_of(&model[parent]);
    out->joint = amx__ik_joint(inst, bone);
}

void amx__ik_write(const amx__ik_bone *b, amx_quat solved, float weight)
{
    if (weight <= 0.0f)
        return;
    amx_quat q = weight >= 1.0f ? amx_quat_align(solved, b->local) : amx_quat_slerp(b->local, solved, weight);
    (void)amx_transform_set_rot_quat(b->transform, q);
}

/* ---- geometry ---- */

amx_vec3 amx__ik_perpendicular(amx_vec3 v)
{
    amx_vec3 n = ik_normalize(v);
    amx_vec3 other = fabsf(n.x) < 0.9f ? ik_v(1.0f, 0.0f, 0.0f) : ik_v(0.0f, 1.0f, 0.0f);
    return ik_normalize(ik_cross(n, other));
}

/* q = (a x b, |a||b| + a.b) normalised: the rotation of the angle between
 * a and b about a x b (half-angle form, no trigonometry). */
amx_quat amx__ik_rotation_between(amx_vec3 from, amx_vec3 to)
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

static amx_vec3 project_on_plane(amx_vec3 v, amx_vec3 unit_normal)
{
    return ik_sub(v, ik_scale(unit_normal, ik_dot(v, unit_normal)));
}

/* A projection shorter than 1e-5 of its vector counts as zero (direction undefined). */
static bool projection_defined(amx_vec3 projected, amx_vec3 v)
{
    float p2 = ik_dot(projected, projected);
    return p2 > AMX__IK_TINY2 && p2 > 1e-10f * ik_dot(v, v);
}

bool amx__ik_angle_about(amx_vec3 p, amx_vec3 q, amx_vec3 u, float *angle)
{
    amx_vec3 pp = project_on_plane(p, u), qp = project_on_plane(q, u);
    *angle = 0.0f;
    if (!projection_defined(pp, p) || !projection_defined(qp, q))
        return false;
    *angle = atan2f(ik_dot(u, ik_cross(pp, qp)), ik_dot(pp, qp));
    return true;
}

/* ---- checks ---- */

amx_result amx__ik_check_index(const amx_skeleton_instance *inst, uint32_t bone)
{
    return bone < amx_skeleton_bone_count(amx_skeleton_instance_skeleton(inst)) ? AMX_OK : AMX_ERR_INDEX_RANGE;
}

amx_result amx__ik_check_below(const amx_skeleton_instance *inst, uint32_t bone, uint32_t ancestor)
{
    const amx_skeleton *s = amx_skeleton_instance_skeleton(inst);
    return bone != ancestor && amx_skeleton_is_descendant(s, bone, ancestor) ? AMX_OK : AMX_ERR_PARENT_ORDER;
}

amx_result amx__ik_check_quat_mode(amx_skeleton_instance *inst, uint32_t bone)
{
    return amx_skeleton_instance_bone(inst, bone)->mode == AMX_ROTATION_MODE_QUAT ? AMX_OK : AMX_ERR_UNSUPPORTED;
}

amx_result amx__ik_check_weight(float weight)
{
    if (!isfinite(weight))
        return AMX_ERR_NON_FINITE;
    return weight >= 0.0f && weight <= 1.0f ? AMX_OK : AMX_ERR_INVALID_WEIGHT;
}

/* ---- fading ---- */

float amx_ik_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time)
{
    float w = amx_playlist_weight(pl, slot, global_time);
    if (!(w > 0.0f))
        return 0.0f;
    return w < 1.0f ? w : 1.0f;
}
