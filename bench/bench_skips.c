/* bench_skips.c: what each "skip what a scene does not need" of the tracer
 * saves (issue 11, item 2), each measured with and without it on the same
 * rays, in this process, one thread:
 *
 *   hierarchy  primary first hits with the object hierarchy (trace_bvh.c)
 *              and without it (`accel off`: the loop over the objects'
 *              boxes); only scenes of more than 8 boxed objects have one
 *   boxes      primary first hits with each object's box test and with
 *              every box marked absent (each ray asks every object's
 *              solver); no hierarchy either way, since it is built over
 *              the boxes
 *   any-hit    the shadow rays of those hits as the any-hit query (stops
 *              at the first object with a hit short of the light) and as
 *              the nearest-hit query the renderer's walk through bodies
 *              runs when some object transmits (no refraction path where
 *              nothing refracts: rl_render_transmits picks the any-hit)
 *   facing     shadow rays not cast because the surface faces away from
 *              the light (n.L < 1e-10, POV-Ray's test and the renderer's,
 *              the book's visibility condition 1.145 for a point lit from
 *              its side), and what casting them would have cost
 *
 * Each pair must give the same answers (hits, t, object; lit or hidden):
 * a skip that changes an answer is a bug, and the program exits 1.  Times:
 * wall seconds of the whole set of rays, median of 5 (one run when a run
 * takes over 2 s, said in the line).  The other skips of item 2 are shown
 * elsewhere: POV-Ray passes a scene's checks do not need (bench/passes.sh),
 * the numeric surfaces' structures (bench_accuracy --sweep, `accel off`),
 * cached renders (tests/validate.sh's cache).
 *
 *   usage: bench_skips [W H]   (default 160 120; run from the repository
 *          root: it reads scenes/ and writes the 1000 spheres with
 *          bench/spheres.sh into a temporary file)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"
#include "rl_camera.h"
#include "rl_render.h"
#include "rl_scene.h"
#include "rl_trace.h"

#define REPS 5

typedef struct rays {
    rl_ray *r;
    int n;
} rays;

typedef struct shadow_ray {
    rl_ray r;
    double dist;
    bool facing;
} shadow_ray;

typedef struct job {
    const rl_scene *s;
    const rays *pr;                 /* primary rays */
    const shadow_ray *sr; int nsr;  /* shadow rays */
    rl_trace_opts opts;
    int mode;                       /* 0 first hits, 1 any-hit, 2 nearest-hit shadows */
    bool all;                       /* shadow rays facing away too */
    rl_hit *hits;                   /* mode 0: out, one per ray (obj -1: miss) */
    unsigned char *hidden;          /* modes 1, 2: out */
} job;

static void run(const job *j)
{
    if (j->mode == 0) {
        for (int i = 0; i < j->pr->n; i++)
            if (!rl_scene_first_hit(j->s, j->pr->r[i], &j->opts, &j->hits[i], NULL))
                j->hits[i].obj = -1;
        return;
    }
    rl_trace_opts to = {.tmin = RL_RENDER_SHADOW_TOL, .first_only = true, .solve = j->opts.solve};
    for (int i = 0; i < j->nsr; i++) {
        const shadow_ray *s = &j->sr[i];
        if (!s->facing && !j->all)
            continue;
        double tmax = s->dist - RL_RENDER_SHADOW_TOL;
        rl_hit h;
        j->hidden[i] = j->mode == 1 ? rl_scene_any_hit(j->s, s->r, &to, tmax, NULL)
                                    : rl_scene_first_hit(j->s, s->r, &to, &h, NULL) && h.t < tmax;
    }
}

/* Median wall seconds of REPS runs (one when a run is slow); *once set then. */
static double timed(const job *j, bool *once)
{
    double t[REPS];
    int n = 0;
    *once = false;
    for (; n < REPS; n++) {
        double a = bench_now();
        run(j);
        t[n] = bench_now() - a;
        if (t[n] > 2) {
            *once = n == 0;
            n++;
            break;
        }
    }
    qsort(t, n, sizeof t[0], bench_cmp_double);
    return t[n / 2];
}

static bool same_hits(const rl_hit *a, const rl_hit *b, int n)
{
    for (int i = 0; i < n; i++)
        if (a[i].obj != b[i].obj || (a[i].obj >= 0 && a[i].t != b[i].t))
            return false;
    return true;
}

static void line(const char *scene, const char *skip, const char *with, double tw, bool ow, const char *without,
                 double to, bool oo, bool same)
{
    printf("%-14s %-10s %-26s %9.4f s%s   %-28s %9.4f s%s   saves %5.1fx%s\n", scene, skip, with, tw,
           ow ? " (1 run)" : "", without, to, oo ? " (1 run)" : "", tw > 0 ? to / tw : 0,
           same ? "" : "   ANSWERS DIFFER");
}

/* The camera's pixel rays at w x h, and the shadow rays of their first hits
 * towards every light. */
