# Example 1.11 (SPEC section 5.2): the pyramid of Example 1.10 mirrored in
# the surface of Example 1.7, y = exp(-a (x^2 + z^2)) cos(wx x) cos(wz z),
# bounded by |x|, |z| <= 12, seen by a far observer S = [1 1 1] (the
# isometric view).  With p(x, z) = [x f(x,z) z], N = [-df/dx, 1, -df/dz]
# and M = lambda S the image of q solves
#   p(x, z) - q = lambda (S - 2 (S o N) / (N o N) N),  lambda >= 0,
# three equations in x, z, lambda (1.146b, 1.147), each edge as 21 points.
#
# Two queries of the same images: `book` from the book's 24 starts
# (x in {1,3,4,5,7,10}, z in {1,3,5,7}), `rule` from the start rule of
# solver/effects/curved_starts.c (the partials' interval enclosures over the
# domain).  The rule finds every image the book's starts find, and more
# (tests/test_effect_scenes.c): the book's starts all lie in x, z > 0, one
# quadrant of a surface whose waves mirror the pyramid from all four.
const a = 0.02
const wx = 1
const wz = 0.5

material mirror { mirror }
material stone { color 0.8 0.5 0.3 }

object surface {
  explicit y = exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)
  box -12 -1.5 -12  12 1.5 12
  accuracy 1e-4
  material mirror
}
object pyramid {
  polyhedron
  vertex 3 4 -1
  vertex 2 4 2
  vertex 5 3 2
  vertex 2 2 0
  face 1 2 3
  face 1 2 4
  face 1 3 4
  face 2 3 4
  material stone
}

light lamp { point 20 30 20 }
# The view frames the images (x 1..8.6, z 0.8..7 on the surface), not the
# whole surface: at 160 px a pixel is 0.075 units, so a moved image shows.
camera { far 1 1 1  look_at 4.8 0.1 3.9  width 12  size 160 120 }
# `rule` first: the mirror pass and its comparison show the first mirror
# effect, and the rule's is the more complete prediction.
effect rule { kind mirror  object pyramid  on surface  per_edge 21 }
effect book {
  kind mirror  object pyramid  on surface  per_edge 21
  starts_u 1 3 4 5 7 10
  starts_v 1 3 5 7
}

# A probe from the observer's side down onto the surface under the pyramid.
ray look 13 13 13  -1 -1 -1
