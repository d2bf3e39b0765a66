/* animix/pose.h - the fast skeleton path: structure-of-arrays poses, clips
 * bound to a skeleton, batched sampling, per-bone weighted blending and
 * direct TRS -> model matrices.
 *
 * The generic channel mixer (mixer.h) drives any animated value; this path is
 * for the common case where the channels are the bones of one skeleton:
 *
 *   amx_pose_clip   an animation bound to a skeleton once: for every bone its
 *                   position, rotation and scale tracks (or the rest value).
 *                   Tracks with identical key times share one "timeline", so a
 *                   sample locates each distinct timeline once (forward cursor,
 *                   else binary search: O(log keys) at any time, whatever the
 *                   clip length) and then interpolates all its tracks; by
 *                   default the timelines of a clip are merged into one (see
 *                   "Key timelines" below).
 *   amx_pose        bone_count translations, rotations, scales (contiguous).
 *   amx_pose_blend  layers with a weight and optional per-bone weights.
 *   amx_pose_to_model  3x4 model matrices, parents first.
 * SIMD: SSE2 on x86, NEON (Advanced SIMD) on AArch64, in the quaternion
 * interpolation, the blend and the matrices; the portable scalar code is
 * their reference, bit-identical on both (the internal amx__pose_*_scalar of
 * src/pose/pose_internal.h, compared in tests/test_pose.c; NEON tested under
 * qemu-aarch64 by scripts/ci-neon.sh).
 *
 * Semantics, compared with the generic path (mixer.h, skeleton.h):
 * - sampling equals amx_track_eval on each track, except that LINEAR rotation
 *   tracks are interpolated with amx_pose_slerp (below) instead of the double
 *   precision amx_quat_slerp; vectors are bit-identical (on merged timelines:
 *   at every key, and within rounding between keys, see "Key timelines"). Tracks of other kinds
 *   (BEZIER, TCB, CONSTANT, looping tracks) go through amx_track_eval.
 *   amx_pose_sample_reference evaluates every track with amx_track_eval.
 * - blending is the mixer's AMX_QUAT_BLEND_WEIGHTED_SUM: per bone, with
 *   b = layer weight * bone weight (layers with b <= 0 skipped), translation
 *   and scale are sum(b v) / sum(b); the rotation is normalise(sum(b q')),
 *   q' = q moved to the hemisphere of the running sum. A bone without any
 *   contributor takes the rest pose. Order-independent up to rounding.
 * - model matrices equal amx_skeleton_instance_compute's: M = M_parent L with
 *   L = T(pos) T(pivot) R S T(-pivot), and bones without scale inheritance
 *   follow skeleton.h. The float operations differ (within 1e-6 relative).
 *
 * Memory: a pose is one allocation, a clip two (its bindings, and a
 * frame-major copy of its LINEAR keys: 12 or 16 bytes per key and track, on
 * the merged timeline when merged), both made at creation; sampling, blending
 * and matrices never allocate. Threading: a clip is immutable after creation and
 * may be shared by any number of threads; a pose and a cursor array belong to
 * one thread at a time. The clip borrows the skeleton and the animation. */
#ifndef AMX_POSE_H
#define AMX_POSE_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "math.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A local pose: bone_count entries in each array (caller may read and write them). */
typedef struct amx_pose {
    uint32_t bone_count;
    amx_vec3 *translations;
    amx_quat *rotations;
    amx_vec3 *scales;
    /* Working memory of amx_pose_blend when the pose is its output (16-byte
     * aligned, 5 * ((bone_count + 3) / 4 * 4) floats): not part of the pose. */
    float *work;
} amx_pose;

/* One allocation; the pose starts at the skeleton's rest pose when skeleton is
 * non-NULL, else at identity. AMX_ERR_INVALID_ARGUMENT (count 0, NULL out, a
 * skeleton of another bone count, a half-set allocator), AMX_ERR_OUT_OF_MEMORY. */
