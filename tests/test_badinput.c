/* The bad-input catalogue: one table of every kind of bad input the library
 * must refuse - NaN and infinite times, values and weights; unsorted and
 * duplicate key times; empty tracks; zero-length animations; counts that
 * would overflow size computations; node and bone cycles; type mismatches;
 * out-of-range slot, channel and other indices; unknown names; malformed
 * documents of every reader; IK jobs (validate and run), retargeting, root
 * motion, markers and the fast pose path - each with the specific code it gets. Every
 * case also checks that the amx_error (where the function takes one) has that
 * code and a non-empty message, that the outputs are untouched and that
 * nothing stays allocated. A few degenerate inputs that are valid (a
 * zero-length animation) are listed with AMX_OK and the defined result.
 *
 * Then the sweeps: each reader's seed files truncated at every byte and with
 * bits flipped (every bit of every byte of the binary containers, .amx and
 * GLB; one bit of every byte, cycling, of the text formats), each one a case
 * (exact codes for the binary format,
 * whose checksum catches everything; for the other readers an error of the
 * reader's documented codes or an asset that samples without NaN).
 *
 * `test_badinput --list` prints the catalogue as the Markdown table of
 * docs/errors.md; the test checks that the document lists every case. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkfifo */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../fuzz/seed_docs.h"
#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "harness.h"
#include "io/binary_internal.h"

#define SENTINEL ((void *)(uintptr_t)0xBAD)

typedef struct bad_ctx {
    amx_test_allocator ta;
    amx_error err;
    bool takes_err;  /* the call takes an amx_error: its code and message are checked */
    bool untouched;  /* set by the case: the outputs are as before the call */
    amx_result result;
} bad_ctx;

typedef struct bad_case {
    const char *area;
    const char *what;
    amx_result expected;
    void (*run)(bad_ctx *c);
} bad_case;

static const amx_allocator *A(bad_ctx *c) { return &c->ta.allocator; }

/* ---- tracks ---- */

static float times4[4] = {0.0f, 0.5f, 1.0f, 1.5f};
static float floats4[4] = {0.0f, 1.0f, 2.0f, 3.0f};

static void base_track(amx_track_desc *d, amx_track_kind kind, amx_type type)
{
    static amx_vec3 v3[4] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    static amx_quat q[4] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}};
    static amx_angle_axis aa[4] = {{{0, 1, 0}, 0}, {{0, 1, 0}, 1}, {{0, 1, 0}, 1}, {{0, 1, 0}, 1}};
    static int32_t ints[4] = {0, 1, 2, 3};
    static bool bools[4] = {false, true, false, true};
    static const char *strings[4] = {"a", "b", "c", "d"};
    memcpy(times4, (const float[4]){0.0f, 0.5f, 1.0f, 1.5f}, sizeof times4);
    memcpy(floats4, (const float[4]){0.0f, 1.0f, 2.0f, 3.0f}, sizeof floats4);
    memset(d, 0, sizeof *d);
    d->kind = kind;
    d->type = type;
    d->key_count = 4;
    d->times = times4;
    switch (type) {
    case AMX_TYPE_FLOAT: d->values.f = floats4; break;
    case AMX_TYPE_VEC3: d->values.v3 = v3; break;
    case AMX_TYPE_QUAT:
        if (kind == AMX_TRACK_KIND_TCB)
            d->values.aa = aa;
        else
            d->values.q = q;
        break;
    case AMX_TYPE_INT: d->values.i = ints; break;
    case AMX_TYPE_RGBA: d->values.f = floats4; break; /* 4 bytes a key */
    case AMX_TYPE_BOOL: d->values.b = bools; break;
    case AMX_TYPE_STRING: d->values.s = strings; break;
    case AMX_TYPE_COUNT: break;
    }
}

static void try_track(bad_ctx *c, const amx_track_desc *d)
{
    amx_track *out = (amx_track *)SENTINEL;
    c->takes_err = true;
    c->result = amx_track_create(d, A(c), &out, &c->err);
    c->untouched = out == (amx_track *)SENTINEL;
    if (c->result == AMX_OK)
        amx_track_free(out);
}

/* A LINEAR float track with one field changed by `edit`. */
#define TRACK_CASE(fn, kind, type, edit)   \
    static void fn(bad_ctx *c)             \
    {                                      \
        amx_track_desc d;                  \
        base_track(&d, kind, type);        \
        edit;                              \
        try_track(c, &d);                  \
    }

TRACK_CASE(track_nan_time, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, times4[2] = NAN)
TRACK_CASE(track_inf_time, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, times4[3] = INFINITY)
TRACK_CASE(track_neg_inf_time, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, times4[0] = -INFINITY)
TRACK_CASE(track_nan_value, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, floats4[1] = NAN)
TRACK_CASE(track_inf_value, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, floats4[1] = INFINITY)
TRACK_CASE(track_unsorted, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, times4[1] = 1.2f)
TRACK_CASE(track_duplicate_time, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, times4[2] = times4[1])
TRACK_CASE(track_no_keys, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, d.key_count = 0)
TRACK_CASE(track_keys_over_limit, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, d.key_count = AMX_TRACK_MAX_KEYS + 1u)
TRACK_CASE(track_keys_uint32_max, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, d.key_count = UINT32_MAX)
TRACK_CASE(track_null_times, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, d.times = NULL)
TRACK_CASE(track_null_values, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, d.values.f = NULL)
TRACK_CASE(track_bad_kind, AMX_TRACK_KIND_COUNT, AMX_TYPE_FLOAT, (void)0)
TRACK_CASE(track_bad_type, AMX_TRACK_KIND_LINEAR, AMX_TYPE_COUNT, (void)0)
TRACK_CASE(track_linear_bool, AMX_TRACK_KIND_LINEAR, AMX_TYPE_BOOL, (void)0)
TRACK_CASE(track_tcb_string, AMX_TRACK_KIND_TCB, AMX_TYPE_STRING, (void)0)
TRACK_CASE(track_range_reversed, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, (d.range_unlocked = true, d.range_begin = 2, d.range_end = 1))
TRACK_CASE(track_range_excludes_keys, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, (d.range_unlocked = true, d.range_begin = 0.2f, d.range_end = 3))
TRACK_CASE(track_range_nan, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, (d.range_unlocked = true, d.range_begin = NAN, d.range_end = 3))
TRACK_CASE(track_span_overflow, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, (times4[0] = -3e38f, times4[3] = 3e38f))
TRACK_CASE(track_default_with_keys, AMX_TRACK_KIND_DEFAULT, AMX_TYPE_FLOAT, d.default_value = amx_value_float(1))
TRACK_CASE(track_default_type_mismatch, AMX_TRACK_KIND_DEFAULT, AMX_TYPE_FLOAT,
           (d.key_count = 0, d.default_value = amx_value_int(3)))

static void track_nan_vec3(bad_ctx *c)
{
    amx_vec3 v[4] = {{0, 0, 0}, {0, NAN, 0}, {0, 0, 0}, {0, 0, 0}};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_CONSTANT, AMX_TYPE_VEC3);
    d.values.v3 = v;
    try_track(c, &d);
}

static void track_zero_quat(bad_ctx *c)
{
    amx_quat q[4] = {{0, 0, 0, 1}, {0, 0, 0, 0}, {0, 0, 0, 1}, {0, 0, 0, 1}};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_QUAT);
    d.values.q = q;
    try_track(c, &d);
}

static void track_inf_quat(bad_ctx *c)
{
    amx_quat q[4] = {{0, 0, 0, 1}, {INFINITY, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT);
    d.values.q = q;
    try_track(c, &d);
}

static void track_int_beyond_float(bad_ctx *c)
{
    int32_t v[4] = {0, (1 << 24) + 1, 0, 0};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_INT);
    d.values.i = v;
    try_track(c, &d);
}

static void track_tcb_ease_range(bad_ctx *c)
{
    amx_tcb tcb[4] = {{0, 0, 0, 0, 0}, {0, 0, 0, 1.5f, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT);
    d.tcb = tcb;
    try_track(c, &d);
}

static void track_tcb_nan(bad_ctx *c)
{
    amx_tcb tcb[4] = {{0, 0, 0, 0, 0}, {0, NAN, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_TCB, AMX_TYPE_FLOAT);
    d.tcb = tcb;
    try_track(c, &d);
}

static void track_tangent_nan(bad_ctx *c)
{
    float in[4] = {0, NAN, 0, 0}, out[4] = {0, 0, 0, 0};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT);
    d.in_tangents = in;
    d.out_tangents = out;
    try_track(c, &d);
}

static void track_tangent_overflow(bad_ctx *c)
{
    float in[4] = {0, 0, 0, 0}, out[4] = {3e38f, 0, 0, 0};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT);
    floats4[0] = 3e38f;
    d.in_tangents = in;
    d.out_tangents = out;
    try_track(c, &d);
}

static void track_bezier_one_tangent_array(bad_ctx *c)
{
    float in[4] = {0, 0, 0, 0};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_BEZIER, AMX_TYPE_FLOAT);
    d.in_tangents = in;
    try_track(c, &d);
}

static void track_null_string_key(bad_ctx *c)
{
    const char *s[4] = {"a", NULL, "c", "d"};
    amx_track_desc d;
    base_track(&d, AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING);
    d.values.s = s;
    try_track(c, &d);
}

static void try_eval(bad_ctx *c, float t)
{
    amx_track_desc d;
    amx_track *track = NULL;
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT);
    CHECK_RESULT(amx_track_create(&d, A(c), &track, NULL), AMX_OK);
    amx_value v = amx_value_int(77);
    c->result = amx_track_eval(track, t, NULL, &v);
    c->untouched = v.type == AMX_TYPE_INT && v.as.i == 77;
    amx_track_free(track);
}

static void eval_nan_time(bad_ctx *c) { try_eval(c, NAN); }
static void eval_inf_time(bad_ctx *c) { try_eval(c, INFINITY); }

/* ---- animations ---- */

static amx_track *plain_track(bad_ctx *c)
{
    amx_track_desc d;
    amx_track *t = NULL;
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT);
    CHECK_RESULT(amx_track_create(&d, A(c), &t, NULL), AMX_OK);
    return t;
}

static void try_animation(bad_ctx *c, amx_animation_desc *d, uint32_t tracks_to_free)
{
    amx_animation *out = (amx_animation *)SENTINEL;
    c->takes_err = true;
    c->result = amx_animation_create(d, A(c), &out, &c->err);
    c->untouched = out == (amx_animation *)SENTINEL;
    if (c->result == AMX_OK) {
        amx_animation_free(out);
        return;
    }
    for (uint32_t i = 0; i < tracks_to_free; i++)
        amx_track_free(d->tracks[i]);
}

static void anim_duplicate_track_names(bad_ctx *c)
{
    amx_track *t[2] = {plain_track(c), plain_track(c)};
    const char *names[2] = {"a.pos", "a.pos"};
    amx_animation_desc d = {"clip", names, t, 2, false, 0};
    try_animation(c, &d, 2);
}

/* One track given twice would be freed twice: refused (and freed once here). */
static void anim_same_track_twice(bad_ctx *c)
{
    amx_track *t[3] = {plain_track(c), plain_track(c), NULL};
    t[2] = t[0];
    const char *names[3] = {"a.pos", "b.pos", "c.pos"};
    amx_animation_desc d = {"clip", names, t, 3, false, 0};
    try_animation(c, &d, 2);
}

static void anim_empty_track_name(bad_ctx *c)
{
    amx_track *t[1] = {plain_track(c)};
    const char *names[1] = {""};
    amx_animation_desc d = {"clip", names, t, 1, false, 0};
    try_animation(c, &d, 1);
}

static void anim_no_name(bad_ctx *c)
{
    amx_animation_desc d = {NULL, NULL, NULL, 0, false, 0};
    try_animation(c, &d, 0);
}

static void anim_nan_min_end(bad_ctx *c)
{
    amx_animation_desc d = {"clip", NULL, NULL, 0, true, NAN};
    try_animation(c, &d, 0);
}

static void anim_tracks_over_limit(bad_ctx *c)
{
    amx_track *t[1] = {plain_track(c)};
    const char *names[1] = {"x"};
    amx_animation_desc d = {"clip", names, t, AMX_ANIMATION_MAX_TRACKS + 1u, false, 0};
    try_animation(c, &d, 1);
}

/* Zero-length animation (no tracks, or one key): valid; begin = end and the
 * play list's REPEAT mode plays its begin. */
static void anim_zero_length(bad_ctx *c)
{
    amx_animation *anims[1] = {NULL};
    amx_animation_set *set = NULL;
    amx_animation_desc d = {"still", NULL, NULL, 0, false, 0};
    c->takes_err = true;
    c->result = amx_animation_create(&d, A(c), &anims[0], &c->err);
    if (c->result != AMX_OK)
        return;
    amx_animation_set_desc sd = {anims, 1, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, A(c), &set, NULL), AMX_OK);
    amx_playlist pl;
    amx_playlist_init(&pl, set);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    float t = amx_playlist_local_time(&pl, 0, 12.5);
    c->untouched = amx_animation_begin(anims[0]) == amx_animation_end(anims[0]) && t == 0.0f;
    amx_animation_set_free(set);
}

/* ---- additive animations ---- */

/* An animation of one CONSTANT track holding v. */
static amx_animation *additive_source(bad_ctx *c, const char *name, const char *track_name, amx_value v)
{
    amx_track *t = NULL;
    amx_track_desc d;
    float time = 0.0f;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = v.type;
    d.key_count = 1;
    d.times = &time;
    d.values.v3 = &v.as.v3;
    if (v.type == AMX_TYPE_INT)
        d.values.i = &v.as.i;
    else if (v.type == AMX_TYPE_RGBA)
        d.values.c = &v.as.c;
    else if (v.type == AMX_TYPE_FLOAT)
        d.values.f = &v.as.f;
    CHECK_RESULT(amx_track_create(&d, A(c), &t, NULL), AMX_OK);
    amx_animation_desc ad = {name, &track_name, &t, 1, false, 0};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, A(c), &a, NULL), AMX_OK);
    return a;
}

/* amx_additive_animation of src against ref (NULL: src); frees both. */
static void try_additive(bad_ctx *c, amx_animation *src, amx_animation *ref, bool has_time, float time)
{
    amx_additive_desc d;
    memset(&d, 0, sizeof d);
    d.source = src;
    d.reference = ref;
    d.has_reference_time = has_time;
    d.reference_time = time;
    amx_animation *out = (amx_animation *)SENTINEL;
    c->takes_err = true;
    c->result = amx_additive_animation(&d, A(c), &out, &c->err);
    c->untouched = out == (amx_animation *)SENTINEL;
    if (c->result == AMX_OK)
        amx_animation_free(out);
    amx_animation_free(src);
    amx_animation_free(ref);
}

static void additive_nan_time(bad_ctx *c)
{
    try_additive(c, additive_source(c, "a", "b.pos", amx_value_vec3(amx_vec3_make(1, 2, 3))), NULL, true, NAN);
}

static void additive_zero_scale(bad_ctx *c)
{
    try_additive(c, additive_source(c, "a", "b.scale", amx_value_vec3(amx_vec3_make(1, 0, 1))), NULL, false, 0);
}

static void additive_missing_reference_track(bad_ctx *c)
{
    try_additive(c, additive_source(c, "a", "b.pos", amx_value_vec3(amx_vec3_make(1, 2, 3))),
                 additive_source(c, "ref", "c.pos", amx_value_vec3(amx_vec3_make(1, 2, 3))), false, 0);
}

static void additive_reference_type_mismatch(bad_ctx *c)
{
    try_additive(c, additive_source(c, "a", "b.pos", amx_value_vec3(amx_vec3_make(1, 2, 3))),
                 additive_source(c, "ref", "b.pos", amx_value_float(1.0f)), false, 0);
}

static void additive_rgba_range(bad_ctx *c)
{
    amx_rgba opaque = {0, 0, 0, 255}, clear = {0, 0, 0, 0};
    try_additive(c, additive_source(c, "a", "fx.color", amx_value_rgba(opaque)),
                 additive_source(c, "ref", "fx.color", amx_value_rgba(clear)), false, 0);
}

static void additive_int_range(bad_ctx *c)
{
    try_additive(c, additive_source(c, "a", "fx.count", amx_value_int(INT32_MAX)),
                 additive_source(c, "ref", "fx.count", amx_value_int(-2)), false, 0);
}

/* ---- templates ---- */

static void try_template(bad_ctx *c, const char *const *names, const float *weights, uint32_t count)
{
    amx_weight_template_desc d = {"t", names, weights, count};
    amx_weight_template *out = (amx_weight_template *)SENTINEL;
    c->takes_err = true;
    c->result = amx_weight_template_create(&d, A(c), &out, &c->err);
    c->untouched = out == (amx_weight_template *)SENTINEL;
    if (c->result == AMX_OK)
        amx_weight_template_free(out);
}

static const char *const two_channels[2] = {"a.pos", "b.pos"};

#define TEMPLATE_WEIGHT_CASE(fn, w)             \
    static void fn(bad_ctx *c)                  \
    {                                           \
        const float weights[2] = {0.5f, (w)};  \
        try_template(c, two_channels, weights, 2); \
    }

TEMPLATE_WEIGHT_CASE(template_nan_weight, NAN)
TEMPLATE_WEIGHT_CASE(template_inf_weight, INFINITY)
TEMPLATE_WEIGHT_CASE(template_negative_weight, -0.25f)
TEMPLATE_WEIGHT_CASE(template_weight_above_one, 1.5f)

static void template_duplicate_channel(bad_ctx *c)
{
    const char *const names[2] = {"a.pos", "a.pos"};
    const float weights[2] = {0.5f, 1.0f};
    try_template(c, names, weights, 2);
}

static void try_subtree(bad_ctx *c, const char *root, float inside)
{
    amx_skeleton *skeleton = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    amx_weight_template *out = (amx_weight_template *)SENTINEL;
    c->takes_err = true;
    c->result = amx_weight_template_from_subtree(skeleton, "upper", NULL, root, inside, 0.0f, 0, A(c), &out, &c->err);
    c->untouched = out == (amx_weight_template *)SENTINEL;
    if (c->result == AMX_OK)
        amx_weight_template_free(out);
    amx_skeleton_free(skeleton);
}

static void subtree_unknown_bone(bad_ctx *c) { try_subtree(c, "tail", 1.0f); }
static void subtree_nan_weight(bad_ctx *c) { try_subtree(c, "spine", NAN); }

/* ---- sets ---- */

static amx_animation *one_track_animation(bad_ctx *c, const char *name, const char *channel, amx_type type)
{
    amx_track_desc d;
    amx_track *t = NULL;
    amx_animation *anim = NULL;
    base_track(&d, AMX_TRACK_KIND_CONSTANT, type);
    CHECK_RESULT(amx_track_create(&d, A(c), &t, NULL), AMX_OK);
    amx_animation_desc ad = {name, &channel, &t, 1, false, 0};
    CHECK_RESULT(amx_animation_create(&ad, A(c), &anim, NULL), AMX_OK);
    return anim;
}

/* ---- copies: amx_animation_copy, amx_asset_add_animations ---- */

/* An asset of one animation "clip" (channel "a.pos", float) and no skeleton. */
static amx_asset *clip_asset(bad_ctx *c)
{
    amx_animation *anim = one_track_animation(c, "clip", "a.pos", AMX_TYPE_FLOAT);
    amx_animation_set *set = NULL;
    amx_asset *asset = NULL;
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, A(c), &set, NULL), AMX_OK);
    amx_asset_desc ad = {set, NULL, NULL, 0};
    CHECK_RESULT(amx_asset_create(&ad, A(c), &asset, NULL), AMX_OK);
    return asset;
}

/* base + extra[count]: the outputs stay untouched, the extra animations the caller's. */
static void try_add(bad_ctx *c, const amx_asset *base, amx_animation **extra, uint32_t count)
{
    amx_asset *out = (amx_asset *)SENTINEL;
    c->takes_err = true;
    c->result = amx_asset_add_animations(base, (const amx_animation *const *)extra, count, A(c), &out, &c->err);
    c->untouched = out == (amx_asset *)SENTINEL;
    if (c->result == AMX_OK)
        amx_asset_free(out);
}

static void add_same_name(bad_ctx *c)
{
    amx_asset *base = clip_asset(c);
    amx_animation *extra = one_track_animation(c, "clip", "b.pos", AMX_TYPE_FLOAT);
    try_add(c, base, &extra, 1);
    amx_animation_free(extra);
    amx_asset_free(base);
}

static void add_type_mismatch(bad_ctx *c)
{
    amx_asset *base = clip_asset(c);
    amx_animation *extra = one_track_animation(c, "other", "a.pos", AMX_TYPE_VEC3);
    try_add(c, base, &extra, 1);
    amx_animation_free(extra);
    amx_asset_free(base);
}

static void add_null_extra(bad_ctx *c)
{
    amx_asset *base = clip_asset(c);
    amx_animation *extra = NULL;
    try_add(c, base, &extra, 1);
    amx_asset_free(base);
}

static void copy_empty_name(bad_ctx *c)
{
    amx_animation *src = one_track_animation(c, "clip", "a.pos", AMX_TYPE_FLOAT), *out = (amx_animation *)SENTINEL;
    c->takes_err = true;
    c->result = amx_animation_copy(src, "", A(c), &out, &c->err);
    c->untouched = out == (amx_animation *)SENTINEL;
    if (c->result == AMX_OK)
        amx_animation_free(out);
    amx_animation_free(src);
}

static void try_set(bad_ctx *c, amx_animation **anims, uint32_t count, uint32_t to_free)
{
    amx_animation_set_desc d = {anims, count, NULL, 0};
    amx_animation_set *out = (amx_animation_set *)SENTINEL;
    c->takes_err = true;
    c->result = amx_animation_set_create(&d, A(c), &out, &c->err);
    c->untouched = out == (amx_animation_set *)SENTINEL;
    if (c->result == AMX_OK) {
        amx_animation_set_free(out);
        return;
    }
    for (uint32_t i = 0; i < to_free; i++)
        amx_animation_free(anims[i]);
}

static void set_channel_type_mismatch(bad_ctx *c)
{
    amx_animation *a[2] = {one_track_animation(c, "a", "x.pos", AMX_TYPE_VEC3),
                           one_track_animation(c, "b", "x.pos", AMX_TYPE_FLOAT)};
    try_set(c, a, 2, 2);
}

static void set_duplicate_animation_names(bad_ctx *c)
{
    amx_animation *a[2] = {one_track_animation(c, "a", "x", AMX_TYPE_FLOAT),
                           one_track_animation(c, "a", "y", AMX_TYPE_FLOAT)};
    try_set(c, a, 2, 2);
}

