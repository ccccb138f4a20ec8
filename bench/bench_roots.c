/* bench_roots.c: rays per second and function evaluations per ray for every
 * method in rl_root_methods[], at eps = 1e-6 and 1e-12, on random rays at the
 * Example 1.7 surface y = exp(-0.02 (x^2 + z^2)) cos x cos(z/2), each ray cut
 * to its span inside the box |x|, |z| <= 12, -2 <= y <= 2.  All roots on the
 * span are wanted (SPEC section 2, step 1).  march and bisect use dt = 0.05
 * (they can step over close pairs; interval cannot).  "missed" counts roots
 * interval found that the method did not.
 *
 *   make bench   (or: build/bench/bench_roots)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"
#include "rl_expr.h"
#include "rl_root.h"
#include "rl_vec.h"

#define NRAYS 2000
#define MAXR 64

/* h(t) = y - f(x, z) along each ray: the adapter the surfaces use. */
typedef rl_expr_ray ray_fn;

static bool box_span(rl_vec3 q, rl_vec3 V, double *t0, double *t1)
{
    const double qs[3] = {q.x, q.y, q.z}, vs[3] = {V.x, V.y, V.z}, lim[3] = {12, 2, 12};
    double a = 0, b = INFINITY;
    for (int i = 0; i < 3; i++) {
        if (vs[i] == 0) {
            if (fabs(qs[i]) > lim[i])
                return false;
            continue;
        }
        double u = (-lim[i] - qs[i]) / vs[i], w = (lim[i] - qs[i]) / vs[i];
        a = fmax(a, fmin(u, w));
        b = fmin(b, fmax(u, w));
    }
    *t0 = a;
    *t1 = b;
    return a < b;
}

int main(void)
{
    static const char *const vars[] = {"x", "z"};
    rl_expr_env env = {vars, 2, NULL, NULL};
    rl_expr *f;
    rl_diag d = {0};
    if (rl_expr_parse("exp(-0.02*(x^2+z^2))*cos(x)*cos(0.5*z)", &env, &f, &d) != RL_OK)
        return 1;
    static ray_fn rays[NRAYS];
    static double span[NRAYS][2];
    int n = 0;
    srand(11);
    while (n < NRAYS) {
        rl_vec3 q = rl_v3(-12 + 24.0 * rand() / RAND_MAX, 1.5 + 0.5 * rand() / RAND_MAX, -12 + 24.0 * rand() / RAND_MAX);
        rl_vec3 aim = rl_v3(-12 + 24.0 * rand() / RAND_MAX, -1 + 1.5 * rand() / RAND_MAX, -12 + 24.0 * rand() / RAND_MAX);
        ray_fn r = {f, true, {q, rl_v3_norm(rl_v3_sub(aim, q))}, NULL};
        if (!box_span(r.r.q, r.r.v, &span[n][0], &span[n][1]))
            continue;
        rays[n++] = r;
    }
    printf("%d random rays at the Example 1.7 surface, all roots on each span\n", NRAYS);
    printf("%-9s %7s %12s %12s %12s %10s %8s\n", "method", "eps", "rays/s", "evals/ray", "iv_evals/ray",
           "roots/ray", "missed");
    const double epss[2] = {1e-6, 1e-12};
    static int ref_n[NRAYS];
    static double ref_t[NRAYS][MAXR];
    for (int k = 0; k < 2; k++) {
        /* interval first: its roots are the reference for "missed". */
        for (int pass = 0; pass < 2; pass++)
            for (int mi = 0; rl_root_methods[mi]; mi++) {
                const rl_root_method *m = rl_root_methods[mi];
                if ((pass == 0) != (m == &rl_root_interval))
                    continue;
                rl_root_opts o = {0.05, epss[k], 0, 0, false, 0};
                long evals = 0, ivs = 0, roots = 0, missed = 0;
                double t = bench_now();
                for (int i = 0; i < NRAYS; i++) {
                    rl_root_fn fn = rl_expr_ray_fn(&rays[i]);
                    rl_root r[MAXR];
                    rl_root_stats s;
                    int nr = m->solve(&fn, span[i][0], span[i][1], &o, r, MAXR, &s);
                    evals += s.evals;
                    ivs += s.iv_evals;
                    roots += nr;
                    if (pass == 0) {
                        ref_n[i] = nr;
                        for (int j = 0; j < nr; j++)
                            ref_t[i][j] = r[j].t;
                    } else {
                        for (int j = 0; j < ref_n[i]; j++) {
                            bool hit = false;
                            for (int l = 0; l < nr; l++)
                                hit |= fabs(r[l].t - ref_t[i][j]) < 1e-4;
                            missed += !hit;
                        }
                    }
                }
                t = bench_now() - t;
                printf("%-9s %7.0e %12.0f %12.1f %12.1f %10.3f %8ld\n", m->name, epss[k], NRAYS / t,
                       (double)evals / NRAYS, (double)ivs / NRAYS, (double)roots / NRAYS, missed);
            }
    }
    rl_expr_free(f);
    return 0;
}
