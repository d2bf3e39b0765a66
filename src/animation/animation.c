/* Animations: named tracks sorted by name, with cached time range and loop flag.
 *
 * One allocation holds the object, the (name, track) entries and every string,
 * so creation fails cleanly and freeing is a single call. The binary loader
 * builds animations with the same code inside its own block (block_size 0). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animation/animation_internal.h"
#include "internal.h"

struct amx_animation {
    amx_allocator allocator;
    size_t block_size;          /* bytes of this block, for amx__free; 0 inside a bigger block */
    const char *name;
    amx__named_track *entries;  /* [track_count], sorted by name (byte-wise) */
    uint32_t track_count;
    float begin, end;
    bool loops;
    bool has_min_end_time;
    float min_end_time;         /* as given (0 without one) */
};

amx_result amx__animation_validate(const amx_animation_desc *desc, amx_error *err)
{
    if (!desc->name || !desc->name[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation: missing name");
    if (desc->track_count > AMX_ANIMATION_MAX_TRACKS)
        return amx__fail(err, AMX_ERR_LIMIT, "animation '%s': %u tracks, more than %u", desc->name,
                         desc->track_count, AMX_ANIMATION_MAX_TRACKS);
    if (desc->track_count > 0 && (!desc->track_names || !desc->tracks))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation '%s': missing track arrays", desc->name);
    for (uint32_t i = 0; i < desc->track_count; i++) {
        if (!desc->track_names[i] || !desc->track_names[i][0])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation '%s': track %u has no name", desc->name, i);
        if (!desc->tracks[i])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation '%s': track '%s' is NULL", desc->name,
                             desc->track_names[i]);
    }
    if (desc->has_min_end_time && !isfinite(desc->min_end_time))
        return amx__fail(err, AMX_ERR_NON_FINITE, "animation '%s': min_end_time is not finite", desc->name);
    return AMX_OK;
}

bool amx__animation_layout_compute(uint32_t track_count, size_t string_bytes, amx__entries_layout *out)
{
    return amx__entries_layout_compute(sizeof(amx_animation), track_count, sizeof(amx__named_track),
                                       _Alignof(amx__named_track), string_bytes, out);
}

static int compare_entries(const void *a, const void *b)
{
    return strcmp(((const amx__named_track *)a)->name, ((const amx__named_track *)b)->name);
}

/* begin/end over keyed (non-DEFAULT) tracks, then the minimum end time; loops
 * when every track loops. */
static void compute_range(amx_animation *anim, const amx_animation_desc *desc)
{
    bool any_keyed = false;
    float begin = 0.0f, end = 0.0f;
    anim->loops = true;
    for (uint32_t i = 0; i < anim->track_count; i++) {
        const amx_track *track = anim->entries[i].track;
        if (!amx_track_loops(track))
            anim->loops = false;
        if (amx_track_get_kind(track) == AMX_TRACK_KIND_DEFAULT)
            continue;
        float b = amx_track_begin(track), e = amx_track_end(track);
        begin = any_keyed ? fminf(begin, b) : b;
        end = any_keyed ? fmaxf(end, e) : e;
        any_keyed = true;
    }
    if (desc->has_min_end_time)
        end = fmaxf(end, desc->min_end_time);
    anim->begin = begin;
    anim->end = end;
}

/* Sorts the entries by name; AMX_ERR_DUPLICATE_NAME when two are equal. */
static amx_result sort_entries(amx_animation *anim, amx_error *err)
{
    if (anim->track_count > 1)
        qsort(anim->entries, anim->track_count, sizeof *anim->entries, compare_entries);
    for (uint32_t i = 1; i < anim->track_count; i++)
        if (strcmp(anim->entries[i - 1].name, anim->entries[i].name) == 0)
            return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "animation '%s': two tracks named '%s'", anim->name,
                             anim->entries[i].name);
    return AMX_OK;
}

amx_result amx__animation_build_at(void *mem, const amx_animation_desc *desc, const amx__entries_layout *l,
                                   const amx_allocator *alloc, amx_animation **out, amx_error *err)
{
    unsigned char *block = (unsigned char *)mem;
    amx_animation *anim = (amx_animation *)block;
    char *strings = (char *)(block + l->strings_at);
    memset(anim, 0, sizeof *anim);
    if (alloc) {
        anim->allocator = *alloc;
        anim->block_size = l->size;
    }
    anim->name = amx__string_append(&strings, desc->name);
    anim->entries = (amx__named_track *)(void *)(block + l->entries_at);
    anim->track_count = desc->track_count;
    for (uint32_t i = 0; i < desc->track_count; i++) {
        anim->entries[i].name = amx__string_append(&strings, desc->track_names[i]);
        anim->entries[i].track = desc->tracks[i];
    }
    amx_result r = sort_entries(anim, err);
    if (r != AMX_OK)
        return r;
    anim->has_min_end_time = desc->has_min_end_time;
    anim->min_end_time = desc->has_min_end_time ? desc->min_end_time : 0.0f;
    compute_range(anim, desc);
    *out = anim;
    return AMX_OK;
}

static int compare_pointers(const void *a, const void *b)
{
    uintptr_t x = (uintptr_t) * (const amx_track *const *)a, y = (uintptr_t) * (const amx_track *const *)b;
    return (x > y) - (x < y);
}

/* The animation takes ownership of its tracks: one track given twice would be
 * freed twice. Sorts a temporary copy of the pointers (O(n log n)). */
