/* The glTF writer's animations (gltf.h, "writing"): one glTF animation per
 * animation, one channel and sampler per track "<node>.pos / .rotquat /
 * .scale", exact where glTF has the track's interpolation, else sampled.
 *
 * Exact samplers (the glTF reader's mapping, gltf_animation.c, reversed):
 *   CONSTANT -> STEP, LINEAR -> LINEAR, BEZIER (no step key; a rotation with
 *   tangents) -> CUBICSPLINE, whose output per key is (in-tangent, value,
 *   out-tangent) with track.h's tangents as they are (both are derivatives
 *   per second: P1 = V_a + out_a D / 3, P2 = V_b - in_b D / 3 is glTF's
 *   Hermite curve), DEFAULT and single-key tracks -> one LINEAR key.
 * Sampled: values at first + j / rate (j = 0, 1, ...) and at the last key,
 * LINEAR; the error is measured at the quarter points of each segment
 * against glTF's interpolation (lerp, slerp for rotations). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gltf_write_internal.h"

typedef enum wpath { WPATH_TRANSLATION, WPATH_ROTATION, WPATH_SCALE, WPATH_COUNT, WPATH_WEIGHTS = WPATH_COUNT } wpath;

static const char *const path_names[WPATH_COUNT + 1] = {"translation", "rotation", "scale", "weights"};
static const char *const value_suffix[WPATH_COUNT] = {"pos", "rotquat", "scale"};
static const amx_type path_types[WPATH_COUNT] = {AMX_TYPE_VEC3, AMX_TYPE_QUAT, AMX_TYPE_VEC3};

/* One animation being written: its samplers and channels, the shift of its
 * times, and the inputs written so far (shared by equal key times). */
typedef struct input_entry {
    uint32_t accessor, count;
    size_t offset;
} input_entry;

typedef struct anim_scope {
    amx_gltf_writer *w;
    const amx_animation *anim;
    const char *name;
    cJSON *samplers, *channels;
    float shift; /* added to every key time */
    bool *done;  /* [track count] written with an earlier track (morph weights) */
    input_entry *inputs;
    uint32_t input_count, input_capacity;
    amx__hash_index by_times; /* inputs[] under the hash of their times' bytes */
    uint32_t sampler_count;
} anim_scope;

/* Keys of one sampler, owned by the scope's caller (freed with keys_free). */
typedef struct keys {
    float *times, *values; /* [capacity], [capacity * per_key * dim]; count used */
    uint32_t count, capacity, dim, per_key; /* weights: dim = the mesh's targets, one float each */
    const char *interpolation;
    bool sampled;
} keys;

static amx_result oom(anim_scope *s, const char *what)
{
    return amx__fail(s->w->err, AMX_ERR_OUT_OF_MEMORY, "glTF write: animation '%s': %s: out of memory", s->name, what);
}

/* ---- track names ---- */

/* The path of a track name's value part ("<node>.<value>"); WPATH_COUNT when
 * glTF has none for it. *node_length: the length of the node part. */
static wpath path_of(const char *track, size_t *node_length)
{
    const char *dot = strrchr(track, '.');
    *node_length = dot ? (size_t)(dot - track) : strlen(track);
    for (int p = 0; dot && dot != track && p < WPATH_COUNT; p++)
        if (strcmp(dot + 1, value_suffix[p]) == 0)
            return (wpath)p;
    return WPATH_COUNT;
}

/* The target index of a ".morph<i>" track, else -1. */
static long morph_index(const char *name)
{
    const char *dot = strrchr(name, '.');
    if (!dot || strncmp(dot + 1, "morph", 5) != 0 || dot[6] < '0' || dot[6] > '9')
        return -1;
    char *end;
    long i = strtol(dot + 6, &end, 10);
    return *end == '\0' && i >= 0 && i < (1L << 20) ? i : -1;
}

/* Why glTF cannot hold track `name` of type `type` (NULL: it can). */
static const char *unsupported_reason(const char *name, amx_type type, wpath path)
{
    const char *dot = strrchr(name, '.');
    if (dot && strncmp(dot + 1, "morph", 5) == 0)
        return "morph target weights belong to a mesh, which the asset does not have (write it onto a character)";
    if (dot && (strcmp(dot, ".motion_pos") == 0 || strcmp(dot, ".motion_yaw") == 0))
        return "root motion (amx_root_motion_extract) moves the character, not a node, and glTF has no place for "
               "it: write the animation before the extraction, or leave it out to write the motion in place";
    if (path == WPATH_COUNT)
        return "glTF animates only the translation, rotation and scale of nodes";
    if (type != path_types[path])
        return "its type is not the one glTF gives this path";
    return NULL;
}

