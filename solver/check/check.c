/* Quantities for `expect` entries: each is computed from the same solver
 * calls the CLI makes, so a PASS here is a statement about `raylab rays`. */
#include "rl_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rl_optics.h"
#include "rl_quadric.h"
#include "rl_trace.h"

typedef struct ctx {
    const rl_scene *s;
    const rl_expect *e;
    rl_ray ray;
    rl_trace_opts opts;
    int only;             /* object index or -1 */
    rl_check_result *r;
} ctx;

static bool fail(ctx *c, const char *msg)
{
    snprintf(c->r->message, sizeof c->r->message, "%s", msg);
    return false;
}

static void set1(ctx *c, double v)
{
    c->r->nvalues = 1;
    c->r->value[0] = v;
}

static void set3(ctx *c, rl_vec3 v)
{
    c->r->nvalues = 3;
    c->r->value[0] = v.x, c->r->value[1] = v.y, c->r->value[2] = v.z;
}

/* Valid hits in order, restricted to `only` when set. */
static int hits_of(ctx *c, rl_hit *h, int max, rl_trace_stats *st)
{
    if (c->only < 0)
        return rl_scene_all_hits(c->s, c->ray, &c->opts, h, max, st);
    rl_hit buf[RL_MAX_HITS];
    rl_trace_opts all = c->opts;
    all.first_only = max > 1 ? false : all.first_only;
    int n = rl_object_line_hits(c->s, c->only, c->ray, &all, buf, RL_MAX_HITS, st), m = 0;
    for (int i = 0; i < n && m < max; i++)
        if (!(buf[i].flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE | RL_HIT_UNRESOLVED)))
            h[m++] = buf[i];
    return m;
}

static bool first_hit(ctx *c, rl_hit *h, rl_trace_stats *st)
{
    if (c->only < 0)
        return rl_scene_first_hit(c->s, c->ray, &c->opts, h, st);
    return hits_of(c, h, 1, st) == 1;
}

/* The object a line quantity is about: `on`, else the first hit's, else the
 * only object. */
static int subject(ctx *c)
{
    if (c->only >= 0)
        return c->only;
    rl_hit h;
    if (rl_scene_first_hit(c->s, c->ray, &c->opts, &h, NULL))
        return h.obj;
    return c->s->nobjects == 1 ? 0 : -1;
}

static double rel_index(ctx *c, const rl_hit *h)
{
    double n1 = c->e->opts.n1 > 0 ? c->e->opts.n1 : c->s->defaults.n1;
    double n2 = c->e->opts.n2 > 0 ? c->e->opts.n2 : c->s->defaults.n2;
    if (n1 > 0 && n2 > 0)
        return n1 / n2;
    const rl_object *o = &c->s->objects[h->obj];
    double ior = o->material >= 0 ? c->s->materials[o->material].ior : 0;
    if (ior <= 0)
        return NAN;
    return rl_v3_dot(c->ray.v, h->N) < 0 ? 1 / ior : ior;
}

