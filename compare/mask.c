/* mask.c: binary masks, overlap, outlines, exact distance transform.
 *
 * The distance transform is Felzenszwalb and Huttenlocher's ("Distance
 * Transforms of Sampled Functions", Theory of Computing 8, 2012): the squared
 * distance is separable, so a 1-D transform (lower envelope of parabolas
 * rooted at the feature pixels) runs down every column and then along every
 * row.  Inputs are integers and every intersection abscissa is a quotient of
 * integers, so the result equals the brute-force minimum exactly: an integer
 * quotient is exact in double, a non-integer one is at least 1/(2n) away from
 * the integer it is compared with.
 */
#include "rl_mask.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

rl_mask *rl_mask_create(int width, int height)
{
    if (width <= 0 || height <= 0)
        return NULL;
    size_t n = (size_t)width * (size_t)height;
    if (n / (size_t)width != (size_t)height || n > SIZE_MAX / sizeof(double))
        return NULL;
    rl_mask *m = malloc(sizeof *m);
    if (!m)
        return NULL;
    m->data = calloc(n, 1);
    if (!m->data) {
        free(m);
        return NULL;
    }
    m->width = width;
    m->height = height;
    return m;
}

void rl_mask_free(rl_mask *m)
{
    if (!m)
        return;
    free(m->data);
    free(m);
}

static size_t npix(const rl_mask *m)
{
    return (size_t)m->width * (size_t)m->height;
}

long rl_mask_count(const rl_mask *m)
{
    long n = 0;
    if (!m)
        return 0;
    for (size_t i = 0; i < npix(m); i++)
        n += m->data[i] != 0;
    return n;
}

static rl_status check_pair(const rl_mask *a, const rl_mask *b,
                            const char *fn, rl_diag *d)
{
    if (!a || !b) {
        rl_diag_set(d, 0, 0, "%s: NULL mask", fn);
        return RL_EINVAL;
    }
    if (a->width != b->width || a->height != b->height) {
        rl_diag_set(d, 0, 0, "%s: masks differ in size (%dx%d vs %dx%d)", fn,
                    a->width, a->height, b->width, b->height);
        return RL_EINVAL;
    }
    return RL_OK;
}

static rl_status new_mask(int w, int h, rl_mask **out, const char *fn,
                          rl_diag *d)
{
    *out = rl_mask_create(w, h);
    if (!*out) {
        rl_diag_set(d, 0, 0, "%s: out of memory", fn);
        return RL_ENOMEM;
    }
    return RL_OK;
}

rl_status rl_mask_from_image(const rl_image *img, int channel,
                             float threshold, int invert, rl_mask **out,
                             rl_diag *d)
{
    if (out)
        *out = NULL;
    if (!img || !out) {
        rl_diag_set(d, 0, 0, "rl_mask_from_image: NULL argument");
        return RL_EINVAL;
    }
    if (channel >= img->channels) {
        rl_diag_set(d, 0, 0, "rl_mask_from_image: channel %d of a %d-channel "
                    "image", channel, img->channels);
        return RL_EINVAL;
    }
    rl_status st = new_mask(img->width, img->height, out,
                            "rl_mask_from_image", d);
    if (st != RL_OK)
        return st;
    /* Colour channels: all but the alpha of gray+alpha and RGBA. */
    int ncolour = img->channels == 2 || img->channels == 4 ? img->channels - 1
                                                           : img->channels;
    size_t n = npix(*out);
    for (size_t i = 0; i < n; i++) {
        const float *px = img->data + i * (size_t)img->channels;
        float v;
        if (channel >= 0) {
            v = px[channel];
        } else {
            v = px[0];
            for (int c = 1; c < ncolour; c++)
                v = px[c] > v ? px[c] : v;
        }
        int set = v > threshold;
        (*out)->data[i] = (unsigned char)(invert ? !set : set);
    }
    return RL_OK;
}

rl_status rl_mask_iou(const rl_mask *a, const rl_mask *b, rl_mask_overlap *ov,
                      rl_diag *d)
{
    rl_status st = check_pair(a, b, "rl_mask_iou", d);
    if (st != RL_OK)
        return st;
    if (!ov) {
        rl_diag_set(d, 0, 0, "rl_mask_iou: NULL output");
        return RL_EINVAL;
    }
    memset(ov, 0, sizeof *ov);
    for (size_t i = 0; i < npix(a); i++) {
        int x = a->data[i] != 0, y = b->data[i] != 0;
        if (x && y)
            ov->both++;
        else if (x)
            ov->only_a++;
        else if (y)
            ov->only_b++;
        else
            ov->neither++;
    }
    long uni = ov->both + ov->only_a + ov->only_b;
    ov->iou = uni ? (double)ov->both / (double)uni : 1.0;
    return RL_OK;
}

