/* bench_load: loading speed of the binary .amx format.
 *
 * Builds a synthetic animation set - bones x 3 tracks (pos vec3, rotquat,
 * scale vec3) of fps x seconds keys, LINEAR or TCB (TCB: angle-axis rotations,
 * per-key parameters) - plus its skeleton, saves it, then loads it `runs`
 * times and prints the median load time and throughput next to memcpy of the
 * same bytes, the CRC-32 alone, and the bytes per key in the file and in
 * memory.
 *
 * With --file, the asset is instead imported from a real file (glTF, GLB,
 * BVH, JSON, .amx, or what Assimp reads) and converted to .amx first.
 *
 *   bench_load [--bones 67] [--fps 30] [--seconds 60] [--runs 21] [--kind linear|tcb|both] [--out file.amx]
 *   bench_load --file walk.glb [--runs 21]
 *
 * With --scaling, the hostile-size inputs of tests/scaling_cases.h instead:
 * for each dimension (animations, tracks, skeletons, bones, nodes, skins,
 * names, masks, BVH joints) a file of size n and one of 10 n, each built in
 * memory, loaded and checked `runs` times (default 5; median). The ratio
 * time(10 n) / time(n) is about 10 for linear costs, 100 for quadratic ones
 * (issue 14's target: <= 15). --only SUBSTRING keeps the matching dimensions.
 *
 *   bench_load --scaling [--runs 5] [--only gltf]
 */
#if defined(__GLIBC__) || defined(__linux__)
#include <malloc.h>
#endif
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "animix/load.h"
#include "io/binary_internal.h"
#include "bench_stats.h"
#include "scaling_cases.h"

typedef struct options {
    unsigned bones, fps, seconds, runs;
    const char *kind, *out, *file, *only;
    bool scaling, runs_given;
} options;

/* ---- timing ---- */

static double now_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- a counting allocator, for the bytes in memory ---- */

typedef struct counter {
    size_t live, allocations;
} counter;

static void *count_alloc(void *user, size_t size, size_t align)
{
    counter *c = (counter *)user;
    size_t rounded = (size + align - 1) / align * align;
    void *p = aligned_alloc(align < sizeof(void *) ? sizeof(void *) : align, rounded);
    if (p) {
        c->live += size;
        c->allocations++;
    }
    return p;
}

static void count_free(void *user, void *ptr, size_t size)
{
    ((counter *)user)->live -= size;
    free(ptr);
}

/* A one-block arena: hands out the same (already touched) memory again, as a
 * program loading into memory it reserved would; measures the load without
 * the page faults of fresh memory. */
typedef struct arena {
    unsigned char *base;
    size_t capacity;
    bool used;
} arena;

static void *arena_alloc(void *user, size_t size, size_t align)
{
    arena *a = (arena *)user;
    if (a->used || align > 64)
        return NULL;
    if (size > a->capacity) {
        free(a->base);
        a->capacity = (size + 63) / 64 * 64;
        a->base = (unsigned char *)aligned_alloc(64, a->capacity);
        if (!a->base)
            return NULL;
        memset(a->base, 0, a->capacity);
    }
    a->used = true;
    return a->base;
}

static void arena_free(void *user, void *ptr, size_t size)
{
    (void)ptr, (void)size;
    ((arena *)user)->used = false;
}

/* ---- the synthetic asset ---- */

static void must(amx_result r, const amx_error *e, const char *what)
{
    if (r != AMX_OK) {
        fprintf(stderr, "bench_load: %s: %s\n", what, e->message);
        exit(1);
    }
}

