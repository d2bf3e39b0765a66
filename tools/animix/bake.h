/* bake.h - animix mix --bake OUT --rate HZ: the mix as one animation.
 *
 * The mix (slots, weights, offsets, templates, masks, additive slots, sync,
 * wrap: cli_mix) plays on `skeleton` through the runtime's character
 * (rig.h) at the times from, from + 1/HZ, from + 2/HZ, ... <= to, and `to`
 * itself (key times as floats; a time whose float equals the previous one's
 * is left out). At each time every bone's local pos, rotquat and scale, as
 * the mixer left them, become a LINEAR key of the tracks "<bone>.pos",
 * "<bone>.rotquat", "<bone>.scale" of the animation "mix"; a channel whose
 * every key is the bone's rest value, bit for bit, gets no track (it reads
 * back as the rest). So the baked file read back gives the mixer's pose at
 * every key time (between keys: LINEAR interpolation of those poses). The
 * asset written holds that animation and a copy of the skeleton, as
 * animix convert writes it (.glb, .gltf, .bvh, .amx, .json). */
#ifndef ANIMIX_BAKE_H
#define ANIMIX_BAKE_H

#include <stdbool.h>
#include <stddef.h>

#include "animix/animix.h"
#include "args.h"
#include "rig.h"

/* Poses of every bone at increasing times (key times): entry [frame * bones + bone]. */
typedef struct cli_frames {
    float *times;
    amx_vec3 *pos, *scale;
    amx_quat *rot;
    uint32_t count, bones; /* count: frames filled (times[0..count-1]) */
} cli_frames;

/* Room for count frames of `bones` bones (count set to 0); false when out of memory. */
bool cli_frames_alloc(cli_frames *f, size_t count, uint32_t bones);
void cli_frames_set(cli_frames *f, uint32_t frame, uint32_t bone, amx_vec3 pos, amx_quat rot, amx_vec3 scale);
void cli_frames_free(cli_frames *f);
/* *out: the animation `name` of the frames (the tracks described above) and
 * a copy of skeleton named skeleton_name. An exit status (errors name path). */
int cli_frames_asset(const char *path, const cli_frames *f, const amx_skeleton *skeleton, const char *skeleton_name,
                     const char *name, amx_asset **out);

/* Bakes mix (on asset's set) over [from, to] at rate Hz into *out: the
 * animation and a copy of skeleton named skeleton_name. Returns an exit
 * status (a data error naming path). */
int cli_bake_mix(const char *path, const amx_asset *asset, const cli_mix *mix, const amx_skeleton *skeleton,
                 const char *skeleton_name, double from, double to, double rate, amx_asset **out);

#endif /* ANIMIX_BAKE_H */