rl_status rl_mask_outline(const rl_mask *m, rl_mask **out, rl_diag *d)
{
    if (out)
        *out = NULL;
    if (!m || !out) {
        rl_diag_set(d, 0, 0, "rl_mask_outline: NULL argument");
        return RL_EINVAL;
    }
    rl_status st = new_mask(m->width, m->height, out, "rl_mask_outline", d);
    if (st != RL_OK)
        return st;
    int w = m->width, h = m->height;
    for (int y = 0; y < h; y++) {
        const unsigned char *r = m->data + (size_t)y * (size_t)w;
        for (int x = 0; x < w; x++) {
            if (!r[x])
                continue;
            int edge = (x > 0 && !r[x - 1]) || (x + 1 < w && !r[x + 1])
                       || (y > 0 && !r[x - w])
                       || (y + 1 < h && !r[x + w]);
            (*out)->data[(size_t)y * (size_t)w + (size_t)x] =
                (unsigned char)edge;
        }
    }
    return RL_OK;
}

/* 1-D squared distance transform of f (n samples, stride apart; INFINITY =
 * no feature) into g, using scratch v (n ints) and z (n + 1 doubles).
 * g[q] = min over p of (q - p)^2 + f[p]. */
static void edt_1d(const double *f, double *g, size_t stride, int n, int *v,
                   double *z)
{
    int k = -1;
    for (int q = 0; q < n; q++) {
        double fq = f[(size_t)q * stride];
        if (isinf(fq))
            continue;
        if (k < 0) {
            k = 0;
            v[0] = q;
            z[0] = -INFINITY;
            z[1] = INFINITY;
            continue;
        }
        double s;
        for (;;) {
            int p = v[k];
            double fp = f[(size_t)p * stride];
            s = ((fq + (double)q * q) - (fp + (double)p * p))
                / (2.0 * (double)(q - p));
            if (s > z[k])
                break;
            k--; /* z[0] = -inf ends this loop at k = 0 */
        }
        k++;
        v[k] = q;
        z[k] = s;
        z[k + 1] = INFINITY;
    }
    if (k < 0) {
        for (int q = 0; q < n; q++)
            g[(size_t)q * stride] = INFINITY;
        return;
    }
    k = 0;
    for (int q = 0; q < n; q++) {
        while (z[k + 1] < (double)q)
            k++;
        double dq = (double)(q - v[k]);
        g[(size_t)q * stride] = dq * dq + f[(size_t)v[k] * stride];
    }
}

rl_status rl_mask_edt(const rl_mask *m, double *dist2, rl_diag *d)
{
    if (!m || !dist2) {
        rl_diag_set(d, 0, 0, "rl_mask_edt: NULL argument");
        return RL_EINVAL;
    }
    int w = m->width, h = m->height;
    int n = w > h ? w : h;
    size_t np = npix(m);
    double *col = malloc(np * sizeof *col);
    int *v = malloc((size_t)n * sizeof *v);
    double *z = malloc(((size_t)n + 1) * sizeof *z);
    if (!col || !v || !z) {
        free(col);
        free(v);
        free(z);
        rl_diag_set(d, 0, 0, "rl_mask_edt: out of memory");
        return RL_ENOMEM;
    }
    for (size_t i = 0; i < np; i++)
        dist2[i] = m->data[i] ? 0.0 : INFINITY;
    /* Columns: dist2 -> col; rows: col -> dist2. */
    for (int x = 0; x < w; x++)
        edt_1d(dist2 + x, col + x, (size_t)w, h, v, z);
    for (int y = 0; y < h; y++)
        edt_1d(col + (size_t)y * (size_t)w, dist2 + (size_t)y * (size_t)w, 1,
               w, v, z);
    free(col);
    free(v);
    free(z);
    return RL_OK;
}

/* Sum and max over the set pixels of `from` of sqrt(dist2). */
static void directed(const rl_mask *from, const double *dist2, double *sum,
                     double *max)
{
    *sum = 0.0;
    *max = 0.0;
    for (size_t i = 0; i < npix(from); i++) {
        if (!from->data[i])
            continue;
        double e = sqrt(dist2[i]);
        *sum += e;
        if (e > *max)
            *max = e;
    }
}

