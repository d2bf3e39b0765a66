/* Animations: every channel becomes one track per animated value, named after
 * its node ("<node>.pos", ".rotquat", ".scale", ".morph<i>").
 *
 * Sampler output layout, with k = 3 for CUBICSPLINE (in-tangent, value,
 * out-tangent) and 1 otherwise, and T morph targets (1 for TRS paths):
 *     element (k * key + part) * T + target
 * so the sampler agrees with its input when output.count = input.count * k * T.
 * STEP -> CONSTANT, LINEAR -> LINEAR, CUBICSPLINE -> BEZIER with the glTF
 * tangents (track.h's handles P1 = v_a + out_a D/3, P2 = v_b - in_b D/3 give
 * exactly the glTF Hermite curve). Tracks hold their end values outside the
 * keys and do not loop. Channels without a target node, and
 * KHR_animation_pointer channels, are skipped. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"

typedef enum gltf_path {
    GLTF_PATH_TRANSLATION,
    GLTF_PATH_ROTATION,
    GLTF_PATH_SCALE,
    GLTF_PATH_WEIGHTS,
    GLTF_PATH_COUNT
} gltf_path;

typedef enum gltf_interp {
    GLTF_INTERP_STEP,
    GLTF_INTERP_LINEAR,
    GLTF_INTERP_CUBICSPLINE,
    GLTF_INTERP_COUNT
} gltf_interp;

static const char *const path_names[GLTF_PATH_COUNT] = {"translation", "rotation", "scale", "weights"};
static const char *const interp_names[GLTF_INTERP_COUNT] = {"STEP", "LINEAR", "CUBICSPLINE"};

/* The tracks of the animation being built (names owned until handed over). */
typedef struct track_list {
    amx_track **tracks;
    char **names;
    size_t *name_sizes;
    uint32_t count, capacity;
} track_list;

/* One channel, resolved. */
typedef struct gltf_channel {
    uint32_t node;
    gltf_path path;
    gltf_interp interp;
    uint32_t input, output; /* accessor indices */
    uint32_t targets;       /* morph targets (1 for TRS paths) */
} gltf_channel;

/* What is being built, for messages. */
typedef struct anim_scope {
    amx_gltf_doc *d;
    uint32_t anim, channel;
    char what[AMX_GLTF_WHAT_SIZE];
    uint32_t *targeted; /* [node_count * GLTF_PATH_COUNT]: anim + 1 once animated */
} anim_scope;

/* ---- the track list ---- */

static amx_result list_grow(amx_gltf_doc *d, track_list *l)
{
    uint32_t cap = l->capacity ? l->capacity * 2 : 16;
    if (cap > AMX_ANIMATION_MAX_TRACKS + 16u)
        return amx__fail(d->err, AMX_ERR_LIMIT, "animation: more than %u tracks", AMX_ANIMATION_MAX_TRACKS);
    amx_track **tracks = (amx_track **)amx__gltf_alloc_array(d, cap, sizeof *tracks);
    char **names = (char **)amx__gltf_alloc_array(d, cap, sizeof *names);
    size_t *sizes = (size_t *)amx__gltf_alloc_array(d, cap, sizeof *sizes);
    if (!tracks || !names || !sizes) {
        amx__gltf_free_array(d, tracks, cap, sizeof *tracks);
        amx__gltf_free_array(d, names, cap, sizeof *names);
        amx__gltf_free_array(d, sizes, cap, sizeof *sizes);
        return amx__gltf_oom(d, "animation tracks");
    }
    if (l->count) {
        memcpy(tracks, l->tracks, l->count * sizeof *tracks);
        memcpy(names, l->names, l->count * sizeof *names);
        memcpy(sizes, l->name_sizes, l->count * sizeof *sizes);
    }
    amx__gltf_free_array(d, l->tracks, l->capacity, sizeof *tracks);
    amx__gltf_free_array(d, l->names, l->capacity, sizeof *names);
    amx__gltf_free_array(d, l->name_sizes, l->capacity, sizeof *sizes);
    l->tracks = tracks;
    l->names = names;
    l->name_sizes = sizes;
    l->capacity = cap;
    return AMX_OK;
}

