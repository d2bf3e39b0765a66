/* Entry points of the Assimp importer that exist in every build: whether
 * Assimp is available, and the refusal when it is not. */
#include "animix/assimp.h"
#include "internal.h"

bool amx_assimp_available(void) { return AMX_HAVE_ASSIMP != 0; }

#if !AMX_HAVE_ASSIMP
amx_result amx_assimp_load(const void *data, size_t size, const char *hint, const amx_allocator *allocator,
                           amx_asset **out, amx_error *err)
{
    (void)data;
    (void)size;
    (void)allocator;
    (void)out;
    return amx__fail(err, AMX_ERR_UNSUPPORTED, "%s: animix was built without Assimp (install libassimp-dev)",
                     hint ? hint : "file");
}

amx_result amx_assimp_load_file(const char *path, const amx_allocator *allocator, amx_asset **out,
                                amx_error *err)
{
    return amx_assimp_load(NULL, 0, path, allocator, out, err);
}
#endif
