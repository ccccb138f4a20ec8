/* compare_merge.c: results in scene order, one result per scene when
 * shards are merged (contract in compare_merge.h).  Shards are cut from
 * the sorted scene list (tests/validate.sh SHARD=i/N) and merged in any
 * order, so sorting here is what makes the merged report the unsharded
 * one. */
#include "compare_merge.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int by_scene(const void *a, const void *b)
{
    return strcmp(((const rl_cmp_result *)a)->scene, ((const rl_cmp_result *)b)->scene);
}

bool cli_results_order(rl_cmp_result *all, int n, bool merge)
{
    if (n > 1)
        qsort(all, (size_t)n, sizeof *all, by_scene);
    bool ok = true;
    for (int i = 1; merge && i < n; i++)
        if (!strcmp(all[i].scene, all[i - 1].scene)) {
            fprintf(stderr, "raylab compare: --merge: %s is in two shards' results\n", all[i].scene);
            ok = false;
        }
    return ok;
}
