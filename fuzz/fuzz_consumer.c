/* The consumer path a loaded asset goes through in a game: every track
 * sampled at a few times (with and without a cursor: same bits), the first
 * animations mixed into a skeleton instance and into plain values, weight
 * templates applied, LOD distances changed, matrices computed; then a play
 * list cross-fading two animations in one sync group. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

#define FZ_MIX_SLOTS 3u
#define FZ_FRAMES 5
#define FZ_MAX_SKELETONS 2u

static bool value_is_nan(const amx_value *v)
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: return isnan(v->as.f);
    case AMX_TYPE_VEC3: return isnan(v->as.v3.x) || isnan(v->as.v3.y) || isnan(v->as.v3.z);
    case AMX_TYPE_QUAT: return isnan(v->as.q.x) || isnan(v->as.q.y) || isnan(v->as.q.z) || isnan(v->as.q.w);
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA:
    case AMX_TYPE_BOOL: return false;
    case AMX_TYPE_STRING: return v->as.s == NULL;
    case AMX_TYPE_COUNT: break;
    }
    return true;
}

/* Bytes of a value's member (strings compare by content). */
static size_t value_size(amx_type type)
{
    switch (type) {
    case AMX_TYPE_VEC3: return sizeof(amx_vec3);
    case AMX_TYPE_QUAT: return sizeof(amx_quat);
    case AMX_TYPE_BOOL: return sizeof(bool);
    case AMX_TYPE_FLOAT:
    case AMX_TYPE_INT:
    case AMX_TYPE_RGBA: return 4;
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT: break;
    }
    return 0;
}

static bool same_value_bits(const amx_value *a, const amx_value *b)
{
    if (a->type != b->type)
        return false;
    if (a->type == AMX_TYPE_STRING)
        return strcmp(a->as.s, b->as.s) == 0;
    return memcmp(&a->as, &b->as, value_size(a->type)) == 0;
}

/* Time i of n over [begin - 0.5, end + 0.5], increasing. */
static float sample_time(float begin, float end, int i, int n)
{
    double b = (double)begin - 0.5, e = (double)end + 0.5;
    return (float)(b + (e - b) * (double)i / (double)(n - 1));
}

static void sample_track(const amx_track *track, const char *name)
{
    enum { SAMPLES = 7 };
    amx_track_cursor cursor = {0};
    float begin = amx_track_begin(track), end = amx_track_end(track);
    for (int i = 0; i < SAMPLES; i++) {
        float t = sample_time(begin, end, i, SAMPLES);
        if (!isfinite(t))
            continue;
        amx_value with_cursor, without;
        memset(&with_cursor, 0, sizeof with_cursor);
        memset(&without, 0, sizeof without);
        amx_result r1 = amx_track_eval(track, t, &cursor, &with_cursor);
        amx_result r2 = amx_track_eval(track, t, NULL, &without);
        FZ_CHECK(r1 == AMX_OK && r2 == AMX_OK, "track '%s': eval at %g failed", name, (double)t);
        FZ_CHECK(with_cursor.type == amx_track_get_type(track), "track '%s': eval gives another type", name);
        FZ_CHECK(same_value_bits(&with_cursor, &without), "track '%s': cursor changes the value at %g", name,
                 (double)t);
        FZ_CHECK(!value_is_nan(&without), "track '%s': NaN at t = %g from a validated track", name, (double)t);
    }
    amx_value v;
    FZ_CHECK(amx_track_eval(track, NAN, NULL, &v) == AMX_ERR_NON_FINITE, "track '%s': NaN time accepted", name);
}

static void sample_all_tracks(const amx_animation_set *set)
{
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *anim = amx_animation_set_animation(set, a);
        for (uint32_t i = 0; i < amx_animation_track_count(anim); i++)
            sample_track(amx_animation_track(anim, i), amx_animation_track_name(anim, i));
    }
}

/* ---- mixing ---- */

typedef struct fz_mix {
    const amx_animation_set *set;
    amx_mixer *mixer;
    amx_value *values; /* [channel_count] for the channels no skeleton drives */
    amx_skeleton_instance *instance;
    amx_weight_template *subtree;
} fz_mix;

