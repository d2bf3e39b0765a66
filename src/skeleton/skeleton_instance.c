/* Skeleton instances: one transform per bone in one block, mixer registration,
 * and the incremental forward pass computing local, model, world and skin
 * matrices (formulas in animix/skeleton.h). */
#include <math.h>
#include <string.h>

#include "kernel/kernel_matrix.h"
#include "pose/pose_internal.h"
#include "mixer/mixer_internal.h"
#include "skeleton/skeleton_internal.h"
#include "value/animatable_internal.h"

#define DEFAULT_LOD_BLEND_DISTANCE 0.5f

/* ---- layout ---- */

typedef struct instance_layout {
    size_t flags, bones, translations, rotations, scales, work, pivots, newer, changed, gathered, marked;
    size_t local, model, world, skin, channels, state, name_buffer, total;
    size_t flag_words, name_capacity;
} instance_layout;

static bool carve_array(size_t *offset, size_t count, size_t elem, size_t align, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, elem, 0, &bytes) && amx__size_carve(offset, bytes, align, start);
}

static bool compute_layout(const amx_skeleton *s, instance_layout *l)
{
    size_t n = s->bone_count, offset = sizeof(amx_skeleton_instance);
    l->flag_words = AMX_ANIMATABLE_FLAG_WORDS(0u, s->bone_count);
    l->name_capacity = (size_t)AMX_SKELETON_MAX_PREFIX + s->max_name_length + 2u; /* '.' and NUL */
    bool ok = carve_array(&offset, l->flag_words, sizeof(uint32_t), _Alignof(uint32_t), &l->flags) &&
              carve_array(&offset, n, sizeof(amx_transform), _Alignof(amx_transform), &l->bones) &&
              carve_array(&offset, n, sizeof(amx_vec3), _Alignof(amx_vec3), &l->translations) &&
              carve_array(&offset, n, sizeof(amx_quat), 16, &l->rotations) &&
              carve_array(&offset, n, sizeof(amx_vec3), _Alignof(amx_vec3), &l->scales) &&
              carve_array(&offset, (n + 3u) / 4u * 4u, 5u * sizeof(float), 16, &l->work) &&
              carve_array(&offset, n, sizeof(amx_vec3), _Alignof(amx_vec3), &l->pivots) &&
              carve_array(&offset, n, sizeof(amx_mat34), _Alignof(amx_mat34), &l->local) &&
              carve_array(&offset, n, sizeof(amx_mat34), _Alignof(amx_mat34), &l->model) &&
              carve_array(&offset, n, sizeof(amx_mat34), _Alignof(amx_mat34), &l->world) &&
              carve_array(&offset, n, sizeof(amx_mat34), _Alignof(amx_mat34), &l->skin) &&
              carve_array(&offset, n * AMX_TRANSFORM_VALUE_COUNT, sizeof(int32_t), _Alignof(int32_t),
                          &l->channels) &&
              carve_array(&offset, n, sizeof(uint32_t), _Alignof(uint32_t), &l->marked) &&
              carve_array(&offset, n, sizeof(uint8_t), 1, &l->state) &&
              carve_array(&offset, n, sizeof(uint8_t), 1, &l->newer) &&
              carve_array(&offset, n, sizeof(uint8_t), 1, &l->changed) &&
              carve_array(&offset, n, sizeof(uint8_t), 1, &l->gathered) &&
              amx__size_carve(&offset, l->name_capacity, 1, &l->name_buffer);
    l->total = offset;
    return ok;
}

