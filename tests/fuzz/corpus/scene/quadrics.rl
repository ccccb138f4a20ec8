# Several closed-form kinds in one scene, for the POV-Ray comparison: a
# sphere, a bounded cylinder, cone and paraboloid, a ground plane and a
# polygon.  Each expect entry is recomputed by hand in its comment.
material red { color 0.8 0.2 0.2 }
material green { color 0.2 0.7 0.3 }
material blue { color 0.2 0.3 0.8 }
material gold { color 0.8 0.7 0.2 }
material grey { color 0.6 0.6 0.6 }
material mirror { mirror }

object ball {
  sphere center 0 1 0 radius 1
  material red
}
object pipe {
  cylinder center 3 0 0 axis 0 1 0 radius 0.5
  box 2 0 -1  4 2 1
  material green
}
object funnel {
  cone apex -3 2 0 axis 0 1 0 angle 30
  box -5 0 -2  -1 2 2
  material blue
}
object bowl {
  paraboloid apex 0 0 4 axis 0 1 0 coef 2
  box -2 0 2  2 1.5 6
  material gold
}
object ground {
  plane point 0 0 0 normal 0 1 0
  box -8 -1 -8  8 1 8
  material grey
}
object panel {
  polygon
  vertex -2 0 7
  vertex 2 0 7
  vertex 2 2.5 7
  vertex 0 3.2 7
  vertex -2 2.5 7
  material mirror
}

light lamp { point 6 10 -8 }
camera { position 0 6 -12  look_at 0 1 1  fov 50  size 320 240 }

# Straight down onto the ball's top: t = 10 - 2 = 8, normal +y.
ray down 0 10 0  0 -1 0
expect down.t = 8 tol 1e-14
expect down.unit_normal = 0 1 0 tol 1e-15
# Along the cylinder's axis: a = 0 (the linear case), no root on the pipe.
ray axis 3 5 0  0 -1 0
expect axis.a on pipe = 0 tol 0
expect axis.nroots on pipe = 0 tol 0
# ... so it lands on the ground inside the pipe: t = 5.
expect axis.t = 5 tol 1e-14
# Tangent to the ball at [1 1 0]: d = 0, one double root, a hit at t = 5.
ray graze 1 1 -5  0 0 1
expect graze.d on ball = 0 tol 0
expect graze.t on ball = 5 tol 1e-7
# Horizontal through the cone's apex height 1 below the apex: radius
# tan(30 deg) = 0.57735; entering at x = -3 - 0.57735 from the left, t = 10 - 3 - 0.57735.
ray cone -10 1 0  1 0 0
expect cone.t = 6.42264973081037 tol 1e-12
# Into the bowl's side: x^2 + (z-4)^2 = 2 y at y = 1: |x| = sqrt(2) at z = 4.
ray bowl -5 1 4  1 0 0
expect bowl.t = 3.5857864376269 tol 1e-12
# The mirror polygon behind the scene, through its upper (non-rectangular)
# part, passing over the ball and the bowl.
ray panel 0.5 3 -8  0 0 1
expect panel.t = 15 tol 1e-14
ray above 1.9 3.2 -8  0 0 1
expect above.miss on panel = 1 tol 0

probes {
  0 10 0  0 -1 0
  0.3 10 0.2  0 -1 0
  1 1 -5  0 0 1
  0.999 1 -5  0 0 1
  1.001 1 -5  0 0 1
  3 5 0  0 -1 0
  3.4 5 0.1  0 -1 0
  -10 1 0  1 0 0
  -10 1.5 0.3  1 0 0
  -5 1 4  1 0 0
  -5 1.2 4.5  1 0 0
  0 6 -12  0 -0.5 1
  0 6 -12  0.25 -0.4 1
  0 6 -12  -0.25 -0.4 1
  0 6 -12  0.1 -0.3 1
  0.5 3 -8  0 0 1
  1.9 3.2 -8  0 0 1
  -1.5 2.6 -8  0 0 1
  0 6 -12  0 0.2 1
  0 6 -12  0.6 -0.2 1
  10 0.5 0  -1 0 0
  6 8 -6  -0.5 -1 0.6
  -6 8 6  0.6 -1 -0.5
  0 0.5 10  0 0 -1
}
