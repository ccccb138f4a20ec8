/* cmp_report.c: validate's report from the per-scene results: results.json
 * (what the baseline is made of), summary.md and index.html (a summary
 * table, then per scene the pictures, the metric table with the baseline,
 * the findings and the verdict).  docs/validate.md says how to read it. */
#include "rl_compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const rl_cmp_check *base_find(const rl_cmp_result *base, int nbase, const char *scene, const rl_cmp_check *c)
{
    for (int i = 0; i < nbase; i++) {
        if (strcmp(base[i].scene, scene))
            continue;
        for (int k = 0; k < base[i].nchecks; k++)
            if (!strcmp(base[i].checks[k].pass, c->pass) && !strcmp(base[i].checks[k].metric, c->metric))
                return &base[i].checks[k];
    }
    return NULL;
}

/* A regression: the verdict got worse, or the value moved the wrong way by
 * more than the check's noise, or a count of proven POV-Ray defects fell. */
static void apply_baseline(rl_cmp_result *rs, int n, const rl_cmp_result *base, int nbase)
{
    for (int i = 0; i < n; i++)
        for (int k = 0; k < rs[i].nchecks; k++) {
            rl_cmp_check *c = &rs[i].checks[k];
            const rl_cmp_check *b = base_find(base, nbase, rs[i].scene, c);
            if (!b)
                continue;
            c->has_base = true;
            c->base_value = b->value;
            c->base_verdict = rl_cmp_check_effective(b);
            double worse = c->higher_is_better ? b->value - c->value : c->value - b->value;
            bool flipped = rl_cmp_check_effective(c) > c->base_verdict;
            c->regression = flipped || (isfinite(worse) && worse > c->noise) || (isnan(c->value) && !isnan(b->value));
            /* fewer proven POV-Ray defects is news too: the solver may have
             * started to share one (issue 13), unless POV-Ray changed */
            c->regression |= !strcmp(c->metric, "POV-Ray defects") && c->value < b->value;
        }
}

static void html_esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

static const char *label_class(const char *label)
{
    if (!strcmp(label, "PASS") || !strcmp(label, "XFAIL"))
        return "pass";
    if (!strcmp(label, "WARN"))
        return "warn";
    return "fail";
}

static void counts(const rl_cmp_result *r, int *np, int *nw, int *nf, int *nx, int *nreg, int *npov)
{
    *np = *nw = *nf = *nx = *nreg = *npov = 0;
    for (int k = 0; k < r->nchecks; k++) {
        const rl_cmp_check *c = &r->checks[k];
        rl_verdict v = rl_cmp_check_effective(c);
        *np += v == RL_PASS && !c->xfail;
        *nw += v == RL_WARN;
        *nf += v >= RL_FAIL;   /* an ERROR is a failure too; the verdict column says which */
        *nx += c->xfail && c->verdict == RL_FAIL;
        *nreg += c->regression;
    }
    for (int k = 0; k < r->nfindings; k++)
        *npov += r->findings[k].blame == RL_BLAME_POVRAY;
}

static void fmt_value(char *buf, size_t n, double v)
{
    if (isnan(v))
        snprintf(buf, n, "n/a");
    else if (v == floor(v) && fabs(v) < 1e9)
        snprintf(buf, n, "%.0f", v);
    else
        snprintf(buf, n, "%.4g", v);
}

static void html_head(FILE *f, const rl_cmp_result *rs, int n, bool have_base, rl_verdict all)
{
    fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
               "<title>raylab validation: %s</title>\n<style>\n"
               "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1150px}\n"
               "table{border-collapse:collapse;margin:.5em 0 1em}td,th{border:1px solid #ccc;padding:3px 7px;"
               "font-size:13px;vertical-align:top}th{background:#eee}\n"
               ".pass{background:#d8f3d8}.warn{background:#fff0b3}.fail{background:#f8c8c8}\n"
               ".reg{color:#b00;font-weight:bold}figure{display:inline-block;margin:4px 8px 4px 0}"
               "figure img{width:320px;image-rendering:pixelated;border:1px solid #999}"
               "figcaption{font-size:12px;color:#555}\n.text{font-size:12px;color:#333}\n"
               "section{border-top:2px solid #888;margin-top:1.5em}\n</style></head><body>\n",
            rl_verdict_str(all));
    fprintf(f, "<h1>raylab validation: <span class=\"%s\">%s</span></h1>\n", label_class(rl_verdict_str(all)),
            rl_verdict_str(all));
    fprintf(f, "<p>%d scenes. POV-Ray is a witness, not an oracle: a proven POV-Ray defect is a WARN, listed "
               "with its evidence; see docs/validate.md. %s</p>\n",
            n, have_base ? "Values in brackets are the baseline's." : "No baseline (make baseline keeps one).");
    fputs("<table><tr><th>scene</th><th>verdict</th><th>pass</th><th>warn</th><th>fail</th><th>xfail</th>"
          "<th>POV-Ray defects</th><th>regressions</th></tr>\n",
          f);
    for (int i = 0; i < n; i++) {
        int np, nw, nf, nx, nreg, npov;
        counts(&rs[i], &np, &nw, &nf, &nx, &nreg, &npov);
        const char *v = rl_verdict_str(rs[i].verdict);
        fprintf(f, "<tr><td><a href=\"#s%d\">", i);
        html_esc(f, rs[i].scene);
        fprintf(f, "</a></td><td class=\"%s\">%s</td><td>%d</td><td>%d</td><td>%d</td><td>%d</td><td>%d</td>"
                   "<td%s>%d</td></tr>\n",
                label_class(v), v, np, nw, nf, nx, npov, nreg ? " class=\"reg\"" : "", nreg);
    }
    fputs("</table>\n", f);
}

