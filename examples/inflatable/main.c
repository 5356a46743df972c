/* inflatable — the command-line tool. `inflatable COMMAND --help` for each command. */
#include "cli.h"
#include <string.h>

static const infl_cli_command infl_cli_commands[] = {
    {"demo", "the full flow on the built-in target and database", infl_cmd_demo},
    {"design", "target surface to fabrication files", infl_cmd_design},
    {"homogenize", "homogenized properties of one unit cell", infl_cmd_homogenize},
    {"database", "sample a pattern family into a material database", infl_cmd_database},
    {"simulate", "inflate a sheet", infl_cmd_simulate},
    {"mesh", "quality mesh of a sheet conforming to its curves and holes", infl_cmd_mesh},
    {"gcode", "curves to a laser welding program", infl_cmd_gcode},
};

static void infl_cli_print_usage(FILE *out) {
    size_t k;
    fprintf(out, "usage: inflatable COMMAND [options]   (inflatable %s)\n\ncommands:\n", infl_version_string());
    for (k = 0; k < sizeof infl_cli_commands / sizeof infl_cli_commands[0]; k++)
        fprintf(out, "  %-11s %s\n", infl_cli_commands[k].name, infl_cli_commands[k].summary);
    fprintf(out, "\n'inflatable COMMAND --help' describes a command's options.\n");
}

int main(int argc, char **argv) {
    size_t k;
    if (argc < 2) {
        infl_cli_print_usage(stderr);
        return INFL_CLI_USAGE;
    }
    if (infl_cli_is_help(argv[1]) || strcmp(argv[1], "help") == 0) {
        infl_cli_print_usage(stdout);
        return INFL_CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("inflatable %s\n", infl_version_string());
        return INFL_CLI_OK;
    }
    for (k = 0; k < sizeof infl_cli_commands / sizeof infl_cli_commands[0]; k++)
        if (strcmp(argv[1], infl_cli_commands[k].name) == 0) return infl_cli_commands[k].run(argc - 1, argv + 1);
    fprintf(stderr, "inflatable: unknown command '%s'\n\n", argv[1]);
    infl_cli_print_usage(stderr);
    return INFL_CLI_USAGE;
}
