/* The animix tool's writer pipelines against the library called directly:
 * - `animix convert ANIMS --onto CHARACTER.glb --map FILE --retarget` on a
 *   character whose bones have other names and whose rest pose differs
 *   (offset root, longer bones, other rest rotations): every track read back
 *   from the output equals, at 65 times, amx_retarget_animation of the source
 *   onto the character's skeleton with the same pairs as its bone map;
 * - root-motion extraction output through `animix convert`;
 * - `animix mix ... --bake OUT.glb --rate 30` with weights, an offset,
 *   complementary bone masks and an additive slot: the baked file read back
 *   at every key time gives the pose of a mixer + play list + skeleton
 *   instance set up here by hand (the masks as an explicit weight template),
 *   and with --ik the joint composed by hand from the baked values is on its target.
 * The outputs stay in AMX_GLTF_OUT for the validator and three.js (tests/node).
 * AMX_CLI is the animix program; without it (tools not built) the tests skip. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim_fixtures.h"
#include "animix/amx_format.h"
#include "animix/animix.h"
#include "animix/gltf.h"
#include "harness.h"

#ifndef AMX_GLTF_OUT
#define AMX_GLTF_OUT "gltf_write_out"
#endif

/* ---- helpers ---- */

static amx_quat quat_axis(float x, float y, float z, float degrees)
{
    float h = 0.5f * degrees * 3.14159265f / 180.0f, s = sinf(h);
    return amx_quat_make(x * s, y * s, z * s, cosf(h));
}

static amx_track *linear_track(amx_type type, uint32_t n, const float *times, const void *values)
{
    amx_track_desc d = {0};
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = n;
    d.times = times;
    if (type == AMX_TYPE_QUAT)
        d.values.q = values;
    else
        d.values.v3 = values;
    amx_track *t = NULL;
    fixture_must(amx_track_create(&d, NULL, &t, NULL), "linear track");
    return t;
}

static const char *const chain_names[3] = {"Hips", "Spine", "Head"};
static const char *const character_names[3] = {"c:Hips", "c:Spine", "c:Head#1"};

/* Hips -> Spine -> Head (names[3]); `scale` lengthens the bones, `offset`
 * moves the root, `turn` adds rest rotations (the character's rest pose differs). */
static amx_skeleton *named_chain(const char *const *names, float scale, amx_vec3 offset, float turn)
{
    amx_bone_desc b[3];
    memset(b, 0, sizeof b);
    b[0].name = names[0], b[0].parent = -1;
    b[0].pos = amx_vec3_make(offset.x, 1.0f * scale + offset.y, offset.z);
    b[0].rot = quat_axis(0, 1, 0, turn);
    b[1].name = names[1], b[1].parent = 0, b[1].pos = amx_vec3_make(0, 0.5f * scale, 0);
    b[1].rot = quat_axis(0, 0, 1, 1.5f * turn);
    b[2].name = names[2], b[2].parent = 1, b[2].pos = amx_vec3_make(0, 0.3f * scale, 0);
    b[2].rot = quat_axis(1, 0, 0, 20.0f - turn);
    amx_skeleton *s = NULL;
    fixture_must(amx_skeleton_create(b, 3, NULL, &s, NULL), "skeleton");
    return s;
}

static amx_skeleton *chain(float scale, amx_vec3 offset, float turn)
{
    return named_chain(chain_names, scale, offset, turn);
}

static amx_asset *asset_of(amx_animation_set *set, amx_skeleton *skel)
{
    const char *name = "body";
    amx_asset_desc d = {set, &skel, &name, skel ? 1u : 0u};
    amx_asset *asset = NULL;
    fixture_must(amx_asset_create(&d, NULL, &asset, NULL), "asset");
    return asset;
}

static bool save_amx(const amx_asset *asset, const char *path)
{
    amx_buffer b = {0};
    amx_error err = {0};
    amx_result r = amx_asset_save_binary(asset, NULL, &b, &err);
    if (r == AMX_OK)
        r = amx_write_file(path, b.data, b.size, &err);
    amx_buffer_free(&b);
    CHECK_MSG(r == AMX_OK, "%s: %s", path, err.message);
    return r == AMX_OK;
}

static bool cli_built(void)
{
#ifdef AMX_CLI
    return true;
#else
    printf("  skipped: the animix tool is not built\n");
    return false;
#endif
}

