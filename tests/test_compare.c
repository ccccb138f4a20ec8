/* Tests of compare (docs/validate.md): metrics on inputs with known
 * answers, the blame rules on doctored and on genuinely wrong POV-Ray
 * answers, mask checks on synthetic renders, the results file and the
 * baseline.  No POV-Ray needed: the "POV-Ray" inputs are made here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rl_camera.h"
#include "rl_compare.h"
#include "rl_image.h"
#include "rl_optics.h"
#include "rl_trace.h"

static rl_scene *parse(const char *text)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    rl_status st = rl_scene_parse(text, "test.rl", &s, &d);
    if (st != RL_OK)
        fprintf(stderr, "scene: %d:%d: %s\n", d.line, d.col, d.msg);
    assert_int_equal(st, RL_OK);
    return s;
}

static int count_blame(const rl_cmp_result *r, rl_blame b)
{
    int n = 0;
    for (int i = 0; i < r->nfindings; i++)
        n += r->findings[i].blame == b;
    return n;
}

/* ---- metrics with known answers ---- */

static void test_stats_known(void **state)
{
    (void)state;
    double v[20];
    for (int i = 0; i < 20; i++)
        v[19 - i] = i + 1; /* 20 .. 1, unsorted */
    rl_cmp_stats_t st;
    rl_cmp_stats(v, 20, &st);
    assert_int_equal(st.n, 20);
    assert_true(st.max == 20 && st.argmax == 0);
    assert_true(st.p95 == 19);                      /* nearest rank: ceil(0.95 * 20) = 19th */
    assert_true(fabs(st.rms - sqrt(2870.0 / 20)) < 1e-12);
    assert_true(fabs(st.mean - 10.5) < 1e-12);
    rl_cmp_stats(v, 0, &st);
    assert_int_equal(st.n, 0);
}

static void test_probe_lines(void **state)
{
    (void)state;
    rl_pov_hit h;
    assert_true(rl_cmp_parse_probe_line("1 2 3 0 1 0\n", &h) && h.hit && h.p.y == 2 && h.n.y == 1);
    assert_true(rl_cmp_parse_probe_line("miss\n", &h) && !h.hit);
    assert_false(rl_cmp_parse_probe_line("1 2 3\n", &h));
    assert_false(rl_cmp_parse_probe_line("1 2 3 4 5 6 7\n", &h));
    assert_false(rl_cmp_parse_probe_line("nan 2 3 4 5 6\n", &h));
    assert_false(rl_cmp_parse_probe_line("missing\n", &h));
}

/* ---- probes ---- */

static const char quad_scene[] =
    "material glass { color 0.9 0.95 1 ior 1.52 }\n"
    "object ellipsoid { ellipsoid center 0 -1 -1 radii 1 2 3 material glass }\n"
    "object ball { sphere center 5 0 0 radius 1 }\n"
    "ray book 6 0 0  -4 0 1\n"
    "probes {\n"
    "  -5 0 -1  1 0 0\n"
    "  0 5 -1  0 -1 0.1\n"
    "  5 -5 0  0 1 0.05\n"
    "  4 0 -5  0 0 1\n"        /* tangent to the ball at [4 0 0] */
    "  0 9 9  0 0 1\n"         /* a miss */
    "}\n";

/* POV-Ray's answers as a perfect witness: the solver's own hits, beyond
 * POV-Ray's minimum intersection depth (the book ray starts on the ball). */
static rl_pov_hit *exact_hits(const rl_scene *s)
{
    rl_pov_hit *ph = calloc((size_t)s->nrays, sizeof *ph);
    assert_non_null(ph);
    for (int i = 0; i < s->nrays; i++) {
        rl_ray r = {s->rays[i].q, s->rays[i].v};
        rl_trace_opts o = {0};
        o.tmin = RL_POV_MIN_ISECT_DEPTH / rl_v3_len(r.v);
        rl_hit h;
        if (rl_scene_first_hit(s, r, &o, &h, NULL)) {
            ph[i].hit = true;
            ph[i].p = h.p;
            ph[i].n = h.n;
        }
    }
    return ph;
}

