/* stress.h: the case generators and checks of test_stress.c (tests/
 * util_stress*.c).  Every stress_*_case draws one case from the shared
 * generator (util.h), solves it, checks it against ref.h and counts it in
 * run->count; a failed check prints the family, case, seed and numbers and
 * bumps run->fails.
 *   stress_ellipsoid_case(run, i, implicit, squared)  ellipsoids at scales
 *       1e-6..1e6 (one case in ten 1e-150..1e150), direction lengths
 *       1e-6..1e6 (one in ten 1e-300..1e300), axis ratios to 1e6 (nearly
 *       singular matrices), rays random, tangent, grazing (1e-1..1e-14 off)
 *       and starting on the surface; as a quadric, an implicit surface, or
 *       the implicit square g^2 (multiple roots, normals checked)
 *   stress_ellipsoid_kind(run, i, kind)  the same by kind, and as a
 *       parametric surface (STRESS_PARAMETRIC: longitude and colatitude,
 *       poles where p_u = 0, the default guaranteed method and its tree)
 *   stress_plane_case     rays within 1e-15..1 of parallel to a plane
 *   stress_tir_case       refraction within 1e-15..1e-1 of total reflection
 *   stress_spawn_case     secondary rays from quadric (or implicit) spheres
 *   stress_pole_case      1/(x - a) and (x - b)/(x - a): no pole as a hit
 *   stress_thin_case      shells 2^-10..2^-40 thin: four roots or spans
 *   stress_many_roots_case  sin(K x) with hundreds of roots on one ray: the
 *       RL_MAX_HITS cap reported as an undecided rest, never silent
 *   stress_report(run)    one line of counts
 */
#ifndef RL_TEST_STRESS_H
#define RL_TEST_STRESS_H

#include <stdbool.h>
#include <stdint.h>

typedef struct stress_counts {
    long cases, roots, hits, tangent, undecided_roots, spans, undefined_normals, capped;
} stress_counts;

typedef struct stress_run {
    const char *name;
    uint64_t seed;
    int fails;
    stress_counts count;
} stress_run;

void stress_ellipsoid_case(stress_run *run, int i, bool implicit, bool squared);
typedef enum stress_kind { STRESS_QUADRIC, STRESS_IMPLICIT, STRESS_SQUARED, STRESS_PARAMETRIC } stress_kind;
void stress_ellipsoid_kind(stress_run *run, int i, stress_kind kind);
void stress_plane_case(stress_run *run, int i);
void stress_tir_case(stress_run *run, int i);
void stress_spawn_case(stress_run *run, int i, bool implicit);
void stress_pole_case(stress_run *run, int i);
void stress_thin_case(stress_run *run, int i);
void stress_many_roots_case(stress_run *run, int i);
void stress_report(const stress_run *run);

#endif
