/* Quantities for `expect` entries: each is computed from the same solver
 * calls the CLI makes, so a PASS here is a statement about `raylab rays`. */
#include "rl_check.h"

#include <assert.h>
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

/* The media of the expect over the scene's `solver { n1 n2 }`. */
static bool media_at(ctx *c, const rl_hit *h, double *n)
{
    rl_media m = c->s->media;
    if (c->e->media.n1 > 0)
        m.n1 = c->e->media.n1;
    if (c->e->media.n2 > 0)
        m.n2 = c->e->media.n2;
    double n1, n2;
    if (!rl_scene_media_at(c->s, h->obj, c->ray.v, h->N, &m, &n1, &n2))
        return false;
    *n = n1 / n2;
    return true;
}

/* ---- quantities of the quadric's line: a b c d t1 t2 ---- */

static bool q_line(ctx *c, rl_quantity q)
{
    int j = subject(c);
    if (j < 0 || c->s->objects[j].kind != RL_SURF_QUADRIC)
        return fail(c, "a, b, c, d, t1, t2 are defined for quadrics (use `on OBJECT`)");
    const rl_quadric *Q = &c->s->objects[j].quadric.Q;
    double a, b, cc, t[2], err[2];
    bool tangent;
    rl_quadric_line(Q, c->ray, &a, &b, &cc);
    if (q == RL_Q_T1 || q == RL_Q_T2) {
        int n = rl_quadric_roots(Q, c->ray, t, err, &tangent), want = q == RL_Q_T2;
        if (n == 1 && tangent)
            t[1] = t[0], n = 2;
        if (want >= n)
            return fail(c, "the line has fewer roots");
        set1(c, t[want]);
    } else {
        set1(c, q == RL_Q_A ? a : q == RL_Q_B ? b : q == RL_Q_C ? cc : b * b - a * cc);
    }
    return true;
}

/* ---- roots on the ray, bounds not applied: root root_u root_v nroots ---- */

static bool q_roots(ctx *c, rl_quantity q)
{
    int j = subject(c), k = c->e->index;
    if (j < 0)
        return fail(c, "no object to take roots of (use `on OBJECT`)");
    rl_hit buf[RL_MAX_HITS];
    rl_trace_opts o = c->opts;
    o.first_only = false;
    int n = rl_object_line_hits(c->s, j, c->ray, &o, buf, RL_MAX_HITS, NULL), m = 0;
    for (int i = 0; i < n; i++)
        if (!(buf[i].flags & (RL_HIT_BEHIND | RL_HIT_UNRESOLVED)))
            buf[m++] = buf[i];
    if (q == RL_Q_NROOTS) {
        set1(c, m);
        return true;
    }
    if (k < 1)
        return fail(c, "root needs an index, e.g. root[1]");
    if (k > m)
        return fail(c, "fewer roots on the ray");
    const rl_hit *h = &buf[k - 1];
    set1(c, q == RL_Q_ROOT ? h->t : q == RL_Q_ROOT_U ? h->u : h->v);
    return true;
}

static bool q_count(ctx *c, rl_quantity q)
{
    rl_hit buf[RL_MAX_HITS];
    int n = hits_of(c, buf, RL_MAX_HITS, NULL);
    set1(c, q == RL_Q_NHITS ? n : n == 0);
    return true;
}

/* The (k-th) valid hit, and the solver counts of its query. */
static bool the_hit(ctx *c, rl_hit *h, rl_trace_stats *st)
{
    int k = c->e->index;
    if (k > 1) {
        rl_hit buf[RL_MAX_HITS];
        int n = hits_of(c, buf, RL_MAX_HITS, st);
        if (k > n)
            return fail(c, "fewer hits on the ray");
        *h = buf[k - 1];
        return true;
    }
    if (!first_hit(c, h, st))
        return fail(c, "the ray misses");
    return true;
}

/* ---- at the hit: t hit normal unit_normal nlen vdotn vcrossn reflect u v residual ---- */

