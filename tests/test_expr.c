/* test_expr.c: the expression engine (rl_expr.h) against hand-written C.
 *
 * Named tables: parse errors with their columns; values and hand-derived
 * gradients of the book's Example 1.7 surface and a few more; folding; the
 * POV-Ray printer.  Seeded properties: interval value and gradient enclose
 * sampled point values, the error bound of a point value encloses the
 * long double value, and the POV-Ray text evaluates back to the same
 * function.  The seed comes from RAYLAB_SEED when set and is printed.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expr_impl.h"
#include "rl_expr.h"
#include "util.h"

static uint64_t seed;

/* The book's constants, through the lookup callback. */
static bool book_lookup(void *ctx, const char *name, size_t len, double *v)
{
    (void)ctx;
    static const struct { const char *n; double v; } k[] = {{"a", 0.02}, {"wx", 1}, {"wz", 0.5}};
    for (size_t i = 0; i < sizeof k / sizeof *k; i++)
        if (strlen(k[i].n) == len && memcmp(k[i].n, name, len) == 0) {
            *v = k[i].v;
            return true;
        }
    return false;
}

static const char *const XZ[] = {"x", "z"};
static const char *const XYZ[] = {"x", "y", "z"};
static const rl_expr_env ENV_XZ = {XZ, 2, book_lookup, NULL};
static const rl_expr_env ENV_XYZ = {XYZ, 3, book_lookup, NULL};

static rl_expr *parse_ok(const char *text, const rl_expr_env *env)
{
    rl_expr *e = NULL;
    rl_diag d = {0};
    rl_status s = rl_expr_parse(text, env, &e, &d);
    if (s != RL_OK)
        fprintf(stderr, "parse of '%s' failed at %d: %s\n", text, d.col, d.msg);
    assert_int_equal(s, RL_OK);
    return e;
}

/* ---- parse errors ---- */
typedef struct bad_case { const char *text; rl_status status; int col; } bad_case;

