/* lines.c: the line reader and array growth (rl_lines.h). */
#include "rl_lines.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

rl_status rl_read_lines(const char *path, rl_line_fn *fn, void *ctx, rl_diag *diag)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        rl_diag_set(diag, 0, 0, "%s: cannot open (%s)", path, strerror(errno));
        return RL_EIO;
    }
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0;
    rl_status st = RL_OK;
    while (st == RL_OK && getline(&line, &cap, f) > 0)
        st = fn(ctx, line, ++lineno, diag);
    if (st == RL_OK && ferror(f)) {
        rl_diag_set(diag, lineno, 0, "%s: read error", path);
        st = RL_EIO;
    }
    free(line);
    fclose(f);
    return st;
}

bool rl_grow(void **arr, int *cap, int need, size_t size)
{
    if (need <= *cap)
        return true;
    int nc = *cap ? *cap * 2 : 16;
    while (nc < need)
        nc *= 2;
    void *q = realloc(*arr, (size_t)nc * size);
    if (!q)
        return false;
    *arr = q;
    *cap = nc;
    return true;
}
