/* image.c: float images, linear PNG decoding and atomic PNG encoding.
 *
 * libpng reports errors by longjmp.  Each libpng call sequence runs in a
 * helper that owns the setjmp; every resource it may need to release lives in
 * a context struct owned by the caller, so nothing the helper touches after
 * setjmp is an automatic variable of the function that called setjmp (whose
 * values C leaves indeterminate after longjmp).  The caller frees whatever the
 * context holds, on success and failure alike.
 */
#include "rl_image.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

rl_image *rl_image_create(int width, int height, int channels)
{
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
        return NULL;
    size_t n = (size_t)width * (size_t)height;
    if (n / (size_t)width != (size_t)height || n > SIZE_MAX / sizeof(float) / 4)
        return NULL;
    rl_image *img = malloc(sizeof *img);
    if (!img)
        return NULL;
    img->data = calloc(n * (size_t)channels, sizeof(float));
    if (!img->data) {
        free(img);
        return NULL;
    }
    img->width = width;
    img->height = height;
    img->channels = channels;
    return img;
}

void rl_image_free(rl_image *img)
{
    if (!img)
        return;
    free(img->data);
    free(img);
}

/* libpng error and warning hooks: keep the first error text, drop warnings
 * (a CRC warning on an ancillary chunk is not our business). */
