/* animix/compress.h - compressed skeletal clips: quantised keys on a frame
 * grid, keyframe reduction whose error is measured on the whole bone chain,
 * allocation-free sampling into an amx_pose (pose.h).
 *
 * Compared with the original engine's sampled tracks (16-bit quaternion
 * components and raw float vectors, 9 and 13 bytes per key, every frame kept),
 * a compressed clip stores fewer keys at fewer bits, within stated errors.
 *
 * Building (amx_compressed_clip_create) binds an animation to a skeleton as
 * amx_pose_clip_create does (bone i: tracks "<prefix><bone>.pos", ".rotquat",
 * ".scale"; no track: the bone's rest value), then:
 * 1. Frames. The bound tracks are sampled (amx_track_eval) on a frame grid
 *    over [amx_animation_begin, amx_animation_end]: F = round(duration * rate)
 *    + 1 frames, frame f at begin + f * duration / (F - 1) (the rate is
 *    adjusted so that the last frame falls on the end). The rate is
 *    options->sample_rate, or by default the source's own key rate when every
 *    key lies within 1e-4 frames of one uniform grid (<= 1000 Hz); otherwise,
 *    for LINEAR and CONSTANT tracks, the frames are the sorted union of the
 *    key times (a time table, 4 bytes per frame: exact at every source key).
 *    Sources with curves (BEZIER or TCB tracks) are sampled at the first of
 *    30, 60, 120, 240, 480 Hz whose clip (all the steps below) measures within
 *    the tolerances at the frames and between them (the report's measure); a
 *    rate whose error exceeds them by at most 2x is first built again with the
 *    tolerances scaled by 0.97 tol / error (reduction checks the frames only;
 *    curves add a little between them). When even 480 Hz (the cap) does not
 *    meet them, or a rate would exceed F <= 65536, the clip of the last rate
 *    built at the tolerances is kept and the report says so
 *    (within_tolerance false). Step tracks (CONSTANT, and BEZIER whose every
 *    key is a step; a BEZIER track with only some step keys is a curve) hold
 *    each key until the next one: every time where one changes value (its
 *    key times and their loop repeats, to the float at which amx_track_eval
 *    changes) must be a frame, and when one is not on the grid chosen above
 *    the grid becomes a time table holding both. F <= 65536.
 * 2. Channels. A channel whose frames all equal its rest value (bit for bit)
 *    is REST (0 bytes); one whose frames are all equal is CONSTANT (its value
 *    stored once, exactly: 0 bytes per key); the others are animated. A
 *    CONSTANT channel that may take the rest value within the tolerances (the
 *    chain check of step 4; exporters often round the rest pose) becomes REST.
 * 3. Quantisation (animated channels). Per channel and component c, over the
 *    frames: min m_c and extent e_c, a width b_c in 0..24 bits, code
 *    q = round((v - m_c) / s_c) with step s_c = e_c / (2^b_c - 1), decoded
 *    v' = m_c + q s_c. Error bounds, with h = sqrt(sum_c (s_c / 2)^2)
 *    (tested in tests/test_compress.c):
 *      vectors (pos, scale): |v - v'| <= h;
 *      rotations: stored relative to a per-channel reference rotation g
 *        (the normalised mean of the frames): r = conj(g) q with r.w >= 0,
 *        x, y, z quantised, w' = sqrt(max(0, 1 - x'^2 - y'^2 - z'^2)),
 *        q' = normalise(g r'); rotation angle error theta <= 1.05 * 2 h / w_min
 *        (first order, 5 % for the second), w_min the smallest r.w of the
 *        channel. A channel that needs more than 24 bits, or whose w_min is
 *        below 0.05, keeps raw floats (32 bits per component; rotations as
 *        4 absolute components: exact).
 *    Widths come from per-channel budgets: a rotation error theta at joint j
 *    moves a point at distance R by <= theta R and adds theta to the model
 *    rotation of every joint below, so a channel's share of the tolerances is
 *    divided by the number of animated channels on the longest path through
 *    it and (rotations, scales) by the largest distance R_j from its joint to
 *    a point below it (joints and tips, over the clip). Each channel is then
 *    widened until its measured error at every frame is within its budget.
 *    The budgets are halved until the quantised clip's chain error (below) is
 *    within 80 % of the tolerances, then grown by 1.5x while it stays so (the
 *    budgets add worst cases; measured errors are smaller).
 * 4. Keyframe reduction (unless options->no_reduction), per channel, top-down
 *    (Ramer-Douglas-Peucker): a segment between two kept frames a, b replaces
 *    the frames between them by the interpolation of the two decoded keys
 *    (the sampler's; for a step channel, key a held: only frames equal to it
 *    within the tolerances go), and it is accepted only when, at every frame in (a, b),
 *    every joint of the channel's bone's subtree and its virtual tips stay
 *    within the tolerances in model space, the other channels being in their
 *    current (quantised, reduced) state; else it is split at the kept frame of
 *    largest deviation. So removing a key of a joint that moves a distant
 *    child too far is refused. Holding the channel at its rest value, then at
 *    its first value, is tried first (CONSTANT or REST when accepted). Three
 *    passes (at 50 %, 75 % and 95 % of the tolerances) share the slack between
 *    joints. Rotation keys more than 36 degrees apart are never joined.
 *    A channel keeping so many frames that storing all of them without frame
 *    numbers is smaller becomes dense (every frame a key, the restored frames
 *    checked on the chain again).
 * The tolerances hold at every frame (checked); between frames the result is
 * the interpolation of the same keys (step channels: the key at or before the
 * time, as their source, whose changes are frames), and the report measures
 * it there too.
 *
 * Interpolation (channels of step tracks are held: key a until key b, no
 * interpolation): vectors a + (b - a) s; rotations, for unit keys a, b with
 * d = dot(a, b), e = 1 - |d|: when |d| >= 0.95 (keys up to 36 degrees apart)
 * t' = s + s (s - 1/2) (s - 1) e (2/3 + 0.19 e), q = normalise((1 - t') a +
 * sign(d) t' b) (amx_pose_slerp's corrected nlerp, within 2e-6 rad of slerp),
 * else the same after amx_pose_slerp's arc halving (one kernel for both,
 * src/kernel/kernel_quat.h).
 *
 * Error measure (build and report). For every joint j, with M_j its model
 * matrix (skeleton.h formulas, computed in double) and Q_j = Q_parent q_j its
 * model rotation (the product of local rotations): position error
 * |o'_j - o_j| of the origin and of three tips o_j + d n_k (n_k the
 * normalised model axes X, Y, Z of the joint, d = options->tip_distance_mm),
 * against the source sampled with amx_track_eval; rotation error = the angle
 * of conj(Q_j) Q'_j, in model space (the local errors of a chain add up).
 *
 * Sampling (amx_compressed_clip_sample): time clamped to [begin, end] (a
 * looping clip wraps it into [begin, end) as looping tracks do); per animated
 * channel the segment of kept keys containing the time (the time's frame
 * found once, then a binary search on each channel's key frames, O(log keys);
 * direct for dense channels), its two keys decoded and interpolated (a step
 * channel decodes key a only). A caller-owned context keeps each channel's
 * decoded segment: forward playback seeks and decodes only the channels whose
 * segment the time has left (O(1) amortised), random access costs a search
 * per channel. With a context the static channels are one copy of the
 * context's image of them, the new keys are decoded together (quantised
 * rotations 4 at a time) and the rotations interpolated 4 at a time with the
 * pose path's SIMD kernels (src/kernel/), with the same results bit for bit
 * as without one. Never allocates.
 *
 * Bytes: the clip is one allocation; amx_compressed_clip_size() is its size,
 * everything included (header, channel descriptors and ranges, reference
 * rotations, constant values, the rest lists, key frame numbers (2 bytes per
 * stored key of a channel that is not dense), the time table, the bit stream
 * and its 8 bytes of padding). The rest pose is the skeleton's (not counted).
 * Bytes per source key = size / keys of the source tracks bound (every track
 * of the animation named after a bone's channel); bytes per stored key =
 * size / keys kept in animated channels.
 *
 * Ownership and threading: the clip borrows the skeleton (it must outlive the
 * clip), not the animation. A clip is immutable after creation and may be
 * sampled by any number of threads at once, each with its own context (a
 * context belongs to one clip and one thread at a time). */
