/* raylab effect shadow|mirror|refraction SCENE [--json] [--svg FILE] [--per-edge N]:
 * evaluate the scene's effect blocks of one kind (solver/effects).  Output
 * is built in memory and written only when every run succeeded; SVG files
 * go to a temporary file renamed into place. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "effect_cli.h"
#include "rl_effect_eval.h"

static const char effect_help[] =
    "usage: raylab effect shadow|mirror|refraction SCENE [--json] [--svg FILE] [--per-edge N]\n"
    "Evaluates the scene's effect blocks of that kind, one run per gamma of the\n"
    "effect's series: in closed form on planes and polygons, numerically on curved\n"
    "receivers (mirror, refraction: parametric, explicit, ellipsoids; shadow: any\n"
    "surface, the first hit of the light ray).\n"
    "Text, per run: a header line, then one line per source point\n"
    "  point I vertex K | edge A-B s S  mult M  image [x y z] [mirror_point [x y z]]\n"
    "      lambda L CLASS [visible]\n"
    "and one line per edge image: edge A-B none | segment [a] [b] | ray [start] dir [d].\n"
    "--json: per run the source points with their images (point, mirror_point, lambda,\n"
    "real, visible, projected), the edge fragments in 3D and in picture coordinates,\n"
    "and the pieces clipped by the projected outline.\n"
    "Curved receivers: every image of each point (point, surface parameters, lambda,\n"
    "real, visible, residual), per edge the breaks (where the real image count\n"
    "changes, to 1e-9 in s) and the fragments (polylines) with their visible pieces;\n"
    "each point says whether its set of images is proven complete ('certified',\n"
    "mirror and refraction on receivers with parameters) or not ('not certified').\n"
    "--svg FILE: the picture-plane view (one run: FILE; several: FILE with -NAME-G\n"
    "before .svg).  --per-edge N: each edge as N points instead of the vertices.\n"
    "Exit 2 on bad usage, a bad scene, no effect of that kind, or what is not done yet\n"
    "(refraction on planes; mirror and refraction on an unbounded quadric without a box).\n";

typedef struct args {
    const char *kind, *scene, *svg;
    bool json;
    int per_edge;
} args;

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (cli_is_help(s)) {
            fputs(effect_help, stdout);
            return -1;
        }
        if (!strcmp(s, "--json")) {
            a->json = true;
        } else if (!strcmp(s, "--svg") && i + 1 < argc) {
            a->svg = argv[++i];
        } else if (!strcmp(s, "--per-edge") && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (*end || n < 2 || n > 100000) {
                fprintf(stderr, "raylab effect: --per-edge is 2 to 100000\n");
                return CLI_EXIT_USAGE;
            }
            a->per_edge = (int)n;
        } else if (s[0] == '-' && s[1]) {
            fprintf(stderr, "raylab effect: unknown option or missing value '%s'\n%s", s, effect_help);
            return CLI_EXIT_USAGE;
        } else if (!a->kind) {
            a->kind = s;
        } else if (!a->scene) {
            a->scene = s;
        } else {
            fprintf(stderr, "raylab effect: one scene only ('%s')\n", s);
            return CLI_EXIT_USAGE;
        }
    }
    if (!a->scene || (strcmp(a->kind, "shadow") && strcmp(a->kind, "mirror") && strcmp(a->kind, "refraction"))) {
        fputs(effect_help, stderr);
        return CLI_EXIT_USAGE;
    }
    return 0;
}

static void vec(FILE *f, rl_vec3 v) { fprintf(f, "[%.17g, %.17g, %.17g]", v.x, v.y, v.z); }
static void vec2(FILE *f, rl_vec3 v) { fprintf(f, "[%.17g, %.17g]", v.x, v.y); }
static void tvec(FILE *f, rl_vec3 v) { fprintf(f, "[%.17g %.17g %.17g]", v.x, v.y, v.z); }

static const char *class_name(const rl_fx_img *im, rl_effect_kind k)
{
    static const char *const names[] = {"parallel", "beyond_light", "behind_plane", "on_plane", "real"};
    if (k != RL_EFFECT_SHADOW)
        return im->exists ? (im->real ? "real" : "imaginary") : "none";
    return names[im->cls];
}

static void text_run(FILE *f, const rl_scene *s, const rl_fx_run *r)
{
    const rl_effect *e = r->effect;
    fprintf(f, "effect %s kind %s object %s on %s gamma %.17g", e->name, rl_effect_kind_name(e->kind),
            s->objects[e->object].name, s->objects[e->surface].name, r->gamma);
    if (e->kind == RL_EFFECT_SHADOW) {
        fprintf(f, " light %s ", r->light.far ? "far" : "point");
        tvec(f, r->light.pos);
    }
    fprintf(f, " observer %s ", r->observer.far ? "far" : "point");
    tvec(f, r->observer.pos);
    if (e->kind == RL_EFFECT_SHADOW && !r->curved)
        fprintf(f, " lit_side_seen %s", r->side_visible ? "yes" : "no");
    fputc('\n', f);
    if (r->curved) {
        cli_fx_text_curved(f, r);
        return;
    }
    for (int i = 0; i < r->npoints; i++) {
        const rl_fx_point *p = &r->points[i];
        if (p->edge < 0)
            fprintf(f, "point %d vertex %d mult %d", i + 1, p->va + 1, p->multiplicity);
        else
            fprintf(f, "point %d edge %d-%d s %.17g mult %d", i + 1, p->va + 1, p->vb + 1, p->s, p->multiplicity);
        if (p->img.exists) {
            fputs(" image ", f);
            tvec(f, p->img.p);
            if (e->kind != RL_EFFECT_SHADOW) {
                fputs(" mirror_point ", f);
                tvec(f, p->img.q0);
            }
            fprintf(f, " lambda %.17g %s%s", p->img.lambda, class_name(&p->img, e->kind),
                    p->img.visible ? " visible" : "");
        } else {
            fputs(" image none", f);
        }
        fputc('\n', f);
    }
    for (int i = 0; i < r->nedges; i++) {
        const rl_fragment *g = &r->edges[i].frag;
        fprintf(f, "edge %d-%d %s", r->edges[i].va + 1, r->edges[i].vb + 1,
                g->kind == RL_FRAG_NONE ? "none" : g->kind == RL_FRAG_SEGMENT ? "segment " : "ray ");
        if (g->kind != RL_FRAG_NONE) {
            tvec(f, g->a);
            fputs(g->kind == RL_FRAG_RAY ? " dir " : " ", f);
            tvec(f, g->b);
        }
        fputc('\n', f);
    }
}

static void json_frag(FILE *f, const rl_fragment *g, bool picture)
{
    void (*pv)(FILE *, rl_vec3) = picture ? vec2 : vec;
    if (g->kind == RL_FRAG_NONE) {
        fputs("{\"kind\": \"none\"}", f);
        return;
    }
    fprintf(f, "{\"kind\": \"%s\", \"%s\": ", g->kind == RL_FRAG_SEGMENT ? "segment" : "ray",
            g->kind == RL_FRAG_SEGMENT ? "a" : "start");
    pv(f, g->a);
    fprintf(f, ", \"%s\": ", g->kind == RL_FRAG_SEGMENT ? "b" : "direction");
    pv(f, g->b);
    fputc('}', f);
}

static void json_point(FILE *f, const rl_fx_run *r, const rl_fx_point *p, int i)
{
    fprintf(f, "      {\"index\": %d, ", i + 1);
    if (p->edge < 0)
        fprintf(f, "\"vertex\": %d, \"edge\": null, ", p->va + 1);
    else
        fprintf(f, "\"edge\": [%d, %d], \"s\": %.17g, ", p->va + 1, p->vb + 1, p->s);
    fputs("\"q\": ", f);
    vec(f, p->q);
    fprintf(f, ", \"multiplicity\": %d, \"images\": [", p->multiplicity);
    const rl_fx_img *im = &p->img;
    if (im->exists) {
        fputs("{\"point\": ", f);
        vec(f, im->p);
        fputs(", \"mirror_point\": ", f);
        vec(f, im->q0);
        fprintf(f, ", \"lambda\": %.17g, \"v\": %.17g, \"class\": \"%s\", \"real\": %s, \"visible\": %s", im->lambda,
                im->v, class_name(im, r->effect->kind), im->real ? "true" : "false", im->visible ? "true" : "false");
        rl_vec3 uv;
        fputs(", \"projected\": ", f);
        if (rl_project_point(&r->picture, r->observer, im->p, &uv))
            vec2(f, uv);
        else
            fputs("null", f);
        fputc('}', f);
    }
    fputs("]}", f);
}

static void json_edge(FILE *f, const rl_fx_run *r, const rl_fx_edge *e)
{
    fprintf(f, "      {\"edge\": [%d, %d], \"crossing\": ", e->va + 1, e->vb + 1);
    if (e->has_d)
        vec(f, e->d);
    else
        fputs("null", f);
    fputs(", \"image\": ", f);
    json_frag(f, &e->frag, false);
    fputs(", \"imaginary\": [", f);
    for (int k = 0; k < e->nimag; k++) {
        fputs(k ? ", " : "", f);
        json_frag(f, &e->imag[k], false);
    }
    fputs("], \"projected\": ", f);
    json_frag(f, &e->proj, true);
    fputs(", \"clipped\": ", f);
    if (r->noutline == 0 || e->npieces < 0) {
        fputs("null", f);
    } else {
        fputc('[', f);
        for (int k = 0; k < e->npieces; k++) {
            fprintf(f, "%s{\"s0\": %.17g, \"s1\": %.17g, \"a\": ", k ? ", " : "", e->pieces[k].s0, e->pieces[k].s1);
            vec2(f, e->pieces[k].a);
            fputs(", \"b\": ", f);
            vec2(f, e->pieces[k].b);
            fputc('}', f);
        }
        fputc(']', f);
    }
    fputc('}', f);
}

static void json_source(FILE *f, const char *key, rl_fx_source src)
{
    fprintf(f, "\"%s\": {\"far\": %s, \"pos\": ", key, src.far ? "true" : "false");
    vec(f, src.pos);
    fputs("}, ", f);
}

static void json_run(FILE *f, const rl_scene *s, const rl_fx_run *r, bool first)
{
    const rl_effect *e = r->effect;
    fprintf(f, "%s    {\"name\": \"%s\", \"kind\": \"%s\", \"object\": \"%s\", \"on\": \"%s\", \"gamma\": %.17g, ",
            first ? "" : ",\n", e->name, rl_effect_kind_name(e->kind), s->objects[e->object].name,
            s->objects[e->surface].name, r->gamma);
    if (e->kind == RL_EFFECT_SHADOW)
        json_source(f, "light", r->light);
    json_source(f, "observer", r->observer);
    fputs("\"picture\": {\"origin\": ", f);
    vec(f, r->picture.o);
    fputs(", \"e1\": ", f);
    vec(f, r->picture.e1);
    fputs(", \"e2\": ", f);
    vec(f, r->picture.e2);
    fputs("},\n", f);
    if (e->kind == RL_EFFECT_SHADOW && !r->curved)
        fprintf(f, "     \"lit_side_seen\": %s,\n", r->side_visible ? "true" : "false");
    if (r->curved)
        cli_fx_json_head_curved(f, r);
    fputs("     \"outline\": [", f);
    for (int i = 0; i < r->noutline; i++) {
        fputs(i ? ", " : "", f);
        vec(f, r->outline[i]);
    }
    fputs("], \"outline_projected\": [", f);
    for (int i = 0; r->outline_ok && i < r->noutline; i++) {
        fputs(i ? ", " : "", f);
        vec2(f, r->outline_proj[i]);
    }
    fputs("],\n     \"points\": [\n", f);
    for (int i = 0; i < r->npoints && !r->curved; i++) {
        json_point(f, r, &r->points[i], i);
        fputs(i + 1 < r->npoints ? ",\n" : "\n", f);
    }
    if (r->curved)
        cli_fx_json_points_curved(f, r);
    fputs("     ],\n     \"fragments\": [\n", f);
    for (int i = 0; i < r->nedges && !r->curved; i++) {
        json_edge(f, r, &r->edges[i]);
        fputs(i + 1 < r->nedges ? ",\n" : "\n", f);
    }
    if (r->curved)
        cli_fx_json_edges_curved(f, r);
    fputs("     ]}", f);
}

/* FILE, or with several runs FILE with -NAME-G before a trailing .svg. */
static char *svg_name(const char *path, const rl_fx_run *r, int g, bool several)
{
    size_t n = strlen(path), cap = n + RL_NAME_MAX + 32;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    size_t stem = n >= 4 && !strcmp(path + n - 4, ".svg") ? n - 4 : n;
    if (several)
        snprintf(s, cap, "%.*s-%s-%d%s", (int)stem, path, r->effect->name, g + 1, path + stem);
    else
        snprintf(s, cap, "%s", path);
    return s;
}

