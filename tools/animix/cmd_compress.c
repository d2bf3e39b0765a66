/* animix compress: one animation as a compressed clip of a skeleton (compress.h). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "animix/compress.h"
#include "args.h"
#include "cli.h"
#include "mixspec.h"
#include "load.h"
#include "output.h"
#include "progress.h"
#include "rig.h"

static const char usage[] =
    "usage: animix compress IN -o OUT.amxc [--anim NAME] [--skeleton NAME] [--mm E] [--deg E]\n"
    "                       [--units-per-meter U] [--tip-mm D] [--rate HZ] [--no-reduction]\n"
    "\n"
    "Builds the compressed clip of one animation of IN bound to one of its skeletons:\n"
    "quantised keys, and keyframe reduction whose error is checked in model space on the\n"
    "whole bone chain (every joint and three tips around it), within --mm and --deg at\n"
    "every frame. Writes the clip (amx_compressed_clip_save, format AMXC) to OUT and\n"
    "prints its figures: keys of the source tracks and keys stored, bytes (per source key,\n"
    "per stored key), and the error of the clip as written, measured at every frame and\n"
    "between frames against the source (max and mean in mm, max in degrees, and where).\n"
    "\n"
    "  -o, --output OUT.amxc   the output file, ending in .amxc (required)\n"
    "  --anim NAME             the animation (default: the file's first)\n"
    "  --skeleton NAME         the skeleton (default: the one the file animates most)\n"
    "  --mm E                  largest position error of joints and tips, in mm (default 0.1)\n"
    "  --deg E                 largest model-space rotation error, in degrees (default 0.01)\n"
    "  --units-per-meter U     length of 1 m in the skeleton's units (default 1: metres;\n"
    "                          100 for centimetres)\n"
    "  --tip-mm D              distance of the virtual tips from each joint, in mm (default 100)\n"
    "  --rate HZ               frames per second of the grid, at most 10000 (default: the\n"
    "                          keys' own rate or their times; for curves the first of\n"
    "                          30, 60, 120, 240, 480 Hz within the tolerances between frames)\n"
    "  --no-reduction          keep every frame (quantisation only)\n"
    "  -h, --help              show this help\n";

typedef struct compress_job {
    const char *command, *in, *out;
    amx_asset *asset;
    const amx_animation *anim;
    const amx_skeleton *skel;
    const char *skel_name;
    amx_compress_options options;
    amx_compressed_clip *clip, *loaded;
    amx_buffer bytes;
    amx_compress_report report;
} compress_job;

/* A value of a numeric option into *out (left 0, the library's default, when
 * the option is absent): greater than 0, at most max, as a float. */
static int positive_option(const char *command, const char *name, double value, double max, float *out)
{
    if (value > (double)FLT_MAX)
        return cli_usage_error(command, "--%s: %g is beyond the float range", name, value);
    if (value > max)
        return cli_usage_error(command, "--%s: must be at most %g, got %g", name, max, value);
    if (!((float)value > 0.0f))
        return cli_usage_error(command, "--%s: must be greater than 0, got %g", name, value);
    *out = (float)value;
    return CLI_EXIT_OK;
}

