/* pg_objects.c: one SDL shape per scene object, declared RL_obj_K (the
 * scene's name goes into a comment only), plus the boxes and gradient
 * bounds the numeric shapes need. */
#include "pg_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_quadric.h"

static const char *const implicit_vars[] = {"x", "y", "z"};
static const char *const explicit_vars[] = {"x", "z"};
static const char *const param_vars[] = {"u", "v"};

bool pg_is_surface(const rl_object *obj)
{
    return obj->kind != RL_SURF_POLYLINE && obj->kind != RL_SURF_POINTS;
}

static void hull_add(rl_vec3 *lo, rl_vec3 *hi, rl_vec3 p)
{
    lo->x = fmin(lo->x, p.x); lo->y = fmin(lo->y, p.y); lo->z = fmin(lo->z, p.z);
    hi->x = fmax(hi->x, p.x); hi->y = fmax(hi->y, p.y); hi->z = fmax(hi->z, p.z);
}

static double det3(const double m[3][3])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Box of an ellipsoid p A p + 2 b.p - D = 0 (A positive definite): centre
 * c = -A^-1 b, half-width sqrt(k (A^-1)_ii) with k = D + c A c. */
static bool quadric_box(const rl_quadric *q, rl_vec3 *lo, rl_vec3 *hi)
{
    const double (*A)[3] = q->A;
    double m2 = A[0][0] * A[1][1] - A[0][1] * A[1][0], d = det3(q->A);
    if (!(A[0][0] > 0 && m2 > 0 && d > 0))
        return false;
    double inv[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            inv[i][j] = (A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1]) / d;
        }
    double b[3] = {q->b.x, q->b.y, q->b.z}, c[3];
    for (int i = 0; i < 3; i++)
        c[i] = -(inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]);
    double k = q->D;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k += c[i] * A[i][j] * c[j];
    if (!(k > 0))
        return false;
    double h[3];
    for (int i = 0; i < 3; i++)
        h[i] = sqrt(k * inv[i][i]) * (1 + 1e-12);
    *lo = rl_v3(c[0] - h[0], c[1] - h[1], c[2] - h[2]);
    *hi = rl_v3(c[0] + h[0], c[1] + h[1], c[2] + h[2]);
    return true;
}

#define PG_SPLIT 16

/* Interval enclosure of p(u, v) over the domain, hull of PG_SPLIT^2 patches. */
static bool param_box(const rl_object *obj, rl_vec3 *lo, rl_vec3 *hi)
{
    if (!obj->p[0] || !obj->p[1] || !obj->p[2])
        return false;
    rl_vec3 l = rl_v3(INFINITY, INFINITY, INFINITY), h = rl_v3(-INFINITY, -INFINITY, -INFINITY);
    double du = (obj->umax - obj->umin) / PG_SPLIT, dv = (obj->vmax - obj->vmin) / PG_SPLIT;
    for (int i = 0; i < PG_SPLIT; i++)
        for (int j = 0; j < PG_SPLIT; j++) {
            rl_interval uv[2] = {rl_iv(obj->umin + i * du, i + 1 == PG_SPLIT ? obj->umax : obj->umin + (i + 1) * du),
                                 rl_iv(obj->vmin + j * dv, j + 1 == PG_SPLIT ? obj->vmax : obj->vmin + (j + 1) * dv)};
            rl_interval c[3];
            for (int k = 0; k < 3; k++)
                c[k] = rl_expr_eval_iv(obj->p[k], uv, NULL);
            if (rl_iv_is_empty(c[0]) || rl_iv_is_empty(c[1]) || rl_iv_is_empty(c[2]))
                continue;
            hull_add(&l, &h, rl_v3(c[0].lo, c[1].lo, c[2].lo));
            hull_add(&l, &h, rl_v3(c[0].hi, c[1].hi, c[2].hi));
        }
    if (!(isfinite(l.x) && isfinite(l.y) && isfinite(l.z) && isfinite(h.x) && isfinite(h.y) && isfinite(h.z)))
        return false;
    *lo = l;
    *hi = h;
    return true;
}

