#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "util.h"

static uint64_t state;

uint64_t test_seed(const char *name)
{
    return test_seed_or(name, 20261213u);
}

uint64_t test_seed_or(const char *name, uint64_t dflt)
{
    const char *env = getenv("RAYLAB_SEED");
    uint64_t s = env ? strtoull(env, NULL, 0) : dflt;
    printf("# %s: seed %llu (set RAYLAB_SEED to repeat)\n", name, (unsigned long long)s);
    state = s;
    return s;
}

double test_uniform(void)
{
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
}

double test_range(double lo, double hi)
{
    return lo + (hi - lo) * test_uniform();
}

double test_log_range(double lo, double hi)
{
    return exp(test_range(log(lo), log(hi)));
}

rl_scene *test_scene(const char *text)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    if (rl_scene_parse(text, "test", &s, &d) != RL_OK) {
        fprintf(stderr, "test scene: %d:%d: %s\n", d.line, d.col, d.msg);
        abort();
    }
    return s;
}
