//! The format-neutral scene description: what every front-end (TOML, POV-Ray SDL; Mitsuba XML next)
//! produces and what [`super::build`] turns into a renderable scene. Plain data, validated by the front-end.

use std::path::PathBuf;

use glam::{DVec3, Vec3};

use crate::camera::FovAxis;
use crate::lights::Light;
use crate::materials::Material;
use crate::math::Transform;
use crate::radiance::{Rgb, Spectrum, WavelengthCount};
use crate::reconstruction_filter::ReconstructionFilter;
use crate::shapes::Triangle;

/// The largest `max_depth` a scene or `--max-depth` may ask for: the ray tree recurses once per level, and
/// its render threads reserve stack for this many levels at most (`render::render_thread_stack_bytes`).
pub const MAX_DEPTH_LIMIT: u32 = 65_536;

/// Settings that control the render, overridable from the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// Adaptive sampling's target relative error per pixel (`prism render --target-error`, see
    /// [`crate::adaptive`]): `None` samples every pixel `samples_per_pixel` times; `Some(E)` samples each pixel
    /// in rounds until its estimated relative error is at most `E`, with `samples_per_pixel` as the maximum.
    pub target_error: Option<f64>,
    /// Spectral EXR channels (`prism render --spectral-channels N`): 0 for none, else N equal bins over
    /// 360–830 nm of the mean spectral radiance (spectral radiance only; see [`crate::film::SpectralBins`]).
    pub spectral_channels: u32,
    /// Hero wavelengths per camera sample in spectral radiance (`prism render --wavelengths N`; four by
    /// default). RGB radiance carries none and ignores it.
    pub wavelength_count: WavelengthCount,
    /// Maximum number of rays along one branch of the ray tree, the primary ray included (POV-Ray's
    /// `max_trace_level`): 1 means no reflected or refracted rays. 0 (only from Mitsuba's `max_depth` 1)
    /// makes both integrators return only the emitters seen directly.
    pub max_depth: u32,
    /// Branches whose weight falls below this are not traced (POV-Ray's `adc_bailout`); with
    /// [`CutoffRule::Contribution`], branches whose largest possible contribution falls below it.
    pub cutoff: f32,
    /// What the ray tree compares with `cutoff`.
    pub cutoff_rule: CutoffRule,
    /// Sampler seed.
    pub seed: u64,
    /// Pixel reconstruction filter.
    pub filter: ReconstructionFilter,
    /// Which integrator renders the scene.
    pub integrator: IntegratorKind,
    /// Who chose `integrator`: a front-end's default the render plan may replace
    /// ([`crate::plan`]), or the scene file or the command line, whose choice stands.
    pub integrator_choice: IntegratorChoice,
    /// Path depth from which the path tracer applies Russian roulette (Mitsuba's `rr_depth`, default 5).
    pub rr_depth: u32,
    /// Whether the path tracer hides emitters the camera sees directly (Mitsuba's `hide_emitters`).
    pub hide_emitters: bool,
}

/// What the ray tree compares with [`RenderSettings::cutoff`] before tracing a child branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CutoffRule {
    /// The branch's weight, the product of the largest components of the coefficients from the camera ray
    /// down (POV-Ray's `adc_bailout`, so prism's ray tree matches POV-Ray's renders). The weight says
    /// nothing about how bright the pruned branch would have been.
    #[default]
    Weight,
    /// The branch's largest possible contribution to the sample: its weight times an upper bound of the
    /// radiance it can gather ([`crate::integrators::radiance_bound`]), so each pruned branch changes the
    /// sample's radiance by less than the cutoff in every channel.
    Contribution,
}

impl CutoffRule {
    /// The name `--cutoff-rule` accepts and the EXR records.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Weight => "weight",
            Self::Contribution => "contribution",
        }
    }
}

/// The integrators a scene can ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// The classic ray tree (Whitted; POV-Ray's model).
    #[default]
    RayTree,
    /// Path tracing (Mitsuba's `path`).
    Path,
}

