// Tests the camera vectors other than the defaults, with no angle: direction 1.1*z sets the focal length,
// right 1.6*x and up 1.0*y set the film size (horizontal field 2*atan(0.8/1.1), about 72 degrees; 1.6/1.0
// is wider than the 4:3 image, so everything is squeezed horizontally), and sky <0.25, 1, 0> rolls the
// view. look_at then re-aims direction, right and up keeping their lengths. Reference markers: a red
// sphere on +x, a green one on +y, a blue one on +z, a white cube at the origin and a finite checker floor.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.3, 0.35, 0.5> }

camera {
  perspective
  location <3.5, 3.0, -5.5>
  direction 1.1*z
  right 1.6*x
  up 1.0*y
  sky <0.25, 1, 0>
  look_at <0, 0.8, 0>
}

light_source { <-4, 9, -6> color rgb 0.9 }

#declare Satin = finish { ambient 0.12 diffuse 0.7 phong 0.3 phong_size 40 };

box { <-3.3, -0.2, -3.3>, <3.3, 0, 3.3> texture { pigment { checker color rgb 0.85 color rgb 0.45 translate <0, 0.5, 0> } finish { ambient 0.12 diffuse 0.7 } } }

box { <-0.5, 0, -0.5>, <0.5, 1, 0.5> texture { pigment { color rgb 0.9 } finish { Satin } } }
sphere { <2.2, 0.5, 0>, 0.5 texture { pigment { color rgb <0.9, 0.15, 0.1> } finish { Satin } } }
sphere { <0, 2.2, 0>, 0.4 texture { pigment { color rgb <0.2, 0.8, 0.25> } finish { Satin } } }
sphere { <0, 0.5, 2.2>, 0.5 texture { pigment { color rgb <0.2, 0.35, 0.95> } finish { Satin } } }
