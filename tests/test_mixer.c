/* Channel mixer: channels, slots, weights, templates, used-channel lists and
 * the blend of every type. Expected values are hand formulas (weighted means,
 * slerp chains computed here in double), never the mixer's own output. */
#include <string.h>

#include "anim_fixtures.h"
#include "harness.h"

/* ---- helpers ---- */

static amx_mixer *make_mixer(const amx_animation_set *set, amx_quat_blend mode, uint32_t flags)
{
    amx_mixer_desc d = {set, mode, flags};
    amx_mixer *mixer = NULL;
    fixture_must(amx_mixer_create(&d, NULL, &mixer), "mixer");
    return mixer;
}

/* Adds a global channel without owner; returns its id (aborts on failure). */
static uint32_t add_value(amx_mixer *mixer, const char *name, amx_value *value, const amx_track *rest)
{
    amx_channel_desc d = {NULL, name, value, rest, NULL, 0, false, AMX_DELTA_OP_AUTO};
    uint32_t id = 0;
    fixture_must(amx_mixer_add_channel(mixer, &d, &id), name);
    return id;
}

/* An animatable of up to 4 values, all zero floats by default unless set. */
typedef struct toy {
    amx_animatable a;
    amx_value values[4];
    const char *names[4];
    const amx_track *defaults[4];
    uint32_t flags[1];
} toy;

static void toy_init(toy *t, uint32_t count, const char *const *names, const amx_track *const *defaults)
{
    amx_animatable_desc d = {t->values, t->names, t->defaults, count, 0, t->flags, 1};
    for (uint32_t i = 0; i < count; i++) {
        t->names[i] = names[i];
        t->defaults[i] = defaults[i];
        t->values[i].type = amx_track_get_type(defaults[i]);
    }
    fixture_must(amx_animatable_init(&t->a, &d, NULL), "animatable");
}

/* Adds value i of the toy as a channel. */
static uint32_t add_toy_value(amx_mixer *mixer, toy *t, uint32_t i, bool detail)
{
    amx_channel_desc d = {NULL, t->names[i], &t->values[i], t->defaults[i], &t->a, i, detail, AMX_DELTA_OP_AUTO};
    uint32_t id = 0;
    fixture_must(amx_mixer_add_channel(mixer, &d, &id), t->names[i]);
    return id;
}

static void set_slot(amx_mixer *mixer, uint32_t slot, uint32_t anim, float time, float weight)
{
    fixture_must(amx_mixer_set_slot_animation(mixer, slot, anim), "slot animation");
    fixture_must(amx_mixer_set_slot_time(mixer, slot, time), "slot time");
    fixture_must(amx_mixer_set_slot_weight(mixer, slot, weight), "slot weight");
}

/* |dot| of two quaternions: 1 when they are the same rotation. */
typedef struct dquat {
    double x, y, z, w;
} dquat;

static dquat dq(amx_quat q) { return (dquat){(double)q.x, (double)q.y, (double)q.z, (double)q.w}; }

static double dq_dot(dquat a, dquat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

static double quat_same(amx_quat a, amx_quat b) { return fabs(dq_dot(dq(a), dq(b))); }

/* Reference slerp in double along the shortest arc: a at t = 0, b at t = 1. */
static dquat ref_slerp(dquat a, dquat b, double t)
{
    double c = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
    if (c < 0.0) {
        b = (dquat){-b.x, -b.y, -b.z, -b.w};
        c = -c;
    }
    double wa = 1.0 - t, wb = t;
    if (c < 0.9999999) {
        double angle = acos(c), s = sin(angle);
        wa = sin((1.0 - t) * angle) / s;
        wb = sin(t * angle) / s;
    }
    dquat r = {wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w};
    double n = sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
    return (dquat){r.x / n, r.y / n, r.z / n, r.w / n};
}

static void check_quat_near(amx_quat got, dquat want, double eps)
{
    dquat g = dq(got);
    double sign = dq_dot(g, want) < 0.0 ? -1.0 : 1.0; /* q and -q are one rotation */
    CHECK_NEAR(g.x, sign * want.x, eps);
    CHECK_NEAR(g.y, sign * want.y, eps);
    CHECK_NEAR(g.z, sign * want.z, eps);
    CHECK_NEAR(g.w, sign * want.w, eps);
}

/* Set of `count` one-track animations "a0", "a1", ... all animating `channel`. */
static amx_animation_set *set_of_constants(const char *channel, uint32_t count, const amx_value *values)
{
    amx_animation *anims[8];
    char names[8][16];
    for (uint32_t i = 0; i < count; i++) {
        snprintf(names[i], sizeof names[i], "a%u", i);
        anims[i] = fx_animation1(names[i], channel, fx_constant(values[i]));
    }
    return fx_set(count, anims, 0, NULL);
}

/* ---- channels ---- */

TEST(add_channel_unknown_name_adds_nothing)
{
    amx_animation_set *set = set_of_constants("f", 1, (amx_value[]){amx_value_float(1.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value v = amx_value_float(99.0f), wrong = amx_value_vec3(amx_vec3_make(0.0f, 0.0f, 0.0f));
    uint32_t id = 1234;
    amx_channel_desc d = {NULL, "g", &v, amx_track_default_zero_float(), NULL, 0, false, AMX_DELTA_OP_AUTO};
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_NOT_FOUND);
    d.prefix = "x";
    d.name = "f";
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_NOT_FOUND);
    d.prefix = NULL;
    d.value = &wrong; /* float channel, vec3 value */
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_TYPE_MISMATCH);
    d.value = &v;
    d.default_track = amx_track_default_zero_vec3();
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_TYPE_MISMATCH);
    d.default_track = NULL;
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_INVALID_ARGUMENT);
    d.default_track = amx_track_default_zero_float();
    d.value = NULL;
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_INVALID_ARGUMENT);
    CHECK_EQ_INT(id, 1234);
    CHECK_NEAR(v.as.f, 99.0, 0.0);
    CHECK(!amx_mixer_has_channel(mixer, 0));
    /* the same name with an empty prefix is the channel */
    d.value = &v;
    d.prefix = "";
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_OK);
    CHECK_EQ_INT(id, 0);
    CHECK(amx_mixer_has_channel(mixer, 0));
    amx_mixer_free(mixer);

    /* a mixer without a set refuses channels and slots */
    mixer = make_mixer(NULL, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    CHECK_RESULT(amx_mixer_add_channel(mixer, &d, &id), AMX_ERR_NO_ANIMATION_SET);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_ERR_NO_ANIMATION_SET);
    CHECK_RESULT(amx_mixer_apply_template(mixer, 0, 0, false), AMX_ERR_NO_ANIMATION_SET);
    amx_mixer_eval(mixer, AMX_EVAL_ALL); /* harmless */
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST(add_channel_applies_default_and_touches)
{
    amx_animation_set *set = set_of_constants("f", 1, (amx_value[]){amx_value_float(1.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_track *rest = fx_default(amx_value_float(5.0f));
    const char *names[2] = {"f", "f"};
    const amx_track *defaults[2] = {rest, rest};
    toy t;
    toy_init(&t, 2, names, defaults);
    t.values[0].as.f = 99.0f;
    amx_animatable_clear_flags(&t.a);
    uint32_t id = add_toy_value(mixer, &t, 0, false);
    CHECK_NEAR(t.values[0].as.f, 5.0, 0.0);
    CHECK(amx_animatable_is_touched(&t.a, 0));
    CHECK(!amx_animatable_is_touched(&t.a, 1));
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 3, id, 0.25f), AMX_OK);

    /* the same name again replaces the channel: weights back to 1, old value left as it was */
    t.values[0].as.f = 42.0f;
    t.values[1].as.f = 77.0f;
    CHECK_EQ_INT(add_toy_value(mixer, &t, 1, false), id);
    CHECK_NEAR(t.values[1].as.f, 5.0, 0.0);
    CHECK(amx_animatable_is_touched(&t.a, 1));
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 3, id), 1.0, 0.0);
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[1].as.f, 1.0, 0.0);
    CHECK_NEAR(t.values[0].as.f, 42.0, 0.0);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(rest);
}

