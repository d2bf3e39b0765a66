/* animix/bvh.h - BVH (Biovision hierarchy, motion capture) importer.
 *
 * Reads the HIERARCHY (joints, offsets, per-joint channel lists and their
 * order) and the MOTION block (frame count, frame time, one line per frame)
 * into an amx_asset: one skeleton named after the animation (joints in file
 * order, rest pose = the OFFSETs, End Sites skipped) and one animation whose
 * key k is at k * frame time, with channels "<joint>.pos" (when the joint has
 * position channels) and "<joint>.rotquat": the file's Euler rotations in the
 * file's order, converted to quaternions (hemisphere-aligned key to key) and
 * interpolated linearly. The conversion is exact at the keys; converting
 * once at load makes evaluation and blending cheaper than Euler tracks.
 *
 * Every failure is a specific code and a message with the line number.
 * Thread-safe for distinct calls. */
#ifndef AMX_BVH_H
#define AMX_BVH_H

#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_bvh_options {
    uint32_t max_joints; /* default 1024 */
    uint32_t max_frames; /* default 2^22 */
} amx_bvh_options;

/* name: the animation's (and skeleton's) name, e.g. the file's stem; required. */
amx_result amx_bvh_load(const void *data, size_t size, const char *name, const amx_bvh_options *options,
                        const amx_allocator *allocator, amx_asset **out, amx_error *err);
/* Reads path; the name is the file's stem ("01_01" for ".../01_01.bvh"). */
amx_result amx_bvh_load_file(const char *path, const amx_bvh_options *options, const amx_allocator *allocator,
                             amx_asset **out, amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_BVH_H */
