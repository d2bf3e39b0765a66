/* Track creation (one block per track, or a place in a loaded file's block),
 * freeing, accessors, static default tracks and key lookup. */
#include <stdalign.h>
#include <string.h>

#include "kernel/kernel_segment.h"
#include "track_internal.h"

/* ---- stored quaternions ---- */

/* |q|^2 of a unit float quaternion rounded component-wise is within ~2^-23 of
 * 1; the tolerance is four times that, so canonical(canonical(q)) == canonical(q). */
#define AMX__QUAT_UNIT_TOLERANCE 0x1p-21

bool amx__quat_is_unit(amx_quat q)
{
    double n2 = (double)q.x * (double)q.x + (double)q.y * (double)q.y + (double)q.z * (double)q.z +
                (double)q.w * (double)q.w;
    return fabs(n2 - 1.0) <= AMX__QUAT_UNIT_TOLERANCE;
}

amx_quat amx__quat_canonical(amx_quat q) { return amx__quat_is_unit(q) ? q : amx_quat_normalize(q); }

/* ---- layout of the block ---- */

size_t amx__track_key_size(amx_track_kind kind, amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
        return sizeof(float);
    case AMX_TYPE_VEC3:
        return sizeof(amx_vec3);
    case AMX_TYPE_QUAT:
        return kind == AMX_TRACK_KIND_TCB ? sizeof(amx_angle_axis) : sizeof(amx_quat);
    case AMX_TYPE_INT:
        return sizeof(int32_t);
    case AMX_TYPE_RGBA:
        return sizeof(amx_rgba);
    case AMX_TYPE_BOOL:
        return sizeof(bool);
    case AMX_TYPE_STRING:
        return sizeof(char *);
    case AMX_TYPE_COUNT:
        break;
    }
    return 0;
}

/* Array of count elements of elem bytes; records its offset in *start. */
static bool carve(size_t *at, size_t count, size_t elem, size_t align, size_t *start)
{
    size_t bytes;
    return amx__size_mad(count, elem, 0, &bytes) && amx__size_carve(at, bytes, align, start);
}

/* Bytes of every string with its terminator; false on overflow. */
static bool total_string_bytes(const amx_track_desc *d, size_t *out)
{
    if (d->kind == AMX_TRACK_KIND_DEFAULT)
        return amx__size_mad(1, strlen(d->default_value.as.s), 1, out);
    size_t sum = 0;
    for (uint32_t k = 0; k < d->key_count; k++) {
        size_t len = strlen(d->values.s[k]);
        if (len >= SIZE_MAX - sum)
            return false;
        sum += len + 1;
    }
    *out = sum;
    return true;
}

bool amx__track_shape_of(const amx_track_desc *d, amx__track_shape *out)
{
    memset(out, 0, sizeof *out);
    out->kind = d->kind;
    out->type = d->type;
    out->key_count = d->kind == AMX_TRACK_KIND_DEFAULT ? 0 : d->key_count;
    out->tangents = d->kind == AMX_TRACK_KIND_BEZIER && d->in_tangents != NULL;
    out->step = d->kind == AMX_TRACK_KIND_BEZIER && d->step != NULL;
    out->tcb = d->kind == AMX_TRACK_KIND_TCB && d->tcb != NULL;
    return d->type != AMX_TYPE_STRING || total_string_bytes(d, &out->string_bytes);
}

