/* test_image.c: PNG reading and writing (compare/rl_image.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rl_image.h"

/* Every test gets its own directory under /tmp, emptied and removed after. */
typedef struct fixture {
    char dir[64];
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f)
        return -1;
    snprintf(f->dir, sizeof f->dir, "/tmp/raylab-test-image-XXXXXX");
    if (!mkdtemp(f->dir)) {
        free(f);
        return -1;
    }
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    DIR *dp = opendir(f->dir);
    if (dp) {
        struct dirent *e;
        char p[512];
        while ((e = readdir(dp)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            snprintf(p, sizeof p, "%s/%s", f->dir, e->d_name);
            unlink(p);
        }
        closedir(dp);
    }
    rmdir(f->dir);
    free(f);
    return 0;
}

static void path_in(const fixture *f, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", f->dir, name);
}

/* Number of entries in the fixture directory (to catch leftover temporaries). */
static int count_files(const fixture *f)
{
    int n = 0;
    DIR *dp = opendir(f->dir);
    assert_non_null(dp);
    struct dirent *e;
    while ((e = readdir(dp)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(dp);
    return n;
}

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static void test_create_free(void **state)
{
    (void)state;
    assert_null(rl_image_create(0, 4, 1));
    assert_null(rl_image_create(4, -1, 1));
    assert_null(rl_image_create(4, 4, 0));
    assert_null(rl_image_create(4, 4, 5));
    assert_null(rl_image_create(1 << 30, 1 << 30, 4)); /* overflow or OOM */
    rl_image *img = rl_image_create(3, 2, 4);
    assert_non_null(img);
    assert_int_equal(img->width, 3);
    assert_int_equal(img->height, 2);
    for (int i = 0; i < 3 * 2 * 4; i++)
        assert_true(img->data[i] == 0.0f);
    assert_ptr_equal(rl_image_at(img, 2, 1), img->data + 20);
    rl_image_free(img);
    rl_image_free(NULL);
}

/* Every channel count, 16 bits: every code value must come back exactly,
 * including 0, 1, 65534 and 65535. */
static void test_roundtrip_16bit_exact(void **state)
{
    fixture *f = *state;
    uint64_t seed = 16;
    for (int ch = 1; ch <= 4; ch++) {
        rl_image *img = rl_image_create(7, 5, ch);
        assert_non_null(img);
        size_t n = 7 * 5 * (size_t)ch;
        static const unsigned fixed[] = {0, 1, 255, 256, 32767, 32768,
                                         65534, 65535};
        for (size_t i = 0; i < n; i++) {
            unsigned code = i < 8 ? fixed[i] : (unsigned)(splitmix(&seed)
                                                          % 65536u);
            img->data[i] = (float)code / 65535.0f;
        }
        char p[128];
        path_in(f, "rt16.png", p, sizeof p);
        rl_diag d = {0};
        assert_int_equal(rl_image_write_png(p, img, 16, &d), RL_OK);
        rl_image *back = NULL;
        rl_png_info info;
        assert_int_equal(rl_image_read_png(p, &back, &info, &d), RL_OK);
        assert_non_null(back);
        assert_int_equal(back->width, 7);
        assert_int_equal(back->height, 5);
        assert_int_equal(back->channels, ch);
        assert_int_equal(info.bit_depth, 16);
        assert_true(info.file_gamma == 1.0);
        for (size_t i = 0; i < n; i++) {
            if (back->data[i] != img->data[i])
                fail_msg("ch %d sample %zu: wrote %.9g read %.9g", ch, i,
                         (double)img->data[i], (double)back->data[i]);
        }
        rl_image_free(back);
        rl_image_free(img);
    }
    assert_int_equal(count_files(f), 1); /* no temporary left behind */
}

/* 8 bits: codes k/255 exact; other values within half a quantum. */
static void test_roundtrip_8bit(void **state)
{
    fixture *f = *state;
    rl_image *img = rl_image_create(256, 2, 1);
    assert_non_null(img);
    for (int x = 0; x < 256; x++) {
        rl_image_at(img, x, 0)[0] = (float)x / 255.0f;
        rl_image_at(img, x, 1)[0] = (float)x / 256.0f; /* between codes */
    }
    char p[128];
    path_in(f, "rt8.png", p, sizeof p);
    rl_diag d = {0};
    assert_int_equal(rl_image_write_png(p, img, 8, &d), RL_OK);
    rl_image *back = NULL;
    rl_png_info info;
    assert_int_equal(rl_image_read_png(p, &back, &info, &d), RL_OK);
    assert_int_equal(info.bit_depth, 8);
    assert_int_equal(back->channels, 1);
    for (int x = 0; x < 256; x++) {
        assert_true(rl_image_at(back, x, 0)[0] == (float)x / 255.0f);
        double want = (double)x / 256.0, got = rl_image_at(back, x, 1)[0];
        assert_true(fabs(got - want) <= 0.5 / 255.0 + 1e-7);
    }
    /* And the 8-bit file really holds 8-bit samples: 16-bit precision is
     * not invented.  1/65535 rounds to code 0. */
    rl_image_at(img, 0, 0)[0] = 1.0f / 65535.0f;
    assert_int_equal(rl_image_write_png(p, img, 8, &d), RL_OK);
    rl_image_free(back);
    assert_int_equal(rl_image_read_png(p, &back, NULL, &d), RL_OK);
    assert_true(back->data[0] == 0.0f);
    rl_image_free(back);
    rl_image_free(img);
}

static rl_image *small_rgb(void)
{
    rl_image *img = rl_image_create(9, 6, 3);
    assert_non_null(img);
    for (size_t i = 0; i < 9 * 6 * 3; i++)
        img->data[i] = (float)((i * 7919) % 65536) / 65535.0f;
    return img;
}

static long file_size(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 ? (long)sb.st_size : -1;
}

static unsigned char *slurp(const char *p, long *n)
{
    *n = file_size(p);
    assert_true(*n > 0);
    unsigned char *buf = malloc((size_t)*n);
    assert_non_null(buf);
    FILE *fp = fopen(p, "rb");
    assert_non_null(fp);
    assert_int_equal(fread(buf, 1, (size_t)*n, fp), (size_t)*n);
    fclose(fp);
    return buf;
}

static void spit(const char *p, const unsigned char *buf, long n)
{
    FILE *fp = fopen(p, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(buf, 1, (size_t)n, fp), (size_t)n);
    assert_int_equal(fclose(fp), 0);
}

/* A file cut at every length short of complete must fail with RL_EIO, a
 * message, and *out NULL (leaks would show under the sanitizer build). */
static void test_read_truncated(void **state)
{
    fixture *f = *state;
    rl_image *img = small_rgb();
    char good[128], bad[128];
    path_in(f, "good.png", good, sizeof good);
    path_in(f, "bad.png", bad, sizeof bad);
    rl_diag d = {0};
    assert_int_equal(rl_image_write_png(good, img, 16, &d), RL_OK);
    rl_image_free(img);
    long n;
    unsigned char *buf = slurp(good, &n);
    for (long len = 0; len < n; len++) {
        spit(bad, buf, len);
        rl_diag e = {0};
        rl_image *out = (rl_image *)&e; /* must be overwritten with NULL */
        rl_status st = rl_image_read_png(bad, &out, NULL, &e);
        if (st != RL_EIO)
            fail_msg("truncated to %ld of %ld bytes: status %d", len, n, st);
        assert_null(out);
        assert_true(e.set);
        assert_non_null(strstr(e.msg, "bad.png"));
    }
    free(buf);
}

/* Flipped bits: in the IHDR, in the image data, in the signature. */
static void test_read_corrupt(void **state)
{
    fixture *f = *state;
    rl_image *img = small_rgb();
    char good[128], bad[128];
    path_in(f, "good.png", good, sizeof good);
    path_in(f, "bad.png", bad, sizeof bad);
    rl_diag d = {0};
    assert_int_equal(rl_image_write_png(good, img, 16, &d), RL_OK);
    rl_image_free(img);
    long n;
    unsigned char *buf = slurp(good, &n);
    /* 8 signature + 8 chunk header: IHDR data at 16..28; gAMA follows, then
     * IDAT: its data starts 8 + 25 + 16 + 8 = 57 bytes in. */
    const long offsets[] = {0, 3, 12, 17, 20, 60, n - 20};
    for (size_t k = 0; k < sizeof offsets / sizeof offsets[0]; k++) {
        unsigned char *copy = malloc((size_t)n);
        assert_non_null(copy);
        memcpy(copy, buf, (size_t)n);
        copy[offsets[k]] ^= 0x5a;
        spit(bad, copy, n);
        free(copy);
        rl_diag e = {0};
        rl_image *out = NULL;
        rl_status st = rl_image_read_png(bad, &out, NULL, &e);
        if (st != RL_EIO)
            fail_msg("byte %ld flipped: status %d", offsets[k], st);
        assert_null(out);
        assert_true(e.set);
    }
    free(buf);

    rl_diag e = {0};
    rl_image *out = NULL;
    char none[128];
    path_in(f, "missing.png", none, sizeof none);
    assert_int_equal(rl_image_read_png(none, &out, NULL, &e), RL_EIO);
    assert_non_null(strstr(e.msg, "missing.png"));
    assert_int_equal(rl_image_read_png(NULL, &out, NULL, NULL), RL_EINVAL);
}

/* Bad input is refused before any file is created; a good write replaces
 * the previous file and leaves no temporary. */
static void test_write_refuses_and_is_atomic(void **state)
{
    fixture *f = *state;
    rl_image *img = small_rgb();
    char p[128];
    path_in(f, "out.png", p, sizeof p);
    rl_diag d = {0};
    assert_int_equal(rl_image_write_png(p, img, 12, &d), RL_EINVAL);
    assert_true(d.set);
    img->data[5] = 1.5f;
    rl_diag d2 = {0};
    assert_int_equal(rl_image_write_png(p, img, 16, &d2), RL_EINVAL);
    assert_non_null(strstr(d2.msg, "outside [0,1]"));
    img->data[5] = -0.0f; /* fine */
    img->data[6] = NAN;
    assert_int_equal(rl_image_write_png(p, img, 16, NULL), RL_EINVAL);
    assert_int_equal(count_files(f), 0);

    img->data[6] = 0.25f;
    assert_int_equal(rl_image_write_png(p, img, 16, NULL), RL_OK);
    long first = file_size(p);
    assert_int_equal(rl_image_write_png(p, img, 8, NULL), RL_OK);
    assert_true(file_size(p) < first); /* replaced by the 8-bit file */
    assert_int_equal(count_files(f), 1);

    /* A directory that does not exist: an error, nothing anywhere. */
    char q[160];
    snprintf(q, sizeof q, "%s/no/such/dir.png", f->dir);
    rl_diag d3 = {0};
    assert_int_equal(rl_image_write_png(q, img, 16, &d3), RL_EIO);
    assert_true(d3.set);
    assert_int_equal(count_files(f), 1);
    rl_image_free(img);
}

/* tests/data/pov_linear16.png was rendered by POV-Ray 3.7.0.10 from
 * tests/data/pov_linear16.pov (emissive surfaces, assumed_gamma 1.0, an
 * orthographic camera with right x, up y), in tests/data, with
 *
 *   povray +Ipov_linear16.pov +Opov_linear16.png +FN16 File_Gamma=1.0 \
 *          Dither=off -D -A +W16 +H16 -GA
 *
 * Rows 0-7 see a box of rgb <0.25, 0.5, 0.75>, rows 8-15 a grey ramp
 * (gradient x from 0 at x = -0.5 to 1 at x = 0.5) whose pixel centre in
 * column i is at x = (i + 0.5)/16 - 0.5 (SPEC 8), so the value there is
 * (i + 0.5)/16.  Read linearly, every sample is within one quantum (1/65535)
 * of those values; a file or a reader that applied the sRGB or a 2.2 curve
 * would be off by thousands of quanta (0.5 -> 0.73 or 0.218). */
static void test_povray_16bit_is_linear(void **state)
{
    (void)state;
    rl_image *img = NULL;
    rl_png_info info;
    rl_diag d = {0};
    rl_status st = rl_image_read_png("tests/data/pov_linear16.png", &img,
                                     &info, &d);
    if (st != RL_OK)
        fail_msg("%s", d.msg);
    assert_int_equal(img->width, 16);
    assert_int_equal(img->height, 16);
    assert_int_equal(img->channels, 3);
    assert_int_equal(info.bit_depth, 16);
    assert_true(info.file_gamma == 1.0);
    const double q = 1.0 / 65535.0;
    const double top[3] = {0.25, 0.5, 0.75};
    double worst = 0.0;
    for (int y = 0; y < 16; y++) {
        for (int x = 0; x < 16; x++) {
            const float *px = rl_image_at(img, x, y);
            for (int c = 0; c < 3; c++) {
                double want = y < 8 ? top[c] : (x + 0.5) / 16.0;
                double err = fabs((double)px[c] - want);
                if (err > q)
                    fail_msg("pixel (%d,%d) channel %d: %.7f, want %.7f "
                             "(%.2f quanta off)", x, y, c, (double)px[c],
                             want, err / q);
                worst = err > worst ? err : worst;
            }
        }
    }
    print_message("POV-Ray 16-bit fixture: worst error %.3f quanta\n",
                  worst / q);
    rl_image_free(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create_free),
        cmocka_unit_test_setup_teardown(test_roundtrip_16bit_exact, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_roundtrip_8bit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_read_truncated, setup, teardown),
        cmocka_unit_test_setup_teardown(test_read_corrupt, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_refuses_and_is_atomic,
                                        setup, teardown),
        cmocka_unit_test(test_povray_16bit_is_linear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
