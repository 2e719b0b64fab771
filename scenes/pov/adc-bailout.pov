// Tests adc_bailout pruning: adc_bailout 0.05 (the default is 1/255) with max_trace_level 30, so only the
// weight cut ends branches. Left: two facing mirrors with reflection 0.6, one ahead of the camera and one
// behind it (slightly turned, so successive images step sideways); a branch's weight is 0.6^n after n
// bounces, so it is cut at the 6th (0.6^6 = 0.047 < 0.05; the default would allow 10) and the corridor of
// reflections ends in black. Right: staggered panes with transmit 0.6 (no interior: ior 1) in front of a
// bright wall; each surface multiplies the weight by 0.6, so the wall is still traced through two panes
// (4 surfaces, 0.13) but not through three (the 6th surface leaves 0.047): there the wall's 0.047 share
// is missing.
#version 3.7;

global_settings { assumed_gamma 1.0 max_trace_level 30 adc_bailout 0.05 }

background { color rgb <0.2, 0.25, 0.35> }

camera {
  perspective
  location <0, 2.2, -8>
  look_at <0, 1.2, 0>
  right x*4/3
  up y
  angle 55
}

light_source { <-2, 9, -7> color rgb 0.9 }

plane { y, 0 texture { pigment { color rgb 0.6 } finish { ambient 0.1 diffuse 0.6 } } }

// Mirror pair, perpendicular to z, with a bright sphere between them.
#declare Mirror = texture { pigment { color rgb 0.1 } finish { ambient 0 diffuse 0.1 reflection { 0.6 } } };
box { <-6.5, 0, 4.0>, <-0.4, 3.5, 4.2> texture { Mirror } }
box { <-3, 0, -0.1>, <3, 3.5, 0.1> texture { Mirror } rotate 4*y translate <-3.5, 0, -10> }
sphere { <-2.6, 1.3, 0.5>, 0.45 texture { pigment { color rgb <1, 0.6, 0.2> } finish { ambient 0.9 diffuse 0.3 } } }

// Bright back wall and three overlapping panes (each 0.1 thick) in front of it.
box { <0, 0, 3>, <6, 4, 3.2> texture { pigment { color rgb <0.9, 0.95, 1.0> } finish { ambient 1.0 diffuse 0.2 } } }
#declare Pane = texture { pigment { color rgbt <0.6, 0.8, 1.0, 0.6> } finish { ambient 0.05 diffuse 0.2 } };
box { <0.5, 0.2, 0.0>, <5.5, 3.0, 0.1> texture { Pane } }
box { <1.8, 0.2, 0.8>, <5.5, 3.0, 0.9> texture { Pane } }
box { <3.1, 0.2, 1.6>, <5.5, 3.0, 1.7> texture { Pane } }
