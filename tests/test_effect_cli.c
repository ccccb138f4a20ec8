/* test_effect_cli.c: the `raylab effect` contract through the real binary
 * ($RAYLAB, default build/raylab): the acceptance numbers of Examples 1.10
 * and 1.12 in --json, the text lines, exit codes, and SVG files that appear
 * whole or not at all. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "util.h"

static const char *dir;
static char out[1 << 20], err[8192];

/* `raylab ARGS`: stdout into out, stderr into err; the exit code. */
static int run(const char *args)
{
    const char *bin = getenv("RAYLAB") ? getenv("RAYLAB") : "build/raylab";
    char cmd[2048], errpath[600];
    snprintf(errpath, sizeof errpath, "%s/stderr", dir);
    snprintf(cmd, sizeof cmd, "%s %s 2>%s", bin, args, errpath);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = 0;
    int st = pclose(p);
    FILE *e = fopen(errpath, "r");
    n = e ? fread(err, 1, sizeof err - 1, e) : 0;
    err[n] = 0;
    if (e)
        fclose(e);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static bool exists(const char *name)
{
    char p[600];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &st) == 0 && st.st_size > 0;
}

/* The vectors after each `"key": [` in text, up to max. */
static int grab(const char *text, const char *key, double v[][3], int max)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": [", key);
    int n = 0;
    for (const char *s = strstr(text, pat); s && n < max; s = strstr(s + 1, pat))
        if (sscanf(s + strlen(pat), "%lf, %lf, %lf", &v[n][0], &v[n][1], &v[n][2]) == 3)
            n++;
    return n;
}

/* Within half a unit of the book's third decimal (both examples print
 * three decimals at most). */
static void near_book(const double v[3], double x, double y, double z)
{
    assert_true(fabs(v[0] - x) <= 5e-4 && fabs(v[1] - y) <= 5e-4 && fabs(v[2] - z) <= 5e-4);
}

/* The first run only: the text up to the second effect record. */
static void first_run_only(void)
{
    char *first = strstr(out, "{\"name\":"), *second = first ? strstr(first + 1, "{\"name\":") : NULL;
    if (second)
        *second = 0;
}

static void test_shadow_1_10_json(void **state)
{
    (void)state;
    assert_int_equal(run("effect shadow scenes/example-1.10.rl --json"), 0);
    assert_non_null(strstr(out, "\"gamma\": 100"));
    first_run_only();
    double p[8][3];
    assert_int_equal(grab(out, "point", p, 8), 4);
    near_book(p[0], -2.5, 15, -12);
    near_book(p[1], -9, 15, 7.5);
    near_book(p[2], 1.636, -0.364, -1.364);
    near_book(p[3], 0.286, 2, -0.857);
    assert_non_null(strstr(out, "\"class\": \"beyond_light\", \"real\": false"));
}

static void test_mirror_1_12_json(void **state)
{
    (void)state;
    assert_int_equal(run("effect mirror scenes/example-1.12.rl --json"), 0);
    first_run_only();
    double q0[8][3], d[8][3];
    assert_int_equal(grab(out, "mirror_point", q0, 8), 4);
    near_book(q0[0], 1.02, 1.673, -2.49);
    near_book(q0[1], -1.204, 2.265, -0.102);
    near_book(q0[2], -0.653, 0.449, -3.327);
    near_book(q0[3], 1.735, 0.245, -0.633);
    /* the three edges at p4 cross the mirror plane (the others: null) */
    assert_int_equal(grab(out, "crossing", d, 8), 3);
    const double book[3][3] = {{1.429, 0.857, -1.429}, {1, 0.75, -0.5}, {1.409, 0.273, -1}};
    for (int k = 0; k < 3; k++) {
        int hit = 0;
        for (int i = 0; i < 3; i++)
            hit += fabs(d[i][0] - book[k][0]) <= 5e-4 && fabs(d[i][1] - book[k][1]) <= 5e-4 &&
                   fabs(d[i][2] - book[k][2]) <= 5e-4;
        assert_int_equal(hit, 1);
    }
    assert_non_null(strstr(out, "\"clipped\": ["));
}

static int count_lines(const char *prefix)
{
    int n = 0;
    size_t k = strlen(prefix);
    for (const char *s = out; s && *s; s = strchr(s, '\n') ? strchr(s, '\n') + 1 : NULL)
        n += !strncmp(s, prefix, k);
    return n;
}

static void test_text_lines(void **state)
{
    (void)state;
    assert_int_equal(run("effect shadow scenes/example-1.10.rl"), 0);
    assert_int_equal(count_lines("effect "), 3);    /* gamma 1, 1.5, 100 */
    assert_int_equal(count_lines("point "), 12);
    assert_int_equal(count_lines("edge "), 18);
    assert_non_null(strstr(out, "point 1 vertex 1 mult 1 image [-2.5 15 -12] lambda 5.5 real visible\n"));
    assert_int_equal(run("effect mirror scenes/example-1.12.rl --per-edge 5"), 0);
    assert_int_equal(count_lines("point "), 3 * 6 * 5);
    assert_non_null(strstr(out, " s 0.25 mult "));
}

