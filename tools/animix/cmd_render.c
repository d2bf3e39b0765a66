/* animix render: a contact sheet of skeleton poses over time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cli.h"
#include "load.h"
#include "mixspec.h"
#include "pose.h"
#include "progress.h"
#include "raster.h"
#include "rig.h"

static const char usage[] =
    "usage: animix render FILE (--anim NAME | --slot ANIM[:WEIGHT[:OFFSET]] ...) -o OUT.png\n"
    "                    [--frames N] [--from T0] [--to T1] [--skeleton NAME] [--up auto|y|z]\n"
    "                    [--template NAME@SLOT] [--mask BONE@SLOT] [--mask-invert BONE@SLOT] [--additive SLOT]\n"
    "                    [--sync] [--wrap repeat|clamp] [--ik BONE@X,Y,Z[:WEIGHT]] ...\n"
    "\n"
    "Draws a contact sheet of the skeleton's poses at N evenly spaced times: a front\n"
    "view and a side view of each, bones as segments (left side blue, right side red),\n"
    "each time labelled. With --anim the animation plays alone (times local to it);\n"
    "with --slot the mix is the one `animix mix` computes (times from 0).\n"
    "\n"
    "  --anim NAME         one animation (default: the file's first when no --slot)\n"
    "  --slot, --template, --mask, --mask-invert, --additive, --sync, --wrap\n"
    "                      as in animix mix\n"
    "  --ik BONE@X,Y,Z[:W] two-bone IK after the mix: BONE's joint (a foot, a hand) is\n"
    "                      put on the model-space point X,Y,Z (file units and axes),\n"
    "                      its parent bends, its grandparent turns; W the IK weight\n"
    "                      (default 1). The target is drawn as a cross; up to 4.\n"
    "                      Prints how many poses reached every target\n"
    "  --frames N          number of poses (default 8)\n"
    "  --from T0, --to T1  the time range (default: the animation, or 0 to the longest slot)\n"
    "  --skeleton NAME     the skeleton to pose (default: the one the file animates most)\n"
    "  --up auto|y|z       the file's up axis (default auto: z when the head is above\n"
    "                      the feet along Z, else y)\n"
    "  -o, --output OUT    the PNG file to write (required)\n"
    "  -h, --help          show this help\n";

#define CELL_WIDTH 150
#define CELL_HEIGHT 210
#define LABEL_WIDTH 70
#define HEADER_HEIGHT 64
#define MAX_COLUMNS 8

static const cli_color ink = {20, 20, 20};
static const cli_color muted = {110, 110, 110};
static const cli_color ground = {190, 190, 190};

typedef struct render_job {
    const char *path;
    const amx_asset *asset;
    const amx_skeleton *skel;
    cli_mix mix;
    int up; /* a cli_up_axis, or -1 for auto */
    uint32_t frames;
    double from, to;
    double *times;    /* [frames] */
    amx_vec3 *joints; /* [frames][bones] */
    bool *drawn;      /* [bones] */
    char subject[512];
    uint32_t ik_reached;      /* poses in which every IK job reached its target */
    double ik_max_distance;   /* largest |end joint - target| over poses and jobs */
} render_job;

/* Records how close the IK jobs brought their end joints to their targets. */
static void record_ik(render_job *job, const cli_rig *rig)
{
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(rig->instance);
    bool all = rig->ik_count > 0;
    for (uint32_t i = 0; i < rig->ik_count; i++) {
        const amx_mat34 *m = &model[rig->ik[i]->end_bone];
        amx_vec3 d = amx_vec3_sub(amx_vec3_make(m->m[9], m->m[10], m->m[11]), rig->ik[i]->target);
        job->ik_max_distance = fmax(job->ik_max_distance, (double)amx_vec3_length(d));
        all = all && rig->ik[i]->reached;
    }
    job->ik_reached += all;
}

