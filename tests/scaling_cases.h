/* scaling_cases.h - hostile-size inputs for the "linear costs" checks (issue
 * 14), shared by tests/test_scaling.c and bench/bench_load.c --scaling.
 *
 * Each case builds, in memory, a file of size n along one dimension (n
 * animations, n skeletons, an n-deep hierarchy, ...), then runs it: loads it
 * with the reader of its format and checks the result's counts and names
 * against values computed here from n (not from the library). A quadratic
 * reader or builder shows as minutes at the test's sizes.
 *
 * Plain C11 + the public API; no test harness (the benchmark uses it too). */
#ifndef AMX_SCALING_CASES_H
#define AMX_SCALING_CASES_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/json_format.h"

/* ---- a growing byte string ---- */

typedef struct scale_text {
    char *data;
    size_t size, capacity;
    bool failed;
} scale_text;

#if defined(__GNUC__) || defined(__clang__)
static inline void scale_printf(scale_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#endif
static inline void scale_printf(scale_text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = t->capacity - t->size;
        int n = t->data ? vsnprintf(t->data + t->size, room, fmt, ap) : -2;
        va_end(ap);
        if (n >= 0 && (size_t)n < room) {
            t->size += (size_t)n;
            return;
        }
        if (n == -1) {
            t->failed = true;
            return;
        }
        size_t cap = t->capacity ? t->capacity * 2 : 1u << 16;
        while (n >= 0 && cap - t->size <= (size_t)n)
            cap *= 2;
        char *grown = (char *)realloc(t->data, cap);
        if (!grown) {
            t->failed = true;
            return;
        }
        t->data = grown;
        t->capacity = cap;
    }
}

/* ---- the inputs ---- */

typedef enum scale_format { SCALE_AMX, SCALE_JSON, SCALE_GLTF, SCALE_BVH } scale_format;

typedef struct scale_input {
    unsigned char *data; /* malloc'd */
    size_t size;
    scale_format format;
} scale_input;

static inline void scale_input_free(scale_input *in)
{
    free(in->data);
    memset(in, 0, sizeof *in);
}

static inline bool scale_from_text(scale_text *t, scale_format format, scale_input *out)
{
    if (t->failed) {
        free(t->data);
        return false;
    }
    out->data = (unsigned char *)t->data;
    out->size = t->size;
    out->format = format;
    return true;
}

/* Large enough limits for the readers with per-document caps (the defaults
 * refuse several of the sizes; the point here is the cost below a limit). */
static inline amx_result scale_load(const scale_input *in, amx_asset **out, amx_error *e)
{
    amx_bvh_options bvh = {AMX_SKELETON_MAX_BONES, 0};
    amx_gltf_options gltf;
    memset(&gltf, 0, sizeof gltf);
    gltf.max_nodes = 1u << 20;
    switch (in->format) {
    case SCALE_AMX:
        return amx_asset_load_binary(in->data, in->size, NULL, out, e);
    case SCALE_JSON:
        return amx_asset_load_json((const char *)in->data, in->size, NULL, out, e);
    case SCALE_GLTF:
        return amx_gltf_load(in->data, in->size, &gltf, NULL, out, e);
    case SCALE_BVH:
        return amx_bvh_load(in->data, in->size, "scale", &bvh, NULL, out, e);
    }
    return AMX_ERR_INVALID_ARGUMENT;
}

/* ---- assets built through the API, saved as .amx or JSON ---- */

/* A 2-key LINEAR vec3 track: 0 at t 0, (1, 2, 3) at t 1 + shift. */
static inline amx_track *scale_track(float shift)
{
    const float times[2] = {0.0f, 1.0f + shift};
    static const amx_vec3 values[2] = {{0.0f, 0.0f, 0.0f}, {1.0f, 2.0f, 3.0f}};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_VEC3;
    d.key_count = 2;
    d.times = times;
    d.values.v3 = values;
    amx_track *t = NULL;
    return amx_track_create(&d, NULL, &t, NULL) == AMX_OK ? t : NULL;
}

/* What an API-built asset holds: anims x tracks, skeletons x bones (a chain
 * when chain, else all roots). Names: "anim<i>", "bone<j>.pos",
 * "skel<k>", "bone<j>". Track j ends at 1 + j / 2^16 when distinct_times
 * (each needs its own glTF input accessor), else at 1. */
typedef struct scale_shape {
    uint32_t anims, tracks, skeletons, bones;
    bool chain, distinct_times;
} scale_shape;

