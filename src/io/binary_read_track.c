/* The binary reader's tracks: header and flags, the plan pass's layout (from
 * the kind, type, key count, flags and string lengths), the build pass's
 * decoding straight into the track's place in the block, the stored-form
 * check of quaternions, and amx__track_validate + amx__track_build_at. */
#include <string.h>

#include "io/binary_internal.h"
#include "io/binary_reader.h"
#include "track/track_internal.h"

typedef struct track_head {
    amx_track_kind kind;
    amx_type type;
    unsigned flags;
    uint32_t key_count;
    float range_begin, range_end;
} track_head;

/* Bytes of one key value in the file (strings: at least their length field). */
static size_t file_value_bytes(amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
    case AMX_TYPE_STRING:
        return 4;
    case AMX_TYPE_VEC3:
        return 12;
    case AMX_TYPE_QUAT:
        return 16;
    case AMX_TYPE_BOOL:
        return 1;
    case AMX_TYPE_COUNT:
        break;
    }
    return 0;
}

static size_t min_key_bytes(const track_head *h)
{
    size_t dim = amx__track_type_dim(h->type), n = 4 + file_value_bytes(h->type);
    if (h->flags & AMX__TRACK_FLAG_TANGENTS)
        n += 8 * dim;
    if (h->flags & AMX__TRACK_FLAG_STEP)
        n += 1;
    if (h->flags & AMX__TRACK_FLAG_TCB)
        n += 20;
    return n;
}

/* Flags the kind and type allow, as the writer sets them. */
static amx_result check_track_flags(amx__bin_loader *ld, const track_head *h)
{
    const char *kind = amx_track_kind_name(h->kind);
    bool bezier = h->kind == AMX_TRACK_KIND_BEZIER;
    if (h->flags & ~(unsigned)AMX__TRACK_FLAGS_ALL)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "unknown track flags 0x%02x", h->flags);
    if (h->kind == AMX_TRACK_KIND_DEFAULT && h->flags != 0)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "flags 0x%02x on a default track", h->flags);
    if ((h->flags & (AMX__TRACK_FLAG_TANGENTS | AMX__TRACK_FLAG_STEP)) && !bezier)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "tangent or step flags on a %s track", kind);
    if ((h->flags & AMX__TRACK_FLAG_TCB) && h->kind != AMX_TRACK_KIND_TCB)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "TCB flag on a %s track", kind);
    if (bezier && h->type != AMX_TYPE_QUAT && !(h->flags & AMX__TRACK_FLAG_TANGENTS))
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "bezier %s track without tangents", amx_type_name(h->type));
    return AMX_OK;
}

static amx_result read_track_head(amx__bin_loader *ld, track_head *h)
{
    uint8_t kind = 0, type = 0, flags = 0;
    AMX__TRY(amx__bin_u8(ld, &kind, "track kind"));
    AMX__TRY(amx__bin_u8(ld, &type, "track type"));
    AMX__TRY(amx__bin_u8(ld, &flags, "track flags"));
    if (kind >= AMX_TRACK_KIND_COUNT)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "unknown track kind %u", (unsigned)kind);
    if (type >= AMX_TYPE_COUNT)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "unknown value type %u", (unsigned)type);
    memset(h, 0, sizeof *h);
    h->kind = (amx_track_kind)kind;
    h->type = (amx_type)type;
    h->flags = flags;
    AMX__TRY(check_track_flags(ld, h));
    if (h->kind == AMX_TRACK_KIND_DEFAULT)
        return AMX_OK;
    AMX__TRY(amx__bin_u32(ld, &h->key_count, "key count"));
    if (h->key_count > AMX_TRACK_MAX_KEYS)
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "%u keys (limit %u)", h->key_count, AMX_TRACK_MAX_KEYS);
    if (h->flags & AMX__TRACK_FLAG_RANGE) {
        AMX__TRY(amx__bin_f32(ld, &h->range_begin, "range"));
        AMX__TRY(amx__bin_f32(ld, &h->range_end, "range"));
    }
    return amx__bin_fits(ld, h->key_count, min_key_bytes(h), "keys");
}

/* Bytes of the strings (with their NULs) of a string track, read ahead. */
static amx_result scan_strings(amx__bin_loader *ld, const track_head *h, size_t *total)
{
    amx__cursor c = ld->cur;
    size_t n = h->kind == AMX_TRACK_KIND_DEFAULT ? 1 : h->key_count, sum = 0;
    if (h->kind != AMX_TRACK_KIND_DEFAULT && !amx__cur_bytes(&c, NULL, 4 * n))
        return amx__bin_truncated(ld, "key times");
    for (size_t k = 0; k < n; k++) {
        uint32_t len;
        if (!amx__cur_u32(&c, &len) || !amx__cur_bytes(&c, NULL, len))
            return amx__bin_truncated(ld, "string values");
        amx__bin_string_ref s = {NULL, len};
        if (!amx__bin_add_string(&sum, s))
            return amx__bin_fail(ld, AMX_ERR_LIMIT, "strings too large");
    }
    *total = sum;
    return AMX_OK;
}

