/* cmp_passes.c: rendered passes against the solver's per-pixel predictions
 * (docs/validate.md, "passes").  The solver shoots the camera ray of every
 * pixel exactly as POV-Ray does (rl_povgen_view, rl_view_ray), follows it
 * through the objects povgen instantiates for that pass, and predicts the
 * pixel: object id, hit point, or mask bit.  Pixels are compared outside a
 * one-pixel band around the silhouettes and outlines; inside the band only
 * the area metrics (IoU, outline distance) see them. */
#include "cmp_impl.h"
#include "cmp_arbiter.h"
#include "cmp_band.h"

#include "rl_surface.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_camera.h"
#include "rl_image.h"
#include "rl_mask.h"
#include "rl_optics.h"

/* ---- which passes a scene needs ---- */

static bool is_surface(const rl_object *o)
{
    return rl_surface_type_of(o->kind)->surface;
}

static bool is_caster(const rl_object *o)
{
    return !is_surface(o) || o->kind == RL_SURF_POLYHEDRON;
}

bool rl_cmp_pass_needed(const rl_scene *s, rl_pov_pass pass)
{
    int nsurf = 0, nparam = 0, nmirror = 0, nglass = 0, ncaster = 0;
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        nsurf += is_surface(o);
        nparam += o->kind == RL_SURF_PARAMETRIC;
        nmirror += rl_scene_reflects(s, k);
        nglass += rl_scene_glass(s, k);
        ncaster += is_caster(o);
    }
    if (pass == RL_PASS_PROBE)
        return s->nrays > 0 && nsurf > 0;
    /* The report's picture of the scene (picture accuracy: quick even for
     * parametric surfaces). */
    if (pass == RL_PASS_BEAUTY)
        return s->camera.present && nsurf > 0;
    /* Image passes need an observer to check, and are skipped for
     * parametric objects: POV-Ray's parametric renders take minutes, and the
     * probes check those surfaces ray by ray. */
    if (!s->camera.present || nsurf == 0 || nparam > 0)
        return false;
    switch (pass) {
    case RL_PASS_POSITION:
    case RL_PASS_OBJECT:
        return true;
    case RL_PASS_SHADOW:
        return s->nlights > 0 && (rl_scene_find_effect(s, RL_EFFECT_SHADOW) || nsurf >= 2);
    case RL_PASS_MIRROR:
        return rl_scene_find_effect(s, RL_EFFECT_MIRROR) || (nmirror > 0 && ncaster > 0);
    case RL_PASS_REFRACTION:
        return rl_scene_find_effect(s, RL_EFFECT_REFRACTION) || (nglass > 0 && ncaster > 0);
    default:
        return false;
    }
}

/* ---- tracing through a subset of the objects ---- */

typedef struct tracer {
    const rl_scene *s;
    const rl_method *method;   /* NULL: each object's default; interval: certified */
    bool certain;          /* every hit on the path was proven */
    bool numeric;          /* the path met a numeric object */
    bool tangent;          /* the path met a quadric within rounding of tangency */
} tracer;

static bool subset_hit(tracer *tr, rl_ray ray, const unsigned char *set, rl_hit *out)
{
    const rl_scene *s = tr->s;
    rl_trace_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.solve.method = tr->method;
    opts.first_only = true;
    bool found = rl_scene_first_hit_in(s, ray, &opts, set, out, NULL);
    if (found) {
        if (!rl_cmp_hit_certain(s, out))
            tr->certain = false;
        if (rl_cmp_is_numeric(&s->objects[out->obj]))
            tr->numeric = true;
        if (out->flags & RL_HIT_TANGENT)
            tr->tangent = true;
    } else {
        /* a miss is proven only by the interval method on numeric objects */
        for (int k = 0; k < s->nobjects; k++)
            if ((!set || set[k]) && rl_cmp_is_numeric(&s->objects[k])) {
                tr->numeric = true;
                if (tr->method != rl_method_default())
                    tr->certain = false;
            }
    }
    return found;
}

typedef struct pass_sets {
    unsigned char *visible;   /* hit by camera rays */
    unsigned char *scene;     /* hit by secondary rays */
    unsigned char *target;    /* mirror / refraction: what makes a pixel white */
    int light;
} pass_sets;