AMX_API amx_result amx_pose_create(uint32_t bone_count, const amx_skeleton *skeleton, const amx_allocator *allocator,
                                   amx_pose **out);
AMX_API void amx_pose_free(amx_pose *pose);
/* The skeleton's rest pose (pose->bone_count must equal the skeleton's). */
AMX_API void amx_pose_set_rest(amx_pose *pose, const amx_skeleton *skeleton);

typedef struct amx_pose_clip amx_pose_clip;

/* Binds `animation` to `skeleton`: bone i uses the tracks "<prefix><bone>.pos",
 * ".rotquat" and ".scale" (prefix may be NULL); a missing track gives the bone's
 * rest value. AMX_ERR_TYPE_MISMATCH (a track of the wrong type, err names it),
 * AMX_ERR_INVALID_ARGUMENT, AMX_ERR_LIMIT (prefix + name longer than 255
 * bytes), AMX_ERR_OUT_OF_MEMORY; *out untouched on failure. */
AMX_API amx_result amx_pose_clip_create(const amx_skeleton *skeleton, const amx_animation *animation,
                                        const char *prefix, const amx_allocator *allocator, amx_pose_clip **out,
                                        amx_error *err);

/* Key timelines. Keyframe-reduced clips give their tracks different key times;
 * sampling then locates every distinct timeline and scatters short rows. By
 * default the clip merges them at creation into one timeline, the union of
 * all key times, storing every LINEAR track at every union time: its own key
 * where it has one, else amx_track_eval's value there (a point of the original
 * segment). This is exact up to float rounding:
 * - vectors: at every union time (so at every original key) bit-identical to
 *   amx_track_eval; between, the lerp of two points of the same segment, which
 *   differs from amx_track_eval by rounding only (measured <= 1.0 FLT_EPSILON
 *   times the track's largest |component|, tested bound 8 FLT_EPSILON);
 * - rotations: the inserted keys are the double-precision slerp of the
 *   original keys, so the sample is amx_pose_slerp on a piece of the original
 *   arc: within the amx_pose_slerp bound (2e-6 rad) of amx_track_eval, as for
 *   unmerged clips (tests/test_pose.c, docs/performance.md).
 * The cost is memory: every track gets a key at every union time. Merging is
 * skipped when the merged rows would take more than max_merge_growth times
 * the bytes of the separate rows (default 16; the keyframe-reduced
 * ProAnimationBank jog and run need about 9 and 10: their reducer left keys at
 * fractional frames, 155 and 163 distinct times). AMX_POSE_CLIP_SEPARATE_TIMELINES
 * keeps every timeline (vectors then bit-identical to amx_track_eval at every
 * time; slower sampling when there are many timelines). */
#define AMX_POSE_CLIP_SEPARATE_TIMELINES 1u
#define AMX_POSE_CLIP_DEFAULT_MERGE_GROWTH 16u

typedef struct amx_pose_clip_options {
    const char *prefix;        /* track name prefix, as amx_pose_clip_create's (NULL: none) */
    uint32_t flags;            /* AMX_POSE_CLIP_* (0: merge timelines) */
    uint32_t max_merge_growth; /* 0: AMX_POSE_CLIP_DEFAULT_MERGE_GROWTH */
} amx_pose_clip_options;

/* amx_pose_clip_create with options (NULL: the defaults, as
 * amx_pose_clip_create with a NULL prefix); AMX_ERR_INVALID_ARGUMENT also for
 * unknown flags. */
AMX_API amx_result amx_pose_clip_create_with_options(const amx_skeleton *skeleton, const amx_animation *animation,
                                                     const amx_pose_clip_options *options,
                                                     const amx_allocator *allocator, amx_pose_clip **out,
                                                     amx_error *err);
AMX_API void amx_pose_clip_free(amx_pose_clip *clip);
AMX_API uint32_t amx_pose_clip_bone_count(const amx_pose_clip *clip);
/* Number of amx_track_cursor a sampling user keeps for this clip (one per
 * distinct timeline plus one per generic track); any values are valid. */
