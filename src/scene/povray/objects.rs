//! Object statements: `sphere`, `plane`, `box`, `triangle`, `smooth_triangle`, `mesh`, `mesh2`, `disc`,
//! `cylinder`, `cone`, `union` and `object { NAME … }`, each followed by modifiers (transforms, texture,
//! pigment, finish, interior, `no_shadow`, `hollow`, `inverse`). Shapes keep POV-Ray's own parameter
//! conventions (`plane { N, d }` is `N·p = d`; `cylinder`/`cone` are closed unless `open`).

use glam::{DVec3, Vec3};

use super::lexer::TokenKind;
use super::parser::{Parsed, Parser};
use super::transforms::TransformKeyword;
use super::values::{ObjectShape, PovObject, TextureSpec, Value};
use crate::math::Transform;
use crate::scene::description::ShapeDescription;
use crate::shapes::Triangle;

/// Keywords that start an object statement.
pub const OBJECT_KEYWORDS: &[&str] = &[
    "sphere",
    "plane",
    "box",
    "triangle",
    "smooth_triangle",
    "mesh",
    "mesh2",
    "disc",
    "cylinder",
    "cone",
    "union",
    "object",
];

/// Object kinds POV-Ray has and prism's subset does not, named in the error.
pub const UNSUPPORTED_OBJECTS: &[&str] = &[
    "torus",
    "blob",
    "superellipsoid",
    "sor",
    "lathe",
    "prism",
    "text",
    "height_field",
    "isosurface",
    "parametric",
    "julia_fractal",
    "quadric",
    "cubic",
    "quartic",
    "poly",
    "polygon",
    "bicubic_patch",
    "sphere_sweep",
    "difference",
    "intersection",
    "merge",
    "light_group",
    "ovus",
    "lemon",
];

