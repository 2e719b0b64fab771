// Tests the quadric-like shapes: a disc with a hole (hole radius) tilted above the floor, a closed cylinder,
// an open cylinder tilted so its inside shows (the inner surface is shaded too), a pointed cone and an
// open truncated cone lying on its side. A finite checker floor, seen through the disc's hole.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.25, 0.3, 0.4> }

camera {
  perspective
  location <0, 3.5, -8.5>
  look_at <0, 0.9, 0>
  right x*4/3
  up y
  angle 56
}

light_source { <-5, 9, -7> color rgb 0.9 }
light_source { <5, 3, -6> color rgb 0.2 }

#declare Satin = finish { ambient 0.1 diffuse 0.7 phong 0.4 phong_size 40 };

box { <-6.3, -0.2, -5.3>, <6.3, 0, 3.7> texture { pigment { checker color rgb 0.85 color rgb 0.5 translate <0, 0.5, 0> } finish { ambient 0.1 diffuse 0.7 } } }

disc { <0, 0, 0>, y, 1.0, 0.45 texture { pigment { color rgb <0.95, 0.75, 0.2> } finish { Satin } } rotate -35*x translate <-3.0, 1.3, 0.5> }
cylinder { <0, 0, 0>, <0, 1.6, 0>, 0.55 texture { pigment { color rgb <0.3, 0.5, 0.9> } finish { Satin } } translate <-1.0, 0, 1.2> }
cylinder { <0, 0, 0>, <0, 1.4, 0>, 0.5 open texture { pigment { color rgb <0.9, 0.35, 0.3> } finish { Satin } } rotate -40*x translate <0.7, 0.5, -1.2> }
cone { <0, 0, 0>, 0.7, <0, 1.8, 0>, 0.0 texture { pigment { color rgb <0.4, 0.8, 0.4> } finish { Satin } } translate <1.6, 0, 1.5> }
cone { <-0.8, 0, 0>, 0.55, <0.8, 0, 0>, 0.25 open texture { pigment { color rgb <0.85, 0.85, 0.85> } finish { Satin } } rotate 30*y translate <2.9, 0.56, -0.6> }
