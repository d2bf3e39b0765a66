/* The binary .amx format: exact round trips (stored data, evaluation, bytes),
 * one allocation per load, the CRC, and a loader that survives truncation at
 * every byte, bit flips, lying counts and content the validators reject. */
#include <stdlib.h>
#include <string.h>

#include "animix/amx_format.h"
#include "format_fixtures.h"
#include "harness.h"
#include "io/binary_internal.h"

/* ---- helpers ---- */

/* Bitwise CRC-32 (reflected 0xEDB88320), independent of the library's tables. */
static uint32_t reference_crc32(const unsigned char *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int b = 0; b < 8; b++)
            c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return ~c;
}

static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static void put_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(p, u);
}

/* Recomputes the CRC of a file edited by a test (and its size field). */
static void reseal(unsigned char *p, size_t size)
{
    put_u32(p + 8, (uint32_t)size);
    put_u32(p + 12, (uint32_t)((uint64_t)size >> 32));
    put_u32(p + 16, reference_crc32(p + 20, size - 20));
}

/* First occurrence of needle[n] in hay[size], or NULL. */
static unsigned char *find_bytes(unsigned char *hay, size_t size, const char *needle, size_t n)
{
    for (size_t i = 0; i + n <= size; i++)
        if (memcmp(hay + i, needle, n) == 0)
            return hay + i;
    return NULL;
}

static amx_buffer save(const amx_asset *asset)
{
    amx_buffer b;
    amx_error e;
    memset(&b, 0, sizeof b);
    amx_result r = amx_asset_save_binary(asset, NULL, &b, &e);
    if (r != AMX_OK) {
        fprintf(stderr, "save failed: %s\n", e.message);
        exit(3);
    }
    return b;
}

/* A private copy of a buffer's bytes. */
static unsigned char *copy_bytes(const amx_buffer *b)
{
    unsigned char *p = (unsigned char *)malloc(b->size + 1);
    memcpy(p, b->data, b->size);
    return p;
}

/* Loads data with a counting allocator; the asset is freed at once. Returns
 * the result; *allocs the allocation attempts; live blocks must be 0 after. */
static amx_result load_and_free(const unsigned char *data, size_t size, long *attempts, amx_error *e)
{
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *asset = NULL;
    amx_result r = amx_asset_load_binary(data, size, &ta.allocator, &asset, e);
    if (r == AMX_OK)
        amx_asset_free(asset);
    CHECK(r == AMX_OK || asset == NULL);
    CHECK_EQ_INT(ta.live_blocks, 0);
    if (attempts)
        *attempts = ta.attempts;
    return r;
}

/* The tiny file: one animation "a" with one LINEAR float track "x" of two keys. */
static amx_buffer tiny_file(void)
{
    const float times[2] = {0.0f, 1.0f}, values[2] = {2.0f, 3.0f};
    amx_track_desc d;
    memset(&d, 0, sizeof d);
    d.kind = AMX_TRACK_KIND_LINEAR;
    d.type = AMX_TYPE_FLOAT;
    d.key_count = 2;
    d.times = times;
    d.values.f = values;
    amx_track *t = NULL;
    ff_must(amx_track_create(&d, NULL, &t, NULL), NULL, "tiny track");
    const char *name = "x";
    amx_animation_desc ad = {"a", &name, &t, 1, false, 0.0f};
    amx_animation *anim = NULL;
    ff_must(amx_animation_create(&ad, NULL, &anim, NULL), NULL, "tiny animation");
    amx_asset *asset = ff_asset(&anim, 1, NULL, 0, NULL, NULL, 0, NULL);
    amx_buffer b = save(asset);
    amx_asset_free(asset);
    return b;
}

/* Byte offsets in the tiny file (docs/format.md). */
enum {
    TINY_ANIMATION_COUNT = 24,
    TINY_CHANNEL_COUNT = 36,
    TINY_TRACK_COUNT = 46,
    TINY_TRACK_KIND = 55,
    TINY_TRACK_FLAGS = 57,
    TINY_KEY_COUNT = 58,
    TINY_TIMES = 62,
    TINY_SIZE = 78
};

