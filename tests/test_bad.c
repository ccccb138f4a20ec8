/* test_bad.c: the hostile-input catalogue, tests/bad/, through the real
 * binary named by $RAYLAB (tests/run.sh sets it; default build/raylab).
 *
 * Each NAME.rl is a scene that must be refused: `raylab check NAME.rl`
 * exits 2 (not a crash, not a signal), writes nothing on stdout, and its
 * first line on stderr is exactly NAME.expect (`file:line:col: message`);
 * `raylab povgen -o`, `raylab effect --svg` and `raylab render -o` on it
 * exit 2 and leave no output file behind.  Each NAME.rays is input for `raylab rays` on
 * scenes/example-1.9.rl: exit 2, the message of NAME.expect
 * (`<stdin>:line:col: message`), and one output line for every ray line
 * before the bad one (the run stops there).  A scene too large to keep in
 * the repository (more probe rays than the cap) is written here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[] = "/tmp/raylab-bad-XXXXXX";

static const char *raylab(void)
{
    const char *r = getenv("RAYLAB");
    return r ? r : "build/raylab";
}

/* The first line of a file, without its newline ("" when empty or absent). */
static void first_line(const char *path, char *buf, size_t n)
{
    buf[0] = 0;
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    if (!fgets(buf, (int)n, f))
        buf[0] = 0;
    buf[strcspn(buf, "\n")] = 0;
    fclose(f);
}

static long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    long n = 0;
    for (int c; f && (c = getc(f)) != EOF;)
        n += c == '\n';
    if (f)
        fclose(f);
    return n;
}

/* Run a shell command; the exit status, or -1 when it died by a signal. */
static int run(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static bool dir_is_empty(const char *path)
{
    DIR *d = opendir(path);
    bool empty = true;
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            empty = false;
    if (d)
        closedir(d);
    return d != NULL && empty;
}

/* `raylab ARGS` with stdout and stderr to files: the exit status, the first
 * line of stderr in got, the count of stdout lines in *lines. */
static int capture(const char *args, char *got, size_t n, long *lines)
{
    char cmd[2048], out[600], err[600];
    snprintf(out, sizeof out, "%s/stdout", dir);
    snprintf(err, sizeof err, "%s/stderr", dir);
    snprintf(cmd, sizeof cmd, "%s %s > %s 2> %s", raylab(), args, out, err);
    int rc = run(cmd);
    first_line(err, got, n);
    *lines = count_lines(out);
    return rc;
}

/* One scene: 0 when it is refused as its .expect says, else 1 (printed). */
static int bad_scene(const char *scene, const char *expect)
{
    char cmd[2048], want[1024], got[1024], files[600];
    snprintf(files, sizeof files, "%s/files", dir);
    first_line(expect, want, sizeof want);
    snprintf(cmd, sizeof cmd, "check '%s'", scene);
    long lines;
    int rc = capture(cmd, got, sizeof got, &lines);
    int bad = 0;
    if (rc != 2 || strcmp(got, want) || lines != 0) {
        printf("  %s: check exit %d, stderr \"%s\"\n    expected exit 2 and \"%s\"\n", scene, rc, got, want);
        bad = 1;
    }
    const char *writers[] = {"povgen '%s' --pass beauty -o %s/out.pov", "effect shadow '%s' --svg %s/out.svg",
                             "render '%s' --width 8 --height 6 -o %s/out.png"};
    for (int k = 0; k < 3; k++) {
        char sub[1200];
        snprintf(sub, sizeof sub, writers[k], scene, files);
        snprintf(cmd, sizeof cmd, "%s %s > /dev/null 2>&1", raylab(), sub);
        rc = run(cmd);
        if (rc != 2 || !dir_is_empty(files)) {
            printf("  %s: `raylab %s` exit %d%s\n", scene, sub, rc, dir_is_empty(files) ? "" : ", left a file");
            bad = 1;
            snprintf(cmd, sizeof cmd, "rm -f %s/*", files);
            run(cmd);
        }
    }
    return bad;
}

/* Ray lines (not blank, not a comment) before line `upto` of a file. */
static long rays_before(const char *path, long upto)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    long n = 0;
    for (long k = 1; f && k < upto && fgets(line, sizeof line, f); k++) {
        const char *p = line + strspn(line, " \t\r");
        n += *p && *p != '\n' && *p != '#';
    }
    if (f)
        fclose(f);
    return n;
}

