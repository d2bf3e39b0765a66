/* Channel mixer: creation, animation set, channels, slots and weights.
 * Evaluation is in mixer_eval.c. Every failing call leaves the mixer as it was. */
#include <math.h>
#include <string.h>

#include "animation/animation_internal.h"
#include "mixer/mixer_internal.h"

/* ---- creation and the animation set ---- */

static void empty_all_slots(amx_mixer *mixer)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        mixer->slot_animation[s] = -1;
}

/* Forgets the templates (the channels, hence their weights, are gone). */
static void forget_templates(amx_mixer *mixer)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        mixer->slot_template[s] = -1;
        mixer->slot_template_invert[s] = false;
        mixer->slot_weights_state[s] = AMX__WEIGHTS_DEFAULT;
    }
}

amx_result amx_mixer_create(const amx_mixer_desc *desc, const amx_allocator *allocator, amx_mixer **out)
{
    amx_mixer_desc defaults = {NULL, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_allocator alloc;
    if (!desc)
        desc = &defaults;
    if (!out || (unsigned)desc->quat_blend >= (unsigned)AMX_QUAT_BLEND_COUNT || (desc->flags & ~AMX_MIXER_FILL_REST))
        return AMX_ERR_INVALID_ARGUMENT;
    if (!amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    amx_mixer *mixer = (amx_mixer *)amx__calloc(&alloc, sizeof *mixer, _Alignof(amx_mixer));
    if (!mixer)
        return AMX_ERR_OUT_OF_MEMORY;
    mixer->allocator = alloc;
    mixer->quat_blend = desc->quat_blend;
    mixer->flags = desc->flags;
    empty_all_slots(mixer);
    forget_templates(mixer);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        mixer->slot_weight[s] = 1.0f;
    if (desc->set) {
        amx_result r = amx_mixer_set_animation_set(mixer, desc->set);
        if (r != AMX_OK) {
            amx__free(&alloc, mixer, sizeof *mixer);
            return r;
        }
    }
    *out = mixer;
    return AMX_OK;
}

void amx_mixer_free(amx_mixer *mixer)
{
    if (!mixer)
        return;
    amx_allocator alloc = mixer->allocator;
    amx__mixer_unbind_all(mixer);
    amx__mixer_forget_compressed(mixer);
    amx__free(&alloc, mixer->channels, mixer->block_size);
    amx__free(&alloc, mixer, sizeof *mixer);
}

/* Block of one animation set: channels, then used[2] and to_eval[2] id arrays. */
static bool channel_block_size(uint32_t channels, size_t *ids_at, size_t *total)
{
    size_t offset = 0, start, size;
    return amx__size_mad(channels, sizeof(amx__mixer_channel), 0, &size) &&
           amx__size_carve(&offset, size, _Alignof(amx__mixer_channel), &start) &&
           amx__size_mad(channels, 4u * sizeof(uint32_t), 0, &size) &&
           amx__size_carve(&offset, size, _Alignof(uint32_t), ids_at) && (*total = offset, true);
}

amx_result amx_mixer_set_animation_set(amx_mixer *mixer, const amx_animation_set *set)
{
    if (!mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t count = amx_animation_set_channel_count(set);
    size_t ids_at = 0, total = 0;
    unsigned char *block = NULL;
    if (count > 0) {
        if (!channel_block_size(count, &ids_at, &total))
            return AMX_ERR_OUT_OF_MEMORY;
        block = (unsigned char *)amx__calloc(&mixer->allocator, total, _Alignof(max_align_t));
        if (!block)
            return AMX_ERR_OUT_OF_MEMORY;
    }
    amx__mixer_unbind_all(mixer);
    amx__mixer_forget_compressed(mixer);
    amx__free(&mixer->allocator, mixer->channels, mixer->block_size);
    mixer->set = set;
    mixer->channel_count = count;
    mixer->block_size = total;
    mixer->channels = (amx__mixer_channel *)block;
    uint32_t *ids = block ? (uint32_t *)(block + ids_at) : NULL;
    for (uint32_t list = 0; list < AMX__LIST_COUNT; list++) {
        mixer->used[list] = ids ? ids + (size_t)list * count : NULL;
        mixer->to_eval[list] = ids ? ids + (size_t)(2u + list) * count : NULL;
        mixer->used_count[list] = 0;
        mixer->to_eval_count[list] = 0;
    }
    empty_all_slots(mixer);
    forget_templates(mixer);
    mixer->lists_dirty = false;
    mixer->to_eval_dirty = false;
    mixer->has_detail_frame = false;
    return AMX_OK;
}

const amx_animation_set *amx_mixer_animation_set(const amx_mixer *mixer) { return mixer ? mixer->set : NULL; }

/* ---- channels ---- */

static amx__mixer_channel *find_channel(const amx_mixer *mixer, uint32_t channel)
{
    if (!mixer || channel >= mixer->channel_count)
        return NULL;
    amx__mixer_channel *ch = &mixer->channels[channel];
    return (ch->flags & AMX__CHANNEL_PRESENT) ? ch : NULL;
}

/* Channel id of the desc's name and its rest value, after every check. */
static amx_result check_channel(const amx_mixer *mixer, const amx_channel_desc *desc, uint32_t *id,
                                amx_value *rest)
{
    if (!desc->name || !desc->value || !desc->default_track || (unsigned)desc->delta >= (unsigned)AMX_DELTA_OP_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (amx_animation_set_find_channel2(mixer->set, desc->prefix, desc->name, id) != AMX_OK)
        return AMX_ERR_NOT_FOUND;
    amx_type type = amx_animation_set_channel_type(mixer->set, *id);
    if (desc->value->type != type || amx_track_get_type(desc->default_track) != type ||
        (desc->delta == AMX_DELTA_OP_MULTIPLY && type != AMX_TYPE_VEC3))
        return AMX_ERR_TYPE_MISMATCH;
    return amx_track_eval(desc->default_track, 0.0f, NULL, rest);
}

/* Channel weights of the slot changed (the bone bindings resolve them again). */
static void weights_changed(amx_mixer *mixer, uint32_t slot) { mixer->slot_weights_version[slot]++; }

static void all_weights_changed(amx_mixer *mixer)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        weights_changed(mixer, s);
}

/* Weight of a new channel in a slot: its weight in the slot's template when one
 * is applied (so channels added after the template get it too), else 1. */
static float template_weight_of(const amx_mixer *mixer, uint32_t slot, uint32_t channel)
{
    if (mixer->slot_template[slot] < 0)
        return 1.0f;
    uint32_t tpl = (uint32_t)mixer->slot_template[slot];
    const amx_weight_template *t = amx_animation_set_template(mixer->set, tpl);
    const uint32_t *channels = amx__animation_set_template_channels(mixer->set, tpl);
    for (uint32_t e = 0, n = amx_weight_template_count(t); e < n; e++) {
        if (channels[e] == channel) {
            float w = amx_weight_template_weight(t, e);
            return mixer->slot_template_invert[slot] ? 1.0f - w : w;
        }
    }
    return 1.0f;
}

/* The channel's additive operation: the desc's, or the rule of additive.h on
 * its full name (prefix + name, as the set spells it). */
static amx_delta_op delta_op_of(const amx_mixer *mixer, const amx_channel_desc *desc, uint32_t id)
{
    if (desc->delta != AMX_DELTA_OP_AUTO)
        return desc->delta;
    return amx_delta_op_of(amx_animation_set_channel_name(mixer->set, id),
                           amx_animation_set_channel_type(mixer->set, id));
}

amx_result amx_mixer_add_channel(amx_mixer *mixer, const amx_channel_desc *desc, uint32_t *out_id)
{
    uint32_t id;
    amx_value rest;
    if (!mixer || !desc)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result r = check_channel(mixer, desc, &id, &rest);
    if (r != AMX_OK)
        return r;
    amx__mixer_channel *ch = &mixer->channels[id];
    memset(ch, 0, sizeof *ch);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        ch->weights[s] = template_weight_of(mixer, s, id);
    ch->value = desc->value;
    ch->owner = desc->owner;
    ch->value_index = desc->value_index;
    ch->rest = rest;
    ch->flags = AMX__CHANNEL_PRESENT | AMX__CHANNEL_ENABLED | AMX__CHANNEL_LOD;
    if (desc->detail)
        ch->flags |= AMX__CHANNEL_DETAIL;
    if (rest.type == AMX_TYPE_QUAT && mixer->quat_blend == AMX_QUAT_BLEND_WEIGHTED_SUM)
        ch->flags |= AMX__CHANNEL_QUAT_SUM;
    if (delta_op_of(mixer, desc, id) == AMX_DELTA_OP_MULTIPLY)
        ch->flags |= AMX__CHANNEL_MULTIPLY;
    mixer->lists_dirty = true;
    all_weights_changed(mixer);
    amx__mixer_write(ch, &rest);
    if (out_id)
        *out_id = id;
    return AMX_OK;
}

amx_result amx_mixer_remove_channel(amx_mixer *mixer, uint32_t channel)
{
    amx__mixer_channel *ch = find_channel(mixer, channel);
    if (!ch)
        return AMX_ERR_NOT_FOUND;
    ch->flags = 0;
    ch->bones = NULL;
    mixer->lists_dirty = true;
    all_weights_changed(mixer);
    return AMX_OK;
}

void amx_mixer_reset_channels(amx_mixer *mixer)
{
    if (!mixer)
        return;
    amx__mixer_unbind_all(mixer);
    for (uint32_t c = 0; c < mixer->channel_count; c++)
        mixer->channels[c].flags = 0;
    mixer->lists_dirty = true;
    all_weights_changed(mixer);
}

bool amx_mixer_has_channel(const amx_mixer *mixer, uint32_t channel) { return find_channel(mixer, channel) != NULL; }

static amx_result set_channel_flag(amx_mixer *mixer, uint32_t channel, uint32_t flag, bool enable)
{
    amx__mixer_channel *ch = find_channel(mixer, channel);
    if (!ch)
        return AMX_ERR_NOT_FOUND;
    ch->flags = enable ? (ch->flags | flag) : (ch->flags & ~flag);
    mixer->to_eval_dirty = true;
    return AMX_OK;
}

amx_result amx_mixer_enable_channel(amx_mixer *mixer, uint32_t channel, bool enable)
{
    return set_channel_flag(mixer, channel, AMX__CHANNEL_ENABLED, enable);
}

amx_result amx_mixer_lod_enable_channel(amx_mixer *mixer, uint32_t channel, bool enable)
{
    return set_channel_flag(mixer, channel, AMX__CHANNEL_LOD, enable);
}

bool amx_mixer_is_channel_enabled(const amx_mixer *mixer, uint32_t channel)
{
    const amx__mixer_channel *ch = find_channel(mixer, channel);
    return ch && (ch->flags & AMX__CHANNEL_ENABLED);
}

bool amx_mixer_is_channel_lod_enabled(const amx_mixer *mixer, uint32_t channel)
{
    const amx__mixer_channel *ch = find_channel(mixer, channel);
    return ch && (ch->flags & AMX__CHANNEL_LOD);
}

amx_delta_op amx_mixer_channel_delta_op(const amx_mixer *mixer, uint32_t channel)
{
    const amx__mixer_channel *ch = find_channel(mixer, channel);
    if (!ch)
        return AMX_DELTA_OP_AUTO;
    return (ch->flags & AMX__CHANNEL_MULTIPLY) ? AMX_DELTA_OP_MULTIPLY : AMX_DELTA_OP_ADD;
}

/* ---- slots ---- */

static bool bad_slot(const amx_mixer *mixer, uint32_t slot) { return !mixer || slot >= AMX_MIXER_SLOT_COUNT; }

amx_result amx_mixer_set_slot_animation(amx_mixer *mixer, uint32_t slot, uint32_t animation)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (animation >= amx_animation_set_animation_count(mixer->set) || animation > (uint32_t)INT32_MAX)
        return AMX_ERR_INDEX_RANGE;
    if (mixer->slot_animation[slot] != (int32_t)animation) {
        amx_result r = amx__mixer_bones_prepare_slot(mixer, slot, animation);
        if (r != AMX_OK)
            return r;
        mixer->slot_animation[slot] = (int32_t)animation;
        mixer->lists_dirty = true;
    }
    return AMX_OK;
}

amx_result amx_mixer_empty_slot(amx_mixer *mixer, uint32_t slot)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (mixer->slot_animation[slot] >= 0) {
        mixer->slot_animation[slot] = -1;
        mixer->lists_dirty = true;
    }
    return AMX_OK;
}

void amx_mixer_reset_slots(amx_mixer *mixer)
{
    if (!mixer)
        return;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        (void)amx_mixer_empty_slot(mixer, s);
        (void)amx_mixer_set_slot_time(mixer, s, 0.0f);
        (void)amx_mixer_set_slot_weight(mixer, s, 1.0f);
        (void)amx_mixer_set_slot_additive(mixer, s, false);
        (void)amx_mixer_reset_template(mixer, s);
    }
}

