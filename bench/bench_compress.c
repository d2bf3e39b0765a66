/* bench_compress: compressed clips (compress.h) on the files of ../shared/data,
 * and the `size` workload of issue 6 (bytes per key of every representation).
 *
 * Per animation: source keys, compressed bytes, bytes per source key and per
 * stored key, the measured maximum error (mm at the joints and at tips
 * 100 mm away, degrees in model space), build time, and sampling of the
 * compressed clip: sample_forward (time advancing 1/60 s per frame, looping
 * over the clip, with a context) and sample_random (random times, with a
 * context), ns per joint, medians of --runs runs of --frames samples (min and
 * max printed), with a checksum of the outputs.
 * Per file (`size`): bytes per key of the LINEAR track blocks (headers
 * included), of a pose clip's frame-major rows, of the .amx file. The load
 * time of the .amx format is bench_load's (make bench runs it; it takes
 * --file for any of these files).
 *
 * Units (the file's length unit; tolerances are in mm through it): glTF
 * metres (the format's unit), except Fox.glb, authored in centimetres without
 * a scale node (its hip joint is at y = 26.7, a fox's hip height in cm; read as
 * metres it would be a 60 m fox), CMU BVH 1/0.45 inch (the ASF length unit
 * the cgspeed conversion keeps: 17.72 units per metre, the skeleton is 24
 * units tall), Boxing_Toes.bvh and the ProAnimationBank FBX centimetres,
 * COLLADA metres (the files' root scales of 0.01 and 0.0254 bring their cm
 * and inches to metres).
 *
 *   bench_compress [--data DIR] [--runs 11] [--frames 2000] [--only SUBSTRING]
 *                  [--rate HZ] [--mm 0.1] [--deg 0.01] [--no-reduction]
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/bvh.h"
#include "animix/compress.h"
#include "animix/gltf.h"
#include "track/track_internal.h"
#include "bench_stats.h"

#ifndef AMX_SOURCE_DIR
#define AMX_SOURCE_DIR "."
#endif

typedef struct options {
    unsigned runs, frames;
    const char *data, *only;
    float rate, mm, deg;
    bool no_reduction;
} options;

static options g_opt = {11, 2000, AMX_SOURCE_DIR "/../shared/data", NULL, 0.0f, 0.0f, 0.0f, false};

typedef struct file_spec {
    const char *path;       /* under the data directory */
    float units_per_meter;
    const char *unit;
} file_spec;

static const file_spec g_files[] = {
    {"gltf/Fox.glb", 100.0f, "cm (hip at y = 26.7, no scale node)"},
    {"gltf/robot.glb", 1.0f, "m"},
    {"gltf/cesium_man.gltf", 1.0f, "m"},
    {"gltf/greenman.glb", 1.0f, "m"},
    {"bvh/01_01.bvh", 17.7165f, "1/0.45 in"},
    {"bvh/01_03.bvh", 17.7165f, "1/0.45 in"},
    {"bvh/Boxing_Toes.bvh", 100.0f, "cm"},
    {"fbx/walk.fbx", 100.0f, "cm"},
    {"fbx/jog.fbx", 100.0f, "cm"},
    {"fbx/run.fbx", 100.0f, "cm"},
    {"fbx/crossarms.fbx", 100.0f, "cm"},
    {"fbx/locomotions.fbx", 100.0f, "cm"},
    {"collada/pab_walk.dae", 1.0f, "m"},
    {"collada/astro_max.dae", 1.0f, "m"},
};

/* ---- timing ---- */

static double now_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- loading ---- */

static amx_asset *load(const char *path, amx_error *e)
{
    amx_asset *asset = NULL;
    size_t n = strlen(path);
    amx_result r;
    if (n > 4 && strcmp(path + n - 4, ".bvh") == 0)
        r = amx_bvh_load_file(path, NULL, NULL, &asset, e);
    else if ((n > 4 && strcmp(path + n - 4, ".glb") == 0) || (n > 5 && strcmp(path + n - 5, ".gltf") == 0))
        r = amx_gltf_load_file(path, NULL, NULL, &asset, e);
    else
        r = amx_assimp_load_file(path, NULL, &asset, e);
    return r == AMX_OK ? asset : NULL;
}