/* Frees the names and arrays; the tracks too unless they were handed over. */
static void list_free(amx_gltf_doc *d, track_list *l, bool free_tracks)
{
    for (uint32_t i = 0; i < l->count; i++) {
        if (free_tracks)
            amx_track_free(l->tracks[i]);
        amx__free(&d->alloc, l->names[i], l->name_sizes[i]);
    }
    amx__gltf_free_array(d, l->tracks, l->capacity, sizeof *l->tracks);
    amx__gltf_free_array(d, l->names, l->capacity, sizeof *l->names);
    amx__gltf_free_array(d, l->name_sizes, l->capacity, sizeof *l->name_sizes);
    memset(l, 0, sizeof *l);
}

/* Appends a track named "<node><suffix>"; the track is freed on failure. */
static amx_result list_add(anim_scope *s, track_list *l, amx_track *track, const char *node, const char *suffix)
{
    amx_gltf_doc *d = s->d;
    amx_result r = l->count < l->capacity ? AMX_OK : list_grow(d, l);
    size_t a = strlen(node), b = strlen(suffix);
    char *name = r == AMX_OK ? (char *)amx__alloc(&d->alloc, a + b + 1, 1) : NULL;
    if (r == AMX_OK && !name)
        r = amx__gltf_oom(d, s->what);
    if (r != AMX_OK) {
        amx_track_free(track);
        return r;
    }
    memcpy(name, node, a);
    memcpy(name + a, suffix, b + 1);
    l->tracks[l->count] = track;
    l->names[l->count] = name;
    l->name_sizes[l->count] = a + b + 1;
    l->count++;
    return AMX_OK;
}

/* ---- channel parsing ---- */

static amx_result parse_path(anim_scope *s, const cJSON *target, gltf_path *out, bool *skip)
{
    const char *path = NULL;
    amx_result r = amx__gltf_string(s->d, target, "path", &path, s->what);
    if (r != AMX_OK)
        return r;
    if (!path)
        return amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: target has no path", s->what);
    for (int p = 0; p < GLTF_PATH_COUNT; p++) {
        if (strcmp(path, path_names[p]) == 0) {
            *out = (gltf_path)p;
            return AMX_OK;
        }
    }
    if (strcmp(path, "pointer") == 0) { /* KHR_animation_pointer: not a node property */
        *skip = true;
        return AMX_OK;
    }
    return amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: unknown target path '%.32s'", s->what, path);
}

static amx_result parse_interp(anim_scope *s, const cJSON *sampler, gltf_interp *out)
{
    const char *name = NULL;
    amx_result r = amx__gltf_string(s->d, sampler, "interpolation", &name, s->what);
    if (r != AMX_OK)
        return r;
    *out = GLTF_INTERP_LINEAR;
    if (!name)
        return AMX_OK;
    for (int i = 0; i < GLTF_INTERP_COUNT; i++) {
        if (strcmp(name, interp_names[i]) == 0) {
            *out = (gltf_interp)i;
            return AMX_OK;
        }
    }
    return amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: unknown interpolation '%.32s'", s->what, name);
}

/* Target node and path; *skip for channels that animate no node property. */
static amx_result parse_target(anim_scope *s, const cJSON *channel, gltf_channel *ch, bool *skip)
{
    amx_gltf_doc *d = s->d;
    const cJSON *target = cJSON_GetObjectItemCaseSensitive(channel, "target");
    if (!cJSON_IsObject(target))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: missing target", s->what);
    amx_result r = amx__gltf_index(d, target, "node", d->node_count, false, &ch->node, s->what);
    if (r == AMX_OK)
        r = parse_path(s, target, &ch->path, skip);
    if (r != AMX_OK || *skip)
        return r;
    if (ch->node == AMX_GLTF_NONE) { /* the spec says: ignore the channel */
        *skip = true;
        return AMX_OK;
    }
    uint32_t *mark = &s->targeted[(size_t)ch->node * GLTF_PATH_COUNT + ch->path];
    if (*mark == s->anim + 1)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: node %u %s is already animated by another channel",
                         s->what, ch->node, path_names[ch->path]);
    *mark = s->anim + 1;
    return AMX_OK;
}