/* n names "<prefix><i><suffix>" in one block (*ptrs: malloc'd pointers to them). */
static inline char *scale_names(uint32_t n, const char *prefix, const char *suffix, const char ***ptrs)
{
    char *names = (char *)malloc((size_t)n * 24 + 1);
    *ptrs = (const char **)malloc(((size_t)n + 1) * sizeof **ptrs);
    for (uint32_t i = 0; names && *ptrs && i < n; i++) {
        snprintf(names + (size_t)i * 24, 24, "%s%u%s", prefix, i, suffix);
        (*ptrs)[i] = names + (size_t)i * 24;
    }
    return names;
}

static inline amx_animation *scale_animation(uint32_t index, uint32_t tracks, const char *const *track_names,
                                             bool distinct_times)
{
    char name[24];
    snprintf(name, sizeof name, "anim%u", index);
    amx_track **list = (amx_track **)malloc(((size_t)tracks + 1) * sizeof *list);
    for (uint32_t t = 0; list && t < tracks; t++)
        list[t] = scale_track(distinct_times ? (float)t / 65536.0f : 0.0f);
    amx_animation_desc d = {name, track_names, list, tracks, false, 0.0f};
    amx_animation *a = NULL;
    if (amx_animation_create(&d, NULL, &a, NULL) != AMX_OK)
        a = NULL;
    free(list);
    return a;
}

static inline amx_skeleton *scale_skeleton(uint32_t bones, bool chain, const char *const *bone_names)
{
    amx_bone_desc *b = (amx_bone_desc *)calloc(bones, sizeof *b);
    for (uint32_t i = 0; b && i < bones; i++) {
        b[i].name = bone_names[i];
        b[i].parent = chain ? (int32_t)i - 1 : -1;
        b[i].pos = amx_vec3_make(0.0f, 0.01f, 0.0f);
        b[i].rot = amx_quat_identity();
    }
    amx_skeleton *s = NULL;
    if (!b || amx_skeleton_create(b, bones, NULL, &s, NULL) != AMX_OK)
        s = NULL;
    free(b);
    return s;
}

static inline amx_asset *scale_asset(const scale_shape *sh)
{
    const char **track_names = NULL, **bone_names = NULL, **skel_names = NULL;
    char *tn = scale_names(sh->tracks, "bone", ".pos", &track_names);
    char *bn = scale_names(sh->bones, "bone", "", &bone_names);
    char *sn = scale_names(sh->skeletons, "skel", "", &skel_names);
    amx_animation **anims = (amx_animation **)calloc((size_t)sh->anims + 1, sizeof *anims);
    amx_skeleton **skels = (amx_skeleton **)calloc((size_t)sh->skeletons + 1, sizeof *skels);
    amx_asset *asset = NULL;
    bool ok = tn && bn && sn && anims && skels;
    for (uint32_t a = 0; ok && a < sh->anims; a++)
        ok = (anims[a] = scale_animation(a, sh->tracks, track_names, sh->distinct_times)) != NULL;
    for (uint32_t s = 0; ok && s < sh->skeletons; s++)
        ok = (skels[s] = scale_skeleton(sh->bones, sh->chain, bone_names)) != NULL;
    amx_animation_set_desc sd = {anims, sh->anims, NULL, 0};
    amx_animation_set *set = NULL;
    ok = ok && amx_animation_set_create(&sd, NULL, &set, NULL) == AMX_OK;
    amx_asset_desc ad = {set, skels, skel_names, sh->skeletons};
    ok = ok && amx_asset_create(&ad, NULL, &asset, NULL) == AMX_OK;
    if (!ok) {
        if (set)
            amx_animation_set_free(set);
        else
            for (uint32_t a = 0; anims && a < sh->anims; a++)
                amx_animation_free(anims[a]);
        for (uint32_t s = 0; skels && s < sh->skeletons; s++)
            amx_skeleton_free(skels[s]);
        asset = NULL;
    }
    free(tn), free(bn), free(sn), free(track_names), free(bone_names), free(skel_names), free(anims), free(skels);
    return asset;
}

static inline bool scale_saved(const scale_shape *sh, scale_format format, scale_input *out)
{
    amx_asset *asset = scale_asset(sh);
    amx_buffer b;
    bool ok = asset && (format == SCALE_AMX ? amx_asset_save_binary(asset, NULL, &b, NULL)
                                            : amx_asset_save_json(asset, NULL, &b, NULL)) == AMX_OK;
    amx_asset_free(asset);
    if (!ok)
        return false;
    out->data = (unsigned char *)malloc(b.size);
    if (out->data)
        memcpy(out->data, b.data, b.size);
    out->size = b.size;
    out->format = format;
    amx_buffer_free(&b);
    return out->data != NULL;
}

