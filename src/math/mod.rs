//! Geometry and numerics shared by every layer: rays, bounds, transforms, floating-point error bounds,
//! sampling, warps of the unit square and piecewise-constant distributions. Depends only on `glam`.

pub mod bounds;
pub mod distribution;
pub mod error_bounds;
pub mod orthonormal_basis;
pub mod ray;
pub mod sampling;
pub mod sin_cos;
pub mod transform;
pub mod warp;

pub use bounds::{Bounds3, Bounds4, RayLanes};
pub use distribution::{Distribution1D, Distribution2D};
pub use error_bounds::SpawnOrigins;
pub use orthonormal_basis::orthonormal_basis;
pub use ray::{Ray, SurfacePoint};
pub use transform::Transform;