static void test_parse_errors(void **st)
{
    (void)st;
    static const bad_case cases[] = {
        {"", RL_ESYNTAX, 1},              {"x +", RL_ESYNTAX, 4},
        {"x + * z", RL_ESYNTAX, 5},       {"foo(x)", RL_ESYNTAX, 1},
        {"x + bar", RL_ESYNTAX, 5},       {"sin x", RL_ESYNTAX, 1},
        {"2x", RL_ESYNTAX, 2},            {"(x + z", RL_ESYNTAX, 7},
        {"x + z)", RL_ESYNTAX, 6},        {"atan2(x)", RL_ESYNTAX, 1},
        {"sin(x, z)", RL_ESYNTAX, 1},     {"1e", RL_ESYNTAX, 2},
        {"0x1F", RL_ESYNTAX, 2},          {"x } #declare", RL_ESYNTAX, 3},
        {"x; z", RL_ESYNTAX, 2},          {"1/0", RL_ESYNTAX, 2},
        {"sqrt(-1) + x", RL_ESYNTAX, 1},  {"x + \"s\"", RL_ESYNTAX, 5},
        {"x $ z", RL_ESYNTAX, 3},         {"inf + x", RL_ESYNTAX, 1},
        {"x +\n  y", RL_ESYNTAX, 3},      /* line 2, column 3 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        rl_expr *e = (rl_expr *)1;
        rl_diag d = {0};
        rl_status s = rl_expr_parse(cases[i].text, &ENV_XZ, &e, &d);
        if (s != cases[i].status || d.col != cases[i].col)
            fprintf(stderr, "case '%s': status %d col %d (%s)\n", cases[i].text, s, d.col, d.msg);
        assert_int_equal(s, cases[i].status);
        assert_int_equal(d.col, cases[i].col);
        assert_true(d.set && d.msg[0]);
        assert_null(e);
    }
}

static void test_limits(void **st)
{
    (void)st;
    static char text[20002];
    rl_expr *e;
    rl_diag d = {0};
    /* Deep nesting of each recursive rule: an error, never a crash. */
    const char *openers[] = {"(", "-", "sin(", "x^"};
    for (size_t k = 0; k < sizeof openers / sizeof *openers; k++) {
        size_t n = 0, len = strlen(openers[k]);
        while (n + len + 2 < sizeof text) {
            memcpy(text + n, openers[k], len);
            n += len;
        }
        text[n++] = 'x';
        text[n] = 0;
        memset(&d, 0, sizeof d);
        assert_int_equal(rl_expr_parse(text, &ENV_XZ, &e, &d), RL_ELIMIT);
        assert_true(d.col > 1);
    }
    /* 64 levels are fine. */
    size_t n = 0;
    for (int i = 0; i < 60; i++)
        text[n++] = '(';
    text[n++] = 'x';
    for (int i = 0; i < 60; i++)
        text[n++] = ')';
    text[n] = 0;
    e = parse_ok(text, &ENV_XZ);
    double v[2] = {3, 4};
    assert_true(rl_expr_eval(e, v) == 3);
    rl_expr_free(e);
    /* A long flat sum is bounded by the node limit, not the stack. */
    n = 0;
    while (n + 4 < sizeof text) {
        memcpy(text + n, "x + ", 4);
        n += 4;
    }
    text[n++] = 'x';
    text[n] = 0;
    assert_int_equal(rl_expr_parse(text, &ENV_XZ, &e, &d), RL_ELIMIT);
    const char *four[] = {"a", "b", "c", "d", "e"};
    rl_expr_env five = {four, 5, NULL, NULL};
    assert_int_equal(rl_expr_parse("a", &five, &e, &d), RL_EINVAL);
    rl_expr_free(NULL);
}

/* ---- values and gradients against hand-written C ---- */
typedef struct val_case {
    const char *text;
    double (*f)(const double *p);
    void (*grad)(const double *p, double *g);  /* hand-derived */
} val_case;

static double book_f(const double *p)
{
    return exp(-0.02 * (p[0] * p[0] + p[1] * p[1])) * cos(p[0]) * cos(0.5 * p[1]);
}
static void book_g(const double *p, double *g)
{
    double x = p[0], z = p[1], e = exp(-0.02 * (x * x + z * z));
    g[0] = e * cos(0.5 * z) * (-0.04 * x * cos(x) - sin(x));
    g[1] = e * cos(x) * (-0.04 * z * cos(0.5 * z) - 0.5 * sin(0.5 * z));
}
static double f2(const double *p) { return p[0] * p[0] * p[0] - 2 * p[0] * p[1] / (1 + p[1] * p[1]); }
static void g2(const double *p, double *g)
{
    double x = p[0], z = p[1], q = 1 + z * z;
    g[0] = 3 * x * x - 2 * z / q;
    g[1] = -2 * x * (q - 2 * z * z) / (q * q);
}
static double f3(const double *p) { return sqrt(p[0] * p[0] + p[1] * p[1] + 1) + atan2(p[1], p[0]) - log(2 + sin(p[0])); }
static void g3(const double *p, double *g)
{
    double x = p[0], z = p[1], r = sqrt(x * x + z * z + 1), q = x * x + z * z;
    g[0] = x / r - z / q - cos(x) / (2 + sin(x));
    g[1] = z / r + x / q;
}
static double f4(const double *p) { return pow(2 + p[0] * p[0], 0.5 * p[1]) - fmin(p[0], p[1]) * fabs(p[1]) + tan(0.3 * p[0]); }
static void g4(const double *p, double *g)
{
    double x = p[0], z = p[1], b = 2 + x * x, v = pow(b, 0.5 * z), t = tan(0.3 * x);
    g[0] = 0.5 * z * pow(b, 0.5 * z - 1) * 2 * x - (x < z ? fabs(z) : 0) + 0.3 * (1 + t * t);
    g[1] = v * log(b) * 0.5 - (x < z ? x * (z < 0 ? -1 : 1) : fabs(z) + z * (z < 0 ? -1 : 1));
}
static double f5(const double *p) { return -p[0] * p[0] + asin(p[1] / 20) * acos(p[0] / 20) + exp(-p[1]) / p[0]; }
static void g5(const double *p, double *g)
{
    double x = p[0], z = p[1];
    double as = asin(z / 20), ac = acos(x / 20);
    g[0] = -2 * x - as / sqrt(1 - x * x / 400) / 20 - exp(-z) / (x * x);
    g[1] = ac / sqrt(1 - z * z / 400) / 20 - exp(-z) / x;
}

static const val_case VALS[] = {
    {"exp(-a*(x^2+z^2))*cos(wx*x)*cos(wz*z)", book_f, book_g},
    {"x^3 - 2*x*z/(1+z^2)", f2, g2},
    {"sqrt(x^2 + z^2 + 1) + atan2(z, x) - log(2 + sin(x))", f3, g3},
    {"pow(2 + x*x, 0.5*z) - min(x, z)*abs(z) + tan(0.3*x)", f4, g4},
    {"-x^2 + asin(z/20)*acos(x/20) + exp(-z)/x", f5, g5},
};

static double rel_err(double a, double b) { return fabs(a - b) / fmax(1, fabs(b)); }

static void random_point(double *p)
{
    p[0] = -12 + 24 * test_uniform();
    p[1] = -12 + 24 * test_uniform();
    if (fabs(p[0]) < 1e-3)
        p[0] = 0.5;  /* keep f5 away from its pole */
}

static void test_values_and_gradients(void **st)
{
    (void)st;
    for (size_t i = 0; i < sizeof VALS / sizeof *VALS; i++) {
        rl_expr *e = parse_ok(VALS[i].text, &ENV_XZ);
        assert_int_equal(rl_expr_nvars(e), 2);
        for (int k = 0; k < 2000; k++) {
            double p[2], g[2], h[2];
            random_point(p);
            double want = VALS[i].f(p), v = rl_expr_eval(e, p), vg = rl_expr_eval_grad(e, p, g);
            VALS[i].grad(p, h);
            if (rel_err(v, want) > 1e-13 || vg != v || rel_err(g[0], h[0]) > 1e-11 ||
                rel_err(g[1], h[1]) > 1e-11)
                fprintf(stderr, "'%s' seed=%llu at (%.17g, %.17g): %.17g vs %.17g, grad (%g %g) vs (%g %g)\n",
                        VALS[i].text, (unsigned long long)seed, p[0], p[1], v, want, g[0], g[1], h[0], h[1]);
            assert_true(rel_err(v, want) <= 1e-13);
            assert_true(vg == v);
            assert_true(rel_err(g[0], h[0]) <= 1e-11 && rel_err(g[1], h[1]) <= 1e-11);
        }
        rl_expr_free(e);
    }
}

/* ---- the gradient's hot loop against the generic dual step ---- */
/* The forward mode as it was before the hot loop (one generic step per
 * operator, rl_expr_apply for the value): rl_expr_eval_grad must give the
 * same bits, value and partials, on every operator. */
typedef struct ref_dual { double v, d[RL_EXPR_MAXVARS]; } ref_dual;

static void ref_chain(ref_dual *r, int nv, double ca, const ref_dual *a, double cb, const ref_dual *b)
{
    for (int k = 0; k < nv; k++) {
        double d = a->d[k] != 0 ? ca * a->d[k] : 0;
        if (b && b->d[k] != 0)
            d += cb * b->d[k];
        r->d[k] = d;
    }
}

static double ref_powi(double a, int n)
{
    return n == 0 ? 1 : n == 1 ? a : n == 2 ? a * a : n == 3 ? a * a * a : n == -1 ? 1 / a : n == -2 ? 1 / (a * a) : pow(a, n);
}

static void ref_apply(rl_expr_op op, int arg, ref_dual *a, const ref_dual *b, int nv)
{
    double x = a->v, y = b ? b->v : 0, v = rl_expr_apply(op, arg, x, y);
    ref_dual r = {v, {0}};
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: return;
    case RL_OP_NEG: ref_chain(&r, nv, -1, a, 0, NULL); break;
    case RL_OP_ADD: ref_chain(&r, nv, 1, a, 1, b); break;
    case RL_OP_SUB: ref_chain(&r, nv, 1, a, -1, b); break;
    case RL_OP_MUL: ref_chain(&r, nv, y, a, x, b); break;
    case RL_OP_DIV: ref_chain(&r, nv, 1 / y, a, -v / y, b); break;
    case RL_OP_POWI: ref_chain(&r, nv, arg == 0 ? 0 : arg * ref_powi(x, arg - 1), a, 0, NULL); break;
    case RL_OP_POW: ref_chain(&r, nv, y * pow(x, y - 1), a, v * log(x), b); break;
    case RL_OP_SQRT: ref_chain(&r, nv, 0.5 / v, a, 0, NULL); break;
    case RL_OP_EXP: ref_chain(&r, nv, v, a, 0, NULL); break;
    case RL_OP_LOG: ref_chain(&r, nv, 1 / x, a, 0, NULL); break;
    case RL_OP_SIN: ref_chain(&r, nv, cos(x), a, 0, NULL); break;
    case RL_OP_COS: ref_chain(&r, nv, -sin(x), a, 0, NULL); break;
    case RL_OP_TAN: ref_chain(&r, nv, 1 + v * v, a, 0, NULL); break;
    case RL_OP_ASIN: ref_chain(&r, nv, 1 / sqrt(1 - x * x), a, 0, NULL); break;
    case RL_OP_ACOS: ref_chain(&r, nv, -1 / sqrt(1 - x * x), a, 0, NULL); break;
    case RL_OP_ATAN: ref_chain(&r, nv, 1 / (1 + x * x), a, 0, NULL); break;
    case RL_OP_ABS: ref_chain(&r, nv, x < 0 ? -1 : 1, a, 0, NULL); break;
    case RL_OP_ATAN2: {
        double q = x * x + y * y;
        ref_chain(&r, nv, y / q, a, -x / q, b);
        break;
    }
    case RL_OP_MIN: ref_chain(&r, nv, x <= y ? 1 : 0, a, x <= y ? 0 : 1, b); break;
    case RL_OP_MAX: ref_chain(&r, nv, x >= y ? 1 : 0, a, x >= y ? 0 : 1, b); break;
    }
    *a = r;
}

