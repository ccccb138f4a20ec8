/* raylab render / raylab forward: pictures by backward tracing from the
 * observer and by forward tracing from the lights (solver/render/).  The
 * camera is povgen's (rl_povgen_view), so a render and POV-Ray's beauty
 * pass of the same size are the same rays. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "rl_image.h"
#include "rl_povgen.h"
#include "rl_render.h"
#include "render_cli.h"

static const char render_help[] =
    "usage: raylab render SCENE -o FILE.png [--width W --height H] [--threads N]\n"
    "                     [--depth D] [--threshold X] [--absorb K] [--bits 8|16] [--quiet]\n"
    "       raylab render SCENE --tree X,Y [--json] [--width W --height H] [--depth D]\n"
    "Backward ray tracing through every pixel with the camera of POV-Ray's beauty\n"
    "pass (raylab povgen --pass beauty), shaded as that pass asks POV-Ray to shade:\n"
    "ambient and emission, Lambert diffuse with hard shadows, perfect mirrors,\n"
    "perfect refraction (no Fresnel, no highlights).  A branch ends when it leaves\n"
    "the scene, meets an opaque body, reaches the light, its weight falls below\n"
    "--threshold (default 1/255, POV-Ray's adc_bailout) or the path holds --depth\n"
    "rays (default 10, max_trace_level).  --absorb K: colour falls by exp(-K d)\n"
    "over a distance d inside a body (default 0).  The PNG is linear (gamma 1),\n"
    "16 bits unless --bits 8, written to a temporary file and renamed.  Size:\n"
    "the scene camera's, else 320 x 240; one of --width/--height keeps the aspect.\n"
    "A progress line goes to standard error for renders longer than a second\n"
    "(--quiet: none).  --tree X,Y prints the ray tree of pixel column X, row Y\n"
    "(from the top), one ray a line: depth, kind, object, point, t, energy,\n"
    "weight and why the branch ended; --json: one JSON object a line.\n";


static bool parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (end == s || *end || x < lo || x > hi)
        return false;
    *v = (int)x;
    return true;
}

/* One option at argv[*i]; false on a bad value or an unknown option. */
static bool parse_opt(int argc, char **argv, int *i, rargs *a)
{
    const char *o = argv[*i];
    bool has = *i + 1 < argc;
    const char *v = has ? argv[*i + 1] : "";
    double x;
    bool ok = has;
    if (!strcmp(o, "-o"))
        a->out = v;
    else if (!strcmp(o, "--width"))
        ok = ok && parse_int(v, 1, 100000, &a->w);
    else if (!strcmp(o, "--height"))
        ok = ok && parse_int(v, 1, 100000, &a->h);
    else if (!strcmp(o, "--threads"))
        ok = ok && parse_int(v, 1, 1024, &a->threads);
    else if (!strcmp(o, "--depth"))
        ok = ok && parse_int(v, 1, 1000, &a->ro.depth);
    else if (!strcmp(o, "--bits"))
        ok = ok && parse_int(v, 8, 16, &a->bits) && (a->bits == 8 || a->bits == 16);
    else if (!strcmp(o, "--threshold"))
        ok = ok && cli_parse_double(v, &x) && x >= 0 && (a->ro.threshold = x, true);
    else if (!strcmp(o, "--absorb"))
        ok = ok && cli_parse_double(v, &x) && x >= 0 && (a->ro.absorb = x, true);
    else if (!strcmp(o, "--tree"))
        a->tree = v;
    else if (!strcmp(o, "--rays"))
        ok = ok && cli_parse_double(v, &x) && x >= 1 && x <= 1e10 && (a->rays = (long)x, true);
    else if (!strcmp(o, "--seed"))
        ok = ok && cli_parse_double(v, &x) && x >= 0 && (a->seed = (unsigned long long)x, true);
    else {
        ok = true;
        if (!strcmp(o, "--quiet"))
            a->quiet = true;
        else if (!strcmp(o, "--json"))
            a->json = true;
        else if (o[0] != '-' && !a->scene)
            a->scene = o;
        else
            return false;
        return true;
    }
    *i += 1;
    return ok;
}

int cli_render_parse(int argc, char **argv, rargs *a, const char *help)
{
    memset(a, 0, sizeof *a);
    /* unset until cli_render_open: the flags over the scene's render { } */
    a->ro.depth = 0;
    a->ro.threshold = a->ro.absorb = -1;
    a->bits = 16;
    a->seed = 1;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            fputs(help, stdout);
            return -1;
        }
        if (!parse_opt(argc, argv, &i, a)) {
            fprintf(stderr, "%s: bad or unknown argument '%s'\n%s", argv[0], argv[i], help);
            return CLI_EXIT_USAGE;
        }
    }
    if (!a->scene) {
        fputs(help, stderr);
        return CLI_EXIT_USAGE;
    }
    a->ro.threads = a->threads;
    return CLI_EXIT_OK;
}

/* The picture's size: as given, the camera's, or one side kept in the
 * camera's aspect. */
