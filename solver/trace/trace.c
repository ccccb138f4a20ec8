/* The scene-level tracer: per object, step 1 comes from the object's
 * surface type; steps 2 and 3 (t >= tmin, bounds) are applied here so every
 * kind flags its roots the same way. */
#include "rl_trace.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_geom.h"
#include "trace_impl.h"

void rl_hit_fill(rl_hit *h, const rl_object *o, rl_ray r, double t, double err_t, rl_vec3 N)
{
    memset(h, 0, sizeof *h);
    h->t = t;
    h->p = rl_v3_at(r.q, r.v, t);
    h->N = N;
    h->n = rl_v3_norm_safe(N);
    h->err_t = err_t;
    double pm = fabs(h->p.x) + fabs(h->p.y) + fabs(h->p.z);
    h->err = err_t * rl_v3_len(r.v) + 4 * DBL_EPSILON * pm;  /* |V| < 2^33: the tracer rescales longer ones */
    (void)o;
}

static int cmp_hit(const void *a, const void *b)
{
    double ta = ((const rl_hit *)a)->t, tb = ((const rl_hit *)b)->t;
    return ta < tb ? -1 : ta > tb ? 1 : 0;
}

void rl_hits_sort(rl_hit *h, int n)
{
    qsort(h, (size_t)n, sizeof *h, cmp_hit);
}

void rl_trace_resolve_opts(const rl_scene *s, const rl_object *o, const rl_trace_opts *opts, rl_solve_cfg *c)
{
    const rl_solve_opts *u = opts ? &opts->solve : NULL, *d = s ? &s->defaults : NULL;
    memset(c, 0, sizeof *c);
    /* Command line over object over scene default. */
    c->method = u && u->method ? u->method : o->method ? o->method : d && d->method ? d->method : NULL;
    c->dt = u && u->dt > 0 ? u->dt : o->dt > 0 ? o->dt : d && d->dt > 0 ? d->dt : 0;
    c->eps = u && u->eps > 0 ? u->eps : o->eps > 0 ? o->eps : d && d->eps > 0 ? d->eps : 0;
    c->nu = u && u->nu > 0 ? u->nu : o->nu > 0 ? o->nu : d && d->nu > 0 ? d->nu : 0;
    c->nv = u && u->nv > 0 ? u->nv : o->nv > 0 ? o->nv : d && d->nv > 0 ? d->nv : 0;
    c->stop = u && u->stop ? u->stop : d && d->stop ? d->stop : 0;
}

int rl_object_line_hits(const rl_scene *s, int k, rl_ray r, const rl_trace_opts *opts, rl_hit *hits,
                        int max, rl_trace_stats *st)
{
    const rl_object *o = &s->objects[k];
    const rl_surface_type *type = rl_surface_types[o->kind];
    if (!type || !type->line_hits)
        return 0;
    rl_solve_cfg cfg;
    rl_trace_resolve_opts(s, o, opts, &cfg);
    int n = rl_trace_scaled(type, o, r, &cfg, opts, hits, max, st);
    double tmin = opts ? opts->tmin : 0;
    for (int i = 0; i < n; i++) {
        hits[i].obj = k;
        if (hits[i].t < tmin)
            hits[i].flags |= RL_HIT_BEHIND;
        /* The bound check is exact at the computed point: psi is the user's
         * statement of where the surface ends, and a root within its error
         * of the bound is genuinely ambiguous; we do not widen it. */
        if (!rl_bounds_contains(&o->bounds, hits[i].p, 0))
            hits[i].flags |= RL_HIT_OUTSIDE;
    }
    return n;
}

bool rl_scene_first_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit, rl_trace_stats *st)
{
    return rl_scene_first_hit_spans(s, r, opts, hit, NULL, st);
}

int rl_scene_all_hits(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                      rl_trace_stats *st)
{
    return rl_scene_all_hits_spans(s, r, opts, hits, max, NULL, st);
}

rl_ray rl_hit_spawn(const rl_hit *h, rl_vec3 dir)
{
    rl_ray r;
    double side = rl_v3_dot(dir, h->n) >= 0 ? 1.0 : -1.0;
    r.q = rl_v3_madd(h->p, h->n, side * 2 * h->err);
    r.v = dir;
    return r;
}
