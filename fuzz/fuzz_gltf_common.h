/* Shared by the glTF fuzz targets (JSON and GLB): the load with an external
 * file reader that serves a fixed pattern, then the consumer path and the
 * binary round trip. */
#ifndef AMX_FUZZ_GLTF_COMMON_H
#define AMX_FUZZ_GLTF_COMMON_H

#include <stdlib.h>
#include <string.h>

#include "animix/gltf.h"
#include "fuzz_common.h"

#define FZ_EXTERNAL_FLOATS 256u

/* Every external URI reads as 256 increasing floats (0, 1/32, 2/32, ...),
 * except names starting with "missing", which fail like an absent file. */
static inline amx_result fz_gltf_read_file(void *user, const char *uri, size_t byte_length, amx_buffer *out)
{
    (void)user;
    (void)byte_length;
    if (strncmp(uri, "missing", 7) == 0)
        return AMX_ERR_IO;
    float *values = (float *)malloc(FZ_EXTERNAL_FLOATS * sizeof(float));
    if (!values)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < FZ_EXTERNAL_FLOATS; i++)
        values[i] = (float)i / 32.0f;
    memset(out, 0, sizeof *out);
    out->data = values;
    out->size = out->capacity = FZ_EXTERNAL_FLOATS * sizeof(float);
    return AMX_OK;
}

static inline int fz_gltf_run(const uint8_t *data, size_t size)
{
    amx_gltf_options options;
    memset(&options, 0, sizeof options);
    options.read_file = fz_gltf_read_file;
    options.max_keys = 1u << 16; /* keeps each input fast; the limit path is tested too */
    amx_asset *asset = NULL;
    amx_error err;
    if (amx_gltf_load(data, size, &options, fz_allocator(), &asset, &err) == AMX_OK) {
        fz_consume(asset);
        fz_binary_round_trip(asset, NULL, 0);
        amx_asset_free(asset);
    } else {
        FZ_CHECK(asset == NULL, "failed load wrote *out");
        FZ_CHECK(err.message[0] != 0, "glTF error without a message (%s)", amx_result_name(err.code));
    }
    fz_check_no_leak("glTF");
    return 0;
}

#endif /* AMX_FUZZ_GLTF_COMMON_H */
