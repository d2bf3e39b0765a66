/* One character's frame on the pose path and the crowd hook (pose_character.h).
 *
 * A character is one block, 64-byte aligned and padded to 64 bytes: the
 * struct (the per-frame inputs first), the layers' cursors, then the model
 * matrices. A workspace is one block: the struct, then the poses (one per
 * layer, the blended pose with its blend memory, and the rest pose of the
 * last skeleton it served), each sized for max_bones. The amx_pose structs
 * are embedded (not amx_pose_create blocks: never passed to amx_pose_free);
 * their bone_count is set to the evaluated character's. */
#include <math.h>
#include <string.h>

#include "pose/pose_internal.h"
#include "animix/pose_character.h"

#define CACHE_LINE 64u
#define MAX_LAYERS AMX_POSE_CHARACTER_MAX_LAYERS

struct amx_pose_character {
    float times[MAX_LAYERS];
    float weights[MAX_LAYERS];
    const float *bone_weights[MAX_LAYERS];
    const amx_pose_clip *clips[MAX_LAYERS];
    amx_track_cursor *cursors[MAX_LAYERS];
    amx_mat34 *model;
    const amx_skeleton *skeleton;
    uint32_t bone_count;
    uint32_t layer_count;
    amx_allocator allocator;
    size_t size;
};

struct amx_pose_workspace {
    amx_pose layers[MAX_LAYERS];
    amx_pose out, rest;
    const amx_skeleton *rest_of; /* the skeleton whose rest pose `rest` holds (NULL: none yet) */
    uint32_t max_bones;
    amx_allocator allocator;
    size_t size;
};

/* ---- workspaces ---- */

/* Offsets of one pose's arrays for n bones (work only when with_work). */
typedef struct pose_offsets {
    size_t translations, rotations, scales, work;
} pose_offsets;

static bool carve_pose(size_t *off, uint32_t n, bool with_work, pose_offsets *p)
{
    size_t bytes;
    p->work = 0;
    return amx__size_mad(n, sizeof(amx_vec3), 0, &bytes) &&
           amx__size_carve(off, bytes, _Alignof(amx_vec3), &p->translations) &&
           amx__size_mad(n, sizeof(amx_quat), 0, &bytes) && amx__size_carve(off, bytes, 16, &p->rotations) &&
           amx__size_mad(n, sizeof(amx_vec3), 0, &bytes) &&
           amx__size_carve(off, bytes, _Alignof(amx_vec3), &p->scales) &&
           (!with_work || (amx__size_mad(((size_t)n + 3u) / 4u * 4u, 5u * sizeof(float), 0, &bytes) &&
                           amx__size_carve(off, bytes, 16, &p->work)));
}

static void point_pose(unsigned char *block, const pose_offsets *o, uint32_t n, amx_pose *p)
{
    p->bone_count = n;
    p->translations = (amx_vec3 *)(void *)(block + o->translations);
    p->rotations = (amx_quat *)(void *)(block + o->rotations);
    p->scales = (amx_vec3 *)(void *)(block + o->scales);
    p->work = o->work ? (float *)(void *)(block + o->work) : NULL;
}

