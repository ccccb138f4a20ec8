/* raylab compare: POV-Ray's outputs for a scene against the solver's
 * predictions (docs/validate.md).  Also writes validate's report from the
 * per-scene results (--report). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "compare_merge.h"
#include "rl_compare.h"

static const char help[] =
    "usage: raylab compare SCENE [--pov-dir DIR] [--probe-file F] [--image PASS=F.png]...\n"
    "                      [--expects] [--json FILE] [--out-dir DIR [--rel PREFIX]]\n"
    "                      [--xfail PASS:METRIC]...\n"
    "       raylab compare SCENE --needs\n"
    "       raylab compare --report DIR [--merge] [--baseline FILE] RESULTS.json...\n"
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
    "  --effect NAME      the effect the image passes show (as povgen --effect)\n"
    "  --xfail PASS:METRIC  that check is expected to fail: FAIL shows XFAIL and\n"
    "                     counts as a pass, PASS shows XPASS and counts as a failure\n"
    "  --report DIR       write DIR/results.json, summary.md, index.html from the\n"
    "                     results files, in scene order; --baseline: results.json\n"
    "                     of a former run; --merge: the results of the shards of\n"
    "                     `make validate SHARD=i/N`, each scene in one shard only\n"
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
    bool merge = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--report") && i + 1 < argc)
            dir = argv[++i];
        else if (!strcmp(argv[i], "--merge"))
            merge = true;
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
    if (!cli_results_order(all, n, merge))
        rc = CLI_EXIT_USAGE;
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
            rc = v >= RL_FAIL ? 2 : v == RL_WARN ? 1 : 0;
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

int rl_cmd_compare(int argc, char **argv)
{
    const char *scene = NULL, *json = NULL;
    rl_cmp_inputs in;
    memset(&in, 0, sizeof in);
    bool want_needs = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a)) {
            fputs(help, stdout);
            return CLI_EXIT_OK;
        }
        if (!strcmp(a, "--report") || !strcmp(a, "--merge"))
            return report(argc, argv);
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has = i + 1 < argc;
        if (!strcmp(a, "--pov-dir") && has)
            in.pov_dir = argv[++i];
        else if (!strcmp(a, "--probe-file") && has)
            in.probe_file = argv[++i];
        else if (!strcmp(a, "--json") && has)
            json = argv[++i];
        else if (!strcmp(a, "--out-dir") && has)
            in.out_dir = argv[++i];
        else if (!strcmp(a, "--rel") && has)
            in.rel = argv[++i];
        else if (!strcmp(a, "--effect") && has)
            in.effect = argv[++i];
        else if (!strcmp(a, "--expects"))
            in.expects = true;
        else if (!strcmp(a, "--needs"))
            want_needs = true;
        else if (!strcmp(a, "--xfail") && has && in.nxfail < RL_CMP_MAX_XFAIL)
            in.xfail[in.nxfail++] = argv[++i];
        else if (!strcmp(a, "--image") && has && in.nimages < RL_CMP_MAX_IMAGES) {
            char *eq = strchr(argv[++i], '=');
            if (!eq || rl_povgen_pass_parse((*eq = 0, argv[i])) < 0) {
                fprintf(stderr, "raylab compare: --image takes PASS=FILE with PASS one of position, object, "
                                "shadow, mirror, refraction\n");
                return CLI_EXIT_USAGE;
            }
            in.image_pass[in.nimages] = argv[i];
            in.image_file[in.nimages++] = eq + 1;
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
    int rc = rl_cmp_scene(s, &in, &r) == RL_OK ? CLI_EXIT_OK : CLI_EXIT_USAGE;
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
