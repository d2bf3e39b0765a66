/* animix convert: any readable file to the native .amx or JSON format. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/json_format.h"
#include "args.h"
#include "cli.h"
#include "load.h"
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

/* Writes data[size] to path; a partial file is removed on failure. */
static int write_file(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return cli_data_error(path, "cannot write: %s", strerror(errno));
    bool ok = fwrite(data, 1, size, f) == size;
    int saved = errno;
    if (fclose(f) != 0 && ok) {
        ok = false;
        saved = errno;
    }
    if (ok)
        return CLI_EXIT_OK;
    remove(path);
    return cli_data_error(path, "cannot write: %s", strerror(saved ? saved : EIO));
}

static int save_asset(const char *out_path, bool to_json, const amx_asset *asset)
{
    amx_buffer buffer = {0};
    amx_error err = {0};
    amx_result r = to_json ? amx_asset_save_json(asset, NULL, &buffer, &err)
                           : amx_asset_save_binary(asset, NULL, &buffer, &err);
    if (r != AMX_OK)
        return cli_library_error(out_path, "cannot convert", r, &err);
    int status = write_file(out_path, buffer.data, buffer.size);
    amx_buffer_free(&buffer);
    return status;
}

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
        status = save_asset(out, to_json, asset);
    cli_progress_end(&bar);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
