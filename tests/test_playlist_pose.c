/* Play lists without a mixer: slot states (amx_playlist_evaluate) against
 * hand-computed fades, wraps, transitions and sync-group phases; states
 * applied to a mixer (amx_playlist_apply_to_mixer) and to a pose character
 * driven by a play list (amx_pose_character_apply_states), which must give
 * the pose of a mixer + skeleton instance driven by the same play list within
 * the bounds of pose.h; templates resolved to per-bone weights
 * (amx_weight_template_bone_weights); bad inputs. Expected numbers are worked
 * out by hand in the comments, never copied from the library's output. No
 * animix_io call, so it runs in AMX_CORE_ONLY builds (the NEON CI) too; the
 * real file is in test_playlist_pose_data.c. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "anim_fixtures.h"
#include "animix/animix.h"
#include "harness.h"
#include "test_playlist_pose_common.h"

/* ---- fixture: a 4-bone skeleton and five animations ---- */

enum { BONE_HIPS, BONE_SPINE, BONE_HEAD, BONE_LEG, BONES };
enum {
    ANIM_WALK,  /* [0, 1]: hips.pos, spine.rotquat, leg.rotquat */
    ANIM_RUN,   /* [0.5, 1.2] (cycle 0.7 s): hips.pos, spine.rotquat, head.rotquat, leg.rotquat */
    ANIM_SHOOT, /* [0, 2]: spine.rotquat, head.rotquat, head.scale */
    ANIM_BOW,   /* [0, 1], deltas: spine.rotquat, hips.pos, leg.scale */
    ANIM_FACE,  /* [0, 1]: a float "blink", no bone: no clip in the character's table */
    ANIM_COUNT
};
#define TPL_UPPER 0 /* the spine subtree (spine, head) at 1, hips and leg at 0 */
#define TPL_SPINE_ROT 1 /* spine.rotquat at 0.5 only: not one weight per bone */

typedef struct fixture {
    amx_skeleton *skeleton;
    amx_animation_set *set;
    amx_pose_clip *clips[ANIM_COUNT]; /* face: NULL */
} fixture;

static amx_quat quat_axis(float x, float y, float z, float angle)
{
    float s = sinf(0.5f * angle);
    return amx_quat_make(x * s, y * s, z * s, cosf(0.5f * angle));
}

/* LINEAR track of n keys: values are amx_vec3 (type VEC3) or amx_quat (QUAT). */
static amx_track *linear_track(amx_type type, uint32_t n, const float *times, const void *values)
{
    amx_track_desc d = {0};
    amx_track *t = NULL;
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = type;
    d.key_count = n;
    d.times = times;
    if (type == AMX_TYPE_VEC3)
        d.values.v3 = (const amx_vec3 *)values;
    else
        d.values.q = (const amx_quat *)values;
    fixture_must(amx_track_create(&d, NULL, &t, NULL), "linear track");
    return t;
}

static amx_track *vec3_track(uint32_t n, const float *times, const amx_vec3 *values)
{
    return linear_track(AMX_TYPE_VEC3, n, times, values);
}

static amx_track *quat_track(uint32_t n, const float *times, const amx_quat *values)
{
    return linear_track(AMX_TYPE_QUAT, n, times, values);
}

