/* amx_playlist_setup_mixer: copies the play list's state at one global time
 * into the mixer's slots, every slot every frame. The mixer only rebuilds its
 * channel lists when a slot's animation actually changes, so setting the same
 * animation each frame is cheap. */
#include <math.h>

#include "playlist/playlist_internal.h"

/* Empties the released slots whose fade-out is over (they become free). */
static void release_faded_slots(amx_playlist *pl, double global_time)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        amx_playlist_slot *slot = &pl->slots[s];
        if (slot->release && slot->animation >= 0 && global_time >= slot->end_time)
            amx__playlist_slot_reset(slot);
    }
}

/* The original's order: time, animation, template (or reset), weight. */
static amx_result play_slot(amx_mixer *mixer, uint32_t s, const amx_playlist_slot *slot, float time, float weight)
{
    amx_result r = amx_mixer_set_slot_time(mixer, s, time);
    if (r == AMX_OK)
        r = amx_mixer_set_slot_animation(mixer, s, (uint32_t)slot->animation);
    /* Like the original, weights are reset only when the mixer slot has a
     * template, so channel weights the user set on a template-less slot stay. */
    if (r == AMX_OK && slot->weight_template >= 0)
        r = amx_mixer_apply_template(mixer, s, (uint32_t)slot->weight_template, slot->invert_template);
    else if (r == AMX_OK && amx_mixer_slot_template(mixer, s, NULL) >= 0)
        r = amx_mixer_reset_template(mixer, s);
    if (r == AMX_OK)
        r = amx_mixer_set_slot_weight(mixer, s, weight);
    return r;
}

/* True when a DISABLE slot's unwrapped local time is outside [begin, end]. */
static bool disabled_now(const amx_playlist_slot *slot, float begin, float end, double global_time)
{
    if (slot->wrap != AMX_WRAP_MODE_DISABLE)
        return false;
    double offset = amx__playlist_slot_offset(slot, global_time);
    return !(offset >= 0.0 && (double)begin + offset <= (double)end);
}

/* synced_time: the slot's sync-group time, or NULL when it is in no group. A
 * slot that cannot be set up (index outside the set) is emptied. The additive
 * flag is copied whatever the slot holds. */
static amx_result setup_slot(const amx_playlist *pl, amx_mixer *mixer, uint32_t s, double global_time,
                             const float *synced_time, float weight)
{
    const amx_playlist_slot *slot = &pl->slots[s];
    float begin, end;
    (void)amx_mixer_set_slot_additive(mixer, s, slot->additive);
    if (slot->animation < 0)
        return amx_mixer_empty_slot(mixer, s);
    if (!amx__playlist_anim_range(pl, slot->animation, &begin, &end)) {
        (void)amx_mixer_empty_slot(mixer, s);
        return AMX_ERR_INDEX_RANGE;
    }
    if (!synced_time && disabled_now(slot, begin, end, global_time))
        return amx_mixer_empty_slot(mixer, s);
    float time = synced_time ? *synced_time : amx_playlist_local_time(pl, s, global_time);
    amx_result r = play_slot(mixer, s, slot, time, weight);
    if (r != AMX_OK)
        (void)amx_mixer_empty_slot(mixer, s);
    return r;
}

static amx_result check_setup(const amx_playlist *pl, const amx_mixer *mixer, double global_time)
{
    if (!pl || !mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    return amx_mixer_animation_set(mixer) == pl->set ? AMX_OK : AMX_ERR_INVALID_ARGUMENT;
}

amx_result amx_playlist_setup_mixer(amx_playlist *pl, amx_mixer *mixer, double global_time)
{
    amx_result first = check_setup(pl, mixer, global_time);
    if (first != AMX_OK)
        return first;
    release_faded_slots(pl, global_time);
    float weights[AMX_MIXER_SLOT_COUNT], times[AMX_MIXER_SLOT_COUNT];
    bool synced[AMX_MIXER_SLOT_COUNT];
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        weights[s] = amx_playlist_weight(pl, s, global_time);
    amx__playlist_sync_times(pl, global_time, weights, times, synced);
    pl->last_global_time = global_time;
    pl->has_last_time = true;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        amx_result r = setup_slot(pl, mixer, s, global_time, synced[s] ? &times[s] : NULL, weights[s]);
        if (first == AMX_OK)
            first = r;
    }
    return first;
}
