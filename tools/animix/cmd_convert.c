/* animix convert: any readable file to the native .amx or JSON format, or to glTF 2.0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "animix/bvh.h"
#include "animix/gltf.h"
#include "args.h"
#include "convert.h"
#include "cli.h"
#include "load.h"
#include "onto.h"
#include "output.h"
#include "progress.h"

static const char usage[] =
    "usage: animix convert IN OUT [--rate HZ] [--drop-unsupported] [--euler ORDER] [--anim NAME]\n"
    "                     [--skeleton NAME] [--skeleton-from FILE]\n"
    "       animix convert ANIMS --onto CHARACTER.glb -o OUT.glb [--map FILE] [--retarget]\n"
    "                     [--rate HZ] [--drop-unsupported]\n"
    "\n"
    "Reads IN (.amx, .json, .gltf, .glb, .bvh, a format Assimp reads, or a compressed clip\n"
    ".amxc with --skeleton-from) and writes its animations and skeletons to OUT:\n"
    "  OUT.amx   the native binary format (templates included; lossless with .json)\n"
    "  OUT.json  the native JSON format\n"
    "  OUT.glb   glTF 2.0, one binary file\n"
    "  OUT.gltf  glTF 2.0, JSON with its buffer beside it in OUT.bin\n"
    "  OUT.bvh   BVH: one skeleton and one animation, frames at the keys' own rate\n"
    "glTF gets one node per bone (rest pose), one skin per skeleton and one animation per\n"
    "animation; key for key where glTF has the track's interpolation (step, linear, cubic),\n"
    "else sampled (the largest error is printed). BVH gets the rotations as Euler angles\n"
    "that read back to the same quaternions.\n"
    "With --onto, OUT is CHARACTER (its meshes, materials, skins and animations kept, its\n"
    "buffer byte for byte) with the animations of ANIMS added, bound to its nodes by name.\n"
    "\n"
    "  --rate HZ            glTF: sampling rate of the tracks glTF cannot hold exactly (30);\n"
    "                       BVH: the frame rate (default: the keys' spacing when uniform, else 30)\n"
    "  --drop-unsupported   glTF, BVH: leave out the tracks the format cannot hold (other\n"
    "                       values than translation, rotation and, for glTF, scale)\n"
    "  --euler ORDER        BVH: the rotation channels' order, e.g. XYZ (default ZXY: Z outermost)\n"
    "  --anim NAME          BVH: the animation to write (default: the first)\n"
    "  --skeleton NAME      BVH: the skeleton to write (default: the first); with\n"
    "                       --skeleton-from, the skeleton of FILE the clip is for\n"
    "  --skeleton-from FILE IN is a compressed clip (animix compress, .amxc): FILE holds its\n"
    "                       skeleton; the clip is decoded at its frames (LINEAR keys, one\n"
    "                       animation named like IN) and written with that skeleton\n"
    "  --onto CHARACTER.glb add the animations to this glTF character (OUT: -o or the second\n"
    "                       argument, a .glb)\n"
    "  --map FILE           --onto: rename bones first; FILE has lines 'SOURCE TARGET' (a bone or\n"
    "                       node of ANIMS, a node of CHARACTER), '#' starts a comment line\n"
    "  --retarget           --onto: retarget the animations from ANIMS's skeleton to the\n"
    "                       character's skin (bones paired by name, after --map) when their\n"
    "                       rest poses differ; ANIMS must have a skeleton\n"
    "  -h, --help           show this help\n";

bool cli_out_kind_of(const char *path, out_kind *kind)
{
    if (cli_has_suffix(path, ".amx"))
        *kind = OUT_AMX;
    else if (cli_has_suffix(path, ".json"))
        *kind = OUT_JSON;
    else if (cli_has_suffix(path, ".gltf") || cli_has_suffix(path, ".glb"))
        *kind = OUT_GLTF;
    else if (cli_has_suffix(path, ".bvh"))
        *kind = OUT_BVH;
    else
        return false;
    return true;
}

static void print_report(const char *path, const amx_gltf_write_report *r, double rate)
{
    cli_text first;
    printf("wrote %s: %u nodes, %u skins, %u animations, %u channels (%u key for key", path, r->nodes, r->skins,
           r->animations, r->channels, r->exact_channels);
    if (r->sampled_channels)
        printf(", %u sampled at %g Hz: largest error %.3g units, %.3g degrees", r->sampled_channels, rate,
               r->max_vector_error, r->max_rotation_error * 180.0 / 3.14159265358979323846);
    printf(")\n");
    if (r->dropped_tracks)
        printf("  %u tracks left out (--drop-unsupported), the first: %s\n", r->dropped_tracks,
               cli_safe(r->first_dropped, &first));
    if (r->empty_animations)
        printf("  %u animations left out: no track glTF can hold\n", r->empty_animations);
    if (r->shifted_animations)
        printf("  %u animations shifted to start at time 0\n", r->shifted_animations);
}

/* The first ".morph<i>" track of the asset's animations (*anim, *track), false when there is none. */
static bool first_morph_track(const amx_asset *asset, const char **anim, const char **track)
{
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_animation *animation = amx_animation_set_animation(set, a);
        for (uint32_t t = 0; t < amx_animation_track_count(animation); t++) {
            const char *dot = strrchr(amx_animation_track_name(animation, t), '.');
            if (dot && strncmp(dot, ".morph", 6) == 0 && dot[6] >= '0' && dot[6] <= '9') {
                *anim = amx_animation_name(animation);
                *track = amx_animation_track_name(animation, t);
                return true;
            }
        }
    }
    return false;
}

