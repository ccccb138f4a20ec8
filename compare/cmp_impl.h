/* cmp_impl.h: helpers shared by compare's files (not a public API). */
#ifndef RL_CMP_IMPL_H
#define RL_CMP_IMPL_H

#include <stdbool.h>

#include "rl_compare.h"
#include "rl_image.h"
#include "rl_trace.h"

bool rl_cmp_is_numeric(const rl_object *o);

/* POV-Ray's error model of one surface kind: a bound on the distance of
 * its reported point from the true hit along the ray. */
typedef struct cmp_kind {
    double (*pov_error)(const rl_scene *s, int k, rl_ray ray, const rl_hit *h);
} cmp_kind;
const cmp_kind *rl_cmp_kind_of(rl_surface_kind k);
/* True when the line is tangent to quadric k within POV-Ray's rounding of
 * the discriminant (disc and its error bound returned). */
bool rl_cmp_quadric_tangent(const rl_scene *s, int k, rl_ray ray, double *disc, double *disc_err);
/* The point lies on an edge of a polygon or of a polyhedron's face (within
 * tol): *dist gets its distance to the nearest edge.  False for other kinds. */
bool rl_cmp_on_edge(const rl_object *o, rl_vec3 p, double tol, double *dist);
/* f at p and the first-order distance |f| / |grad f|; false for kinds with
 * no equation in p alone (parametric, meshes). */
bool rl_cmp_residual(const rl_object *o, rl_vec3 p, double *f, double *dist);
/* First hit with a forced method (NULL: each object's default). */
bool rl_cmp_first_hit(const rl_scene *s, rl_ray ray, const rl_method *method, rl_hit *h);
/* Every root on the line over all objects, by the interval method, sorted,
 * flagged BEHIND / OUTSIDE / CERTIFIED / UNRESOLVED. */
int rl_cmp_line_roots(const rl_scene *s, rl_ray ray, rl_hit *hits, int max);
/* The hit is proven: closed form, or certified and not unresolved. */
bool rl_cmp_hit_certain(const rl_scene *s, const rl_hit *h);
/* Angle between two directions as lines, radians. */
double rl_cmp_angle(rl_vec3 a, rl_vec3 b);
/* A linear 16-bit code shown on a display (gamma 1/2.2), for report images. */
float rl_cmp_display(unsigned short code);
/* Write DIR/PASS-WHAT.png (8-bit) and list REL/PASS-WHAT.png among the
 * result's images; nothing without a DIR. */
rl_status rl_cmp_write_report_image(const char *dir, const char *rel, const char *pass, const char *what,
                                    const rl_image *img, rl_cmp_result *r, rl_diag *d);

/* IoU and outline distance (mean, max) of the solver's mask against
 * POV-Ray's, as checks of pass `pname`: IoU fails below 1 - (band pixels of
 * the union) / union, warns below half that; outlines warn > 0.5 / 1 px and
 * fail > 1 / 1.5 px (mean / max).  band: the silhouette band. */
struct rl_mask;
rl_status rl_cmp_mask_checks(const char *pname, const struct rl_mask *msol, const struct rl_mask *mpov,
                             const struct rl_mask *band, rl_cmp_result *r, rl_diag *d);
/* The effects against POV-Ray's pass picture (cmp_effect.c): the effect
 * the pass shows, evaluated from the camera's observer. */
rl_status rl_cmp_effect(const rl_scene *s, rl_pov_pass pass, const char *effect, const char *png,
                        const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d);

#endif