/* Edits one u32 of the tiny file, reseals it and loads it. */
static amx_result load_tiny_edited(size_t offset, uint32_t value, long *attempts, amx_error *e)
{
    amx_buffer b = tiny_file();
    unsigned char *p = copy_bytes(&b);
    put_u32(p + offset, value);
    reseal(p, b.size);
    amx_result r = load_and_free(p, b.size, attempts, e);
    free(p);
    amx_buffer_free(&b);
    return r;
}

/* ---- round trips ---- */

TEST(crc32_matches_reference)
{
    CHECK_EQ_INT(amx__crc32(0, "123456789", 9), 0xCBF43926u);
    CHECK_EQ_INT(amx__crc32(0, "", 0), 0u);
    uint64_t rng = amx_test_seed();
    unsigned char data[1000];
    for (size_t i = 0; i < sizeof data; i++)
        data[i] = (unsigned char)amx_test_rand_u32(&rng);
    for (size_t n = 0; n <= sizeof data; n += 37) {
        CHECK_EQ_INT(amx__crc32(0, data, n), reference_crc32(data, n));
        size_t half = n / 3;
        CHECK_EQ_INT(amx__crc32(amx__crc32(0, data, half), data + half, n - half), reference_crc32(data, n));
    }
}

TEST(tiny_file_bytes_are_pinned)
{
    /* The format of docs/format.md, byte for byte (the CRC is checked apart). */
    static const unsigned char expected[TINY_SIZE] = {
        'A', 'M', 'X', 0, 1, 0, 0, 0, TINY_SIZE, 0, 0, 0, 0, 0, 0, 0, /* magic, version, size */
        0, 0, 0, 0, 0, 0, 0, 0,                                     /* CRC (patched below), flags */
        1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0,             /* animations, templates, skeletons, channels */
        1, 0, 0, 0, 'a', 0, 1, 0, 0, 0,                             /* "a", flags, 1 track */
        1, 0, 0, 0, 'x', 2, 0, 0,                                   /* "x", LINEAR, FLOAT, flags */
        2, 0, 0, 0,                                                 /* 2 keys */
        0, 0, 0, 0, 0, 0, 0x80, 0x3f,                               /* times 0, 1 */
        0, 0, 0, 0x40, 0, 0, 0x40, 0x40};                           /* values 2, 3 */
    amx_buffer b = tiny_file();
    CHECK_EQ_INT(b.size, TINY_SIZE);
    if (b.size == TINY_SIZE) {
        unsigned char want[TINY_SIZE];
        memcpy(want, expected, sizeof want);
        put_u32(want + 16, reference_crc32(want + 20, TINY_SIZE - 20));
        CHECK(memcmp(b.data, want, TINY_SIZE) == 0);
        CHECK_EQ_INT(amx_format_detect(b.data, b.size, NULL), AMX_FORMAT_BINARY);
    }
    amx_buffer_free(&b);
}

TEST(full_round_trip_is_exact)
{
    amx_asset *original = ff_full_asset(amx_test_seed(), NULL);
    amx_buffer bytes = save(original);
    amx_buffer again = save(original);
    CHECK(ff_same_buffers(&bytes, &again)); /* deterministic */
    amx_asset *loaded = NULL;
    amx_error e;
    CHECK_RESULT(amx_asset_load_binary(bytes.data, bytes.size, NULL, &loaded, &e), AMX_OK);
    const amx_animation_set *set = amx_asset_animation_set(original);
    CHECK_EQ_INT(amx_animation_track_count(amx_animation_set_animation(set, 0)), 156); /* every combination */
    if (loaded) {
        ff_check_assets(original, loaded, 200);
        amx_buffer resaved = save(loaded);
        CHECK(ff_same_buffers(&bytes, &resaved));
        amx_buffer_free(&resaved);
        amx_asset_free(loaded);
    }
    amx_buffer_free(&again);
    amx_buffer_free(&bytes);
    amx_asset_free(original);
}

