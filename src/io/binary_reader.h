/* The binary .amx reader's shared state and primitives (binary_read*.c),
 * used by both of its passes over a file (see binary_read.c). Not installed. */
#ifndef AMX_BINARY_READER_H
#define AMX_BINARY_READER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animation/animation_internal.h"
#include "animix/asset.h"
#include "internal.h"
#include "io/byte_cursor.h"

/* Returns from the calling function when expr fails. */
#define AMX__TRY(expr)                   \
    do {                                 \
        amx_result try_result_ = (expr); \
        if (try_result_ != AMX_OK)       \
            return try_result_;          \
    } while (0)

/* A string of the file: bytes (no NUL among them) and length. */
typedef struct amx__bin_string_ref {
    const unsigned char *bytes;
    uint32_t len;
} amx__bin_string_ref;

/* What the plan pass measures and the build pass uses. */
typedef struct amx__bin_plan {
    uint32_t animations, templates, skeletons, channels; /* from the body header */
    size_t objects;                                      /* bytes of every object, the asset included */
    size_t transient;                                    /* largest transient scratch of one object */
} amx__bin_plan;

/* State of one load, in either pass (building false: the plan pass). */
#define AMX__BIN_NO_INDEX UINT32_MAX

/* The object being read, for messages. */
typedef struct amx__bin_where {
    const char *what;
    uint32_t index;
    amx__bin_string_ref name;
    bool in_track;
    uint32_t track;
    amx__bin_string_ref track_name;
} amx__bin_where;

typedef struct amx__bin_loader {
    amx__cursor cur;
    const unsigned char *file;
    const amx_allocator *alloc;
    amx_error *err;
    bool building;
    amx__bin_plan plan;        /* filled by the plan pass, read by the build pass */
    size_t at;                 /* bytes of the objects laid out so far */
    size_t transient_used;     /* bytes of the current object's scratch */
    size_t skeleton_name_used; /* bytes of the skeleton names kept so far */
    amx__set_counts set;       /* totals of tracks and template entries read so far */
    /* build pass only: the block and its scratch arrays */
    unsigned char *block;
    size_t block_size;
    amx_animation **animations; /* [plan.animations] */
    amx_weight_template **templates;
    amx_skeleton **skeletons;
    const char **skeleton_names;
    char *skeleton_name_bytes;
    unsigned char *transient;
    amx__bin_where where; /* the object being read, formatted into messages only on failure */
} amx__bin_loader;

/* ---- messages (binary_read_util.c) ---- */

/* Fails with code and a message prefixed with ld->where. */
amx_result amx__bin_fail(amx__bin_loader *ld, amx_result code, const char *fmt, ...) AMX_PRINTF_LIKE(3, 4);
/* Names the object being read in later messages: what ("animation", "asset",
 * ...), its index (AMX__BIN_NO_INDEX: none) and its name (len 0: none). Only
 * stored; the text is built when a message is. */
void amx__bin_at(amx__bin_loader *ld, const char *what, uint32_t index, amx__bin_string_ref name);
/* Narrows the object to track `track` of the current animation (name len 0: unknown yet). */
void amx__bin_at_track(amx__bin_loader *ld, uint32_t track, amx__bin_string_ref name);
/* AMX_ERR_TRUNCATED naming what and the byte offset. */
amx_result amx__bin_truncated(amx__bin_loader *ld, const char *what);
/* The error a validator or builder left in inner, prefixed with ld->where (AMX_OK passes;
 * INVALID_ARGUMENT becomes INVALID_DATA: here it is the file's fault). */
amx_result amx__bin_rethrow(amx__bin_loader *ld, amx_result r, const amx_error *inner);

/* Length and bytes of a file string for "%.*s" in messages. */
static inline int amx__bin_shown(amx__bin_string_ref s) { return s.len < 64u ? (int)s.len : 64; }
static inline const char *amx__bin_text(amx__bin_string_ref s) { return (const char *)s.bytes; }

/* ---- primitives: AMX_ERR_TRUNCATED naming `what` past the end ---- */

amx_result amx__bin_u8(amx__bin_loader *ld, uint8_t *v, const char *what);
amx_result amx__bin_u32(amx__bin_loader *ld, uint32_t *v, const char *what);
amx_result amx__bin_f32(amx__bin_loader *ld, float *v, const char *what);
/* count 32-bit words into dst (NULL: skipped). */
amx_result amx__bin_words(amx__bin_loader *ld, void *dst, size_t count, const char *what);
/* AMX_ERR_TRUNCATED when count items of at least min_bytes each cannot fit in
 * the bytes left: checked before a count sizes or allocates anything. */
amx_result amx__bin_fits(amx__bin_loader *ld, size_t count, size_t min_bytes, const char *what);
/* A string (AMX_ERR_INVALID_DATA when it holds a NUL byte). */
amx_result amx__bin_string(amx__bin_loader *ld, amx__bin_string_ref *s, const char *what);
/* Names of sorted lists strictly increase (AMX_ERR_DUPLICATE_NAME, AMX_ERR_INVALID_DATA). */
amx_result amx__bin_check_order(amx__bin_loader *ld, amx__bin_string_ref prev, amx__bin_string_ref cur,
                                const char *what);
/* Adds a string's bytes and its NUL to *total; false on overflow. */
bool amx__bin_add_string(size_t *total, amx__bin_string_ref s);

/* ---- space in the block ---- */

/* Lays out the next object of size bytes; *mem is its place (NULL in the plan pass). */
amx_result amx__bin_take_object(amx__bin_loader *ld, size_t size, unsigned char **mem);
/* count elements from the current object's scratch (NULL in the plan pass);
 * *ok becomes false on overflow. */
void *amx__bin_take_transient(amx__bin_loader *ld, size_t count, size_t elem, size_t align, bool *ok);
/* A NUL-terminated copy of s in scratch (NULL in the plan pass). */
const char *amx__bin_stash(amx__bin_loader *ld, amx__bin_string_ref s, bool *ok);

/* ---- tracks (binary_read_track.c) ---- */

/* One track (after its name): laid out in the plan pass, decoded into its
 * place, validated and built in the build pass (*out set then). */
amx_result amx__bin_read_track(amx__bin_loader *ld, amx_track **out);

#endif /* AMX_BINARY_READER_H */
