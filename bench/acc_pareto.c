/* acc_pareto.c: error against time per ray, the Pareto front (included by
 * bench_accuracy.c, whose independent references it measures against;
 * `bench_accuracy --sweep DIR`).
 *
 * For Example 1.7 (explicit), 1.8 (parametric) and 1.9 (quadric), on the
 * same seeded rays: every method of `raylab rays` over its accuracy
 * settings (eps, dt, starts; the structures on and off), POV-Ray's trace()
 * on the first POV_RAYS of the same rays (the probe pass) at accuracy
 * 1e-3, 1e-6 and 1e-9 (a run longer than POV_TIMEOUT is left out, one
 * longer than POV_SLOW is timed once), and
 * for the closed form a hand-written kernel in this process.  Time: CPU
 * seconds of the process (POV-Ray: user + sys of its children), median of
 * REPS_SWEEP runs, less the same program on one ray (start-up and parse),
 * per ray; raylab's runs take the rays REPEAT times over.  Error: the largest distance from the reference's first hit over
 * the rays both call a hit out of the tangency band; missed: first hits
 * the reference has out of the band that the run lacks or puts later.
 * Writes DIR/results.csv and DIR/pareto-KIND.svg (log-log, the front as a
 * line).
 */
#define REPS_SWEEP 5
#define POV_TIMEOUT 30   /* seconds a POV-Ray run may take */
#define POV_SLOW 5       /* CPU seconds beyond which a setting is timed once */
#define POV_RAYS 100     /* POV-Ray traces the first POV_RAYS of the rays */
#define MAXPTS 64

typedef struct point {
    const char *kind;
    char solver[24], setting[48];
    double ns, err;
    int missed, hits;
} point;

static point pts[MAXPTS];
static int npts;

static double median_of(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return v[n / 2];
}

/* The reference's first hits as points, with whether each counts. */
typedef struct refpt { bool hit, band; double p[3]; } refpt;

static void score(const refpt *e, const cli_hit *h, int n, point *o)
{
    o->err = 0, o->missed = 0, o->hits = 0;
    for (int i = 0; i < n; i++) {
        o->hits += h[i].hit;
        if (!e[i].hit || e[i].band)
            continue;
        if (!h[i].hit) {
            o->missed++;
            continue;
        }
        double d = 0;
        for (int k = 0; k < 3; k++)
            d += (h[i].p[k] - e[i].p[k]) * (h[i].p[k] - e[i].p[k]);
        d = sqrt(d);
        if (d > 1e-2)
            o->missed++;  /* another root (the features are ~1 apart): a missed first hit */
        else if (d > o->err)
            o->err = d;
    }
}

static void add_point(const char *kind, const char *solver, const char *setting, double ns, const refpt *e,
                      const cli_hit *h, int n)
{
    if (npts >= MAXPTS)
        return;
    point *o = &pts[npts++];
    o->kind = kind;
    snprintf(o->solver, sizeof o->solver, "%s", solver);
    snprintf(o->setting, sizeof o->setting, "%s", setting);
    o->ns = ns;
    score(e, h, n, o);
    printf("  %-10s %-8s %-28s %10.0f ns/ray  max err %.2e  missed %d\n", kind, solver, setting, ns, o->err,
           o->missed);
}

/* The rays are timed REPEAT times over, so that the process's start-up is
 * small beside them; the first copy is scored. */
#define REPEAT 10

static void sweep_raylab(const char *kind, const char *scene, const char *args, const ray *r, int n,
                         const refpt *e)
{
    ray *rr = malloc(sizeof *rr * (size_t)n * REPEAT);
    cli_hit *h = malloc(sizeof *h * (size_t)n * REPEAT), one;
    for (int k = 0; k < REPEAT; k++)
        memcpy(rr + (size_t)k * n, r, sizeof *r * (size_t)n);
    double t[REPS_SWEEP], t1[REPS_SWEEP];
    bool ok = true;
    for (int k = 0; k < REPS_SWEEP && ok; k++)
        ok = run_raylab_with(scene, args, rr, n * REPEAT, h, &t[k]) &&
             run_raylab_with(scene, args, r, 1, &one, &t1[k]);
    if (ok)
        add_point(kind, "raylab", *args ? args : "default",
                  1e9 * fmax(median_of(t, REPS_SWEEP) - median_of(t1, REPS_SWEEP), 0) / (n * REPEAT), e, h, n);
    free(rr);
    free(h);
}