rl_status pg_object_box(const rl_scene *s, const rl_object *obj, rl_vec3 *lo, rl_vec3 *hi)
{
    (void)s;
    if (obj->bounds.has_box) {
        *lo = obj->bounds.lo;
        *hi = obj->bounds.hi;
        return RL_OK;
    }
    switch (obj->kind) {
    case RL_SURF_POLYGON:
    case RL_SURF_POLYHEDRON:
    case RL_SURF_POLYLINE:
    case RL_SURF_POINTS:
        if (obj->nverts < 1)
            return RL_EINVAL;
        *lo = *hi = obj->verts[0];
        for (int i = 1; i < obj->nverts; i++)
            hull_add(lo, hi, obj->verts[i]);
        return RL_OK;
    case RL_SURF_QUADRIC:
        if (obj->quad_name && !strcmp(obj->quad_name, "sphere") && obj->sphere_r > 0) {
            rl_vec3 r = rl_v3(obj->sphere_r, obj->sphere_r, obj->sphere_r);
            *lo = rl_v3_sub(obj->sphere_c, r);
            *hi = rl_v3_add(obj->sphere_c, r);
            return RL_OK;
        }
        return quadric_box(&obj->quad, lo, hi) ? RL_OK : RL_EINVAL;
    case RL_SURF_PARAMETRIC:
        return param_box(obj, lo, hi) ? RL_OK : RL_EINVAL;
    default:
        return RL_EINVAL;
    }
}

bool rl_povgen_extent(const rl_scene *s, rl_vec3 *lo, rl_vec3 *hi)
{
    rl_vec3 l = rl_v3(INFINITY, INFINITY, INFINITY), h = rl_v3(-INFINITY, -INFINITY, -INFINITY);
    bool any = false;
    for (int k = 0; k < s->nobjects; k++) {
        rl_vec3 a, b;
        if (pg_object_box(s, &s->objects[k], &a, &b) != RL_OK)
            continue;
        hull_add(&l, &h, a);
        hull_add(&l, &h, b);
        any = true;
    }
    if (!any) {
        rl_vec3 c = s->camera.present ? s->camera.look_at : rl_v3(0, 0, 0);
        l = rl_v3_sub(c, rl_v3(1, 1, 1));
        h = rl_v3_add(c, rl_v3(1, 1, 1));
    }
    *lo = l;
    *hi = h;
    return any;
}

/* ---- gradient bounds ---- */

static double ivmag(rl_interval a)
{
    return fmax(fabs(a.lo), fabs(a.hi));
}

/* Bound over one box of vars; recursion splits boxes whose bound is not
 * finite (a pole at the edge) once more, up to `depth`. */
static double grad_bound_box(const rl_object *o, const rl_interval *b, int depth)
{
    rl_interval g[3], val;
    double m;
    if (o->kind == RL_SURF_IMPLICIT) {
        val = rl_expr_eval_iv(o->f, b, g);
        if (rl_iv_is_empty(val))
            return 0;
        m = sqrt(ivmag(g[0]) * ivmag(g[0]) + ivmag(g[1]) * ivmag(g[1]) + ivmag(g[2]) * ivmag(g[2]));
    } else if (o->kind == RL_SURF_EXPLICIT) {
        val = rl_expr_eval_iv(o->f, b, g);
        if (rl_iv_is_empty(val))
            return 0;
        m = sqrt(ivmag(g[0]) * ivmag(g[0]) + 1 + ivmag(g[1]) * ivmag(g[1]));
    } else {
        m = 0;
        for (int k = 0; k < 3; k++) {
            val = rl_expr_eval_iv(o->p[k], b, g);
            if (rl_iv_is_empty(val))
                continue;
            m = fmax(m, fmax(ivmag(g[0]), ivmag(g[1])));
        }
    }
    if (isfinite(m) || depth <= 0)
        return m;
    int nv = o->kind == RL_SURF_IMPLICIT ? 3 : 2;
    double worst = 0;
    for (int c = 0; c < (1 << nv); c++) {
        rl_interval sb[3];
        for (int i = 0; i < nv; i++) {
            double mid = rl_iv_mid(b[i]);
            sb[i] = (c >> i) & 1 ? rl_iv(mid, b[i].hi) : rl_iv(b[i].lo, mid);
        }
        worst = fmax(worst, grad_bound_box(o, sb, depth - 1));
        if (!isfinite(worst))
            break;
    }
    return worst;
}