int32_t amx_mixer_slot_animation(const amx_mixer *mixer, uint32_t slot)
{
    return bad_slot(mixer, slot) ? -1 : mixer->slot_animation[slot];
}

amx_result amx_mixer_set_slot_time(amx_mixer *mixer, uint32_t slot, float time)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(time))
        return AMX_ERR_NON_FINITE;
    mixer->slot_time[slot] = time;
    return AMX_OK;
}

amx_result amx_mixer_set_slot_weight(amx_mixer *mixer, uint32_t slot, float weight)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(weight))
        return AMX_ERR_NON_FINITE;
    mixer->slot_weight[slot] = weight;
    return AMX_OK;
}

amx_result amx_mixer_set_slot_additive(amx_mixer *mixer, uint32_t slot, bool additive)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    mixer->slot_additive[slot] = additive;
    return AMX_OK;
}

bool amx_mixer_slot_additive(const amx_mixer *mixer, uint32_t slot)
{
    return !bad_slot(mixer, slot) && mixer->slot_additive[slot];
}

float amx_mixer_slot_time(const amx_mixer *mixer, uint32_t slot)
{
    return bad_slot(mixer, slot) ? 0.0f : mixer->slot_time[slot];
}

float amx_mixer_slot_weight(const amx_mixer *mixer, uint32_t slot)
{
    return bad_slot(mixer, slot) ? 0.0f : mixer->slot_weight[slot];
}

