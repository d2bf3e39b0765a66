/* animix plot: curves of channels over time, one panel per channel. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "chart.h"
#include "cli.h"
#include "load.h"
#include "mixspec.h"
#include "raster.h"
#include "rig.h"
#include "sampling.h"

static const char usage[] =
    "usage: animix plot FILE [--anim NAME] [--channel GLOB]... -o OUT.png [--from T0] [--to T1]\n"
    "\n"
    "Draws the curves of each component of the matching channels over time, one panel\n"
    "per channel, with the key times marked, axes with values and a legend.\n"
    "\n"
    "  --anim NAME        the animation (default: the file's first)\n"
    "  --channel GLOB     channels whose name matches (*, ?, [..]); repeatable\n"
    "                     (default: all; at most 12 panels are drawn)\n"
    "  --from T0, --to T1 the time range (default: the animation's begin and end)\n"
    "  -o, --output OUT   the PNG file to write (required)\n"
    "  -h, --help         show this help\n";

#define MAX_PANELS 12
#define SAMPLES 600
#define IMAGE_WIDTH 1000
#define PANEL_HEIGHT 190

static const cli_color black = {20, 20, 20};
static const cli_color gray = {100, 100, 100};

typedef struct plot_panel {
    uint32_t channel;
    amx_type type;
    int components;              /* curves in the panel */
    double *values[4];           /* [SAMPLES] per component */
    const amx_track *track;      /* the animation's track for the channel */
} plot_panel;

typedef struct plot_job {
    const char *path;
    const amx_animation_set *set;
    uint32_t anim;
    double from, to;
    double times[SAMPLES];
    plot_panel panels[MAX_PANELS];
    size_t panel_count;
} plot_job;

static int component_count(amx_type type)
{
    switch (type) {
    case AMX_TYPE_VEC3: return 3;
    case AMX_TYPE_QUAT:
    case AMX_TYPE_RGBA: return 4;
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
    case AMX_TYPE_BOOL: return 1;
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0;
}

static double component(const amx_value *v, int i)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: return (double)v->as.f;
    case AMX_TYPE_VEC3: return (double)(i == 0 ? v->as.v3.x : i == 1 ? v->as.v3.y : v->as.v3.z);
    case AMX_TYPE_QUAT: return (double)(i == 0 ? v->as.q.x : i == 1 ? v->as.q.y : i == 2 ? v->as.q.z : v->as.q.w);
    case AMX_TYPE_INT: return v->as.i;
    case AMX_TYPE_RGBA: return i == 0 ? v->as.c.r : i == 1 ? v->as.c.g : i == 2 ? v->as.c.b : v->as.c.a;
    case AMX_TYPE_BOOL: return v->as.b ? 1.0 : 0.0;
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0.0;
}

static const char *component_name(amx_type type, int i)
{
    static const char *const xyzw[] = {"x", "y", "z", "w"}, *const rgba[] = {"r", "g", "b", "a"};
    if (type == AMX_TYPE_VEC3 || type == AMX_TYPE_QUAT)
        return xyzw[i];
    if (type == AMX_TYPE_RGBA)
        return rgba[i];
    return amx_type_name(type);
}

static cli_color component_color(amx_type type, int i)
{
    static const cli_color colors[] = {{214, 39, 40}, {44, 160, 44}, {31, 119, 180}, {120, 120, 120}};
    if (component_count(type) == 1)
        return colors[2];
    return colors[i & 3];
}

/* ---- sampling ---- */

/* Picks the panels: the animated channels matching the globs, plottable ones first. */
static int choose_panels(plot_job *job, cli_rig *rig, const cli_opts *opts)
{
    const uint32_t *used;
    size_t n;
    cli_rig_used_channels(rig, &used, &n);
    uint32_t *ids = malloc((n ? n : 1) * sizeof *ids);
    if (!ids)
        return cli_data_error(job->path, "out of memory");
    if (n)
        memcpy(ids, used, n * sizeof *ids);
    n = cli_filter_channels(job->set, ids, n, opts->channels, opts->channel_count);
    size_t plottable = 0;
    for (size_t i = 0; i < n; i++) {
        amx_type type = amx_animation_set_channel_type(job->set, ids[i]);
        if (component_count(type) == 0)
            continue;
        plottable++;
        if (job->panel_count == MAX_PANELS)
            continue;
        plot_panel *p = &job->panels[job->panel_count++];
        p->channel = ids[i];
        p->type = type;
        p->components = component_count(type);
        p->track = amx_animation_set_track(job->set, job->anim, ids[i]);
    }
    free(ids);
    if (plottable == 0)
        return cli_data_error(job->path, opts->channel_count ? "no animated numeric channel matches '%s'"
                                                             : "no animated numeric channel%s",
                              opts->channel_count ? opts->channels[0] : "");
    if (plottable > MAX_PANELS)
        fprintf(stderr, "animix: %s: drawing %d of %zu channels (choose with --channel)\n", cli_basename(job->path),
                MAX_PANELS, plottable);
    return CLI_EXIT_OK;
}

