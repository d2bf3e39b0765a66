/* animix/bvh.h - BVH (Biovision hierarchy, motion capture) importer.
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
amx_result amx_bvh_load(const void *data, size_t size, const char *name, const amx_bvh_options *options,
                        const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path; the name is the file's stem ("01_01" for ".../01_01.bvh"; a
 * leading dot does not start an extension). */
amx_result amx_bvh_load_file(const char *path, const amx_bvh_options *options, const amx_allocator *allocator,
                             amx_asset **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_BVH_H */
