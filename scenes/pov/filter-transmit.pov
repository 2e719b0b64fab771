// Tests filter and transmit without refraction (no interior, so ior 1): colours seen through the objects
// and the filtered shadows they cast. Left to right: a red rgbf sphere (filter 0.8: tints what is behind),
// a blue rgbt sphere (transmit 0.7: lets light through untinted), a green rgbft box (filter 0.4 + transmit
// 0.3), a white rgbf <1,1,1,1> sphere (fully filtering: only its highlight shows) and an orange rgbt box
// (transmit 0.5). A checker wall and floor behind them.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.2, 0.25, 0.35> }

camera {
  perspective
  location <0, 2.5, -8.5>
  look_at <0, 1.0, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <-3, 7, -7> color rgb 0.9 }

#declare Wall = texture { pigment { checker color rgb 0.85 color rgb 0.35 scale 0.8 translate <0.4, 0.4, 0.4> } finish { ambient 0.12 diffuse 0.7 } };
#declare Clear = finish { ambient 0.1 diffuse 0.6 phong 0.6 phong_size 80 };

plane { y, 0 texture { Wall } }
box { <-8, 0, 2.5>, <8, 6.1, 2.8> texture { Wall } }

sphere { <-3.0, 0.7, 0>, 0.7 texture { pigment { color rgbf <1.0, 0.25, 0.2, 0.8> } finish { Clear } } }
sphere { <-1.4, 0.7, 0.6>, 0.7 texture { pigment { color rgbt <0.2, 0.35, 1.0, 0.7> } finish { Clear } } }
box { <-0.6, 0, -0.6>, <0.6, 1.5, 0.6> rotate 25*y translate <0.2, 0, -0.7> texture { pigment { color rgbft <0.3, 1.0, 0.3, 0.4, 0.3> } finish { Clear } } }
sphere { < 1.7, 0.7, 0.2>, 0.7 texture { pigment { color rgbf <1, 1, 1, 1> } finish { Clear } } }
box { <-0.4, 0, -0.4>, <0.4, 2.2, 0.4> rotate -30*y translate <3.2, 0, 0.6> texture { pigment { color rgbt <1.0, 0.55, 0.1, 0.5> } finish { Clear } } }