/* ---- keys ---- */

static void keys_free(const amx_gltf_writer *w, keys *k)
{
    amx__free(&w->alloc, k->times, (size_t)k->capacity * sizeof(float));
    amx__free(&w->alloc, k->values, (size_t)k->capacity * k->per_key * k->dim * sizeof(float));
    memset(k, 0, sizeof *k);
}

static amx_result keys_alloc(anim_scope *s, keys *k, uint32_t count, uint32_t dim, uint32_t per_key)
{
    k->count = k->capacity = count, k->dim = dim, k->per_key = per_key;
    k->times = (float *)amx__alloc(&s->w->alloc, (size_t)count * sizeof(float), 16);
    k->values = (float *)amx__alloc(&s->w->alloc, (size_t)count * per_key * dim * sizeof(float), 16);
    if (k->times && k->values)
        return AMX_OK;
    keys_free(s->w, k);
    return oom(s, "keys");
}

/* The floats of a value of the track's type (vec3 or quat). */
static void value_floats(const amx_value *v, uint32_t dim, float *out)
{
    const float *src = dim == 4 ? &v->as.q.x : &v->as.v3.x;
    memcpy(out, src, dim * sizeof(float));
}

static void desc_value(const amx_track_desc *d, uint32_t k, uint32_t dim, float *out)
{
    memcpy(out, dim == 4 ? &d->values.q[k].x : &d->values.v3[k].x, dim * sizeof(float));
}

/* Whether the track's own keys are glTF's (the exact mapping). */
static bool exact_kind(const amx_track_desc *d)
{
    if (d->kind == AMX_TRACK_KIND_CONSTANT || d->kind == AMX_TRACK_KIND_LINEAR)
        return true;
    if (d->kind != AMX_TRACK_KIND_BEZIER || !d->in_tangents || !d->out_tangents)
        return false;
    for (uint32_t k = 0; d->step && k < d->key_count; k++)
        if (d->step[k])
            return false;
    return true;
}

/* Keys copied from the track (exact_kind), CUBICSPLINE with its tangents. */
static amx_result exact_keys(anim_scope *s, const amx_track_desc *d, uint32_t dim, keys *out)
{
    bool cubic = d->kind == AMX_TRACK_KIND_BEZIER && d->key_count >= 2; /* glTF: CUBICSPLINE needs 2 keys */
    amx_result r = keys_alloc(s, out, d->key_count, dim, cubic ? 3u : 1u);
    if (r != AMX_OK)
        return r;
    out->interpolation = d->kind == AMX_TRACK_KIND_CONSTANT ? "STEP" : cubic ? "CUBICSPLINE" : "LINEAR";
    for (uint32_t k = 0; k < d->key_count; k++) {
        out->times[k] = d->times[k];
        float *v = out->values + (size_t)k * out->per_key * dim;
        if (!cubic) {
            desc_value(d, k, dim, v);
            continue;
        }
        memcpy(v, d->in_tangents + (size_t)k * dim, dim * sizeof(float));
        desc_value(d, k, dim, v + dim);
        memcpy(v + 2 * dim, d->out_tangents + (size_t)k * dim, dim * sizeof(float));
    }
    return AMX_OK;
}

/* A DEFAULT track: its value as one key at the animation's start. */
static amx_result default_keys(anim_scope *s, const amx_track_desc *d, uint32_t dim, keys *out)
{
    amx_result r = keys_alloc(s, out, 1, dim, 1);
    if (r != AMX_OK)
        return r;
    out->interpolation = "LINEAR";
    out->times[0] = -s->shift;
    value_floats(&d->default_value, dim, out->values);
    return AMX_OK;
}

/* Sample times of [first, last] at rate: first + j / rate, then last. */
static uint32_t sample_count(float first, float last, float rate)
{
    double steps = floor(((double)last - (double)first) * (double)rate);
    double count = steps + 2.0; /* j = 0 .. steps, and last */
    return count > (double)AMX_TRACK_MAX_KEYS ? 0u : (uint32_t)count;
}

