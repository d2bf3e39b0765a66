/* Option parsing for every subcommand: one table of options, syntax checks. */
#include "args.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "load.h"

typedef struct option_info {
    const char *name; /* without "--" */
    char short_name;  /* 0: none */
    bool has_value;
    bool repeatable;
} option_info;

static const option_info option_table[CLI_OPT_COUNT] = {
    [CLI_OPT_HELP] = {"help", 'h', false, true},
    [CLI_OPT_ALLOW_OUTSIDE_PATHS] = {"allow-outside-paths", 0, false, false},
    [CLI_OPT_FORMAT] = {"format", 0, true, false},
    [CLI_OPT_OUTPUT] = {"output", 'o', true, false},
    [CLI_OPT_ANIM] = {"anim", 0, true, false},
    [CLI_OPT_AT] = {"at", 0, true, false},
    [CLI_OPT_FROM] = {"from", 0, true, false},
    [CLI_OPT_TO] = {"to", 0, true, false},
    [CLI_OPT_STEP] = {"step", 0, true, false},
    [CLI_OPT_CHANNEL] = {"channel", 0, true, true},
    [CLI_OPT_WRAP] = {"wrap", 0, true, false},
    [CLI_OPT_SLOT] = {"slot", 0, true, true},
    [CLI_OPT_TEMPLATE] = {"template", 0, true, true},
    [CLI_OPT_MASK] = {"mask", 0, true, true},
    [CLI_OPT_MASK_INVERT] = {"mask-invert", 0, true, true},
    [CLI_OPT_SYNC] = {"sync", 0, false, false},
    [CLI_OPT_FRAMES] = {"frames", 0, true, false},
    [CLI_OPT_CHARACTERS] = {"characters", 0, true, false},
    [CLI_OPT_THREADS] = {"threads", 0, true, false},
    [CLI_OPT_SKELETON] = {"skeleton", 0, true, false},
    [CLI_OPT_UP] = {"up", 0, true, false},
    [CLI_OPT_UPPER] = {"upper", 0, true, false},
    [CLI_OPT_SAVE] = {"save", 0, true, false},
    [CLI_OPT_REPEAT] = {"repeat", 0, true, false},
    [CLI_OPT_REFERENCE] = {"reference", 0, true, false},
    [CLI_OPT_REFERENCE_TIME] = {"reference-time", 0, true, false},
    [CLI_OPT_REFERENCE_ANIM] = {"reference-anim", 0, true, false},
    [CLI_OPT_MM] = {"mm", 0, true, false},
    [CLI_OPT_DEG] = {"deg", 0, true, false},
    [CLI_OPT_UNITS_PER_METER] = {"units-per-meter", 0, true, false},
    [CLI_OPT_TIP_MM] = {"tip-mm", 0, true, false},
    [CLI_OPT_RATE] = {"rate", 0, true, false},
    [CLI_OPT_NO_REDUCTION] = {"no-reduction", 0, false, false},
    [CLI_OPT_IK] = {"ik", 0, true, true},
    [CLI_OPT_ADDITIVE] = {"additive", 0, true, true},
    [CLI_OPT_DROP_UNSUPPORTED] = {"drop-unsupported", 0, false, false},
    [CLI_OPT_EULER] = {"euler", 0, true, false},
    [CLI_OPT_ONTO] = {"onto", 0, true, false},
    [CLI_OPT_MAP] = {"map", 0, true, false},
    [CLI_OPT_RETARGET] = {"retarget", 0, false, false},
    [CLI_OPT_BAKE] = {"bake", 0, true, false},
    [CLI_OPT_SKELETON_FROM] = {"skeleton-from", 0, true, false},
};

/* ---- numbers ---- */

static bool parse_double_text(const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return false;
    *out = v;
    return true;
}

static int parse_double(const char *command, const char *option, const char *text, double *out)
{
    if (!parse_double_text(text, out))
        return cli_usage_error(command, "--%s: '%s' is not a finite number", option, text);
    return CLI_EXIT_OK;
}

static int parse_count(const char *command, const char *option, const char *text, uint32_t min, uint32_t max,
                       uint32_t *out)
{
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || text[0] == '-' || v < min || v > max)
        return cli_usage_error(command, "--%s: '%s' is not a whole number from %u to %u", option, text, min,
                               max);
    *out = (uint32_t)v;
    return CLI_EXIT_OK;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* "T1,T2,..." into spec->at, sorted, duplicates removed. */