static amx_result parse_channel(anim_scope *s, const cJSON *channel, const cJSON **samplers, uint32_t sampler_count,
                                gltf_channel *ch, bool *skip)
{
    amx_gltf_doc *d = s->d;
    if (!cJSON_IsObject(channel))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: not a JSON object", s->what);
    uint32_t si;
    amx_result r = amx__gltf_index(d, channel, "sampler", sampler_count, true, &si, s->what);
    if (r == AMX_OK)
        r = parse_target(s, channel, ch, skip);
    if (r != AMX_OK || *skip)
        return r;
    const cJSON *sampler = samplers[si];
    if (!cJSON_IsObject(sampler))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: sampler %u is not a JSON object", s->what, si);
    r = amx__gltf_index(d, sampler, "input", d->accessor_count, true, &ch->input, s->what);
    if (r == AMX_OK)
        r = amx__gltf_index(d, sampler, "output", d->accessor_count, true, &ch->output, s->what);
    if (r == AMX_OK)
        r = parse_interp(s, sampler, &ch->interp);
    return r;
}

/* ---- sampler data ---- */

static amx_result read_times(anim_scope *s, const gltf_channel *ch, amx_gltf_floats *times)
{
    char what[AMX_GLTF_WHAT_SIZE + 8];
    snprintf(what, sizeof what, "%s input", s->what);
    amx_gltf_accessor_rule rule = {AMX_GLTF_SCALAR, false, false, s->d->opt.max_keys, true};
    amx_result r = amx__gltf_accessor_read(s->d, ch->input, &rule, times, what);
    if (r != AMX_OK)
        return r;
    for (uint32_t k = 0; k < times->count && r == AMX_OK; k++) {
        if (!isfinite(times->v[k]))
            r = amx__fail(s->d->err, AMX_ERR_NON_FINITE, "%s: key time %u is not finite", s->what, k);
        else if (times->v[k] < 0.0f) /* glTF: animations start at t = 0 */
            r = amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: key time %u is negative (%.9g)", s->what, k,
                          (double)times->v[k]);
        else if (k > 0 && !(times->v[k] > times->v[k - 1]))
            r = amx__fail(s->d->err, AMX_ERR_KEYS_NOT_INCREASING,
                          "%s: key times not strictly increasing at key %u", s->what, k);
    }
    if (r != AMX_OK)
        amx__gltf_floats_free(s->d, times);
    return r;
}

static amx_gltf_accessor_rule output_rule(gltf_path path)
{
    amx_gltf_accessor_rule rule = {AMX_GLTF_VEC3, true, true, 0, false};
    if (path == GLTF_PATH_ROTATION || path == GLTF_PATH_WEIGHTS) {
        rule.type = path == GLTF_PATH_ROTATION ? AMX_GLTF_VEC4 : AMX_GLTF_SCALAR;
        rule.allow_integers = false; /* normalised integers only */
    }
    return rule;
}

/* Morph targets: the count of the node's mesh (a weights channel needs a
 * mesh with targets, as the glTF validator says), so that the output count
 * is checked against the document's own structure before it is read. */
static amx_result target_count(anim_scope *s, gltf_channel *ch, uint32_t keys, uint32_t outputs)
{
    uint64_t per_key = ch->interp == GLTF_INTERP_CUBICSPLINE ? 3u : 1u;
    uint64_t targets = 1;
    if (ch->path == GLTF_PATH_WEIGHTS) {
        uint32_t mesh = s->d->nodes[ch->node].mesh;
        if (mesh == AMX_GLTF_NONE)
            return amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: weights of node %u, which has no mesh", s->what,
                             ch->node);
        targets = amx__gltf_mesh_target_count(s->d, mesh);
        if (targets == 0)
            return amx__fail(s->d->err, AMX_ERR_INVALID_DATA, "%s: weights of node %u, whose mesh %u has no morph targets",
                             s->what, ch->node, mesh);
    }
    if ((uint64_t)outputs != (uint64_t)keys * per_key * targets)
        return amx__fail(s->d->err, AMX_ERR_INVALID_DATA,
                         "%s: output has %u elements, expected %llu (%u keys x %llu x %llu targets)", s->what,
                         outputs, (unsigned long long)((uint64_t)keys * per_key * targets), keys,
                         (unsigned long long)per_key, (unsigned long long)targets);
    ch->targets = (uint32_t)targets;
    return AMX_OK;
}

/* Reads the outputs once their count agrees with the keys (so a bad count
 * never costs the allocation). */