static void sets_free(pass_sets *ps)
{
    free(ps->visible);
    free(ps->scene);
    free(ps->target);
}

/* The sets of the pass's plan (povgen/pg_plan.c): povgen writes the
 * pass from the same plan. */
static rl_status sets_for(const rl_scene *s, const rl_pass_plan *plan, pass_sets *ps)
{
    int n = s->nobjects > 0 ? s->nobjects : 1;
    ps->visible = calloc((size_t)n, 1);
    ps->scene = calloc((size_t)n, 1);
    ps->target = calloc((size_t)n, 1);
    ps->light = plan->light;
    if (!ps->visible || !ps->scene || !ps->target)
        return RL_ENOMEM;
    for (int k = 0; k < s->nobjects; k++) {
        ps->visible[k] = rl_pass_visible(plan, k);
        ps->scene[k] = rl_pass_scene(plan, k);
        ps->target[k] = rl_pass_target(plan, k);
    }
    return RL_OK;
}

/* Shadow: -1 not a receiver pixel lit by geometry (miss, or the surface
 * turned from the light: POV-Ray renders it black either way), 0 lit,
 * 1 in shadow. */
static int predict_shadow(tracer *tr, const pass_sets *ps, rl_ray ray, int *obj)
{
    const rl_scene *s = tr->s;
    rl_hit h;
    *obj = -1;
    if (!subset_hit(tr, ray, ps->visible, &h))
        return -1;
    *obj = h.obj;
    const rl_light *L = &s->lights[ps->light];
    rl_vec3 to_l = L->far ? rl_v3_scale(L->pos, -1) : rl_v3_sub(L->pos, h.p);
    double dist = L->far ? INFINITY : rl_v3_len(to_l);
    rl_vec3 ld = rl_v3_norm(to_l), n = h.n;
    if (rl_v3_dot(n, ray.v) > 0) /* POV-Ray turns the normal to the viewer */
        n = rl_v3_scale(n, -1);
    if (rl_v3_dot(n, ld) <= 2.0 / 65535) /* black, or too dim to tell from black */
        return -1;
    rl_ray sr = rl_hit_spawn(&h, ld);
    rl_hit o;
    if (subset_hit(tr, sr, ps->scene, &o) && o.t * rl_v3_len(sr.v) < dist)
        return 1;
    return 0;
}

static int predict_mirror(tracer *tr, const pass_sets *ps, rl_ray ray, int *obj)
{
    rl_hit h, h2;
    *obj = -1;
    if (!subset_hit(tr, ray, ps->visible, &h))
        return 0;
    *obj = h.obj;
    rl_vec3 M = rl_reflect(ray.v, h.N);
    rl_ray r2 = rl_hit_spawn(&h, M);
    /* max_trace_level 2: one reflection */
    return subset_hit(tr, r2, ps->scene, &h2) && ps->target[h2.obj];
}

static int predict_refraction(tracer *tr, const pass_sets *ps, rl_ray ray, int *obj)
{
    const rl_scene *s = tr->s;
    rl_hit h;
    *obj = -1;
    /* the object met directly, outside the body, shows white too (it cannot be no_image: docs/povgen.md) */
    if (subset_hit(tr, ray, ps->scene, &h) && ps->target[h.obj])
        return *obj = h.obj, 1;
    if (!subset_hit(tr, ray, ps->visible, &h))
        return 0;
    *obj = h.obj;
    rl_vec3 dir = ray.v;
    /* max_trace_level 10: up to nine more segments */
    for (int depth = 1; depth < 10; depth++) {
        /* only bodies (povgen refuses one without an ior) and targets take
         * part: n1 = n2 = 1 is never used */
        double n1 = 1, n2 = 1;
        rl_scene_media_at(s, h.obj, dir, h.N, NULL, &n1, &n2);
        rl_vec3 R;
        if (!rl_refract(dir, h.N, n1 / n2, &R))
            R = rl_reflect(dir, h.N); /* total internal reflection */
        rl_ray next = rl_hit_spawn(&h, R);
        rl_hit h2;
        if (!subset_hit(tr, next, ps->scene, &h2))
            return 0;
        if (ps->target[h2.obj])
            return 1;
        h = h2;
        dir = R;
    }
    return 0;
}

