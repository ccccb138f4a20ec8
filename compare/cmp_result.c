/* cmp_result.c: checks, findings, the text report and the results JSON.
 *
 * The JSON is written one check or finding per line so that the baseline
 * reader (rl_cmp_read_json) needs no general JSON parser: it reads back
 * exactly what rl_cmp_write_json writes, and rejects anything else. */
#include "rl_compare.h"
#include "rl_lines.h"

/* printf-format the variadic arguments into a char array (fmt NULL: leave it) */
#define FORMAT_INTO(dst, fmt)                           \
    do {                                                \
        if (fmt) {                                      \
            va_list ap_;                                \
            va_start(ap_, fmt);                         \
            vsnprintf(dst, sizeof dst, fmt, ap_);       \
            va_end(ap_);                                \
        }                                               \
    } while (0)

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Copy with truncation, always terminated. */
static void cpy(char *dst, size_t n, const char *src)
{
    size_t k = strlen(src);
    if (k >= n)
        k = n - 1;
    memcpy(dst, src, k);
    dst[k] = 0;
}

void rl_cmp_result_init(rl_cmp_result *r, const char *scene)
{
    memset(r, 0, sizeof *r);
    cpy(r->scene, sizeof r->scene, scene ? scene : "");
}

void rl_cmp_result_free(rl_cmp_result *r)
{
    if (!r)
        return;
    free(r->checks);
    free(r->findings);
    r->checks = NULL;
    r->findings = NULL;
    r->nchecks = r->nfindings = r->cap_checks = r->cap_findings = 0;
}


rl_cmp_check *rl_cmp_add_check(rl_cmp_result *r, const char *pass, const char *metric, double value,
                               double warn, double fail, int hib, double noise, const char *fmt, ...)
{
    if (!rl_grow((void **)&r->checks, &r->cap_checks, r->nchecks + 1, sizeof *r->checks))
        return NULL;
    rl_cmp_check *c = &r->checks[r->nchecks++];
    memset(c, 0, sizeof *c);
    snprintf(c->pass, sizeof c->pass, "%s", pass);
    snprintf(c->metric, sizeof c->metric, "%s", metric);
    c->value = value;
    c->warn = warn;
    c->fail = fail;
    c->higher_is_better = hib;
    c->noise = noise;
    rl_limit lim = {metric, hib, warn, fail};
    c->verdict = rl_verdict_value(&lim, value);
    FORMAT_INTO(c->text, fmt);
    return c;
}

rl_cmp_finding *rl_cmp_add_finding(rl_cmp_result *r, const char *pass, int ray, int px, int py,
                                   rl_blame blame, const char *what, const char *fmt, ...)
{
    if (!rl_grow((void **)&r->findings, &r->cap_findings, r->nfindings + 1, sizeof *r->findings))
        return NULL;
    rl_cmp_finding *f = &r->findings[r->nfindings++];
    memset(f, 0, sizeof *f);
    snprintf(f->pass, sizeof f->pass, "%s", pass);
    f->ray = ray;
    f->px = px;
    f->py = py;
    f->blame = blame;
    snprintf(f->what, sizeof f->what, "%s", what);
    FORMAT_INTO(f->evidence, fmt);
    return f;
}

void rl_cmp_add_blame_checks(rl_cmp_result *r, const char *pass, const char *metric, const int nblame[5],
                             const char *intro, const char *unit, const char *suffix)
{
    int unexplained = nblame[RL_BLAME_SOLVER] + nblame[RL_BLAME_INPUT] + nblame[RL_BLAME_UNKNOWN];
    rl_cmp_add_check(r, pass, metric, unexplained, 0, 0, 0, 0,
                     "%s: %d POV-Ray defects, %d solver, %d input, %d unproven (limit 0 not proven to be POV-Ray's)",
                     intro, nblame[RL_BLAME_POVRAY], nblame[RL_BLAME_SOLVER], nblame[RL_BLAME_INPUT],
                     nblame[RL_BLAME_UNKNOWN]);
    rl_cmp_add_check(r, pass, "POV-Ray defects", nblame[RL_BLAME_POVRAY], 0, INFINITY, 0, 0,
                     "%d %s where POV-Ray is proven wrong (WARN when any%s)", nblame[RL_BLAME_POVRAY], unit, suffix);
}

