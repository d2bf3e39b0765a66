/* Name and key indexes, the one helper behind duplicate-name checks and
 * lookups in loops (instead of comparing every pair): a sorted index of names
 * known all at once (O(n log n)), and a hash index for lookups interleaved
 * with insertions (O(1) expected each). */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static int compare_name_refs(const void *a, const void *b)
{
    const amx__name_ref *x = (const amx__name_ref *)a, *y = (const amx__name_ref *)b;
    int c = strcmp(x->name, y->name);
    return c != 0 ? c : (x->index > y->index) - (x->index < y->index);
}

void amx__name_refs_sort(amx__name_ref *refs, size_t count)
{
    if (count > 1)
        qsort(refs, count, sizeof *refs, compare_name_refs);
}

bool amx__name_refs_first_duplicate(const amx__name_ref *refs, size_t count, uint32_t *first, uint32_t *second)
{
    bool found = false;
    for (size_t i = 1; i < count; i++) {
        if (strcmp(refs[i - 1].name, refs[i].name) != 0)
            continue;
        /* equal names are sorted by index: refs[i] is the second of its group
         * only when refs[i - 2] differs */
        if (i >= 2 && strcmp(refs[i - 2].name, refs[i].name) == 0)
            continue;
        if (!found || refs[i].index < *second) {
            *first = refs[i - 1].index;
            *second = refs[i].index;
            found = true;
        }
    }
    return found;
}

bool amx__name_refs_find(const amx__name_ref *refs, size_t count, const char *name, uint32_t *index)
{
    size_t lo = 0, hi = count; /* the first ref >= name is in [lo, hi] */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (strcmp(refs[mid].name, name) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo == count || strcmp(refs[lo].name, name) != 0)
        return false;
    *index = refs[lo].index;
    return true;
}

/* ---- hash index ---- */

uint64_t amx__hash_bytes(const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

static size_t slot_of(uint64_t hash, size_t capacity) { return (size_t)(hash ^ (hash >> 29)) & (capacity - 1); }

/* Places (hash, item) in the first free slot of its probe sequence. */
static void place(amx__hash_index *h, uint64_t hash, uint32_t item)
{
    size_t s = slot_of(hash, h->capacity);
    while (h->items[s] != AMX__HASH_EMPTY)
        s = (s + 1) & (h->capacity - 1);
    h->hashes[s] = hash;
    h->items[s] = item;
}

/* Doubles the table (or makes one of 64 slots), moving every entry. */
static bool grow(amx__hash_index *h, const amx_allocator *a)
{
    size_t capacity = h->capacity ? 2 * h->capacity : 64;
    if (capacity > SIZE_MAX / sizeof(uint64_t))
        return false;
    uint64_t *hashes = (uint64_t *)amx__alloc(a, capacity * sizeof *hashes, _Alignof(uint64_t));
    uint32_t *items = (uint32_t *)amx__alloc(a, capacity * sizeof *items, _Alignof(uint32_t));
    if (!hashes || !items) {
        amx__free(a, hashes, capacity * sizeof *hashes);
        amx__free(a, items, capacity * sizeof *items);
        return false;
    }
    amx__hash_index old = *h;
    h->hashes = hashes;
    h->items = items;
    h->capacity = capacity;
    for (size_t s = 0; s < capacity; s++)
        items[s] = AMX__HASH_EMPTY;
    for (size_t s = 0; s < old.capacity; s++)
        if (old.items[s] != AMX__HASH_EMPTY)
            place(h, old.hashes[s], old.items[s]);
    amx__hash_index_free(&old, a);
    return true;
}

bool amx__hash_index_insert(amx__hash_index *h, const amx_allocator *a, uint64_t hash, uint32_t item)
{
    if ((h->count + 1) * 2 > h->capacity && !grow(h, a)) /* at most half full */
        return false;
    place(h, hash, item);
    h->count++;
    return true;
}

uint32_t amx__hash_index_next(const amx__hash_index *h, uint64_t hash, size_t *cursor)
{
    if (h->capacity == 0)
        return AMX__HASH_EMPTY;
    size_t s = *cursor == AMX__HASH_START ? slot_of(hash, h->capacity) : (*cursor + 1) & (h->capacity - 1);
    for (; h->items[s] != AMX__HASH_EMPTY; s = (s + 1) & (h->capacity - 1)) {
        if (h->hashes[s] == hash) {
            *cursor = s;
            return h->items[s];
        }
    }
    return AMX__HASH_EMPTY;
}

void amx__hash_index_free(amx__hash_index *h, const amx_allocator *a)
{
    amx__free(a, h->hashes, h->capacity * sizeof *h->hashes);
    amx__free(a, h->items, h->capacity * sizeof *h->items);
    h->hashes = NULL;
    h->items = NULL;
    h->capacity = h->count = 0;
}
