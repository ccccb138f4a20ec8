/* Evaluation of a scene's effect block on a plane or polygon: sources from
 * the scene (gamma applied), source points, their images, the images of the
 * edges, and their projection and clipping (rl_effect_eval.h). */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "effect_ctx.h"
#include "rl_camera.h"
#include "rl_effect_eval.h"
#include "rl_geom.h"

rl_status fx_fail(fx_ctx *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (c->why && c->whyn)
        vsnprintf(c->why, c->whyn, fmt, ap);
    va_end(ap);
    return RL_EINVAL;
}

int rl_fx_ngamma(const rl_effect *e)
{
    return e->ngamma > 0 ? e->ngamma : 1;
}

/* The light (shadows) and the observer, gamma scaling the near one of the
 * two that SPEC's series moves: the light for shadows, the observer else. */
rl_status fx_sources(fx_ctx *c, double gamma)
{
    const rl_effect *e = c->e;
    rl_fx_run *r = c->run;
    if (e->light >= 0) {
        const rl_light *l = &c->s->lights[e->light];
        /* The scene keeps a far light's direction of travel, -L. */
        r->light.far = l->far;
        r->light.pos = l->far ? rl_v3_scale(l->pos, -1) : rl_v3_scale(l->pos, e->kind == RL_EFFECT_SHADOW ? gamma : 1);
    }
    if (e->has_observer) {
        r->observer.far = e->observer_far, r->observer.pos = e->observer;
    } else if (c->s->camera.present) {
        const rl_camera *cam = &c->s->camera;
        r->observer.far = cam->far;
        r->observer.pos = cam->far ? rl_v3_sub(cam->pos, cam->look_at) : cam->pos;
    } else {
        return fx_fail(c, "effect %s: no observer (give 'observer' or a camera)", e->name);
    }
    if (!r->observer.far && e->kind != RL_EFFECT_SHADOW)
        r->observer.pos = rl_v3_scale(r->observer.pos, gamma);
    return RL_OK;
}

