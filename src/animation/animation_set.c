/* Animation sets: animations and templates by name, and the channels (sorted
 * union of all track names).
 *
 * Creation sorts every (track name, animation, track) triple once in a scratch
 * array: equal names are adjacent, so one walk numbers the channels, checks
 * their types and gives each track its channel id. Everything kept lives in one
 * block; channel names point into the animations (owned by the set). */
#include <stdlib.h>
#include <string.h>

#include "animation/animation_internal.h"
#include "internal.h"

struct amx_animation_set {
    amx_allocator allocator;
    size_t block_size;
    amx_animation **animations;       /* [animation_count], creation order */
    uint32_t *animation_order;        /* [animation_count], indices sorted by name */
    amx_weight_template **templates;  /* [template_count], creation order */
    uint32_t *template_order;         /* [template_count], indices sorted by name */
    const char **channel_names;       /* [channel_count], sorted */
    amx_type *channel_types;          /* [channel_count] */
    size_t *track_channels_at;        /* [animation_count], offset in track_channels */
    uint32_t *track_channels;         /* [total tracks], per animation parallel to its tracks */
    size_t *template_channels_at;     /* [template_count], offset in template_channels */
    uint32_t *template_channels;      /* [total template entries], id or AMX__NO_CHANNEL */
    uint32_t animation_count, template_count, channel_count;
};

/* Scratch entry: a name, the object it belongs to and an item of that object. */
typedef struct named_ref {
    const char *name;
    uint32_t object, item;
} named_ref;

/* Sizes gathered before allocating the block. */
typedef struct set_counts {
    size_t tracks, template_entries, scratch;
    uint32_t channels;
} set_counts;

typedef struct set_layout {
    size_t animations, animation_order, templates, template_order, channel_names, channel_types;
    size_t track_channels_at, track_channels, template_channels_at, template_channels, total;
} set_layout;

static int compare_refs(const void *a, const void *b)
{
    const named_ref *x = (const named_ref *)a, *y = (const named_ref *)b;
    int c = strcmp(x->name, y->name);
    if (c != 0)
        return c;
    return x->object < y->object ? -1 : x->object > y->object ? 1 : 0;
}

static amx_result validate_desc(const amx_animation_set_desc *desc, amx_error *err)
{
    if ((desc->animation_count > 0 && !desc->animations) || (desc->template_count > 0 && !desc->templates))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: missing arrays");
    for (uint32_t i = 0; i < desc->animation_count; i++)
        if (!desc->animations[i])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: animation %u is NULL", i);
    for (uint32_t i = 0; i < desc->template_count; i++)
        if (!desc->templates[i])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: template %u is NULL", i);
    return AMX_OK;
}

/* Totals of tracks and template entries, and the scratch size; false on overflow. */
static bool count_items(const amx_animation_set_desc *desc, set_counts *counts)
{
    size_t tracks = 0, entries = 0;
    for (uint32_t a = 0; a < desc->animation_count; a++) {
        size_t n = amx_animation_track_count(desc->animations[a]);
        if (n > SIZE_MAX - tracks)
            return false;
        tracks += n;
    }
    for (uint32_t t = 0; t < desc->template_count; t++) {
        size_t n = amx_weight_template_count(desc->templates[t]);
        if (n > SIZE_MAX - entries)
            return false;
        entries += n;
    }
    counts->tracks = tracks;
    counts->template_entries = entries;
    counts->scratch = tracks;
    if (counts->scratch < desc->animation_count)
        counts->scratch = desc->animation_count;
    if (counts->scratch < desc->template_count)
        counts->scratch = desc->template_count;
    return true;
}

/* Fills refs with every (track name, animation, track) and sorts them by name. */
static void sort_track_refs(const amx_animation_set_desc *desc, named_ref *refs, size_t n)
{
    size_t at = 0;
    for (uint32_t a = 0; a < desc->animation_count; a++) {
        const amx__named_track *entries = amx__animation_entries(desc->animations[a]);
        uint32_t count = amx_animation_track_count(desc->animations[a]);
        for (uint32_t t = 0; t < count; t++)
            refs[at++] = (named_ref){entries[t].name, a, t};
    }
    if (n > 1)
        qsort(refs, n, sizeof *refs, compare_refs);
}

static amx_type ref_type(amx_animation *const *animations, const named_ref *ref)
{
    return amx_track_get_type(amx_animation_track(animations[ref->object], ref->item));
}

static bool starts_channel(const named_ref *refs, size_t i)
{
    return i == 0 || strcmp(refs[i - 1].name, refs[i].name) != 0;
}

