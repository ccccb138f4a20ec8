/* test_patch.c: the (u, v) patch tree of parametric surfaces
 * (rl_param_tree.h, solver/accel/accel_patch.c) never loses a root.
 *
 * Seeded random rays (seed printed; RAYLAB_SEED overrides) against
 * parametric surfaces that stress what the tree changes: Example 1.8 (the
 * issue's surface), a sphere parametrization with poles (p_u = 0 there), a
 * torus periodic in both parameters, a paraboloid patch cut at its domain
 * edges, and Example 1.8 scaled by 1e5 and 1e-5.  Each ray is traced with
 * the tree and with `accel off` (the method's old whole-box search):
 *   - every certified root of one run is a root of the other within both
 *     error bounds, unless the other reports an unresolved zone there, and
 *     every certified root is a root (its residual);
 *   - with no unresolved zone in either, the counts agree;
 *   - first hit and any hit (at tmax between the roots) agree with the
 *     full solve and with each other.
 * The rays: aimed at random points of the surface, grazing (along its
 * tangent plane), through the tree's cuts (shared patch edges and corners),
 * and through the poles.  Then the tree's own contract: every sampled point
 * of a leaf is in its box, in every ancestor's, and in its slab.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rl_accel.h"
#include "rl_expr.h"
#include "rl_param_tree.h"
#include "rl_trace.h"
#include "util.h"

static uint64_t seed;

typedef struct surface_case {
    const char *name;
    const char *text;
    bool poles;  /* v = vmin, vmax are poles */
} surface_case;

static const surface_case cases[] = {
    {"example-1.8", "object s {\n  parametric\n  x = (1 + u - sin(u)) * cos(v)\n  y = 1 - cos(u)\n"
                    "  z = -(1 + u - sin(u)) * sin(v)\n  u 0.1*pi 1.4*pi\n  v 0 1.5*pi period 2*pi\n}\n",
     false},
    {"sphere", "object s {\n  parametric\n  x = 2 * sin(v) * cos(u)\n  y = 2 * cos(v)\n  z = 2 * sin(v) * sin(u)\n"
               "  u 0 2*pi period 2*pi\n  v 0 pi\n}\n",
     true},
    {"torus", "object s {\n  parametric\n  x = (3 + cos(v)) * cos(u)\n  y = sin(v)\n  z = (3 + cos(v)) * sin(u)\n"
              "  u 0 2*pi period 2*pi\n  v 0 2*pi period 2*pi\n}\n",
     false},
    {"paraboloid", "object s {\n  parametric\n  x = u\n  y = u^2 + v^2 - 0.5\n  z = v\n  u -1 1\n  v -1 1\n}\n",
     false},
    {"large", "object s {\n  parametric\n  x = 1e5 * (1 + u - sin(u)) * cos(v)\n  y = 1e5 * (1 - cos(u))\n"
              "  z = -1e5 * (1 + u - sin(u)) * sin(v)\n  u 0.1*pi 1.4*pi\n  v 0 1.5*pi period 2*pi\n}\n",
     false},
    {"tiny", "object s {\n  parametric\n  x = 1e-5 * (1 + u - sin(u)) * cos(v)\n  y = 1e-5 * (1 - cos(u))\n"
             "  z = -1e-5 * (1 + u - sin(u)) * sin(v)\n  u 0.1*pi 1.4*pi\n  v 0 1.5*pi period 2*pi\n}\n",
     false},
};

static rl_vec3 p_at(const rl_object *o, double u, double v, rl_vec3 *pu, rl_vec3 *pv)
{
    double x[2] = {u, v}, g[3][2], val[3];
    for (int i = 0; i < 3; i++)
        val[i] = rl_expr_eval_grad(o->param.p[i], x, g[i]);
    if (pu)
        *pu = rl_v3(g[0][0], g[1][0], g[2][0]);
    if (pv)
        *pv = rl_v3(g[0][1], g[1][1], g[2][1]);
    return rl_v3(val[0], val[1], val[2]);
}

