/* Validation of a track description: every rule listed at amx_track_create,
 * each with its own result code and a message naming the key. */
#include <math.h>

#include "track_internal.h"

uint32_t amx__track_type_dim(amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
        return 1;
    case AMX_TYPE_VEC3:
        return 3;
    case AMX_TYPE_QUAT:
    case AMX_TYPE_RGBA:
        return 4;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return 0;
}

bool amx__track_kind_interpolates(amx_track_kind kind)
{
    return kind == AMX_TRACK_KIND_LINEAR || kind == AMX_TRACK_KIND_BEZIER || kind == AMX_TRACK_KIND_TCB;
}

static const char *kind_text(amx_track_kind kind)
{
    const char *name = amx_track_kind_name(kind);
    return name ? name : "?";
}

static const char *type_text(amx_type type)
{
    const char *name = amx_type_name(type);
    return name ? name : "?";
}

static amx_result check_kind_and_type(const amx_track_desc *d, amx_error *err)
{
    if ((unsigned)d->kind >= AMX_TRACK_KIND_COUNT)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "invalid track kind %d", (int)d->kind);
    if ((unsigned)d->type >= AMX_TYPE_COUNT)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "invalid value type %d", (int)d->type);
    if (amx__track_kind_interpolates(d->kind) && amx__track_type_dim(d->type) == 0)
        return amx__fail(err, AMX_ERR_UNSUPPORTED, "%s tracks do not support type %s", kind_text(d->kind),
                         type_text(d->type));
    return AMX_OK;
}

static bool quat_finite(amx_quat q) { return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w); }

static bool quat_zero(amx_quat q) { return q.x == 0.0f && q.y == 0.0f && q.z == 0.0f && q.w == 0.0f; }

static bool vec3_finite(amx_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static amx_result check_default(const amx_track_desc *d, amx_error *err)
{
    const amx_value *v = &d->default_value;
    if (d->key_count != 0)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "default track with %u keys (takes none)", d->key_count);
    if (v->type != d->type)
        return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "default value of type %s in a %s track", type_text(v->type),
                         type_text(d->type));
    switch (v->type) {
    case AMX_TYPE_FLOAT:
        return isfinite(v->as.f) ? AMX_OK : amx__fail(err, AMX_ERR_NON_FINITE, "default value is not finite");
    case AMX_TYPE_VEC3:
        return vec3_finite(v->as.v3) ? AMX_OK : amx__fail(err, AMX_ERR_NON_FINITE, "default value is not finite");
    case AMX_TYPE_QUAT:
        if (!quat_finite(v->as.q))
            return amx__fail(err, AMX_ERR_NON_FINITE, "default value is not finite");
        return quat_zero(v->as.q) ? amx__fail(err, AMX_ERR_VALUE_RANGE, "default quaternion is zero") : AMX_OK;
    case AMX_TYPE_STRING:
        return v->as.s ? AMX_OK : amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "default string is NULL");
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
    case AMX_TYPE_BOOL:
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_OK;
}

static amx_result check_times(const amx_track_desc *d, amx_error *err)
{
    for (uint32_t k = 0; k < d->key_count; k++) {
        float t = d->times[k];
        if (!isfinite(t))
            return amx__fail(err, AMX_ERR_NON_FINITE, "key time is not finite at key %u", k);
        if (k > 0 && !(t > d->times[k - 1]))
            return amx__fail(err, AMX_ERR_KEYS_NOT_INCREASING,
                             "key times not strictly increasing at key %u (%.9g after %.9g)", k, (double)t,
                             (double)d->times[k - 1]);
    }
    return AMX_OK;
}

static amx_result check_int_key(const amx_track_desc *d, uint32_t k, amx_error *err)
{
    int32_t v = d->values.i[k];
    if (amx__track_kind_interpolates(d->kind) && (v > AMX__TRACK_INT_LIMIT || v < -AMX__TRACK_INT_LIMIT))
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "int key %d beyond +-2^24 in a %s track at key %u", (int)v,
                         kind_text(d->kind), k);
    return AMX_OK;
}

static amx_result check_angle_axis_key(const amx_track_desc *d, uint32_t k, amx_error *err)
{
    amx_angle_axis aa = d->values.aa[k];
    if (!vec3_finite(aa.axis) || !isfinite(aa.angle))
        return amx__fail(err, AMX_ERR_NON_FINITE, "angle-axis key is not finite at key %u", k);
    if (aa.axis.x == 0.0f && aa.axis.y == 0.0f && aa.axis.z == 0.0f && aa.angle != 0.0f)
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "zero rotation axis with a nonzero angle at key %u", k);
    return AMX_OK;
}

static amx_result check_quat_key(const amx_track_desc *d, uint32_t k, amx_error *err)
{
    amx_quat q = d->values.q[k];
    if (!quat_finite(q))
        return amx__fail(err, AMX_ERR_NON_FINITE, "quaternion key is not finite at key %u", k);
    if (quat_zero(q))
        return amx__fail(err, AMX_ERR_VALUE_RANGE, "zero quaternion at key %u", k);
    return AMX_OK;
}

