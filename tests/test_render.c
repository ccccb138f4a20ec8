/* test_render.c: backward tracing (solver/render/) against pixel values
 * worked by hand from the shading formula of rl_render.h, the ray tree of a
 * pixel through Example 1.9's glass, the thread count, the energy along
 * branches, and forward tracing's caustic. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_compare.h"
#include "rl_povgen.h"
#include "rl_render.h"
#include "util.h"


/* The centre pixel of a 9 x 9 picture from [0 0 10] towards the origin:
 * its ray runs exactly along the camera's axis (-z). */
typedef struct centre_px {
    rl_vec3 c;
    rl_render_node nodes[48];
    rl_render_tree t;
} centre_px;

static void centre_pixel(const char *objects, centre_px *out)
{
    char text[2048];
    snprintf(text, sizeof text, "%scamera { position 0 0 10  look_at 0 0 0  fov 30  size 9 9 }\n", objects);
    rl_scene *s = test_scene(text);
    rl_render_scene rs;
    test_render_prepare(s, 9, 9, &rs);
    rl_render_opts o;
    rl_render_opts_default(&o);
    out->t = (rl_render_tree){out->nodes, 0, 48};
    out->c = rl_render_pixel(&rs, 4, 4, &o, &out->t, NULL);
    rl_render_release(&rs);
    rl_scene_free(s);
}

static void near_rgb(rl_vec3 c, double r, double g, double b)
{
    if (fabs(c.x - r) > 1e-12 || fabs(c.y - g) > 1e-12 || fabs(c.z - b) > 1e-12)
        fail_msg("pixel %.17g %.17g %.17g, by hand %.17g %.17g %.17g", c.x, c.y, c.z, r, g, b);
}

/* A sphere seen head on at [0 0 1] (n^ = [0 0 1]), the light at [0 4 4]:
 * l^ = [0 4 3]/5, n^ o l^ = 0.6; colour C (A + D 0.6) with A = 0.08. */
static void test_diffuse_sphere(void **state)
{
    (void)state;
    centre_px p;
    centre_pixel("material m { color 0.6 0.5 0.4  diffuse 0.7 }\n"
                 "object ball { sphere center 0 0 0 radius 1  material m }\n"
                 "light lamp { point 0 4 4 }\n", &p);
    double k = RL_RENDER_AMBIENT + 0.7 * 0.6;
    near_rgb(p.c, 0.6 * k, 0.5 * k, 0.4 * k);
}

/* A mirror at z = 0 sends the axis ray back to +z, onto the underside of a
 * ball behind the camera at [0 0 19] (n^ = [0 0 -1]); light [0 3 15]:
 * l^ = [0 3 -4]/5, n^ o l^ = 0.8.  The mirror has no colour of its own. */
static void test_mirror_pixel(void **state)
{
    (void)state;
    centre_px p;
    centre_pixel("material glass_mirror { color 0.3 0.3 0.3  mirror }\n"
                 "material red { color 0.9 0.2 0.1  diffuse 0.5 }\n"
                 "object m { plane point 0 0 0 normal 0 0 1  box -5 -5 -1  5 5 1  material glass_mirror }\n"
                 "object ball { sphere center 0 0 20 radius 1  material red }\n"
                 "light lamp { point 0 3 15 }\n",
                 &p);
    double k = RL_RENDER_AMBIENT + 0.5 * 0.8;
    near_rgb(p.c, 0.9 * k, 0.2 * k, 0.1 * k);
    assert_int_equal(p.t.nodes[1].kind, RL_RAY_REFLECTED);
    assert_true(fabs(p.t.nodes[1].t - 19) < 1e-12);
}

/* Through the centre of a glass ball at normal incidence (no bending),
 * filtered by C T = C at both crossings, onto a wall at z = -5 lit from
 * [0 8 -1]: l^ = [0 8 4]/|.|, n^ o l^ = 4/sqrt(80); the shadow ray passes
 * 4.47 from the ball's centre. */
static void test_refracted_pixel(void **state)
{
    (void)state;
    centre_px p;
    centre_pixel("material glass { color 0.9 0.8 0.7  ior 1.5 }\n"
                 "material wall { color 0.5 0.6 0.7 }\n"
                 "object ball { sphere center 0 0 0 radius 1  material glass }\n"
                 "object w { plane point 0 0 -5 normal 0 0 1  box -20 -20 -6  20 20 -4  material wall }\n"
                 "light lamp { point 0 8 -1 }\n",
                 &p);
    double k = RL_RENDER_AMBIENT + 0.8 * 4 / sqrt(80);
    near_rgb(p.c, 0.81 * 0.5 * k, 0.64 * 0.6 * k, 0.49 * 0.7 * k);
    /* primary, refracted in, refracted out, then the wall's shadow ray */
    assert_true(p.t.n >= 4);
    assert_int_equal(p.t.nodes[1].kind, RL_RAY_REFRACTED);
    assert_int_equal(p.t.nodes[2].kind, RL_RAY_REFRACTED);
    assert_true(fabs(p.t.nodes[1].t - 2) < 1e-9 && fabs(p.t.nodes[2].t - 4) < 1e-9);
    assert_int_equal(p.t.nodes[2].end, RL_END_ABSORBED);
    assert_int_equal(p.t.nodes[3].kind, RL_RAY_SHADOW);
    assert_int_equal(p.t.nodes[3].end, RL_END_LIGHT);
}

