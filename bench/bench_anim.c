/* bench_anim: the animation runtime workloads of issue 6, for the generic
 * channel mixer ("mixer": amx_mixer + amx_skeleton_instance) and the fast
 * skeleton path ("pose": pose.h).
 *
 * Workloads (stable names): sample_forward, sample_random (also on a 10x
 * longer clip), mix3_model, mix8_perbone_model, playlist_ik (mixer path: a
 * play list cross-fading between two animations in a sync group every 2 s,
 * two-bone IK on both legs, model matrices), model_only (20..1000 bones),
 * crowd (1000 characters x mix3_model on 1 and 2 threads), size; and on
 * compressed clips (compress.h, the pose path's poses, blend and matrices):
 * csample_forward, csample_random (one clip, with a context) and cmix3_model
 * (three clips at mix3_model's times and weights, amx_pose_blend and
 * amx_pose_to_model), each at two tolerances: "0.1mm" (the defaults: 0.1 mm
 * at joints and tips 100 mm away, 0.01 degree) and "1mm" (ozz-like: 1 mm at
 * joints and tips 100 mm away, rotations limited only through the tips:
 * max_rotation_error_deg = atan(1 / 100) in degrees, 0.573). Rig lengths:
 * pab and fox in cm, robot and the synthetic rigs in metres.
 * Rigs: "pab" = ProAnimationBank walk/jog/run (FBX through Assimp, the Hips
 * subtree) or "synthetic" (67 bones, 30 fps keys) when the data or Assimp is
 * absent; "robot" (robot.glb) and "fox" (Fox.glb).
 *
 * Method: warm-up, then --runs repetitions of --frames frames; prints the
 * median, min and max time per frame, ns per joint and a checksum of every
 * output (so nothing is optimised away). Per-frame work allocates nothing.
 * The harness keeps its own per-frame cost small: slot times and weights
 * (and model_only's rotations) come from tables made beforehand
 * (FRAME_TABLE); model_only also prints the harness alone (its loop without
 * the call). crowd uses the library's hook (pose_character.h) on 1 to
 * --threads pthreads.
 *
 *   bench_anim [--runs 21] [--frames 2000] [--characters 1000] [--threads 2]
 *              [--only WORKLOAD] [--path mixer|pose] [--rig pab|synth40|synth400|robot|fox]
 *              [--data DIR] [--tol 0.1|1]   (--tol: only that compressed tolerance)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "animix/animix.h"
#include "animix/assimp.h"
#include "animix/compress.h"
#include "animix/gltf.h"
#include "animix/pose.h"
#include "animix/pose_character.h"
#include "track/track_internal.h"
#include "bench_stats.h"

#ifndef AMX_SOURCE_DIR
#define AMX_SOURCE_DIR "."
#endif

typedef struct options {
    unsigned runs, frames, characters, threads;
    const char *only, *data, *path, *rig, *tol;
} options;

static options g_opt = {21, 2000, 1000, 2, NULL, AMX_SOURCE_DIR "/../shared/data", NULL, NULL, NULL};

/* ---- timing and statistics ---- */

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void must(amx_result r, const amx_error *e, const char *what)
{
    if (r != AMX_OK) {
        fprintf(stderr, "bench_anim: %s: %s (%s)\n", what, amx_result_str(r), e ? e->message : "");
        exit(1);
    }
}

static bool wanted(const char *workload) { return !g_opt.only || strcmp(g_opt.only, workload) == 0; }
static bool path_wanted(int p) { return !g_opt.path || strcmp(g_opt.path, p == 0 ? "mixer" : "pose") == 0; }
static bool rig_wanted(const char *name) { return !g_opt.rig || strcmp(g_opt.rig, name) == 0; }

/* ---- rigs: a skeleton, an animation set and three animations with weights ---- */

/* Per-frame inputs are tabulated for FRAME_TABLE frames (they repeat after
 * 68 s of 60 Hz frames), so the timed loop does no fmodf / sinf of its own. */
#define FRAME_TABLE 4096u

typedef struct rig {
    char name[32];
    char source[160];
    const amx_skeleton *skeleton;
    const amx_animation_set *set;
    uint32_t anims[3];
    float weights[3];
    float durations[3];
    float units_per_meter; /* the skeleton's length unit, for the compressed clips' tolerances */
    float (*inputs)[2][FRAME_TABLE]; /* [8 slots][time, weight][frame % FRAME_TABLE] (frame_time, frame_weight) */
    amx_skeleton *own_skeleton;
    amx_animation_set *own_set;
    amx_asset *asset;
} rig;

static float clip_duration(const amx_animation_set *set, uint32_t a)
{
    const amx_animation *anim = amx_animation_set_animation(set, a);
    float d = amx_animation_end(anim) - amx_animation_begin(anim);
    return d > 0.0f ? d : 1.0f;
}

/* Slot times at frame f: each clip advances 1/60 s per frame, wrapped; slot
 * weights change every frame (a slow oscillation around the rig's weights). */
static void finish_rig(rig *r)
{
    for (int i = 0; i < 3; i++)
        r->durations[i] = clip_duration(r->set, r->anims[i]);
    r->inputs = (float(*)[2][FRAME_TABLE])malloc(8 * sizeof *r->inputs);
    for (unsigned s = 0; s < 8; s++)
        for (unsigned f = 0; f < FRAME_TABLE; f++) {
            r->inputs[s][0][f] = fmodf((float)f / 60.0f + 0.1f * (float)s, r->durations[s % 3]);
            r->inputs[s][1][f] = r->weights[s % 3] * (1.0f + 0.5f * sinf((float)f * 0.01f + (float)s));
        }
}

/* A LINEAR track of n keys at k / 30 s: channel 0 pos, 1 rotation, 2 scale. */
static amx_track *synthetic_track(unsigned bone, int channel, unsigned n, float freq)
{
    float *times = (float *)malloc(n * sizeof *times);
    amx_vec3 *v3 = (amx_vec3 *)malloc(n * sizeof *v3);
    amx_quat *q = (amx_quat *)malloc(n * sizeof *q);
    for (unsigned k = 0; k < n; k++) {
        float t = (float)k / 30.0f, phase = (float)bone * 0.37f + t * 6.2831853f * freq;
        times[k] = t;
        v3[k] = amx_vec3_make(sinf(phase) * 0.1f, 1.0f + cosf(phase) * 0.05f, (float)bone * 0.01f);
        if (channel == 2)
            v3[k] = amx_vec3_make(1.0f, 1.0f + 0.01f * sinf(phase), 1.0f);
        q[k] = amx_quat_from_angle_axis(amx_vec3_make(0.3f, 1.0f, 0.1f), 0.5f * sinf(phase));
    }
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = channel == 1 ? AMX_TYPE_QUAT : AMX_TYPE_VEC3;
    d.key_count = n;
    d.times = times;
    if (channel == 1)
        d.values.q = q;
    else
        d.values.v3 = v3;
    amx_track *track = NULL;
    amx_error e;
    must(amx_track_create(&d, NULL, &track, &e), &e, "track");
    free(times), free(v3), free(q);
    return track;
}

