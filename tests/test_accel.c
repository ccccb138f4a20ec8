/* test_accel.c: the acceleration structures (rl_accel.h) never lose a root.
 *
 * Seeded random rays (aimed at points of the box, grazing along its floor
 * and top, starting inside) through the explicit Example 1.7 surface
 * (height pyramid) and the implicit glass torus (octree), each traced twice:
 * with the structure and with `accel off`.  Every root of one run must be a
 * root of the other within the two error bounds, first hits must agree the
 * same way, and every root must lie in a span the structure kept.  The
 * structure must also skip a real share of the rays' spans, or the test
 * would prove nothing.  The two roots make stress once lost replay on their
 * own (spans that meet at a shared end); roots on cell faces stay hits and
 * a first hit behind an undecided zone is still found; tangent roots stay
 * tangent (the judgement relative to the whole span); span_add must cover
 * every cell's span in whatever order they come; and the scene switch
 * parses, refuses other words, and is on when unset.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "accel_impl.h"
#include "ref.h"
#include "rl_accel.h"
#include "rl_geom.h"
#include "rl_trace.h"
#include "util.h"

static uint64_t seed;

static rl_ray random_ray(const rl_object *o, int k)
{
    rl_vec3 lo = o->bounds.lo, hi = o->bounds.hi, c = rl_v3_scale(rl_v3_add(lo, hi), 0.5);
    double R = rl_v3_len(rl_v3_sub(hi, lo));
    rl_vec3 p = rl_v3(test_range(lo.x, hi.x), test_range(lo.y, hi.y), test_range(lo.z, hi.z));
    rl_vec3 q;
    if (k % 3 == 0)  /* inside the box */
        q = rl_v3(test_range(lo.x, hi.x), test_range(lo.y, hi.y), test_range(lo.z, hi.z));
    else
        q = rl_v3_add(c, rl_v3(test_range(-R, R), test_range(-R, R), test_range(-R, R)));
    if (k % 5 == 1)  /* nearly level: long footprints, many cells */
        q.y = p.y + test_range(-1e-3, 1e-3) * R;
    rl_ray r = {q, rl_v3_scale(rl_v3_sub(p, q), test_log_range(1e-2, 1e2))};
    return r;
}

static bool same_root(const rl_hit *a, const rl_hit *b)
{
    return test_same_root(a, b, 1e-15);
}

/* Every certified root of `a` is a root of `b`. */
static void check_roots(const char *what, const rl_hit *a, int na, const rl_hit *b, int nb, int ray)
{
    if (test_lost_roots(what, a, na, b, nb, ray, seed))
        fail_msg("ray %d: a root %s (seed %llu)", ray, what, (unsigned long long)seed);
}

static bool in_spans(const rl_accel_span *s, int n, double t)
{
    for (int i = 0; i < n; i++)
        if (s[i].t0 <= t && t <= s[i].t1)
            return true;
    return false;
}

