/* test_camera.c: the solver's camera (solver/geom/rl_camera.h) against its
 * contract and against POV-Ray itself: a position-encoded render of a
 * hand-written SDL scene, decoded per pixel, must equal the analytic hit of
 * rl_view_ray for the same pixel (SPEC section 8). */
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
#include "rl_image.h"
#include "rl_povgen.h"

static rl_camera near_cam(void)
{
    rl_camera c = {0};
    c.present = true;
    c.pos = rl_v3(3, 2.5, 7);
    c.look_at = rl_v3(0, 0.2, 0);
    c.up = rl_v3(0, 1, 0);
    c.fov_deg = 50;
    c.image_w = 64;
    c.image_h = 48;
    return c;
}

static rl_camera far_cam(void)
{
    rl_camera c = near_cam();
    c.far = true;
    c.width = 5;
    c.pos = rl_v3_add(c.look_at, rl_v3(1, 1, 1)); /* the book's far S = [1 1 1] */
    return c;
}

static void assert_close(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        fprintf(stderr, "  %.17g vs %.17g (tol %g)\n", a, b, tol);
        fail();
    }
}

static void test_centre_and_basis(void **state)
{
    (void)state;
    rl_camera c = near_cam();
    c.image_w = 65, c.image_h = 49; /* odd: pixel (32, 24) is the centre */
    rl_view v;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_OK);
    rl_ray r;
    rl_view_ray(&v, 32, 24, &r);
    rl_vec3 d = rl_v3_norm(rl_v3_sub(c.look_at, c.pos));
    assert_close(rl_v3_len(rl_v3_sub(r.v, d)), 0, 1e-15);
    assert_close(rl_v3_len(rl_v3_sub(r.q, c.pos)), 0, 0);
    /* right-handed: right = d x up, up = right x d, orthogonal */
    rl_vec3 rx = rl_v3_norm(rl_v3_cross(d, c.up));
    assert_close(rl_v3_len(rl_v3_sub(rl_v3_norm(v.right), rx)), 0, 1e-15);
    assert_close(rl_v3_dot(v.right, v.up), 0, 1e-15);
    assert_close(rl_v3_dot(v.right, v.direction), 0, 1e-15);
    assert_close(rl_v3_dot(v.up, v.direction), 0, 1e-15);
    assert_true(rl_v3_dot(v.up, c.up) > 0);
    /* horizontal angle: the edge rays of the image are fov apart */
    rl_ray a, b;
    rl_view_ray_at(&v, -0.5, 0, &a);
    rl_view_ray_at(&v, 0.5, 0, &b);
    assert_close(acos(rl_v3_dot(a.v, b.v)) * 180 / 3.14159265358979323846, c.fov_deg, 1e-12);
    /* square pixels */
    assert_close(rl_v3_len(v.up) / rl_v3_len(v.right), 49.0 / 65.0, 1e-15);
    /* pixel (0, 0) is top left: up and to the left of the centre */
    rl_view_ray(&v, 0, 0, &r);
    assert_true(rl_v3_dot(r.v, v.up) > 0 && rl_v3_dot(r.v, v.right) < 0);
}

static void test_far_is_parallel(void **state)
{
    (void)state;
    rl_camera c = far_cam();
    rl_view v;
    assert_int_equal(rl_camera_view(&c, 0, 0, 100, &v), RL_OK);
    assert_true(v.ortho);
    rl_vec3 d = rl_v3_norm(rl_v3(-1, -1, -1)); /* looks along -S */
    rl_ray a, b;
    rl_view_ray(&v, 0, 0, &a);
    rl_view_ray(&v, 63, 47, &b);
    assert_close(rl_v3_len(rl_v3_sub(a.v, d)), 0, 1e-15);
    assert_close(rl_v3_len(rl_v3_sub(b.v, d)), 0, 1e-15);
    /* origins on the image plane `back` behind look_at, width apart */
    assert_close(rl_v3_dot(rl_v3_sub(c.look_at, a.q), d), 100, 1e-12);
    assert_close(rl_v3_dot(rl_v3_sub(b.q, a.q), rl_v3_norm(v.right)), 5.0 * 63 / 64, 1e-12);
    /* back smaller than |look_at - pos|: the camera's own point is kept */
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_OK);
    assert_close(rl_v3_dot(rl_v3_sub(c.look_at, v.location), d), sqrt(3), 1e-15);
}