static void set_same_animation_twice(bad_ctx *c)
{
    amx_animation *one = one_track_animation(c, "a", "x", AMX_TYPE_FLOAT);
    amx_animation *a[2] = {one, one};
    try_set(c, a, 2, 1);
}

static void set_null_animation(bad_ctx *c)
{
    amx_animation *a[1] = {NULL};
    try_set(c, a, 1, 0);
}

/* ---- skeletons ---- */

static void try_skeleton(bad_ctx *c, amx_bone_desc *bones, uint32_t count)
{
    amx_skeleton *out = (amx_skeleton *)SENTINEL;
    c->takes_err = true;
    c->result = amx_skeleton_create(bones, count, A(c), &out, &c->err);
    c->untouched = out == (amx_skeleton *)SENTINEL;
    if (c->result == AMX_OK)
        amx_skeleton_free(out);
}

#define BONE_CASE(fn, edit)              \
    static void fn(bad_ctx *c)           \
    {                                    \
        amx_bone_desc b[SD_BONES];       \
        amx_mat34 bind;                  \
        uint32_t count = SD_BONES;       \
        sd_bones(b, &bind);              \
        edit;                            \
        try_skeleton(c, b, count);       \
    }

BONE_CASE(bone_own_parent, b[2].parent = 2)
BONE_CASE(bone_parent_after, b[1].parent = 3)
BONE_CASE(bone_parent_below_minus_one, b[1].parent = -2)
BONE_CASE(bone_duplicate_name, b[3].name = "spine")
BONE_CASE(bone_empty_name, b[3].name = "")
BONE_CASE(bone_nan_pos, b[1].pos.y = NAN)
BONE_CASE(bone_inf_rot, b[1].rot.w = INFINITY)
BONE_CASE(bone_nan_lod, b[2].lod_distance = NAN)
BONE_CASE(bone_negative_lod, b[2].lod_distance = -1.0f)
BONE_CASE(bone_singular_rest, b[1].scale = amx_vec3_make(0.0f, 1.0f, 1.0f))
BONE_CASE(bone_count_zero, count = 0)
BONE_CASE(bone_count_over_limit, count = AMX_SKELETON_MAX_BONES + 1u)

static void instance_nan_blend(bad_ctx *c)
{
    amx_skeleton *skeleton = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    amx_skeleton_instance_desc d = {NAN, 0u};
    amx_skeleton_instance *out = (amx_skeleton_instance *)SENTINEL;
    c->result = amx_skeleton_instance_create(skeleton, &d, A(c), &out);
    c->untouched = out == (amx_skeleton_instance *)SENTINEL;
    if (c->result == AMX_OK)
        amx_skeleton_instance_free(out);
    amx_skeleton_free(skeleton);
}

static void instance_nan_distance(bad_ctx *c)
{
    amx_skeleton *skeleton = NULL;
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(skeleton, NULL, A(c), &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_set_distance(inst, 15.0f), AMX_OK);
    c->result = amx_skeleton_instance_set_distance(inst, NAN);
    c->untouched = amx_skeleton_instance_bone_computed(inst, 2) && !amx_skeleton_instance_bone_computed(inst, 3);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(skeleton);
}

/* ---- mixers ---- */

typedef struct mix_fixture {
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_value value;  /* channel "fx.alpha" (float) */
    uint32_t channel;
} mix_fixture;

static void mix_open(bad_ctx *c, mix_fixture *m)
{
    memset(m, 0, sizeof *m);
    CHECK_RESULT(sd_set(A(c), &m->set, NULL), AMX_OK);
    amx_mixer_desc d = {m->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&d, A(c), &m->mixer), AMX_OK);
    m->value.type = AMX_TYPE_FLOAT;
    amx_channel_desc cd = {NULL, "fx.alpha", &m->value, amx_track_default_zero_float(), NULL, 0, false,
                           AMX_DELTA_OP_AUTO};
    CHECK_RESULT(amx_mixer_add_channel(m->mixer, &cd, &m->channel), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(m->mixer, 0, 0), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(m->mixer, 0, 0.25f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(m->mixer, 0, 0.5f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_channel_weight(m->mixer, 0, m->channel, 0.75f), AMX_OK);
}

/* The state mix_open left. */
static bool mix_unchanged(const mix_fixture *m)
{
    return amx_mixer_slot_animation(m->mixer, 0) == 0 && amx_mixer_slot_time(m->mixer, 0) == 0.25f &&
           amx_mixer_slot_weight(m->mixer, 0) == 0.5f &&
           amx_mixer_channel_weight(m->mixer, 0, m->channel) == 0.75f && amx_mixer_has_channel(m->mixer, m->channel) &&
           amx_mixer_slot_animation(m->mixer, 1) == -1 && amx_mixer_animation_set(m->mixer) == m->set;
}

static void mix_close(mix_fixture *m)
{
    amx_mixer_free(m->mixer);
    amx_animation_set_free(m->set);
}

#define MIX_CASE(fn, call)               \
    static void fn(bad_ctx *c)           \
    {                                    \
        mix_fixture m;                   \
        mix_open(c, &m);                 \
        c->result = (call);              \
        c->untouched = mix_unchanged(&m); \
        mix_close(&m);                   \
    }

MIX_CASE(mixer_slot_out_of_range, amx_mixer_set_slot_animation(m.mixer, AMX_MIXER_SLOT_COUNT, 0))
MIX_CASE(mixer_slot_time_out_of_range, amx_mixer_set_slot_time(m.mixer, 99, 1.0f))
MIX_CASE(mixer_animation_out_of_range, amx_mixer_set_slot_animation(m.mixer, 1, 3))
MIX_CASE(mixer_nan_slot_time, amx_mixer_set_slot_time(m.mixer, 0, NAN))
MIX_CASE(mixer_inf_slot_time, amx_mixer_set_slot_time(m.mixer, 0, -INFINITY))
MIX_CASE(mixer_nan_slot_weight, amx_mixer_set_slot_weight(m.mixer, 0, NAN))
MIX_CASE(mixer_inf_slot_weight, amx_mixer_set_slot_weight(m.mixer, 0, INFINITY))
MIX_CASE(mixer_nan_channel_weight, amx_mixer_set_channel_weight(m.mixer, 0, m.channel, NAN))
MIX_CASE(mixer_negative_channel_weight, amx_mixer_set_channel_weight(m.mixer, 0, m.channel, -1.0f))
MIX_CASE(mixer_inf_channel_weight, amx_mixer_set_channel_weight(m.mixer, 0, m.channel, INFINITY))
MIX_CASE(mixer_channel_weight_absent_channel, amx_mixer_set_channel_weight(m.mixer, 0, m.channel + 1, 1.0f))
MIX_CASE(mixer_channel_weight_bad_slot, amx_mixer_set_channel_weight(m.mixer, 8, m.channel, 1.0f))
MIX_CASE(mixer_template_out_of_range, amx_mixer_apply_template(m.mixer, 0, 1, false))
MIX_CASE(mixer_remove_absent_channel, amx_mixer_remove_channel(m.mixer, m.channel + 1))
MIX_CASE(mixer_channel_id_out_of_range, amx_mixer_enable_channel(m.mixer, 1u << 30, false))
MIX_CASE(mixer_additive_slot_out_of_range, amx_mixer_set_slot_additive(m.mixer, AMX_MIXER_SLOT_COUNT, true))
MIX_CASE(mixer_eval_absent_channel,
         amx_mixer_eval_channels(m.mixer, (const uint32_t[2]){m.channel, m.channel + 2}, 2))

static void try_add_channel(bad_ctx *c, const char *name, amx_type type, const amx_track *def)
{
    mix_fixture m;
    mix_open(c, &m);
    amx_value v = amx_value_int(5);
    v.type = type;
    uint32_t id = 12345;
    amx_channel_desc cd = {"", name, &v, def, NULL, 0, true, AMX_DELTA_OP_AUTO};
    c->result = amx_mixer_add_channel(m.mixer, &cd, &id);
    c->untouched = mix_unchanged(&m) && id == 12345 && v.as.i == 5;
    mix_close(&m);
}

static void mixer_unknown_channel(bad_ctx *c) { try_add_channel(c, "nobody.pos", AMX_TYPE_VEC3, amx_track_default_zero_vec3()); }
static void mixer_value_type_mismatch(bad_ctx *c)
{
    try_add_channel(c, "hips.pos", AMX_TYPE_FLOAT, amx_track_default_zero_float());
}
static void mixer_default_type_mismatch(bad_ctx *c)
{
    try_add_channel(c, "hips.pos", AMX_TYPE_VEC3, amx_track_default_identity_quat());
}

static void mixer_multiply_float_channel(bad_ctx *c)
{
    mix_fixture m;
    mix_open(c, &m);
    amx_value v = amx_value_int(5);
    v.type = AMX_TYPE_FLOAT;
    uint32_t id = 12345;
    amx_channel_desc cd = {NULL, "fx.alpha", &v, amx_track_default_zero_float(), NULL, 0, false,
                           AMX_DELTA_OP_MULTIPLY};
    c->result = amx_mixer_add_channel(m.mixer, &cd, &id);
    c->untouched = mix_unchanged(&m) && id == 12345 && v.as.i == 5;
    mix_close(&m);
}

static void mixer_no_set(bad_ctx *c)
{
    amx_mixer *mixer = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, A(c), &mixer), AMX_OK);
    c->result = amx_mixer_set_slot_animation(mixer, 0, 0);
    c->untouched = amx_mixer_slot_animation(mixer, 0) == -1;
    amx_mixer_free(mixer);
}

static void mixer_bad_quat_blend(bad_ctx *c)
{
    amx_mixer_desc d = {NULL, AMX_QUAT_BLEND_COUNT, 0};
    amx_mixer *out = (amx_mixer *)SENTINEL;
    c->result = amx_mixer_create(&d, A(c), &out);
    c->untouched = out == (amx_mixer *)SENTINEL;
}

static void mixer_unknown_flag(bad_ctx *c)
{
    amx_mixer_desc d = {NULL, AMX_QUAT_BLEND_WEIGHTED_SUM, 0x80u};
    amx_mixer *out = (amx_mixer *)SENTINEL;
    c->result = amx_mixer_create(&d, A(c), &out);
    c->untouched = out == (amx_mixer *)SENTINEL;
}

/* ---- play lists ---- */

typedef struct pl_fixture {
    amx_animation_set *set;
    amx_playlist pl;
    amx_playlist before;
} pl_fixture;

static void pl_open(bad_ctx *c, pl_fixture *p)
{
    memset(p, 0, sizeof *p); /* defined padding: pl_unchanged compares bytes */
    CHECK_RESULT(sd_set(A(c), &p->set, NULL), AMX_OK);
    amx_playlist_init(&p->pl, p->set);
    CHECK_RESULT(amx_playlist_set_animation(&p->pl, 0, 1), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&p->pl, 0, 1.0f), AMX_OK);
    memcpy(&p->before, &p->pl, sizeof p->pl);
}

static bool pl_unchanged(const pl_fixture *p) { return memcmp(&p->pl, &p->before, sizeof p->pl) == 0; }

#define PL_CASE(fn, call)                \
    static void fn(bad_ctx *c)           \
    {                                    \
        pl_fixture p;                    \
        pl_open(c, &p);                  \
        c->result = (call);              \
        c->untouched = pl_unchanged(&p); \
        amx_animation_set_free(p.set);   \
    }

PL_CASE(playlist_slot_out_of_range, amx_playlist_set_speed(&p.pl, AMX_MIXER_SLOT_COUNT, 1.0f))
PL_CASE(playlist_animation_out_of_range, amx_playlist_set_animation(&p.pl, 1, 3))
PL_CASE(playlist_template_out_of_range, amx_playlist_set_template(&p.pl, 0, 1, false))
PL_CASE(playlist_nan_origin, amx_playlist_set_time_origin(&p.pl, 0, (double)NAN))
PL_CASE(playlist_inf_speed, amx_playlist_set_speed(&p.pl, 0, INFINITY))
PL_CASE(playlist_nan_weight, amx_playlist_set_start_weight(&p.pl, 0, NAN, 0.0))
PL_CASE(playlist_nan_weight_time, amx_playlist_set_end_weight(&p.pl, 0, 1.0f, (double)NAN))
PL_CASE(playlist_smoothness_range, amx_playlist_set_smoothness(&p.pl, 0, 1.5f))
PL_CASE(playlist_bad_wrap_mode, amx_playlist_set_wrap_mode(&p.pl, 0, AMX_WRAP_MODE_COUNT))
PL_CASE(playlist_bad_sync_group, amx_playlist_set_sync_group(&p.pl, 0, AMX_MIXER_SLOT_COUNT))
PL_CASE(playlist_additive_out_of_range, amx_playlist_set_additive(&p.pl, AMX_MIXER_SLOT_COUNT, true))
PL_CASE(playlist_transition_negative, amx_playlist_transition(&p.pl, 0, 1.0, -0.5f, AMX_WRAP_MODE_CLAMP, NULL))
PL_CASE(playlist_transition_nan_time, amx_playlist_transition(&p.pl, 0, (double)NAN, 0.5f, AMX_WRAP_MODE_CLAMP, NULL))
PL_CASE(playlist_transition_unknown_animation,
        amx_playlist_transition(&p.pl, 7, 1.0, 0.5f, AMX_WRAP_MODE_CLAMP, NULL))

static void playlist_setup_nan_time(bad_ctx *c)
{
    pl_fixture p;
    amx_mixer *mixer = NULL;
    pl_open(c, &p);
    amx_mixer_desc d = {p.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&d, A(c), &mixer), AMX_OK);
    c->result = amx_playlist_setup_mixer(&p.pl, mixer, (double)NAN);
    c->untouched = pl_unchanged(&p) && amx_mixer_slot_animation(mixer, 0) == -1;
    amx_mixer_free(mixer);
    amx_animation_set_free(p.set);
}

static void playlist_setup_other_set(bad_ctx *c)
{
    pl_fixture p;
    amx_mixer *mixer = NULL;
    pl_open(c, &p);
    CHECK_RESULT(amx_mixer_create(NULL, A(c), &mixer), AMX_OK);
    c->result = amx_playlist_setup_mixer(&p.pl, mixer, 1.0);
    c->untouched = pl_unchanged(&p) && amx_mixer_slot_animation(mixer, 0) == -1;
    amx_mixer_free(mixer);
    amx_animation_set_free(p.set);
}

/* ---- values, transforms, animatables ---- */

static void value_blend_nan(bad_ctx *c)
{
    amx_value dst = amx_value_float(1.0f), src = amx_value_float(2.0f);
    c->result = amx_value_blend(&dst, &src, NAN);
    c->untouched = dst.as.f == 1.0f;
}

static void value_blend_type_mismatch(bad_ctx *c)
{
    amx_value dst = amx_value_float(1.0f), src = amx_value_int(2);
    c->result = amx_value_blend(&dst, &src, 0.5f);
    c->untouched = dst.type == AMX_TYPE_FLOAT && dst.as.f == 1.0f;
}

static void value_affect_type_mismatch(bad_ctx *c)
{
    amx_value dst = amx_value_bool(true), src = amx_value_string("x");
    c->result = amx_value_affect(&dst, &src);
    c->untouched = dst.type == AMX_TYPE_BOOL && dst.as.b;
}

static void transform_nan_pos(bad_ctx *c)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    c->result = amx_transform_set_pos(&t, amx_vec3_make(0.0f, NAN, 0.0f));
    c->untouched = amx_transform_pos(&t).y == 0.0f;
}

static void transform_inf_rot(bad_ctx *c)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    c->result = amx_transform_set_rot_quat(&t, amx_quat_make(INFINITY, 0, 0, 1));
    c->untouched = amx_transform_rot_quat(&t).x == 0.0f;
}

static void transform_parent_cycle(bad_ctx *c)
{
    amx_transform a, b, d;
    CHECK_RESULT(amx_transform_init(&a, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_init(&b, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_init(&d, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&b, &a), AMX_OK);
    CHECK_RESULT(amx_transform_set_parent(&d, &b), AMX_OK);
    c->result = amx_transform_set_parent(&a, &d);
    c->untouched = a.parent == NULL;
}

static void transform_own_parent(bad_ctx *c)
{
    amx_transform a;
    CHECK_RESULT(amx_transform_init(&a, NULL, NULL), AMX_OK);
    c->result = amx_transform_set_parent(&a, &a);
    c->untouched = a.parent == NULL;
}

static void animatable_cycle(bad_ctx *c)
{
    amx_animatable a, b;
    uint32_t fa[1], fb[1];
    amx_animatable_desc da = {NULL, NULL, NULL, 0, 1, fa, 1}, db = {NULL, NULL, NULL, 0, 1, fb, 1};
    CHECK_RESULT(amx_animatable_init(&a, &da, NULL), AMX_OK);
    CHECK_RESULT(amx_animatable_init(&b, &db, NULL), AMX_OK);
    CHECK_RESULT(amx_animatable_set_parent(&b, &a, 0), AMX_OK);
    c->result = amx_animatable_set_parent(&a, &b, 0);
    c->untouched = a.parent == NULL && b.parent == &a;
}

static void animatable_child_bit_range(bad_ctx *c)
{
    amx_animatable a, b;
    uint32_t fa[1], fb[1];
    amx_animatable_desc da = {NULL, NULL, NULL, 0, 1, fa, 1}, db = {NULL, NULL, NULL, 0, 0, fb, 1};
    CHECK_RESULT(amx_animatable_init(&a, &da, NULL), AMX_OK);
    CHECK_RESULT(amx_animatable_init(&b, &db, NULL), AMX_OK);
    c->result = amx_animatable_set_parent(&b, &a, 1);
    c->untouched = b.parent == NULL;
}

/* ---- assets and lookups ---- */

static void asset_duplicate_skeleton_names(bad_ctx *c)
{
    amx_animation_set *set = NULL;
    amx_skeleton *s[2] = {NULL, NULL};
    CHECK_RESULT(sd_set(A(c), &set, NULL), AMX_OK);
    CHECK_RESULT(sd_skeleton(A(c), &s[0], NULL), AMX_OK);
    CHECK_RESULT(sd_skeleton(A(c), &s[1], NULL), AMX_OK);
    static const char *const names[2] = {"body", "body"};
    amx_asset_desc d = {set, s, names, 2};
    amx_asset *out = (amx_asset *)SENTINEL;
    c->takes_err = true;
    c->result = amx_asset_create(&d, A(c), &out, &c->err);
    c->untouched = out == (amx_asset *)SENTINEL;
    amx_animation_set_free(set);
    amx_skeleton_free(s[0]);
    amx_skeleton_free(s[1]);
}

/* Every find function with an unknown name: NOT_FOUND, index untouched. */
static void lookup_unknown_names(bad_ctx *c)
{
    amx_asset *asset = NULL;
    CHECK_RESULT(sd_asset(A(c), &asset, NULL), AMX_OK);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t i[6] = {77, 77, 77, 77, 77, 77};
    amx_result r[6] = {
        amx_asset_find_skeleton(asset, "nobody", &i[0]),
        amx_animation_set_find_animation(set, "dance", &i[1]),
        amx_animation_set_find_template(set, "lower", &i[2]),
        amx_animation_set_find_channel(set, "hips.pos ", &i[3]),
        amx_animation_find_track(amx_animation_set_animation(set, 0), "tail.rotquat", &i[4]),
        amx_skeleton_find_bone(amx_asset_skeleton(asset, 0), "Hips", &i[5]),
    };
    c->result = AMX_ERR_NOT_FOUND;
    c->untouched = true;
    for (int k = 0; k < 6; k++) {
        CHECK_MSG(r[k] == AMX_ERR_NOT_FOUND, "lookup %d: %s", k, amx_result_name(r[k]));
        c->untouched = c->untouched && i[k] == 77;
    }
    amx_asset_free(asset);
}

/* ---- IK (ik.h): each case runs validate, then run (same code; run changes
 * neither the pose nor the job's outputs) ---- */

typedef struct ik_fixture {
    amx_skeleton *skeleton;
    amx_skeleton_instance *inst;
    amx_quat rot[SD_BONES];
} ik_fixture;

/* root > hips > spine > head, hips > arm; matrices computed. */
static void ik_open(bad_ctx *c, ik_fixture *f)
{
    memset(f, 0, sizeof *f);
    CHECK_RESULT(sd_skeleton(A(c), &f->skeleton, NULL), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(f->skeleton, NULL, A(c), &f->inst), AMX_OK);
    amx_skeleton_instance_compute(f->inst, NULL);
    for (uint32_t b = 0; b < SD_BONES; b++)
        f->rot[b] = amx_transform_rot_quat(amx_skeleton_instance_bone(f->inst, b));
}

static bool ik_pose_unchanged(ik_fixture *f)
{
    for (uint32_t b = 0; b < SD_BONES; b++) {
        amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(f->inst, b));
        if (memcmp(&q, &f->rot[b], sizeof q) != 0)
            return false;
    }
    return true;
}

static void ik_close(ik_fixture *f)
{
    amx_skeleton_instance_free(f->inst);
    amx_skeleton_free(f->skeleton);
}

static void ik_euler(ik_fixture *f, uint32_t bone)
{
    CHECK_RESULT(amx_transform_set_mode(amx_skeleton_instance_bone(f->inst, bone), AMX_ROTATION_MODE_EULER,
                                        AMX_EULER_ORDER_XYZ),
                 AMX_OK);
}

/* Two-bone job hips -> spine -> head, one field changed by `edit`. */
#define IK_TWO_BONE_CASE(fn, edit)                                                                  \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ik_fixture f;                                                                               \
        ik_open(c, &f);                                                                             \
        amx_ik_two_bone_job job;                                                                    \
        memset(&job, 0, sizeof job);                                                                \
        job.instance = f.inst, job.start_bone = 1, job.mid_bone = 2, job.end_bone = 3;              \
        job.target = amx_vec3_make(0.3f, 1.2f, 0.2f), job.weight = 1.0f, job.reached = true;       \
        amx_ik_two_bone_job *j = &job;                                                              \
        edit;                                                                                       \
        c->result = amx_ik_two_bone_validate(j);                                                    \
        amx_result run = amx_ik_two_bone_run(j);                                                    \
        c->untouched = run == c->result && ik_pose_unchanged(&f) && (c->result == AMX_OK || job.reached); \
        ik_close(&f);                                                                               \
    }

