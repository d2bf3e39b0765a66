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
