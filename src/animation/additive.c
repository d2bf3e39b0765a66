/* amx_additive_animation: every track of the source mapped to its delta from
 * the reference value (rules in animix/additive.h). Like retarget_track.c,
 * the map is applied to keys, tangents, TCB keys and default values and the
 * track is rebuilt with the source's other fields, so the delta track is the
 * map of the source track at every time. */
#include <math.h>
#include <string.h>

#include "animation/additive_internal.h"
#include "internal.h"

#define NAME_SUFFIX "_additive"

amx_delta_op amx_delta_op_of(const char *channel_name, amx_type type)
{
    static const char scale[] = "scale";
    const size_t ls = sizeof scale - 1u;
    if (type != AMX_TYPE_VEC3 || !channel_name)
        return AMX_DELTA_OP_ADD;
    size_t n = strlen(channel_name);
    if (n < ls || strcmp(channel_name + n - ls, scale) != 0)
        return AMX_DELTA_OP_ADD;
    return (n == ls || channel_name[n - ls - 1u] == '.') ? AMX_DELTA_OP_MULTIPLY : AMX_DELTA_OP_ADD;
}

/* ---- one track's map ---- */

/* The delta of one channel: the reference value r and the operation. */
typedef struct delta_map {
    const char *name; /* the track's, for messages */
    amx_value ref;
    amx_delta_op op;  /* ADD or MULTIPLY (vec3 only) */
    amx_quat conj;    /* quaternions: conj(normalise(r)) */
} delta_map;

static amx_result map_int(const delta_map *m, int32_t v, uint32_t k, int32_t *out, amx_error *err)
{
    int64_t d = (int64_t)v - (int64_t)m->ref.as.i;
    if (d < INT32_MIN || d > INT32_MAX)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "track '%s': key %u: int delta %lld does not fit an int32",
                         m->name, (unsigned)k, (long long)d);
    *out = (int32_t)d;
    return AMX_OK;
}

static amx_result map_channel(const delta_map *m, uint8_t v, uint8_t r, uint32_t k, uint8_t *out, amx_error *err)
{
    int d = (int)v - (int)r;
    if (d < -AMX__ADDITIVE_RGBA_BIAS || d > 255 - AMX__ADDITIVE_RGBA_BIAS)
        return amx__fail(err, AMX_ERR_VALUE_RANGE,
                         "track '%s': key %u: rgba delta %d outside [-128, 127] (choose a closer reference)",
                         m->name, (unsigned)k, d);
    *out = (uint8_t)(d + AMX__ADDITIVE_RGBA_BIAS);
    return AMX_OK;
}

static amx_result map_rgba(const delta_map *m, amx_rgba v, uint32_t k, amx_rgba *out, amx_error *err)
{
    const amx_rgba r = m->ref.as.c;
    amx_rgba d;
    amx_result res = map_channel(m, v.r, r.r, k, &d.r, err);
    if (res == AMX_OK)
        res = map_channel(m, v.g, r.g, k, &d.g, err);
    if (res == AMX_OK)
        res = map_channel(m, v.b, r.b, k, &d.b, err);
    if (res == AMX_OK)
        res = map_channel(m, v.a, r.a, k, &d.a, err);
    if (res == AMX_OK)
        *out = d;
    return res;
}

static amx_vec3 map_vec3(const delta_map *m, amx_vec3 v)
{
    const amx_vec3 r = m->ref.as.v3;
    if (m->op == AMX_DELTA_OP_MULTIPLY)
        return amx_vec3_make(v.x / r.x, v.y / r.y, v.z / r.z);
    return amx_vec3_sub(v, r);
}

static amx_quat map_quat(const delta_map *m, amx_quat q) { return amx_quat_mul(m->conj, q); }

/* TCB quaternion keys (world axes: Q_k = Rot(axis_k, angle_k) Q_(k-1)), so
 * c Q_k = Rot(c axis_k, angle_k) (c Q_(k-1)): key 0 becomes the angle-axis of
 * c Q_0, later keys keep their angle (turns included) about the turned axis. */
