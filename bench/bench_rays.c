/* bench_rays.c: throughput of `raylab rays` on the Example 1.9 ellipsoid,
 * beside the limit a hand-written closed-form loop sets on the same rays.
 *
 *   raylab      `$RAYLAB rays scenes/example-1.9.rl` (popen) reading a
 *               pre-generated ray file; its output is read and its lines
 *               counted (they must be one per ray)
 *   limit+io    the same I/O in this process: getline, 6 x strtod, the
 *               quadratic, the same `hit ellipsoid t x y z nx ny nz` line
 *               with %.17g, written to /dev/null
 *   limit       the quadratic only, rays in memory
 *
 * Each: median of 5 runs, wall clock (CLOCK_MONOTONIC).  Then the peak RSS
 * of the raylab process (getrusage(RUSAGE_CHILDREN) in a forked helper, so
 * that each figure is that run's own; the in-memory rays are freed first,
 * since a fork counts its parent's pages until it execs) at 1e5 and 1e6
 * rays: streaming should make them the same.
 *
 *   usage: bench_rays [rays]    (default 1000000; RAYLAB_SEED, RAYLAB,
 *                                RAYLAB_SCENES as for bench_accuracy)
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"

#define REPS 5
#define PI 3.14159265358979323846

static uint64_t rng = 0x2545F4914F6CDD1DULL;

static double rnd(void)
{
    uint64_t z = (rng += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

static double urange(double a, double b) { return a + (b - a) * rnd(); }

static double median(double *v)
{
    qsort(v, REPS, sizeof *v, bench_cmp_double);
    return v[REPS / 2];
}

/* The ellipsoid 36x^2 + 9(y+1)^2 + 4(z+1)^2 = 36, first root t >= 0.  The
 * closed form a user would write: the cancellation-free quadratic. */
static int solve(const double r[6], double out[7])
{
    double qx = r[0], qy = r[1] + 1, qz = r[2] + 1, vx = r[3], vy = r[4], vz = r[5];
    double a = 36 * vx * vx + 9 * vy * vy + 4 * vz * vz;
    double b = 36 * qx * vx + 9 * qy * vy + 4 * qz * vz;
    double c = 36 * qx * qx + 9 * qy * qy + 4 * qz * qz - 36;
    double d = b * b - a * c;
    if (d < 0 || a == 0)
        return 0;
    double k = -(b + copysign(sqrt(d), b)), t1 = k / a, t2 = k != 0 ? c / k : t1;
    if (t1 > t2) {
        double w = t1;
        t1 = t2;
        t2 = w;
    }
    double t = t1 >= 0 ? t1 : t2;
    if (t < 0)
        return 0;
    double x = r[0] + t * vx, y = r[1] + t * vy, z = r[2] + t * vz;
    double nx = 72 * x, ny = 18 * (y + 1), nz = 8 * (z + 1), nn = sqrt(nx * nx + ny * ny + nz * nz);
    out[0] = t, out[1] = x, out[2] = y, out[3] = z;
    out[4] = nx / nn, out[5] = ny / nn, out[6] = nz / nn;
    return 1;
}

static void gen(double *r, long n)
{
    for (long i = 0; i < n; i++) {
        double *p = r + 6 * i;
        double z = urange(-1, 1), a = urange(0, 2 * PI), s = sqrt(1 - z * z), R = urange(3, 15);
        p[0] = R * s * cos(a), p[1] = -1 + R * z, p[2] = -1 + R * s * sin(a);
        p[3] = urange(-1.2, 1.2) - p[0], p[4] = urange(-3.4, 1.4) - p[1];
        p[5] = urange(-4.4, 2.4) - p[2];
    }
}

static int write_rays(const char *path, const double *r, long n)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (long i = 0; i < n; i++) {
        const double *p = r + 6 * i;
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", p[0], p[1], p[2], p[3], p[4], p[5]);
    }
    return fclose(f);
}

/* One raylab run over the file: seconds, or -1 unless it printed n lines and
 * exited 0. */
static double run_raylab(const char *bin, const char *scene, const char *path, long n)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "exec '%s' rays '%s' < '%s'", bin, scene, path);
    double t0 = bench_now();
    FILE *p = popen(cmd, "r");
    if (!p)
        return -1;
    static char buf[1 << 16];
    long lines = 0;
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, p)) > 0)
        for (size_t i = 0; i < k; i++)
            lines += buf[i] == '\n';
    int st = pclose(p);
    double dt = bench_now() - t0;
    return st == 0 && lines == n ? dt : -1;
}

/* Peak RSS (KiB) of one raylab run, from a forked helper whose only child
 * it is. */
static long raylab_rss(const char *bin, const char *scene, const char *path, long n)
{
    int fd[2];
    if (pipe(fd) != 0)
        return -1;
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        close(fd[0]);
        long rss = -1;
        if (run_raylab(bin, scene, path, n) >= 0) {
            struct rusage ru;
            getrusage(RUSAGE_CHILDREN, &ru);
            rss = ru.ru_maxrss;
        }
        if (write(fd[1], &rss, sizeof rss) != sizeof rss)
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    long rss = -1;
    if (read(fd[0], &rss, sizeof rss) != sizeof rss)
        rss = -1;
    close(fd[0]);
    waitpid(pid, NULL, 0);
    return rss;
}

