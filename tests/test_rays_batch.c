/* test_rays_batch.c: `raylab rays` over threads (cli/rays_batch.c) writes
 * the same bytes for 1 and 2 threads and whether its input arrives as a
 * file (big batches) or trickles through a pipe (small ones), one line per
 * ray in input order; on a bad line every line before it is answered and
 * the error names the line.  Seeded random rays at Example 1.7 (numeric,
 * costs differ by orders of magnitude, so chunks finish out of order) and
 * 1.9 (closed form).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "util.h"

static const char *raylab(void)
{
    const char *r = getenv("RAYLAB");
    return r ? r : "build/raylab";
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    *n = fread(b, 1, (size_t)len, f);
    b[*n] = 0;
    fclose(f);
    return b;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* RAYS random rays (and, when bad, a bad line after them) to IN. */
static void write_rays(const char *in, int rays, bool bad)
{
    FILE *f = fopen(in, "w");
    for (int i = 0; i < rays; i++) {
        double q[3] = {test_range(-20, 20), test_range(2, 20), test_range(-20, 20)};
        double p[3] = {test_range(-12, 12), test_range(-1, 1), test_range(-12, 12)};
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", q[0], q[1], q[2], p[0] - q[0], p[1] - q[1], p[2] - q[2]);
        if (i % 97 == 0)
            fputs("# a comment\n\n", f);
    }
    if (bad)
        fputs("1 2 3 oops\n0 0 0 1 1 1\n", f);
    fclose(f);
}

static void run_case(const char *scene, int rays, bool bad)
{
    const char *dir = test_tmpdir();
    char in[512], cmd[2048];
    snprintf(in, sizeof in, "%s/rays", dir);
    write_rays(in, rays, bad);
    const char *how[3] = {"OMP_NUM_THREADS=1 %s rays %s < %s > %s/out%d 2> %s/err%d",
                          "OMP_NUM_THREADS=2 %s rays %s < %s > %s/out%d 2> %s/err%d",
                          "cat %3$s | OMP_NUM_THREADS=2 %1$s rays %2$s > %4$s/out%5$d 2> %6$s/err%7$d"};
    char *out[3], *err[3];
    size_t n[3], ne[3];
    for (int k = 0; k < 3; k++) {
        snprintf(cmd, sizeof cmd, how[k], raylab(), scene, in, dir, k, dir, k);
        int st = system(cmd);
        assert_true(WIFEXITED(st));
        assert_int_equal(WEXITSTATUS(st), bad ? 2 : 0);
        char p[600];
        snprintf(p, sizeof p, "%s/out%d", dir, k);
        out[k] = slurp(p, &n[k]);
        snprintf(p, sizeof p, "%s/err%d", dir, k);
        err[k] = slurp(p, &ne[k]);
    }
    assert_int_equal(count_lines(out[0]), rays);
    for (int k = 1; k < 3; k++) {
        assert_int_equal(n[k], n[0]);
        assert_memory_equal(out[k], out[0], n[0]);
        assert_string_equal(err[k], err[0]);
    }
    if (bad) {
        char want[64];
        snprintf(want, sizeof want, "<stdin>:%d:7: ", rays + 2 * ((rays + 96) / 97) + 1);
        assert_non_null(strstr(err[0], want));
    }
    for (int k = 0; k < 3; k++)
        free(out[k]), free(err[k]);
}

static void test_same_bytes_numeric(void **state)
{
    (void)state;
    run_case("scenes/example-1.7.rl", 3000, false);
}

static void test_same_bytes_closed(void **state)
{
    (void)state;
    run_case("scenes/example-1.9.rl", 20000, false);
}

static void test_bad_line_after_batch(void **state)
{
    (void)state;
    run_case("scenes/example-1.7.rl", 1000, true);
}

int main(void)
{
    test_seed("test_rays_batch");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bytes_numeric),
        cmocka_unit_test(test_same_bytes_closed),
        cmocka_unit_test(test_bad_line_after_batch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