/* glTF's interpolation of a sampled segment at parameter u: lerp, or slerp. */
static void interpolate(const float *a, const float *b, uint32_t dim, float u, float *out)
{
    if (dim == 4) {
        amx_quat q = amx_quat_slerp(amx_quat_make(a[0], a[1], a[2], a[3]), amx_quat_make(b[0], b[1], b[2], b[3]), u);
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
        return;
    }
    for (uint32_t c = 0; c < dim; c++)
        out[c] = a[c] + (b[c] - a[c]) * u;
}

/* The difference of two values: radians of rotation angle, or the largest component. */
static double difference(const float *a, const float *b, uint32_t dim)
{
    if (dim == 4) {
        double dot = fabs((double)a[0] * (double)b[0] + (double)a[1] * (double)b[1] + (double)a[2] * (double)b[2] +
                          (double)a[3] * (double)b[3]);
        return 2.0 * acos(dot < 1.0 ? dot : 1.0);
    }
    double worst = 0.0;
    for (uint32_t c = 0; c < dim; c++)
        worst = fmax(worst, fabs((double)a[c] - (double)b[c]));
    return worst;
}

/* The largest difference between the track and the samples' interpolation
 * at the quarter points of each segment, into the report. */
static void measure_sampled(anim_scope *s, const amx_track *track, const keys *k)
{
    double worst = 0.0;
    amx_track_cursor cursor = {0};
    for (uint32_t j = 0; j + 1 < k->count; j++)
        for (int q = 1; q < 4; q++) {
            float u = 0.25f * (float)q, t = k->times[j] + (k->times[j + 1] - k->times[j]) * u, approx[4], exact[4];
            amx_value v;
            if (amx_track_eval(track, t, &cursor, &v) != AMX_OK)
                continue;
            value_floats(&v, k->dim, exact);
            interpolate(k->values + (size_t)j * k->dim, k->values + (size_t)(j + 1) * k->dim, k->dim, u, approx);
            worst = fmax(worst, difference(exact, approx, k->dim));
        }
    amx_gltf_write_report *rep = &s->w->report;
    if (k->dim == 4)
        rep->max_rotation_error = fmax(rep->max_rotation_error, worst);
    else
        rep->max_vector_error = fmax(rep->max_vector_error, worst);
}

/* q, negated when its dot product with prev (4 floats, or NULL) is negative. */
static amx_quat aligned(amx_quat q, const float *prev)
{
    if (prev && q.x * prev[0] + q.y * prev[1] + q.z * prev[2] + q.w * prev[3] < 0.0f)
        return amx_quat_make(-q.x, -q.y, -q.z, -q.w);
    return q;
}

static amx_result sampled_keys(anim_scope *s, const amx_track *track, const amx_track_desc *d, uint32_t dim,
                               keys *out)
{
    float first = d->times[0], last = d->times[d->key_count - 1], rate = s->w->options.sample_rate;
    uint32_t count = d->key_count == 1 ? 1u : sample_count(first, last, rate);
    if (count == 0)
        return amx__fail(s->w->err, AMX_ERR_LIMIT, "glTF write: animation '%s': sampling a track at %g Hz gives "
                         "more than %u keys", s->name, (double)rate, AMX_TRACK_MAX_KEYS);
    amx_result r = keys_alloc(s, out, count, dim, 1);
    if (r != AMX_OK)
        return r;
    out->interpolation = "LINEAR";
    out->sampled = true;
    amx_track_cursor cursor = {0};
    uint32_t n = 0;
    for (uint32_t j = 0; j < count; j++) {
        float t = j + 1 == count ? last : (float)((double)first + (double)j / (double)rate);
        if (n > 0 && !(t > out->times[n - 1])) /* the last grid time rounded onto the last key */
            continue;
        amx_value v;
        (void)amx_track_eval(track, t, &cursor, &v); /* t is finite */
        if (dim == 4) /* unit quaternions (glTF), each on the side of the previous one (no long way round) */
            v.as.q = aligned(amx_quat_normalize(v.as.q), n > 0 ? out->values + (size_t)(n - 1) * 4u : NULL);
        out->times[n] = t;
        value_floats(&v, dim, out->values + (size_t)n * dim);
        n++;
    }
    out->count = n;
    measure_sampled(s, track, out);
    return AMX_OK;
}

