/* The additive panel of the demo: an animation made additive against its
 * first frame (amx_additive_animation), layered on A in an additive slot
 * whose weight fades in, and a check of the result against the formula. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "demo.h"

/* The set of the panel: [0] a copy of A, [1] the additive animation of the layer. */
static amx_result build_layer_set(demo_scene *s, amx_error *err)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    const amx_animation *layer = amx_animation_set_animation(set, s->layer);
    amx_animation *anims[2] = {NULL, NULL};
    amx_additive_desc desc = {0};
    desc.source = layer;
    desc.name = "layer_additive";
    amx_result r = amx_animation_copy(amx_animation_set_animation(set, s->a), "base", NULL, &anims[0], err);
    if (r == AMX_OK)
        r = amx_additive_animation(&desc, NULL, &anims[1], err);
    if (r == AMX_OK) {
        amx_animation_set_desc sd = {anims, 2, NULL, 0};
        r = amx_animation_set_create(&sd, NULL, &s->layer_set, err);
    }
    if (r != AMX_OK) {
        amx_animation_free(anims[0]);
        amx_animation_free(anims[1]);
    }
    return r;
}

int demo_prepare_layer(demo_scene *s)
{
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    uint32_t bow;
    s->layer = amx_animation_set_find_animation(set, "bow", &bow) == AMX_OK ? bow : s->c;
    amx_error err = {AMX_OK, ""};
    amx_result r = build_layer_set(s, &err);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(s->source, "additive layer", r, &err);
}

/* ---- the check ---- */

static amx_quat rotation_at(const amx_track *track, float t, amx_quat fallback)
{
    amx_value v;
    return track && amx_track_eval(track, t, NULL, &v) == AMX_OK && v.type == AMX_TYPE_QUAT ? v.as.q : fallback;
}

static const amx_track *bone_track(const amx_animation *anim, const char *bone)
{
    char name[300];
    uint32_t index;
    snprintf(name, sizeof name, "%s.rotquat", bone);
    return amx_animation_find_track(anim, name, &index) == AMX_OK ? amx_animation_track(anim, index) : NULL;
}

/* a b in double, normalised. */
static void quat_mul_d(const double a[4], const double b[4], double out[4])
{
    double r[4] = {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                   a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                   a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
                   a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
    double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (int i = 0; i < 4; i++)
        out[i] = n > 0.0 ? r[i] / n : (i == 3);
}

/* At additive weight 1 every bone's rotation must be
 *   q_A(t_A) conj(q_L(ref)) q_L(t_L)
 * computed here from the source tracks of A and of the layer L (not from the
 * additive animation), ref = L's begin; bones a track lacks use the rest. */
void demo_check_layer(const demo_scene *s, demo_panel *p, const cli_rig *rig)
{
    if (amx_mixer_slot_weight(rig->mixer, 1) < 1.0f)
        return;
    const amx_animation_set *set = amx_asset_animation_set(s->asset);
    const amx_animation *base = amx_animation_set_animation(set, s->a);
    const amx_animation *layer = amx_animation_set_animation(set, s->layer);
    float ta = amx_mixer_slot_time(rig->mixer, 0), tl = amx_mixer_slot_time(rig->mixer, 1);
    amx_skeleton_instance *inst = rig->instance;
    for (uint32_t b = 0; b < s->bone_count; b++) {
        const char *bone = amx_skeleton_bone_name(s->skel, b);
        amx_value rest;
        amx_track_eval(amx_skeleton_default_track(s->skel, b, AMX_TRANSFORM_ROTQUAT), 0.0f, NULL, &rest);
        const amx_track *lt = bone_track(layer, bone);
        amx_quat qa = rotation_at(bone_track(base, bone), ta, rest.as.q);
        amx_quat qr = rotation_at(lt, amx_animation_begin(layer), rest.as.q), ql = rotation_at(lt, tl, rest.as.q);
        double a[4] = {(double)qa.x, (double)qa.y, (double)qa.z, (double)qa.w};
        double r[4] = {-(double)qr.x, -(double)qr.y, -(double)qr.z, (double)qr.w}; /* conj(q_ref) */
        double l[4] = {(double)ql.x, (double)ql.y, (double)ql.z, (double)ql.w};
        double delta[4], expected[4];
        quat_mul_d(r, l, delta);
        quat_mul_d(a, delta, expected);
        amx_quat want = {(float)expected[0], (float)expected[1], (float)expected[2], (float)expected[3]};
        amx_quat got = amx_transform_rot_quat(amx_skeleton_instance_bone(inst, b));
        p->max_layer_error = fmax(p->max_layer_error, demo_rotation_difference_degrees(got, want));
    }
    p->layer_full++;
}
