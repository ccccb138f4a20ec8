# Example 1.13 (SPEC section 5.3): a pyramid inside an amber ellipsoid
# (semi-axes 2 3 2, centre at the origin, n1 = 1.6), seen from the air
# (n2 = 1) by a near observer at S = [4 4 16].  All four vertices are
# inside: f(p1) = f(p2) = -0.0556, f(p3) = f(p4) = -0.5 for
# f = (x/2)^2 + (y/3)^2 + (z/2)^2 - 1.
#
# The refracted images (1.151-1.153, points without a solution near p1 and
# p4) come with the effects module; the refraction pass already shows what
# the observer sees through the body, and compare predicts it pixel by
# pixel (refracted rays, total internal reflection included).
material amber { color 1 0.75 0.3  ior 1.6 }
material stone { color 0.3 0.3 0.8 }

object body {
  ellipsoid center 0 0 0 radii 2 3 2
  material amber
}
object pyramid {
  polyhedron
  vertex -1 2 -1
  vertex 1 2 1
  vertex -1 0 1
  vertex 1 0 -1
  face 1 2 3
  face 1 2 4
  face 1 3 4
  face 2 3 4
  material stone
}

light lamp { point 10 12 14 }
camera { position 4 4 16  look_at 0 0.5 0  fov 28  size 320 240 }
effect image { kind refraction  object pyramid  on body }

# A probe from the observer towards the pyramid's centre [0 1 0].
ray look 4 4 16  -4 -3 -16
