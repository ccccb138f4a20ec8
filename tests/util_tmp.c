/* util_tmp.c: a test's scratch directory (tests/util.h). */
#include <stdio.h>
#include <stdlib.h>

#include "util.h"

int test_rmtree(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd);
}
