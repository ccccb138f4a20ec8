# Example 1.8 (SPEC section 6, errata 1 and 2): a ray against a parametric
# surface of revolution about y.  The book prints the z component as
# -(tau - sin tau) sin theta, but every solution it lists satisfies
# -(1 + tau - sin tau) sin theta: this scene carries the corrected surface
# (example-1.8-as-printed carries the printed one).  u is the book's tau,
# v its theta.
material clay { color 0.7 0.5 0.4 }

object surface {
  parametric
  x = (1 + u - sin(u)) * cos(v)
  y = 1 - cos(u)
  z = -(1 + u - sin(u)) * sin(v)
  u 0.1*pi 1.4*pi
  v 0 1.5*pi period 2*pi
  material clay
}

light sun { point 10 20 -10 }
camera { position 8 6 -12  look_at 0 1 0  fov 45  size 320 240 }

ray book -8 0 8  4 0.5 -4

# The bounded hit: t = 1.744, q' = [-1.026 0.872 1.026].
expect book.t = 1.744 tol 5e-4
expect book.hit = -1.026 0.872 1.026 tol 5e-4
expect book.u = 0.459*pi tol 5e-4*pi
expect book.v = 1.25*pi tol 5e-4*pi
# The book's Newton from t0 = 0 and the nine starts tau0 in {0.1, 0.75,
# 1.4} pi x theta0 in {0, 0.75, 1.5} pi (a 3 x 3 grid, ends included) finds
# six points on the line; sorted by t: 0.732 (tau 1.719 pi: above the
# domain), 1.744, 1.917 and 2.07 (negative tau), 2.307, 3.061.
expect book.nroots method newton starts 3 3 eps 1e-6 = 6 tol 0
expect book.root[1] method newton starts 3 3 eps 1e-6 = 0.732 tol 5e-4
expect book.root_u[1] method newton starts 3 3 eps 1e-6 = 1.719*pi tol 5e-4*pi
expect book.root[2] method newton starts 3 3 eps 1e-6 = 1.744 tol 5e-4
expect book.root[3] method newton starts 3 3 eps 1e-6 = 1.917 tol 5e-4
expect book.root_u[3] method newton starts 3 3 eps 1e-6 = -0.487*pi tol 5e-4*pi
expect book.root[4] method newton starts 3 3 eps 1e-6 = 2.07 tol 5e-3
expect book.root_u[4] method newton starts 3 3 eps 1e-6 = -0.511*pi tol 5e-4*pi
expect book.root[5] method newton starts 3 3 eps 1e-6 = 2.307 tol 5e-4
expect book.root_u[5] method newton starts 3 3 eps 1e-6 = 0.549*pi tol 5e-4*pi
expect book.root[6] method newton starts 3 3 eps 1e-6 = 3.061 tol 5e-4
expect book.root_u[6] method newton starts 3 3 eps 1e-6 = 1.322*pi tol 5e-4*pi
# One start stalls at J = 3.827 (a local minimum) and is discarded.
expect book.rejected method newton starts 3 3 eps 1e-6 = 1 tol 0
# The same hit from the book's method.
expect book.t method newton starts 3 3 eps 1e-6 = 1.744 tol 5e-4
