/* rl_image.h: float images and linear 8/16-bit PNG input and output.
 *
 * Contract: an rl_image holds width x height pixels of `channels` samples
 * each (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA), interleaved, row 0 at the top,
 * as floats in [0,1].  Samples are the stored code values divided by the
 * format maximum (255 or 65535): no gamma or colour transform is applied,
 * whatever gAMA/sRGB/iCCP chunks the file carries, because raylab's passes are
 * rendered with File_Gamma 1.0 and hold linear values.  A 16-bit sample
 * v/65535 survives a float round trip exactly.  Functions that can fail return
 * rl_status and, when d is non-NULL, put a message naming the file in d.
 *
 *   rl_image_create(w, h, ch)             new zeroed image; NULL on bad size
 *                                         or no memory
 *   rl_image_free(img)                    release; NULL does nothing
 *   rl_image_at(img, x, y)                pointer to the first sample of a pixel
 *   rl_image_read_png(path, &img, &info, d)
 *                                         decode an 8- or 16-bit PNG (gray,
 *                                         gray+alpha, RGB, RGBA; palette and
 *                                         1/2/4-bit gray are widened to 8-bit)
 *                                         RL_EIO: cannot open, not a PNG, or
 *                                         truncated/corrupt data; RL_ENOMEM;
 *                                         RL_EINVAL: NULL arguments.
 *                                         On failure *img is NULL.
 *   rl_image_read_rgb16(path, &w, &h, &rgb, d)
 *                                         the same file as 16-bit RGB codes
 *                                         (w*h*3, malloc'd): gray is spread to
 *                                         RGB, alpha dropped, 8-bit codes c
 *                                         become 257 c; what the passes decode
 *   rl_image_write_png(path, img, bits, d)
 *                                         encode with 8 or 16 bits per sample,
 *                                         code = round(v * max); writes a
 *                                         temporary file next to path and
 *                                         renames it over path, so path is
 *                                         either untouched or complete.
 *                                         RL_EINVAL: bits not 8/16, or a
 *                                         sample outside [0,1] or not finite;
 *                                         RL_EIO: create/write/rename failed.
 */
#ifndef RL_IMAGE_H
#define RL_IMAGE_H

#include <stddef.h>

#include "rl_status.h"

typedef struct rl_image {
    int width, height;
    int channels;  /* 1..4: gray, gray+alpha, RGB, RGBA */
    float *data;   /* width * height * channels samples, row-major */
} rl_image;

/* What the file said about itself; filled by rl_image_read_png. */
typedef struct rl_png_info {
    int bit_depth;     /* bits per sample in the file: 1, 2, 4, 8 or 16 */
    int palette;       /* nonzero for a palette (indexed) file */
    double file_gamma; /* value of the gAMA chunk (1.0 for linear files);
                          0 when the file has none.  Never applied. */
    int srgb;          /* nonzero when the file has an sRGB chunk */
} rl_png_info;

/* A new image with every sample 0.  NULL when w or h is not positive,
 * channels is not 1..4, the size overflows, or memory runs out. */
rl_image *rl_image_create(int width, int height, int channels);

/* Release img and its samples; rl_image_free(NULL) does nothing. */
void rl_image_free(rl_image *img);

/* Pointer to sample 0 of pixel (x, y); x, y must be inside the image. */
static inline float *rl_image_at(const rl_image *img, int x, int y)
{
    return img->data + ((size_t)y * (size_t)img->width + (size_t)x)
                           * (size_t)img->channels;
}

/* Decode the PNG at path into a new image (*out, owned by the caller).
 * info may be NULL.  Returns RL_OK, or an error with *out = NULL. */
rl_status rl_image_read_png(const char *path, rl_image **out,
                            rl_png_info *info, rl_diag *d);

rl_status rl_image_read_rgb16(const char *path, int *w, int *h, unsigned short **rgb, rl_diag *d);

/* Encode img into path with bits (8 or 16) per sample, atomically (temporary
 * file in the same directory, then rename).  The file carries gAMA 1.0.
 * The written file has mode 0644. */
rl_status rl_image_write_png(const char *path, const rl_image *img, int bits,
                             rl_diag *d);

#endif