/* Lines of out that start with prefix and contain what. */
static int count_with(const char *prefix, const char *what)
{
    int n = 0;
    for (const char *s = out; s && *s; s = strchr(s, '\n') ? strchr(s, '\n') + 1 : NULL) {
        const char *e = strchr(s, '\n');
        const char *w = strstr(s, what);
        n += !strncmp(s, prefix, strlen(prefix)) && w && (!e || w < e);
    }
    return n;
}

/* Each point says whether its images are proven complete, and the run's
 * line counts the certified ones: the same number. */
static void test_certified_output(void **state)
{
    (void)state;
    assert_int_equal(run("effect refraction scenes/example-1.13.rl --per-edge 3"), 0);
    int k = -1, n = -1, points = count_lines("point "), no = count_with("point ", " not certified");
    const char *line = strstr(out, "points certified)");
    assert_non_null(line);
    while (line > out && line[-1] != '(')
        line--;
    assert_int_equal(sscanf(line, "%d of %d", &k, &n), 2);
    assert_int_equal(n, points);
    assert_int_equal(k, points - no);
    assert_true(k > 0);
    assert_int_equal(run("effect refraction scenes/example-1.13.rl --per-edge 3 --json"), 0);
    assert_non_null(strstr(out, "\"certified\": true"));
    char key[64];
    snprintf(key, sizeof key, "\"certified_points\": %d, \"points\": %d", k, n);
    assert_non_null(strstr(out, key));
}

static void test_svg_files(void **state)
{
    (void)state;
    char args[800];
    snprintf(args, sizeof args, "effect mirror scenes/example-1.12.rl --svg %s/m.svg", dir);
    assert_int_equal(run(args), 0);
    assert_true(exists("m-image-1.svg") && exists("m-image-2.svg") && exists("m-image-3.svg"));
    assert_false(exists("m.svg"));
    char path[700], svg[1 << 15];
    snprintf(path, sizeof path, "%s/m-image-1.svg", dir);
    FILE *f = fopen(path, "r");
    size_t n = fread(svg, 1, sizeof svg - 1, f);
    svg[n] = 0;
    fclose(f);
    /* the mirror outline, the object's edges, clipped image and dashed imaginary parts */
    assert_non_null(strstr(svg, "<polygon"));
    assert_non_null(strstr(svg, "stroke=\"#808080\""));
    assert_non_null(strstr(svg, "stroke-dasharray"));
    assert_non_null(strstr(svg, "</svg>\n"));
    /* an unwritable place: exit 2, nothing on stdout */
    snprintf(args, sizeof args, "effect mirror scenes/example-1.12.rl --svg %s/no/such/dir/m.svg", dir);
    assert_int_equal(run(args), 2);
    assert_string_equal(out, "");
    assert_non_null(strstr(err, "cannot write"));
}

static void test_errors(void **state)
{
    (void)state;
    char path[600], args[800];
    snprintf(path, sizeof path, "%s/curved.rl", dir);
    FILE *f = fopen(path, "w");
    /* an unbounded cylinder: no parameters and no finite box to search */
    fputs("object b { cylinder center 0 0 0 axis 0 1 0 radius 1\n }\nobject c { points vertex 0 0 3 }\n"
          "light l { point 0 0 9 }\ncamera { position 0 5 5 look_at 0 0 0 }\n"
          "effect e { kind mirror object c on b }\n", f);
    fclose(f);
    snprintf(args, sizeof args, "effect mirror %s --svg %s/c.svg", path, dir);
    assert_int_equal(run(args), 2);
    assert_non_null(strstr(err, "curved.rl:6:8: effect e: not yet: mirror effects on a quadric surface without parameters or a finite box"));
    assert_string_equal(out, "");
    assert_false(exists("c.svg"));
    snprintf(args, sizeof args, "effect refraction %s", path);
    assert_int_equal(run(args), 2);
    assert_non_null(strstr(err, "no refraction effect"));
    assert_int_equal(run("effect glare scenes/example-1.10.rl"), 2);
    assert_int_equal(run("effect shadow"), 2);
    assert_int_equal(run("effect shadow scenes/example-1.10.rl --per-edge 1"), 2);
    assert_int_equal(run("effect shadow scenes/example-1.10.rl --frob"), 2);
    assert_int_equal(run("effect --help"), 0);
    assert_non_null(strstr(out, "usage: raylab effect"));
    assert_int_equal(run("--help"), 0);
    assert_non_null(strstr(out, "effect"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shadow_1_10_json),
        cmocka_unit_test(test_mirror_1_12_json),
        cmocka_unit_test(test_text_lines),
        cmocka_unit_test(test_certified_output),
        cmocka_unit_test(test_svg_files),
        cmocka_unit_test(test_errors),
    };
    dir = test_tmpdir();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
