/* Bezier tracks with tangents (float, vec3, int, rgba, and quaternions with
 * 4-float tangents): a 1-D cubic Bezier in value, uniform in time. For the
 * segment a -> b of duration D (the loop gap for the last -> first segment):
 *   P0 = V_a, P1 = V_a + out_a D/3, P2 = V_b - in_b D/3, P3 = V_b
 *   B(s) = P0 (1-s)^3 + 3 P1 (1-s)^2 s + 3 P2 (1-s) s^2 + P3 s^3
 * which is the glTF CUBICSPLINE Hermite curve with tangents in_b, out_a.
 * Quaternion results are normalised by the caller. */
#include <math.h>

#include "track_internal.h"

/* Handles P1 (of key a) and P2 (of key b) of one component. */
static void handles(const amx_track *t, uint32_t a, uint32_t b, uint32_t c, float va, float vb, float d3,
                    float *p1, float *p2)
{
    *p1 = va + t->out_tangents[(size_t)a * t->dim + c] * d3;
    *p2 = vb - t->in_tangents[(size_t)b * t->dim + c] * d3;
}

static float segment_duration(const amx_track *t, uint32_t a)
{
    return a + 1 < t->key_count ? (float)((double)t->times[a + 1] - (double)t->times[a]) : (float)t->loop_gap;
}

amx_result amx__bezier_check_handles(const amx_track *t, amx_error *err)
{
    uint32_t n = t->key_count;
    uint32_t segments = t->loop && t->loop_gap > 0.0 && n >= 2 ? n : n - 1;
    for (uint32_t a = 0; a < segments; a++) {
        uint32_t b = a + 1 < n ? a + 1 : 0;
        float va[4], vb[4], d3 = segment_duration(t, a) / 3.0f;
        amx__track_load_key(t, a, va);
        amx__track_load_key(t, b, vb);
        for (uint32_t c = 0; c < t->dim; c++) {
            float p1, p2;
            handles(t, a, b, c, va[c], vb[c], d3, &p1, &p2);
            if (!isfinite(p1) || !isfinite(p2))
                return amx__fail(err, AMX_ERR_VALUE_RANGE, "bezier handle overflows between keys %u and %u", a, b);
        }
    }
    return AMX_OK;
}

void amx__bezier_eval(const amx_track *t, const amx__segment *seg, float v[4])
{
    float va[4], vb[4], d3 = seg->duration / 3.0f;
    amx__track_load_key(t, seg->a, va);
    amx__track_load_key(t, seg->b, vb);
    float s = seg->s, r = 1.0f - s;
    float w0 = r * r * r, w1 = 3.0f * r * r * s, w2 = 3.0f * r * s * s, w3 = s * s * s;
    for (uint32_t c = 0; c < t->dim; c++) {
        float p1, p2;
        handles(t, seg->a, seg->b, c, va[c], vb[c], d3, &p1, &p2);
        v[c] = va[c] * w0 + p1 * w1 + p2 * w2 + vb[c] * w3;
    }
}
