//! From the object graph to the typed [`MitsubaScene`]: each plugin reads its parameters with Mitsuba 3's
//! names, types and defaults (the `props.get…` calls of its source file), references are resolved, colours
//! are converted as Mitsuba's RGB variants convert them ([`super::spectra`]), file names are resolved
//! against the scene's folder, and any parameter a plugin does not read is an error at its place (Mitsuba
//! would only warn about an unreferenced property; here it is refused, so nothing is silently dropped).

use std::cell::Cell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat3, DMat4, DVec3};

use super::ior::{named_conductor, named_ior};
use super::reader::{Graph, Located, Read};
use super::scene::{
    Bsdf, BsdfKind, ColorParam, Distribution, Emitter, EmitterKind, Film, FilterKind, FloatParam,
    FovAxis, Integrator, IntegratorKind, MitsubaScene, ReconstructionFilter, Roughness, Sampler,
    Sensor, Shape, ShapeKind, Texture, TextureKind,
};
use super::spectra::{self, Usage};
use super::transforms;
use super::values::{Category, Node, Property, SpectrumValue, Value};
use super::xml::Location;
use std::sync::Arc;

use crate::radiance::Rgb;
use crate::radiance::spectral::blackbody::Blackbody;
use crate::radiance::spectral::{MeasuredSpectrum, SpectralCurve, Spectrum, TabulatedSpectrum};

/// Deepest chain of references followed (a reference cycle would otherwise never end).
const MAX_REFERENCE_DEPTH: usize = 32;

struct Context<'a> {
    ids: HashMap<&'a str, &'a Node>,
    aliases: &'a HashMap<String, String>,
    folder: PathBuf,
    depth: Cell<usize>,
    /// The area emitter nodes shapes have taken (by address), each by one shape only.
    attached_emitters: std::cell::RefCell<std::collections::HashSet<*const Node>>,
}

fn collect_ids<'a>(node: &'a Node, ids: &mut HashMap<&'a str, &'a Node>) {
    if let Some(id) = &node.id {
        ids.insert(id.as_str(), node);
    }
    for property in &node.properties {
        if let Value::Object(child) = &property.value {
            collect_ids(child, ids);
        }
    }
}

/// Builds the typed scene from the graph of the file at `path`.
pub fn build(graph: &Graph, path: &Path) -> Read<MitsubaScene> {
    let mut ids = HashMap::new();
    collect_ids(&graph.root, &mut ids);
    let context = Context {
        ids,
        aliases: &graph.aliases,
        folder: path.parent().map_or_else(PathBuf::new, Path::to_path_buf),
        depth: Cell::new(0),
        attached_emitters: std::cell::RefCell::default(),
    };
    let mut scene = MitsubaScene {
        source: path.to_owned(),
        version: graph.version.clone(),
        integrator: None,
        sensors: Vec::new(),
        shapes: Vec::new(),
        emitters: Vec::new(),
        bsdfs: Vec::new(),
        textures: Vec::new(),
    };
    let mut top_level_area_emitters = Vec::new();
    for property in &graph.root.properties {
        let node = context.object(property)?;
        match node.category {
            Category::Integrator => {
                if scene.integrator.is_some() {
                    return Err((node.at, "a scene can have only one <integrator>".to_owned()));
                }
                scene.integrator = Some(context.integrator(node)?);
            }
            Category::Sensor => scene.sensors.push(context.sensor(node)?),
            Category::Shape => scene.shapes.push(context.shape(node)?),
            Category::Emitter => {
                let emitter = context.emitter(node)?;
                if matches!(emitter.kind, EmitterKind::Area { .. }) {
                    // Declared here for a shape to take by reference (Mitsuba allows it), checked below.
                    top_level_area_emitters.push(node);
                } else {
                    scene.emitters.push(emitter);
                }
            }
            Category::Bsdf => scene.bsdfs.push(context.bsdf(node)?),
            Category::Texture => scene.textures.push(context.texture(node, Usage::Bounded)?),
            Category::Medium | Category::Phase | Category::Volume => {
                return Err((
                    node.at,
                    format!(
                        "not supported yet: <{}> (participating media)",
                        node.category.tag()
                    ),
                ));
            }
            other => {
                return Err((
                    node.at,
                    format!("<{}> cannot appear directly inside <scene>", other.tag()),
                ));
            }
        }
    }
    // Mitsuba refuses an area emitter no shape takes when it builds the scene.
    let attached = context.attached_emitters.borrow();
    if let Some(node) = top_level_area_emitters
        .iter()
        .find(|node| !attached.contains(&std::ptr::from_ref::<Node>(node)))
    {
        return Err((
            node.at,
            "an area emitter must be attached to a <shape> (nested in it, or taken by <ref id>)"
                .to_owned(),
        ));
    }
    drop(attached);
    Ok(scene)
}

/// A node's properties being read: what has been read is marked, [`Props::finish`] refuses the rest.
struct Props<'a, 'c> {
    node: &'a Node,
    used: Vec<bool>,
    context: &'c Context<'a>,
}

