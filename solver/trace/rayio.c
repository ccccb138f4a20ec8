#include "rl_rayio.h"

#include <math.h>
#include <stdlib.h>

static int blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

int rl_ray_parse_line(const char *line, rl_ray *r, int *col, const char **why)
{
    const char *p = line;
    while (blank(*p))
        p++;
    if (*p == 0 || *p == '#')
        return 0;
    double v[6];
    for (int k = 0; k < 6; k++) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        char *end;
        v[k] = strtod(p, &end);
        if (end == p || !(v[k] - v[k] == 0)) {
            *col = (int)(p - line) + 1;
            *why = end == p ? "expected 6 numbers: qx qy qz vx vy vz" : "not a finite number";
            return -1;
        }
        p = end;
    }
    while (blank(*p) || *p == ',')
        p++;
    if (*p && *p != '#') {
        *col = (int)(p - line) + 1;
        *why = "unexpected text after 6 numbers";
        return -1;
    }
    r->q = rl_v3(v[0], v[1], v[2]);
    r->v = rl_v3(v[3], v[4], v[5]);
    if (r->v.x == 0 && r->v.y == 0 && r->v.z == 0) {  /* not len2: 1e-300 squared underflows */
        *col = 1;
        *why = "the direction is zero";
        return -2;
    }
    return 1;
}
