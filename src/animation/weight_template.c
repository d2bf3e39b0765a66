/* Skeleton weight templates: (channel name, weight) pairs sorted by name, in
 * one allocation (object, entries, strings), or inside a loaded file's block. */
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
    size_t block_size; /* 0 inside a bigger block */
    const char *name;
    template_entry *entries; /* [count], sorted by channel name */
    uint32_t count;
};

amx_result amx__weight_template_validate(const amx_weight_template_desc *desc, amx_error *err)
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

bool amx__weight_template_layout_compute(uint32_t count, size_t string_bytes, amx__entries_layout *out)
{
    return amx__entries_layout_compute(sizeof(amx_weight_template), count, sizeof(template_entry),
                                       _Alignof(template_entry), string_bytes, out);
}

static int compare_entries(const void *a, const void *b)
{
    return strcmp(((const template_entry *)a)->channel, ((const template_entry *)b)->channel);
}

/* Sorts the entries by channel; AMX_ERR_DUPLICATE_NAME when two are equal. */
static amx_result sort_entries(amx_weight_template *tpl, amx_error *err)
{
    if (tpl->count > 1)
        qsort(tpl->entries, tpl->count, sizeof *tpl->entries, compare_entries);
    for (uint32_t i = 1; i < tpl->count; i++)
        if (strcmp(tpl->entries[i - 1].channel, tpl->entries[i].channel) == 0)
            return amx__fail(err, AMX_ERR_DUPLICATE_NAME, "weight template '%s': '%s' listed twice", tpl->name,
                             tpl->entries[i].channel);
    return AMX_OK;
}

amx_result amx__weight_template_build_at(void *mem, const amx_weight_template_desc *desc,
                                         const amx__entries_layout *l, const amx_allocator *alloc,
                                         amx_weight_template **out, amx_error *err)
{
    unsigned char *block = (unsigned char *)mem;
    amx_weight_template *tpl = (amx_weight_template *)block;
    char *strings = (char *)(block + l->strings_at);
    memset(tpl, 0, sizeof *tpl);
    if (alloc) {
        tpl->allocator = *alloc;
        tpl->block_size = l->size;
    }
    tpl->name = amx__string_append(&strings, desc->name);
    tpl->entries = (template_entry *)(void *)(block + l->entries_at);
    tpl->count = desc->count;
    for (uint32_t i = 0; i < desc->count; i++) {
        tpl->entries[i].channel = amx__string_append(&strings, desc->channel_names[i]);
        tpl->entries[i].weight = desc->weights[i];
    }
    amx_result r = sort_entries(tpl, err);
    if (r == AMX_OK)
        *out = tpl;
    return r;
}

amx_result amx_weight_template_create(const amx_weight_template_desc *desc, const amx_allocator *allocator,
                                      amx_weight_template **out, amx_error *err)
{
    amx_allocator alloc;
    amx__entries_layout layout;
    size_t strings;
    if (!desc || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: NULL desc or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "weight template: allocator needs both alloc and free");
    amx_result r = amx__weight_template_validate(desc, err);
    if (r != AMX_OK)
        return r;
    if (!amx__strings_size(desc->name, desc->channel_names, desc->count, &strings) ||
        !amx__weight_template_layout_compute(desc->count, strings, &layout))
        return amx__fail(err, AMX_ERR_LIMIT, "weight template '%s': size overflow", desc->name);
    void *block = amx__alloc(&alloc, layout.size, _Alignof(max_align_t));
    if (!block)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "weight template '%s': out of memory", desc->name);
    r = amx__weight_template_build_at(block, desc, &layout, &alloc, out, err);
    if (r != AMX_OK)
        amx__free(&alloc, block, layout.size);
    return r;
}

void amx_weight_template_free(amx_weight_template *tpl)
{
    if (!tpl || tpl->block_size == 0) /* 0: freed with the block it lives in */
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