static int pose_frames(render_job *job)
{
    uint32_t bones = amx_skeleton_bone_count(job->skel);
    job->times = malloc(job->frames * sizeof *job->times);
    job->joints = malloc((size_t)job->frames * bones * sizeof *job->joints);
    job->drawn = malloc(bones * sizeof *job->drawn);
    cli_rig *rig = NULL;
    if (!job->times || !job->joints || !job->drawn)
        return cli_data_error(job->path, "out of memory");
    cli_pose_drawn_bones(job->skel, job->drawn);
    amx_result r = cli_rig_create(job->asset, job->skel, &rig);
    if (r == AMX_OK)
        r = cli_rig_set_mix(rig, &job->mix);
    cli_progress bar;
    cli_progress_begin(&bar, "posing", job->frames);
    for (uint32_t f = 0; f < job->frames && r == AMX_OK; f++) {
        job->times[f] = job->frames == 1 ? job->from : job->from + (job->to - job->from) * f / (job->frames - 1);
        r = cli_rig_eval(rig, job->times[f]);
        if (r != AMX_OK)
            break;
        record_ik(job, rig);
        amx_vec3 *joints = job->joints + (size_t)f * bones;
        if (job->up < 0) { /* decided on the first pose */
            cli_pose_joints(rig, CLI_UP_Y, joints);
            job->up = (int)cli_guess_up_axis(job->skel, joints, job->drawn);
        }
        cli_pose_joints(rig, (cli_up_axis)job->up, joints);
        cli_progress_update(&bar, f + 1);
    }
    cli_progress_end(&bar);
    cli_rig_free(rig);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(job->path, "mixer", r, NULL);
}

/* One scale for every cell: the largest pose must fit. */
static float sheet_scale(const render_job *job, float *ground_y)
{
    uint32_t bones = amx_skeleton_bone_count(job->skel);
    float widest = 0.0f, y_lo = INFINITY, y_hi = -INFINITY;
    for (uint32_t f = 0; f < job->frames; f++)
        for (int v = 0; v < CLI_VIEW_COUNT; v++) {
            float x0, x1, y0, y1;
            cli_pose_bounds(job->joints + (size_t)f * bones, job->drawn, bones, (cli_view)v, &x0, &x1, &y0, &y1);
            widest = fmaxf(widest, x1 - x0);
            y_lo = fminf(y_lo, y0);
            y_hi = fmaxf(y_hi, y1);
        }
    *ground_y = y_lo;
    float height = y_hi - y_lo;
    float sx = widest > 0.0f ? (CELL_WIDTH - 24.0f) / widest : INFINITY;
    float sy = height > 0.0f ? (CELL_HEIGHT - 60.0f) / height : INFINITY;
    float scale = fminf(sx, sy);
    return isfinite(scale) && scale > 0.0f ? scale : 1.0f;
}

static void draw_cell(cli_image *img, const render_job *job, uint32_t f, cli_view view, float left, float top,
                      float scale, float ground_y)
{
    uint32_t bones = amx_skeleton_bone_count(job->skel);
    const amx_vec3 *joints = job->joints + (size_t)f * bones;
    float x0, x1, y0, y1;
    cli_pose_bounds(joints, job->drawn, bones, view, &x0, &x1, &y0, &y1);
    cli_pose_frame frame = {left + CELL_WIDTH * 0.5f, top + CELL_HEIGHT - 36.0f, (x0 + x1) * 0.5f, ground_y, scale};
    cli_fill_rect(img, left + 10.0f, frame.screen_y, CELL_WIDTH - 20.0f, 1.0f, ground);
    float width = bones > 40 ? 2.0f : 2.6f;
    cli_draw_pose(img, job->skel, joints, job->drawn, view, &frame, NULL, width);
    for (uint32_t i = 0; i < job->mix.ik_count; i++)
        cli_draw_target(img, &frame, cli_up_point(job->mix.ik[i].target, (cli_up_axis)job->up), view,
                        cli_rgb(230, 140, 0));
    char label[48];
    snprintf(label, sizeof label, "t = %.3g s", job->times[f]);
    cli_draw_text(img, left + CELL_WIDTH * 0.5f, top + CELL_HEIGHT - 14.0f, label, 12.0f, ink, CLI_ALIGN_CENTER,
                  CLI_FONT_REGULAR);
}

