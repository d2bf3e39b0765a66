/* The glTF writer (gltf.h, "writing"): every real file of ../shared/data
 * (glTF, GLB, BVH, and with Assimp FBX and COLLADA) is written as .glb and
 * as .gltf + .bin; read back, every track is its source key for key (times,
 * values and tangents bit for bit, the sampler kind mapped back), the
 * skeletons keep their bones, rest poses and inverse binds bit for bit, and a
 * second write of what was read gives the same bytes. The outputs and, per
 * output, the values the source gives at its key times and between them
 * (<name>.expect.json) stay in AMX_GLTF_OUT for the independent readers run
 * by CTest after this test (tests/node: the Khronos validator, three.js's
 * GLTFLoader + AnimationMixer). Then the writer's rules on hand-made assets:
 * sampled tracks and their reported error, shifted animations, multi-root
 * skeletons, refusals, dropping, names, failures that leave no file. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/load.h"
#include "harness.h"

#ifndef AMX_GLTF_OUT
#define AMX_GLTF_OUT "gltf_write_out"
#endif

/* ---- helpers ---- */

static amx_asset *import(const char *path)
{
    amx_asset *asset = NULL;
    amx_error err = {0};
    amx_result r = amx_asset_load_file(path, NULL, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: %s", path, err.message);
    return r == AMX_OK ? asset : NULL;
}

static bool same_bits(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

/* Value dimension of a track glTF holds (vec3 3, quat 4), 0 for the others. */
static uint32_t gltf_dim(const char *name, const amx_track *t)
{
    const char *dot = strrchr(name, '.');
    if (!dot)
        return 0;
    amx_type type = amx_track_get_type(t);
    if ((strcmp(dot, ".pos") == 0 || strcmp(dot, ".scale") == 0) && type == AMX_TYPE_VEC3)
        return 3;
    return strcmp(dot, ".rotquat") == 0 && type == AMX_TYPE_QUAT ? 4u : 0u;
}

static const float *key_floats(const amx_track_desc *d, uint32_t k, uint32_t dim)
{
    return dim == 4 ? &d->values.q[k].x : dim == 3 ? &d->values.v3[k].x : &d->values.f[k];
}

/* The written track `got` is the source track `want` key for key: the
 * sampler kind glTF maps it to and back, times + shift, values, tangents. */
static bool same_keys(const amx_track *want, const amx_track *got, uint32_t dim, float shift)
{
    amx_track_desc a, b;
    amx_track_get_desc(want, &a);
    amx_track_get_desc(got, &b);
    if (a.kind == AMX_TRACK_KIND_DEFAULT) {
        float v[4];
        memcpy(v, dim == 4 ? &a.default_value.as.q.x : &a.default_value.as.v3.x, dim * sizeof(float));
        return b.key_count == 1 && b.kind == AMX_TRACK_KIND_LINEAR && same_bits(v, key_floats(&b, 0, dim), dim * 4u);
    }
    amx_track_kind kind = a.key_count == 1 && a.kind == AMX_TRACK_KIND_BEZIER ? AMX_TRACK_KIND_LINEAR : a.kind;
    if (b.kind != kind || b.key_count != a.key_count)
        return false;
    for (uint32_t k = 0; k < a.key_count; k++) {
        float t = a.times[k] + shift;
        if (!same_bits(&t, &b.times[k], 4) || !same_bits(key_floats(&a, k, dim), key_floats(&b, k, dim), dim * 4u))
            return false;
    }
    if (kind == AMX_TRACK_KIND_BEZIER)
        return same_bits(a.in_tangents, b.in_tangents, (size_t)a.key_count * dim * 4u) &&
               same_bits(a.out_tangents, b.out_tangents, (size_t)a.key_count * dim * 4u);
    return true;
}

/* Every track glTF holds of every animation of src is in back, key for key;
 * returns the number of tracks compared. */
static uint32_t check_tracks(const amx_asset *src, const amx_asset *back, const char *what)
{
    const amx_animation_set *ss = amx_asset_animation_set(src), *bs = amx_asset_animation_set(back);
    uint32_t compared = 0, differ = 0;
    for (uint32_t i = 0; i < amx_animation_set_animation_count(ss); i++) {
        const amx_animation *a = amx_animation_set_animation(ss, i);
        uint32_t j;
        bool any = false;
        for (uint32_t k = 0; k < amx_animation_track_count(a); k++)
            any = any || gltf_dim(amx_animation_track_name(a, k), amx_animation_track(a, k)) > 0;
        if (!any)
            continue;
        CHECK_RESULT(amx_animation_set_find_animation(bs, amx_animation_name(a), &j), AMX_OK);
        const amx_animation *b = amx_animation_set_animation(bs, j);
        float shift = amx_animation_begin(a) < 0.0f ? -amx_animation_begin(a) : 0.0f;
        for (uint32_t k = 0; k < amx_animation_track_count(a); k++) {
            const char *name = amx_animation_track_name(a, k);
            uint32_t dim = gltf_dim(name, amx_animation_track(a, k)), index;
            if (dim == 0)
                continue;
            compared++;
            if (amx_animation_find_track(b, name, &index) != AMX_OK ||
                !same_keys(amx_animation_track(a, k), amx_animation_track(b, index), dim, shift)) {
                if (differ++ < 3)
                    printf("    %s: animation '%s' track '%s' not key for key\n", what, amx_animation_name(a), name);
            }
        }
    }
    CHECK_MSG(differ == 0, "%s: %u of %u tracks differ", what, differ, compared);
    return compared;
}

/* Skeletons: same names, bones, parents, rest poses and inverse binds. */
static void check_skeletons(const amx_asset *src, const amx_asset *back, const char *what)
{
    CHECK_EQ_INT(amx_asset_skeleton_count(back), amx_asset_skeleton_count(src));
    for (uint32_t s = 0; s < amx_asset_skeleton_count(src) && s < amx_asset_skeleton_count(back); s++) {
        const amx_skeleton *a = amx_asset_skeleton(src, s), *b = amx_asset_skeleton(back, s);
        CHECK_MSG(strcmp(amx_asset_skeleton_name(src, s), amx_asset_skeleton_name(back, s)) == 0, "%s: skeleton %u",
                  what, s);
        CHECK_EQ_INT(amx_skeleton_bone_count(b), amx_skeleton_bone_count(a));
        uint32_t differ = 0;
        for (uint32_t i = 0; i < amx_skeleton_bone_count(a) && i < amx_skeleton_bone_count(b); i++) {
            amx_bone_desc x, y;
            amx_skeleton_bone(a, i, &x);
            amx_skeleton_bone(b, i, &y);
            bool parents = (x.parent < 0 && y.parent < 0) ||
                           (x.parent >= 0 && y.parent >= 0 &&
                            strcmp(amx_skeleton_bone_name(a, (uint32_t)x.parent),
                                   amx_skeleton_bone_name(b, (uint32_t)y.parent)) == 0);
            differ += strcmp(x.name, y.name) != 0 || !parents || !same_bits(&x.pos, &y.pos, sizeof x.pos) ||
                      !same_bits(&x.rot, &y.rot, sizeof x.rot) || !same_bits(&x.scale, &y.scale, sizeof x.scale) ||
                      !same_bits(x.inverse_bind, y.inverse_bind, sizeof *x.inverse_bind);
        }
        CHECK_MSG(differ == 0, "%s: skeleton %u: %u bones differ", what, s, differ);
    }
}

static amx_asset *load_memory(const amx_buffer *b, const char *what)
{
    amx_asset *asset = NULL;
    amx_error err = {0};
    amx_result r = amx_gltf_load(b->data, b->size, NULL, NULL, &asset, &err);
    CHECK_MSG(r == AMX_OK, "%s: reading the output back: %s", what, err.message);
    return asset;
}

static amx_result write_glb(const amx_asset *asset, amx_buffer *out, amx_gltf_write_report *rep)
{
    amx_gltf_write_options o = {0};
    o.binary = true;
    o.drop_unsupported = true;
    amx_error err = {0};
    amx_result r = amx_gltf_write(asset, &o, NULL, out, NULL, rep, &err);
    CHECK_MSG(r == AMX_OK, "write: %s", err.message);
    return r;
}

/* ---- expectations for the readers in tests/node ---- */

static int compare_floats(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Up to 24 of the animation's key times (all tracks, spread evenly) and the
 * midpoints between them, in glTF time (+ shift), into times (>= 47). */
static uint32_t check_times(const amx_animation *a, float shift, float *times)
{
    uint32_t total = 0;
    for (uint32_t k = 0; k < amx_animation_track_count(a); k++)
        total += amx_track_key_count(amx_animation_track(a, k));
    float *keys = (float *)malloc((total + 1u) * sizeof(float));
    uint32_t n = 0;
    for (uint32_t k = 0; keys && k < amx_animation_track_count(a); k++) {
        const amx_track *t = amx_animation_track(a, k);
        for (uint32_t i = 0; i < amx_track_key_count(t); i++)
            keys[n++] = amx_track_key_time(t, i);
    }
    if (!keys || n == 0) {
        free(keys);
        times[0] = 0.0f;
        return 1;
    }
    qsort(keys, n, sizeof(float), compare_floats);
    uint32_t unique = 1;
    for (uint32_t i = 1; i < n; i++)
        if (keys[i] != keys[unique - 1])
            keys[unique++] = keys[i];
    uint32_t chosen = unique < 24u ? unique : 24u, out = 0;
    for (uint32_t c = 0; c < chosen; c++) {
        float t = keys[chosen == 1 ? 0 : (size_t)c * (unique - 1u) / (chosen - 1u)] + shift;
        if (c > 0) {
            times[out] = 0.5f * (times[out - 1] + t);
            out++;
        }
        times[out++] = t;
    }
    free(keys);
    return out;
}

static void print_value(FILE *f, const amx_value *v, uint32_t dim)
{
    const float *x = dim == 4 ? &v->as.q.x : &v->as.v3.x;
    fprintf(f, "[%.9g,%.9g,%.9g", (double)x[0], (double)x[1], (double)x[2]);
    if (dim == 4)
        fprintf(f, ",%.9g", (double)x[3]);
    fputc(']', f);
}

/* The node part of a track name, JSON-escaped for names of plain characters only. */
static void print_node(FILE *f, const char *track)
{
    const char *dot = strrchr(track, '.');
    fputc('"', f);
    for (const char *c = track; c < dot; c++) {
        if (*c == '"' || *c == '\\')
            fputc('\\', f);
        if ((unsigned char)*c < 0x20)
            fprintf(f, "\\u%04x", (unsigned)(unsigned char)*c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

static const char *path_of(const char *track)
{
    const char *dot = strrchr(track, '.');
    return strcmp(dot, ".pos") == 0 ? "translation" : strcmp(dot, ".rotquat") == 0 ? "rotation" : "scale";
}

/* <out>.expect.json: per written animation, times and per exact track the
 * source's values there (what any glTF reader must give within 1e-6). */
static void write_expectations(const amx_asset *src, const char *out_name, const char *json_path)
{
    FILE *f = fopen(json_path, "w");
    CHECK_MSG(f != NULL, "%s: %s", json_path, strerror(errno));
    if (!f)
        return;
    fprintf(f, "{\"file\":\"%s\",\"animations\":[", out_name);
    const amx_animation_set *set = amx_asset_animation_set(src);
    bool first_anim = true;
    for (uint32_t i = 0; i < amx_animation_set_animation_count(set); i++) {
        const amx_animation *a = amx_animation_set_animation(set, i);
        float shift = amx_animation_begin(a) < 0.0f ? -amx_animation_begin(a) : 0.0f, times[64];
        uint32_t n = check_times(a, shift, times);
        bool first_track = true;
        for (uint32_t k = 0; k < amx_animation_track_count(a); k++) {
            const char *name = amx_animation_track_name(a, k);
            const amx_track *t = amx_animation_track(a, k);
            uint32_t dim = gltf_dim(name, t);
            amx_track_kind kind = amx_track_get_kind(t);
            if (dim == 0 || kind == AMX_TRACK_KIND_TCB)
                continue;
            if (first_track) {
                fprintf(f, "%s{\"name\":\"%s\",\"times\":[", first_anim ? "" : ",", amx_animation_name(a));
                for (uint32_t j = 0; j < n; j++)
                    fprintf(f, "%s%.17g", j ? "," : "", (double)times[j]); /* the float exactly, as a double */
                fprintf(f, "],\"tracks\":[");
                first_anim = false;
            }
            fprintf(f, "%s{\"node\":", first_track ? "" : ",");
            print_node(f, name);
            fprintf(f, ",\"path\":\"%s\",\"values\":[", path_of(name));
            for (uint32_t j = 0; j < n; j++) {
                amx_value v;
                CHECK_RESULT(amx_track_eval(t, times[j] - shift, NULL, &v), AMX_OK);
                if (j)
                    fputc(',', f);
                print_value(f, &v, dim);
            }
            fprintf(f, "]}");
            first_track = false;
        }
        if (!first_track)
            fprintf(f, "]}");
    }
    fprintf(f, "]}\n");
    CHECK(fclose(f) == 0);
}

/* ---- the real files ---- */

static bool same_buffer(const amx_buffer *a, const amx_buffer *b)
{
    return a->size == b->size && memcmp(a->data, b->data, a->size) == 0;
}

/* The .gltf + .bin form of the same asset reads back to the same tracks. */
static void check_gltf_form(const amx_asset *src, const char *stem)
{
    char path[4352];
    snprintf(path, sizeof path, "%s/%s.gltf", AMX_GLTF_OUT, stem);
    amx_gltf_write_options o = {0};
    o.drop_unsupported = true;
    amx_error err = {0};
    CHECK_MSG(amx_gltf_write_file(src, path, &o, NULL, NULL, &err) == AMX_OK, "%s: %s", path, err.message);
    amx_asset *back = NULL;
    CHECK_MSG(amx_gltf_load_file(path, NULL, NULL, &back, &err) == AMX_OK, "%s: %s", path, err.message);
    if (back)
        (void)check_tracks(src, back, path);
    amx_asset_free(back);
}

static void write_file_checks(const char *path, const char *name)
{
    amx_asset *src = import(path), *back = NULL, *again = NULL;
    if (!src)
        return;
    char stem[256], out[4352], expect[4352];
    snprintf(stem, sizeof stem, "%s", name);
    char *dot = strrchr(stem, '.');
    if (dot) /* Fox.glb -> Fox_glb: every source its own output */
        *dot = '_';
    amx_buffer first = {0}, second = {0}, third = {0};
    amx_gltf_write_report rep;
    if (write_glb(src, &first, &rep) == AMX_OK)
        back = load_memory(&first, name);
    uint32_t tracks = back ? check_tracks(src, back, name) : 0;
    if (back) {
        check_skeletons(src, back, name);
        if (write_glb(back, &second, NULL) == AMX_OK && (again = load_memory(&second, name)) != NULL)
            (void)write_glb(again, &third, NULL);
        CHECK_MSG(same_buffer(&second, &third), "%s: glTF -> glTF -> glTF changed the bytes on the second pass", name);
        snprintf(out, sizeof out, "%s/%s.glb", AMX_GLTF_OUT, stem);
        amx_error err = {0};
        CHECK_MSG(amx_write_file(out, first.data, first.size, &err) == AMX_OK, "%s", err.message);
        snprintf(expect, sizeof expect, "%s/%s.expect.json", AMX_GLTF_OUT, stem);
        write_expectations(src, strrchr(out, '/') + 1, expect);
        check_gltf_form(src, stem);
    }
    printf("  %s: %zu bytes, %u nodes, %u skins, %u animations, %u channels (%u exact), %u tracks compared, "
           "%u dropped%s%s\n",
           name, first.size, rep.nodes, rep.skins, rep.animations, rep.channels, rep.exact_channels, tracks,
           rep.dropped_tracks, rep.dropped_tracks ? ", first " : "", rep.dropped_tracks ? rep.first_dropped : "");
    CHECK_EQ_INT(rep.sampled_channels, 0); /* every track of these files has a glTF sampler */
    amx_buffer_free(&first), amx_buffer_free(&second), amx_buffer_free(&third);
    amx_asset_free(src), amx_asset_free(back), amx_asset_free(again);
}

static void write_entry(const char *path, const char *name, void *user)
{
    (void)user;
    write_file_checks(path, name);
}

static void write_folder(const char *folder, const char *suffix1, const char *suffix2)
{
    (void)amx_test_each_data_file(folder, suffix1, suffix2, write_entry, NULL);
}

TEST(gltf_files_write_key_for_key) { write_folder("gltf", ".gltf", ".glb"); }

TEST(bvh_files_write_key_for_key) { write_folder("bvh", ".bvh", NULL); }

TEST(assimp_files_write_key_for_key)
{
    if (!amx_assimp_available()) {
        amx_test_skip("built without Assimp");
        return;
    }
    write_folder("fbx", ".fbx", NULL);
    write_folder("collada", ".dae", NULL);
}

/* ---- hand-made assets ---- */

static const float times3[3] = {0.0f, 0.5f, 1.25f};

static amx_track *vec3_track(amx_track_kind kind, const float *times, uint32_t n, const amx_vec3 *v)
{
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = kind, d.type = AMX_TYPE_VEC3, d.key_count = n, d.times = times, d.values.v3 = v;
    amx_track *t = NULL;
    CHECK_RESULT(amx_track_create(&d, NULL, &t, NULL), AMX_OK);
    return t;
}

/* One animation "a" of the given tracks, one skeleton "skel" of bones[n] (may be 0). */
static amx_asset *make_asset(const char *const *names, amx_track *const *tracks, uint32_t count,
                             const amx_bone_desc *bones, uint32_t bone_count)
{
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = "a", ad.track_names = names, ad.tracks = tracks, ad.track_count = count;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&ad, NULL, &anim, NULL), AMX_OK);
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    CHECK_RESULT(amx_animation_set_create(&sd, NULL, &set, NULL), AMX_OK);
    amx_skeleton *skel = NULL;
    if (bone_count)
        CHECK_RESULT(amx_skeleton_create(bones, bone_count, NULL, &skel, NULL), AMX_OK);
    const char *skel_name = "skel";
    amx_asset_desc desc = {set, &skel, &skel_name, bone_count ? 1u : 0u};
    amx_asset *asset = NULL;
    CHECK_RESULT(amx_asset_create(&desc, NULL, &asset, NULL), AMX_OK);
    return asset;
}

static const amx_track *back_track(const amx_asset *back, const char *name)
{
    const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(back), 0);
    uint32_t i;
    return a && amx_animation_find_track(a, name, &i) == AMX_OK ? amx_animation_track(a, i) : NULL;
}

static amx_asset *write_and_read(const amx_asset *asset, const amx_gltf_write_options *o, amx_gltf_write_report *rep)
{
    amx_buffer glb = {0};
    amx_error err = {0};
    amx_gltf_write_options opts = *o;
    opts.binary = true;
    amx_result r = amx_gltf_write(asset, &opts, NULL, &glb, NULL, rep, &err);
    CHECK_MSG(r == AMX_OK, "write: %s", err.message);
    amx_asset *back = r == AMX_OK ? load_memory(&glb, "hand-made") : NULL;
    amx_buffer_free(&glb);
    return back;
}

/* TCB tracks are sampled at the rate: first key + j / rate and the last key,
 * the values the track's own (rotations normalised); the reported error is the largest difference
 * at the quarter points between the track and what a reader interpolates
 * (measured here on the read-back LINEAR track). */
TEST(tcb_tracks_are_sampled_with_their_error)
{
    amx_vec3 v[3] = {{0, 0, 0}, {1, 2, 0}, {0, -1, 3}};
    amx_angle_axis aa[3] = {{{0, 0, 1}, 0.0f}, {{0, 0, 1}, 1.2f}, {{1, 0, 0}, 0.7f}};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_TCB, d.type = AMX_TYPE_QUAT, d.key_count = 3, d.times = times3, d.values.aa = aa;
    amx_track *tracks[2] = {vec3_track(AMX_TRACK_KIND_TCB, times3, 3, v), NULL};
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[1], NULL), AMX_OK);
    const char *names[2] = {"n.pos", "n.rotquat"};
    amx_asset *asset = make_asset(names, tracks, 2, NULL, 0);
    amx_gltf_write_options o = {0};
    o.sample_rate = 10.0f;
    amx_gltf_write_report rep;
    amx_asset *back = write_and_read(asset, &o, &rep);
    CHECK_EQ_INT(rep.sampled_channels, 2);
    CHECK_EQ_INT(rep.exact_channels, 0);
    double worst[2] = {0.0, 0.0};
    for (int k = 0; back && k < 2; k++) {
        const amx_track *src =
            amx_animation_track(amx_animation_set_animation(amx_asset_animation_set(asset), 0), (uint32_t)k);
        const amx_track *got = back_track(back, names[k]);
        CHECK(got && amx_track_get_kind(got) == AMX_TRACK_KIND_LINEAR);
        if (!got)
            continue;
        CHECK_EQ_INT(amx_track_key_count(got), 14); /* 0, 0.1, ..., 1.2, then 1.25 */
        for (uint32_t j = 0; j < amx_track_key_count(got); j++) {
            float t = amx_track_key_time(got, j), want_t = j == 13 ? 1.25f : (float)(j / 10.0);
            CHECK_MSG(t == want_t, "%s key %u at %.9g, expected %.9g", names[k], j, (double)t, (double)want_t);
            amx_value a, b;
            amx_track_desc gd;
            amx_track_get_desc(got, &gd);
            amx_track_eval(src, t, NULL, &a);
            b = k == 0 ? amx_value_vec3(gd.values.v3[j]) : amx_value_quat(gd.values.q[j]); /* the stored key */
            if (k == 1) { /* the writer stores unit rotations, each on the side of the previous one */
                a.as.q = amx_quat_normalize(a.as.q);
                if (amx_quat_dot(a.as.q, b.as.q) < 0.0f)
                    a.as.q = amx_quat_make(-a.as.q.x, -a.as.q.y, -a.as.q.z, -a.as.q.w);
            }
            CHECK_MSG(amx_value_equal(&a, &b), "%s key %u: the sample is not the track's value", names[k], j);
            if (j + 1 == amx_track_key_count(got))
                break;
            for (int q = 1; q < 4; q++) {
                float u = amx_track_key_time(got, j) +
                          (amx_track_key_time(got, j + 1) - amx_track_key_time(got, j)) * 0.25f * (float)q;
                amx_track_eval(src, u, NULL, &a);
                amx_track_eval(got, u, NULL, &b);
                double e = 0.0;
                if (k == 0)
                    e = fmax(fabs((double)a.as.v3.x - (double)b.as.v3.x),
                             fmax(fabs((double)a.as.v3.y - (double)b.as.v3.y), fabs((double)a.as.v3.z - (double)b.as.v3.z)));
                else
                    e = 2.0 * acos(fmin(1.0, fabs((double)amx_quat_dot(a.as.q, b.as.q))));
                worst[k] = fmax(worst[k], e);
            }
        }
    }
    printf("  sampled at 10 Hz: reported %.6g units / %.6g rad, measured %.6g / %.6g\n", rep.max_vector_error,
           rep.max_rotation_error, worst[0], worst[1]);
    CHECK(worst[0] > 1e-4 && worst[1] > 1e-4); /* a TCB curve is not its chords */
    CHECK_NEAR(rep.max_vector_error, worst[0], 1e-5);
    CHECK_NEAR(rep.max_rotation_error, worst[1], 1e-4); /* acos near 1 amplifies rounding */
    amx_asset_free(back);
    amx_asset_free(asset);
}

/* DEFAULT tracks become one key; BEZIER with a step key, and a rotation
 * BEZIER without tangents, are sampled; BEZIER with tangents is exact. */
TEST(track_kinds_map_to_samplers)
{
    amx_vec3 v[3] = {{0, 0, 0}, {1, 2, 0}, {0, -1, 3}};
    float tangents[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    bool steps[3] = {false, true, false};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_BEZIER, d.type = AMX_TYPE_VEC3, d.key_count = 3, d.times = times3, d.values.v3 = v;
    d.in_tangents = tangents, d.out_tangents = tangents;
    amx_track *tracks[5] = {NULL};
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[0], NULL), AMX_OK); /* exact */
    d.step = steps;
    CHECK_RESULT(amx_track_create(&d, NULL, &tracks[1], NULL), AMX_OK); /* sampled */
    amx_quat q[3] = {{0, 0, 0, 1}, {0, 0, 0.6f, 0.8f}, {0.6f, 0, 0, 0.8f}};
    amx_track_desc dq;
    memset(&dq, 0, sizeof dq);
    dq.kind = AMX_TRACK_KIND_BEZIER, dq.type = AMX_TYPE_QUAT, dq.key_count = 3, dq.times = times3, dq.values.q = q;
    CHECK_RESULT(amx_track_create(&dq, NULL, &tracks[2], NULL), AMX_OK); /* smooth rotation: sampled */
    amx_value one = amx_value_vec3(amx_vec3_make(2, 2, 2));
    CHECK_RESULT(amx_track_create_default(&one, NULL, &tracks[3]), AMX_OK);
    tracks[4] = vec3_track(AMX_TRACK_KIND_CONSTANT, times3, 3, v);
    const char *names[5] = {"a.pos", "b.pos", "c.rotquat", "d.scale", "e.pos"};
    amx_asset *asset = make_asset(names, tracks, 5, NULL, 0);
    amx_gltf_write_options o = {0};
    amx_gltf_write_report rep;
    amx_asset *back = write_and_read(asset, &o, &rep);
    CHECK_EQ_INT(rep.exact_channels, 3);
    CHECK_EQ_INT(rep.sampled_channels, 2);
    CHECK_EQ_INT(rep.nodes, 5); /* animated nodes that are no bone: root nodes */
    if (back) {
        const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(asset), 0);
        CHECK(same_keys(amx_animation_track(a, 0), back_track(back, "a.pos"), 3, 0.0f));
        CHECK(same_keys(amx_animation_track(a, 3), back_track(back, "d.scale"), 3, 0.0f));
        CHECK(same_keys(amx_animation_track(a, 4), back_track(back, "e.pos"), 3, 0.0f));
        CHECK_EQ_INT(amx_track_get_kind(back_track(back, "e.pos")), AMX_TRACK_KIND_CONSTANT);
        CHECK_EQ_INT(amx_track_key_count(back_track(back, "b.pos")), 39); /* 30 Hz over 1.25 s: 38 + the end */
    }
    amx_asset_free(back);
    amx_asset_free(asset);
}