static inline amx_bone_desc scale_bone(const amx_skeleton *s, uint32_t b)
{
    amx_bone_desc d;
    amx_skeleton_bone(s, b, &d);
    return d;
}

/* NULL when the loaded asset has sh's counts and names (first, last and
 * middle of each list, every bone's parent), else what differs. */
static inline const char *scale_check_shape(const amx_asset *asset, const scale_shape *sh)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    char name[32];
    uint32_t index = 0;
    if (amx_animation_set_animation_count(set) != sh->anims)
        return "animation count";
    const uint32_t picks[3] = {0, sh->anims / 2, sh->anims - 1};
    for (int k = 0; sh->anims && k < 3; k++) {
        snprintf(name, sizeof name, "anim%u", picks[k]);
        if (amx_animation_set_find_animation(set, name, &index) != AMX_OK ||
            amx_animation_track_count(amx_animation_set_animation(set, index)) != sh->tracks)
            return "an animation's name or track count";
        const amx_animation *a = amx_animation_set_animation(set, index);
        snprintf(name, sizeof name, "bone%u.pos", sh->tracks - 1);
        if (sh->tracks && amx_animation_find_track(a, name, &index) != AMX_OK)
            return "a track name";
    }
    if (amx_asset_skeleton_count(asset) != sh->skeletons)
        return "skeleton count";
    for (uint32_t s = 0; s < sh->skeletons; s++) {
        const amx_skeleton *skel = amx_asset_skeleton(asset, s);
        snprintf(name, sizeof name, "skel%u", s);
        if (strcmp(amx_asset_skeleton_name(asset, s), name) != 0 || amx_skeleton_bone_count(skel) != sh->bones)
            return "a skeleton's name or bone count";
        for (uint32_t b = 0; b < sh->bones; b++)
            if (scale_bone(skel, b).parent != (sh->chain ? (int32_t)b - 1 : -1))
                return "a bone's parent";
        snprintf(name, sizeof name, "bone%u", sh->bones - 1);
        if (amx_skeleton_find_bone(skel, name, &index) != AMX_OK || index != sh->bones - 1)
            return "a bone name";
    }
    return NULL;
}

/* ---- glTF documents, written as text ---- */

/* Buffer 0, 32 bytes: times {0, 1} (float LE), then translations (0,0,0),
 * (1,2,3); views 0 and 1, accessors 0 (times) and 1 (translations). */
#define SCALE_GLTF_BUFFER0                                                                                       \
    "{\"byteLength\":32,\"uri\":\"data:application/octet-stream;base64,"                                          \
    "AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAQAAAQEA=\"}"
#define SCALE_GLTF_VIEWS01 "{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":24}"
#define SCALE_GLTF_ACCESSORS01                                                                                   \
    "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"       \
    "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}"

static inline void scale_gltf_head(scale_text *t)
{
    scale_printf(t, "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[%s],\"bufferViews\":[%s],\"accessors\":[%s]",
                 SCALE_GLTF_BUFFER0, SCALE_GLTF_VIEWS01, SCALE_GLTF_ACCESSORS01);
}

/* One buffer (a character for amx_gltf_write_onto has one): buffer 0's 32
 * bytes and a zero byte (44 base64 characters, no padding), then zeros up to
 * 36 + 8 x targets bytes (base64 "AAAA" = 3 zero bytes); view 2 (offset 36) and
 * accessor 2 the 2 x targets zero weights; mesh 0 with `targets` morph targets. */
static inline void scale_gltf_morph_head(scale_text *t, uint32_t targets)
{
    size_t weights = (size_t)targets * 8, total = 33 + (36 + weights - 33 + 2) / 3 * 3;
    scale_printf(t, "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":%zu,\"uri\":"
                    "\"data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAQAAAQEAA", total);
    for (size_t i = 33; i < total; i += 3)
        scale_printf(t, "AAAA");
    scale_printf(t, "\"}],\"bufferViews\":[%s,{\"buffer\":0,\"byteOffset\":36,\"byteLength\":%zu}]",
                 SCALE_GLTF_VIEWS01, weights);
    scale_printf(t, ",\"accessors\":[%s,{\"bufferView\":2,\"componentType\":5126,\"count\":%zu,\"type\":\"SCALAR\"}]",
                 SCALE_GLTF_ACCESSORS01, (size_t)targets * 2);
    scale_printf(t, ",\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[");
    for (uint32_t i = 0; i < targets; i++)
        scale_printf(t, "%s{}", i ? "," : "");
    scale_printf(t, "]}],\"weights\":[");
    for (uint32_t i = 0; i < targets; i++)
        scale_printf(t, "%s0", i ? "," : "");
    scale_printf(t, "]}]");
}

