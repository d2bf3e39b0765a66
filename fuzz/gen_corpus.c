/* Writes the seed corpus of every fuzz target into OUTDIR/<target>/:
 *   gen_corpus OUTDIR
 * The seeds are small files the project makes itself: the hand-built asset
 * of seed_docs.h (every track kind and type, templates, a skeleton) saved in
 * the native formats, the glTF and BVH seed documents, and the native files
 * of what the importers make of them. Deterministic: running it twice gives
 * the same bytes. fuzz/corpus/ holds its output (regenerate it with
 * `make fuzz-corpus`) plus the regression inputs found by fuzzing.
 * The compressed clips (compressed/<shape>.amxc) are built for sd_skeleton, the
 * skeleton fuzz_compressed binds them to. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
#include "animix/compress.h"
#include "animix/gltf.h"
#ifdef AMX_FUZZ_HAVE_JSON
#include "animix/json_format.h"
#endif
#include "seed_docs.h"

static const char *out_root;
static int written;

static void must(amx_result r, const amx_error *err, const char *what)
{
    if (r != AMX_OK) {
        fprintf(stderr, "gen_corpus: %s: %s: %s\n", what, amx_result_name(r), err ? err->message : "");
        exit(1);
    }
}

static void make_dir(const char *path)
{
    if (mkdir(path, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gen_corpus: cannot create %s: %s\n", path, strerror(errno));
        exit(1);
    }
}

static void write_seed(const char *target, const char *name, const void *data, size_t size)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", out_root, target);
    make_dir(path);
    snprintf(path, sizeof path, "%s/%s/%s", out_root, target, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) {
        fprintf(stderr, "gen_corpus: cannot write %s\n", path);
        exit(1);
    }
    written++;
}

/* The asset in every native format: <stem>.amx and <stem>.json. */
static void write_native(const amx_asset *asset, const char *stem)
{
    char name[256];
    amx_buffer file;
    amx_error err;
    must(amx_asset_save_binary(asset, NULL, &file, &err), &err, stem);
    snprintf(name, sizeof name, "%s.amx", stem);
    write_seed("binary", name, file.data, file.size);
    amx_buffer_free(&file);
#ifdef AMX_FUZZ_HAVE_JSON
    must(amx_asset_save_json(asset, NULL, &file, &err), &err, stem);
    snprintf(name, sizeof name, "%s.json", stem);
    write_seed("json", name, file.data, file.size);
    amx_buffer_free(&file);
#endif
}

static void hand_built_assets(void)
{
    amx_asset *asset = NULL;
    amx_error err;
    must(sd_asset(NULL, &asset, &err), &err, "hand-built asset");
    write_native(asset, "every_track_kind");
    amx_asset_free(asset);

    amx_animation_set *set = NULL;
    amx_animation_set_desc empty = {NULL, 0, NULL, 0};
    must(amx_animation_set_create(&empty, NULL, &set, &err), &err, "empty set");
    amx_asset_desc d = {set, NULL, NULL, 0};
    must(amx_asset_create(&d, NULL, &asset, &err), &err, "empty asset");
    write_native(asset, "empty");
    amx_asset_free(asset);

    must(sd_set(NULL, &set, &err), &err, "set");
    amx_asset_desc no_skeleton = {set, NULL, NULL, 0};
    must(amx_asset_create(&no_skeleton, NULL, &asset, &err), &err, "asset without skeleton");
    write_native(asset, "no_skeleton");
    amx_asset_free(asset);
}

static amx_result serve_pattern(void *user, const char *uri, size_t byte_length, amx_buffer *out)
{
    (void)user;
    (void)uri;
    (void)byte_length;
    float *values = (float *)malloc(256 * sizeof(float));
    if (!values)
        return AMX_ERR_OUT_OF_MEMORY;
    for (int i = 0; i < 256; i++)
        values[i] = (float)i / 32.0f;
    memset(out, 0, sizeof *out);
    out->data = values;
    out->size = out->capacity = 256 * sizeof(float);
    return AMX_OK;
}

/* Writes the document and, when it has animations or skeletons, the native
 * files of its import. */
