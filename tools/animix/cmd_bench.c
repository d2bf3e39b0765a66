/* animix bench: times mixer evaluation and skeleton computation. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "args.h"
#include "cli.h"
#include "load.h"
#include "mixspec.h"
#include "output.h"
#include "progress.h"
#include "rig.h"

static const char usage[] =
    "usage: animix bench FILE [--slot ANIM[:WEIGHT[:OFFSET]] ...] [--template NAME@SLOT]\n"
    "                   [--mask BONE@SLOT] [--mask-invert BONE@SLOT] [--sync] [--wrap repeat|clamp]\n"
    "                   [--frames N] [--characters N] [--threads N] [--repeat N]\n"
    "                   [--skeleton NAME] [--format text|json]\n"
    "\n"
    "Times the runtime on FILE: each character is a mixer with the given slots driving a\n"
    "skeleton instance (or every channel when the file has no skeleton), played for N\n"
    "frames at 30 frames per second. Two passes per repetition:\n"
    "  mix    play-list setup, sampling and blending of every channel\n"
    "  total  mix + the skeleton's matrices (amx_skeleton_instance_compute)\n"
    "Times are the medians over the repetitions, per frame (all characters).\n"
    "\n"
    "  --slot ...            the mix, as in animix mix (default: the first animation)\n"
    "  --frames N            frames per pass (default 1000)\n"
    "  --characters N        independent characters (default 1)\n"
    "  --threads N           threads sharing the characters (default 1)\n"
    "  --repeat N            repetitions (default 7)\n"
    "  --skeleton NAME       the skeleton to drive (default: the one the file animates most)\n"
    "  --format text|json    output (JSON fields: frames, channels, bones, slots,\n"
    "                        ns_per_frame_mix, ns_per_frame_total, ...)\n"
    "  -h, --help            show this help\n";

typedef struct bench_job {
    const char *path;
    const amx_asset *asset;
    const amx_skeleton *skel;
    cli_mix mix;
    uint32_t frames, characters, threads, repeat;
    cli_rig **rigs; /* [characters] */
    amx_character **library; /* [characters] the rigs' library characters, or NULL when one has none */
    size_t channels;
    double *mix_ns, *total_ns; /* [repeat], per frame */
} bench_job;

typedef struct bench_worker {
    bench_job *job;
    uint32_t first, count; /* characters */
    bool compute;
    amx_result result;
} bench_worker;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* A frame of a worker's characters: the library's crowd hook
 * (amx_character_advance_range) for mix + matrices when every rig is a
 * library character without IK, else rig by rig. */
static void *run_worker(void *arg)
{
    bench_worker *w = arg;
    for (uint32_t f = 0; f < w->job->frames && w->result == AMX_OK; f++) {
        double t = f / 30.0;
        if (w->compute && w->job->library) {
            w->result = amx_character_advance_range(w->job->library, w->first, w->first + w->count, t, NULL);
            continue;
        }
        for (uint32_t c = w->first; c < w->first + w->count && w->result == AMX_OK; c++) {
            cli_rig *rig = w->job->rigs[c];
            w->result = cli_rig_mix(rig, t);
            if (w->compute)
                cli_rig_compute(rig);
        }
    }
    return NULL;
}

