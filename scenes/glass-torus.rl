# A glass torus (an implicit quartic) with normal, V o N^ and refraction
# checks: the coverage hole of issue 13 (no bundled implicit surface had
# them).  Torus about the y axis, radii R = 1.5, r = 0.5:
#   f = (x^2 + y^2 + z^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2)
# A pyramid behind the back of the tube is seen through the glass (the
# refraction pass), and the torus shadows it (the shadow pass).
#
# The expected values below were computed independently of raylab, with
# mpmath at 40 digits: on the ray y = 0.2, z = 0 the torus equation is
# (x^2 + 2.04)^2 = 9 x^2, so |x| = (3 + sqrt(0.84)) / 2 (closed form);
# N = grad f = [4 S x - 8 R^2 x, 4 S y, 4 S z - 8 R^2 z] with
# S = x^2 + y^2 + z^2 + R^2 - r^2; N^ = [-sqrt(0.84), 0.4, 0] exactly; and
# R by the book's (1.142) with n = 1/1.5 (air into glass).
material glass { color 0.9 0.95 1  ior 1.5 }
material stone { color 0.8 0.4 0.2 }

object torus {
  implicit (x^2 + y^2 + z^2 + 1.5^2 - 0.5^2)^2 - 4*1.5^2*(x^2 + z^2)
  box -2.1 -0.6 -2.1  2.1 0.6 2.1
  material glass
}
object pyramid {
  polyhedron
  vertex -0.6 -1.2 2.6
  vertex 0.6 -1.2 2.6
  vertex 0 -1.2 3.4
  vertex 0 0.1 2.9
  face 1 2 3
  face 1 2 4
  face 1 3 4
  face 2 3 4
  material stone
}

light lamp { point 3 6 -4 }
camera { position 0 4 -6  look_at 0 -0.3 1  fov 45  size 160 120 }

ray side -4 0.2 0  1 0 0
# down through the hole: misses the torus, meets the pyramid's apex face region
ray hole 0 3 0.2  0 -1 0
# near the top of the tube (tangent at y = 0.5): four crossings close together
ray top -4 0.45 0.3  1 0 0

expect side.t = 2.041742430504416 tol 1e-14
expect side.hit = -1.958257569495584 0.2 0 tol 1e-14
expect side.normal = -10.768636250920512 4.6998181667894016 0 tol 1e-12
expect side.unit_normal = -0.916515138991168 0.4 0 tol 1e-14
expect side.vdotn = -0.916515138991168 tol 1e-14
expect side.refract n1 1 n2 1.5 = 0.65999580711295593 -0.09407432719803165 0 tol 1e-14
expect side.disc n1 1 n2 1.5 = 0.92888888888888889 tol 1e-14
expect hole.miss on torus = 1 tol 0
