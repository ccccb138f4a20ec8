/* rl_rayio.h: the ray line format of `raylab rays` (and `povgen --rays`).
 *
 *   rl_ray_parse_line(line, &ray, &col, &why)
 *       one line `qx qy qz vx vy vz`: numbers separated by blanks or commas,
 *       a `#` comment may follow.  Returns 1 for a ray, 0 for a blank or
 *       comment line, -1 on a syntax error (not 6 finite numbers, or text
 *       after them) and -2 for a zero direction, both with *col (1-based)
 *       and *why set.
 */
#ifndef RL_RAYIO_H
#define RL_RAYIO_H

#include "rl_vec.h"

int rl_ray_parse_line(const char *line, rl_ray *r, int *col, const char **why);

#endif
