/* demo.h - the three blends of `animix demo`, computed and drawn.
 *
 * Three panels on one character, each sampled through a play list and the
 * mixer over its own time span:
 *   temporal  A -> B with amx_playlist_transition (both in one sync group)
 *   layer     A 25% + B 75%, one sync group (phase-synchronised)
 *   per-bone  B on the lower body, C on the upper body (a weight template
 *             of the upper bone's subtree, inverted on B's slot)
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
#define DEMO_PANELS 3
#define DEMO_ANIMS 2      /* animations per panel */

typedef enum demo_kind {
    DEMO_TEMPORAL,
    DEMO_LAYER,
    DEMO_PER_BONE,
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
} demo_panel;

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
    demo_panel panels[DEMO_PANELS];
} demo_scene;

/* Fills the panels (poses, weights, checks). Returns an exit status. */
int demo_compute(demo_scene *scene);
/* Draws the picture and writes it as a PNG. */
int demo_draw(const demo_scene *scene, const char *path);
void demo_scene_free(demo_scene *scene);

/* Length of animation i (end - begin; 1 s for a still animation). */
double demo_length(const demo_scene *scene, uint32_t anim);

#endif /* ANIMIX_DEMO_H */
