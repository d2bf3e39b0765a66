/* One character's frame on the pose path and the crowd hook (pose_character.h).
 *
 * A character is one block, 64-byte aligned and padded to 64 bytes: the
 * struct (the per-frame inputs first), the layers' cursors, the per-slot
 * template weights and template prefix (driven by a play list only), then
 * the model matrices. A workspace is one block: the struct, then the poses (one per
 * layer, the blended pose with its blend memory, and the rest pose of the
 * last skeleton it served), each sized for max_bones. The amx_pose structs
 * are embedded (not amx_pose_create blocks: never passed to amx_pose_free);
 * their bone_count is set to the evaluated character's. */
#include <math.h>
#include <string.h>

#include "animix/compress.h"
#include "pose/pose_internal.h"
#include "animix/pose_character.h"

#define CACHE_LINE 64u
#define MAX_LAYERS AMX_POSE_CHARACTER_MAX_LAYERS

_Static_assert(AMX_POSE_CHARACTER_MAX_LAYERS >= AMX_PLAYLIST_SLOT_COUNT, "one layer per play-list slot");

struct amx_pose_character {
    float times[MAX_LAYERS];
    float weights[MAX_LAYERS];
    const float *bone_weights[MAX_LAYERS];
    const amx_pose_clip *clips[MAX_LAYERS]; /* driven: NULL plays the rest pose */
    const amx_compressed_clip *compressed[MAX_LAYERS]; /* when set: sampled instead of clips[i] */
    amx_compressed_context *contexts[MAX_LAYERS];      /* the caller's, of compressed[i] (may be NULL) */
    amx_track_cursor *cursors[MAX_LAYERS];
    bool additive[MAX_LAYERS];
    amx_mat34 *model;
    const amx_skeleton *skeleton;
    uint32_t bone_count;
    uint32_t layer_count;
    /* driven by a play list (set non-NULL) */
    const amx_animation_set *set;
    const amx_pose_clip *const *table; /* [table_count], by animation index */
    uint32_t table_count;
    const char *prefix;                 /* copy in the block */
    float *template_weights[MAX_LAYERS]; /* [bone_count] each: the resolved template of the slot */
    int32_t templates[MAX_LAYERS];       /* which template template_weights holds, -1: none */
    bool inverts[MAX_LAYERS];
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

/* The block's layout: offsets of every carved array. */
typedef struct character_layout {
    size_t cursors[MAX_LAYERS], templates[MAX_LAYERS], prefix, model, size;
} character_layout;

static bool carve_character(uint32_t n, uint32_t layers, const uint32_t *cursor_counts, bool driven,
                            size_t prefix_bytes, character_layout *l)
{
    size_t off = sizeof(amx_pose_character), bytes, pad;
    for (uint32_t i = 0; i < layers; i++)
        if (!amx__size_mad(cursor_counts[i], sizeof(amx_track_cursor), 0, &bytes) ||
            !amx__size_carve(&off, bytes, _Alignof(amx_track_cursor), &l->cursors[i]))
            return false;
    for (uint32_t i = 0; driven && i < layers; i++)
        if (!amx__size_mad(n, sizeof(float), 0, &bytes) || !amx__size_carve(&off, bytes, 16, &l->templates[i]))
            return false;
    if (!amx__size_carve(&off, prefix_bytes, 1, &l->prefix) || !amx__size_mad(n, sizeof(amx_mat34), 0, &bytes) ||
        !amx__size_carve(&off, bytes, 16, &l->model) || !amx__size_carve(&off, 0, CACHE_LINE, &pad))
        return false;
    l->size = off;
    return true;
}

/* Fixed layers: a clip per layer, every one of the skeleton's bone count. */
static bool check_fixed(const amx_pose_character_desc *desc, uint32_t n, uint32_t *cursor_counts)
{
    if (!desc->clips || desc->layer_count == 0 || desc->layer_count > MAX_LAYERS)
        return false;
    for (uint32_t i = 0; i < desc->layer_count; i++) {
        if (!desc->clips[i] || amx_pose_clip_bone_count(desc->clips[i]) != n)
            return false;
        cursor_counts[i] = amx_pose_clip_cursor_count(desc->clips[i]);
    }
    return true;
}

/* Driven: the set's animation count of clips (NULL or of n bones); every
 * layer's cursors fit the largest clip. */
static bool check_driven(const amx_pose_character_playlist_desc *desc, uint32_t n, uint32_t *cursor_counts)
{
    if (desc->clip_count != amx_animation_set_animation_count(desc->set) || (desc->clip_count > 0 && !desc->clips))
        return false;
    uint32_t most = 0;
    for (uint32_t i = 0; i < desc->clip_count; i++) {
        const amx_pose_clip *clip = desc->clips[i];
        if (clip && amx_pose_clip_bone_count(clip) != n)
            return false;
        if (clip && amx_pose_clip_cursor_count(clip) > most)
            most = amx_pose_clip_cursor_count(clip);
    }
    for (uint32_t i = 0; i < AMX_PLAYLIST_SLOT_COUNT; i++)
        cursor_counts[i] = most;
    return true;
}

/* Allocates the block of layout l and fills what both kinds share; the
 * layers' clips, templates and prefix are the caller's. */
static amx_pose_character *new_character(const amx_allocator *alloc, const amx_skeleton *skeleton, uint32_t layers,
                                         const character_layout *l)
{
    unsigned char *block = (unsigned char *)amx__calloc(alloc, l->size, CACHE_LINE);
    if (!block)
        return NULL;
    amx_pose_character *c = (amx_pose_character *)(void *)block;
    c->allocator = *alloc;
    c->size = l->size;
    c->skeleton = skeleton;
    c->bone_count = amx_skeleton_bone_count(skeleton);
    c->layer_count = layers;
    for (uint32_t i = 0; i < layers; i++) {
        c->cursors[i] = (amx_track_cursor *)(void *)(block + l->cursors[i]);
        c->templates[i] = -1;
    }
    c->model = (amx_mat34 *)(void *)(block + l->model);
    for (uint32_t i = 0; i < c->bone_count; i++)
        c->model[i] = amx_mat34_identity(); /* until the first evaluation */
    return c;
}

amx_result amx_pose_character_create(const amx_pose_character_desc *desc, const amx_allocator *allocator,
                                     amx_pose_character **out)
{
    amx_allocator alloc;
    if (!desc || !out || !desc->skeleton || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t n = amx_skeleton_bone_count(desc->skeleton), cursor_counts[MAX_LAYERS];
    if (!check_fixed(desc, n, cursor_counts))
        return AMX_ERR_INVALID_ARGUMENT;
    character_layout l;
    if (!carve_character(n, desc->layer_count, cursor_counts, false, 0, &l))
        return AMX_ERR_OUT_OF_MEMORY;
    amx_pose_character *c = new_character(&alloc, desc->skeleton, desc->layer_count, &l);
    if (!c)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < desc->layer_count; i++)
        c->clips[i] = desc->clips[i];
    *out = c;
    return AMX_OK;
}

amx_result amx_pose_character_create_for_playlist(const amx_pose_character_playlist_desc *desc,
                                                  const amx_allocator *allocator, amx_pose_character **out)
{
    amx_allocator alloc;
    if (!desc || !out || !desc->skeleton || !desc->set || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t n = amx_skeleton_bone_count(desc->skeleton), cursor_counts[MAX_LAYERS];
    if (!check_driven(desc, n, cursor_counts))
        return AMX_ERR_INVALID_ARGUMENT;
    size_t prefix_bytes = (desc->template_prefix ? strlen(desc->template_prefix) : 0u) + 1u;
    if (prefix_bytes > AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME + 1u)
        return AMX_ERR_LIMIT;
    character_layout l;
    if (!carve_character(n, AMX_PLAYLIST_SLOT_COUNT, cursor_counts, true, prefix_bytes, &l))
        return AMX_ERR_OUT_OF_MEMORY;
    amx_pose_character *c = new_character(&alloc, desc->skeleton, AMX_PLAYLIST_SLOT_COUNT, &l);
    if (!c)
        return AMX_ERR_OUT_OF_MEMORY;
    unsigned char *block = (unsigned char *)(void *)c;
    for (uint32_t i = 0; i < AMX_PLAYLIST_SLOT_COUNT; i++)
        c->template_weights[i] = (float *)(void *)(block + l.templates[i]);
    char *prefix = (char *)(block + l.prefix);
    memcpy(prefix, desc->template_prefix ? desc->template_prefix : "", prefix_bytes);
    c->prefix = prefix;
    c->set = desc->set;
    c->table = desc->clips;
    c->table_count = desc->clip_count;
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

/* ---- driven by a play list ---- */

static amx_result check_state(const amx_pose_character *c, const amx_playlist_slot_state *st)
{
    if (st->animation < -1)
        return AMX_ERR_INDEX_RANGE;
    if (st->animation < 0)
        return AMX_OK;
    if ((uint32_t)st->animation >= c->table_count || st->weight_template < -1 ||
        (st->weight_template >= 0 && (uint32_t)st->weight_template >= amx_animation_set_template_count(c->set)))
        return AMX_ERR_INDEX_RANGE;
    return isfinite(st->time) && isfinite(st->weight) ? AMX_OK : AMX_ERR_NON_FINITE;
}

/* Resolves template tpl (>= 0) of the set into layer i's weights (untouched on failure). */
static amx_result resolve_template(amx_pose_character *c, uint32_t i, int32_t tpl, bool invert)
{
    return amx_weight_template_bone_weights(amx_animation_set_template(c->set, (uint32_t)tpl), invert, c->skeleton,
                                            c->prefix, c->template_weights[i], c->bone_count, NULL);
}

/* True when state st plays a template other than the one layer i holds. */
static bool template_changes(const amx_pose_character *c, uint32_t i, const amx_playlist_slot_state *st)
{
    return st->animation >= 0 && st->weight_template >= 0 &&
           (st->weight_template != c->templates[i] || st->invert_template != c->inverts[i]);
}

/* Resolves every changed template into its layer's array; on a failure, the
 * arrays already rewritten get their previous template back (it resolved
 * before, so it resolves again), so the character is unchanged. */
static amx_result resolve_templates(amx_pose_character *c, const amx_playlist_slot_state *states, uint32_t count)
{
    for (uint32_t i = 0; i < count; i++) {
        if (!template_changes(c, i, &states[i]))
            continue;
        amx_result r = resolve_template(c, i, states[i].weight_template, states[i].invert_template);
        if (r == AMX_OK)
            continue;
        for (uint32_t j = 0; j < i; j++)
            if (template_changes(c, j, &states[j]) && c->templates[j] >= 0)
                (void)resolve_template(c, j, c->templates[j], c->inverts[j]);
        return r;
    }
    for (uint32_t i = 0; i < count; i++) {
        if (template_changes(c, i, &states[i])) {
            c->templates[i] = states[i].weight_template;
            c->inverts[i] = states[i].invert_template;
        }
    }
    return AMX_OK;
}

amx_result amx_pose_character_apply_states(amx_pose_character *character, const amx_playlist_slot_state *states,
                                           size_t count)
{
    if (!character || !character->set || (!states && count > 0) || count > character->layer_count)
        return AMX_ERR_INVALID_ARGUMENT;
    for (size_t i = 0; i < count; i++) {
        amx_result r = check_state(character, &states[i]);
        if (r != AMX_OK)
            return r;
    }
    amx_result r = resolve_templates(character, states, (uint32_t)count);
    if (r != AMX_OK)
        return r;
    for (uint32_t i = 0; i < (uint32_t)count; i++) {
        const amx_playlist_slot_state *st = &states[i];
        bool playing = st->animation >= 0;
        const amx_pose_clip *clip = playing ? character->table[st->animation] : NULL;
        if (clip != character->clips[i]) /* a compressed clip set for the layer belonged to the old one */
            character->compressed[i] = NULL, character->contexts[i] = NULL;
        character->clips[i] = clip;
        character->times[i] = playing ? st->time : 0.0f;
        character->weights[i] = playing ? st->weight : 0.0f;
        character->additive[i] = st->additive;
        character->bone_weights[i] = playing && st->weight_template >= 0 ? character->template_weights[i] : NULL;
    }
    return AMX_OK;
}

/* ---- evaluation ---- */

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

/* The active normal layers sampled into the workspace (a NULL clip: the rest pose). */
static uint32_t sample_layers(amx_pose_character *c, amx_pose_workspace *w, amx_pose_layer *layers)
{
    uint32_t count = 0;
    for (uint32_t i = 0; i < c->layer_count; i++) {
        if (!(c->weights[i] > 0.0f) || c->additive[i])
            continue;
        const amx_pose *pose = &w->rest;
        if (c->compressed[i]) {
            amx_compressed_clip_sample(c->compressed[i], c->times[i], c->contexts[i], &w->layers[count]);
            pose = &w->layers[count];
        } else if (c->clips[i]) {
            amx_pose_sample(c->clips[i], c->times[i], c->cursors[i], &w->layers[count]);
            pose = &w->layers[count];
        }
        layers[count].pose = pose;
        layers[count].weight = c->weights[i];
        layers[count].bone_weights = c->bone_weights[i];
        count++;
    }
    return count;
}

amx_result amx_pose_character_set_layer_compressed(amx_pose_character *character, uint32_t layer,
                                                  const amx_compressed_clip *clip, amx_compressed_context *context)
{
    if (!character || layer >= character->layer_count ||
        (clip && amx_compressed_clip_bone_count(clip) != character->bone_count))
        return AMX_ERR_INVALID_ARGUMENT;
    character->compressed[layer] = clip;
    character->contexts[layer] = clip ? context : NULL;
    return AMX_OK;
}

/* Every active additive layer with a clip, in layer order, on top of w->out. */
static void add_layers(amx_pose_character *c, amx_pose_workspace *w)
{
    for (uint32_t i = 0; i < c->layer_count; i++) {
        if (!(c->weights[i] > 0.0f) || !c->additive[i] || !c->clips[i])
            continue;
        amx_pose_sample_additive(c->clips[i], c->times[i], c->cursors[i], &w->layers[0]);
        amx_pose_add(&w->out, &w->layers[0], c->weights[i], c->bone_weights[i]);
    }
}

void amx_pose_character_evaluate(amx_pose_character *character, amx_pose_workspace *workspace)
{
    if (!character || !workspace || character->bone_count > workspace->max_bones)
        return;
    prepare(workspace, character->skeleton, character->bone_count);
    amx_pose_layer layers[MAX_LAYERS];
    uint32_t count = sample_layers(character, workspace, layers);
    amx_pose_blend(layers, count, &workspace->rest, &workspace->out);
    add_layers(character, workspace);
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