/* Counts the channels of the sorted refs; AMX_ERR_TYPE_MISMATCH when a name has two types. */
static amx_result count_channels(const amx_animation_set_desc *desc, const named_ref *refs, size_t n,
                                 uint32_t *out, amx_error *err)
{
    size_t channels = 0;
    for (size_t i = 0; i < n; i++) {
        if (starts_channel(refs, i)) {
            channels++;
            continue;
        }
        amx_type before = ref_type(desc->animations, &refs[i - 1]), type = ref_type(desc->animations, &refs[i]);
        if (before != type)
            return amx__fail(err, AMX_ERR_TYPE_MISMATCH,
                             "animation set: channel '%s' is %s in animation '%s' and %s in '%s'", refs[i].name,
                             amx_type_name(before), amx_animation_name(desc->animations[refs[i - 1].object]),
                             amx_type_name(type), amx_animation_name(desc->animations[refs[i].object]));
    }
    if (channels > AMX_ANIMATION_SET_MAX_CHANNELS)
        return amx__fail(err, AMX_ERR_LIMIT, "animation set: %zu channels, more than %u", channels,
                         AMX_ANIMATION_SET_MAX_CHANNELS);
    *out = (uint32_t)channels;
    return AMX_OK;
}

/* Carves an array of count elements of one type; false on overflow. */
static bool carve_array(size_t *offset, size_t count, size_t elem, size_t align, size_t *at)
{
    size_t size;
    return amx__size_mad(count, elem, 0, &size) && amx__size_carve(offset, size, align, at);
}

#define CARVE(field, count, type) carve_array(&off, (count), sizeof(type), _Alignof(type), &l->field)

static bool compute_layout(const amx_animation_set_desc *desc, const set_counts *c, set_layout *l)
{
    size_t off = sizeof(amx_animation_set);
    bool ok = CARVE(animations, desc->animation_count, amx_animation *) &&
              CARVE(animation_order, desc->animation_count, uint32_t) &&
              CARVE(templates, desc->template_count, amx_weight_template *) &&
              CARVE(template_order, desc->template_count, uint32_t) &&
              CARVE(channel_names, c->channels, const char *) && CARVE(channel_types, c->channels, amx_type) &&
              CARVE(track_channels_at, desc->animation_count, size_t) &&
              CARVE(track_channels, c->tracks, uint32_t) &&
              CARVE(template_channels_at, desc->template_count, size_t) &&
              CARVE(template_channels, c->template_entries, uint32_t);
    l->total = off;
    return ok;
}

#undef CARVE

static void place_arrays(amx_animation_set *set, unsigned char *block, const set_layout *l)
{
    set->animations = (amx_animation **)(block + l->animations);
    set->animation_order = (uint32_t *)(block + l->animation_order);
    set->templates = (amx_weight_template **)(block + l->templates);
    set->template_order = (uint32_t *)(block + l->template_order);
    set->channel_names = (const char **)(block + l->channel_names);
    set->channel_types = (amx_type *)(block + l->channel_types);
    set->track_channels_at = (size_t *)(block + l->track_channels_at);
    set->track_channels = (uint32_t *)(block + l->track_channels);
    set->template_channels_at = (size_t *)(block + l->template_channels_at);
    set->template_channels = (uint32_t *)(block + l->template_channels);
}

/* Numbers the channels in sorted order and records each track's channel id. */
static void assign_channels(amx_animation_set *set, const named_ref *refs, size_t n)
{
    size_t at = 0;
    for (uint32_t a = 0; a < set->animation_count; a++) {
        set->track_channels_at[a] = at;
        at += amx_animation_track_count(set->animations[a]);
    }
    uint32_t channel = 0;
    for (size_t i = 0; i < n; i++) {
        if (starts_channel(refs, i)) {
            channel = i == 0 ? 0u : channel + 1u;
            set->channel_names[channel] = refs[i].name;
            set->channel_types[channel] = ref_type(set->animations, &refs[i]);
        }
        set->track_channels[set->track_channels_at[refs[i].object] + refs[i].item] = channel;
    }
}

/* Sorts the filled refs[0..count) by name into order[]; AMX_ERR_DUPLICATE_NAME
 * when two names are equal. */
static amx_result order_by_name(named_ref *refs, uint32_t count, const char *what, uint32_t *order,
                                amx_error *err)
{
    if (count > 1)
        qsort(refs, count, sizeof *refs, compare_refs);
    for (uint32_t i = 0; i < count; i++) {
        if (i > 0 && strcmp(refs[i - 1].name, refs[i].name) == 0)
            return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "animation set: two %s named '%s'", what, refs[i].name);
        order[i] = refs[i].object;
    }
    return AMX_OK;
}

