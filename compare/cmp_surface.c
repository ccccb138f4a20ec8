/* cmp_surface.c: what compare knows about each side's error, and the
 * evidence it gathers when the two sides disagree (docs/validate.md):
 *   - POV-Ray's own error for a hit: its `accuracy` for numeric objects, a
 *     rounding bound of its plain formulas for closed forms;
 *   - the residual of the surface's own equation at a point;
 *   - the guaranteed (interval) answer for a ray, and every root on the line.
 */
#include "cmp_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "rl_quadric.h"

bool rl_cmp_is_numeric(const rl_object *o)
{
    return o->kind == RL_SURF_IMPLICIT || o->kind == RL_SURF_EXPLICIT || o->kind == RL_SURF_PARAMETRIC;
}

/* The accuracy povgen writes (povgen/pg_objects.c, pg_tolerance): the
 * object's own, else its solver eps capped at 1e-3 (parametric: at least
 * 1e-6).  Closed forms have none: 0. */
double rl_cmp_accuracy(const rl_scene *s, int k)
{
    const rl_object *o = &s->objects[k];
    if (!rl_cmp_is_numeric(o))
        return 0;
    if (o->accuracy > 0)
        return o->accuracy;
    double eps = o->eps > 0 ? o->eps : s->defaults.eps > 0 ? s->defaults.eps : 1e-6;
    if (o->kind == RL_SURF_PARAMETRIC && eps < 1e-6)
        eps = 1e-6;
    return fmin(eps, 1e-3);
}

/* Rounding of POV-Ray's closed forms along a unit ray: the plain quadratic
 * (-b +- sqrt(d)) / a without the cancellation-free form, first order in the
 * unit roundoff u: |dt| <= 8u (|b| + sqrt(d)) / |a| + e_d / (2 |a| sqrt(d)),
 * e_d = 8u (b^2 + |a| (|q A q| + 2 |b o q| + |D|)).  At d -> 0 (a tangent ray)
 * the bound grows without limit: there POV-Ray's `d <= 0` test may miss. */
static double quadric_t_error(const rl_quadric *Q, rl_vec3 q, rl_vec3 v, double *disc_err, double *disc)
{
    const double u = DBL_EPSILON / 2;
    double Aq[3], Av[3], qv[3] = {q.x, q.y, q.z}, vv[3] = {v.x, v.y, v.z};
    for (int i = 0; i < 3; i++) {
        Aq[i] = Av[i] = 0;
        for (int j = 0; j < 3; j++) {
            Aq[i] += Q->A[i][j] * qv[j];
            Av[i] += Q->A[i][j] * vv[j];
        }
    }
    double a = vv[0] * Av[0] + vv[1] * Av[1] + vv[2] * Av[2];
    double b = qv[0] * Av[0] + qv[1] * Av[1] + qv[2] * Av[2] + rl_v3_dot(Q->b, v);
    double qAq = qv[0] * Aq[0] + qv[1] * Aq[1] + qv[2] * Aq[2];
    double bq = rl_v3_dot(Q->b, q);
    double c = qAq + 2 * bq - Q->D;
    double d = b * b - a * c;
    double ed = 8 * u * (b * b + fabs(a) * (fabs(qAq) + 2 * fabs(bq) + fabs(Q->D)));
    if (disc_err)
        *disc_err = ed;
    if (disc)
        *disc = d;
    if (fabs(a) < DBL_MIN) /* linear: t = -c / 2b */
        return 8 * u * (fabs(qAq) + 2 * fabs(bq) + fabs(Q->D)) / (2 * fabs(b) + DBL_MIN);
    double sd = sqrt(fmax(d, 0));
    return 8 * u * (fabs(b) + sd) / fabs(a) + ed / (2 * fabs(a) * fmax(sd, sqrt(ed)));
}

double rl_cmp_pov_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    const rl_object *o = &s->objects[k];
    const double u = DBL_EPSILON / 2;
    rl_vec3 v = rl_v3_norm(ray.v);
    double t = h->t * rl_v3_len(ray.v);   /* distance along the unit ray */
    double scale = rl_v3_len(ray.q) + fabs(t);
    /* %.15f output: half a unit in the 15th decimal per coordinate */
    double print = 0.5e-15 * sqrt(3.0) + 4 * u * rl_v3_len(h->p);
    double acc = rl_cmp_accuracy(s, k);
    switch (o->kind) {
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT:
        /* the isosurface reports the far end of a bracket shorter than
         * accuracy: up to one accuracy along the ray */
        return acc + print;
    case RL_SURF_PARAMETRIC: {
        /* POV-Ray's parametric (parametric.cpp) accepts a patch once its
         * (u, v) sides are below accuracy; each component's enclosure is
         * then at most w = (2 G + 1) accuracy wide (G its max_gradient,
         * the -accuracy offset included), and the reported point is the
         * ray's entry into the slab of the last component the ray is not
         * parallel to (z, else y, else x).  So the point is within
         * w / |D_last| along the ray of the enclosing box, and a point of
         * the box within sqrt(3) w of the surface, which along the ray is
         * sqrt(3) w / |D o n^| from the hit: grazing rays and rays nearly
         * parallel to a coordinate plane get the wide bounds they deserve
         * (docs/povgen.md, "POV-Ray defects"). */
        rl_vec3 lo, hi;
        double g = 1;
        rl_povgen_extent(s, &lo, &hi);
        if (rl_povgen_max_gradient(o, lo, hi, &g) != RL_OK || !(g > 0))
            g = 1;
        double last = fabs(v.z) > 1e-10 ? fabs(v.z) : fabs(v.y) > 1e-10 ? fabs(v.y) : fabs(v.x);
        double c = fabs(rl_v3_dot(v, h->n));
        double w = (2 * g + 1) * acc;
        return w / last + sqrt(3.0) * w / fmax(c, 1e-300) + print;
    }
    case RL_SURF_QUADRIC:
        return quadric_t_error(&o->quad, ray.q, v, NULL, NULL) + 8 * u * scale + print;
    default: {
        /* planes, polygons, mesh faces: t = (p0 - q) o N / (V o N) */
        double c = fabs(rl_v3_dot(v, h->n));
        return 8 * u * (scale + rl_v3_len(o->p0)) / fmax(c, 1e-300) + print;
    }
    }
}