/* An animation starting before 0 is shifted to start at 0. */
TEST(negative_times_are_shifted)
{
    static const float t[3] = {-0.5f, 0.0f, 1.0f};
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    amx_track *track = vec3_track(AMX_TRACK_KIND_LINEAR, t, 3, v);
    const char *name = "n.pos";
    amx_asset *asset = make_asset(&name, &track, 1, NULL, 0);
    amx_gltf_write_options o = {0};
    amx_gltf_write_report rep;
    amx_asset *back = write_and_read(asset, &o, &rep);
    CHECK_EQ_INT(rep.shifted_animations, 1);
    const amx_track *got = back ? back_track(back, name) : NULL;
    CHECK(got != NULL);
    if (got) {
        CHECK_EQ_INT(amx_track_key_count(got), 3);
        CHECK(amx_track_key_time(got, 0) == 0.0f && amx_track_key_time(got, 1) == 0.5f &&
              amx_track_key_time(got, 2) == 1.5f);
    }
    amx_asset_free(back);
    amx_asset_free(asset);
}

/* What glTF cannot hold: refused with a message naming it, or dropped. */
TEST(unsupported_tracks_refused_or_dropped)
{
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    amx_track *tracks[2] = {vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v),
                            vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v)};
    const char *names[2] = {"hips.pos", "hips.roteuler"};
    amx_asset *asset = make_asset(names, tracks, 2, NULL, 0);
    amx_buffer out = {0}, bin = {0};
    amx_error err = {0};
    amx_gltf_write_report rep;
    CHECK_RESULT(amx_gltf_write(asset, NULL, NULL, &out, &bin, &rep, &err), AMX_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err.message, "hips.roteuler") != NULL, "message: %s", err.message);
    CHECK(out.data == NULL && bin.data == NULL);
    amx_gltf_write_options o = {0};
    o.drop_unsupported = true;
    CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &out, &bin, &rep, &err), AMX_OK);
    CHECK_EQ_INT(rep.dropped_tracks, 1);
    CHECK_EQ_INT(rep.channels, 1);
    CHECK_MSG(strcmp(rep.first_dropped, "a: hips.roteuler") == 0, "first dropped: %s", rep.first_dropped);
    CHECK_MSG(out.size > 0 && strstr((const char *)out.data, "\"uri\":\"buffer.bin\"") != NULL,
              "JSON form: default buffer uri");
    amx_buffer_free(&out), amx_buffer_free(&bin);
    /* argument checks */
    CHECK_RESULT(amx_gltf_write(NULL, NULL, NULL, &out, &bin, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_gltf_write(asset, NULL, NULL, NULL, &bin, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_gltf_write(asset, NULL, NULL, &out, NULL, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    o.sample_rate = NAN;
    CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &out, &bin, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    o.sample_rate = -1.0f;
    CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &out, &bin, NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(out.data == NULL && bin.data == NULL);
    amx_asset_free(asset);
}

/* Bones with a pivot or without scale inheritance are refused, naming them. */
TEST(bones_glTF_cannot_hold_are_refused)
{
    amx_bone_desc b[2];
    memset(b, 0, sizeof b);
    b[0].name = "root", b[0].parent = -1, b[0].rot = amx_quat_identity(), b[0].scale = amx_vec3_make(1, 1, 1);
    b[1] = b[0];
    b[1].name = "arm", b[1].parent = 0, b[1].pivot = amx_vec3_make(0, 0.5f, 0);
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    for (int variant = 0; variant < 2; variant++) {
        if (variant == 1)
            b[1].pivot = amx_vec3_make(0, 0, 0), b[1].no_inherit_scale = true;
        amx_track *track = vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v);
        const char *name = "arm.pos";
        amx_asset *asset = make_asset(&name, &track, 1, b, 2);
        amx_buffer out = {0};
        amx_error err = {0};
        amx_gltf_write_options o = {0};
        o.binary = true, o.drop_unsupported = true;
        CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &out, NULL, NULL, &err), AMX_ERR_UNSUPPORTED);
        CHECK_MSG(strstr(err.message, "'arm'") && strstr(err.message, variant ? "scale" : "pivot"), "message: %s",
                  err.message);
        amx_asset_free(asset);
    }
}

