/* test_povgen.c: povgen's encodings, parsers and safety on their own, then
 * against POV-Ray: every pass of every bundled scene renders; the position
 * and object passes, decoded per pixel, equal the solver's primary rays;
 * the probe pass returns the solver's hits within POV-Ray's accuracy; and
 * where POV-Ray is wrong the test says so, with the residuals as proof. */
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
#include <unistd.h>

#include "rl_camera.h"
#include "rl_compare.h"
#include "rl_image.h"
#include "rl_povgen.h"
#include "rl_trace.h"
#include "util.h"

/* ---- helpers ---- */

static bool have_povray(void)
{
    static int have = -1;
    if (have < 0)
        have = system("povray --version >/dev/null 2>&1") == 0;
    return have == 1;
}

#define NEED_POVRAY()                                          \
    do {                                                       \
        if (!have_povray()) {                                  \
            printf("  skipped: povray not on PATH\n");         \
            skip();                                            \
        }                                                      \
    } while (0)

static char *make_dir(void)
{
    char *d = strdup("/tmp/raylab-test-povgen-XXXXXX");
    assert_non_null(d);
    assert_non_null(mkdtemp(d));
    return d;
}

static void remove_dir(char *d)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", d);
    assert_int_equal(system(cmd), 0);
    free(d);
}

static void write_pass(const rl_scene *s, const rl_povgen_opts *o, const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    rl_diag d = {0};
    rl_status st = rl_povgen_write(f, s, o, &d);
    fclose(f);
    if (st != RL_OK)
        fprintf(stderr, "  %s: %d:%d: %s\n", s->file ? s->file : "scene", d.line, d.col, d.msg);
    assert_int_equal(st, RL_OK);
}

/* povray in dir on NAME.pov; 0 when it exits 0 */
static int run_pov(const char *dir, const char *name, int w, int h)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "cd %s && HOME=%s povray -D -GA -A +FN16 File_Gamma=1.0 +W%d +H%d +I%s.pov +O%s.png >%s.log 2>&1", dir,
             dir, w, h, name, name, name);
    return system(cmd);
}

static rl_scene *load(const char *path)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    rl_status st = rl_scene_load(path, &s, &d);
    if (st != RL_OK)
        fprintf(stderr, "  %s:%d:%d: %s\n", path, d.line, d.col, d.msg);
    assert_int_equal(st, RL_OK);
    return s;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* ---- encodings and parsers ---- */

static void test_object_ids_roundtrip(void **state)
{
    (void)state;
    for (int k = 0; k < RL_POVGEN_MAX_IDS; k++) {
        double c[3];
        rl_povgen_object_color(k, c);
        unsigned short q[3], q8[3];
        for (int i = 0; i < 3; i++) {
            q[i] = (unsigned short)lround(c[i] * 65535);
            q8[i] = (unsigned short)(lround(c[i] * 255) * 257); /* an 8-bit render */
        }
        assert_int_equal(rl_povgen_object_decode(q), k);
        assert_int_equal(rl_povgen_object_decode(q8), k);
    }
    unsigned short bg[3] = {0, 0, 0}, odd[3] = {65535 / 14, 0, 0};
    assert_int_equal(rl_povgen_object_decode(bg), -1);
    assert_int_equal(rl_povgen_object_decode(odd), -2);
}

static void test_position_decode(void **state)
{
    (void)state;
    rl_vec3 lo = rl_v3(-1, 0, 2), hi = rl_v3(3, 2, 10), p;
    unsigned short mid[3] = {32768, 16384, 49152};
    assert_true(rl_povgen_position_decode(lo, hi, mid, &p));
    assert_true(fabs(p.x - (-1 + 4 * 32768 / 65535.0)) < 1e-15);
    assert_true(fabs(p.z - (2 + 8 * 49152 / 65535.0)) < 1e-14);
    unsigned short clamped[3] = {100, 65535, 100}, bg[3] = {0, 0, 0};
    assert_false(rl_povgen_position_decode(lo, hi, clamped, &p));
    assert_false(rl_povgen_position_decode(lo, hi, bg, &p));
    /* the box holds the extent with a margin */
    rl_scene *s = test_scene("object b { sphere center 1 2 3 radius 2 }\n");
    rl_vec3 elo, ehi;
    assert_true(rl_povgen_extent(s, &elo, &ehi));
    assert_true(fabs(elo.x + 1) < 1e-12 && fabs(ehi.z - 5) < 1e-12);
    rl_povgen_position_box(s, &lo, &hi);
    assert_true(lo.x < elo.x && hi.y > ehi.y);
    rl_scene_free(s);
}

