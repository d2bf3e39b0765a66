/* Allocation-failure injection (SQLite's method, craft.md section 2.3): every
 * allocating entry point - loaders, writers, builders and create functions -
 * runs with a test allocator that fails the n-th allocation, for n = 1, 2, ...
 * until the call succeeds; once in "single" mode (only the n-th allocation
 * fails, later ones succeed) and once in "persistent" mode (every allocation
 * from the n-th on fails). Each failure must return AMX_ERR_OUT_OF_MEMORY
 * (and fill amx_error with that code and a message where the function takes
 * one), leave nothing allocated beyond what existed before the call, and
 * leave the outputs untouched. The last line before the summary gives the
 * number of failure points tested. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../fuzz/seed_docs.h"
#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/bvh.h"
#include "animix/gltf.h"
#include "animix/json_format.h"
#include "harness.h"

#define SENTINEL ((void *)(uintptr_t)0x5EED)
#define MAX_POINTS 100000L

/* State of one operation under test. setup() builds its inputs with the
 * test allocator before failures are armed (they count as the baseline);
 * run() is the call; untouched() checks the outputs after a failure;
 * release() frees the outputs after a success; teardown() the inputs. */
typedef struct fault_env {
    amx_test_allocator ta;
    amx_error err;
    bool takes_err;
    void *out;                   /* the call's output pointer, SENTINEL until written */
    amx_buffer buffer;           /* writers' output */
    const void *data;            /* loaders' input */
    size_t size;
    const char *path;
    amx_track *tracks[SD_TRACKS];
    uint32_t track_count;
    amx_animation *anims[3];
    amx_weight_template *tpls[2];
    amx_animation_set *sets[2];
    amx_skeleton *skeleton;
    amx_mixer *mixer;
    amx_playlist_manager *manager;
    amx_playlist playlists[10];
    uint32_t index;              /* case parameter */
    amx_asset *asset;
} fault_env;

typedef struct fault_case {
    const char *name;
    void (*setup)(fault_env *env);
    amx_result (*run)(fault_env *env);
    bool (*untouched)(const fault_env *env);
    void (*release)(fault_env *env);
    void (*teardown)(fault_env *env);
    uint32_t index;
} fault_case;

static const amx_allocator *A(fault_env *env) { return &env->ta.allocator; }

static long total_points;

/* ---- the loop ---- */

static void prepare(fault_env *env, const fault_case *c)
{
    memset(env, 0, sizeof *env);
    amx_test_allocator_init(&env->ta, 0);
    env->out = SENTINEL;
    memset(&env->buffer, 0xAB, sizeof env->buffer);
    env->err.code = AMX_OK;
    env->index = c->index;
    if (c->setup)
        c->setup(env);
}

static void finish(fault_env *env, const fault_case *c)
{
    if (c->teardown)
        c->teardown(env);
}

static bool default_untouched(const fault_env *env) { return env->out == SENTINEL; }

/* One failure at point n; returns true when the call succeeded instead. */
static bool inject(const fault_case *c, long n, bool persistent)
{
    fault_env *env = (fault_env *)calloc(1, sizeof *env);
    prepare(env, c);
    long baseline = env->ta.live_blocks;
    env->ta.attempts = 0;
    env->ta.fail_at = n;
    env->ta.persistent = persistent;
    amx_result r = c->run(env);
    bool succeeded = r == AMX_OK;
    if (succeeded) {
        if (c->release)
            c->release(env);
    } else {
        bool (*untouched)(const fault_env *) = c->untouched ? c->untouched : default_untouched;
        CHECK_MSG(r == AMX_ERR_OUT_OF_MEMORY, "%s: failure %ld (%s): got %s (%s)", c->name, n,
                  persistent ? "persistent" : "single", amx_result_name(r), env->err.message);
        CHECK_MSG(env->ta.live_blocks == baseline, "%s: failure %ld: %ld blocks leaked", c->name, n,
                  env->ta.live_blocks - baseline);
        CHECK_MSG(untouched(env), "%s: failure %ld: output written", c->name, n);
        CHECK_MSG(!env->takes_err || (env->err.code == AMX_ERR_OUT_OF_MEMORY && env->err.message[0]),
                  "%s: failure %ld: amx_error not filled (%s)", c->name, n, amx_result_name(env->err.code));
    }
    env->ta.fail_at = 0;
    finish(env, c);
    CHECK_MSG(env->ta.live_blocks == 0, "%s: %ld blocks live after teardown", c->name, env->ta.live_blocks);
    free(env);
    return succeeded;
}

/* Runs the case to success in both modes; returns its failure points. */
static long run_case(const fault_case *c)
{
    long points = 0;
    for (int persistent = 0; persistent < 2; persistent++) {
        long n = 1;
        while (n < MAX_POINTS && !inject(c, n, persistent != 0))
            n++;
        CHECK_MSG(n < MAX_POINTS, "%s: never succeeds", c->name);
        points += n - 1;
    }
    total_points += points;
    printf("  %-48s %5ld failure points\n", c->name, points);
    return points;
}

static void run_cases(const fault_case *cases, size_t count, bool must_allocate)
{
    for (size_t i = 0; i < count; i++) {
        long points = run_case(&cases[i]);
        if (must_allocate)
            CHECK_MSG(points > 0, "%s: no allocation to fail", cases[i].name);
    }
}

/* ---- inputs shared by the cases ---- */

static void free_tracks(fault_env *env)
{
    sd_free_tracks(env->tracks, env->track_count);
    env->track_count = 0;
}