rl_status fx_picture(fx_ctx *c)
{
    rl_fx_picture *p = &c->run->picture;
    static const rl_vec3 ax[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    switch (c->e->picture) {
    case RL_PICTURE_XY: *p = (rl_fx_picture){{0, 0, 0}, ax[0], ax[1]}; return RL_OK;
    case RL_PICTURE_YZ: *p = (rl_fx_picture){{0, 0, 0}, ax[1], ax[2]}; return RL_OK;
    case RL_PICTURE_ZX: *p = (rl_fx_picture){{0, 0, 0}, ax[2], ax[0]}; return RL_OK;
    case RL_PICTURE_VIEW: break;
    }
    rl_view v;
    if (!c->s->camera.present || rl_camera_view(&c->s->camera, 0, 0, 0, &v) != RL_OK)
        return fx_fail(c, "effect %s: 'picture view' needs a valid camera (or say picture xy, yz or zx)", c->e->name);
    *p = (rl_fx_picture){c->s->camera.look_at, rl_v3_norm(v.right), rl_v3_norm(v.up)};
    return RL_OK;
}

static bool on_outline(fx_ctx *c, rl_vec3 p)
{
    return c->recv.noutline == 0 || rl_polygon_contains(c->recv.outline, c->recv.noutline, c->recv.plane.N, p);
}

static void image_of(fx_ctx *c, rl_vec3 q, rl_fx_img *img)
{
    rl_fx_run *r = c->run;
    memset(img, 0, sizeof *img);
    if (c->e->kind == RL_EFFECT_SHADOW) {
        rl_fx_shadow sh;
        img->cls = rl_shadow_point(&c->recv.plane, r->light, q, &sh);
        img->exists = sh.cls != RL_TQ_PARALLEL;
        img->p = img->q0 = sh.p, img->lambda = sh.t, img->v = sh.v;
        img->real = img->exists && rl_tq_real(sh.cls);
        img->visible = img->real && rl_shadow_point_visible(&c->recv.plane, r->light, r->observer, &sh);
    } else {
        rl_fx_image m;
        if (rl_mirror_exact(&c->recv.mirror, r->observer, q, &m) != RL_OK)
            return;
        img->exists = true;
        img->p = m.p, img->q0 = m.q0, img->lambda = m.lambda, img->real = m.real;
        img->v = rl_v3_dot(rl_v3_sub(q, c->recv.mirror.p0), rl_v3_cross(c->recv.mirror.V, c->recv.mirror.W));
        img->visible = m.real;
    }
    img->visible = img->visible && on_outline(c, img->p);
}

static rl_status source_points(fx_ctx *c, int per_edge)
{
    rl_fx_run *r = c->run;
    const fx_caster *k = &c->caster;
    int n = per_edge >= 2 ? k->nedges * per_edge : k->nverts;
    r->points = calloc((size_t)(n > 0 ? n : 1), sizeof *r->points);
    if (!r->points)
        return RL_ENOMEM;
    for (int i = 0; i < n; i++) {
        rl_fx_point *pt = &r->points[i];
        if (per_edge >= 2) {
            pt->edge = i / per_edge;
            pt->va = k->edges[pt->edge][0], pt->vb = k->edges[pt->edge][1];
            pt->s = (double)(i % per_edge) / (per_edge - 1);
        } else {
            pt->edge = -1, pt->va = pt->vb = i, pt->s = 0;
        }
        rl_vec3 a = k->verts[pt->va], b = k->verts[pt->vb];
        pt->q = pt->s == 0 ? a : pt->s == 1 ? b : rl_v3_madd(a, rl_v3_sub(b, a), pt->s);
        image_of(c, pt->q, &pt->img);
        pt->multiplicity = pt->img.real;
        pt->imgs = &pt->img, pt->nimgs = pt->img.exists;
    }
    r->npoints = n;
    return RL_OK;
}

static void edge_images(fx_ctx *c, rl_fx_edge *ed)
{
    rl_fx_run *r = c->run;
    rl_vec3 a = c->caster.verts[ed->va], b = c->caster.verts[ed->vb];
    if (c->e->kind == RL_EFFECT_SHADOW) {
        rl_shadow_segment(&c->recv.plane, r->light, a, b, &ed->frag);
        ed->nimag = rl_shadow_segment_imag(&c->recv.plane, r->light, a, b, ed->imag);
    } else {
        rl_mirror_segment(&c->recv.mirror, r->observer, a, b, &ed->frag);
        rl_fragment im;
        ed->nimag = rl_mirror_segment_imag(&c->recv.mirror, r->observer, a, b, &im) != RL_FRAG_NONE;
        ed->imag[0] = im;
    }
    rl_vec3 d, ab = rl_v3_sub(b, a);
    double s = 0;
    /* The crossing is reported only inside the edge (0 <= s <= 1). */
    if (fx_crossing(c->recv.plane.p0, c->recv.plane.N, a, b, &d)) {
        s = rl_v3_dot(rl_v3_sub(d, a), ab) / rl_v3_len2(ab);
        ed->has_d = s >= 0 && s <= 1;
        ed->d = d;
    }
}

static void edge_project(fx_ctx *c, rl_fx_edge *ed)
{
    rl_fx_run *r = c->run;
    rl_project_fragment(&r->picture, r->observer, &ed->frag, &ed->proj);
    for (int i = 0; i < ed->nimag; i++)
        rl_project_fragment(&r->picture, r->observer, &ed->imag[i], &ed->proj_imag[i]);
    ed->npieces = 0;
    if (ed->proj.kind == RL_FRAG_NONE)
        return;
    if (r->noutline == 0) {
        /* No outline: an unbounded plane keeps the whole image; a ray then
         * stays a ray, so there is no piece to report. */
        if (ed->proj.kind == RL_FRAG_SEGMENT)
            ed->pieces[ed->npieces++] = (rl_piece){0, 1, ed->proj.a, ed->proj.b};
        return;
    }
    ed->npieces = r->outline_ok ? rl_clip_polygon(r->outline_proj, r->noutline, &ed->proj, ed->pieces,
                                                 RL_FX_MAX_PIECES)
                                : -1;
}

static rl_status project_all(fx_ctx *c)
{
    rl_fx_run *r = c->run;
    int nv = c->caster.nverts, no = c->recv.noutline;
    r->nverts = nv, r->noutline = no;
    r->verts_proj = calloc((size_t)(nv > 0 ? nv : 1), sizeof *r->verts_proj);
    r->verts_ok = calloc((size_t)(nv > 0 ? nv : 1), sizeof *r->verts_ok);
    r->outline = calloc((size_t)(no > 0 ? no : 1), sizeof *r->outline);
    r->outline_proj = calloc((size_t)(no > 0 ? no : 1), sizeof *r->outline_proj);
    if (!r->verts_proj || !r->verts_ok || !r->outline || !r->outline_proj)
        return RL_ENOMEM;
    for (int i = 0; i < nv; i++)
        r->verts_ok[i] = rl_project_point(&r->picture, r->observer, c->caster.verts[i], &r->verts_proj[i]);
    r->outline_ok = true;
    for (int i = 0; i < no; i++) {
        r->outline[i] = c->recv.outline[i];
        r->outline_ok = rl_project_point(&r->picture, r->observer, r->outline[i], &r->outline_proj[i]) &&
                        r->outline_ok;
    }
    r->edges = calloc((size_t)(c->caster.nedges > 0 ? c->caster.nedges : 1), sizeof *r->edges);
    if (!r->edges)
        return RL_ENOMEM;
    r->nedges = c->caster.nedges;
    for (int i = 0; i < r->nedges; i++) {
        rl_fx_edge *ed = &r->edges[i];
        ed->va = c->caster.edges[i][0], ed->vb = c->caster.edges[i][1];
        edge_images(c, ed);
        edge_project(c, ed);
    }
    return RL_OK;
}

/* The caster, and whether the receiver is a plane (closed forms) or
 * curved (*curved: the numerical path). */
static rl_status check_kinds(fx_ctx *c, bool *curved)
{
    const rl_effect *e = c->e;
    if (fx_caster_get(c->s, e->object, &c->caster) != RL_OK)
        return fx_fail(c, "effect %s: the caster %s is not a polyhedron, polyline or points", e->name,
                       fx_object_name(c->s, e->object));
    *curved = !fx_receiver_get(c->s, e->surface, &c->recv);
    if (!*curved && e->kind == RL_EFFECT_REFRACTION)
        return fx_fail(c, "effect %s: not yet: refraction on a plane", e->name);
    return RL_OK;
}

static rl_status planar_eval(fx_ctx *c, int per_edge)
{
    rl_fx_run *run = c->run;
    if (c->e->kind == RL_EFFECT_SHADOW)
        run->side_visible = rl_shadow_side_visible(&c->recv.plane, run->light, run->observer);
    rl_status st = source_points(c, per_edge);
    return st == RL_OK ? project_all(c) : st;
}

rl_status rl_fx_run_eval(const rl_scene *s, int k, int g, int per_edge, rl_fx_run *run, char *why, size_t whyn)
{
    memset(run, 0, sizeof *run);
    if (k < 0 || k >= s->neffects)
        return RL_EINVAL;
    fx_ctx c;
    memset(&c, 0, sizeof c);
    c.s = s, c.e = &s->effects[k], c.run = run, c.why = why, c.whyn = whyn;
    if (g < 0 || g >= rl_fx_ngamma(c.e))
        return fx_fail(&c, "effect %s has no gamma %d", c.e->name, g + 1);
    run->effect = c.e;
    run->gamma = c.e->ngamma > 0 ? c.e->gamma[g] : 1;
    bool curved = false;
    rl_status st = check_kinds(&c, &curved);
    if (st == RL_OK)
        st = fx_sources(&c, run->gamma);
    if (st == RL_OK)
        st = fx_picture(&c);
    per_edge = per_edge > 0 ? per_edge : c.e->per_edge;
    if (st == RL_OK)
        st = curved ? fx_curved_eval(&c, per_edge) : planar_eval(&c, per_edge);
    fx_caster_free(&c.caster);
    if (st != RL_OK)
        rl_fx_run_free(run);
    return st;
}

void rl_fx_run_free(rl_fx_run *run)
{
    if (!run)
        return;
    fx_curved_free(run);
    free(run->points);
    free(run->edges);
    free(run->verts_proj);
    free(run->verts_ok);
    free(run->outline);
    free(run->outline_proj);
    const rl_effect *e = run->effect;
    memset(run, 0, sizeof *run);
    run->effect = e;
}
