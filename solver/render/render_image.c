/* render_image.c: every pixel of the view, in parallel over square tiles
 * (OpenMP, dynamic schedule: tiles over glass cost more than sky).  Each
 * pixel is computed by rl_render_pixel alone, so the image is the same for
 * every thread count and schedule. */
#include <stddef.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "rl_render.h"

#define TILE 16

rl_status rl_render_image(const rl_render_scene *rs, const rl_render_opts *o, float *rgb, uint64_t *sig)
{
    int w = rs->view.w, h = rs->view.h;
    if (w <= 0 || h <= 0 || !rgb || o->depth < 1 || !(o->threshold >= 0) || !(o->absorb >= 0))
        return RL_EINVAL;
    int tx = (w + TILE - 1) / TILE, ty = (h + TILE - 1) / TILE, ntiles = tx * ty;
    long done = 0;   /* pixels finished, for the progress line */
#ifdef _OPENMP
    int nthreads = o->threads > 0 ? o->threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
#endif
    for (int k = 0; k < ntiles; k++) {
        int x0 = (k % tx) * TILE, y0 = (k / tx) * TILE;
        int x1 = x0 + TILE < w ? x0 + TILE : w, y1 = y0 + TILE < h ? y0 + TILE : h;
        for (int j = y0; j < y1; j++)
            for (int i = x0; i < x1; i++) {
                size_t at = (size_t)j * (size_t)w + (size_t)i;
                rl_vec3 c = rl_render_pixel(rs, i, j, o, NULL, sig ? &sig[at] : NULL);
                rgb[3 * at] = (float)c.x;
                rgb[3 * at + 1] = (float)c.y;
                rgb[3 * at + 2] = (float)c.z;
            }
        long now;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
        now = done += (long)(x1 - x0) * (y1 - y0);
        if (o->progress) {
#ifdef _OPENMP
#pragma omp critical(rl_render_progress)
#endif
            o->progress(o->progress_ctx, (int)(now / w), h);
        }
    }
#ifdef _OPENMP
    /* The pool's threads would spin on after the image, waiting for the
     * next parallel region, while the caller goes on alone (the PNG's
     * compression): libgomp's default spin took 5 % of Example 1.7's CPU
     * time and 3 % of 1.8's.  Released, they cost a thread start at the
     * next render.  Not inside an enclosing parallel region: those
     * threads are not this render's to free. */
    if (!omp_in_parallel())
        omp_pause_resource_all(omp_pause_soft);
#endif
    return RL_OK;
}
