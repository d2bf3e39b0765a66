/* Writes the seed corpus of every fuzz target into OUTDIR/<target>/:
 *   gen_corpus OUTDIR
 * The seeds are small files the project makes itself: the hand-built asset
 * of seed_docs.h (every track kind and type, templates, a skeleton) saved in
 * the native formats, the glTF and BVH seed documents, and the native files
 * of what the importers make of them. Deterministic: running it twice gives
 * the same bytes. fuzz/corpus/ holds its output (regenerate it with
 * `make fuzz-corpus`) plus the regression inputs found by fuzzing. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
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

static amx_result serve_pattern(void *user, const char *uri, amx_buffer *out)
{
    (void)user;
    (void)uri;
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
    printf("gen_corpus: %d seeds written to %s\n", written, out_root);
    return 0;
}
