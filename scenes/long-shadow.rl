# A long shadow (issue 13): a near point light, a small ball just under it
# and the ground far below, so the shadow is the ball magnified six times
# and moves six times as far as the light does.  A light written 1 % off
# (0.06 units here) moves the shadow's centre by about 0.3 units, several
# pixels; the shadow pass must see that (a scene with short shadows does
# not: its outlines move by less than the one-pixel band).
#
# Shadow of the ball's centre by hand (SPEC 5.1, plane {p0, N}, point
# light L): V = C - L = [0 5 0.5] - [-1 6 0.5] = [1 -1 0], and the ground
# y = 0 is met at t = ((p0 - L) o N) / (V o N) = -6 / -1 = 6, at
# L + 6 V = [5 0 0.5].  The ball (radius 0.25, 1.414 from the light) casts
# a shadow about 6 x 0.25 = 1.5 wide across the ray and 3 long along it.
material chalk { color 0.9 0.9 0.9 }
material clay { color 0.7 0.4 0.3 }

object ground {
  plane point 0 0 0 normal 0 1 0
  box -2 -1 -4  10 1 5
  material chalk
}
object ball { sphere center 0 5 0.5 radius 0.25  material clay }

light lamp { point -1 6 0.5 }
camera { position 4 7 -5  look_at 4.5 0 0.5  fov 50  size 160 120 }

# the light's ray through the ball's centre: it leaves the ball at
# t = 1 + 0.25 / sqrt(2) and meets the ground at t = 6, at [5 0 0.5]
ray centre -1 6 0.5  1 -1 0
expect centre.t on ground = 6 tol 1e-14
expect centre.hit on ground = 5 0 0.5 tol 1e-14
# straight down from above the shadow's centre: the ground at t = 3
ray down 5 3 0.5  0 -1 0
expect down.t on ground = 3 tol 1e-14
