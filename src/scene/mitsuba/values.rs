//! The format-level object graph before plugins interpret it: every object element (`<bsdf type=…>`,
//! `<shape …>`, …) becomes a [`Node`] holding its named properties in document order, each a typed
//! [`Value`] with its place in the file. Nested objects are properties too (named by their `name`
//! attribute or `_arg_N`, as in Mitsuba); `<ref id>` stays a [`Value::Reference`] until the typed layer
//! resolves it.

use glam::{DMat4, DVec3};

use super::xml::Location;

/// Which kind of object an element declares (Mitsuba's `ObjectType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// `<scene>`.
    Scene,
    /// `<integrator>`.
    Integrator,
    /// `<sensor>`.
    Sensor,
    /// `<film>`.
    Film,
    /// `<sampler>`.
    Sampler,
    /// `<rfilter>`.
    Rfilter,
    /// `<shape>`.
    Shape,
    /// `<bsdf>`.
    Bsdf,
    /// `<emitter>`.
    Emitter,
    /// `<texture>`.
    Texture,
    /// `<spectrum type=…>` (a spectrum plugin such as `blackbody`).
    Spectrum,
    /// `<medium>`.
    Medium,
    /// `<phase>`.
    Phase,
    /// `<volume>`.
    Volume,
}

impl Category {
    /// The element name.
    #[must_use]
    pub fn tag(self) -> &'static str {
        match self {
            Self::Scene => "scene",
            Self::Integrator => "integrator",
            Self::Sensor => "sensor",
            Self::Film => "film",
            Self::Sampler => "sampler",
            Self::Rfilter => "rfilter",
            Self::Shape => "shape",
            Self::Bsdf => "bsdf",
            Self::Emitter => "emitter",
            Self::Texture => "texture",
            Self::Spectrum => "spectrum",
            Self::Medium => "medium",
            Self::Phase => "phase",
            Self::Volume => "volume",
        }
    }

    /// The category of an object element name.
    #[must_use]
    pub fn of_tag(tag: &str) -> Option<Self> {
        Some(match tag {
            "scene" => Self::Scene,
            "integrator" => Self::Integrator,
            "sensor" => Self::Sensor,
            "film" => Self::Film,
            "sampler" => Self::Sampler,
            "rfilter" => Self::Rfilter,
            "shape" => Self::Shape,
            "bsdf" => Self::Bsdf,
            "emitter" => Self::Emitter,
            "texture" => Self::Texture,
            "medium" => Self::Medium,
            "phase" => Self::Phase,
            "volume" => Self::Volume,
            _ => return None,
        })
    }
}

/// A `<spectrum value=…>`: one value at every wavelength, or wavelength:value pairs (nm, increasing).
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumValue {
    /// The same value at every wavelength.
    Uniform(f64),
    /// Samples at increasing wavelengths (nm), linearly interpolated.
    Sampled {
        /// Wavelengths, nm, strictly increasing, at least two.
        wavelengths: Vec<f64>,
        /// The value at each wavelength.
        values: Vec<f64>,
    },
}

/// A property's value as the file states it (after `$name` substitution).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `<integer>`.
    Integer(i64),
    /// `<float>`.
    Float(f64),
    /// `<boolean>`.
    Boolean(bool),
    /// `<string>`.
    String(String),
    /// `<rgb>` (one value is repeated).
    Rgb(DVec3),
    /// `<spectrum name value>`.
    Spectrum(SpectrumValue),
    /// `<point>`.
    Point(DVec3),
    /// `<vector>`.
    Vector(DVec3),
    /// `<transform>`: the composed 4×4 matrix (column vectors, Mitsuba's convention `p' = M p`).
    Transform(DMat4),
    /// A nested object.
    Object(Box<Node>),
    /// `<ref id>`: an object declared elsewhere with that `id`.
    Reference(String),
}

impl Value {
    /// What kind of value this is, for messages.
    #[must_use]
    pub fn kind(&self) -> String {
        match self {
            Self::Integer(_) => "an integer".to_owned(),
            Self::Float(_) => "a float".to_owned(),
            Self::Boolean(_) => "a boolean".to_owned(),
            Self::String(_) => "a string".to_owned(),
            Self::Rgb(_) => "an rgb colour".to_owned(),
            Self::Spectrum(_) => "a spectrum".to_owned(),
            Self::Point(_) => "a point".to_owned(),
            Self::Vector(_) => "a vector".to_owned(),
            Self::Transform(_) => "a transform".to_owned(),
            Self::Object(node) => format!("a <{}> object", node.category.tag()),
            Self::Reference(id) => format!("a reference to '{id}'"),
        }
    }
}

/// One named property of an object.
#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// Its name (`_arg_N` for unnamed nested objects and references).
    pub name: String,
    /// Its value.
    pub value: Value,
    /// Where its element starts.
    pub at: Location,
}

/// One object element.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Which kind of object.
    pub category: Category,
    /// Its `type` attribute (the plugin name); `scene` for the root.
    pub plugin: String,
    /// Its `id` attribute.
    pub id: Option<String>,
    /// Properties and nested objects, in document order.
    pub properties: Vec<Property>,
    /// Where its element starts.
    pub at: Location,
}

impl Node {
    /// `<bsdf type="diffuse">` as messages name it.
    #[must_use]
    pub fn describe(&self) -> String {
        format!("<{} type=\"{}\">", self.category.tag(), self.plugin)
    }
}
