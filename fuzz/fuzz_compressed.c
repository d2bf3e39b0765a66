/* Fuzz target: serialised compressed clips (AMXC) through
 * amx_compressed_clip_load, bound to a fixed skeleton (seed_docs.h's
 * sd_skeleton, the one gen_corpus builds the seed clips for). A clip that
 * loads must save back to the same bytes (but for the version, which is the
 * current one: version 1 clips are read too), and sample at edge and inner times
 * (clamped and wrapped ones included) into a finite pose with unit rotations,
 * the same bits with a context (forward, then backward) and without one.
 *
 * As in fuzz_binary, each input is loaded twice: as it is (size and checksum
 * checks), then with the header's size and CRC-32 rewritten to match the
 * content, which takes the mutations into the field checks. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "animix/compress.h"
#include "fuzz_common.h"
#include "io/binary_internal.h"
#include "io/byte_cursor.h"
#include "seed_docs.h"

/* magic, version, total size (u64), CRC-32 of the bytes after the header. */
#define CLIP_OFFSET_VERSION 4u
#define CLIP_OFFSET_SIZE 8u
#define CLIP_OFFSET_CRC 16u
#define CLIP_HEADER 20u
/* Frames sampled one by one (forward and backward) at most. */
#define FRAME_SAMPLES 64u

/* Built once, from the system allocator (outside the leak count). */
static const amx_skeleton *fixed_skeleton(void)
{
    static amx_skeleton *skeleton;
    if (!skeleton) {
        amx_error err;
        amx_result r = sd_skeleton(NULL, &skeleton, &err);
        FZ_CHECK(r == AMX_OK, "cannot build the skeleton: %s", err.message);
    }
    return skeleton;
}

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

static void check_pose(const amx_pose *p, float t)
{
    for (uint32_t b = 0; b < p->bone_count; b++) {
        const amx_vec3 *x = &p->translations[b], *s = &p->scales[b];
        const amx_quat *q = &p->rotations[b];
        FZ_CHECK(isfinite(x->x) && isfinite(x->y) && isfinite(x->z), "bone %u: translation not finite at %g", b,
                 (double)t);
        FZ_CHECK(isfinite(s->x) && isfinite(s->y) && isfinite(s->z), "bone %u: scale not finite at %g", b, (double)t);
        float n2 = q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w;
        FZ_CHECK(isfinite(n2) && n2 > 0.98f && n2 < 1.02f, "bone %u: rotation of squared norm %g at %g", b,
                 (double)n2, (double)t);
    }
}

static bool same_pose(const amx_pose *a, const amx_pose *b)
{
    size_t n = a->bone_count;
    return memcmp(a->translations, b->translations, n * sizeof(amx_vec3)) == 0 &&
           memcmp(a->rotations, b->rotations, n * sizeof(amx_quat)) == 0 &&
           memcmp(a->scales, b->scales, n * sizeof(amx_vec3)) == 0;
}

/* The times sampled: edges, inside, outside (clamped or wrapped), far away. */
static uint32_t sample_times(const amx_compressed_clip *clip, float *t)
{
    float begin = amx_compressed_clip_begin(clip), end = amx_compressed_clip_end(clip);
    double span = (double)end - (double)begin;
    uint32_t n = 0;
    t[n++] = begin;
    for (int k = 1; k < 8; k++)
        t[n++] = (float)((double)begin + span * k / 8.0);
    t[n++] = nextafterf(end, -INFINITY);
    t[n++] = end;
    t[n++] = nextafterf(end, INFINITY);
    t[n++] = (float)((double)end + span * 0.375);
    t[n++] = (float)((double)begin - span * 1.25);
    t[n++] = begin - 1.0f;
    t[n++] = end + 1.0f;
    t[n++] = -1e30f;
    t[n++] = 1e30f;
    t[n++] = 0.0f;
    return n;
}