static bool slurp_replace_accuracy(const char *path, double acc)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return false;
    char *text = NULL, line[4096];
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    while (fgets(line, sizeof line, f)) {
        char *a = strstr(line, "accuracy ");
        if (a && acc > 0)
            fprintf(m, "%.*saccuracy %.17g\n", (int)(a - line), line, acc);
        else
            fputs(line, m);
    }
    fclose(f);
    fclose(m);
    f = fopen(path, "w");
    bool ok = f && fwrite(text, 1, len, f) == len;
    if (f)
        fclose(f);
    free(text);
    return ok;
}

/* POV-Ray's trace() of the rays at accuracy acc (0: the scene's own). */
static bool pov_probe(const char *scene, const ray *r, int n, double acc, cli_hit *h, double *cpu)
{
    const char *bin = getenv("RAYLAB"), *tmp = getenv("TMPDIR");
    char dir[4096], cmd[16384], path[4200];
    snprintf(dir, sizeof dir, "%s/bench_pov.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir))
        return false;
    snprintf(path, sizeof path, "%s/in.rays", dir);
    FILE *f = fopen(path, "w");
    for (int i = 0; f && i < n; i++)
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", r[i].q[0], r[i].q[1], r[i].q[2], r[i].v[0],
                r[i].v[1], r[i].v[2]);
    if (f)
        fclose(f);
    snprintf(cmd, sizeof cmd, "'%s' povgen '%s' --pass probe --rays '%s' -o '%s/probe.pov' > /dev/null",
             bin && *bin ? bin : "build/raylab", scene, path, dir);
    bool ok = f && system(cmd) == 0;
    snprintf(path, sizeof path, "%s/probe.pov", dir);
    ok = ok && slurp_replace_accuracy(path, acc);
    /* POV-Ray's parametric subdivision at accuracy 1e-9 can take minutes a
     * ray: a run that takes longer than POV_TIMEOUT is reported as such. */
    snprintf(cmd, sizeof cmd, "cd '%s' && timeout %d povray +Iprobe.pov -D -GA +W1 +H1 -F > log.txt 2>&1", dir,
             POV_TIMEOUT);
    double c0 = child_cpu();
    ok = ok && system(cmd) == 0;
    *cpu = child_cpu() - c0;
    snprintf(path, sizeof path, "%s/probe.hits", dir);
    f = ok ? fopen(path, "r") : NULL;
    int k = 0;
    for (char line[1024]; f && k < n && fgets(line, sizeof line, f); k++) {
        memset(&h[k], 0, sizeof h[k]);
        char *s = line, *e;
        for (int j = 0; j < 6; j++, s = e) {
            double v = strtod(s, &e);
            if (e == s)
                break;
            h[k].hit = j == 5;
            (j < 3 ? h[k].p : h[k].n)[j % 3] = v;
        }
    }
    if (f)
        fclose(f);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "bench_accuracy: could not remove %s\n", dir);
    return ok && k == n;
}

static void sweep_pov(const char *kind, const char *scene, double acc, const ray *r, int n, const refpt *e)
{
    if (n > POV_RAYS)
        n = POV_RAYS;
    cli_hit *h = malloc(sizeof *h * (size_t)n), one;
    double t[REPS_SWEEP], t1[REPS_SWEEP];
    bool ok = true;
    int reps = REPS_SWEEP;
    for (int k = 0; k < reps && ok; k++) {
        ok = pov_probe(scene, r, n, acc, h, &t[k]) && pov_probe(scene, r, 1, acc, &one, &t1[k]);
        if (k == 0 && t[0] > POV_SLOW)
            reps = 1;  /* a slow setting is timed once, and says so */
    }
    char setting[48];
    if (acc > 0)
        snprintf(setting, sizeof setting, "accuracy %g%s", acc, reps == 1 ? " (1 run)" : "");
    else
        snprintf(setting, sizeof setting, "closed form");
    if (ok)
        add_point(kind, "povray", setting, 1e9 * fmax(median_of(t, reps) - median_of(t1, reps), 0) / n, e, h, n);
    else
        printf("  %-10s povray   %s: POV-Ray failed, took over %d s (POV_TIMEOUT) or is not installed\n", kind,
               setting, POV_TIMEOUT);
    free(h);
}

