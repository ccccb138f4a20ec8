/* test_cli.c: the command-line contracts other tools read (`raylab rays`
 * lines, exit codes, file:line:col diagnostics), through the real binary
 * named by $RAYLAB (tests/run.sh sets it; default build/raylab). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[] = "/tmp/raylab-cli-XXXXXX";

static const char *raylab(void)
{
    const char *r = getenv("RAYLAB");
    return r ? r : "build/raylab";
}

/* Run `raylab ARGS < input`, capture stdout and stderr; return the exit code. */
static int run(const char *args, const char *input, char *out, size_t outn, char *err, size_t errn)
{
    char in[512], o[512], e[512], cmd[2048];
    snprintf(in, sizeof in, "%s/in", dir);
    snprintf(o, sizeof o, "%s/out", dir);
    snprintf(e, sizeof e, "%s/err", dir);
    FILE *f = fopen(in, "w");
    fputs(input ? input : "", f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s < %s > %s 2> %s", raylab(), args, in, o, e);
    int st = system(cmd);
    const char *paths[2] = {o, e};
    char *bufs[2] = {out, err};
    size_t ns[2] = {outn, errn};
    for (int i = 0; i < 2; i++) {
        if (!bufs[i])
            continue;
        f = fopen(paths[i], "r");
        size_t n = fread(bufs[i], 1, ns[i] - 1, f);
        bufs[i][n] = 0;
        fclose(f);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void write_file(const char *name, const char *text)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    fputs(text, f);
    fclose(f);
}

static int setup(void **state)
{
    (void)state;
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static void test_intersect_example_1_9(void **state)
{
    (void)state;
    char out[4096];
    int rc = run("intersect scenes/example-1.9.rl --ray 6,0,0,-4,0,1", NULL, out, sizeof out, NULL, 0);
    assert_int_equal(rc, 0);
    char name[64];
    double t, x, y, z, nx, ny, nz;
    assert_int_equal(sscanf(out, "hit %63s %lf %lf %lf %lf %lf %lf %lf", name, &t, &x, &y, &z, &nx, &ny, &nz), 8);
    assert_string_equal(name, "ellipsoid");
    /* (860 - sqrt(1260)) / 580 */
    assert_true(fabs(t - 1.42155779534724) < 1e-13);
    assert_true(fabs(x - 0.31376882) < 1e-8 && y == 0 && fabs(z - 1.4215578) < 1e-7);
    assert_true(fabs(nx * nx + ny * ny + nz * nz - 1) < 1e-15);
}

/* One line out per ray in, comments and blank lines skipped, in order. */
static void test_rays_contract(void **state)
{
    (void)state;
    char out[8192];
    const char *in = "# a comment\n6 0 0 -4 0 1\n\n  6 0 0 4 0 1   # away\n0 -1 -1 0 0 1\n";
    int rc = run("rays scenes/example-1.9.rl", in, out, sizeof out, NULL, 0);
    assert_int_equal(rc, 0);
    char *l1 = strtok(out, "\n"), *l2 = strtok(NULL, "\n"), *l3 = strtok(NULL, "\n"), *l4 = strtok(NULL, "\n");
    assert_non_null(l3);
    assert_null(l4);
    assert_true(!strncmp(l1, "hit ellipsoid 1.42155779534724", 30));
    assert_string_equal(l2, "miss");
    assert_true(!strncmp(l3, "hit ellipsoid 3 0 -1 2", 22)); /* from the centre to z = -1 + 3 */
    rc = run("rays scenes/example-1.9.rl --all", "6 0 0 -4 0 1\n6 0 0 4 0 1\n", out, sizeof out, NULL, 0);
    assert_int_equal(rc, 0);
    int k;
    assert_int_equal(sscanf(out, "hits %d", &k), 1);
    assert_int_equal(k, 2);
    assert_non_null(strstr(out, "\nhits 0\n"));
}

static void test_rays_bad_input(void **state)
{
    (void)state;
    char out[4096], err[4096];
    int rc = run("rays scenes/example-1.9.rl", "6 0 0 -4 0 1\n6 0 zero -4 0 1\n", out, sizeof out, err, sizeof err);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "<stdin>:2:5:"));
    rc = run("rays scenes/example-1.9.rl", "1 2 3 0 0 0\n", out, sizeof out, err, sizeof err);
    assert_int_equal(rc, 2);
}

static void test_malformed_scene(void **state)
{
    (void)state;
    write_file("bad.rl", "material m { color 1 1 1 }\nobject a {\n  sphere center 0 0 0 radius -2\n}\n");
    char args[600], out[4096], err[4096];
    snprintf(args, sizeof args, "rays %s/bad.rl", dir);
    int rc = run(args, "0 0 5 0 0 -1\n", out, sizeof out, err, sizeof err);
    assert_int_equal(rc, 2);
    assert_string_equal(out, "");   /* nothing on stdout: no partial output */
    char want[600];
    snprintf(want, sizeof want, "%s/bad.rl:3:30: a radius must be positive\n", dir);
    assert_string_equal(err, want);
    snprintf(args, sizeof args, "check %s/bad.rl", dir);
    assert_int_equal(run(args, NULL, out, sizeof out, err, sizeof err), 2);
    assert_int_equal(run("check no/such/file.rl", NULL, out, sizeof out, err, sizeof err), 2);
}

/* check: exit 1 on a failure, and on an expected failure that passes. */
static void test_check_exit_codes(void **state)
{
    (void)state;
    char args[600], out[4096];
    write_file("pass.rl", "object b { sphere center 0 0 0 radius 1 }\nray r 0 0 -5 0 0 1\nexpect r.t = 4 tol 0\n");
    write_file("fail.rl", "object b { sphere center 0 0 0 radius 1 }\nray r 0 0 -5 0 0 1\nexpect r.t = 4.1 tol 0.01\n");
    write_file("xpass.rl", "object b { sphere center 0 0 0 radius 1 }\nray r 0 0 -5 0 0 1\n"
                           "expect r.t = 4 tol 0 xfail \"should fail\"\n");
    write_file("xfail.rl", "object b { sphere center 0 0 0 radius 1 }\nray r 0 0 -5 0 0 1\n"
                           "expect r.t = 5 tol 0 xfail \"known wrong\"\n");
    const char *names[] = {"pass", "fail", "xpass", "xfail"};
    int want[] = {0, 1, 1, 0};
    const char *status[] = {"PASS ", "FAIL ", "XPASS", "XFAIL"};
    for (int i = 0; i < 4; i++) {
        snprintf(args, sizeof args, "check %s/%s.rl", dir, names[i]);
        assert_int_equal(run(args, NULL, out, sizeof out, NULL, 0), want[i]);
        assert_true(!strncmp(out, status[i], 5));
    }
}

static void test_help_everywhere(void **state)
{
    (void)state;
    const char *cmds[] = {"--help", "rays --help", "intersect --help", "check --help", "povgen --help"};
    char out[8192];
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        assert_int_equal(run(cmds[i], NULL, out, sizeof out, NULL, 0), 0);
        assert_non_null(strstr(out, "usage: raylab"));
    }
    assert_int_equal(run("frobnicate", NULL, out, sizeof out, NULL, 0), 2);
    assert_int_equal(run("rays", NULL, out, sizeof out, NULL, 0), 2);
    assert_int_equal(run("intersect scenes/example-1.9.rl --ray 1,2,3", NULL, out, sizeof out, NULL, 0), 2);
}

/* `-o -` is standard output: nothing named "-" or "-.rays" is written. */
static void test_povgen_dash_is_stdout(void **state)
{
    (void)state;
    char args[1024], out[8192];
    snprintf(args, sizeof args, "povgen scenes/quadrics.rl --pass probe -o - --ray-list %s/l.rays", dir);
    assert_int_equal(run(args, NULL, out, sizeof out, NULL, 0), 0);
    assert_non_null(strstr(out, "// raylab povgen: pass probe"));
    assert_int_equal(access("-", F_OK), -1);
    snprintf(args, sizeof args, "%s/l.rays", dir);
    assert_int_equal(access(args, F_OK), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_intersect_example_1_9),
        cmocka_unit_test(test_rays_contract),
        cmocka_unit_test(test_rays_bad_input),
        cmocka_unit_test(test_malformed_scene),
        cmocka_unit_test(test_check_exit_codes),
        cmocka_unit_test(test_help_everywhere),
        cmocka_unit_test(test_povgen_dash_is_stdout),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
