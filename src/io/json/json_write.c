/* Writer of the JSON format (docs/format-json.md): a fixed layout (2-space
 * indentation, one key or bone per line, fields in schema order, optional
 * fields only when they differ from their default), so equal assets give
 * equal text. The text grows in a buffer from the user's allocator. */
#include <stdalign.h>
#include <stdio.h>
#include <string.h>

#include "io/json/json_internal.h"
#include "io/text_out.h"
#include "track/track_internal.h"

typedef amx__text json_out;

/* ---- text ---- */

static void put(json_out *o, const char *s, size_t n) { amx__text_put(o, s, n); }

static void text(json_out *o, const char *s) { put(o, s, strlen(s)); }

/* A line break and 2 * depth spaces. */
static void newline(json_out *o, int depth)
{
    static const char spaces[] = "                                ";
    text(o, "\n");
    put(o, spaces, (size_t)(2 * depth) < sizeof spaces - 1 ? (size_t)(2 * depth) : sizeof spaces - 1);
}

/* ",\n" before every item but the first, then the indentation. */
static void item(json_out *o, uint32_t index, int depth)
{
    if (index > 0)
        text(o, ",");
    newline(o, depth);
}

/* A JSON string: quotes, backslashes and control characters escaped; other
 * bytes (UTF-8) as they are. */
static void string(json_out *o, const char *s)
{
    text(o, "\"");
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        char esc[8];
        switch (*p) {
        case '"': text(o, "\\\""); break;
        case '\\': text(o, "\\\\"); break;
        case '\n': text(o, "\\n"); break;
        case '\r': text(o, "\\r"); break;
        case '\t': text(o, "\\t"); break;
        case '\b': text(o, "\\b"); break;
        case '\f': text(o, "\\f"); break;
        default:
            if (*p < 0x20u) {
                snprintf(esc, sizeof esc, "\\u%04x", (unsigned)*p);
                text(o, esc);
            } else {
                put(o, (const char *)p, 1);
            }
        }
    }
    text(o, "\"");
}

/* "name": */
static void field(json_out *o, const char *name)
{
    string(o, name);
    text(o, ": ");
}

/* ", " then "name": (fields after the first on one line) */
static void next_field(json_out *o, const char *name)
{
    text(o, ", ");
    field(o, name);
}

static void number(json_out *o, float f)
{
    char buf[AMX__JSON_NUMBER_SIZE];
    put(o, buf, amx__json_format_float(f, buf));
}

static void integer(json_out *o, long long v)
{
    char buf[AMX__JSON_NUMBER_SIZE];
    int n = snprintf(buf, sizeof buf, "%lld", v);
    put(o, buf, n > 0 ? (size_t)n : 0);
}

/* One number for count 1, else [a, b, ...]. */
static void numbers(json_out *o, const float *v, size_t count)
{
    if (count == 1) {
        number(o, v[0]);
        return;
    }
    text(o, "[");
    for (size_t i = 0; i < count; i++) {
        if (i > 0)
            text(o, ", ");
        number(o, v[i]);
    }
    text(o, "]");
}

static void vec3(json_out *o, amx_vec3 v)
{
    const float f[3] = {v.x, v.y, v.z};
    numbers(o, f, 3);
}

static void quat(json_out *o, amx_quat q)
{
    const float f[4] = {q.x, q.y, q.z, q.w};
    numbers(o, f, 4);
}

static void boolean(json_out *o, bool b) { text(o, b ? "true" : "false"); }

static bool is_positive_zero(float f)
{
    const float zero = 0.0f;
    return memcmp(&f, &zero, sizeof f) == 0;
}

/* ---- values and keys ---- */

static void rgba(json_out *o, amx_rgba c)
{
    const uint8_t channels[4] = {c.r, c.g, c.b, c.a};
    text(o, "[");
    for (int i = 0; i < 4; i++) {
        if (i > 0)
            text(o, ", ");
        integer(o, channels[i]);
    }
    text(o, "]");
}

static void value(json_out *o, const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: number(o, v->as.f); break;
    case AMX_TYPE_VEC3: vec3(o, v->as.v3); break;
    case AMX_TYPE_QUAT: quat(o, v->as.q); break;
    case AMX_TYPE_INT: integer(o, v->as.i); break;
    case AMX_TYPE_RGBA: rgba(o, v->as.c); break;
    case AMX_TYPE_BOOL: boolean(o, v->as.b); break;
    case AMX_TYPE_STRING: string(o, v->as.s); break;
    case AMX_TYPE_COUNT: break;
    }
}

