/* The three blends of the demo: set-up, sampling, checks. */
#include "demo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const cli_color anim_colors[3] = {{31, 119, 180}, {240, 120, 20}, {40, 150, 60}};
static const cli_color undriven = {150, 150, 150};

double demo_length(const demo_scene *scene, uint32_t anim)
{
    const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(scene->asset), anim);
    double length = (double)amx_animation_end(a) - (double)amx_animation_begin(a);
    return length > 1e-6 ? length : 1.0;
}

static const char *anim_name(const demo_scene *scene, uint32_t anim)
{
    return amx_animation_name(amx_animation_set_animation(amx_asset_animation_set(scene->asset), anim));
}

/* ---- what each panel shows ---- */

static double transition_duration(const demo_scene *s)
{
    double d = fmax(demo_length(s, s->a), demo_length(s, s->b));
    return d < 0.25 ? 0.25 : d > 2.0 ? 2.0 : d;
}

static void describe_temporal(const demo_scene *s, demo_panel *p)
{
    double start = demo_length(s, s->a), dur = transition_duration(s);
    p->t1 = start + dur + demo_length(s, s->b);
    p->band_t0 = start;
    p->band_t1 = start + dur;
    snprintf(p->title, sizeof p->title, "temporal blend: %s \xe2\x86\x92 %s", anim_name(s, s->a), anim_name(s, s->b));
    snprintf(p->subtitle, sizeof p->subtitle,
             "amx_playlist_transition at %.3g s over %.3g s: %s fades out while %s fades in; both slots share a "
             "sync group, so the steps stay in phase",
             start, dur, anim_name(s, s->a), anim_name(s, s->b));
}

static void describe_layer(const demo_scene *s, demo_panel *p)
{
    double la = demo_length(s, s->a), lb = demo_length(s, s->b), cycle = 0.25 * la + 0.75 * lb;
    p->t1 = 2.0 * cycle;
    snprintf(p->title, sizeof p->title, "layer blend: %s 25%% + %s 75%% (phase-synchronised)", anim_name(s, s->a),
             anim_name(s, s->b));
    snprintf(p->subtitle, sizeof p->subtitle,
             "one play-list sync group: both play at one phase over a cycle of 0.25 \xc3\x97 %.3g s + 0.75 \xc3\x97 "
             "%.3g s = %.3g s (dashed: the shared phase)",
             la, lb, cycle);
}

static void describe_per_bone(const demo_scene *s, demo_panel *p, bool embedded)
{
    const char *upper = amx_skeleton_bone_name(s->skel, s->upper_bone);
    p->t1 = fmax(2.0 * demo_length(s, s->b), demo_length(s, s->c));
    if (embedded)
        snprintf(p->title, sizeof p->title, "per-bone blend: upper body shoots, lower body runs");
    else
        snprintf(p->title, sizeof p->title, "per-bone blend: upper body plays %s, lower body plays %s",
                 anim_name(s, s->c), anim_name(s, s->b));
    snprintf(p->subtitle, sizeof p->subtitle,
             "a skeleton weight template (the subtree of %s at 1, the rest at 0) on %s's slot, inverted on %s's",
             upper, anim_name(s, s->c), anim_name(s, s->b));
}

static void describe_ik(demo_scene *s, demo_panel *p)
{
    p->t1 = 2.0 * demo_length(s, s->a);
    s->step.fade_end = 0.4 * p->t1;
    snprintf(p->labels[1], sizeof p->labels[1], "IK weight");
    if (!s->step.found) {
        snprintf(p->title, sizeof p->title, "IK: no foot bone found (%s alone)", anim_name(s, s->a));
        snprintf(p->subtitle, sizeof p->subtitle, "no bone named like \"foot\" or \"ankle\" with two ancestors");
        return;
    }
    const char *foot = amx_skeleton_bone_name(s->skel, s->step.foot);
    snprintf(p->title, sizeof p->title, "IK: %s on a step while %s plays", foot, anim_name(s, s->a));
    snprintf(p->subtitle, sizeof p->subtitle,
             "amx_ik_two_bone_run after the mix puts %s's joint on the step (the cross); its weight fades in "
             "from 0 to 1 over %.3g s through a play-list fade (amx_ik_playlist_weight)",
             foot, s->step.fade_end);
}

