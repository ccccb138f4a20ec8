/* util_readback.c: the SDL tokenizer and the object checks of
 * test_povgen_readback (contract in readback.h).  Expected values come
 * from the scene's fields and docs/povgen.md's rules, written again here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "readback.h"
#include "util.h"

static bool push(rb_toks *t, int *cap, rb_tok k)
{
    if (t->n == *cap) {
        *cap = *cap ? 2 * *cap : 1024;
        rb_tok *v = realloc(t->v, (size_t)*cap * sizeof *v);
        if (!v)
            return false;
        t->v = v;
    }
    t->v[t->n++] = k;
    return true;
}

bool rb_tokenize_file(const char *path, rb_toks *t)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (!f)
        return false;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    t->text = calloc((size_t)len + 1, 1);
    bool ok = t->text && fread(t->text, 1, (size_t)len, f) == (size_t)len;
    fclose(f);
    int cap = 0;
    for (const char *p = t->text; ok && *p;) {
        rb_tok k = {RB_PUNCT, 0, "", p - t->text};
        char *end;
        if (p[0] == '/' && p[1] == '/') {
            p += strcspn(p, "\n");
            continue;
        }
        if (*p == '"') {
            p = strchr(p + 1, '"');
            p = p ? p + 1 : t->text + len;
            continue;
        }
        if (isspace((unsigned char)*p)) {
            p++;
            continue;
        }
        if (isdigit((unsigned char)*p) || ((*p == '-' || *p == '.') && (isdigit((unsigned char)p[1]) || p[1] == '.'))) {
            k.kind = RB_NUM, k.num = strtod(p, &end);
            p = end;
        } else if (isalpha((unsigned char)*p) || *p == '_' || *p == '#') {
            size_t n = 1 + strspn(p + 1, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_");
            k.kind = RB_WORD;
            snprintf(k.s, sizeof k.s, "%.*s", (int)(n < sizeof k.s ? n : sizeof k.s - 1), p);
            p += n;
        } else {
            k.s[0] = *p++;
        }
        ok = push(t, &cap, k);
    }
    if (!ok)
        rb_free(t);
    return ok;
}

void rb_free(rb_toks *t)
{
    free(t->v);
    free(t->text);
    memset(t, 0, sizeof *t);
}

int rb_find(const rb_toks *t, int from, const char *word)
{
    for (int i = from < 0 ? 0 : from; i < t->n; i++)
        if (t->v[i].kind == RB_WORD && !strcmp(t->v[i].s, word))
            return i;
    return -1;
}

int rb_nums(const rb_toks *t, int at, double *out, int n)
{
    int k = 0;
    for (int i = at; i < t->n && k < n; i++) {
        if (t->v[i].kind == RB_NUM)
            out[k++] = t->v[i].num;
        else if (t->v[i].kind == RB_WORD)
            return -1;
        if (k == n)
            return i + 1;
    }
    return -1;
}

bool rb_vec_after(const rb_toks *t, int at, const char *word, double v[3])
{
    int i = rb_find(t, at, word);
    return i >= 0 && rb_nums(t, i + 1, v, 3) > 0;
}

int rb_object_before(const rb_toks *t, int at)
{
    for (int i = at; i > 1; i--)
        if (t->v[i].kind == RB_WORD && !strncmp(t->v[i].s, "RL_obj_", 7) && !strcmp(t->v[i - 2].s, "object"))
            return atoi(t->v[i].s + 7);
    return -1;
}

int rb_surface_count(const rl_scene *s)
{
    int n = 0;
    for (int k = 0; k < s->nobjects; k++)
        n += s->objects[k].kind != RL_SURF_POLYLINE && s->objects[k].kind != RL_SURF_POINTS;
    return n;
}

/* ---- objects ---- */

static void mismatch(const rb_ctx *c, int k, const char *what, double got, double want)
{
    fprintf(stderr, "%s pass %s: object %d: %s: SDL has %.17g, the scene gives %.17g\n", c->scene, c->pass, k, what,
            got, want);
    fail();
}

static void expect_eq(const rb_ctx *c, int k, const char *what, double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fmax(1, fabs(want))))
        mismatch(c, k, what, got, want);
}

static void expect_v3(const rb_ctx *c, int k, const char *what, const double *got, rl_vec3 want, double rel)
{
    expect_eq(c, k, what, got[0], want.x, rel);
    expect_eq(c, k, what, got[1], want.y, rel);
    expect_eq(c, k, what, got[2], want.z, rel);
}

/* POV's ten coefficients A x^2 + B y^2 + C z^2 + D xy + E xz + F yz +
 * G x + H y + I z + J of p A p^T + 2 b o p - D, up to one positive scale. */
static void check_quadric(const rb_toks *t, int at, const rl_object *o, int k, const rb_ctx *c)
{
    const rl_quadric *Q = &o->quadric.Q;
    double want[10] = {Q->A[0][0], Q->A[1][1], Q->A[2][2], 2 * Q->A[0][1], 2 * Q->A[0][2], 2 * Q->A[1][2],
                       2 * Q->b.x, 2 * Q->b.y, 2 * Q->b.z, -Q->D}, got[10];
    assert_true(rb_nums(t, at, got, 10) > 0);
    int ref = 0;
    for (int i = 0; i < 10; i++)
        if (fabs(want[i]) > fabs(want[ref]))
            ref = i;
    double scale = got[ref] / want[ref];
    assert_true(scale > 0);
    for (int i = 0; i < 10; i++)
        expect_eq(c, k, "quadric coefficient", got[i], scale * want[i], 1e-14 * fabs(scale));
}

