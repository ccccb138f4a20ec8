/* rl_camera.h: the observer as a pixel-exact camera, shared by the solver
 * and povgen so that the solver's primary ray through pixel (i, j) is the
 * ray POV-Ray 3.7 shoots through the same pixel (SPEC section 8).
 *
 *   rl_camera_view(cam, w, h, back, &view)  the camera's POV-Ray vectors
 *   rl_view_ray(view, i, j, &ray)            primary ray of pixel column i,
 *                                            row j from the top
 *   rl_view_ray_at(view, x0, y0, &ray)       ray at screen coordinates
 *   rl_view_project(view, p, &px, &py)       world point to continuous pixel
 *                                            coordinates (inverse of the above)
 *   rl_camera_ray(cam, i, j, &ray)           view with the camera's own size
 *                                            and origin, then rl_view_ray
 *
 * The pixel formula (POV-Ray, no anti-aliasing, W x H image):
 *   x0 = (i + 0.5)/W - 0.5,   y0 = 0.5 - (j + 0.5)/H
 *   perspective:  origin location, direction  direction + x0 right + y0 up
 *   orthographic: origin location + x0 right + y0 up, direction  direction
 * The ray's direction is returned normalized (POV-Ray normalizes too), so the
 * ray parameter t is a distance.
 *
 * Handedness.  raylab's world is right-handed (the book's).  POV-Ray calls
 * itself left-handed only because its default right is +x, up +y and
 * direction +z; its ray formula is plain vector arithmetic and never looks at
 * handedness unless look_at or sky re-derive the vectors.  povgen therefore
 * writes location, direction, right and up explicitly (never look_at,
 * never angle) as computed here, in world coordinates:
 *   d = unit(look_at - pos)          view direction (near and far alike)
 *   r = unit(d x up)                 image right: in a right-handed world the
 *                                    observer looking along d with head up
 *                                    sees d x up on his right, so the picture
 *                                    is not mirrored
 *   u = r x d                        image up, orthogonal to d and r
 *   near (perspective, horizontal angle A):
 *     direction = d, right = 2 tan(A/2) r, up = 2 tan(A/2) (H/W) u
 *   far (orthographic, view width X):
 *     direction = d, right = X r, up = X (H/W) u,
 *     location = look_at - max(|look_at - pos|, back) d
 * `back` moves a far observer's image plane behind everything of interest
 * (povgen passes the scene's extent); it changes only where the parallel
 * rays start, not which points they meet in front of the plane.
 */
#ifndef RL_CAMERA_H
#define RL_CAMERA_H

#include <stdbool.h>

#include "rl_status.h"
#include "rl_vec.h"

/* The observer as the scene file states it. */
typedef struct rl_camera {
    bool present;
    bool far;                   /* far observer: orthographic along dir */
    rl_vec3 pos;                /* near: eye; far: a point on the view axis (look_at - dir) */
    rl_vec3 look_at, up;
    double fov_deg;             /* near: horizontal angle */
    double width;               /* far: width of the view in scene units */
    int image_w, image_h;
} rl_camera;

typedef struct rl_view {
    bool ortho;                  /* far observer: orthographic */
    rl_vec3 location, direction, right, up;   /* POV-Ray's camera vectors */
    int w, h;                    /* image size in pixels */
} rl_view;

/* Build the view of `cam` for a w x h image (w or h <= 0: the camera's
 * image_w / image_h, which must then be positive).  back >= 0 (far only).
 * RL_EINVAL when the camera is absent, look_at == pos, up is parallel to the
 * view direction, the angle is outside (0, 180) degrees, the width is not
 * positive, or the size is not positive. */
rl_status rl_camera_view(const rl_camera *cam, int w, int h, double back, rl_view *out);

/* Primary ray through the centre of pixel (i, j); i, j may lie outside the
 * image (the formula extends). */
void rl_view_ray(const rl_view *v, int i, int j, rl_ray *ray);

/* Ray at screen coordinates x0, y0 in [-0.5, 0.5] (+x0 right, +y0 up). */
void rl_view_ray_at(const rl_view *v, double x0, double y0, rl_ray *ray);

/* Continuous pixel coordinates of world point p: pixel (i, j) covers
 * px in [i, i+1), py in [j, j+1).  False (px, py untouched) when p is not in
 * front of the camera (perspective: on or behind the eye plane). */
bool rl_view_project(const rl_view *v, rl_vec3 p, double *px, double *py);

/* rl_camera_view(cam, 0, 0, 0, .) then rl_view_ray. */
rl_status rl_camera_ray(const rl_camera *cam, int i, int j, rl_ray *ray);

#endif
