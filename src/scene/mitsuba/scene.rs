//! The format-level Mitsuba scene: every object the file declares, typed, with its values resolved (colours
//! as linear Rec.709 RGB the way Mitsuba's RGB variants compute them, numbers as f32/f64, transforms as 4×4
//! matrices in Mitsuba's right-handed convention, file names resolved against the scene's folder) and its
//! place in the file. It holds more than prism can render today; [`super::convert`] turns what it can into
//! a [`crate::scene::SceneDescription`] and names the rest.

use std::path::PathBuf;

use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3};

use super::xml::Location;
use crate::radiance::{MeasuredSpectrum, Rgb, Spectrum};

/// A whole scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct MitsubaScene {
    /// The file.
    pub source: PathBuf,
    /// The root's `version` attribute.
    pub version: String,
    /// The integrator (Mitsuba's default when absent is `path`).
    pub integrator: Option<Integrator>,
    /// Sensors in document order (Mitsuba renders the first).
    pub sensors: Vec<Sensor>,
    /// Shapes in document order.
    pub shapes: Vec<Shape>,
    /// Emitters not attached to a shape (point, directional, constant, envmap).
    pub emitters: Vec<Emitter>,
    /// BSDFs declared at the top level (with an `id`, referenced by shapes or not).
    pub bsdfs: Vec<Bsdf>,
    /// Textures declared at the top level.
    pub textures: Vec<Texture>,
}

/// `<integrator>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Integrator {
    /// Which integrator.
    pub kind: IntegratorKind,
    /// Longest path (Mitsuba's meaning: `1` = only directly visible emitters, `2` = direct lighting);
    /// `-1` is unlimited.
    pub max_depth: i32,
    /// Depth from which Russian roulette starts.
    pub rr_depth: i32,
    /// Whether directly visible emitters are hidden.
    pub hide_emitters: bool,
    /// Where it is declared.
    pub at: Location,
}

/// Integrators prism's tree holds.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegratorKind {
    /// `path`.
    Path,
    /// `direct` (its `emitter_samples`/`bsdf_samples`).
    Direct {
        /// Emitter samples per intersection.
        emitter_samples: u32,
        /// BSDF samples per intersection.
        bsdf_samples: u32,
    },
}

/// How `fov` maps onto the image (`fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// `x` (Mitsuba's default).
    X,
    /// `y`.
    Y,
    /// `diagonal`.
    Diagonal,
    /// `smaller`: x when the image is taller than wide, y otherwise.
    Smaller,
    /// `larger`.
    Larger,
}

/// `<sensor type="perspective">`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// Camera-to-world: the camera looks along local +z, local +y is up and local +x points to the left
    /// of the image (Mitsuba's `look_at`).
    pub to_world: DMat4,
    /// The horizontal field of view in degrees, as Mitsuba computes it (`parse_fov` in
    /// src/render/sensor.cpp) from `fov`/`fov_axis` or `focal_length` and the film's aspect ratio.
    pub x_fov_degrees: f64,
    /// `fov` as given.
    pub fov: Option<f64>,
    /// `fov_axis` as given (default `x`).
    pub fov_axis: FovAxis,
    /// `focal_length` in mm as given (default 50 mm when there is no `fov`).
    pub focal_length_mm: Option<f64>,
    /// Near clip distance (default 0.01).
    pub near_clip: f64,
    /// Far clip distance (default 10⁴).
    pub far_clip: f64,
    /// Principal point offsets (default 0).
    pub principal_point_offset: [f64; 2],
    /// The film.
    pub film: Film,
    /// The sampler.
    pub sampler: Sampler,
    /// Where it is declared.
    pub at: Location,
}

/// `<film type="hdrfilm">`.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    /// Width in pixels (default 768).
    pub width: u32,
    /// Height in pixels (default 576).
    pub height: u32,
    /// Crop window `(offset_x, offset_y, width, height)` when not the whole film.
    pub crop: Option<[u32; 4]>,
    /// `pixel_format` (default `rgb`).
    pub pixel_format: String,
    /// `component_format` (default `float16`).
    pub component_format: String,
    /// `file_format` (default `openexr`).
    pub file_format: String,
    /// `sample_border` (default false).
    pub sample_border: bool,
    /// The reconstruction filter (default Gaussian, σ = 0.5).
    pub rfilter: ReconstructionFilter,
    /// Where it is declared.
    pub at: Location,
}

