/* raylab rays / raylab intersect: the line contract other tools read.
 *   miss
 *   hit OBJECT t x y z nx ny nz
 *   hits K OBJECT t x y z nx ny nz ...      (--all: every hit t >= 0, sorted)
 * Numbers %.17g, unit normal in the surface's own orientation (grad f or
 * p_u x p_v, as POV-Ray's trace() reports it: not flipped to face the ray). */
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "rl_optics.h"
#include "rl_rayio.h"
#include "rays_batch.h"

static void print_result(FILE *out, const rl_scene *s, rl_ray r, const rl_trace_opts *o, bool all,
                         rl_trace_stats *st)
{
    rl_spans sp;
    if (all) {
        rl_hit hits[RL_MAX_HITS];
        int n = rl_scene_all_hits_spans(s, r, o, hits, RL_MAX_HITS, &sp, st);
        fprintf(out, "hits %d", n);
        for (int i = 0; i < n; i++) {
            fputc(' ', out);
            cli_print_hit(out, s, &hits[i]);
        }
    } else {
        rl_hit h;
        if (!rl_scene_first_hit_spans(s, r, o, &h, &sp, st)) {
            fputs("miss", out);
        } else {
            fputs("hit ", out);
            cli_print_hit(out, s, &h);
        }
    }
    cli_print_spans(out, s, &sp);
    fputc('\n', out);
}

static const char rays_help[] =
    "usage: raylab rays SCENE [--all] [--method M] [--dt X] [--eps X] [--starts NUxNV] [--stats]\n"
    "Reads rays from standard input, one per line: qx qy qz vx vy vz (blank lines and\n"
    "# comments skipped), and writes exactly one line per ray:\n"
    "  miss | hit OBJECT t x y z nx ny nz\n"
    "  with --all: hits K followed by K groups OBJECT t x y z nx ny nz (t >= 0, sorted)\n"
    "  then, on any line, one group ` undecided OBJECT t0 t1` per span of t where the\n"
    "  solver could not decide (a pole, a discontinuity, the limit of precision, a\n"
    "  cap on work or on the RL_MAX_HITS = 64 hits of a list): a root may be there,\n"
    "  none is reported.  A normal that does not exist (a cone's apex) prints as\n"
    "  `undefined undefined undefined`.  Any undecided span: one warning at the end.\n"
    "Streams in constant memory.  --stats prints solver counts to standard error.\n"
    "Methods: march, bisect, interval (the default: guaranteed), newton, gradient\n"
    "(the book's multi-start for parametric surfaces).  A method applies to the\n"
    "surfaces it solves (march, bisect: implicit and explicit; newton, gradient:\n"
    "parametric; interval: both); the others keep their default.  Closed forms\n"
    "(planes, quadrics) need no method.  --stop delta|residual|both (march, bisect).\n"
    "Exit 2 on a bad scene or input line.\n";

static const char intersect_help[] =
    "usage: raylab intersect SCENE --ray qx,qy,qz,vx,vy,vz [--all] [--verbose]\n"
    "                        [--method M] [--dt X] [--eps X] [--starts NUxNV] [--stats]\n"
    "Prints the same line as `raylab rays` for one ray.  --verbose adds the\n"
    "unit normal's angle data and the reflected and refracted directions\n"
    "(refraction from the object's material ior; TIR reported as such).\n";

typedef struct common_args {
    const char *scene;
    bool all, stats, verbose;
    const char *ray;
    rl_solve_opts solve;
} common_args;

static int parse_args(int argc, char **argv, common_args *a, bool intersect)
{
    memset(a, 0, sizeof *a);
    for (int i = 1; i < argc; i++) {
        bool ok;
        if (cli_is_help(argv[i])) {
            fputs(intersect ? intersect_help : rays_help, stdout);
            return -1;
        }
        if (cli_solve_option(argc, argv, &i, &a->solve, &ok)) {
            if (!ok)
                return CLI_EXIT_USAGE;
        } else if (!strcmp(argv[i], "--all")) {
            a->all = true;
        } else if (!strcmp(argv[i], "--stats")) {
            a->stats = true;
        } else if (intersect && !strcmp(argv[i], "--verbose")) {
            a->verbose = true;
        } else if (intersect && !strcmp(argv[i], "--ray") && i + 1 < argc) {
            a->ray = argv[++i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "raylab: unknown option '%s'\n%s", argv[i], intersect ? intersect_help : rays_help);
            return CLI_EXIT_USAGE;
        } else if (!a->scene) {
            a->scene = argv[i];
        } else {
            fprintf(stderr, "raylab: one scene only ('%s')\n", argv[i]);
            return CLI_EXIT_USAGE;
        }
    }
    if (!a->scene || (intersect && !a->ray)) {
        fputs(intersect ? intersect_help : rays_help, stderr);
        return CLI_EXIT_USAGE;
    }
    return 0;
}

