/* trace_box.h: skipping an object whose box a ray cannot use (trace_box.c).
 *
 *   rl_trace_box_skip(o, r, tmin, tmax)  true when the line misses the
 *       object's box (rl_object_box: an enclosure of the whole surface,
 *       widened here by more than rounding) or meets it only before tmin
 *       or after tmax: then the object has no valid hit in [tmin, tmax],
 *       so a scene query may pass it by.  False when the object has no box.
 *       The widened box is computed at the object's first query and kept in
 *       o->trace_box (safe from several threads at once); rl_object_changed
 *       drops it.
 */
#ifndef TRACE_BOX_H
#define TRACE_BOX_H

#include <stdbool.h>

#include "rl_scene.h"
#include "rl_vec.h"

bool rl_trace_box_skip(const rl_object *o, rl_ray r, double tmin, double tmax);

#endif
