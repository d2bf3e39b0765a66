/* animix mix: up to 8 animations through the channel mixer. */
#include <math.h>

#include "args.h"
#include "bake.h"
#include "cli.h"
#include "convert.h"
#include "load.h"
#include "mixspec.h"
#include "output.h"
#include "sampling.h"

static const char usage[] =
    "usage: animix mix FILE --slot ANIM[:WEIGHT[:OFFSET]] [--slot ...] (up to 8)\n"
    "                 [--template NAME@SLOT] [--mask BONE@SLOT] [--mask-invert BONE@SLOT]\n"
    "                 [--additive SLOT] [--sync] [--wrap repeat|clamp]\n"
    "                 [--at T1,... | --from T0 --to T1 --step DT]\n"
    "                 [--channel GLOB]... [--format csv|json] [-o OUT]\n"
    "       animix mix FILE --slot ... --bake OUT [--rate HZ] [--from T0] [--to T1] [--skeleton NAME]\n"
    "                 [--ik BONE@X,Y,Z[:W]]...\n"
    "\n"
    "Mixes animations with the channel mixer. Slot i plays its animation at local time\n"
    "begin + (t - OFFSET), wrapped; WEIGHT defaults to 1, OFFSET to 0.\n"
    "\n"
    "  --slot ANIM[:WEIGHT[:OFFSET]]  add a slot (slots are numbered from 0)\n"
    "  --template NAME@SLOT   apply the file's weight template NAME to slot SLOT\n"
    "  --mask BONE@SLOT       slot SLOT drives only BONE's subtree (weight 1 there, 0 elsewhere)\n"
    "  --mask-invert BONE@SLOT  slot SLOT drives everything but BONE's subtree\n"
    "                         (several masks on one slot multiply)\n"
    "  --additive SLOT        slot SLOT is additive: its animation holds deltas (made by\n"
    "                         animix additive), added on top of the other slots' blend,\n"
    "                         scaled by its weight; repeatable\n"
    "  --sync                 play every slot at one phase (a play list sync group)\n"
    "  --wrap repeat|clamp    local times outside an animation: repeat (default) or clamp\n"
    "  --at, --from, --to, --step  the times (default: 0 to the longest slot's length, 1/30 s)\n"
    "  --channel GLOB         only channels whose name matches; repeatable\n"
    "  --format csv|json      output format (default csv: time,channel,type,value)\n"
    "  -o, --output OUT       write to OUT instead of stdout\n"
    "  --bake OUT             write the mix as one animation \"mix\" of the skeleton instead of a\n"
    "                         table: every bone's pos, rotation and scale at T0, T0 + 1/HZ, ... and\n"
    "                         T1 (default 0 to the longest slot's length), as LINEAR keys; OUT is\n"
    "                         .glb, .gltf, .bvh, .amx or .json (as animix convert writes them)\n"
    "  --rate HZ              --bake: keys per second (default 30)\n"
    "  --skeleton NAME        --bake: the skeleton (default: the one the file animates most)\n"
    "  --ik BONE@X,Y,Z[:W]    --bake: two-bone IK after the mix: BONE's joint is put on the\n"
    "                         model-space point X,Y,Z, its parent bends, its grandparent turns,\n"
    "                         W the IK weight (default 1); up to 4\n"
    "  -h, --help             show this help\n"
    "\n"
    "Example, the upper body shoots while the lower body runs:\n"
    "  animix mix char.glb --slot Run --slot Shoot --mask-invert Spine@0 --mask Spine@1\n";

/* Longest length (end - begin) among the slots' animations. */
static double longest_slot(const amx_asset *asset, const cli_mix *mix)
{
    double longest = 0.0;
    for (uint32_t s = 0; s < mix->slot_count; s++) {
        const amx_animation *a = amx_animation_set_animation(amx_asset_animation_set(asset), mix->slots[s].animation);
        double length = (double)amx_animation_end(a) - (double)amx_animation_begin(a);
        if (length > longest)
            longest = length;
    }
    return longest;
}

