/* rl_lines.h: the one line-by-line file reader (ray lists, probe hits,
 * results files all use it), and array growth.
 *
 *   rl_read_lines(path, fn, ctx, diag)   calls fn(ctx, line, lineno, diag)
 *       for each line (with its newline, numbered from 1) until fn returns
 *       something other than RL_OK, which is then returned; RL_EIO with
 *       "PATH: cannot open" / "read error" in diag when the file fails.
 *   rl_grow(&arr, &cap, need, size)      make room for `need` elements of
 *       `size` bytes (doubling); false when out of memory (arr untouched)
 */
#ifndef RL_LINES_H
#define RL_LINES_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_status.h"

typedef rl_status rl_line_fn(void *ctx, const char *line, int lineno, rl_diag *diag);

rl_status rl_read_lines(const char *path, rl_line_fn *fn, void *ctx, rl_diag *diag);
bool rl_grow(void **arr, int *cap, int need, size_t size);

#endif
