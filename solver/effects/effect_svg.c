/* The picture-plane view of an effect run as SVG, after the book's figures
 * 1.66, 1.67, 1.71 and 1.72: object edges, the outline, the effect, and its
 * imaginary parts dashed.  Picture coordinates: u right, v up.  A curved
 * receiver is drawn as its iso-lines, the effect as its fragments
 * (polylines), the visible pieces thicker. */
#include <math.h>

#include "rl_effect_eval.h"

#define SVG_SIZE 800.0
#define SVG_MARGIN 20.0

typedef struct view {
    double lo[2], hi[2], scale;
} view;

static void grow(view *v, rl_vec3 p)
{
    if (!isfinite(p.x) || !isfinite(p.y))
        return;
    v->lo[0] = fmin(v->lo[0], p.x), v->hi[0] = fmax(v->hi[0], p.x);
    v->lo[1] = fmin(v->lo[1], p.y), v->hi[1] = fmax(v->hi[1], p.y);
}

static void grow_frag(view *v, const rl_fragment *f)
{
    if (f->kind != RL_FRAG_NONE)
        grow(v, f->a);
    if (f->kind == RL_FRAG_SEGMENT)
        grow(v, f->b);
}

static bool img_uv(const rl_fx_run *r, const rl_fx_poly *pl, int k, rl_vec3 *uv)
{
    return rl_project_point(&r->picture, r->observer, r->points[pl->pt[k]].imgs[pl->im[k]].p, uv);
}

static void grow_curved(view *v, const rl_fx_run *r)
{
    for (int i = 0; i < r->niso * RL_FX_ISO_PTS; i++)
        grow(v, r->iso[i]);
    for (int e = 0; e < r->nedges; e++)
        for (int p = 0; p < r->edges[e].npolys; p++)
            for (int k = 0; k < r->edges[e].polys[p].n; k++) {
                rl_vec3 uv;
                if (img_uv(r, &r->edges[e].polys[p], k, &uv))
                    grow(v, uv);
            }
}

static view make_view(const rl_fx_run *r)
{
    view v = {{INFINITY, INFINITY}, {-INFINITY, -INFINITY}, 1};
    if (r->curved)
        grow_curved(&v, r);
    for (int i = 0; i < r->nverts; i++)
        if (r->verts_ok[i])
            grow(&v, r->verts_proj[i]);
    for (int i = 0; r->outline_ok && i < r->noutline; i++)
        grow(&v, r->outline_proj[i]);
    for (int i = 0; i < r->nedges; i++) {
        grow_frag(&v, &r->edges[i].proj);
        for (int k = 0; k < r->edges[i].nimag; k++)
            grow_frag(&v, &r->edges[i].proj_imag[k]);
    }
    if (!(v.lo[0] <= v.hi[0]))
        v.lo[0] = v.lo[1] = -1, v.hi[0] = v.hi[1] = 1;
    double w = fmax(v.hi[0] - v.lo[0], v.hi[1] - v.lo[1]);
    v.scale = (SVG_SIZE - 2 * SVG_MARGIN) / (w > 0 ? w : 1);
    return v;
}

static double px(const view *v, rl_vec3 p) { return SVG_MARGIN + (p.x - v->lo[0]) * v->scale; }
static double py(const view *v, rl_vec3 p) { return SVG_SIZE - SVG_MARGIN - (p.y - v->lo[1]) * v->scale; }

static void line(FILE *f, const view *v, rl_vec3 a, rl_vec3 b, const char *color, double width, bool dashed)
{
    fprintf(f, "<line x1=\"%.3f\" y1=\"%.3f\" x2=\"%.3f\" y2=\"%.3f\" stroke=\"%s\" stroke-width=\"%.1f\"%s/>\n",
            px(v, a), py(v, a), px(v, b), py(v, b), color, width, dashed ? " stroke-dasharray=\"6 4\"" : "");
}

/* A ray is drawn far enough to leave the view (the SVG clips it). */
static void frag(FILE *f, const view *v, const rl_fragment *g, const char *color, bool dashed)
{
    if (g->kind == RL_FRAG_SEGMENT)
        line(f, v, g->a, g->b, color, 2, dashed);
    if (g->kind == RL_FRAG_RAY) {
        double far = 4 * SVG_SIZE / v->scale / fmax(rl_v3_len(g->b), 1e-300);
        line(f, v, g->a, rl_v3_madd(g->a, g->b, far), color, 2, dashed);
    }
}

/* Iso-lines of the receiver, then each fragment: real solid, imaginary
 * dashed, visible pieces thicker. */
static void draw_curved(FILE *f, const view *v, const rl_fx_run *r)
{
    for (int l = 0; l < r->niso; l++)
        for (int k = 1; k < RL_FX_ISO_PTS; k++) {
            rl_vec3 a = r->iso[l * RL_FX_ISO_PTS + k - 1], b = r->iso[l * RL_FX_ISO_PTS + k];
            if (isfinite(a.x) && isfinite(b.x))
                line(f, v, a, b, "#9db4e8", 0.8, false);
        }
    for (int e = 0; e < r->nedges; e++)
        for (int p = 0; p < r->edges[e].npolys; p++) {
            const rl_fx_poly *pl = &r->edges[e].polys[p];
            for (int k = 1; k < pl->n; k++) {
                rl_vec3 a, b;
                bool vis = r->points[pl->pt[k - 1]].imgs[pl->im[k - 1]].visible &&
                           r->points[pl->pt[k]].imgs[pl->im[k]].visible;
                if (img_uv(r, pl, k - 1, &a) && img_uv(r, pl, k, &b))
                    line(f, v, a, b, "#c03030", vis ? 2.5 : 1.2, !pl->real);
            }
        }
}

bool rl_fx_svg(FILE *f, const rl_fx_run *r)
{
    view v = make_view(r);
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\">\n",
            SVG_SIZE, SVG_SIZE, SVG_SIZE, SVG_SIZE);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    if (r->outline_ok && r->noutline > 0) {
        fputs("<polygon fill=\"#dde8ff\" stroke=\"#2050c0\" stroke-width=\"1.5\" points=\"", f);
        for (int i = 0; i < r->noutline; i++)
            fprintf(f, "%s%.3f,%.3f", i ? " " : "", px(&v, r->outline_proj[i]), py(&v, r->outline_proj[i]));
        fputs("\"/>\n", f);
    }
    if (r->curved)
        draw_curved(f, &v, r);
    for (int i = 0; i < r->nedges; i++) {
        const rl_fx_edge *e = &r->edges[i];
        if (r->verts_ok[e->va] && r->verts_ok[e->vb])
            line(f, &v, r->verts_proj[e->va], r->verts_proj[e->vb], "#808080", 1.5, false);
        for (int k = 0; k < e->nimag; k++)
            frag(f, &v, &e->proj_imag[k], "#c03030", true);
        if (r->noutline == 0)
            frag(f, &v, &e->proj, "#c03030", false);
        for (int k = 0; r->noutline > 0 && k < e->npieces; k++)
            line(f, &v, e->pieces[k].a, e->pieces[k].b, "#c03030", 2.5, false);
    }
    fputs("</svg>\n", f);
    return !ferror(f);
}
