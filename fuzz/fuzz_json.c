/* Fuzz target: native JSON files through amx_asset_load_json and the
 * consumer path. A text that loads must save to a text that loads back to the
 * same asset and saves again to the same text; and the asset survives the
 * binary format too (JSON -> binary -> JSON gives the same text). */
#include <string.h>

#include "animix/amx_format.h"
#include "animix/json_format.h"
#include "fuzz_common.h"

/* JSON -> binary -> JSON: the text of the asset the binary file loads is the
 * text of the asset itself. */
static void check_cross_format(const amx_asset *asset)
{
    amx_buffer file, text_a, text_b;
    amx_asset *from_binary = NULL;
    amx_error err;
    FZ_CHECK(amx_asset_save_binary(asset, fz_allocator(), &file, &err) == AMX_OK, "save_binary: %s", err.message);
    FZ_CHECK(amx_asset_load_binary(file.data, file.size, fz_allocator(), &from_binary, &err) == AMX_OK,
             "load_binary of a saved JSON asset: %s", err.message);
    FZ_CHECK(amx_asset_save_json(asset, fz_allocator(), &text_a, &err) == AMX_OK, "save_json: %s", err.message);
    FZ_CHECK(amx_asset_save_json(from_binary, fz_allocator(), &text_b, &err) == AMX_OK, "save_json: %s",
             err.message);
    FZ_CHECK(text_a.size == text_b.size && memcmp(text_a.data, text_b.data, text_a.size) == 0,
             "JSON -> binary -> JSON changes the text");
    amx_asset_free(from_binary);
    amx_buffer_free(&file);
    amx_buffer_free(&text_a);
    amx_buffer_free(&text_b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    amx_asset *asset = NULL;
    amx_error err;
    if (amx_asset_load_json((const char *)data, size, fz_allocator(), &asset, &err) == AMX_OK) {
        fz_consume(asset);
        fz_json_round_trip(asset);
        fz_binary_round_trip(asset, NULL, 0);
        check_cross_format(asset);
        amx_asset_free(asset);
    } else {
        FZ_CHECK(asset == NULL, "failed load wrote *out");
        FZ_CHECK(err.message[0] != 0, "JSON error without a message (%s)", amx_result_name(err.code));
    }
    fz_check_no_leak("JSON");
    return 0;
}
