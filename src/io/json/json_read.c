/* JSON reader (docs/format-json.md): cJSON parses the text; animations,
 * templates, skeletons and the asset are then built through the public create
 * functions. Objects created before a failure are freed before returning. */
#include <stdalign.h>
#include <stdlib.h>
#include <string.h>

#include "io/json/json_guard.h"
#include "io/json/json_internal.h"

#define TRY(expr)                                                                                            \
    do {                                                                                                     \
        amx_result try_result_ = (expr);                                                                     \
        if (try_result_ != AMX_OK)                                                                           \
            return try_result_;                                                                              \
    } while (0)

/* A zeroed array of count elements from the reader's allocator (count 0: NULL). */
static amx_result alloc_array(amx__json_reader *jr, size_t count, size_t elem, void **out)
{
    size_t bytes;
    *out = NULL;
    if (count == 0)
        return AMX_OK;
    if (!amx__size_mad(count, elem, 0, &bytes) || !(*out = amx__calloc(&jr->alloc, bytes, alignof(max_align_t))))
        return amx__json_fail(jr, AMX_ERR_OUT_OF_MEMORY, "out of memory for %zu entries", count);
    return AMX_OK;
}

static void free_array(amx__json_reader *jr, void *p, size_t count, size_t elem)
{
    amx__free(&jr->alloc, p, count * elem);
}

/* ---- animations ---- */

