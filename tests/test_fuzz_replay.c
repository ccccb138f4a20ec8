/* test_fuzz_replay.c: every file of tests/fuzz/corpus/NAME fed to the fuzz
 * entry point fz_NAME (tests/fuzz/fuzz_targets.h), without libFuzzer, so
 * the normal and the sanitizer builds replay the seeds and every past
 * finding: a crash or a sanitizer report is the failure.  A corpus folder
 * that is missing or empty fails too (the replay would check nothing).
 * Run from the repository root (tests/run.sh does). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz/fuzz_targets.h"

typedef struct target {
    const char *name;
    int (*run)(const uint8_t *, size_t);
} target;

static const target targets[] = {
    {"scene", fz_scene}, {"expr", fz_expr}, {"rays", fz_rays}, {"probes", fz_probes}, {"effect", fz_effect},
};

/* The whole file; NULL when it cannot be read. */
static uint8_t *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, len = 0;
    uint8_t *b = malloc(cap);
    for (size_t got; b && (got = fread(b + len, 1, cap - len, f)) > 0;) {
        len += got;
        if (len == cap) {
            uint8_t *nb = realloc(b, cap *= 2);
            if (!nb)
                free(b);
            b = nb;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(b);
        return NULL;
    }
    *n = len;
    return b;
}

/* Inputs replayed from one folder, or -1 when it is missing or unreadable. */
static int replay(const target *t)
{
    char dir[256];
    snprintf(dir, sizeof dir, "tests/fuzz/corpus/%s", t->name);
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int count = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        char path[600];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        size_t n = 0;
        uint8_t *b = slurp(path, &n);
        if (!b) {
            fprintf(stderr, "fuzz replay: cannot read %s\n", path);
            count = -1;
            break;
        }
        t->run(b, n);
        free(b);
        count++;
    }
    closedir(d);
    return count;
}

int main(void)
{
    int bad = 0, total = 0;
    for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++) {
        int n = replay(&targets[i]);
        if (n <= 0) {
            fprintf(stderr, "fuzz replay: tests/fuzz/corpus/%s is %s\n", targets[i].name,
                    n < 0 ? "missing or unreadable" : "empty");
            bad = 1;
        } else {
            printf("fuzz replay: %-6s %d inputs\n", targets[i].name, n);
            total += n;
        }
    }
    printf("fuzz replay: %d inputs, %s\n", total, bad ? "FAILED" : "all ran clean");
    return bad;
}
