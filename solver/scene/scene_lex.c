/* The scene tokenizer and the parser's primitives (numbers, vectors,
 * names, expressions).  Errors longjmp to the parser's top with
 * file:line:col in the diagnostic; nothing is returned half-built. */
#include <ctype.h>
#include <stdarg.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_impl.h"

#if defined(__GNUC__)
__attribute__((noreturn))
#endif
static void vfail(parser *p, rl_status st, int line, int col, const char *fmt, va_list ap)
{
    char buf[256];
    vsnprintf(buf, sizeof buf, fmt, ap);
    rl_diag_set(p->diag, line, col, "%s", buf);
    p->status = st;
    longjmp(p->fail, 1);
}

void parse_fail_status(parser *p, rl_status st, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(p, st, line, col, fmt, ap);
}

void parse_fail(parser *p, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(p, RL_ESYNTAX, line, col, fmt, ap);
}

void *xrealloc(parser *p, void *ptr, size_t n, size_t size)
{
    if (n != 0 && size > ((size_t)-1) / n)
        parse_fail_status(p, RL_ENOMEM, p->line, 0, "%s", "out of memory");
    void *q = realloc(ptr, n * size != 0 ? n * size : 1);
    if (!q)
        parse_fail_status(p, RL_ENOMEM, p->line, 0, "%s", "out of memory");
    return q;
}

void *xgrow(parser *p, void *ptr, size_t n, size_t size)
{
    /* Capacity doubles at each power of two: n + 1 slots one at a time
     * cost O(n), where a realloc per element copied O(n^2) bytes (100000
     * probe rays took minutes under ASan, whose realloc always moves). */
    if (n != 0 && (n & (n - 1)) != 0)
        return ptr;
    return xrealloc(p, ptr, n ? 2 * n : 1, size);
}

static int col_of(parser *p, const char *s)
{
    return (int)(s - p->line_start) + 1;
}

/* Length of the well-formed UTF-8 sequence at s (RFC 3629: no overlong
 * forms, no surrogates, nothing past U+10FFFF), or 0. */
static int utf8_len(const unsigned char *s)
{
    if (s[0] < 0x80)
        return 1;
    int n = s[0] >= 0xc2 && s[0] <= 0xdf ? 2 : s[0] >= 0xe0 && s[0] <= 0xef ? 3 : s[0] >= 0xf0 && s[0] <= 0xf4 ? 4 : 0;
    for (int i = 1; i < n; i++)
        if ((s[i] & 0xc0) != 0x80)
            return 0;
    if ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] > 0x9f) || (s[0] == 0xf0 && s[1] < 0x90) ||
        (s[0] == 0xf4 && s[1] > 0x8f))
        return 0;
    return n;
}

/* The whole text first, so that comments and strings are checked too: a
 * scene is UTF-8 text without control characters (but tab, CR, LF), and
 * other bytes would reach messages, the report's HTML and the terminal. */
void lex_check_utf8(parser *p)
{
    int line = 1;
    const char *start = p->text;
    for (const unsigned char *s = (const unsigned char *)p->text; *s;) {
        int n = utf8_len(s);
        if ((*s < 0x20 && *s != '\t' && *s != '\n' && *s != '\r') || *s == 0x7f)
            parse_fail(p, line, (int)((const char *)s - start) + 1, "control character 0x%02x in scene text", *s);
        if (n == 0)
            parse_fail(p, line, (int)((const char *)s - start) + 1, "byte 0x%02x is not UTF-8 (a scene is UTF-8 text)",
                       *s);
        if (*s == '\n')
            line++, start = (const char *)s + 1;
        s += n;
    }
}

static void skip_blanks(parser *p, bool newlines)
{
    for (;;) {
        char c = *p->pos;
        if (c == '#') {
            while (*p->pos && *p->pos != '\n')
                p->pos++;
            continue;
        }
        if (c == '\n') {
            if (!newlines)
                return;
            p->pos++;
            p->line++;
            p->line_start = p->pos;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
            p->pos++;
            continue;
        }
        return;
    }
}

