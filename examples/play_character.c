/* play_character.c - one character (character.h): a skeleton, two animations,
 * a cross-fade through the character's play list, two-bone IK that puts the
 * foot on a step, and the skin matrices a renderer would upload.
 *
 * Built and run by the tests; prints the foot's height and the IK's reach. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <animix/animix.h>

enum { HIPS, THIGH, SHIN, FOOT, BONES };

/* A rotation about x by `deg` degrees. */
static amx_quat about_x(float deg)
{
    float h = deg * 3.14159265f / 360.0f;
    return amx_quat_make(sinf(h), 0.0f, 0.0f, cosf(h));
}

/* The thigh swinging +-swing degrees over `length` seconds (3 linear keys). */
static amx_result make_swing(const char *name, float swing, float length, amx_animation **out)
{
    float times[3] = {0.0f, length * 0.5f, length};
    amx_quat keys[3] = {about_x(swing), about_x(-swing), about_x(swing)};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_QUAT;
    d.key_count = 3;
    d.times = times;
    d.values.q = keys;
    amx_track *track = NULL;
    amx_result r = amx_track_create(&d, NULL, &track, NULL);
    if (r != AMX_OK)
        return r;
    const char *track_name = "Thigh.rotquat";
    amx_animation_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.name = name;
    ad.track_names = &track_name;
    ad.tracks = &track;
    ad.track_count = 1;
    r = amx_animation_create(&ad, NULL, out, NULL);
    if (r != AMX_OK)
        amx_track_free(track); /* on failure the caller keeps what it passed */
    return r;
}

int main(void)
{
    /* The skeleton: Hips (1 m up) -> Thigh (the hip joint 0.1 m lower) -> Shin ->
     * Foot, a 0.45 m thigh and shin. */
    static const char *const names[BONES] = {"Hips", "Thigh", "Shin", "Foot"};
    amx_bone_desc bones[BONES];
    memset(bones, 0, sizeof bones);
    for (int i = 0; i < BONES; i++) {
        bones[i].name = names[i];
        bones[i].parent = i - 1;
        bones[i].pos = amx_vec3_make(0.0f, i == HIPS ? 1.0f : i == THIGH ? -0.1f : -0.45f, 0.0f);
    }
    amx_skeleton *skeleton = NULL;
    amx_animation *anims[2] = {NULL, NULL};
    amx_animation_set *set = NULL;
    amx_character *hero = NULL;
    amx_error err;
    amx_result r = amx_skeleton_create(bones, BONES, NULL, &skeleton, &err);
    if (r == AMX_OK)
        r = make_swing("walk", 20.0f, 1.0f, &anims[0]);
    if (r == AMX_OK)
        r = make_swing("run", 40.0f, 0.7f, &anims[1]);
    amx_animation_set_desc sd = {anims, 2, NULL, 0};
    if (r == AMX_OK)
        r = amx_animation_set_create(&sd, NULL, &set, &err); /* owns the animations from here */

    /* The character: mixer, play list, skeleton instance (bones on the pose path). */
    amx_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.set = set;
    cd.skeleton = skeleton;
    if (r == AMX_OK)
        r = amx_character_create(&cd, NULL, &hero, &err);
    if (r != AMX_OK) {
        fprintf(stderr, "play_character: %s\n", amx_result_str(r));
        return 1;
    }

    /* Walk from 0 s, then run fades in over 0.5 s from 1 s, in step (one sync group). */
    amx_playlist *pl = amx_character_playlist(hero);
    uint32_t slot = 0;
    amx_playlist_transition(pl, 0, 0.0, 0.0f, AMX_WRAP_MODE_REPEAT, &slot);
    amx_playlist_set_sync_group(pl, slot, 0);
    amx_playlist_transition(pl, 1, 1.0, 0.5f, AMX_WRAP_MODE_REPEAT, &slot);
    amx_playlist_set_sync_group(pl, slot, 0);

    /* Two-bone IK puts the foot on a 0.2 m step in front of the hips from 1.5 s on. */
    amx_ik_two_bone_job leg;
    memset(&leg, 0, sizeof leg);
    leg.start_bone = THIGH, leg.mid_bone = SHIN, leg.end_bone = FOOT;
    leg.target = amx_vec3_make(0.0f, 0.3f, 0.25f);
    leg.pole = amx_vec3_make(0.0f, 0.0f, 1.0f); /* the knee points forward */
    uint32_t ik = 0;
    amx_character_add_two_bone_ik(hero, &leg, &ik);

    int failures = 0;
    for (int frame = 0; frame <= 120; frame++) {
        double t = frame / 60.0;
        amx_character_two_bone_ik(hero, ik)->weight = t >= 1.5 ? 1.0f : 0.0f;
        r = amx_character_advance(hero, t, NULL);
        const amx_mat34 *model = amx_character_model_matrices(hero);
        const amx_mat34 *skin = amx_character_skin_matrices(hero); /* what a renderer uploads */
        (void)skin;
        float foot_y = model[FOOT].m[10], foot_z = model[FOOT].m[11];
        if (frame % 30 == 0)
            printf("t = %.2f s: foot at height %.3f m, %.3f m forward%s\n", t, (double)foot_y, (double)foot_z,
                   t >= 1.5 ? " (IK)" : "");
        if (r != AMX_OK)
            failures++;
        if (t >= 1.5) { /* on the step: the joint's distance to the target */
            float dy = foot_y - leg.target.y, dz = foot_z - leg.target.z, dx = model[FOOT].m[9] - leg.target.x;
            failures += sqrtf(dx * dx + dy * dy + dz * dz) > 1e-4f;
        }
    }
    printf("IK reached the step: %s\n", amx_character_two_bone_ik(hero, ik)->reached ? "yes" : "no");
    amx_character_free(hero);
    amx_animation_set_free(set);
    amx_skeleton_free(skeleton);
    return failures == 0 ? 0 : 1;
}