#ifndef AMX_COMPRESS_H
#define AMX_COMPRESS_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "asset.h"
#include "pose.h"
#include "result.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_compressed_clip amx_compressed_clip;
typedef struct amx_compressed_context amx_compressed_context;

/* Longest clip, in frames (key frame numbers are 16-bit). */
#define AMX_COMPRESS_MAX_FRAMES 65536u
/* Highest options->sample_rate, in Hz. */
#define AMX_COMPRESS_MAX_SAMPLE_RATE 10000.0f

/* Build options; zero-initialised (or NULL) = every default. Negative values
 * are AMX_ERR_VALUE_RANGE, NaN or infinite ones AMX_ERR_NON_FINITE. */
typedef struct amx_compress_options {
    float units_per_meter;        /* length of 1 m in the skeleton's units; 0: 1 (metres); 100: centimetres */
    float max_position_error_mm;  /* model-space joints and tips; 0: 0.1 mm */
    float max_rotation_error_deg; /* model-space rotations; 0: 0.01 degree. A tolerance like ozz's
                                     (1 mm at joints and at tips 100 mm away, nothing else):
                                     max_position_error_mm 1 and this atan(1 / 100) = 0.573 degree, the
                                     angle that moves a tip 1 mm, so that only the tips limit rotations */
    float tip_distance_mm;        /* virtual tips' distance from each joint; 0: 100 mm */
    float sample_rate;            /* frames per second (<= AMX_COMPRESS_MAX_SAMPLE_RATE); 0: see step 1 above */
    bool no_reduction;            /* keep every frame (quantisation only); default false */
} amx_compress_options;

