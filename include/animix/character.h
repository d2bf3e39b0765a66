/* animix/character.h - one animated character: the seed's runtime objects put
 * together (an animation set's mixer, a play list driving it, a skeleton
 * instance registered with it, IK jobs after the mix), with a small API:
 * create from a set and a skeleton, set the mix through the play list,
 * advance to a global time, read the matrices.
 *
 *     amx_character_desc d = {0};
 *     d.set = amx_asset_animation_set(asset);
 *     d.skeleton = amx_asset_skeleton(asset, 0);
 *     amx_character_create(&d, NULL, &hero, &err);
 *     amx_playlist_transition(amx_character_playlist(hero), walk, 0.0, 0.0f, AMX_WRAP_MODE_REPEAT, NULL);
 *     amx_character_add_two_bone_ik(hero, &left_leg, &left);   (optional)
 *     each frame:
 *         amx_character_two_bone_ik(hero, left)->target = foot_target;
 *         amx_character_advance(hero, time, &root_world);
 *         skin with amx_character_skin_matrices(hero)
 *
 * One frame (amx_character_advance) is: amx_playlist_setup_mixer at the
 * global time, amx_mixer_eval (the bones on the pose path, mixer.h), the
 * skeleton's matrices (amx_skeleton_instance_compute), then, when IK jobs
 * were added, each job in the order added with its current inputs, and the
 * matrices again. amx_character_mix and amx_character_solve split the frame
 * in two for callers that place IK targets from the animated pose
 * (amx_character_blend is the mix without the matrices).
 *
 * Everything the character is made of stays reachable (amx_character_mixer,
 * _playlist, _instance), so every feature of those objects applies: weight
 * templates and channel weights, additive slots, sync groups, bone LOD, non-bone
 * channels (register any animatable with amx_character_mixer), root motion and
 * markers from the play list.
 *
 * Crowds: characters are independent (each owns all its per-frame state;
 * the set and the skeleton are immutable and shared), so any partition of an
 * array into ranges may be advanced concurrently, one thread per range
 * (amx_character_advance_range with amx_pose_range_split, pose_character.h),
 * with bit-identical results.
 *
 * Memory: creating allocates (the mixer, the instance, the mixer's binding of
 * the bones); a slot's animation makes its clip the first time it plays
 * (mixer.h); a frame never allocates. Ownership: the character borrows the set
 * and the skeleton (they must outlive it) and owns its mixer, play list and
 * instance. Threading: a character belongs to one thread at a time. */
#ifndef AMX_CHARACTER_H
#define AMX_CHARACTER_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "animation_set.h"
#include "ik.h"
#include "math.h"
#include "mixer.h"
#include "playlist.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_character amx_character;

/* IK jobs a character runs after the mix, two-bone and aim together. */
#define AMX_CHARACTER_MAX_IK 8u

typedef struct amx_character_desc {
    const amx_animation_set *set;   /* required; borrowed */
    const amx_skeleton *skeleton;   /* required; borrowed */
    const char *prefix;             /* bone channel prefix ("<prefix><bone>.pos"), NULL: none */
    amx_quat_blend quat_blend;      /* the mixer's (default AMX_QUAT_BLEND_WEIGHTED_SUM) */
    uint32_t mixer_flags;           /* AMX_MIXER_* (e.g. AMX_MIXER_FILL_REST) */
    uint32_t skip;                  /* AMX_SKELETON_SKIP_* outputs not computed (default: none) */
    float lod_blend_distance;       /* as amx_skeleton_instance_desc's */
} amx_character_desc;

/* AMX_ERR_INVALID_ARGUMENT (NULL desc, set, skeleton or out, a bad blend mode,
 * flag or skip bit, a half-set allocator), AMX_ERR_NON_FINITE (LOD blend
 * distance), AMX_ERR_LIMIT (prefix too long), AMX_ERR_OUT_OF_MEMORY; err (may
 * be NULL) says which part failed. *out untouched on failure. */
AMX_API amx_result amx_character_create(const amx_character_desc *desc, const amx_allocator *allocator,
                                        amx_character **out, amx_error *err);
