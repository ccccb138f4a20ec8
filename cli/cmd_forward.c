/* raylab forward: forward ray tracing from the lights (SPEC section 4), a
 * light map seen from the scene's camera, and the book's argument for
 * backward tracing as two numbers. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "render_cli.h"

static const char forward_help[] =
    "usage: raylab forward SCENE --rays N -o FILE.png [--seed S] [--width W --height H]\n"
    "                      [--threads N] [--depth D] [--threshold X] [--bits 8|16]\n"
    "Forward ray tracing: about N rays from each light in all directions (an\n"
    "m x m stratified grid over the sphere, m = floor(sqrt(N)), jittered from\n"
    "--seed), followed through mirrors and refracting bodies; each deposits its\n"
    "energy on the first diffuse surface it reaches.  The light map is that\n"
    "energy seen from the scene's camera (D C E, E the irradiance, linear): the\n"
    "caustic of a glass body shows where backward tracing (raylab render) draws\n"
    "a plain shadow.  Prints the fraction of emitted rays whose deposits the\n"
    "camera sees, and the fraction that reach the observer's eye directly (pass\n"
    "within 1 % of the scene's radius of it, before any diffuse surface).\n";

int rl_cmd_forward(int argc, char **argv)
{
    rargs a;
    int rc = cli_render_parse(argc, argv, &a, forward_help);
    if (rc)
        return rc < 0 ? CLI_EXIT_OK : rc;
    if (!a.out || a.rays < 1) {
        fprintf(stderr, "raylab forward: give --rays N and -o FILE.png\n");
        return CLI_EXIT_USAGE;
    }
    rl_scene *s;
    rl_render_scene rs;
    if (!cli_render_open(&a, &s, &rs))
        return CLI_EXIT_USAGE;
    int w = rs.view.w, h = rs.view.h;
    float *rgb = malloc((size_t)w * (size_t)h * 3 * sizeof *rgb);
    rl_forward_opts fo = {a.rays, a.seed, a.ro.depth, a.ro.threshold, a.threads};
    rl_forward_stats st;
    rc = CLI_EXIT_USAGE;
    if (rgb && rl_render_forward(&rs, &fo, rgb, &st) == RL_OK) {
        rc = cli_render_write_png(a.out, rgb, w, h, a.bits);
        double n = (double)st.emitted;
        printf("emitted %ld rays from %d light(s)\n", st.emitted, rs.nlights);
        printf("deposited on a diffuse surface: %ld (%.4g%%)\n", st.deposited, 100.0 * st.deposited / n);
        printf("seen by the camera: %ld (%.4g%%)\n", st.seen, 100.0 * st.seen / n);
        printf("reached the observer directly: %ld (%.4g%%)\n", st.direct, 100.0 * st.direct / n);
    } else {
        fprintf(stderr, "raylab forward: cannot trace (no light, or out of memory)\n");
    }
    free(rgb);
    rl_render_release(&rs);
    rl_scene_free(s);
    return rc;
}