static int parse_time_list(const char *command, const char *text, cli_time_spec *spec)
{
    size_t n = 1;
    for (const char *p = text; *p; p++)
        n += *p == ',';
    if (n > CLI_MAX_TIMES)
        return cli_usage_error(command, "--at: more than %u times", CLI_MAX_TIMES);
    double *times = malloc(n * sizeof *times);
    char *copy = malloc(strlen(text) + 1);
    if (!times || !copy) {
        free(times);
        free(copy);
        return cli_usage_error(command, "--at: out of memory");
    }
    strcpy(copy, text);
    size_t count = 0;
    int status = CLI_EXIT_OK;
    for (char *item = copy, *next; item && status == CLI_EXIT_OK; item = next) {
        next = strchr(item, ',');
        if (next)
            *next++ = '\0';
        status = parse_double(command, "at", item, &times[count++]);
    }
    free(copy);
    if (status != CLI_EXIT_OK) {
        free(times);
        return status;
    }
    qsort(times, count, sizeof *times, compare_doubles);
    size_t unique = 0;
    for (size_t i = 0; i < count; i++)
        if (unique == 0 || times[i] != times[unique - 1])
            times[unique++] = times[i];
    spec->at = times;
    spec->at_count = unique;
    return CLI_EXIT_OK;
}

/* "NAME@SLOT": the name is everything before the last '@'. */
static int parse_slot_target(const char *command, cli_opt_id id, const char *text, cli_opts *opts)
{
    const char *option = option_table[id].name;
    const char *at = strrchr(text, '@');
    if (!at || at == text || at[1] == '\0')
        return cli_usage_error(command, "--%s: expected NAME@SLOT, got '%s'", option, text);
    if (opts->target_count == CLI_MAX_MASKS)
        return cli_usage_error(command, "at most %d --template, --mask and --mask-invert options",
                               CLI_MAX_MASKS);
    uint32_t slot = 0;
    int status = parse_count(command, option, at + 1, 0, AMX_MIXER_SLOT_COUNT - 1, &slot);
    if (status != CLI_EXIT_OK)
        return status;
    size_t len = (size_t)(at - text);
    char *name = malloc(len + 1);
    if (!name)
        return cli_usage_error(command, "out of memory");
    memcpy(name, text, len);
    name[len] = '\0';
    opts->target_text[opts->target_count] = name;
    opts->targets[opts->target_count++] = (cli_slot_target){name, slot, id};
    return CLI_EXIT_OK;
}

/* "X,Y,Z[:WEIGHT]" of --ik. */
static int parse_ik_numbers(const char *command, const char *text, cli_ik_spec *out)
{
    double v[4] = {0.0, 0.0, 0.0, 1.0};
    char buffer[256];
    size_t len = strlen(text);
    if (len >= sizeof buffer)
        return cli_usage_error(command, "--ik: '%s' is too long", text);
    memcpy(buffer, text, len + 1);
    char *colon = strchr(buffer, ':');
    if (colon) {
        *colon = '\0';
        if (!parse_double_text(colon + 1, &v[3]) || v[3] < 0.0 || v[3] > 1.0)
            return cli_usage_error(command, "--ik: the weight '%s' is not a number from 0 to 1", colon + 1);
    }
    char *item = buffer;
    for (int i = 0; i < 3; i++) {
        char *comma = strchr(item, ',');
        if ((i < 2) != (comma != NULL))
            return cli_usage_error(command, "--ik: expected BONE@X,Y,Z[:WEIGHT], got target '%s'", text);
        if (comma)
            *comma = '\0';
        if (!parse_double_text(item, &v[i]) || fabs(v[i]) > 1e30)
            return cli_usage_error(command, "--ik: '%s' is not a finite coordinate", item);
        item = comma ? comma + 1 : item;
    }
    out->target = amx_vec3_make((float)v[0], (float)v[1], (float)v[2]);
    out->weight = (float)v[3];
    return CLI_EXIT_OK;
}

/* "BONE@X,Y,Z[:WEIGHT]": the bone name is everything before the last '@'. */
static int parse_ik(const char *command, const char *text, cli_opts *opts)
{
    const char *at = strrchr(text, '@');
    if (!at || at == text || at[1] == '\0')
        return cli_usage_error(command, "--ik: expected BONE@X,Y,Z[:WEIGHT], got '%s'", text);
    if (opts->ik_count == CLI_MAX_IK_OPTS)
        return cli_usage_error(command, "at most %d --ik options", CLI_MAX_IK_OPTS);
    cli_ik_spec spec;
    int status = parse_ik_numbers(command, at + 1, &spec);
    if (status != CLI_EXIT_OK)
        return status;
    size_t len = (size_t)(at - text);
    spec.bone = malloc(len + 1);
    if (!spec.bone)
        return cli_usage_error(command, "out of memory");
    memcpy(spec.bone, text, len);
    spec.bone[len] = '\0';
    opts->ik[opts->ik_count++] = spec;
    return CLI_EXIT_OK;
}