impl<'a> Context<'a> {
    fn props<'c>(&'c self, node: &'a Node) -> Props<'a, 'c> {
        Props {
            node,
            used: vec![false; node.properties.len()],
            context: self,
        }
    }

    /// The object a property holds, following a reference.
    fn object(&self, property: &'a Property) -> Read<&'a Node> {
        match &property.value {
            Value::Object(node) => Ok(node),
            Value::Reference(id) => {
                let target = self.aliases.get(id).map_or(id.as_str(), String::as_str);
                self.ids.get(target).copied().ok_or_else(|| {
                    (
                        property.at,
                        format!("reference to an undefined id \"{id}\""),
                    )
                })
            }
            other => Err((
                property.at,
                format!(
                    "unexpected property '{}' ({}) here: expected an object",
                    property.name,
                    other.kind()
                ),
            )),
        }
    }

    fn enter(&self, at: Location) -> Read<()> {
        let depth = self.depth.get() + 1;
        if depth > MAX_REFERENCE_DEPTH {
            return Err((
                at,
                "references nest too deeply (is an object referring to itself?)".to_owned(),
            ));
        }
        self.depth.set(depth);
        Ok(())
    }

    fn leave(&self) {
        self.depth.set(self.depth.get().saturating_sub(1));
    }

    fn resolve_file(&self, name: &str, at: Location) -> Read<PathBuf> {
        let path = Path::new(name);
        let resolved = if path.is_absolute() {
            path.to_path_buf()
        } else {
            self.folder.join(path)
        };
        if !resolved.is_file() {
            return Err((at, format!("file \"{}\" not found", resolved.display())));
        }
        Ok(resolved)
    }

    fn integrator(&self, node: &'a Node) -> Read<Integrator> {
        let mut p = self.props(node);
        let hide_emitters = p.boolean("hide_emitters", false)?;
        let (kind, max_depth, rr_depth) = match node.plugin.as_str() {
            "path" => {
                let max_depth = p.integer("max_depth", -1)?;
                if max_depth < -1 {
                    return Err((
                        p.at("max_depth"),
                        "\"max_depth\" must be set to -1 (infinite) or a value >= 0".to_owned(),
                    ));
                }
                let rr_depth = p.integer("rr_depth", 5)?;
                if rr_depth <= 0 {
                    return Err((
                        p.at("rr_depth"),
                        "\"rr_depth\" must be set to a value greater than zero".to_owned(),
                    ));
                }
                (IntegratorKind::Path, max_depth, rr_depth)
            }
            "direct" => {
                let shading = p.count("shading_samples", 1)?;
                let emitter_samples = p.count("emitter_samples", shading)?;
                let bsdf_samples = p.count("bsdf_samples", shading)?;
                (
                    IntegratorKind::Direct {
                        emitter_samples,
                        bsdf_samples,
                    },
                    2,
                    5,
                )
            }
            other => return Err(unsupported(node, other, "integrator", "path, direct")),
        };
        p.finish()?;
        Ok(Integrator {
            kind,
            max_depth: i32::try_from(max_depth).unwrap_or(i32::MAX),
            rr_depth: i32::try_from(rr_depth).unwrap_or(i32::MAX),
            hide_emitters,
            at: node.at,
        })
    }

    fn sensor(&self, node: &'a Node) -> Read<Sensor> {
        if node.plugin != "perspective" {
            return Err(unsupported(node, &node.plugin, "sensor", "perspective"));
        }
        let mut p = self.props(node);
        let to_world = p.transform("to_world")?;
        let fov = p.optional_float("fov")?;
        let fov_axis_text = p.string("fov_axis", "x")?;
        let fov_axis = match fov_axis_text.to_ascii_lowercase().as_str() {
            "x" => FovAxis::X,
            "y" => FovAxis::Y,
            "diagonal" => FovAxis::Diagonal,
            "smaller" => FovAxis::Smaller,
            "larger" => FovAxis::Larger,
            other => {
                return Err((
                    p.at("fov_axis"),
                    format!(
                        "unknown fov_axis \"{other}\": expected x, y, diagonal, smaller or larger"
                    ),
                ));
            }
        };
        let focal_length_mm = match p.take("focal_length") {
            None => None,
            Some(property) => {
                if fov.is_some() {
                    return Err((
                        property.at,
                        "please specify either a focal length ('focal_length') or a field of view ('fov')".to_owned(),
                    ));
                }
                Some(focal_length(property)?)
            }
        };
        let near_clip = p.float("near_clip", 1e-2)?;
        let far_clip = p.float("far_clip", 1e4)?;
        if !(near_clip > 0.0 && far_clip > near_clip) {
            return Err((
                node.at,
                format!(
                    "clip distances must satisfy 0 < near_clip < far_clip, found {near_clip} and {far_clip}"
                ),
            ));
        }
        let principal_point_offset = [
            p.float("principal_point_offset_x", 0.0)?,
            p.float("principal_point_offset_y", 0.0)?,
        ];
        let mut film = None;
        let mut sampler = None;
        for property in p.remaining_objects() {
            let child = self.object(property)?;
            match child.category {
                Category::Film if film.is_none() => film = Some(self.film(child)?),
                Category::Sampler if sampler.is_none() => sampler = Some(self.sampler(child)?),
                Category::Film | Category::Sampler => {
                    return Err((
                        child.at,
                        format!("a sensor can have only one <{}>", child.category.tag()),
                    ));
                }
                other => {
                    return Err((
                        child.at,
                        format!("<{}> cannot appear inside a <sensor>", other.tag()),
                    ));
                }
            }
        }
        p.finish()?;
        let film = match film {
            Some(film) => film,
            None => Film::default_at(node.at),
        };
        let sampler = sampler.unwrap_or(Sampler {
            kind: "independent".to_owned(),
            jitter: true,
            sample_count: 4,
            seed: 0,
            at: node.at,
        });
        let aspect = f64::from(film.width) / f64::from(film.height);
        let (fov_degrees, axis) = match (fov, focal_length_mm) {
            (Some(fov), _) => (fov, fov_axis),
            (None, focal) => {
                let f = focal.unwrap_or(50.0);
                let diagonal = 2.0 * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * f)).atan();
                (diagonal.to_degrees(), FovAxis::Diagonal)
            }
        };
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
            return Err((
                node.at,
                format!("the field of view must be between 0 and 180 degrees, found {fov_degrees}"),
            ));
        }
        Ok(Sensor {
            to_world,
            x_fov_degrees: x_fov(fov_degrees, axis, aspect),
            fov,
            fov_axis,
            focal_length_mm,
            near_clip,
            far_clip,
            principal_point_offset,
            film,
            sampler,
            at: node.at,
        })
    }

    fn film(&self, node: &'a Node) -> Read<Film> {
        if node.plugin != "hdrfilm" {
            return Err(unsupported(node, &node.plugin, "film", "hdrfilm"));
        }
        let mut p = self.props(node);
        let width = p.count("width", 768)?;
        let height = p.count("height", 576)?;
        let crop = [
            p.count("crop_offset_x", 0)?,
            p.count("crop_offset_y", 0)?,
            p.count("crop_width", width)?,
            p.count("crop_height", height)?,
        ];
        if width == 0 || height == 0 {
            return Err((
                node.at,
                format!("the film must be at least 1×1, found {width}×{height}"),
            ));
        }
        if u64::from(crop[0]) + u64::from(crop[2]) > u64::from(width)
            || u64::from(crop[1]) + u64::from(crop[3]) > u64::from(height)
            || crop[2] == 0
            || crop[3] == 0
        {
            return Err((node.at, "invalid crop window specification".to_owned()));
        }
        let pixel_format = p.string("pixel_format", "rgb")?;
        let component_format = p.string("component_format", "float16")?;
        let file_format = p.string("file_format", "openexr")?;
        let sample_border = p.boolean("sample_border", false)?;
        let mut rfilter = None;
        for property in p.remaining_objects() {
            let child = self.object(property)?;
            if child.category != Category::Rfilter {
                return Err((
                    child.at,
                    format!("<{}> cannot appear inside a <film>", child.category.tag()),
                ));
            }
            if rfilter.is_some() {
                return Err((
                    child.at,
                    "a film can only have one reconstruction filter".to_owned(),
                ));
            }
            rfilter = Some(self.rfilter(child)?);
        }
        p.finish()?;
        Ok(Film {
            width,
            height,
            crop: (crop != [0, 0, width, height]).then_some(crop),
            pixel_format,
            component_format,
            file_format,
            sample_border,
            rfilter: rfilter.unwrap_or(ReconstructionFilter {
                kind: FilterKind::Gaussian { stddev: 0.5 },
                at: node.at,
            }),
            at: node.at,
        })
    }

    fn rfilter(&self, node: &'a Node) -> Read<ReconstructionFilter> {
        let mut p = self.props(node);
        let kind = match node.plugin.as_str() {
            "box" => FilterKind::Box,
            "tent" => FilterKind::Tent,
            "gaussian" => FilterKind::Gaussian {
                stddev: p.float("stddev", 0.5)?,
            },
            other => {
                return Err(unsupported(node, other, "rfilter", "box, tent, gaussian"));
            }
        };
        p.finish()?;
        Ok(ReconstructionFilter { kind, at: node.at })
    }

    fn sampler(&self, node: &'a Node) -> Read<Sampler> {
        let mut p = self.props(node);
        let jitter = match node.plugin.as_str() {
            "independent" | "ldsampler" => true,
            "stratified" | "multijitter" | "orthogonal" => p.boolean("jitter", true)?,
            other => {
                return Err(unsupported(
                    node,
                    other,
                    "sampler",
                    "independent, stratified, multijitter, orthogonal, ldsampler",
                ));
            }
        };
        let sample_count = p.count("sample_count", 4)?;
        let seed = p.count("seed", 0)?;
        p.finish()?;
        if sample_count == 0 {
            return Err((node.at, "sample_count must be at least 1".to_owned()));
        }
        Ok(Sampler {
            kind: node.plugin.clone(),
            jitter,
            sample_count,
            seed,
            at: node.at,
        })
    }

    fn shape(&self, node: &'a Node) -> Read<Shape> {
        let mut p = self.props(node);
        let flip_normals = p.boolean("flip_normals", false)?;
        let to_world = p.transform("to_world")?;
        let kind = match node.plugin.as_str() {
            "sphere" => ShapeKind::Sphere {
                center: p.point("center", DVec3::ZERO)?,
                radius: p.float("radius", 1.0)?,
            },
            "rectangle" => ShapeKind::Rectangle,
            "cube" => ShapeKind::Cube,
            "disk" => ShapeKind::Disk,
            "obj" | "ply" => {
                let Some(property) = p.take("filename") else {
                    return Err((node.at, format!("{} needs a 'filename'", node.describe())));
                };
                let Value::String(name) = &property.value else {
                    return Err(wrong_type(property, "a string"));
                };
                let filename = self.resolve_file(name, property.at)?;
                let face_normals = p.boolean("face_normals", false)?;
                if node.plugin == "obj" {
                    ShapeKind::Obj {
                        filename,
                        face_normals,
                        flip_tex_coords: p.boolean("flip_tex_coords", true)?,
                    }
                } else {
                    ShapeKind::Ply {
                        filename,
                        face_normals,
                        flip_tex_coords: p.boolean("flip_tex_coords", false)?,
                    }
                }
            }
            other => {
                return Err(unsupported(
                    node,
                    other,
                    "shape",
                    "sphere, rectangle, cube, disk, obj, ply",
                ));
            }
        };
        if let ShapeKind::Sphere { radius, .. } = kind
            && !(radius > 0.0)
        {
            return Err((
                p.at("radius"),
                format!("the sphere radius must be > 0, found {radius}"),
            ));
        }
        let mut bsdf = None;
        let mut emitter = None;
        for property in p.remaining_objects() {
            let child = self.object(property)?;
            match child.category {
                Category::Bsdf => {
                    if bsdf.is_some() {
                        return Err((child.at, "a shape can have only one <bsdf>".to_owned()));
                    }
                    bsdf = Some(self.bsdf(child)?);
                }
                Category::Emitter => {
                    if emitter.is_some() {
                        return Err((child.at, "a shape can have only one <emitter>".to_owned()));
                    }
                    let e = self.emitter(child)?;
                    if !matches!(e.kind, EmitterKind::Area { .. }) {
                        return Err((
                            child.at,
                            format!(
                                "a <{}> emitter cannot be attached to a shape (only area emitters can)",
                                e.kind.plugin()
                            ),
                        ));
                    }
                    if !self
                        .attached_emitters
                        .borrow_mut()
                        .insert(std::ptr::from_ref(child))
                    {
                        return Err((
                            property.at,
                            "this area emitter is already attached to another shape (Mitsuba attaches an emitter to one shape only)"
                                .to_owned(),
                        ));
                    }
                    emitter = Some(e);
                }
                Category::Medium => {
                    return Err((
                        child.at,
                        "not supported yet: <medium> (participating media)".to_owned(),
                    ));
                }
                other => {
                    return Err((
                        child.at,
                        format!("<{}> cannot appear inside a <shape>", other.tag()),
                    ));
                }
            }
        }
        p.finish()?;
        Ok(Shape {
            kind,
            to_world,
            flip_normals,
            bsdf,
            emitter,
            id: node.id.clone(),
            at: node.at,
        })
    }

    fn bsdf(&self, node: &'a Node) -> Read<Bsdf> {
        self.enter(node.at)?;
        let result = self.bsdf_inner(node);
        self.leave();
        result
    }

    fn bsdf_inner(&self, node: &'a Node) -> Read<Bsdf> {
        if node.category != Category::Bsdf {
            return Err((
                node.at,
                format!("expected a <bsdf>, found {}", node.describe()),
            ));
        }
        let mut p = self.props(node);
        let kind = match node.plugin.as_str() {
            "diffuse" => BsdfKind::Diffuse {
                reflectance: p.color("reflectance", 0.5, Usage::Bounded)?,
            },
            "conductor" | "roughconductor" => {
                let roughness = if node.plugin == "roughconductor" {
                    Some(p.roughness(true)?)
                } else {
                    None
                };
                let (eta, k, material) = p.conductor_index()?;
                let specular_reflectance = p.color("specular_reflectance", 1.0, Usage::Bounded)?;
                match roughness {
                    None => BsdfKind::Conductor {
                        eta,
                        k,
                        material,
                        specular_reflectance,
                    },
                    Some(roughness) => BsdfKind::RoughConductor {
                        roughness,
                        eta,
                        k,
                        material,
                        specular_reflectance,
                    },
                }
            }
            "dielectric" | "roughdielectric" | "thindielectric" => {
                let roughness = if node.plugin == "roughdielectric" {
                    Some(p.roughness(true)?)
                } else {
                    None
                };
                let int_ior = p.ior("int_ior", "bk7")?;
                let ext_ior = p.ior("ext_ior", "air")?;
                if int_ior < 0.0 || ext_ior < 0.0 || int_ior == ext_ior {
                    return Err((
                        node.at,
                        "the interior and exterior indices of refraction must be positive and differ".to_owned(),
                    ));
                }
                let specular_reflectance = p.color("specular_reflectance", 1.0, Usage::Bounded)?;
                let specular_transmittance =
                    p.color("specular_transmittance", 1.0, Usage::Bounded)?;
                match (node.plugin.as_str(), roughness) {
                    ("roughdielectric", Some(roughness)) => BsdfKind::RoughDielectric {
                        roughness,
                        int_ior,
                        ext_ior,
                        specular_reflectance,
                        specular_transmittance,
                    },
                    ("thindielectric", _) => BsdfKind::ThinDielectric {
                        int_ior,
                        ext_ior,
                        specular_reflectance,
                        specular_transmittance,
                    },
                    _ => BsdfKind::Dielectric {
                        int_ior,
                        ext_ior,
                        specular_reflectance,
                        specular_transmittance,
                    },
                }
            }
            "plastic" | "roughplastic" => {
                let roughness = if node.plugin == "roughplastic" {
                    Some(p.roughness(false)?)
                } else {
                    None
                };
                let int_ior = p.ior("int_ior", "polypropylene")?;
                let ext_ior = p.ior("ext_ior", "air")?;
                if int_ior < 0.0 || ext_ior < 0.0 {
                    return Err((
                        node.at,
                        "the interior and exterior indices of refraction must be positive"
                            .to_owned(),
                    ));
                }
                let diffuse_reflectance = p.color("diffuse_reflectance", 0.5, Usage::Bounded)?;
                let specular_reflectance = p.color("specular_reflectance", 1.0, Usage::Bounded)?;
                let nonlinear = p.boolean("nonlinear", false)?;
                match roughness {
                    None => BsdfKind::Plastic {
                        int_ior,
                        ext_ior,
                        diffuse_reflectance,
                        specular_reflectance,
                        nonlinear,
                    },
                    Some(roughness) => BsdfKind::RoughPlastic {
                        roughness,
                        int_ior,
                        ext_ior,
                        diffuse_reflectance,
                        specular_reflectance,
                        nonlinear,
                    },
                }
            }
            "twosided" => {
                // src/bsdfs/twosided.cpp: nested BSDFs with a transmission lobe are refused unless
                // `allow_transmission` (checked when the BSDF is built, see convert.rs).
                let allow_transmission = p.boolean("allow_transmission", false)?;
                let mut nested = Vec::new();
                for property in p.remaining_objects() {
                    nested.push(self.bsdf(self.object(property)?)?);
                }
                let mut nested = nested.into_iter();
                match (nested.next(), nested.next(), nested.next()) {
                    (Some(front), back, None) => {
                        for b in std::iter::once(&front).chain(back.as_ref()) {
                            if matches!(b.kind, BsdfKind::TwoSided { .. }) {
                                return Err((
                                    b.at,
                                    "a twosided BSDF cannot contain another twosided BSDF"
                                        .to_owned(),
                                ));
                            }
                        }
                        BsdfKind::TwoSided {
                            front: Box::new(front),
                            back: back.map(Box::new),
                            allow_transmission,
                        }
                    }
                    _ => {
                        return Err((
                            node.at,
                            "a twosided BSDF needs one or two nested BSDFs".to_owned(),
                        ));
                    }
                }
            }
            other => {
                return Err(unsupported(
                    node,
                    other,
                    "bsdf",
                    "diffuse, conductor, roughconductor, dielectric, roughdielectric, thindielectric, plastic, roughplastic, twosided",
                ));
            }
        };
        p.finish()?;
        Ok(Bsdf {
            kind,
            id: node.id.clone(),
            at: node.at,
        })
    }

    fn emitter(&self, node: &'a Node) -> Read<Emitter> {
        let mut p = self.props(node);
        let sampling_weight = p.float("sampling_weight", 1.0)? as f32;
        let kind = match node.plugin.as_str() {
            "point" => {
                let position = match (p.take("position"), p.take("to_world")) {
                    (Some(_), Some(t)) => {
                        return Err((t.at, "only one of the parameters 'position' and 'to_world' can be specified at the same time".to_owned()));
                    }
                    (Some(property), None) => point_of(property)?,
                    (None, Some(property)) => transform_of(property)?.transform_point3(DVec3::ZERO),
                    (None, None) => DVec3::ZERO,
                };
                EmitterKind::Point {
                    position,
                    intensity: p.constant_color("intensity", 1.0, Usage::Emitter)?,
                }
            }
            "directional" => {
                let direction = match (p.take("direction"), p.take("to_world")) {
                    (Some(_), Some(t)) => {
                        return Err((t.at, "only one of the parameters 'direction' and 'to_world' can be specified at the same time".to_owned()));
                    }
                    (Some(property), None) => point_of(property)?,
                    (None, Some(property)) => transform_of(property)?.transform_vector3(DVec3::Z),
                    (None, None) => DVec3::Z,
                };
                let Some(direction) = direction.try_normalize() else {
                    return Err((
                        node.at,
                        "the direction of a directional emitter must be non-zero".to_owned(),
                    ));
                };
                EmitterKind::Directional {
                    direction,
                    irradiance: p.constant_color("irradiance", 1.0, Usage::Emitter)?,
                }
            }
            "area" => {
                if let Some(property) = p.take("to_world") {
                    return Err((
                        property.at,
                        "an area emitter takes no 'to_world': it uses its shape's transform"
                            .to_owned(),
                    ));
                }
                EmitterKind::Area {
                    radiance: p.color("radiance", 1.0, Usage::Emitter)?,
                }
            }
            "constant" => EmitterKind::Constant {
                radiance: p.constant_color("radiance", 1.0, Usage::Emitter)?,
            },
            "envmap" => {
                let Some(property) = p.take("filename") else {
                    return Err((node.at, "an envmap needs a 'filename'".to_owned()));
                };
                let Value::String(name) = &property.value else {
                    return Err(wrong_type(property, "a string"));
                };
                EmitterKind::EnvMap {
                    filename: self.resolve_file(name, property.at)?,
                    scale: p.float("scale", 1.0)? as f32,
                    to_world: p.transform("to_world")?,
                    mis_compensation: p.boolean("mis_compensation", false)?,
                }
            }
            other => {
                return Err(unsupported(
                    node,
                    other,
                    "emitter",
                    "point, area, constant, directional, envmap",
                ));
            }
        };
        p.finish()?;
        Ok(Emitter {
            kind,
            sampling_weight,
            id: node.id.clone(),
            at: node.at,
        })
    }

    fn texture(&self, node: &'a Node, usage: Usage) -> Read<Texture> {
        self.enter(node.at)?;
        let result = self.texture_inner(node, usage);
        self.leave();
        result
    }

    fn texture_inner(&self, node: &'a Node, usage: Usage) -> Read<Texture> {
        let mut p = self.props(node);
        let to_uv = p.uv_transform()?;
        let kind = match node.plugin.as_str() {
            "checkerboard" => TextureKind::Checkerboard {
                color0: p.color("color0", 0.4, usage)?,
                color1: p.color("color1", 0.2, usage)?,
                to_uv,
            },
            "bitmap" => {
                if let Some(property) = p.take("data").or_else(|| p.take("bitmap")) {
                    return Err((
                        property.at,
                        "not supported yet: a bitmap from 'data' or 'bitmap' (give a filename)"
                            .to_owned(),
                    ));
                }
                let Some(property) = p.take("filename") else {
                    return Err((node.at, "a bitmap texture needs a 'filename'".to_owned()));
                };
                let Value::String(name) = &property.value else {
                    return Err(wrong_type(property, "a string"));
                };
                let filename = self.resolve_file(name, property.at)?;
                let filter_type = p.choice("filter_type", "bilinear", &["bilinear", "nearest"])?;
                let wrap_mode = p.choice("wrap_mode", "repeat", &["repeat", "mirror", "clamp"])?;
                let raw = p.boolean("raw", false)?;
                // Performance hints and the storage precision do not change what is looked up beyond
                // rounding (src/textures/bitmap.cpp: `auto` keeps 8-bit files as 8-bit, 16-bit ones as
                // half floats; "fp16" is its old name for "float16"). `uint8` would quantise deeper files.
                let _ = p.boolean("accel", true)?;
                let format = p.choice(
                    "format",
                    "auto",
                    &["auto", "variant", "float16", "fp16", "uint8"],
                )?;
                if format == "uint8" {
                    return Err((
                        p.at("format"),
                        "not supported yet: a bitmap with format \"uint8\" (prism stores texels as floats; \"auto\" already keeps 8-bit files exact)".to_owned(),
                    ));
                }
                TextureKind::Bitmap {
                    filename,
                    filter_type,
                    wrap_mode,
                    raw,
                    to_uv,
                }
            }
            other => return Err(unsupported(node, other, "texture", "checkerboard, bitmap")),
        };
        p.finish()?;
        Ok(Texture {
            kind,
            id: node.id.clone(),
            at: node.at,
        })
    }
}

