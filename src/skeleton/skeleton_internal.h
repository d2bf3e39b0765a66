/* Internal layout of skeletons, shared by the skeleton sources. Not installed.
 *
 * A skeleton is ONE allocation: the struct followed by the arrays it points to
 * (bones, inverse binds, the rest DEFAULT tracks, the name index, the LOD
 * table and the names). */
#ifndef AMX_SKELETON_INTERNAL_H
#define AMX_SKELETON_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/pose.h"
#include "animix/skeleton.h"
#include "internal.h"

/* Rest values that are not the library's constants get a DEFAULT track of
 * their own, in the skeleton's block: pos, rotquat, scale, pivot (roteuler is
 * always the library's zero track). */
#define AMX__BONE_OWN_TRACKS 4u

typedef struct amx__bone_name {
    const char *name;
    uint32_t bone;
} amx__bone_name;

struct amx_skeleton {
    amx_allocator allocator;
    size_t block_size;            /* 0 inside a bigger block */
    uint32_t bone_count;
    uint32_t lod_count;           /* 1 + number of distinct non-zero LOD distances */
    uint32_t max_name_length;     /* longest bone name, bytes without the NUL */
    amx_bone_desc *bones;         /* [bone_count] as stored: normalised rot, scale defaulted, clamped LOD */
    amx_mat34 *inverse_binds;     /* [bone_count] */
    amx_track *tracks;            /* [bone_count * AMX__BONE_OWN_TRACKS] */
    const amx_track **defaults;   /* [bone_count * AMX_TRANSFORM_VALUE_COUNT] */
    amx__bone_name *by_name;      /* [bone_count], sorted by name */
    float *lod_distances;         /* [lod_count] ascending, [0] = 0 */
};

/* Offsets of the skeleton's arrays in its block, and the block size. */
typedef struct amx__skeleton_layout {
    size_t bones, inverse_binds, tracks, defaults, by_name, lod_distances, names, size;
} amx__skeleton_layout;

/* amx_skeleton_create = validate + layout + allocate + build_at, shared with the
 * binary loader. validate: every check on bones[count] (NULL, count, limit,
 * names, parents, finite numbers, LOD distances). */
amx_result amx__skeleton_validate(const amx_bone_desc *bones, uint32_t count, amx_error *err);
/* Bytes of every bone name with its NUL; false on overflow. */
bool amx__skeleton_name_bytes(const amx_bone_desc *bones, uint32_t count, size_t *out);
bool amx__skeleton_layout_compute(uint32_t count, size_t name_bytes, amx__skeleton_layout *out);
/* Builds the skeleton in mem (layout->size bytes aligned to max_align_t) from
 * validated bones; allocator NULL: block_size 0. AMX_ERR_DUPLICATE_NAME,
 * AMX_ERR_VALUE_RANGE (singular rest matrix); *out set on success only. */
amx_result amx__skeleton_build_at(void *mem, const amx_bone_desc *bones, uint32_t count,
                                  const amx__skeleton_layout *layout, const amx_allocator *allocator,
                                  amx_skeleton **out, amx_error *err);

/* Bone `bone`'s five default tracks, indexed by amx_transform_value. */
static inline const amx_track *const *amx__skeleton_bone_defaults(const amx_skeleton *s, uint32_t bone)
{
    return &s->defaults[(size_t)bone * AMX_TRANSFORM_VALUE_COUNT];
}

/* Model matrix of a bone (skeleton.h): M = L for a root (parent_model NULL),
 * M_parent L when inheriting scale (parent_scale NULL), else
 * M_parent T(pos) S_parent^-1 T(pivot) R S T(-pivot), computed from L as
 * [S_parent^-1 A | pos + S_parent^-1 (t - pos)] for L = [A | t]. */
void amx__bone_model(const amx_mat34 *parent_model, const amx_vec3 *parent_scale, const amx_mat34 *local,
                     amx_vec3 pos, amx_mat34 *out);

/* Bone active (computed) at LOD level `lod` (< lod_count): distance 0 or farther than the level's. */
static inline bool amx__skeleton_bone_active(const amx_skeleton *s, uint32_t bone, uint32_t lod)
{
    float d = s->bones[bone].lod_distance;
    return d == 0.0f || s->lod_distances[lod] < d;
}

/* Last LOD level whose distance is <= distance (distance >= 0, not NaN). */
uint32_t amx__skeleton_lod_for_distance(const amx_skeleton *s, float distance);

/* ---- instances ---- */

/* Kinds of newer[] (the pose's kinds, pose_internal.h: 1 << AMX__POSE_POS / ROT / SCALE). */
enum { AMX__NEWER_POS = 1u, AMX__NEWER_ROT = 2u, AMX__NEWER_SCALE = 4u };

