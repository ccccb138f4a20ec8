/* param_heap.h: a binary min-heap of structs by the lowest t of their
 * x[0] (private to solver/param/).
 *
 *   HEAP_OF(name, T, MAX)   defines the type `name` {T *b, *first; size_t
 *                           n, cap} and
 *   name_push(h, &x)        false when it would grow past MAX entries or
 *                           memory is out (h unchanged)
 *   name_pop(h, &out)       the entry with the lowest x[0].lo; h->n > 0
 *   name_free(h)            frees what outgrew `first`
 *
 * The heap starts in the caller's `first` (cap entries, not cleared) and
 * moves to the heap only when it outgrows it: most rays keep a few dozen
 * entries waiting, and a malloc and free a ray were 1 % of a render.  A
 * macro, not one heap of void *: the entries are moved by assignment, a
 * struct of 32 or 64 bytes at a time (param_interval.c's nodes and boxes).
 */
#ifndef PARAM_HEAP_H
#define PARAM_HEAP_H

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define HEAP_OF(name, T, MAX)                                                                \
    typedef struct name {                                                                 \
        T *b, *first;                                                                     \
        size_t n, cap;                                                                    \
    } name;                                                                               \
                                                                                          \
    static bool name##_push(name *h, const T *x)                                          \
    {                                                                                     \
        if (h->n == h->cap) {                                                             \
            size_t cap = 2 * h->cap;                                                      \
            if (cap > (MAX))                                                              \
                return false;                                                             \
            T *nb = h->b == h->first ? malloc(cap * sizeof *nb) : realloc(h->b, cap * sizeof *nb); \
            if (!nb)                                                                      \
                return false;                                                             \
            if (h->b == h->first)                                                         \
                memcpy(nb, h->first, h->n * sizeof *nb);                                  \
            h->b = nb;                                                                    \
            h->cap = cap;                                                                 \
        }                                                                                 \
        size_t i = h->n++;                                                                \
        while (i > 0) {                                                                   \
            size_t p = (i - 1) / 2;                                                       \
            if (h->b[p].x[0].lo <= x->x[0].lo)                                            \
                break;                                                                    \
            h->b[i] = h->b[p];                                                            \
            i = p;                                                                        \
        }                                                                                 \
        h->b[i] = *x;                                                                     \
        return true;                                                                      \
    }                                                                                     \
                                                                                          \
    static void name##_pop(name *h, T *out)                                               \
    {                                                                                     \
        *out = h->b[0];                                                                   \
        T last = h->b[--h->n];                                                            \
        size_t i = 0;                                                                     \
        for (;;) {                                                                        \
            size_t l = 2 * i + 1, r = l + 1, m = i;                                       \
            double key = last.x[0].lo;                                                    \
            if (l < h->n && h->b[l].x[0].lo < key)                                        \
                m = l, key = h->b[l].x[0].lo;                                             \
            if (r < h->n && h->b[r].x[0].lo < key)                                        \
                m = r;                                                                    \
            if (m == i)                                                                   \
                break;                                                                    \
            h->b[i] = h->b[m];                                                            \
            i = m;                                                                        \
        }                                                                                 \
        if (h->n)                                                                         \
            h->b[i] = last;                                                               \
    }                                                                                     \
                                                                                          \
    static void name##_free(name *h)                                                      \
    {                                                                                     \
        if (h->b != h->first)                                                             \
            free(h->b);                                                                   \
    }

#endif
