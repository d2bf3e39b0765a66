/* CSV and JSON tables of sampled values; output files. */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "animix/amx_format.h"
#include "animix/json_format.h"
#include "args.h"
#include "cli.h"

/* ---- files ---- */

int cli_output_open(cli_output *out, const char *path)
{
    memset(out, 0, sizeof *out);
    if (!path || strcmp(path, "-") == 0) {
        out->file = stdout;
        out->path = "stdout";
        out->is_stdout = true;
        return CLI_EXIT_OK;
    }
    out->path = path;
    out->file = fopen(path, "wb");
    if (!out->file)
        return cli_data_error(path, "cannot write: %s", strerror(errno));
    return CLI_EXIT_OK;
}

int cli_output_close(cli_output *out)
{
    if (!out->file)
        return CLI_EXIT_OK;
    bool failed = fflush(out->file) != 0 || ferror(out->file);
    int saved = errno;
    if (!out->is_stdout && fclose(out->file) != 0 && !failed) {
        failed = true;
        saved = errno;
    }
    out->file = NULL;
    if (failed)
        return cli_data_error(out->path, "cannot write: %s", strerror(saved ? saved : EIO));
    return CLI_EXIT_OK;
}

/* ---- text pieces ---- */

void cli_write_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        size_t n = cli_utf8_length(p);
        if (n == 0) {
            fputs("\\ufffd", f); /* a byte of invalid UTF-8: the replacement character */
            p++;
            continue;
        }
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p == '\n')
            fputs("\\n", f);
        else if (*p == '\t')
            fputs("\\t", f);
        else if (cli_utf8_is_control(p, n))
            fprintf(f, "\\u%04x", n == 1 ? *p : p[1]); /* C1: U+0080..U+009F is C2 80..C2 9F */
        else
            fwrite(p, 1, n, f);
        p += n;
    }
    fputc('"', f);
}

void cli_write_json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.9g", v);
    else
        fputs("null", f);
}

/* A field in its display form (cli_safe), quoted when it holds a comma or a
 * quote (line breaks are escaped by then). */
static void write_csv_field(FILE *f, const char *s)
{
    bool quote = strpbrk(s, ",\"") != NULL;
    if (quote)
        fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        char piece[CLI_PIECE_SIZE];
        cli_safe_piece(&p, piece);
        fputs(piece[0] == '"' ? "\"\"" : piece, f);
    }
    if (quote)
        fputc('"', f);
}

/* The numeric components of a value (rgba as 0..255), or 0 for bool/string. */
static int value_components(const amx_value *v, double c[4])
{
    switch (v->type) {
    case AMX_TYPE_FLOAT: c[0] = (double)v->as.f; return 1;
    case AMX_TYPE_VEC3:
        c[0] = (double)v->as.v3.x;
        c[1] = (double)v->as.v3.y;
        c[2] = (double)v->as.v3.z;
        return 3;
    case AMX_TYPE_QUAT:
        c[0] = (double)v->as.q.x;
        c[1] = (double)v->as.q.y;
        c[2] = (double)v->as.q.z;
        c[3] = (double)v->as.q.w;
        return 4;
    case AMX_TYPE_INT: c[0] = v->as.i; return 1;
    case AMX_TYPE_RGBA: c[0] = v->as.c.r; c[1] = v->as.c.g; c[2] = v->as.c.b; c[3] = v->as.c.a; return 4;
    case AMX_TYPE_BOOL:
    case AMX_TYPE_STRING:
    case AMX_TYPE_COUNT:
        break;
    }
    return 0;
}

static void write_csv_value(FILE *f, const amx_value *v)
{
    if (v->type == AMX_TYPE_BOOL) {
        fputs(v->as.b ? "true" : "false", f);
        return;
    }
    if (v->type == AMX_TYPE_STRING) {
        write_csv_field(f, v->as.s ? v->as.s : "");
        return;
    }
    double c[4];
    int n = value_components(v, c);
    for (int i = 0; i < n; i++)
        fprintf(f, i ? " %.9g" : "%.9g", c[i]);
}

static void write_json_value(FILE *f, const amx_value *v)
{
    if (v->type == AMX_TYPE_BOOL) {
        fputs(v->as.b ? "true" : "false", f);
        return;
    }
    if (v->type == AMX_TYPE_STRING) {
        cli_write_json_string(f, v->as.s ? v->as.s : "");
        return;
    }
    double c[4];
    int n = value_components(v, c);
    if (n > 1)
        fputc('[', f);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs(", ", f);
        cli_write_json_number(f, c[i]);
    }
    if (n > 1)
        fputc(']', f);
}