static double ref_grad(const rl_expr *e, const double *vars, double *grad)
{
    ref_dual st[RL_EXPR_STACK];
    int sp = 0, nv = e->nvars;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        if (in->arity == 0) {
            ref_dual d = {in->op == RL_OP_NUM ? in->num : vars[in->arg], {0}};
            if (in->op == RL_OP_VAR)
                d.d[in->arg] = 1;
            st[sp++] = d;
        } else if (in->arity == 1) {
            ref_apply(in->op, in->arg, &st[sp - 1], NULL, nv);
        } else {
            sp--;
            ref_apply(in->op, in->arg, &st[sp - 1], &st[sp], nv);
        }
    }
    for (int k = 0; k < nv; k++)
        grad[k] = st[0].d[k];
    return st[0].v;
}

static bool same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static void test_grad_hot_loop(void **st)
{
    (void)st;
    static const char *const xyz[] = {
        "x*y - z/(1 + y^2) + sqrt(x^2 + 1) - exp(-z)*sin(y) + cos(x - z)*y^3",
        "-(x - y)^-2 + abs(z)*min(x, y) - max(z, 0)^2 + log(2 + x^2)*atan(y)",
        "x^0 + 0*x + z^4 - y^-1 + tan(0.1*x) + pow(1 + y^2, 0.5*x) + atan2(y, x + 20)",
        "x", "3", "y*0 - z*0 + x*x",
    };
    for (size_t i = 0; i < sizeof VALS / sizeof *VALS + sizeof xyz / sizeof *xyz; i++) {
        bool two = i < sizeof VALS / sizeof *VALS;
        rl_expr *e = parse_ok(two ? VALS[i].text : xyz[i - sizeof VALS / sizeof *VALS], two ? &ENV_XZ : &ENV_XYZ);
        for (int k = 0; k < 3000; k++) {
            double p[3], g[3] = {0}, h[3] = {0};
            for (int c = 0; c < 3; c++)  /* zeros and signed zeros too: the partials skip them */
                p[c] = k % 7 == 0 ? (k % 2 ? -0.0 : 0.0) : k % 5 == 0 ? (double)(k % 3) : test_range(-12, 12);
            double v = rl_expr_eval_grad(e, p, g), w = ref_grad(e, p, h);
            bool ok = same_bits(v, w);
            for (int c = 0; c < rl_expr_nvars(e); c++)
                ok &= same_bits(g[c], h[c]);
            if (!ok)
                fail_msg("case %zu at (%.17g, %.17g, %.17g): %.17g (%.17g %.17g %.17g) vs %.17g (%.17g %.17g %.17g), "
                         "seed %llu", i, p[0], p[1], p[2], v, g[0], g[1], g[2], w, h[0], h[1], h[2],
                         (unsigned long long)seed);
        }
        rl_expr_free(e);
    }
}