typedef enum scale_gltf_kind {
    GLTF_CHAIN,     /* n nodes, each the child of the previous; one skin of all; a channel on the last */
    GLTF_FLAT,      /* n root nodes, one animation with a channel on each */
    GLTF_SKINS,     /* n root nodes, n one-joint skins */
    GLTF_MORPHS,    /* one node with a mesh of n morph targets, one weights channel (n tracks) */
    GLTF_MORPH_NODES, /* n nodes sharing a mesh of 2 morph targets, a weights channel on each (2 n tracks) */
    GLTF_ANIMS,     /* one node, n animations of one channel */
    GLTF_SAME_NAME  /* n root nodes all named "same", a channel on each */
} scale_gltf_kind;

static inline void scale_gltf_nodes(scale_text *t, scale_gltf_kind kind, uint32_t n)
{
    uint32_t nodes = kind == GLTF_MORPHS || kind == GLTF_ANIMS ? 1 : n;
    scale_printf(t, ",\"nodes\":[");
    for (uint32_t i = 0; i < nodes; i++) {
        if (kind == GLTF_SAME_NAME)
            scale_printf(t, "%s{\"name\":\"same\"}", i ? "," : "");
        else if (kind == GLTF_MORPHS || kind == GLTF_MORPH_NODES)
            scale_printf(t, "%s{\"name\":\"n%u\",\"mesh\":0}", i ? "," : "", i);
        else if (kind == GLTF_CHAIN && i + 1 < nodes)
            scale_printf(t, "%s{\"name\":\"n%u\",\"children\":[%u]}", i ? "," : "", i, i + 1);
        else
            scale_printf(t, "%s{\"name\":\"n%u\"}", i ? "," : "", i);
    }
    scale_printf(t, "]");
}

static inline void scale_gltf_animations(scale_text *t, scale_gltf_kind kind, uint32_t n)
{
    const char *sampler = "\"samplers\":[{\"input\":0,\"output\":1}]";
    uint32_t anims = kind == GLTF_ANIMS ? n : kind == GLTF_SKINS ? 0 : 1;
    uint32_t channels = kind == GLTF_FLAT || kind == GLTF_SAME_NAME || kind == GLTF_MORPH_NODES ? n : 1;
    bool morphs = kind == GLTF_MORPHS || kind == GLTF_MORPH_NODES;
    scale_printf(t, ",\"animations\":[");
    for (uint32_t a = 0; a < anims; a++) {
        if (morphs)
            sampler = "\"samplers\":[{\"input\":0,\"output\":2}]";
        scale_printf(t, "%s{\"name\":\"a%u\",%s,\"channels\":[", a ? "," : "", a, sampler);
        for (uint32_t c = 0; c < channels; c++) {
            uint32_t node = kind == GLTF_CHAIN                                                   ? n - 1
                            : kind == GLTF_FLAT || kind == GLTF_SAME_NAME || kind == GLTF_MORPH_NODES ? c
                                                                                                   : 0;
            scale_printf(t, "%s{\"sampler\":0,\"target\":{\"node\":%u,\"path\":\"%s\"}}", c ? "," : "", node,
                         morphs ? "weights" : "translation");
        }
        scale_printf(t, "]}");
    }
    scale_printf(t, "]");
}

static inline bool scale_gltf(scale_gltf_kind kind, uint32_t n, scale_input *out)
{
    scale_text t = {0};
    if (kind == GLTF_MORPHS || kind == GLTF_MORPH_NODES)
        scale_gltf_morph_head(&t, kind == GLTF_MORPHS ? n : 2);
    else
        scale_gltf_head(&t);
    scale_gltf_nodes(&t, kind, n);
    if (kind == GLTF_CHAIN) {
        scale_printf(&t, ",\"skins\":[{\"name\":\"chain\",\"joints\":[");
        for (uint32_t i = 0; i < n; i++)
            scale_printf(&t, "%s%u", i ? "," : "", i);
        scale_printf(&t, "]}]");
    }
    if (kind == GLTF_SKINS) {
        scale_printf(&t, ",\"skins\":[");
        for (uint32_t i = 0; i < n; i++)
            scale_printf(&t, "%s{\"name\":\"s%u\",\"joints\":[%u]}", i ? "," : "", i, i);
        scale_printf(&t, "]");
    }
    scale_gltf_animations(&t, kind, n);
    scale_printf(&t, "}");
    return scale_from_text(&t, SCALE_GLTF, out);
}

/* Track `name` of a is there and at t 0.5 evaluates to (0.5, 1, 1.5) (a ".pos"
 * track) or 0 (a ".morph<i>" track: all weights are 0). */