static void html_images(FILE *f, const rl_cmp_result *r)
{
    if (r->nimages == 0)
        fputs("<p class=\"text\">No rendered pictures: this scene has no camera.</p>\n", f);
    for (int k = 0; k < r->nimages; k++) {
        const char *cap = strrchr(r->images[k], '/');
        cap = cap ? cap + 1 : r->images[k];
        const char *what = strstr(cap, ".svg") ? "the solver's effect in its picture plane, as the book's figures "
                                                 "draw it (imaginary parts dashed)"
                           : strstr(cap, "-overlay") ? "the solver's prediction (red) over POV-Ray's picture"
                           : strstr(cap, "-diff") ? "difference: red solver only, green POV-Ray only, grey both"
                           : strstr(cap, "-probes") ? "first hits of the probe rays over POV-Ray's picture: "
                                                      "the solver's red dots, POV-Ray's green rings"
                                                    : "POV-Ray's render";
        fputs("<figure><img src=\"", f);
        html_esc(f, r->images[k]);
        fputs("\" alt=\"", f);
        html_esc(f, cap);
        fputs("\"><figcaption>", f);
        html_esc(f, cap);
        fprintf(f, ": %s</figcaption></figure>\n", what);
    }
}

static void html_checks(FILE *f, const rl_cmp_result *r, bool have_base)
{
    fputs("<table><tr><th>pass</th><th>metric</th><th>verdict</th><th>value</th>", f);
    if (have_base)
        fputs("<th>baseline</th>", f);
    fputs("<th>thresholds and evidence</th></tr>\n", f);
    for (int k = 0; k < r->nchecks; k++) {
        const rl_cmp_check *c = &r->checks[k];
        const char *lab = rl_cmp_check_label(c);
        char val[32], bv[48];
        fmt_value(val, sizeof val, c->value);
        fputs("<tr><td>", f);
        html_esc(f, c->pass);
        fputs("</td><td>", f);
        html_esc(f, c->metric);
        fprintf(f, "</td><td class=\"%s\">%s</td><td>%s</td>", label_class(lab), lab, val);
        if (have_base && c->has_base) {
            fmt_value(bv, sizeof bv, c->base_value);
            fprintf(f, "<td%s>%s %s%s</td>", c->regression ? " class=\"reg\"" : "", bv,
                    rl_verdict_str(c->base_verdict), c->regression ? " REGRESSION" : "");
        } else if (have_base) {
            fputs("<td>new</td>", f);
        }
        fputs("<td class=\"text\">", f);
        html_esc(f, c->text);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
}

static void html_findings(FILE *f, const rl_cmp_result *r)
{
    if (!r->nfindings)
        return;
    fputs("<h3>Disagreements and who is wrong</h3><ul>\n", f);
    for (int k = 0; k < r->nfindings; k++) {
        const rl_cmp_finding *fd = &r->findings[k];
        fputs("<li class=\"text\"><b>", f);
        html_esc(f, fd->pass);
        if (fd->ray >= 0)
            fprintf(f, " ray %d", fd->ray + 1);
        if (fd->px >= 0)
            fprintf(f, " pixel (%d, %d)", fd->px, fd->py);
        fprintf(f, "</b>: <span class=\"%s\">%s</span> ",
                fd->blame == RL_BLAME_POVRAY ? "warn" : fd->blame == RL_BLAME_NONE ? "pass" : "fail",
                fd->blame == RL_BLAME_NONE ? "note" : rl_cmp_blame_str(fd->blame));
        html_esc(f, fd->what);
        fputs(". ", f);
        html_esc(f, fd->evidence);
        fputs("</li>\n", f);
    }
    fputs("</ul>\n", f);
}

static rl_verdict worst_of(const rl_cmp_result *rs, int n)
{
    rl_verdict all = RL_PASS;
    for (int i = 0; i < n; i++)
        all = rl_verdict_worst(all, rs[i].verdict);
    return all;
}

static rl_status write_html(const char *path, const rl_cmp_result *rs, int n, bool have_base)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RL_EIO;
    rl_verdict all = worst_of(rs, n);
    html_head(f, rs, n, have_base, all);
    for (int i = 0; i < n; i++) {
        const rl_cmp_result *r = &rs[i];
        const char *v = rl_verdict_str(r->verdict);
        fprintf(f, "<section id=\"s%d\"><h2>", i);
        html_esc(f, r->scene);
        fprintf(f, ": <span class=\"%s\">%s</span></h2>\n", label_class(v), v);
        html_images(f, r);
        html_checks(f, r, have_base);
        html_findings(f, r);
        fprintf(f, "<p>Verdict: <span class=\"%s\">%s</span></p></section>\n", label_class(v), v);
    }
    fputs("</body></html>\n", f);
    return fclose(f) == 0 ? RL_OK : RL_EIO;
}