/// Who chose [`RenderSettings::integrator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorChoice {
    /// The front-end's default (TOML and POV-Ray: the ray tree; Mitsuba: the path tracer, Mitsuba's
    /// `<integrator>` naming the image to compute rather than prism's algorithm): the render plan chooses.
    #[default]
    FrontEndDefault,
    /// The scene file named prism's integrator (TOML `integrator = "whitted" | "path"`).
    Scene,
    /// `--integrator` on the command line.
    CommandLine,
}

impl RenderSettings {
    /// Largest width or height accepted.
    pub const MAX_SIDE: u32 = 32_768;
    /// Largest pixel count accepted (the film keeps ~100 bytes of double-precision sums per pixel).
    pub const MAX_PIXELS: u64 = 1 << 26;

    /// Why a resolution cannot be rendered, if it cannot.
    #[must_use]
    pub fn resolution_problem(width: u32, height: u32) -> Option<String> {
        if width == 0 || height == 0 {
            return Some(format!(
                "the image must be at least 1×1 pixel, found {width}×{height}"
            ));
        }
        if width > Self::MAX_SIDE || height > Self::MAX_SIDE {
            return Some(format!(
                "{width}×{height} exceeds the largest side of {} pixels",
                Self::MAX_SIDE
            ));
        }
        if u64::from(width) * u64::from(height) > Self::MAX_PIXELS {
            return Some(format!(
                "{width}×{height} exceeds the largest image of {} pixels",
                Self::MAX_PIXELS
            ));
        }
        None
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            samples_per_pixel: 4,
            target_error: None,
            spectral_channels: 0,
            wavelength_count: WavelengthCount::Four,
            max_depth: 8,
            cutoff: 1.0 / 255.0,
            cutoff_rule: CutoffRule::Weight,
            seed: 0,
            filter: ReconstructionFilter::Box,
            integrator: IntegratorKind::RayTree,
            integrator_choice: IntegratorChoice::FrontEndDefault,
            rr_depth: 5,
            hide_emitters: false,
        }
    }
}

/// The camera as a scene states it.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraDescription {
    /// Projection reference point.
    pub position: Vec3,
    /// Point looked at.
    pub look_at: Vec3,
    /// Approximate up direction.
    pub up: Vec3,
    /// Field of view in degrees.
    pub fov_degrees: f32,
    /// Which image axis the field of view spans.
    pub fov_axis: FovAxis,
    /// Width/height ratio of the image plane when it is not the pixel grid's (POV-Ray's `right`/`up`
    /// lengths); `None`: square pixels.
    pub image_plane_aspect: Option<f32>,
    /// Near and far clip distances along the view direction (Mitsuba's `near_clip`, `far_clip`);
    /// `None`: no clipping.
    pub clip: Option<(f32, f32)>,
}