static bool q_at_hit(ctx *c, rl_quantity q)
{
    rl_hit h;
    if (!the_hit(c, &h, NULL))
        return false;
    rl_vec3 V = c->ray.v;
    switch (q) {
    case RL_Q_T: set1(c, h.t); break;
    case RL_Q_HIT: set3(c, h.p); break;
    case RL_Q_NORMAL: set3(c, h.N); break;
    case RL_Q_UNIT_NORMAL: set3(c, h.n); break;
    case RL_Q_NLEN: set1(c, rl_v3_len(h.N)); break;
    case RL_Q_VDOTN: set1(c, rl_v3_dot(V, h.n)); break;
    case RL_Q_VCROSSN: set1(c, rl_v3_len(rl_v3_cross(V, h.n))); break;
    case RL_Q_REFLECT: set3(c, rl_reflect(V, h.N)); break;
    case RL_Q_U: set1(c, h.u); break;
    case RL_Q_V: set1(c, h.v); break;
    default: set1(c, h.residual); break;
    }
    return true;
}

/* ---- refraction at the hit: disc refract tir ---- */

static bool q_refract(ctx *c, rl_quantity q)
{
    rl_hit h;
    double n;
    if (!the_hit(c, &h, NULL))
        return false;
    if (!media_at(c, &h, &n))
        return fail(c, "no refractive index (material ior, or n1 and n2)");
    rl_vec3 V = c->ray.v, R;
    bool ok = rl_refract(V, h.N, n, &R);
    if (q == RL_Q_DISC)
        set1(c, rl_refract_disc(V, h.N, n));
    else if (q == RL_Q_TIR)
        set1(c, !ok);
    else if (!ok)
        return fail(c, "total internal reflection: no refracted ray");
    else
        set3(c, R);
    return true;
}

/* ---- counts of the first-hit query ---- */

static bool q_stats(ctx *c, rl_quantity q)
{
    rl_hit h;
    rl_trace_stats st = {0};
    if (!the_hit(c, &h, &st))
        return false;
    long v = q == RL_Q_STEPS ? st.steps : q == RL_Q_DIVISIONS ? st.divisions : q == RL_Q_EVALS ? st.evals
             : q == RL_Q_ITERS ? st.iters : q == RL_Q_STARTS ? st.starts : st.rejected;
    set1(c, (double)v);
    return true;
}

typedef bool quantity_fn(ctx *c, rl_quantity q);

/* One evaluator per quantity; tests/test_scene.c checks the table is full. */
static quantity_fn *const evaluators[RL_Q_COUNT] = {
    [RL_Q_A] = q_line, [RL_Q_B] = q_line, [RL_Q_C] = q_line, [RL_Q_D] = q_line, [RL_Q_T1] = q_line,
    [RL_Q_T2] = q_line, [RL_Q_ROOT] = q_roots, [RL_Q_ROOT_U] = q_roots, [RL_Q_ROOT_V] = q_roots,
    [RL_Q_NROOTS] = q_roots, [RL_Q_NHITS] = q_count, [RL_Q_MISS] = q_count, [RL_Q_T] = q_at_hit,
    [RL_Q_HIT] = q_at_hit, [RL_Q_NORMAL] = q_at_hit, [RL_Q_UNIT_NORMAL] = q_at_hit, [RL_Q_NLEN] = q_at_hit,
    [RL_Q_VDOTN] = q_at_hit, [RL_Q_VCROSSN] = q_at_hit, [RL_Q_DISC] = q_refract, [RL_Q_REFLECT] = q_at_hit,
    [RL_Q_REFRACT] = q_refract, [RL_Q_TIR] = q_refract, [RL_Q_U] = q_at_hit, [RL_Q_V] = q_at_hit,
    [RL_Q_RESIDUAL] = q_at_hit, [RL_Q_STEPS] = q_stats, [RL_Q_DIVISIONS] = q_stats, [RL_Q_EVALS] = q_stats,
    [RL_Q_ITERS] = q_stats, [RL_Q_STARTS] = q_stats, [RL_Q_REJECTED] = q_stats,
};

bool rl_check_has_evaluator(rl_quantity q)
{
    return q >= 0 && q < RL_Q_COUNT && evaluators[q] != NULL;
}

static bool eval(ctx *c)
{
    assert(rl_check_has_evaluator(c->e->quantity));
    return evaluators[c->e->quantity](c, c->e->quantity);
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
            snprintf(r->message, sizeof r->message, "%s has %d component(s), %d given", rl_quantity_name(e->quantity),
                     r->nvalues,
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