/* Error of a compressed clip against its source (amx_compressed_clip_measure),
 * sampled at every frame and 3 points between consecutive frames. Lengths in
 * mm (through units_per_meter), angles in degrees. within_tolerance: both
 * maxima within the tolerances of the options (defaults applied). */
typedef struct amx_compress_report {
    uint32_t samples;              /* times measured */
    double max_position_error_mm;  /* over joint origins and tips */
    uint32_t position_bone;        /* where it occurred */
    float position_time;
    bool position_at_tip;          /* at a tip rather than the joint origin */
    double mean_position_error_mm; /* over joint origins and samples */
    double max_rotation_error_deg; /* model space */
    uint32_t rotation_bone;
    float rotation_time;
    double max_local_rotation_error_deg; /* local rotations, for comparison */
    bool within_tolerance;         /* max position <= max_position_error_mm and max rotation <= max_rotation_error_deg */
} amx_compress_report;

/* Figures of a compressed clip. */
typedef struct amx_compressed_stats {
    size_t bytes;               /* amx_compressed_clip_size */
    uint64_t source_keys;       /* keys of the source tracks bound */
    uint64_t stored_keys;       /* keys kept in animated channels */
    uint32_t frame_count;       /* frames of the grid */
    uint32_t animated_channels, constant_channels, rest_channels;
    uint32_t raw_channels;      /* animated channels kept as floats */
    double bytes_per_source_key; /* bytes / source_keys (0 without source keys) */
    double bytes_per_stored_key; /* bytes / stored_keys (0 without stored keys) */
} amx_compressed_stats;

/* Builds a compressed clip of `animation` bound to `skeleton` (prefix may be
 * NULL; options may be NULL). report (may be NULL) receives the measured error
 * (amx_compressed_clip_measure). Errors: AMX_ERR_INVALID_ARGUMENT (NULL
 * skeleton, animation or out, half-set allocator), AMX_ERR_NON_FINITE and
 * AMX_ERR_VALUE_RANGE (options, see above), AMX_ERR_TYPE_MISMATCH (a track of
 * the wrong type, err names it), AMX_ERR_LIMIT (a name longer than 255 bytes,
 * more than AMX_COMPRESS_MAX_FRAMES frames: lower sample_rate), a source
 * track's evaluation error, AMX_ERR_OUT_OF_MEMORY. Working memory (about
 * 340 bytes per bone and frame plus 33 per animated channel and frame) is
 * allocated and freed during the call. On
 * success *out owns the clip (free with amx_compressed_clip_free); on failure
 * *out and *report are untouched and nothing stays allocated. Curve sources
 * without a sample_rate are built up to 10 times (step 1), each build measured. */
AMX_API amx_result amx_compressed_clip_create(const amx_skeleton *skeleton, const amx_animation *animation,
                                              const char *prefix, const amx_compress_options *options,
                                              const amx_allocator *allocator, amx_compressed_clip **out,
                                              amx_compress_report *report, amx_error *err);
/* NULL is a no-op. */
AMX_API void amx_compressed_clip_free(amx_compressed_clip *clip);

AMX_API uint32_t amx_compressed_clip_bone_count(const amx_compressed_clip *clip);
/* Bytes of the clip (its one allocation, everything included). */
AMX_API size_t amx_compressed_clip_size(const amx_compressed_clip *clip);
AMX_API float amx_compressed_clip_begin(const amx_compressed_clip *clip);
AMX_API float amx_compressed_clip_end(const amx_compressed_clip *clip);
AMX_API bool amx_compressed_clip_loops(const amx_compressed_clip *clip);
/* Frames per second of the grid; 0 for a time table (irregular frames). */
AMX_API double amx_compressed_clip_sample_rate(const amx_compressed_clip *clip);
/* Time of frame `frame` (< amx_compressed_stats.frame_count, else 0): the
 * grid's begin + frame * duration / (frames - 1), or the time table's entry.
 * At these times the clip holds its (decoded) keys; between them it
 * interpolates (see "Interpolation" above). */
