/* util_stress_hostile.c: poles, thin shells and hundreds of roots on one
 * ray (stress.h). */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "stress_impl.h"
#include "util.h"

/* Lines along x through the box [-2, 2]^3, at a random slant. */
static rl_ray x_ray(void)
{
    rl_ray r = {rl_v3(-3, test_range(-0.5, 0.5), test_range(-0.5, 0.5)),
                rl_v3(test_log_range(1e-3, 1e3), 0, 0)};
    r.v.y = r.v.x * test_range(-0.05, 0.05);
    return r;
}

static bool covers(const rl_hit *h, int n, double t)
{
    for (int k = 0; k < n; k++)
        if ((h[k].flags & RL_HIT_UNRESOLVED) && h[k].t - h[k].err_t <= t && t <= h[k].t + h[k].err_t)
            return true;
    return false;
}

/* 1/(x - a): no root at all, and the pole must be an undecided span;
 * (x - b)/(x - a): the root at x = b found, the pole a span, never a hit. */
void stress_pole_case(stress_run *run, int i)
{
    double a = test_range(-1.5, 1.5), b = test_range(-1.5, 1.5);
    bool with_root = i % 2 == 1 && fabs(a - b) > 1e-6;
    rl_scene *s = with_root ? stress_scene("object s {\n implicit (x-%.17g)/(x-%.17g)\n box -2 -2 -2 2 2 2\n}\n", b, a)
                            : stress_scene("object s {\n implicit 1/(x-%.17g)\n box -2 -2 -2 2 2 2\n}\n", a);
    rl_ray r = x_ray();
    rl_trace_opts o = {{0}, -INFINITY, false};
    rl_hit h[RL_MAX_HITS];
    int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, NULL);
    ref_roots ref = {0};
    if (with_root) {
        ref.n = 1;
        ref.t[0] = (b - r.q.x) / r.v.x;
        ref.tq[0] = ((__float128)b - r.q.x) / r.v.x;
        ref.err[0] = 2 * DBL_EPSILON * fabs(ref.t[0]);
    }
    int match[2];
    stress_check_roots(run, i, r, h, n, &ref, match);
    double tp = (a - r.q.x) / r.v.x;
    if (!covers(h, n, tp))
        stress_fail(run, i, "the pole at t %.17g is not reported undecided (%d results)", tp, n);
    rl_scene_free(s);
}

/* (r^2 - 1)^2 - s^2 with s = m 2^-k exact: four roots where r^2 = 1 +- s. */
void stress_thin_case(stress_run *run, int i)
{
    double sh = ldexp(floor(test_range(1, 1024)), -(int)test_range(20, 50));
    rl_scene *s = stress_scene("object s {\n implicit (x^2+y^2+z^2-1)^2-%.17g\n box -2 -2 -2 2 2 2\n}\n", sh * sh);
    rl_ray r = x_ray();
    rl_trace_opts o = {{0}, -INFINITY, false};
    rl_hit h[RL_MAX_HITS];
    int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, NULL);
    /* Two spheres; their roots checked one sphere at a time. */
    for (int k = 0; k < 2; k++) {
        double kk[10] = {1, 1, 1, 0, 0, 0, 0, 0, 0, -(1 + (k ? sh : -sh))};
        ref_roots ref;
        ref_quadric_roots(kk, r.q, r.v, &ref);
        for (int j = 0; j < ref.n; j++) {
            bool ok = false;
            for (int m = 0; m < n; m++)
                ok |= fabs(h[m].t - ref.t[j]) <= h[m].err_t + ref.err[j];
            run->count.roots++;
            if (!ok && !ref.ambiguous)
                stress_fail(run, i, "thin shell (s = %.3g): root t %.17g lost", sh, ref.t[j]);
        }
    }
    for (int m = 0; m < n; m++) {
        stress_finite_hit(run, i, &h[m]);
        if (h[m].flags & RL_HIT_UNRESOLVED)
            run->count.spans++;
        else
            run->count.hits++;
    }
    run->count.cases++;
    rl_scene_free(s);
}

/* sin(K x) on a ray along x: K (4/pi) roots, far beyond RL_MAX_HITS; the
 * list keeps what fits and reports the rest of the ray undecided. */
void stress_many_roots_case(stress_run *run, int i)
{
    double K = test_range(200, 2000);
    rl_scene *s = stress_scene("object s {\n implicit sin(%.17g*x)\n box -2 -2 -2 2 2 2\n}\n", K);
    rl_ray r = {rl_v3(-3, 0.25, 0.25), rl_v3(1, 0, 0)};
    rl_trace_opts o = {{0}, -INFINITY, false};
    rl_hit h[RL_MAX_HITS];
    int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, NULL);
    run->count.cases++;
    int last = n - 1;
    if (n != RL_MAX_HITS || !(h[last].flags & RL_HIT_UNRESOLVED) || !(h[last].t + h[last].err_t >= 5 - 1e-9))
        stress_fail(run, i, "%d results for ~%d roots: the cap is not reported up to the box's end", n,
                    (int)(4 * K / 3.14159));
    else
        run->count.capped++;
    for (int k = 0; k < n; k++) {
        if (!stress_finite_hit(run, i, &h[k]) || (h[k].flags & RL_HIT_UNRESOLVED))
            continue;
        run->count.hits++;
        long double x = (long double)h[k].p.x, m = roundl(x * K / 3.14159265358979323846264L);
        long double xr = m * 3.14159265358979323846264L / K;
        if (!(fabsl(x - xr) <= h[k].err + 1e-15L))
            stress_fail(run, i, "root x %.17g is %Lg from k pi / K (err %.3g)", h[k].p.x, fabsl(x - xr), h[k].err);
    }
    rl_scene_free(s);
}
