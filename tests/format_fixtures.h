/* Fixtures of the file format tests: assets built through the public API with
 * every track kind x type (loop, unlocked ranges, Bezier tangents and steps,
 * TCB parameters, multi-turn TCB quaternions, strings with characters JSON
 * escapes), weight templates and skeletons, and field-by-field comparisons of
 * two assets (stored data and evaluation, bit for bit). */
#ifndef AMX_FORMAT_FIXTURES_H
#define AMX_FORMAT_FIXTURES_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

#define FF_MAX_KEYS 8u

static inline void ff_must(amx_result r, const amx_error *e, const char *what)
{
    if (r != AMX_OK) {
        fprintf(stderr, "fixture failed: %s: %s: %s\n", what, amx_result_name(r), e ? e->message : "");
        exit(3);
    }
}

/* ---- tracks ---- */

/* Storage of one track's keys while it is created. */
typedef struct ff_keys {
    float times[FF_MAX_KEYS];
    float f[FF_MAX_KEYS];
    amx_vec3 v3[FF_MAX_KEYS];
    amx_quat q[FF_MAX_KEYS];
    amx_angle_axis aa[FF_MAX_KEYS];
    int32_t i[FF_MAX_KEYS];
    amx_rgba c[FF_MAX_KEYS];
    bool b[FF_MAX_KEYS];
    char text[FF_MAX_KEYS][24];
    const char *s[FF_MAX_KEYS];
    float in[FF_MAX_KEYS * 4], out[FF_MAX_KEYS * 4];
    bool step[FF_MAX_KEYS];
    amx_tcb tcb[FF_MAX_KEYS];
} ff_keys;

static inline float ff_rand(uint64_t *rng, float lo, float hi) { return amx_test_rand_float(rng, lo, hi); }

static inline amx_quat ff_rand_quat(uint64_t *rng)
{
    /* not normalised: amx_track_create / amx_skeleton_create normalise */
    return amx_quat_make(ff_rand(rng, -1, 1), ff_rand(rng, -1, 1), ff_rand(rng, -1, 1), ff_rand(rng, 0.2f, 2));
}

static inline void ff_rand_text(uint64_t *rng, char *out, size_t size)
{
    static const char *const words[] = {"", "idle", "say \"hi\"\n", "back\\slash", "caf\xc3\xa9", "tab\there",
                                        "\x01\x1f ctl", "{\"json\": [1]}"};
    snprintf(out, size, "%s", words[amx_test_rand_u32(rng) % (sizeof words / sizeof words[0])]);
}

static inline amx_value ff_rand_value(amx_type type, uint64_t *rng, char *text, size_t text_size)
{
    switch (type) {
    case AMX_TYPE_FLOAT:
        return amx_value_float(ff_rand(rng, -10, 10));
    case AMX_TYPE_VEC3:
        return amx_value_vec3(amx_vec3_make(ff_rand(rng, -5, 5), ff_rand(rng, -5, 5), ff_rand(rng, -5, 5)));
    case AMX_TYPE_QUAT:
        return amx_value_quat(ff_rand_quat(rng));
    case AMX_TYPE_INT:
        return amx_value_int((int32_t)(amx_test_rand_u32(rng) % 2001u) - 1000);
    case AMX_TYPE_RGBA: {
        uint32_t u = amx_test_rand_u32(rng);
        amx_rgba c = {(uint8_t)u, (uint8_t)(u >> 8), (uint8_t)(u >> 16), (uint8_t)(u >> 24)};
        return amx_value_rgba(c);
    }
    case AMX_TYPE_BOOL:
        return amx_value_bool((amx_test_rand_u32(rng) & 1u) != 0);
    case AMX_TYPE_STRING:
        ff_rand_text(rng, text, text_size);
        return amx_value_string(text);
    case AMX_TYPE_COUNT:
        break;
    }
    return amx_value_float(0.0f);
}

