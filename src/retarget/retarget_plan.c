/* The retarget plan: bone pairs (explicit map, then equal names), the
 * topology check, rest model rotations, bone-length ratios and each bone's
 * value maps (formulas in animix/retarget.h). */
#include <math.h>
#include <string.h>

#include "retarget/retarget_internal.h"

/* ---- memory ---- */

enum { PLAN_BONES, PLAN_REVERSE, PLAN_SOURCE_MODEL, PLAN_TARGET_MODEL, PLAN_SOURCE_INSIDE, PLAN_TARGET_INSIDE,
       PLAN_ARRAYS };

static bool plan_layout(uint32_t sources, uint32_t targets, size_t offsets[PLAN_ARRAYS], size_t *total)
{
    size_t offset = 0, bytes;
    const size_t elem[PLAN_ARRAYS] = {sizeof(amx__retarget_bone), sizeof(int32_t), sizeof(amx_quat),
                                      sizeof(amx_quat), sizeof(bool), sizeof(bool)};
    const size_t align[PLAN_ARRAYS] = {_Alignof(amx__retarget_bone), _Alignof(int32_t), _Alignof(amx_quat),
                                       _Alignof(amx_quat), _Alignof(bool), _Alignof(bool)};
    const uint32_t count[PLAN_ARRAYS] = {sources, targets, sources, targets, sources, targets};
    for (int i = 0; i < PLAN_ARRAYS; i++)
        if (!amx__size_mad(count[i], elem[i], 0, &bytes) || !amx__size_carve(&offset, bytes, align[i], &offsets[i]))
            return false;
    *total = offset;
    return true;
}

static amx_result plan_alloc(amx__retarget_plan *plan, const amx_allocator *allocator, uint32_t sources,
                             uint32_t targets)
{
    size_t offsets[PLAN_ARRAYS], total;
    memset(plan, 0, sizeof *plan);
    plan->allocator = *allocator;
    if (!plan_layout(sources, targets, offsets, &total))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__alloc(&plan->allocator, total, _Alignof(max_align_t));
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    plan->block = block;
    plan->block_size = total;
    plan->bones = (amx__retarget_bone *)(block + offsets[PLAN_BONES]);
    plan->reverse = (int32_t *)(block + offsets[PLAN_REVERSE]);
    plan->source_model = (amx_quat *)(block + offsets[PLAN_SOURCE_MODEL]);
    plan->target_model = (amx_quat *)(block + offsets[PLAN_TARGET_MODEL]);
    plan->source_inside = (bool *)(block + offsets[PLAN_SOURCE_INSIDE]);
    plan->target_inside = (bool *)(block + offsets[PLAN_TARGET_INSIDE]);
    for (uint32_t b = 0; b < sources; b++)
        plan->bones[b].target = -1;
    for (uint32_t b = 0; b < targets; b++)
        plan->reverse[b] = -1;
    return AMX_OK;
}

void amx__retarget_plan_free(amx__retarget_plan *plan)
{
    if (plan && plan->block)
        amx__free(&plan->allocator, plan->block, plan->block_size);
    if (plan)
        plan->block = NULL;
}

/* ---- pairs ---- */

static void pair_bones(amx__retarget_plan *plan, uint32_t source, uint32_t target)
{
    plan->bones[source].target = (int32_t)target;
    plan->reverse[target] = (int32_t)source;
}

