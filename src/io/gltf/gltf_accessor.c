/* Accessors read as floats.
 *
 * Element layout: `rows` components per column, `columns` columns (1 for
 * scalars and vectors); matrix columns start on 4-byte boundaries, so a
 * column takes round_up(rows * component_size, 4) bytes. Elements are
 * byteStride apart (the element size when the view has no byteStride). An
 * accessor fits its view when
 *     byteOffset + stride * (count - 1) + element_size <= view.byteLength,
 * and a view fits its buffer when byteOffset + byteLength <= buffer.byteLength,
 * both checked by subtraction. Without a bufferView the elements are zero.
 * Sparse accessors then replace the elements listed by strictly increasing
 * indices. All bytes are read little-endian, one at a time. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"

typedef struct gltf_layout {
    uint32_t component_type;
    uint32_t component_size;
    uint32_t rows, columns;
    size_t column_stride;
    size_t element_size;
    bool normalized;
} gltf_layout;

typedef struct gltf_type_info {
    const char *name;
    uint32_t rows, columns;
} gltf_type_info;

static const gltf_type_info type_table[AMX_GLTF_TYPE_COUNT] = {
    {"SCALAR", 1, 1}, {"VEC2", 2, 1}, {"VEC3", 3, 1}, {"VEC4", 4, 1},
    {"MAT2", 2, 2},   {"MAT3", 3, 3}, {"MAT4", 4, 4},
};

/* A contiguous byte range of a buffer. */
typedef struct gltf_bytes {
    const unsigned char *data;
    size_t size;
    size_t stride; /* the view's byteStride, 0 when undefined */
} gltf_bytes;

static uint32_t component_size(uint32_t type)
{
    switch (type) {
    case AMX_GLTF_BYTE:
    case AMX_GLTF_UNSIGNED_BYTE:
        return 1;
    case AMX_GLTF_SHORT:
    case AMX_GLTF_UNSIGNED_SHORT:
        return 2;
    case AMX_GLTF_UNSIGNED_INT:
    case AMX_GLTF_FLOAT:
        return 4;
    default:
        return 0;
    }
}

/* One component as a float: normalised integers by the glTF rules, other
 * integers as their value. */
static float component_value(const unsigned char *p, uint32_t type, bool normalized)
{
    switch (type) {
    case AMX_GLTF_BYTE: {
        int v = p[0] < 128 ? (int)p[0] : (int)p[0] - 256;
        return normalized ? fmaxf((float)v / 127.0f, -1.0f) : (float)v;
    }
    case AMX_GLTF_UNSIGNED_BYTE:
        return normalized ? (float)p[0] / 255.0f : (float)p[0];
    case AMX_GLTF_SHORT: {
        uint32_t u = amx__gltf_u16le(p);
        int v = u < 32768u ? (int)u : (int)u - 65536;
        return normalized ? fmaxf((float)v / 32767.0f, -1.0f) : (float)v;
    }
    case AMX_GLTF_UNSIGNED_SHORT:
        return normalized ? (float)amx__gltf_u16le(p) / 65535.0f : (float)amx__gltf_u16le(p);
    case AMX_GLTF_UNSIGNED_INT:
        return (float)amx__gltf_u32le(p);
    default: {
        uint32_t bits = amx__gltf_u32le(p);
        float f;
        memcpy(&f, &bits, sizeof f);
        return f;
    }
    }
}

/* Decodes one element at p into dst[rows * columns] (column-major). */
static void decode_element(const unsigned char *p, const gltf_layout *l, float *dst)
{
    for (uint32_t c = 0; c < l->columns; c++)
        for (uint32_t r = 0; r < l->rows; r++)
            *dst++ = component_value(p + c * l->column_stride + r * l->component_size, l->component_type,
                                     l->normalized);
}

static amx_result parse_type(amx_gltf_doc *d, const cJSON *acc, amx_gltf_type *out, const char *what)
{
    const char *name = NULL;
    amx_result r = amx__gltf_string(d, acc, "type", &name, what);
    if (r != AMX_OK)
        return r;
    for (int t = 0; name && t < AMX_GLTF_TYPE_COUNT; t++) {
        if (strcmp(name, type_table[t].name) == 0) {
            *out = (amx_gltf_type)t;
            return AMX_OK;
        }
    }
    return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: type '%.20s' is not a glTF accessor type", what,
                     name ? name : "(missing)");
}

