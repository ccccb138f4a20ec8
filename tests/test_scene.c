/* test_scene.c: the scene parser.  Malformed input is a table of named
 * cases, each with the line and column the message must point at; every
 * bundled scene parses and its expect entries hold (the same thing
 * `raylab check` prints, without the CLI). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_check.h"
#include "rl_scene.h"
#include "util.h"

typedef struct bad_case {
    const char *name, *text;
    int line, col;
    const char *msg;   /* a substring of the message */
} bad_case;

static const bad_case bad[] = {
    {"unknown statement", "objekt a { sphere center 0 0 0 radius 1 }", 1, 1, "unknown statement"},
    {"missing brace", "object a sphere center 0 0 0 radius 1", 1, 10, "'{'"},
    {"unclosed block", "object a {\n sphere center 0 0 0 radius 1\n", 1, 8, "not closed"},
    {"bad name", "object 9a { sphere center 0 0 0 radius 1 }", 1, 8, "name"},
    {"name with quote", "object a\"b { }", 1, 9, "unterminated string"},
    /* `#` starts a comment, so the name is missing at the end of the line. */
    {"name with hash directive", "object #declare { }", 1, 20, "expected a name"},
    {"name with brace", "object a}b { }", 1, 9, "expected '{'"},
    {"duplicate object", "object a { sphere center 0 0 0 radius 1 }\nobject a { sphere center 0 0 0 radius 1 }", 2, 8,
     "twice"},
    {"negative radius", "object a { sphere center 0 0 0 radius -1 }", 1, 39, "positive"},
    {"not a number", "object a { sphere center 0 zero 0 radius 1 }", 1, 28, "unknown"},
    {"two kinds", "object a { sphere plane center 0 0 0 radius 1 }", 1, 19, "already"},
    {"no kind", "object a { center 0 0 0 }", 1, 8, "no surface kind"},
    {"sphere without radius", "object a { sphere center 0 0 0 }", 1, 8, "radius"},
    {"expression syntax", "object a {\n  implicit x^2 + + \n box -1 -1 -1 1 1 1 }", 2, 19, "operand"},
    {"expression unknown name", "object a {\n  implicit x^2 + w\n box -1 -1 -1 1 1 1 }", 2, 18, "w"},
    {"expression with quote", "object a {\n  implicit x + \"y\"\n box -1 -1 -1 1 1 1 }", 2, 16, ""},
    {"explicit not y", "object a { explicit z = x\n box -1 -1 -1 1 1 1 }", 1, 21, "explicit y ="},
    {"implicit without box", "object a { implicit x^2+y^2+z^2-1\n}", 1, 8, "box"},
    {"undefined material", "object a { sphere center 0 0 0 radius 1 material glass }", 1, 50, "no material"},
    {"unknown key", "object a { sphere center 0 0 0 radius 1 colour 1 }", 1, 41, "unknown object key"},
    {"zero direction ray", "ray r 0 0 0 0 0 0", 1, 13, "zero"},
    {"expect unknown ray", "expect r.t = 1 tol 0", 1, 8, "no ray"},
    {"expect without tol", "ray r 0 0 0 1 0 0\nexpect r.t = 1 2 3 4", 2, 20, "tol"},
    {"xfail without reason", "ray r 0 0 0 1 0 0\nexpect r.t = 1 tol 0 xfail", 2, 27, "reason"},
    {"const not constant", "const a = x + 1", 1, 11, "x"},
    {"const reserved", "const pi = 3", 1, 7, "reserved"},
    {"light without place", "light l { color 1 1 1 }", 1, 7, "needs"},
    {"camera fov", "camera { position 0 0 0 fov 200 }", 1, 29, "fov"},
    {"control character", "object a {\x01 }", 1, 11, "control"},
    {"face vertex out of range", "object p { polyhedron vertex 0 0 0 vertex 1 0 0 vertex 0 1 0\n face 1 2 4 }", 1, 8,
     "vertex 4"},
    {"polygon degenerate", "object p { polygon vertex 0 0 0 vertex 1 1 1 vertex 2 2 2 }", 1, 8, "degenerate"},
    {"transform on a plane", "object p { plane point 0 0 0 normal 0 1 0 rotate 0 0 1 }", 1, 43, "quadrics only"},
    {"method for another kind", "object a { implicit x\n box -1 -1 -1 1 1 1 method newton }", 1, 8, "does not solve"},
    {"method for a closed form", "object a { sphere center 0 0 0 radius 1 method interval }", 1, 8, "closed form"},
    {"deep expression nesting", NULL, 2, 0, ""},
};

static char *deep_text(void)
{
    /* 100000 nested parentheses: must be a clean error, not a stack overflow. */
    size_t n = 100000;
    char *t = malloc(4 * n + 64);
    strcpy(t, "object a {\n implicit ");
    size_t k = strlen(t);
    for (size_t i = 0; i < n; i++)
        t[k++] = '(';
    t[k++] = 'x';
    for (size_t i = 0; i < n; i++)
        t[k++] = ')';
    strcpy(t + k, "\n box -1 -1 -1 1 1 1 }");
    return t;
}