static amx_result check_key(const amx_track_desc *d, uint32_t k, amx_error *err)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT:
        return isfinite(d->values.f[k]) ? AMX_OK
                                        : amx__fail(err, AMX_ERR_NON_FINITE, "key value is not finite at key %u", k);
    case AMX_TYPE_VEC3:
        return vec3_finite(d->values.v3[k])
                   ? AMX_OK
                   : amx__fail(err, AMX_ERR_NON_FINITE, "key value is not finite at key %u", k);
    case AMX_TYPE_QUAT:
        return d->kind == AMX_TRACK_KIND_TCB ? check_angle_axis_key(d, k, err) : check_quat_key(d, k, err);
    case AMX_TYPE_INT:
        return check_int_key(d, k, err);
    case AMX_TYPE_STRING:
        return d->values.s[k] ? AMX_OK : amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "NULL string at key %u", k);
    case AMX_TYPE_RGBA:
    case AMX_TYPE_BOOL:
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_OK;
}

static amx_result check_values(const amx_track_desc *d, amx_error *err)
{
    for (uint32_t k = 0; k < d->key_count; k++) {
        amx_result r = check_key(d, k, err);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

static amx_result check_tangent_array(const amx_track_desc *d, const float *tan, const char *which, amx_error *err)
{
    uint32_t dim = amx__track_type_dim(d->type);
    for (uint32_t k = 0; k < d->key_count; k++)
        if (!amx__all_finite(tan + (size_t)k * dim, dim))
            return amx__fail(err, AMX_ERR_NON_FINITE, "%s tangent is not finite at key %u", which, k);
    return AMX_OK;
}

static amx_result check_bezier(const amx_track_desc *d, amx_error *err)
{
    bool has_in = d->in_tangents != NULL, has_out = d->out_tangents != NULL;
    if (d->type == AMX_TYPE_QUAT && !has_in && !has_out)
        return AMX_OK; /* smooth quaternion Bezier */
    if (!has_in || !has_out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "bezier %s track without %s tangents", type_text(d->type),
                         has_in ? "out" : "in");
    amx_result r = check_tangent_array(d, d->in_tangents, "in", err);
    return r != AMX_OK ? r : check_tangent_array(d, d->out_tangents, "out", err);
}

static amx_result check_tcb(const amx_track_desc *d, amx_error *err)
{
    if (!d->tcb)
        return AMX_OK;
    for (uint32_t k = 0; k < d->key_count; k++) {
        const amx_tcb *p = &d->tcb[k];
        float all[5] = {p->tension, p->continuity, p->bias, p->ease_to, p->ease_from};
        if (!amx__all_finite(all, 5))
            return amx__fail(err, AMX_ERR_NON_FINITE, "TCB parameter is not finite at key %u", k);
        if (p->ease_to < 0.0f || p->ease_to > 1.0f || p->ease_from < 0.0f || p->ease_from > 1.0f)
            return amx__fail(err, AMX_ERR_VALUE_RANGE, "TCB ease outside [0, 1] at key %u", k);
    }
    return AMX_OK;
}

static amx_result check_range(const amx_track_desc *d, amx_error *err)
{
    float first = d->times[0], last = d->times[d->key_count - 1];
    if (!isfinite(last - first)) /* segment durations are floats */
        return amx__fail(err, AMX_ERR_INVALID_RANGE, "key span [%.9g, %.9g] overflows a float", (double)first,
                         (double)last);
    if (!d->range_unlocked)
        return AMX_OK;
    float b = d->range_begin, e = d->range_end;
    if (!isfinite(b) || !isfinite(e))
        return amx__fail(err, AMX_ERR_NON_FINITE, "range bound is not finite");
    if (!(b < e))
        return amx__fail(err, AMX_ERR_INVALID_RANGE, "empty range [%.9g, %.9g]", (double)b, (double)e);
    if (first < b || last > e)
        return amx__fail(err, AMX_ERR_INVALID_RANGE, "range [%.9g, %.9g] does not contain the keys [%.9g, %.9g]",
                         (double)b, (double)e, (double)first, (double)last);
    if (!isfinite(e - b))
        return amx__fail(err, AMX_ERR_INVALID_RANGE, "range [%.9g, %.9g] overflows a float", (double)b, (double)e);
    return AMX_OK;
}

static amx_result check_keyed(const amx_track_desc *d, amx_error *err)
{
    if (d->key_count == 0)
        return amx__fail(err, AMX_ERR_NO_KEYS, "%s track without keys", kind_text(d->kind));
    if (d->key_count > AMX_TRACK_MAX_KEYS)
        return amx__fail(err, AMX_ERR_LIMIT, "%u keys (limit %u)", d->key_count, AMX_TRACK_MAX_KEYS);
    if (!d->times || !d->values.f)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "NULL key %s array", d->times ? "value" : "time");
    amx_result r = check_times(d, err);
    if (r == AMX_OK)
        r = check_values(d, err);
    if (r == AMX_OK && d->kind == AMX_TRACK_KIND_BEZIER)
        r = check_bezier(d, err);
    if (r == AMX_OK && d->kind == AMX_TRACK_KIND_TCB)
        r = check_tcb(d, err);
    if (r == AMX_OK)
        r = check_range(d, err);
    return r;
}

amx_result amx__track_validate(const amx_track_desc *d, amx_error *err)
{
    amx_result r = check_kind_and_type(d, err);
    if (r != AMX_OK)
        return r;
    return d->kind == AMX_TRACK_KIND_DEFAULT ? check_default(d, err) : check_keyed(d, err);
}
