/* fuzz_targets.c: see fuzz_targets.h. */
#include "fuzz_targets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_compare.h"
#include "rl_effect_eval.h"
#include "rl_expr.h"
#include "rl_rayio.h"
#include "rl_scene.h"

/* The parsers take NUL-terminated text: a copy with a NUL appended (an
 * embedded NUL then ends the text early, as it would for a file read by
 * rl_scene_load, which refuses it; here the fuzzer still sees both sides). */
static int on_text(const uint8_t *data, size_t n, void (*fn)(char *text))
{
    char *t = malloc(n + 1);
    if (t) {
        memcpy(t, data, n);
        t[n] = 0;
        fn(t);
    }
    free(t);
    return 0;
}

static void scene_text(char *t)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    rl_status st = rl_scene_parse(t, "fuzz.rl", &s, &d);
    if (st == RL_OK)
        rl_scene_free(s);
    else if (st != RL_ENOMEM && (!d.set || d.line < 1 || d.col < 1 || !d.msg[0]))
        abort();   /* every refusal is file:line:col: message */
}

int fz_scene(const uint8_t *data, size_t n)
{
    return on_text(data, n, scene_text);
}

static bool lookup_a(void *ctx, const char *name, size_t len, double *value)
{
    (void)ctx;
    if (len == 1 && name[0] == 'a') {
        *value = 2;
        return true;
    }
    return false;
}

static void expr_text(char *t)
{
    static const char *const vars[] = {"x", "y", "z"};
    rl_expr_env env = {vars, 3, lookup_a, NULL};
    rl_expr *e = NULL;
    rl_diag d = {0};
    if (rl_expr_parse(t, &env, &e, &d) == RL_OK) {
        double p[3] = {0.5, -1.25, 3}, g[3];
        rl_interval box[3] = {{-1, 1}, {-2, 0.5}, {0, 4}}, ig[3];
        (void)rl_expr_eval(e, p);
        (void)rl_expr_eval_grad(e, p, g);
        (void)rl_expr_eval_iv(e, box, ig);
        char buf[64];
        size_t need = rl_expr_print_pov(e, vars, buf, sizeof buf);
        char *big = malloc(need + 1);
        if (big && rl_expr_print_pov(e, vars, big, need + 1) != need)
            abort();   /* the length it asks for must be the length it writes */
        free(big);
        rl_expr_free(e);
    }
}

int fz_expr(const uint8_t *data, size_t n)
{
    return on_text(data, n, expr_text);
}

/* fn on each line of t, its newline replaced by a NUL. */
static void each_line(char *t, void (*fn)(const char *line))
{
    for (char *line = t, *next; line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = 0;
        fn(line);
    }
}

static void ray_line(const char *line)
{
    rl_ray r;
    int col = 0;
    const char *why = NULL;
    int k = rl_ray_parse_line(line, &r, &col, &why);
    if (k < 0 && (!why || col < 1 || (size_t)col > strlen(line) + 1))
        abort();   /* an error must say why and point into the line */
}

static void rays_text(char *t)
{
    each_line(t, ray_line);
}

int fz_rays(const uint8_t *data, size_t n)
{
    return on_text(data, n, rays_text);
}

static void probe_line(const char *line)
{
    rl_pov_hit h;
    if (rl_cmp_parse_probe_line(line, &h) && h.hit &&
        !(isfinite(h.p.x) && isfinite(h.p.y) && isfinite(h.p.z) && isfinite(h.n.x) && isfinite(h.n.y) &&
          isfinite(h.n.z)))
        abort();   /* compare would then judge NaN distances */
}

static void probes_text(char *t)
{
    each_line(t, probe_line);
}

int fz_probes(const uint8_t *data, size_t n)
{
    return on_text(data, n, probes_text);
}

static void effect_text(char *t)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    if (rl_scene_parse(t, "fuzz.rl", &s, &d) == RL_OK) {
        FILE *sink = fopen("/dev/null", "w");
        for (int k = 0; k < s->neffects; k++)
            for (int g = 0; g < rl_fx_ngamma(&s->effects[k]); g++) {
                rl_fx_run run;
                char why[256];
                if (rl_fx_run_eval(s, k, g, 0, &run, why, sizeof why) == RL_OK) {
                    if (sink)
                        (void)rl_fx_svg(sink, &run);
                    rl_fx_run_free(&run);
                }
            }
        if (sink)
            fclose(sink);
        rl_scene_free(s);
    }
}

int fz_effect(const uint8_t *data, size_t n)
{
    return on_text(data, n, effect_text);
}