/* Key k of the desc's type from a random value. */
static inline void ff_set_key(amx_track_desc *d, ff_keys *k, uint32_t key, uint64_t *rng)
{
    amx_value v = ff_rand_value(d->type, rng, k->text[key], sizeof k->text[key]);
    switch (d->type) {
    case AMX_TYPE_FLOAT: k->f[key] = v.as.f; break;
    case AMX_TYPE_VEC3: k->v3[key] = v.as.v3; break;
    case AMX_TYPE_QUAT:
        k->q[key] = v.as.q;
        /* TCB: relative rotations of several turns about random axes */
        k->aa[key].axis = amx_vec3_make(ff_rand(rng, -1, 1), ff_rand(rng, -1, 1), ff_rand(rng, 0.1f, 1));
        k->aa[key].angle = ff_rand(rng, -12.0f, 12.0f);
        break;
    case AMX_TYPE_INT: k->i[key] = v.as.i; break;
    case AMX_TYPE_RGBA: k->c[key] = v.as.c; break;
    case AMX_TYPE_BOOL: k->b[key] = v.as.b; break;
    case AMX_TYPE_STRING: k->s[key] = k->text[key]; break;
    case AMX_TYPE_COUNT: break;
    }
}

static inline void ff_point_values(amx_track_desc *d, ff_keys *k)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT: d->values.f = k->f; break;
    case AMX_TYPE_VEC3: d->values.v3 = k->v3; break;
    case AMX_TYPE_QUAT:
        if (d->kind == AMX_TRACK_KIND_TCB)
            d->values.aa = k->aa;
        else
            d->values.q = k->q;
        break;
    case AMX_TYPE_INT: d->values.i = k->i; break;
    case AMX_TYPE_RGBA: d->values.c = k->c; break;
    case AMX_TYPE_BOOL: d->values.b = k->b; break;
    case AMX_TYPE_STRING: d->values.s = k->s; break;
    case AMX_TYPE_COUNT: break;
    }
}

static inline uint32_t ff_dim(amx_type type)
{
    return type == AMX_TYPE_VEC3 ? 3u : (type == AMX_TYPE_QUAT || type == AMX_TYPE_RGBA) ? 4u : 1u;
}

/* Variant bits: 1 loop, 2 unlocked range, 4 Bezier steps / TCB parameters /
 * quaternion Bezier tangents. */
static inline amx_track *ff_track(amx_track_kind kind, amx_type type, unsigned variant, uint64_t *rng,
                                  const amx_allocator *alloc)
{
    ff_keys *k = (ff_keys *)calloc(1, sizeof *k);
    amx_track_desc d;
    amx_track *track = NULL;
    amx_error e;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = type;
    if (kind == AMX_TRACK_KIND_DEFAULT) {
        d.default_value = ff_rand_value(type, rng, k->text[0], sizeof k->text[0]);
    } else {
        d.key_count = 1u + amx_test_rand_u32(rng) % (FF_MAX_KEYS - 1u);
        float t = ff_rand(rng, -1.0f, 1.0f);
        for (uint32_t key = 0; key < d.key_count; key++) {
            k->times[key] = t;
            t += ff_rand(rng, 0.05f, 0.6f);
            ff_set_key(&d, k, key, rng);
            for (uint32_t c = 0; c < 4; c++) {
                k->in[key * 4 + c] = ff_rand(rng, -3, 3);
                k->out[key * 4 + c] = (amx_test_rand_u32(rng) & 1u) ? k->in[key * 4 + c] : ff_rand(rng, -3, 3);
            }
            k->step[key] = (amx_test_rand_u32(rng) % 3u) == 0;
            k->tcb[key] = (amx_tcb){ff_rand(rng, -1, 1), ff_rand(rng, -1, 1), ff_rand(rng, -1, 1), ff_rand(rng, 0, 1),
                                    ff_rand(rng, 0, 1)};
        }
        ff_point_values(&d, k);
        d.times = k->times;
        d.loop = (variant & 1u) != 0;
        d.range_unlocked = (variant & 2u) != 0;
        d.range_begin = k->times[0] - ff_rand(rng, 0.0f, 0.5f);
        d.range_end = k->times[d.key_count - 1] + ff_rand(rng, 0.01f, 1.0f);
        bool extra = (variant & 4u) != 0;
        if (kind == AMX_TRACK_KIND_BEZIER && (type != AMX_TYPE_QUAT || extra)) {
            d.in_tangents = k->in;
            d.out_tangents = k->out;
        }
        if (kind == AMX_TRACK_KIND_BEZIER && extra)
            d.step = k->step;
        if (kind == AMX_TRACK_KIND_TCB && extra)
            d.tcb = k->tcb;
    }
    ff_must(amx_track_create(&d, alloc, &track, &e), &e, "track");
    free(k);
    return track;
}

