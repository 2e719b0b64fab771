// Tests shadowless lights mixed with a normal one. A white key light (upper left) casts shadows and
// highlights; an orange shadowless point light (low right) and a blue shadowless parallel light (from
// above) add diffuse light everywhere, including inside the key light's shadows, and no highlights
// (POV-Ray computes neither shadows nor phong/specular for shadowless lights).
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.1, 0.12, 0.15> }

camera {
  perspective
  location <0, 3.5, -8>
  look_at <0, 0.8, 0>
  right x*4/3
  up y
  angle 48
}

light_source { <-6, 8, -5> color rgb 0.8 }
light_source { <6, 1.5, -4> color rgb <0.5, 0.3, 0.1> shadowless }
light_source { <0, 20, 0> color rgb <0.05, 0.1, 0.25> shadowless parallel point_at <0.5, 0, 0.5> }

#declare Shiny = finish { ambient 0.05 diffuse 0.7 phong 0.6 phong_size 60 specular 0.3 roughness 0.01 };

plane { y, 0 texture { pigment { color rgb 0.75 } finish { ambient 0.05 diffuse 0.7 } } }

sphere { <-1.8, 1.0, 0.5>, 1.0 texture { pigment { color rgb <0.9, 0.9, 0.9> } finish { Shiny } } }
sphere { < 1.0, 0.6, -0.8>, 0.6 texture { pigment { color rgb <0.3, 0.8, 0.4> } finish { Shiny } } }
box { <-0.6, 0, -0.6>, <0.6, 1.8, 0.6> rotate -25*y translate <2.4, 0, 1.6> texture { pigment { color rgb <0.8, 0.4, 0.4> } finish { Shiny } } }
