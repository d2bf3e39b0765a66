/* demo.h - the panels of `animix demo`, computed and drawn.
 *
 * Panels on one character, each sampled through a play list and the mixer
 * over its own time span:
 *   temporal  A -> B with amx_playlist_transition (both in one sync group)
 *   layer     A 25% + B 75%, one sync group (phase-synchronised)
 *   per-bone  B on the lower body, C on the upper body (a weight template
 *             of the upper bone's subtree, inverted on B's slot)
 *   IK        A with two-bone IK putting the left foot on a step, the IK
 *             weight fading in through a play-list fade
 *   additive  A with an additive layer on top: L (bow for the embedded
 *             character, else C) made additive against its first frame, in
 *             an additive slot whose weight fades in
 * For the embedded character A, B, C are walk, run and shoot. */
#ifndef ANIMIX_DEMO_H
#define ANIMIX_DEMO_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/animix.h"
#include "pose.h"
#include "raster.h"
#include "rig.h"

#define DEMO_SAMPLES 241  /* chart samples per panel */
#define DEMO_POSE_EVERY 30 /* a pose every 30 samples: 9 poses */
#define DEMO_POSES ((DEMO_SAMPLES - 1) / DEMO_POSE_EVERY + 1)
#define DEMO_PANELS DEMO_KIND_COUNT
#define DEMO_ANIMS 2      /* animations per panel */

typedef enum demo_kind {
    DEMO_TEMPORAL,
    DEMO_LAYER,
    DEMO_PER_BONE,
    DEMO_IK,
    DEMO_ADDITIVE,
    DEMO_KIND_COUNT
} demo_kind;

typedef struct demo_panel {
    demo_kind kind;
    char title[200], subtitle[300];
    double t0, t1;
    uint32_t anims[DEMO_ANIMS];          /* in the set */
    cli_color colors[DEMO_ANIMS];
    char labels[DEMO_ANIMS][96];         /* legend text */
    double times[DEMO_SAMPLES];
    double weights[DEMO_ANIMS][DEMO_SAMPLES]; /* slot weight of each animation */
    double phases[DEMO_ANIMS][DEMO_SAMPLES];  /* (local time - begin) / length */
    double band_t0, band_t1;             /* the transition, when temporal */
    amx_vec3 *joints;                    /* [DEMO_POSES][bones] */
    cli_color *bone_colors;              /* [DEMO_POSES][bones] */
    double max_upper_error, max_lower_error; /* per-bone: degrees from C alone / B alone */
    amx_vec3 ik_targets[DEMO_POSES];     /* IK: the target of each pose, up axis made Y */
    double max_rest_error;               /* IK: degrees from A alone while the IK weight is 0 */
    double ik_max_distance;              /* IK: largest |foot - target| at IK weight 1 */
    uint32_t ik_full, ik_reached;        /* IK: samples at weight 1, and of those reached */
    double layer_fade_end;               /* additive: the layer's weight reaches 1 at this time */
    double max_layer_error;              /* additive: degrees from the formula at weight 1 */
    uint32_t layer_full;                 /* additive: samples at weight 1 */
} demo_panel;

/* The IK panel's set-up: the foot, its target on top of a step. */
typedef struct demo_step {
    bool found;            /* a foot with two ancestors was found */
    uint32_t foot;
    uint32_t follow;       /* the target travels horizontally with this bone (the hips) */
    amx_vec3 target;       /* model space, at t = 0 */
    amx_vec3 follow_origin; /* the followed joint at t = 0 */
    float drop, back, front; /* the step relative to the target (view units): its top is `drop` below,
                                it spans from `back` behind to `front` ahead */
    double fade_end;       /* the IK weight reaches 1 at this time */
} demo_step;

typedef struct demo_scene {
    const char *source;          /* "embedded character" or the file's name */
    const amx_asset *asset;
    const amx_skeleton *skel;
    uint32_t bone_count;
    bool *drawn;                 /* [bones] */
    cli_up_axis up;
    uint32_t a, b, c;            /* the three animations */
    uint32_t upper_bone;
    int32_t upper_template;      /* template of the set for the upper body, or -1 (masks) */
    amx_weight_template *upper_mask, *lower_mask; /* owned, when upper_template < 0 */
    demo_step step;
    uint32_t layer;                 /* the animation made additive */
    amx_animation_set *layer_set;   /* owned: [0] a copy of A, [1] the layer's additive animation */
    demo_panel panels[DEMO_PANELS];
} demo_scene;

/* The angle between two rotations, in degrees (exact for equal ones). */
double demo_rotation_difference_degrees(amx_quat a, amx_quat b);

/* Builds scene->layer_set. */
int demo_prepare_layer(demo_scene *scene);
/* Records the additive check of one sample (at layer weight 1). */
void demo_check_layer(const demo_scene *scene, demo_panel *panel, const cli_rig *rig);

/* Finds the left foot and places the step in front of it (A's pose at t = 0). */
int demo_prepare_step(demo_scene *scene);
/* The IK job of the panel (fading in from fade_from to scene->step.fade_end). */
void demo_ik_spec(const demo_scene *scene, double fade_from, cli_ik *out);
/* Bone colours of the IK panel: the leg turns orange with the IK weight. */
void demo_color_ik_leg(const demo_scene *scene, const cli_rig *rig, double ik_weight, cli_color *colors);
/* Records the IK check of one sample (distance to the target at weight 1). */
void demo_check_ik(const demo_scene *scene, demo_panel *panel, const cli_rig *rig);

/* Fills the panels (poses, weights, checks). Returns an exit status. */
int demo_compute(demo_scene *scene);
/* Draws the picture and writes it as a PNG. */
int demo_draw(const demo_scene *scene, const char *path);
void demo_scene_free(demo_scene *scene);

/* Length of animation i (end - begin; 1 s for a still animation). */
double demo_length(const demo_scene *scene, uint32_t anim);

#endif /* ANIMIX_DEMO_H */
