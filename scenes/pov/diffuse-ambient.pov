// Tests the ambient and diffuse terms alone: no highlights, no reflection, no transparency.
// Back row: ambient 0, 0.15, 0.3, 0.6, 1.0 at diffuse 0.6. Front row: diffuse 0.2, 0.4, 0.6, 0.8, 1.0 at
// ambient 0 (their shadowed sides are black). A tinted ambient_light multiplies every ambient term; the
// floor's shadows show ambient * ambient_light * pigment only.
#version 3.7;

global_settings { assumed_gamma 1.0 ambient_light rgb <0.9, 0.95, 1.0> }

background { color rgb <0.12, 0.14, 0.2> }

camera {
  perspective
  location <0, 3.2, -9>
  look_at <0, 0.9, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <-6, 9, -7> color rgb 0.9 }

#declare Warm = color rgb <1.0, 0.6, 0.3>;
#declare Cool = color rgb <0.35, 0.6, 1.0>;
#declare R = 0.55;

plane { y, 0 texture { pigment { color rgb 0.8 } finish { ambient 0.15 diffuse 0.7 } } }

sphere { <-3.6, R + 0.1, 1.5>, R + 0.1 texture { pigment { color Warm } finish { ambient 0.0  diffuse 0.6 } } }
sphere { <-1.8, R + 0.1, 1.5>, R + 0.1 texture { pigment { color Warm } finish { ambient 0.15 diffuse 0.6 } } }
sphere { < 0.0, R + 0.1, 1.5>, R + 0.1 texture { pigment { color Warm } finish { ambient 0.3  diffuse 0.6 } } }
sphere { < 1.8, R + 0.1, 1.5>, R + 0.1 texture { pigment { color Warm } finish { ambient 0.6  diffuse 0.6 } } }
sphere { < 3.6, R + 0.1, 1.5>, R + 0.1 texture { pigment { color Warm } finish { ambient 1.0  diffuse 0.6 } } }

sphere { <-3.0, R, -1.5>, R texture { pigment { color Cool } finish { ambient 0 diffuse 0.2 } } }
sphere { <-1.5, R, -1.5>, R texture { pigment { color Cool } finish { ambient 0 diffuse 0.4 } } }
sphere { < 0.0, R, -1.5>, R texture { pigment { color Cool } finish { ambient 0 diffuse 0.6 } } }
sphere { < 1.5, R, -1.5>, R texture { pigment { color Cool } finish { ambient 0 diffuse 0.8 } } }
sphere { < 3.0, R, -1.5>, R texture { pigment { color Cool } finish { ambient 0 diffuse 1.0 } } }
