/* Threads and determinism.
 *
 * One set of assets is loaded once (the seed asset through the binary
 * format, the seed BVH and glTF documents through their importers) and shared
 * read-only by several threads; each thread evaluates its own mixers and
 * skeleton instances over it, frame by frame, and hashes every mixed value
 * and every matrix. Each thread's hash must equal the hash of the same
 * scenario run on the main thread alone, bit for bit. scripts/ci-tsan.sh runs
 * this test under ThreadSanitizer.
 *
 * Determinism: `test_threads --hash` prints the hash of every scenario; the
 * test runs itself in a second process and compares, and CTest compares the
 * hash of this program with the one of the same program built at -O0
 * (fuzz/CMakeLists.txt, determinism_O0_vs_O2). gcc vs clang: run
 * `test_threads --hash` from both builds (make test, BUILD=build-clang).
 * The scalar vs SIMD comparison belongs to the performance work: the pose
 * path's SSE2 code is checked bit for bit against its scalar reference in
 * tests/test_pose.c (simd_matches_scalar). */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fuzz/seed_docs.h"
#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "harness.h"

#define THREADS 4
#define ROUNDS 3
#define FRAMES 240
#define SCENARIOS 4 /* per asset: phase offsets and blend modes */
#define ASSETS 3

static amx_asset *shared_assets[ASSETS];

/* ---- hashing (FNV-1a, 64 bits) ---- */

typedef struct hasher {
    uint64_t h;
} hasher;

static void hash_bytes(hasher *x, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    for (size_t i = 0; i < n; i++)
        x->h = (x->h ^ p[i]) * 0x100000001B3ull;
}

static void hash_value(hasher *x, const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: hash_bytes(x, &v->as.f, sizeof v->as.f); break;
    case AMX_TYPE_VEC3: hash_bytes(x, &v->as.v3, sizeof v->as.v3); break;
    case AMX_TYPE_QUAT: hash_bytes(x, &v->as.q, sizeof v->as.q); break;
    case AMX_TYPE_INT: hash_bytes(x, &v->as.i, sizeof v->as.i); break;
    case AMX_TYPE_RGBA: hash_bytes(x, &v->as.c, sizeof v->as.c); break;
    case AMX_TYPE_BOOL: hash_bytes(x, &v->as.b, sizeof v->as.b); break;
    case AMX_TYPE_STRING: hash_bytes(x, v->as.s, strlen(v->as.s)); break;
    case AMX_TYPE_COUNT: break;
    }
}

/* ---- one scenario: a mixer, a skeleton instance, plain values ---- */

typedef struct scene {
    const amx_animation_set *set;
    amx_mixer *mixer;
    amx_skeleton_instance *instance;
    amx_value *values;
    uint32_t channels;
} scene;

static const amx_track *any_track(const amx_animation_set *set, uint32_t channel)
{
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++)
        if (amx_animation_set_track(set, a, channel))
            return amx_animation_set_track(set, a, channel);
    return NULL;
}

static bool scene_open(scene *s, const amx_asset *asset, int variant)
{
    memset(s, 0, sizeof *s);
    s->set = amx_asset_animation_set(asset);
    s->channels = amx_animation_set_channel_count(s->set);
    amx_mixer_desc d = {s->set, variant % 2 ? AMX_QUAT_BLEND_CHAINED_SLERP : AMX_QUAT_BLEND_WEIGHTED_SUM,
                        variant >= 2 ? AMX_MIXER_FILL_REST : 0u};
    if (amx_mixer_create(&d, NULL, &s->mixer) != AMX_OK)
        return false;
    if (amx_asset_skeleton_count(asset) > 0) {
        if (amx_skeleton_instance_create(amx_asset_skeleton(asset, 0), NULL, NULL, &s->instance) != AMX_OK ||
            amx_skeleton_instance_register(s->instance, s->mixer, NULL) != AMX_OK)
            return false;
    }
    s->values = (amx_value *)calloc(s->channels + 1u, sizeof *s->values);
    for (uint32_t c = 0; c < s->channels; c++) {
        if (amx_mixer_has_channel(s->mixer, c))
            continue;
        s->values[c].type = amx_animation_set_channel_type(s->set, c);
        amx_channel_desc cd = {NULL, amx_animation_set_channel_name(s->set, c), &s->values[c], any_track(s->set, c),
                               NULL, 0, false, AMX_DELTA_OP_AUTO};
        if (amx_mixer_add_channel(s->mixer, &cd, NULL) != AMX_OK)
            return false;
    }
    return true;
}

