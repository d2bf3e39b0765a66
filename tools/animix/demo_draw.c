/* The demo picture: for each blend, poses over time above its slot weights. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chart.h"
#include "cli.h"
#include "demo.h"

#define WIDTH 1200
#define HEADER 86
#define PANEL 352
#define STRIP 196  /* pose strip height */
#define CHART 62   /* weight chart height */
#define LEFT 84
#define RIGHT 70

static const cli_color ink = {25, 25, 25};
static const cli_color muted = {105, 105, 105};
static const cli_color guide = {205, 205, 205};
static const cli_color ground = {170, 170, 170};
static const cli_color band = {255, 244, 214};
static const cli_color step_fill = {222, 214, 200};
static const cli_color target_ink = {230, 140, 0};

typedef struct pose_scale {
    float scale;
    float ground_y;
} pose_scale;

/* One scale for every pose of every panel: the tallest pose fills the strip. */
static pose_scale common_scale(const demo_scene *s)
{
    float lo = INFINITY, hi = -INFINITY, widest = 0.0f;
    for (int i = 0; i < DEMO_PANELS; i++)
        for (int k = 0; k < DEMO_POSES; k++) {
            float x0, x1, y0, y1;
            cli_pose_bounds(s->panels[i].joints + (size_t)k * s->bone_count, s->drawn, s->bone_count, CLI_VIEW_SIDE,
                            &x0, &x1, &y0, &y1);
            lo = fminf(lo, y0);
            hi = fmaxf(hi, y1);
            widest = fmaxf(widest, x1 - x0);
        }
    float spacing = (float)(WIDTH - LEFT - RIGHT) / (DEMO_POSES - 1);
    float sy = hi > lo ? (STRIP - 40.0f) / (hi - lo) : 1.0f;
    float sx = widest > 0.0f ? spacing * 1.15f / widest : sy;
    pose_scale ps = {fminf(sx, sy), lo};
    if (!isfinite(ps.scale) || ps.scale <= 0.0f)
        ps.scale = 1.0f;
    return ps;
}

static cli_chart panel_chart(const demo_panel *p, float top)
{
    cli_chart c = {LEFT, top + 50.0f + STRIP + 8.0f, (float)(WIDTH - LEFT - RIGHT), CHART, p->t0, p->t1, 0.0, 1.0};
    return c;
}

/* The step of the IK panel under the pose's target, seen from the side, standing on the ground line. */
static void draw_step(cli_image *img, const demo_step *step, amx_vec3 target, const cli_pose_frame *frame,
                      float ground_px)
{
    float x0, x1, top, unused;
    amx_vec3 corner = amx_vec3_make(0.0f, target.y - step->drop, target.z);
    cli_pose_project(frame, amx_vec3_make(0.0f, corner.y, corner.z - step->back), CLI_VIEW_SIDE, &x0, &top);
    cli_pose_project(frame, amx_vec3_make(0.0f, corner.y, corner.z + step->front), CLI_VIEW_SIDE, &x1, &unused);
    if (top < ground_px)
        cli_fill_rect(img, x0, top, x1 - x0, ground_px - top, step_fill);
}

static void draw_poses(cli_image *img, const demo_scene *s, const demo_panel *p, const cli_chart *chart, float top,
                       pose_scale ps)
{
    float ground_px = top + 50.0f + STRIP - 22.0f;
    cli_fill_rect(img, LEFT - 10.0f, ground_px, (float)(WIDTH - LEFT - RIGHT) + 20.0f, 1.0f, ground);
    for (int k = 0; k < DEMO_POSES; k++) {
        double t = p->times[k * DEMO_POSE_EVERY];
        const amx_vec3 *joints = p->joints + (size_t)k * s->bone_count;
        float x0, x1, y0, y1;
        cli_pose_bounds(joints, s->drawn, s->bone_count, CLI_VIEW_SIDE, &x0, &x1, &y0, &y1);
        float px = cli_chart_x(chart, t);
        cli_draw_dashed_line(img, px, ground_px + 16.0f, px, chart->top + chart->height, 1.0f, 3.0f, guide);
        cli_pose_frame frame = {px, ground_px, (x0 + x1) * 0.5f, ps.ground_y, ps.scale};
        if (p->kind == DEMO_IK && s->step.found)
            draw_step(img, &s->step, p->ik_targets[k], &frame, ground_px);
        cli_draw_pose(img, s->skel, joints, s->drawn, CLI_VIEW_SIDE, &frame,
                      p->bone_colors + (size_t)k * s->bone_count, 3.0f);
        if (p->kind == DEMO_IK && s->step.found)
            cli_draw_target(img, &frame, p->ik_targets[k], CLI_VIEW_SIDE, target_ink);
        char label[32];
        snprintf(label, sizeof label, "%.2f s", t);
        cli_draw_text(img, px, ground_px + 13.0f, label, 10.5f, muted, CLI_ALIGN_CENTER, CLI_FONT_REGULAR);
    }
}

/* Panels whose second weight curve may lie on the first draw it dashed. */
static bool second_curve_dashed(demo_kind kind)
{
    return kind == DEMO_PER_BONE || kind == DEMO_IK || kind == DEMO_ADDITIVE;
}

