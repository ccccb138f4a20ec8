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

# Random probe rays (seeded, from a sphere of radius 10 around [0 1 0]
# towards points near the surface) for the POV-Ray comparison.  POV-Ray's
# parametric answers are held to the error bound its algorithm gives
# (docs/validate.md); a first hit it skipped would be reported with the
# certified root (see example-1.8-pov-accuracy-7.rl for one).
probes {
  -3.390542 8.668007 -5.450312  4.388774 -7.562077 4.083427
  -0.905755 2.139908 9.893443  -0.564712 -1.253339 -9.558172
  5.046445 -7.432352 -1.851709  -4.330490 8.183413 0.488694
  6.180172 -3.679066 -6.317580  -3.529611 5.216236 2.107983
  -1.032763 7.935738 -7.129442  -1.700413 -5.932760 6.201512
  6.441452 6.137723 5.666702  -7.540306 -4.388423 -3.256005
  1.598441 9.024710 5.748827  -3.574508 -7.036812 -9.601638
  -7.195264 -4.319736 -4.464145  7.296282 6.312810 1.598155
  2.565578 10.034107 3.435508  -1.423049 -9.601265 -4.023682
  -2.955628 -8.022813 -3.138967  -0.675525 9.956866 6.666320
  -1.991651 9.449345 -4.964060  -1.374639 -7.932340 0.547559
  -6.453640 6.876452 4.880352  9.647481 -4.669576 -7.640910
  5.186013 9.548184 -0.183888  -2.208471 -7.945105 -0.269735
  -4.574278 -5.088386 -6.481321  2.973831 6.529742 4.814831
  0.944290 -5.717573 -7.347280  -1.578264 7.150823 5.269384
  4.247218 -7.579341 -2.890683  -3.299416 8.256351 2.210511
  7.921629 6.284875 3.052523  -9.453384 -4.291569 2.167957
  9.031859 0.351034 -4.243155  -7.515695 0.583656 3.926968
  -1.636527 9.486777 5.029552  4.678597 -7.515632 -5.755587
  -6.565449 -4.657421 4.988833  5.166056 6.352734 -6.649711
  1.276061 -8.194263 -3.719837  -1.049688 8.146406 2.563002
  -2.436908 9.398227 -4.850903  4.603946 -7.690319 3.623889
  0.995253 -6.858131 -6.104036  1.752835 8.871722 5.182890
  1.731109 -8.437012 2.818876  3.809300 9.861207 -5.387244
  8.315661 0.187856 -5.494561  -11.172746 1.729639 8.991483
  8.454373 -2.921168 -3.626018  -8.764579 3.398500 4.980685
  -7.371132 -4.523444 -3.893325  7.738778 5.499509 2.259747
  -1.083667 9.502699 -5.150706  3.324148 -7.711227 4.972564
  5.255507 6.928874 6.101483  -4.291448 -5.486859 -8.443520
  -6.927452 -6.206261 -0.283216  7.893171 8.025097 -2.892819
  -1.257865 10.716057 -2.003998  -3.872094 -9.168377 -0.156513
  0.189616 -8.762662 2.157422  -1.478993 9.893268 -0.691147
  6.683432 7.348119 3.877257  -9.599711 -5.192224 -7.092292
  -2.403531 7.042506 7.596786  1.479351 -6.222833 -6.586522
  7.861301 -0.063065 -6.088500  -5.920904 1.064405 6.034250
  -2.088798 -8.630537 1.699909  1.734734 9.133721 -0.683207
  3.462140 -7.707098 -3.492855  -3.508392 7.933361 2.619863
  0.605189 8.145266 6.969858  0.480735 -7.812903 -7.693072
  1.944171 9.555037 -4.799118  -3.515096 -7.523278 9.643994
  -3.372250 5.275709 -8.387267  2.072676 -4.021205 7.670719
  7.546156 7.137846 -2.319996  -8.394011 -6.516633 1.297391
  -4.847562 9.679870 1.077495  2.233807 -7.844762 1.799248
}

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