fn unsupported(node: &Node, plugin: &str, what: &str, supported: &str) -> Located {
    if plugin.is_empty() {
        return (
            node.at,
            format!("<{what}> needs a type (one of {supported})"),
        );
    }
    (
        node.at,
        format!("not supported yet: {what} type \"{plugin}\" (prism reads {supported})"),
    )
}

fn wrong_type(property: &Property, expected: &str) -> Located {
    (
        property.at,
        format!(
            "property '{}' has the wrong type: expected {expected}, found {}",
            property.name,
            property.value.kind()
        ),
    )
}

fn point_of(property: &Property) -> Read<DVec3> {
    match &property.value {
        Value::Point(v) | Value::Vector(v) => Ok(*v),
        _ => Err(wrong_type(property, "a point or vector")),
    }
}

fn transform_of(property: &Property) -> Read<DMat4> {
    match &property.value {
        Value::Transform(m) => {
            if !transforms::is_affine(m) {
                return Err((
                    property.at,
                    "not supported yet: a projective transform (the matrix's last row must be 0 0 0 1)"
                        .to_owned(),
                ));
            }
            Ok(*m)
        }
        _ => Err(wrong_type(property, "a transform")),
    }
}

fn focal_length(property: &Property) -> Read<f64> {
    let Value::String(text) = &property.value else {
        return Err(wrong_type(property, "a string such as \"50mm\""));
    };
    let number = text.strip_suffix("mm").unwrap_or(text);
    super::reader::number(number)
        .filter(|f| *f > 0.0)
        .ok_or_else(|| {
            (
                property.at,
                format!("could not parse the focal length \"{text}\" (must be of the form <x>mm)"),
            )
        })
}

