/* animix/skeleton.h - skeletons, skeleton instances, bone LOD, and skeleton
 * weight templates built from a skeleton's hierarchy.
 *
 * A skeleton (amx_skeleton) is an immutable asset: bones with a name, a parent
 * (parents come before their children), a rest local transform (pos, rotation,
 * scale, pivot), an inverse bind matrix, an inherit-scale flag and an optional
 * LOD distance. Share it freely across threads.
 *
 * A skeleton instance (amx_skeleton_instance) is the per-character state: one
 * amx_transform per bone (in quaternion mode, starting at the rest pose),
 * registered with a mixer as detail channels "<prefix><bone>.pos",
 * "<prefix><bone>.rotquat", ... . amx_skeleton_instance_compute() then
 * computes, in one pass over the bones in order:
 *
 *   local L_i      = T(pos) T(pivot) R S T(-pivot)                 (transform.h)
 *   model M_i      = L_i                                  for a root,
 *                    M_parent L_i                          when the bone inherits scale,
 *                    M_parent T(pos) S_parent^-1 T(pivot) R S T(-pivot)  otherwise
 *                    (S_parent = the parent's scale value; a zero component inverts to 0)
 *   world W_i      = root_world M_i
 *   skin K_i       = M_i inverse_bind_i
 *
 * Only bones whose values were touched (and their descendants) are rebuilt.
 *
 * The local pose is an amx_pose (pose.h): the matrices come from the pose
 * kernels (amx_pose_to_model, SSE2 / NEON, when every bone changed; its scalar
 * reference per bone otherwise), within float rounding of the formulas above.
 * A registered mixer writes the bones' pos, rotquat and scale straight into
 * that pose (mixer.h); amx_skeleton_instance_bone() brings the bone's
 * transform values up to date before returning it, so read and write bone
 * values through a pointer it returned after the last amx_mixer_eval (a
 * pointer kept from before an evaluation may show older values; a value set
 * through such a pointer still wins over the mixer's when set after the
 * evaluation).
 *
 * Bone LOD: a bone with lod_distance d > 0 is not computed when the
 * character is at distance >= d (a bone never stays enabled farther than its
 * parent: children's distances are clamped to their parent's). Its mixer
 * channels are LOD-disabled (not evaluated) and its skin matrix follows its
 * nearest computed ancestor. Within `lod_blend_distance` before the switch
 * distance, bones about to be disabled have their skin matrix interpolated
 * toward the ancestor's (k = clamp((d - distance) / lod_blend_distance, 0, 1),
 * K = lerp(K_ancestor, K_own, k)), so nothing pops at the switch.
 *
 * Memory: creating a skeleton or an instance allocates once; registering
 * allocates the mixer's binding of the bones (mixer.h); computing and LOD
 * changes never allocate. An instance belongs to one thread
 * at a time. Ownership: the instance borrows the skeleton (it must outlive
 * it); the mixer borrows the instance's values once registered. */
#ifndef AMX_SKELETON_H
#define AMX_SKELETON_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "math.h"
#include "mixer.h"
#include "result.h"
#include "transform.h"
#include "weight_template.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_skeleton amx_skeleton;
typedef struct amx_skeleton_instance amx_skeleton_instance;

#define AMX_SKELETON_MAX_BONES 65535u
/* Longest registration prefix, in bytes (amx_skeleton_instance_register). */
#define AMX_SKELETON_MAX_PREFIX 255u

typedef struct amx_bone_desc {
    const char *name;   /* unique, non-empty; copied */
    int32_t parent;     /* -1 for a root, else an index lower than this bone's */
    amx_vec3 pos;       /* rest local translation */
    amx_quat rot;       /* rest local rotation (normalised when stored; all zero = identity) */
    amx_vec3 scale;     /* rest local scale; all three zero = (1, 1, 1) */
    amx_vec3 pivot;     /* rest pivot */
    const amx_mat34 *inverse_bind; /* NULL: the inverse of the rest model matrix */
    bool no_inherit_scale;         /* default false: the bone inherits its parent's scale */
    float lod_distance;            /* 0: always computed; else > 0 */
} amx_bone_desc;

/* Builds a skeleton from bones[count] (1 <= count <= AMX_SKELETON_MAX_BONES).
 * AMX_ERR_PARENT_ORDER (parent > own index or < -1), AMX_ERR_CYCLE (a bone
 * its own parent), AMX_ERR_DUPLICATE_NAME, AMX_ERR_INVALID_ARGUMENT (missing or
 * empty name, NULL bones or out, count 0, half-set allocator), AMX_ERR_LIMIT
 * (count too large), AMX_ERR_NON_FINITE (any non-finite number, LOD distance
 * included), AMX_ERR_VALUE_RANGE (negative LOD distance, singular rest model
 * matrix when inverse_bind is NULL), AMX_ERR_OUT_OF_MEMORY.
 * err (may be NULL) names the bone, e.g. "bone 7 'LeftHand': parent 9 does not
 * precede it". *out untouched on failure. */
