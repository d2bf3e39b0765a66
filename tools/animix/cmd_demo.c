/* animix demo: temporal, layer and per-bone blending on the embedded
 * character (or a file's first animations), as a picture and a table. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "args.h"
#include "cli.h"
#include "demo.h"
#include "demo_character.h"
#include "load.h"
#include "mixspec.h"
#include "output.h"

static const char usage[] =
    "usage: animix demo [FILE] [-o OUT.png] [--upper BONE] [--skeleton NAME] [--up auto|y|z]\n"
    "       animix demo --save OUT.amx|OUT.json\n"
    "\n"
    "Shows the three kinds of blending on one character and writes animix-demo.png\n"
    "in the current folder (poses over time above the slot weights over time), then\n"
    "prints a summary table:\n"
    "  1. temporal blend: walk -> run, a play-list transition (amx_playlist_transition)\n"
    "  2. layer blend: walk 25% + run 75%, phase-synchronised with a sync group\n"
    "  3. per-bone blend: the upper body shoots, the lower body runs (a weight template)\n"
    "Without FILE the embedded character is used (28 bones; walk, run and shoot\n"
    "authored with TCB, Bezier, linear and constant keys). With FILE, its first three\n"
    "animations play the parts of walk, run and shoot.\n"
    "\n"
    "  -o, --output OUT.png  the picture (default animix-demo.png)\n"
    "  --upper BONE          the bone whose subtree is the upper body (default: the first\n"
    "                        bone named like \"spine\", \"chest\" or \"torso\")\n"
    "  --skeleton NAME       the skeleton to use (default: the one the file animates most)\n"
    "  --up auto|y|z         the file's up axis (default auto)\n"
    "  --save OUT            write the embedded character to OUT (.amx or .json) and stop\n"
    "  -h, --help            show this help\n";

/* ---- choosing the parts ---- */

static int find_upper_bone(const demo_scene *s, const char *requested, uint32_t *out)
{
    if (requested) {
        if (amx_skeleton_find_bone(s->skel, requested, out) == AMX_OK)
            return CLI_EXIT_OK;
        return cli_data_error(s->source, "bone '%s' not found", requested);
    }
    static const char *const words[] = {"spine", "chest", "torso", "back"};
    for (size_t w = 0; w < sizeof words / sizeof words[0]; w++)
        for (uint32_t b = 0; b < amx_skeleton_bone_count(s->skel); b++)
            if (cli_name_contains(amx_skeleton_bone_name(s->skel, b), words[w])) {
                *out = b;
                return CLI_EXIT_OK;
            }
    return cli_data_error(s->source, "no spine bone found for the upper body (choose one with --upper BONE)");
}

/* A, B, C = the first three animations (repeating the last when fewer). */
static void choose_animations(demo_scene *s)
{
    uint32_t n = amx_animation_set_animation_count(amx_asset_animation_set(s->asset));
    s->a = 0;
    s->b = n > 1 ? 1 : 0;
    s->c = n > 2 ? 2 : s->b;
}

/* The up axis from the first animation's first pose. */
static int guess_up(demo_scene *s)
{
    cli_rig *rig = NULL;
    amx_vec3 *joints = malloc(s->bone_count * sizeof *joints);
    bool *drawn = malloc(s->bone_count * sizeof *drawn);
    cli_mix mix;
    memset(&mix, 0, sizeof mix);
    mix.slot_count = 1;
    mix.slots[0] = cli_slot_of(s->a, 1.0f, 0.0);
    amx_result r = joints && drawn ? cli_rig_create(s->asset, s->skel, &rig) : AMX_ERR_OUT_OF_MEMORY;
    if (r == AMX_OK)
        r = cli_rig_set_mix(rig, &mix);
    if (r == AMX_OK)
        r = cli_rig_eval(rig, 0.0);
    if (r == AMX_OK) {
        cli_pose_joints(rig, CLI_UP_Y, joints);
        cli_pose_drawn_bones(s->skel, drawn);
        s->up = cli_guess_up_axis(s->skel, joints, drawn);
    }
    cli_rig_free(rig);
    free(joints);
    free(drawn);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(s->source, "demo", r, NULL);
}

static int prepare_file_scene(demo_scene *s, const cli_opts *opts, int up)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    if (amx_animation_set_animation_count(set) == 0)
        return cli_data_error(s->source, "the file has no animation");
    s->skel = cli_pick_skeleton(s->asset, opts->skeleton);
    if (!s->skel)
        return opts->skeleton ? cli_data_error(s->source, "skeleton '%s' not found", opts->skeleton)
                              : cli_data_error(s->source, "the file has no skeleton to show");
    s->bone_count = amx_skeleton_bone_count(s->skel);
    choose_animations(s);
    s->upper_template = -1;
    int status = find_upper_bone(s, opts->upper, &s->upper_bone);
    const char *bone = status == CLI_EXIT_OK ? amx_skeleton_bone_name(s->skel, s->upper_bone) : NULL;
    if (status == CLI_EXIT_OK)
        status = cli_add_bone_mask(s->source, s->asset, bone, false, &s->upper_mask);
    if (status == CLI_EXIT_OK)
        status = cli_add_bone_mask(s->source, s->asset, bone, true, &s->lower_mask);
    if (status == CLI_EXIT_OK && up == 0)
        status = guess_up(s);
    else
        s->up = up == 2 ? CLI_UP_Z : CLI_UP_Y;
    return status;
}

