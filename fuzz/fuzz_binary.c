/* Fuzz target: native .amx files through amx_asset_load_binary and the
 * consumer path. A file that loads must save back to the same bytes, and the
 * saved file must load to the same asset.
 *
 * Mutated inputs almost never carry a valid CRC-32, which would stop the
 * fuzzer at the checksum; so each input is loaded twice: as it is (header,
 * size and checksum checks), then with the header's size and CRC fields
 * rewritten to match the content, which takes the mutations into the
 * section parsers and the validation. */
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#include "fuzz_common.h"
#include "io/binary_internal.h"

static void put_le32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void put_le64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void load_and_check(const unsigned char *data, size_t size)
{
    amx_asset *asset = NULL;
    amx_error err;
    if (amx_asset_load_binary(data, size, fz_allocator(), &asset, &err) == AMX_OK) {
        fz_consume(asset);
        fz_binary_round_trip(asset, data, size);
        amx_asset_free(asset);
    } else {
        FZ_CHECK(asset == NULL, "failed load wrote *out");
        FZ_CHECK(err.message[0] != 0, "binary error without a message (%s)", amx_result_name(err.code));
    }
    fz_check_no_leak("binary");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    load_and_check(data, size);
    if (size < AMX__BIN_CRC_FROM)
        return 0;
    unsigned char *fixed = (unsigned char *)malloc(size);
    FZ_CHECK(fixed != NULL, "out of memory");
    memcpy(fixed, data, size);
    put_le64(fixed + AMX__BIN_OFFSET_SIZE, (uint64_t)size);
    put_le32(fixed + AMX__BIN_OFFSET_CRC, amx__crc32(0, fixed + AMX__BIN_CRC_FROM, size - AMX__BIN_CRC_FROM));
    if (memcmp(fixed, data, size) != 0)
        load_and_check(fixed, size);
    free(fixed);
    return 0;
}
