/* Projection onto a picture plane {o, e1, e2}: central from a near observer,
 * parallel along a far one (Example 1.12 projects onto the xy plane). */
#include <math.h>
#include <stddef.h>

#include "effect_impl.h"
#include "rl_linalg.h"

bool fx_picture_coords(const rl_fx_picture *pic, rl_vec3 x, bool is_point, rl_vec3 *uv)
{
    rl_vec3 n = rl_v3_cross(pic->e1, pic->e2), r = is_point ? rl_v3_sub(x, pic->o) : x;
    const double A[9] = {pic->e1.x, pic->e2.x, n.x, pic->e1.y, pic->e2.y, n.y, pic->e1.z, pic->e2.z, n.z};
    const double b[3] = {r.x, r.y, r.z};
    double c[3];
    if (rl_solve3(A, b, c, NULL) != RL_OK)
        return false;
    *uv = rl_v3(c[0], c[1], 0);
    return true;
}

/* The point where the line of sight through p meets the picture plane, and
 * its parameter along the line (> 0: p is in front of the observer). */
static bool sight(const rl_fx_picture *pic, rl_fx_source obs, rl_vec3 p, rl_vec3 *X)
{
    rl_vec3 n = rl_v3_cross(pic->e1, pic->e2);
    rl_vec3 from = obs.far ? p : obs.pos, dir = obs.far ? obs.pos : rl_v3_sub(p, obs.pos);
    double den = rl_v3_dot(dir, n);
    if (den == 0)
        return false;
    double u = rl_v3_dot(rl_v3_sub(pic->o, from), n) / den;
    if (!isfinite(u) || (!obs.far && !(u > 0)))
        return false;
    *X = rl_v3_madd(from, dir, u);
    return true;
}

bool rl_project_point(const rl_fx_picture *pic, rl_fx_source obs, rl_vec3 p, rl_vec3 *uv)
{
    rl_vec3 X;
    return sight(pic, obs, p, &X) && fx_picture_coords(pic, X, true, uv);
}

static rl_frag_kind point_or_ray(rl_vec3 start, rl_vec3 dir, rl_fragment *out)
{
    bool ray = rl_v3_len2(dir) > 0;
    out->kind = ray ? RL_FRAG_RAY : RL_FRAG_SEGMENT;
    out->a = start;
    out->b = ray ? dir : start;
    return out->kind;
}

/* A ray a + d s from a near observer.  Parallel to the picture plane it
 * stays a ray; otherwise its image runs towards the vanishing point
 * S + d u_v: reached (a segment) when the ray stays in front of the
 * observer (u_v > 0), else the ray crosses the observer's plane and its
 * visible part runs from a's image away from that point. */
static rl_frag_kind central_ray(const rl_fx_picture *pic, rl_vec3 S, rl_vec3 pa, rl_vec3 d, rl_fragment *out)
{
    rl_vec3 n = rl_v3_cross(pic->e1, pic->e2), dv, pv;
    double dn = rl_v3_dot(d, n);
    if (dn == 0)
        return fx_picture_coords(pic, d, false, &dv) ? point_or_ray(pa, dv, out) : RL_FRAG_NONE;
    double uv = rl_v3_dot(rl_v3_sub(pic->o, S), n) / dn;
    if (!fx_picture_coords(pic, rl_v3_madd(S, d, uv), true, &pv))
        return RL_FRAG_NONE;
    if (uv > 0) {
        out->kind = RL_FRAG_SEGMENT, out->a = pa, out->b = pv;
        return out->kind;
    }
    return point_or_ray(pa, rl_v3_sub(pa, pv), out);
}

rl_frag_kind rl_project_fragment(const rl_fx_picture *pic, rl_fx_source obs, const rl_fragment *in,
                                 rl_fragment *out)
{
    rl_vec3 pa, pb;
    out->kind = RL_FRAG_NONE;
    if (in->kind == RL_FRAG_NONE || !rl_project_point(pic, obs, in->a, &pa))
        return RL_FRAG_NONE;
    if (in->kind == RL_FRAG_SEGMENT) {
        if (!rl_project_point(pic, obs, in->b, &pb))
            return RL_FRAG_NONE;
        out->kind = RL_FRAG_SEGMENT, out->a = pa, out->b = pb;
        return out->kind;
    }
    if (!obs.far)
        return central_ray(pic, obs.pos, pa, in->b, out);
    /* Parallel projection maps directions linearly: d minus its part along S. */
    rl_vec3 n = rl_v3_cross(pic->e1, pic->e2), dv;
    double sn = rl_v3_dot(obs.pos, n);
    if (sn == 0)
        return RL_FRAG_NONE;
    rl_vec3 d = rl_v3_madd(in->b, obs.pos, -rl_v3_dot(in->b, n) / sn);
    return fx_picture_coords(pic, d, false, &dv) ? point_or_ray(pa, dv, out) : RL_FRAG_NONE;
}