static void check_vertices(const rb_toks *t, int at, const rl_object *o, int k, const rb_ctx *c, bool closing)
{
    double n, v[3];
    int nv = o->kind == RL_SURF_POLYGON ? o->plane.nverts : o->mesh.nverts;
    const rl_vec3 *vs = o->kind == RL_SURF_POLYGON ? o->plane.verts : o->mesh.verts;
    at = rb_nums(t, at, &n, 1);
    assert_true(at > 0);
    assert_int_equal((int)n, nv + closing);
    for (int i = 0; i < nv + closing; i++) {
        at = rb_nums(t, at, v, 3);
        assert_true(at > 0);
        expect_v3(c, k, "vertex", v, vs[i % nv], 0);
    }
}

/* mesh2: the vertices, and faces fanned into triangles from their first vertex. */
static void check_mesh(const rb_toks *t, int at, const rl_object *o, int k, const rb_ctx *c)
{
    check_vertices(t, rb_find(t, at, "vertex_vectors") + 1, o, k, c, false);
    int i = rb_find(t, at, "face_indices") + 1, ntri = 0;
    double n, tri[3];
    i = rb_nums(t, i, &n, 1);
    for (int f = 0; f < o->mesh.nfaces; f++)
        for (int j = 1; j + 1 < o->mesh.face_len[f]; j++, ntri++) {
            const int *idx = o->mesh.face_idx + o->mesh.face_start[f];
            i = rb_nums(t, i, tri, 3);
            assert_true(i > 0);
            expect_eq(c, k, "face index", tri[0], idx[0], 0);
            expect_eq(c, k, "face index", tri[1], idx[j], 0);
            expect_eq(c, k, "face index", tri[2], idx[j + 1], 0);
        }
    assert_int_equal((int)n, ntri);
}

/* clipped_by: the box exactly, each half-space n o p <= d as plane { n^, d/|n| }. */
static void check_bounds(const rb_toks *t, int at, int end, const rl_object *o, int k, const rb_ctx *c)
{
    const rl_bounds *b = &o->bounds;
    int cl = rb_find(t, at, "clipped_by");
    if (!b->has_box && b->nhalf == 0)
        return;
    assert_true(cl >= 0 && cl < end);
    double v[6];
    if (b->has_box) {
        assert_true(rb_nums(t, rb_find(t, cl, "box") + 1, v, 6) > 0);
        expect_v3(c, k, "box lo", v, b->lo, 0);
        expect_v3(c, k, "box hi", v + 3, b->hi, 0);
    }
    int p = cl;
    for (int h = 0; h < b->nhalf; h++) {
        p = rb_find(t, p + 1, "plane");
        assert_true(p >= 0 && p < end && rb_nums(t, p + 1, v, 4) > 0);
        double l = rl_v3_len(b->half_n[h]);
        expect_v3(c, k, "half-space normal", v, rl_v3_scale(b->half_n[h], 1 / l), 1e-15);
        expect_eq(c, k, "half-space offset", v[3], b->half_d[h] / l, 1e-15);
    }
}

void rb_check_numeric(const rb_toks *t, int at, int end, const rl_scene *s, int k, const rb_ctx *c);

static void check_one(const rb_toks *t, int at, int end, const rl_scene *s, int k, const rb_ctx *c)
{
    const rl_object *o = &s->objects[k];
    const char *kind = t->v[at].s;
    double v[4];
    if (!strcmp(kind, "object"))
        kind = t->v[at += 2].s;
    if (!strcmp(kind, "sphere")) {
        assert_true(o->quadric.form == RL_QUAD_SPHERE && rb_nums(t, at + 1, v, 4) > 0);
        expect_v3(c, k, "sphere centre", v, o->quadric.center, 0);
        expect_eq(c, k, "sphere radius", v[3], o->quadric.radius, 0);
    } else if (!strcmp(kind, "quadric")) {
        check_quadric(t, at + 1, o, k, c);
    } else if (!strcmp(kind, "plane")) {
        rl_vec3 n = rl_v3_norm(o->plane.N);
        assert_true(o->kind == RL_SURF_PLANE && rb_nums(t, at + 1, v, 4) > 0);
        expect_v3(c, k, "plane normal", v, n, 1e-15);
        expect_eq(c, k, "plane offset", v[3], rl_v3_dot(n, o->plane.p0), 1e-15);
    } else if (!strcmp(kind, "polygon")) {
        assert_int_equal(o->kind, RL_SURF_POLYGON);
        check_vertices(t, at + 1, o, k, c, true);
    } else if (!strcmp(kind, "mesh2")) {
        assert_int_equal(o->kind, RL_SURF_POLYHEDRON);
        check_mesh(t, at, o, k, c);
    } else if (!strcmp(kind, "isosurface") || !strcmp(kind, "parametric")) {
        rb_check_numeric(t, at, end, s, k, c);
        return; /* its container is no clipped_by */
    } else {
        return; /* polylines and points: cylinders and spheres of their own */
    }
    check_bounds(t, at, end, o, k, c);
}

int rb_check_objects(const rb_toks *t, const rl_scene *s, const rb_ctx *c)
{
    int n = 0;
    for (int i = rb_find(t, 0, "#declare"); i >= 0; i = rb_find(t, i + 1, "#declare")) {
        if (i + 3 >= t->n || strncmp(t->v[i + 1].s, "RL_obj_", 7))
            continue;
        int k = atoi(t->v[i + 1].s + 7);
        assert_true(k >= 0 && k < s->nobjects);
        int end = rb_find(t, i + 1, "#declare");
        int inst = rb_find(t, i + 1, "object");
        end = end < 0 ? t->n : end;
        check_one(t, i + 3, inst > i + 3 && inst < end && strcmp(t->v[i + 3].s, "object") ? inst : end, s, k, c);
        n++;
    }
    return n;
}
