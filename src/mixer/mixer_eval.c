/* Channel mixer evaluation: used-channel lists and the per-channel blend.
 *
 * Per channel, with the active slots in index order and b = channel weight *
 * slot weight (b == 0 skipped, S = sum of the earlier b):
 *   chain (all types but quaternions in weighted-sum mode):
 *     acc = v_0;  acc = blend(acc, v_k, S / (S + b_k))   (= sum(b v) / sum(b) for linear types)
 *   quaternion weighted sum:
 *     acc = sum(b_k * align(q_k, acc)), result normalise(acc)
 * A lone contributor is written unchanged; no contributor writes the rest value;
 * AMX_MIXER_FILL_REST adds the rest value with weight 1 - S when S < 1.
 * Additive slots are not in the above: their deltas are applied to its result,
 * in slot order (additive_internal.h), before the one write.
 * Weights are combined in double so that no product or sum of finite floats
 * overflows. Nothing here allocates. */
#include <math.h>

#include "animation/additive_internal.h"
#include "animation/animation_internal.h"
#include "kernel/kernel_dquat.h"
#include "mixer/mixer_internal.h"

/* ---- used-channel lists ---- */

/* Merge cursor over one slot's animation: its tracks' channel ids ascend. */
typedef struct slot_tracks {
    const uint32_t *channels;
    const amx__named_track *entries;
    uint32_t count, pos;
} slot_tracks;

static void open_slot_tracks(const amx_mixer *mixer, slot_tracks *slots)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        slot_tracks *st = &slots[s];
        int32_t anim = mixer->slot_animation[s];
        st->pos = 0;
        st->count = 0;
        if (anim < 0)
            continue;
        const amx_animation *a = amx_animation_set_animation(mixer->set, (uint32_t)anim);
        st->channels = amx__animation_set_track_channels(mixer->set, (uint32_t)anim);
        st->entries = amx__animation_entries(a);
        st->count = amx_animation_track_count(a);
    }
}

/* Sets each slot's track for channel c (NULL when its animation lacks it; the
 * cursor restarts when the track changes). True when some slot has a track.
 * Channels must be visited in increasing id order. */
static bool resolve_tracks(amx__mixer_channel *ch, uint32_t c, slot_tracks *slots)
{
    bool animated = false;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        slot_tracks *st = &slots[s];
        const amx_track *track = NULL;
        while (st->pos < st->count && st->channels[st->pos] < c)
            st->pos++;
        if (st->pos < st->count && st->channels[st->pos] == c) {
            track = st->entries[st->pos].track;
            animated = true;
        }
        if (track != ch->tracks[s]) {
            ch->tracks[s] = track;
            ch->cursors[s].key = 0;
        }
    }
    return animated;
}

static uint32_t list_of(const amx__mixer_channel *ch) { return (ch->flags & AMX__CHANNEL_DETAIL) ? 1u : 0u; }

/* Rebuilds the used lists; a channel leaving them is reset to its rest value. */
static void refresh_used_lists(amx_mixer *mixer)
{
    slot_tracks slots[AMX_MIXER_SLOT_COUNT];
    open_slot_tracks(mixer, slots);
    mixer->used_count[0] = mixer->used_count[1] = 0;
    for (uint32_t c = 0; c < mixer->channel_count; c++) {
        amx__mixer_channel *ch = &mixer->channels[c];
        if (!(ch->flags & AMX__CHANNEL_PRESENT))
            continue;
        if (resolve_tracks(ch, c, slots)) {
            uint32_t list = list_of(ch);
            ch->flags |= AMX__CHANNEL_LISTED;
            mixer->used[list][mixer->used_count[list]++] = c;
        } else if (ch->flags & AMX__CHANNEL_LISTED) {
            ch->flags &= ~(uint32_t)AMX__CHANNEL_LISTED;
            amx__mixer_write(ch, &ch->rest);
        }
    }
    mixer->lists_dirty = false;
    mixer->to_eval_dirty = true;
}