typedef struct pixel_pred {
    int value;     /* mask bit, or -1 (shadow: not a receiver lit by geometry) */
    int obj;       /* object the camera ray meets */
    rl_hit h;      /* position / object passes */
    bool hit;
} pixel_pred;

static void predict(tracer *tr, rl_pov_pass pass, const pass_sets *ps, rl_ray ray, pixel_pred *pp)
{
    tr->certain = true;
    tr->numeric = tr->tangent = false;
    memset(pp, 0, sizeof *pp);
    pp->obj = -1;
    switch (pass) {
    case RL_PASS_SHADOW: pp->value = predict_shadow(tr, ps, ray, &pp->obj); break;
    case RL_PASS_MIRROR: pp->value = predict_mirror(tr, ps, ray, &pp->obj); break;
    case RL_PASS_REFRACTION: pp->value = predict_refraction(tr, ps, ray, &pp->obj); break;
    default:
        pp->hit = subset_hit(tr, ray, ps->visible, &pp->h);
        pp->obj = pp->hit ? pp->h.obj : -1;
        pp->value = pp->hit;
    }
}

/* Settle one pixel: the prediction again with the interval method; blame as
 * for probes (cmp_probes.c). */
/* The independent arbiter (cmp_arbiter.h) on the camera ray of a position
 * or object pixel, where every surface is visible: a root it proves before
 * the solver's first hit makes the solver wrong; a solver hit on a numeric
 * object that it cannot prove is no ground to blame POV-Ray.  Returns
 * RL_BLAME_NONE when it has nothing to add. */
static rl_blame arbitrate_primary(const rl_scene *s, rl_pov_pass pass, rl_ray ray, const pixel_pred *sol, char *ev,
                                  size_t nev)
{
    if (pass != RL_PASS_POSITION && pass != RL_PASS_OBJECT)
        return RL_BLAME_NONE;
    rl_arb_root root;
    double t_end = sol->hit ? sol->h.t - sol->h.err_t : INFINITY;
    if (rl_arb_scan(s, ray, 0, fmin(t_end, 1e300), &root) && (!sol->hit || root.t_hi < t_end)) {
        snprintf(ev, nev, "the arbiter proves a root of %s at t=%.9g (%s) before the solver's %s",
                 s->objects[root.obj].name, root.t, root.how, sol->hit ? "first hit" : "miss");
        return RL_BLAME_SOLVER;
    }
    if (sol->hit && rl_cmp_is_numeric(&s->objects[sol->h.obj]) && !rl_arb_prove_hit(s, ray, &sol->h, &root)) {
        snprintf(ev, nev, "the arbiter cannot prove the solver's hit on %s, so POV-Ray is not proven wrong",
                 s->objects[sol->h.obj].name);
        return RL_BLAME_UNKNOWN;
    }
    return RL_BLAME_NONE;
}

static rl_blame pixel_blame(const rl_scene *s, rl_pov_pass pass, const pass_sets *ps, rl_ray ray,
                            const pixel_pred *sol, int pov_obj, char *ev, size_t nev)
{
    rl_blame arb = arbitrate_primary(s, pass, ray, sol, ev, nev);
    if (arb != RL_BLAME_NONE)
        return arb;
    tracer tc = {s, rl_method_default(), true, false, false};
    pixel_pred cert;
    predict(&tc, pass, ps, ray, &cert);
    bool same = cert.value == sol->value && cert.obj == sol->obj;
    if (!tc.certain) {
        snprintf(ev, nev, "the interval method could not prove the pixel's path");
        return RL_BLAME_UNKNOWN;
    }
    if (!same) {
        snprintf(ev, nev, "interval method: value %d object %d; solver's default methods: value %d object %d",
                 cert.value, cert.obj, sol->value, sol->obj);
        return RL_BLAME_SOLVER;
    }
    bool numeric = tc.numeric || (pov_obj >= 0 && pov_obj < s->nobjects && rl_cmp_is_numeric(&s->objects[pov_obj]));
    if (numeric) {
        snprintf(ev, nev, "the certified path agrees with the solver (value %d, object %s); it meets a numeric "
                          "object, which POV-Ray does not guarantee",
                 sol->value, sol->obj >= 0 ? s->objects[sol->obj].name : "none");
        return RL_BLAME_POVRAY;
    }
    if (tc.tangent) {
        snprintf(ev, nev, "the certified path agrees with the solver and grazes a quadric within rounding");
        return RL_BLAME_POVRAY;
    }
    snprintf(ev, nev, "the certified path agrees with the solver (value %d, object %s) through closed forms "
                      "only, which POV-Ray computes exactly: altered input or a wrong translation",
             sol->value, sol->obj >= 0 ? s->objects[sol->obj].name : "none");
    return RL_BLAME_INPUT;
}

