/* animix/bvh.h - BVH (Biovision hierarchy, motion capture) importer and writer.
 *
 * Reads the HIERARCHY (joints, offsets, per-joint channel lists and their
 * order) and the MOTION block (frame count, frame time, one line per frame)
 * into an amx_asset: one skeleton named after the animation and one animation.
 *
 * Skeleton: the ROOT / JOINT blocks in file order (parents precede children;
 * several ROOT blocks give several roots), rest pose pos = OFFSET, rotation
 * identity, scale 1; End Sites are parsed and dropped. A joint's name is the
 * rest of its ROOT / JOINT line up to an optional '{' (so it may hold spaces).
 *
 * Animation: key k at time float(k * frame time), LINEAR tracks:
 * - "<joint>.pos" (vec3) for joints with position channels: the OFFSET with
 *   each position channel's component replaced by the channel's value
 *   (components without a channel keep the OFFSET). Note: three.js's loader
 *   adds the OFFSET to the channel values instead; the two agree whenever a
 *   joint with position channels has OFFSET 0 (the usual root, and every
 *   joint of the shared test files).
 * - "<joint>.rotquat" (quat) for joints with rotation channels: the rotation
 *   channels composed in the file's order, first listed = outermost
 *   ("Zrotation Xrotation Yrotation" is R = Rz Rx Ry), degrees, any order
 *   (also 1 or 2 channels); computed in double, hemisphere-aligned key to key.
 *   The conversion is exact at the keys; converting once at load makes
 *   evaluation and blending cheaper than Euler tracks.
 * Keywords and channel names are case-insensitive; line breaks are \n, \r\n
 * or \r; numbers are read independently of the C locale. Lines after the
 * announced number of frames are ignored (some exporters write one more).
 *
 * Errors (specific code, message "line N: ...", frames counted from 0):
 * AMX_ERR_PARSE (unexpected keyword or brace, not a number, unknown channel),
 * AMX_ERR_TRUNCATED (the data ends early), AMX_ERR_INVALID_DATA (wrong number
 * of values in a frame, more than 6 or repeated channels, no channel at all),
 * AMX_ERR_DUPLICATE_NAME (two joints of one name), AMX_ERR_NON_FINITE (NaN,
 * inf or float-overflowing value, offset or frame time; key times beyond
 * float range), AMX_ERR_VALUE_RANGE (frame time <= 0, or so small that two
 * key times round to one float),
 * AMX_ERR_NO_KEYS ("Frames: 0"), AMX_ERR_LIMIT (joints or frames beyond the
 * options), AMX_ERR_OUT_OF_MEMORY, AMX_ERR_INVALID_ARGUMENT; amx_bvh_load_file
 * adds AMX_ERR_IO and prefixes messages with the path. On failure *out is
 * untouched and nothing stays allocated. The input is not NUL-terminated:
 * nothing past data + size is read. A frame count the data cannot hold is
 * reported without allocating for it.
 *
 * Memory: every allocation goes through the allocator (the asset keeps it).
 * Thread-safe for distinct calls. */
#ifndef AMX_BVH_H
#define AMX_BVH_H

#include "api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits; 0 (or options NULL) means the default. Values above
 * AMX_SKELETON_MAX_BONES / AMX_TRACK_MAX_KEYS are clamped to them. */
typedef struct amx_bvh_options {
    uint32_t max_joints; /* default 1024 */
    uint32_t max_frames; /* default 2^22 */
} amx_bvh_options;

/* Imports size bytes at data (data may be NULL when size is 0). name: the
 * animation's (and skeleton's) name, e.g. the file's stem; required, non-empty. */
AMX_API amx_result amx_bvh_load(const void *data, size_t size, const char *name, const amx_bvh_options *options,
                                const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path; the name is the file's stem ("01_01" for ".../01_01.bvh"; a
 * leading dot does not start an extension). */
AMX_API amx_result amx_bvh_load_file(const char *path, const amx_bvh_options *options, const amx_allocator *allocator,
                                     amx_asset **out, amx_error *err);