static rl_interval split_iv(double lo, double hi, int i, int n)
{
    double w = (hi - lo) / n;
    return rl_iv(lo + i * w, i + 1 == n ? hi : lo + (i + 1) * w);
}

rl_status rl_povgen_max_gradient(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *out)
{
    double g = 0;
    if (o->kind == RL_SURF_IMPLICIT && o->f) {
        for (int i = 0; i < PG_SPLIT; i++)
            for (int j = 0; j < PG_SPLIT; j++)
                for (int k = 0; k < PG_SPLIT; k++) {
                    rl_interval b[3] = {split_iv(lo.x, hi.x, i, PG_SPLIT), split_iv(lo.y, hi.y, j, PG_SPLIT),
                                        split_iv(lo.z, hi.z, k, PG_SPLIT)};
                    g = fmax(g, grad_bound_box(o, b, 4));
                }
    } else if (o->kind == RL_SURF_EXPLICIT && o->f) {
        for (int i = 0; i < 4 * PG_SPLIT; i++)
            for (int k = 0; k < 4 * PG_SPLIT; k++) {
                rl_interval b[2] = {split_iv(lo.x, hi.x, i, 4 * PG_SPLIT), split_iv(lo.z, hi.z, k, 4 * PG_SPLIT)};
                g = fmax(g, grad_bound_box(o, b, 4));
            }
    } else if (o->kind == RL_SURF_PARAMETRIC && o->p[0] && o->p[1] && o->p[2]) {
        for (int i = 0; i < 4 * PG_SPLIT; i++)
            for (int j = 0; j < 4 * PG_SPLIT; j++) {
                rl_interval b[2] = {split_iv(o->umin, o->umax, i, 4 * PG_SPLIT),
                                    split_iv(o->vmin, o->vmax, j, 4 * PG_SPLIT)};
                g = fmax(g, grad_bound_box(o, b, 4));
            }
    } else {
        return RL_EINVAL;
    }
    if (!isfinite(g))
        return RL_EINVAL;
    /* the sqrt and sums above round to nearest: step one ulp up */
    g = nextafter(g, INFINITY);
    *out = g > 0 ? g : 1e-3;
    return RL_OK;
}

/* ---- SDL ---- */

/* Print an expression; refuse anything that is not the text of a POV-Ray
 * function (defence in depth: the printer works from the tree). */
static bool pg_expr(pg_out *o, const rl_object *obj, const rl_expr *e, const char *const *names)
{
    char small[512];
    size_t n = rl_expr_print_pov(e, names, small, sizeof small);
    char *buf = small;
    if (n >= sizeof small) {
        buf = malloc(n + 1);
        if (!buf) {
            pg_fail(o, RL_ENOMEM, obj, "out of memory");
            return false;
        }
        rl_expr_print_pov(e, names, buf, n + 1);
    }
    bool ok = n > 0;
    for (size_t i = 0; i < n && ok; i++) {
        char c = buf[i];
        ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || strchr(" .,+-*/^()_", c);
    }
    if (ok)
        pg_printf(o, "%s", buf);
    else
        pg_fail(o, RL_EINVAL, obj, "expression does not print as a POV-Ray function");
    if (buf != small)
        free(buf);
    return ok;
}

static void pg_box(pg_out *o, rl_vec3 lo, rl_vec3 hi)
{
    pg_printf(o, "box { ");
    pg_vec(o, lo);
    pg_printf(o, ", ");
    pg_vec(o, hi);
    pg_printf(o, " }");
}

/* clipped_by for psi: the box (unless `skip_box`: the container is it) and
 * each half-space n o p <= d as a POV plane (inside: n o p < d). */
