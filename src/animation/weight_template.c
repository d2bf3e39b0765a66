/* Skeleton weight templates: (channel name, weight) pairs sorted by name, in
 * one allocation (object, entries, strings). */
#include <stdlib.h>
#include <string.h>

#include "animation/animation_internal.h"
#include "internal.h"

typedef struct template_entry {
    const char *channel;
    float weight;
} template_entry;

struct amx_weight_template {
    amx_allocator allocator;
    size_t block_size;
    const char *name;
    template_entry *entries; /* [count], sorted by channel name */
    uint32_t count;
};

static amx_result validate_desc(const amx_weight_template_desc *desc, amx_error *err)
{
    if (!desc->name || !desc->name[0])
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: missing name");
    if (desc->count > 0 && (!desc->channel_names || !desc->weights))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template '%s': missing arrays", desc->name);
    for (uint32_t i = 0; i < desc->count; i++) {
        const char *channel = desc->channel_names[i];
        float w = desc->weights[i];
        if (!channel || !channel[0])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template '%s': entry %u has no name",
                             desc->name, i);
        if (!(w >= 0.0f && w <= 1.0f)) /* also rejects NaN */
            return amx__fail(err, AMX_ERR_INVALID_WEIGHT, "weight template '%s': weight of '%s' not in [0, 1]",
                             desc->name, channel);
    }
    return AMX_OK;
}

/* Total block size and the offsets of the entries and strings; false on overflow. */
static bool compute_layout(const amx_weight_template_desc *desc, size_t *entries_at, size_t *strings_at,
                           size_t *total)
{
    size_t offset = sizeof(amx_weight_template), strings, entries_size;
    if (!amx__strings_size(desc->name, desc->channel_names, desc->count, &strings))
        return false;
    if (!amx__size_mad(desc->count, sizeof(template_entry), 0, &entries_size) ||
        !amx__size_carve(&offset, entries_size, _Alignof(template_entry), entries_at) ||
        !amx__size_carve(&offset, strings, 1, strings_at))
        return false;
    *total = offset;
    return true;
}

static int compare_entries(const void *a, const void *b)
{
    return strcmp(((const template_entry *)a)->channel, ((const template_entry *)b)->channel);
}

amx_result amx_weight_template_create(const amx_weight_template_desc *desc, const amx_allocator *allocator,
                                      amx_weight_template **out, amx_error *err)
{
    amx_allocator alloc;
    size_t entries_at, strings_at, total;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL desc or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: allocator needs both alloc and free");
    amx_result r = validate_desc(desc, err);
    if (r != AMX_OK)
        return r;
    if (!compute_layout(desc, &entries_at, &strings_at, &total))
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': size overflow", desc->name);
    unsigned char *block = (unsigned char *)amx__alloc(&alloc, total, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': out of memory", desc->name);

    amx_weight_template *tpl = (amx_weight_template *)block;
    char *strings = (char *)(block + strings_at);
    tpl->allocator = alloc;
    tpl->block_size = total;
    tpl->name = amx__string_append(&strings, desc->name);
    tpl->entries = (template_entry *)(block + entries_at);
    tpl->count = desc->count;
    for (uint32_t i = 0; i < desc->count; i++) {
        tpl->entries[i].channel = amx__string_append(&strings, desc->channel_names[i]);
        tpl->entries[i].weight = desc->weights[i];
    }
    if (tpl->count > 1)
        qsort(tpl->entries, tpl->count, sizeof *tpl->entries, compare_entries);
    for (uint32_t i = 1; i < tpl->count; i++) {
        if (strcmp(tpl->entries[i - 1].channel, tpl->entries[i].channel) == 0) {
            r = amx__fail(err, AMX_ERR_DUPLICATE_NAME, "weight template '%s': '%s' listed twice", desc->name,
                          tpl->entries[i].channel);
            amx__free(&alloc, block, total);
            return r;
        }
    }
    *out = tpl;
    return AMX_OK;
}

void amx_weight_template_free(amx_weight_template *tpl)
{
    if (!tpl)
        return;
    amx_allocator alloc = tpl->allocator;
    amx__free(&alloc, tpl, tpl->block_size);
}

const char *amx_weight_template_name(const amx_weight_template *tpl) { return tpl ? tpl->name : NULL; }

uint32_t amx_weight_template_count(const amx_weight_template *tpl) { return tpl ? tpl->count : 0u; }

const char *amx_weight_template_channel(const amx_weight_template *tpl, uint32_t index)
{
    return tpl && index < tpl->count ? tpl->entries[index].channel : NULL;
}

float amx_weight_template_weight(const amx_weight_template *tpl, uint32_t index)
{
    return tpl && index < tpl->count ? tpl->entries[index].weight : 0.0f;
}