static void test_precedence(void **st)
{
    (void)st;
    static const struct { const char *text; double x, z, want; } cases[] = {
        {"-x^2", 3, 0, -9},        {"2^3^2", 0, 0, 512},      {"x - z - 1", 5, 2, 2},
        {"x / z / 2", 8, 2, 2},    {"-x*-z", 2, 3, 6},        {"2^-1", 0, 0, 0.5},
        {"+x - -z", 1, 2, 3},      {"(-x)^3", 2, 0, -8},      {"x^-2", 2, 0, 0.25},
        {"pi", 0, 0, 3.141592653589793}, {"1.5e1 + .5 + 2.", 0, 0, 17.5},
        {"pow(-2, 3)", 0, 0, -8},  {"x^z", 2, 0.5, 1.4142135623730951},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        rl_expr *e = parse_ok(cases[i].text, &ENV_XZ);
        double p[2] = {cases[i].x, cases[i].z};
        double v = rl_expr_eval(e, p);
        if (v != cases[i].want)
            fprintf(stderr, "'%s' = %.17g, want %.17g\n", cases[i].text, v, cases[i].want);
        assert_true(v == cases[i].want);
        rl_expr_free(e);
    }
}

static void test_folding(void **st)
{
    (void)st;
    double v;
    rl_expr *e = parse_ok("2*pi/4 + a*0", &ENV_XZ);
    assert_true(rl_expr_is_const(e, &v));
    assert_true(v == 2 * 3.141592653589793 / 4);
    rl_expr_free(e);
    e = parse_ok("(1 + 2) * x + cos(0) * wz^2", &ENV_XZ);
    assert_false(rl_expr_is_const(e, NULL));
    char buf[256];
    rl_expr_print_pov(e, XZ, buf, sizeof buf);
    assert_string_equal(buf, "((3 * x) + 0.25)");
    rl_expr_free(e);
    /* A folded constant keeps an enclosure of its exact value. */
    e = parse_ok("pi + 0*x", &ENV_XZ);
    rl_interval box[2] = {rl_iv(1, 2), rl_iv(1, 2)};
    rl_interval r = rl_expr_eval_iv(e, box, NULL);
    assert_true(r.lo <= 3.141592653589793 && r.hi > 3.141592653589793);
    rl_expr_free(e);
}

/* ---- interval value and gradient enclose sampled point values ---- */
static void test_interval_encloses(void **st)
{
    (void)st;
    int fails = 0;
    for (size_t i = 0; i < sizeof VALS / sizeof *VALS; i++) {
        rl_expr *e = parse_ok(VALS[i].text, &ENV_XZ);
        for (int k = 0; k < 2000; k++) {
            double c[2];
            random_point(c);
            double w = pow(10, -6 + 6.5 * test_uniform());
            rl_interval box[2] = {rl_iv(c[0], c[0] + w), rl_iv(c[1], c[1] + w * test_uniform())}, ig[2];
            rl_interval r = rl_expr_eval_iv(e, box, ig), r2 = rl_expr_eval_iv(e, box, NULL);
            assert_true(r.lo == r2.lo && r.hi == r2.hi);
            for (int s = 0; s < 10; s++) {
                double p[2] = {box[0].lo + (box[0].hi - box[0].lo) * test_uniform(),
                               box[1].lo + (box[1].hi - box[1].lo) * test_uniform()}, g[2];
                if (s == 0) {
                    p[0] = box[0].lo;
                    p[1] = box[1].hi;
                }
                double v = rl_expr_eval_grad(e, p, g);
                bool ok = isnan(v) || (rl_iv_contains(r, v) && (isnan(g[0]) || rl_iv_contains(ig[0], g[0])) &&
                                       (isnan(g[1]) || rl_iv_contains(ig[1], g[1])));
                if (!ok && fails++ < 5)
                    fprintf(stderr, "'%s' seed=%llu at (%.17g, %.17g): %.17g in [%.17g, %.17g]?\n",
                            VALS[i].text, (unsigned long long)seed, p[0], p[1], v, r.lo, r.hi);
            }
        }
        rl_expr_free(e);
    }
    assert_int_equal(fails, 0);
}

/* ---- POV-Ray printing ---- */
static const char *const POV_FUNCS[] = {"pow", "sqrt", "exp", "ln", "sin", "cos", "tan", "asin",
                                        "acos", "atan", "atan2", "abs", "min", "max", NULL};

/* Balanced parentheses, and every name is a POV-Ray function or a variable. */
static bool well_formed(const char *s, const char *const *names, int nnames)
{
    int depth = 0;
    for (const char *c = s; *c; c++) {
        if (*c == '(') {
            depth++;
        } else if (*c == ')') {
            if (--depth < 0)
                return false;
        } else if (isalpha((unsigned char)*c)) {
            const char *w = c;
            while (isalnum((unsigned char)*c) || *c == '_')
                c++;
            size_t len = (size_t)(c - w);
            bool known = false;
            for (int i = 0; POV_FUNCS[i]; i++)
                known |= strlen(POV_FUNCS[i]) == len && memcmp(POV_FUNCS[i], w, len) == 0;
            for (int i = 0; i < nnames; i++)
                known |= strlen(names[i]) == len && memcmp(names[i], w, len) == 0;
            bool exponent = len == 1 && (*w == 'e') && w > s && isdigit((unsigned char)w[-1]);
            if (!known && !exponent)
                return false;
            c--;
        } else if (!strchr("0123456789.+-*/, ", *c)) {
            return false;
        }
    }
    return depth == 0;
}

