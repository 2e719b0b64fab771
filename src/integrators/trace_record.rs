//! Recording the ray tree of one camera ray, for `prism trace`. The renderer uses [`NoRecord`], which
//! compiles to nothing.

use std::fmt::Write as _;

use glam::Vec3;

use super::ray_counts::RayKind;
use crate::accel::NodeCounter;
use crate::radiance::Rgb;

/// Levels of indentation [`TraceTree::render_text`] draws at most; deeper nodes line up at this level.
pub const MAX_TEXT_INDENT: usize = 40;

/// Kind of a ray-tree node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// The camera ray.
    Primary,
    /// A mirror-reflected child.
    Reflected,
    /// A refracted (transmitted) child.
    Refracted,
    /// A ray passing straight through an index-matched surface (does not use up depth).
    Continued,
    /// A shadow ray toward a light.
    Shadow,
}

impl NodeKind {
    fn label(self) -> &'static str {
        match self {
            Self::Primary => "primary",
            Self::Reflected => "reflected",
            Self::Refracted => "refracted",
            Self::Continued => "continued",
            Self::Shadow => "shadow",
        }
    }
}

/// One node of a recorded ray tree.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceNode {
    /// Index of the parent node.
    pub parent: Option<usize>,
    /// What kind of ray.
    pub kind: NodeKind,
    /// Depth (1 for the primary ray).
    pub depth: u32,
    /// Ray origin.
    pub origin: Vec3,
    /// Ray direction.
    pub direction: Vec3,
    /// What was hit: object and material name, or a note (`background`, `light 0`, `depth limit`).
    pub hit: String,
    /// Distance travelled to the hit (∞ for misses).
    pub distance: f32,
    /// Local intensity at the hit (ambient + direct), or for shadow rays the light arriving.
    pub local: Rgb,
    /// Attenuation applied along this ray (interior fade, light falloff × shadow filter).
    pub attenuation: Rgb,
    /// Scalar branch weight compared with the cutoff.
    pub weight: f32,
    /// The factor multiplying this ray's radiance in its parent.
    pub coefficient: Rgb,
    /// Radiance returned along this ray.
    pub radiance: Rgb,
    /// What this subtree adds to the pixel: the product of coefficients from the root times `radiance`.
    pub contribution: Rgb,
    /// The one wavelength this ray carries after a dispersive split, nm (`None`: every wavelength).
    pub wavelength_nm: Option<f32>,
}

/// Receives ray-tree nodes as the integrator creates them, and (as a [`NodeCounter`], and through
/// [`Recorder::count_ray`]) the rays and BVH nodes it spends; both are no-ops unless a recorder counts.
pub trait Recorder: NodeCounter {
    /// Whether nodes are recorded at all (lets the compiler drop the bookkeeping).
    const ENABLED: bool;
    /// Adds a node; returns its index.
    fn push(&mut self, node: TraceNode) -> usize;
    /// Sets the radiance a node returned, once its subtree is done.
    fn finish(&mut self, index: usize, radiance: Rgb);
    /// Edits a node already pushed (to fill in what is known only after shading).
    fn annotate(&mut self, index: usize, edit: impl FnOnce(&mut TraceNode));
    /// Counts one ray the integrator spawns (a no-op unless the recorder counts, see
    /// [`super::CountRays`]).
    #[inline(always)]
    fn count_ray(&mut self, _kind: RayKind) {}
    /// Counts the wavelengths a camera sample carries (a no-op unless the recorder counts).
    #[inline(always)]
    fn count_wavelengths(&mut self, _count: u64) {}
    /// Counts a dispersive split or hero-only termination (a no-op unless the recorder counts).
    #[inline(always)]
    fn count_dispersive_split(&mut self) {}
}

/// Records nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRecord;

impl NodeCounter for NoRecord {
    #[inline(always)]
    fn visit_node(&mut self) {}
}

impl Recorder for NoRecord {
    const ENABLED: bool = false;
    #[inline(always)]
    fn push(&mut self, _node: TraceNode) -> usize {
        0
    }
    #[inline(always)]
    fn finish(&mut self, _index: usize, _radiance: Rgb) {}
    #[inline(always)]
    fn annotate(&mut self, _index: usize, _edit: impl FnOnce(&mut TraceNode)) {}
}

