/* raylab render --tree X,Y: the tracing tree of one pixel (SPEC section 4),
 * one ray a line, children after their parent, for teaching and debugging. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "render_cli.h"

static const char *obj_name(const rl_scene *s, int k)
{
    return k >= 0 && k < s->nobjects ? s->objects[k].name : "-";
}

static void print_node(const rl_scene *s, const rl_render_node *n, int k, bool json)
{
    if (json) {
        printf("{\"node\": %d, \"parent\": %d, \"depth\": %d, \"kind\": \"%s\", \"object\": \"%s\", "
               "\"from\": [%.17g, %.17g, %.17g], \"point\": [%.17g, %.17g, %.17g], \"t\": %.17g, "
               "\"energy\": [%.17g, %.17g, %.17g], \"weight\": %.17g, \"end\": \"%s\"}\n",
               k, n->parent, n->depth, rl_render_kind_name(n->kind), obj_name(s, n->obj), n->q.x, n->q.y, n->q.z,
               n->p.x, n->p.y, n->p.z, isfinite(n->t) ? n->t : -1, n->energy.x, n->energy.y, n->energy.z,
               n->weight, rl_render_end_name(n->end));
        return;
    }
    printf("%*s%d %-9s %-12s p %.6g %.6g %.6g  t %.6g  energy %.6g %.6g %.6g  weight %.6g  %s\n", 2 * n->depth, "",
           n->depth, rl_render_kind_name(n->kind), obj_name(s, n->obj), n->p.x, n->p.y, n->p.z, n->t, n->energy.x,
           n->energy.y, n->energy.z, n->weight, rl_render_end_name(n->end));
}

/* Depth first, so that each ray is followed by its subtree. */
static void print_sub(const rl_scene *s, const rl_render_tree *t, int k, bool json)
{
    print_node(s, &t->nodes[k], k, json);
    for (int c = k + 1; c < t->n; c++)
        if (t->nodes[c].parent == k)
            print_sub(s, t, c, json);
}

int cli_render_tree(const rl_render_scene *rs, const char *at, const rl_render_opts *o, bool json)
{
    int x, y;
    char extra;
    if (sscanf(at, "%d,%d%c", &x, &y, &extra) != 2 || x < 0 || y < 0 || x >= rs->view.w || y >= rs->view.h) {
        fprintf(stderr, "raylab render: --tree takes X,Y inside the %d x %d image\n", rs->view.w, rs->view.h);
        return CLI_EXIT_USAGE;
    }
    rl_render_tree t = {.cap = 4096};
    t.nodes = malloc((size_t)t.cap * sizeof *t.nodes);
    if (!t.nodes)
        return CLI_EXIT_USAGE;
    rl_vec3 c = rl_render_pixel(rs, x, y, o, &t, NULL);
    if (!json)
        printf("pixel %d %d of %d x %d: colour %.6g %.6g %.6g (%d rays)\n", x, y, rs->view.w, rs->view.h, c.x, c.y,
               c.z, t.n);
    for (int k = 0; k < t.n; k++)
        if (t.nodes[k].parent < 0)
            print_sub(rs->s, &t, k, json);
    if (t.n == t.cap)
        fprintf(stderr, "raylab render: the tree has more than %d rays; the rest are not shown\n", t.cap);
    free(t.nodes);
    return CLI_EXIT_OK;
}