/* The keys of a track for glTF, and whether they are its own (exact). */
static amx_result track_keys(anim_scope *s, const amx_track *track, uint32_t dim, keys *out)
{
    amx_track_desc d;
    amx_track_get_desc(track, &d);
    if (d.kind == AMX_TRACK_KIND_DEFAULT)
        return default_keys(s, &d, dim, out);
    if (exact_kind(&d) || d.key_count == 1)
        return exact_keys(s, &d, dim, out);
    return sampled_keys(s, track, &d, dim, out);
}

/* ---- accessors ---- */

/* The input accessor of times[count] (shifted), shared with an earlier
 * sampler of the animation that has the same times. */
static amx_result input_accessor(anim_scope *s, float *times, uint32_t count, uint32_t *out)
{
    for (uint32_t k = 0; k < count; k++)
        times[k] += s->shift;
    for (uint32_t k = 1; k < count; k++)
        if (!(times[k] > times[k - 1]))
            return amx__fail(s->w->err, AMX_ERR_UNSUPPORTED, "glTF write: animation '%s': key times %.9g and "
                             "%.9g become equal when shifted to start at 0", s->name,
                             (double)times[k - 1] - (double)s->shift, (double)times[k] - (double)s->shift);
    size_t bytes = (size_t)count * sizeof(float);
    uint64_t h = amx__hash_bytes(times, bytes);
    size_t cursor = AMX__HASH_START;
    for (uint32_t i; (i = amx__hash_index_next(&s->by_times, h, &cursor)) != AMX__HASH_EMPTY;) {
        const input_entry *e = &s->inputs[i];
        if (e->count == count && memcmp(s->w->bin + e->offset, times, bytes) == 0) {
            *out = e->accessor;
            return AMX_OK;
        }
    }
    if (s->input_count == s->input_capacity) {
        uint32_t capacity = s->input_capacity ? 2u * s->input_capacity : 16u;
        input_entry *grown = (input_entry *)amx__alloc(&s->w->alloc, capacity * sizeof *grown, _Alignof(input_entry));
        if (!grown)
            return oom(s, "inputs");
        if (s->input_count)
            memcpy(grown, s->inputs, s->input_count * sizeof *grown);
        amx__free(&s->w->alloc, s->inputs, s->input_capacity * sizeof *grown);
        s->inputs = grown;
        s->input_capacity = capacity;
    }
    amx_result r = amx__gltf_waccessor(s->w, times, count, 1, "SCALAR", true, out);
    if (r != AMX_OK)
        return r;
    size_t offset = s->w->bin_size - bytes; /* amx__gltf_waccessor appended it last */
    if (!amx__hash_index_insert(&s->by_times, &s->w->alloc, h, s->input_count))
        return oom(s, "inputs");
    s->inputs[s->input_count++] = (input_entry){*out, count, offset};
    return AMX_OK;
}

/* ---- samplers and channels ---- */

static amx_result add_channel(anim_scope *s, uint32_t node, wpath path, const keys *k)
{
    uint32_t input = 0, output = 0;
    amx_result r = input_accessor(s, k->times, k->count, &input);
    if (r == AMX_OK)
        r = path == WPATH_WEIGHTS
                ? amx__gltf_waccessor(s->w, k->values, k->count * k->per_key * k->dim, 1, "SCALAR", false, &output)
                : amx__gltf_waccessor(s->w, k->values, k->count * k->per_key, k->dim, k->dim == 4 ? "VEC4" : "VEC3",
                                      false, &output);
    if (r != AMX_OK)
        return r;
    cJSON *sampler = cJSON_CreateObject(), *channel = cJSON_CreateObject();
    cJSON *target = channel ? cJSON_AddObjectToObject(channel, "target") : NULL;
    bool ok = sampler && target && cJSON_AddNumberToObject(sampler, "input", input) &&
              cJSON_AddStringToObject(sampler, "interpolation", k->interpolation) &&
              cJSON_AddNumberToObject(sampler, "output", output) && cJSON_AddItemToArray(s->samplers, sampler);
    if (!ok)
        cJSON_Delete(sampler);
    else
        s->sampler_count++;
    ok = ok && cJSON_AddNumberToObject(channel, "sampler", s->sampler_count - 1u) &&
         cJSON_AddNumberToObject(target, "node", node) && cJSON_AddStringToObject(target, "path", path_names[path]) &&
         cJSON_AddItemToArray(s->channels, channel);
    if (!ok) {
        cJSON_Delete(channel);
        return oom(s, "channel");
    }
    s->w->report.channels++;
    if (k->sampled)
        s->w->report.sampled_channels++;
    else
        s->w->report.exact_channels++;
    return AMX_OK;
}