/* ---- images for the report ---- */

float rl_cmp_display(unsigned short code)
{
    return (float)pow(code / 65535.0, 1 / 2.2);
}

rl_status rl_cmp_write_report_image(const char *dir, const char *rel, const char *pass, const char *what,
                                    const rl_image *img, rl_cmp_result *r, rl_diag *d)
{
    if (!dir)
        return RL_OK;
    char path[4096], relp[300];
    snprintf(path, sizeof path, "%s/%s-%s.png", dir, pass, what);
    rl_status st = rl_image_write_png(path, img, 8, d);
    if (st == RL_OK) {
        snprintf(relp, sizeof relp, "%s%s%s-%s.png", rel ? rel : "", rel ? "/" : "", pass, what);
        rl_cmp_add_image(r, relp);
    }
    return st;
}

/* POV-Ray's picture (display gamma), the solver's outline drawn over it
 * in red, and the difference image. */
static rl_status report_images(const char *dir, const char *rel, const char *pass, const unsigned short *rgb, int w,
                               int h, const rl_mask *sol_outline, const rl_mask *a, const rl_mask *b,
                               rl_cmp_result *r, rl_diag *d)
{
    if (!dir)
        return RL_OK;
    rl_image *pov = rl_image_create(w, h, 3), *over = rl_image_create(w, h, 3), *diff = NULL;
    rl_status st = RL_ENOMEM;
    if (!pov || !over)
        goto done;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float *p = rl_image_at(pov, x, y), *o = rl_image_at(over, x, y);
            for (int c = 0; c < 3; c++)
                p[c] = o[c] = rl_cmp_display(rgb[((size_t)y * w + x) * 3 + c]);
            if (sol_outline && sol_outline->data[(size_t)y * w + x]) {
                o[0] = 1, o[1] = 0.1f, o[2] = 0.1f;
            }
        }
    if ((st = rl_mask_diff_image(a, b, &diff, d)) != RL_OK)
        goto done;
    if ((st = rl_cmp_write_report_image(dir, rel, pass, "pov", pov, r, d)) == RL_OK &&
        (st = rl_cmp_write_report_image(dir, rel, pass, "overlay", over, r, d)) == RL_OK)
        st = rl_cmp_write_report_image(dir, rel, pass, "diff", diff, r, d);
done:
    rl_image_free(pov);
    rl_image_free(over);
    rl_image_free(diff);
    return st;
}

/* ---- the comparison ---- */

#define MAX_FINDINGS_PER_PASS 8

/* One image pass being compared: POV-Ray's picture, the plan, and the
 * per-pixel predictions and masks of both sides. */
typedef struct img_cmp {
    const rl_scene *s;
    rl_pov_pass pass;
    const char *pname;
    int w, h;
    size_t np;
    unsigned short *rgb, *aux;
    rl_pass_plan plan;
    pass_sets ps;
    pixel_pred *pred;
    int *ids_sol, *ids_pov;
    rl_mask *msol, *mpov, *band;
    double *diff;
    unsigned char *valid;
    double quantum, tol_lo, tol_hi;
    rl_vec3 plo, phi;
} img_cmp;

static void ic_free(img_cmp *c)
{
    sets_free(&c->ps);
    rl_povgen_plan_free(&c->plan);
    free(c->pred);
    free(c->ids_sol);
    free(c->ids_pov);
    free(c->diff);
    free(c->valid);
    free(c->rgb);
    free(c->aux);
    rl_mask_free(c->msol);
    rl_mask_free(c->mpov);
    rl_mask_free(c->band);
}