static void test_pass_names(void **state)
{
    (void)state;
    for (int p = 0; p < RL_PASS_COUNT; p++)
        assert_int_equal(rl_povgen_pass_parse(rl_povgen_pass_name((rl_pov_pass)p)), p);
    assert_int_equal(rl_povgen_pass_parse("nonsense"), -1);
    assert_int_equal(rl_povgen_pass_parse(NULL), -1);
}

static void test_read_rays(void **state)
{
    (void)state;
    char *dir = make_dir();
    char path[128];
    snprintf(path, sizeof path, "%s/r.txt", dir);
    FILE *f = fopen(path, "w");
    fprintf(f, "# rays\n\n6 0 0  -4 0 1\n  1e-3 2 3 0 0 -1   # comment\n");
    fclose(f);
    rl_ray *r = NULL;
    int n = 0;
    rl_diag d = {0};
    assert_int_equal(rl_povgen_read_rays(path, &r, &n, &d), RL_OK);
    assert_int_equal(n, 2);
    assert_true(r[0].q.x == 6 && r[0].v.x == -4 && r[1].q.x == 1e-3 && r[1].v.z == -1);
    free(r);
    f = fopen(path, "w");
    fprintf(f, "1 2 3 4 5 6\n1 2 3 4 x 6\n");
    fclose(f);
    d = (rl_diag){0};
    assert_int_equal(rl_povgen_read_rays(path, &r, &n, &d), RL_ESYNTAX);
    assert_int_equal(d.line, 2);
    assert_int_equal(d.col, 9);
    f = fopen(path, "w");
    fprintf(f, "1 2 3 0 0 0\n");
    fclose(f);
    d = (rl_diag){0};
    assert_int_equal(rl_povgen_read_rays(path, &r, &n, &d), RL_EINVAL);
    assert_int_equal(d.line, 1);
    /* the POV-readable list: count, then six comma-terminated numbers */
    rl_ray two[2] = {{rl_v3(6, 0, 0), rl_v3(-4, 0, 1)}, {rl_v3(0.1, -0.0, 1e-20), rl_v3(1, 2, 3)}};
    f = fopen(path, "w");
    assert_int_equal(rl_povgen_write_ray_list(f, two, 2), RL_OK);
    fclose(f);
    f = fopen(path, "r");
    char buf[256] = {0};
    size_t len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    assert_true(len > 0);
    assert_string_equal(buf, "2,\n6,0,0,-4,0,1,\n0.10000000000000001,0,9.9999999999999995e-21,1,2,3,\n");
    remove_dir(dir);
}

/* The max_gradient povgen writes is a true upper bound and not much more:
 * checked against a dense sample of |grad| (a lower bound of the truth). */
