/* Drawing skeleton poses. */
#include "pose.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

amx_vec3 cli_up_point(amx_vec3 p, cli_up_axis up) { return up == CLI_UP_Z ? amx_vec3_make(p.x, p.z, -p.y) : p; }

void cli_pose_joints(const cli_rig *rig, cli_up_axis up, amx_vec3 *out)
{
    const amx_skeleton *skel = amx_skeleton_instance_skeleton(rig->instance);
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(rig->instance);
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++)
        out[b] = cli_up_point(amx_vec3_make(model[b].m[9], model[b].m[10], model[b].m[11]), up);
}

bool cli_name_contains(const char *name, const char *word)
{
    char lower[256];
    size_t n = 0;
    for (; name[n] && n + 1 < sizeof lower; n++)
        lower[n] = (char)tolower((unsigned char)name[n]);
    lower[n] = '\0';
    return strstr(lower, word) != NULL;
}

/* First bone whose name contains one of the (lower-case) words, or -1. */
static int32_t find_bone_like(const amx_skeleton *skel, const char *const *words, int count)
{
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++)
        for (int w = 0; w < count; w++)
            if (cli_name_contains(amx_skeleton_bone_name(skel, b), words[w]))
                return (int32_t)b;
    return -1;
}

cli_up_axis cli_guess_up_axis(const amx_skeleton *skel, const amx_vec3 *joints, const bool *drawn)
{
    static const char *const heads[] = {"head"}, *const feet[] = {"foot", "toe", "ankle"};
    int32_t head = find_bone_like(skel, heads, 1), foot = find_bone_like(skel, feet, 3);
    if (head >= 0 && foot >= 0) {
        amx_vec3 d = amx_vec3_sub(joints[head], joints[foot]);
        return d.z > 2.0f * fabsf(d.y) ? CLI_UP_Z : CLI_UP_Y;
    }
    float z0, z1, y0, y1;
    cli_pose_bounds(joints, drawn, amx_skeleton_bone_count(skel), CLI_VIEW_SIDE, &z0, &z1, &y0, &y1);
    return z1 - z0 > 1.5f * (y1 - y0) ? CLI_UP_Z : CLI_UP_Y;
}

float cli_view_x(amx_vec3 p, cli_view view) { return view == CLI_VIEW_FRONT ? -p.x : p.z; }

/* ---- sides ---- */

static bool is_separator(char c) { return c == '\0' || c == '_' || c == '.' || c == ' ' || c == ':' || c == '-'; }

/* True when the lower-case name has the side letter as a separate token
 * ("l_arm", "arm.l", "bip01 l thigh") or the side word anywhere. */
static bool has_side(const char *lower, char letter, const char *word)
{
    if (strstr(lower, word))
        return true;
    size_t n = strlen(lower);
    for (size_t i = 0; i < n; i++)
        if (lower[i] == letter && (i == 0 || is_separator(lower[i - 1])) && is_separator(lower[i + 1]))
            return true;
    return false;
}

int cli_bone_side(const char *name)
{
    char lower[256];
    size_t n = 0;
    for (; name[n] && n + 1 < sizeof lower; n++)
        lower[n] = (char)tolower((unsigned char)name[n]);
    lower[n] = '\0';
    if (has_side(lower, 'l', "left"))
        return 1;
    if (has_side(lower, 'r', "right"))
        return -1;
    return 0;
}

cli_color cli_bone_color(const char *name)
{
    int side = cli_bone_side(name);
    return side > 0 ? cli_rgb(31, 104, 180) : side < 0 ? cli_rgb(200, 45, 45) : cli_rgb(60, 60, 60);
}

/* Bones in the subtree of each bone (the bone included). */
static void subtree_sizes(const amx_skeleton *skel, uint32_t *sizes)
{
    uint32_t n = amx_skeleton_bone_count(skel);
    for (uint32_t b = 0; b < n; b++)
        sizes[b] = 1;
    for (uint32_t b = n; b-- > 0;) { /* children after parents: sum up from the leaves */
        int32_t parent = amx_skeleton_bone_parent(skel, b);
        if (parent >= 0)
            sizes[parent] += sizes[b];
    }
}

/* dominant[r] for every root r: its child holding 3/4 of the bones when r has
 * several children, else -1 (-1 for the other bones too). One pass. */
static void dominant_children(const amx_skeleton *skel, const uint32_t *sizes, uint32_t *children, int32_t *dominant)
{
    uint32_t n = amx_skeleton_bone_count(skel);
    for (uint32_t b = 0; b < n; b++) {
        children[b] = 0;
        dominant[b] = -1;
    }
    for (uint32_t b = 0; b < n; b++) {
        int32_t p = amx_skeleton_bone_parent(skel, b);
        if (p < 0 || amx_skeleton_bone_parent(skel, (uint32_t)p) >= 0)
            continue;
        children[p]++;
        if (4 * sizes[b] >= 3 * n)
            dominant[p] = (int32_t)b;
    }
    for (uint32_t b = 0; b < n; b++)
        if (children[b] < 2)
            dominant[b] = -1;
}