static rl_status ic_load(img_cmp *c, const char *effect, const char *png, const char *aux_png, rl_diag *d)
{
    rl_status st = rl_image_read_rgb16(png, &c->w, &c->h, &c->rgb, NULL);
    if (st != RL_OK) {
        rl_diag_set(d, 0, 0, "%s: cannot read a PNG", png);
        return st;
    }
    int aw = 0, ah = 0;
    if (c->pass == RL_PASS_POSITION && aux_png && rl_image_read_rgb16(aux_png, &aw, &ah, &c->aux, NULL) == RL_OK &&
        (aw != c->w || ah != c->h)) {
        free(c->aux);
        c->aux = NULL;
    }
    rl_povgen_opts po = {.pass = c->pass, .w = c->w, .h = c->h, .effect = effect};
    if ((st = rl_povgen_plan(c->s, &po, &c->plan, d)) != RL_OK)
        return st;
    c->np = (size_t)c->w * c->h;
    c->pred = calloc(c->np, sizeof *c->pred);
    c->ids_sol = calloc(c->np, sizeof *c->ids_sol);
    c->ids_pov = calloc(c->np, sizeof *c->ids_pov);
    c->msol = rl_mask_create(c->w, c->h);
    c->mpov = rl_mask_create(c->w, c->h);
    c->diff = calloc(c->np, sizeof *c->diff);
    c->valid = calloc(c->np, 1);
    if (!c->pred || !c->ids_sol || !c->ids_pov || !c->msol || !c->mpov || !c->diff || !c->valid ||
        sets_for(c->s, &c->plan, &c->ps) != RL_OK)
        return RL_ENOMEM;
    return RL_OK;
}

/* Both sides' value of every pixel: the solver's prediction, POV-Ray's
 * decoded picture. */
static void ic_classify(img_cmp *c)
{
    tracer tr = {c->s, NULL, true, false, false};
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t i = (size_t)y * c->w + x;
            rl_ray ray;
            rl_view_ray(&c->plan.view, x, y, &ray);
            predict(&tr, c->pass, &c->ps, ray, &c->pred[i]);
            const pixel_pred *pp = &c->pred[i];
            const unsigned short *px = c->rgb + 3 * i;
            bool black = px[0] == 0 && px[1] == 0 && px[2] == 0;
            c->ids_sol[i] = (pp->obj + 1) * 4 + (pp->value + 1);
            if (c->pass == RL_PASS_OBJECT || c->pass == RL_PASS_POSITION) {
                int po = pp->obj;   /* position without the object pass: assume the solver's */
                if (c->pass == RL_PASS_OBJECT)
                    po = rl_povgen_object_decode(px);
                else if (c->aux)
                    po = rl_povgen_object_decode(c->aux + 3 * i);
                c->ids_pov[i] = po + 2;
                c->ids_sol[i] = pp->obj + 2;
                c->msol->data[i] = pp->hit;
                c->mpov->data[i] = po >= 0;
            } else if (c->pass == RL_PASS_SHADOW) {
                c->msol->data[i] = pp->value == 1;
                /* POV-Ray's shadow: a receiver pixel lit by geometry that it renders black */
                c->mpov->data[i] = pp->value >= 0 && black;
                c->ids_pov[i] = black;
            } else {
                c->msol->data[i] = pp->value == 1;
                c->mpov->data[i] = px[0] > 32767 || px[1] > 32767 || px[2] > 32767;
                c->ids_pov[i] = c->mpov->data[i];
            }
        }
}

/* Whether pixel i differs, with a description; false (skipped) for a
 * position pixel the object pass judges. */
static bool ic_differs(img_cmp *c, int x, int y, size_t i, bool *differ, char *what, size_t nwhat, int *pov_obj)
{
    const pixel_pred *pp = &c->pred[i];
    if (c->pass == RL_PASS_POSITION) {
        rl_vec3 p = {0, 0, 0};
        bool pov_has = rl_povgen_position_decode(c->plo, c->phi, c->rgb + 3 * i, &p);
        *pov_obj = c->ids_pov[i] - 2;
        if (!pov_has || !pp->hit || *pov_obj != pp->obj)
            return false; /* the object pass judges coverage */
        rl_ray ray;
        rl_view_ray(&c->plan.view, x, y, &ray);
        double tol = c->quantum + rl_cmp_pov_error(c->s, pp->obj, ray, &pp->h) + pp->h.err;
        c->tol_lo = fmin(c->tol_lo, tol);
        c->tol_hi = fmax(c->tol_hi, tol);
        c->diff[i] = rl_v3_len(rl_v3_sub(p, pp->h.p)) / tol;
        c->valid[i] = 1;
        *differ = c->diff[i] > 1;
        snprintf(what, nwhat, "hit point %.3g x tolerance off", c->diff[i]);
    } else if (c->pass == RL_PASS_OBJECT) {
        *pov_obj = c->ids_pov[i] - 2;
        *differ = *pov_obj != pp->obj;
        snprintf(what, nwhat, "object %d where the solver sees %d", *pov_obj, pp->obj);
    } else {
        *differ = c->msol->data[i] != c->mpov->data[i];
        snprintf(what, nwhat, "%s where the solver predicts %s", c->mpov->data[i] ? "set" : "clear",
                 c->msol->data[i] ? "set" : "clear");
    }
    return true;
}

