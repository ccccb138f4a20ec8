/* rl_linalg.h: small dense linear algebra.
 *
 *   rl_solve3(A, b, x, &cond)  solve A x = b for a 3x3 row-major A by
 *       Gaussian elimination with partial pivoting.  Returns RL_ESINGULAR
 *       when a pivot vanishes or the 1-norm condition estimate exceeds
 *       1/(64 DBL_EPSILON) (the answer would have no correct digit); x is
 *       then untouched.  cond (may be NULL) gets ||A||_1 ||A^-1||_1.
 *   rl_det3(A)                 determinant
 */
#ifndef RL_LINALG_H
#define RL_LINALG_H

#include "rl_status.h"

rl_status rl_solve3(const double A[9], const double b[3], double x[3], double *cond);
double rl_det3(const double A[9]);

#endif
