/* pose.h - skeleton poses as pictures: joint positions from a rig's model
 * matrices, projected to a front view (looking at the character's front,
 * which faces +Z) or a side view (from its right, +Z to the right), bones
 * drawn as segments from parent to child. */
#ifndef ANIMIX_POSE_H
#define ANIMIX_POSE_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/animix.h"
#include "raster.h"
#include "rig.h"

typedef enum cli_view {
    CLI_VIEW_FRONT,
    CLI_VIEW_SIDE,
    CLI_VIEW_COUNT
} cli_view;

typedef enum cli_up_axis {
    CLI_UP_Y,
    CLI_UP_Z, /* Z-up files: (x, y, z) is shown as (x, z, -y) */
    CLI_UP_AXIS_COUNT
} cli_up_axis;

/* A model-space point with the up axis made Y. */
amx_vec3 cli_up_point(amx_vec3 p, cli_up_axis up);
/* Joint positions (model space, up axis made Y) of the rig's skeleton after cli_rig_eval. */
void cli_pose_joints(const cli_rig *rig, cli_up_axis up, amx_vec3 *out);
/* Z when the skeleton's head is far more above its feet along Z than along
 * Y in the model-space joints[] (bones named "head" and "foot"/"toe"/"ankle";
 * without such names: when the drawn bones extend far more along Z than Y),
 * else Y. */
cli_up_axis cli_guess_up_axis(const amx_skeleton *skel, const amx_vec3 *joints, const bool *drawn);
/* Horizontal picture coordinate of a point in a view (the vertical one is y). */
float cli_view_x(amx_vec3 p, cli_view view);

/* True when the name, lower-cased (its first 255 bytes), contains the lower-case word. */
bool cli_name_contains(const char *name, const char *word);
/* -1 for a bone of the character's right side, +1 for the left, 0 otherwise,
 * guessed from its name ("LeftArm", "l_hand", "Bip01 R Thigh", "arm.L", ...). */
int cli_bone_side(const char *name);
/* The default colour of a bone: left blue, right red, the rest dark grey. */
cli_color cli_bone_color(const char *name);

/* Which bones are drawn (drawn[bone_count]): all, except that a root with
 * several children of which one holds 3/4 of the bones (an FBX scene root
 * with cameras and lights beside the character) keeps only that child's subtree. */
void cli_pose_drawn_bones(const amx_skeleton *skel, bool *drawn);

/* Horizontal and vertical extent of the drawn joints in a view. */
void cli_pose_bounds(const amx_vec3 *joints, const bool *drawn, uint32_t count, cli_view view, float *x_min,
                     float *x_max, float *y_min, float *y_max);

/* Where a pose goes: picture x of view coordinate `center_x`, picture y of
 * height `ground_y`, pixels per unit. */
typedef struct cli_pose_frame {
    float screen_x, screen_y;
    float center_x, ground_y;
    float scale;
} cli_pose_frame;

/* Draws the drawn bones (colors[bone]; NULL: cli_bone_color) and the joints.
 * In the side view, the far (left) side is drawn first and paler. */
void cli_draw_pose(cli_image *img, const amx_skeleton *skel, const amx_vec3 *joints, const bool *drawn,
                   cli_view view, const cli_pose_frame *frame, const cli_color *colors, float line_width);

/* Picture coordinates of a point (up axis made Y) in a view. */
void cli_pose_project(const cli_pose_frame *frame, amx_vec3 p, cli_view view, float *x, float *y);
/* An IK target: a small cross at p (up axis made Y). */
void cli_draw_target(cli_image *img, const cli_pose_frame *frame, amx_vec3 p, cli_view view, cli_color c);

#endif /* ANIMIX_POSE_H */