static double size_of(const rl_object *o)
{
    rl_vec3 a = p_at(o, o->param.umin, o->param.vmin, NULL, NULL);
    double s = 0;
    for (int k = 0; k < 16; k++) {
        double u = o->param.umin + (o->param.umax - o->param.umin) * k / 15.0;
        double v = o->param.vmin + (o->param.vmax - o->param.vmin) * ((k * 7) % 16) / 15.0;
        s = fmax(s, rl_v3_len(rl_v3_sub(p_at(o, u, v, NULL, NULL), a)));
    }
    return s;
}

/* A ray through the surface point (u, v): kind 0 aimed from far, 1 grazing
 * (in the tangent plane, a little off it), 2 through the point from a
 * random direction at close range. */
static rl_ray ray_at(const rl_object *o, double u, double v, int kind, double size)
{
    rl_vec3 pu, pv, p = p_at(o, u, v, &pu, &pv);
    rl_vec3 d = rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1));
    if (kind == 1 && rl_v3_len(pu) > 0 && rl_v3_len(pv) > 0) {
        rl_vec3 n = rl_v3_cross(pu, pv);
        double a = test_range(-1, 1), b = test_range(-1, 1);
        d = rl_v3_add(rl_v3_scale(rl_v3_norm(pu), a), rl_v3_scale(rl_v3_norm(pv), b));
        if (rl_v3_len(n) > 0)
            p = rl_v3_add(p, rl_v3_scale(rl_v3_norm(n), test_range(-1e-3, 1e-3) * size));
    }
    if (rl_v3_len(d) == 0)
        d = rl_v3(1, 0.3, 0.2);
    d = rl_v3_scale(rl_v3_norm(d), size * test_log_range(1e-1, 1e1));
    double back = kind == 2 ? test_range(0.1, 1) : test_range(2, 4);
    rl_ray r = {rl_v3_sub(p, rl_v3_scale(d, back)), d};
    return r;
}

static bool same_root(const rl_hit *a, const rl_hit *b)
{
    return fabs(a->t - b->t) <= a->err_t + b->err_t + 1e-14 * fabs(a->t);
}

/* b covers a's root: a root of b within both bounds, or an unresolved zone
 * of b that reaches it. */
static bool covered(const rl_hit *a, const rl_hit *b, int nb, bool *by_zone)
{
    for (int j = 0; j < nb; j++) {
        if (same_root(a, &b[j])) {
            if (b[j].flags & RL_HIT_UNRESOLVED)
                *by_zone = true;
            return true;
        }
    }
    return false;
}

static bool any_unresolved(const rl_hit *h, int n)
{
    for (int i = 0; i < n; i++)
        if (h[i].flags & RL_HIT_UNRESOLVED)
            return true;
    return false;
}

static void check_is_root(const rl_object *o, rl_ray r, const rl_hit *h, double size, const char *name, int k)
{
    if (!(h->flags & RL_HIT_CERTIFIED))
        return;
    rl_vec3 d = rl_v3_sub(rl_v3_add(r.q, rl_v3_scale(r.v, h->t)), p_at(o, h->u, h->v, NULL, NULL));
    double tol = 1e-9 * size + 4 * h->err_t * rl_v3_len(r.v);
    if (!(rl_v3_len(d) <= tol))
        fail_msg("%s ray %d: certified t = %.17g is no root (miss %.3g; seed %llu)", name, k, h->t, rl_v3_len(d),
                 (unsigned long long)seed);
}

