/* pg_write.c: the SDL sink.  Numbers are the only variable text povgen
 * writes outside comments; each goes through pg_num, which refuses what
 * POV-Ray cannot parse (inf, nan). */
#include "pg_impl.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

void pg_printf(pg_out *o, const char *fmt, ...)
{
    if (o->st != RL_OK)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vfprintf(o->f, fmt, ap);
    va_end(ap);
    if (n < 0)
        o->st = RL_EIO;
}

void pg_fail(pg_out *o, rl_status st, const rl_object *obj, const char *fmt, ...)
{
    if (o->st == RL_OK)
        o->st = st;
    if (o->diag && !o->diag->set) {
        char msg[200];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        if (obj)
            rl_diag_set(o->diag, obj->line, obj->col, "object %s: %s", obj->name, msg);
        else
            rl_diag_set(o->diag, 0, 0, "%s", msg);
    }
}

void pg_num(pg_out *o, double x)
{
    if (!isfinite(x)) {
        pg_fail(o, RL_EINVAL, NULL, "a number for POV-Ray is not finite");
        return;
    }
    if (x == 0)
        x = 0; /* no "-0" */
    pg_printf(o, "%.17g", x);
}

void pg_vec(pg_out *o, rl_vec3 v)
{
    pg_printf(o, "<");
    pg_num(o, v.x);
    pg_printf(o, ", ");
    pg_num(o, v.y);
    pg_printf(o, ", ");
    pg_num(o, v.z);
    pg_printf(o, ">");
}

void pg_comment(pg_out *o, const char *text)
{
    char buf[256];
    size_t n = 0;
    for (const char *p = text; *p && n + 1 < sizeof buf; p++)
        buf[n++] = (*p >= 32 && *p < 127 && *p != '*') ? *p : '?'; /* no newline, no block comment */
    buf[n] = 0;
    pg_printf(o, "// %s\n", buf);
}

bool rl_povgen_safe_filename(const char *s)
{
    if (!s || !*s || strstr(s, ".."))
        return false;
    for (const char *p = s; *p; p++) {
        char c = *p;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
              c == '_' || c == '/' || c == '+' || c == '-'))
            return false;
    }
    return true;
}