static inline bool ff_kind_supports(amx_track_kind kind, amx_type type)
{
    bool interpolates = kind == AMX_TRACK_KIND_LINEAR || kind == AMX_TRACK_KIND_BEZIER || kind == AMX_TRACK_KIND_TCB;
    return !interpolates || (type != AMX_TYPE_BOOL && type != AMX_TYPE_STRING);
}

/* ---- animations, set, skeletons, asset ---- */

#define FF_MAX_TRACKS 256u

typedef struct ff_track_list {
    char names[FF_MAX_TRACKS][48];
    const char *name_ptrs[FF_MAX_TRACKS];
    amx_track *tracks[FF_MAX_TRACKS];
    uint32_t count;
} ff_track_list;

static inline void ff_list_add(ff_track_list *l, const char *name, amx_track *t)
{
    snprintf(l->names[l->count], sizeof l->names[0], "%s", name);
    l->name_ptrs[l->count] = l->names[l->count];
    l->tracks[l->count++] = t;
}

/* Every (kind, type, variant) once, or every `stride`-th combination. */
static inline void ff_all_tracks(ff_track_list *l, uint32_t stride, uint64_t *rng, const amx_allocator *alloc)
{
    uint32_t n = 0;
    for (int kind = 0; kind < AMX_TRACK_KIND_COUNT; kind++) {
        for (int type = 0; type < AMX_TYPE_COUNT; type++) {
            unsigned variants = kind == AMX_TRACK_KIND_DEFAULT ? 1u : kind == AMX_TRACK_KIND_CONSTANT ? 4u : 8u;
            for (unsigned v = 0; v < variants; v++) {
                if (!ff_kind_supports((amx_track_kind)kind, (amx_type)type) || n++ % stride != 0)
                    continue;
                char name[48];
                snprintf(name, sizeof name, "%s.%s.%u", amx_track_kind_name((amx_track_kind)kind),
                         amx_type_name((amx_type)type), v);
                ff_list_add(l, name, ff_track((amx_track_kind)kind, (amx_type)type, v, rng, alloc));
            }
        }
    }
}

static inline amx_animation *ff_animation(const char *name, ff_track_list *l, bool has_min, float min_end,
                                          const amx_allocator *alloc)
{
    amx_animation_desc d = {name, l->name_ptrs, l->tracks, l->count, has_min, min_end};
    amx_animation *anim = NULL;
    amx_error e;
    ff_must(amx_animation_create(&d, alloc, &anim, &e), &e, name);
    return anim;
}

static inline amx_weight_template *ff_template(const char *name, uint32_t count, const char *const *channels,
                                               const float *weights, const amx_allocator *alloc)
{
    amx_weight_template_desc d = {name, channels, weights, count};
    amx_weight_template *tpl = NULL;
    amx_error e;
    ff_must(amx_weight_template_create(&d, alloc, &tpl, &e), &e, name);
    return tpl;
}

static inline amx_skeleton *ff_body_skeleton(uint64_t *rng, const amx_allocator *alloc)
{
    amx_mat34 bind;
    for (int i = 0; i < 12; i++)
        bind.m[i] = ff_rand(rng, -2, 2);
    amx_bone_desc b[6];
    memset(b, 0, sizeof b);
    b[0] = (amx_bone_desc){"Hips", -1, {0, 1, 0}, ff_rand_quat(rng), {0, 0, 0}, {0.1f, 0, 0}, NULL, false, 0};
    b[1] = (amx_bone_desc){"Spine", 0, {0, 0.2f, 0}, ff_rand_quat(rng), {1, 1, 1}, {0, 0, 0}, NULL, false, 10};
    b[2] = (amx_bone_desc){"Chest", 1, {0, 0.3f, 0}, {0, 0, 0, 0}, {1, 1.5f, 1}, {0, 0, 0}, NULL, false, 0};
    b[3] = (amx_bone_desc){"Head \"top\"", 2, {0, 0.2f, 0.01f}, ff_rand_quat(rng), {0.9f, 0.9f, 0.9f},
                           {0, 0.05f, 0}, NULL, false, 20};
    b[4] = (amx_bone_desc){"LeftArm", 1, {0.2f, 0.1f, 0}, ff_rand_quat(rng), {1, 2, 1}, {0, 0, 0}, &bind, true, 0};
    b[5] = (amx_bone_desc){"Root2", -1, {3, 0, 0}, ff_rand_quat(rng), {1, 1, 1}, {0, 0, 0}, NULL, false, 3};
    amx_skeleton *s = NULL;
    amx_error e;
    ff_must(amx_skeleton_create(b, 6, alloc, &s, &e), &e, "body skeleton");
    return s;
}

