#include <stdio.h>
#include <stdlib.h>

#include "rl_povgen.h"
#include "rl_render.h"
#include "util.h"

void test_render_prepare(const rl_scene *s, int w, int h, rl_render_scene *rs)
{
    rl_view v;
    rl_vec3 lo, hi;
    if (rl_povgen_view(s, w, h, &v) != RL_OK) {
        fprintf(stderr, "test_render_prepare: no %d x %d view of the scene\n", w, h);
        abort();
    }
    rl_povgen_extent(s, &lo, &hi);
    if (rl_render_prepare(s, &v, lo, hi, rs) != RL_OK) {
        fprintf(stderr, "test_render_prepare: rl_render_prepare failed\n");
        abort();
    }
}