static rl_verdict run_probes(const rl_scene *s, const rl_pov_hit *ph, rl_cmp_result *r)
{
    rl_cmp_result_init(r, "t");
    assert_int_equal(rl_cmp_probes(s, ph, s->nrays, r), RL_OK);
    return rl_cmp_finish(r);
}

static void test_probes_agree(void **state)
{
    (void)state;
    rl_scene *s = parse(quad_scene);
    rl_pov_hit *ph = exact_hits(s);
    assert_false(ph[5].hit);
    rl_cmp_result r;
    assert_int_equal(run_probes(s, ph, &r), RL_PASS);
    assert_int_equal(rl_cmp_exit_code(&r), 0);
    rl_cmp_result_free(&r);
    free(ph);
    rl_scene_free(s);
}

/* One hit moved by 1e-2: a closed form cannot be that far off, FAIL. */
static void test_probes_doctored(void **state)
{
    (void)state;
    rl_scene *s = parse(quad_scene);
    rl_pov_hit *ph = exact_hits(s);
    ph[1].p.x += 1e-2;
    rl_cmp_result r;
    assert_int_equal(run_probes(s, ph, &r), RL_FAIL);
    assert_int_equal(rl_cmp_exit_code(&r), 2);
    assert_int_equal(count_blame(&r, RL_BLAME_INPUT), 1);
    assert_int_equal(r.findings[0].ray, 1);
    rl_cmp_result_free(&r);
    /* a hit dropped on a plain (non-tangent) ray: FAIL too */
    ph[1].p.x -= 1e-2;
    ph[2].hit = false;
    assert_int_equal(run_probes(s, ph, &r), RL_FAIL);
    rl_cmp_result_free(&r);
    /* a wrong line count (POV-Ray's output truncated): no evidence, ERROR */
    ph[2].hit = true;
    rl_cmp_result_init(&r, "t");
    assert_int_equal(rl_cmp_probes(s, ph, s->nrays - 1, &r), RL_OK);
    assert_int_equal(rl_cmp_finish(&r), RL_ERROR);
    assert_int_equal(rl_cmp_exit_code(&r), 2);
    rl_cmp_result_free(&r);
    free(ph);
    rl_scene_free(s);
}

/* POV-Ray's quadric misses an exactly tangent ray (d <= 0): a proven
 * POV-Ray defect, WARN, not a failure. */
static void test_probes_tangent_miss(void **state)
{
    (void)state;
    rl_scene *s = parse(quad_scene);
    rl_pov_hit *ph = exact_hits(s);
    assert_true(ph[4].hit);
    ph[4].hit = false;
    rl_cmp_result r;
    assert_int_equal(run_probes(s, ph, &r), RL_WARN);
    assert_int_equal(rl_cmp_exit_code(&r), 1);
    assert_int_equal(count_blame(&r, RL_BLAME_POVRAY), 1);
    assert_non_null(strstr(r.findings[0].evidence, "tangent"));
    rl_cmp_result_free(&r);
    free(ph);
    rl_scene_free(s);
}

/* The same defect when something lies behind the tangent point: POV-Ray
 * drops the tangent root and returns the next surface's hit.  WARN; but the
 * same skip on a ray that is not tangent is a FAIL (no POV-Ray failure mode
 * explains it). */
static const char tangent_then_wall[] =
    "object ball { sphere center 0 0 0 radius 1 }\n"
    "object wall { plane point 0 0 5 normal 0 0 1 }\n"
    "probes {\n"
    "  1 0 -5  0 0 1\n"         /* tangent to the ball at [1 0 0], then the wall */
    "  0.5 0 -5  0 0 1\n"       /* through the ball, then the wall */
    "}\n";

