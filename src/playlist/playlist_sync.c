/* Sync groups: the slots of one group play at one normalised phase p in
 * [0, 1), local time begin_i + p L_i. The phase advances by
 * dt * speed / L with L the weight-averaged cycle length of the group. */
#include <math.h>

#include "playlist/playlist_internal.h"

/* The non-empty slots of one group at one setup. */
typedef struct sync_group {
    uint32_t slots[AMX_PLAYLIST_SLOT_COUNT];
    float begin[AMX_PLAYLIST_SLOT_COUNT];
    float end[AMX_PLAYLIST_SLOT_COUNT];
    uint32_t count;
    double cycle; /* L = sum(w_i L_i) / sum(w_i) over w_i > 0, else mean(L_i) */
} sync_group;

/* Gathers group g's non-empty slots (in slot order) and its cycle length;
 * false when it has none. */
static bool gather_group(const amx_playlist *pl, int32_t g, const float *weights, sync_group *out)
{
    double weighted = 0.0, weight_sum = 0.0, length_sum = 0.0;
    float begin, end;
    out->count = 0;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        const amx_playlist_slot *slot = &pl->slots[s];
        if (slot->sync_group != g || !amx__playlist_anim_range(pl, slot->animation, &begin, &end))
            continue;
        double length = (double)end - (double)begin;
        out->slots[out->count] = s;
        out->begin[out->count] = begin;
        out->end[out->count] = end;
        out->count++;
        length_sum += length;
        if (weights[s] > 0.0f) {
            weighted += (double)weights[s] * length;
            weight_sum += (double)weights[s];
        }
    }
    if (out->count == 0)
        return false;
    out->cycle = weight_sum > 0.0 ? weighted / weight_sum : length_sum / (double)out->count;
    return true;
}

/* Phase at the group's start: its first slot's unwrapped local time. */
static double start_phase(const amx_playlist *pl, const sync_group *group, double global_time)
{
    double length = (double)group->end[0] - (double)group->begin[0];
    if (!(length > 0.0))
        return 0.0;
    double offset = amx__playlist_slot_offset(&pl->slots[group->slots[0]], global_time);
    return amx__playlist_wrap_unit(fmod(offset, length) / length);
}

/* Phase advance over dt at the first slot's speed, dt * speed / L mod 1. */
static double phase_advance(const amx_playlist *pl, const sync_group *group, double dt)
{
    double distance = dt * (double)pl->slots[group->slots[0]].speed;
    if (!(group->cycle > 0.0) || !isfinite(distance))
        return 0.0;
    return fmod(distance, group->cycle) / group->cycle;
}

static double next_phase(const amx_playlist *pl, int32_t g, const sync_group *group, double global_time)
{
    double phase = pl->group_phase[g];
    if (!pl->has_last_time || !(phase >= 0.0 && phase < 1.0))
        return start_phase(pl, group, global_time);
    return amx__playlist_wrap_unit(phase + phase_advance(pl, group, global_time - pl->last_global_time));
}

void amx__playlist_sync_times(amx_playlist *pl, double global_time, const float *weights, float *times,
                              bool *synced)
{
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++)
        synced[s] = false;
    for (int32_t g = 0; g < (int32_t)AMX_PLAYLIST_SLOT_COUNT; g++) {
        sync_group group;
        if (!gather_group(pl, g, weights, &group)) {
            pl->group_phase[g] = -1.0;
            continue;
        }
        double phase = next_phase(pl, g, &group, global_time);
        pl->group_phase[g] = phase;
        for (uint32_t i = 0; i < group.count; i++) {
            double length = (double)group.end[i] - (double)group.begin[i];
            times[group.slots[i]] = amx__playlist_repeat_time(group.begin[i], group.end[i], phase * length);
            synced[group.slots[i]] = true;
        }
    }
}
