/* root_impl.h: private to the root finders (root*.c).
 *
 * march and bisect share the scan for sign-change brackets and differ only
 * in how a bracket is refined, so the scan lives in root.c and takes the
 * refinement as a callback.
 */
#ifndef RL_ROOT_IMPL_H
#define RL_ROOT_IMPL_H

#include "rl_root.h"

/* Refine the bracket [a, b] with h(a) = ha, h(b) = hb of opposite signs into
 * *out; count evaluations and divisions in *st (never NULL here). */
typedef void (*rl_root_refine_fn)(const rl_root_fn *fn, double a, double b, double ha, double hb,
                                  const rl_root_opts *o, rl_root *out, rl_root_stats *st);

int rl_root_scan(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                 rl_root_refine_fn refine, rl_root *roots, int max, rl_root_stats *stats);

/* Options with the defaults of rl_root.h filled in. */
rl_root_opts rl_root_opts_resolve(const rl_root_opts *opts, double t0, double t1);

#endif