static inline bool scale_track_ok(const amx_animation *a, const char *name)
{
    uint32_t index = 0;
    amx_value v;
    if (amx_animation_find_track(a, name, &index) != AMX_OK ||
        amx_track_eval(amx_animation_track(a, index), 0.5f, NULL, &v) != AMX_OK)
        return false;
    if (strstr(name, ".morph"))
        return v.type == AMX_TYPE_FLOAT && v.as.f == 0.0f;
    return v.type == AMX_TYPE_VEC3 && v.as.v3.x == 0.5f && v.as.v3.y == 1.0f && v.as.v3.z == 1.5f;
}

static inline const char *scale_check_gltf(const amx_asset *asset, scale_gltf_kind kind, uint32_t n)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t anims = kind == GLTF_ANIMS ? n : kind == GLTF_SKINS ? 0 : 1;
    uint32_t tracks = kind == GLTF_FLAT || kind == GLTF_SAME_NAME || kind == GLTF_MORPHS ? n
                      : kind == GLTF_MORPH_NODES                                          ? 2 * n
                                                                                          : 1;
    char name[32];
    if (amx_animation_set_animation_count(set) != anims)
        return "animation count";
    for (uint32_t a = 0; a < anims; a += anims > 3 ? anims / 3 : 1) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        snprintf(name, sizeof name, "a%u", a);
        if (strcmp(amx_animation_name(anim), name) != 0 || amx_animation_track_count(anim) != tracks)
            return "an animation's name or track count";
        uint32_t last = kind == GLTF_CHAIN ? n - 1 : kind == GLTF_FLAT ? n - 1 : 0;
        snprintf(name, sizeof name, "n%u.pos", last);
        if (kind == GLTF_SAME_NAME)
            snprintf(name, sizeof name, "same#%u.pos", n - 1);
        if (kind == GLTF_MORPHS)
            snprintf(name, sizeof name, "n0.morph%u", n - 1);
        if (kind == GLTF_MORPH_NODES)
            snprintf(name, sizeof name, "n%u.morph1", n - 1);
        if (!scale_track_ok(anim, name))
            return "a track's name or values";
    }
    uint32_t skeletons = kind == GLTF_SKINS ? n : kind == GLTF_CHAIN ? 1 : 0;
    if (amx_asset_skeleton_count(asset) != skeletons)
        return "skeleton count";
    for (uint32_t s = 0; s < skeletons; s++) {
        const amx_skeleton *skel = amx_asset_skeleton(asset, s);
        uint32_t bones = kind == GLTF_CHAIN ? n : 1;
        if (kind == GLTF_CHAIN)
            snprintf(name, sizeof name, "chain");
        else
            snprintf(name, sizeof name, "s%u", s);
        if (strcmp(amx_asset_skeleton_name(asset, s), name) != 0 || amx_skeleton_bone_count(skel) != bones)
            return "a skeleton's name or bone count";
        for (uint32_t b = 0; b < bones; b++) {
            snprintf(name, sizeof name, "n%u", kind == GLTF_CHAIN ? b : s);
            amx_bone_desc bone = scale_bone(skel, b);
            if (bone.parent != (int32_t)b - 1 || strcmp(bone.name, name) != 0)
                return "a bone's name or parent";
        }
    }
    return NULL;
}

/* ---- BVH: n joints, flat (all children of the root) or a chain ---- */

static inline bool scale_bvh(uint32_t n, bool chain, scale_input *out)
{
    scale_text t = {0};
    scale_printf(&t, "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
                     "Zrotation Xrotation Yrotation\n");
    for (uint32_t i = 1; i < n; i++) {
        scale_printf(&t, "JOINT j%u\n{\n OFFSET 0 1 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n", i);
        if (!chain)
            scale_printf(&t, "}\n");
    }
    scale_printf(&t, "End Site\n{\n OFFSET 0 1 0\n}\n");
    for (uint32_t i = chain ? 0 : n - 1; i < n; i++)
        scale_printf(&t, "}\n");
    scale_printf(&t, "MOTION\nFrames: 2\nFrame Time: 0.5\n");
    for (int f = 0; f < 2; f++) {
        scale_printf(&t, "0 %d 0 0 0 0", f);
        for (uint32_t i = 1; i < n; i++)
            scale_printf(&t, " 0 0 0");
        scale_printf(&t, "\n");
    }
    return scale_from_text(&t, SCALE_BVH, out);
}