/* The printed text, read back by our parser (ln -> log), is the same function. */
static void test_print_pov(void **st)
{
    (void)st;
    static const char *const UV[] = {"u", "v"};
    for (size_t i = 0; i < sizeof VALS / sizeof *VALS; i++) {
        rl_expr *e = parse_ok(VALS[i].text, &ENV_XZ);
        char buf[1024], small[8];
        size_t need = rl_expr_print_pov(e, UV, buf, sizeof buf);
        assert_true(need == strlen(buf) && need < sizeof buf);
        assert_true(rl_expr_print_pov(e, UV, small, sizeof small) == need);
        assert_true(strlen(small) == sizeof small - 1 && memcmp(small, buf, sizeof small - 1) == 0);
        if (!well_formed(buf, UV, 2))
            fprintf(stderr, "not well formed: %s\n", buf);
        assert_true(well_formed(buf, UV, 2));
        assert_null(strchr(buf, '^'));
        char back[1024];
        size_t n = 0;
        for (const char *c = buf; *c; c++) {
            if (c[0] == 'l' && c[1] == 'n' && c[2] == '(' && (c == buf || !isalpha((unsigned char)c[-1]))) {
                memcpy(back + n, "log", 3);
                n += 3;
                c++;
            } else {
                back[n++] = *c;
            }
        }
        back[n] = 0;
        rl_expr_env env_uv = {UV, 2, NULL, NULL};
        rl_expr *e2 = parse_ok(back, &env_uv);
        for (int k = 0; k < 200; k++) {
            double p[2];
            random_point(p);
            assert_true(rl_expr_eval(e2, p) == rl_expr_eval(e, p));
        }
        rl_expr_free(e2);
        rl_expr_free(e);
    }
    rl_expr *e = parse_ok("log(x) + exp(-3*y) - z", &ENV_XYZ);
    char buf[256];
    rl_expr_print_pov(e, XYZ, buf, sizeof buf);
    assert_string_equal(buf, "((ln(x) + exp(((-3) * y))) - z)");
    rl_expr_free(e);
}

/* ---- point values with a certified error bound ---- */
typedef long double (*ld_fn)(long double x, long double z);
static long double ld_book(long double x, long double z)
{
    return expl(-0.02L * (x * x + z * z)) * cosl(x) * cosl(0.5L * z);
}
static long double ld_pole(long double x, long double z) { return sqrtl(x * x + z * z + 1) - 1 / (x + 11); }
static long double ld_logs(long double x, long double z) { return logl(x * x + 1) * sinl(3 * z) + atanl(x * z); }
static long double ld_kinks(long double x, long double z)
{
    long double m = x < z ? x : z, M = x > 2 ? x : 2;
    return fabsl(x - z) + m * m * m - 1 / (M * M);
}
static long double ld_steep(long double x, long double z) { return 1e6L * x * x * x * x * x - 3e-7L * z * z; }

/* For random points and input errors: |v - f(x')| <= err for exact inputs
 * x' within the errors (the reference in long double, 11 bits more), the
 * bound within a few hundred ulps when the inputs are exact, and INFINITY
 * for the functions it does not cover. */
static void test_error_bound_encloses(void **st)
{
    (void)st;
    static const struct { const char *text; ld_fn f; } cases[] = {
        {"exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)", ld_book},
        {"sqrt(x^2 + z^2 + 1) - 1/(x + 11)", ld_pole},
        {"log(x^2 + 1) * sin(3*z) + atan(x*z)", ld_logs},
        {"abs(x - z) + min(x, z)^3 - max(x, 2)^-2", ld_kinks},
        {"1e6*x^5 - 3e-7*z^2", ld_steep},
    };
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        rl_expr *e = parse_ok(cases[c].text, &ENV_XZ);
        for (int k = 0; k < 4000; k++) {
            double v[2] = {test_range(-10, 10), test_range(-10, 10)}, ve[2] = {0, 0}, err;
            if (k % 2)
                ve[0] = fabs(v[0]) * test_log_range(1e-17, 1e-9), ve[1] = fabs(v[1]) * test_log_range(1e-17, 1e-9);
            double y = rl_expr_eval_err(e, v, ve, &err);
            if (!(err < INFINITY))
                continue;  /* no bound claimed (e.g. an argument near a pole) */
            for (int s = 0; s < 3; s++) {
                long double dx = s == 0 ? 0 : (s == 1 ? 1 : -1) * (long double)ve[0];
                long double dz = s == 0 ? 0 : (s == 1 ? -1 : 1) * (long double)ve[1];
                long double ref = cases[c].f(v[0] + dx, v[1] + dz);
                long double slack = 1e-18L * fabsl(ref);
                if (!(fabsl((long double)y - ref) <= (long double)err + slack))
                    fail_msg("%s at (%.17g, %.17g) +- (%.3g, %.3g): %.17g +- %.3g misses %.20Lg (seed %llu)",
                             cases[c].text, v[0], v[1], ve[0], ve[1], y, err, ref, (unsigned long long)seed);
            }
            if (k % 2 == 0 && c != 4 && !(err <= 1e-13 * (1 + fabs(y))))
                fail_msg("%s at (%.17g, %.17g): bound %.3g is loose", cases[c].text, v[0], v[1], err);
        }
        rl_expr_free(e);
    }
    double v[2] = {0.3, 0.2}, err;
    rl_expr *t = parse_ok("tan(x) + z", &ENV_XZ);
    rl_expr_eval_err(t, v, NULL, &err);
    assert_true(err == INFINITY);
    rl_expr_free(t);
    rl_expr *w = parse_ok("atan2(z, x) + x^z + exp(x)", &ENV_XZ);  /* two-argument functions it skips */
    rl_expr_eval_err(w, v, NULL, &err);
    assert_true(err == INFINITY);
    rl_expr_free(w);
    rl_expr *p = parse_ok("1/(x - 0.3)", &ENV_XZ);
    rl_expr_eval_err(p, v, NULL, &err);
    assert_true(err == INFINITY);  /* at the pole */
    rl_expr_free(p);
}

