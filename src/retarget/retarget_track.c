/* One track through a value map: keys, Bezier tangents, TCB angle-axis keys
 * and default values are mapped, every other field is kept, and the track is
 * rebuilt. q -> A q B and v -> c + M v commute with every interpolation, so
 * the new track is the map of the old one at every time (retarget.h). */
#include <string.h>

#include "retarget/retarget_internal.h"

/* ---- value maps ---- */

static amx_quat map_quat(const amx__quat_map *m, amx_quat q)
{
    return amx_quat_mul(m->left, amx_quat_mul(q, m->right));
}

/* Quaternion tangents are 4-vectors of derivatives: the same linear map. */
static void map_quat_floats(const amx__quat_map *m, const float *in, float *out)
{
    amx_quat q = map_quat(m, amx_quat_make(in[0], in[1], in[2], in[3]));
    out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
}

static amx_vec3 map_direction(const amx__vec3_map *m, amx_vec3 d)
{
    return amx_vec3_scale(amx_quat_rotate(m->rot, d), m->scale);
}

static amx_vec3 map_point(const amx__vec3_map *m, amx_vec3 v) { return amx_vec3_add(m->offset, map_direction(m, v)); }

static void map_vec3_floats(const amx__vec3_map *m, const float *in, float *out)
{
    amx_vec3 d = map_direction(m, amx_vec3_make(in[0], in[1], in[2]));
    out[0] = d.x, out[1] = d.y, out[2] = d.z;
}

/* TCB quaternion keys: Q_0 = Rot(axis_0, angle_0), Q_k = Rot(axis_k, angle_k) Q_(k-1)
 * with world axes, so A Q_k B = Rot(A axis_k, angle_k) (A Q_(k-1) B): key 0
 * becomes the angle-axis of A Q_0 B, later keys keep their angle (turns
 * included) about the turned axis. */
static amx_angle_axis map_tcb_key(const amx__quat_map *m, const amx_angle_axis *key, uint32_t k)
{
    amx_angle_axis out;
    if (k == 0) {
        amx_quat q = map_quat(m, amx_quat_from_angle_axis(key->axis, key->angle));
        amx_quat_to_angle_axis(q, &out.axis, &out.angle);
    } else {
        out.axis = amx_quat_rotate(m->left, key->axis);
        out.angle = key->angle;
    }
    return out;
}

/* ---- scratch for the mapped arrays ---- */

typedef struct scratch {
    const amx_allocator *allocator;
    void *block;
    size_t size;
} scratch;

/* Room for count values of value_size bytes and, with tangents, 2 * count * dim floats. */
static amx_result scratch_alloc(scratch *s, uint32_t count, size_t value_size, bool tangents, uint32_t dim)
{
    size_t values, floats;
    if (!amx__size_mad(count, value_size, 0, &values) ||
        !amx__size_mad((size_t)count * 2u, tangents ? dim * sizeof(float) : 0u, values, &floats))
        return AMX_ERR_OUT_OF_MEMORY;
    s->size = floats;
    s->block = amx__alloc(s->allocator, s->size, _Alignof(max_align_t));
    return s->block ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
}

static void scratch_free(scratch *s)
{
    if (s->block)
        amx__free(s->allocator, s->block, s->size);
}

/* Bezier tangents (in and out) mapped by f, dim floats per key, into tan[2 n dim]. */
static void map_tangents(amx_track_desc *d, uint32_t dim, float *tan,
                         void (*f)(const void *map, const float *in, float *out), const void *map)
{
    if (!d->in_tangents)
        return;
    size_t n = (size_t)d->key_count * dim;
    for (size_t i = 0; i < n; i += dim) {
        f(map, d->in_tangents + i, tan + i);
        f(map, d->out_tangents + i, tan + n + i);
    }
    d->in_tangents = tan;
    d->out_tangents = tan + n;
}

static void quat_tangent_fn(const void *map, const float *in, float *out)
{
    map_quat_floats((const amx__quat_map *)map, in, out);
}

static void vec3_tangent_fn(const void *map, const float *in, float *out)
{
    map_vec3_floats((const amx__vec3_map *)map, in, out);
}

/* ---- tracks ---- */

amx_result amx__retarget_track_quat(const amx_track *src, const amx__quat_map *map, const amx_allocator *allocator,
                                    amx_track **out, amx_error *err)
{
    amx_track_desc d;
    amx_track_get_desc(src, &d);
    if (d.kind == AMX_TRACK_KIND_DEFAULT) {
        d.default_value.as.q = map_quat(map, d.default_value.as.q);
        return amx_track_create(&d, allocator, out, err);
    }
    bool tcb = d.kind == AMX_TRACK_KIND_TCB;
    scratch s = {allocator, NULL, 0};
    size_t value_size = tcb ? sizeof(amx_angle_axis) : sizeof(amx_quat);
    amx_result r = scratch_alloc(&s, d.key_count, value_size, d.in_tangents != NULL, 4u);
    if (r != AMX_OK)
        return amx__fail(err, r, "retarget: cannot allocate the keys of a track");
    float *tan = (float *)((unsigned char *)s.block + (size_t)d.key_count * value_size);
    if (tcb) {
        amx_angle_axis *keys = (amx_angle_axis *)s.block;
        for (uint32_t k = 0; k < d.key_count; k++)
            keys[k] = map_tcb_key(map, &d.values.aa[k], k);
        d.values.aa = keys;
    } else {
        amx_quat *keys = (amx_quat *)s.block;
        for (uint32_t k = 0; k < d.key_count; k++)
            keys[k] = map_quat(map, d.values.q[k]);
        d.values.q = keys;
        map_tangents(&d, 4u, tan, quat_tangent_fn, map);
    }
    r = amx_track_create(&d, allocator, out, err);
    scratch_free(&s);
    return r;
}

amx_result amx__retarget_track_vec3(const amx_track *src, const amx__vec3_map *map, const amx_allocator *allocator,
                                    amx_track **out, amx_error *err)
{
    amx_track_desc d;
    amx_track_get_desc(src, &d);
    if (d.kind == AMX_TRACK_KIND_DEFAULT) {
        d.default_value.as.v3 = map_point(map, d.default_value.as.v3);
        return amx_track_create(&d, allocator, out, err);
    }
    scratch s = {allocator, NULL, 0};
    amx_result r = scratch_alloc(&s, d.key_count, sizeof(amx_vec3), d.in_tangents != NULL, 3u);
    if (r != AMX_OK)
        return amx__fail(err, r, "retarget: cannot allocate the keys of a track");
    amx_vec3 *keys = (amx_vec3 *)s.block;
    for (uint32_t k = 0; k < d.key_count; k++)
        keys[k] = map_point(map, d.values.v3[k]);
    d.values.v3 = keys;
    map_tangents(&d, 3u, (float *)((unsigned char *)s.block + (size_t)d.key_count * sizeof(amx_vec3)),
                 vec3_tangent_fn, map);
    r = amx_track_create(&d, allocator, out, err);
    scratch_free(&s);
    return r;
}

amx_result amx__retarget_track_copy(const amx_track *src, const amx_allocator *allocator, amx_track **out,
                                    amx_error *err)
{
    amx_track_desc d;
    amx_track_get_desc(src, &d);
    return amx_track_create(&d, allocator, out, err);
}
