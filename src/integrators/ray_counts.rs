//! Ray counts for `prism render --stats`: how many rays of each kind the integrators spawn and how many BVH
//! nodes their traversals test. [`CountRays`] is a [`Recorder`] that keeps plain integers (one per render
//! tile, summed by the render loop when the tile is done: no atomics in the hot loop); the renderer's
//! default [`super::NoRecord`] counts nothing and compiles the counting away.

use crate::accel::NodeCounter;

use super::trace_record::{NodeKind, Recorder, TraceNode};
use crate::radiance::Rgb;

/// The kinds of rays the integrators spawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RayKind {
    /// A camera ray.
    Primary,
    /// A shadow ray toward a light (either integrator).
    Shadow,
    /// A mirror-reflected ray: a ray-tree child, or a path-tracer bounce that stays on the incident side.
    Reflected,
    /// A refracted ray: a ray-tree child, or a path-tracer bounce that crosses the surface.
    Refracted,
    /// A ray-tree ray passing straight through an index-matched surface.
    Continued,
    /// Any path-tracer bounce (each is also counted as reflected or refracted).
    PathBounce,
}

impl RayKind {
    /// Every kind, in the order reports list them.
    pub const ALL: [Self; 6] = [
        Self::Primary,
        Self::Shadow,
        Self::Reflected,
        Self::Refracted,
        Self::Continued,
        Self::PathBounce,
    ];

    /// The name in reports and JSON (`primary`, `shadow`, `reflected`, `refracted`, `continued`,
    /// `path_bounces`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Primary => "primary",
            Self::Shadow => "shadow",
            Self::Reflected => "reflected",
            Self::Refracted => "refracted",
            Self::Continued => "continued",
            Self::PathBounce => "path_bounces",
        }
    }
}

impl From<NodeKind> for RayKind {
    fn from(kind: NodeKind) -> Self {
        match kind {
            NodeKind::Primary => Self::Primary,
            NodeKind::Reflected => Self::Reflected,
            NodeKind::Refracted => Self::Refracted,
            NodeKind::Continued => Self::Continued,
            NodeKind::Shadow => Self::Shadow,
        }
    }
}

/// Rays per kind and BVH nodes tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays.
    pub primary: u64,
    /// Shadow rays.
    pub shadow: u64,
    /// Reflected rays.
    pub reflected: u64,
    /// Refracted rays.
    pub refracted: u64,
    /// Continued rays (index-matched surfaces).
    pub continued: u64,
    /// Path-tracer bounces (also in `reflected` or `refracted`).
    pub path_bounces: u64,
    /// BVH nodes tested against rays, every query included (one per 4-wide node, whose four boxes are tested
    /// at once).
    pub bvh_nodes_visited: u64,
    /// Wavelengths the camera samples carried (four per sample in spectral radiance, none in RGB).
    pub wavelengths: u64,
    /// Dispersive interfaces met by a branch or path still carrying every wavelength (the ray tree split
    /// it into one branch per wavelength; the path tracer kept the hero wavelength alone).
    pub dispersive_splits: u64,
}

impl RayCounts {
    /// The count of one kind.
    #[must_use]
    pub fn get(&self, kind: RayKind) -> u64 {
        match kind {
            RayKind::Primary => self.primary,
            RayKind::Shadow => self.shadow,
            RayKind::Reflected => self.reflected,
            RayKind::Refracted => self.refracted,
            RayKind::Continued => self.continued,
            RayKind::PathBounce => self.path_bounces,
        }
    }

    /// Every ray traced: primary, shadow, reflected, refracted and continued (path bounces are already in
    /// reflected and refracted).
    #[must_use]
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.reflected + self.refracted + self.continued
    }

    /// Adds another set of counts (a finished tile's).
    pub fn add(&mut self, other: &Self) {
        self.primary += other.primary;
        self.shadow += other.shadow;
        self.reflected += other.reflected;
        self.refracted += other.refracted;
        self.continued += other.continued;
        self.path_bounces += other.path_bounces;
        self.bvh_nodes_visited += other.bvh_nodes_visited;
        self.wavelengths += other.wavelengths;
        self.dispersive_splits += other.dispersive_splits;
    }
}

/// A [`Recorder`] that records no tree but counts rays and BVH nodes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CountRays {
    /// The counts so far.
    pub counts: RayCounts,
}

impl NodeCounter for CountRays {
    #[inline(always)]
    fn visit_node(&mut self) {
        self.counts.bvh_nodes_visited += 1;
    }
}

impl Recorder for CountRays {
    const ENABLED: bool = false;
    #[inline(always)]
    fn push(&mut self, _node: TraceNode) -> usize {
        0
    }
    #[inline(always)]
    fn finish(&mut self, _index: usize, _radiance: Rgb) {}
    #[inline(always)]
    fn annotate(&mut self, _index: usize, _edit: impl FnOnce(&mut TraceNode)) {}
    #[inline(always)]
    fn count_ray(&mut self, kind: RayKind) {
        let counts = &mut self.counts;
        match kind {
            RayKind::Primary => counts.primary += 1,
            RayKind::Shadow => counts.shadow += 1,
            RayKind::Reflected => counts.reflected += 1,
            RayKind::Refracted => counts.refracted += 1,
            RayKind::Continued => counts.continued += 1,
            RayKind::PathBounce => counts.path_bounces += 1,
        }
    }
    #[inline(always)]
    fn count_wavelengths(&mut self, count: u64) {
        self.counts.wavelengths += count;
    }
    #[inline(always)]
    fn count_dispersive_split(&mut self) {
        self.counts.dispersive_splits += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_add_up_per_kind() {
        let mut recorder = CountRays::default();
        for kind in RayKind::ALL {
            recorder.count_ray(kind);
        }
        recorder.count_ray(RayKind::Shadow);
        recorder.visit_node();
        recorder.count_wavelengths(4);
        recorder.count_dispersive_split();
        let counts = recorder.counts;
        assert_eq!((counts.wavelengths, counts.dispersive_splits), (4, 1));
        assert_eq!(counts.shadow, 2);
        assert_eq!(counts.bvh_nodes_visited, 1);
        for kind in RayKind::ALL {
            assert!(counts.get(kind) >= 1, "{}", kind.name());
        }
        assert_eq!(counts.total(), 6);
        let mut sum = RayCounts::default();
        sum.add(&counts);
        sum.add(&counts);
        assert_eq!(sum.primary, 2);
        assert_eq!(sum.bvh_nodes_visited, 2);
    }
}