/* One track of n keys at times k / fps: channel 0 pos, 1 rotation, 2 scale. */
static amx_track *make_track(bool tcb, unsigned bone, int channel, unsigned n, unsigned fps)
{
    float *times = (float *)malloc(n * sizeof *times);
    amx_vec3 *v3 = (amx_vec3 *)malloc(n * sizeof *v3);
    amx_quat *q = (amx_quat *)malloc(n * sizeof *q);
    amx_angle_axis *aa = (amx_angle_axis *)malloc(n * sizeof *aa);
    amx_tcb *params = (amx_tcb *)malloc(n * sizeof *params);
    for (unsigned k = 0; k < n; k++) {
        float t = (float)k / (float)fps, phase = (float)bone * 0.37f + t * 6.2831853f;
        times[k] = t;
        v3[k] = amx_vec3_make(sinf(phase) * 0.1f, 1.0f + cosf(phase) * 0.05f, (float)bone * 0.01f);
        if (channel == 2)
            v3[k] = amx_vec3_make(1.0f, 1.0f + 0.01f * sinf(phase), 1.0f);
        q[k] = amx_quat_from_angle_axis(amx_vec3_make(0.3f, 1.0f, 0.1f), 0.5f * sinf(phase));
        aa[k].axis = amx_vec3_make(0.3f, 1.0f, 0.1f);
        aa[k].angle = k == 0 ? 0.0f : 0.02f * cosf(phase);
        params[k] = (amx_tcb){0.1f, -0.1f, 0.05f, 0.0f, 0.0f};
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = tcb ? AMX_TRACK_KIND_TCB : AMX_TRACK_KIND_LINEAR;
    d.type = channel == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3;
    d.key_count = n;
    d.times = times;
    if (channel == 1 && tcb)
        d.values.aa = aa;
    else if (channel == 1)
        d.values.q = q;
    else
        d.values.v3 = v3;
    d.tcb = tcb ? params : NULL;
    d.loop = true;
    amx_track *track = NULL;
    amx_error e;
    must(amx_track_create(&d, NULL, &track, &e), &e, "track");
    free(times), free(v3), free(q), free(aa), free(params);
    return track;
}

static amx_asset *make_asset(bool tcb, const options *o)
{
    static const char *const suffix[3] = {"pos", "rotquat", "scale"};
    unsigned count = o->bones * 3, keys = o->fps * o->seconds;
    char (*names)[32] = malloc(count * sizeof *names);
    const char **name_ptrs = (const char **)malloc(count * sizeof *name_ptrs);
    amx_track **tracks = (amx_track **)malloc(count * sizeof *tracks);
    amx_bone_desc *bones = (amx_bone_desc *)calloc(o->bones, sizeof *bones);
    for (unsigned b = 0; b < o->bones; b++) {
        for (int c = 0; c < 3; c++) {
            unsigned i = b * 3 + (unsigned)c;
            snprintf(names[i], sizeof names[i], "Bone%03u.%s", b, suffix[c]);
            name_ptrs[i] = names[i];
            tracks[i] = make_track(tcb, b, c, keys, o->fps);
        }
        bones[b].name = names[b * 3]; /* "BoneNNN.pos": unique */
        bones[b].parent = (int32_t)b - 1;
        bones[b].pos = amx_vec3_make(0.0f, 0.1f, 0.0f);
        bones[b].rot = amx_quat_identity();
    }
    amx_error e;
    amx_animation_desc ad = {"clip", name_ptrs, tracks, count, false, 0.0f};
    amx_animation *anim = NULL;
    must(amx_animation_create(&ad, NULL, &anim, &e), &e, "animation");
    amx_animation_set_desc sd = {&anim, 1, NULL, 0};
    amx_animation_set *set = NULL;
    must(amx_animation_set_create(&sd, NULL, &set, &e), &e, "set");
    amx_skeleton *skel = NULL;
    must(amx_skeleton_create(bones, o->bones, NULL, &skel, &e), &e, "skeleton");
    const char *skel_name = "rig";
    amx_asset_desc asd = {set, &skel, &skel_name, 1};
    amx_asset *asset = NULL;
    must(amx_asset_create(&asd, NULL, &asset, &e), &e, "asset");
    free(names), free(name_ptrs), free(tracks), free(bones);
    return asset;
}

/* ---- measurements ---- */

/* Seconds to rebuild every track of the asset through amx_track_create (from
 * amx_track_get_desc): the validation and precomputation a load also does. */
static double create_time(const amx_asset *asset)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    double t0 = now_seconds();
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
            amx_track_desc d;
            amx_track *copy = NULL;
            amx_error e;
            amx_track_get_desc(amx_animation_track(anim, i), &d);
            must(amx_track_create(&d, NULL, &copy, &e), &e, "track copy");
            amx_track_free(copy);
        }
    }
    return now_seconds() - t0;
}

/* Keys of every track of every animation. */
static double count_keys(const amx_asset *asset)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    double keys = 0.0;
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        for (uint32_t i = 0; i < amx_animation_track_count(anim); i++)
            keys += (double)amx_track_key_count(amx_animation_track(anim, i));
    }
    return keys;
}