static void scene_close(scene *s)
{
    amx_mixer_free(s->mixer);
    amx_skeleton_instance_free(s->instance);
    free(s->values);
}

/* Slots, weights and times of frame f (a walk cycle blending into others). */
static void scene_pose(scene *s, int variant, int f)
{
    uint32_t anims = amx_animation_set_animation_count(s->set);
    float phase = 0.37f * (float)variant;
    for (uint32_t slot = 0; slot < 3 && slot < anims; slot++) {
        const amx_animation *anim = amx_animation_set_animation(s->set, slot);
        float length = amx_animation_end(anim) - amx_animation_begin(anim);
        float t = amx_animation_begin(anim) + (phase + (float)f * (1.0f / 60.0f)) * (1.0f + 0.25f * (float)slot);
        if (length > 0.0f)
            t = amx_animation_begin(anim) + fmodf(t - amx_animation_begin(anim), length * 1.5f);
        amx_mixer_set_slot_animation(s->mixer, slot, slot);
        amx_mixer_set_slot_time(s->mixer, slot, t);
        amx_mixer_set_slot_weight(s->mixer, slot, 0.5f + 0.5f * sinf(0.05f * (float)(f + 13 * (int)slot)));
    }
    if (anims > 1 && amx_animation_set_template_count(s->set) > 0)
        amx_mixer_apply_template(s->mixer, 1, 0, (f / 40) % 2 == 1);
}

static void hash_matrices(hasher *x, const amx_skeleton_instance *inst)
{
    uint32_t bones = amx_skeleton_bone_count(amx_skeleton_instance_skeleton(inst));
    hash_bytes(x, amx_skeleton_instance_model_matrices(inst), bones * sizeof(amx_mat34));
    hash_bytes(x, amx_skeleton_instance_world_matrices(inst), bones * sizeof(amx_mat34));
    hash_bytes(x, amx_skeleton_instance_skin_matrices(inst), bones * sizeof(amx_mat34));
}

/* The hash of one scenario over every frame; 0 when it cannot be set up. */
static uint64_t run_scenario(const amx_asset *asset, int variant)
{
    scene s;
    hasher x = {0xCBF29CE484222325ull};
    if (!scene_open(&s, asset, variant)) {
        scene_close(&s);
        return 0;
    }
    amx_mat34 root = amx_mat34_translation(amx_vec3_make(1.0f, 0.0f, -2.0f));
    for (int f = 0; f < FRAMES; f++) {
        scene_pose(&s, variant, f);
        amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
        for (uint32_t c = 0; c < s.channels; c++)
            hash_value(&x, &s.values[c]);
        if (s.instance) {
            amx_skeleton_instance_set_distance(s.instance, (float)(f % 30));
            amx_skeleton_instance_compute(s.instance, &root);
            hash_matrices(&x, s.instance);
        }
    }
    scene_close(&s);
    return x.h;
}

/* ---- the shared assets ---- */

static void load_shared_assets(void)
{
    amx_asset *built = NULL;
    amx_buffer file;
    size_t size;
    CHECK_RESULT(sd_asset(NULL, &built, NULL), AMX_OK);
    CHECK_RESULT(amx_asset_save_binary(built, NULL, &file, NULL), AMX_OK);
    amx_asset_free(built);
    CHECK_RESULT(amx_asset_load_binary(file.data, file.size, NULL, &shared_assets[0], NULL), AMX_OK);
    amx_buffer_free(&file);
    CHECK_RESULT(amx_bvh_load(sd_bvh_walk, strlen(sd_bvh_walk), "walk", NULL, NULL, &shared_assets[1], NULL),
                 AMX_OK);
    unsigned char *doc = sd_gltf_character(SD_GLB, &size);
    CHECK_RESULT(amx_gltf_load(doc, size, NULL, NULL, &shared_assets[2], NULL), AMX_OK);
    free(doc);
}

