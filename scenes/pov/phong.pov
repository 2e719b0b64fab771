// Tests the Phong highlight: phong amount and phong_size. Back row: phong 0.8 with phong_size 1, 5, 20,
// 80, 400 (broad to pinpoint). Front row: phong_size 40 with phong 0.3, 0.6, 1.0, and phong 0.8 with
// finish metallic 1 (highlight tinted by the gold pigment). Diffuse is kept low so highlights dominate.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.1, 0.12, 0.18> }

camera {
  perspective
  location <0, 3.0, -9>
  look_at <0, 0.8, 0>
  right x*4/3
  up y
  angle 54
}

light_source { <-5, 8, -8> color rgb 1 }

#declare Body = color rgb <0.25, 0.3, 0.45>;
#declare Gold = color rgb <0.9, 0.65, 0.2>;

plane { y, 0 texture { pigment { color rgb 0.5 } finish { ambient 0.1 diffuse 0.6 } } }

sphere { <-3.6, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.8 phong_size 1 } } }
sphere { <-1.8, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.8 phong_size 5 } } }
sphere { < 0.0, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.8 phong_size 20 } } }
sphere { < 1.8, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.8 phong_size 80 } } }
sphere { < 3.6, 0.75, 1.5>, 0.75 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.8 phong_size 400 } } }

sphere { <-2.7, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.3 phong_size 40 } } }
sphere { <-0.9, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 0.6 phong_size 40 } } }
sphere { < 0.9, 0.6, -1.5>, 0.6 texture { pigment { color Body } finish { ambient 0.05 diffuse 0.5 phong 1.0 phong_size 40 } } }
sphere { < 2.7, 0.6, -1.5>, 0.6 texture { pigment { color Gold } finish { ambient 0.05 diffuse 0.3 phong 0.8 phong_size 40 metallic 1 } } }
