#include <assert.h>
#include "rl_optics.h"

rl_vec3 rl_reflect(rl_vec3 V, rl_vec3 N)
{
    rl_vec3 n = rl_v3_norm(N);
    return rl_v3_madd(V, n, -2 * rl_v3_dot(V, n));
}

double rl_refract_disc(rl_vec3 V, rl_vec3 N, double n)
{
    rl_vec3 u = rl_v3_norm(N);
    return rl_v3_len2(V) - n * n * rl_v3_len2(rl_v3_cross(V, u));
}

bool rl_refract(rl_vec3 V, rl_vec3 N, double n, rl_vec3 *R)
{
    assert(R);
    rl_vec3 u = rl_v3_norm(N);
    double vn = rl_v3_dot(V, u);
    double disc = rl_v3_len2(V) - n * n * rl_v3_len2(rl_v3_cross(V, u));
    if (!(disc > 0))
        return false;
    double s = vn < 0 ? -1.0 : 1.0;
    *R = rl_v3_madd(rl_v3_scale(V, n * n), u, n * (s * sqrt(disc) - n * vn));
    return true;
}
