/* raylab povgen: POV-Ray SDL for one pass of a scene (docs/povgen.md).
 * Output goes to a temporary file renamed into place only on success, so
 * an error never leaves partial SDL behind. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "rl_povgen.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: raylab povgen SCENE [--pass NAME] [-o FILE] [--size WxH] [--effect NAME]\n"
            "                    [--rays FILE] [--hits NAME] [--ray-list FILE]\n"
            "\n"
            "Write POV-Ray 3.7 SDL equivalent to SCENE, in the same world coordinates.\n"
            "  --pass NAME      beauty (default), position, object, shadow, mirror,\n"
            "                   refraction, probe\n"
            "  -o FILE          output (default, or -o -: standard output)\n"
            "  --size WxH       image size the camera is set up for (default: the\n"
            "                   scene camera's); render with the same aspect ratio\n"
            "  --effect NAME    shadow/mirror/refraction: the scene effect to show\n"
            "probe pass (trace() of every ray; run povray in the output's directory):\n"
            "  --rays FILE      rays as `qx qy qz vx vy vz` per line (default: the\n"
            "                   scene's rays, in order)\n"
            "  --ray-list FILE  where to write the rays for POV-Ray (default: -o FILE\n"
            "                   with .rays for .pov, or probe.rays); the SDL opens it\n"
            "                   by its name without directory\n"
            "  --hits NAME      file the SDL writes, one `x y z nx ny nz` or `miss`\n"
            "                   per ray (default: -o FILE with .hits, or probe.hits)\n"
            "Data passes render with: povray -D -A +FN16 File_Gamma=1.0 +WW +HH\n");
}

/* FILE minus a trailing ".pov", plus ext (malloc'ed) */
static char *sibling(const char *path, const char *ext)
{
    size_t n = strlen(path);
    if (n > 4 && !strcmp(path + n - 4, ".pov"))
        n -= 4;
    char *s = malloc(n + strlen(ext) + 1);
    if (s) {
        memcpy(s, path, n);
        strcpy(s + n, ext);
    }
    return s;
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* An open temporary next to `path` (its name in *tmp, malloc'ed). */
static FILE *open_temp(const char *path, char **tmp)
{
    size_t n = strlen(path);
    char *t = malloc(n + 12);
    if (!t)
        return NULL;
    memcpy(t, path, n);
    strcpy(t + n, ".tmpXXXXXX");
    int fd = mkstemp(t);
    if (fd < 0) {
        free(t);
        return NULL;
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(t);
        free(t);
        return NULL;
    }
    *tmp = t;
    return f;
}

typedef struct povgen_args {
    const char *scene_path, *out_path, *rays_path, *hits, *list_path;
    rl_povgen_opts opts;
} povgen_args;

/* 0: go on; else the exit code (-1: --help printed). */
static int parse_args(int argc, char **argv, povgen_args *a)
{
    memset(a, 0, sizeof *a);
    a->opts.pass = RL_PASS_BEAUTY;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (cli_is_help(o)) {
            usage(stdout);
            return -1;
        }
        if (o[0] == '-' && o[1] && i + 1 >= argc) {
            fprintf(stderr, "raylab povgen: %s needs a value\n", o);
            return CLI_EXIT_USAGE;
        }
        if (!strcmp(o, "--pass")) {
            int p = rl_povgen_pass_parse(argv[++i]);
            if (p < 0) {
                fprintf(stderr, "raylab povgen: unknown pass '%s' (beauty, position, object, shadow, mirror, "
                                "refraction, probe)\n", argv[i]);
                return CLI_EXIT_USAGE;
            }
            a->opts.pass = (rl_pov_pass)p;
        } else if (!strcmp(o, "-o")) {
            a->out_path = argv[++i];
            if (!strcmp(a->out_path, "-"))
                a->out_path = NULL; /* "-o -" is standard output, not a file named "-" (and "-.rays") */
        } else if (!strcmp(o, "--size")) {
            char extra;
            rl_povgen_opts *po = &a->opts;
            if (sscanf(argv[++i], "%dx%d%c", &po->w, &po->h, &extra) != 2 || po->w < 1 || po->h < 1 ||
                po->w > 16384 || po->h > 16384) {
                fprintf(stderr, "raylab povgen: --size takes WxH (1 to 16384)\n");
                return CLI_EXIT_USAGE;
            }
        } else if (!strcmp(o, "--effect")) {
            a->opts.effect = argv[++i];
        } else if (!strcmp(o, "--rays")) {
            a->rays_path = argv[++i];
        } else if (!strcmp(o, "--hits")) {
            a->hits = argv[++i];
        } else if (!strcmp(o, "--ray-list")) {
            a->list_path = argv[++i];
        } else if (o[0] == '-' && o[1]) {
            fprintf(stderr, "raylab povgen: unknown option '%s'\n", o);
            usage(stderr);
            return CLI_EXIT_USAGE;
        } else if (!a->scene_path) {
            a->scene_path = o;
        } else {
            fprintf(stderr, "raylab povgen: one scene at a time\n");
            return CLI_EXIT_USAGE;
        }
    }
    if (!a->scene_path) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    if (a->opts.pass != RL_PASS_PROBE && (a->rays_path || a->hits || a->list_path)) {
        fprintf(stderr, "raylab povgen: --rays, --hits and --ray-list belong to the probe pass\n");
        return CLI_EXIT_USAGE;
    }
    return 0;
}

static void print_diag(const char *path, const rl_diag *d, rl_status st)
{
    if (d->line > 0)
        fprintf(stderr, "%s:%d:%d: %s\n", path, d->line, d->col, d->msg);
    else
        fprintf(stderr, "%s: %s\n", path, d->set ? d->msg : rl_status_str(st));
}

/* What a probe pass needs besides its SDL: the rays (--rays, else the
 * scene's), and the names of the ray list and hits files. */
typedef struct probe_io {
    rl_ray *rays;
    int nrays;
    char *list_own, *hits_own;
} probe_io;

static bool probe_inputs(const rl_scene *s, povgen_args *a, probe_io *io)
{
    rl_diag d = {0};
    if (a->rays_path) {
        rl_status st = rl_povgen_read_rays(a->rays_path, &io->rays, &io->nrays, &d);
        if (st != RL_OK) {
            print_diag(a->rays_path, &d, st);
            return false;
        }
    } else {
        io->nrays = s->nrays;
        io->rays = malloc((size_t)(io->nrays ? io->nrays : 1) * sizeof *io->rays);
        if (!io->rays)
            return false;
        for (int i = 0; i < io->nrays; i++)
            io->rays[i].q = s->rays[i].q, io->rays[i].v = s->rays[i].v;
    }
    if (!a->list_path)
        a->list_path = io->list_own = a->out_path ? sibling(a->out_path, ".rays") : strdup("probe.rays");
    if (!a->hits)
        a->hits = io->hits_own = a->out_path ? sibling(base_name(a->out_path), ".hits") : strdup("probe.hits");
    if (!a->list_path || !a->hits)
        return false;
    a->opts.rays_name = base_name(a->list_path);
    a->opts.hits_name = a->hits;
    if (!rl_povgen_safe_filename(a->opts.rays_name) || !rl_povgen_safe_filename(a->hits)) {
        fprintf(stderr, "raylab povgen: probe file names must match [A-Za-z0-9._/+-]+ without '..'\n");
        return false;
    }
    return true;
}

/* The probe's ray list, to a temporary file renamed into place. */
static bool write_ray_list(const char *path, const probe_io *io)
{
    char *tmp = NULL;
    FILE *fl = open_temp(path, &tmp);
    bool ok = fl && rl_povgen_write_ray_list(fl, io->rays, io->nrays) == RL_OK;
    if (fl && fclose(fl) != 0)
        ok = false;
    if (ok && rename(tmp, path) != 0)
        ok = false;
    if (!ok) {
        fprintf(stderr, "raylab povgen: cannot write %s\n", path);
        if (tmp)
            unlink(tmp);
    }
    free(tmp);
    return ok;
}

static bool copy_out(FILE *fs)
{
    rewind(fs);
    char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fs)) > 0)
        if (fwrite(buf, 1, n, stdout) != n)
            return false;
    return fflush(stdout) == 0;
}

