/* cli.h - what every part of the animix command-line tool shares: exit
 * codes, one-line error messages and the subcommand entry points.
 *
 * Exit status: 0 success, 1 data or I/O error, 2 usage error. Every failure
 * prints exactly one line on stderr, "animix: <subject>: <problem>", where the
 * subject is the file (data errors) or the command (usage errors). */
#ifndef ANIMIX_CLI_H
#define ANIMIX_CLI_H

#include <stdbool.h>
#include <stddef.h>

#include "animix/animix.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_DATA 1
#define CLI_EXIT_USAGE 2

#if defined(__GNUC__) || defined(__clang__)
#define CLI_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define CLI_PRINTF(fmt, args)
#endif

/* Names and messages from files are printed in their display form (cli_safe):
 * a file cannot move the cursor, recolour or retitle the user's terminal. */
typedef struct cli_text {
    char s[1024];
} cli_text;
/* The display form of raw (NULL: ""): valid UTF-8 kept, except control
 * characters (C0, DEL, C1), which, like every byte of invalid UTF-8, become
 * "\xNN" per byte; a backslash stays itself. Longer than fits in out: cut
 * at a character boundary and ended with "...". Returns out->s. */
const char *cli_safe(const char *raw, cli_text *out);
/* One character of the display form: the next character at *p (advanced
 * past it) into piece, NUL-terminated; returns its length. */
#define CLI_PIECE_SIZE 17
size_t cli_safe_piece(const unsigned char **p, char piece[CLI_PIECE_SIZE]);
/* UTF-8 helpers of cli_safe and the JSON writer: the length of the valid
 * sequence at p (1..4; 0 when invalid), and whether it is a control. */
size_t cli_utf8_length(const unsigned char *p);
bool cli_utf8_is_control(const unsigned char *p, size_t length);

/* Prints "animix: <subject>: <message>" (both in their display form, so it
 * stays one line) and returns CLI_EXIT_DATA. */
int cli_data_error(const char *subject, const char *fmt, ...) CLI_PRINTF(2, 3);
/* Prints "animix: <command>: <message> (see 'animix <command> --help')" and
 * returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *command, const char *fmt, ...) CLI_PRINTF(2, 3);
/* The library's message for a failure, or the code's text when it has none. */
const char *cli_error_text(amx_result code, const amx_error *err);
/* Prints "animix: <subject>: <what>: <library message>", returns CLI_EXIT_DATA. */
int cli_library_error(const char *subject, const char *what, amx_result code, const amx_error *err);

/* The final path component of path (for names in messages and pictures). */
const char *cli_basename(const char *path);
/* True when name ends with suffix, ignoring ASCII case. */
bool cli_has_suffix(const char *name, const char *suffix);

/* Shell-style match of the whole text: '*', '?', [abc], [a-z], [!abc], '\\' escapes. */
bool cli_glob_match(const char *pattern, const char *text);

/* Subcommands: argv[0] is the command's name. Each returns an exit status. */
int cmd_info(int argc, char **argv);
int cmd_sample(int argc, char **argv);
int cmd_mix(int argc, char **argv);
int cmd_convert(int argc, char **argv);
int cmd_additive(int argc, char **argv);
int cmd_compress(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_demo(int argc, char **argv);

#endif /* ANIMIX_CLI_H */
