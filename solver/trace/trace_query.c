/* trace_query.c: the scene queries, steps 2 and 3 of SPEC section 2 over
 * every object, with the undecided spans beside the hits (contract in
 * rl_trace.h).
 *
 * An RL_HIT_UNRESOLVED root is a span [t - err_t, t + err_t] where a root
 * may or may not be: never a hit, always reported.  For a first-hit query
 * only spans that begin before the hit matter (a root there would come
 * first); those after it do not change the answer.  The bound check is not
 * applied to a span (part of it may lie inside), nor t >= tmin unless the
 * whole span is behind.
 */
#include "rl_trace.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "surface_impl.h"
#include "trace_box.h"
#include "trace_bvh.h"

static bool valid(const rl_hit *h)
{
    return rl_hit_valid(h);
}

static void span_add(rl_spans *sp, const rl_hit *h, double tmin)
{
    double t0 = fmax(h->t - h->err_t, -DBL_MAX), t1 = fmin(h->t + h->err_t, DBL_MAX);  /* printable */
    if (!sp || t1 < tmin)
        return;
    rl_span x = {h->obj, t0 < tmin ? tmin : t0, t1};
    if (sp->n < RL_MAX_SPANS) {
        sp->s[sp->n++] = x;
        return;
    }
    rl_span *last = &sp->s[RL_MAX_SPANS - 1];  /* full: grow the last, lose nothing */
    last->t0 = x.t0 < last->t0 ? x.t0 : last->t0;
    last->t1 = x.t1 > last->t1 ? x.t1 : last->t1;
}

/* Keep the spans that begin before t (all when t is +inf), count them. */
static void spans_before(rl_spans *sp, double t, rl_trace_stats *st)
{
    if (!sp)
        return;
    int m = 0;
    for (int i = 0; i < sp->n; i++)
        if (sp->s[i].t0 < t)
            sp->s[m++] = sp->s[i];
    sp->n = m;
    if (st)
        st->undecided += m;
}

static void stats_add(rl_trace_stats *a, const rl_trace_stats *b)
{
    a->evals += b->evals, a->iv_evals += b->iv_evals, a->iters += b->iters, a->steps += b->steps;
    a->divisions += b->divisions, a->starts += b->starts, a->rejected += b->rejected;
    a->unresolved += b->unresolved, a->undecided += b->undecided;
}

/* The hierarchy's first hit (trace_bvh.h), when it gives the loop's whole
 * answer: always without spans; with them only when no object it asked had
 * an undecided root before its hit, so that the loop would report no span
 * either (an object the hierarchy passes by, like one the loop's box test
 * skips, hides none before the hit).  Otherwise false, the counts of the
 * attempt dropped, and the loop answers: its spans and their order are
 * its own.  *done: the answer is in *found. */
static bool first_hit_bvh(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, const unsigned char *set,
                          rl_hit *hit, rl_spans *spans, rl_trace_stats *st, bool *found)
{
    const rl_trace_bvh *b = rl_trace_bvh_of(s, opts);
    if (!b)
        return false;
    rl_trace_stats mine = {0};
    bool unresolved = false;
    rl_hit h;
    *found = rl_trace_bvh_first(s, b, r, opts, set, &h, &unresolved, spans ? &mine : st);
    if (spans && unresolved)
        return false;
    if (*found)
        *hit = h;
    if (spans) {
        spans->n = 0;
        if (st)
            stats_add(st, &mine);
    }
    return true;
}

/* The first valid hit over the objects k with set[k] (set NULL: all). */
static bool first_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, const unsigned char *set,
                      rl_hit *hit, rl_spans *spans, rl_trace_stats *st)
{
    assert(s && hit);
    rl_hit buf[RL_MAX_HITS];
    bool found = false;
    double tmin = opts ? opts->tmin : 0;
    if (first_hit_bvh(s, r, opts, set, hit, spans, st, &found))
        return found;
    if (spans)
        spans->n = 0;
    for (int k = 0; k < s->nobjects; k++) {
        /* an object whose box the ray meets only past the best hit so far
         * cannot come first, nor hide a span before it */
        if ((set && !set[k]) || rl_trace_box_skip(&s->objects[k], r, tmin, found ? hit->t : INFINITY))
            continue;
        int n = rl_object_line_hits(s, k, r, opts, buf, RL_MAX_HITS, st);
        for (int i = 0; i < n; i++) {
            if (buf[i].flags & RL_HIT_UNRESOLVED)
                span_add(spans, &buf[i], tmin);
            if (!valid(&buf[i]))
                continue;
            if (!found || buf[i].t < hit->t) {
                *hit = buf[i];
                found = true;
            }
            break; /* sorted: the first valid root is this object's hit */
        }
    }
    spans_before(spans, found ? hit->t : INFINITY, st);
    return found;
}

bool rl_scene_first_hit_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit,
                              rl_spans *spans, rl_trace_stats *st)
{
    return first_hit(s, r, opts, NULL, hit, spans, st);
}

bool rl_scene_first_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit, rl_trace_stats *st)
{
    return first_hit(s, r, opts, NULL, hit, NULL, st);
}

bool rl_scene_first_hit_in(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, const unsigned char *set,
                           rl_hit *hit, rl_trace_stats *st)
{
    return first_hit(s, r, opts, set, hit, NULL, st);
}

int rl_scene_all_hits(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                      rl_trace_stats *st)
{
    return rl_scene_all_hits_spans(s, r, opts, hits, max, NULL, st);
}

static int cmp_span(const void *a, const void *b)
{
    double ta = ((const rl_span *)a)->t0, tb = ((const rl_span *)b)->t0;
    return ta < tb ? -1 : ta > tb ? 1 : 0;
}

int rl_scene_all_hits_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                            rl_spans *spans, rl_trace_stats *st)
{
    rl_hit buf[RL_MAX_HITS];
    int m = 0;
    /* Every hit: a first-hit shortcut would drop the later ones. */
    rl_trace_opts all = {{0}, 0, false};
    if (opts)
        all = *opts;
    all.first_only = false;
    if (spans)
        spans->n = 0;
    /* An object whose box the line meets only before tmin has no valid hit
     * and nothing undecided to say (its box encloses all it could report),
     * as in the first-hit loop; with many objects the hierarchy marks the
     * ones to ask, in index order as here (mark_buf, or malloc'd). */
    unsigned char mark_buf[256], *mark = NULL;
    const rl_trace_bvh *b = rl_trace_bvh_of(s, &all);
    if (b)
        mark = s->nobjects <= (int)sizeof mark_buf ? mark_buf : malloc((size_t)s->nobjects);
    if (mark)
        rl_trace_bvh_meets(s, b, r, all.tmin, mark);
    for (int k = 0; k < s->nobjects; k++) {
        if (mark ? !mark[k] : rl_trace_box_skip(&s->objects[k], r, all.tmin, INFINITY))
            continue;
        int n = rl_object_line_hits(s, k, r, &all, buf, RL_MAX_HITS, st);
        for (int i = 0; i < n; i++) {
            if (buf[i].flags & RL_HIT_UNRESOLVED)
                span_add(spans, &buf[i], all.tmin);
            else if (valid(&buf[i]) && m < max)
                hits[m++] = buf[i];
            else if (valid(&buf[i]))
                span_add(spans, &buf[i], all.tmin);  /* the list is full: say where the rest is */
        }
    }
    if (mark != mark_buf)
        free(mark);
    rl_hits_sort(hits, m);
    if (spans)
        qsort(spans->s, (size_t)spans->n, sizeof spans->s[0], cmp_span);
    spans_before(spans, INFINITY, st);
    return m;
}
