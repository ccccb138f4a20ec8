/* tool_doctor: doctor a POV-Ray render for compare's self-test in make
 * validate (tests/compare-doctored.sh).  The doctored picture is what a
 * POV-Ray that differs from the solver by a known amount would write, so the
 * test can say which check must fail (or pass) and by how much.
 *
 *   tool_doctor IN.png OUT.png last-row|last-col V
 *       every sample of the last row (column) set to V in [0,1] (0 paints a
 *       shadow, 1 a mirror or refraction pixel): a one-pixel strip at the
 *       image border that a loop bound off by one would never look at;
 *   tool_doctor IN.png OUT.png clear-middle V
 *       the middle third (in x and in y) of the box around every pixel with
 *       a sample above 1/2 set to V: a block of a mirror or refraction mask
 *       that POV-Ray renders black (V = 0) where the solver predicts it set;
 *   tool_doctor IN.png OUT.png pixel X Y C QUANTA
 *       sample C of pixel (X, Y) moved by QUANTA 16-bit codes (clamped).
 *
 * OUT is written with 16 bits per sample, like the passes POV-Ray renders.
 * Exit 0 on success, 2 on bad arguments or a file that cannot be read or
 * written (the message names it). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_image.h"

static float code(double v)
{
    v = v < 0 ? 0 : v > 1 ? 1 : v;
    return (float)((double)(long)(v * 65535 + 0.5) / 65535);
}

static void clear_middle(rl_image *img, double v)
{
    int x0 = img->width, x1 = -1, y0 = img->height, y1 = -1;
    for (int y = 0; y < img->height; y++)
        for (int x = 0; x < img->width; x++)
            for (int c = 0; c < img->channels; c++)
                if (rl_image_at(img, x, y)[c] > 0.5f) {
                    x0 = x < x0 ? x : x0, x1 = x > x1 ? x : x1;
                    y0 = y < y0 ? y : y0, y1 = y > y1 ? y : y1;
                }
    int w = x1 - x0 + 1, h = y1 - y0 + 1;
    for (int y = y0 + h / 3; x1 >= 0 && y <= y1 - h / 3; y++)
        for (int x = x0 + w / 3; x <= x1 - w / 3; x++)
            for (int c = 0; c < img->channels; c++)
                rl_image_at(img, x, y)[c] = code(v);
}

static int usage(void)
{
    fprintf(stderr, "usage: tool_doctor IN.png OUT.png last-row|last-col V\n"
                    "       tool_doctor IN.png OUT.png clear-middle V\n"
                    "       tool_doctor IN.png OUT.png pixel X Y C QUANTA\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 4 || !strcmp(argv[1], "--help"))
        return usage();
    rl_image *img = NULL;
    rl_diag d = {0};
    if (rl_image_read_png(argv[1], &img, NULL, &d) != RL_OK) {
        fprintf(stderr, "tool_doctor: %s\n", d.msg);
        return 2;
    }
    const char *op = argv[3];
    int w = img->width, h = img->height, ch = img->channels;
    if ((!strcmp(op, "last-row") || !strcmp(op, "last-col")) && argc == 5) {
        int row = !strcmp(op, "last-row"), n = row ? w : h;
        double v = atof(argv[4]);
        for (int i = 0; i < n; i++) {
            float *p = row ? rl_image_at(img, i, h - 1) : rl_image_at(img, w - 1, i);
            for (int c = 0; c < ch; c++)
                p[c] = code(v);
        }
    } else if (!strcmp(op, "clear-middle") && argc == 5) {
        clear_middle(img, atof(argv[4]));
    } else if (!strcmp(op, "pixel") && argc == 8) {
        int x = atoi(argv[4]), y = atoi(argv[5]), c = atoi(argv[6]);
        if (x < 0 || x >= w || y < 0 || y >= h || c < 0 || c >= ch) {
            fprintf(stderr, "tool_doctor: pixel %d %d channel %d is outside the %dx%dx%d image\n", x, y, c, w, h, ch);
            rl_image_free(img);
            return 2;
        }
        float *p = rl_image_at(img, x, y);
        p[c] = code(p[c] + atof(argv[7]) / 65535);
    } else {
        rl_image_free(img);
        return usage();
    }
    rl_status st = rl_image_write_png(argv[2], img, 16, &d);
    rl_image_free(img);
    if (st != RL_OK) {
        fprintf(stderr, "tool_doctor: %s\n", d.msg);
        return 2;
    }
    return 0;
}
