/* test_accel_height.c: the explicit surfaces' tile walk (accel_height.c)
 * and the leaf solve it feeds (accel_leaf.c) lose no root.
 *
 * Seeded random rays against several explicit surfaces: the book's Example
 * 1.7; a pole (1/(x - 0.3)) and a domain edge (a hemisphere sqrt(1 - r^2),
 * undefined outside its disc), where the RL_IV_* flags must send tiles the
 * careful way; a steep one, a nearly flat one, kinks of abs on the tile
 * grid; a surface a million times larger and one a million times smaller
 * than the book's.  Rays of every kind: aimed at the box, starting inside,
 * nearly level, grazing the surface (tangent at a point, offset a little
 * along the normal), running exactly along tile edges and through tile
 * corners, and parallel to the axes.  Each ray is traced with the
 * structure and with `accel off`: every certified root of one is a root of
 * the other within the two error bounds, the first hits agree, and the
 * any-hit answer below a random tmax agrees.  A first hit one side reports
 * inside a span the other reported undecided is the contract (rl_trace.h:
 * a root may be there) and is counted, not failed, up to 1 % of the rays:
 * at the precision of t of the large surface (t ~ 2e7, an ulp 4e-9, the
 * tolerance 4e-12) a near-tangent ray's sub-spans can end undecided where
 * the whole span was decided (RAYLAB_SEED=7, case large, ray 906), with
 * the pyramid as with the tile walk.  And the leaf solve, given a span
 * proven monotone and a value in doubles that lies by up to 1.5, still
 * reports the root and no certified box without it: its answer rests on
 * its proofs, not on the estimates it iterates on.  A first hit's normal
 * and residual are those of the gradient at its point, bit for bit (the
 * leaf solve's last enclosure keeps them: rl_expr_kept).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "accel_impl.h"
#include "rl_accel.h"
#include "rl_expr.h"
#include "rl_trace.h"
#include "util.h"

static uint64_t seed;

typedef struct surface_case {
    const char *name, *object;  /* the object's lines, inside `object s { }` */
} surface_case;

static const surface_case cases[] = {
    {"example 1.7", "explicit y = exp(-0.02*(x^2 + z^2)) * cos(x) * cos(0.5*z)\n box -12 -1.5 -12 12 1.5 12\n"},
    {"pole", "explicit y = 1/(x - 0.3) + 0.2*z\n box -2 -4 -2 2 4 2\n"},
    {"domain edge", "explicit y = sqrt(1 - x^2 - z^2)\n box -1.5 -0.5 -1.5 1.5 1.5 1.5\n"},
    {"steep", "explicit y = 40*sin(3*x)*z + x^3\n box -2 -90 -2 2 90 2\n"},
    {"flat", "explicit y = 1e-3*x*z + 1e-4*cos(z)\n box -5 -0.1 -5 5 0.1 5\n"},
    {"kinks", "explicit y = abs(x - 0.25) - abs(z + 0.5) + max(x, z)/4\n box -1 -2 -1 1 2 1\n"},
    {"large", "explicit y = 1e6*exp(-2e-14*(x^2 + z^2)) * cos(1e-6*x) * cos(5e-7*z)\n"
              " box -12e6 -1.5e6 -12e6 12e6 1.5e6 12e6\n"},
    {"tiny", "explicit y = 1e-6*exp(-2e10*(x^2 + z^2)) * cos(1e6*x) * cos(5e5*z)\n"
             " box -12e-6 -1.5e-6 -12e-6 12e-6 1.5e-6 12e-6\n"},
};

static bool same_root(const rl_hit *a, const rl_hit *b)
{
    return test_same_root(a, b, 1e-15);
}

static rl_vec3 in_box(const rl_object *o)
{
    rl_vec3 lo = o->bounds.lo, hi = o->bounds.hi;
    return rl_v3(test_range(lo.x, hi.x), test_range(lo.y, hi.y), test_range(lo.z, hi.z));
}

/* A ray tangent to the surface at a random point, moved off it by a small
 * multiple of the normal (either side), started well before the point. */
