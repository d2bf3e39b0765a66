/* animix info: what a file holds - animations, channels, skeletons, templates. */
#include <stdio.h>
#include <string.h>

#include "args.h"
#include "cli.h"
#include "load.h"
#include "output.h"

static const char usage[] =
    "usage: animix info FILE [--format text|json] [-o OUT]\n"
    "\n"
    "Lists the animations (name, begin, end, track and key counts, loop), the channels\n"
    "(name, value type, track kinds), the skeletons (bones, parents) and the weight\n"
    "templates of FILE (.amx, .json, .gltf, .glb, .bvh, or a format Assimp reads).\n"
    "\n"
    "  --format text|json  output format (default text)\n"
    "  -o, --output OUT    write to OUT instead of stdout\n"
    "  -h, --help          show this help\n";

typedef struct info_job {
    const char *path;
    amx_format format;
    const amx_asset *asset;
    const amx_animation_set *set;
    FILE *out;
} info_job;

static uint64_t animation_key_count(const amx_animation *a)
{
    uint64_t keys = 0;
    for (uint32_t t = 0; t < amx_animation_track_count(a); t++)
        keys += amx_track_key_count(amx_animation_track(a, t));
    return keys;
}

/* Bit k set when some animation has a track of kind k for the channel. */
static unsigned channel_kinds(const amx_animation_set *set, uint32_t channel)
{
    unsigned kinds = 0;
    for (uint32_t a = 0; a < amx_animation_set_animation_count(set); a++) {
        const amx_track *track = amx_animation_set_track(set, a, channel);
        if (track)
            kinds |= 1u << amx_track_get_kind(track);
    }
    return kinds;
}

/* "linear,bezier" into buf. */
static const char *kinds_text(unsigned kinds, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int k = 0; k < AMX_TRACK_KIND_COUNT; k++)
        if (kinds & (1u << k)) {
            if (buf[0])
                strncat(buf, ",", size - strlen(buf) - 1);
            strncat(buf, amx_track_kind_name((amx_track_kind)k), size - strlen(buf) - 1);
        }
    return buf;
}

static int name_width(int width, const char *name)
{
    cli_text safe;
    int n = (int)strlen(cli_safe(name, &safe));
    return n > width ? (n > 48 ? 48 : n) : width;
}

/* ---- text ---- */

static void text_animations(const info_job *job)
{
    uint32_t n = amx_animation_set_animation_count(job->set);
    int w = 4;
    for (uint32_t a = 0; a < n; a++)
        w = name_width(w, amx_animation_name(amx_animation_set_animation(job->set, a)));
    fprintf(job->out, "animations: %u\n", n);
    if (n)
        fprintf(job->out, "  %-*s %12s %12s %7s %9s  loop\n", w, "name", "begin", "end", "tracks", "keys");
    for (uint32_t a = 0; a < n; a++) {
        const amx_animation *anim = amx_animation_set_animation(job->set, a);
        cli_text name;
        fprintf(job->out, "  %-*s %12.9g %12.9g %7u %9llu  %s\n", w, cli_safe(amx_animation_name(anim), &name),
                (double)amx_animation_begin(anim), (double)amx_animation_end(anim), amx_animation_track_count(anim),
                (unsigned long long)animation_key_count(anim), amx_animation_loops(anim) ? "yes" : "no");
    }
}

static void text_channels(const info_job *job)
{
    uint32_t n = amx_animation_set_channel_count(job->set);
    int w = 4;
    for (uint32_t c = 0; c < n; c++)
        w = name_width(w, amx_animation_set_channel_name(job->set, c));
    fprintf(job->out, "channels: %u\n", n);
    if (n)
        fprintf(job->out, "  %-*s %-6s  kinds\n", w, "name", "type");
    for (uint32_t c = 0; c < n; c++) {
        char kinds[96];
        cli_text name;
        fprintf(job->out, "  %-*s %-6s  %s\n", w, cli_safe(amx_animation_set_channel_name(job->set, c), &name),
                amx_type_name(amx_animation_set_channel_type(job->set, c)),
                kinds_text(channel_kinds(job->set, c), kinds, sizeof kinds));
    }
}

static void text_skeletons(const info_job *job)
{
    uint32_t n = amx_asset_skeleton_count(job->asset);
    fprintf(job->out, "skeletons: %u\n", n);
    for (uint32_t s = 0; s < n; s++) {
        const amx_skeleton *skel = amx_asset_skeleton(job->asset, s);
        uint32_t bones = amx_skeleton_bone_count(skel);
        int w = 4;
        for (uint32_t b = 0; b < bones; b++)
            w = name_width(w, amx_skeleton_bone_name(skel, b));
        cli_text name, parent_name;
        fprintf(job->out, "  %s: %u bones\n  %5s  %-*s  parent\n", cli_safe(amx_asset_skeleton_name(job->asset, s), &name), bones,
                "index", w, "bone");
        for (uint32_t b = 0; b < bones; b++) {
            int32_t parent = amx_skeleton_bone_parent(skel, b);
            fprintf(job->out, "  %5u  %-*s  %s\n", b, w, cli_safe(amx_skeleton_bone_name(skel, b), &name),
                    parent < 0 ? "-" : cli_safe(amx_skeleton_bone_name(skel, (uint32_t)parent), &parent_name));
        }
    }
}

