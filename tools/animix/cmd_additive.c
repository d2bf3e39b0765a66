/* animix additive: additive (delta) animations from normal ones and a reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cli.h"
#include "mixspec.h"
#include "load.h"
#include "output.h"

static const char usage[] =
    "usage: animix additive IN -o OUT [--anim NAME] [--reference FILE] [--reference-anim NAME]\n"
    "                       [--reference-time T]\n"
    "\n"
    "Makes the additive animation of each animation of IN (or of --anim NAME): every track\n"
    "holds its difference from a reference pose, so that an additive mixer slot of weight w\n"
    "adds w times the motion (translation += w d, rotation *= slerp(1, dq, w), scale *=\n"
    "lerp(1, ds, w) for channels named *.scale). Writes IN with the new animations,\n"
    "named <name>_additive, added (its animations, templates and skeletons kept, so OUT\n"
    "mixes at once: animix mix OUT --slot walk --slot bow_additive --additive 1) to OUT\n"
    "(.amx or .json). Bool and string tracks (markers) are copied.\n"
    "\n"
    "  -o, --output OUT        the output file, ending in .amx or .json (required)\n"
    "  --anim NAME             only this animation of IN (default: all of them)\n"
    "  --reference FILE        take the reference pose from FILE's animation\n"
    "  --reference-anim NAME   the reference animation, in FILE or else in IN\n"
    "                          (default: FILE's first animation, or each animation itself)\n"
    "  --reference-time T      the reference pose's time (default: the reference's begin)\n"
    "  -h, --help              show this help\n";

/* The reference animation (NULL: each source is its own reference). */
static int choose_reference(const cli_opts *o, const char *in, const amx_asset *input, const amx_asset *ref_file,
                            const amx_animation **out)
{
    const char *path = ref_file ? o->reference : in;
    const amx_animation_set *set = amx_asset_animation_set(ref_file ? ref_file : input);
    uint32_t index = 0;
    *out = NULL;
    if (o->reference_anim) {
        int status = cli_find_animation(path, set, o->reference_anim, &index);
        if (status == CLI_EXIT_OK)
            *out = amx_animation_set_animation(set, index);
        return status;
    }
    if (!ref_file)
        return CLI_EXIT_OK;
    if (amx_animation_set_animation_count(set) == 0)
        return cli_data_error(path, "no animation to take the reference pose from");
    *out = amx_animation_set_animation(set, 0);
    return CLI_EXIT_OK;
}

/* Builds the additive animation of each selected source into anims[*count]. */
static int make_all(const cli_opts *o, const char *in, const amx_asset *input, const amx_animation *ref,
                    amx_animation **anims, uint32_t *count)
{
    const amx_animation_set *set = amx_asset_animation_set(input);
    uint32_t first = 0, n = amx_animation_set_animation_count(set);
    if (o->anim) {
        int status = cli_find_animation(in, set, o->anim, &first);
        if (status != CLI_EXIT_OK)
            return status;
        n = first + 1u;
    }
    if (first >= n)
        return cli_data_error(in, "no animation to make additive");
    for (uint32_t i = first; i < n; i++) {
        amx_additive_desc d;
        memset(&d, 0, sizeof d);
        d.source = amx_animation_set_animation(set, i);
        d.reference = ref;
        d.has_reference_time = o->seen[CLI_OPT_REFERENCE_TIME];
        d.reference_time = (float)o->reference_time;
        amx_error err = {0};
        amx_result r = amx_additive_animation(&d, NULL, &anims[*count], &err);
        if (r != AMX_OK) {
            char what[300];
            snprintf(what, sizeof what, "animation '%s'", amx_animation_name(d.source));
            return cli_library_error(in, what, r, &err);
        }
        (*count)++;
    }
    return CLI_EXIT_OK;
}

/* Writes input plus the new animations (still ours, freed by the caller) to out_path. */
static int save(const char *out_path, bool to_json, const amx_asset *input, amx_animation *const *anims,
                uint32_t count)
{
    amx_asset *asset = NULL;
    amx_error err = {0};
    amx_result r = amx_asset_add_animations(input, (const amx_animation *const *)anims, count, NULL, &asset, &err);
    if (r != AMX_OK)
        return cli_library_error(out_path, "cannot add the animations", r, &err);
    int status = cli_save_asset(out_path, to_json, asset);
    amx_asset_free(asset);
    return status;
}

static int check_usage(const char *command, cli_opts *opts, bool *to_json)
{
    int status = cli_expect_positional(command, opts, 1, 1, "IN");
    if (status != CLI_EXIT_OK)
        return status;
    if (!opts->output)
        return cli_usage_error(command, "missing -o OUT");
    *to_json = cli_has_suffix(opts->output, ".json");
    if (!*to_json && !cli_has_suffix(opts->output, ".amx"))
        return cli_usage_error(command, "OUT must end in .amx or .json, got '%s'", opts->output);
    if (opts->seen[CLI_OPT_REFERENCE_TIME] && !isfinite((float)opts->reference_time))
        return cli_usage_error(command, "--reference-time: %g is beyond the float range", opts->reference_time);
    return CLI_EXIT_OK;
}

int cmd_additive(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_OUTPUT, CLI_OPT_ANIM, CLI_OPT_REFERENCE,
                                          CLI_OPT_REFERENCE_ANIM, CLI_OPT_REFERENCE_TIME};
    const char *command = argv[0];
    cli_opts opts;
    bool to_json = false;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    status = check_usage(command, &opts, &to_json);
    const char *in = opts.positional[0];
    amx_asset *input = NULL, *ref_file = NULL;
    const amx_animation *ref = NULL;
    amx_animation **made = NULL;
    uint32_t made_count = 0;
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(in, &input, NULL);
    if (status == CLI_EXIT_OK && opts.reference)
        status = cli_load_asset(opts.reference, &ref_file, NULL);
    if (status == CLI_EXIT_OK)
        status = choose_reference(&opts, in, input, ref_file, &ref);
    if (status == CLI_EXIT_OK) {
        uint32_t n = amx_animation_set_animation_count(amx_asset_animation_set(input));
        made = (amx_animation **)calloc(n > 0 ? n : 1u, sizeof *made);
        if (!made)
            status = cli_data_error(in, "out of memory");
    }
    if (status == CLI_EXIT_OK)
        status = make_all(&opts, in, input, ref, made, &made_count);
    if (status == CLI_EXIT_OK)
        status = save(opts.output, to_json, input, made, made_count);
    for (uint32_t i = 0; i < made_count; i++)
        amx_animation_free(made[i]);
    free(made);
    amx_asset_free(ref_file);
    amx_asset_free(input);
    cli_opts_free(&opts);
    return status;
}