/// Mitsuba's `parse_fov`: the horizontal field of view from `fov` along `axis` at `aspect` = width/height.
#[must_use]
pub fn x_fov(fov: f64, axis: FovAxis, aspect: f64) -> f64 {
    let axis = match axis {
        FovAxis::Smaller => {
            if aspect > 1.0 {
                FovAxis::Y
            } else {
                FovAxis::X
            }
        }
        FovAxis::Larger => {
            if aspect > 1.0 {
                FovAxis::X
            } else {
                FovAxis::Y
            }
        }
        other => other,
    };
    let half = 0.5 * fov.to_radians();
    match axis {
        FovAxis::Y => (2.0 * (half.tan() * aspect).atan()).to_degrees(),
        FovAxis::Diagonal => {
            let diagonal = 2.0 * half.tan();
            let width = diagonal / (1.0 + 1.0 / (aspect * aspect)).sqrt();
            (2.0 * (width * 0.5).atan()).to_degrees()
        }
        _ => fov,
    }
}

impl Film {
    fn default_at(at: Location) -> Self {
        Self {
            width: 768,
            height: 576,
            crop: None,
            pixel_format: "rgb".to_owned(),
            component_format: "float16".to_owned(),
            file_format: "openexr".to_owned(),
            sample_border: false,
            rfilter: ReconstructionFilter {
                kind: FilterKind::Gaussian { stddev: 0.5 },
                at,
            },
            at,
        }
    }
}

