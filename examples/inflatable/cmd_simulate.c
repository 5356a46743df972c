/* inflatable simulate — not built yet: the issue that delivers it replaces this file. */
#include "cli.h"

int infl_cmd_simulate(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "inflatable simulate: not available in this version yet (see README, Status)\n");
    return INFL_CLI_ERROR;
}
