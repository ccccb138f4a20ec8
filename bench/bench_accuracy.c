/* bench_accuracy.c: `raylab rays` against independent extended-precision
 * references, on random rays generated at run time.
 *
 * Nothing here calls raylab's solver: every reference is written from the
 * surface's definition, in __float128 (113-bit, arithmetic from libgcc, a
 * Newton square root: no libquadmath) for the ellipsoid and in long double
 * (x87, 64-bit mantissa, with expl/cosl/sinl/acosl) for the rest.  The rays
 * go to the real CLI through a temporary file and popen; its output is
 * compared line by line.
 *
 *   Example 1.9 (ellipsoid radii 1 2 3, centre [0 -1 -1]): the quadratic
 *     36x^2 + 9(y+1)^2 + 4(z+1)^2 - 36 on the line, in __float128 (products
 *     of doubles are exact there), cancellation-free roots.  Tangency of a
 *     line: delta = d / (36 a) = 1 - rho^2, rho the distance of the line from
 *     the centre in the coordinates where the ellipsoid is the unit sphere.
 *   Example 1.7 (explicit height field in the box |x|,|z| <= 12,
 *     |y| <= 1.5): h(t) = y(t) - f(x(t), z(t)) scanned over the ray's span in
 *     the box with a spatial step of 5e-3 (the features are ~3 long), every
 *     sign change bisected to the last bit, every sampled dip of |h|
 *     minimised (golden section) so close root pairs and touches are found.
 *   Example 1.8 (corrected and as printed): both are x = rx(u) cos v,
 *     y = 1 - cos u, z = -rz(u) sin v, so a point of the line is on the
 *     unbounded surface iff its y gives u and (x/rx)^2 + (z/rz)^2 = 1.  The
 *     ray is parametrised by u itself, t(u) = (1 - cos u - qy) / vy (smooth
 *     through the fold at u = pi where y = 1 - cos u turns), and
 *     F(u) = (x/rx)^2 + (z/rz)^2 - 1 is scanned over the part of
 *     [0.1pi, 1.4pi] whose t lies in the ray's span in the surface's bounding
 *     cylinder, steps of at most 1e-3 in u and 5e-3 along the ray; then
 *     v = atan2(-z/rz, x/rx) in [0, 2pi) must be <= 1.5pi.  Horizontal rays
 *     (vy = 0) solve the two circles (ellipses) of constant y in closed form.
 *     The generator never makes 0 < |vy|/|V| < 1e-7, where t(u) would lose
 *     digits (reference point error ~ 1e-19 |V| / |vy|).
 *
 * Criteria (SPEC acceptance; exit 1 when one fails):
 *   1.9: relative t error <= 1e-12 on every ray both call a hit; hit/miss
 *        agreement on every ray with |delta| > 1e-9.
 *   1.7, 1.8: default method: no missed first hit, hit point within 1e-9 of
 *        the reference's, on every ray out of the tangency band.  The band
 *        matches 1.9's |delta| <= 1e-9, where a crossing has
 *        |cos(V, N)| = sqrt(delta) <= 3.2e-5: a missed root is in it when
 *        its own |cos| is; an extra hit when raylab's point is within 1e-9
 *        of the surface with |cos| <= 3.2e-5 there (a touch) or the
 *        reference found a touch before its first crossing.  Disagreements
 *        in the band are counted and shown, not failed.  The as-printed 1.8
 *        surface is measured the same way and reported, but it is not an
 *        acceptance criterion.
 *   Disagreements are classed: missed (raylab's first hit is later, or a
 *   miss), extra (earlier, on the surface), off-surface (raylab's point is
 *   more than 1e-9 from the surface: an inaccurate root).  Each failure
 *   prints the `raylab intersect` command that reproduces it.
 *
 *   usage: bench_accuracy [N]    (N rays for 1.7 and 1.8, 4N for 1.9;
 *                                 default 3000)
 *          bench_accuracy --sweep DIR [N]   time against error (acc_pareto.c;
 *                                 N rays a surface, default 400)
 *   RAYLAB (binary, default build/raylab), RAYLAB_SEED (default: from the
 *   clock; always printed), RAYLAB_SCENES (default scenes); ACC_SHOW (how
 *   many failures to print per scene, default 8) and ACC_KIND (print only
 *   rays of one class: 0 aimed, 1 grazing, 2 inside, 3 flat, 4 far,
 *   5 random).
 */
#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"

typedef long double ld;
typedef __float128 qd;

#define PI 3.14159265358979323846
#define PIL 3.141592653589793238462643383279502884L
#define MAXROOT 64
static int SHOW = 8;
static int show_kind = -1;

/* ---------------------------------------------------------------- random */

static uint64_t rng;