static rl_ray grazing(const rl_object *o)
{
    rl_vec3 lo = o->bounds.lo, hi = o->bounds.hi;
    double v[2] = {test_range(lo.x, hi.x), test_range(lo.z, hi.z)}, g[2];
    double y = rl_expr_eval_grad(o->func.f, v, g);
    double dx = test_range(-1, 1), dz = test_range(-1, 1), size = hi.x - lo.x;
    rl_vec3 d = rl_v3(dx, g[0] * dx + g[1] * dz, dz);
    double off = (test_uniform() < 0.5 ? -1 : 1) * test_log_range(1e-13, 1e-3) * size;
    rl_vec3 p = rl_v3(v[0] - off * g[0], y + off, v[1] - off * g[1]);
    rl_ray r = {rl_v3_madd(p, d, -test_range(0.1, 2) * size / fmax(rl_v3_len(d), 1e-300)), d};
    return r;
}

/* Along a tile edge (x or z fixed at one of the grid's edges, n tiles a
 * side) or through a tile corner, in the box's own doubles. */
static rl_ray on_grid(const rl_object *o, int n, int k)
{
    rl_vec3 lo = o->bounds.lo, hi = o->bounds.hi;
    int i = (int)(test_uniform() * (n + 1)), j = (int)(test_uniform() * (n + 1));
    double x = i >= n ? hi.x : lo.x + (hi.x - lo.x) * i / n, z = j >= n ? hi.z : lo.z + (hi.z - lo.z) * j / n;
    rl_vec3 p = rl_v3(x, test_range(lo.y, hi.y), z), q = in_box(o);
    rl_vec3 d = rl_v3_sub(p, q);
    if (k % 3 == 0)
        q.x = x, d.x = 0;  /* along the edge x = const */
    else if (k % 3 == 1)
        q.z = z, d.z = 0;
    else  /* through the corner (x, z) diagonally */
        d = rl_v3((hi.x - lo.x) / n, test_range(-1, 1) * (hi.y - lo.y) / n, (hi.z - lo.z) / n * (k % 2 ? 1 : -1)),
        q = rl_v3_madd(p, d, -test_range(1, 2 * n));
    rl_ray r = {q, d};
    return r;
}

static rl_ray axis_ray(const rl_object *o, int k)
{
    rl_vec3 q = in_box(o), d = rl_v3(0, 0, 0), ext = rl_v3_sub(o->bounds.hi, o->bounds.lo);
    double s = k % 2 ? 1 : -1;
    if (k % 3 == 0)
        d.y = s, q.y = s > 0 ? o->bounds.lo.y - ext.y : o->bounds.hi.y + ext.y;
    else if (k % 3 == 1)
        d.x = s * ext.x;
    else
        d.z = s * ext.z;
    rl_ray r = {q, d};
    return r;
}

static rl_ray some_ray(const rl_object *o, int n, int k)
{
    rl_vec3 lo = o->bounds.lo, hi = o->bounds.hi, c = rl_v3_scale(rl_v3_add(lo, hi), 0.5);
    double R = rl_v3_len(rl_v3_sub(hi, lo));
    switch (k % 6) {
    case 0: return grazing(o);
    case 1: return on_grid(o, n, k / 6);
    case 2: return axis_ray(o, k / 6);
    default: break;
    }
    rl_vec3 p = in_box(o), q = k % 6 == 3 ? in_box(o) : rl_v3_add(c, rl_v3(test_range(-R, R), test_range(-R, R), test_range(-R, R)));
    if (k % 6 == 4)  /* nearly level: long footprints, many tiles */
        q.y = p.y + test_range(-1e-3, 1e-3) * R;
    rl_ray r = {q, rl_v3_scale(rl_v3_sub(p, q), test_log_range(1e-2, 1e2))};
    return r;
}

/* Whether any-hit below tmax is decided alike; skipped when the first hit
 * is within its error of tmax (either answer is right). */
static int any_hit_differs(rl_scene *on, rl_scene *off, rl_ray r, bool fb, const rl_hit *hb, int k)
{
    rl_trace_opts first = {{0}, 0, true};
    double tmax = fb && test_uniform() < 0.7 ? hb->t * test_range(0.5, 1.5) : test_log_range(1e-3, 1e3);
    if (fb && fabs(hb->t - tmax) <= 2 * hb->err_t + 1e-12 * fabs(tmax))
        return 0;
    bool a = rl_scene_any_hit(on, r, &first, tmax, NULL), b = rl_scene_any_hit(off, r, &first, tmax, NULL);
    if (a != b)
        print_error("ray %d: any hit below %.17g: %d with the structure, %d without (seed %llu)\n", k, tmax, a, b,
                    (unsigned long long)seed);
    return a != b;
}