static int check_usage(compress_job *job, const cli_opts *o)
{
    int status = cli_expect_positional(job->command, o, 1, 1, "IN");
    if (status != CLI_EXIT_OK)
        return status;
    if (!o->output)
        return cli_usage_error(job->command, "missing -o OUT.amxc");
    if (!cli_has_suffix(o->output, ".amxc"))
        return cli_usage_error(job->command, "OUT must end in .amxc, got '%s'", o->output);
    amx_compress_options *c = &job->options;
    memset(c, 0, sizeof *c);
    c->no_reduction = o->seen[CLI_OPT_NO_REDUCTION];
    const struct {
        cli_opt_id id;
        const char *name;
        double value, max;
        float *out;
    } numbers[] = {
        {CLI_OPT_MM, "mm", o->mm, (double)FLT_MAX, &c->max_position_error_mm},
        {CLI_OPT_DEG, "deg", o->deg, (double)FLT_MAX, &c->max_rotation_error_deg},
        {CLI_OPT_UNITS_PER_METER, "units-per-meter", o->units_per_meter, (double)FLT_MAX, &c->units_per_meter},
        {CLI_OPT_TIP_MM, "tip-mm", o->tip_mm, (double)FLT_MAX, &c->tip_distance_mm},
        {CLI_OPT_RATE, "rate", o->rate, (double)AMX_COMPRESS_MAX_SAMPLE_RATE, &c->sample_rate},
    };
    for (size_t i = 0; i < sizeof numbers / sizeof numbers[0] && status == CLI_EXIT_OK; i++)
        if (o->seen[numbers[i].id])
            status = positive_option(job->command, numbers[i].name, numbers[i].value, numbers[i].max,
                                     numbers[i].out);
    job->in = o->positional[0];
    job->out = o->output;
    return status;
}

/* The animation (--anim or the first) and the skeleton (--skeleton or the most animated). */
static int choose(compress_job *job, const cli_opts *o)
{
    const amx_animation_set *set = amx_asset_animation_set(job->asset);
    uint32_t index = 0;
    if (amx_animation_set_animation_count(set) == 0)
        return cli_data_error(job->in, "the file has no animation");
    int status = o->anim ? cli_find_animation(job->in, set, o->anim, &index) : CLI_EXIT_OK;
    if (status != CLI_EXIT_OK)
        return status;
    job->anim = amx_animation_set_animation(set, index);
    job->skel = cli_pick_skeleton(job->asset, o->skeleton);
    if (!job->skel)
        return o->skeleton ? cli_data_error(job->in, "skeleton '%s' not found", o->skeleton)
                           : cli_data_error(job->in, "the file has no skeleton to compress for");
    for (uint32_t s = 0; s < amx_asset_skeleton_count(job->asset); s++)
        if (amx_asset_skeleton(job->asset, s) == job->skel)
            job->skel_name = amx_asset_skeleton_name(job->asset, s);
    return CLI_EXIT_OK;
}

/* Builds the clip, saves it to bytes, loads the bytes back and measures what
 * was loaded: the figures printed are those of the file. */
static int build(compress_job *job)
{
    char what[320];
    const char *name = amx_animation_name(job->anim);
    amx_error err = {0};
    amx_result r = amx_compressed_clip_create(job->skel, job->anim, NULL, &job->options, NULL, &job->clip, NULL,
                                              &err);
    snprintf(what, sizeof what, "cannot compress animation '%s'", name);
    if (r != AMX_OK)
        return cli_library_error(job->in, what, r, &err);
    amx_compressed_stats st;
    amx_compressed_clip_stats(job->clip, &st);
    if (st.source_keys == 0)
        return cli_data_error(job->in, "animation '%s' animates no bone of skeleton '%s'", name, job->skel_name);
    if ((r = amx_compressed_clip_save(job->clip, NULL, &job->bytes, &err)) != AMX_OK)
        return cli_library_error(job->out, "cannot save the clip", r, &err);
    r = amx_compressed_clip_load(job->bytes.data, job->bytes.size, job->skel, NULL, &job->loaded, &err);
    if (r != AMX_OK)
        return cli_library_error(job->out, "the saved clip does not load back", r, &err);
    r = amx_compressed_clip_measure(job->loaded, job->anim, NULL, &job->options, NULL, &job->report, &err);
    if (r != AMX_OK)
        return cli_library_error(job->in, "cannot measure the clip", r, &err);
    return CLI_EXIT_OK;
}