static void describe_additive(demo_scene *s, demo_panel *p)
{
    const char *layer = anim_name(s, s->layer);
    p->t1 = fmax(2.0 * demo_length(s, s->a), demo_length(s, s->layer));
    p->layer_fade_end = 0.4 * p->t1;
    snprintf(p->labels[1], sizeof p->labels[1], "%s (additive)", layer);
    snprintf(p->title, sizeof p->title, "additive layer: %s on top of %s", layer, anim_name(s, s->a));
    snprintf(p->subtitle, sizeof p->subtitle,
             "amx_additive_animation makes %s a difference from its first frame; an additive slot adds it to %s, "
             "its weight fading in from 0 to 1 over %.3g s",
             layer, anim_name(s, s->a), p->layer_fade_end);
}

static void describe_panel(demo_scene *s, demo_panel *p, demo_kind kind, bool embedded)
{
    p->kind = kind;
    p->t0 = 0.0;
    p->anims[0] = kind == DEMO_PER_BONE ? s->b : s->a;
    p->anims[1] = kind == DEMO_PER_BONE ? s->c : s->b;
    for (int i = 0; i < DEMO_ANIMS; i++) {
        p->colors[i] = anim_colors[kind == DEMO_PER_BONE ? i + 1 : i];
        snprintf(p->labels[i], sizeof p->labels[i], "%s", anim_name(s, p->anims[i]));
    }
    if (kind == DEMO_IK) {
        p->anims[0] = p->anims[1] = s->a;
        p->colors[1] = (cli_color){230, 140, 0};
    }
    if (kind == DEMO_ADDITIVE) {
        p->anims[0] = 0; /* in scene->layer_set */
        p->anims[1] = 1;
        p->colors[1] = (cli_color){150, 60, 170};
    }
    if (kind == DEMO_TEMPORAL)
        describe_temporal(s, p);
    else if (kind == DEMO_LAYER)
        describe_layer(s, p);
    else if (kind == DEMO_PER_BONE)
        describe_per_bone(s, p, embedded);
    else if (kind == DEMO_IK)
        describe_ik(s, p);
    else
        describe_additive(s, p);
    if (kind == DEMO_PER_BONE) {
        snprintf(p->labels[0], sizeof p->labels[0], "%s (lower body)", anim_name(s, p->anims[0]));
        snprintf(p->labels[1], sizeof p->labels[1], "%s (upper body)", anim_name(s, p->anims[1]));
    }
}

/* ---- the mixes ---- */

static cli_slot slot_of(uint32_t anim, float weight) { return cli_slot_of(anim, weight, 0.0); }

static amx_result setup_panel(const demo_scene *s, const demo_panel *p, cli_rig *rig)
{
    cli_mix mix;
    memset(&mix, 0, sizeof mix);
    mix.wrap = AMX_WRAP_MODE_REPEAT;
    if (p->kind == DEMO_TEMPORAL) {
        mix.slot_count = 1;
        mix.slots[0] = slot_of(s->a, 1.0f);
        mix.sync = true;
    } else if (p->kind == DEMO_IK) {
        mix.slot_count = 1;
        mix.slots[0] = slot_of(s->a, 1.0f);
        if (s->step.found) {
            mix.ik_count = 1;
            demo_ik_spec(s, p->t0, &mix.ik[0]);
        }
    } else if (p->kind == DEMO_ADDITIVE) {
        mix.slot_count = 2;
        mix.slots[0] = slot_of(0, 1.0f);
        mix.slots[1] = slot_of(1, 1.0f);
        mix.slots[1].additive = true;
        mix.slots[1].fade_from = p->t0;
        mix.slots[1].fade_to = p->layer_fade_end;
    } else if (p->kind == DEMO_LAYER) {
        mix.slot_count = 2;
        mix.slots[0] = slot_of(s->a, 0.25f);
        mix.slots[1] = slot_of(s->b, 0.75f);
        mix.sync = true;
    } else {
        mix.slot_count = 2;
        mix.slots[0] = slot_of(s->b, 1.0f);
        mix.slots[1] = slot_of(s->c, 1.0f);
        mix.slots[0].template_index = mix.slots[1].template_index = s->upper_template;
        mix.slots[0].template_invert = true;
        mix.slots[0].mask = s->lower_mask;
        mix.slots[1].mask = s->upper_mask;
    }
    return cli_rig_set_mix(rig, &mix);
}

