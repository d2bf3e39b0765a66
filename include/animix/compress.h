/* animix/compress.h - compressed skeletal clips: quantised keys on a frame
 * grid, keyframe reduction whose error is measured on the whole bone chain,
 * allocation-free sampling into an amx_pose (pose.h).
 *
 * amx_compressed_clip_create binds an animation to a skeleton as
 * amx_pose_clip_create does, samples it on a frame grid (or a time table),
 * stores rest and constant channels once and the others quantised per
 * component, then removes the keys whose loss keeps every joint below (and
 * virtual tips 100 mm away) within the tolerances in model space: 0.1 mm and
 * 0.01 degree by default. Sampling interpolates the kept keys (vectors
 * linearly, rotations with amx_pose_slerp's corrected nlerp); a caller-owned
 * context makes forward playback O(1) amortised. The full contract (frames,
 * channels, quantisation and its error bounds, reduction, interpolation, the
 * error measure, the bytes counted) is docs/compression.md.
 *
 * Ownership and threading: the clip is one allocation and borrows the
 * skeleton (it must outlive the clip), not the animation. A clip is immutable
 * after creation and may be sampled by any number of threads at once, each
 * with its own context (a context belongs to one clip and one thread at a
 * time). Never allocates while sampling. */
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
 * interpolates (docs/compression.md, "Interpolation"). */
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