static void test_probes_tangent_skip(void **state)
{
    (void)state;
    rl_scene *s = parse(tangent_then_wall);
    rl_pov_hit ph[2] = {{true, {1, 0, 5}, {0, 0, 1}}, {true, {0.5, 0, 5}, {0, 0, 1}}};
    rl_cmp_result r;
    rl_cmp_result_init(&r, "t");
    assert_int_equal(rl_cmp_probes(s, ph, 1, &r), RL_OK);   /* the tangent ray alone */
    rl_cmp_finish(&r);
    assert_int_equal(count_blame(&r, RL_BLAME_POVRAY), 1);
    assert_int_equal(count_blame(&r, RL_BLAME_INPUT), 0);
    assert_non_null(strstr(r.findings[0].evidence, "tangent"));
    rl_cmp_result_free(&r);
    assert_int_equal(run_probes(s, ph, &r), RL_FAIL);       /* both: the second skip is not POV-Ray's */
    assert_int_equal(count_blame(&r, RL_BLAME_INPUT), 1);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

/* POV-Ray's trace() ignores intersections within MIN_ISECT_DEPTH of the
 * start: a probe that starts on a face (the book's shadow rays start at the
 * pyramid's vertices) is compared beyond it.  A miss of a hit on a face's
 * edge is POV-Ray's boundary test, WARN; the same miss inside a face is a
 * FAIL.  A tetrahedron O A B C (faces z = 0, y = 0, x = 0, x + y + z = 2)
 * and a wall at z = -5. */
static const char mesh_scene[] =
    "object tet { polyhedron vertex 0 0 0 vertex 2 0 0 vertex 0 2 0 vertex 0 0 2\n"
    "  face 1 2 3\n face 1 2 4\n face 1 3 4\n face 2 3 4 }\n"
    "object wall { plane point 0 0 -5 normal 0 0 1 }\n"
    "probes {\n"
    "  0.6 0.6 0.8  0 0 -1\n"   /* starts on face ABC, leaves through z = 0 at t = 0.8 */
    "  1 -1 1  0 1 -1\n"        /* touches the solid only at edge OA, [1 0 0] at t = 1 */
    "  0.5 0.5 3  0 0 -1\n"     /* meets face ABC inside it, z = 1 at t = 2 */
    "}\n";

static void test_probes_start_and_edges(void **state)
{
    (void)state;
    rl_scene *s = parse(mesh_scene);
    /* POV-Ray's answers: the base beyond the start; the wall behind the
     * touched edge; the wall behind the face (that one is not POV-Ray's) */
    rl_pov_hit ph[3] = {{true, {0.6, 0.6, 0}, {0, 0, 1}}, {true, {1, 5, -5}, {0, 0, 1}}, {true, {0.5, 0.5, -5}, {0, 0, 1}}};
    rl_cmp_result r;
    rl_cmp_result_init(&r, "t");
    assert_int_equal(rl_cmp_probes(s, ph, 2, &r), RL_OK); /* the first two alone */
    rl_cmp_finish(&r);
    assert_int_equal(count_blame(&r, RL_BLAME_INPUT), 0);
    assert_int_equal(count_blame(&r, RL_BLAME_POVRAY), 1);
    assert_int_equal(r.findings[0].ray, 1);
    assert_non_null(strstr(r.findings[0].evidence, "edge"));
    rl_cmp_result_free(&r);
    assert_int_equal(run_probes(s, ph, &r), RL_FAIL);
    assert_int_equal(count_blame(&r, RL_BLAME_INPUT), 1);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

/* Example 1.8 as printed (SPEC errata 1): POV-Ray's answers at accuracy
 * 1e-7 (the second hit) and 1e-8 (a point on no solution) on the book's
 * ray.  Both are POV-Ray's fault, proven by the certified first root. */
static const char printed_scene[] =
    "object surface {\n"
    "  parametric\n"
    "  x = (1 + u - sin(u)) * cos(v)\n"
    "  y = 1 - cos(u)\n"
    "  z = -(u - sin(u)) * sin(v)\n"
    "  u 0.1*pi 1.4*pi\n"
    "  v 0 1.5*pi period 2*pi\n"
    "}\n"
    "ray book -8 0 8  4 0.5 -4\n";

static void test_probes_parametric_defects(void **state)
{
    (void)state;
    rl_scene *s = parse(printed_scene);
    rl_pov_hit ph = {true, rl_v3(-8 + 4 * 2.151028, 0.5 * 2.151028, 8 - 4 * 2.151028), rl_v3(0, 1, 0)};
    rl_cmp_result r;
    assert_int_equal(run_probes(s, &ph, &r), RL_WARN);
    assert_int_equal(count_blame(&r, RL_BLAME_POVRAY), 1);
    assert_string_equal(r.findings[0].what, "skipped the first hit");
    assert_non_null(strstr(r.findings[0].evidence, "t=1.87876"));
    rl_cmp_result_free(&r);
    ph.p = rl_v3(-8 + 4 * 2.059, 0.5 * 2.059, 8 - 4 * 2.059);
    assert_int_equal(run_probes(s, &ph, &r), RL_WARN);
    assert_string_equal(r.findings[0].what, "returned a point on no solution");
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

/* ---- masks ---- */

static const char shadow_scene[] =
    "object ball { sphere center 0 1 0 radius 1 }\n"
    "object ground { plane point 0 0 0 normal 0 1 0 box -8 -1 -8 8 1 8 }\n"
    "light lamp { point 3 8 -2 }\n"
    "camera { position 0 5 -9  look_at 0 0.5 0  fov 50  size 64 48 }\n";

/* POV-Ray's shadow pass as it would render: white diffuse receivers, one
 * light, black where shadowed or turned away. */
static char *render_shadow(const rl_scene *s, const char *dir, int block)
{
    rl_view v;
    assert_int_equal(rl_povgen_view(s, 64, 48, &v), RL_OK);
    rl_image *img = rl_image_create(64, 48, 3);
    assert_non_null(img);
    rl_trace_opts o = {0};
    for (int y = 0; y < 48; y++)
        for (int x = 0; x < 64; x++) {
            rl_ray r;
            rl_view_ray(&v, x, y, &r);
            rl_hit h, h2;
            double val = 0;
            if (rl_scene_first_hit(s, r, &o, &h, NULL)) {
                rl_vec3 l = rl_v3_sub(s->lights[0].pos, h.p), n = h.n;
                if (rl_v3_dot(n, r.v) > 0)
                    n = rl_v3_scale(n, -1);
                double c = rl_v3_dot(n, rl_v3_norm(l));
                rl_ray sr = rl_hit_spawn(&h, rl_v3_norm(l));
                bool shadowed = rl_scene_first_hit(s, sr, &o, &h2, NULL) && h2.t * rl_v3_len(sr.v) < rl_v3_len(l);
                val = c > 0 && !shadowed ? c : 0;
            }
            if (block && x >= 4 && x < 4 + block && y >= 36 && y < 36 + block)
                val = 0;   /* doctored: a painted shadow */
            float *p = rl_image_at(img, x, y);
            p[0] = p[1] = p[2] = (float)(round(val * 65535) / 65535);
        }
    char *path = malloc(512);
    snprintf(path, 512, "%s/shadow%d.png", dir, block);
    assert_int_equal(rl_image_write_png(path, img, 16, NULL), RL_OK);
    rl_image_free(img);
    return path;
}

static void test_shadow_mask(void **state)
{
    (void)state;
    char dir[] = "/tmp/rl-test-compare-XXXXXX";
    assert_non_null(mkdtemp(dir));
    rl_scene *s = parse(shadow_scene);
    char *good = render_shadow(s, dir, 0), *bad = render_shadow(s, dir, 6);
    rl_cmp_result r;
    rl_cmp_result_init(&r, "shadow");
    assert_int_equal(rl_cmp_image_pass(s, RL_PASS_SHADOW, NULL, good, NULL, dir, "img", &r, NULL), RL_OK);
    assert_int_equal(rl_cmp_finish(&r), RL_PASS);
    bool iou = false;
    for (int i = 0; i < r.nchecks; i++)
        if (!strcmp(r.checks[i].metric, "IoU")) {
            iou = true;
            assert_true(r.checks[i].value == 1);
        }
    assert_true(iou);
    assert_int_equal(r.nimages, 3);
    rl_cmp_result_free(&r);

    rl_cmp_result_init(&r, "shadow");
    assert_int_equal(rl_cmp_image_pass(s, RL_PASS_SHADOW, NULL, bad, NULL, NULL, NULL, &r, NULL), RL_OK);
    assert_int_equal(rl_cmp_finish(&r), RL_FAIL);
    assert_int_equal(rl_cmp_exit_code(&r), 2);
    assert_true(count_blame(&r, RL_BLAME_INPUT) > 0);
    rl_cmp_result_free(&r);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
    free(good);
    free(bad);
    rl_scene_free(s);
}

/* ---- results file, xfail, baseline ---- */

static void test_xfail(void **state)
{
    (void)state;
    rl_cmp_result r;
    rl_cmp_result_init(&r, "x");
    rl_cmp_check *c = rl_cmp_add_check(&r, "probes", "m", 2, 1, 1, 0, 0, "v");
    c->xfail = true;
    assert_int_equal(rl_cmp_finish(&r), RL_PASS);   /* XFAIL */
    assert_string_equal(rl_cmp_check_label(c), "XFAIL");
    c->value = 0.5;
    c->verdict = RL_PASS;
    assert_int_equal(rl_cmp_finish(&r), RL_FAIL);   /* XPASS: an expected failure started to pass */
    assert_string_equal(rl_cmp_check_label(c), "XPASS");
    rl_cmp_result_free(&r);
}

/* r written as a report in dir and read back from its results.json. */
static rl_cmp_result *round_trip(const char *dir, rl_cmp_result *r, int *n)
{
    char path[600];
    rl_cmp_result *back = NULL;
    assert_int_equal(rl_cmp_report_write(dir, r, 1, NULL, 0, NULL), RL_OK);
    snprintf(path, sizeof path, "%s/results.json", dir);
    assert_int_equal(rl_cmp_read_json(path, &back, n, NULL), RL_OK);
    snprintf(path, sizeof path, "%s/results.json.tmp", dir);
    assert_int_not_equal(access(path, F_OK), 0);   /* written under a temporary name, renamed */
    return back;
}

/* Free both results and remove dir. */
static void done(const char *dir, rl_cmp_result *r, rl_cmp_result *back)
{
    rl_cmp_result_free(&back[0]);
    free(back);
    rl_cmp_result_free(r);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* ERROR (POV-Ray gave nothing to compare): worse than FAIL, not turned into
 * XFAIL by --xfail, exit 2, and it survives the results file. */
static void test_error_verdict(void **state)
{
    (void)state;
    char dir[] = "/tmp/rl-test-compare-XXXXXX";
    assert_non_null(mkdtemp(dir));
    rl_cmp_result r;
    rl_cmp_result_init(&r, "e");
    rl_cmp_add_check(&r, "probes", "hit distance / tolerance", 2, 1, 1, 0, 0, "a FAIL");
    rl_cmp_check *c = rl_cmp_add_check(&r, "beauty", "POV-Ray output", NAN, 0, 0, 0, 0, "no picture");
    c->verdict = RL_ERROR;
    c->xfail = true;
    assert_int_equal(rl_cmp_finish(&r), RL_ERROR);
    assert_string_equal(rl_cmp_check_label(c), "ERROR");
    assert_int_equal(rl_cmp_exit_code(&r), 2);
    int n;
    rl_cmp_result *back = round_trip(dir, &r, &n);
    assert_int_equal(back[0].verdict, RL_ERROR);
    assert_int_equal(back[0].checks[1].verdict, RL_ERROR);
    done(dir, &r, back);
}

static void test_json_and_baseline(void **state)
{
    (void)state;
    char dir[] = "/tmp/rl-test-compare-XXXXXX", path[600];
    assert_non_null(mkdtemp(dir));
    rl_cmp_result r;
    rl_cmp_result_init(&r, "scene \"one\"");
    rl_cmp_add_check(&r, "shadow", "IoU", 0.999, 0.99, 0.98, 1, 0.001, "text with <html> & \"quotes\"");
    rl_cmp_add_check(&r, "probes", "hit distance / tolerance", 0.2, 1, 1, 0, 0.05, "t");
    rl_cmp_add_check(&r, "probes", "defects", 0, 0, INFINITY, 0, 0, "inf limit");
    rl_cmp_add_finding(&r, "probes", 3, -1, -1, RL_BLAME_POVRAY, "skipped the first hit", "t=1.8");
    rl_cmp_add_image(&r, "img/a.png");
    rl_cmp_finish(&r);
    int n;
    rl_cmp_result *back = round_trip(dir, &r, &n);
    assert_int_equal(n, 1);
    assert_string_equal(back[0].scene, "scene \"one\"");
    assert_int_equal(back[0].nchecks, 3);
    assert_true(back[0].checks[0].value == 0.999 && back[0].checks[0].higher_is_better == 1);
    assert_string_equal(back[0].checks[0].text, "text with <html> & \"quotes\"");
    assert_true(isinf(back[0].checks[2].fail));
    assert_int_equal(back[0].nfindings, 1);
    assert_int_equal(back[0].findings[0].blame, RL_BLAME_POVRAY);
    assert_int_equal(back[0].findings[0].ray, 3);
    assert_int_equal(back[0].nimages, 1);

    /* a worse IoU (beyond its noise) and a flipped verdict are regressions;
     * a change within the noise is not */
    r.checks[0].value = 0.985;
    r.checks[0].verdict = RL_WARN;
    r.checks[1].value = 0.22;
    assert_int_equal(rl_cmp_report_write(dir, &r, 1, back, n, NULL), RL_OK);
    assert_true(r.checks[0].regression);
    assert_false(r.checks[1].regression);
    assert_true(r.checks[0].has_base && r.checks[0].base_value == 0.999);
    snprintf(path, sizeof path, "%s/index.html", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char buf[16384];
    size_t k = fread(buf, 1, sizeof buf - 1, f);
    buf[k] = 0;
    fclose(f);
    assert_non_null(strstr(buf, "REGRESSION"));
    assert_non_null(strstr(buf, "&lt;html&gt;"));
    assert_null(strstr(buf, "<html> &"));
    done(dir, &r, back);
}

/* Every blame but a proven POV-Ray defect FAILs the disagreement check, an
 * unproven one too (rl_compare.h: "neither side could be proven: FAIL"). */
static void test_blame_checks(void **state)
{
    (void)state;
    for (int b = RL_BLAME_POVRAY; b <= RL_BLAME_UNKNOWN; b++) {
        int nblame[5] = {0};
        nblame[b] = 1;
        rl_cmp_result r;
        memset(&r, 0, sizeof r);
        rl_cmp_add_blame_checks(&r, "probes", "disagreements", nblame, "1 of 2 rays disagree", "rays", "");
        assert_true(r.nchecks == 2);
        rl_verdict want = b == RL_BLAME_POVRAY ? RL_PASS : RL_FAIL;
        if (r.checks[0].verdict != want)
            fail_msg("blame %d: disagreements verdict %d, want %d", b, r.checks[0].verdict, want);
        assert_int_equal(r.checks[1].verdict, b == RL_BLAME_POVRAY ? RL_WARN : RL_PASS);
        rl_cmp_result_free(&r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stats_known),
        cmocka_unit_test(test_blame_checks),
        cmocka_unit_test(test_probe_lines),
        cmocka_unit_test(test_probes_agree),
        cmocka_unit_test(test_probes_doctored),
        cmocka_unit_test(test_probes_tangent_miss),
        cmocka_unit_test(test_probes_tangent_skip),
        cmocka_unit_test(test_probes_start_and_edges),
        cmocka_unit_test(test_probes_parametric_defects),
        cmocka_unit_test(test_shadow_mask),
        cmocka_unit_test(test_xfail),
        cmocka_unit_test(test_error_verdict),
        cmocka_unit_test(test_json_and_baseline),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