static bool layout_precomputed(const amx__track_shape *s, size_t *at, amx__track_layout *l)
{
    size_t n = s->key_count, dim = amx__track_type_dim(s->type);
    bool ok = true;
    if (s->kind == AMX_TRACK_KIND_TCB) {
        ok = ok && carve(at, n, sizeof(amx__tcb_ease), alignof(amx__tcb_ease), &l->ease);
        if (s->type == AMX_TYPE_QUAT) {
            ok = ok && carve(at, n, sizeof(amx_quat), alignof(amx_quat), &l->quats);
            ok = ok && carve(at, n, sizeof(amx_quat), alignof(amx_quat), &l->quat_a);
            ok = ok && carve(at, n, sizeof(amx_quat), alignof(amx_quat), &l->quat_b);
            ok = ok && carve(at, n, sizeof(amx_angle_axis), alignof(amx_angle_axis), &l->rel);
        } else {
            ok = ok && carve(at, n * dim, sizeof(float), alignof(float), &l->tan_in);
            ok = ok && carve(at, n * dim, sizeof(float), alignof(float), &l->tan_out);
        }
    }
    if (s->kind == AMX_TRACK_KIND_BEZIER && s->type == AMX_TYPE_QUAT && !s->tangents) {
        ok = ok && carve(at, n, sizeof(amx_quat), alignof(amx_quat), &l->quats);
        ok = ok && carve(at, n, sizeof(amx_quat), alignof(amx_quat), &l->quat_a);
    }
    return ok;
}

static bool layout_keyed(const amx__track_shape *s, size_t *at, amx__track_layout *l)
{
    size_t n = s->key_count, dim = amx__track_type_dim(s->type);
    bool ok = carve(at, n, sizeof(float), alignof(float), &l->times);
    ok = ok && carve(at, n, amx__track_key_size(s->kind, s->type), alignof(void *), &l->keys);
    if (s->type == AMX_TYPE_STRING)
        ok = ok && carve(at, s->string_bytes, 1, 1, &l->string_bytes);
    if (s->tangents) {
        ok = ok && carve(at, n * dim, sizeof(float), alignof(float), &l->in_tangents);
        ok = ok && carve(at, n * dim, sizeof(float), alignof(float), &l->out_tangents);
    }
    if (s->step)
        ok = ok && carve(at, n, sizeof(bool), alignof(bool), &l->step);
    if (s->tcb)
        ok = ok && carve(at, n, sizeof(amx_tcb), alignof(amx_tcb), &l->tcb);
    return ok && layout_precomputed(s, at, l);
}

bool amx__track_layout_compute(const amx__track_shape *s, amx__track_layout *l)
{
    size_t at = sizeof(amx_track);
    memset(l, 0, sizeof *l);
    bool ok = true;
    if (s->kind != AMX_TRACK_KIND_DEFAULT)
        ok = layout_keyed(s, &at, l);
    else if (s->type == AMX_TYPE_STRING)
        ok = carve(&at, s->string_bytes, 1, 1, &l->string_bytes);
    l->size = at;
    return ok;
}

/* ---- filling the block ---- */

/* memcpy, except when the source already is the destination (the loader
 * decodes a file's arrays straight into the block). */
static void copy_into(void *dst, const void *src, size_t bytes)
{
    if (dst != src && bytes > 0)
        memcpy(dst, src, bytes);
}

static void copy_strings(const amx_track_desc *d, unsigned char *block, const amx__track_layout *l)
{
    const char **ptrs = (const char **)(void *)(block + l->keys);
    char *bytes = (char *)(block + l->string_bytes);
    for (uint32_t k = 0; k < d->key_count; k++) {
        const char *s = d->values.s[k];
        size_t n = strlen(s) + 1;
        copy_into(bytes, s, n);
        ptrs[k] = bytes;
        bytes += n;
    }
}

static void copy_keys(amx_track *t, const amx_track_desc *d, unsigned char *block, const amx__track_layout *l)
{
    size_t n = d->key_count, dim = t->dim;
    copy_into(block + l->times, d->times, n * sizeof(float));
    t->times = (const float *)(void *)(block + l->times);
    t->keys.any = block + l->keys;
    if (d->type == AMX_TYPE_STRING) {
        copy_strings(d, block, l);
    } else if (d->type == AMX_TYPE_QUAT && d->kind != AMX_TRACK_KIND_TCB) {
        amx_quat *q = (amx_quat *)(void *)(block + l->keys);
        for (size_t k = 0; k < n; k++)
            q[k] = amx__quat_canonical(d->values.q[k]);
    } else {
        copy_into(block + l->keys, d->values.f, n * amx__track_key_size(d->kind, d->type));
    }
    if (l->in_tangents) {
        copy_into(block + l->in_tangents, d->in_tangents, n * dim * sizeof(float));
        copy_into(block + l->out_tangents, d->out_tangents, n * dim * sizeof(float));
        t->in_tangents = (const float *)(void *)(block + l->in_tangents);
        t->out_tangents = (const float *)(void *)(block + l->out_tangents);
    }
    if (l->step) {
        copy_into(block + l->step, d->step, n * sizeof(bool));
        t->step = (const bool *)(void *)(block + l->step);
    }
    if (l->tcb) {
        copy_into(block + l->tcb, d->tcb, n * sizeof(amx_tcb));
        t->tcb = (const amx_tcb *)(void *)(block + l->tcb);
    }
}

