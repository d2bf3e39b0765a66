/* JSON reader of one track (docs/format-json.md): kind, type, flags and keys
 * into temporary arrays, then amx_track_create. */
#include <stdalign.h>
#include <string.h>

#include "io/json/json_internal.h"
#include "track/track_internal.h"

#define TRY(expr)                                                                                            \
    do {                                                                                                     \
        amx_result try_result_ = (expr);                                                                     \
        if (try_result_ != AMX_OK)                                                                           \
            return try_result_;                                                                              \
    } while (0)

static const char *const tcb_names[5] = {"tension", "continuity", "bias", "ease_to", "ease_from"};

/* ---- kind and type ---- */

static amx_result read_kind(amx__json_reader *jr, const cJSON *obj, amx_track_kind *out)
{
    const char *s;
    TRY(amx__json_field_string(jr, obj, "kind", true, &s));
    for (int k = 0; k < AMX_TRACK_KIND_COUNT; k++) {
        if (strcmp(s, amx_track_kind_name((amx_track_kind)k)) == 0) {
            *out = (amx_track_kind)k;
            return AMX_OK;
        }
    }
    return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "unknown kind '%s'", s);
}

static amx_result read_type(amx__json_reader *jr, const cJSON *obj, amx_type *out)
{
    const char *s;
    TRY(amx__json_field_string(jr, obj, "type", true, &s));
    for (int t = 0; t < AMX_TYPE_COUNT; t++) {
        if (strcmp(s, amx_type_name((amx_type)t)) == 0) {
            *out = (amx_type)t;
            return AMX_OK;
        }
    }
    return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "unknown type '%s'", s);
}

/* ---- values ---- */

static amx_result read_rgba(amx__json_reader *jr, const cJSON *item, amx_rgba *out)
{
    int32_t c[4];
    if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) != 4)
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "expected an array of 4 integers in [0, 255]");
    int i = 0;
    for (const cJSON *e = item->child; e; e = e->next, i++) {
        size_t saved = amx__json_path_push(jr, "[%d]", i);
        amx_result r = amx__json_int(jr, e, 0.0, 255.0, &c[i]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    out->r = (uint8_t)c[0], out->g = (uint8_t)c[1], out->b = (uint8_t)c[2], out->a = (uint8_t)c[3];
    return AMX_OK;
}

/* A value of type from item (path naming it). */
static amx_result read_value(amx__json_reader *jr, const cJSON *item, amx_type type, amx_value *out)
{
    float f[4];
    memset(out, 0, sizeof *out);
    out->type = type;
    switch (type) {
    case AMX_TYPE_FLOAT:
        return amx__json_float(jr, item, &out->as.f);
    case AMX_TYPE_VEC3:
        TRY(amx__json_floats(jr, item, f, 3));
        out->as.v3 = amx_vec3_make(f[0], f[1], f[2]);
        return AMX_OK;
    case AMX_TYPE_QUAT:
        TRY(amx__json_floats(jr, item, f, 4));
        out->as.q = amx_quat_make(f[0], f[1], f[2], f[3]);
        return AMX_OK;
    case AMX_TYPE_INT:
        return amx__json_int(jr, item, -2147483648.0, 2147483647.0, &out->as.i);
    case AMX_TYPE_RGBA:
        return read_rgba(jr, item, &out->as.c);
    case AMX_TYPE_BOOL:
        return amx__json_bool(jr, item, &out->as.b);
    case AMX_TYPE_STRING:
        return amx__json_string(jr, item, &out->as.s);
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_OK;
}

static amx_result read_field_value(amx__json_reader *jr, const cJSON *obj, const char *name, amx_type type,
                                   amx_value *out)
{
    const cJSON *item = amx__json_field(obj, name);
    if (!item)
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "missing field '%s'", name);
    size_t saved = amx__json_path_push(jr, ".%s", name);
    amx_result r = read_value(jr, item, type, out);
    amx__json_path_pop(jr, saved);
    return r;
}

/* ---- key arrays ---- */

/* Temporary arrays of a keyed track, in one allocation. */
typedef struct key_arrays {
    amx_allocator alloc;
    void *block;
    size_t size;
    float *times;
    unsigned char *values; /* key_size bytes per key */
    float *in, *out;       /* dim floats per key */
    bool *step;
    amx_tcb *tcb;
} key_arrays;

static bool carve(size_t *at, size_t count, size_t elem, size_t align, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, elem, 0, &bytes) && amx__size_carve(at, bytes, align, start);
}

