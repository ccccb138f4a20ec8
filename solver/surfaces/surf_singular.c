/* surf_singular.c: normals where the gradient vanishes (contract in
 * surf_singular.h).
 *
 * Why a central difference of the exact gradient: at a root t* of
 * multiplicity 2 of h(t) = f(p + u t) with f = g^2, grad f(p +- u d) =
 * 2 g(p +- u d) grad g = +-2 (grad g o u) d grad g + O(d^2), so the
 * difference of the two gradients is 4 d (grad g o u) grad g with an O(d^3)
 * error (the even terms cancel): a second-order estimate of the direction.
 * For an odd multiplicity the two gradients agree in sign and their sum
 * carries the direction.  Only the signs of g at p -+ u d matter for the
 * direction (a rounding error in |g| does not turn it), so the step starts
 * small, above the hit's error (which decides the orientation) and the
 * precision of p, and doubles until two successive directions agree to
 * 1e-9.  Along a direction u tangent to g = 0 both vanish to this order, so
 * several directions are tried and must agree.
 */
#include "surf_singular.h"

#include <float.h>

static double max_abs(rl_vec3 a) { return fmax(fabs(a.x), fmax(fabs(a.y), fabs(a.z))); }

/* The dominant of the difference and the sum of the gradients at p -+ u d. */
static rl_vec3 probe(rl_grad_fn grad, const void *ctx, rl_vec3 p, rl_vec3 u, double d)
{
    rl_vec3 a = grad(ctx, rl_v3_madd(p, u, -d)), b = grad(ctx, rl_v3_madd(p, u, d));
    rl_vec3 diff = rl_v3_sub(a, b), sum = rl_v3_add(a, b);
    return rl_v3_norm_safe(max_abs(diff) >= max_abs(sum) ? diff : sum);
}

/* Settle the direction along u: the smallest step whose result agrees
 * with the next one's; zero when none. */
static rl_vec3 along(rl_grad_fn grad, const void *ctx, rl_vec3 p, rl_vec3 u, double d0)
{
    rl_vec3 prev = rl_v3(0, 0, 0);
    double d = d0;
    for (int k = 0; k < 64 && isfinite(d); k++, d *= 2) {
        rl_vec3 n = probe(grad, ctx, p, u, d);
        if (max_abs(prev) > 0 && max_abs(n) > 0 && rl_v3_len(rl_v3_sub(n, prev)) <= 1e-9)
            return prev;
        prev = n;
    }
    return rl_v3(0, 0, 0);
}

/* The ray's direction first (its result keeps the orientation), then the
 * axes: a normal exists only where every direction that gives one gives the
 * same line (the Hessian of g^2 is rank one); at a cone's apex they differ. */
rl_vec3 rl_singular_normal(rl_grad_fn grad, const void *ctx, rl_vec3 p, rl_vec3 dir, double scale)
{
    rl_vec3 zero = rl_v3(0, 0, 0), n = zero;
    double floor_d = 1024 * DBL_EPSILON * fmax(max_abs(p), DBL_MIN);
    double d0 = fmax(scale, floor_d);
    if (!isfinite(d0))
        return zero;
    const rl_vec3 dirs[4] = {rl_v3_norm_safe(dir), {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 4; k++) {
        rl_vec3 m = along(grad, ctx, p, dirs[k], d0);
        if (max_abs(m) == 0)
            continue;
        if (max_abs(n) == 0)
            n = m;
        else if (fabs(rl_v3_dot(n, m)) < 1 - 1e-6)
            return zero;
    }
    return n;
}