static inline const char *scale_check_bvh(const amx_asset *asset, uint32_t n, bool chain)
{
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    char name[32];
    if (amx_asset_skeleton_count(asset) != 1 || amx_skeleton_bone_count(skel) != n)
        return "skeleton or bone count";
    for (uint32_t b = 0; b < n; b++) {
        snprintf(name, sizeof name, "j%u", b);
        int32_t parent = b == 0 ? -1 : chain ? (int32_t)b - 1 : 0;
        amx_bone_desc bone = scale_bone(skel, b);
        if (bone.parent != parent || strcmp(bone.name, name) != 0)
            return "a bone's name or parent";
    }
    const amx_animation_set *set = amx_asset_animation_set(asset);
    if (amx_animation_set_animation_count(set) != 1)
        return "animation count";
    snprintf(name, sizeof name, "j%u.rotquat", n - 1);
    uint32_t index = 0;
    if (amx_animation_find_track(amx_animation_set_animation(set, 0), name, &index) != AMX_OK)
        return "a track name";
    return NULL;
}

/* ---- a chain of bone masks (animix mix --mask B1@0 --mask B2@0 ...) ---- */

/* On an n-bone chain, SCALE_MASKS subtree masks (inside 1, outside 0) at bones
 * k n / SCALE_MASKS multiplied, as the CLI combines them: weight 1 on the
 * bones from the deepest mask's root down, 0 above. */
#define SCALE_MASKS 4

static inline const char *scale_masks(const amx_asset *asset, uint32_t n)
{
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    amx_weight_template *mask = NULL;
    const char *problem = NULL;
    char bone[32];
    for (uint32_t k = 0; k < SCALE_MASKS && !problem; k++) {
        amx_weight_template *one = NULL, *combined = NULL;
        snprintf(bone, sizeof bone, "bone%u", k * (n / SCALE_MASKS));
        if (amx_weight_template_from_subtree(skel, "mask", "", bone, 1.0f, 0.0f, 0, NULL, &one, NULL) != AMX_OK)
            problem = "a subtree mask";
        else if (!mask)
            mask = one;
        else if (amx_weight_template_combine(mask, one, AMX_TEMPLATE_OP_MULTIPLY, "mask", NULL, &combined, NULL) !=
                 AMX_OK)
            problem = "combining masks";
        if (mask && one != mask) {
            amx_weight_template_free(one);
            amx_weight_template_free(mask);
            mask = combined;
        }
    }
    float *w = (float *)malloc((size_t)n * sizeof *w);
    if (!problem && (!mask || !w || amx_weight_template_bone_weights(mask, false, skel, "", w, n, NULL) != AMX_OK))
        problem = "the per-bone weights";
    uint32_t deepest = (SCALE_MASKS - 1) * (n / SCALE_MASKS);
    for (uint32_t b = 0; b < n && !problem; b++)
        if (w[b] != (b >= deepest ? 1.0f : 0.0f))
            problem = "a bone's mask weight";
    free(w);
    amx_weight_template_free(mask);
    return problem;
}

/* ---- the catalogue ---- */

typedef struct scale_case {
    const char *dimension;
    bool (*build)(uint32_t n, scale_input *out);
    const char *(*check)(const amx_asset *asset, const scale_input *in, uint32_t n);
    uint32_t bench_n; /* the benchmark times n and 10 n */
    uint32_t test_n;  /* quadratic would take minutes there */
} scale_case;

#define SCALE_SHAPE_CASE(fn, fmt, ...)                                                                           \
    static inline scale_shape fn##_shape(uint32_t n)                                                             \
    {                                                                                                            \
        scale_shape s = __VA_ARGS__;                                                                             \
        return s;                                                                                                \
    }                                                                                                            \
    static inline bool fn##_build(uint32_t n, scale_input *out)                                                  \
    {                                                                                                            \
        scale_shape s = fn##_shape(n);                                                                           \
        return scale_saved(&s, fmt, out);                                                                        \
    }                                                                                                            \
    static inline const char *fn##_check(const amx_asset *a, const scale_input *in, uint32_t n)                  \
    {                                                                                                            \
        scale_shape s = fn##_shape(n);                                                                           \
        (void)in;                                                                                                \
        return scale_check_shape(a, &s);                                                                         \
    }