/* count bytes that must be 0 or 1, into dst (NULL: only checked). */
static amx_result read_bools(amx__bin_loader *ld, bool *dst, size_t count, const char *what)
{
    const unsigned char *src = ld->cur.p;
    if (!amx__cur_bytes(&ld->cur, NULL, count))
        return amx__bin_truncated(ld, what);
    for (size_t i = 0; i < count; i++) {
        if (src[i] > 1u)
            return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "%s byte %zu is %u (0 or 1 expected)", what, i,
                                 (unsigned)src[i]);
        if (dst)
            dst[i] = src[i] != 0;
    }
    return AMX_OK;
}

/* count strings: pointers into keys[], bytes into strings (both NULL in the plan pass). */
static amx_result read_string_keys(amx__bin_loader *ld, size_t count, const char **keys, char *strings)
{
    for (size_t k = 0; k < count; k++) {
        amx__bin_string_ref s;
        AMX__TRY(amx__bin_string(ld, &s, "string value"));
        if (keys) {
            memcpy(strings, s.bytes, s.len);
            strings[s.len] = '\0';
            keys[k] = strings;
            strings += (size_t)s.len + 1u;
        }
    }
    return AMX_OK;
}

/* count key values of type into keys (and strings); NULL in the plan pass. */
static amx_result read_values(amx__bin_loader *ld, amx_type type, size_t count, unsigned char *keys,
                              unsigned char *strings)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
        return amx__bin_words(ld, keys, count, "key values");
    case AMX_TYPE_VEC3:
        return amx__bin_words(ld, keys, 3 * count, "key values");
    case AMX_TYPE_QUAT: /* amx_quat or amx_angle_axis */
        return amx__bin_words(ld, keys, 4 * count, "key values");
    case AMX_TYPE_RGBA:
        return amx__cur_bytes(&ld->cur, keys, 4 * count) ? AMX_OK : amx__bin_truncated(ld, "key values");
    case AMX_TYPE_BOOL:
        return read_bools(ld, (bool *)(void *)keys, count, "bool value");
    case AMX_TYPE_STRING:
        return read_string_keys(ld, count, (const char **)(void *)keys, (char *)strings);
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_OK;
}

/* The value of a DEFAULT track; a string goes to string_bytes (NULL in the plan pass). */
static amx_result read_default(amx__bin_loader *ld, amx_type type, amx_value *v, unsigned char *string_bytes)
{
    memset(v, 0, sizeof *v);
    v->type = type;
    switch (type) {
    case AMX_TYPE_FLOAT:
        return amx__bin_words(ld, &v->as.f, 1, "default value");
    case AMX_TYPE_VEC3:
        return amx__bin_words(ld, &v->as.v3, 3, "default value");
    case AMX_TYPE_QUAT:
        return amx__bin_words(ld, &v->as.q, 4, "default value");
    case AMX_TYPE_INT:
        return amx__bin_words(ld, &v->as.i, 1, "default value");
    case AMX_TYPE_RGBA:
        return amx__cur_bytes(&ld->cur, &v->as.c, 4) ? AMX_OK : amx__bin_truncated(ld, "default value");
    case AMX_TYPE_BOOL:
        return read_bools(ld, &v->as.b, 1, "default value");
    case AMX_TYPE_STRING: {
        const char *s = "";
        AMX__TRY(read_string_keys(ld, 1, string_bytes ? &s : NULL, (char *)string_bytes));
        v->as.s = s;
        return AMX_OK;
    }
    case AMX_TYPE_COUNT:
        break;
    }
    return AMX_OK;
}

/* The arrays of a keyed track, decoded into the block laid out by l (mem NULL: skipped). */
static amx_result read_track_keys(amx__bin_loader *ld, const track_head *h, unsigned char *mem,
                                  const amx__track_layout *l)
{
    size_t n = h->key_count, dim = amx__track_type_dim(h->type);
#define AMX__AT(field) (mem ? mem + l->field : NULL)
    AMX__TRY(amx__bin_words(ld, AMX__AT(times), n, "key times"));
    AMX__TRY(read_values(ld, h->type, n, AMX__AT(keys), AMX__AT(string_bytes)));
    if (h->flags & AMX__TRACK_FLAG_TANGENTS) {
        AMX__TRY(amx__bin_words(ld, AMX__AT(in_tangents), n * dim, "in tangents"));
        AMX__TRY(amx__bin_words(ld, AMX__AT(out_tangents), n * dim, "out tangents"));
    }
    if (h->flags & AMX__TRACK_FLAG_STEP)
        AMX__TRY(read_bools(ld, (bool *)(void *)AMX__AT(step), n, "step flag"));
    if (h->flags & AMX__TRACK_FLAG_TCB)
        AMX__TRY(amx__bin_words(ld, AMX__AT(tcb), 5 * n, "TCB parameters"));
#undef AMX__AT
    return AMX_OK;
}