static amx_result order_objects(amx_animation_set *set, named_ref *scratch, amx_error *err)
{
    for (uint32_t i = 0; i < set->animation_count; i++)
        scratch[i] = (named_ref){amx_animation_name(set->animations[i]), i, 0};
    amx_result r = order_by_name(scratch, set->animation_count, "animations", set->animation_order, err);
    if (r != AMX_OK)
        return r;
    for (uint32_t i = 0; i < set->template_count; i++)
        scratch[i] = (named_ref){amx_weight_template_name(set->templates[i]), i, 0};
    return order_by_name(scratch, set->template_count, "templates", set->template_order, err);
}

/* Resolves every template entry to its channel id. */
static void resolve_templates(amx_animation_set *set)
{
    size_t at = 0;
    for (uint32_t t = 0; t < set->template_count; t++) {
        const amx_weight_template *tpl = set->templates[t];
        uint32_t count = amx_weight_template_count(tpl);
        set->template_channels_at[t] = at;
        for (uint32_t e = 0; e < count; e++) {
            uint32_t channel;
            if (amx_animation_set_find_channel(set, amx_weight_template_channel(tpl, e), &channel) != AMX_OK)
                channel = AMX__NO_CHANNEL;
            set->template_channels[at++] = channel;
        }
    }
}

/* Sorts the tracks in scratch, counts the channels, then lays out the block. */
static amx_result plan_set(const amx_animation_set_desc *desc, named_ref *scratch, set_counts *counts,
                           set_layout *layout, amx_error *err)
{
    sort_track_refs(desc, scratch, counts->tracks);
    amx_result r = count_channels(desc, scratch, counts->tracks, &counts->channels, err);
    if (r != AMX_OK)
        return r;
    if (!compute_layout(desc, counts, layout))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: size overflow");
    return AMX_OK;
}