/* The closed form a user would write for the ellipsoid (POV-Ray's plain
 * (-b -+ sqrt(d)) / a, no care for cancellation): the limit of speed. */
static void sweep_kernel(const ray *r, int n, const refpt *e)
{
    cli_hit *h = calloc((size_t)n, sizeof *h);
    double t[REPS_SWEEP];
    for (int k = 0; k < REPS_SWEEP; k++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (int rep = 0; rep < 100; rep++)
            for (int i = 0; i < n; i++) {
                const double *q = r[i].q, *v = r[i].v;
                double A = 36 * v[0] * v[0] + 9 * v[1] * v[1] + 4 * v[2] * v[2];
                double B = 2 * (36 * q[0] * v[0] + 9 * (q[1] + 1) * v[1] + 4 * (q[2] + 1) * v[2]);
                double C = 36 * q[0] * q[0] + 9 * (q[1] + 1) * (q[1] + 1) + 4 * (q[2] + 1) * (q[2] + 1) - 36;
                double D = B * B - 4 * A * C, s = D > 0 ? sqrt(D) : 0;
                double t0 = (-B - s) / (2 * A), t1 = (-B + s) / (2 * A), tt = t0 >= 0 ? t0 : t1;
                h[i].hit = D > 0 && tt >= 0;
                for (int c = 0; c < 3; c++)
                    h[i].p[c] = q[c] + tt * v[c];
            }
        clock_gettime(CLOCK_MONOTONIC, &b);
        t[k] = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    }
    add_point("quadric", "kernel", "hand-written, in memory", 1e9 * median_of(t, REPS_SWEEP) / (100.0 * n), e, h, n);
    free(h);
}

static void svg_plot(const char *dir, const char *kind)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/pareto-%s.svg", dir, kind);
    FILE *f = fopen(path, "w");
    if (!f)
        return;
    double x0 = 1e300, x1 = -1e300, y0 = -17, y1 = -1;
    for (int i = 0; i < npts; i++)
        if (!strcmp(pts[i].kind, kind)) {
            double x = log10(fmax(pts[i].ns, 1));
            x0 = fmin(x0, floor(x)), x1 = fmax(x1, ceil(x));
        }
    if (x1 <= x0)
        x1 = x0 + 1;
    const int W = 640, H = 400, L = 70, B = 50;
    fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%d' height='%d' font-family='sans-serif' "
               "font-size='11'>\n<rect width='100%%' height='100%%' fill='white'/>\n", W, H);
    fprintf(f, "<text x='%d' y='16' font-size='13'>%s: max error (scene units) against CPU time per ray; "
               "the line is the Pareto front of runs with no missed hit</text>\n", L, kind);
#define PX(x) (L + ((x) - x0) / (x1 - x0) * (W - L - 20))
#define PY(y) (H - B - ((y) - y0) / (y1 - y0) * (H - B - 30))
    for (double x = x0; x <= x1; x++)
        fprintf(f, "<line x1='%.1f' y1='%d' x2='%.1f' y2='%.1f' stroke='#ddd'/><text x='%.1f' y='%d'>1e%g ns</text>\n",
                PX(x), 30, PX(x), PY(y0), PX(x) - 12, H - B + 16, x);
    for (double y = y0; y <= y1; y += 2)
        fprintf(f, "<line x1='%d' y1='%.1f' x2='%d' y2='%.1f' stroke='#ddd'/><text x='4' y='%.1f'>1e%g</text>\n", L,
                PY(y), W - 20, PY(y), PY(y) + 4, y);
    int order[MAXPTS], m = 0;
    for (int i = 0; i < npts; i++)
        if (!strcmp(pts[i].kind, kind))
            order[m++] = i;
    for (int a = 1; a < m; a++)  /* by time, for the front */
        for (int b = a; b > 0 && pts[order[b]].ns < pts[order[b - 1]].ns; b--) {
            int s = order[b];
            order[b] = order[b - 1];
            order[b - 1] = s;
        }
    fputs("<polyline fill='none' stroke='black' stroke-width='1.5' points='", f);
    double best = 1e300;
    for (int a = 0; a < m; a++) {
        const point *p = &pts[order[a]];
        double e = fmax(p->err, 1e-17);
        if (p->missed == 0 && e < best) {
            best = e;
            fprintf(f, "%.1f,%.1f ", PX(log10(fmax(p->ns, 1))), PY(log10(e)));
        }
    }
    fputs("'/>\n", f);
    for (int a = 0; a < m; a++) {
        const point *p = &pts[order[a]];
        const char *c = !strcmp(p->solver, "povray") ? "#c0392b" : !strcmp(p->solver, "kernel") ? "#27ae60" : "#2471a3";
        double x = PX(log10(fmax(p->ns, 1))), y = PY(log10(fmax(p->err, 1e-17)));
        fprintf(f, "<circle cx='%.1f' cy='%.1f' r='4' fill='%s' stroke='%s'/>"
                   "<text x='%.1f' y='%.1f' fill='%s'>%s %s%s</text>\n",
                x, y, p->missed ? "none" : c, c, x + 6, y - 4 - 9 * (a % 2), c, p->solver, p->setting,
                p->missed ? " (missed hits)" : "");
    }
