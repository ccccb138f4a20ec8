/* Doctored image passes at the tolerance (docs/validate.md, "position,
 * object" and "shadow, mirror, refraction"): POV-Ray's pictures are made
 * here from the solver's own prediction (read back from compare's
 * difference image against an empty picture), then doctored: masks moved
 * by 1, 2 and 3 pixels, a one-pixel strip along the last row and column,
 * pixels removed at 0.4x and 10x the IoU's margin, an object pixel turned
 * to background (a POV-Ray miss in place of a clear hit), a position pixel
 * moved by 10x its tolerance.  Limits are the checks' own (fail fields),
 * never copied.  Scenes: a ball on a ground (shadow, object, position),
 * Example 1.12 (mirror), Example 1.13 (refraction). */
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
#include "rl_mask.h"
#include "rl_trace.h"
#include "util.h"

#define W 64
#define H 48

static char dir[] = "/tmp/rl-test-masks-XXXXXX";

static const char ball_scene[] =
    "object ball { sphere center 0 1 0 radius 1 }\n"
    "object ground { plane point 0 0 0 normal 0 1 0 box -8 -1 -8 8 1 8 }\n"
    "light lamp { point 3 8 -2 }\n"
    "camera { position 0 5 -9  look_at 0 0.5 0  fov 50  size 64 48 }\n";

static const rl_cmp_check *check_of(const rl_cmp_result *r, const char *metric)
{
    for (int i = 0; i < r->nchecks; i++)
        if (!strcmp(r->checks[i].metric, metric))
            return &r->checks[i];
    fail_msg("no check %s", metric);
    return NULL;
}

static char *path_of(const char *name)
{
    static char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

/* Write a mask as POV-Ray would render the pass: mirror and refraction
 * white where set; shadow black where set, white elsewhere. */
static void write_mask(const rl_mask *m, rl_pov_pass pass, const char *path)
{
    rl_image *img = rl_image_create(m->width, m->height, 3);
    for (int i = 0; i < m->width * m->height; i++) {
        float v = pass == RL_PASS_SHADOW ? !m->data[i] : m->data[i];
        img->data[3 * i] = img->data[3 * i + 1] = img->data[3 * i + 2] = v;
    }
    assert_int_equal(rl_image_write_png(path, img, 16, NULL), RL_OK);
    rl_image_free(img);
}

static rl_verdict run_pass(const rl_scene *s, rl_pov_pass pass, const char *png, rl_cmp_result *r, const char *out)
{
    rl_cmp_result_init(r, "t");
    assert_int_equal(rl_cmp_image_pass(s, pass, NULL, png, NULL, out, out ? "r" : NULL, r, NULL), RL_OK);
    return rl_cmp_finish(r);
}

/* The solver's mask: compare against an empty POV-Ray mask, then the red
 * (solver only) pixels of its difference image. */
static rl_mask *solver_mask(const rl_scene *s, rl_pov_pass pass)
{
    rl_mask *empty = rl_mask_create(W, H);
    write_mask(empty, pass, path_of("empty.png"));
    rl_cmp_result r;
    run_pass(s, pass, path_of("empty.png"), &r, dir);
    rl_cmp_result_free(&r);
    char diff[600];
    snprintf(diff, sizeof diff, "%s/%s-diff.png", dir, rl_povgen_pass_name(pass));
    int w, h;
    unsigned short *rgb;
    assert_int_equal(rl_image_read_rgb16(diff, &w, &h, &rgb, NULL), RL_OK);
    assert_true(w == W && h == H);
    for (int i = 0; i < W * H; i++)
        empty->data[i] = rgb[3 * i] > 32767 && rgb[3 * i + 1] < 32767;
    free(rgb);
    assert_true(rl_mask_count(empty) > 20);
    return empty;
}

static rl_mask *shifted(const rl_mask *m, int dx, int dy)
{
    rl_mask *o = rl_mask_create(W, H);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            /* clamped at the border: a shift must not draw an outline
             * along the image's edge, where a mask may touch it */
            int sx = x - dx < 0 ? 0 : x - dx, sy = y - dy < 0 ? 0 : y - dy;
            o->data[y * W + x] = m->data[sy * W + sx];
        }
    return o;
}

static rl_verdict verdict_of(const rl_scene *s, rl_pov_pass pass, const rl_mask *m, rl_cmp_result *r)
{
    write_mask(m, pass, path_of("doctored.png"));
    return run_pass(s, pass, path_of("doctored.png"), r, NULL);
}

