//! The native scene format, TOML. Every value is validated as it is read, so that an unknown key, a wrong
//! type or an impossible value (negative radius, NaN, zero-length direction) is reported with the file, line
//! and column where it stands. See README.md ("Scene format") for the full reference.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use glam::{DAffine3, DMat3, DVec3, Vec3};
use serde::Deserialize;
use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{self, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

use super::description::{
    CameraDescription, ObjectDescription, RenderSettings, SceneDescription, ShapeDescription,
};
use super::error::{SceneError, line_and_column};
use super::obj;
use crate::camera::{Camera, FovAxis};
use crate::lights::{Attenuation, ConstantEnvironment, DirectionalLight, Light, PointLight};
use crate::materials::dispersion::{
    Dispersion, DispersionPreset, Sellmeier, dispersion_preset, dispersion_preset_names,
};
use crate::materials::{
    ClassicMaterial, Conductor, ConductorFresnel, Dielectric, Interior, InteriorAttenuation,
    Lambertian, Material, Reflection, SurfaceColor, Texture,
};
use crate::math::Transform;
use crate::radiance::Rgb;
use crate::radiance::spectral::light_spectrum::{
    StandardIlluminant, blackbody_light, unit_luminance,
};
use crate::radiance::spectral::reflectance_spectrum::{measured_coefficient, measured_reflectance};
use crate::radiance::spectral::{SpectralCurve, Spectrum, TabulatedSpectrum};
use crate::reconstruction_filter::ReconstructionFilter;
use crate::shapes::Triangle;

/// Reads and validates a TOML scene file.
pub fn load_file(path: &Path) -> Result<SceneDescription, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

/// Parses TOML scene text; `path` names the file in errors and anchors relative mesh paths.
pub fn parse(text: &str, path: &Path) -> Result<SceneDescription, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|error| {
        let (line, column) = error
            .span()
            .map_or((1, 1), |span| line_and_column(text, span.start));
        SceneError::Invalid {
            path: path.to_owned(),
            line,
            column,
            message: error.message().trim().to_owned(),
        }
    })?;
    let context = Context { text, path };
    file.into_description(&context)
}

/// Where spans are resolved.
struct Context<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Context<'_> {
    fn error<T>(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, SceneError> {
        let (line, column) = line_and_column(self.text, span.start);
        Err(SceneError::Invalid {
            path: self.path.to_owned(),
            line,
            column,
            message: message.into(),
        })
    }
}

// ---------------------------------------------------------------------------------------------------------
// Validated scalar and vector values. Each rejects bad input inside `Deserialize`, so the TOML reader attaches
// the value's position to the error.

/// A finite number.
#[derive(Clone, Copy, Debug)]
struct Finite(f32);

/// A finite number > 0.
#[derive(Clone, Copy, Debug)]
struct Positive(f32);

/// A finite number ≥ 0.
#[derive(Clone, Copy, Debug)]
struct NonNegative(f32);

/// A number in [0, 1].
#[derive(Clone, Copy, Debug)]
struct UnitInterval(f32);

/// Three finite numbers.
#[derive(Clone, Copy, Debug)]
struct Vector([f32; 3]);

/// Three finite numbers, not all zero.
#[derive(Clone, Copy, Debug)]
struct Direction([f32; 3]);

/// A colour: three numbers ≥ 0, or one number for grey.
#[derive(Clone, Copy, Debug)]
struct Color([f32; 3]);

/// A scale: one positive number, or three non-zero numbers.
#[derive(Clone, Copy, Debug)]
struct ScaleValue([f32; 3]);

fn number_from_f64<E: de::Error>(value: f64) -> Result<f32, E> {
    if !value.is_finite() {
        return Err(E::custom(format!(
            "expected a finite number, found {value}"
        )));
    }
    let narrowed = value as f32;
    if !narrowed.is_finite() {
        return Err(E::custom(format!("number {value} is out of range")));
    }
    Ok(narrowed)
}

struct NumberVisitor;

impl Visitor<'_> for NumberVisitor {
    type Value = f32;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f32, E> {
        number_from_f64(v)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f32, E> {
        number_from_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f32, E> {
        number_from_f64(v as f64)
    }
}

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NumberVisitor).map(Self)
    }
}

/// Reads a number and keeps it only if `valid` holds; otherwise the error says what was `expected`.
fn checked_number<'de, D: Deserializer<'de>>(
    d: D,
    valid: fn(f32) -> bool,
    expected: &str,
) -> Result<f32, D::Error> {
    let v = d.deserialize_any(NumberVisitor)?;
    if valid(v) {
        Ok(v)
    } else {
        Err(de::Error::custom(format!("expected {expected}, found {v}")))
    }
}

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_number(d, |v| v > 0.0, "a positive number").map(Self)
    }
}

impl<'de> Deserialize<'de> for NonNegative {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_number(d, |v| v >= 0.0, "a number ≥ 0").map(Self)
    }
}

impl<'de> Deserialize<'de> for UnitInterval {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_number(d, |v| (0.0..=1.0).contains(&v), "a number between 0 and 1").map(Self)
    }
}

/// An index of refraction: a positive number, or the name of a dispersive medium (`"bk7"`, `"diamond"`,
/// …; [`crate::materials::dispersion::dispersion_preset`]).
#[derive(Clone, Copy, Debug)]
enum IorEntry {
    Value(f32),
    Preset(&'static DispersionPreset),
}

struct IorVisitor;

impl Visitor<'_> for IorVisitor {
    type Value = IorEntry;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a positive number or the name of a dispersive medium")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<IorEntry, E> {
        let v = number_from_f64(v)?;
        if v > 0.0 {
            Ok(IorEntry::Value(v))
        } else {
            Err(E::custom(format!("expected a positive number, found {v}")))
        }
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<IorEntry, E> {
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<IorEntry, E> {
        self.visit_f64(v as f64)
    }
    fn visit_str<E: de::Error>(self, name: &str) -> Result<IorEntry, E> {
        dispersion_preset(name)
            .map(IorEntry::Preset)
            .ok_or_else(|| {
                E::custom(format!(
                    "unknown medium \"{name}\"; expected a number or one of: {}",
                    dispersion_preset_names().join(", ")
                ))
            })
    }
}

impl<'de> Deserialize<'de> for IorEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(IorVisitor)
    }
}

/// `dispersion = { abbe = V }`, `{ sellmeier = { b = [...], c_um2 = [...] } }`, `{ cauchy = { a, b_um2 } }`
/// or `{ povray_ratio = D }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum DispersionEntry {
    Abbe(Positive),
    Sellmeier(SellmeierEntry),
    Cauchy(CauchyEntry),
    PovrayRatio(Positive),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SellmeierEntry {
    b: Vec<Finite>,
    c_um2: Vec<NonNegative>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CauchyEntry {
    a: Positive,
    b_um2: Finite,
}

/// The index and dispersion of an interior from its `ior` and `dispersion` keys (`default_ior` when
/// neither gives an index).
fn interior_index(
    ior: Option<Spanned<IorEntry>>,
    dispersion: Option<Spanned<DispersionEntry>>,
    default_ior: Option<f32>,
    material_span: std::ops::Range<usize>,
    context: &Context,
) -> Result<(f32, Option<Dispersion>), SceneError> {
    let Some(dispersion) = dispersion else {
        return match (ior.map(Spanned::into_inner), default_ior) {
            (Some(IorEntry::Value(v)), _) => Ok((v, None)),
            (Some(IorEntry::Preset(preset)), _) => {
                let law = Dispersion::Sellmeier(preset.sellmeier);
                Ok((law.reference_ior(1.0), Some(law)))
            }
            (None, Some(v)) => Ok((v, None)),
            (None, None) => context.error(
                material_span,
                "a dielectric needs ior (a number or a medium's name) or dispersion = { sellmeier | cauchy }",
            ),
        };
    };
    let span = dispersion.span();
    let nominal = match ior.as_ref().map(|i| (i.span(), *i.get_ref())) {
        Some((ior_span, IorEntry::Preset(preset))) => {
            return context.error(
                ior_span,
                format!(
                    "\"{}\" already gives the index at every wavelength; give ior as a number to use dispersion",
                    preset.name
                ),
            );
        }
        Some((_, IorEntry::Value(v))) => Some(v),
        None => None,
    };
    let law = match dispersion.into_inner() {
        DispersionEntry::Abbe(abbe) => {
            let Some(ior_d) = nominal else {
                return context.error(
                    span,
                    "an Abbe number needs ior = n_d (the index at 587.56 nm)",
                );
            };
            Dispersion::from_abbe(ior_d, abbe.0)
        }
        DispersionEntry::PovrayRatio(ratio) => {
            let Some(_) = nominal else {
                return context.error(span, "povray_ratio needs ior (the index at 555 nm)");
            };
            Dispersion::PovRayRatio(ratio.0)
        }
        DispersionEntry::Sellmeier(entry) => {
            if nominal.is_some() {
                return context.error(
                    span,
                    "a Sellmeier law gives the index itself; leave out ior",
                );
            }
            if entry.b.len() != entry.c_um2.len() || entry.b.is_empty() || entry.b.len() > 4 {
                return context.error(
                    span,
                    "expected b and c_um2 of the same length, 1 to 4 terms",
                );
            }
            let mut law = Sellmeier {
                b: [0.0; 4],
                c_um2: [0.0; 4],
            };
            for (i, (b, c)) in entry.b.iter().zip(&entry.c_um2).enumerate() {
                law.b[i] = b.0;
                law.c_um2[i] = c.0;
            }
            // The index must be real and above 0 over the whole sampled range (no resonance inside it).
            let valid = (360..=830).all(|nm| {
                let lambda2 = (nm as f32 * 1e-3).powi(2);
                law.c_um2.iter().all(|&c| (lambda2 - c).abs() > 1e-6) && law.ior_at(nm as f32) > 0.0
            });
            if !valid {
                return context.error(
                    span,
                    "this Sellmeier law has a resonance or no real index between 360 and 830 nm",
                );
            }
            Dispersion::Sellmeier(law)
        }
        DispersionEntry::Cauchy(entry) => {
            if nominal.is_some() {
                return context.error(span, "a Cauchy law gives the index itself; leave out ior");
            }
            let law = Dispersion::Cauchy {
                a: entry.a.0,
                b_um2: entry.b_um2.0,
            };
            if law.ior_at(1.0, 360.0) <= 0.0 || law.ior_at(1.0, 830.0) <= 0.0 {
                return context.error(
                    span,
                    "this Cauchy law has no positive index between 360 and 830 nm",
                );
            }
            law
        }
    };
    Ok((law.reference_ior(nominal.unwrap_or(1.0)), Some(law)))
}

/// Reads either one number (when `allow_scalar`) or an array of exactly three.
struct TripleVisitor {
    allow_scalar: bool,
    what: &'static str,
}

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = [f32; 3];
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.what)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<[f32; 3], E> {
        if !self.allow_scalar {
            return Err(E::invalid_type(de::Unexpected::Float(v), &self));
        }
        let x = number_from_f64(v)?;
        Ok([x, x, x])
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<[f32; 3], E> {
        if !self.allow_scalar {
            return Err(E::invalid_type(de::Unexpected::Signed(v), &self));
        }
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<[f32; 3], E> {
        self.visit_i64(v as i64)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f32; 3], A::Error> {
        let mut values = [0.0f32; 3];
        for (i, value) in values.iter_mut().enumerate() {
            let Some(Finite(x)) = seq.next_element::<Finite>()? else {
                return Err(de::Error::invalid_length(i, &self));
            };
            *value = x;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::custom(format!(
                "too many components: expected {}",
                self.what
            )));
        }
        Ok(values)
    }
}

