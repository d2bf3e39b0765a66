/* Play lists: setters, local time and weight formulas, setup_mixer, transitions,
 * sync groups and the manager. Expected values come from the formulas of
 * playlist.h written out by hand below. */
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "anim_fixtures.h"
#include "animix/animix.h"
#include "harness.h"

/* ---- fixture: one float channel "x", animations by index ---- */

enum {
    ANIM_WALK,  /* x = t over [0, 1], loops (cycle 1.0 s) */
    ANIM_RUN,   /* x = 100 + 10 (t - 0.5) over [0.5, 1.2], loops (cycle 0.7 s) */
    ANIM_CLIP,  /* x = 10 (t - 2) over [2, 5] */
    ANIM_STILL, /* x = 42, one key at t = 2: zero length */
    ANIM_A0,    /* x = 0 over [0, 10] */
    ANIM_A10,   /* x = 10 over [0, 10] */
    ANIM_A20,   /* x = 20 over [0, 10] */
    ANIM_COUNT
};
#define TPL_UPPER 0 /* template: x at 0.25 */
#define CLIP_BEGIN 2.0
#define CLIP_END 5.0
#define DT (1.0 / 60.0)

typedef struct fixture {
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_value x;
    uint32_t channel;
    amx_playlist pl;
} fixture;

static amx_track *constant_at(float t, float v)
{
    amx_track_desc d = {0};
    amx_track *track = NULL;
    d.kind = AMX_TRACK_KIND_CONSTANT;
    d.type = AMX_TYPE_FLOAT;
    d.key_count = 1;
    d.times = &t;
    d.values.f = &v;
    fixture_must(amx_track_create(&d, NULL, &track, NULL), "constant track");
    return track;
}

static amx_animation_set *make_set(void)
{
    amx_animation *anims[ANIM_COUNT] = {
        fx_animation1("walk", "x", fx_linear_float(0.0f, 0.0f, 1.0f, 1.0f, true)),
        fx_animation1("run", "x", fx_linear_float(0.5f, 100.0f, 1.2f, 107.0f, true)),
        fx_animation1("clip", "x", fx_linear_float(2.0f, 0.0f, 5.0f, 30.0f, false)),
        fx_animation1("still", "x", constant_at(2.0f, 42.0f)),
        fx_animation1("a0", "x", fx_linear_float(0.0f, 0.0f, 10.0f, 0.0f, false)),
        fx_animation1("a10", "x", fx_linear_float(0.0f, 10.0f, 10.0f, 10.0f, false)),
        fx_animation1("a20", "x", fx_linear_float(0.0f, 20.0f, 10.0f, 20.0f, false)),
    };
    const char *names[] = {"x"};
    const float weights[] = {0.25f};
    amx_weight_template *templates[] = {fx_template("upper", 1, names, weights)};
    return fx_set(ANIM_COUNT, anims, 1, templates);
}

static amx_mixer *make_mixer(const amx_animation_set *set, uint32_t flags, const amx_allocator *allocator,
                             amx_value *x, uint32_t *channel)
{
    amx_mixer_desc md = {0};
    amx_mixer *mixer = NULL;
    md.set = set;
    md.flags = flags;
    fixture_must(amx_mixer_create(&md, allocator, &mixer), "mixer");
    *x = amx_value_float(-1.0f);
    amx_channel_desc cd = {0};
    cd.name = "x";
    cd.value = x;
    cd.default_track = amx_track_default_zero_float();
    fixture_must(amx_mixer_add_channel(mixer, &cd, channel), "channel x");
    return mixer;
}

static void fixture_init(fixture *f, uint32_t mixer_flags)
{
    memset(f, 0, sizeof *f); /* defined padding: tests memcmp play lists */
    f->set = make_set();
    f->mixer = make_mixer(f->set, mixer_flags, NULL, &f->x, &f->channel);
    amx_playlist_init(&f->pl, f->set);
}

static void fixture_free(fixture *f)
{
    amx_mixer_free(f->mixer);
    amx_animation_set_free(f->set);
}

/* Setup + eval; returns the mixed x. */
static float frame(fixture *f, double t)
{
    CHECK_RESULT(amx_playlist_setup_mixer(&f->pl, f->mixer, t), AMX_OK);
    amx_mixer_eval(f->mixer, AMX_EVAL_ALL);
    return f->x.as.f;
}

/* Hand formulas of playlist.h. */
static double hand_repeat(double begin, double end, double offset)
{
    double length = end - begin;
    return length <= 0.0 ? begin : begin + (offset - length * floor(offset / length));
}

static double hand_weight(double t0, double t1, double t, double w0, double w1, double smoothness)
{
    if (t <= t0)
        return w0;
    if (t >= t1)
        return w1;
    double x = (t - t0) / (t1 - t0);
    double lin = w0 + (w1 - w0) * x;
    double smooth = w0 + (w1 - w0) * (3.0 * x * x - 2.0 * x * x * x);
    return (1.0 - smoothness) * lin + smoothness * smooth;
}

/* Distance between two phases on the unit circle. */
static double phase_distance(double a, double b)
{
    double d = fabs(a - b);
    d -= floor(d);
    return d < 0.5 ? d : 1.0 - d;
}

/* ---- init, local time, weight ---- */

static bool slot_is_default(const amx_playlist_slot *slot)
{
    return slot->animation == -1 && slot->weight_template == -1 && !slot->invert_template &&
           slot->time_origin == 0.0 && slot->speed == 1.0f && slot->start_weight == 1.0f &&
           slot->start_time == 0.0 && slot->end_weight == 1.0f && slot->end_time == 0.0 &&
           slot->smoothness == 0.0f && slot->wrap == AMX_WRAP_MODE_CLAMP && slot->sync_group == -1 &&
           !slot->release;
}

TEST(init_defaults)
{
    amx_playlist pl;
    memset(&pl, 0x55, sizeof pl);
    amx_playlist_init(&pl, NULL);
    CHECK(pl.set == NULL);
    CHECK(!pl.has_last_time);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        CHECK(slot_is_default(&pl.slots[s]));
        CHECK(pl.group_phase[s] == -1.0);
        CHECK(amx_playlist_local_time(&pl, s, 3.0) == 0.0f);
        CHECK(amx_playlist_weight(&pl, s, 3.0) == 1.0f);
    }
    CHECK(amx_playlist_local_time(&pl, AMX_MIXER_SLOT_COUNT, 1.0) == 0.0f);
    CHECK(amx_playlist_weight(&pl, AMX_MIXER_SLOT_COUNT, 1.0) == 0.0f);
    CHECK(amx_playlist_local_time(NULL, 0, 1.0) == 0.0f);
}