static void test_max_gradient_bounds(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object s {\n implicit x^2 + y^2 + z^2 - 1\n box -1 -1 -1 1 1 1\n}\n"
                             "object e {\n explicit y = exp(-0.02*(x^2 + z^2)) * cos(x) * cos(0.5*z)\n"
                             " box -12 -1.5 -12 12 1.5 12\n}\n"
                             "object p {\n parametric\n x = (1 + u - sin(u)) * cos(v)\n y = 1 - cos(u)\n"
                             " z = -(1 + u - sin(u)) * sin(v)\n u 0.1*pi 1.4*pi\n v 0 1.5*pi\n}\n");
    for (int k = 0; k < 3; k++) {
        const rl_object *o = &s->objects[k];
        double g;
        assert_int_equal(rl_povgen_max_gradient(o, o->bounds.lo, o->bounds.hi, &g), RL_OK);
        double sampled = 0;
        for (int i = 0; i <= 60; i++)
            for (int j = 0; j <= 60; j++)
                for (int l = 0; l <= (k == 0 ? 60 : 0); l++) {
                    double gr[3];
                    if (k == 0) {
                        double v[3] = {-1 + i / 30.0, -1 + j / 30.0, -1 + l / 30.0};
                        rl_expr_eval_grad(o->func.f, v, gr);
                        sampled = fmax(sampled, sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]));
                    } else if (k == 1) {
                        double v[2] = {-12 + i * 0.4, -12 + j * 0.4};
                        rl_expr_eval_grad(o->func.f, v, gr);
                        sampled = fmax(sampled, sqrt(gr[0] * gr[0] + 1 + gr[1] * gr[1]));
                    } else {
                        const rl_param_geom *pg = &o->param;
                        double v[2] = {pg->umin + (pg->umax - pg->umin) * i / 60, pg->vmin + (pg->vmax - pg->vmin) * j / 60};
                        for (int c = 0; c < 3; c++) {
                            rl_expr_eval_grad(pg->p[c], v, gr);
                            sampled = fmax(sampled, fmax(fabs(gr[0]), fabs(gr[1])));
                        }
                    }
                }
        printf("  %s: max_gradient %.6g, sampled maximum %.6g\n", o->name, g, sampled);
        assert_true(g >= sampled);
        assert_true(g <= 1.25 * sampled);
    }
    /* a pole inside the container: no finite bound, povgen refuses */
    rl_scene *bad = test_scene("object q {\n implicit 1/x - y\n box -1 -1 -1 1 1 1\n}\n");
    double g;
    const rl_object *o = &bad->objects[0];
    assert_int_equal(rl_povgen_max_gradient(o, o->bounds.lo, o->bounds.hi, &g), RL_EINVAL);
    FILE *f = tmpfile();
    rl_povgen_opts opts = {.pass = RL_PASS_BEAUTY};
    rl_diag d = {0};
    assert_int_equal(rl_povgen_write(f, bad, &opts, &d), RL_EINVAL);
    assert_int_equal(d.line, 1);
    assert_int_equal(d.col, 8);
    fclose(f);
    rl_scene_free(bad);
    rl_scene_free(s);
}

/* ---- safety ---- */

static bool parse_fails_at(const char *text, int line)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    rl_status st = rl_scene_parse(text, "hostile.rl", &s, &d);
    rl_scene_free(s);
    if (st == RL_OK)
        return false;
    return d.line == line && d.col > 0;
}

static char *sdl_of(const rl_scene *s, rl_pov_pass pass, const char *rays, const char *hits, rl_status *st)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    rl_povgen_opts o = {.pass = pass, .rays_name = rays, .hits_name = hits};
    rl_diag d = {0};
    *st = rl_povgen_write(f, s, &o, &d);
    fclose(f);
    return buf;
}