static amx_skeleton_instance *carve_instance(unsigned char *block, const instance_layout *l,
                                             const amx_allocator *alloc, const amx_skeleton *s)
{
    amx_skeleton_instance *inst = (amx_skeleton_instance *)block;
    memset(inst, 0, sizeof *inst);
    inst->allocator = *alloc;
    inst->block_size = l->total;
    inst->skeleton = s;
    inst->flags = (uint32_t *)(block + l->flags);
    inst->bones = (amx_transform *)(block + l->bones);
    inst->pose.bone_count = s->bone_count;
    inst->pose.translations = (amx_vec3 *)(void *)(block + l->translations);
    inst->pose.rotations = (amx_quat *)(void *)(block + l->rotations);
    inst->pose.scales = (amx_vec3 *)(void *)(block + l->scales);
    inst->pose.work = (float *)(void *)(block + l->work);
    inst->pivots = (amx_vec3 *)(void *)(block + l->pivots);
    inst->local = (amx_mat34 *)(block + l->local);
    inst->model = (amx_mat34 *)(block + l->model);
    inst->world = (amx_mat34 *)(block + l->world);
    inst->skin = (amx_mat34 *)(block + l->skin);
    inst->channels = (int32_t *)(block + l->channels);
    inst->state = (uint8_t *)(block + l->state);
    inst->marked = (uint32_t *)(void *)(block + l->marked);
    inst->newer = (uint8_t *)(block + l->newer);
    inst->changed = (uint8_t *)(block + l->changed);
    inst->gathered = (uint8_t *)(block + l->gathered);
    inst->name_buffer = (char *)(block + l->name_buffer);
    inst->name_capacity = l->name_capacity;
    inst->root_world = amx_mat34_identity();
    inst->root_identity = true;
    return inst;
}

/* ---- initialisation ---- */

static amx_result init_root_animatable(amx_skeleton_instance *inst, size_t flag_words)
{
    amx_animatable_desc d;
    memset(&d, 0, sizeof d);
    d.child_bit_count = inst->skeleton->bone_count;
    d.flags = inst->flags;
    d.flag_words = (uint32_t)flag_words;
    return amx_animatable_init(&inst->animatable, &d, NULL);
}

/* Bone i's transform at its rest pose, its animatable a child of the instance's. */
static amx_result init_bone(amx_skeleton_instance *inst, uint32_t i)
{
    const amx_skeleton *s = inst->skeleton;
    amx_transform_desc d;
    memset(&d, 0, sizeof d);
    memcpy(d.default_tracks, amx__skeleton_bone_defaults(s, i), sizeof d.default_tracks);
    d.mode = AMX_ROTATION_MODE_QUAT;
    d.no_inherit_scale = s->bones[i].no_inherit_scale;
    amx_result r = amx_transform_init(&inst->bones[i], &d, NULL);
    if (r == AMX_OK)
        r = amx_animatable_set_parent(&inst->bones[i].animatable, &inst->animatable, i);
    for (unsigned v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++)
        inst->channels[(size_t)i * AMX_TRANSFORM_VALUE_COUNT + v] = -1;
    inst->state[i] = AMX__BONE_COMPUTED;
    inst->newer[i] = 0;
    inst->changed[i] = 0;
    inst->gathered[i] = 0;
    inst->local[i] = inst->model[i] = inst->world[i] = inst->skin[i] = amx_mat34_identity();
    inst->pose.translations[i] = s->bones[i].pos;
    inst->pose.rotations[i] = s->bones[i].rot;
    inst->pose.scales[i] = s->bones[i].scale;
    inst->pivots[i] = s->bones[i].pivot;
    return r;
}

static amx_result init_instance(amx_skeleton_instance *inst, size_t flag_words)
{
    amx_result r = init_root_animatable(inst, flag_words);
    for (uint32_t i = 0; r == AMX_OK && i < inst->skeleton->bone_count; i++)
        r = init_bone(inst, i);
    if (r != AMX_OK)
        return r;
    /* Level 0 has every bone active; an impossible current level forces the
     * LOD bits to be set up for distance 0. */
    inst->lod = UINT32_MAX;
    amx__skeleton_instance_apply_distance(inst, 0.0f);
    /* Every bone touched: the first pass builds every matrix (rest pose). */
    for (uint32_t i = 0; i < inst->skeleton->bone_count; i++)
        amx_animatable_touch_child(&inst->animatable, i);
    amx_skeleton_instance_compute(inst, NULL);
    return AMX_OK;
}

/* desc NULL or a zero blend distance: the default; NaN or infinite: error. */
static amx_result blend_distance_of(const amx_skeleton_instance_desc *desc, float *out)
{
    float d = desc ? desc->lod_blend_distance : 0.0f;
    if (!isfinite(d))
        return AMX_ERR_NON_FINITE;
    *out = d == 0.0f ? DEFAULT_LOD_BLEND_DISTANCE : d;
    return AMX_OK;
}