static void test_malformed(void **state)
{
    (void)state;
    int wrong = 0;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *text = bad[i].text ? NULL : deep_text();
        rl_scene *s = (rl_scene *)1;
        rl_diag d = {0};
        rl_status st = rl_scene_parse(bad[i].text ? bad[i].text : text, "bad.rl", &s, &d);
        bool ok = st != RL_OK && s == NULL && d.set && d.line == bad[i].line &&
                  (bad[i].col == 0 || d.col == bad[i].col) && strstr(d.msg, bad[i].msg) && d.file &&
                  !strcmp(d.file, "bad.rl");
        if (!ok) {
            fprintf(stderr, "case '%s': status %d, %s:%d:%d: %s (want %d:%d '%s')\n", bad[i].name, st,
                    d.file ? d.file : "?", d.line, d.col, d.msg, bad[i].line, bad[i].col, bad[i].msg);
            wrong++;
        }
        free(text);
    }
    assert_int_equal(wrong, 0);
}

/* Every prefix of a good scene either parses or fails cleanly (no crash, no
 * leak under ASan): truncation at any byte. */
static void test_every_truncation(void **state)
{
    (void)state;
    const char *good = "const k = 2\nmaterial m { color 1 0 0 ior 1.5 }\n"
                       "object a {\n  implicit x^2 + y^2 + z^2 - k\n  box -2 -2 -2 2 2 2\n  material m\n}\n"
                       "object p { parametric\n x = cos(u)\n y = sin(u)\n z = v\n u 0 2*pi period 2*pi\n v 0 1 }\n"
                       "ray r 5 0 0 -1 0 0\nexpect r.t = 3.5857864376 tol 1e-9 xfail \"why\"\n"
                       "probes { 1 2 3 4 5 6 }\n";
    size_t n = strlen(good);
    char *buf = malloc(n + 1);
    int parsed = 0;
    for (size_t k = 0; k <= n; k++) {
        memcpy(buf, good, k);
        buf[k] = 0;
        rl_scene *s = NULL;
        rl_diag d = {0};
        if (rl_scene_parse(buf, "cut.rl", &s, &d) == RL_OK) {
            parsed++;
            rl_scene_free(s);
        } else {
            assert_null(s);
            assert_true(d.set && d.line >= 1);
        }
    }
    free(buf);
    assert_true(parsed > 0);
}

/* `#` is a comment everywhere outside strings, so SDL directives after an
 * expression are inert: the expression is what precedes them, and it is
 * kept as a tree, never as text to paste. */
static const char *const xyz_names[] = {"x", "y", "z"};

static void test_directive_is_inert(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object a {\n implicit x^2 + y^2 - 1 #declare A = 1; #system(\"rm\")\n"
                             " box -1 -1 -1 1 1 1 }");
    char pov[64];
    rl_expr_print_pov(s->objects[0].func.f, xyz_names, pov, sizeof pov);
    assert_null(strstr(pov, "declare"));
    assert_null(strstr(pov, "system"));
    double v[3] = {0.5, 0.5, 9}, val = rl_expr_eval(s->objects[0].func.f, v);
    assert_true(val == -0.5);
    rl_scene_free(s);
}

static void test_forms(void **state)
{
    (void)state;
    rl_scene *s = test_scene("const h = 3\n"
                             "object a { plane intercepts 1 2 h }\n"
                             "object b { plane point 0 0 2 vectors 1 0 0 0 1 0 }\n"
                             "camera { far 1 1 sqrt(7) look_at 0 0 0 width 8 }\n"
                             "light l { far 0 0 1 }\n");
    /* x/1 + y/2 + z/3 = 1: N = [6 3 2], p0 = [0 0 3] (Example 1.10). */
    assert_true(s->objects[0].plane.N.x == 6 && s->objects[0].plane.N.y == 3 && s->objects[0].plane.N.z == 2);
    assert_true(s->objects[0].plane.p0.z == 3);
    assert_true(s->objects[1].plane.N.z == 1 && s->objects[1].plane.form == RL_PLANE_PARAMETRIC);
    assert_true(s->camera.far && s->camera.width == 8);
    assert_true(s->lights[0].far && s->lights[0].pos.z == -1);
    rl_scene_free(s);
}

/* The bundled scenes: each parses, and its expect entries come out as
 * written (PASS, or XFAIL where marked). */
static void test_bundled_scenes(void **state)
{
    (void)state;
    DIR *d = opendir("scenes");
    assert_non_null(d);
    struct dirent *e;
    int scenes = 0;
    while ((e = readdir(d))) {
        size_t n = strlen(e->d_name);
        if (n < 4 || strcmp(e->d_name + n - 3, ".rl"))
            continue;
        char path[512];
        snprintf(path, sizeof path, "scenes/%s", e->d_name);
        rl_scene *s;
        rl_diag dg = {0};
        if (rl_scene_load(path, &s, &dg) != RL_OK) {
            fprintf(stderr, "%s:%d:%d: %s\n", path, dg.line, dg.col, dg.msg);
            fail();
        }
        scenes++;
        for (int k = 0; k < s->nexpects; k++) {
            rl_check_result r;
            rl_check_eval(s, &s->expects[k], &r);
            if (rl_check_failed(&r)) {
                fprintf(stderr, "%s:%d: %s.%s %s (%s)\n", path, s->expects[k].line, s->expects[k].ray,
                        rl_quantity_name(s->expects[k].quantity), rl_check_status_str(r.status), r.message);
                fail();
            }
        }
        rl_scene_free(s);
    }
    closedir(d);
    assert_true(scenes >= 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_every_truncation),
        cmocka_unit_test(test_directive_is_inert),
        cmocka_unit_test(test_forms),
        cmocka_unit_test(test_bundled_scenes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