/* Per-pixel disagreements off the one-pixel band, each settled. */
static void ic_disagreements(img_cmp *c, rl_cmp_result *r, long nband)
{
    int nblame[5] = {0}, nfind = 0;
    long ndiff = 0, ncomp = 0;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t i = (size_t)y * c->w + x;
            if (c->band->data[i])
                continue;
            ncomp++;
            bool differ = false;
            char what[64];
            int pov_obj = -1;
            if (!ic_differs(c, x, y, i, &differ, what, sizeof what, &pov_obj) || !differ)
                continue;
            ndiff++;
            rl_ray ray;
            rl_view_ray(&c->plan.view, x, y, &ray);
            char ev[RL_CMP_TEXT - 64];
            rl_blame b = pixel_blame(c->s, c->pass, &c->ps, ray, &c->pred[i], pov_obj, ev, sizeof ev);
            nblame[b]++;
            if (b == RL_BLAME_POVRAY)
                c->valid[i] = 0;   /* a proven POV-Ray defect does not count as error */
            if (nfind++ < MAX_FINDINGS_PER_PASS)
                rl_cmp_add_finding(r, c->pname, -1, x, y, b, what, "%s", ev);
        }
    if (nfind > MAX_FINDINGS_PER_PASS)
        rl_cmp_add_finding(r, c->pname, -1, -1, -1, RL_BLAME_NONE, "more pixels",
                           "%d more differing pixels not listed", nfind - MAX_FINDINGS_PER_PASS);
    char intro[128];
    snprintf(intro, sizeof intro, "%ld of %ld pixels outside the %ld-pixel silhouette band differ (%.3g%%)", ndiff,
             ncomp, nband, ncomp ? 100.0 * ndiff / ncomp : 0.0);
    rl_cmp_add_blame_checks(r, c->pname, "differing pixels off band", nblame, intro, "pixels", "");
}

static rl_status ic_position_check(img_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    rl_pixel_limits lim = {1, 0, INFINITY, 1, 0, INFINITY};
    rl_pixel_result pr;
    rl_status st = rl_verdict_pixels(&lim, c->diff, c->valid, c->np, &pr, d);
    if (st != RL_OK)
        return st;
    char buf[200];
    rl_verdict_format_pixels(buf, sizeof buf, &lim, &pr);
    rl_cmp_check *k = rl_cmp_add_check(
        r, c->pname, "hit point error / tolerance", pr.n ? pr.max : 0, 1, 1, 0, 0.05,
        "%s; error in units of the per-pixel tolerance = half a 16-bit quantum of the position box "
        "(%.3g) + POV-Ray error + solver err = %.3g .. %.3g",
        buf, c->quantum, isfinite(c->tol_lo) ? c->tol_lo : 0, c->tol_hi);
    if (k) {
        k->verdict = pr.verdict;
        if (pr.n == 0)
            k->verdict = RL_WARN;
    }
    return RL_OK;
}