amx_result amx_skeleton_instance_create(const amx_skeleton *skeleton, const amx_skeleton_instance_desc *desc,
                                        const amx_allocator *allocator, amx_skeleton_instance **out)
{
    amx_allocator alloc;
    float blend_distance = 0.0f;
    if (!skeleton || !out || !amx__allocator_resolve(allocator, &alloc) ||
        (desc && (desc->skip & ~(uint32_t)(AMX_SKELETON_SKIP_LOCAL | AMX_SKELETON_SKIP_WORLD | AMX_SKELETON_SKIP_SKIN))))
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = blend_distance_of(desc, &blend_distance);
    if (r != AMX_OK)
        return r;
    instance_layout layout;
    if (!compute_layout(skeleton, &layout))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, layout.total, 16);
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    amx_skeleton_instance *inst = carve_instance(block, &layout, &alloc, skeleton);
    inst->lod_blend_distance = blend_distance;
    inst->skip = desc ? desc->skip : 0u;
    r = init_instance(inst, layout.flag_words);
    if (r != AMX_OK) {
        amx__free(&alloc, block, layout.total);
        return r;
    }
    *out = inst;
    return AMX_OK;
}

void amx_skeleton_instance_free(amx_skeleton_instance *inst)
{
    if (!inst)
        return;
    amx_allocator alloc = inst->allocator;
    amx__free(&alloc, inst, inst->block_size);
}

const amx_skeleton *amx_skeleton_instance_skeleton(const amx_skeleton_instance *inst)
{
    return inst ? inst->skeleton : NULL;
}

/* ---- mixer ---- */

static void forget_channels(amx_skeleton_instance *inst)
{
    size_t n = (size_t)inst->skeleton->bone_count * AMX_TRANSFORM_VALUE_COUNT;
    for (size_t k = 0; k < n; k++)
        inst->channels[k] = -1;
}

/* Registers bone i as "<prefix><bone>.<value>"; the prefix is already in the buffer. */
static amx_result register_bone(amx_skeleton_instance *inst, uint32_t i, size_t prefix_len)
{
    const char *name = inst->skeleton->bones[i].name;
    size_t len = strlen(name);
    memcpy(inst->name_buffer + prefix_len, name, len);
    inst->name_buffer[prefix_len + len] = '.';
    inst->name_buffer[prefix_len + len + 1] = '\0';
    int32_t *ids = &inst->channels[(size_t)i * AMX_TRANSFORM_VALUE_COUNT];
    amx_result r = amx_transform_register(&inst->bones[i], inst->mixer, inst->name_buffer, true, ids);
    if (r == AMX_OK && !(inst->state[i] & AMX__BONE_COMPUTED))
        amx__skeleton_instance_lod_enable_bone(inst, i, false);
    return r;
}

amx_result amx_skeleton_instance_register(amx_skeleton_instance *inst, amx_mixer *mixer, const char *prefix)
{
    if (!inst || !mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    size_t prefix_len = prefix ? strlen(prefix) : 0u;
    if (prefix_len > AMX_SKELETON_MAX_PREFIX)
        return AMX_ERR_LIMIT;
    if (prefix_len)
        memcpy(inst->name_buffer, prefix, prefix_len);
    forget_channels(inst);
    inst->mixer = mixer;
    for (uint32_t i = 0; i < inst->skeleton->bone_count; i++) {
        amx_result r = register_bone(inst, i, prefix_len);
        if (r != AMX_OK)
            return r;
    }
    inst->name_buffer[prefix_len] = '\0';
    amx__mixer_bones_target target = {&inst->pose,         inst->newer,           inst->changed,
                                      &inst->pose_changed, &inst->pose_all_changed, inst->gathered,
                                      &inst->any_gathered, &inst->animatable};
    return amx__mixer_bind_bones(mixer, inst, inst->skeleton, prefix_len ? inst->name_buffer : NULL, inst->channels,
                                 &target);
}

int32_t amx_skeleton_instance_channel(const amx_skeleton_instance *inst, uint32_t bone, amx_transform_value v)
{
    if (!inst || bone >= inst->skeleton->bone_count || (unsigned)v >= (unsigned)AMX_TRANSFORM_VALUE_COUNT)
        return -1;
    return inst->channels[(size_t)bone * AMX_TRANSFORM_VALUE_COUNT + (size_t)v];
}

/* ---- pose ---- */

/* Copies the kinds the mixer's bone path wrote into the pose into bone's
 * transform values, flagging them touched on the transform only (its own
 * lazy local matrix), not on the instance (nothing to rebuild). A kind whose
 * value bit is already set was written to the transform after the mixer's
 * write (the bone path clears the bit when it writes): that later value is
 * kept (the next compute gathers it into the pose). */
static void sync_bone(amx_skeleton_instance *inst, uint32_t bone)
{
    uint8_t newer = inst->newer[bone];
    amx_transform *t = &inst->bones[bone];
    uint32_t *flags = t->animatable.flags;
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_POS)))
        newer &= (uint8_t)~AMX__NEWER_POS;
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_ROTQUAT)))
        newer &= (uint8_t)~AMX__NEWER_ROT;
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_SCALE)))
        newer &= (uint8_t)~AMX__NEWER_SCALE;
    if (newer & AMX__NEWER_POS) {
        t->values[AMX_TRANSFORM_POS].as.v3 = inst->pose.translations[bone];
        amx__bit_set(flags, amx__value_bit(AMX_TRANSFORM_POS));
    }
    if (newer & AMX__NEWER_ROT) {
        t->values[AMX_TRANSFORM_ROTQUAT].as.q = inst->pose.rotations[bone];
        amx__bit_set(flags, amx__value_bit(AMX_TRANSFORM_ROTQUAT));
    }
    if (newer & AMX__NEWER_SCALE) {
        t->values[AMX_TRANSFORM_SCALE].as.v3 = inst->pose.scales[bone];
        amx__bit_set(flags, amx__value_bit(AMX_TRANSFORM_SCALE));
    }
    amx__bit_set(flags, AMX__OWNER_BIT);
    inst->newer[bone] = 0;
}