/* componentType, type and normalized into a layout. */
static amx_result parse_layout(amx_gltf_doc *d, const cJSON *acc, gltf_layout *l, amx_gltf_type *type,
                               const char *what)
{
    uint64_t ct;
    amx_result r = amx__gltf_uint(d, acc, "componentType", true, 0, 0, UINT32_MAX, &ct, what);
    if (r == AMX_OK && component_size((uint32_t)ct) == 0)
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: componentType %llu is not a glTF component type", what,
                      (unsigned long long)ct);
    if (r == AMX_OK)
        r = parse_type(d, acc, type, what);
    if (r != AMX_OK)
        return r;
    const cJSON *norm = cJSON_GetObjectItemCaseSensitive(acc, "normalized");
    if (norm && !cJSON_IsBool(norm))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: 'normalized' is not a boolean", what);
    l->component_type = (uint32_t)ct;
    l->component_size = component_size(l->component_type);
    l->normalized = cJSON_IsTrue(norm);
    if (l->normalized && (ct == AMX_GLTF_FLOAT || ct == AMX_GLTF_UNSIGNED_INT))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: a %s accessor cannot be normalized", what,
                         ct == AMX_GLTF_FLOAT ? "FLOAT" : "UNSIGNED_INT");
    l->rows = type_table[*type].rows;
    l->columns = type_table[*type].columns;
    size_t column = (size_t)l->rows * l->component_size;
    l->column_stride = l->columns > 1 ? (column + 3u) & ~(size_t)3u : column;
    l->element_size = l->column_stride * l->columns;
    return AMX_OK;
}

static amx_result check_rule(amx_gltf_doc *d, const gltf_layout *l, amx_gltf_type type, uint64_t count,
                             uint64_t backed, const amx_gltf_accessor_rule *rule, const char *what)
{
    if (type != rule->type)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: type %s, expected %s", what, type_table[type].name,
                         type_table[rule->type].name);
    bool integer = l->component_type != AMX_GLTF_FLOAT;
    if (integer && (l->component_type == AMX_GLTF_UNSIGNED_INT ||
                    !(l->normalized ? rule->allow_normalized : rule->allow_integers)))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: componentType %u%s not allowed here", what,
                         l->component_type, l->normalized ? " (normalized)" : "");
    if (rule->max_count && count > rule->max_count)
        return amx__fail(d->err, AMX_ERR_LIMIT, "%s: %llu elements, more than the limit of %u", what,
                         (unsigned long long)count, rule->max_count);
    size_t bytes;
    if (rule->distinct && count > 1 + backed)
        return amx__fail(d->err, AMX_ERR_KEYS_NOT_INCREASING,
                         "%s: %llu elements without a bufferView and %llu sparse ones: zeros repeat", what,
                         (unsigned long long)count, (unsigned long long)backed);
    if (!amx__size_mad((size_t)count, l->element_size, 0, &bytes) || bytes > d->opt.max_file_size)
        return amx__fail(d->err, AMX_ERR_LIMIT, "%s: %llu elements of %zu bytes, more than max_file_size", what,
                         (unsigned long long)count, l->element_size);
    return AMX_OK;
}

/* Elements the data of the accessor gives: all with a bufferView, else the
 * sparse ones (their count as written, checked when the sparse part is read;
 * a malformed count counts as all, leaving the error to that check). */
static uint64_t backed_elements(const cJSON *acc, uint64_t count)
{
    if (cJSON_GetObjectItemCaseSensitive(acc, "bufferView"))
        return count;
    const cJSON *sparse = cJSON_GetObjectItemCaseSensitive(acc, "sparse");
    if (!sparse)
        return 0;
    const cJSON *n = cJSON_GetObjectItemCaseSensitive(sparse, "count");
    return cJSON_IsNumber(n) && n->valuedouble >= 0 && n->valuedouble < (double)count ? (uint64_t)n->valuedouble
                                                                                        : count;
}

static bool has_meshopt(const cJSON *view)
{
    const cJSON *ext = cJSON_GetObjectItemCaseSensitive(view, "extensions");
    return cJSON_GetObjectItemCaseSensitive(ext, "EXT_meshopt_compression") ||
           cJSON_GetObjectItemCaseSensitive(ext, "KHR_meshopt_compression");
}

/* The bytes of buffer view `index`, checked to lie inside its buffer. */
static amx_result view_bytes(amx_gltf_doc *d, uint32_t index, gltf_bytes *out)
{
    char what[AMX_GLTF_WHAT_SIZE];
    snprintf(what, sizeof what, "buffer view %u", index);
    const cJSON *view = d->views[index];
    uint32_t buffer;
    uint64_t offset, length, stride;
    amx_result r = amx__gltf_index(d, view, "buffer", d->buffer_count, true, &buffer, what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, view, "byteOffset", false, 0, 0, SIZE_MAX, &offset, what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, view, "byteLength", true, 0, 1, SIZE_MAX, &length, what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, view, "byteStride", false, 0, 4, 252, &stride, what);
    if (r != AMX_OK)
        return r;
    if (stride % 4 != 0)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: byteStride %llu is not a multiple of 4", what,
                         (unsigned long long)stride);
    if (has_meshopt(view))
        return amx__fail(d->err, AMX_ERR_UNSUPPORTED, "%s: meshopt compression is not supported", what);
    const unsigned char *data;
    size_t size;
    r = amx__gltf_buffer_get(d, buffer, &data, &size);
    if (r != AMX_OK)
        return r;
    if (offset > size || length > size - offset)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA,
                         "%s: bytes %llu..%llu lie outside buffer %u (%zu bytes)", what,
                         (unsigned long long)offset, (unsigned long long)(offset + length), buffer, size);
    out->data = data + offset;
    out->size = (size_t)length;
    out->stride = (size_t)stride;
    return AMX_OK;
}