/* A skeleton with two roots gets a common parent node (its joints then have
 * one root, as glTF wants); names with quotes, backslashes, control
 * characters and UTF-8 survive; the output is also left for the validator. */
TEST(multi_root_skeleton_and_names)
{
    static const char *const bone_names[3] = {"left \"foot\"", "right\\foot\t\x01", "caf\xc3\xa9"};
    amx_bone_desc b[3];
    memset(b, 0, sizeof b);
    for (int i = 0; i < 3; i++) {
        b[i].name = bone_names[i], b[i].parent = i == 2 ? 1 : -1, b[i].rot = amx_quat_identity();
        b[i].scale = amx_vec3_make(1, 1, 1), b[i].pos = amx_vec3_make((float)i, 1, 0);
    }
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    char name[64];
    snprintf(name, sizeof name, "%s.pos", bone_names[2]);
    amx_track *track = vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v);
    const char *names[1] = {name};
    amx_asset *asset = make_asset(names, &track, 1, b, 3);
    amx_gltf_write_options o = {0};
    amx_gltf_write_report rep;
    amx_asset *back = write_and_read(asset, &o, &rep);
    CHECK_EQ_INT(rep.nodes, 4); /* three bones and "skel.root" */
    if (back) {
        check_skeletons(asset, back, "multi-root");
        (void)check_tracks(asset, back, "multi-root");
    }
    char path[4352];
    snprintf(path, sizeof path, "%s/made_multi_root.glb", AMX_GLTF_OUT);
    amx_error err = {0};
    CHECK_MSG(amx_gltf_write_file(asset, path, &o, NULL, NULL, &err) == AMX_OK, "%s", err.message);
    amx_asset_free(back);
    amx_asset_free(asset);
}

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Files: the .gltf gets its buffer beside it under a percent-encoded name;
 * writes are deterministic; a failure leaves no file behind and an existing
 * file as it was. */