#undef PX
#undef PY
    fputs("</svg>\n", f);
    fclose(f);
}

static void write_csv(const char *dir, int n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/results.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return;
    fputs("kind,solver,setting,rays,ns_per_ray,max_err,missed,hits\n", f);
    for (int i = 0; i < npts; i++)
        fprintf(f, "%s,%s,%s,%d,%.1f,%.3e,%d,%d\n", pts[i].kind, pts[i].solver, pts[i].setting, n, pts[i].ns,
                pts[i].err, pts[i].missed, pts[i].hits);
    fclose(f);
}

static int sweep_main(const char *out, const char *dir, int n)
{
    setvbuf(stdout, NULL, _IOLBF, 0);  /* progress, when make bench is watched */
    static const char *args17[] = {"", "--accel off", "--eps 1e-6", "--eps 1e-9",
                                   "--method march --dt 0.5 --eps 1e-9", "--method march --dt 0.1 --eps 1e-9",
                                   "--method march --dt 0.02 --eps 1e-12", "--method bisect --dt 0.1 --eps 1e-9"};
    static const char *args18[] = {"", "--eps 1e-6", "--eps 1e-9", "--method newton --starts 3x3 --eps 1e-9",
                                   "--method newton --starts 8x8 --eps 1e-12"};
    static const double acc[] = {1e-3, 1e-6, 1e-9};
    ray *r = malloc(sizeof *r * (size_t)n);
    refpt *e = malloc(sizeof *e * (size_t)n);
    char scene[4096];
    for (int w = 0; w < 3; w++) {
        const char *kind = w == 0 ? "explicit" : w == 1 ? "parametric" : "quadric";
        snprintf(scene, sizeof scene, "%s/%s", dir,
                 w == 0 ? "example-1.7.rl" : w == 1 ? "example-1.8.rl" : "example-1.9.rl");
        int m = w == 0 ? gen17(r, n) : w == 1 ? gen18(r, n, false) : gen_ellipsoid(r, n);
        for (int i = 0; i < m; i++) {
            if (w == 2) {
                ell_ref q = ell_reference(&r[i]);
                e[i].hit = q.hit, e[i].band = fabs(q.delta) <= 1e-9;
                for (int k = 0; k < 3; k++)
                    e[i].p[k] = (double)(r[i].q[k] + q.t * r[i].v[k]);
            } else {
                sc_ref q = w == 0 ? ref17(&r[i]) : ref18(&r[i], false);
                e[i].hit = q.hit, e[i].band = q.cosang <= BAND_COS || q.ambiguous;
                for (int k = 0; k < 3; k++)
                    e[i].p[k] = (double)q.p[k];
            }
        }
        printf("\n%s (%s), %d rays:\n", kind, scene, m);
        int na = w == 0 ? 8 : w == 1 ? 5 : 1;
        for (int k = 0; k < na; k++)
            sweep_raylab(kind, scene, w == 0 ? args17[k] : w == 1 ? args18[k] : "", r, m, e);
        for (int k = 0; k < (w == 2 ? 1 : 3); k++)
            sweep_pov(kind, scene, w == 2 ? 0 : acc[k], r, m, e);
        if (w == 2)
            sweep_kernel(r, m, e);
        svg_plot(out, kind);
    }
    write_csv(out, n);
    printf("\nbench_accuracy --sweep: %s/results.csv and %s/pareto-*.svg\n", out, out);
    free(r);
    free(e);
    return 0;
}
