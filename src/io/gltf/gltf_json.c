/* Typed reads of glTF JSON properties, each failing with a message naming the
 * object and the property. */
#include <math.h>

#include "gltf_internal.h"

/* Largest integer a double holds exactly. */
#define GLTF_MAX_EXACT_INTEGER 9007199254740992.0

amx_result amx__gltf_array(amx_gltf_doc *d, const cJSON *obj, const char *key, const cJSON **out,
                           uint32_t *count, const char *what)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    *out = NULL;
    *count = 0;
    if (!item)
        return AMX_OK;
    if (!cJSON_IsArray(item))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is not an array", what, key);
    int n = cJSON_GetArraySize(item);
    *out = item;
    *count = n > 0 ? (uint32_t)n : 0u;
    return AMX_OK;
}

/* A JSON number that is an integer in [min, max]. */
static bool integer_in(const cJSON *item, double min, double max, uint64_t *out)
{
    if (!cJSON_IsNumber(item))
        return false;
    double v = item->valuedouble;
    if (!isfinite(v) || floor(v) != v || v < min || v > max || v > GLTF_MAX_EXACT_INTEGER)
        return false;
    *out = (uint64_t)v;
    return true;
}

amx_result amx__gltf_index_item(amx_gltf_doc *d, const cJSON *item, uint32_t count, uint32_t *out,
                                const char *what)
{
    uint64_t v;
    if (!integer_in(item, 0.0, 4294967295.0, &v))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: not a valid index", what);
    if (v >= count)
        return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "%s: index %llu out of range (%u available)", what,
                         (unsigned long long)v, count);
    *out = (uint32_t)v;
    return AMX_OK;
}

amx_result amx__gltf_index(amx_gltf_doc *d, const cJSON *obj, const char *key, uint32_t count, bool required,
                           uint32_t *out, const char *what)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!item) {
        if (required)
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is missing", what, key);
        *out = AMX_GLTF_NONE;
        return AMX_OK;
    }
    uint64_t v;
    if (!integer_in(item, 0.0, 4294967295.0, &v))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is not a valid index", what, key);
    if (v >= count)
        return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "%s: '%s' %llu out of range (%u available)", what, key,
                         (unsigned long long)v, count);
    *out = (uint32_t)v;
    return AMX_OK;
}

amx_result amx__gltf_uint(amx_gltf_doc *d, const cJSON *obj, const char *key, bool required, uint64_t def,
                          uint64_t min, uint64_t max, uint64_t *out, const char *what)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!item) {
        if (required)
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is missing", what, key);
        *out = def;
        return AMX_OK;
    }
    uint64_t v;
    if (!integer_in(item, (double)min, (double)max, &v))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is not an integer in [%llu, %llu]", what, key,
                         (unsigned long long)min, (unsigned long long)max);
    *out = v;
    return AMX_OK;
}

amx_result amx__gltf_floats(amx_gltf_doc *d, const cJSON *obj, const char *key, float *out, uint32_t n,
                            bool *present, const char *what)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    *present = item != NULL;
    if (!item)
        return AMX_OK;
    if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) != (int)n)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is not an array of %u numbers", what, key, n);
    float values[16];
    uint32_t i = 0;
    for (const cJSON *e = item->child; e && i < n; e = e->next, i++) {
        if (!cJSON_IsNumber(e))
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s'[%u] is not a number", what, key, i);
        values[i] = (float)e->valuedouble;
        if (!isfinite(values[i]))
            return amx__fail(d->err, AMX_ERR_NON_FINITE, "%s: '%s'[%u] is not a finite float", what, key, i);
    }
    for (i = 0; i < n; i++)
        out[i] = values[i];
    return AMX_OK;
}

amx_result amx__gltf_string(amx_gltf_doc *d, const cJSON *obj, const char *key, const char **out,
                            const char *what)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!item) {
        *out = NULL;
        return AMX_OK;
    }
    if (!cJSON_IsString(item) || !item->valuestring)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: '%s' is not a string", what, key);
    *out = item->valuestring;
    return AMX_OK;
}

amx_result amx__gltf_table(amx_gltf_doc *d, const char *key, const cJSON ***out, uint32_t *count)
{
    const cJSON *array;
    uint32_t n;
    amx_result r = amx__gltf_array(d, d->root, key, &array, &n, "document");
    if (r != AMX_OK)
        return r;
    const cJSON **table = NULL;
    if (n > 0 && !(table = (const cJSON **)amx__gltf_alloc_array(d, n, sizeof *table)))
        return amx__gltf_oom(d, key);
    uint32_t i = 0;
    for (const cJSON *e = array ? array->child : NULL; e && i < n; e = e->next, i++) {
        if (!cJSON_IsObject(e)) {
            amx__gltf_free_array(d, (void *)table, n, sizeof *table);
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s[%u] is not a JSON object", key, i);
        }
        table[i] = e;
    }
    *out = table;
    *count = n;
    return AMX_OK;
}