static amx_result add_explicit_pair(const amx_retarget_desc *desc, amx__retarget_plan *plan,
                                    const amx_retarget_bone_pair *p, uint32_t index, amx_error *err)
{
    uint32_t s, t;
    if (!p->source || !p->target || !p->source[0] || !p->target[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bone map entry %u: missing or empty name", (unsigned)index);
    if (amx_skeleton_find_bone(desc->source, p->source, &s) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "bone map entry %u: no source bone '%s'", (unsigned)index,
                         p->source);
    if (amx_skeleton_find_bone(desc->target, p->target, &t) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "bone map entry %u: no target bone '%s'", (unsigned)index,
                         p->target);
    if (plan->bones[s].target >= 0 || plan->reverse[t] >= 0)
        return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "bone map entry %u: '%s' or '%s' already paired",
                         (unsigned)index, p->source, p->target);
    pair_bones(plan, s, t);
    return AMX_OK;
}

static void pair_equal_names(const amx_retarget_desc *desc, amx__retarget_plan *plan)
{
    uint32_t n = amx_skeleton_bone_count(desc->source), t;
    for (uint32_t s = 0; s < n; s++)
        if (plan->bones[s].target < 0 &&
            amx_skeleton_find_bone(desc->target, amx_skeleton_bone_name(desc->source, s), &t) == AMX_OK &&
            plan->reverse[t] < 0)
            pair_bones(plan, s, t);
}

/* ---- topology ---- */

static int32_t nearest_paired_source(const amx_retarget_desc *desc, const amx__retarget_plan *plan, uint32_t b)
{
    int32_t p = amx_skeleton_bone_parent(desc->source, b);
    while (p >= 0 && plan->bones[p].target < 0)
        p = amx_skeleton_bone_parent(desc->source, (uint32_t)p);
    return p;
}

static int32_t nearest_paired_target(const amx_retarget_desc *desc, const amx__retarget_plan *plan, uint32_t b)
{
    int32_t p = amx_skeleton_bone_parent(desc->target, b);
    while (p >= 0 && plan->reverse[p] < 0)
        p = amx_skeleton_bone_parent(desc->target, (uint32_t)p);
    return p;
}

static amx_result check_topology(const amx_retarget_desc *desc, const amx__retarget_plan *plan, amx_error *err)
{
    uint32_t n = amx_skeleton_bone_count(desc->source);
    for (uint32_t s = 0; s < n; s++) {
        int32_t t = plan->bones[s].target;
        if (t < 0)
            continue;
        int32_t ps = nearest_paired_source(desc, plan, s), pt = nearest_paired_target(desc, plan, (uint32_t)t);
        bool ok = ps < 0 ? pt < 0 : plan->bones[ps].target == pt;
        if (!ok)
            return amx__fail(err, AMX_ERR_INVALID_DATA,
                             "bones '%s' -> '%s': their nearest paired ancestors do not pair (different topology)",
                             amx_skeleton_bone_name(desc->source, s), amx_skeleton_bone_name(desc->target, (uint32_t)t));
    }
    return AMX_OK;
}

/* ---- rest frames and ratios ---- */

static amx_bone_desc bone_of(const amx_skeleton *s, uint32_t b)
{
    amx_bone_desc d;
    amx_skeleton_bone(s, b, &d);
    return d;
}

/* Rest rotations in the rig's frame above its paired bones: a bone is inside
 * when it or an ancestor is paired; model[b] = model[parent] rest_rot[b] for
 * an inside parent, rest_rot[b] below an outside one (parents first).
 * inside[] holds "paired" on entry, "inside" on return. */
static void rest_model_rotations(const amx_skeleton *s, bool *inside, amx_quat *model)
{
    uint32_t n = amx_skeleton_bone_count(s);
    for (uint32_t b = 0; b < n; b++) {
        int32_t p = amx_skeleton_bone_parent(s, b);
        bool parent_inside = p >= 0 && inside[p];
        amx_quat r = bone_of(s, b).rot;
        inside[b] = parent_inside || inside[b];
        model[b] = parent_inside ? amx_quat_normalize(amx_quat_mul(model[p], r)) : amx_quat_normalize(r);
    }
}

/* Sum of the target lengths over the sum of the source lengths of the pairs (1 for 0 / 0). */
static float overall_ratio(const amx_retarget_desc *desc, const amx__retarget_plan *plan)
{
    double source = 0.0, target = 0.0;
    uint32_t n = amx_skeleton_bone_count(desc->source);
    for (uint32_t s = 0; s < n; s++) {
        if (plan->bones[s].target < 0)
            continue;
        source += (double)amx_vec3_length(bone_of(desc->source, s).pos);
        target += (double)amx_vec3_length(bone_of(desc->target, (uint32_t)plan->bones[s].target).pos);
    }
    return source > 0.0 ? (float)(target / source) : 1.0f;
}

static float length_ratio(amx_vec3 source_pos, amx_vec3 target_pos, float fallback)
{
    float ls = amx_vec3_length(source_pos);
    return ls > 1e-12f ? amx_vec3_length(target_pos) / ls : fallback;
}

/* ---- maps ---- */

/* The parent's rest rotation in the rig's frame; identity above the paired bones. */
static amx_quat parent_model(const amx_skeleton *s, const bool *inside, const amx_quat *model, uint32_t b)
{
    int32_t p = amx_skeleton_bone_parent(s, b);
    return p >= 0 && inside[p] ? model[p] : amx_quat_identity();
}

/* MODEL: left = X_p^-1, right = X, offsets turned by X_p^-1; LOCAL: left =
 * target_rest source_rest^-1, right = 1, offsets not turned. */
static void bone_maps(const amx_retarget_desc *desc, const amx__retarget_plan *plan, uint32_t s, float fallback,
                      amx__retarget_bone *out)
{
    uint32_t t = (uint32_t)out->target;
    amx_bone_desc sb = bone_of(desc->source, s), tb = bone_of(desc->target, t);
    if (desc->rotation == AMX_RETARGET_ROTATION_LOCAL) {
        out->rotation.left = amx_quat_normalize(amx_quat_mul(tb.rot, amx_quat_conjugate(sb.rot)));
        out->rotation.right = amx_quat_identity();
        out->translation.rot = amx_quat_identity();
    } else {
        amx_quat sp = parent_model(desc->source, plan->source_inside, plan->source_model, s);
        amx_quat tp = parent_model(desc->target, plan->target_inside, plan->target_model, t);
        amx_quat xp = amx_quat_mul(amx_quat_conjugate(sp), tp);
        amx_quat x = amx_quat_mul(amx_quat_conjugate(plan->source_model[s]), plan->target_model[t]);
        out->rotation.left = amx_quat_normalize(amx_quat_conjugate(xp));
        out->rotation.right = amx_quat_normalize(x);
        out->translation.rot = out->rotation.left;
    }
    float k = desc->translation_scale > 0.0f ? desc->translation_scale : length_ratio(sb.pos, tb.pos, fallback);
    out->translation.scale = k;
    /* target_rest + k rot (v - source_rest) = (target_rest - k rot source_rest) + k rot v */
    out->translation.offset = amx_vec3_sub(tb.pos, amx_vec3_scale(amx_quat_rotate(out->translation.rot, sb.pos), k));
}

amx_result amx__retarget_plan_build(const amx_retarget_desc *desc, const amx_allocator *allocator,
                                    amx__retarget_plan *plan, amx_error *err)
{
    uint32_t sources = amx_skeleton_bone_count(desc->source), targets = amx_skeleton_bone_count(desc->target);
    amx_result r = plan_alloc(plan, allocator, sources, targets);
    if (r != AMX_OK)
        return amx__fail(err, r, "retarget: out of memory for the bone plan");
    for (uint32_t i = 0; r == AMX_OK && i < desc->bone_map_count; i++)
        r = add_explicit_pair(desc, plan, &desc->bone_map[i], i, err);
    if (r == AMX_OK && !desc->map_only)
        pair_equal_names(desc, plan);
    if (r == AMX_OK)
        r = check_topology(desc, plan, err);
    if (r != AMX_OK) {
        amx__retarget_plan_free(plan);
        return r;
    }
    for (uint32_t b = 0; b < sources; b++)
        plan->source_inside[b] = plan->bones[b].target >= 0;
    for (uint32_t b = 0; b < targets; b++)
        plan->target_inside[b] = plan->reverse[b] >= 0;
    rest_model_rotations(desc->source, plan->source_inside, plan->source_model);
    rest_model_rotations(desc->target, plan->target_inside, plan->target_model);
    float fallback = overall_ratio(desc, plan);
    for (uint32_t s = 0; s < sources; s++)
        if (plan->bones[s].target >= 0)
            bone_maps(desc, plan, s, fallback, &plan->bones[s]);
    return AMX_OK;
}
