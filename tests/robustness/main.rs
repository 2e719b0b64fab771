//! The robustness suite: numerically hard cases (see docs/robustness.md for each case, the technique that
//! handles it and the test here that guards it), one module per concern.

mod scale;
mod support;
mod self_intersection;
mod spheres;
mod values;
mod optics;
mod watertight;
mod accumulation;
mod half_output;
mod properties;