static void test_injection(void **state)
{
    (void)state;
    /* names and expressions that try to carry SDL are rejected with
     * line:col by the parser */
    assert_true(parse_fails_at("object a\"}#fopen { sphere center 0 0 0 radius 1 }\n", 1));
    assert_true(parse_fails_at("\nobject s { implicit x^2 + y^2 } #fopen F \"x\" write { box -1 -1 -1 1 1 1 }\n", 2));
    assert_true(parse_fails_at("object s { implicit x*x\" } #declare { box -1 -1 -1 1 1 1 }\n", 1));
    assert_true(parse_fails_at("material m\";#end { color 1 1 1 }\n", 1));
    /* a hostile scene *file name* only reaches a comment, sanitized */
    rl_scene *s = NULL;
    rl_diag d = {0};
    assert_int_equal(rl_scene_parse("object b { sphere center 0 0 0 radius 1 }\nray r 0 0 5 0 0 -1\n",
                                    "x\n#fopen F \"/etc/passwd\" read\n", &s, &d),
                     RL_OK);
    for (int p = 0; p < RL_PASS_COUNT; p++) {
        rl_status st;
        char *sdl = sdl_of(s, (rl_pov_pass)p, NULL, NULL, &st);
        assert_int_equal(st, RL_OK);
        assert_null(strstr(sdl, "\n#fopen F"));
        /* every line that carries the hostile text is a comment */
        for (const char *at = strstr(sdl, "passwd"); at; at = strstr(at + 1, "passwd")) {
            const char *bol = at;
            while (bol > sdl && bol[-1] != '\n')
                bol--;
            assert_true(!strncmp(bol, "// ", 3));
        }
        /* a file is opened only by the probe pass's own two lines; any
         * other #fopen sits in a comment */
        int own = 0;
        for (const char *at = strstr(sdl, "#fopen"); at; at = strstr(at + 1, "#fopen")) {
            const char *bol = at;
            while (bol > sdl && bol[-1] != '\n')
                bol--;
            if (bol == at && (!strncmp(at, "#fopen RL_in RL_rays read\n", 26) ||
                              !strncmp(at, "#fopen RL_out RL_hits write\n", 28)))
                own++;
            else
                assert_true(!strncmp(bol, "// ", 3));
        }
        assert_int_equal(own, p == RL_PASS_PROBE ? 2 : 0);
        free(sdl);
    }
    /* probe file names that would close the string are refused */
    rl_status st;
    free(sdl_of(s, RL_PASS_PROBE, "r.txt\"; #fopen X \"y", NULL, &st));
    assert_int_equal(st, RL_EINVAL);
    free(sdl_of(s, RL_PASS_PROBE, NULL, "../../h", &st));
    assert_int_equal(st, RL_EINVAL);
    assert_true(rl_povgen_safe_filename("out/probe-1.hits"));
    assert_false(rl_povgen_safe_filename("a b"));
    assert_false(rl_povgen_safe_filename(""));
    rl_scene_free(s);
}

/* ---- against POV-Ray ---- */

static const rl_pov_pass all_passes[] = {RL_PASS_BEAUTY, RL_PASS_POSITION, RL_PASS_OBJECT, RL_PASS_SHADOW,
                                         RL_PASS_MIRROR, RL_PASS_REFRACTION, RL_PASS_PROBE};

static void test_every_pass_renders(void **state)
{
    (void)state;
    NEED_POVRAY();
    DIR *dp = opendir("scenes");
    assert_non_null(dp);
    struct dirent *e;
    int nscenes = 0;
    char *dir = make_dir();
    while ((e = readdir(dp)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n < 4 || strcmp(e->d_name + n - 3, ".rl"))
            continue;
        char path[512];
        snprintf(path, sizeof path, "scenes/%s", e->d_name);
        rl_scene *s = load(path);
        size_t np = sizeof all_passes / sizeof all_passes[0];
        for (size_t p = 0; p < np; p++) {
            rl_povgen_opts o = {.pass = all_passes[p], .w = 16, .h = 12, .rays_name = "rays.txt",
                                .hits_name = "hits.txt"};
            char pov[600];
            snprintf(pov, sizeof pov, "%s/%s.pov", dir, rl_povgen_pass_name(o.pass));
            write_pass(s, &o, pov);
            if (o.pass == RL_PASS_PROBE) {
                char rp[600];
                snprintf(rp, sizeof rp, "%s/rays.txt", dir);
                FILE *f = fopen(rp, "w");
                rl_ray *r = malloc(sizeof *r * (size_t)(s->nrays + 1));
                for (int i = 0; i < s->nrays; i++)
                    r[i].q = s->rays[i].q, r[i].v = s->rays[i].v;
                assert_int_equal(rl_povgen_write_ray_list(f, r, s->nrays), RL_OK);
                fclose(f);
                free(r);
            }
        }
        /* the passes of one scene in parallel: most of a tiny render is
         * POV-Ray's start-up.  Seven at once on a loaded machine once
         * made POV-Ray give up ("Timed out waiting for worker thread
         * startup", exit 1): such a render, which says nothing of the
         * SDL, is run again, once. */
        char cmd[1024];
        snprintf(cmd, sizeof cmd,
                 "cd %s && for p in beauty position object shadow mirror refraction probe; do "
                 "(r() { HOME=. povray -D -GA -A +FN16 File_Gamma=1.0 +W16 +H12 +I$p.pov +O$p.png >$p.log 2>&1; };"
                 " r || { grep -q 'Timed out waiting for worker thread startup' $p.log && r; };"
                 " echo $? >$p.rc) & done; wait",
                 dir);
        assert_int_equal(system(cmd), 0);
        for (size_t p = 0; p < np; p++) {
            char rcp[600];
            snprintf(rcp, sizeof rcp, "%s/%s.rc", dir, rl_povgen_pass_name(all_passes[p]));
            FILE *f = fopen(rcp, "r");
            int rc = -1;
            assert_non_null(f);
            assert_int_equal(fscanf(f, "%d", &rc), 1);
            fclose(f);
            if (rc != 0)
                fprintf(stderr, "  %s, pass %s: povray exit %d\n", path, rl_povgen_pass_name(all_passes[p]), rc);
            assert_int_equal(rc, 0);
        }
        rl_scene_free(s);
        nscenes++;
    }
    closedir(dp);
    printf("  %d scenes x %zu passes rendered\n", nscenes, sizeof all_passes / sizeof all_passes[0]);
    assert_true(nscenes >= 3);
    remove_dir(dir);
}