static bool key_arrays_alloc(key_arrays *k, const amx_allocator *alloc, size_t n, size_t key_size, size_t dim)
{
    size_t at = 0, times, values, in, out, step, tcb;
    memset(k, 0, sizeof *k);
    k->alloc = *alloc;
    if (!carve(&at, n, sizeof(float), alignof(float), &times) ||
        !carve(&at, n, key_size, alignof(max_align_t), &values) ||
        !carve(&at, n * dim, sizeof(float), alignof(float), &in) ||
        !carve(&at, n * dim, sizeof(float), alignof(float), &out) || !carve(&at, n, sizeof(bool), 1, &step) ||
        !carve(&at, n, sizeof(amx_tcb), alignof(amx_tcb), &tcb))
        return false;
    if (at == 0)
        return true; /* no keys: the track create reports it */
    unsigned char *block = (unsigned char *)amx__calloc(alloc, at, alignof(max_align_t));
    if (!block)
        return false;
    k->block = block;
    k->size = at;
    k->times = (float *)(void *)(block + times);
    k->values = block + values;
    k->in = (float *)(void *)(block + in);
    k->out = (float *)(void *)(block + out);
    k->step = (bool *)(void *)(block + step);
    k->tcb = (amx_tcb *)(void *)(block + tcb);
    return true;
}

static void key_arrays_free(key_arrays *k) { amx__free(&k->alloc, k->block, k->size); }

/* ---- keys ---- */

/* What the keys of a track hold, from the fields any key has. */
typedef struct key_shape {
    bool tangents, step, tcb;
} key_shape;

static key_shape shape_of_keys(const cJSON *keys)
{
    key_shape s = {false, false, false};
    for (const cJSON *key = keys->child; key; key = key->next) {
        s.tangents = s.tangents || amx__json_field(key, "in") || amx__json_field(key, "out");
        s.step = s.step || amx__json_field(key, "step");
        for (int i = 0; i < 5; i++)
            s.tcb = s.tcb || amx__json_field(key, tcb_names[i]);
    }
    return s;
}

/* Field names a key of (kind, type) may have. */
static size_t key_field_names(amx_track_kind kind, amx_type type, const char **names)
{
    size_t n = 0;
    names[n++] = "t";
    if (kind == AMX_TRACK_KIND_TCB && type == AMX_TYPE_QUAT) {
        names[n++] = "axis";
        names[n++] = "angle";
    } else {
        names[n++] = "v";
    }
    if (kind == AMX_TRACK_KIND_BEZIER) {
        names[n++] = "in";
        names[n++] = "out";
        names[n++] = "step";
    }
    if (kind == AMX_TRACK_KIND_TCB)
        for (int i = 0; i < 5; i++)
            names[n++] = tcb_names[i];
    return n;
}

/* The value of key k into the arrays: "v", or "axis" + "angle" for TCB quaternions. */
static amx_result read_key_value(amx__json_reader *jr, const cJSON *key, const amx_track_desc *d, size_t key_size,
                                 key_arrays *k, uint32_t index)
{
    unsigned char *dst = k->values + (size_t)index * key_size;
    if (d->kind == AMX_TRACK_KIND_TCB && d->type == AMX_TYPE_QUAT) {
        amx_angle_axis aa;
        float axis[3];
        TRY(amx__json_field_floats(jr, key, "axis", true, axis, 3));
        TRY(amx__json_field_float(jr, key, "angle", true, &aa.angle));
        aa.axis = amx_vec3_make(axis[0], axis[1], axis[2]);
        memcpy(dst, &aa, sizeof aa);
        return AMX_OK;
    }
    amx_value v;
    TRY(read_field_value(jr, key, "v", d->type, &v));
    switch (d->type) {
    case AMX_TYPE_FLOAT: memcpy(dst, &v.as.f, sizeof v.as.f); break;
    case AMX_TYPE_VEC3: memcpy(dst, &v.as.v3, sizeof v.as.v3); break;
    case AMX_TYPE_QUAT: memcpy(dst, &v.as.q, sizeof v.as.q); break;
    case AMX_TYPE_INT: memcpy(dst, &v.as.i, sizeof v.as.i); break;
    case AMX_TYPE_RGBA: memcpy(dst, &v.as.c, sizeof v.as.c); break;
    case AMX_TYPE_BOOL: memcpy(dst, &v.as.b, sizeof v.as.b); break;
    case AMX_TYPE_STRING: memcpy(dst, &v.as.s, sizeof v.as.s); break; /* the text stays in the cJSON tree */
    case AMX_TYPE_COUNT: break;
    }
    return AMX_OK;
}

static amx_result read_key_extras(amx__json_reader *jr, const cJSON *key, const key_shape *s, size_t dim,
                                  key_arrays *k, uint32_t index)
{
    if (s->tangents) {
        TRY(amx__json_field_floats(jr, key, "in", true, k->in + (size_t)index * dim, dim));
        TRY(amx__json_field_floats(jr, key, "out", true, k->out + (size_t)index * dim, dim));
    }
    if (s->step)
        TRY(amx__json_field_bool(jr, key, "step", &k->step[index]));
    if (s->tcb) {
        amx_tcb *p = &k->tcb[index];
        float *fields[5] = {&p->tension, &p->continuity, &p->bias, &p->ease_to, &p->ease_from};
        for (int i = 0; i < 5; i++)
            TRY(amx__json_field_float(jr, key, tcb_names[i], false, fields[i]));
    }
    return AMX_OK;
}

