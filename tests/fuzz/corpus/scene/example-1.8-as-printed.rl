# Example 1.8 with the z component as the book prints it,
#   z = -(tau - sin tau) sin theta
# (SPEC errata 1).  The book's numbers belong to the corrected surface
# (example-1.8.rl); with the printed formula the ray meets the bounded
# surface three times.  This scene shows the harness catching the slip:
# the book's hit t = 1.744 is an expected failure here.
material clay { color 0.7 0.5 0.4 }

object surface {
  parametric
  x = (1 + u - sin(u)) * cos(v)
  y = 1 - cos(u)
  z = -(u - sin(u)) * sin(v)
  u 0.1*pi 1.4*pi
  v 0 1.5*pi period 2*pi
  material clay
}

light sun { point 10 20 -10 }
camera { position 8 6 -12  look_at 0 1 0  fov 45  size 320 240 }

ray book -8 0 8  4 0.5 -4

# The three hits of the bounded printed surface (recomputed: SPEC errata 1).
expect book.nhits = 3 tol 0
expect book.t = 1.878766 tol 5e-7
expect book.hit = -0.4849 0.9394 0.4849 tol 5e-5
expect book.u = 0.4807*pi tol 5e-5*pi
expect book.v = 1.3961*pi tol 5e-5*pi
expect book.t[2] = 2.151028 tol 5e-7
expect book.t[3] = 2.974067 tol 5e-7
# The book's answer does not lie on the printed surface.
expect book.t = 1.744 tol 5e-4 xfail "the book's t = 1.744 solves the corrected surface (1 + tau - sin tau in z), not the printed one"
expect book.hit = -1.026 0.872 1.026 tol 5e-4 xfail "the book's q' belongs to the corrected surface"
