// Tests brilliance (diffuse falloff cos^brilliance). Six spheres lit from the side, brilliance 0.25,
// 0.5, 1, 2, 4, 8 at diffuse 0.8 and tiny ambient, so the terminator moves from a hard flat disc
// (low brilliance) to a narrow bright spot (high). The floor has brilliance 3 for a tight light pool.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.1, 0.1, 0.14> }

camera {
  perspective
  location <0, 2.6, -9>
  look_at <0, 0.7, 0>
  right x*4/3
  up y
  angle 52
}

light_source { <-8, 5, -3> color rgb 1 }

#declare Paint = color rgb <0.85, 0.85, 0.7>;

plane { y, 0 texture { pigment { color rgb <0.5, 0.6, 0.7> } finish { ambient 0.05 diffuse 0.8 brilliance 3 } } }

sphere { <-3.25, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 0.25 } } }
sphere { <-1.95, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 0.5 } } }
sphere { <-0.65, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 1 } } }
sphere { < 0.65, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 2 } } }
sphere { < 1.95, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 4 } } }
sphere { < 3.25, 0.6, 1.2>, 0.55 texture { pigment { color Paint } finish { ambient 0.02 diffuse 0.8 brilliance 8 } } }
