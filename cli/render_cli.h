/* render_cli.h: private to raylab render and raylab forward (cli/cmd_render*.c,
 * cli/cmd_forward.c): their shared options and setup.
 *
 *   cli_render_parse(argc, argv, &a, help)   options; -1 after --help, 2 on
 *                                            a bad one (message printed)
 *   cli_render_open(a, &s, &rs)              load the scene; povgen's camera
 *                                            at the chosen size, the extent,
 *                                            rl_render_prepare; false (message
 *                                            printed, nothing to free) on error
 *   cli_render_write_png(path, rgb, w, h, bits)  linear PNG, atomically
 *   cli_render_tree(rs, "X,Y", o, json)      print one pixel's ray tree
 */
#ifndef RL_RENDER_CLI_H
#define RL_RENDER_CLI_H

#include <stdbool.h>

#include "rl_render.h"

typedef struct rargs {
    const char *scene, *out, *tree;
    int w, h, threads, bits;
    bool quiet, json;
    long rays;
    unsigned long long seed;
    rl_render_opts ro;
} rargs;

int cli_render_parse(int argc, char **argv, rargs *a, const char *help);
bool cli_render_open(rargs *a, rl_scene **s, rl_render_scene *rs);
int cli_render_write_png(const char *path, const float *rgb, int w, int h, int bits);
int cli_render_tree(const rl_render_scene *rs, const char *at, const rl_render_opts *o, bool json);

#endif