bool rl_cmp_quadric_tangent(const rl_scene *s, int k, rl_ray ray, double *disc, double *disc_err)
{
    const rl_object *o = &s->objects[k];
    if (o->kind != RL_SURF_QUADRIC)
        return false;
    quadric_t_error(&o->quad, ray.q, rl_v3_norm(ray.v), disc_err, disc);
    return fabs(*disc) <= *disc_err;
}

bool rl_cmp_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    double g[3] = {0, 0, 0};
    switch (o->kind) {
    case RL_SURF_IMPLICIT: {
        double x[3] = {p.x, p.y, p.z};
        *f = rl_expr_eval_grad(o->f, x, g);
        break;
    }
    case RL_SURF_EXPLICIT: {
        double x[2] = {p.x, p.z}, gx[2];
        *f = p.y - rl_expr_eval_grad(o->f, x, gx);
        g[0] = -gx[0];
        g[1] = 1;
        g[2] = -gx[1];
        break;
    }
    case RL_SURF_QUADRIC: {
        rl_vec3 N = rl_quadric_grad(&o->quad, p);
        const rl_quadric *Q = &o->quad;
        double pv[3] = {p.x, p.y, p.z}, pAp = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                pAp += pv[i] * Q->A[i][j] * pv[j];
        *f = pAp + 2 * rl_v3_dot(Q->b, p) - Q->D;
        g[0] = N.x, g[1] = N.y, g[2] = N.z;
        break;
    }
    case RL_SURF_PLANE:
    case RL_SURF_POLYGON: {
        rl_vec3 n = rl_v3_norm(o->N);
        *f = rl_v3_dot(rl_v3_sub(p, o->p0), n);
        g[0] = n.x, g[1] = n.y, g[2] = n.z;
        break;
    }
    default:
        return false;   /* parametric and meshes: no equation in p alone */
    }
    double gl = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    *dist = gl > 0 ? fabs(*f) / gl : INFINITY;
    return isfinite(*f);
}

/* trace() ignores intersections nearer than MIN_ISECT_DEPTH to the ray's
 * start (POV-Ray 3.7 trace.cpp, FindIntersection): a probe that starts on a
 * surface does not see that surface at its start.  The solver is asked the
 * same question. */
static double pov_tmin(rl_ray ray)
{
    return RL_POV_MIN_ISECT_DEPTH / rl_v3_len(ray.v);
}

bool rl_cmp_first_hit(const rl_scene *s, rl_ray ray, const char *method, rl_hit *h)
{
    rl_trace_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.solve.method = method;
    opts.first_only = true;
    opts.tmin = pov_tmin(ray);
    return rl_scene_first_hit(s, ray, &opts, h, NULL);
}

int rl_cmp_line_roots(const rl_scene *s, rl_ray ray, rl_hit *hits, int max)
{
    rl_trace_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.solve.method = "interval";
    opts.tmin = pov_tmin(ray);
    int n = 0;
    for (int k = 0; k < s->nobjects && n < max; k++)
        n += rl_object_line_hits(s, k, ray, &opts, hits + n, max - n, NULL);
    rl_hits_sort(hits, n);
    return n;
}

bool rl_cmp_hit_certain(const rl_scene *s, const rl_hit *h)
{
    if (h->flags & RL_HIT_UNRESOLVED)
        return false;
    if (rl_cmp_is_numeric(&s->objects[h->obj]))
        return (h->flags & RL_HIT_CERTIFIED) != 0;
    return true;   /* closed forms: exact up to the stated rounding */
}

double rl_cmp_angle(rl_vec3 a, rl_vec3 b)
{
    /* between lines (POV-Ray's normal is not oriented towards the ray) */
    double c = fabs(rl_v3_dot(a, b)), x = rl_v3_len(rl_v3_cross(a, b));
    return atan2(x, c);
}

static double seg_dist(rl_vec3 p, rl_vec3 a, rl_vec3 b)
{
    rl_vec3 ab = rl_v3_sub(b, a), ap = rl_v3_sub(p, a);
    double l2 = rl_v3_len2(ab), s = l2 > 0 ? rl_v3_dot(ap, ab) / l2 : 0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    return rl_v3_len(rl_v3_sub(ap, rl_v3_scale(ab, s)));
}

bool rl_cmp_on_edge(const rl_object *o, rl_vec3 p, double tol, double *dist)
{
    double best = INFINITY;
    if (o->kind == RL_SURF_POLYGON) {
        for (int i = 0; i < o->nverts; i++)
            best = fmin(best, seg_dist(p, o->verts[i], o->verts[(i + 1) % o->nverts]));
    } else if (o->kind == RL_SURF_POLYHEDRON) {
        for (int f = 0; f < o->nfaces; f++) {
            const int *idx = o->face_idx + o->face_start[f];
            int n = o->face_len[f];
            for (int i = 0; i < n; i++)
                best = fmin(best, seg_dist(p, o->verts[idx[i]], o->verts[idx[(i + 1) % n]]));
        }
    } else {
        return false;
    }
    if (dist)
        *dist = best;
    return best <= tol;
}
