// Tests light_source fade_distance / fade_power (attenuation 2 / (1 + (d/fade_distance)^fade_power)).
// Left: a warm light with fade_distance 1.5, fade_power 1 (linear falloff); right: a cool light with
// fade_distance 1.5, fade_power 2 (quadratic). Both hang 1.3 above a white floor in front of a white wall,
// with a row of spheres between them, so the two falloff rates show side by side and where they overlap.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.05, 0.05, 0.08> }

camera {
  perspective
  location <0, 3.5, -8.5>
  look_at <0, 0.8, 0.5>
  right x*4/3
  up y
  angle 55
}

light_source { <-3.2, 1.3, 0> color rgb <1.0, 0.8, 0.55> fade_distance 1.5 fade_power 1 }
light_source { < 3.2, 1.3, 0> color rgb <0.55, 0.8, 1.0> fade_distance 1.5 fade_power 2 }

#declare Matte = texture { pigment { color rgb 0.85 } finish { ambient 0.02 diffuse 0.75 } };

plane { y, 0 texture { Matte } }
box { <-8, 0, 3>, <8, 5, 3.5> texture { Matte } }

sphere { <-4.0, 0.4, -0.8>, 0.4 texture { Matte } }
sphere { <-1.5, 0.4, -0.8>, 0.4 texture { Matte } }
sphere { < 0.0, 0.4, -0.8>, 0.4 texture { Matte } }
sphere { < 1.5, 0.4, -0.8>, 0.4 texture { Matte } }
sphere { < 4.0, 0.4, -0.8>, 0.4 texture { Matte } }
sphere { < 0.0, 0.6, 1.5>, 0.6 texture { pigment { color rgb 0.85 } finish { ambient 0.02 diffuse 0.75 phong 0.6 phong_size 30 } } }