static void refresh_eval_lists(amx_mixer *mixer)
{
    const uint32_t enabled = AMX__CHANNEL_ENABLED | AMX__CHANNEL_LOD;
    for (uint32_t list = 0; list < AMX__LIST_COUNT; list++) {
        uint32_t n = 0;
        for (uint32_t i = 0; i < mixer->used_count[list]; i++) {
            uint32_t c = mixer->used[list][i];
            uint32_t flags = mixer->channels[c].flags;
            if ((flags & enabled) == enabled && !(flags & AMX__CHANNEL_BONE))
                mixer->to_eval[list][n++] = c;
        }
        mixer->to_eval_count[list] = n;
    }
    amx__mixer_bones_refresh(mixer);
    mixer->to_eval_dirty = false;
}

void amx__mixer_refresh(amx_mixer *mixer)
{
    if (mixer->lists_dirty)
        refresh_used_lists(mixer);
    if (mixer->to_eval_dirty)
        refresh_eval_lists(mixer);
}

/* ---- blending ---- */

static void add_slot(amx__slot_list *list, const amx_mixer *mixer, uint32_t s)
{
    list->slot[list->count] = s;
    list->time[list->count] = mixer->slot_time[s];
    list->weight[list->count] = (double)mixer->slot_weight[s];
    list->count++;
}

/* Fills act; returns the number of active slots of both kinds. */
static uint32_t collect_amx__active_slots(const amx_mixer *mixer, amx__active_slots *act)
{
    act->normal.count = act->additive.count = 0;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        if (mixer->slot_animation[s] < 0 || !(mixer->slot_weight[s] > 0.0f))
            continue;
        add_slot(mixer->slot_additive[s] ? &act->additive : &act->normal, mixer, s);
    }
    return act->normal.count + act->additive.count;
}

/* Value of the channel's track for slot s at time t (the rest value without a track). */
static void sample_slot(amx__mixer_channel *ch, uint32_t s, float t, amx_value *out)
{
    const amx_track *track = ch->tracks[s];
    if (!track || amx_track_eval(track, t, &ch->cursors[s], out) != AMX_OK)
        *out = ch->rest;
}

/* The seed's chained normalised blend through amx_value_blend, into *out. */
static void blend_chain(amx__mixer_channel *ch, const amx__slot_list *act, bool fill_rest, amx_value *out)
{
    amx_value acc, sample;
    double sum = 0.0;
    for (uint32_t i = 0; i < act->count; i++) {
        uint32_t s = act->slot[i];
        double b = (double)ch->weights[s] * act->weight[i];
        if (b == 0.0)
            continue;
        if (sum == 0.0) {
            sample_slot(ch, s, act->time[i], &acc);
        } else {
            sample_slot(ch, s, act->time[i], &sample);
            (void)amx_value_blend(&acc, &sample, (float)(sum / (sum + b)));
        }
        sum += b;
    }
    if (sum == 0.0)
        acc = ch->rest;
    else if (fill_rest && sum < 1.0)
        (void)amx_value_blend(&acc, &ch->rest, (float)sum);
    *out = acc;
}

/* Order-independent quaternion blend: normalised sum of hemisphere-aligned b * q, into *out. */
static void blend_quat_sum(amx__mixer_channel *ch, const amx__slot_list *act, bool fill_rest, amx_value *out)
{
    amx__dquat_sum acc = amx__dquat_sum_empty();
    amx_value sample;
    for (uint32_t i = 0; i < act->count; i++) {
        uint32_t s = act->slot[i];
        double b = (double)ch->weights[s] * act->weight[i];
        if (b == 0.0)
            continue;
        sample_slot(ch, s, act->time[i], &sample);
        amx__dquat_sum_add(&acc, sample.as.q, b);
    }
    if (acc.count == 0) {
        *out = ch->rest;
        return;
    }
    if (fill_rest && acc.weight < 1.0)
        amx__dquat_sum_add(&acc, ch->rest.as.q, 1.0 - acc.weight);
    out->type = AMX_TYPE_QUAT;
    out->as.q = amx__dquat_sum_result(&acc);
}

/* Applies the deltas of the additive slots to v, in slot order (additive.h):
 * a slot without the channel's track, or with b == 0, adds nothing. */
