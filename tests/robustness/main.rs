//! The robustness suite: numerically hard cases (see docs/robustness.md for each case, the technique that
//! handles it and the test here that guards it), one module per concern.

mod accumulation;
mod half_output;
mod optics;
mod properties;
mod scale;
mod self_intersection;
mod spheres;
mod support;
mod values;
mod watertight;