static void set_range(amx_track *t, const amx_track_desc *d)
{
    float first = d->times[0], last = d->times[d->key_count - 1];
    t->loop = d->loop;
    t->range_unlocked = d->range_unlocked;
    t->range_begin = d->range_unlocked ? d->range_begin : first;
    t->range_end = d->range_unlocked ? d->range_end : last;
    t->period = (double)t->range_end - (double)t->range_begin;
    t->loop_gap = t->period - ((double)last - (double)first);
    if (t->loop_gap < 0.0)
        t->loop_gap = 0.0; /* cannot happen (rounding is monotonic); kept as a guard */
}

static void fill_default(amx_track *t, const amx_track_desc *d, unsigned char *block, const amx__track_layout *l)
{
    t->loop = true;
    t->default_value = d->default_value;
    if (d->type == AMX_TYPE_QUAT)
        t->default_value.as.q = amx__quat_canonical(d->default_value.as.q);
    if (d->type == AMX_TYPE_STRING) {
        char *copy = (char *)(block + l->string_bytes);
        copy_into(copy, d->default_value.as.s, strlen(d->default_value.as.s) + 1);
        t->default_value.as.s = copy;
    }
}

static void fill_track(amx_track *t, const amx_track_desc *d, const amx_allocator *a, const amx__track_layout *l)
{
    unsigned char *block = (unsigned char *)t;
    t->kind = d->kind;
    t->type = d->type;
    t->key_count = d->kind == AMX_TRACK_KIND_DEFAULT ? 0 : d->key_count;
    t->dim = amx__track_type_dim(d->type);
    if (a) {
        t->allocator = *a;
        t->block_size = l->size;
    }
    if (d->kind == AMX_TRACK_KIND_DEFAULT) {
        fill_default(t, d, block, l);
        return;
    }
    copy_keys(t, d, block, l);
    set_range(t, d);
    t->smooth_quat = d->kind == AMX_TRACK_KIND_BEZIER && d->type == AMX_TYPE_QUAT && !d->in_tangents;
}