/* ---- sampling figures ---- */

static double pose_checksum(const amx_pose *p)
{
    double s = 0.0;
    for (uint32_t b = 0; b < p->bone_count; b++)
        s += (double)p->translations[b].x + (double)p->rotations[b].w + (double)p->scales[b].y;
    return s;
}

/* ns per sample: forward (random false) or at random times. */
static stats time_sampling(const amx_compressed_clip *clip, amx_pose *pose, bool random, double *checksum)
{
    amx_compressed_context *ctx = NULL;
    if (amx_compressed_context_create(clip, NULL, &ctx) != AMX_OK) {
        fprintf(stderr, "bench_compress: out of memory\n");
        exit(1);
    }
    float begin = amx_compressed_clip_begin(clip), end = amx_compressed_clip_end(clip);
    double span = (double)end - (double)begin;
    float *times = (float *)malloc(g_opt.frames * sizeof *times);
    uint64_t rng = 0x9E3779B97F4A7C15u;
    for (unsigned f = 0; f < g_opt.frames; f++) {
        rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
        double u = (double)((rng * 2685821657736338717u) >> 11) / 9007199254740992.0;
        double t = random ? u * span : (span > 0.0 ? fmod((double)f / 60.0, span) : 0.0);
        times[f] = (float)((double)begin + t);
    }
    double *runs = (double *)malloc((g_opt.runs + 1) * sizeof *runs);
    for (unsigned r = 0; r <= g_opt.runs; r++) { /* run 0 warms up */
        double t0 = now_seconds();
        for (unsigned f = 0; f < g_opt.frames; f++)
            amx_compressed_clip_sample(clip, times[f], ctx, pose);
        runs[r] = (now_seconds() - t0) * 1e9 / g_opt.frames;
        *checksum += pose_checksum(pose);
    }
    stats s = stats_of(runs + 1, g_opt.runs);
    free(runs), free(times);
    amx_compressed_context_free(ctx);
    return s;
}

/* ---- one animation ---- */

typedef struct totals {
    double source_keys, stored_keys, bytes, max_mm, max_deg;
} totals;

static void compress_animation(const amx_skeleton *skel, const amx_animation *anim, const file_spec *spec,
                               totals *tot, double *checksum)
{
    amx_compress_options o = {spec->units_per_meter, g_opt.mm, g_opt.deg, 0.0f, g_opt.rate, g_opt.no_reduction};
    amx_compressed_clip *clip = NULL;
    amx_compress_report rep;
    amx_error e;
    double t0 = now_seconds();
    if (amx_compressed_clip_create(skel, anim, NULL, &o, NULL, &clip, &rep, &e) != AMX_OK) {
        printf("  %-16s compression failed: %s\n", amx_animation_name(anim), e.message);
        return;
    }
    double build_ms = (now_seconds() - t0) * 1e3; /* includes the report's measure */
    amx_compressed_stats st;
    amx_compressed_clip_stats(clip, &st);
    uint32_t joints = amx_compressed_clip_bone_count(clip);
    amx_pose *pose = NULL;
    if (amx_pose_create(joints, skel, NULL, &pose) != AMX_OK)
        exit(1);
    stats fwd = time_sampling(clip, pose, false, checksum), rnd = time_sampling(clip, pose, true, checksum);
    double rate = amx_compressed_clip_sample_rate(clip);
    char grid[32];
    if (rate > 0.0)
        snprintf(grid, sizeof grid, "%u@%.0fHz", st.frame_count, rate);
    else
        snprintf(grid, sizeof grid, "%u table", st.frame_count);
    printf("  %-16s %4u %-12s %8llu %8llu %8zu %6.2f %6.2f %7.4f %8.5f %8.1f  %5.1f (%.1f-%.1f) %5.1f (%.1f-%.1f)\n",
           amx_animation_name(anim), joints, grid, (unsigned long long)st.source_keys,
           (unsigned long long)st.stored_keys, st.bytes, st.bytes_per_source_key, st.bytes_per_stored_key,
           rep.max_position_error_mm, rep.max_rotation_error_deg, build_ms, fwd.median / joints, fwd.min / joints,
           fwd.max / joints, rnd.median / joints, rnd.min / joints, rnd.max / joints);
    tot->source_keys += (double)st.source_keys, tot->stored_keys += (double)st.stored_keys;
    tot->bytes += (double)st.bytes;
    tot->max_mm = rep.max_position_error_mm > tot->max_mm ? rep.max_position_error_mm : tot->max_mm;
    tot->max_deg = rep.max_rotation_error_deg > tot->max_deg ? rep.max_rotation_error_deg : tot->max_deg;
    amx_pose_free(pose);
    amx_compressed_clip_free(clip);
}