TEST(loaded_asset_is_one_allocation)
{
    amx_asset *original = ff_full_asset(7, NULL);
    amx_buffer bytes = save(original);
    amx_test_allocator ta;
    amx_test_allocator_init(&ta, 0);
    amx_asset *loaded = NULL;
    CHECK_RESULT(amx_asset_load_binary(bytes.data, bytes.size, &ta.allocator, &loaded, NULL), AMX_OK);
    CHECK_EQ_INT(ta.allocations, 1);
    CHECK_EQ_INT(ta.live_blocks, 1);
    /* Objects inside the block are never freed alone: these are no-ops. */
    const amx_animation_set *set = amx_asset_animation_set(loaded);
    amx_track_free((amx_track *)(uintptr_t)amx_animation_track(amx_animation_set_animation(set, 0), 0));
    amx_animation_free((amx_animation *)(uintptr_t)amx_animation_set_animation(set, 0));
    amx_skeleton_free((amx_skeleton *)(uintptr_t)amx_asset_skeleton(loaded, 0));
    CHECK_EQ_INT(ta.frees, 0);
    /* The loaded set drives a mixer like a created one. */
    uint32_t channel;
    CHECK_RESULT(amx_animation_set_find_channel(set, "tcb.quat.4", &channel), AMX_OK);
    CHECK(amx_animation_set_track(set, 0, channel) != NULL);
    amx_asset_free(loaded);
    CHECK_EQ_INT(ta.live_blocks, 0);
    CHECK_EQ_INT(ta.frees, 1);
    amx_buffer_free(&bytes);
    amx_asset_free(original);
}

