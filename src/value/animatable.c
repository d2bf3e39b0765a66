/* Animatable objects: value arrays, touch flags with upward propagation, and
 * registration of the values as mixer channels.
 *
 * Flag bits: 0 = owner, 1 + i = value i, 1 + value_count + c = child bit c. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "animix/animatable.h"
#include "animix/mixer.h"
#include "animix/track.h"
#include "internal.h"
#include "value/animatable_internal.h"

#define OWNER_BIT AMX__OWNER_BIT
#define bit_set amx__bit_set
#define bit_test amx__bit_test
#define value_bit amx__value_bit
#define child_bit amx__child_bit

static uint32_t flag_word_count(const amx_animatable *a)
{
    return AMX_ANIMATABLE_FLAG_WORDS(a->value_count, a->child_bit_count);
}

/* ---- propagation ---- */

/* Walks up from a: on each ancestor sets the child bit the level below is
 * attached with, and the owner bit; stops at the first ancestor that already
 * had that (its own level's) bit set, as its ancestors are flagged already. */
static void propagate_up(amx_animatable *a)
{
    amx_animatable *below = a;
    amx_animatable *above = a->parent;
    while (above) {
        uint32_t bit = child_bit(above, below->parent_child_bit);
        if (bit_test(above->flags, bit))
            return;
        bit_set(above->flags, bit);
        bit_set(above->flags, OWNER_BIT);
        below = above;
        above = above->parent;
    }
}

void amx_animatable_touch(amx_animatable *a, uint32_t value_index)
{
    if (!a || value_index >= a->value_count)
        return;
    bit_set(a->flags, value_bit(value_index));
    bit_set(a->flags, OWNER_BIT);
    propagate_up(a);
}

void amx_animatable_touch_child(amx_animatable *a, uint32_t child)
{
    if (!a || child >= a->child_bit_count)
        return;
    bit_set(a->flags, child_bit(a, child));
    bit_set(a->flags, OWNER_BIT);
    propagate_up(a);
}

bool amx_animatable_is_touched(const amx_animatable *a, uint32_t value_index)
{
    return a && value_index < a->value_count && bit_test(a->flags, value_bit(value_index));
}

bool amx_animatable_is_child_touched(const amx_animatable *a, uint32_t child)
{
    return a && child < a->child_bit_count && bit_test(a->flags, child_bit(a, child));
}

bool amx_animatable_any_touched(const amx_animatable *a) { return a && bit_test(a->flags, OWNER_BIT); }

void amx_animatable_clear_flags(amx_animatable *a)
{
    if (a)
        memset(a->flags, 0, (size_t)flag_word_count(a) * sizeof a->flags[0]);
}

/* ---- init ---- */

static amx_result check_desc_arrays(const amx_animatable_desc *desc, amx_error *err)
{
    if (desc->value_count > 0 && (!desc->values || !desc->value_names || !desc->default_tracks))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animatable: values, value_names or default_tracks missing");
    /* Bit count 1 + values + child bits must fit in uint32 with room to round up. */
    uint64_t bits = 1u + (uint64_t)desc->value_count + (uint64_t)desc->child_bit_count;
    if (bits > (uint64_t)UINT32_MAX - 31u)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animatable: %llu flag bits is too many",
                         (unsigned long long)bits);
    uint32_t words_needed = AMX_ANIMATABLE_FLAG_WORDS(desc->value_count, desc->child_bit_count);
    if (!desc->flags || desc->flag_words < words_needed)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animatable: flags needs %u words, got %u",
                         (unsigned)words_needed, desc->flags ? (unsigned)desc->flag_words : 0u);
    return AMX_OK;
}