/* ---- the error bound's one switch against the two-level dispatch ---- */
/* rl_expr_eval_err as it was before its hot loop (expr_err.c's arithmetic
 * behind a switch on the arity, then one on the operator): the value and
 * the bound must be the same bits. */
#define U (DBL_EPSILON / 2)
#define K (1 + 0x1p-40)
#define TINY 1e-300

typedef struct ref_ve { double v, e; } ref_ve;

static ref_ve ref_fail(void) { return (ref_ve){NAN, INFINITY}; }

/* fmax, but a NaN bound (inf times 0 upstream) stays NaN: no bound. */
static double ref_max_e(double a, double b) { return isnan(a) || isnan(b) ? NAN : fmax(a, b); }

/* n >= 2 or n < 0: |x^n - v^n| over |x - v| <= e. */
static ref_ve ref_powi_err(ref_ve a, int n)
{
    double r = n == 2 ? a.v * a.v : n == 3 ? a.v * a.v * a.v : n == -1 ? 1 / a.v : n == -2 ? 1 / (a.v * a.v) : pow(a.v, n);
    double m = fabs(a.v) - a.e, M = fabs(a.v) + a.e, d;
    if (n > 0) {
        d = n == 2 ? 2 * M : n == 3 ? 3 * M * M : n * pow(M, n - 1);
    } else {
        if (!(a.e < 0.5 * fabs(a.v)))
            return ref_fail();  /* near the pole at 0 */
        d = -n * pow(m, n - 1);
    }
    return (ref_ve){r, K * d * a.e + 8 * U * fabs(r) + TINY};
}

static ref_ve ref_unary(rl_expr_op op, int arg, ref_ve a)
{
    double r;
    switch (op) {
    case RL_OP_NEG: return (ref_ve){-a.v, a.e};
    case RL_OP_ABS: return (ref_ve){fabs(a.v), a.e};
    case RL_OP_POWI:
        if (arg == 0)
            return (ref_ve){1, 0};
        return arg == 1 ? a : ref_powi_err(a, arg);
    case RL_OP_EXP:
        if (!(a.e <= 0.01))
            return ref_fail();
        r = exp(a.v);  /* exp(v) (exp(e) - 1) <= exp(v) e (1 + e) for e <= 1 */
        return (ref_ve){r, K * r * (1 + 8 * U) * a.e * (1 + a.e) + 8 * U * r + TINY};
    case RL_OP_SQRT:
        if (!(a.e < 0.5 * a.v))
            return ref_fail();  /* near the domain edge at 0 */
        r = sqrt(a.v);      /* |sqrt x - sqrt v| <= e / sqrt v */
        return (ref_ve){r, K * (1 + 4 * U) * a.e / r + 2 * U * r + TINY};
    case RL_OP_LOG:
        if (!(a.e < 0.5 * a.v))
            return ref_fail();
        r = log(a.v);  /* |log x - log v| <= e / (v - e) */
        return (ref_ve){r, K * a.e / (a.v - a.e) + 8 * U * fabs(r) + TINY};
    case RL_OP_SIN: r = sin(a.v); break;
    case RL_OP_COS: r = cos(a.v); break;
    case RL_OP_ATAN: r = atan(a.v); break;
    default: return ref_fail();
    }
    return (ref_ve){r, K * a.e + 8 * U * fabs(r) + TINY};  /* sin, cos, atan: Lipschitz 1 */
}

static ref_ve ref_binary(rl_expr_op op, ref_ve a, ref_ve b)
{
    double r;
    switch (op) {
    case RL_OP_ADD: r = a.v + b.v; return (ref_ve){r, K * (a.e + b.e) + 2 * U * fabs(r)};
    case RL_OP_SUB: r = a.v - b.v; return (ref_ve){r, K * (a.e + b.e) + 2 * U * fabs(r)};
    case RL_OP_MUL:
        r = a.v * b.v;
        return (ref_ve){r, K * (fabs(a.v) * b.e + fabs(b.v) * a.e + a.e * b.e) + 2 * U * fabs(r) + TINY};
    case RL_OP_DIV:
        if (!(b.e < 0.5 * fabs(b.v)))
            return ref_fail();  /* near a pole */
        r = a.v / b.v;  /* |xa/xb - a/b| <= (|b| ea + |a| eb) / (|b| (|b| - eb)) */
        return (ref_ve){r, K * (fabs(b.v) * a.e + fabs(a.v) * b.e) / (fabs(b.v) * (fabs(b.v) - b.e)) +
                           2 * U * fabs(r) + TINY};
    case RL_OP_MIN: return (ref_ve){fmin(a.v, b.v), ref_max_e(a.e, b.e)};
    case RL_OP_MAX: return (ref_ve){fmax(a.v, b.v), ref_max_e(a.e, b.e)};
    default: return ref_fail();
    }
}