static amx_result read_keys(amx__json_reader *jr, const cJSON *keys, const amx_track_desc *d, const key_shape *s,
                            key_arrays *k)
{
    const char *names[10];
    size_t name_count = key_field_names(d->kind, d->type, names);
    size_t key_size = amx__track_key_size(d->kind, d->type), dim = amx__track_type_dim(d->type);
    uint32_t index = 0;
    for (const cJSON *key = keys->child; key; key = key->next, index++) {
        size_t saved = amx__json_path_push(jr, ".keys[%u]", index);
        amx_result r = amx__json_check_object(jr, key, names, name_count);
        if (r == AMX_OK)
            r = amx__json_field_float(jr, key, "t", true, &k->times[index]);
        if (r == AMX_OK)
            r = read_key_value(jr, key, d, key_size, k, index);
        if (r == AMX_OK)
            r = read_key_extras(jr, key, s, dim, k, index);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

/* Points the desc at the arrays the keys were read into. */
static void point_desc(amx_track_desc *d, const key_shape *s, const key_arrays *k)
{
    d->times = k->times;
    switch (d->type) {
    case AMX_TYPE_FLOAT: d->values.f = (const float *)(void *)k->values; break;
    case AMX_TYPE_VEC3: d->values.v3 = (const amx_vec3 *)(void *)k->values; break;
    case AMX_TYPE_QUAT:
        if (d->kind == AMX_TRACK_KIND_TCB)
            d->values.aa = (const amx_angle_axis *)(void *)k->values;
        else
            d->values.q = (const amx_quat *)(void *)k->values;
        break;
    case AMX_TYPE_INT: d->values.i = (const int32_t *)(void *)k->values; break;
    case AMX_TYPE_RGBA: d->values.c = (const amx_rgba *)(void *)k->values; break;
    case AMX_TYPE_BOOL: d->values.b = (const bool *)(void *)k->values; break;
    case AMX_TYPE_STRING: d->values.s = (const char *const *)(void *)k->values; break;
    case AMX_TYPE_COUNT: break;
    }
    d->in_tangents = s->tangents ? k->in : NULL;
    d->out_tangents = s->tangents ? k->out : NULL;
    d->step = s->step ? k->step : NULL;
    d->tcb = s->tcb ? k->tcb : NULL;
}

static amx_result create_track(amx__json_reader *jr, const amx_track_desc *d, amx_track **out)
{
    amx_error inner = {AMX_OK, ""};
    return amx__json_rethrow(jr, amx_track_create(d, &jr->alloc, out, &inner), &inner);
}

static amx_result read_keyed(amx__json_reader *jr, const cJSON *obj, amx_track_desc *d, amx_track **out)
{
    static const char *const fields[] = {"kind", "type", "loop", "range", "keys"};
    const cJSON *keys;
    float range[2];
    TRY(amx__json_check_object(jr, obj, fields, 5));
    TRY(amx__json_field_bool(jr, obj, "loop", &d->loop));
    d->range_unlocked = amx__json_field(obj, "range") != NULL;
    TRY(amx__json_field_floats(jr, obj, "range", false, range, 2));
    d->range_begin = d->range_unlocked ? range[0] : 0.0f;
    d->range_end = d->range_unlocked ? range[1] : 0.0f;
    TRY(amx__json_field_list(jr, obj, "keys", true, false, &keys, &d->key_count));
    if (d->key_count > AMX_TRACK_MAX_KEYS)
        return amx__json_fail(jr, AMX_ERR_LIMIT, "%u keys (limit %u)", d->key_count, AMX_TRACK_MAX_KEYS);
    key_shape s = shape_of_keys(keys);
    key_arrays k;
    if (!key_arrays_alloc(&k, &jr->alloc, d->key_count, amx__track_key_size(d->kind, d->type),
                          amx__track_type_dim(d->type)))
        return amx__json_fail(jr, AMX_ERR_OUT_OF_MEMORY, "out of memory for %u keys", d->key_count);
    amx_result r = read_keys(jr, keys, d, &s, &k);
    if (r == AMX_OK) {
        point_desc(d, &s, &k);
        r = create_track(jr, d, out);
    }
    key_arrays_free(&k);
    return r;
}

amx_result amx__json_read_track(amx__json_reader *jr, const cJSON *obj, amx_track **out)
{
    static const char *const default_fields[] = {"kind", "type", "value"};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    if (!cJSON_IsObject(obj))
        return amx__json_check_object(jr, obj, NULL, 0);
    TRY(read_kind(jr, obj, &d.kind));
    TRY(read_type(jr, obj, &d.type));
    if (d.kind != AMX_TRACK_KIND_DEFAULT)
        return read_keyed(jr, obj, &d, out);
    TRY(amx__json_check_object(jr, obj, default_fields, 3));
    TRY(read_field_value(jr, obj, "value", d.type, &d.default_value));
    return create_track(jr, &d, out);
}