SCALE_SHAPE_CASE(amx_anims, SCALE_AMX, {n, 1, 1, 1, false, false})
SCALE_SHAPE_CASE(amx_tracks, SCALE_AMX, {1, n, 1, 1, false, false})
SCALE_SHAPE_CASE(amx_skels, SCALE_AMX, {1, 1, n, 1, false, false})
SCALE_SHAPE_CASE(amx_depth, SCALE_AMX, {1, 1, 1, n, true, false})
SCALE_SHAPE_CASE(amx_flat, SCALE_AMX, {1, 1, 1, n, false, false})
SCALE_SHAPE_CASE(json_anims, SCALE_JSON, {n, 1, 1, 1, false, false})
SCALE_SHAPE_CASE(json_tracks, SCALE_JSON, {1, n, 1, 1, false, false})
SCALE_SHAPE_CASE(json_skels, SCALE_JSON, {1, 1, n, 1, false, false})
SCALE_SHAPE_CASE(json_depth, SCALE_JSON, {1, 1, 1, n, true, false})
SCALE_SHAPE_CASE(write_bones, SCALE_AMX, {1, n, 1, n, true, true})

#define SCALE_GLTF_CASE(fn, kind)                                                                                \
    static inline bool fn##_build(uint32_t n, scale_input *out) { return scale_gltf(kind, n, out); }            \
    static inline const char *fn##_check(const amx_asset *a, const scale_input *in, uint32_t n)                  \
    {                                                                                                            \
        (void)in;                                                                                                \
        return scale_check_gltf(a, kind, n);                                                                     \
    }

SCALE_GLTF_CASE(gltf_depth, GLTF_CHAIN)
SCALE_GLTF_CASE(gltf_flat, GLTF_FLAT)
SCALE_GLTF_CASE(gltf_skins, GLTF_SKINS)
SCALE_GLTF_CASE(gltf_morphs, GLTF_MORPHS)
SCALE_GLTF_CASE(gltf_morph_nodes, GLTF_MORPH_NODES)
SCALE_GLTF_CASE(gltf_anims, GLTF_ANIMS)
SCALE_GLTF_CASE(gltf_names, GLTF_SAME_NAME)

static inline bool bvh_flat_build(uint32_t n, scale_input *out) { return scale_bvh(n, false, out); }
static inline const char *bvh_flat_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    (void)in;
    return scale_check_bvh(a, n, false);
}
static inline bool bvh_depth_build(uint32_t n, scale_input *out) { return scale_bvh(n, true, out); }
static inline const char *bvh_depth_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    (void)in;
    return scale_check_bvh(a, n, true);
}

/* The asset written as GLB (a node per bone, a channel and an input per
 * track), then read back: the same bones and tracks. */
static inline const char *write_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    const char *problem = write_bones_check(a, in, n);
    amx_gltf_write_options opt;
    memset(&opt, 0, sizeof opt);
    opt.binary = true;
    amx_gltf_write_report report;
    amx_buffer glb;
    if (problem)
        return problem;
    if (amx_gltf_write(a, &opt, NULL, &glb, NULL, &report, NULL) != AMX_OK)
        return "writing glTF";
    if (report.nodes != n || report.skins != 1 || report.channels != n || report.exact_channels != n)
        problem = "the write report's counts";
    amx_asset *back = NULL;
    if (!problem && amx_gltf_load(glb.data, glb.size, NULL, NULL, &back, NULL) != AMX_OK)
        problem = "reading the written glTF back";
    if (!problem && (amx_asset_skeleton_count(back) != 1 || amx_skeleton_bone_count(amx_asset_skeleton(back, 0)) != n ||
                     amx_animation_track_count(amx_animation_set_animation(amx_asset_animation_set(back), 0)) != n))
        problem = "the written glTF's bones or tracks";
    amx_asset_free(back);
    amx_buffer_free(&glb);
    return problem;
}

/* The asset (an n-bone chain) written as BVH, then read back: n joints, each
 * the child of the previous; the text at most 1000 bytes a joint (indentation
 * capped: a tab per level would make it grow with the square of the depth). */
static inline const char *bvh_write_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    const char *problem = amx_depth_check(a, in, n);
    amx_bvh_write_report report;
    amx_buffer text;
    if (problem)
        return problem;
    if (amx_bvh_write(a, NULL, NULL, &text, &report, NULL) != AMX_OK)
        return "writing BVH";
    if (report.joints != n || text.size > (size_t)n * 1000u)
        problem = "the BVH's joint count or size";
    amx_bvh_options opt = {AMX_SKELETON_MAX_BONES, 0};
    amx_asset *back = NULL;
    if (!problem && amx_bvh_load(text.data, text.size, "back", &opt, NULL, &back, NULL) != AMX_OK)
        problem = "reading the written BVH back";
    const amx_skeleton *skel = back ? amx_asset_skeleton(back, 0) : NULL;
    if (!problem && amx_skeleton_bone_count(skel) != n)
        problem = "the written BVH's joint count";
    for (uint32_t b = 0; !problem && b < n; b++)
        if (amx_skeleton_bone_parent(skel, b) != (int32_t)b - 1)
            problem = "a written joint's parent";
    amx_asset_free(back);
    amx_buffer_free(&text);
    return problem;
}