static void run(amx_asset *asset, const char *label, const options *o)
{
    amx_buffer file;
    amx_error e;
    double t0 = now_seconds();
    must(amx_asset_save_binary(asset, NULL, &file, &e), &e, "save");
    double save_time = now_seconds() - t0;
    if (o->out) {
        FILE *f = fopen(o->out, "wb");
        if (!f || fwrite(file.data, 1, file.size, f) != file.size)
            fprintf(stderr, "bench_load: cannot write %s\n", o->out);
        if (f)
            fclose(f);
    }
    double *loads = (double *)malloc(o->runs * sizeof *loads), *copies = (double *)malloc(o->runs * sizeof *copies);
    double *crcs = (double *)malloc(o->runs * sizeof *crcs), *creates = (double *)malloc(o->runs * sizeof *creates);
    double *warm = (double *)malloc(o->runs * sizeof *warm);
    arena reused = {NULL, 0, false};
    amx_allocator reusing = {arena_alloc, arena_free, &reused};
    unsigned char *copy = (unsigned char *)malloc(file.size);
    counter c = {0, 0};
    amx_allocator counting = {count_alloc, count_free, &c};
    size_t in_memory = 0;
    volatile uint32_t sink = 0;
    for (unsigned r = 0; r < o->runs; r++) {
        amx_asset *loaded = NULL;
        t0 = now_seconds();
        must(amx_asset_load_binary(file.data, file.size, &counting, &loaded, &e), &e, "load");
        loads[r] = now_seconds() - t0;
        in_memory = c.live;
        amx_asset_free(loaded);
        t0 = now_seconds();
        must(amx_asset_load_binary(file.data, file.size, &reusing, &loaded, &e), &e, "load into the arena");
        warm[r] = now_seconds() - t0;
        amx_asset_free(loaded);
        t0 = now_seconds();
        memcpy(copy, file.data, file.size);
        copies[r] = now_seconds() - t0;
        sink = sink + copy[r % file.size];
        t0 = now_seconds();
        sink = sink + amx__crc32(0, file.data, file.size);
        crcs[r] = now_seconds() - t0;
        creates[r] = create_time(asset);
    }
    double keys = count_keys(asset), mb = (double)file.size / 1e6;
    double load = median(loads, o->runs), mem = median(copies, o->runs), crc = median(crcs, o->runs);
    double create = median(creates, o->runs), load_warm = median(warm, o->runs);
    printf("%s: %.0f keys\n", label, keys);
    printf("  file            %zu bytes (%.2f MB), %.2f bytes/key; saved in %.2f ms\n", file.size, mb,
           (double)file.size / keys, save_time * 1e3);
    printf("  in memory       %zu bytes in %zu allocation(s) per load, %.2f bytes/key\n", in_memory,
           c.allocations / o->runs, (double)in_memory / keys);
    printf("  load (median)   %.3f ms, %.0f MB/s of file (a new block from malloc each time)\n", load * 1e3,
           mb / load);
    printf("  load, reused    %.3f ms, %.0f MB/s of file (into memory already touched)\n", load_warm * 1e3,
           mb / load_warm);
    printf("  memcpy          %.3f ms, %.0f MB/s\n", mem * 1e3, mb / mem);
    printf("  CRC-32 alone    %.3f ms, %.0f MB/s\n", crc * 1e3, mb / crc);
    printf("  amx_track_create of the same tracks (validation + precomputation, one allocation each) %.3f ms\n",
           create * 1e3);
    free(loads), free(copies), free(crcs), free(creates), free(warm), free(copy), free(reused.base);
    amx_buffer_free(&file);
    (void)sink;
}

static void run_synthetic(bool tcb, const options *o)
{
    char label[128];
    amx_asset *asset = make_asset(tcb, o);
    snprintf(label, sizeof label, "%s: %u bones x 3 tracks x %u keys", tcb ? "TCB" : "LINEAR", o->bones,
             o->fps * o->seconds);
    run(asset, label, o);
    amx_asset_free(asset);
}

/* ---- --scaling ---- */

/* Median seconds of `runs` loads + checks of case c at size n; exits on failure. */
static double scaling_time(const scale_case *c, uint32_t n, unsigned runs, size_t *bytes)
{
    scale_input in;
    if (!c->build(n, &in)) {
        fprintf(stderr, "bench_load: %s: cannot build n = %u\n", c->dimension, n);
        exit(1);
    }
    double *t = (double *)malloc(runs * sizeof *t);
    char msg[320];
    for (unsigned r = 0; r < runs; r++) {
        double t0 = now_seconds();
        const char *problem = scale_run(c, &in, n, msg, sizeof msg);
        t[r] = now_seconds() - t0;
        if (problem) {
            fprintf(stderr, "bench_load: %s, n = %u: %s\n", c->dimension, n, problem);
            exit(1);
        }
    }
    double m = median(t, runs);
    *bytes = in.size;
    free(t);
    scale_input_free(&in);
    return m;
}