amx_transform *amx_skeleton_instance_bone(amx_skeleton_instance *inst, uint32_t bone)
{
    if (!inst || bone >= inst->skeleton->bone_count)
        return NULL;
    if (inst->newer[bone])
        sync_bone(inst, bone);
    return &inst->bones[bone];
}

void amx_skeleton_instance_reset_pose(amx_skeleton_instance *inst)
{
    if (!inst)
        return;
    for (uint32_t i = 0; i < inst->skeleton->bone_count; i++) {
        const amx_bone_desc *b = &inst->skeleton->bones[i];
        amx_transform *t = &inst->bones[i];
        (void)amx_transform_set_pos(t, b->pos);
        (void)amx_transform_set_rot_euler(t, amx_vec3_make(0.0f, 0.0f, 0.0f));
        (void)amx_transform_set_rot_quat(t, b->rot);
        (void)amx_transform_set_scale(t, b->scale);
        (void)amx_transform_set_pivot(t, b->pivot);
    }
}

/* ---- compute ---- */

static bool has_state(const amx_skeleton_instance *inst, uint32_t bone, unsigned bit)
{
    return (inst->state[bone] & bit) != 0;
}

static void set_state(amx_skeleton_instance *inst, uint32_t bone, unsigned bit, bool on)
{
    inst->state[bone] = (uint8_t)(on ? inst->state[bone] | bit : inst->state[bone] & ~bit);
}

static bool same_vec3(amx_vec3 a, amx_vec3 b) { return memcmp(&a, &b, sizeof a) == 0; }

/* The bits of a transform's values in its first flag word. */
static uint32_t gathered_value_bits(void)
{
    return ((1u << AMX_TRANSFORM_VALUE_COUNT) - 1u) << amx__value_bit(0);
}

/* The transform's touched values (bits in its flags) into the pose, their
 * bits cleared. An Euler-mode bone's rotation comes from its angles; a
 * quaternion the mixer's bone path wrote for it goes to its rotquat value. */