static amx_angle_axis map_tcb_key(const delta_map *m, const amx_angle_axis *key, uint32_t k)
{
    amx_angle_axis out;
    if (k == 0) {
        amx_quat q = map_quat(m, amx_quat_from_angle_axis(key->axis, key->angle));
        amx_quat_to_angle_axis(q, &out.axis, &out.angle);
    } else {
        out.axis = amx_quat_rotate(m->conj, key->axis);
        out.angle = key->angle;
    }
    return out;
}

/* One value (a key or a default value) of the desc's type mapped in place. */
static amx_result map_value(const delta_map *m, amx_value *v, uint32_t k, amx_error *err)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: v->as.f -= m->ref.as.f; return AMX_OK;
    case AMX_TYPE_VEC3: v->as.v3 = map_vec3(m, v->as.v3); return AMX_OK;
    case AMX_TYPE_QUAT: v->as.q = map_quat(m, v->as.q); return AMX_OK;
    case AMX_TYPE_INT: return map_int(m, v->as.i, k, &v->as.i, err);
    case AMX_TYPE_RGBA: return map_rgba(m, v->as.c, k, &v->as.c, err);
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return AMX_OK;
}

/* ---- keys and tangents ---- */

/* Temporary arrays of the mapped keys and tangents. */
typedef struct scratch {
    const amx_allocator *allocator;
    void *block;
    size_t size;
} scratch;

static size_t key_size(const amx_track_desc *d)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT: return sizeof(float);
    case AMX_TYPE_VEC3: return sizeof(amx_vec3);
    case AMX_TYPE_QUAT: return d->kind == AMX_TRACK_KIND_TCB ? sizeof(amx_angle_axis) : sizeof(amx_quat);
    case AMX_TYPE_INT: return sizeof(int32_t);
    case AMX_TYPE_RGBA: return sizeof(amx_rgba);
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0;
}

static uint32_t type_dim(amx_type type)
{
    return type == AMX_TYPE_VEC3 ? 3u : type == AMX_TYPE_QUAT || type == AMX_TYPE_RGBA ? 4u : 1u;
}

/* Tangents change with the map only for scale ratios and quaternions. */
static bool maps_tangents(const delta_map *m, const amx_track_desc *d)
{
    return d->in_tangents && (d->type == AMX_TYPE_QUAT || m->op == AMX_DELTA_OP_MULTIPLY);
}

static amx_result scratch_alloc(scratch *s, const delta_map *m, const amx_track_desc *d)
{
    size_t keys, total;
    size_t tangent_bytes = maps_tangents(m, d) ? type_dim(d->type) * sizeof(float) : 0u;
    if (!amx__size_mad(d->key_count, key_size(d), 0, &keys) ||
        !amx__size_mad((size_t)d->key_count * 2u, tangent_bytes, keys, &total))
        return AMX_ERR_OUT_OF_MEMORY;
    s->size = total;
    s->block = amx__alloc(s->allocator, total, _Alignof(max_align_t));
    return s->block ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
}

static void scratch_free(scratch *s)
{
    if (s->block)
        amx__free(s->allocator, s->block, s->size);
}

/* Key k of d as a value of the track's type (not for TCB quaternions). */
static amx_value key_value(const amx_track_desc *d, uint32_t k)
{
    amx_value v;
    memset(&v, 0, sizeof v); /* bool and string keys are not read here: a zero value */
    v.type = d->type;
    switch (d->type) {
    case AMX_TYPE_FLOAT: v.as.f = d->values.f[k]; break;
    case AMX_TYPE_VEC3: v.as.v3 = d->values.v3[k]; break;
    case AMX_TYPE_QUAT: v.as.q = d->values.q[k]; break;
    case AMX_TYPE_INT: v.as.i = d->values.i[k]; break;
    case AMX_TYPE_RGBA: v.as.c = d->values.c[k]; break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return v;
}

static void store_key(void *keys, const amx_value *v, uint32_t k)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: ((float *)keys)[k] = v->as.f; break;
    case AMX_TYPE_VEC3: ((amx_vec3 *)keys)[k] = v->as.v3; break;
    case AMX_TYPE_QUAT: ((amx_quat *)keys)[k] = v->as.q; break;
    case AMX_TYPE_INT: ((int32_t *)keys)[k] = v->as.i; break;
    case AMX_TYPE_RGBA: ((amx_rgba *)keys)[k] = v->as.c; break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
}