/* Runs `AMX_CLI <args>` (stdout to a log); true on exit status 0. */
static bool run_cli(const char *args)
{
#ifdef AMX_CLI
    char command[8192];
    snprintf(command, sizeof command, "'%s' %s >'%s/cli.log' 2>&1", AMX_CLI, args, AMX_GLTF_OUT);
    int status = system(command);
    CHECK_MSG(status == 0, "animix %s: status %d (see %s/cli.log)", args, status, AMX_GLTF_OUT);
    return status == 0;
#else
    (void)args;
    return false;
#endif
}

static amx_asset *load_glb(const char *path)
{
    amx_asset *asset = NULL;
    amx_error err = {0};
    CHECK_MSG(amx_gltf_load_file(path, NULL, NULL, &asset, &err) == AMX_OK, "%s: %s", path, err.message);
    return asset;
}

/* Largest component difference of two values (quaternions up to sign). */
static double value_difference(const amx_value *a, const amx_value *b)
{
    const float *x = &a->as.v3.x, *y = &b->as.v3.x;
    int n = a->type == AMX_TYPE_QUAT ? 4 : 3;
    double same = 0.0, flipped = 0.0;
    if (a->type == AMX_TYPE_QUAT)
        x = &a->as.q.x, y = &b->as.q.x;
    for (int i = 0; i < n; i++) {
        same = fmax(same, fabs((double)x[i] - (double)y[i]));
        flipped = fmax(flipped, fabs((double)x[i] + (double)y[i]));
    }
    return a->type == AMX_TYPE_QUAT ? fmin(same, flipped) : same;
}

static double track_difference(const amx_track *a, const amx_track *b, float t)
{
    amx_value va, vb;
    if (amx_track_eval(a, t, NULL, &va) != AMX_OK || amx_track_eval(b, t, NULL, &vb) != AMX_OK || va.type != vb.type)
        return (double)INFINITY;
    return value_difference(&va, &vb);
}

static const amx_animation *animation_named(const amx_asset *asset, const char *name)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    uint32_t index;
    return amx_animation_set_find_animation(set, name, &index) == AMX_OK ? amx_animation_set_animation(set, index)
                                                                         : NULL;
}

/* ---- --onto --retarget ---- */

/* "wave": the root rises and turns, the spine bends and comes back, the head nods. */
static amx_animation *wave(void)
{
    static const float t3[3] = {0.0f, 0.5f, 1.0f};
    const amx_vec3 pos[3] = {{0, 1, 0}, {0.1f, 1.2f, 0.05f}, {0, 1, 0}};
    const amx_quat hips[3] = {quat_axis(0, 1, 0, 0), quat_axis(0, 1, 0, 40), quat_axis(0, 1, 0, 10)};
    const amx_quat spine[3] = {quat_axis(0, 0, 1, 0), quat_axis(0, 0, 1, 30), quat_axis(0, 0, 1, -20)};
    const amx_quat head[3] = {quat_axis(1, 0, 0, 20), quat_axis(1, 0, 0, -15), quat_axis(1, 0, 0, 35)};
    const char *names[4] = {"Head.rotquat", "Hips.pos", "Hips.rotquat", "Spine.rotquat"};
    amx_track *tracks[4] = {linear_track(AMX_TYPE_QUAT, 3, t3, head), linear_track(AMX_TYPE_VEC3, 3, t3, pos),
                            linear_track(AMX_TYPE_QUAT, 3, t3, hips), linear_track(AMX_TYPE_QUAT, 3, t3, spine)};
    return fx_animation("wave", 4, names, tracks);
}

