// Tests checker pigments under transforms, on the pigment and on the object. Floor (a finite box, so the
// background shows beyond it): checker scaled 0.75 and rotated 30 degrees about y. Left box: pigment
// scaled 0.3, then the object rotated and moved (the pattern turns with it). Middle box: the object is
// rotated BEFORE its texture, so the pattern stays world-aligned. Right sphere: pigment scaled and rotated
// about z inside the pigment, then the object scaled to an ellipsoid (the pattern stretches with it).
// Surfaces sit inside checker cells, never on cell boundaries.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.25, 0.3, 0.4> }

camera {
  perspective
  location <0, 4.5, -8.5>
  look_at <0, 0.6, 0>
  right x*4/3
  up y
  angle 46
}

light_source { <-5, 9, -6> color rgb 0.9 }

#declare Matte = finish { ambient 0.15 diffuse 0.7 };

box {
  <-5, -0.5, -4>, <5, 0, 6>
  texture { pigment { checker color rgb 0.85 color rgb <0.15, 0.35, 0.2> scale 0.75 rotate 30*y translate <0, 0.37, 0> } finish { Matte } }
}

box {
  <-0.65, 0.01, -0.65>, <0.65, 1.35, 0.65>
  texture { pigment { checker color rgb <0.95, 0.8, 0.2> color rgb <0.5, 0.1, 0.1> scale 0.3 translate <0.1, 0.1, 0.1> } finish { Matte } }
  rotate <0, 35, 20> translate <-2.4, 0.3, 0.3>
}

box {
  <-0.65, 0.01, -0.65>, <0.65, 1.35, 0.65>
  rotate 40*y translate <0, 0, 0.8>
  texture { pigment { checker color rgb <0.95, 0.8, 0.2> color rgb <0.5, 0.1, 0.1> scale 0.3 translate <0.1, 0.1, 0.1> } finish { Matte } }
}

sphere {
  <0, 0, 0>, 1
  texture { pigment { checker color rgb 0.9 color rgb <0.1, 0.2, 0.6> scale <0.4, 0.25, 0.4> rotate 30*z } finish { Matte phong 0.4 phong_size 40 } }
  scale <0.8, 1.1, 0.8> rotate -20*y translate <2.4, 1.1, 0.3>
}
