/* animix/retarget.h - play an animation made for one skeleton on another.
 *
 * Offline conversion: amx_retarget_animation() builds a new amx_animation whose
 * tracks drive the target skeleton (put it in an animation set and play it
 * with the mixer as any other). The two skeletons have the same topology
 * (mapped bones have mapped parents) and may differ in proportions, rest
 * orientations and bone names.
 *
 * Bone map: source bone b pairs with target bone b' from the explicit pairs,
 * then (unless map_only) with the target bone of the same name. Topology: the
 * nearest paired ancestors of b and of b' must pair with each other (or both
 * be absent). Unpaired bones in between (an extra "Armature" root, a twist
 * bone) are allowed and assumed to stay at rest.
 *
 * Tracks: "<source_prefix><bone>.<value>" of a paired source bone becomes
 * "<target_prefix><bone'>.<value>":
 * - rotquat, AMX_RETARGET_ROTATION_MODEL (default): the source's change of
 *   model-space orientation from its rest pose is given to the target's rest
 *   pose. With S, T the rest rotations of the source and target bones in
 *   their rig's frame (products of the rest local rotations down from the
 *   topmost paired bone; the bones above it, such as an extra "Armature"
 *   root, are the rig's world and count as the identity), X(b) = S(b)^-1 T(b')
 *   for the pair and X_p(b) = S(parent of b)^-1 T(parent of b') (a parent
 *   above the paired bones, or none, counting as the identity):
 *       target_local = X_p(b)^-1 source_local X(b)
 *   so a source pose at rest gives the target's rest, and equal rest
 *   orientations transfer the rotations unchanged. Bones whose local axes
 *   differ (a rolled forearm, another rig's conventions) still move the same
 *   way in model space.
 * - rotquat, AMX_RETARGET_ROTATION_LOCAL: the change is taken in each bone's
 *   own rest frame: target_local = target_rest source_rest^-1 source_local
 *   (right only when the bones' local axes agree).
 * - pos: the offset from the rest translation, turned into the target
 *   parent's frame and scaled by the bone-length ratio k:
 *       target_pos = target_rest_pos + k X_p(b)^-1 (source_pos - source_rest_pos)
 *   (no X factor in LOCAL mode). k = |target_rest_pos| / |source_rest_pos|
 *   (a bone's length is its rest offset from its parent; for a root, its
 *   height above the model origin), or, for a source bone of length 0, the
 *   ratio of the summed lengths of every paired bone (1 when those are 0);
 *   translation_scale > 0 replaces k for every bone. So a walk retargeted
 *   onto a skeleton twice as big has twice the stride.
 * - roteuler, scale, pivot: copied unchanged (skeleton instances play
 *   rotquat; scales are relative).
 * Tracks of unpaired source bones are dropped; tracks that name no source
 * bone value (another prefix, another object, "Hips.color") are copied
 * unchanged. The conversion is exact for every track kind: the maps above are
 * applied to keys, tangents and default values (q -> A q B for unit A, B and
 * v -> c + M v commute with every interpolation of track.h), so the new track
 * evaluates to the map of the source track at every time. Rest scales and
 * pivots are not part of the frames (uniform scales are assumed).
 *
 * Ownership: the new animation belongs to the caller (give it to an animation
 * set or free it). Memory: allocates the animation and temporary arrays (all
 * freed on failure). Thread-safe on distinct outputs: the inputs are only read. */
#ifndef AMX_RETARGET_H
#define AMX_RETARGET_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum amx_retarget_rotation {
    AMX_RETARGET_ROTATION_MODEL, /* default: model-space change from rest */
    AMX_RETARGET_ROTATION_LOCAL, /* change in each bone's own rest frame */
    AMX_RETARGET_ROTATION_COUNT
} amx_retarget_rotation;

typedef struct amx_retarget_bone_pair {
    const char *source; /* bone name in the source skeleton */
    const char *target; /* bone name in the target skeleton */
} amx_retarget_bone_pair;

typedef struct amx_retarget_desc {
    const amx_skeleton *source;              /* the skeleton the animation was made for */
    const amx_skeleton *target;              /* the skeleton to play it on */
    const amx_animation *animation;          /* tracks "<source_prefix><bone>.<value>" */
    const char *source_prefix;               /* NULL: "" */
    const char *target_prefix;               /* NULL: "" */
    const amx_retarget_bone_pair *bone_map;  /* [bone_map_count]; NULL when 0 */
    uint32_t bone_map_count;
    bool map_only;                           /* default false: unmapped bones pair by equal names */
    amx_retarget_rotation rotation;          /* default AMX_RETARGET_ROTATION_MODEL */
    float translation_scale;                 /* 0 (default): bone-length ratios; > 0: this factor */
    const char *name;                        /* new animation's name; NULL: the source's */
} amx_retarget_desc;

/* Builds the retargeted animation into *out (untouched on failure). Errors:
 * AMX_ERR_INVALID_ARGUMENT (NULL desc, skeleton, animation or out, NULL bone_map
 * with a non-zero count, a NULL or empty name in a pair, an unknown rotation
 * mode, a half-set allocator), AMX_ERR_NON_FINITE / AMX_ERR_VALUE_RANGE
 * (translation_scale NaN/inf / negative), AMX_ERR_NOT_FOUND (a pair names an
 * unknown bone), AMX_ERR_DUPLICATE_NAME (a bone in two pairs),
 * AMX_ERR_INVALID_DATA (a pair whose nearest paired ancestors do not pair:
 * different topology), AMX_ERR_TYPE_MISMATCH (a bone value track of the wrong type, e.g.
 * a float "Hips.pos"), AMX_ERR_OUT_OF_MEMORY, and the track and animation
 * builders' errors (a converted key overflowing a float). err (may be NULL)
 * names the bone or track. */
AMX_API amx_result amx_retarget_animation(const amx_retarget_desc *desc, const amx_allocator *allocator,
                                          amx_animation **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_RETARGET_H */