TEST(files_are_whole_or_absent)
{
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    amx_track *track = vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v);
    const char *name = "n.pos";
    amx_asset *asset = make_asset(&name, &track, 1, NULL, 0);
    char path[4352], bin[4352], partial[4400];
    snprintf(path, sizeof path, "%s/made two words.gltf", AMX_GLTF_OUT);
    snprintf(bin, sizeof bin, "%s/made two words.bin", AMX_GLTF_OUT);
    amx_error err = {0};
    (void)remove(bin);
    CHECK_MSG(amx_gltf_write_file(asset, path, NULL, NULL, NULL, &err) == AMX_OK, "%s", err.message);
    CHECK(exists(bin));
    amx_buffer text = {0};
    CHECK_RESULT(amx_read_file(path, 0, NULL, &text, NULL), AMX_OK);
    CHECK_MSG(text.data && strstr((const char *)text.data, "\"uri\":\"made%20two%20words.bin\""), "uri not encoded");
    amx_asset *back = NULL;
    CHECK_MSG(amx_gltf_load_file(path, NULL, NULL, &back, &err) == AMX_OK, "%s", err.message);
    amx_asset_free(back);
    amx_buffer a = {0}, b = {0};
    amx_gltf_write_options o = {0};
    o.binary = true;
    CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &a, NULL, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_gltf_write(asset, &o, NULL, &b, NULL, NULL, NULL), AMX_OK);
    CHECK(same_buffer(&a, &b));
    /* a folder that does not exist */
    CHECK_RESULT(amx_gltf_write_file(asset, AMX_GLTF_OUT "/no such folder/x.glb", NULL, NULL, NULL, &err), AMX_ERR_IO);
    CHECK_MSG(strstr(err.message, "no such folder/x.glb") != NULL, "message: %s", err.message);
    /* a folder in the way: the rename fails, nothing is left but the folder */
    snprintf(path, sizeof path, "%s/made_in_the_way.glb", AMX_GLTF_OUT);
    snprintf(partial, sizeof partial, "%s.partial", path);
    (void)mkdir(path, 0755);
    CHECK_RESULT(amx_gltf_write_file(asset, path, NULL, NULL, NULL, &err), AMX_ERR_IO);
    CHECK(!exists(partial));
    (void)rmdir(path);
    /* an unsupported track: the existing file is untouched */
    snprintf(path, sizeof path, "%s/made_kept.glb", AMX_GLTF_OUT);
    CHECK_RESULT(amx_write_file(path, "old", 3, NULL), AMX_OK);
    amx_track *euler = vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v);
    const char *euler_name = "n.roteuler";
    amx_asset *bad = make_asset(&euler_name, &euler, 1, NULL, 0);
    CHECK_RESULT(amx_gltf_write_file(bad, path, NULL, NULL, NULL, &err), AMX_ERR_UNSUPPORTED);
    amx_buffer kept = {0};
    CHECK_RESULT(amx_read_file(path, 0, NULL, &kept, NULL), AMX_OK);
    CHECK(kept.size == 3 && memcmp(kept.data, "old", 3) == 0);
    (void)remove(path);
    amx_buffer_free(&kept), amx_buffer_free(&text), amx_buffer_free(&a), amx_buffer_free(&b);
    amx_asset_free(bad);
    amx_asset_free(asset);
}

