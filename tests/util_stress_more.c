/* util_stress_more.c: the plane, refraction, secondary-ray, pole, thin-shell
 * and many-roots families (stress.h). */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "rl_optics.h"
#include "stress_impl.h"
#include "util.h"

static double scale_of(int i) { return i % 10 == 9 ? test_log_range(1e-150, 1e150) : test_log_range(1e-6, 1e6); }

/* Rays within 1e-15..1 of parallel to a plane. */
void stress_plane_case(stress_run *run, int i)
{
    double S = scale_of(i);
    rl_vec3 N = stress_unit_random(), p0 = rl_v3_scale(stress_unit_random(), S * test_uniform());
    rl_vec3 T = rl_v3_norm(rl_v3_cross(N, stress_unit_random()));
    double eps = (test_uniform() < 0.5 ? -1 : 1) * pow(10, -test_range(0, 15));
    double L = i % 10 == 8 ? test_log_range(1e-300, 1e300) : test_log_range(1e-6, 1e6);
    rl_ray r = {rl_v3_madd(p0, stress_unit_random(), S * test_range(0.1, 10)), rl_v3_scale(rl_v3_madd(T, N, eps), L)};
    rl_scene *s = stress_scene("object p {\n plane point %.17g %.17g %.17g normal %.17g %.17g %.17g\n}\n", p0.x, p0.y,
                               p0.z, N.x, N.y, N.z);
    rl_trace_opts o = {{0}, -INFINITY, false};
    rl_hit h[RL_MAX_HITS];
    int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, NULL);
    ref_roots ref = {0};
    double err;
    /* The plane is stored as parsed (the same doubles): reference from them. */
    rl_vec3 Np = s->objects[0].plane.N, P0 = s->objects[0].plane.p0;
    ref.t[0] = ref_plane_t(P0, Np, r.q, r.v, &err);
    ref.tq[0] = ref.t[0];
    ref.err[0] = err + DBL_EPSILON * fabs(ref.t[0]);  /* tq is the double t */
    ref.n = isfinite(ref.t[0]) ? 1 : 0;
    int match[2];
    stress_check_roots(run, i, r, h, n, &ref, match);
    rl_scene_free(s);
}

/* Refraction within 1e-15..1e-1 of the critical angle. */
void stress_tir_case(stress_run *run, int i)
{
    rl_vec3 N = rl_v3_scale(stress_unit_random(), test_log_range(1e-3, 1e3));
    rl_vec3 V = rl_v3_scale(stress_unit_random(), i % 10 == 9 ? test_log_range(1e-150, 1e150) : test_log_range(1e-3, 1e3));
    rl_vec3 nh = rl_v3_norm(N);
    double sina = rl_v3_len(rl_v3_cross(V, nh)) / rl_v3_len(V);
    if (!(sina > 1e-3))
        return;
    double n = (1 / sina) * (1 + (test_uniform() < 0.5 ? -1 : 1) * pow(10, -test_range(1, 15)));
    run->count.cases++;
    rl_vec3 R, M = rl_reflect(V, N);
    bool ok = rl_refract(V, N, n, &R);
    long double disc = ref_refract_disc(V, N, n);
    long double vv = (long double)rl_v3_len2(V);
    long double tol = 64 * DBL_EPSILON * vv * (1 + n * n);
    if (!(isfinite(M.x) && isfinite(M.y) && isfinite(M.z)) || fabs(rl_v3_len(M) / rl_v3_len(V) - 1) > 1e-14)
        stress_fail(run, i, "reflection: |M| / |V| = %.17g", rl_v3_len(M) / rl_v3_len(V));
    if (ok && !(isfinite(R.x) && isfinite(R.y) && isfinite(R.z)))
        stress_fail(run, i, "refracted direction not finite");
    if (ok && disc < -tol)
        stress_fail(run, i, "refracted where the exact discriminant is %Lg < 0", disc);
    if (!ok && disc > tol)
        stress_fail(run, i, "total reflection where the exact discriminant is %Lg > 0", disc);
    if (ok)
        run->count.hits++;
    else
        run->count.tangent++;  /* counted: total internal reflections */
}

/* The sphere's own first hit of a secondary ray: none for the reflected ray
 * (a convex body, left from outside), the far side for the refracted one. */
void stress_spawn_case(stress_run *run, int i, bool implicit)
{
    double S = implicit ? test_log_range(1e-3, 1e3) : scale_of(i);
    rl_vec3 c = rl_v3_scale(stress_unit_random(), S * test_uniform());
    rl_scene *s = implicit ? stress_scene("object s {\n implicit (x-%.17g)^2+(y-%.17g)^2+(z-%.17g)^2-%.17g\n"
                                          " box %.17g %.17g %.17g %.17g %.17g %.17g\n}\n",
                                          c.x, c.y, c.z, S * S, c.x - 2 * S, c.y - 2 * S, c.z - 2 * S, c.x + 2 * S,
                                          c.y + 2 * S, c.z + 2 * S)
                           : stress_scene("object s {\n sphere center %.17g %.17g %.17g radius %.17g\n}\n", c.x, c.y,
                                          c.z, S);
    rl_vec3 d = stress_unit_random();
    double off = i % 3 == 0 ? 1 - pow(10, -test_range(1, 12)) : test_uniform();
    rl_vec3 side = rl_v3_norm(rl_v3_cross(d, stress_unit_random()));
    rl_ray r = {rl_v3_madd(rl_v3_madd(c, side, off * S), d, -3 * S), rl_v3_scale(d, test_log_range(1e-3, 1e3))};
    rl_trace_opts o = {{0}, 0, true};
    rl_hit h, h2;
    if (rl_scene_first_hit(s, r, &o, &h, NULL) && stress_finite_hit(run, i, &h) &&
        !(h.flags & RL_HIT_NORMAL_UNDEFINED)) {
        run->count.cases++;
        rl_ray m = rl_hit_spawn(&h, rl_reflect(r.v, h.N));
        if (rl_scene_first_hit(s, m, &o, &h2, NULL))
            stress_fail(run, i, "reflected ray hits its convex sphere again at t %.3g (err %.3g)", h2.t, h.err);
        rl_vec3 R;
        if (rl_refract(r.v, h.N, 1 / 1.5, &R)) {
            rl_ray in = rl_hit_spawn(&h, R);
            bool again = rl_scene_first_hit(s, in, &o, &h2, NULL);
            if (again && rl_v3_len(rl_v3_sub(h2.p, h.p)) <= 4 * h.err + 4 * h2.err)
                stress_fail(run, i, "refracted ray finds its own entry point again (%.3g away, err %.3g)",
                            rl_v3_len(rl_v3_sub(h2.p, h.p)), h.err);
            run->count.hits += again;
        }
    }
    rl_scene_free(s);
}