/* Write the SVG of r next to `path` as a temporary file; its name in *tmp. */
static bool svg_temp(const char *path, const rl_fx_run *r, char **tmp)
{
    size_t n = strlen(path) + 12;
    *tmp = malloc(n);
    if (!*tmp)
        return false;
    snprintf(*tmp, n, "%s.tmpXXXXXX", path);
    int fd = mkstemp(*tmp);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        if (fd >= 0)
            close(fd), unlink(*tmp);
        free(*tmp);
        *tmp = NULL;
        return false;
    }
    bool ok = rl_fx_svg(f, r);
    return (fclose(f) == 0) && ok;
}

/* Every SVG to its temporary, then all renamed: none or all appear. */
static bool write_svgs(const char *path, rl_fx_run *runs, const int *gs, int n)
{
    char **names = calloc((size_t)n, sizeof *names), **tmps = calloc((size_t)n, sizeof *tmps);
    bool ok = names && tmps;
    for (int i = 0; ok && i < n; i++) {
        names[i] = svg_name(path, &runs[i], gs[i], n > 1);
        ok = names[i] && svg_temp(names[i], &runs[i], &tmps[i]);
        if (!ok)
            fprintf(stderr, "raylab effect: cannot write %s\n", names[i] ? names[i] : path);
    }
    for (int i = 0; ok && i < n; i++)
        if (rename(tmps[i], names[i]) != 0) {
            fprintf(stderr, "raylab effect: cannot write %s\n", names[i]);
            ok = false;
        }
    for (int i = 0; names && tmps && i < n; i++) {
        if (!ok && tmps[i])
            unlink(tmps[i]);
        free(tmps[i]);
        free(names[i]);
    }
    free(names);
    free(tmps);
    return ok;
}