TEST(remove_and_reset_channels_keep_values)
{
    amx_animation_set *set = set_of_constants("f", 2, (amx_value[]){amx_value_float(1.0f), amx_value_float(3.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value v = amx_value_float(0.0f);
    uint32_t id = add_value(mixer, "f", &v, amx_track_default_zero_float());
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(v.as.f, 1.0, 0.0);
    CHECK_RESULT(amx_mixer_remove_channel(mixer, id), AMX_OK);
    CHECK_RESULT(amx_mixer_remove_channel(mixer, id), AMX_ERR_NOT_FOUND);
    CHECK(!amx_mixer_has_channel(mixer, id));
    set_slot(mixer, 0, 1, 0.0f, 1.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(v.as.f, 1.0, 0.0); /* no longer driven, not reset */
    const uint32_t *used;
    size_t count;
    amx_mixer_used_channels(mixer, AMX_EVAL_GLOBAL, &used, &count);
    CHECK_EQ_INT(count, 0);

    add_value(mixer, "f", &v, amx_track_default_zero_float());
    CHECK_NEAR(v.as.f, 0.0, 0.0);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(v.as.f, 3.0, 0.0);
    amx_mixer_reset_channels(mixer);
    CHECK(!amx_mixer_has_channel(mixer, id));
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(v.as.f, 3.0, 0.0);

    /* selecting a set drops the channels and empties the slots */
    add_value(mixer, "f", &v, amx_track_default_zero_float());
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, set), AMX_OK);
    CHECK(!amx_mixer_has_channel(mixer, id));
    CHECK_EQ_INT(amx_mixer_slot_animation(mixer, 0), -1);
    CHECK(amx_mixer_animation_set(mixer) == set);
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, NULL), AMX_OK);
    CHECK(amx_mixer_animation_set(mixer) == NULL);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

/* ---- blending ---- */

TEST(single_slot_gives_track_value_whatever_weight)
{
    amx_animation *anim = fx_animation1("walk", "f", fx_linear_float(0.0f, 0.0f, 1.0f, 10.0f, false));
    amx_animation_set *set = fx_set(1, &anim, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value v = amx_value_float(0.0f);
    uint32_t id = add_value(mixer, "f", &v, amx_track_default_zero_float());
    float weights[3] = {0.1f, 1.0f, 5.0f};
    for (int i = 0; i < 3; i++) {
        set_slot(mixer, 0, 0, 0.25f, weights[i]);
        v.as.f = -1.0f;
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        CHECK_NEAR(v.as.f, 2.5, 1e-6);
    }
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 0, id, 0.2f), AMX_OK);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(v.as.f, 2.5, 1e-6);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);

    /* a lone quaternion is written bit for bit, in both modes, whatever its weight */
    amx_quat q = amx_quat_from_angle_axis(amx_vec3_make(1.0f, 2.0f, 3.0f), 0.7f);
    amx_track *qt = fx_constant(amx_value_quat(q));
    amx_value want;
    CHECK_RESULT(amx_track_eval(qt, 0.0f, NULL, &want), AMX_OK);
    anim = fx_animation1("turn", "q", qt);
    set = fx_set(1, &anim, 0, NULL);
    for (int mode = 0; mode < 2; mode++) {
        mixer = make_mixer(set, (amx_quat_blend)mode, 0);
        amx_value got = amx_value_quat(amx_quat_identity());
        add_value(mixer, "q", &got, amx_track_default_identity_quat());
        set_slot(mixer, 0, 0, 0.0f, 0.3f);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        CHECK(amx_value_equal(&got, &want));
        amx_mixer_free(mixer);
    }
    amx_animation_set_free(set);
}

TEST(seed_three_slot_example_linear_types)
{
    /* dest = v0; blend(v1, f0/(f0+f1)); blend(v2, (f0+f1)/(f0+f1+f2)) = sum(f v) / sum(f) */
    const char *names[4] = {"c", "f", "i", "v"};
    float fv[3] = {1.0f, 4.0f, -2.0f};
    amx_vec3 vv[3] = {{1.0f, 0.0f, 2.0f}, {0.0f, 3.0f, 2.0f}, {-1.0f, 1.0f, 2.0f}};
    int32_t iv[3] = {10, 20, 40};
    amx_rgba cv[3] = {{10, 100, 0, 255}, {20, 200, 255, 0}, {0, 0, 0, 0}};
    amx_animation *anims[3];
    for (int k = 0; k < 3; k++) {
        amx_track *tracks[4] = {fx_constant(amx_value_rgba(cv[k])), fx_const_float(fv[k]),
                                fx_constant(amx_value_int(iv[k])), fx_constant(amx_value_vec3(vv[k]))};
        char name[4] = {'a', (char)('0' + k), 0, 0};
        anims[k] = fx_animation(name, 4, names, tracks);
    }
    amx_animation_set *set = fx_set(3, anims, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f), v = amx_value_vec3(amx_vec3_make(0.0f, 0.0f, 0.0f));
    amx_value i = amx_value_int(0), c = amx_value_rgba((amx_rgba){0, 0, 0, 0});
    amx_track *int_rest = fx_default(amx_value_int(0)), *rgba_rest = fx_default(amx_value_rgba(c.as.c));
    uint32_t fid = add_value(mixer, "f", &f, amx_track_default_zero_float());
    add_value(mixer, "v", &v, amx_track_default_zero_vec3());
    add_value(mixer, "i", &i, int_rest);
    uint32_t cid = add_value(mixer, "c", &c, rgba_rest);

    float w[3] = {0.2f, 0.5f, 1.3f};
    for (uint32_t k = 0; k < 3; k++)
        set_slot(mixer, k, k, 0.0f, w[k]);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    double sum = 0.2 + 0.5 + 1.3;
    CHECK_NEAR(f.as.f, (0.2 * 1.0 + 0.5 * 4.0 + 1.3 * -2.0) / sum, 1e-6);
    CHECK_NEAR(v.as.v3.x, (0.2 * 1.0 + 0.0 + 1.3 * -1.0) / sum, 1e-6);
    CHECK_NEAR(v.as.v3.y, (0.0 + 0.5 * 3.0 + 1.3 * 1.0) / sum, 1e-6);
    CHECK_NEAR(v.as.v3.z, 2.0, 1e-6);

    /* channel weights multiply the slot weights: slot 1 at half weight for f */
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 1, fid, 0.5f), AMX_OK);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, (0.2 * 1.0 + 0.25 * 4.0 + 1.3 * -2.0) / (0.2 + 0.25 + 1.3), 1e-6);

    /* int and rgba, weights 1, 1 (and 2 on slot 2 for int): 10,20 -> 15; 15,40 at 2/4 -> 27.5 -> 27 */
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    set_slot(mixer, 1, 1, 0.0f, 1.0f);
    set_slot(mixer, 2, 2, 0.0f, 2.0f);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, cid, 0.0f), AMX_OK); /* rgba: slots 0 and 1 only */
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_EQ_INT(i.as.i, 27);
    /* rgba at f = 1/2: c = 128, channel = (src * 128 + dst * 128) >> 8 */
    CHECK_EQ_INT(c.as.c.r, (20 * 128 + 10 * 128) >> 8);
    CHECK_EQ_INT(c.as.c.g, (200 * 128 + 100 * 128) >> 8);
    CHECK_EQ_INT(c.as.c.b, (255 * 128 + 0 * 128) >> 8);
    CHECK_EQ_INT(c.as.c.a, (0 * 128 + 255 * 128) >> 8);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(int_rest);
    amx_track_free(rgba_rest);
}

