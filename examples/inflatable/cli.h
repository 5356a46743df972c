/* The command-line tool: shared helpers of the subcommands. */
#ifndef INFL_CLI_H
#define INFL_CLI_H
#include "../../inflatable.h"
#include <stdio.h>

/* exit statuses (DESIGN §4) */
#define INFL_CLI_OK 0
#define INFL_CLI_ERROR 1
#define INFL_CLI_USAGE 2

typedef struct infl_cli_command {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv); /* argv[0] is the subcommand name */
} infl_cli_command;

/* every subcommand (cmd_*.c) */
int infl_cmd_demo(int argc, char **argv);
int infl_cmd_design(int argc, char **argv);
int infl_cmd_homogenize(int argc, char **argv);
int infl_cmd_database(int argc, char **argv);
int infl_cmd_simulate(int argc, char **argv);
int infl_cmd_mesh(int argc, char **argv);
int infl_cmd_gcode(int argc, char **argv);

/* Context with a progress bar on stderr when it is a terminal (unless quiet). */
infl_ctx *infl_cli_context(int quiet, int threads);
void infl_cli_progress_done(void);
/* monotonic wall clock, seconds */
double infl_cli_now(void);
/* Report a library failure: "inflatable CMD: <status>: <message>" on stderr; returns INFL_CLI_ERROR. */
int infl_cli_fail(const char *cmd, infl_ctx *ctx, infl_status status);
/* Report bad usage and return INFL_CLI_USAGE. */
int infl_cli_usage_error(const char *cmd, const char *fmt, ...);
/* Option helpers: return 1 if argv[*i] is `name` and a value follows (advances *i). */
int infl_cli_opt(int argc, char **argv, int *i, const char *name, const char **value);
int infl_cli_is_help(const char *arg);
/* Parse numbers (locale-independent); 0 on failure. */
int infl_cli_parse_double(const char *s, double *out);
int infl_cli_parse_int(const char *s, int *out);

/* Minimal JSON writer to a FILE (locale-independent numbers). */
typedef struct infl_cli_json {
    FILE *out;
    int depth;
    int first[32];
} infl_cli_json;
void infl_cli_json_begin(infl_cli_json *j, FILE *out);
void infl_cli_json_end(infl_cli_json *j);
void infl_cli_json_number(infl_cli_json *j, const char *key, double v);
void infl_cli_json_int(infl_cli_json *j, const char *key, long long v);
void infl_cli_json_string(infl_cli_json *j, const char *key, const char *v);
void infl_cli_json_bool(infl_cli_json *j, const char *key, int v);
void infl_cli_json_array(infl_cli_json *j, const char *key, const double *v, int n);
void infl_cli_json_object_begin(infl_cli_json *j, const char *key);
void infl_cli_json_object_end(infl_cli_json *j);
#endif
