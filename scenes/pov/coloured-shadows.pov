// Tests shadows from several coloured lights: a red and a green point light and a blue parallel light
// (point_at) over white objects on a white floor. Where one light is blocked the floor takes the sum of the
// other two (cyan, magenta, yellow shadows); where all three are blocked only ambient remains.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.1, 0.1, 0.1> }

camera {
  perspective
  location <0, 5.5, -8>
  look_at <0, 0.6, 0>
  right x*4/3
  up y
  angle 48
}

light_source { <-5, 6, -2> color rgb <0.6, 0, 0> }
light_source { <0, 7, 4> color rgb <0, 0.6, 0> }
light_source { <30, 40, -15> color rgb <0, 0, 0.6> parallel point_at <0, 0, 0> }

#declare Matte = finish { ambient 0.08 diffuse 0.8 };
#declare WhitePaint = texture { pigment { color rgb 0.9 } finish { Matte } };

plane { y, 0 texture { WhitePaint } }

sphere { <-1.2, 0.9, 0.3>, 0.9 texture { WhitePaint } }
box { <-0.5, 0, -0.5>, <0.5, 1.6, 0.5> rotate 30*y translate <1.6, 0, 0.8> texture { WhitePaint } }
sphere { <0.9, 0.35, -1.6>, 0.35 texture { WhitePaint } }