static void free_shared_assets(void)
{
    for (int i = 0; i < ASSETS; i++)
        amx_asset_free(shared_assets[i]), shared_assets[i] = NULL;
}

static void all_hashes(uint64_t out[ASSETS][SCENARIOS])
{
    for (int a = 0; a < ASSETS; a++)
        for (int v = 0; v < SCENARIOS; v++)
            out[a][v] = run_scenario(shared_assets[a], v);
}

/* ---- threads ---- */

typedef struct worker {
    pthread_t thread;
    int index;
    uint64_t hashes[ROUNDS][ASSETS][SCENARIOS];
} worker;

static void *work(void *arg)
{
    worker *w = (worker *)arg;
    for (int round = 0; round < ROUNDS; round++)
        for (int a = 0; a < ASSETS; a++)
            for (int v = 0; v < SCENARIOS; v++) {
                int variant = (v + w->index + round) % SCENARIOS; /* threads run them in different orders */
                w->hashes[round][a][variant] = run_scenario(shared_assets[a], variant);
            }
    return NULL;
}

TEST(threads_share_one_asset_set)
{
    static worker workers[THREADS];
    uint64_t reference[ASSETS][SCENARIOS];
    load_shared_assets();
    all_hashes(reference);
    for (int a = 0; a < ASSETS; a++)
        for (int v = 0; v < SCENARIOS; v++)
            CHECK_MSG(reference[a][v] != 0, "asset %d scenario %d cannot be set up", a, v);
    for (int t = 0; t < THREADS; t++) {
        workers[t].index = t;
        CHECK(pthread_create(&workers[t].thread, NULL, work, &workers[t]) == 0);
    }
    for (int t = 0; t < THREADS; t++)
        CHECK(pthread_join(workers[t].thread, NULL) == 0);
    int mismatches = 0;
    for (int t = 0; t < THREADS; t++)
        for (int r = 0; r < ROUNDS; r++)
            mismatches += memcmp(workers[t].hashes[r], reference, sizeof reference) != 0;
    CHECK_EQ_INT(mismatches, 0);
    free_shared_assets();
}

static void print_hashes(FILE *out)
{
    uint64_t h[ASSETS][SCENARIOS];
    load_shared_assets();
    all_hashes(h);
    free_shared_assets();
    for (int a = 0; a < ASSETS; a++)
        for (int v = 0; v < SCENARIOS; v++)
            fprintf(out, "%016llx%c", (unsigned long long)h[a][v], v + 1 < SCENARIOS ? ' ' : '\n');
}

static const char *self_path;

TEST(determinism_across_processes)
{
    char command[4200], theirs[512] = "", ours[512] = "";
    snprintf(command, sizeof command, "'%s' --hash", self_path);
    FILE *p = popen(command, "r");
    CHECK(p != NULL);
    if (!p)
        return;
    size_t n = fread(theirs, 1, sizeof theirs - 1, p);
    theirs[n] = 0;
    CHECK(pclose(p) == 0);
    FILE *mem = fmemopen(ours, sizeof ours, "w");
    print_hashes(mem);
    fclose(mem);
    CHECK_MSG(strcmp(ours, theirs) == 0, "this process:\n%sthe other one:\n%s", ours, theirs);
    printf("scenario hashes:\n%s", ours);
}

int main(int argc, char **argv)
{
    static const amx_test_case cases[] = {TEST_ENTRY(threads_share_one_asset_set),
                                          TEST_ENTRY(determinism_across_processes)};
    self_path = argv[0];
    if (argc > 1 && strcmp(argv[1], "--hash") == 0) {
        print_hashes(stdout);
        return 0;
    }
    return amx_test_run(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