IK_TWO_BONE_CASE(ik2_null_job, j = NULL)
IK_TWO_BONE_CASE(ik2_null_instance, job.instance = NULL)
IK_TWO_BONE_CASE(ik2_start_out_of_range, job.start_bone = SD_BONES)
IK_TWO_BONE_CASE(ik2_end_out_of_range, job.end_bone = UINT32_MAX)
IK_TWO_BONE_CASE(ik2_mid_above_start, (job.start_bone = 2, job.mid_bone = 1))
IK_TWO_BONE_CASE(ik2_mid_is_start, job.mid_bone = 1)
IK_TWO_BONE_CASE(ik2_end_not_below_mid, (job.mid_bone = 4, job.end_bone = 3))
IK_TWO_BONE_CASE(ik2_start_euler, ik_euler(&f, 1))
IK_TWO_BONE_CASE(ik2_mid_euler, ik_euler(&f, 2))
IK_TWO_BONE_CASE(ik2_end_euler, (ik_euler(&f, 3), job.weight = 0.0f))
IK_TWO_BONE_CASE(ik2_nan_target, job.target.y = NAN)
IK_TWO_BONE_CASE(ik2_inf_pole, job.pole.x = INFINITY)
IK_TWO_BONE_CASE(ik2_nan_mid_axis, job.mid_axis.z = NAN)
IK_TWO_BONE_CASE(ik2_inf_twist, job.twist = -INFINITY)
IK_TWO_BONE_CASE(ik2_nan_softness, job.softness = NAN)
IK_TWO_BONE_CASE(ik2_nan_weight, job.weight = NAN)
IK_TWO_BONE_CASE(ik2_softness_above_one, job.softness = 1.5f)
IK_TWO_BONE_CASE(ik2_negative_softness, job.softness = -0.25f)
IK_TWO_BONE_CASE(ik2_weight_above_one, job.weight = 1.01f)
IK_TWO_BONE_CASE(ik2_negative_weight, job.weight = -0.5f)
IK_TWO_BONE_CASE(ik2_order_bones_before_numbers, (job.end_bone = 9, job.target.x = NAN))
IK_TWO_BONE_CASE(ik2_order_finite_before_range, (job.softness = 2.0f, job.weight = INFINITY))

/* Aim job on head, one field changed by `edit`. */
#define IK_AIM_CASE(fn, edit)                                                                       \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ik_fixture f;                                                                               \
        ik_open(c, &f);                                                                             \
        amx_ik_aim_job job;                                                                         \
        memset(&job, 0, sizeof job);                                                                \
        job.instance = f.inst, job.bone = 3, job.target = amx_vec3_make(0.0f, 2.0f, 1.0f);         \
        job.forward = amx_vec3_make(0.0f, 0.0f, 1.0f), job.weight = 1.0f, job.reached = true;      \
        amx_ik_aim_job *j = &job;                                                                   \
        edit;                                                                                       \
        c->result = amx_ik_aim_validate(j);                                                         \
        amx_result run = amx_ik_aim_run(j);                                                         \
        c->untouched = run == c->result && ik_pose_unchanged(&f) && job.reached;                    \
        ik_close(&f);                                                                               \
    }

IK_AIM_CASE(aim_null_job, j = NULL)
IK_AIM_CASE(aim_null_instance, job.instance = NULL)
IK_AIM_CASE(aim_bone_out_of_range, job.bone = SD_BONES)
IK_AIM_CASE(aim_euler, ik_euler(&f, 3))
IK_AIM_CASE(aim_nan_target, job.target.z = NAN)
IK_AIM_CASE(aim_inf_forward, job.forward.x = INFINITY)
IK_AIM_CASE(aim_nan_up, job.up.y = NAN)
IK_AIM_CASE(aim_inf_pole, job.pole.y = -INFINITY)
IK_AIM_CASE(aim_nan_offset, job.offset.x = NAN)
IK_AIM_CASE(aim_nan_twist, job.twist = NAN)
IK_AIM_CASE(aim_inf_weight, job.weight = INFINITY)
IK_AIM_CASE(aim_zero_forward, job.forward = amx_vec3_make(0.0f, 0.0f, 0.0f))
IK_AIM_CASE(aim_weight_above_one, job.weight = 2.0f)
IK_AIM_CASE(aim_negative_weight, job.weight = -0.01f)

/* Chain job root -> hips -> spine -> head (limits[3] when `limited`), one field changed by `edit`. */
#define IK_CHAIN_CASE(fn, limited, edit)                                                            \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ik_fixture f;                                                                               \
        ik_open(c, &f);                                                                             \
        uint32_t bones[AMX_IK_CHAIN_MAX_BONES + 8] = {0, 1, 2, 3};                                  \
        amx_ik_joint_limit limits[AMX_IK_CHAIN_MAX_BONES + 8];                                      \
        memset(limits, 0, sizeof limits);                                                           \
        limits[0].type = AMX_IK_LIMIT_CONE, limits[0].max_angle = 1.0f;                            \
        limits[1].type = AMX_IK_LIMIT_HINGE, limits[1].axis = amx_vec3_make(1.0f, 0.0f, 0.0f);     \
        limits[1].min_angle = -1.0f, limits[1].max_angle = 1.0f;                                   \
        amx_ik_chain_job job;                                                                       \
        memset(&job, 0, sizeof job);                                                                \
        job.instance = f.inst, job.bones = bones, job.bone_count = 4;                               \
        job.limits = (limited) ? limits : NULL;                                                     \
        job.target = amx_vec3_make(0.2f, 1.0f, 0.3f), job.weight = 1.0f;                           \
        job.reached = true, job.distance = -7.0f, job.iterations_used = 77;                         \
        amx_ik_chain_job *j = &job;                                                                 \
        edit;                                                                                       \
        c->result = amx_ik_chain_validate(j);                                                       \
        amx_result run = amx_ik_chain_run(j);                                                       \
        c->untouched = run == c->result && ik_pose_unchanged(&f) &&                                 \
                       (c->result == AMX_OK || (job.reached && job.distance == -7.0f &&             \
                                                job.iterations_used == 77));                        \
        ik_close(&f);                                                                               \
    }

IK_CHAIN_CASE(chain_null_job, false, j = NULL)
IK_CHAIN_CASE(chain_null_instance, false, job.instance = NULL)
IK_CHAIN_CASE(chain_null_bones, false, job.bones = NULL)
IK_CHAIN_CASE(chain_one_bone, false, job.bone_count = 1)
IK_CHAIN_CASE(chain_unknown_limit_type, true, limits[2].type = AMX_IK_LIMIT_TYPE_COUNT)
IK_CHAIN_CASE(chain_over_limit, false, job.bone_count = AMX_IK_CHAIN_MAX_BONES + 1u)
IK_CHAIN_CASE(chain_bone_out_of_range, false, bones[2] = 99)
IK_CHAIN_CASE(chain_bone_not_below, false, (bones[2] = 4))
IK_CHAIN_CASE(chain_reversed, false, (bones[0] = 3, bones[3] = 0))
IK_CHAIN_CASE(chain_repeated_bone, false, bones[2] = 1)
IK_CHAIN_CASE(chain_joint_euler, false, ik_euler(&f, 2))
IK_CHAIN_CASE(chain_tip_euler, false, (ik_euler(&f, 3), job.weight = 0.0f))
IK_CHAIN_CASE(chain_nan_target, false, job.target.x = NAN)
IK_CHAIN_CASE(chain_inf_effector_offset, false, job.effector_offset.z = INFINITY)
IK_CHAIN_CASE(chain_nan_tolerance, false, job.tolerance = NAN)
IK_CHAIN_CASE(chain_nan_weight, false, job.weight = NAN)
IK_CHAIN_CASE(chain_nan_cone_angle, true, limits[0].max_angle = NAN)
IK_CHAIN_CASE(chain_inf_hinge_axis, true, limits[1].axis.y = INFINITY)
IK_CHAIN_CASE(chain_nan_hinge_min, true, limits[1].min_angle = NAN)
IK_CHAIN_CASE(chain_negative_tolerance, false, job.tolerance = -1e-3f)
IK_CHAIN_CASE(chain_cone_above_pi, true, limits[0].max_angle = 3.2f)
IK_CHAIN_CASE(chain_negative_cone, true, limits[0].max_angle = -0.1f)
IK_CHAIN_CASE(chain_hinge_zero_axis, true, limits[1].axis = amx_vec3_make(0.0f, 0.0f, 0.0f))
IK_CHAIN_CASE(chain_hinge_min_above_max, true, (limits[1].min_angle = 0.5f, limits[1].max_angle = 0.25f))
IK_CHAIN_CASE(chain_hinge_below_minus_pi, true, limits[1].min_angle = -3.2f)
IK_CHAIN_CASE(chain_weight_above_one, false, job.weight = 1.5f)
IK_CHAIN_CASE(chain_negative_weight, false, job.weight = -1.0f)
IK_CHAIN_CASE(chain_order_count_first, true, /* the count is checked before the limits are read */
              (limits[0].max_angle = NAN, limits[2].type = AMX_IK_LIMIT_TYPE_COUNT, job.bone_count = 40))
IK_CHAIN_CASE(chain_order_finite_before_range, true, (limits[0].max_angle = 9.0f, limits[1].min_angle = NAN))

/* The pose form (ik.h): the same jobs on an amx_pose and its model matrices;
 * run changes neither the pose, the matrices nor the job's outputs. */

typedef struct ikp_fixture {
    amx_skeleton *skeleton;
    amx_pose *pose, *other; /* other: a pose of another bone count */
    amx_mat34 model[SD_BONES], model0[SD_BONES];
    amx_quat rot[SD_BONES];
} ikp_fixture;

static void ikp_open(bad_ctx *c, ikp_fixture *f)
{
    memset(f, 0, sizeof *f);
    CHECK_RESULT(sd_skeleton(A(c), &f->skeleton, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_create(SD_BONES, f->skeleton, A(c), &f->pose), AMX_OK);
    CHECK_RESULT(amx_pose_create(SD_BONES - 1, NULL, A(c), &f->other), AMX_OK);
    amx_pose_to_model(f->skeleton, f->pose, f->model);
    memcpy(f->model0, f->model, sizeof f->model);
    memcpy(f->rot, f->pose->rotations, sizeof f->rot);
}

static bool ikp_unchanged(const ikp_fixture *f)
{
    return memcmp(f->model0, f->model, sizeof f->model) == 0 &&
           memcmp(f->rot, f->pose->rotations, sizeof f->rot) == 0;
}

static void ikp_close(ikp_fixture *f)
{
    amx_pose_free(f->other);
    amx_pose_free(f->pose);
    amx_skeleton_free(f->skeleton);
}

/* Two-bone pose job hips -> spine -> head, one field changed by `edit`. */
#define IKP_TWO_BONE_CASE(fn, edit)                                                                 \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ikp_fixture f;                                                                              \
        ikp_open(c, &f);                                                                            \
        amx_ik_two_bone_pose_job job;                                                               \
        memset(&job, 0, sizeof job);                                                                \
        job.skeleton = f.skeleton, job.pose = f.pose, job.model = f.model;                          \
        job.start_bone = 1, job.mid_bone = 2, job.end_bone = 3;                                     \
        job.target = amx_vec3_make(0.3f, 1.2f, 0.2f), job.weight = 1.0f, job.reached = true;       \
        amx_ik_two_bone_pose_job *j = &job;                                                         \
        edit;                                                                                       \
        c->result = amx_ik_two_bone_pose_validate(j);                                               \
        amx_result run = amx_ik_two_bone_pose_run(j);                                               \
        c->untouched = run == c->result && ikp_unchanged(&f) && job.reached;                        \
        ikp_close(&f);                                                                              \
    }

IKP_TWO_BONE_CASE(ikp2_null_job, j = NULL)
IKP_TWO_BONE_CASE(ikp2_null_skeleton, job.skeleton = NULL)
IKP_TWO_BONE_CASE(ikp2_null_pose, job.pose = NULL)
IKP_TWO_BONE_CASE(ikp2_null_model, job.model = NULL)
IKP_TWO_BONE_CASE(ikp2_other_bone_count, job.pose = f.other)
IKP_TWO_BONE_CASE(ikp2_unknown_flag, job.flags = 2u)
IKP_TWO_BONE_CASE(ikp2_start_out_of_range, job.start_bone = SD_BONES)
IKP_TWO_BONE_CASE(ikp2_end_not_below_mid, job.end_bone = 4)
IKP_TWO_BONE_CASE(ikp2_nan_target, job.target.z = NAN)
IKP_TWO_BONE_CASE(ikp2_nan_parent_model, (f.model[0].m[4] = NAN, f.model0[0].m[4] = NAN))
IKP_TWO_BONE_CASE(ikp2_inf_end_model, (f.model[3].m[10] = INFINITY, f.model0[3].m[10] = INFINITY))
IKP_TWO_BONE_CASE(ikp2_nan_mid_rotation, (f.pose->rotations[2].w = NAN, f.rot[2].w = NAN))
IKP_TWO_BONE_CASE(ikp2_softness_above_one, job.softness = 1.5f)
IKP_TWO_BONE_CASE(ikp2_weight_above_one, job.weight = 1.01f)
IKP_TWO_BONE_CASE(ikp2_order_bones_before_numbers, (job.end_bone = 9, job.target.x = NAN))

/* Aim pose job on head, one field changed by `edit`. */
#define IKP_AIM_CASE(fn, edit)                                                                      \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ikp_fixture f;                                                                              \
        ikp_open(c, &f);                                                                            \
        amx_ik_aim_pose_job job;                                                                    \
        memset(&job, 0, sizeof job);                                                                \
        job.skeleton = f.skeleton, job.pose = f.pose, job.model = f.model, job.bone = 3;           \
        job.target = amx_vec3_make(0.0f, 2.0f, 1.0f), job.forward = amx_vec3_make(0.0f, 0.0f, 1.0f); \
        job.weight = 1.0f, job.reached = true;                                                      \
        amx_pose scratch = *f.pose; /* for the cases that break a pose */                          \
        (void)scratch;                                                                              \
        amx_ik_aim_pose_job *j = &job;                                                              \
        edit;                                                                                       \
        c->result = amx_ik_aim_pose_validate(j);                                                    \
        amx_result run = amx_ik_aim_pose_run(j);                                                    \
        c->untouched = run == c->result && ikp_unchanged(&f) && job.reached;                        \
        ikp_close(&f);                                                                              \
    }

IKP_AIM_CASE(ikpa_null_job, j = NULL)
IKP_AIM_CASE(ikpa_null_pose_rotations, (scratch.rotations = NULL, job.pose = &scratch))
IKP_AIM_CASE(ikpa_other_bone_count, job.pose = f.other)
IKP_AIM_CASE(ikpa_bone_out_of_range, job.bone = SD_BONES)
IKP_AIM_CASE(ikpa_nan_parent_model, (f.model[2].m[0] = NAN, f.model0[2].m[0] = NAN))
IKP_AIM_CASE(ikpa_inf_rotation, (f.pose->rotations[3].x = INFINITY, f.rot[3].x = INFINITY))
IKP_AIM_CASE(ikpa_nan_up, job.up.x = NAN)
IKP_AIM_CASE(ikpa_zero_forward, job.forward = amx_vec3_make(0.0f, 0.0f, 0.0f))
IKP_AIM_CASE(ikpa_weight_above_one, job.weight = 2.0f)

/* Chain pose job root -> hips -> spine -> head, one field changed by `edit`. */
#define IKP_CHAIN_CASE(fn, edit)                                                                    \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        ikp_fixture f;                                                                              \
        ikp_open(c, &f);                                                                            \
        uint32_t bones[AMX_IK_CHAIN_MAX_BONES + 8] = {0, 1, 2, 3};                                  \
        amx_ik_joint_limit limits[AMX_IK_CHAIN_MAX_BONES + 8];                                      \
        memset(limits, 0, sizeof limits);                                                           \
        amx_ik_chain_pose_job job;                                                                  \
        memset(&job, 0, sizeof job);                                                                \
        job.skeleton = f.skeleton, job.pose = f.pose, job.model = f.model;                          \
        job.bones = bones, job.bone_count = 4, job.target = amx_vec3_make(0.2f, 1.0f, 0.3f);       \
        job.weight = 1.0f, job.reached = true, job.distance = -7.0f, job.iterations_used = 77;     \
        amx_ik_chain_pose_job *j = &job;                                                            \
        edit;                                                                                       \
        c->result = amx_ik_chain_pose_validate(j);                                                  \
        amx_result run = amx_ik_chain_pose_run(j);                                                  \
        c->untouched = run == c->result && ikp_unchanged(&f) && job.reached && job.distance == -7.0f && \
                       job.iterations_used == 77;                                                   \
        ikp_close(&f);                                                                              \
    }

IKP_CHAIN_CASE(ikpc_null_bones, job.bones = NULL)
IKP_CHAIN_CASE(ikpc_null_model, job.model = NULL)
IKP_CHAIN_CASE(ikpc_one_bone, job.bone_count = 1)
IKP_CHAIN_CASE(ikpc_over_limit, job.bone_count = AMX_IK_CHAIN_MAX_BONES + 1u)
IKP_CHAIN_CASE(ikpc_unknown_limit_type, (job.limits = limits, limits[1].type = AMX_IK_LIMIT_TYPE_COUNT))
IKP_CHAIN_CASE(ikpc_bone_not_below, bones[2] = 4)
IKP_CHAIN_CASE(ikpc_nan_tip_model, (f.model[3].m[9] = NAN, f.model0[3].m[9] = NAN))
IKP_CHAIN_CASE(ikpc_nan_joint_rotation, (f.pose->rotations[1].y = NAN, f.rot[1].y = NAN))
IKP_CHAIN_CASE(ikpc_negative_tolerance, job.tolerance = -1e-3f)
IKP_CHAIN_CASE(ikpc_weight_above_one, job.weight = 1.5f)

/* ---- retargeting (retarget.h) ---- */

/* An animation "clip" of one CONSTANT track `name` of `type` (base_track keys). */
static amx_animation *retarget_clip(bad_ctx *c, const char *name, amx_type type)
{
    return one_track_animation(c, "clip", name, type);
}

typedef struct rt_fixture {
    amx_skeleton *source, *target;
    amx_animation *anim;
    amx_retarget_desc desc;
    amx_retarget_bone_pair pairs[4];
    amx_allocator half;
} rt_fixture;

static void rt_open(bad_ctx *c, rt_fixture *f, const char *track, amx_type type)
{
    memset(f, 0, sizeof *f);
    CHECK_RESULT(sd_skeleton(A(c), &f->source, NULL), AMX_OK);
    CHECK_RESULT(sd_skeleton(A(c), &f->target, NULL), AMX_OK);
    f->anim = retarget_clip(c, track, type);
    f->desc.source = f->source;
    f->desc.target = f->target;
    f->desc.animation = f->anim;
    f->desc.bone_map = f->pairs;
    f->half = *A(c);
    f->half.free = NULL;
}

static void try_retarget(bad_ctx *c, rt_fixture *f, const amx_retarget_desc *d, const amx_allocator *a,
                         bool null_out)
{
    amx_animation *out = (amx_animation *)SENTINEL;
    c->takes_err = true;
    c->result = amx_retarget_animation(d, a, null_out ? NULL : &out, &c->err);
    c->untouched = c->result == AMX_OK ? out != (amx_animation *)SENTINEL : out == (amx_animation *)SENTINEL;
    if (c->result == AMX_OK && !null_out)
        amx_animation_free(out);
    amx_animation_free(f->anim);
    amx_skeleton_free(f->source);
    amx_skeleton_free(f->target);
}

/* Retargets a "hips.pos" (or `track` of `type`) clip with `edit` applied to f.desc / f.pairs. */
#define RETARGET_CASE(fn, track, type, edit)                                                        \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        rt_fixture f;                                                                               \
        rt_open(c, &f, track, type);                                                                \
        const amx_retarget_desc *d = &f.desc;                                                       \
        const amx_allocator *alloc = A(c);                                                          \
        bool null_out = false;                                                                      \
        edit;                                                                                       \
        (void)alloc, (void)d, (void)null_out;                                                       \
        try_retarget(c, &f, d, alloc, null_out);                                                    \
    }

RETARGET_CASE(rt_valid, "hips.pos", AMX_TYPE_VEC3, (void)0)
RETARGET_CASE(rt_null_desc, "hips.pos", AMX_TYPE_VEC3, d = NULL)
RETARGET_CASE(rt_null_source, "hips.pos", AMX_TYPE_VEC3, f.desc.source = NULL)
RETARGET_CASE(rt_null_target, "hips.pos", AMX_TYPE_VEC3, f.desc.target = NULL)
RETARGET_CASE(rt_null_animation, "hips.pos", AMX_TYPE_VEC3, f.desc.animation = NULL)
RETARGET_CASE(rt_null_out, "hips.pos", AMX_TYPE_VEC3, null_out = true)
RETARGET_CASE(rt_null_bone_map, "hips.pos", AMX_TYPE_VEC3, (f.desc.bone_map = NULL, f.desc.bone_map_count = 1))
RETARGET_CASE(rt_pair_null_name, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"hips", NULL}, f.desc.bone_map_count = 1))
RETARGET_CASE(rt_pair_empty_name, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"", "hips"}, f.desc.bone_map_count = 1))
RETARGET_CASE(rt_bad_rotation_mode, "hips.pos", AMX_TYPE_VEC3, f.desc.rotation = AMX_RETARGET_ROTATION_COUNT)
RETARGET_CASE(rt_half_allocator, "hips.pos", AMX_TYPE_VEC3, alloc = &f.half)
RETARGET_CASE(rt_nan_scale, "hips.pos", AMX_TYPE_VEC3, f.desc.translation_scale = NAN)
RETARGET_CASE(rt_inf_scale, "hips.pos", AMX_TYPE_VEC3, f.desc.translation_scale = INFINITY)
RETARGET_CASE(rt_negative_scale, "hips.pos", AMX_TYPE_VEC3, f.desc.translation_scale = -1.0f)
RETARGET_CASE(rt_unknown_source_bone, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"pelvis", "hips"}, f.desc.bone_map_count = 1))
RETARGET_CASE(rt_unknown_target_bone, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"hips", "Hips"}, f.desc.bone_map_count = 1))
RETARGET_CASE(rt_source_in_two_pairs, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"hips", "hips"},
               f.pairs[1] = (amx_retarget_bone_pair){"hips", "spine"}, f.desc.bone_map_count = 2))
RETARGET_CASE(rt_target_in_two_pairs, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"spine", "spine"},
               f.pairs[1] = (amx_retarget_bone_pair){"head", "spine"}, f.desc.bone_map_count = 2))
RETARGET_CASE(rt_topology, "hips.pos", AMX_TYPE_VEC3,
              (f.pairs[0] = (amx_retarget_bone_pair){"hips", "spine"},
               f.pairs[1] = (amx_retarget_bone_pair){"spine", "hips"}, f.desc.bone_map_count = 2,
               f.desc.map_only = true))