static void add_deltas(amx__mixer_channel *ch, const amx__slot_list *act, amx_value *v)
{
    if (v->type == AMX_TYPE_BOOL || v->type == AMX_TYPE_STRING)
        return;
    amx_delta_op op = (ch->flags & AMX__CHANNEL_MULTIPLY) ? AMX_DELTA_OP_MULTIPLY : AMX_DELTA_OP_ADD;
    for (uint32_t i = 0; i < act->count; i++) {
        uint32_t s = act->slot[i];
        double b = (double)ch->weights[s] * act->weight[i];
        amx_value delta;
        if (b == 0.0 || !ch->tracks[s] ||
            amx_track_eval(ch->tracks[s], act->time[i], &ch->cursors[s], &delta) != AMX_OK)
            continue;
        amx__additive_apply(v, &delta, op, b);
    }
}

void amx__mixer_blend_channel(amx__mixer_channel *ch, const amx__active_slots *act, bool fill_rest)
{
    amx_value v;
    if (ch->flags & AMX__CHANNEL_QUAT_SUM)
        blend_quat_sum(ch, &act->normal, fill_rest, &v);
    else
        blend_chain(ch, &act->normal, fill_rest, &v);
    if (act->additive.count > 0)
        add_deltas(ch, &act->additive, &v);
    amx__mixer_write(ch, &v);
}

static void eval_ids(amx_mixer *mixer, const uint32_t *ids, size_t count, const amx__active_slots *act)
{
    bool fill_rest = (mixer->flags & AMX_MIXER_FILL_REST) != 0;
    for (size_t i = 0; i < count; i++)
        amx__mixer_blend_channel(&mixer->channels[ids[i]], act, fill_rest);
}

/* ---- public evaluation ---- */

void amx_mixer_eval(amx_mixer *mixer, uint32_t lists)
{
    amx__active_slots act;
    if (!mixer || !mixer->set)
        return;
    amx__mixer_refresh(mixer);
    if (collect_amx__active_slots(mixer, &act) == 0)
        return;
    if (lists & AMX_EVAL_GLOBAL)
        eval_ids(mixer, mixer->to_eval[0], mixer->to_eval_count[0], &act);
    if (lists & AMX_EVAL_DETAIL) {
        eval_ids(mixer, mixer->to_eval[1], mixer->to_eval_count[1], &act);
        amx__mixer_bones_eval(mixer, &act);
    }
}

void amx_mixer_eval_detail(amx_mixer *mixer, int64_t frame)
{
    if (!mixer)
        return;
    if (frame >= 0 && mixer->has_detail_frame && mixer->detail_frame == frame)
        return;
    mixer->has_detail_frame = frame >= 0;
    mixer->detail_frame = frame;
    amx_mixer_eval(mixer, AMX_EVAL_DETAIL);
}

amx_result amx_mixer_eval_channels(amx_mixer *mixer, const uint32_t *channels, size_t count)
{
    amx__active_slots act;
    if (!mixer || (count > 0 && !channels))
        return AMX_ERR_INVALID_ARGUMENT;
    for (size_t i = 0; i < count; i++)
        if (!amx_mixer_has_channel(mixer, channels[i]))
            return AMX_ERR_NOT_FOUND;
    if (!mixer->set)
        return AMX_OK;
    amx__mixer_refresh(mixer);
    if (collect_amx__active_slots(mixer, &act) > 0)
        eval_ids(mixer, channels, count, &act);
    return AMX_OK;
}

void amx_mixer_used_channels(amx_mixer *mixer, uint32_t list, const uint32_t **channels, size_t *count)
{
    const uint32_t *ids = NULL;
    size_t n = 0;
    if (mixer && (list == AMX_EVAL_GLOBAL || list == AMX_EVAL_DETAIL)) {
        amx__mixer_refresh(mixer);
        uint32_t index = list == AMX_EVAL_DETAIL ? 1u : 0u;
        ids = mixer->used[index];
        n = mixer->used_count[index];
    }
    if (channels)
        *channels = ids;
    if (count)
        *count = n;
}