static amx_result read_outputs(anim_scope *s, gltf_channel *ch, uint32_t keys, amx_gltf_floats *out)
{
    char what[AMX_GLTF_WHAT_SIZE + 8];
    snprintf(what, sizeof what, "%s output", s->what);
    uint32_t count = 0;
    amx_result r = amx__gltf_accessor_count(s->d, ch->output, &count, what);
    if (r == AMX_OK)
        r = target_count(s, ch, keys, count);
    amx_gltf_accessor_rule rule = output_rule(ch->path);
    if (r == AMX_OK)
        r = amx__gltf_accessor_read(s->d, ch->output, &rule, out, what);
    if (r != AMX_OK)
        return r;
    size_t n = (size_t)out->count * out->components;
    for (size_t i = 0; i < n && r == AMX_OK; i++)
        if (!isfinite(out->v[i]))
            r = amx__fail(s->d->err, AMX_ERR_NON_FINITE, "%s: output element %zu is not finite", s->what,
                          i / out->components);
    if (r != AMX_OK)
        amx__gltf_floats_free(s->d, out);
    return r;
}

/* ---- tracks ---- */

/* Part `part` (0 in-tangent, 1 value, 2 out-tangent; 0 without tangents) of
 * target `target` for every key, dim floats per key. */
typedef struct gather_spec {
    const amx_gltf_floats *out;
    uint32_t keys, per_key, targets, target, dim;
} gather_spec;

static float *gather(amx_gltf_doc *d, const gather_spec *g, uint32_t part)
{
    float *dst = (float *)amx__gltf_alloc_array(d, (size_t)g->keys * g->dim, sizeof(float));
    if (!dst)
        return NULL;
    for (uint32_t k = 0; k < g->keys; k++) {
        size_t element = ((size_t)g->per_key * k + part) * g->targets + g->target;
        memcpy(dst + (size_t)k * g->dim, g->out->v + element * g->dim, g->dim * sizeof(float));
    }
    return dst;
}

