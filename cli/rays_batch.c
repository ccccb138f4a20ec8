/* rays_batch.c: `raylab rays` over threads (contract in rays_batch.h).
 *
 * A batch is parsed in parallel, cut at its first bad line, traced in
 * chunks of CHUNK rays (dynamic schedule: rays differ in cost by orders of
 * magnitude), each chunk printed into its own memory stream, and the
 * streams are written in order.  Each ray is computed alone, so the bytes
 * do not depend on how chunks fall to threads.
 */
#include "rays_batch.h"

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "rl_rayio.h"

#define CHUNK 64
#define MAX_LINES 16384     /* rays per batch: bounds the memory */
#define READ_MIN (1 << 16)  /* free room asked of each read */
#define BUF_START (1 << 20)

typedef struct batch {
    char **line;           /* NUL-terminated lines inside the input buffer */
    rl_ray *ray;
    int *code, *col;       /* rl_ray_parse_line's result and column */
    const char **why;
    int n;
} batch;

static void add_stats(rl_trace_stats *a, const rl_trace_stats *b)
{
    a->evals += b->evals, a->iv_evals += b->iv_evals, a->iters += b->iters, a->steps += b->steps;
    a->divisions += b->divisions, a->starts += b->starts, a->rejected += b->rejected;
    a->unresolved += b->unresolved, a->undecided += b->undecided;
}

typedef struct run {
    const rl_scene *s;
    const rl_trace_opts *o;
    bool all;
    rays_print_fn *print;
    FILE *out;
    rl_trace_stats *st;
    long *rays, lineno;
} run;

/* Trace rays [0, n) of b (rays only: blanks and comments have code 0). */
static bool trace_batch(run *u, const batch *b, int n)
{
    int nchunks = (n + CHUNK - 1) / CHUNK;
    char **text = calloc((size_t)nchunks + 1, sizeof *text);
    size_t *len = calloc((size_t)nchunks + 1, sizeof *len);
    rl_trace_stats *cst = calloc((size_t)nchunks + 1, sizeof *cst);
    bool ok = text && len && cst;
#pragma omp parallel for schedule(dynamic, 1) if (ok && nchunks > 1)
    for (int c = 0; c < (ok ? nchunks : 0); c++) {
        FILE *m = open_memstream(&text[c], &len[c]);
        if (!m)
            continue;
        for (int i = c * CHUNK; i < n && i < (c + 1) * CHUNK; i++)
            if (b->code[i] > 0)
                u->print(m, u->s, b->ray[i], u->o, u->all, &cst[c]);
        fclose(m);
    }
    for (int c = 0; ok && c < nchunks; c++) {
        ok = text[c] != NULL;
        if (ok)
            fwrite(text[c], 1, len[c], u->out);
        add_stats(u->st, &cst[c]);
    }
    for (int i = 0; i < n; i++)
        *u->rays += b->code[i] > 0;
    for (int c = 0; text && c < nchunks; c++)
        free(text[c]);
    free(text);
    free(len);
    free(cst);
    return ok;
}

/* Parse and answer the batch; false on a bad line (reported). */
static bool run_batch(run *u, batch *b)
{
#pragma omp parallel for schedule(static) if (b->n > 4 * CHUNK)
    for (int i = 0; i < b->n; i++)
        b->code[i] = rl_ray_parse_line(b->line[i], &b->ray[i], &b->col[i], &b->why[i]);
    int n = 0;
    while (n < b->n && b->code[n] >= 0)
        n++;
    bool ok = trace_batch(u, b, n);
    if (fflush(u->out) != 0 || ferror(u->out))
        return false;   /* a write error: the caller reports it (or not: a closed pipe) */
    if (!ok) {
        fprintf(stderr, "raylab rays: out of memory\n");
        return false;
    }
    if (n < b->n) {
        fprintf(stderr, "<stdin>:%ld:%d: %s\n", u->lineno + n + 1, b->col[n], b->why[n]);
        return false;
    }
    u->lineno += b->n;
    return true;
}

/* Cut the complete lines of buf[0, len) into b (at most MAX_LINES); the
 * unterminated rest too when at_eof.  Returns the bytes consumed. */
static size_t split_lines(char *buf, size_t len, bool at_eof, batch *b)
{
    size_t p = 0;
    b->n = 0;
    while (p < len && b->n < MAX_LINES) {
        char *nl = memchr(buf + p, '\n', len - p);
        if (!nl && !at_eof)
            break;
        size_t e = nl ? (size_t)(nl - buf) : len;
        buf[e] = 0;  /* the buffer keeps one spare byte for this */
        b->line[b->n++] = buf + p;
        p = e + 1 > len ? len : e + 1;
    }
    return p;
}

static bool batch_alloc(batch *b)
{
    b->line = malloc(MAX_LINES * sizeof *b->line);
    b->ray = malloc(MAX_LINES * sizeof *b->ray);
    b->code = malloc(MAX_LINES * sizeof *b->code);
    b->col = malloc(MAX_LINES * sizeof *b->col);
    b->why = malloc(MAX_LINES * sizeof *b->why);
    return b->line && b->ray && b->code && b->col && b->why;
}

static void batch_free(batch *b)
{
    free(b->line), free(b->ray), free(b->code), free(b->col), free(b->why);
}

/* One blocking read, then more while input is waiting (a pipe hands over
 * 64 KiB a read: bulk input should still make big batches).  The first
 * read's result: 0 at the end of input. */
static ssize_t read_more(char *buf, size_t *len, size_t cap)
{
    ssize_t k = read(0, buf + *len, cap - *len);
    if (k <= 0)
        return k;
    *len += (size_t)k;
    struct pollfd p = {0, POLLIN, 0};
    while (*len + 4096 < cap && poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) {
        ssize_t m = read(0, buf + *len, cap - *len);
        if (m <= 0)
            break;  /* the end (or an error) is met again by the next blocking read */
        *len += (size_t)m;
    }
    return k;
}

int rays_batch_run(const rl_scene *s, const rl_trace_opts *o, bool all, rays_print_fn *print, FILE *out,
                   rl_trace_stats *st, long *rays)
{
    run u = {s, o, all, print, out, st, rays, 0};
    batch b = {0};
    size_t cap = BUF_START, len = 0;
    char *buf = malloc(cap + 1);
    bool ok = buf && batch_alloc(&b), eof = false;
    while (ok && !eof) {
        if (cap - len < READ_MIN) {
            char *nb = realloc(buf, 2 * cap + 1);  /* a line longer than the buffer */
            if (!(ok = nb != NULL))
                break;
            buf = nb, cap *= 2;
        }
        ssize_t k = read_more(buf, &len, cap);
        if (k < 0 && errno == EINTR)
            continue;
        eof = k <= 0;
        for (;;) {  /* every complete line read so far, MAX_LINES at a time */
            size_t used = split_lines(buf, len, eof, &b);
            if (b.n == 0)
                break;
            ok = run_batch(&u, &b);
            memmove(buf, buf + used, len - used);
            len -= used;
            if (!ok)
                break;
        }
    }
    free(buf);
    batch_free(&b);
    return ok ? CLI_EXIT_OK : CLI_EXIT_USAGE;
}