/* glTF to path: plain, or onto the --onto character. A plain file has no
 * mesh for morph weights: refused here, in the tool's terms. */
static int save_gltf(const char *path, const cli_opts *opts, const amx_asset *asset)
{
    const char *anim = NULL, *track = NULL;
    if (!opts->onto && !opts->seen[CLI_OPT_DROP_UNSUPPORTED] && first_morph_track(asset, &anim, &track))
        return cli_data_error(path, "cannot write glTF: animation '%s' track '%s': morph target weights need the "
                              "meshes, which a plain conversion does not write: put the animations onto the file "
                              "that has them, animix convert IN --onto CHARACTER.glb -o OUT.glb (IN itself when "
                              "it has them), or leave the weights out with --drop-unsupported", anim, track);
    amx_gltf_write_options o;
    memset(&o, 0, sizeof o);
    o.drop_unsupported = opts->seen[CLI_OPT_DROP_UNSUPPORTED];
    o.sample_rate = opts->seen[CLI_OPT_RATE] ? (float)opts->rate : 0.0f;
    amx_gltf_write_report report;
    amx_error err = {0};
    amx_result r = opts->onto ? amx_gltf_write_onto_file(asset, opts->onto, path, &o, NULL, &report, &err)
                              : amx_gltf_write_file(asset, path, &o, NULL, &report, &err);
    if (r != AMX_OK)
        return cli_library_error(path, "cannot write glTF", r, &err);
    print_report(path, &report, o.sample_rate > 0.0f ? (double)o.sample_rate : 30.0);
    return CLI_EXIT_OK;
}

static int save_bvh(const char *path, const cli_opts *opts, const amx_asset *asset)
{
    amx_bvh_write_options o;
    memset(&o, 0, sizeof o);
    o.drop_unsupported = opts->seen[CLI_OPT_DROP_UNSUPPORTED];
    o.frame_rate = opts->seen[CLI_OPT_RATE] ? opts->rate : 0.0;
    o.euler_order = opts->euler;
    o.animation = opts->anim;
    o.skeleton = opts->skeleton;
    amx_bvh_write_report report;
    amx_error err = {0};
    cli_text first;
    amx_result r = amx_bvh_write_file(asset, path, &o, NULL, &report, &err);
    if (r != AMX_OK)
        return cli_library_error(path, "cannot write BVH", r, &err);
    printf("wrote %s: %u joints, %u frames at %.9g s (%.6g Hz)\n", path, report.joints, report.frames,
           report.frame_time, 1.0 / report.frame_time);
    if (report.dropped_tracks)
        printf("  %u tracks left out (--drop-unsupported), the first: %s\n", report.dropped_tracks,
               cli_safe(report.first_dropped, &first));
    if (report.inexact_rotations)
        printf("  %u joint rotations read back 1 float step away\n", report.inexact_rotations);
    return CLI_EXIT_OK;
}

