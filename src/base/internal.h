/* Internal helpers shared by every module: allocation through the user
 * allocator, overflow-checked sizes, error reporting. Not installed. */
#ifndef AMX_INTERNAL_H
#define AMX_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/alloc.h"
#include "animix/result.h"

#if defined(__GNUC__) || defined(__clang__)
#define AMX_PRINTF_LIKE(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define AMX_PRINTF_LIKE(fmt, args)
#endif

/* Resolves a user allocator: NULL or all-zero gives the C library's. Returns
 * false when only one of alloc/free is set. */
bool amx__allocator_resolve(const amx_allocator *user, amx_allocator *out);

/* size bytes aligned to align (power of two <= 64); NULL on failure or size 0. */
void *amx__alloc(const amx_allocator *a, size_t size, size_t align);
/* Zero-filled amx__alloc. */
void *amx__calloc(const amx_allocator *a, size_t size, size_t align);
void amx__free(const amx_allocator *a, void *ptr, size_t size);

/* *out = a * b + c; false on overflow. */
bool amx__size_mad(size_t a, size_t b, size_t c, size_t *out);
/* Rounds *offset up to align and adds size (carving one block); false on overflow. */
bool amx__size_carve(size_t *offset, size_t size, size_t align, size_t *start);

/* Fills err (when non-NULL) with code and a formatted message; returns code. */
amx_result amx__fail(amx_error *err, amx_result code, const char *fmt, ...) AMX_PRINTF_LIKE(3, 4);

/* 0..15 for a hexadecimal digit (either case), -1 otherwise. */
int amx__hex_digit(int c);

/* Copy of a NUL-terminated string into allocator memory (size strlen + 1). */
char *amx__strdup(const amx_allocator *a, const char *s, size_t *out_size);

/* ---- sorted name indexes (names.c), for names known all at once ---- */

/* A name and the index of what it names (the name is not copied). */
typedef struct amx__name_ref {
    const char *name;
    uint32_t index;
} amx__name_ref;

/* Sorts refs[count] by name (strcmp), equal names by index. O(n log n). */
void amx__name_refs_sort(amx__name_ref *refs, size_t count);
/* In sorted refs, the duplicate an in-order scan meets first: the smallest
 * index *second whose name an earlier index *first (the first such) also has;
 * false when all names differ. O(n). */
bool amx__name_refs_first_duplicate(const amx__name_ref *refs, size_t count, uint32_t *first, uint32_t *second);
/* Binary search of sorted refs: *index of the lowest-index ref named name;
 * false when none is. */
bool amx__name_refs_find(const amx__name_ref *refs, size_t count, const char *name, uint32_t *index);

/* ---- hash index (names.c), for lookups between insertions ---- */

/* uint32 items (never AMX__HASH_EMPTY) under 64-bit hashes; equal hashes are
 * returned in turn, the caller compares what they stand for. Zero-initialise;
 * at most half full, so a probe meets a free slot. O(1) expected per call. */
typedef struct amx__hash_index {
    uint64_t *hashes;
    uint32_t *items;
    size_t capacity, count; /* capacity: 0 or a power of two */
} amx__hash_index;

#define AMX__HASH_EMPTY UINT32_MAX
#define AMX__HASH_START SIZE_MAX

/* FNV-1a of n bytes. */
uint64_t amx__hash_bytes(const void *data, size_t n);
/* Adds item under hash (growing the table through a); false when out of memory. */
bool amx__hash_index_insert(amx__hash_index *h, const amx_allocator *a, uint64_t hash, uint32_t item);
/* The next item stored under hash after *cursor (start with *cursor =
 * AMX__HASH_START), or AMX__HASH_EMPTY when there is no more. */
uint32_t amx__hash_index_next(const amx__hash_index *h, uint64_t hash, size_t *cursor);
void amx__hash_index_free(amx__hash_index *h, const amx_allocator *a);

/* True when every float of the array is finite. */
bool amx__all_finite(const float *v, size_t count);

#endif /* AMX_INTERNAL_H */