static void text_templates(const info_job *job)
{
    uint32_t n = amx_animation_set_template_count(job->set);
    fprintf(job->out, "templates: %u\n", n);
    for (uint32_t t = 0; t < n; t++) {
        const amx_weight_template *tpl = amx_animation_set_template(job->set, t);
        cli_text name;
        fprintf(job->out, "  %s: %u channels\n", cli_safe(amx_weight_template_name(tpl), &name),
                amx_weight_template_count(tpl));
    }
}

static void write_text(const info_job *job)
{
    fprintf(job->out, "file: %s\nformat: %s\n", job->path, amx_format_name(job->format));
    text_animations(job);
    text_channels(job);
    text_skeletons(job);
    text_templates(job);
}

/* ---- JSON ---- */

static void json_animations(const info_job *job)
{
    FILE *f = job->out;
    uint32_t n = amx_animation_set_animation_count(job->set);
    fputs(",\n  \"animations\": [", f);
    for (uint32_t a = 0; a < n; a++) {
        const amx_animation *anim = amx_animation_set_animation(job->set, a);
        fputs(a ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        cli_write_json_string(f, amx_animation_name(anim));
        fputs(", \"begin\": ", f);
        cli_write_json_number(f, (double)amx_animation_begin(anim));
        fputs(", \"end\": ", f);
        cli_write_json_number(f, (double)amx_animation_end(anim));
        fprintf(f, ", \"tracks\": %u, \"keys\": %llu, \"loop\": %s}", amx_animation_track_count(anim),
                (unsigned long long)animation_key_count(anim), amx_animation_loops(anim) ? "true" : "false");
    }
    fputs(n ? "\n  ]" : "]", f);
}

static void json_channels(const info_job *job)
{
    FILE *f = job->out;
    uint32_t n = amx_animation_set_channel_count(job->set);
    fputs(",\n  \"channels\": [", f);
    for (uint32_t c = 0; c < n; c++) {
        fputs(c ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        cli_write_json_string(f, amx_animation_set_channel_name(job->set, c));
        fprintf(f, ", \"type\": \"%s\", \"kinds\": [", amx_type_name(amx_animation_set_channel_type(job->set, c)));
        unsigned kinds = channel_kinds(job->set, c);
        bool first = true;
        for (int k = 0; k < AMX_TRACK_KIND_COUNT; k++)
            if (kinds & (1u << k)) {
                fprintf(f, "%s\"%s\"", first ? "" : ", ", amx_track_kind_name((amx_track_kind)k));
                first = false;
            }
        fputs("]}", f);
    }
    fputs(n ? "\n  ]" : "]", f);
}

static void json_skeleton(FILE *f, const amx_asset *asset, uint32_t s)
{
    const amx_skeleton *skel = amx_asset_skeleton(asset, s);
    fputs("\n    {\"name\": ", f);
    cli_write_json_string(f, amx_asset_skeleton_name(asset, s));
    fputs(", \"bones\": [", f);
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++) {
        fputs(b ? ",\n      {\"name\": " : "\n      {\"name\": ", f);
        cli_write_json_string(f, amx_skeleton_bone_name(skel, b));
        fprintf(f, ", \"parent\": %d}", (int)amx_skeleton_bone_parent(skel, b));
    }
    fputs("\n    ]}", f);
}

static void json_skeletons_and_templates(const info_job *job)
{
    FILE *f = job->out;
    uint32_t n = amx_asset_skeleton_count(job->asset);
    fputs(",\n  \"skeletons\": [", f);
    for (uint32_t s = 0; s < n; s++) {
        if (s)
            fputc(',', f);
        json_skeleton(f, job->asset, s);
    }
    fputs(n ? "\n  ],\n  \"templates\": [" : "],\n  \"templates\": [", f);
    uint32_t t_count = amx_animation_set_template_count(job->set);
    for (uint32_t t = 0; t < t_count; t++) {
        const amx_weight_template *tpl = amx_animation_set_template(job->set, t);
        fputs(t ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        cli_write_json_string(f, amx_weight_template_name(tpl));
        fputs(", \"weights\": {", f);
        for (uint32_t i = 0; i < amx_weight_template_count(tpl); i++) {
            if (i)
                fputs(", ", f);
            cli_write_json_string(f, amx_weight_template_channel(tpl, i));
            fputs(": ", f);
            cli_write_json_number(f, (double)amx_weight_template_weight(tpl, i));
        }
        fputs("}}", f);
    }
    fputs(t_count ? "\n  ]\n}\n" : "]\n}\n", f);
}

static void write_json(const info_job *job)
{
    fputs("{\n  \"file\": ", job->out);
    cli_write_json_string(job->out, job->path);
    fprintf(job->out, ",\n  \"format\": \"%s\"", amx_format_name(job->format));
    json_animations(job);
    json_channels(job);
    json_skeletons_and_templates(job);
}

int cmd_info(int argc, char **argv)
{
    static const cli_opt_id accepted[] = {CLI_OPT_HELP, CLI_OPT_FORMAT, CLI_OPT_OUTPUT};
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
    info_job job = {opts.positional[0], AMX_FORMAT_UNKNOWN, NULL, NULL, NULL};
    amx_asset *asset = NULL;
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(job.path, &asset, &job.format);
    cli_output out;
    if (status == CLI_EXIT_OK && (status = cli_output_open(&out, opts.output)) == CLI_EXIT_OK) {
        job.asset = asset;
        job.set = amx_asset_animation_set(asset);
        job.out = out.file;
        if (format == 0)
            write_text(&job);
        else
            write_json(&job);
        status = cli_output_close(&out);
    }
    amx_asset_free(asset);
    cli_opts_free(&opts);
    return status;
}
