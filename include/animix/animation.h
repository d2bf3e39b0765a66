/* animix/animation.h - an animation: named tracks over a time range.
 *
 * An animation holds the tracks of one clip by channel name ("Hips.rotquat").
 * A value that is not animated has no track. Immutable once created; share it
 * freely across threads.
 *
 * begin = min over keyed (non-DEFAULT) tracks of their range begin,
 * end   = max(max over keyed tracks of their range end, min_end_time),
 * both 0 when there is no keyed track (then end = max(0, min_end_time)).
 * loops = every track loops (true for an animation without tracks).
 *
 * Ownership: amx_animation_create takes ownership of the tracks on success
 * (they are freed with the animation); on failure the caller still owns them.
 * The animation belongs to the caller until given to an animation set. */
#ifndef AMX_ANIMATION_H
#define AMX_ANIMATION_H

#include "api.h"

#include <stdbool.h>
#include <stdint.h>

#include "alloc.h"
#include "result.h"
#include "track.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_animation amx_animation;

typedef struct amx_animation_desc {
    const char *name;                  /* copied; NULL or "" is an error */
    const char *const *track_names;    /* [track_count], copied, unique, non-empty */
    amx_track *const *tracks;          /* [track_count], distinct, ownership taken on success */
    uint32_t track_count;
    bool has_min_end_time;             /* false: no minimum end time */
    float min_end_time;                /* finite; keeps the duration when tracks are shorter */
} amx_animation_desc;

#define AMX_ANIMATION_MAX_TRACKS (1u << 20)

/* AMX_ERR_INVALID_ARGUMENT for a missing name, a NULL track, one track given
 * twice (or a bad allocator); a track may belong to one animation only (giving
 * it to two animations frees it twice: not detectable here);
 * AMX_ERR_DUPLICATE_NAME for two tracks of one name, AMX_ERR_NON_FINITE for a
 * NaN or infinite min_end_time, AMX_ERR_LIMIT for more than
 * AMX_ANIMATION_MAX_TRACKS tracks, AMX_ERR_OUT_OF_MEMORY. *out untouched on failure. */
AMX_API amx_result amx_animation_create(const amx_animation_desc *desc, const amx_allocator *allocator,
                                        amx_animation **out, amx_error *err);
/* A deep copy of src (every track rebuilt from its key data, so it evaluates
 * bit for bit as the original), named `name` (NULL: src's name), owned by
 * the caller. For building new sets from animations another set owns (sets
 * are immutable). AMX_ERR_INVALID_ARGUMENT (NULL src/out, half-set
 * allocator), AMX_ERR_OUT_OF_MEMORY, the builders' errors (an empty name).
 * *out untouched on failure. */
AMX_API amx_result amx_animation_copy(const amx_animation *src, const char *name, const amx_allocator *allocator,
                                      amx_animation **out, amx_error *err);
/* amx_animation_copy with track i (in track order) named track_names[i]
 * (copied; NULL entries, or a NULL array, keep the name): e.g. tracks bound
 * to other bone names. Errors besides amx_animation_copy's:
 * AMX_ERR_DUPLICATE_NAME (two tracks of one name after renaming). */
AMX_API amx_result amx_animation_copy_renamed(const amx_animation *src, const char *name,
                                              const char *const *track_names, const amx_allocator *allocator,
                                              amx_animation **out, amx_error *err);
/* Frees the animation and its tracks; NULL is a no-op. Never free an animation
 * owned by an animation set. */
AMX_API void amx_animation_free(amx_animation *anim);

AMX_API const char *amx_animation_name(const amx_animation *anim);
AMX_API float amx_animation_begin(const amx_animation *anim);
AMX_API float amx_animation_end(const amx_animation *anim);
AMX_API bool amx_animation_loops(const amx_animation *anim);
/* True when the animation was created with a minimum end time, then stored in
 * *min_end_time (may be NULL); false (and *min_end_time untouched) otherwise. */
AMX_API bool amx_animation_min_end_time(const amx_animation *anim, float *min_end_time);
AMX_API uint32_t amx_animation_track_count(const amx_animation *anim);
/* Tracks are sorted by name (byte-wise). index < track_count. */
AMX_API const char *amx_animation_track_name(const amx_animation *anim, uint32_t index);
AMX_API const amx_track *amx_animation_track(const amx_animation *anim, uint32_t index);
/* AMX_OK and *index, or AMX_ERR_NOT_FOUND (index untouched). O(log tracks).
 * AMX_ERR_INVALID_ARGUMENT for a NULL argument. */
AMX_API amx_result amx_animation_find_track(const amx_animation *anim, const char *name, uint32_t *index);

#ifdef __cplusplus
}
#endif

#endif /* AMX_ANIMATION_H */