AMX_API float amx_compressed_clip_frame_time(const amx_compressed_clip *clip, uint32_t frame);
AMX_API void amx_compressed_clip_stats(const amx_compressed_clip *clip, amx_compressed_stats *out);

/* Forward-playback state of one clip for one user: the decoded segment of
 * every animated channel and an image of the static channels. One allocation
 * (about 116 bytes per animated channel and 40 per bone).
 * AMX_ERR_INVALID_ARGUMENT (NULL clip or out, half-set allocator),
 * AMX_ERR_OUT_OF_MEMORY. The context borrows the clip. */
AMX_API amx_result amx_compressed_context_create(const amx_compressed_clip *clip, const amx_allocator *allocator,
                                                 amx_compressed_context **out);
AMX_API void amx_compressed_context_free(amx_compressed_context *ctx);
/* Forgets the decoded segments (the next sample searches every channel). */
AMX_API void amx_compressed_context_reset(amx_compressed_context *ctx);

/* Samples the clip at `time` (seconds, finite) into pose (bone_count equal to
 * the clip's; otherwise, or for a non-finite time, nothing is written).
 * ctx: a context of this clip, or NULL (binary search and decoding every
 * call). Results do not depend on ctx (forward, backward, random: identical). */
AMX_API void amx_compressed_clip_sample(const amx_compressed_clip *clip, float time, amx_compressed_context *ctx,
                                        amx_pose *pose);

/* Measures the clip against `animation` bound with `prefix` on the clip's
 * skeleton (normally its source) with the units and tip distance of options
 * (may be NULL; the tolerances only decide out->within_tolerance). Working memory is allocated and
 * freed. AMX_ERR_INVALID_ARGUMENT, the option and binding errors of
 * amx_compressed_clip_create, AMX_ERR_OUT_OF_MEMORY; *out untouched on failure. */
AMX_API amx_result amx_compressed_clip_measure(const amx_compressed_clip *clip, const amx_animation *animation,
                                               const char *prefix, const amx_compress_options *options,
                                               const amx_allocator *allocator, amx_compress_report *out,
                                               amx_error *err);

/* ---- serialised clips ---- */

/* Version of the serialised form (docs/format.md, "Compressed clips"): 2 adds
 * step channels; amx_compressed_clip_load reads versions 1 and 2. */
#define AMX_COMPRESSED_FORMAT_VERSION 2u

/* The clip as bytes: "AMXC", the format version, the total size, a CRC-32
 * of the rest, then every field little-endian (independent of the host).
 * The skeleton is not stored, only a fingerprint of its bone names and
 * parents. On success *out owns a buffer from allocator (amx_buffer_free).
 * AMX_ERR_INVALID_ARGUMENT, AMX_ERR_OUT_OF_MEMORY; *out untouched on failure. */
AMX_API amx_result amx_compressed_clip_save(const amx_compressed_clip *clip, const amx_allocator *allocator,
                                            amx_buffer *out, amx_error *err);

/* A clip from bytes written by amx_compressed_clip_save, bound to skeleton
 * (the clip borrows it; its bone names and parents must be the ones the clip
 * was built for). Everything is validated, whatever the bytes: sizes, counts,
 * widths, key frame numbers, bit ranges, that every channel of every bone is
 * described exactly once, finite numbers and unit rotations where they are
 * used (every key a channel can decode, raw ones included, within +-1e38, so
 * that sampling gives finite poses); a loaded clip is valid or does not exist. AMX_ERR_TRUNCATED (shorter
 * than announced), AMX_ERR_BAD_MAGIC, AMX_ERR_BAD_VERSION, AMX_ERR_CHECKSUM,
 * AMX_ERR_INVALID_DATA (another skeleton, inconsistent content, bytes after
 * the clip), AMX_ERR_LIMIT, AMX_ERR_INVALID_ARGUMENT, AMX_ERR_OUT_OF_MEMORY.
 * One allocation for the clip (plus one temporary). *out untouched on failure. */
AMX_API amx_result amx_compressed_clip_load(const void *data, size_t size, const amx_skeleton *skeleton,
                                            const amx_allocator *allocator, amx_compressed_clip **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_COMPRESS_H */
