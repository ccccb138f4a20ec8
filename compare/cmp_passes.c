/* cmp_passes.c: rendered passes against the solver's per-pixel predictions
 * (docs/validate.md, "passes").  The solver shoots the camera ray of every
 * pixel exactly as POV-Ray does (rl_povgen_view, rl_view_ray), follows it
 * through the objects povgen instantiates for that pass, and predicts the
 * pixel: object id, hit point, or mask bit.  Pixels are compared outside a
 * one-pixel band around the silhouettes and outlines; inside the band only
 * the area metrics (IoU, outline distance) see them. */
#include "cmp_impl.h"
#include "cmp_band.h"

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
    return o->kind != RL_SURF_POLYLINE && o->kind != RL_SURF_POINTS;
}

static bool mat_reflects(const rl_scene *s, int k)
{
    int m = s->objects[k].material;
    return m >= 0 && m < s->nmaterials && s->materials[m].reflect > 0;
}

static bool mat_glass(const rl_scene *s, int k)
{
    int m = s->objects[k].material;
    return m >= 0 && m < s->nmaterials && s->materials[m].ior > 0 && s->materials[m].transmit > 0;
}

static bool is_caster(const rl_object *o)
{
    return !is_surface(o) || o->kind == RL_SURF_POLYHEDRON;
}

static const rl_effect *find_effect(const rl_scene *s, const char *kind)
{
    for (int i = 0; i < s->neffects; i++)
        if (!strcmp(s->effects[i].kind, kind))
            return &s->effects[i];
    return NULL;
}

bool rl_cmp_pass_needed(const rl_scene *s, rl_pov_pass pass)
{
    int nsurf = 0, nparam = 0, nmirror = 0, nglass = 0, ncaster = 0;
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        nsurf += is_surface(o);
        nparam += o->kind == RL_SURF_PARAMETRIC;
        nmirror += mat_reflects(s, k);
        nglass += mat_glass(s, k);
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
        return s->nlights > 0 && (find_effect(s, "shadow") || nsurf >= 2);
    case RL_PASS_MIRROR:
        return find_effect(s, "mirror") || (nmirror > 0 && ncaster > 0);
    case RL_PASS_REFRACTION:
        return find_effect(s, "refraction") || (nglass > 0 && ncaster > 0);
    default:
        return false;
    }
}

/* ---- tracing through a subset of the objects ---- */

typedef struct tracer {
    const rl_scene *s;
    const char *method;    /* NULL: each object's default; "interval": certified */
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
    rl_hit buf[RL_MAX_HITS];
    bool found = false;
    for (int k = 0; k < s->nobjects; k++) {
        if (set && !set[k])
            continue;
        int n = rl_object_line_hits(s, k, ray, &opts, buf, RL_MAX_HITS, NULL);
        for (int i = 0; i < n; i++) {
            if (buf[i].flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE))
                continue;
            if (!found || buf[i].t < out->t) {
                *out = buf[i];
                found = true;
            }
            break;
        }
    }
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
                if (!tr->method || strcmp(tr->method, "interval"))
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

