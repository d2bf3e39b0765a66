#include "harness.h"

#include <dirent.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "animix/result.h"

int amx_test_checks;
static int current_failures;
static const char *current_name;
static bool current_skipped;

void amx_test_skip(const char *reason)
{
    if (!current_skipped)
        printf("skip %s: %s\n", current_name ? current_name : "?", reason);
    current_skipped = true;
}

void amx_test_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    current_failures++;
    if (current_failures > 20)
        return; /* keep the log readable */
    fprintf(stderr, "  FAIL %s (%s:%d): ", current_name, file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int amx_test_run(int argc, char **argv, const amx_test_case *cases, size_t count)
{
    int passed = 0, failed = 0, ran = 0, skipped = 0;
    printf("seed %llu (set AMX_TEST_SEED to repeat)\n", (unsigned long long)amx_test_seed());
    for (size_t i = 0; i < count; i++) {
        if (argc > 1 && strcmp(argv[1], cases[i].name) != 0)
            continue;
        current_name = cases[i].name;
        current_failures = 0;
        current_skipped = false;
        cases[i].fn();
        ran++;
        if (current_failures) {
            failed++;
            printf("FAIL %s (%d failed checks)\n", cases[i].name, current_failures);
        } else if (current_skipped) {
            skipped++;
        } else {
            passed++;
            printf("ok   %s\n", cases[i].name);
        }
    }
    if (argc > 1 && ran == 0) {
        fprintf(stderr, "no test named %s\n", argv[1]);
        return 2;
    }
    printf("%d checks\n%d passed, %d failed, %d skipped\n", amx_test_checks, passed, failed, skipped);
    return failed ? 1 : skipped ? AMX_TEST_SKIPPED : 0;
}

static void *test_alloc(void *user, size_t size, size_t align)
{
    amx_test_allocator *a = (amx_test_allocator *)user;
    a->attempts++;
    if (a->fail_at > 0 && (a->attempts == a->fail_at || (a->persistent && a->attempts > a->fail_at)))
        return NULL;
    if (align < sizeof(void *))
        align = sizeof(void *);
    /* Header of 64 bytes keeps any alignment <= 64 and remembers the size. */
    unsigned char *raw = (unsigned char *)malloc(size + 64);
    if (!raw)
        return NULL;
    memcpy(raw, &size, sizeof size);
    a->allocations++;
    a->live_blocks++;
    a->live_bytes += (long long)size;
    if (a->live_bytes > a->peak_bytes)
        a->peak_bytes = a->live_bytes;
    return raw + 64;
}

static void test_free(void *user, void *ptr, size_t size)
{
    amx_test_allocator *a = (amx_test_allocator *)user;
    unsigned char *raw = (unsigned char *)ptr - 64;
    size_t stored;
    memcpy(&stored, raw, sizeof stored);
    if (stored != size) {
        fprintf(stderr, "  FAIL %s: free of %zu bytes, block had %zu\n", current_name, size, stored);
        current_failures++;
    }
    a->frees++;
    a->live_blocks--;
    a->live_bytes -= (long long)size;
    free(raw);
}

void amx_test_allocator_init(amx_test_allocator *a, long fail_at)
{
    memset(a, 0, sizeof *a);
    a->allocator.alloc = test_alloc;
    a->allocator.free = test_free;
    a->allocator.user = a;
    a->fail_at = fail_at;
}

uint64_t amx_test_seed(void)
{
    static uint64_t seed;
    if (!seed) {
        const char *env = getenv("AMX_TEST_SEED");
        seed = env ? strtoull(env, NULL, 10) : 0x9E3779B97F4A7C15ull;
        if (!seed)
            seed = 1;
    }
    return seed;
}

uint32_t amx_test_rand_u32(uint64_t *state)
{
    uint64_t x = *state ? *state : 1;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return (uint32_t)((x * 0x2545F4914F6CDD1Dull) >> 32);
}

float amx_test_rand_float(uint64_t *state, float lo, float hi)
{
    double u = (double)amx_test_rand_u32(state) / 4294967296.0;
    return (float)((double)lo + ((double)hi - (double)lo) * u);
}

const char *amx_test_shared_data(void)
{
    static char path[4096];
    struct stat st;
    const char *env = getenv("AMX_SHARED_DATA");
    if (env && stat(env, &st) == 0 && S_ISDIR(st.st_mode))
        return env;
#ifdef AMX_SOURCE_DIR
    snprintf(path, sizeof path, "%s/../shared/data", AMX_SOURCE_DIR);
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return path;
#endif
    amx_test_skip("../shared/data not found (set AMX_SHARED_DATA)");
    return NULL;
}

bool amx_test_within_mixer_bound(const amx_value *got, const amx_value *want, double *err)
{
    double e = 0.0;
    bool ok;
    if (got->type != want->type) {
        ok = false;
    } else if (want->type == AMX_TYPE_QUAT) {
        const float *qa = &got->as.q.x, *qb = &want->as.q.x;
        double dot = 0.0, na = 0.0, nb = 0.0;
        for (int k = 0; k < 4; k++) {
            dot += (double)qa[k] * (double)qb[k];
            na += (double)qa[k] * (double)qa[k];
            nb += (double)qb[k] * (double)qb[k];
        }
        dot = fabs(dot), na = sqrt(na), nb = sqrt(nb);
        double c = dot / (na * nb);
        e = acos(c < 1.0 ? c : 1.0); /* arc on the unit sphere: half the rotation angle */
        ok = e <= AMX_TEST_MIXER_ROT_BOUND;
    } else if (want->type == AMX_TYPE_VEC3) {
        const float *a = &got->as.v3.x, *b = &want->as.v3.x;
        double scale = 1.0;
        for (int k = 0; k < 3; k++)
            scale = fabs((double)b[k]) > scale ? fabs((double)b[k]) : scale;
        for (int k = 0; k < 3; k++) {
            double d = fabs((double)a[k] - (double)b[k]) / scale;
            e = d > e ? d : e;
        }
        ok = e <= AMX_TEST_MIXER_VEC_BOUND;
    } else if (want->type == AMX_TYPE_FLOAT) {
        double scale = fabs((double)want->as.f) > 1.0 ? fabs((double)want->as.f) : 1.0;
        e = fabs((double)got->as.f - (double)want->as.f) / scale;
        ok = e <= AMX_TEST_MIXER_VEC_BOUND;
    } else {
        ok = amx_value_equal(got, want);
    }
    if (err)
        *err = e;
    return ok;
}

static bool has_suffix(const char *name, const char *suffix)
{
    size_t n = strlen(name), m = suffix ? strlen(suffix) : 0u;
    return suffix && n >= m && strcmp(name + n - m, suffix) == 0;
}

static int compare_names(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

int amx_test_each_data_file(const char *folder, const char *suffix1, const char *suffix2, amx_test_file_fn fn,
                            void *user)
{
    const char *data = amx_test_shared_data();
    if (!data)
        return 0;
    char dir[4096], path[4096 + 512];
    int n = snprintf(dir, sizeof dir, "%s/%s", data, folder);
    DIR *d = n > 0 && (size_t)n < sizeof dir ? opendir(dir) : NULL;
    CHECK_MSG(d != NULL, "cannot open %s", dir);
    if (!d)
        return 0;
    char *names[256];
    size_t count = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL && count < 256;) {
        size_t len = strlen(e->d_name) + 1;
        if ((has_suffix(e->d_name, suffix1) || has_suffix(e->d_name, suffix2)) && (names[count] = malloc(len)))
            memcpy(names[count++], e->d_name, len);
    }
    closedir(d);
    qsort(names, count, sizeof *names, compare_names);
    for (size_t i = 0; i < count; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        fn(path, names[i], user);
        free(names[i]);
    }
    CHECK_MSG(count > 0, "no %s%s%s file in %s", suffix1 ? suffix1 : "", suffix2 ? " or " : "", suffix2 ? suffix2 : "", dir);
    return (int)count;
}
