# Example 1.7 (SPEC section 6): a ray against the explicit surface
#   y = exp(-a (x^2 + z^2)) cos(wx x) cos(wz z)
# bounded by |x|, |z| <= 12 (the region of the book's figure).
const a = 0.02
const wx = 1
const wz = 0.5

material matte { color 0.8 0.7 0.5 }

object surface {
  explicit y = exp(-a*(x^2 + z^2)) * cos(wx*x) * cos(wz*z)
  box -12 -1.5 -12  12 1.5 12
  material matte
}

light sun { point 20 30 -20 }
camera { position 20 14 -24  look_at 0 0 0  fov 45  size 320 240 }

ray book 10 1 0  -2 -0.1 -0.2

# The five roots of h(t) = 1 - 0.1 t - f(10 - 2t, -0.2t) on the book's ray
# (the guaranteed interval method finds them all).  The book prints them cut
# to four decimals (4.5531 for 4.553155...), so the tolerance of a truncated
# value is one unit of its last digit.
expect book.nroots = 5 tol 0
expect book.root[1] = 4.5531 tol 1e-4
expect book.root[2] = 5.4930 tol 1e-4
expect book.root[3] = 7.6782 tol 1e-4
expect book.root[4] = 8.5783 tol 1e-4
expect book.root[5] = 10.250 tol 1e-3
# Marching with dt = 0.1, eps = 1e-6 and the step test: 45 steps reach
# t = 4.5, 4 proportional divisions give t = 4.553155, |h| = 5.2e-9.
expect book.steps method march dt 0.1 eps 1e-6 stop delta = 45 tol 0
expect book.divisions method march dt 0.1 eps 1e-6 stop delta = 4 tol 0
expect book.t method march dt 0.1 eps 1e-6 stop delta = 4.553155 tol 5e-7
expect book.residual method march dt 0.1 eps 1e-6 stop delta = 5.2e-9 tol 5e-11
expect book.hit method march dt 0.1 eps 1e-6 stop delta = 0.8936 0.5447 -0.9106 tol 1e-4
# Halving the same bracket to the same tolerance: 14 iterations.
expect book.divisions method bisect dt 0.1 eps 1e-6 = 14 tol 0
# Too large a step skips the first two roots: dt = 1.1 returns the third.
expect book.t method march dt 1.1 eps 1e-6 stop delta = 7.678274 tol 5e-7
expect book.hit method march dt 1.1 eps 1e-6 stop delta = -5.3565 0.2322 -1.5357 tol 1e-4
# The book prints beside t3 the point of the second root (t = 5.4930), not
# q + 7.678274 V: kept here to show the slip is caught.
expect book.hit method march dt 1.1 eps 1e-6 stop delta = -0.9861 0.4507 -1.0986 tol 1e-4 xfail "the book's point for t3 is the second root's point; q + t3 V = [-5.3565 0.2322 -1.5357]"
# SPEC errata 3: the root found is not monotonic in dt.
expect book.t method march dt 1.14 eps 1e-6 stop delta = 4.5531 tol 1e-4
expect book.t method march dt 1.38 eps 1e-6 stop delta = 7.6782 tol 1e-4
expect book.t method march dt 1.43 eps 1e-6 stop delta = 10.250 tol 1e-3
expect book.t method march dt 1.52 eps 1e-6 stop delta = 4.5531 tol 1e-4
expect book.t method march dt 1.84 eps 1e-6 stop delta = 10.250 tol 1e-3
expect book.t method march dt 1.92 eps 1e-6 stop delta = 7.6782 tol 1e-4
# The default method's first hit is the first root.
expect book.t = 4.553155 tol 5e-7
# The first root to 15 digits (issue 13), computed outside raylab: mpmath
# at 50 digits, 200 plain bisections of h on the book's bracket [4.5, 4.6]
# (h(4.5) > 0 > h(4.6)); t1 = 4.5531554277578146112..., q' = q + t1 V.
expect book.t = 4.55315542775781461 tol 1e-14
expect book.root[1] = 4.55315542775781461 tol 1e-14
expect book.hit = 0.89368914448437078 0.54468445722421854 -0.91063108555156292 tol 1e-14

# A probe that starts just above the surface's peak f(0, 0) = 1 and meets
# it about 0.01 along, within the first 1 % of its path through the box: a
# search that started late, or skipped the start of the box, misses it
# (POV-Ray does not).
ray near 0 1.01 0  0.3 -1 0.2