TEST(clear_resets_everything)
{
    fixture f;
    fixture_init(&f, 0);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 2, ANIM_CLIP), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 2, AMX_WRAP_MODE_REPEAT), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 2, 3), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 2, 2.0f), AMX_OK);
    frame(&f, 1.0);
    CHECK(f.pl.group_phase[3] >= 0.0);
    amx_playlist_clear(&f.pl);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        CHECK(slot_is_default(&f.pl.slots[s]));
    CHECK(f.pl.group_phase[3] == -1.0 && !f.pl.has_last_time && f.pl.set == f.set);
    fixture_free(&f);
}

/* Slot 0 plays the clip [2, 5] with origin 10. */
static void play_clip(fixture *f, amx_wrap_mode wrap, float speed)
{
    CHECK_RESULT(amx_playlist_set_animation(&f->pl, 0, ANIM_CLIP), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&f->pl, 0, 10.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&f->pl, 0, speed), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f->pl, 0, wrap), AMX_OK);
}

TEST(local_time_clamp)
{
    fixture f;
    fixture_init(&f, 0);
    play_clip(&f, AMX_WRAP_MODE_CLAMP, 1.0f);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 10.0), CLIP_BEGIN, 0);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 11.5), 3.5, 1e-6);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 13.0), CLIP_END, 0);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 9.0), CLIP_BEGIN, 0);   /* before the origin */
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, -50.0), CLIP_BEGIN, 0); /* negative global time */
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 40.0), CLIP_END, 0);
    play_clip(&f, AMX_WRAP_MODE_CLAMP, 2.0f);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 11.0), 2.0 + 2.0 * 1.0, 1e-6);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 11.25), 2.0 + 2.0 * 1.25, 1e-6);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 12.0), CLIP_END, 0);
    play_clip(&f, AMX_WRAP_MODE_CLAMP, -1.0f); /* backward: before the origin plays forward */
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 11.0), CLIP_BEGIN, 0);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 9.0), 3.0, 1e-6);
    fixture_free(&f);
}

TEST(local_time_repeat)
{
    fixture f;
    fixture_init(&f, 0);
    play_clip(&f, AMX_WRAP_MODE_REPEAT, 1.0f);
    /* global -> offset from begin: hand value, and the expected literal */
    static const double globals[] = {10.0, 11.0, 13.0, 17.0, 9.0, 7.0, 4.0, 16.0, 12.25, -1.5};
    static const double expected[] = {2.0, 3.0, 2.0, 3.0, 4.0, 2.0, 2.0, 2.0, 4.25, 2.5};
    for (size_t i = 0; i < sizeof globals / sizeof globals[0]; i++) {
        double offset = globals[i] - 10.0;
        CHECK_NEAR(hand_repeat(CLIP_BEGIN, CLIP_END, offset), expected[i], 1e-12);
        CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, globals[i]), expected[i], 1e-6);
    }
    /* exact negative multiples give begin (the original gives end) */
    CHECK(amx_playlist_local_time(&f.pl, 0, 7.0) == 2.0f);
    CHECK(amx_playlist_local_time(&f.pl, 0, 4.0) == 2.0f);
    /* the result always lies in [begin, end) */
    for (int k = -600; k <= 600; k++) {
        float t = amx_playlist_local_time(&f.pl, 0, 10.0 + (double)k * 0.0125);
        CHECK(t >= 2.0f && t < 5.0f);
    }
    /* speed 1.5: offset = 1.5 (global - 10) */
    play_clip(&f, AMX_WRAP_MODE_REPEAT, 1.5f);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 14.0), 2.0, 1e-6); /* 6 = 2 L */
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 13.0), hand_repeat(2.0, 5.0, 4.5), 1e-6);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 9.0), hand_repeat(2.0, 5.0, -1.5), 1e-6);
    /* large global times stay exact enough (double arithmetic) */
    const double month = 86400.0 * 30.0 + 1.0;
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 10.0 + month), hand_repeat(2.0, 5.0, 1.5 * month), 1e-4);
    fixture_free(&f);
}

TEST(local_time_disable_and_zero_length)
{
    fixture f;
    fixture_init(&f, 0);
    play_clip(&f, AMX_WRAP_MODE_DISABLE, 1.0f);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 11.0), 3.0, 1e-6);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 17.0), 9.0, 1e-6); /* unwrapped */
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 9.0), 1.0, 1e-6);
    /* zero-length animation (begin = end = 2) */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_STILL), AMX_OK);
    CHECK(amx_animation_begin(amx_animation_set_animation(f.set, ANIM_STILL)) == 2.0f);
    static const amx_wrap_mode wrapped[] = {AMX_WRAP_MODE_CLAMP, AMX_WRAP_MODE_REPEAT};
    for (size_t w = 0; w < 2; w++) {
        CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 0, wrapped[w]), AMX_OK);
        CHECK(amx_playlist_local_time(&f.pl, 0, 12.5) == 2.0f);
        CHECK(amx_playlist_local_time(&f.pl, 0, 7.5) == 2.0f);
        CHECK(amx_playlist_local_time(&f.pl, 0, 10.0) == 2.0f);
    }
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 0, AMX_WRAP_MODE_DISABLE), AMX_OK);
    CHECK_NEAR(amx_playlist_local_time(&f.pl, 0, 12.5), 4.5, 1e-6);
    /* an empty slot gives 0 */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, -1), AMX_OK);
    CHECK(amx_playlist_local_time(&f.pl, 0, 12.5) == 0.0f);
    fixture_free(&f);
}

