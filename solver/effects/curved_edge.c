/* An edge as points and the places where its image count changes (SPEC 5:
 * fragments break where neighbouring points have different numbers of
 * images; the ends of a fragment are located by bisection on the edge
 * parameter, not left at the sampling step). */
#include <math.h>

#include "rl_effect_curved.h"

int rl_fx_query_point(const rl_fx_query *qr, rl_vec3 q, rl_fx_csol *out, int max)
{
    if (qr->isurf && qr->kind == RL_FX_CMIRROR)
        return rl_fx_mirror_implicit(qr->isurf, qr->src, q, qr->opts.cells, &qr->opts, out, max);
    if (qr->isurf && qr->kind == RL_FX_CREFRACT)
        return rl_fx_refract_implicit(qr->isurf, qr->n, qr->src, q, qr->opts.cells, &qr->opts, out, max);
    switch (qr->kind) {
    case RL_FX_CMIRROR: return rl_fx_mirror_curved(qr->surf, qr->src, q, &qr->opts, out, max);
    case RL_FX_CREFRACT: return rl_fx_refract_curved(qr->surf, qr->n, qr->src, q, &qr->opts, out, max);
    case RL_FX_CSHADOW: return rl_fx_shadow_curved(qr->surf, qr->src, q, &qr->opts, out, max);
    }
    return 0;
}

/* Real images at a + (b - a) s; -1 on overflow.  For a shadow only the
 * first hit in front of the point casts it, so the count is 0 or 1. */
static int real_count(const rl_fx_query *qr, rl_vec3 a, rl_vec3 b, double s)
{
    rl_fx_csol sol[RL_FX_MAX_CSOL];
    int n = rl_fx_query_point(qr, rl_v3_madd(a, rl_v3_sub(b, a), s), sol, RL_FX_MAX_CSOL), k = 0;
    for (int i = 0; i < n; i++)
        k += sol[i].real;
    return n < 0 ? -1 : qr->kind == RL_FX_CSHADOW ? k > 0 : k;
}

bool rl_fx_bisect(rl_fx_count_fn count, void *ctx, double stol, rl_fx_break *br)
{
    while (br->s1 - br->s0 > stol) {
        double m = 0.5 * (br->s0 + br->s1);
        int c = count(ctx, m);
        if (c < 0)
            return false;
        if (c != br->before)
            br->s1 = m, br->after = c;
        else
            br->s0 = m;
    }
    return true;
}

typedef struct edge_ctx {
    const rl_fx_query *qr;
    rl_vec3 a, b;
} edge_ctx;

static int edge_count(void *ctx, double s)
{
    const edge_ctx *e = ctx;
    return real_count(e->qr, e->a, e->b, s);
}

int rl_fx_edge_breaks(const rl_fx_query *qr, rl_vec3 a, rl_vec3 b, int npts, double stol, rl_fx_break *out,
                      int max)
{
    if (npts < 2)
        return 0;
    stol = stol > 0 ? stol : 1e-9;
    int n = 0, prev = real_count(qr, a, b, 0);
    for (int j = 1; j < npts && prev >= 0; j++) {
        double s0 = (double)(j - 1) / (npts - 1), s1 = (double)j / (npts - 1);
        int c = real_count(qr, a, b, s1);
        if (c < 0)
            return -1;
        if (c != prev) {
            if (n == max)
                return -1;
            out[n] = (rl_fx_break){s0, s1, prev, c};
            edge_ctx ec = {qr, a, b};
            if (!rl_fx_bisect(edge_count, &ec, stol, &out[n]))
                return -1;
            n++;
        }
        prev = c;
    }
    return prev < 0 ? -1 : n;
}