TEST(reset_slots_resets_everything)
{
    amx_animation *anims[2] = {fx_animation1("a", "x", fx_linear_float(0.0f, 0.0f, 1.0f, 10.0f, false)),
                               fx_animation1("b", "x", fx_linear_float(0.0f, 5.0f, 1.0f, 5.0f, false))};
    amx_animation_set *set = fx_set(2, anims, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value x = amx_value_float(0.0f);
    amx_track *rest = fx_default(amx_value_float(-1.0f));
    uint32_t channel = add_value(mixer, "x", &x, rest);
    for (uint32_t s = 0; s < 2; s++) {
        CHECK_RESULT(amx_mixer_set_slot_animation(mixer, s, s), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, s, 0.75f), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_weight(mixer, s, 0.25f), AMX_OK);
        CHECK_RESULT(amx_mixer_set_channel_weight(mixer, s, channel, 0.5f), AMX_OK);
    }
    CHECK_RESULT(amx_mixer_set_slot_additive(mixer, 1, true), AMX_OK);
    amx_mixer_reset_slots(mixer);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        CHECK_EQ_INT(amx_mixer_slot_animation(mixer, s), -1);
        CHECK(amx_mixer_slot_time(mixer, s) == 0.0f && amx_mixer_slot_weight(mixer, s) == 1.0f);
        CHECK(!amx_mixer_slot_additive(mixer, s) && amx_mixer_channel_weight(mixer, s, channel) == 1.0f);
        CHECK_EQ_INT(amx_mixer_slot_template(mixer, s, NULL), -1);
    }
    /* As a new mixer: animation a alone at its time 0 gives x = 0, at 1 gives 10. */
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 0), AMX_OK);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK(x.as.f == 0.0f);
    CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, 1.0f), AMX_OK);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK(x.as.f == 10.0f);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(rest);
}

