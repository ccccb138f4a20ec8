/* trace_impl.h: private to the tracer (trace*.c).
 *
 *   rl_trace_scaled(type, o, r, cfg, opts, hits, max, st)   type->line_hits
 *       on the ray with its direction rescaled by a power of two when its
 *       length is beyond 2^+-32 (t, tmin, dt, eps mapped exactly), then every
 *       result made safe: non-finite t or point -> RL_HIT_UNRESOLVED, zero or
 *       non-finite normal -> RL_HIT_NORMAL_UNDEFINED with N = n = 0.
 *   rl_trace_behind(type, o, r, tmin)   type->behind where rl_trace_scaled
 *       would pass the ray as it is, else false.
 */
#ifndef RL_TRACE_IMPL_H
#define RL_TRACE_IMPL_H

#include "rl_trace.h"

/* type->behind on the ray as rl_trace_scaled hands it to line_hits: in the
 * common case only (no rescaling, no moved origin); false otherwise. */
bool rl_trace_behind(const rl_surface_type *type, const rl_object *o, rl_ray r, double tmin);

int rl_trace_scaled(const rl_surface_type *type, const rl_object *o, rl_ray r, rl_solve_opts *cfg,
                    const rl_trace_opts *opts, rl_hit *hits, int max, rl_trace_stats *st);

#endif