static void image_size(const rl_scene *s, const rargs *a, int *w, int *h)
{
    int cw, ch;
    rl_povgen_image_size(s, 0, 0, &cw, &ch);
    *w = a->w ? a->w : a->h ? (int)((long)a->h * cw / ch) : cw;
    *h = a->h ? a->h : a->w ? (int)((long)a->w * ch / cw) : ch;
    if (*w < 1)
        *w = 1;
    if (*h < 1)
        *h = 1;
}

static bool setup(const rl_scene *s, const rargs *a, rl_render_scene *rs)
{
    int w, h;
    image_size(s, a, &w, &h);
    rl_view v;
    if (rl_povgen_view(s, w, h, &v) != RL_OK) {
        fprintf(stderr, "raylab: the camera is degenerate (look_at, up, angle or width)\n");
        return false;
    }
    rl_vec3 lo, hi;
    rl_povgen_extent(s, &lo, &hi);
    if (rl_render_prepare(s, &v, lo, hi, rs) != RL_OK) {
        fprintf(stderr, "raylab: cannot prepare the scene for rendering (a far light without direction?)\n");
        return false;
    }
    return true;
}

/* Branch endings: the command line over the scene's render { } over the
 * defaults. */
static void merge_opts(const rl_scene *s, rl_render_opts *ro)
{
    rl_render_opts cli = *ro;
    rl_render_opts_scene(s, ro);
    ro->threads = cli.threads;
    if (cli.depth > 0)
        ro->depth = cli.depth;
    if (cli.threshold >= 0)
        ro->threshold = cli.threshold;
    if (cli.absorb >= 0)
        ro->absorb = cli.absorb;
}

bool cli_render_open(rargs *a, rl_scene **s, rl_render_scene *rs)
{
    if (!cli_load_scene(a->scene, s))
        return false;
    merge_opts(*s, &a->ro);
    if (setup(*s, a, rs))
        return true;
    rl_scene_free(*s);
    *s = NULL;
    return false;
}

typedef struct progress {
    struct timespec t0;
    bool shown, quiet;
    double last;
} progress;

static double since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* rows done, elapsed and an estimate, on one line rewritten in place;
 * nothing during the first second */
static void on_progress(void *ctx, int rows, int total)
{
    progress *p = ctx;
    double el = since(&p->t0);
    if (p->quiet || el < 1 || (el - p->last < 0.25 && rows < total))
        return;
    p->last = el;
    p->shown = true;
    double left = rows > 0 ? el * (total - rows) / rows : 0;
    fprintf(stderr, "\rrender: %d of %d rows, %.1f s, about %.1f s left   ", rows, total, el, left);
}

/* Linear floats to a PNG through compare's writer (temporary file, rename). */
int cli_render_write_png(const char *path, const float *rgb, int w, int h, int bits)
{
    rl_image *img = rl_image_create(w, h, 3);
    if (!img) {
        fprintf(stderr, "raylab: out of memory\n");
        return CLI_EXIT_USAGE;
    }
    for (size_t k = 0; k < (size_t)w * (size_t)h * 3; k++)
        img->data[k] = rgb[k] < 0 ? 0 : rgb[k] > 1 ? 1 : rgb[k];
    rl_diag d = {0};
    rl_status st = rl_image_write_png(path, img, bits, &d);
    rl_image_free(img);
    if (st != RL_OK) {
        fprintf(stderr, "raylab: %s\n", d.set ? d.msg : path);
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

static int render_image(const rl_render_scene *rs, rargs *a)
{
    int w = rs->view.w, h = rs->view.h;
    float *rgb = malloc((size_t)w * (size_t)h * 3 * sizeof *rgb);
    if (!rgb) {
        fprintf(stderr, "raylab render: out of memory\n");
        return CLI_EXIT_USAGE;
    }
    progress p = {.quiet = a->quiet};
    clock_gettime(CLOCK_MONOTONIC, &p.t0);
    if (!a->quiet) { /* --quiet prints none: no callback, no lock per tile */
        a->ro.progress = on_progress;
        a->ro.progress_ctx = &p;
    }
    rl_status st = rl_render_image(rs, &a->ro, rgb, NULL);
    if (p.shown)
        fprintf(stderr, "\rrender: %d rows in %.1f s%30s\n", h, since(&p.t0), "");
    int rc = st == RL_OK ? cli_render_write_png(a->out, rgb, w, h, a->bits) : CLI_EXIT_USAGE;
    free(rgb);
    return rc;
}

int rl_cmd_render(int argc, char **argv)
{
    rargs a;
    int rc = cli_render_parse(argc, argv, &a, render_help);
    if (rc)
        return rc < 0 ? CLI_EXIT_OK : rc;
    if (!a.out && !a.tree) {
        fprintf(stderr, "raylab render: give -o FILE.png or --tree X,Y\n");
        return CLI_EXIT_USAGE;
    }
    rl_scene *s;
    rl_render_scene rs;
    if (!cli_render_open(&a, &s, &rs))
        return CLI_EXIT_USAGE;
    rc = a.tree ? cli_render_tree(&rs, a.tree, &a.ro, a.json) : render_image(&rs, &a);
    rl_render_release(&rs);
    rl_scene_free(s);
    return rc;
}
