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
            "  -o FILE          output (default: standard output)\n"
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

int rl_cmd_povgen(int argc, char **argv)
{
    const char *scene_path = NULL, *out_path = NULL, *rays_path = NULL, *hits = NULL, *list_path = NULL;
    rl_povgen_opts opts = {.pass = RL_PASS_BEAUTY};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a)) {
            usage(stdout);
            return CLI_EXIT_OK;
        }
        bool has = i + 1 < argc;
        if (a[0] == '-' && a[1] && !has) {
            fprintf(stderr, "raylab povgen: %s needs a value\n", a);
            return CLI_EXIT_USAGE;
        }
        if (!strcmp(a, "--pass")) {
            int p = rl_povgen_pass_parse(argv[++i]);
            if (p < 0) {
                fprintf(stderr, "raylab povgen: unknown pass '%s' (beauty, position, object, shadow, mirror, "
                                "refraction, probe)\n", argv[i]);
                return CLI_EXIT_USAGE;
            }
            opts.pass = (rl_pov_pass)p;
        } else if (!strcmp(a, "-o")) {
            out_path = argv[++i];
        } else if (!strcmp(a, "--size")) {
            char extra;
            if (sscanf(argv[++i], "%dx%d%c", &opts.w, &opts.h, &extra) != 2 || opts.w < 1 || opts.h < 1 ||
                opts.w > 16384 || opts.h > 16384) {
                fprintf(stderr, "raylab povgen: --size takes WxH (1 to 16384)\n");
                return CLI_EXIT_USAGE;
            }
        } else if (!strcmp(a, "--effect")) {
            opts.effect = argv[++i];
        } else if (!strcmp(a, "--rays")) {
            rays_path = argv[++i];
        } else if (!strcmp(a, "--hits")) {
            hits = argv[++i];
        } else if (!strcmp(a, "--ray-list")) {
            list_path = argv[++i];
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "raylab povgen: unknown option '%s'\n", a);
            usage(stderr);
            return CLI_EXIT_USAGE;
        } else if (!scene_path) {
            scene_path = a;
        } else {
            fprintf(stderr, "raylab povgen: one scene at a time\n");
            return CLI_EXIT_USAGE;
        }
    }
    if (!scene_path) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    bool probe = opts.pass == RL_PASS_PROBE;
    if (!probe && (rays_path || hits || list_path)) {
        fprintf(stderr, "raylab povgen: --rays, --hits and --ray-list belong to the probe pass\n");
        return CLI_EXIT_USAGE;
    }

    rl_scene *s = NULL;
    if (!cli_load_scene(scene_path, &s))
        return CLI_EXIT_USAGE;

    int rc = CLI_EXIT_USAGE;
    rl_ray *rays = NULL;
    int nrays = 0;
    char *list_own = NULL, *hits_own = NULL, *tmp_sdl = NULL, *tmp_list = NULL;
    FILE *fs = NULL, *fl = NULL;
    rl_diag d = {0};

    if (probe) {
        if (rays_path) {
            rl_status st = rl_povgen_read_rays(rays_path, &rays, &nrays, &d);
            if (st != RL_OK) {
                if (d.line > 0)
                    fprintf(stderr, "%s:%d:%d: %s\n", rays_path, d.line, d.col, d.msg);
                else
                    fprintf(stderr, "%s: %s\n", rays_path, d.set ? d.msg : rl_status_str(st));
                goto done;
            }
        } else {
            nrays = s->nrays;
            rays = malloc((size_t)(nrays ? nrays : 1) * sizeof *rays);
            if (!rays)
                goto done;
            for (int i = 0; i < nrays; i++)
                rays[i].q = s->rays[i].q, rays[i].v = s->rays[i].v;
        }
        if (!list_path)
            list_path = list_own = out_path ? sibling(out_path, ".rays") : strdup("probe.rays");
        if (!hits)
            hits = hits_own = out_path ? sibling(base_name(out_path), ".hits") : strdup("probe.hits");
        if (!list_path || !hits)
            goto done;
        opts.rays_name = base_name(list_path);
        opts.hits_name = hits;
        if (!rl_povgen_safe_filename(opts.rays_name) || !rl_povgen_safe_filename(hits)) {
            fprintf(stderr, "raylab povgen: probe file names must match [A-Za-z0-9._/+-]+ without '..'\n");
            goto done;
        }
    }

    fs = out_path ? open_temp(out_path, &tmp_sdl) : tmpfile();
    if (!fs) {
        fprintf(stderr, "raylab povgen: cannot create %s\n", out_path ? out_path : "a temporary file");
        goto done;
    }
    d.file = scene_path;
    rl_status st = rl_povgen_write(fs, s, &opts, &d);
    if (st != RL_OK) {
        if (d.line > 0)
            fprintf(stderr, "%s:%d:%d: %s\n", scene_path, d.line, d.col, d.msg);
        else
            fprintf(stderr, "%s: %s\n", scene_path, d.set ? d.msg : rl_status_str(st));
        goto done;
    }
    if (probe) {
        fl = open_temp(list_path, &tmp_list);
        if (!fl || rl_povgen_write_ray_list(fl, rays, nrays) != RL_OK || fclose(fl) != 0) {
            fl = NULL;
            fprintf(stderr, "raylab povgen: cannot write %s\n", list_path);
            goto done;
        }
        fl = NULL;
    }
    if (tmp_list) {
        if (rename(tmp_list, list_path) != 0) {
            fprintf(stderr, "raylab povgen: cannot write %s\n", list_path);
            goto done;
        }
        free(tmp_list);
        tmp_list = NULL;
    }
    if (out_path) {
        int e = fclose(fs);
        fs = NULL;
        if (e != 0 || rename(tmp_sdl, out_path) != 0) {
            fprintf(stderr, "raylab povgen: cannot write %s\n", out_path);
            goto done;
        }
        free(tmp_sdl);
        tmp_sdl = NULL;
    } else {
        rewind(fs);
        char buf[8192];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, fs)) > 0)
            if (fwrite(buf, 1, n, stdout) != n)
                goto done;
        if (fflush(stdout) != 0)
            goto done;
    }
    rc = CLI_EXIT_OK;
done:
    if (fs)
        fclose(fs);
    if (tmp_sdl) {
        unlink(tmp_sdl);
        free(tmp_sdl);
    }
    if (tmp_list) {
        unlink(tmp_list);
        free(tmp_list);
    }
    free(list_own);
    free(hits_own);
    free(rays);
    rl_scene_free(s);
    return rc;
}