static amx_skeleton *make_skeleton(void)
{
    amx_bone_desc b[BONES] = {
        {"hips", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f},
        {"spine", 0, {0, 0.2f, 0}, {0, 0, 0, 0}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f},
        {"head", 1, {0, 0.3f, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f},
        {"leg", 0, {0.1f, -0.1f, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f},
    };
    b[BONE_SPINE].rot = quat_axis(0, 0, 1, 0.1f); /* a rest rotation, so rest contributions show */
    amx_skeleton *s = NULL;
    fixture_must(amx_skeleton_create(b, BONES, NULL, &s, NULL), "skeleton");
    return s;
}

static amx_animation *make_walk(void)
{
    static const float t3[3] = {0.0f, 0.5f, 1.0f};
    const amx_vec3 pos[3] = {{0, 1, 0}, {0.05f, 1.04f, 0.1f}, {0, 1, 0.2f}};
    const amx_quat spine[3] = {quat_axis(0, 0, 1, 0.1f), quat_axis(0, 0, 1, 0.3f), quat_axis(0, 0, 1, 0.1f)};
    const amx_quat leg[3] = {quat_axis(1, 0, 0, -0.5f), quat_axis(1, 0, 0, 0.5f), quat_axis(1, 0, 0, -0.5f)};
    const char *names[3] = {"hips.pos", "spine.rotquat", "leg.rotquat"};
    amx_track *tracks[3] = {vec3_track(3, t3, pos), quat_track(3, t3, spine), quat_track(3, t3, leg)};
    return fx_animation("walk", 3, names, tracks);
}

static amx_animation *make_run(void)
{
    static const float t2[2] = {0.5f, 1.2f};
    const amx_vec3 pos[2] = {{0, 0.95f, 0}, {0, 1.0f, 0.3f}};
    const amx_quat spine[2] = {quat_axis(0, 1, 0, -0.2f), quat_axis(0, 1, 0, 0.4f)};
    const amx_quat head[2] = {quat_axis(1, 0, 0, 0.1f), quat_axis(1, 0, 0, -0.2f)};
    const amx_quat leg[2] = {quat_axis(1, 0, 0, -0.9f), quat_axis(1, 0, 0, 0.9f)}; /* 1.8 rad apart */
    const char *names[4] = {"hips.pos", "spine.rotquat", "head.rotquat", "leg.rotquat"};
    amx_track *tracks[4] = {vec3_track(2, t2, pos), quat_track(2, t2, spine), quat_track(2, t2, head),
                            quat_track(2, t2, leg)};
    return fx_animation("run", 4, names, tracks);
}

static amx_animation *make_shoot(void)
{
    static const float t2[2] = {0.0f, 2.0f};
    const amx_quat spine[2] = {quat_axis(1, 0, 0, 0.0f), quat_axis(1, 0, 0, 0.4f)};
    const amx_quat head[2] = {quat_axis(0, 1, 0, 0.0f), quat_axis(0, 1, 0, -0.3f)};
    const amx_vec3 scale[2] = {{1, 1, 1}, {1.1f, 1.1f, 1.1f}};
    const char *names[3] = {"spine.rotquat", "head.rotquat", "head.scale"};
    amx_track *tracks[3] = {quat_track(2, t2, spine), quat_track(2, t2, head), vec3_track(2, t2, scale)};
    return fx_animation("shoot", 3, names, tracks);
}

static amx_animation *make_bow(void)
{
    static const float t2[2] = {0.0f, 1.0f};
    const amx_quat spine[2] = {quat_axis(1, 0, 0, 0.0f), quat_axis(1, 0, 0, 0.6f)};
    const amx_vec3 pos[2] = {{0, 0, 0}, {0, -0.05f, 0.02f}};
    const amx_vec3 scale[2] = {{1, 1, 1}, {1.2f, 1, 1}};
    const char *names[3] = {"spine.rotquat", "hips.pos", "leg.scale"};
    amx_track *tracks[3] = {quat_track(2, t2, spine), vec3_track(2, t2, pos), vec3_track(2, t2, scale)};
    return fx_animation("bow", 3, names, tracks);
}

static void fixture_init(fixture *f)
{
    memset(f, 0, sizeof *f);
    f->skeleton = make_skeleton();
    amx_animation *anims[ANIM_COUNT] = {make_walk(), make_run(), make_shoot(), make_bow(),
                                        fx_animation1("face", "blink", fx_linear_float(0, 0, 1, 1, false))};
    amx_weight_template *upper = NULL;
    fixture_must(amx_weight_template_from_subtree(f->skeleton, "upper", NULL, "spine", 1.0f, 0.0f, 0, NULL, &upper,
                                                  NULL),
                 "upper template");
    const char *spine_rot[1] = {"spine.rotquat"};
    const float half[1] = {0.5f};
    amx_weight_template *templates[2] = {upper, fx_template("spine_rot", 1, spine_rot, half)};
    f->set = fx_set(ANIM_COUNT, anims, 2, templates);
    for (uint32_t i = 0; i < ANIM_FACE; i++)
        fixture_must(amx_pose_clip_create(f->skeleton, amx_animation_set_animation(f->set, i), NULL, NULL,
                                          &f->clips[i], NULL),
                     "pose clip");
}

static void fixture_free(fixture *f)
{
    for (uint32_t i = 0; i < ANIM_COUNT; i++)
        amx_pose_clip_free(f->clips[i]);
    amx_animation_set_free(f->set);
    amx_skeleton_free(f->skeleton);
}

static amx_pose_character *make_character(const fixture *f, const amx_allocator *allocator)
{
    amx_pose_character_playlist_desc d = {0};
    d.skeleton = f->skeleton;
    d.set = f->set;
    d.clips = (const amx_pose_clip *const *)f->clips;
    d.clip_count = ANIM_COUNT;
    amx_pose_character *c = NULL;
    fixture_must(amx_pose_character_create_for_playlist(&d, allocator, &c), "character");
    return c;
}

/* ---- slot states ---- */

TEST(states_fades_wraps_and_statuses)
{
    fixture f;
    fixture_init(&f);
    amx_playlist pl;
    amx_playlist_init(&pl, f.set);
    /* slot 0: walk [0, 1] REPEAT from global 1 at speed 2, fade 0.2 @ 1 -> 1.0 @ 3, smoothness 0.5 */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&pl, 0, 1.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&pl, 0, 2.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_start_weight(&pl, 0, 0.2f, 1.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&pl, 0, 1.0f, 3.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_smoothness(&pl, 0, 0.5f), AMX_OK);
    /* slot 1: shoot [0, 2] CLAMP from 0, upper template inverted */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 1, ANIM_SHOOT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_template(&pl, 1, TPL_UPPER, true), AMX_OK);
    /* slot 2: shoot DISABLE from global 2: plays [0, 2] during [2, 4] */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 2, ANIM_SHOOT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 2, AMX_WRAP_MODE_DISABLE), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&pl, 2, 2.0), AMX_OK);
    /* slot 4: bow additive at 0.5, REPEAT */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 4, ANIM_BOW), AMX_OK);
    CHECK_RESULT(amx_playlist_set_additive(&pl, 4, true), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pl, 4, 0.5f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 4, AMX_WRAP_MODE_REPEAT), AMX_OK);

    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT + 1];
    st[AMX_PLAYLIST_SLOT_COUNT].animation = 1234; /* beyond the 8: never written */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 2.3, st, AMX_PLAYLIST_SLOT_COUNT + 1), AMX_OK);
    CHECK_EQ_INT(st[AMX_PLAYLIST_SLOT_COUNT].animation, 1234);
    /* slot 0: offset (2.3 - 1) * 2 = 2.6 -> 0.6 in [0, 1); x = 0.65:
     * lin = 0.2 + 0.8 * 0.65 = 0.72, smooth = 0.2 + 0.8 (3 * 0.4225 - 2 * 0.274625) = 0.7746,
     * w = 0.72 + 0.5 (0.7746 - 0.72) = 0.7473 */
    CHECK_EQ_INT(st[0].status, AMX_PLAYLIST_SLOT_STATUS_PLAYING);
    CHECK_EQ_INT(st[0].animation, ANIM_WALK);
    CHECK_NEAR(st[0].time, 0.6, 1e-6);
    CHECK_NEAR(st[0].weight, 0.7473, 1e-6);
    CHECK(!st[0].additive && !st[0].synced && st[0].weight_template == -1);
    /* slot 1: 2.3 clamped to the end 2; weight 1; the template and its flag */
    CHECK_EQ_INT(st[1].animation, ANIM_SHOOT);
    CHECK_NEAR(st[1].time, 2.0, 0);
    CHECK_NEAR(st[1].weight, 1.0, 0);
    CHECK(st[1].weight_template == TPL_UPPER && st[1].invert_template);
    /* slot 2: 0.3 into its range */
    CHECK_EQ_INT(st[2].status, AMX_PLAYLIST_SLOT_STATUS_PLAYING);
    CHECK_NEAR(st[2].time, 0.3, 1e-6);
    /* slot 3: empty */
    CHECK_EQ_INT(st[3].status, AMX_PLAYLIST_SLOT_STATUS_EMPTY);
    CHECK_EQ_INT(st[3].animation, -1);
    /* slot 4: additive, 2.3 mod 1 = 0.3, weight 0.5 */
    CHECK(st[4].additive && st[4].animation == ANIM_BOW);
    CHECK_NEAR(st[4].time, 0.3, 1e-6);
    CHECK_NEAR(st[4].weight, 0.5, 0);

    /* at 4.5 slot 2 is past its range (offset 2.5 > 2): DISABLED, nothing plays;
     * slot 0: offset 7 -> 0 (an exact multiple gives begin), weight 1 after 3 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 4.5, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_EQ_INT(st[2].status, AMX_PLAYLIST_SLOT_STATUS_DISABLED);
    CHECK(st[2].animation == -1 && st[2].time == 0.0f && st[2].weight_template == -1);
    CHECK_EQ_INT(pl.slots[2].animation, ANIM_SHOOT); /* the play list keeps it */
    CHECK_NEAR(st[0].time, 0.0, 1e-6);
    CHECK_NEAR(st[0].weight, 1.0, 0);
    /* before its range too (global 0.5: offset -1.5) */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 0.5, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_EQ_INT(st[2].status, AMX_PLAYLIST_SLOT_STATUS_DISABLED);
    /* slot 0 before its fade: w0 = 0.2; offset (0.5 - 1) * 2 = -1 -> 0 */
    CHECK_NEAR(st[0].weight, 0.2, 1e-7);
    CHECK_NEAR(st[0].time, 0.0, 1e-6);

    /* indices made invalid behind the setters' back: INVALID, the others still written */
    pl.slots[3].animation = ANIM_COUNT;
    pl.slots[5].animation = ANIM_WALK;
    pl.slots[5].weight_template = 2;
    memset(st, 0xab, sizeof st);
    CHECK_RESULT(amx_playlist_evaluate(&pl, 2.3, st, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_INDEX_RANGE);
    CHECK_EQ_INT(st[3].status, AMX_PLAYLIST_SLOT_STATUS_INVALID);
    CHECK_EQ_INT(st[3].animation, -1);
    CHECK_EQ_INT(st[5].status, AMX_PLAYLIST_SLOT_STATUS_INVALID);
    CHECK_EQ_INT(st[5].animation, -1);
    CHECK_EQ_INT(st[0].animation, ANIM_WALK);
    CHECK_NEAR(st[0].time, 0.6, 1e-6);
    CHECK_EQ_INT(st[7].status, AMX_PLAYLIST_SLOT_STATUS_EMPTY);
    fixture_free(&f);
}