static amx_result check_desc_values(const amx_animatable_desc *desc, amx_error *err)
{
    for (uint32_t i = 0; i < desc->value_count; i++) {
        const char *name = desc->value_names[i];
        if (!name || !desc->default_tracks[i])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animatable: value %u has no name or no default track",
                             (unsigned)i);
        amx_type want = desc->values[i].type;
        amx_type have = amx_track_get_type(desc->default_tracks[i]);
        if (want != have) {
            const char *want_name = amx_type_name(want);
            const char *have_name = amx_type_name(have);
            return amx__fail(err, AMX_ERR_TYPE_MISMATCH, "animatable: value '%s' is %s, its default track is %s",
                             name, want_name ? want_name : "invalid", have_name ? have_name : "invalid");
        }
    }
    return AMX_OK;
}

amx_result amx_animatable_init(amx_animatable *a, const amx_animatable_desc *desc, amx_error *err)
{
    if (!a || !desc)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animatable: NULL animatable or desc");
    amx_result r = check_desc_arrays(desc, err);
    if (r == AMX_OK)
        r = check_desc_values(desc, err);
    if (r != AMX_OK)
        return r;

    /* The rest values: a default track evaluates to its constant at any time. */
    for (uint32_t i = 0; i < desc->value_count; i++) {
        amx_value rest;
        r = amx_track_eval(desc->default_tracks[i], 0.0f, NULL, &rest);
        if (r != AMX_OK)
            return amx__fail(err, r, "animatable: default track of '%s' failed to evaluate", desc->value_names[i]);
        desc->values[i] = rest;
    }
    a->values = desc->values;
    a->value_names = desc->value_names;
    a->default_tracks = desc->default_tracks;
    a->value_count = desc->value_count;
    a->child_bit_count = desc->child_bit_count;
    a->flags = desc->flags;
    a->parent = NULL;
    a->parent_child_bit = 0;
    amx_animatable_clear_flags(a);
    return AMX_OK;
}

/* ---- hierarchy ---- */

/* True when candidate is a or one of a's ancestors. */
static bool is_self_or_ancestor(const amx_animatable *a, const amx_animatable *candidate)
{
    for (const amx_animatable *p = a; p; p = p->parent)
        if (p == candidate)
            return true;
    return false;
}

amx_result amx_animatable_set_parent(amx_animatable *child, amx_animatable *parent, uint32_t child_bit_index)
{
    if (!child)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!parent) {
        child->parent = NULL;
        child->parent_child_bit = 0;
        return AMX_OK;
    }
    if (child_bit_index >= parent->child_bit_count)
        return AMX_ERR_INDEX_RANGE;
    /* parent is child or below it exactly when child is parent or one of its ancestors. */
    if (is_self_or_ancestor(parent, child))
        return AMX_ERR_CYCLE;
    child->parent = parent;
    child->parent_child_bit = child_bit_index;
    if (amx_animatable_any_touched(child))
        propagate_up(child);
    return AMX_OK;
}

/* ---- mixer registration ---- */

amx_result amx_animatable_register(amx_animatable *a, amx_mixer *mixer, const char *prefix, bool detail,
                                   int32_t *out_channel_ids)
{
    if (!a || !mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    if (out_channel_ids)
        for (uint32_t i = 0; i < a->value_count; i++)
            out_channel_ids[i] = -1;
    for (uint32_t i = 0; i < a->value_count; i++) {
        amx_channel_desc channel;
        channel.prefix = prefix;
        channel.name = a->value_names[i];
        channel.value = &a->values[i];
        channel.default_track = a->default_tracks[i];
        channel.owner = a;
        channel.value_index = i;
        channel.detail = detail;
        channel.delta = AMX_DELTA_OP_AUTO; /* additive slots: "<prefix>scale" multiplies (additive.h) */
        uint32_t id = 0;
        amx_result r = amx_mixer_add_channel(mixer, &channel, &id);
        if (r == AMX_ERR_NOT_FOUND)
            continue;
        if (r != AMX_OK)
            return r;
        if (out_channel_ids)
            out_channel_ids[i] = (int32_t)id;
    }
    return AMX_OK;
}