/* One pass over every frame of every character; returns its wall time. */
static amx_result timed_pass(bench_job *job, bool compute, double *elapsed)
{
    bench_worker workers[256];
    pthread_t threads[256];
    uint32_t per = job->characters / job->threads, extra = job->characters % job->threads, next = 0;
    for (uint32_t i = 0; i < job->threads; i++) {
        uint32_t count = per + (i < extra ? 1 : 0);
        workers[i] = (bench_worker){job, next, count, compute, AMX_OK};
        next += count;
        amx_result r = AMX_OK; /* restart the play lists at t = 0 */
        for (uint32_t c = workers[i].first; c < workers[i].first + count && r == AMX_OK; c++)
            r = cli_rig_set_mix(job->rigs[c], &job->mix);
        if (r != AMX_OK)
            return r;
    }
    double start = now_ns();
    uint32_t started = 0;
    for (uint32_t i = 1; i < job->threads; i++, started++)
        if (pthread_create(&threads[i], NULL, run_worker, &workers[i]) != 0)
            break;
    run_worker(&workers[0]);
    for (uint32_t i = 1; i <= started; i++)
        pthread_join(threads[i], NULL);
    *elapsed = now_ns() - start;
    if (started + 1 < job->threads)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < job->threads; i++)
        if (workers[i].result != AMX_OK)
            return workers[i].result;
    return AMX_OK;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *values, uint32_t n)
{
    qsort(values, n, sizeof *values, compare_doubles);
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

static int create_rigs(bench_job *job)
{
    job->rigs = calloc(job->characters, sizeof *job->rigs);
    job->mix_ns = calloc(job->repeat, sizeof *job->mix_ns);
    job->total_ns = calloc(job->repeat, sizeof *job->total_ns);
    if (!job->rigs || !job->mix_ns || !job->total_ns)
        return cli_data_error(job->path, "out of memory");
    for (uint32_t c = 0; c < job->characters; c++) {
        amx_result r = cli_rig_create(job->asset, job->skel, &job->rigs[c]);
        if (r == AMX_OK)
            r = cli_rig_set_mix(job->rigs[c], &job->mix);
        if (r != AMX_OK)
            return cli_library_error(job->path, "mixer", r, NULL);
    }
    job->library = calloc(job->characters, sizeof *job->library);
    for (uint32_t c = 0; job->library && c < job->characters; c++) {
        job->library[c] = job->rigs[c]->ik_count == 0 ? job->rigs[c]->character : NULL;
        if (!job->library[c]) { /* a rig without a skeleton, or with IK targets to follow: rig by rig */
            free(job->library);
            job->library = NULL;
        }
    }
    const uint32_t *used;
    if (cli_rig_eval(job->rigs[0], 0.0) == AMX_OK)
        cli_rig_used_channels(job->rigs[0], &used, &job->channels);
    return CLI_EXIT_OK;
}

static int measure(bench_job *job)
{
    cli_progress bar;
    cli_progress_begin(&bar, "benchmarking", job->repeat);
    amx_result r = AMX_OK;
    for (uint32_t i = 0; i < job->repeat && r == AMX_OK; i++) {
        double mix = 0.0, total = 0.0;
        r = timed_pass(job, false, &mix);
        if (r == AMX_OK)
            r = timed_pass(job, true, &total);
        job->mix_ns[i] = mix / job->frames;
        job->total_ns[i] = total / job->frames;
        cli_progress_update(&bar, i + 1);
    }
    cli_progress_end(&bar);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(job->path, "bench", r, NULL);
}

static void report(const bench_job *job, bool json, double mix, double total)
{
    uint32_t bones = job->skel ? amx_skeleton_bone_count(job->skel) : 0;
    if (!json) {
        printf("bench %s: %u slot%s, %zu channels, %u bones, %u character%s, %u thread%s\n", cli_basename(job->path),
               job->mix.slot_count, job->mix.slot_count == 1 ? "" : "s", job->channels, bones, job->characters,
               job->characters == 1 ? "" : "s", job->threads, job->threads == 1 ? "" : "s");
        printf("%u frames x %u repetitions, medians:\n", job->frames, job->repeat);
        printf("  mix   (sampling + blending)   %12.1f ns/frame  %10.1f ns/character\n", mix, mix / job->characters);
        printf("  total (mix + skeleton)        %12.1f ns/frame  %10.1f ns/character\n", total,
               total / job->characters);
        return;
    }
    printf("{\n  \"file\": ");
    cli_write_json_string(stdout, cli_basename(job->path));
    printf(",\n  \"frames\": %u,\n  \"characters\": %u,\n  \"threads\": %u,\n  \"repetitions\": %u,\n", job->frames,
           job->characters, job->threads, job->repeat);
    printf("  \"channels\": %zu,\n  \"bones\": %u,\n  \"slots\": %u,\n", job->channels, bones, job->mix.slot_count);
    printf("  \"ns_per_frame_mix\": %.1f,\n  \"ns_per_frame_total\": %.1f,\n", mix, total);
    printf("  \"ns_per_character_frame_mix\": %.1f,\n  \"ns_per_character_frame_total\": %.1f\n}\n",
           mix / job->characters, total / job->characters);
}

static int build_mix(const char *command, bench_job *job, const cli_opts *opts, cli_mix_masks *masks)
{
    if (opts->slot_count)
        return cli_mix_from_opts(command, job->path, job->asset, opts, &job->mix, masks);
    if (opts->target_count)
        return cli_usage_error(command, "--template and --mask need --slot");
    uint32_t anim;
    int status = cli_anim_or_first(job->path, amx_asset_animation_set(job->asset), NULL, &anim);
    memset(&job->mix, 0, sizeof job->mix);
    job->mix.slot_count = 1;
    job->mix.slots[0] = cli_slot_of(anim, 1.0f, 0.0);
    job->mix.sync = opts->seen[CLI_OPT_SYNC];
    if (status == CLI_EXIT_OK)
        status = cli_parse_wrap(command, opts->wrap, AMX_WRAP_MODE_REPEAT, &job->mix.wrap);
    return status;
}

static int run_bench(const char *command, bench_job *job, const cli_opts *opts, bool json)
{
    cli_mix_masks masks = {0};
    int status = build_mix(command, job, opts, &masks);
    job->skel = cli_pick_skeleton(job->asset, opts->skeleton);
    if (status == CLI_EXIT_OK && opts->skeleton && !job->skel)
        status = cli_data_error(job->path, "skeleton '%s' not found", opts->skeleton);
    if (status == CLI_EXIT_OK)
        status = create_rigs(job);
    if (status == CLI_EXIT_OK)
        status = measure(job);
    if (status == CLI_EXIT_OK)
        report(job, json, median(job->mix_ns, job->repeat), median(job->total_ns, job->repeat));
    for (uint32_t c = 0; job->rigs && c < job->characters; c++)
        cli_rig_free(job->rigs[c]);
    free(job->rigs);
    free(job->library);
    free(job->mix_ns);
    free(job->total_ns);
    cli_mix_masks_free(&masks);
    return status;
}

int cmd_bench(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_SLOT, CLI_OPT_TEMPLATE, CLI_OPT_MASK,
                                          CLI_OPT_MASK_INVERT, CLI_OPT_SYNC, CLI_OPT_WRAP, CLI_OPT_FRAMES,
                                          CLI_OPT_CHARACTERS, CLI_OPT_THREADS, CLI_OPT_REPEAT, CLI_OPT_SKELETON,
                                          CLI_OPT_FORMAT, CLI_OPT_ADDITIVE};
    static const char *const formats[] = {"text", "json"};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    int format = 0;
    status = cli_expect_positional(command, &opts, 1, 1, "FILE");
    if (status == CLI_EXIT_OK && opts.format)
        status = cli_parse_choice(command, "format", opts.format, formats, 2, &format);
    bench_job job;
    memset(&job, 0, sizeof job);
    job.path = opts.positional[0];
    job.frames = opts.frames ? opts.frames : 1000;
    job.characters = opts.characters ? opts.characters : 1;
    job.threads = opts.threads ? opts.threads : 1;
    job.repeat = opts.repeat ? opts.repeat : 7;
    if (status == CLI_EXIT_OK && job.threads > job.characters)
        status = cli_usage_error(command, "--threads %u is more than --characters %u", job.threads, job.characters);
    amx_asset *asset = NULL;
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(job.path, &asset, NULL);
    job.asset = asset;
    if (status == CLI_EXIT_OK)
        status = run_bench(command, &job, &opts, format == 1);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