/* Builds the set in a block of layout->total bytes; frees it on failure. */
static amx_result build_set(const amx_animation_set_desc *desc, const amx_allocator *alloc, named_ref *scratch,
                            const set_counts *counts, const set_layout *layout, amx_animation_set **out,
                            amx_error *err)
{
    unsigned char *block = (unsigned char *)amx__alloc(alloc, layout->total, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: out of memory");
    amx_animation_set *set = (amx_animation_set *)block;
    set->allocator = *alloc;
    set->block_size = layout->total;
    set->animation_count = desc->animation_count;
    set->template_count = desc->template_count;
    set->channel_count = counts->channels;
    place_arrays(set, block, layout);
    for (uint32_t i = 0; i < desc->animation_count; i++)
        set->animations[i] = desc->animations[i];
    for (uint32_t i = 0; i < desc->template_count; i++)
        set->templates[i] = desc->templates[i];
    assign_channels(set, scratch, counts->tracks);
    amx_result r = order_objects(set, scratch, err);
    if (r != AMX_OK) {
        amx__free(alloc, block, layout->total);
        return r;
    }
    resolve_templates(set);
    *out = set;
    return AMX_OK;
}

amx_result amx_animation_set_create(const amx_animation_set_desc *desc, const amx_allocator *allocator,
                                    amx_animation_set **out, amx_error *err)
{
    amx_allocator alloc;
    set_counts counts = {0, 0, 0, 0};
    set_layout layout;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: NULL desc or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: allocator needs both alloc and free");
    amx_result r = validate_desc(desc, err);
    if (r != AMX_OK)
        return r;
    size_t scratch_size;
    if (!count_items(desc, &counts) || !amx__size_mad(counts.scratch, sizeof(named_ref), 0, &scratch_size))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: size overflow");
    named_ref *scratch = NULL;
    if (scratch_size > 0) {
        scratch = (named_ref *)amx__alloc(&alloc, scratch_size, _Alignof(named_ref));
        if (!scratch)
            return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: out of memory");
    }
    r = plan_set(desc, scratch, &counts, &layout, err);
    if (r == AMX_OK)
        r = build_set(desc, &alloc, scratch, &counts, &layout, out, err);
    amx__free(&alloc, scratch, scratch_size);
    return r;
}

void amx_animation_set_free(amx_animation_set *set)
{
    if (!set)
        return;
    for (uint32_t i = 0; i < set->animation_count; i++)
        amx_animation_free(set->animations[i]);
    for (uint32_t i = 0; i < set->template_count; i++)
        amx_weight_template_free(set->templates[i]);
    amx_allocator alloc = set->allocator;
    amx__free(&alloc, set, set->block_size);
}

uint32_t amx_animation_set_animation_count(const amx_animation_set *set) { return set ? set->animation_count : 0u; }

const amx_animation *amx_animation_set_animation(const amx_animation_set *set, uint32_t index)
{
    return set && index < set->animation_count ? set->animations[index] : NULL;
}

uint32_t amx_animation_set_template_count(const amx_animation_set *set) { return set ? set->template_count : 0u; }

const amx_weight_template *amx_animation_set_template(const amx_animation_set *set, uint32_t index)
{
    return set && index < set->template_count ? set->templates[index] : NULL;
}

uint32_t amx_animation_set_channel_count(const amx_animation_set *set) { return set ? set->channel_count : 0u; }

const char *amx_animation_set_channel_name(const amx_animation_set *set, uint32_t channel)
{
    return set && channel < set->channel_count ? set->channel_names[channel] : NULL;
}

amx_type amx_animation_set_channel_type(const amx_animation_set *set, uint32_t channel)
{
    return set && channel < set->channel_count ? set->channel_types[channel] : AMX_TYPE_COUNT;
}

/* strcmp(name, prefix + suffix) without building the concatenation (byte-wise). */
static int compare_concat(const char *name, const char *prefix, const char *suffix)
{
    const unsigned char *n = (const unsigned char *)name;
    for (const unsigned char *p = (const unsigned char *)prefix; *p; p++, n++)
        if (*n != *p)
            return *n < *p ? -1 : 1;
    for (const unsigned char *s = (const unsigned char *)suffix; *s; s++, n++)
        if (*n != *s)
            return *n < *s ? -1 : 1;
    return *n ? 1 : 0;
}

amx_result amx_animation_set_find_channel2(const amx_animation_set *set, const char *prefix, const char *suffix,
                                           uint32_t *channel)
{
    if (!set || !suffix || !channel)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!prefix)
        prefix = "";
    uint32_t lo = 0, hi = set->channel_count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        int c = compare_concat(set->channel_names[mid], prefix, suffix);
        if (c == 0) {
            *channel = mid;
            return AMX_OK;
        }
        if (c < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return AMX_ERR_NOT_FOUND;
}

amx_result amx_animation_set_find_channel(const amx_animation_set *set, const char *name, uint32_t *channel)
{
    return amx_animation_set_find_channel2(set, NULL, name, channel);
}

/* Binary search of name among names[order[i]] (order sorted by name). */
static amx_result find_in_order(const uint32_t *order, uint32_t count, const char *name,
                                const char *(*name_of)(const void *set, uint32_t index), const void *set,
                                uint32_t *index)
{
    uint32_t lo = 0, hi = count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        int c = strcmp(name_of(set, order[mid]), name);
        if (c == 0) {
            *index = order[mid];
            return AMX_OK;
        }
        if (c < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return AMX_ERR_NOT_FOUND;
}

static const char *animation_name_at(const void *set, uint32_t index)
{
    return amx_animation_name(((const amx_animation_set *)set)->animations[index]);
}

static const char *template_name_at(const void *set, uint32_t index)
{
    return amx_weight_template_name(((const amx_animation_set *)set)->templates[index]);
}

amx_result amx_animation_set_find_animation(const amx_animation_set *set, const char *name, uint32_t *index)
{
    if (!set || !name || !index)
        return AMX_ERR_INVALID_ARGUMENT;
    return find_in_order(set->animation_order, set->animation_count, name, animation_name_at, set, index);
}

amx_result amx_animation_set_find_template(const amx_animation_set *set, const char *name, uint32_t *index)
{
    if (!set || !name || !index)
        return AMX_ERR_INVALID_ARGUMENT;
    return find_in_order(set->template_order, set->template_count, name, template_name_at, set, index);
}

const amx_track *amx_animation_set_track(const amx_animation_set *set, uint32_t anim, uint32_t channel)
{
    if (!set || anim >= set->animation_count || channel >= set->channel_count)
        return NULL;
    const uint32_t *ids = set->track_channels + set->track_channels_at[anim];
    uint32_t lo = 0, hi = amx_animation_track_count(set->animations[anim]);
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (ids[mid] == channel)
            return amx_animation_track(set->animations[anim], mid);
        if (ids[mid] < channel)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return NULL;
}

const uint32_t *amx__animation_set_track_channels(const amx_animation_set *set, uint32_t anim)
{
    return set->track_channels + set->track_channels_at[anim];
}

const uint32_t *amx__animation_set_template_channels(const amx_animation_set *set, uint32_t tpl)
{
    return set->template_channels + set->template_channels_at[tpl];
}