int cli_save_as(const char *path, out_kind kind, const cli_opts *opts, const amx_asset *asset)
{
    return kind == OUT_GLTF  ? save_gltf(path, opts, asset)
           : kind == OUT_BVH ? save_bvh(path, opts, asset)
                             : cli_save_asset(path, kind == OUT_JSON, asset);
}

static int check_options(const char *command, const cli_opts *opts, out_kind kind, const char *out, bool clip)
{
    if (opts->onto && !cli_has_suffix(out, ".glb"))
        return cli_usage_error(command, "--onto writes a .glb: give OUT.glb");
    if (!opts->onto && (opts->map || opts->seen[CLI_OPT_RETARGET]))
        return cli_usage_error(command, "--map and --retarget apply to --onto CHARACTER.glb only");
    bool formats = kind == OUT_GLTF || kind == OUT_BVH;
    if (!formats && (opts->seen[CLI_OPT_RATE] || opts->seen[CLI_OPT_DROP_UNSUPPORTED]))
        return cli_usage_error(command, "--rate and --drop-unsupported apply to glTF and BVH output only");
    if (clip != (opts->skeleton_from != NULL))
        return cli_usage_error(command, clip ? "a compressed clip holds no skeleton: give --skeleton-from FILE, the "
                                               "file it was compressed from"
                                             : "--skeleton-from applies to a compressed clip (.amxc) only");
    if (kind != OUT_BVH && (opts->seen[CLI_OPT_EULER] || opts->seen[CLI_OPT_ANIM] ||
                            (opts->seen[CLI_OPT_SKELETON] && !clip)))
        return cli_usage_error(command, "--euler, --anim and --skeleton apply to BVH output (.bvh) only");
    if (opts->seen[CLI_OPT_RATE] && !(opts->rate > 0.0 && opts->rate <= 1e6 && isfinite(opts->rate)))
        return cli_usage_error(command, "--rate must be a number of Hz in (0, 1e6], got %g", opts->rate);
    return CLI_EXIT_OK;
}

int cmd_convert(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_RATE,     CLI_OPT_DROP_UNSUPPORTED, CLI_OPT_EULER,
                                          CLI_OPT_ANIM, CLI_OPT_SKELETON, CLI_OPT_ONTO,             CLI_OPT_OUTPUT,
                                          CLI_OPT_MAP,  CLI_OPT_RETARGET, CLI_OPT_SKELETON_FROM};
    const char *command = argv[0];
    cli_opts opts;
    int status = cli_parse_command(argc, argv, usage, accepted, sizeof accepted / sizeof accepted[0], &opts);
    if (status != CLI_EXIT_OK || opts.seen[CLI_OPT_HELP]) {
        cli_opts_free(&opts);
        return status;
    }
    uint32_t positional = opts.output ? 1u : 2u; /* OUT: -o or the second argument */
    status = cli_expect_positional(command, &opts, positional, positional, positional == 1 ? "IN" : "IN and OUT");
    const char *in = status == CLI_EXIT_OK ? opts.positional[0] : NULL;
    const char *out = status != CLI_EXIT_OK ? NULL : opts.output ? opts.output : opts.positional[1];
    out_kind kind = OUT_AMX;
    if (status == CLI_EXIT_OK && !cli_out_kind_of(out, &kind))
        status = cli_usage_error(command, "OUT must end in .amx, .json, .gltf, .glb or .bvh, got '%s'", out);
    if (status == CLI_EXIT_OK)
        status = check_options(command, &opts, kind, out, cli_is_clip_file(in));
    amx_asset *asset = NULL;
    cli_progress bar;
    cli_progress_begin(&bar, "converting", 2);
    if (status == CLI_EXIT_OK)
        status = opts.skeleton_from ? cli_load_clip(in, opts.skeleton_from, opts.skeleton, &asset)
                                    : cli_load_asset(in, &asset, NULL);
    if (status == CLI_EXIT_OK && opts.onto && (opts.map || opts.seen[CLI_OPT_RETARGET])) {
        amx_asset *prepared = NULL;
        status = cli_onto_prepare(in, asset, opts.onto, opts.map, opts.seen[CLI_OPT_RETARGET], &prepared);
        amx_asset_free(asset);
        asset = prepared;
    }
    cli_progress_update(&bar, 1);
    if (status == CLI_EXIT_OK)
        status = cli_save_as(out, kind, &opts, asset);
    cli_progress_end(&bar);
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