static int sample_panels(plot_job *job, cli_rig *rig)
{
    for (size_t p = 0; p < job->panel_count; p++)
        for (int c = 0; c < job->panels[p].components; c++)
            if (!(job->panels[p].values[c] = malloc(SAMPLES * sizeof(double))))
                return cli_data_error(job->path, "out of memory");
    for (int k = 0; k < SAMPLES; k++) {
        job->times[k] = job->from + (job->to - job->from) * k / (SAMPLES - 1);
        amx_result r = cli_rig_eval(rig, job->times[k]);
        if (r != AMX_OK)
            return cli_library_error(job->path, "mixer setup", r, NULL);
        for (size_t p = 0; p < job->panel_count; p++) {
            const amx_value *v = cli_rig_value(rig, job->panels[p].channel);
            for (int c = 0; c < job->panels[p].components; c++)
                job->panels[p].values[c][k] = component(v, c);
        }
    }
    return CLI_EXIT_OK;
}

/* ---- drawing ---- */

static void value_range(const plot_panel *p, double *lo, double *hi)
{
    *lo = (double)INFINITY;
    *hi = -(double)INFINITY;
    for (int c = 0; c < p->components; c++)
        for (int k = 0; k < SAMPLES; k++) {
            double v = p->values[c][k];
            if (isfinite(v)) {
                *lo = fmin(*lo, v);
                *hi = fmax(*hi, v);
            }
        }
    if (!(*lo <= *hi))
        *lo = *hi = 0.0;
}

/* Diamonds at the track's keys within the time range, when not too dense. */
static void draw_key_markers(cli_image *img, const cli_chart *chart, const plot_panel *p, uint32_t first,
                             uint32_t count)
{
    for (uint32_t k = first; k < first + count; k++) {
        float t = amx_track_key_time(p->track, k);
        amx_value v;
        if (amx_track_eval(p->track, t, NULL, &v) != AMX_OK)
            continue;
        for (int c = 0; c < p->components; c++)
            cli_draw_marker(img, cli_chart_x(chart, (double)t), cli_chart_y(chart, component(&v, c)), 3.5f,
                            component_color(p->type, c));
    }
}

static void panel_title(const plot_job *job, const plot_panel *p, uint32_t keys, bool markers, char *out,
                        size_t size)
{
    const char *kind = p->track ? amx_track_kind_name(amx_track_get_kind(p->track)) : "default";
    snprintf(out, size, "%s   (%s, %s track, %u key%s in range%s)", amx_animation_set_channel_name(job->set, p->channel),
             amx_type_name(p->type), kind, keys, keys == 1 ? "" : "s", markers ? ", marked \xe2\x97\x86" : "");
}

static void draw_panel(cli_image *img, const plot_job *job, const plot_panel *p, float top)
{
    cli_chart chart = {80.0f, top + 34.0f, (float)IMAGE_WIDTH - 110.0f, (float)PANEL_HEIGHT - 80.0f,
                       job->from, job->to, 0.0, 1.0};
    double y_step, x_step;
    value_range(p, &chart.y0, &chart.y1);
    cli_nice_range(&chart.y0, &chart.y1, 4, &y_step);
    if (!(chart.x1 > chart.x0)) {
        chart.x0 -= 0.5;
        chart.x1 += 0.5;
    }
    x_step = cli_nice_step(chart.x0, chart.x1, 10);
    uint32_t first = 0, keys = 0;
    if (p->track && amx_track_get_kind(p->track) != AMX_TRACK_KIND_DEFAULT)
        amx_track_keys_in_range(p->track, (float)chart.x0, (float)chart.x1, &first, &keys);
    bool markers = keys > 0 && (float)keys <= chart.width / 7.0f;
    char title[600];
    panel_title(job, p, keys, markers, title, sizeof title);
    cli_draw_text(img, chart.left, top + 20.0f, title, 14.0f, black, CLI_ALIGN_LEFT, CLI_FONT_BOLD);
    cli_chart_draw_axes(img, &chart, x_step, y_step, "time (s)", NULL, 11.0f);
    for (int c = 0; c < p->components; c++)
        cli_chart_polyline(img, &chart, job->times, p->values[c], SAMPLES, 2.0f, 0.0f, component_color(p->type, c));
    if (markers)
        draw_key_markers(img, &chart, p, first, keys);
    cli_legend_entry legend[4];
    int entries = p->components < 4 ? p->components : 4; /* at most x y z w */
    for (int c = 0; c < entries; c++)
        legend[c] = (cli_legend_entry){component_name(p->type, c), component_color(p->type, c), false};
    cli_draw_legend(img, chart.left + chart.width - 230.0f, top + 4.0f, 230.0f, legend, (size_t)entries, 12.0f);
}