TEST(states_through_a_transition)
{
    fixture f;
    fixture_init(&f);
    amx_playlist pl;
    amx_playlist_init(&pl, f.set);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
    CHECK_RESULT(amx_playlist_evaluate(&pl, 0.9, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    /* walk -> run over 0.5 s from global 1: run starts at its begin 0.5 */
    uint32_t slot = 99;
    CHECK_RESULT(amx_playlist_transition(&pl, ANIM_RUN, 1.0, 0.5f, AMX_WRAP_MODE_CLAMP, &slot), AMX_OK);
    CHECK_EQ_INT(slot, 1);
    /* at 1.125: x = 0.25; run weight 0.25, time 0.5 + 0.125; walk 1 -> 0: 0.75, time 0.125 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.125, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_NEAR(st[1].weight, 0.25, 1e-7);
    CHECK_NEAR(st[1].time, 0.625, 1e-6);
    CHECK_NEAR(st[0].weight, 0.75, 1e-7);
    CHECK_NEAR(st[0].time, 0.125, 1e-6);
    CHECK_NEAR(st[0].weight + st[1].weight, 1.0, 1e-7);
    /* at 1.5 the fade is over: walk is released (emptied), run at weight 1, time 1.0 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.5, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_EQ_INT(st[0].status, AMX_PLAYLIST_SLOT_STATUS_EMPTY);
    CHECK_EQ_INT(pl.slots[0].animation, -1);
    CHECK_NEAR(st[1].weight, 1.0, 0);
    CHECK_NEAR(st[1].time, 1.0, 1e-6);
    /* CLAMP: at 3.0 run holds its end 1.2 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 3.0, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_NEAR(st[1].time, 1.2, 1e-6);
    fixture_free(&f);
}

TEST(states_sync_group_phases)
{
    fixture f;
    fixture_init(&f);
    amx_playlist pl;
    amx_playlist_init(&pl, f.set);
    /* walk (L 1.0) at 0.25 and run (L 0.7) at 0.75 in group 2: cycle
     * L = 0.25 * 1 + 0.75 * 0.7 = 0.775 s */
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pl, 0, 0.25f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&pl, 0, 2), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 1, ANIM_RUN), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&pl, 1, 0.75f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&pl, 1, 2), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&pl, 0, -0.1), AMX_OK);
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
    /* start at global 0: the phase is the first slot's unwrapped local time, 0.1 / 1 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 0.0, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK(st[0].synced && st[1].synced);
    CHECK_NEAR(st[0].time, 0.1, 1e-6);
    CHECK_NEAR(st[1].time, 0.5 + 0.1 * 0.7, 1e-6);
    /* + 0.3875 s = half a cycle: p = 0.6 -> walk 0.6, run 0.5 + 0.42 = 0.92 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 0.3875, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_NEAR(st[0].time, 0.6, 1e-6);
    CHECK_NEAR(st[1].time, 0.92, 1e-6);
    /* + 0.62 s = 0.8 cycle: p = 1.4 -> 0.4 -> walk 0.4, run 0.5 + 0.28 = 0.78 */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.0075, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_NEAR(st[0].time, 0.4, 1e-6);
    CHECK_NEAR(st[1].time, 0.78, 1e-6);
    CHECK_NEAR(pl.group_phase[2], 0.4, 1e-6); /* float weights and lengths: L is 0.775 within 1e-7 */
    /* a slot in no group is not synced */
    CHECK_RESULT(amx_playlist_set_sync_group(&pl, 1, -1), AMX_OK);
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.1, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK(st[0].synced && !st[1].synced);
    fixture_free(&f);
}

