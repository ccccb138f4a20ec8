/* test_compare_merge.c: `raylab compare --report` orders the per-scene
 * results by scene, so shards merged in any order (--merge) write the
 * report one run writes; a scene in two shards is refused.  The inputs are
 * two scenes' result files from a validation run (tests/data/merge/).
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

#define A "tests/data/merge/param-edges.json"
#define B "tests/data/merge/param-seams.json"

static int run(const char *args)
{
    const char *r = getenv("RAYLAB");
    char cmd[4096];
    const char *d = test_tmpdir();
    snprintf(cmd, sizeof cmd, "mkdir -p %s/one %s/merged %s/twice && %s compare %s > /dev/null 2> %s/err", d, d, d,
             r ? r : "build/raylab", args, d);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int same_file(const char *a, const char *b)
{
    char cmd[1300];
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", a, b);
    return system(cmd) == 0;
}

static void test_merge_order_free(void **state)
{
    (void)state;
    const char *d = test_tmpdir();
    char args[1024], x[600], y[600];
    snprintf(args, sizeof args, "--report %s/one %s %s", d, A, B);
    int r1 = run(args);
    snprintf(args, sizeof args, "--report %s/merged --merge %s %s", d, B, A);
    int r2 = run(args);
    assert_true(r1 == 0 || r1 == 1);
    assert_int_equal(r1, r2);
    const char *files[] = {"results.json", "summary.md", "index.html"};
    for (int i = 0; i < 3; i++) {
        snprintf(x, sizeof x, "%s/one/%s", d, files[i]);
        snprintf(y, sizeof y, "%s/merged/%s", d, files[i]);
        assert_true(same_file(x, y));
    }
}

static void test_merge_refuses_twice(void **state)
{
    (void)state;
    char args[1024], err[600];
    snprintf(args, sizeof args, "--report %s/twice --merge %s %s %s", test_tmpdir(), A, B, A);
    assert_int_equal(run(args), 2);
    snprintf(err, sizeof err, "grep -q 'in two shards' %s/err", test_tmpdir());
    assert_int_equal(system(err), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merge_order_free),
        cmocka_unit_test(test_merge_refuses_twice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
