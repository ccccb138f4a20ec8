/* test_plan.c: the pass plan (povgen/pg_plan.c) on its own.  povgen writes
 * each pass from it and compare predicts each pass from it, so a fault in
 * the plan moves both sides alike and no comparison sees it: the roles,
 * the effect and the light are checked here against what the scene says,
 * and the SDL is checked to carry the light the plan chose. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_povgen.h"
#include "util.h"

static const char *const two_lights =
    "material mirror { color 1 1 1 reflect 1 }\n"
    "material glass { color 1 1 1 ior 1.5 transmit 1 }\n"
    "object floor { plane point 0 -1 0 normal 0 1 0 }\n"
    "object ball { sphere center 0 0 0 radius 0.5 material glass }\n"
    "object wall { plane point 0 0 -3 normal 0 0 1 material mirror }\n"
    "object pyr { polyhedron\n vertex 1 0 0\n vertex 2 0 0\n vertex 1 1 0\n vertex 1 0 1\n"
    " face 1 2 3\n face 1 2 4\n face 1 3 4\n face 2 3 4\n}\n"
    "object dots { points\n vertex 3 3 3\n}\n"
    "light first { point 11 12 13 }\n"
    "light second { point -21 22 23 }\n"
    "light third { point 31 -32 33 }\n"
    "camera { position 0 2 8 look_at 0 0 0 fov 40 size 64 48 }\n";

static rl_pass_plan plan_of(const rl_scene *s, rl_pov_pass pass, const char *effect)
{
    rl_povgen_opts o = {.pass = pass, .effect = effect};
    rl_pass_plan p;
    rl_diag d = {0};
    assert_int_equal(rl_povgen_plan(s, &o, &p, &d), RL_OK);
    return p;
}

static void test_roles_by_material(void **state)
{
    (void)state;
    rl_scene *s = test_scene(two_lights);
    rl_pass_plan p = plan_of(s, RL_PASS_MIRROR, NULL);
    assert_null(p.effect);
    const int want_mirror[] = {RL_ROLE_ABSENT, RL_ROLE_ABSENT, RL_ROLE_MIRROR, RL_ROLE_IMAGE, RL_ROLE_IMAGE};
    for (int k = 0; k < 5; k++)
        assert_int_equal(p.role[k], want_mirror[k]);
    rl_povgen_plan_free(&p);
    p = plan_of(s, RL_PASS_REFRACTION, NULL);
    const int want_refr[] = {RL_ROLE_ABSENT, RL_ROLE_BODY, RL_ROLE_ABSENT, RL_ROLE_OBJECT, RL_ROLE_OBJECT};
    for (int k = 0; k < 5; k++)
        assert_int_equal(p.role[k], want_refr[k]);
    rl_povgen_plan_free(&p);
    p = plan_of(s, RL_PASS_OBJECT, NULL);
    for (int k = 0; k < 5; k++)
        assert_int_equal(p.role[k], k == 4 ? RL_ROLE_ABSENT : RL_ROLE_SURFACE);
    assert_int_equal(p.w, 64);
    assert_int_equal(p.h, 48);
    rl_povgen_plan_free(&p);
    rl_scene_free(s);
}

/* A shadow effect names the middle one of three lights (neither the
 * default index 0 nor the last): the plan takes it, and the SDL of the
 * shadow pass holds that light and no other. */
static void test_effect_light(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%s%s", two_lights,
             "effect sh { kind shadow object pyr on floor light second }\n"
             "effect mi { kind mirror object pyr on wall }\n");
    rl_scene *s = test_scene(text);
    rl_pass_plan p = plan_of(s, RL_PASS_SHADOW, NULL);
    assert_non_null(p.effect);
    assert_string_equal(p.effect->name, "sh");
    assert_int_equal(p.light, 1);
    assert_int_equal(p.role[0], RL_ROLE_SURFACE);
    assert_int_equal(p.role[3], RL_ROLE_CASTER);
    assert_int_equal(p.role[1], RL_ROLE_ABSENT);
    rl_povgen_plan_free(&p);
    char *sdl = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&sdl, &len);
    rl_povgen_opts o = {.pass = RL_PASS_SHADOW};
    assert_int_equal(rl_povgen_write(f, s, &o, NULL), RL_OK);
    fclose(f);
    assert_non_null(strstr(sdl, "<-21, 22, 23>"));
    assert_null(strstr(sdl, "<11, 12, 13>"));
    assert_null(strstr(sdl, "<31, -32, 33>"));
    free(sdl);
    /* by name, and the wrong kind is an error */
    p = plan_of(s, RL_PASS_MIRROR, "mi");
    assert_int_equal(p.role[2], RL_ROLE_MIRROR);
    rl_povgen_plan_free(&p);
    rl_povgen_opts bad = {.pass = RL_PASS_MIRROR, .effect = "sh"};
    rl_diag d = {0};
    assert_int_equal(rl_povgen_plan(s, &bad, &p, &d), RL_EINVAL);
    rl_povgen_plan_free(&p);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roles_by_material),
        cmocka_unit_test(test_effect_light),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
