# POV-Ray as a witness that is not always right (SPEC errata 1): the
# as-printed Example 1.8 surface (see example-1.8-as-printed.rl) rendered
# by POV-Ray's parametric object at accuracy 1e-8.  At this setting POV-Ray
# returns a point that solves nothing (t = 2.125 with POV-Ray 3.7.0.10).
# compare proves it with the certified root of the interval method and
# reports a POV-Ray defect (WARN), not a solver failure.

material clay { color 0.7 0.5 0.4 }

object surface {
  parametric
  x = (1 + u - sin(u)) * cos(v)
  y = 1 - cos(u)
  z = -(u - sin(u)) * sin(v)
  u 0.1*pi 1.4*pi
  v 0 1.5*pi period 2*pi
  material clay
  accuracy 1e-8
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