/* A track glTF cannot hold: an error, or (drop_unsupported) counted and left out. */
static amx_result unsupported(anim_scope *s, const char *track, const char *reason)
{
    amx_gltf_writer *w = s->w;
    if (!w->options.drop_unsupported)
        return amx__fail(w->err, AMX_ERR_UNSUPPORTED, "glTF write: animation '%s' track '%s': %s (drop_unsupported "
                         "leaves such tracks out)", s->name, track, reason);
    if (w->report.dropped_tracks++ == 0)
        snprintf(w->report.first_dropped, sizeof w->report.first_dropped, "%s: %s", s->name, track);
    return AMX_OK;
}

/* The node a track animates (by the node part of its name), added as a root
 * node when no bone has that name (onto a character: AMX_GLTF_NONE). */
static amx_result node_of(anim_scope *s, const char *track, size_t length, uint32_t *out)
{
    char stack[256], *name = stack;
    amx_gltf_writer *w = s->w;
    if (length >= sizeof stack && !(name = (char *)amx__alloc(&w->alloc, length + 1u, 1)))
        return oom(s, "node name");
    memcpy(name, track, length);
    name[length] = '\0';
    *out = amx__gltf_wnode_find(w, name);
    amx_result r = *out == AMX_GLTF_NONE && !w->onto ? amx__gltf_wnode_add_root(w, name, out) : AMX_OK;
    if (name != stack)
        amx__free(&w->alloc, name, length + 1u);
    return r;
}

/* ---- morph weights (onto a character) ---- */

/* The number of morph targets of node `node`'s mesh (0: none) and its
 * default weights (mesh.weights, else 0) into defaults[targets] when non-NULL. */
static uint32_t morph_targets(const amx_gltf_writer *w, uint32_t node, float *defaults, uint32_t capacity)
{
    const cJSON *n = w->node_objects[node], *mesh_index = cJSON_GetObjectItem(n, "mesh");
    const cJSON *mesh = cJSON_IsNumber(mesh_index)
                            ? cJSON_GetArrayItem(cJSON_GetObjectItem(w->root, "meshes"), mesh_index->valueint)
                            : NULL;
    const cJSON *prim = cJSON_GetArrayItem(cJSON_GetObjectItem(mesh, "primitives"), 0);
    int targets = cJSON_GetArraySize(cJSON_GetObjectItem(prim, "targets"));
    const cJSON *weights = cJSON_GetObjectItem(mesh, "weights"), *v = cJSON_IsArray(weights) ? weights->child : NULL;
    for (int t = 0; defaults && t < targets && (uint32_t)t < capacity; t++, v = v ? v->next : NULL)
        defaults[t] = cJSON_IsNumber(v) ? (float)v->valuedouble : 0.0f;
    return targets > 0 ? (uint32_t)targets : 0u;
}

/* The first track whose name does not sort below the prefix name[0, length)
 * (tracks are sorted by name: those starting with the prefix follow it). */