/* The SDL goes to a temporary file renamed into place only when complete
 * (or, without -o, to standard output once written whole). */
static bool write_sdl(const rl_scene *s, const povgen_args *a, const probe_io *io)
{
    char *tmp = NULL;
    FILE *fs = a->out_path ? open_temp(a->out_path, &tmp) : tmpfile();
    if (!fs) {
        fprintf(stderr, "raylab povgen: cannot create %s\n", a->out_path ? a->out_path : "a temporary file");
        return false;
    }
    rl_diag d = {0};
    d.file = a->scene_path;
    rl_status st = rl_povgen_write(fs, s, &a->opts, &d);
    bool ok = st == RL_OK;
    if (!ok)
        print_diag(a->scene_path, &d, st);
    if (ok && a->opts.pass == RL_PASS_PROBE)
        ok = write_ray_list(a->list_path, io);
    if (ok && !a->out_path)
        ok = copy_out(fs);
    int e = fclose(fs);
    if (ok && a->out_path && (e != 0 || rename(tmp, a->out_path) != 0)) {
        fprintf(stderr, "raylab povgen: cannot write %s\n", a->out_path);
        ok = false;
    }
    if (!ok && tmp)
        unlink(tmp);
    free(tmp);
    return ok;
}

int rl_cmd_povgen(int argc, char **argv)
{
    povgen_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? CLI_EXIT_OK : rc;
    rl_scene *s = NULL;
    if (!cli_load_scene(a.scene_path, &s))
        return CLI_EXIT_USAGE;
    probe_io io = {0};
    bool ok = a.opts.pass != RL_PASS_PROBE || probe_inputs(s, &a, &io);
    ok = ok && write_sdl(s, &a, &io);
    free(io.list_own);
    free(io.hits_own);
    free(io.rays);
    rl_scene_free(s);
    return ok ? CLI_EXIT_OK : CLI_EXIT_USAGE;
}