static bool eval(ctx *c)
{
    const char *q = c->e->quantity;
    int k = c->e->index;
    rl_trace_stats st = {0};
    if (!strcmp(q, "a") || !strcmp(q, "b") || !strcmp(q, "c") || !strcmp(q, "d") || !strcmp(q, "t1") ||
        !strcmp(q, "t2")) {
        int j = subject(c);
        if (j < 0 || c->s->objects[j].kind != RL_SURF_QUADRIC)
            return fail(c, "a, b, c, d, t1, t2 are defined for quadrics (use `on OBJECT`)");
        double a, b, cc, t[2], err[2];
        bool tangent;
        rl_quadric_line(&c->s->objects[j].quad, c->ray, &a, &b, &cc);
        if (q[0] == 't') {
            int n = rl_quadric_roots(&c->s->objects[j].quad, c->ray, t, err, &tangent);
            int want = q[1] - '1';
            if (n == 1 && tangent)
                t[1] = t[0], n = 2;
            if (want >= n)
                return fail(c, "the line has fewer roots");
            set1(c, t[want]);
        } else {
            set1(c, q[0] == 'a' ? a : q[0] == 'b' ? b : q[0] == 'c' ? cc : b * b - a * cc);
        }
        return true;
    }
    if (!strcmp(q, "root") || !strcmp(q, "root_u") || !strcmp(q, "root_v") || !strcmp(q, "nroots")) {
        int j = subject(c);
        if (j < 0)
            return fail(c, "no object to take roots of (use `on OBJECT`)");
        rl_hit buf[RL_MAX_HITS];
        rl_trace_opts o = c->opts;
        o.first_only = false;
        int n = rl_object_line_hits(c->s, j, c->ray, &o, buf, RL_MAX_HITS, &st), m = 0;
        for (int i = 0; i < n; i++)
            if (!(buf[i].flags & (RL_HIT_BEHIND | RL_HIT_UNRESOLVED)))
                buf[m++] = buf[i];
        if (!strcmp(q, "nroots")) {
            set1(c, m);
            return true;
        }
        if (k < 1)
            return fail(c, "root needs an index, e.g. root[1]");
        if (k > m)
            return fail(c, "fewer roots on the ray");
        const rl_hit *h = &buf[k - 1];
        set1(c, q[4] == 0 ? h->t : q[5] == 'u' ? h->u : h->v);
        return true;
    }
    if (!strcmp(q, "nhits") || !strcmp(q, "miss")) {
        rl_hit buf[RL_MAX_HITS];
        int n = hits_of(c, buf, RL_MAX_HITS, &st);
        set1(c, q[0] == 'n' ? n : n == 0);
        return true;
    }
    rl_hit h;
    if (k > 1) {
        rl_hit buf[RL_MAX_HITS];
        int n = hits_of(c, buf, RL_MAX_HITS, &st);
        if (k > n)
            return fail(c, "fewer hits on the ray");
        h = buf[k - 1];
    } else if (!first_hit(c, &h, &st)) {
        return fail(c, "the ray misses");
    }
    rl_vec3 V = c->ray.v;
    double n = rel_index(c, &h);
    if (!strcmp(q, "t"))
        set1(c, h.t);
    else if (!strcmp(q, "hit"))
        set3(c, h.p);
    else if (!strcmp(q, "normal"))
        set3(c, h.N);
    else if (!strcmp(q, "unit_normal"))
        set3(c, h.n);
    else if (!strcmp(q, "nlen"))
        set1(c, rl_v3_len(h.N));
    else if (!strcmp(q, "vdotn"))
        set1(c, rl_v3_dot(V, h.n));
    else if (!strcmp(q, "vcrossn"))
        set1(c, rl_v3_len(rl_v3_cross(V, h.n)));
    else if (!strcmp(q, "reflect"))
        set3(c, rl_reflect(V, h.N));
    else if (!strcmp(q, "disc") || !strcmp(q, "refract") || !strcmp(q, "tir")) {
        if (n != n)
            return fail(c, "no refractive index (material ior, or n1 and n2)");
        rl_vec3 R;
        bool ok = rl_refract(V, h.N, n, &R);
        if (q[0] == 'd')
            set1(c, rl_refract_disc(V, h.N, n));
        else if (q[0] == 't')
            set1(c, !ok);
        else if (!ok)
            return fail(c, "total internal reflection: no refracted ray");
        else
            set3(c, R);
    } else if (!strcmp(q, "u"))
        set1(c, h.u);
    else if (!strcmp(q, "v"))
        set1(c, h.v);
    else if (!strcmp(q, "residual"))
        set1(c, h.residual);
    else if (!strcmp(q, "steps"))
        set1(c, st.steps);
    else if (!strcmp(q, "divisions"))
        set1(c, st.divisions);
    else if (!strcmp(q, "evals"))
        set1(c, st.evals);
    else if (!strcmp(q, "iters"))
        set1(c, st.iters);
    else if (!strcmp(q, "starts"))
        set1(c, st.starts);
    else if (!strcmp(q, "rejected"))
        set1(c, st.rejected);
    else
        return fail(c, "unknown quantity");
    return true;
}

void rl_check_eval(const rl_scene *s, const rl_expect *e, rl_check_result *r)
{
    memset(r, 0, sizeof *r);
    int ri = rl_scene_find_ray(s, e->ray);
    ctx c = {s, e, {{0, 0, 0}, {0, 0, 0}}, {e->opts, 0, true}, -1, r};
    if (ri >= 0) {
        c.ray.q = s->rays[ri].q;
        c.ray.v = s->rays[ri].v;
    }
    c.only = e->object[0] ? rl_scene_find_object(s, e->object) : -1;
    bool ok = ri >= 0 && eval(&c);
    if (ri < 0)
        snprintf(r->message, sizeof r->message, "no ray '%s'", e->ray);
    bool pass = false;
    if (ok) {
        if (r->nvalues != e->nvalues) {
            snprintf(r->message, sizeof r->message, "%s has %d component(s), %d given", e->quantity, r->nvalues,
                     e->nvalues);
            ok = false;
        } else {
            double m = 0;
            for (int i = 0; i < r->nvalues; i++) {
                double d = fabs(r->value[i] - e->values[i]);
                if (e->rel)
                    d /= fabs(e->values[i]) > 0 ? fabs(e->values[i]) : 1;
                if (!(d <= m))
                    m = d;
            }
            r->error = m;
            pass = m <= e->tol;
        }
    }
    if (e->xfail)
        r->status = pass ? RL_CHECK_XPASS : RL_CHECK_XFAIL;
    else
        r->status = !ok ? RL_CHECK_ERROR : pass ? RL_CHECK_PASS : RL_CHECK_FAIL;
}

bool rl_check_failed(const rl_check_result *r)
{
    return r->status == RL_CHECK_FAIL || r->status == RL_CHECK_XPASS || r->status == RL_CHECK_ERROR;
}

const char *rl_check_status_str(rl_check_status st)
{
    static const char *const names[] = {"PASS", "FAIL", "XFAIL", "XPASS", "ERROR"};
    return names[st];
}
