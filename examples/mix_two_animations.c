/* Mix two animations on transforms with a skeleton weight template.
 *
 * A tiny two-bone "character" (Leg and Arm transforms) has two animations:
 * "run" swings both the leg and the arm, "shoot" raises the arm and keeps the
 * leg still. The seed's per-bone blend "upper body shoots, lower body runs" is
 * slot 0 = run with the inverted "upper_body" template, slot 1 = shoot with
 * the template itself. The program prints the leg and arm angles of run alone,
 * shoot alone and the mix. */
#include <stdio.h>
#include <string.h>

#include "animix/animix.h"

/* A linear rotation track about X through the given angles (degrees). */
static amx_track *swing_track(const float *times, const float *degrees, uint32_t count)
{
    amx_quat keys[8];
    for (uint32_t k = 0; k < count; k++)
        keys[k] = amx_quat_from_angle_axis(amx_vec3_make(1, 0, 0), degrees[k] * AMX_PI / 180.0f);
    amx_track_desc desc = {0};
    desc.kind = AMX_TRACK_KIND_LINEAR;
    desc.type = AMX_TYPE_QUAT;
    desc.key_count = count;
    desc.times = times;
    desc.values.q = keys;
    desc.loop = true;
    amx_track *track = NULL;
    return amx_track_create(&desc, NULL, &track, NULL) == AMX_OK ? track : NULL;
}

static amx_animation *make_animation(const char *name, const float *leg, const float *arm)
{
    static const float times[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    const char *names[] = {"Arm.rotquat", "Leg.rotquat"};
    amx_track *tracks[] = {swing_track(times, arm, 5), swing_track(times, leg, 5)};
    amx_animation_desc desc = {0};
    desc.name = name;
    desc.track_names = names;
    desc.tracks = tracks;
    desc.track_count = 2;
    amx_animation *anim = NULL;
    amx_error err;
    if (!tracks[0] || !tracks[1] || amx_animation_create(&desc, NULL, &anim, &err) != AMX_OK) {
        amx_track_free(tracks[0]);
        amx_track_free(tracks[1]);
        return NULL;
    }
    return anim;
}

static amx_weight_template *make_upper_body(void)
{
    /* Arm belongs to the upper body (1), Leg does not (0). */
    const char *channels[] = {"Arm.rotquat", "Leg.rotquat"};
    const float weights[] = {1.0f, 0.0f};
    amx_weight_template_desc desc = {"upper_body", channels, weights, 2};
    amx_weight_template *tpl = NULL;
    return amx_weight_template_create(&desc, NULL, &tpl, NULL) == AMX_OK ? tpl : NULL;
}

/* Signed rotation angle about X in degrees. */
static float x_angle_degrees(const amx_transform *t)
{
    amx_quat q = amx_transform_rot_quat(t);
    amx_vec3 axis;
    float angle;
    amx_quat_to_angle_axis(q, &axis, &angle);
    return (axis.x < 0 ? -angle : angle) * 180.0f / AMX_PI;
}

int main(void)
{
    static const float run_leg[] = {-40, 0, 40, 0, -40}, run_arm[] = {20, 0, -20, 0, 20};
    static const float still_leg[] = {0, 0, 0, 0, 0}, shoot_arm[] = {-90, -85, -90, -95, -90};
    amx_animation *anims[2] = {make_animation("run", run_leg, run_arm),
                               make_animation("shoot", still_leg, shoot_arm)};
    amx_weight_template *templates[1] = {make_upper_body()};
    amx_animation_set_desc set_desc = {anims, 2, templates, 1};
    amx_animation_set *set = NULL;
    amx_error err;
    if (!anims[0] || !anims[1] || !templates[0] ||
        amx_animation_set_create(&set_desc, NULL, &set, &err) != AMX_OK) {
        fprintf(stderr, "could not build the animation set\n");
        return 1;
    }

    amx_mixer_desc mixer_desc = {0};
    mixer_desc.set = set;
    amx_mixer *mixer = NULL;
    if (amx_mixer_create(&mixer_desc, NULL, &mixer) != AMX_OK)
        return 1;

    /* Two transforms register their values as "Leg.*" and "Arm.*". */
    amx_transform leg, arm;
    if (amx_transform_init(&leg, NULL, NULL) != AMX_OK || amx_transform_init(&arm, NULL, NULL) != AMX_OK ||
        amx_transform_register(&leg, mixer, "Leg.", false, NULL) != AMX_OK ||
        amx_transform_register(&arm, mixer, "Arm.", false, NULL) != AMX_OK)
        return 1;

    uint32_t run = 0, shoot = 0, upper = 0;
    amx_animation_set_find_animation(set, "run", &run);
    amx_animation_set_find_animation(set, "shoot", &shoot);
    amx_animation_set_find_template(set, "upper_body", &upper);

    printf("upper body shoots, lower body runs (angles in degrees about X)\n");
    printf("%5s | %8s %8s | %8s %8s | %8s %8s\n", "time", "run leg", "run arm", "sht leg", "sht arm",
           "mix leg", "mix arm");
    for (int frame = 0; frame <= 8; frame++) {
        float t = (float)frame * 0.125f;
        float row[6];
        /* run alone */
        amx_mixer_reset_slots(mixer);
        amx_mixer_set_slot_animation(mixer, 0, run);
        amx_mixer_set_slot_time(mixer, 0, t);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        row[0] = x_angle_degrees(&leg);
        row[1] = x_angle_degrees(&arm);
        /* shoot alone */
        amx_mixer_reset_slots(mixer);
        amx_mixer_set_slot_animation(mixer, 1, shoot);
        amx_mixer_set_slot_time(mixer, 1, t);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        row[2] = x_angle_degrees(&leg);
        row[3] = x_angle_degrees(&arm);
        /* the per-bone mix: run with the inverted template, shoot with the template */
        amx_mixer_set_slot_animation(mixer, 0, run);
        amx_mixer_set_slot_time(mixer, 0, t);
        amx_mixer_apply_template(mixer, 0, upper, true);
        amx_mixer_apply_template(mixer, 1, upper, false);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        row[4] = x_angle_degrees(&leg);
        row[5] = x_angle_degrees(&arm);
        amx_mixer_reset_template(mixer, 0);
        amx_mixer_reset_template(mixer, 1);
        printf("%5.3f | %8.2f %8.2f | %8.2f %8.2f | %8.2f %8.2f\n", (double)t, (double)row[0],
               (double)row[1], (double)row[2], (double)row[3], (double)row[4], (double)row[5]);
        /* The mix keeps the run's leg and the shoot's arm exactly. */
        if (row[4] - row[0] > 1e-3f || row[0] - row[4] > 1e-3f || row[5] - row[3] > 1e-3f ||
            row[3] - row[5] > 1e-3f) {
            fprintf(stderr, "mix differs from its sources at t=%g\n", (double)t);
            return 1;
        }
    }

    /* The world matrix of the arm follows the mixed rotation. */
    const amx_mat34 *w = amx_transform_world_matrix(&arm);
    printf("arm world matrix Y axis: (%.3f %.3f %.3f)\n", (double)w->m[3], (double)w->m[4], (double)w->m[5]);

    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    return 0;
}
