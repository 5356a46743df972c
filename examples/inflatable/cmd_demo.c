/* inflatable demo — not built yet: the issue that delivers it replaces this file. */
#include "cli.h"

int infl_cmd_demo(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "inflatable demo: not available in this version yet (see README, Status)\n");
    return INFL_CLI_ERROR;
}
