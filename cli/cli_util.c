#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "rl_method.h"

bool cli_is_help(const char *a)
{
    return !strcmp(a, "--help") || !strcmp(a, "-h");
}

bool cli_load_scene(const char *path, rl_scene **out)
{
    rl_diag d = {0};
    rl_status st = rl_scene_load(path, out, &d);
    if (st == RL_OK)
        return true;
    if (d.line > 0)
        fprintf(stderr, "%s:%d:%d: %s\n", path, d.line, d.col, d.set ? d.msg : rl_status_str(st));
    else
        fprintf(stderr, "%s: %s\n", path, d.set ? d.msg : rl_status_str(st));
    return false;
}

bool cli_parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == 0 && errno != ERANGE;
}

bool cli_solve_option(int argc, char **argv, int *i, rl_solve_opts *o, bool *ok)
{
    const char *a = argv[*i];
    bool has_arg = *i + 1 < argc;
    *ok = true;
    if (!strcmp(a, "--method")) {
        if (!has_arg)
            goto missing;
        const char *m = argv[++*i];
        o->method = rl_method_find(m);
        if (!o->method) {
            char names[128];
            fprintf(stderr, "raylab: unknown method '%s' (%s)\n", m, rl_method_names(names, sizeof names));
            *ok = false;
        }
        return true;
    }
    if (!strcmp(a, "--dt") || !strcmp(a, "--eps")) {
        if (!has_arg)
            goto missing;
        double v;
        if (!cli_parse_double(argv[++*i], &v) || !(v > 0)) {
            fprintf(stderr, "raylab: %s needs a positive number\n", a);
            *ok = false;
        } else if (a[2] == 'd')
            o->dt = v;
        else
            o->eps = v;
        return true;
    }
    if (!strcmp(a, "--accel")) {  /* as a scene's `accel on|off`: for benchmarks */
        if (!has_arg)
            goto missing;
        const char *w = argv[++*i];
        o->accel = !strcmp(w, "on") ? 1 : !strcmp(w, "off") ? -1 : 0;
        if (!o->accel) {
            fprintf(stderr, "raylab: --accel is on or off\n");
            *ok = false;
        }
        return true;
    }
    if (!strcmp(a, "--stop")) {
        if (!has_arg)
            goto missing;
        const char *w = argv[++*i];
        int k = rl_stop_find(w, strlen(w));
        o->stop = k > 0 ? (rl_stop)k : RL_STOP_DEFAULT;
        if (k < 0) {
            fprintf(stderr, "raylab: --stop is delta, residual or both\n");
            *ok = false;
        }
        return true;
    }
    if (!strcmp(a, "--starts")) {
        if (!has_arg)
            goto missing;
        int nu = 0, nv = 0;
        char extra;
        const char *s = argv[++*i];
        int n = sscanf(s, "%dx%d%c", &nu, &nv, &extra);
        if (n == 1)
            nv = nu;
        if ((n != 1 && n != 2) || nu < 1 || nv < 1) {
            fprintf(stderr, "raylab: --starts takes N or NUxNV\n");
            *ok = false;
        } else if (nu > RL_MAX_STARTS_1D || nv > RL_MAX_STARTS_1D || (long)nu * nv > RL_MAX_STARTS) {
            /* the scene format's cap (rl_scene.h): every start is a Newton run per ray */
            fprintf(stderr, "raylab: --starts %dx%d: at most %d each and %d in all (work per ray)\n", nu, nv,
                    RL_MAX_STARTS_1D, RL_MAX_STARTS);
            *ok = false;
        }
        o->nu = nu, o->nv = nv;
        return true;
    }
    return false;
missing:
    fprintf(stderr, "raylab: %s needs a value\n", a);
    *ok = false;
    return true;
}

void cli_print_hit(FILE *out, const rl_scene *s, const rl_hit *h)
{
    if (h->flags & RL_HIT_NORMAL_UNDEFINED)
        fprintf(out, "%s %.17g %.17g %.17g %.17g undefined undefined undefined", s->objects[h->obj].name, h->t,
                h->p.x, h->p.y, h->p.z);
    else  /* one call: the line format costs most of a ray's time */
        fprintf(out, "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g", s->objects[h->obj].name, h->t, h->p.x, h->p.y,
                h->p.z, h->n.x, h->n.y, h->n.z);
}

void cli_print_spans(FILE *out, const rl_scene *s, const rl_spans *sp)
{
    for (int i = 0; i < sp->n; i++)
        fprintf(out, " undecided %s %.17g %.17g", s->objects[sp->s[i].obj].name, sp->s[i].t0, sp->s[i].t1);
}

void cli_warn_undecided(const char *prog, const rl_trace_stats *st)
{
    if (st->undecided > 0)
        fprintf(stderr, "%s: warning: %ld undecided span%s (a pole, a discontinuity, the limit of precision "
                "or a work cap): no hit is reported there, see the `undecided` groups\n",
                prog, st->undecided, st->undecided == 1 ? "" : "s");
}

void cli_print_stats(FILE *out, const rl_trace_stats *st, long rays)
{
    fprintf(out, "stats: rays %ld evals %ld iv_evals %ld iters %ld steps %ld divisions %ld starts %ld rejected %ld "
            "unresolved %ld undecided %ld\n",
            rays, st->evals, st->iv_evals, st->iters, st->steps, st->divisions, st->starts, st->rejected,
            st->unresolved, st->undecided);
}