TEST(bool_and_string_winner_rule)
{
    /* the new value wins iff its weight exceeds the sum of the earlier ones */
    const char *names[2] = {"b", "s"};
    bool bv[3] = {false, true, false};
    const char *sv[3] = {"one", "two", "three"};
    amx_animation *anims[3];
    for (int k = 0; k < 3; k++) {
        amx_track *tracks[2] = {fx_constant(amx_value_bool(bv[k])), fx_constant(amx_value_string(sv[k]))};
        char name[3] = {'a', (char)('0' + k), 0};
        anims[k] = fx_animation(name, 2, names, tracks);
    }
    amx_animation_set *set = fx_set(3, anims, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_track *brest = fx_default(amx_value_bool(false)), *srest = fx_default(amx_value_string("rest"));
    amx_value b = amx_value_bool(false), s = amx_value_string("");
    add_value(mixer, "b", &b, brest);
    add_value(mixer, "s", &s, srest);
    CHECK(strcmp(s.as.s, "rest") == 0);

    float cases[4][3] = {{1.0f, 1.5f, 2.0f}, {1.0f, 1.0f, 0.0f}, {1.0f, 1.001f, 0.0f}, {1.0f, 0.5f, 1.6f}};
    int winners[4] = {1, 0, 1, 2};
    for (int c = 0; c < 4; c++) {
        amx_mixer_reset_slots(mixer);
        for (uint32_t k = 0; k < 3; k++)
            if (cases[c][k] > 0.0f)
                set_slot(mixer, k, k, 0.0f, cases[c][k]);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        CHECK_MSG(b.as.b == bv[winners[c]], "case %d: bool", c);
        CHECK_MSG(strcmp(s.as.s, sv[winners[c]]) == 0, "case %d: string %s", c, s.as.s);
    }
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(brest);
    amx_track_free(srest);
}

/* Blends constant quaternions qs[k] in slots slots[k] with weights w[k]. */
static amx_quat blend_quats(amx_quat_blend mode, uint32_t count, const amx_quat *qs, const uint32_t *slots,
                            const float *w)
{
    amx_value values[8];
    for (uint32_t k = 0; k < count; k++)
        values[k] = amx_value_quat(qs[k]);
    amx_animation_set *set = set_of_constants("q", count, values);
    amx_mixer *mixer = make_mixer(set, mode, 0);
    amx_value q = amx_value_quat(amx_quat_identity());
    add_value(mixer, "q", &q, amx_track_default_identity_quat());
    for (uint32_t k = 0; k < count; k++)
        set_slot(mixer, slots[k], k, 0.0f, w[k]);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    return q.as.q;
}

TEST(quat_weighted_sum_is_normalised_mean_and_order_independent)
{
    /* about one axis: angle = 2 atan2(sum b sin(a/2), sum b cos(a/2)) */
    float angles[3] = {0.2f, 1.0f, 1.6f}, w[3] = {1.0f, 2.0f, 0.5f};
    amx_quat qs[3] = {fx_quat_z(angles[0]), fx_quat_z(angles[1]), fx_quat_z(angles[2])};
    uint32_t in_order[3] = {0, 1, 2};
    amx_quat got = blend_quats(AMX_QUAT_BLEND_WEIGHTED_SUM, 3, qs, in_order, w);
    double sn = 0.0, cs = 0.0;
    for (int k = 0; k < 3; k++) {
        sn += (double)w[k] * sin((double)angles[k] / 2.0);
        cs += (double)w[k] * cos((double)angles[k] / 2.0);
    }
    double half = atan2(sn, cs);
    check_quat_near(got, (dquat){0.0, 0.0, sin(half), cos(half)}, 1e-6);

    /* two different axes: normalise(b0 q0 + b1 q1) */
    amx_quat qx = amx_quat_from_angle_axis(amx_vec3_make(1.0f, 0.0f, 0.0f), 0.9f);
    amx_quat qy = amx_quat_from_angle_axis(amx_vec3_make(0.0f, 1.0f, 0.0f), 1.2f);
    amx_quat two[2] = {qx, qy};
    float w2[2] = {0.7f, 0.3f};
    got = blend_quats(AMX_QUAT_BLEND_WEIGHTED_SUM, 2, two, in_order, w2);
    dquat dx = dq(qx), dy = dq(qy);
    dquat sum = {0.7 * dx.x + 0.3 * dy.x, 0.7 * dx.y + 0.3 * dy.y, 0.7 * dx.z + 0.3 * dy.z, 0.7 * dx.w + 0.3 * dy.w};
    double n = sqrt(sum.x * sum.x + sum.y * sum.y + sum.z * sum.z + sum.w * sum.w);
    check_quat_near(got, (dquat){sum.x / n, sum.y / n, sum.z / n, sum.w / n}, 1e-6);

    /* every permutation of the slots gives the same rotation */
    amx_quat q3[3] = {qx, qy, fx_quat_z(0.8f)};
    float w3[3] = {0.5f, 1.5f, 1.0f};
    amx_quat reference = blend_quats(AMX_QUAT_BLEND_WEIGHTED_SUM, 3, q3, in_order, w3);
    uint32_t perms[5][3] = {{0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {7, 3, 5}};
    for (int p = 0; p < 5; p++) {
        amx_quat permuted = blend_quats(AMX_QUAT_BLEND_WEIGHTED_SUM, 3, q3, perms[p], w3);
        CHECK_NEAR(quat_same(permuted, reference), 1.0, 1e-6);
    }
    /* the chained slerp is order-dependent on the same data */
    amx_quat chained_a = blend_quats(AMX_QUAT_BLEND_CHAINED_SLERP, 3, q3, in_order, w3);
    amx_quat chained_b = blend_quats(AMX_QUAT_BLEND_CHAINED_SLERP, 3, q3, perms[2], w3);
    CHECK(quat_same(chained_a, chained_b) < 1.0 - 1e-6);
}

TEST(quat_chained_slerp_matches_hand_chain)
{
    /* one axis: the slerp chain interpolates the angle linearly, angle = sum(b a) / sum(b) */
    float angles[3] = {0.2f, 1.0f, 1.6f}, w[3] = {1.0f, 2.0f, 0.5f};
    amx_quat qs[3] = {fx_quat_z(angles[0]), fx_quat_z(angles[1]), fx_quat_z(angles[2])};
    uint32_t in_order[3] = {0, 1, 2};
    amx_quat got = blend_quats(AMX_QUAT_BLEND_CHAINED_SLERP, 3, qs, in_order, w);
    double mean = (1.0 * 0.2 + 2.0 * 1.0 + 0.5 * 1.6) / 3.5;
    check_quat_near(got, (dquat){0.0, 0.0, sin(mean / 2.0), cos(mean / 2.0)}, 1e-6);

    /* general case: dst = slerp(dst, q_k, b_k / (S + b_k)) */
    amx_quat q3[3] = {amx_quat_from_angle_axis(amx_vec3_make(1.0f, 0.0f, 0.0f), 0.9f),
                      amx_quat_from_angle_axis(amx_vec3_make(0.0f, 1.0f, 0.0f), 1.2f), fx_quat_z(-0.8f)};
    float w3[3] = {0.5f, 1.5f, 1.0f};
    got = blend_quats(AMX_QUAT_BLEND_CHAINED_SLERP, 3, q3, in_order, w3);
    dquat dst = dq(q3[0]);
    dst = ref_slerp(dst, dq(q3[1]), 1.5 / 2.0);
    dst = ref_slerp(dst, dq(q3[2]), 1.0 / 3.0);
    check_quat_near(got, dst, 1e-5);
}

TEST(quat_hemisphere_alignment)
{
    /* a contributor given as -q blends as q, in both modes */
    amx_quat q0 = fx_quat_z(0.3f), q1 = amx_quat_from_angle_axis(amx_vec3_make(1.0f, 1.0f, 0.0f), 2.0f);
    amx_quat neg1 = amx_quat_make(-q1.x, -q1.y, -q1.z, -q1.w), neg0 = amx_quat_make(-q0.x, -q0.y, -q0.z, -q0.w);
    uint32_t slots[2] = {0, 1};
    float w[2] = {1.0f, 1.0f};
    for (int mode = 0; mode < 2; mode++) {
        amx_quat_blend m = (amx_quat_blend)mode;
        amx_quat pos[2] = {q0, q1}, flipped[2] = {q0, neg1}, first_flipped[2] = {neg0, q1};
        amx_quat a = blend_quats(m, 2, pos, slots, w);
        CHECK_NEAR(quat_same(blend_quats(m, 2, flipped, slots, w), a), 1.0, 1e-6);
        CHECK_NEAR(quat_same(blend_quats(m, 2, first_flipped, slots, w), a), 1.0, 1e-6);
        /* equal weights: halfway along the short arc (dot(q0, q1) > 0 here) */
        dquat half = ref_slerp(dq(q0), dq(q1), 0.5);
        check_quat_near(a, half, 1e-5);
    }
}

TEST(missing_track_contributes_default)
{
    /* a: f = 10, g = 1; b: g = 3 only. Rest of f = 2. Weights 1 and 3. */
    const char *names_a[2] = {"f", "g"};
    amx_track *tracks_a[2] = {fx_const_float(10.0f), fx_const_float(1.0f)};
    amx_animation *anims[2] = {fx_animation("a", 2, names_a, tracks_a), fx_animation1("b", "g", fx_const_float(3.0f))};
    amx_animation_set *set = fx_set(2, anims, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_track *rest = fx_default(amx_value_float(2.0f));
    amx_value f = amx_value_float(0.0f), g = amx_value_float(0.0f);
    add_value(mixer, "f", &f, rest);
    add_value(mixer, "g", &g, amx_track_default_zero_float());
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    set_slot(mixer, 1, 1, 0.0f, 3.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, (10.0 * 1.0 + 2.0 * 3.0) / 4.0, 1e-6);
    CHECK_NEAR(g.as.f, (1.0 * 1.0 + 3.0 * 3.0) / 4.0, 1e-6);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(rest);
}

TEST(all_zero_weights_give_default)
{
    amx_animation_set *set = set_of_constants("f", 2, (amx_value[]){amx_value_float(10.0f), amx_value_float(20.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_track *rest = fx_default(amx_value_float(2.0f));
    const char *names[1] = {"f"};
    const amx_track *defaults[1] = {rest};
    toy t;
    toy_init(&t, 1, names, defaults);
    uint32_t id = add_toy_value(mixer, &t, 0, false);
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    set_slot(mixer, 1, 1, 0.0f, 1.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 15.0, 1e-6);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 0, id, 0.0f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 1, id, 0.0f), AMX_OK);
    amx_animatable_clear_flags(&t.a);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 2.0, 0.0);
    CHECK(amx_animatable_is_touched(&t.a, 0));
    /* the same with a single active slot */
    CHECK_RESULT(amx_mixer_empty_slot(mixer, 1), AMX_OK);
    t.values[0].as.f = 50.0f;
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 2.0, 0.0);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(rest);
}

TEST(inactive_slots_and_frozen_values)
{
    amx_animation_set *set = set_of_constants("f", 2, (amx_value[]){amx_value_float(10.0f), amx_value_float(20.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    const char *names[1] = {"f"};
    const amx_track *defaults[1] = {amx_track_default_zero_float()};
    toy t;
    toy_init(&t, 1, names, defaults);
    add_toy_value(mixer, &t, 0, false);
    set_slot(mixer, 0, 0, 0.0f, -1.0f); /* negative: inactive */
    set_slot(mixer, 1, 1, 0.0f, 1.0f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 20.0, 0.0);
    set_slot(mixer, 0, 0, 0.0f, 0.0f); /* zero: inactive */
    set_slot(mixer, 1, 1, 0.0f, 0.5f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 20.0, 0.0);
    /* no active slot at all: nothing written, nothing touched */
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 1, 0.0f), AMX_OK);
    t.values[0].as.f = 123.0f;
    amx_animatable_clear_flags(&t.a);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(t.values[0].as.f, 123.0, 0.0);
    CHECK(!amx_animatable_any_touched(&t.a));
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST(fill_rest_blends_toward_default)
{
    amx_animation_set *set = set_of_constants("f", 2, (amx_value[]){amx_value_float(10.0f), amx_value_float(20.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, AMX_MIXER_FILL_REST);
    amx_track *rest = fx_default(amx_value_float(4.0f));
    amx_value f = amx_value_float(0.0f);
    add_value(mixer, "f", &f, rest);
    set_slot(mixer, 0, 0, 0.0f, 0.25f); /* lone slot fading: 0.25 * 10 + 0.75 * 4 */
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, 0.25 * 10.0 + 0.75 * 4.0, 1e-6);
    set_slot(mixer, 1, 1, 0.0f, 0.35f); /* sum 0.6: 0.25*10 + 0.35*20 + 0.4*4 */
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, 0.25 * 10.0 + 0.35 * 20.0 + 0.4 * 4.0, 1e-5);
    set_slot(mixer, 1, 1, 0.0f, 0.75f); /* sum 1: plain mean */
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, 0.25 * 10.0 + 0.75 * 20.0, 1e-5);
    set_slot(mixer, 1, 1, 0.0f, 3.75f); /* sum 4 > 1: mean, no rest */
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, (0.25 * 10.0 + 3.75 * 20.0) / 4.0, 1e-5);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    amx_track_free(rest);

    /* quaternion weighted sum: half of a Z rotation toward the identity rest */
    set = set_of_constants("q", 1, (amx_value[]){amx_value_quat(fx_quat_z(1.2f))});
    mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, AMX_MIXER_FILL_REST);
    amx_value q = amx_value_quat(amx_quat_identity());
    add_value(mixer, "q", &q, amx_track_default_identity_quat());
    set_slot(mixer, 0, 0, 0.0f, 0.5f);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    check_quat_near(q.as.q, (dquat){0.0, 0.0, sin(0.3), cos(0.3)}, 1e-6);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

/* ---- templates ---- */

TEST(templates_apply_invert_and_reset)
{
    const char *names[3] = {"f", "g", "h"};
    amx_track *ta[3] = {fx_const_float(10.0f), fx_const_float(10.0f), fx_const_float(10.0f)};
    amx_track *tb[3] = {fx_const_float(20.0f), fx_const_float(20.0f), fx_const_float(20.0f)};
    amx_animation *anims[2] = {fx_animation("a", 3, names, ta), fx_animation("b", 3, names, tb)};
    const char *upper_names[3] = {"f", "h", "zzz"}, *lower_names[1] = {"g"};
    float upper_w[3] = {0.25f, 0.0f, 0.5f}, lower_w[1] = {0.5f};
    amx_weight_template *templates[2] = {fx_template("upper", 3, upper_names, upper_w),
                                         fx_template("lower", 1, lower_names, lower_w)};
    amx_animation_set *set = fx_set(2, anims, 2, templates);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f), g = amx_value_float(0.0f);
    uint32_t fid = add_value(mixer, "f", &f, amx_track_default_zero_float());
    uint32_t gid = add_value(mixer, "g", &g, amx_track_default_zero_float());
    /* "h" is not in the mixer: its template entry is ignored */
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    set_slot(mixer, 1, 1, 0.0f, 1.0f);

    CHECK_RESULT(amx_mixer_apply_template(mixer, 1, 0, false), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, fid), 0.25, 0.0);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, gid), 1.0, 0.0);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, (10.0 + 0.25 * 20.0) / 1.25, 1e-5);
    CHECK_NEAR(g.as.f, 15.0, 1e-5);

    CHECK_RESULT(amx_mixer_apply_template(mixer, 1, 0, true), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, fid), 0.75, 0.0);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, (10.0 + 0.75 * 20.0) / 1.75, 1e-5);

    /* another template: no residue of the first one */
    CHECK_RESULT(amx_mixer_apply_template(mixer, 1, 1, false), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, fid), 1.0, 0.0);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, gid), 0.5, 0.0);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, 15.0, 1e-5);
    CHECK_NEAR(g.as.f, (10.0 + 0.5 * 20.0) / 1.5, 1e-5);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 0, gid), 1.0, 0.0); /* other slots untouched */

    /* reset works even after the slot was emptied (NeL's emptySlot quirk) */
    CHECK_RESULT(amx_mixer_empty_slot(mixer, 1), AMX_OK);
    CHECK_RESULT(amx_mixer_reset_template(mixer, 1), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 1, gid), 1.0, 0.0);
    CHECK_RESULT(amx_mixer_apply_template(mixer, 1, 2, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_apply_template(mixer, 8, 0, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_reset_template(mixer, 8), AMX_ERR_INDEX_RANGE);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

/* Re-applying the same template is free and keeps the weights; a custom
 * weight makes the next apply rewrite them; channels added later get their
 * template weight; the slot reports its template. */
TEST(template_bookkeeping)
{
    const char *names[2] = {"f", "g"};
    amx_track *ta[2] = {fx_const_float(10.0f), fx_const_float(10.0f)};
    amx_animation *anims[1] = {fx_animation("a", 2, names, ta)};
    const char *tpl_names[2] = {"f", "g"};
    float tpl_w[2] = {0.25f, 0.5f};
    amx_weight_template *templates[1] = {fx_template("t", 2, tpl_names, tpl_w)};
    amx_animation_set *set = fx_set(1, anims, 1, templates);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f), g = amx_value_float(0.0f);
    uint32_t fid = add_value(mixer, "f", &f, amx_track_default_zero_float());
    bool invert = false;

    CHECK_EQ_INT(amx_mixer_slot_template(mixer, 2, &invert), -1);
    CHECK_RESULT(amx_mixer_apply_template(mixer, 2, 0, true), AMX_OK);
    CHECK_EQ_INT(amx_mixer_slot_template(mixer, 2, &invert), 0);
    CHECK(invert);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, fid), 0.75, 0.0);
    /* a channel added after the template takes its (inverted) template weight */
    uint32_t gid = add_value(mixer, "g", &g, amx_track_default_zero_float());
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, gid), 0.5, 0.0);
    /* a custom weight survives re-applying nothing, but a new apply rewrites it */
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, fid, 0.125f), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, fid), 0.125, 0.0);
    CHECK_RESULT(amx_mixer_apply_template(mixer, 2, 0, true), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, fid), 0.75, 0.0);
    /* reset forgets the template; a custom weight on a template-less slot is reset too */
    CHECK_RESULT(amx_mixer_reset_template(mixer, 2), AMX_OK);
    CHECK_EQ_INT(amx_mixer_slot_template(mixer, 2, NULL), -1);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, gid), 1.0, 0.0);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, gid, 0.5f), AMX_OK);
    CHECK_RESULT(amx_mixer_reset_template(mixer, 2), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, gid), 1.0, 0.0);
    CHECK_EQ_INT(amx_mixer_slot_template(mixer, 8, NULL), -1);
    /* a template outside the set, by channel name; unknown names ignored */
    const char *ext_names[3] = {"f", "g", "nope"};
    float ext_w[3] = {0.0f, 0.75f, 0.5f};
    amx_weight_template *ext = fx_template("ext", 3, ext_names, ext_w);
    CHECK_RESULT(amx_mixer_apply_weights(mixer, 3, ext, true), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 3, fid), 1.0, 0.0);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 3, gid), 0.25, 0.0);
    CHECK_EQ_INT(amx_mixer_slot_template(mixer, 3, NULL), -1);
    CHECK_RESULT(amx_mixer_reset_template(mixer, 3), AMX_OK);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 3, gid), 1.0, 0.0);
    CHECK_RESULT(amx_mixer_apply_weights(mixer, 8, ext, false), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_apply_weights(mixer, 0, NULL, false), AMX_ERR_INVALID_ARGUMENT);
    amx_weight_template_free(ext);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