static void draw_header(cli_image *img, const render_job *job)
{
    char title[700];
    snprintf(title, sizeof title, "%s \xe2\x80\x94 %s", cli_basename(job->path), job->subject);
    cli_draw_text(img, 16.0f, 28.0f, title, 18.0f, ink, CLI_ALIGN_LEFT, CLI_FONT_BOLD);
    snprintf(title, sizeof title,
             "skeleton %u bones, %u poses from %.4g s to %.4g s; left side blue, right side red, the far side paler",
             amx_skeleton_bone_count(job->skel), job->frames, job->from, job->to);
    if (job->mix.ik_count > 0) {
        size_t used = strlen(title);
        snprintf(title + used, sizeof title - used, "; IK targets (orange crosses) reached in %u of %u poses, %s %.3g",
                 job->ik_reached, job->frames, "largest joint-to-target distance", job->ik_max_distance);
    }
    cli_draw_text(img, 16.0f, 50.0f, title, 12.0f, muted, CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
}

static int draw_sheet(const render_job *job, const char *out_path)
{
    uint32_t columns = job->frames < MAX_COLUMNS ? job->frames : MAX_COLUMNS;
    uint32_t rows = (job->frames + columns - 1) / columns;
    int width = LABEL_WIDTH + (int)columns * CELL_WIDTH + 10, height = HEADER_HEIGHT + (int)rows * 2 * CELL_HEIGHT + 10;
    cli_image img;
    if (!cli_image_create(&img, width, height, cli_rgb(255, 255, 255)))
        return cli_data_error(out_path, "picture too large or out of memory");
    draw_header(&img, job);
    float ground_y, scale = sheet_scale(job, &ground_y);
    static const char *const view_names[] = {"front", "side"}, *const view_notes[] = {"+Z to you", "+Z right"};
    for (uint32_t row = 0; row < rows; row++)
        for (int v = 0; v < CLI_VIEW_COUNT; v++) {
            float top = (float)HEADER_HEIGHT + (float)(row * 2 + (uint32_t)v) * CELL_HEIGHT;
            cli_draw_text(&img, 12.0f, top + CELL_HEIGHT * 0.5f, view_names[v], 14.0f, muted, CLI_ALIGN_LEFT,
                          CLI_FONT_BOLD);
            cli_draw_text(&img, 12.0f, top + CELL_HEIGHT * 0.5f + 16.0f, view_notes[v], 10.0f, muted,
                          CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
            cli_fill_rect(&img, LABEL_WIDTH, top, (float)columns * CELL_WIDTH, 1.0f, cli_rgb(230, 230, 230));
            for (uint32_t c = 0; c < columns && row * columns + c < job->frames; c++)
                draw_cell(&img, job, row * columns + c, (cli_view)v, (float)(LABEL_WIDTH + c * CELL_WIDTH), top,
                          scale, ground_y);
        }
    int status = cli_image_write_png(&img, out_path);
    cli_image_free(&img);
    return status;
}

/* The --ik options, named in the subject. */
static int add_ik(render_job *job, const cli_opts *opts)
{
    int status = cli_mix_add_ik(job->path, job->asset, opts, &job->mix);
    size_t used = strlen(job->subject);
    for (uint32_t i = 0; i < job->mix.ik_count && status == CLI_EXIT_OK && used < sizeof job->subject; i++) {
        const cli_ik *ik = &job->mix.ik[i];
        used += (size_t)snprintf(job->subject + used, sizeof job->subject - used, "%s %s on (%.3g, %.3g, %.3g)",
                                 i ? "," : ", IK:", ik->end_bone, (double)ik->target.x, (double)ik->target.y,
                                 (double)ik->target.z);
    }
    return status;
}

/* The mix: --anim alone (times local to it), or the --slot options, and --ik. */
static int build_mix(const char *command, render_job *job, const cli_opts *opts, cli_mix_masks *masks)
{
    const amx_animation_set *set = amx_asset_animation_set(job->asset);
    if (opts->slot_count == 0) {
        uint32_t anim;
        int status = cli_anim_or_first(job->path, set, opts->anim, &anim);
        if (status != CLI_EXIT_OK)
            return status;
        const amx_animation *a = amx_animation_set_animation(set, anim);
        job->mix.slot_count = 1;
        job->mix.slots[0] = cli_slot_of(anim, 1.0f, (double)amx_animation_begin(a));
        job->from = (double)amx_animation_begin(a);
        job->to = (double)amx_animation_end(a);
        snprintf(job->subject, sizeof job->subject, "animation '%s'", amx_animation_name(a));
        status = cli_parse_wrap(command, opts->wrap, AMX_WRAP_MODE_CLAMP, &job->mix.wrap);
        return status == CLI_EXIT_OK ? add_ik(job, opts) : status;
    }
    int status = cli_mix_from_opts(command, job->path, job->asset, opts, &job->mix, masks);
    job->from = 0.0;
    job->to = 0.0;
    size_t used = 0;
    for (uint32_t s = 0; s < job->mix.slot_count && status == CLI_EXIT_OK; s++) {
        const amx_animation *a = amx_animation_set_animation(set, job->mix.slots[s].animation);
        job->to = fmax(job->to, (double)amx_animation_end(a) - (double)amx_animation_begin(a));
        used += (size_t)snprintf(job->subject + used, sizeof job->subject - used, "%s%s %.3g", s ? " + " : "mix ",
                                 amx_animation_name(a), (double)job->mix.slots[s].weight);
        if (used >= sizeof job->subject)
            used = sizeof job->subject - 1;
    }
    return status == CLI_EXIT_OK ? add_ik(job, opts) : status;
}

static int run_render(const char *command, render_job *job, const cli_opts *opts)
{
    cli_mix_masks masks = {0};
    int status = build_mix(command, job, opts, &masks);
    job->skel = cli_pick_skeleton(job->asset, opts->skeleton);
    if (status == CLI_EXIT_OK && !job->skel)
        status = opts->skeleton ? cli_data_error(job->path, "skeleton '%s' not found", opts->skeleton)
                                : cli_data_error(job->path, "the file has no skeleton to render");
    if (opts->times.has_from)
        job->from = opts->times.from;
    if (opts->times.has_to)
        job->to = opts->times.to;
    if (status == CLI_EXIT_OK && job->from > job->to)
        status = cli_usage_error(command, "--from %.9g is after --to %.9g", job->from, job->to);
    if (status == CLI_EXIT_OK)
        status = pose_frames(job);
    if (status == CLI_EXIT_OK)
        status = draw_sheet(job, opts->output);
    if (status == CLI_EXIT_OK && job->mix.ik_count > 0)
        printf("ik: targets reached in %u of %u poses, largest joint-to-target distance %.3g\n", job->ik_reached,
               job->frames, job->ik_max_distance);
    cli_mix_masks_free(&masks);
    return status;
}

int cmd_render(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_ANIM, CLI_OPT_SLOT, CLI_OPT_TEMPLATE, CLI_OPT_MASK,
                                          CLI_OPT_MASK_INVERT, CLI_OPT_SYNC, CLI_OPT_WRAP, CLI_OPT_FRAMES,
                                          CLI_OPT_FROM, CLI_OPT_TO, CLI_OPT_SKELETON, CLI_OPT_UP, CLI_OPT_OUTPUT,
                                          CLI_OPT_IK, CLI_OPT_ADDITIVE};
    static const char *const ups[] = {"auto", "y", "z"};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    render_job job;
    memset(&job, 0, sizeof job);
    int up = 0;
    status = cli_expect_positional(command, &opts, 1, 1, "FILE");
    if (status == CLI_EXIT_OK && !opts.output)
        status = cli_usage_error(command, "missing -o OUT.png");
    if (status == CLI_EXIT_OK && opts.anim && opts.slot_count)
        status = cli_usage_error(command, "give --anim or --slot, not both");
    if (status == CLI_EXIT_OK && opts.up)
        status = cli_parse_choice(command, "up", opts.up, ups, 3, &up);
    amx_asset *asset = NULL;
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(opts.positional[0], &asset, NULL);
    if (status == CLI_EXIT_OK) {
        job.path = opts.positional[0];
        job.asset = asset;
        job.up = up - 1;
        job.frames = opts.frames ? opts.frames : 8;
        if (job.frames > 300)
            status = cli_usage_error(command, "--frames: at most 300 poses on a sheet");
    }
    if (status == CLI_EXIT_OK)
        status = run_render(command, &job, &opts);
    free(job.times);
    free(job.joints);
    free(job.drawn);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