/* Points the desc's values (the member of its type) at keys. */
static void point_keys(amx_track_desc *d, const void *keys)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT: d->values.f = (const float *)keys; break;
    case AMX_TYPE_VEC3: d->values.v3 = (const amx_vec3 *)keys; break;
    case AMX_TYPE_QUAT: d->values.q = (const amx_quat *)keys; break;
    case AMX_TYPE_INT: d->values.i = (const int32_t *)keys; break;
    case AMX_TYPE_RGBA: d->values.c = (const amx_rgba *)keys; break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
}

/* Maps every key of d into keys and points d at them. */
static amx_result map_keys(const delta_map *m, amx_track_desc *d, void *keys, amx_error *err)
{
    if (d->type == AMX_TYPE_QUAT && d->kind == AMX_TRACK_KIND_TCB) {
        amx_angle_axis *aa = (amx_angle_axis *)keys;
        for (uint32_t k = 0; k < d->key_count; k++)
            aa[k] = map_tcb_key(m, &d->values.aa[k], k);
        d->values.aa = aa;
        return AMX_OK;
    }
    for (uint32_t k = 0; k < d->key_count; k++) {
        amx_value v = key_value(d, k);
        amx_result r = map_value(m, &v, k, err);
        if (r != AMX_OK)
            return r;
        store_key(keys, &v, k);
    }
    point_keys(d, keys);
    return AMX_OK;
}

/* One tangent (dim floats): a derivative, so only the linear part of the map. */
static void map_tangent(const delta_map *m, amx_type type, const float *in, float *out)
{
    if (type == AMX_TYPE_QUAT) {
        amx_quat q = map_quat(m, amx_quat_make(in[0], in[1], in[2], in[3]));
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    } else {
        const amx_vec3 r = m->ref.as.v3;
        out[0] = in[0] / r.x, out[1] = in[1] / r.y, out[2] = in[2] / r.z;
    }
}

static void map_tangents(const delta_map *m, amx_track_desc *d, float *tan)
{
    if (!maps_tangents(m, d))
        return;
    uint32_t dim = type_dim(d->type);
    size_t n = (size_t)d->key_count * dim;
    for (size_t i = 0; i < n; i += dim) {
        map_tangent(m, d->type, d->in_tangents + i, tan + i);
        map_tangent(m, d->type, d->out_tangents + i, tan + n + i);
    }
    d->in_tangents = tan;
    d->out_tangents = tan + n;
}

/* The delta track of src. */
static amx_result delta_track(const delta_map *m, const amx_track *src, const amx_allocator *allocator,
                              amx_track **out, amx_error *err)
{
    amx_track_desc d;
    amx_track_get_desc(src, &d);
    if (d.type == AMX_TYPE_BOOL || d.type == AMX_TYPE_STRING)
        return amx_track_create(&d, allocator, out, err);
    if (d.kind == AMX_TRACK_KIND_DEFAULT) {
        amx_result r = map_value(m, &d.default_value, 0, err);
        return r == AMX_OK ? amx_track_create(&d, allocator, out, err) : r;
    }
    scratch s = {allocator, NULL, 0};
    amx_result r = scratch_alloc(&s, m, &d);
    if (r != AMX_OK)
        return amx__fail(err, r, "track '%s': cannot allocate the delta keys", m->name);
    r = map_keys(m, &d, s.block, err);
    if (r == AMX_OK) {
        map_tangents(m, &d, (float *)(void *)((unsigned char *)s.block + (size_t)d.key_count * key_size(&d)));
        r = amx_track_create(&d, allocator, out, err);
    }
    scratch_free(&s);
    return r;
}

