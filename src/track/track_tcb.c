/* Kochanek-Bartels (TCB) tracks of float, vec3, int and rgba values: ease
 * constants, tangent factors, tangents and Hermite evaluation (nel-behaviour
 * 2.5, with the loop intervals fixed: each key's incoming interval is the time
 * from its predecessor, its outgoing one the time to its successor). */
#include <math.h>
#include <string.h>

#include "track_internal.h"

amx_tcb amx__tcb_params(const amx_track *t, uint32_t k)
{
    amx_tcb zero = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    return t->tcb ? t->tcb[k] : zero;
}

/* ---- ease ---- */

static amx__tcb_ease ease_of_segment(float ease_from, float ease_to)
{
    amx__tcb_ease e = {ease_from, ease_to, 0.5f, 0.0f, 0.0f};
    float sum = e.e0 + e.e1;
    if (sum > 1.0f) {
        e.e0 /= sum;
        e.e1 /= sum;
    }
    e.k = 1.0f / (2.0f - e.e0 - e.e1);
    if (e.e0 != 0.0f)
        e.k_e0 = e.k / e.e0;
    if (e.e1 != 0.0f)
        e.k_e1 = e.k / e.e1;
    return e;
}

void amx__tcb_compile_ease(amx__track_build *b)
{
    const amx_track *t = b->track;
    uint32_t n = t->key_count;
    for (uint32_t k = 0; k < n; k++) {
        bool has_next = k + 1 < n || (t->loop && n >= 2);
        uint32_t next = k + 1 < n ? k + 1 : 0;
        amx__tcb_ease none = {0.0f, 0.0f, 0.5f, 0.0f, 0.0f};
        b->ease[k] = has_next ? ease_of_segment(amx__tcb_params(t, k).ease_from, amx__tcb_params(t, next).ease_to)
                              : none;
    }
}

/* ease(s): constant acceleration over [0, e0], constant speed, constant
 * deceleration over [1 - e1, 1]; continuous, ease(0) = 0, ease(1) = 1. */
float amx__tcb_ease_apply(const amx__tcb_ease *e, float s)
{
    if (s <= 0.0f || s >= 1.0f || e->k == 0.5f)
        return s;
    if (s < e->e0)
        return e->k_e0 * s * s;
    if (s < 1.0f - e->e1)
        return e->k * (2.0f * s - e->e0);
    float r = 1.0f - s;
    return 1.0f - e->k_e1 * r * r;
}

/* ---- tangents ---- */

amx__tcb_factors amx__tcb_factors_of(const amx_track *t, uint32_t k, const amx__neighbours *nb)
{
    amx_tcb p = amx__tcb_params(t, k);
    float fp = 1.0f, fn = 1.0f;
    if (nb->has_prev && nb->has_next) {
        /* Uneven spacing: the tangents scale with the adjacent intervals. */
        float h = (nb->dt_in + nb->dt_out) * 0.5f;
        float c = fabsf(p.continuity);
        fp = nb->dt_in / h;
        fn = nb->dt_out / h;
        fp = fp + c - c * fp;
        fn = fn + c - c * fn;
    }
    float tm = (1.0f - p.tension) * 0.5f;
    float cm = 1.0f - p.continuity, cp = 1.0f + p.continuity;
    float bm = 1.0f - p.bias, bp = 1.0f + p.bias;
    amx__tcb_factors f = {tm * cm * bp * fp, tm * cp * bm * fp, tm * cp * bp * fn, tm * cm * bm * fn};
    return f;
}

/* Key k with both neighbours: TanTo = ksm D- + ksp D+, TanFrom = kdm D- + kdp D+. */
static void general_tangents(amx__track_build *b, uint32_t k, const amx__neighbours *nb)
{
    const amx_track *t = b->track;
    uint32_t dim = t->dim;
    float vp[4], v[4], vn[4];
    amx__track_load_key(t, nb->prev, vp);
    amx__track_load_key(t, k, v);
    amx__track_load_key(t, nb->next, vn);
    amx__tcb_factors f = amx__tcb_factors_of(t, k, nb);
    for (uint32_t c = 0; c < dim; c++) {
        float dm = v[c] - vp[c], dp = vn[c] - v[c];
        b->tan_in[k * dim + c] = f.ksm * dm + f.ksp * dp;
        b->tan_out[k * dim + c] = f.kdm * dm + f.kdp * dp;
    }
}