/* Position and object passes of a scene, rendered at w x h, against the
 * solver's primary rays through the same camera. */
static void check_primary(const char *scene, int w, int h)
{
    rl_scene *s = load(scene);
    char *dir = make_dir();
    char path[600];
    rl_povgen_opts o = {.pass = RL_PASS_POSITION, .w = w, .h = h};
    snprintf(path, sizeof path, "%s/position.pov", dir);
    write_pass(s, &o, path);
    o.pass = RL_PASS_OBJECT;
    snprintf(path, sizeof path, "%s/object.pov", dir);
    write_pass(s, &o, path);
    assert_int_equal(run_pov(dir, "position", w, h), 0);
    assert_int_equal(run_pov(dir, "object", w, h), 0);
    int pw, ph, ow, oh;
    unsigned short *pos, *obj;
    snprintf(path, sizeof path, "%s/position.png", dir);
    assert_int_equal(rl_image_read_rgb16(path, &pw, &ph, &pos, NULL), RL_OK);
    snprintf(path, sizeof path, "%s/object.png", dir);
    assert_int_equal(rl_image_read_rgb16(path, &ow, &oh, &obj, NULL), RL_OK);
    assert_true(pw == w && ph == h && ow == w && oh == h);

    rl_view v;
    assert_int_equal(rl_povgen_view(s, w, h, &v), RL_OK);
    rl_vec3 lo, hi;
    rl_povgen_position_box(s, &lo, &hi);
    rl_vec3 q = rl_v3_scale(rl_v3_sub(hi, lo), 1.0 / 65535);
    int *sid = malloc(sizeof(int) * w * h);
    rl_hit *sh = malloc(sizeof(rl_hit) * w * h);
    rl_trace_opts topts = {0};
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            rl_ray r;
            rl_view_ray(&v, i, j, &r);
            sid[j * w + i] = rl_scene_first_hit(s, r, &topts, &sh[j * w + i], NULL) ? sh[j * w + i].obj : -1;
        }
    double *err = malloc(sizeof(double) * 3 * w * h);
    int n = 0, nid = 0, bad_id = 0, compared = 0;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            int k = sid[j * w + i];
            bool band = false;
            for (int dj = -1; dj <= 1; dj++)
                for (int di = -1; di <= 1; di++) {
                    int ii = i + di, jj = j + dj;
                    if (ii >= 0 && jj >= 0 && ii < w && jj < h && sid[jj * w + ii] != k)
                        band = true;
                }
            if (band)
                continue;
            int pid = rl_povgen_object_decode(obj + 3 * (j * w + i));
            nid++;
            if (pid != k) {
                if (bad_id < 5)
                    fprintf(stderr, "  pixel %d %d: solver object %d, POV-Ray %d\n", i, j, k, pid);
                bad_id++;
            }
            rl_vec3 pp;
            if (k < 0 || !rl_povgen_position_decode(lo, hi, pos + 3 * (j * w + i), &pp))
                continue;
            rl_vec3 p = sh[j * w + i].p;
            err[n++] = fabs(pp.x - p.x) / q.x;
            err[n++] = fabs(pp.y - p.y) / q.y;
            err[n++] = fabs(pp.z - p.z) / q.z;
            compared++;
        }
    assert_true(n > 0);
    qsort(err, n, sizeof *err, cmp_double);
    printf("  %s: %d x %d, %d hit pixels decoded, error in quanta median %.3f, 90%% %.3f; "
           "object ids: %d of %d agree off silhouettes\n",
           scene, w, h, compared, err[n / 2], err[(int)(0.9 * n)], nid - bad_id, nid);
    assert_true(compared >= w * h / 10);
    assert_true(err[n / 2] <= 2.0);
    assert_int_equal(bad_id, 0);
    free(err);
    free(sid);
    free(sh);
    free(pos);
    free(obj);
    rl_scene_free(s);
    remove_dir(dir);
}

