# Probes across both periodic seams of a parametric surface (issue 13: no
# bundled scene had any).  A torus about the y axis as p(u, v) =
# [(R + r cos u) cos v, r sin u, -(R + r cos u) sin v], R = 1.5, r = 0.5,
# u and v in [0, 2 pi], both periodic: the seam u = 0 (= 2 pi) runs round
# the outer equator, the seam v = 0 (= 2 pi) round the tube at x > 0,
# z = 0.  Each probe is aimed, a little tilted, along the normal at
# p(u, v) for u or v = -1e-3, 0, 1e-3 (u = 0.2, 0.9, 1.6 pi across the v
# seam; v = 0.3, 1.1 pi across the u seam; two points across both); the
# rays start 5 units out (python: p, its partials by central differences,
# the unit normal; the numbers below are those rays to 6 decimals).  The
# periodic wrap (book 1.139) must keep every one a hit.
#
# What it found: POV-Ray's parametric (accuracy 1e-4, written below) misses
# the point where both seams meet: on the ray `seam` it skips x = 2 (u = 0,
# v = 0, a corner of its (u, v) rectangle) and returns the inner equator
# x = 1 (WARN, proven by the closed form x = R + r).  At finer accuracy it
# goes wrong more often on this 2 pi x 2 pi domain (1e-5: 3 of 19 probes,
# 1e-6: 7, points on no solution among them), as docs/povgen.md defect 3
# would predict for a domain this large; the solver agrees with the closed
# forms on all of them.
material clay { color 0.6 0.6 0.7 }

object ring {
  parametric
  x = (1.5 + 0.5*cos(u)) * cos(v)
  y = 0.5*sin(u)
  z = -(1.5 + 0.5*cos(u)) * sin(v)
  u 0 2*pi period 2*pi
  v 0 2*pi period 2*pi
  accuracy 1e-4
  material clay
}

light sun { point 5 10 -5 }
camera { position 3 4 -5  look_at 0 0 0  fov 45  size 160 120 }

# the outer equator from outside, along -x: the seam point u = 0, v = 0
ray seam 4 0 0  -1 0 0
expect seam.t = 2 tol 1e-9
expect seam.hit = 2 0 0 tol 1e-9

probes {
  -2.151731 -2.623262 0.190794  0.811248 0.583431 -0.038540
  -2.151965 -2.623431 0.186973  0.811295 0.583465 -0.037014
  -2.151849 -2.623347 0.188884  0.811272 0.583448 -0.037777
  5.700355 -1.604765 0.201614  -0.935177 0.351855 -0.040528
  5.699972 -1.604621 0.213516  -0.935100 0.351826 -0.042498
  5.700167 -1.604693 0.207565  -0.935139 0.351840 -0.041513
  -0.159854 4.179211 0.202055  0.362872 -0.930948 -0.040742
  -0.159900 4.179328 0.202246  0.362882 -0.930971 -0.040118
  -0.159877 4.179269 0.202150  0.362877 -0.930960 -0.040430
  -1.826231 -0.145405 2.377952  0.600360 0.029181 -0.799197
  -1.826391 -0.136999 2.378164  0.600392 0.027300 -0.799240
  -1.826312 -0.141202 2.378059  0.600377 0.028240 -0.799219
  2.886316 -0.164241 -0.811586  -0.957686 0.032948 0.285924
  2.886640 -0.154623 -0.811683  -0.957751 0.030825 0.285943
  2.886480 -0.159433 -0.811635  -0.957719 0.031887 0.285934
  -2.994383 -0.146953 0.187506  0.998876 0.029491 -0.037101
  -2.994292 -0.138438 0.193015  0.998858 0.027588 -0.039003
}