TEST(empty_asset_round_trips)
{
    amx_asset *asset = ff_asset(NULL, 0, NULL, 0, NULL, NULL, 0, NULL);
    amx_buffer bytes = save(asset);
    CHECK_EQ_INT(bytes.size, AMX_BINARY_HEADER_SIZE + 16);
    amx_asset *loaded = NULL;
    CHECK_RESULT(amx_asset_load_binary(bytes.data, bytes.size, NULL, &loaded, NULL), AMX_OK);
    if (loaded) {
        CHECK_EQ_INT(amx_animation_set_animation_count(amx_asset_animation_set(loaded)), 0);
        amx_buffer again = save(loaded);
        CHECK(ff_same_buffers(&bytes, &again));
        amx_buffer_free(&again);
        amx_asset_free(loaded);
    }
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

TEST(unaligned_input_loads)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer bytes = save(asset);
    unsigned char *shifted = (unsigned char *)malloc(bytes.size + 3);
    memcpy(shifted + 3, bytes.data, bytes.size);
    amx_asset *loaded = NULL;
    CHECK_RESULT(amx_asset_load_binary(shifted + 3, bytes.size, NULL, &loaded, NULL), AMX_OK);
    if (loaded) {
        ff_check_assets(asset, loaded, 50);
        amx_asset_free(loaded);
    }
    free(shifted);
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

/* ---- allocation failures ---- */

TEST(save_and_load_survive_allocation_failures)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer bytes = save(asset);
    int successes = 0;
    for (long n = 1; n <= 4; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        amx_buffer out = {(void *)&ta, 0, 0, {NULL, NULL, NULL}};
        amx_result r = amx_asset_save_binary(asset, &ta.allocator, &out, NULL);
        CHECK(r == AMX_OK || r == AMX_ERR_OUT_OF_MEMORY);
        if (r == AMX_OK) {
            successes++;
            CHECK(ff_same_buffers(&out, &bytes));
            amx_buffer_free(&out);
        } else {
            CHECK(out.data == (void *)&ta); /* untouched */
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK_EQ_INT(successes, 3); /* one allocation: only n = 1 fails */
    successes = 0;
    for (long n = 1; n <= 4; n++) {
        amx_test_allocator ta;
        amx_test_allocator_init(&ta, n);
        ta.persistent = 1;
        amx_asset *loaded = (amx_asset *)(void *)&ta;
        amx_result r = amx_asset_load_binary(bytes.data, bytes.size, &ta.allocator, &loaded, NULL);
        CHECK(r == AMX_OK || r == AMX_ERR_OUT_OF_MEMORY);
        if (r == AMX_OK) {
            successes++;
            amx_asset_free(loaded);
        } else {
            CHECK(loaded == (amx_asset *)(void *)&ta);
        }
        CHECK_EQ_INT(ta.live_blocks, 0);
    }
    CHECK_EQ_INT(successes, 3);
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

/* ---- damaged files ---- */

TEST(truncation_at_every_byte_fails)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer bytes = save(asset);
    int wrong = 0;
    long attempts_total = 0;
    for (size_t n = 0; n < bytes.size; n++) {
        long attempts = 0;
        amx_error e;
        amx_result r = load_and_free((const unsigned char *)bytes.data, n, &attempts, &e);
        if (r != AMX_ERR_TRUNCATED)
            wrong++;
        attempts_total += attempts;
    }
    CHECK_EQ_INT(wrong, 0);
    CHECK_EQ_INT(attempts_total, 0); /* nothing is allocated for a truncated file */
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

TEST(bit_flip_at_every_byte_fails)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer bytes = save(asset);
    unsigned char *p = copy_bytes(&bytes);
    int accepted = 0, checksum = 0;
    long attempts_total = 0;
    for (size_t i = 0; i < bytes.size; i++) {
        for (int bit = 0; bit < 8; bit++) {
            long attempts = 0;
            p[i] ^= (unsigned char)(1u << bit);
            amx_result r = load_and_free(p, bytes.size, &attempts, NULL);
            p[i] ^= (unsigned char)(1u << bit);
            accepted += r == AMX_OK;
            checksum += r == AMX_ERR_CHECKSUM;
            attempts_total += attempts;
        }
    }
    CHECK_EQ_INT(accepted, 0);
    CHECK(checksum > (int)(8 * bytes.size) - 8 * 24); /* everything after the header is under the CRC */
    CHECK_EQ_INT(attempts_total, 0);
    free(p);
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

/* With the CRC recomputed, each mutated byte must give an error (nothing
 * leaked) or an asset that saves back to exactly the mutated bytes: whatever
 * loads is in the writer's canonical form. */
TEST(resealed_mutations_fail_or_round_trip)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer bytes = save(asset);
    unsigned char *p = copy_bytes(&bytes);
    static const unsigned char flips[] = {0x01, 0x02, 0x10, 0x40, 0x80, 0xFF};
    int loaded_count = 0, failed = 0, not_canonical = 0;
    for (size_t i = AMX__BIN_CRC_FROM + 4; i < bytes.size; i++) {
        for (size_t f = 0; f < sizeof flips; f++) {
            p[i] ^= flips[f];
            reseal(p, bytes.size);
            amx_test_allocator ta;
            amx_test_allocator_init(&ta, 0);
            amx_asset *loaded = NULL;
            amx_error e;
            if (amx_asset_load_binary(p, bytes.size, &ta.allocator, &loaded, &e) == AMX_OK) {
                loaded_count++;
                amx_buffer again = save(loaded);
                if (again.size != bytes.size || memcmp(again.data, p, bytes.size) != 0) {
                    if (not_canonical++ < 5)
                        fprintf(stderr, "  byte %zu ^ 0x%02x loads but saves differently\n", i, flips[f]);
                }
                amx_buffer_free(&again);
                amx_asset_free(loaded);
            } else {
                failed++;
                CHECK(e.message[0] != '\0');
            }
            CHECK_EQ_INT(ta.live_blocks, 0);
            p[i] ^= flips[f];
        }
    }
    CHECK_EQ_INT(not_canonical, 0);
    CHECK(loaded_count > 0 && failed > 0);
    printf("  resealed mutations: %d loaded and re-saved identically, %d rejected\n", loaded_count, failed);
    free(p);
    amx_buffer_free(&bytes);
    amx_asset_free(asset);
}

TEST(bad_magic_and_versions)
{
    amx_buffer b = tiny_file();
    unsigned char *p = copy_bytes(&b);
    amx_error e;
    p[0] = 'B';
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_BAD_MAGIC);
    CHECK_RESULT(load_and_free((const unsigned char *)"{\"format\"", 9, NULL, &e), AMX_ERR_BAD_MAGIC);
    CHECK_RESULT(load_and_free((const unsigned char *)"AM", 2, NULL, &e), AMX_ERR_TRUNCATED);
    p[0] = 'A';
    put_u32(p + 4, 2);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_BAD_VERSION);
    CHECK(strstr(e.message, "version 2") != NULL);
    put_u32(p + 4, 0);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_BAD_VERSION);
    put_u32(p + 4, 1);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_OK);
    put_u32(p + 20, 1); /* header flags */
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    free(p);
    amx_buffer_free(&b);
    amx_asset *out = NULL;
    CHECK_RESULT(amx_asset_load_binary(NULL, 10, NULL, &out, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_asset_save_binary(NULL, NULL, &b, NULL), AMX_ERR_INVALID_ARGUMENT);
}

