# A glass ellipsoid over a floor, lit from above: backward tracing
# (raylab render) draws its shadow on the floor; forward tracing from the
# light (raylab forward) finds the caustic the body focuses into that
# shadow, which no shadow ray can see (SPEC section 4).
material glass { color 0.95 0.97 1  ior 1.52 }
material floor { color 0.8 0.8 0.75 }

object lens {
  ellipsoid center 0 1.6 0 radii 1.2 0.9 1.2
  material glass
}
object ground {
  plane point 0 0 0 normal 0 1 0
  box -6 -1 -6  6 1 6
  material floor
}

light lamp { point 0.5 9 0.3 }
camera { position 5 5.5 7  look_at 0 0.4 0  fov 45  size 320 240 }

# Straight down through the lens's centre: it enters the top at y = 2.5.
ray down 0 6 0  0 -1 0
expect down.t = 3.5 tol 1e-12
