/* args.h - command-line options shared by the subcommands.
 *
 * Every option of every command has an id in one table (args.c); a command
 * passes the ids it accepts and gets a filled cli_opts. Syntax is checked
 * here (numbers, NAME@SLOT, time lists); what needs the loaded file (names of
 * animations, bones, templates) is checked by the commands.
 * Accepted forms: "--name value", "--name=value", "-o value", "--" ends the
 * options; options and positional arguments may come in any order. */
#ifndef ANIMIX_ARGS_H
#define ANIMIX_ARGS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/animix.h"

typedef enum cli_opt_id {
    CLI_OPT_HELP,
    CLI_OPT_FORMAT,
    CLI_OPT_OUTPUT,
    CLI_OPT_ANIM,
    CLI_OPT_AT,
    CLI_OPT_FROM,
    CLI_OPT_TO,
    CLI_OPT_STEP,
    CLI_OPT_CHANNEL,
    CLI_OPT_WRAP,
    CLI_OPT_SLOT,
    CLI_OPT_TEMPLATE,
    CLI_OPT_MASK,
    CLI_OPT_MASK_INVERT,
    CLI_OPT_SYNC,
    CLI_OPT_FRAMES,
    CLI_OPT_CHARACTERS,
    CLI_OPT_THREADS,
    CLI_OPT_SKELETON,
    CLI_OPT_UP,
    CLI_OPT_UPPER,
    CLI_OPT_SAVE,
    CLI_OPT_REPEAT,
    CLI_OPT_REFERENCE,
    CLI_OPT_REFERENCE_TIME,
    CLI_OPT_REFERENCE_ANIM,
    CLI_OPT_MM,              /* animix compress */
    CLI_OPT_DEG,
    CLI_OPT_UNITS_PER_METER,
    CLI_OPT_TIP_MM,
    CLI_OPT_RATE,
    CLI_OPT_NO_REDUCTION,
    CLI_OPT_IK,
    CLI_OPT_ADDITIVE,
    CLI_OPT_DROP_UNSUPPORTED, /* animix convert to glTF or BVH */
    CLI_OPT_EULER,            /* animix convert to BVH */
    CLI_OPT_ONTO,             /* animix convert --onto CHARACTER.glb */
    CLI_OPT_ALLOW_OUTSIDE_PATHS, /* every command: glTF buffers outside the file's folder */
    CLI_OPT_MAP,              /* animix convert --onto ... --map FILE */
    CLI_OPT_RETARGET,         /* animix convert --onto ... --retarget */
    CLI_OPT_BAKE,             /* animix mix ... --bake OUT */
    CLI_OPT_SKELETON_FROM,    /* animix convert CLIP.amxc --skeleton-from FILE */
    CLI_OPT_COUNT
} cli_opt_id;

#define CLI_MAX_CHANNEL_GLOBS 32
#define CLI_MAX_MASKS 32
#define CLI_MAX_POSITIONAL 4
/* Most times a time selection may produce. */
#define CLI_MAX_TIMES 10000000u

/* --at, or --from / --to / --step (each may be absent). */
typedef struct cli_time_spec {
    double *at; /* [at_count], sorted, without duplicates; owned */
    size_t at_count;
    bool has_from, has_to, has_step;
    double from, to, step;
} cli_time_spec;

/* NAME@SLOT of --template, --mask and --mask-invert. */
typedef struct cli_slot_target {
    const char *name; /* points into a copy owned by cli_opts */
    uint32_t slot;
    cli_opt_id option;
} cli_slot_target;

/* --ik BONE@X,Y,Z[:WEIGHT]: two-bone IK putting BONE's joint on (X, Y, Z). */
#define CLI_MAX_IK_OPTS 4
typedef struct cli_ik_spec {
    char *bone; /* owned by cli_opts */
    amx_vec3 target;
    float weight; /* in [0, 1], default 1 */
} cli_ik_spec;

typedef struct cli_opts {
    bool seen[CLI_OPT_COUNT];
    const char *format, *output, *anim, *wrap, *skeleton, *up, *upper, *save;
    cli_time_spec times;
    const char *channels[CLI_MAX_CHANNEL_GLOBS];
    uint32_t channel_count;
    const char *slots[AMX_MIXER_SLOT_COUNT]; /* ANIM[:WEIGHT[:OFFSET]], resolved later */
    uint32_t slot_count;
    cli_slot_target targets[CLI_MAX_MASKS]; /* --template, --mask, --mask-invert in order */
    uint32_t target_count;
    char *target_text[CLI_MAX_MASKS];       /* owned copies behind targets[].name */
    cli_ik_spec ik[CLI_MAX_IK_OPTS];
    uint32_t ik_count;
    uint32_t additive_slots; /* --additive SLOT: bit SLOT set */
    uint32_t frames, characters, threads, repeat;
    const char *reference, *reference_anim; /* animix additive: --reference FILE, --reference-anim NAME */
    double reference_time;                  /* --reference-time (seen[CLI_OPT_REFERENCE_TIME]) */
    double mm, deg, units_per_meter, tip_mm, rate; /* animix compress: --mm ... --rate (seen[] tells which) */
    const char *euler, *onto, *map;                /* animix convert --euler, --onto, --map */
    const char *bake;                              /* animix mix --bake OUT */
    const char *skeleton_from;                     /* animix convert CLIP.amxc --skeleton-from FILE */
    const char *positional[CLI_MAX_POSITIONAL];
    uint32_t positional_count;
} cli_opts;

/* Parses argv[1..argc-1] of `command` accepting only the options in
 * accepted[count], and --allow-outside-paths, which every command accepts
 * (it sets the loader's policy: cli_load_allow_outside_paths). Returns CLI_EXIT_OK, or CLI_EXIT_USAGE after printing the
 * message. Call cli_opts_free afterwards in both cases. */
int cli_parse_options(const char *command, int argc, char **argv, const cli_opt_id *accepted, size_t count,
                      cli_opts *out);
void cli_opts_free(cli_opts *opts);
/* cli_parse_options, then prints usage on stdout when --help was given (the
 * caller then stops with CLI_EXIT_OK: check opts->seen[CLI_OPT_HELP]). */
int cli_parse_command(int argc, char **argv, const char *usage, const cli_opt_id *accepted, size_t count,
                      cli_opts *opts);

/* The index of value in choices[count] ("--format csv"), or CLI_EXIT_USAGE
 * after a message naming the valid choices. */
int cli_parse_choice(const char *command, const char *option, const char *value, const char *const *choices,
                     size_t count, int *index);
/* Checks that exactly `count` positional arguments were given. */
int cli_expect_positional(const char *command, const cli_opts *opts, uint32_t min, uint32_t max,
                          const char *what);

/* The times a selection denotes, given the defaults for --from and --to:
 * --at's list, or from, from + step, ... while below `to` by more than
 * max(step / 10^6, 4 float epsilons of |to|), then `to` itself (no
 * near-duplicate of the end; default step 1/30 s). *out (malloc) and *count on success;
 * CLI_EXIT_USAGE (message printed) for --from after --to or too many times. */
int cli_times_resolve(const char *command, const cli_time_spec *spec, double default_from, double default_to,
                      double **out, size_t *count);

#endif /* ANIMIX_ARGS_H */
