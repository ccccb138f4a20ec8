/* rl_compare.h: the solver's predictions against POV-Ray's outputs for one
 * scene, with PASS / WARN / FAIL per check and, for every disagreement, who
 * is wrong and the evidence (docs/validate.md).
 *
 * Results
 *   rl_cmp_result_init(r, scene)        empty result for a scene name
 *   rl_cmp_result_free(r)               release; a zeroed result is fine
 *   rl_cmp_add_check(r, pass, metric, value, warn, fail, hib, noise, fmt..)
 *       append a check judged by rl_verdict_value; returns it (NULL: no memory)
 *   rl_cmp_add_finding(r, pass, ray, px, py, blame, what, fmt..)
 *       append a disagreement with its attribution
 *   rl_cmp_finish(r)                    overall verdict: the worst check
 *   rl_cmp_exit_code(r)                 0 PASS, 1 WARN, 2 FAIL or ERROR
 *   rl_cmp_print(out, r)                the text report compare prints
 *   rl_cmp_write_json(out, r)           one scene object, one check or
 *                                       finding per line (read back by
 *                                       rl_cmp_read_json)
 *   rl_cmp_read_json(path, &rs, &n, d)  every scene object in a results
 *                                       file written by rl_cmp_write_json or
 *                                       rl_cmp_report_write
 * Metrics
 *   rl_cmp_stats(v, n, &st)             max, p95 (nearest rank), RMS, mean
 *   rl_cmp_parse_probe_line(line, &ph)  one line of the probe pass output
 *   rl_cmp_read_probes(path, &ph, &n, d)   a whole probe file
 *   rl_cmp_probes(s, ph, n, r)          probe checks and attribution
 *   rl_cmp_pov_error(s, k, ray, hit)    bound on POV-Ray's own error for
 *                                       object k's hit (scene units)
 *   rl_cmp_accuracy(s, k)               the accuracy povgen writes for k
 * Passes
 *   rl_cmp_pass_needed(s, pass)         true when the scene's checks use it
 *   rl_cmp_scene(s, inputs, r)         the whole comparison of one scene
 *   rl_cmp_image_pass(s, pass, effect, png, aux, outdir, r, d)   (effect: by
 *                                       name, NULL: the first of the pass's kind)
 *       position / object / shadow / mirror / refraction; aux: the object
 *       pass (may be NULL) for position; outdir (may be NULL): where the
 *       overlay and difference images go
 * Report (validate)
 *   rl_cmp_report_write(dir, rs, n, base, nbase, d)   results.json,
 *       summary.md and index.html, each metric against the baseline
 */
#ifndef RL_COMPARE_H
#define RL_COMPARE_H

#include <stdbool.h>
#include <stdio.h>

#include "rl_povgen.h"
#include "rl_scene.h"
#include "rl_status.h"
#include "rl_vec.h"
#include "rl_verdict.h"

#define RL_CMP_TEXT 512

typedef enum rl_blame {
    RL_BLAME_NONE = 0,   /* not a disagreement (kept for context) */
    RL_BLAME_POVRAY,     /* POV-Ray proven wrong by the surface's equations
                            and the guaranteed method: WARN, listed */
    RL_BLAME_SOLVER,     /* the solver's answer is not the certified one */
    RL_BLAME_INPUT,      /* POV-Ray's answer contradicts an exact closed form
                            with no known POV-Ray failure: a doctored file or
                            a wrong translation; FAIL */
    RL_BLAME_UNKNOWN     /* neither side could be proven: FAIL */
} rl_blame;

typedef struct rl_cmp_check {
    char pass[16];         /* probes, position, object, shadow, mirror, refraction, check */
    char metric[48];
    double value;
    double warn, fail;     /* thresholds on value, as rl_limit */
    int higher_is_better;
    double noise;          /* a change against the baseline within this is noise */
    bool xfail;            /* expected to fail: FAIL is XFAIL, PASS is XPASS */
    rl_verdict verdict;
    char text[RL_CMP_TEXT];  /* the value, the thresholds and where they come from */
    /* filled by the report from the baseline */
    bool has_base;
    double base_value;
    rl_verdict base_verdict;
    bool regression;
} rl_cmp_check;

typedef struct rl_cmp_finding {
    char pass[16];
    int ray;               /* probe index, 0-based; -1 */
    int px, py;            /* pixel; -1 */
    rl_blame blame;
    char what[64];
    char evidence[RL_CMP_TEXT];
} rl_cmp_finding;

typedef struct rl_cmp_result {
    char scene[128];
    rl_cmp_check *checks;
    int nchecks, cap_checks;
    rl_cmp_finding *findings;
    int nfindings, cap_findings;
    rl_verdict verdict;
    char images[16][160];  /* report pictures, relative to the report dir */
    int nimages;
} rl_cmp_result;

typedef struct rl_cmp_stats_t {
    int n;
    double max, p95, rms, mean;
    int argmax;
} rl_cmp_stats_t;

/* One line of POV-Ray's probe output. */
/* POV-Ray ignores intersections nearer than this to a ray's start (scene
 * units along the unit direction; MIN_ISECT_DEPTH in its sources).  The
 * probe comparison asks the solver for the first hit beyond it too. */
#define RL_POV_MIN_ISECT_DEPTH 1.0e-4

typedef struct rl_pov_hit {
    bool hit;
    rl_vec3 p, n;
} rl_pov_hit;

