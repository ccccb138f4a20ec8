/* raylab effect on a curved receiver: the text and JSON of a run whose
 * images were found numerically (rl_effect_eval.h, "Curved receivers").
 * Every image is printed, real or not, visible or not, with its flags; the
 * completeness of each point's set is stated ("certified" only where
 * rl_fx_certify proved it, else "not certified"), never implied. */
#include <math.h>

#include "effect_cli.h"

static void v3(FILE *f, rl_vec3 v, bool json)
{
    fprintf(f, json ? "[%.17g, %.17g, %.17g]" : "[%.17g %.17g %.17g]", v.x, v.y, v.z);
}

static void v2(FILE *f, rl_vec3 v)
{
    if (isfinite(v.x) && isfinite(v.y))
        fprintf(f, "[%.17g, %.17g]", v.x, v.y);
    else
        fputs("null", f);
}

const char *cli_fx_img_class(const rl_fx_run *r, const rl_fx_img *im)
{
    if (r->effect->kind != RL_EFFECT_SHADOW)
        return im->real ? "real" : "imaginary";
    /* the light ray's line: the first root in front casts the shadow */
    return im->real ? "real" : im->cls == RL_TQ_BEYOND ? "beyond_light" : im->lambda < 0 ? "behind" : "past_first";
}

static const char *starts_name(const rl_fx_run *r)
{
    return r->effect->kind == RL_EFFECT_SHADOW ? "line" : r->explicit_starts ? "explicit" : "bounds_rule";
}

void cli_fx_text_curved(FILE *f, const rl_fx_run *r)
{
    fprintf(f, "curved receiver: starts %s", starts_name(r));
    if (r->effect->kind != RL_EFFECT_SHADOW)
        fprintf(f, " %d x %d%s", r->nu, r->nv, r->explicit_starts || r->rule_met ? "" : " (rule capped)");
    fprintf(f, "; completeness %s (%d of %d points certified)\n", r->certified ? "certified" : "not certified",
            r->ncertified, r->npoints);
    for (int i = 0; i < r->npoints; i++) {
        const rl_fx_point *p = &r->points[i];
        if (p->edge < 0)
            fprintf(f, "point %d vertex %d mult %d images %d", i + 1, p->va + 1, p->multiplicity, p->nimgs);
        else
            fprintf(f, "point %d edge %d-%d s %.17g%s mult %d images %d", i + 1, p->va + 1, p->vb + 1, p->s,
                    p->refined ? " refined" : "", p->multiplicity, p->nimgs);
        fputs(p->certified ? " certified" : " not certified", f);
        for (int k = 0; k < p->nimgs; k++) {
            const rl_fx_img *im = &p->imgs[k];
            fputs(k ? "; " : ": ", f);
            v3(f, im->p, false);
            if (im->has_uv)
                fprintf(f, " uv %.17g %.17g", im->u, im->w);
            fprintf(f, " lambda %.17g %s%s res %.3g", im->lambda, cli_fx_img_class(r, im),
                    im->visible ? " visible" : "", im->residual);
        }
        fputc('\n', f);
    }
    for (int e = 0; e < r->nedges; e++) {
        const rl_fx_edge *ed = &r->edges[e];
        fprintf(f, "edge %d-%d fragments %d breaks %d", ed->va + 1, ed->vb + 1, ed->npolys, ed->nbreaks);
        for (int b = 0; b < ed->nbreaks; b++)
            fprintf(f, "%s[%.12f %.12f] %d->%d", b ? ", " : ": ", ed->breaks[b].s0, ed->breaks[b].s1,
                    ed->breaks[b].before, ed->breaks[b].after);
        fputc('\n', f);
    }
}

static void json_img(FILE *f, const rl_fx_run *r, const rl_fx_img *im, bool first)
{
    fputs(first ? "{\"point\": " : ", {\"point\": ", f);
    v3(f, im->p, true);
    fputs(", \"params\": ", f);
    if (im->has_uv)
        fprintf(f, "[%.17g, %.17g]", im->u, im->w);
    else
        fputs("null", f);
    fprintf(f, ", \"lambda\": %.17g, \"class\": \"%s\", \"real\": %s, \"visible\": %s, \"residual\": %.6g", im->lambda,
            cli_fx_img_class(r, im), im->real ? "true" : "false", im->visible ? "true" : "false", im->residual);
    rl_vec3 uv = {NAN, NAN, 0};
    fputs(", \"projected\": ", f);
    if (!rl_project_point(&r->picture, r->observer, im->p, &uv))
        uv.x = NAN;
    v2(f, uv);
    fputc('}', f);
}