static uint32_t first_with_prefix(const amx_animation *anim, const char *name, size_t length)
{
    uint32_t lo = 0, hi = amx_animation_track_count(anim);
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (strncmp(amx_animation_track_name(anim, mid), name, length) < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return lo;
}

/* The node's morph tracks of the animation, by target (NULL where none),
 * each marked done; tracks for targets the mesh does not have are dropped
 * or refused. Only the tracks named "<node>." are looked at. */
static amx_result morph_group(anim_scope *s, const char *name, size_t node_length, uint32_t targets,
                              const amx_track **tracks)
{
    amx_result r = AMX_OK;
    uint32_t count = amx_animation_track_count(s->anim);
    for (uint32_t j = first_with_prefix(s->anim, name, node_length + 1); r == AMX_OK && j < count; j++) {
        const char *other = amx_animation_track_name(s->anim, j);
        if (strncmp(other, name, node_length + 1) != 0)
            break;
        long t = morph_index(other);
        if (t < 0)
            continue;
        s->done[j] = true;
        if ((uint32_t)t >= targets || amx_track_get_type(amx_animation_track(s->anim, j)) != AMX_TYPE_FLOAT)
            r = unsupported(s, other, "the character's mesh has no such morph target (or it is no float)");
        else
            tracks[t] = amx_animation_track(s->anim, j);
    }
    return r;
}

/* The group's shared keys when every track is CONSTANT or LINEAR of one
 * kind with the same key times (written key for key), else NULL. */
static const amx_track *shared_keys(const amx_track *const *tracks, uint32_t targets)
{
    const amx_track *first = NULL;
    for (uint32_t t = 0; t < targets; t++) {
        const amx_track *x = tracks[t];
        if (!x)
            continue;
        amx_track_kind kind = amx_track_get_kind(x);
        if (kind != AMX_TRACK_KIND_CONSTANT && kind != AMX_TRACK_KIND_LINEAR)
            return NULL;
        if (!first) {
            first = x;
            continue;
        }
        if (kind != amx_track_get_kind(first) || amx_track_key_count(x) != amx_track_key_count(first))
            return NULL;
        for (uint32_t k = 0; k < amx_track_key_count(x); k++)
            if (amx_track_key_time(x, k) != amx_track_key_time(first, k))
                return NULL;
    }
    return first;
}

/* Weights keys: at the shared keys, or sampled over the group's span. */
static amx_result weight_keys(anim_scope *s, const amx_track *const *tracks, const float *defaults,
                              uint32_t targets, keys *out)
{
    const amx_track *shared = shared_keys(tracks, targets);
    float first = INFINITY, last = -INFINITY, rate = s->w->options.sample_rate;
    for (uint32_t t = 0; t < targets; t++)
        if (tracks[t] && amx_track_get_kind(tracks[t]) != AMX_TRACK_KIND_DEFAULT) {
            first = fminf(first, amx_track_key_time(tracks[t], 0));
            last = fmaxf(last, amx_track_key_time(tracks[t], amx_track_key_count(tracks[t]) - 1));
        }
    uint32_t count = shared ? amx_track_key_count(shared) : first < last ? sample_count(first, last, rate) : 1u;
    if (count == 0)
        return amx__fail(s->w->err, AMX_ERR_LIMIT, "glTF write: animation '%s': too many weight samples", s->name);
    amx_result r = keys_alloc(s, out, count, targets, 1);
    if (r != AMX_OK)
        return r;
    out->interpolation = shared && amx_track_get_kind(shared) == AMX_TRACK_KIND_CONSTANT ? "STEP" : "LINEAR";
    out->sampled = !shared;
    for (uint32_t k = 0; k < count; k++) {
        float t = shared           ? amx_track_key_time(shared, k)
                  : k + 1 == count ? (first < last ? last : -s->shift)
                                   : (float)((double)first + (double)k / (double)rate);
        out->times[k] = t;
        for (uint32_t i = 0; i < targets; i++) {
            amx_value v;
            float *dst = out->values + (size_t)k * targets + i;
            *dst = tracks[i] && amx_track_eval(tracks[i], t, NULL, &v) == AMX_OK ? v.as.f : defaults[i];
        }
    }
    return AMX_OK;
}

/* A node's ".morph<i>" tracks as one "weights" channel of its mesh's targets. */
static amx_result write_morph(anim_scope *s, uint32_t index)
{
    const char *name = amx_animation_track_name(s->anim, index);
    size_t node_length = (size_t)(strrchr(name, '.') - name);
    uint32_t node = AMX_GLTF_NONE;
    amx_result r = node_of(s, name, node_length, &node);
    if (r != AMX_OK)
        return r;
    uint32_t targets = node == AMX_GLTF_NONE ? 0u : morph_targets(s->w, node, NULL, 0);
    if (targets == 0) {
        s->done[index] = true;
        return unsupported(s, name, "the character's node has no mesh with morph targets");
    }
    const amx_track **tracks = (const amx_track **)amx__calloc(&s->w->alloc, targets * sizeof *tracks, _Alignof(void *));
    float *defaults = (float *)amx__calloc(&s->w->alloc, targets * sizeof(float), 4);
    keys k;
    memset(&k, 0, sizeof k);
    r = tracks && defaults ? morph_group(s, name, node_length, targets, tracks) : oom(s, "morph weights");
    if (r == AMX_OK) {
        (void)morph_targets(s->w, node, defaults, targets);
        r = weight_keys(s, tracks, defaults, targets, &k);
    }
    if (r == AMX_OK)
        r = add_channel(s, node, WPATH_WEIGHTS, &k);
    keys_free(s->w, &k);
    amx__free(&s->w->alloc, (void *)tracks, targets * sizeof *tracks);
    amx__free(&s->w->alloc, defaults, targets * sizeof(float));
    return r;
}

static amx_result write_track(anim_scope *s, uint32_t index)
{
    const char *name = amx_animation_track_name(s->anim, index);
    if (s->done[index])
        return AMX_OK;
    if (s->w->onto && morph_index(name) >= 0)
        return write_morph(s, index);
    const amx_track *track = amx_animation_track(s->anim, index);
    size_t node_length;
    wpath path = path_of(name, &node_length);
    const char *reason = unsupported_reason(name, amx_track_get_type(track), path);
    if (reason)
        return unsupported(s, name, reason);
    uint32_t node = AMX_GLTF_NONE;
    amx_result r = node_of(s, name, node_length, &node);
    if (r == AMX_OK && node == AMX_GLTF_NONE)
        return unsupported(s, name, "the character has no node of that name");
    keys k;
    memset(&k, 0, sizeof k);
    if (r == AMX_OK)
        r = track_keys(s, track, path == WPATH_ROTATION ? 4u : 3u, &k);
    if (r == AMX_OK)
        r = add_channel(s, node, path, &k);
    keys_free(s->w, &k);
    return r;
}

/* The shift that makes the animation's earliest written key time 0 (0 when
 * it starts at or after 0). */
static float start_shift(const amx_animation *anim)
{
    float first = 0.0f;
    for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
        const amx_track *t = amx_animation_track(anim, i);
        if (amx_track_get_kind(t) != AMX_TRACK_KIND_DEFAULT && amx_track_key_count(t) > 0)
            first = fminf(first, amx_track_key_time(t, 0));
    }
    return -first;
}