/* The loaded animation written back onto the file it came from (the
 * character): one weights channel per animated node, key for key. */
static inline const char *onto_check(const amx_asset *a, const scale_input *in, uint32_t n, scale_gltf_kind kind)
{
    const char *problem = scale_check_gltf(a, kind, n);
    amx_gltf_write_report report;
    amx_buffer glb;
    if (problem)
        return problem;
    if (amx_gltf_write_onto(a, in->data, in->size, NULL, NULL, &glb, &report, NULL) != AMX_OK)
        return "writing onto the character";
    uint32_t channels = kind == GLTF_MORPH_NODES ? n : 1;
    if (report.channels != channels || report.exact_channels != channels)
        problem = "the onto write report's counts";
    amx_buffer_free(&glb);
    return problem;
}

static inline const char *onto_morphs_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    return onto_check(a, in, n, GLTF_MORPHS);
}

static inline const char *onto_morph_nodes_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    return onto_check(a, in, n, GLTF_MORPH_NODES);
}

static inline const char *masks_check(const amx_asset *a, const scale_input *in, uint32_t n)
{
    const char *problem = amx_depth_check(a, in, n);
    return problem ? problem : scale_masks(a, n);
}

/* Sizes: 10 x bench_n and test_n stay within the readers' limits (65 535
 * bones per skeleton, 2^20 tracks per animation; glTF nodes: scale_load
 * lifts max_nodes to 2^20). At test_n the quadratic code these cases caught
 * took 15 s to minutes; the linear code takes well under a second. */
static const scale_case scale_cases[] = {
    {"amx animations", amx_anims_build, amx_anims_check, 10000, 100000},
    {"amx tracks/animation", amx_tracks_build, amx_tracks_check, 10000, 100000},
    {"amx skeletons", amx_skels_build, amx_skels_check, 10000, 100000},
    {"amx hierarchy depth", amx_depth_build, amx_depth_check, 6000, 65000},
    {"amx flat bones", amx_flat_build, amx_flat_check, 6000, 65000},
    {"json animations", json_anims_build, json_anims_check, 10000, 100000},
    {"json tracks/animation", json_tracks_build, json_tracks_check, 10000, 100000},
    {"json skeletons", json_skels_build, json_skels_check, 10000, 100000},
    {"json hierarchy depth", json_depth_build, json_depth_check, 6000, 65000},
    {"gltf node depth", gltf_depth_build, gltf_depth_check, 6000, 65000},
    {"gltf flat nodes", gltf_flat_build, gltf_flat_check, 6000, 65000},
    {"gltf skins", gltf_skins_build, gltf_skins_check, 6000, 150000},
    {"gltf morph tracks/node", gltf_morphs_build, gltf_morphs_check, 10000, 100000},
    {"gltf animations", gltf_anims_build, gltf_anims_check, 6000, 60000},
    {"gltf same names", gltf_names_build, gltf_names_check, 6000, 65000},
    {"bvh joints (flat)", bvh_flat_build, bvh_flat_check, 6000, 65000},
    {"bvh depth", bvh_depth_build, bvh_depth_check, 6000, 65000},
    {"masks chain (4)", amx_depth_build, masks_check, 6000, 65000},
    {"gltf write bones+tracks", write_bones_build, write_check, 6000, 40000},
    {"gltf morph nodes", gltf_morph_nodes_build, gltf_morph_nodes_check, 6000, 65000},
    {"gltf onto, morph targets", gltf_morphs_build, onto_morphs_check, 10000, 100000},
    {"gltf onto, morph nodes", gltf_morph_nodes_build, onto_morph_nodes_check, 6000, 65000},
    {"bvh write depth", amx_depth_build, bvh_write_check, 6000, 65000},
};

#define SCALE_CASE_COUNT (sizeof scale_cases / sizeof scale_cases[0])

/* Loads in and checks it: NULL when right, else what went wrong (the
 * reader's message in msg[size]). */
static inline const char *scale_run(const scale_case *c, const scale_input *in, uint32_t n, char *msg, size_t size)
{
    amx_asset *asset = NULL;
    amx_error e = {AMX_OK, ""};
    amx_result r = scale_load(in, &asset, &e);
    if (r != AMX_OK) {
        snprintf(msg, size, "%s: %s", amx_result_name(r), e.message);
        return msg;
    }
    const char *problem = c->check(asset, in, n);
    amx_asset_free(asset);
    return problem;
}

#endif /* AMX_SCALING_CASES_H */