static rl_status write_md(const char *path, const rl_cmp_result *rs, int n)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RL_EIO;
    rl_verdict all = worst_of(rs, n);
    fprintf(f, "# raylab validation: %s\n\n| scene | verdict | pass | warn | fail | xfail | POV-Ray defects | "
               "regressions |\n|---|---|---|---|---|---|---|---|\n",
            rl_verdict_str(all));
    for (int i = 0; i < n; i++) {
        int np, nw, nf, nx, nreg, npov;
        counts(&rs[i], &np, &nw, &nf, &nx, &nreg, &npov);
        fprintf(f, "| %s | %s | %d | %d | %d | %d | %d | %d |\n", rs[i].scene, rl_verdict_str(rs[i].verdict), np, nw,
                nf, nx, npov, nreg);
    }
    for (int i = 0; i < n; i++) {
        bool head = false;
        for (int k = 0; k < rs[i].nchecks; k++) {
            const rl_cmp_check *c = &rs[i].checks[k];
            if (rl_cmp_check_effective(c) == RL_PASS && !c->regression && !c->xfail)
                continue;
            if (!head)
                fprintf(f, "\n## %s\n\n", rs[i].scene);
            head = true;
            fprintf(f, "- %s %s %s%s: %s\n", rl_cmp_check_label(c), c->pass, c->metric,
                    c->regression ? " (REGRESSION)" : "", c->text);
        }
        for (int k = 0; k < rs[i].nfindings; k++) {
            const rl_cmp_finding *fd = &rs[i].findings[k];
            if (fd->blame == RL_BLAME_NONE)
                continue;
            if (!head)
                fprintf(f, "\n## %s\n\n", rs[i].scene);
            head = true;
            fprintf(f, "- finding %s", fd->pass);
            if (fd->ray >= 0)
                fprintf(f, " ray %d", fd->ray + 1);
            if (fd->px >= 0)
                fprintf(f, " pixel (%d, %d)", fd->px, fd->py);
            fprintf(f, ": %s is wrong: %s. %s\n", rl_cmp_blame_str(fd->blame), fd->what, fd->evidence);
        }
    }
    return fclose(f) == 0 ? RL_OK : RL_EIO;
}

static rl_status write_json(const char *path, const rl_cmp_result *rs, int n)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RL_EIO;
    fputs("{\"raylab_results\": 1, \"scenes\": [\n", f);
    for (int i = 0; i < n; i++) {
        rl_cmp_write_json(f, &rs[i]);
        fputs(i + 1 < n ? ",\n" : "\n", f);
    }
    fputs("]}\n", f);
    return fclose(f) == 0 ? RL_OK : RL_EIO;
}

rl_status rl_cmp_report_write(const char *dir, rl_cmp_result *rs, int n, const rl_cmp_result *base, int nbase,
                              rl_diag *d)
{
    if (base && nbase > 0)
        apply_baseline(rs, n, base, nbase);
    /* Each file is written whole under a temporary name, then all three are
     * renamed: an interrupted or failed run leaves the former report (or
     * none), never a truncated results.json for the baseline to copy. */
    char path[3][4096], tmp[3][4112];
    const char *names[3] = {"results.json", "summary.md", "index.html"};
    rl_status st = RL_OK;
    int k = 0;
    for (; k < 3 && st == RL_OK; k++) {
        snprintf(path[k], sizeof path[k], "%s/%s", dir, names[k]);
        snprintf(tmp[k], sizeof tmp[k], "%s.tmp", path[k]);
        st = k == 0 ? write_json(tmp[k], rs, n) : k == 1 ? write_md(tmp[k], rs, n)
                                                         : write_html(tmp[k], rs, n, base && nbase > 0);
        if (st != RL_OK)
            rl_diag_set(d, 0, 0, "%s: cannot write", path[k]);
    }
    for (int i = 0; i < k && st == RL_OK; i++)
        if (rename(tmp[i], path[i]) != 0) {
            rl_diag_set(d, 0, 0, "%s: cannot rename into place", path[i]);
            st = RL_EIO;
        }
    for (int i = 0; i < k && st != RL_OK; i++)
        remove(tmp[i]);
    return st;
}
