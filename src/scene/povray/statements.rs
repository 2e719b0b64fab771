//! Top-level statements: directives (`#version`, `#declare`, `#local`), `global_settings`, `background`,
//! `camera`, `light_source` and objects, collected into a [`PovScene`] in POV-Ray's coordinates.

use glam::DVec3;

use super::lexer::TokenKind;
use super::objects::{OBJECT_KEYWORDS, UNSUPPORTED_OBJECTS};
use super::parser::{ColorTerms, Parsed, Parser, is_color_keyword};
use super::transforms::TransformKeyword;
use super::values::{
    CameraSpec, InteriorSpec, LightSpec, PigmentSpec, PovObject, TextureSpec, Value, Vector,
};
use crate::materials::ClassicMaterial;

/// Everything a file states, before conversion.
#[derive(Clone, Debug, Default)]
pub struct PovScene {
    /// The camera (POV-Ray's default camera when the file has none).
    pub camera: Option<CameraSpec>,
    /// Lights.
    pub lights: Vec<LightSpec>,
    /// Objects.
    pub objects: Vec<PovObject>,
    /// `background` colour.
    pub background: Option<Vector>,
    /// `global_settings { ambient_light }`.
    pub ambient_light: Option<Vector>,
    /// `global_settings { max_trace_level }`.
    pub max_trace_level: Option<f64>,
    /// `global_settings { adc_bailout }`.
    pub adc_bailout: Option<f64>,
}

