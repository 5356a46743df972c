/* The command-line tool: progress bar, errors, options, JSON output. */
#include "cli.h"
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct infl_cli_bar {
    int active;
    char stage[64];
    int last_permille;
} infl_cli_bar;

static infl_cli_bar infl_cli_bar_state; /* the tool's own state; the library has none */

static int infl_cli_draw_progress(void *user, const char *stage, double fraction) {
    infl_cli_bar *bar = (infl_cli_bar *)user;
    int permille = (int)(fraction * 1000.0 + 0.5), filled, k;
    if (strcmp(stage, bar->stage) != 0) {
        if (bar->active) fputc('\n', stderr);
        snprintf(bar->stage, sizeof bar->stage, "%s", stage);
        bar->last_permille = -1;
    }
    if (permille == bar->last_permille) return 0;
    bar->last_permille = permille;
    bar->active = 1;
    filled = permille * 30 / 1000;
    fprintf(stderr, "\r%-14.14s [", stage);
    for (k = 0; k < 30; k++) fputc(k < filled ? '#' : '.', stderr);
    fprintf(stderr, "] %3d%%", permille / 10);
    fflush(stderr);
    return 0;
}

infl_ctx *infl_cli_context(int quiet, int threads) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = threads;
    if (!quiet && isatty(2)) {
        cfg.progress = infl_cli_draw_progress;
        cfg.progress_user = &infl_cli_bar_state;
    }
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) {
        fprintf(stderr, "inflatable: cannot create a context\n");
        return NULL;
    }
    return ctx;
}

void infl_cli_progress_done(void) {
    if (infl_cli_bar_state.active) fputc('\n', stderr);
    infl_cli_bar_state.active = 0;
    infl_cli_bar_state.stage[0] = 0;
}

int infl_cli_fail(const char *cmd, infl_ctx *ctx, infl_status status) {
    const char *msg = ctx ? infl_ctx_message(ctx) : "";
    infl_cli_progress_done();
    fprintf(stderr, "inflatable %s: %s%s%s\n", cmd, infl_status_string(status), msg[0] ? ": " : "", msg);
    return INFL_CLI_ERROR;
}

int infl_cli_usage_error(const char *cmd, const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "inflatable %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see 'inflatable %s --help')\n", cmd);
    return INFL_CLI_USAGE;
}

int infl_cli_opt(int argc, char **argv, int *i, const char *name, const char **value) {
    size_t n = strlen(name);
    if (strncmp(argv[*i], name, n) == 0 && argv[*i][n] == '=') {
        *value = argv[*i] + n + 1;
        return 1;
    }
    if (strcmp(argv[*i], name) != 0) return 0;
    if (*i + 1 >= argc) return 0;
    *value = argv[++*i];
    return 1;
}

int infl_cli_is_help(const char *arg) { return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0; }

int infl_cli_parse_double(const char *s, double *out) {
    size_t n;
    if (!s || !*s) return 0;
    n = infl_parse_double(s, out);
    return n > 0 && s[n] == 0 && *out == *out;
}

int infl_cli_parse_int(const char *s, int *out) {
    char *end;
    long v;
    if (!s || !*s) return 0;
    v = strtol(s, &end, 10);
    if (*end || v < -2147483647L || v > 2147483647L) return 0;
    *out = (int)v;
    return 1;
}

static void infl_cli_json_key(infl_cli_json *j, const char *key) {
    if (!j->first[j->depth]) fputc(',', j->out);
    j->first[j->depth] = 0;
    if (key) fprintf(j->out, "\"%s\":", key);
}

static void infl_cli_json_write_number(FILE *out, double v) {
    char buf[64];
    if (v != v || v > 1.7976931348623157e308 || v < -1.7976931348623157e308) { fputs("null", out); return; }
    infl_format_double(buf, sizeof buf, v);
    fputs(buf, out);
}

void infl_cli_json_begin(infl_cli_json *j, FILE *out) {
    memset(j, 0, sizeof *j);
    j->out = out;
    j->first[0] = 1;
    fputc('{', out);
}
void infl_cli_json_end(infl_cli_json *j) { fputs("}\n", j->out); }
void infl_cli_json_number(infl_cli_json *j, const char *key, double v) {
    infl_cli_json_key(j, key);
    infl_cli_json_write_number(j->out, v);
}
void infl_cli_json_int(infl_cli_json *j, const char *key, long long v) {
    infl_cli_json_key(j, key);
    fprintf(j->out, "%lld", v);
}
void infl_cli_json_string(infl_cli_json *j, const char *key, const char *v) {
    infl_cli_json_key(j, key);
    fputc('"', j->out);
    for (; *v; v++) {
        if (*v == '"' || *v == '\\') fprintf(j->out, "\\%c", *v);
        else if ((unsigned char)*v < 0x20) fprintf(j->out, "\\u%04x", (unsigned)(unsigned char)*v);
        else fputc(*v, j->out);
    }
    fputc('"', j->out);
}
void infl_cli_json_bool(infl_cli_json *j, const char *key, int v) {
    infl_cli_json_key(j, key);
    fputs(v ? "true" : "false", j->out);
}
void infl_cli_json_array(infl_cli_json *j, const char *key, const double *v, int n) {
    int k;
    infl_cli_json_key(j, key);
    fputc('[', j->out);
    for (k = 0; k < n; k++) {
        if (k) fputc(',', j->out);
        infl_cli_json_write_number(j->out, v[k]);
    }
    fputc(']', j->out);
}
void infl_cli_json_object_begin(infl_cli_json *j, const char *key) {
    infl_cli_json_key(j, key);
    fputc('{', j->out);
    if (j->depth < 31) j->depth++;
    j->first[j->depth] = 1;
}
void infl_cli_json_object_end(infl_cli_json *j) {
    fputc('}', j->out);
    if (j->depth > 0) j->depth--;
}

double infl_cli_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
