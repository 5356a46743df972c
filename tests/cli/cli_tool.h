/* Shared by the command-line tests of `simulate`, `design` and `homogenize`: the built
   tool's path (BUILD/inflatable, next to the test's BUILD/tests/cli/ directory), running
   one of its commands through system(), reading a file whole, a number of a JSON text. */
#ifndef INFL_TEST_CLI_TOOL_H
#define INFL_TEST_CLI_TOOL_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static char cli_tool[1024] = "build/inflatable";

static inline void cli_tool_locate(const char *argv0) {
    const char *p = strstr(argv0, "/tests/cli/");
    if (p) snprintf(cli_tool, sizeof cli_tool, "%.*s/inflatable", (int)(p - argv0), argv0);
}

/* `inflatable COMMAND ARGS`, stdout to outfile and stderr to errfile (NULL: discarded); the
   exit status, -1 if it did not exit */
static inline int cli_tool_run_err(const char *command, const char *args, const char *outfile, const char *errfile) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s %s %s >%s 2>%s", cli_tool, command, args, outfile ? outfile : "/dev/null",
             errfile ? errfile : "/dev/null");
    int rc = system(cmd);
    if (rc == -1 || !WIFEXITED(rc)) return -1;
    return WEXITSTATUS(rc);
}

static inline int cli_tool_run(const char *command, const char *args, const char *outfile) {
    return cli_tool_run_err(command, args, outfile, NULL);
}

/* the file's bytes, NUL-terminated (free()), NULL if it cannot be read */
static inline char *cli_slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    if (s) s[n] = 0;
    fclose(f);
    return s;
}
/* the number after "key": in a JSON text, element `index` of an array value (0 for a plain
   number); NAN if absent */
static inline double cli_json_number(const char *text, const char *key, int index) {
    char pat[64];
    double v = NAN;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(text, pat);
    if (!p) return NAN;
    p += strlen(pat);
    while (*p == '[') p++;
    for (int k = 0; k < index; k++) {
        while (*p && *p != ',') p++;
        if (*p) p++;
        while (*p == '[') p++;
    }
    if (!infl_parse_double(p, &v)) return NAN;
    return v;
}
#endif
