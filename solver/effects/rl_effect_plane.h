/* rl_effect_plane.h: closed-form optical effects on planes (SPEC 5.1, 5.2):
 * shadows and mirror images of points and segments, their projection onto a
 * picture plane and their clipping by a polygon.  Pure geometry on rl_vec3;
 * nothing here knows the scene model.
 *
 * Sources.  A light or an observer is near (a point) or far (the book's
 * direction): light V_q = q - L (near), V_q = -L (far); observer
 * S_q = S - q (near), S_q = S (far).
 *
 * Shadow (1.144, 1.145, Table 1.5):
 *   rl_shadow_point(pl, L, q, &sh)        class of t_q, t_q, v_q and q' =
 *       q + t_q V_q; PARALLEL (v_q = 0) leaves sh.p = q
 *   rl_shadow_side_visible(pl, L, S)      v_p0 sigma < 0: the observer sees
 *       the lit side of the plane
 *   rl_shadow_point_visible(pl, L, S, &sh)  the side test and t_q >= 0
 *   rl_shadow_segment(pl, L, a, b, &frag) the real shadow of segment ab:
 *       NONE, SEGMENT [a, b] or RAY (start a, direction b); returns the kind
 *   rl_shadow_segment_imag(pl, L, a, b, out[2])  the imaginary parts of the
 *       same line image (behind the plane or beyond the light), for drawing
 *       dashed; returns how many fragments (0..2)
 *
 * Mirror {p0, V, W}, N = V x W (1.148-1.150, Table 1.7):
 *   rl_mirror_exact(m, S, q, &img)       the linear system 1.148a (near) or
 *       1.148b (far); RL_ESINGULAR when the observer lies in the mirror plane
 *       (near), looks along it (far), or the line of sight from S to the
 *       mirror point runs parallel to the mirror (near, lambda = -1); img
 *       untouched then
 *   rl_mirror_geometric(m, S, q, &img)   the mirror point q0 (1.149) and the
 *       line of sight to it (1.150); same outputs and failure as above
 *   rl_mirror_segment(m, S, a, b, &frag)  Table 1.7 on the mirror points:
 *       [a0, b0], [a0, d], [d, b0] or NONE; d = crossing of ab with the plane
 *   rl_mirror_segment_imag(m, S, a, b, &frag)  the imaginary part, the same way
 *
 * Picture plane {o, e1, e2}; picture coordinates [u v 0] with
 * X = o + e1 u + e2 v.  Central projection from a near observer, parallel
 * projection along a far one:
 *   rl_project_point(pic, S, p, &uv)     false when the line of sight is
 *       parallel to the picture plane or p is not in front of the observer
 *   rl_project_fragment(pic, S, &frag, &out)  a segment or a ray to the
 *       picture (a ray may become a segment ending at its vanishing point);
 *       returns the kind, NONE when it has no image
 *
 * Clipping, in picture coordinates (x, y of rl_vec3), of a segment
 * a + (b - a) s, s in [0, 1], or a ray a + b s, s >= 0:
 *   rl_clip_convex(poly, n, &frag, &piece)   Table 1.6 (Cyrus-Beck): keep s
 *       from max(s_in, 0) to s_out; convex polygon of either orientation;
 *       returns 0 or 1 pieces
 *   rl_clip_polygon(poly, n, &frag, pieces, max)  any simple polygon, convex
 *       or not (even-odd): the inside pieces in increasing s, touching ones
 *       merged; returns the count, or -1 if more than max
 *   rl_mirror_clip(mverts, n, S, pic, &img, pieces, max)  a mirror image
 *       fragment (3D) clipped by the mirror polygon (3D vertices), both
 *       projected from S onto pic; -1 when a projection fails or max is short
 *
 * Degenerate input never gives NaN: it gives PARALLEL, NONE, false or
 * RL_ESINGULAR as stated.
 */
#ifndef RL_EFFECT_PLANE_H
#define RL_EFFECT_PLANE_H

#include <stdbool.h>

#include "rl_status.h"
#include "rl_vec.h"