static inline amx_skeleton *ff_one_bone_skeleton(const char *name, const amx_allocator *alloc)
{
    amx_bone_desc b;
    memset(&b, 0, sizeof b);
    b.name = name;
    b.parent = -1;
    b.rot = amx_quat_identity();
    amx_skeleton *s = NULL;
    amx_error e;
    ff_must(amx_skeleton_create(&b, 1, alloc, &s, &e), &e, "one-bone skeleton");
    return s;
}

static inline amx_asset *ff_asset(amx_animation *const *anims, uint32_t anim_count, amx_weight_template *const *tpls,
                                  uint32_t tpl_count, amx_skeleton *const *skels, const char *const *skel_names,
                                  uint32_t skel_count, const amx_allocator *alloc)
{
    amx_animation_set_desc sd = {anims, anim_count, tpls, tpl_count};
    amx_animation_set *set = NULL;
    amx_asset *asset = NULL;
    amx_error e;
    ff_must(amx_animation_set_create(&sd, alloc, &set, &e), &e, "set");
    amx_asset_desc ad = {set, skels, skel_names, skel_count};
    ff_must(amx_asset_create(&ad, alloc, &asset, &e), &e, "asset");
    return asset;
}

/* Every kind x type x variant ("walk"), a subset with other data and a
 * minimum end time ("run"), an animation without tracks ("idle", minimum end
 * time -0), two templates and two skeletons. */
static inline amx_asset *ff_full_asset(uint64_t seed, const amx_allocator *alloc)
{
    uint64_t rng = seed;
    ff_track_list *l = (ff_track_list *)calloc(1, sizeof *l);
    amx_animation *anims[3];
    ff_all_tracks(l, 1, &rng, alloc);
    ff_list_add(l, "Spine/\"odd\" name\\\xc3\xa9", ff_track(AMX_TRACK_KIND_LINEAR, AMX_TYPE_FLOAT, 1, &rng, alloc));
    anims[0] = ff_animation("walk", l, false, 0.0f, alloc);
    l->count = 0;
    ff_all_tracks(l, 3, &rng, alloc);
    anims[1] = ff_animation("run", l, true, 5.0f, alloc);
    l->count = 0;
    anims[2] = ff_animation("idle", l, true, -0.0f, alloc);
    free(l);

    static const char *const upper[] = {"linear.vec3.1", "tcb.quat.4", "Spine.rotquat", "bezier.float.7"};
    const float weights[] = {1.0f, 0.0f, 0.25f, ff_rand(&rng, 0, 1)};
    amx_weight_template *tpls[2] = {ff_template("upper body", 4, upper, weights, alloc),
                                    ff_template("nothing", 0, NULL, NULL, alloc)};
    amx_skeleton *skels[2] = {ff_body_skeleton(&rng, alloc), ff_one_bone_skeleton("prop", alloc)};
    static const char *const skel_names[] = {"body", "prop \xe2\x9c\x93"};
    return ff_asset(anims, 3, tpls, 2, skels, skel_names, 2, alloc);
}

/* A small file: one animation with a track of each kind, one template, a
 * three-bone skeleton. */
