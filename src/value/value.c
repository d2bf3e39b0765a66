/* Typed animated values: constructors, affect, blend, equality.
 *
 * blend(dst, src, f) keeps weight f of dst and gives 1 - f to src; see
 * animix/value.h for the per-type rules. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "animix/value.h"

static const char *const type_names[AMX_TYPE_COUNT] = {
    "float", "vec3", "quat", "int", "rgba", "bool", "string",
};

static bool type_is_valid(amx_type type) { return (unsigned)type < (unsigned)AMX_TYPE_COUNT; }

const char *amx_type_name(amx_type type) { return type_is_valid(type) ? type_names[type] : NULL; }

bool amx_type_is_blendable(amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_VEC3:
    case AMX_TYPE_QUAT:
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
        return true;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return false;
}

/* ---- constructors ---- */

amx_value amx_value_float(float f)
{
    amx_value v;
    v.type = AMX_TYPE_FLOAT;
    v.as.f = f;
    return v;
}

amx_value amx_value_vec3(amx_vec3 x)
{
    amx_value v;
    v.type = AMX_TYPE_VEC3;
    v.as.v3 = x;
    return v;
}

amx_value amx_value_quat(amx_quat q)
{
    amx_value v;
    v.type = AMX_TYPE_QUAT;
    v.as.q = q;
    return v;
}

amx_value amx_value_int(int32_t i)
{
    amx_value v;
    v.type = AMX_TYPE_INT;
    v.as.i = i;
    return v;
}

amx_value amx_value_rgba(amx_rgba c)
{
    amx_value v;
    v.type = AMX_TYPE_RGBA;
    v.as.c = c;
    return v;
}

amx_value amx_value_bool(bool b)
{
    amx_value v;
    v.type = AMX_TYPE_BOOL;
    v.as.b = b;
    return v;
}

amx_value amx_value_string(const char *s)
{
    amx_value v;
    v.type = AMX_TYPE_STRING;
    v.as.s = s ? s : "";
    return v;
}

/* ---- affect ---- */

amx_result amx_value_affect(amx_value *dst, const amx_value *src)
{
    if (!dst || !src)
        return AMX_ERR_INVALID_ARGUMENT;
    if (dst->type != src->type)
        return AMX_ERR_TYPE_MISMATCH;
    *dst = *src;
    return AMX_OK;
}

/* ---- blend, one function per type; f is already in [0, 1] ---- */

/* src + (dst - src) * f; f == 1 keeps dst exactly. */
static float blend_float(float dst, float src, float f) { return f >= 1.0f ? dst : src + (dst - src) * f; }

static amx_vec3 blend_vec3(amx_vec3 dst, amx_vec3 src, float f) { return f >= 1.0f ? dst : amx_vec3_lerp(src, dst, f); }

/* In double, truncated toward zero; the result lies between src and dst, so it
 * always fits in int32, and equal inputs stay exact. */
static int32_t blend_int(int32_t dst, int32_t src, float f)
{
    double mixed = (double)src + ((double)dst - (double)src) * (double)f;
    return (int32_t)mixed;
}

/* 8-bit fixed point: c = floor(256 f) in [0, 256]. */
static uint8_t blend_channel(uint8_t dst, uint8_t src, unsigned c)
{
    return (uint8_t)(((unsigned)src * (256u - c) + (unsigned)dst * c) >> 8);
}

static amx_rgba blend_rgba(amx_rgba dst, amx_rgba src, float f)
{
    unsigned c = (unsigned)(256.0f * f);
    if (c > 256u)
        c = 256u;
    amx_rgba out;
    out.r = blend_channel(dst.r, src.r, c);
    out.g = blend_channel(dst.g, src.g, c);
    out.b = blend_channel(dst.b, src.b, c);
    out.a = blend_channel(dst.a, src.a, c);
    return out;
}

amx_result amx_value_blend(amx_value *dst, const amx_value *src, float f)
{
    if (!dst || !src)
        return AMX_ERR_INVALID_ARGUMENT;
    if (dst->type != src->type)
        return AMX_ERR_TYPE_MISMATCH;
    if (isnan(f))
        return AMX_ERR_NON_FINITE;
    f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
    switch (dst->type) {
    case AMX_TYPE_FLOAT:
        dst->as.f = blend_float(dst->as.f, src->as.f, f);
        return AMX_OK;
    case AMX_TYPE_VEC3:
        dst->as.v3 = blend_vec3(dst->as.v3, src->as.v3, f);
        return AMX_OK;
    case AMX_TYPE_QUAT:
        /* t = 0 gives src, t = 1 gives dst (or -dst), along the shortest arc. */
        dst->as.q = amx_quat_slerp(src->as.q, dst->as.q, f);
        return AMX_OK;
    case AMX_TYPE_INT:
        dst->as.i = blend_int(dst->as.i, src->as.i, f);
        return AMX_OK;
    case AMX_TYPE_RGBA:
        dst->as.c = blend_rgba(dst->as.c, src->as.c, f);
        return AMX_OK;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
        if (f < 0.5f)
            *dst = *src;
        return AMX_OK;
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_ERR_INVALID_ARGUMENT;
}

/* ---- equality ---- */

static bool float_bits_equal(float a, float b)
{
    uint32_t ua, ub;
    memcpy(&ua, &a, sizeof ua);
    memcpy(&ub, &b, sizeof ub);
    return ua == ub;
}

static bool floats_bits_equal(const float *a, const float *b, size_t count)
{
    for (size_t i = 0; i < count; i++)
        if (!float_bits_equal(a[i], b[i]))
            return false;
    return true;
}

bool amx_value_equal(const amx_value *a, const amx_value *b)
{
    if (!a || !b || a->type != b->type)
        return false;
    switch (a->type) {
    case AMX_TYPE_FLOAT:
        return float_bits_equal(a->as.f, b->as.f);
    case AMX_TYPE_VEC3: {
        const float va[3] = {a->as.v3.x, a->as.v3.y, a->as.v3.z};
        const float vb[3] = {b->as.v3.x, b->as.v3.y, b->as.v3.z};
        return floats_bits_equal(va, vb, 3);
    }
    case AMX_TYPE_QUAT: {
        const float qa[4] = {a->as.q.x, a->as.q.y, a->as.q.z, a->as.q.w};
        const float qb[4] = {b->as.q.x, b->as.q.y, b->as.q.z, b->as.q.w};
        return floats_bits_equal(qa, qb, 4);
    }
    case AMX_TYPE_INT:
        return a->as.i == b->as.i;
    case AMX_TYPE_RGBA:
        return a->as.c.r == b->as.c.r && a->as.c.g == b->as.c.g && a->as.c.b == b->as.c.b &&
               a->as.c.a == b->as.c.a;
    case AMX_TYPE_BOOL:
        return a->as.b == b->as.b;
    case AMX_TYPE_STRING:
        return a->as.s && b->as.s && strcmp(a->as.s, b->as.s) == 0;
    case AMX_TYPE_COUNT:
        break;
    }
    return false;
}