static void pg_clip(pg_out *o, const rl_bounds *b, bool skip_box)
{
    int n = b->nhalf + (b->has_box && !skip_box);
    if (n == 0)
        return;
    pg_printf(o, "  clipped_by { %s", n > 1 ? "intersection { " : "");
    if (b->has_box && !skip_box)
        pg_box(o, b->lo, b->hi);
    for (int i = 0; i < b->nhalf; i++) {
        double l = rl_v3_len(b->half_n[i]);
        if (!(l > 0)) {
            pg_fail(o, RL_EINVAL, NULL, "half-space with a zero normal");
            return;
        }
        pg_printf(o, " plane { ");
        pg_vec(o, rl_v3_scale(b->half_n[i], 1 / l));
        pg_printf(o, ", ");
        pg_num(o, b->half_d[i] / l);
        pg_printf(o, " }");
    }
    pg_printf(o, "%s }\n", n > 1 ? " }" : "");
}

static double pg_tolerance(const pg_out *o, const rl_object *obj, bool parametric)
{
    const rl_scene *s = o->s;
    double eps = obj->accuracy > 0 ? obj->accuracy
                 : obj->eps > 0    ? obj->eps
                 : s->defaults.eps > 0 ? s->defaults.eps
                                       : 1e-6;
    /* a picture needs no more than POV-Ray's default (five times faster
     * on a parametric than 1e-6); the data passes keep the scene's */
    if (o->picture)
        return fmax(eps, 1e-3);
    if (obj->accuracy > 0)
        return obj->accuracy;
    /* POV-Ray's parametric keeps its (u, v) patches on a 32-deep stack with
     * no depth check: below 1e-6 it overruns (docs/povgen.md) */
    if (parametric && eps < 1e-6)
        eps = 1e-6;
    return fmin(eps, 1e-3);
}

static void decl_numeric(pg_out *o, int k, const rl_object *obj)
{
    const rl_scene *s = o->s;
    rl_vec3 lo, hi;
    if (obj->kind == RL_SURF_EXPLICIT && !obj->bounds.has_box) {
        /* x, z from the scene, y from the height's enclosure over them */
        rl_interval xz[2] = {rl_iv(o->lo.x, o->hi.x), rl_iv(o->lo.z, o->hi.z)};
        rl_interval y = obj->f ? rl_expr_eval_iv(obj->f, xz, NULL) : rl_iv_empty();
        if (rl_iv_is_empty(y) || !isfinite(y.lo) || !isfinite(y.hi)) {
            pg_fail(o, RL_EINVAL, obj, "needs a bounding box (the height has no finite enclosure)");
            return;
        }
        double pad = 0.01 * (y.hi - y.lo) + 1e-6;
        lo = rl_v3(o->lo.x, y.lo - pad, o->lo.z);
        hi = rl_v3(o->hi.x, y.hi + pad, o->hi.z);
    } else if (pg_object_box(s, obj, &lo, &hi) != RL_OK) {
        if (obj->kind != RL_SURF_IMPLICIT || !rl_povgen_extent(s, &lo, &hi)) {
            pg_fail(o, RL_EINVAL, obj, "needs a bounding box for POV-Ray's container");
            return;
        }
    }
    bool param = obj->kind == RL_SURF_PARAMETRIC;
    double acc = pg_tolerance(o, obj, param);
    if (param && !obj->bounds.has_box) {
        /* POV-Ray offsets its patch bounds by -accuracy: keep them inside */
        double pad = 2 * acc + 1e-9 * rl_v3_len(rl_v3_sub(hi, lo));
        lo = rl_v3_sub(lo, rl_v3(pad, pad, pad));
        hi = rl_v3_add(hi, rl_v3(pad, pad, pad));
    }
    double g;
    if (rl_povgen_max_gradient(obj, lo, hi, &g) != RL_OK) {
        pg_fail(o, RL_EINVAL, obj, "cannot bound the gradient over the container (the interval enclosure is not finite)");
        return;
    }
    pg_printf(o, "#declare RL_obj_%d = ", k);
    if (param) {
        pg_printf(o, "parametric {\n");
        for (int c = 0; c < 3; c++) {
            pg_printf(o, "  function { ");
            pg_expr(o, obj, obj->p[c], param_vars);
            pg_printf(o, " }\n");
        }
        pg_printf(o, "  <");
        pg_num(o, obj->umin);
        pg_printf(o, ", ");
        pg_num(o, obj->vmin);
        pg_printf(o, ">, <");
        pg_num(o, obj->umax);
        pg_printf(o, ", ");
        pg_num(o, obj->vmax);
        pg_printf(o, ">\n");
    } else {
        pg_printf(o, "isosurface {\n  function { ");
        if (obj->kind == RL_SURF_EXPLICIT) {
            pg_printf(o, "y - (");
            pg_expr(o, obj, obj->f, explicit_vars);
            pg_printf(o, ")");
        } else {
            pg_expr(o, obj, obj->f, implicit_vars);
        }
        pg_printf(o, " }\n  threshold 0\n  open\n");
    }
    pg_printf(o, "  contained_by { ");
    pg_box(o, lo, hi);
    pg_printf(o, " }\n  max_gradient ");
    pg_num(o, g);
    pg_printf(o, "\n  accuracy ");
    pg_num(o, acc);
    pg_printf(o, "\n");
    if (param)
        pg_printf(o, "  precompute 18, x, y, z\n");
    else
        pg_printf(o, "  max_trace 8\n");
    pg_clip(o, &obj->bounds, true);
    pg_printf(o, "}\n");
}