/* ---- validation ---- */

TEST(non_finite_and_invalid_weights_rejected)
{
    amx_animation_set *set = set_of_constants("f", 1, (amx_value[]){amx_value_float(1.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f);
    uint32_t id = add_value(mixer, "f", &f, amx_track_default_zero_float());
    set_slot(mixer, 2, 0, 1.5f, 0.75f);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, id, 0.5f), AMX_OK);
    float bad[3] = {NAN, INFINITY, -INFINITY};
    for (int i = 0; i < 3; i++) {
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 2, bad[i]), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 2, bad[i]), AMX_ERR_NON_FINITE);
        CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, id, bad[i]), AMX_ERR_INVALID_WEIGHT);
    }
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 2, id, -0.5f), AMX_ERR_INVALID_WEIGHT);
    CHECK_NEAR(amx_mixer_slot_time(mixer, 2), 1.5, 0.0);
    CHECK_NEAR(amx_mixer_slot_weight(mixer, 2), 0.75, 0.0);
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 2, id), 0.5, 0.0);
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 2, -3.0f), AMX_OK); /* finite negative: inactive, allowed */
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST(out_of_range_codes)
{
    amx_animation_set *set = set_of_constants("f", 1, (amx_value[]){amx_value_float(1.0f)});
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f);
    uint32_t id = add_value(mixer, "f", &f, amx_track_default_zero_float());
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 8, 0), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, 1), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_empty_slot(mixer, 8), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_set_slot_time(mixer, 8, 0.0f), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, UINT32_MAX, 1.0f), AMX_ERR_INDEX_RANGE);
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 8, id, 1.0f), AMX_ERR_INDEX_RANGE);
    CHECK_EQ_INT(amx_mixer_slot_animation(mixer, 8), -1);
    CHECK_EQ_INT(amx_mixer_slot_animation(mixer, 0), -1);
    CHECK_NEAR(amx_mixer_slot_time(mixer, 8), 0.0, 0.0);
    CHECK_NEAR(amx_mixer_slot_weight(mixer, 8), 0.0, 0.0);
    CHECK_NEAR(amx_mixer_slot_weight(mixer, 0), 1.0, 0.0); /* default */
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 8, id), 0.0, 0.0);
    uint32_t absent = id + 1;
    CHECK_RESULT(amx_mixer_set_channel_weight(mixer, 0, absent, 1.0f), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_mixer_enable_channel(mixer, absent, false), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_mixer_lod_enable_channel(mixer, UINT32_MAX, false), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_mixer_remove_channel(mixer, absent), AMX_ERR_NOT_FOUND);
    CHECK(!amx_mixer_is_channel_enabled(mixer, absent));
    CHECK(!amx_mixer_is_channel_lod_enabled(mixer, absent));
    CHECK_NEAR(amx_mixer_channel_weight(mixer, 0, absent), 0.0, 0.0);
    CHECK_RESULT(amx_mixer_eval_channels(mixer, &absent, 1), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_mixer_eval_channels(mixer, NULL, 1), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_mixer_eval_channels(mixer, NULL, 0), AMX_OK);
    amx_mixer_desc bad_mode = {set, AMX_QUAT_BLEND_COUNT, 0};
    amx_mixer *other = NULL;
    CHECK_RESULT(amx_mixer_create(&bad_mode, NULL, &other), AMX_ERR_INVALID_ARGUMENT);
    amx_mixer_desc bad_flags = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0x80u};
    CHECK_RESULT(amx_mixer_create(&bad_flags, NULL, &other), AMX_ERR_INVALID_ARGUMENT);
    CHECK(other == NULL);
    CHECK_RESULT(amx_mixer_create(NULL, NULL, &other), AMX_OK);
    CHECK(amx_mixer_animation_set(other) == NULL);
    amx_mixer_free(other);
    amx_mixer_free(NULL);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