/// A recorded tree.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TraceTree {
    /// Nodes in creation order (parents before children).
    pub nodes: Vec<TraceNode>,
}

impl NodeCounter for TraceTree {
    #[inline(always)]
    fn visit_node(&mut self) {}
}

impl Recorder for TraceTree {
    const ENABLED: bool = true;
    fn push(&mut self, node: TraceNode) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }
    fn finish(&mut self, index: usize, radiance: Rgb) {
        let path = self.path_factor(index);
        if let Some(node) = self.nodes.get_mut(index) {
            node.radiance = radiance;
            node.contribution = path * radiance;
        }
    }
    fn annotate(&mut self, index: usize, edit: impl FnOnce(&mut TraceNode)) {
        if let Some(node) = self.nodes.get_mut(index) {
            edit(node);
        }
    }
}

fn format_rgb(c: Rgb) -> String {
    format!("({:.6}, {:.6}, {:.6})", c.r, c.g, c.b)
}

impl TraceTree {
    /// Product of coefficients from the root down to `index` (excluding the node's own radiance).
    fn path_factor(&self, index: usize) -> Rgb {
        let mut factor = Rgb::WHITE;
        let mut current = Some(index);
        while let Some(i) = current {
            factor *= self.nodes[i].coefficient;
            current = self.nodes[i].parent;
        }
        factor
    }

    /// Children of a node, in creation order.
    pub fn children(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        self.nodes
            .iter()
            .enumerate()
            .filter(move |(_, n)| n.parent == Some(index))
            .map(|(i, _)| i)
    }

    /// An indented, human-readable rendering of the tree (indentation stops growing at
    /// [`MAX_TEXT_INDENT`] levels; every node but a shadow ray still states its depth).
    #[must_use]
    pub fn render_text(&self) -> String {
        // Children lists once and an explicit stack: a tree thousands of levels deep (two facing mirrors)
        // neither recurses the stack away nor rescans the nodes per node.
        let mut children = vec![Vec::new(); self.nodes.len()];
        let mut roots = Vec::new();
        for (index, node) in self.nodes.iter().enumerate() {
            match node.parent {
                Some(parent) => children[parent].push(index),
                None => roots.push(index),
            }
        }
        let mut out = String::new();
        let mut stack: Vec<(usize, usize)> = roots.iter().rev().map(|&root| (root, 0)).collect();
        while let Some((index, indent)) = stack.pop() {
            self.write_node(&mut out, index, indent);
            stack.extend(
                children[index]
                    .iter()
                    .rev()
                    .map(|&child| (child, indent + 1)),
            );
        }
        out
    }

    fn write_node(&self, out: &mut String, index: usize, indent: usize) {
        let n = &self.nodes[index];
        let pad = "  ".repeat(indent.min(MAX_TEXT_INDENT));
        let distance = if n.distance.is_finite() {
            format!("{:.6}", n.distance)
        } else {
            "inf".to_owned()
        };
        let depth = if n.kind == NodeKind::Shadow {
            String::new()
        } else {
            format!(" depth {}", n.depth)
        };
        let wavelength = n
            .wavelength_nm
            .map_or_else(String::new, |nm| format!(" (λ {nm:.2} nm)"));
        let _ = writeln!(
            out,
            "{pad}[{index}] {}{wavelength}{depth} → {} at distance {distance}",
            n.kind.label(),
            n.hit
        );
        let _ = writeln!(
            out,
            "{pad}    origin ({:.5}, {:.5}, {:.5}) direction ({:.5}, {:.5}, {:.5})",
            n.origin.x, n.origin.y, n.origin.z, n.direction.x, n.direction.y, n.direction.z
        );
        let _ = writeln!(
            out,
            "{pad}    local {}  attenuation {}  weight {:.6}  coefficient {}",
            format_rgb(n.local),
            format_rgb(n.attenuation),
            n.weight,
            format_rgb(n.coefficient)
        );
        let _ = writeln!(
            out,
            "{pad}    radiance {}  contribution {}",
            format_rgb(n.radiance),
            format_rgb(n.contribution)
        );
    }
}
