/* fuzz_targets.h: the entry points fed by the libFuzzer harnesses
 * (tests/fuzz/fuzz_*.c, `make fuzz`) and by the corpus replay in `make test`
 * (tests/test_fuzz_replay.c), so both run exactly the same code.
 *
 *   fz_scene(data, n)    rl_scene_parse on the bytes as a scene file; a
 *                        refusal must carry a line, a column and a message
 *   fz_expr(data, n)     rl_expr_parse with variables x y z and one named
 *                        constant `a`; a parsed tree is evaluated (value,
 *                        gradient, interval) and printed as POV-Ray text,
 *                        which must be as long as rl_expr_print_pov says
 *   fz_rays(data, n)     rl_ray_parse_line on every line of the bytes; an
 *                        error must say why and point into its line
 *   fz_probes(data, n)   rl_cmp_parse_probe_line (POV-Ray's probe output, as
 *                        compare reads it) on every line; a hit it accepts
 *                        must be finite
 *   fz_effect(data, n)   rl_scene_parse, then every run of every effect
 *                        (rl_fx_run_eval with the scene's own per_edge) and
 *                        its SVG, as `raylab effect` does
 *
 * Each takes any bytes (NULs included), returns 0, and frees all it
 * allocates: a crash, a hang or a leak is the finding.
 */
#ifndef FUZZ_TARGETS_H
#define FUZZ_TARGETS_H

#include <stddef.h>
#include <stdint.h>

int fz_scene(const uint8_t *data, size_t n);
int fz_expr(const uint8_t *data, size_t n);
int fz_rays(const uint8_t *data, size_t n);
int fz_probes(const uint8_t *data, size_t n);
int fz_effect(const uint8_t *data, size_t n);

#endif
