/* Quadrics in closed form (SPEC section 1): a t^2 + 2 b t + c = 0 along the
 * line, both roots with their error bounds; the tangent root is a hit. */
#include "rl_quadric.h"
#include "rl_trace.h"

static int quadric_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts;
    double t[2], err[2];
    bool tangent;
    int n = rl_quadric_roots(&o->quad, r, t, err, &tangent);
    if (st)
        st->evals++;
    if (n > max)
        n = max;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = rl_v3_at(r.q, r.v, t[i]);
        rl_hit_fill(&hits[i], o, r, t[i], err[i], rl_quadric_grad(&o->quad, p));
        if (tangent)
            hits[i].flags |= RL_HIT_TANGENT;
    }
    return n;
}

const rl_surface_type rl_surf_quadric = {"quadric", quadric_hits};
