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
 * workload does this with pthreads.
 *
 * Two ways to give the layers their inputs:
 * - fixed layers (amx_pose_character_create): layer i always plays clips[i];
 *   amx_pose_character_set_layer sets its time, weight and per-bone weights.
 * - driven by a play list (amx_pose_character_create_for_playlist): the
 *   character has AMX_PLAYLIST_SLOT_COUNT layers, one per slot, and a table
 *   of clips indexed by the animation index of the play list's set;
 *   amx_pose_character_apply_states copies a play list's slot states
 *   (amx_playlist_evaluate, playlist.h) into them: each playing slot's clip, local time, weight, additive flag and
 *   template, so transitions, fades, wrap modes and sync groups work as on a
 *   mixer. A template is resolved to per-bone weights
 *   (amx_weight_template_bone_weights, skeleton.h) into the character's own
 *   array for that slot when the slot's template changes, never per frame.
 *   The frame then matches amx_playlist_setup_mixer + amx_mixer_eval on a
 *   registered skeleton instance (bone values within the bounds of pose.h).
 *
 * Per frame, the normal active layers (weight > 0) are sampled and blended
 * over the rest pose (pose.h: layer weight x bone weight); then each active
 * additive layer, in slot order, is sampled as a delta
 * (amx_pose_sample_additive) and added on top (amx_pose_add, its weight and
 * bone weights); then the model matrices. A frame with no active layer gives
 * the rest pose (the mixer would leave its values as they were). */
#ifndef AMX_POSE_CHARACTER_H
#define AMX_POSE_CHARACTER_H

#include "api.h"

#include <stdint.h>

#include "alloc.h"
#include "animation_set.h"
#include "math.h"
#include "playlist.h"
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
AMX_API amx_result amx_pose_workspace_create(uint32_t max_bones, const amx_allocator *allocator,
                                             amx_pose_workspace **out);
AMX_API void amx_pose_workspace_free(amx_pose_workspace *workspace);
/* The blended local pose of the last character this workspace evaluated (its
 * bone count; valid until the next evaluation with the workspace). */
AMX_API const amx_pose *amx_pose_workspace_pose(const amx_pose_workspace *workspace);

typedef struct amx_pose_character_desc {
    const amx_skeleton *skeleton;        /* borrowed; its bone count is every clip's */
    uint32_t layer_count;                /* 1 .. AMX_POSE_CHARACTER_MAX_LAYERS */
    const amx_pose_clip *const *clips;   /* [layer_count], borrowed; may repeat */
} amx_pose_character_desc;

/* Fixed layers. Layers start at time 0, weight 0 (inactive) and no per-bone
 * weights; the model matrices are identities until the first evaluation.
 * AMX_ERR_INVALID_ARGUMENT (NULL, layer count, a NULL clip or one of another
 * bone count, a half-set allocator), AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. */
AMX_API amx_result amx_pose_character_create(const amx_pose_character_desc *desc, const amx_allocator *allocator,
                                             amx_pose_character **out);

/* A character driven by a play list (zero fields are the defaults). */
typedef struct amx_pose_character_playlist_desc {
    const amx_skeleton *skeleton;      /* borrowed; its bone count is every clip's */
    const amx_animation_set *set;      /* borrowed: the play list's set (its templates) */
    const amx_pose_clip *const *clips; /* [clip_count], borrowed: clips[i] plays the set's animation i
                                          (bound to skeleton); NULL entries allowed; may repeat */
    uint32_t clip_count;               /* the set's animation count */
    const char *template_prefix;       /* copied: the channel-name prefix the clips were bound with, used
                                          to resolve templates (default NULL: none) */
} amx_pose_character_playlist_desc;

/* AMX_PLAYLIST_SLOT_COUNT layers, one per play-list slot, all inactive until
 * amx_pose_character_apply_states; the cursor arrays fit the largest clip of
 * the table, and the per-slot template weights live in the same single
 * allocation. AMX_ERR_INVALID_ARGUMENT (NULL desc, skeleton, set or out, a
 * clip_count other than the set's animation count, a NULL table with
 * clip_count > 0, a clip of another bone count, a half-set allocator),
 * AMX_ERR_LIMIT (template_prefix longer than
 * AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME bytes), AMX_ERR_OUT_OF_MEMORY. *out
 * untouched on failure. */
AMX_API amx_result amx_pose_character_create_for_playlist(const amx_pose_character_playlist_desc *desc,
                                                          const amx_allocator *allocator, amx_pose_character **out);
AMX_API void amx_pose_character_free(amx_pose_character *character);

