/* cli.h: shared pieces of the raylab subcommands.
 *
 * Exit codes, for every subcommand: 0 success, 1 a check failed (check,
 * compare: see their help), 2 bad usage or bad input (scene errors print
 * `file:line:col: message`).
 *
 *   cli_load_scene(path, &scene)     load or print the diagnostic; false on error
 *   cli_solve_option(argc, argv, &i, &opts, &ok)  consume --method, --dt,
 *       --eps, --starts at argv[i]; true if argv[i] was one of them
 *   cli_print_hit(out, scene, hit)   `OBJECT t x y z nx ny nz`, %.17g; at a
 *       singular point without a normal `OBJECT t x y z undefined undefined
 *       undefined` (the same number of fields, never 0 0 0 or nan)
 *   cli_print_spans(out, scene, spans)  ` undecided OBJECT t0 t1` per span
 *   cli_warn_undecided(prog, st)     one warning on stderr when any span was
 *       reported (st->undecided > 0)
 */
#ifndef RL_CLI_H
#define RL_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "rl_scene.h"
#include "rl_trace.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAIL 1
#define CLI_EXIT_USAGE 2

bool cli_load_scene(const char *path, rl_scene **out);
bool cli_solve_option(int argc, char **argv, int *i, rl_solve_opts *o, bool *ok);
bool cli_parse_double(const char *s, double *v);
void cli_print_hit(FILE *out, const rl_scene *s, const rl_hit *h);
void cli_print_spans(FILE *out, const rl_scene *s, const rl_spans *sp);
void cli_warn_undecided(const char *prog, const rl_trace_stats *st);
void cli_print_stats(FILE *out, const rl_trace_stats *st, long rays);
bool cli_is_help(const char *arg);

int rl_cmd_rays(int argc, char **argv);
int rl_cmd_intersect(int argc, char **argv);
int rl_cmd_check(int argc, char **argv);
int rl_cmd_povgen(int argc, char **argv);
int rl_cmd_compare(int argc, char **argv);
int rl_cmd_effect(int argc, char **argv);
int rl_cmd_render(int argc, char **argv);   /* cmd_render.c */
int rl_cmd_forward(int argc, char **argv);  /* cmd_forward.c */

#endif