AMX_API amx_result amx_skeleton_create(const amx_bone_desc *bones, uint32_t count, const amx_allocator *allocator,
                                       amx_skeleton **out, amx_error *err);
AMX_API void amx_skeleton_free(amx_skeleton *skeleton);

AMX_API uint32_t amx_skeleton_bone_count(const amx_skeleton *skeleton);
AMX_API const char *amx_skeleton_bone_name(const amx_skeleton *skeleton, uint32_t bone);
/* -1 for a root. */
AMX_API int32_t amx_skeleton_bone_parent(const amx_skeleton *skeleton, uint32_t bone);
AMX_API amx_result amx_skeleton_find_bone(const amx_skeleton *skeleton, const char *name, uint32_t *bone);
/* The bone's description as stored (name, parent, rest pose, clamped LOD
 * distance; inverse_bind points at the stored matrix). */
AMX_API void amx_skeleton_bone(const amx_skeleton *skeleton, uint32_t bone, amx_bone_desc *out);
/* Rest value of one of the bone's transform values, as a DEFAULT track. */
AMX_API const amx_track *amx_skeleton_default_track(const amx_skeleton *skeleton, uint32_t bone, amx_transform_value v);
/* True when `bone` is `ancestor` or below it. */
AMX_API bool amx_skeleton_is_descendant(const amx_skeleton *skeleton, uint32_t bone, uint32_t ancestor);

/* ---- skeleton weight templates from the hierarchy ---- */

/* Template `name` with, for every bone and each of its five channels
 * ("<prefix><bone>.pos", ".roteuler", ".rotquat", ".scale", ".pivot"):
 *   weight = inside  for the bones of root_bone's subtree at depth >= falloff,
 *   weight = outside + (inside - outside) * (depth + 1) / (falloff + 1)
 *            for subtree bones at depth < falloff (depth 0 = root_bone),
 *   weight = outside for every other bone.
 * So "upper body" = (skeleton, "upper_body", "", "Spine", 1, 0, 0).
 * inside and outside in [0, 1] (AMX_ERR_INVALID_WEIGHT); AMX_ERR_NOT_FOUND for
 * an unknown root bone. */
AMX_API amx_result amx_weight_template_from_subtree(const amx_skeleton *skeleton, const char *name, const char *prefix,
                                                    const char *root_bone, float inside, float outside,
                                                    uint32_t falloff, const amx_allocator *allocator,
                                                    amx_weight_template **out, amx_error *err);

typedef enum amx_template_op {
    AMX_TEMPLATE_OP_MIN,      /* min(a, b) - intersection */
    AMX_TEMPLATE_OP_MAX,      /* max(a, b) - union */
    AMX_TEMPLATE_OP_MULTIPLY, /* a * b */
    AMX_TEMPLATE_OP_COUNT
} amx_template_op;

/* Template `name` over the union of a's and b's channels; a channel absent
 * from one template counts as weight 1 there (the mixer's default). */
AMX_API amx_result amx_weight_template_combine(const amx_weight_template *a, const amx_weight_template *b,
                                               amx_template_op op, const char *name, const amx_allocator *allocator,
                                               amx_weight_template **out, amx_error *err);
/* Template `name` with every weight w replaced by 1 - w. */
AMX_API amx_result amx_weight_template_invert(const amx_weight_template *tpl, const char *name,
                                              const amx_allocator *allocator, amx_weight_template **out,
                                              amx_error *err);

/* Longest channel name amx_weight_template_bone_weights builds, in bytes. */
#define AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME 255u

/* Resolves a template (one of a set's, or a run-time one such as
 * amx_weight_template_from_subtree's) to per-bone weights for the pose path
 * (pose.h, pose_character.h): out[b] is the weight the mixer gives bone b's
 * channels "<prefix><bone>.pos", ".rotquat" and ".scale" (prefix may be NULL)
 * when the template is applied to a slot: w for a listed channel (1 - w when
 * invert), 1 for an unlisted one. The pose path has one weight per bone, so
 * the three must be equal (AMX_ERR_UNSUPPORTED otherwise, err names the bone;
 * ".roteuler" and ".pivot", which the pose path does not play, are not read).
 * count must be the skeleton's bone count. AMX_ERR_INVALID_ARGUMENT (NULL
 * tpl, skeleton or out, another count), AMX_ERR_LIMIT (a channel name longer
 * than AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME bytes); out is untouched on
 * failure. O(bones log entries), never allocates: call it when the template
 * changes, not every frame. Reads only immutable objects (thread-safe). */
AMX_API amx_result amx_weight_template_bone_weights(const amx_weight_template *tpl, bool invert,
                                                    const amx_skeleton *skeleton, const char *prefix, float *out,
                                                    uint32_t count, amx_error *err);

/* ---- instances ---- */