static amx_animation *synthetic_animation(const char *name, unsigned bones, unsigned keys, float freq)
{
    static const char *const suffix[3] = {"pos", "rotquat", "scale"};
    unsigned count = bones * 3;
    char(*names)[32] = malloc(count * sizeof *names);
    const char **ptrs = (const char **)malloc(count * sizeof *ptrs);
    amx_track **tracks = (amx_track **)malloc(count * sizeof *tracks);
    for (unsigned b = 0; b < bones; b++)
        for (int c = 0; c < 3; c++) {
            unsigned i = b * 3 + (unsigned)c;
            snprintf(names[i], sizeof names[i], "Bone%03u.%s", b, suffix[c]);
            ptrs[i] = names[i];
            tracks[i] = synthetic_track(b, c, keys, freq);
        }
    amx_error e;
    amx_animation_desc ad = {name, ptrs, tracks, count, false, 0.0f};
    amx_animation *anim = NULL;
    must(amx_animation_create(&ad, NULL, &anim, &e), &e, "animation");
    free(names), free(ptrs), free(tracks);
    return anim;
}

/* A humanoid-like tree of `bones` bones: a spine chain with limbs of 4 bones. */
static amx_skeleton *synthetic_skeleton(unsigned bones)
{
    amx_bone_desc *desc = (amx_bone_desc *)calloc(bones, sizeof *desc);
    char(*names)[32] = malloc(bones * sizeof *names);
    for (unsigned b = 0; b < bones; b++) {
        snprintf(names[b], sizeof names[b], "Bone%03u", b);
        desc[b].name = names[b];
        desc[b].parent = b == 0 ? -1 : (b % 4 == 1 ? (int32_t)(b / 8) * 4 : (int32_t)b - 1);
        if (desc[b].parent >= (int32_t)b)
            desc[b].parent = (int32_t)b - 1;
        desc[b].pos = amx_vec3_make(0.0f, 0.1f, 0.02f);
        desc[b].rot = amx_quat_identity();
    }
    amx_skeleton *s = NULL;
    amx_error e;
    must(amx_skeleton_create(desc, bones, NULL, &s, &e), &e, "skeleton");
    free(desc), free(names);
    return s;
}

/* Synthetic rig: 3 clips of `keys` keys at 30 fps (walk, jog, run frequencies). */
static void synthetic_rig(rig *r, const char *name, unsigned bones, unsigned keys)
{
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", name);
    snprintf(r->source, sizeof r->source, "synthetic %u bones, 3 clips x %u keys at 30 fps", bones, keys);
    amx_animation *anims[3] = {synthetic_animation("walk", bones, keys, 0.75f),
                               synthetic_animation("jog", bones, keys, 1.0f),
                               synthetic_animation("run", bones, keys, 1.5f)};
    amx_animation_set_desc sd = {anims, 3, NULL, 0};
    amx_error e;
    must(amx_animation_set_create(&sd, NULL, &r->own_set, &e), &e, "set");
    r->own_skeleton = synthetic_skeleton(bones);
    r->skeleton = r->own_skeleton;
    r->set = r->own_set;
    for (uint32_t i = 0; i < 3; i++)
        r->anims[i] = i;
    r->weights[0] = 0.5f, r->weights[1] = 0.3f, r->weights[2] = 0.2f;
    r->units_per_meter = 1.0f;
    finish_rig(r);
}

/* A copy of an animation under a new name (its tracks rebuilt). */
static amx_animation *copy_animation(const amx_animation *src, const char *name)
{
    uint32_t n = amx_animation_track_count(src);
    const char **names = (const char **)malloc(n * sizeof *names);
    amx_track **tracks = (amx_track **)malloc(n * sizeof *tracks);
    amx_error e;
    for (uint32_t i = 0; i < n; i++) {
        amx_track_desc d;
        names[i] = amx_animation_track_name(src, i);
        amx_track_get_desc(amx_animation_track(src, i), &d);
        must(amx_track_create(&d, NULL, &tracks[i], &e), &e, "track copy");
    }
    amx_animation_desc ad = {name, names, tracks, n, false, 0.0f};
    amx_animation *out = NULL;
    must(amx_animation_create(&ad, NULL, &out, &e), &e, "animation copy");
    free(names), free(tracks);
    return out;
}

/* The subtree of `root` as a skeleton of its own (parents remapped). */
static amx_skeleton *subtree_skeleton(const amx_skeleton *s, const char *root)
{
    uint32_t r, n = amx_skeleton_bone_count(s), count = 0;
    amx_error e;
    must(amx_skeleton_find_bone(s, root, &r), NULL, "subtree root");
    amx_bone_desc *desc = (amx_bone_desc *)calloc(n, sizeof *desc);
    int32_t *map = (int32_t *)malloc(n * sizeof *map);
    for (uint32_t i = 0; i < n; i++) {
        map[i] = -1;
        if (!amx_skeleton_is_descendant(s, i, r))
            continue;
        amx_skeleton_bone(s, i, &desc[count]);
        desc[count].parent = i == r ? -1 : map[amx_skeleton_bone_parent(s, i)];
        desc[count].inverse_bind = NULL;
        map[i] = (int32_t)count++;
    }
    amx_skeleton *out = NULL;
    must(amx_skeleton_create(desc, count, NULL, &out, &e), &e, "subtree skeleton");
    free(desc), free(map);
    return out;
}

/* ProAnimationBank walk / jog / run through Assimp, the Hips subtree. */
static bool pab_rig(rig *r)
{
    static const char *const clips[3] = {"walk", "jog", "run"};
    memset(r, 0, sizeof *r);
    if (!amx_assimp_available())
        return false;
    amx_animation *anims[3];
    amx_asset *assets[3];
    for (int i = 0; i < 3; i++) {
        char path[512];
        amx_error e;
        snprintf(path, sizeof path, "%s/fbx/%s.fbx", g_opt.data, clips[i]);
        if (amx_assimp_load_file(path, NULL, &assets[i], &e) != AMX_OK) {
            for (int j = 0; j < i; j++)
                amx_asset_free(assets[j]), amx_animation_free(anims[j]);
            return false;
        }
        const amx_animation_set *set = amx_asset_animation_set(assets[i]);
        anims[i] = copy_animation(amx_animation_set_animation(set, 0), clips[i]);
    }
    amx_error e;
    amx_animation_set_desc sd = {anims, 3, NULL, 0};
    must(amx_animation_set_create(&sd, NULL, &r->own_set, &e), &e, "pab set");
    r->own_skeleton = subtree_skeleton(amx_asset_skeleton(assets[0], 0), "Hips");
    for (int i = 0; i < 3; i++)
        amx_asset_free(assets[i]);
    snprintf(r->name, sizeof r->name, "pab");
    snprintf(r->source, sizeof r->source, "fbx/{walk,jog,run}.fbx via Assimp, Hips subtree");
    r->skeleton = r->own_skeleton;
    r->set = r->own_set;
    for (uint32_t i = 0; i < 3; i++)
        r->anims[i] = i;
    r->weights[0] = 0.5f, r->weights[1] = 0.3f, r->weights[2] = 0.2f;
    r->units_per_meter = 100.0f; /* ProAnimationBank: centimetres */
    finish_rig(r);
    return true;
}