/* ---- the reference ---- */

static bool listed(const amx_additive_desc *desc, const char *name)
{
    for (uint32_t i = 0; i < desc->multiplicative_count; i++)
        if (strcmp(desc->multiplicative[i], name) == 0)
            return true;
    return false;
}

/* The map of source track `name` of type `type`: reference value, operation. */
static amx_result plan_map(const amx_additive_desc *desc, const amx_animation *ref, float time, const char *name,
                           amx_type type, delta_map *m, amx_error *err)
{
    uint32_t index;
    m->name = name;
    if (amx_animation_find_track(ref, name, &index) != AMX_OK)
        return amx__fail(err, AMX_ERR_NOT_FOUND, "track '%s': the reference animation '%s' has no such track", name,
                         amx_animation_name(ref));
    const amx_track *rt = amx_animation_track(ref, index);
    if (amx_track_get_type(rt) != type)
        return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "track '%s': reference track of type %s, source of type %s",
                         name, amx_type_name(amx_track_get_type(rt)), amx_type_name(type));
    amx_result r = amx_track_eval(rt, time, NULL, &m->ref);
    if (r != AMX_OK)
        return amx__fail(err, r, "track '%s': cannot evaluate the reference", name);
    m->op = listed(desc, name) ? AMX_DELTA_OP_MULTIPLY : amx_delta_op_of(name, type);
    if (type == AMX_TYPE_QUAT)
        m->conj = amx_quat_conjugate(amx_quat_normalize(m->ref.as.q));
    if (m->op == AMX_DELTA_OP_MULTIPLY) {
        const amx_vec3 s = m->ref.as.v3;
        if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f)
            return amx__fail(err, AMX_ERR_VALUE_RANGE,
                             "track '%s': reference scale (%g, %g, %g) has a zero component (no ratio)", name,
                             (double)s.x, (double)s.y, (double)s.z);
    }
    return AMX_OK;
}

/* ---- the output ---- */

typedef struct output {
    const amx_allocator *allocator;
    void *block;
    size_t block_size;
    amx_track **tracks;       /* [capacity] */
    const char **names;       /* [capacity], the source's names */
    char *name;               /* the default animation name, or NULL */
    size_t name_size;
    uint32_t count;
} output;

static amx_result output_alloc(output *o, const amx_allocator *allocator, const amx_additive_desc *desc)
{
    size_t n = amx_animation_track_count(desc->source), offset = 0, bytes, at_tracks, at_names, at_name = 0;
    const char *src_name = amx_animation_name(desc->source);
    memset(o, 0, sizeof *o);
    o->allocator = allocator;
    o->name_size = desc->name ? 0u : strlen(src_name) + sizeof NAME_SUFFIX;
    bool ok = amx__size_mad(n, sizeof(amx_track *), 0, &bytes) &&
              amx__size_carve(&offset, bytes, _Alignof(amx_track *), &at_tracks) &&
              amx__size_mad(n, sizeof(char *), 0, &bytes) &&
              amx__size_carve(&offset, bytes, _Alignof(char *), &at_names) &&
              amx__size_carve(&offset, o->name_size, 1, &at_name);
    unsigned char *block = ok ? (unsigned char *)amx__alloc(allocator, offset > 0 ? offset : 1u,
                                                           _Alignof(max_align_t))
                              : NULL;
    if (!block)
        return AMX_ERR_OUT_OF_MEMORY;
    o->block = block;
    o->block_size = offset > 0 ? offset : 1u;
    o->tracks = (amx_track **)(void *)(block + at_tracks);
    o->names = (const char **)(void *)(block + at_names);
    if (!desc->name) {
        o->name = (char *)(block + at_name);
        memcpy(o->name, src_name, o->name_size - sizeof NAME_SUFFIX);
        memcpy(o->name + o->name_size - sizeof NAME_SUFFIX, NAME_SUFFIX, sizeof NAME_SUFFIX);
    }
    return AMX_OK;
}

