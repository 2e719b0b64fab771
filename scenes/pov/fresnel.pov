// Tests angle-dependent reflection on opaque spheres over a finite checker floor. Back row: reflection
// { 0.0, 1.0 fresnel on } with interior ior 1.2, 1.5, 2.0, 3.0 (weak at the centre, strong at grazing
// edges, stronger with ior). Front row, without fresnel: reflection { 0.05, 0.9 } with falloff 1 and 4,
// reflection { 0.5 exponent 0.4 } (the exponent curve brightens dim reflections), and a gold sphere with
// reflection { 0.2, 0.9 metallic 1 } (reflection tinted by the pigment, less so at grazing angles).
#version 3.7;

global_settings { assumed_gamma 1.0 max_trace_level 5 }

background { color rgb <0.35, 0.5, 0.75> }

camera {
  perspective
  location <0, 2.8, -9>
  look_at <0, 0.8, 0>
  right x*4/3
  up y
  angle 50
}

light_source { <-5, 9, -7> color rgb 0.9 }

#declare Dark = color rgb <0.1, 0.1, 0.12>;
#declare Gold = color rgb <1.0, 0.75, 0.3>;
#declare Dull = finish { ambient 0.05 diffuse 0.4 phong 0.4 phong_size 80 };

// A finite floor (its far edge shows the background, and reflections of it stay free of aliasing).
box { <-6.3, -0.2, -5.3>, <6.3, 0, 3.3> texture { pigment { checker color rgb 0.85 color rgb <0.6, 0.15, 0.1> translate <0, 0.5, 0> } finish { ambient 0.1 diffuse 0.7 } } }

sphere { <-3.3, 0.8, 1.5>, 0.8 texture { pigment { color Dark } finish { Dull reflection { 0.0, 1.0 fresnel on } } } interior { ior 1.2 } }
sphere { <-1.1, 0.8, 1.5>, 0.8 texture { pigment { color Dark } finish { Dull reflection { 0.0, 1.0 fresnel on } } } interior { ior 1.5 } }
sphere { < 1.1, 0.8, 1.5>, 0.8 texture { pigment { color Dark } finish { Dull reflection { 0.0, 1.0 fresnel on } } } interior { ior 2.0 } }
sphere { < 3.3, 0.8, 1.5>, 0.8 texture { pigment { color Dark } finish { Dull reflection { 0.0, 1.0 fresnel on } } } interior { ior 3.0 } }

sphere { <-3.0, 0.6, -1.3>, 0.6 texture { pigment { color Dark } finish { Dull reflection { 0.05, 0.9 falloff 1 } } } }
sphere { <-1.0, 0.6, -1.3>, 0.6 texture { pigment { color Dark } finish { Dull reflection { 0.05, 0.9 falloff 4 } } } }
sphere { < 1.0, 0.6, -1.3>, 0.6 texture { pigment { color Dark } finish { Dull reflection { 0.5 exponent 0.4 } } } }
sphere { < 3.0, 0.6, -1.3>, 0.6 texture { pigment { color Gold } finish { ambient 0.02 diffuse 0.1 phong 0.4 phong_size 80 reflection { 0.2, 0.9 metallic 1 } } } }