/* Exact: PASS; moved 1 px: the outlines stay within their limits; moved
 * 2 and 3 px: FAIL, the outline's max among the reasons; 10 px: the mean
 * FAILs too (on a thin mask a 3 px move keeps the mean near 1 px). */
static void shifts(const rl_scene *s, rl_pov_pass pass, const rl_mask *m)
{
    rl_cmp_result r;
    assert_int_equal(verdict_of(s, pass, m, &r), RL_PASS);
    rl_cmp_result_free(&r);
    for (int d = 1; d <= 3; d++) {
        rl_mask *sh = shifted(m, d, d == 2 ? d : 0);
        rl_verdict v = verdict_of(s, pass, sh, &r);
        const rl_cmp_check *mean = check_of(&r, "outline distance mean"), *max = check_of(&r, "outline distance max");
        if (d == 1) {
            if (!(mean->value <= mean->fail && max->value <= max->fail))
                fprintf(stderr, "1 px: mean %g max %g\n", mean->value, max->value);
            assert_true(mean->value <= mean->fail && max->value <= max->fail);
        } else {
            assert_int_equal(v, RL_FAIL);
            assert_true(max->verdict == RL_FAIL);
        }
        rl_cmp_result_free(&r);
        rl_mask_free(sh);
    }
    /* moved by 10 px: the mean alone is about 10x its limit */
    rl_mask *far = shifted(m, 10, 0);
    verdict_of(s, pass, far, &r);
    assert_true(check_of(&r, "outline distance mean")->verdict == RL_FAIL);
    rl_cmp_result_free(&r);
    rl_mask_free(far);
}

/* IoU: remove k outline pixels of POV-Ray's mask, k = 0.4 and 10 times the
 * IoU's margin (1 - its fail limit) over the union (at most 90 % of the
 * mask: on a small mask the band is a large part of it). */
static void iou_margin(const rl_scene *s, rl_pov_pass pass, const rl_mask *m)
{
    rl_cmp_result r;
    verdict_of(s, pass, m, &r);
    const rl_cmp_check *iou = check_of(&r, "IoU");
    double margin = 1 - iou->fail;
    rl_cmp_result_free(&r);
    long u = rl_mask_count(m);
    rl_mask *outline = NULL;
    assert_int_equal(rl_mask_outline(m, &outline, NULL), RL_OK);
    for (int times = 0; times < 2; times++) {
        long k = (long)(times ? ceil(fmin(10 * margin, 0.9) * u) : floor(0.4 * margin * u)), left = k;
        rl_mask *d = shifted(m, 0, 0);
        for (int i = 0; i < W * H && left > 0; i++)
            if (times ? d->data[i] : outline->data[i])
                d->data[i] = 0, left--;
        assert_true(left == 0 || times == 0);
        verdict_of(s, pass, d, &r);
        iou = check_of(&r, "IoU");
        assert_int_equal(iou->verdict, times ? RL_FAIL : RL_PASS);
        rl_cmp_result_free(&r);
        rl_mask_free(d);
    }
    rl_mask_free(outline);
}

/* A one-pixel strip along the last row, then along the last column. */
static void strips(const rl_scene *s, rl_pov_pass pass, const rl_mask *m)
{
    for (int col = 0; col < 2; col++) {
        rl_mask *d = shifted(m, 0, 0);
        for (int i = 0; i < (col ? H : W); i++)
            d->data[col ? i * W + W - 1 : (H - 1) * W + i] = 1;
        rl_cmp_result r;
        assert_int_equal(verdict_of(s, pass, d, &r), RL_FAIL);
        rl_cmp_result_free(&r);
        rl_mask_free(d);
    }
}

static void mask_pass(const char *scene_text, const char *scene_file, rl_pov_pass pass)
{
    rl_scene *s = scene_text ? test_scene(scene_text) : NULL;
    if (!s) {
        rl_diag dg = {0};
        assert_int_equal(rl_scene_load(scene_file, &s, &dg), RL_OK);
    }
    rl_mask *m = solver_mask(s, pass);
    shifts(s, pass, m);
    iou_margin(s, pass, m);
    strips(s, pass, m);
    rl_mask_free(m);
    rl_scene_free(s);
}

static void test_shadow(void **state)
{
    (void)state;
    mask_pass(ball_scene, NULL, RL_PASS_SHADOW);
}

static void test_mirror(void **state)
{
    (void)state;
    mask_pass(NULL, "scenes/example-1.12.rl", RL_PASS_MIRROR);
}

