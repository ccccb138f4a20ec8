/* scene_impl.h: private to the scene parser (scene_lex.c, scene_parse.c,
 * scene_object.c).  A line-aware tokenizer: tokens are runs of non-blank
 * characters, `{ } =` stand alone, `"..."` is a string, `#` starts a comment.
 * Expressions are taken as the raw rest of the line (up to `#`, `{` or `}`),
 * with their column, and handed to rl_expr_parse. */
#ifndef RL_SCENE_IMPL_H
#define RL_SCENE_IMPL_H

#include <setjmp.h>
#include <stdbool.h>
#include <stddef.h>

#include "rl_scene.h"
#include "rl_surface.h"

typedef enum { TK_EOF, TK_WORD, TK_STRING, TK_LBRACE, TK_RBRACE, TK_EQUALS } tk_kind;

typedef struct token {
    tk_kind kind;
    const char *s;   /* points into the text; not NUL-terminated */
    size_t len;
    int line, col;
} token;

typedef struct obj_spec obj_spec;   /* an object block being read (scene_object.c) */

typedef struct parser {
    const char *text, *pos;
    int line;
    const char *line_start;
    token peeked;
    bool has_peek;
    rl_scene *scene;
    rl_diag *diag;
    jmp_buf fail;     /* every error longjmps here after filling diag */
    rl_status status;
    char *pending;    /* text owned by nobody yet: freed on failure */
    obj_spec *spec;   /* likewise, the object block being read */
    char defining[RL_NAME_MAX];   /* the constant being defined, or "" */
    char key[24];     /* the key whose value is being read, named in messages
                         about that value ("radius: '1e400' is not finite") */
} parser;

void lex_check_utf8(parser *p);        /* fails at the first byte not UTF-8, or a control */
token lex_next(parser *p);
token lex_peek(parser *p);
bool lex_at_eol(parser *p);             /* nothing but blanks/comment left on this line */
char *lex_rest_of_line(parser *p, int *line, int *col);  /* malloc'd, trimmed */

#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 4, 5)))
#endif
void parse_fail(parser *p, int line, int col, const char *fmt, ...);
#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 5, 6)))
#endif
void parse_fail_status(parser *p, rl_status st, int line, int col, const char *fmt, ...);

bool tok_is(token t, const char *word);
void set_key(parser *p, const char *key, token t);  /* p->key = key, or t's text when key is NULL */
void tok_name(parser *p, token t, char out[RL_NAME_MAX]);   /* checks identifier syntax */
token expect_word(parser *p, const char *what);
void expect_kind(parser *p, tk_kind k, const char *what);
double parse_number(parser *p);                        /* one token, a constant expression */
int parse_int(parser *p);
rl_vec3 parse_vec(parser *p);
const rl_method *parse_method(parser *p);              /* a method name, into rl_methods */
rl_expr *parse_expr_rest(parser *p, const char *const *vars, int nvars);
void *xrealloc(parser *p, void *ptr, size_t n, size_t size);
/* The next token of a { } block into *t: false at the closing brace.  At
 * the end of the file the parse fails with "WHAT 'NAME': block not closed"
 * (NULL name: "WHAT: ...") at line:col, or where the file ends (line 0). */
bool block_key(parser *p, token *t, int line, int col, const char *what, const char *name);
/* Room for element n of an array grown only by xgrow, one element at a time
 * from NULL and 0 (the capacity is implied: the next power of two). */
void *xgrow(parser *p, void *ptr, size_t n, size_t size);

/* One option of a `solver { }` block or an expect's `with` list; false if
 * `t` is not an option word.  media may be NULL (no n1, n2 there). */
bool parse_solve_option(parser *p, token t, rl_solve_opts *o, rl_media *media);

void parse_object(parser *p, rl_object *o);
void obj_spec_free(obj_spec *sp);
void object_free(rl_object *o);

#endif
