/* readback.h: POV-Ray SDL read back for test_povgen_readback (the code in
 * tests/util_readback.c, linked into every test as all tests/util_*.c).
 *
 *   rb_tokenize_file(path, &t)   numbers, words (keywords, #directives,
 *                                identifiers) and single punctuation
 *                                characters; // comments and strings skipped
 *   rb_free(&t)
 *   rb_find(t, from, word)       index of the next word token, or -1
 *   rb_nums(t, at, out, n)       the next n numbers from token at (skipping
 *                                punctuation only); index after them, or -1
 *   rb_vec_after(t, at, word, v) the 3 numbers after the next `word`
 *   rb_object_before(t, at)      K of the last `object { RL_obj_K` before at
 *   rb_check_objects(t, s, c)    every #declare RL_obj_K against object K of
 *                                the scene; returns how many were declared
 *   rb_surface_count(s)          objects that are surfaces (not polylines
 *                                or point sets)
 */
#ifndef RL_TEST_READBACK_H
#define RL_TEST_READBACK_H

#include <stdbool.h>

#include "rl_scene.h"

typedef enum { RB_NUM, RB_WORD, RB_PUNCT } rb_kind;

typedef struct rb_tok {
    rb_kind kind;
    double num;
    char s[48];
    long off;       /* offset in the text */
} rb_tok;

typedef struct rb_toks {
    rb_tok *v;
    int n;
    char *text;
} rb_toks;

typedef struct rb_ctx {
    const char *scene, *pass;
    bool picture;   /* the beauty pass: accuracy at least 1e-3 */
} rb_ctx;

bool rb_tokenize_file(const char *path, rb_toks *t);
void rb_free(rb_toks *t);
int rb_find(const rb_toks *t, int from, const char *word);
int rb_nums(const rb_toks *t, int at, double *out, int n);
bool rb_vec_after(const rb_toks *t, int at, const char *word, double v[3]);
int rb_object_before(const rb_toks *t, int at);
int rb_check_objects(const rb_toks *t, const rl_scene *s, const rb_ctx *c);
int rb_surface_count(const rl_scene *s);

#endif
