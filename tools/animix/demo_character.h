/* demo_character.h - the embedded character of `animix demo`.
 *
 * A 29-bone biped (metres, Y up, facing +Z, +X on its left) named
 * "character", four looping in-place animations authored with every key
 * kind, and one weight template:
 *   walk   1.0 s  legs: TCB rotation keys, hips: TCB position keys,
 *                 arms: linear rotation keys
 *   run    0.7 s  smooth Bezier rotation keys, Bezier hips with tangents,
 *                 linear arms
 *   shoot  1.2 s  upper body only: linear aim keys, constant (stepped)
 *                 recoil keys on the right forearm
 *   bow    2.0 s  the spine bends forward and back (linear keys, rest at
 *                 the first key): the demo's additive layer
 *   upper_body    the subtree of "Spine" at weight 1, the rest at 0
 * The hips height of walk and run is computed from the leg angles so that
 * the lowest foot touches the ground. */
#ifndef ANIMIX_DEMO_CHARACTER_H
#define ANIMIX_DEMO_CHARACTER_H

#include "animix/animix.h"

#define CLI_DEMO_SKELETON "character"
#define CLI_DEMO_UPPER_BONE "Spine"

/* On success *out owns a new asset (amx_asset_free). */
amx_result cli_demo_character_create(amx_asset **out, amx_error *err);

#endif /* ANIMIX_DEMO_CHARACTER_H */