static void make_tracks(fault_env *env, uint32_t count)
{
    sd_keys k;
    sd_fill_keys(&k, 1);
    for (uint32_t i = 0; i < count; i++) {
        amx_track_desc d;
        sd_track_desc(&sd_walk_tracks[i], &k, &d);
        CHECK_RESULT(amx_track_create(&d, A(env), &env->tracks[i], NULL), AMX_OK);
    }
    env->track_count = count;
}

static void make_anims(fault_env *env)
{
    amx_error e;
    CHECK_RESULT(sd_animation("walk", SD_TRACKS, 0, false, A(env), &env->anims[0], &e), AMX_OK);
    CHECK_RESULT(sd_animation("run", 6, 2, true, A(env), &env->anims[1], &e), AMX_OK);
    CHECK_RESULT(sd_template(A(env), &env->tpls[0], &e), AMX_OK);
}

static void free_anims(fault_env *env)
{
    for (int i = 0; i < 3; i++)
        amx_animation_free(env->anims[i]);
    for (int i = 0; i < 2; i++)
        amx_weight_template_free(env->tpls[i]);
}

static void make_skeleton(fault_env *env) { CHECK_RESULT(sd_skeleton(A(env), &env->skeleton, NULL), AMX_OK); }

static void free_all(fault_env *env)
{
    amx_playlist_manager_free(env->manager);
    amx_mixer_free(env->mixer);
    free_tracks(env);
    free_anims(env);
    for (int i = 0; i < 2; i++)
        amx_animation_set_free(env->sets[i]);
    amx_skeleton_free(env->skeleton);
    amx_asset_free(env->asset);
}

/* ---- tracks ---- */

static amx_result run_track(fault_env *env)
{
    sd_keys k;
    amx_track_desc d;
    sd_fill_keys(&k, 0);
    sd_track_desc(&sd_walk_tracks[env->index], &k, &d);
    env->takes_err = true;
    return amx_track_create(&d, A(env), (amx_track **)&env->out, &env->err);
}

static void release_track(fault_env *env) { amx_track_free((amx_track *)env->out); }

static amx_result run_track_default_string(fault_env *env)
{
    amx_value v = amx_value_string("a label that is copied");
    return amx_track_create_default(&v, A(env), (amx_track **)&env->out);
}

TEST(faults_track_create)
{
    fault_case cases[SD_TRACKS];
    for (uint32_t i = 0; i < SD_TRACKS; i++)
        cases[i] = (fault_case){sd_walk_tracks[i].name, NULL, run_track, NULL, release_track, NULL, i};
    run_cases(cases, SD_TRACKS, true);
    fault_case def = {"track_create_default string", NULL, run_track_default_string, NULL, release_track, NULL, 0};
    run_cases(&def, 1, true);
}

/* ---- animations, templates, sets ---- */

static void setup_tracks(fault_env *env) { make_tracks(env, SD_TRACKS); }

static amx_result run_animation(fault_env *env)
{
    const char *names[SD_TRACKS];
    for (uint32_t i = 0; i < SD_TRACKS; i++)
        names[i] = sd_walk_tracks[i].name;
    amx_animation_desc d = {"walk", names, env->tracks, env->track_count, true, 2.0f};
    env->takes_err = true;
    amx_result r = amx_animation_create(&d, A(env), (amx_animation **)&env->out, &env->err);
    if (r == AMX_OK)
        env->track_count = 0; /* owned by the animation now */
    return r;
}

static void release_animation(fault_env *env) { amx_animation_free((amx_animation *)env->out); }

static amx_result run_template(fault_env *env)
{
    env->takes_err = true;
    return sd_template(A(env), (amx_weight_template **)&env->out, &env->err);
}

static void release_template(fault_env *env) { amx_weight_template_free((amx_weight_template *)env->out); }

static amx_result run_template_subtree(fault_env *env)
{
    env->takes_err = true;
    return amx_weight_template_from_subtree(env->skeleton, "upper", "char.", "hips", 1.0f, 0.0f, 1, A(env),
                                            (amx_weight_template **)&env->out, &env->err);
}

static void setup_two_templates(fault_env *env)
{
    make_skeleton(env);
    CHECK_RESULT(sd_template(A(env), &env->tpls[0], NULL), AMX_OK);
    CHECK_RESULT(amx_weight_template_from_subtree(env->skeleton, "legs", "", "arm", 1.0f, 0.0f, 0, A(env),
                                                  &env->tpls[1], NULL),
                 AMX_OK);
}

static amx_result run_template_combine(fault_env *env)
{
    env->takes_err = true;
    return amx_weight_template_combine(env->tpls[0], env->tpls[1], AMX_TEMPLATE_OP_MAX, "both", A(env),
                                       (amx_weight_template **)&env->out, &env->err);
}

static amx_result run_template_invert(fault_env *env)
{
    env->takes_err = true;
    return amx_weight_template_invert(env->tpls[0], "not upper", A(env), (amx_weight_template **)&env->out,
                                      &env->err);
}

static void setup_anims(fault_env *env) { make_anims(env); }

static amx_result run_additive(fault_env *env)
{
    amx_additive_desc d;
    memset(&d, 0, sizeof d);
    d.source = env->anims[env->index];
    d.reference = env->anims[1];
    d.has_reference_time = true;
    d.reference_time = 0.4f;
    env->takes_err = true;
    return amx_additive_animation(&d, A(env), (amx_animation **)&env->out, &env->err);
}

static amx_result run_set(fault_env *env)
{
    amx_animation_set_desc d = {env->anims, 2, env->tpls, 1};
    env->takes_err = true;
    amx_result r = amx_animation_set_create(&d, A(env), (amx_animation_set **)&env->out, &env->err);
    if (r == AMX_OK)
        memset(env->anims, 0, sizeof env->anims), memset(env->tpls, 0, sizeof env->tpls);
    return r;
}

