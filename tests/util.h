/* util.h: helpers shared by test programs (tests/util_*.c are linked into
 * every test).
 *   test_seed(name)     the seed of a property test: RAYLAB_SEED if set, else
 *                       a fixed default; printed, so a failure can be re-run
 *   test_seed_or(name, dflt)   the same with the program's own default
 *   test_uniform(), test_range(lo, hi), test_log_range(lo, hi)  splitmix64
 *   test_scene(text)    parse a scene from a string, or fail the test
 *   test_tmpdir()       a fresh temporary directory, made on the first call
 *                       and removed with its contents at exit
 *   test_rmtree(dir)    remove a scratch directory and what it holds; the
 *                       exit status of rm
 *   test_render_prepare(s, w, h, &rs)   the scene prepared as raylab render
 *                       prepares it, at w x h (povgen's view and extent);
 *                       aborts when it cannot be
 *   test_same_root(a, b, rel)   |t_a - t_b| within both error bounds and
 *                       rel |t_a|
 *   test_lost_roots(what, a, na, b, nb, ray, seed)   how many certified
 *                       roots of a have no root of b (test_same_root, rel
 *                       1e-15; an unresolved zone of b counts) beside them,
 *                       each printed on stderr with `what`, the ray and seed
 */
#ifndef RL_TEST_UTIL_H
#define RL_TEST_UTIL_H

#include <stdbool.h>
#include <stdint.h>

#include "rl_render.h"
#include "rl_scene.h"
#include "rl_trace.h"

uint64_t test_seed(const char *name);
uint64_t test_seed_or(const char *name, uint64_t dflt);
double test_uniform(void);
double test_range(double lo, double hi);
double test_log_range(double lo, double hi);
rl_scene *test_scene(const char *text);
const char *test_tmpdir(void);
int test_rmtree(const char *dir);
void test_render_prepare(const rl_scene *s, int w, int h, rl_render_scene *rs);
bool test_same_root(const rl_hit *a, const rl_hit *b, double rel);
int test_lost_roots(const char *what, const rl_hit *a, int na, const rl_hit *b, int nb, int ray, uint64_t seed);

#endif