static bool gltf_rig(rig *r, const char *name, const char *file, const char *const clips[3], const float w[3],
                     float units_per_meter)
{
    char path[512];
    amx_error e;
    memset(r, 0, sizeof *r);
    snprintf(path, sizeof path, "%s/gltf/%s", g_opt.data, file);
    if (amx_gltf_load_file(path, NULL, NULL, &r->asset, &e) != AMX_OK) {
        fprintf(stderr, "bench_anim: %s: %s (skipped)\n", path, e.message);
        return false;
    }
    r->set = amx_asset_animation_set(r->asset);
    r->skeleton = amx_asset_skeleton(r->asset, 0);
    for (int i = 0; i < 3; i++) {
        must(amx_animation_set_find_animation(r->set, clips[i], &r->anims[i]), NULL, clips[i]);
        r->weights[i] = w[i];
    }
    snprintf(r->name, sizeof r->name, "%s", name);
    r->units_per_meter = units_per_meter;
    snprintf(r->source, sizeof r->source, "gltf/%s: %s/%s/%s at %.1f/%.1f/%.1f", file, clips[0], clips[1],
             clips[2], (double)w[0], (double)w[1], (double)w[2]);
    finish_rig(r);
    return true;
}

static void free_rig(rig *r)
{
    free(r->inputs);
    amx_asset_free(r->asset);
    amx_animation_set_free(r->own_set);
    amx_skeleton_free(r->own_skeleton);
}

/* ---- characters: one per path ---- */

/* Generic path: a mixer over the set driving a skeleton instance. */
typedef struct mixer_character {
    amx_mixer *mixer;
    amx_skeleton_instance *inst;
} mixer_character;

static void mixer_character_init(mixer_character *c, const rig *r, unsigned slots, bool per_bone)
{
    amx_mixer_desc md = {r->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    must(amx_mixer_create(&md, NULL, &c->mixer), NULL, "mixer");
    /* Model matrices only, as the pose path computes (local, world and skin skipped). */
    amx_skeleton_instance_desc id = {0.0f, AMX_SKELETON_SKIP_LOCAL | AMX_SKELETON_SKIP_WORLD | AMX_SKELETON_SKIP_SKIN};
    must(amx_skeleton_instance_create(r->skeleton, &id, NULL, &c->inst), NULL, "instance");
    must(amx_skeleton_instance_register(c->inst, c->mixer, NULL), NULL, "register");
    for (uint32_t s = 0; s < slots; s++) {
        must(amx_mixer_set_slot_animation(c->mixer, s, r->anims[s % 3]), NULL, "slot");
        if (!per_bone)
            continue;
        for (uint32_t b = 0; b < amx_skeleton_bone_count(r->skeleton); b++)
            for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
                int32_t ch = amx_skeleton_instance_channel(c->inst, b, (amx_transform_value)v);
                if (ch >= 0)
                    must(amx_mixer_set_channel_weight(c->mixer, s, (uint32_t)ch,
                                                      0.5f + 0.5f * sinf((float)b * 0.3f + (float)s)),
                         NULL, "channel weight");
            }
    }
}

static void mixer_character_free(mixer_character *c)
{
    amx_skeleton_instance_free(c->inst);
    amx_mixer_free(c->mixer);
}

/* Fast path: one clip per animation, one pose per slot, cursors, the blend output and matrices. */
typedef struct pose_character {
    amx_pose *slot_pose[8], *rest, *out;
    amx_track_cursor *cursors[8];
    amx_mat34 *model;
    float *bone_weights[8];
} pose_character;

typedef struct pose_rig {
    amx_pose_clip *clips[3];
} pose_rig;

static void pose_rig_init(pose_rig *p, const rig *r)
{
    for (int i = 0; i < 3; i++) {
        amx_error e;
        must(amx_pose_clip_create(r->skeleton, amx_animation_set_animation(r->set, r->anims[i]), NULL, NULL,
                                  &p->clips[i], &e),
             &e, "pose clip");
    }
}

static void pose_rig_free(pose_rig *p)
{
    for (int i = 0; i < 3; i++)
        amx_pose_clip_free(p->clips[i]);
}

/* Compressed path: the rig's three clips compressed at one tolerance. */
typedef struct comp_rig {
    const char *label; /* "0.1mm" or "1mm" (the rows' path column) */
    amx_compressed_clip *clips[3];
} comp_rig;

/* The two tolerances of the compressed workloads (see the top comment). */
static const struct comp_tolerance {
    const char *label, *tol;
    float mm, deg;
} g_comp_tolerances[2] = {{"0.1mm", "0.1", 0.0f, 0.0f}, {"1mm", "1", 1.0f, 0.5729387f /* atan(1/100) */}};

static bool comp_tolerance_wanted(int k) { return !g_opt.tol || strcmp(g_opt.tol, g_comp_tolerances[k].tol) == 0; }

/* Builds the three clips at tolerance k; prints their figures. */
static void comp_rig_init(comp_rig *p, const rig *r, int k)
{
    const struct comp_tolerance *tol = &g_comp_tolerances[k];
    amx_compress_options o;
    memset(&o, 0, sizeof o);
    o.units_per_meter = r->units_per_meter;
    o.max_position_error_mm = tol->mm;
    o.max_rotation_error_deg = tol->deg;
    p->label = tol->label;
    printf("# rig %s compressed at %s (options: units_per_meter %g, max_position_error_mm %g, "
           "max_rotation_error_deg %g, tip_distance_mm 0 = 100):",
           r->name, tol->label, (double)o.units_per_meter, (double)o.max_position_error_mm,
           (double)o.max_rotation_error_deg);
    for (int i = 0; i < 3; i++) {
        amx_error e;
        amx_compress_report rep;
        amx_compressed_stats st;
        double t0 = now_seconds();
        must(amx_compressed_clip_create(r->skeleton, amx_animation_set_animation(r->set, r->anims[i]), NULL, &o, NULL,
                                        &p->clips[i], &rep, &e),
             &e, "compressed clip");
        amx_compressed_clip_stats(p->clips[i], &st);
        printf(" [%zu bytes, %.2f B/src key, %u+%u+%u anim/const/rest, max %.4f mm %.4f deg, %.0f ms]", st.bytes,
               st.bytes_per_source_key, st.animated_channels, st.constant_channels, st.rest_channels,
               rep.max_position_error_mm, rep.max_rotation_error_deg, (now_seconds() - t0) * 1e3);
    }
    printf("\n");
}