/* ---- used-channel lists ---- */

/* a: {f}, b: {f, g}, c: {h}; channels f, g, h of a toy (g detail when asked). */
typedef struct list_scene {
    amx_animation_set *set;
    amx_mixer *mixer;
    amx_track *rest;
    toy t;
    uint32_t f, g, h;
} list_scene;

static void list_scene_init(list_scene *s, bool g_detail)
{
    const char *bn[2] = {"f", "g"};
    amx_track *bt[2] = {fx_linear_float(0.0f, 0.0f, 1.0f, 10.0f, false),
                        fx_linear_float(0.0f, 0.0f, 1.0f, 100.0f, false)};
    amx_animation *anims[3] = {fx_animation1("a", "f", fx_linear_float(0.0f, 0.0f, 1.0f, 1.0f, false)),
                               fx_animation("b", 2, bn, bt), fx_animation1("c", "h", fx_const_float(-1.0f))};
    s->set = fx_set(3, anims, 0, NULL);
    s->mixer = make_mixer(s->set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    s->rest = fx_default(amx_value_float(7.0f));
    const char *names[3] = {"f", "g", "h"};
    const amx_track *defaults[3] = {s->rest, s->rest, s->rest};
    toy_init(&s->t, 3, names, defaults);
    s->f = add_toy_value(s->mixer, &s->t, 0, false);
    s->g = add_toy_value(s->mixer, &s->t, 1, g_detail);
    s->h = add_toy_value(s->mixer, &s->t, 2, false);
}

static void list_scene_free(list_scene *s)
{
    amx_mixer_free(s->mixer);
    amx_animation_set_free(s->set);
    amx_track_free(s->rest);
}

/* True when the list holds exactly ids[0..n). */
static bool list_is(amx_mixer *mixer, uint32_t list, const uint32_t *ids, size_t n)
{
    const uint32_t *used;
    size_t count;
    amx_mixer_used_channels(mixer, list, &used, &count);
    if (count != n)
        return false;
    for (size_t i = 0; i < n; i++)
        if (used[i] != ids[i])
            return false;
    return true;
}

TEST(used_channel_list_follows_slot_animations)
{
    list_scene s;
    list_scene_init(&s, false);
    CHECK(s.f == 0 && s.g == 1 && s.h == 2);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, NULL, 0));
    set_slot(s.mixer, 0, 0, 0.5f, 1.0f);
    set_slot(s.mixer, 2, 1, 0.5f, 1.0f);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 1}, 2));
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(s.t.values[0].as.f, (0.5 + 5.0) / 2.0, 1e-5);
    CHECK_NEAR(s.t.values[1].as.f, (7.0 + 50.0) / 2.0, 1e-5); /* slot 0's animation lacks g: rest 7 */
    CHECK_NEAR(s.t.values[2].as.f, 7.0, 0.0);

    /* times and weights do not change the list, even a weight that deactivates slot 2 */
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 2, 0.1f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(s.mixer, 2, 0.0f), AMX_OK);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 1}, 2));
    CHECK_RESULT(amx_mixer_set_slot_weight(s.mixer, 2, 1.0f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(s.mixer, 2, 1), AMX_OK); /* same animation: nothing changes */
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 1}, 2));

    /* g is animated only by slot 2: emptying it removes g, which returns to rest and is touched */
    amx_animatable_clear_flags(&s.t.a);
    CHECK_RESULT(amx_mixer_empty_slot(s.mixer, 2), AMX_OK);
    CHECK_EQ_INT(amx_mixer_slot_animation(s.mixer, 2), -1);
    CHECK_NEAR(amx_mixer_slot_time(s.mixer, 2), 0.1, 1e-7); /* kept */
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0}, 1));
    CHECK_NEAR(s.t.values[1].as.f, 7.0, 0.0);
    CHECK(amx_animatable_is_touched(&s.t.a, 1));
    CHECK(!amx_animatable_is_touched(&s.t.a, 2));
    CHECK_NEAR(s.t.values[0].as.f, 0.5, 1e-6);

    /* a third animation brings h in */
    set_slot(s.mixer, 1, 2, 0.0f, 1.0f);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 2}, 2));
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(s.t.values[2].as.f, (7.0 + -1.0) / 2.0, 1e-6); /* slot 0 lacks h: rest */
    /* an unknown list is empty */
    CHECK(list_is(s.mixer, 0u, NULL, 0));
    CHECK(list_is(s.mixer, AMX_EVAL_ALL, NULL, 0));
    list_scene_free(&s);
}