/* The value of key k: "v": ..., or "axis": [...], "angle": a for TCB quaternions. */
static void key_value(json_out *o, const amx_track_desc *d, uint32_t k)
{
    amx_value v;
    memset(&v, 0, sizeof v);
    v.type = d->type;
    switch (d->type) {
    case AMX_TYPE_FLOAT: v.as.f = d->values.f[k]; break;
    case AMX_TYPE_VEC3: v.as.v3 = d->values.v3[k]; break;
    case AMX_TYPE_QUAT:
        if (d->kind == AMX_TRACK_KIND_TCB) {
            next_field(o, "axis");
            vec3(o, d->values.aa[k].axis);
            next_field(o, "angle");
            number(o, d->values.aa[k].angle);
            return;
        }
        v.as.q = d->values.q[k];
        break;
    case AMX_TYPE_INT: v.as.i = d->values.i[k]; break;
    case AMX_TYPE_RGBA: v.as.c = d->values.c[k]; break;
    case AMX_TYPE_BOOL: v.as.b = d->values.b[k]; break;
    case AMX_TYPE_STRING: v.as.s = d->values.s[k]; break;
    case AMX_TYPE_COUNT: break;
    }
    next_field(o, "v");
    value(o, &v);
}

static void tcb_fields(json_out *o, const amx_tcb *p)
{
    next_field(o, "tension");
    number(o, p->tension);
    next_field(o, "continuity");
    number(o, p->continuity);
    next_field(o, "bias");
    number(o, p->bias);
    next_field(o, "ease_to");
    number(o, p->ease_to);
    next_field(o, "ease_from");
    number(o, p->ease_from);
}

/* {"t": ..., value, tangents, step, TCB parameters} on one line. */
static void key(json_out *o, const amx_track_desc *d, uint32_t k)
{
    size_t dim = amx__track_type_dim(d->type);
    text(o, "{");
    field(o, "t");
    number(o, d->times[k]);
    key_value(o, d, k);
    if (d->in_tangents) {
        next_field(o, "in");
        numbers(o, d->in_tangents + k * dim, dim);
        next_field(o, "out");
        numbers(o, d->out_tangents + k * dim, dim);
    }
    if (d->step) {
        next_field(o, "step");
        boolean(o, d->step[k]);
    }
    if (d->tcb)
        tcb_fields(o, &d->tcb[k]);
    text(o, "}");
}

/* ---- objects ---- */

static void track(json_out *o, const char *name, const amx_track *t, int depth)
{
    amx_track_desc d;
    amx_track_get_desc(t, &d);
    field(o, name);
    text(o, "{");
    field(o, "kind");
    string(o, amx_track_kind_name(d.kind));
    next_field(o, "type");
    string(o, amx_type_name(d.type));
    if (d.kind == AMX_TRACK_KIND_DEFAULT) {
        next_field(o, "value");
        value(o, &d.default_value);
        text(o, "}");
        return;
    }
    if (d.loop) {
        next_field(o, "loop");
        boolean(o, true);
    }
    if (d.range_unlocked) {
        const float range[2] = {d.range_begin, d.range_end};
        next_field(o, "range");
        numbers(o, range, 2);
    }
    next_field(o, "keys");
    text(o, "[");
    for (uint32_t k = 0; k < d.key_count; k++) {
        item(o, k, depth + 1);
        key(o, &d, k);
    }
    newline(o, depth);
    text(o, "]}");
}

static void animation(json_out *o, const amx_animation *a)
{
    float min_end;
    uint32_t count = amx_animation_track_count(a);
    text(o, "{");
    newline(o, 3);
    field(o, "name");
    string(o, amx_animation_name(a));
    if (amx_animation_min_end_time(a, &min_end)) {
        text(o, ",");
        newline(o, 3);
        field(o, "min_end_time");
        number(o, min_end);
    }
    text(o, ",");
    newline(o, 3);
    field(o, "tracks");
    text(o, "{");
    for (uint32_t i = 0; i < count; i++) {
        item(o, i, 4);
        track(o, amx_animation_track_name(a, i), amx_animation_track(a, i), 4);
    }
    if (count > 0)
        newline(o, 3);
    text(o, "}");
    newline(o, 2);
    text(o, "}");
}