/* ---- states -> mixer ---- */

typedef struct mixer_rig {
    amx_mixer *mixer;
    amx_skeleton_instance *inst;
} mixer_rig;

static void mixer_rig_init(mixer_rig *m, const fixture *f)
{
    amx_mixer_desc md = {f->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    fixture_must(amx_mixer_create(&md, NULL, &m->mixer), "mixer");
    fixture_must(amx_skeleton_instance_create(f->skeleton, NULL, NULL, &m->inst), "instance");
    fixture_must(amx_skeleton_instance_register(m->inst, m->mixer, NULL), "register");
}

static void mixer_rig_free(mixer_rig *m)
{
    amx_mixer_free(m->mixer);
    amx_skeleton_instance_free(m->inst);
}

/* Every slot field a mixer reports, equal in both mixers. */
static bool mixers_equal(const amx_mixer *a, const amx_mixer *b, uint32_t channel)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        bool ia = false, ib = false;
        if (amx_mixer_slot_animation(a, s) != amx_mixer_slot_animation(b, s) ||
            amx_mixer_slot_time(a, s) != amx_mixer_slot_time(b, s) ||
            amx_mixer_slot_weight(a, s) != amx_mixer_slot_weight(b, s) ||
            amx_mixer_slot_additive(a, s) != amx_mixer_slot_additive(b, s) ||
            amx_mixer_slot_template(a, s, &ia) != amx_mixer_slot_template(b, s, &ib) ||
            amx_mixer_channel_weight(a, s, channel) != amx_mixer_channel_weight(b, s, channel))
            return false;
        if (amx_mixer_slot_template(a, s, NULL) >= 0 && ia != ib)
            return false;
    }
    return true;
}