/* Any track of the channel: its value at t = 0 serves as the rest value. */
static const amx_track *some_track(const amx_animation_set *set, uint32_t channel)
{
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_track *t = amx_animation_set_track(set, a, channel);
        if (t)
            return t;
    }
    return NULL;
}

/* Every channel no skeleton registered becomes a plain global value. */
static void add_plain_channels(fz_mix *m)
{
    uint32_t count = amx_animation_set_channel_count(m->set);
    m->values = (amx_value *)calloc(count ? count : 1u, sizeof *m->values);
    FZ_CHECK(m->values != NULL, "out of memory");
    for (uint32_t c = 0; c < count; c++) {
        if (amx_mixer_has_channel(m->mixer, c))
            continue;
        const amx_track *def = some_track(m->set, c);
        FZ_CHECK(def != NULL, "channel %u: no animation animates it", c);
        m->values[c].type = amx_animation_set_channel_type(m->set, c);
        amx_channel_desc d = {NULL, amx_animation_set_channel_name(m->set, c), &m->values[c], def, NULL, 0, false,
                              AMX_DELTA_OP_AUTO};
        uint32_t id = 0;
        amx_result r = amx_mixer_add_channel(m->mixer, &d, &id);
        FZ_CHECK(r == AMX_OK && id == c, "channel %u: add_channel gives %s", c, amx_result_name(r));
    }
}

static void add_skeleton(fz_mix *m, const amx_skeleton *skeleton)
{
    amx_result r = amx_skeleton_instance_create(skeleton, NULL, fz_allocator(), &m->instance);
    FZ_CHECK(r == AMX_OK, "skeleton instance: %s", amx_result_name(r));
    /* A bone value whose channel has another type is refused: not a failure. */
    (void)amx_skeleton_instance_register(m->instance, m->mixer, NULL);
    const char *root = amx_skeleton_bone_name(skeleton, 0);
    r = amx_weight_template_from_subtree(skeleton, "fuzz subtree", NULL, root, 1.0f, 0.25f, 1, fz_allocator(),
                                         &m->subtree, NULL);
    FZ_CHECK(r == AMX_OK, "template from subtree: %s", amx_result_name(r));
}

static void setup_slots(fz_mix *m)
{
    uint32_t anims = amx_animation_set_animation_count(m->set);
    for (uint32_t s = 0; s < FZ_MIX_SLOTS && s < anims; s++) {
        FZ_CHECK(amx_mixer_set_slot_animation(m->mixer, s, s) == AMX_OK, "slot %u", s);
        FZ_CHECK(amx_mixer_set_slot_weight(m->mixer, s, 1.0f / (float)(s + 1)) == AMX_OK, "slot weight %u", s);
    }
    if (anims > 1 && amx_animation_set_template_count(m->set) > 0)
        FZ_CHECK(amx_mixer_apply_template(m->mixer, 1, 0, false) == AMX_OK, "apply_template");
    if (m->subtree)
        FZ_CHECK(amx_mixer_apply_weights(m->mixer, 0, m->subtree, anims > 2) == AMX_OK, "apply_weights");
}

static void read_matrices(const fz_mix *m)
{
    if (!m->instance)
        return;
    uint32_t bones = amx_skeleton_bone_count(amx_skeleton_instance_skeleton(m->instance));
    const amx_mat34 *skin = amx_skeleton_instance_skin_matrices(m->instance);
    const amx_mat34 *world = amx_skeleton_instance_world_matrices(m->instance);
    volatile float sink = 0.0f;
    for (uint32_t b = 0; b < bones; b++)
        sink += skin[b].m[11] + world[b].m[0];
    (void)sink;
}