/* --additive SLOT: a slot number 0..7 (checked against the --slot count later). */
static int parse_additive_slot(const char *command, const char *text, cli_opts *opts)
{
    uint32_t slot = 0;
    int status = parse_count(command, "additive", text, 0, AMX_MIXER_SLOT_COUNT - 1, &slot);
    if (status == CLI_EXIT_OK)
        opts->additive_slots |= 1u << slot;
    return status;
}

/* ---- storing one option ---- */

static int store_list_option(const char *command, cli_opt_id id, const char *value, cli_opts *o)
{
    if (id == CLI_OPT_CHANNEL) {
        if (o->channel_count == CLI_MAX_CHANNEL_GLOBS)
            return cli_usage_error(command, "at most %d --channel options", CLI_MAX_CHANNEL_GLOBS);
        o->channels[o->channel_count++] = value;
        return CLI_EXIT_OK;
    }
    if (id == CLI_OPT_SLOT) {
        if (o->slot_count == AMX_MIXER_SLOT_COUNT)
            return cli_usage_error(command, "at most %d --slot options", AMX_MIXER_SLOT_COUNT);
        if (value[0] == '\0')
            return cli_usage_error(command, "--slot: expected ANIM[:WEIGHT[:OFFSET]]");
        o->slots[o->slot_count++] = value;
        return CLI_EXIT_OK;
    }
    return parse_slot_target(command, id, value, o);
}

static int store_time_option(const char *command, cli_opt_id id, const char *value, cli_time_spec *t)
{
    const char *name = option_table[id].name;
    if (id == CLI_OPT_FROM) {
        t->has_from = true;
        return parse_double(command, name, value, &t->from);
    }
    if (id == CLI_OPT_TO) {
        t->has_to = true;
        return parse_double(command, name, value, &t->to);
    }
    t->has_step = true;
    if (parse_double(command, name, value, &t->step) != CLI_EXIT_OK)
        return CLI_EXIT_USAGE;
    if (t->step <= 0.0)
        return cli_usage_error(command, "--step: must be greater than 0, got '%s'", value);
    return CLI_EXIT_OK;
}

static int store_count_option(const char *command, cli_opt_id id, const char *value, cli_opts *o)
{
    const char *name = option_table[id].name;
    if (id == CLI_OPT_FRAMES)
        return parse_count(command, name, value, 1, 1000000, &o->frames);
    if (id == CLI_OPT_CHARACTERS)
        return parse_count(command, name, value, 1, 100000, &o->characters);
    if (id == CLI_OPT_THREADS)
        return parse_count(command, name, value, 1, 256, &o->threads);
    return parse_count(command, name, value, 1, 1000, &o->repeat);
}

