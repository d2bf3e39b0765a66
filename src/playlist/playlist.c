/* Play list state: initialisation, validated setters, and the two per-slot
 * formulas (local time with its wrap modes, fade weight). */
#include <float.h>
#include <math.h>

#include "playlist/playlist_internal.h"

/* Below this smoothness the fade is exactly linear (as the original). */
#define SMOOTHNESS_EPSILON 1e-4f

void amx__playlist_slot_reset(amx_playlist_slot *slot)
{
    slot->animation = -1;
    slot->weight_template = -1;
    slot->invert_template = false;
    slot->time_origin = 0.0;
    slot->speed = 1.0f;
    slot->start_weight = 1.0f;
    slot->start_time = 0.0;
    slot->end_weight = 1.0f;
    slot->end_time = 0.0;
    slot->smoothness = 0.0f;
    slot->wrap = AMX_WRAP_MODE_CLAMP;
    slot->sync_group = -1;
    slot->release = false;
    slot->additive = false;
}

void amx_playlist_clear(amx_playlist *pl)
{
    if (!pl)
        return;
    for (uint32_t s = 0; s < AMX_PLAYLIST_SLOT_COUNT; s++) {
        amx__playlist_slot_reset(&pl->slots[s]);
        pl->group_phase[s] = -1.0;
    }
    pl->last_global_time = 0.0;
    pl->has_last_time = false;
}

void amx_playlist_init(amx_playlist *pl, const amx_animation_set *set)
{
    if (!pl)
        return;
    pl->set = set;
    amx_playlist_clear(pl);
}

bool amx__playlist_anim_range(const amx_playlist *pl, int32_t animation, float *begin, float *end)
{
    if (!pl->set || animation < 0 || (uint32_t)animation >= amx_animation_set_animation_count(pl->set))
        return false;
    const amx_animation *anim = amx_animation_set_animation(pl->set, (uint32_t)animation);
    *begin = amx_animation_begin(anim);
    *end = amx_animation_end(anim);
    return true;
}

/* ---- setters ---- */

/* The slot, or NULL with *r set to the error. */
static amx_playlist_slot *slot_at(amx_playlist *pl, uint32_t slot, amx_result *r)
{
    if (!pl) {
        *r = AMX_ERR_INVALID_ARGUMENT;
        return NULL;
    }
    if (slot >= AMX_PLAYLIST_SLOT_COUNT) {
        *r = AMX_ERR_INDEX_RANGE;
        return NULL;
    }
    *r = AMX_OK;
    return &pl->slots[slot];
}

/* -1 (none) or an index below count. */
static bool valid_index(int32_t index, uint32_t count) { return index == -1 || (index >= 0 && (uint32_t)index < count); }

amx_result amx_playlist_set_animation(amx_playlist *pl, uint32_t slot, int32_t animation)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!valid_index(animation, pl->set ? amx_animation_set_animation_count(pl->set) : 0u))
        return AMX_ERR_INDEX_RANGE;
    s->animation = animation;
    s->release = false;
    return AMX_OK;
}

amx_result amx_playlist_set_template(amx_playlist *pl, uint32_t slot, int32_t weight_template, bool invert)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!valid_index(weight_template, pl->set ? amx_animation_set_template_count(pl->set) : 0u))
        return AMX_ERR_INDEX_RANGE;
    s->weight_template = weight_template;
    s->invert_template = invert;
    return AMX_OK;
}

amx_result amx_playlist_set_time_origin(amx_playlist *pl, uint32_t slot, double origin)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(origin))
        return AMX_ERR_NON_FINITE;
    s->time_origin = origin;
    return AMX_OK;
}

amx_result amx_playlist_set_speed(amx_playlist *pl, uint32_t slot, float speed)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(speed))
        return AMX_ERR_NON_FINITE;
    s->speed = speed;
    return AMX_OK;
}

amx_result amx_playlist_set_start_weight(amx_playlist *pl, uint32_t slot, float weight, double time)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(weight) || !isfinite(time))
        return AMX_ERR_NON_FINITE;
    s->start_weight = weight;
    s->start_time = time;
    return AMX_OK;
}

amx_result amx_playlist_set_end_weight(amx_playlist *pl, uint32_t slot, float weight, double time)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(weight) || !isfinite(time))
        return AMX_ERR_NON_FINITE;
    s->end_weight = weight;
    s->end_time = time;
    s->release = false;
    return AMX_OK;
}

amx_result amx_playlist_set_weight(amx_playlist *pl, uint32_t slot, float weight)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(weight))
        return AMX_ERR_NON_FINITE;
    s->start_weight = s->end_weight = weight;
    s->start_time = s->end_time = 0.0;
    s->release = false;
    return AMX_OK;
}