/* ---- size: the other representations ---- */

static void size_report(const amx_asset *asset, const char *path)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    double block_bytes = 0.0, keys = 0.0, row_bytes = 0.0, linear_keys = 0.0;
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        for (uint32_t i = 0; i < amx_animation_track_count(anim); i++) {
            const amx_track *t = amx_animation_track(anim, i);
            amx_track_desc d;
            amx__track_shape shape;
            amx__track_layout layout;
            amx_track_get_desc(t, &d);
            keys += (double)amx_track_key_count(t);
            if (d.kind != AMX_TRACK_KIND_LINEAR || !amx__track_shape_of(&d, &shape) ||
                !amx__track_layout_compute(&shape, &layout))
                continue;
            block_bytes += (double)layout.size;
            linear_keys += (double)d.key_count;
            if (d.type == AMX_TYPE_QUAT || d.type == AMX_TYPE_VEC3)
                row_bytes += (double)d.key_count * (d.type == AMX_TYPE_QUAT ? 16.0 : 12.0);
        }
    }
    amx_buffer file;
    amx_error e;
    double amx_bytes = 0.0;
    if (amx_asset_save_binary(asset, NULL, &file, &e) == AMX_OK) {
        amx_bytes = (double)file.size;
        amx_buffer_free(&file);
    }
    printf("  size: LINEAR track blocks %.2f bytes/key (%.0f keys, headers included); pose clip rows +%.2f "
           "bytes/key (values, on top of the tracks); .amx file %.2f bytes/key (%.0f bytes, %.0f keys)\n",
           linear_keys > 0.0 ? block_bytes / linear_keys : 0.0, linear_keys,
           linear_keys > 0.0 ? row_bytes / linear_keys : 0.0, keys > 0.0 ? amx_bytes / keys : 0.0, amx_bytes, keys);
    printf("  size: load time of the .amx file: bench_load --file %s\n", path);
}

