/* Animation sets: animations and templates by name, and the channels (sorted
 * union of all track names).
 *
 * Creation sorts every (track name, animation, track) triple once in a scratch
 * array: equal names are adjacent, so one walk numbers the channels, checks
 * their types and gives each track its channel id. Everything kept lives in one
 * block; channel names point into the animations (owned by the set). The
 * binary loader runs the same steps in its own block (block_size 0), with the
 * scratch array carved from that block too. */
#include <stdlib.h>
#include <string.h>

#include "animation/animation_internal.h"
#include "internal.h"

struct amx_animation_set {
    amx_allocator allocator;
    size_t block_size;                /* 0 inside a bigger block */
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

static int compare_refs(const void *a, const void *b)
{
    const named_ref *x = (const named_ref *)a, *y = (const named_ref *)b;
    int c = strcmp(x->name, y->name);
    if (c != 0)
        return c;
    return x->object < y->object ? -1 : x->object > y->object ? 1 : 0;
}

amx_result amx__animation_set_validate(const amx_animation_set_desc *desc, amx_error *err)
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

bool amx__animation_set_count(const amx_animation_set_desc *desc, amx__set_counts *counts)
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
    counts->animations = desc->animation_count;
    counts->templates = desc->template_count;
    counts->channels = 0;
    counts->tracks = tracks;
    counts->template_entries = entries;
    return true;
}

bool amx__animation_set_scratch_size(const amx__set_counts *counts, size_t *out)
{
    size_t n = counts->tracks;
    if (n < counts->animations)
        n = counts->animations;
    if (n < counts->templates)
        n = counts->templates;
    return amx__size_mad(n, sizeof(named_ref), 0, out);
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

bool amx__animation_set_layout_compute(const amx__set_counts *c, amx__set_layout *l)
{
    size_t off = sizeof(amx_animation_set);
    bool ok = CARVE(animations, c->animations, amx_animation *) && CARVE(animation_order, c->animations, uint32_t) &&
              CARVE(templates, c->templates, amx_weight_template *) &&
              CARVE(template_order, c->templates, uint32_t) && CARVE(channel_names, c->channels, const char *) &&
              CARVE(channel_types, c->channels, amx_type) && CARVE(track_channels_at, c->animations, size_t) &&
              CARVE(track_channels, c->tracks, uint32_t) && CARVE(template_channels_at, c->templates, size_t) &&
              CARVE(template_channels, c->template_entries, uint32_t);
    l->size = off;
    return ok;
}

#undef CARVE

static void place_arrays(amx_animation_set *set, unsigned char *block, const amx__set_layout *l)
{
    set->animations = (amx_animation **)(void *)(block + l->animations);
    set->animation_order = (uint32_t *)(void *)(block + l->animation_order);
    set->templates = (amx_weight_template **)(void *)(block + l->templates);
    set->template_order = (uint32_t *)(void *)(block + l->template_order);
    set->channel_names = (const char **)(void *)(block + l->channel_names);
    set->channel_types = (amx_type *)(void *)(block + l->channel_types);
    set->track_channels_at = (size_t *)(void *)(block + l->track_channels_at);
    set->track_channels = (uint32_t *)(void *)(block + l->track_channels);
    set->template_channels_at = (size_t *)(void *)(block + l->template_channels_at);
    set->template_channels = (uint32_t *)(void *)(block + l->template_channels);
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

amx_result amx__animation_set_plan(const amx_animation_set_desc *desc, const amx__set_counts *counts,
                                   void *scratch, uint32_t *channels, amx_error *err)
{
    named_ref *refs = (named_ref *)scratch;
    sort_track_refs(desc, refs, counts->tracks);
    return count_channels(desc, refs, counts->tracks, channels, err);
}

amx_result amx__animation_set_build_at(void *mem, const amx_animation_set_desc *desc,
                                       const amx__set_counts *counts, const amx__set_layout *layout,
                                       void *scratch, const amx_allocator *alloc, amx_animation_set **out,
                                       amx_error *err)
{
    unsigned char *block = (unsigned char *)mem;
    named_ref *refs = (named_ref *)scratch;
    amx_animation_set *set = (amx_animation_set *)block;
    memset(set, 0, sizeof *set);
    if (alloc) {
        set->allocator = *alloc;
        set->block_size = layout->size;
    }
    set->animation_count = desc->animation_count;
    set->template_count = desc->template_count;
    set->channel_count = counts->channels;
    place_arrays(set, block, layout);
    for (uint32_t i = 0; i < desc->animation_count; i++)
        set->animations[i] = desc->animations[i];
    for (uint32_t i = 0; i < desc->template_count; i++)
        set->templates[i] = desc->templates[i];
    assign_channels(set, refs, counts->tracks);
    amx_result r = order_objects(set, refs, err);
    if (r != AMX_OK)
        return r;
    resolve_templates(set);
    *out = set;
    return AMX_OK;
}

/* Plans the set in scratch, then allocates and builds it. */
static amx_result create_with_scratch(const amx_animation_set_desc *desc, const amx_allocator *alloc,
                                      amx__set_counts *counts, void *scratch, amx_animation_set **out,
                                      amx_error *err)
{
    amx__set_layout layout;
    amx_result r = amx__animation_set_plan(desc, counts, scratch, &counts->channels, err);
    if (r != AMX_OK)
        return r;
    if (!amx__animation_set_layout_compute(counts, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "animation set: size overflow");
    void *block = amx__alloc(alloc, layout.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: out of memory");
    r = amx__animation_set_build_at(block, desc, counts, &layout, scratch, alloc, out, err);
    if (r != AMX_OK)
        amx__free(alloc, block, layout.size);
    return r;
}

amx_result amx_animation_set_create(const amx_animation_set_desc *desc, const amx_allocator *allocator,
                                    amx_animation_set **out, amx_error *err)
{
    amx_allocator alloc;
    amx__set_counts counts;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: NULL desc or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation set: allocator needs both alloc and free");
    amx_result r = amx__animation_set_validate(desc, err);
    if (r != AMX_OK)
        return r;
    size_t scratch_size;
    if (!amx__animation_set_count(desc, &counts) || !amx__animation_set_scratch_size(&counts, &scratch_size))
        return amx__fail(err, AMX_ERR_LIMIT, "animation set: size overflow");
    void *scratch = NULL;
    if (scratch_size > 0) {
        scratch = amx__alloc(&alloc, scratch_size, _Alignof(max_align_t));
        if (!scratch)
            return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation set: out of memory");
    }
    r = create_with_scratch(desc, &alloc, &counts, scratch, out, err);
    amx__free(&alloc, scratch, scratch_size);
    return r;
}

void amx_animation_set_free(amx_animation_set *set)
{
    if (!set || set->block_size == 0) /* 0: freed with the block it lives in */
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
