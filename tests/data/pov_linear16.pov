// Fixture tests/data/pov_linear16.png (read by tests/test_image.c): does
// POV-Ray's 16-bit PNG output hold linear values?
// Top half (rows 0-7): emissive rgb <0.25, 0.5, 0.75>.
// Bottom half (rows 8-15): emissive grey ramp, column i = (i + 0.5) / 16.
// Rendered from tests/data with POV-Ray 3.7.0.10:
//   povray +Ipov_linear16.pov +Opov_linear16.png +FN16 File_Gamma=1.0 \
//          Dither=off -D -A +W16 +H16 -GA
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { orthographic location <0, 0, -1> direction z right x up y }
#declare Glow = finish { emission 1 diffuse 0 ambient 0 }
box { <-1, 0, 0>, <1, 1, 1>
  pigment { rgb <0.25, 0.5, 0.75> } finish { Glow } }
box { <-1, -1, 0>, <1, 0, 1>
  pigment { gradient x color_map { [0 rgb 0] [1 rgb 1] } translate -0.5*x }
  finish { Glow } }