TEST(setup_mixer_is_evaluate_then_apply)
{
    fixture f;
    fixture_init(&f);
    mixer_rig a, b;
    mixer_rig_init(&a, &f);
    mixer_rig_init(&b, &f);
    amx_playlist pa, pb;
    memset(&pa, 0, sizeof pa);
    amx_playlist_init(&pa, f.set);
    CHECK_RESULT(amx_playlist_set_animation(&pa, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pa, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&pa, 0, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pa, 2, ANIM_SHOOT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_template(&pa, 2, TPL_UPPER, false), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pa, 3, ANIM_BOW), AMX_OK);
    CHECK_RESULT(amx_playlist_set_additive(&pa, 3, true), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&pa, 3, AMX_WRAP_MODE_DISABLE), AMX_OK);
    memcpy(&pb, &pa, sizeof pa);
    int32_t channel = amx_skeleton_instance_channel(a.inst, BONE_HEAD, AMX_TRANSFORM_ROTQUAT);
    CHECK(channel >= 0);
    for (int k = 0; k < 200; k++) {
        double g = (double)k / 60.0;
        if (k == 40) {
            CHECK_RESULT(amx_playlist_transition(&pa, ANIM_RUN, g, 0.5f, AMX_WRAP_MODE_REPEAT, NULL), AMX_OK);
            CHECK_RESULT(amx_playlist_transition(&pb, ANIM_RUN, g, 0.5f, AMX_WRAP_MODE_REPEAT, NULL), AMX_OK);
        }
        if (k == 120) { /* the template leaves slot 2: the mixer resets its weights */
            CHECK_RESULT(amx_playlist_set_template(&pa, 2, -1, false), AMX_OK);
            CHECK_RESULT(amx_playlist_set_template(&pb, 2, -1, false), AMX_OK);
        }
        CHECK_RESULT(amx_playlist_setup_mixer(&pa, a.mixer, g), AMX_OK);
        amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
        CHECK_RESULT(amx_playlist_evaluate(&pb, g, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        CHECK_RESULT(amx_playlist_apply_to_mixer(st, AMX_PLAYLIST_SLOT_COUNT, b.mixer), AMX_OK);
        CHECK(mixers_equal(a.mixer, b.mixer, (uint32_t)channel));
        CHECK(memcmp(&pa, &pb, sizeof pa) == 0);
    }
    /* fewer states: the later slots are left as they are */
    amx_playlist_slot_state empty = {-1, 0.0f, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_EMPTY};
    int32_t slot1 = amx_mixer_slot_animation(b.mixer, 1);
    CHECK_RESULT(amx_playlist_apply_to_mixer(&empty, 1, b.mixer), AMX_OK);
    CHECK_EQ_INT(amx_mixer_slot_animation(b.mixer, 0), -1);
    CHECK_EQ_INT(amx_mixer_slot_animation(b.mixer, 1), slot1);
    CHECK_RESULT(amx_playlist_apply_to_mixer(NULL, 0, b.mixer), AMX_OK);
    mixer_rig_free(&a);
    mixer_rig_free(&b);
    fixture_free(&f);
}

/* ---- pose character vs mixer + skeleton instance ---- */

/* The play list of the comparison: walk (REPEAT, sync group 0); at 0.5 a
 * transition to run over 0.8 s (REPEAT, joins group 0); shoot with the upper
 * template at 0.6 from 0.5; bow additive with the inverted upper template
 * fading in 0 -> 0.8 over [0, 1.5]; face (no clip: the rest pose) at 0.2 over
 * [1.0, 2.0]. `step` is called before each frame at global time g. */
static void comparison_step(amx_playlist *pl, double g, int k)
{
    if (k == 0) {
        CHECK_RESULT(amx_playlist_set_animation(pl, 0, ANIM_WALK), AMX_OK);
        CHECK_RESULT(amx_playlist_set_wrap_mode(pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
        CHECK_RESULT(amx_playlist_set_sync_group(pl, 0, 0), AMX_OK);
        CHECK_RESULT(amx_playlist_set_animation(pl, 3, ANIM_BOW), AMX_OK);
        CHECK_RESULT(amx_playlist_set_additive(pl, 3, true), AMX_OK);
        CHECK_RESULT(amx_playlist_set_wrap_mode(pl, 3, AMX_WRAP_MODE_REPEAT), AMX_OK);
        CHECK_RESULT(amx_playlist_set_template(pl, 3, TPL_UPPER, true), AMX_OK);
        CHECK_RESULT(amx_playlist_set_start_weight(pl, 3, 0.0f, 0.0), AMX_OK);
        CHECK_RESULT(amx_playlist_set_end_weight(pl, 3, 0.8f, 1.5), AMX_OK);
    }
    if (k == 30) { /* g = 0.5 */
        uint32_t slot = 99;
        CHECK_RESULT(amx_playlist_transition(pl, ANIM_RUN, g, 0.8f, AMX_WRAP_MODE_REPEAT, &slot), AMX_OK);
        CHECK_RESULT(amx_playlist_set_sync_group(pl, slot, 0), AMX_OK);
        CHECK_RESULT(amx_playlist_set_animation(pl, 2, ANIM_SHOOT), AMX_OK);
        CHECK_RESULT(amx_playlist_set_time_origin(pl, 2, g), AMX_OK);
        CHECK_RESULT(amx_playlist_set_template(pl, 2, TPL_UPPER, false), AMX_OK);
        CHECK_RESULT(amx_playlist_set_weight(pl, 2, 0.6f), AMX_OK);
    }
    if (k == 60) { /* g = 1.0 */
        CHECK_RESULT(amx_playlist_set_animation(pl, 4, ANIM_FACE), AMX_OK);
        CHECK_RESULT(amx_playlist_set_weight(pl, 4, 0.2f), AMX_OK);
        CHECK_RESULT(amx_playlist_set_wrap_mode(pl, 4, AMX_WRAP_MODE_DISABLE), AMX_OK);
        CHECK_RESULT(amx_playlist_set_time_origin(pl, 4, g), AMX_OK);
    }
}

TEST(character_matches_mixer_through_a_transition)
{
    fixture f;
    fixture_init(&f);
    mixer_rig m;
    mixer_rig_init(&m, &f);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_pose_character *c = make_character(&f, &ta.allocator);
    CHECK_EQ_INT(ta.live_blocks, 1); /* one block */
    CHECK_EQ_INT(amx_pose_character_size(c) % 64, 0);
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_workspace_create(BONES, &ta.allocator, &w), AMX_OK);
    amx_playlist pm, pc;
    memset(&pm, 0, sizeof pm);
    memset(&pc, 0, sizeof pc);
    amx_playlist_init(&pm, f.set);
    amx_playlist_init(&pc, f.set);
    long attempts = ta.attempts;
    pose_diff worst = {0.0, 0.0};
    bool saw_template = false, saw_additive = false, saw_sync = false, saw_rest = false, saw_cross = false;
    for (int k = 0; k <= 240; k++) {
        double g = (double)k / 60.0;
        comparison_step(&pm, g, k);
        comparison_step(&pc, g, k);
        CHECK_RESULT(amx_playlist_setup_mixer(&pm, m.mixer, g), AMX_OK);
        amx_mixer_eval(m.mixer, AMX_EVAL_ALL);
        amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
        CHECK_RESULT(amx_playlist_evaluate(&pc, g, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        amx_pose_character_evaluate(c, w);
        compare_pose(m.inst, amx_pose_workspace_pose(w), &worst);
        for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
            bool on = st[s].animation >= 0 && st[s].weight > 0.0f;
            saw_template |= on && st[s].weight_template >= 0 && !st[s].additive;
            saw_additive |= on && st[s].additive;
            saw_sync |= on && st[s].synced && st[s].animation == ANIM_RUN;
            saw_rest |= on && st[s].animation == ANIM_FACE;
        }
        saw_cross |= st[0].animation == ANIM_WALK && st[0].weight > 0.1f && st[1].weight > 0.1f;
    }
    CHECK(saw_template && saw_additive && saw_sync && saw_rest && saw_cross);
    CHECK_EQ_INT(ta.attempts, attempts); /* no allocation per frame */
    printf("character vs mixer over 241 frames: %.3g rad, %.3g relative\n", worst.rad, worst.rel);
    CHECK_MSG(worst.rad <= 2e-6, "rotation %.3g rad", worst.rad);
    CHECK_MSG(worst.rel <= 1e-6, "translation / scale %.3g relative", worst.rel);
    amx_pose_workspace_free(w);
    amx_pose_character_free(c);
    CHECK_EQ_INT(ta.live_blocks, 0);
    mixer_rig_free(&m);
    fixture_free(&f);
}

/* Slot 1's template (and slot 0's animation) change from frame to frame: the
 * character's cached per-bone weights follow every change (and a slot that
 * stops and comes back with the template it had), as the mixer's do. */
TEST(template_cache_follows_changes)
{
    fixture f;
    fixture_init(&f);
    mixer_rig m;
    mixer_rig_init(&m, &f);
    amx_pose_character *c = make_character(&f, NULL);
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_workspace_create(BONES, NULL, &w), AMX_OK);
    amx_playlist pm, pc;
    memset(&pm, 0, sizeof pm);
    amx_playlist_init(&pm, f.set);
    CHECK_RESULT(amx_playlist_set_weight(&pm, 0, 0.5f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&pm, 1, ANIM_SHOOT), AMX_OK);
    memcpy(&pc, &pm, sizeof pm);
    /* per frame: slot 1's template (-1 none, 2 slot emptied), its invert flag, slot 0's animation */
    static const int32_t tpl[] = {TPL_UPPER, TPL_UPPER, TPL_UPPER, -1, TPL_UPPER, 2, TPL_UPPER, -1, TPL_UPPER, 2, -1};
    static const bool inv[] = {false, false, true, false, true, false, true, false, false, false, false};
    static const int32_t anim0[] = {ANIM_WALK, ANIM_RUN, ANIM_SHOOT, ANIM_WALK, ANIM_RUN, ANIM_RUN,
                                    ANIM_WALK, ANIM_SHOOT, ANIM_BOW, ANIM_WALK, ANIM_RUN};
    pose_diff worst = {0.0, 0.0};
    for (size_t k = 0; k < sizeof tpl / sizeof tpl[0]; k++) {
        double g = 0.1 + 0.13 * (double)k;
        for (int i = 0; i < 2; i++) {
            amx_playlist *pl = i ? &pc : &pm;
            CHECK_RESULT(amx_playlist_set_animation(pl, 0, anim0[k]), AMX_OK);
            CHECK_RESULT(amx_playlist_set_animation(pl, 1, tpl[k] == 2 ? -1 : ANIM_SHOOT), AMX_OK);
            CHECK_RESULT(amx_playlist_set_template(pl, 1, tpl[k] == 2 ? TPL_UPPER : tpl[k], inv[k]), AMX_OK);
        }
        CHECK_RESULT(amx_playlist_setup_mixer(&pm, m.mixer, g), AMX_OK);
        amx_mixer_eval(m.mixer, AMX_EVAL_ALL);
        amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
        CHECK_RESULT(amx_playlist_evaluate(&pc, g, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
        amx_pose_character_evaluate(c, w);
        pose_diff frame = {0.0, 0.0};
        compare_pose(m.inst, amx_pose_workspace_pose(w), &frame);
        CHECK_MSG(frame.rad <= 2e-6 && frame.rel <= 1e-6, "frame %zu: %.3g rad, %.3g relative", k, frame.rad,
                  frame.rel);
        worst.rad = fmax(worst.rad, frame.rad);
        worst.rel = fmax(worst.rel, frame.rel);
    }
    printf("template changes: %.3g rad, %.3g relative\n", worst.rad, worst.rel);
    amx_pose_workspace_free(w);
    amx_pose_character_free(c);
    mixer_rig_free(&m);
    fixture_free(&f);
}

/* ---- templates -> per-bone weights ---- */

TEST(template_bone_weights)
{
    fixture f;
    fixture_init(&f);
    float w[BONES];
    /* upper body: spine subtree (spine, head) 1, hips and leg 0; inverted the other way round */
    const amx_weight_template *upper = amx_animation_set_template(f.set, TPL_UPPER);
    CHECK_RESULT(amx_weight_template_bone_weights(upper, false, f.skeleton, NULL, w, BONES, NULL), AMX_OK);
    CHECK(w[BONE_HIPS] == 0.0f && w[BONE_SPINE] == 1.0f && w[BONE_HEAD] == 1.0f && w[BONE_LEG] == 0.0f);
    CHECK_RESULT(amx_weight_template_bone_weights(upper, true, f.skeleton, "", w, BONES, NULL), AMX_OK);
    CHECK(w[BONE_HIPS] == 1.0f && w[BONE_SPINE] == 0.0f && w[BONE_HEAD] == 0.0f && w[BONE_LEG] == 1.0f);
    /* falloff 2 from spine, inside 1, outside 0: depth 0 -> 1/3, depth 1 -> 2/3 */
    amx_weight_template *ramp = NULL;
    CHECK_RESULT(amx_weight_template_from_subtree(f.skeleton, "ramp", "x:", "spine", 1.0f, 0.0f, 2, NULL, &ramp,
                                                  NULL),
                 AMX_OK);
    CHECK_RESULT(amx_weight_template_bone_weights(ramp, false, f.skeleton, "x:", w, BONES, NULL), AMX_OK);
    CHECK_NEAR(w[BONE_SPINE], 1.0 / 3.0, 1e-7);
    CHECK_NEAR(w[BONE_HEAD], 2.0 / 3.0, 1e-7);
    CHECK(w[BONE_HIPS] == 0.0f && w[BONE_LEG] == 0.0f);
    /* another prefix matches no channel: every bone at 1, inverted or not */
    CHECK_RESULT(amx_weight_template_bone_weights(ramp, true, f.skeleton, NULL, w, BONES, NULL), AMX_OK);
    for (int b = 0; b < BONES; b++)
        CHECK(w[b] == 1.0f);
    /* the three channels of a bone listed alike (0.5), the other bones unlisted (1) */
    const char *names[3] = {"head.pos", "head.rotquat", "head.scale"};
    const float halves[3] = {0.5f, 0.5f, 0.5f};
    amx_weight_template *head = fx_template("head", 3, names, halves);
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, NULL, w, BONES, NULL), AMX_OK);
    CHECK(w[BONE_HIPS] == 1.0f && w[BONE_SPINE] == 1.0f && w[BONE_HEAD] == 0.5f && w[BONE_LEG] == 1.0f);
    /* errors: out untouched */
    float keep[BONES] = {7, 7, 7, 7};
    amx_error e;
    CHECK_RESULT(amx_weight_template_bone_weights(amx_animation_set_template(f.set, TPL_SPINE_ROT), false,
                                                  f.skeleton, NULL, keep, BONES, &e),
                 AMX_ERR_UNSUPPORTED);
    CHECK(e.code == AMX_ERR_UNSUPPORTED && strstr(e.message, "spine") != NULL);
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, NULL, keep, BONES - 1, &e),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_bone_weights(NULL, false, f.skeleton, NULL, keep, BONES, NULL),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, NULL, NULL, keep, BONES, NULL),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, NULL, NULL, BONES, NULL),
                 AMX_ERR_INVALID_ARGUMENT);
    char prefix[300];
    memset(prefix, 'p', sizeof prefix - 1);
    prefix[sizeof prefix - 1] = '\0';
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, prefix, keep, BONES, &e), AMX_ERR_LIMIT);
    /* "spine.rotquat" is the longest name (13 bytes + the prefix): 243 + 13 = 256 is one too many */
    prefix[AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME - 12] = '\0';
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, prefix, keep, BONES, &e), AMX_ERR_LIMIT);
    CHECK(keep[0] == 7 && keep[1] == 7 && keep[2] == 7 && keep[3] == 7);
    prefix[AMX_WEIGHT_TEMPLATE_MAX_CHANNEL_NAME - 13] = '\0'; /* 242 + 13 = 255: allowed */
    CHECK_RESULT(amx_weight_template_bone_weights(head, false, f.skeleton, prefix, keep, BONES, &e), AMX_OK);
    CHECK(keep[0] == 1.0f && keep[2] == 1.0f); /* nothing matches this prefix */
    amx_weight_template_free(ramp);
    amx_weight_template_free(head);
    fixture_free(&f);
}

