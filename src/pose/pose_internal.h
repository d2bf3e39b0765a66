/* Internal layout of the fast skeleton path (pose.h). Not installed.
 *
 * A clip is two allocations: the struct with its timelines and channels
 * (sized for the worst case, 3 per bone), then the rows block (the merged key
 * times when the timelines were merged, per timeline its bone lists and
 * frame-major key rows, the list of GENERIC channels, and the REST channels'
 * bones and values per kind).
 * Channel 3 i + c is bone i's position (c = 0), rotation (1) or scale (2). */
#ifndef AMX_POSE_INTERNAL_H
#define AMX_POSE_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "animix/pose.h"

#include "internal.h"
#include "kernel/kernel_quat.h"

/* How a channel is sampled. */
enum {
    AMX__POSE_REST = 0,   /* no track: the bone's rest value */
    AMX__POSE_LINEAR = 1, /* non-looping LINEAR track: interpolated here on its timeline */
    AMX__POSE_GENERIC = 2 /* any other track: amx_track_eval with its own cursor */
};

/* Channel kinds of a bone. */
enum { AMX__POSE_POS = 0, AMX__POSE_ROT = 1, AMX__POSE_SCALE = 2 };

/* Distinct key times shared by one or more LINEAR tracks, with their keys
 * copied frame-major: row k holds key k of every channel of a kind, so a sample
 * reads two contiguous rows per kind (the tracks stay the reference). A merged
 * timeline (the union of the clip's key times, pose_clip.c) holds every LINEAR
 * channel, its rows the tracks' values at the union times. */
typedef struct amx__pose_timeline {
    const float *times;     /* a track's times, or the merged times in the rows block */
    uint32_t key_count;
    uint32_t walk;          /* build time only: position in the union of the times */
    uint32_t counts[3];     /* channels of each kind on this timeline */
    uint32_t *bones[3];     /* [counts[c]] destination bone of each channel */
    bool dense[3];          /* bones[c][j] == j for every j: rows map onto the pose arrays */
    amx_vec3 *pos_rows;     /* [key_count][counts[POS]] */
    amx_quat *rot_rows;     /* [key_count][counts[ROT]] */
    amx_vec3 *scale_rows;   /* [key_count][counts[SCALE]] */
} amx__pose_timeline;

typedef struct amx__pose_channel {
    const amx_track *track; /* NULL for REST */
    uint32_t mode;          /* AMX__POSE_* */
    uint32_t index;         /* LINEAR: timeline; GENERIC: cursor index */
} amx__pose_channel;

struct amx_pose_clip {
    amx_allocator allocator;
    size_t block_size;
    const amx_skeleton *skeleton;
    uint32_t bone_count;
    uint32_t timeline_count;
    uint32_t cursor_count;           /* timeline_count + generic channels */
    amx__pose_timeline *timelines;   /* [timeline_count] */
    amx__pose_channel *channels;     /* [3 * bone_count] */
    uint32_t other_count;            /* GENERIC channels */
    uint32_t *others;                /* [other_count] their channel indices */
    uint32_t rest_counts[3];         /* REST channels of each kind */
    uint32_t *rest_bones[3];         /* [rest_counts[c]] their bones */
    amx_vec3 *rest_pos;              /* [rest_counts[POS]] the skeleton's rest values */
    amx_quat *rest_rot;              /* [rest_counts[ROT]] */
    amx_vec3 *rest_scale;            /* [rest_counts[SCALE]] */
    void *rows_block;                /* second allocation: the rows, bones and others */
    size_t rows_size;
};

/* Model matrix of bone i of the pose into model[i], from model[parent]
 * (which must be current): the scalar reference of amx_pose_to_model for one
 * bone (skeleton.h's formulas), bit-identical to it when pivot is the bone's
 * rest pivot. For incremental updates (skeleton instances, IK sub-trees). */
void amx__pose_bone_model(const amx_skeleton *skeleton, const amx_pose *pose, uint32_t i, amx_vec3 pivot,
                          amx_mat34 *model);
/* Model matrices of bones[0..count) (ascending; each parent either earlier in
 * the list or current in model), with the bones' rest pivots: the kernels of
 * amx_pose_to_model four bones at a time, bit-identical to it. */
void amx__pose_to_model_bones(const amx_skeleton *skeleton, const amx_pose *pose, const uint32_t *bones,
                              uint32_t count, amx_mat34 *model);

/* ---- the portable scalar references of the SIMD paths (bit-identical, tests/test_pose.c) ---- */

/* amx_pose_sample with the scalar code only. */
void amx__pose_sample_scalar(const amx_pose_clip *clip, float time, amx_track_cursor *cursors, amx_pose *pose);
/* amx_pose_blend with the scalar code only. */
void amx__pose_blend_scalar(const amx_pose_layer *layers, uint32_t count, const amx_pose *rest, amx_pose *out);
/* amx_pose_to_model with the scalar code only. */
void amx__pose_to_model_scalar(const amx_skeleton *skeleton, const amx_pose *pose, amx_mat34 *model);

#endif /* AMX_POSE_INTERNAL_H */
