/* animix/animatable.h - objects whose values animations drive.
 *
 * An animatable exposes named values, each with a default track (its rest
 * value), and keeps touch flags: one bit per value plus an "owner" bit that is
 * set whenever any of its values or of its children's values is touched.
 * Touching propagates to the parent (child -> parent -> ...), setting on each
 * ancestor the child bit it was attached with and that ancestor's owner bit,
 * and stops at the first ancestor whose bit was already set. So a transform
 * knows when its matrix must be rebuilt, and a skeleton when a bone changed.
 *
 * Bit layout of flags[]: bit 0 = owner, bits 1..value_count = values,
 * bits value_count+1 .. = child bits (child_bit_count of them). The caller
 * provides all arrays (AMX_ANIMATABLE_FLAG_WORDS tells the size of flags) and
 * keeps them alive as long as the animatable; nothing here allocates. There is
 * no limit on the number of values.
 *
 * Not thread-safe: an animatable belongs to one thread at a time. */
#ifndef AMX_ANIMATABLE_H
#define AMX_ANIMATABLE_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "result.h"
#include "value.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_track amx_track;
typedef struct amx_mixer amx_mixer;

/* Number of uint32_t words that hold the flags of an animatable. */
#define AMX_ANIMATABLE_FLAG_WORDS(value_count, child_bit_count) \
    (((uint32_t)(value_count) + (uint32_t)(child_bit_count) + 1u + 31u) / 32u)

typedef struct amx_animatable amx_animatable;
struct amx_animatable {
    amx_value *values;                     /* [value_count], the animated values */
    const char *const *value_names;        /* [value_count], channel-name suffixes ("pos") */
    const amx_track *const *default_tracks; /* [value_count], rest values, same types */
    uint32_t value_count;
    uint32_t child_bit_count;              /* extra bits children attach to */
    uint32_t *flags;                       /* [AMX_ANIMATABLE_FLAG_WORDS(...)] */
    amx_animatable *parent;                /* NULL for a root */
    uint32_t parent_child_bit;             /* child bit index in the parent */
};

/* Describes an animatable; all arrays stay owned by the caller. */
typedef struct amx_animatable_desc {
    amx_value *values;
    const char *const *value_names;
    const amx_track *const *default_tracks;
    uint32_t value_count;
    uint32_t child_bit_count;
    uint32_t *flags;      /* AMX_ANIMATABLE_FLAG_WORDS(value_count, child_bit_count) words */
    uint32_t flag_words;  /* size of flags, checked */
} amx_animatable_desc;

/* Initialises a with every flag clear, no parent, and every value set to its
 * default track's value (evaluated at t = 0). The caller sets each
 * values[i].type beforehand: it is the value's type, and its default track must
 * have it. The arrays may be NULL when value_count is 0; names and default
 * tracks must be non-NULL. AMX_ERR_INVALID_ARGUMENT when a, desc, an array, a
 * name or a default track is missing, flags is too small, or the bit count
 * 1 + value_count + child_bit_count exceeds UINT32_MAX - 31;
 * AMX_ERR_TYPE_MISMATCH when a default track's type differs from its value's
 * type. a and the values are untouched on failure (err names the value). */
AMX_API amx_result amx_animatable_init(amx_animatable *a, const amx_animatable_desc *desc, amx_error *err);

/* Attaches child under parent at child bit child_bit (< parent's child_bit_count),
 * or detaches it when parent is NULL (child_bit ignored). When child's owner bit
 * is set the touch propagates from child at once. AMX_ERR_INDEX_RANGE for a bad
 * bit, AMX_ERR_CYCLE when parent is child or below it, AMX_ERR_INVALID_ARGUMENT
 * for a NULL child; nothing changes on failure. */
AMX_API amx_result amx_animatable_set_parent(amx_animatable *child, amx_animatable *parent, uint32_t child_bit);

/* Marks value `value_index` touched (and the owner bit), then propagates.
 * An index >= value_count (or a NULL a) is ignored. */
AMX_API void amx_animatable_touch(amx_animatable *a, uint32_t value_index);
/* Marks child bit `child_bit` touched (and the owner bit), then propagates.
 * A bit >= child_bit_count is ignored. */
AMX_API void amx_animatable_touch_child(amx_animatable *a, uint32_t child_bit);
/* False for an index out of range. */
AMX_API bool amx_animatable_is_touched(const amx_animatable *a, uint32_t value_index);
AMX_API bool amx_animatable_is_child_touched(const amx_animatable *a, uint32_t child_bit);
/* The owner bit: something in a or below it was touched since the last clear. */
AMX_API bool amx_animatable_any_touched(const amx_animatable *a);
/* Clears every flag of a (not of its parent or children). Clear an object
 * before (or with) its descendants: a touch stops at the first ancestor whose
 * bit is still set. */
AMX_API void amx_animatable_clear_flags(amx_animatable *a);

/* Adds every value to the mixer as channel prefix + value_names[i] (prefix may
 * be NULL or ""), detail or global, owned by a at index i (the mixer touches
 * it). out_channel_ids (may be NULL; else value_count entries) receives each
 * channel id, or -1 for a value that no animation of the mixer's set animates
 * (not added). Returns AMX_OK even when some values were not added. Any other
 * error of amx_mixer_add_channel stops the loop and is returned: the values
 * before it stay registered, the later ones keep id -1.
 * AMX_ERR_INVALID_ARGUMENT for a NULL a or mixer. */
AMX_API amx_result amx_animatable_register(amx_animatable *a, amx_mixer *mixer, const char *prefix, bool detail,
                                           int32_t *out_channel_ids);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ANIMATABLE_H */