TEST(weight_function)
{
    amx_playlist pl;
    amx_playlist_init(&pl, NULL);
    CHECK_RESULT(amx_playlist_set_start_weight(&pl, 1, 0.2f, 1.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&pl, 1, 1.0f, 3.0), AMX_OK);
    const double w0 = (double)0.2f;
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 0.0), w0, 0);   /* t < t0 */
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 1.0), w0, 0);   /* t == t0 */
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 3.0), 1.0, 0);  /* t == t1 */
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 99.0), 1.0, 0); /* t > t1 */
    /* linear: x = 0.25 -> 0.2 + 0.8 * 0.25 = 0.4 */
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 1.5), 0.4, 1e-6);
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 2.0), 0.6, 1e-6);
    /* smoothstep: 3x^2 - 2x^3 at 0.25 = 0.15625 -> 0.2 + 0.8 * 0.15625 = 0.325 */
    CHECK_RESULT(amx_playlist_set_smoothness(&pl, 1, 1.0f), AMX_OK);
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 1.5), 0.325, 1e-6);
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 2.0), 0.6, 1e-6); /* x = 0.5: both agree */
    /* smoothness 0.5: halfway between 0.4 and 0.325 */
    CHECK_RESULT(amx_playlist_set_smoothness(&pl, 1, 0.5f), AMX_OK);
    CHECK_NEAR(amx_playlist_weight(&pl, 1, 1.5), 0.3625, 1e-6);
    /* a sweep against the hand formula */
    for (int k = 0; k <= 40; k++) {
        double t = 0.5 + 0.075 * (double)k;
        CHECK_NEAR(amx_playlist_weight(&pl, 1, t), hand_weight(1.0, 3.0, t, w0, 1.0, 0.5), 1e-6);
    }
    /* below 1e-4 the fade is exactly linear (as the original) */
    CHECK_RESULT(amx_playlist_set_smoothness(&pl, 1, 5e-5f), AMX_OK);
    CHECK(amx_playlist_weight(&pl, 1, 1.5) == (float)((double)0.2f + (1.0 - (double)0.2f) * 0.25));
    /* t0 == t1: w0 at t0 (checked first), w1 after */
    CHECK_RESULT(amx_playlist_set_start_weight(&pl, 2, 0.3f, 4.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&pl, 2, 0.9f, 4.0), AMX_OK);
    CHECK(amx_playlist_weight(&pl, 2, 4.0) == 0.3f);
    CHECK(amx_playlist_weight(&pl, 2, 4.0001) == 0.9f);
    CHECK(amx_playlist_weight(&pl, 2, 3.9999) == 0.3f);
    /* constant weight */
    CHECK_RESULT(amx_playlist_set_weight(&pl, 3, 0.7f), AMX_OK);
    CHECK(amx_playlist_weight(&pl, 3, -5.0) == 0.7f && amx_playlist_weight(&pl, 3, 5.0) == 0.7f);
    CHECK(pl.slots[3].start_time == 0.0 && pl.slots[3].end_time == 0.0);
}

/* ---- invalid arguments ---- */

TEST(setters_reject_bad_arguments)
{
    fixture f;
    fixture_init(&f, 0);
    play_clip(&f, AMX_WRAP_MODE_REPEAT, 1.5f);
    amx_playlist before;
    memcpy(&before, &f.pl, sizeof before);
    const uint32_t bad = AMX_MIXER_SLOT_COUNT;
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, bad, 0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, bad, 0, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, bad, 0.0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, bad, 1.0f), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, bad, 1.0f, 0.0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, bad, 1.0f, 0.0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, bad, 1.0f), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_smoothness(&f.pl, bad, 0.5f), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, bad, AMX_WRAP_MODE_CLAMP), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, bad, 0), AMX_ERR_INDEX_RANGE);
    /* indices outside the set */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_COUNT), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, -2), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 0, 1, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 0, -2, true), AMX_ERR_INDEX_RANGE);
    /* non-finite numbers */
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, 0, (double)NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, 0, (double)INFINITY), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 0, NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 0, -INFINITY), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 0, NAN, 0.0), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 0, 1.0f, (double)NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, INFINITY, 0.0), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, 1.0f, (double)-INFINITY), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 0, NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_smoothness(&f.pl, 0, NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_set_smoothness(&f.pl, 0, 1.5f), AMX_ERR_VALUE_RANGE);
    CHECK_RESULT(amx_playlist_set_smoothness(&f.pl, 0, -0.1f), AMX_ERR_VALUE_RANGE);
    /* bad wrap modes and groups */
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 0, AMX_WRAP_MODE_COUNT), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 0, (amx_wrap_mode)-1), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 0, (int32_t)AMX_MIXER_SLOT_COUNT), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 0, -2), AMX_ERR_INVALID_ARGUMENT);
    CHECK(memcmp(&before, &f.pl, sizeof before) == 0);
    /* NULL play list */
    CHECK_RESULT(amx_playlist_set_animation(NULL, 0, 0), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_set_weight(NULL, 0, 1.0f), AMX_ERR_INVALID_ARGUMENT);
    /* the boundaries are accepted */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 7, ANIM_COUNT - 1), AMX_OK);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 7, 0, true), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 7, (int32_t)AMX_MIXER_SLOT_COUNT - 1), AMX_OK);
    CHECK_RESULT(amx_playlist_set_smoothness(&f.pl, 7, 1.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 7, -3.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 7, -0.5f), AMX_OK);
    /* without a set only -1 is a valid index */
    amx_playlist none;
    amx_playlist_init(&none, NULL);
    CHECK_RESULT(amx_playlist_set_animation(&none, 0, 0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_template(&none, 0, 0, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_set_animation(&none, 0, -1), AMX_OK);
    fixture_free(&f);
}

TEST(setup_and_transition_reject_bad_arguments)
{
    fixture f, other;
    fixture_init(&f, 0);
    fixture_init(&other, 0);
    play_clip(&f, AMX_WRAP_MODE_CLAMP, 1.0f);
    amx_playlist before;
    memcpy(&before, &f.pl, sizeof before);
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, other.mixer, 1.0), AMX_ERR_INVALID_ARGUMENT); /* other set */
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, f.mixer, (double)NAN), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, NULL, 1.0), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_setup_mixer(NULL, f.mixer, 1.0), AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(amx_mixer_slot_animation(other.mixer, 0), -1);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), -1);
    uint32_t slot = 99;
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_COUNT, 1.0, 0.5f, AMX_WRAP_MODE_CLAMP, &slot),
                 AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A0, (double)NAN, 0.5f, AMX_WRAP_MODE_CLAMP, &slot),
                 AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A0, 1.0, INFINITY, AMX_WRAP_MODE_CLAMP, &slot),
                 AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A0, 1.0, -0.5f, AMX_WRAP_MODE_CLAMP, &slot),
                 AMX_ERR_VALUE_RANGE);
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A0, 1.0, 0.5f, AMX_WRAP_MODE_COUNT, &slot),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_transition(NULL, ANIM_A0, 1.0, 0.5f, AMX_WRAP_MODE_CLAMP, &slot),
                 AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(slot, 99);
    CHECK(memcmp(&before, &f.pl, sizeof before) == 0);
    /* a play list without a set */
    amx_playlist none;
    amx_playlist_init(&none, NULL);
    CHECK_RESULT(amx_playlist_setup_mixer(&none, f.mixer, 1.0), AMX_ERR_NO_ANIMATION_SET);
    CHECK_RESULT(amx_playlist_transition(&none, 0, 1.0, 0.5f, AMX_WRAP_MODE_CLAMP, NULL), AMX_ERR_NO_ANIMATION_SET);
    /* an index made invalid behind the setters' back: that slot is emptied, the others set up */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 1, ANIM_A10), AMX_OK);
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, f.mixer, 11.0), AMX_OK);
    f.pl.slots[0].animation = ANIM_COUNT;
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, f.mixer, 11.0), AMX_ERR_INDEX_RANGE);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), -1);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 1), ANIM_A10);
    f.pl.slots[0].animation = ANIM_CLIP;
    f.pl.slots[1].weight_template = 1;
    CHECK_RESULT(amx_playlist_setup_mixer(&f.pl, f.mixer, 11.0), AMX_ERR_INDEX_RANGE);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), ANIM_CLIP);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 1), -1);
    fixture_free(&f);
    fixture_free(&other);
}