/* max_kept: the share of the rays' spans the structure may keep at most. */
static void run_scene(const char *path, int nrays, double max_kept)
{
    rl_scene *on, *off;
    rl_diag d;
    assert_int_equal(rl_scene_load(path, &on, &d), RL_OK);
    assert_int_equal(rl_scene_load(path, &off, &d), RL_OK);
    on->defaults.accel = 1;
    off->defaults.accel = -1;
    const rl_object *o = &on->objects[0];
    rl_accel_info info;
    assert_true(rl_accel_info_of(o, &info));
    double kept = 0, total = 0;
    for (int k = 0; k < nrays; k++) {
        rl_ray r = random_ray(o, k);
        rl_hit a[RL_MAX_HITS], b[RL_MAX_HITS], ha, hb;
        int na = rl_scene_line_roots(on, r, NULL, a, RL_MAX_HITS, NULL);
        int nb = rl_scene_line_roots(off, r, NULL, b, RL_MAX_HITS, NULL);
        check_roots("lost", b, nb, a, na, k);
        check_roots("made up", a, na, b, nb, k);
        rl_trace_opts first = {{0}, 0, true};
        bool fa = rl_scene_first_hit(on, r, &first, &ha, NULL), fb = rl_scene_first_hit(off, r, &first, &hb, NULL);
        if (fa != fb || (fa && !same_root(&ha, &hb)))
            fail_msg("ray %d: first hits differ (%d %.17g, %d %.17g; seed %llu)", k, fa, fa ? ha.t : 0, fb,
                     fb ? hb.t : 0, (unsigned long long)seed);
        double t0, t1;
        if (!rl_bounds_box_span(o->bounds.lo, o->bounds.hi, r, &t0, &t1) || t1 < 0)
            continue;
        t0 = fmax(t0, 0);
        rl_accel_span sp[RL_ACCEL_MAX_SPANS];
        int ns = rl_accel_spans(o, r, t0, t1, sp, RL_ACCEL_MAX_SPANS);
        assert_true(ns >= 0);
        for (int j = 0; j < nb; j++)
            if (b[j].obj == 0 && b[j].t >= t0 && !in_spans(sp, ns, b[j].t))
                fail_msg("ray %d: root t = %.17g outside the kept spans (seed %llu)", k, b[j].t,
                         (unsigned long long)seed);
        for (int j = 0; j < ns; j++)
            kept += sp[j].t1 - sp[j].t0;
        total += t1 - t0;
    }
    printf("%s: %s, %ld cells, %zu bytes, built in %.3g s; kept %.1f%% of the spans\n", path, info.type,
           info.cells, info.bytes, info.build_s, 100 * kept / total);
    assert_true(kept < max_kept * total);
    rl_scene_free(on);
    rl_scene_free(off);
}

static void test_height_keeps_roots(void **state)
{
    (void)state;
    run_scene("scenes/example-1.7.rl", 1500, 0.5);
}

static void test_octree_keeps_roots(void **state)
{
    (void)state;
    run_scene("scenes/glass-torus.rl", 1500, 0.9);  /* the tube fills much of its box */
}

/* The two roots make stress lost with the structures on (implicit family,
 * RAYLAB_SEED=20261213, cases 293 and 314): ellipsoids 1e6 times thinner
 * in z than across, whose h(t) is computed with so much cancellation that
 * the interval method can only report undecided zones around both roots.
 * The octree kept every cell with a root; but each kept span was solved on
 * its own, and the undecided zone of the span holding the second root,
 * which met the zone of the span before it at their shared end, was taken
 * for a root found twice and dropped.  Every reference root must be in a
 * hit or an undecided span, with the structures on as with them off. */
typedef struct lost_case {
    const char *object;
    double k[10];
    rl_ray r;
} lost_case;

static const lost_case lost_cases[] = {
    {"implicit 76804110495.520081*x^2+51820475611.730873*y^2+1.0994361884649996e+23*z^2+848409.43759542634*x"
     "+-469466.59707761527*y+7.3130285907203584e+17*z+1216086657186.238\n"
     " box -1.1679954889004095e-05 -2.9656311751826814e-06 -3.3258137136830834e-06 6.3354823027567512e-07"
     " 1.2025111844467384e-05 -3.3258034219422166e-06\n",
     {76804110495.520081, 51820475611.730873, 1.0994361884649996e+23, 0, 0, 0, 848409.43759542634,
      -469466.59707761527, 7.3130285907203584e+17, 1216086657186.238},
     {{-0x1.0270f3c13c4fdp-10, 0x1.c96dcd1692e3ap-11, -0x1.bdf66791ff724p-19},
      {0x1.75642b2af9f66p-1, -0x1.4bfea9bb2f3fap-1, -0x1.3826c2df5289ap-19}}},
    {"implicit 43289.484599525291*x^2+67191.582896989188*y^2+1.3217483600201506e+17*z^2+769.47078060524927*x"
     "+-1075.9865218532934*y+-1914881445950642*z+6935455838193.127\n"
     " box -2.1343104989031429 -1.6979936158382909 0.0072425280009725855 2.116535494471381 1.7140073258219188"
     " 0.0072449607213243639\n",
     {43289.484599525291, 67191.582896989188, 1.3217483600201506e+17, 0, 0, 0, 769.47078060524927,
      -1075.9865218532934, -1914881445950642, 6935455838193.127},
     {{-0x1.2a2d24acb6582p+4, 0x1.c158fc4c0ca5fp+7, 0x1.0943f8e67bd91p+10},
      {0x1.d28fffe533a0fp+11, -0x1.5fb352157a87fp+15, -0x1.9f40fe1230357p+17}}},
};

