/* compare_merge.h: the order of validate's per-scene results, so a report
 * does not depend on how its results were split (cli/compare_merge.c).
 *
 *   cli_results_order(all, n, merge)   sorts the results by scene (bytes of
 *       the scene path, whatever the locale); with merge (the shards of a
 *       sharded validation joined), a scene found twice is an error: prints
 *       it and returns false.  Otherwise true.
 */
#ifndef COMPARE_MERGE_H
#define COMPARE_MERGE_H

#include <stdbool.h>

#include "rl_compare.h"

bool cli_results_order(rl_cmp_result *all, int n, bool merge);

#endif