/* ---- tables ---- */

int cli_parse_table_format(const char *command, const char *text, cli_table_format *out)
{
    static const char *const names[] = {"csv", "json"};
    int choice = 0;
    int status = text ? cli_parse_choice(command, "format", text, names, 2, &choice) : CLI_EXIT_OK;
    *out = choice == 1 ? CLI_TABLE_JSON : CLI_TABLE_CSV;
    return status;
}

static void write_json_header(FILE *f, const cli_table_info *info)
{
    fputs("{\n  \"file\": ", f);
    cli_write_json_string(f, info->file);
    fputs(",\n  \"slots\": [", f);
    for (uint32_t s = 0; s < info->mix->slot_count; s++) {
        const cli_slot *slot = &info->mix->slots[s];
        fputs(s ? ", {\"animation\": " : "{\"animation\": ", f);
        cli_write_json_string(f, amx_animation_name(amx_animation_set_animation(info->set, slot->animation)));
        fputs(", \"weight\": ", f);
        cli_write_json_number(f, (double)slot->weight);
        fputs(", \"offset\": ", f);
        cli_write_json_number(f, slot->origin);
        fputc('}', f);
    }
    fprintf(f, "],\n  \"wrap\": \"%s\",\n  \"sync\": %s,\n  \"channels\": [",
            info->mix->wrap == AMX_WRAP_MODE_CLAMP ? "clamp" : "repeat", info->mix->sync ? "true" : "false");
    for (size_t i = 0; i < info->channel_count; i++) {
        fputs(i ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        cli_write_json_string(f, amx_animation_set_channel_name(info->set, info->channels[i]));
        fprintf(f, ", \"type\": \"%s\"}", amx_type_name(amx_animation_set_channel_type(info->set, info->channels[i])));
    }
    fputs(info->channel_count ? "\n  ],\n  \"samples\": [" : "],\n  \"samples\": [", f);
}

void cli_table_begin(cli_table_writer *w, FILE *file, cli_table_format format, const cli_table_info *info)
{
    w->file = file;
    w->format = format;
    w->info = *info;
    w->rows = 0;
    if (format == CLI_TABLE_CSV)
        fputs("time,channel,type,value\n", file);
    else
        write_json_header(file, info);
}

static void write_csv_time(cli_table_writer *w, double time, const amx_value *const *values)
{
    for (size_t i = 0; i < w->info.channel_count; i++) {
        uint32_t channel = w->info.channels[i];
        fprintf(w->file, "%.9g,", time);
        write_csv_field(w->file, amx_animation_set_channel_name(w->info.set, channel));
        fprintf(w->file, ",%s,", amx_type_name(values[i]->type));
        write_csv_value(w->file, values[i]);
        fputc('\n', w->file);
    }
}

static void write_json_time(cli_table_writer *w, double time, const amx_value *const *values)
{
    FILE *f = w->file;
    fputs(w->rows ? ",\n    {\"time\": " : "\n    {\"time\": ", f);
    cli_write_json_number(f, time);
    fputs(", \"values\": {", f);
    for (size_t i = 0; i < w->info.channel_count; i++) {
        if (i)
            fputs(", ", f);
        cli_write_json_string(f, amx_animation_set_channel_name(w->info.set, w->info.channels[i]));
        fputs(": ", f);
        write_json_value(f, values[i]);
    }
    fputs("}}", f);
}

void cli_table_write_time(cli_table_writer *w, double time, const amx_value *const *values)
{
    if (w->format == CLI_TABLE_CSV)
        write_csv_time(w, time, values);
    else
        write_json_time(w, time, values);
    w->rows++;
}

void cli_table_end(cli_table_writer *w)
{
    if (w->format == CLI_TABLE_JSON)
        fputs(w->rows ? "\n  ]\n}\n" : "]\n}\n", w->file);
}

int cli_write_file(const char *path, const void *data, size_t size)
{
    amx_error err = {0};
    amx_result r = amx_write_file(path, data, size, &err); /* through "<path>.partial": no half-written file */
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(path, "cannot write", r, &err);
}

int cli_save_asset(const char *path, bool to_json, const amx_asset *asset)
{
    amx_buffer buffer = {0};
    amx_error err = {0};
    amx_result r = to_json ? amx_asset_save_json(asset, NULL, &buffer, &err)
                           : amx_asset_save_binary(asset, NULL, &buffer, &err);
    if (r != AMX_OK)
        return cli_library_error(path, "cannot convert", r, &err);
    int status = cli_write_file(path, buffer.data, buffer.size);
    amx_buffer_free(&buffer);
    return status;
}