/* --bake's options: OUT's kind, --rate in (0, 1e6] with at most 2^24 keys, no table option. */
static int check_bake(const char *command, const cli_opts *opts, double from, double to, out_kind *kind)
{
    if (!opts->bake)
        return opts->seen[CLI_OPT_RATE] || opts->seen[CLI_OPT_SKELETON] || opts->ik_count
                   ? cli_usage_error(command, "--rate, --skeleton and --ik apply to --bake OUT only (the table "
                                     "mixes channels, with no skeleton to solve on)")
                   : CLI_EXIT_OK;
    if (opts->seen[CLI_OPT_AT] || opts->seen[CLI_OPT_STEP] || opts->channel_count || opts->format || opts->output)
        return cli_usage_error(command, "--bake writes every bone at --rate: --at, --step, --channel, --format "
                               "and -o do not apply");
    if (!cli_out_kind_of(opts->bake, kind))
        return cli_usage_error(command, "--bake OUT must end in .glb, .gltf, .bvh, .amx or .json, got '%s'",
                               opts->bake);
    double rate = opts->seen[CLI_OPT_RATE] ? opts->rate : 30.0;
    if (!(rate > 0.0 && rate <= 1e6))
        return cli_usage_error(command, "--rate must be a number of Hz in (0, 1e6], got %g", rate);
    if (from > to)
        return cli_usage_error(command, "--from %.9g is after --to %.9g", from, to);
    if (!((to - from) * rate < (double)AMX_TRACK_MAX_KEYS - 2.0))
        return cli_usage_error(command, "--bake: more than %u keys from %.9g to %.9g at %g Hz", AMX_TRACK_MAX_KEYS,
                               from, to, rate);
    return CLI_EXIT_OK;
}

/* The mix baked on the skeleton and written to --bake OUT. */
static int bake(const char *path, const amx_asset *asset, const cli_opts *opts, const cli_mix *mix, double from,
                double to, out_kind kind)
{
    const amx_skeleton *skel = cli_pick_skeleton(asset, opts->skeleton);
    if (!skel)
        return opts->skeleton ? cli_data_error(path, "skeleton '%s' not found", opts->skeleton)
                              : cli_data_error(path, "--bake needs a skeleton to pose, and the file has none");
    const char *name = NULL;
    for (uint32_t s = 0; s < amx_asset_skeleton_count(asset); s++)
        if (amx_asset_skeleton(asset, s) == skel)
            name = amx_asset_skeleton_name(asset, s);
    amx_asset *baked = NULL;
    cli_mix with_ik = *mix;
    int status = cli_mix_add_ik(path, asset, opts, &with_ik);
    if (status == CLI_EXIT_OK)
        status = cli_bake_mix(path, asset, &with_ik, skel, name, from, to,
                              opts->seen[CLI_OPT_RATE] ? opts->rate : 30.0, &baked);
    if (status == CLI_EXIT_OK)
        status = cli_save_as(opts->bake, kind, opts, baked);
    amx_asset_free(baked);
    return status;
}

int cmd_mix(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_SLOT, CLI_OPT_TEMPLATE, CLI_OPT_MASK,
                                          CLI_OPT_MASK_INVERT, CLI_OPT_SYNC, CLI_OPT_WRAP, CLI_OPT_AT,
                                          CLI_OPT_FROM, CLI_OPT_TO, CLI_OPT_STEP, CLI_OPT_CHANNEL,
                                          CLI_OPT_FORMAT, CLI_OPT_OUTPUT, CLI_OPT_ADDITIVE, CLI_OPT_BAKE,
                                          CLI_OPT_RATE, CLI_OPT_SKELETON, CLI_OPT_IK};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    cli_table_format format;
    amx_wrap_mode wrap;
    status = cli_expect_positional(command, &opts, 1, 1, "FILE");
    if (status == CLI_EXIT_OK && opts.slot_count == 0)
        status = cli_usage_error(command, "at least one --slot ANIM[:WEIGHT[:OFFSET]] is needed");
    if (status == CLI_EXIT_OK)
        status = cli_parse_table_format(command, opts.format, &format);
    if (status == CLI_EXIT_OK)
        status = cli_parse_wrap(command, opts.wrap, AMX_WRAP_MODE_REPEAT, &wrap);
    const char *path = opts.positional[0];
    amx_asset *asset = NULL;
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(path, &asset, NULL);
    cli_mix mix;
    cli_mix_masks masks = {0};
    if (status == CLI_EXIT_OK)
        status = cli_mix_from_opts(command, path, asset, &opts, &mix, &masks);
    double from = 0.0, to = status == CLI_EXIT_OK ? longest_slot(asset, &mix) : 0.0;
    from = opts.times.has_from ? opts.times.from : from;
    to = opts.times.has_to ? opts.times.to : to;
    out_kind kind = OUT_GLTF;
    if (status == CLI_EXIT_OK)
        status = check_bake(command, &opts, from, to, &kind);
    if (status == CLI_EXIT_OK)
        status = opts.bake ? bake(path, asset, &opts, &mix, from, to, kind)
                           : cli_write_samples(command, path, asset, &opts, &mix, 0.0, longest_slot(asset, &mix));
    cli_mix_masks_free(&masks);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