static void decl_polygon(pg_out *o, const rl_object *obj, const int *idx, int n)
{
    pg_printf(o, "polygon { %d", n + 1);
    for (int i = 0; i <= n; i++) {
        pg_printf(o, ", ");
        pg_vec(o, obj->verts[idx ? idx[i % n] : i % n]);
    }
    pg_printf(o, " }");
}

static void decl_mesh(pg_out *o, const rl_object *obj)
{
    int ntri = 0;
    for (int f = 0; f < obj->nfaces; f++)
        if (obj->face_len[f] >= 3)
            ntri += obj->face_len[f] - 2;
    if (ntri == 0 || obj->nverts < 3) {
        pg_fail(o, RL_EINVAL, obj, "polyhedron without faces");
        return;
    }
    pg_printf(o, "mesh2 {\n  vertex_vectors { %d", obj->nverts);
    for (int i = 0; i < obj->nverts; i++) {
        pg_printf(o, ",\n    ");
        pg_vec(o, obj->verts[i]);
    }
    pg_printf(o, " }\n  face_indices { %d", ntri);
    for (int f = 0; f < obj->nfaces; f++) {
        const int *ix = obj->face_idx + obj->face_start[f];
        for (int t = 1; t + 1 < obj->face_len[f]; t++) {
            if (ix[0] < 0 || ix[0] >= obj->nverts || ix[t] < 0 || ix[t] >= obj->nverts || ix[t + 1] < 0 ||
                ix[t + 1] >= obj->nverts) {
                pg_fail(o, RL_EINVAL, obj, "face index out of range");
                return;
            }
            pg_printf(o, ",\n    <%d, %d, %d>", ix[0], ix[t], ix[t + 1]);
        }
    }
    /* a direction no face of a bundled scene is parallel to: inside tests
     * for glass bodies */
    pg_printf(o, " }\n  inside_vector <0.26726, 0.53452, 0.80178>\n}\n");
}

