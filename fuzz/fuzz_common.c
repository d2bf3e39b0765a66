/* Fuzz support: failure reporting, the counting allocator, asset comparison
 * and the round trips through the native formats. */
#include "fuzz_common.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#ifdef AMX_FUZZ_HAVE_JSON
#include "animix/json_format.h"
#endif

void fz_fail(const char *fmt, ...)
{
    va_list ap;
    fputs("fuzz invariant broken: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    abort();
}

/* ---- counting allocator ---- */

static long live_blocks;

/* Blocks are exact-size malloc blocks (malloc aligns to 16) so that ASan
 * sees every overflow; larger alignments round the size up. */
static void *fz_alloc(void *user, size_t size, size_t align)
{
    (void)user;
    void *p;
    if (align <= 16)
        p = malloc(size ? size : 1);
    else
        p = aligned_alloc(align, (size + align - 1) / align * align + (size ? 0 : align));
    if (p)
        live_blocks++;
    return p;
}

static void fz_free(void *user, void *ptr, size_t size)
{
    (void)user;
    (void)size;
    FZ_CHECK(live_blocks > 0, "free without a live block");
    live_blocks--;
    free(ptr);
}

static const amx_allocator counting_allocator = {fz_alloc, fz_free, NULL};

const amx_allocator *fz_allocator(void) { return &counting_allocator; }

void fz_check_no_leak(const char *where)
{
    FZ_CHECK(live_blocks == 0, "%s: %ld blocks still allocated", where, live_blocks);
}

/* ---- comparison ---- */

static bool same_bits(const void *a, const void *b, size_t n) { return n == 0 || memcmp(a, b, n) == 0; }

static size_t value_bytes(amx_type type)
{
    switch (type) {
    case AMX_TYPE_FLOAT: return sizeof(float);
    case AMX_TYPE_VEC3: return sizeof(amx_vec3);
    case AMX_TYPE_QUAT: return sizeof(amx_quat);
    case AMX_TYPE_INT: return sizeof(int32_t);
    case AMX_TYPE_RGBA: return sizeof(amx_rgba);
    case AMX_TYPE_BOOL: return sizeof(bool);
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0;
}

static size_t tangent_dim(amx_type type)
{
    return type == AMX_TYPE_VEC3 ? 3u : (type == AMX_TYPE_QUAT || type == AMX_TYPE_RGBA) ? 4u : 1u;
}

static bool same_value(const amx_value *a, const amx_value *b)
{
    if (a->type != b->type)
        return false;
    if (a->type == AMX_TYPE_STRING)
        return strcmp(a->as.s, b->as.s) == 0;
    return same_bits(&a->as, &b->as, value_bytes(a->type));
}

static bool same_key_values(const amx_track_desc *a, const amx_track_desc *b)
{
    size_t n = a->key_count;
    if (a->type == AMX_TYPE_STRING) {
        for (size_t k = 0; k < n; k++)
            if (strcmp(a->values.s[k], b->values.s[k]) != 0)
                return false;
        return true;
    }
    size_t bytes = a->kind == AMX_TRACK_KIND_TCB && a->type == AMX_TYPE_QUAT ? sizeof(amx_angle_axis)
                                                                              : value_bytes(a->type);
    return same_bits(a->values.f, b->values.f, n * bytes);
}

static bool same_optional(const void *a, const void *b, size_t bytes)
{
    if ((a == NULL) != (b == NULL))
        return false;
    return a == NULL || same_bits(a, b, bytes);
}

static void check_same_track(const amx_track *ta, const amx_track *tb, const char *what)
{
    amx_track_desc a, b;
    amx_track_get_desc(ta, &a);
    amx_track_get_desc(tb, &b);
    FZ_CHECK(a.kind == b.kind && a.type == b.type && a.key_count == b.key_count, "%s: kind/type/keys differ", what);
    FZ_CHECK(a.loop == b.loop && a.range_unlocked == b.range_unlocked, "%s: loop/range flags differ", what);
    FZ_CHECK(same_bits(&a.range_begin, &b.range_begin, sizeof(float)) &&
                 same_bits(&a.range_end, &b.range_end, sizeof(float)),
             "%s: range differs", what);
    if (a.kind == AMX_TRACK_KIND_DEFAULT) {
        FZ_CHECK(same_value(&a.default_value, &b.default_value), "%s: default value differs", what);
        return;
    }
    size_t n = a.key_count, dim = tangent_dim(a.type);
    FZ_CHECK(same_bits(a.times, b.times, n * sizeof(float)), "%s: key times differ", what);
    FZ_CHECK(same_key_values(&a, &b), "%s: key values differ", what);
    FZ_CHECK(same_optional(a.in_tangents, b.in_tangents, n * dim * sizeof(float)) &&
                 same_optional(a.out_tangents, b.out_tangents, n * dim * sizeof(float)),
             "%s: tangents differ", what);
    FZ_CHECK(same_optional(a.step, b.step, n * sizeof(bool)), "%s: step flags differ", what);
    FZ_CHECK(same_optional(a.tcb, b.tcb, n * sizeof(amx_tcb)), "%s: TCB parameters differ", what);
}

static void check_same_animation(const amx_animation *a, const amx_animation *b, const char *what)
{
    float ma = 0.0f, mb = 0.0f, ba = amx_animation_begin(a), bb = amx_animation_begin(b);
    float ea = amx_animation_end(a), eb = amx_animation_end(b);
    FZ_CHECK(strcmp(amx_animation_name(a), amx_animation_name(b)) == 0, "%s: animation names differ", what);
    FZ_CHECK(amx_animation_min_end_time(a, &ma) == amx_animation_min_end_time(b, &mb) &&
                 same_bits(&ma, &mb, sizeof ma),
             "%s: minimum end times differ", what);
    FZ_CHECK(same_bits(&ba, &bb, sizeof ba) && same_bits(&ea, &eb, sizeof ea), "%s: time ranges differ", what);
    FZ_CHECK(amx_animation_track_count(a) == amx_animation_track_count(b), "%s: track counts differ", what);
    for (uint32_t i = 0; i < amx_animation_track_count(a); i++) {
        FZ_CHECK(strcmp(amx_animation_track_name(a, i), amx_animation_track_name(b, i)) == 0,
                 "%s: track %u names differ", what, i);
        check_same_track(amx_animation_track(a, i), amx_animation_track(b, i), what);
    }
}

static void check_same_template(const amx_weight_template *a, const amx_weight_template *b, const char *what)
{
    FZ_CHECK(strcmp(amx_weight_template_name(a), amx_weight_template_name(b)) == 0, "%s: template names", what);
    FZ_CHECK(amx_weight_template_count(a) == amx_weight_template_count(b), "%s: template sizes differ", what);
    for (uint32_t e = 0; e < amx_weight_template_count(a); e++) {
        float wa = amx_weight_template_weight(a, e), wb = amx_weight_template_weight(b, e);
        FZ_CHECK(strcmp(amx_weight_template_channel(a, e), amx_weight_template_channel(b, e)) == 0 &&
                     same_bits(&wa, &wb, sizeof wa),
                 "%s: template entry %u differs", what, e);
    }
}

static void check_same_set(const amx_animation_set *a, const amx_animation_set *b, const char *what)
{
    FZ_CHECK(amx_animation_set_animation_count(a) == amx_animation_set_animation_count(b) &&
                 amx_animation_set_template_count(a) == amx_animation_set_template_count(b) &&
                 amx_animation_set_channel_count(a) == amx_animation_set_channel_count(b),
             "%s: set counts differ", what);
    for (uint32_t c = 0; c < amx_animation_set_channel_count(a); c++)
        FZ_CHECK(strcmp(amx_animation_set_channel_name(a, c), amx_animation_set_channel_name(b, c)) == 0 &&
                     amx_animation_set_channel_type(a, c) == amx_animation_set_channel_type(b, c),
                 "%s: channel %u differs", what, c);
    for (uint32_t i = 0; i < amx_animation_set_animation_count(a); i++)
        check_same_animation(amx_animation_set_animation(a, i), amx_animation_set_animation(b, i), what);
    for (uint32_t i = 0; i < amx_animation_set_template_count(a); i++)
        check_same_template(amx_animation_set_template(a, i), amx_animation_set_template(b, i), what);
}

static void check_same_bone(const amx_skeleton *a, const amx_skeleton *b, uint32_t i, const char *what)
{
    amx_bone_desc x, y;
    amx_skeleton_bone(a, i, &x);
    amx_skeleton_bone(b, i, &y);
    FZ_CHECK(strcmp(x.name, y.name) == 0 && x.parent == y.parent, "%s: bone %u name/parent differ", what, i);
    FZ_CHECK(same_bits(&x.pos, &y.pos, sizeof x.pos) && same_bits(&x.rot, &y.rot, sizeof x.rot) &&
                 same_bits(&x.scale, &y.scale, sizeof x.scale) && same_bits(&x.pivot, &y.pivot, sizeof x.pivot),
             "%s: bone %u rest pose differs", what, i);
    FZ_CHECK(same_bits(x.inverse_bind, y.inverse_bind, sizeof *x.inverse_bind), "%s: bone %u bind differs", what, i);
    FZ_CHECK(same_bits(&x.lod_distance, &y.lod_distance, sizeof(float)) && x.no_inherit_scale == y.no_inherit_scale,
             "%s: bone %u LOD / scale flag differ", what, i);
}

void fz_check_same_assets(const amx_asset *a, const amx_asset *b, const char *what)
{
    check_same_set(amx_asset_animation_set(a), amx_asset_animation_set(b), what);
    FZ_CHECK(amx_asset_skeleton_count(a) == amx_asset_skeleton_count(b), "%s: skeleton counts differ", what);
    for (uint32_t s = 0; s < amx_asset_skeleton_count(a); s++) {
        const amx_skeleton *x = amx_asset_skeleton(a, s), *y = amx_asset_skeleton(b, s);
        FZ_CHECK(strcmp(amx_asset_skeleton_name(a, s), amx_asset_skeleton_name(b, s)) == 0, "%s: skeleton names",
                 what);
        FZ_CHECK(amx_skeleton_bone_count(x) == amx_skeleton_bone_count(y), "%s: bone counts differ", what);
        for (uint32_t i = 0; i < amx_skeleton_bone_count(x); i++)
            check_same_bone(x, y, i, what);
    }
}

/* ---- round trips ---- */

static void save_binary(const amx_asset *asset, amx_buffer *out, const char *what)
{
    amx_error err;
    amx_result r = amx_asset_save_binary(asset, fz_allocator(), out, &err);
    FZ_CHECK(r == AMX_OK, "%s: save_binary failed: %s: %s", what, amx_result_name(r), err.message);
}

static amx_asset *load_binary(const amx_buffer *file, const char *what)
{
    amx_asset *asset = NULL;
    amx_error err;
    amx_result r = amx_asset_load_binary(file->data, file->size, fz_allocator(), &asset, &err);
    FZ_CHECK(r == AMX_OK, "%s: the saved file does not load: %s: %s", what, amx_result_name(r), err.message);
    return asset;
}

void fz_binary_round_trip(const amx_asset *asset, const void *expected, size_t expected_size)
{
    amx_buffer first, second;
    save_binary(asset, &first, "binary round trip");
    FZ_CHECK(!expected || (first.size == expected_size && memcmp(first.data, expected, expected_size) == 0),
             "save_binary(load_binary(x)) != x (%zu vs %zu bytes)", first.size, expected_size);
    amx_asset *reloaded = load_binary(&first, "binary round trip");
    fz_check_same_assets(asset, reloaded, "binary round trip");
    save_binary(reloaded, &second, "binary round trip (second save)");
    FZ_CHECK(first.size == second.size && memcmp(first.data, second.data, first.size) == 0,
             "binary: saving the reloaded asset gives other bytes");
    amx_asset_free(reloaded);
    amx_buffer_free(&first);
    amx_buffer_free(&second);
}

#ifdef AMX_FUZZ_HAVE_JSON
static void save_json(const amx_asset *asset, amx_buffer *out, const char *what)
{
    amx_error err;
    amx_result r = amx_asset_save_json(asset, fz_allocator(), out, &err);
    FZ_CHECK(r == AMX_OK, "%s: save_json failed: %s: %s", what, amx_result_name(r), err.message);
}

void fz_json_round_trip(const amx_asset *asset)
{
    amx_buffer first, second;
    amx_asset *reloaded = NULL;
    amx_error err;
    save_json(asset, &first, "JSON round trip");
    amx_result r = amx_asset_load_json((const char *)first.data, first.size, fz_allocator(), &reloaded, &err);
    FZ_CHECK(r == AMX_OK, "JSON round trip: the saved text does not load: %s: %s", amx_result_name(r),
             err.message);
    fz_check_same_assets(asset, reloaded, "JSON round trip");
    save_json(reloaded, &second, "JSON round trip (second save)");
    FZ_CHECK(first.size == second.size && memcmp(first.data, second.data, first.size) == 0,
             "JSON: saving the reloaded asset gives another text");
    amx_asset_free(reloaded);
    amx_buffer_free(&first);
    amx_buffer_free(&second);
}
#endif