static void comp_rig_free(comp_rig *p)
{
    for (int i = 0; i < 3; i++)
        amx_compressed_clip_free(p->clips[i]);
}

static void pose_character_init(pose_character *c, const rig *r, const pose_rig *p, unsigned slots, bool per_bone)
{
    uint32_t n = amx_skeleton_bone_count(r->skeleton);
    memset(c, 0, sizeof *c);
    must(amx_pose_create(n, r->skeleton, NULL, &c->rest), NULL, "pose");
    must(amx_pose_create(n, r->skeleton, NULL, &c->out), NULL, "pose");
    c->model = (amx_mat34 *)calloc(n, sizeof *c->model);
    for (unsigned s = 0; s < slots; s++) {
        must(amx_pose_create(n, r->skeleton, NULL, &c->slot_pose[s]), NULL, "pose");
        c->cursors[s] = (amx_track_cursor *)calloc(amx_pose_clip_cursor_count(p->clips[s % 3]) + 1u,
                                                   sizeof(amx_track_cursor));
        if (per_bone) {
            c->bone_weights[s] = (float *)malloc(n * sizeof(float));
            for (uint32_t b = 0; b < n; b++)
                c->bone_weights[s][b] = 0.5f + 0.5f * sinf((float)b * 0.3f + (float)s);
        }
    }
}

static void pose_character_free(pose_character *c)
{
    for (int s = 0; s < 8; s++) {
        amx_pose_free(c->slot_pose[s]);
        free(c->cursors[s]);
        free(c->bone_weights[s]);
    }
    amx_pose_free(c->rest);
    amx_pose_free(c->out);
    free(c->model);
}

/* ---- one frame of each workload ---- */

/* The inputs of slot `slot` at frame `frame` (finish_rig). */
static float frame_time(const rig *r, unsigned slot, unsigned frame) { return r->inputs[slot][0][frame % FRAME_TABLE]; }
static float frame_weight(const rig *r, unsigned slot, unsigned frame)
{
    return r->inputs[slot][1][frame % FRAME_TABLE];
}

static double model_checksum(const amx_mat34 *m, uint32_t n)
{
    double sum = 0.0;
    for (uint32_t i = 0; i < n; i++)
        sum += (double)m[i].m[9] + (double)m[i].m[0] * 0.5 + (double)m[i].m[10] * 0.25;
    return sum;
}

static double pose_checksum(const amx_pose *p)
{
    double sum = 0.0;
    for (uint32_t i = 0; i < p->bone_count; i++)
        sum += (double)p->translations[i].x + (double)p->rotations[i].w + (double)p->scales[i].y;
    return sum;
}

static double instance_pose_checksum(amx_skeleton_instance *inst, uint32_t n)
{
    double sum = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const amx_value *v = amx_skeleton_instance_bone(inst, i)->animatable.values;
        sum += (double)v[AMX_TRANSFORM_POS].as.v3.x + (double)v[AMX_TRANSFORM_ROTQUAT].as.q.w +
               (double)v[AMX_TRANSFORM_SCALE].as.v3.y;
    }
    return sum;
}

/* Times for sample_random: a fixed pseudo-random sequence (LCG) over the clip. */
#define RANDOM_TIMES 4096
static float g_random_u[RANDOM_TIMES];

static void init_random_times(void)
{
    uint32_t x = 12345u;
    for (unsigned i = 0; i < RANDOM_TIMES; i++) {
        x = x * 1664525u + 1013904223u;
        g_random_u[i] = (float)(x >> 8) / 16777216.0f;
    }
}

typedef enum path { PATH_MIXER, PATH_POSE, PATH_COMPRESSED } path;

typedef struct frame_ctx {
    const rig *r;
    path p;
    unsigned slots;
    bool random, model;
    mixer_character mc;
    pose_character pc;
    const pose_rig *pr;
    const comp_rig *cr;                /* PATH_COMPRESSED: the clips */
    amx_compressed_context *cctx[8];   /* PATH_COMPRESSED: one context per slot */
    double checksum;
} frame_ctx;

static void mixer_frame(frame_ctx *c, unsigned f)
{
    uint32_t n = amx_skeleton_bone_count(c->r->skeleton);
    for (unsigned s = 0; s < c->slots; s++) {
        float t = c->random ? g_random_u[f % RANDOM_TIMES] * c->r->durations[s % 3] : frame_time(c->r, s, f);
        (void)amx_mixer_set_slot_time(c->mc.mixer, s, t);
        if (c->slots > 1)
            (void)amx_mixer_set_slot_weight(c->mc.mixer, s, frame_weight(c->r, s, f));
    }
    amx_mixer_eval(c->mc.mixer, AMX_EVAL_DETAIL);
    if (c->model) {
        amx_skeleton_instance_compute(c->mc.inst, NULL);
        c->checksum += model_checksum(amx_skeleton_instance_model_matrices(c->mc.inst), n);
    } else {
        c->checksum += instance_pose_checksum(c->mc.inst, n);
    }
}

static void pose_frame(frame_ctx *c, unsigned f)
{
    pose_character *pc = &c->pc;
    amx_pose_layer layers[8];
    for (unsigned s = 0; s < c->slots; s++) {
        float t = c->random ? g_random_u[f % RANDOM_TIMES] * c->r->durations[s % 3] : frame_time(c->r, s, f);
        if (c->p == PATH_COMPRESSED)
            amx_compressed_clip_sample(c->cr->clips[s % 3], t, c->cctx[s], pc->slot_pose[s]);
        else
            amx_pose_sample(c->pr->clips[s % 3], t, pc->cursors[s], pc->slot_pose[s]);
        layers[s].pose = pc->slot_pose[s];
        layers[s].weight = frame_weight(c->r, s, f);
        layers[s].bone_weights = pc->bone_weights[s];
    }
    if (!c->model) {
        c->checksum += pose_checksum(pc->slot_pose[0]);
        return;
    }
    amx_pose_blend(layers, c->slots, pc->rest, pc->out);
    amx_pose_to_model(c->r->skeleton, pc->out, pc->model);
    c->checksum += model_checksum(pc->model, pc->out->bone_count);
}

static void run_frame(frame_ctx *c, unsigned f)
{
    if (c->p == PATH_MIXER)
        mixer_frame(c, f);
    else
        pose_frame(c, f);
}

