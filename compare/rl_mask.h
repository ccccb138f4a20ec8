/* rl_mask.h: binary masks and the metrics compare reports on them.
 *
 * Contract: an rl_mask is width x height bytes, 1 = set, 0 = clear, row 0 at
 * the top.  Two masks given to one function must have the same size, else
 * RL_EINVAL.  Distances are in pixels between pixel centres.
 *
 *   rl_mask_create(w, h)                 new all-clear mask; NULL on bad size
 *   rl_mask_free(m)                      release; NULL does nothing
 *   rl_mask_count(m)                     number of set pixels
 *   rl_mask_from_image(img, ch, t, inv, &m, d)
 *                                        set where sample > t (inv: <= t);
 *                                        ch < 0 uses the largest colour
 *                                        (non-alpha) sample of the pixel
 *   rl_mask_iou(a, b, &ov, d)            counts of both/only-A/only-B and
 *                                        IoU = both / (both + only A + only B);
 *                                        1 when both masks are empty
 *   rl_mask_outline(m, &out, d)          boundary pixels: set pixels with a
 *                                        clear 4-neighbour inside the image
 *                                        (the image edge is not a boundary)
 *   rl_mask_edt(m, dist2, d)             exact squared Euclidean distance of
 *                                        every pixel to the nearest set pixel
 *                                        (Felzenszwalb-Huttenlocher); INFINITY
 *                                        everywhere when m is empty
 *   rl_mask_outline_distance(a, b, &od, d)
 *                                        distances from A's outline to B's and
 *                                        back: mean and max per direction and
 *                                        both together; INFINITY when exactly
 *                                        one outline is empty, 0 when both are
 *   rl_mask_band(ids, w, h, &out, d)     silhouette band: pixels with an
 *                                        8-neighbour of a different id
 *   rl_mask_band_image(img, &out, d)     the same with pixel tuples as ids
 *                                        (equal when every channel is equal)
 *   rl_mask_diff_image(a, b, &img, d)    RGB report image: red only A, green
 *                                        only B, grey (0.5) both, black neither
 *
 * Functions returning rl_status give RL_OK, RL_EINVAL (NULL argument, size
 * mismatch, bad channel) or RL_ENOMEM; on failure an output pointer is NULL.
 */
#ifndef RL_MASK_H
#define RL_MASK_H

#include <stddef.h>

#include "rl_image.h"
#include "rl_status.h"

typedef struct rl_mask {
    int width, height;
    unsigned char *data; /* width * height bytes, 0 or 1 */
} rl_mask;

typedef struct rl_mask_overlap {
    long both, only_a, only_b, neither; /* pixel counts */
    double iou;                         /* both / (both + only_a + only_b) */
} rl_mask_overlap;

typedef struct rl_outline_dist {
    long n_a, n_b;           /* outline pixels of A and of B */
    double mean_ab, max_ab;  /* over A's outline: distance to B's outline */
    double mean_ba, max_ba;  /* over B's outline: distance to A's outline */
    double mean, max;        /* over both outlines together (symmetric) */
} rl_outline_dist;

rl_mask *rl_mask_create(int width, int height);
void rl_mask_free(rl_mask *m);
long rl_mask_count(const rl_mask *m);

rl_status rl_mask_from_image(const rl_image *img, int channel,
                             float threshold, int invert, rl_mask **out,
                             rl_diag *d);

rl_status rl_mask_iou(const rl_mask *a, const rl_mask *b, rl_mask_overlap *ov,
                      rl_diag *d);

rl_status rl_mask_outline(const rl_mask *m, rl_mask **out, rl_diag *d);

/* dist2 has width * height entries, filled row-major. */
rl_status rl_mask_edt(const rl_mask *m, double *dist2, rl_diag *d);

rl_status rl_mask_outline_distance(const rl_mask *a, const rl_mask *b,
                                   rl_outline_dist *od, rl_diag *d);

/* ids has w * h entries, row-major. */
rl_status rl_mask_band(const int *ids, int width, int height, rl_mask **out,
                       rl_diag *d);
rl_status rl_mask_band_image(const rl_image *img, rl_mask **out, rl_diag *d);

rl_status rl_mask_diff_image(const rl_mask *a, const rl_mask *b,
                             rl_image **out, rl_diag *d);

#endif
