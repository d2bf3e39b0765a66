/* Play list manager: a growable array of borrowed (play list, mixer) pairs in
 * the order added. Only adding a pair may allocate (when the array grows). */
#include <math.h>
#include <string.h>

#include "animix/mixer.h"
#include "internal.h"
#include "playlist/playlist_internal.h"

typedef struct playlist_pair {
    amx_playlist *playlist;
    amx_mixer *mixer;
} playlist_pair;

struct amx_playlist_manager {
    amx_allocator allocator;
    playlist_pair *pairs; /* [capacity], the first count used */
    size_t count, capacity;
};

#define FIRST_CAPACITY 4u

amx_result amx_playlist_manager_create(const amx_allocator *allocator, amx_playlist_manager **out)
{
    amx_allocator alloc;
    if (!out || !amx__allocator_resolve(allocator, &alloc))
        return AMX_ERR_INVALID_ARGUMENT;
    amx_playlist_manager *mgr =
        (amx_playlist_manager *)amx__calloc(&alloc, sizeof *mgr, _Alignof(amx_playlist_manager));
    if (!mgr)
        return AMX_ERR_OUT_OF_MEMORY;
    mgr->allocator = alloc;
    *out = mgr;
    return AMX_OK;
}

void amx_playlist_manager_free(amx_playlist_manager *mgr)
{
    if (!mgr)
        return;
    amx_allocator alloc = mgr->allocator;
    amx__free(&alloc, mgr->pairs, mgr->capacity * sizeof(playlist_pair));
    amx__free(&alloc, mgr, sizeof *mgr);
}

/* Index of the pair of pl, or count when absent. */
static size_t find_pair(const amx_playlist_manager *mgr, const amx_playlist *pl)
{
    size_t i = 0;
    while (i < mgr->count && mgr->pairs[i].playlist != pl)
        i++;
    return i;
}

/* Doubles the capacity (a new block, then the old one is freed). */
static amx_result grow(amx_playlist_manager *mgr)
{
    size_t capacity = mgr->capacity ? mgr->capacity * 2u : FIRST_CAPACITY, bytes;
    if (capacity < mgr->capacity || !amx__size_mad(capacity, sizeof(playlist_pair), 0, &bytes))
        return AMX_ERR_OUT_OF_MEMORY;
    playlist_pair *pairs = (playlist_pair *)amx__alloc(&mgr->allocator, bytes, _Alignof(playlist_pair));
    if (!pairs)
        return AMX_ERR_OUT_OF_MEMORY;
    if (mgr->count)
        memcpy(pairs, mgr->pairs, mgr->count * sizeof(playlist_pair));
    amx__free(&mgr->allocator, mgr->pairs, mgr->capacity * sizeof(playlist_pair));
    mgr->pairs = pairs;
    mgr->capacity = capacity;
    return AMX_OK;
}

amx_result amx_playlist_manager_add(amx_playlist_manager *mgr, amx_playlist *pl, amx_mixer *mixer)
{
    if (!mgr || !pl || !mixer)
        return AMX_ERR_INVALID_ARGUMENT;
    size_t i = find_pair(mgr, pl);
    if (i == mgr->count) {
        if (mgr->count == mgr->capacity) {
            amx_result r = grow(mgr);
            if (r != AMX_OK)
                return r;
        }
        mgr->pairs[i].playlist = pl;
        mgr->count++;
    }
    mgr->pairs[i].mixer = mixer;
    return AMX_OK;
}

amx_result amx_playlist_manager_remove(amx_playlist_manager *mgr, const amx_playlist *pl)
{
    if (!mgr || !pl)
        return AMX_ERR_INVALID_ARGUMENT;
    size_t i = find_pair(mgr, pl);
    if (i == mgr->count)
        return AMX_ERR_NOT_FOUND;
    memmove(&mgr->pairs[i], &mgr->pairs[i + 1], (mgr->count - i - 1) * sizeof(playlist_pair));
    mgr->count--;
    return AMX_OK;
}

size_t amx_playlist_manager_count(const amx_playlist_manager *mgr) { return mgr ? mgr->count : 0; }

/* Sets up every pair, evaluating `lists` of those that succeed when eval. */
static amx_result run_pairs(amx_playlist_manager *mgr, double global_time, bool eval, uint32_t lists)
{
    amx_result first = AMX_OK;
    for (size_t i = 0; i < mgr->count; i++) {
        amx_result r = amx_playlist_setup_mixer(mgr->pairs[i].playlist, mgr->pairs[i].mixer, global_time);
        if (r == AMX_OK && eval)
            amx_mixer_eval(mgr->pairs[i].mixer, lists);
        if (first == AMX_OK)
            first = r;
    }
    return first;
}

amx_result amx_playlist_manager_animate(amx_playlist_manager *mgr, double global_time, uint32_t lists)
{
    if (!mgr || (lists & ~AMX_EVAL_ALL))
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    return run_pairs(mgr, global_time, true, lists);
}

amx_result amx_playlist_manager_setup(amx_playlist_manager *mgr, double global_time)
{
    if (!mgr)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    return run_pairs(mgr, global_time, false, 0u);
}