static bool covered(const rl_hit *h, int n, double t, double err)
{
    for (int k = 0; k < n; k++)
        if (fabs(h[k].t - t) <= h[k].err_t + err)
            return true;
    return false;
}

static void test_shared_end_keeps_zone(void **state)
{
    (void)state;
    int lost = 0;
    for (size_t c = 0; c < sizeof lost_cases / sizeof lost_cases[0]; c++) {
        const lost_case *lc = &lost_cases[c];
        char text[1024];
        snprintf(text, sizeof text, "object s {\n %s}\n", lc->object);
        rl_scene *s = test_scene(text);
        ref_roots ref;
        ref_quadric_roots(lc->k, lc->r.q, lc->r.v, &ref);
        assert_int_equal(ref.n, 2);
        assert_false(ref.ambiguous);
        rl_trace_opts o = {{0}, -INFINITY, false};
        for (int accel = -1; accel <= 1; accel += 2) {
            s->defaults.accel = accel;
            rl_hit h[RL_MAX_HITS];
            int n = rl_object_line_hits(s, 0, lc->r, &o, h, RL_MAX_HITS, NULL);
            for (int j = 0; j < ref.n; j++)
                if (!covered(h, n, ref.t[j], ref.err[j])) {
                    print_error("case %zu, accel %s: root t = %.17g lost (%d hits)\n", c, accel > 0 ? "on" : "off",
                                ref.t[j], n);
                    lost++;
                }
        }
        rl_scene_free(s);
    }
    assert_int_equal(lost, 0);
}

/* Roots exactly on cell faces (the box -2..2 cut in 32: faces at
 * multiples of 1/8), where the spans of two cells meet and neither side's
 * solve can look past the cut for a certain sign, and a first-hit query
 * behind an undecided zone (the pole of (x - 1) / (x - 0.2) at x = 0.2):
 * with the structures on, every root found as a hit with them off is a hit,
 * and the first hit is the same. */
static void test_face_roots_decided(void **state)
{
    (void)state;
    static const char *const objects[] = {
        "implicit (x - 1) / (x - 0.2)\n box -2 -2 -2 2 2 2\n",
        "implicit x^2 + y^2 + z^2 - 1\n box -2 -2 -2 2 2 2\n",
        "implicit (x - 0.5) * (y + 1.25)\n box -2 -2 -2 2 2 2\n",
    };
    static const rl_ray rays[] = {
        {{-3, 0.1, 0.1}, {1, 0, 0}}, {{-3, 0, 0}, {1, 0, 0}}, {{0.1, -3, 0.3}, {0, 1, 0}},
        {{-3, -3, 0.25}, {1, 1, 0}}, {{-3, -2.5, 0.125}, {2, 1, 0}},
    };
    int bad = 0;
    for (size_t i = 0; i < sizeof objects / sizeof objects[0]; i++) {
        char text[256];
        snprintf(text, sizeof text, "object s {\n %s}\n", objects[i]);
        rl_scene *on = test_scene(text), *off = test_scene(text);
        on->defaults.accel = 1;
        off->defaults.accel = -1;
        for (size_t j = 0; j < sizeof rays / sizeof rays[0]; j++) {
            rl_hit a[RL_MAX_HITS], b[RL_MAX_HITS], ha, hb;
            int na = rl_scene_line_roots(on, rays[j], NULL, a, RL_MAX_HITS, NULL);
            int nb = rl_scene_line_roots(off, rays[j], NULL, b, RL_MAX_HITS, NULL);
            for (int k = 0; k < nb; k++) {
                if (b[k].flags & RL_HIT_UNRESOLVED)
                    continue;
                bool hit = false;
                for (int m = 0; m < na && !hit; m++)
                    hit = !(a[m].flags & RL_HIT_UNRESOLVED) && same_root(&a[m], &b[k]);
                if (!hit) {
                    print_error("object %zu ray %zu: the hit at t = %.17g is no hit with accel on\n", i, j, b[k].t);
                    bad++;
                }
            }
            rl_trace_opts first = {{0}, 0, true};
            bool fa = rl_scene_first_hit(on, rays[j], &first, &ha, NULL);
            bool fb = rl_scene_first_hit(off, rays[j], &first, &hb, NULL);
            if (fa != fb || (fa && !same_root(&ha, &hb))) {
                print_error("object %zu ray %zu: first hits differ (%d %.17g, %d %.17g)\n", i, j, fa, fa ? ha.t : 0,
                            fb, fb ? hb.t : 0);
                bad++;
            }
        }
        rl_scene_free(on);
        rl_scene_free(off);
    }
    assert_int_equal(bad, 0);
}