static void gltf_seed(const char *target, const char *name, unsigned char *doc, size_t size)
{
    amx_gltf_options options;
    amx_asset *asset = NULL;
    amx_error err;
    memset(&options, 0, sizeof options);
    options.read_file = serve_pattern;
    write_seed(target, name, doc, size);
    must(amx_gltf_load(doc, size, &options, NULL, &asset, &err), &err, name);
    char stem[256];
    snprintf(stem, sizeof stem, "from_%s_%s", target, name);
    *strrchr(stem, '.') = 0;
    bool has_content = amx_animation_set_animation_count(amx_asset_animation_set(asset)) ||
                       amx_asset_skeleton_count(asset);
    if (has_content && strcmp(target, "gltf") == 0) /* GLB seeds import to the same assets */
        write_native(asset, stem);
    amx_asset_free(asset);
    free(doc);
}

static void gltf_documents(void)
{
    size_t size;
    unsigned char *doc;
    doc = sd_gltf_character(SD_GLTF_DATA_URI, &size), gltf_seed("gltf", "character.gltf", doc, size);
    doc = sd_gltf_external(&size), gltf_seed("gltf", "external_unnamed.gltf", doc, size);
    doc = sd_gltf_nodes_only(SD_GLTF_DATA_URI, &size), gltf_seed("gltf", "nodes_only.gltf", doc, size);
    doc = sd_gltf_minimal(SD_GLTF_DATA_URI, &size), gltf_seed("gltf", "minimal.gltf", doc, size);
    doc = sd_gltf_character(SD_GLB, &size), gltf_seed("glb", "character.glb", doc, size);
    doc = sd_gltf_nodes_only(SD_GLB, &size), gltf_seed("glb", "nodes_only.glb", doc, size);
    doc = sd_gltf_minimal(SD_GLB, &size), gltf_seed("glb", "minimal.glb", doc, size);
}

static void bvh_seed(const char *name, const char *text)
{
    amx_asset *asset = NULL;
    amx_error err;
    write_seed("bvh", name, text, strlen(text));
    must(amx_bvh_load(text, strlen(text), "mocap", NULL, NULL, &asset, &err), &err, name);
    char stem[256];
    snprintf(stem, sizeof stem, "from_bvh_%s", name);
    *strrchr(stem, '.') = 0;
    write_native(asset, stem);
    amx_asset_free(asset);
}

static void bvh_documents(void)
{
    bvh_seed("walk.bvh", sd_bvh_walk);
    bvh_seed("two_roots.bvh", sd_bvh_two_roots);
    bvh_seed("minimal.bvh", sd_bvh_minimal);
}

/* ---- compressed clips of sd_skeleton (fuzz_compressed) ---- */

/* How the tracks of a seed clip move (LINEAR but for CLIP_STEPS). */
typedef enum clip_shape {
    CLIP_CONSTANT, /* equal keys (CONSTANT channels), rest values (REST) */
    CLIP_SMOOTH,   /* every channel moving on a 30 Hz grid */
    CLIP_RAMPS,    /* straight ramps and one slow wave: reduced to few keys */
    CLIP_TABLE,    /* irregular key times: a time table */
    CLIP_ONE_KEY,  /* one key per track: one frame */
    CLIP_STEPS     /* CONSTANT tracks at irregular times: step channels, a time table */
} clip_shape;

#define CLIP_KEYS 31