/* Points a desc's arrays at the ones decoded into the block. */
static void point_desc_at_block(amx_track_desc *d, const track_head *h, unsigned char *mem, const amx__track_layout *l)
{
    d->times = (const float *)(void *)(mem + l->times);
    d->values.f = (const float *)(void *)(mem + l->keys); /* every member is an array pointer */
    switch (h->type) {
    case AMX_TYPE_VEC3:
        d->values.v3 = (const amx_vec3 *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_QUAT:
        if (h->kind == AMX_TRACK_KIND_TCB)
            d->values.aa = (const amx_angle_axis *)(void *)(mem + l->keys);
        else
            d->values.q = (const amx_quat *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_INT:
        d->values.i = (const int32_t *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_RGBA:
        d->values.c = (const amx_rgba *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_BOOL:
        d->values.b = (const bool *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_STRING:
        d->values.s = (const char *const *)(void *)(mem + l->keys);
        break;
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_COUNT:
        break;
    }
    if (l->in_tangents) {
        d->in_tangents = (const float *)(void *)(mem + l->in_tangents);
        d->out_tangents = (const float *)(void *)(mem + l->out_tangents);
    }
    if (l->step)
        d->step = (const bool *)(void *)(mem + l->step);
    if (l->tcb)
        d->tcb = (const amx_tcb *)(void *)(mem + l->tcb);
}

/* Quaternions are stored normalised (amx__quat_canonical leaves them as they are). */
static amx_result check_stored_quats(amx__bin_loader *ld, const amx_track_desc *d)
{
    if (d->type != AMX_TYPE_QUAT || d->kind == AMX_TRACK_KIND_TCB)
        return AMX_OK;
    if (d->kind == AMX_TRACK_KIND_DEFAULT)
        return amx__quat_is_unit(d->default_value.as.q)
                   ? AMX_OK
                   : amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "default quaternion not normalised");
    for (uint32_t k = 0; k < d->key_count; k++)
        if (!amx__quat_is_unit(d->values.q[k]))
            return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "quaternion not normalised at key %u", k);
    return AMX_OK;
}

static amx_result build_track(amx__bin_loader *ld, const amx_track_desc *d, unsigned char *mem,
                              const amx__track_layout *l, amx_track **out)
{
    amx_error inner = {AMX_OK, ""};
    amx_result r = amx__track_validate(d, &inner);
    if (r != AMX_OK)
        return amx__bin_rethrow(ld, r, &inner);
    AMX__TRY(check_stored_quats(ld, d));
    return amx__bin_rethrow(ld, amx__track_build_at(mem, d, l, NULL, out, &inner), &inner);
}

amx_result amx__bin_read_track(amx__bin_loader *ld, amx_track **out)
{
    track_head h;
    amx__track_shape shape;
    amx__track_layout l;
    unsigned char *mem = NULL;
    AMX__TRY(read_track_head(ld, &h));
    memset(&shape, 0, sizeof shape);
    shape.kind = h.kind;
    shape.type = h.type;
    shape.key_count = h.key_count;
    shape.tangents = (h.flags & AMX__TRACK_FLAG_TANGENTS) != 0;
    shape.step = (h.flags & AMX__TRACK_FLAG_STEP) != 0;
    shape.tcb = (h.flags & AMX__TRACK_FLAG_TCB) != 0;
    if (h.type == AMX_TYPE_STRING)
        AMX__TRY(scan_strings(ld, &h, &shape.string_bytes));
    if (!amx__track_layout_compute(&shape, &l))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "track too large for the address space");
    AMX__TRY(amx__bin_take_object(ld, l.size, &mem));

    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = h.kind;
    d.type = h.type;
    d.key_count = h.key_count;
    d.loop = (h.flags & AMX__TRACK_FLAG_LOOP) != 0;
    d.range_unlocked = (h.flags & AMX__TRACK_FLAG_RANGE) != 0;
    d.range_begin = h.range_begin;
    d.range_end = h.range_end;
    if (h.kind == AMX_TRACK_KIND_DEFAULT)
        AMX__TRY(read_default(ld, h.type, &d.default_value, mem ? mem + l.string_bytes : NULL));
    else
        AMX__TRY(read_track_keys(ld, &h, mem, &l));
    if (!ld->building)
        return AMX_OK;
    if (h.kind != AMX_TRACK_KIND_DEFAULT)
        point_desc_at_block(&d, &h, mem, &l);
    return build_track(ld, &d, mem, &l, out);
}
