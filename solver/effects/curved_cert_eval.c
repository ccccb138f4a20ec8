/* The mirror and refraction residuals of curved_effects.c over a box of
 * (u, v, lambda), with their Jacobian, in interval forward mode
 * (curved_ivd.h): the enclosures Krawczyk's test in curved_cert.c takes.
 * The normal is the surface's normal field G (rl_fx_surface.normal_iv,
 * parallel to p_u x p_v); the residuals hold it only as N^ = G / |G|, and
 * are unchanged when G changes sign, so G's orientation does not matter. */
#include <math.h>

#include "curved_cert.h"
#include "curved_ivd.h"

static void lift(const rl_interval v[3], const rl_interval du[3], const rl_interval dv[3], int nd, ivd out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = (ivd){v[i], {du[i], dv[i], rl_iv_point(0)}, nd};
}

static bool finite_iv(rl_interval a)
{
    return isfinite(a.lo) && isfinite(a.hi);
}

static bool misses_zero(const ivd F[3])
{
    for (int i = 0; i < 3; i++)
        if (F[i].v.lo > 0 || F[i].v.hi < 0)
            return true;
    return false;
}

/* n^2 (p - q) - R - k N^ with k = sg sqrt(disc) - R o N^ */
static void refract_branch(const ivd p[3], const double q[3], const ivd R[3], const ivd nh[3], ivd rn, ivd s,
                           int sg, double n, ivd F[3])
{
    ivd k = ivd_sub(sg > 0 ? s : ivd_neg(s), rn);
    for (int i = 0; i < 3; i++)
        F[i] = ivd_sub(ivd_sub(ivd_scale(ivd_sub(p[i], ivd_c(q[i])), n * n), R[i]), ivd_mul(k, nh[i]));
}

/* The branch of sgn(R o N^) over the box.  Where the sign is undecided
 * each branch is evaluated on the whole box (a superset of where it
 * holds): a zero must be one of either, so a branch whose enclosure misses
 * 0 drops out (the other, smooth on the box, holds every zero there), and
 * the box holds none when both do.  The hull of two branches has no
 * Jacobian: not smooth.  (The hull alone would keep, for ever, the points
 * where the jump between the branches straddles 0.) */
static bool refract_F(const ivd p[3], const double q[3], const ivd R[3], const ivd nh[3], ivd rn, ivd s, double n,
                      ivd F[3], bool *smooth)
{
    ivd Fp[3], Fm[3];
    if (rn.v.lo > 0 || rn.v.hi < 0) {
        refract_branch(p, q, R, nh, rn, s, rn.v.lo > 0 ? 1 : -1, n, F);
        return true;
    }
    refract_branch(p, q, R, nh, rn, s, 1, n, Fp);
    refract_branch(p, q, R, nh, rn, s, -1, n, Fm);
    bool use_p = !misses_zero(Fp), use_m = !misses_zero(Fm);
    for (int i = 0; i < 3; i++)
        F[i] = use_p ? Fp[i] : Fm[i];
    if (use_p && use_m) {
        for (int i = 0; i < 3; i++)
            F[i].v = rl_iv_hull(Fp[i].v, Fm[i].v);
        *smooth = false;
    }
    return use_p || use_m;
}

void fx_cert_enclose(const rl_fx_query *qr, rl_interval u, rl_interval v, fx_cert_encl *e)
{
    qr->surf->eval_iv(qr->surf->ctx, u, v, e->P, e->Pu, e->Pv);
    qr->surf->normal_iv(qr->surf->ctx, u, v, e->G, e->Gu, e->Gv);
}

bool fx_cert_eval(const rl_fx_query *qr, rl_vec3 q, const fx_cert_encl *e, rl_interval L, rl_interval F[3],
                  rl_interval J[9], bool *smooth)
{
    int nd = J ? 3 : 0;
    ivd p[3], g[3], nh[3], Sp[3], R[3], lam = {L, {rl_iv_point(0), rl_iv_point(0), rl_iv_point(1)}, nd}, Fd[3];
    lift(e->P, e->Pu, e->Pv, nd, p);
    lift(e->G, e->Gu, e->Gv, nd, g);
    ivd g2 = ivd_dot(g, g), inv = ivd_recip(ivd_sqrt(g2));
    double qq[3] = {q.x, q.y, q.z}, S[3] = {qr->src.pos.x, qr->src.pos.y, qr->src.pos.z}, n = qr->n;
    for (int i = 0; i < 3; i++) {
        nh[i] = ivd_mul(g[i], inv);
        Sp[i] = qr->src.far ? ivd_c(S[i]) : ivd_sub(ivd_c(S[i]), p[i]);
        R[i] = ivd_mul(lam, Sp[i]);
    }
    ivd rn = ivd_dot(R, nh);
    *smooth = g2.v.lo > 0;
    if (qr->kind == RL_FX_CMIRROR) {
        for (int i = 0; i < 3; i++)
            Fd[i] = ivd_add(ivd_sub(ivd_sub(p[i], ivd_c(qq[i])), R[i]), ivd_mul(ivd_scale(rn, 2), nh[i]));
    } else {
        ivd RxN[3];
        ivd_cross(R, nh, RxN);
        ivd disc = ivd_sub(ivd_scale(ivd_dot(R, R), n * n), ivd_dot(RxN, RxN));
        if (disc.v.hi < 0)
            return false;   /* total internal reflection all over the box: no image */
        *smooth = *smooth && disc.v.lo > 0;
        if (!refract_F(p, qq, R, nh, rn, ivd_sqrt(disc), n, Fd, smooth))
            return false;   /* neither branch can vanish on the box */
    }
    for (int i = 0; i < 3; i++) {
        F[i] = Fd[i].v;
        for (int j = 0; J && j < 3; j++) {
            J[3 * i + j] = Fd[i].d[j];
            *smooth = *smooth && finite_iv(J[3 * i + j]);
        }
    }
    return true;
}

bool fx_cert_lambda(const rl_fx_query *qr, rl_vec3 q, const fx_cert_encl *e, int sign, rl_interval *lam)
{
    const rl_interval *P = e->P;
    rl_interval d2 = rl_iv_point(0), s2 = rl_iv_point(0);
    double qq[3] = {q.x, q.y, q.z}, S[3] = {qr->src.pos.x, qr->src.pos.y, qr->src.pos.z};
    for (int i = 0; i < 3; i++) {
        d2 = rl_iv_add(d2, rl_iv_sqr(rl_iv_sub(P[i], rl_iv_point(qq[i]))));
        s2 = rl_iv_add(s2, rl_iv_sqr(qr->src.far ? rl_iv_point(S[i]) : rl_iv_sub(rl_iv_point(S[i]), P[i])));
    }
    double n = qr->kind == RL_FX_CREFRACT ? qr->n : 1;
    rl_interval m = rl_iv_div(rl_iv_mul(rl_iv_point(n), rl_iv_sqrt(d2)), rl_iv_sqrt(s2));
    if (rl_iv_is_empty(m) || !finite_iv(m))
        m = rl_iv(0, INFINITY);
    *lam = rl_iv_intersect(*lam, sign > 0 ? m : rl_iv_neg(m));
    return !rl_iv_is_empty(*lam);
}