static void gather_bone(amx_skeleton_instance *inst, uint32_t i)
{
    amx_transform *t = &inst->bones[i];
    uint32_t *flags = t->animatable.flags;
    const amx_value *v = t->values;
    inst->gathered[i] = 1;
    inst->any_gathered = true;
    bool euler = t->mode == AMX_ROTATION_MODE_EULER;
    inst->euler_bones = inst->euler_bones + (uint32_t)euler - (uint32_t)has_state(inst, i, AMX__BONE_EULER);
    set_state(inst, i, AMX__BONE_EULER, euler);
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_POS))) {
        inst->pose.translations[i] = v[AMX_TRANSFORM_POS].as.v3;
        inst->newer[i] &= (uint8_t)~AMX__NEWER_POS;
    }
    if (t->mode == AMX_ROTATION_MODE_EULER) {
        if (inst->newer[i] & AMX__NEWER_ROT)
            t->values[AMX_TRANSFORM_ROTQUAT].as.q = inst->pose.rotations[i];
        inst->pose.rotations[i] = amx_quat_from_euler(v[AMX_TRANSFORM_ROTEULER].as.v3, t->order);
        inst->newer[i] &= (uint8_t)~AMX__NEWER_ROT;
    } else if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_ROTQUAT))) {
        inst->pose.rotations[i] = v[AMX_TRANSFORM_ROTQUAT].as.q;
        inst->newer[i] &= (uint8_t)~AMX__NEWER_ROT;
    }
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_SCALE))) {
        inst->pose.scales[i] = v[AMX_TRANSFORM_SCALE].as.v3;
        inst->newer[i] &= (uint8_t)~AMX__NEWER_SCALE;
    }
    if (amx__bit_test(flags, amx__value_bit(AMX_TRANSFORM_PIVOT))) {
        amx_vec3 rest = inst->skeleton->bones[i].pivot, pivot = v[AMX_TRANSFORM_PIVOT].as.v3;
        bool was_custom = !same_vec3(inst->pivots[i], rest), is_custom = !same_vec3(pivot, rest);
        inst->custom_pivots = inst->custom_pivots + (uint32_t)is_custom - (uint32_t)was_custom;
        inst->pivots[i] = pivot;
    }
    /* The values are in the pose: their bits cleared; the owner bit stays so
     * the transform's own local matrix is rebuilt when it is read. */
    flags[0] = (flags[0] & ~gathered_value_bits()) | (1u << AMX__OWNER_BIT);
}

/* A bone in Euler mode that only the mixer's bone path changed: its rotation
 * comes from its angles, as in gather_bone (the quaternion the bone path
 * wrote goes to its rotquat value, which Euler mode does not use). */
static void euler_rotation(amx_skeleton_instance *inst, uint32_t i)
{
    amx_transform *t = &inst->bones[i];
    if (inst->newer[i] & AMX__NEWER_ROT)
        t->values[AMX_TRANSFORM_ROTQUAT].as.q = inst->pose.rotations[i];
    inst->pose.rotations[i] = amx_quat_from_euler(t->values[AMX_TRANSFORM_ROTEULER].as.v3, t->order);
    inst->newer[i] &= (uint8_t)~AMX__NEWER_ROT;
}

/* First pass: gathers the bones whose transform was touched into the pose and
 * sets TOUCHED on them and on the bones the mixer's bone path changed, and
 * MODEL_CHANGED on the computed bones whose model matrix changes (touched, or
 * the parent's changed; a computed bone's parent is computed). Returns the
 * number of computed bones marked; *disabled receives the number of
 * LOD-disabled bones. */
/* mark_changed when the bone path changed every bone and no transform was
 * written: every bone TOUCHED, every computed one MODEL_CHANGED (a byte
 * loop the compiler vectorises when no bone is in Euler mode). */
static uint32_t mark_all_changed(amx_skeleton_instance *inst, uint32_t *disabled)
{
    uint32_t n = inst->skeleton->bone_count, computed = 0;
    uint8_t *state = inst->state;
    for (uint32_t i = 0; inst->euler_bones > 0 && i < n; i++)
        if (state[i] & AMX__BONE_EULER)
            euler_rotation(inst, i);
    for (uint32_t i = 0; i < n; i++) {
        uint32_t st = state[i], on = st & AMX__BONE_COMPUTED;
        state[i] = (uint8_t)((st & ~(uint32_t)AMX__BONE_MODEL_CHANGED) | AMX__BONE_TOUCHED | (on * AMX__BONE_MODEL_CHANGED));
        computed += on;
    }
    memset(inst->changed, 0, n);
    inst->pose_changed = false;
    inst->pose_all_changed = false;
    *disabled = n - computed;
    return computed;
}