/* Writable views of the precomputed arrays, also stored in the track. */
static amx__track_build bind_precomputed(amx_track *t, const amx__track_layout *l)
{
    unsigned char *block = (unsigned char *)t;
    amx__track_build b = {t, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
    if (l->tan_in) {
        b.tan_in = (float *)(void *)(block + l->tan_in);
        b.tan_out = (float *)(void *)(block + l->tan_out);
    }
    if (l->ease)
        b.ease = (amx__tcb_ease *)(void *)(block + l->ease);
    if (l->quats)
        b.quats = (amx_quat *)(void *)(block + l->quats);
    if (l->quat_a)
        b.quat_a = (amx_quat *)(void *)(block + l->quat_a);
    if (l->quat_b)
        b.quat_b = (amx_quat *)(void *)(block + l->quat_b);
    if (l->rel)
        b.rel = (amx_angle_axis *)(void *)(block + l->rel);
    t->tan_in = b.tan_in, t->tan_out = b.tan_out, t->ease = b.ease;
    t->quats = b.quats, t->quat_a = b.quat_a, t->quat_b = b.quat_b, t->rel = b.rel;
    return b;
}

/* Precomputes the evaluation data; may reject values whose tangents overflow. */
static amx_result compile_track(amx_track *t, const amx__track_layout *l, amx_error *err)
{
    amx__track_build b = bind_precomputed(t, l);
    if (t->kind == AMX_TRACK_KIND_TCB) {
        amx__tcb_compile_ease(&b);
        if (t->type == AMX_TYPE_QUAT) {
            amx__tcb_quat_compile(&b);
            return AMX_OK;
        }
        return amx__tcb_compile_tangents(&b, err);
    }
    if (t->kind == AMX_TRACK_KIND_BEZIER) {
        if (t->smooth_quat) {
            amx__smooth_quat_compile(&b);
            return AMX_OK;
        }
        return amx__bezier_check_handles(t, err);
    }
    return AMX_OK;
}

amx_result amx__track_build_at(void *mem, const amx_track_desc *d, const amx__track_layout *l,
                               const amx_allocator *a, amx_track **out, amx_error *err)
{
    amx_track *t = (amx_track *)mem;
    memset(t, 0, sizeof *t);
    fill_track(t, d, a, l);
    amx_result r = compile_track(t, l, err);
    if (r == AMX_OK)
        *out = t;
    return r;
}

amx_result amx_track_create(const amx_track_desc *desc, const amx_allocator *allocator, amx_track **out,
                            amx_error *err)
{
    amx_allocator a;
    amx__track_shape shape;
    amx__track_layout layout;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "NULL track description or output");
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "allocator sets only one of alloc/free");
    amx_result r = amx__track_validate(desc, err);
    if (r != AMX_OK)
        return r;
    if (!amx__track_shape_of(desc, &shape) || !amx__track_layout_compute(&shape, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "track size overflows");
    void *block = amx__alloc(&a, layout.size, alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "out of memory for a track of %zu bytes", layout.size);
    r = amx__track_build_at(block, desc, &layout, &a, out, err);
    if (r != AMX_OK)
        amx__free(&a, block, layout.size);
    return r;
}

amx_result amx_track_create_default(const amx_value *value, const amx_allocator *allocator, amx_track **out)
{
    if (!value)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_DEFAULT;
    d.type = value->type;
    d.default_value = *value;
    return amx_track_create(&d, allocator, out, NULL);
}

void amx_track_free(amx_track *track)
{
    if (!track || track->block_size == 0)
        return;
    amx_allocator a = track->allocator;
    amx__free(&a, track, track->block_size);
}

/* ---- library-owned default tracks ---- */

#define AMX__STATIC_DEFAULT(type_, dim_, member, ...)                                                        \
    {                                                                                                        \
        .kind = AMX_TRACK_KIND_DEFAULT, .type = type_, .dim = dim_, .loop = true,                            \
        .default_value = {.type = type_, .as = {.member = __VA_ARGS__}},                                      \
    }

static const amx_track default_zero_vec3 = AMX__STATIC_DEFAULT(AMX_TYPE_VEC3, 3, v3, {0.0f, 0.0f, 0.0f});
static const amx_track default_one_vec3 = AMX__STATIC_DEFAULT(AMX_TYPE_VEC3, 3, v3, {1.0f, 1.0f, 1.0f});
static const amx_track default_identity_quat =
    AMX__STATIC_DEFAULT(AMX_TYPE_QUAT, 4, q, {0.0f, 0.0f, 0.0f, 1.0f});
static const amx_track default_zero_float = AMX__STATIC_DEFAULT(AMX_TYPE_FLOAT, 1, f, 0.0f);

const amx_track *amx_track_default_zero_vec3(void) { return &default_zero_vec3; }
const amx_track *amx_track_default_one_vec3(void) { return &default_one_vec3; }
const amx_track *amx_track_default_identity_quat(void) { return &default_identity_quat; }
const amx_track *amx_track_default_zero_float(void) { return &default_zero_float; }

/* ---- accessors ---- */

amx_track_kind amx_track_get_kind(const amx_track *track) { return track->kind; }
amx_type amx_track_get_type(const amx_track *track) { return track->type; }
uint32_t amx_track_key_count(const amx_track *track) { return track->key_count; }
float amx_track_begin(const amx_track *track) { return track->range_begin; }
float amx_track_end(const amx_track *track) { return track->range_end; }
bool amx_track_loops(const amx_track *track) { return track->loop; }
bool amx_track_range_locked(const amx_track *track) { return !track->range_unlocked; }