TEST(retarget_onto_a_character_with_another_rest_pose)
{
    if (!cli_built())
        return;
    amx_animation *src_anim = wave();
    amx_asset *source = asset_of(fx_set(1, &src_anim, 0, NULL), chain(1.0f, amx_vec3_make(0, 0, 0), 0.0f));
    amx_skeleton *target = named_chain(character_names, 2.0f, amx_vec3_make(0.2f, 0.1f, -0.5f), 25.0f);
    amx_asset *character = asset_of(fx_set(0, NULL, 0, NULL), target);
    char src_path[4352], char_path[4352], out_path[4352], map_path[4352], args[20480];
    snprintf(src_path, sizeof src_path, "%s/made_retarget_source.amx", AMX_GLTF_OUT);
    snprintf(char_path, sizeof char_path, "%s/made_retarget_character.glb", AMX_GLTF_OUT);
    snprintf(out_path, sizeof out_path, "%s/made_retarget_onto.glb", AMX_GLTF_OUT);
    snprintf(map_path, sizeof map_path, "%s/made_retarget.map", AMX_GLTF_OUT);
    amx_error err = {0};
    CHECK_MSG(amx_gltf_write_file(character, char_path, NULL, NULL, NULL, &err) == AMX_OK, "%s", err.message);
    FILE *map = fopen(map_path, "w");
    CHECK(map != NULL);
    if (map) {
        fprintf(map, "# the chain onto the character\n");
        for (int b = 0; b < 3; b++)
            fprintf(map, "%s%s\t%s\n", b == 1 ? "  " : "", chain_names[b], character_names[b]);
        CHECK(fclose(map) == 0);
    }
    snprintf(args, sizeof args, "convert '%s' --onto '%s' --map '%s' --retarget -o '%s'", src_path, char_path,
             map_path, out_path);
    amx_asset *back = save_amx(source, src_path) && run_cli(args) ? load_glb(out_path) : NULL;
    /* the API called directly: the same source onto the skeleton built here, paired by its bone map */
    amx_retarget_bone_pair pairs[3];
    for (int b = 0; b < 3; b++)
        pairs[b] = (amx_retarget_bone_pair){chain_names[b], character_names[b]};
    amx_retarget_desc d = {0};
    d.source = amx_asset_skeleton(source, 0);
    d.target = target;
    d.animation = src_anim;
    d.bone_map = pairs;
    d.bone_map_count = 3;
    d.map_only = true;
    amx_animation *expected = NULL;
    CHECK_RESULT(amx_retarget_animation(&d, NULL, &expected, &err), AMX_OK);
    const amx_animation *got = back ? animation_named(back, "wave") : NULL;
    CHECK(got != NULL);
    double worst = 0.0, moved = 0.0;
    uint32_t compared = 0;
    for (uint32_t i = 0; got && expected && i < amx_animation_track_count(expected); i++) {
        uint32_t j;
        const char *name = amx_animation_track_name(expected, i);
        CHECK_MSG(amx_animation_find_track(got, name, &j) == AMX_OK, "no track %s read back", name);
        uint32_t k;
        char source_name[64] = "";
        for (int b = 0; b < 3; b++) /* "<character bone>.<value>" -> "<chain bone>.<value>" */
            if (strncmp(name, character_names[b], strlen(character_names[b])) == 0 &&
                name[strlen(character_names[b])] == '.')
                snprintf(source_name, sizeof source_name, "%s%s", chain_names[b], strrchr(name, '.'));
        CHECK(amx_animation_find_track(src_anim, source_name, &k) == AMX_OK);
        for (int s = 0; s <= 64 && amx_animation_find_track(got, name, &j) == AMX_OK; s++, compared++) {
            float t = (float)s / 64.0f;
            worst = fmax(worst, track_difference(amx_animation_track(expected, i), amx_animation_track(got, j), t));
            moved = fmax(moved, track_difference(amx_animation_track(src_anim, k), amx_animation_track(got, j), t));
        }
    }
    printf("  retargeted onto the character: %u samples, largest difference from amx_retarget_animation %.3g, "
           "from the source %.3g\n", compared, worst, moved);
    CHECK_EQ_INT(compared, 4 * 65);
    CHECK(worst <= 1e-6);
    CHECK(moved > 0.05); /* the rest poses differ: retargeting changed the values */
    amx_animation_free(expected);
    amx_asset_free(back);
    amx_asset_free(character);
    amx_asset_free(source);
}

/* ---- mix --bake ---- */

/* walk, wave and nod (an additive nod: deltas from the identity) on the chain,
 * and the template "upper" (the Spine subtree at 1, the Hips at 0). */