static uint32_t mark_changed(amx_skeleton_instance *inst, bool any_touched, uint32_t *disabled)
{
    if (inst->pose_all_changed && !any_touched)
        return mark_all_changed(inst, disabled);
    const amx_bone_desc *bones = inst->skeleton->bones;
    uint32_t n = inst->skeleton->bone_count, changed_count = 0, off = 0;
    bool pose_changed = inst->pose_changed;
    for (uint32_t i = 0; i < n; i++) {
        bool from_transform = any_touched && amx__animatable_child_touched(&inst->animatable, i);
        if (from_transform)
            gather_bone(inst, i);
        else if (pose_changed && (inst->pose_all_changed || inst->changed[i]) && (inst->state[i] & AMX__BONE_EULER))
            euler_rotation(inst, i);
        bool touched = from_transform || (pose_changed && (inst->pose_all_changed || inst->changed[i]));
        inst->changed[i] = 0;
        uint8_t st = inst->state[i];
        if (!(st & AMX__BONE_COMPUTED)) {
            inst->state[i] = (uint8_t)((st & ~(uint32_t)(AMX__BONE_MODEL_CHANGED | AMX__BONE_TOUCHED)) |
                                       (touched ? AMX__BONE_TOUCHED : 0u));
            off++;
            continue;
        }
        int32_t p = bones[i].parent;
        bool changed = touched || (p >= 0 && (inst->state[p] & AMX__BONE_MODEL_CHANGED));
        inst->state[i] = (uint8_t)((st & ~(uint32_t)(AMX__BONE_MODEL_CHANGED | AMX__BONE_TOUCHED)) |
                                   (touched ? AMX__BONE_TOUCHED : 0u) | (changed ? AMX__BONE_MODEL_CHANGED : 0u));
        changed_count += changed;
    }
    inst->pose_changed = false;
    inst->pose_all_changed = false;
    *disabled = off;
    return changed_count;
}

/* Model matrices of the marked bones from the pose: amx_pose_to_model (SIMD)
 * when at least half the bones are marked and every bone is computed and has
 * its rest pivot; else the marked bones only, with the same kernels four at a
 * time (amx__pose_to_model_bones) when no pivot is custom, or one by one with
 * their pivots (amx__pose_bone_model, the scalar reference). The results are
 * the same bits either way. rebuilt_count counts the marked bones. */
static void rebuild_models(amx_skeleton_instance *inst, uint32_t changed, uint32_t disabled)
{
    const amx_skeleton *s = inst->skeleton;
    inst->rebuilt_count = changed;
    if (changed == 0)
        return;
    if (2u * changed >= s->bone_count && disabled == 0 && inst->custom_pivots == 0) {
        amx_pose_to_model(s, &inst->pose, inst->model);
        return;
    }
    uint32_t count = 0;
    for (uint32_t i = 0; i < s->bone_count; i++)
        if (has_state(inst, i, AMX__BONE_MODEL_CHANGED))
            inst->marked[count++] = i;
    if (inst->custom_pivots == 0) {
        amx__pose_to_model_bones(s, &inst->pose, inst->marked, count, inst->model);
        return;
    }
    for (uint32_t k = 0; k < count; k++)
        amx__pose_bone_model(s, &inst->pose, inst->marked[k], inst->pivots[inst->marked[k]], inst->model);
}

/* Per element: a * (1 - k) + b * k (NeL's interpolateBoneSkinMatrix, not re-orthonormalised). */
static amx_mat34 lerp_matrix(const amx_mat34 *a, const amx_mat34 *b, float k)
{
    amx_mat34 out;
    for (int e = 0; e < 12; e++)
        out.m[e] = a->m[e] * (1.0f - k) + b->m[e] * k;
    return out;
}

/* Skin of a computed bone: model * inverse bind, blended toward the parent's
 * final skin while a LOD blend is active. Returns true when skin[i] changed. */
static bool update_skin(amx_skeleton_instance *inst, uint32_t i, bool model_changed)
{
    bool blend = has_state(inst, i, AMX__BONE_INTERPOLATE) && inst->blend_k < 1.0f;
    if (!blend && !model_changed && !has_state(inst, i, AMX__BONE_SKIN_BLENDED))
        return false;
    if (inst->skip & AMX_SKELETON_SKIP_SKIN)
        return false;
    amx_mat34 own = amx_mat34_mul(&inst->model[i], &inst->skeleton->inverse_binds[i]);
    if (blend)
        inst->skin[i] = lerp_matrix(&inst->skin[inst->skeleton->bones[i].parent], &own, inst->blend_k);
    else
        inst->skin[i] = own;
    set_state(inst, i, AMX__BONE_SKIN_BLENDED, blend);
    return true;
}

/* The outputs of a computed bone after its model: local when touched, world
 * when the model or root_world changed, then the skin. */