static void print_report(const compress_job *job)
{
    const amx_compress_options *o = &job->options;
    const amx_compress_report *r = &job->report;
    amx_compressed_stats st;
    amx_compressed_clip_stats(job->loaded, &st);
    double rate = amx_compressed_clip_sample_rate(job->loaded);
    double mm = o->max_position_error_mm > 0.0f ? (double)o->max_position_error_mm : 0.1;
    double deg = o->max_rotation_error_deg > 0.0f ? (double)o->max_rotation_error_deg : 0.01;
    cli_text anim_name, skel_name, bone_name;
    printf("animation '%s' of %s, skeleton '%s' (%u bones)\n", cli_safe(amx_animation_name(job->anim), &anim_name),
           cli_basename(job->in), cli_safe(job->skel_name, &skel_name), amx_skeleton_bone_count(job->skel));
    printf("tolerances: %.6g mm, %.6g deg (tips at %.6g mm, %.6g units per metre%s)\n", mm, deg,
           o->tip_distance_mm > 0.0f ? (double)o->tip_distance_mm : 100.0,
           o->units_per_meter > 0.0f ? (double)o->units_per_meter : 1.0, o->no_reduction ? ", no reduction" : "");
    if (rate > 0.0)
        printf("frames: %u at %.6g Hz\n", st.frame_count, rate);
    else
        printf("frames: %u (time table)\n", st.frame_count);
    printf("channels: %u animated (%u raw), %u constant, %u rest\n", st.animated_channels, st.raw_channels,
           st.constant_channels, st.rest_channels);
    printf("source keys: %llu\n", (unsigned long long)st.source_keys);
    printf("stored keys: %llu\n", (unsigned long long)st.stored_keys);
    printf("bytes: %zu (file %zu)\n", st.bytes, job->bytes.size);
    printf("bytes per source key: %.2f\n", st.bytes_per_source_key);
    printf("bytes per stored key: %.2f\n", st.bytes_per_stored_key);
    printf("max position error: %.5f mm (bone '%s', %s, at %.6g s)\n", r->max_position_error_mm,
           cli_safe(amx_skeleton_bone_name(job->skel, r->position_bone), &bone_name), r->position_at_tip ? "tip" : "origin",
           (double)r->position_time);
    printf("mean position error: %.5f mm (joint origins, %u times)\n", r->mean_position_error_mm, r->samples);
    printf("max rotation error: %.6f deg (bone '%s', at %.6g s)\n", r->max_rotation_error_deg,
           cli_safe(amx_skeleton_bone_name(job->skel, r->rotation_bone), &bone_name), (double)r->rotation_time);
    if (r->within_tolerance)
        printf("within tolerances: yes\n");
    else
        printf("within tolerances: at the frames only (between frames, the source departs from the "
               "interpolation of the frames: try a higher --rate; the automatic rate of curves stops at 480 Hz)\n");
    printf("wrote %s (%zu bytes)\n", job->out, job->bytes.size);
}

int cmd_compress(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_OUTPUT, CLI_OPT_ANIM, CLI_OPT_SKELETON,
                                          CLI_OPT_MM, CLI_OPT_DEG, CLI_OPT_UNITS_PER_METER, CLI_OPT_TIP_MM,
                                          CLI_OPT_RATE, CLI_OPT_NO_REDUCTION};
    compress_job job;
    memset(&job, 0, sizeof job);
    job.command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    status = check_usage(&job, &opts);
    cli_progress bar;
    cli_progress_begin(&bar, "compressing", 3);
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(job.in, &job.asset, NULL);
    if (status == CLI_EXIT_OK)
        status = choose(&job, &opts);
    cli_progress_update(&bar, 1);
    if (status == CLI_EXIT_OK)
        status = build(&job);
    cli_progress_update(&bar, 2);
    if (status == CLI_EXIT_OK)
        status = cli_write_file(job.out, job.bytes.data, job.bytes.size);
    cli_progress_end(&bar);
    if (status == CLI_EXIT_OK)
        print_report(&job);
    amx_buffer_free(&job.bytes);
    amx_compressed_clip_free(job.loaded);
    amx_compressed_clip_free(job.clip);
    amx_asset_free(job.asset);
    cli_opts_free(&opts);
    return status;
}
