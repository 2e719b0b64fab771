// Tests interior absorption (fade_distance / fade_power / fade_color). Exponential (Beer-Lambert) fade,
// fade_power 1001: three red glass spheres of radius 0.45, 0.75, 1.05 (same fade_distance 0.8), so the
// colour deepens with the path length; and a green slab with ior 1.0 (no bending), so the tint depends only
// on its 0.4 thickness. For contrast a blue sphere uses the non-exponential fade, fade_power 2.
// The slab floats 0.05 above the floor: coincident faces would make the order of hits a rounding tie.
#version 3.7;

global_settings { assumed_gamma 1.0 max_trace_level 10 }

background { color rgb <0.6, 0.65, 0.7> }

camera {
  perspective
  location <0, 2.5, -8.5>
  look_at <0, 0.9, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <-4, 9, -6> color rgb 0.9 }

#declare Glass = finish { ambient 0 diffuse 0 phong 0.5 phong_size 150 reflection { 0.0, 1.0 fresnel on } conserve_energy };

box { <-6.3, -0.2, -5.3>, <6.3, 0, 3.3> texture { pigment { checker color rgb 0.9 color rgb 0.45 translate <0, 0.5, 0> } finish { ambient 0.15 diffuse 0.7 } } }

sphere { <-3.4, 0.45, 0.3>, 0.45 texture { pigment { color rgbf <1, 1, 1, 1> } finish { Glass } } interior { ior 1.5 fade_distance 0.8 fade_power 1001 fade_color <0.9, 0.25, 0.15> } }
sphere { <-2.1, 0.75, 0.5>, 0.75 texture { pigment { color rgbf <1, 1, 1, 1> } finish { Glass } } interior { ior 1.5 fade_distance 0.8 fade_power 1001 fade_color <0.9, 0.25, 0.15> } }
sphere { < 0.3, 1.05, 0.8>, 1.05 texture { pigment { color rgbf <1, 1, 1, 1> } finish { Glass } } interior { ior 1.5 fade_distance 0.8 fade_power 1001 fade_color <0.9, 0.25, 0.15> } }
sphere { < 2.7, 0.8, 0.0>, 0.8 texture { pigment { color rgbf <1, 1, 1, 1> } finish { Glass } } interior { ior 1.5 fade_distance 0.6 fade_power 2 fade_color <0.1, 0.2, 0.7> } }
box { <-0.6, 0, -0.2>, <0.6, 1.4, 0.2> rotate -15*y translate <-1.0, 0.05, -2.2> texture { pigment { color rgbf <1, 1, 1, 1> } finish { ambient 0 diffuse 0 } } interior { ior 1.0 fade_distance 0.3 fade_power 1001 fade_color <0.3, 0.9, 0.4> } }
