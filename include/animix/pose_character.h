/* animix/pose_character.h - one character's frame on the fast skeleton path
 * (sample every layer -> blend -> model matrices, pose.h), and the crowd hook
 * for job systems.
 *
 * A character holds the state that lives from frame to frame: its layer
 * inputs, the layers' cursors and its model matrices, in ONE allocation made
 * at creation, aligned to 64 bytes and padded to a multiple of 64 bytes, so two
 * characters never share a cache line (no false sharing between threads). The
 * frame's temporaries (one pose per layer, the blended pose and the blend's
 * working memory) live in an amx_pose_workspace, one per thread, reused for
 * every character that thread evaluates: a crowd's memory traffic per frame is
 * then the model matrices, not every layer pose of every character. What a
 * frame reads, the skeleton and the clips, is immutable and may be shared by
 * any number of characters and threads.
 *
 * Crowds: characters are therefore independent. Any partition of an array of
 * characters into disjoint ranges may be evaluated concurrently, one thread
 * (with its own workspace) per range, and gives bit-identical results to one
 * thread evaluating them all (the same operations per character; nothing
 * shared is written). animix has no threads of its own and stays libc + libm:
 * a job system runs amx_pose_character_evaluate_range on ranges, e.g. with W
 * workers, workspace[w] created once per worker:
 *
 *     worker w:  amx_pose_range_split(count, W, w, &begin, &end);
 *                amx_pose_character_evaluate_range(characters, begin, end, workspace[w]);
 *
 * after the game thread set this frame's layer inputs (or each job sets the
 * inputs of its own range first). A character and a workspace belong to one
 * thread at a time; evaluation never allocates. bench/bench_anim.c's `crowd`
 * workload does this with pthreads. */
#ifndef AMX_POSE_CHARACTER_H
#define AMX_POSE_CHARACTER_H

#include <stdint.h>

#include "alloc.h"
#include "math.h"
#include "pose.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMX_POSE_CHARACTER_MAX_LAYERS 8u

typedef struct amx_pose_character amx_pose_character;
typedef struct amx_pose_workspace amx_pose_workspace;

/* Temporaries for characters of up to max_bones bones (one allocation).
 * AMX_ERR_INVALID_ARGUMENT (0 bones, NULL out, a half-set allocator),
 * AMX_ERR_OUT_OF_MEMORY. */
amx_result amx_pose_workspace_create(uint32_t max_bones, const amx_allocator *allocator, amx_pose_workspace **out);
void amx_pose_workspace_free(amx_pose_workspace *workspace);
/* The blended local pose of the last character this workspace evaluated (its
 * bone count; valid until the next evaluation with the workspace). */
const amx_pose *amx_pose_workspace_pose(const amx_pose_workspace *workspace);

typedef struct amx_pose_character_desc {
    const amx_skeleton *skeleton;        /* borrowed; its bone count is every clip's */
    uint32_t layer_count;                /* 1 .. AMX_POSE_CHARACTER_MAX_LAYERS */
    const amx_pose_clip *const *clips;   /* [layer_count], borrowed; may repeat */
} amx_pose_character_desc;

/* Layers start at time 0, weight 0 (inactive) and no per-bone weights; the
 * model matrices are identities until the first evaluation.
 * AMX_ERR_INVALID_ARGUMENT (NULL, layer count, a NULL clip or one of another
 * bone count, a half-set allocator), AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. */
amx_result amx_pose_character_create(const amx_pose_character_desc *desc, const amx_allocator *allocator,
                                     amx_pose_character **out);
void amx_pose_character_free(amx_pose_character *character);

/* Inputs of layer `layer` for the next evaluations: clip time (seconds),
 * layer weight (<= 0: the layer is skipped, neither sampled nor blended) and
 * per-bone weights (NULL: 1 for every bone; else bone_count finite values >= 0,
 * borrowed until the next set_layer of this layer). AMX_ERR_INVALID_ARGUMENT
 * (NULL, layer out of range), AMX_ERR_NON_FINITE (time or weight); the layer is
 * unchanged on error. */
amx_result amx_pose_character_set_layer(amx_pose_character *character, uint32_t layer, float time, float weight,
                                        const float *bone_weights);

/* One frame: amx_pose_sample of every active layer (with its cursors) into
 * the workspace, amx_pose_blend of them over the skeleton's rest pose,
 * amx_pose_to_model into the character. Nothing is done when the character
 * has more bones than the workspace. */
void amx_pose_character_evaluate(amx_pose_character *character, amx_pose_workspace *workspace);

/* The crowd hook: amx_pose_character_evaluate on characters[begin, end) in
 * order (NULL entries skipped). Safe to call concurrently on disjoint ranges
 * with distinct workspaces. */
void amx_pose_character_evaluate_range(amx_pose_character *const *characters, uint32_t begin, uint32_t end,
                                       amx_pose_workspace *workspace);

/* Range `part` (< parts) of [0, count) cut into `parts` contiguous ranges whose
 * sizes differ by at most 1: [*begin, *end). parts 0 or part >= parts: empty. */
void amx_pose_range_split(uint32_t count, uint32_t parts, uint32_t part, uint32_t *begin, uint32_t *end);

/* The model matrices of the last evaluation (bone_count skeleton-space
 * matrices owned by the character, valid until the next one). */
const amx_mat34 *amx_pose_character_model(const amx_pose_character *character);
/* Bytes of the character's allocation (a multiple of 64). */
size_t amx_pose_character_size(const amx_pose_character *character);

#ifdef __cplusplus
}
#endif

#endif /* AMX_POSE_CHARACTER_H */
