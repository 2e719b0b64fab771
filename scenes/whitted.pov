// scenes/whitted.toml written by hand in POV-Ray 3.7 SDL, for tools/bench-vs-povray and visual comparison.
// prism's world is right-handed (y up); POV-Ray's is left-handed: z is negated throughout, and the checker
// is scaled by -1 in z so its cells land where prism's do.
#version 3.7;

global_settings {
  assumed_gamma 1.0
  max_trace_level 8
  adc_bailout 1/255
  ambient_light rgb <1, 1, 1>
}

background { color rgb <0.15, 0.25, 0.45> }

// prism: vertical fov 40° at 4:3, i.e. a horizontal fov of 2·atan(tan(20°)·4/3).
camera {
  perspective
  location <0, 1.6, -6>
  look_at <0, 0.9, 0>
  right x*4/3
  up y
  angle 2*degrees(atan(tan(radians(20))*4/3))
}

light_source { <-4, 6, -5> color rgb 0.9 }
light_source { <5, 4, -3> color rgb <1, 0.95, 0.85>*0.5 }

plane {
  y, 0
  texture {
    pigment { checker color rgb <0.9, 0.9, 0.9> color rgb <0.75, 0.08, 0.06> scale <1, 1, -1> }
    finish { ambient 0.1 diffuse 0.8 }
  }
}

sphere {
  <-1.3, 1.0, -0.3>, 1.0
  texture {
    pigment { color rgbf <1, 1, 1, 0.95> }
    finish { ambient 0 diffuse 0.05 phong 0.8 phong_size 200 reflection { 0.0, 1.0 fresnel on } }
  }
  interior { ior 1.5 }
}

sphere {
  <1.4, 1.0, 0.8>, 1.0
  texture {
    pigment { color rgb 0.9 }
    finish { ambient 0.02 diffuse 0.05 phong 0.5 phong_size 120 reflection { 0.85 } }
  }
}

sphere {
  <0.5, 0.55, -1.7>, 0.55
  texture {
    pigment { color rgb <0.15, 0.35, 0.9> }
    finish { ambient 0.1 diffuse 0.75 phong 0.6 phong_size 60 }
  }
}