TEST(disabled_channels_keep_their_value)
{
    list_scene s;
    list_scene_init(&s, false);
    set_slot(s.mixer, 0, 1, 0.5f, 1.0f);
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5);
    CHECK_RESULT(amx_mixer_enable_channel(s.mixer, s.f, false), AMX_OK);
    CHECK_RESULT(amx_mixer_lod_enable_channel(s.mixer, s.g, false), AMX_OK);
    CHECK(!amx_mixer_is_channel_enabled(s.mixer, s.f));
    CHECK(amx_mixer_is_channel_lod_enabled(s.mixer, s.f));
    CHECK(!amx_mixer_is_channel_lod_enabled(s.mixer, s.g));
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 1.0f), AMX_OK);
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5);
    CHECK_NEAR(s.t.values[1].as.f, 50.0, 1e-4);
    /* still in the used list: disabled, not unused */
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 1}, 2));

    /* eval_channels forces them, ignoring the flags */
    CHECK_RESULT(amx_mixer_eval_channels(s.mixer, (uint32_t[]){s.g}, 1), AMX_OK);
    CHECK_NEAR(s.t.values[1].as.f, 100.0, 1e-4);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5);

    CHECK_RESULT(amx_mixer_enable_channel(s.mixer, s.f, true), AMX_OK);
    CHECK_RESULT(amx_mixer_lod_enable_channel(s.mixer, s.g, true), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 0.25f), AMX_OK);
    amx_mixer_eval(s.mixer, AMX_EVAL_ALL);
    CHECK_NEAR(s.t.values[0].as.f, 2.5, 1e-5);
    CHECK_NEAR(s.t.values[1].as.f, 25.0, 1e-4);
    list_scene_free(&s);
}

TEST(global_and_detail_lists)
{
    list_scene s;
    list_scene_init(&s, true); /* g detail, f and h global */
    set_slot(s.mixer, 0, 1, 0.5f, 1.0f);
    set_slot(s.mixer, 1, 2, 0.5f, 1.0f);
    CHECK(list_is(s.mixer, AMX_EVAL_GLOBAL, (uint32_t[]){0, 2}, 2));
    CHECK(list_is(s.mixer, AMX_EVAL_DETAIL, (uint32_t[]){1}, 1));
    set_slot(s.mixer, 1, 2, 0.5f, 0.0f); /* slot 1 inactive: f, g from slot 0; h rest */
    amx_mixer_eval(s.mixer, AMX_EVAL_GLOBAL);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5);
    CHECK_NEAR(s.t.values[1].as.f, 7.0, 0.0); /* detail not evaluated */
    amx_mixer_eval(s.mixer, AMX_EVAL_DETAIL);
    CHECK_NEAR(s.t.values[1].as.f, 50.0, 1e-4);
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 1.0f), AMX_OK);
    amx_mixer_eval(s.mixer, AMX_EVAL_DETAIL);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5); /* global not evaluated */
    CHECK_NEAR(s.t.values[1].as.f, 100.0, 1e-4);
    list_scene_free(&s);
}

TEST(eval_detail_once_per_frame)
{
    list_scene s;
    list_scene_init(&s, true);
    set_slot(s.mixer, 0, 1, 0.25f, 1.0f);
    amx_mixer_eval_detail(s.mixer, 1);
    CHECK_NEAR(s.t.values[1].as.f, 25.0, 1e-4);
    CHECK_NEAR(s.t.values[0].as.f, 7.0, 0.0); /* global untouched by detail evals */
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 0.5f), AMX_OK);
    amx_mixer_eval_detail(s.mixer, 1);
    CHECK_NEAR(s.t.values[1].as.f, 25.0, 1e-4); /* same frame: skipped */
    amx_mixer_eval_detail(s.mixer, 2);
    CHECK_NEAR(s.t.values[1].as.f, 50.0, 1e-4);
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 0.75f), AMX_OK);
    amx_mixer_eval_detail(s.mixer, -1); /* negative: always */
    CHECK_NEAR(s.t.values[1].as.f, 75.0, 1e-4);
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 1.0f), AMX_OK);
    amx_mixer_eval_detail(s.mixer, -1);
    CHECK_NEAR(s.t.values[1].as.f, 100.0, 1e-4);
    CHECK_RESULT(amx_mixer_set_slot_time(s.mixer, 0, 0.5f), AMX_OK);
    amx_mixer_eval_detail(s.mixer, 2); /* the previous call was not frame 2 */
    CHECK_NEAR(s.t.values[1].as.f, 50.0, 1e-4);
    /* the first call of a fresh mixer evaluates whatever the frame */
    list_scene t;
    list_scene_init(&t, true);
    set_slot(t.mixer, 0, 1, 0.5f, 1.0f);
    amx_mixer_eval_detail(t.mixer, 0);
    CHECK_NEAR(t.t.values[1].as.f, 50.0, 1e-4);
    list_scene_free(&t);
    list_scene_free(&s);
}

TEST(eval_channels_validates_first)
{
    list_scene s;
    list_scene_init(&s, false);
    set_slot(s.mixer, 0, 1, 0.5f, 1.0f);
    CHECK_RESULT(amx_mixer_remove_channel(s.mixer, s.h), AMX_OK);
    s.t.values[0].as.f = -5.0f;
    CHECK_RESULT(amx_mixer_eval_channels(s.mixer, (uint32_t[]){s.f, s.h}, 2), AMX_ERR_NOT_FOUND);
    CHECK_NEAR(s.t.values[0].as.f, -5.0, 0.0); /* nothing evaluated */
    CHECK_RESULT(amx_mixer_eval_channels(s.mixer, (uint32_t[]){s.f, 99}, 2), AMX_ERR_NOT_FOUND);
    CHECK_RESULT(amx_mixer_eval_channels(s.mixer, (uint32_t[]){s.f}, 1), AMX_OK);
    CHECK_NEAR(s.t.values[0].as.f, 5.0, 1e-5);
    /* no active slot: nothing written */
    CHECK_RESULT(amx_mixer_set_slot_weight(s.mixer, 0, 0.0f), AMX_OK);
    s.t.values[0].as.f = -5.0f;
    CHECK_RESULT(amx_mixer_eval_channels(s.mixer, (uint32_t[]){s.f}, 1), AMX_OK);
    CHECK_NEAR(s.t.values[0].as.f, -5.0, 0.0);
    list_scene_free(&s);
}

/* ---- playback, memory ---- */

