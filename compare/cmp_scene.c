/* cmp_scene.c: one scene's comparison (rl_cmp_scene): which passes are
 * compared in which order, which files pair with them, the scene's expect
 * entries as checks, and --xfail. */
#include <assert.h>
#include "cmp_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "rl_check.h"

static bool file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* POV-Ray's output for a pass is missing or unreadable: the check cannot be
 * made, an ERROR naming the scene and the pass.  validate leaves the reason
 * (exit status, signal, timeout, truncated or wrong-size output) in
 * FILE.error next to the output it did not write. */
static void pov_error(rl_cmp_result *r, const char *pass, const char *file, const char *what)
{
    char path[4200], why[300] = "";
    snprintf(path, sizeof path, "%s.error", file);
    FILE *f = fopen(path, "r");
    if (f) {
        if (!fgets(why, sizeof why, f))
            why[0] = 0;
        why[strcspn(why, "\n")] = 0;
        fclose(f);
    }
    rl_cmp_check *c = rl_cmp_add_check(r, pass, "POV-Ray output", NAN, 0, 0, 0, 0, "%s, pass %s: %s%s%s", r->scene,
                                       pass, why[0] ? why : what, why[0] ? "; " : "", why[0] ? what : "");
    if (c)
        c->verdict = RL_ERROR;
}

/* The pass's picture exists and reads as a PNG; otherwise its ERROR.  Read
 * here, before the pass's own code, so that a failure there (writing the
 * report's images, say) is never mistaken for POV-Ray's. */
static bool pov_png_ok(rl_cmp_result *r, const char *pass, const char *file)
{
    int w, h;
    unsigned short *rgb = NULL;
    if (!file_exists(file)) {
        pov_error(r, pass, file, "no picture from POV-Ray");
        return false;
    }
    rl_diag d = {0};
    bool ok = rl_image_read_rgb16(file, &w, &h, &rgb, &d) == RL_OK;
    free(rgb);
    if (!ok)
        pov_error(r, pass, file, d.set ? d.msg : "not a PNG that can be read");
    return ok;
}

/* The file of a pass: given with --image, else DIR/NAME.EXT when the scene
 * needs the pass and no explicit inputs were given; false: not compared. */
static bool pass_file(const rl_scene *s, const rl_cmp_inputs *in, rl_pov_pass p, char *file, size_t n)
{
    const char *pname = rl_povgen_pass_name(p);
    for (int i = 0; i < in->nimages; i++)
        if (!strcmp(in->image_pass[i], pname)) {
            snprintf(file, n, "%s", in->image_file[i]);
            return true;
        }
    bool explicit_inputs = in->probe_file || in->nimages > 0;
    if (!in->pov_dir || explicit_inputs || !rl_cmp_pass_needed(s, p))
        return false;
    snprintf(file, n, "%s/%s.png", in->pov_dir, pname);
    return true;
}