double ref_eval_err(const rl_expr *e, const double *vars, const double *var_err, double *err)
{
    ref_ve st[RL_EXPR_STACK];
    ref_ve *sp = st;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        switch (in->arity) {
        case 0:
            if (in->op == RL_OP_NUM)
                *sp++ = (ref_ve){in->num, K * fmax(in->num - in->num_iv.lo, in->num_iv.hi - in->num)};
            else
                *sp++ = (ref_ve){vars[in->arg], var_err ? var_err[in->arg] : 0};
            break;
        case 1:
            sp[-1] = ref_unary(in->op, in->arg, sp[-1]);
            break;
        default:
            sp--;
            sp[-1] = ref_binary(in->op, sp[-1], sp[0]);
            break;
        }
    }
    *err = isfinite(st[0].v) && st[0].e < INFINITY ? st[0].e : INFINITY;
    return st[0].v;
}

static void test_error_bound_hot_loop(void **st)
{
    (void)st;
    static const char *const texts[] = {
        "exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)", "sqrt(x^2 + z^2 + 1) - 1/(x + 11)",
        "log(x^2 + 1) * sin(3*z) + atan(x*z)", "abs(x - z) + min(x, z)^3 - max(x, 2)^-2",
        "1e6*x^5 - 3e-7*z^2", "-x + 0.1*z - x*z^0 + exp(x)/(1 + z^2)", "tan(x) + z", "x^z + atan2(z, x)",
    };
    for (size_t c = 0; c < sizeof texts / sizeof *texts; c++) {
        rl_expr *e = parse_ok(texts[c], &ENV_XZ);
        for (int k = 0; k < 3000; k++) {
            double v[2] = {test_range(-10, 10), test_range(-10, 10)}, ve[2] = {0, 0}, err, ref_err;
            if (k % 3 == 1)
                ve[0] = fabs(v[0]) * test_log_range(1e-17, 1e-2), ve[1] = fabs(v[1]) * test_log_range(1e-17, 1e-2);
            if (k % 7 == 0)
                v[k % 2] = 0;
            double y = rl_expr_eval_err(e, v, k % 3 == 2 ? NULL : ve, &err);
            double w = ref_eval_err(e, v, k % 3 == 2 ? NULL : ve, &ref_err);
            if (!((same_bits(y, w) || (isnan(y) && isnan(w))) && same_bits(err, ref_err)))
                fail_msg("%s at (%.17g, %.17g) +- (%.3g, %.3g): %.17g +- %.17g vs %.17g +- %.17g (seed %llu)", texts[c],
                         v[0], v[1], ve[0], ve[1], y, err, w, ref_err, (unsigned long long)seed);
        }
        rl_expr_free(e);
    }
}


/* rl_expr_eval_err_grad is both evaluations in one pass: value and bound
 * bit for bit rl_expr_eval_err's, the partials rl_expr_eval_grad's
 * wherever the bound is finite (past a failed bound the value is not
 * claimed), on the operators it does itself and on those it hands on. */
static void test_error_bound_with_gradient(void **st)
{
    (void)st;
    static const char *const texts[] = {
        "exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)", "-x + 0.1*z - x*z^0 + sin(x)*cos(z) - (x - z)^3",
        "exp(x)*x^-2 + z^-1 - x^1*5", "sqrt(x^2 + z^2 + 1) - 1/(x + 11)", "abs(x - z) + min(x, z)^3",
        "tan(x) + z", "exp(20*x) + z",
    };
    for (size_t c = 0; c < sizeof texts / sizeof *texts; c++) {
        rl_expr *e = parse_ok(texts[c], &ENV_XZ);
        for (int k = 0; k < 3000; k++) {
            double v[2] = {test_range(-10, 10), test_range(-10, 10)}, ve[2] = {0, 0}, err, err2, g[2], g2[2];
            if (k % 3 == 1)
                ve[0] = fabs(v[0]) * test_log_range(1e-17, 1e-2), ve[1] = fabs(v[1]) * test_log_range(1e-17, 1e-2);
            if (k % 7 == 0)
                v[k % 2] = 0;
            double y = rl_expr_eval_err_grad(e, v, k % 3 == 2 ? NULL : ve, &err, g);
            double w = rl_expr_eval_err(e, v, k % 3 == 2 ? NULL : ve, &err2), u = rl_expr_eval_grad(e, v, g2);
            bool ok = (same_bits(y, w) || (isnan(y) && isnan(w))) && same_bits(err, err2);
            if (err < INFINITY)
                ok &= same_bits(y, u) && same_bits(g[0], g2[0]) && same_bits(g[1], g2[1]);
            if (!ok)
                fail_msg("%s at (%.17g, %.17g): %.17g +- %.3g (%.17g %.17g) vs %.17g +- %.3g, %.17g (%.17g %.17g) (seed %llu)",
                         texts[c], v[0], v[1], y, err, g[0], g[1], w, err2, u, g2[0], g2[1], (unsigned long long)seed);
        }
        rl_expr_free(e);
    }
}


static long double ld_mix(long double x, long double z)
{
    return x * x * x - 2 * x * z + expl(0.3L * z) * sinl(x) - fabsl(z) * fabsl(z) + cosl(x - z);
}