static void finish_bone(amx_skeleton_instance *inst, uint32_t i, bool root_changed)
{
    bool model_changed = has_state(inst, i, AMX__BONE_MODEL_CHANGED);
    if (has_state(inst, i, AMX__BONE_TOUCHED) && !(inst->skip & AMX_SKELETON_SKIP_LOCAL))
        amx__kernel_local_matrix(inst->pose.rotations[i], inst->pose.scales[i], inst->pose.translations[i],
                                 inst->pivots[i], &inst->local[i]);
    if ((model_changed || root_changed) && !(inst->skip & AMX_SKELETON_SKIP_WORLD))
        inst->world[i] = inst->root_identity ? inst->model[i] : amx_mat34_mul(&inst->root_world, &inst->model[i]);
    bool skin_changed = update_skin(inst, i, model_changed);
    set_state(inst, i, AMX__BONE_OUTPUT_CHANGED, model_changed || root_changed || skin_changed);
}

/* A LOD-disabled bone takes its parent's final matrices (hence its nearest
 * computed ancestor's); a disabled root keeps its model and skin. */
static void follow_ancestor(amx_skeleton_instance *inst, uint32_t i, bool root_changed)
{
    int32_t p = inst->skeleton->bones[i].parent;
    bool touched = has_state(inst, i, AMX__BONE_TOUCHED), changed;
    if (p < 0) {
        changed = touched || root_changed;
        if (changed)
            inst->world[i] = amx_mat34_mul(&inst->root_world, &inst->model[i]);
    } else {
        changed = touched || has_state(inst, (uint32_t)p, AMX__BONE_OUTPUT_CHANGED);
        if (changed) {
            inst->model[i] = inst->model[p];
            inst->world[i] = inst->world[p];
            inst->skin[i] = inst->skin[p];
        }
    }
    set_state(inst, i, AMX__BONE_SKIN_BLENDED, false);
    set_state(inst, i, AMX__BONE_MODEL_CHANGED, changed);
    set_state(inst, i, AMX__BONE_OUTPUT_CHANGED, changed);
}

void amx_skeleton_instance_compute(amx_skeleton_instance *inst, const amx_mat34 *root_world)
{
    if (!inst)
        return;
    amx_mat34 root = root_world ? *root_world : amx_mat34_identity();
    bool root_changed = memcmp(&root, &inst->root_world, sizeof root) != 0;
    inst->root_world = root;
    if (root_changed || !root_world) { /* I M = M exactly for finite M: the world matrices are copies */
        amx_mat34 identity = amx_mat34_identity();
        inst->root_identity = memcmp(&root, &identity, sizeof root) == 0;
    }
    uint32_t disabled = 0;
    uint32_t changed = mark_changed(inst, amx_animatable_any_touched(&inst->animatable), &disabled);
    rebuild_models(inst, changed, disabled);
    const uint32_t all_skipped = AMX_SKELETON_SKIP_LOCAL | AMX_SKELETON_SKIP_WORLD | AMX_SKELETON_SKIP_SKIN;
    if (inst->skip == all_skipped && disabled == 0) { /* model matrices only: nothing else to derive */
        amx_animatable_clear_flags(&inst->animatable);
        return;
    }
    for (uint32_t i = 0; i < inst->skeleton->bone_count; i++) {
        if (has_state(inst, i, AMX__BONE_COMPUTED))
            finish_bone(inst, i, root_changed);
        else
            follow_ancestor(inst, i, root_changed);
    }
    amx_animatable_clear_flags(&inst->animatable);
}

const amx_mat34 *amx_skeleton_instance_local_matrices(const amx_skeleton_instance *inst)
{
    return inst ? inst->local : NULL;
}

const amx_mat34 *amx_skeleton_instance_model_matrices(const amx_skeleton_instance *inst)
{
    return inst ? inst->model : NULL;
}

const amx_mat34 *amx_skeleton_instance_world_matrices(const amx_skeleton_instance *inst)
{
    return inst ? inst->world : NULL;
}

const amx_mat34 *amx_skeleton_instance_skin_matrices(const amx_skeleton_instance *inst)
{
    return inst ? inst->skin : NULL;
}

uint32_t amx_skeleton_instance_rebuilt_count(const amx_skeleton_instance *inst)
{
    return inst ? inst->rebuilt_count : 0u;
}