static void decl_thin(pg_out *o, const rl_object *obj)
{
    double r = 0.004 * o->radius;
    int n = obj->nverts;
    if (n < 1) {
        pg_fail(o, RL_EINVAL, obj, "no vertices");
        return;
    }
    bool edges = obj->kind == RL_SURF_POLYLINE;
    if (n == 1 && !edges) {
        pg_printf(o, "sphere { ");
        pg_vec(o, obj->verts[0]);
        pg_printf(o, ", ");
        pg_num(o, 2 * r);
        pg_printf(o, " }");
        return;
    }
    pg_printf(o, "union {\n");
    for (int i = 0; i < n; i++) {
        pg_printf(o, "  sphere { ");
        pg_vec(o, obj->verts[i]);
        pg_printf(o, ", ");
        pg_num(o, edges ? r : 2 * r);
        pg_printf(o, " }\n");
    }
    if (edges) {
        int ne = obj->closed ? n : n - 1;
        for (int i = 0; i < ne; i++) {
            rl_vec3 a = obj->verts[i], b = obj->verts[(i + 1) % n];
            if (!(rl_v3_len(rl_v3_sub(b, a)) > 1e-9 * o->radius))
                continue; /* POV-Ray rejects degenerate cylinders */
            pg_printf(o, "  cylinder { ");
            pg_vec(o, a);
            pg_printf(o, ", ");
            pg_vec(o, b);
            pg_printf(o, ", ");
            pg_num(o, r);
            pg_printf(o, " }\n");
        }
    }
    pg_printf(o, "}");
}

static void decl_object(pg_out *o, int k)
{
    const rl_object *obj = &o->s->objects[k];
    char line[160];
    snprintf(line, sizeof line, "object %d: %s (line %d)", k, obj->name, obj->line);
    pg_comment(o, line);
    switch (obj->kind) {
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT:
    case RL_SURF_PARAMETRIC:
        decl_numeric(o, k, obj);
        return;
    default:
        break;
    }
    pg_printf(o, "#declare RL_obj_%d = ", k);
    switch (obj->kind) {
    case RL_SURF_PLANE: {
        double l = rl_v3_len(obj->N);
        if (!(l > 0)) {
            pg_fail(o, RL_EINVAL, obj, "plane with a zero normal");
            return;
        }
        rl_vec3 n = rl_v3_scale(obj->N, 1 / l);
        pg_printf(o, "plane { ");
        pg_vec(o, n);
        pg_printf(o, ", ");
        pg_num(o, rl_v3_dot(n, obj->p0));
        pg_printf(o, "\n");
        pg_clip(o, &obj->bounds, false);
        pg_printf(o, "}\n");
        return;
    }
    case RL_SURF_POLYGON:
        if (obj->nverts < 3) {
            pg_fail(o, RL_EINVAL, obj, "polygon with fewer than 3 vertices");
            return;
        }
        pg_printf(o, "object { ");
        decl_polygon(o, obj, NULL, obj->nverts);
        pg_printf(o, "\n");
        pg_clip(o, &obj->bounds, false);
        pg_printf(o, "}\n");
        return;
    case RL_SURF_QUADRIC:
        if (obj->quad_name && !strcmp(obj->quad_name, "sphere") && obj->sphere_r > 0) {
            pg_printf(o, "sphere { ");
            pg_vec(o, obj->sphere_c);
            pg_printf(o, ", ");
            pg_num(o, obj->sphere_r);
        } else {
            double c[10];
            rl_quadric_to_coeffs(&obj->quad, c);
            pg_printf(o, "quadric { <");
            for (int i = 0; i < 10; i++) {
                pg_num(o, c[i]);
                pg_printf(o, "%s", i == 2 || i == 5 ? ">, <" : i == 8 ? ">, " : i == 9 ? "" : ", ");
            }
        }
        pg_printf(o, "\n");
        pg_clip(o, &obj->bounds, false);
        pg_printf(o, "}\n");
        return;
    case RL_SURF_POLYHEDRON:
        pg_printf(o, "object { ");
        decl_mesh(o, obj);
        pg_clip(o, &obj->bounds, false);
        pg_printf(o, "}\n");
        return;
    case RL_SURF_POLYLINE:
    case RL_SURF_POINTS:
        decl_thin(o, obj);
        pg_printf(o, "\n");
        return;
    default:
        pg_fail(o, RL_EINVAL, obj, "unknown surface kind");
        return;
    }
}

void pg_declare_objects(pg_out *o)
{
    for (int k = 0; k < o->s->nobjects && o->st == RL_OK; k++)
        decl_object(o, k);
}
