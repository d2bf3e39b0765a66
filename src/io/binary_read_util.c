/* Messages, bounds-checked primitives and block space of the binary reader. */
#include <stdalign.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "io/binary_reader.h"

/* ---- messages ---- */

/* "animation 2 'run', track 'Hips.pos'" from ld->where. */
static void format_where(const amx__bin_where *w, char *out, size_t size)
{
    int n = snprintf(out, size, "%s", w->what ? w->what : "file");
    if (w->index != AMX__BIN_NO_INDEX && n >= 0 && (size_t)n < size)
        n += snprintf(out + n, size - (size_t)n, " %u", w->index);
    if (w->name.len && n >= 0 && (size_t)n < size)
        n += snprintf(out + n, size - (size_t)n, " '%.*s'", amx__bin_shown(w->name), amx__bin_text(w->name));
    if (w->in_track && n >= 0 && (size_t)n < size) {
        if (w->track_name.len)
            snprintf(out + n, size - (size_t)n, ", track '%.*s'", amx__bin_shown(w->track_name),
                     amx__bin_text(w->track_name));
        else
            snprintf(out + n, size - (size_t)n, ", track %u", w->track);
    }
}

amx_result amx__bin_fail(amx__bin_loader *ld, amx_result code, const char *fmt, ...)
{
    char text[AMX_ERROR_MESSAGE_SIZE], where[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    format_where(&ld->where, where, sizeof where);
    return amx__fail(ld->err, code, "%s: %s", where, text);
}

void amx__bin_at(amx__bin_loader *ld, const char *what, uint32_t index, amx__bin_string_ref name)
{
    ld->where.what = what;
    ld->where.index = index;
    ld->where.name = name;
    ld->where.in_track = false;
}

void amx__bin_at_track(amx__bin_loader *ld, uint32_t track, amx__bin_string_ref name)
{
    ld->where.in_track = true;
    ld->where.track = track;
    ld->where.track_name = name;
}

amx_result amx__bin_truncated(amx__bin_loader *ld, const char *what)
{
    return amx__bin_fail(ld, AMX_ERR_TRUNCATED, "%s truncated at byte %zu", what, (size_t)(ld->cur.p - ld->file));
}

/* The error a validator or builder reported, prefixed with the object. */
/* A builder's INVALID_ARGUMENT (an empty name, no bones) is the file's fault
 * here: reported as INVALID_DATA. */
amx_result amx__bin_rethrow(amx__bin_loader *ld, amx_result r, const amx_error *inner)
{
    if (r == AMX_ERR_INVALID_ARGUMENT)
        r = AMX_ERR_INVALID_DATA;
    return r == AMX_OK ? r : amx__bin_fail(ld, r, "%s", inner->message);
}

/* ---- primitives ---- */

amx_result amx__bin_u8(amx__bin_loader *ld, uint8_t *v, const char *what)
{
    return amx__cur_u8(&ld->cur, v) ? AMX_OK : amx__bin_truncated(ld, what);
}

amx_result amx__bin_u32(amx__bin_loader *ld, uint32_t *v, const char *what)
{
    return amx__cur_u32(&ld->cur, v) ? AMX_OK : amx__bin_truncated(ld, what);
}

amx_result amx__bin_f32(amx__bin_loader *ld, float *v, const char *what)
{
    return amx__cur_f32(&ld->cur, v) ? AMX_OK : amx__bin_truncated(ld, what);
}

/* count 32-bit words into dst (NULL: skipped). */
amx_result amx__bin_words(amx__bin_loader *ld, void *dst, size_t count, const char *what)
{
    return amx__cur_words(&ld->cur, dst, count) ? AMX_OK : amx__bin_truncated(ld, what);
}

/* A count of items of at least min_bytes each: AMX_ERR_TRUNCATED when they
 * cannot fit in the bytes left (checked before anything is sized or allocated). */
amx_result amx__bin_fits(amx__bin_loader *ld, size_t count, size_t min_bytes, const char *what)
{
    if (count > ld->cur.left / min_bytes)
        return amx__bin_fail(ld, AMX_ERR_TRUNCATED, "%zu %s need at least %zu bytes each, %zu bytes left", count, what,
                             min_bytes, ld->cur.left);
    return AMX_OK;
}

amx_result amx__bin_string(amx__bin_loader *ld, amx__bin_string_ref *s, const char *what)
{
    uint32_t len = 0;
    AMX__TRY(amx__bin_u32(ld, &len, what));
    const unsigned char *bytes = ld->cur.p;
    if (!amx__cur_bytes(&ld->cur, NULL, len))
        return amx__bin_truncated(ld, what);
    if (len > 0 && memchr(bytes, 0, len))
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "%s contains a NUL byte", what);
    s->bytes = bytes;
    s->len = len;
    return AMX_OK;
}