static amx_result write_animation(amx_gltf_writer *w, const amx_animation *anim)
{
    anim_scope s;
    memset(&s, 0, sizeof s);
    s.w = w, s.anim = anim, s.name = amx_animation_name(anim), s.shift = start_shift(anim);
    uint32_t track_count = amx_animation_track_count(anim);
    s.done = (bool *)amx__calloc(&w->alloc, track_count ? track_count : 1u, 1);
    if (!s.done)
        return oom(&s, "tracks");
    cJSON *object = cJSON_CreateObject();
    s.samplers = cJSON_CreateArray(), s.channels = cJSON_CreateArray();
    amx_result r = object && s.samplers && s.channels && cJSON_AddStringToObject(object, "name", s.name) ? AMX_OK
                                                                                                      : oom(&s, "object");
    for (uint32_t i = 0; r == AMX_OK && i < amx_animation_track_count(anim); i++)
        r = write_track(&s, i);
    bool empty = cJSON_GetArraySize(s.channels) == 0;
    if (r == AMX_OK && !empty) {
        bool ok = cJSON_AddItemToObject(object, "channels", s.channels);
        s.channels = ok ? NULL : s.channels;
        ok = ok && cJSON_AddItemToObject(object, "samplers", s.samplers);
        s.samplers = ok ? NULL : s.samplers;
        ok = ok && cJSON_AddItemToArray(w->animations, object);
        object = ok ? NULL : object;
        r = ok ? AMX_OK : oom(&s, "object");
        w->report.animations += ok;
        w->report.shifted_animations += ok && s.shift > 0.0f;
    }
    w->report.empty_animations += r == AMX_OK && empty;
    cJSON_Delete(object);
    cJSON_Delete(s.samplers);
    cJSON_Delete(s.channels);
    amx__free(&w->alloc, s.inputs, s.input_capacity * sizeof *s.inputs);
    amx__hash_index_free(&s.by_times, &w->alloc);
    amx__free(&w->alloc, s.done, track_count ? track_count : 1u);
    return r;
}

amx_result amx__gltf_write_animations(amx_gltf_writer *w)
{
    const amx_animation_set *set = amx_asset_animation_set(w->asset);
    amx_result r = AMX_OK;
    for (uint32_t a = 0; r == AMX_OK && a < amx_animation_set_animation_count(set); a++)
        r = write_animation(w, amx_animation_set_animation(set, a));
    return r;
}
