# Example 1.9 (SPEC section 6): a ray from the air meets a glass ellipsoid;
# where, with which normal, and where it is reflected and refracted.
material glass {
  color 0.9 0.95 1
  ior 1.52
}

object ellipsoid {
  ellipsoid
  center 0 -1 -1
  radii 1 2 3
  material glass
}

ray book 6 0 0  -4 0 1

# The book's numbers, at the book's precision (the tolerance is half a unit
# of the last printed digit).
expect book.a = 580 tol 0
expect book.b = -860 tol 0
expect book.c = 1273 tol 0
expect book.d = 1260 tol 0
expect book.t1 = 1.422 tol 5e-4
expect book.t2 = 1.544 tol 5e-4
expect book.hit = 0.314 0 1.422 tol 5e-4
expect book.normal = 22.59 18 19.37 tol 5e-3
expect book.nlen = 34.78 tol 5e-3
expect book.unit_normal = 0.65 0.518 0.557 tol 5e-3
expect book.vdotn = -2.041 tol 5e-4
expect book.vcrossn = 3.582 tol 5e-4
expect book.disc = 11.445 tol 5e-4
expect book.reflect = -1.348 2.113 3.274 tol 5e-4
expect book.refract = -2.603 -0.695 -0.315 tol 5e-4
expect book.tir = 0 tol 0
# The acceptance value, to 15 digits.
expect book.t = 1.42155779534724 tol 1e-14 rel