/// `<rfilter>`.
#[derive(Clone, Debug, PartialEq)]
pub struct ReconstructionFilter {
    /// Which filter.
    pub kind: FilterKind,
    /// Where it is declared (the film's place for the default).
    pub at: Location,
}

/// Reconstruction filters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilterKind {
    /// `box` (one pixel wide).
    Box,
    /// `tent` (radius 1 pixel).
    Tent,
    /// `gaussian` with its standard deviation in pixels (default 0.5).
    Gaussian {
        /// σ in pixels.
        stddev: f64,
    },
}

/// `<sampler>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampler {
    /// The plugin (`independent`, `stratified`, `multijitter`, `orthogonal`, `ldsampler`).
    pub kind: String,
    /// `jitter` of the stratified samplers (default true; always true for the others).
    pub jitter: bool,
    /// Samples per pixel (default 4).
    pub sample_count: u32,
    /// Seed (default 0).
    pub seed: u32,
    /// Where it is declared (the sensor's place for the default).
    pub at: Location,
}

/// A colour-valued parameter: a constant, a measured spectrum or a texture.
#[derive(Clone, Debug, PartialEq)]
pub enum ColorParam {
    /// A constant linear Rec.709 colour.
    Value(Rgb),
    /// A measured spectrum (a `λ:v` list — for emitters, a conductor's `eta`/`k` and reflectances — or a
    /// blackbody, for emitters) with the colour Mitsuba's RGB variants make of it; spectral mode evaluates
    /// the curve.
    Measured(Arc<MeasuredSpectrum>),
    /// A texture.
    Texture(Box<Texture>),
}

impl ColorParam {
    /// The constant this parameter holds, as a scene spectrum; `None` for a texture.
    #[must_use]
    pub fn spectrum(&self) -> Option<Spectrum> {
        match self {
            Self::Value(rgb) => Some(Spectrum::Rgb(*rgb)),
            Self::Measured(m) => Some(Spectrum::Measured(Arc::clone(m))),
            Self::Texture(_) => None,
        }
    }
}

/// A scalar parameter (roughness): a constant or a texture.
#[derive(Clone, Debug, PartialEq)]
pub enum FloatParam {
    /// A constant.
    Value(f32),
    /// A texture (its luminance is used).
    Texture(Box<Texture>),
}

/// `<texture>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Which texture.
    pub kind: TextureKind,
    /// Its `id`.
    pub id: Option<String>,
    /// Where it is declared.
    pub at: Location,
}

/// Textures.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureKind {
    /// `checkerboard`: in the `to_uv`-mapped coordinates, `color0` where the fractional parts of u and v
    /// are both ≤ ½ or both > ½, else `color1` (src/textures/checkerboard.cpp: the unit square holds 2×2
    /// cells).
    Checkerboard {
        /// Default 0.4.
        color0: ColorParam,
        /// Default 0.2.
        color1: ColorParam,
        /// 2-D affine map applied to the shape's uv.
        to_uv: DMat3,
    },
    /// `bitmap` (src/textures/bitmap.cpp): the texel at `uv · resolution − ½` of the `to_uv`-mapped uv,
    /// the image's top row at v = 0 (no flip: on a `rectangle`, whose v runs up, the picture is upside
    /// down; OBJ meshes flip their v by default, which makes their images upright); 8-bit images are
    /// sRGB-decoded unless `raw`.
    Bitmap {
        /// The image, resolved against the scene's folder.
        filename: PathBuf,
        /// `filter_type`: `bilinear` (default) or `nearest`.
        filter_type: String,
        /// `wrap_mode`: `repeat` (default), `mirror` or `clamp`.
        wrap_mode: String,
        /// `raw`: no sRGB decoding of 8-bit images (default false).
        raw: bool,
        /// 2-D affine map applied to the shape's uv.
        to_uv: DMat3,
    },
}

/// Microfacet distributions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    /// Beckmann (Mitsuba's default).
    Beckmann,
    /// GGX / Trowbridge–Reitz.
    Ggx,
}

/// Roughness of a microfacet BSDF.
#[derive(Clone, Debug, PartialEq)]
pub struct Roughness {
    /// The distribution.
    pub distribution: Distribution,
    /// α along the tangent (`alpha` or `alpha_u`; default 0.1).
    pub alpha_u: FloatParam,
    /// α along the bitangent (`alpha` or `alpha_v`).
    pub alpha_v: FloatParam,
    /// `sample_visible` (default true).
    pub sample_visible: bool,
}

