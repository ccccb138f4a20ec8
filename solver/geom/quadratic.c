/* Roots of a t^2 + 2 b t + c = 0, the book's form (1.3, d = b^2 - a c).
 *
 * The discriminant is computed with Kahan's fma trick, so it is accurate
 * even when b^2 and a c nearly cancel; the roots use the cancellation-free
 * pair q = -(b + sgn(b) sqrt(d)), t = q / a and t = c / q.  Error bounds are
 * first order: the residual error of h(t) = a t^2 + 2 b t + c at the root
 * divided by |h'(t)| = 2 sqrt(d), or sqrt(ed / a^2) at a double root.
 */
#include <float.h>
#include <math.h>

#include "geom_impl.h"
#include "rl_quadric.h"

#define U (DBL_EPSILON / 2)

static double kahan_disc(double a, double b, double c)
{
    double w = a * c;
    double e = fma(-a, c, w);   /* exact: w - a c */
    double f = fma(b, b, -w);
    return f + e;
}

int rl_quadratic_solve(double a, double b, double c, double ea, double eb, double ec,
                       double t[2], double err[2], bool *tangent)
{
    if (tangent)
        *tangent = false;
    if (!isfinite(a) || !isfinite(b) || !isfinite(c))
        return 0;
    /* The line lies in the surface (within rounding): every point solves,
     * none is an isolated crossing.  Reported as no root. */
    if (fabs(a) <= ea && fabs(b) <= eb && fabs(c) <= ec)
        return 0;
    if (a == 0 || fabs(a) <= ea) {
        /* Linear: 2 b t + c = 0.  A tiny a with a huge root far away is
         * dropped with it: its far root is beyond any scene at these
         * magnitudes, the near root c / q is kept. */
        if (a != 0 && b != 0) {
            double d = kahan_disc(a, b, c);
            if (d > 0) {
                double q = -(b + copysign(sqrt(d), b));
                t[0] = c / q;
                err[0] = (ec + 2 * eb * fabs(t[0]) + ea * t[0] * t[0]) / (2 * sqrt(d)) + 4 * U * fabs(t[0]);
                return 1;
            }
        }
        if (b == 0)
            return 0;
        t[0] = -c / (2 * b);
        err[0] = (ec + 2 * eb * fabs(t[0])) / fabs(2 * b) + 2 * U * fabs(t[0]);
        return 1;
    }
    double d = kahan_disc(a, b, c);
    /* Error of d from the coefficient errors plus its own rounding. */
    double ed = 2 * fabs(b) * eb + fabs(a) * ec + fabs(c) * ea + 4 * U * (b * b + fabs(a * c));
    if (d < 0 && -d > ed)
        return 0;
    if (d <= ed) {
        /* Tangent within error: one double root. */
        t[0] = -b / a;
        err[0] = sqrt((d > 0 ? d : 0) + ed) / fabs(a) + 2 * U * fabs(t[0]);
        if (tangent)
            *tangent = true;
        return 1;
    }
    double sd = sqrt(d);
    double q = -(b + copysign(sd, b));
    rl_store_sorted(t, q / a, c / q);
    for (int i = 0; i < 2; i++)
        err[i] = (ec + 2 * eb * fabs(t[i]) + ea * t[i] * t[i]) / (2 * sd) + 4 * U * fabs(t[i]);
    return 2;
}