static int bad_rays(const char *input, const char *expect)
{
    char cmd[2048], want[1024], got[1024];
    first_line(expect, want, sizeof want);
    snprintf(cmd, sizeof cmd, "rays scenes/example-1.9.rl < '%s'", input);
    long lines;
    int rc = capture(cmd, got, sizeof got, &lines);
    long line = strncmp(want, "<stdin>:", 8) ? 0 : strtol(want + 8, NULL, 10);
    long want_lines = rays_before(input, line);
    if (rc != 2 || strcmp(got, want) || line < 1 || lines != want_lines) {
        printf("  %s: rays exit %d, %ld lines out, stderr \"%s\"\n    expected exit 2, %ld lines, \"%s\"\n", input, rc,
               lines, got, want_lines, want);
        return 1;
    }
    return 0;
}

static int setup(void **state)
{
    (void)state;
    if (!mkdtemp(dir))
        return -1;
    char files[600];
    snprintf(files, sizeof files, "%s/files", dir);
    return mkdir(files, 0700);
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static void test_catalogue(void **state)
{
    (void)state;
    DIR *d = opendir("tests/bad");
    assert_non_null(d);
    int scenes = 0, inputs = 0, failed = 0;
    for (struct dirent *e; (e = readdir(d));) {
        size_t n = strlen(e->d_name);
        bool rl = n > 3 && !strcmp(e->d_name + n - 3, ".rl"), rays = n > 5 && !strcmp(e->d_name + n - 5, ".rays");
        if (!rl && !rays)
            continue;
        char path[600], expect[600];
        snprintf(path, sizeof path, "tests/bad/%s", e->d_name);
        snprintf(expect, sizeof expect, "tests/bad/%.*s.expect", (int)(n - (rl ? 3 : 5)), e->d_name);
        if (access(expect, R_OK) != 0) {
            printf("  %s: no %s\n", path, expect);
            failed++;
            continue;
        }
        failed += rl ? bad_scene(path, expect) : bad_rays(path, expect);
        scenes += rl;
        inputs += rays;
    }
    closedir(d);
    printf("  tests/bad: %d scenes, %d ray inputs, %d not refused as expected\n", scenes, inputs, failed);
    assert_int_equal(failed, 0);
    assert_true(scenes >= 60 && inputs >= 8);
}

/* More rays than RL_MAX_RAYS (100000): refused at the first one too many. */
static void test_too_many_probes(void **state)
{
    (void)state;
    char path[600], expect[700];
    snprintf(path, sizeof path, "%s/probes.rl", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("probes {\n", f);
    for (int i = 0; i <= 100000; i++)
        fputs("0 0 -5 0 0 1\n", f);
    fputs("}\n", f);
    fclose(f);
    snprintf(expect, sizeof expect, "%s/probes.expect", dir);
    f = fopen(expect, "w");
    assert_non_null(f);
    fprintf(f, "%s:100002:1: more than 100000 rays (named and probes) in one scene\n", path);
    fclose(f);
    assert_int_equal(bad_scene(path, expect), 0);
}

/* The command line meets the same work cap as the scene's `starts`. */
static void test_cli_starts_cap(void **state)
{
    (void)state;
    char got[1024];
    long lines;
    assert_int_equal(capture("rays scenes/example-1.8.rl --starts 10000x10000 < /dev/null", got, sizeof got, &lines), 2);
    assert_string_equal(got, "raylab: --starts 10000x10000: at most 10000 each and 1000000 in all (work per ray)");
    assert_int_equal(capture("rays scenes/example-1.8.rl --starts 1000x1000 < /dev/null", got, sizeof got, &lines), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_catalogue),
        cmocka_unit_test(test_too_many_probes),
        cmocka_unit_test(test_cli_starts_cap),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