float amx_track_key_time(const amx_track *track, uint32_t k)
{
    return k < track->key_count ? track->times[k] : 0.0f;
}

/* First key index with time >= t (strict: time > t) in [0, key_count]. */
static uint32_t bound(const amx_track *t, double w, bool strict)
{
    return amx__kernel_search(t->times, amx__key_times_floats, 0, t->key_count, w, strict);
}

void amx_track_keys_in_range(const amx_track *track, float t0, float t1, uint32_t *first, uint32_t *count)
{
    uint32_t lo = isnan(t0) ? 0 : bound(track, (double)t0, false);
    uint32_t hi = isnan(t1) ? lo : bound(track, (double)t1, true);
    *first = lo;
    *count = hi > lo ? hi - lo : 0;
}

static void desc_values(const amx_track *t, amx_track_desc *out)
{
    switch (t->type) {
    case AMX_TYPE_FLOAT:
        out->values.f = t->keys.f;
        break;
    case AMX_TYPE_VEC3:
        out->values.v3 = t->keys.v3;
        break;
    case AMX_TYPE_QUAT:
        if (t->kind == AMX_TRACK_KIND_TCB)
            out->values.aa = t->keys.aa;
        else
            out->values.q = t->keys.q;
        break;
    case AMX_TYPE_INT:
        out->values.i = t->keys.i;
        break;
    case AMX_TYPE_RGBA:
        out->values.c = t->keys.c;
        break;
    case AMX_TYPE_BOOL:
        out->values.b = t->keys.b;
        break;
    case AMX_TYPE_STRING:
        out->values.s = t->keys.s;
        break;
    case AMX_TYPE_COUNT:
        break;
    }
}

void amx_track_get_desc(const amx_track *track, amx_track_desc *out)
{
    memset(out, 0, sizeof *out);
    out->kind = track->kind;
    out->type = track->type;
    out->key_count = track->key_count;
    out->loop = track->loop;
    out->range_unlocked = track->range_unlocked;
    out->range_begin = track->range_begin;
    out->range_end = track->range_end;
    if (track->kind == AMX_TRACK_KIND_DEFAULT) {
        out->default_value = track->default_value;
        return;
    }
    out->times = track->times;
    desc_values(track, out);
    out->in_tangents = track->in_tangents;
    out->out_tangents = track->out_tangents;
    out->step = track->step;
    out->tcb = track->tcb;
}

const char *amx_track_kind_name(amx_track_kind kind)
{
    static const char *const names[AMX_TRACK_KIND_COUNT] = {"default", "constant", "linear", "bezier", "tcb"};
    return (unsigned)kind < AMX_TRACK_KIND_COUNT ? names[kind] : NULL;
}

/* ---- lookup ---- */

void amx__track_neighbours(const amx_track *t, uint32_t k, amx__neighbours *out)
{
    uint32_t last = t->key_count - 1;
    const float *tm = t->times;
    if (t->key_count < 2) {
        amx__neighbours none = {0, 0, 0.0f, 0.0f, false, false};
        *out = none;
        return;
    }
    out->has_prev = k > 0 || t->loop;
    out->has_next = k < last || t->loop;
    out->prev = k > 0 ? k - 1 : 0;
    out->next = k < last ? k + 1 : last;
    out->dt_in = k > 0 ? (float)((double)tm[k] - (double)tm[k - 1]) : 0.0f;
    out->dt_out = k < last ? (float)((double)tm[k + 1] - (double)tm[k]) : 0.0f;
    if (!t->loop)
        return;
    bool gap = t->loop_gap > 0.0;
    if (k == 0) {
        out->prev = gap ? last : last - 1;
        out->dt_in = gap ? (float)t->loop_gap : (float)((double)tm[last] - (double)tm[last - 1]);
    }
    if (k == last) {
        out->next = gap ? 0 : 1;
        out->dt_out = gap ? (float)t->loop_gap : (float)((double)tm[1] - (double)tm[0]);
    }
}