void rl_cmp_result_init(rl_cmp_result *r, const char *scene);
void rl_cmp_result_free(rl_cmp_result *r);
#if defined(__GNUC__)
__attribute__((format(printf, 9, 10)))
#endif
rl_cmp_check *rl_cmp_add_check(rl_cmp_result *r, const char *pass, const char *metric, double value,
                               double warn, double fail, int higher_is_better, double noise,
                               const char *fmt, ...);
#if defined(__GNUC__)
__attribute__((format(printf, 8, 9)))
#endif
rl_cmp_finding *rl_cmp_add_finding(rl_cmp_result *r, const char *pass, int ray, int px, int py,
                                   rl_blame blame, const char *what, const char *fmt, ...);
/* A pass's blame counts (indexed by rl_blame) as its two checks: METRIC,
 * the disagreements not proven to be POV-Ray's (limit 0), its text `intro`
 * then the counts; and "POV-Ray defects" (WARN when any), counted in
 * `unit`, `suffix` closing its text. */
void rl_cmp_add_blame_checks(rl_cmp_result *r, const char *pass, const char *metric, const int nblame[5],
                             const char *intro, const char *unit, const char *suffix);
void rl_cmp_add_image(rl_cmp_result *r, const char *relpath);
rl_verdict rl_cmp_finish(rl_cmp_result *r);
int rl_cmp_exit_code(const rl_cmp_result *r);
const char *rl_cmp_blame_str(rl_blame b);
/* The verdict a check counts with: an xfail check that FAILs counts as
 * PASS (shown XFAIL), one that passes counts as FAIL (XPASS). */
rl_verdict rl_cmp_check_effective(const rl_cmp_check *c);
const char *rl_cmp_check_label(const rl_cmp_check *c);

void rl_cmp_print(FILE *out, const rl_cmp_result *r);
void rl_cmp_write_json(FILE *out, const rl_cmp_result *r);
rl_status rl_cmp_read_json(const char *path, rl_cmp_result **rs, int *n, rl_diag *d);

void rl_cmp_stats(const double *v, int n, rl_cmp_stats_t *st);

/* Returns false on a malformed line (message in d). */
bool rl_cmp_parse_probe_line(const char *line, rl_pov_hit *ph);
rl_status rl_cmp_read_probes(const char *path, rl_pov_hit **ph, int *n, rl_diag *d);
/* n must be the scene's ray count (else a FAIL check says so). */
rl_status rl_cmp_probes(const rl_scene *s, const rl_pov_hit *ph, int n, rl_cmp_result *r);

double rl_cmp_accuracy(const rl_scene *s, int k);
struct rl_hit;
double rl_cmp_pov_error(const rl_scene *s, int k, rl_ray ray, const struct rl_hit *h);

bool rl_cmp_pass_needed(const rl_scene *s, rl_pov_pass pass);
/* What one scene's comparison reads (raylab compare's flags). */
#define RL_CMP_MAX_IMAGES 8
#define RL_CMP_MAX_XFAIL 32
typedef struct rl_cmp_inputs {
    const char *pov_dir;        /* DIR/probe.hits, DIR/PASS.png for the passes the scene needs */
    const char *probe_file;     /* or these, explicitly */
    int nimages;
    const char *image_pass[RL_CMP_MAX_IMAGES], *image_file[RL_CMP_MAX_IMAGES];
    const char *effect;         /* the effect the image passes show (NULL: the first of each kind) */
    const char *out_dir, *rel;  /* report images, and how the report refers to them */
    bool expects;               /* the scene's expect entries as checks */
    int nxfail;
    const char *xfail[RL_CMP_MAX_XFAIL];   /* PASS:METRIC expected to fail */
} rl_cmp_inputs;

/* The whole comparison of one scene into r (initialised by the caller):
 * probes, the picture, the image passes (object first: position reads it),
 * expects, --xfail, then rl_cmp_finish.  A missing or unreadable input is a
 * failed `input` check, not an error; RL_OK unless the probes could not be
 * compared at all. */
rl_status rl_cmp_scene(const rl_scene *s, const rl_cmp_inputs *in, rl_cmp_result *r);

rl_status rl_cmp_image_pass(const rl_scene *s, rl_pov_pass pass, const char *effect, const char *png, const char *aux_png,
                            const char *outdir, const char *relprefix, rl_cmp_result *r, rl_diag *d);

/* The report's pictures of a scene: POV-Ray's beauty pass (PNG), and the
 * same with the probe rays' first hits drawn over it: the solver's as red
 * dots, POV-Ray's (ph, the probe pass, may be NULL) as green rings. */
rl_status rl_cmp_beauty(const rl_scene *s, const char *png, const rl_pov_hit *ph, int nph, const char *outdir,
                        const char *rel, rl_cmp_result *r, rl_diag *d);

/* POV-Ray's beauty pass (PNG) against `raylab render` of the same size,
 * off a one-pixel edge band (cmp_render.c); writes render-raylab.png and
 * render-diff.png to outdir. */
rl_status rl_cmp_render(const rl_scene *s, const char *png, const char *outdir, const char *rel, rl_cmp_result *r,
                        rl_diag *d);

rl_status rl_cmp_report_write(const char *dir, rl_cmp_result *rs, int n, const rl_cmp_result *base,
                              int nbase, rl_diag *d);

#endif
