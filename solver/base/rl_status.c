#include "rl_status.h"

#include <stdarg.h>
#include <stdio.h>

const char *rl_status_str(rl_status s)
{
    switch (s) {
    case RL_OK: return "ok";
    case RL_ESYNTAX: return "syntax error";
    case RL_EINVAL: return "invalid value";
    case RL_ESINGULAR: return "singular system";
    case RL_ENOMEM: return "out of memory";
    case RL_EIO: return "i/o error";
    case RL_ENOCONV: return "no convergence";
    case RL_ELIMIT: return "capacity exceeded";
    }
    return "unknown error";
}

void rl_diag_set(rl_diag *d, int line, int col, const char *fmt, ...)
{
    if (!d || d->set)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
    d->line = line;
    d->col = col;
    d->set = 1;
}