static void test_primary_rays_quadric(void **state)
{
    (void)state;
    NEED_POVRAY();
    check_primary("scenes/example-1.9.rl", 64, 48);
}

static void test_primary_rays_isosurface(void **state)
{
    (void)state;
    NEED_POVRAY();
    check_primary("scenes/example-1.7.rl", 64, 48);
}

static void test_primary_rays_parametric(void **state)
{
    (void)state;
    NEED_POVRAY();
    check_primary("scenes/example-1.8.rl", 32, 24);
}

/* Probe pass for the scene's rays (or `rays`), hits parsed back. */
typedef struct probe_hit {
    bool hit;
    rl_vec3 p, n;
} probe_hit;

static probe_hit *run_probe(const rl_scene *s, const rl_ray *rays, int n)
{
    char *dir = make_dir();
    char path[600];
    rl_povgen_opts o = {.pass = RL_PASS_PROBE, .rays_name = "rays.txt", .hits_name = "hits.txt"};
    snprintf(path, sizeof path, "%s/probe.pov", dir);
    write_pass(s, &o, path);
    snprintf(path, sizeof path, "%s/rays.txt", dir);
    FILE *f = fopen(path, "w");
    assert_int_equal(rl_povgen_write_ray_list(f, rays, n), RL_OK);
    fclose(f);
    assert_int_equal(run_pov(dir, "probe", 1, 1), 0);
    snprintf(path, sizeof path, "%s/hits.txt", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    probe_hit *h = calloc((size_t)n + 1, sizeof *h);
    char line[512];
    for (int i = 0; i < n; i++) {
        assert_non_null(fgets(line, sizeof line, f));
        if (!strncmp(line, "miss", 4))
            continue;
        h[i].hit = sscanf(line, "%lf %lf %lf %lf %lf %lf", &h[i].p.x, &h[i].p.y, &h[i].p.z, &h[i].n.x, &h[i].n.y,
                          &h[i].n.z) == 6;
        assert_true(h[i].hit);
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    remove_dir(dir);
    return h;
}

static rl_ray *scene_rays(const rl_scene *s)
{
    rl_ray *r = malloc(sizeof *r * (size_t)(s->nrays + 1));
    for (int i = 0; i < s->nrays; i++)
        r[i].q = s->rays[i].q, r[i].v = s->rays[i].v;
    return r;
}

/* POV-Ray's accuracy for object k as povgen wrote it: closed forms are
 * double precision formulas (1e-9 covers their rounding at these sizes). */
static double pov_tolerance(const rl_scene *s, int k)
{
    /* numeric kinds: the bracket povgen asked for, reported at its far end */
    double a = rl_povgen_accuracy(s, k, false);
    return a > 0 ? a : 1e-9;
}

/* POV-Ray's parametric is held to the bound derived from its algorithm
 * (parametric.cpp: patch enclosures, slab entry), the one compare uses:
 * rl_cmp_pov_error, documented in docs/povgen.md. */
static void check_probe(const char *scene)
{
    rl_scene *s = load(scene);
    rl_ray *r = scene_rays(s);
    probe_hit *h = run_probe(s, r, s->nrays);
    rl_trace_opts topts = {0};
    double worst = 0;
    for (int i = 0; i < s->nrays; i++) {
        rl_hit sh;
        bool hit = rl_scene_first_hit(s, r[i], &topts, &sh, NULL);
        assert_int_equal(hit, h[i].hit);
        if (!hit)
            continue;
        double d = rl_v3_len(rl_v3_sub(sh.p, h[i].p));
        double tol = pov_tolerance(s, sh.obj) + sh.err;
        if (s->objects[sh.obj].kind == RL_SURF_PARAMETRIC)
            tol = rl_cmp_pov_error(s, sh.obj, r[i], &sh) + sh.err;
        worst = fmax(worst, d / tol);
        if (!(d <= tol))
            fprintf(stderr, "  %s ray %d: |POV-Ray - solver| = %.3g > %.3g\n", scene, i, d, tol);
        assert_true(d <= tol);
    }
    printf("  %s: %d rays, worst |POV-Ray - solver| / tolerance = %.3f\n", scene, s->nrays, worst);
    free(h);
    free(r);
    rl_scene_free(s);
}

static void test_probe_examples(void **state)
{
    (void)state;
    NEED_POVRAY();
    check_probe("scenes/example-1.7.rl");
    check_probe("scenes/example-1.8.rl");
    check_probe("scenes/example-1.9.rl");
}

/* Random rays at the Example 1.9 ellipsoid against an independent
 * reference: the quadratic solved here in long double from the book's
 * coefficients, not by the solver. */
static void test_probe_random_ellipsoid(void **state)
{
    (void)state;
    NEED_POVRAY();
    rl_scene *s = load("scenes/example-1.9.rl");
    test_seed("probe_random_ellipsoid");
    enum { N = 400 };
    rl_ray *r = malloc(sizeof *r * N);
    for (int i = 0; i < N; i++) {
        /* from a sphere of radius 8 around the centre, towards a point of
         * the box around the ellipsoid: most hit, some miss */
        double th = test_range(0, 2 * 3.14159265358979), z = test_range(-1, 1), rr = sqrt(1 - z * z);
        rl_vec3 q = rl_v3(8 * rr * cos(th), -1 + 8 * rr * sin(th), -1 + 8 * z);
        rl_vec3 aim = rl_v3(test_range(-1.3, 1.3), test_range(-3.5, 1.5), test_range(-4.5, 2.5));
        r[i].q = q;
        r[i].v = rl_v3_scale(rl_v3_sub(aim, q), test_range(0.1, 3));
    }
    probe_hit *h = run_probe(s, r, N);
    double worst = 0;
    int hits = 0, skipped = 0;
    for (int i = 0; i < N; i++) {
        /* 36x^2 + 9y^2 + 4z^2 + 18y + 8z - 23 = 0 along q + V t */
        long double qx = r[i].q.x, qy = r[i].q.y, qz = r[i].q.z, vx = r[i].v.x, vy = r[i].v.y, vz = r[i].v.z;
        long double a = 36 * vx * vx + 9 * vy * vy + 4 * vz * vz;
        long double b = 36 * qx * vx + 9 * qy * vy + 4 * qz * vz + 9 * vy + 4 * vz;
        long double c = 36 * qx * qx + 9 * qy * qy + 4 * qz * qz + 18 * qy + 8 * qz - 23;
        long double d = b * b - a * c;
        if (fabsl(d) < 1e-9L * b * b) { /* grazing: POV-Ray misses d <= 0 */
            skipped++;
            continue;
        }
        bool hit = false;
        long double t = 0;
        if (d > 0) {
            long double sq = sqrtl(d);
            long double t1 = (-b - sq) / a, t2 = (-b + sq) / a;
            t = t1 >= 0 ? t1 : t2;
            hit = t >= 0;
        }
        assert_int_equal(hit, h[i].hit);
        if (!hit)
            continue;
        hits++;
        rl_vec3 p = rl_v3((double)(qx + vx * t), (double)(qy + vy * t), (double)(qz + vz * t));
        double e = rl_v3_len(rl_v3_sub(p, h[i].p));
        worst = fmax(worst, e);
        assert_true(e <= 1e-6);
    }
    printf("  %d random rays, %d hits, %d grazing skipped, worst |POV-Ray - reference| = %.3g\n", N, hits, skipped,
           worst);
    assert_true(hits > N / 3);
    free(h);
    free(r);
    rl_scene_free(s);
}

/* SPEC errata 1: with the book's printed z component the ray meets the
 * bounded surface at t = 1.878766 first.  At accuracy 1e-7 POV-Ray's
 * parametric answers t = 2.151: a genuine surface point (its distance to
 * the solver's second root is below accuracy), but not the first one (the
 * solver's first root has J = 0 to rounding and a smaller t).  The test
 * names this a POV-Ray defect and holds both facts; it does not widen a
 * tolerance to let POV-Ray's answer pass as the first hit. */
static void test_povray_parametric_skips_hit(void **state)
{
    (void)state;
    NEED_POVRAY();
    rl_scene *s = load("scenes/example-1.8-as-printed.rl");
    int k = 0;
    while (k < s->nobjects && s->objects[k].kind != RL_SURF_PARAMETRIC)
        k++;
    assert_true(k < s->nobjects);
    s->objects[k].pov.accuracy = 1e-7;
    rl_ray r = {s->rays[0].q, s->rays[0].v};
    probe_hit *h = run_probe(s, &r, 1);
    rl_hit all[RL_MAX_HITS];
    rl_trace_opts topts = {0};
    int n = rl_scene_all_hits(s, r, &topts, all, RL_MAX_HITS, NULL);
    assert_true(n >= 2);
    assert_true(h[0].hit);
    double d0 = rl_v3_len(rl_v3_sub(h[0].p, all[0].p)), d1 = rl_v3_len(rl_v3_sub(h[0].p, all[1].p));
    /* residuals of the solver's answers: |q + V t - p(u, v)| at its roots */
    double res[2];
    for (int i = 0; i < 2; i++) {
        double uv[2] = {all[i].u, all[i].v};
        rl_vec3 ps = rl_v3(rl_expr_eval(s->objects[k].param.p[0], uv), rl_expr_eval(s->objects[k].param.p[1], uv),
                           rl_expr_eval(s->objects[k].param.p[2], uv));
        res[i] = rl_v3_len(rl_v3_sub(ps, all[i].p));
    }
    printf("  POV-Ray defect (parametric, accuracy 1e-7): returns [%.6f %.6f %.6f]; solver roots t = %.6f "
           "(residual %.2g) and t = %.6f (residual %.2g); POV-Ray is %.2g from the second, %.2g from the first\n",
           h[0].p.x, h[0].p.y, h[0].p.z, all[0].t, res[0], all[1].t, res[1], d1, d0);
    assert_true(res[0] < 1e-9 && res[1] < 1e-9);
    assert_true(all[0].t < all[1].t - 0.1);
    double tol = rl_cmp_pov_error(s, k, r, &all[1]);
    printf("  POV-Ray's own accuracy bound here: %.3g\n", tol);
    assert_true(d0 > 100 * tol);
    assert_true(d1 <= tol + all[1].err);
    free(h);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_object_ids_roundtrip),
        cmocka_unit_test(test_position_decode),
        cmocka_unit_test(test_pass_names),
        cmocka_unit_test(test_read_rays),
        cmocka_unit_test(test_max_gradient_bounds),
        cmocka_unit_test(test_injection),
        cmocka_unit_test(test_every_pass_renders),
        cmocka_unit_test(test_primary_rays_quadric),
        cmocka_unit_test(test_primary_rays_isosurface),
        cmocka_unit_test(test_primary_rays_parametric),
        cmocka_unit_test(test_probe_examples),
        cmocka_unit_test(test_probe_random_ellipsoid),
        cmocka_unit_test(test_povray_parametric_skips_hit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