static int draw_plot(const plot_job *job, const char *out_path)
{
    cli_image img;
    int height = 70 + (int)job->panel_count * PANEL_HEIGHT;
    if (!cli_image_create(&img, IMAGE_WIDTH, height, cli_rgb(255, 255, 255)))
        return cli_data_error(out_path, "out of memory");
    const amx_animation *anim = amx_animation_set_animation(job->set, job->anim);
    char title[512];
    snprintf(title, sizeof title, "%s \xe2\x80\x94 animation '%s'", cli_basename(job->path), amx_animation_name(anim));
    cli_draw_text(&img, 20.0f, 32.0f, title, 20.0f, black, CLI_ALIGN_LEFT, CLI_FONT_BOLD);
    snprintf(title, sizeof title, "sampled alone at weight 1 through the mixer, %.4g s to %.4g s", job->from, job->to);
    cli_draw_text(&img, 20.0f, 54.0f, title, 13.0f, gray, CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
    for (size_t p = 0; p < job->panel_count; p++)
        draw_panel(&img, job, &job->panels[p], 64.0f + (float)p * PANEL_HEIGHT);
    int status = cli_image_write_png(&img, out_path);
    cli_image_free(&img);
    return status;
}

static int run_plot(plot_job *job, const amx_asset *asset, const cli_opts *opts)
{
    const amx_animation *anim = amx_animation_set_animation(job->set, job->anim);
    job->from = opts->times.has_from ? opts->times.from : (double)amx_animation_begin(anim);
    job->to = opts->times.has_to ? opts->times.to : (double)amx_animation_end(anim);
    if (job->from > job->to)
        return cli_usage_error("plot", "--from %.9g is after --to %.9g", job->from, job->to);
    cli_mix mix = {0};
    mix.slot_count = 1;
    mix.wrap = AMX_WRAP_MODE_CLAMP;
    mix.slots[0] = cli_slot_of(job->anim, 1.0f, (double)amx_animation_begin(anim));
    cli_rig *rig = NULL;
    amx_result r = cli_rig_create(asset, NULL, &rig);
    if (r == AMX_OK)
        r = cli_rig_set_mix(rig, &mix);
    if (r == AMX_OK)
        r = cli_rig_eval(rig, job->from);
    int status = r == AMX_OK ? choose_panels(job, rig, opts) : cli_library_error(job->path, "mixer", r, NULL);
    if (status == CLI_EXIT_OK)
        status = sample_panels(job, rig);
    if (status == CLI_EXIT_OK)
        status = draw_plot(job, opts->output);
    cli_rig_free(rig);
    return status;
}

int cmd_plot(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_ANIM, CLI_OPT_CHANNEL, CLI_OPT_OUTPUT,
                                          CLI_OPT_FROM, CLI_OPT_TO};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    status = cli_expect_positional(command, &opts, 1, 1, "FILE");
    if (status == CLI_EXIT_OK && !opts.output)
        status = cli_usage_error(command, "missing -o OUT.png");
    plot_job *job = calloc(1, sizeof *job);
    amx_asset *asset = NULL;
    if (status == CLI_EXIT_OK && !job)
        status = cli_data_error(command, "out of memory");
    if (status == CLI_EXIT_OK) {
        job->path = opts.positional[0];
        status = cli_load_asset(job->path, &asset, NULL);
    }
    if (status == CLI_EXIT_OK) {
        job->set = amx_asset_animation_set(asset);
        status = cli_anim_or_first(job->path, job->set, opts.anim, &job->anim);
    }
    if (status == CLI_EXIT_OK)
        status = run_plot(job, asset, &opts);
    for (size_t p = 0; job && p < MAX_PANELS; p++)
        for (int c = 0; c < 4; c++)
            free(job->panels[p].values[c]);
    free(job);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