static token lex_raw(parser *p)
{
    token t = {TK_EOF, NULL, 0, 0, 0};
    skip_blanks(p, true);
    t.line = p->line;
    t.col = col_of(p, p->pos);
    t.s = p->pos;
    char c = *p->pos;
    if (!c)
        return t;
    if ((unsigned char)c < 0x20 || c == 0x7f)
        parse_fail(p, t.line, t.col, "control character 0x%02x in scene text", (unsigned)(unsigned char)c);
    if (c == '{' || c == '}' || c == '=') {
        t.kind = c == '{' ? TK_LBRACE : c == '}' ? TK_RBRACE : TK_EQUALS;
        t.len = 1;
        p->pos++;
        return t;
    }
    if (c == '"') {
        const char *s = ++p->pos;
        while (*p->pos && *p->pos != '"' && *p->pos != '\n')
            p->pos++;
        if (*p->pos != '"')
            parse_fail(p, t.line, t.col, "unterminated string");
        t.kind = TK_STRING;
        t.s = s;
        t.len = (size_t)(p->pos - s);
        p->pos++;
        return t;
    }
    while (*p->pos && !isspace((unsigned char)*p->pos) && !strchr("{}=#\"", *p->pos))
        p->pos++;
    t.kind = TK_WORD;
    t.len = (size_t)(p->pos - t.s);
    return t;
}

token lex_next(parser *p)
{
    if (p->has_peek) {
        p->has_peek = false;
        return p->peeked;
    }
    return lex_raw(p);
}

token lex_peek(parser *p)
{
    if (!p->has_peek) {
        p->peeked = lex_raw(p);
        p->has_peek = true;
    }
    return p->peeked;
}

bool lex_at_eol(parser *p)
{
    if (p->has_peek)
        return p->peeked.line != p->line || p->peeked.kind == TK_EOF;
    skip_blanks(p, false);
    return *p->pos == '\n' || *p->pos == '\0';
}

char *lex_rest_of_line(parser *p, int *line, int *col)
{
    if (p->has_peek) {
        /* Rewind to the peeked token: expressions are raw text. */
        p->pos = p->peeked.kind == TK_STRING ? p->peeked.s - 1 : p->peeked.s;
        p->has_peek = false;
    }
    skip_blanks(p, false);
    const char *s = p->pos;
    while (*p->pos && *p->pos != '\n' && !strchr("#{}", *p->pos))
        p->pos++;
    const char *e = p->pos;
    while (e > s && isspace((unsigned char)e[-1]))
        e--;
    *line = p->line;
    *col = col_of(p, s);
    size_t n = (size_t)(e - s);
    char *out = xrealloc(p, NULL, n + 1, 1);
    memcpy(out, s, n);
    out[n] = 0;
    return out;
}

bool tok_is(token t, const char *word)
{
    return t.kind == TK_WORD && strlen(word) == t.len && memcmp(t.s, word, t.len) == 0;
}

void tok_name(parser *p, token t, char out[RL_NAME_MAX])
{
    if (t.kind != TK_WORD)
        parse_fail(p, t.line, t.col, "expected a name");
    if (t.len >= RL_NAME_MAX)
        parse_fail(p, t.line, t.col, "name longer than %d characters", RL_NAME_MAX - 1);
    for (size_t i = 0; i < t.len; i++) {
        char c = t.s[i];
        bool ok = c == '_' || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (i > 0 && c >= '0' && c <= '9');
        if (!ok)
            parse_fail(p, t.line, t.col + (int)i, "a name is letters, digits and '_', not starting with a digit");
    }
    memcpy(out, t.s, t.len);
    out[t.len] = 0;
}

token expect_word(parser *p, const char *what)
{
    token t = lex_next(p);
    if (t.kind != TK_WORD)
        parse_fail(p, t.line, t.col, "expected %s", what);
    return t;
}

void expect_kind(parser *p, tk_kind k, const char *what)
{
    token t = lex_next(p);
    if (t.kind != k)
        parse_fail(p, t.line, t.col, "expected %s", what);
}

static bool const_lookup(void *ctx, const char *name, size_t len, double *value)
{
    rl_scene *s = ctx;
    for (int i = 0; i < s->nconsts; i++)
        if (strlen(s->consts[i].name) == len && memcmp(s->consts[i].name, name, len) == 0) {
            *value = s->consts[i].value;
            return true;
        }
    return false;
}