static void compare_ray(rl_scene *on, rl_scene *off, rl_ray r, double size, const char *name, int k, long *nroots)
{
    const rl_object *o = &on->objects[0];
    rl_hit a[RL_MAX_HITS], b[RL_MAX_HITS];
    int na = rl_scene_line_roots(on, r, NULL, a, RL_MAX_HITS, NULL);
    int nb = rl_scene_line_roots(off, r, NULL, b, RL_MAX_HITS, NULL);
    bool ua = any_unresolved(a, na), ub = any_unresolved(b, nb);
    for (int i = 0; i < nb; i++) {
        bool zone = false;
        check_is_root(o, r, &b[i], size, name, k);
        if ((b[i].flags & RL_HIT_CERTIFIED) && !covered(&b[i], a, na, &zone))
            fail_msg("%s ray %d: root t = %.17g of the whole-box search lost with the tree (seed %llu)", name, k,
                     b[i].t, (unsigned long long)seed);
        /* no looser a bound than the old narrowing's, but for rounding */
        double tscale = (size + rl_v3_len(r.q)) / rl_v3_len(r.v);
        for (int j = 0; j < na; j++)
            if ((b[i].flags & a[j].flags & RL_HIT_CERTIFIED) && same_root(&b[i], &a[j]) &&
                !(a[j].err_t <= 4 * b[i].err_t + 64 * 2.220446049250313e-16 * (fabs(b[i].t) + tscale)))
                fail_msg("%s ray %d: t = %.17g +- %.3g with the tree, +- %.3g without (seed %llu)", name, k, a[j].t,
                         a[j].err_t, b[i].err_t, (unsigned long long)seed);
    }
    for (int i = 0; i < na; i++) {
        bool zone = false;
        check_is_root(o, r, &a[i], size, name, k);
        if ((a[i].flags & RL_HIT_CERTIFIED) && !covered(&a[i], b, nb, &zone))
            fail_msg("%s ray %d: root t = %.17g with the tree unknown to the whole-box search (seed %llu)", name, k,
                     a[i].t, (unsigned long long)seed);
    }
    if (!ua && !ub && na != nb)
        fail_msg("%s ray %d: %d roots with the tree, %d without (seed %llu)", name, k, na, nb,
                 (unsigned long long)seed);
    *nroots += na;
    /* first hit: the tree's against the whole box's and against the
     * first valid root of its own full solve */
    rl_trace_opts first = {{0}, 0, true};
    rl_hit ha, hb;
    bool fa = rl_scene_first_hit(on, r, &first, &ha, NULL), fb = rl_scene_first_hit(off, r, &first, &hb, NULL);
    if (!ua && !ub && (fa != fb || (fa && !same_root(&ha, &hb))))
        fail_msg("%s ray %d: first hits differ (%d %.17g, %d %.17g; seed %llu)", name, k, fa, fa ? ha.t : 0, fb,
                 fb ? hb.t : 0, (unsigned long long)seed);
    rl_hit all[RL_MAX_HITS];
    int n = rl_scene_all_hits(on, r, NULL, all, RL_MAX_HITS, NULL);
    if (!ua && (n > 0) != fa)
        fail_msg("%s ray %d: first hit %d, full solve %d hits (seed %llu)", name, k, fa, n, (unsigned long long)seed);
    if (!ua && fa && !same_root(&ha, &all[0]))
        fail_msg("%s ray %d: first hit %.17g, full solve's %.17g (seed %llu)", name, k, ha.t, all[0].t,
                 (unsigned long long)seed);
    /* any hit, at tmax before, between and after the valid roots */
    if (ua || ub)
        return;
    for (int i = 0; i <= n; i++) {
        double tmax = i == 0 ? (n ? all[0].t - 2 * all[0].err_t - 1e-9 * fabs(all[0].t) : 1e30)
                             : i < n ? 0.5 * (all[i - 1].t + all[i].t) : all[n - 1].t * 2 + 1;
        if (i == 0 && n && !(tmax > 0))
            continue;
        bool want = i > 0;
        bool ya = rl_scene_any_hit(on, r, NULL, tmax, NULL), yb = rl_scene_any_hit(off, r, NULL, tmax, NULL);
        if (ya != want || yb != want)
            fail_msg("%s ray %d: any hit before %.17g: %d with the tree, %d without, %d roots before (seed %llu)",
                     name, k, tmax, ya, yb, i, (unsigned long long)seed);
    }
}