/* Starts the temporal panel's transition once its time has come. */
static amx_result maybe_transition(const demo_scene *s, const demo_panel *p, cli_rig *rig, double t, bool *started)
{
    if (p->kind != DEMO_TEMPORAL || *started || t < p->band_t0)
        return AMX_OK;
    *started = true;
    uint32_t slot = 0;
    amx_result r = amx_playlist_transition(rig->playlist, s->b, p->band_t0, (float)(p->band_t1 - p->band_t0),
                                           AMX_WRAP_MODE_REPEAT, &slot);
    return r == AMX_OK ? amx_playlist_set_sync_group(rig->playlist, slot, 0) : r;
}

/* ---- recording ---- */

static void record_weights(const demo_scene *s, demo_panel *p, const cli_rig *rig, int k)
{
    for (int i = 0; i < DEMO_ANIMS; i++)
        p->weights[i][k] = p->phases[i][k] = 0.0;
    if (p->kind == DEMO_IK) {
        p->weights[0][k] = 1.0;
        p->weights[1][k] = rig->ik_count ? (double)rig->ik[0]->weight : 0.0;
        return;
    }
    for (uint32_t slot = 0; slot < AMX_MIXER_SLOT_COUNT; slot++) {
        int32_t anim = amx_mixer_slot_animation(rig->mixer, slot);
        float w = amx_mixer_slot_weight(rig->mixer, slot);
        for (int i = 0; anim >= 0 && i < DEMO_ANIMS; i++) {
            if ((uint32_t)anim != p->anims[i])
                continue;
            const amx_animation *a = amx_animation_set_animation(rig->set, (uint32_t)anim);
            p->weights[i][k] += w > 0.0f ? (double)w : 0.0;
            p->phases[i][k] =
                ((double)amx_mixer_slot_time(rig->mixer, slot) - (double)amx_animation_begin(a)) / demo_length(s, (uint32_t)anim);
        }
    }
}

/* The mixer channel that best tells who drives a bone (rotation, else position), or -1. */
static int32_t bone_channel(const cli_rig *rig, uint32_t bone)
{
    int32_t ch = amx_skeleton_instance_channel(rig->instance, bone, AMX_TRANSFORM_ROTQUAT);
    return ch >= 0 ? ch : amx_skeleton_instance_channel(rig->instance, bone, AMX_TRANSFORM_POS);
}

/* Each bone's colour: the colours of the animations with a track for it, mixed by their contributions. */
static void record_colors(const demo_scene *s, const demo_panel *p, const cli_rig *rig, cli_color *out)
{
    for (uint32_t b = 0; b < s->bone_count; b++) {
        int32_t parent = amx_skeleton_bone_parent(s->skel, b), ch = bone_channel(rig, b);
        double sum = 0.0, rgb[3] = {0.0, 0.0, 0.0};
        for (uint32_t slot = 0; ch >= 0 && slot < AMX_MIXER_SLOT_COUNT; slot++) {
            int32_t anim = amx_mixer_slot_animation(rig->mixer, slot);
            if (anim < 0 || !amx_animation_set_track(rig->set, (uint32_t)anim, (uint32_t)ch))
                continue; /* no track: the slot does not drive the bone */
            double c = (double)cli_rig_contribution(rig, slot, (uint32_t)ch);
            int anims = p->kind == DEMO_IK ? 1 : DEMO_ANIMS; /* the IK panel's second curve is no slot */
            for (int i = 0; anim >= 0 && c > 0.0 && i < anims; i++)
                if ((uint32_t)anim == p->anims[i]) {
                    rgb[0] += c * p->colors[i].r;
                    rgb[1] += c * p->colors[i].g;
                    rgb[2] += c * p->colors[i].b;
                    sum += c;
                }
        }
        if (sum > 0.0)
            out[b] = cli_rgb((uint8_t)(rgb[0] / sum + 0.5), (uint8_t)(rgb[1] / sum + 0.5), (uint8_t)(rgb[2] / sum + 0.5));
        else /* a bone no animation drives (at rest) takes its parent's colour */
            out[b] = parent >= 0 ? out[parent] : undriven;
    }
}