static void release_set(fault_env *env) { amx_animation_set_free((amx_animation_set *)env->out); }

static amx_result run_set_builder(fault_env *env)
{
    env->takes_err = true;
    return sd_set(A(env), (amx_animation_set **)&env->out, &env->err);
}

TEST(faults_animations_templates_sets)
{
    static const fault_case cases[] = {
        {"animation_create", setup_tracks, run_animation, NULL, release_animation, free_all, 0},
        {"weight_template_create", NULL, run_template, NULL, release_template, NULL, 0},
        {"weight_template_from_subtree", make_skeleton, run_template_subtree, NULL, release_template, free_all, 0},
        {"weight_template_combine", setup_two_templates, run_template_combine, NULL, release_template, free_all, 0},
        {"weight_template_invert", setup_two_templates, run_template_invert, NULL, release_template, free_all, 0},
        {"animation_set_create", setup_anims, run_set, NULL, release_set, free_all, 0},
        {"additive_animation", setup_anims, run_additive, NULL, release_animation, free_all, 1},
        {"set builder (tracks, animations, template, set)", NULL, run_set_builder, NULL, release_set, NULL, 0},
    };
    run_cases(cases, sizeof cases / sizeof cases[0], true);
}

/* ---- skeletons, instances, mixers, play lists, assets ---- */

static amx_result run_skeleton(fault_env *env)
{
    env->takes_err = true;
    return sd_skeleton(A(env), (amx_skeleton **)&env->out, &env->err);
}

static void release_skeleton(fault_env *env) { amx_skeleton_free((amx_skeleton *)env->out); }

static amx_result run_instance(fault_env *env)
{
    amx_skeleton_instance_desc d = {0.25f, 0u};
    return amx_skeleton_instance_create(env->skeleton, &d, A(env), (amx_skeleton_instance **)&env->out);
}

static void release_instance(fault_env *env) { amx_skeleton_instance_free((amx_skeleton_instance *)env->out); }

static amx_result run_mixer(fault_env *env)
{
    amx_mixer_desc d = {NULL, AMX_QUAT_BLEND_CHAINED_SLERP, AMX_MIXER_FILL_REST};
    return amx_mixer_create(&d, A(env), (amx_mixer **)&env->out);
}

static void release_mixer(fault_env *env) { amx_mixer_free((amx_mixer *)env->out); }