static void weight_template(json_out *o, const amx_weight_template *tpl)
{
    uint32_t count = amx_weight_template_count(tpl);
    text(o, "{");
    newline(o, 3);
    field(o, "name");
    string(o, amx_weight_template_name(tpl));
    text(o, ",");
    newline(o, 3);
    field(o, "weights");
    text(o, "{");
    for (uint32_t i = 0; i < count; i++) {
        item(o, i, 4);
        field(o, amx_weight_template_channel(tpl, i));
        number(o, amx_weight_template_weight(tpl, i));
    }
    if (count > 0)
        newline(o, 3);
    text(o, "}");
    newline(o, 2);
    text(o, "}");
}

/* One line: name, parent (not for roots), rest pose, inverse bind, then the
 * flag and the LOD distance when set. */
static void bone(json_out *o, const amx_skeleton *s, uint32_t i)
{
    amx_bone_desc b;
    amx_skeleton_bone(s, i, &b);
    text(o, "{");
    field(o, "name");
    string(o, b.name);
    if (b.parent >= 0) {
        next_field(o, "parent");
        string(o, amx_skeleton_bone_name(s, (uint32_t)b.parent));
    }
    next_field(o, "pos");
    vec3(o, b.pos);
    next_field(o, "rot");
    quat(o, b.rot);
    next_field(o, "scale");
    vec3(o, b.scale);
    next_field(o, "pivot");
    vec3(o, b.pivot);
    next_field(o, "inverse_bind");
    numbers(o, b.inverse_bind->m, 12);
    if (b.no_inherit_scale) {
        next_field(o, "no_inherit_scale");
        boolean(o, true);
    }
    if (!is_positive_zero(b.lod_distance)) {
        next_field(o, "lod_distance");
        number(o, b.lod_distance);
    }
    text(o, "}");
}

static void skeleton(json_out *o, const char *name, const amx_skeleton *s)
{
    text(o, "{");
    newline(o, 3);
    field(o, "name");
    string(o, name);
    text(o, ",");
    newline(o, 3);
    field(o, "bones");
    text(o, "[");
    for (uint32_t i = 0; i < amx_skeleton_bone_count(s); i++) {
        item(o, i, 4);
        bone(o, s, i);
    }
    newline(o, 3);
    text(o, "]");
    newline(o, 2);
    text(o, "}");
}

/* "name": [ items ] at depth 1, each written by one of the functions above. */
static void section(json_out *o, const char *name, uint32_t count, const amx_asset *asset,
                    void (*write)(json_out *o, const amx_asset *asset, uint32_t index))
{
    text(o, ",");
    newline(o, 1);
    field(o, name);
    text(o, "[");
    for (uint32_t i = 0; i < count; i++) {
        item(o, i, 2);
        write(o, asset, i);
    }
    if (count > 0)
        newline(o, 1);
    text(o, "]");
}

static void animation_at(json_out *o, const amx_asset *asset, uint32_t i)
{
    animation(o, amx_animation_set_animation(amx_asset_animation_set(asset), i));
}

static void template_at(json_out *o, const amx_asset *asset, uint32_t i)
{
    weight_template(o, amx_animation_set_template(amx_asset_animation_set(asset), i));
}

static void skeleton_at(json_out *o, const amx_asset *asset, uint32_t i)
{
    skeleton(o, amx_asset_skeleton_name(asset, i), amx_asset_skeleton(asset, i));
}

static void document(json_out *o, const amx_asset *asset)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    text(o, "{");
    newline(o, 1);
    field(o, "format");
    string(o, "animix");
    text(o, ",");
    newline(o, 1);
    field(o, "version");
    integer(o, AMX_JSON_FORMAT_VERSION);
    section(o, "animations", amx_animation_set_animation_count(set), asset, animation_at);
    section(o, "templates", amx_animation_set_template_count(set), asset, template_at);
    section(o, "skeletons", amx_asset_skeleton_count(asset), asset, skeleton_at);
    newline(o, 0);
    text(o, "}\n");
}

amx_result amx_asset_save_json(const amx_asset *asset, const amx_allocator *allocator, amx_buffer *out,
                               amx_error *err)
{
    json_out o;
    memset(&o, 0, sizeof o);
    if (!asset || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "save json: NULL asset or out");
    if (!amx__allocator_resolve(allocator, &o.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "save json: allocator needs both alloc and free");
    document(&o, asset);
    if (o.failed) {
        amx__free(&o.alloc, o.data, o.capacity);
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "save json: out of memory after %zu bytes", o.size);
    }
    o.data[o.size] = '\0';
    out->data = o.data;
    out->size = o.size;
    out->capacity = o.capacity;
    out->allocator = o.alloc;
    return AMX_OK;
}