static void run_file(const file_spec *spec, totals *all, double *checksum)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", g_opt.data, spec->path);
    size_t n = strlen(spec->path);
    bool assimp = strcmp(spec->path + n - 4, ".fbx") == 0 || strcmp(spec->path + n - 4, ".dae") == 0;
    if (assimp && !amx_assimp_available()) {
        printf("%s: skipped (animix built without Assimp)\n", spec->path);
        return;
    }
    amx_error e;
    amx_asset *asset = load(path, &e);
    if (!asset) {
        printf("%s: skipped (%s)\n", spec->path, e.message);
        return;
    }
    if (amx_asset_skeleton_count(asset) == 0) {
        printf("%s: skipped (no skeleton)\n", spec->path);
        amx_asset_free(asset);
        return;
    }
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    printf("%s (unit %s, %.4g units per metre; skeleton '%s')\n", spec->path, spec->unit,
           (double)spec->units_per_meter, amx_asset_skeleton_name(asset, 0));
    totals tot = {0, 0, 0, 0, 0};
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++)
        compress_animation(skel, amx_animation_set_animation(set, a), spec, &tot, checksum);
    printf("  file total: %.0f source keys, %.0f stored, %.0f bytes: %.2f bytes/source key, %.2f bytes/stored key, "
           "max %.4f mm, %.5f deg\n",
           tot.source_keys, tot.stored_keys, tot.bytes, tot.source_keys > 0 ? tot.bytes / tot.source_keys : 0.0,
           tot.stored_keys > 0 ? tot.bytes / tot.stored_keys : 0.0, tot.max_mm, tot.max_deg);
    size_report(asset, path);
    all->source_keys += tot.source_keys, all->stored_keys += tot.stored_keys, all->bytes += tot.bytes;
    all->max_mm = tot.max_mm > all->max_mm ? tot.max_mm : all->max_mm;
    all->max_deg = tot.max_deg > all->max_deg ? tot.max_deg : all->max_deg;
    amx_asset_free(asset);
}

/* ---- main ---- */

static void usage(const char *argv0)
{
    fprintf(stderr, "usage: %s [--data DIR] [--runs N] [--frames N] [--only SUBSTRING] [--rate HZ] [--mm MM] "
                    "[--deg DEG] [--no-reduction]\n", argv0);
    exit(2);
}

static void parse(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--no-reduction") == 0) {
            g_opt.no_reduction = true;
            continue;
        }
        if (!v)
            usage(argv[0]);
        i++;
        if (strcmp(a, "--data") == 0)
            g_opt.data = v;
        else if (strcmp(a, "--only") == 0)
            g_opt.only = v;
        else if (strcmp(a, "--runs") == 0 && atoi(v) > 0)
            g_opt.runs = (unsigned)atoi(v);
        else if (strcmp(a, "--frames") == 0 && atoi(v) > 0)
            g_opt.frames = (unsigned)atoi(v);
        else if (strcmp(a, "--rate") == 0)
            g_opt.rate = strtof(v, NULL);
        else if (strcmp(a, "--mm") == 0)
            g_opt.mm = strtof(v, NULL);
        else if (strcmp(a, "--deg") == 0)
            g_opt.deg = strtof(v, NULL);
        else
            usage(argv[0]);
    }
}

int main(int argc, char **argv)
{
    parse(argc, argv);
    printf("command:");
    for (int i = 0; i < argc; i++)
        printf(" %s", argv[i]);
    printf("\nanimix %s; tolerances %.4g mm, %.4g deg (0 = defaults 0.1 mm, 0.01 deg), tips at 100 mm; %u runs of "
           "%u samples, medians (min-max)\n",
           amx_version_string(), (double)g_opt.mm, (double)g_opt.deg, g_opt.runs, g_opt.frames);
    printf("  %-16s %4s %-12s %8s %8s %8s %6s %6s %7s %8s %8s  %-16s %-16s\n", "animation", "jnts", "frames",
           "src keys", "stored", "bytes", "B/src", "B/kept", "max mm", "max deg", "build ms", "fwd ns/joint",
           "random ns/joint");
    totals all = {0, 0, 0, 0, 0};
    double checksum = 0.0;
    for (size_t i = 0; i < sizeof g_files / sizeof g_files[0]; i++)
        if (!g_opt.only || strstr(g_files[i].path, g_opt.only))
            run_file(&g_files[i], &all, &checksum);
    printf("all files: %.0f source keys, %.0f stored, %.0f bytes: %.2f bytes/source key, %.2f bytes/stored key, "
           "max %.4f mm, %.5f deg\n",
           all.source_keys, all.stored_keys, all.bytes, all.source_keys > 0 ? all.bytes / all.source_keys : 0.0,
           all.stored_keys > 0 ? all.bytes / all.stored_keys : 0.0, all.max_mm, all.max_deg);
    printf("checksum %.6g\n", checksum);
    return 0;
}