impl Parser<'_> {
    /// The whole file.
    pub fn scene(&mut self) -> Parsed<PovScene> {
        let mut scene = PovScene::default();
        let start = self.offset();
        loop {
            let token = self.advance();
            match &token.kind {
                TokenKind::End => break,
                TokenKind::Directive(d) => self.directive(token.offset, d)?,
                TokenKind::Word(w) => match w.as_str() {
                    "global_settings" => self.global_settings(&mut scene)?,
                    "background" => {
                        let mut color = None;
                        self.block("background", |p, _, w| {
                            if is_color_keyword(w)
                                || matches!(p.symbols.get(w), Some(Value::Vector(_)))
                            {
                                p.step_back();
                                color = Some(p.color(ColorTerms::Rgbft)?);
                                Ok(true)
                            } else {
                                Ok(false)
                            }
                        })?;
                        scene.background = color;
                    }
                    "camera" => {
                        if scene.camera.is_some() {
                            self.warn_at(
                                token.offset,
                                "a second camera replaces the first, as in POV-Ray",
                            );
                        }
                        scene.camera = Some(self.camera(token.offset)?);
                    }
                    "light_source" => scene.lights.push(self.light_source(token.offset)?),
                    w if OBJECT_KEYWORDS.contains(&w) => {
                        let w = w.to_owned();
                        let object = self.object(token.offset, &w)?;
                        scene.objects.push(object);
                    }
                    w if UNSUPPORTED_OBJECTS.contains(&w) => {
                        return self.unsupported(token.offset, w, "a scene (this object type)");
                    }
                    w => return self.unsupported(token.offset, w, "a scene"),
                },
                other => {
                    return self.error_at(
                        token.offset,
                        format!("expected a statement (an object, camera, light_source, global_settings, background or directive), found {}", super::parser::describe(other)),
                    );
                }
            }
        }
        if !self.version_seen {
            // POV-Ray then applies 3.6.2 rules in places (e.g. an rgbt background turns opaque).
            self.warn_at(start, "no #version: POV-Ray would fall back to 3.6.2 rules in places; prism follows 3.7 (add #version 3.7;)");
        }
        Ok(scene)
    }

    fn directive(&mut self, offset: usize, name: &str) -> Parsed<()> {
        match name {
            "version" => {
                let v = self.float()?;
                self.accept_symbol(';');
                if v < 3.7 {
                    return self.error_at(offset, format!("#version {v}: prism implements POV-Ray 3.7's semantics only (older versions change e.g. the background's transparency and the filter formula)"));
                }
                self.version_seen = true;
                Ok(())
            }
            "declare" | "local" => {
                let (name_offset, identifier) = self.identifier()?;
                if is_reserved(&identifier) {
                    return self.error_at(name_offset, format!("'{identifier}' is a reserved word and cannot be declared"));
                }
                self.expect_symbol('=')?;
                let value = self.declared_value()?;
                self.accept_symbol(';');
                self.symbols.insert(identifier, value);
                Ok(())
            }
            "include" => self.error_at(offset, "#include is not supported: prism reads one self-contained file (declare what you need in it)"),
            other => self.error_at(offset, format!("#{other} is not supported (outside prism's POV-Ray subset)")),
        }
    }

    /// The right-hand side of a `#declare`.
    fn declared_value(&mut self) -> Parsed<Value> {
        let token = self.peek().clone();
        if let TokenKind::Word(w) = &token.kind {
            match w.as_str() {
                "pigment" => {
                    self.advance();
                    return Ok(Value::Pigment(Box::new(
                        self.pigment(PigmentSpec::default())?,
                    )));
                }
                "finish" => {
                    self.advance();
                    return Ok(Value::Finish(Box::new(
                        self.finish(ClassicMaterial::default())?,
                    )));
                }
                "texture" => {
                    self.advance();
                    return Ok(Value::Texture(Box::new(
                        self.texture(TextureSpec::default())?,
                    )));
                }
                "interior" => {
                    self.advance();
                    return Ok(Value::Interior(self.interior(InteriorSpec::default())?));
                }
                w if is_color_keyword(w) => {
                    return Ok(Value::Vector(self.color(ColorTerms::Rgb)?));
                }
                w if OBJECT_KEYWORDS.contains(&w) => {
                    let w = w.to_owned();
                    self.advance();
                    return Ok(Value::Object(Box::new(self.object(token.offset, &w)?)));
                }
                w if UNSUPPORTED_OBJECTS.contains(&w) => {
                    return self.unsupported(token.offset, w, "a #declare (this object type)");
                }
                w => {
                    if let Some(value) = self.symbols.get(w)
                        && !matches!(value, Value::Vector(_))
                    {
                        let value = value.clone();
                        self.advance();
                        return Ok(value);
                    }
                }
            }
        }
        Ok(Value::Vector(self.expression()?))
    }

    fn global_settings(&mut self, scene: &mut PovScene) -> Parsed<()> {
        self.block("global_settings", |p, offset, w| {
            match w {
                "assumed_gamma" => {
                    let gamma = p.float()?;
                    if (gamma - 1.0).abs() > 1e-9 {
                        return p.error_at(offset, format!("assumed_gamma {gamma}: prism reads scene colours as linear and supports only assumed_gamma 1.0"));
                    }
                }
                "max_trace_level" => {
                    let level = p.float()?;
                    if !(level >= 1.0) {
                        return p.error_at(offset, "max_trace_level must be at least 1");
                    }
                    scene.max_trace_level = Some(level.min(256.0));
                }
                "adc_bailout" => {
                    let adc = p.float()?;
                    if !(0.0..=1.0).contains(&adc) {
                        return p.error_at(offset, "adc_bailout must lie in [0, 1]");
                    }
                    scene.adc_bailout = Some(adc);
                }
                "ambient_light" => scene.ambient_light = Some(p.color(ColorTerms::Rgb)?),
                "charset" => {
                    p.advance();
                    p.warn_at(offset, "charset only affects text objects; ignored");
                }
                "number_of_waves" | "noise_generator" => {
                    p.float()?;
                    p.warn_at(offset, format!("{w} only affects patterns prism does not support; ignored"));
                }
                _ => return Ok(false),
            }
            Ok(true)
        })
    }

    fn camera(&mut self, offset: usize) -> Parsed<CameraSpec> {
        let mut camera = CameraSpec {
            offset,
            ..CameraSpec::default()
        };
        self.block("a camera", |p, offset, w| {
            match w {
                "perspective" => {}
                "location" => camera.location = p.vector3()?,
                "look_at" => camera.look_at = Some(p.vector3()?),
                "direction" => camera.direction = p.vector3()?,
                "right" => camera.right = p.vector3()?,
                "up" => camera.up = p.vector3()?,
                "sky" => camera.sky = p.vector3()?,
                "angle" => {
                    let angle = p.float()?;
                    if !(angle > 0.0 && angle < 180.0) {
                        return p
                            .error_at(offset, "a perspective camera's angle must lie in (0, 180)");
                    }
                    camera.angle = Some(angle);
                }
                w if TransformKeyword::from_word(w).is_some() => {
                    let t = p.transform_after(offset, w)?;
                    camera.transform = t.after(&camera.transform);
                }
                _ => return Ok(false),
            }
            Ok(true)
        })?;
        Ok(camera)
    }

    fn light_source(&mut self, offset: usize) -> Parsed<LightSpec> {
        self.expect_symbol('{')?;
        let location = self.vector3()?;
        self.optional_comma();
        let mut light = LightSpec {
            location,
            // POV-Ray's Parse_Colour starts from black: a light without a colour gives no light.
            color: Vector::float(0.0).promoted(5),
            fade_distance: 0.0,
            fade_power: 0.0,
            shadowless: false,
            parallel: false,
            // POV-Ray's LightSource constructor: Points_At <0, 0, 1>.
            point_at: DVec3::Z,
            offset,
        };
        let mut color_given = false;
        self.block_body("a light_source", |p, offset, w| {
            match w {
                w if is_color_keyword(w) || matches!(p.symbols.get(w), Some(Value::Vector(_))) => {
                    p.step_back();
                    light.color = p.color(ColorTerms::Rgb)?;
                    color_given = true;
                }
                "fade_distance" => {
                    light.fade_distance = p.float()?;
                    if light.fade_distance < 0.0 {
                        return p.error_at(offset, "fade_distance must not be negative");
                    }
                }
                "fade_power" => {
                    light.fade_power = p.float()?;
                    if light.fade_power < 0.0 {
                        return p.error_at(offset, "fade_power must not be negative");
                    }
                }
                "shadowless" => light.shadowless = true,
                "parallel" => light.parallel = true,
                "point_at" => light.point_at = p.vector3()?,
                "media_interaction" | "media_attenuation" => {
                    p.flag()?;
                    p.warn_at(
                        offset,
                        format!(
                            "{w} only matters with media, which prism does not render; ignored"
                        ),
                    );
                }
                w if TransformKeyword::from_word(w).is_some() => {
                    let t = p.transform_after(offset, w)?;
                    light.location = t.point_to_world(light.location);
                    light.point_at = t.point_to_world(light.point_at);
                }
                _ => return Ok(false),
            }
            Ok(true)
        })?;
        if !color_given {
            self.warn_at(
                offset,
                "light_source without a colour is black, as in POV-Ray",
            );
        }
        Ok(light)
    }
}

/// Words that cannot be declared (keywords of the subset and built-in constants).
fn is_reserved(word: &str) -> bool {
    matches!(
        word,
        "x" | "y"
            | "z"
            | "t"
            | "pi"
            | "true"
            | "false"
            | "on"
            | "off"
            | "yes"
            | "no"
            | "clock"
            | "rgb"
            | "rgbf"
            | "rgbt"
            | "rgbft"
            | "color"
            | "colour"
            | "pigment"
            | "finish"
            | "texture"
            | "interior"
    ) || OBJECT_KEYWORDS.contains(&word)
}
