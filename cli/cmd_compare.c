/* raylab compare: POV-Ray's outputs for a scene against the solver's
 * predictions (docs/validate.md).  Also writes validate's report from the
 * per-scene results (--report). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "rl_check.h"
#include "rl_compare.h"

static const char help[] =
    "usage: raylab compare SCENE [--pov-dir DIR] [--probe-file F] [--image PASS=F.png]...\n"
    "                      [--expects] [--json FILE] [--out-dir DIR [--rel PREFIX]]\n"
    "                      [--xfail PASS:METRIC]...\n"
    "       raylab compare SCENE --needs\n"
    "       raylab compare --report DIR [--baseline FILE] RESULTS.json...\n"
    "\n"
    "Compares POV-Ray's outputs for SCENE with the solver's own predictions:\n"
    "  probes      the probe pass's hits for the scene's rays, in order: hit/miss,\n"
    "              hit distance (max, p95, RMS) and normal angle, against\n"
    "              tolerances from POV-Ray's accuracy and the solver's error bound\n"
    "  position    per-pixel hit-point error where both hit the same object\n"
    "  object      pixels whose object differs, outside a one-pixel silhouette band\n"
    "  shadow, mirror, refraction\n"
    "              the solver's per-pixel prediction as a mask: IoU, outline\n"
    "              distance (mean, max) in pixels, differing pixels off the band\n"
    "Every disagreement is settled with the surface's equations and the interval\n"
    "method, and blamed on POV-Ray (a proven defect: WARN), the solver, the input\n"
    "(a POV-Ray closed form cannot be that far off: FAIL) or nobody provably (FAIL).\n"
    "\n"
    "  --pov-dir DIR      POV-Ray's outputs: DIR/probe.hits and DIR/PASS.png for\n"
    "                     each pass the scene needs (see --needs)\n"
    "  --probe-file F     the probe pass's output (overrides --pov-dir)\n"
    "  --image PASS=F     a rendered pass (overrides --pov-dir); position uses\n"
    "                     the object pass too when given\n"
    "  --expects          add the scene's expect entries (as raylab check) to the\n"
    "                     checks: XFAIL counts as a pass, XPASS as a failure\n"
    "  --needs            print the passes the scene's checks need, one a line,\n"
    "                     as `PASS WxH` (the render size validate uses)\n"
    "  --json FILE        write the results (one scene object) to FILE\n"
    "  --out-dir DIR      write overlay and difference images there; --rel is how\n"
    "                     the report refers to DIR\n"
    "  --xfail PASS:METRIC  that check is expected to fail: FAIL shows XFAIL and\n"
    "                     counts as a pass, PASS shows XPASS and counts as a failure\n"
    "  --report DIR       write DIR/results.json, summary.md, index.html from the\n"
    "                     results files; --baseline: results.json of a former run\n"
    "Exit 0 when every check passes, 1 on warnings only, 2 on any failure or bad\n"
    "usage or input.\n";

/* `PASS WxH` per needed pass: image passes at the camera's aspect ratio,
 * at most 160 pixels wide (validate must stay fast; a pixel test needs
 * outlines, not resolution); the probe renders one pixel. */
static int needs(const rl_scene *s)
{
    int w, h;
    rl_povgen_image_size(s, 0, 0, &w, &h);
    if (w > 160) {
        h = (int)((long)h * 160 / w);
        w = 160;
    }
    if (h < 1)
        h = 1;
    for (int p = 0; p < RL_PASS_COUNT; p++)
        if (rl_cmp_pass_needed(s, (rl_pov_pass)p))
            printf("%s %dx%d\n", rl_povgen_pass_name((rl_pov_pass)p), p == RL_PASS_PROBE ? 1 : w,
                   p == RL_PASS_PROBE ? 1 : h);
    return CLI_EXIT_OK;
}