rl_status rl_mask_outline_distance(const rl_mask *a, const rl_mask *b,
                                   rl_outline_dist *od, rl_diag *d)
{
    rl_status st = check_pair(a, b, "rl_mask_outline_distance", d);
    if (st != RL_OK)
        return st;
    if (!od) {
        rl_diag_set(d, 0, 0, "rl_mask_outline_distance: NULL output");
        return RL_EINVAL;
    }
    memset(od, 0, sizeof *od);
    rl_mask *oa = NULL, *ob = NULL;
    double *da = NULL, *db = NULL;
    if ((st = rl_mask_outline(a, &oa, d)) != RL_OK
        || (st = rl_mask_outline(b, &ob, d)) != RL_OK)
        goto out;
    od->n_a = rl_mask_count(oa);
    od->n_b = rl_mask_count(ob);
    if (od->n_a == 0 || od->n_b == 0) {
        /* Nothing to measure from, or nothing to measure to. */
        double e = od->n_a == od->n_b ? 0.0 : INFINITY;
        od->mean_ab = od->max_ab = od->n_a ? e : 0.0;
        od->mean_ba = od->max_ba = od->n_b ? e : 0.0;
        od->mean = od->max = e;
        goto out;
    }
    da = malloc(npix(a) * sizeof *da);
    db = malloc(npix(a) * sizeof *db);
    if (!da || !db) {
        rl_diag_set(d, 0, 0, "rl_mask_outline_distance: out of memory");
        st = RL_ENOMEM;
        goto out;
    }
    if ((st = rl_mask_edt(oa, da, d)) != RL_OK
        || (st = rl_mask_edt(ob, db, d)) != RL_OK)
        goto out;
    double sab, sba;
    directed(oa, db, &sab, &od->max_ab);
    directed(ob, da, &sba, &od->max_ba);
    od->mean_ab = sab / (double)od->n_a;
    od->mean_ba = sba / (double)od->n_b;
    od->mean = (sab + sba) / (double)(od->n_a + od->n_b);
    od->max = od->max_ab > od->max_ba ? od->max_ab : od->max_ba;
out:
    rl_mask_free(oa);
    rl_mask_free(ob);
    free(da);
    free(db);
    return st;
}

/* Mark pixels having an 8-neighbour for which differ(i, j) is true. */
typedef int (*differ_fn)(const void *ctx, size_t i, size_t j);

static void band_fill(rl_mask *m, differ_fn differ, const void *ctx)
{
    int w = m->width, h = m->height;
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * (size_t)w + (size_t)x;
            int mark = 0;
            for (int dy = -1; dy <= 1 && !mark; dy++) {
                int yy = y + dy;
                if (yy < 0 || yy >= h)
                    continue;
                for (int dx = -1; dx <= 1 && !mark; dx++) {
                    int xx = x + dx;
                    if (xx < 0 || xx >= w || (dx == 0 && dy == 0))
                        continue;
                    mark = differ(ctx, i, (size_t)yy * (size_t)w + (size_t)xx);
                }
            }
            m->data[i] = (unsigned char)mark;
        }
    }
}

static int differ_ids(const void *ctx, size_t i, size_t j)
{
    const int *ids = ctx;
    return ids[i] != ids[j];
}

static int differ_pixels(const void *ctx, size_t i, size_t j)
{
    const rl_image *img = ctx;
    size_t c = (size_t)img->channels;
    for (size_t k = 0; k < c; k++)
        if (img->data[i * c + k] != img->data[j * c + k])
            return 1;
    return 0;
}

rl_status rl_mask_band(const int *ids, int width, int height, rl_mask **out,
                       rl_diag *d)
{
    if (out)
        *out = NULL;
    if (!ids || !out || width <= 0 || height <= 0) {
        rl_diag_set(d, 0, 0, "rl_mask_band: bad argument");
        return RL_EINVAL;
    }
    rl_status st = new_mask(width, height, out, "rl_mask_band", d);
    if (st == RL_OK)
        band_fill(*out, differ_ids, ids);
    return st;
}

rl_status rl_mask_band_image(const rl_image *img, rl_mask **out, rl_diag *d)
{
    if (out)
        *out = NULL;
    if (!img || !out) {
        rl_diag_set(d, 0, 0, "rl_mask_band_image: NULL argument");
        return RL_EINVAL;
    }
    rl_status st = new_mask(img->width, img->height, out,
                            "rl_mask_band_image", d);
    if (st == RL_OK)
        band_fill(*out, differ_pixels, img);
    return st;
}

rl_status rl_mask_diff_image(const rl_mask *a, const rl_mask *b,
                             rl_image **out, rl_diag *d)
{
    if (out)
        *out = NULL;
    rl_status st = check_pair(a, b, "rl_mask_diff_image", d);
    if (st != RL_OK)
        return st;
    if (!out) {
        rl_diag_set(d, 0, 0, "rl_mask_diff_image: NULL output");
        return RL_EINVAL;
    }
    *out = rl_image_create(a->width, a->height, 3);
    if (!*out) {
        rl_diag_set(d, 0, 0, "rl_mask_diff_image: out of memory");
        return RL_ENOMEM;
    }
    for (size_t i = 0; i < npix(a); i++) {
        float *px = (*out)->data + 3 * i;
        int x = a->data[i] != 0, y = b->data[i] != 0;
        if (x && y)
            px[0] = px[1] = px[2] = 0.5f;
        else if (x)
            px[0] = 1.0f;
        else if (y)
            px[1] = 1.0f;
    }
    return RL_OK;
}