impl<'de> Deserialize<'de> for Vector {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(TripleVisitor {
            allow_scalar: false,
            what: "an array of 3 numbers [x, y, z]",
        })
        .map(Self)
    }
}

impl<'de> Deserialize<'de> for Direction {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = d.deserialize_any(TripleVisitor {
            allow_scalar: false,
            what: "a direction [x, y, z]",
        })?;
        if v.iter().all(|&c| c == 0.0) {
            return Err(de::Error::custom(
                "expected a non-zero direction, found [0, 0, 0]",
            ));
        }
        Ok(Self(v))
    }
}

impl<'de> Deserialize<'de> for Color {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = d.deserialize_any(TripleVisitor {
            allow_scalar: true,
            what: "a colour: [r, g, b] or one number",
        })?;
        if v.iter().any(|&c| c < 0.0) {
            return Err(de::Error::custom(format!(
                "colour components must be ≥ 0, found {v:?}"
            )));
        }
        Ok(Self(v))
    }
}

impl<'de> Deserialize<'de> for ScaleValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = d.deserialize_any(TripleVisitor {
            allow_scalar: true,
            what: "a scale: one number or [x, y, z]",
        })?;
        if v.contains(&0.0) {
            return Err(de::Error::custom(format!(
                "a scale factor of 0 collapses the object, found {v:?}"
            )));
        }
        Ok(Self(v))
    }
}

impl Vector {
    fn vec3(self) -> Vec3 {
        Vec3::from_array(self.0)
    }
    fn dvec3(self) -> DVec3 {
        self.vec3().as_dvec3()
    }
}

impl Direction {
    fn vec3(self) -> Vec3 {
        Vec3::from_array(self.0)
    }
}

impl Color {
    fn rgb(self) -> Rgb {
        Rgb::from_array(self.0)
    }
}

// ---------------------------------------------------------------------------------------------------------
// The file's structure.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Spanned<CameraSection>,
    #[serde(default)]
    render: RenderSection,
    background: Option<Color>,
    ambient_light: Option<Color>,
    #[serde(default)]
    material: BTreeMap<String, Spanned<MaterialEntry>>,
    #[serde(default)]
    sphere: Vec<Spanned<SphereEntry>>,
    #[serde(default)]
    plane: Vec<Spanned<PlaneEntry>>,
    #[serde(default, rename = "box")]
    boxes: Vec<Spanned<BoxEntry>>,
    #[serde(default)]
    disc: Vec<Spanned<DiscEntry>>,
    #[serde(default)]
    cylinder: Vec<Spanned<CylinderEntry>>,
    #[serde(default)]
    cone: Vec<Spanned<ConeEntry>>,
    #[serde(default)]
    triangle: Vec<Spanned<TriangleEntry>>,
    #[serde(default)]
    mesh: Vec<Spanned<MeshEntry>>,
    #[serde(default)]
    point_light: Vec<PointLightEntry>,
    #[serde(default)]
    directional_light: Vec<DirectionalLightEntry>,
    environment: Option<Spanned<EnvironmentEntry>>,
}

/// `[environment]`: a constant radiance or an equirectangular EXR map (Mitsuba's `constant` / `envmap`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvironmentEntry {
    radiance: Option<Color>,
    file: Option<Spanned<String>>,
    #[serde(default)]
    scale: Option<Spanned<NonNegative>>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSection {
    position: Vector,
    look_at: Spanned<Vector>,
    #[serde(default = "default_up")]
    up: Spanned<Direction>,
    #[serde(default = "default_fov")]
    fov: Spanned<Positive>,
    #[serde(default)]
    fov_axis: FovAxisName,
    #[serde(default = "default_width")]
    width: Spanned<u32>,
    #[serde(default = "default_height")]
    height: Spanned<u32>,
}

fn default_up() -> Spanned<Direction> {
    Spanned::new(0..0, Direction([0.0, 1.0, 0.0]))
}
fn default_fov() -> Spanned<Positive> {
    Spanned::new(0..0, Positive(45.0))
}
fn default_width() -> Spanned<u32> {
    Spanned::new(0..0, RenderSettings::default().width)
}
fn default_height() -> Spanned<u32> {
    Spanned::new(0..0, RenderSettings::default().height)
}

#[derive(Deserialize, Default, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum FovAxisName {
    #[default]
    Vertical,
    Horizontal,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RenderSection {
    spp: Option<Spanned<u32>>,
    max_depth: Option<Spanned<u32>>,
    cutoff: Option<NonNegative>,
    seed: Option<u64>,
    filter: Option<FilterEntry>,
    integrator: Option<IntegratorEntry>,
}

/// `integrator = "whitted" | "path"`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum IntegratorEntry {
    Whitted,
    Path,
}