/* ---- writing ----
 *
 * amx_bvh_write writes one skeleton and one animation of an asset as BVH:
 * - HIERARCHY: the bones in skeleton order as ROOT / JOINT blocks (one ROOT
 *   per root bone), OFFSET = the rest translation; every joint has the three
 *   rotation channels in euler_order (first listed = outermost, as the
 *   importer reads them), roots and joints with a ".pos" track also the
 *   three position channels (Xposition Yposition Zposition) before them.
 *   Leaves get no End Site. One tab of indentation per level, at most 64
 *   (deeper joints are indented as level 64: the text stays linear in the
 *   number of joints).
 * - Channel order: euler_order for every joint; NULL: the order of the six
 *   whose angles read back exactly most often on test frames, ZXY first (a
 *   BVH source's own order wins; other sources' rotations get ZXY).
 * - MOTION: frames at frame_time = 1 / frame_rate, or, when frame_rate is 0,
 *   the animation's own spacing when all its bone tracks share uniformly
 *   spaced keys (the shortest decimal spacing whose multiples give the key
 *   times exactly), else 30 Hz; frame k is the animation at begin +
 *   float(k * frame_time), k = 0 .. round((end - begin) / frame_time). Per
 *   joint: its ".pos" track's value (else the rest translation) and Euler
 *   angles in degrees of its ".rotquat" track's value (else the rest
 *   rotation), chosen (among the float angles next to the exact conversion)
 *   so that reading them back gives the same float quaternion (up to sign);
 *   rotations for which no such angles were found are counted in the report.
 * A BVH -> BVH round trip therefore reads back the same positions and
 * rotations at every frame (all but a few near gimbal lock, counted). BVH
 * holds no scale, pivot or other value: a uniform positive rest scale is
 * baked into the offsets and positions of the bone's descendants (scales
 * within 1e-5 of 1 count as 1); bones with a pivot or another scale are
 * refused (AMX_ERR_UNSUPPORTED), and so are tracks other than "<bone>.pos"
 * (vec3), "<bone>.rotquat" (quat) and ".scale" tracks that hold the rest
 * scale, unless drop_unsupported leaves them out (counted).
 * Numbers are written with 9 significant digits (floats exactly), in the C
 * locale's format whatever the locale. Errors: AMX_ERR_INVALID_ARGUMENT (NULL
 * asset or out, a half-set allocator, an euler_order that is not a
 * permutation of X, Y, Z, a frame_rate not in (0, 1e6]), AMX_ERR_NOT_FOUND
 * (no skeleton, or no skeleton / animation of the given name),
 * AMX_ERR_UNSUPPORTED, AMX_ERR_LIMIT (more than 2^24 frames),
 * AMX_ERR_OUT_OF_MEMORY; *out untouched on failure. An asset without
 * animations gives one frame of the rest pose. */
typedef struct amx_bvh_write_options {
    const char *animation;   /* NULL: the asset's first animation */
    const char *skeleton;    /* NULL: the asset's first skeleton */
    const char *euler_order; /* e.g. "ZXY" (Z outermost); NULL: chosen (see above) */
    double frame_rate;       /* Hz; 0: from the keys (see above) */
    bool drop_unsupported;   /* leave out the tracks BVH cannot hold instead of failing */
} amx_bvh_write_options;

typedef struct amx_bvh_write_report {
    uint32_t joints, frames;
    double frame_time;           /* seconds */
    uint32_t dropped_tracks;     /* left out by drop_unsupported */
    uint32_t ignored_bones;      /* pivots and non-uniform or negative scales left out (drop_unsupported) */
    uint32_t inexact_rotations;  /* joint-frames whose angles read back to another float quaternion */
    char first_dropped[128];     /* the first dropped track's name, else "" */
} amx_bvh_write_report;

/* Writes the BVH text into *out (owned by the caller: amx_buffer_free).
 * options, report and err may be NULL. */
AMX_API amx_result amx_bvh_write(const amx_asset *asset, const amx_bvh_write_options *options,
                                 const amx_allocator *allocator, amx_buffer *out, amx_bvh_write_report *report,
                                 amx_error *err);
/* amx_bvh_write to path, through amx_write_file (no partial file on failure). */
AMX_API amx_result amx_bvh_write_file(const amx_asset *asset, const char *path, const amx_bvh_write_options *options,
                                      const amx_allocator *allocator, amx_bvh_write_report *report, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_BVH_H */
