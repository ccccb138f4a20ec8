/* povgen read back: every bundled scene, every pass, through
 * `raylab povgen SCENE --pass P`; the SDL is tokenized here and every
 * number it carries is compared with the scene model (rl_scene_load) to
 * the printed precision (%.17g: copied numbers exactly, computed ones to a
 * few ulps).  The expected values are computed here again from the scene's
 * fields and the formulas in the docs (camera: solver/geom/rl_camera.h's
 * comment; accuracy: docs/povgen.md), never by calling povgen or the
 * camera code, so a fault in the shared code shows.  Functions are checked
 * by value: the SDL text is parsed again as an expression and evaluated
 * against the scene's expression at seeded random points. */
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

#include "rl_scene.h"
#include "util.h"

#include "readback.h"

static char dir[] = "/tmp/rl-readback-XXXXXX";

static const char *raylab(void)
{
    const char *r = getenv("RAYLAB");
    return r ? r : "build/raylab";
}

/* ---- the checks of one pass ---- */

static void near_rel(double got, double want, double rel, const char *what, const rb_ctx *c)
{
    double tol = rel * fmax(1, fabs(want));
    if (!(fabs(got - want) <= tol)) {
        fprintf(stderr, "%s pass %s: %s: SDL has %.17g, the scene gives %.17g\n", c->scene, c->pass, what, got, want);
        fail();
    }
}

static void near_vec(const double *got, rl_vec3 want, double rel, const char *what, const rb_ctx *c)
{
    near_rel(got[0], want.x, rel, what, c);
    near_rel(got[1], want.y, rel, what, c);
    near_rel(got[2], want.z, rel, what, c);
}

/* The camera vectors by the formula of rl_camera.h's comment, written
 * again: d = unit(look_at - pos), r = unit(d x up), u = r x d; near:
 * right = 2 tan(fov/2) r, up = 2 tan(fov/2) (H/W) u; far: right = X r,
 * up = X (H/W) u, location on the axis behind look_at. */
static void check_camera(const rb_toks *t, const rl_scene *s, const rb_ctx *c)
{
    const rl_camera *cam = &s->camera;
    int at = rb_find(t, 0, "camera");
    assert_true(at >= 0);
    if (!cam->present)
        return; /* povgen's default view: checked by test_povgen's renders */
    assert_true(rb_find(t, at, cam->far ? "orthographic" : "perspective") == at + 2);
    double loc[3], dir3[3], right[3], up[3];
    assert_true(rb_vec_after(t, at, "location", loc) && rb_vec_after(t, at, "direction", dir3) &&
                rb_vec_after(t, at, "right", right) && rb_vec_after(t, at, "up", up));
    rl_vec3 d = rl_v3_norm(rl_v3_sub(cam->look_at, cam->pos));
    rl_vec3 r = rl_v3_norm(rl_v3_cross(d, cam->up)), u = rl_v3_cross(r, d);
    double aspect = (double)cam->image_h / cam->image_w;
    double sx = cam->far ? cam->width : 2 * tan(cam->fov_deg * 3.14159265358979323846 / 360);
    near_vec(dir3, d, 1e-15, "camera direction", c);
    near_vec(right, rl_v3_scale(r, sx), 1e-15, "camera right", c);
    near_vec(up, rl_v3_scale(u, sx * aspect), 1e-15, "camera up", c);
    if (!cam->far) {
        near_vec(loc, cam->pos, 0, "camera location", c);
    } else { /* on the view axis, behind look_at, at least as far as pos */
        rl_vec3 l = rl_v3(loc[0], loc[1], loc[2]), back = rl_v3_sub(cam->look_at, l);
        assert_true(rl_v3_len(rl_v3_cross(rl_v3_norm(back), d)) < 1e-14 && rl_v3_dot(back, d) > 0);
        assert_true(rl_v3_len(back) >= rl_v3_len(rl_v3_sub(cam->look_at, cam->pos)) * (1 - 1e-15));
    }
}

