/* Internal views of animations, weight templates and animation sets, shared by
 * the animation module and the mixer. Not installed. */
#ifndef AMX_ANIMATION_INTERNAL_H
#define AMX_ANIMATION_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "animix/animation.h"
#include "animix/animation_set.h"
#include "animix/weight_template.h"
#include "internal.h"

/* Channel id of a template entry whose name is not a channel of the set. */
#define AMX__NO_CHANNEL UINT32_MAX

typedef struct amx__named_track {
    const char *name;
    amx_track *track;
} amx__named_track;

/* The animation's [track_count] entries, sorted by name. */
const amx__named_track *amx__animation_entries(const amx_animation *anim);

/* Channel id of each track of animation `anim` ([track_count], parallel to its
 * sorted tracks, hence strictly increasing). anim < animation_count. */
const uint32_t *amx__animation_set_track_channels(const amx_animation_set *set, uint32_t anim);

/* Channel id of each entry of template `tpl` ([count], parallel to its sorted
 * entries), AMX__NO_CHANNEL for names that are not channels. tpl < template_count. */
const uint32_t *amx__animation_set_template_channels(const amx_animation_set *set, uint32_t tpl);

/* Bytes of first and of names[0..count) with their NULs; false on overflow. */
static inline bool amx__strings_size(const char *first, const char *const *names, uint32_t count, size_t *out)
{
    size_t total = strlen(first) + 1;
    for (uint32_t i = 0; i < count; i++) {
        size_t len = strlen(names[i]) + 1;
        if (len > SIZE_MAX - total)
            return false;
        total += len;
    }
    *out = total;
    return true;
}

/* Layout of a block holding an object of head bytes, count entries and
 * string_bytes of strings (animations, weight templates); false on overflow. */
typedef struct amx__entries_layout {
    size_t entries_at, strings_at, size;
} amx__entries_layout;

static inline bool amx__entries_layout_compute(size_t head, size_t count, size_t entry_size, size_t entry_align,
                                               size_t string_bytes, amx__entries_layout *out)
{
    size_t offset = head, entries;
    if (!amx__size_mad(count, entry_size, 0, &entries) ||
        !amx__size_carve(&offset, entries, entry_align, &out->entries_at) ||
        !amx__size_carve(&offset, string_bytes, 1, &out->strings_at))
        return false;
    out->size = offset;
    return true;
}

/* ---- creation in two steps, shared by amx_*_create and the binary loader ----
 * x_create = validate + layout + allocate + x_build_at. A build_at function
 * builds the object in mem (layout->size bytes aligned to max_align_t) from a
 * validated desc whose strings total string_bytes (amx__strings_size); with
 * allocator NULL the object has block_size 0: it lives in a bigger block and
 * its free function leaves it (and what it owns, built the same way) alone.
 * On failure nothing is kept and *out is untouched. */

/* Every check of amx_animation_create before allocating (NULL desc excluded). */
amx_result amx__animation_validate(const amx_animation_desc *desc, amx_error *err);
bool amx__animation_layout_compute(uint32_t track_count, size_t string_bytes, amx__entries_layout *out);
/* Also AMX_ERR_DUPLICATE_NAME (found while sorting). */
amx_result amx__animation_build_at(void *mem, const amx_animation_desc *desc, const amx__entries_layout *layout,
                                   const amx_allocator *allocator, amx_animation **out, amx_error *err);

amx_result amx__weight_template_validate(const amx_weight_template_desc *desc, amx_error *err);
bool amx__weight_template_layout_compute(uint32_t count, size_t string_bytes, amx__entries_layout *out);
amx_result amx__weight_template_build_at(void *mem, const amx_weight_template_desc *desc,
                                         const amx__entries_layout *layout, const amx_allocator *allocator,
                                         amx_weight_template **out, amx_error *err);

/* Sizes of an animation set: from its desc (amx__animation_set_count, then
 * channels from amx__animation_set_plan) or from a file. */
typedef struct amx__set_counts {
    uint32_t animations, templates, channels;
    size_t tracks, template_entries; /* totals over the animations / templates */
} amx__set_counts;

/* Offsets of the set's arrays in its block, and the block size. */
typedef struct amx__set_layout {
    size_t animations, animation_order, templates, template_order, channel_names, channel_types;
    size_t track_channels_at, track_channels, template_channels_at, template_channels, size;
} amx__set_layout;

/* Set creation = validate + count + plan (in a scratch array) + layout +
 * allocate + build_at, the scratch being freed after the build. */
amx_result amx__animation_set_validate(const amx_animation_set_desc *desc, amx_error *err);
/* Every count but channels (set to 0); false on overflow. */
bool amx__animation_set_count(const amx_animation_set_desc *desc, amx__set_counts *counts);
/* Bytes of the scratch array (aligned to max_align_t) plan and build_at use. */
bool amx__animation_set_scratch_size(const amx__set_counts *counts, size_t *out);
/* Sorts every track name in scratch and counts the channels (AMX_ERR_TYPE_MISMATCH,
 * AMX_ERR_LIMIT); build_at needs the sorted scratch. */
amx_result amx__animation_set_plan(const amx_animation_set_desc *desc, const amx__set_counts *counts,
                                   void *scratch, uint32_t *channels, amx_error *err);
bool amx__animation_set_layout_compute(const amx__set_counts *counts, amx__set_layout *out);
/* counts->channels must be what plan found. Also AMX_ERR_DUPLICATE_NAME. */
amx_result amx__animation_set_build_at(void *mem, const amx_animation_set_desc *desc,
                                       const amx__set_counts *counts, const amx__set_layout *layout,
                                       void *scratch, const amx_allocator *allocator, amx_animation_set **out,
                                       amx_error *err);

/* Copies the string s to *cursor, advances *cursor past its NUL and returns
 * the copy (for objects that carve their strings out of one block). */
static inline const char *amx__string_append(char **cursor, const char *s)
{
    size_t n = strlen(s) + 1;
    char *copy = *cursor;
    memcpy(copy, s, n);
    *cursor += n;
    return copy;
}

#endif /* AMX_ANIMATION_INTERNAL_H */