/* Seeded: a point on the ray of pixel (i, j) projects to the pixel centre. */
static void test_project_inverts_ray(void **state)
{
    (void)state;
    unsigned seed = 12345;
    srand(seed);
    for (int kind = 0; kind < 2; kind++) {
        rl_camera c = kind ? far_cam() : near_cam();
        rl_view v;
        assert_int_equal(rl_camera_view(&c, 640, 480, 20, &v), RL_OK);
        for (int n = 0; n < 1000; n++) {
            int i = rand() % 640, j = rand() % 480;
            double t = 0.1 + 50.0 * rand() / RAND_MAX;
            rl_ray r;
            rl_view_ray(&v, i, j, &r);
            double px, py;
            assert_true(rl_view_project(&v, rl_v3_at(r.q, r.v, t), &px, &py));
            if (fabs(px - (i + 0.5)) > 1e-9 || fabs(py - (j + 0.5)) > 1e-9) {
                fprintf(stderr, "seed %u kind %d pixel %d %d t %g -> %.12g %.12g\n", seed, kind, i, j, t, px, py);
                fail();
            }
        }
    }
    rl_camera c = near_cam();
    rl_view v;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_OK);
    double px, py;
    assert_false(rl_view_project(&v, rl_v3_madd(c.pos, v.direction, -1), &px, &py)); /* behind */
}

static void test_invalid_cameras(void **state)
{
    (void)state;
    rl_view v;
    rl_camera c = near_cam();
    c.up = rl_v3_sub(c.look_at, c.pos);
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    c = near_cam(), c.fov_deg = 180;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    c = near_cam(), c.look_at = c.pos;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    c = far_cam(), c.width = 0;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    c = near_cam(), c.present = false;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    c = near_cam(), c.image_w = 0;
    assert_int_equal(rl_camera_view(&c, 0, 0, 0, &v), RL_EINVAL);
    assert_int_equal(rl_camera_view(&c, 32, 24, 0, &v), RL_OK);
    rl_ray r;
    c = near_cam();
    assert_int_equal(rl_camera_ray(&c, 0, 0, &r), RL_OK);
}

/* ---- against POV-Ray ---- */

static bool have_povray(void)
{
    return system("povray --version >/dev/null 2>&1") == 0;
}

static void vec(FILE *f, rl_vec3 v)
{
    fprintf(f, "<%.17g, %.17g, %.17g>", v.x, v.y, v.z);
}

