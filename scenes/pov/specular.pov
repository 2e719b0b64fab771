// Tests the Blinn highlight: specular amount and roughness (exponent 1/roughness). Back row: specular 0.7
// with roughness 0.5, 0.1, 0.03, 0.008, 0.002. Front row: roughness 0.02 with specular 0.3, 0.6, 1.0, and
// specular 0.8 with finish metallic 1 (highlight tinted by the copper pigment).
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.1, 0.12, 0.18> }

camera {
  perspective
  location <0, 3.0, -9>
  look_at <0, 0.8, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <5, 8, -8> color rgb 1 }

#declare Body = color rgb <0.45, 0.25, 0.3>;
#declare Copper = color rgb <0.95, 0.5, 0.3>;

plane { y, 0 texture { pigment { color rgb 0.5 } finish { ambient 0.1 diffuse 0.6 } } }

sphere { <-3.6, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.7 roughness 0.5 } } }
sphere { <-1.8, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.7 roughness 0.1 } } }
sphere { < 0.0, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.7 roughness 0.03 } } }
sphere { < 1.8, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.7 roughness 0.008 } } }
sphere { < 3.6, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.7 roughness 0.002 } } }

sphere { <-2.7, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.3 roughness 0.02 } } }
sphere { <-0.9, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 0.6 roughness 0.02 } } }
sphere { < 0.9, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 specular 1.0 roughness 0.02 } } }
sphere { < 2.7, 0.6, -1.5>, 0.6 texture { pigment { color Copper } finish { ambient 0.05 diffuse 0.3 specular 0.8 roughness 0.02 metallic 1 } } }
