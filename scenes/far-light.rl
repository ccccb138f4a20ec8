# A far light with a shadow pass (issue 13: no bundled scene had one).  A
# sphere and a tilted box-like block over a ground polygon, lit by a far
# light from the direction L = [1 2 0.5] (its rays travel along -L; povgen
# writes a POV-Ray `parallel` light from well outside the scene).  The
# ground is also bounded by two half-spaces (x <= 3.5, -x <= 3.5), so the
# half-space bound is written to and read back from POV-Ray's SDL too.
#
# Shadow of the sphere's centre by hand (SPEC 5.1, plane {p0, N}):
# V_q = -L, t_q = ((p0 - q) o N) / (V_q o N) = (0 - 1.2) / -2 = 0.6, so the
# centre [0 1.2 0] falls at [0 1.2 0] + 0.6 [-1 -2 -0.5] = [-0.6 0 -0.3].
material chalk { color 0.9 0.9 0.9 }
material clay { color 0.7 0.4 0.3 }

object ground {
  plane point 0 0 0 normal 0 1 0
  box -4 -1 -4  4 1 4
  halfspace 1 0 0 3.5
  halfspace -1 0 0 3.5
  material chalk
}
object ball { sphere center 0 1.2 0 radius 0.8  material clay }
object post {
  cylinder center 1.8 0 1.2 axis 0 1 0 radius 0.3
  box 1.4 0 0.8  2.2 1.6 1.6
  material clay
}

light sun { far 1 2 0.5 }
camera { position 2 7 -8  look_at 0 0.3 0  fov 45  size 160 120 }

# the shadow ray of the sphere's centre, along -L: meets the ground at t = 0.6
ray centre 0 1.2 0  -1 -2 -0.5
expect centre.t on ground = 0.6 tol 1e-14
expect centre.hit on ground = -0.6 0 -0.3 tol 1e-14
# from that ground point back towards the light: the sphere is entered at
# t = 0.6 - 0.8 / |L| = 0.6 - 0.8 / sqrt(5.25) (mpmath, 30 digits)
ray back -0.6 0 -0.3  1 2 0.5
expect back.t on ball = 0.25085137562241219 tol 1e-14