static void sample_everywhere(const amx_compressed_clip *clip)
{
    const amx_skeleton *s = fixed_skeleton();
    uint32_t n = amx_skeleton_bone_count(s);
    amx_pose *with = NULL, *without = NULL;
    amx_compressed_context *ctx = NULL;
    FZ_CHECK(amx_pose_create(n, s, fz_allocator(), &with) == AMX_OK &&
                 amx_pose_create(n, s, fz_allocator(), &without) == AMX_OK &&
                 amx_compressed_context_create(clip, fz_allocator(), &ctx) == AMX_OK,
             "out of memory");
    float times[32];
    uint32_t count = sample_times(clip, times);
    for (uint32_t i = 0; i < count; i++) {
        amx_compressed_clip_sample(clip, times[i], ctx, with);
        amx_compressed_clip_sample(clip, times[i], NULL, without);
        check_pose(with, times[i]);
        FZ_CHECK(same_pose(with, without), "context changes the pose at %g", (double)times[i]);
    }
    /* Every frame from the first ones forward, then backward, with the context. */
    amx_compressed_stats st;
    amx_compressed_clip_stats(clip, &st);
    float begin = amx_compressed_clip_begin(clip), end = amx_compressed_clip_end(clip);
    uint32_t frames = st.frame_count < FRAME_SAMPLES ? st.frame_count : FRAME_SAMPLES;
    double step = st.frame_count > 1u ? ((double)end - (double)begin) / (double)(st.frame_count - 1u) : 0.0;
    amx_compressed_context_reset(ctx);
    for (uint32_t pass = 0; pass < 2; pass++)
        for (uint32_t k = 0; k < 2u * frames; k++) {
            uint32_t j = pass == 0 ? k : 2u * frames - 1u - k;
            float t = (float)((double)begin + step * 0.5 * (double)j);
            amx_compressed_clip_sample(clip, t, ctx, with);
            amx_compressed_clip_sample(clip, t, NULL, without);
            check_pose(with, t);
            FZ_CHECK(same_pose(with, without), "context (%s) changes the pose at %g", pass ? "backward" : "forward",
                     (double)t);
        }
    amx_compressed_context_free(ctx);
    amx_pose_free(with);
    amx_pose_free(without);
}

static void check_clip(const amx_compressed_clip *clip, const unsigned char *data, size_t size)
{
    amx_compressed_stats st;
    amx_compressed_clip_stats(clip, &st);
    uint32_t bones = amx_compressed_clip_bone_count(clip);
    FZ_CHECK(bones == SD_BONES, "loaded clip has %u bones", bones);
    FZ_CHECK(st.bytes == amx_compressed_clip_size(clip) && st.bytes > 0, "stats and size disagree");
    FZ_CHECK(st.frame_count >= 1u && st.frame_count <= AMX_COMPRESS_MAX_FRAMES, "%u frames", st.frame_count);
    FZ_CHECK(st.animated_channels + st.constant_channels + st.rest_channels == 3u * bones &&
                 st.raw_channels <= st.animated_channels,
             "channel counts do not add up");
    float begin = amx_compressed_clip_begin(clip), end = amx_compressed_clip_end(clip);
    FZ_CHECK(isfinite(begin) && isfinite(end) && begin <= end, "time range [%g, %g]", (double)begin, (double)end);
    FZ_CHECK(!amx_compressed_clip_loops(clip) || end > begin, "looping clip of no duration");
    double rate = amx_compressed_clip_sample_rate(clip);
    FZ_CHECK(rate >= 0.0 && !isnan(rate), "sample rate %g", rate);

    amx_buffer saved;
    amx_error err;
    amx_result r = amx_compressed_clip_save(clip, fz_allocator(), &saved, &err);
    FZ_CHECK(r == AMX_OK, "save failed: %s: %s", amx_result_name(r), err.message);
    const unsigned char *out = (const unsigned char *)saved.data;
    FZ_CHECK(saved.size == size && memcmp(out, data, CLIP_OFFSET_VERSION) == 0 &&
                 amx__le32(out + CLIP_OFFSET_VERSION) == AMX_COMPRESSED_FORMAT_VERSION &&
                 memcmp(out + CLIP_OFFSET_SIZE, data + CLIP_OFFSET_SIZE, size - CLIP_OFFSET_SIZE) == 0,
             "save(load(x)) != x (%zu vs %zu bytes)", saved.size, size);
    amx_buffer_free(&saved);
    sample_everywhere(clip);
}

static void load_and_check(const unsigned char *data, size_t size)
{
    amx_compressed_clip *clip = NULL;
    amx_error err;
    const amx_skeleton *s = fixed_skeleton();
    if (amx_compressed_clip_load(data, size, s, fz_allocator(), &clip, &err) == AMX_OK) {
        check_clip(clip, data, size);
        amx_compressed_clip_free(clip);
    } else {
        FZ_CHECK(clip == NULL, "failed load wrote *out");
        FZ_CHECK(err.message[0] != 0, "compressed clip error without a message (%s)", amx_result_name(err.code));
    }
    fz_check_no_leak("compressed");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    load_and_check(data, size);
    if (size < CLIP_HEADER)
        return 0;
    unsigned char *fixed = (unsigned char *)malloc(size);
    FZ_CHECK(fixed != NULL, "out of memory");
    memcpy(fixed, data, size);
    put_le64(fixed + CLIP_OFFSET_SIZE, (uint64_t)size);
    put_le32(fixed + CLIP_OFFSET_CRC, amx__crc32(0, fixed + CLIP_HEADER, size - CLIP_HEADER));
    if (memcmp(fixed, data, size) != 0)
        load_and_check(fixed, size);
    free(fixed);
    return 0;
}
