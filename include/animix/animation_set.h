/* animix/animation_set.h - all the animations of an object, and its channels.
 *
 * A set owns animations and skeleton weight templates, each found by name, and
 * defines the channels: the sorted (byte-wise) union of every track name of
 * every animation, numbered 0..channel_count-1. A channel's type is the type
 * of its tracks; two animations that animate one name with different types are
 * rejected. Mixers key their channels by these ids. Immutable once created;
 * share it freely across threads.
 *
 * Ownership: on success the set owns the animations and templates given to it
 * (freed with the set); on failure the caller still owns them. */
#ifndef AMX_ANIMATION_SET_H
#define AMX_ANIMATION_SET_H

#include "api.h"

#include <stdint.h>

#include "alloc.h"
#include "animation.h"
#include "result.h"
#include "value.h"
#include "weight_template.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_animation_set amx_animation_set;

typedef struct amx_animation_set_desc {
    amx_animation *const *animations;        /* [animation_count], unique names */
    uint32_t animation_count;
    amx_weight_template *const *templates;   /* [template_count], unique names, may be NULL */
    uint32_t template_count;
} amx_animation_set_desc;

#define AMX_ANIMATION_SET_MAX_CHANNELS (1u << 20)

/* AMX_ERR_INVALID_ARGUMENT (NULL entries), AMX_ERR_DUPLICATE_NAME (two animations
 * or two templates of one name, also one object given twice), AMX_ERR_TYPE_MISMATCH
 * (one channel, two types), AMX_ERR_LIMIT (more than AMX_ANIMATION_SET_MAX_CHANNELS
 * channels), AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. Template entries
 * that name no channel are kept and ignored by mixers. */
AMX_API amx_result amx_animation_set_create(const amx_animation_set_desc *desc, const amx_allocator *allocator,
                                            amx_animation_set **out, amx_error *err);
/* Frees the set, its animations and templates; NULL is a no-op. */
AMX_API void amx_animation_set_free(amx_animation_set *set);

AMX_API uint32_t amx_animation_set_animation_count(const amx_animation_set *set);
/* In the order given at creation; index < animation_count. */
AMX_API const amx_animation *amx_animation_set_animation(const amx_animation_set *set, uint32_t index);
AMX_API amx_result amx_animation_set_find_animation(const amx_animation_set *set, const char *name, uint32_t *index);

AMX_API uint32_t amx_animation_set_template_count(const amx_animation_set *set);
AMX_API const amx_weight_template *amx_animation_set_template(const amx_animation_set *set, uint32_t index);
AMX_API amx_result amx_animation_set_find_template(const amx_animation_set *set, const char *name, uint32_t *index);

AMX_API uint32_t amx_animation_set_channel_count(const amx_animation_set *set);
/* NULL / AMX_TYPE_COUNT for channel >= channel_count. */
AMX_API const char *amx_animation_set_channel_name(const amx_animation_set *set, uint32_t channel);
AMX_API amx_type amx_animation_set_channel_type(const amx_animation_set *set, uint32_t channel);
/* Channel id of name, or AMX_ERR_NOT_FOUND. O(log channels). The find functions
 * return AMX_ERR_INVALID_ARGUMENT for a NULL set, name or output. */
AMX_API amx_result amx_animation_set_find_channel(const amx_animation_set *set, const char *name, uint32_t *channel);
/* Same for the name prefix + suffix, without building the string (prefix may be NULL). */
AMX_API amx_result amx_animation_set_find_channel2(const amx_animation_set *set, const char *prefix, const char *suffix,
                                                   uint32_t *channel);
/* The track animation `anim` has for `channel`, or NULL when it has none. O(log tracks). */
AMX_API const amx_track *amx_animation_set_track(const amx_animation_set *set, uint32_t anim, uint32_t channel);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ANIMATION_SET_H */
