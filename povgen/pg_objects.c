/* pg_objects.c: one SDL shape per scene object, declared RL_obj_K (the
 * scene's name goes into a comment only).  What each kind writes is its
 * entry in pg_kinds[] (pg_shapes.c); the accuracy, containers and gradient
 * bounds of the numeric kinds are decided here, once, for povgen and
 * compare alike. */
#include "pg_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_surface.h"

bool rl_povgen_extent(const rl_scene *s, rl_vec3 *lo, rl_vec3 *hi)
{
    rl_vec3 l = rl_v3(INFINITY, INFINITY, INFINITY), h = rl_v3(-INFINITY, -INFINITY, -INFINITY);
    bool any = false;
    for (int k = 0; k < s->nobjects; k++) {
        rl_vec3 a, b;
        if (!rl_object_box(&s->objects[k], &a, &b))
            continue;
        l = rl_v3(fmin(l.x, a.x), fmin(l.y, a.y), fmin(l.z, a.z));
        h = rl_v3(fmax(h.x, b.x), fmax(h.y, b.y), fmax(h.z, b.z));
        any = true;
    }
    if (!any) {
        rl_vec3 c = s->camera.present ? s->camera.look_at : rl_v3(0, 0, 0);
        l = rl_v3_sub(c, rl_v3(1, 1, 1));
        h = rl_v3_add(c, rl_v3(1, 1, 1));
    }
    *lo = l;
    *hi = h;
    return any;
}

rl_status rl_povgen_max_gradient(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *out)
{
    return rl_surface_type_of(o->kind)->grad_bound(o, lo, hi, out) ? RL_OK : RL_EINVAL;
}

double rl_povgen_accuracy(const rl_scene *s, int k, bool picture)
{
    const rl_object *obj = &s->objects[k];
    if (rl_surface_type_of(obj->kind)->family == RL_FAMILY_CLOSED)
        return 0;
    double eps = obj->pov.accuracy > 0  ? obj->pov.accuracy
                 : obj->solve.eps > 0   ? obj->solve.eps
                 : s->defaults.eps > 0  ? s->defaults.eps
                                        : 1e-6;
    /* a picture needs no more than POV-Ray's default (five times faster
     * on a parametric than 1e-6); the data passes keep the scene's */
    if (picture)
        return fmax(eps, 1e-3);
    if (obj->pov.accuracy > 0)
        return obj->pov.accuracy;
    /* POV-Ray's parametric keeps its (u, v) patches on a 32-deep stack with
     * no depth check: below 1e-6 it overruns (docs/povgen.md) */
    if (obj->kind == RL_SURF_PARAMETRIC && eps < 1e-6)
        eps = 1e-6;
    return fmin(eps, 1e-3);
}

/* Print an expression; refuse anything that is not the text of a POV-Ray
 * function (defence in depth: the printer works from the tree). */
bool pg_expr(pg_out *o, const rl_object *obj, const rl_expr *e, const char *const *names)
{
    char small[512];
    size_t n = rl_expr_print_pov(e, names, small, sizeof small);
    char *buf = small;
    if (n >= sizeof small) {
        buf = malloc(n + 1);
        if (!buf) {
            pg_fail(o, RL_ENOMEM, obj, "out of memory");
            return false;
        }
        rl_expr_print_pov(e, names, buf, n + 1);
    }
    bool ok = n > 0;
    for (size_t i = 0; i < n && ok; i++) {
        char c = buf[i];
        ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || strchr(" .,+-*/^()_", c);
    }
    if (ok)
        pg_printf(o, "%s", buf);
    else
        pg_fail(o, RL_EINVAL, obj, "expression does not print as a POV-Ray function");
    if (buf != small)
        free(buf);
    return ok;
}

void pg_box(pg_out *o, rl_vec3 lo, rl_vec3 hi)
{
    pg_printf(o, "box { ");
    pg_vec(o, lo);
    pg_printf(o, ", ");
    pg_vec(o, hi);
    pg_printf(o, " }");
}

/* clipped_by for psi: the box (unless `skip_box`: the container is it) and
 * each half-space n o p <= d as a POV plane (inside: n o p < d). */
void pg_clip(pg_out *o, const rl_bounds *b, bool skip_box)
{
    int n = b->nhalf + (b->has_box && !skip_box);
    if (n == 0)
        return;
    pg_printf(o, "  clipped_by { %s", n > 1 ? "intersection { " : "");
    if (b->has_box && !skip_box)
        pg_box(o, b->lo, b->hi);
    for (int i = 0; i < b->nhalf; i++) {
        double l = rl_v3_len(b->half_n[i]);
        if (!(l > 0)) {
            pg_fail(o, RL_EINVAL, NULL, "half-space with a zero normal");
            return;
        }
        pg_printf(o, " plane { ");
        pg_vec(o, rl_v3_scale(b->half_n[i], 1 / l));
        pg_printf(o, ", ");
        pg_num(o, b->half_d[i] / l);
        pg_printf(o, " }");
    }
    pg_printf(o, "%s }\n", n > 1 ? " }" : "");
}

/* The container POV-Ray searches: the object's box, else (implicit) the
 * scene's extent; parametric boxes padded past POV-Ray's -accuracy offset. */
static bool container(pg_out *o, const rl_object *obj, double acc, rl_vec3 *lo, rl_vec3 *hi)
{
    if (!rl_object_box(obj, lo, hi) && (obj->kind != RL_SURF_IMPLICIT || !rl_povgen_extent(o->s, lo, hi))) {
        pg_fail(o, RL_EINVAL, obj, "needs a bounding box for POV-Ray's container");
        return false;
    }
    if (obj->kind == RL_SURF_PARAMETRIC && !obj->bounds.has_box) {
        double pad = 2 * acc + 1e-9 * rl_v3_len(rl_v3_sub(*hi, *lo));
        *lo = rl_v3_sub(*lo, rl_v3(pad, pad, pad));
        *hi = rl_v3_add(*hi, rl_v3(pad, pad, pad));
    }
    return true;
}

bool pg_numeric_setup(pg_out *o, int k, pg_numeric *n)
{
    const rl_object *obj = &o->s->objects[k];
    n->acc = rl_povgen_accuracy(o->s, k, o->picture);
    if (!container(o, obj, n->acc, &n->lo, &n->hi))
        return false;
    if (rl_povgen_max_gradient(obj, n->lo, n->hi, &n->grad) != RL_OK) {
        pg_fail(o, RL_EINVAL, obj, "cannot bound the gradient over the container (the interval enclosure is not finite)");
        return false;
    }
    return true;
}

void pg_declare_objects(pg_out *o)
{
    for (int k = 0; k < o->s->nobjects && o->st == RL_OK; k++) {
        const rl_object *obj = &o->s->objects[k];
        char line[160];
        snprintf(line, sizeof line, "object %d: %s (line %d)", k, obj->name, obj->line);
        pg_comment(o, line);
        pg_kinds[obj->kind].declare(o, k, obj);
    }
}