/* Per-bone state bits of an instance. */
enum {
    AMX__BONE_COMPUTED = 1u,       /* active at the current LOD level */
    AMX__BONE_INTERPOLATE = 2u,    /* computed, has a parent, disabled at the next level */
    AMX__BONE_SKIN_BLENDED = 4u,   /* skin[] holds a LOD blend, not model * inverse bind */
    AMX__BONE_MODEL_CHANGED = 8u,  /* model matrix rebuilt during the current pass */
    AMX__BONE_OUTPUT_CHANGED = 16u, /* model, world or skin changed during the current pass */
    AMX__BONE_TOUCHED = 32u,       /* a value was touched since the previous pass */
    AMX__BONE_EULER = 64u          /* the transform was in Euler mode when last gathered (a mode change touches it) */
};

/* The instance's local pose runs on the pose path (pose.h). `pose` (SoA) is
 * what the matrices are computed from: the model matrices come from the pose
 * kernels (amx_pose_to_model when every bone changed, else
 * amx__pose_bone_model per changed bone), then the local, world and skin
 * matrices of the changed bones (unless skipped).
 * Two writers feed the pose:
 * - the bones' transforms (the seed's values: user setters, the generic mixer
 *   path): a touched value (its bit in the bone's flags) is gathered into the
 *   pose at compute, and its bit cleared;
 * - the mixer's bone path, which writes pos / rotation / scale straight into
 *   the pose, sets changed[bone] (or pose_all_changed for every bone at once)
 *   and pose_changed, and marks the kind in
 *   newer[bone] (the transform does not hold it yet), clearing that value's
 *   bit in the bone's flags (the later write wins). It never touches the
 *   transforms' memory, so a frame driven by the mixer alone reads none.
 * amx_skeleton_instance_bone() copies the newer kinds into the transform
 * before returning it, so every read through the API sees current values. */
struct amx_skeleton_instance {
    amx_allocator allocator;
    size_t block_size;
    const amx_skeleton *skeleton;
    amx_mixer *mixer;            /* the registered mixer, or NULL */
    amx_animatable animatable;   /* no values; child bit i = bone i */
    uint32_t *flags;             /* the animatable's flag words */
    amx_transform *bones;        /* [bone_count], initialised in place, never moved */
    amx_pose pose;               /* the local pose (arrays in the block) */
    uint8_t *newer;              /* [bone_count] AMX__NEWER_* kinds the transform lacks */
    uint8_t *changed;            /* [bone_count] 1: the mixer's bone path changed the bone's pose */
    bool pose_changed;           /* some changed[] is set, or pose_all_changed */
    bool pose_all_changed;       /* every bone counts as changed by the bone path (changed[] aside) */
    uint8_t *gathered;           /* [bone_count] 1: a compute wrote the bone's pose from its transform (for the
                                    bone path, which then writes it again; it clears them) */
    bool any_gathered;           /* some gathered[] is set */
    amx_vec3 *pivots;            /* [bone_count] current pivot values */
    uint32_t custom_pivots;      /* bones whose pivot differs from the rest pivot */
    amx_mat34 *local, *model, *world, *skin; /* [bone_count] each */
    amx_mat34 root_world;        /* of the last compute */
    bool root_identity;          /* root_world is the identity: world = model */
    int32_t *channels;           /* [bone_count * AMX_TRANSFORM_VALUE_COUNT], -1 = none */
    uint8_t *state;              /* [bone_count] AMX__BONE_* bits */
    uint32_t euler_bones;        /* bones with AMX__BONE_EULER */
    uint32_t *marked;            /* [bone_count] scratch: the bones whose model matrix a compute rebuilds */
    char *name_buffer;           /* prefix + bone name + "." while registering */
    size_t name_capacity;
    float lod_blend_distance;    /* <= 0: no blend */
    uint32_t lod;                /* current LOD level */
    float blend_k;               /* 1 = no blend; else K = lerp(K_parent, K_own, blend_k) */
    uint32_t rebuilt_count;
    uint32_t skip;               /* AMX_SKELETON_SKIP_* outputs not computed */
};

/* Sets the LOD level and blend factor for distance (>= 0, not NaN): updates
 * the bones' COMPUTED / INTERPOLATE bits, touches the bones whose COMPUTED bit
 * changed and LOD-enables or disables their channels in the registered mixer. */
void amx__skeleton_instance_apply_distance(amx_skeleton_instance *inst, float distance);
/* LOD-enables or disables the registered channels of one bone. */
void amx__skeleton_instance_lod_enable_bone(amx_skeleton_instance *inst, uint32_t bone, bool enable);

#endif /* AMX_SKELETON_INTERNAL_H */
