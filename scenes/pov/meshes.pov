// Tests triangle meshes. Left: a mesh of flat triangles (a square pyramid, base included), faceted.
// Middle: a mesh of smooth_triangles, an octahedron whose vertex normals point away from its centre, so
// the shading and the Phong highlight look rounded while the silhouette stays faceted. Right: a mesh2
// (vertex_vectors, normal_vectors, face_indices; the face indices also index the normals) forming a
// hexagonal dome. All three are moved with rotate/translate; a lone triangle and smooth_triangle stand at
// the back.
#version 3.7;

global_settings { assumed_gamma 1.0 }

background { color rgb <0.25, 0.3, 0.4> }

camera {
  perspective
  location <0, 3.0, -8>
  look_at <0, 0.9, 0>
  right x*4/3
  up y
  angle 50
}

light_source { <-5, 8, -7> color rgb 0.9 }
light_source { <6, 4, -5> color rgb 0.25 }

#declare Shiny = finish { ambient 0.1 diffuse 0.65 phong 0.6 phong_size 50 };

plane { y, 0 texture { pigment { color rgb <0.75, 0.75, 0.7> } finish { ambient 0.1 diffuse 0.7 } } }

mesh {
  triangle { <-1, 0, -1>, < 1, 0, -1>, <0, 1.6, 0> }
  triangle { < 1, 0, -1>, < 1, 0,  1>, <0, 1.6, 0> }
  triangle { < 1, 0,  1>, <-1, 0,  1>, <0, 1.6, 0> }
  triangle { <-1, 0,  1>, <-1, 0, -1>, <0, 1.6, 0> }
  triangle { <-1, 0, -1>, < 1, 0, -1>, <1, 0, 1> }
  triangle { <-1, 0, -1>, < 1, 0,  1>, <-1, 0, 1> }
  texture { pigment { color rgb <0.9, 0.5, 0.2> } finish { Shiny } }
  rotate 20*y
  translate <-2.8, 0, 0.4>
}

#declare S = 1.0;
mesh {
  smooth_triangle { < S, 0, 0>, x, <0, S, 0>, y, <0, 0, S>, z }
  smooth_triangle { <0, 0, S>, z, <0, S, 0>, y, <-S, 0, 0>, -x }
  smooth_triangle { <-S, 0, 0>, -x, <0, S, 0>, y, <0, 0, -S>, -z }
  smooth_triangle { <0, 0, -S>, -z, <0, S, 0>, y, < S, 0, 0>, x }
  smooth_triangle { < S, 0, 0>, x, <0, -S, 0>, -y, <0, 0, S>, z }
  smooth_triangle { <0, 0, S>, z, <0, -S, 0>, -y, <-S, 0, 0>, -x }
  smooth_triangle { <-S, 0, 0>, -x, <0, -S, 0>, -y, <0, 0, -S>, -z }
  smooth_triangle { <0, 0, -S>, -z, <0, -S, 0>, -y, < S, 0, 0>, x }
  texture { pigment { color rgb <0.3, 0.55, 0.9> } finish { Shiny } }
  rotate <0, 30, 0>
  translate <0, 1.05, 0>
}

// Hexagonal dome: centre vertex 0 at height 1, ring vertices 1-6 at radius 1.2 on the floor.
// Normals: the centre points up; each ring normal leans outwards (unit vectors).
mesh2 {
  vertex_vectors {
    7,
    <0, 1, 0>,
    <1.2, 0, 0>, <0.6, 0, 1.03923>, <-0.6, 0, 1.03923>,
    <-1.2, 0, 0>, <-0.6, 0, -1.03923>, <0.6, 0, -1.03923>
  }
  normal_vectors {
    7,
    <0, 1, 0>,
    <0.6402, 0.7682, 0>, <0.3201, 0.7682, 0.5544>, <-0.3201, 0.7682, 0.5544>,
    <-0.6402, 0.7682, 0>, <-0.3201, 0.7682, -0.5544>, <0.3201, 0.7682, -0.5544>
  }
  face_indices {
    6,
    <0, 1, 2>, <0, 2, 3>, <0, 3, 4>, <0, 4, 5>, <0, 5, 6>, <0, 6, 1>
  }
  texture { pigment { color rgb <0.4, 0.85, 0.4> } finish { Shiny } }
  rotate 10*y
  translate <2.8, 0, 0.3>
}

triangle { <-4.2, 0, 3.0>, <-2.6, 0, 3.4>, <-3.6, 1.6, 3.4> texture { pigment { color rgb <0.85, 0.8, 0.75> } finish { Shiny } } }
smooth_triangle {
  <2.6, 0, 3.4>, <-0.6, 0, -0.8>, <4.2, 0, 3.0>, <0.6, 0, -0.8>, <3.6, 1.6, 3.4>, <0, 0.6, -0.8>
  texture { pigment { color rgb <0.85, 0.8, 0.75> } finish { Shiny } }
}