static void run_case(const surface_case *c, int nrays)
{
    rl_scene *on = test_scene(c->text), *off = test_scene(c->text);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    const rl_object *o = &on->objects[0];
    rl_accel_info info;
    assert_true(rl_accel_info_of(o, &info));
    assert_string_equal(info.type, "patch");
    const rl_param_tree *tree = rl_accel_param_tree(o);
    assert_non_null(tree);
    double size = size_of(o);
    const rl_param_geom *g = &o->param;
    long nroots = 0;
    for (int k = 0; k < nrays; k++) {
        double u = test_range(g->umin, g->umax), v = test_range(g->vmin, g->vmax);
        int kind = k % 3;
        if (k % 7 == 3) {  /* a shared patch edge (or corner, every other time) */
            int i = (int)(test_uniform() * tree->n), j = (int)(test_uniform() * tree->n);
            u = tree->eu[i];
            if (k % 2)
                v = tree->ev[j];
        }
        if (c->poles && k % 11 == 5)
            v = k % 2 ? g->vmin : g->vmax;
        compare_ray(on, off, ray_at(o, u, v, kind, size), size, c->name, k, &nroots);
    }
    printf("%s: %ld leaves, %zu bytes, built in %.3g s; %ld roots on %d rays\n", c->name, info.cells, info.bytes,
           info.build_s, nroots, nrays);
    assert_true(nroots > nrays / 4);  /* the rays do meet the surface */
    rl_scene_free(on);
    rl_scene_free(off);
}

static void test_example_18(void **state) { (void)state; run_case(&cases[0], 600); }
static void test_sphere_poles(void **state) { (void)state; run_case(&cases[1], 400); }
static void test_torus_periodic(void **state) { (void)state; run_case(&cases[2], 400); }
static void test_paraboloid_edges(void **state) { (void)state; run_case(&cases[3], 400); }
static void test_large_scale(void **state) { (void)state; run_case(&cases[4], 300); }
static void test_tiny_scale(void **state) { (void)state; run_case(&cases[5], 300); }

/* The book's ray (it lies in the plane v = 5 pi / 4 of a patch cut, and
 * crosses the surface six times on the line): the same hit either way. */
static void test_book_ray(void **state)
{
    (void)state;
    rl_scene *on = test_scene(cases[0].text), *off = test_scene(cases[0].text);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    rl_ray r = {{-8, 0, 8}, {4, 0.5, -4}};
    long n = 0;
    compare_ray(on, off, r, 5, "book", 0, &n);
    rl_hit h;
    rl_trace_opts first = {{0}, 0, true};
    assert_true(rl_scene_first_hit(on, r, &first, &h, NULL));
    assert_true(fabs(h.t - 1.74358740678066717) <= 1e-14);
    rl_scene_free(on);
    rl_scene_free(off);
}

/* Through the sphere's poles along its axis: p_u = 0 there, so Krawczyk can
 * prove nothing at a pole itself; both searches must give the same answer
 * (at t = 1 an unresolved zone, never nothing). */
static void test_ray_through_pole(void **state)
{
    (void)state;
    rl_scene *on = test_scene(cases[1].text), *off = test_scene(cases[1].text);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    rl_ray r = {{0, 4, 0}, {0, -2, 0}};
    rl_hit a[RL_MAX_HITS], b[RL_MAX_HITS];
    int na = rl_scene_line_roots(on, r, NULL, a, RL_MAX_HITS, NULL);
    int nb = rl_scene_line_roots(off, r, NULL, b, RL_MAX_HITS, NULL);
    assert_true(na >= 1 && nb >= 1);
    assert_true(fabs(a[0].t - 1) <= a[0].err_t + 1e-9);
    assert_true(fabs(b[0].t - 1) <= b[0].err_t + 1e-9);
    assert_int_equal(na, nb);
    for (int i = 0; i < na; i++) {
        assert_int_equal(a[i].flags & (RL_HIT_CERTIFIED | RL_HIT_UNRESOLVED), b[i].flags & (RL_HIT_CERTIFIED | RL_HIT_UNRESOLVED));
        assert_true(fabs(a[i].t - b[i].t) <= a[i].err_t + b[i].err_t + 1e-15);
    }
    rl_scene_free(on);
    rl_scene_free(off);
}

