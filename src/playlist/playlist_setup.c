/* Slot states and the mixer: amx_playlist_evaluate computes what every slot
 * plays at one global time (no mixer involved); amx_playlist_apply_to_mixer
 * copies states into a mixer's slots; amx_playlist_setup_mixer is the two in
 * a row. The mixer only rebuilds its channel lists when a slot's animation
 * actually changes, so setting the same animation each frame is cheap. */
#include <math.h>

#include "animix/mixer.h"
#include "playlist/playlist_internal.h"

_Static_assert(AMX_PLAYLIST_SLOT_COUNT == AMX_MIXER_SLOT_COUNT, "a play list drives every mixer slot");

/* ---- evaluation ---- */

/* Empties the released slots whose fade-out is over (they become free). */
static void release_faded_slots(amx_playlist *pl, double global_time)
{
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        amx_playlist_slot *slot = &pl->slots[s];
        if (slot->release && slot->animation >= 0 && global_time >= slot->end_time)
            amx__playlist_slot_reset(slot);
    }
}

/* True when a DISABLE slot's unwrapped local time is outside [begin, end]. */
static bool disabled_now(const amx_playlist_slot *slot, float begin, float end, double global_time)
{
    if (slot->wrap != AMX_WRAP_MODE_DISABLE)
        return false;
    double offset = amx__playlist_slot_offset(slot, global_time);
    return !(offset >= 0.0 && (double)begin + offset <= (double)end);
}

static bool template_in_set(const amx_playlist *pl, int32_t tpl)
{
    return tpl >= -1 && (tpl < 0 || (uint32_t)tpl < amx_animation_set_template_count(pl->set));
}

/* A state that plays nothing (its weight and additive flag kept). */
static void set_idle(amx_playlist_slot_state *out, amx_playlist_slot_status status)
{
    out->animation = -1;
    out->time = 0.0f;
    out->weight_template = -1;
    out->invert_template = false;
    out->synced = false;
    out->status = status;
}

/* State of slot s; synced_time: its sync-group time, or NULL when it is in no
 * group. AMX_ERR_INDEX_RANGE (INVALID state) for an index outside the set. */
static amx_result slot_state(const amx_playlist *pl, uint32_t s, double global_time, const float *synced_time,
                             float weight, amx_playlist_slot_state *out)
{
    const amx_playlist_slot *slot = &pl->slots[s];
    float begin, end;
    out->weight = weight;
    out->additive = slot->additive;
    if (slot->animation < 0) {
        set_idle(out, AMX_PLAYLIST_SLOT_STATUS_EMPTY);
        return AMX_OK;
    }
    if (!amx__playlist_anim_range(pl, slot->animation, &begin, &end) || !template_in_set(pl, slot->weight_template)) {
        set_idle(out, AMX_PLAYLIST_SLOT_STATUS_INVALID);
        return AMX_ERR_INDEX_RANGE;
    }
    if (!synced_time && disabled_now(slot, begin, end, global_time)) {
        set_idle(out, AMX_PLAYLIST_SLOT_STATUS_DISABLED);
        return AMX_OK;
    }
    out->animation = slot->animation;
    out->time = synced_time ? *synced_time : amx_playlist_local_time(pl, s, global_time);
    out->weight_template = slot->weight_template;
    out->invert_template = slot->weight_template >= 0 && slot->invert_template;
    out->synced = synced_time != NULL;
    out->status = AMX_PLAYLIST_SLOT_STATUS_PLAYING;
    return AMX_OK;
}

amx_result amx_playlist_evaluate(amx_playlist *pl, double global_time, amx_playlist_slot_state *states,
                                 size_t state_count)
{
    if (!pl || !states || state_count < AMX_PLAYLIST_SLOT_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    release_faded_slots(pl, global_time);
    float weights[AMX_PLAYLIST_SLOT_COUNT], times[AMX_PLAYLIST_SLOT_COUNT];
    bool synced[AMX_PLAYLIST_SLOT_COUNT];
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++)
        weights[s] = amx_playlist_weight(pl, s, global_time);
    amx__playlist_sync_times(pl, global_time, weights, times, synced);
    pl->last_global_time = global_time;
    pl->has_last_time = true;
    amx_result first = AMX_OK;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        amx_result r = slot_state(pl, s, global_time, synced[s] ? &times[s] : NULL, weights[s], &states[s]);
        if (first == AMX_OK)
            first = r;
    }
    return first;
}

/* ---- states -> mixer ---- */

static amx_result check_state(const amx_playlist_slot_state *st, const amx_animation_set *set)
{
    if (st->animation < -1)
        return AMX_ERR_INDEX_RANGE;
    if (st->animation < 0)
        return AMX_OK;
    if (!set)
        return AMX_ERR_NO_ANIMATION_SET;
    if ((uint32_t)st->animation >= amx_animation_set_animation_count(set) || st->weight_template < -1 ||
        (st->weight_template >= 0 && (uint32_t)st->weight_template >= amx_animation_set_template_count(set)))
        return AMX_ERR_INDEX_RANGE;
    return isfinite(st->time) && isfinite(st->weight) ? AMX_OK : AMX_ERR_NON_FINITE;
}

/* The original's order: time, animation, template (or reset), weight. The
 * states were checked: none of these calls can fail. */
static void play_slot(amx_mixer *mixer, uint32_t s, const amx_playlist_slot_state *st)
{
    (void)amx_mixer_set_slot_time(mixer, s, st->time);
    (void)amx_mixer_set_slot_animation(mixer, s, (uint32_t)st->animation);
    /* Like the original, weights are reset only when the mixer slot has a
     * template, so channel weights the user set on a template-less slot stay. */
    if (st->weight_template >= 0)
        (void)amx_mixer_apply_template(mixer, s, (uint32_t)st->weight_template, st->invert_template);
    else if (amx_mixer_slot_template(mixer, s, NULL) >= 0)
        (void)amx_mixer_reset_template(mixer, s);
    (void)amx_mixer_set_slot_weight(mixer, s, st->weight);
}

amx_result amx_playlist_apply_to_mixer(const amx_playlist_slot_state *states, size_t count, amx_mixer *mixer)
{
    if (!mixer || (!states && count > 0) || count > AMX_MIXER_SLOT_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    const amx_animation_set *set = amx_mixer_animation_set(mixer);
    for (size_t s = 0; s < count; s++) {
        amx_result r = check_state(&states[s], set);
        if (r != AMX_OK)
            return r;
    }
    for (uint32_t s = 0; s < (uint32_t)count; s++) {
        (void)amx_mixer_set_slot_additive(mixer, s, states[s].additive);
        if (states[s].animation < 0)
            (void)amx_mixer_empty_slot(mixer, s);
        else
            play_slot(mixer, s, &states[s]);
    }
    return AMX_OK;
}

/* ---- both ---- */

amx_result amx_playlist_setup_mixer(amx_playlist *pl, amx_mixer *mixer, double global_time)
{
    if (!pl || !mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (amx_mixer_animation_set(mixer) != pl->set)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_playlist_slot_state states[AMX_PLAYLIST_SLOT_COUNT];
    amx_result first = amx_playlist_evaluate(pl, global_time, states, AMX_PLAYLIST_SLOT_COUNT);
    amx_result r = amx_playlist_apply_to_mixer(states, AMX_PLAYLIST_SLOT_COUNT, mixer);
    return first != AMX_OK ? first : r;
}