static bool make_rays(const rl_scene *s, int w, int h, rays *pr, shadow_ray **sr, int *nsr)
{
    rl_view v;
    if (rl_camera_view(&s->camera, w, h, 0, &v) != RL_OK)
        return false;
    pr->n = w * h;
    pr->r = malloc((size_t)pr->n * sizeof *pr->r);
    *sr = malloc((size_t)pr->n * (size_t)(s->nlights > 0 ? s->nlights : 1) * sizeof **sr);
    if (!pr->r || !*sr)
        return false;
    *nsr = 0;
    rl_trace_opts to = {.first_only = true};
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            rl_ray *r = &pr->r[j * w + i];
            rl_view_ray(&v, i, j, r);
            rl_hit hit;
            if (!rl_scene_first_hit(s, *r, &to, &hit, NULL))
                continue;
            rl_vec3 n = rl_v3_dot(hit.N, r->v) > 0 ? rl_v3_scale(hit.N, -1) : hit.N;
            for (int k = 0; k < s->nlights; k++) {
                const rl_light *l = &s->lights[k];
                rl_vec3 d = l->far ? rl_v3_scale(l->pos, -1) : rl_v3_sub(l->pos, hit.p);
                double dist = l->far ? INFINITY : rl_v3_len(d);
                rl_vec3 L = rl_v3_scale(d, 1 / rl_v3_len(d));
                (*sr)[(*nsr)++] = (shadow_ray){{hit.p, L}, dist, rl_v3_dot(n, L) >= 1e-10};
            }
        }
    return true;
}

static rl_scene *load(const char *path)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    if (rl_scene_load(path, &s, &d) != RL_OK) {
        fprintf(stderr, "bench_skips: %s: %s\n", path, d.msg);
        return NULL;
    }
    return s;
}

/* Primary first hits with and without the structure; false when they differ. */
static bool hits_pair(const char *name, const char *path, const rays *pr, bool boxes)
{
    rl_scene *a = load(path), *b = load(path);
    rl_hit *ha = malloc((size_t)pr->n * sizeof *ha), *hb = malloc((size_t)pr->n * sizeof *hb);
    bool ok = a && b && ha && hb;
    if (ok) {
        job ja = {.s = a, .pr = pr, .opts = {.first_only = true}, .hits = ha}, jb = ja;
        jb.s = b, jb.hits = hb;
        if (boxes) {
            /* every box absent before the first query: the hierarchy has
             * nothing to hold either, so both sides run the loop */
            ja.opts.solve.accel = jb.opts.solve.accel = -1;
            for (int k = 0; k < b->nobjects; k++)
                b->objects[k].trace_box.state = 1;  /* RL_TRACE_BOX_NONE (trace_box.h) */
        } else {
            jb.opts.solve.accel = -1;
        }
        bool oa, ob;
        double ta = timed(&ja, &oa), tb = timed(&jb, &ob);
        ok = same_hits(ha, hb, pr->n);
        line(name, boxes ? "boxes" : "hierarchy", boxes ? "box test" : "hierarchy", ta, oa,
             boxes ? "no box test" : "loop over boxes (accel off)", tb, ob, ok);
    }
    free(ha), free(hb);
    rl_scene_free(a), rl_scene_free(b);
    return ok;
}

/* Shadow rays: any-hit against nearest-hit, and facing-only against all. */
static bool shadow_pairs(const char *name, const rl_scene *s, const shadow_ray *sr, int nsr)
{
    unsigned char *h1 = calloc((size_t)nsr + 1, 1), *h2 = calloc((size_t)nsr + 1, 1);
    if (!h1 || !h2) {
        free(h1), free(h2);
        return false;
    }
    int facing = 0;
    for (int i = 0; i < nsr; i++)
        facing += sr[i].facing;
    job any = {.s = s, .sr = sr, .nsr = nsr, .mode = 1, .hidden = h1}, near = any;
    near.mode = 2, near.hidden = h2;
    bool o1, o2;
    double t1 = timed(&any, &o1), t2 = timed(&near, &o2);
    bool ok = memcmp(h1, h2, (size_t)nsr) == 0;
    char what[64];
    snprintf(what, sizeof what, "any-hit, %d rays", facing);
    line(name, "any-hit", what, t1, o1, "nearest hit", t2, o2, ok);
    job all = any;
    all.all = true;
    double t3 = timed(&all, &o2);
    snprintf(what, sizeof what, "all %d rays", nsr);
    char with[64];
    snprintf(with, sizeof with, "%d facing the light", facing);
    /* the skipped rays change no answer: they are unlit by n.L alone */
    line(name, "facing", with, t1, o1, what, t3, o2, true);
    free(h1), free(h2);
    return ok;
}

int main(int argc, char **argv)
{
    int w = argc > 2 ? atoi(argv[1]) : 160, h = argc > 2 ? atoi(argv[2]) : 120;
    const char *dir = getenv("TMPDIR");
    char sph[512];
    snprintf(sph, sizeof sph, "%s/bench_skips.XXXXXX", dir && *dir ? dir : "/tmp");
    int fd = mkstemp(sph);
    if (fd < 0 || w <= 0 || h <= 0)
        return 1;
    close(fd);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "sh bench/spheres.sh %s 1000", sph);
    if (system(cmd) != 0) {
        unlink(sph);
        return 1;
    }
    const char *names[] = {"example-1.7", "example-1.9", "quadrics", "spheres-1000"};
    const char *paths[] = {"scenes/example-1.7.rl", "scenes/example-1.9.rl", "scenes/quadrics.rl", sph};
    printf("%dx%d pixel rays, their shadow rays; wall s, median of %d, one thread\n", w, h, REPS);
    bool ok = true;
    for (int k = 0; k < 4; k++) {
        rl_scene *s = load(paths[k]);
        rays pr = {0};
        shadow_ray *sr = NULL;
        int nsr = 0;
        if (!s || !make_rays(s, w, h, &pr, &sr, &nsr)) {
            ok = false;
        } else {
            if (rl_scene_bvh_on(s, NULL))
                ok = hits_pair(names[k], paths[k], &pr, false) && ok;
            ok = hits_pair(names[k], paths[k], &pr, true) && ok;
            ok = shadow_pairs(names[k], s, sr, nsr) && ok;
        }
        free(pr.r), free(sr);
        rl_scene_free(s);
    }
    unlink(sph);
    return ok ? 0 : 1;
}
