/* util_stress.c: the checks the stress families share (stress_impl.h). */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "stress_impl.h"
#include "util.h"

void stress_fail(stress_run *run, int i, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("FAIL stress %s case %d (RAYLAB_SEED=%llu): ", run->name, i, (unsigned long long)run->seed);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    run->fails++;
}

void stress_report(const stress_run *run)
{
    const stress_counts *c = &run->count;
    printf("# stress %s: cases %ld roots %ld hits %ld tangent %ld undecided-roots %ld spans %ld "
           "undefined-normals %ld capped %ld failures %d\n",
           run->name, c->cases, c->roots, c->hits, c->tangent, c->undecided_roots, c->spans,
           c->undefined_normals, c->capped, run->fails);
}

rl_vec3 stress_unit_random(void)
{
    for (;;) {
        rl_vec3 v = rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1));
        double l = rl_v3_len(v);
        if (l > 0.1 && l <= 1)
            return rl_v3_scale(v, 1 / l);
    }
}

static bool fin3(rl_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

bool stress_finite_hit(stress_run *run, int i, const rl_hit *h)
{
    bool ok = isfinite(h->t) && isfinite(h->err_t) && h->err_t >= 0 && fin3(h->p) && fin3(h->n) && fin3(h->N) &&
              isfinite(h->err) && h->err >= 0 && !isnan(h->residual);
    if (!ok) {
        stress_fail(run, i, "NaN or Inf in a hit: t %g err_t %g p %g %g %g n %g %g %g", h->t, h->err_t, h->p.x,
                    h->p.y, h->p.z, h->n.x, h->n.y, h->n.z);
        return false;
    }
    if (h->flags & RL_HIT_UNRESOLVED)
        return true;
    double len = rl_v3_len(h->n);
    if (h->flags & RL_HIT_NORMAL_UNDEFINED) {
        run->count.undefined_normals++;
        if (len != 0)
            stress_fail(run, i, "an undefined normal that is not 0 0 0");
        return len == 0;
    }
    if (!(fabs(len - 1) <= 1e-12)) {
        stress_fail(run, i, "normal of length %.17g (flags %d)", len, h->flags);
        return false;
    }
    return true;
}

static bool matches(const rl_hit *h, double t, double err)
{
    return !(h->flags & RL_HIT_UNRESOLVED) && fabs(h->t - t) <= h->err_t + err;
}

static bool in_span(const rl_hit *h, double t, double err)
{
    return (h->flags & RL_HIT_UNRESOLVED) && t + err >= h->t - h->err_t && t - err <= h->t + h->err_t;
}

/* Root j of the reference: matched by a hit (its index), in a span (-1),
 * or lost (-2). */
static int find_root(const rl_hit *h, int n, double t, double err)
{
    for (int k = 0; k < n; k++)
        if (matches(&h[k], t, err))
            return k;
    for (int k = 0; k < n; k++)
        if (in_span(&h[k], t, err))
            return -1;
    return -2;
}

static void check_point(stress_run *run, int i, rl_ray r, const rl_hit *h, const ref_roots *ref, int j)
{
    double d = ref_dist(h->p, r.q, r.v, ref->tq[j]);
    double bound = h->err + rl_v3_len_safe(r.v) * ref->err[j];
    if (!(d <= bound))
        stress_fail(run, i, "hit point %.3g from the reference's, bound %.3g (t %.17g err_t %.3g)", d, bound, h->t,
                    h->err_t);
}

void stress_check_roots(stress_run *run, int i, rl_ray r, const rl_hit *h, int n, const ref_roots *ref,
                        int match[2])
{
    run->count.cases++;
    for (int k = 0; k < n; k++) {
        if (!stress_finite_hit(run, i, &h[k]))
            return;
        if (h[k].flags & RL_HIT_UNRESOLVED)
            run->count.spans++;
        else
            run->count.hits++;
        if (h[k].flags & RL_HIT_TANGENT)
            run->count.tangent++;
    }
    for (int j = 0; j < ref->n; j++) {
        match[j] = find_root(h, n, ref->t[j], ref->err[j]);
        run->count.roots++;
        if (match[j] == -1)
            run->count.undecided_roots++;
        if (match[j] == -2 && !ref->ambiguous)
            stress_fail(run, i, "root lost: reference t %.17g (err %.3g), %d hits", ref->t[j], ref->err[j], n);
        if (match[j] >= 0)
            check_point(run, i, r, &h[match[j]], ref, j);
    }
    for (int k = 0; k < n; k++) {
        if (h[k].flags & RL_HIT_UNRESOLVED)
            continue;
        bool ok = false;
        for (int j = 0; j < ref->n; j++)
            ok |= matches(&h[k], ref->t[j], ref->err[j]);
        if (!ok && !(ref->ambiguous && ref->n == 0))
            stress_fail(run, i, "hit at t %.17g (err_t %.3g) is no root: reference has %d (%.17g %.17g)%s", h[k].t,
                        h[k].err_t, ref->n, ref->n > 0 ? ref->t[0] : NAN, ref->n > 1 ? ref->t[1] : NAN,
                        ref->ambiguous ? " ambiguous" : "");
    }
}

rl_scene *stress_scene(const char *fmt, ...)
{
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return test_scene(buf);
}