/* ---- the per-bone check: the mix equals each animation alone on its part ---- */

typedef struct solo_rigs {
    cli_rig *lower, *upper, *first; /* B alone, C alone, A alone */
} solo_rigs;

static amx_result create_solo(const demo_scene *s, uint32_t anim, cli_rig **out)
{
    amx_result r = cli_rig_create(s->asset, s->skel, out);
    cli_mix mix;
    memset(&mix, 0, sizeof mix);
    mix.wrap = AMX_WRAP_MODE_REPEAT;
    mix.slot_count = 1;
    mix.slots[0] = slot_of(anim, 1.0f);
    return r == AMX_OK ? cli_rig_set_mix(*out, &mix) : r;
}

/* The angle of the rotation between two unit quaternions, in degrees:
 * 4 atan2(|a - b|, |a + b|) with b in a's hemisphere (exact for a == b). */
double demo_rotation_difference_degrees(amx_quat qa, amx_quat qb)
{
    double a[4] = {(double)qa.x, (double)qa.y, (double)qa.z, (double)qa.w};
    double b[4] = {(double)qb.x, (double)qb.y, (double)qb.z, (double)qb.w};
    double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], sign = dot < 0.0 ? -1.0 : 1.0;
    double minus = 0.0, plus = 0.0;
    for (int i = 0; i < 4; i++) {
        minus += (a[i] - sign * b[i]) * (a[i] - sign * b[i]);
        plus += (a[i] + sign * b[i]) * (a[i] + sign * b[i]);
    }
    return 4.0 * atan2(sqrt(minus), sqrt(plus)) * 180.0 / 3.14159265358979323846;
}

static void compare_with_solos(const demo_scene *s, demo_panel *p, cli_rig *mix, solo_rigs *solo, double t)
{
    if (cli_rig_eval(solo->lower, t) != AMX_OK || cli_rig_eval(solo->upper, t) != AMX_OK)
        return;
    for (uint32_t b = 0; b < s->bone_count; b++) {
        bool upper = amx_skeleton_is_descendant(s->skel, b, s->upper_bone);
        cli_rig *ref = upper ? solo->upper : solo->lower;
        amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(mix->instance, b));
        amx_quat r = amx_transform_rot_quat(amx_skeleton_instance_bone(ref->instance, b));
        double diff = demo_rotation_difference_degrees(q, r);
        double *worst = upper ? &p->max_upper_error : &p->max_lower_error;
        if (diff > *worst)
            *worst = diff;
    }
}

/* While the IK weight (or the additive slot's weight) is 0 the pose is A's alone, bit for bit. */
static void compare_with_first(const demo_scene *s, demo_panel *p, cli_rig *mix, solo_rigs *solo, double t)
{
    if (p->kind == DEMO_IK ? mix->ik_count > 0 && mix->ik[0]->weight > 0.0f : amx_mixer_slot_weight(mix->mixer, 1) > 0.0f)
        return;
    if (cli_rig_eval(solo->first, t) != AMX_OK)
        return;
    for (uint32_t b = 0; b < s->bone_count; b++) {
        amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(mix->instance, b));
        amx_quat r = amx_transform_rot_quat(amx_skeleton_instance_bone(solo->first->instance, b));
        p->max_rest_error = fmax(p->max_rest_error, demo_rotation_difference_degrees(q, r));
    }
}

/* ---- sampling a panel ---- */