static rl_expr *parse_text_expr(parser *p, const char *text, int line, int col, const char *const *vars,
                                int nvars)
{
    rl_expr_env env = {vars, nvars, const_lookup, p->scene};
    rl_diag d = {0};
    rl_expr *e = NULL;
    rl_status st = rl_expr_parse(text, &env, &e, &d);
    if (st != RL_OK) {
        int c = col + (d.col > 0 ? d.col - 1 : 0);
        /* `const a = a + 1`: to the expression parser `a` is just unknown. */
        char self[RL_NAME_MAX + 20];
        snprintf(self, sizeof self, "unknown name '%s'", p->defining);
        if (p->defining[0] && d.set && !strcmp(d.msg, self))
            parse_fail_status(p, st, line, c, "constant '%s' refers to itself (a constant is made of earlier ones)",
                              p->defining);
        parse_fail_status(p, st, line, c, "%s", d.set ? d.msg : rl_status_str(st));
    }
    return e;
}

double parse_number(parser *p)
{
    token t = lex_next(p);
    if (t.kind != TK_WORD)
        parse_fail(p, t.line, t.col, "expected a number");
    char buf[256];
    if (t.len >= sizeof buf)
        parse_fail(p, t.line, t.col, "number too long");
    memcpy(buf, t.s, t.len);
    buf[t.len] = 0;
    /* Plain numbers skip the expression parser (fast, and exact). */
    char *end;
    double v = strtod(buf, &end);
    if (!(end != buf && *end == 0)) {
        rl_expr *e = parse_text_expr(p, buf, t.line, t.col, NULL, 0);
        bool ok = rl_expr_is_const(e, &v);
        rl_expr_free(e);
        if (!ok)
            parse_fail(p, t.line, t.col, "expected a constant");
    }
    /* strtod reads nan, inf and 1e400 (as infinity): none is a quantity,
     * and a later test such as `radius > 0` would misname the fault. */
    if (!isfinite(v))
        parse_fail_status(p, RL_EINVAL, t.line, t.col, "%s%s'%s' is %s", p->key, p->key[0] ? ": " : "", buf,
                          isnan(v) ? "not a number" : "not finite (beyond +-1.8e308)");
    return v;
}

void set_key(parser *p, const char *key, token t)
{
    if (key)
        snprintf(p->key, sizeof p->key, "%s", key);
    else
        snprintf(p->key, sizeof p->key, "%.*s", (int)(t.len < sizeof p->key ? t.len : sizeof p->key - 1), t.s);
}

int parse_int(parser *p)
{
    token t = lex_peek(p);
    double v = parse_number(p);
    /* The range test comes first: converting a double outside int is
     * undefined behaviour (fuzzing found 1e41 here). */
    if (!(v >= INT_MIN && v <= INT_MAX) || v != (double)(int)v)
        parse_fail(p, t.line, t.col, "expected an integer (at most %d in size)", INT_MAX);
    return (int)v;
}

rl_vec3 parse_vec(parser *p)
{
    double x = parse_number(p), y = parse_number(p), z = parse_number(p);
    return rl_v3(x, y, z);
}

rl_expr *parse_expr_rest(parser *p, const char *const *vars, int nvars)
{
    int line, col;
    char *text = lex_rest_of_line(p, &line, &col);
    if (!*text) {
        free(text);
        parse_fail(p, line, col, "expected an expression");
    }
    /* Freed by the parser's top level if the expression is rejected. */
    p->pending = text;
    rl_expr *e = parse_text_expr(p, text, line, col, vars, nvars);
    p->pending = NULL;
    free(text);
    return e;
}

const rl_method *parse_method(parser *p)
{
    token t = expect_word(p, "a method name");
    for (int i = 0; rl_methods[i]; i++)
        if (tok_is(t, rl_methods[i]->name))
            return rl_methods[i];
    char names[128];
    parse_fail(p, t.line, t.col, "unknown method (%s)", rl_method_names(names, sizeof names));
}

bool block_key(parser *p, token *t, int line, int col, const char *what, const char *name)
{
    *t = lex_next(p);
    if (t->kind == TK_RBRACE)
        return false;
    if (t->kind == TK_EOF) {
        if (line <= 0)
            line = t->line, col = t->col;
        if (name)
            parse_fail(p, line, col, "%s '%s': block not closed", what, name);
        parse_fail(p, line, col, "%s: block not closed", what);
    }
    return true;
}