/* Elements [0, count) of a layout at `offset` inside `bytes`, `stride` apart:
 * checks the span fits and returns its start. */
static amx_result span_in_view(amx_gltf_doc *d, const gltf_bytes *bytes, uint64_t offset, size_t stride,
                               size_t count, size_t element_size, const unsigned char **start, const char *what)
{
    size_t need;
    if (!amx__size_mad(count - 1, stride, element_size, &need) || offset > bytes->size ||
        need > bytes->size - offset)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA,
                         "%s: %zu elements at byte %llu (stride %zu) exceed its buffer view (%zu bytes)", what,
                         count, (unsigned long long)offset, stride, bytes->size);
    *start = bytes->data + offset;
    return AMX_OK;
}

static amx_result read_dense(amx_gltf_doc *d, const cJSON *acc, const gltf_layout *l, size_t count, float *dst,
                             const char *what)
{
    uint32_t view_index;
    uint64_t offset;
    amx_result r = amx__gltf_index(d, acc, "bufferView", d->view_count, false, &view_index, what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, acc, "byteOffset", false, 0, 0, SIZE_MAX, &offset, what);
    if (r != AMX_OK)
        return r;
    size_t floats = count * l->rows * l->columns;
    if (view_index == AMX_GLTF_NONE) {
        memset(dst, 0, floats * sizeof *dst);
        return AMX_OK;
    }
    gltf_bytes bytes;
    r = view_bytes(d, view_index, &bytes);
    if (r != AMX_OK)
        return r;
    size_t stride = bytes.stride ? bytes.stride : l->element_size;
    if (stride < l->element_size)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA,
                         "%s: byteStride %zu of buffer view %u is below the %zu-byte element", what, stride,
                         view_index, l->element_size);
    const unsigned char *p = NULL;
    r = span_in_view(d, &bytes, offset, stride, count, l->element_size, &p, what);
    if (r != AMX_OK)
        return r;
    size_t per = (size_t)l->rows * l->columns;
    for (size_t i = 0; i < count; i++)
        decode_element(p + i * stride, l, dst + i * per);
    return AMX_OK;
}

/* A sparse part ("indices" or "values"): its view bytes and start. */
static amx_result sparse_part(amx_gltf_doc *d, const cJSON *sparse, const char *key, size_t count,
                              size_t element_size, const unsigned char **start, const char *what)
{
    char part_what[AMX_GLTF_WHAT_SIZE + 16];
    snprintf(part_what, sizeof part_what, "%s sparse %s", what, key);
    const cJSON *part = cJSON_GetObjectItemCaseSensitive(sparse, key);
    if (!cJSON_IsObject(part))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: missing or not an object", part_what);
    uint32_t view_index;
    uint64_t offset;
    amx_result r = amx__gltf_index(d, part, "bufferView", d->view_count, true, &view_index, part_what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, part, "byteOffset", false, 0, 0, SIZE_MAX, &offset, part_what);
    gltf_bytes bytes;
    if (r == AMX_OK)
        r = view_bytes(d, view_index, &bytes);
    if (r == AMX_OK)
        r = span_in_view(d, &bytes, offset, element_size, count, element_size, start, part_what);
    return r;
}

static amx_result sparse_index_size(amx_gltf_doc *d, const cJSON *indices, uint32_t *type, const char *what)
{
    uint64_t ct;
    amx_result r = amx__gltf_uint(d, indices, "componentType", true, 0, 0, UINT32_MAX, &ct, what);
    if (r != AMX_OK)
        return r;
    if (ct != AMX_GLTF_UNSIGNED_BYTE && ct != AMX_GLTF_UNSIGNED_SHORT && ct != AMX_GLTF_UNSIGNED_INT)
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: sparse indices componentType %llu is not an unsigned type",
                         what, (unsigned long long)ct);
    *type = (uint32_t)ct;
    return AMX_OK;
}

static uint32_t read_index(const unsigned char *p, uint32_t type)
{
    if (type == AMX_GLTF_UNSIGNED_BYTE)
        return p[0];
    return type == AMX_GLTF_UNSIGNED_SHORT ? amx__gltf_u16le(p) : amx__gltf_u32le(p);
}