static int store_option(const char *command, cli_opt_id id, const char *value, cli_opts *o)
{
    switch (id) {
    case CLI_OPT_HELP:
    case CLI_OPT_SYNC:
        return CLI_EXIT_OK; /* flags: o->seen says it all */
    case CLI_OPT_ALLOW_OUTSIDE_PATHS:
        cli_load_allow_outside_paths(true);
        return CLI_EXIT_OK;
    case CLI_OPT_FORMAT: o->format = value; return CLI_EXIT_OK;
    case CLI_OPT_OUTPUT: o->output = value; return CLI_EXIT_OK;
    case CLI_OPT_ANIM: o->anim = value; return CLI_EXIT_OK;
    case CLI_OPT_WRAP: o->wrap = value; return CLI_EXIT_OK;
    case CLI_OPT_SKELETON: o->skeleton = value; return CLI_EXIT_OK;
    case CLI_OPT_UP: o->up = value; return CLI_EXIT_OK;
    case CLI_OPT_UPPER: o->upper = value; return CLI_EXIT_OK;
    case CLI_OPT_SAVE: o->save = value; return CLI_EXIT_OK;
    case CLI_OPT_REFERENCE: o->reference = value; return CLI_EXIT_OK;
    case CLI_OPT_REFERENCE_ANIM: o->reference_anim = value; return CLI_EXIT_OK;
    case CLI_OPT_REFERENCE_TIME: return parse_double(command, "reference-time", value, &o->reference_time);
    case CLI_OPT_AT: return parse_time_list(command, value, &o->times);
    case CLI_OPT_IK: return parse_ik(command, value, o);
    case CLI_OPT_ADDITIVE: return parse_additive_slot(command, value, o);
    case CLI_OPT_CHANNEL:
    case CLI_OPT_SLOT:
    case CLI_OPT_TEMPLATE:
    case CLI_OPT_MASK:
    case CLI_OPT_MASK_INVERT:
        return store_list_option(command, id, value, o);
    case CLI_OPT_FROM:
    case CLI_OPT_TO:
    case CLI_OPT_STEP:
        return store_time_option(command, id, value, &o->times);
    case CLI_OPT_FRAMES:
    case CLI_OPT_CHARACTERS:
    case CLI_OPT_THREADS:
    case CLI_OPT_REPEAT:
        return store_count_option(command, id, value, o);
    case CLI_OPT_MM: return parse_double(command, "mm", value, &o->mm);
    case CLI_OPT_DEG: return parse_double(command, "deg", value, &o->deg);
    case CLI_OPT_UNITS_PER_METER: return parse_double(command, "units-per-meter", value, &o->units_per_meter);
    case CLI_OPT_TIP_MM: return parse_double(command, "tip-mm", value, &o->tip_mm);
    case CLI_OPT_RATE: return parse_double(command, "rate", value, &o->rate);
    case CLI_OPT_NO_REDUCTION: return CLI_EXIT_OK; /* a flag */
    case CLI_OPT_DROP_UNSUPPORTED: return CLI_EXIT_OK;
    case CLI_OPT_EULER:
        o->euler = value;
        return CLI_EXIT_OK;
    case CLI_OPT_ONTO:
        o->onto = value;
        return CLI_EXIT_OK;
    case CLI_OPT_MAP:
        o->map = value;
        return CLI_EXIT_OK;
    case CLI_OPT_RETARGET: return CLI_EXIT_OK; /* a flag */
    case CLI_OPT_BAKE:
        o->bake = value;
        return CLI_EXIT_OK;
    case CLI_OPT_SKELETON_FROM:
        o->skeleton_from = value;
        return CLI_EXIT_OK;
    case CLI_OPT_COUNT:
        break;
    }
    return cli_usage_error(command, "internal: unknown option id");
}

/* ---- recognising an argument ---- */

static bool accepts(const cli_opt_id *accepted, size_t count, cli_opt_id id)
{
    for (size_t i = 0; i < count; i++)
        if (accepted[i] == id)
            return true;
    return false;
}

/* The id of "--name" (name_len bytes) or "-c", or CLI_OPT_COUNT. */
static cli_opt_id find_option(const char *name, size_t name_len, char short_name)
{
    for (int i = 0; i < CLI_OPT_COUNT; i++) {
        const option_info *info = &option_table[i];
        if (short_name ? info->short_name == short_name
                       : strlen(info->name) == name_len && strncmp(info->name, name, name_len) == 0)
            return (cli_opt_id)i;
    }
    return CLI_OPT_COUNT;
}

static int add_positional(const char *command, const char *arg, cli_opts *o)
{
    if (o->positional_count == CLI_MAX_POSITIONAL)
        return cli_usage_error(command, "too many arguments ('%s')", arg);
    o->positional[o->positional_count++] = arg;
    return CLI_EXIT_OK;
}

/* Handles argv[*i], an option; advances *i past its value. */
static int parse_one_option(const char *command, int argc, char **argv, int *i, const cli_opt_id *accepted,
                            size_t count, cli_opts *o)
{
    const char *arg = argv[*i];
    bool is_long = arg[1] == '-';
    const char *name = arg + (is_long ? 2 : 1);
    const char *eq = is_long ? strchr(name, '=') : NULL;
    size_t name_len = eq ? (size_t)(eq - name) : strlen(name);
    cli_opt_id id = is_long ? find_option(name, name_len, 0)
                            : (name_len == 1 ? find_option(NULL, 0, name[0]) : CLI_OPT_COUNT);
    if (id == CLI_OPT_COUNT || (id != CLI_OPT_ALLOW_OUTSIDE_PATHS && !accepts(accepted, count, id)))
        return cli_usage_error(command, "unknown option '%.*s'", (int)(name_len + (size_t)(name - arg)), arg);
    const option_info *info = &option_table[id];
    if (o->seen[id] && !info->repeatable)
        return cli_usage_error(command, "--%s given twice", info->name);
    o->seen[id] = true;
    const char *value = NULL;
    if (info->has_value) {
        if (eq)
            value = eq + 1;
        else if (*i + 1 < argc)
            value = argv[++*i];
        else
            return cli_usage_error(command, "--%s needs a value", info->name);
    } else if (eq) {
        return cli_usage_error(command, "--%s takes no value", info->name);
    }
    return store_option(command, id, value, o);
}

