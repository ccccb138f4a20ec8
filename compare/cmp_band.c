/* cmp_band.c: the silhouette band (contract in cmp_band.h). */
#include "cmp_band.h"

#include <stdbool.h>
#include <stdlib.h>

static bool near_set(const rl_mask *m, int x, int y)
{
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
            int u = x + dx, v = y + dy;
            if (u >= 0 && u < m->width && v >= 0 && v < m->height && m->data[(size_t)v * m->width + u])
                return true;
        }
    return false;
}

void rl_cmp_band_merge(rl_mask *band, const rl_mask *pov_band)
{
    int w = band->width, h = band->height;
    unsigned char *add = calloc((size_t)w * h, 1);
    for (int y = 0; add && y < h; y++)
        for (int x = 0; x < w; x++)
            add[(size_t)y * w + x] = pov_band->data[(size_t)y * w + x] && near_set(band, x, y);
    for (size_t i = 0; add && i < (size_t)w * h; i++)
        band->data[i] |= add[i];
    if (!add) /* no memory: the wider band, which can hide but never invent a disagreement */
        for (size_t i = 0; i < (size_t)w * h; i++)
            band->data[i] |= pov_band->data[i];
    free(add);
}