/* Inputs of layer `layer` for the next evaluations: clip time (seconds),
 * layer weight (<= 0: the layer is skipped, neither sampled nor blended) and
 * per-bone weights (NULL: 1 for every bone; else bone_count finite values >= 0,
 * borrowed until the next set_layer of this layer). AMX_ERR_INVALID_ARGUMENT
 * (NULL, layer out of range), AMX_ERR_NON_FINITE (time or weight); the layer is
 * unchanged on error. On a character driven by a play list it overrides the
 * layer until the next amx_pose_character_apply_states (clip and additive flag
 * stay those of the last applied state). */
AMX_API amx_result amx_pose_character_set_layer(amx_pose_character *character, uint32_t layer, float time, float weight,
                                                const float *bone_weights);

/* Inputs of every layer from a play list's slot states (amx_playlist_evaluate):
 * states[i] drives layer i for i < count (count <= AMX_PLAYLIST_SLOT_COUNT;
 * later layers untouched). A playing state (animation >= 0) sets the layer's
 * clip (clips[animation] of the table; a NULL entry plays the rest pose, as a
 * mixer slot whose animation lacks the bones' channels), time, weight,
 * additive flag and per-bone weights (its template of the set resolved for
 * the skeleton with template_prefix, cached per slot and resolved again only
 * when the slot's template or invert flag changes; none: 1 for every bone).
 * A state with animation -1 makes the layer inactive. The states are checked
 * first and a failure changes nothing: AMX_ERR_INVALID_ARGUMENT (NULL
 * character, a character with fixed layers, NULL states with count > 0,
 * count too large), AMX_ERR_INDEX_RANGE (animation < -1, or an animation /
 * template index outside the table / set), AMX_ERR_NON_FINITE (time or
 * weight of a playing state), AMX_ERR_UNSUPPORTED (a template whose bone
 * channels have different weights: see amx_weight_template_bone_weights).
 * Never allocates; O(bones log entries) per template change, else O(count). */
AMX_API amx_result amx_pose_character_apply_states(amx_pose_character *character, const amx_playlist_slot_state *states,
                                                   size_t count);

/* Makes normal layer `layer` sample a compressed clip (compress.h) instead
 * of its amx_pose_clip (clip NULL: the pose clip again), with the caller's
 * context of that clip (NULL: a search at every sample; results are the same).
 * Both are borrowed; the context belongs to this character's thread. An
 * additive layer ignores it (deltas play from the pose clip). On a character
 * driven by a play list, amx_pose_character_apply_states forgets it when the
 * layer's clip changes. AMX_ERR_INVALID_ARGUMENT (NULL character, layer out of range, a clip of
 * another bone count). Never allocates. */
typedef struct amx_compressed_clip amx_compressed_clip;
typedef struct amx_compressed_context amx_compressed_context;
AMX_API amx_result amx_pose_character_set_layer_compressed(amx_pose_character *character, uint32_t layer,
                                                           const amx_compressed_clip *clip,
                                                           amx_compressed_context *context);

/* One frame: amx_pose_sample of every active normal layer (with its cursors)
 * into the workspace, amx_pose_blend of them over the skeleton's rest pose,
 * amx_pose_sample_additive + amx_pose_add of every active additive layer,
 * amx_pose_to_model into the character. Nothing is done when the character
 * has more bones than the workspace. */
AMX_API void amx_pose_character_evaluate(amx_pose_character *character, amx_pose_workspace *workspace);

/* The crowd hook: amx_pose_character_evaluate on characters[begin, end) in
 * order (NULL entries skipped). Safe to call concurrently on disjoint ranges
 * with distinct workspaces. */
AMX_API void amx_pose_character_evaluate_range(amx_pose_character *const *characters, uint32_t begin, uint32_t end,
                                               amx_pose_workspace *workspace);

/* Range `part` (< parts) of [0, count) cut into `parts` contiguous ranges whose
 * sizes differ by at most 1: [*begin, *end). parts 0 or part >= parts: empty. */
AMX_API void amx_pose_range_split(uint32_t count, uint32_t parts, uint32_t part, uint32_t *begin, uint32_t *end);

/* The model matrices of the last evaluation (bone_count skeleton-space
 * matrices owned by the character, valid until the next one). */
AMX_API const amx_mat34 *amx_pose_character_model(const amx_pose_character *character);
/* Bytes of the character's allocation (a multiple of 64). */
AMX_API size_t amx_pose_character_size(const amx_pose_character *character);

#ifdef __cplusplus
}
#endif

#endif /* AMX_POSE_CHARACTER_H */
