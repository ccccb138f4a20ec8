/* test_cert_enclosures.c: the enclosures the certification stands on
 * (solver/effects/curved_cert.c), checked against difference quotients of
 * the point evaluators on seeded random boxes:
 *   - rl_expr_eval_iv2: the Hessian's enclosure over a box holds the
 *     difference quotient of the exact gradient at the box's centre;
 *   - the params entries' normal_iv (parametric, explicit, ellipsoid with
 *     cross terms): G is parallel to p_u x p_v at the centre, and the
 *     enclosures of G_u, G_v hold G's difference quotients there.
 * A quotient is accurate to about h, so each enclosure is widened by 1e-5
 * relative: far less than the boxes' own widths make them. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <cmocka.h>

#include "rl_expr.h"
#include "rl_surface.h"
#include "util.h"

#define H 1e-6
#define SLACK 1e-5

static bool holds(rl_interval a, double x)
{
    double t = SLACK * (1 + fabs(x));
    return a.lo - t <= x && x <= a.hi + t;
}

static void test_hessian_enclosure(void **state)
{
    (void)state;
    static const char *const exprs[] = {
        "exp(-0.02*(x^2 + z^2))*cos(x)*cos(0.5*z)", "sqrt(x^2 + z^2 + 1)/(2 + sin(x*z))",
        "atan2(z, x + 3) + pow(x + 2, 1.5)*log(z + 3)", "tan(0.3*x)*asin(0.2*z) + atan(x*z) - acos(0.1*x)",
        "x^3*z^-2 + abs(x - 5)"};
    const char *names[2] = {"x", "z"};
    rl_expr_env env = {names, 2, NULL, NULL};
    test_seed("hessian");
    for (size_t k = 0; k < sizeof exprs / sizeof *exprs; k++) {
        rl_expr *e;
        rl_diag d;
        assert_int_equal(rl_expr_parse(exprs[k], &env, &e, &d), RL_OK);
        for (int t = 0; t < 200; t++) {
            double c[2] = {test_range(-1.5, 1.5), test_range(0.5, 1.5)}, w = test_log_range(1e-4, 0.3);
            rl_interval box[2] = {rl_iv(c[0] - w, c[0] + w), rl_iv(c[1] - w, c[1] + w)}, g[2], h[4];
            rl_interval v = rl_expr_eval_iv2(e, box, g, h);
            double g0[2], gp[2];
            assert_true(holds(v, rl_expr_eval_grad(e, c, g0)));
            for (int j = 0; j < 2; j++) {
                double cp[2] = {c[0], c[1]};
                cp[j] += H;
                rl_expr_eval_grad(e, cp, gp);
                for (int i = 0; i < 2; i++) {
                    assert_true(holds(g[i], g0[i]));
                    double q = (gp[i] - g0[i]) / H;
                    if (!holds(h[2 * i + j], q))
                        fail_msg("%s: d2/d%s d%s = %g outside [%g, %g]", exprs[k], names[i], names[j], q,
                                 h[2 * i + j].lo, h[2 * i + j].hi);
                }
            }
        }
        rl_expr_free(e);
    }
}

static rl_vec3 mid_G(const rl_param_fn *fn, double u, double v, rl_interval Gu[3], rl_interval Gv[3])
{
    rl_interval G[3];
    fn->normal_iv(fn->ctx, rl_iv_point(u), rl_iv_point(v), G, Gu, Gv);
    return rl_v3(rl_iv_mid(G[0]), rl_iv_mid(G[1]), rl_iv_mid(G[2]));
}

/* G parallel to p_u x p_v, and G_u, G_v hold G's difference quotients. */
static void check_normal(const rl_param_fn *fn, const char *what)
{
    for (int t = 0; t < 300; t++) {
        double a = test_range(0.05, 0.95), b = test_range(0.05, 0.95), w = test_log_range(1e-4, 0.05);
        double u = fn->umin + (fn->umax - fn->umin) * a, v = fn->vmin + (fn->vmax - fn->vmin) * b;
        rl_vec3 p, pu, pv;
        fn->eval(fn->ctx, u, v, &p, &pu, &pv);
        rl_interval G[3], Gu[3], Gv[3], du[3], dv[3];
        rl_vec3 g = mid_G(fn, u, v, du, dv), N = rl_v3_cross(pu, pv);
        assert_true(rl_v3_len(rl_v3_cross(g, N)) <= 1e-9 * rl_v3_len(g) * rl_v3_len(N));
        fn->normal_iv(fn->ctx, rl_iv(u - w, u + w), rl_iv(v - w, v + w), G, Gu, Gv);
        rl_vec3 gu = rl_v3_scale(rl_v3_sub(mid_G(fn, u + H, v, du, dv), g), 1 / H);
        rl_vec3 gv = rl_v3_scale(rl_v3_sub(mid_G(fn, u, v + H, du, dv), g), 1 / H);
        double qu[3] = {gu.x, gu.y, gu.z}, qv[3] = {gv.x, gv.y, gv.z}, gg[3] = {g.x, g.y, g.z};
        for (int i = 0; i < 3; i++)
            if (!holds(G[i], gg[i]) || !holds(Gu[i], qu[i]) || !holds(Gv[i], qv[i]))
                fail_msg("%s at (%g, %g): component %d outside its enclosure", what, u, v, i);
    }
}

static void test_normal_enclosures(void **state)
{
    (void)state;
    rl_scene *sc = test_scene(
        "object p { parametric\n x = u*cos(v)\n y = 0.3*u^2 + sin(v)\n z = u*sin(v)*(1 + 0.1*u)\n u 0.5 2\n v 0 6 }\n"
        "object e { explicit y = exp(-0.02*(x^2 + z^2))*cos(x)*cos(0.5*z)\n box -12 -2 -12  12 2 12 }\n"
        "object q { quadric coeffs 0.6 0.9 1.4 0.2 -0.1 0.24 -0.1 0.05 -0.3 -0.8 }\n");
    test_seed("normal_iv");
    for (int k = 0; k < sc->nobjects; k++) {
        const rl_object *o = &sc->objects[k];
        rl_param_fn fn;
        assert_true(rl_surface_type_of(o->kind)->params(o, &fn));
        assert_non_null(fn.normal_iv);
        check_normal(&fn, o->name);
    }
    rl_scene_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hessian_enclosure),
        cmocka_unit_test(test_normal_enclosures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
