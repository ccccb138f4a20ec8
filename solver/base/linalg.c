#include <assert.h>
#include "rl_linalg.h"

#include <float.h>
#include <math.h>
#include <string.h>

double rl_det3(const double A[9])
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/* LU with partial pivoting in place; perm records row swaps. */
static int lu3(double M[9], int perm[3])
{
    for (int i = 0; i < 3; i++)
        perm[i] = i;
    for (int k = 0; k < 3; k++) {
        int p = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(M[3 * i + k]) > fabs(M[3 * p + k]))
                p = i;
        if (M[3 * p + k] == 0.0 || !isfinite(M[3 * p + k]))
            return -1;
        if (p != k) {
            for (int j = 0; j < 3; j++) {
                double tmp = M[3 * k + j];
                M[3 * k + j] = M[3 * p + j];
                M[3 * p + j] = tmp;
            }
            int tp = perm[k];
            perm[k] = perm[p];
            perm[p] = tp;
        }
        for (int i = k + 1; i < 3; i++) {
            double l = M[3 * i + k] / M[3 * k + k];
            M[3 * i + k] = l;
            for (int j = k + 1; j < 3; j++)
                M[3 * i + j] -= l * M[3 * k + j];
        }
    }
    return 0;
}

static void lu3_solve(const double M[9], const int perm[3], const double b[3], double x[3])
{
    double y[3];
    for (int i = 0; i < 3; i++) {
        double s = b[perm[i]];
        for (int j = 0; j < i; j++)
            s -= M[3 * i + j] * y[j];
        y[i] = s;
    }
    for (int i = 2; i >= 0; i--) {
        double s = y[i];
        for (int j = i + 1; j < 3; j++)
            s -= M[3 * i + j] * x[j];
        x[i] = s / M[3 * i + i];
    }
}

static double norm1(const double A[9])
{
    double m = 0;
    for (int j = 0; j < 3; j++) {
        double s = fabs(A[j]) + fabs(A[3 + j]) + fabs(A[6 + j]);
        if (s > m)
            m = s;
    }
    return m;
}

rl_status rl_solve3(const double A[9], const double b[3], double x[3], double *cond)
{
    assert(A && b && x);
    double M[9];
    int perm[3];
    memcpy(M, A, sizeof M);
    if (lu3(M, perm) != 0)
        return RL_ESINGULAR;
    /* The exact inverse is cheap at 3x3, so the condition number is computed,
     * not estimated. */
    double inv[9];
    for (int j = 0; j < 3; j++) {
        double e[3] = {0, 0, 0}, c[3];
        e[j] = 1;
        lu3_solve(M, perm, e, c);
        inv[j] = c[0];
        inv[3 + j] = c[1];
        inv[6 + j] = c[2];
    }
    double k = norm1(A) * norm1(inv);
    if (cond)
        *cond = k;
    if (!isfinite(k) || k > 1.0 / (64 * DBL_EPSILON))
        return RL_ESINGULAR;
    lu3_solve(M, perm, b, x);
    return RL_OK;
}