/* Two keys, no loop: straight-line tangents (V1 - V0)(1 - T). */
static void two_key_tangents(amx__track_build *b)
{
    const amx_track *t = b->track;
    float v0[4], v1[4];
    amx__track_load_key(t, 0, v0);
    amx__track_load_key(t, 1, v1);
    float t0 = 1.0f - amx__tcb_params(t, 0).tension, t1 = 1.0f - amx__tcb_params(t, 1).tension;
    for (uint32_t c = 0; c < t->dim; c++) {
        b->tan_out[c] = (v1[c] - v0[c]) * t0;
        b->tan_in[t->dim + c] = (v1[c] - v0[c]) * t1;
    }
}

/* Ends of a non-looping track of >= 3 keys: (1-T)/2 (3 (V_1 - V_0) - TanTo_1)
 * leaving the first key, symmetric arriving at the last one. */
static void end_tangents(amx__track_build *b)
{
    const amx_track *t = b->track;
    uint32_t dim = t->dim, last = t->key_count - 1;
    float v0[4], v1[4], vm[4], vl[4];
    amx__track_load_key(t, 0, v0);
    amx__track_load_key(t, 1, v1);
    amx__track_load_key(t, last - 1, vm);
    amx__track_load_key(t, last, vl);
    float tm0 = (1.0f - amx__tcb_params(t, 0).tension) * 0.5f;
    float tml = (1.0f - amx__tcb_params(t, last).tension) * 0.5f;
    for (uint32_t c = 0; c < dim; c++) {
        b->tan_out[c] = tm0 * (3.0f * (v1[c] - v0[c]) - b->tan_in[dim + c]);
        b->tan_in[last * dim + c] = tml * (3.0f * (vl[c] - vm[c]) - b->tan_out[(last - 1) * dim + c]);
    }
}

amx_result amx__tcb_compile_tangents(amx__track_build *b, amx_error *err)
{
    const amx_track *t = b->track;
    uint32_t n = t->key_count, dim = t->dim;
    memset(b->tan_in, 0, (size_t)n * dim * sizeof(float));
    memset(b->tan_out, 0, (size_t)n * dim * sizeof(float));
    if (n == 2 && !t->loop) {
        two_key_tangents(b);
    } else if (n >= 2) {
        for (uint32_t k = 0; k < n; k++) {
            amx__neighbours nb;
            amx__track_neighbours(t, k, &nb);
            if (nb.has_prev && nb.has_next)
                general_tangents(b, k, &nb);
        }
        if (!t->loop)
            end_tangents(b);
    }
    for (uint32_t k = 0; k < n; k++)
        if (!amx__all_finite(b->tan_in + (size_t)k * dim, dim) || !amx__all_finite(b->tan_out + (size_t)k * dim, dim))
            return amx__fail(err, AMX_ERR_VALUE_RANGE, "TCB tangent overflows at key %u (values too large)", k);
    return AMX_OK;
}

/* ---- evaluation ---- */

/* P(s) = V_a h00 + V_b h01 + TanFrom_a h10 + TanTo_b h11 with eased s;
 * tangents are in value per segment (no duration factor). */
void amx__tcb_eval(const amx_track *t, const amx__segment *seg, float v[4])
{
    uint32_t dim = t->dim;
    float va[4], vb[4];
    amx__track_load_key(t, seg->a, va);
    amx__track_load_key(t, seg->b, vb);
    float s = amx__tcb_ease_apply(&t->ease[seg->a], seg->s);
    float s2 = s * s, s3 = s2 * s;
    float h01 = 3.0f * s2 - 2.0f * s3, h00 = 1.0f - h01;
    float h10 = s3 - 2.0f * s2 + s, h11 = s3 - s2;
    const float *out_a = t->tan_out + (size_t)seg->a * dim, *in_b = t->tan_in + (size_t)seg->b * dim;
    for (uint32_t c = 0; c < dim; c++)
        v[c] = va[c] * h00 + vb[c] * h01 + out_a[c] * h10 + in_b[c] * h11;
}