static amx_animation_set *mix_set(void)
{
    static const float t3[3] = {0.0f, 0.5f, 1.0f}, t2[2] = {0.0f, 0.8f}, tn[2] = {0.0f, 0.5f};
    const amx_vec3 walk_pos[3] = {{0, 1, 0}, {0, 1.1f, 0.4f}, {0, 1, 0.8f}};
    const amx_quat walk_spine[3] = {quat_axis(0, 0, 1, 5), quat_axis(0, 0, 1, -5), quat_axis(0, 0, 1, 5)};
    const amx_quat walk_head[3] = {quat_axis(1, 0, 0, 20), quat_axis(1, 0, 0, 25), quat_axis(1, 0, 0, 20)};
    const char *walk_names[3] = {"Head.rotquat", "Hips.pos", "Spine.rotquat"};
    amx_track *walk_tracks[3] = {linear_track(AMX_TYPE_QUAT, 3, t3, walk_head),
                                 linear_track(AMX_TYPE_VEC3, 3, t3, walk_pos),
                                 linear_track(AMX_TYPE_QUAT, 3, t3, walk_spine)};
    const amx_vec3 wave_pos[2] = {{0.3f, 0.9f, 0}, {-0.3f, 0.9f, 0}};
    const amx_quat wave_spine[2] = {quat_axis(0, 1, 0, 40), quat_axis(0, 1, 0, -30)};
    const amx_quat wave_head[2] = {quat_axis(0, 0, 1, -10), quat_axis(0, 0, 1, 30)};
    const char *wave_names[3] = {"Head.rotquat", "Hips.pos", "Spine.rotquat"};
    amx_track *wave_tracks[3] = {linear_track(AMX_TYPE_QUAT, 2, t2, wave_head),
                                 linear_track(AMX_TYPE_VEC3, 2, t2, wave_pos),
                                 linear_track(AMX_TYPE_QUAT, 2, t2, wave_spine)};
    amx_animation *anims[3] = {fx_animation("walk", 3, walk_names, walk_tracks),
                               fx_animation("wave", 3, wave_names, wave_tracks),
                               fx_animation1("nod", "Head.rotquat",
                                             fx_linear_quat(tn[0], quat_axis(1, 0, 0, 0), tn[1],
                                                            quat_axis(1, 0, 0, 30)))};
    static const char *const channels[] = {"Head.pos",  "Head.rotquat",  "Head.scale",  "Hips.pos",
                                           "Hips.rotquat", "Hips.scale", "Spine.pos", "Spine.rotquat",
                                           "Spine.scale"};
    static const float weights[] = {1, 1, 1, 0, 0, 0, 1, 1, 1};
    amx_weight_template *upper = fx_template("upper", 9, channels, weights);
    return fx_set(3, anims, 1, &upper);
}

/* The mix of the --bake command below, set up by hand on a mixer. */
typedef struct hand_mix {
    amx_mixer *mixer;
    amx_skeleton_instance *instance;
    amx_playlist pl;
} hand_mix;

static void hand_mix_init(hand_mix *m, const amx_animation_set *set, const amx_skeleton *skel)
{
    amx_mixer_desc md = {0};
    md.set = set;
    fixture_must(amx_mixer_create(&md, NULL, &m->mixer), "mixer");
    fixture_must(amx_skeleton_instance_create(skel, NULL, NULL, &m->instance), "instance");
    fixture_must(amx_skeleton_instance_register(m->instance, m->mixer, NULL), "register");
    amx_playlist_init(&m->pl, set);
    static const float weights[3] = {0.8f, 0.6f, 0.5f};
    static const double origins[3] = {0.0, 0.25, 0.0};
    for (uint32_t s = 0; s < 3; s++) {
        fixture_must(amx_playlist_set_animation(&m->pl, s, (int32_t)s), "slot");
        fixture_must(amx_playlist_set_weight(&m->pl, s, weights[s]), "weight");
        fixture_must(amx_playlist_set_time_origin(&m->pl, s, origins[s]), "origin");
        fixture_must(amx_playlist_set_wrap_mode(&m->pl, s, AMX_WRAP_MODE_REPEAT), "wrap");
    }
    fixture_must(amx_playlist_set_template(&m->pl, 0, 0, true), "walk: all but the Spine subtree");
    fixture_must(amx_playlist_set_template(&m->pl, 1, 0, false), "wave: the Spine subtree");
    fixture_must(amx_playlist_set_additive(&m->pl, 2, true), "nod: additive");
}

static void hand_mix_free(hand_mix *m)
{
    amx_mixer_free(m->mixer);
    amx_skeleton_instance_free(m->instance);
}

