/* Internal parts of retargeting: the per-bone plan (pairs, rest frames, value
 * maps) and the conversion of one track by a value map. Not installed. */
#ifndef AMX_RETARGET_INTERNAL_H
#define AMX_RETARGET_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/retarget.h"
#include "internal.h"

/* rotquat values map as q -> left q right. */
typedef struct amx__quat_map {
    amx_quat left, right;
} amx__quat_map;

/* pos values map as v -> offset + scale * rotate(rot, v); tangents as
 * d -> scale * rotate(rot, d). */
typedef struct amx__vec3_map {
    amx_quat rot;
    float scale;
    amx_vec3 offset;
} amx__vec3_map;

/* What happens to one source bone's tracks (retarget.h). */
typedef struct amx__retarget_bone {
    int32_t target;  /* paired target bone, -1: tracks dropped */
    amx__quat_map rotation;
    amx__vec3_map translation;
} amx__retarget_bone;

typedef struct amx__retarget_plan {
    amx_allocator allocator;
    void *block;               /* one allocation holding the arrays below */
    size_t block_size;
    amx__retarget_bone *bones; /* [source bone count] */
    int32_t *reverse;          /* [target bone count] paired source bone or -1 */
    amx_quat *source_model;    /* [source bone count] rest rotations S in the rig's frame */
    amx_quat *target_model;    /* [target bone count] rest rotations T in the rig's frame */
    bool *source_inside;       /* [source bone count] paired or below a paired bone */
    bool *target_inside;       /* [target bone count] */
} amx__retarget_plan;

/* Pairs the bones, checks the topology and computes every bone's maps
 * (desc already checked for NULLs; allocator resolved). On failure nothing
 * stays allocated. */
amx_result amx__retarget_plan_build(const amx_retarget_desc *desc, const amx_allocator *allocator,
                                    amx__retarget_plan *plan, amx_error *err);
void amx__retarget_plan_free(amx__retarget_plan *plan);

/* New tracks: the source's keys, tangents or default value mapped (or
 * copied as they are). *out owned by the caller on success. */
amx_result amx__retarget_track_quat(const amx_track *src, const amx__quat_map *map, const amx_allocator *allocator,
                                    amx_track **out, amx_error *err);
amx_result amx__retarget_track_vec3(const amx_track *src, const amx__vec3_map *map, const amx_allocator *allocator,
                                    amx_track **out, amx_error *err);
amx_result amx__retarget_track_copy(const amx_track *src, const amx_allocator *allocator, amx_track **out,
                                    amx_error *err);

#endif /* AMX_RETARGET_INTERNAL_H */