amx_result amx_pose_workspace_create(uint32_t max_bones, const amx_allocator *allocator, amx_pose_workspace **out)
{
    amx_allocator alloc;
    if (max_bones == 0 || !out || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    pose_offsets layers[MAX_LAYERS], blended, rest;
    size_t off = sizeof(amx_pose_workspace), pad;
    for (uint32_t i = 0; i < MAX_LAYERS; i++)
        if (!carve_pose(&off, max_bones, false, &layers[i]))
            return AMX_ERR_OUT_OF_MEMORY;
    if (!carve_pose(&off, max_bones, true, &blended) || !carve_pose(&off, max_bones, false, &rest) ||
        !amx__size_carve(&off, 0, CACHE_LINE, &pad))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__calloc(&alloc, off, CACHE_LINE);
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    amx_pose_workspace *w = (amx_pose_workspace *)(void *)block;
    w->allocator = alloc;
    w->size = off;
    w->max_bones = max_bones;
    w->rest_of = NULL;
    for (uint32_t i = 0; i < MAX_LAYERS; i++)
        point_pose(block, &layers[i], max_bones, &w->layers[i]);
    point_pose(block, &blended, max_bones, &w->out);
    point_pose(block, &rest, max_bones, &w->rest);
    *out = w;
    return AMX_OK;
}

void amx_pose_workspace_free(amx_pose_workspace *workspace)
{
    if (!workspace)
        return;
    amx_allocator alloc = workspace->allocator;
    amx__free(&alloc, workspace, workspace->size);
}

const amx_pose *amx_pose_workspace_pose(const amx_pose_workspace *workspace)
{
    return workspace ? &workspace->out : NULL;
}

/* ---- characters ---- */

amx_result amx_pose_character_create(const amx_pose_character_desc *desc, const amx_allocator *allocator,
                                     amx_pose_character **out)
{
    amx_allocator alloc;
    if (!desc || !out || !desc->skeleton || !desc->clips || desc->layer_count == 0 ||
        desc->layer_count > MAX_LAYERS || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t n = amx_skeleton_bone_count(desc->skeleton);
    for (uint32_t i = 0; i < desc->layer_count; i++)
        if (!desc->clips[i] || amx_pose_clip_bone_count(desc->clips[i]) != n)
            return AMX_ERR_INVALID_ARGUMENT;
    size_t off = sizeof(amx_pose_character), bytes, cursors[MAX_LAYERS], model, pad;
    for (uint32_t i = 0; i < desc->layer_count; i++)
        if (!amx__size_mad(amx_pose_clip_cursor_count(desc->clips[i]), sizeof(amx_track_cursor), 0, &bytes) ||
            !amx__size_carve(&off, bytes, _Alignof(amx_track_cursor), &cursors[i]))
            return AMX_ERR_OUT_OF_MEMORY;
    if (!amx__size_mad(n, sizeof(amx_mat34), 0, &bytes) || !amx__size_carve(&off, bytes, 16, &model) ||
        !amx__size_carve(&off, 0, CACHE_LINE, &pad))
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)amx__calloc(&alloc, off, CACHE_LINE);
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    amx_pose_character *c = (amx_pose_character *)(void *)block;
    c->allocator = alloc;
    c->size = off;
    c->skeleton = desc->skeleton;
    c->bone_count = n;
    c->layer_count = desc->layer_count;
    for (uint32_t i = 0; i < desc->layer_count; i++) {
        c->clips[i] = desc->clips[i];
        c->cursors[i] = (amx_track_cursor *)(void *)(block + cursors[i]);
    }
    c->model = (amx_mat34 *)(void *)(block + model);
    for (uint32_t i = 0; i < n; i++)
        c->model[i] = amx_mat34_identity(); /* until the first evaluation */
    *out = c;
    return AMX_OK;
}

void amx_pose_character_free(amx_pose_character *character)
{
    if (!character)
        return;
    amx_allocator alloc = character->allocator;
    amx__free(&alloc, character, character->size);
}

amx_result amx_pose_character_set_layer(amx_pose_character *character, uint32_t layer, float time, float weight,
                                        const float *bone_weights)
{
    if (!character || layer >= character->layer_count)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(time) || !isfinite(weight))
        return AMX_ERR_NON_FINITE;
    character->times[layer] = time;
    character->weights[layer] = weight;
    character->bone_weights[layer] = bone_weights;
    return AMX_OK;
}

/* Sizes the workspace's poses for n bones and holds the skeleton's rest pose. */
static void prepare(amx_pose_workspace *w, const amx_skeleton *skeleton, uint32_t n)
{
    for (uint32_t i = 0; i < MAX_LAYERS; i++)
        w->layers[i].bone_count = n;
    w->out.bone_count = n;
    if (w->rest_of != skeleton || w->rest.bone_count != n) {
        w->rest.bone_count = n;
        amx_pose_set_rest(&w->rest, skeleton);
        w->rest_of = skeleton;
    }
}

void amx_pose_character_evaluate(amx_pose_character *character, amx_pose_workspace *workspace)
{
    if (!character || !workspace || character->bone_count > workspace->max_bones)
        return;
    prepare(workspace, character->skeleton, character->bone_count);
    amx_pose_layer layers[MAX_LAYERS];
    uint32_t count = 0;
    for (uint32_t i = 0; i < character->layer_count; i++) {
        if (!(character->weights[i] > 0.0f))
            continue;
        amx_pose *pose = &workspace->layers[count];
        amx_pose_sample(character->clips[i], character->times[i], character->cursors[i], pose);
        layers[count].pose = pose;
        layers[count].weight = character->weights[i];
        layers[count].bone_weights = character->bone_weights[i];
        count++;
    }
    amx_pose_blend(layers, count, &workspace->rest, &workspace->out);
    amx_pose_to_model(character->skeleton, &workspace->out, character->model);
}

void amx_pose_character_evaluate_range(amx_pose_character *const *characters, uint32_t begin, uint32_t end,
                                       amx_pose_workspace *workspace)
{
    if (!characters)
        return;
    for (uint32_t i = begin; i < end; i++)
        amx_pose_character_evaluate(characters[i], workspace);
}

void amx_pose_range_split(uint32_t count, uint32_t parts, uint32_t part, uint32_t *begin, uint32_t *end)
{
    uint32_t b = 0, e = 0;
    if (parts > 0 && part < parts) {
        /* part p starts at floor(p * count / parts), in 64 bits */
        b = (uint32_t)((uint64_t)count * part / parts);
        e = (uint32_t)((uint64_t)count * (part + 1u) / parts);
    }
    if (begin)
        *begin = b;
    if (end)
        *end = e;
}

const amx_mat34 *amx_pose_character_model(const amx_pose_character *character)
{
    return character ? character->model : NULL;
}

size_t amx_pose_character_size(const amx_pose_character *character) { return character ? character->size : 0u; }