TEST(size_field_and_trailing_bytes)
{
    amx_buffer b = tiny_file();
    unsigned char *p = (unsigned char *)calloc(1, b.size + 8);
    memcpy(p, b.data, b.size);
    amx_error e;
    /* Longer buffer than the header says. */
    CHECK_RESULT(load_and_free(p, b.size + 1, NULL, &e), AMX_ERR_INVALID_DATA);
    /* A byte after the body, with size and CRC updated. */
    reseal(p, b.size + 1);
    CHECK_RESULT(load_and_free(p, b.size + 1, NULL, &e), AMX_ERR_INVALID_DATA);
    CHECK(strstr(e.message, "after the last object") != NULL);
    free(p);
    amx_buffer_free(&b);
}

TEST(huge_counts_fail_before_allocating)
{
    static const struct {
        size_t offset;
        uint32_t value;
        amx_result expected;
    } cases[] = {
        {TINY_KEY_COUNT, 0x00FFFFFFu, AMX_ERR_TRUNCATED},        /* 2^24 - 1 keys in 78 bytes */
        {TINY_KEY_COUNT, 0xFFFFFFFFu, AMX_ERR_LIMIT},
        {TINY_TRACK_COUNT, 0x000FFFFFu, AMX_ERR_TRUNCATED},
        {TINY_TRACK_COUNT, 0xFFFFFFFFu, AMX_ERR_LIMIT},
        {TINY_ANIMATION_COUNT, 0xFFFFFFFFu, AMX_ERR_TRUNCATED},
        {TINY_ANIMATION_COUNT + 4, 0x7FFFFFFFu, AMX_ERR_TRUNCATED}, /* templates */
        {TINY_ANIMATION_COUNT + 8, 0xFFFFFFF0u, AMX_ERR_TRUNCATED}, /* skeletons */
        {TINY_CHANNEL_COUNT, 0x00FFFFFFu, AMX_ERR_LIMIT},
        {TINY_CHANNEL_COUNT, 1000u, AMX_ERR_INVALID_DATA},          /* more channels than tracks */
        {TINY_TRACK_COUNT - 6, 0xFFFFFFF0u, AMX_ERR_TRUNCATED},     /* animation name length */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        long attempts = -1;
        amx_error e;
        CHECK_RESULT(load_tiny_edited(cases[i].offset, cases[i].value, &attempts, &e), cases[i].expected);
        CHECK_EQ_INT(attempts, 0);
    }
}

TEST(content_rejected_after_the_checksum)
{
    amx_buffer b = tiny_file();
    unsigned char *p = copy_bytes(&b);
    amx_error e;
    /* decreasing key times: the track validator's code, naming the track */
    put_f32(p + TINY_TIMES + 4, -1.0f);
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_KEYS_NOT_INCREASING);
    CHECK(strstr(e.message, "animation 0 'a', track 'x'") != NULL);
    CHECK(strstr(e.message, "at key 1") != NULL);
    put_f32(p + TINY_TIMES + 4, NAN);
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_NON_FINITE);
    put_f32(p + TINY_TIMES + 4, 1.0f);
    p[TINY_TRACK_KIND] = 9;
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    CHECK(strstr(e.message, "unknown track kind 9") != NULL);
    p[TINY_TRACK_KIND] = AMX_TRACK_KIND_LINEAR;
    p[TINY_TRACK_FLAGS] = AMX__TRACK_FLAG_TCB;
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    p[TINY_TRACK_FLAGS] = 0;
    put_u32(p + TINY_KEY_COUNT, 0); /* 0 keys, 16 bytes left over */
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    put_u32(p + TINY_KEY_COUNT, 2);
    p[TINY_TRACK_COUNT - 2] = 0; /* NUL in the animation name "a" */
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    CHECK(strstr(e.message, "NUL") != NULL);
    p[TINY_TRACK_COUNT - 2] = 'a';
    put_u32(p + TINY_CHANNEL_COUNT, 0); /* the channel count is checked against the tracks */
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    put_u32(p + TINY_CHANNEL_COUNT, 1);
    reseal(p, b.size);
    CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_OK);
    free(p);
    amx_buffer_free(&b);
}

