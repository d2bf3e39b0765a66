/* animix/value.h - typed animated values that blend.
 *
 * An amx_value holds one value of one of seven types. affect() copies, blend()
 * mixes two values of the same type with the seed's convention:
 *
 *     blend(dst, src, f):  dst = dst * f + src * (1 - f)
 *
 * f is the weight of the value already held, 1 - f that of the incoming one.
 * Per type (f is clamped to [0, 1] first, infinities included; a NaN f is an error):
 * - float, vec3: src + (dst - src) * f per component (f = 1 keeps dst exactly).
 * - int:  src + (dst - src) * f in double, truncated toward zero (exact when dst == src).
 * - quat: amx_quat_slerp(src, dst, f): along the shortest arc, f = 0 gives src,
 *         f = 1 gives dst or -dst (the same rotation); unit result.
 * - rgba: c = floor(256 f) in [0, 256]; each channel, alpha included,
 *         (src * (256 - c) + dst * c) >> 8.
 * - bool, string: not blendable: dst takes src when f < 0.5, else keeps its value.
 * The type check is a runtime check in every build.
 *
 * Strings are not copied: as.s points at storage owned by whoever produced the
 * value (a track or the caller) and must outlive its use.
 * Pure functions: thread-safe, no allocation. */
#ifndef AMX_VALUE_H
#define AMX_VALUE_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "math.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum amx_type {
    AMX_TYPE_FLOAT,
    AMX_TYPE_VEC3,
    AMX_TYPE_QUAT,
    AMX_TYPE_INT,
    AMX_TYPE_RGBA,
    AMX_TYPE_BOOL,
    AMX_TYPE_STRING,
    AMX_TYPE_COUNT
} amx_type;

typedef struct amx_rgba {
    uint8_t r, g, b, a;
} amx_rgba;

typedef struct amx_value {
    amx_type type;
    union {
        float f;
        amx_vec3 v3;
        amx_quat q;
        int32_t i;
        amx_rgba c;
        bool b;
        const char *s; /* NUL-terminated, never NULL in a valid value */
    } as;
} amx_value;

/* "float", "vec3", "quat", "int", "rgba", "bool", "string"; NULL for an invalid type. */
AMX_API const char *amx_type_name(amx_type type);
/* True for the types blend() interpolates (all but bool and string). */
AMX_API bool amx_type_is_blendable(amx_type type);

AMX_API amx_value amx_value_float(float f);
AMX_API amx_value amx_value_vec3(amx_vec3 v);
AMX_API amx_value amx_value_quat(amx_quat q);
AMX_API amx_value amx_value_int(int32_t i);
AMX_API amx_value amx_value_rgba(amx_rgba c);
AMX_API amx_value amx_value_bool(bool b);
AMX_API amx_value amx_value_string(const char *s); /* NULL becomes "" */

/* *dst = *src. AMX_ERR_TYPE_MISMATCH (dst untouched) when the types differ,
 * AMX_ERR_INVALID_ARGUMENT for a NULL pointer. */
AMX_API amx_result amx_value_affect(amx_value *dst, const amx_value *src);

/* dst = dst * f + src * (1 - f) with the per-type rules above.
 * AMX_ERR_TYPE_MISMATCH when the types differ (checked first), AMX_ERR_NON_FINITE
 * when f is NaN, AMX_ERR_INVALID_ARGUMENT for a NULL pointer or an invalid type;
 * dst is untouched on failure. */
AMX_API amx_result amx_value_blend(amx_value *dst, const amx_value *src, float f);

/* True when both have the same type and the same value (bitwise for floats,
 * by content for strings). */
AMX_API bool amx_value_equal(const amx_value *a, const amx_value *b);

#ifdef __cplusplus
}
#endif

#endif /* AMX_VALUE_H */