RETARGET_CASE(rt_float_pos, "hips.pos", AMX_TYPE_FLOAT, (void)0)
RETARGET_CASE(rt_vec3_rotquat, "spine.rotquat", AMX_TYPE_VEC3, (void)0)
/* pos keys up to (3, 0, 0) scaled by 3e38: an infinite key. */
RETARGET_CASE(rt_key_overflow, "hips.pos", AMX_TYPE_VEC3, f.desc.translation_scale = 3e38f)

/* ---- root motion (root_motion.h) ---- */

/* Animation "walk": hips.pos (LINEAR vec3), hips.rotquat of `rot_kind`, plus `extra` (a float track) when non-NULL. */
static amx_animation *motion_clip(bad_ctx *c, amx_track_kind rot_kind, const char *extra)
{
    amx_track_desc d;
    amx_track *t[3] = {NULL, NULL, NULL};
    const char *names[3] = {"hips.pos", "hips.rotquat", extra};
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3);
    CHECK_RESULT(amx_track_create(&d, A(c), &t[0], NULL), AMX_OK);
    base_track(&d, rot_kind, AMX_TYPE_QUAT);
    CHECK_RESULT(amx_track_create(&d, A(c), &t[1], NULL), AMX_OK);
    if (extra) {
        base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT);
        CHECK_RESULT(amx_track_create(&d, A(c), &t[2], NULL), AMX_OK);
    }
    amx_animation_desc ad = {"walk", names, t, extra ? 3u : 2u, false, 0};
    amx_animation *a = NULL;
    CHECK_RESULT(amx_animation_create(&ad, A(c), &a, NULL), AMX_OK);
    return a;
}

static void try_extract(bad_ctx *c, amx_root_motion_desc *d, amx_animation *src, const amx_allocator *a)
{
    amx_animation *out = (amx_animation *)SENTINEL;
    c->takes_err = true;
    c->result = amx_root_motion_extract(d, a, &out, &c->err);
    c->untouched = out == (amx_animation *)SENTINEL;
    if (c->result == AMX_OK)
        amx_animation_free(out);
    amx_animation_free(src);
}

/* Extracts X|Z and yaw of "hips" from motion_clip(rot_kind, extra) with `edit` applied to d. */
#define EXTRACT_CASE(fn, rot_kind, extra, edit)                                                     \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        amx_animation *src = motion_clip(c, rot_kind, extra);                                      \
        amx_root_motion_desc desc = {src, "hips", NULL, AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Z, true, \
                                     {0, 0, 0}};                                                    \
        amx_root_motion_desc *d = &desc;                                                            \
        amx_allocator half = *A(c);                                                                 \
        const amx_allocator *alloc = A(c);                                                          \
        half.alloc = NULL;                                                                          \
        edit;                                                                                       \
        (void)half;                                                                                 \
        try_extract(c, d, src, alloc);                                                              \
    }

static char long_root[600];

static const char *make_long_root(void)
{
    memset(long_root, 'r', sizeof long_root - 1);
    long_root[sizeof long_root - 1] = 0;
    return long_root;
}

EXTRACT_CASE(rm_null_desc, AMX_TRACK_KIND_LINEAR, NULL, d = NULL)
EXTRACT_CASE(rm_null_source, AMX_TRACK_KIND_LINEAR, NULL, desc.source = NULL)
EXTRACT_CASE(rm_null_root, AMX_TRACK_KIND_LINEAR, NULL, desc.root = NULL)
EXTRACT_CASE(rm_empty_root, AMX_TRACK_KIND_LINEAR, NULL, desc.root = "")
EXTRACT_CASE(rm_unknown_axis, AMX_TRACK_KIND_LINEAR, NULL, desc.axes = 8u)
EXTRACT_CASE(rm_nothing, AMX_TRACK_KIND_LINEAR, NULL, (desc.axes = 0, desc.yaw = false))
EXTRACT_CASE(rm_half_allocator, AMX_TRACK_KIND_LINEAR, NULL, alloc = &half)
EXTRACT_CASE(rm_nan_up, AMX_TRACK_KIND_LINEAR, NULL, desc.up.y = NAN)
EXTRACT_CASE(rm_long_root, AMX_TRACK_KIND_LINEAR, NULL, desc.root = make_long_root())
EXTRACT_CASE(rm_no_pos, AMX_TRACK_KIND_LINEAR, NULL, desc.root = "spine")
EXTRACT_CASE(rm_no_rotquat, AMX_TRACK_KIND_LINEAR, NULL, (desc.root = "spine", desc.axes = 0))
EXTRACT_CASE(rm_motion_exists, AMX_TRACK_KIND_LINEAR, "hips.motion_yaw", (void)0)
EXTRACT_CASE(rm_yaw_bezier, AMX_TRACK_KIND_BEZIER, NULL, (void)0)
EXTRACT_CASE(rm_yaw_tcb, AMX_TRACK_KIND_TCB, NULL, (void)0)

/* A pos track from -3e38 to 3e38: the displacement from the first key overflows. */
static void rm_motion_overflow(bad_ctx *c)
{
    amx_track_desc d;
    amx_track *t = NULL;
    amx_vec3 v[4] = {{-3e38f, 0, 0}, {0, 0, 0}, {1, 0, 0}, {3e38f, 0, 0}};
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3);
    d.values.v3 = v;
    CHECK_RESULT(amx_track_create(&d, A(c), &t, NULL), AMX_OK);
    const char *name = "hips.pos";
    amx_animation_desc ad = {"walk", &name, &t, 1, false, 0};
    amx_animation *src = NULL;
    CHECK_RESULT(amx_animation_create(&ad, A(c), &src, NULL), AMX_OK);
    amx_root_motion_desc desc = {src, "hips", NULL, AMX_ROOT_MOTION_X, false, {0, 0, 0}};
    try_extract(c, &desc, src, A(c));
}

/* amx_root_motion_delta on an extracted walk. */
static void try_delta(bad_ctx *c, amx_vec3 up, double t0, double t1)
{
    amx_animation *src = motion_clip(c, AMX_TRACK_KIND_LINEAR, NULL), *anim = NULL;
    amx_root_motion_desc desc = {src, "hips", NULL, AMX_ROOT_MOTION_X, true, {0, 0, 0}};
    CHECK_RESULT(amx_root_motion_extract(&desc, A(c), &anim, NULL), AMX_OK);
    amx_vec3 pos = amx_vec3_make(7.0f, 7.0f, 7.0f);
    float yaw = 7.0f;
    c->result = amx_root_motion_delta(anim, "hips", up, true, t0, t1, &pos, &yaw);
    c->untouched = pos.x == 7.0f && pos.y == 7.0f && pos.z == 7.0f && yaw == 7.0f;
    amx_animation_free(anim);
    amx_animation_free(src);
}

static void rm_delta_nan_t0(bad_ctx *c) { try_delta(c, amx_vec3_make(0, 1, 0), (double)NAN, 1.0); }
static void rm_delta_inf_t1(bad_ctx *c) { try_delta(c, amx_vec3_make(0, 1, 0), 0.0, (double)INFINITY); }
static void rm_delta_nan_up(bad_ctx *c) { try_delta(c, amx_vec3_make(0, NAN, 0), 0.0, 1.0); }

/* amx_playlist_root_motion: slot 0 plays the extracted walk (`with_set`: else no set). */
static void try_playlist_motion(bad_ctx *c, bool with_set, bool slot_playing, amx_vec3 up, double g0, double g1)
{
    amx_animation *src = motion_clip(c, AMX_TRACK_KIND_LINEAR, NULL), *anims[1] = {NULL};
    amx_root_motion_desc desc = {src, "hips", NULL, AMX_ROOT_MOTION_X, true, {0, 0, 0}};
    CHECK_RESULT(amx_root_motion_extract(&desc, A(c), &anims[0], NULL), AMX_OK);
    amx_animation_free(src);
    amx_animation_set *set = NULL;
    amx_animation_set_desc sd = {anims, 1, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, A(c), &set, NULL), AMX_OK);
    amx_playlist pl;
    amx_playlist_init(&pl, with_set ? set : NULL);
    if (with_set && slot_playing)
        CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
    amx_vec3 pos = amx_vec3_make(7.0f, 7.0f, 7.0f);
    float yaw = 7.0f;
    c->result = amx_playlist_root_motion(&pl, "hips", up, g0, g1, &pos, &yaw);
    c->untouched = pos.x == 7.0f && pos.y == 7.0f && pos.z == 7.0f && yaw == 7.0f;
    amx_animation_set_free(set);
}

static void rm_playlist_no_set(bad_ctx *c) { try_playlist_motion(c, false, false, amx_vec3_make(0, 1, 0), 0.0, 1.0); }
static void rm_playlist_nan_time(bad_ctx *c)
{
    try_playlist_motion(c, true, true, amx_vec3_make(0, 1, 0), 0.0, (double)NAN);
}
static void rm_playlist_nan_up(bad_ctx *c)
{
    try_playlist_motion(c, true, true, amx_vec3_make(NAN, 0, 0), 0.0, 1.0);
}
static void rm_playlist_nan_up_no_slot(bad_ctx *c)
{
    try_playlist_motion(c, true, false, amx_vec3_make(NAN, 0, 0), 0.0, 1.0);
}

/* ---- markers (markers.h) ---- */

static void try_markers(bad_ctx *c, amx_type type, float begin, float end, bool loop, double t0, double t1)
{
    amx_track_desc d;
    amx_track *track = NULL;
    base_track(&d, AMX_TRACK_KIND_CONSTANT, type);
    CHECK_RESULT(amx_track_create(&d, A(c), &track, NULL), AMX_OK);
    amx_marker out[4];
    size_t count = 77;
    c->result = amx_markers_crossed(track, begin, end, loop, t0, t1, out, 4, &count);
    c->untouched = count == 77;
    amx_track_free(track);
}

static void markers_float_track(bad_ctx *c) { try_markers(c, AMX_TYPE_FLOAT, 0.0f, 1.5f, false, 0.0, 1.0); }
static void markers_nan_t0(bad_ctx *c) { try_markers(c, AMX_TYPE_STRING, 0.0f, 1.5f, false, (double)NAN, 1.0); }
static void markers_inf_t1(bad_ctx *c) { try_markers(c, AMX_TYPE_STRING, 0.0f, 1.5f, true, 0.0, -(double)INFINITY); }
static void markers_nan_begin(bad_ctx *c) { try_markers(c, AMX_TYPE_STRING, NAN, 1.5f, false, 0.0, 1.0); }
static void markers_end_before_begin(bad_ctx *c) { try_markers(c, AMX_TYPE_STRING, 1.5f, 0.0f, false, 0.0, 1.0); }
static void markers_too_many_periods(bad_ctx *c) { try_markers(c, AMX_TYPE_STRING, 0.0f, 1.5f, true, 0.0, 2e6); }
/* 1e17 .. 1e17 + 16 looping over a period of 1.5: beyond 2^53 periods (k + 1 == k): returns. */
static void markers_huge_times(bad_ctx *c)
{
    try_markers(c, AMX_TYPE_STRING, 0.0f, 1.5f, true, 1e17, 1e17 + 16.0);
    c->untouched = !c->untouched; /* valid: the count is written */
}

/* amx_playlist_markers: slot 0 plays an animation with track "events" of `type` (`with_set`: else no set). */
static void try_playlist_markers(bad_ctx *c, bool with_set, amx_type type, amx_wrap_mode wrap, double g0, double g1)
{
    amx_animation *anims[1] = {one_track_animation(c, "a", "events", type)};
    amx_animation_set *set = NULL;
    amx_animation_set_desc sd = {anims, 1, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, A(c), &set, NULL), AMX_OK);
    amx_playlist pl;
    amx_playlist_init(&pl, with_set ? set : NULL);
    if (with_set) {
        CHECK_RESULT(amx_playlist_set_animation(&pl, 0, 0), AMX_OK);
        CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, wrap), AMX_OK);
    }
    amx_playlist_marker out[4];
    size_t count = 77;
    c->result = amx_playlist_markers(&pl, "events", g0, g1, out, 4, &count);
    c->untouched = count == 77;
    amx_animation_set_free(set);
}

static void pl_markers_no_set(bad_ctx *c)
{
    try_playlist_markers(c, false, AMX_TYPE_STRING, AMX_WRAP_MODE_CLAMP, 0.0, 1.0);
}
static void pl_markers_nan_time(bad_ctx *c)
{
    try_playlist_markers(c, true, AMX_TYPE_STRING, AMX_WRAP_MODE_CLAMP, (double)NAN, 1.0);
}
static void pl_markers_float_track(bad_ctx *c)
{
    try_playlist_markers(c, true, AMX_TYPE_FLOAT, AMX_WRAP_MODE_CLAMP, 0.0, 1.0);
}
static void pl_markers_too_many_periods(bad_ctx *c)
{
    try_playlist_markers(c, true, AMX_TYPE_STRING, AMX_WRAP_MODE_REPEAT, 0.0, 1e7);
}

/* ---- the fast pose path (pose.h, pose_character.h) ---- */

static void try_pose(bad_ctx *c, uint32_t count, bool skeleton, bool null_out, bool half_allocator)
{
    amx_skeleton *s = NULL;
    if (skeleton)
        CHECK_RESULT(sd_skeleton(A(c), &s, NULL), AMX_OK);
    amx_allocator half = *A(c);
    half.free = NULL;
    amx_pose *out = (amx_pose *)SENTINEL;
    c->result = amx_pose_create(count, s, half_allocator ? &half : A(c), null_out ? NULL : &out);
    c->untouched = out == (amx_pose *)SENTINEL;
    if (c->result == AMX_OK && !null_out)
        amx_pose_free(out);
    amx_skeleton_free(s);
}

static void pose_zero_bones(bad_ctx *c) { try_pose(c, 0, false, false, false); }
static void pose_null_out(bad_ctx *c) { try_pose(c, 3, false, true, false); }
static void pose_other_count(bad_ctx *c) { try_pose(c, SD_BONES + 1, true, false, false); }
static void pose_half_allocator(bad_ctx *c) { try_pose(c, 3, false, false, true); }

/* amx_pose_clip_create_with_options of animation `anim` (freed) on the seed skeleton. */
static void try_clip(bad_ctx *c, amx_animation *anim, bool skeleton, const amx_pose_clip_options *o)
{
    amx_skeleton *s = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &s, NULL), AMX_OK);
    amx_pose_clip *out = (amx_pose_clip *)SENTINEL;
    c->takes_err = true;
    c->result = amx_pose_clip_create_with_options(skeleton ? s : NULL, anim, o, A(c), &out, &c->err);
    c->untouched = out == (amx_pose_clip *)SENTINEL;
    if (c->result == AMX_OK)
        amx_pose_clip_free(out);
    amx_animation_free(anim);
    amx_skeleton_free(s);
}

static void clip_null_skeleton(bad_ctx *c)
{
    try_clip(c, one_track_animation(c, "a", "hips.pos", AMX_TYPE_VEC3), false, NULL);
}
static void clip_null_animation(bad_ctx *c) { try_clip(c, NULL, true, NULL); }
static void clip_float_pos(bad_ctx *c) { try_clip(c, one_track_animation(c, "a", "hips.pos", AMX_TYPE_FLOAT), true, NULL); }
static void clip_vec3_rotquat(bad_ctx *c)
{
    try_clip(c, one_track_animation(c, "a", "head.rotquat", AMX_TYPE_VEC3), true, NULL);
}
static void clip_quat_scale(bad_ctx *c) { try_clip(c, one_track_animation(c, "a", "arm.scale", AMX_TYPE_QUAT), true, NULL); }
static void clip_long_prefix(bad_ctx *c)
{
    static char prefix[300];
    memset(prefix, 'p', sizeof prefix - 1);
    amx_pose_clip_options o = {prefix, 0, 0};
    try_clip(c, one_track_animation(c, "a", "hips.pos", AMX_TYPE_VEC3), true, &o);
}
static void clip_unknown_flag(bad_ctx *c)
{
    amx_pose_clip_options o = {NULL, 0x10u, 0};
    try_clip(c, one_track_animation(c, "a", "hips.pos", AMX_TYPE_VEC3), true, &o);
}

static void try_workspace(bad_ctx *c, uint32_t bones, bool null_out)
{
    amx_pose_workspace *out = (amx_pose_workspace *)SENTINEL;
    c->result = amx_pose_workspace_create(bones, A(c), null_out ? NULL : &out);
    c->untouched = out == (amx_pose_workspace *)SENTINEL;
    if (c->result == AMX_OK && !null_out)
        amx_pose_workspace_free(out);
}

static void workspace_zero_bones(bad_ctx *c) { try_workspace(c, 0, false); }
static void workspace_null_out(bad_ctx *c) { try_workspace(c, 8, true); }

/* A character of the seed skeleton with clips of a "hips.pos" LINEAR walk. */
typedef struct char_fixture {
    amx_skeleton *skeleton, *small;
    amx_animation *anim;
    amx_pose_clip *clip, *small_clip;
    const amx_pose_clip *clips[AMX_POSE_CHARACTER_MAX_LAYERS + 1];
    amx_pose_character_desc desc;
} char_fixture;

static void char_open(bad_ctx *c, char_fixture *f)
{
    amx_track_desc d;
    amx_track *t = NULL;
    const char *name = "hips.pos";
    memset(f, 0, sizeof *f);
    CHECK_RESULT(sd_skeleton(A(c), &f->skeleton, NULL), AMX_OK);
    amx_bone_desc one = {"hips", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f};
    CHECK_RESULT(amx_skeleton_create(&one, 1, A(c), &f->small, NULL), AMX_OK);
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3);
    CHECK_RESULT(amx_track_create(&d, A(c), &t, NULL), AMX_OK);
    amx_animation_desc ad = {"walk", &name, &t, 1, false, 0};
    CHECK_RESULT(amx_animation_create(&ad, A(c), &f->anim, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create(f->skeleton, f->anim, NULL, A(c), &f->clip, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create(f->small, f->anim, NULL, A(c), &f->small_clip, NULL), AMX_OK);
    for (uint32_t i = 0; i <= AMX_POSE_CHARACTER_MAX_LAYERS; i++)
        f->clips[i] = f->clip;
    f->desc.skeleton = f->skeleton;
    f->desc.layer_count = 2;
    f->desc.clips = f->clips;
}

static void char_close(char_fixture *f)
{
    amx_pose_clip_free(f->clip);
    amx_pose_clip_free(f->small_clip);
    amx_animation_free(f->anim);
    amx_skeleton_free(f->skeleton);
    amx_skeleton_free(f->small);
}

#define CHARACTER_CASE(fn, edit)                                                                    \
    static void fn(bad_ctx *c)                                                                      \
    {                                                                                               \
        char_fixture f;                                                                             \
        char_open(c, &f);                                                                           \
        const amx_pose_character_desc *d = &f.desc;                                                 \
        edit;                                                                                       \
        amx_pose_character *out = (amx_pose_character *)SENTINEL;                                   \
        c->result = amx_pose_character_create(d, A(c), &out);                                       \
        c->untouched = out == (amx_pose_character *)SENTINEL;                                       \
        if (c->result == AMX_OK)                                                                    \
            amx_pose_character_free(out);                                                           \
        char_close(&f);                                                                             \
    }

CHARACTER_CASE(character_null_desc, d = NULL)
CHARACTER_CASE(character_null_skeleton, f.desc.skeleton = NULL)
CHARACTER_CASE(character_no_layer, f.desc.layer_count = 0)
CHARACTER_CASE(character_too_many_layers, f.desc.layer_count = AMX_POSE_CHARACTER_MAX_LAYERS + 1u)
CHARACTER_CASE(character_null_clips, f.desc.clips = NULL)
CHARACTER_CASE(character_null_clip, f.clips[1] = NULL)
CHARACTER_CASE(character_clip_other_count, f.clips[1] = f.small_clip)

/* set_layer on a character whose layer 0 plays at 0.5 with weight 1: the
 * failing call must leave the layer (so the evaluated matrices) as they were. */
static void try_set_layer(bad_ctx *c, bool null_character, uint32_t layer, float time, float weight)
{
    char_fixture f;
    char_open(c, &f);
    amx_pose_character *ch = NULL, *ref = NULL;
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_character_create(&f.desc, A(c), &ch), AMX_OK);
    CHECK_RESULT(amx_pose_character_create(&f.desc, A(c), &ref), AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(SD_BONES, A(c), &w), AMX_OK);
    CHECK_RESULT(amx_pose_character_set_layer(ch, 0, 0.5f, 1.0f, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_character_set_layer(ref, 0, 0.5f, 1.0f, NULL), AMX_OK);
    c->result = amx_pose_character_set_layer(null_character ? NULL : ch, layer, time, weight, NULL);
    amx_pose_character_evaluate(ch, w);
    amx_pose_character_evaluate(ref, w);
    c->untouched = memcmp(amx_pose_character_model(ch), amx_pose_character_model(ref),
                          SD_BONES * sizeof(amx_mat34)) == 0;
    amx_pose_workspace_free(w);
    amx_pose_character_free(ch);
    amx_pose_character_free(ref);
    char_close(&f);
}

static void layer_null_character(bad_ctx *c) { try_set_layer(c, true, 0, 0.0f, 1.0f); }
static void layer_out_of_range(bad_ctx *c) { try_set_layer(c, false, 2, 0.0f, 1.0f); }
static void layer_nan_time(bad_ctx *c) { try_set_layer(c, false, 0, NAN, 1.0f); }
static void layer_inf_time(bad_ctx *c) { try_set_layer(c, false, 0, INFINITY, 1.0f); }
static void layer_nan_weight(bad_ctx *c) { try_set_layer(c, false, 0, 1.0f, NAN); }
static void layer_inf_weight(bad_ctx *c) { try_set_layer(c, false, 0, 1.0f, -INFINITY); }

/* ---- slot states (playlist.h) and characters driven by a play list ---- */

/* evaluate: the play list and the states must be as before the call. */
static void try_evaluate(bad_ctx *c, bool with_set, double time, size_t count)
{
    pl_fixture p;
    pl_open(c, &p);
    if (!with_set) {
        p.pl.set = NULL;
        p.before.set = NULL;
    }
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT], kept[AMX_PLAYLIST_SLOT_COUNT];
    memset(st, 0x5a, sizeof st);
    memcpy(kept, st, sizeof st);
    c->result = amx_playlist_evaluate(&p.pl, time, st, count);
    c->untouched = pl_unchanged(&p) && memcmp(st, kept, sizeof st) == 0;
    amx_animation_set_free(p.set);
}

static void evaluate_nan_time(bad_ctx *c) { try_evaluate(c, true, (double)NAN, AMX_PLAYLIST_SLOT_COUNT); }
static void evaluate_short_states(bad_ctx *c) { try_evaluate(c, true, 1.0, AMX_PLAYLIST_SLOT_COUNT - 1); }
static void evaluate_no_set(bad_ctx *c) { try_evaluate(c, false, 1.0, AMX_PLAYLIST_SLOT_COUNT); }