static bool in_spans(const rl_spans *sp, double t, double err)
{
    for (int i = 0; i < sp->n; i++)
        if (sp->s[i].t0 <= t + err && t - err <= sp->s[i].t1)
            return true;
    return false;
}

/* First hits that differ only where the query without the earlier hit
 * reported an undecided span over it (a root may be there: the contract,
 * rl_trace.h), as the interval method does at the precision of t on some
 * near-tangent rays either way. */
static bool excused(bool fa, const rl_hit *ha, const rl_spans *sa, bool fb, const rl_hit *hb, const rl_spans *sb)
{
    if (fb && (!fa || hb->t < ha->t) && in_spans(sa, hb->t, hb->err_t))
        return true;
    return fa && (!fb || ha->t < hb->t) && in_spans(sb, ha->t, ha->err_t);
}

/* A hit's normal and residual, which the leaf solve's last point
 * enclosure may have kept (rl_expr_kept), are bit for bit those of the
 * gradient evaluated at the hit's point. */
static int normal_differs(const rl_object *o, const rl_hit *h, bool hit, int k)
{
    if (!hit || (h->flags & RL_HIT_UNRESOLVED))
        return 0;
    double v[2] = {h->p.x, h->p.z}, g[2];
    double f = rl_expr_eval_grad(o->func.f, v, g), res = fabs(h->p.y - f);
    rl_vec3 N = rl_v3(-g[0], 1, -g[1]);
    if (!memcmp(&N, &h->N, sizeof N) && !memcmp(&res, &h->residual, sizeof res))
        return 0;
    print_error("ray %d: normal (%.17g %.17g %.17g) res %.3g, at the point (%.17g %.17g %.17g) res %.3g (seed %llu)\n",
                k, h->N.x, h->N.y, h->N.z, h->residual, N.x, N.y, N.z, res, (unsigned long long)seed);
    return 1;
}

static void run_case(const surface_case *sc, int nrays)
{
    char text[1024];
    snprintf(text, sizeof text, "object s {\n %s}\n", sc->object);
    rl_scene *on = test_scene(text), *off = test_scene(text);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    const rl_object *o = &on->objects[0];
    rl_accel_info info;
    assert_true(rl_accel_info_of(o, &info));
    int n = 1 << info.depth, bad = 0, hits = 0, undecided = 0;
    for (int k = 0; k < nrays; k++) {
        rl_ray r = some_ray(o, n, k);
        rl_hit a[RL_MAX_HITS], b[RL_MAX_HITS], ha, hb;
        int na = rl_scene_line_roots(on, r, NULL, a, RL_MAX_HITS, NULL);
        int nb = rl_scene_line_roots(off, r, NULL, b, RL_MAX_HITS, NULL);
        bad += test_lost_roots("lost", b, nb, a, na, k, seed);
        bad += test_lost_roots("made up", a, na, b, nb, k, seed);
        rl_trace_opts first = {{0}, 0, true};
        rl_spans sa, sb;
        bool fa = rl_scene_first_hit_spans(on, r, &first, &ha, &sa, NULL);
        bool fb = rl_scene_first_hit_spans(off, r, &first, &hb, &sb, NULL);
        hits += fb;
        bad += normal_differs(o, &ha, fa, k);
        if (fa != fb || (fa && !same_root(&ha, &hb))) {
            if (excused(fa, &ha, &sa, fb, &hb, &sb)) {
                undecided++;
                continue;
            }
            print_error("ray %d: first hits differ (%d %.17g, %d %.17g; seed %llu)\n", k, fa, fa ? ha.t : 0, fb,
                        fb ? hb.t : 0, (unsigned long long)seed);
            bad++;
        }
        bad += any_hit_differs(on, off, r, fb, &hb, k);
    }
    printf("%s: %d rays, %d first hits, %d disagreements, %d behind an undecided span\n", sc->name, nrays, hits,
           bad, undecided);
    assert_true(undecided <= nrays / 100);
    if (bad)
        fail_msg("%s: %d disagreements (seed %llu)", sc->name, bad, (unsigned long long)seed);
    assert_true(hits > nrays / 20);  /* the rays must meet the surface */
    rl_scene_free(on);
    rl_scene_free(off);
}