static amx_result sample_panel(demo_scene *s, demo_panel *p, cli_rig *rig, solo_rigs *solo)
{
    amx_result r = setup_panel(s, p, rig);
    bool started = false;
    for (int k = 0; k < DEMO_SAMPLES && r == AMX_OK; k++) {
        double t = p->t0 + (p->t1 - p->t0) * k / (DEMO_SAMPLES - 1);
        p->times[k] = t;
        r = maybe_transition(s, p, rig, t, &started);
        if (r == AMX_OK)
            r = cli_rig_eval(rig, t);
        if (r != AMX_OK)
            break;
        record_weights(s, p, rig, k);
        if (p->kind == DEMO_PER_BONE)
            compare_with_solos(s, p, rig, solo, t);
        if (p->kind == DEMO_IK || p->kind == DEMO_ADDITIVE)
            compare_with_first(s, p, rig, solo, t);
        if (p->kind == DEMO_IK)
            demo_check_ik(s, p, rig);
        if (p->kind == DEMO_ADDITIVE)
            demo_check_layer(s, p, rig);
        if (k % DEMO_POSE_EVERY)
            continue;
        size_t pose = (size_t)(k / DEMO_POSE_EVERY) * s->bone_count;
        cli_pose_joints(rig, s->up, p->joints + pose);
        record_colors(s, p, rig, p->bone_colors + pose);
        if (p->kind == DEMO_IK && rig->ik_count > 0) {
            demo_color_ik_leg(s, rig, p->weights[1][k], p->bone_colors + pose);
            p->ik_targets[k / DEMO_POSE_EVERY] = cli_up_point(rig->ik[0]->target, s->up);
        }
    }
    return r;
}

static int allocate_panels(demo_scene *s)
{
    for (int i = 0; i < DEMO_PANELS; i++) {
        demo_panel *p = &s->panels[i];
        p->joints = malloc((size_t)DEMO_POSES * s->bone_count * sizeof *p->joints);
        p->bone_colors = malloc((size_t)DEMO_POSES * s->bone_count * sizeof *p->bone_colors);
        if (!p->joints || !p->bone_colors)
            return CLI_EXIT_DATA;
    }
    s->drawn = malloc(s->bone_count * sizeof *s->drawn);
    if (!s->drawn)
        return CLI_EXIT_DATA;
    cli_pose_drawn_bones(s->skel, s->drawn);
    return CLI_EXIT_OK;
}

int demo_compute(demo_scene *s)
{
    s->bone_count = amx_skeleton_bone_count(s->skel);
    if (allocate_panels(s) != CLI_EXIT_OK)
        return cli_data_error(s->source, "out of memory");
    int status = demo_prepare_step(s);
    if (status != CLI_EXIT_OK)
        return status;
    bool embedded = strcmp(s->source, "embedded character") == 0;
    cli_rig *rig = NULL;
    solo_rigs solo = {NULL, NULL, NULL};
    amx_result r = cli_rig_create(s->asset, s->skel, &rig);
    if (r == AMX_OK)
        r = create_solo(s, s->b, &solo.lower);
    if (r == AMX_OK)
        r = create_solo(s, s->c, &solo.upper);
    if (r == AMX_OK)
        r = create_solo(s, s->a, &solo.first);
    cli_rig *layer_rig = NULL; /* the additive panel plays scene->layer_set */
    int layer_status = r == AMX_OK ? demo_prepare_layer(s) : CLI_EXIT_OK;
    if (layer_status != CLI_EXIT_OK)
        r = AMX_ERR_INVALID_DATA; /* already reported */
    if (r == AMX_OK)
        r = cli_rig_create_with_set(s->layer_set, s->skel, &layer_rig);
    for (int i = 0; i < DEMO_PANELS && r == AMX_OK; i++) {
        cli_rig *panel_rig = i == DEMO_ADDITIVE ? layer_rig : rig;
        describe_panel(s, &s->panels[i], (demo_kind)i, embedded);
        amx_playlist_clear(panel_rig->playlist);
        amx_skeleton_instance_reset_pose(panel_rig->instance);
        r = sample_panel(s, &s->panels[i], panel_rig, &solo);
    }
    cli_rig_free(rig);
    cli_rig_free(layer_rig);
    cli_rig_free(solo.lower);
    cli_rig_free(solo.upper);
    cli_rig_free(solo.first);
    if (layer_status != CLI_EXIT_OK)
        return layer_status;
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(s->source, "demo", r, NULL);
}

void demo_scene_free(demo_scene *scene)
{
    for (int i = 0; i < DEMO_PANELS; i++) {
        free(scene->panels[i].joints);
        free(scene->panels[i].bone_colors);
    }
    free(scene->drawn);
    amx_animation_set_free(scene->layer_set);
    amx_weight_template_free(scene->upper_mask);
    amx_weight_template_free(scene->lower_mask);
    memset(scene, 0, sizeof *scene);
}