static int prepare_embedded_scene(demo_scene *s)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    uint32_t tpl = 0;
    s->skel = amx_asset_skeleton(s->asset, 0);
    s->bone_count = amx_skeleton_bone_count(s->skel);
    if (amx_animation_set_find_animation(set, "walk", &s->a) != AMX_OK ||
        amx_animation_set_find_animation(set, "run", &s->b) != AMX_OK ||
        amx_animation_set_find_animation(set, "shoot", &s->c) != AMX_OK ||
        amx_animation_set_find_template(set, "upper_body", &tpl) != AMX_OK ||
        amx_skeleton_find_bone(s->skel, CLI_DEMO_UPPER_BONE, &s->upper_bone) != AMX_OK)
        return cli_data_error(s->source, "the embedded character is incomplete");
    s->upper_template = (int32_t)tpl;
    s->up = CLI_UP_Y;
    return CLI_EXIT_OK;
}

/* ---- the summary table ---- */

static void print_row(const demo_scene *s, const demo_panel *p, int k, const char *name, const char *check)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    char weights[160];
    snprintf(weights, sizeof weights, "%s %.2f  %s %.2f",
             amx_animation_name(amx_animation_set_animation(set, p->anims[0])), p->weights[0][k],
             amx_animation_name(amx_animation_set_animation(set, p->anims[1])), p->weights[1][k]);
    printf("%-54s %6.2f  %-24s %s\n", name, p->times[k], weights, check);
}

/* The panel title in ASCII ("->" for the arrow). */
static void ascii_title(const char *title, char *out, size_t size)
{
    size_t n = 0;
    for (const char *c = title; *c && n + 3 < size; c++) {
        if (strncmp(c, "\xe2\x86\x92", 3) == 0) {
            out[n++] = '-';
            out[n++] = '>';
            c += 2;
        } else if ((unsigned char)*c < 0x80) {
            out[n++] = *c;
        }
    }
    out[n] = '\0';
}

static void print_ik_rows(const demo_scene *s)
{
    const demo_panel *p = &s->panels[DEMO_IK];
    char name[200], check[200];
    ascii_title(p->title, name, sizeof name);
    if (!s->step.found) {
        printf("%-54s %6.2f  %-24s %s\n", name, p->t0, "", "not shown");
        return;
    }
    snprintf(check, sizeof check, "IK weight 0: pose = %s alone (max %.3g deg)",
             amx_animation_name(amx_animation_set_animation(amx_asset_animation_set(s->asset), s->a)),
             p->max_rest_error);
    printf("%-54s %6.2f  IK weight %-14.2f %s\n", name, p->times[0], p->weights[1][0], check);
    snprintf(check, sizeof check, "foot on the target in %u of %u samples (max %.2g from it)", p->ik_reached,
             p->ik_full, p->ik_max_distance);
    printf("%-54s %6.2f  IK weight %-14.2f %s\n", "", p->times[DEMO_SAMPLES - 1], p->weights[1][DEMO_SAMPLES - 1],
           check);
}

static void print_additive_rows(const demo_scene *s)
{
    const demo_panel *p = &s->panels[DEMO_ADDITIVE];
    const char *base = amx_animation_name(amx_animation_set_animation(amx_asset_animation_set(s->asset), s->a));
    char name[200], check[200];
    ascii_title(p->title, name, sizeof name);
    snprintf(check, sizeof check, "layer weight 0: pose = %s alone (max %.3g deg)", base, p->max_rest_error);
    printf("%-54s %6.2f  layer weight %-11.2f %s\n", name, p->times[0], p->weights[1][0], check);
    snprintf(check, sizeof check, "weight 1: = %s conj(ref) layer in %u samples (max %.2g deg)", base, p->layer_full,
             p->max_layer_error);
    printf("%-54s %6.2f  layer weight %-11.2f %s\n", "", p->times[DEMO_SAMPLES - 1], p->weights[1][DEMO_SAMPLES - 1],
           check);
}