typedef struct rl_fx_source {
    bool far;
    rl_vec3 pos;                /* near: the point; far: the book's L or S */
} rl_fx_source;

typedef struct rl_fx_plane { rl_vec3 p0, N; } rl_fx_plane;
typedef struct rl_fx_mirror { rl_vec3 p0, V, W; } rl_fx_mirror;
typedef struct rl_fx_picture { rl_vec3 o, e1, e2; } rl_fx_picture;

/* The class of t_q; the order is the order of Table 1.5's columns. */
typedef enum rl_tq_class {
    RL_TQ_PARALLEL,   /* v_q = 0: the light ray is parallel to the plane */
    RL_TQ_BEYOND,     /* t_q < -1: q is farther from the plane than the light (near light only) */
    RL_TQ_BEHIND,     /* -1 <= t_q < 0 (far light: t_q < 0): the plane is between light and q */
    RL_TQ_ON_PLANE,   /* t_q = 0 */
    RL_TQ_REAL        /* t_q > 0 */
} rl_tq_class;

typedef struct rl_fx_shadow {
    rl_tq_class cls;
    double v, t;      /* v_q = V_q o N, t_q */
    rl_vec3 p;        /* q' (imaginary for BEHIND, BEYOND) */
} rl_fx_shadow;

typedef enum rl_frag_kind { RL_FRAG_NONE, RL_FRAG_SEGMENT, RL_FRAG_RAY } rl_frag_kind;

/* SEGMENT [a, b]; RAY a + b s, s >= 0 (b is the direction). */
typedef struct rl_fragment {
    rl_frag_kind kind;
    rl_vec3 a, b;
} rl_fragment;

typedef struct rl_fx_image {
    rl_vec3 p;        /* q' on the mirror: where the image is seen */
    rl_vec3 q0;       /* the mirror point (1.149): the 3D image */
    double t, tau;    /* q' = p0 + V t + W tau */
    double lambda;    /* M = lambda S_p (1.147) */
    bool real;        /* lambda >= 0 */
} rl_fx_image;

/* A clipped piece: parameters s0 < s1 along the fragment and their points. */
typedef struct rl_piece {
    double s0, s1;
    rl_vec3 a, b;
} rl_piece;

static inline bool rl_tq_real(rl_tq_class c) { return c == RL_TQ_REAL || c == RL_TQ_ON_PLANE; }

rl_tq_class rl_shadow_point(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 q, rl_fx_shadow *out);
bool rl_shadow_side_visible(const rl_fx_plane *pl, rl_fx_source light, rl_fx_source obs);
bool rl_shadow_point_visible(const rl_fx_plane *pl, rl_fx_source light, rl_fx_source obs, const rl_fx_shadow *sh);
rl_frag_kind rl_shadow_segment(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, rl_fragment *out);
int rl_shadow_segment_imag(const rl_fx_plane *pl, rl_fx_source light, rl_vec3 a, rl_vec3 b, rl_fragment out[2]);

rl_status rl_mirror_exact(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 q, rl_fx_image *out);
rl_status rl_mirror_geometric(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 q, rl_fx_image *out);
rl_frag_kind rl_mirror_segment(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b, rl_fragment *out);
rl_frag_kind rl_mirror_segment_imag(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b,
                                    rl_fragment *out);

bool rl_project_point(const rl_fx_picture *pic, rl_fx_source obs, rl_vec3 p, rl_vec3 *uv);
rl_frag_kind rl_project_fragment(const rl_fx_picture *pic, rl_fx_source obs, const rl_fragment *in,
                                 rl_fragment *out);

int rl_clip_convex(const rl_vec3 *poly, int n, const rl_fragment *f, rl_piece *out);
int rl_clip_polygon(const rl_vec3 *poly, int n, const rl_fragment *f, rl_piece *out, int max);
int rl_mirror_clip(const rl_vec3 *mverts, int n, rl_fx_source obs, const rl_fx_picture *pic,
                   const rl_fragment *img, rl_piece *out, int max);

#endif