static inline amx_asset *ff_small_asset(const amx_allocator *alloc)
{
    uint64_t rng = 12345;
    ff_track_list *l = (ff_track_list *)calloc(1, sizeof *l);
    ff_list_add(l, "a.const", ff_track(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_STRING, 1, &rng, alloc));
    ff_list_add(l, "b.default", ff_track(AMX_TRACK_KIND_DEFAULT, AMX_TYPE_QUAT, 0, &rng, alloc));
    ff_list_add(l, "c.linear", ff_track(AMX_TRACK_KIND_LINEAR, AMX_TYPE_VEC3, 2, &rng, alloc));
    ff_list_add(l, "d.bezier", ff_track(AMX_TRACK_KIND_BEZIER, AMX_TYPE_QUAT, 5, &rng, alloc));
    ff_list_add(l, "e.tcb", ff_track(AMX_TRACK_KIND_TCB, AMX_TYPE_QUAT, 4, &rng, alloc));
    ff_list_add(l, "f.bool", ff_track(AMX_TRACK_KIND_CONSTANT, AMX_TYPE_BOOL, 0, &rng, alloc));
    amx_animation *anim = ff_animation("clip", l, true, 1.5f, alloc);
    free(l);
    static const char *const channels[] = {"c.linear", "e.tcb"};
    static const float weights[] = {0.5f, 1.0f};
    amx_weight_template *tpl = ff_template("half", 2, channels, weights, alloc);
    amx_bone_desc b[3];
    memset(b, 0, sizeof b);
    b[0] = (amx_bone_desc){"root", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0};
    b[1] = (amx_bone_desc){"mid", 0, {0, 1, 0}, {0, 0.6f, 0, 0.8f}, {0, 0, 0}, {0, 0, 0}, NULL, true, 4};
    b[2] = (amx_bone_desc){"tip", 1, {0, 1, 0}, {0, 0, 0, 1}, {2, 2, 2}, {0, 0.5f, 0}, NULL, false, 2};
    amx_skeleton *skel = NULL;
    amx_error e;
    ff_must(amx_skeleton_create(b, 3, alloc, &skel, &e), &e, "small skeleton");
    static const char *const names[] = {"rig"};
    return ff_asset(&anim, 1, &tpl, 1, &skel, names, 1, alloc);
}

/* ---- comparisons ---- */

