// Tests refraction with total internal reflection. A glass cube (ior 1.5) turned on two axes, a square
// glass bar (ior 1.5) lying with an edge towards the camera, and a tilted water slab (ior 1.33), in front
// of a checker wall: inside faces hit beyond the critical angle act as mirrors (mirrored floor and wall
// patches, bright rims), elsewhere the wall shows through refracted. Fresnel reflection with
// conserve_energy; max_trace_level 16.
#version 3.7;

global_settings { assumed_gamma 1.0 max_trace_level 16 }

background { color rgb <0.3, 0.45, 0.7> }

camera {
  perspective
  location <0, 2.4, -7>
  look_at <0, 1.1, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <-4, 8, -6> color rgb 0.9 }
light_source { <5, 5, -5> color rgb 0.3 }

#declare Glass = texture {
  pigment { color rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0.05 phong 0.6 phong_size 200 reflection { 0.0, 1.0 fresnel on } conserve_energy }
};

plane { y, 0 texture { pigment { color rgb <0.75, 0.6, 0.45> } finish { ambient 0.1 diffuse 0.7 } } }
box {
  <-7, 0, 2.5>, <7, 6, 2.8>
  texture { pigment { checker color rgb 0.9 color rgb <0.1, 0.25, 0.6> scale 0.6 translate <0.15, 0.15, 0.3> } finish { ambient 0.15 diffuse 0.6 } }
}

box { <-0.75, -0.75, -0.75>, <0.75, 0.75, 0.75> rotate <35, 40, 0> translate <-2.3, 1.4, 0> texture { Glass } interior { ior 1.5 } }
box { <-1.3, -0.5, -0.5>, <1.3, 0.5, 0.5> rotate 45*x rotate -20*y translate <0.5, 0.75, -1.2> texture { Glass } interior { ior 1.5 } }
box { <-0.8, -0.15, -1.0>, <0.8, 0.15, 1.0> rotate <-55, 0, 20> translate <2.6, 1.7, 0.6> texture { Glass } interior { ior 1.33 } }