TEST(forward_playback_matches_random_access)
{
    float times[5] = {0.0f, 0.3f, 0.7f, 1.2f, 2.0f}, values[5] = {0.0f, 3.0f, -1.0f, 4.0f, 2.0f};
    amx_track *track = fx_linear_floats(5, times, values, true);
    amx_animation *anim = fx_animation1("a", "f", track);
    amx_animation_set *set = fx_set(1, &anim, 0, NULL);
    amx_mixer *mixer = make_mixer(set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    amx_value f = amx_value_float(0.0f), want;
    add_value(mixer, "f", &f, amx_track_default_zero_float());
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    int mismatches = 0;
    for (int frame = 0; frame < 400; frame++) {
        float t = frame < 300 ? (float)frame / 60.0f : 5.0f - (float)frame / 100.0f; /* forward, then back */
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, t), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_track_eval(track, t, NULL, &want);
        if (f.as.f != want.as.f)
            mismatches++;
    }
    CHECK_EQ_INT(mismatches, 0);
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
}

TEST(eval_allocates_nothing)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    fx_allocator = &ta.allocator;
    enum { CHANNELS = 24 };
    char names[CHANNELS][16];
    const char *name_ptrs[CHANNELS];
    for (int c = 0; c < CHANNELS; c++) {
        snprintf(names[c], sizeof names[c], "%c%02d", c % 2 ? 'q' : 'f', c);
        name_ptrs[c] = names[c];
    }
    amx_animation *anims[8];
    for (int a = 0; a < 8; a++) {
        amx_track *tracks[CHANNELS];
        for (int c = 0; c < CHANNELS; c++)
            tracks[c] = c % 2 ? fx_linear_quat(0.0f, fx_quat_z(0.1f * (float)a), 2.0f, fx_quat_z(1.0f + (float)c))
                              : fx_linear_float(0.0f, (float)a, 2.0f, (float)c, true);
        char an[4] = {'a', (char)('0' + a), 0, 0};
        /* slot 7's animation lacks the last channels: they use the rest value */
        anims[a] = fx_animation(an, a == 7 ? CHANNELS - 4 : CHANNELS, name_ptrs, tracks);
        if (a == 7)
            for (int c = CHANNELS - 4; c < CHANNELS; c++)
                amx_track_free(tracks[c]);
    }
    amx_animation_set *set = fx_set(8, anims, 0, NULL);
    fx_allocator = NULL;
    amx_mixer *mixer = NULL;
    amx_mixer_desc d = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, AMX_MIXER_FILL_REST};
    CHECK_RESULT(amx_mixer_create(&d, &ta.allocator, &mixer), AMX_OK);
    amx_value values[CHANNELS];
    for (int c = 0; c < CHANNELS; c++) {
        values[c] = c % 2 ? amx_value_quat(amx_quat_identity()) : amx_value_float(0.0f);
        add_value(mixer, names[c], &values[c],
                  c % 2 ? amx_track_default_identity_quat() : amx_track_default_zero_float());
    }
    for (uint32_t s = 0; s < 8; s++)
        set_slot(mixer, s, s, 0.0f, 0.1f * (float)(s + 1));
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    long before = ta.attempts;
    for (int frame = 0; frame < 1000; frame++) {
        for (uint32_t s = 0; s < 8; s++) {
            amx_mixer_set_slot_time(mixer, s, (float)frame / 60.0f + 0.1f * (float)s);
            amx_mixer_set_slot_weight(mixer, s, 0.5f + 0.5f * sinf((float)(frame + (int)s)));
        }
        if (frame % 100 == 50) /* list rebuilds and templates do not allocate either */
            amx_mixer_set_slot_animation(mixer, (uint32_t)frame % 8u, (uint32_t)(frame / 100) % 8u);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_mixer_eval_detail(mixer, frame);
    }
    CHECK_EQ_INT(ta.attempts - before, 0);
    for (int c = 0; c < CHANNELS; c += 2)
        CHECK(isfinite(values[c].as.f));
    amx_mixer_free(mixer);
    amx_animation_set_free(set);
    CHECK_EQ_INT(ta.live_blocks, 0);
    CHECK_EQ_INT(ta.live_bytes, 0);
}

TEST(mixer_allocation_failures)
{
    amx_animation_set *set = set_of_constants("f", 1, (amx_value[]){amx_value_float(1.0f)});
    amx_mixer_desc d = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0};
    bool created = false;
    for (long n = 1; n < 10 && !created; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_mixer *mixer = NULL;
        amx_result r = amx_mixer_create(&d, &ta.allocator, &mixer);
        if (r == AMX_OK) {
            created = true;
            CHECK(amx_mixer_animation_set(mixer) == set);
            CHECK_EQ_INT(ta.live_blocks, 2); /* the mixer and its channel block */
            amx_mixer_free(mixer);
        } else {
            CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
            CHECK(mixer == NULL);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK(created);

    /* a failed set selection leaves the mixer as it was */
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 3);
    amx_mixer *mixer = NULL;
    CHECK_RESULT(amx_mixer_create(&d, &ta.allocator, &mixer), AMX_OK);
    amx_value f = amx_value_float(0.0f);
    uint32_t id = add_value(mixer, "f", &f, amx_track_default_zero_float());
    set_slot(mixer, 0, 0, 0.0f, 1.0f);
    amx_animation_set *other = set_of_constants("g", 1, (amx_value[]){amx_value_float(2.0f)});
    CHECK_RESULT(amx_mixer_set_animation_set(mixer, other), AMX_ERR_OUT_OF_MEMORY);
    CHECK(amx_mixer_animation_set(mixer) == set);
    CHECK(amx_mixer_has_channel(mixer, id));
    CHECK_EQ_INT(amx_mixer_slot_animation(mixer, 0), 0);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    CHECK_NEAR(f.as.f, 1.0, 0.0);
    amx_mixer_free(mixer);
    CHECK_EQ_INT(ta.live_blocks, 0);
    amx_animation_set_free(other);
    amx_animation_set_free(set);
}

TEST_MAIN(TEST_ENTRY(add_channel_unknown_name_adds_nothing), TEST_ENTRY(reset_slots_resets_everything), TEST_ENTRY(add_channel_applies_default_and_touches),
          TEST_ENTRY(remove_and_reset_channels_keep_values), TEST_ENTRY(single_slot_gives_track_value_whatever_weight),
          TEST_ENTRY(seed_three_slot_example_linear_types), TEST_ENTRY(bool_and_string_winner_rule),
          TEST_ENTRY(quat_weighted_sum_is_normalised_mean_and_order_independent),
          TEST_ENTRY(quat_chained_slerp_matches_hand_chain), TEST_ENTRY(quat_hemisphere_alignment),
          TEST_ENTRY(missing_track_contributes_default), TEST_ENTRY(all_zero_weights_give_default),
          TEST_ENTRY(inactive_slots_and_frozen_values), TEST_ENTRY(fill_rest_blends_toward_default),
          TEST_ENTRY(templates_apply_invert_and_reset), TEST_ENTRY(template_bookkeeping), TEST_ENTRY(non_finite_and_invalid_weights_rejected),
          TEST_ENTRY(out_of_range_codes), TEST_ENTRY(used_channel_list_follows_slot_animations),
          TEST_ENTRY(disabled_channels_keep_their_value), TEST_ENTRY(global_and_detail_lists),
          TEST_ENTRY(eval_detail_once_per_frame), TEST_ENTRY(eval_channels_validates_first),
          TEST_ENTRY(forward_playback_matches_random_access), TEST_ENTRY(eval_allocates_nothing),
          TEST_ENTRY(mixer_allocation_failures))
