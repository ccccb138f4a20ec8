/* rl_method.h: the solution methods a scene or the command line can name,
 * and which surfaces each solves: the one list of method names.
 *
 *   rl_methods[]             every method, NULL-terminated, in the order the
 *                            help texts list them
 *   rl_method_find(name)     the method of that name, or NULL
 *   rl_method_default()      interval: the guaranteed one, for every family
 *   rl_method_solves(m, f)   whether m has a solver for family f
 *   rl_method_names(buf, n)  "march, bisect, interval, newton, gradient"
 *
 * A method is a pair of implementations: one for h(t) = f(q + V t) = 0
 * along the ray (implicit and explicit surfaces, rl_root.h) and one for
 * q + V t = p(u, v) (parametric surfaces, rl_param.h); a method has one or
 * both.  A surface kind names the family it needs (rl_surface_type.family):
 * a method is checked against it when the scene is read, so no solver ever
 * meets a method it cannot run.
 */
#ifndef RL_METHOD_H
#define RL_METHOD_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_param.h"
#include "rl_root.h"

typedef enum rl_family {
    RL_FAMILY_CLOSED,   /* closed form: no method applies */
    RL_FAMILY_ROOT,     /* h(t) = 0 along the ray */
    RL_FAMILY_PARAM     /* q + V t = p(u, v) */
} rl_family;

typedef struct rl_method {
    const char *name;
    const rl_root_method *root;    /* NULL: does not solve h(t) = 0 */
    const rl_param_method *param;  /* NULL: does not solve p(u, v) */
} rl_method;

extern const rl_method *const rl_methods[];

const rl_method *rl_method_find(const char *name);
const rl_method *rl_method_default(void);
bool rl_method_solves(const rl_method *m, rl_family f);
/* The names, comma separated, into buf (truncated to n); returns buf. */
const char *rl_method_names(char *buf, size_t n);
/* "march, bisect or interval": the names that solve family f. */
const char *rl_method_names_for(rl_family f, char *buf, size_t n);

#endif