void rl_cmp_add_image(rl_cmp_result *r, const char *relpath)
{
    if (r->nimages < (int)(sizeof r->images / sizeof r->images[0]))
        snprintf(r->images[r->nimages++], sizeof r->images[0], "%s", relpath);
}

rl_verdict rl_cmp_check_effective(const rl_cmp_check *c)
{
    if (!c->xfail || c->verdict == RL_ERROR)
        return c->verdict;
    return c->verdict == RL_FAIL ? RL_PASS : RL_FAIL;
}

const char *rl_cmp_check_label(const rl_cmp_check *c)
{
    if (c->xfail && c->verdict != RL_ERROR)
        return c->verdict == RL_FAIL ? "XFAIL" : "XPASS";
    return rl_verdict_str(c->verdict);
}

rl_verdict rl_cmp_finish(rl_cmp_result *r)
{
    rl_verdict v = RL_PASS;
    for (int i = 0; i < r->nchecks; i++)
        v = rl_verdict_worst(v, rl_cmp_check_effective(&r->checks[i]));
    r->verdict = v;
    return v;
}

int rl_cmp_exit_code(const rl_cmp_result *r)
{
    return r->verdict >= RL_FAIL ? 2 : r->verdict == RL_WARN ? 1 : 0;
}

const char *rl_cmp_blame_str(rl_blame b)
{
    switch (b) {
    case RL_BLAME_NONE: return "none";
    case RL_BLAME_POVRAY: return "POV-Ray";
    case RL_BLAME_SOLVER: return "solver";
    case RL_BLAME_INPUT: return "input";
    default: return "unknown";
    }
}

static rl_blame blame_parse(const char *s)
{
    static const rl_blame all[] = {RL_BLAME_NONE, RL_BLAME_POVRAY, RL_BLAME_SOLVER, RL_BLAME_INPUT, RL_BLAME_UNKNOWN};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!strcmp(s, rl_cmp_blame_str(all[i])))
            return all[i];
    return RL_BLAME_UNKNOWN;
}

void rl_cmp_print(FILE *out, const rl_cmp_result *r)
{
    fprintf(out, "compare %s\n", r->scene);
    for (int i = 0; i < r->nchecks; i++) {
        const rl_cmp_check *c = &r->checks[i];
        fprintf(out, "  %-5s %-10s %-26s %s\n", rl_cmp_check_label(c), c->pass, c->metric, c->text);
    }
    for (int i = 0; i < r->nfindings; i++) {
        const rl_cmp_finding *f = &r->findings[i];
        fprintf(out, "  finding %s", f->pass);
        if (f->ray >= 0)
            fprintf(out, " ray %d", f->ray + 1);
        if (f->px >= 0)
            fprintf(out, " pixel (%d, %d)", f->px, f->py);
        fprintf(out, ": %s is wrong: %s. %s\n", rl_cmp_blame_str(f->blame), f->what, f->evidence);
    }
    fprintf(out, "verdict %s: %s\n", r->scene, rl_verdict_str(r->verdict));
}

/* ---- JSON ---- */

static void json_str(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(out, "\\%c", *p);
        else if (*p == '\n')
            fputs("\\n", out);
        else if (*p < 0x20)
            fprintf(out, "\\u%04x", *p);
        else
            fputc(*p, out);
    }
    fputc('"', out);
}

static void json_num(FILE *out, double v)
{
    if (isnan(v))
        fputs("null", out);
    else if (isinf(v))
        fprintf(out, "%.17g", v > 0 ? DBL_MAX : -DBL_MAX);
    else
        fprintf(out, "%.17g", v);
}

