/* output.h - the text outputs of sample and mix (CSV, JSON) and output files.
 *
 * CSV, exactly: the header "time,channel,type,value", then one row per time
 * and channel (in the order given: sorted by time, then channel name); type is
 * amx_type_name(); value holds the components separated by single spaces
 * ("x y z w" for quaternions, "r g b a" for colours), numbers printed with
 * %.9g, bools as true/false; fields in their display form (cli_safe: control
 * characters and invalid UTF-8 as \xNN), a field containing a comma or a
 * quote quoted, with quotes doubled (RFC 4180).
 * JSON: {"file", "slots": [{"animation", "weight", "offset"}], "wrap",
 * "channels": [{"name", "type"}], "samples": [{"time", "values": {name: value}}]}
 * with numbers as %.9g (null when not finite), vectors as arrays; in strings
 * control characters as \u00XX (C1 too) and bytes of invalid UTF-8 as
 * \ufffd, so the output is valid JSON in valid UTF-8. */
#ifndef ANIMIX_OUTPUT_H
#define ANIMIX_OUTPUT_H

#include <stdbool.h>
#include <stdio.h>

#include "animix/animix.h"
#include "rig.h"

/* An output file: stdout when the path is NULL or "-". */
typedef struct cli_output {
    FILE *file;
    const char *path; /* for messages: "stdout" or the path */
    bool is_stdout;
} cli_output;

/* CLI_EXIT_OK, or CLI_EXIT_DATA after "animix: path: cannot write: ...". */
int cli_output_open(cli_output *out, const char *path);

/* Writes data[size] to path; a partial file is removed on failure.
 * CLI_EXIT_DATA after "animix: path: cannot write: <reason>". */
int cli_write_file(const char *path, const void *data, size_t size);
/* Saves asset to path as JSON (to_json) or .amx; CLI_EXIT_DATA after
 * "animix: path: cannot convert: ..." or a write error. */
int cli_save_asset(const char *path, bool to_json, const amx_asset *asset);
/* Flushes and closes; reports write errors the same way. */
int cli_output_close(cli_output *out);

typedef enum cli_table_format {
    CLI_TABLE_CSV,
    CLI_TABLE_JSON,
    CLI_TABLE_FORMAT_COUNT
} cli_table_format;

/* --format csv|json (NULL: csv); CLI_EXIT_USAGE after a message otherwise. */
int cli_parse_table_format(const char *command, const char *text, cli_table_format *out);

/* What the table describes (the JSON header). */
typedef struct cli_table_info {
    const char *file;
    const amx_animation_set *set;
    const cli_mix *mix;
    const uint32_t *channels; /* [channel_count], the columns, in name order */
    size_t channel_count;
} cli_table_info;

typedef struct cli_table_writer {
    FILE *file;
    cli_table_format format;
    cli_table_info info;
    size_t rows;
} cli_table_writer;

void cli_table_begin(cli_table_writer *w, FILE *file, cli_table_format format, const cli_table_info *info);
/* One time: values[i] is the value of info->channels[i]. */
void cli_table_write_time(cli_table_writer *w, double time, const amx_value *const *values);
void cli_table_end(cli_table_writer *w);

/* Shared text helpers (also used by info). */
void cli_write_json_string(FILE *f, const char *s);
void cli_write_json_number(FILE *f, double v);

#endif /* ANIMIX_OUTPUT_H */
