/* Allocation and error helpers shared by the importer's files. */
#include <string.h>

#include "gltf_internal.h"

void *amx__gltf_alloc_array(amx_gltf_doc *d, size_t count, size_t size)
{
    size_t bytes;
    if (!amx__size_mad(count, size, 0, &bytes))
        return NULL;
    return amx__alloc(&d->alloc, bytes, 16);
}

void amx__gltf_free_array(amx_gltf_doc *d, void *p, size_t count, size_t size)
{
    amx__free(&d->alloc, p, count * size);
}

amx_result amx__gltf_oom(amx_gltf_doc *d, const char *what)
{
    return amx__fail(d->err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", what);
}

amx_result amx__gltf_wrap(amx_gltf_doc *d, amx_result code, const amx_error *inner, const char *what)
{
    /* inner is a separate buffer: the message is copied, never formatted into itself. */
    return amx__fail(d->err, code, "%s: %s", what, inner->message);
}