/* ---- onto a character ---- */

static uint32_t u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* A GLB's JSON (parsed) and BIN chunk, by the GLB layout (12-byte header,
 * then chunks of length, type and data). */
static cJSON *glb_parts(const amx_buffer *b, const unsigned char **bin, size_t *bin_size)
{
    const unsigned char *p = (const unsigned char *)b->data;
    *bin = NULL, *bin_size = 0;
    if (b->size < 20 || u32le(p) != 0x46546C67u)
        return NULL;
    size_t json_size = u32le(p + 12), next = 20 + json_size;
    cJSON *json = cJSON_ParseWithLength((const char *)p + 20, json_size);
    if (next + 8 <= b->size && u32le(p + next + 4) == 0x004E4942u) {
        *bin = p + next + 8;
        *bin_size = u32le(p + next);
    }
    return json;
}

/* Fox.glb gets its own animations again (from its import): the output keeps
 * the character's JSON objects (every array but the ones that grow), its BIN
 * chunk as the start of the new one, its animations, and adds the three,
 * key for key; a track of a node Fox does not have is refused or dropped; a
 * character that is no GLB is refused. */
TEST(animations_onto_a_character)
{
    const char *data = amx_test_shared_data();
    if (!data)
        return;
    char fox[4352], out_path[4352];
    snprintf(fox, sizeof fox, "%s/gltf/Fox.glb", data);
    amx_buffer character = {0}, out = {0};
    amx_error err = {0};
    CHECK_MSG(amx_read_file(fox, 0, NULL, &character, &err) == AMX_OK, "%s", err.message);
    amx_asset *anims = import(fox), *back = NULL;
    if (!anims || !character.data)
        return;
    amx_gltf_write_report rep;
    CHECK_MSG(amx_gltf_write_onto(anims, character.data, character.size, NULL, NULL, &out, &rep, &err) == AMX_OK,
              "onto: %s", err.message);
    CHECK_EQ_INT(rep.animations, 3);
    CHECK_EQ_INT(rep.exact_channels, 63);
    const unsigned char *bin_a, *bin_b;
    size_t size_a, size_b;
    cJSON *a = glb_parts(&character, &bin_a, &size_a), *b = glb_parts(&out, &bin_b, &size_b);
    CHECK(a && b && bin_a && bin_b);
    if (a && b && bin_a && bin_b) {
        CHECK_MSG(size_b > size_a && memcmp(bin_a, bin_b, size_a) == 0, "the character's buffer bytes changed");
        static const char *const kept[] = {"asset", "scene", "scenes", "nodes", "meshes", "materials", "textures",
                                           "images", "samplers", "skins"};
        for (size_t k = 0; k < sizeof kept / sizeof kept[0]; k++)
            CHECK_MSG(cJSON_Compare(cJSON_GetObjectItem(a, kept[k]), cJSON_GetObjectItem(b, kept[k]), true),
                      "'%s' changed", kept[k]);
        static const char *const grown[] = {"accessors", "bufferViews", "animations"};
        for (size_t k = 0; k < sizeof grown / sizeof grown[0]; k++) {
            const cJSON *x = cJSON_GetObjectItem(a, grown[k]), *y = cJSON_GetObjectItem(b, grown[k]);
            int n = cJSON_GetArraySize(x);
            CHECK(cJSON_GetArraySize(y) > n);
            for (int i = 0; i < n; i++)
                CHECK_MSG(cJSON_Compare(cJSON_GetArrayItem(x, i), cJSON_GetArrayItem(y, i), true), "%s[%d] changed",
                          grown[k], i);
        }
    }
    cJSON_Delete(a);
    cJSON_Delete(b);
    back = load_memory(&out, "onto");
    if (back) {
        const amx_animation_set *sa = amx_asset_animation_set(anims), *sb = amx_asset_animation_set(back);
        CHECK_EQ_INT(amx_animation_set_animation_count(sb), 6);
        for (uint32_t i = 0; i < 3 && amx_animation_set_animation_count(sb) == 6; i++) {
            const amx_animation *x = amx_animation_set_animation(sa, i), *y = amx_animation_set_animation(sb, 3 + i);
            uint32_t differ = 0;
            for (uint32_t k = 0; k < amx_animation_track_count(x); k++) {
                uint32_t j;
                const char *name = amx_animation_track_name(x, k);
                differ += amx_animation_find_track(y, name, &j) != AMX_OK ||
                          !same_keys(amx_animation_track(x, k), amx_animation_track(y, j),
                                     gltf_dim(name, amx_animation_track(x, k)), 0.0f);
            }
            CHECK_MSG(differ == 0, "added animation %u: %u tracks differ", i, differ);
        }
    }
    snprintf(out_path, sizeof out_path, "%s/made_onto_fox.glb", AMX_GLTF_OUT); /* for the validator */
    CHECK_MSG(amx_gltf_write_onto_file(anims, fox, out_path, NULL, NULL, NULL, &err) == AMX_OK, "%s", err.message);
    amx_buffer_free(&out);
    amx_asset_free(back);
    amx_asset_free(anims);
    /* a node Fox does not have */
    amx_vec3 v[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    amx_track *track = vec3_track(AMX_TRACK_KIND_LINEAR, times3, 3, v);
    const char *name = "no_such_bone.pos";
    amx_asset *stray = make_asset(&name, &track, 1, NULL, 0);
    CHECK_RESULT(amx_gltf_write_onto(stray, character.data, character.size, NULL, NULL, &out, NULL, &err),
                 AMX_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err.message, "no_such_bone.pos") != NULL, "message: %s", err.message);
    amx_gltf_write_options o = {0};
    o.drop_unsupported = true;
    CHECK_RESULT(amx_gltf_write_onto(stray, character.data, character.size, &o, NULL, &out, &rep, &err), AMX_OK);
    CHECK_EQ_INT(rep.dropped_tracks, 1);
    CHECK_EQ_INT(rep.animations, 0);
    amx_buffer_free(&out);
    /* a character that is not a GLB */
    CHECK_RESULT(amx_gltf_write_onto(stray, "{\"asset\":{\"version\":\"2.0\"}}", 27, NULL, NULL, &out, NULL, &err),
                 AMX_ERR_UNSUPPORTED);
    CHECK(out.data == NULL);
    amx_asset_free(stray);
    amx_buffer_free(&character);
}