void rl_cmp_write_json(FILE *out, const rl_cmp_result *r)
{
    fputs("{\"scene\": ", out);
    json_str(out, r->scene);
    fprintf(out, ", \"verdict\": \"%s\",\n \"images\": [", rl_verdict_str(r->verdict));
    for (int i = 0; i < r->nimages; i++) {
        if (i)
            fputs(", ", out);
        json_str(out, r->images[i]);
    }
    fputs("],\n \"checks\": [\n", out);
    for (int i = 0; i < r->nchecks; i++) {
        const rl_cmp_check *c = &r->checks[i];
        fputs("  {\"pass\": ", out);
        json_str(out, c->pass);
        fputs(", \"metric\": ", out);
        json_str(out, c->metric);
        fputs(", \"value\": ", out);
        json_num(out, c->value);
        fputs(", \"warn\": ", out);
        json_num(out, c->warn);
        fputs(", \"fail\": ", out);
        json_num(out, c->fail);
        fprintf(out, ", \"higher_is_better\": %d, \"noise\": ", c->higher_is_better);
        json_num(out, c->noise);
        fprintf(out, ", \"xfail\": %s, \"verdict\": \"%s\", \"label\": \"%s\", \"text\": ", c->xfail ? "true" : "false",
                rl_verdict_str(c->verdict), rl_cmp_check_label(c));
        json_str(out, c->text);
        if (c->has_base) {
            fputs(", \"baseline\": ", out);
            json_num(out, c->base_value);
            fprintf(out, ", \"baseline_verdict\": \"%s\", \"regression\": %s", rl_verdict_str(c->base_verdict),
                    c->regression ? "true" : "false");
        }
        fprintf(out, "}%s\n", i + 1 < r->nchecks ? "," : "");
    }
    fputs(" ],\n \"findings\": [\n", out);
    for (int i = 0; i < r->nfindings; i++) {
        const rl_cmp_finding *f = &r->findings[i];
        fputs("  {\"pass\": ", out);
        json_str(out, f->pass);
        fprintf(out, ", \"ray\": %d, \"px\": %d, \"py\": %d, \"blame\": ", f->ray, f->px, f->py);
        json_str(out, rl_cmp_blame_str(f->blame));
        fputs(", \"what\": ", out);
        json_str(out, f->what);
        fputs(", \"evidence\": ", out);
        json_str(out, f->evidence);
        fprintf(out, "}%s\n", i + 1 < r->nfindings ? "," : "");
    }
    fputs(" ]}", out);
}

/* The value after "key": in line; strings are unescaped into buf. */
static const char *json_field(const char *line, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(line, pat);
    return p ? p + strlen(pat) : NULL;
}

static bool json_get_str(const char *line, const char *key, char *buf, size_t n)
{
    const char *p = json_field(line, key);
    if (!p || *p != '"' || n == 0)
        return false;
    size_t k = 0;
    for (p++; *p && *p != '"'; p++) {
        char c = *p;
        if (c == '\\') {
            p++;
            if (*p == 'n')
                c = '\n';
            else if (*p == 'u') {
                unsigned v = 0;
                if (sscanf(p + 1, "%4x", &v) != 1)
                    return false;
                c = (char)v;
                p += 4;
            } else if (*p)
                c = *p;
            else
                return false;
        }
        if (k + 1 < n)
            buf[k++] = c;
    }
    buf[k] = 0;
    return *p == '"';
}

static bool json_get_num(const char *line, const char *key, double *v)
{
    const char *p = json_field(line, key);
    if (!p)
        return false;
    if (!strncmp(p, "null", 4)) {
        *v = NAN;
        return true;
    }
    char *end;
    *v = strtod(p, &end);
    if (end == p)
        return false;
    if (*v >= DBL_MAX)
        *v = INFINITY;
    else if (*v <= -DBL_MAX)
        *v = -INFINITY;
    return true;
}

static rl_verdict verdict_parse(const char *s)
{
    return !strcmp(s, "PASS") ? RL_PASS : !strcmp(s, "WARN") ? RL_WARN : !strcmp(s, "ERROR") ? RL_ERROR : RL_FAIL;
}

typedef struct json_reader {
    const char *path;
    rl_cmp_result *rs;
    int n, cap;
} json_reader;

static rl_status json_check(json_reader *j, rl_cmp_result *r, const char *line, int lineno, rl_diag *d)
{
    char pass[16], metric[48], buf[RL_CMP_TEXT];
    double value, warn, fail, hib, noise;
    if (!json_get_str(line, "pass", pass, sizeof pass) || !json_get_str(line, "metric", metric, sizeof metric) ||
        !json_get_num(line, "value", &value) || !json_get_num(line, "warn", &warn) ||
        !json_get_num(line, "fail", &fail) || !json_get_num(line, "higher_is_better", &hib) ||
        !json_get_num(line, "noise", &noise) || !json_get_str(line, "verdict", buf, sizeof buf)) {
        rl_diag_set(d, lineno, 0, "%s:%d: not a check line of a raylab results file", j->path, lineno);
        return RL_ESYNTAX;
    }
    rl_cmp_check *c = rl_cmp_add_check(r, pass, metric, value, warn, fail, (int)hib, noise, NULL);
    if (!c)
        return RL_ENOMEM;
    c->verdict = verdict_parse(buf);
    c->xfail = strstr(line, "\"xfail\": true") != NULL;
    json_get_str(line, "text", c->text, sizeof c->text);
    return RL_OK;
}