/// `<bsdf>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bsdf {
    /// Which BSDF.
    pub kind: BsdfKind,
    /// Its `id`.
    pub id: Option<String>,
    /// Where it is declared.
    pub at: Location,
}

/// BSDFs with every parameter Mitsuba has for them (defaults resolved).
#[derive(Clone, Debug, PartialEq)]
pub enum BsdfKind {
    /// `diffuse`.
    Diffuse {
        /// Default 0.5.
        reflectance: ColorParam,
    },
    /// `conductor` (default `material="none"`: eta 0, k 1, a perfect mirror).
    Conductor {
        /// Real part of the index (RGB; from `eta` or the `material` preset).
        eta: ColorParam,
        /// Imaginary part.
        k: ColorParam,
        /// `material` as named, if any.
        material: Option<String>,
        /// Default 1.
        specular_reflectance: ColorParam,
    },
    /// `roughconductor`.
    RoughConductor {
        /// The microfacet roughness.
        roughness: Roughness,
        /// Real part of the index.
        eta: ColorParam,
        /// Imaginary part.
        k: ColorParam,
        /// `material` as named, if any.
        material: Option<String>,
        /// Default 1.
        specular_reflectance: ColorParam,
    },
    /// `dielectric` (defaults `int_ior` bk7 1.5046, `ext_ior` air 1.000277).
    Dielectric {
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
        /// Default 1.
        specular_reflectance: ColorParam,
        /// Default 1.
        specular_transmittance: ColorParam,
    },
    /// `roughdielectric`.
    RoughDielectric {
        /// The microfacet roughness.
        roughness: Roughness,
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
        /// Default 1.
        specular_reflectance: ColorParam,
        /// Default 1.
        specular_transmittance: ColorParam,
    },
    /// `thindielectric`.
    ThinDielectric {
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
        /// Default 1.
        specular_reflectance: ColorParam,
        /// Default 1.
        specular_transmittance: ColorParam,
    },
    /// `plastic` (defaults `int_ior` polypropylene 1.49, `ext_ior` air).
    Plastic {
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
        /// Default 0.5.
        diffuse_reflectance: ColorParam,
        /// Default 1.
        specular_reflectance: ColorParam,
        /// `nonlinear` (default false).
        nonlinear: bool,
    },
    /// `roughplastic` (isotropic `alpha` only, as in Mitsuba).
    RoughPlastic {
        /// The microfacet roughness (`alpha_u == alpha_v`).
        roughness: Roughness,
        /// Interior index.
        int_ior: f32,
        /// Exterior index.
        ext_ior: f32,
        /// Default 0.5.
        diffuse_reflectance: ColorParam,
        /// Default 1.
        specular_reflectance: ColorParam,
        /// `nonlinear` (default false).
        nonlinear: bool,
    },
    /// `twosided`: `front` on both sides, or `front` on the front and `back` on the back.
    TwoSided {
        /// The front BSDF.
        front: Box<Bsdf>,
        /// The back BSDF when it differs.
        back: Option<Box<Bsdf>>,
        /// `allow_transmission` (default false): nested BSDFs may transmit.
        allow_transmission: bool,
    },
}

impl BsdfKind {
    /// The plugin name.
    #[must_use]
    pub fn plugin(&self) -> &'static str {
        match self {
            Self::Diffuse { .. } => "diffuse",
            Self::Conductor { .. } => "conductor",
            Self::RoughConductor { .. } => "roughconductor",
            Self::Dielectric { .. } => "dielectric",
            Self::RoughDielectric { .. } => "roughdielectric",
            Self::ThinDielectric { .. } => "thindielectric",
            Self::Plastic { .. } => "plastic",
            Self::RoughPlastic { .. } => "roughplastic",
            Self::TwoSided { .. } => "twosided",
        }
    }
}

/// `<emitter>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    /// Which emitter.
    pub kind: EmitterKind,
    /// `sampling_weight` (default 1).
    pub sampling_weight: f32,
    /// Its `id`.
    pub id: Option<String>,
    /// Where it is declared.
    pub at: Location,
}