/// Geometry of one object, in object space.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeDescription {
    /// A sphere.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius (> 0).
        radius: f64,
        /// Whether its normals point inward (Mitsuba's `flip_normals`; see
        /// [`crate::shapes::Sphere::inward`]).
        inward: bool,
    },
    /// The plane `p·normal = offset`.
    Plane {
        /// Non-zero normal (the outward side).
        normal: DVec3,
        /// Distance from the origin along the unit normal.
        offset: f64,
    },
    /// An axis-aligned box between two corners.
    Box {
        /// One corner.
        corner_a: DVec3,
        /// The opposite corner.
        corner_b: DVec3,
    },
    /// Triangles (a single triangle or a mesh), in object space.
    Mesh {
        /// The triangles.
        triangles: Vec<Triangle>,
    },
    /// A flat disc (POV-Ray `disc { center, normal, radius [, hole_radius] }`), two-sided.
    Disc {
        /// Centre.
        center: DVec3,
        /// Non-zero normal, not necessarily unit: the disc's geometric normal (it is seen from both sides).
        normal: DVec3,
        /// Outer radius (> 0).
        radius: f64,
        /// Radius of the concentric hole: 0 for none, otherwise `0 ≤ hole_radius < radius`. Points at
        /// `hole_radius ≤ |p − center| ≤ radius` belong to the disc, as in POV-Ray.
        hole_radius: f64,
    },
    /// A cylinder between two end points (POV-Ray `cylinder { base, cap, radius [open] }`); closed by end caps unless `open`.
    Cylinder {
        /// Centre of the first end.
        base: DVec3,
        /// Centre of the other end (≠ `base`).
        cap: DVec3,
        /// Radius (> 0).
        radius: f64,
        /// Whether the end caps are left out (POV-Ray's `open`): a tube, seen from inside through its mouths.
        open: bool,
    },
    /// A truncated cone (POV-Ray `cone { base, base_radius, cap, cap_radius [open] }`); closed by end caps unless `open`. One radius may be 0.
    Cone {
        /// Centre of the first end.
        base: DVec3,
        /// Radius at `base` (≥ 0; 0 makes `base` the apex).
        base_radius: f64,
        /// Centre of the other end (≠ `base`).
        cap: DVec3,
        /// Radius at `cap` (≥ 0, not 0 together with `base_radius`; equal radii give a cylinder).
        cap_radius: f64,
        /// Whether the end caps are left out (POV-Ray's `open`).
        open: bool,
    },
}

impl ShapeDescription {
    /// Why a disc, cylinder or cone cannot be built, if it cannot: non-finite values, a zero-length axis or
    /// normal, a radius ≤ 0 (cone radii < 0 or both 0), a hole at least as large as its disc. Front-ends call
    /// it with the place of the object in their file; [`super::build`] calls it again for any description.
    /// Spheres, planes, boxes and meshes are validated by the front-ends alone, as before (always `None`).
    #[must_use]
    pub fn problem(&self) -> Option<String> {
        let finite =
            |name: &str, v: DVec3| (!v.is_finite()).then(|| format!("{name} {v} is not finite"));
        let axis = |base: DVec3, cap: DVec3| {
            let length = (cap - base).length();
            (!(length > 0.0 && length.is_finite())).then(|| {
                format!(
                    "base {base} and cap {cap} must be distinct points (the axis has no length)"
                )
            })
        };
        match self {
            Self::Sphere { .. } | Self::Plane { .. } | Self::Box { .. } | Self::Mesh { .. } => None,
            Self::Disc {
                center,
                normal,
                radius,
                hole_radius,
            } => finite("center", *center)
                .or_else(|| finite("normal", *normal))
                .or_else(|| {
                    let length = normal.length();
                    (!(length > 0.0 && length.is_finite()))
                        .then(|| format!("the disc normal {normal} must be non-zero"))
                })
                .or_else(|| positive_radius("radius", *radius))
                .or_else(|| {
                    (!(*hole_radius >= 0.0 && hole_radius.is_finite())).then(|| {
                        format!("hole_radius must be a finite number ≥ 0, found {hole_radius}")
                    })
                })
                .or_else(|| {
                    (*hole_radius >= *radius).then(|| {
                        format!("hole_radius {hole_radius} must be smaller than radius {radius}")
                    })
                }),
            Self::Cylinder {
                base, cap, radius, ..
            } => finite("base", *base)
                .or_else(|| finite("cap", *cap))
                .or_else(|| axis(*base, *cap))
                .or_else(|| positive_radius("radius", *radius)),
            Self::Cone {
                base,
                base_radius,
                cap,
                cap_radius,
                ..
            } => finite("base", *base)
                .or_else(|| finite("cap", *cap))
                .or_else(|| axis(*base, *cap))
                .or_else(|| {
                    [("base_radius", base_radius), ("cap_radius", cap_radius)]
                        .into_iter()
                        .find(|(_, r)| !(**r >= 0.0 && r.is_finite()))
                        .map(|(name, r)| format!("{name} must be a finite number ≥ 0, found {r}"))
                })
                .or_else(|| {
                    (*base_radius == 0.0 && *cap_radius == 0.0).then(|| {
                        "a cone needs a positive base_radius or cap_radius, found both 0".to_owned()
                    })
                }),
        }
    }
}