/* A root with a dominant child draws that child's subtree only (the rest of
 * the root's tree, e.g. a camera or props beside the character, is hidden).
 * In parent-before-child order: top[b] is b's root, kept[b] whether b lies in
 * the dominant child's subtree of its root. O(n). */
void cli_pose_drawn_bones(const amx_skeleton *skel, bool *drawn)
{
    uint32_t n = amx_skeleton_bone_count(skel);
    uint32_t *sizes = malloc(n * sizeof *sizes), *top = malloc(n * sizeof *top);
    int32_t *dominant = malloc(n * sizeof *dominant);
    bool *kept = malloc(n * sizeof *kept);
    for (uint32_t b = 0; b < n; b++)
        drawn[b] = true;
    if (sizes && top && dominant && kept) {
        subtree_sizes(skel, sizes);
        dominant_children(skel, sizes, top, dominant); /* top[] as the child counts' scratch */
        for (uint32_t b = 0; b < n; b++) {
            int32_t p = amx_skeleton_bone_parent(skel, b);
            top[b] = p < 0 ? b : top[p];
            kept[b] = dominant[top[b]] == (int32_t)b || (p >= 0 && kept[p]);
            drawn[b] = dominant[top[b]] < 0 || kept[b];
        }
    }
    free(sizes), free(top), free(dominant), free(kept);
}

void cli_pose_bounds(const amx_vec3 *joints, const bool *drawn, uint32_t count, cli_view view, float *x_min,
                     float *x_max, float *y_min, float *y_max)
{
    *x_min = *y_min = INFINITY;
    *x_max = *y_max = -INFINITY;
    for (uint32_t b = 0; b < count; b++) {
        if (drawn && !drawn[b])
            continue;
        float x = cli_view_x(joints[b], view), y = joints[b].y;
        if (!isfinite(x) || !isfinite(y))
            continue;
        *x_min = fminf(*x_min, x);
        *x_max = fmaxf(*x_max, x);
        *y_min = fminf(*y_min, y);
        *y_max = fmaxf(*y_max, y);
    }
    if (!(*x_min <= *x_max))
        *x_min = *x_max = *y_min = *y_max = 0.0f;
}

/* ---- drawing ---- */

void cli_pose_project(const cli_pose_frame *f, amx_vec3 p, cli_view view, float *x, float *y)
{
    *x = f->screen_x + (cli_view_x(p, view) - f->center_x) * f->scale;
    *y = f->screen_y - (p.y - f->ground_y) * f->scale;
}

/* Draws the bones whose side is `side` (depth layer of the side view). */
typedef struct pose_layer {
    const amx_skeleton *skel;
    const amx_vec3 *joints;
    const bool *drawn;
    const cli_color *colors;
    cli_view view;
    float width;
} pose_layer;

static void draw_layer(cli_image *img, const pose_layer *l, const cli_pose_frame *frame, int side, bool pale)
{
    const amx_skeleton *skel = l->skel;
    const cli_color *colors = l->colors;
    const amx_vec3 *joints = l->joints;
    cli_view view = l->view;
    float width = l->width;
    uint32_t n = amx_skeleton_bone_count(skel);
    for (uint32_t b = 0; b < n; b++) {
        int32_t parent = amx_skeleton_bone_parent(skel, b);
        const char *name = amx_skeleton_bone_name(skel, b);
        if (parent < 0 || (l->drawn && (!l->drawn[b] || !l->drawn[parent])) ||
            (side != 2 && cli_bone_side(name) != side))
            continue;
        cli_color c = colors ? colors[b] : cli_bone_color(name);
        if (pale)
            c = cli_color_mix(c, cli_rgb(255, 255, 255), 0.45f);
        float x0, y0, x1, y1;
        cli_pose_project(frame, joints[parent], view, &x0, &y0);
        cli_pose_project(frame, joints[b], view, &x1, &y1);
        cli_draw_line(img, x0, y0, x1, y1, width, c);
        cli_fill_circle(img, x1, y1, width * 0.65f, cli_color_mix(c, cli_rgb(0, 0, 0), 0.35f));
    }
}

void cli_draw_pose(cli_image *img, const amx_skeleton *skel, const amx_vec3 *joints, const bool *drawn,
                   cli_view view, const cli_pose_frame *frame, const cli_color *colors, float line_width)
{
    pose_layer layer = {skel, joints, drawn, colors, view, line_width};
    if (view == CLI_VIEW_SIDE) { /* seen from the right: the left side is behind */
        draw_layer(img, &layer, frame, 1, true);
        draw_layer(img, &layer, frame, 0, false);
        draw_layer(img, &layer, frame, -1, false);
    } else {
        draw_layer(img, &layer, frame, 2, false);
    }
}

void cli_draw_target(cli_image *img, const cli_pose_frame *frame, amx_vec3 p, cli_view view, cli_color c)
{
    float x, y;
    cli_pose_project(frame, p, view, &x, &y);
    cli_draw_line(img, x - 5.0f, y - 5.0f, x + 5.0f, y + 5.0f, 1.6f, c);
    cli_draw_line(img, x - 5.0f, y + 5.0f, x + 5.0f, y - 5.0f, 1.6f, c);
}
