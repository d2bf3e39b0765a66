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

/* Prints "animix: <subject>: <message>" (control characters replaced, so it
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
