/* rl_check.h: evaluation of a scene's `expect` entries.
 *
 * An entry names a ray, a quantity (with an optional 1-based index), solver
 * options and the published value(s) with a tolerance (absolute, or
 * relative with `rel`).  Quantities (docs/scene-format.md has the table):
 *   a b c d       quadric line coefficients a t^2 + 2 b t + c, d = b^2 - a c
 *   t1 t2         the quadric's roots on the line
 *   root[k]       k-th root on the ray (t >= 0), bounds not applied
 *   root_u[k] root_v[k]   parametric coordinates of that root
 *   nroots        roots on the ray (t >= 0), bounds not applied
 *   t hit         first valid hit: t, point (with [k]: the k-th valid hit)
 *   nhits miss    count of valid hits; 1 if the ray misses, else 0
 *   normal unit_normal nlen   N (raw gradient / p_u x p_v), N^, |N|
 *   vdotn vcrossn disc        V o N^, |V x N^|, |V|^2 - n^2 |V x N^|^2
 *   reflect refract tir       M (1.140), R (1.142), 1 on total internal reflection
 *   u v residual              parametric coordinates, |f| or J at the hit
 *   steps divisions evals iters   solver counts of the first-hit query
 *   starts rejected   multi-start runs, and those rejected as local minima
 * `on OBJECT` restricts roots and hits to one object.
 *
 *   rl_check_eval(s, e, &r)   fills r; r.status is PASS, FAIL, XFAIL (an
 *       expected failure that fails), XPASS (an expected failure that
 *       passes: a failure of the check) or ERROR (quantity undefined here:
 *       r.message says why)
 *   rl_check_failed(r)        true for FAIL, XPASS and ERROR
 *   rl_check_has_evaluator(q) the quantity table has an entry for q
 */
#ifndef RL_CHECK_H
#define RL_CHECK_H

#include <stdbool.h>

#include "rl_scene.h"

typedef enum { RL_CHECK_PASS, RL_CHECK_FAIL, RL_CHECK_XFAIL, RL_CHECK_XPASS, RL_CHECK_ERROR } rl_check_status;

typedef struct rl_check_result {
    rl_check_status status;
    int nvalues;
    double value[3];
    double error;          /* max over components of |value - expected| (relative with rel) */
    char message[160];
} rl_check_result;

void rl_check_eval(const rl_scene *s, const rl_expect *e, rl_check_result *r);
bool rl_check_failed(const rl_check_result *r);
/* Whether quantity q has an evaluator (every one must: a test checks). */
bool rl_check_has_evaluator(rl_quantity q);
const char *rl_check_status_str(rl_check_status st);

#endif