impl Parser<'_> {
    /// An object statement whose keyword `word` (at `offset`) has been consumed.
    pub fn object(&mut self, offset: usize, word: &str) -> Parsed<PovObject> {
        self.expect_symbol('{')?;
        self.enter()?;
        let mut object = PovObject {
            shape: ObjectShape::Union(Vec::new()),
            world_from_object: Transform::IDENTITY,
            texture: None,
            interior: None,
            no_shadow: false,
            inverse: false,
            offset,
        };
        let mut open_allowed = false;
        let mut open = false;
        match word {
            "sphere" => {
                let center = self.vector3()?;
                self.optional_comma();
                let radius = self.positive_float("the sphere's radius")?;
                object.shape = ObjectShape::Primitive(ShapeDescription::Sphere {
                    center,
                    radius,
                    inward: false,
                });
            }
            "plane" => {
                let normal_offset = self.offset();
                let normal = self.vector3()?;
                self.optional_comma();
                let distance = self.float()?;
                let length = normal.length();
                if !(length > 1e-10) || !length.is_finite() {
                    return self.error_at(
                        normal_offset,
                        "the plane's normal must be a non-zero vector",
                    );
                }
                // POV-Ray normalizes the normal and keeps the distance as written (`Parse_Plane`).
                object.shape = ObjectShape::Primitive(ShapeDescription::Plane {
                    normal: normal / length,
                    offset: distance,
                });
            }
            "box" => {
                let corner_a = self.vector3()?;
                self.optional_comma();
                let corner_b = self.vector3()?;
                object.shape = ObjectShape::Primitive(ShapeDescription::Box { corner_a, corner_b });
            }
            "triangle" => {
                let t = self.triangle_body(false)?;
                object.shape = ObjectShape::Mesh(vec![t]);
            }
            "smooth_triangle" => {
                let t = self.triangle_body(true)?;
                object.shape = ObjectShape::Mesh(vec![t]);
            }
            "mesh" => object.shape = ObjectShape::Mesh(self.mesh_triangles()?),
            "mesh2" => object.shape = ObjectShape::Mesh(self.mesh2_triangles()?),
            "disc" => {
                let center = self.vector3()?;
                self.optional_comma();
                let normal = self.nonzero_vector("the disc's normal")?;
                self.optional_comma();
                let radius = self.positive_float("the disc's radius")?;
                let mut hole_radius = 0.0;
                if self.accept_symbol(',') {
                    let hole_offset = self.offset();
                    hole_radius = self.float()?;
                    if !(0.0..radius).contains(&hole_radius) {
                        return self.error_at(
                            hole_offset,
                            "the disc's hole radius must lie in [0, radius)",
                        );
                    }
                }
                object.shape = ObjectShape::Primitive(ShapeDescription::Disc {
                    center,
                    normal: normal.normalize(),
                    radius,
                    hole_radius,
                });
            }
            "cylinder" | "cone" => {
                open_allowed = true;
                let base_offset = self.offset();
                let base = self.vector3()?;
                self.optional_comma();
                let base_radius = if word == "cone" {
                    let r = self.nonnegative_float("the cone's base radius")?;
                    self.optional_comma();
                    Some(r)
                } else {
                    None
                };
                let cap = self.vector3()?;
                self.optional_comma();
                if !((cap - base).length() > 1e-10) {
                    return self.error_at(
                        base_offset,
                        format!("the {word}'s base and cap must differ"),
                    );
                }
                let radius = if word == "cone" {
                    self.nonnegative_float("the cone's cap radius")?
                } else {
                    self.positive_float("the cylinder's radius")?
                };
                object.shape = ObjectShape::Primitive(match base_radius {
                    None => ShapeDescription::Cylinder {
                        base,
                        cap,
                        radius,
                        open: false,
                    },
                    Some(base_radius) => {
                        if base_radius == 0.0 && radius == 0.0 {
                            return self.error_at(
                                base_offset,
                                "a cone needs a non-zero radius at one end",
                            );
                        }
                        ShapeDescription::Cone {
                            base,
                            base_radius,
                            cap,
                            cap_radius: radius,
                            open: false,
                        }
                    }
                });
            }
            "union" => {
                let mut children = Vec::new();
                while let TokenKind::Word(w) = &self.peek().kind {
                    if !OBJECT_KEYWORDS.contains(&w.as_str()) {
                        break;
                    }
                    let token = self.advance();
                    let TokenKind::Word(w) = token.kind else {
                        unreachable!()
                    };
                    children.push(self.object(token.offset, &w)?);
                }
                if children.is_empty() {
                    self.warn_at(offset, "union without objects");
                }
                object.shape = ObjectShape::Union(children);
            }
            "object" => {
                let (name_offset, name) = self.identifier()?;
                match self.symbols.get(&name) {
                    Some(Value::Object(declared)) => {
                        let mut declared = (**declared).clone();
                        declared.offset = offset;
                        object = declared;
                    }
                    Some(other) => {
                        return self.error_at(
                            name_offset,
                            format!("'{name}' is {}, not an object", other.kind_name()),
                        );
                    }
                    None => {
                        return self.error_at(
                            name_offset,
                            format!("unknown object '{name}' (not declared)"),
                        );
                    }
                }
            }
            _ => return self.error_at(offset, format!("'{word}' is not an object")),
        }
        self.object_modifiers(&mut object, word, open_allowed, &mut open)?;
        if open
            && let ObjectShape::Primitive(
                ShapeDescription::Cylinder { open: o, .. } | ShapeDescription::Cone { open: o, .. },
            ) = &mut object.shape
        {
            *o = true;
        }
        self.leave();
        Ok(object)
    }

    /// Modifiers up to the closing `}` of an object.
    fn object_modifiers(
        &mut self,
        object: &mut PovObject,
        kind: &str,
        open_allowed: bool,
        open: &mut bool,
    ) -> Parsed<()> {
        let context = format!("a {kind}");
        loop {
            let token = self.advance();
            let word = match &token.kind {
                TokenKind::Symbol('}') => return Ok(()),
                TokenKind::Word(w) => w.clone(),
                TokenKind::End => {
                    return self.error_at(
                        token.offset,
                        format!("expected '}}' to close {context}, found the end of the file"),
                    );
                }
                _ => {
                    return self.error_at(
                        token.offset,
                        format!(
                            "expected an object modifier or '}}' in {context}, found {}",
                            super::parser::describe(&token.kind)
                        ),
                    );
                }
            };
            let offset = token.offset;
            match word.as_str() {
                w if TransformKeyword::from_word(w).is_some() => {
                    let transform = self.transform_after(offset, w)?;
                    object.transform(&transform);
                }
                "texture" => {
                    if object.texture.is_some() {
                        return self.unsupported(
                            offset,
                            "texture",
                            &format!("{context} that already has a texture (layered textures)"),
                        );
                    }
                    object.texture = Some(self.texture(TextureSpec::default())?);
                }
                "pigment" => {
                    let mut texture = object.texture.take().unwrap_or_default();
                    texture.pigment = self.pigment(texture.pigment)?;
                    object.texture = Some(texture);
                }
                "finish" => {
                    let mut texture = object.texture.take().unwrap_or_default();
                    texture.finish = self.finish(texture.finish)?;
                    object.texture = Some(texture);
                }
                "interior" => {
                    let base = object.interior.take().unwrap_or_default();
                    object.interior = Some(self.interior(base)?);
                }
                "material" => {
                    self.block("a material", |p, _, w| {
                        match w {
                            "texture" => {
                                object.texture =
                                    Some(p.texture(object.texture.take().unwrap_or_default())?)
                            }
                            "interior" => {
                                let base = object.interior.take().unwrap_or_default();
                                object.interior = Some(p.interior(base)?);
                            }
                            _ => return Ok(false),
                        }
                        Ok(true)
                    })?;
                }
                "no_shadow" => object.no_shadow = true,
                "hollow" => {
                    self.flag()?;
                    self.warn_at(offset, "hollow only matters for media and fog, which prism does not render; ignored");
                }
                "inverse" => match &mut object.shape {
                    ObjectShape::Primitive(ShapeDescription::Plane { .. }) => {
                        object.inverse = !object.inverse
                    }
                    _ => {
                        return self.unsupported(
                            offset,
                            "inverse",
                            &format!("{context} (prism supports inverse on planes only)"),
                        );
                    }
                },
                "open" if open_allowed => *open = true,
                "sturm" | "split_union" => {
                    self.flag()?;
                    self.warn_at(offset, format!("{word} only changes how POV-Ray solves or bounds the object, not the image; ignored"));
                }
                // double_illuminate, no_image, clipped_by, photons, …: outside the subset.
                _ => return self.unsupported(offset, &word, &context),
            }
        }
    }

    /// `<a>, <b>, <c>` (or with normals after each vertex for smooth triangles), without braces.
    fn triangle_body(&mut self, smooth: bool) -> Parsed<Triangle> {
        let mut vertices = [Vec3::ZERO; 3];
        let mut normals = [Vec3::ZERO; 3];
        for i in 0..3 {
            if i > 0 {
                self.optional_comma();
            }
            vertices[i] = self.vector3()?.as_vec3();
            if smooth {
                self.optional_comma();
                normals[i] = self
                    .nonzero_vector("a smooth triangle's normal")?
                    .normalize()
                    .as_vec3();
            }
        }
        Ok(Triangle::new(vertices, smooth.then_some(normals), None))
    }

    /// `triangle { … }` and `smooth_triangle { … }` entries of a `mesh`, up to its first modifier.
    fn mesh_triangles(&mut self) -> Parsed<Vec<Triangle>> {
        let mut triangles = Vec::new();
        loop {
            let smooth = if self.at_word("triangle") {
                false
            } else if self.at_word("smooth_triangle") {
                true
            } else {
                break;
            };
            self.advance();
            self.expect_symbol('{')?;
            triangles.push(self.triangle_body(smooth)?);
            if !self.accept_symbol('}') {
                let offset = self.offset();
                if self.at_word("texture") {
                    return self.unsupported(
                        offset,
                        "texture",
                        "a mesh triangle (per-triangle textures)",
                    );
                }
                return self.expected("'}' after the triangle's vertices");
            }
        }
        if self.at_word("inside_vector") {
            self.advance();
            self.vector3()?;
        }
        if triangles.is_empty() {
            return self.error_at(self.offset(), "a mesh needs at least one triangle");
        }
        Ok(flatten_uniform_normals(triangles))
    }

    /// `mesh2 { vertex_vectors { n, … } [normal_vectors { n, … }] face_indices { n, … } [normal_indices …] }`.
    fn mesh2_triangles(&mut self) -> Parsed<Vec<Triangle>> {
        let mut vertices: Vec<DVec3> = Vec::new();
        let mut normals: Vec<DVec3> = Vec::new();
        let mut faces: Vec<[i64; 3]> = Vec::new();
        let mut normal_faces: Option<Vec<[i64; 3]>> = None;
        let mut face_offset = self.offset();
        loop {
            let offset = self.offset();
            let section = match &self.peek().kind {
                TokenKind::Word(w) => w.clone(),
                _ => break,
            };
            match section.as_str() {
                "vertex_vectors" => {
                    self.advance();
                    vertices = self.vector_list()?;
                }
                "normal_vectors" => {
                    self.advance();
                    normals = self.vector_list()?;
                }
                "face_indices" => {
                    self.advance();
                    face_offset = offset;
                    faces = self.index_list()?;
                }
                "normal_indices" => {
                    self.advance();
                    normal_faces = Some(self.index_list()?);
                }
                "uv_vectors" | "uv_indices" | "texture_list" | "inside_vector" => {
                    return self.unsupported(offset, &section, "a mesh2");
                }
                _ => break,
            }
        }
        if vertices.is_empty() || faces.is_empty() {
            return self.error_at(face_offset, "a mesh2 needs vertex_vectors and face_indices");
        }
        let normal_faces = match normal_faces {
            Some(n) if n.len() != faces.len() => {
                return self.error_at(
                    face_offset,
                    "normal_indices must list as many triangles as face_indices",
                );
            }
            Some(n) => Some(n),
            // Without normal_indices POV-Ray indexes the normals like the vertices, and needs as many.
            None if !normals.is_empty() && normals.len() != vertices.len() => {
                return self.error_at(
                    face_offset,
                    "normal_vectors without normal_indices must list one normal per vertex",
                );
            }
            None if !normals.is_empty() => Some(faces.clone()),
            None => None,
        };
        let vertex =
            |i: i64, list: &[DVec3]| usize::try_from(i).ok().and_then(|i| list.get(i)).copied();
        let mut triangles = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            let mut v = [Vec3::ZERO; 3];
            for k in 0..3 {
                match vertex(face[k], &vertices) {
                    Some(p) => v[k] = p.as_vec3(),
                    None => {
                        return self.error_at(
                            face_offset,
                            format!(
                                "face {f} refers to vertex {} of {}",
                                face[k],
                                vertices.len()
                            ),
                        );
                    }
                }
            }
            let mut n = None;
            if let Some(nf) = &normal_faces {
                let mut ns = [Vec3::ZERO; 3];
                for k in 0..3 {
                    match vertex(nf[f][k], &normals).and_then(DVec3::try_normalize) {
                        Some(p) => ns[k] = p.as_vec3(),
                        None => {
                            return self.error_at(
                                face_offset,
                                format!(
                                    "face {f} refers to normal {} of {} (or a zero normal)",
                                    nf[f][k],
                                    normals.len()
                                ),
                            );
                        }
                    }
                }
                n = Some(ns);
            }
            triangles.push(Triangle::new(v, n, None));
        }
        Ok(flatten_uniform_normals(triangles))
    }

    /// `{ n, <…>, <…>, … }`.
    fn vector_list(&mut self) -> Parsed<Vec<DVec3>> {
        self.expect_symbol('{')?;
        let count = self.count()?;
        let mut list = Vec::with_capacity(count.min(1 << 20));
        for _ in 0..count {
            self.optional_comma();
            list.push(self.vector3()?);
        }
        self.optional_comma();
        self.expect_symbol('}')?;
        Ok(list)
    }

    /// `{ n, <a, b, c>, … }` of integer triples.
    fn index_list(&mut self) -> Parsed<Vec<[i64; 3]>> {
        self.expect_symbol('{')?;
        let count = self.count()?;
        let mut list = Vec::with_capacity(count.min(1 << 20));
        for _ in 0..count {
            self.optional_comma();
            let offset = self.offset();
            let v = self.expression()?;
            if v.length != 3 {
                return self.error_at(offset, "expected <a, b, c> vertex indices");
            }
            let mut index = [0i64; 3];
            for (i, &c) in index.iter_mut().zip(&v.components[..3]) {
                if c.fract() != 0.0 || !c.is_finite() {
                    return self.error_at(offset, "indices must be whole numbers");
                }
                *i = c as i64;
            }
            list.push(index);
        }
        self.optional_comma();
        self.expect_symbol('}')?;
        Ok(list)
    }

    /// The element count opening a mesh2 list.
    fn count(&mut self) -> Parsed<usize> {
        let offset = self.offset();
        let n = self.float()?;
        if !(n >= 0.0) || n.fract() != 0.0 || n > 1e8 {
            return self.error_at(offset, "expected a non-negative whole count");
        }
        Ok(n as usize)
    }

    /// A float > 0.
    pub(super) fn positive_float(&mut self, what: &str) -> Parsed<f64> {
        let offset = self.offset();
        let v = self.float()?;
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            self.error_at(offset, format!("{what} must be positive, found {v}"))
        }
    }

    /// A float ≥ 0.
    fn nonnegative_float(&mut self, what: &str) -> Parsed<f64> {
        let offset = self.offset();
        let v = self.float()?;
        if v >= 0.0 && v.is_finite() {
            Ok(v)
        } else {
            self.error_at(offset, format!("{what} must not be negative, found {v}"))
        }
    }

    /// A vector of non-zero length.
    fn nonzero_vector(&mut self, what: &str) -> Parsed<DVec3> {
        let offset = self.offset();
        let v = self.vector3()?;
        if v.length() > 1e-10 && v.is_finite() {
            Ok(v)
        } else {
            self.error_at(offset, format!("{what} must be a non-zero vector"))
        }
    }
}

/// POV-Ray's `Parse_Mesh`/`Parse_Mesh2` mark a triangle smooth only when its vertex normals differ; with
/// three equal normals it is flat, shaded with its geometric normal.
fn flatten_uniform_normals(mut triangles: Vec<Triangle>) -> Vec<Triangle> {
    for t in &mut triangles {
        if let Some([a, b, c]) = t.normals() {
            let differ = |p: Vec3, q: Vec3| (p - q).length_squared() > 1e-10;
            if !differ(a, b) && !differ(a, c) {
                t.clear_normals();
            }
        }
    }
    triangles
}
