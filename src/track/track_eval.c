/* Track evaluation: loop wrapping, segment lookup (cursor, then binary
 * search), and the per-kind interpolation dispatch. Never allocates. */
#include <math.h>

#include "kernel/kernel_segment.h"
#include "track_internal.h"

/* w wrapped into the loop interval [first key, first key + period), computed in
 * double; the first key time when rounding leaves the result outside. */
static double wrap_time(const amx_track *t, double w)
{
    double start = (double)t->times[0], end = start + t->period;
    if (w >= start && w < end)
        return w;
    double r = w - floor((w - start) / t->period) * t->period;
    return r >= start && r < end ? r : start;
}

static amx__segment hold_segment(uint32_t k)
{
    amx__segment seg = {k, k, 0.0f, 0.0f, true, false};
    return seg;
}

static amx__segment locate(const amx_track *t, float time, amx_track_cursor *cursor)
{
    uint32_t n = t->key_count, last = n - 1;
    if (n == 1)
        return hold_segment(0);
    double w = t->loop ? wrap_time(t, (double)time) : (double)time;
    if (w < (double)t->times[0])
        return hold_segment(0);
    if (w >= (double)t->times[last]) {
        if (!t->loop || !(t->loop_gap > 0.0))
            return hold_segment(last);
        float s = amx__kernel_clamp01((w - (double)t->times[last]) / t->loop_gap);
        amx__segment gap = {last, 0, s, (float)t->loop_gap, false, true};
        return gap;
    }
    uint32_t k = amx__kernel_find_segment(t->times, t->key_count, w, cursor);
    double d = (double)t->times[k + 1] - (double)t->times[k];
    amx__segment seg = {k, k + 1, amx__kernel_segment_param(t->times, k, w), (float)d, false, false};
    return seg;
}

/* ---- output ---- */

static int32_t round_to_int(float x)
{
    double r = floor((double)x + 0.5);
    if (isnan(r))
        return 0;
    if (r <= (double)INT32_MIN)
        return INT32_MIN;
    return r >= (double)INT32_MAX ? INT32_MAX : (int32_t)r;
}

static uint8_t round_to_channel(float x)
{
    double r = floor((double)x + 0.5);
    if (!(r > 0.0))
        return 0; /* also NaN */
    return r >= 255.0 ? 255 : (uint8_t)r;
}

/* Writes dim interpolated floats as a value of the track's type. */
static void store_floats(amx_type type, const float v[4], amx_value *out)
{
    out->type = type;
    switch (type) {
    case AMX_TYPE_FLOAT:
        out->as.f = v[0];
        break;
    case AMX_TYPE_VEC3:
        out->as.v3 = amx_vec3_make(v[0], v[1], v[2]);
        break;
    case AMX_TYPE_QUAT:
        out->as.q = amx_quat_normalize(amx_quat_make(v[0], v[1], v[2], v[3]));
        break;
    case AMX_TYPE_INT:
        out->as.i = round_to_int(v[0]);
        break;
    case AMX_TYPE_RGBA:
        out->as.c.r = round_to_channel(v[0]);
        out->as.c.g = round_to_channel(v[1]);
        out->as.c.b = round_to_channel(v[2]);
        out->as.c.a = round_to_channel(v[3]);
        break;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
}

static amx_quat key_quat(const amx_track *t, uint32_t k) { return t->quats ? t->quats[k] : t->keys.q[k]; }

/* The exact value of key k (TCB quat: its absolute rotation). */
static void eval_hold(const amx_track *t, uint32_t k, amx_value *out)
{
    out->type = t->type;
    switch (t->type) {
    case AMX_TYPE_FLOAT:
        out->as.f = t->keys.f[k];
        break;
    case AMX_TYPE_VEC3:
        out->as.v3 = t->keys.v3[k];
        break;
    case AMX_TYPE_QUAT:
        out->as.q = key_quat(t, k);
        break;
    case AMX_TYPE_INT:
        out->as.i = t->keys.i[k];
        break;
    case AMX_TYPE_RGBA:
        out->as.c = t->keys.c[k];
        break;
    case AMX_TYPE_BOOL:
        out->as.b = t->keys.b[k];
        break;
    case AMX_TYPE_STRING:
        out->as.s = t->keys.s[k];
        break;
    case AMX_TYPE_COUNT:
        break;
    }
}

/* ---- kinds ---- */

/* Linear: V_a + (V_b - V_a) s; quaternions slerp along the shortest arc. */
static void eval_linear(const amx_track *t, const amx__segment *seg, amx_value *out)
{
    if (t->type == AMX_TYPE_QUAT) {
        out->type = AMX_TYPE_QUAT;
        out->as.q = amx_quat_slerp(t->keys.q[seg->a], t->keys.q[seg->b], seg->s);
        return;
    }
    float va[4], vb[4], v[4];
    amx__track_load_key(t, seg->a, va);
    amx__track_load_key(t, seg->b, vb);
    for (uint32_t c = 0; c < t->dim; c++)
        v[c] = va[c] + (vb[c] - va[c]) * seg->s;
    store_floats(t->type, v, out);
}

static void eval_bezier(const amx_track *t, const amx__segment *seg, amx_value *out)
{
    if (t->step && t->step[seg->a]) {
        eval_hold(t, seg->a, out);
    } else if (t->smooth_quat) {
        out->type = AMX_TYPE_QUAT;
        out->as.q = amx__smooth_quat_eval(t, seg);
    } else {
        float v[4];
        amx__bezier_eval(t, seg, v);
        store_floats(t->type, v, out);
    }
}

static void eval_tcb(const amx_track *t, const amx__segment *seg, amx_value *out)
{
    if (t->type == AMX_TYPE_QUAT) {
        out->type = AMX_TYPE_QUAT;
        out->as.q = amx__tcb_quat_eval(t, seg);
    } else {
        float v[4];
        amx__tcb_eval(t, seg, v);
        store_floats(t->type, v, out);
    }
}

static void eval_segment(const amx_track *t, const amx__segment *seg, amx_value *out)
{
    switch (t->kind) {
    case AMX_TRACK_KIND_LINEAR:
        eval_linear(t, seg, out);
        break;
    case AMX_TRACK_KIND_BEZIER:
        eval_bezier(t, seg, out);
        break;
    case AMX_TRACK_KIND_TCB:
        eval_tcb(t, seg, out);
        break;
    case AMX_TRACK_KIND_CONSTANT:
    case AMX_TRACK_KIND_DEFAULT:
    case AMX_TRACK_KIND_COUNT:
        eval_hold(t, seg->a, out); /* step: the key at or before t */
        break;
    }
}

amx_result amx_track_eval(const amx_track *track, float t, amx_track_cursor *cursor, amx_value *out)
{
    if (!track || !out)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(t))
        return AMX_ERR_NON_FINITE;
    if (track->kind == AMX_TRACK_KIND_DEFAULT) {
        *out = track->default_value;
        return AMX_OK;
    }
    amx__segment seg = locate(track, t, cursor);
    if (seg.hold)
        eval_hold(track, seg.a, out);
    else
        eval_segment(track, &seg, out);
    return AMX_OK;
}