static void print_summary(const demo_scene *s, const char *png, long png_bytes)
{
    char name[200], check[200];
    printf("%-54s %6s  %-24s %s\n", "blend", "t (s)", "slot weights", "check");
    const demo_panel *p = &s->panels[DEMO_TEMPORAL];
    ascii_title(p->title, name, sizeof name);
    double mid = 0.5 * (p->band_t0 + p->band_t1);
    int rows[3] = {0, (int)((mid - p->t0) / (p->t1 - p->t0) * (DEMO_SAMPLES - 1) + 0.5), DEMO_SAMPLES - 1};
    for (int i = 0; i < 3; i++) {
        snprintf(check, sizeof check, "weights sum to %.2f", p->weights[0][rows[i]] + p->weights[1][rows[i]]);
        print_row(s, p, rows[i], i == 0 ? name : "", check);
    }
    p = &s->panels[DEMO_LAYER];
    ascii_title(p->title, name, sizeof name);
    static const double layer_rows[3] = {0.125, 0.3, 0.65}; /* of the two cycles shown: distinct phases */
    for (int i = 0; i < 3; i++) {
        int k = (int)(layer_rows[i] * (DEMO_SAMPLES - 1));
        snprintf(check, sizeof check, "phases %.3f and %.3f (in step)", p->phases[0][k], p->phases[1][k]);
        print_row(s, p, k, i == 0 ? name : "", check);
    }
    p = &s->panels[DEMO_PER_BONE];
    ascii_title(p->title, name, sizeof name);
    snprintf(check, sizeof check, "upper body = %s alone (max %.3g deg), lower body = %s alone (max %.3g deg)",
             amx_animation_name(amx_animation_set_animation(amx_asset_animation_set(s->asset), p->anims[1])),
             p->max_upper_error,
             amx_animation_name(amx_animation_set_animation(amx_asset_animation_set(s->asset), p->anims[0])),
             p->max_lower_error);
    print_row(s, p, DEMO_SAMPLES / 3, name, check);
    print_ik_rows(s);
    print_additive_rows(s);
    printf("wrote %s (%ld KB)\n", png, (png_bytes + 1023) / 1024);
}

static void print_intro(const demo_scene *s)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    uint32_t anims[3] = {s->a, s->b, s->c};
    printf("animix demo: %s, %u bones; animations", s->source, s->bone_count);
    for (int i = 0; i < 3; i++) {
        cli_text name;
        if (i == 0 || anims[i] != anims[i - 1])
            printf("%s %s (%.3g s)", i ? "," : "",
                   cli_safe(amx_animation_name(amx_animation_set_animation(set, anims[i])), &name),
                   demo_length(s, anims[i]));
    }
    printf("\n\n");
}

/* ---- --save ---- */

static int save_embedded(const char *command, const char *path)
{
    bool json = cli_has_suffix(path, ".json");
    if (!json && !cli_has_suffix(path, ".amx"))
        return cli_usage_error(command, "--save: OUT must end in .amx or .json, got '%s'", path);
    amx_asset *asset = NULL;
    amx_error err = {0};
    amx_result r = cli_demo_character_create(&asset, &err);
    if (r != AMX_OK)
        return cli_library_error(path, "cannot build the embedded character", r, &err);
    int status = cli_save_asset(path, json, asset);
    amx_asset_free(asset);
    return status;
}

/* ---- the command ---- */

static int run_demo(demo_scene *scene, const char *png)
{
    int status = demo_compute(scene);
    if (status == CLI_EXIT_OK)
        status = demo_draw(scene, png);
    if (status != CLI_EXIT_OK)
        return status;
    struct stat st;
    print_intro(scene);
    print_summary(scene, png, stat(png, &st) == 0 ? (long)st.st_size : 0L);
    return CLI_EXIT_OK;
}

int cmd_demo(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_OUTPUT, CLI_OPT_UPPER, CLI_OPT_SKELETON,
                                          CLI_OPT_UP, CLI_OPT_SAVE};
    static const char *const ups[] = {"auto", "y", "z"};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    int up = 0;
    status = cli_expect_positional(command, &opts, 0, opts.save ? 0 : 1, "FILE");
    if (status == CLI_EXIT_OK && opts.up)
        status = cli_parse_choice(command, "up", opts.up, ups, 3, &up);
    if (status == CLI_EXIT_OK && opts.save) {
        status = save_embedded(command, opts.save);
        cli_opts_free(&opts);
        return status;
    }
    demo_scene scene;
    memset(&scene, 0, sizeof scene);
    amx_asset *asset = NULL;
    amx_error err = {0};
    if (status == CLI_EXIT_OK && opts.positional_count == 1) {
        scene.source = cli_basename(opts.positional[0]);
        status = cli_load_asset(opts.positional[0], &asset, NULL);
        scene.asset = asset;
        if (status == CLI_EXIT_OK)
            status = prepare_file_scene(&scene, &opts, up);
    } else if (status == CLI_EXIT_OK) {
        scene.source = "embedded character";
        amx_result r = cli_demo_character_create(&asset, &err);
        scene.asset = asset;
        status = r != AMX_OK ? cli_library_error(scene.source, "cannot build", r, &err) : prepare_embedded_scene(&scene);
    }
    if (status == CLI_EXIT_OK)
        status = run_demo(&scene, opts.output ? opts.output : "animix-demo.png");
    demo_scene_free(&scene);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
