/* Mirror and refraction on an implicit receiver f(p) = 0 (rl_effect_curved.h):
 * Newton on the four unknowns [p lambda] with the equations f(p) = 0 and
 * the three of the effect's residual (1.146b or 1.151b, N = grad f), from
 * one start per kept leaf of rl_fx_icells_make, projected onto f = 0.
 *
 * The f row of the Jacobian is exact (grad f); the effect's rows are
 * forward differences, as on the parametric path (they hold the unit
 * normal, whose derivative needs f's second derivatives), and the final
 * residual test, not the Jacobian, decides what is kept.  The f row is
 * divided by |grad f| at the start so both blocks are distances. */
#include <math.h>
#include <string.h>

#include "curved_impl.h"

#define POLISH 4
#define PROJECT_STEPS 8

typedef struct irun {
    const rl_fx_isurf *is;
    const fx_problem *pb;
    double tol, gscale, size;
    int max_iter;
} irun;

/* E(y) = [f / gscale, F], the solution fields and the unscaled norm
 * (f / |grad f| and F) in *fn; false where undefined. */
static bool ieval(const irun *r, const double y[4], double E[4], rl_fx_csol *sol, double *fn)
{
    rl_vec3 p = rl_v3(y[0], y[1], y[2]), g;
    double f, x[3] = {0, 0, y[3]};
    if (!r->is->eval(r->is->ctx, p, &f, &g) || rl_v3_len2(g) == 0 || !r->pb->residual(r->pb->data, x, p, g, E + 1))
        return false;
    E[0] = f / r->gscale;
    double d = f / rl_v3_len(g), n = sqrt(d * d + E[1] * E[1] + E[2] * E[2] + E[3] * E[3]);
    if (!isfinite(n))
        return false;
    if (fn)
        *fn = n;
    memset(sol, 0, sizeof *sol);
    sol->lambda = y[3], sol->p = p, sol->N = g;
    sol->residual = n / (1 + rl_v3_len(p) + rl_v3_len(r->pb->q));
    sol->real = y[3] >= 0;
    return true;
}

/* A x = b for 4 x 4 A (row-major) by elimination with partial pivoting;
 * false when a pivot vanishes. */
static bool solve4(double A[16], double b[4], double x[4])
{
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(A[4 * i + c]) > fabs(A[4 * piv + c]))
                piv = i;
        if (!(fabs(A[4 * piv + c]) > 0))
            return false;
        for (int j = 0; j < 4; j++) {
            double t = A[4 * c + j];
            A[4 * c + j] = A[4 * piv + j], A[4 * piv + j] = t;
        }
        double t = b[c];
        b[c] = b[piv], b[piv] = t;
        for (int i = c + 1; i < 4; i++) {
            double m = A[4 * i + c] / A[4 * c + c];
            for (int j = c; j < 4; j++)
                A[4 * i + j] -= m * A[4 * c + j];
            b[i] -= m * b[c];
        }
    }
    for (int i = 3; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < 4; j++)
            s -= A[4 * i + j] * x[j];
        x[i] = s / A[4 * i + i];
    }
    return true;
}

static bool jacobian(const irun *r, const double y[4], const double E0[4], double J[16])
{
    for (int j = 0; j < 4; j++) {
        double yp[4], Ep[4], h = 1e-7 * (j < 3 ? fmax(1, r->size) : fmax(1, fabs(y[3])));
        rl_fx_csol t;
        memcpy(yp, y, sizeof yp);
        yp[j] += h;
        if (!ieval(r, yp, Ep, &t, NULL))
            return false;
        for (int i = 0; i < 4; i++)
            J[4 * i + j] = (Ep[i] - E0[i]) / h;
    }
    return true;
}