static void run_frames(fz_mix *m)
{
    uint32_t anims = amx_animation_set_animation_count(m->set);
    amx_mat34 root = amx_mat34_identity();
    root.m[3] = 1.5f;
    for (int f = 0; f < FZ_FRAMES; f++) {
        for (uint32_t s = 0; s < FZ_MIX_SLOTS && s < anims; s++) {
            const amx_animation *anim = amx_animation_set_animation(m->set, s);
            float t = sample_time(amx_animation_begin(anim), amx_animation_end(anim), f + (int)s, FZ_FRAMES + 2);
            if (isfinite(t))
                FZ_CHECK(amx_mixer_set_slot_time(m->mixer, s, t) == AMX_OK, "slot time");
        }
        amx_mixer_eval(m->mixer, AMX_EVAL_ALL);
        if (m->instance) {
            FZ_CHECK(amx_skeleton_instance_set_distance(m->instance, (float)f * 2.5f) == AMX_OK, "set_distance");
            amx_skeleton_instance_compute(m->instance, f % 2 ? &root : NULL);
            read_matrices(m);
        }
    }
}

static void mix_once(const amx_animation_set *set, const amx_skeleton *skeleton, amx_quat_blend blend,
                     uint32_t flags)
{
    fz_mix m;
    memset(&m, 0, sizeof m);
    m.set = set;
    amx_mixer_desc desc = {set, blend, flags};
    amx_result r = amx_mixer_create(&desc, fz_allocator(), &m.mixer);
    FZ_CHECK(r == AMX_OK, "mixer_create: %s", amx_result_name(r));
    if (skeleton)
        add_skeleton(&m, skeleton);
    add_plain_channels(&m);
    setup_slots(&m);
    run_frames(&m);
    amx_mixer_free(m.mixer);
    amx_skeleton_instance_free(m.instance);
    amx_weight_template_free(m.subtree);
    free(m.values);
}

/* A play list drives the mixer: a cross-fade between the first two
 * animations in REPEAT mode, both in one sync group, over a few frames. */
static void play_once(const amx_animation_set *set)
{
    uint32_t anims = amx_animation_set_animation_count(set);
    if (anims == 0)
        return;
    fz_mix m;
    memset(&m, 0, sizeof m);
    m.set = set;
    amx_mixer_desc desc = {set, AMX_QUAT_BLEND_WEIGHTED_SUM, AMX_MIXER_FILL_REST};
    FZ_CHECK(amx_mixer_create(&desc, fz_allocator(), &m.mixer) == AMX_OK, "mixer_create");
    add_plain_channels(&m);
    amx_playlist pl;
    uint32_t slot = 0;
    amx_playlist_init(&pl, set);
    FZ_CHECK(amx_playlist_transition(&pl, 0, 0.0, 0.0f, AMX_WRAP_MODE_REPEAT, &slot) == AMX_OK, "transition");
    FZ_CHECK(amx_playlist_set_sync_group(&pl, slot, 0) == AMX_OK, "sync group");
    FZ_CHECK(amx_playlist_transition(&pl, anims - 1, 0.25, 0.5f, AMX_WRAP_MODE_REPEAT, &slot) == AMX_OK,
             "transition");
    FZ_CHECK(amx_playlist_set_sync_group(&pl, slot, 0) == AMX_OK, "sync group");
    for (int f = 0; f < FZ_FRAMES; f++) {
        FZ_CHECK(amx_playlist_setup_mixer(&pl, m.mixer, 0.2 * f) == AMX_OK, "setup_mixer");
        amx_mixer_eval(m.mixer, AMX_EVAL_ALL);
    }
    amx_mixer_free(m.mixer);
    free(m.values);
}

void fz_consume(const amx_asset *asset)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    sample_all_tracks(set);
    uint32_t skeletons = amx_asset_skeleton_count(asset);
    if (skeletons == 0)
        mix_once(set, NULL, AMX_QUAT_BLEND_WEIGHTED_SUM, 0);
    for (uint32_t s = 0; s < skeletons && s < FZ_MAX_SKELETONS; s++)
        mix_once(set, amx_asset_skeleton(asset, s), s ? AMX_QUAT_BLEND_CHAINED_SLERP : AMX_QUAT_BLEND_WEIGHTED_SUM,
                 s ? AMX_MIXER_FILL_REST : 0u);
    play_once(set);
}
