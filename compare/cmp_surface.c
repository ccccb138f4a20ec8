/* cmp_surface.c: what compare knows about each side's error, and the
 * evidence it gathers when the two sides disagree (docs/validate.md):
 *   - POV-Ray's own error for a hit, per surface kind (cmp_kinds[]): its
 *     `accuracy` for numeric objects, a rounding bound of its plain
 *     formulas for closed forms;
 *   - the residual of the surface's own equation at a point (the kind's
 *     residual entry);
 *   - the guaranteed (interval) answer for a ray, and every root on the line.
 */
#include "cmp_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "rl_quadric.h"
#include "rl_surface.h"

bool rl_cmp_is_numeric(const rl_object *o)
{
    return rl_surface_type_of(o->kind)->family != RL_FAMILY_CLOSED;
}

double rl_cmp_accuracy(const rl_scene *s, int k)
{
    return rl_povgen_accuracy(s, k, false);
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

/* %.15f output: half a unit in the 15th decimal per coordinate */
static double print_error(const rl_hit *h)
{
    return 0.5e-15 * sqrt(3.0) + 4 * (DBL_EPSILON / 2) * rl_v3_len(h->p);
}

/* the isosurface reports the far end of a bracket shorter than accuracy:
 * up to one accuracy along the ray */
static double isosurface_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    (void)ray;
    return rl_cmp_accuracy(s, k) + print_error(h);
}

/* POV-Ray's parametric (parametric.cpp) accepts a patch once its (u, v)
 * sides are below accuracy; each component's enclosure is then at most
 * w = (2 G + 1) accuracy wide (G its max_gradient, the -accuracy offset
 * included), and the reported point is the ray's entry into the slab of the
 * last component the ray is not parallel to (z, else y, else x).  So the
 * point is within w / |D_last| along the ray of the enclosing box, and a
 * point of the box within sqrt(3) w of the surface, which along the ray is
 * sqrt(3) w / |D o n^| from the hit: grazing rays and rays nearly parallel
 * to a coordinate plane get the wide bounds they deserve (docs/povgen.md,
 * "POV-Ray defects"). */
static double parametric_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    rl_vec3 lo, hi, v = rl_v3_norm(ray.v);
    double g = 1;
    rl_povgen_extent(s, &lo, &hi);
    if (rl_povgen_max_gradient(&s->objects[k], lo, hi, &g) != RL_OK || !(g > 0))
        g = 1;
    double last = fabs(v.z) > 1e-10 ? fabs(v.z) : fabs(v.y) > 1e-10 ? fabs(v.y) : fabs(v.x);
    double c = fabs(rl_v3_dot(v, h->n));
    double w = (2 * g + 1) * rl_cmp_accuracy(s, k);
    return w / last + sqrt(3.0) * w / fmax(c, 1e-300) + print_error(h);
}

static double along(rl_ray ray, const rl_hit *h)
{
    return rl_v3_len(ray.q) + fabs(h->t * rl_v3_len(ray.v));
}

static double quadric_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    const double u = DBL_EPSILON / 2;
    return quadric_t_error(&s->objects[k].quadric.Q, ray.q, rl_v3_norm(ray.v), NULL, NULL) + 8 * u * along(ray, h) +
           print_error(h);
}

/* planes, polygons, mesh faces: t = (p0 - q) o N / (V o N) */
static double flat_error(double p0_len, rl_ray ray, const rl_hit *h)
{
    const double u = DBL_EPSILON / 2;
    double c = fabs(rl_v3_dot(rl_v3_norm(ray.v), h->n));
    return 8 * u * (along(ray, h) + p0_len) / fmax(c, 1e-300) + print_error(h);
}

static double plane_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    return flat_error(rl_v3_len(s->objects[k].plane.p0), ray, h);
}

/* a face's p0 is one of its vertices: the largest bounds them all */
static double mesh_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    const rl_mesh_geom *m = &s->objects[k].mesh;
    double r = 0;
    for (int i = 0; i < m->nverts; i++)
        r = fmax(r, rl_v3_len(m->verts[i]));
    return flat_error(r, ray, h);
}

/* POV-Ray's error model of each kind, indexed like the surface table
 * (tests/test_surface.c checks it is full).  Curves and points are never
 * hit: their entry is the flat one, unused. */
static const cmp_kind cmp_kinds[RL_SURF_KIND_COUNT] = {
    [RL_SURF_PLANE] = {plane_error},          [RL_SURF_POLYGON] = {plane_error},
    [RL_SURF_QUADRIC] = {quadric_error},      [RL_SURF_IMPLICIT] = {isosurface_error},
    [RL_SURF_EXPLICIT] = {isosurface_error},  [RL_SURF_PARAMETRIC] = {parametric_error},
    [RL_SURF_POLYHEDRON] = {mesh_error},      [RL_SURF_POLYLINE] = {mesh_error},
    [RL_SURF_POINTS] = {mesh_error},
};

const cmp_kind *rl_cmp_kind_of(rl_surface_kind k)
{
    return &cmp_kinds[k];
}

double rl_cmp_pov_error(const rl_scene *s, int k, rl_ray ray, const rl_hit *h)
{
    return cmp_kinds[s->objects[k].kind].pov_error(s, k, ray, h);
}

bool rl_cmp_quadric_tangent(const rl_scene *s, int k, rl_ray ray, double *disc, double *disc_err)
{
    const rl_object *o = &s->objects[k];
    if (o->kind != RL_SURF_QUADRIC)
        return false;
    quadric_t_error(&o->quadric.Q, ray.q, rl_v3_norm(ray.v), disc_err, disc);
    return fabs(*disc) <= *disc_err;
}

bool rl_cmp_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    return rl_surface_type_of(o->kind)->residual(o, p, f, dist);
}

/* trace() ignores intersections nearer than MIN_ISECT_DEPTH to the ray's
 * start (POV-Ray 3.7 trace.cpp, FindIntersection): a probe that starts on a
 * surface does not see that surface at its start.  The solver is asked the
 * same question. */
static double pov_tmin(rl_ray ray)
{
    return RL_POV_MIN_ISECT_DEPTH / rl_v3_len(ray.v);
}

bool rl_cmp_first_hit(const rl_scene *s, rl_ray ray, const rl_method *method, rl_hit *h)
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
    opts.solve.method = rl_method_default();
    opts.tmin = pov_tmin(ray);
    return rl_scene_line_roots(s, ray, &opts, hits, max, NULL);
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

bool rl_cmp_on_edge(const rl_object *o, rl_vec3 p, double tol, double *dist)
{
    double d;
    if (!rl_surface_type_of(o->kind)->edge_dist(o, p, &d))
        return false;
    if (dist)
        *dist = d;
    return d <= tol;
}