void cli_fx_json_points_curved(FILE *f, const rl_fx_run *r)
{
    for (int i = 0; i < r->npoints; i++) {
        const rl_fx_point *p = &r->points[i];
        fprintf(f, "      {\"index\": %d, ", i + 1);
        if (p->edge < 0)
            fprintf(f, "\"vertex\": %d, \"edge\": null, ", p->va + 1);
        else
            fprintf(f, "\"edge\": [%d, %d], \"s\": %.17g, \"refined\": %s, ", p->va + 1, p->vb + 1, p->s,
                    p->refined ? "true" : "false");
        fputs("\"q\": ", f);
        v3(f, p->q, true);
        fprintf(f, ", \"multiplicity\": %d, \"certified\": %s, \"images\": [", p->multiplicity,
                p->certified ? "true" : "false");
        for (int k = 0; k < p->nimgs; k++)
            json_img(f, r, &p->imgs[k], k == 0);
        fputs(i + 1 < r->npoints ? "]},\n" : "]}\n", f);
    }
}

/* The polyline's images k0..k1-1 in 3D and projected. */
static void json_polyline(FILE *f, const rl_fx_run *r, const rl_fx_poly *pl, int k0, int k1)
{
    fputs("\"points\": [", f);
    for (int k = k0; k < k1; k++) {
        fputs(k > k0 ? ", " : "", f);
        v3(f, r->points[pl->pt[k]].imgs[pl->im[k]].p, true);
    }
    fputs("], \"projected\": [", f);
    for (int k = k0; k < k1; k++) {
        rl_vec3 uv = {NAN, NAN, 0};
        if (!rl_project_point(&r->picture, r->observer, r->points[pl->pt[k]].imgs[pl->im[k]].p, &uv))
            uv.x = NAN;
        fputs(k > k0 ? ", " : "", f);
        v2(f, uv);
    }
    fprintf(f, "], \"s\": [%.17g, %.17g]", r->points[pl->pt[k0]].s, r->points[pl->pt[k1 - 1]].s);
}

/* clipped: the runs of visible images of each real fragment */
static void json_clipped(FILE *f, const rl_fx_run *r, const rl_fx_edge *ed)
{
    bool first = true;
    for (int p = 0; p < ed->npolys; p++) {
        const rl_fx_poly *pl = &ed->polys[p];
        for (int k = 0; k < pl->n;) {
            if (!r->points[pl->pt[k]].imgs[pl->im[k]].visible) {
                k++;
                continue;
            }
            int k1 = k;
            while (k1 < pl->n && r->points[pl->pt[k1]].imgs[pl->im[k1]].visible)
                k1++;
            fputs(first ? "{" : ", {", f);
            json_polyline(f, r, pl, k, k1);
            fputc('}', f);
            first = false, k = k1;
        }
    }
}

void cli_fx_json_edges_curved(FILE *f, const rl_fx_run *r)
{
    for (int e = 0; e < r->nedges; e++) {
        const rl_fx_edge *ed = &r->edges[e];
        fprintf(f, "      {\"edge\": [%d, %d], \"breaks\": [", ed->va + 1, ed->vb + 1);
        for (int b = 0; b < ed->nbreaks; b++)
            fprintf(f, "%s{\"s0\": %.17g, \"s1\": %.17g, \"before\": %d, \"after\": %d}", b ? ", " : "",
                    ed->breaks[b].s0, ed->breaks[b].s1, ed->breaks[b].before, ed->breaks[b].after);
        fputs("], \"fragments\": [", f);
        for (int p = 0; p < ed->npolys; p++) {
            fprintf(f, "%s{\"kind\": \"polyline\", \"real\": %s, ", p ? ", " : "", ed->polys[p].real ? "true" : "false");
            json_polyline(f, r, &ed->polys[p], 0, ed->polys[p].n);
            fputc('}', f);
        }
        fputs("], \"clipped\": [", f);
        json_clipped(f, r, ed);
        fputs(e + 1 < r->nedges ? "]},\n" : "]}\n", f);
    }
}

void cli_fx_json_head_curved(FILE *f, const rl_fx_run *r)
{
    fprintf(f, "     \"curved\": true, \"starts\": {\"kind\": \"%s\", \"nu\": %d, \"nv\": %d, \"rule_met\": %s},"
               " \"completeness\": \"%s\", \"certified_points\": %d, \"points\": %d,", starts_name(r), r->nu, r->nv,
            r->rule_met ? "true" : "false", r->certified ? "certified" : "not certified", r->ncertified, r->npoints);
    if (r->effect->kind == RL_EFFECT_REFRACTION)
        fprintf(f, " \"n\": %.17g,", r->n);
    fputc('\n', f);
}