/* ---- setup_mixer ---- */

TEST(setup_mixer_sets_every_slot)
{
    fixture f;
    fixture_init(&f, 0);
    /* slot 0: clip from global 0, inverted upper template, fade 0.2 @ 1 -> 1.0 @ 3 */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_CLIP), AMX_OK);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 0, TPL_UPPER, true), AMX_OK);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 0, 0.2f, 1.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, 1.0f, 3.0), AMX_OK);
    /* slot 1: walk at 0.5 from global 1, clamped */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 1, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, 1, 1.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 1, 0.5f), AMX_OK);
    float x = frame(&f, 1.5);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), ANIM_CLIP);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 0), 2.0 + 1.5, 1e-6);
    CHECK_NEAR(amx_mixer_slot_weight(f.mixer, 0), 0.2 + 0.8 * 0.25, 1e-6);
    CHECK_NEAR(amx_mixer_channel_weight(f.mixer, 0, f.channel), 1.0 - 0.25, 1e-6);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 1), ANIM_WALK);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 1), 0.5, 0);
    CHECK_NEAR(amx_mixer_slot_weight(f.mixer, 1), 0.5, 0);
    CHECK_NEAR(amx_mixer_channel_weight(f.mixer, 1, f.channel), 1.0, 0);
    for (uint32_t s = 2; s < AMX_MIXER_SLOT_COUNT; s++)
        CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, s), -1);
    /* mixed: clip at 3.5 = 15 with b = 0.75 * 0.4, walk at 0.5 = 0.5 with b = 0.5 */
    CHECK_NEAR(x, (0.3 * 15.0 + 0.5 * 0.5) / 0.8, 1e-4);
    /* the template follows the play list: not inverted, then none */
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 0, TPL_UPPER, false), AMX_OK);
    frame(&f, 1.5);
    CHECK_NEAR(amx_mixer_channel_weight(f.mixer, 0, f.channel), 0.25, 1e-6);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 0, -1, false), AMX_OK);
    frame(&f, 1.5);
    CHECK_NEAR(amx_mixer_channel_weight(f.mixer, 0, f.channel), 1.0, 0);
    /* like the original, a channel weight set by hand on a template-less slot stays */
    CHECK_RESULT(amx_mixer_set_channel_weight(f.mixer, 0, f.channel, 0.5f), AMX_OK);
    frame(&f, 1.5);
    frame(&f, 1.6);
    CHECK_NEAR(amx_mixer_channel_weight(f.mixer, 0, f.channel), 0.5, 0);
    CHECK_RESULT(amx_mixer_set_channel_weight(f.mixer, 0, f.channel, 1.0f), AMX_OK);
    /* emptying a play list slot empties the mixer slot */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, -1), AMX_OK);
    x = frame(&f, 1.75);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), -1);
    CHECK_NEAR(x, 0.75, 1e-6); /* walk alone */
    frame(&f, 2.5);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 1), 1.0, 0); /* clamped at the end */
    /* repeat wraps the mixer time */
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 1, AMX_WRAP_MODE_REPEAT), AMX_OK);
    x = frame(&f, 3.25);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 1), 0.25, 1e-6);
    CHECK_NEAR(x, 0.25, 1e-6);
    fixture_free(&f);
}

TEST(setup_mixer_disable_empties_outside_range)
{
    fixture f;
    fixture_init(&f, 0);
    play_clip(&f, AMX_WRAP_MODE_DISABLE, 1.0f); /* plays [2, 5] during global [10, 13] */
    static const double globals[] = {9.0, 9.99, 10.0, 11.0, 13.0, 13.01, 16.0, 12.0, 5.0, 10.5};
    static const bool playing[] = {false, false, true, true, true, false, false, true, false, true};
    for (size_t i = 0; i < sizeof globals / sizeof globals[0]; i++) {
        float x = frame(&f, globals[i]);
        CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), playing[i] ? ANIM_CLIP : -1);
        CHECK_EQ_INT(f.pl.slots[0].animation, ANIM_CLIP); /* the play list keeps it */
        if (playing[i]) {
            double t = CLIP_BEGIN + (globals[i] - 10.0);
            CHECK_NEAR(amx_mixer_slot_time(f.mixer, 0), t, 1e-5);
            CHECK_NEAR(x, 10.0 * (t - CLIP_BEGIN), 1e-4);
        }
    }
    fixture_free(&f);
}

TEST(fill_rest_fades_a_lone_slot_to_rest)
{
    /* The documented way to fade a lone slot to the rest pose (x = 0). */
    fixture f;
    fixture_init(&f, AMX_MIXER_FILL_REST);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_A10), AMX_OK);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 0, 1.0f, 0.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, 0.0f, 1.0), AMX_OK);
    for (int k = 0; k <= 4; k++) {
        double t = 0.25 * (double)k, w = 1.0 - t;
        float x = frame(&f, t);
        if (k < 4)
            CHECK_NEAR(x, w * 10.0, 1e-5);
    }
    fixture_free(&f);
}

/* ---- transitions ---- */

/* Mixer weight of a slot, 0 when the mixer slot is empty. */
static double mixer_weight(const fixture *f, uint32_t s)
{
    return amx_mixer_slot_animation(f->mixer, s) >= 0 ? (double)amx_mixer_slot_weight(f->mixer, s) : 0.0;
}