AMX_API uint32_t amx_pose_clip_cursor_count(const amx_pose_clip *clip);
/* Number of key timelines: 1 when merged, else the distinct ones (profiling). */
AMX_API uint32_t amx_pose_clip_timeline_count(const amx_pose_clip *clip);
/* Bytes of the clip's two allocations (profiling). */
AMX_API size_t amx_pose_clip_size(const amx_pose_clip *clip);

/* Samples the clip at `time` (seconds, the tracks' own time; finite) into
 * pose (bone_count equal to the clip's). cursors: amx_pose_clip_cursor_count
 * entries, or NULL (binary search every time). */
AMX_API void amx_pose_sample(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, amx_pose *pose);
/* Same with amx_track_eval on every track (the exact reference). */
AMX_API void amx_pose_sample_reference(const amx_pose_clip *clip, float time, amx_pose *pose);

/* One blend layer: pose, layer weight and optional per-bone weights
 * (bone_weights NULL: 1 for every bone; else bone_count finite values >= 0). */
typedef struct amx_pose_layer {
    const amx_pose *pose;
    float weight;
    const float *bone_weights;
} amx_pose_layer;

/* out = blend of layers[count] (semantics above; rest for bones no layer
 * contributes to). Every pose has out's bone count; out may not be a layer.
 * Rotations are accumulated 4 bones at a time with SSE2 on x86, NEON on AArch64. */
AMX_API void amx_pose_blend(const amx_pose_layer *layers, uint32_t count, const amx_pose *rest, amx_pose *out);

/* model[bone_count] = skeleton-space 3x4 matrices of the pose (the matrix
 * products with SSE2 on x86, NEON on AArch64). */
AMX_API void amx_pose_to_model(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model);

/* Shortest-arc interpolation of unit quaternions used by amx_pose_sample: a
 * normalised lerp at a corrected time when cos(half angle) = |dot(a, b)| >=
 * 0.95 (rotations up to 36 degrees apart: nearly every pair of adjacent keys),
 * else the same after halving the arc 1 to 3 times (exact midpoints; no
 * transcendental function). Angle error vs the exact amx_quat_slerp <= 2e-6
 * rad (formula and bound in src/kernel/kernel_quat.h, measured in
 * tests/test_pose.c, docs/performance.md). Unit result. */
AMX_API amx_quat amx_pose_slerp(amx_quat a, amx_quat b, float t);

/* ---- additive layers (additive.h) ----
 * An additive animation (amx_additive_animation) bound with
 * amx_pose_clip_create gives a delta pose: translations dt, rotations dq,
 * scales ds (every pose scale is a scale ratio: bone channels "<bone>.scale").
 * Typical frame: amx_pose_blend the normal layers into pose, then
 * amx_pose_add each delta layer in order. */

/* amx_pose_sample into delta, except that a bone value without a track is
 * the identity delta (translation 0, rotation identity, scale 1), not the
 * rest value. Same arguments as amx_pose_sample. */
AMX_API void amx_pose_sample_additive(const amx_pose_clip *clip, float time, amx_track_cursor *cursors,
                                      amx_pose *delta);

/* Adds delta on top of pose, per bone with b = weight * bone weight
 * (bone_weights NULL: 1 for every bone; else bone_count finite values >= 0;
 * weight finite; weight <= 0 or b == 0 leaves the bone unchanged):
 *   t = t + b dt,  r = normalise(r slerp(identity, dq, b)),  s = s (1 + b (ds - 1)) per axis,
 * in double, with the floating-point operations of the mixer's additive slots
 * (bit-identical to amx_mixer_eval on the same base and delta values). Both
 * poses have the same bone count. Never allocates. */
AMX_API void amx_pose_add(amx_pose *pose, const amx_pose *delta, float weight, const float *bone_weights);

#ifdef __cplusplus
}
#endif

#endif /* AMX_POSE_H */