/* Typed copies of gathered values (vec3 / quat), so the desc never aliases floats. */
static void *typed_values(amx_gltf_doc *d, const float *v, uint32_t keys, uint32_t dim)
{
    if (dim == 3) {
        amx_vec3 *out = (amx_vec3 *)amx__gltf_alloc_array(d, keys, sizeof *out);
        for (uint32_t k = 0; out && k < keys; k++)
            out[k] = amx_vec3_make(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
        return out;
    }
    amx_quat *out = (amx_quat *)amx__gltf_alloc_array(d, keys, sizeof *out);
    for (uint32_t k = 0; out && k < keys; k++)
        out[k] = amx_quat_make(v[4 * k], v[4 * k + 1], v[4 * k + 2], v[4 * k + 3]);
    return out;
}

static const amx_track_kind kind_of[GLTF_INTERP_COUNT] = {AMX_TRACK_KIND_CONSTANT, AMX_TRACK_KIND_LINEAR,
                                                          AMX_TRACK_KIND_BEZIER};

/* Builds the track of one target (or the TRS value) of a channel. */
static amx_result make_track(anim_scope *s, const gltf_channel *ch, const amx_gltf_floats *times,
                             const gather_spec *g, amx_track **out)
{
    amx_gltf_doc *d = s->d;
    bool cubic = ch->interp == GLTF_INTERP_CUBICSPLINE;
    float *values = gather(d, g, cubic ? 1u : 0u);
    float *in = cubic ? gather(d, g, 0) : NULL, *outt = cubic ? gather(d, g, 2) : NULL;
    void *typed = values && g->dim > 1 ? typed_values(d, values, g->keys, g->dim) : NULL;
    amx_result r = AMX_OK;
    if (!values || (cubic && (!in || !outt)) || (g->dim > 1 && !typed))
        r = amx__gltf_oom(d, s->what);
    amx_track_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.kind = kind_of[ch->interp];
    desc.type = g->dim == 1 ? AMX_TYPE_FLOAT : g->dim == 3 ? AMX_TYPE_VEC3 : AMX_TYPE_QUAT;
    desc.key_count = g->keys;
    desc.times = times->v;
    if (g->dim == 1)
        desc.values.f = values;
    else if (g->dim == 3)
        desc.values.v3 = (const amx_vec3 *)typed;
    else
        desc.values.q = (const amx_quat *)typed;
    desc.in_tangents = in;
    desc.out_tangents = outt;
    amx_error inner = {AMX_OK, ""};
    if (r == AMX_OK && (r = amx_track_create(&desc, &d->alloc, out, &inner)) != AMX_OK)
        r = amx__gltf_wrap(d, r, &inner, s->what);
    size_t n = (size_t)g->keys * g->dim;
    amx__gltf_free_array(d, values, n, sizeof(float));
    amx__gltf_free_array(d, in, n, sizeof(float));
    amx__gltf_free_array(d, outt, n, sizeof(float));
    amx__gltf_free_array(d, typed, g->keys, g->dim == 3 ? sizeof(amx_vec3) : sizeof(amx_quat));
    return r;
}

static amx_result add_channel_tracks(anim_scope *s, const gltf_channel *ch, const amx_gltf_floats *times,
                                     const amx_gltf_floats *outputs, track_list *list)
{
    static const char *const suffixes[3] = {".pos", ".rotquat", ".scale"};
    static const uint32_t dims[GLTF_PATH_COUNT] = {3, 4, 3, 1};
    gather_spec g = {outputs, times->count, ch->interp == GLTF_INTERP_CUBICSPLINE ? 3u : 1u, ch->targets, 0,
                     dims[ch->path]};
    const char *node = s->d->node_names[ch->node];
    amx_result r = AMX_OK;
    for (uint32_t t = 0; t < ch->targets && r == AMX_OK; t++) {
        char suffix[32];
        amx_track *track = NULL;
        if (ch->path == GLTF_PATH_WEIGHTS)
            snprintf(suffix, sizeof suffix, ".morph%u", t);
        else
            snprintf(suffix, sizeof suffix, "%s", suffixes[ch->path]);
        g.target = t;
        r = make_track(s, ch, times, &g, &track);
        if (r == AMX_OK)
            r = list_add(s, list, track, node, suffix);
    }
    return r;
}

static amx_result build_channel(anim_scope *s, const cJSON *channel, const cJSON **samplers, uint32_t sampler_count,
                                track_list *list)
{
    gltf_channel ch;
    bool skip = false;
    memset(&ch, 0, sizeof ch);
    amx_result r = parse_channel(s, channel, samplers, sampler_count, &ch, &skip);
    if (r != AMX_OK || skip)
        return r;
    amx_gltf_floats times = {0}, outputs = {0};
    r = read_times(s, &ch, &times);
    if (r == AMX_OK)
        r = read_outputs(s, &ch, times.count, &outputs);
    if (r == AMX_OK)
        r = add_channel_tracks(s, &ch, &times, &outputs, list);
    amx__gltf_floats_free(s->d, &times);
    amx__gltf_floats_free(s->d, &outputs);
    return r;
}

/* ---- animations ---- */

/* The animation's samplers as a table (random access by channel). */
static amx_result sampler_table(anim_scope *s, const cJSON *anim, const cJSON ***out, uint32_t *count)
{
    const cJSON *array;
    amx_result r = amx__gltf_array(s->d, anim, "samplers", &array, count, s->what);
    if (r != AMX_OK || *count == 0) {
        *out = NULL;
        return r;
    }
    const cJSON **table = (const cJSON **)amx__gltf_alloc_array(s->d, *count, sizeof *table);
    if (!table)
        return amx__gltf_oom(s->d, s->what);
    uint32_t i = 0;
    for (const cJSON *e = array->child; e && i < *count; e = e->next)
        table[i++] = e;
    *out = table;
    return AMX_OK;
}

static amx_result build_tracks(anim_scope *s, const cJSON *anim, track_list *list)
{
    amx_gltf_doc *d = s->d;
    const cJSON *channels, **samplers = NULL;
    uint32_t channel_count, sampler_count = 0;
    amx_result r = amx__gltf_array(d, anim, "channels", &channels, &channel_count, s->what);
    if (r == AMX_OK)
        r = sampler_table(s, anim, &samplers, &sampler_count);
    uint32_t c = 0;
    for (const cJSON *e = channels ? channels->child : NULL; e && r == AMX_OK; e = e->next, c++) {
        s->channel = c;
        snprintf(s->what, sizeof s->what, "animation %u channel %u", s->anim, c);
        r = build_channel(s, e, samplers, sampler_count, list);
    }
    amx__gltf_free_array(d, (void *)samplers, sampler_count, sizeof *samplers);
    return r;
}

static amx_result build_animation(anim_scope *s, const cJSON *anim, const char *name, amx_animation **out)
{
    amx_gltf_doc *d = s->d;
    track_list list;
    memset(&list, 0, sizeof list);
    amx_result r = build_tracks(s, anim, &list);
    if (r != AMX_OK) {
        list_free(d, &list, true);
        return r;
    }
    amx_animation_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.name = name;
    desc.track_names = (const char *const *)list.names;
    desc.tracks = list.tracks;
    desc.track_count = list.count;
    amx_error inner = {AMX_OK, ""};
    r = amx_animation_create(&desc, &d->alloc, out, &inner);
    if (r != AMX_OK) {
        snprintf(s->what, sizeof s->what, "animation %u", s->anim);
        r = amx__gltf_wrap(d, r, &inner, s->what);
    }
    list_free(d, &list, r != AMX_OK);
    return r;
}

/* Names of every animation: name or "animation<i>", deduplicated. */
static amx_result animation_names(amx_gltf_doc *d, const cJSON **table, uint32_t count, char ***names,
                                  size_t **sizes)
{
    *names = (char **)amx__gltf_alloc_array(d, count, sizeof **names);
    *sizes = (size_t *)amx__gltf_alloc_array(d, count, sizeof **sizes);
    if (!*names || !*sizes)
        return amx__gltf_oom(d, "animations");
    memset(*names, 0, count * sizeof **names);
    memset(*sizes, 0, count * sizeof **sizes);
    amx_result r = AMX_OK;
    for (uint32_t i = 0; i < count && r == AMX_OK; i++) {
        char what[AMX_GLTF_WHAT_SIZE];
        const char *name = NULL;
        snprintf(what, sizeof what, "animation %u", i);
        r = amx__gltf_string(d, table[i], "name", &name, what);
        if (r == AMX_OK)
            r = amx__gltf_base_name(d, name, "animation", i, &(*names)[i], &(*sizes)[i]);
    }
    return r == AMX_OK ? amx__gltf_dedupe_names(d, *names, *sizes, count, "animation") : r;
}

static amx_result build_all(amx_gltf_doc *d, const cJSON **table, uint32_t count, char **names,
                            amx_animation **anims)
{
    anim_scope s;
    memset(&s, 0, sizeof s);
    s.d = d;
    size_t marks = (size_t)d->node_count * GLTF_PATH_COUNT;
    if (marks > 0 && !(s.targeted = (uint32_t *)amx__gltf_alloc_array(d, marks, sizeof *s.targeted)))
        return amx__gltf_oom(d, "animations");
    if (marks > 0)
        memset(s.targeted, 0, marks * sizeof *s.targeted);
    amx_result r = AMX_OK;
    uint32_t built = 0;
    while (built < count) {
        s.anim = built;
        snprintf(s.what, sizeof s.what, "animation %u", built);
        r = build_animation(&s, table[built], names[built], &anims[built]);
        if (r != AMX_OK)
            break;
        built++;
    }
    if (r != AMX_OK)
        for (uint32_t i = 0; i < built; i++)
            amx_animation_free(anims[i]);
    amx__gltf_free_array(d, s.targeted, marks, sizeof *s.targeted);
    return r;
}

amx_result amx__gltf_animations_build(amx_gltf_doc *d, amx_animation ***out, uint32_t *count)
{
    const cJSON **table = NULL;
    uint32_t n = 0;
    amx_result r = amx__gltf_table(d, "animations", &table, &n);
    if (r != AMX_OK || n == 0) {
        *out = NULL;
        *count = 0;
        return r;
    }
    char **names = NULL;
    size_t *sizes = NULL;
    amx_animation **anims = NULL;
    r = animation_names(d, table, n, &names, &sizes);
    if (r == AMX_OK && !(anims = (amx_animation **)amx__gltf_alloc_array(d, n, sizeof *anims)))
        r = amx__gltf_oom(d, "animations");
    if (r == AMX_OK)
        r = build_all(d, table, n, names, anims);
    amx__gltf_free_names(d, names, sizes, n);
    amx__gltf_free_array(d, (void *)table, n, sizeof *table);
    if (r != AMX_OK) {
        amx__gltf_free_array(d, anims, n, sizeof *anims);
        return r;
    }
    *out = anims;
    *count = n;
    return AMX_OK;
}
