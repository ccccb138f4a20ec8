/* raylab check SCENE...: every expect entry with its value, the published
 * value, the error and a verdict.  Exit 1 on FAIL, XPASS (an expected
 * failure that passes) or ERROR; 2 on a scene that does not load. */
#include <string.h>

#include "cli.h"
#include "rl_check.h"

static const char help[] =
    "usage: raylab check [--quiet] SCENE...\n"
    "Evaluates each scene's expect entries and prints one line per entry:\n"
    "  STATUS file:line RAY.QUANTITY value ... expected ... error E tol T [reason]\n"
    "STATUS is PASS, FAIL, XFAIL (expected to fail, and fails), XPASS (expected to\n"
    "fail, but passes: counts as a failure) or ERROR (quantity undefined).\n"
    "Exit 0 when all pass, 1 on any failure, 2 when a scene cannot be read.\n";

static void print_values(const double *v, int n)
{
    if (n == 1) {
        printf(" %.10g", v[0]);
        return;
    }
    printf(" [");
    for (int i = 0; i < n; i++)
        printf(i ? " %.10g" : "%.10g", v[i]);
    printf("]");
}

int rl_cmd_check(int argc, char **argv)
{
    bool quiet = false;
    int nscenes = 0;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            fputs(help, stdout);
            return CLI_EXIT_OK;
        }
        if (!strcmp(argv[i], "--quiet"))
            quiet = true;
        else if (argv[i][0] == '-') {
            fprintf(stderr, "raylab check: unknown option '%s'\n%s", argv[i], help);
            return CLI_EXIT_USAGE;
        } else
            nscenes++;
    }
    if (!nscenes) {
        fputs(help, stderr);
        return CLI_EXIT_USAGE;
    }
    int counts[5] = {0}, rc = CLI_EXIT_OK;
    for (int i = 1; i < argc; i++) {
        if (argv[i][0] == '-')
            continue;
        rl_scene *s;
        if (!cli_load_scene(argv[i], &s))
            return CLI_EXIT_USAGE;
        for (int k = 0; k < s->nexpects; k++) {
            const rl_expect *e = &s->expects[k];
            rl_check_result r;
            rl_check_eval(s, e, &r);
            counts[r.status]++;
            if (rl_check_failed(&r))
                rc = CLI_EXIT_FAIL;
            if (quiet && !rl_check_failed(&r))
                continue;
            printf("%-5s %s:%d %s.%s", rl_check_status_str(r.status), argv[i], e->line, e->ray, rl_quantity_name(e->quantity));
            if (e->index)
                printf("[%d]", e->index);
            if (r.nvalues) {
                printf(" value");
                print_values(r.value, r.nvalues);
            }
            printf(" expected");
            print_values(e->values, e->nvalues);
            if (r.nvalues)
                printf(" error %.3g tol %.3g%s", r.error, e->tol, e->rel ? " rel" : "");
            if (r.message[0])
                printf(" (%s)", r.message);
            if (e->xfail)
                printf(" [xfail: %s]", e->xfail);
            printf("\n");
        }
        rl_scene_free(s);
    }
    printf("check: %d passed, %d failed, %d xfail, %d xpass, %d error\n", counts[RL_CHECK_PASS],
           counts[RL_CHECK_FAIL], counts[RL_CHECK_XFAIL], counts[RL_CHECK_XPASS], counts[RL_CHECK_ERROR]);
    return rc;
}