static int report(int argc, char **argv)
{
    const char *dir = NULL, *base = NULL;
    rl_cmp_result *all = NULL;
    int n = 0, rc = CLI_EXIT_OK;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--report") && i + 1 < argc)
            dir = argv[++i];
        else if (!strcmp(argv[i], "--baseline") && i + 1 < argc)
            base = argv[++i];
        else if (argv[i][0] == '-') {
            fprintf(stderr, "raylab compare: unknown option '%s'\n", argv[i]);
            free(all);
            return CLI_EXIT_USAGE;
        } else {
            rl_cmp_result *rs;
            int k;
            rl_diag d = {0};
            if (rl_cmp_read_json(argv[i], &rs, &k, &d) != RL_OK) {
                fprintf(stderr, "raylab compare: %s\n", d.set ? d.msg : argv[i]);
                rc = CLI_EXIT_USAGE;
                continue;
            }
            rl_cmp_result *q = realloc(all, (size_t)(n + k) * sizeof *q);
            if (!q) {
                free(rs);
                rc = CLI_EXIT_USAGE;
                break;
            }
            all = q;
            memcpy(all + n, rs, (size_t)k * sizeof *rs);
            n += k;
            free(rs);
        }
    }
    rl_cmp_result *bs = NULL;
    int nb = 0;
    if (dir && base) {
        rl_diag d = {0};
        if (rl_cmp_read_json(base, &bs, &nb, &d) != RL_OK) {
            fprintf(stderr, "raylab compare: baseline: %s\n", d.set ? d.msg : base);
            bs = NULL, nb = 0;
        }
    }
    if (!dir) {
        fputs(help, stderr);
        rc = CLI_EXIT_USAGE;
    } else if (rc == CLI_EXIT_OK) {
        rl_diag d = {0};
        if (rl_cmp_report_write(dir, all, n, bs, nb, &d) != RL_OK) {
            fprintf(stderr, "raylab compare: report: %s\n", d.set ? d.msg : dir);
            rc = CLI_EXIT_USAGE;
        } else {
            rl_verdict v = RL_PASS;
            for (int i = 0; i < n; i++)
                v = rl_verdict_worst(v, all[i].verdict);
            rc = v == RL_FAIL ? 2 : v == RL_WARN ? 1 : 0;
        }
    }
    for (int i = 0; i < n; i++)
        rl_cmp_result_free(&all[i]);
    for (int i = 0; i < nb; i++)
        rl_cmp_result_free(&bs[i]);
    free(all);
    free(bs);
    return rc;
}

#define MAX_IMAGES 8

static bool file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static int find_image(const char *pass, char **names, int n)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], pass))
            return i;
    return -1;
}

