/* The curved path of rl_fx_run_eval (effect_ctx.h): the query, the source
 * points (the vertices, or each edge as N points with its breaks and
 * fragments, curved_frag.c), the caster and the receiver's iso-lines
 * projected for drawing. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curved_run.h"

#define ISO_LINES 9

rl_status fx_curved_edges(fx_ctx *c, fx_crun *cr, int per_edge);

static rl_status vertex_points(fx_ctx *c, fx_crun *cr)
{
    rl_fx_run *run = c->run;
    run->points = calloc((size_t)(c->caster.nverts > 0 ? c->caster.nverts : 1), sizeof *run->points);
    if (!run->points)
        return RL_ENOMEM;
    for (int i = 0; i < c->caster.nverts; i++) {
        rl_fx_point *pt = &run->points[i];
        pt->edge = -1, pt->va = pt->vb = i;
        rl_status st = fx_crun_point(c, cr, c->caster.verts[i], pt);
        if (st != RL_OK)
            return st;
        run->npoints++;
    }
    return RL_OK;
}

/* ISO_LINES lines of constant u and of constant v, projected (NaN where a
 * point does not project): the receiver drawn as a mesh, as the book's
 * figures draw curved mirrors. */
static rl_status iso_lines(fx_crun *cr, rl_fx_run *run)
{
    const rl_param_fn *f = &cr->fn;
    run->niso = 2 * ISO_LINES;
    run->iso = malloc(sizeof *run->iso * (size_t)(run->niso * RL_FX_ISO_PTS));
    if (!run->iso)
        return RL_ENOMEM;
    for (int l = 0; l < run->niso; l++)
        for (int k = 0; k < RL_FX_ISO_PTS; k++) {
            double a = (double)(l % ISO_LINES) / (ISO_LINES - 1), b = (double)k / (RL_FX_ISO_PTS - 1);
            double u = f->umin + (f->umax - f->umin) * (l < ISO_LINES ? a : b);
            double v = f->vmin + (f->vmax - f->vmin) * (l < ISO_LINES ? b : a);
            rl_vec3 p, uv = rl_v3(NAN, NAN, 0);
            f->eval(f->ctx, u, v, &p, NULL, NULL);
            if (!rl_project_point(&run->picture, run->observer, p, &uv))
                uv = rl_v3(NAN, NAN, 0);
            run->iso[l * RL_FX_ISO_PTS + k] = uv;
        }
    return RL_OK;
}

static rl_status project_caster(fx_ctx *c)
{
    rl_fx_run *run = c->run;
    int nv = c->caster.nverts;
    run->nverts = nv;
    run->verts_proj = calloc((size_t)(nv > 0 ? nv : 1), sizeof *run->verts_proj);
    run->verts_ok = calloc((size_t)(nv > 0 ? nv : 1), sizeof *run->verts_ok);
    if (!run->verts_proj || !run->verts_ok)
        return RL_ENOMEM;
    for (int i = 0; i < nv; i++)
        run->verts_ok[i] = rl_project_point(&run->picture, run->observer, c->caster.verts[i], &run->verts_proj[i]);
    return RL_OK;
}

rl_status fx_curved_eval(fx_ctx *c, int per_edge)
{
    fx_crun cr;
    rl_fx_run *run = c->run;
    run->curved = true;
    rl_status st = fx_crun_init(c, &cr);
    if (st == RL_OK)
        st = project_caster(c);
    if (st == RL_OK)
        st = per_edge >= 2 ? fx_curved_edges(c, &cr, per_edge) : vertex_points(c, &cr);
    if (st == RL_OK && c->e->kind != RL_EFFECT_SHADOW && !cr.implicit)
        st = iso_lines(&cr, run);
    for (int i = 0; st == RL_OK && i < run->npoints; i++)
        run->ncertified += run->points[i].certified;
    run->certified = st == RL_OK && run->npoints > 0 && run->ncertified == run->npoints;
    fx_crun_free(&cr);
    return st;
}

void fx_curved_free(rl_fx_run *run)
{
    if (!run || !run->curved)
        return;
    for (int i = 0; run->points && i < run->npoints; i++)
        free(run->points[i].imgs);
    for (int e = 0; run->edges && e < run->nedges; e++) {
        rl_fx_edge *ed = &run->edges[e];
        for (int k = 0; k < ed->npolys; k++) {
            free(ed->polys[k].pt);
            free(ed->polys[k].im);
        }
        free(ed->polys);
        free(ed->breaks);
    }
    free(run->iso);
}
