/* The scene-level tracer: per object, step 1 comes from the object's
 * surface type, steps 2 and 3 (t >= tmin, bounds) from rl_hits_flag, so
 * every kind flags its roots the same way. */
#include "rl_trace.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "surface_impl.h"
#include "trace_box.h"
#include "trace_bvh.h"
#include "trace_impl.h"

static const rl_method *method_for(const rl_method *m, rl_family fam)
{
    return rl_method_solves(m, fam) ? m : NULL;
}

static double first_pos(double a, double b, double c)
{
    return a > 0 ? a : b > 0 ? b : c > 0 ? c : 0;
}

static int first_posi(int a, int b, int c)
{
    return a > 0 ? a : b > 0 ? b : c > 0 ? c : 0;
}

void rl_trace_resolve_opts(const rl_scene *s, const rl_object *o, const rl_trace_opts *opts, rl_solve_opts *c)
{
    static const rl_solve_opts none;
    const rl_solve_opts *u = opts ? &opts->solve : &none, *d = s ? &s->defaults : &none, *ob = &o->solve;
    rl_family fam = rl_surface_type_of(o->kind)->family;
    memset(c, 0, sizeof *c);
    /* Command line over object over scene default; a method is taken only
     * by the kinds it solves (the scene parser refuses a mismatch on an
     * object; the command line and `solver { }` may name one for some kinds
     * of a mixed scene). */
    if (fam != RL_FAMILY_CLOSED) { /* no method solves a closed form: it stays NULL */
        c->method = method_for(u->method, fam);
        if (!c->method)
            c->method = method_for(ob->method, fam);
        if (!c->method)
            c->method = method_for(d->method, fam);
        if (!c->method)
            c->method = rl_method_default();
    }
    c->dt = first_pos(u->dt, ob->dt, d->dt);
    c->eps = first_pos(u->eps, ob->eps, d->eps);
    c->nu = first_posi(u->nu, ob->nu, d->nu);
    c->nv = first_posi(u->nv, ob->nv, d->nv);
    c->stop = u->stop ? u->stop : d->stop;
    c->accel = u->accel ? u->accel : ob->accel ? ob->accel : d->accel;
}

int rl_object_line_hits(const rl_scene *s, int k, rl_ray r, const rl_trace_opts *opts, rl_hit *hits,
                        int max, rl_trace_stats *st)
{
    assert(s && k >= 0 && k < s->nobjects && hits && max >= 0);
    const rl_object *o = &s->objects[k];
    const rl_surface_type *type = rl_surface_type_of(o->kind);
    rl_solve_opts cfg = {0};
    if (type->family != RL_FAMILY_CLOSED) /* a closed form reads no setting (rl_surface.h) */
        rl_trace_resolve_opts(s, o, opts, &cfg);
    int n = rl_trace_scaled(type, o, r, &cfg, opts, hits, max, st);
    rl_hits_flag(o, hits, n, opts ? opts->tmin : 0);
    for (int i = 0; i < n; i++)
        hits[i].obj = k;
    return n;
}

int rl_scene_line_roots(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                        rl_trace_stats *st)
{
    assert(s && hits && max >= 0);
    int n = 0;
    for (int k = 0; k < s->nobjects && n < max; k++)
        n += rl_object_line_hits(s, k, r, opts, hits + n, max - n, st);
    rl_hits_sort(hits, n);
    return n;
}

/* Each object's first valid root from the same path as the first-hit
 * query (options resolved, rl_trace_scaled's rescaling and sanitizing, the
 * bounds flagged), not the table's any_hit: that entry sees the ray as
 * given, so a rescaled direction or a non-finite result could answer
 * otherwise than rl_scene_first_hit does on the same ray.  The answer is
 * the first hit's, t < tmax, with an early exit and the box test over
 * [tmin, tmax].  An object whose roots are all behind tmin (the kind's
 * behind entry: a shadow ray leaving a plane) has no valid one, whatever
 * sanitizing adds (an undecided root is never valid): passed by without
 * its hits. */
bool rl_scene_any_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, double tmax, rl_trace_stats *st)
{
    assert(s);
    rl_trace_opts q = {{0}, 0, true};
    if (opts)
        q = *opts;
    q.first_only = true;
    const rl_trace_bvh *b = rl_trace_bvh_of(s, &q);
    if (b) /* the same answer: whether some object has one, in any order */
        return rl_trace_bvh_any(s, b, r, &q, tmax, st);
    rl_hit buf[RL_MAX_HITS];
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        if (rl_trace_box_skip(o, r, q.tmin, tmax) || rl_trace_behind(rl_surface_type_of(o->kind), o, r, q.tmin))
            continue;
        int n = rl_object_line_hits(s, k, r, &q, buf, RL_MAX_HITS, st);
        for (int i = 0; i < n; i++)
            if (rl_hit_valid(&buf[i])) {
                if (buf[i].t < tmax)
                    return true;
                break; /* sorted: this object's first hit is past tmax */
            }
    }
    return false;
}

rl_ray rl_hit_spawn(const rl_hit *h, rl_vec3 dir)
{
    rl_ray r;
    double side = rl_v3_dot(dir, h->n) >= 0 ? 1.0 : -1.0;
    r.q = rl_v3_madd(h->p, h->n, side * 2 * h->err);
    r.v = dir;
    return r;
}