/* ---- bad inputs ---- */

TEST(evaluate_and_apply_reject_bad_inputs)
{
    fixture f;
    fixture_init(&f);
    mixer_rig m;
    mixer_rig_init(&m, &f);
    amx_playlist pl, before;
    memset(&pl, 0, sizeof pl);
    amx_playlist_init(&pl, f.set);
    CHECK_RESULT(amx_playlist_set_animation(&pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&pl, 0, 1), AMX_OK);
    memcpy(&before, &pl, sizeof pl);
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT], kept[AMX_PLAYLIST_SLOT_COUNT];
    memset(st, 0x5a, sizeof st);
    memcpy(kept, st, sizeof st);
    CHECK_RESULT(amx_playlist_evaluate(NULL, 1.0, st, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.0, NULL, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.0, st, AMX_PLAYLIST_SLOT_COUNT - 1), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_evaluate(&pl, (double)NAN, st, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_evaluate(&pl, (double)INFINITY, st, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_NON_FINITE);
    pl.set = NULL;
    before.set = NULL;
    CHECK_RESULT(amx_playlist_evaluate(&pl, 1.0, st, AMX_PLAYLIST_SLOT_COUNT), AMX_ERR_NO_ANIMATION_SET);
    CHECK(memcmp(&pl, &before, sizeof pl) == 0);
    CHECK(memcmp(st, kept, sizeof st) == 0);
    pl.set = f.set;

    /* apply_to_mixer: a bad state anywhere changes no slot */
    CHECK_RESULT(amx_playlist_evaluate(&pl, 0.25, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_RESULT(amx_playlist_apply_to_mixer(st, AMX_PLAYLIST_SLOT_COUNT, m.mixer), AMX_OK);
    struct {
        int slot;
        amx_playlist_slot_state edit;
        amx_result expected;
    } cases[] = {
        {3, {ANIM_COUNT, 0.0f, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_INDEX_RANGE},
        {3, {-2, 0.0f, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_EMPTY}, AMX_ERR_INDEX_RANGE},
        {3, {ANIM_RUN, 0.5f, 1.0f, 2, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_INDEX_RANGE},
        {3, {ANIM_RUN, 0.5f, 1.0f, -2, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_INDEX_RANGE},
        {3, {ANIM_RUN, NAN, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_NON_FINITE},
        {7, {ANIM_RUN, 0.5f, INFINITY, -1, false, true, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_NON_FINITE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        amx_playlist_slot_state bad[AMX_PLAYLIST_SLOT_COUNT];
        memcpy(bad, st, sizeof bad);
        bad[0].time = 0.75f; /* slot 0 would change if anything were applied */
        bad[cases[i].slot] = cases[i].edit;
        CHECK_RESULT(amx_playlist_apply_to_mixer(bad, AMX_PLAYLIST_SLOT_COUNT, m.mixer), cases[i].expected);
        CHECK_NEAR(amx_mixer_slot_time(m.mixer, 0), 0.25, 1e-7);
        CHECK(!amx_mixer_slot_additive(m.mixer, 7));
        CHECK_EQ_INT(amx_mixer_slot_animation(m.mixer, 3), -1);
    }
    CHECK_RESULT(amx_playlist_apply_to_mixer(st, AMX_PLAYLIST_SLOT_COUNT + 1, m.mixer), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_apply_to_mixer(NULL, 1, m.mixer), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_apply_to_mixer(st, 1, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_mixer *no_set = NULL;
    CHECK_RESULT(amx_mixer_create(NULL, NULL, &no_set), AMX_OK);
    CHECK_RESULT(amx_playlist_apply_to_mixer(st, 1, no_set), AMX_ERR_NO_ANIMATION_SET);
    CHECK_EQ_INT(amx_mixer_slot_animation(no_set, 0), -1);
    amx_mixer_free(no_set);
    CHECK_NEAR(amx_mixer_slot_time(m.mixer, 0), 0.25, 1e-7);
    mixer_rig_free(&m);
    fixture_free(&f);
}

/* The character's model matrices after one evaluation. */
static bool same_frame(amx_pose_character *a, amx_pose_character *b, amx_pose_workspace *w)
{
    amx_pose_character_evaluate(a, w);
    amx_pose_character_evaluate(b, w);
    return memcmp(amx_pose_character_model(a), amx_pose_character_model(b), BONES * sizeof(amx_mat34)) == 0;
}

TEST(character_rejects_bad_inputs)
{
    fixture f;
    fixture_init(&f);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    /* creation */
    amx_pose_character_playlist_desc d = {0};
    d.skeleton = f.skeleton;
    d.set = f.set;
    d.clips = (const amx_pose_clip *const *)f.clips;
    d.clip_count = ANIM_COUNT;
    amx_pose_character *out = (amx_pose_character *)(uintptr_t)0xBAD;
    amx_pose_character_playlist_desc bad = d;
    bad.set = NULL;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    bad.skeleton = NULL;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    bad.clip_count = ANIM_COUNT - 1;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    bad = d;
    bad.clips = NULL;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_create_for_playlist(NULL, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_create_for_playlist(&d, &ta.allocator, NULL), AMX_ERR_INVALID_ARGUMENT);
    amx_bone_desc one = {"hips", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}, {0, 0, 0}, NULL, false, 0.0f};
    amx_skeleton *small = NULL;
    amx_pose_clip *small_clip = NULL;
    CHECK_RESULT(amx_skeleton_create(&one, 1, NULL, &small, NULL), AMX_OK);
    CHECK_RESULT(amx_pose_clip_create(small, amx_animation_set_animation(f.set, ANIM_WALK), NULL, NULL, &small_clip,
                                      NULL),
                 AMX_OK);
    const amx_pose_clip *mixed[ANIM_COUNT] = {f.clips[0], small_clip, f.clips[2], f.clips[3], NULL};
    bad = d;
    bad.clips = mixed;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_INVALID_ARGUMENT);
    char prefix[300];
    memset(prefix, 'p', sizeof prefix - 1);
    prefix[sizeof prefix - 1] = '\0';
    bad = d;
    bad.template_prefix = prefix;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&bad, &ta.allocator, &out), AMX_ERR_LIMIT);
    ta.fail_at = 1;
    CHECK_RESULT(amx_pose_character_create_for_playlist(&d, &ta.allocator, &out), AMX_ERR_OUT_OF_MEMORY);
    ta.fail_at = 0;
    CHECK(out == (amx_pose_character *)(uintptr_t)0xBAD);
    CHECK_EQ_INT(ta.live_blocks, 0);

    /* apply_states: two characters in the same state; the failing call on one must leave it equal */
    amx_pose_character *c = make_character(&f, NULL), *ref = make_character(&f, NULL);
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_workspace_create(BONES, NULL, &w), AMX_OK);
    amx_playlist_slot_state st[AMX_PLAYLIST_SLOT_COUNT];
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++)
        st[s] = (amx_playlist_slot_state){-1, 0.0f, 0.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_EMPTY};
    st[0] = (amx_playlist_slot_state){ANIM_WALK, 0.3f, 1.0f, TPL_UPPER, false, false, false,
                                      AMX_PLAYLIST_SLOT_STATUS_PLAYING};
    st[1] = (amx_playlist_slot_state){ANIM_SHOOT, 0.7f, 0.5f, TPL_UPPER, true, false, false,
                                      AMX_PLAYLIST_SLOT_STATUS_PLAYING};
    CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK_RESULT(amx_pose_character_apply_states(ref, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK(same_frame(c, ref, w));
    struct {
        int slot;
        amx_playlist_slot_state edit;
        amx_result expected;
    } cases[] = {
        {3, {ANIM_COUNT, 0.0f, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_INDEX_RANGE},
        {3, {-2, 0.0f, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_EMPTY}, AMX_ERR_INDEX_RANGE},
        {3, {ANIM_RUN, 0.5f, 1.0f, 2, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_INDEX_RANGE},
        {3, {ANIM_RUN, NAN, 1.0f, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING}, AMX_ERR_NON_FINITE},
        {3, {ANIM_RUN, 0.5f, -INFINITY, -1, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING},
         AMX_ERR_NON_FINITE},
        /* a template the pose path cannot play, after slot 0's template changed in the same call:
         * slot 0's weights must come back */
        {3, {ANIM_RUN, 0.5f, 1.0f, TPL_SPINE_ROT, false, false, false, AMX_PLAYLIST_SLOT_STATUS_PLAYING},
         AMX_ERR_UNSUPPORTED},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        amx_playlist_slot_state edited[AMX_PLAYLIST_SLOT_COUNT];
        memcpy(edited, st, sizeof edited);
        edited[0].invert_template = true; /* slot 0's template changes too */
        edited[0].time = 0.9f;
        edited[cases[i].slot] = cases[i].edit;
        CHECK_RESULT(amx_pose_character_apply_states(c, edited, AMX_PLAYLIST_SLOT_COUNT), cases[i].expected);
        CHECK_MSG(same_frame(c, ref, w), "case %zu changed the character", i);
    }
    CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT + 1), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_apply_states(c, NULL, 1), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_apply_states(NULL, st, 1), AMX_ERR_INVALID_ARGUMENT);
    /* a character with fixed layers takes no states */
    const amx_pose_clip *fixed_clips[1] = {f.clips[ANIM_WALK]};
    amx_pose_character_desc fd = {f.skeleton, 1, fixed_clips};
    amx_pose_character *fixed = NULL;
    CHECK_RESULT(amx_pose_character_create(&fd, NULL, &fixed), AMX_OK);
    CHECK_RESULT(amx_pose_character_apply_states(fixed, st, 1), AMX_ERR_INVALID_ARGUMENT);
    CHECK(same_frame(c, ref, w));
    /* the same states again, then the changed template alone: frames still agree */
    st[0].invert_template = true;
    CHECK_RESULT(amx_pose_character_apply_states(c, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK(!same_frame(c, ref, w));
    CHECK_RESULT(amx_pose_character_apply_states(ref, st, AMX_PLAYLIST_SLOT_COUNT), AMX_OK);
    CHECK(same_frame(c, ref, w));
    amx_pose_character_free(fixed);
    amx_pose_character_free(c);
    amx_pose_character_free(ref);
    amx_pose_workspace_free(w);
    amx_pose_clip_free(small_clip);
    amx_skeleton_free(small);
    fixture_free(&f);
}

TEST_MAIN(TEST_ENTRY(states_fades_wraps_and_statuses), TEST_ENTRY(states_through_a_transition),
          TEST_ENTRY(states_sync_group_phases), TEST_ENTRY(setup_mixer_is_evaluate_then_apply),
          TEST_ENTRY(character_matches_mixer_through_a_transition), TEST_ENTRY(template_cache_follows_changes),
          TEST_ENTRY(template_bone_weights),
          TEST_ENTRY(evaluate_and_apply_reject_bad_inputs), TEST_ENTRY(character_rejects_bad_inputs))
