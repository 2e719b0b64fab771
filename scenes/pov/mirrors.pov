// Tests mirror interreflection truncated by max_trace_level 3. Two parallel mirrors (reflection 0.85) face
// each other across a finite checker floor with coloured objects between them; the camera looks down the
// corridor from just outside its open end, towards the right-hand mirror. The primary ray is level 1, its reflection level 2, the next level 3;
// a ray that would be level 4 returns black, so the corridor shows two reflections, then the mirrors' own
// dim green diffuse with nothing reflected in it.
#version 3.7;

global_settings { assumed_gamma 1.0 max_trace_level 3 }

background { color rgb <0.3, 0.4, 0.6> }

camera {
  perspective
  location <-1.2, 1.5, -5.5>
  look_at <1.2, 0.8, 1.0>
  right x*4/3
  up y
  angle 60
}

light_source { <0, 8, -3> color rgb 0.9 }

#declare Mirror = texture {
  pigment { color rgb <0.2, 0.5, 0.3> }
  finish { ambient 0.05 diffuse 0.15 reflection { 0.85 } }
};

box {
  <-2.3, -0.2, -3.1>, <2.3, 0, 3.5>
  texture { pigment { checker color rgb 0.8 color rgb 0.25 translate <0, 0.5, 0> } finish { ambient 0.1 diffuse 0.7 } }
}

// A warm end wall closes the corridor, so each reflected copy of the corridor shows as a separate panel.
box { <-2.0, 0, 3.5>, <2.0, 1.8, 3.7> texture { pigment { color rgb <0.8, 0.55, 0.35> } finish { ambient 0.15 diffuse 0.6 } } }
box { < 2.0, 0, -3>, < 2.2, 1.8, 3.7> texture { Mirror } }
box { <-2.2, 0, -3>, <-2.0, 1.8, 3.7> texture { Mirror } }

sphere { <0.7, 0.6, 1.0>, 0.6 texture { pigment { color rgb <0.9, 0.2, 0.15> } finish { ambient 0.1 diffuse 0.7 phong 0.5 phong_size 40 } } }
sphere { <-0.9, 0.4, -0.9>, 0.4 texture { pigment { color rgb <0.95, 0.8, 0.2> } finish { ambient 0.1 diffuse 0.7 } } }
box { <-0.25, 0, -0.25>, <0.25, 1.9, 0.25> rotate 20*y translate <-0.6, 0, 2.6> texture { pigment { color rgb <0.2, 0.4, 0.95> } finish { ambient 0.1 diffuse 0.7 } } }
