/* The camera checked by hand, for every bundled scene's camera: povgen and
 * the solver share rl_camera_view, so a wrong factor in it would move both
 * alike and every comparison would pass.  Here the expected pixel of a
 * known world point is worked out from the scene's camera fields alone:
 *   - the look_at point is the image centre (W/2, H/2) (continuous pixel
 *     coordinates: pixel i spans [i, i + 1));
 *   - a point a r^ + b u^ off look_at (r^ = unit(d x up), u^ = r^ x d,
 *     d = unit(look_at - pos)) is at x = W/2 + a / p, y = H/2 - b / p, with
 *     p the size of one pixel at look_at: 2 |look_at - pos| tan(fov/2) / W
 *     (near), width / W (far);
 * and held against rl_view_project, and against POV-Ray itself: three
 * small emitting spheres at such points rendered through camera vectors
 * written here from the same hand formulas (not by povgen), whose pixel
 * centroids must land on the expected pixels within 0.35 px.  Cameras of
 * one image size are the frames of one POV-Ray animation (one process
 * start for all of them). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rl_camera.h"
#include "rl_image.h"
#include "rl_scene.h"
#include "util.h"

static char dir[] = "/tmp/rl-camera-hand-XXXXXX";

typedef struct hand {
    rl_vec3 d, r, u;  /* unit view direction, right, up */
    double pix;       /* one pixel at look_at, scene units */
    rl_vec3 pt[3];    /* look_at, and two points off it */
    double x[3], y[3];
} hand;

static void hand_camera(const rl_camera *c, hand *h)
{
    int w = c->image_w;
    double dist = rl_v3_len(rl_v3_sub(c->look_at, c->pos));
    h->d = rl_v3_norm(rl_v3_sub(c->look_at, c->pos));
    h->r = rl_v3_norm(rl_v3_cross(h->d, c->up));
    h->u = rl_v3_cross(h->r, h->d);
    h->pix = c->far ? c->width / w : 2 * dist * tan(c->fov_deg * 3.14159265358979323846 / 360) / w;
    double a[3] = {0, 0.8 * w / 2, -0.3 * w / 2}, b[3] = {0, 0.2 * c->image_h / 2, -0.8 * c->image_h / 2};
    for (int k = 0; k < 3; k++) {
        /* in the plane through look_at normal to d, so the pixel size there holds */
        h->pt[k] = rl_v3_add(c->look_at, rl_v3_add(rl_v3_scale(h->r, a[k] * h->pix), rl_v3_scale(h->u, b[k] * h->pix)));
        h->x[k] = w / 2.0 + a[k];
        h->y[k] = c->image_h / 2.0 - b[k];
    }
}

/* One frame of the POV-Ray check: the camera vectors of the hand formulas,
 * three spheres 2.5 pixels wide in red, green and blue. */
static void write_frame(FILE *f, const rl_camera *c, const hand *h)
{
    double span = h->pix * c->image_w, dist = rl_v3_len(rl_v3_sub(c->look_at, c->pos));
    double back = c->far ? dist + 10 * span : dist;
    rl_vec3 loc = rl_v3_madd(c->look_at, h->d, -back), rt = rl_v3_scale(h->r, c->far ? span : span / dist);
    rl_vec3 up = rl_v3_scale(h->u, (c->far ? span : span / dist) * c->image_h / c->image_w);
    fprintf(f, "camera { %s location <%.17g,%.17g,%.17g> direction <%.17g,%.17g,%.17g>\n"
               " right <%.17g,%.17g,%.17g> up <%.17g,%.17g,%.17g> }\n",
            c->far ? "orthographic" : "perspective", loc.x, loc.y, loc.z, h->d.x, h->d.y, h->d.z, rt.x, rt.y, rt.z,
            up.x, up.y, up.z);
    for (int k = 0; k < 3; k++)
        fprintf(f, "sphere { <%.17g,%.17g,%.17g>, %.17g pigment { rgb <%d,%d,%d> } finish { ambient 0 diffuse 0 emission 1 } }\n",
                h->pt[k].x, h->pt[k].y, h->pt[k].z, 1.25 * h->pix, k == 0, k == 1, k == 2);
}

/* The centroid of each marker colour in a rendered frame. */
static void centroids(const char *png, double cx[3], double cy[3])
{
    int w, hh;
    unsigned short *rgb;
    assert_int_equal(rl_image_read_rgb16(png, &w, &hh, &rgb, NULL), RL_OK);
    for (int k = 0; k < 3; k++) {
        double sx = 0, sy = 0, n = 0;
        for (int i = 0; i < w * hh; i++)
            if (rgb[3 * i + k] > 32767 && rgb[3 * i + (k + 1) % 3] < 32767 && rgb[3 * i + (k + 2) % 3] < 32767)
                sx += i % w + 0.5, sy += i / w + 0.5, n++;
        assert_true(n > 0);
        cx[k] = sx / n, cy[k] = sy / n;
    }
    free(rgb);
}