/* h(t) = exp(t) - 2 on [0, 1] (root ln 2, h' = exp(t) >= 1 there), with
 * exact enclosures and error bounds but a value in doubles that lies by
 * `bias`: the estimates the leaf solve iterates on are wrong, so only its
 * proofs can make its answer right. */
typedef struct liar { double bias, noise; int calls; } liar;

/* noise: a lie that alternates in sign from one value to the next, so
 * that the curvature the last three values show is wrong too (the leaf
 * solve's step taken without a value of its own trusts it). */
static double liar_h(void *ctx, double t)
{
    liar *c = ctx;
    return exp(t) - 2 + c->bias + (c->calls++ % 2 ? c->noise : -c->noise);
}

static double liar_hd(void *ctx, double t, double *dh)
{
    *dh = exp(t);
    return liar_h(ctx, t);
}

static rl_interval liar_iv(void *ctx, rl_interval t, rl_interval *dh)
{
    (void)ctx;
    rl_interval e = rl_iv_exp(t);
    if (dh)
        *dh = e;
    return rl_iv_sub(e, rl_iv_point(2));
}

static rl_interval liar_iv_flags(void *ctx, rl_interval t, rl_interval *dh, int *flags)
{
    *flags = 0;
    return liar_iv(ctx, t, dh);
}

static double liar_err(void *ctx, double t, double *err)
{
    (void)ctx;
    double v = exp(t) - 2;
    *err = 8 * DBL_EPSILON * (fabs(v) + 4);  /* exp within 2 ulps, then one subtraction */
    return v;
}

/* Every certified box the leaf solve reports for a proven-monotone span
 * holds the root, whatever the values in doubles say, and the root is
 * found (certified, or at worst inside an undecided box). */
static void test_leaf_trusts_proofs_only(void **state)
{
    (void)state;
    static const double biases[] = {0, 1e-14, -1e-12, 1e-10, -1e-6, 1e-3, -0.2, -0.9, 1.5};
    static const double noises[] = {0, 1e-15, 3e-13, 1e-9};
    double root = log(2.0);
    /* the structure's estimate of the root: none, either side of it, on it */
    static const double ests[] = {NAN, 0.3, 0.6931471805599453, 0.95};
    const size_t nb = sizeof biases / sizeof *biases, nn = sizeof noises / sizeof *noises;
    const size_t ne = sizeof ests / sizeof *ests;
    for (size_t i = 0; i < nb * nn * ne; i++)
        for (int start = 0; start < 3; start++) {
            liar c = {biases[i % nb], noises[i / nb % nn], 0};
            rl_root_fn fn = {liar_h, liar_hd, liar_iv, &c, liar_iv_flags, liar_err, NULL, NULL};
            rl_accel_span s = {0, 1, SPAN_UP | (start == 1 ? SPAN_NEG : 0), 1, ests[i / nb / nn], NULL};
            leaf_carry carry = {start == 2 ? 0.0 : NAN, -1};
            rl_root_opts ro = {0};
            ro.eps = 1e-12;
            rl_root r[4];
            rl_root_stats st = {0};
            int n = accel_leaf_solve_span(&rl_root_interval, &fn, &s, &ro, r, 4, &st, &carry);
            bool found = false;
            for (int k = 0; k < n; k++) {
                bool holds = r[k].t - r[k].err <= root && root <= r[k].t + r[k].err;
                if ((r[k].flags & RL_ROOT_CERTIFIED) && !holds)
                    fail_msg("bias %g, noise %g, est %g, start %d: certified [%.17g, %.17g] misses ln 2", c.bias, c.noise,
                             s.est, start,
                             r[k].t - r[k].err, r[k].t + r[k].err);
                found |= holds;
            }
            if (!found)
                fail_msg("bias %g, noise %g, est %g, start %d: ln 2 lost (%d roots)", c.bias, c.noise, s.est, start, n);
        }
}

static void test_surfaces_agree(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++)
        run_case(&cases[c], 1200);
}

int main(void)
{
    seed = test_seed("test_accel_height");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_surfaces_agree),
        cmocka_unit_test(test_leaf_trusts_proofs_only),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
