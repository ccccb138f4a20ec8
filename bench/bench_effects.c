/* bench_effects.c: curved effects of Examples 1.11 (mirror in the Example
 * 1.7 surface, 21 points per edge) and 1.13 (refraction through the amber
 * ellipsoid, 50 points per edge), the start rule against fixed starts.
 *
 * Fixed starts: for 1.11 the book's 24 (x in {1,3,4,5,7,10}, z in
 * {1,3,5,7}: the scene's `book` effect); for 1.13, which gives none, the
 * same count, 6 x 4 over (t, tau) at the cells' centres.  For each: the
 * start grid, the source points (the N per edge and the refined ones at
 * breaks), the images found, seconds (best of REPS runs of the whole
 * effect: images, visibility, breaks to 1e-9, fragments) and images per
 * second.
 *
 *   usage: bench_effects          (run from the repository root)
 */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "rl_effect_eval.h"

#define REPS 3

static int count_images(const rl_fx_run *r)
{
    int n = 0;
    for (int i = 0; i < r->npoints; i++)
        n += r->points[i].nimgs;
    return n;
}

static int one(const rl_scene *s, int k, const char *label)
{
    double best = 1e300;
    rl_fx_run run;
    for (int rep = 0; rep < REPS; rep++) {
        char why[256] = "";
        double t0 = bench_now();
        if (rl_fx_run_eval(s, k, 0, 0, &run, why, sizeof why) != RL_OK) {
            fprintf(stderr, "bench_effects: %s: %s\n", label, why);
            return 1;
        }
        double t = bench_now() - t0;
        best = t < best ? t : best;
        if (rep + 1 < REPS)
            rl_fx_run_free(&run);
    }
    int n = count_images(&run);
    printf("%-34s %3d x %-3d %6d %8d %9.3f %12.0f\n", label, run.nu, run.nv, run.npoints, n, best, n / best);
    rl_fx_run_free(&run);
    return 0;
}

int main(void)
{
    rl_scene *s11, *s13;
    rl_diag d;
    if (rl_scene_load("scenes/example-1.11.rl", &s11, &d) != RL_OK ||
        rl_scene_load("scenes/example-1.13.rl", &s13, &d) != RL_OK) {
        fprintf(stderr, "bench_effects: run from the repository root (%s)\n", d.msg);
        return 1;
    }
    printf("%-34s %-9s %6s %8s %9s %12s\n", "effect / starts", "grid", "points", "images", "seconds", "images/s");
    int rc = one(s11, 1, "1.11 mirror, book's 24 starts");
    rc |= one(s11, 0, "1.11 mirror, start rule");
    /* 1.13 with a fixed 6 x 4 grid: the same effect with explicit starts */
    rl_effect *e = &s13->effects[0];
    rc |= one(s13, 0, "1.13 refraction, start rule");
    e->nstarts_u = 6, e->nstarts_v = 4;
    for (int i = 0; i < 6; i++)
        e->starts_u[i] = 3.14159265358979323846 * (i + 0.5) / 6;
    for (int j = 0; j < 4; j++)
        e->starts_v[j] = 2 * 3.14159265358979323846 * (j + 0.5) / 4;
    rc |= one(s13, 0, "1.13 refraction, fixed 6 x 4 starts");
    rl_scene_free(s11);
    rl_scene_free(s13);
    return rc;
}