/* Frees the block and (unless given away) the tracks. */
static void output_free(output *o, bool free_tracks)
{
    if (free_tracks)
        for (uint32_t i = 0; i < o->count; i++)
            amx_track_free(o->tracks[i]);
    if (o->block)
        amx__free(o->allocator, o->block, o->block_size);
}

static amx_result convert_track(const amx_additive_desc *desc, const amx_animation *ref, float time, output *o,
                                uint32_t index, amx_error *err)
{
    const char *name = amx_animation_track_name(desc->source, index);
    const amx_track *src = amx_animation_track(desc->source, index);
    amx_type type = amx_track_get_type(src);
    delta_map m;
    memset(&m, 0, sizeof m);
    m.name = name;
    m.op = AMX_DELTA_OP_ADD;
    if (type != AMX_TYPE_BOOL && type != AMX_TYPE_STRING) {
        amx_result r = plan_map(desc, ref, time, name, type, &m, err);
        if (r != AMX_OK)
            return r;
    }
    amx_result r = delta_track(&m, src, o->allocator, &o->tracks[o->count], err);
    if (r != AMX_OK)
        return r;
    o->names[o->count++] = name;
    return AMX_OK;
}

static amx_result build_animation(const amx_additive_desc *desc, output *o, amx_animation **out, amx_error *err)
{
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = desc->name ? desc->name : o->name;
    ad.track_names = o->names;
    ad.tracks = o->tracks;
    ad.track_count = o->count;
    ad.has_min_end_time = amx_animation_min_end_time(desc->source, &ad.min_end_time);
    return amx_animation_create(&ad, o->allocator, out, err);
}

/* ---- entry point ---- */

static amx_result check_desc(const amx_additive_desc *desc, amx_error *err)
{
    if (desc->multiplicative_count > 0 && !desc->multiplicative)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "additive: NULL multiplicative list with a count");
    for (uint32_t i = 0; i < desc->multiplicative_count; i++) {
        uint32_t index;
        const char *name = desc->multiplicative[i];
        if (!name)
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "additive: multiplicative name %u is NULL", (unsigned)i);
        if (amx_animation_find_track(desc->source, name, &index) != AMX_OK)
            continue;
        amx_type type = amx_track_get_type(amx_animation_track(desc->source, index));
        if (type != AMX_TYPE_VEC3)
            return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "track '%s': listed as multiplicative but of type %s", name,
                             amx_type_name(type));
    }
    if (desc->has_reference_time && !isfinite(desc->reference_time))
        return amx__fail(err, AMX_ERR_NON_FINITE, "additive: reference_time is not finite");
    return AMX_OK;
}

amx_result amx_additive_animation(const amx_additive_desc *desc, const amx_allocator *allocator,
                                  amx_animation **out, amx_error *err)
{
    amx_allocator alloc;
    if (!desc || !desc->source || !out || !amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "additive: NULL desc, source or out, or a half-set allocator");
    amx_result r = check_desc(desc, err);
    if (r != AMX_OK)
        return r;
    const amx_animation *ref = desc->reference ? desc->reference : desc->source;
    float time = desc->has_reference_time ? desc->reference_time : amx_animation_begin(ref);
    output o;
    r = output_alloc(&o, &alloc, desc);
    if (r != AMX_OK)
        return amx__fail(err, r, "additive: cannot allocate the track list");
    uint32_t n = amx_animation_track_count(desc->source);
    for (uint32_t i = 0; r == AMX_OK && i < n; i++)
        r = convert_track(desc, ref, time, &o, i, err);
    if (r == AMX_OK)
        r = build_animation(desc, &o, out, err);
    output_free(&o, r != AMX_OK);
    return r;
}
