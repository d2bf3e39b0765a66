/* Sampling a mix at a list of times into a CSV or JSON table. */
#include "sampling.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "output.h"
#include "progress.h"

size_t cli_filter_channels(const amx_animation_set *set, uint32_t *ids, size_t count, const char *const *globs,
                           uint32_t glob_count)
{
    if (glob_count == 0)
        return count;
    size_t kept = 0;
    for (size_t i = 0; i < count; i++) {
        const char *name = amx_animation_set_channel_name(set, ids[i]);
        for (uint32_t g = 0; g < glob_count; g++)
            if (cli_glob_match(globs[g], name)) {
                ids[kept++] = ids[i];
                break;
            }
    }
    return kept;
}

/* The selected channels after a first evaluation: a malloc'd copy. */
static int select_channels(const char *path, cli_rig *rig, const cli_opts *opts, uint32_t **out, size_t *count)
{
    const uint32_t *used;
    size_t n;
    cli_rig_used_channels(rig, &used, &n);
    uint32_t *ids = malloc((n ? n : 1) * sizeof *ids);
    if (!ids)
        return cli_data_error(path, "out of memory");
    if (n)
        memcpy(ids, used, n * sizeof *ids);
    n = cli_filter_channels(rig->set, ids, n, opts->channels, opts->channel_count);
    if (n == 0 && opts->channel_count) {
        free(ids);
        return cli_data_error(path, "no animated channel matches '%s'%s", opts->channels[0],
                              opts->channel_count > 1 ? " or the other --channel patterns" : "");
    }
    *out = ids;
    *count = n;
    return CLI_EXIT_OK;
}

typedef struct sample_job {
    const char *path;
    cli_rig *rig;
    const double *times;
    size_t time_count;
    uint32_t *channels;
    size_t channel_count;
    const amx_value **values; /* [channel_count] */
} sample_job;

static int write_rows(sample_job *job, cli_table_writer *w)
{
    cli_progress bar;
    cli_progress_begin(&bar, "sampling", job->time_count);
    for (size_t k = 0; k < job->time_count; k++) {
        amx_result r = k == 0 ? AMX_OK : cli_rig_eval(job->rig, job->times[k]);
        if (r != AMX_OK) {
            cli_progress_end(&bar);
            return cli_library_error(job->path, "mixer setup", r, NULL);
        }
        cli_table_write_time(w, job->times[k], job->values);
        cli_progress_update(&bar, k + 1);
    }
    cli_progress_end(&bar);
    return CLI_EXIT_OK;
}

static int run_job(sample_job *job, const cli_opts *opts, const cli_mix *mix, cli_table_format format)
{
    amx_result r = cli_rig_eval(job->rig, job->times[0]);
    if (r != AMX_OK)
        return cli_library_error(job->path, "mixer setup", r, NULL);
    int status = select_channels(job->path, job->rig, opts, &job->channels, &job->channel_count);
    if (status != CLI_EXIT_OK)
        return status;
    job->values = malloc((job->channel_count ? job->channel_count : 1) * sizeof *job->values);
    if (!job->values)
        return cli_data_error(job->path, "out of memory");
    for (size_t i = 0; i < job->channel_count; i++)
        job->values[i] = cli_rig_value(job->rig, job->channels[i]);
    cli_output out;
    if ((status = cli_output_open(&out, opts->output)) != CLI_EXIT_OK)
        return status;
    cli_table_info info = {cli_basename(job->path), job->rig->set, mix, job->channels, job->channel_count};
    cli_table_writer w;
    cli_table_begin(&w, out.file, format, &info);
    status = write_rows(job, &w);
    cli_table_end(&w);
    int closed = cli_output_close(&out);
    return status != CLI_EXIT_OK ? status : closed;
}

int cli_write_samples(const char *command, const char *path, const amx_asset *asset, const cli_opts *opts,
                      const cli_mix *mix, double default_from, double default_to)
{
    cli_table_format format;
    if (cli_parse_table_format(command, opts->format, &format) != CLI_EXIT_OK)
        return CLI_EXIT_USAGE;
    sample_job job = {0};
    job.path = path;
    double *times = NULL;
    int status = cli_times_resolve(command, &opts->times, default_from, default_to, &times, &job.time_count);
    if (status != CLI_EXIT_OK)
        return status;
    job.times = times;
    if (job.time_count == 0) {
        free(times);
        return cli_usage_error(command, "no time selected");
    }
    amx_result r = cli_rig_create(asset, NULL, &job.rig);
    if (r == AMX_OK)
        r = cli_rig_set_mix(job.rig, mix);
    status = r == AMX_OK ? run_job(&job, opts, mix, format) : cli_library_error(path, "mixer", r, NULL);
    cli_rig_free(job.rig);
    free(job.values);
    free(job.channels);
    free(times);
    return status;
}