/* Sphere |p| = 1 and plane y = -0.6, nearest hit; false on a miss. */
static bool scene_hit(rl_ray r, rl_vec3 *p, int *id)
{
    double best = INFINITY;
    double B = rl_v3_dot(r.q, r.v), C = rl_v3_dot(r.q, r.q) - 1, d = B * B - C;
    if (d > 0) {
        double s = sqrt(d), t = -B - s;
        if (t < 0)
            t = -B + s;
        if (t >= 0)
            best = t, *id = 0;
    }
    if (r.v.y != 0) {
        double t = (-0.6 - r.q.y) / r.v.y;
        if (t >= 0 && t < best)
            best = t, *id = 1;
    }
    if (!isfinite(best))
        return false;
    *p = rl_v3_at(r.q, r.v, best);
    return true;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Render the sphere-and-plane scene through the camera v (written as
 * explicit vectors, exactly as povgen does) with position encoding in the
 * box [-4, 4]^3, and compare every pixel away from silhouettes. */
static void check_render(const rl_view *v, const char *label)
{
    char dir[] = "/tmp/raylab-test-camera-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char pov[128], png[128], cmd[512];
    snprintf(pov, sizeof pov, "%s/cam.pov", dir);
    snprintf(png, sizeof png, "%s/cam.png", dir);
    FILE *f = fopen(pov, "w");
    assert_non_null(f);
    fprintf(f, "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { rgb 0 }\n");
    fprintf(f, "camera { %s location ", v->ortho ? "orthographic" : "perspective");
    vec(f, v->location);
    fprintf(f, " direction ");
    vec(f, v->direction);
    fprintf(f, " right ");
    vec(f, v->right);
    fprintf(f, " up ");
    vec(f, v->up);
    fprintf(f, " }\n#declare T = texture { pigment { average pigment_map {\n"
               " [1 function { max(0, min(1, (x + 4) / 8)) } color_map { [0 rgb 0] [1 rgb <3,0,0>] }]\n"
               " [1 function { max(0, min(1, (y + 4) / 8)) } color_map { [0 rgb 0] [1 rgb <0,3,0>] }]\n"
               " [1 function { max(0, min(1, (z + 4) / 8)) } color_map { [0 rgb 0] [1 rgb <0,0,3>] }] } }\n"
               " finish { emission 1 diffuse 0 ambient 0 } }\n"
               "sphere { 0, 1 texture { T } }\nplane { y, -0.6 texture { T } }\n");
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "cd %s && HOME=%s povray -D -GA -A +FN16 File_Gamma=1.0 +W%d +H%d +Icam.pov +Ocam.png >log.txt 2>&1", dir,
             dir, v->w, v->h);
    assert_int_equal(system(cmd), 0);
    int w, h;
    unsigned short *rgb;
    assert_int_equal(rl_image_read_rgb16(png, &w, &h, &rgb, NULL), RL_OK);
    assert_int_equal(w, v->w);
    assert_int_equal(h, v->h);
    double *err = malloc(sizeof(double) * 3 * w * h);
    assert_non_null(err);
    int n = 0, hits = 0;
    double q = 8.0 / 65535;
    for (int j = 1; j + 1 < h; j++)
        for (int i = 1; i + 1 < w; i++) {
            rl_ray r;
            rl_vec3 p;
            int id, id0 = -2;
            bool silhouette = false;
            for (int dj = -1; dj <= 1; dj++)
                for (int di = -1; di <= 1; di++) {
                    rl_view_ray(v, i + di, j + dj, &r);
                    int k = scene_hit(r, &p, &id) ? id : -1;
                    if (id0 == -2)
                        id0 = k;
                    silhouette |= k != id0;
                }
            rl_view_ray(v, i, j, &r);
            bool hit = scene_hit(r, &p, &id);
            rl_vec3 pp;
            bool dec = rl_povgen_position_decode(rl_v3(-4, -4, -4), rl_v3(4, 4, 4), rgb + 3 * (j * w + i), &pp);
            if (silhouette || !hit || fabs(p.x) > 3.9 || fabs(p.y) > 3.9 || fabs(p.z) > 3.9)
                continue;
            assert_true(dec);
            hits++;
            err[n++] = fabs(pp.x - p.x) / q;
            err[n++] = fabs(pp.y - p.y) / q;
            err[n++] = fabs(pp.z - p.z) / q;
        }
    qsort(err, n, sizeof *err, cmp_double);
    double med = err[n / 2], p99 = err[(int)(0.99 * n)], mx = err[n - 1];
    printf("  %s camera: %d pixels, error in quanta: median %.3f, 99%% %.3f, max %.3f\n", label, hits, med, p99, mx);
    /* quantization alone: at most half a quantum, rounding in POV-Ray's
     * float colours adds a little; no half-pixel offset error survives
     * this (it would be thousands of quanta) */
    assert_true(hits > w * h / 3);
    assert_true(med <= 0.5);
    assert_true(mx <= 1.0);
    free(err);
    free(rgb);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_povray_equivalence(void **state)
{
    (void)state;
    if (!have_povray()) {
        printf("  skipped: povray not on PATH\n");
        skip();
    }
    rl_camera c = near_cam();
    rl_view v;
    assert_int_equal(rl_camera_view(&c, 64, 48, 0, &v), RL_OK);
    check_render(&v, "perspective");
    c = far_cam();
    assert_int_equal(rl_camera_view(&c, 64, 48, 20, &v), RL_OK);
    check_render(&v, "orthographic");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centre_and_basis),
        cmocka_unit_test(test_far_is_parallel),
        cmocka_unit_test(test_project_inverts_ray),
        cmocka_unit_test(test_invalid_cameras),
        cmocka_unit_test(test_povray_equivalence),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
