/* animix convert: any readable file to the native .amx or JSON format. */
#include <stdio.h>
#include <string.h>

#include "args.h"
#include "cli.h"
#include "load.h"
#include "output.h"
#include "progress.h"

static const char usage[] =
    "usage: animix convert IN OUT\n"
    "\n"
    "Reads IN (.amx, .json, .gltf, .glb, .bvh, or a format Assimp reads) and writes its\n"
    "animations, weight templates and skeletons to OUT in the native binary format\n"
    "(OUT ending in .amx) or the native JSON format (OUT ending in .json). Conversions\n"
    "between .amx and .json are lossless.\n"
    "\n"
    "  -h, --help  show this help\n";

int cmd_convert(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    status = cli_expect_positional(command, &opts, 2, 2, "IN and OUT");
    const char *in = opts.positional[0], *out = opts.positional[1];
    bool to_json = status == CLI_EXIT_OK && cli_has_suffix(out, ".json");
    if (status == CLI_EXIT_OK && !to_json && !cli_has_suffix(out, ".amx"))
        status = cli_usage_error(command, "OUT must end in .amx or .json, got '%s'", out);
    amx_asset *asset = NULL;
    cli_progress bar;
    cli_progress_begin(&bar, "converting", 2);
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(in, &asset, NULL);
    cli_progress_update(&bar, 1);
    if (status == CLI_EXIT_OK)
        status = cli_save_asset(out, to_json, asset);
    cli_progress_end(&bar);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