static inline size_t ff_key_bytes(const amx_track_desc *d)
{
    switch (d->type) {
    case AMX_TYPE_FLOAT: return 4;
    case AMX_TYPE_VEC3: return 12;
    case AMX_TYPE_QUAT: return 16;
    case AMX_TYPE_INT: return 4;
    case AMX_TYPE_RGBA: return 4;
    case AMX_TYPE_BOOL: return sizeof(bool);
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0;
}

/* Same stored bits: the value's member (strings by content). */
static inline bool ff_values_identical(const amx_value *a, const amx_value *b)
{
    if (a->type != b->type)
        return false;
    switch (a->type) {
    case AMX_TYPE_FLOAT: return memcmp(&a->as.f, &b->as.f, sizeof a->as.f) == 0;
    case AMX_TYPE_VEC3: return memcmp(&a->as.v3, &b->as.v3, sizeof a->as.v3) == 0;
    case AMX_TYPE_QUAT: return memcmp(&a->as.q, &b->as.q, sizeof a->as.q) == 0;
    case AMX_TYPE_INT: return a->as.i == b->as.i;
    case AMX_TYPE_RGBA: return memcmp(&a->as.c, &b->as.c, sizeof a->as.c) == 0;
    case AMX_TYPE_BOOL: return a->as.b == b->as.b;
    case AMX_TYPE_STRING: return strcmp(a->as.s, b->as.s) == 0;
    case AMX_TYPE_COUNT: break;
    }
    return false;
}

static inline bool ff_same_floats(float a, float b) { return memcmp(&a, &b, sizeof a) == 0; }

static inline void ff_check_track_desc(const amx_track *ta, const amx_track *tb)
{
    amx_track_desc a, b;
    amx_track_get_desc(ta, &a);
    amx_track_get_desc(tb, &b);
    CHECK_EQ_INT(a.kind, b.kind);
    CHECK_EQ_INT(a.type, b.type);
    CHECK_EQ_INT(a.key_count, b.key_count);
    CHECK(a.loop == b.loop && a.range_unlocked == b.range_unlocked);
    CHECK(ff_same_floats(a.range_begin, b.range_begin) && ff_same_floats(a.range_end, b.range_end));
    if (a.kind != b.kind || a.type != b.type || a.key_count != b.key_count)
        return;
    if (a.kind == AMX_TRACK_KIND_DEFAULT) {
        CHECK(ff_values_identical(&a.default_value, &b.default_value));
        return;
    }
    size_t n = a.key_count, dim = ff_dim(a.type);
    CHECK(memcmp(a.times, b.times, n * sizeof(float)) == 0);
    if (a.type == AMX_TYPE_STRING) {
        for (size_t k = 0; k < n; k++)
            CHECK(strcmp(a.values.s[k], b.values.s[k]) == 0);
    } else {
        CHECK(memcmp(a.values.f, b.values.f, n * ff_key_bytes(&a)) == 0);
    }
    CHECK((a.in_tangents == NULL) == (b.in_tangents == NULL) && (a.step == NULL) == (b.step == NULL));
    CHECK((a.tcb == NULL) == (b.tcb == NULL));
    if (a.in_tangents && b.in_tangents) {
        CHECK(memcmp(a.in_tangents, b.in_tangents, n * dim * sizeof(float)) == 0);
        CHECK(memcmp(a.out_tangents, b.out_tangents, n * dim * sizeof(float)) == 0);
    }
    if (a.step && b.step)
        CHECK(memcmp(a.step, b.step, n * sizeof(bool)) == 0);
    if (a.tcb && b.tcb)
        CHECK(memcmp(a.tcb, b.tcb, n * sizeof(amx_tcb)) == 0);
}

/* Evaluation at `samples` times over [begin - 1, end + 1], with and without a
 * cursor: identical bits. */
static inline void ff_check_track_samples(const amx_track *ta, const amx_track *tb, int samples)
{
    float t0 = amx_track_begin(ta) - 1.0f, t1 = amx_track_end(ta) + 1.0f;
    amx_track_cursor ca = {0}, cb = {0};
    int mismatches = 0;
    for (int i = 0; i < samples; i++) {
        float t = t0 + (t1 - t0) * (float)i / (float)(samples - 1);
        amx_value va, vb, wa, wb;
        memset(&va, 0, sizeof va), memset(&vb, 0, sizeof vb), memset(&wa, 0, sizeof wa), memset(&wb, 0, sizeof wb);
        amx_track_eval(ta, t, &ca, &va);
        amx_track_eval(tb, t, &cb, &vb);
        amx_track_eval(ta, t, NULL, &wa);
        amx_track_eval(tb, t, NULL, &wb);
        if (!ff_values_identical(&va, &vb) || !ff_values_identical(&wa, &wb))
            mismatches++;
    }
    CHECK_EQ_INT(mismatches, 0);
}

static inline void ff_check_animation(const amx_animation *a, const amx_animation *b, int samples)
{
    float ma = 0.0f, mb = 0.0f;
    CHECK(strcmp(amx_animation_name(a), amx_animation_name(b)) == 0);
    CHECK(amx_animation_min_end_time(a, &ma) == amx_animation_min_end_time(b, &mb));
    CHECK(ff_same_floats(ma, mb));
    CHECK(ff_same_floats(amx_animation_begin(a), amx_animation_begin(b)));
    CHECK(ff_same_floats(amx_animation_end(a), amx_animation_end(b)));
    CHECK(amx_animation_loops(a) == amx_animation_loops(b));
    CHECK_EQ_INT(amx_animation_track_count(a), amx_animation_track_count(b));
    uint32_t n = amx_animation_track_count(a) < amx_animation_track_count(b) ? amx_animation_track_count(a)
                                                                            : amx_animation_track_count(b);
    for (uint32_t i = 0; i < n; i++) {
        CHECK(strcmp(amx_animation_track_name(a, i), amx_animation_track_name(b, i)) == 0);
        ff_check_track_desc(amx_animation_track(a, i), amx_animation_track(b, i));
        if (samples > 0)
            ff_check_track_samples(amx_animation_track(a, i), amx_animation_track(b, i), samples);
    }
}

static inline void ff_check_set(const amx_animation_set *a, const amx_animation_set *b, int samples)
{
    CHECK_EQ_INT(amx_animation_set_animation_count(a), amx_animation_set_animation_count(b));
    CHECK_EQ_INT(amx_animation_set_template_count(a), amx_animation_set_template_count(b));
    CHECK_EQ_INT(amx_animation_set_channel_count(a), amx_animation_set_channel_count(b));
    for (uint32_t c = 0; c < amx_animation_set_channel_count(a) && c < amx_animation_set_channel_count(b); c++) {
        CHECK(strcmp(amx_animation_set_channel_name(a, c), amx_animation_set_channel_name(b, c)) == 0);
        CHECK_EQ_INT(amx_animation_set_channel_type(a, c), amx_animation_set_channel_type(b, c));
    }
    for (uint32_t i = 0; i < amx_animation_set_animation_count(a) && i < amx_animation_set_animation_count(b); i++)
        ff_check_animation(amx_animation_set_animation(a, i), amx_animation_set_animation(b, i), samples);
    for (uint32_t i = 0; i < amx_animation_set_template_count(a) && i < amx_animation_set_template_count(b); i++) {
        const amx_weight_template *ta = amx_animation_set_template(a, i), *tb = amx_animation_set_template(b, i);
        CHECK(strcmp(amx_weight_template_name(ta), amx_weight_template_name(tb)) == 0);
        CHECK_EQ_INT(amx_weight_template_count(ta), amx_weight_template_count(tb));
        for (uint32_t e = 0; e < amx_weight_template_count(ta) && e < amx_weight_template_count(tb); e++) {
            CHECK(strcmp(amx_weight_template_channel(ta, e), amx_weight_template_channel(tb, e)) == 0);
            CHECK(ff_same_floats(amx_weight_template_weight(ta, e), amx_weight_template_weight(tb, e)));
        }
    }
}

static inline void ff_check_skeleton(const amx_skeleton *a, const amx_skeleton *b)
{
    CHECK_EQ_INT(amx_skeleton_bone_count(a), amx_skeleton_bone_count(b));
    for (uint32_t i = 0; i < amx_skeleton_bone_count(a) && i < amx_skeleton_bone_count(b); i++) {
        amx_bone_desc x, y;
        amx_skeleton_bone(a, i, &x);
        amx_skeleton_bone(b, i, &y);
        CHECK(strcmp(x.name, y.name) == 0);
        CHECK_EQ_INT(x.parent, y.parent);
        CHECK(memcmp(&x.pos, &y.pos, sizeof x.pos) == 0 && memcmp(&x.rot, &y.rot, sizeof x.rot) == 0);
        CHECK(memcmp(&x.scale, &y.scale, sizeof x.scale) == 0 && memcmp(&x.pivot, &y.pivot, sizeof x.pivot) == 0);
        CHECK(memcmp(x.inverse_bind, y.inverse_bind, sizeof *x.inverse_bind) == 0);
        CHECK(ff_same_floats(x.lod_distance, y.lod_distance) && x.no_inherit_scale == y.no_inherit_scale);
        for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
            amx_value va, vb;
            amx_track_eval(amx_skeleton_default_track(a, i, (amx_transform_value)v), 0.0f, NULL, &va);
            amx_track_eval(amx_skeleton_default_track(b, i, (amx_transform_value)v), 0.0f, NULL, &vb);
            CHECK(ff_values_identical(&va, &vb));
        }
    }
}

/* a and b hold the same data, bit for bit; samples > 0 also compares evaluation. */
static inline void ff_check_assets(const amx_asset *a, const amx_asset *b, int samples)
{
    ff_check_set(amx_asset_animation_set(a), amx_asset_animation_set(b), samples);
    CHECK_EQ_INT(amx_asset_skeleton_count(a), amx_asset_skeleton_count(b));
    for (uint32_t i = 0; i < amx_asset_skeleton_count(a) && i < amx_asset_skeleton_count(b); i++) {
        CHECK(strcmp(amx_asset_skeleton_name(a, i), amx_asset_skeleton_name(b, i)) == 0);
        ff_check_skeleton(amx_asset_skeleton(a, i), amx_asset_skeleton(b, i));
    }
}

static inline bool ff_same_buffers(const amx_buffer *a, const amx_buffer *b)
{
    return a->size == b->size && memcmp(a->data, b->data, a->size) == 0;
}

#endif /* AMX_FORMAT_FIXTURES_H */
