/* JSON reader helpers: the path of the value being read, errors that name
 * it, field checks and typed values. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "io/json/json_internal.h"

/* ---- path and errors ---- */

size_t amx__json_path_push(amx__json_reader *jr, const char *fmt, ...)
{
    size_t before = jr->path_len;
    if (before < sizeof jr->path - 1) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(jr->path + before, sizeof jr->path - before, fmt, ap);
        va_end(ap);
        size_t added = n > 0 ? (size_t)n : 0;
        jr->path_len = before + added < sizeof jr->path - 1 ? before + added : sizeof jr->path - 1;
    }
    return before;
}

void amx__json_path_pop(amx__json_reader *jr, size_t len)
{
    jr->path_len = len;
    jr->path[len] = '\0';
}

amx_result amx__json_fail(amx__json_reader *jr, amx_result code, const char *fmt, ...)
{
    char text[AMX_ERROR_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    return amx__fail(jr->err, code, "%s: %s", jr->path_len ? jr->path : "(document)", text);
}

/* A builder's INVALID_ARGUMENT (an empty name, a NULL-like value) is the
 * file's fault here: reported as INVALID_DATA. */
amx_result amx__json_rethrow(amx__json_reader *jr, amx_result code, const amx_error *inner)
{
    if (code == AMX_ERR_INVALID_ARGUMENT)
        code = AMX_ERR_INVALID_DATA;
    return code == AMX_OK ? code : amx__json_fail(jr, code, "%s", inner->message);
}

/* ---- objects ---- */

const cJSON *amx__json_field(const cJSON *obj, const char *name)
{
    return cJSON_GetObjectItemCaseSensitive(obj, name);
}

static const char *json_type_name(const cJSON *item)
{
    if (cJSON_IsNumber(item))
        return "a number";
    if (cJSON_IsString(item))
        return "a string";
    if (cJSON_IsBool(item))
        return "a boolean";
    if (cJSON_IsNull(item))
        return "null";
    if (cJSON_IsArray(item))
        return "an array";
    return "an object";
}

static amx_result expected(amx__json_reader *jr, const cJSON *item, const char *what)
{
    return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "expected %s, found %s", what, json_type_name(item));
}

amx_result amx__json_check_object(amx__json_reader *jr, const cJSON *obj, const char *const *names, size_t count)
{
    uint32_t seen = 0; /* count <= 32 */
    if (!cJSON_IsObject(obj))
        return expected(jr, obj, "an object");
    for (const cJSON *f = obj->child; f; f = f->next) {
        size_t i = 0;
        while (i < count && strcmp(f->string, names[i]) != 0)
            i++;
        if (i == count)
            return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "unknown field '%s'", f->string);
        if (seen & (1u << i))
            return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "field '%s' given twice", f->string);
        seen |= 1u << i;
    }
    return AMX_OK;
}

/* ---- values ---- */

amx_result amx__json_float(amx__json_reader *jr, const cJSON *item, float *out)
{
    if (!cJSON_IsNumber(item))
        return expected(jr, item, "a number");
    if (!amx__json_float_of(item->valuedouble, out))
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "%g is outside the float range", item->valuedouble);
    return AMX_OK;
}

amx_result amx__json_floats(amx__json_reader *jr, const cJSON *item, float *out, size_t count)
{
    if (count == 1 && cJSON_IsNumber(item))
        return amx__json_float(jr, item, out);
    if (!cJSON_IsArray(item) || (size_t)cJSON_GetArraySize(item) != count) {
        char what[32];
        snprintf(what, sizeof what, "an array of %zu numbers", count);
        if (cJSON_IsArray(item))
            return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "expected %s, found %d", what, cJSON_GetArraySize(item));
        return expected(jr, item, what);
    }
    size_t i = 0;
    for (const cJSON *e = item->child; e; e = e->next, i++) {
        size_t saved = amx__json_path_push(jr, "[%zu]", i);
        amx_result r = amx__json_float(jr, e, &out[i]);
        amx__json_path_pop(jr, saved);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

amx_result amx__json_int(amx__json_reader *jr, const cJSON *item, double lo, double hi, int32_t *out)
{
    if (!cJSON_IsNumber(item))
        return expected(jr, item, "an integer");
    double d = item->valuedouble;
    if (!(d >= lo && d <= hi) || floor(d) != d)
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "%g is not an integer in [%.0f, %.0f]", d, lo, hi);
    *out = (int32_t)d;
    return AMX_OK;
}

amx_result amx__json_bool(amx__json_reader *jr, const cJSON *item, bool *out)
{
    if (!cJSON_IsBool(item))
        return expected(jr, item, "true or false");
    *out = cJSON_IsTrue(item) != 0;
    return AMX_OK;
}

amx_result amx__json_string(amx__json_reader *jr, const cJSON *item, const char **out)
{
    if (!cJSON_IsString(item) || !item->valuestring)
        return expected(jr, item, "a string");
    *out = item->valuestring;
    return AMX_OK;
}

/* ---- fields ---- */

/* The field, or NULL (AMX_OK) when absent and not required. */
static amx_result find(amx__json_reader *jr, const cJSON *obj, const char *name, bool required, const cJSON **out)
{
    *out = amx__json_field(obj, name);
    if (!*out && required)
        return amx__json_fail(jr, AMX_ERR_INVALID_DATA, "missing field '%s'", name);
    return AMX_OK;
}

amx_result amx__json_field_float(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                 float *out)
{
    const cJSON *f;
    amx_result r = find(jr, obj, name, required, &f);
    if (r != AMX_OK || !f)
        return r;
    size_t saved = amx__json_path_push(jr, ".%s", name);
    r = amx__json_float(jr, f, out);
    amx__json_path_pop(jr, saved);
    return r;
}

amx_result amx__json_field_floats(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                  float *out, size_t count)
{
    const cJSON *f;
    amx_result r = find(jr, obj, name, required, &f);
    if (r != AMX_OK || !f)
        return r;
    size_t saved = amx__json_path_push(jr, ".%s", name);
    r = amx__json_floats(jr, f, out, count);
    amx__json_path_pop(jr, saved);
    return r;
}

amx_result amx__json_field_bool(amx__json_reader *jr, const cJSON *obj, const char *name, bool *out)
{
    const cJSON *f = amx__json_field(obj, name);
    if (!f)
        return AMX_OK;
    size_t saved = amx__json_path_push(jr, ".%s", name);
    amx_result r = amx__json_bool(jr, f, out);
    amx__json_path_pop(jr, saved);
    return r;
}

amx_result amx__json_field_string(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                  const char **out)
{
    const cJSON *f;
    amx_result r = find(jr, obj, name, required, &f);
    if (r != AMX_OK || !f)
        return r;
    size_t saved = amx__json_path_push(jr, ".%s", name);
    r = amx__json_string(jr, f, out);
    amx__json_path_pop(jr, saved);
    return r;
}

amx_result amx__json_field_list(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                bool object, const cJSON **out, uint32_t *count)
{
    const cJSON *f;
    *out = NULL;
    *count = 0;
    amx_result r = find(jr, obj, name, required, &f);
    if (r != AMX_OK || !f)
        return r;
    if (object ? !cJSON_IsObject(f) : !cJSON_IsArray(f)) {
        size_t saved = amx__json_path_push(jr, ".%s", name);
        r = expected(jr, f, object ? "an object" : "an array");
        amx__json_path_pop(jr, saved);
        return r;
    }
    *out = f;
    *count = (uint32_t)cJSON_GetArraySize(f);
    return AMX_OK;
}