/* Every light_source is one of the scene's lights (when it has any). */
static void check_lights(const rb_toks *t, const rl_scene *s, const rb_ctx *c)
{
    int nl = 0;
    for (int at = rb_find(t, 0, "light_source"); at >= 0; at = rb_find(t, at + 1, "light_source"), nl++) {
        if (s->nlights == 0)
            return; /* the beauty pass's own lamp beside the camera */
        double pos[3], col[3], pa[3];
        assert_true(rb_nums(t, at + 1, pos, 3) > 0);
        assert_true(rb_vec_after(t, at, "rgb", col));
        const rl_light *l = NULL;
        for (int k = 0; k < s->nlights; k++) {
            bool match = s->lights[k].far ? rb_vec_after(t, at, "point_at", pa)
                                          : pos[0] == s->lights[k].pos.x && pos[1] == s->lights[k].pos.y &&
                                                pos[2] == s->lights[k].pos.z;
            if (match)
                l = &s->lights[k];
        }
        if (!l) {
            fprintf(stderr, "%s pass %s: light_source <%.17g %.17g %.17g> is no light of the scene\n", c->scene,
                    c->pass, pos[0], pos[1], pos[2]);
            fail();
        }
        rl_vec3 want = l->color.x > 0 || l->color.y > 0 || l->color.z > 0 ? l->color : rl_v3(1, 1, 1);
        near_vec(col, want, 0, "light colour", c);
        if (l->far) { /* parallel, travelling along the light's direction */
            rl_vec3 along = rl_v3_norm(rl_v3_sub(rl_v3(pa[0], pa[1], pa[2]), rl_v3(pos[0], pos[1], pos[2])));
            near_vec((double[3]){along.x, along.y, along.z}, rl_v3_norm(l->pos), 1e-14, "far light direction", c);
        }
    }
    assert_true(nl <= s->nlights || s->nlights == 0);
}

/* Every `ior N` is the ior of the material of the object it follows. */
static void check_ior(const rb_toks *t, const rl_scene *s, const rb_ctx *c)
{
    for (int at = rb_find(t, 0, "ior"); at >= 0; at = rb_find(t, at + 1, "ior")) {
        int k = rb_object_before(t, at);
        assert_true(k >= 0 && k < s->nobjects && s->objects[k].material >= 0);
        near_rel(t->v[at + 1].num, s->materials[s->objects[k].material].ior, 0, "ior", c);
    }
}

/* The ray list of the probe pass: the scene's rays in order. */
static void check_rays(const char *path, const rl_scene *s, const rb_ctx *c)
{
    rb_toks t;
    assert_true(rb_tokenize_file(path, &t));
    double n;
    assert_true(rb_nums(&t, 0, &n, 1) > 0);
    assert_int_equal((int)n, s->nrays);
    double v[6];
    for (int i = 0, at = 1; i < s->nrays; i++) {
        at = rb_nums(&t, at, v, 6);
        assert_true(at > 0);
        near_vec(v, s->rays[i].q, 0, "probe ray origin", c);
        near_vec(v + 3, s->rays[i].v, 0, "probe ray direction", c);
    }
    rb_free(&t);
}

static void check_pass(const char *scene, const rl_scene *s, const char *pass)
{
    char out[600], cmd[1400];
    snprintf(out, sizeof out, "%s/%s.pov", dir, pass);
    snprintf(cmd, sizeof cmd, "%s povgen %s --pass %s -o %s", raylab(), scene, pass, out);
    assert_int_equal(system(cmd), 0);
    rb_toks t;
    assert_true(rb_tokenize_file(out, &t));
    rb_ctx c = {scene, pass, !strcmp(pass, "beauty")};
    check_camera(&t, s, &c);
    check_lights(&t, s, &c);
    check_ior(&t, s, &c);
    int nobj = rb_check_objects(&t, s, &c);
    if (strcmp(pass, "probe") == 0) {
        assert_int_equal(nobj, rb_surface_count(s));
        snprintf(out, sizeof out, "%s/%s.rays", dir, pass);
        check_rays(out, s, &c);
    }
    rb_free(&t);
}

static void test_every_scene_every_pass(void **state)
{
    (void)state;
    static const char *passes[] = {"beauty", "position", "object", "shadow", "mirror", "refraction", "probe"};
    glob_t g;
    assert_int_equal(glob("scenes/*.rl", 0, NULL, &g), 0);
    assert_true(g.gl_pathc >= 10);
    assert_non_null(mkdtemp(dir));
    for (size_t i = 0; i < g.gl_pathc; i++) {
        rl_scene *s = NULL;
        rl_diag d = {0};
        assert_int_equal(rl_scene_load(g.gl_pathv[i], &s, &d), RL_OK);
        for (size_t p = 0; p < sizeof passes / sizeof *passes; p++)
            check_pass(g.gl_pathv[i], s, passes[p]);
        rl_scene_free(s);
    }
    globfree(&g);
    assert_int_equal(test_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_scene_every_pass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
