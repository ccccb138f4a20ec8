# Example 1.12 (SPEC section 5.2): a pyramid and a plane mirror, a
# parallelogram whose three vertices are the plane's axis intercepts
# hx = 1, hy = 3, hz = 2 (6x + 2y + 3z - 6 = 0, N = [6 2 3], p0 = [0 0 2]);
# near observer S = [1 1 sqrt(8)].  The book does not say which fourth
# vertex completes the parallelogram; this scene takes [-1 3 2], opposite
# [1 0 0].  p4 lies behind the mirror (v_4 = -3) and has no real image.
#
# `raylab effect mirror` evaluates the `effect` entry: the mirror points
# p0_i (1.149), the crossings d14, d24, d34 and the six image segments of
# Table 1.7, centrally projected from S onto the picture plane xy and
# clipped by the projected mirror, once per gamma of the book's series
# (the observer at gamma S).  Here the rays from each vertex along the normal give the book's
# orientation indicators and mirror points: the ray p_i - N s meets the
# plane at s = v_i / |N|^2, and the mirror point is p_i - 2 s N.
material glass_mirror { mirror }
material stone { color 0.8 0.5 0.3 }

object mirror {
  polygon
  vertex 1 0 0
  vertex 0 3 0
  vertex -1 3 2
  vertex 0 0 2
  material glass_mirror
}
object pyramid {
  polyhedron
  vertex 2 2 -2
  vertex 1 3 1
  vertex 4 2 -1
  vertex 1 0 -1
  face 1 2 3
  face 1 2 4
  face 1 3 4
  face 2 3 4
  material stone
}

light lamp { point 6 8 10 }
camera { position 1 1 sqrt(8)  look_at 0 1.5 1  fov 100  size 320 240 }
effect image { kind mirror  object pyramid  on mirror  picture xy  gamma 1 2 5 }

# p_i + (-N) s meets the plane at s = v_i / |N|^2 = v_i / 49, so the book's
# v_i = 4, 9, 19 are 49 s; p4 (v_4 = -3) needs +N.
ray n1 2 2 -2  -6 -2 -3
expect n1.root[1] on mirror = 4/49 tol 1e-12
ray n2 1 3 1  -6 -2 -3
expect n2.root[1] on mirror = 9/49 tol 1e-12
ray n3 4 2 -1  -6 -2 -3
expect n3.root[1] on mirror = 19/49 tol 1e-12
ray n4 1 0 -1  6 2 3
expect n4.root[1] on mirror = 3/49 tol 1e-12
# The book's mirror point p0_1 = [1.02 1.673 -2.49] lies as far behind the
# plane as p1 is in front: along +N it meets the plane at s = 4/49 too (up
# to the book's three decimals: |dq o N| / 49 <= 11 * 5e-4 / 49 = 1.1e-4).
ray m1 1.02 1.673 -2.49  6 2 3
expect m1.root[1] on mirror = 4/49 tol 1.2e-4