/* A wall at z = 0 with an opaque ball between its centre and the light:
 * only the ambient term is left. */
static void test_shadowed_pixel(void **state)
{
    (void)state;
    centre_px p;
    centre_pixel("material wall { color 0.5 0.6 0.7 }\n"
                 "object w { plane point 0 0 0 normal 0 0 1  box -20 -20 -1  20 20 1  material wall }\n"
                 "object ball { sphere center 0 3 4 radius 0.5 }\n"
                 "light lamp { point 0 6 8 }\n",
                 &p);
    double k = RL_RENDER_AMBIENT;
    near_rgb(p.c, 0.5 * k, 0.6 * k, 0.7 * k);
    assert_int_equal(p.t.nodes[1].kind, RL_RAY_SHADOW);
    assert_int_equal(p.t.nodes[1].end, RL_END_BLOCKED);
}

static rl_scene *load(const char *path)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    assert_int_equal(rl_scene_load(path, &s, &d), RL_OK);
    return s;
}

/* Some pixel of Example 1.9 that sees the glass has a tree with refracted
 * and reflected (total internal reflection) branches carrying energy. */
static void test_tree_example_1_9(void **state)
{
    (void)state;
    rl_scene *s = load("scenes/example-1.9.rl");
    rl_render_scene rs;
    test_render_prepare(s, 160, 120, &rs);
    rl_render_opts o;
    rl_render_opts_default(&o);
    rl_render_node *nodes = malloc(4096 * sizeof *nodes);
    rl_render_tree t = {nodes, 0, 4096};
    int found = 0;
    for (int i = 0; i < 160 && !found; i++) {
        rl_render_pixel(&rs, i, 60, &o, &t, NULL);
        int nrefr = 0, nrefl = 0;
        for (int k = 0; k < t.n; k++) {
            double e = fmax(t.nodes[k].energy.x, fmax(t.nodes[k].energy.y, t.nodes[k].energy.z));
            nrefr += t.nodes[k].kind == RL_RAY_REFRACTED && e > 0.1;
            nrefl += t.nodes[k].kind == RL_RAY_REFLECTED && e > 0.1;
        }
        if (t.n > 0 && t.nodes[0].obj == 0 && nrefr > 0 && nrefl > 0)
            found = i + 1;
    }
    assert_true(found > 0);
    /* the same pixel through the command line: one ray a line */
    char cmd[512], line[512];
    const char *raylab = getenv("RAYLAB") ? getenv("RAYLAB") : "build/raylab";
    snprintf(cmd, sizeof cmd, "%s render scenes/example-1.9.rl --tree %d,60 --width 160 --height 120", raylab,
             found - 1);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    int refr = 0, refl = 0;
    while (fgets(line, sizeof line, p)) {
        refr += strstr(line, " refracted ") && strstr(line, "energy ");
        refl += strstr(line, " reflected ") && strstr(line, "energy ");
    }
    assert_int_equal(pclose(p), 0);
    assert_true(refr > 0 && refl > 0);
    free(nodes);
    rl_render_release(&rs);
    rl_scene_free(s);
}

static void render_all(const rl_render_scene *rs, int threads, float *rgb, uint64_t *sig)
{
    rl_render_opts o;
    rl_render_opts_default(&o);
    o.threads = threads;
    assert_int_equal(rl_render_image(rs, &o, rgb, sig), RL_OK);
}

/* render { } reaches the render options and POV-Ray's beauty pass, and the
 * same numbers, so both sides end branches alike. */