impl ShapeDescription {
    /// Whether the shape can carry an area light: it can be sampled by area (spheres and ellipsoids, discs,
    /// boxes, triangles); planes, cylinders and cones cannot.
    #[must_use]
    pub fn can_emit(&self) -> bool {
        matches!(
            self,
            Self::Sphere { .. } | Self::Disc { .. } | Self::Box { .. } | Self::Mesh { .. }
        )
    }

    /// Short name of the shape kind, for diagnostics.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Sphere { .. } => "sphere",
            Self::Plane { .. } => "plane",
            Self::Box { .. } => "box",
            Self::Mesh { .. } => "mesh",
            Self::Disc { .. } => "disc",
            Self::Cylinder { .. } => "cylinder",
            Self::Cone { .. } => "cone",
        }
    }
}

fn positive_radius(name: &str, radius: f64) -> Option<String> {
    (!(radius > 0.0 && radius.is_finite()))
        .then(|| format!("{name} must be a finite number > 0, found {radius}"))
}

/// One object: a shape, its material and transform.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDescription {
    /// Optional name.
    pub name: Option<String>,
    /// Geometry.
    pub shape: ShapeDescription,
    /// Index into [`SceneDescription::materials`].
    pub material: usize,
    /// World-from-object transform.
    pub transform: Transform,
    /// Whether it blocks shadow rays.
    pub casts_shadows: bool,
    /// Radiance emitted from the front side of every primitive (Mitsuba's `area` emitter): the object
    /// becomes an [`AreaLight`](crate::lights::AreaLight). Only spheres, discs, boxes and meshes can emit
    /// (see [`ShapeDescription::can_emit`]). `None`: not an emitter. A colour, or a measured spectrum
    /// (blackbody, tabulated) with its colour.
    pub emission: Option<Spectrum>,
}

impl ObjectDescription {
    /// Why its emission cannot be used, if it cannot: a shape that cannot be sampled, or a radiance that is
    /// negative or not finite.
    #[must_use]
    pub fn emission_problem(&self) -> Option<String> {
        let radiance = self.emission.as_ref()?.rgb();
        if !self.shape.can_emit() {
            return Some(format!(
                "a {} cannot be an area light (emission needs a sphere, disc, box, triangle or mesh)",
                self.shape.kind_name()
            ));
        }
        let bad = |c: f32| !(c >= 0.0 && c.is_finite());
        (bad(radiance.r) || bad(radiance.g) || bad(radiance.b)).then(|| {
            format!(
                "emission must be finite and ≥ 0, found [{}, {}, {}]",
                radiance.r, radiance.g, radiance.b
            )
        })
    }
}

/// A complete scene, independent of the file format it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneDescription {
    /// The file it was read from.
    pub source: PathBuf,
    /// Camera.
    pub camera: CameraDescription,
    /// Render settings.
    pub settings: RenderSettings,
    /// Radiance of rays that escape.
    pub background: Rgb,
    /// Global ambient light for classic materials.
    pub ambient_light: Rgb,
    /// Named materials.
    pub materials: Vec<(String, Material)>,
    /// Objects.
    pub objects: Vec<ObjectDescription>,
    /// Lights: point and directional, and at most one environment ([`Light::Constant`] or
    /// [`Light::EnvironmentMap`]). Area lights are not listed here: they come from
    /// [`ObjectDescription::emission`] and are appended by [`super::build`].
    pub lights: Vec<Light>,
    /// Non-fatal remarks from the front-end (statements accepted although they change nothing), printed by
    /// the binary.
    pub warnings: Vec<String>,
}