int rl_cmd_rays(int argc, char **argv)
{
    common_args a;
    int rc = parse_args(argc, argv, &a, false);
    if (rc)
        return rc < 0 ? 0 : rc;
    rl_scene *s;
    if (!cli_load_scene(a.scene, &s))
        return CLI_EXIT_USAGE;
    static char obuf[1 << 16];
    setvbuf(stdout, obuf, _IOFBF, sizeof obuf);
    rl_trace_opts o = {a.solve, 0, !a.all};
    rl_trace_stats st = {0};
    /* A reader that closed the pipe (`| head -1`) is an EPIPE write error:
     * the run stops quietly (exit 0) instead of dying by SIGPIPE; any other
     * write error is reported, exit 2. */
    signal(SIGPIPE, SIG_IGN);
    long rays = 0;
    errno = 0;
    rc = rays_batch_run(s, &o, a.all, print_result, stdout, &st, &rays);  /* OpenMP, order kept */
    int werr = ferror(stdout) ? (errno ? errno : EIO) : 0;
    if (!werr && fflush(stdout) != 0)
        werr = errno ? errno : EIO;
    if (werr == EPIPE)
        rc = CLI_EXIT_OK;
    else if (werr) {
        fprintf(stderr, "raylab rays: write error: %s\n", strerror(werr));
        rc = CLI_EXIT_USAGE;
    }
    if (a.stats)
        cli_print_stats(stderr, &st, rays);
    cli_warn_undecided("raylab rays", &st);
    rl_scene_free(s);
    return rc;
}

static void verbose_optics(const rl_scene *s, rl_ray r, const rl_trace_opts *o)
{
    rl_hit h;
    if (!rl_scene_first_hit(s, r, o, &h, NULL))
        return;
    rl_vec3 M = rl_reflect(r.v, h.N);
    if (h.flags & RL_HIT_NORMAL_UNDEFINED)
        printf("normal undefined (a singular point: no derivative of f defines one)  err %.3g  err_t %.3g\n",
               h.err, h.err_t);
    else
        printf("normal %.17g %.17g %.17g  |N| %.17g  err %.3g  err_t %.3g%s\n", h.N.x, h.N.y, h.N.z,
               rl_v3_len(h.N), h.err, h.err_t, h.flags & RL_HIT_TANGENT ? "  tangent" : "");
    if (h.flags & RL_HIT_NORMAL_UNDEFINED) {
        printf("reflected none (no normal)\nrefracted none (no normal)\n");
        return;
    }
    printf("reflected %.17g %.17g %.17g\n", M.x, M.y, M.z);
    double n1, n2;
    if (!rl_scene_media_at(s, h.obj, r.v, h.N, &s->media, &n1, &n2)) {
        printf("refracted none (opaque: no ior)\n");
        return;
    }
    rl_vec3 R;
    if (rl_refract(r.v, h.N, n1 / n2, &R))
        printf("refracted %.17g %.17g %.17g  (n = %.17g / %.17g)\n", R.x, R.y, R.z, n1, n2);
    else
        printf("refracted none (total internal reflection, n = %.17g / %.17g)\n", n1, n2);
}

int rl_cmd_intersect(int argc, char **argv)
{
    common_args a;
    int rc = parse_args(argc, argv, &a, true);
    if (rc)
        return rc < 0 ? 0 : rc;
    double v[6];
    char *copy = strdup(a.ray), *save = NULL, *tok = strtok_r(copy, ",", &save);
    int n = 0;
    while (tok && n < 6 && cli_parse_double(tok, &v[n]))
        n++, tok = strtok_r(NULL, ",", &save);
    bool bad = n != 6 || tok != NULL;
    free(copy);
    if (bad || (v[3] == 0 && v[4] == 0 && v[5] == 0)) {
        fprintf(stderr, "raylab intersect: --ray takes qx,qy,qz,vx,vy,vz (a nonzero direction)\n");
        return CLI_EXIT_USAGE;
    }
    rl_scene *s;
    if (!cli_load_scene(a.scene, &s))
        return CLI_EXIT_USAGE;
    rl_ray r = {rl_v3(v[0], v[1], v[2]), rl_v3(v[3], v[4], v[5])};
    rl_trace_opts o = {a.solve, 0, !a.all};
    rl_trace_stats st = {0};
    print_result(stdout, s, r, &o, a.all, &st);
    if (a.verbose)
        verbose_optics(s, r, &o);
    if (a.stats)
        cli_print_stats(stdout, &st, 1);
    fflush(stdout);
    cli_warn_undecided("raylab intersect", &st);
    rl_scene_free(s);
    return CLI_EXIT_OK;
}
