/* Bone LOD of skeleton instances: level selection, channel LOD flags in the
 * registered mixer, and the skin blend factor near a switch distance. */
#include <math.h>

#include "skeleton/skeleton_internal.h"

void amx__skeleton_instance_lod_enable_bone(amx_skeleton_instance *inst, uint32_t bone, bool enable)
{
    if (!inst->mixer)
        return;
    const int32_t *ids = &inst->channels[(size_t)bone * AMX_TRANSFORM_VALUE_COUNT];
    for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++)
        if (ids[v] >= 0)
            (void)amx_mixer_lod_enable_channel(inst->mixer, (uint32_t)ids[v], enable);
}

/* Switches every bone whose activity differs at `lod`; a switched bone is
 * touched so the next compute rebuilds it (enabled) or makes it follow its
 * ancestor (disabled). */
static void apply_level(amx_skeleton_instance *inst, uint32_t lod)
{
    const amx_skeleton *s = inst->skeleton;
    for (uint32_t i = 0; i < s->bone_count; i++) {
        bool active = amx__skeleton_bone_active(s, i, lod);
        bool computed = (inst->state[i] & AMX__BONE_COMPUTED) != 0;
        if (active == computed)
            continue;
        if (active)
            inst->state[i] = (uint8_t)(inst->state[i] | AMX__BONE_COMPUTED);
        else
            inst->state[i] = (uint8_t)(inst->state[i] & ~AMX__BONE_COMPUTED);
        amx_animatable_touch_child(&inst->animatable, i);
        amx__skeleton_instance_lod_enable_bone(inst, i, active);
    }
    inst->lod = lod;
}

/* NeL's factor k = clamp((next level distance - distance) / blend distance, 0, 1);
 * 1 (no blend) without a next level or with a blend distance <= 0. */
static float blend_factor(const amx_skeleton_instance *inst, float distance)
{
    const amx_skeleton *s = inst->skeleton;
    if (inst->lod + 1 >= s->lod_count || !(inst->lod_blend_distance > 0.0f))
        return 1.0f;
    float k = (s->lod_distances[inst->lod + 1] - distance) / inst->lod_blend_distance;
    return k < 0.0f ? 0.0f : k > 1.0f ? 1.0f : k;
}

/* INTERPOLATE = computed now, has a parent, and disabled at the next level. */
static void mark_interpolated(amx_skeleton_instance *inst)
{
    const amx_skeleton *s = inst->skeleton;
    bool has_next = inst->lod + 1 < s->lod_count;
    for (uint32_t i = 0; i < s->bone_count; i++) {
        bool interpolate = has_next && (inst->state[i] & AMX__BONE_COMPUTED) && s->bones[i].parent >= 0 &&
                           !amx__skeleton_bone_active(s, i, inst->lod + 1);
        if (interpolate)
            inst->state[i] = (uint8_t)(inst->state[i] | AMX__BONE_INTERPOLATE);
        else
            inst->state[i] = (uint8_t)(inst->state[i] & ~AMX__BONE_INTERPOLATE);
    }
}

void amx__skeleton_instance_apply_distance(amx_skeleton_instance *inst, float distance)
{
    uint32_t lod = amx__skeleton_lod_for_distance(inst->skeleton, distance);
    if (lod != inst->lod) {
        apply_level(inst, lod);
        mark_interpolated(inst);
    }
    inst->blend_k = blend_factor(inst, distance);
}

amx_result amx_skeleton_instance_set_distance(amx_skeleton_instance *inst, float distance)
{
    if (!inst)
        return AMX_ERR_INVALID_ARGUMENT;
    if (isnan(distance))
        return AMX_ERR_NON_FINITE;
    amx__skeleton_instance_apply_distance(inst, distance > 0.0f ? distance : 0.0f);
    return AMX_OK;
}

bool amx_skeleton_instance_bone_computed(const amx_skeleton_instance *inst, uint32_t bone)
{
    return inst && bone < inst->skeleton->bone_count && (inst->state[bone] & AMX__BONE_COMPUTED) != 0;
}