/* apply_to_mixer of the fixture's states at 0.5 with state `slot` edited: the mixer must keep its slots. */
static void try_apply_mixer(bad_ctx *c, uint32_t slot, amx_playlist_slot_state edit, size_t count)
{
    pl_fixture p;
    amx_mixer *mixer = NULL;
    pl_open(c, &p);
    amx_mixer_desc d = {p.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&d, A(c), &mixer), AMX_OK);
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT + 1];
    CHECK_RESULT(amx_playlist_evaluate(&p.pl, 0.5, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    st[AMX_PLAYLIST_SLOT_COUNT] = st[AMX_PLAYLIST_SLOT_COUNT - 1];
    st[slot] = edit;
    c->result = amx_playlist_apply_to_mixer(st, count, mixer);
    c->untouched = amx_mixer_slot_animation(mixer, 0) == -1 && amx_mixer_slot_time(mixer, 0) == 0.0f;
    amx_mixer_free(mixer);
    amx_animation_set_free(p.set);
}

static amx_playlist_slot_state playing_state(int32_t animation, float time, float weight, int32_t tpl)
{
    amx_playlist_slot_state st = {animation, time, weight, tpl, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING};
    return st;
}

static void apply_mixer_bad_animation(bad_ctx *c) { try_apply_mixer(c, 2, playing_state(3, 0.0f, 1.0f, -1), 8); }
static void apply_mixer_bad_template(bad_ctx *c) { try_apply_mixer(c, 2, playing_state(1, 0.0f, 1.0f, 1), 8); }
static void apply_mixer_nan_time(bad_ctx *c) { try_apply_mixer(c, 2, playing_state(1, NAN, 1.0f, -1), 8); }
static void apply_mixer_nine_states(bad_ctx *c) { try_apply_mixer(c, 2, playing_state(1, 0.0f, 1.0f, -1), 9); }

/* A play-list character of the seed skeleton and set (walk, run, idle: no
 * clip, NULL entries) with `edit` applied to its desc. */
static void try_playlist_character(bad_ctx *c, int edit)
{
    amx_skeleton *skeleton = NULL;
    amx_animation_set *set = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    CHECK_RESULT(sd_set(A(c), &set, NULL), AMX_OK);
    static char prefix[300];
    memset(prefix, 'p', sizeof prefix - 1);
    const amx_pose_clip *clips[3] = {NULL, NULL, NULL};
    amx_pose_character_playlist_desc d = {skeleton, set, clips, 3, NULL};
    if (edit == 0)
        d.clip_count = 2;
    else if (edit == 1)
        d.set = NULL;
    else
        d.template_prefix = prefix;
    amx_pose_character *out = (amx_pose_character *)SENTINEL;
    c->result = amx_pose_character_create_for_playlist(&d, A(c), &out);
    c->untouched = out == (amx_pose_character *)SENTINEL;
    if (c->result == AMX_OK)
        amx_pose_character_free(out);
    amx_animation_set_free(set);
    amx_skeleton_free(skeleton);
}

static void playlist_character_count(bad_ctx *c) { try_playlist_character(c, 0); }
static void playlist_character_no_set(bad_ctx *c) { try_playlist_character(c, 1); }
static void playlist_character_long_prefix(bad_ctx *c) { try_playlist_character(c, 2); }

/* apply_states with state 1 edited on a play-list character whose layer 0
 * plays "walk" (a NULL clip: the rest pose) at weight 1 (fixed: a fixed-layer
 * character): the failing call must leave the evaluated matrices as they were. */
static void try_apply_states(bad_ctx *c, amx_playlist_slot_state edit, bool fixed)
{
    char_fixture f;
    char_open(c, &f);
    amx_animation_set *set = NULL;
    CHECK_RESULT(sd_set(A(c), &set, NULL), AMX_OK);
    const amx_pose_clip *table[3] = {NULL, f.clip, NULL};
    amx_pose_character_playlist_desc d = {f.skeleton, set, table, 3, NULL};
    amx_pose_character *ch = NULL, *ref = NULL;
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(fixed ? amx_pose_character_create(&f.desc, A(c), &ch)
                       : amx_pose_character_create_for_playlist(&d, A(c), &ch),
                 AMX_OK);
    CHECK_RESULT(fixed ? amx_pose_character_create(&f.desc, A(c), &ref)
                       : amx_pose_character_create_for_playlist(&d, A(c), &ref),
                 AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(SD_BONES, A(c), &w), AMX_OK);
    amx_playlist_slot_state st[2] = {playing_state(0, 0.5f, 1.0f, -1), edit};
    if (!fixed) {
        CHECK_RESULT(amx_pose_character_apply_states(ch, st, 1), AMX_OK);
        CHECK_RESULT(amx_pose_character_apply_states(ref, st, 1), AMX_OK);
    }
    c->result = amx_pose_character_apply_states(ch, st, 2);
    amx_pose_character_evaluate(ch, w);
    amx_pose_character_evaluate(ref, w);
    c->untouched = memcmp(amx_pose_character_model(ch), amx_pose_character_model(ref),
                          SD_BONES * sizeof(amx_mat34)) == 0;
    amx_pose_workspace_free(w);
    amx_pose_character_free(ch);
    amx_pose_character_free(ref);
    amx_animation_set_free(set);
    char_close(&f);
}

static void apply_states_bad_animation(bad_ctx *c) { try_apply_states(c, playing_state(3, 0.0f, 1.0f, -1), false); }
static void apply_states_nan_weight(bad_ctx *c) { try_apply_states(c, playing_state(1, 0.0f, NAN, -1), false); }
static void apply_states_fixed_layers(bad_ctx *c) { try_apply_states(c, playing_state(1, 0.0f, 1.0f, -1), true); }
/* The seed's "upper" lists only rotations (head.rotquat 0.5): head's pos and scale stay 1. */
static void apply_states_unsupported_template(bad_ctx *c)
{
    try_apply_states(c, playing_state(1, 0.0f, 1.0f, 0), false);
}

/* amx_weight_template_bone_weights of the seed template on the seed skeleton. */
static void try_bone_weights(bad_ctx *c, uint32_t count, const char *prefix, bool listed_alike)
{
    amx_skeleton *skeleton = NULL;
    amx_weight_template *tpl = NULL;
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    static const char *const channels[3] = {"head.pos", "head.rotquat", "head.scale"};
    static const float weights[3] = {0.5f, 0.5f, 0.5f};
    amx_weight_template_desc td = {"head", channels, weights, 3};
    CHECK_RESULT(listed_alike ? amx_weight_template_create(&td, A(c), &tpl, NULL) : sd_template(A(c), &tpl, NULL),
                 AMX_OK);
    float out[SD_BONES + 1] = {7, 7, 7, 7, 7, 7};
    c->takes_err = true;
    c->result = amx_weight_template_bone_weights(tpl, false, skeleton, prefix, out, count, &c->err);
    c->untouched = true;
    for (int i = 0; i <= SD_BONES; i++)
        c->untouched = c->untouched && out[i] == 7.0f;
    amx_weight_template_free(tpl);
    amx_skeleton_free(skeleton);
}

static void bone_weights_count(bad_ctx *c) { try_bone_weights(c, SD_BONES + 1, NULL, true); }
static void bone_weights_unsupported(bad_ctx *c) { try_bone_weights(c, SD_BONES, NULL, false); }
static void bone_weights_long_name(bad_ctx *c)
{
    static char prefix[AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME];
    memset(prefix, 'p', sizeof prefix - 1); /* 254 bytes + "root.pos" */
    try_bone_weights(c, SD_BONES, prefix, true);
}

/* ---- other public entry points ---- */

static void track_half_allocator(bad_ctx *c)
{
    amx_track_desc d;
    amx_allocator half = *A(c);
    half.free = NULL;
    base_track(&d, AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT);
    amx_track *out = (amx_track *)SENTINEL;
    c->takes_err = true;
    c->result = amx_track_create(&d, &half, &out, &c->err);
    c->untouched = out == (amx_track *)SENTINEL;
}

static void template_no_name(bad_ctx *c)
{
    const float weights[2] = {0.5f, 1.0f};
    amx_weight_template_desc d = {NULL, two_channels, weights, 2};
    amx_weight_template *out = (amx_weight_template *)SENTINEL;
    c->takes_err = true;
    c->result = amx_weight_template_create(&d, A(c), &out, &c->err);
    c->untouched = out == (amx_weight_template *)SENTINEL;
}

static void instance_long_prefix(bad_ctx *c)
{
    static char prefix[AMX_SKELETON_MAX_PREFIX + 2];
    amx_skeleton *skeleton = NULL;
    amx_skeleton_instance *inst = NULL;
    mix_fixture m;
    mix_open(c, &m);
    memset(prefix, 'p', sizeof prefix - 1);
    CHECK_RESULT(sd_skeleton(A(c), &skeleton, NULL), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(skeleton, NULL, A(c), &inst), AMX_OK);
    c->result = amx_skeleton_instance_register(inst, m.mixer, prefix);
    c->untouched = mix_unchanged(&m) && amx_skeleton_instance_channel(inst, 1, AMX_TRANSFORM_POS) == -1;
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(skeleton);
    mix_close(&m);
}

static void transform_bad_mode(bad_ctx *c)
{
    amx_transform t;
    CHECK_RESULT(amx_transform_init(&t, NULL, NULL), AMX_OK);
    c->result = amx_transform_set_mode(&t, AMX_ROTATION_MODE_COUNT, AMX_EULER_ORDER_XYZ);
    c->untouched = t.mode == AMX_ROTATION_MODE_QUAT;
}

static void animatable_default_type_mismatch(bad_ctx *c)
{
    amx_animatable a;
    amx_value v[1] = {amx_value_int(5)};
    v[0].type = AMX_TYPE_VEC3;
    const char *const names[1] = {"pos"};
    const amx_track *const defaults[1] = {amx_track_default_zero_float()};
    uint32_t flags[1];
    amx_animatable_desc d = {v, names, defaults, 1, 0, flags, 1};
    memset(&a, 0x5A, sizeof a);
    amx_animatable before;
    memcpy(&before, &a, sizeof a);
    c->takes_err = true;
    c->result = amx_animatable_init(&a, &d, &c->err);
    c->untouched = memcmp(&a, &before, sizeof a) == 0 && v[0].type == AMX_TYPE_VEC3 && v[0].as.i == 5;
}

static void mixer_bad_delta_op(bad_ctx *c)
{
    mix_fixture m;
    mix_open(c, &m);
    amx_value v = amx_value_int(5);
    v.type = AMX_TYPE_FLOAT;
    uint32_t id = 12345;
    amx_channel_desc cd = {NULL, "fx.alpha", &v, amx_track_default_zero_float(), NULL, 0, false, AMX_DELTA_OP_COUNT};
    c->result = amx_mixer_add_channel(m.mixer, &cd, &id);
    c->untouched = mix_unchanged(&m) && id == 12345 && v.as.i == 5;
    mix_close(&m);
}

static void try_manager(bad_ctx *c, double time, uint32_t lists)
{
    pl_fixture p;
    amx_mixer *mixer = NULL;
    amx_playlist_manager *mgr = NULL;
    pl_open(c, &p);
    amx_mixer_desc d = {p.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    CHECK_RESULT(amx_mixer_create(&d, A(c), &mixer), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_create(A(c), &mgr), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p.pl, mixer), AMX_OK);
    c->result = amx_playlist_manager_animate(mgr, time, lists);
    c->untouched = pl_unchanged(&p) && amx_mixer_slot_animation(mixer, 0) == -1;
    amx_playlist_manager_free(mgr);
    amx_mixer_free(mixer);
    amx_animation_set_free(p.set);
}

static void manager_bad_lists(bad_ctx *c) { try_manager(c, 1.0, AMX_EVAL_ALL + 1u); }
static void manager_nan_time(bad_ctx *c) { try_manager(c, (double)NAN, AMX_EVAL_ALL); }

static void try_read_file(bad_ctx *c, const char *path, size_t max_size)
{
    amx_buffer b;
    memset(&b, 0xAB, sizeof b);
    amx_buffer fresh;
    memcpy(&fresh, &b, sizeof b);
    c->takes_err = true;
    c->result = amx_read_file(path, max_size, A(c), &b, &c->err);
    c->untouched = memcmp(&b, &fresh, sizeof b) == 0;
    if (c->result == AMX_OK)
        amx_buffer_free(&b);
}

static void read_file_missing(bad_ctx *c) { try_read_file(c, "/nonexistent/animix/badinput.amx", 0); }
static void read_file_device(bad_ctx *c) { try_read_file(c, "/dev/zero", 0); }
static void read_file_fifo(bad_ctx *c)
{
    char dir[] = "/tmp/amx_fifo_XXXXXX", path[64];
    if (!mkdtemp(dir)) {
        c->result = AMX_ERR_IO; /* no FIFO to try: the case still expects IO */
        return;
    }
    snprintf(path, sizeof path, "%s/fifo", dir);
    if (mkfifo(path, 0600) == 0)
        try_read_file(c, path, 0); /* opening it for reading would block: it must not */
    else
        c->result = AMX_ERR_IO;
    remove(path);
    remove(dir);
}
static void read_file_over_max(bad_ctx *c)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/docs/errors.md", AMX_SOURCE_DIR);
    try_read_file(c, path, 16);
}

/* ---- documents ---- */

typedef enum reader { READER_GLTF, READER_BVH, READER_BINARY, READER_JSON, READER_COUNT } reader;

static amx_result load_with(reader rd, const void *data, size_t size, const amx_allocator *a, amx_asset **out,
                            amx_error *err)
{
    switch (rd) {
    case READER_GLTF: return amx_gltf_load(data, size, NULL, a, out, err);
    case READER_BVH: return amx_bvh_load(data, size, "mocap", NULL, a, out, err);
    case READER_BINARY: return amx_asset_load_binary(data, size, a, out, err);
    case READER_JSON: return amx_asset_load_json((const char *)data, size, a, out, err);
    case READER_COUNT: break;
    }
    return AMX_ERR_INVALID_ARGUMENT;
}

static void try_load(bad_ctx *c, reader rd, const void *data, size_t size)
{
    amx_asset *out = (amx_asset *)SENTINEL;
    c->takes_err = true;
    c->result = load_with(rd, data, size, A(c), &out, &c->err);
    c->untouched = c->result == AMX_OK ? out != (amx_asset *)SENTINEL : out == (amx_asset *)SENTINEL;
    if (c->result == AMX_OK)
        amx_asset_free(out);
}

#define DOC_CASE(fn, rd, text) \
    static void fn(bad_ctx *c) { try_load(c, rd, text, strlen(text)); }

#define GLTF_HEAD "{\"asset\":{\"version\":\"2.0\"},"
#define ONE_SAMPLER                                                                                  \
    "\"buffers\":[{\"byteLength\":24,\"uri\":\"data:application/octet-stream;base64,"                  \
    "AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/\"}],"                                                           \
    "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":0,\"byteLength\":24}],"
/* Buffer bytes: floats 0, 1, 0, 0, 0, 1 - times (0, 1) and two vec3s. */
#define GLTF_ANIMATED(accessors, nodes, channel_node)                                                \
    GLTF_HEAD ONE_SAMPLER "\"accessors\":[" accessors "],\"nodes\":[" nodes "],"                      \
                          "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{" \
                          "\"sampler\":0,\"target\":{\"node\":" channel_node ",\"path\":\"translation\"}}]}]}"
#define TIMES_ACC "{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"
#define VEC3_ACC "{\"bufferView\":1,\"componentType\":5126,\"type\":\"VEC3\",\"count\":2}"

DOC_CASE(gltf_valid, READER_GLTF, GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{\"name\":\"n\"}", "0"))
DOC_CASE(gltf_node_cycle, READER_GLTF,
         GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{\"children\":[1]},{\"children\":[0]}", "0"))
DOC_CASE(gltf_node_own_child, READER_GLTF, GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{\"children\":[0]}", "0"))
DOC_CASE(gltf_two_parents, READER_GLTF,
         GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{\"children\":[2]},{\"children\":[2]},{}", "2"))
DOC_CASE(gltf_channel_node_out_of_range, READER_GLTF, GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{}", "5"))
DOC_CASE(gltf_child_out_of_range, READER_GLTF, GLTF_ANIMATED(TIMES_ACC "," VEC3_ACC, "{\"children\":[9]}", "0"))
DOC_CASE(gltf_accessor_out_of_range, READER_GLTF, GLTF_ANIMATED(TIMES_ACC, "{}", "0"))
DOC_CASE(gltf_times_type_mismatch, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":0,\"componentType\":5126,\"type\":\"VEC2\",\"count\":1}," VEC3_ACC, "{}",
                       "0"))
DOC_CASE(gltf_output_type_mismatch, READER_GLTF,
         GLTF_ANIMATED(TIMES_ACC ",{\"bufferView\":1,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}", "{}",
                       "0"))
DOC_CASE(gltf_unsorted_times, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":1,\"byteOffset\":4,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"
                       "," VEC3_ACC,
                       "{}", "0"))
DOC_CASE(gltf_duplicate_times, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":1,\"byteOffset\":8,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":2}"
                       "," VEC3_ACC,
                       "{}", "0"))
DOC_CASE(gltf_huge_count, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":4294967295}," VEC3_ACC,
                       "{}", "0"))
DOC_CASE(gltf_count_beyond_view, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":3}," VEC3_ACC, "{}",
                       "0"))
DOC_CASE(gltf_huge_offset, READER_GLTF,
         GLTF_ANIMATED("{\"bufferView\":0,\"byteOffset\":18446744073709551615,\"componentType\":5126,"
                       "\"type\":\"SCALAR\",\"count\":2}," VEC3_ACC,
                       "{}", "0"))
DOC_CASE(gltf_unknown_path, READER_GLTF,
         GLTF_HEAD ONE_SAMPLER "\"accessors\":[" TIMES_ACC "," VEC3_ACC "],\"nodes\":[{}],\"animations\":[{"
                               "\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{\"sampler\":0,"
                               "\"target\":{\"node\":0,\"path\":\"position\"}}]}]}")
DOC_CASE(gltf_unknown_interpolation, READER_GLTF,
         GLTF_HEAD ONE_SAMPLER "\"accessors\":[" TIMES_ACC "," VEC3_ACC "],\"nodes\":[{}],\"animations\":[{"
                               "\"samplers\":[{\"input\":0,\"output\":1,\"interpolation\":\"SMOOTH\"}],"
                               "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]}")
DOC_CASE(gltf_version_1, READER_GLTF, "{\"asset\":{\"version\":\"1.0\"}}")
DOC_CASE(gltf_syntax_error, READER_GLTF, "{\"asset\":{\"version\":\"2.0\"},}")
DOC_CASE(gltf_not_gltf, READER_GLTF, "solid cube")
DOC_CASE(gltf_no_asset, READER_GLTF, "{\"nodes\":[]}")
DOC_CASE(gltf_http_uri, READER_GLTF,
         GLTF_HEAD "\"buffers\":[{\"byteLength\":8,\"uri\":\"http://example.com/a.bin\"}],"
                   "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}],\"accessors\":[" TIMES_ACC "," TIMES_ACC "],"
                   "\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{"
                   "\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}")
DOC_CASE(gltf_external_without_reader, READER_GLTF,
         GLTF_HEAD "\"buffers\":[{\"byteLength\":8,\"uri\":\"a.bin\"}],"
                   "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}],\"accessors\":[" TIMES_ACC "," TIMES_ACC "],"
                   "\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{"
                   "\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}")
DOC_CASE(gltf_skin_joint_out_of_range, READER_GLTF, GLTF_HEAD "\"nodes\":[{}],\"skins\":[{\"joints\":[0,3]}]}")
DOC_CASE(gltf_skin_duplicate_joint, READER_GLTF, GLTF_HEAD "\"nodes\":[{}],\"skins\":[{\"joints\":[0,0]}]}")
DOC_CASE(gltf_skin_no_common_root, READER_GLTF, GLTF_HEAD "\"nodes\":[{},{}],\"skins\":[{\"joints\":[0,1]}]}")
DOC_CASE(gltf_skin_skeleton_not_ancestor, READER_GLTF,
         GLTF_HEAD "\"nodes\":[{\"children\":[1]},{},{}],\"skins\":[{\"joints\":[0,1],\"skeleton\":2}]}")

/* ---- hostile documents: traversal, blow-ups from tiny files, limits ---- */

#define WEIGHTS_DOC(meshes, node)                                                                      \
    GLTF_HEAD ONE_SAMPLER "\"accessors\":[" TIMES_ACC "," TIMES_ACC "]," meshes "\"nodes\":[" node "]," \
                          "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{"    \
                          "\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}"
DOC_CASE(gltf_weights_without_mesh, READER_GLTF, WEIGHTS_DOC("", "{}"))
DOC_CASE(gltf_weights_mesh_without_targets, READER_GLTF,
         WEIGHTS_DOC("\"meshes\":[{\"primitives\":[{\"attributes\":{}}]}],", "{\"mesh\":0}"))
/* Buffer bytes: floats -0.5, 1, 0, 0, 0, 1 - times (-0.5, 1). */
DOC_CASE(gltf_negative_time, READER_GLTF,
         GLTF_HEAD "\"buffers\":[{\"byteLength\":24,\"uri\":\"data:application/octet-stream;base64,"
                   "AAAAvwAAgD8AAAAAAAAAAAAAAAAAAIA/\"}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},"
                   "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":24}],\"accessors\":[" TIMES_ACC "," VEC3_ACC "],"
                   "\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],\"channels\":[{"
                   "\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]}")
DOC_CASE(gltf_dataless_times, READER_GLTF,
         GLTF_ANIMATED("{\"componentType\":5126,\"type\":\"SCALAR\",\"count\":16000000},"
                       "{\"componentType\":5126,\"type\":\"VEC3\",\"count\":16000000}",
                       "{}", "0"))

/* A document of `head`, `depth` nested arrays (or `numbers` zeros in one
 * array) and `tail`, built for the call. */
static void try_nested(bad_ctx *c, reader rd, const char *head, size_t depth, size_t numbers, const char *tail)
{
    size_t h = strlen(head), t = strlen(tail), n = h + 2 * depth + 2 * numbers + 2 + t;
    char *text = (char *)malloc(n + 1);
    if (!text) {
        c->result = AMX_ERR_OUT_OF_MEMORY;
        return;
    }
    char *p = text;
    memcpy(p, head, h), p += h;
    memset(p, '[', depth + 1), p += depth + 1;
    for (size_t i = 0; i < numbers; i++)
        *p++ = '0', *p++ = i + 1 < numbers ? ',' : ' ';
    memset(p, ']', depth + 1), p += depth + 1;
    memcpy(p, tail, t + 1);
    try_load(c, rd, text, strlen(text));
    free(text);
}