int cli_parse_options(const char *command, int argc, char **argv, const cli_opt_id *accepted, size_t count,
                      cli_opts *out)
{
    memset(out, 0, sizeof *out);
    bool options_done = false;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        int status;
        if (!options_done && strcmp(arg, "--") == 0) {
            options_done = true;
            continue;
        }
        if (!options_done && arg[0] == '-' && arg[1] != '\0')
            status = parse_one_option(command, argc, argv, &i, accepted, count, out);
        else
            status = add_positional(command, arg, out);
        if (status != CLI_EXIT_OK)
            return status;
        if (out->seen[CLI_OPT_HELP])
            return CLI_EXIT_OK; /* --help wins over whatever follows */
    }
    if (out->times.at && (out->seen[CLI_OPT_FROM] || out->seen[CLI_OPT_TO] || out->seen[CLI_OPT_STEP]))
        return cli_usage_error(command, "--at cannot be combined with --from, --to or --step");
    return CLI_EXIT_OK;
}

int cli_parse_command(int argc, char **argv, const char *usage, const cli_opt_id *accepted, size_t count,
                      cli_opts *opts)
{
    int status = cli_parse_options(argv[0], argc, argv, accepted, count, opts);
    if (status == CLI_EXIT_OK && opts->seen[CLI_OPT_HELP])
        fputs(usage, stdout);
    return status;
}

void cli_opts_free(cli_opts *opts)
{
    free(opts->times.at);
    opts->times.at = NULL;
    for (uint32_t i = 0; i < opts->target_count; i++)
        free(opts->target_text[i]);
    opts->target_count = 0;
    for (uint32_t i = 0; i < opts->ik_count; i++)
        free(opts->ik[i].bone);
    opts->ik_count = 0;
}

int cli_parse_choice(const char *command, const char *option, const char *value, const char *const *choices,
                     size_t count, int *index)
{
    for (size_t i = 0; i < count; i++)
        if (strcmp(value, choices[i]) == 0) {
            *index = (int)i;
            return CLI_EXIT_OK;
        }
    char list[256] = "";
    for (size_t i = 0; i < count; i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, choices[i], sizeof list - strlen(list) - 1);
    }
    return cli_usage_error(command, "--%s: '%s' is not one of %s", option, value, list);
}

int cli_expect_positional(const char *command, const cli_opts *opts, uint32_t min, uint32_t max,
                          const char *what)
{
    if (opts->positional_count < min)
        return cli_usage_error(command, "missing %s", what);
    if (opts->positional_count > max)
        return cli_usage_error(command, "unexpected argument '%s'", opts->positional[max]);
    return CLI_EXIT_OK;
}

/* ---- time selection ---- */

static int copy_times(const double *times, size_t count, double **out, size_t *out_count)
{
    double *copy = malloc((count ? count : 1) * sizeof *copy);
    if (!copy)
        return CLI_EXIT_DATA;
    if (count)
        memcpy(copy, times, count * sizeof *copy);
    *out = copy;
    *out_count = count;
    return CLI_EXIT_OK;
}

int cli_times_resolve(const char *command, const cli_time_spec *spec, double default_from, double default_to,
                      double **out, size_t *count)
{
    if (spec->at)
        return copy_times(spec->at, spec->at_count, out, count);
    double from = spec->has_from ? spec->from : default_from;
    double to = spec->has_to ? spec->to : default_to;
    double step = spec->has_step ? spec->step : 1.0 / 30.0;
    if (from > to)
        return cli_usage_error(command, "--from %.9g is after --to %.9g", from, to);
    double steps = floor((to - from) / step);
    if (!(steps < (double)CLI_MAX_TIMES - 1.0))
        return cli_usage_error(command, "the time selection has more than %u times", CLI_MAX_TIMES);
    size_t n = (size_t)steps + 2; /* candidates from + i step, i < n */
    double *times = malloc((n + 1) * sizeof *times);
    if (!times)
        return cli_data_error(command, "out of memory");
    /* A step time within step / 10^6, or 4 float epsilons of |to|, of `to`
     * is `to` itself: the end of a float animation (2.20000005) and
     * 0 + 66 / 30 s (2.2) are one time. */
    double near = fmax(step * 1e-6, fabs(to) * 4.0 * (double)FLT_EPSILON);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double t = from + (double)i * step;
        if (t > to - near && i > 0)
            break;
        times[k++] = t;
    }
    if (times[k - 1] != to)
        times[k++] = to;
    *out = times;
    *count = k;
    return CLI_EXIT_OK;
}