typedef struct shot {
    char file[256];
    rl_camera cam;
    hand h;
} shot;

static bool mismatch(const shot *sh, int k, double px, double py, double cx, double cy)
{
    if (fabs(px - sh->h.x[k]) <= 1e-6 && fabs(py - sh->h.y[k]) <= 1e-6 && !(fabs(cx - sh->h.x[k]) > 0.35) &&
        !(fabs(cy - sh->h.y[k]) > 0.35))
        return false;
    fprintf(stderr, "%s: point %d: by hand (%.4f, %.4f), rl_view_project (%.4f, %.4f), POV-Ray (%.4f, %.4f)\n",
            sh->file, k, sh->h.x[k], sh->h.y[k], px, py, cx, cy);
    return true;
}

/* The hand pixels against rl_view_project; the shot is kept for POV-Ray
 * unless a scene before had the same camera (the Example 1.8 variants). */
static void check_scene(const char *file, shot *shots, int *nshots)
{
    rl_scene *s = NULL;
    rl_diag dg = {0};
    assert_int_equal(rl_scene_load(file, &s, &dg), RL_OK);
    const rl_camera *c = &s->camera;
    shot sh;
    memset(&sh, 0, sizeof sh);
    sh.cam = *c;
    snprintf(sh.file, sizeof sh.file, "%s", file);
    hand_camera(c, &sh.h);
    rl_view v;
    if (c->present) {
        assert_true(sh.h.x[0] == c->image_w / 2.0 && sh.h.y[0] == c->image_h / 2.0);
        assert_int_equal(rl_camera_view(c, c->image_w, c->image_h, 100, &v), RL_OK);
        for (int k = 0; k < 3; k++) {
            double px, py;
            assert_true(rl_view_project(&v, sh.h.pt[k], &px, &py));
            if (mismatch(&sh, k, px, py, NAN, NAN))
                fail();
        }
    }
    bool seen = !c->present;
    for (int i = 0; i < *nshots && !seen; i++)
        seen = !memcmp(&shots[i].cam, c, sizeof *c);
    if (!seen && *nshots < 64)
        shots[(*nshots)++] = sh;
    rl_scene_free(s);
}

/* Every shot of one image size as a frame of one POV-Ray animation (one
 * process start, not one per camera), then each frame's centroids. */
static void render_group(const shot *shots, int n, int w, int h)
{
    char path[600], cmd[1400];
    int idx[64], m = 0;
    snprintf(path, sizeof path, "%s/hand.pov", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { rgb 0 }\n#switch (frame_number)\n");
    for (int i = 0; i < n; i++)
        if (shots[i].cam.image_w == w && shots[i].cam.image_h == h) {
            idx[m++] = i;
            fprintf(f, "#case (%d)\n", m);
            write_frame(f, &shots[i].cam, &shots[i].h);
            fprintf(f, "#break\n");
        }
    fprintf(f, "#end\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd %s && HOME=%s povray -D -GA -A +W%d +H%d +KFI1 +KFF%d +Ihand.pov +Ohand.png >log.txt 2>&1",
             dir, dir, w, h, m);
    assert_int_equal(system(cmd), 0);
    int digits = m >= 10 ? 2 : 1;
    for (int j = 0; j < m; j++) {
        double cx[3], cy[3];
        snprintf(path, sizeof path, m > 1 ? "%s/hand%0*d.png" : "%s/hand.png", dir, digits, j + 1);
        centroids(path, cx, cy);
        for (int k = 0; k < 3; k++)
            if (mismatch(&shots[idx[j]], k, shots[idx[j]].h.x[k], shots[idx[j]].h.y[k], cx[k], cy[k]))
                fail();
    }
}

static void test_every_camera(void **state)
{
    (void)state;
    static shot shots[64];
    int nshots = 0;
    glob_t g;
    assert_int_equal(glob("scenes/*.rl", 0, NULL, &g), 0);
    for (size_t i = 0; i < g.gl_pathc; i++)
        check_scene(g.gl_pathv[i], shots, &nshots);
    globfree(&g);
    assert_true(nshots >= 5);
    if (system("povray --version >/dev/null 2>&1") != 0) {
        fprintf(stderr, "povray not installed: rl_view_project only\n");
        return;
    }
    assert_non_null(mkdtemp(dir));
    bool done[64] = {false};
    for (int i = 0; i < nshots; i++) {
        if (done[i])
            continue;
        for (int j = i; j < nshots; j++)
            done[j] |= shots[j].cam.image_w == shots[i].cam.image_w && shots[j].cam.image_h == shots[i].cam.image_h;
        render_group(shots, nshots, shots[i].cam.image_w, shots[i].cam.image_h);
    }
    assert_int_equal(test_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_camera),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