static void gltf_deep_json(bad_ctx *c) { try_nested(c, READER_GLTF, GLTF_HEAD "\"extras\":", 200, 0, "}"); }
static void gltf_json_tree_budget(bad_ctx *c)
{
    try_nested(c, READER_GLTF, GLTF_HEAD "\"numbers\":", 0, 2000000, "}");
}
static void json_deep(bad_ctx *c)
{
    try_nested(c, READER_JSON, "{\"format\": \"animix\", \"version\": 1, \"x\": ", 200, 0, "}");
}

/* A document whose buffer `uri` is resolved against base_dir "/tmp". */
static void try_uri(bad_ctx *c, const char *uri)
{
    char text[1024];
    snprintf(text, sizeof text,
             GLTF_HEAD "\"buffers\":[{\"byteLength\":8,\"uri\":\"%s\"}],\"bufferViews\":[{\"buffer\":0,"
                       "\"byteLength\":8}],\"accessors\":[" TIMES_ACC "],\"nodes\":[{}],\"animations\":[{"
                       "\"samplers\":[{\"input\":0,\"output\":0}],\"channels\":[{\"sampler\":0,\"target\":{"
                       "\"node\":0,\"path\":\"translation\"}}]}]}",
             uri);
    amx_gltf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.base_dir = "/tmp";
    amx_asset *out = (amx_asset *)SENTINEL;
    c->takes_err = true;
    c->result = amx_gltf_load(text, strlen(text), &opt, A(c), &out, &c->err);
    c->untouched = c->result == AMX_OK ? out != (amx_asset *)SENTINEL : out == (amx_asset *)SENTINEL;
    if (c->result == AMX_OK)
        amx_asset_free(out);
}

static void gltf_uri_dotdot(bad_ctx *c) { try_uri(c, "../etc/passwd"); }
static void gltf_uri_encoded_dotdot(bad_ctx *c) { try_uri(c, "..%2F..%2Fetc%2Fpasswd"); }
static void gltf_uri_absolute(bad_ctx *c) { try_uri(c, "/etc/passwd"); }
static void gltf_uri_encoded_absolute(bad_ctx *c) { try_uri(c, "%2Fetc%2Fpasswd"); }

static void glb_case(bad_ctx *c, size_t offset, uint32_t value, size_t cut)
{
    size_t size;
    unsigned char *glb = sd_gltf_minimal(SD_GLB, &size);
    if (offset + 4 <= size)
        sd_put_u32(glb + offset, value);
    try_load(c, READER_GLTF, glb, cut ? cut : size);
    free(glb);
}

static void glb_bad_magic(bad_ctx *c) { glb_case(c, 0, 0x46546C68u, 0); }   /* "hlTF" */
static void glb_version_1(bad_ctx *c) { glb_case(c, 4, 1, 0); }
static void glb_length_beyond_file(bad_ctx *c) { glb_case(c, 8, 1u << 20, 0); }
static void glb_chunk_beyond_file(bad_ctx *c) { glb_case(c, 12, 0xFFFFFFF0u, 0); }
static void glb_first_chunk_not_json(bad_ctx *c) { glb_case(c, 16, 0x004E4942u, 0); } /* "BIN\0" */
static void glb_cut_header(bad_ctx *c) { glb_case(c, 100000, 0, 10); }

/* BVH */
#define BVH_ONE_JOINT(channels, motion) \
    "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS " channels "\n}\nMOTION\n" motion