static const char *path_name(const frame_ctx *c)
{
    return c->p == PATH_MIXER ? "mixer" : c->p == PATH_POSE ? "pose" : c->cr->label;
}

static void print_header(void)
{
    printf("%-20s %-10s %-5s %6s %11s %11s %11s %9s  %s\n", "workload", "rig", "path", "joints", "median_ns",
           "min_ns", "max_ns", "ns/joint", "checksum");
}

static void print_row(const char *workload, const char *rig_name, const char *p, uint32_t joints, stats s,
                      double checksum)
{
    printf("%-20s %-10s %-5s %6u %11.1f %11.1f %11.1f %9.2f  %.6g\n", workload, rig_name, p, (unsigned)joints,
           s.median, s.min, s.max, s.median / (double)joints, checksum);
    fflush(stdout);
}

/* Warm-up (one run), then runs x frames; ns per frame. */
static void measure_frames(const char *workload, frame_ctx *c)
{
    double *per = (double *)malloc(g_opt.runs * sizeof *per);
    unsigned frame = 0;
    for (unsigned f = 0; f < g_opt.frames; f++)
        run_frame(c, frame++);
    c->checksum = 0.0;
    for (unsigned r = 0; r < g_opt.runs; r++) {
        double t0 = now_seconds();
        for (unsigned f = 0; f < g_opt.frames; f++)
            run_frame(c, frame++);
        per[r] = (now_seconds() - t0) * 1e9 / (double)g_opt.frames;
    }
    print_row(workload, c->r->name, path_name(c), amx_skeleton_bone_count(c->r->skeleton),
              stats_of(per, g_opt.runs), c->checksum);
    free(per);
}

static void frame_workload(const char *workload, const rig *r, const pose_rig *pr, unsigned slots, bool random,
                           bool model, bool per_bone)
{
    for (int p = 0; p < 2; p++) {
        if (!path_wanted(p))
            continue;
        frame_ctx c;
        memset(&c, 0, sizeof c);
        c.r = r, c.p = (path)p, c.slots = slots, c.random = random, c.model = model, c.pr = pr;
        if (c.p == PATH_MIXER)
            mixer_character_init(&c.mc, r, slots, per_bone);
        else
            pose_character_init(&c.pc, r, pr, slots, per_bone);
        measure_frames(workload, &c);
        if (c.p == PATH_MIXER)
            mixer_character_free(&c.mc);
        else
            pose_character_free(&c.pc);
    }
}

/* The compressed form of a frame workload: the pose path's frames with
 * amx_compressed_clip_sample (one context per slot) instead of amx_pose_sample. */
static void comp_workload(const char *workload, const rig *r, const pose_rig *pr, const comp_rig *cr, unsigned slots,
                          bool random, bool model)
{
    frame_ctx c;
    memset(&c, 0, sizeof c);
    c.r = r, c.p = PATH_COMPRESSED, c.slots = slots, c.random = random, c.model = model, c.pr = pr, c.cr = cr;
    pose_character_init(&c.pc, r, pr, slots, false);
    for (unsigned s = 0; s < slots; s++)
        must(amx_compressed_context_create(cr->clips[s % 3], NULL, &c.cctx[s]), NULL, "compressed context");
    measure_frames(workload, &c);
    for (unsigned s = 0; s < slots; s++)
        amx_compressed_context_free(c.cctx[s]);
    pose_character_free(&c.pc);
}

/* csample_forward, csample_random, cmix3_model at both tolerances (not on --path mixer). */
static void comp_workloads(const rig *r, const pose_rig *pr)
{
    if (g_opt.path && strcmp(g_opt.path, "mixer") == 0)
        return;
    if (!wanted("csample_forward") && !wanted("csample_random") && !wanted("cmix3_model"))
        return;
    for (int k = 0; k < 2; k++) {
        if (!comp_tolerance_wanted(k))
            continue;
        comp_rig cr;
        comp_rig_init(&cr, r, k);
        if (wanted("csample_forward"))
            comp_workload("csample_forward", r, pr, &cr, 1, false, false);
        if (wanted("csample_random"))
            comp_workload("csample_random", r, pr, &cr, 1, true, false);
        if (wanted("cmix3_model"))
            comp_workload("cmix3_model", r, pr, &cr, 3, false, true);
        comp_rig_free(&cr);
    }
}

static void playlist_ik(const rig *r);

static void rig_workloads(const rig *r, bool all)
{
    if (!rig_wanted(r->name))
        return;
    pose_rig pr;
    pose_rig_init(&pr, r);
    unsigned separate[3];
    size_t separate_bytes[3];
    for (int i = 0; i < 3; i++) {
        amx_pose_clip_options o = {NULL, AMX_POSE_CLIP_SEPARATE_TIMELINES, 0};
        amx_pose_clip *c = NULL;
        amx_error e;
        must(amx_pose_clip_create_with_options(r->skeleton, amx_animation_set_animation(r->set, r->anims[i]), &o,
                                               NULL, &c, &e),
             &e, "pose clip");
        separate[i] = amx_pose_clip_timeline_count(c);
        separate_bytes[i] = amx_pose_clip_size(c);
        amx_pose_clip_free(c);
    }
    printf("# rig %s: %s; %u joints; clips %.3f/%.3f/%.3f s; key timelines per clip %u/%u/%u (merged from "
           "%u/%u/%u); pose clip bytes %zu/%zu/%zu (separate timelines %zu/%zu/%zu)\n",
           r->name, r->source, (unsigned)amx_skeleton_bone_count(r->skeleton), (double)r->durations[0],
           (double)r->durations[1], (double)r->durations[2], (unsigned)amx_pose_clip_timeline_count(pr.clips[0]),
           (unsigned)amx_pose_clip_timeline_count(pr.clips[1]), (unsigned)amx_pose_clip_timeline_count(pr.clips[2]),
           separate[0], separate[1], separate[2], amx_pose_clip_size(pr.clips[0]), amx_pose_clip_size(pr.clips[1]),
           amx_pose_clip_size(pr.clips[2]), separate_bytes[0], separate_bytes[1], separate_bytes[2]);
    /* robot and fox (all false) sample alone only when asked (--only), as the compressed workloads' reference */
    if ((all || g_opt.only) && wanted("sample_forward"))
        frame_workload("sample_forward", r, &pr, 1, false, false, false);
    if ((all || g_opt.only) && wanted("sample_random"))
        frame_workload("sample_random", r, &pr, 1, true, false, false);
    if (wanted("mix3_model"))
        frame_workload("mix3_model", r, &pr, 3, false, true, false);
    if (all && wanted("mix8_perbone_model"))
        frame_workload("mix8_perbone_model", r, &pr, 8, false, true, true);
    comp_workloads(r, &pr);
    playlist_ik(r);
    pose_rig_free(&pr);
}

