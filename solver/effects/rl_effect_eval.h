/* rl_effect_eval.h: evaluate a scene's `effect` blocks (SPEC 5): with the
 * closed forms of rl_effect_plane.h on planes and polygons, numerically
 * (rl_effect_curved.h) on curved receivers; polyhedra, polylines and points
 * as casters.
 *
 *   rl_fx_run_eval(s, k, g, per_edge, &run, why, n)  effect k of scene s at
 *       its g-th gamma (0-based; an effect without a series has one, 1):
 *       the source points and their images, the image of every edge (3D,
 *       projected onto the picture plane, clipped by the projected receiver
 *       or mirror outline).  per_edge > 0 overrides the effect's own.
 *       RL_EINVAL with a message in why: refraction on a plane, a receiver
 *       the curved solver cannot take yet (a kind with neither parameters
 *       nor an equation, or an unbounded quadric: "not yet: ..."), refraction through an
 *       opaque body, no observer, a caster that is no point set.
 *       On error run holds nothing to free.
 *   rl_fx_ngamma(e)              how many runs the effect's series has
 *   rl_fx_run_free(&run)         NULL-safe, idempotent
 *   rl_fx_svg(f, run)            the picture-plane view as SVG to f: object
 *       edges grey, outline blue, the effect red (clipped pieces when there
 *       is an outline), imaginary parts dashed; rays drawn to the view's
 *       edge.  Returns false on a write error.
 *
 * Source points: with per_edge 0 the caster's vertices (edge -1); with
 * per_edge N >= 2 each edge as N points s = j / (N - 1) (the book's "each
 * edge as N points").  Each has one image on a plane (none when the light
 * ray or the line of sight is parallel to it); multiplicity counts the real
 * ones.  Image fields: shadow: p = q', lambda = t_q; mirror: p = q' on the
 * mirror, q0 the mirror point, lambda of 1.147.  visible: real, seen
 * (shadow: 1.145; mirror: lambda >= 0) and inside the outline when there is
 * one; occlusion by other objects is not tested yet.  Curved: each point's
 * certified says rl_fx_certify proved its images complete (mirror and
 * refraction on receivers with parameters; false elsewhere), and the run
 * counts them (ncertified; certified when all are).
 */
#ifndef RL_EFFECT_EVAL_H
#define RL_EFFECT_EVAL_H

#include <stdio.h>

#include "rl_effect_plane.h"
#include "rl_scene.h"

#define RL_FX_MAX_PIECES 16

typedef struct rl_fx_img {
    bool exists;                /* false: parallel or singular, no image */
    rl_vec3 p, q0;
    double lambda, v;           /* v = v_q = V_q o N (shadow) or (q - p0) o N (mirror) */
    rl_tq_class cls;            /* shadow only */
    bool real, visible;
    bool has_uv;                /* curved: the receiver's parameters */
    double u, w;                /* (u, v) of p(u, v); w is v (v is taken) */
    double residual;            /* curved: |F| / scale of the solution */
    rl_vec3 N;                  /* curved: the receiver's raw normal at p */
} rl_fx_img;

typedef struct rl_fx_point {
    int edge;                   /* -1: a vertex */
    int va, vb;                 /* edge ends (va = vb = the vertex) */
    double s;                   /* q = v_a + (v_b - v_a) s */
    rl_vec3 q;
    int multiplicity;
    rl_fx_img img;              /* planes: the one image */
    int nimgs;                  /* every image: planes 0 or 1 (&img), curved any */
    rl_fx_img *imgs;
    bool refined;               /* curved: added at a break, not one of the N */
    bool certified;             /* curved: proven that imgs are all the images (rl_fx_certify) */
} rl_fx_point;

/* Curved: where the real image count changes along an edge. */
typedef struct rl_fx_cbreak {
    double s0, s1;              /* s1 - s0 <= 1e-9 */
    int before, after;
} rl_fx_cbreak;

/* Curved: a fragment, images of neighbouring source points of one edge
 * (pt[k], im[k]: point index into run->points and image index into it). */
typedef struct rl_fx_poly {
    int n;
    int *pt, *im;
    bool real;
} rl_fx_poly;

typedef struct rl_fx_edge {
    int va, vb;
    bool has_d;
    rl_vec3 d;                  /* where the edge crosses the receiving plane */
    rl_fragment frag, imag[2];  /* real image (3D) and imaginary parts */
    int nimag;
    rl_fragment proj, proj_imag[2];   /* in picture coordinates */
    int npieces;                /* -1: clipping failed; pieces of proj inside the outline */
    rl_piece pieces[RL_FX_MAX_PIECES];
    int nbreaks, npolys;        /* curved */
    rl_fx_cbreak *breaks;
    rl_fx_poly *polys;
} rl_fx_edge;

typedef struct rl_fx_run {
    const rl_effect *effect;
    double gamma;
    rl_fx_source light, observer;
    rl_fx_picture picture;
    bool side_visible;          /* shadow: 1.145's v_p0 sigma < 0 */
    int npoints;
    rl_fx_point *points;
    int nedges;
    rl_fx_edge *edges;
    int nverts;                 /* caster vertices projected, for drawing */
    rl_vec3 *verts_proj;
    bool *verts_ok;
    int noutline;               /* receiver / mirror outline, 3D and projected */
    rl_vec3 *outline, *outline_proj;
    bool outline_ok;            /* every outline vertex projected */
    bool curved;                /* solved numerically (the fields below) */
    int nu, nv;                 /* start grid (or the explicit lists' lengths) */
    bool rule_met;              /* the start rule's criterion held */
    bool explicit_starts;       /* the effect's starts_u / starts_v */
    bool certified;             /* curved: every point certified (and there are points) */
    int ncertified;             /* curved: how many points are */
    double n;                   /* refraction: n1 / n2 */
    int niso;                   /* curved: receiver iso-lines for drawing, */
    rl_vec3 *iso;               /* niso x RL_FX_ISO_PTS points, projected */
} rl_fx_run;

#define RL_FX_ISO_PTS 48

int rl_fx_ngamma(const rl_effect *e);
rl_status rl_fx_run_eval(const rl_scene *s, int k, int g, int per_edge, rl_fx_run *run, char *why, size_t whyn);
void rl_fx_run_free(rl_fx_run *run);
bool rl_fx_svg(FILE *f, const rl_fx_run *run);

#endif