DOC_CASE(bvh_valid, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: 0.5\n0\n1\n"))
DOC_CASE(bvh_nan_value, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: 0.5\n0\nnan\n"))
DOC_CASE(bvh_inf_value, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: 0.5\n0\n-inf\n"))
DOC_CASE(bvh_overflowing_value, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: 0.5\n0\n1e39\n"))
DOC_CASE(bvh_nan_offset, READER_BVH,
         "HIERARCHY\nROOT r\n{\nOFFSET 0 nan 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n")
DOC_CASE(bvh_nan_frame_time, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: nan\n0\n1\n"))
DOC_CASE(bvh_zero_frame_time, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 2\nFrame Time: 0\n0\n1\n"))
DOC_CASE(bvh_tiny_frame_time, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 3\nFrame Time: 1e-45\n0\n1\n2\n"))
DOC_CASE(bvh_huge_times, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 3\nFrame Time: 3e38\n0\n1\n2\n"))
DOC_CASE(bvh_zero_frames, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 0\nFrame Time: 0.5\n"))
DOC_CASE(bvh_huge_frame_count, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 4294967295\nFrame Time: 0.5\n0\n"))
DOC_CASE(bvh_frames_beyond_data, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 4194304\nFrame Time: 0.5\n0\n"))
DOC_CASE(bvh_frames_over_limit, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 4194305\nFrame Time: 0.5\n0\n"))
DOC_CASE(bvh_missing_frame, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 3\nFrame Time: 0.5\n0\n1\n"))
DOC_CASE(bvh_too_many_values, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 1\nFrame Time: 0.5\n0 1\n"))
DOC_CASE(bvh_unknown_channel, READER_BVH, BVH_ONE_JOINT("1 Wrotation", "Frames: 1\nFrame Time: 0.5\n0\n"))
DOC_CASE(bvh_seven_channels, READER_BVH,
         BVH_ONE_JOINT("7 Xrotation Yrotation Zrotation Xposition Yposition Zposition Xrotation",
                       "Frames: 1\nFrame Time: 0.5\n0 0 0 0 0 0 0\n"))
DOC_CASE(bvh_repeated_channel, READER_BVH, BVH_ONE_JOINT("2 Xrotation Xrotation", "Frames: 1\nFrame Time: 0.5\n0 0\n"))
DOC_CASE(bvh_no_channel, READER_BVH, BVH_ONE_JOINT("0", "Frames: 1\nFrame Time: 0.5\n\n"))
DOC_CASE(bvh_not_a_number, READER_BVH, BVH_ONE_JOINT("1 Xrotation", "Frames: 1\nFrame Time: 0.5\nzero\n"))
DOC_CASE(bvh_duplicate_joint, READER_BVH,
         "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT r\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n"
         "}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0\n")
DOC_CASE(bvh_unbalanced_brace, READER_BVH,
         "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n")
DOC_CASE(bvh_no_hierarchy, READER_BVH, "MOTION\nFrames: 1\nFrame Time: 1\n0\n")
DOC_CASE(bvh_cut_in_hierarchy, READER_BVH, "HIERARCHY\nROOT r\n{\nOFFSET 0 0")

static void bvh_too_many_joints(bad_ctx *c)
{
    sd_buf doc = {0};
    sd_printf(&doc, "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n");
    for (int i = 1; i < 1100; i++)
        sd_printf(&doc, "JOINT j%d\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n", i);
    for (int i = 0; i < 1100; i++)
        sd_printf(&doc, "}\n");
    sd_printf(&doc, "MOTION\nFrames: 1\nFrame Time: 1\n");
    try_load(c, READER_BVH, doc.data, doc.size);
    free(doc.data);
}

/* JSON */
#define JSON_HEAD "{\"format\": \"animix\", \"version\": 1, "
#define JSON_TRACK(track) JSON_HEAD "\"animations\": [{\"name\": \"a\", \"tracks\": {\"x\": " track "}}]}"
#define JSON_KEYS(keys) JSON_TRACK("{\"kind\": \"linear\", \"type\": \"float\", \"keys\": [" keys "]}")
DOC_CASE(json_valid, READER_JSON, JSON_KEYS("{\"t\": 0, \"v\": 1}, {\"t\": 1, \"v\": 2}"))
DOC_CASE(json_unsorted_keys, READER_JSON, JSON_KEYS("{\"t\": 1, \"v\": 1}, {\"t\": 0, \"v\": 2}"))
DOC_CASE(json_duplicate_keys, READER_JSON, JSON_KEYS("{\"t\": 1, \"v\": 1}, {\"t\": 1, \"v\": 2}"))
DOC_CASE(json_empty_track, READER_JSON, JSON_KEYS(""))
DOC_CASE(json_time_overflows_float, READER_JSON, JSON_KEYS("{\"t\": 0, \"v\": 1}, {\"t\": 1e39, \"v\": 2}"))
DOC_CASE(json_value_overflows_float, READER_JSON, JSON_KEYS("{\"t\": 0, \"v\": 1}, {\"t\": 1, \"v\": -1e39}"))
DOC_CASE(json_time_is_string, READER_JSON, JSON_KEYS("{\"t\": \"0\", \"v\": 1}"))
DOC_CASE(json_value_type_mismatch, READER_JSON, JSON_KEYS("{\"t\": 0, \"v\": [1, 2, 3]}"))
DOC_CASE(json_unknown_kind, READER_JSON, JSON_TRACK("{\"kind\": \"hermite\", \"type\": \"float\", \"keys\": []}"))
DOC_CASE(json_unknown_type, READER_JSON, JSON_TRACK("{\"kind\": \"linear\", \"type\": \"double\", \"keys\": []}"))
DOC_CASE(json_unknown_field, READER_JSON,
         JSON_TRACK("{\"kind\": \"linear\", \"type\": \"float\", \"speed\": 2, \"keys\": [{\"t\": 0, \"v\": 1}]}"))
DOC_CASE(json_linear_bool, READER_JSON,
         JSON_TRACK("{\"kind\": \"linear\", \"type\": \"bool\", \"keys\": [{\"t\": 0, \"v\": true}]}"))
DOC_CASE(json_int_out_of_range, READER_JSON,
         JSON_TRACK("{\"kind\": \"constant\", \"type\": \"int\", \"keys\": [{\"t\": 0, \"v\": 4294967296}]}"))
DOC_CASE(json_zero_quat, READER_JSON,
         JSON_TRACK("{\"kind\": \"linear\", \"type\": \"quat\", \"keys\": [{\"t\": 0, \"v\": [0, 0, 0, 0]}]}"))
DOC_CASE(json_channel_type_mismatch, READER_JSON,
         JSON_HEAD "\"animations\": [{\"name\": \"a\", \"tracks\": {\"x\": {\"kind\": \"default\", \"type\": "
                   "\"float\", \"value\": 1}}}, {\"name\": \"b\", \"tracks\": {\"x\": {\"kind\": \"default\", "
                   "\"type\": \"int\", \"value\": 1}}}]}")
DOC_CASE(json_duplicate_animation, READER_JSON,
         JSON_HEAD "\"animations\": [{\"name\": \"a\", \"tracks\": {}}, {\"name\": \"a\", \"tracks\": {}}]}")
DOC_CASE(json_wrong_format, READER_JSON, "{\"format\": \"gltf\", \"version\": 1}")
DOC_CASE(json_version_2, READER_JSON, "{\"format\": \"animix\", \"version\": 2}")
DOC_CASE(json_syntax_error, READER_JSON, "{\"format\": \"animix\", \"version\": 1,,}")
DOC_CASE(json_not_an_object, READER_JSON, "[1, 2]")
#define JSON_BONES(bones) JSON_HEAD "\"skeletons\": [{\"name\": \"s\", \"bones\": [" bones "]}]}"
DOC_CASE(json_bone_own_parent, READER_JSON, JSON_BONES("{\"name\": \"a\", \"parent\": \"a\"}"))
DOC_CASE(json_bone_parent_after, READER_JSON,
         JSON_BONES("{\"name\": \"a\", \"parent\": \"b\"}, {\"name\": \"b\"}"))
DOC_CASE(json_bone_duplicate_name, READER_JSON,
         JSON_BONES("{\"name\": \"a\"}, {\"name\": \"a\"}"))
DOC_CASE(json_bone_unknown_parent, READER_JSON, JSON_BONES("{\"name\": \"a\", \"parent\": \"root\"}"))
DOC_CASE(json_template_weight_range, READER_JSON,
         JSON_HEAD "\"templates\": [{\"name\": \"t\", \"weights\": {\"x\": 2}}]}")

/* Binary: the hand-built asset's file with one field changed (size and CRC
 * then fixed so that the change itself is what the reader sees). */
static void binary_case(bad_ctx *c, size_t offset, uint32_t value, size_t extra_bytes, bool fix)
{
    amx_asset *asset = NULL;
    amx_buffer file;
    CHECK_RESULT(sd_asset(NULL, &asset, NULL), AMX_OK);
    CHECK_RESULT(amx_asset_save_binary(asset, NULL, &file, NULL), AMX_OK);
    amx_asset_free(asset);
    size_t size = file.size + extra_bytes;
    unsigned char *p = (unsigned char *)calloc(1, size);
    memcpy(p, file.data, file.size);
    amx_buffer_free(&file);
    if (offset + 4 <= size)
        sd_put_u32(p + offset, value);
    if (fix) {
        sd_put_u32(p + AMX__BIN_OFFSET_SIZE, (uint32_t)size);
        sd_put_u32(p + AMX__BIN_OFFSET_SIZE + 4, 0);
        sd_put_u32(p + AMX__BIN_OFFSET_CRC, amx__crc32(0, p + AMX__BIN_CRC_FROM, size - AMX__BIN_CRC_FROM));
    }
    try_load(c, READER_BINARY, p, size);
    free(p);
}

static void binary_bad_magic(bad_ctx *c) { binary_case(c, 0, 0x00584D42u, 0, false); }
static void binary_version_2(bad_ctx *c) { binary_case(c, 4, 2, 0, false); }
static void binary_size_beyond_file(bad_ctx *c) { binary_case(c, 8, 1u << 30, 0, false); }
static void binary_crc_mismatch(bad_ctx *c) { binary_case(c, 40, 0x12345678u, 0, false); }
static void binary_unknown_flags(bad_ctx *c) { binary_case(c, 20, 1, 0, true); }
static void binary_trailing_bytes(bad_ctx *c) { binary_case(c, SIZE_MAX - 8, 0, 16, true); }
static void binary_huge_animation_count(bad_ctx *c) { binary_case(c, 24, UINT32_MAX, 0, true); }
static void binary_huge_template_count(bad_ctx *c) { binary_case(c, 28, UINT32_MAX, 0, true); }
static void binary_huge_skeleton_count(bad_ctx *c) { binary_case(c, 32, 0x40000000u, 0, true); }
static void binary_channels_over_limit(bad_ctx *c) { binary_case(c, 36, UINT32_MAX, 0, true); }
static void binary_wrong_channel_count(bad_ctx *c) { binary_case(c, 36, 3, 0, true); }
static void binary_empty(bad_ctx *c) { try_load(c, READER_BINARY, "", 0); }

/* ---- the catalogue ---- */

#define E(area, what, code, fn) {area, what, AMX_ERR_##code, fn}
static const bad_case catalogue[] = {
    E("track", "NaN key time", NON_FINITE, track_nan_time),
    E("track", "+inf key time", NON_FINITE, track_inf_time),
    E("track", "-inf key time", NON_FINITE, track_neg_inf_time),
    E("track", "NaN float key value", NON_FINITE, track_nan_value),
    E("track", "infinite float key value", NON_FINITE, track_inf_value),
    E("track", "NaN vec3 key component", NON_FINITE, track_nan_vec3),
    E("track", "infinite quaternion key component", NON_FINITE, track_inf_quat),
    E("track", "NaN Bezier tangent", NON_FINITE, track_tangent_nan),
    E("track", "NaN TCB continuity", NON_FINITE, track_tcb_nan),
    E("track", "NaN explicit range begin", NON_FINITE, track_range_nan),
    E("track", "unsorted key times", KEYS_NOT_INCREASING, track_unsorted),
    E("track", "duplicate key times", KEYS_NOT_INCREASING, track_duplicate_time),
    E("track", "empty track (0 keys)", NO_KEYS, track_no_keys),
    E("track", "key count AMX_TRACK_MAX_KEYS + 1", LIMIT, track_keys_over_limit),
    E("track", "key count 2^32 - 1 (size overflow)", LIMIT, track_keys_uint32_max),
    E("track", "NULL times array", INVALID_ARGUMENT, track_null_times),
    E("track", "NULL values array", INVALID_ARGUMENT, track_null_values),
    E("track", "NULL string key", INVALID_ARGUMENT, track_null_string_key),
    E("track", "Bezier with only in-tangents", INVALID_ARGUMENT, track_bezier_one_tangent_array),
    E("track", "unknown kind", INVALID_ARGUMENT, track_bad_kind),
    E("track", "unknown type", INVALID_ARGUMENT, track_bad_type),
    E("track", "LINEAR bool track", UNSUPPORTED, track_linear_bool),
    E("track", "TCB string track", UNSUPPORTED, track_tcb_string),
    E("track", "explicit range end before begin", INVALID_RANGE, track_range_reversed),
    E("track", "explicit range not containing the keys", INVALID_RANGE, track_range_excludes_keys),
    E("track", "key span overflows a float (-3e38 .. 3e38)", INVALID_RANGE, track_span_overflow),
    E("track", "zero quaternion key", VALUE_RANGE, track_zero_quat),
    E("track", "int key beyond 2^24 on a LINEAR track", VALUE_RANGE, track_int_beyond_float),
    E("track", "TCB ease_to outside [0, 1]", VALUE_RANGE, track_tcb_ease_range),
    E("track", "Bezier handle overflows a float", VALUE_RANGE, track_tangent_overflow),
    E("track", "DEFAULT track with keys", INVALID_ARGUMENT, track_default_with_keys),
    E("track", "DEFAULT value of another type", TYPE_MISMATCH, track_default_type_mismatch),
    E("track", "eval at NaN time", NON_FINITE, eval_nan_time),
    E("track", "eval at infinite time", NON_FINITE, eval_inf_time),
    E("animation", "two tracks of one name", DUPLICATE_NAME, anim_duplicate_track_names),
    E("animation", "one track given twice", INVALID_ARGUMENT, anim_same_track_twice),
    E("animation", "empty track name", INVALID_ARGUMENT, anim_empty_track_name),
    E("animation", "no animation name", INVALID_ARGUMENT, anim_no_name),
    E("animation", "NaN minimum end time", NON_FINITE, anim_nan_min_end),
    E("animation", "track count AMX_ANIMATION_MAX_TRACKS + 1", LIMIT, anim_tracks_over_limit),
    {"animation", "zero-length animation (valid: begin = end, REPEAT plays its begin)", AMX_OK, anim_zero_length},
    E("template", "NaN weight", INVALID_WEIGHT, template_nan_weight),
    E("template", "infinite weight", INVALID_WEIGHT, template_inf_weight),
    E("template", "negative weight", INVALID_WEIGHT, template_negative_weight),
    E("template", "weight above 1", INVALID_WEIGHT, template_weight_above_one),
    E("template", "two entries of one channel", DUPLICATE_NAME, template_duplicate_channel),
    E("template", "subtree of an unknown bone", NOT_FOUND, subtree_unknown_bone),
    E("template", "subtree with a NaN weight", INVALID_WEIGHT, subtree_nan_weight),
    E("set", "one channel with two types", TYPE_MISMATCH, set_channel_type_mismatch),
    E("set", "two animations of one name", DUPLICATE_NAME, set_duplicate_animation_names),
    E("set", "one animation given twice", DUPLICATE_NAME, set_same_animation_twice),
    E("set", "NULL animation entry", INVALID_ARGUMENT, set_null_animation),
    E("skeleton", "bone its own parent", CYCLE, bone_own_parent),
    E("skeleton", "parent after its child", PARENT_ORDER, bone_parent_after),
    E("skeleton", "parent index below -1", PARENT_ORDER, bone_parent_below_minus_one),
    E("skeleton", "two bones of one name", DUPLICATE_NAME, bone_duplicate_name),
    E("skeleton", "empty bone name", INVALID_ARGUMENT, bone_empty_name),
    E("skeleton", "NaN rest position", NON_FINITE, bone_nan_pos),
    E("skeleton", "infinite rest rotation", NON_FINITE, bone_inf_rot),
    E("skeleton", "NaN LOD distance", NON_FINITE, bone_nan_lod),
    E("skeleton", "negative LOD distance", VALUE_RANGE, bone_negative_lod),
    E("skeleton", "singular rest matrix (scale 0) without inverse bind", VALUE_RANGE, bone_singular_rest),
    E("skeleton", "no bone", INVALID_ARGUMENT, bone_count_zero),
    E("skeleton", "bone count AMX_SKELETON_MAX_BONES + 1", LIMIT, bone_count_over_limit),
    E("skeleton", "instance with a NaN LOD blend distance", NON_FINITE, instance_nan_blend),
    E("skeleton", "instance at a NaN distance", NON_FINITE, instance_nan_distance),
    E("mixer", "slot index 8", INDEX_RANGE, mixer_slot_out_of_range),
    E("mixer", "slot index 99 (time)", INDEX_RANGE, mixer_slot_time_out_of_range),
    E("mixer", "animation index beyond the set", INDEX_RANGE, mixer_animation_out_of_range),
    E("mixer", "NaN slot time", NON_FINITE, mixer_nan_slot_time),
    E("mixer", "-inf slot time", NON_FINITE, mixer_inf_slot_time),
    E("mixer", "NaN slot weight", NON_FINITE, mixer_nan_slot_weight),
    E("mixer", "infinite slot weight", NON_FINITE, mixer_inf_slot_weight),
    E("mixer", "NaN channel weight", INVALID_WEIGHT, mixer_nan_channel_weight),
    E("mixer", "negative channel weight", INVALID_WEIGHT, mixer_negative_channel_weight),
    E("mixer", "infinite channel weight", INVALID_WEIGHT, mixer_inf_channel_weight),
    E("mixer", "channel weight of an absent channel", NOT_FOUND, mixer_channel_weight_absent_channel),
    E("mixer", "channel weight of slot 8", INDEX_RANGE, mixer_channel_weight_bad_slot),
    E("mixer", "template index beyond the set", INDEX_RANGE, mixer_template_out_of_range),
    E("mixer", "remove an absent channel", NOT_FOUND, mixer_remove_absent_channel),
    E("mixer", "channel id 2^30", NOT_FOUND, mixer_channel_id_out_of_range),
    E("mixer", "eval_channels with an absent id", NOT_FOUND, mixer_eval_absent_channel),
    E("mixer", "add a channel no animation animates (unknown name)", NOT_FOUND, mixer_unknown_channel),
    E("mixer", "add a channel with a value of another type", TYPE_MISMATCH, mixer_value_type_mismatch),
    E("mixer", "add a channel with a default track of another type", TYPE_MISMATCH, mixer_default_type_mismatch),
    E("mixer", "slot animation without a set", NO_ANIMATION_SET, mixer_no_set),
    E("mixer", "unknown quaternion blend mode", INVALID_ARGUMENT, mixer_bad_quat_blend),
    E("mixer", "unknown flag", INVALID_ARGUMENT, mixer_unknown_flag),
    E("playlist", "slot index 8", INDEX_RANGE, playlist_slot_out_of_range),
    E("playlist", "animation index beyond the set", INDEX_RANGE, playlist_animation_out_of_range),
    E("playlist", "template index beyond the set", INDEX_RANGE, playlist_template_out_of_range),
    E("playlist", "NaN time origin", NON_FINITE, playlist_nan_origin),
    E("playlist", "infinite speed", NON_FINITE, playlist_inf_speed),
    E("playlist", "NaN start weight", NON_FINITE, playlist_nan_weight),
    E("playlist", "NaN end weight time", NON_FINITE, playlist_nan_weight_time),
    E("playlist", "smoothness 1.5", VALUE_RANGE, playlist_smoothness_range),
    E("playlist", "unknown wrap mode", INVALID_ARGUMENT, playlist_bad_wrap_mode),
    E("playlist", "sync group 8", INVALID_ARGUMENT, playlist_bad_sync_group),
    E("playlist", "transition of negative duration", VALUE_RANGE, playlist_transition_negative),
    E("playlist", "transition at a NaN time", NON_FINITE, playlist_transition_nan_time),
    E("playlist", "transition to an unknown animation", INDEX_RANGE, playlist_transition_unknown_animation),
    E("playlist", "setup_mixer at a NaN time", NON_FINITE, playlist_setup_nan_time),
    E("playlist", "setup_mixer of a mixer using another set", INVALID_ARGUMENT, playlist_setup_other_set),
    E("value", "blend with a NaN factor", NON_FINITE, value_blend_nan),
    E("value", "blend of two types", TYPE_MISMATCH, value_blend_type_mismatch),
    E("value", "affect of two types", TYPE_MISMATCH, value_affect_type_mismatch),
    E("transform", "NaN position", NON_FINITE, transform_nan_pos),
    E("transform", "infinite rotation", NON_FINITE, transform_inf_rot),
    E("transform", "parent cycle of three", CYCLE, transform_parent_cycle),
    E("transform", "its own parent", CYCLE, transform_own_parent),
    E("animatable", "parent cycle", CYCLE, animatable_cycle),
    E("animatable", "child bit out of range", INDEX_RANGE, animatable_child_bit_range),
    E("asset", "two skeletons of one name", DUPLICATE_NAME, asset_duplicate_skeleton_names),
    E("asset", "unknown skeleton, animation, template, channel, track, bone names", NOT_FOUND,
      lookup_unknown_names),
    {"gltf", "baseline document of the cases below (valid)", AMX_OK, gltf_valid},
    E("gltf", "node cycle (0 -> 1 -> 0)", CYCLE, gltf_node_cycle),
    E("gltf", "node its own child", CYCLE, gltf_node_own_child),
    E("gltf", "node with two parents", INVALID_DATA, gltf_two_parents),
    E("gltf", "channel node index out of range", INDEX_RANGE, gltf_channel_node_out_of_range),
    E("gltf", "child index out of range", INDEX_RANGE, gltf_child_out_of_range),
    E("gltf", "sampler accessor index out of range", INDEX_RANGE, gltf_accessor_out_of_range),
    E("gltf", "key times accessor of type VEC2", INVALID_DATA, gltf_times_type_mismatch),
    E("gltf", "translation output of type SCALAR", INVALID_DATA, gltf_output_type_mismatch),
    E("gltf", "unsorted key times", KEYS_NOT_INCREASING, gltf_unsorted_times),
    E("gltf", "duplicate key times", KEYS_NOT_INCREASING, gltf_duplicate_times),
    E("gltf", "accessor count 2^32 - 1 (above max_keys)", LIMIT, gltf_huge_count),
    E("gltf", "accessor count beyond its buffer view", INVALID_DATA, gltf_count_beyond_view),
    E("gltf", "accessor byteOffset 2^64 - 1", INVALID_DATA, gltf_huge_offset),
    E("gltf", "unknown channel path", INVALID_DATA, gltf_unknown_path),
    E("gltf", "unknown interpolation", INVALID_DATA, gltf_unknown_interpolation),
    E("gltf", "asset version 1.0", BAD_VERSION, gltf_version_1),
    E("gltf", "JSON syntax error", PARSE, gltf_syntax_error),
    E("gltf", "neither JSON nor GLB", BAD_MAGIC, gltf_not_gltf),
    E("gltf", "no asset object", INVALID_DATA, gltf_no_asset),
    E("gltf", "http:// buffer URI", INVALID_DATA, gltf_http_uri),
    E("gltf", "external buffer without base_dir or reader", IO, gltf_external_without_reader),
    E("gltf", "skin joint index out of range", INDEX_RANGE, gltf_skin_joint_out_of_range),
    E("gltf", "skin listing one joint twice", INVALID_DATA, gltf_skin_duplicate_joint),
    E("glb", "bad magic", BAD_MAGIC, glb_bad_magic),
    E("glb", "container version 1", BAD_VERSION, glb_version_1),
    E("glb", "length field beyond the file", TRUNCATED, glb_length_beyond_file),
    E("glb", "chunk longer than the file", TRUNCATED, glb_chunk_beyond_file),
    E("glb", "first chunk not JSON", INVALID_DATA, glb_first_chunk_not_json),
    E("glb", "header cut at 10 bytes", TRUNCATED, glb_cut_header),
    {"bvh", "baseline document of the cases below (valid)", AMX_OK, bvh_valid},
    E("bvh", "nan channel value", NON_FINITE, bvh_nan_value),
    E("bvh", "-inf channel value", NON_FINITE, bvh_inf_value),
    E("bvh", "value overflowing a float (1e39)", NON_FINITE, bvh_overflowing_value),
    E("bvh", "nan offset", NON_FINITE, bvh_nan_offset),
    E("bvh", "nan frame time", NON_FINITE, bvh_nan_frame_time),
    E("bvh", "frame time 0", VALUE_RANGE, bvh_zero_frame_time),
    E("bvh", "frame time so small that key times collide", VALUE_RANGE, bvh_tiny_frame_time),
    E("bvh", "key times beyond float range (frame time 3e38)", NON_FINITE, bvh_huge_times),
    E("bvh", "Frames: 0", NO_KEYS, bvh_zero_frames),
    E("bvh", "Frames: 2^32 - 1", LIMIT, bvh_huge_frame_count),
    E("bvh", "Frames: 2^22 (the limit) with one frame of data", TRUNCATED, bvh_frames_beyond_data),
    E("bvh", "frame count above max_frames", LIMIT, bvh_frames_over_limit),
    E("bvh", "a frame missing", TRUNCATED, bvh_missing_frame),
    E("bvh", "a frame with too many values", INVALID_DATA, bvh_too_many_values),
    E("bvh", "unknown channel name", PARSE, bvh_unknown_channel),
    E("bvh", "7 channels", INVALID_DATA, bvh_seven_channels),
    E("bvh", "repeated channel", INVALID_DATA, bvh_repeated_channel),
    E("bvh", "no channel at all", INVALID_DATA, bvh_no_channel),
    E("bvh", "value that is not a number", PARSE, bvh_not_a_number),
    E("bvh", "two joints of one name", DUPLICATE_NAME, bvh_duplicate_joint),
    E("bvh", "unbalanced brace", PARSE, bvh_unbalanced_brace),
    E("bvh", "no HIERARCHY", PARSE, bvh_no_hierarchy),
    E("bvh", "cut inside the hierarchy", TRUNCATED, bvh_cut_in_hierarchy),
    E("bvh", "1100 joints (above max_joints)", LIMIT, bvh_too_many_joints),
    {"json", "baseline document of the cases below (valid)", AMX_OK, json_valid},
    E("json", "unsorted key times", KEYS_NOT_INCREASING, json_unsorted_keys),
    E("json", "duplicate key times", KEYS_NOT_INCREASING, json_duplicate_keys),
    E("json", "empty keyframed track", NO_KEYS, json_empty_track),
    E("json", "key time overflowing a float (1e39)", INVALID_DATA, json_time_overflows_float),
    E("json", "key value overflowing a float (-1e39)", INVALID_DATA, json_value_overflows_float),
    E("json", "key time given as a string", INVALID_DATA, json_time_is_string),
    E("json", "vec3 value on a float track", INVALID_DATA, json_value_type_mismatch),
    E("json", "unknown kind", INVALID_DATA, json_unknown_kind),
    E("json", "unknown type", INVALID_DATA, json_unknown_type),
    E("json", "unknown field", INVALID_DATA, json_unknown_field),
    E("json", "LINEAR bool track", UNSUPPORTED, json_linear_bool),
    E("json", "int value beyond int32", INVALID_DATA, json_int_out_of_range),
    E("json", "zero quaternion key", VALUE_RANGE, json_zero_quat),
    E("json", "one channel with two types", TYPE_MISMATCH, json_channel_type_mismatch),
    E("json", "two animations of one name", DUPLICATE_NAME, json_duplicate_animation),
    E("json", "bone its own parent", CYCLE, json_bone_own_parent),
    E("json", "bone parent after the bone", PARENT_ORDER, json_bone_parent_after),
    E("json", "two bones of one name", DUPLICATE_NAME, json_bone_duplicate_name),
    E("json", "bone parent of an unknown name", INVALID_DATA, json_bone_unknown_parent),
    E("json", "template weight 2", INVALID_WEIGHT, json_template_weight_range),
    E("json", "\"format\" not \"animix\"", BAD_MAGIC, json_wrong_format),
    E("json", "version 2", BAD_VERSION, json_version_2),
    E("json", "syntax error", PARSE, json_syntax_error),
    E("json", "root not an object", BAD_MAGIC, json_not_an_object),
    E("binary", "empty file", TRUNCATED, binary_empty),
    E("binary", "bad magic", BAD_MAGIC, binary_bad_magic),
    E("binary", "format version 2", BAD_VERSION, binary_version_2),
    E("binary", "header size beyond the file", TRUNCATED, binary_size_beyond_file),
    E("binary", "CRC-32 mismatch", CHECKSUM, binary_crc_mismatch),
    E("binary", "unknown header flags", INVALID_DATA, binary_unknown_flags),
    E("binary", "bytes after the last object", INVALID_DATA, binary_trailing_bytes),
    E("binary", "animation count 2^32 - 1", TRUNCATED, binary_huge_animation_count),
    E("binary", "template count 2^32 - 1", TRUNCATED, binary_huge_template_count),
    E("binary", "skeleton count 2^30", TRUNCATED, binary_huge_skeleton_count),
    E("binary", "channel count 2^32 - 1", LIMIT, binary_channels_over_limit),
    E("binary", "channel count not the set's", INVALID_DATA, binary_wrong_channel_count),
    E("asset", "add: an extra animation named like one of the base", DUPLICATE_NAME, add_same_name),
    E("asset", "add: an extra track of another type than the base's channel", TYPE_MISMATCH, add_type_mismatch),
    E("asset", "add: a NULL extra animation", INVALID_ARGUMENT, add_null_extra),
    E("animation", "copy under an empty name", INVALID_ARGUMENT, copy_empty_name),
    E("additive", "NaN reference time", NON_FINITE, additive_nan_time),
    E("additive", "reference scale with a zero component", VALUE_RANGE, additive_zero_scale),
    E("additive", "reference animation without a source track", NOT_FOUND, additive_missing_reference_track),
    E("additive", "reference track of another type", TYPE_MISMATCH, additive_reference_type_mismatch),
    E("additive", "rgba delta outside [-128, 127] (alpha 0 -> 255)", VALUE_RANGE, additive_rgba_range),
    E("additive", "int delta beyond int32", VALUE_RANGE, additive_int_range),
    E("additive", "mixer: additive flag of slot 8", INDEX_RANGE, mixer_additive_slot_out_of_range),
    E("additive", "mixer: multiplicative delta on a float channel", TYPE_MISMATCH, mixer_multiply_float_channel),
    E("additive", "playlist: additive flag of slot 8", INDEX_RANGE, playlist_additive_out_of_range),
    E("ik two-bone", "NULL job", INVALID_ARGUMENT, ik2_null_job),
    E("ik two-bone", "NULL instance", INVALID_ARGUMENT, ik2_null_instance),
    E("ik two-bone", "start bone = bone count", INDEX_RANGE, ik2_start_out_of_range),
    E("ik two-bone", "end bone 2^32 - 1", INDEX_RANGE, ik2_end_out_of_range),
    E("ik two-bone", "mid bone above the start bone", PARENT_ORDER, ik2_mid_above_start),
    E("ik two-bone", "mid bone = start bone", PARENT_ORDER, ik2_mid_is_start),
    E("ik two-bone", "end bone not below the mid bone", PARENT_ORDER, ik2_end_not_below_mid),
    E("ik two-bone", "start bone in Euler mode", UNSUPPORTED, ik2_start_euler),
    E("ik two-bone", "mid bone in Euler mode", UNSUPPORTED, ik2_mid_euler),
    {"ik two-bone", "end bone in Euler mode (valid: not rotated; weight 0 keeps the pose)", AMX_OK, ik2_end_euler},
    E("ik two-bone", "NaN target", NON_FINITE, ik2_nan_target),
    E("ik two-bone", "infinite pole", NON_FINITE, ik2_inf_pole),
    E("ik two-bone", "NaN mid_axis", NON_FINITE, ik2_nan_mid_axis),
    E("ik two-bone", "-inf twist", NON_FINITE, ik2_inf_twist),
    E("ik two-bone", "NaN softness", NON_FINITE, ik2_nan_softness),
    E("ik two-bone", "NaN weight", NON_FINITE, ik2_nan_weight),
    E("ik two-bone", "softness 1.5", VALUE_RANGE, ik2_softness_above_one),
    E("ik two-bone", "softness -0.25", VALUE_RANGE, ik2_negative_softness),
    E("ik two-bone", "weight 1.01", INVALID_WEIGHT, ik2_weight_above_one),
    E("ik two-bone", "weight -0.5", INVALID_WEIGHT, ik2_negative_weight),
    E("ik two-bone", "order: bad end bone and NaN target", INDEX_RANGE, ik2_order_bones_before_numbers),
    E("ik two-bone", "order: softness 2 and infinite weight", NON_FINITE, ik2_order_finite_before_range),
    E("ik aim", "NULL job", INVALID_ARGUMENT, aim_null_job),
    E("ik aim", "NULL instance", INVALID_ARGUMENT, aim_null_instance),
    E("ik aim", "bone = bone count", INDEX_RANGE, aim_bone_out_of_range),
    E("ik aim", "bone in Euler mode", UNSUPPORTED, aim_euler),
    E("ik aim", "NaN target", NON_FINITE, aim_nan_target),
    E("ik aim", "infinite forward axis", NON_FINITE, aim_inf_forward),
    E("ik aim", "NaN up axis", NON_FINITE, aim_nan_up),
    E("ik aim", "-inf pole", NON_FINITE, aim_inf_pole),
    E("ik aim", "NaN offset", NON_FINITE, aim_nan_offset),
    E("ik aim", "NaN twist", NON_FINITE, aim_nan_twist),
    E("ik aim", "infinite weight", NON_FINITE, aim_inf_weight),
    E("ik aim", "zero forward axis", VALUE_RANGE, aim_zero_forward),
    E("ik aim", "weight 2", INVALID_WEIGHT, aim_weight_above_one),
    E("ik aim", "weight -0.01", INVALID_WEIGHT, aim_negative_weight),
    E("ik chain", "NULL job", INVALID_ARGUMENT, chain_null_job),
    E("ik chain", "NULL instance", INVALID_ARGUMENT, chain_null_instance),
    E("ik chain", "NULL bones", INVALID_ARGUMENT, chain_null_bones),
    E("ik chain", "bone count 1", INVALID_ARGUMENT, chain_one_bone),
    E("ik chain", "unknown limit type", INVALID_ARGUMENT, chain_unknown_limit_type),
    E("ik chain", "bone count AMX_IK_CHAIN_MAX_BONES + 1", LIMIT, chain_over_limit),
    E("ik chain", "bone index 99", INDEX_RANGE, chain_bone_out_of_range),
    E("ik chain", "bone not below the previous one (a sibling branch)", PARENT_ORDER, chain_bone_not_below),
    E("ik chain", "bones tip to root", PARENT_ORDER, chain_reversed),
    E("ik chain", "one bone twice", PARENT_ORDER, chain_repeated_bone),
    E("ik chain", "rotating joint in Euler mode", UNSUPPORTED, chain_joint_euler),
    {"ik chain", "tip bone in Euler mode (valid: not rotated; weight 0 keeps the pose)", AMX_OK, chain_tip_euler},
    E("ik chain", "NaN target", NON_FINITE, chain_nan_target),
    E("ik chain", "infinite effector offset", NON_FINITE, chain_inf_effector_offset),
    E("ik chain", "NaN tolerance", NON_FINITE, chain_nan_tolerance),
    E("ik chain", "NaN weight", NON_FINITE, chain_nan_weight),
    E("ik chain", "NaN cone angle", NON_FINITE, chain_nan_cone_angle),
    E("ik chain", "infinite hinge axis", NON_FINITE, chain_inf_hinge_axis),
    E("ik chain", "NaN hinge min_angle", NON_FINITE, chain_nan_hinge_min),
    E("ik chain", "negative tolerance", VALUE_RANGE, chain_negative_tolerance),
    E("ik chain", "cone angle 3.2 (above pi)", VALUE_RANGE, chain_cone_above_pi),
    E("ik chain", "cone angle -0.1", VALUE_RANGE, chain_negative_cone),
    E("ik chain", "hinge with a zero axis", VALUE_RANGE, chain_hinge_zero_axis),
    E("ik chain", "hinge min_angle above max_angle", VALUE_RANGE, chain_hinge_min_above_max),
    E("ik chain", "hinge min_angle -3.2 (below -pi)", VALUE_RANGE, chain_hinge_below_minus_pi),
    E("ik chain", "weight 1.5", INVALID_WEIGHT, chain_weight_above_one),
    E("ik chain", "weight -1", INVALID_WEIGHT, chain_negative_weight),
    E("ik chain", "order: 40 bones with an unknown limit type and a NaN cone", LIMIT, chain_order_count_first),
    E("ik chain", "order: cone angle 9 and NaN hinge angle", NON_FINITE, chain_order_finite_before_range),
    {"retarget", "baseline of the cases below: a skeleton onto itself (valid)", AMX_OK, rt_valid},
    E("retarget", "NULL desc", INVALID_ARGUMENT, rt_null_desc),
    E("retarget", "NULL source skeleton", INVALID_ARGUMENT, rt_null_source),
    E("retarget", "NULL target skeleton", INVALID_ARGUMENT, rt_null_target),
    E("retarget", "NULL animation", INVALID_ARGUMENT, rt_null_animation),
    E("retarget", "NULL out", INVALID_ARGUMENT, rt_null_out),
    E("retarget", "NULL bone map with count 1", INVALID_ARGUMENT, rt_null_bone_map),
    E("retarget", "bone pair with a NULL name", INVALID_ARGUMENT, rt_pair_null_name),
    E("retarget", "bone pair with an empty name", INVALID_ARGUMENT, rt_pair_empty_name),
    E("retarget", "unknown rotation mode", INVALID_ARGUMENT, rt_bad_rotation_mode),
    E("retarget", "allocator without free", INVALID_ARGUMENT, rt_half_allocator),
    E("retarget", "NaN translation_scale", NON_FINITE, rt_nan_scale),
    E("retarget", "infinite translation_scale", NON_FINITE, rt_inf_scale),
    E("retarget", "translation_scale -1", VALUE_RANGE, rt_negative_scale),
    E("retarget", "pair naming an unknown source bone", NOT_FOUND, rt_unknown_source_bone),
    E("retarget", "pair naming an unknown target bone (case differs)", NOT_FOUND, rt_unknown_target_bone),
    E("retarget", "source bone in two pairs", DUPLICATE_NAME, rt_source_in_two_pairs),
    E("retarget", "target bone in two pairs", DUPLICATE_NAME, rt_target_in_two_pairs),
    E("retarget", "pairs swapping parent and child (different topology)", INVALID_DATA, rt_topology),
    E("retarget", "float \"hips.pos\" track", TYPE_MISMATCH, rt_float_pos),
    E("retarget", "vec3 \"spine.rotquat\" track", TYPE_MISMATCH, rt_vec3_rotquat),
    E("retarget", "converted key overflowing a float (translation_scale 3e38)", NON_FINITE, rt_key_overflow),
    E("root motion", "extract: NULL desc", INVALID_ARGUMENT, rm_null_desc),
    E("root motion", "extract: NULL source", INVALID_ARGUMENT, rm_null_source),
    E("root motion", "extract: NULL root", INVALID_ARGUMENT, rm_null_root),
    E("root motion", "extract: empty root", INVALID_ARGUMENT, rm_empty_root),
    E("root motion", "extract: unknown axis bit", INVALID_ARGUMENT, rm_unknown_axis),
    E("root motion", "extract: no axis and no yaw", INVALID_ARGUMENT, rm_nothing),
    E("root motion", "extract: allocator without alloc", INVALID_ARGUMENT, rm_half_allocator),
    E("root motion", "extract: NaN up axis", NON_FINITE, rm_nan_up),
    E("root motion", "extract: 599-byte root name", LIMIT, rm_long_root),
    E("root motion", "extract: axes without a \"<root>.pos\" track", NOT_FOUND, rm_no_pos),
    E("root motion", "extract: yaw without a \"<root>.rotquat\" track", NOT_FOUND, rm_no_rotquat),
    E("root motion", "extract: motion track already there", DUPLICATE_NAME, rm_motion_exists),
    E("root motion", "extract: yaw of a Bezier rotation", UNSUPPORTED, rm_yaw_bezier),
    E("root motion", "extract: yaw of a TCB rotation", UNSUPPORTED, rm_yaw_tcb),
    E("root motion", "extract: displacement overflowing a float (-3e38 .. 3e38)", NON_FINITE, rm_motion_overflow),
    E("root motion", "delta: NaN t0", NON_FINITE, rm_delta_nan_t0),
    E("root motion", "delta: infinite t1", NON_FINITE, rm_delta_inf_t1),
    E("root motion", "delta: NaN up axis", NON_FINITE, rm_delta_nan_up),
    E("root motion", "playlist: no animation set", NO_ANIMATION_SET, rm_playlist_no_set),
    E("root motion", "playlist: NaN global time", NON_FINITE, rm_playlist_nan_time),
    E("root motion", "playlist: NaN up axis", NON_FINITE, rm_playlist_nan_up),
    E("root motion", "playlist: NaN up axis, no slot playing", NON_FINITE, rm_playlist_nan_up_no_slot),
    E("markers", "float track", TYPE_MISMATCH, markers_float_track),
    E("markers", "NaN t0", NON_FINITE, markers_nan_t0),
    E("markers", "-inf t1 (looping)", NON_FINITE, markers_inf_t1),
    E("markers", "NaN begin", NON_FINITE, markers_nan_begin),
    E("markers", "end before begin", INVALID_RANGE, markers_end_before_begin),
    E("markers", "interval of 1.3 million periods", LIMIT, markers_too_many_periods),
    {"markers", "looping at 1e17 (valid: beyond 2^53 periods, returns)", AMX_OK, markers_huge_times},
    E("markers", "playlist: no animation set", NO_ANIMATION_SET, pl_markers_no_set),
    E("markers", "playlist: NaN global time", NON_FINITE, pl_markers_nan_time),
    E("markers", "playlist: marker track of type float", TYPE_MISMATCH, pl_markers_float_track),
    E("markers", "playlist: REPEAT slot over 6.7 million periods", LIMIT, pl_markers_too_many_periods),
    E("pose", "pose of 0 bones", INVALID_ARGUMENT, pose_zero_bones),
    E("pose", "pose with NULL out", INVALID_ARGUMENT, pose_null_out),
    E("pose", "pose count not the skeleton's", INVALID_ARGUMENT, pose_other_count),
    E("pose", "pose allocator without free", INVALID_ARGUMENT, pose_half_allocator),
    E("pose", "clip of a NULL skeleton", INVALID_ARGUMENT, clip_null_skeleton),
    E("pose", "clip of a NULL animation", INVALID_ARGUMENT, clip_null_animation),
    E("pose", "clip: float \"hips.pos\" track", TYPE_MISMATCH, clip_float_pos),
    E("pose", "clip: vec3 \"head.rotquat\" track", TYPE_MISMATCH, clip_vec3_rotquat),
    E("pose", "clip: quat \"arm.scale\" track", TYPE_MISMATCH, clip_quat_scale),
    E("pose", "clip: prefix + bone name above 255 bytes", LIMIT, clip_long_prefix),
    E("pose", "clip: unknown option flag", INVALID_ARGUMENT, clip_unknown_flag),
    E("pose", "workspace of 0 bones", INVALID_ARGUMENT, workspace_zero_bones),
    E("pose", "workspace with NULL out", INVALID_ARGUMENT, workspace_null_out),
    E("pose", "character: NULL desc", INVALID_ARGUMENT, character_null_desc),
    E("pose", "character: NULL skeleton", INVALID_ARGUMENT, character_null_skeleton),
    E("pose", "character: 0 layers", INVALID_ARGUMENT, character_no_layer),
    E("pose", "character: AMX_POSE_CHARACTER_MAX_LAYERS + 1 layers", INVALID_ARGUMENT, character_too_many_layers),
    E("pose", "character: NULL clip array", INVALID_ARGUMENT, character_null_clips),
    E("pose", "character: NULL clip", INVALID_ARGUMENT, character_null_clip),
    E("pose", "character: clip of another bone count", INVALID_ARGUMENT, character_clip_other_count),
    E("pose", "set_layer of a NULL character", INVALID_ARGUMENT, layer_null_character),
    E("pose", "set_layer: layer = layer count", INVALID_ARGUMENT, layer_out_of_range),
    E("pose", "set_layer: NaN time", NON_FINITE, layer_nan_time),
    E("pose", "set_layer: infinite time", NON_FINITE, layer_inf_time),
    E("pose", "set_layer: NaN weight", NON_FINITE, layer_nan_weight),
    E("pose", "set_layer: -inf weight", NON_FINITE, layer_inf_weight),
    E("track", "allocator with alloc but no free", INVALID_ARGUMENT, track_half_allocator),
    E("template", "no template name", INVALID_ARGUMENT, template_no_name),
    E("skeleton", "instance registered with a 256-byte prefix", LIMIT, instance_long_prefix),
    E("transform", "unknown rotation mode", INVALID_ARGUMENT, transform_bad_mode),
    E("animatable", "default track of another type", TYPE_MISMATCH, animatable_default_type_mismatch),
    E("mixer", "add a channel with an unknown delta op", INVALID_ARGUMENT, mixer_bad_delta_op),
    E("playlist", "manager: lists outside AMX_EVAL_ALL", INVALID_ARGUMENT, manager_bad_lists),
    E("playlist", "manager: NaN time", NON_FINITE, manager_nan_time),
    E("file", "read_file of a missing path", IO, read_file_missing),
    E("file", "read_file of a file above max_size", LIMIT, read_file_over_max),
    E("playlist", "evaluate at a NaN time", NON_FINITE, evaluate_nan_time),
    E("playlist", "evaluate into 7 slot states", INVALID_ARGUMENT, evaluate_short_states),
    E("playlist", "evaluate without an animation set", NO_ANIMATION_SET, evaluate_no_set),
    E("playlist", "apply_to_mixer: state animation beyond the set", INDEX_RANGE, apply_mixer_bad_animation),
    E("playlist", "apply_to_mixer: state template beyond the set", INDEX_RANGE, apply_mixer_bad_template),
    E("playlist", "apply_to_mixer: NaN state time", NON_FINITE, apply_mixer_nan_time),
    E("playlist", "apply_to_mixer: 9 states", INVALID_ARGUMENT, apply_mixer_nine_states),
    E("pose", "play-list character: clip count other than the set's", INVALID_ARGUMENT, playlist_character_count),
    E("pose", "play-list character: NULL set", INVALID_ARGUMENT, playlist_character_no_set),
    E("pose", "play-list character: 299-byte template prefix", LIMIT, playlist_character_long_prefix),
    E("pose", "apply_states: animation beyond the clip table", INDEX_RANGE, apply_states_bad_animation),
    E("pose", "apply_states: NaN weight", NON_FINITE, apply_states_nan_weight),
    E("pose", "apply_states on a character of fixed layers", INVALID_ARGUMENT, apply_states_fixed_layers),
    E("pose", "apply_states: template with two weights for one bone", UNSUPPORTED, apply_states_unsupported_template),
    E("template", "bone weights: count other than the bone count", INVALID_ARGUMENT, bone_weights_count),
    E("template", "bone weights: pos and rotquat of a bone weighted apart", UNSUPPORTED, bone_weights_unsupported),
    E("template", "bone weights: channel name of 262 bytes", LIMIT, bone_weights_long_name),
    E("ik two-bone pose", "NULL job", INVALID_ARGUMENT, ikp2_null_job),
    E("ik two-bone pose", "NULL skeleton", INVALID_ARGUMENT, ikp2_null_skeleton),
    E("ik two-bone pose", "NULL pose", INVALID_ARGUMENT, ikp2_null_pose),
    E("ik two-bone pose", "NULL model matrices", INVALID_ARGUMENT, ikp2_null_model),
    E("ik two-bone pose", "pose of another bone count", INVALID_ARGUMENT, ikp2_other_bone_count),
    E("ik two-bone pose", "unknown flag", INVALID_ARGUMENT, ikp2_unknown_flag),
    E("ik two-bone pose", "start bone = bone count", INDEX_RANGE, ikp2_start_out_of_range),
    E("ik two-bone pose", "end bone not below the mid bone", PARENT_ORDER, ikp2_end_not_below_mid),
    E("ik two-bone pose", "NaN target", NON_FINITE, ikp2_nan_target),
    E("ik two-bone pose", "NaN in the start bone's parent's model matrix", NON_FINITE, ikp2_nan_parent_model),
    E("ik two-bone pose", "infinity in the end bone's model matrix", NON_FINITE, ikp2_inf_end_model),
    E("ik two-bone pose", "NaN in the mid bone's pose rotation", NON_FINITE, ikp2_nan_mid_rotation),
    E("ik two-bone pose", "softness 1.5 (pose form)", VALUE_RANGE, ikp2_softness_above_one),
    E("ik two-bone pose", "weight 1.01 (pose form)", INVALID_WEIGHT, ikp2_weight_above_one),
    E("ik two-bone pose", "order: bone index 9 and NaN target (pose form)", INDEX_RANGE, ikp2_order_bones_before_numbers),
    E("ik aim pose", "NULL job (aim pose form)", INVALID_ARGUMENT, ikpa_null_job),
    E("ik aim pose", "pose with NULL rotations", INVALID_ARGUMENT, ikpa_null_pose_rotations),
    E("ik aim pose", "pose of another bone count (aim)", INVALID_ARGUMENT, ikpa_other_bone_count),
    E("ik aim pose", "bone = bone count (aim pose form)", INDEX_RANGE, ikpa_bone_out_of_range),
    E("ik aim pose", "NaN in the bone's parent's model matrix", NON_FINITE, ikpa_nan_parent_model),
    E("ik aim pose", "infinity in the bone's pose rotation", NON_FINITE, ikpa_inf_rotation),
    E("ik aim pose", "NaN up (pose form)", NON_FINITE, ikpa_nan_up),
    E("ik aim pose", "zero forward axis (pose form)", VALUE_RANGE, ikpa_zero_forward),
    E("ik aim pose", "weight 2 (pose form)", INVALID_WEIGHT, ikpa_weight_above_one),
    E("ik chain pose", "NULL bones (pose form)", INVALID_ARGUMENT, ikpc_null_bones),
    E("ik chain pose", "NULL model matrices (chain)", INVALID_ARGUMENT, ikpc_null_model),
    E("ik chain pose", "bone_count 1 (pose form)", INVALID_ARGUMENT, ikpc_one_bone),
    E("ik chain pose", "bone_count above AMX_IK_CHAIN_MAX_BONES (pose form)", LIMIT, ikpc_over_limit),
    E("ik chain pose", "unknown limit type (pose form)", INVALID_ARGUMENT, ikpc_unknown_limit_type),
    E("ik chain pose", "bone not below the previous one (pose form)", PARENT_ORDER, ikpc_bone_not_below),
    E("ik chain pose", "NaN in the tip's model matrix", NON_FINITE, ikpc_nan_tip_model),
    E("ik chain pose", "NaN in a rotating joint's pose rotation", NON_FINITE, ikpc_nan_joint_rotation),
    E("ik chain pose", "tolerance -0.001 (pose form)", VALUE_RANGE, ikpc_negative_tolerance),
    E("ik chain pose", "weight 1.5 (pose form)", INVALID_WEIGHT, ikpc_weight_above_one),
    E("gltf", "weights channel on a node without a mesh", INVALID_DATA, gltf_weights_without_mesh),
    E("gltf", "weights channel on a mesh without morph targets", INVALID_DATA, gltf_weights_mesh_without_targets),
    E("gltf", "negative key time", INVALID_DATA, gltf_negative_time),
    E("gltf", "16 M key times without a bufferView (zeros)", KEYS_NOT_INCREASING, gltf_dataless_times),
    E("gltf", "JSON nested 200 deep (limit 128)", LIMIT, gltf_deep_json),
    E("gltf", "JSON of two million numbers: parse tree over its budget", LIMIT, gltf_json_tree_budget),
    E("gltf", "buffer uri '../etc/passwd'", INVALID_DATA, gltf_uri_dotdot),
    E("gltf", "buffer uri '..%2F..%2Fetc%2Fpasswd'", INVALID_DATA, gltf_uri_encoded_dotdot),
    E("gltf", "buffer uri '/etc/passwd'", INVALID_DATA, gltf_uri_absolute),
    E("gltf", "buffer uri '%2Fetc%2Fpasswd'", INVALID_DATA, gltf_uri_encoded_absolute),
    E("json", "JSON nested 200 deep (limit 128)", LIMIT, json_deep),
    E("file", "read_file of /dev/zero (a device)", IO, read_file_device),
    E("file", "read_file of a FIFO (must not block)", IO, read_file_fifo),
    E("gltf", "skin joints without a common root", INVALID_DATA, gltf_skin_no_common_root),
    E("gltf", "skin.skeleton not an ancestor of the joints", INVALID_DATA, gltf_skin_skeleton_not_ancestor),
};
#define CATALOGUE_SIZE (sizeof catalogue / sizeof catalogue[0])

static void run_entry(const bad_case *e)
{
    bad_ctx c;
    memset(&c, 0, sizeof c);
    amx_test_allocator_init(&c.ta, 0);
    c.err.code = (amx_result)1; /* not a code: shows whether err was written */
    e->run(&c);
    CHECK_MSG(c.result == e->expected, "%s: %s: got %s, expected %s (%s)", e->area, e->what,
              amx_result_name(c.result), amx_result_name(e->expected), c.takes_err ? c.err.message : "");
    CHECK_MSG(c.untouched, "%s: %s: output changed", e->area, e->what);
    CHECK_MSG(c.ta.live_blocks == 0, "%s: %s: %ld blocks leaked", e->area, e->what, c.ta.live_blocks);
    if (c.takes_err && e->expected != AMX_OK)
        CHECK_MSG(c.err.code == e->expected && c.err.message[0] != 0, "%s: %s: amx_error %s '%s'", e->area,
                  e->what, amx_result_name(c.err.code), c.err.message);
}

TEST(catalogue_cases)
{
    for (size_t i = 0; i < CATALOGUE_SIZE; i++)
        run_entry(&catalogue[i]);
    printf("bad-input catalogue: %zu table cases\n", CATALOGUE_SIZE);
}

/* ---- sweeps: truncation and bit flips of every reader's seeds ---- */

typedef struct seed_file {
    const char *name;
    reader rd;
    unsigned char *data;
    size_t size;
} seed_file;

static size_t sweep_cases;

static unsigned char *text_copy(const char *text, size_t *size)
{
    *size = strlen(text);
    unsigned char *p = (unsigned char *)malloc(*size);
    memcpy(p, text, *size);
    return p;
}

static unsigned char *native_file(bool json, size_t *size)
{
    amx_asset *asset = NULL;
    amx_buffer b;
    CHECK_RESULT(sd_asset(NULL, &asset, NULL), AMX_OK);
    CHECK_RESULT(json ? amx_asset_save_json(asset, NULL, &b, NULL) : amx_asset_save_binary(asset, NULL, &b, NULL),
                 AMX_OK);
    amx_asset_free(asset);
    unsigned char *p = (unsigned char *)malloc(b.size);
    memcpy(p, b.data, b.size);
    *size = b.size;
    amx_buffer_free(&b);
    return p;
}

static size_t make_seeds(seed_file *s)
{
    size_t n = 0;
    s[n].name = "gltf", s[n].rd = READER_GLTF, s[n].data = sd_gltf_character(SD_GLTF_DATA_URI, &s[n].size), n++;
    s[n].name = "glb", s[n].rd = READER_GLTF, s[n].data = sd_gltf_character(SD_GLB, &s[n].size), n++;
    s[n].name = "bvh", s[n].rd = READER_BVH, s[n].data = text_copy(sd_bvh_walk, &s[n].size), n++;
    s[n].name = "binary", s[n].rd = READER_BINARY, s[n].data = native_file(false, &s[n].size), n++;
    s[n].name = "json", s[n].rd = READER_JSON, s[n].data = native_file(true, &s[n].size), n++;
    return n;
}

/* An asset that loaded from damaged bytes must still be usable: every track
 * samples without NaN. */
static bool samples_cleanly(const amx_asset *asset)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
            const amx_track *t = amx_animation_track(anim, i);
            float times[3] = {amx_track_begin(t), 0.5f * (amx_track_begin(t) + amx_track_end(t)), amx_track_end(t)};
            for (int k = 0; k < 3; k++) {
                amx_value v;
                if (amx_track_eval(t, times[k], NULL, &v) != AMX_OK)
                    return false;
                if (v.type == AMX_TYPE_FLOAT && isnan(v.as.f))
                    return false;
                if (v.type == AMX_TYPE_VEC3 && (isnan(v.as.v3.x) || isnan(v.as.v3.y) || isnan(v.as.v3.z)))
                    return false;
                if (v.type == AMX_TYPE_QUAT && (isnan(v.as.q.x) || isnan(v.as.q.w)))
                    return false;
            }
        }
    }
    return true;
}

/* Loads a damaged copy: returns the code (after checking the failure
 * contract, or that a loaded asset samples cleanly). */
static amx_result load_damaged(const seed_file *s, const unsigned char *data, size_t size, const char *what,
                               size_t at)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *out = (amx_asset *)SENTINEL;
    amx_error err = {(amx_result)1, ""};
    amx_result r = load_with(s->rd, data, size, &ta.allocator, &out, &err);
    if (r == AMX_OK) {
        CHECK_MSG(samples_cleanly(out), "%s %s at %zu: loaded asset samples NaN", s->name, what, at);
        amx_asset_free(out);
    } else {
        CHECK_MSG(out == (amx_asset *)SENTINEL, "%s %s at %zu: output written", s->name, what, at);
        CHECK_MSG(err.code == r && err.message[0], "%s %s at %zu: amx_error not filled", s->name, what, at);
        CHECK_MSG(r != AMX_ERR_INVALID_ARGUMENT && r != AMX_ERR_OUT_OF_MEMORY, "%s %s at %zu: %s", s->name, what,
                  at, amx_result_name(r));
    }
    CHECK_MSG(ta.live_blocks == 0, "%s %s at %zu: %ld blocks leaked", s->name, what, at, ta.live_blocks);
    sweep_cases++;
    return r;
}

static bool is_blank(unsigned char ch) { return ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t'; }

/* Prefixes that are still valid documents: text formats may end with
 * blanks, and a BVH file cut inside its last number still has every value
 * (a shorter number). */
static bool prefix_may_load(const seed_file *s, size_t cut)
{
    if (s->rd == READER_BINARY || (s->rd == READER_GLTF && s->data[0] == 'g'))
        return false;
    size_t i = cut;
    if (s->rd == READER_BVH && cut > 0 && !is_blank(s->data[cut - 1]))
        while (i < s->size && !is_blank(s->data[i]))
            i++;
    for (; i < s->size; i++)
        if (!is_blank(s->data[i]))
            return false;
    return true;
}

/* Expected code of a prefix, where the format fixes it (0: any error). */
static amx_result truncation_code(const seed_file *s, size_t cut)
{
    if (s->rd == READER_BINARY)
        return AMX_ERR_TRUNCATED;
    if (s->rd == READER_GLTF && s->data[0] == 'g')
        return AMX_ERR_TRUNCATED;
    if (s->rd == READER_GLTF || s->rd == READER_JSON)
        return cut == 0 ? (s->rd == READER_GLTF ? AMX_ERR_TRUNCATED : AMX_ERR_PARSE) : AMX_ERR_PARSE;
    return AMX_OK;
}

TEST(sweep_truncation)
{
    seed_file seeds[8];
    size_t count = make_seeds(seeds);
    for (size_t i = 0; i < count; i++) {
        const seed_file *s = &seeds[i];
        size_t before = sweep_cases;
        for (size_t cut = 0; cut < s->size; cut++) {
            unsigned char *prefix = (unsigned char *)malloc(cut ? cut : 1);
            memcpy(prefix, s->data, cut);
            amx_result r = load_damaged(s, prefix, cut, "cut", cut);
            free(prefix);
            if (prefix_may_load(s, cut))
                continue;
            amx_result expected = truncation_code(s, cut);
            CHECK_MSG(r != AMX_OK, "%s cut at %zu of %zu loads", s->name, cut, s->size);
            if (expected != AMX_OK)
                CHECK_MSG(r == expected, "%s cut at %zu: %s, expected %s", s->name, cut, amx_result_name(r),
                          amx_result_name(expected));
        }
        printf("  truncation %-7s %6zu prefixes\n", s->name, sweep_cases - before);
        free(seeds[i].data);
    }
}

/* Expected code of a bit flip in a binary file, from the field it hits. */
static amx_result binary_flip_code(const unsigned char *original, size_t at, int bit)
{
    if (at < 4)
        return AMX_ERR_BAD_MAGIC;
    if (at < 8)
        return AMX_ERR_BAD_VERSION;
    if (at < 16) /* the size grows (the file is shorter than it says) or shrinks */
        return (original[at] >> bit) & 1u ? AMX_ERR_INVALID_DATA : AMX_ERR_TRUNCATED;
    return AMX_ERR_CHECKSUM;
}

TEST(sweep_bit_flips)
{
    seed_file seeds[8];
    size_t count = make_seeds(seeds);
    for (size_t i = 0; i < count; i++) {
        const seed_file *s = &seeds[i];
        size_t before = sweep_cases, loaded = 0;
        unsigned char *copy = (unsigned char *)malloc(s->size);
        bool every_bit = s->rd == READER_BINARY || s->data[0] == 'g'; /* binary containers */
        for (size_t at = 0; at < s->size; at++) {
            for (int bit = every_bit ? 0 : (int)(at % 8u); bit < (every_bit ? 8 : (int)(at % 8u) + 1); bit++) {
                memcpy(copy, s->data, s->size);
                copy[at] ^= (unsigned char)(1u << bit);
                amx_result r = load_damaged(s, copy, s->size, "flip", at * 8 + (size_t)bit);
                loaded += r == AMX_OK;
                if (s->rd == READER_BINARY)
                    CHECK_MSG(r == binary_flip_code(s->data, at, bit), "binary flip at byte %zu bit %d: %s", at,
                              bit, amx_result_name(r));
            }
        }
        printf("  bit flips  %-7s %6zu flips, %zu loaded (and sampled cleanly)\n", s->name, sweep_cases - before,
               loaded);
        free(copy);
        free(seeds[i].data);
    }
    printf("bad-input catalogue: %zu table cases + %zu sweep cases = %zu\n", CATALOGUE_SIZE, sweep_cases,
           CATALOGUE_SIZE + sweep_cases);
}

/* ---- the documentation ---- */

/* docs/errors.md lists every case (its "what" text). */
TEST(catalogue_documented)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/docs/errors.md", AMX_SOURCE_DIR);
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL);
    if (!f)
        return;
    static char doc[1 << 20];
    size_t n = fread(doc, 1, sizeof doc - 1, f);
    fclose(f);
    doc[n] = 0;
    for (size_t i = 0; i < CATALOGUE_SIZE; i++)
        CHECK_MSG(strstr(doc, catalogue[i].what) != NULL, "docs/errors.md lacks the case '%s' (run test_badinput --list)",
                  catalogue[i].what);
}

static void print_markdown(void)
{
    printf("| # | area | bad input | code |\n|---|---|---|---|\n");
    for (size_t i = 0; i < CATALOGUE_SIZE; i++)
        printf("| %zu | %s | %s | `%s` |\n", i + 1, catalogue[i].area, catalogue[i].what,
               amx_result_name(catalogue[i].expected));
}

static const amx_test_case cases[] = {TEST_ENTRY(catalogue_cases), TEST_ENTRY(sweep_truncation),
                                      TEST_ENTRY(sweep_bit_flips), TEST_ENTRY(catalogue_documented)};

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--list") == 0) {
        print_markdown();
        return 0;
    }
    return amx_test_run(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