typedef struct png_msg {
    char text[200];
} png_msg;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_msg *m = png_get_error_ptr(png);
    if (m && !m->text[0])
        snprintf(m->text, sizeof m->text, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* ---------------------------------------------------------------- reading */

typedef struct read_ctx {
    FILE *fp;
    png_structp png;
    png_infop info;
    png_bytep buf;      /* decoded bytes, rows back to back */
    png_bytepp rows;    /* row pointers into buf */
    rl_image *img;
    png_msg msg;
    int oom;            /* allocation failure (as opposed to bad data) */
} read_ctx;

/* Run libpng over c->fp; returns 0 on success, nonzero after a libpng error
 * or an allocation failure.  On success c->img holds the decoded image. */
static int read_run(read_ctx *c, rl_png_info *pi)
{
    if (setjmp(png_jmpbuf(c->png)))
        return 1;

    png_init_io(c->png, c->fp);
    png_set_sig_bytes(c->png, 8);
    png_read_info(c->png, c->info);

    png_uint_32 w, h;
    int depth, ctype, interlace;
    png_get_IHDR(c->png, c->info, &w, &h, &depth, &ctype, &interlace, NULL,
                 NULL);
    if (pi) {
        double g = 0.0;
        pi->bit_depth = depth;
        pi->palette = ctype == PNG_COLOR_TYPE_PALETTE;
        pi->file_gamma = png_get_gAMA(c->png, c->info, &g) ? g : 0.0;
        int intent;
        pi->srgb = png_get_sRGB(c->png, c->info, &intent) != 0;
    }

    /* Widen to 8 bits for palette and low-bit gray; keep 16 bits as they
     * are (big-endian in the rows, decoded below).  No gamma call is made,
     * so libpng passes code values through. */
    if (ctype == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(c->png);
    if (ctype == PNG_COLOR_TYPE_GRAY && depth < 8)
        png_set_expand_gray_1_2_4_to_8(c->png);
    if (png_get_valid(c->png, c->info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(c->png);
    png_set_interlace_handling(c->png);
    png_read_update_info(c->png, c->info);

    int channels = png_get_channels(c->png, c->info);
    int odepth = png_get_bit_depth(c->png, c->info);
    size_t rowbytes = png_get_rowbytes(c->png, c->info);
    if (w > INT32_MAX || h > INT32_MAX || channels < 1 || channels > 4
        || (odepth != 8 && odepth != 16)) {
        snprintf(c->msg.text, sizeof c->msg.text,
                 "unsupported layout (%d channels, %d bits)", channels, odepth);
        return 1;
    }
    if (rowbytes != (size_t)w * (size_t)channels * (size_t)(odepth / 8)) {
        snprintf(c->msg.text, sizeof c->msg.text, "unexpected row size");
        return 1;
    }

    c->img = rl_image_create((int)w, (int)h, channels);
    if (!c->img || (size_t)h > SIZE_MAX / rowbytes) {
        c->oom = 1;
        return 1;
    }
    c->buf = malloc(rowbytes * (size_t)h);
    c->rows = malloc(sizeof *c->rows * (size_t)h);
    if (!c->buf || !c->rows) {
        c->oom = 1;
        return 1;
    }
    for (png_uint_32 y = 0; y < h; y++)
        c->rows[y] = c->buf + (size_t)y * rowbytes;
    png_read_image(c->png, c->rows);
    png_read_end(c->png, NULL);

    size_t n = (size_t)w * (size_t)h * (size_t)channels;
    float *dst = c->img->data;
    if (odepth == 16) {
        for (size_t i = 0; i < n; i++) {
            unsigned v = ((unsigned)c->buf[2 * i] << 8) | c->buf[2 * i + 1];
            dst[i] = (float)v / 65535.0f;
        }
    } else {
        for (size_t i = 0; i < n; i++)
            dst[i] = (float)c->buf[i] / 255.0f;
    }
    return 0;
}

rl_status rl_image_read_png(const char *path, rl_image **out,
                            rl_png_info *info, rl_diag *d)
{
    if (out)
        *out = NULL;
    if (!path || !out) {
        rl_diag_set(d, 0, 0, "rl_image_read_png: NULL argument");
        return RL_EINVAL;
    }
    if (info)
        memset(info, 0, sizeof *info);

    read_ctx c;
    memset(&c, 0, sizeof c);
    c.fp = fopen(path, "rb");
    if (!c.fp) {
        rl_diag_set(d, 0, 0, "%s: cannot open: %s", path, strerror(errno));
        return RL_EIO;
    }
    unsigned char sig[8];
    if (fread(sig, 1, 8, c.fp) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        fclose(c.fp);
        rl_diag_set(d, 0, 0, "%s: not a PNG file", path);
        return RL_EIO;
    }
    c.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &c.msg, on_png_error,
                                   on_png_warning);
    if (c.png)
        c.info = png_create_info_struct(c.png);
    int failed = !c.png || !c.info;
    if (failed)
        c.oom = 1;
    else
        failed = read_run(&c, info);

    png_destroy_read_struct(c.png ? &c.png : NULL, c.info ? &c.info : NULL,
                            NULL);
    fclose(c.fp);
    free(c.rows);
    free(c.buf);
    if (failed) {
        rl_image_free(c.img);
        if (c.oom) {
            rl_diag_set(d, 0, 0, "%s: out of memory", path);
            return RL_ENOMEM;
        }
        rl_diag_set(d, 0, 0, "%s: bad PNG: %s", path,
                    c.msg.text[0] ? c.msg.text : "decoding failed");
        return RL_EIO;
    }
    *out = c.img;
    return RL_OK;
}

/* ---------------------------------------------------------------- writing */

typedef struct write_ctx {
    FILE *fp;
    png_structp png;
    png_infop info;
    png_bytep row;
    png_msg msg;
} write_ctx;

static int write_run(write_ctx *c, const rl_image *img, int bits)
{
    static const int ctypes[5] = {0, PNG_COLOR_TYPE_GRAY,
                                  PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                  PNG_COLOR_TYPE_RGB_ALPHA};
    if (setjmp(png_jmpbuf(c->png)))
        return 1;

    png_init_io(c->png, c->fp);
    png_set_IHDR(c->png, c->info, (png_uint_32)img->width,
                 (png_uint_32)img->height, bits, ctypes[img->channels],
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_gAMA_fixed(c->png, c->info, PNG_FP_1); /* linear */
    /* Speed over size: the adaptive filter choice and zlib's default level
     * were half of a whole quadric render (bench: docs/benchmarks.md); the
     * decoded samples are the same at any level, and one fixed filter (Up:
     * smooth renders repeat their rows) compresses nearly as well. */
    png_set_compression_level(c->png, 1);
    png_set_filter(c->png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(c->png, c->info);

    size_t per_row = (size_t)img->width * (size_t)img->channels;
    float maxv = bits == 16 ? 65535.0f : 255.0f;
    for (int y = 0; y < img->height; y++) {
        const float *src = rl_image_at(img, 0, y);
        for (size_t i = 0; i < per_row; i++) {
            unsigned v = (unsigned)lrintf(src[i] * maxv);
            if (bits == 16) {
                c->row[2 * i] = (png_byte)(v >> 8);
                c->row[2 * i + 1] = (png_byte)(v & 0xff);
            } else {
                c->row[i] = (png_byte)v;
            }
        }
        png_write_row(c->png, c->row);
    }
    png_write_end(c->png, NULL);
    return 0;
}

rl_status rl_image_write_png(const char *path, const rl_image *img, int bits,
                             rl_diag *d)
{
    if (!path || !img || !img->data) {
        rl_diag_set(d, 0, 0, "rl_image_write_png: NULL argument");
        return RL_EINVAL;
    }
    if (bits != 8 && bits != 16) {
        rl_diag_set(d, 0, 0, "%s: bit depth %d (want 8 or 16)", path, bits);
        return RL_EINVAL;
    }
    if (img->width <= 0 || img->height <= 0 || img->channels < 1
        || img->channels > 4) {
        rl_diag_set(d, 0, 0, "%s: bad image shape %dx%dx%d", path, img->width,
                    img->height, img->channels);
        return RL_EINVAL;
    }
    size_t n = (size_t)img->width * (size_t)img->height
               * (size_t)img->channels;
    for (size_t i = 0; i < n; i++) {
        float v = img->data[i];
        if (!(v >= 0.0f && v <= 1.0f)) { /* also rejects NaN */
            size_t px = i / (size_t)img->channels;
            rl_diag_set(d, 0, 0,
                        "%s: sample %g at pixel (%zu, %zu) channel %zu is "
                        "outside [0,1]",
                        path, (double)v, px % (size_t)img->width,
                        px / (size_t)img->width, i % (size_t)img->channels);
            return RL_EINVAL;
        }
    }

    size_t plen = strlen(path);
    char *tmp = malloc(plen + sizeof ".tmpXXXXXX");
    if (!tmp) {
        rl_diag_set(d, 0, 0, "%s: out of memory", path);
        return RL_ENOMEM;
    }
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmpXXXXXX", sizeof ".tmpXXXXXX");
    int fd = mkstemp(tmp);
    if (fd < 0) {
        rl_diag_set(d, 0, 0, "%s: cannot create temporary file: %s", path,
                    strerror(errno));
        free(tmp);
        return RL_EIO;
    }

    write_ctx c;
    memset(&c, 0, sizeof c);
    rl_status st = RL_OK;
    (void)fchmod(fd, 0644); /* mkstemp makes 0600; outputs are for sharing */
    c.fp = fdopen(fd, "wb");
    if (!c.fp) {
        rl_diag_set(d, 0, 0, "%s: %s", tmp, strerror(errno));
        close(fd);
        st = RL_EIO;
        goto out;
    }
    c.row = malloc(n / (size_t)img->height * (size_t)(bits / 8));
    c.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c.msg,
                                    on_png_error, on_png_warning);
    if (c.png)
        c.info = png_create_info_struct(c.png);
    if (!c.row || !c.png || !c.info) {
        rl_diag_set(d, 0, 0, "%s: out of memory", path);
        st = RL_ENOMEM;
    } else if (write_run(&c, img, bits) != 0) {
        rl_diag_set(d, 0, 0, "%s: PNG encoding failed: %s", path,
                    c.msg.text[0] ? c.msg.text : "libpng error");
        st = RL_EIO;
    }
    png_destroy_write_struct(c.png ? &c.png : NULL, c.info ? &c.info : NULL);
    free(c.row);
    if (st == RL_OK && (fflush(c.fp) != 0 || ferror(c.fp)
                        || fsync(fileno(c.fp)) != 0)) {
        rl_diag_set(d, 0, 0, "%s: write failed: %s", path, strerror(errno));
        st = RL_EIO;
    }
    if (fclose(c.fp) != 0 && st == RL_OK) {
        rl_diag_set(d, 0, 0, "%s: write failed: %s", path, strerror(errno));
        st = RL_EIO;
    }
    if (st == RL_OK && rename(tmp, path) != 0) {
        rl_diag_set(d, 0, 0, "%s: cannot rename temporary file: %s", path,
                    strerror(errno));
        st = RL_EIO;
    }
out:
    if (st != RL_OK)
        unlink(tmp);
    free(tmp);
    return st;
}

rl_status rl_image_read_rgb16(const char *path, int *w, int *h, unsigned short **rgb, rl_diag *d)
{
    rl_image *img = NULL;
    *rgb = NULL;
    rl_status st = rl_image_read_png(path, &img, NULL, d);
    if (st != RL_OK)
        return st;
    size_t n = (size_t)img->width * img->height;
    unsigned short *out = malloc(n * 3 * sizeof *out);
    if (!out) {
        rl_image_free(img);
        return RL_ENOMEM;
    }
    /* Gray (1, 2 channels) spreads to RGB; alpha (2, 4) is dropped.  A
     * sample is code / max in float, exact enough that rounding v * 65535
     * gives the 16-bit code back (and 257 c for an 8-bit code c). */
    int ch = img->channels, gray = ch < 3;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            float v = img->data[i * ch + (gray ? 0 : c)];
            out[3 * i + c] = (unsigned short)lrintf(v * 65535.0f);
        }
    *w = img->width;
    *h = img->height;
    *rgb = out;
    rl_image_free(img);
    return RL_OK;
}