/* ---- channel weights and templates ---- */

amx_result amx_mixer_set_channel_weight(amx_mixer *mixer, uint32_t slot, uint32_t channel, float weight)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!(isfinite(weight) && weight >= 0.0f))
        return AMX_ERR_INVALID_WEIGHT;
    amx__mixer_channel *ch = find_channel(mixer, channel);
    if (!ch)
        return AMX_ERR_NOT_FOUND;
    ch->weights[slot] = weight;
    mixer->slot_weights_state[slot] = AMX__WEIGHTS_CUSTOM;
    weights_changed(mixer, slot);
    return AMX_OK;
}

float amx_mixer_channel_weight(const amx_mixer *mixer, uint32_t slot, uint32_t channel)
{
    const amx__mixer_channel *ch = bad_slot(mixer, slot) ? NULL : find_channel(mixer, channel);
    return ch ? ch->weights[slot] : 0.0f;
}

static void reset_slot_weights(amx_mixer *mixer, uint32_t slot)
{
    weights_changed(mixer, slot);
    for (uint32_t c = 0; c < mixer->channel_count; c++)
        mixer->channels[c].weights[slot] = 1.0f;
}

amx_result amx_mixer_apply_template(amx_mixer *mixer, uint32_t slot, uint32_t tpl, bool invert)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    if (tpl >= amx_animation_set_template_count(mixer->set))
        return AMX_ERR_INDEX_RANGE;
    if (mixer->slot_weights_state[slot] == AMX__WEIGHTS_TEMPLATE && mixer->slot_template[slot] == (int32_t)tpl &&
        mixer->slot_template_invert[slot] == invert)
        return AMX_OK; /* already exactly these weights */
    const amx_weight_template *t = amx_animation_set_template(mixer->set, tpl);
    const uint32_t *channels = amx__animation_set_template_channels(mixer->set, tpl);
    uint32_t count = amx_weight_template_count(t);
    reset_slot_weights(mixer, slot);
    mixer->slot_template[slot] = (int32_t)tpl;
    mixer->slot_template_invert[slot] = invert;
    mixer->slot_weights_state[slot] = AMX__WEIGHTS_TEMPLATE;
    for (uint32_t e = 0; e < count; e++) {
        amx__mixer_channel *ch = channels[e] == AMX__NO_CHANNEL ? NULL : find_channel(mixer, channels[e]);
        float w = amx_weight_template_weight(t, e);
        if (ch)
            ch->weights[slot] = invert ? 1.0f - w : w;
    }
    return AMX_OK;
}