static void test_refraction(void **state)
{
    (void)state;
    mask_pass(NULL, "scenes/example-1.13.rl", RL_PASS_REFRACTION);
}

/* POV-Ray's object or position pass as it would render the solver's
 * hits; `doctor` (if >= 0) is a pixel index changed: object pass, turned
 * to background; position pass, moved by `shift` scene units in x. */
static void render_hits(const rl_scene *s, rl_pov_pass pass, int doctor, double shift, const char *path)
{
    rl_view v;
    assert_int_equal(rl_povgen_view(s, W, H, &v), RL_OK);
    rl_vec3 lo, hi;
    rl_povgen_position_box(s, &lo, &hi);
    rl_image *img = rl_image_create(W, H, 3);
    rl_trace_opts o = {0};
    for (int i = 0; i < W * H; i++) {
        rl_ray r;
        rl_view_ray(&v, i % W, i / W, &r);
        rl_hit h;
        double c[3] = {0, 0, 0};
        if (rl_scene_first_hit(s, r, &o, &h, NULL) && !(pass == RL_PASS_OBJECT && i == doctor)) {
            rl_vec3 p = i == doctor ? rl_v3(h.p.x + shift, h.p.y, h.p.z) : h.p;
            if (pass == RL_PASS_OBJECT)
                rl_povgen_object_color(h.obj, c);
            for (int k = 0; pass == RL_PASS_POSITION && k < 3; k++)
                c[k] = (rl_v3_get(p, k) - rl_v3_get(lo, k)) / (rl_v3_get(hi, k) - rl_v3_get(lo, k));
        }
        for (int k = 0; k < 3; k++)
            img->data[3 * i + k] = (float)(round(c[k] * 65535) / 65535);
    }
    assert_int_equal(rl_image_write_png(path, img, 16, NULL), RL_OK);
    rl_image_free(img);
}

/* A POV-Ray miss in place of a clear hit, off the silhouette band (the
 * middle of the ball): FAIL; a position 10x its tolerance off: FAIL. */
static void test_object_and_position(void **state)
{
    (void)state;
    rl_scene *s = test_scene(ball_scene);
    rl_view v;
    assert_int_equal(rl_povgen_view(s, W, H, &v), RL_OK);
    double px, py;
    assert_true(rl_view_project(&v, rl_v3(0, 1, -1), &px, &py));
    int mid = (int)py * W + (int)px;
    rl_cmp_result r;
    render_hits(s, RL_PASS_OBJECT, -1, 0, path_of("object.png"));
    assert_int_equal(run_pass(s, RL_PASS_OBJECT, path_of("object.png"), &r, NULL), RL_PASS);
    rl_cmp_result_free(&r);
    render_hits(s, RL_PASS_OBJECT, mid, 0, path_of("object.png"));
    assert_int_equal(run_pass(s, RL_PASS_OBJECT, path_of("object.png"), &r, NULL), RL_FAIL);
    assert_int_equal(check_of(&r, "differing pixels off band")->value, 1);
    rl_cmp_result_free(&r);

    render_hits(s, RL_PASS_POSITION, -1, 0, path_of("position.png"));
    assert_int_equal(run_pass(s, RL_PASS_POSITION, path_of("position.png"), &r, NULL), RL_PASS);
    const rl_cmp_check *c = check_of(&r, "hit point error / tolerance");
    assert_true(c->value <= c->fail);
    const char *range = strstr(c->text, " .. ");
    assert_non_null(range);
    double tol_hi = strtod(range + 4, NULL);
    rl_cmp_result_free(&r);
    /* ceiling: half a quantum of the position box's diagonal (what a 16-bit
     * channel can say) and POV-Ray's closed-form rounding, far below 1e-9 */
    rl_vec3 lo, hi;
    rl_povgen_position_box(s, &lo, &hi);
    assert_true(tol_hi > 0 && tol_hi <= 1.01 * 0.5 * rl_v3_len(rl_v3_sub(hi, lo)) / 65535 + 1e-9);
    render_hits(s, RL_PASS_POSITION, mid, 10 * tol_hi, path_of("position.png"));
    assert_int_equal(run_pass(s, RL_PASS_POSITION, path_of("position.png"), &r, NULL), RL_FAIL);
    assert_true(check_of(&r, "hit point error / tolerance")->value > 5);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

static int setup(void **state)
{
    (void)state;
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    return test_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shadow),
        cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_refraction),
        cmocka_unit_test(test_object_and_position),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
