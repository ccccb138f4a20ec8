/* curved_cert.h: the enclosures behind rl_fx_certify (private to
 * curved_cert*.c).
 *
 *   fx_cert_enclose(qr, u, v, &e)   the surface's enclosures over the
 *       (u, v) box: p, p_u, p_v and the normal field G, G_u, G_v; taken
 *       once per box, every test below reads them
 *   fx_cert_eval(qr, q, &e, lam, F, J, &smooth)   over the box X = (u, v,
 *       lambda) (e over its u, v): F the enclosure of the query's residual (mirror 1.146b,
 *       refraction 1.151b, as curved_effects.c writes them) and J of its
 *       Jacobian (row-major, dF_i / dx_j; J may be NULL: the value alone,
 *       about a quarter of the work); false when F is defined nowhere
 *       on X (total internal reflection all over it: no image); smooth
 *       false when J is not an enclosure Krawczyk may use (the normal or
 *       the discriminant may vanish, the refraction's sign is undecided).
 *   fx_cert_lambda(qr, q, &e, sign, &lam)   lam cut to the range an image
 *       of sign (+1 real, -1 imaginary) over e's (u, v) can have:
 *       |lambda| |S_p| = n |p - q| (|M| = |p - q| for the mirror, |R| =
 *       n |p - q| for refraction); false when empty.
 */
#ifndef RL_CURVED_CERT_H
#define RL_CURVED_CERT_H

#include "rl_effect_curved.h"

typedef struct fx_cert_encl {
    rl_interval P[3], Pu[3], Pv[3], G[3], Gu[3], Gv[3];
} fx_cert_encl;

void fx_cert_enclose(const rl_fx_query *qr, rl_interval u, rl_interval v, fx_cert_encl *e);
bool fx_cert_eval(const rl_fx_query *qr, rl_vec3 q, const fx_cert_encl *e, rl_interval lam, rl_interval F[3],
                  rl_interval J[9], bool *smooth);
bool fx_cert_lambda(const rl_fx_query *qr, rl_vec3 q, const fx_cert_encl *e, int sign, rl_interval *lam);

#endif
