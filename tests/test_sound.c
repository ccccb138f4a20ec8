/* test_sound.c: the cases of issue 12 that the guaranteed method got wrong,
 * each now answered correctly or reported undecided:
 *   a pole of 1/x is no hit; a sphere in a box of half-size 1e100 keeps both
 *   hits; (x^2+y^2+z^2-1)^2 has the sphere's normals (not 0 0 0); direction
 *   lengths 1e-300..1e300 give the same points on the implicit and the
 *   quadric sphere; a cone's apex has no normal; and raylab rays appends the
 *   ` undecided` group and warns. */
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

#include "rl_rayio.h"
#include "rl_trace.h"
#include "util.h"

static const char pole_scene[] = "object s {\n implicit 1/x\n box -1.5 -1 -1 1.5 1 1\n}\n";

static bool span_covers(const rl_spans *sp, double t)
{
    for (int i = 0; i < sp->n; i++)
        if (sp->s[i].t0 <= t && t <= sp->s[i].t1)
            return true;
    return false;
}

static void test_pole_is_undecided(void **st)
{
    (void)st;
    rl_scene *s = test_scene(pole_scene);
    rl_ray r = {rl_v3(-2, 0, 0), rl_v3(1, 0, 0)};
    rl_trace_opts o = {{0}, 0, true};
    rl_hit h[RL_MAX_HITS];
    rl_spans sp;
    assert_false(rl_scene_first_hit_spans(s, r, &o, h, &sp, NULL));
    assert_true(span_covers(&sp, 2));
    assert_int_equal(rl_scene_all_hits_spans(s, r, &o, h, RL_MAX_HITS, &sp, NULL), 0);
    assert_true(span_covers(&sp, 2));
    rl_scene_free(s);
}

/* Both roots, t = 2 -+ sqrt(3)/2, within their bounds. */
static void check_sphere_hits(const rl_hit *h, int n, double scale)
{
    assert_int_equal(n, 2);
    long double want[2] = {2 - sqrtl(0.75L), 2 + sqrtl(0.75L)};
    for (int i = 0; i < 2; i++) {
        assert_true(fabsl((long double)h[i].t * scale - want[i]) <= (long double)h[i].err_t * scale);
        long double px = -2 + want[i];
        assert_true(fabsl(h[i].p.x - px) <= h[i].err && fabs(h[i].p.y - 0.5) <= h[i].err);
        assert_false(h[i].flags & (RL_HIT_UNRESOLVED | RL_HIT_NORMAL_UNDEFINED));
    }
}

/* Every hit of the ray -2,0.5,0 + t (1,0,0) on the scene's one object,
 * checked against the unit sphere's; the spans reported go to *nspans. */
static int unit_sphere_hits(const char *text, rl_hit *h, int *nspans)
{
    rl_scene *s = test_scene(text);
    rl_ray r = {rl_v3(-2, 0.5, 0), rl_v3(1, 0, 0)};
    rl_trace_opts o = {{0}, 0, false};
    rl_spans sp;
    int n = rl_scene_all_hits_spans(s, r, &o, h, RL_MAX_HITS, &sp, NULL);
    check_sphere_hits(h, n, 1);
    *nspans = sp.n;
    rl_scene_free(s);
    return n;
}

static void test_huge_box(void **st)
{
    (void)st;
    rl_hit h[RL_MAX_HITS];
    int nspans;
    unit_sphere_hits("object s {\n implicit x^2+y^2+z^2-1\n box -1e100 -1e100 -1e100 1e100 1e100 1e100\n}\n", h,
                     &nspans);
    assert_int_equal(nspans, 0);
}

/* g^2 = 0: the normal of g = 0, +-p (the unit sphere), never 0 0 0. */
static void test_squared_normals(void **st)
{
    (void)st;
    rl_hit h[RL_MAX_HITS];
    int nspans;
    int n = unit_sphere_hits("object s {\n implicit (x^2+y^2+z^2-1)^2\n box -2 -2 -2 2 2 2\n}\n", h, &nspans);
    for (int i = 0; i < n; i++) {
        assert_true(h[i].flags & RL_HIT_TANGENT);
        assert_true(fabs(fabs(rl_v3_dot(h[i].n, rl_v3_norm(h[i].p))) - 1) <= 1e-9);
    }
}