/* Replaces the elements listed by the sparse substitution. */
static amx_result apply_sparse(amx_gltf_doc *d, const cJSON *sparse, const gltf_layout *l, uint32_t count,
                               float *dst, const char *what)
{
    if (!cJSON_IsObject(sparse))
        return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: 'sparse' is not an object", what);
    uint64_t n;
    amx_result r = amx__gltf_uint(d, sparse, "count", true, 0, 1, count, &n, what);
    const cJSON *indices_obj = cJSON_GetObjectItemCaseSensitive(sparse, "indices");
    uint32_t index_type = 0;
    if (r == AMX_OK && !cJSON_IsObject(indices_obj))
        r = amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: sparse 'indices' missing or not an object", what);
    if (r == AMX_OK)
        r = sparse_index_size(d, indices_obj, &index_type, what);
    const unsigned char *indices = NULL, *values = NULL;
    if (r == AMX_OK)
        r = sparse_part(d, sparse, "indices", (size_t)n, component_size(index_type), &indices, what);
    if (r == AMX_OK)
        r = sparse_part(d, sparse, "values", (size_t)n, l->element_size, &values, what);
    if (r != AMX_OK)
        return r;
    size_t per = (size_t)l->rows * l->columns, isize = component_size(index_type);
    for (size_t e = 0; e < n; e++) {
        uint32_t at = read_index(indices + e * isize, index_type);
        if (at >= count)
            return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "%s: sparse index %u (entry %zu) >= count %u", what, at,
                             e, count);
        if (e > 0 && at <= read_index(indices + (e - 1) * isize, index_type))
            return amx__fail(d->err, AMX_ERR_INVALID_DATA, "%s: sparse indices not strictly increasing at entry %zu",
                             what, e);
        decode_element(values + e * l->element_size, l, dst + (size_t)at * per);
    }
    return AMX_OK;
}

static amx_result read_into(amx_gltf_doc *d, const cJSON *acc, const gltf_layout *l, uint32_t count,
                            float *dst, const char *what)
{
    amx_result r = read_dense(d, acc, l, count, dst, what);
    const cJSON *sparse = cJSON_GetObjectItemCaseSensitive(acc, "sparse");
    if (r == AMX_OK && sparse)
        r = apply_sparse(d, sparse, l, count, dst, what);
    return r;
}

amx_result amx__gltf_accessor_read(amx_gltf_doc *d, uint32_t index, const amx_gltf_accessor_rule *rule,
                                   amx_gltf_floats *out, const char *what)
{
    char acc_what[AMX_GLTF_WHAT_SIZE + 24];
    snprintf(acc_what, sizeof acc_what, "%s (accessor %u)", what, index);
    if (index >= d->accessor_count)
        return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "%s: out of range (%u accessors)", acc_what,
                         d->accessor_count);
    const cJSON *acc = d->accessors[index];
    gltf_layout l;
    amx_gltf_type type = AMX_GLTF_SCALAR;
    uint64_t count = 0;
    amx_result r = parse_layout(d, acc, &l, &type, acc_what);
    if (r == AMX_OK)
        r = amx__gltf_uint(d, acc, "count", true, 0, 1, UINT32_MAX, &count, acc_what);
    if (r == AMX_OK)
        r = check_rule(d, &l, type, count, backed_elements(acc, count), rule, acc_what);
    if (r != AMX_OK)
        return r;
    uint32_t components = l.rows * l.columns;
    float *v = (float *)amx__gltf_alloc_array(d, (size_t)count * components, sizeof(float));
    if (!v)
        return amx__gltf_oom(d, acc_what);
    r = read_into(d, acc, &l, (uint32_t)count, v, acc_what);
    if (r != AMX_OK) {
        amx__gltf_free_array(d, v, (size_t)count * components, sizeof(float));
        return r;
    }
    out->v = v;
    out->count = (uint32_t)count;
    out->components = components;
    return AMX_OK;
}

amx_result amx__gltf_accessor_count(amx_gltf_doc *d, uint32_t index, uint32_t *count, const char *what)
{
    char acc_what[AMX_GLTF_WHAT_SIZE + 24];
    snprintf(acc_what, sizeof acc_what, "%s (accessor %u)", what, index);
    if (index >= d->accessor_count)
        return amx__fail(d->err, AMX_ERR_INDEX_RANGE, "%s: out of range (%u accessors)", acc_what,
                         d->accessor_count);
    uint64_t n;
    amx_result r = amx__gltf_uint(d, d->accessors[index], "count", true, 0, 1, UINT32_MAX, &n, acc_what);
    if (r == AMX_OK)
        *count = (uint32_t)n;
    return r;
}

void amx__gltf_floats_free(amx_gltf_doc *d, amx_gltf_floats *f)
{
    if (f->v)
        amx__gltf_free_array(d, f->v, (size_t)f->count * f->components, sizeof(float));
    f->v = NULL;
    f->count = 0;
}
