/* Transitions (temporal blend): one slot fades in from 0 to 1 while every
 * other playing normal slot fades linearly from its current weight to 0
 * (additive slots are layers on top: they keep playing). Weights at
 * the start are those of that moment, so a transition started during another
 * one is continuous. */
#include <math.h>

#include "playlist/playlist_internal.h"

/* The first free slot, else the one of lowest current weight (first on
 * ties), preferring normal slots to additive ones (layers stay playing). */
static uint32_t choose_slot(const amx_playlist *pl, double global_time)
{
    uint32_t best = 0;
    float best_weight = INFINITY;
    bool best_additive = true;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        if (pl->slots[s].animation < 0)
            return s;
        bool additive = pl->slots[s].additive;
        float w = amx_playlist_weight(pl, s, global_time);
        if ((best_additive && !additive) || (additive == best_additive && w < best_weight)) {
            best = s;
            best_weight = w;
            best_additive = additive;
        }
    }
    return best;
}

/* current weight at t0 -> 0 at t1 (0 at once for a cut), linear, released. */
static void fade_out(amx_playlist_slot *slot, float current, double t0, double t1, bool cut)
{
    slot->start_weight = cut ? 0.0f : current;
    slot->start_time = t0;
    slot->end_weight = 0.0f;
    slot->end_time = t1;
    slot->smoothness = 0.0f;
    slot->release = true;
}

/* Fresh slot playing `animation` from its begin at t0: weight 0 at t0 -> 1 at t1. */
static void fade_in(amx_playlist_slot *slot, uint32_t animation, double t0, double t1, bool cut,
                    amx_wrap_mode wrap)
{
    amx__playlist_slot_reset(slot);
    slot->animation = (int32_t)animation;
    slot->time_origin = t0;
    slot->wrap = wrap;
    slot->start_weight = cut ? 1.0f : 0.0f;
    slot->start_time = t0;
    slot->end_weight = 1.0f;
    slot->end_time = t1;
}

static amx_result check_transition(const amx_playlist *pl, uint32_t animation, double global_time, float duration,
                                   amx_wrap_mode wrap)
{
    if (!pl)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!pl->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (animation >= amx_animation_set_animation_count(pl->set) || animation > (uint32_t)INT32_MAX)
        return AMX_ERR_INDEX_RANGE;
    if (!isfinite(global_time) || !isfinite(duration))
        return AMX_ERR_NON_FINITE;
    if (duration < 0.0f)
        return AMX_ERR_VALUE_RANGE;
    if ((unsigned)wrap >= (unsigned)AMX_WRAP_MODE_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    return AMX_OK;
}

amx_result amx_playlist_transition(amx_playlist *pl, uint32_t animation, double global_time, float duration,
                                   amx_wrap_mode wrap, uint32_t *out_slot)
{
    amx_result r = check_transition(pl, animation, global_time, duration, wrap);
    if (r != AMX_OK)
        return r;
    uint32_t target = choose_slot(pl, global_time);
    double end_time = global_time + (double)duration;
    bool cut = duration == 0.0f;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        if (s != target && pl->slots[s].animation >= 0 && !pl->slots[s].additive)
            fade_out(&pl->slots[s], amx_playlist_weight(pl, s, global_time), global_time, end_time, cut);
    }
    fade_in(&pl->slots[target], animation, global_time, end_time, cut, wrap);
    if (out_slot)
        *out_slot = target;
    return AMX_OK;
}
