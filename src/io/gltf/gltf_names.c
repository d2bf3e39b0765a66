/* Object names: the glTF name, or "<fallback><index>" when there is none, made
 * unique by appending "#<index>" to every name that several objects share. */
#include <stdio.h>
#include <string.h>

#include "gltf_internal.h"

/* Appending rounds before giving up (each round makes the colliding names
 * longer and distinct; a second round needs a name that already ends in
 * "#<index>"). */
#define GLTF_DEDUPE_ROUNDS 8

amx_result amx__gltf_base_name(amx_gltf_doc *d, const char *name, const char *fallback, uint32_t index,
                               char **out, size_t *out_size)
{
    char generated[48];
    if (!name || !name[0]) {
        snprintf(generated, sizeof generated, "%s%u", fallback, index);
        name = generated;
    }
    char *copy = amx__strdup(&d->alloc, name, out_size);
    if (!copy)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "%s %u: out of memory for its name", fallback, index);
    *out = copy;
    return AMX_OK;
}

/* Marks in dup[] every name equal to another one; returns the number of equal pairs. */
static uint32_t mark_duplicates(char *const *names, uint32_t count, amx__name_ref *refs, bool *dup)
{
    for (uint32_t i = 0; i < count; i++) {
        refs[i].name = names[i];
        refs[i].index = i;
        dup[i] = false;
    }
    amx__name_refs_sort(refs, count);
    uint32_t marked = 0;
    for (uint32_t i = 1; i < count; i++) {
        if (strcmp(refs[i - 1].name, refs[i].name) != 0)
            continue;
        dup[refs[i - 1].index] = dup[refs[i].index] = true;
        marked++;
    }
    return marked;
}

static amx_result append_index(amx_gltf_doc *d, char **name, size_t *size, uint32_t index, const char *what)
{
    char suffix[16];
    int n = snprintf(suffix, sizeof suffix, "#%u", index);
    size_t len = strlen(*name), grown = len + (size_t)n + 1;
    char *copy = (char *)amx__alloc(&d->alloc, grown, 1);
    if (!copy)
        return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "%s %u: out of memory for its name", what, index);
    memcpy(copy, *name, len);
    memcpy(copy + len, suffix, (size_t)n + 1);
    amx__free(&d->alloc, *name, *size);
    *name = copy;
    *size = grown;
    return AMX_OK;
}

amx_result amx__gltf_dedupe_names(amx_gltf_doc *d, char **names, size_t *sizes, uint32_t count,
                                  const char *what)
{
    if (count < 2)
        return AMX_OK;
    amx__name_ref *refs = (amx__name_ref *)amx__gltf_alloc_array(d, count, sizeof *refs);
    bool *dup = (bool *)amx__gltf_alloc_array(d, count, sizeof *dup);
    amx_result r = refs && dup ? AMX_OK : amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "%s names: out of memory", what);
    for (int round = 0; r == AMX_OK; round++) {
        if (mark_duplicates(names, count, refs, dup) == 0)
            break;
        if (round == GLTF_DEDUPE_ROUNDS) {
            r = amx__fail(d->err, AMX_ERR_DUPLICATE_NAME, "%s names: cannot be made unique", what);
            break;
        }
        for (uint32_t i = 0; i < count && r == AMX_OK; i++)
            if (dup[i])
                r = append_index(d, &names[i], &sizes[i], i, what);
    }
    amx__gltf_free_array(d, refs, count, sizeof *refs);
    amx__gltf_free_array(d, dup, count, sizeof *dup);
    return r;
}

void amx__gltf_free_names(amx_gltf_doc *d, char **names, size_t *sizes, uint32_t count)
{
    for (uint32_t i = 0; names && sizes && i < count; i++)
        amx__free(&d->alloc, names[i], sizes[i]);
    amx__gltf_free_array(d, names, count, sizeof *names);
    amx__gltf_free_array(d, sizes, count, sizeof *sizes);
}