/* The bone value the baked animation gives at t (its track, else the rest). */
static amx_value baked_value(const amx_animation *baked, const amx_skeleton *skel, uint32_t bone, amx_transform_value v,
                             float t)
{
    char name[256];
    snprintf(name, sizeof name, "%s.%s", amx_skeleton_bone_name(skel, bone), amx_transform_value_name(v));
    uint32_t index;
    const amx_track *track = amx_animation_find_track(baked, name, &index) == AMX_OK
                                 ? amx_animation_track(baked, index)
                                 : amx_skeleton_default_track(skel, bone, v);
    amx_value out = {0};
    (void)amx_track_eval(track, t, NULL, &out);
    return out;
}

/* <out>.expect.json for tests/node/three_readback.mjs: the mixer's values of
 * every bone value (9) at the 31 key times, which three.js must read back. */
static void write_expectations(const char *path, const char *file, const amx_skeleton *skel,
                               const amx_value pose[31][9])
{
    static const char *const paths[3] = {"translation", "rotation", "scale"};
    FILE *f = fopen(path, "w");
    CHECK_MSG(f != NULL, "cannot write %s", path);
    if (!f)
        return;
    fprintf(f, "{\"file\":\"%s\",\"animations\":[{\"name\":\"mix\",\"times\":[", file);
    for (int k = 0; k <= 30; k++)
        fprintf(f, "%s%.17g", k ? "," : "", (double)(float)((double)k / 30.0));
    fprintf(f, "],\"tracks\":[");
    for (int i = 0; i < 9; i++) {
        fprintf(f, "%s{\"node\":\"%s\",\"path\":\"%s\",\"values\":[", i ? "," : "",
                amx_skeleton_bone_name(skel, (uint32_t)i / 3), paths[i % 3]);
        for (int k = 0; k <= 30; k++) {
            const amx_value *v = &pose[k][i];
            if (i % 3 == 1)
                fprintf(f, "%s[%.9g,%.9g,%.9g,%.9g]", k ? "," : "", (double)v->as.q.x, (double)v->as.q.y,
                        (double)v->as.q.z, (double)v->as.q.w);
            else
                fprintf(f, "%s[%.9g,%.9g,%.9g]", k ? "," : "", (double)v->as.v3.x, (double)v->as.v3.y,
                        (double)v->as.v3.z);
        }
        fprintf(f, "]}");
    }
    fprintf(f, "]}]}\n");
    CHECK(fclose(f) == 0);
}

/* mix_set on the chain (*source) saved as made_<stem>_source.amx and baked by
 * `animix mix SOURCE <options> --bake made_<stem>.glb --rate 30`: the baked
 * file read back, NULL on failure. */
static amx_asset *bake_chain(const char *stem, const char *options, amx_asset **source)
{
    *source = asset_of(mix_set(), chain(1.0f, amx_vec3_make(0, 0, 0), 0.0f));
    char src_path[4352], out_path[4352], args[16384];
    snprintf(src_path, sizeof src_path, "%s/made_%s_source.amx", AMX_GLTF_OUT, stem);
    snprintf(out_path, sizeof out_path, "%s/made_%s.glb", AMX_GLTF_OUT, stem);
    snprintf(args, sizeof args, "mix '%s' %s --bake '%s' --rate 30", src_path, options, out_path);
    return save_amx(*source, src_path) && run_cli(args) ? load_glb(out_path) : NULL;
}

TEST(baked_mix_reads_back_as_the_mixer_pose)
{
    if (!cli_built())
        return;
    amx_asset *asset = NULL;
    amx_asset *back = bake_chain("bake_mix",
                                 "--slot walk:0.8 --slot wave:0.6:0.25 --slot nod:0.5 --mask-invert Spine@0 "
                                 "--mask Spine@1 --additive 2",
                                 &asset);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *baked = back ? animation_named(back, "mix") : NULL;
    CHECK(baked != NULL);
    hand_mix m;
    hand_mix_init(&m, set, skel);
    static amx_value mixed[31][9];
    double worst = 0.0;
    uint32_t compared = 0;
    static const amx_transform_value values[3] = {AMX_TRANSFORM_POS, AMX_TRANSFORM_ROTQUAT, AMX_TRANSFORM_SCALE};
    for (int k = 0; baked && k <= 30; k++) { /* the longest slot (walk) lasts 1 s: keys at k / 30 */
        float t = (float)((double)k / 30.0);
        fixture_must(amx_playlist_setup_mixer(&m.pl, m.mixer, (double)t), "setup");
        amx_mixer_eval(m.mixer, AMX_EVAL_ALL);
        for (uint32_t b = 0; b < 3; b++) {
            const amx_transform *pose = amx_skeleton_instance_bone(m.instance, b);
            for (int v = 0; v < 3; v++, compared++) {
                amx_value got = baked_value(baked, skel, b, values[v], t);
                worst = fmax(worst, value_difference(&pose->values[values[v]], &got));
                mixed[k][b * 3 + (uint32_t)v] = pose->values[values[v]];
            }
        }
    }
    printf("  baked mix: %u values at the 31 key times, largest difference from the mixer %.3g\n", compared, worst);
    CHECK_EQ_INT(compared, 31 * 9);
    CHECK(worst <= 1e-5);
    char expect[4352];
    snprintf(expect, sizeof expect, "%s/made_bake_mix.expect.json", AMX_GLTF_OUT);
    if (baked)
        write_expectations(expect, "made_bake_mix.glb", skel, (const amx_value(*)[9])mixed);
    hand_mix_free(&m);
    amx_asset_free(back);
    amx_asset_free(asset);
}