/* The objects povgen instantiates for a pass (povgen/pg_passes.c). */
static rl_status sets_for(const rl_scene *s, rl_pov_pass pass, pass_sets *ps)
{
    int n = s->nobjects > 0 ? s->nobjects : 1;
    ps->visible = calloc((size_t)n, 1);
    ps->scene = calloc((size_t)n, 1);
    ps->target = calloc((size_t)n, 1);
    ps->light = 0;
    if (!ps->visible || !ps->scene || !ps->target)
        return RL_ENOMEM;
    const rl_effect *e = NULL;
    if (pass == RL_PASS_SHADOW)
        e = find_effect(s, "shadow");
    else if (pass == RL_PASS_MIRROR)
        e = find_effect(s, "mirror");
    else if (pass == RL_PASS_REFRACTION)
        e = find_effect(s, "refraction");
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        switch (pass) {
        case RL_PASS_SHADOW:
            if (e) {
                ps->visible[k] = k == e->surface;
                ps->scene[k] = k == e->surface || k == e->object;
            } else {
                ps->visible[k] = is_surface(o);
                ps->scene[k] = 1;
            }
            break;
        case RL_PASS_MIRROR:
            if (e) {
                ps->visible[k] = k == e->surface;
                ps->target[k] = k == e->object;
            } else {
                ps->visible[k] = mat_reflects(s, k);
                ps->target[k] = !mat_reflects(s, k) && is_caster(o);
            }
            ps->scene[k] = ps->visible[k] || ps->target[k];
            break;
        case RL_PASS_REFRACTION:
            if (e) {
                ps->visible[k] = k == e->surface;
                ps->target[k] = k == e->object;
            } else {
                ps->visible[k] = mat_glass(s, k);
                ps->target[k] = !mat_glass(s, k) && is_caster(o);
            }
            ps->scene[k] = ps->visible[k] || ps->target[k];
            break;
        default:
            ps->visible[k] = ps->scene[k] = is_surface(o);
        }
    }
    if (e && pass == RL_PASS_SHADOW && e->light >= 0)
        ps->light = e->light;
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
        int m = s->objects[h.obj].material;
        double ior = m >= 0 && m < s->nmaterials ? s->materials[m].ior : 1;
        bool entering = rl_v3_dot(dir, h.N) < 0;
        double n = entering ? 1 / ior : ior;
        rl_vec3 R;
        if (!rl_refract(dir, h.N, n, &R))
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
static rl_blame pixel_blame(const rl_scene *s, rl_pov_pass pass, const pass_sets *ps, rl_ray ray,
                            const pixel_pred *sol, int pov_obj, char *ev, size_t nev)
{
    tracer tc = {s, "interval", true, false, false};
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

rl_status rl_cmp_image_pass(const rl_scene *s, rl_pov_pass pass, const char *png, const char *aux_png,
                            const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    const char *pname = rl_povgen_pass_name(pass);
    if (pass != RL_PASS_POSITION && pass != RL_PASS_OBJECT && pass != RL_PASS_SHADOW && pass != RL_PASS_MIRROR &&
        pass != RL_PASS_REFRACTION) {
        rl_diag_set(d, 0, 0, "compare has no image check for the %s pass", pname);
        return RL_EINVAL;
    }
    int w, h, aw = 0, ah = 0;
    unsigned short *rgb = NULL, *aux = NULL;
    rl_status st = rl_image_read_rgb16(png, &w, &h, &rgb, NULL);
    if (st != RL_OK) {
        rl_diag_set(d, 0, 0, "%s: cannot read a PNG", png);
        return st;
    }
    if (pass == RL_PASS_POSITION && aux_png && rl_image_read_rgb16(aux_png, &aw, &ah, &aux, NULL) == RL_OK &&
        (aw != w || ah != h)) {
        free(aux);
        aux = NULL;
    }
    rl_view view;
    if ((st = rl_povgen_view(s, w, h, &view)) != RL_OK) {
        free(rgb);
        free(aux);
        rl_diag_set(d, 0, 0, "the scene's camera is degenerate");
        return st;
    }
    size_t np = (size_t)w * h;
    pass_sets ps;
    memset(&ps, 0, sizeof ps);
    pixel_pred *pred = calloc(np, sizeof *pred);
    int *ids_sol = calloc(np, sizeof *ids_sol), *ids_pov = calloc(np, sizeof *ids_pov);
    rl_mask *msol = rl_mask_create(w, h), *mpov = rl_mask_create(w, h), *band = NULL, *band2 = NULL,
            *outline = NULL;
    double *diff = calloc(np, sizeof *diff);
    unsigned char *valid = calloc(np, 1);
    if (!pred || !ids_sol || !ids_pov || !msol || !mpov || !diff || !valid || sets_for(s, pass, &ps) != RL_OK) {
        st = RL_ENOMEM;
        goto done;
    }
    tracer tr = {s, NULL, true, false, false};
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            rl_ray ray;
            rl_view_ray(&view, x, y, &ray);
            predict(&tr, pass, &ps, ray, &pred[i]);
            const unsigned short *px = rgb + 3 * i;
            ids_sol[i] = (pred[i].obj + 1) * 4 + (pred[i].value + 1);
            switch (pass) {
            case RL_PASS_OBJECT:
            case RL_PASS_POSITION: {
                int po = pred[i].obj;   /* position without the object pass: assume the solver's */
                if (pass == RL_PASS_OBJECT)
                    po = rl_povgen_object_decode(px);
                else if (aux)
                    po = rl_povgen_object_decode(aux + 3 * i);
                ids_pov[i] = po + 2;
                ids_sol[i] = pred[i].obj + 2;
                msol->data[i] = pred[i].hit;
                mpov->data[i] = po >= 0;
                break;
            }
            case RL_PASS_SHADOW:
                msol->data[i] = pred[i].value == 1;
                /* POV-Ray's shadow: a receiver pixel lit by geometry that it renders black */
                mpov->data[i] = pred[i].value >= 0 && px[0] == 0 && px[1] == 0 && px[2] == 0;
                ids_pov[i] = px[0] == 0 && px[1] == 0 && px[2] == 0;
                break;
            default:
                msol->data[i] = pred[i].value == 1;
                mpov->data[i] = px[0] > 32767 || px[1] > 32767 || px[2] > 32767;
                ids_pov[i] = mpov->data[i];
            }
        }
    /* one-pixel band: a different 8-neighbour in either side's picture */
    if ((st = rl_mask_band(ids_sol, w, h, &band, d)) != RL_OK || (st = rl_mask_band(ids_pov, w, h, &band2, d)) != RL_OK)
        goto done;
    rl_cmp_band_merge(band, band2);   /* POV-Ray's band only beside the solver's: cmp_band.h */
    long nband = rl_mask_count(band);

    /* per-pixel disagreements off the band */
    int nblame[5] = {0}, nfind = 0;
    long ndiff = 0, ncomp = 0;
    rl_vec3 plo, phi;
    rl_povgen_position_box(s, &plo, &phi);
    double quantum = 0.5 * rl_v3_len(rl_v3_sub(phi, plo)) / 65535;
    double tol_lo = INFINITY, tol_hi = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            if (band->data[i])
                continue;
            ncomp++;
            bool differ;
            char what[64];
            int pov_obj = -1;
            rl_vec3 pp = {0, 0, 0};
            if (pass == RL_PASS_POSITION) {
                bool pov_has = rl_povgen_position_decode(plo, phi, rgb + 3 * i, &pp);
                pov_obj = ids_pov[i] - 2;
                if (!pov_has || !pred[i].hit || pov_obj != pred[i].obj)
                    continue; /* the object pass judges coverage */
                rl_ray ray;
                rl_view_ray(&view, x, y, &ray);
                double tol = quantum + rl_cmp_pov_error(s, pred[i].obj, ray, &pred[i].h) + pred[i].h.err;
                tol_lo = fmin(tol_lo, tol);
                tol_hi = fmax(tol_hi, tol);
                diff[i] = rl_v3_len(rl_v3_sub(pp, pred[i].h.p)) / tol;
                valid[i] = 1;
                differ = diff[i] > 1;
                snprintf(what, sizeof what, "hit point %.3g x tolerance off", diff[i]);
            } else if (pass == RL_PASS_OBJECT) {
                pov_obj = ids_pov[i] - 2;
                differ = pov_obj != pred[i].obj;
                snprintf(what, sizeof what, "object %d where the solver sees %d", pov_obj, pred[i].obj);
            } else {
                differ = msol->data[i] != mpov->data[i];
                snprintf(what, sizeof what, "%s where the solver predicts %s", mpov->data[i] ? "set" : "clear",
                         msol->data[i] ? "set" : "clear");
            }
            if (!differ)
                continue;
            ndiff++;
            rl_ray ray;
            rl_view_ray(&view, x, y, &ray);
            char ev[RL_CMP_TEXT - 64];
            rl_blame b = pixel_blame(s, pass, &ps, ray, &pred[i], pov_obj, ev, sizeof ev);
            nblame[b]++;
            if (b == RL_BLAME_POVRAY)
                valid[i] = 0;   /* a proven POV-Ray defect does not count as error */
            if (nfind++ < MAX_FINDINGS_PER_PASS)
                rl_cmp_add_finding(r, pname, -1, x, y, b, what, "%s", ev);
        }
    if (nfind > MAX_FINDINGS_PER_PASS)
        rl_cmp_add_finding(r, pname, -1, -1, -1, RL_BLAME_NONE, "more pixels",
                           "%d more differing pixels not listed", nfind - MAX_FINDINGS_PER_PASS);
    int unexplained = nblame[RL_BLAME_SOLVER] + nblame[RL_BLAME_INPUT] + nblame[RL_BLAME_UNKNOWN];
    rl_cmp_add_check(r, pname, "differing pixels off band", unexplained, 0, 0, 0, 0,
                     "%ld of %ld pixels outside the %ld-pixel silhouette band differ (%.3g%%): %d POV-Ray "
                     "defects, %d solver, %d input, %d unproven (limit 0 not proven to be POV-Ray's)",
                     ndiff, ncomp, nband, ncomp ? 100.0 * ndiff / ncomp : 0.0, nblame[RL_BLAME_POVRAY],
                     nblame[RL_BLAME_SOLVER], nblame[RL_BLAME_INPUT], nblame[RL_BLAME_UNKNOWN]);
    rl_cmp_add_check(r, pname, "POV-Ray defects", nblame[RL_BLAME_POVRAY], 0, INFINITY, 0, 0,
                     "%d pixels where POV-Ray is proven wrong (WARN when any)", nblame[RL_BLAME_POVRAY]);

    if (pass == RL_PASS_POSITION) {
        rl_pixel_limits lim = {1, 0, INFINITY, 1, 0, INFINITY};
        rl_pixel_result pr;
        if ((st = rl_verdict_pixels(&lim, diff, valid, np, &pr, d)) != RL_OK)
            goto done;
        char buf[200];
        rl_verdict_format_pixels(buf, sizeof buf, &lim, &pr);
        rl_cmp_check *c = rl_cmp_add_check(
            r, pname, "hit point error / tolerance", pr.n ? pr.max : 0, 1, 1, 0, 0.05,
            "%s; error in units of the per-pixel tolerance = half a 16-bit quantum of the position box "
            "(%.3g) + POV-Ray error + solver err = %.3g .. %.3g",
            buf, quantum, isfinite(tol_lo) ? tol_lo : 0, tol_hi);
        if (c) {
            c->verdict = pr.verdict;
            if (pr.n == 0)
                c->verdict = RL_WARN;
        }
    } else if (pass != RL_PASS_OBJECT) {
        rl_mask_overlap ov;
        rl_outline_dist od;
        if ((st = rl_mask_iou(msol, mpov, &ov, d)) != RL_OK || (st = rl_mask_outline_distance(msol, mpov, &od, d)) != RL_OK)
            goto done;
        long uni = ov.both + ov.only_a + ov.only_b;
        long nb_union = 0;
        for (size_t i = 0; i < np; i++)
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
    }
    if (outdir) {
        if ((st = rl_mask_outline(msol, &outline, d)) != RL_OK)
            goto done;
        if (pass == RL_PASS_OBJECT || pass == RL_PASS_POSITION) {
            /* silhouettes: the solver's band drawn over POV-Ray's picture */
            rl_mask_free(outline);
            outline = NULL;
            if ((st = rl_mask_band(ids_sol, w, h, &outline, d)) != RL_OK)
                goto done;
        }
        st = report_images(outdir, rel, pname, rgb, w, h, outline, msol, mpov, r, d);
    }
done:
    sets_free(&ps);
    free(pred);
    free(ids_sol);
    free(ids_pov);
    free(diff);
    free(valid);
    free(rgb);
    free(aux);
    rl_mask_free(msol);
    rl_mask_free(mpov);
    rl_mask_free(band);
    rl_mask_free(band2);
    rl_mask_free(outline);
    return st;
}