/* Shadow rays spawned from first hits (rl_hit_spawn: the surface itself a
 * hair behind the origin): any hit, with and without the tree, and the
 * full solve agree.  A proof box relative to t once put that root at
 * t = +4e-14 +- 4e-11 instead of -5e-15 +- 5e-17, a valid hit, so the
 * surface shadowed itself. */
static void test_shadow_rays(void **state)
{
    (void)state;
    rl_scene *on = test_scene(cases[0].text), *off = test_scene(cases[0].text);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    rl_vec3 lights[2] = {{10, 20, -10}, {-10, 1, 10}}, cam = {8, 6, -12};
    int n = 0, blocked = 0;
    for (int k = 0; k < 800; k++) {
        rl_vec3 light = lights[k % 2];
        rl_vec3 d = rl_v3_add(rl_v3(-8, -5, 12), rl_v3(test_range(-5, 5), test_range(-4, 4), test_range(-1.5, 1.5)));
        rl_ray r = {cam, d};
        rl_trace_opts first = {{0}, 0, true};
        rl_hit h;
        if (!rl_scene_first_hit(on, r, &first, &h, NULL))
            continue;
        rl_ray sr = rl_hit_spawn(&h, rl_v3_sub(light, h.p));
        rl_hit all[RL_MAX_HITS];
        int m = rl_scene_all_hits(on, sr, NULL, all, RL_MAX_HITS, NULL);
        bool want = m > 0 && all[0].t < 1, ya = rl_scene_any_hit(on, sr, NULL, 1, NULL);
        bool yb = rl_scene_any_hit(off, sr, NULL, 1, NULL);
        if (ya != want || yb != want)
            fail_msg("shadow ray %d: any hit %d with the tree, %d without, full solve %d (seed %llu)", k, ya, yb, want,
                     (unsigned long long)seed);
        n++, blocked += want;
    }
    printf("%d shadow rays, %d blocked\n", n, blocked);
    assert_true(n > 100 && blocked > 20);
    rl_scene_free(on);
    rl_scene_free(off);
}

/* Shadow rays from points of every surface: the spawning surface's own
 * root lies a hair behind tmin, in the widened box of the leaf the ray
 * starts in, and the leaf's repeated Krawczyk steps drop it without a
 * polish; any hit with the tree agrees with the whole-box search and with
 * the full solve. */
static void test_shadow_rays_all(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rl_scene *on = test_scene(cases[c].text), *off = test_scene(cases[c].text);
        on->defaults.accel = 1;
        off->defaults.accel = -1;
        const rl_object *o = &on->objects[0];
        const rl_param_geom *g = &o->param;
        double size = size_of(o);
        int n = 0, blocked = 0;
        for (int k = 0; k < 150; k++) {
            rl_ray r = ray_at(o, test_range(g->umin, g->umax), test_range(g->vmin, g->vmax), 0, size);
            rl_trace_opts first = {{0}, 0, true};
            rl_hit h;
            if (!rl_scene_first_hit(on, r, &first, &h, NULL))
                continue;
            rl_vec3 d = rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1));
            rl_vec3 light = rl_v3_add(h.p, rl_v3_scale(d, 3 * size / fmax(rl_v3_len(d), 1e-3)));
            rl_ray sr = rl_hit_spawn(&h, rl_v3_sub(light, h.p));
            rl_hit all[RL_MAX_HITS];
            int m = rl_scene_all_hits(on, sr, NULL, all, RL_MAX_HITS, NULL);
            if (any_unresolved(all, m))
                continue;
            bool want = m > 0 && all[0].t < 1, ya = rl_scene_any_hit(on, sr, NULL, 1, NULL);
            bool yb = rl_scene_any_hit(off, sr, NULL, 1, NULL);
            if (ya != want || yb != want)
                fail_msg("%s shadow ray %d: any hit %d with the tree, %d without, full solve %d (seed %llu)",
                         cases[c].name, k, ya, yb, want, (unsigned long long)seed);
            n++, blocked += want;
        }
        printf("%s: %d shadow rays, %d blocked\n", cases[c].name, n, blocked);
        assert_true(n > 30);
        rl_scene_free(on);
        rl_scene_free(off);
    }
}