/* The tangent judgement of rl_root_interval (a zone where h cannot be told
 * from 0 is tangent if under 2^-38 of the searched span) stays relative to
 * the whole span when the structure cuts it in cells' parts: make stress,
 * family multiple, case 193 at RAYLAB_SEED=20261213, g^2 of an ellipsoid,
 * whose two double roots accel off calls tangent and cells' parts left
 * undecided. */
static void test_tangent_judgement_whole_span(void **state)
{
    (void)state;
    rl_scene *s = test_scene(
        "object s {\n implicit (218.13711538693019*x^2+917.64076400696126*y^2+294.4560536547616*z^2"
        "+-24.828375963717544*x+159.21286616305827*y+34.462273078798113*z+7.6207857736067384)^2\n"
        " box -0.11898233833651384 -0.17250934652418209 -0.20991004200691424 0.23280238184298974"
        " -0.00099304396230949499 0.09287297433227984\n}\n");
    rl_ray r = {{0x1.8e63c4cb3f053p+4, 0x1.55c95c05cd131p+5, 0x1.4e1a6058fa3f6p+1},
                {-0x1.7447e922bcc5p+17, -0x1.40ad7b813d86p+18, -0x1.40818813c577ep+14}};
    rl_trace_opts o = {{0}, -INFINITY, false};
    int tangent[2] = {0, 0};
    for (int on = 0; on < 2; on++) {
        s->defaults.accel = on ? 1 : -1;
        rl_hit h[RL_MAX_HITS];
        int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, NULL);
        for (int k = 0; k < n; k++)
            tangent[on] += (h[k].flags & RL_HIT_TANGENT) && !(h[k].flags & RL_HIT_UNRESOLVED);
    }
    assert_int_equal(tangent[0], 2);
    assert_int_equal(tangent[1], tangent[0]);
    rl_scene_free(s);
}

/* [a, b] inside the union of the list's spans. */
static bool list_covers(const span_list *l, double a, double b)
{
    int i = 0;
    while (i < l->n && l->s[i].t1 < a)
        i++;
    if (i == l->n || l->s[i].t0 > a)
        return false;
    double end = l->s[i].t1;
    for (i++; end < b && i < l->n && l->s[i].t0 <= end; i++)
        end = fmax(end, l->s[i].t1);
    return end >= b;
}

/* span_add: whatever order the cells come in, the list stays sorted,
 * disjoint but for shared ends, inside the query's span, and covers every
 * span it was given.  Front to back is the traversal's order only up to the
 * widening of the cells' spans: where the ray cuts a sliver a few ulps long
 * off a cell, that cell's span may sort after a neighbour's and then begin
 * before the last span in the list. */