static void test_render_settings(void **state)
{
    (void)state;
    rl_scene *s = test_scene("render { depth 3 threshold 0.05 absorb 0.25 }\n"
                             "material g { color 1 1 1 ior 1.5 }\n"
                             "object b { sphere center 0 0 0 radius 1 material g }\n"
                             "camera { position 0 0 5 look_at 0 0 0 fov 40 size 32 24 }\n");
    rl_render_opts o;
    rl_render_opts_scene(s, &o);
    assert_int_equal(o.depth, 3);
    assert_true(o.threshold == 0.05 && o.absorb == 0.25);
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    rl_povgen_opts po = {.pass = RL_PASS_BEAUTY};
    assert_int_equal(rl_povgen_write(f, s, &po, NULL), RL_OK);
    fclose(f);
    assert_non_null(strstr(text, "max_trace_level 3"));
    assert_non_null(strstr(text, "adc_bailout 0.050000000000000003"));
    assert_non_null(strstr(text, "fade_distance 4 fade_power 1001"));
    free(text);
    rl_scene_free(s);
    /* unset: the defaults, and no fade */
    s = test_scene("object b { sphere center 0 0 0 radius 1 }\n");
    rl_render_opts_scene(s, &o);
    assert_int_equal(o.depth, RL_RENDER_DEPTH);
    assert_true(o.threshold == RL_RENDER_THRESHOLD && o.absorb == 0);
    rl_scene_free(s);
}

static void test_threads_identical(void **state)
{
    (void)state;
    rl_scene *s = load("scenes/example-1.9.rl");
    rl_render_scene rs;
    test_render_prepare(s, 64, 48, &rs);
    size_t n = 64 * 48;
    float *a = malloc(n * 3 * sizeof *a), *b = malloc(n * 3 * sizeof *b);
    uint64_t *sa = malloc(n * sizeof *sa), *sb = malloc(n * sizeof *sb);
    render_all(&rs, 1, a, sa);
    render_all(&rs, 2, b, sb);
    assert_memory_equal(a, b, n * 3 * sizeof *a);
    assert_memory_equal(sa, sb, n * sizeof *sa);
    free(a), free(b), free(sa), free(sb);
    rl_render_release(&rs);
    rl_scene_free(s);
}

/* Along every branch of every pixel's tree of scenes with mirrors and
 * glass, a child's energy and weight never exceed its parent's. */
static void test_energy_never_increases(void **state)
{
    (void)state;
    const char *scenes[] = {"scenes/example-1.9.rl", "scenes/quadrics.rl", "scenes/example-1.13.rl"};
    rl_render_node *nodes = malloc(4096 * sizeof *nodes);
    long checked = 0;
    for (size_t k = 0; k < sizeof scenes / sizeof scenes[0]; k++) {
        rl_scene *s = load(scenes[k]);
        rl_render_scene rs;
        test_render_prepare(s, 40, 30, &rs);
        rl_render_opts o;
        rl_render_opts_default(&o);
        for (int j = 0; j < 30; j++)
            for (int i = 0; i < 40; i++) {
                rl_render_tree t = {nodes, 0, 4096};
                rl_render_pixel(&rs, i, j, &o, &t, NULL);
                for (int m = 0; m < t.n; m++) {
                    const rl_render_node *c = &t.nodes[m];
                    if (c->parent < 0)
                        continue;
                    const rl_render_node *p = &t.nodes[c->parent];
                    assert_true(c->energy.x <= p->energy.x && c->energy.y <= p->energy.y &&
                                c->energy.z <= p->energy.z && c->weight <= p->weight);
                    checked++;
                }
            }
        rl_render_release(&rs);
        rl_scene_free(s);
    }
    assert_true(checked > 1000);
    free(nodes);
}

/* Forward tracing: the caustic the lens of scenes/caustic.rl focuses on the
 * floor under it outshines the floor lit directly by the lamp. */
static void test_forward_caustic(void **state)
{
    (void)state;
    rl_scene *s = load("scenes/caustic.rl");
    rl_render_scene rs;
    test_render_prepare(s, 80, 60, &rs);
    float *rgb = malloc(80 * 60 * 3 * sizeof *rgb);
    rl_forward_opts fo = {.rays = 400000, .seed = test_seed("forward"), .depth = 10, .threshold = 1.0 / 255};
    rl_forward_stats st;
    assert_int_equal(rl_render_forward(&rs, &fo, rgb, &st), RL_OK);
    assert_true(st.seen > 0 && st.seen <= st.deposited && st.deposited <= st.emitted);
    /* brightest pixel within 3 pixels of the point under the lens, against
     * the mean of a 5 x 5 patch of directly lit floor */
    double px, py, qx, qy, peak = 0, lit = 0;
    assert_true(rl_view_project(&rs.view, rl_v3(0, 0, 0), &px, &py));
    assert_true(rl_view_project(&rs.view, rl_v3(2.5, 0, 1.5), &qx, &qy));
    assert_true(px >= 3 && py >= 3 && px < 77 && py < 57 && qx >= 2 && qy >= 2 && qx < 78 && qy < 58);
    for (int dy = -3; dy <= 3; dy++)
        for (int dx = -3; dx <= 3; dx++)
            peak = fmax(peak, rgb[3 * (((int)py + dy) * 80 + (int)px + dx)]);
    for (int dy = -2; dy <= 2; dy++)
        for (int dx = -2; dx <= 2; dx++)
            lit += rgb[3 * (((int)qy + dy) * 80 + (int)qx + dx)] / 25.0;
    if (!(lit > 0 && peak > 3 * lit))
        fail_msg("caustic %g, lit floor %g", peak, lit);
    /* the light map is the same bytes with one thread and with two */
    float *one = malloc(80 * 60 * 3 * sizeof *one), *two = malloc(80 * 60 * 3 * sizeof *two);
    fo.rays = 40000;
    fo.threads = 1;
    assert_int_equal(rl_render_forward(&rs, &fo, one, &st), RL_OK);
    fo.threads = 2;
    assert_int_equal(rl_render_forward(&rs, &fo, two, &st), RL_OK);
    assert_memory_equal(one, two, 80 * 60 * 3 * sizeof *one);
    free(one);
    free(two);
    free(rgb);
    rl_render_release(&rs);
    rl_scene_free(s);
}