/* ---- playlist_ik: the seed's API end to end on the mixer path ---- */

/* The first child of bone b after it, or UINT32_MAX. */
static uint32_t first_child(const amx_skeleton *s, uint32_t b)
{
    for (uint32_t c = b + 1; c < amx_skeleton_bone_count(s); c++)
        if (amx_skeleton_bone_parent(s, c) == (int32_t)b)
            return c;
    return UINT32_MAX;
}

static bool is_leg_name(const char *name, const char *side)
{
    static const char *const words[] = {"UpLeg", "Thigh", "UpperLeg", "Leg", "leg", "thigh"};
    if (!strstr(name, side))
        return false;
    for (size_t w = 0; w < sizeof words / sizeof words[0]; w++)
        if (strstr(name, words[w]))
            return true;
    return false;
}

/* A chain start -> child -> grandchild for a leg: the first bone whose name has
 * `side` and a leg word, with a child and a grandchild; else (a rig without
 * such names) the first bone from `skip` on with a child and a grandchild. */
static bool find_leg(const amx_skeleton *s, const char *side, uint32_t skip, uint32_t chain[3])
{
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t b = pass ? skip : 0; b < amx_skeleton_bone_count(s); b++) {
            if (pass == 0 && !is_leg_name(amx_skeleton_bone_name(s, b), side))
                continue;
            uint32_t mid = first_child(s, b), end = mid == UINT32_MAX ? UINT32_MAX : first_child(s, mid);
            if (end == UINT32_MAX)
                continue;
            chain[0] = b, chain[1] = mid, chain[2] = end;
            return true;
        }
    return false;
}

static void playlist_ik(const rig *r)
{
    if (!path_wanted(PATH_MIXER) || !wanted("playlist_ik"))
        return;
    uint32_t legs[2][3];
    if (!find_leg(r->skeleton, "Left", 0, legs[0]) || !find_leg(r->skeleton, "Right", legs[0][2] + 1, legs[1])) {
        printf("# playlist_ik %s: no two leg chains found, skipped\n", r->name);
        return;
    }
    mixer_character mc;
    mixer_character_init(&mc, r, 0, false);
    amx_playlist pl;
    amx_playlist_init(&pl, r->set);
    amx_ik_two_bone_job jobs[2];
    memset(jobs, 0, sizeof jobs);
    for (int k = 0; k < 2; k++) {
        jobs[k].instance = mc.inst;
        jobs[k].start_bone = legs[k][0], jobs[k].mid_bone = legs[k][1], jobs[k].end_bone = legs[k][2];
        jobs[k].weight = 1.0f;
    }
    uint32_t n = amx_skeleton_bone_count(r->skeleton);
    double *per = (double *)malloc(g_opt.runs * sizeof *per), checksum = 0.0, t = 0.0;
    uint32_t next = 1;
    unsigned frame = 0;
    must(amx_playlist_transition(&pl, r->anims[0], 0.0, 0.0f, AMX_WRAP_MODE_REPEAT, NULL), NULL, "transition");
    for (unsigned run = 0; run <= g_opt.runs; run++) {
        double t0 = now_seconds();
        for (unsigned f = 0; f < g_opt.frames; f++, frame++, t += 1.0 / 60.0) {
            if (frame % 120 == 0 && frame > 0) { /* every 2 s: cross-fade to the other animation over 0.5 s */
                uint32_t slot = 0;
                must(amx_playlist_transition(&pl, r->anims[next], t, 0.5f, AMX_WRAP_MODE_REPEAT, &slot), NULL,
                     "transition");
                must(amx_playlist_set_sync_group(&pl, slot, 0), NULL, "sync group");
                next = (next + 1) % 2;
            }
            must(amx_playlist_setup_mixer(&pl, mc.mixer, t), NULL, "setup");
            amx_mixer_eval(mc.mixer, AMX_EVAL_DETAIL);
            amx_skeleton_instance_compute(mc.inst, NULL);
            const amx_mat34 *m = amx_skeleton_instance_model_matrices(mc.inst);
            for (int k = 0; k < 2; k++) { /* the foot 2 cm up and forward of where the animation puts it */
                const float *foot = &m[legs[k][2]].m[9];
                jobs[k].target = amx_vec3_make(foot[0], foot[1] + 0.02f * (float)(1 + (frame & 1)), foot[2] + 0.01f);
                (void)amx_ik_two_bone_run(&jobs[k]);
            }
            amx_skeleton_instance_compute(mc.inst, NULL);
            checksum += model_checksum(amx_skeleton_instance_model_matrices(mc.inst), n);
        }
        if (run > 0)
            per[run - 1] = (now_seconds() - t0) * 1e9 / (double)g_opt.frames;
    }
    print_row("playlist_ik", r->name, "mixer", n, stats_of(per, g_opt.runs), checksum);
    free(per);
    mixer_character_free(&mc);
}

/* ---- model_only ---- */

static void model_only(unsigned bones)
{
    amx_skeleton *s = synthetic_skeleton(bones);
    amx_skeleton_instance *inst = NULL;
    amx_pose *pose = NULL;
    must(amx_skeleton_instance_create(s, NULL, NULL, &inst), NULL, "instance");
    must(amx_pose_create(bones, s, NULL, &pose), NULL, "pose");
    amx_mat34 *model = (amx_mat34 *)calloc(bones, sizeof *model);
    amx_quat turns[64]; /* the per-frame rotation of every bone, tabulated */
    for (unsigned k = 0; k < 64; k++)
        turns[k] = amx_quat_from_angle_axis(amx_vec3_make(0.0f, 1.0f, 0.0f), (float)k * 0.01f);
    char label[32];
    snprintf(label, sizeof label, "model_only");
    double pose_median = 0.0;
    /* p = 2: the pose loop without the amx_pose_to_model call (the harness's own cost). */
    for (int p = 0; p < 3; p++) {
        if (!path_wanted(p < 2 ? p : 1))
            continue;
        double *per = (double *)malloc(g_opt.runs * sizeof *per), checksum = 0.0;
        unsigned frame = 0;
        for (unsigned r = 0; r <= g_opt.runs; r++) {
            double t0 = now_seconds();
            for (unsigned f = 0; f < g_opt.frames; f++, frame++) {
                amx_quat q = turns[frame % 64];
                if (p == 0) {
                    /* Generic: every bone's rotation value changes, then the instance recomputes. */
                    for (unsigned b = 0; b < bones; b++)
                        (void)amx_transform_set_rot_quat(amx_skeleton_instance_bone(inst, b), q);
                    amx_skeleton_instance_compute(inst, NULL);
                    checksum += model_checksum(amx_skeleton_instance_model_matrices(inst), bones);
                } else {
                    for (unsigned b = 0; b < bones; b++)
                        pose->rotations[b] = q;
                    if (p == 1)
                        amx_pose_to_model(s, pose, model);
                    checksum += model_checksum(model, bones);
                }
            }
            if (r > 0)
                per[r - 1] = (now_seconds() - t0) * 1e9 / (double)g_opt.frames;
        }
        char rig_name[32];
        snprintf(rig_name, sizeof rig_name, "tree%u", bones);
        stats st = stats_of(per, g_opt.runs);
        if (p < 2)
            print_row(label, rig_name, p == 0 ? "mixer" : "pose", bones, st, checksum);
        if (p == 1)
            pose_median = st.median;
        else if (p == 2)
            printf("#   %s pose: harness alone (rotation writes + checksum) %.1f ns per frame, so the "
                   "amx_pose_to_model call takes about %.1f ns = %.2f ns/joint\n",
                   rig_name, st.median, pose_median - st.median, (pose_median - st.median) / (double)bones);
        free(per);
    }
    free(model);
    amx_pose_free(pose);
    amx_skeleton_instance_free(inst);
    amx_skeleton_free(s);
}