static void test_span_list_covers(void **state)
{
    (void)state;
    rl_accel_span s[RL_ACCEL_MAX_SPANS];
    span_list l = {s, 0, RL_ACCEL_MAX_SPANS, 0, 100, 100};
    span_add(&l, 10, 20);
    span_add(&l, 5, 6);  /* before the last one: not inside it */
    assert_true(list_covers(&l, 10, 20));
    assert_true(list_covers(&l, 5, 6));
    for (int run = 0; run < 2000; run++) {
        rl_accel_span in[64];
        int max = run % 4 == 0 ? 1 + run % 7 : RL_ACCEL_MAX_SPANS, m = 1 + run % 64;
        span_list r = {s, 0, max, test_range(-1, 1), test_range(99, 101), INFINITY};
        double t = test_range(-2, 2);
        for (int i = 0; i < m; i++) {
            t += test_range(-0.5, 2);  /* mostly front to back */
            in[i].t0 = t - test_range(0, 1) * (i % 5 == 0 ? 3 : 0.01);
            in[i].t1 = in[i].t0 + test_range(0, 3);
            span_add(&r, in[i].t0, in[i].t1);
        }
        assert_true(r.n <= max);
        for (int i = 0; i < r.n; i++) {
            assert_true(r.t0 <= s[i].t0 && s[i].t0 <= s[i].t1 && s[i].t1 <= r.t1);
            if (i > 0)
                assert_true(s[i - 1].t1 <= s[i].t0);
        }
        for (int i = 0; i < m; i++) {
            double a = fmax(in[i].t0, r.t0), b = fmin(in[i].t1, r.t1);
            if (a <= b && !list_covers(&r, a, b))
                fail_msg("run %d: span %d [%.17g, %.17g] not covered (seed %llu)", run, i, a, b,
                         (unsigned long long)seed);
        }
    }
}

/* The interval evaluations a line query costs with the scene's accel set
 * to `accel` (0: unset). */
static long iv_evals_with(rl_scene *s, int accel, rl_ray r)
{
    s->defaults.accel = accel;
    rl_hit h[RL_MAX_HITS];
    rl_trace_stats st = {0};
    rl_scene_line_roots(s, r, NULL, h, RL_MAX_HITS, &st);
    return st.iv_evals;
}

static void test_accel_switch(void **state)
{
    (void)state;
    /* Unset is on: the same work as `accel on`, not that of `accel off`. */
    rl_scene *u = test_scene("object a {\n  implicit x^2 + y^2 + z^2 - 1\n  box -2 -2 -2 2 2 2\n}\n");
    rl_ray r = {{-3, 0.3, 0.2}, {1, 0.1, 0.05}};
    long unset = iv_evals_with(u, 0, r), on = iv_evals_with(u, 1, r), off = iv_evals_with(u, -1, r);
    assert_int_equal(unset, on);
    assert_int_not_equal(on, off);
    rl_scene_free(u);
    rl_scene *s = test_scene("solver { accel off }\n"
                             "object a {\n  implicit x^2 + y^2 + z^2 - 1\n  box -2 -2 -2 2 2 2\n  accel on\n}\n");
    assert_int_equal(s->defaults.accel, -1);
    assert_int_equal(s->objects[0].solve.accel, 1);
    rl_scene_free(s);
    rl_diag d;
    rl_scene *bad = NULL;
    assert_int_not_equal(rl_scene_parse("solver { accel maybe }\n", "bad.rl", &bad, &d), RL_OK);
    assert_null(bad);
}

int main(void)
{
    seed = test_seed("test_accel");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_height_keeps_roots),
        cmocka_unit_test(test_octree_keeps_roots),
        cmocka_unit_test(test_shared_end_keeps_zone),
        cmocka_unit_test(test_face_roots_decided),
        cmocka_unit_test(test_tangent_judgement_whole_span),
        cmocka_unit_test(test_span_list_covers),
        cmocka_unit_test(test_accel_switch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
