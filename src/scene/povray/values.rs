//! What POV-Ray expressions and blocks evaluate to while a file is read, all in POV-Ray's left-handed
//! world coordinates (the conversion to prism's right-handed world happens once, in `convert`).

use glam::DVec3;

use crate::materials::ClassicMaterial;
use crate::math::Transform;
use crate::scene::description::ShapeDescription;
use crate::shapes::Triangle;

/// A float, vector or colour: up to five components (`<r, g, b, filter, transmit>` for colours).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector {
    /// Components; those past `length` are 0.
    pub components: [f64; 5],
    /// How many components were written (1 for a float).
    pub length: usize,
}

impl Vector {
    /// A float.
    #[must_use]
    pub fn float(value: f64) -> Self {
        Self {
            components: [value, 0.0, 0.0, 0.0, 0.0],
            length: 1,
        }
    }

    /// A three-component vector.
    #[must_use]
    pub fn from_dvec3(v: DVec3) -> Self {
        Self {
            components: [v.x, v.y, v.z, 0.0, 0.0],
            length: 3,
        }
    }

    /// The first three components (a float promoted to all three).
    #[must_use]
    pub fn dvec3(&self) -> DVec3 {
        if self.length == 1 {
            DVec3::splat(self.components[0])
        } else {
            DVec3::new(self.components[0], self.components[1], self.components[2])
        }
    }

    /// This value widened to `length` components: a float is copied into every component (POV-Ray's
    /// float-to-vector promotion), a shorter vector is padded with zeros.
    #[must_use]
    pub fn promoted(&self, length: usize) -> Self {
        if self.length >= length {
            return *self;
        }
        let mut components = self.components;
        if self.length == 1 {
            components = [self.components[0]; 5];
        }
        for c in components.iter_mut().skip(if self.length == 1 {
            length
        } else {
            self.length
        }) {
            *c = 0.0;
        }
        Self { components, length }
    }

    /// Component-wise combination of two values, promoting the shorter one.
    #[must_use]
    pub fn combine(&self, other: &Self, op: impl Fn(f64, f64) -> f64) -> Self {
        let length = self.length.max(other.length);
        let (a, b) = (self.promoted(length), other.promoted(length));
        let mut components = [0.0; 5];
        for (i, c) in components.iter_mut().enumerate().take(length) {
            *c = op(a.components[i], b.components[i]);
        }
        Self { components, length }
    }
}

/// A pigment: its colour pattern and the map from pattern space to world space (transforms written in
/// the pigment, in its texture and on the object after the texture was attached).
#[derive(Clone, Debug, PartialEq)]
pub struct PigmentSpec {
    /// The colours.
    pub pattern: PatternSpec,
    /// World-from-pattern map, POV-Ray coordinates.
    pub world_from_pattern: Transform,
}

impl Default for PigmentSpec {
    fn default() -> Self {
        Self {
            pattern: PatternSpec::Solid(Vector::float(0.0).promoted(5)),
            world_from_pattern: Transform::IDENTITY,
        }
    }
}

/// The colour patterns of the subset.
#[derive(Clone, Debug, PartialEq)]
pub enum PatternSpec {
    /// One colour (`<r, g, b, f, t>`); POV-Ray's pigment without a pattern is black.
    Solid(Vector),
    /// `checker C1, C2`: C1 where the floor sum is even.
    Checker(Vector, Vector),
}

/// A texture: a pigment and a finish.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TextureSpec {
    /// Colour.
    pub pigment: PigmentSpec,
    /// Finish coefficients (only the finish fields of the classic material are meaningful here; pigment
    /// and interior are filled in when the object is converted).
    pub finish: ClassicMaterial,
}

/// An `interior { }` block.
#[derive(Clone, Debug, PartialEq)]
pub struct InteriorSpec {
    /// `ior` (POV-Ray's default 1: no refraction).
    pub ior: f64,
    /// `fade_distance` (0: no fading).
    pub fade_distance: f64,
    /// `fade_power` (default 0, which halves light transmitted to camera rays when `fade_distance` is set;
    /// shadow rays fade only with a positive power).
    pub fade_power: f64,
    /// `fade_color`.
    pub fade_color: Vector,
    /// `dispersion` (1: none).
    pub dispersion: f64,
    /// `dispersion_samples`.
    pub dispersion_samples: f64,
}