/* Partial transmission, partial reflection, emission, a coloured far light
 * and a near one: every term of the model at once. */
static const char mixed_scene[] =
    "material half { color 0.9 0.5 0.3  ior 1.4  transmit 0.5  reflect 0.3  diffuse 0.6 }\n"
    "material shiny { color 0.2 0.6 0.3  reflect 0.4 }\n"
    "material wall { color 0.5 0.6 0.7  emission 0.1 0.2 0.05 }\n"
    "object ball { sphere center 0 0 0 radius 1  material half }\n"
    "object b2 { sphere center 1.8 0.2 -1 radius 0.7  material shiny }\n"
    "object w { plane point 0 -1 0 normal 0 1 0  box -20 -2 -20  20 0 20  material wall }\n"
    "light lamp { point 3 8 4 }\n"
    "light sun { far -1 -2 -0.5 color 0.4 0.3 0.2 }\n"
    "camera { position 1 2 8  look_at 0 0 0  fov 40  size 80 60 }\n";

static double check_value(const rl_cmp_result *r, const char *metric)
{
    for (int k = 0; k < r->nchecks; k++)
        if (!strcmp(r->checks[k].pass, "render") && !strcmp(r->checks[k].metric, metric))
            return r->checks[k].value;
    fail_msg("no render check %s", metric);
    return NAN;
}

/* POV-Ray renders the beauty pass (sed: a change to its SDL, or none);
 * rl_cmp_render compares raylab's picture with it. */
static void pov_against_render(const rl_scene *s, const char *sed, rl_cmp_result *r)
{
    char dir[] = "/tmp/raylab-test-render-XXXXXX", path[256], cmd[1024];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/b.pov", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    rl_povgen_opts po = {.pass = RL_PASS_BEAUTY};
    assert_int_equal(rl_povgen_write(f, s, &po, NULL), RL_OK);
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "cd %s && sed -i '%s' b.pov && HOME=%s povray -D -GA -A +FN16 File_Gamma=1.0 +W80 +H60 +Ib.pov +Ob.png "
             ">b.log 2>&1",
             dir, sed, dir);
    assert_int_equal(system(cmd), 0);
    snprintf(path, sizeof path, "%s/b.png", dir);
    rl_cmp_result_init(r, "mixed");
    rl_diag d = {0};
    assert_int_equal(rl_cmp_render(s, path, NULL, NULL, r, &d), RL_OK);
    rl_cmp_finish(r);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* POV-Ray's beauty pass and raylab render agree to the quantum off the edge
 * band; the same comparison FAILs when the SDL's ambient term is changed. */
static void test_povray_agrees(void **state)
{
    (void)state;
    if (system("povray --version >/dev/null 2>&1") != 0) {
        printf("  skipped: povray not on PATH\n");
        skip();
    }
    rl_scene *s = test_scene(mixed_scene);
    rl_cmp_result r;
    pov_against_render(s, "s/^//", &r);
    double mean = check_value(&r, "mean abs diff"), off = check_value(&r, "% px > 0.016");
    if (!(mean < 1.0 / 65535 && off == 0 && r.verdict == RL_PASS))
        fail_msg("mean %g, %g %% off, verdict %d", mean, off, r.verdict);
    rl_cmp_result_free(&r);
    pov_against_render(s, "s/ambient 0.08/ambient 0.2/", &r);
    assert_true(check_value(&r, "% px > 0.016") > 1);
    assert_int_equal(r.verdict, RL_FAIL);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diffuse_sphere),    cmocka_unit_test(test_mirror_pixel),
        cmocka_unit_test(test_refracted_pixel),   cmocka_unit_test(test_shadowed_pixel),
        cmocka_unit_test(test_tree_example_1_9),  cmocka_unit_test(test_threads_identical), cmocka_unit_test(test_render_settings),
        cmocka_unit_test(test_energy_never_increases), cmocka_unit_test(test_forward_caustic),
        cmocka_unit_test(test_povray_agrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
