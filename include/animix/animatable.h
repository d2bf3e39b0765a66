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

/* Initialises a with every flag clear and every value set to its default
 * track's value. AMX_ERR_INVALID_ARGUMENT when an array is missing or flags is
 * too small; AMX_ERR_TYPE_MISMATCH when a default track's type differs from its
 * value's type. a is untouched on failure. */
amx_result amx_animatable_init(amx_animatable *a, const amx_animatable_desc *desc, amx_error *err);

/* Attaches child under parent at child bit child_bit (< parent's child_bit_count),
 * or detaches it when parent is NULL, and propagates child's touched state.
 * AMX_ERR_INDEX_RANGE for a bad bit, AMX_ERR_CYCLE when parent is child or below it. */
amx_result amx_animatable_set_parent(amx_animatable *child, amx_animatable *parent, uint32_t child_bit);

/* Marks value `value_index` touched (and the owner bit), then propagates. */
void amx_animatable_touch(amx_animatable *a, uint32_t value_index);
/* Marks child bit `child_bit` touched (and the owner bit), then propagates. */
void amx_animatable_touch_child(amx_animatable *a, uint32_t child_bit);
bool amx_animatable_is_touched(const amx_animatable *a, uint32_t value_index);
bool amx_animatable_is_child_touched(const amx_animatable *a, uint32_t child_bit);
/* The owner bit: something in a or below it was touched since the last clear. */
bool amx_animatable_any_touched(const amx_animatable *a);
/* Clears every flag of a (not of its parent or children). */
void amx_animatable_clear_flags(amx_animatable *a);

/* Adds every value to the mixer as channel prefix + value_names[i] (prefix may
 * be NULL or ""), detail or global. out_channel_ids (may be NULL; else
 * value_count entries) receives each channel id, or -1 for a value that no
 * animation of the mixer's set animates (not added). Returns AMX_OK even when
 * some values were not added; other errors as amx_mixer_add_channel. */
amx_result amx_animatable_register(amx_animatable *a, amx_mixer *mixer, const char *prefix, bool detail,
                                   int32_t *out_channel_ids);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ANIMATABLE_H */