/* One damped Newton step: halve it until the residual falls. */
static bool istep(const irun *r, double y[4], double E[4], rl_fx_csol *sol, double *fn)
{
    double J[16], dy[4], b[4] = {-E[0], -E[1], -E[2], -E[3]};
    if (!jacobian(r, y, E, J) || !solve4(J, b, dy))
        return false;
    for (double a = 1; a > 1e-3; a /= 2) {
        double z[4], G[4], g;
        rl_fx_csol t;
        for (int i = 0; i < 4; i++)
            z[i] = y[i] + a * dy[i];
        if (ieval(r, z, G, &t, &g) && g < *fn) {
            memcpy(y, z, sizeof z), memcpy(E, G, sizeof G);
            *sol = t, *fn = g;
            return true;
        }
    }
    return false;
}

/* Inside the box, widened by `slack` of its diagonal. */
static bool in_box(const irun *r, rl_vec3 p, double slack)
{
    double m = slack * r->size;
    return p.x >= r->is->lo.x - m && p.x <= r->is->hi.x + m && p.y >= r->is->lo.y - m && p.y <= r->is->hi.y + m &&
           p.z >= r->is->lo.z - m && p.z <= r->is->hi.z + m;
}

static bool inewton(const irun *r, double y[4], rl_fx_csol *sol)
{
    double E[4], fn;
    if (!ieval(r, y, E, sol, &fn))
        return false;
    for (int it = 0; it < r->max_iter && sol->residual > r->tol; it++)
        if (!istep(r, y, E, sol, &fn) || !in_box(r, sol->p, 0.25))
            return false;
    for (int it = 0; it < POLISH && sol->residual <= r->tol && fn > 0; it++)
        if (!istep(r, y, E, sol, &fn))
            break;
    return sol->residual <= r->tol && in_box(r, sol->p, 1e-12) &&
           (!r->is->inside || r->is->inside(r->is->ctx, sol->p));
}

/* The start in a leaf: its centre moved onto f = 0 by the first-order
 * step along grad f, and lambda by the problem's rule there. */
static bool istart(const irun *r, const rl_interval *b, double y[4], double *gs)
{
    rl_vec3 p = rl_v3(rl_iv_mid(b[0]), rl_iv_mid(b[1]), rl_iv_mid(b[2])), g;
    double f;
    for (int k = 0; k < PROJECT_STEPS; k++) {
        if (!r->is->eval(r->is->ctx, p, &f, &g) || rl_v3_len2(g) == 0)
            return false;
        p = rl_v3_madd(p, g, -f / rl_v3_len2(g));
    }
    if (!r->is->eval(r->is->ctx, p, &f, &g) || rl_v3_len2(g) == 0)
        return false;
    y[0] = p.x, y[1] = p.y, y[2] = p.z, y[3] = r->pb->start(r->pb->data, p, g);
    *gs = rl_v3_len(g);
    return isfinite(y[3]);
}

static bool same(const rl_fx_csol *a, const rl_fx_csol *b)
{
    double scale = 1 + rl_v3_len(a->p);
    return rl_v3_len(rl_v3_sub(a->p, b->p)) <= 1e-9 * scale &&
           fabs(a->lambda - b->lambda) <= 1e-9 * (1 + fabs(a->lambda));
}

int fx_solve_implicit(const rl_fx_isurf *is, const fx_problem *pb, const rl_fx_cells *cells, const rl_fx_copts *o,
                      rl_fx_csol *out, int max)
{
    irun r = {is, pb, o && o->tol > 0 ? o->tol : 1e-12, 1, rl_v3_len(rl_v3_sub(is->hi, is->lo)),
              o && o->max_iter > 0 ? o->max_iter : 60};
    int n = 0;
    for (int k = 0; cells && k < cells->nu * cells->nv; k++) {
        double y[4];
        rl_fx_csol sol;
        if (fx_cell_excluded(cells, k, pb->kind, pb->src, pb->n, pb->q) || !istart(&r, cells->p[k], y, &r.gscale) ||
            !inewton(&r, y, &sol))
            continue;
        int dup = -1;
        for (int j = 0; j < n && dup < 0; j++)
            dup = same(&out[j], &sol) ? j : -1;
        if (dup >= 0) {
            if (sol.residual < out[dup].residual)
                out[dup] = sol;
            continue;
        }
        if (n == max)
            return -1;
        out[n++] = sol;
    }
    return n;
}
