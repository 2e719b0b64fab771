//! Geometry and numerics shared by every layer: rays, bounds, transforms, floating-point error bounds and
//! sampling. Depends only on `glam`.

pub mod bounds;
pub mod error_bounds;
pub mod ray;
pub mod sampling;
pub mod transform;

pub use bounds::Bounds3;
pub use ray::Ray;
pub use transform::Transform;
