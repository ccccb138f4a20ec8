# Probes at the parametric domain's edges (issue 13: no bundled scene had
# any).  The surface of Example 1.8 (corrected, see example-1.8.rl), domain
# u in [0.1 pi, 1.4 pi], v in [0, 1.5 pi] (v periodic, 2 pi).  Each probe is
# aimed, a little tilted, along the surface normal at p(u, v) for u or v a
# thousandth inside or outside an edge: u = 0.1 pi +- 1e-3 and
# 1.4 pi -+ 1e-3 at v = 0.3, 0.75, 1.2 pi; v = +-1e-3 and 1.5 pi -+ 1e-3 at
# u = 0.4, 0.8, 1.2 pi; and two corners.  The rays start 6 units out
# (python: p, its partials by central differences, the unit normal; the
# numbers below are those rays to 6 decimals).  A point outside the domain
# must not be a hit on either side, a point inside must be.
#
# What it found: at POV-Ray's accuracy 1e-6 (povgen's default here) two
# probes aimed at u = 0.1 pi + 1e-3 (the first and the corner one) cross
# the surface first at t = 3.898 (u = 0.254 pi, v = 1.29 pi, inside the
# domain: checked by hand from the hit point) and POV-Ray skips that
# crossing, returning the aimed-at point (WARN).  At 1e-5 one remains, at
# 1e-4 none: the depth limit of docs/povgen.md defect 3 again.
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
camera { position 8 6 -12  look_at 0 1 0  fov 45  size 160 120 }

probes {
  -2.987687 0.769656 3.948630  0.596421 -0.120067 -0.793641
  5.615525 6.283448 -7.913028  -0.314046 -0.828913 0.462901
  -2.988140 0.763407 3.949260  0.596487 -0.119129 -0.793733
  5.620168 6.277977 -7.919425  -0.314564 -0.828318 0.463614
  3.215552 0.817921 3.760585  -0.654388 -0.128111 -0.745227
  -7.331295 6.070494 -6.781518  0.473766 -0.793421 0.382137
  3.216177 0.811299 3.761194  -0.654481 -0.127111 -0.745317
  -7.336572 6.064886 -6.786808  0.474337 -0.792803 0.382710
  4.006906 0.866096 -2.887551  -0.803354 -0.136141 0.579731
  -8.238215 5.913701 6.007111  0.517099 -0.767289 -0.379311
  4.007691 0.859103 -2.888122  -0.803471 -0.135078 0.579817
  -8.243990 5.908017 6.011306  0.517709 -0.766659 -0.379753
  -3.722632 3.955952 0.237568  0.838035 -0.544162 -0.039812
  -0.311568 4.209103 -3.544840  0.051710 -0.586353 0.808403
  -3.722942 3.956153 0.230722  0.838087 -0.544195 -0.038236
  -0.319134 4.208788 -3.544406  0.053407 -0.586301 0.808331
  0.748253 7.394704 0.241526  0.362872 -0.930948 -0.040742
  -0.313228 7.560678 1.245576  0.051717 -0.958610 0.279985
  0.748198 7.394845 0.243635  0.362882 -0.930971 -0.040118
  -0.311225 7.560486 1.245632  0.052358 -0.958578 0.279976
  6.980595 7.580009 0.243331  -0.270484 -0.961832 -0.041448
  -0.311420 7.412403 7.480990  0.051010 -0.933898 -0.353883
  6.980552 7.579853 0.257912  -0.270476 -0.961806 -0.042092
  -0.296954 7.412581 7.481058  0.050385 -0.933927 -0.353894
  -4.945842 0.777229 0.234072  0.991839 -0.121329 -0.039180
  -0.309344 5.977693 10.105703  0.050499 -0.777954 -0.626288
}