static amx_track *clip_track(amx_type type, uint32_t bone, clip_shape shape, bool loop)
{
    static const float irregular[5] = {0.0f, 0.1f, 0.25f, 0.7f, 1.0f};
    float times[CLIP_KEYS];
    amx_vec3 v[CLIP_KEYS];
    amx_quat q[CLIP_KEYS];
    amx_bone_desc rest[SD_BONES];
    amx_mat34 bind;
    sd_bones(rest, &bind);
    bool table = shape == CLIP_TABLE || shape == CLIP_STEPS;
    uint32_t n = table ? 5u : shape == CLIP_ONE_KEY ? 1u : CLIP_KEYS;
    for (uint32_t k = 0; k < n; k++) {
        float t = table ? irregular[k] : shape == CLIP_ONE_KEY ? 0.5f : (float)k / 30.0f;
        float ph = 6.2831853f * t + (float)bone, u = shape == CLIP_RAMPS ? t : sinf(ph);
        times[k] = t;
        v[k] = amx_vec3_make(0.1f * u, 1.0f + 0.05f * cosf(ph), 0.02f * (float)bone * u);
        q[k] = amx_quat_normalize(
            amx_quat_mul(rest[bone].rot, amx_quat_from_angle_axis(amx_vec3_make(0.3f, 1.0f, 0.2f), 0.5f * u)));
        if (shape == CLIP_CONSTANT && bone % 2u == 0u)
            v[k] = amx_vec3_make(1.0f, 2.0f, 3.0f), q[k] = amx_quat_from_angle_axis(amx_vec3_make(0, 0, 1), 1.0f);
        else if (shape == CLIP_CONSTANT)
            v[k] = rest[bone].pos, q[k] = rest[bone].rot;
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = shape == CLIP_STEPS ? AMX_TRACK_KIND_CONSTANT : AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = n;
    d.times = times;
    d.loop = loop;
    if (type == AMX_TYPE_QUAT)
        d.values.q = q;
    else
        d.values.v3 = v;
    amx_track *track = NULL;
    amx_error err;
    must(amx_track_create(&d, NULL, &track, &err), &err, "compressed clip track");
    return track;
}

/* Rotations of every bone, positions of root and head, scale of arm. */
static amx_animation *clip_animation(clip_shape shape, bool loop)
{
    static const char *const names[SD_BONES + 3] = {"root.rotquat", "hips.rotquat", "spine.rotquat",
                                                    "head.rotquat", "arm.rotquat",  "root.pos",
                                                    "head.pos",     "arm.scale"};
    static const uint32_t bones[SD_BONES + 3] = {0, 1, 2, 3, 4, 0, 3, 4};
    amx_track *tracks[SD_BONES + 3];
    for (uint32_t i = 0; i < SD_BONES + 3; i++)
        tracks[i] = clip_track(i < SD_BONES ? AMX_TYPE_QUAT : AMX_TYPE_VEC3, bones[i], shape, loop);
    amx_animation_desc ad = {"clip", names, tracks, SD_BONES + 3, false, 0.0f};
    amx_animation *anim = NULL;
    amx_error err;
    must(amx_animation_create(&ad, NULL, &anim, &err), &err, "compressed clip animation");
    return anim;
}

static void clip_seed(const amx_skeleton *skeleton, const amx_animation *anim, const amx_compress_options *options,
                      const char *name)
{
    amx_compressed_clip *clip = NULL;
    amx_buffer bytes;
    amx_error err;
    must(amx_compressed_clip_create(skeleton, anim, NULL, options, NULL, &clip, NULL, &err), &err, name);
    must(amx_compressed_clip_save(clip, NULL, &bytes, &err), &err, name);
    write_seed("compressed", name, bytes.data, bytes.size);
    amx_buffer_free(&bytes);
    amx_compressed_clip_free(clip);
}

static void compressed_clips(void)
{
    amx_skeleton *skeleton = NULL;
    amx_animation_set *set = NULL;
    amx_error err;
    must(sd_skeleton(NULL, &skeleton, &err), &err, "skeleton");
    const amx_compress_options dense = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, true};
    const amx_compress_options raw = {0.0f, 1e-6f, 1e-6f, 0.0f, 0.0f, true};
    static const struct {
        clip_shape shape;
        bool loop;
        const char *name;
    } clips[] = {
        {CLIP_CONSTANT, false, "constant.amxc"}, {CLIP_RAMPS, false, "reduced.amxc"},
        {CLIP_TABLE, false, "time_table.amxc"},  {CLIP_RAMPS, true, "loop.amxc"},
        {CLIP_ONE_KEY, false, "one_frame.amxc"},  {CLIP_STEPS, false, "steps.amxc"},
    };
    for (size_t i = 0; i < sizeof clips / sizeof clips[0]; i++) {
        amx_animation *anim = clip_animation(clips[i].shape, clips[i].loop);
        clip_seed(skeleton, anim, NULL, clips[i].name);
        amx_animation_free(anim);
    }
    amx_animation *smooth = clip_animation(CLIP_SMOOTH, false);
    clip_seed(skeleton, smooth, &dense, "dense.amxc");
    clip_seed(skeleton, smooth, &raw, "raw.amxc");
    amx_animation_free(smooth);
    /* Bezier and TCB tracks: the first of 30, 60, 120, 240, 480 Hz within the tolerances. */
    must(sd_set(NULL, &set, &err), &err, "set");
    clip_seed(skeleton, amx_animation_set_animation(set, 0), NULL, "curves.amxc");
    amx_animation_set_free(set);
    amx_skeleton_free(skeleton);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
        return 2;
    }
    out_root = argv[1];
    make_dir(out_root);
    hand_built_assets();
    gltf_documents();
    bvh_documents();
    compressed_clips();
    printf("gen_corpus: %d seeds written to %s\n", written, out_root);
    return 0;
}
