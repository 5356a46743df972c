/* Shared by the command-line tests of `simulate` and `design`: the built tool's path
   (BUILD/inflatable, next to the test's BUILD/tests/cli/ directory), running one of its
   commands through system(), and reading a file whole. */
#ifndef INFL_TEST_CLI_TOOL_H
#define INFL_TEST_CLI_TOOL_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static char cli_tool[1024] = "build/inflatable";

static inline void cli_tool_locate(const char *argv0) {
    const char *p = strstr(argv0, "/tests/cli/");
    if (p) snprintf(cli_tool, sizeof cli_tool, "%.*s/inflatable", (int)(p - argv0), argv0);
}

/* `inflatable COMMAND ARGS`, stdout to outfile (NULL: discarded), stderr discarded; the exit
   status, -1 if it did not exit */
static inline int cli_tool_run(const char *command, const char *args, const char *outfile) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s %s %s >%s 2>/dev/null", cli_tool, command, args, outfile ? outfile : "/dev/null");
    int rc = system(cmd);
    if (rc == -1 || !WIFEXITED(rc)) return -1;
    return WEXITSTATUS(rc);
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
#endif