amx_result amx_playlist_set_smoothness(amx_playlist *pl, uint32_t slot, float smoothness)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (!isfinite(smoothness))
        return AMX_ERR_NON_FINITE;
    if (smoothness < 0.0f || smoothness > 1.0f)
        return AMX_ERR_VALUE_RANGE;
    s->smoothness = smoothness;
    return AMX_OK;
}

amx_result amx_playlist_set_wrap_mode(amx_playlist *pl, uint32_t slot, amx_wrap_mode mode)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if ((unsigned)mode >= (unsigned)AMX_WRAP_MODE_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    s->wrap = mode;
    return AMX_OK;
}

amx_result amx_playlist_set_sync_group(amx_playlist *pl, uint32_t slot, int32_t group)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    if (group < -1 || group >= (int32_t)AMX_PLAYLIST_SLOT_COUNT)
        return AMX_ERR_INVALID_ARGUMENT;
    s->sync_group = group;
    return AMX_OK;
}

amx_result amx_playlist_set_additive(amx_playlist *pl, uint32_t slot, bool additive)
{
    amx_result r;
    amx_playlist_slot *s = slot_at(pl, slot, &r);
    if (!s)
        return r;
    s->additive = additive;
    return AMX_OK;
}

/* ---- local time ---- */

double amx__playlist_slot_offset(const amx_playlist_slot *slot, double global_time)
{
    return (global_time - slot->time_origin) * (double)slot->speed;
}

double amx__playlist_wrap_unit(double x)
{
    if (!isfinite(x))
        return 0.0;
    double p = x - floor(x);
    return p < 1.0 ? p : 0.0; /* x just below an integer can round up to 1 */
}

float amx__playlist_repeat_time(float begin, float end, double offset)
{
    double length = (double)end - (double)begin;
    if (!(length > 0.0) || !isfinite(offset))
        return begin;
    double r = fmod(offset, length); /* exact; sign of offset */
    if (r < 0.0)
        r += length;
    float t = (float)((double)begin + r);
    return t < end ? t : begin; /* r + length, or the float rounding, can reach end */
}

/* begin + offset, within float range (DISABLE returns it unwrapped). */
static float unwrapped_time(float begin, double offset)
{
    double t = (double)begin + offset;
    if (t > (double)FLT_MAX)
        return FLT_MAX;
    if (t < -(double)FLT_MAX)
        return -FLT_MAX;
    return (float)t;
}

static float clamped_time(float begin, float end, double offset)
{
    double t = (double)begin + offset;
    if (!(t > (double)begin))
        return begin;
    return t < (double)end ? (float)t : end;
}

float amx_playlist_local_time(const amx_playlist *pl, uint32_t slot, double global_time)
{
    float begin, end;
    if (!pl || slot >= AMX_PLAYLIST_SLOT_COUNT ||
        !amx__playlist_anim_range(pl, pl->slots[slot].animation, &begin, &end))
        return 0.0f;
    const amx_playlist_slot *s = &pl->slots[slot];
    double offset = amx__playlist_slot_offset(s, global_time);
    switch (s->wrap) {
    case AMX_WRAP_MODE_CLAMP:
        return clamped_time(begin, end, offset);
    case AMX_WRAP_MODE_REPEAT:
        return amx__playlist_repeat_time(begin, end, offset);
    case AMX_WRAP_MODE_DISABLE:
    case AMX_WRAP_MODE_COUNT:
    default:
        return unwrapped_time(begin, offset);
    }
}

/* ---- weight ---- */

/* w0 until t0, w1 from t1, between them lin + smoothness (smoothstep - lin). */
static float fade_weight(double t0, double t1, double t, float w0, float w1, float smoothness)
{
    if (t <= t0)
        return w0;
    if (t >= t1)
        return w1;
    double x = (t - t0) / (t1 - t0);
    if (!(x > 0.0)) /* defensive: t1 - t0 overflowed */
        x = 0.0;
    else if (x > 1.0)
        x = 1.0;
    double dw = (double)w1 - (double)w0;
    double lin = (double)w0 + dw * x;
    if (smoothness < SMOOTHNESS_EPSILON)
        return (float)lin;
    double smooth = (double)w0 + dw * x * x * (3.0 - 2.0 * x);
    return (float)(lin + (double)smoothness * (smooth - lin));
}

float amx_playlist_weight(const amx_playlist *pl, uint32_t slot, double global_time)
{
    if (!pl || slot >= AMX_PLAYLIST_SLOT_COUNT)
        return 0.0f;
    const amx_playlist_slot *s = &pl->slots[slot];
    return fade_weight(s->start_time, s->end_time, global_time, s->start_weight, s->end_weight, s->smoothness);
}
