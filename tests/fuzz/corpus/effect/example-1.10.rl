# Example 1.10 (SPEC section 5.1): the shadow of a pyramid on the plane
# x/1 + y/2 + z/3 = 1 (6x + 3y + 2z - 6 = 0, N = [6 3 2], p0 = [0 0 3]),
# near light L = [4 2 1] (SPEC errata 4: the text cuts its coordinates
# off), far observer S = [1 1 sqrt(7)].
#
# The shadow of a point q is the hit of the ray q + V_q t, V_q = q - L, on
# the plane (1.144): each vertex's shadow ray below reproduces the book's
# t_i and p'_i.  `raylab effect shadow` evaluates the `effect` entry: the
# four p'_i, the segment shadows of Table 1.5 (three segments, three rays
# from p'_i along p'_i - p'_3), once per gamma of the book's series (the
# light moved to gamma L: the shadow shrinks towards the object's size).
material wall { color 0.9 0.9 0.85 }
material stone { color 0.8 0.5 0.3 }

object plane {
  plane intercepts 1 2 3
  box -30 -30 -30  30 30 30
  material wall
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

light lamp { point 4 2 1 }
camera { far 1 1 sqrt(7)  look_at 0 4 0  width 24  size 320 240 }
effect shadow { kind shadow  object pyramid  on plane  light lamp  gamma 1 1.5 100 }

# V_1 = p1 - L = [-1 2 -2], v_1 = -4: t_1 = 5.5, p'_1 = [-2.5 15 -12].
ray p1 3 4 -1  -1 2 -2
expect p1.t on plane = 5.5 tol 5e-4
expect p1.hit on plane = -2.5 15 -12 tol 5e-4
# V_2 = [-2 2 1]: t_2 = 5.5, p'_2 = [-9 15 7.5].
ray p2 2 4 2  -2 2 1
expect p2.t on plane = 5.5 tol 5e-4
expect p2.hit on plane = -9 15 7.5 tol 5e-4
# V_3 = [1 1 1], v_3 = 11: t_3 = -3.364 < -1, p3 is farther from the plane
# than the light: no shadow along V_3 (no root on the ray) ...
ray p3 5 3 2  1 1 1
expect p3.nroots on plane = 0 tol 0
# ... and the imaginary shadow p'_3 = [1.636 -0.364 -1.364] is the hit of
# the reversed ray, at t = 3.364.
ray p3back 5 3 2  -1 -1 -1
expect p3back.t on plane = 3.364 tol 5e-4
expect p3back.hit on plane = 1.636 -0.364 -1.364 tol 5e-4
# V_4 = [-2 0 -1], v_4 = -14: t_4 = 0.857, p'_4 = [0.286 2 -0.857].
ray p4 2 2 0  -2 0 -1
expect p4.t on plane = 0.857 tol 5e-4
expect p4.hit on plane = 0.286 2 -0.857 tol 5e-4
# v_p0 = (p0 - L) o N = -26 < 0 (V o N^ = -26 / |N| = -26/7, |N| = 7): as a ray
# from the light through p0, the plane is met at t = 1.
ray lp0 4 2 1  -4 -2 2
expect lp0.t on plane = 1 tol 1e-12
expect lp0.vdotn on plane = -26/7 tol 1e-12