TEST(cross_fade_is_monotone_and_sums_to_one)
{
    fixture f;
    fixture_init(&f, 0);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
    uint32_t in = 99;
    double prev_out = 2.0, prev_in = -1.0;
    for (int k = 0; k <= 120; k++) {
        double t = (double)k / 60.0;
        if (k == 30) {
            CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_CLIP, t, 1.0f, AMX_WRAP_MODE_CLAMP, &in), AMX_OK);
            CHECK_EQ_INT(in, 1); /* the first free slot */
            CHECK(f.pl.slots[0].release && !f.pl.slots[1].release);
        }
        frame(&f, t);
        double w_out = mixer_weight(&f, 0), w_in = k >= 30 ? mixer_weight(&f, 1) : 0.0;
        CHECK_NEAR(w_out + w_in, 1.0, 1e-6);
        CHECK(w_out <= prev_out + 1e-9 && w_in >= prev_in - 1e-9);
        if (k >= 30 && k <= 90) {
            double x = t - 0.5; /* fade progress */
            CHECK_NEAR(w_in, x, 1e-6);
            CHECK_NEAR(w_out, k < 90 ? 1.0 - x : 0.0, 1e-6);
            CHECK_NEAR(amx_mixer_slot_time(f.mixer, 1), CLIP_BEGIN + x, 1e-5); /* starts at its begin */
        }
        /* the faded-out slot is emptied once the fade is over */
        CHECK_EQ_INT(f.pl.slots[0].animation, k < 90 ? ANIM_WALK : -1);
        CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), k < 90 ? ANIM_WALK : -1);
        prev_out = w_out;
        prev_in = w_in;
    }
    CHECK_EQ_INT(f.pl.slots[1].animation, ANIM_CLIP);
    CHECK(!f.pl.slots[0].release); /* freed slots are reset */
    fixture_free(&f);
}

TEST(transition_during_transition_does_not_pop)
{
    fixture f;
    fixture_init(&f, 0);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_A0), AMX_OK);
    double w[3][121], v[121];
    uint32_t slot = 99;
    for (int k = 0; k <= 120; k++) {
        double t = (double)k / 60.0;
        if (k == 0)
            CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A10, t, 1.0f, AMX_WRAP_MODE_CLAMP, &slot), AMX_OK);
        if (k == 30) {
            CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A20, t, 1.0f, AMX_WRAP_MODE_CLAMP, &slot), AMX_OK);
            CHECK_EQ_INT(slot, 2);
        }
        v[k] = (double)frame(&f, t);
        for (uint32_t s = 0; s < 3; s++)
            w[s][k] = mixer_weight(&f, s);
        CHECK_NEAR(w[0][k] + w[1][k] + w[2][k], 1.0, 1e-6);
        /* hand values: before 0.5, A = 1 - t, B = t; after, A = B = 0.5 (1 - x), C = x */
        double x = t - 0.5;
        if (k < 30) {
            CHECK_NEAR(w[0][k], 1.0 - t, 1e-6);
            CHECK_NEAR(w[1][k], t, 1e-6);
            CHECK_NEAR(v[k], 10.0 * t, 1e-4);
        } else if (k < 90) {
            CHECK_NEAR(w[0][k], 0.5 * (1.0 - x), 1e-6);
            CHECK_NEAR(w[1][k], 0.5 * (1.0 - x), 1e-6);
            CHECK_NEAR(w[2][k], x, 1e-6);
            CHECK_NEAR(v[k], 5.0 + 15.0 * x, 1e-4);
        }
    }
    /* every weight and the mixed value move by at most one frame's change */
    double max_dv = 0.0;
    for (int k = 1; k <= 120; k++) {
        for (uint32_t s = 0; s < 3; s++)
            CHECK(fabs(w[s][k] - w[s][k - 1]) <= DT + 1e-6);
        if (k != 30)
            max_dv = fmax(max_dv, fabs(v[k] - v[k - 1]));
    }
    CHECK_NEAR(max_dv, 15.0 * DT, 1e-4);
    CHECK(fabs(v[30] - v[29]) <= fabs(v[29] - v[28]) + 1e-4);
    CHECK(fabs(v[30] - v[29]) <= max_dv + 1e-4);
    for (uint32_t s = 0; s < 3; s++)
        CHECK(fabs(w[s][30] - w[s][29]) <= DT + 1e-6);
    /* both faded-out slots are free after the end */
    CHECK_EQ_INT(f.pl.slots[0].animation, -1);
    CHECK_EQ_INT(f.pl.slots[1].animation, -1);
    CHECK_EQ_INT(f.pl.slots[2].animation, ANIM_A20);
    CHECK_NEAR(v[120], 20.0, 1e-5);
    fixture_free(&f);
}

TEST(transition_cut_and_slot_choice)
{
    fixture f;
    fixture_init(&f, 0);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_A0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_template(&f.pl, 1, TPL_UPPER, true), AMX_OK); /* stale state of a free slot */
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 1, 3.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 1, 2), AMX_OK);
    frame(&f, 1.0);
    uint32_t slot = 99;
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A10, 2.0, 0.0f, AMX_WRAP_MODE_REPEAT, &slot), AMX_OK);
    CHECK_EQ_INT(slot, 1);
    const amx_playlist_slot *in = &f.pl.slots[1];
    CHECK(in->weight_template == -1 && in->speed == 1.0f && in->sync_group == -1 && in->time_origin == 2.0);
    CHECK_EQ_INT(in->wrap, AMX_WRAP_MODE_REPEAT);
    CHECK(amx_playlist_weight(&f.pl, 1, 2.0) == 1.0f && amx_playlist_weight(&f.pl, 0, 2.0) == 0.0f);
    float x = frame(&f, 2.0);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), -1);
    CHECK_EQ_INT(f.pl.slots[0].animation, -1);
    CHECK_NEAR(amx_mixer_slot_weight(f.mixer, 1), 1.0, 0);
    CHECK_NEAR(x, 10.0, 1e-6);
    /* every slot busy: the one of lowest current weight is taken */
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        CHECK_RESULT(amx_playlist_set_animation(&f.pl, s, ANIM_A0), AMX_OK);
        CHECK_RESULT(amx_playlist_set_weight(&f.pl, s, s == 5 ? 0.05f : 0.1f * (float)(s + 1)), AMX_OK);
    }
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A20, 3.0, 0.5f, AMX_WRAP_MODE_CLAMP, &slot), AMX_OK);
    CHECK_EQ_INT(slot, 5);
    CHECK_EQ_INT(f.pl.slots[5].animation, ANIM_A20);
    CHECK_NEAR(f.pl.slots[3].start_weight, 0.4, 1e-6); /* current weight at the start */
    CHECK(f.pl.slots[3].end_weight == 0.0f && f.pl.slots[3].end_time == 3.5);
    /* at 3.5 (no setup in between) every other slot has faded to 0: the first is taken */
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A10, 3.5, 0.5f, AMX_WRAP_MODE_CLAMP, &slot), AMX_OK);
    CHECK_EQ_INT(slot, 0);
    CHECK_EQ_INT(f.pl.slots[0].animation, ANIM_A10);
    CHECK(f.pl.slots[5].release && f.pl.slots[5].start_weight == 1.0f);
    fixture_free(&f);
}