static void run_scaling(const options *o)
{
#if defined(M_MMAP_MAX) && defined(M_TRIM_THRESHOLD)
    /* Large blocks from the heap, kept when freed: every run but the first
     * reuses memory already touched, so the medians compare the loaders'
     * work and not the page faults of fresh memory (several times the work
     * on a virtual machine, and only past malloc's mmap threshold: 10 n). */
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, INT_MAX);
    printf("malloc: no mmap, no trimming (memory reused between runs)\n");
#endif
    printf("%-26s %8s %10s %11s %8s %11s %7s\n", "dimension", "n", "bytes(n)", "time(n) ms", "10n", "time(10n) ms",
           "ratio");
    for (size_t i = 0; i < SCALE_CASE_COUNT; i++) {
        const scale_case *c = &scale_cases[i];
        if (o->only && !strstr(c->dimension, o->only))
            continue;
        size_t small_bytes, big_bytes;
        double small = scaling_time(c, c->bench_n, o->runs, &small_bytes);
        double big = scaling_time(c, c->bench_n * 10u, o->runs, &big_bytes);
        printf("%-26s %8u %10zu %11.3f %8u %11.3f %7.1f\n", c->dimension, c->bench_n, small_bytes, small * 1e3,
               c->bench_n * 10u, big * 1e3, big / small);
        fflush(stdout);
    }
}

/* Imports path with the reader its content or name calls for (load.h). */
static amx_asset *import_file(const char *path)
{
    amx_error e;
    amx_asset *asset = NULL;
    must(amx_asset_load_file(path, NULL, &asset, &e), &e, path);
    return asset;
}

static unsigned parse_unsigned(const char *s, const char *what)
{
    char *end;
    unsigned long v = strtoul(s, &end, 10);
    if (*end || v == 0 || v > 100000) {
        fprintf(stderr, "bench_load: bad %s '%s'\n", what, s);
        exit(2);
    }
    return (unsigned)v;
}

static options parse(int argc, char **argv)
{
    options o = {67, 30, 60, 21, "both", NULL, NULL, NULL, false, false};
    for (int i = 1; i < argc; i += 2) {
        if (strcmp(argv[i], "--scaling") == 0) {
            o.scaling = true;
            i--; /* no value */
        } else if (i + 1 >= argc) {
            fprintf(stderr, "bench_load: %s needs a value\n", argv[i]);
            exit(2);
        } else if (strcmp(argv[i], "--bones") == 0)
            o.bones = parse_unsigned(argv[i + 1], "bone count");
        else if (strcmp(argv[i], "--fps") == 0)
            o.fps = parse_unsigned(argv[i + 1], "fps");
        else if (strcmp(argv[i], "--seconds") == 0)
            o.seconds = parse_unsigned(argv[i + 1], "duration");
        else if (strcmp(argv[i], "--runs") == 0) {
            o.runs = parse_unsigned(argv[i + 1], "run count");
            o.runs_given = true;
        } else if (strcmp(argv[i], "--only") == 0)
            o.only = argv[i + 1];
        else if (strcmp(argv[i], "--kind") == 0)
            o.kind = argv[i + 1];
        else if (strcmp(argv[i], "--out") == 0)
            o.out = argv[i + 1];
        else if (strcmp(argv[i], "--file") == 0)
            o.file = argv[i + 1];
        else {
            fprintf(stderr, "usage: %s [--bones N] [--fps N] [--seconds N] [--runs N] [--kind linear|tcb|both] "
                            "[--out file.amx] [--file any-animation-file]\n       %s --scaling [--runs N] [--only SUBSTRING]\n",
                    argv[0], argv[0]);
            exit(2);
        }
    }
    return o;
}

int main(int argc, char **argv)
{
    options o = parse(argc, argv);
    if (o.scaling && !o.runs_given)
        o.runs = 5;
    printf("command:");
    for (int i = 0; i < argc; i++)
        printf(" %s", argv[i]);
    printf("\nanimix %s, .amx format version %u, %u runs per measurement\n", amx_version_string(),
           AMX_BINARY_FORMAT_VERSION, o.runs);
    if (o.scaling) {
        run_scaling(&o);
        return 0;
    }
    if (o.file) {
        amx_asset *asset = import_file(o.file);
        run(asset, o.file, &o);
        amx_asset_free(asset);
        return 0;
    }
    if (strcmp(o.kind, "tcb") != 0)
        run_synthetic(false, &o);
    if (strcmp(o.kind, "linear") != 0)
        run_synthetic(true, &o);
    return 0;
}
