/* animix sample: one animation alone at weight 1, at chosen times. */
#include "args.h"
#include "cli.h"
#include "load.h"
#include "mixspec.h"
#include "output.h"
#include "sampling.h"

static const char usage[] =
    "usage: animix sample FILE [--anim NAME] [--at T1,T2,... | --from T0 --to T1 --step DT]\n"
    "                    [--channel GLOB]... [--wrap clamp|repeat] [--format csv|json] [-o OUT]\n"
    "\n"
    "Samples one animation alone at weight 1 through the channel mixer.\n"
    "\n"
    "  --anim NAME           the animation (default: the file's first)\n"
    "  --at T1,T2,...        sample at these times (seconds, local to the animation)\n"
    "  --from T0 --to T1 --step DT\n"
    "                        T0, T0+DT, ... while <= T1, then T1 itself\n"
    "                        (defaults: the animation's begin, its end, 1/30 s)\n"
    "  --channel GLOB        only channels whose name matches (*, ?, [..]); repeatable\n"
    "  --wrap clamp|repeat   times outside the animation: clamp (default) or repeat\n"
    "  --format csv|json     output format (default csv: time,channel,type,value)\n"
    "  -o, --output OUT      write to OUT instead of stdout\n"
    "  -h, --help            show this help\n";

int cmd_sample(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_ANIM, CLI_OPT_AT, CLI_OPT_FROM, CLI_OPT_TO,
                                          CLI_OPT_STEP, CLI_OPT_CHANNEL, CLI_OPT_WRAP, CLI_OPT_FORMAT,
                                          CLI_OPT_OUTPUT};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    cli_mix mix = {0};
    cli_table_format format;
    status = cli_expect_positional(command, &opts, 1, 1, "FILE");
    if (status == CLI_EXIT_OK)
        status = cli_parse_table_format(command, opts.format, &format);
    if (status == CLI_EXIT_OK)
        status = cli_parse_wrap(command, opts.wrap, AMX_WRAP_MODE_CLAMP, &mix.wrap);
    amx_asset *asset = NULL;
    const char *path = opts.positional[0];
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(path, &asset, NULL);
    uint32_t anim = 0;
    if (status == CLI_EXIT_OK)
        status = cli_anim_or_first(path, amx_asset_animation_set(asset), opts.anim, &anim);
    if (status == CLI_EXIT_OK) {
        const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(asset), anim);
        mix.slot_count = 1;
        mix.slots[0] = cli_slot_of(anim, 1.0f, (double)amx_animation_begin(a));
        status = cli_write_samples(command, path, asset, &opts, &mix, (double)amx_animation_begin(a),
                                   (double)amx_animation_end(a));
    }
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
