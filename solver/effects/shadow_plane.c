/* Shadows of points and segments on a plane (SPEC 5.1: 1.144, 1.145 and
 * Table 1.5 with errata 5, t >= 0). */
#include <math.h>
#include <string.h>

#include "effect_impl.h"

static rl_vec3 light_dir(rl_fx_source light, rl_vec3 q)
{
    return light.far ? rl_v3_scale(light.pos, -1) : rl_v3_sub(q, light.pos);
}

rl_tq_class rl_shadow_point(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 q, rl_fx_shadow *out)
{
    rl_vec3 V = light_dir(light, q);
    double v = rl_v3_dot(V, pl->N), num = rl_v3_dot(rl_v3_sub(pl->p0, q), pl->N);
    double t = v != 0 ? num / v : INFINITY;
    out->v = v;
    out->t = 0;
    out->p = q;
    /* A tiny v from rounding (q on the plane through the light) gives a huge
     * but finite t; only a non-finite one is treated as parallel. */
    if (v == 0 || !isfinite(t)) {
        out->v = 0;
        return out->cls = RL_TQ_PARALLEL;
    }
    if (num == 0)
        return out->cls = RL_TQ_ON_PLANE;
    out->t = t;
    out->p = rl_v3_madd(q, V, t);
    if (t > 0)
        return out->cls = RL_TQ_REAL;
    /* For a far light the light plane is at infinity: nothing lies beyond it. */
    return out->cls = (light.far || t >= -1) ? RL_TQ_BEHIND : RL_TQ_BEYOND;
}

bool rl_shadow_side_visible(const rl_fx_plane *pl, rl_fx_source light, rl_fx_source obs)
{
    double v_p0 = rl_v3_dot(light_dir(light, pl->p0), pl->N);
    rl_vec3 S_p0 = obs.far ? obs.pos : rl_v3_sub(obs.pos, pl->p0);
    return v_p0 * rl_v3_dot(S_p0, pl->N) < 0;
}

bool rl_shadow_point_visible(const rl_fx_plane *pl, rl_fx_source light, rl_fx_source obs, const rl_fx_shadow *sh)
{
    return rl_tq_real(sh->cls) && rl_shadow_side_visible(pl, light, obs);
}

bool fx_crossing(rl_vec3 p0, rl_vec3 N, rl_vec3 a, rl_vec3 b, rl_vec3 *d)
{
    rl_vec3 ab = rl_v3_sub(b, a);
    double den = rl_v3_dot(ab, N), s = den != 0 ? rl_v3_dot(rl_v3_sub(p0, a), N) / den : INFINITY;
    if (!isfinite(s))
        return false;
    *d = rl_v3_madd(a, ab, s);
    return true;
}

rl_fragment fx_recipe(const char *r, const rl_vec3 pts[4])
{
    rl_fragment f = {RL_FRAG_NONE, {0, 0, 0}, {0, 0, 0}};
    if (!r[0])
        return f;
    rl_vec3 P = pts[r[1] - 'A'], Q = pts[r[2] - 'A'];
    f.a = P;
    if (r[0] == 'S') {
        f.kind = RL_FRAG_SEGMENT, f.b = Q;
        return f;
    }
    f.b = r[0] == 'R' ? rl_v3_sub(Q, P) : rl_v3_sub(P, Q);
    f.kind = rl_v3_len2(f.b) > 0 ? RL_FRAG_RAY : RL_FRAG_SEGMENT;
    if (f.kind == RL_FRAG_SEGMENT)
        f.b = P;
    return f;
}

/* Table 1.5, rows a, columns b, in rl_tq_class order with ON_PLANE counted
 * as t >= 0.  Letters: A = a', B = b', C = c' (midpoint), D = d. */
static const char *const real_table[4][4] = {
    {"", "", "MDB", "RBC"},
    {"", "", "MDB", "MBA"},
    {"MDA", "MDA", "", "SDB"},
    {"RAC", "MAB", "SAD", "SAB"},
};

/* The rest of the line image of ab: the parts behind the plane (their
 * projection, not a shadow) and beyond the light (the imaginary shadow),
 * derived by following q' along the edge through d and through infinity
 * where the edge crosses the plane of the light.  Two recipes at most. */
static const char *const imag_table[4][4][2] = {
    {{"", ""}, {"RBC", ""}, {"SDB", ""}, {"", ""}},
    {{"RAC", ""}, {"SAB", ""}, {"SDB", "MAB"}, {"MAB", ""}},
    {{"SAD", ""}, {"SAD", "MBA"}, {"SAB", ""}, {"SAD", ""}},
    {{"", ""}, {"MBA", ""}, {"SDB", ""}, {"", ""}},
};

static int column(rl_tq_class c)
{
    return c == RL_TQ_ON_PLANE ? 3 : c == RL_TQ_REAL ? 3 : (int)c;
}

/* Classify both ends and fill the recipe points; false when a needed point
 * does not exist (degenerate input). */
static bool segment_points(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, const char *r0,
                           const char *r1, rl_vec3 pts[4])
{
    char need[16];
    memcpy(need, r0, strlen(r0) + 1);
    strncat(need, r1, sizeof need - strlen(need) - 1);
    rl_fx_shadow sa, sb, sc = {RL_TQ_PARALLEL, 0, 0, a};
    rl_shadow_point(pl, light, a, &sa);
    rl_shadow_point(pl, light, b, &sb);
    pts[0] = sa.p, pts[1] = sb.p;
    pts[2] = pts[3] = a;
    if (strchr(need, 'C') && rl_shadow_point(pl, light, rl_v3_scale(rl_v3_add(a, b), 0.5), &sc) == RL_TQ_PARALLEL)
        return false;
    pts[2] = sc.p;
    return !strchr(need, 'D') || fx_crossing(pl->p0, pl->N, a, b, &pts[3]);
}

static void classes(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, int *ra, int *cb)
{
    rl_fx_shadow s;
    *ra = column(rl_shadow_point(pl, light, a, &s));
    *cb = column(rl_shadow_point(pl, light, b, &s));
}

rl_frag_kind rl_shadow_segment(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, rl_fragment *out)
{
    int ra, cb;
    classes(pl, light, a, b, &ra, &cb);
    const char *r = real_table[ra][cb];
    rl_vec3 pts[4];
    out->kind = RL_FRAG_NONE;
    if (!r[0] || !segment_points(pl, light, a, b, r, "", pts))
        return RL_FRAG_NONE;
    *out = fx_recipe(r, pts);
    return out->kind;
}

int rl_shadow_segment_imag(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, rl_fragment out[2])
{
    int ra, cb;
    classes(pl, light, a, b, &ra, &cb);
    const char *const *r = imag_table[ra][cb];
    rl_vec3 pts[4];
    if (!r[0][0] || !segment_points(pl, light, a, b, r[0], r[1], pts))
        return 0;
    int n = 0;
    for (int k = 0; k < 2 && r[k][0]; k++)
        out[n++] = fx_recipe(r[k], pts);
    return n;
}