/* A mixer using set 0 with one channel, about to select set 1. */
static void setup_mixer_sets(fault_env *env)
{
    static amx_value value;
    for (int i = 0; i < 2; i++)
        CHECK_RESULT(sd_set(A(env), &env->sets[i], NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_create(NULL, A(env), &env->mixer), AMX_OK);
    CHECK_RESULT(amx_mixer_set_animation_set(env->mixer, env->sets[0]), AMX_OK);
    value.type = AMX_TYPE_FLOAT;
    amx_channel_desc c = {NULL, "fx.alpha", &value, amx_track_default_zero_float(), NULL, 0, false, AMX_DELTA_OP_AUTO};
    CHECK_RESULT(amx_mixer_add_channel(env->mixer, &c, &env->index), AMX_OK);
}

static amx_result run_mixer_select(fault_env *env) { return amx_mixer_set_animation_set(env->mixer, env->sets[1]); }

static bool mixer_unchanged(const fault_env *env)
{
    return amx_mixer_animation_set(env->mixer) == env->sets[0] && amx_mixer_has_channel(env->mixer, env->index);
}

static amx_result run_manager(fault_env *env)
{
    return amx_playlist_manager_create(A(env), (amx_playlist_manager **)&env->out);
}

static void release_manager(fault_env *env) { amx_playlist_manager_free((amx_playlist_manager *)env->out); }

/* A manager already holding `index` pairs, about to get one more. */
static void setup_manager_pairs(fault_env *env)
{
    CHECK_RESULT(amx_playlist_manager_create(A(env), &env->manager), AMX_OK);
    CHECK_RESULT(amx_mixer_create(NULL, A(env), &env->mixer), AMX_OK);
    for (uint32_t i = 0; i <= env->index; i++)
        amx_playlist_init(&env->playlists[i], NULL);
    for (uint32_t i = 0; i < env->index; i++)
        CHECK_RESULT(amx_playlist_manager_add(env->manager, &env->playlists[i], env->mixer), AMX_OK);
}

static amx_result run_manager_add(fault_env *env)
{
    return amx_playlist_manager_add(env->manager, &env->playlists[env->index], env->mixer);
}

static bool manager_unchanged(const fault_env *env)
{
    return amx_playlist_manager_count(env->manager) == env->index;
}

static void setup_set_and_skeleton(fault_env *env)
{
    CHECK_RESULT(sd_set(A(env), &env->sets[0], NULL), AMX_OK);
    make_skeleton(env);
}

static amx_result run_asset(fault_env *env)
{
    static const char *const names[1] = {"body"};
    amx_asset_desc d = {env->sets[0], &env->skeleton, names, 1};
    env->takes_err = true;
    amx_result r = amx_asset_create(&d, A(env), (amx_asset **)&env->out, &env->err);
    if (r == AMX_OK)
        env->sets[0] = NULL, env->skeleton = NULL;
    return r;
}

static void release_asset(fault_env *env) { amx_asset_free((amx_asset *)env->out); }

static amx_result run_asset_builder(fault_env *env)
{
    env->takes_err = true;
    return sd_asset(A(env), (amx_asset **)&env->out, &env->err);
}

TEST(faults_skeletons_mixers_assets)
{
    static const fault_case cases[] = {
        {"skeleton_create", NULL, run_skeleton, NULL, release_skeleton, NULL, 0},
        {"skeleton_instance_create", make_skeleton, run_instance, NULL, release_instance, free_all, 0},
        {"mixer_create", NULL, run_mixer, NULL, release_mixer, NULL, 0},
        {"mixer_set_animation_set", setup_mixer_sets, run_mixer_select, mixer_unchanged, NULL, free_all, 0},
        {"playlist_manager_create", NULL, run_manager, NULL, release_manager, NULL, 0},
        {"asset_create", setup_set_and_skeleton, run_asset, NULL, release_asset, free_all, 0},
        {"asset builder (every create function)", NULL, run_asset_builder, NULL, release_asset, NULL, 0},
    };
    run_cases(cases, sizeof cases / sizeof cases[0], true);
    /* Adding pairs 1..10: only the adds that grow the array allocate. */
    long before = total_points;
    for (uint32_t i = 0; i < 10; i++) {
        char label[64];
        snprintf(label, sizeof label, "playlist_manager_add (pair %u)", i + 1);
        fault_case add = {label, setup_manager_pairs, run_manager_add, manager_unchanged, NULL,
                          free_all, i};
        run_cases(&add, 1, i == 0);
    }
    CHECK(total_points > before);
}

/* ---- writers ---- */

static void setup_asset(fault_env *env) { CHECK_RESULT(sd_asset(A(env), &env->asset, NULL), AMX_OK); }

static bool buffer_untouched(const fault_env *env)
{
    amx_buffer fresh;
    memset(&fresh, 0xAB, sizeof fresh);
    return memcmp(&fresh, &env->buffer, sizeof fresh) == 0;
}

static amx_result run_save_binary(fault_env *env)
{
    env->takes_err = true;
    return amx_asset_save_binary(env->asset, A(env), &env->buffer, &env->err);
}

static amx_result run_save_json(fault_env *env)
{
    env->takes_err = true;
    return amx_asset_save_json(env->asset, A(env), &env->buffer, &env->err);
}

static void release_buffer(fault_env *env) { amx_buffer_free(&env->buffer); }

TEST(faults_writers)
{
    static const fault_case cases[] = {
        {"asset_save_binary", setup_asset, run_save_binary, buffer_untouched, release_buffer, free_all, 0},
        {"asset_save_json", setup_asset, run_save_json, buffer_untouched, release_buffer, free_all, 0},
    };
    run_cases(cases, sizeof cases / sizeof cases[0], true);
}

/* ---- loaders ---- */

typedef struct loader_input {
    const char *name;
    amx_format format;
    unsigned char *data;
    size_t size;
} loader_input;

static loader_input inputs[16];
static size_t input_count;

static void add_input(const char *name, amx_format format, unsigned char *data, size_t size)
{
    inputs[input_count++] = (loader_input){name, format, data, size};
}

static unsigned char *copy_text(const char *text, size_t *size)
{
    *size = strlen(text);
    unsigned char *p = (unsigned char *)malloc(*size + 1);
    memcpy(p, text, *size + 1);
    return p;
}

static unsigned char *saved(const amx_asset *asset, bool json, size_t *size)
{
    amx_buffer b;
    CHECK_RESULT(json ? amx_asset_save_json(asset, NULL, &b, NULL) : amx_asset_save_binary(asset, NULL, &b, NULL),
                 AMX_OK);
    unsigned char *p = (unsigned char *)malloc(b.size + 1);
    memcpy(p, b.data, b.size);
    p[b.size] = 0;
    *size = b.size;
    amx_buffer_free(&b);
    return p;
}

static void make_inputs(void)
{
    size_t n;
    unsigned char *p;
    amx_asset *asset = NULL, *mocap = NULL;
    p = sd_gltf_character(SD_GLTF_DATA_URI, &n), add_input("gltf character", AMX_FORMAT_GLTF, p, n);
    p = sd_gltf_character(SD_GLB, &n), add_input("glb character", AMX_FORMAT_GLB, p, n);
    p = sd_gltf_nodes_only(SD_GLB, &n), add_input("glb nodes only", AMX_FORMAT_GLB, p, n);
    p = copy_text(sd_bvh_walk, &n), add_input("bvh walk", AMX_FORMAT_BVH, p, n);
    p = copy_text(sd_bvh_two_roots, &n), add_input("bvh two roots", AMX_FORMAT_BVH, p, n);
    CHECK_RESULT(sd_asset(NULL, &asset, NULL), AMX_OK);
    CHECK_RESULT(amx_bvh_load(sd_bvh_walk, strlen(sd_bvh_walk), "walk", NULL, NULL, &mocap, NULL), AMX_OK);
    p = saved(asset, false, &n), add_input("binary every track kind", AMX_FORMAT_BINARY, p, n);
    p = saved(mocap, false, &n), add_input("binary mocap", AMX_FORMAT_BINARY, p, n);
    p = saved(asset, true, &n), add_input("json every track kind", AMX_FORMAT_JSON, p, n);
    p = saved(mocap, true, &n), add_input("json mocap", AMX_FORMAT_JSON, p, n);
    amx_asset_free(asset);
    amx_asset_free(mocap);
}

static amx_result run_loader(fault_env *env)
{
    const loader_input *in = &inputs[env->index];
    amx_asset **out = (amx_asset **)&env->out;
    env->takes_err = true;
    switch (in->format) {
    case AMX_FORMAT_GLTF:
    case AMX_FORMAT_GLB: return amx_gltf_load(in->data, in->size, NULL, A(env), out, &env->err);
    case AMX_FORMAT_BVH: return amx_bvh_load(in->data, in->size, "mocap", NULL, A(env), out, &env->err);
    case AMX_FORMAT_BINARY: return amx_asset_load_binary(in->data, in->size, A(env), out, &env->err);
    case AMX_FORMAT_JSON: return amx_asset_load_json((const char *)in->data, in->size, A(env), out, &env->err);
    case AMX_FORMAT_UNKNOWN:
    case AMX_FORMAT_ASSIMP:
    case AMX_FORMAT_COUNT: break;
    }
    return AMX_ERR_INVALID_ARGUMENT;
}

/* The file variants: the input written to a temporary file. */
static char temp_path[64];

static amx_result run_file_loader(fault_env *env)
{
    const loader_input *in = &inputs[env->index];
    amx_asset **out = (amx_asset **)&env->out;
    env->takes_err = true;
    if (in->format == AMX_FORMAT_BVH)
        return amx_bvh_load_file(temp_path, NULL, A(env), out, &env->err);
    return amx_gltf_load_file(temp_path, NULL, A(env), out, &env->err);
}

static amx_result run_read_file(fault_env *env)
{
    env->takes_err = true;
    return amx_read_file(temp_path, 0, A(env), &env->buffer, &env->err);
}

static void write_temp(const loader_input *in)
{
    snprintf(temp_path, sizeof temp_path, "/tmp/animix-faults-%ld", (long)getpid());
    FILE *f = fopen(temp_path, "wb");
    CHECK(f && fwrite(in->data, 1, in->size, f) == in->size);
    if (f)
        fclose(f);
}

static amx_result serve_character_bin(void *user, const char *uri, size_t byte_length, amx_buffer *out)
{
    (void)user;
    (void)uri;
    (void)byte_length;
    size_t size;
    unsigned char *glb = sd_gltf_character(SD_GLB, &size);
    uint32_t json_len = (uint32_t)glb[12] | (uint32_t)glb[13] << 8 | (uint32_t)glb[14] << 16 |
                        (uint32_t)glb[15] << 24;
    size_t bin_at = 20 + json_len + 8;
    memset(out, 0, sizeof *out);
    out->size = out->capacity = size - bin_at;
    out->data = malloc(out->size);
    memcpy(out->data, glb + bin_at, out->size);
    free(glb);
    return AMX_OK;
}

static amx_result run_external_gltf(fault_env *env)
{
    amx_gltf_options options;
    memset(&options, 0, sizeof options);
    options.read_file = serve_character_bin;
    env->takes_err = true;
    return amx_gltf_load(env->data, env->size, &options, A(env), (amx_asset **)&env->out, &env->err);
}

static void setup_external(fault_env *env)
{
    static unsigned char *doc;
    static size_t size;
    if (!doc)
        doc = sd_gltf_character(SD_GLTF_EXTERNAL, &size);
    env->data = doc;
    env->size = size;
}

TEST(faults_loaders)
{
    make_inputs();
    for (uint32_t i = 0; i < input_count; i++) {
        fault_case c = {inputs[i].name, NULL, run_loader, NULL, release_asset, NULL, i};
        run_cases(&c, 1, true);
    }
    fault_case external = {"gltf external buffer", setup_external, run_external_gltf, NULL, release_asset, NULL, 0};
    run_cases(&external, 1, true);
    for (uint32_t i = 0; i < input_count; i++) {
        if (inputs[i].format != AMX_FORMAT_GLB && inputs[i].format != AMX_FORMAT_BVH)
            continue;
        char file_label[64], read_label[64];
        snprintf(file_label, sizeof file_label, "%s (load_file)", inputs[i].name);
        snprintf(read_label, sizeof read_label, "read_file (%s)", inputs[i].name);
        write_temp(&inputs[i]);
        fault_case c = {file_label, NULL, run_file_loader, NULL, release_asset, NULL, i};
        run_cases(&c, 1, true);
        fault_case read = {read_label, NULL, run_read_file, buffer_untouched, release_buffer, NULL, i};
        run_cases(&read, 1, true);
        remove(temp_path);
    }
    for (size_t i = 0; i < input_count; i++)
        free(inputs[i].data);
}

/* ---- compressed clips (compress.h) ---- */

static amx_compressed_clip *fault_clip; /* the clip a context is created for */

static void setup_skeleton_anims(fault_env *env)
{
    make_skeleton(env);
    make_anims(env);
}

static amx_result run_compress(fault_env *env)
{
    amx_compress_report report;
    env->takes_err = true;
    return amx_compressed_clip_create(env->skeleton, env->anims[env->index], NULL, NULL, A(env),
                                      (amx_compressed_clip **)&env->out, &report, &env->err);
}

static void release_compressed(fault_env *env) { amx_compressed_clip_free((amx_compressed_clip *)env->out); }

static void setup_compressed(fault_env *env)
{
    setup_skeleton_anims(env);
    CHECK_RESULT(amx_compressed_clip_create(env->skeleton, env->anims[0], NULL, NULL, A(env), &fault_clip, NULL,
                                            NULL),
                 AMX_OK);
}

static amx_result run_context(fault_env *env)
{
    return amx_compressed_context_create(fault_clip, A(env), (amx_compressed_context **)&env->out);
}

static void release_context(fault_env *env) { amx_compressed_context_free((amx_compressed_context *)env->out); }

static void free_compressed(fault_env *env)
{
    amx_compressed_clip_free(fault_clip);
    fault_clip = NULL;
    free_all(env);
}

static amx_result run_compressed_save(fault_env *env)
{
    env->takes_err = true;
    return amx_compressed_clip_save(fault_clip, A(env), &env->buffer, &env->err);
}

/* The bytes of a saved clip (setup: the clip saved with the C library's allocator). */
static amx_buffer fault_clip_bytes;

static void setup_compressed_bytes(fault_env *env)
{
    setup_compressed(env);
    CHECK_RESULT(amx_compressed_clip_save(fault_clip, NULL, &fault_clip_bytes, NULL), AMX_OK);
}

static amx_result run_compressed_load(fault_env *env)
{
    env->takes_err = true;
    return amx_compressed_clip_load(fault_clip_bytes.data, fault_clip_bytes.size, env->skeleton, A(env),
                                    (amx_compressed_clip **)&env->out, &env->err);
}

static void free_compressed_bytes(fault_env *env)
{
    amx_buffer_free(&fault_clip_bytes);
    free_compressed(env);
}

TEST(faults_compress)
{
    static const fault_case cases[] = {
        {"compressed_clip_save", setup_compressed, run_compressed_save, buffer_untouched, release_buffer,
         free_compressed, 0},
        {"compressed_clip_load", setup_compressed_bytes, run_compressed_load, NULL, release_compressed,
         free_compressed_bytes, 0},
        {"compressed_clip_create walk (curves, report)", setup_skeleton_anims, run_compress, NULL,
         release_compressed, free_all, 0},
        {"compressed_clip_create run (loops)", setup_skeleton_anims, run_compress, NULL, release_compressed,
         free_all, 1},
        {"compressed_context_create", setup_compressed, run_context, NULL, release_context, free_compressed, 0},
    };
    run_cases(cases, sizeof cases / sizeof cases[0], true);
}

/* ---- retargeting, root motion, the fast pose path ---- */

static amx_skeleton *fault_target;     /* a second skeleton (retarget target) */
static amx_pose_clip *fault_clips[2];  /* clips of walk for the character cases */

/* The seed skeleton and walk, run. */
static void setup_skeleton_walk(fault_env *env)
{
    make_skeleton(env);
    make_anims(env);
}

static void setup_retarget(fault_env *env)
{
    setup_skeleton_walk(env);
    CHECK_RESULT(sd_skeleton(A(env), &fault_target, NULL), AMX_OK);
}

static void free_retarget(fault_env *env)
{
    amx_skeleton_free(fault_target);
    fault_target = NULL;
    free_all(env);
}

/* walk (every track kind) from the seed skeleton onto a copy, with a bone map (index 1: LOCAL, scaled). */
static amx_result run_retarget(fault_env *env)
{
    static const amx_retarget_bone_pair pairs[2] = {{"hips", "hips"}, {"spine", "spine"}};
    amx_retarget_desc d;
    memset(&d, 0, sizeof d);
    d.source = env->skeleton;
    d.target = fault_target;
    d.animation = env->anims[0];
    d.bone_map = pairs;
    d.bone_map_count = 2;
    d.name = "walk retargeted";
    if (env->index == 1)
        d.rotation = AMX_RETARGET_ROTATION_LOCAL, d.translation_scale = 2.0f;
    env->takes_err = true;
    return amx_retarget_animation(&d, A(env), (amx_animation **)&env->out, &env->err);
}

/* walk's hips motion: index 0 X|Z and yaw, 1 Y only. */
static amx_result run_root_motion(fault_env *env)
{
    amx_root_motion_desc d;
    memset(&d, 0, sizeof d);
    d.source = env->anims[0];
    d.root = "hips";
    d.axes = env->index == 0 ? AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Z : AMX_ROOT_MOTION_Y;
    d.yaw = env->index == 0;
    env->takes_err = true;
    return amx_root_motion_extract(&d, A(env), (amx_animation **)&env->out, &env->err);
}

static amx_result run_pose(fault_env *env)
{
    return amx_pose_create(SD_BONES, env->index ? env->skeleton : NULL, A(env), (amx_pose **)&env->out);
}

static void release_pose(fault_env *env) { amx_pose_free((amx_pose *)env->out); }

/* walk bound to the seed skeleton: index 0 merged timelines, 1 separate, 2 with a prefix (no track found). */
static amx_result run_pose_clip(fault_env *env)
{
    amx_pose_clip_options o = {env->index == 2 ? "char." : NULL,
                               env->index == 1 ? AMX_POSE_CLIP_SEPARATE_TIMELINES : 0u, 0};
    env->takes_err = true;
    return amx_pose_clip_create_with_options(env->skeleton, env->anims[0], &o, A(env), (amx_pose_clip **)&env->out,
                                             &env->err);
}

static void release_pose_clip(fault_env *env) { amx_pose_clip_free((amx_pose_clip *)env->out); }

static amx_result run_workspace(fault_env *env)
{
    return amx_pose_workspace_create(SD_BONES, A(env), (amx_pose_workspace **)&env->out);
}

static void release_workspace(fault_env *env) { amx_pose_workspace_free((amx_pose_workspace *)env->out); }

static void setup_pose_clips(fault_env *env)
{
    setup_skeleton_walk(env);
    CHECK_RESULT(amx_pose_clip_create(env->skeleton, env->anims[0], NULL, A(env), &fault_clips[0], NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create(env->skeleton, env->anims[1], NULL, A(env), &fault_clips[1], NULL), AMX_OK);
}

static void free_pose_clips(fault_env *env)
{
    for (int i = 0; i < 2; i++)
        amx_pose_clip_free(fault_clips[i]), fault_clips[i] = NULL;
    free_all(env);
}

static amx_result run_character(fault_env *env)
{
    const amx_pose_clip *clips[3] = {fault_clips[0], fault_clips[1], fault_clips[0]};
    amx_pose_character_desc d = {env->skeleton, 3, clips};
    return amx_pose_character_create(&d, A(env), (amx_pose_character **)&env->out);
}

static void release_character(fault_env *env) { amx_pose_character_free((amx_pose_character *)env->out); }

TEST(faults_retarget_motion_pose)
{
    static const fault_case cases[] = {
        {"retarget_animation (model rotations, bone map)", setup_retarget, run_retarget, NULL, release_animation,
         free_retarget, 0},
        {"retarget_animation (local rotations, scaled)", setup_retarget, run_retarget, NULL, release_animation,
         free_retarget, 1},
        {"root_motion_extract (X, Z, yaw)", setup_anims, run_root_motion, NULL, release_animation, free_all, 0},
        {"root_motion_extract (Y)", setup_anims, run_root_motion, NULL, release_animation, free_all, 1},
        {"pose_create (identity)", NULL, run_pose, NULL, release_pose, NULL, 0},
        {"pose_create (rest pose)", make_skeleton, run_pose, NULL, release_pose, free_all, 1},
        {"pose_clip_create (merged timelines)", setup_skeleton_walk, run_pose_clip, NULL, release_pose_clip,
         free_all, 0},
        {"pose_clip_create (separate timelines)", setup_skeleton_walk, run_pose_clip, NULL, release_pose_clip,
         free_all, 1},
        {"pose_clip_create (prefix, rest values only)", setup_skeleton_walk, run_pose_clip, NULL,
         release_pose_clip, free_all, 2},
        {"pose_workspace_create", NULL, run_workspace, NULL, release_workspace, NULL, 0},
        {"pose_character_create (3 layers)", setup_pose_clips, run_character, NULL, release_character,
         free_pose_clips, 0},
    };
    run_cases(cases, sizeof cases / sizeof cases[0], true);
}

/* ---- the mixer's bone path: registering a skeleton instance, a slot's first animation ----
 * amx_skeleton_instance_register binds the instance's bones to the mixer (the
 * binding, then a pose clip and cursors for every slot already playing) and
 * amx_mixer_set_slot_animation makes the clip of an animation the first time it
 * plays with a registered skeleton (and the slot's cursors). Clips are a cache
 * kept until the mixer is freed, so these cases have their own loop: each
 * failure must return AMX_ERR_OUT_OF_MEMORY, leave the slot as it was
 * (set_slot_animation), leave the mixer working - its bone values equal to
 * the generic path's (a second mixer of the same set driving plain transforms,
 * on the system allocator) at two times - and the same call must then
 * succeed and the values still agree; freeing everything leaves no block. */

typedef struct bone_env {
    amx_test_allocator ta;
    amx_animation_set *set;
    amx_skeleton *skeleton;
    amx_mixer *mixer;
    amx_skeleton_instance *inst;
    amx_mixer *ref;                /* the generic path */
    amx_transform plain[SD_BONES];
    uint32_t walk, run;
} bone_env;

typedef struct bone_case {
    const char *name;
    bool register_first;           /* the instance is registered in setup (the call is set_slot_animation) */
    int32_t slot_anim[2];          /* slots 0 and 1 before the call: 0 walk, 1 run, -1 empty */
    uint32_t call_slot;            /* set_slot_animation's slot and animation (0 walk, 1 run) */
    uint32_t call_anim;
} bone_case;

static void bone_set_slot(bone_env *e, amx_mixer *m, uint32_t slot, uint32_t anim)
{
    CHECK_RESULT(amx_mixer_set_slot_animation(m, slot, anim == 0 ? e->walk : e->run), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(m, slot, slot == 0 ? 0.6f : 0.5f), AMX_OK);
}

static void bone_setup(bone_env *e, const bone_case *c)
{
    memset(e, 0, sizeof *e);
    amx_test_allocator_init(&e->ta, 0);
    const amx_allocator *a = &e->ta.allocator;
    CHECK_RESULT(sd_set(a, &e->set, NULL), AMX_OK);
    CHECK_RESULT(sd_skeleton(a, &e->skeleton, NULL), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(e->set, "walk", &e->walk), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(e->set, "run", &e->run), AMX_OK);
    amx_mixer_desc d = {e->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    CHECK_RESULT(amx_mixer_create(&d, a, &e->mixer), AMX_OK);
    CHECK_RESULT(amx_mixer_create(&d, NULL, &e->ref), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(e->skeleton, NULL, a, &e->inst), AMX_OK);
    for (uint32_t b = 0; b < SD_BONES; b++) {
        amx_transform_desc td;
        memset(&td, 0, sizeof td);
        for (uint32_t v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++)
            td.default_tracks[v] = amx_skeleton_default_track(e->skeleton, b, (amx_transform_value)v);
        CHECK_RESULT(amx_transform_init(&e->plain[b], &td, NULL), AMX_OK);
        char prefix[64];
        snprintf(prefix, sizeof prefix, "%s.", amx_skeleton_bone_name(e->skeleton, b));
        amx_result r = amx_transform_register(&e->plain[b], e->ref, prefix, true, NULL);
        CHECK(r == AMX_OK || r == AMX_ERR_NOT_FOUND);
    }
    if (c->register_first)
        CHECK_RESULT(amx_skeleton_instance_register(e->inst, e->mixer, NULL), AMX_OK);
    for (uint32_t s = 0; s < 2; s++)
        if (c->slot_anim[s] >= 0) {
            bone_set_slot(e, e->mixer, s, (uint32_t)c->slot_anim[s]);
            bone_set_slot(e, e->ref, s, (uint32_t)c->slot_anim[s]);
        }
    amx_mixer_eval(e->mixer, AMX_EVAL_ALL);
}

/* The instance's bone values against the generic path's at two times. */
static void bone_check_values(bone_env *e, const char *what)
{
    static const amx_transform_value kinds[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};
    static const float times[2] = {0.35f, 1.7f};
    for (int k = 0; k < 2; k++) {
        for (uint32_t s = 0; s < 2; s++) {
            CHECK_RESULT(amx_mixer_set_slot_time(e->mixer, s, times[k] + 0.2f * (float)s), AMX_OK);
            CHECK_RESULT(amx_mixer_set_slot_time(e->ref, s, times[k] + 0.2f * (float)s), AMX_OK);
        }
        amx_mixer_eval(e->mixer, AMX_EVAL_ALL);
        amx_mixer_eval(e->ref, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(e->inst, NULL);
        for (uint32_t b = 0; b < SD_BONES; b++)
            for (int v = 0; v < 3; v++) {
                const amx_value *got = &amx_skeleton_instance_bone(e->inst, b)->values[kinds[v]];
                double err = 0.0;
                CHECK_MSG(amx_test_within_mixer_bound(got, &e->plain[b].values[kinds[v]], &err),
                          "%s: bone %u value %d off the generic path by %g", what, b, (int)kinds[v], err);
            }
    }
}

static void bone_teardown(bone_env *e, const char *name)
{
    amx_mixer_free(e->mixer);
    amx_mixer_free(e->ref);
    amx_skeleton_instance_free(e->inst);
    amx_animation_set_free(e->set);
    amx_skeleton_free(e->skeleton);
    CHECK_MSG(e->ta.live_blocks == 0, "%s: %ld blocks live after teardown", name, e->ta.live_blocks);
}

static amx_result bone_call(bone_env *e, const bone_case *c)
{
    if (!c->register_first)
        return amx_skeleton_instance_register(e->inst, e->mixer, NULL);
    return amx_mixer_set_slot_animation(e->mixer, c->call_slot, c->call_anim == 0 ? e->walk : e->run);
}

/* One failure at point n; true when the call succeeded instead. *cached counts
 * failures after which blocks stayed allocated (freed with the mixer). */
static bool bone_inject(const bone_case *c, long n, bool persistent, long *cached)
{
    bone_env *e = (bone_env *)calloc(1, sizeof *e);
    bone_setup(e, c);
    long baseline = e->ta.live_blocks;
    int32_t before = amx_mixer_slot_animation(e->mixer, c->call_slot);
    e->ta.attempts = 0;
    e->ta.fail_at = n;
    e->ta.persistent = persistent;
    amx_result r = bone_call(e, c);
    e->ta.fail_at = 0;
    bool succeeded = r == AMX_OK;
    char what[160];
    snprintf(what, sizeof what, "%s: failure %ld (%s)", c->name, n, persistent ? "persistent" : "single");
    if (!succeeded) {
        CHECK_MSG(r == AMX_ERR_OUT_OF_MEMORY, "%s: got %s", what, amx_result_name(r));
        if (c->register_first)
            CHECK_MSG(amx_mixer_slot_animation(e->mixer, c->call_slot) == before, "%s: slot changed", what);
        *cached += e->ta.live_blocks != baseline;
        bone_check_values(e, what); /* the mixer keeps working (the generic path where it must) */
        CHECK_RESULT(bone_call(e, c), AMX_OK);
    }
    if (c->register_first)
        bone_set_slot(e, e->ref, c->call_slot, c->call_anim);
    if (c->register_first && succeeded)
        CHECK_RESULT(amx_mixer_set_slot_weight(e->mixer, c->call_slot, c->call_slot == 0 ? 0.6f : 0.5f), AMX_OK);
    if (c->register_first && !succeeded)
        CHECK_RESULT(amx_mixer_set_slot_weight(e->mixer, c->call_slot, c->call_slot == 0 ? 0.6f : 0.5f), AMX_OK);
    bone_check_values(e, what);
    bone_teardown(e, what);
    free(e);
    return succeeded;
}

TEST(faults_bone_path)
{
    static const bone_case cases[] = {
        {"skeleton_instance_register (slots: walk, run)", false, {0, 1}, 0, 0},
        {"skeleton_instance_register (slots: walk, walk)", false, {0, 0}, 0, 0},
        {"skeleton_instance_register (no slot)", false, {-1, -1}, 0, 0},
        {"mixer_set_slot_animation (run after walk)", true, {0, -1}, 1, 1},
        {"mixer_set_slot_animation (walk again in slot 1)", true, {0, -1}, 1, 0},
        {"mixer_set_slot_animation (run replaces walk)", true, {0, -1}, 0, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        long points = 0, cached = 0;
        for (int persistent = 0; persistent < 2; persistent++) {
            long n = 1;
            while (n < MAX_POINTS && !bone_inject(&cases[i], n, persistent != 0, &cached))
                n++;
            CHECK_MSG(n < MAX_POINTS, "%s: never succeeds", cases[i].name);
            points += n - 1;
        }
        total_points += points;
        printf("  %-48s %5ld failure points (%ld left cached blocks)\n", cases[i].name, points, cached);
        if (i != 2 && i != 4)
            CHECK_MSG(points > 0, "%s: no allocation to fail", cases[i].name);
    }
}

TEST(faults_total)
{
    /* Runs last: the figure the reliability report quotes. */
    printf("allocation-failure points tested: %ld\n", total_points);
    CHECK(total_points > 0);
}

TEST_MAIN(TEST_ENTRY(faults_track_create), TEST_ENTRY(faults_animations_templates_sets),
          TEST_ENTRY(faults_skeletons_mixers_assets), TEST_ENTRY(faults_writers), TEST_ENTRY(faults_loaders),
          TEST_ENTRY(faults_compress), TEST_ENTRY(faults_retarget_motion_pose), TEST_ENTRY(faults_bone_path),
          TEST_ENTRY(faults_total))