/* Content of the small file edited at offsets found by searching its bytes. */
TEST(non_canonical_content_is_rejected)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer b = save(asset);
    unsigned char *p = copy_bytes(&b);
    amx_error e;
    /* bool key byte 2: the "f.bool" track's values follow its times */
    const unsigned char *name = find_bytes(p, b.size, "f.bool", 6);
    CHECK(name != NULL);
    if (name) {
        size_t at = (size_t)(name - p) + 6; /* kind, type, flags, count */
        uint32_t n = get_u32(p + at + 3);
        size_t values = at + 7 + 4 * (size_t)n;
        p[values] = 2;
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
        CHECK(strstr(e.message, "track 'f.bool'") != NULL);
        p[values] = 1;
    }
    /* tracks out of order: swap the first letters of "a.const" and "b.default" */
    unsigned char *a = find_bytes(p, b.size, "a.const", 7);
    unsigned char *d = find_bytes(p, b.size, "b.default", 9);
    CHECK(a && d);
    if (a && d) {
        *a = 'c';
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
        CHECK(strstr(e.message, "not sorted") != NULL);
        *a = 'b';
        *d = 'b';
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_OK); /* "b.const" < "b.default" */
        *a = 'a';
    }
    /* a non-unit quaternion: the DEFAULT quat value follows its 3-byte head */
    if (d) {
        size_t value = (size_t)(d - p) + 9 + 3;
        put_f32(p + value + 12, 3.0f);
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
        CHECK(strstr(e.message, "not normalised") != NULL);
    }
    free(p);
    amx_buffer_free(&b);
    amx_asset_free(asset);
}

TEST(skeleton_content_is_validated)
{
    amx_asset *asset = ff_small_asset(NULL);
    amx_buffer b = save(asset);
    unsigned char *p = copy_bytes(&b);
    amx_error e;
    unsigned char *tip = find_bytes(p, b.size, "tip", 3);
    CHECK(tip != NULL);
    if (tip) {
        size_t parent = (size_t)(tip - p) + 3, lod = parent + 4 + 4 * (3 + 4 + 3 + 3 + 12);
        put_u32(p + parent, 2); /* its own parent */
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_CYCLE);
        CHECK(strstr(e.message, "skeleton 0 'rig'") != NULL);
        put_u32(p + parent, 1);
        put_f32(p + lod, 3.0f); /* parent "mid" has 4: stored clamped, 3 is fine */
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_OK);
        put_f32(p + lod, 5.0f); /* more than the parent's: not the stored form */
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
        CHECK(strstr(e.message, "not clamped") != NULL);
        put_f32(p + lod, -1.0f);
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_VALUE_RANGE);
        put_f32(p + lod, 2.0f);
        p[lod + 4] = 0x80; /* unknown bone flag */
        reseal(p, b.size);
        CHECK_RESULT(load_and_free(p, b.size, NULL, &e), AMX_ERR_INVALID_DATA);
    }
    free(p);
    amx_buffer_free(&b);
    amx_asset_free(asset);
}

TEST(shared_data_is_not_needed)
{
    const char *dir = amx_test_shared_data();
    if (!dir)
        printf("  (no ../shared/data: nothing to import here anyway)\n");
    CHECK(1);
}

TEST_MAIN(TEST_ENTRY(crc32_matches_reference), TEST_ENTRY(tiny_file_bytes_are_pinned),
          TEST_ENTRY(full_round_trip_is_exact), TEST_ENTRY(loaded_asset_is_one_allocation),
          TEST_ENTRY(empty_asset_round_trips), TEST_ENTRY(unaligned_input_loads),
          TEST_ENTRY(save_and_load_survive_allocation_failures), TEST_ENTRY(truncation_at_every_byte_fails),
          TEST_ENTRY(bit_flip_at_every_byte_fails), TEST_ENTRY(resealed_mutations_fail_or_round_trip),
          TEST_ENTRY(bad_magic_and_versions), TEST_ENTRY(size_field_and_trailing_bytes),
          TEST_ENTRY(huge_counts_fail_before_allocating), TEST_ENTRY(content_rejected_after_the_checksum),
          TEST_ENTRY(non_canonical_content_is_rejected), TEST_ENTRY(skeleton_content_is_validated),
          TEST_ENTRY(shared_data_is_not_needed))
