//! prism: an HDR ray tracer that renders scene-referred linear radiance into OpenEXR, with a separate
//! tonemapping stage for display output. See ARCHITECTURE.md for the layers and what may import what.

pub mod accel;
pub mod adaptive;
pub mod bsdf;
pub mod camera;
pub mod compare;
pub mod film;
pub mod integrators;
pub mod lights;
pub mod materials;
pub mod math;
pub mod output;
pub mod plan;
pub mod radiance;
pub mod radiance_mode;
pub mod reconstruction_filter;
pub mod render;
pub mod scene;
pub mod shapes;
pub mod stats;
pub mod sweep;
pub mod tonemap;