static uint64_t rng_next(void)
{
    uint64_t z = (rng += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double rnd(void) { return (double)(rng_next() >> 11) * 0x1.0p-53; }
static double urange(double a, double b) { return a + (b - a) * rnd(); }
static double logu(double a, double b) { return exp(urange(log(a), log(b))); }
static double sgn_rnd(void) { return rnd() < 0.5 ? -1 : 1; }

typedef struct v3 { double x, y, z; } v3;

static v3 mk(double x, double y, double z) { return (v3){x, y, z}; }
static v3 add(v3 a, v3 b) { return mk(a.x + b.x, a.y + b.y, a.z + b.z); }
static v3 sub(v3 a, v3 b) { return mk(a.x - b.x, a.y - b.y, a.z - b.z); }
static v3 scl(v3 a, double s) { return mk(a.x * s, a.y * s, a.z * s); }
static double dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static double len(v3 a) { return sqrt(dot(a, a)); }
static v3 unit(v3 a) { return scl(a, 1 / len(a)); }

static v3 rnd_dir(void)
{
    double z = urange(-1, 1), a = urange(0, 2 * PI), s = sqrt(1 - z * z);
    return mk(s * cos(a), z, s * sin(a));
}

/* A random unit vector orthogonal to n. */
static v3 rnd_tangent(v3 n)
{
    n = unit(n);
    for (;;) {
        v3 d = rnd_dir();
        v3 t = sub(d, scl(n, dot(d, n)));
        if (len(t) > 0.1)
            return unit(t);
    }
}

/* --------------------------------------------------------------- rays, CLI */

enum { K_AIMED, K_GRAZE, K_INSIDE, K_FLAT, K_FAR, K_RANDOM, K_BOOK, NKIND };
static const char *kind_name[NKIND] = {"aimed", "grazing", "inside", "flat", "far", "random", "book"};

typedef struct ray { double q[3], v[3]; int kind; } ray;
typedef struct cli_hit { bool hit; double t, p[3], n[3]; } cli_hit;

static ray mkray(v3 q, v3 v, int kind) { return (ray){{q.x, q.y, q.z}, {v.x, v.y, v.z}, kind}; }

static double child_cpu(void)
{
    struct rusage u;
    getrusage(RUSAGE_CHILDREN, &u);
    return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

/* Run `$RAYLAB rays SCENE ARGS` on the rays; fill out[] from its lines and
 * *cpu (may be NULL) with the CPU seconds of the process.  Returns false
 * (with a message) unless it printed exactly one valid line per ray and
 * exited 0. */
static bool run_raylab_with(const char *scene, const char *args, const ray *r, int n, cli_hit *out, double *cpu)
{
    const char *bin = getenv("RAYLAB");
    const char *tmp = getenv("TMPDIR");
    char path[4096], cmd[8192];
    snprintf(path, sizeof path, "%s/bench_accuracy.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) {
        perror("bench_accuracy: mkstemp");
        return false;
    }
    FILE *f = fdopen(fd, "w");
    for (int i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", r[i].q[0], r[i].q[1], r[i].q[2],
                r[i].v[0], r[i].v[1], r[i].v[2]);
    if (fclose(f) != 0) {
        perror("bench_accuracy: writing rays");
        remove(path);
        return false;
    }
    snprintf(cmd, sizeof cmd, "'%s' rays '%s' %s < '%s'", bin && *bin ? bin : "build/raylab", scene, args,
             path);
    double c0 = child_cpu();
    FILE *p = popen(cmd, "r");
    if (!p) {
        perror("bench_accuracy: popen");
        remove(path);
        return false;
    }
    char *line = NULL;
    size_t cap = 0;
    int k = 0;
    bool ok = true;
    while (getline(&line, &cap, p) > 0) {
        if (k >= n) {
            ok = false;
            continue;
        }
        cli_hit *h = &out[k++];
        memset(h, 0, sizeof *h);
        if (!strncmp(line, "miss", 4))
            continue;
        char *s = line, *e;
        if (strncmp(s, "hit ", 4)) {
            fprintf(stderr, "bench_accuracy: line %d: unexpected '%.40s'\n", k, line);
            ok = false;
            continue;
        }
        s += 4;
        while (*s && *s != ' ')
            s++; /* the object's name */
        double v[7];
        for (int j = 0; j < 7; j++) {
            v[j] = strtod(s, &e);
            if (e == s) {
                fprintf(stderr, "bench_accuracy: line %d: short hit line\n", k);
                ok = false;
            }
            s = e;
        }
        h->hit = true;
        h->t = v[0];
        memcpy(h->p, v + 1, sizeof h->p);
        memcpy(h->n, v + 4, sizeof h->n);
    }
    free(line);
    int st = pclose(p);
    if (cpu)
        *cpu = child_cpu() - c0;
    remove(path);
    if (st != 0 || k != n) {
        fprintf(stderr, "bench_accuracy: '%s' exited %d after %d of %d lines\n", cmd, st, k, n);
        return false;
    }
    return ok;
}

static bool run_raylab(const char *scene, const ray *r, int n, cli_hit *out)
{
    return run_raylab_with(scene, "", r, n, out, NULL);
}

static double p99(double *v, int n)
{
    if (n == 0)
        return 0;
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return v[(int)(0.99 * (n - 1))];
}

static void print_ray(const char *scene, const ray *r)
{
    printf("      raylab intersect %s --ray %.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", scene, r->q[0],
           r->q[1], r->q[2], r->v[0], r->v[1], r->v[2]);
}

/* ------------------------------------------------- Example 1.9 reference */

static qd q_abs(qd x) { return x < 0 ? -x : x; }

static qd q_sqrt(qd x)
{
    if (x <= 0)
        return 0;
    qd y = sqrtl((ld)x);
    for (int i = 0; i < 3; i++)
        y = (y + x / y) / 2;
    return y;
}

typedef struct ell_ref { bool hit; qd t; double delta; } ell_ref;

/* First root t >= 0 of 36x^2 + 9(y+1)^2 + 4(z+1)^2 - 36 on q + V t. */
static ell_ref ell_reference(const ray *r)
{
    qd qx = r->q[0], qy = (qd)r->q[1] + 1, qz = (qd)r->q[2] + 1;
    qd vx = r->v[0], vy = r->v[1], vz = r->v[2];
    qd a = 36 * vx * vx + 9 * vy * vy + 4 * vz * vz;
    qd b = 36 * qx * vx + 9 * qy * vy + 4 * qz * vz;
    qd c = 36 * qx * qx + 9 * qy * qy + 4 * qz * qz - 36;
    qd d = b * b - a * c;
    ell_ref e = {false, 0, (double)(d / (36 * a))};
    if (d < 0)
        return e;
    qd s = q_sqrt(d);
    qd k = -(b + (b >= 0 ? s : -s));
    qd t1 = k / a, t2 = k != 0 ? c / k : t1;
    if (t1 > t2) {
        qd w = t1;
        t1 = t2;
        t2 = w;
    }
    if (t1 >= 0)
        e.hit = true, e.t = t1;
    else if (t2 >= 0)
        e.hit = true, e.t = t2;
    return e;
}

static const v3 ell_c = {0, -1, -1}, ell_r = {1, 2, 3};

static v3 ell_point(v3 n) { return mk(ell_c.x + ell_r.x * n.x, ell_c.y + ell_r.y * n.y, ell_c.z + ell_r.z * n.z); }

static v3 ell_grad(v3 p)
{
    return mk(72 * p.x, 18 * (p.y + 1), 8 * (p.z + 1));
}

static int gen_ellipsoid(ray *r, int n)
{
    int k = 0;
    r[k++] = mkray(mk(6, 0, 0), mk(-4, 0, 1), K_BOOK);
    while (k < n) {
        double pick = rnd(), scale = logu(1e-2, 1e2);
        v3 q, v;
        int kind;
        if (pick < 0.4) { /* from 3..15 away at a point of a box around the body */
            kind = K_AIMED;
            q = add(ell_c, scl(rnd_dir(), urange(3, 15)));
            v3 aim = mk(urange(-1.2, 1.2), urange(-3.4, 1.4), urange(-4.4, 2.4));
            v = scl(sub(aim, q), scale);
        } else if (pick < 0.65) { /* tangent at a surface point, pushed off by eps */
            kind = K_GRAZE;
            v3 p = ell_point(rnd_dir()), g = unit(ell_grad(p)), tg = rnd_tangent(g);
            double eps = rnd() < 0.1 ? 0 : sgn_rnd() * logu(1e-15, 1e-2);
            p = add(p, scl(g, eps));
            q = sub(p, scl(tg, urange(1, 10)));
            v = scl(tg, scale);
        } else if (pick < 0.75) { /* from inside */
            kind = K_INSIDE;
            v3 n0 = scl(rnd_dir(), urange(0, 0.95));
            q = ell_point(n0);
            v = scl(rnd_dir(), scale);
        } else if (pick < 0.9) { /* from 1e2..1e5 away */
            kind = K_FAR;
            q = add(ell_c, scl(rnd_dir(), logu(1e2, 1e5)));
            v3 aim = mk(urange(-1.2, 1.2), urange(-3.4, 1.4), urange(-4.4, 2.4));
            v = scl(sub(aim, q), scale / len(sub(aim, q)));
        } else { /* any line near the body */
            kind = K_RANDOM;
            q = mk(urange(-20, 20), urange(-20, 20), urange(-20, 20));
            v = scl(rnd_dir(), scale);
        }
        r[k++] = mkray(q, v, kind);
    }
    return k;
}

/* Returns the number of criterion failures. */
static int check_ellipsoid(const char *dir, int n)
{
    char scene[4096];
    snprintf(scene, sizeof scene, "%s/example-1.9.rl", dir);
    ray *r = malloc(sizeof *r * (size_t)n);
    cli_hit *h = malloc(sizeof *h * (size_t)n);
    ell_ref *e = malloc(sizeof *e * (size_t)n);
    double *errs = malloc(sizeof *errs * (size_t)n);
    n = gen_ellipsoid(r, n);
    for (int i = 0; i < n; i++)
        e[i] = ell_reference(&r[i]);
    if (!(e[0].hit && fabs((double)e[0].t - 1.42155779534724) < 1e-14)) {
        printf("ellipsoid reference disagrees with the book's t = 1.42155779534724\n");
        return 1;
    }
    if (!run_raylab(scene, r, n, h))
        return 1;
    printf("\nExample 1.9 (%s): %d rays; err = |t - t_ref| / t_ref; band = |delta| <= 1e-9\n",
           scene, n);
    printf("%-8s %6s %6s %6s %8s %8s %10s %10s %10s %10s %10s\n", "rays", "n", "ref", "raylab",
           "hm-out", "hm-band", "max err", "p99 err", "max err", "max band", "max angle");
    printf("%-8s %6s %6s %6s %8s %8s %10s %10s %10s %10s %10s\n", "", "", "hits", "hits", "", "",
           "(all)", "(all)", "out band", "err", "normal");
    int fails = 0, shown = 0;
    for (int kind = 0; kind <= NKIND; kind++) {
        int cnt = 0, refh = 0, rlh = 0, dis_out = 0, dis_in = 0, ne = 0;
        double maxe = 0, maxe_out = 0, maxe_in = 0, maxang = 0;
        for (int i = 0; i < n; i++) {
            if (kind < NKIND && r[i].kind != kind)
                continue;
            cnt++;
            refh += e[i].hit;
            rlh += h[i].hit;
            bool band = fabs(e[i].delta) <= 1e-9;
            if (e[i].hit != h[i].hit) {
                band ? dis_in++ : dis_out++;
                if (!band && kind == NKIND) {
                    fails++;
                    if (shown++ < SHOW) {
                        printf("    FAIL hit/miss: ref %s, raylab %s, delta %.3g, ref t %.17g\n",
                               e[i].hit ? "hit" : "miss", h[i].hit ? "hit" : "miss", e[i].delta,
                               (double)e[i].t);
                        print_ray(scene, &r[i]);
                    }
                }
                continue;
            }
            if (!e[i].hit)
                continue;
            double err = (double)(q_abs((qd)h[i].t - e[i].t) / e[i].t);
            errs[ne++] = err;
            if (err > maxe)
                maxe = err;
            if (band && err > maxe_in)
                maxe_in = err;
            if (!band && err > maxe_out)
                maxe_out = err;
            qd t = e[i].t;
            v3 p = mk((double)(r[i].q[0] + t * r[i].v[0]), (double)(r[i].q[1] + t * r[i].v[1]),
                      (double)(r[i].q[2] + t * r[i].v[2]));
            v3 g = unit(ell_grad(p)), hn = mk(h[i].n[0], h[i].n[1], h[i].n[2]);
            double ang = atan2(len(mk(g.y * hn.z - g.z * hn.y, g.z * hn.x - g.x * hn.z,
                                      g.x * hn.y - g.y * hn.x)),
                               dot(g, hn));
            if (ang > maxang)
                maxang = ang;
            if (kind == NKIND && err > 1e-12) {
                fails++;
                if (shown++ < SHOW) {
                    printf("    FAIL t: rel err %.3g, delta %.3g, ref t %.17g, raylab t %.17g\n", err,
                           e[i].delta, (double)e[i].t, h[i].t);
                    print_ray(scene, &r[i]);
                }
            }
        }
        if (!cnt)
            continue;
        printf("%-8s %6d %6d %6d %8d %8d %10.2e %10.2e %10.2e %10.2e %10.2e\n",
               kind < NKIND ? kind_name[kind] : "all", cnt, refh, rlh, dis_out, dis_in, maxe,
               p99(errs, ne), maxe_out, maxe_in, maxang);
    }
    printf("criterion (t err <= 1e-12 on every common hit; no hit/miss disagreement out of band): %s\n",
           fails ? "FAIL" : "pass");
    free(r);
    free(h);
    free(e);
    free(errs);
    return fails;
}

/* ------------------------------------------- 1-D scan for 1.7 and 1.8 */

/* F(s) and the size of its terms (for a relative "touch" threshold). */
typedef ld (*fn1)(const void *ctx, ld s, ld *scale);
/* The next step from s. */
typedef ld (*stepfn)(const void *ctx, ld s);

typedef struct root1 { ld s; bool touch; } root1;

static ld bisect(fn1 f, const void *c, ld lo, ld hi, ld flo)
{
    for (int i = 0; i < 200; i++) {
        ld m = lo + (hi - lo) / 2;
        if (m <= lo || m >= hi)
            break;
        ld fm = f(c, m, NULL);
        if (fm == 0)
            return m;
        if ((fm < 0) == (flo < 0))
            lo = m, flo = fm;
        else
            hi = m;
    }
    return lo + (hi - lo) / 2;
}

static int push(root1 *out, int n, ld s, bool touch)
{
    if (n < MAXROOT)
        out[n] = (root1){s, touch};
    return n + 1;
}

/* Minimise sg * F over [a, b] (golden section); if it goes through zero the
 * two crossings are bisected, if it reaches zero within 1e-15 of its terms
 * it is a touch. */
static int dip(fn1 f, const void *c, ld a, ld b, ld sg, root1 *out, int n)
{
    const ld g = 0.6180339887498948482L;
    ld a0 = a, b0 = b, fa = f(c, a, NULL);
    ld x1 = b - g * (b - a), x2 = a + g * (b - a), sc;
    ld f1 = sg * f(c, x1, NULL), f2 = sg * f(c, x2, NULL);
    for (int i = 0; i < 160 && b - a > 0; i++) {
        ld m = f1 < f2 ? x1 : x2, fm = f1 < f2 ? f1 : f2;
        if (fm < 0) {
            n = push(out, n, bisect(f, c, a0, m, fa), false);
            return push(out, n, bisect(f, c, m, b0, sg * fm), false);
        }
        if (f1 < f2) {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - g * (b - a);
            f1 = sg * f(c, x1, NULL);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + g * (b - a);
            f2 = sg * f(c, x2, NULL);
        }
    }
    ld m = f1 < f2 ? x1 : x2, fm = f(c, m, &sc);
    if (fabsl(fm) <= 1e-15L * sc)
        n = push(out, n, m, true);
    return n;
}

/* Roots of f on [a, b]: sign changes, and close pairs or touches in sampled
 * dips of |f|.  Returns the count (may exceed MAXROOT: then out[] is full). */
static int scan(fn1 f, stepfn step, const void *c, ld a, ld b, root1 *out, int n)
{
    ld s0 = a, f0 = f(c, a, NULL), s1 = 0, f1 = 0;
    bool have1 = false;
    if (f0 == 0)
        n = push(out, n, a, false);
    for (ld s = a; s < b;) {
        ld sn = s + step(c, s);
        if (sn > b || sn <= s)
            sn = b;
        ld fn = f(c, sn, NULL);
        ld fs = have1 ? f1 : f0, ss = have1 ? s1 : s0;
        if (fn == 0)
            n = push(out, n, sn, false);
        else if (fs != 0 && (fn < 0) != (fs < 0))
            n = push(out, n, bisect(f, c, ss, sn, fs), false);
        else if (have1 && f0 != 0 && f1 != 0 && (f0 < 0) == (f1 < 0) && (f1 < 0) == (fn < 0) &&
                 fabsl(f1) <= fabsl(f0) && fabsl(f1) <= fabsl(fn))
            n = dip(f, c, s0, sn, f1 < 0 ? -1 : 1, out, n);
        if (have1)
            s0 = s1, f0 = f1;
        s1 = sn, f1 = fn, have1 = true;
        s = sn;
    }
    return n;
}

/* A reference solution on the ray. */
typedef struct sol { ld t, u, v; bool touch, in; double cosang, edge; } sol;

static int cmp_sol(const void *a, const void *b)
{
    ld x = ((const sol *)a)->t, y = ((const sol *)b)->t;
    return (x > y) - (x < y);
}

/* Report of one scene of 1.7 / 1.8 kind. */
typedef struct sc_ref {
    bool hit, ambiguous; /* ambiguous: an in-domain touch before the first crossing */
    ld t, p[3], n[3];
    double cosang, edge;
} sc_ref;

static sc_ref first_of(sol *s, int n, const ray *r)
{
    sc_ref o;
    memset(&o, 0, sizeof o);
    qsort(s, (size_t)n, sizeof *s, cmp_sol);
    for (int i = 0; i < n; i++) {
        if (s[i].t < 0 || !s[i].in)
            continue;
        if (s[i].touch) {
            o.ambiguous = true;
            continue;
        }
        o.hit = true;
        o.t = s[i].t;
        for (int k = 0; k < 3; k++)
            o.p[k] = r->q[k] + s[i].t * (ld)r->v[k];
        o.cosang = s[i].cosang;
        o.edge = s[i].edge;
        break;
    }
    return o;
}

/* ------------------------------------------------- Example 1.7 reference */

typedef struct lray { ld q[3], v[3]; } lray;

static lray to_l(const ray *r)
{
    lray l;
    for (int k = 0; k < 3; k++)
        l.q[k] = r->q[k], l.v[k] = r->v[k];
    return l;
}

static ld f17(ld x, ld z, ld *fx, ld *fz)
{
    ld g = expl(-0.02L * (x * x + z * z)), c1 = cosl(x), c2 = cosl(0.5L * z);
    if (fx) {
        *fx = g * (-0.04L * x * c1 * c2 - sinl(x) * c2);
        *fz = g * (-0.04L * z * c1 * c2 - 0.5L * c1 * sinl(0.5L * z));
    }
    return g * c1 * c2;
}

static ld h17(const void *c, ld t, ld *scale)
{
    const lray *l = c;
    ld y = l->q[1] + l->v[1] * t, f = f17(l->q[0] + l->v[0] * t, l->q[2] + l->v[2] * t, NULL, NULL);
    if (scale)
        *scale = fabsl(y) + fabsl(f) + 1;
    return y - f;
}

static ld step17(const void *c, ld t)
{
    const lray *l = c;
    (void)t;
    return 5e-3L / sqrtl(l->v[0] * l->v[0] + l->v[1] * l->v[1] + l->v[2] * l->v[2]);
}

/* The ray's parameter span in the box (t >= 0); false when it misses it. */
static bool box_span(const lray *l, const ld lo[3], const ld hi[3], ld *t0, ld *t1)
{
    ld a = 0, b = INFINITY;
    for (int k = 0; k < 3; k++) {
        if (l->v[k] == 0) {
            if (l->q[k] < lo[k] || l->q[k] > hi[k])
                return false;
            continue;
        }
        ld u = (lo[k] - l->q[k]) / l->v[k], w = (hi[k] - l->q[k]) / l->v[k];
        if (u > w) {
            ld x = u;
            u = w;
            w = x;
        }
        if (u > a)
            a = u;
        if (w < b)
            b = w;
    }
    *t0 = a;
    *t1 = b;
    return a <= b;
}

static sc_ref ref17(const ray *r)
{
    static const ld lo[3] = {-12, -1.5L, -12}, hi[3] = {12, 1.5L, 12};
    lray l = to_l(r);
    root1 rt[MAXROOT];
    sol s[MAXROOT];
    ld t0, t1;
    int n = 0;
    if (box_span(&l, lo, hi, &t0, &t1))
        n = scan(h17, step17, &l, t0, t1, rt, 0);
    if (n > MAXROOT)
        n = MAXROOT;
    for (int i = 0; i < n; i++) {
        ld t = rt[i].s, fx, fz;
        f17(l.q[0] + l.v[0] * t, l.q[2] + l.v[2] * t, &fx, &fz);
        ld N[3] = {-fx, 1, -fz};
        ld vn = N[0] * l.v[0] + N[1] * l.v[1] + N[2] * l.v[2];
        ld nn = sqrtl(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        ld vv = sqrtl(l.v[0] * l.v[0] + l.v[1] * l.v[1] + l.v[2] * l.v[2]);
        s[i] = (sol){t, 0, 0, rt[i].touch, true, (double)(fabsl(vn) / (nn * vv)), 1};
    }
    sc_ref o = first_of(s, n, r);
    if (o.hit) {
        ld fx, fz;
        f17(o.p[0], o.p[2], &fx, &fz);
        ld nn = sqrtl(fx * fx + 1 + fz * fz);
        o.n[0] = -fx / nn, o.n[1] = 1 / nn, o.n[2] = -fz / nn;
    }
    return o;
}

static ld f17d(double x, double z) { return f17(x, z, NULL, NULL); }

static int gen17(ray *r, int n)
{
    int k = 0;
    r[k++] = mkray(mk(10, 1, 0), mk(-2, -0.1, -0.2), K_BOOK);
    while (k < n) {
        double pick = rnd(), scale = logu(0.1, 10);
        v3 q, v;
        int kind;
        if (pick < 0.4) { /* from above at a point of the surface */
            kind = K_AIMED;
            q = mk(urange(-20, 20), urange(1.6, 15), urange(-20, 20));
            double x = urange(-12, 12), z = urange(-12, 12);
            v = scl(sub(mk(x, (double)f17d(x, z), z), q), scale);
        } else if (pick < 0.65) {
            kind = K_GRAZE;
            double x = urange(-11, 11), z = urange(-11, 11);
            ld fx, fz;
            v3 p = mk(x, (double)f17(x, z, &fx, &fz), z);
            v3 nn = unit(mk(-(double)fx, 1, -(double)fz)), tg = rnd_tangent(nn);
            double eps = rnd() < 0.1 ? 0 : sgn_rnd() * logu(1e-12, 1e-2);
            p = add(p, scl(nn, eps));
            q = sub(p, scl(tg, urange(0.5, 5)));
            v = scl(tg, scale);
        } else if (pick < 0.8) {
            kind = K_INSIDE;
            q = mk(urange(-12, 12), urange(-1.5, 1.5), urange(-12, 12));
            v = scl(rnd_dir(), scale);
        } else {
            kind = K_FLAT; /* nearly horizontal through the box */
            q = mk(urange(-12, 12), urange(-1.2, 1.2), urange(-12, 12));
            double a = urange(0, 2 * PI), e = rnd() < 0.1 ? 0 : sgn_rnd() * logu(1e-7, 1e-1);
            v = scl(mk(cos(a), e, sin(a)), scale);
        }
        r[k++] = mkray(q, v, kind);
    }
    return k;
}

/* ------------------------------------------------- Example 1.8 reference */

typedef struct s18 { lray l; bool printed; } s18;

static void radii18(bool printed, ld u, ld *rx, ld *rz)
{
    ld w = u - sinl(u);
    *rx = 1 + w;
    *rz = printed ? w : 1 + w;
}

static ld t_of_u(const lray *l, ld u) { return (1 - cosl(u) - l->q[1]) / l->v[1]; }

static ld F18(const void *c, ld u, ld *scale)
{
    const s18 *s = c;
    ld rx, rz, t = t_of_u(&s->l, u);
    radii18(s->printed, u, &rx, &rz);
    ld X = (s->l.q[0] + s->l.v[0] * t) / rx, Z = (s->l.q[2] + s->l.v[2] * t) / rz;
    if (scale)
        *scale = X * X + Z * Z + 1;
    return X * X + Z * Z - 1;
}

static ld step18(const void *c, ld u)
{
    const s18 *s = c;
    const ld *v = s->l.v;
    ld V = sqrtl(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    ld dtdu = fabsl(sinl(u) / v[1]) * V; /* distance along the ray per unit u */
    ld h = 1e-3L;
    if (dtdu * h > 5e-3L)
        h = 5e-3L / dtdu;
    return h < 1e-15L ? 1e-15L : h;
}

static void fill18(const s18 *s, ld t, ld u, sol *o)
{
    const lray *l = &s->l;
    ld rx, rz, drx, drz;
    radii18(s->printed, u, &rx, &rz);
    drx = drz = 1 - cosl(u);
    ld X = l->q[0] + l->v[0] * t, Z = l->q[2] + l->v[2] * t;
    ld v = atan2l(-Z / rz, X / rx);
    if (v < 0)
        v += 2 * PIL;
    ld cv = cosl(v), sv = sinl(v);
    ld pu[3] = {drx * cv, sinl(u), -drz * sv}, pv[3] = {-rx * sv, 0, -rz * cv};
    ld N[3] = {pu[1] * pv[2] - pu[2] * pv[1], pu[2] * pv[0] - pu[0] * pv[2],
               pu[0] * pv[1] - pu[1] * pv[0]};
    ld nn = sqrtl(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    ld vv = sqrtl(l->v[0] * l->v[0] + l->v[1] * l->v[1] + l->v[2] * l->v[2]);
    ld vn = N[0] * l->v[0] + N[1] * l->v[1] + N[2] * l->v[2];
    o->t = t;
    o->u = u;
    o->v = v;
    o->in = u >= 0.1L * PIL && u <= 1.4L * PIL && v <= 1.5L * PIL;
    o->cosang = (double)(fabsl(vn) / (nn * vv));
    ld pul = sqrtl(pu[0] * pu[0] + pu[1] * pu[1] + pu[2] * pu[2]);
    ld e1 = fminl(fabsl(u - 0.1L * PIL), fabsl(u - 1.4L * PIL)) * pul;
    ld e2 = fminl(fminl(v, fabsl(v - 1.5L * PIL)), 2 * PIL - v) * rx;
    o->edge = (double)fminl(e1, e2);
}

static void normal18(bool printed, ld u, ld v, ld n[3])
{
    ld rx, rz;
    radii18(printed, u, &rx, &rz);
    ld d = 1 - cosl(u), cv = cosl(v), sv = sinl(v);
    ld pu[3] = {d * cv, sinl(u), -d * sv}, pv[3] = {-rx * sv, 0, -rz * cv};
    ld N[3] = {pu[1] * pv[2] - pu[2] * pv[1], pu[2] * pv[0] - pu[0] * pv[2],
               pu[0] * pv[1] - pu[1] * pv[0]};
    ld nn = sqrtl(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int k = 0; k < 3; k++)
        n[k] = N[k] / nn;
}

static sc_ref ref18(const ray *r, bool printed)
{
    s18 s = {to_l(r), printed};
    const lray *l = &s.l;
    const ld umin = 0.1L * PIL, umax = 1.4L * PIL, ymin = 1 - cosl(umin);
    ld rmax, rz;
    radii18(printed, umax, &rmax, &rz);
    rmax *= 1.01L;
    sol so[MAXROOT];
    int ns = 0;
    /* span in the cylinder of radius rmax, t >= 0 */
    ld ta = 0, tb = INFINITY;
    ld a = l->v[0] * l->v[0] + l->v[2] * l->v[2], b = l->q[0] * l->v[0] + l->q[2] * l->v[2];
    ld c = l->q[0] * l->q[0] + l->q[2] * l->q[2] - rmax * rmax;
    sc_ref none;
    memset(&none, 0, sizeof none);
    if (a == 0) {
        if (c > 0)
            return none;
    } else {
        ld d = b * b - a * c;
        if (d < 0)
            return none;
        ld sd = sqrtl(d);
        ta = fmaxl(ta, (-b - sd) / a);
        tb = fminl(tb, (-b + sd) / a);
    }
    if (l->v[1] == 0) { /* horizontal: the curves of constant y */
        ld y = l->q[1];
        if (y < ymin || y > 2)
            return none;
        ld ua = acosl(1 - y), us[2] = {ua, 2 * PIL - ua};
        for (int j = 0; j < 2; j++) {
            ld u = us[j];
            if (u < umin || u > umax)
                continue;
            ld rx, rz2;
            radii18(printed, u, &rx, &rz2);
            ld A = l->v[0] * l->v[0] / (rx * rx) + l->v[2] * l->v[2] / (rz2 * rz2);
            ld B = l->q[0] * l->v[0] / (rx * rx) + l->q[2] * l->v[2] / (rz2 * rz2);
            ld C = l->q[0] * l->q[0] / (rx * rx) + l->q[2] * l->q[2] / (rz2 * rz2) - 1;
            ld D = B * B - A * C;
            if (D < 0 || A == 0)
                continue;
            ld sd = sqrtl(D), k = -(B + (B >= 0 ? sd : -sd));
            ld t1 = k / A, t2 = k != 0 ? C / k : t1;
            fill18(&s, t1, u, &so[ns++]);
            fill18(&s, t2, u, &so[ns++]);
            so[ns - 1].touch = so[ns - 2].touch = D <= 1e-15L * B * B;
        }
        sc_ref o = first_of(so, ns, r);
        for (int i = 0; o.hit && i < ns; i++)
            if (so[i].t == o.t)
                normal18(printed, so[i].u, so[i].v, o.n);
        return o;
    }
    ld y1 = l->q[1] + l->v[1] * ta, y2 = l->q[1] + l->v[1] * tb;
    if (tb == INFINITY)
        y2 = l->v[1] > 0 ? 2 : ymin;
    ld ylo = fmaxl(fminl(y1, y2), 0), yhi = fminl(fmaxl(y1, y2), 2);
    if (ylo > 2 || yhi < ymin || ta > tb)
        return none;
    /* u with y(u) in [ylo, yhi]: one range through pi when yhi reaches 2 */
    ld ranges[2][2];
    int nr = 0;
    ld ua_lo = fmaxl(umin, acosl(1 - ylo)), ua_hi = fminl(PIL, acosl(1 - yhi));
    ld ub_lo = fmaxl(PIL, 2 * PIL - acosl(1 - yhi)), ub_hi = fminl(umax, 2 * PIL - acosl(1 - ylo));
    if (yhi >= 2) {
        ranges[nr][0] = ua_lo, ranges[nr++][1] = ub_hi;
    } else {
        if (ua_lo < ua_hi)
            ranges[nr][0] = ua_lo, ranges[nr++][1] = ua_hi;
        if (ub_lo < ub_hi)
            ranges[nr][0] = ub_lo, ranges[nr++][1] = ub_hi;
    }
    for (int j = 0; j < nr; j++) {
        /* pad by a few steps so a root at the span's end is bracketed */
        ld lo = fmaxl(umin, ranges[j][0] - 4 * step18(&s, ranges[j][0]));
        ld hi = fminl(umax, ranges[j][1] + 4 * step18(&s, ranges[j][1]));
        root1 rt[MAXROOT];
        int n = scan(F18, step18, &s, lo, hi, rt, 0);
        if (n > MAXROOT)
            n = MAXROOT;
        for (int i = 0; i < n && ns < MAXROOT; i++) {
            fill18(&s, t_of_u(l, rt[i].s), rt[i].s, &so[ns]);
            so[ns++].touch = rt[i].touch;
        }
    }
    sc_ref o = first_of(so, ns, r);
    if (o.hit)
        for (int i = 0; i < ns; i++)
            if (so[i].t == o.t)
                normal18(printed, so[i].u, so[i].v, o.n);
    return o;
}

static v3 p18(bool printed, double u, double v)
{
    ld rx, rz;
    radii18(printed, u, &rx, &rz);
    return mk((double)(rx * cosl(v)), 1 - cos(u), (double)(-rz * sinl(v)));
}

static int gen18(ray *r, int n, bool printed)
{
    int k = 0;
    r[k++] = mkray(mk(-8, 0, 8), mk(4, 0.5, -4), K_BOOK);
    while (k < n) {
        double pick = rnd(), scale = logu(0.1, 10);
        v3 q, v;
        int kind;
        if (pick < 0.4) { /* at a point of the surface, some past the domain */
            kind = K_AIMED;
            q = add(mk(0, 1, 0), scl(rnd_dir(), urange(6, 20)));
            v = scl(sub(p18(printed, urange(0, 1.5 * PI), urange(0, 2 * PI)), q), scale);
        } else if (pick < 0.65) {
            kind = K_GRAZE;
            double u = urange(0.1 * PI, 1.4 * PI), vv = urange(0, 1.5 * PI);
            ld nn[3];
            normal18(printed, u, vv, nn);
            v3 p = p18(printed, u, vv), N = mk((double)nn[0], (double)nn[1], (double)nn[2]);
            v3 tg = rnd_tangent(N);
            if (fabs(tg.y) < 1e-7)
                continue;
            double eps = rnd() < 0.1 ? 0 : sgn_rnd() * logu(1e-12, 1e-2);
            p = add(p, scl(N, eps));
            q = sub(p, scl(tg, urange(0.5, 6)));
            v = scl(tg, scale);
        } else if (pick < 0.8) {
            kind = K_INSIDE;
            double a = urange(0, 2 * PI), rr = urange(0, 3);
            q = mk(rr * cos(a), urange(0, 2), rr * sin(a));
            v = scl(rnd_dir(), scale);
        } else {
            kind = K_FLAT;
            q = add(mk(0, 0, 0), scl(rnd_dir(), urange(6, 12)));
            q.y = urange(0, 2.1);
            v3 aim = mk(urange(-3, 3), 0, urange(-3, 3));
            v = sub(aim, q);
            v.y = 0;
            v = unit(v);
            v.y = rnd() < 0.1 ? 0 : sgn_rnd() * logu(1e-7, 1e-1);
            v = scl(v, scale);
        }
        r[k++] = mkray(q, v, kind);
    }
    return k;
}

/* ------------------------------------------------------ 1.7 / 1.8 checks */

/* Distance of a point from the unbounded surface (first order: residual over
 * gradient) and |cos| of the angle between the ray and the surface's normal
 * there; the reference's formulas, used to say whether a point raylab
 * reports lies on the surface and how grazing the ray is there. */
static void onsurf(int which, const double p[3], const double V[3], double *dist, double *cosang)
{
    ld N[3], F, G;
    if (which == 0) {
        ld fx, fz, f = f17(p[0], p[2], &fx, &fz);
        N[0] = -fx, N[1] = 1, N[2] = -fz;
        F = p[1] - f;
        G = sqrtl(1 + fx * fx + fz * fz);
    } else {
        bool printed = which == 2;
        ld y = p[1] < 0 ? 0 : p[1] > 2 ? 2 : p[1], ua = acosl(1 - y), us[2] = {ua, 2 * PIL - ua};
        F = INFINITY, G = 1;
        for (int j = 0; j < 2; j++) {
            ld rx, rz;
            radii18(printed, us[j], &rx, &rz);
            ld X = p[0] / rx, Z = p[2] / rz, Fj = X * X + Z * Z - 1;
            ld Gj = 2 * sqrtl(X * X / (rx * rx) + Z * Z / (rz * rz));
            if (fabsl(Fj) / Gj < fabsl(F) / G) {
                F = Fj, G = Gj;
                ld v = atan2l(-Z, X);
                normal18(printed, us[j], v < 0 ? v + 2 * PIL : v, N);
            }
        }
        if (p[1] < 0 || p[1] > 2) /* off the y range: at least that far */
            F = fmaxl(fabsl(F), G * fabsl(p[1] - y));
    }
    ld nn = sqrtl(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    ld vv = sqrtl((ld)V[0] * V[0] + (ld)V[1] * V[1] + (ld)V[2] * V[2]);
    *dist = (double)(fabsl(F) / G);
    *cosang = (double)(fabsl(N[0] * V[0] + N[1] * V[1] + N[2] * V[2]) / (nn * vv));
}

typedef sc_ref (*reffn)(const ray *r, int which);

static sc_ref ref17w(const ray *r, int which) { (void)which; return ref17(r); }
static sc_ref ref18w(const ray *r, int which) { return ref18(r, which == 2); }

/* Tangency band, matching 1.9's |delta| <= 1e-9: there the crossing's
 * |cos| = sqrt(delta) <= 3.2e-5. */
#define BAND_COS 3.2e-5
#define BAND_DIST 1e-9

enum { D_OK, D_MISSED, D_EXTRA, D_OFF };
static const char *dname[] = {"ok", "missed first hit", "extra hit (earlier than the reference's)",
                              "hit point off the surface"};

/* which: 0 = 1.7, 1 = 1.8, 2 = 1.8 as printed.  Returns failures. */
static int check_numeric(const char *dir, int which, int n)
{
    static const char *file[] = {"example-1.7.rl", "example-1.8.rl", "example-1.8-as-printed.rl"};
    static const double book_t[] = {4.553155, 1.744, 1.878766};
    static const double book_tol[] = {5e-7, 5e-4, 5e-7};
    char scene[4096];
    snprintf(scene, sizeof scene, "%s/%s", dir, file[which]);
    ray *r = malloc(sizeof *r * (size_t)n);
    cli_hit *h = malloc(sizeof *h * (size_t)n);
    sc_ref *e = malloc(sizeof *e * (size_t)n);
    double *dists = malloc(sizeof *dists * (size_t)n);
    reffn ref = which == 0 ? ref17w : ref18w;
    n = which == 0 ? gen17(r, n) : gen18(r, n, which == 2);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int i = 0; i < n; i++)
        e[i] = ref(&r[i], which);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (!(e[0].hit && fabsl(e[0].t - book_t[which]) <= book_tol[which])) {
        printf("%s: the reference's book ray t = %.17g, the book says %.17g\n", scene,
               (double)e[0].t, book_t[which]);
        return 1;
    }
    if (!run_raylab(scene, r, n, h))
        return 1;
    printf("\nExample %s (%s): %d rays, reference %.1f s; dist = |p - p_ref|;\n"
           "  band: the reference's crossing or raylab's point has |cos(V, N)| <= %.1e\n"
           "  (and raylab's point is within %.0e of the surface)\n",
           which == 0 ? "1.7" : which == 1 ? "1.8" : "1.8 as printed", scene, n,
           (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec), BAND_COS, BAND_DIST);
    printf("%-8s %6s %6s %6s %7s %7s %7s %6s %10s %10s %10s %10s\n", "rays", "n", "ref", "raylab",
           "missed", "extra", "offsurf", "band", "max dist", "p99 dist", "max dist", "max angle");
    printf("%-8s %6s %6s %6s %7s %7s %7s %6s %10s %10s %10s %10s\n", "", "", "hits", "hits", "", "",
           "", "", "(all)", "(all)", "out band", "normal");
    int fails = 0, shown = 0;
    for (int kind = 0; kind <= NKIND; kind++) {
        int cnt = 0, refh = 0, rlh = 0, cls[4] = {0}, band_n = 0, nd = 0;
        double maxd = 0, maxd_out = 0, maxang = 0;
        for (int i = 0; i < n; i++) {
            if (kind < NKIND && r[i].kind != kind)
                continue;
            cnt++;
            refh += e[i].hit;
            rlh += h[i].hit;
            int d = D_OK;
            double dist = 0, sd = 0, scos = 1;
            if (h[i].hit)
                onsurf(which, h[i].p, r[i].v, &sd, &scos);
            if (e[i].hit && h[i].hit) {
                ld d2 = 0, dn = 0;
                for (int k = 0; k < 3; k++) {
                    d2 += (h[i].p[k] - e[i].p[k]) * (h[i].p[k] - e[i].p[k]);
                    dn += h[i].n[k] * e[i].n[k];
                }
                dist = (double)sqrtl(d2);
                dists[nd++] = dist;
                /* atan2 of |cross| and |dot|: acos near 1 would report the
                 * rounding of unit vectors (1e-16) as an angle of 1e-8 */
                ld cx = h[i].n[1] * e[i].n[2] - h[i].n[2] * e[i].n[1];
                ld cy = h[i].n[2] * e[i].n[0] - h[i].n[0] * e[i].n[2];
                ld cz = h[i].n[0] * e[i].n[1] - h[i].n[1] * e[i].n[0];
                double ang = (double)atan2l(sqrtl(cx * cx + cy * cy + cz * cz), fabsl(dn));
                if (ang > maxang)
                    maxang = ang;
                if (dist > 1e-9)
                    d = sd > BAND_DIST ? D_OFF : h[i].t > e[i].t ? D_MISSED : D_EXTRA;
            } else if (e[i].hit) {
                d = D_MISSED;
            } else if (h[i].hit) {
                d = sd > BAND_DIST ? D_OFF : D_EXTRA;
            }
            /* a missed root counts as tangent by its own angle; an extra hit
             * by raylab's point (a touch: on the surface, grazing); an
             * inaccurate point by either */
            bool ref_tan = e[i].hit && e[i].cosang <= BAND_COS;
            bool rl_tan = h[i].hit && sd <= BAND_DIST && scos <= BAND_COS;
            bool band = d == D_MISSED ? ref_tan
                        : d == D_EXTRA ? rl_tan || e[i].ambiguous
                                       : ref_tan || rl_tan;
            if (dist > maxd)
                maxd = dist;
            if (!band && dist > maxd_out)
                maxd_out = dist;
            if (d == D_OK)
                continue;
            if (band) {
                band_n++;
                continue;
            }
            cls[d]++;
            if (kind == NKIND) {
                fails++;
                if (shown++ < SHOW && (show_kind < 0 || show_kind == r[i].kind)) {
                    printf("    FAIL %s [%s]: reference %s t %.17g (|cos| %.2g), raylab %s t %.17g "
                           "(%.2g off the surface, |cos| %.2g), dist %.3g\n",
                           dname[d], kind_name[r[i].kind], e[i].hit ? "hit" : "miss",
                           e[i].hit ? (double)e[i].t : NAN, e[i].cosang,
                           h[i].hit ? "hit" : "miss", h[i].hit ? h[i].t : NAN, sd, scos, dist);
                    print_ray(scene, &r[i]);
                }
            }
        }
        if (!cnt)
            continue;
        printf("%-8s %6d %6d %6d %7d %7d %7d %6d %10.2e %10.2e %10.2e %10.2e\n",
               kind < NKIND ? kind_name[kind] : "all", cnt, refh, rlh, cls[D_MISSED], cls[D_EXTRA],
               cls[D_OFF], band_n, maxd, p99(dists, nd), maxd_out, maxang);
    }
    printf("criterion (no missed first hit; every hit within 1e-9 of the reference's; out of "
           "band): %s%s\n",
           fails ? "FAIL" : "pass", which == 2 ? " (informational: not an acceptance criterion)" : "");
    free(r);
    free(h);
    free(e);
    free(dists);
    return which == 2 ? 0 : fails;
}

/* The time-against-error sweep shares the references above, so it is one
 * program with them. */
#include "acc_pareto.c"

int main(int argc, char **argv)
{
    bool sweep = argc > 2 && !strcmp(argv[1], "--sweep");
    int n = sweep ? (argc > 3 ? atoi(argv[3]) : 400) : argc > 1 ? atoi(argv[1]) : 3000;
    if (n < 2) {
        fprintf(stderr, "usage: bench_accuracy [rays]   (at least 2)\n");
        return 2;
    }
    const char *env = getenv("RAYLAB_SEED");
    uint64_t seed;
    if (env && *env) {
        seed = strtoull(env, NULL, 0);
    } else {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        seed = ((uint64_t)ts.tv_sec * 1000003u) ^ (uint64_t)ts.tv_nsec ^ ((uint64_t)getpid() << 32);
    }
    if (getenv("ACC_SHOW"))
        SHOW = atoi(getenv("ACC_SHOW"));
    if (getenv("ACC_KIND"))
        show_kind = atoi(getenv("ACC_KIND"));
    const char *dir = getenv("RAYLAB_SCENES");
    if (!dir || !*dir)
        dir = "scenes";
    printf("bench_accuracy: seed %llu (RAYLAB_SEED=%llu reproduces), long double %d bits, "
           "__float128 %d bits\n",
           (unsigned long long)seed, (unsigned long long)seed, LDBL_MANT_DIG, 113);
    if (sweep) {
        rng = seed;
        return sweep_main(argv[2], dir, n);
    }
    int fails = 0;
    rng = seed;
    fails += check_ellipsoid(dir, 4 * n);
    for (int w = 0; w < 3; w++) {
        rng = seed + 1 + (uint64_t)w;
        fails += check_numeric(dir, w, n);
    }
    printf("\nbench_accuracy: %s (%d failure%s)\n", fails ? "FAIL" : "pass", fails,
           fails == 1 ? "" : "s");
    return fails ? 1 : 0;
}
