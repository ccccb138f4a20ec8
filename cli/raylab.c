/* raylab: one CLI, subcommands in a table.  Each subcommand parses its own
 * options and answers --help. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"rays", rl_cmd_rays, "trace rays from standard input against a scene"},
    {"intersect", rl_cmd_intersect, "trace one ray, optionally with its reflected and refracted rays"},
    {"check", rl_cmd_check, "evaluate the scenes' expect entries"},
    {"povgen", rl_cmd_povgen, "write the scene as POV-Ray SDL, one pass at a time"},
    {"compare", rl_cmd_compare, "compare POV-Ray's outputs with the solver's predictions"},
    {"effect", rl_cmd_effect, "shadows and mirror images of a scene's effect blocks (planes)"},
    {"render", rl_cmd_render, "draw the scene by backward ray tracing (or one pixel's ray tree)"},
    {"forward", rl_cmd_forward, "trace rays from the lights: a light map seen from the camera"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: raylab COMMAND [ARGS]   (raylab COMMAND --help for each)\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    if (cli_is_help(argv[1])) {
        usage(stdout);
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "raylab: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CLI_EXIT_USAGE;
}