/* ---- crowd ----
 * mixer: one frame_ctx per character, threads over ranges of them.
 * pose: amx_pose_character (pose_character.h), the library's crowd hook: each
 * thread sets its range's layer inputs, then amx_pose_character_evaluate_range
 * on the range from amx_pose_range_split. Per-thread results on their own
 * cache lines. */

typedef struct crowd_job {
    frame_ctx *chars;                /* mixer path */
    amx_pose_character **characters; /* pose path */
    amx_pose_workspace *workspace;   /* pose path: this thread's */
    const rig *r;
    unsigned begin, end, frames, first_frame;
    _Alignas(64) double checksum;    /* written by this thread only, its own line */
    char pad[56];
} crowd_job;

static void *crowd_mixer_thread(void *arg)
{
    crowd_job *j = (crowd_job *)arg;
    for (unsigned f = 0; f < j->frames; f++)
        for (unsigned i = j->begin; i < j->end; i++)
            run_frame(&j->chars[i], j->first_frame + f + i);
    return NULL;
}

static void *crowd_pose_thread(void *arg)
{
    crowd_job *j = (crowd_job *)arg;
    uint32_t n = amx_skeleton_bone_count(j->r->skeleton);
    for (unsigned f = 0; f < j->frames; f++) {
        for (unsigned i = j->begin; i < j->end; i++) {
            unsigned frame = j->first_frame + f + i;
            for (uint32_t s = 0; s < 3; s++)
                (void)amx_pose_character_set_layer(j->characters[i], s, frame_time(j->r, s, frame),
                                                   frame_weight(j->r, s, frame), NULL);
        }
        amx_pose_character_evaluate_range(j->characters, j->begin, j->end, j->workspace);
        for (unsigned i = j->begin; i < j->end; i++)
            j->checksum += model_checksum(amx_pose_character_model(j->characters[i]), n);
    }
    return NULL;
}

/* Wall time of `frames` frames of every character split over `threads`
 * threads; adds the threads' checksums to *checksum. */
static double crowd_run(const crowd_job *proto, unsigned count, unsigned threads, void *(*fn)(void *),
                        amx_pose_workspace *const *workspaces, double *checksum)
{
    pthread_t tid[16];
    crowd_job jobs[16];
    double t0 = now_seconds();
    for (unsigned t = 0; t < threads; t++) {
        uint32_t b, e;
        amx_pose_range_split(count, threads, t, &b, &e);
        jobs[t] = *proto;
        jobs[t].begin = b, jobs[t].end = e, jobs[t].checksum = 0.0, jobs[t].workspace = workspaces[t];
        if (pthread_create(&tid[t], NULL, fn, &jobs[t]) != 0) {
            fprintf(stderr, "bench_anim: pthread_create failed\n");
            exit(1);
        }
    }
    for (unsigned t = 0; t < threads; t++)
        pthread_join(tid[t], NULL);
    double elapsed = now_seconds() - t0;
    for (unsigned t = 0; t < threads; t++)
        *checksum += jobs[t].checksum;
    return elapsed;
}

static void crowd(const rig *r)
{
    pose_rig pr;
    pose_rig_init(&pr, r);
    unsigned count = g_opt.characters, frames = 20;
    uint32_t n = amx_skeleton_bone_count(r->skeleton);
    frame_ctx *chars = (frame_ctx *)calloc(count, sizeof *chars);
    amx_pose_character **characters = (amx_pose_character **)calloc(count, sizeof *characters);
    amx_pose_workspace *workspaces[16] = {NULL};
    for (unsigned t = 0; t < g_opt.threads; t++)
        must(amx_pose_workspace_create(n, NULL, &workspaces[t]), NULL, "pose workspace");
    for (int p = 0; p < 2; p++) {
        if (!path_wanted(p))
            continue;
        size_t bytes = 0;
        for (unsigned i = 0; i < count; i++) {
            if (p == PATH_MIXER) {
                frame_ctx *c = &chars[i];
                c->r = r, c->p = PATH_MIXER, c->slots = 3, c->model = true, c->pr = &pr, c->checksum = 0.0;
                mixer_character_init(&c->mc, r, 3, false);
            } else {
                const amx_pose_clip *clips[3] = {pr.clips[0], pr.clips[1], pr.clips[2]};
                amx_pose_character_desc d = {r->skeleton, 3, clips};
                must(amx_pose_character_create(&d, NULL, &characters[i]), NULL, "pose character");
                bytes += amx_pose_character_size(characters[i]);
            }
        }
        if (p == PATH_POSE)
            printf("# crowd pose: %u amx_pose_character of %zu bytes (64-byte aligned blocks)\n", count,
                   bytes / count);
        void *(*fn)(void *) = p == PATH_MIXER ? crowd_mixer_thread : crowd_pose_thread;
        double single = 0.0;
        for (unsigned threads = 1; threads <= g_opt.threads; threads++) {
            double *per = (double *)malloc(g_opt.runs * sizeof *per), checksum = 0.0, warm = 0.0;
            crowd_job proto;
            memset(&proto, 0, sizeof proto);
            proto.chars = chars, proto.characters = characters, proto.r = r, proto.frames = 2;
            (void)crowd_run(&proto, count, threads, fn, workspaces, &warm);
            for (unsigned i = 0; i < count; i++)
                chars[i].checksum = 0.0;
            proto.frames = frames;
            for (unsigned run = 0; run < g_opt.runs; run++) {
                proto.first_frame = 100 + run * frames;
                per[run] = crowd_run(&proto, count, threads, fn, workspaces, &checksum) * 1e9 /
                           ((double)frames * (double)count);
            }
            for (unsigned i = 0; p == PATH_MIXER && i < count; i++)
                checksum += chars[i].checksum;
            stats st = stats_of(per, g_opt.runs);
            char label[48];
            snprintf(label, sizeof label, "crowd_%ut", threads);
            print_row(label, r->name, p == PATH_MIXER ? "mixer" : "pose", n, st, checksum);
            if (threads == 1)
                single = st.median;
            else
                printf("#   %s %u threads: %.2fx the 1-thread throughput (%u characters, ns per character-frame)\n",
                       p == PATH_MIXER ? "mixer" : "pose", threads, single / st.median, count);
            free(per);
        }
        for (unsigned i = 0; i < count; i++) {
            if (p == PATH_MIXER)
                mixer_character_free(&chars[i].mc);
            else
                amx_pose_character_free(characters[i]);
        }
    }
    for (unsigned t = 0; t < g_opt.threads; t++)
        amx_pose_workspace_free(workspaces[t]);
    free(chars);
    free(characters);
    pose_rig_free(&pr);
}

