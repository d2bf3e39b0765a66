/* The growing text of the text writers (text_out.h). */
#include <stdint.h>

#include "internal.h"
#include "io/text_out.h"

bool amx__text_reserve(amx__text *t, size_t n)
{
    if (t->failed)
        return false;
    if (n < t->capacity - t->size)
        return true;
    size_t capacity = t->capacity ? t->capacity : 4096;
    while (n >= capacity - t->size) {
        if (capacity > SIZE_MAX / 2) {
            t->failed = true;
            return false;
        }
        capacity *= 2;
    }
    char *grown = (char *)amx__alloc(&t->alloc, capacity, 1);
    if (!grown) {
        t->failed = true;
        return false;
    }
    if (t->size)
        memcpy(grown, t->data, t->size);
    amx__free(&t->alloc, t->data, t->capacity);
    t->data = grown;
    t->capacity = capacity;
    return true;
}