/* The tracks of an animation object, created into names[] / tracks[] (count so far in *made). */
static amx_result read_tracks(amx__json_reader *jr, const cJSON *tracks, const char **names, amx_track **made_tracks,
                              uint32_t *made)
{
    for (const cJSON *t = tracks ? tracks->child : NULL; t; t = t->next) {
        size_t saved = amx__json_path_push(jr, ".tracks['%s']", t->string);
        amx_result r = amx__json_read_track(jr, t, &made_tracks[*made]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
        names[(*made)++] = t->string;
    }
    return AMX_OK;
}

static amx_result create_animation(amx__json_reader *jr, const cJSON *obj, const cJSON *tracks, uint32_t count,
                                   amx_animation **out)
{
    amx_animation_desc d;
    const char **names = NULL;
    amx_track **made = NULL;
    memset(&d, 0, sizeof d);
    TRY(amx__json_field_string(jr, obj, "name", true, &d.name));
    d.has_min_end_time = amx__json_field(obj, "min_end_time") != NULL;
    TRY(amx__json_field_float(jr, obj, "min_end_time", false, &d.min_end_time));
    TRY(alloc_array(jr, count, sizeof *names, (void **)&names));
    amx_result r = alloc_array(jr, count, sizeof *made, (void **)&made);
    if (r == AMX_OK)
        r = read_tracks(jr, tracks, names, made, &d.track_count);
    if (r == AMX_OK) {
        amx_error inner = {AMX_OK, ""};
        d.track_names = names;
        d.tracks = made;
        r = amx__json_rethrow(jr, amx_animation_create(&d, &jr->alloc, out, &inner), &inner);
    }
    for (uint32_t i = 0; r != AMX_OK && i < d.track_count; i++)
        amx_track_free(made[i]);
    free_array(jr, made, count, sizeof *made);
    free_array(jr, (void *)names, count, sizeof *names);
    return r;
}

static amx_result read_animation(amx__json_reader *jr, const cJSON *obj, amx_animation **out)
{
    static const char *const fields[] = {"name", "min_end_time", "tracks"};
    const cJSON *tracks;
    uint32_t count;
    TRY(amx__json_check_object(jr, obj, fields, 3));
    TRY(amx__json_field_list(jr, obj, "tracks", false, true, &tracks, &count));
    if (count > AMX_ANIMATION_MAX_TRACKS)
        return amx__json_fail(jr, AMX_ERR_LIMIT, "%u tracks (limit %u)", count, AMX_ANIMATION_MAX_TRACKS);
    return create_animation(jr, obj, tracks, count, out);
}

/* ---- weight templates ---- */

static amx_result read_weights(amx__json_reader *jr, const cJSON *weights, amx_weight_template_desc *d,
                               const char **names, float *values)
{
    for (const cJSON *w = weights ? weights->child : NULL; w; w = w->next, d->count++) {
        size_t saved = amx__json_path_push(jr, ".weights['%s']", w->string);
        amx_result r = amx__json_float(jr, w, &values[d->count]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
        names[d->count] = w->string;
    }
    return AMX_OK;
}

static amx_result read_template(amx__json_reader *jr, const cJSON *obj, amx_weight_template **out)
{
    static const char *const fields[] = {"name", "weights"};
    amx_weight_template_desc d;
    const cJSON *weights;
    uint32_t count;
    memset(&d, 0, sizeof d);
    TRY(amx__json_check_object(jr, obj, fields, 2));
    TRY(amx__json_field_string(jr, obj, "name", true, &d.name));
    TRY(amx__json_field_list(jr, obj, "weights", false, true, &weights, &count));
    const char **names = NULL;
    float *values = NULL;
    TRY(alloc_array(jr, count, sizeof *names, (void **)&names));
    amx_result r = alloc_array(jr, count, sizeof *values, (void **)&values);
    if (r == AMX_OK)
        r = read_weights(jr, weights, &d, names, values);
    if (r == AMX_OK) {
        amx_error inner = {AMX_OK, ""};
        d.channel_names = names;
        d.weights = values;
        r = amx__json_rethrow(jr, amx_weight_template_create(&d, &jr->alloc, out, &inner), &inner);
    }
    free_array(jr, values, count, sizeof *values);
    free_array(jr, (void *)names, count, sizeof *names);
    return r;
}

/* ---- skeletons ---- */

/* Bones and inverse binds being read, with the name index. */
typedef struct bone_list {
    amx_bone_desc *bones;
    amx_mat34 *inverse_binds;
    amx__name_ref *sorted; /* by name, to find parents in O(log n) */
    void *block;
    size_t size;
} bone_list;

static amx_result bone_list_alloc(amx__json_reader *jr, bone_list *l, uint32_t count)
{
    size_t at = 0, bones, binds, sorted, bytes;
    memset(l, 0, sizeof *l);
    if (!amx__size_mad(count, sizeof(amx_bone_desc), 0, &bytes) ||
        !amx__size_carve(&at, bytes, alignof(amx_bone_desc), &bones) ||
        !amx__size_mad(count, sizeof(amx_mat34), 0, &bytes) ||
        !amx__size_carve(&at, bytes, alignof(amx_mat34), &binds) ||
        !amx__size_mad(count, sizeof(amx__name_ref), 0, &bytes) ||
        !amx__size_carve(&at, bytes, alignof(amx__name_ref), &sorted))
        return amx__json_fail(jr, AMX_ERR_LIMIT, "too many bones");
    if (at == 0)
        return AMX_OK; /* no bones: the skeleton create reports it */
    unsigned char *block = (unsigned char *)amx__calloc(&jr->alloc, at, alignof(max_align_t));
    if (!block)
        return amx__json_fail(jr, AMX_ERR_OUT_OF_MEMORY, "out of memory for %u bones", count);
    l->block = block;
    l->size = at;
    l->bones = (amx_bone_desc *)(void *)(block + bones);
    l->inverse_binds = (amx_mat34 *)(void *)(block + binds);
    l->sorted = (amx__name_ref *)(void *)(block + sorted);
    return AMX_OK;
}

/* Index of the bone named name, or -1. */
static int32_t find_bone(const bone_list *l, uint32_t count, const char *name)
{
    uint32_t index = 0;
    return amx__name_refs_find(l->sorted, count, name, &index) ? (int32_t)index : -1;
}

static amx_result read_vec3(amx__json_reader *jr, const cJSON *obj, const char *name, amx_vec3 *v)
{
    float f[3] = {v->x, v->y, v->z};
    TRY(amx__json_field_floats(jr, obj, name, false, f, 3));
    *v = amx_vec3_make(f[0], f[1], f[2]);
    return AMX_OK;
}

/* A bone's fields; absent ones keep the defaults set by the caller. */
static amx_result read_bone(amx__json_reader *jr, const cJSON *obj, amx_bone_desc *b, amx_mat34 *inverse_bind)
{
    static const char *const fields[] = {"name", "parent", "pos", "rot", "scale", "pivot", "inverse_bind",
                                         "no_inherit_scale", "lod_distance"};
    float rot[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    TRY(amx__json_check_object(jr, obj, fields, 9));
    TRY(amx__json_field_string(jr, obj, "name", true, &b->name));
    TRY(read_vec3(jr, obj, "pos", &b->pos));
    TRY(amx__json_field_floats(jr, obj, "rot", false, rot, 4));
    b->rot = amx_quat_make(rot[0], rot[1], rot[2], rot[3]);
    TRY(read_vec3(jr, obj, "scale", &b->scale));
    TRY(read_vec3(jr, obj, "pivot", &b->pivot));
    if (amx__json_field(obj, "inverse_bind")) {
        TRY(amx__json_field_floats(jr, obj, "inverse_bind", true, inverse_bind->m, 12));
        b->inverse_bind = inverse_bind;
    }
    TRY(amx__json_field_bool(jr, obj, "no_inherit_scale", &b->no_inherit_scale));
    return amx__json_field_float(jr, obj, "lod_distance", false, &b->lod_distance);
}

static amx_result read_bones(amx__json_reader *jr, const cJSON *bones, bone_list *l, uint32_t count)
{
    uint32_t i = 0;
    for (const cJSON *b = bones->child; b; b = b->next, i++) {
        size_t saved = amx__json_path_push(jr, ".bones[%u]", i);
        l->bones[i].parent = -1;
        l->bones[i].scale = amx_vec3_make(1.0f, 1.0f, 1.0f);
        amx_result r = read_bone(jr, b, &l->bones[i], &l->inverse_binds[i]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
        l->sorted[i].name = l->bones[i].name;
        l->sorted[i].index = i;
    }
    amx__name_refs_sort(l->sorted, count);
    i = 0;
    for (const cJSON *b = bones->child; b; b = b->next, i++) {
        const char *parent = NULL;
        size_t saved = amx__json_path_push(jr, ".bones[%u]", i);
        amx_result r = amx__json_field_string(jr, b, "parent", false, &parent);
        if (r == AMX_OK && parent && (l->bones[i].parent = find_bone(l, count, parent)) < 0)
            r = amx__json_fail(jr, AMX_ERR_INVALID_DATA, "unknown parent '%s'", parent);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

static amx_result read_skeleton(amx__json_reader *jr, const cJSON *obj, const char **name, amx_skeleton **out)
{
    static const char *const fields[] = {"name", "bones"};
    const cJSON *bones;
    uint32_t count;
    bone_list l;
    TRY(amx__json_check_object(jr, obj, fields, 2));
    TRY(amx__json_field_string(jr, obj, "name", true, name));
    TRY(amx__json_field_list(jr, obj, "bones", true, false, &bones, &count));
    if (count > AMX_SKELETON_MAX_BONES)
        return amx__json_fail(jr, AMX_ERR_LIMIT, "%u bones (limit %u)", count, AMX_SKELETON_MAX_BONES);
    if (count == 0) /* the file's fault, not the caller's (amx_skeleton_create says INVALID_ARGUMENT) */
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "skeleton '%s' has no bones", *name);
    TRY(bone_list_alloc(jr, &l, count));
    amx_result r = read_bones(jr, bones, &l, count);
    if (r == AMX_OK) {
        amx_error inner = {AMX_OK, ""};
        r = amx__json_rethrow(jr, amx_skeleton_create(l.bones, count, &jr->alloc, out, &inner), &inner);
    }
    amx__free(&jr->alloc, l.block, l.size);
    return r;
}

/* ---- the document ---- */

/* Everything created so far; freed by built_free unless the asset took it. */
typedef struct built {
    const cJSON *animations, *templates, *skeletons;
    uint32_t animation_count, template_count, skeleton_count;
    amx_animation **anims;
    amx_weight_template **tpls;
    amx_skeleton **skels;
    const char **skel_names;
    uint32_t anims_made, tpls_made, skels_made;
    amx_animation_set *set;
} built;

static void built_free(amx__json_reader *jr, built *b, bool owned_by_asset)
{
    if (!owned_by_asset) {
        for (uint32_t i = 0; !b->set && i < b->anims_made; i++)
            amx_animation_free(b->anims[i]);
        for (uint32_t i = 0; !b->set && i < b->tpls_made; i++)
            amx_weight_template_free(b->tpls[i]);
        amx_animation_set_free(b->set);
        for (uint32_t i = 0; i < b->skels_made; i++)
            amx_skeleton_free(b->skels[i]);
    }
    free_array(jr, b->anims, b->animation_count, sizeof *b->anims);
    free_array(jr, b->tpls, b->template_count, sizeof *b->tpls);
    free_array(jr, b->skels, b->skeleton_count, sizeof *b->skels);
    free_array(jr, (void *)b->skel_names, b->skeleton_count, sizeof *b->skel_names);
}

static amx_result check_header(amx__json_reader *jr, const cJSON *root)
{
    static const char *const fields[] = {"format", "version", "animations", "templates", "skeletons"};
    const cJSON *format = amx__json_field(root, "format");
    int32_t version;
    if (!cJSON_IsObject(root) || !cJSON_IsString(format) || strcmp(format->valuestring, "animix") != 0)
        return amx__json_fail(jr, AMX_ERR_BAD_MAGIC, "not an animix document (no \"format\": \"animix\")");
    TRY(amx__json_check_object(jr, root, fields, 5));
    const cJSON *v = amx__json_field(root, "version");
    if (!v)
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "missing field 'version'");
    size_t saved = amx__json_path_push(jr, "version");
    amx_result r = amx__json_int(jr, v, -2147483648.0, 2147483647.0, &version);
    if (r == AMX_OK && version != AMX_JSON_FORMAT_VERSION)
        r = amx__json_fail(jr, AMX_ERR_BAD_VERSION, "version %d (this library reads version %d)", (int)version,
                           AMX_JSON_FORMAT_VERSION);
    amx__json_path_pop(jr, saved);
    return r;
}

static amx_result read_lists(amx__json_reader *jr, const cJSON *root, built *b)
{
    TRY(amx__json_field_list(jr, root, "animations", false, false, &b->animations, &b->animation_count));
    TRY(amx__json_field_list(jr, root, "templates", false, false, &b->templates, &b->template_count));
    TRY(amx__json_field_list(jr, root, "skeletons", false, false, &b->skeletons, &b->skeleton_count));
    TRY(alloc_array(jr, b->animation_count, sizeof *b->anims, (void **)&b->anims));
    TRY(alloc_array(jr, b->template_count, sizeof *b->tpls, (void **)&b->tpls));
    TRY(alloc_array(jr, b->skeleton_count, sizeof *b->skels, (void **)&b->skels));
    return alloc_array(jr, b->skeleton_count, sizeof *b->skel_names, (void **)&b->skel_names);
}

/* Each item of "animations" and "templates", under the path "animations[i]"... */
static amx_result read_animations_and_templates(amx__json_reader *jr, built *b)
{
    const cJSON *item = b->animations ? b->animations->child : NULL;
    for (; item; item = item->next, b->anims_made++) {
        size_t saved = amx__json_path_push(jr, "animations[%u]", b->anims_made);
        amx_result r = read_animation(jr, item, &b->anims[b->anims_made]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    for (item = b->templates ? b->templates->child : NULL; item; item = item->next, b->tpls_made++) {
        size_t saved = amx__json_path_push(jr, "templates[%u]", b->tpls_made);
        amx_result r = read_template(jr, item, &b->tpls[b->tpls_made]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

static amx_result read_skeletons(amx__json_reader *jr, built *b)
{
    for (const cJSON *item = b->skeletons ? b->skeletons->child : NULL; item; item = item->next, b->skels_made++) {
        size_t saved = amx__json_path_push(jr, "skeletons[%u]", b->skels_made);
        amx_result r = read_skeleton(jr, item, &b->skel_names[b->skels_made], &b->skels[b->skels_made]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

static amx_result build_asset(amx__json_reader *jr, const cJSON *root, built *b, amx_asset **out)
{
    amx_error inner = {AMX_OK, ""};
    TRY(check_header(jr, root));
    TRY(read_lists(jr, root, b));
    TRY(read_animations_and_templates(jr, b));
    amx_animation_set_desc sd = {b->anims, b->animation_count, b->tpls, b->template_count};
    TRY(amx__json_rethrow(jr, amx_animation_set_create(&sd, &jr->alloc, &b->set, &inner), &inner));
    TRY(read_skeletons(jr, b));
    amx_asset_desc ad = {b->set, b->skels, b->skel_names, b->skeleton_count};
    return amx__json_rethrow(jr, amx_asset_create(&ad, &jr->alloc, out, &inner), &inner);
}

amx_result amx_asset_load_json(const char *text, size_t size, const amx_allocator *allocator, amx_asset **out,
                               amx_error *err)
{
    amx__json_reader jr;
    memset(&jr, 0, sizeof jr);
    jr.err = err;
    if (!text || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "json: NULL text or out");
    if (!amx__allocator_resolve(allocator, &jr.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "json: allocator needs both alloc and free");
    static const amx__json_guard_limits limits = {AMX__JSON_DEFAULT_DEPTH, 0, 16, "json:", true, true};
    amx__json_guard_report report;
    amx_result r = amx__json_guard(text, size, NULL, &limits, &report, err);
    if (r != AMX_OK)
        return r;
    cJSON *root = cJSON_ParseWithLength(text, size);
    if (!root)
        return amx__json_parser_failed(&limits, &report, err);
    built b;
    memset(&b, 0, sizeof b);
    amx_asset *asset = NULL;
    r = build_asset(&jr, root, &b, &asset);
    built_free(&jr, &b, r == AMX_OK);
    cJSON_Delete(root);
    if (r == AMX_OK)
        *out = asset;
    return r;
}
