/* effect_cli.h: private to raylab effect (cli/cmd_effect.c,
 * cli/effect_out_curved.c): the output of runs on curved receivers.
 *
 *   cli_fx_text_curved(f, run)         header, one line per source point with
 *       every image, one line per edge with its fragments and breaks
 *   cli_fx_json_head_curved(f, run)    the run's curved fields (starts,
 *       completeness, n)
 *   cli_fx_json_points_curved(f, run)  the source points with every image
 *   cli_fx_json_edges_curved(f, run)   per edge: breaks, fragments (3D and
 *       projected polylines) and the clipped (visible) pieces
 *   cli_fx_img_class(run, img)         real / imaginary, or a shadow's class
 */
#ifndef RL_EFFECT_CLI_H
#define RL_EFFECT_CLI_H

#include <stdio.h>

#include "rl_effect_eval.h"

void cli_fx_text_curved(FILE *f, const rl_fx_run *r);
void cli_fx_json_head_curved(FILE *f, const rl_fx_run *r);
void cli_fx_json_points_curved(FILE *f, const rl_fx_run *r);
void cli_fx_json_edges_curved(FILE *f, const rl_fx_run *r);
const char *cli_fx_img_class(const rl_fx_run *r, const rl_fx_img *im);

#endif