/* Outputs amx_skeleton_instance_compute may skip (amx_skeleton_instance_desc.skip):
 * their arrays then keep whatever they held (the identity from creation on). */
#define AMX_SKELETON_SKIP_LOCAL 1u /* local matrices */
#define AMX_SKELETON_SKIP_WORLD 2u /* world matrices (root_world * model) */
#define AMX_SKELETON_SKIP_SKIN 4u  /* skin matrices (model * inverse bind) */

typedef struct amx_skeleton_instance_desc {
    float lod_blend_distance; /* 0 (or desc NULL): the default 0.5 (units of distance);
                                 < 0 disables the blend; NaN or infinite: AMX_ERR_NON_FINITE */
    uint32_t skip;            /* AMX_SKELETON_SKIP_* (default 0: every output computed);
                                 unknown bits: AMX_ERR_INVALID_ARGUMENT */
} amx_skeleton_instance_desc;

/* desc may be NULL. Bones start at their rest pose, at distance 0, and the
 * matrices are already computed (root_world identity), so a first compute
 * without any change rebuilds nothing. AMX_ERR_INVALID_ARGUMENT (NULL skeleton
 * or out, half-set allocator), AMX_ERR_OUT_OF_MEMORY. */
AMX_API amx_result amx_skeleton_instance_create(const amx_skeleton *skeleton, const amx_skeleton_instance_desc *desc,
                                                const amx_allocator *allocator, amx_skeleton_instance **out);
AMX_API void amx_skeleton_instance_free(amx_skeleton_instance *inst);
AMX_API const amx_skeleton *amx_skeleton_instance_skeleton(const amx_skeleton_instance *inst);

/* Registers every bone's five values as detail channels "<prefix><bone>.<value>"
 * (prefix may be NULL). Values no animation animates are skipped. The instance
 * remembers the mixer for LOD (channels of bones disabled at the current
 * distance are LOD-disabled right away), and the mixer binds the bones to its
 * pose path (mixer.h: allocates the binding and the clips of the slots'
 * current animations). AMX_ERR_INVALID_ARGUMENT (NULL), AMX_ERR_LIMIT (prefix
 * longer than AMX_SKELETON_MAX_PREFIX), AMX_ERR_OUT_OF_MEMORY (the channels
 * are registered and evaluated on the per-channel path), else the mixer's
 * errors. */
AMX_API amx_result amx_skeleton_instance_register(amx_skeleton_instance *inst, amx_mixer *mixer, const char *prefix);
/* Channel id of a bone value in the registered mixer, or -1. */
AMX_API int32_t amx_skeleton_instance_channel(const amx_skeleton_instance *inst, uint32_t bone, amx_transform_value v);

/* The bone's transform (its values; set them directly for procedural poses),
 * brought up to date with what the mixer wrote into the pose. */
AMX_API amx_transform *amx_skeleton_instance_bone(amx_skeleton_instance *inst, uint32_t bone);
/* Puts every bone back to its rest pose (touching them). */
AMX_API void amx_skeleton_instance_reset_pose(amx_skeleton_instance *inst);

/* Sets the camera distance: changes the LOD level (enabling / disabling bone
 * channels in the registered mixer) and the LOD blend factor. AMX_ERR_NON_FINITE
 * for NaN; a negative distance counts as 0. */
AMX_API amx_result amx_skeleton_instance_set_distance(amx_skeleton_instance *inst, float distance);
/* True when the bone is computed at the current distance. */
AMX_API bool amx_skeleton_instance_bone_computed(const amx_skeleton_instance *inst, uint32_t bone);

/* Computes the matrices of the touched bones (root_world NULL = identity; a
 * changed root_world recomputes the world matrices of all bones). A LOD-disabled
 * bone gets its nearest computed ancestor's model, world and skin matrices
 * (its local matrix keeps its last value); a disabled root keeps its last model
 * and skin matrices (world = root_world * model). Never allocates. */
AMX_API void amx_skeleton_instance_compute(amx_skeleton_instance *inst, const amx_mat34 *root_world);
/* Arrays of bone_count matrices, valid after compute and until the next one. */
AMX_API const amx_mat34 *amx_skeleton_instance_local_matrices(const amx_skeleton_instance *inst);
AMX_API const amx_mat34 *amx_skeleton_instance_model_matrices(const amx_skeleton_instance *inst);
AMX_API const amx_mat34 *amx_skeleton_instance_world_matrices(const amx_skeleton_instance *inst);
AMX_API const amx_mat34 *amx_skeleton_instance_skin_matrices(const amx_skeleton_instance *inst);
/* Number of bones whose model matrix the last compute rebuilt because they
 * or an ancestor changed (for tests and profiling; when most bones changed,
 * compute may recompute the others too, in one SIMD pass, to the same values). */
AMX_API uint32_t amx_skeleton_instance_rebuilt_count(const amx_skeleton_instance *inst);

#ifdef __cplusplus
}
#endif

#endif /* AMX_SKELETON_H */
