/* The surface type table, indexed by rl_surface_kind.  Polylines and point
 * sets have no surface: rays pass them (they matter only as casters of
 * effects, and POV-Ray draws them as thin cylinders and spheres for the
 * pictures only). */
#include "rl_trace.h"

extern const rl_surface_type rl_surf_plane, rl_surf_polygon, rl_surf_quadric, rl_surf_polyhedron,
    rl_surf_implicit, rl_surf_explicit, rl_surf_parametric;

const rl_surface_type *const rl_surface_types[RL_SURF_KIND_COUNT] = {
    [RL_SURF_PLANE] = &rl_surf_plane,
    [RL_SURF_POLYGON] = &rl_surf_polygon,
    [RL_SURF_QUADRIC] = &rl_surf_quadric,
    [RL_SURF_IMPLICIT] = &rl_surf_implicit,
    [RL_SURF_EXPLICIT] = &rl_surf_explicit,
    [RL_SURF_PARAMETRIC] = &rl_surf_parametric,
    [RL_SURF_POLYHEDRON] = &rl_surf_polyhedron,
    [RL_SURF_POLYLINE] = 0,
    [RL_SURF_POINTS] = 0,
};
