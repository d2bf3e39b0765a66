/* Shared IK helpers, the out-of-line part (the inline ones are in
 * ik_internal.h): quaternion frames for the CCD chain, degenerate-frame and
 * degenerate-angle fallbacks, vector geometry, fading. */
#include <math.h>
#include <string.h>

#include "ik/ik_internal.h"
#include "pose/pose_internal.h"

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

void amx__ik_basis_fallback(const amx_mat34 *m, amx__ik_basis *out)
{
    amx_quat q = amx_quat_from_mat34(m);
    out->x = ik_rotate(q, ik_v(1.0f, 0.0f, 0.0f));
    out->y = ik_rotate(q, ik_v(0.0f, 1.0f, 0.0f));
    out->z = ik_rotate(q, ik_v(0.0f, 0.0f, 1.0f));
}

amx_quat amx__ik_frame_of(const amx_mat34 *m)
{
    amx__ik_basis b;
    if (!amx__ik_orthonormal(m, &b))
        return amx_quat_from_mat34(m);
    return quat_of_basis(b.x, b.y, b.z);
}

void amx__ik_bone_read(const amx__ik_rig *rig, uint32_t bone, amx__ik_bone *out)
{
    int32_t parent = rig->bones[bone].parent;
    out->local = amx__ik_rig_rotation(rig, bone);
    out->frame = parent < 0 ? ik_qidentity() : amx__ik_frame_of(&rig->model[parent]);
    out->joint = amx__ik_joint(rig, bone);
}

/* ---- the pose form ---- */

void amx__ik_pose_update_model(const amx_skeleton *s, const amx_pose *pose, uint32_t first, amx_mat34 *model)
{
    /* bit i - first: bone i recomputed (parents precede children, so a bone
     * below `first` has an index above it and a parent at or above it) */
    uint32_t changed[(AMX_SKELETON_MAX_BONES + 31) / 32];
    uint32_t count = s->bone_count, words = (count - first + 31) / 32;
    const amx_bone_desc *bones = s->bones;
    memset(changed, 0, sizeof(uint32_t) * words);
    amx__pose_bone_model(s, pose, first, bones[first].pivot, model);
    changed[0] = 1u;
    for (uint32_t i = first + 1; i < count; i++) {
        int32_t p = bones[i].parent;
        if (p < (int32_t)first)
            continue;
        uint32_t k = (uint32_t)p - first;
        if (!(changed[k >> 5] & (1u << (k & 31))))
            continue;
        amx__pose_bone_model(s, pose, i, bones[i].pivot, model);
        changed[(i - first) >> 5] |= 1u << ((i - first) & 31);
    }
}

/* ---- geometry ---- */

amx_vec3 amx__ik_perpendicular(amx_vec3 v)
{
    amx_vec3 n = ik_normalize(v);
    amx_vec3 other = fabsf(n.x) < 0.9f ? ik_v(1.0f, 0.0f, 0.0f) : ik_v(0.0f, 1.0f, 0.0f);
    return ik_normalize(ik_cross(n, other));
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

/* ---- fading ---- */

float amx_ik_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time)
{
    float w = amx_playlist_weight(pl, slot, global_time);
    if (!(w > 0.0f))
        return 0.0f;
    return w < 1.0f ? w : 1.0f;
}