impl Default for InteriorSpec {
    fn default() -> Self {
        Self {
            ior: 1.0,
            fade_distance: 0.0,
            fade_power: 0.0,
            fade_color: Vector::float(0.0).promoted(3),
            dispersion: 1.0,
            dispersion_samples: 7.0,
        }
    }
}

/// Geometry of an object being read.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjectShape {
    /// One primitive, in its object space.
    Primitive(ShapeDescription),
    /// A `mesh`/`mesh2` or a lone triangle, in its object space.
    Mesh(Vec<Triangle>),
    /// A `union` of other objects (their transforms already include the union's).
    Union(Vec<PovObject>),
}

/// An object with its modifiers, POV-Ray coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct PovObject {
    /// Geometry.
    pub shape: ObjectShape,
    /// World-from-object map (unused for unions, whose children carry their own).
    pub world_from_object: Transform,
    /// Texture, if one was given (children of unions inherit the union's).
    pub texture: Option<TextureSpec>,
    /// Interior, if one was given.
    pub interior: Option<InteriorSpec>,
    /// `no_shadow`.
    pub no_shadow: bool,
    /// `inverse` (planes only).
    pub inverse: bool,
    /// Byte offset of the object's keyword, for diagnostics.
    pub offset: usize,
}

impl PovObject {
    /// Applies `transform` after everything so far, to the object, its children and its texture.
    pub fn transform(&mut self, transform: &Transform) {
        self.world_from_object = transform.after(&self.world_from_object);
        if let Some(texture) = &mut self.texture {
            texture.pigment.world_from_pattern =
                transform.after(&texture.pigment.world_from_pattern);
        }
        if let ObjectShape::Union(children) = &mut self.shape {
            for child in children {
                child.transform(transform);
            }
        }
    }
}

/// A `camera { }` block as written.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraSpec {
    /// `location`.
    pub location: DVec3,
    /// `direction`.
    pub direction: DVec3,
    /// `right`.
    pub right: DVec3,
    /// `up`.
    pub up: DVec3,
    /// `sky`.
    pub sky: DVec3,
    /// `look_at`, if given.
    pub look_at: Option<DVec3>,
    /// `angle` in degrees, if given.
    pub angle: Option<f64>,
    /// Transforms written in the block, applied last.
    pub transform: Transform,
    /// Byte offset of the block, for diagnostics.
    pub offset: usize,
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            location: DVec3::ZERO,
            direction: DVec3::Z,
            right: DVec3::new(1.33, 0.0, 0.0),
            up: DVec3::Y,
            sky: DVec3::Y,
            look_at: None,
            angle: None,
            transform: Transform::IDENTITY,
            offset: 0,
        }
    }
}

/// A `light_source { }` block.
#[derive(Clone, Debug, PartialEq)]
pub struct LightSpec {
    /// Position.
    pub location: DVec3,
    /// Colour.
    pub color: Vector,
    /// `fade_distance`.
    pub fade_distance: f64,
    /// `fade_power`.
    pub fade_power: f64,
    /// `shadowless`.
    pub shadowless: bool,
    /// `parallel`.
    pub parallel: bool,
    /// `point_at` (POV-Ray's default `<0, 0, 1>`).
    pub point_at: DVec3,
    /// Byte offset of the block, for diagnostics.
    pub offset: usize,
}

/// Anything a `#declare` can name.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A float, vector or colour.
    Vector(Vector),
    /// A pigment.
    Pigment(Box<PigmentSpec>),
    /// A finish.
    Finish(Box<ClassicMaterial>),
    /// A texture.
    Texture(Box<TextureSpec>),
    /// An interior.
    Interior(InteriorSpec),
    /// An object.
    Object(Box<PovObject>),
}

impl Value {
    /// What kind of value this is, for "expected …, found …" messages.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Vector(v) if v.length == 1 => "a float",
            Self::Vector(_) => "a vector or colour",
            Self::Pigment(_) => "a pigment",
            Self::Finish(_) => "a finish",
            Self::Texture(_) => "a texture",
            Self::Interior(_) => "an interior",
            Self::Object(_) => "an object",
        }
    }
}
