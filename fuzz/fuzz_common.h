/* Shared by the fuzz targets (fuzz/fuzz_<reader>.c).
 *
 * Every target loads its input with a reader and, when the reader accepts it,
 * runs the whole consumer path on the asset (fz_consume): sample every track,
 * mix the first animations in a mixer driving a skeleton instance, compute the
 * matrices, free. Round trips check that writing what was read reads back
 * identically. Any broken invariant aborts with a message (libFuzzer then
 * saves the input as a crash); a reader returning an error is not a failure.
 *
 * Each target is built twice: with clang's libFuzzer (AMX_FUZZ=ON), and with
 * replay_main.c, a main() that runs the files given on the command line (CTest
 * replays fuzz/corpus/<target>/ that way in every build). */
#ifndef AMX_FUZZ_COMMON_H
#define AMX_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "animix/animix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The libFuzzer entry point each target defines. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Reports a broken invariant and aborts. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 1, 2), noreturn))
#endif
void fz_fail(const char *fmt, ...);

#define FZ_CHECK(cond, ...)      \
    do {                         \
        if (!(cond))             \
            fz_fail(__VA_ARGS__); \
    } while (0)

/* Counting allocator every target loads with; fz_check_no_leak aborts unless
 * every block it gave out has been freed. */
const amx_allocator *fz_allocator(void);
void fz_check_no_leak(const char *where);

/* The consumer path: sampling, mixing, matrices. Aborts on a broken invariant. */
void fz_consume(const amx_asset *asset);

/* Aborts unless a and b hold the same data, bit for bit (what). */
void fz_check_same_assets(const amx_asset *a, const amx_asset *b, const char *what);

/* save_binary(asset) loads back identical, and saving that gives the same
 * bytes. When expected is not NULL the first save must equal expected[size]
 * (the file the asset was loaded from). */
void fz_binary_round_trip(const amx_asset *asset, const void *expected, size_t expected_size);

#ifdef AMX_FUZZ_HAVE_JSON
/* save_json(asset) loads back identical and saves again to the same text. */
void fz_json_round_trip(const amx_asset *asset);
#endif

#ifdef __cplusplus
}
#endif

#endif /* AMX_FUZZ_COMMON_H */
