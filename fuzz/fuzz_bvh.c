/* Fuzz target: BVH motion capture files through amx_bvh_load and the
 * consumer path, then the binary round trip of the imported asset. */
#include "animix/bvh.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    amx_bvh_options options = {256u, 1u << 14}; /* keeps each input fast */
    amx_asset *asset = NULL;
    amx_error err;
    if (amx_bvh_load(data, size, "fuzz", &options, fz_allocator(), &asset, &err) == AMX_OK) {
        fz_consume(asset);
        fz_binary_round_trip(asset, NULL, 0);
        amx_asset_free(asset);
    } else {
        FZ_CHECK(asset == NULL, "failed load wrote *out");
        FZ_CHECK(err.message[0] != 0, "BVH error without a message (%s)", amx_result_name(err.code));
    }
    fz_check_no_leak("BVH");
    return 0;
}
