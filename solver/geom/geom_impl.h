/* geom_impl.h: private to solver/geom/.  The two roots of a quadratic,
 * stored sorted (quadratic.c, quadric.c). */
#ifndef RL_GEOM_IMPL_H
#define RL_GEOM_IMPL_H

static inline void rl_store_sorted(double t[2], double a, double b)
{
    t[0] = a < b ? a : b;
    t[1] = a < b ? b : a;
}

#endif