/* ---- size ---- */

/* Bytes per key of every track representation of the rig's three clips (the
 * track blocks as laid out in memory and in .amx files' track payloads). */
static void size_report(const rig *r)
{
    double bytes[2][2] = {{0}}, keys[2][2] = {{0}}; /* [vec3, quat][linear, other] */
    for (int i = 0; i < 3; i++) {
        const amx_animation *a = amx_animation_set_animation(r->set, r->anims[i]);
        for (uint32_t k = 0; k < amx_animation_track_count(a); k++) {
            const amx_track *t = amx_animation_track(a, k);
            amx_track_desc d;
            amx__track_shape shape;
            amx__track_layout layout;
            amx_track_get_desc(t, &d);
            if (!amx__track_shape_of(&d, &shape) || !amx__track_layout_compute(&shape, &layout))
                continue;
            int ty = t->type == AMX_TYPE_QUAT ? 1 : 0, kind = t->kind == AMX_TRACK_KIND_LINEAR ? 0 : 1;
            bytes[ty][kind] += (double)layout.size;
            keys[ty][kind] += (double)t->key_count;
        }
    }
    static const char *const ty_name[2] = {"vec3", "quat"}, *const kind_name[2] = {"linear", "other"};
    double all_b = 0.0, all_k = 0.0;
    for (int ty = 0; ty < 2; ty++)
        for (int k = 0; k < 2; k++) {
            if (keys[ty][k] == 0.0)
                continue;
            printf("size                 %-10s %s %s: %.0f keys, %.2f bytes/key (track blocks, incl. headers)\n",
                   r->name, kind_name[k], ty_name[ty], keys[ty][k], bytes[ty][k] / keys[ty][k]);
            all_b += bytes[ty][k], all_k += keys[ty][k];
        }
    printf("size                 %-10s all tracks: %.2f bytes/key (time 4 + value 12 or 16, no compression)\n",
           r->name, all_b / all_k);
}

/* ---- main ---- */

static void parse(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) {
            fprintf(stderr, "usage: bench_anim [--runs N] [--frames N] [--characters N] [--threads N] "
                            "[--only WORKLOAD] [--path mixer|pose] [--rig NAME] [--data DIR] [--tol 0.1|1]\n");
            exit(2);
        }
        i++;
        if (strcmp(a, "--runs") == 0)
            g_opt.runs = (unsigned)strtoul(v, NULL, 10);
        else if (strcmp(a, "--frames") == 0)
            g_opt.frames = (unsigned)strtoul(v, NULL, 10);
        else if (strcmp(a, "--characters") == 0)
            g_opt.characters = (unsigned)strtoul(v, NULL, 10);
        else if (strcmp(a, "--threads") == 0)
            g_opt.threads = (unsigned)strtoul(v, NULL, 10);
        else if (strcmp(a, "--only") == 0)
            g_opt.only = v;
        else if (strcmp(a, "--data") == 0)
            g_opt.data = v;
        else if (strcmp(a, "--path") == 0)
            g_opt.path = v;
        else if (strcmp(a, "--rig") == 0)
            g_opt.rig = v;
        else if (strcmp(a, "--tol") == 0)
            g_opt.tol = v;
    }
    if (g_opt.runs == 0)
        g_opt.runs = 1;
    if (g_opt.frames == 0)
        g_opt.frames = 1;
    if (g_opt.threads == 0 || g_opt.threads > 16)
        g_opt.threads = 2;
}

int main(int argc, char **argv)
{
    parse(argc, argv);
    init_random_times();
    printf("# bench_anim:");
    for (int i = 0; i < argc; i++)
        printf(" %s", argv[i]);
    printf("\n# runs %u, frames per run %u (+1 warm-up run), characters %u, threads 1..%u, data %s\n",
           g_opt.runs, g_opt.frames, g_opt.characters, g_opt.threads, g_opt.data);
    printf("# times: per frame (median, min, max over runs); animix %s\n", amx_version_string());
    print_header();
    rig main_rig, long_rig, robot, fox;
    if (!pab_rig(&main_rig))
        synthetic_rig(&main_rig, "synthetic", 67, 40);
    rig_workloads(&main_rig, true);
    if (wanted("sample_forward") || wanted("sample_random") || wanted("mix3_model") || wanted("mix8_perbone_model") ||
        wanted("csample_forward") || wanted("csample_random") || wanted("cmix3_model")) {
        rig short_synth;
        synthetic_rig(&short_synth, "synth40", 67, 40);
        rig_workloads(&short_synth, true);
        free_rig(&short_synth);
        synthetic_rig(&long_rig, "synth400", 67, 400);
        rig_workloads(&long_rig, true);
        free_rig(&long_rig);
    }
    static const char *const robot_clips[3] = {"Robot_Walking", "Robot_Running", "Robot_Idle"};
    static const char *const fox_clips[3] = {"Walk", "Run", "Survey"};
    static const float robot_w[3] = {0.5f, 0.3f, 0.2f}, fox_w[3] = {0.5f, 0.3f, 0.2f};
    if (gltf_rig(&robot, "robot", "robot.glb", robot_clips, robot_w, 1.0f)) {
        rig_workloads(&robot, false);
        if (wanted("size") && rig_wanted(robot.name))
            size_report(&robot);
        free_rig(&robot);
    }
    if (gltf_rig(&fox, "fox", "Fox.glb", fox_clips, fox_w, 100.0f /* cm, see bench_compress.c */)) {
        rig_workloads(&fox, false);
        if (wanted("size") && rig_wanted(fox.name))
            size_report(&fox);
        free_rig(&fox);
    }
    if (wanted("model_only")) {
        static const unsigned sizes[] = {20, 67, 200, 1000};
        for (unsigned i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
            model_only(sizes[i]);
    }
    if (wanted("crowd"))
        crowd(&main_rig);
    if (wanted("size") && rig_wanted(main_rig.name))
        size_report(&main_rig);
    free_rig(&main_rig);
    return 0;
}