TEST(only_released_slots_are_emptied)
{
    fixture f;
    fixture_init(&f, 0);
    /* a slot faded to 0 with the setters stays (muted, the original's behaviour) */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_A10), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 0, 0.0f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 1, ANIM_A20), AMX_OK);
    CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 1, 1.0f, 0.0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 1, 0.0f, 1.0), AMX_OK);
    frame(&f, 5.0);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 0), ANIM_A10);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 1), ANIM_A20);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 0, 1.0f), AMX_OK);
    CHECK_NEAR(frame(&f, 6.0), 10.0, 1e-6); /* unmuted */
    /* taking over the weight of a released slot cancels its release */
    CHECK_RESULT(amx_playlist_transition(&f.pl, ANIM_A0, 7.0, 1.0f, AMX_WRAP_MODE_CLAMP, NULL), AMX_OK);
    CHECK(f.pl.slots[0].release && f.pl.slots[1].release);
    CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, 0.5f, 8.0), AMX_OK);
    CHECK(!f.pl.slots[0].release);
    frame(&f, 9.0);
    CHECK_EQ_INT(f.pl.slots[0].animation, ANIM_A10);
    CHECK_EQ_INT(f.pl.slots[1].animation, -1);
    fixture_free(&f);
}

/* ---- sync groups ---- */

/* Normalised phase of a mixer slot playing [begin, begin + length]. */
static double slot_phase(const fixture *f, uint32_t s, double begin, double length)
{
    return ((double)amx_mixer_slot_time(f->mixer, s) - begin) / length;
}

/* Hand weights of the second half: walk 0.25 -> 1, run 0.75 -> 0 over [ta, ta + 5]. */
static void hand_sync_weights(double t, double ta, double *walk, double *run)
{
    *walk = hand_weight(ta, ta + 5.0, t, (double)0.25f, 1.0, 0.0);
    *run = hand_weight(ta, ta + 5.0, t, (double)0.75f, 0.0, 0.0);
}

TEST(sync_group_walk_and_run_keep_equal_phases)
{
    fixture f;
    fixture_init(&f, 0);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 0, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 1, ANIM_RUN), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 0, 0.25f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 1, 0.75f), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 0, 4), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 1, 4), AMX_OK);
    const double ta = 500.0 / 60.0; /* the weights start changing at frame 500 */
    double phase = 0.0, prev = 0.0, worst_equal = 0.0, worst_hand = 0.0, worst_step = 0.0;
    for (int k = 0; k < 1000; k++) {
        double t = (double)k / 60.0;
        if (k == 500) {
            CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 0, 0.25f, ta), AMX_OK);
            CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 0, 1.0f, ta + 5.0), AMX_OK);
            CHECK_RESULT(amx_playlist_set_start_weight(&f.pl, 1, 0.75f, ta), AMX_OK);
            CHECK_RESULT(amx_playlist_set_end_weight(&f.pl, 1, 0.0f, ta + 5.0), AMX_OK);
        }
        /* hand phase: p += dt / L(t), L = sum(w L_i) / sum(w) over w > 0 */
        if (k > 0) {
            double ww = 0.25, wr = 0.75;
            if (k >= 500)
                hand_sync_weights(t, ta, &ww, &wr);
            double cycle = wr > 0.0 ? (ww * 1.0 + wr * 0.7) / (ww + wr) : 1.0;
            phase += DT / cycle;
            phase -= floor(phase);
        }
        frame(&f, t);
        double p_walk = slot_phase(&f, 0, 0.0, 1.0), p_run = slot_phase(&f, 1, 0.5, 0.7);
        worst_equal = fmax(worst_equal, phase_distance(p_walk, p_run));
        worst_hand = fmax(worst_hand, phase_distance(p_walk, phase));
        if (k > 0 && k < 500) /* blended cycle 0.25 * 1.0 + 0.75 * 0.7 = 0.775 s */
            worst_step = fmax(worst_step, phase_distance(p_walk - prev, DT / 0.775));
        prev = p_walk;
    }
    CHECK_MSG(worst_equal < 2e-6, "phases differ by %g", worst_equal);
    CHECK_MSG(worst_hand < 1e-5, "phase off the hand integration by %g", worst_hand);
    CHECK_MSG(worst_step < 2e-6, "phase step off dt / 0.775 by %g", worst_step);
    CHECK(phase_distance(f.pl.group_phase[4], phase) < 1e-5);
    fixture_free(&f);
}

