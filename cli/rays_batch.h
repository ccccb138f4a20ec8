/* rays_batch.h: the read-trace-print loop of `raylab rays`, over OpenMP
 * threads with the output in input order (cli/rays_batch.c).
 *
 *   rays_batch_run(s, opts, all, print, out, &st, &rays)
 *       reads rays from standard input (rl_ray_parse_line) until its end,
 *       writes print()'s line for each to out in input order, the same
 *       bytes for every thread count (OMP_NUM_THREADS), and adds the solver
 *       counts to st and the number of rays to *rays.  Input is taken as it
 *       arrives (read(2) on descriptor 0): whatever complete lines a read
 *       returns are one batch, answered and flushed before the next read,
 *       so a program that writes one ray and waits for its line is served
 *       as before.  Memory stays bounded by the batch cap.  On a bad line
 *       the lines before it are answered, the error goes to stderr as
 *       `<stdin>:LINE:COL: why`, and CLI_EXIT_USAGE is returned; else
 *       CLI_EXIT_OK.
 */
#ifndef RAYS_BATCH_H
#define RAYS_BATCH_H

#include <stdbool.h>
#include <stdio.h>

#include "rl_scene.h"
#include "rl_trace.h"

typedef void rays_print_fn(FILE *out, const rl_scene *s, rl_ray r, const rl_trace_opts *o, bool all,
                           rl_trace_stats *st);

int rays_batch_run(const rl_scene *s, const rl_trace_opts *o, bool all, rays_print_fn *print, FILE *out,
                   rl_trace_stats *st, long *rays);

#endif