/* The same sphere, implicit and quadric, along directions of any length. */
static void test_direction_lengths(void **st)
{
    (void)st;
    rl_scene *s = test_scene("object s {\n implicit x^2+y^2+z^2-1\n box -2 -2 -2 2 2 2\n}\n"
                             "object q {\n sphere center 0 0 0 radius 1\n}\n");
    const double L[] = {1e-300, 1e-160, 1e-20, 1, 1e20, 1e160, 1e300};
    for (size_t k = 0; k < sizeof L / sizeof L[0]; k++) {
        rl_ray r = {rl_v3(-2, 0.5, 0), rl_v3(L[k], 0, 0)};
        rl_trace_opts o = {{0}, 0, false};
        for (int obj = 0; obj < 2; obj++) {
            rl_hit h[RL_MAX_HITS];
            int n = rl_object_line_hits(s, obj, r, &o, h, RL_MAX_HITS, NULL);
            check_sphere_hits(h, n, L[k]);
        }
    }
    rl_ray pr;
    int col;
    const char *why;
    assert_int_equal(rl_ray_parse_line("-2 0.5 0 1e300 0 0", &pr, &col, &why), 1);
    assert_int_equal(rl_ray_parse_line("-2 0.5 0 1e-300 0 0", &pr, &col, &why), 1);
    assert_int_equal(rl_ray_parse_line("-2 0.5 0 0 0 0", &pr, &col, &why), -2);
    rl_scene_free(s);
}

static void test_cone_apex_undefined(void **st)
{
    (void)st;
    rl_scene *s = test_scene("object c {\n cone apex 0 0 0 axis 0 0 1 angle 30\n}\n");
    rl_ray r = {rl_v3(-1, -1, -1), rl_v3(1, 1, 1)};
    rl_trace_opts o = {{0}, 0, true};
    rl_hit h;
    assert_true(rl_scene_first_hit(s, r, &o, &h, NULL));
    assert_true(h.flags & RL_HIT_NORMAL_UNDEFINED);
    assert_true(h.n.x == 0 && h.n.y == 0 && h.n.z == 0 && !isnan(h.N.x));
    rl_scene_free(s);
}

/* The output contract: the line as before, the group appended, one warning. */
static void test_cli_undecided_group(void **st)
{
    (void)st;
    char scene[] = "/tmp/raylab-sound-XXXXXX";
    int fd = mkstemp(scene);
    assert_true(fd >= 0);
    assert_true(write(fd, pole_scene, strlen(pole_scene)) == (ssize_t)strlen(pole_scene));
    close(fd);
    const char *rl = getenv("RAYLAB") ? getenv("RAYLAB") : "build/raylab";
    char cmd[1024], line[512] = {0}, err[512] = {0};
    snprintf(cmd, sizeof cmd, "echo '-2 0 0 1 0 0' | %s rays %s 2>%s.err", rl, scene, scene);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    assert_non_null(fgets(line, sizeof line, p));
    assert_int_equal(pclose(p), 0);
    snprintf(cmd, sizeof cmd, "%s.err", scene);
    FILE *e = fopen(cmd, "r");
    assert_non_null(e);
    size_t ne = fread(err, 1, sizeof err - 1, e);
    fclose(e);
    err[ne] = 0;
    double t0, t1;
    assert_int_equal(sscanf(line, "miss undecided s %lf %lf", &t0, &t1), 2);
    assert_true(t0 <= 2 && 2 <= t1 && t1 - t0 < 1e-9);
    assert_non_null(strstr(err, "warning: 1 undecided span"));
    remove(cmd);
    remove(scene);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pole_is_undecided),   cmocka_unit_test(test_huge_box),
        cmocka_unit_test(test_squared_normals),     cmocka_unit_test(test_direction_lengths),
        cmocka_unit_test(test_cone_apex_undefined), cmocka_unit_test(test_cli_undecided_group),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