/// Emitters, in Mitsuba's units.
#[derive(Clone, Debug, PartialEq)]
pub enum EmitterKind {
    /// `point`: radiant intensity (W/sr) from `position` (or the origin of `to_world`), falling off with
    /// the inverse square of the distance.
    Point {
        /// World position.
        position: DVec3,
        /// Intensity.
        intensity: Spectrum,
    },
    /// `directional`: irradiance (W/m²) on a surface facing the light, arriving along `direction`.
    Directional {
        /// Unit direction the light travels in (`direction`, or local +z of `to_world`).
        direction: DVec3,
        /// Irradiance.
        irradiance: Spectrum,
    },
    /// `area` (on a shape): radiance (W/m²/sr) leaving the shape's front side.
    Area {
        /// Radiance.
        radiance: ColorParam,
    },
    /// `constant`: radiance arriving from every direction.
    Constant {
        /// Radiance.
        radiance: Spectrum,
    },
    /// `envmap`: radiance from a latitude–longitude image. Mitsuba maps a direction `d` in the emitter's
    /// local frame (`to_world`⁻¹ applied to the world direction toward the environment) to
    /// `u = atan2(d.x, −d.z)/2π`, `v = acos(d.y)/π` (src/emitters/envmap.cpp, `direction_to_uv`): +y is
    /// the top row, the image's left edge looks along −z and u = ¼ along +x. Columns are texel-centred in u
    /// (periodic), rows align-cornered in v (row 0 exactly at the +y pole, the last row at −y); lookups are
    /// bilinear.
    EnvMap {
        /// The image (EXR or other), resolved against the scene's folder.
        filename: PathBuf,
        /// `scale` (default 1).
        scale: f32,
        /// Emitter-to-world.
        to_world: DMat4,
        /// `mis_compensation` (default false).
        mis_compensation: bool,
    },
}

impl EmitterKind {
    /// The plugin name.
    #[must_use]
    pub fn plugin(&self) -> &'static str {
        match self {
            Self::Point { .. } => "point",
            Self::Directional { .. } => "directional",
            Self::Area { .. } => "area",
            Self::Constant { .. } => "constant",
            Self::EnvMap { .. } => "envmap",
        }
    }
}

/// `<shape>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Which shape.
    pub kind: ShapeKind,
    /// Object-to-world (identity by default).
    pub to_world: DMat4,
    /// `flip_normals` (default false).
    pub flip_normals: bool,
    /// Its BSDF; `None` means Mitsuba's default, `diffuse` with reflectance 0.5.
    pub bsdf: Option<Bsdf>,
    /// An attached area emitter.
    pub emitter: Option<Emitter>,
    /// Its `id`.
    pub id: Option<String>,
    /// Where it is declared.
    pub at: Location,
}

/// Shapes with Mitsuba's definitions.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// `sphere`: `center` (default origin) and `radius` (default 1), then `to_world`
    /// (Mitsuba: `to_world · translate(center) · scale(radius)`).
    Sphere {
        /// Centre before `to_world`.
        center: DVec3,
        /// Radius before `to_world`.
        radius: f64,
    },
    /// `rectangle`: the square [−1, 1]² in the z = 0 plane, normal +z, uv (0, 0) at (−1, −1) and (1, 1)
    /// at (1, 1); two triangles (v1 v2 v0) and (v1 v3 v2) with v0 = (−1, −1), v1 = (1, −1), v2 = (−1, 1),
    /// v3 = (1, 1) (src/shapes/rectangle.cpp).
    Rectangle,
    /// `cube`: [−1, 1]³ as 12 triangles with flat outward normals, each face's uv spanning [0, 1]²
    /// (src/shapes/cube.cpp).
    Cube,
    /// `disk`: the unit disk in the z = 0 plane, normal +z (src/shapes/disk.cpp).
    Disk,
    /// `obj`: a Wavefront OBJ mesh.
    Obj {
        /// The file, resolved against the scene's folder.
        filename: PathBuf,
        /// `face_normals`: ignore the file's normals (default false).
        face_normals: bool,
        /// `flip_tex_coords`: v ↦ 1 − v (default true for OBJ).
        flip_tex_coords: bool,
    },
    /// `ply`: a PLY mesh.
    Ply {
        /// The file, resolved against the scene's folder.
        filename: PathBuf,
        /// `face_normals` (default false).
        face_normals: bool,
        /// `flip_tex_coords` (default false for PLY).
        flip_tex_coords: bool,
    },
}

impl ShapeKind {
    /// The plugin name.
    #[must_use]
    pub fn plugin(&self) -> &'static str {
        match self {
            Self::Sphere { .. } => "sphere",
            Self::Rectangle => "rectangle",
            Self::Cube => "cube",
            Self::Disk => "disk",
            Self::Obj { .. } => "obj",
            Self::Ply { .. } => "ply",
        }
    }
}
