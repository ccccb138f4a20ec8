/* bench_param.c: ray / parametric-surface solvers on Example 1.8.
 *
 * Random rays aimed at points of the corrected Example 1.8 surface (some of
 * the aims lie past the domain, so some rays miss), the same rays for every
 * method.  For each method and eps in {1e-6, 1e-12}: rays per second
 * (median of 5 runs), point and interval evaluations per ray, and on how
 * many rays the first in-domain hit differs from the interval method's
 * (which finds every solution, so it is the reference).  Newton runs both
 * undamped (the book) and damped.  The surface is the test's hand-written
 * one (tests/test_param.c); it is repeated here because benchmarks link
 * the library only.
 *
 *   usage: bench_param [rays]     (default 400; RAYLAB_SEED sets the rays)
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"
#include "rl_param.h"

#define PI 3.14159265358979323846
#define MAXSOL 64
#define REPS 5

static void ex18_eval(void *c, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    (void)c;
    double r = 1 + u - sin(u), dr = 1 - cos(u);
    *p = rl_v3(r * cos(v), 1 - cos(u), -r * sin(v));
    if (pu)
        *pu = rl_v3(dr * cos(v), sin(u), -dr * sin(v));
    if (pv)
        *pv = rl_v3(-r * sin(v), 0, -r * cos(v));
}

static void ex18_eval_iv(void *c, rl_interval u, rl_interval v, rl_interval p[3],
                         rl_interval pu[3], rl_interval pv[3])
{
    (void)c;
    rl_interval r = rl_iv_add(rl_iv_point(1), rl_iv_sub(u, rl_iv_sin(u)));
    rl_interval dr = rl_iv_sub(rl_iv_point(1), rl_iv_cos(u));
    rl_interval cv = rl_iv_cos(v), sv = rl_iv_sin(v);
    p[0] = rl_iv_mul(r, cv);
    p[1] = dr;
    p[2] = rl_iv_neg(rl_iv_mul(r, sv));
    if (pu) {
        pu[0] = rl_iv_mul(dr, cv);
        pu[1] = rl_iv_sin(u);
        pu[2] = rl_iv_neg(rl_iv_mul(dr, sv));
    }
    if (pv) {
        pv[0] = rl_iv_neg(rl_iv_mul(r, sv));
        pv[1] = rl_iv_point(0);
        pv[2] = rl_iv_neg(rl_iv_mul(r, cv));
    }
}

static uint64_t rng = 88172645463325252ULL;

static double rnd(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

static double urange(double a, double b) { return a + (b - a) * rnd(); }

typedef struct ray { rl_vec3 q, V; } ray;

/* t of the first in-domain solution, NAN for a miss. */
static double first_hit(const rl_param_sol *s, int n)
{
    for (int i = 0; i < n; i++)
        if (!(s[i].flags & RL_PSOL_OUTSIDE))
            return s[i].t;
    return NAN;
}

int main(int argc, char **argv)
{
    int nrays = argc > 1 ? atoi(argv[1]) : 400;
    const char *env = getenv("RAYLAB_SEED");
    if (env)
        rng = strtoull(env, NULL, 0) | 1;
    if (nrays <= 0)
        return 2;
    rl_param_fn fn = {
        .eval = ex18_eval, .eval_iv = ex18_eval_iv, .ctx = NULL,
        .umin = 0.1 * PI, .umax = 1.4 * PI, .vmin = 0, .vmax = 1.5 * PI, .vperiod = 2 * PI,
    };
    ray *rays = malloc(sizeof *rays * (size_t)nrays);
    double *ref = malloc(sizeof *ref * (size_t)nrays);
    if (!rays || !ref)
        return 1;
    for (int k = 0; k < nrays; k++) {
        rl_vec3 aim, d;
        ex18_eval(NULL, urange(0, 1.5 * PI), urange(0, 2 * PI), &aim, NULL, NULL);
        double z = urange(-1, 1), a = urange(0, 2 * PI), s = sqrt(1 - z * z);
        d = rl_v3(s * cos(a), z, s * sin(a));
        rays[k].q = rl_v3_madd(aim, d, urange(3, 12));
        rays[k].V = rl_v3_scale(rl_v3_sub(aim, rays[k].q), urange(0.2, 2));
    }
    printf("bench_param: %d random rays at Example 1.8 (corrected), median of %d runs\n", nrays,
           REPS);
    printf("%-16s %7s %12s %12s %12s %10s %10s\n", "method", "eps", "rays/s", "evals/ray",
           "iv_evals/ray", "sols/ray", "1st-hit≠iv");
    static const double epss[] = {1e-6, 1e-12};
    for (int e = 0; e < 2; e++) {
        /* the reference first hits, from the interval method at this eps */
        for (int k = 0; k < nrays; k++) {
            rl_param_sol s[MAXSOL];
            rl_param_opts o = {.eps = epss[e]};
            int n = rl_param_interval.solve(&fn, rays[k].q, rays[k].V, 0, INFINITY, &o, s,
                                            MAXSOL, NULL);
            ref[k] = first_hit(s, n > 0 ? n : 0);
        }
        for (int m = 0; rl_param_methods[m]; m++) {
            const rl_param_method *M = rl_param_methods[m];
            for (int damped = 0; damped <= (M->run == rl_param_newton.run); damped++) {
                rl_param_opts o = {.eps = epss[e], .damped = damped};
                double times[REPS];
                rl_param_stats st = {0};
                long nsol = 0, disagree = 0;
                for (int r = 0; r < REPS; r++) {
                    rl_param_stats rst = {0};
                    long rsol = 0, rdis = 0;
                    double t0 = bench_now();
                    for (int k = 0; k < nrays; k++) {
                        rl_param_sol s[MAXSOL];
                        int n = M->solve(&fn, rays[k].q, rays[k].V, 0, INFINITY, &o, s, MAXSOL,
                                         &rst);
                        if (n < 0)
                            n = 0;
                        rsol += n;
                        double h = first_hit(s, n);
                        bool same = (isnan(h) && isnan(ref[k])) || fabs(h - ref[k]) <= 1e-4;
                        rdis += !same;
                    }
                    times[r] = bench_now() - t0;
                    st = rst;
                    nsol = rsol;
                    disagree = rdis;
                }
                qsort(times, REPS, sizeof *times, bench_cmp_double);
                char name[32];
                snprintf(name, sizeof name, "%s%s", M->name, damped ? "-damped" : "");
                printf("%-16s %7.0e %12.0f %12.1f %12.1f %10.2f %10ld\n", name, epss[e],
                       nrays / times[REPS / 2], (double)st.evals / nrays,
                       (double)st.iv_evals / nrays, (double)nsol / nrays, disagree);
            }
        }
    }
    free(rays);
    free(ref);
    return 0;
}
