/* util_tmp.c: a test's scratch directory (tests/util.h). */
#include <stdio.h>
#include <stdlib.h>

#include "util.h"

static char tmpdir[] = "/tmp/raylab-test-XXXXXX";
static int made;

/* Removed at exit, so a failing test leaves nothing behind either. */
static void remove_tmpdir(void)
{
    if (test_rmtree(tmpdir) != 0)
        fprintf(stderr, "could not remove %s\n", tmpdir);
}

const char *test_tmpdir(void)
{
    if (!made) {
        if (!mkdtemp(tmpdir)) {
            perror("mkdtemp");
            abort();
        }
        made = 1;
        atexit(remove_tmpdir);
    }
    return tmpdir;
}

int test_rmtree(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd);
}