/* rl_expr_round_bound over a box bounds the rounding of rl_expr_eval at
 * points of doubles in it (against long double), and not loosely; past
 * the operators it reaches it claims nothing. */
static void test_round_bound(void **st)
{
    (void)st;
    static const struct { const char *text; ld_fn f; } cases[] = {
        {"exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)", ld_book},
        {"x^3 - 2*x*z + exp(0.3*z)*sin(x) - abs(z)^2 + cos(x - z)", ld_mix},
    };
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        rl_expr *e = parse_ok(cases[c].text, &ENV_XZ);
        for (int k = 0; k < 400; k++) {
            double x0 = test_range(-10, 10), z0 = test_range(-10, 10), w = test_log_range(1e-6, 2);
            rl_interval box[2] = {rl_iv(x0, x0 + w), rl_iv(z0, z0 + w * test_uniform())};
            double E = rl_expr_round_bound(e, box);
            if (!(E < INFINITY))
                fail_msg("%s over [%.17g, %.17g] x [%.17g, %.17g]: no bound", cases[c].text, box[0].lo, box[0].hi,
                         box[1].lo, box[1].hi);
            double worst = 0, big = 0;
            for (int s = 0; s < 40; s++) {
                double p[2] = {box[0].lo + (box[0].hi - box[0].lo) * test_uniform(),
                               box[1].lo + (box[1].hi - box[1].lo) * test_uniform()};
                if (s == 0)
                    p[0] = box[0].hi, p[1] = box[1].lo;
                long double ref = cases[c].f(p[0], p[1]), d = fabsl((long double)rl_expr_eval(e, p) - ref);
                worst = fmax(worst, (double)d), big = fmax(big, fabs((double)ref));
                if (!(d <= (long double)E + 1e-18L * fabsl(ref)))
                    fail_msg("%s at (%.17g, %.17g): off by %.3Lg, bound %.3g (seed %llu)", cases[c].text, p[0], p[1], d,
                             E, (unsigned long long)seed);
            }
            if (!(E <= 1e-13 * (1 + big)))
                fail_msg("%s: bound %.3g is loose (worst seen %.3g)", cases[c].text, E, worst);
        }
        rl_expr_free(e);
    }
    rl_interval box[2] = {rl_iv(1, 2), rl_iv(1, 2)};
    static const char *const none[] = {"x/z", "sqrt(x) + z", "x^5", "log(x)", "min(x, z)", "exp(1000*x)"};
    for (size_t c = 0; c < sizeof none / sizeof *none; c++) {
        rl_expr *e = parse_ok(none[c], &ENV_XZ);
        if (rl_expr_round_bound(e, box) < INFINITY)
            fail_msg("%s: a bound it cannot give", none[c]);
        rl_expr_free(e);
    }
}


/* rl_expr_eval runs the fused code (expr_impl.h); the plain postfix code
 * through rl_expr_apply must give the same bits, on the runs it fuses and
 * around them. */
static double ref_eval(const rl_expr *e, const double *vars)
{
    double st[RL_EXPR_STACK];
    int sp = 0;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        if (in->arity == 0) {
            st[sp++] = in->op == RL_OP_NUM ? in->num : vars[in->arg];
        } else if (in->arity == 1) {
            st[sp - 1] = rl_expr_apply(in->op, in->arg, st[sp - 1], 0);
        } else {
            sp--;
            st[sp - 1] = rl_expr_apply(in->op, in->arg, st[sp - 1], st[sp]);
        }
    }
    return st[0];
}

static void test_fused_value_loop(void **st)
{
    (void)st;
    static const char *const texts[] = {
        "exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)", "2*x - x*3 + (x + 1)*2 + 2*(z + 1) + x*z*y - y^2*0.5",
        "x^2^2 + (x*y)^2 + 3*x^2 - x^2*y + y*x^3 - z/2*x", "x", "7", "-x*2 + -(y*z) + sin(x)*y*cos(z)*0.25",
    };
    for (size_t c = 0; c < sizeof texts / sizeof *texts; c++) {
        rl_expr *e = parse_ok(texts[c], &ENV_XYZ);
        assert_true(e->nfast <= e->ncode);
        for (int k = 0; k < 2000; k++) {
            double p[3] = {test_range(-12, 12), test_range(-12, 12), test_range(-12, 12)};
            if (k % 9 == 0)
                p[k % 3] = k % 2 ? -0.0 : 0.0;
            double v = rl_expr_eval(e, p), w = ref_eval(e, p);
            if (!same_bits(v, w) && !(isnan(v) && isnan(w)))
                fail_msg("%s at (%.17g, %.17g, %.17g): %.17g vs %.17g (seed %llu)", texts[c], p[0], p[1], p[2], v, w,
                         (unsigned long long)seed);
        }
        rl_expr_free(e);
    }
}

int main(void)
{
    seed = test_seed_or("test_expr", 20240611ull);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_values_and_gradients),
        cmocka_unit_test(test_grad_hot_loop),
        cmocka_unit_test(test_precedence),
        cmocka_unit_test(test_folding),
        cmocka_unit_test(test_interval_encloses),
        cmocka_unit_test(test_error_bound_encloses),
        cmocka_unit_test(test_error_bound_hot_loop),
        cmocka_unit_test(test_error_bound_with_gradient),
        cmocka_unit_test(test_round_bound),
        cmocka_unit_test(test_fused_value_loop),
        cmocka_unit_test(test_print_pov),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