TEST(sync_group_start_speed_and_zero_length)
{
    fixture f;
    fixture_init(&f, 0);
    /* the phase starts from the first slot's own time: walk offset 0.3 at global 0 */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 2, ANIM_WALK), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, 2, -2.3), AMX_OK);
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 2, 2.0f), AMX_OK); /* the group's speed */
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 5, ANIM_RUN), AMX_OK);
    CHECK_RESULT(amx_playlist_set_time_origin(&f.pl, 5, 100.0), AMX_OK); /* ignored in a group */
    CHECK_RESULT(amx_playlist_set_speed(&f.pl, 5, 0.1f), AMX_OK);        /* ignored: not first */
    CHECK_RESULT(amx_playlist_set_wrap_mode(&f.pl, 5, AMX_WRAP_MODE_DISABLE), AMX_OK);
    CHECK_RESULT(amx_playlist_set_animation(&f.pl, 6, ANIM_STILL), AMX_OK);
    CHECK_RESULT(amx_playlist_set_weight(&f.pl, 6, 0.0f), AMX_OK); /* weight 0: not in L */
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 2, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 5, 0), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 6, 0), AMX_OK);
    frame(&f, 0.0);
    double p = hand_repeat(0.0, 1.0, 2.0 * 2.3); /* 4.6 mod 1 = 0.6 */
    CHECK_NEAR(f.pl.group_phase[0], p, 1e-6); /* float lengths */
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 2), p, 1e-6);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 5), 0.5 + p * 0.7, 1e-6);
    CHECK_EQ_INT(amx_mixer_slot_animation(f.mixer, 5), ANIM_RUN); /* DISABLE never empties a synced slot */
    CHECK(amx_mixer_slot_time(f.mixer, 6) == 2.0f);                /* zero length: its begin */
    /* L = (1 * 1.0 + 1 * 0.7) / 2 = 0.85 (the still slot has weight 0); speed 2 */
    frame(&f, 0.1);
    p = hand_repeat(0.0, 1.0, p + 0.1 * 2.0 / 0.85);
    CHECK_NEAR(f.pl.group_phase[0], p, 1e-6); /* float lengths */
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 2), p, 1e-6);
    CHECK_NEAR(amx_mixer_slot_time(f.mixer, 5), 0.5 + p * 0.7, 1e-6);
    CHECK(amx_mixer_slot_time(f.mixer, 6) == 2.0f);
    /* all weights 0: the plain mean (1.0 + 0.7 + 0) / 3 */
    for (uint32_t s = 2; s <= 5; s++)
        CHECK_RESULT(amx_playlist_set_weight(&f.pl, s, 0.0f), AMX_OK);
    frame(&f, 0.2);
    p = hand_repeat(0.0, 1.0, p + 0.1 * 2.0 / (1.7 / 3.0));
    CHECK_NEAR(f.pl.group_phase[0], p, 1e-6); /* float lengths */
    /* a group only of zero-length animations stays at its begin, phase frozen */
    for (uint32_t s = 2; s <= 5; s++)
        CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, s, -1), AMX_OK);
    double phase_frozen = f.pl.group_phase[0];
    frame(&f, 0.3);
    CHECK(amx_mixer_slot_time(f.mixer, 6) == 2.0f);
    CHECK(f.pl.group_phase[0] == phase_frozen);
    /* a group without slots stops; it restarts from its first slot's time */
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 6, -1), AMX_OK);
    frame(&f, 0.4);
    CHECK(f.pl.group_phase[0] == -1.0);
    CHECK_RESULT(amx_playlist_set_sync_group(&f.pl, 2, 0), AMX_OK);
    frame(&f, 0.5);
    CHECK_NEAR(f.pl.group_phase[0], hand_repeat(0.0, 1.0, 2.0 * 2.8), 1e-9);
    fixture_free(&f);
}

/* ---- manager ---- */

typedef struct pair_fixture {
    amx_mixer *mixer;
    amx_value x;
    uint32_t channel;
    amx_playlist pl;
} pair_fixture;

static void pair_init(pair_fixture *p, const amx_animation_set *set, const amx_allocator *allocator, int32_t anim)
{
    p->mixer = make_mixer(set, 0, allocator, &p->x, &p->channel);
    amx_playlist_init(&p->pl, set);
    CHECK_RESULT(amx_playlist_set_animation(&p->pl, 0, anim), AMX_OK);
    CHECK_RESULT(amx_playlist_set_wrap_mode(&p->pl, 0, AMX_WRAP_MODE_REPEAT), AMX_OK);
}