/// `filter = "box" | "tent" | "gaussian"` (Mitsuba's definitions and default sizes).
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum FilterEntry {
    Box,
    Tent,
    Gaussian,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum MaterialEntry {
    Classic(Box<ClassicEntry>),
    Lambertian(LambertianEntry),
    Mirror(MirrorEntry),
    Conductor(Spanned<ConductorEntry>),
    Dielectric(DielectricEntry),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PigmentEntry {
    color: Option<Color>,
    checker: Option<CheckerEntry>,
    /// A measured reflectance `[[nm, value], …]` (Lambertian albedos only).
    #[serde(default)]
    tabulated: Option<TablePoints<UnitInterval>>,
    #[serde(default)]
    filter: Option<UnitInterval>,
    #[serde(default)]
    transmit: Option<UnitInterval>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerEntry {
    even: Color,
    odd: Color,
    #[serde(default)]
    transform: Vec<TransformStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReflectionEntry {
    #[serde(default)]
    min: Option<Color>,
    max: Color,
    #[serde(default)]
    fresnel: bool,
    #[serde(default)]
    falloff: Option<Positive>,
    #[serde(default)]
    exponent: Option<Positive>,
    #[serde(default)]
    metallic: Option<NonNegative>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InteriorEntry {
    #[serde(default)]
    ior: Option<Spanned<IorEntry>>,
    #[serde(default)]
    dispersion: Option<Spanned<DispersionEntry>>,
    #[serde(default)]
    fade_distance: Option<Positive>,
    #[serde(default)]
    fade_power: Option<NonNegative>,
    #[serde(default)]
    fade_color: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ClassicEntry {
    pigment: Spanned<PigmentEntry>,
    ambient: Option<Color>,
    emission: Option<Color>,
    diffuse: Option<NonNegative>,
    brilliance: Option<Positive>,
    phong: Option<NonNegative>,
    phong_size: Option<Positive>,
    specular: Option<NonNegative>,
    roughness: Option<Positive>,
    metallic: Option<NonNegative>,
    reflection: Option<ReflectionEntry>,
    #[serde(default)]
    conserve_energy: bool,
    interior: Option<InteriorEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LambertianEntry {
    albedo: Spanned<PigmentEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MirrorEntry {
    #[serde(default)]
    reflectance: Option<MirrorReflectanceEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConductorEntry {
    /// Real part of the index (RGB), with `k`.
    #[serde(default)]
    eta: Option<Spanned<Color>>,
    /// Extinction coefficient (RGB), with `eta`.
    #[serde(default)]
    k: Option<Spanned<Color>>,
    /// Or one of Mitsuba 3's named conductors ("Au", "Ag", "Cu", "Al", …): measured spectra of `eta` and
    /// `k`, evaluated per wavelength in spectral mode ([`crate::bsdf::conductor_presets`]).
    #[serde(default)]
    metal: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DielectricEntry {
    #[serde(default)]
    ior: Option<Spanned<IorEntry>>,
    #[serde(default)]
    dispersion: Option<Spanned<DispersionEntry>>,
    #[serde(default)]
    absorption: Option<AbsorptionEntry>,
}

/// The points `[[nm, value], …]` of a material's tabulated spectrum, each located for errors.
type TablePoints<V> = Spanned<Vec<Spanned<(Positive, V)>>>;

/// `{ tabulated = [[nm, value], …] }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TabulatedEntry<V> {
    tabulated: TablePoints<V>,
}

/// A colour (`[r, g, b]` or one number) or `{ tabulated = [[nm, value], …] }` with values `V`: a
/// dielectric's `absorption` (values ≥ 0), a mirror's `reflectance` (values in [0, 1]).
enum ColorOrTable<V> {
    Color(Color),
    Tabulated(TablePoints<V>),
}

struct ColorOrTableVisitor<V> {
    what: &'static str,
    values: std::marker::PhantomData<V>,
}

impl<'de, V: Deserialize<'de>> Visitor<'de> for ColorOrTableVisitor<V> {
    type Value = ColorOrTable<V>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{}: [r, g, b], one number, or {{ tabulated = [[nm, value], ...] }}",
            self.what
        )
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<ColorOrTable<V>, E> {
        Color::deserialize(v.into_deserializer()).map(ColorOrTable::Color)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<ColorOrTable<V>, E> {
        Color::deserialize(v.into_deserializer()).map(ColorOrTable::Color)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<ColorOrTable<V>, E> {
        Color::deserialize(v.into_deserializer()).map(ColorOrTable::Color)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<ColorOrTable<V>, A::Error> {
        Color::deserialize(SeqAccessDeserializer::new(seq)).map(ColorOrTable::Color)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<ColorOrTable<V>, A::Error> {
        TabulatedEntry::<V>::deserialize(MapAccessDeserializer::new(map))
            .map(|entry| ColorOrTable::Tabulated(entry.tabulated))
    }
}

/// A dielectric's `absorption`: a coefficient per channel or `{ tabulated = [[nm, σ ≥ 0], …] }`.
struct AbsorptionEntry(ColorOrTable<NonNegative>);

impl<'de> Deserialize<'de> for AbsorptionEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ColorOrTableVisitor {
            what: "an absorption coefficient",
            values: std::marker::PhantomData,
        })
        .map(Self)
    }
}

/// A mirror's `reflectance`: a colour or `{ tabulated = [[nm, reflectance in 0..1], …] }`.
struct MirrorReflectanceEntry(ColorOrTable<UnitInterval>);

impl<'de> Deserialize<'de> for MirrorReflectanceEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ColorOrTableVisitor {
            what: "a reflectance",
            values: std::marker::PhantomData,
        })
        .map(Self)
    }
}

/// A material's tabulated spectrum (`what` names it in errors): at least two points, wavelengths
/// increasing; each value already checked as it was read.
fn material_table<V>(
    points: TablePoints<V>,
    value_of: impl Fn(&V) -> f32,
    what: &str,
    context: &Context,
) -> Result<TabulatedSpectrum, SceneError> {
    let span = points.span();
    let points = points.into_inner();
    if points.len() < 2 {
        return context.error(
            span,
            format!(
                "a tabulated {what} needs at least two points [nm, value], found {}",
                points.len()
            ),
        );
    }
    let mut wavelengths = Vec::with_capacity(points.len());
    let mut values = Vec::with_capacity(points.len());
    for point in &points {
        let (Positive(nm), value) = point.get_ref();
        if let Some(&previous) = wavelengths.last()
            && *nm <= previous
        {
            return context.error(
                point.span(),
                format!(
                    "the wavelengths of a tabulated {what} must increase, found {nm} nm after {previous} nm"
                ),
            );
        }
        wavelengths.push(*nm);
        values.push(value_of(value));
    }
    match TabulatedSpectrum::new(&wavelengths, &values) {
        Ok(table) => Ok(table),
        Err(error) => context.error(span, format!("bad tabulated {what}: {error}")),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum TransformStep {
    Translate(Vector),
    Rotate(Vector),
    Scale(ScaleValue),
    Matrix([Finite; 12]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereEntry {
    center: Vector,
    radius: Positive,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneEntry {
    normal: Direction,
    #[serde(default)]
    offset: Option<Finite>,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxEntry {
    min: Vector,
    max: Vector,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DiscEntry {
    center: Vector,
    normal: Direction,
    radius: Positive,
    #[serde(default)]
    hole_radius: Option<Spanned<NonNegative>>,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CylinderEntry {
    base: Vector,
    cap: Spanned<Vector>,
    radius: Positive,
    #[serde(default)]
    open: bool,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConeEntry {
    base: Vector,
    base_radius: NonNegative,
    cap: Spanned<Vector>,
    cap_radius: Spanned<NonNegative>,
    #[serde(default)]
    open: bool,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TriangleEntry {
    vertices: [Vector; 3],
    normals: Option<[Direction; 3]>,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshEntry {
    file: Spanned<String>,
    #[serde(default = "yes")]
    smooth: bool,
    material: Spanned<String>,
    name: Option<String>,
    #[serde(default = "no_transform")]
    transform: Spanned<Vec<TransformStep>>,
    #[serde(default = "yes")]
    shadows: bool,
    #[serde(default)]
    emission: Option<Spanned<Color>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointLightEntry {
    position: Vector,
    #[serde(default)]
    color: Option<Color>,
    #[serde(default)]
    spectrum: Option<Spanned<LightSpectrumEntry>>,
    #[serde(default = "one")]
    intensity: Spanned<NonNegative>,
    #[serde(default)]
    attenuation: Option<Spanned<[NonNegative; 3]>>,
    #[serde(default = "yes")]
    shadows: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionalLightEntry {
    direction: Direction,
    #[serde(default)]
    color: Option<Color>,
    #[serde(default)]
    spectrum: Option<Spanned<LightSpectrumEntry>>,
    #[serde(default = "one")]
    intensity: Spanned<NonNegative>,
    #[serde(default = "yes")]
    shadows: bool,
}

fn no_transform() -> Spanned<Vec<TransformStep>> {
    Spanned::new(0..0, Vec::new())
}
fn yes() -> bool {
    true
}
fn one() -> Spanned<NonNegative> {
    Spanned::new(0..0, NonNegative(1.0))
}

/// `color × intensity`, which must stay finite.
fn scaled_color(
    color: Color,
    intensity: &Spanned<NonNegative>,
    context: &Context,
) -> Result<Rgb, SceneError> {
    let value = color.rgb() * intensity.get_ref().0;
    if value.r.is_finite() && value.g.is_finite() && value.b.is_finite() {
        Ok(value)
    } else {
        context.error(
            intensity.span(),
            "color × intensity overflows: use smaller values",
        )
    }
}

/// A light's `spectrum`: `"D65"`, `"A"`, `{ blackbody = K }` or `{ tabulated = [[nm, value], …] }`.
#[derive(Deserialize)]
#[serde(untagged)]
enum LightSpectrumEntry {
    Named(String),
    Shape(LightSpectrumShape),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum LightSpectrumShape {
    Blackbody(Positive),
    Tabulated(Vec<[NonNegative; 2]>),
}

/// A light's emission: `color × intensity`, or `spectrum` at unit luminance × intensity (its RGB colour
/// for RGB renders; see [`crate::radiance::spectral::light_spectrum`]).
fn light_emission(
    color: Option<Color>,
    spectrum: Option<Spanned<LightSpectrumEntry>>,
    intensity: &Spanned<NonNegative>,
    context: &Context,
) -> Result<Spectrum, SceneError> {
    let Some(spectrum) = spectrum else {
        return Ok(scaled_color(color.unwrap_or(Color([1.0; 3])), intensity, context)?.into());
    };
    let span = spectrum.span();
    if color.is_some() {
        return context.error(span, "give a light either color or spectrum, not both");
    }
    let measured = match spectrum.into_inner() {
        LightSpectrumEntry::Named(name) => match StandardIlluminant::from_name(&name) {
            Some(illuminant) => unit_luminance(|nm| illuminant.evaluate(nm)),
            None => {
                return context.error(
                    span,
                    format!(
                        "unknown spectrum \"{name}\"; expected \"D65\", \"A\", {{ blackbody = K }} or {{ tabulated = [[nm, value], ...] }}"
                    ),
                );
            }
        },
        LightSpectrumEntry::Shape(LightSpectrumShape::Blackbody(kelvin)) => {
            blackbody_light(kelvin.0)
        }
        LightSpectrumEntry::Shape(LightSpectrumShape::Tabulated(points)) => {
            let wavelengths: Vec<f32> = points.iter().map(|p| p[0].0).collect();
            let values: Vec<f32> = points.iter().map(|p| p[1].0).collect();
            match TabulatedSpectrum::new(&wavelengths, &values) {
                Ok(table) => unit_luminance(|nm| table.evaluate(nm)),
                Err(error) => {
                    return context.error(span, format!("bad tabulated spectrum: {error}"));
                }
            }
        }
    };
    let Some(mut measured) = measured else {
        return context.error(
            span,
            "this spectrum has no luminance between 360 and 830 nm",
        );
    };
    let scale = intensity.get_ref().0;
    measured.rgb = measured.rgb * scale;
    if !measured.rgb.to_array().iter().all(|c| c.is_finite()) {
        return context.error(
            intensity.span(),
            "spectrum × intensity overflows: use smaller values",
        );
    }
    let SpectralCurve::Tabulated(table) = &measured.curve else {
        return Ok(Spectrum::Measured(std::sync::Arc::new(measured)));
    };
    let scaled: Vec<f32> = table.values().iter().map(|v| v * scale).collect();
    match TabulatedSpectrum::new(table.wavelengths_nm(), &scaled) {
        Ok(table) => Ok(Spectrum::measured(
            measured.rgb,
            SpectralCurve::Tabulated(table),
        )),
        Err(error) => context.error(intensity.span(), format!("spectrum × intensity: {error}")),
    }
}

// ---------------------------------------------------------------------------------------------------------
// Conversion to the format-neutral description, with the checks that need more than one value.

impl SceneFile {
    fn into_description(self, context: &Context) -> Result<SceneDescription, SceneError> {
        let camera_span = self.camera.span();
        let camera = self.camera.into_inner();
        let mut settings = RenderSettings::default();
        for (value, target, name) in [
            (&camera.width, &mut settings.width, "width"),
            (&camera.height, &mut settings.height, "height"),
        ] {
            if *value.get_ref() == 0 {
                return context.error(
                    value.span(),
                    format!("camera {name} must be at least 1 pixel"),
                );
            }
            *target = *value.get_ref();
        }
        if let Some(problem) = RenderSettings::resolution_problem(settings.width, settings.height) {
            let span = if camera.width.span().is_empty() {
                camera_span.clone()
            } else {
                camera.width.span()
            };
            return context.error(span, problem);
        }
        if let Some(spp) = &self.render.spp {
            if *spp.get_ref() == 0 {
                return context.error(spp.span(), "spp must be at least 1");
            }
            settings.samples_per_pixel = *spp.get_ref();
        }
        if let Some(depth) = &self.render.max_depth {
            if *depth.get_ref() == 0 {
                return context.error(
                    depth.span(),
                    "max_depth must be at least 1 (the primary ray)",
                );
            }
            if *depth.get_ref() > super::description::MAX_DEPTH_LIMIT {
                return context.error(
                    depth.span(),
                    format!(
                        "max_depth must be at most {} (the ray tree recurses once per level)",
                        super::description::MAX_DEPTH_LIMIT
                    ),
                );
            }
            settings.max_depth = *depth.get_ref();
        }
        if let Some(cutoff) = self.render.cutoff {
            settings.cutoff = cutoff.0;
        }
        if let Some(seed) = self.render.seed {
            settings.seed = seed;
        }
        if let Some(filter) = self.render.filter {
            settings.filter = match filter {
                FilterEntry::Box => ReconstructionFilter::Box,
                FilterEntry::Tent => ReconstructionFilter::TENT,
                FilterEntry::Gaussian => ReconstructionFilter::GAUSSIAN,
            };
        }
        if let Some(integrator) = self.render.integrator {
            settings.integrator = match integrator {
                IntegratorEntry::Whitted => crate::scene::description::IntegratorKind::RayTree,
                IntegratorEntry::Path => crate::scene::description::IntegratorKind::Path,
            };
            settings.integrator_choice = crate::scene::description::IntegratorChoice::Scene;
        }
        let camera_description = CameraDescription {
            position: camera.position.vec3(),
            look_at: camera.look_at.get_ref().vec3(),
            up: camera.up.get_ref().vec3(),
            fov_degrees: camera.fov.get_ref().0,
            fov_axis: match camera.fov_axis {
                FovAxisName::Vertical => FovAxis::Vertical,
                FovAxisName::Horizontal => FovAxis::Horizontal,
            },
            image_plane_aspect: None,
            clip: None,
        };
        if camera_description.position == camera_description.look_at {
            return context.error(
                camera.look_at.span(),
                "look_at must differ from the camera position",
            );
        }
        if !(camera_description.fov_degrees < 180.0) {
            // Only a written value can be this large (the default is 45°): the error points at it.
            return context.error(
                camera.fov.span(),
                format!(
                    "fov must be below 180 degrees, found {}",
                    camera_description.fov_degrees
                ),
            );
        }
        let camera_check = Camera::look_at(
            camera_description.position,
            camera_description.look_at,
            camera_description.up,
            camera_description.fov_degrees,
            camera_description.fov_axis,
            settings.width,
            settings.height,
        );
        if camera_check.is_none() {
            let span = if camera.up.span().is_empty() {
                camera_span
            } else {
                camera.up.span()
            };
            return context.error(
                span,
                "camera up direction must not be parallel to the viewing direction",
            );
        }

        let mut materials = Vec::new();
        let mut material_index = BTreeMap::new();
        for (name, entry) in self.material {
            material_index.insert(name.clone(), materials.len());
            let span = entry.span();
            materials.push((name, entry.into_inner().into_material(span, context)?));
        }
        let resolve_material = |name: &Spanned<String>| -> Result<usize, SceneError> {
            match material_index.get(name.get_ref()) {
                Some(&index) => Ok(index),
                None => {
                    let known: Vec<&str> = material_index.keys().map(String::as_str).collect();
                    context.error(
                        name.span(),
                        format!(
                            "unknown material '{}' (defined: {})",
                            name.get_ref(),
                            if known.is_empty() {
                                "none".to_owned()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                }
            }
        };
        let mut objects = Vec::new();
        let mut push = |name: Option<String>,
                        shape: ShapeDescription,
                        material: &Spanned<String>,
                        transform: &Spanned<Vec<TransformStep>>,
                        shadows,
                        emission: Option<Spanned<Color>>|
         -> Result<(), SceneError> {
            if let Some(e) = &emission
                && !shape.can_emit()
            {
                return context.error(
                    e.span(),
                    format!(
                        "a {} cannot be an area light (emission needs a sphere, disc, box, triangle or mesh)",
                        shape.kind_name()
                    ),
                );
            }
            objects.push(ObjectDescription {
                name,
                shape,
                material: resolve_material(material)?,
                transform: build_transform(transform.get_ref()).map_or_else(
                    || context.error(transform.span(), "transform is singular (not invertible)"),
                    Ok,
                )?,
                casts_shadows: shadows,
                emission: emission.map(|e| e.into_inner().rgb().into()),
            });
            Ok(())
        };
        for entry in self.sphere {
            let e = entry.into_inner();
            push(
                e.name,
                ShapeDescription::Sphere {
                    center: e.center.dvec3(),
                    radius: f64::from(e.radius.0),
                    inward: false,
                },
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.plane {
            let e = entry.into_inner();
            let shape = ShapeDescription::Plane {
                normal: e.normal.vec3().as_dvec3(),
                offset: f64::from(e.offset.map_or(0.0, |o| o.0)),
            };
            push(
                e.name,
                shape,
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.boxes {
            let span = entry.span();
            let e = entry.into_inner();
            let (a, b) = (e.min.dvec3(), e.max.dvec3());
            if a.cmpge(b).any() {
                return context.error(
                    span,
                    format!(
                        "box min {:?} must be below max {:?} on every axis",
                        e.min.0, e.max.0
                    ),
                );
            }
            push(
                e.name,
                ShapeDescription::Box {
                    corner_a: a,
                    corner_b: b,
                },
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.disc {
            let span = entry.span();
            let e = entry.into_inner();
            let hole_span = e.hole_radius.as_ref().map_or(span.clone(), Spanned::span);
            let shape = ShapeDescription::Disc {
                center: e.center.dvec3(),
                normal: e.normal.vec3().as_dvec3(),
                radius: f64::from(e.radius.0),
                hole_radius: e.hole_radius.map_or(0.0, |h| f64::from(h.into_inner().0)),
            };
            if let Some(problem) = shape.problem() {
                return context.error(hole_span, problem);
            }
            push(
                e.name,
                shape,
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.cylinder {
            let e = entry.into_inner();
            let shape = ShapeDescription::Cylinder {
                base: e.base.dvec3(),
                cap: e.cap.get_ref().dvec3(),
                radius: f64::from(e.radius.0),
                open: e.open,
            };
            if let Some(problem) = shape.problem() {
                return context.error(e.cap.span(), problem);
            }
            push(
                e.name,
                shape,
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.cone {
            let e = entry.into_inner();
            let shape = ShapeDescription::Cone {
                base: e.base.dvec3(),
                base_radius: f64::from(e.base_radius.0),
                cap: e.cap.get_ref().dvec3(),
                cap_radius: f64::from(e.cap_radius.get_ref().0),
                open: e.open,
            };
            if let Some(problem) = shape.problem() {
                // The only checks left after the values' own: the axis (at `cap`) and both radii 0.
                let span = if e.base.0 == e.cap.get_ref().0 {
                    e.cap.span()
                } else {
                    e.cap_radius.span()
                };
                return context.error(span, problem);
            }
            push(
                e.name,
                shape,
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.triangle {
            let span = entry.span();
            let e = entry.into_inner();
            let triangle = Triangle::new(
                e.vertices.map(Vector::vec3),
                e.normals.map(|n| n.map(|d| d.vec3().normalize())),
                None,
            );
            if triangle.is_degenerate() {
                return context.error(span, "triangle is degenerate: its vertices are collinear");
            }
            push(
                e.name,
                ShapeDescription::Mesh {
                    triangles: vec![triangle],
                },
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }
        for entry in self.mesh {
            let e = entry.into_inner();
            let file = resolve_relative(context.path, e.file.get_ref());
            let mut triangles = match obj::load_file(&file) {
                Ok(mesh) => mesh,
                Err(SceneError::Io { source, .. }) => {
                    return context.error(
                        e.file.span(),
                        format!("cannot read mesh file {}: {source}", file.display()),
                    );
                }
                Err(other) => return Err(other),
            };
            if !e.smooth {
                triangles.iter_mut().for_each(|t| t.clear_normals());
            }
            if triangles.is_empty() {
                return context.error(
                    e.file.span(),
                    format!("mesh file {} holds no triangles", file.display()),
                );
            }
            let name = e.name.or_else(|| Some(e.file.get_ref().clone()));
            push(
                name,
                ShapeDescription::Mesh { triangles },
                &e.material,
                &e.transform,
                e.shadows,
                e.emission,
            )?;
        }

        let mut lights = Vec::new();
        for light in self.point_light {
            let attenuation = match &light.attenuation {
                Some(a) => {
                    let values = a.get_ref().map(|v| v.0);
                    if values.iter().all(|&v| v == 0.0) {
                        return context.error(a.span(), "attenuation [0, 0, 0] divides by zero: at least one coefficient must be positive");
                    }
                    Attenuation::Polynomial(values)
                }
                None => Attenuation::INVERSE_SQUARE,
            };
            lights.push(Light::Point(PointLight {
                position: light.position.vec3(),
                intensity: light_emission(light.color, light.spectrum, &light.intensity, context)?,
                attenuation,
                casts_shadows: light.shadows,
            }));
        }
        for light in self.directional_light {
            lights.push(Light::Directional(DirectionalLight {
                direction: light.direction.vec3().normalize(),
                irradiance: light_emission(light.color, light.spectrum, &light.intensity, context)?,
                casts_shadows: light.shadows,
                emitting_plane_point: None,
                attenuation: Attenuation::NONE,
            }));
        }
        if let Some(entry) = self.environment {
            lights.push(environment_light(entry, context)?);
        }
        Ok(SceneDescription {
            source: context.path.to_owned(),
            camera: camera_description,
            settings,
            background: self.background.map_or(Rgb::BLACK, Color::rgb),
            ambient_light: self.ambient_light.map_or(Rgb::WHITE, Color::rgb),
            materials,
            objects,
            lights,
            warnings: Vec::new(),
        })
    }
}

/// The `[environment]` light: `radiance` for a constant environment, or `file` (an equirectangular EXR,
/// relative to the scene) with `scale` and `transform` for a map.
fn environment_light(
    entry: Spanned<EnvironmentEntry>,
    context: &Context,
) -> Result<Light, SceneError> {
    let span = entry.span();
    let e = entry.into_inner();
    match (e.radiance, e.file) {
        (Some(radiance), None) => {
            if let Some(scale) = &e.scale {
                return context.error(scale.span(), "scale applies to an environment map (file)");
            }
            if !e.transform.get_ref().is_empty() {
                return context.error(
                    e.transform.span(),
                    "transform applies to an environment map (file)",
                );
            }
            Ok(Light::Constant(ConstantEnvironment {
                radiance: radiance.rgb().into(),
            }))
        }
        (None, Some(file)) => {
            let to_world = build_transform(e.transform.get_ref()).map_or_else(
                || context.error(e.transform.span(), "transform is singular (not invertible)"),
                Ok,
            )?;
            let path = resolve_relative(context.path, file.get_ref());
            let scale = e.scale.map_or(1.0, |s| s.into_inner().0);
            match super::environment::load_environment_map(&path, scale, to_world) {
                Ok(map) => Ok(Light::EnvironmentMap(map)),
                Err(message) => context.error(file.span(), message),
            }
        }
        (Some(_), Some(_)) => context.error(span, "give either radiance or file, not both"),
        (None, None) => context.error(
            span,
            "expected radiance = [r, g, b] (constant) or file = \"map.exr\" (environment map)",
        ),
    }
}

fn resolve_relative(scene_path: &Path, file: &str) -> PathBuf {
    let file = Path::new(file);
    if file.is_absolute() {
        return file.to_owned();
    }
    scene_path
        .parent()
        .map_or_else(|| file.to_owned(), |dir| dir.join(file))
}

/// Composes transform steps in the order listed: the first step is applied to the object first.
fn build_transform(steps: &[TransformStep]) -> Option<Transform> {
    let mut world_from_object = DAffine3::IDENTITY;
    for step in steps {
        let next = match step {
            TransformStep::Translate(v) => DAffine3::from_translation(v.dvec3()),
            // Degrees about x, then y, then z.
            TransformStep::Rotate(v) => {
                let r = v.dvec3();
                DAffine3::from_rotation_z(r.z.to_radians())
                    * DAffine3::from_rotation_y(r.y.to_radians())
                    * DAffine3::from_rotation_x(r.x.to_radians())
            }
            TransformStep::Scale(s) => DAffine3::from_scale(Vec3::from_array(s.0).as_dvec3()),
            // Row-major 3×4: [m00 m01 m02 t0  m10 m11 m12 t1  m20 m21 m22 t2].
            TransformStep::Matrix(m) => {
                let m: Vec<f64> = m.iter().map(|v| f64::from(v.0)).collect();
                DAffine3::from_mat3_translation(
                    DMat3::from_cols(
                        DVec3::new(m[0], m[4], m[8]),
                        DVec3::new(m[1], m[5], m[9]),
                        DVec3::new(m[2], m[6], m[10]),
                    ),
                    DVec3::new(m[3], m[7], m[11]),
                )
            }
        };
        world_from_object = next * world_from_object;
    }
    Transform::from_world_from_object(world_from_object)
}

impl PigmentEntry {
    fn into_texture(
        self,
        span: std::ops::Range<usize>,
        context: &Context,
    ) -> Result<Texture, SceneError> {
        if let Some(points) = &self.tabulated {
            return context.error(
                points.span(),
                "a tabulated albedo is for lambertian materials only; give color or checker",
            );
        }
        let filter = self.filter.map_or(0.0, |f| f.0);
        let transmit = self.transmit.map_or(0.0, |t| t.0);
        if filter + transmit > 1.0 {
            return context.error(
                span,
                format!(
                    "filter + transmit must not exceed 1, found {}",
                    filter + transmit
                ),
            );
        }
        let surface = |c: Color| SurfaceColor {
            rgb: c.rgb(),
            filter,
            transmit,
        };
        match (self.color, self.checker) {
            (Some(color), None) => Ok(Texture::Solid(surface(color))),
            (None, Some(checker)) => {
                let pattern = build_transform(&checker.transform).map_or_else(
                    || context.error(span.clone(), "checker transform is singular"),
                    Ok,
                )?;
                Ok(Texture::Checker {
                    even: surface(checker.even),
                    odd: surface(checker.odd),
                    pattern_from_object: (!pattern.is_identity()).then(|| {
                        Box::new(Transform {
                            world_from_object: pattern.object_from_world,
                            object_from_world: pattern.world_from_object,
                        })
                    }),
                })
            }
            (Some(_), Some(_)) => context.error(span, "give either color or checker, not both"),
            (None, None) => context.error(
                span,
                "expected color = [r, g, b] or checker = { even, odd }",
            ),
        }
    }
}

impl MaterialEntry {
    fn into_material(
        self,
        span: std::ops::Range<usize>,
        context: &Context,
    ) -> Result<Material, SceneError> {
        Ok(match self {
            Self::Classic(c) => {
                let span = c.pigment.span();
                let defaults = ClassicMaterial::default();
                let interior = match c.interior {
                    None => Interior::default(),
                    Some(i) => {
                        let (ior, dispersion) =
                            interior_index(i.ior, i.dispersion, Some(1.0), span.clone(), context)?;
                        Interior {
                            ior,
                            dispersion,
                            attenuation: match i.fade_distance {
                                None => InteriorAttenuation::None,
                                Some(distance) => ClassicMaterial::fade_attenuation(
                                    distance.0,
                                    i.fade_power.map_or(2.0, |p| p.0),
                                    match &i.fade_color {
                                        None => Rgb::BLACK,
                                        Some(c) if c.get_ref().0.iter().any(|&v| v > 1.0) => {
                                            return context.error(
                                                c.span(),
                                                "fade_color components must lie in [0, 1]",
                                            );
                                        }
                                        Some(c) => c.get_ref().rgb(),
                                    },
                                ),
                            },
                            ..Interior::default()
                        }
                    }
                };
                Material::Classic(ClassicMaterial {
                    pigment: c.pigment.into_inner().into_texture(span, context)?,
                    ambient: c.ambient.map_or(defaults.ambient, Color::rgb),
                    emission: c.emission.map_or(defaults.emission, Color::rgb),
                    diffuse: c.diffuse.map_or(defaults.diffuse, |v| v.0),
                    brilliance: c.brilliance.map_or(defaults.brilliance, |v| v.0),
                    phong: c.phong.map_or(defaults.phong, |v| v.0),
                    phong_size: c.phong_size.map_or(defaults.phong_size, |v| v.0),
                    specular: c.specular.map_or(defaults.specular, |v| v.0),
                    roughness: c.roughness.map_or(defaults.roughness, |v| v.0),
                    metallic: c.metallic.map_or(defaults.metallic, |v| v.0),
                    reflection: match c.reflection {
                        None => defaults.reflection,
                        Some(r) => Reflection {
                            // POV-Ray: with `fresnel` and one colour, that colour is the maximum and the
                            // minimum is 0; without `fresnel`, one colour is both.
                            min: r.min.map_or(
                                if r.fresnel { Rgb::BLACK } else { r.max.rgb() },
                                Color::rgb,
                            ),
                            max: r.max.rgb(),
                            fresnel: r.fresnel,
                            falloff: r.falloff.map_or(1.0, |v| v.0),
                            exponent: r.exponent.map_or(1.0, |v| v.0),
                            metallic: r.metallic.map_or(0.0, |v| v.0),
                        },
                    },
                    conserve_energy: c.conserve_energy,
                    interior,
                })
            }
            Self::Lambertian(l) => {
                let span = l.albedo.span();
                let mut albedo = l.albedo.into_inner();
                match albedo.tabulated.take() {
                    None => {
                        Material::Lambertian(Lambertian::new(albedo.into_texture(span, context)?))
                    }
                    Some(points) => {
                        if albedo.color.is_some() || albedo.checker.is_some() {
                            return context.error(
                                span,
                                "give one of color, checker or tabulated, not several",
                            );
                        }
                        if albedo.filter.is_some() || albedo.transmit.is_some() {
                            return context.error(
                                span,
                                "a tabulated albedo is opaque: filter and transmit do not apply",
                            );
                        }
                        let table = material_table(points, |v| v.0, "albedo", context)?;
                        Material::Lambertian(Lambertian::from_measured(std::sync::Arc::new(
                            measured_reflectance(table),
                        )))
                    }
                }
            }
            Self::Mirror(m) => Material::Conductor(Conductor {
                fresnel: match m.reflectance {
                    None => ConductorFresnel::Constant(Rgb::WHITE),
                    Some(MirrorReflectanceEntry(ColorOrTable::Color(c))) => {
                        ConductorFresnel::Constant(c.rgb())
                    }
                    Some(MirrorReflectanceEntry(ColorOrTable::Tabulated(points))) => {
                        let table = material_table(points, |v| v.0, "reflectance", context)?;
                        ConductorFresnel::Measured(std::sync::Arc::new(measured_reflectance(table)))
                    }
                },
            }),
            Self::Conductor(c) => {
                let span = c.span();
                let c = c.into_inner();
                let (eta, k) = match (c.metal, c.eta, c.k) {
                    (Some(metal), None, None) => {
                        match crate::bsdf::conductor_presets::named_conductor(metal.get_ref()) {
                            Some(preset) => (preset.eta_spectrum(), preset.k_spectrum()),
                            None => {
                                let names: Vec<&str> =
                                    crate::bsdf::conductor_presets::conductor_presets()
                                        .iter()
                                        .map(|p| p.name)
                                        .collect();
                                return context.error(
                                    metal.span(),
                                    format!(
                                        "unknown metal \"{}\" (names are case-sensitive): expected one of {}",
                                        metal.get_ref(),
                                        names.join(", ")
                                    ),
                                );
                            }
                        }
                    }
                    (Some(metal), _, _) => {
                        return context.error(
                            metal.span(),
                            "a conductor takes either `metal` or `eta` and `k`, not both",
                        );
                    }
                    (None, Some(eta), Some(k)) => {
                        (eta.into_inner().rgb().into(), k.into_inner().rgb().into())
                    }
                    (None, _, _) => {
                        return context.error(
                            span,
                            "a conductor needs `eta` and `k`, or a named `metal` such as \"Au\"",
                        );
                    }
                };
                Material::Conductor(Conductor {
                    fresnel: ConductorFresnel::Complex { eta, k },
                })
            }
            Self::Dielectric(d) => {
                let (ior, dispersion) = interior_index(d.ior, d.dispersion, None, span, context)?;
                Material::Dielectric(Dielectric {
                    interior: Interior {
                        ior,
                        dispersion,
                        attenuation: match d.absorption {
                            None => InteriorAttenuation::None,
                            Some(AbsorptionEntry(ColorOrTable::Color(a))) => {
                                InteriorAttenuation::Exponential {
                                    coefficient: a.rgb().into(),
                                }
                            }
                            Some(AbsorptionEntry(ColorOrTable::Tabulated(points))) => {
                                let table = material_table(points, |v| v.0, "absorption", context)?;
                                InteriorAttenuation::Exponential {
                                    coefficient: Spectrum::Measured(std::sync::Arc::new(
                                        measured_coefficient(table),
                                    )),
                                }
                            }
                        },
                        ..Interior::default()
                    },
                })
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]

[material.white.lambertian]
albedo = { color = 0.5 }

[[sphere]]
center = [0, 0, 0]
radius = 1
material = "white"

[[point_light]]
position = [0, 0, 5]
intensity = 10
"#;

    fn error_of(text: &str) -> (usize, usize, String) {
        match parse(text, Path::new("scene.toml")) {
            Err(SceneError::Invalid {
                line,
                column,
                message,
                ..
            }) => (line, column, message),
            other => panic!("expected a located error, got {other:?}"),
        }
    }

    /// Replaces the first occurrence of `from` in the minimal scene.
    fn variant(from: &str, to: &str) -> String {
        assert!(MINIMAL.contains(from), "{from}");
        MINIMAL.replacen(from, to, 1)
    }

    #[test]
    fn a_conductor_names_a_measured_metal_or_gives_eta_and_k() {
        let gold = variant(
            "[material.white.lambertian]\nalbedo = { color = 0.5 }",
            "[material.white.conductor]\nmetal = \"Au\"",
        );
        let scene = parse(&gold, Path::new("scene.toml")).expect("valid");
        let Material::Conductor(Conductor {
            fresnel: ConductorFresnel::Complex { eta, k },
        }) = &scene.materials[0].1
        else {
            panic!("a conductor")
        };
        // Mitsuba's preset: measured spectra, with Mitsuba's RGB values for RGB mode.
        let preset = crate::bsdf::conductor_presets::named_conductor("Au").expect("preset");
        assert_eq!(eta.rgb(), Rgb::from_array(preset.eta_rgb));
        assert_eq!(k.rgb(), Rgb::from_array(preset.k_rgb));
        assert!(eta.as_measured().is_some() && k.as_measured().is_some());
        let unknown = variant(
            "[material.white.lambertian]\nalbedo = { color = 0.5 }",
            "[material.white.conductor]\nmetal = \"gold\"",
        );
        let (line, column, message) = error_of(&unknown);
        assert_eq!((line, column), (7, 9), "{message}");
        assert!(
            message.contains("unknown metal \"gold\"") && message.contains("Au"),
            "{message}"
        );
        let both = variant(
            "[material.white.lambertian]\nalbedo = { color = 0.5 }",
            "[material.white.conductor]\nmetal = \"Cu\"\neta = 1\nk = 1",
        );
        let (line, _, message) = error_of(&both);
        assert_eq!(line, 7, "{message}");
        assert!(message.contains("not both"), "{message}");
        let neither = variant(
            "[material.white.lambertian]\nalbedo = { color = 0.5 }",
            "[material.white.conductor]\neta = 1",
        );
        let (_, _, message) = error_of(&neither);
        assert!(message.contains("needs `eta` and `k`"), "{message}");
    }

    #[test]
    fn minimal_scene_loads_with_defaults() {
        let scene = parse(MINIMAL, Path::new("scene.toml")).expect("valid scene");
        assert_eq!(scene.objects.len(), 1);
        assert_eq!(scene.settings.width, 640);
        assert_eq!(scene.materials[0].0, "white");
        let Light::Point(light) = &scene.lights[0] else {
            panic!("point light expected")
        };
        assert_eq!(light.attenuation, Attenuation::INVERSE_SQUARE);
        assert_eq!(light.intensity, Rgb::new(10.0, 10.0, 10.0).into());
    }

    #[test]
    fn unknown_key_is_located() {
        let (line, column, message) = error_of(&variant("radius = 1", "radius = 1\nradiuss = 2"));
        assert_eq!((line, column), (12, 1), "{message}");
        assert!(message.contains("radiuss"), "{message}");
    }

    #[test]
    fn wrong_type_is_located() {
        let (line, column, message) = error_of(&variant("radius = 1", "radius = \"big\""));
        assert_eq!((line, column), (11, 10), "{message}");
    }

    #[test]
    fn tabulated_albedos_and_absorption_load_and_bad_tables_are_located() {
        let albedo = "albedo = { color = 0.5 }";
        let scene = variant(
            albedo,
            "albedo = { tabulated = [[400, 0.1], [550, 0.8], [700, 0.2]] }",
        );
        let d = parse(&scene, Path::new("scene.toml")).expect("loads");
        let Material::Lambertian(l) = &d.materials[0].1 else {
            panic!("{:?}", d.materials[0].1)
        };
        let measured = l.measured.as_ref().expect("measured");
        assert!((measured.curve.evaluate(475.0) - 0.45).abs() < 1e-6);
        assert!(measured.rgb.g > measured.rgb.r && measured.rgb.g > measured.rgb.b);
        let dielectric = "[material.glass.dielectric]\nior = 1.5\nabsorption = { tabulated = [[400, 2], [700, 0]] }\n";
        let d = parse(&format!("{MINIMAL}\n{dielectric}"), Path::new("scene.toml")).expect("loads");
        let (_, Material::Dielectric(glass)) = &d.materials[0] else {
            panic!("{:?}", d.materials)
        };
        let sigma = glass.interior.measured_absorption().expect("measured");
        assert!((sigma.curve.evaluate(550.0) - 1.0).abs() < 1e-6);
        assert!(sigma.rgb.b > sigma.rgb.r, "{:?}", sigma.rgb);
        // An RGB absorption still reads as before.
        let d = parse(
            &format!(
                "{MINIMAL}\n[material.glass.dielectric]\nior = 1.5\nabsorption = [0.1, 0.2, 0.3]\n"
            ),
            Path::new("scene.toml"),
        )
        .expect("loads");
        let (_, Material::Dielectric(glass)) = &d.materials[0] else {
            panic!("{:?}", d.materials)
        };
        assert_eq!(
            glass.interior.attenuation,
            InteriorAttenuation::Exponential {
                coefficient: Rgb::new(0.1, 0.2, 0.3).into()
            }
        );

        // A tabulated mirror.
        let d = parse(
            &format!(
                "{MINIMAL}\n[material.chrome.mirror]\nreflectance = {{ tabulated = [[400, 0.2], [700, 0.9]] }}\n"
            ),
            Path::new("scene.toml"),
        )
        .expect("loads");
        let (_, Material::Conductor(chrome)) = &d.materials[0] else {
            panic!("{:?}", d.materials)
        };
        let ConductorFresnel::Measured(m) = &chrome.fresnel else {
            panic!("{:?}", chrome.fresnel)
        };
        assert!((m.curve.evaluate(550.0) - 0.55).abs() < 1e-6);
        let (line, _, message) = error_of(&format!(
            "{MINIMAL}\n[material.chrome.mirror]\nreflectance = {{ tabulated = [[400, 0.2], [700, 1.2]] }}\n"
        ));
        assert_eq!(line, 19, "{message}");
        assert!(message.contains("between 0 and 1"), "{message}");

        // A reflectance above 1: at the value.
        let (line, column, message) = error_of(&variant(
            albedo,
            "albedo = { tabulated = [[400, 0.1], [700, 1.5]] }",
        ));
        assert_eq!((line, column), (7, 37), "{message}");
        assert!(message.contains("between 0 and 1"), "{message}");
        // Wavelengths out of order: at the point.
        let (line, column, message) = error_of(&variant(
            albedo,
            "albedo = { tabulated = [[500, 0.1], [400, 0.2]] }",
        ));
        assert_eq!((line, column), (7, 37), "{message}");
        assert!(message.contains("must increase"), "{message}");
        // Fewer than two points: at the table.
        let (line, column, message) =
            error_of(&variant(albedo, "albedo = { tabulated = [[500, 0.1]] }"));
        assert_eq!((line, column), (7, 24), "{message}");
        assert!(message.contains("at least two points"), "{message}");
        // A wavelength that is not positive.
        let (_, _, message) = error_of(&variant(
            albedo,
            "albedo = { tabulated = [[0, 0.1], [400, 0.2]] }",
        ));
        assert!(message.contains("positive"), "{message}");
        // A table with a colour.
        let (_, _, message) = error_of(&variant(
            albedo,
            "albedo = { color = 0.5, tabulated = [[400, 0.1], [700, 0.2]] }",
        ));
        assert!(message.contains("not several"), "{message}");
        // A classic pigment takes no table.
        let classic = format!(
            "{MINIMAL}\n[material.old.classic]\npigment = {{ tabulated = [[400, 0.1], [700, 0.2]] }}\n"
        );
        let (line, _, message) = error_of(&classic);
        assert_eq!(line, 19, "{message}");
        assert!(message.contains("lambertian materials only"), "{message}");
        // A negative absorption coefficient: at the value; an unknown key in the table form.
        let (line, column, message) = error_of(&format!(
            "{MINIMAL}\n[material.glass.dielectric]\nior = 1.5\nabsorption = {{ tabulated = [[400, -1], [700, 0]] }}\n"
        ));
        assert_eq!((line, column), (20, 29), "{message}");
        assert!(message.contains("≥ 0"), "{message}");
        let (line, _, message) = error_of(&format!(
            "{MINIMAL}\n[material.glass.dielectric]\nior = 1.5\nabsorption = {{ table = [[400, 1], [700, 0]] }}\n"
        ));
        assert_eq!(line, 20, "{message}");
        assert!(message.contains("tabulated"), "{message}");
    }

    #[test]
    fn impossible_values_are_located() {
        let (line, column, message) = error_of(&variant("radius = 1", "radius = -1"));
        assert_eq!((line, column), (11, 10));
        assert!(message.contains("positive"), "{message}");
        let (line, _, message) = error_of(&variant("center = [0, 0, 0]", "center = [0, nan, 0]"));
        assert_eq!(line, 10);
        assert!(message.contains("finite"), "{message}");
        let (line, _, message) = error_of(&variant("look_at = [0, 0, 0]", "look_at = [0, 0, 5]"));
        assert_eq!(line, 4);
        assert!(message.contains("look_at"), "{message}");
        let (_, _, message) = error_of(&variant(
            "look_at = [0, 0, 0]",
            "look_at = [0, 0, 0]\nup = [0, 0, 0]",
        ));
        assert!(message.contains("non-zero"), "{message}");
        let (_, _, message) = error_of(&variant("center = [0, 0, 0]", "center = [0, 0]"));
        assert!(message.contains("3 numbers"), "{message}");
        let (line, _, message) = error_of(&variant("material = \"white\"", "material = \"black\""));
        assert_eq!(line, 12);
        assert!(
            message.contains("unknown material 'black'") && message.contains("white"),
            "{message}"
        );
        let (_, _, message) = error_of(&variant(
            "intensity = 10",
            "intensity = 10\nattenuation = [0, 0, 0]",
        ));
        assert!(message.contains("attenuation"), "{message}");
        // A field of view of 180° or more is located at its key, not at the camera section.
        let (line, column, message) = error_of(&variant(
            "look_at = [0, 0, 0]",
            "look_at = [0, 0, 0]\nfov = 180",
        ));
        assert_eq!((line, column), (5, 7));
        assert!(message.contains("below 180"), "{message}");
    }

    #[test]
    fn values_that_would_overflow_later_are_rejected() {
        let (line, _, message) = error_of(&variant(
            "look_at = [0, 0, 0]",
            "look_at = [0, 0, 0]\nwidth = 100000",
        ));
        assert_eq!(line, 5);
        assert!(message.contains("exceeds"), "{message}");
        let (_, _, message) = error_of(&variant(
            "look_at = [0, 0, 0]",
            "look_at = [0, 0, 0]\nwidth = 30000\nheight = 30000",
        ));
        assert!(message.contains("exceeds the largest image"), "{message}");
        let (line, _, message) =
            error_of(&variant("intensity = 10", "intensity = 1e30\ncolor = 1e30"));
        assert_eq!(line, 16);
        assert!(message.contains("overflows"), "{message}");
        let glass = "[material.glass.classic]\npigment = { color = 1, filter = 1 }\ninterior = { fade_distance = 1, fade_color = [2, 0, 0] }\n";
        let (_, _, message) = error_of(&format!("{glass}{MINIMAL}"));
        assert!(message.contains("fade_color"), "{message}");
        // A depth beyond what the ray tree's threads reserve stack for.
        let (line, column, message) = error_of(&format!("[render]\nmax_depth = 70000\n{MINIMAL}"));
        assert_eq!((line, column), (2, 13));
        assert!(message.contains("at most 65536"), "{message}");
    }

    #[test]
    fn syntax_error_is_located() {
        let (line, _, _) = error_of(&variant("radius = 1", "radius = = 1"));
        assert_eq!(line, 11);
    }

    #[test]
    fn transforms_apply_in_the_listed_order() {
        let steps = [
            TransformStep::Scale(ScaleValue([2.0; 3])),
            TransformStep::Translate(Vector([1.0, 0.0, 0.0])),
        ];
        let t = build_transform(&steps).expect("invertible");
        // Scale first, then translate: (1, 0, 0) → (2, 0, 0) → (3, 0, 0).
        assert_eq!(t.point_to_world(DVec3::X), DVec3::new(3.0, 0.0, 0.0));
        let steps = [TransformStep::Rotate(Vector([0.0, 90.0, 0.0]))];
        let t = build_transform(&steps).expect("invertible");
        // Right-handed rotation about +y takes +x to −z.
        assert!((t.point_to_world(DVec3::X) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
    }

    const QUADRICS: &str = r#"
[[disc]]
center = [0, 1, 0]
normal = [0, 0, 2]
radius = 2
material = "white"

[[disc]]
name = "ring"
center = [0, 1, 0]
normal = [0, 1, 0]
radius = 2
hole_radius = 0.5
material = "white"
shadows = false

[[cylinder]]
base = [0, 0, 0]
cap = [0, 2, 0]
radius = 0.5
material = "white"

[[cylinder]]
base = [0, 0, 0]
cap = [1, 0, 0]
radius = 0.25
open = true
material = "white"
transform = [{ scale = [1, 2, 1] }]

[[cone]]
base = [0, 0, 0]
base_radius = 1
cap = [0, 1, 0]
cap_radius = 0
material = "white"

[[cone]]
base = [0, 0, 0]
base_radius = 0.5
cap = [0, 1, 0]
cap_radius = 0.5
open = true
material = "white"
"#;

    /// The minimal scene followed by `objects`, and the 1-based line where `objects` starts.
    fn with_objects(objects: &str) -> (String, usize) {
        (
            format!("{MINIMAL}{objects}"),
            MINIMAL.matches('\n').count() + 1,
        )
    }

    #[test]
    fn discs_cylinders_and_cones_load_with_defaults() {
        let (text, _) = with_objects(QUADRICS);
        let scene = parse(&text, Path::new("scene.toml")).expect("valid scene");
        let shapes: Vec<&ShapeDescription> = scene.objects.iter().map(|o| &o.shape).collect();
        assert_eq!(shapes.len(), 7);
        assert_eq!(
            *shapes[1],
            ShapeDescription::Disc {
                center: DVec3::new(0.0, 1.0, 0.0),
                normal: DVec3::new(0.0, 0.0, 2.0),
                radius: 2.0,
                hole_radius: 0.0,
            }
        );
        assert!(
            matches!(shapes[2], ShapeDescription::Disc { hole_radius, .. } if *hole_radius == 0.5)
        );
        assert_eq!(scene.objects[2].name.as_deref(), Some("ring"));
        assert!(!scene.objects[2].casts_shadows);
        assert_eq!(
            *shapes[3],
            ShapeDescription::Cylinder {
                base: DVec3::ZERO,
                cap: DVec3::new(0.0, 2.0, 0.0),
                radius: 0.5,
                open: false,
            }
        );
        assert!(matches!(
            shapes[4],
            ShapeDescription::Cylinder { open: true, .. }
        ));
        assert!(!scene.objects[4].transform.is_identity());
        assert_eq!(
            *shapes[5],
            ShapeDescription::Cone {
                base: DVec3::ZERO,
                base_radius: 1.0,
                cap: DVec3::new(0.0, 1.0, 0.0),
                cap_radius: 0.0,
                open: false,
            }
        );
        assert!(matches!(
            shapes[6],
            ShapeDescription::Cone { open: true, .. }
        ));
    }

    #[test]
    fn impossible_quadrics_are_located() {
        let cases = [
            // (object text, line within it, expected words)
            (
                "[[disc]]\ncenter = [0, 0, 0]\nnormal = [0, 1, 0]\nradius = 1\nhole_radius = 1\nmaterial = \"white\"\n",
                4,
                "hole_radius 1 must be smaller than radius 1",
            ),
            (
                "[[disc]]\ncenter = [0, 0, 0]\nnormal = [0, 0, 0]\nradius = 1\nmaterial = \"white\"\n",
                2,
                "non-zero",
            ),
            (
                "[[disc]]\ncenter = [0, 0, 0]\nnormal = [0, 1, 0]\nradius = 1\nhole_radius = -0.5\nmaterial = \"white\"\n",
                4,
                "≥ 0",
            ),
            (
                "[[cylinder]]\nbase = [1, 2, 3]\ncap = [1, 2, 3]\nradius = 1\nmaterial = \"white\"\n",
                2,
                "distinct",
            ),
            (
                "[[cylinder]]\nbase = [0, 0, 0]\ncap = [0, 1, 0]\nradius = 0\nmaterial = \"white\"\n",
                3,
                "positive",
            ),
            (
                "[[cylinder]]\nbase = [0, 0, 0]\ncap = [0, 1, 0]\nradius = 1\nheight = 2\nmaterial = \"white\"\n",
                4,
                "height",
            ),
            (
                "[[cone]]\nbase = [0, 0, 0]\nbase_radius = 0\ncap = [0, 1, 0]\ncap_radius = 0\nmaterial = \"white\"\n",
                4,
                "both 0",
            ),
            (
                "[[cone]]\nbase = [0, 0, 0]\nbase_radius = -1\ncap = [0, 1, 0]\ncap_radius = 1\nmaterial = \"white\"\n",
                2,
                "≥ 0",
            ),
            (
                "[[cone]]\nbase = [0, 1, 0]\nbase_radius = 1\ncap = [0, 1, 0]\ncap_radius = 0.5\nmaterial = \"white\"\n",
                3,
                "distinct",
            ),
            (
                "[[cone]]\nbase = [0, 0, 0]\nbase_radius = 1\ncap = [0, 1, 0]\ncap_radius = 0.5\nopen = \"yes\"\nmaterial = \"white\"\n",
                5,
                "bool",
            ),
            (
                "[[cone]]\nbase = [0, 0, 0]\nbase_radius = 1\ncap = [0, 1, 0]\ncap_radius = 0.5\nmaterial = \"grey\"\n",
                5,
                "unknown material 'grey'",
            ),
        ];
        for (objects, line_in_objects, words) in cases {
            let (text, first_line) = with_objects(objects);
            let (line, _, message) = error_of(&text);
            assert!(message.contains(words), "{objects}: {message}");
            assert_eq!(line, first_line + line_in_objects, "{objects}: {message}");
        }
    }

    #[test]
    fn emission_and_environment_keys() {
        let emissive = |emission: &str| {
            MINIMAL.replacen(
                "material = \"white\"\n",
                &format!("material = \"white\"\nemission = {emission}\n"),
                1,
            )
        };
        let scene = parse(
            &format!("{}\n[environment]\nradiance = 0.5\n", emissive("[1, 2, 3]")),
            Path::new("s.toml"),
        )
        .expect("valid");
        assert_eq!(
            scene.objects[0].emission,
            Some(Rgb::new(1.0, 2.0, 3.0).into())
        );
        assert_eq!(
            scene.lights[1],
            Light::Constant(ConstantEnvironment {
                radiance: Rgb::new(0.5, 0.5, 0.5).into()
            })
        );
        let error = |text: String| {
            parse(&text, Path::new("s.toml"))
                .expect_err("invalid")
                .to_string()
        };
        let text = format!(
            "{MINIMAL}\n[[plane]]\nnormal = [0, 1, 0]\nmaterial = \"white\"\nemission = 1\n"
        );
        let line = text
            .lines()
            .position(|l| l.starts_with("emission"))
            .expect("emission line")
            + 1;
        let planar = error(text);
        assert!(
            planar.contains(&format!("s.toml:{line}:12"))
                && planar.contains("a plane cannot be an area light"),
            "{planar}"
        );
        let negative = error(emissive("[1, -1, 0]"));
        assert!(negative.contains("≥ 0"), "{negative}");
        let both = error(format!(
            "{MINIMAL}\n[environment]\nradiance = 1\nfile = \"sky.exr\"\n"
        ));
        assert!(both.contains("either radiance or file"), "{both}");
        let scaled = error(format!(
            "{MINIMAL}\n[environment]\nradiance = 1\nscale = 2\n"
        ));
        assert!(
            scaled.contains("scale applies to an environment map"),
            "{scaled}"
        );
        let missing = error(format!(
            "{MINIMAL}\n[environment]\nfile = \"no-such-map.exr\"\n"
        ));
        assert!(missing.contains("no-such-map.exr"), "{missing}");
    }

    #[test]
    fn environment_map_from_an_exr_file() {
        let temporary = tempfile::Builder::new()
            .prefix("prism-envmap-test-")
            .tempdir()
            .expect("create test directory");
        let directory = temporary.path();
        let map = directory.join("sky.exr");
        // 8 × 4: the top row bright, the rest dim.
        exr::prelude::write_rgb_file(&map, 8, 4, |_, y| {
            if y == 0 {
                (4.0f32, 4.0f32, 4.0f32)
            } else {
                (0.5, 0.5, 0.5)
            }
        })
        .expect("write test map");
        let text = format!(
            "{MINIMAL}\n[environment]\nfile = \"sky.exr\"\nscale = 2\ntransform = [{{ rotate = [0, 90, 0] }}]\n"
        );
        let scene = parse(&text, &directory.join("scene.toml")).expect("valid");
        // The map is read while parsing: nothing below needs the file.
        temporary.close().expect("clean up");
        let [_, Light::EnvironmentMap(environment)] = scene.lights.as_slice() else {
            panic!("an environment map expected: {:?}", scene.lights)
        };
        assert_eq!(environment.resolution(), (8, 4));
        assert_eq!(environment.scale(), 2.0);
        // Straight up is the top row, times the scale; the horizon is dim.
        assert!((environment.radiance(Vec3::Y).g - 8.0).abs() < 1e-4);
        assert!((environment.radiance(Vec3::X).g - 1.0).abs() < 1e-4);
    }
}
