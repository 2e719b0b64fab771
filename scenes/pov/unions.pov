// Tests unions: nested transforms, textures inherited by children, declared objects instanced with
// object { }, a matrix (shear) transform and no_shadow. A declared "Lamp" union (a pole box, a ball with
// its own red texture, and a nested union of two arms rotated inside it) is instanced twice: once inside
// an outer union whose blue texture its untextured parts inherit, once with a checker texture given at
// the object { } and carried by the following rotation. A floating sphere and a sheared union of two
// boxes are no_shadow: lit, but casting no shadow on the floor.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.25, 0.3, 0.4> }

camera {
  perspective
  location <0, 3.2, -9>
  look_at <0, 1.2, 0>
  right x*4/3
  up y
  angle 50
}

light_source { <-4, 9, -6> color rgb 0.9 }

#declare Matte = finish { ambient 0.1 diffuse 0.7 phong 0.3 phong_size 40 };
#declare Red = texture { pigment { color rgb <0.9, 0.15, 0.1> } finish { Matte } };

#declare Lamp = union {
  box { <-0.12, 0, -0.12>, <0.12, 2.0, 0.12> }
  sphere { <0, 2.2, 0>, 0.3 texture { Red } }
  union {
    box { <0, -0.06, -0.06>, <0.7, 0.06, 0.06> rotate 30*z }
    box { <0, -0.06, -0.06>, <0.7, 0.06, 0.06> rotate 150*z }
    translate <0, 1.3, 0>
  }
};

plane { y, 0 texture { pigment { color rgb 0.8 } finish { ambient 0.1 diffuse 0.7 } } }

union {
  object { Lamp translate <-0.8, 0, 0> }
  sphere { <0.4, 0.5, 0>, 0.5 }
  texture { pigment { color rgb <0.25, 0.45, 0.9> } finish { Matte } }
  rotate 25*y
  translate <-2.8, 0, 0.8>
}

object {
  Lamp
  texture { pigment { checker color rgb 0.9 color rgb <0.2, 0.6, 0.3> scale 0.2 translate <0.1, 0.1, 0.1> } finish { Matte } }
  rotate -30*y
  scale 1.1
  translate <0.4, 0, 0.6>
}

sphere { <-0.6, 1.6, -1.8>, 0.35 texture { pigment { color rgb <0.95, 0.8, 0.2> } finish { Matte } } no_shadow }

union {
  box { <-0.5, 0, -0.5>, <0.5, 1.0, 0.5> }
  box { <-0.3, 1.0, -0.3>, <0.3, 1.6, 0.3> texture { pigment { color rgb <0.9, 0.9, 0.9> } finish { Matte } } }
  texture { pigment { color rgb <0.7, 0.3, 0.8> } finish { Matte } }
  matrix < 1, 0, 0,
           0.4, 1, 0,
           0, 0, 1,
           0, 0, 0 >
  translate <3.0, 0, 0.2>
  no_shadow
}
