/* bench_expr.c: nanoseconds per evaluation of a few expressions through each
 * evaluator of rl_expr.h, hand-written C, and (when built with
 * HAVE_MUPARSER) muparser's mupEval, in one run.  Each figure is the median
 * of 5 repetitions over the same 4096 points; ratios are to hand-written C.
 *
 *   make bench   (or: build/bench/bench_expr)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "rl_expr.h"

#ifdef HAVE_MUPARSER
#include <muParserDLL.h>
#endif

#define NPTS 4096
#define REPS 5

typedef struct bench_case {
    const char *name, *text, *mu_text;  /* ours, muparser's spelling */
    double (*c)(double x, double z);
} bench_case;

static double c_book(double x, double z) { return exp(-0.02 * (x * x + z * z)) * cos(x) * cos(0.5 * z); }
static double c_poly(double x, double z) { return x * x * x - 2 * x * z / (1 + z * z); }
static double c_mix(double x, double z) { return sqrt(x * x + z * z + 1) - log(2 + sin(x)) + fabs(z); }

static const bench_case CASES[] = {
    {"example 1.7", "exp(-0.02*(x^2+z^2))*cos(1*x)*cos(0.5*z)", "exp(-0.02*(x^2+z^2))*cos(1*x)*cos(0.5*z)", c_book},
    {"polynomial", "x^3 - 2*x*z/(1+z^2)", "x^3 - 2*x*z/(1+z^2)", c_poly},
    {"sqrt/log/abs", "sqrt(x^2+z^2+1) - log(2+sin(x)) + abs(z)", "sqrt(x^2+z^2+1) - ln(2+sin(x)) + abs(z)", c_mix},
};

static double px[NPTS], pz[NPTS];
static volatile double sink;

enum { K_EVAL, K_GRAD, K_IV, K_IVGRAD, K_C, K_MU, NKIND };
static const char *const KIND_NAMES[NKIND] = {"rl_expr_eval", "rl_expr_eval_grad", "rl_expr_eval_iv",
                                              "eval_iv + grad", "hand-written C", "muparser"};

typedef struct runner {
    int kind;
    const rl_expr *e;
    double (*c)(double, double);
    void *mu;
    double *mx, *mz;
} runner;

/* One pass over the points; returns nanoseconds per evaluation. */
static double run_once(const runner *r, int passes)
{
    double acc = 0, t = bench_now();
    for (int p = 0; p < passes; p++)
        for (int i = 0; i < NPTS; i++) {
            double v[2] = {px[i], pz[i]}, g[2];
            rl_interval b[2] = {rl_iv(px[i], px[i] + 1e-3), rl_iv(pz[i], pz[i] + 1e-3)}, ig[2];
            switch (r->kind) {
            case K_EVAL: acc += rl_expr_eval(r->e, v); break;
            case K_GRAD: acc += rl_expr_eval_grad(r->e, v, g) + g[0]; break;
            case K_IV: acc += rl_expr_eval_iv(r->e, b, NULL).lo; break;
            case K_IVGRAD: acc += rl_expr_eval_iv(r->e, b, ig).lo + ig[0].hi; break;
            case K_C: acc += r->c(px[i], pz[i]); break;
#ifdef HAVE_MUPARSER
            case K_MU:
                *r->mx = px[i];
                *r->mz = pz[i];
                acc += mupEval(r->mu);
                break;
#endif
            default: break;
            }
        }
    sink = acc;
    return (bench_now() - t) * 1e9 / ((double)passes * NPTS);
}

static double median_ns(const runner *r)
{
    int passes = r->kind == K_IVGRAD || r->kind == K_MU ? 10 : 40;
    double ns[REPS];
    run_once(r, 1);  /* warm up */
    for (int k = 0; k < REPS; k++)
        ns[k] = run_once(r, passes);
    qsort(ns, REPS, sizeof *ns, bench_cmp_double);
    return ns[REPS / 2];
}

int main(void)
{
    srand(7);
    for (int i = 0; i < NPTS; i++) {
        px[i] = -12 + 24.0 * rand() / RAND_MAX;
        pz[i] = -12 + 24.0 * rand() / RAND_MAX;
    }
    printf("ns per evaluation, median of %d runs over %d points (ratio to hand-written C)\n", REPS, NPTS);
    printf("%-18s", "evaluator");
    for (size_t c = 0; c < sizeof CASES / sizeof *CASES; c++)
        printf(" %22s", CASES[c].name);
    printf("\n");
    double table[NKIND][8] = {{0}};
    bool have[NKIND] = {true, true, true, true, true, false};
    for (size_t c = 0; c < sizeof CASES / sizeof *CASES; c++) {
        static const char *const vars[] = {"x", "z"};
        rl_expr_env env = {vars, 2, NULL, NULL};
        rl_expr *e;
        rl_diag d = {0};
        if (rl_expr_parse(CASES[c].text, &env, &e, &d) != RL_OK) {
            fprintf(stderr, "bench_expr: %s: %s\n", CASES[c].text, d.msg);
            return 1;
        }
        runner r = {0, e, CASES[c].c, NULL, NULL, NULL};
#ifdef HAVE_MUPARSER
        static double mx, mz;
        void *mu = mupCreate(muBASETYPE_FLOAT);
        mupDefineVar(mu, "x", &mx);
        mupDefineVar(mu, "z", &mz);
        mupSetExpr(mu, CASES[c].mu_text);
        mx = px[0];
        mz = pz[0];
        double mv = mupEval(mu), ours = rl_expr_eval(e, (double[]){px[0], pz[0]});
        if (mupError(mu) || fabs(mv - ours) > 1e-12 * fmax(1, fabs(ours)))
            fprintf(stderr, "bench_expr: muparser disagrees on %s (%g vs %g)\n", CASES[c].name, mv, ours);
        else
            have[K_MU] = true;
        r.mu = mu;
        r.mx = &mx;
        r.mz = &mz;
#endif
        for (int k = 0; k < NKIND; k++) {
            if (!have[k] && k == K_MU)
                continue;
            r.kind = k;
            table[k][c] = median_ns(&r);
        }
#ifdef HAVE_MUPARSER
        mupRelease(mu);
#endif
        rl_expr_free(e);
    }
    for (int k = 0; k < NKIND; k++) {
        if (!have[k])
            continue;
        printf("%-18s", KIND_NAMES[k]);
        for (size_t c = 0; c < sizeof CASES / sizeof *CASES; c++)
            printf(" %12.1f (%6.2fx)", table[k][c], table[k][c] / table[K_C][c]);
        printf("\n");
    }
    if (!have[K_MU])
        printf("(muparser not measured: built without HAVE_MUPARSER)\n");
    return 0;
}
