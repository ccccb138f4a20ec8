/* camera.c: the observer as a POV-Ray-exact camera (see rl_camera.h for the
 * pixel formula and the handedness argument). */
#include <assert.h>
#include "rl_camera.h"

#include <math.h>

rl_status rl_camera_view(const rl_camera *cam, int w, int h, double back, rl_view *out)
{
    assert(cam && out);
    if (!cam || !cam->present || !out)
        return RL_EINVAL;
    if (w <= 0 || h <= 0) {
        w = cam->image_w;
        h = cam->image_h;
    }
    if (w <= 0 || h <= 0)
        return RL_EINVAL;
    rl_vec3 axis = rl_v3_sub(cam->look_at, cam->pos);
    double dist = rl_v3_len(axis);
    if (!(dist > 0) || !isfinite(dist))
        return RL_EINVAL;
    rl_vec3 d = rl_v3_scale(axis, 1.0 / dist);
    rl_vec3 rc = rl_v3_cross(d, cam->up);
    double rl = rl_v3_len(rc);
    /* up within about 1e-9 rad of the view axis leaves no usable right */
    if (!(rl > 1e-9 * rl_v3_len(cam->up)))
        return RL_EINVAL;
    rl_vec3 r = rl_v3_scale(rc, 1.0 / rl);
    rl_vec3 u = rl_v3_cross(r, d);
    double aspect = (double)h / (double)w;
    double span;
    if (cam->far) {
        if (!(cam->width > 0) || !isfinite(cam->width) || !(back >= 0))
            return RL_EINVAL;
        span = cam->width;
        out->ortho = true;
        out->location = rl_v3_madd(cam->look_at, d, -(dist > back ? dist : back));
    } else {
        if (!(cam->fov_deg > 0 && cam->fov_deg < 180))
            return RL_EINVAL;
        span = 2.0 * tan(cam->fov_deg * (3.14159265358979323846 / 360.0));
        out->ortho = false;
        out->location = cam->pos;
    }
    out->direction = d;
    out->right = rl_v3_scale(r, span);
    out->up = rl_v3_scale(u, span * aspect);
    out->w = w;
    out->h = h;
    return RL_OK;
}

void rl_view_ray_at(const rl_view *v, double x0, double y0, rl_ray *ray)
{
    rl_vec3 off = rl_v3_add(rl_v3_scale(v->right, x0), rl_v3_scale(v->up, y0));
    if (v->ortho) {
        ray->q = rl_v3_add(v->location, off);
        ray->v = rl_v3_norm(v->direction);
    } else {
        ray->q = v->location;
        ray->v = rl_v3_norm(rl_v3_add(v->direction, off));
    }
}

void rl_view_ray(const rl_view *v, int i, int j, rl_ray *ray)
{
    double x0 = ((double)i + 0.5) / v->w - 0.5;
    double y0 = 0.5 - ((double)j + 0.5) / v->h;
    rl_view_ray_at(v, x0, y0, ray);
}

bool rl_view_project(const rl_view *v, rl_vec3 p, double *px, double *py)
{
    rl_vec3 d = rl_v3_sub(p, v->location);
    double x0, y0;
    /* right, up and direction are mutually orthogonal (rl_camera_view) */
    double rr = rl_v3_len2(v->right), uu = rl_v3_len2(v->up);
    if (v->ortho) {
        x0 = rl_v3_dot(d, v->right) / rr;
        y0 = rl_v3_dot(d, v->up) / uu;
    } else {
        double s = rl_v3_dot(d, v->direction) / rl_v3_len2(v->direction);
        if (!(s > 0))
            return false;
        x0 = rl_v3_dot(d, v->right) / (s * rr);
        y0 = rl_v3_dot(d, v->up) / (s * uu);
    }
    *px = (x0 + 0.5) * v->w;
    *py = (0.5 - y0) * v->h;
    return true;
}

rl_status rl_camera_ray(const rl_camera *cam, int i, int j, rl_ray *ray)
{
    rl_view v;
    rl_status st = rl_camera_view(cam, 0, 0, 0, &v);
    if (st != RL_OK)
        return st;
    rl_view_ray(&v, i, j, ray);
    return RL_OK;
}