static rl_status json_finding(rl_cmp_result *r, const char *line)
{
    char pass[16], what[64], buf[RL_CMP_TEXT];
    double ray = -1, px = -1, py = -1;
    json_get_str(line, "pass", pass, sizeof pass);
    json_get_str(line, "what", what, sizeof what);
    json_get_num(line, "ray", &ray);
    json_get_num(line, "px", &px);
    json_get_num(line, "py", &py);
    json_get_str(line, "blame", buf, sizeof buf);
    rl_cmp_finding *fd = rl_cmp_add_finding(r, pass, (int)ray, (int)px, (int)py, blame_parse(buf), what, NULL);
    if (!fd)
        return RL_ENOMEM;
    json_get_str(line, "evidence", fd->evidence, sizeof fd->evidence);
    return RL_OK;
}

static void json_images(rl_cmp_result *r, const char *line)
{
    const char *p = strstr(line, "\"images\": [") + 11;
    while ((p = strchr(p, '"'))) {
        const char *e = strchr(p + 1, '"');
        if (!e)
            break;
        char img[160];
        snprintf(img, sizeof img, "%.*s", (int)(e - p - 1), p + 1);
        rl_cmp_add_image(r, img);
        p = e + 1;
    }
}

/* One line of a results file as rl_cmp_write_json writes it: a scene opens
 * with {"scene": ...}, its checks, findings and images follow. */
static rl_status json_line(void *ctx, const char *line, int lineno, rl_diag *d)
{
    json_reader *j = ctx;
    if (strstr(line, "{\"scene\": ")) {
        char buf[RL_CMP_TEXT];
        if (!rl_grow((void **)&j->rs, &j->cap, j->n + 1, sizeof *j->rs))
            return RL_ENOMEM;
        json_get_str(line, "scene", buf, sizeof buf);
        rl_cmp_result_init(&j->rs[j->n], buf);
        if (json_get_str(line, "verdict", buf, sizeof buf))
            j->rs[j->n].verdict = verdict_parse(buf);
        j->n++;
        return RL_OK;
    }
    if (j->n == 0)
        return RL_OK;
    rl_cmp_result *r = &j->rs[j->n - 1];
    if (strstr(line, "\"metric\": "))
        return json_check(j, r, line, lineno, d);
    if (strstr(line, "\"blame\": "))
        return json_finding(r, line);
    if (strstr(line, "\"images\": ["))
        json_images(r, line);
    return RL_OK;
}

rl_status rl_cmp_read_json(const char *path, rl_cmp_result **out, int *nout, rl_diag *d)
{
    json_reader j = {path, NULL, 0, 0};
    rl_status st = rl_read_lines(path, json_line, &j, d);
    if (st != RL_OK) {
        for (int i = 0; i < j.n; i++)
            rl_cmp_result_free(&j.rs[i]);
        free(j.rs);
        j.rs = NULL, j.n = 0;
    }
    *out = j.rs;
    *nout = j.n;
    return st;
}

/* ---- statistics ---- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void rl_cmp_stats(const double *v, int n, rl_cmp_stats_t *st)
{
    memset(st, 0, sizeof *st);
    st->argmax = -1;
    if (n <= 0)
        return;
    double *s = malloc((size_t)n * sizeof *s);
    double sum = 0, sum2 = 0;
    st->max = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (!(v[i] <= st->max)) {
            st->max = v[i];
            st->argmax = i;
        }
        sum += v[i];
        sum2 += v[i] * v[i];
        if (s)
            s[i] = v[i];
    }
    st->n = n;
    st->mean = sum / n;
    st->rms = sqrt(sum2 / n);
    if (s) {
        qsort(s, (size_t)n, sizeof *s, cmp_double);
        /* nearest rank: the smallest value with at least 95 % at or below it */
        int k = (int)ceil(0.95 * n) - 1;
        st->p95 = s[k < 0 ? 0 : k];
        free(s);
    } else {
        st->p95 = st->max;
    }
}
