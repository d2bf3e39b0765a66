/* A text growing in one buffer from the user's allocator, for the writers
 * of text formats (JSON, BVH). Not installed.
 *
 * Appending never fails: out of memory sets `failed` and drops everything
 * after (the writer checks it once at the end). capacity > size always
 * leaves room for a final NUL. */
#ifndef AMX_TEXT_OUT_H
#define AMX_TEXT_OUT_H

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "animix/alloc.h"

typedef struct amx__text {
    amx_allocator alloc;
    char *data;
    size_t size, capacity;
    bool failed;
} amx__text;

/* Room for n more bytes (and a NUL); false (failed set) when there is none. */
bool amx__text_reserve(amx__text *t, size_t n);

static inline void amx__text_put(amx__text *t, const char *s, size_t n)
{
    if (amx__text_reserve(t, n)) {
        memcpy(t->data + t->size, s, n);
        t->size += n;
    }
}

static inline void amx__text_puts(amx__text *t, const char *s) { amx__text_put(t, s, strlen(s)); }

#endif /* AMX_TEXT_OUT_H */