fn rgb(v: DVec3) -> Rgb {
    Rgb::new(v.x as f32, v.y as f32, v.z as f32)
}

impl<'a> Props<'a, '_> {
    /// The property called `name`, marked as read.
    fn take(&mut self, name: &str) -> Option<&'a Property> {
        let index = self.node.properties.iter().position(|p| p.name == name)?;
        self.used[index] = true;
        Some(&self.node.properties[index])
    }

    /// Where a property is (the node's place when absent).
    fn at(&self, name: &str) -> Location {
        self.node
            .properties
            .iter()
            .find(|p| p.name == name)
            .map_or(self.node.at, |p| p.at)
    }

    /// Nested objects and references not read yet, in document order (marked as read).
    fn remaining_objects(&mut self) -> Vec<&'a Property> {
        let mut objects = Vec::new();
        for (index, property) in self.node.properties.iter().enumerate() {
            if !self.used[index] && matches!(property.value, Value::Object(_) | Value::Reference(_))
            {
                self.used[index] = true;
                objects.push(property);
            }
        }
        objects
    }

    /// Refuses every property not read.
    fn finish(self) -> Read<()> {
        for (index, property) in self.node.properties.iter().enumerate() {
            if !self.used[index] {
                let what = match &property.value {
                    Value::Object(node) => node.describe(),
                    other => other.kind(),
                };
                return Err((
                    property.at,
                    format!(
                        "unexpected property '{}' ({what}) in {}",
                        property.name,
                        self.node.describe()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn optional_float(&mut self, name: &str) -> Read<Option<f64>> {
        match self.take(name) {
            None => Ok(None),
            Some(property) => match property.value {
                Value::Float(v) => Ok(Some(v)),
                Value::Integer(v) => Ok(Some(v as f64)),
                _ => Err(wrong_type(property, "a float")),
            },
        }
    }

    fn float(&mut self, name: &str, default: f64) -> Read<f64> {
        Ok(self.optional_float(name)?.unwrap_or(default))
    }

    fn integer(&mut self, name: &str, default: i64) -> Read<i64> {
        match self.take(name) {
            None => Ok(default),
            Some(property) => match property.value {
                Value::Integer(v) => Ok(v),
                _ => Err(wrong_type(property, "an integer")),
            },
        }
    }

    /// A non-negative integer that fits in 32 bits.
    fn count(&mut self, name: &str, default: u32) -> Read<u32> {
        let value = self.integer(name, i64::from(default))?;
        u32::try_from(value).map_err(|_| {
            (
                self.at(name),
                format!("'{name}' must be between 0 and {}, found {value}", u32::MAX),
            )
        })
    }

    fn boolean(&mut self, name: &str, default: bool) -> Read<bool> {
        match self.take(name) {
            None => Ok(default),
            Some(property) => match property.value {
                Value::Boolean(v) => Ok(v),
                _ => Err(wrong_type(property, "a boolean")),
            },
        }
    }

    fn string(&mut self, name: &str, default: &str) -> Read<String> {
        match self.take(name) {
            None => Ok(default.to_owned()),
            Some(property) => match &property.value {
                Value::String(v) => Ok(v.clone()),
                _ => Err(wrong_type(property, "a string")),
            },
        }
    }

    fn choice(&mut self, name: &str, default: &str, choices: &[&str]) -> Read<String> {
        let value = self.string(name, default)?;
        if choices.contains(&value.as_str()) {
            Ok(value)
        } else {
            Err((
                self.at(name),
                format!(
                    "invalid {name} \"{value}\": expected one of {}",
                    choices.join(", ")
                ),
            ))
        }
    }

    fn point(&mut self, name: &str, default: DVec3) -> Read<DVec3> {
        self.take(name).map_or(Ok(default), point_of)
    }

    fn transform(&mut self, name: &str) -> Read<DMat4> {
        self.take(name).map_or(Ok(DMat4::IDENTITY), transform_of)
    }

    fn uv_transform(&mut self) -> Read<DMat3> {
        Ok(transforms::to_uv(&self.transform("to_uv")?))
    }

    /// An index of refraction: a number or a named material.
    fn ior(&mut self, name: &str, default: &str) -> Read<f32> {
        match self.take(name) {
            None => named_ior(default)
                .map(|v| v as f32)
                .map_err(|m| (self.node.at, m)),
            Some(property) => match &property.value {
                Value::Float(v) => Ok(*v as f32),
                Value::Integer(v) => Ok(*v as f32),
                Value::String(text) => named_ior(text)
                    .map(|v| v as f32)
                    .map_err(|m| (property.at, m)),
                _ => Err(wrong_type(property, "a float or a material name")),
            },
        }
    }

    /// `eta`/`k` or `material` of a conductor (src/bsdfs/conductor.cpp).
    fn conductor_index(&mut self) -> Read<(ColorParam, ColorParam, Option<String>)> {
        let material = self.string("material", "none")?;
        let has_eta = self.node.properties.iter().any(|p| p.name == "eta");
        if has_eta || material == "none" {
            if material != "none" {
                return Err((
                    self.at("material"),
                    "should specify either (eta, k) or material, not both".to_owned(),
                ));
            }
            let eta = self.color("eta", 0.0, Usage::Unbounded)?;
            let k = self.color("k", 1.0, Usage::Unbounded)?;
            return Ok((eta, k, None));
        }
        let preset = named_conductor(&material).map_err(|m| (self.at("material"), m))?;
        let measured = |s: Spectrum| match s {
            Spectrum::Rgb(c) => ColorParam::Value(c),
            Spectrum::Measured(m) => ColorParam::Measured(m),
        };
        Ok((
            measured(preset.eta_spectrum()),
            measured(preset.k_spectrum()),
            Some(material),
        ))
    }

    /// `distribution`, `alpha` or `alpha_u`/`alpha_v`, `sample_visible`.
    fn roughness(&mut self, anisotropic: bool) -> Read<Roughness> {
        let distribution = match self.take("distribution") {
            None => Distribution::Beckmann,
            Some(property) => match &property.value {
                Value::String(text) => match text.to_ascii_lowercase().as_str() {
                    "beckmann" => Distribution::Beckmann,
                    "ggx" => Distribution::Ggx,
                    other => {
                        return Err((
                            property.at,
                            format!("invalid distribution \"{other}\": expected beckmann or ggx"),
                        ));
                    }
                },
                _ => return Err(wrong_type(property, "a string")),
            },
        };
        let has = |name: &str| self.node.properties.iter().any(|p| p.name == name);
        let (alpha_u, alpha_v) = if anisotropic && (has("alpha_u") || has("alpha_v")) {
            if has("alpha") {
                return Err((
                    self.at("alpha"),
                    "specify either alpha or alpha_u/alpha_v, not both".to_owned(),
                ));
            }
            if !(has("alpha_u") && has("alpha_v")) {
                return Err((
                    self.node.at,
                    "both 'alpha_u' and 'alpha_v' must be specified".to_owned(),
                ));
            }
            (self.float_param("alpha_u")?, self.float_param("alpha_v")?)
        } else {
            let alpha = if has("alpha") {
                self.float_param("alpha")?
            } else {
                FloatParam::Value(0.1)
            };
            (alpha.clone(), alpha)
        };
        let sample_visible = self.boolean("sample_visible", true)?;
        Ok(Roughness {
            distribution,
            alpha_u,
            alpha_v,
            sample_visible,
        })
    }

    fn float_param(&mut self, name: &str) -> Read<FloatParam> {
        match self.color(name, 0.1, Usage::Unbounded)? {
            ColorParam::Texture(texture) => Ok(FloatParam::Texture(texture)),
            ColorParam::Measured(_) => Err((
                self.at(name),
                format!("'{name}' must be a single number, not a spectrum"),
            )),
            ColorParam::Value(c) => {
                if c.r != c.g || c.g != c.b {
                    return Err((self.at(name), format!("'{name}' must be a single number")));
                }
                if !(c.r >= 0.0) {
                    return Err((
                        self.at(name),
                        format!("'{name}' must be ≥ 0, found {}", c.r),
                    ));
                }
                Ok(FloatParam::Value(c.r))
            }
        }
    }

    /// A colour or spectrum that must not vary over the surface.
    fn constant_color(&mut self, name: &str, default: f64, usage: Usage) -> Read<Spectrum> {
        match self.color(name, default, usage)? {
            ColorParam::Value(c) => Ok(Spectrum::Rgb(c)),
            ColorParam::Measured(m) => Ok(Spectrum::Measured(m)),
            ColorParam::Texture(_) => Err((
                self.at(name),
                format!(
                    "'{name}' must not vary spatially (expected a colour or spectrum, found a texture)"
                ),
            )),
        }
    }

    /// A colour-valued parameter as Mitsuba's RGB variants read it.
    fn color(&mut self, name: &str, default: f64, usage: Usage) -> Read<ColorParam> {
        let Some(property) = self.take(name) else {
            return Ok(ColorParam::Value(rgb(DVec3::splat(default))));
        };
        let value = match &property.value {
            Value::Float(v) => DVec3::splat(*v),
            Value::Integer(v) => DVec3::splat(*v as f64),
            Value::Rgb(c) => {
                if usage == Usage::Bounded && (c.min_element() < 0.0 || c.max_element() > 1.0) {
                    return Err((
                        property.at,
                        format!(
                            "invalid RGB reflectance value {c}: it must be in the range [0, 1]"
                        ),
                    ));
                }
                *c
            }
            Value::Spectrum(SpectrumValue::Uniform(v)) => spectra::uniform_to_rgb(*v, usage),
            Value::Spectrum(SpectrumValue::Sampled {
                wavelengths,
                values,
            }) => {
                let rgb_value = spectra::sampled_to_rgb(wavelengths, values, usage);
                // Sampled spectra stay measured for spectral mode (emitters, eta/k and reflectances
                // alike), with the colour Mitsuba's RGB variants make of them for RGB mode.
                let narrow = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
                let table = TabulatedSpectrum::new(&narrow(wavelengths), &narrow(values))
                    .map_err(|e| (property.at, e.to_string()))?;
                return Ok(ColorParam::Measured(Arc::new(MeasuredSpectrum {
                    rgb: rgb(rgb_value),
                    curve: SpectralCurve::Tabulated(table),
                })));
            }
            Value::Object(_) | Value::Reference(_) => {
                let node = self.context.object(property)?;
                return match node.category {
                    Category::Texture => Ok(ColorParam::Texture(Box::new(
                        self.context.texture(node, usage)?,
                    ))),
                    Category::Spectrum => Ok(ColorParam::Measured(Arc::new(
                        self.spectrum_object(node, usage)?,
                    ))),
                    _ => Err((
                        property.at,
                        format!(
                            "property '{name}' expects a colour, spectrum or texture, found {}",
                            node.describe()
                        ),
                    )),
                };
            }
            _ => return Err(wrong_type(property, "a colour, spectrum or texture")),
        };
        Ok(ColorParam::Value(rgb(value)))
    }

    /// `<spectrum type="blackbody">`: Planck's law for spectral mode, with the colour Mitsuba's spectral
    /// renders record for it (`spectra::blackbody_to_rgb`) for RGB mode.
    fn spectrum_object(&self, node: &'a Node, usage: Usage) -> Read<MeasuredSpectrum> {
        if node.plugin != "blackbody" {
            return Err(unsupported(node, &node.plugin, "spectrum", "blackbody"));
        }
        if usage != Usage::Emitter {
            return Err((
                node.at,
                "a blackbody spectrum only makes sense for emission".to_owned(),
            ));
        }
        let mut p = self.context.props(node);
        let Some(temperature) = p.optional_float("temperature")? else {
            return Err((
                node.at,
                "a blackbody needs a 'temperature' (in kelvin)".to_owned(),
            ));
        };
        let lo = p.float("wavelength_min", 360.0)?;
        let hi = p.float("wavelength_max", 830.0)?;
        p.finish()?;
        if !(temperature > 0.0) || !(lo < hi) {
            return Err((
                node.at,
                format!(
                    "a blackbody needs temperature > 0 and wavelength_min < wavelength_max, found {temperature} K, {lo}–{hi} nm"
                ),
            ));
        }
        Ok(MeasuredSpectrum {
            rgb: rgb(spectra::blackbody_to_rgb(temperature, lo, hi)),
            curve: SpectralCurve::Blackbody(Blackbody {
                temperature_k: temperature as f32,
                wavelength_min_nm: lo as f32,
                wavelength_max_nm: hi as f32,
            }),
        })
    }
}