/* Morph weights onto the character that has the meshes: every ".morph<i>"
 * track of the file's animations comes back key for key from the "weights"
 * channels written onto the file itself (a .gltf with its buffer in a file;
 * the output is a GLB, left for the validator). */
static void morph_onto(const char *path, const char *name, void *user)
{
    (void)user;
    if (!strstr(name, "Morph"))
        return;
    amx_asset *anims = import(path), *back = NULL;
    if (!anims)
        return;
    char out[4352], stem[256];
    snprintf(stem, sizeof stem, "%s", name);
    *strrchr(stem, '.') = '\0';
    snprintf(out, sizeof out, "%s/made_onto_%s.glb", AMX_GLTF_OUT, stem);
    amx_gltf_write_report rep;
    amx_error err = {0};
    amx_result r = amx_gltf_write_onto_file(anims, path, out, NULL, NULL, &rep, &err);
    if (r == AMX_ERR_UNSUPPORTED && strstr(err.message, "buffers")) {
        printf("  %s: %s (skipped)\n", name, err.message);
        amx_asset_free(anims);
        return;
    }
    CHECK_MSG(r == AMX_OK, "%s: %s", name, err.message);
    CHECK_MSG(r != AMX_OK || amx_gltf_load_file(out, NULL, NULL, &back, &err) == AMX_OK, "%s", err.message);
    uint32_t compared = 0, differ = 0;
    const amx_animation_set *sa = amx_asset_animation_set(anims), *sb = back ? amx_asset_animation_set(back) : NULL;
    uint32_t n = amx_animation_set_animation_count(sa);
    for (uint32_t i = 0; sb && i < n && amx_animation_set_animation_count(sb) == 2 * n; i++) {
        const amx_animation *x = amx_animation_set_animation(sa, i), *y = amx_animation_set_animation(sb, n + i);
        for (uint32_t k = 0; k < amx_animation_track_count(x); k++) {
            const char *track = amx_animation_track_name(x, k);
            uint32_t j;
            if (!strstr(track, ".morph"))
                continue;
            compared++;
            differ += amx_animation_find_track(y, track, &j) != AMX_OK ||
                      !same_keys(amx_animation_track(x, k), amx_animation_track(y, j), 1, 0.0f);
        }
    }
    printf("  %s onto itself: %u weights channels, %u morph tracks compared, %u differ\n", name, rep.channels,
           compared, differ);
    CHECK(back && amx_animation_set_animation_count(sb) == 2 * n);
    CHECK(compared > 0);
    CHECK_EQ_INT(differ, 0);
    amx_asset_free(back);
    amx_asset_free(anims);
}

TEST(morph_weights_onto_a_character)
{
    (void)amx_test_each_data_file("gltf", ".gltf", NULL, morph_onto, NULL); /* the files with "Morph" in their names */
}

TEST_MAIN(TEST_ENTRY(animations_onto_a_character), TEST_ENTRY(morph_weights_onto_a_character), TEST_ENTRY(gltf_files_write_key_for_key), TEST_ENTRY(bvh_files_write_key_for_key),
          TEST_ENTRY(assimp_files_write_key_for_key), TEST_ENTRY(tcb_tracks_are_sampled_with_their_error),
          TEST_ENTRY(track_kinds_map_to_samplers), TEST_ENTRY(negative_times_are_shifted),
          TEST_ENTRY(unsupported_tracks_refused_or_dropped), TEST_ENTRY(bones_glTF_cannot_hold_are_refused),
          TEST_ENTRY(multi_root_skeleton_and_names), TEST_ENTRY(files_are_whole_or_absent))
