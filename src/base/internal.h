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

/* True when every float of the array is finite. */
bool amx__all_finite(const float *v, size_t count);

#endif /* AMX_INTERNAL_H */