static amx_result check_distinct_tracks(const amx_animation_desc *desc, const amx_allocator *alloc, amx_error *err)
{
    if (desc->track_count < 2)
        return AMX_OK;
    size_t size = (size_t)desc->track_count * sizeof(amx_track *);
    const amx_track **sorted = amx__alloc(alloc, size, _Alignof(amx_track *));
    if (!sorted)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation '%s': out of memory", desc->name);
    memcpy(sorted, desc->tracks, size);
    qsort(sorted, desc->track_count, sizeof *sorted, compare_pointers);
    const amx_track *twice = NULL;
    for (uint32_t i = 1; i < desc->track_count && !twice; i++)
        if (sorted[i] == sorted[i - 1])
            twice = sorted[i];
    amx__free(alloc, sorted, size);
    if (!twice)
        return AMX_OK;
    for (uint32_t i = 0; i < desc->track_count; i++)
        if (desc->tracks[i] == twice)
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT,
                             "animation '%s': the track of '%s' is given twice (each track may be owned once)",
                             desc->name, desc->track_names[i]);
    return AMX_OK;
}

amx_result amx_animation_create(const amx_animation_desc *desc, const amx_allocator *allocator,
                                amx_animation **out, amx_error *err)
{
    amx_allocator alloc;
    amx__entries_layout layout;
    size_t strings;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation: NULL desc or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation: allocator needs both alloc and free");
    amx_result r = amx__animation_validate(desc, err);
    if (r == AMX_OK)
        r = check_distinct_tracks(desc, &alloc, err);
    if (r != AMX_OK)
        return r;
    if (!amx__strings_size(desc->name, desc->track_names, desc->track_count, &strings) ||
        !amx__animation_layout_compute(desc->track_count, strings, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "animation '%s': size overflow", desc->name);
    void *block = amx__alloc(&alloc, layout.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation '%s': out of memory", desc->name);
    r = amx__animation_build_at(block, desc, &layout, &alloc, out, err);
    if (r != AMX_OK)
        amx__free(&alloc, block, layout.size);
    return r;
}

amx_result amx_animation_copy(const amx_animation *src, const char *name, const amx_allocator *allocator,
                              amx_animation **out, amx_error *err)
{
    return amx_animation_copy_renamed(src, name, NULL, allocator, out, err);
}

amx_result amx_animation_copy_renamed(const amx_animation *src, const char *name, const char *const *track_names,
                                      const amx_allocator *allocator, amx_animation **out, amx_error *err)
{
    if (!src || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_animation_copy: NULL animation or out");
    amx_allocator alloc;
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "animation: allocator needs both alloc and free");
    uint32_t n = src->track_count;
    size_t tracks_size = (size_t)(n ? n : 1) * sizeof(amx_track *), names_size = (size_t)(n ? n : 1) * sizeof(char *);
    amx_track **tracks = amx__alloc(&alloc, tracks_size, _Alignof(amx_track *));
    const char **names = amx__alloc(&alloc, names_size, _Alignof(char *));
    amx_result r = tracks && names ? AMX_OK
                                   : amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "animation '%s': out of memory", src->name);
    uint32_t made = 0;
    for (; made < n && r == AMX_OK; made++) {
        amx_track_desc desc;
        amx_track_get_desc(src->entries[made].track, &desc);
        names[made] = track_names && track_names[made] ? track_names[made] : src->entries[made].name;
        r = amx_track_create(&desc, &alloc, &tracks[made], err);
        if (r != AMX_OK)
            break;
    }
    if (r == AMX_OK) {
        amx_animation_desc d = {name ? name : src->name, names, tracks, n, src->has_min_end_time, src->min_end_time};
        r = amx_animation_create(&d, &alloc, out, err);
    }
    if (r != AMX_OK)
        for (uint32_t i = 0; i < made; i++)
            amx_track_free(tracks[i]);
    amx__free(&alloc, tracks, tracks_size);
    amx__free(&alloc, (void *)names, names_size);
    return r;
}

void amx_animation_free(amx_animation *anim)
{
    if (!anim || anim->block_size == 0) /* 0: freed with the block it lives in */
        return;
    for (uint32_t i = 0; i < anim->track_count; i++)
        amx_track_free(anim->entries[i].track);
    amx_allocator alloc = anim->allocator;
    amx__free(&alloc, anim, anim->block_size);
}

const char *amx_animation_name(const amx_animation *anim) { return anim ? anim->name : NULL; }

float amx_animation_begin(const amx_animation *anim) { return anim ? anim->begin : 0.0f; }

float amx_animation_end(const amx_animation *anim) { return anim ? anim->end : 0.0f; }

bool amx_animation_loops(const amx_animation *anim) { return anim ? anim->loops : false; }

bool amx_animation_min_end_time(const amx_animation *anim, float *min_end_time)
{
    if (!anim || !anim->has_min_end_time)
        return false;
    if (min_end_time)
        *min_end_time = anim->min_end_time;
    return true;
}

uint32_t amx_animation_track_count(const amx_animation *anim) { return anim ? anim->track_count : 0u; }

const char *amx_animation_track_name(const amx_animation *anim, uint32_t index)
{
    return anim && index < anim->track_count ? anim->entries[index].name : NULL;
}

const amx_track *amx_animation_track(const amx_animation *anim, uint32_t index)
{
    return anim && index < anim->track_count ? anim->entries[index].track : NULL;
}

amx_result amx_animation_find_track(const amx_animation *anim, const char *name, uint32_t *index)
{
    if (!anim || !name || !index)
        return AMX_ERR_INVALID_ARGUMENT;
    uint32_t lo = 0, hi = anim->track_count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        int c = strcmp(anim->entries[mid].name, name);
        if (c == 0) {
            *index = mid;
            return AMX_OK;
        }
        if (c < 0)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return AMX_ERR_NOT_FOUND;
}

const amx__named_track *amx__animation_entries(const amx_animation *anim) { return anim->entries; }