/* q v q^-1 for unit q: v + 2w (u x v) + 2 u x (u x v), u = (x, y, z). */
static amx_vec3 rotate(amx_quat q, amx_vec3 v)
{
    amx_vec3 u = {q.x, q.y, q.z};
    amx_vec3 c = {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    amx_vec3 cc = {u.y * c.z - u.z * c.y, u.z * c.x - u.x * c.z, u.x * c.y - u.y * c.x};
    return amx_vec3_make(v.x + 2 * (q.w * c.x + cc.x), v.y + 2 * (q.w * c.y + cc.y), v.z + 2 * (q.w * c.z + cc.z));
}

/* Two-bone IK baked: at every key time where the target is within reach of
 * the baked Hips joint (bone lengths 0.5 and 0.3), the Head joint composed by
 * hand from the baked local values (Hips pos + R_hips (Spine pos + R_spine
 * Head pos); scales 1) is on the target. */
TEST(baked_ik_puts_the_joint_on_its_target)
{
    if (!cli_built())
        return;
    const amx_vec3 target = {0.2f, 1.5f, 0.3f};
    amx_asset *asset = NULL, *back = bake_chain("bake_ik", "--slot walk --ik Head@0.2,1.5,0.3", &asset);
    const amx_skeleton *skel = amx_asset_skeleton(asset, 0);
    const amx_animation *baked = back ? animation_named(back, "mix") : NULL;
    CHECK(baked != NULL);
    double worst = 0.0;
    uint32_t reached = 0;
    for (int k = 0; baked && k <= 30; k++) {
        float t = (float)((double)k / 30.0);
        amx_value hips_pos = baked_value(baked, skel, 0, AMX_TRANSFORM_POS, t);
        amx_value hips_rot = baked_value(baked, skel, 0, AMX_TRANSFORM_ROTQUAT, t);
        amx_value spine_pos = baked_value(baked, skel, 1, AMX_TRANSFORM_POS, t);
        amx_value spine_rot = baked_value(baked, skel, 1, AMX_TRANSFORM_ROTQUAT, t);
        amx_value head_pos = baked_value(baked, skel, 2, AMX_TRANSFORM_POS, t);
        amx_vec3 h = hips_pos.as.v3, below = rotate(spine_rot.as.q, head_pos.as.v3);
        amx_vec3 offset = rotate(hips_rot.as.q, amx_vec3_make(spine_pos.as.v3.x + below.x, spine_pos.as.v3.y + below.y,
                                                              spine_pos.as.v3.z + below.z));
        amx_vec3 joint = {h.x + offset.x, h.y + offset.y, h.z + offset.z};
        double dx = (double)target.x - (double)h.x, dy = (double)target.y - (double)h.y,
               dz = (double)target.z - (double)h.z;
        double reach = sqrt(dx * dx + dy * dy + dz * dz);
        if (reach < 0.21 || reach > 0.79)
            continue; /* out of reach: the chain points at it, not on it */
        reached++;
        dx = (double)joint.x - (double)target.x, dy = (double)joint.y - (double)target.y;
        dz = (double)joint.z - (double)target.z;
        worst = fmax(worst, sqrt(dx * dx + dy * dy + dz * dz));
    }
    printf("  baked IK: the Head joint on its target at %u of 31 key times, largest distance %.3g\n", reached, worst);
    CHECK(reached >= 20);
    CHECK(worst <= 1e-4);
    amx_asset_free(back);
    amx_asset_free(asset);
}

/* ---- root motion ---- */

/* The extraction's output (amx_root_motion_extract: Hips' X/Z travel and
 * yaw in .motion_pos / .motion_yaw, the root's tracks in place) through
 * `animix convert`: refused with a message saying it is root motion, then
 * with --drop-unsupported written in place; read back, every track of the
 * extracted animation but the motion tracks equals its source at 65 times. */
TEST(root_motion_output_converts_in_place)
{
    if (!cli_built())
        return;
    static const float t3[3] = {0.0f, 0.5f, 1.0f};
    const amx_vec3 pos[3] = {{0, 1, 0}, {0.1f, 1.1f, 0.7f}, {0.2f, 1, 1.5f}};
    const amx_quat yaw[3] = {quat_axis(0, 1, 0, 0), quat_axis(0, 1, 0, 20), quat_axis(0, 1, 0, 45)};
    const char *names[2] = {"Hips.pos", "Hips.rotquat"};
    amx_track *tracks[2] = {linear_track(AMX_TYPE_VEC3, 3, t3, pos), linear_track(AMX_TYPE_QUAT, 3, t3, yaw)};
    amx_animation *walk = fx_animation("walk", 2, names, tracks), *in_place = NULL;
    amx_root_motion_desc d = {0};
    d.source = walk;
    d.root = "Hips";
    d.axes = AMX_ROOT_MOTION_X | AMX_ROOT_MOTION_Z;
    d.yaw = true;
    CHECK_RESULT(amx_root_motion_extract(&d, NULL, &in_place, NULL), AMX_OK);
    amx_animation_free(walk);
    amx_asset *asset = asset_of(fx_set(1, &in_place, 0, NULL), chain(1.0f, amx_vec3_make(0, 0, 0), 0.0f));
    char src_path[4352], out_path[4352], args[16384];
    snprintf(src_path, sizeof src_path, "%s/made_root_motion.amx", AMX_GLTF_OUT);
    snprintf(out_path, sizeof out_path, "%s/made_root_motion.glb", AMX_GLTF_OUT);
    snprintf(args, sizeof args, "convert '%s' '%s' >/dev/null 2>&1", src_path, out_path);
    CHECK(save_amx(asset, src_path));
#ifdef AMX_CLI
    char refused[20480];
    snprintf(refused, sizeof refused, "'%s' %s", AMX_CLI, args);
    CHECK(system(refused) != 0); /* the motion tracks have no place in glTF */
    snprintf(refused, sizeof refused, "'%s' convert '%s' '%s' 2>&1 | grep -q 'Hips.motion_[a-z]*.: root motion'",
             AMX_CLI, src_path, out_path);
    CHECK_MSG(system(refused) == 0, "the refusal does not name root motion");
#endif
    snprintf(args, sizeof args, "convert '%s' '%s' --drop-unsupported", src_path, out_path);
    amx_asset *back = run_cli(args) ? load_glb(out_path) : NULL;
    const amx_animation *got = back ? animation_named(back, "walk") : NULL;
    CHECK(got != NULL);
    double worst = 0.0;
    uint32_t compared = 0;
    for (uint32_t i = 0; got && i < amx_animation_track_count(in_place); i++) {
        const char *name = amx_animation_track_name(in_place, i);
        uint32_t j;
        if (strstr(name, ".motion_"))
            continue;
        CHECK_MSG(amx_animation_find_track(got, name, &j) == AMX_OK, "no track %s read back", name);
        for (int k = 0; k <= 64 && amx_animation_find_track(got, name, &j) == AMX_OK; k++, compared++)
            worst = fmax(worst, track_difference(amx_animation_track(in_place, i), amx_animation_track(got, j),
                                                 (float)k / 64.0f));
    }
    printf("  root motion extracted, written in place: %u samples, largest difference %.3g\n", compared, worst);
    CHECK_EQ_INT(compared, 2 * 65);
    CHECK(worst == 0.0);
    amx_asset_free(back);
    amx_asset_free(asset);
}

TEST_MAIN(TEST_ENTRY(retarget_onto_a_character_with_another_rest_pose), TEST_ENTRY(root_motion_output_converts_in_place),
          TEST_ENTRY(baked_mix_reads_back_as_the_mixer_pose), TEST_ENTRY(baked_ik_puts_the_joint_on_its_target))