/* Evaluate every run of the effects of `kind`; false after printing why. */
static bool eval_all(const rl_scene *s, const args *a, rl_fx_run **runs, int **gs, int *n)
{
    int cap = 0;
    for (int k = 0; k < s->neffects; k++)
        cap += strcmp(rl_effect_kind_name(s->effects[k].kind), a->kind) ? 0 : rl_fx_ngamma(&s->effects[k]);
    if (cap == 0) {
        fprintf(stderr, "%s: no %s effect in the scene\n", a->scene, a->kind);
        return false;
    }
    *runs = calloc((size_t)cap, sizeof **runs);
    *gs = calloc((size_t)cap, sizeof **gs);
    *n = 0;
    if (!*runs || !*gs)
        return false;
    for (int k = 0; k < s->neffects; k++) {
        if (strcmp(rl_effect_kind_name(s->effects[k].kind), a->kind))
            continue;
        for (int g = 0; g < rl_fx_ngamma(&s->effects[k]); g++) {
            char why[256] = "";
            rl_status st = rl_fx_run_eval(s, k, g, a->per_edge, &(*runs)[*n], why, sizeof why);
            if (st != RL_OK) {
                fprintf(stderr, "%s:%d:%d: %s\n", a->scene, s->effects[k].line, s->effects[k].col,
                        why[0] ? why : rl_status_str(st));
                return false;
            }
            (*gs)[(*n)++] = g;
        }
    }
    return true;
}

int rl_cmd_effect(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? CLI_EXIT_OK : rc;
    rl_scene *s;
    if (!cli_load_scene(a.scene, &s))
        return CLI_EXIT_USAGE;
    rl_fx_run *runs = NULL;
    int *gs = NULL, n = 0;
    char *buf = NULL;
    size_t len = 0;
    rc = CLI_EXIT_USAGE;
    FILE *out = NULL;
    if (!eval_all(s, &a, &runs, &gs, &n) || !(out = open_memstream(&buf, &len)))
        goto done;
    if (a.json)
        fputs("{\"effects\": [\n", out);
    for (int i = 0; i < n; i++)
        a.json ? json_run(out, s, &runs[i], i == 0) : text_run(out, s, &runs[i]);
    if (a.json)
        fputs("\n]}\n", out);
    if (fclose(out) != 0 || (a.svg && !write_svgs(a.svg, runs, gs, n)))
        goto done;
    if (fwrite(buf, 1, len, stdout) == len && fflush(stdout) == 0)
        rc = CLI_EXIT_OK;
done:
    for (int i = 0; runs && i < n; i++)
        rl_fx_run_free(&runs[i]);
    free(runs);
    free(gs);
    free(buf);
    rl_scene_free(s);
    return rc;
}