rl_status rl_cmp_mask_checks(const char *pname, const rl_mask *msol, const rl_mask *mpov, const rl_mask *band,
                             rl_cmp_result *r, rl_diag *d)
{
    rl_mask_overlap ov;
    rl_outline_dist od;
    rl_status st;
    if ((st = rl_mask_iou(msol, mpov, &ov, d)) != RL_OK ||
        (st = rl_mask_outline_distance(msol, mpov, &od, d)) != RL_OK)
        return st;
    long uni = ov.both + ov.only_a + ov.only_b, nb_union = 0;
    for (size_t i = 0; i < (size_t)msol->width * msol->height; i++)
        nb_union += band->data[i] && (msol->data[i] || mpov->data[i]);
    double fail = uni > 0 ? fmax(0, 1 - (double)nb_union / uni) : 1;
    double warn = uni > 0 ? 1 - 0.5 * nb_union / uni : 1;
    rl_cmp_add_check(r, pname, "IoU", ov.iou, warn, fail, 1, 0.1 * (1 - fail),
                     "IoU %.5f (both %ld, solver only %ld, POV-Ray only %ld); fail below %.5f = every band "
                     "pixel of the union (%ld of %ld) wrong, warn below %.5f = half of them",
                     ov.iou, ov.both, ov.only_a, ov.only_b, fail, nb_union, uni, warn);
    rl_cmp_add_check(r, pname, "outline distance mean", od.mean, 0.5, 1, 0, 0.05,
                     "%.3g px between the outlines (solver %ld px, POV-Ray %ld px); warn > 0.5, fail > 1 px "
                     "(outlines agree within the one-pixel band)",
                     od.mean, od.n_a, od.n_b);
    rl_cmp_add_check(r, pname, "outline distance max", od.max, 1, 1.5, 0, 0.05,
                     "%.3g px; warn > 1, fail > 1.5 px (a diagonal neighbour is 1.41 px)", od.max);
    return RL_OK;
}

static rl_status ic_mask_checks(img_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    return rl_cmp_mask_checks(c->pname, c->msol, c->mpov, c->band, r, d);
}

static rl_status ic_report(img_cmp *c, const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    rl_mask *outline = NULL;
    rl_status st;
    if (c->pass == RL_PASS_OBJECT || c->pass == RL_PASS_POSITION)
        st = rl_mask_band(c->ids_sol, c->w, c->h, &outline, d); /* silhouettes over POV-Ray's picture */
    else
        st = rl_mask_outline(c->msol, &outline, d);
    if (st == RL_OK)
        st = report_images(outdir, rel, c->pname, c->rgb, c->w, c->h, outline, c->msol, c->mpov, r, d);
    rl_mask_free(outline);
    return st;
}

/* one-pixel band: a different 8-neighbour in the solver's picture, and in
 * POV-Ray's beside it */
static rl_status ic_band(img_cmp *c, long *nband, rl_diag *d)
{
    rl_mask *band2 = NULL;
    rl_status st = rl_mask_band(c->ids_sol, c->w, c->h, &c->band, d);
    if (st == RL_OK)
        st = rl_mask_band(c->ids_pov, c->w, c->h, &band2, d);
    if (st == RL_OK)
        rl_cmp_band_merge(c->band, band2);   /* POV-Ray's band only beside the solver's: cmp_band.h */
    rl_mask_free(band2);
    *nband = st == RL_OK ? rl_mask_count(c->band) : 0;
    return st;
}

rl_status rl_cmp_image_pass(const rl_scene *s, rl_pov_pass pass, const char *effect, const char *png,
                            const char *aux_png, const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    img_cmp c;
    memset(&c, 0, sizeof c);
    c.s = s, c.pass = pass, c.pname = rl_povgen_pass_name(pass);
    if (pass != RL_PASS_POSITION && pass != RL_PASS_OBJECT && pass != RL_PASS_SHADOW && pass != RL_PASS_MIRROR &&
        pass != RL_PASS_REFRACTION) {
        rl_diag_set(d, 0, 0, "compare has no image check for the %s pass", c.pname);
        return RL_EINVAL;
    }
    long nband = 0;
    rl_status st = ic_load(&c, effect, png, aux_png, d);
    if (st == RL_OK) {
        ic_classify(&c);
        st = ic_band(&c, &nband, d);
    }
    if (st == RL_OK) {
        rl_povgen_position_box(s, &c.plo, &c.phi);
        c.quantum = 0.5 * rl_v3_len(rl_v3_sub(c.phi, c.plo)) / 65535;
        c.tol_lo = INFINITY, c.tol_hi = 0;
        ic_disagreements(&c, r, nband);
        if (pass == RL_PASS_POSITION)
            st = ic_position_check(&c, r, d);
        else if (pass != RL_PASS_OBJECT)
            st = ic_mask_checks(&c, r, d);
    }
    if (st == RL_OK && outdir)
        st = ic_report(&c, outdir, rel, r, d);
    ic_free(&c);
    return st;
}