static rl_status probes_and_picture(const rl_scene *s, const rl_cmp_inputs *in, rl_cmp_result *r)
{
    char file[4096];
    rl_pov_hit *ph = NULL;
    int nph = 0;
    rl_status st = RL_OK;
    const char *probe = in->probe_file;
    if (!probe && in->pov_dir && rl_cmp_pass_needed(s, RL_PASS_PROBE)) {
        snprintf(file, sizeof file, "%s/probe.hits", in->pov_dir);
        probe = file;
    }
    if (probe) {
        rl_diag d = {0};
        if (rl_cmp_read_probes(probe, &ph, &nph, &d) != RL_OK)
            pov_error(r, "probes", probe, d.set ? d.msg : "cannot read");
        else
            st = rl_cmp_probes(s, ph, nph, r);
    }
    /* the picture of the scene, with the probe hits drawn over it */
    if (pass_file(s, in, RL_PASS_BEAUTY, file, sizeof file)) {
        rl_diag d = {0};
        if (pov_png_ok(r, "beauty", file)) {
            if (rl_cmp_beauty(s, file, ph, nph, in->out_dir, in->rel, r, &d) != RL_OK)
                rl_cmp_add_check(r, "beauty", "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : file);
            /* raylab render against the same picture (compare/cmp_render.c) */
            if (rl_cmp_render(s, file, in->out_dir, in->rel, r, &d) != RL_OK)
                rl_cmp_add_check(r, "render", "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : file);
        }
    }
    free(ph);
    return st;
}

/* The object pass first: the position pass reads it for coverage. */
static void image_passes(const rl_scene *s, const rl_cmp_inputs *in, rl_cmp_result *r)
{
    const rl_pov_pass order[] = {RL_PASS_OBJECT, RL_PASS_POSITION, RL_PASS_SHADOW, RL_PASS_MIRROR, RL_PASS_REFRACTION};
    char obj_path[4096] = "";
    for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
        rl_pov_pass p = order[k];
        const char *pname = rl_povgen_pass_name(p);
        char file[4096];
        if (!pass_file(s, in, p, file, sizeof file))
            continue;
        if (!pov_png_ok(r, pname, file))
            continue;
        if (p == RL_PASS_OBJECT)
            snprintf(obj_path, sizeof obj_path, "%s", file);
        rl_diag d = {0};
        rl_status st = rl_cmp_image_pass(s, p, in->effect, file, obj_path[0] ? obj_path : NULL, in->out_dir, in->rel,
                                         r, &d);
        if (st != RL_OK)
            rl_cmp_add_check(r, pname, "input", 1, 0, 0, 0, 0, "%s", d.set ? d.msg : rl_status_str(st));
        /* the pass's effect, predicted as a whole (compare/cmp_effect.c) */
        if (p == RL_PASS_SHADOW || p == RL_PASS_MIRROR || p == RL_PASS_REFRACTION) {
            rl_diag de = {0};
            st = rl_cmp_effect(s, p, in->effect, file, in->out_dir, in->rel, r, &de);
            if (st != RL_OK)
                rl_cmp_add_check(r, "effect", "input", 1, 0, 0, 0, 0, "%s", de.set ? de.msg : rl_status_str(st));
        }
    }
}

/* The scene's expect entries, as checks of the report. */
static void expects(const rl_scene *s, rl_cmp_result *r)
{
    for (int k = 0; k < s->nexpects; k++) {
        const rl_expect *e = &s->expects[k];
        rl_check_result cr;
        rl_check_eval(s, e, &cr);
        char metric[160];
        snprintf(metric, sizeof metric, "line %d %s.%s", e->line, e->ray, rl_quantity_name(e->quantity));
        metric[47] = 0;
        bool failed = cr.status == RL_CHECK_FAIL || cr.status == RL_CHECK_XFAIL || cr.status == RL_CHECK_ERROR;
        rl_cmp_check *c = rl_cmp_add_check(r, "expect", metric, cr.nvalues ? cr.error : NAN, e->tol, e->tol, 0, 0,
                                           "error %.3g, tol %.3g%s%s%s%s", cr.error, e->tol, e->rel ? " rel" : "",
                                           cr.message[0] ? "; " : "", cr.message, e->xfail ? " [xfail]" : "");
        if (c) {
            c->verdict = failed ? RL_FAIL : RL_PASS;
            c->xfail = e->xfail != NULL;
            if (e->xfail)
                snprintf(c->text + strlen(c->text), sizeof c->text - strlen(c->text), ": %s", e->xfail);
        }
    }
}

/* --xfail PASS:METRIC marks checks; one that names no check is a failure. */
static void mark_xfail(const rl_cmp_inputs *in, rl_cmp_result *r)
{
    for (int i = 0; i < in->nxfail; i++) {
        bool found = false;
        for (int k = 0; k < r->nchecks; k++) {
            char key[80];
            snprintf(key, sizeof key, "%s:%s", r->checks[k].pass, r->checks[k].metric);
            if (!strcmp(key, in->xfail[i])) {
                r->checks[k].xfail = true;
                found = true;
            }
        }
        if (!found)
            rl_cmp_add_check(r, "compare", "xfail", 1, 0, 0, 0, 0, "--xfail %s names no check", in->xfail[i]);
    }
}

rl_status rl_cmp_scene(const rl_scene *s, const rl_cmp_inputs *in, rl_cmp_result *r)
{
    assert(s && in && r);
    rl_status st = probes_and_picture(s, in, r);
    image_passes(s, in, r);
    if (in->expects)
        expects(s, r);
    if (r->nchecks == 0)
        rl_cmp_add_check(r, "compare", "inputs", 1, 0, 0, 0, 0,
                         "nothing to compare: give --pov-dir, --probe-file or --image");
    mark_xfail(in, r);
    rl_cmp_finish(r);
    return st;
}