static void draw_weights(cli_image *img, const demo_panel *p, const cli_chart *chart)
{
    if (p->kind == DEMO_TEMPORAL) {
        float a = cli_chart_x(chart, p->band_t0), b = cli_chart_x(chart, p->band_t1);
        cli_fill_rect(img, a, chart->top, b - a, chart->height, band);
        cli_draw_text(img, (a + b) * 0.5f, chart->top + 12.0f, "transition", 10.5f, muted, CLI_ALIGN_CENTER,
                      CLI_FONT_REGULAR);
    }
    double step = cli_nice_step(chart->x0, chart->x1, 12);
    cli_chart_draw_axes(img, chart, step, 0.5, "time (s)", NULL, 10.5f);
    cli_draw_text(img, 18.0f, chart->top + chart->height * 0.5f + 4.0f, "weight", 11.0f, muted, CLI_ALIGN_LEFT,
                  CLI_FONT_REGULAR);
    if (p->kind == DEMO_LAYER) /* the shared phase: a sawtooth, drawn tooth by tooth */
        for (int k = 0, start = 0; k < DEMO_SAMPLES; k++)
            if (k == DEMO_SAMPLES - 1 || p->phases[0][k + 1] < p->phases[0][k]) {
                cli_chart_polyline(img, chart, p->times + start, p->phases[0] + start, (size_t)(k - start + 1), 1.3f,
                                   3.0f, muted);
                start = k + 1;
            }
    for (int i = 0; i < DEMO_ANIMS; i++) {
        bool overlaps = i == 1 && second_curve_dashed(p->kind);
        cli_chart_polyline(img, chart, p->times, p->weights[i], DEMO_SAMPLES, 2.5f, overlaps ? 6.0f : 0.0f,
                           p->colors[i]);
    }
    if (p->kind == DEMO_PER_BONE)
        cli_draw_text(img, chart->left + chart->width * 0.5f, chart->top + chart->height * 0.5f + 12.0f,
                      "both slots at weight 1: the template decides which bones each one drives", 11.0f, muted,
                      CLI_ALIGN_CENTER, CLI_FONT_REGULAR);
}

static void draw_panel_legend(cli_image *img, const demo_panel *p, float top)
{
    cli_legend_entry entries[DEMO_ANIMS + 1];
    size_t n = 0;
    for (int i = 0; i < DEMO_ANIMS; i++)
        entries[n++] = (cli_legend_entry){p->labels[i], p->colors[i], i == 1 && second_curve_dashed(p->kind)};
    if (p->kind == DEMO_LAYER)
        entries[n++] = (cli_legend_entry){"shared phase", muted, true};
    float width = 0.0f;
    for (size_t i = 0; i < n; i++)
        width += 46.0f + cli_text_width(entries[i].label, 12.0f, CLI_FONT_REGULAR);
    cli_draw_legend(img, (float)(WIDTH - RIGHT) - width, top + 8.0f, width + 4.0f, entries, n, 12.0f);
}

static void draw_panel(cli_image *img, const demo_scene *s, const demo_panel *p, int index, pose_scale ps)
{
    float top = HEADER + (float)index * PANEL;
    cli_fill_rect(img, 16.0f, top, WIDTH - 32.0f, 1.0f, cli_rgb(215, 215, 215));
    char title[240];
    snprintf(title, sizeof title, "%d. %s", index + 1, p->title);
    cli_draw_text(img, 20.0f, top + 25.0f, title, 17.0f, ink, CLI_ALIGN_LEFT, CLI_FONT_BOLD);
    cli_draw_text(img, 20.0f, top + 44.0f, p->subtitle, 12.0f, muted, CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
    draw_panel_legend(img, p, top);
    cli_chart chart = panel_chart(p, top);
    draw_weights(img, p, &chart);
    draw_poses(img, s, p, &chart, top, ps);
}

static void draw_header(cli_image *img, const demo_scene *s)
{
    cli_draw_text(img, 20.0f, 32.0f, "animix demo \xe2\x80\x94 blending, IK and additive layers", 22.0f, ink,
                  CLI_ALIGN_LEFT, CLI_FONT_BOLD);
    char line[400];
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    snprintf(line, sizeof line,
             "%s, %u bones, seen from its right side; each bone is coloured by the animations that drive it:",
             s->source, s->bone_count);
    cli_draw_text(img, 20.0f, 56.0f, line, 13.0f, muted, CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
    uint32_t anims[3] = {s->a, s->b, s->c};
    cli_legend_entry entries[3];
    char labels[3][96];
    size_t n = 0;
    for (int i = 0; i < 3; i++) {
        if (i > 0 && anims[i] == anims[i - 1])
            continue;
        snprintf(labels[n], sizeof labels[n], "%s (%.3g s)",
                 amx_animation_name(amx_animation_set_animation(set, anims[i])), demo_length(s, anims[i]));
        entries[n] = (cli_legend_entry){labels[n], s->panels[i == 2 ? 2 : 0].colors[i == 2 ? 1 : i], false};
        n++;
    }
    cli_draw_legend(img, 20.0f, 62.0f, WIDTH - 40.0f, entries, n, 12.5f);
}

int demo_draw(const demo_scene *s, const char *path)
{
    cli_image img;
    if (!cli_image_create(&img, WIDTH, HEADER + DEMO_PANELS * PANEL + 6, cli_rgb(255, 255, 255)))
        return cli_data_error(path, "out of memory");
    pose_scale ps = common_scale(s);
    draw_header(&img, s);
    for (int i = 0; i < DEMO_PANELS; i++)
        draw_panel(&img, s, &s->panels[i], i, ps);
    int status = cli_image_write_png(&img, path);
    cli_image_free(&img);
    return status;
}
