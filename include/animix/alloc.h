/* animix/alloc.h - user allocators.
 *
 * Every object that allocates is created with an optional amx_allocator and
 * keeps a copy of it, so its free function uses the same one. A NULL pointer
 * or a zero-initialised struct means the C library (aligned malloc/free).
 * Setting only one of alloc/free is an error (AMX_ERR_INVALID_ARGUMENT).
 * free receives the size that was requested, so arenas and stack allocators
 * work. animix never allocates during per-frame evaluation. */
#ifndef AMX_ALLOC_H
#define AMX_ALLOC_H

#include "api.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_allocator {
    /* Returns size bytes aligned to align (a power of two <= 64), or NULL. */
    void *(*alloc)(void *user, size_t size, size_t align);
    /* Releases a block returned by alloc; size is the size asked for. */
    void (*free)(void *user, void *ptr, size_t size);
    void *user; /* passed back to both functions */
} amx_allocator;

#ifdef __cplusplus
}
#endif

#endif /* AMX_ALLOC_H */