AMX_API void amx_character_free(amx_character *character);

/* The parts, owned by the character (valid until it is freed). */
AMX_API amx_playlist *amx_character_playlist(amx_character *character);
AMX_API amx_mixer *amx_character_mixer(amx_character *character);
AMX_API amx_skeleton_instance *amx_character_instance(amx_character *character);

/* Channel weights for slot `slot` from a weight template that need not be in
 * the set (e.g. amx_weight_template_from_subtree at run time): each frame,
 * after the play list set the slot up, the listed channels present in the
 * mixer get weight w (1 - w with invert), as amx_mixer_apply_weights. The
 * template is resolved to channel ids now (allocates; only read during the
 * call); mask NULL removes the slot's mask. A slot with a mask ignores the
 * play list's template for the channels the mask lists. AMX_ERR_INDEX_RANGE
 * (slot), AMX_ERR_OUT_OF_MEMORY (the old mask is kept). */
AMX_API amx_result amx_character_set_mask(amx_character *character, uint32_t slot, const amx_weight_template *mask,
                                          bool invert);

/* Adds a copy of job (its instance field is replaced by the character's) to
 * the jobs run after the mix; *out_index (may be NULL) receives its index for
 * amx_character_two_bone_ik. The job is validated now (its errors, ik.h) and
 * at each frame. AMX_ERR_LIMIT when AMX_CHARACTER_MAX_IK jobs exist. */
AMX_API amx_result amx_character_add_two_bone_ik(amx_character *character, const amx_ik_two_bone_job *job,
                                                 uint32_t *out_index);
AMX_API amx_result amx_character_add_aim_ik(amx_character *character, const amx_ik_aim_job *job, uint32_t *out_index);
/* The job added as `index` (set its target, pole and weight before a frame;
 * read `reached` after), or NULL for an index that is not a job of that kind. */
AMX_API amx_ik_two_bone_job *amx_character_two_bone_ik(amx_character *character, uint32_t index);
AMX_API amx_ik_aim_job *amx_character_aim_ik(amx_character *character, uint32_t index);
/* Removes every IK job. */
AMX_API void amx_character_clear_ik(amx_character *character);

/* One frame at global_time (seconds; times must not decrease while slots are
 * synchronised), root_world NULL = identity. Returns the first error of the
 * play list's setup (the frame still evaluates the slots that could be set up)
 * or of an IK job (the jobs after it still run). AMX_ERR_NON_FINITE for a
 * NaN / infinite time: nothing done. */
AMX_API amx_result amx_character_advance(amx_character *character, double global_time, const amx_mat34 *root_world);
/* The first half of advance: amx_character_blend, then the matrices (of the animated pose). */
AMX_API amx_result amx_character_mix(amx_character *character, double global_time, const amx_mat34 *root_world);
/* The play list's setup, the masks and the mixer's evaluation only: the
 * animated local pose, no matrix (same errors as advance). */
AMX_API amx_result amx_character_blend(amx_character *character, double global_time);
/* The second half: the IK jobs on the current matrices, then the matrices
 * again (nothing when there is no job). */
AMX_API amx_result amx_character_solve(amx_character *character, const amx_mat34 *root_world);

/* The crowd hook: amx_character_advance on characters[begin, end) in order
 * (NULL entries skipped) at one time and root_world (NULL: identity); safe on
 * disjoint ranges from several threads. Returns the first error. */
AMX_API amx_result amx_character_advance_range(amx_character *const *characters, uint32_t begin, uint32_t end,
                                               double global_time, const amx_mat34 *root_world);

/* The matrices of the last frame (amx_skeleton_instance_*_matrices). */
AMX_API const amx_mat34 *amx_character_model_matrices(const amx_character *character);
AMX_API const amx_mat34 *amx_character_world_matrices(const amx_character *character);
AMX_API const amx_mat34 *amx_character_skin_matrices(const amx_character *character);
AMX_API uint32_t amx_character_bone_count(const amx_character *character);

#ifdef __cplusplus
}
#endif

#endif /* AMX_CHARACTER_H */
