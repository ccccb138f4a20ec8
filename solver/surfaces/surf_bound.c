/* Certified derivative bounds on a grid of interval cells (surf_bound.h). */
#include "surf_bound.h"

static double cell_bound(rl_grad_box_fn *fn, const void *ctx, int nv, const rl_interval *b, int depth)
{
    double m = fn(ctx, b);
    if (isfinite(m) || depth <= 0)
        return m;
    double worst = 0;
    for (int c = 0; c < (1 << nv); c++) {
        rl_interval sb[3];
        for (int i = 0; i < nv; i++) {
            double mid = rl_iv_mid(b[i]);
            sb[i] = (c >> i) & 1 ? rl_iv(mid, b[i].hi) : rl_iv(b[i].lo, mid);
        }
        worst = fmax(worst, cell_bound(fn, ctx, nv, sb, depth - 1));
        if (!isfinite(worst))
            break;
    }
    return worst;
}

static rl_interval split_iv(double lo, double hi, int i, int n)
{
    double w = (hi - lo) / n;
    return rl_iv(lo + i * w, i + 1 == n ? hi : lo + (i + 1) * w);
}

bool rl_grad_bound_grid(rl_grad_box_fn *box_fn, const void *ctx, int nv, const double *lo, const double *hi, int n,
                        double *out)
{
    double g = 0;
    int cells = 1;
    for (int i = 0; i < nv; i++)
        cells *= n;
    /* cells in the order the original nested loops visited them: the last
     * variable fastest */
    for (int c = 0; c < cells; c++) {
        rl_interval b[3];
        for (int i = nv - 1, rest = c; i >= 0; i--, rest /= n)
            b[i] = split_iv(lo[i], hi[i], rest % n, n);
        g = fmax(g, cell_bound(box_fn, ctx, nv, b, 4));
    }
    if (!isfinite(g))
        return false;
    g = nextafter(g, INFINITY);
    *out = g > 0 ? g : 1e-3;
    return true;
}