TEST(manager_add_rebind_remove_animate)
{
    amx_animation_set *set = make_set();
    amx_test_allocator ma, xa;
    amx_test_allocator_init(&ma, 0);
    amx_test_allocator_init(&xa, 0);
    pair_fixture p[3];
    for (int i = 0; i < 3; i++)
        pair_init(&p[i], set, &xa.allocator, ANIM_WALK);
    amx_playlist_manager *mgr = NULL;
    CHECK_RESULT(amx_playlist_manager_create(&ma.allocator, &mgr), AMX_OK);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 0);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[0].pl, p[0].mixer), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[1].pl, p[1].mixer), AMX_OK);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 2);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 0.25, AMX_EVAL_ALL), AMX_OK);
    CHECK_NEAR(p[0].x.as.f, 0.25, 1e-6);
    CHECK_NEAR(p[1].x.as.f, 0.25, 1e-6);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 0.5, AMX_EVAL_GLOBAL), AMX_OK);
    CHECK_NEAR(p[0].x.as.f, 0.5, 1e-6);
    CHECK_NEAR(p[1].x.as.f, 0.5, 1e-6);
    /* setup only: the mixers are set, the values unchanged */
    CHECK_RESULT(amx_playlist_manager_setup(mgr, 0.625), AMX_OK);
    CHECK_NEAR(amx_mixer_slot_time(p[0].mixer, 0), 0.625, 1e-6);
    CHECK_NEAR(p[0].x.as.f, 0.5, 1e-6);
    /* rebinding play list 0 to mixer 2 */
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[0].pl, p[2].mixer), AMX_OK);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 2);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 0.75, AMX_EVAL_ALL), AMX_OK);
    CHECK_NEAR(p[2].x.as.f, 0.75, 1e-6);
    CHECK_NEAR(p[1].x.as.f, 0.75, 1e-6);
    CHECK_NEAR(p[0].x.as.f, 0.5, 1e-6); /* no longer driven */
    /* remove */
    CHECK_RESULT(amx_playlist_manager_remove(mgr, &p[1].pl), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_remove(mgr, &p[1].pl), AMX_ERR_NOT_FOUND);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 1);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 0.875, AMX_EVAL_ALL), AMX_OK);
    CHECK_NEAR(p[2].x.as.f, 0.875, 1e-6);
    CHECK_NEAR(p[1].x.as.f, 0.75, 1e-6);
    /* bad arguments */
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 1.0, 4u), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, (double)NAN, AMX_EVAL_ALL), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_manager_setup(mgr, (double)INFINITY), AMX_ERR_NON_FINITE);
    CHECK_RESULT(amx_playlist_manager_add(mgr, NULL, p[0].mixer), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[1].pl, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_manager_remove(NULL, &p[1].pl), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_manager_animate(NULL, 1.0, AMX_EVAL_ALL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 1);
    CHECK_NEAR(p[2].x.as.f, 0.875, 1e-6);
    CHECK_EQ_INT(amx_playlist_manager_count(NULL), 0);
    amx_allocator half = {ma.allocator.alloc, NULL, NULL};
    amx_playlist_manager *bad = NULL;
    CHECK_RESULT(amx_playlist_manager_create(&half, &bad), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_playlist_manager_create(NULL, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK(bad == NULL);
    amx_playlist_manager_free(mgr);
    amx_playlist_manager_free(NULL);
    CHECK_EQ_INT(ma.live_blocks, 0);
    for (int i = 0; i < 3; i++)
        amx_mixer_free(p[i].mixer);
    CHECK_EQ_INT(xa.live_blocks, 0);
    amx_animation_set_free(set);
}

TEST(manager_a_failing_pair_does_not_stop_the_others)
{
    amx_animation_set *set = make_set(), *other_set = make_set();
    pair_fixture good, wrong;
    pair_init(&good, set, NULL, ANIM_WALK);
    pair_init(&wrong, set, NULL, ANIM_WALK);
    amx_mixer_free(wrong.mixer);
    wrong.mixer = make_mixer(other_set, 0, NULL, &wrong.x, &wrong.channel); /* not the play list's set */
    amx_playlist_manager *mgr = NULL;
    CHECK_RESULT(amx_playlist_manager_create(NULL, &mgr), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &wrong.pl, wrong.mixer), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_add(mgr, &good.pl, good.mixer), AMX_OK);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 0.5, AMX_EVAL_ALL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_NEAR(good.x.as.f, 0.5, 1e-6);
    CHECK_EQ_INT(amx_mixer_slot_animation(wrong.mixer, 0), -1);
    CHECK_RESULT(amx_playlist_manager_setup(mgr, 0.5), AMX_ERR_INVALID_ARGUMENT);
    amx_playlist_manager_free(mgr);
    amx_mixer_free(good.mixer);
    amx_mixer_free(wrong.mixer);
    amx_animation_set_free(set);
    amx_animation_set_free(other_set);
}

TEST(manager_allocates_only_when_adding)
{
    amx_animation_set *set = make_set();
    amx_test_allocator ma, xa;
    amx_test_allocator_init(&ma, 0);
    amx_test_allocator_init(&xa, 0);
    enum { PAIRS = 9 };
    pair_fixture p[PAIRS];
    for (int i = 0; i < PAIRS; i++)
        pair_init(&p[i], set, &xa.allocator, i % 2 ? ANIM_WALK : ANIM_CLIP);
    amx_playlist_manager *mgr = NULL;
    /* creation failure */
    ma.fail_at = 1;
    CHECK_RESULT(amx_playlist_manager_create(&ma.allocator, &mgr), AMX_ERR_OUT_OF_MEMORY);
    CHECK(mgr == NULL);
    ma.fail_at = 0;
    CHECK_RESULT(amx_playlist_manager_create(&ma.allocator, &mgr), AMX_OK);
    /* the first add allocates; a failure leaves the manager empty */
    ma.fail_at = ma.attempts + 1;
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[0].pl, p[0].mixer), AMX_ERR_OUT_OF_MEMORY);
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), 0);
    CHECK_RESULT(amx_playlist_manager_animate(mgr, 1.0, AMX_EVAL_ALL), AMX_OK);
    CHECK_NEAR(p[0].x.as.f, 0.0, 0); /* the rest value set at registration, untouched */
    ma.fail_at = 0;
    const int added = PAIRS - 1; /* capacity 4, then 8: the 9th add must grow */
    for (int i = 0; i < added; i++)
        CHECK_RESULT(amx_playlist_manager_add(mgr, &p[i].pl, p[i].mixer), AMX_OK);
    /* growing past the capacity fails cleanly: count and pairs unchanged */
    long blocks = ma.live_blocks;
    ma.fail_at = ma.attempts + 1;
    CHECK_RESULT(amx_playlist_manager_add(mgr, &p[PAIRS - 1].pl, p[PAIRS - 1].mixer), AMX_ERR_OUT_OF_MEMORY);
    ma.fail_at = 0;
    CHECK_EQ_INT(amx_playlist_manager_count(mgr), added);
    CHECK_EQ_INT(ma.live_blocks, blocks);
    /* animate: every pair evaluated, no allocation anywhere */
    long manager_attempts = ma.attempts, mixer_attempts = xa.attempts;
    for (int k = 0; k < 1000; k++)
        CHECK_RESULT(amx_playlist_manager_animate(mgr, 10.0 + (double)k / 60.0, AMX_EVAL_ALL), AMX_OK);
    CHECK_EQ_INT(ma.attempts, manager_attempts);
    CHECK_EQ_INT(xa.attempts, mixer_attempts);
    double t = 10.0 + 999.0 / 60.0;
    for (int i = 0; i < added; i++) {
        double expected = i % 2 ? hand_repeat(0.0, 1.0, t) : 10.0 * (hand_repeat(2.0, 5.0, t) - 2.0);
        CHECK_NEAR(p[i].x.as.f, expected, 1e-4);
    }
    CHECK_NEAR(p[PAIRS - 1].x.as.f, 0.0, 0); /* never added */
    /* re-adding (rebinding) never allocates */
    for (int i = 0; i < added; i++)
        CHECK_RESULT(amx_playlist_manager_add(mgr, &p[i].pl, p[i].mixer), AMX_OK);
    CHECK_EQ_INT(ma.attempts, manager_attempts);
    amx_playlist_manager_free(mgr);
    CHECK_EQ_INT(ma.live_blocks, 0);
    for (int i = 0; i < PAIRS; i++)
        amx_mixer_free(p[i].mixer);
    CHECK_EQ_INT(xa.live_blocks, 0);
    amx_animation_set_free(set);
}

TEST_MAIN(TEST_ENTRY(init_defaults), TEST_ENTRY(clear_resets_everything), TEST_ENTRY(local_time_clamp),
          TEST_ENTRY(local_time_repeat), TEST_ENTRY(local_time_disable_and_zero_length),
          TEST_ENTRY(weight_function), TEST_ENTRY(setters_reject_bad_arguments),
          TEST_ENTRY(setup_and_transition_reject_bad_arguments), TEST_ENTRY(setup_mixer_sets_every_slot),
          TEST_ENTRY(setup_mixer_disable_empties_outside_range), TEST_ENTRY(fill_rest_fades_a_lone_slot_to_rest),
          TEST_ENTRY(cross_fade_is_monotone_and_sums_to_one),
          TEST_ENTRY(transition_during_transition_does_not_pop), TEST_ENTRY(transition_cut_and_slot_choice),
          TEST_ENTRY(only_released_slots_are_emptied), TEST_ENTRY(sync_group_walk_and_run_keep_equal_phases),
          TEST_ENTRY(sync_group_start_speed_and_zero_length), TEST_ENTRY(manager_add_rebind_remove_animate),
          TEST_ENTRY(manager_a_failing_pair_does_not_stop_the_others),
          TEST_ENTRY(manager_allocates_only_when_adding))