int rl_cmd_compare(int argc, char **argv)
{
    const char *scene = NULL, *pov_dir = NULL, *probe_file = NULL, *json = NULL, *out_dir = NULL, *rel = NULL;
    char *img_pass[MAX_IMAGES], *img_file[MAX_IMAGES];
    const char *xfail[32];
    int nimg = 0, nxfail = 0;
    bool want_needs = false, want_expects = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a)) {
            fputs(help, stdout);
            return CLI_EXIT_OK;
        }
        if (!strcmp(a, "--report"))
            return report(argc, argv);
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has = i + 1 < argc;
        if (!strcmp(a, "--pov-dir") && has)
            pov_dir = argv[++i];
        else if (!strcmp(a, "--probe-file") && has)
            probe_file = argv[++i];
        else if (!strcmp(a, "--json") && has)
            json = argv[++i];
        else if (!strcmp(a, "--out-dir") && has)
            out_dir = argv[++i];
        else if (!strcmp(a, "--rel") && has)
            rel = argv[++i];
        else if (!strcmp(a, "--expects"))
            want_expects = true;
        else if (!strcmp(a, "--needs"))
            want_needs = true;
        else if (!strcmp(a, "--xfail") && has && nxfail < 32)
            xfail[nxfail++] = argv[++i];
        else if (!strcmp(a, "--image") && has && nimg < MAX_IMAGES) {
            char *eq = strchr(argv[++i], '=');
            if (!eq || rl_povgen_pass_parse((*eq = 0, argv[i])) < 0) {
                fprintf(stderr, "raylab compare: --image takes PASS=FILE with PASS one of position, object, "
                                "shadow, mirror, refraction\n");
                return CLI_EXIT_USAGE;
            }
            img_pass[nimg] = argv[i];
            img_file[nimg++] = eq + 1;
        } else if (a[0] == '-' || scene) {
            fprintf(stderr, "raylab compare: unexpected argument '%s'\n%s", a, help);
            return CLI_EXIT_USAGE;
        } else
            scene = a;
    }
    if (!scene) {
        fputs(help, stderr);
        return CLI_EXIT_USAGE;
    }
    rl_scene *s;
    if (!cli_load_scene(scene, &s))
        return CLI_EXIT_USAGE;
    if (want_needs) {
        int rc = needs(s);
        rl_scene_free(s);
        return rc;
    }
    const char *base = strrchr(scene, '/');
    base = base ? base + 1 : scene;
    char name[128];
    snprintf(name, sizeof name, "%s", base);
    char *dot = strrchr(name, '.');
    if (dot && !strcmp(dot, ".rl"))
        *dot = 0;
    rl_cmp_result r;
    rl_cmp_result_init(&r, name);
    char path[4096];
    int rc = CLI_EXIT_OK;

    /* probes */
    bool explicit_inputs = probe_file || nimg > 0;
    if (!probe_file && pov_dir && rl_cmp_pass_needed(s, RL_PASS_PROBE)) {
        snprintf(path, sizeof path, "%s/probe.hits", pov_dir);
        probe_file = path;
    }
    rl_pov_hit *ph = NULL;
    int nph = 0;
    if (probe_file) {
        rl_diag d = {0};
        if (rl_cmp_read_probes(probe_file, &ph, &nph, &d) != RL_OK) {
            rl_cmp_add_check(&r, "probes", "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : probe_file);
        } else if (rl_cmp_probes(s, ph, nph, &r) != RL_OK) {
            rc = CLI_EXIT_USAGE;
        }
    }
    /* the picture of the scene, with the probe hits drawn over it */
    {
        int idx = find_image("beauty", img_pass, nimg);
        char file[4096] = "";
        if (idx >= 0)
            snprintf(file, sizeof file, "%s", img_file[idx]);
        else if (pov_dir && !explicit_inputs && rl_cmp_pass_needed(s, RL_PASS_BEAUTY))
            snprintf(file, sizeof file, "%s/beauty.png", pov_dir);
        rl_diag d = {0};
        if (file[0] && !file_exists(file))
            rl_cmp_add_check(&r, "beauty", "input", 1, 0, 0, 0, 0, "%s: missing", file);
        else if (file[0] && rl_cmp_beauty(s, file, ph, nph, out_dir, rel, &r, &d) != RL_OK)
            rl_cmp_add_check(&r, "beauty", "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : file);
        /* raylab render against the same picture (compare/cmp_render.c) */
        if (file[0] && file_exists(file) && rl_cmp_render(s, file, out_dir, rel, &r, &d) != RL_OK)
            rl_cmp_add_check(&r, "render", "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : file);
    }
    free(ph);
    /* image passes */
    const rl_pov_pass order[] = {RL_PASS_OBJECT, RL_PASS_POSITION, RL_PASS_SHADOW, RL_PASS_MIRROR, RL_PASS_REFRACTION};
    char obj_path[4096] = "";
    for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
        rl_pov_pass p = order[k];
        const char *pname = rl_povgen_pass_name(p);
        int idx = find_image(pname, img_pass, nimg);
        char file[4096];
        if (idx >= 0)
            snprintf(file, sizeof file, "%s", img_file[idx]);
        else if (pov_dir && !explicit_inputs && rl_cmp_pass_needed(s, p))
            snprintf(file, sizeof file, "%s/%s.png", pov_dir, pname);
        else
            continue;
        if (!file_exists(file)) {
            rl_cmp_add_check(&r, pname, "input", 1, 0, 0, 0, 0, "%s: missing", file);
            continue;
        }
        if (p == RL_PASS_OBJECT)
            snprintf(obj_path, sizeof obj_path, "%s", file);
        rl_diag d = {0};
        rl_status st = rl_cmp_image_pass(s, p, file, obj_path[0] ? obj_path : NULL, out_dir, rel, &r, &d);
        if (st != RL_OK)
            rl_cmp_add_check(&r, pname, "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : rl_status_str(st));
    }
    /* the scene's expect entries, as checks of the report */
    for (int k = 0; want_expects && k < s->nexpects; k++) {
        const rl_expect *e = &s->expects[k];
        rl_check_result cr;
        rl_check_eval(s, e, &cr);
        char metric[160];
        snprintf(metric, sizeof metric, "line %d %s.%s", e->line, e->ray, e->quantity);
        metric[47] = 0;
        bool failed = cr.status == RL_CHECK_FAIL || cr.status == RL_CHECK_XFAIL || cr.status == RL_CHECK_ERROR;
        rl_cmp_check *c = rl_cmp_add_check(&r, "expect", metric, cr.nvalues ? cr.error : NAN, e->tol, e->tol, 0, 0,
                                           "error %.3g, tol %.3g%s%s%s%s", cr.error, e->tol, e->rel ? " rel" : "",
                                           cr.message[0] ? "; " : "", cr.message, e->xfail ? " [xfail]" : "");
        if (c) {
            c->verdict = failed ? RL_FAIL : RL_PASS;
            c->xfail = e->xfail != NULL;
            if (e->xfail)
                snprintf(c->text + strlen(c->text), sizeof c->text - strlen(c->text), ": %s", e->xfail);
        }
    }
    if (r.nchecks == 0)
        rl_cmp_add_check(&r, "compare", "inputs", 1, 0, 0, 0, 0,
                         "nothing to compare: give --pov-dir, --probe-file or --image");
    for (int i = 0; i < nxfail; i++) {
        bool found = false;
        for (int k = 0; k < r.nchecks; k++) {
            char key[80];
            snprintf(key, sizeof key, "%s:%s", r.checks[k].pass, r.checks[k].metric);
            if (!strcmp(key, xfail[i])) {
                r.checks[k].xfail = true;
                found = true;
            }
        }
        if (!found)
            rl_cmp_add_check(&r, "compare", "xfail", 1, 0, 0, 0, 0, "--xfail %s names no check", xfail[i]);
    }
    rl_cmp_finish(&r);
    rl_cmp_print(stdout, &r);
    if (json) {
        FILE *f = fopen(json, "w");
        if (!f) {
            fprintf(stderr, "raylab compare: cannot write %s\n", json);
            rc = CLI_EXIT_USAGE;
        } else {
            rl_cmp_write_json(f, &r);
            fputc('\n', f);
            if (fclose(f) != 0)
                rc = CLI_EXIT_USAGE;
        }
    }
    if (rc == CLI_EXIT_OK)
        rc = rl_cmp_exit_code(&r);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
    return rc;
}
