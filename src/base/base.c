/* Version, result strings, allocation and error helpers. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/version.h"
#include "internal.h"

unsigned amx_version(void) { return AMX_VERSION_NUMBER; }

const char *amx_version_string(void) { return AMX_VERSION_STRING; }

const char *amx_result_str(amx_result r)
{
    switch (r) {
#define AMX_RESULT_STR_(name, value, text) \
    case name:                             \
        return text;
        AMX_RESULT_LIST(AMX_RESULT_STR_)
#undef AMX_RESULT_STR_
    default:
        return "unknown result";
    }
}

const char *amx_result_name(amx_result r)
{
    switch (r) {
#define AMX_RESULT_NAME_(name, value, text) \
    case name:                              \
        return #name;
        AMX_RESULT_LIST(AMX_RESULT_NAME_)
#undef AMX_RESULT_NAME_
    default:
        return "AMX_UNKNOWN";
    }
}

/* Default allocator: aligned_alloc needs size to be a multiple of align. */
static void *libc_alloc(void *user, size_t size, size_t align)
{
    (void)user;
    if (align < sizeof(void *))
        align = sizeof(void *);
    size_t rounded = (size + align - 1) & ~(align - 1);
    if (rounded < size)
        return NULL;
    return aligned_alloc(align, rounded);
}

static void libc_free(void *user, void *ptr, size_t size)
{
    (void)user;
    (void)size;
    free(ptr);
}

bool amx__allocator_resolve(const amx_allocator *user, amx_allocator *out)
{
    if (!user || (!user->alloc && !user->free)) {
        out->alloc = libc_alloc;
        out->free = libc_free;
        out->user = NULL;
        return true;
    }
    if (!user->alloc || !user->free)
        return false;
    *out = *user;
    return true;
}

void *amx__alloc(const amx_allocator *a, size_t size, size_t align)
{
    if (size == 0)
        return NULL;
    return a->alloc(a->user, size, align);
}

void *amx__calloc(const amx_allocator *a, size_t size, size_t align)
{
    void *p = amx__alloc(a, size, align);
    if (p)
        memset(p, 0, size);
    return p;
}

void amx__free(const amx_allocator *a, void *ptr, size_t size)
{
    if (ptr)
        a->free(a->user, ptr, size);
}

bool amx__size_mad(size_t a, size_t b, size_t c, size_t *out)
{
    if (b != 0 && a > (SIZE_MAX - c) / b)
        return false;
    *out = a * b + c;
    return true;
}

bool amx__size_carve(size_t *offset, size_t size, size_t align, size_t *start)
{
    size_t at = *offset;
    size_t pad = (align - (at & (align - 1))) & (align - 1);
    if (pad > SIZE_MAX - at)
        return false;
    at += pad;
    if (size > SIZE_MAX - at)
        return false;
    *start = at;
    *offset = at + size;
    return true;
}

amx_result amx__fail(amx_error *err, amx_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

char *amx__strdup(const amx_allocator *a, const char *s, size_t *out_size)
{
    size_t n = strlen(s) + 1;
    char *copy = (char *)amx__alloc(a, n, 1);
    if (copy)
        memcpy(copy, s, n);
    if (out_size)
        *out_size = n;
    return copy;
}

bool amx__all_finite(const float *v, size_t count)
{
    for (size_t i = 0; i < count; i++)
        if (!isfinite(v[i]))
            return false;
    return true;
}

int amx__hex_digit(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}