/* Entry e of tpl as a channel of the mixer (false when it names none) and its weight. */
static bool template_entry(const amx_mixer *mixer, const amx_weight_template *tpl, uint32_t e, bool invert,
                           uint32_t *channel, float *weight)
{
    if (amx_animation_set_find_channel(mixer->set, amx_weight_template_channel(tpl, e), channel) != AMX_OK ||
        !find_channel(mixer, *channel))
        return false;
    float w = amx_weight_template_weight(tpl, e);
    *weight = invert ? 1.0f - w : w;
    return true;
}

amx_result amx_mixer_template_channels(const amx_mixer *mixer, const amx_weight_template *tpl, bool invert,
                                       uint32_t *channels, float *weights, size_t capacity, size_t *count)
{
    if (!mixer || !tpl || !count || (capacity > 0 && (!channels || !weights)))
        return AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    size_t n = 0;
    for (uint32_t e = 0, total = amx_weight_template_count(tpl); e < total; e++) {
        uint32_t channel;
        float w;
        if (!template_entry(mixer, tpl, e, invert, &channel, &w))
            continue;
        if (n < capacity)
            channels[n] = channel, weights[n] = w;
        n++;
    }
    *count = n;
    return AMX_OK;
}

amx_result amx_mixer_apply_weights(amx_mixer *mixer, uint32_t slot, const amx_weight_template *tpl, bool invert)
{
    if (bad_slot(mixer, slot) || !tpl)
        return mixer && tpl ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (!mixer->set)
        return AMX_ERR_NO_ANIMATION_SET;
    reset_slot_weights(mixer, slot);
    for (uint32_t e = 0, n = amx_weight_template_count(tpl); e < n; e++) {
        uint32_t channel;
        float w;
        if (template_entry(mixer, tpl, e, invert, &channel, &w))
            mixer->channels[channel].weights[slot] = w;
    }
    mixer->slot_template[slot] = -1;
    mixer->slot_template_invert[slot] = false;
    mixer->slot_weights_state[slot] = AMX__WEIGHTS_CUSTOM; /* not a template of the set */
    return AMX_OK;
}

amx_result amx_mixer_reset_template(amx_mixer *mixer, uint32_t slot)
{
    if (bad_slot(mixer, slot))
        return mixer ? AMX_ERR_INDEX_RANGE : AMX_ERR_INVALID_ARGUMENT;
    if (mixer->slot_weights_state[slot] != AMX__WEIGHTS_DEFAULT)
        reset_slot_weights(mixer, slot);
    mixer->slot_template[slot] = -1;
    mixer->slot_template_invert[slot] = false;
    mixer->slot_weights_state[slot] = AMX__WEIGHTS_DEFAULT;
    return AMX_OK;
}

int32_t amx_mixer_slot_template(const amx_mixer *mixer, uint32_t slot, bool *invert)
{
    if (bad_slot(mixer, slot))
        return -1;
    if (invert)
        *invert = mixer->slot_template_invert[slot];
    return mixer->slot_template[slot];
}
