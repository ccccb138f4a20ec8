/* rl_status.h: error codes and diagnostics shared by every raylab module.
 *
 * Contract: a function that can fail returns rl_status; RL_OK is 0.  A miss
 * is a result, never an error.  Errors that come from text (a scene file, an
 * expression) fill an rl_diag with a 1-based line and column and a message;
 * rl_diag_printf formats the message and keeps the first error only, so the
 * innermost, most precise report wins.
 *
 *   rl_status_str(code)                 short name of a code
 *   rl_diag_set(d, line, col, fmt, ...) record an error (first one kept)
 */
#ifndef RL_STATUS_H
#define RL_STATUS_H

typedef enum rl_status {
    RL_OK = 0,
    RL_ESYNTAX,   /* malformed text: scene file or expression */
    RL_EINVAL,    /* a value out of its domain (negative radius, ...) */
    RL_ESINGULAR, /* singular or ill-conditioned linear system */
    RL_ENOMEM,    /* allocation failed */
    RL_EIO,       /* file could not be read or written */
    RL_ENOCONV,   /* an iteration did not converge within its budget */
    RL_ELIMIT     /* a fixed capacity was exceeded */
} rl_status;

typedef struct rl_diag {
    const char *file; /* may be NULL; not owned */
    int line, col;    /* 1-based; 0 when unknown */
    char msg[256];
    int set;          /* nonzero once an error was recorded */
} rl_diag;

const char *rl_status_str(rl_status s);

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
void rl_diag_set(rl_diag *d, int line, int col, const char *fmt, ...);

#endif