/* The limit with raylab's I/O: seconds. */
static double run_limit_io(const char *path, long *hits)
{
    double t0 = bench_now();
    FILE *in = fopen(path, "r"), *out = fopen("/dev/null", "w");
    if (!in || !out)
        return -1;
    static char obuf[1 << 16];
    setvbuf(out, obuf, _IOFBF, sizeof obuf);
    char *line = NULL;
    size_t cap = 0;
    long h = 0;
    while (getline(&line, &cap, in) > 0) {
        double r[6], o[7];
        char *s = line, *e;
        for (int k = 0; k < 6; k++, s = e)
            r[k] = strtod(s, &e);
        if (solve(r, o)) {
            h++;
            fprintf(out, "hit ellipsoid %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", o[0], o[1],
                    o[2], o[3], o[4], o[5], o[6]);
        } else {
            fputs("miss\n", out);
        }
    }
    free(line);
    fclose(in);
    fclose(out);
    *hits = h;
    return bench_now() - t0;
}

static volatile double sink;

static double run_limit(const double *r, long n, long *hits)
{
    double t0 = bench_now(), acc = 0;
    long h = 0;
    for (long i = 0; i < n; i++) {
        double o[7];
        if (solve(r + 6 * i, o)) {
            h++;
            acc += o[0] + o[4];
        }
    }
    sink = acc;
    *hits = h;
    return bench_now() - t0;
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    if (n < 10) {
        fprintf(stderr, "usage: bench_rays [rays]   (at least 10)\n");
        return 2;
    }
    const char *env = getenv("RAYLAB_SEED");
    if (env && *env)
        rng = strtoull(env, NULL, 0);
    const char *bin = getenv("RAYLAB"), *dir = getenv("RAYLAB_SCENES"), *tmp = getenv("TMPDIR");
    if (!bin || !*bin)
        bin = "build/raylab";
    if (!dir || !*dir)
        dir = "scenes";
    char scene[4096], path[4096], small[4096];
    snprintf(scene, sizeof scene, "%s/example-1.9.rl", dir);
    snprintf(path, sizeof path, "%s/bench_rays.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    snprintf(small, sizeof small, "%s/bench_rays_small.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    int f1 = mkstemp(path), f2 = mkstemp(small);
    if (f1 < 0 || f2 < 0) {
        perror("bench_rays: mkstemp");
        return 1;
    }
    close(f1);
    close(f2);
    double *r = malloc(sizeof *r * 6 * (size_t)n);
    if (!r)
        return 1;
    unsigned long long seed = (unsigned long long)rng;
    gen(r, n);
    long nsmall = n / 10;
    if (write_rays(path, r, n) != 0 || write_rays(small, r, nsmall) != 0) {
        perror("bench_rays: writing rays");
        return 1;
    }
    printf("bench_rays: %ld random rays at the Example 1.9 ellipsoid (%s), seed %llu, median of %d "
           "runs\n",
           n, scene, seed, REPS);
    double tr[REPS], ta[REPS], tb[REPS];
    long ha = 0, hb = 0;
    int rc = 0;
    for (int k = 0; k < REPS; k++) {
        tr[k] = run_raylab(bin, scene, path, n);
        ta[k] = run_limit_io(path, &ha);
        tb[k] = run_limit(r, n, &hb);
        if (tr[k] < 0 || ta[k] < 0) {
            fprintf(stderr, "bench_rays: a run failed ('%s' on %s)\n", bin, scene);
            rc = 1;
            goto out;
        }
    }
    double mr = median(tr), ma = median(ta), mb = median(tb);
    printf("%-34s %14s %12s %16s\n", "", "rays/s", "ns/ray", "speed / raylab");
    printf("%-34s %14.3e %12.1f %16s\n", "raylab rays (process, file, pipe)", n / mr, 1e9 * mr / n,
           "1");
    printf("%-34s %14.3e %12.1f %16.3f\n", "limit+io (strtod, %.17g, 1 proc)", n / ma,
           1e9 * ma / n, mr / ma);
    printf("%-34s %14.3e %12.1f %16.1f\n", "limit (compute only, in memory)", n / mb, 1e9 * mb / n,
           mr / mb);
    printf("hits %ld of %ld (limit loops agree: %s)\n", hb, n, ha == hb ? "yes" : "NO");
    /* the rays go first: a fork counts its parent's resident pages until it execs */
    free(r);
    r = NULL;
    long rs = raylab_rss(bin, scene, small, nsmall), rl = raylab_rss(bin, scene, path, n);
    printf("raylab peak RSS: %ld rays %ld KiB, %ld rays %ld KiB\n", nsmall, rs, n, rl);
    if (rs < 0 || rl < 0 || ha != hb)
        rc = 1;
out:
    remove(path);
    remove(small);
    free(r);
    return rc;
}