/* The leaves' p_u, p_v are what rl_expr_eval_iv gives over the widened
 * patch, bit for bit: the build takes them from the evaluation that also
 * says whether p is C1 there. */
static void test_tree_partials(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rl_scene *s = test_scene(cases[c].text);
        const rl_object *o = &s->objects[0];
        const rl_param_tree *t = rl_accel_param_tree(o);
        assert_non_null(t);
        for (int k = 0; k < 300; k++) {
            int i = (int)(test_uniform() * t->n), j = (int)(test_uniform() * t->n);
            const rl_param_tree_leaf *L = &t->leaf[i * t->n + j];
            rl_interval x[2] = {L->u, L->v}, gr[2];
            for (int d = 0; d < 3; d++) {
                rl_expr_eval_iv(o->param.p[d], x, gr);
                if (memcmp(&gr[0], &L->pu[d], sizeof gr[0]) || memcmp(&gr[1], &L->pv[d], sizeof gr[1]))
                    fail_msg("%s: leaf (%d, %d) component %d: stored partials differ from a fresh evaluation", cases[c].name,
                             i, j, d);
            }
        }
        rl_scene_free(s);
    }
}

/* The tree's contract: sampled points of each leaf lie in its box, in its
 * ancestors' boxes, and in its slab. */
static void test_tree_encloses(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rl_scene *s = test_scene(cases[c].text);
        const rl_object *o = &s->objects[0];
        const rl_param_tree *t = rl_accel_param_tree(o);
        assert_non_null(t);
        assert_true(t->eu[0] == o->param.umin && t->eu[t->n] == o->param.umax);
        assert_true(t->ev[0] == o->param.vmin && t->ev[t->n] == o->param.vmax);
        for (int k = 0; k < 2000; k++) {
            int i = (int)(test_uniform() * t->n), j = (int)(test_uniform() * t->n);
            double u = test_range(t->eu[i], t->eu[i + 1]), v = test_range(t->ev[j], t->ev[j + 1]);
            if (k % 5 == 0)
                u = t->eu[i], v = t->ev[j + 1];
            rl_vec3 p = p_at(o, u, v, NULL, NULL);
            double x[3] = {p.x, p.y, p.z};
            for (int l = t->depth; l >= 0; l--) {
                int sh = t->depth - l;
                const rl_param_tree_box *b = &t->box[rl_param_tree_node(l, i >> sh, j >> sh)];
                for (int d = 0; d < 3; d++)
                    if (!(b->lo[d] <= x[d] && x[d] <= b->hi[d]))
                        fail_msg("%s: p(%.17g, %.17g) outside the box of level %d (seed %llu)", cases[c].name, u, v, l,
                                 (unsigned long long)seed);
            }
            const rl_param_tree_leaf *L = &t->leaf[i * t->n + j];
            if (L->has_slab) {
                double np = L->nrm[0] * x[0] + L->nrm[1] * x[1] + L->nrm[2] * x[2];
                double slack = 1e-15 * (fabs(x[0]) + fabs(x[1]) + fabs(x[2]));
                if (!(L->s.lo - slack <= np && np <= L->s.hi + slack))
                    fail_msg("%s: p(%.17g, %.17g) outside its leaf's slab (seed %llu)", cases[c].name, u, v,
                             (unsigned long long)seed);
            }
        }
        rl_scene_free(s);
    }
}

int main(void)
{
    seed = test_seed("test_patch");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_encloses),     cmocka_unit_test(test_book_ray),
        cmocka_unit_test(test_ray_through_pole),  cmocka_unit_test(test_example_18),
        cmocka_unit_test(test_sphere_poles),      cmocka_unit_test(test_torus_periodic),
        cmocka_unit_test(test_paraboloid_edges),  cmocka_unit_test(test_large_scale),
        cmocka_unit_test(test_tiny_scale),        cmocka_unit_test(test_shadow_rays),
        cmocka_unit_test(test_shadow_rays_all), cmocka_unit_test(test_tree_partials),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