/* Byte-wise order of two file strings, as strcmp. */
static int compare_strings(amx__bin_string_ref a, amx__bin_string_ref b)
{
    uint32_t n = a.len < b.len ? a.len : b.len;
    int c = n > 0 ? memcmp(a.bytes, b.bytes, n) : 0;
    return c != 0 ? c : (a.len > b.len) - (a.len < b.len);
}

/* Names of sorted lists must be strictly increasing. */
amx_result amx__bin_check_order(amx__bin_loader *ld, amx__bin_string_ref prev, amx__bin_string_ref cur,
                                const char *what)
{
    int c = compare_strings(prev, cur);
    if (c == 0)
        return amx__bin_fail(ld, AMX_ERR_DUPLICATE_NAME, "two %s named '%.*s'", what, amx__bin_shown(cur),
                             amx__bin_text(cur));
    if (c > 0)
        return amx__bin_fail(ld, AMX_ERR_INVALID_DATA, "%s not sorted by name ('%.*s' after '%.*s')", what,
                             amx__bin_shown(cur), amx__bin_text(cur), amx__bin_shown(prev), amx__bin_text(prev));
    return AMX_OK;
}

/* Adds a string's bytes and its NUL to *total; false on overflow. */
bool amx__bin_add_string(size_t *total, amx__bin_string_ref s)
{
    size_t n = (size_t)s.len + 1u; /* s.len < the file's size: no overflow */
    if (n > SIZE_MAX - *total)
        return false;
    *total += n;
    return true;
}

/* ---- space in the block ---- */

/* Lays out the next object; *mem is its place (NULL in the plan pass). */
amx_result amx__bin_take_object(amx__bin_loader *ld, size_t size, unsigned char **mem)
{
    size_t start;
    if (!amx__size_carve(&ld->at, size, alignof(max_align_t), &start))
        return amx__bin_fail(ld, AMX_ERR_LIMIT, "the asset is too large for the address space");
    *mem = ld->building ? ld->block + start : NULL;
    return AMX_OK;
}

/* count elements from the current object's scratch (NULL in the plan pass);
 * *ok becomes false on overflow. */
void *amx__bin_take_transient(amx__bin_loader *ld, size_t count, size_t elem, size_t align, bool *ok)
{
    size_t bytes, start;
    if (!amx__size_mad(count, elem, 0, &bytes) || !amx__size_carve(&ld->transient_used, bytes, align, &start)) {
        *ok = false;
        return NULL;
    }
    if (!ld->building) {
        if (ld->transient_used > ld->plan.transient)
            ld->plan.transient = ld->transient_used;
        return NULL;
    }
    if (ld->transient_used > ld->plan.transient) { /* cannot happen: both passes carve alike */
        *ok = false;
        return NULL;
    }
    return ld->transient + start;
}

/* A NUL-terminated copy of s in scratch (NULL in the plan pass). */
const char *amx__bin_stash(amx__bin_loader *ld, amx__bin_string_ref s, bool *ok)
{
    char *copy = (char *)amx__bin_take_transient(ld, (size_t)s.len + 1u, 1, 1, ok);
    if (copy) {
        memcpy(copy, s.bytes, s.len);
        copy[s.len] = '\0';
    }
    return copy;
}
