//! `texture`, `pigment`, `finish` and `interior` blocks, with POV-Ray 3.7's parsing rules
//! (`Parse_Pigment`, `Parse_Finish`, `Parse_Interior` in `source/backend/parser/parstxtr.cpp`): a declared
//! value may open a block and is then modified; `reflection { C }` with `fresnel` in the same block means
//! min 0, max C; `exponent E` raises the reflected colour to 1/E; `metallic` without a value is 1;
//! `roughness 0` gives a Blinn exponent of 0 (a flat highlight) with POV-Ray's warning.

use super::lexer::TokenKind;
use super::parser::{ColorTerms, Parsed, Parser, is_color_keyword};
use super::transforms::TransformKeyword;
use super::values::{InteriorSpec, PatternSpec, PigmentSpec, TextureSpec, Value, Vector};
use crate::materials::ClassicMaterial;
use crate::materials::classic::Reflection;
use crate::radiance::Rgb;

/// The RGB part of a colour, as `f32`.
#[must_use]
pub fn rgb_of(color: &Vector) -> Rgb {
    Rgb::new(
        color.components[0] as f32,
        color.components[1] as f32,
        color.components[2] as f32,
    )
}

impl Parser<'_> {
    /// If the next word names a declared value of the wanted kind, consumes it and returns it.
    fn declared(&mut self, wanted: fn(&Value) -> bool) -> Option<Value> {
        if let TokenKind::Word(w) = &self.peek().kind
            && let Some(value) = self.symbols.get(w)
            && wanted(value)
        {
            let value = value.clone();
            self.advance();
            return Some(value);
        }
        None
    }

    /// `pigment { … }`, modifying `base`.
    pub fn pigment(&mut self, base: PigmentSpec) -> Parsed<PigmentSpec> {
        let mut pigment = base;
        self.expect_symbol('{')?;
        if let Some(Value::Pigment(p)) = self.declared(|v| matches!(v, Value::Pigment(_))) {
            pigment = *p;
        }
        let mut checker_in_block = false;
        self.enter()?;
        loop {
            let token = self.peek().clone();
            match &token.kind {
                TokenKind::Symbol('}') => {
                    self.advance();
                    break;
                }
                TokenKind::Word(w) if w == "checker" => {
                    self.advance();
                    let even = if self.starts_color() {
                        self.color(ColorTerms::Rgbft)?
                    } else {
                        blue()
                    };
                    self.optional_comma();
                    let odd = if self.starts_color() {
                        self.color(ColorTerms::Rgbft)?
                    } else {
                        green()
                    };
                    pigment.pattern = PatternSpec::Checker(even, odd);
                    checker_in_block = true;
                }
                TokenKind::Word(w) if TransformKeyword::from_word(w).is_some() => {
                    self.advance();
                    let transform = self.transform_after(token.offset, w)?;
                    pigment.world_from_pattern = transform.after(&pigment.world_from_pattern);
                }
                TokenKind::Word(w) if w == "quick_color" || w == "quick_colour" => {
                    self.advance();
                    self.color(ColorTerms::Rgbft)?;
                    self.warn_at(
                        token.offset,
                        "quick_color only affects POV-Ray's low-quality previews; ignored",
                    );
                }
                _ if self.starts_color() => {
                    if checker_in_block {
                        return self.expected("'}' or a transform after the checker colours");
                    }
                    pigment.pattern = PatternSpec::Solid(self.color(ColorTerms::Rgbft)?);
                }
                TokenKind::Word(w) => {
                    return self.unsupported(token.offset, w, "a pigment");
                }
                _ => {
                    return self.expected("a colour, 'checker', a transform or '}' in the pigment");
                }
            }
        }
        self.leave();
        Ok(pigment)
    }

    /// Whether a colour starts at the next token.
    fn starts_color(&self) -> bool {
        match &self.peek().kind {
            TokenKind::Word(w) => {
                is_color_keyword(w) || matches!(self.symbols.get(w), Some(Value::Vector(_)))
            }
            TokenKind::Symbol('<' | '(' | '-') | TokenKind::Number(_) => true,
            _ => false,
        }
    }

    /// `finish { … }`, modifying `base`.
    pub fn finish(&mut self, base: ClassicMaterial) -> Parsed<ClassicMaterial> {
        let mut f = base;
        self.expect_symbol('{')?;
        if let Some(Value::Finish(declared)) = self.declared(|v| matches!(v, Value::Finish(_))) {
            f = *declared;
        }
        let mut roughness_warning = None;
        self.block_body("a finish", |p, offset, word| {
            match word {
                "ambient" => f.ambient = rgb_of(&p.color(ColorTerms::Rgb)?),
                "emission" => f.emission = rgb_of(&p.color(ColorTerms::Rgb)?),
                "diffuse" => {
                    if p.at_word("albedo") {
                        return p.unsupported(p.offset(), "albedo", "a finish");
                    }
                    f.diffuse = p.float()? as f32;
                    if p.accept_symbol(',') {
                        return p.unsupported(offset, "diffuse with a backside value", "a finish");
                    }
                }
                "brilliance" => f.brilliance = p.float()? as f32,
                "phong" => {
                    if p.at_word("albedo") {
                        return p.unsupported(p.offset(), "albedo", "a finish");
                    }
                    f.phong = p.float()? as f32;
                }
                "phong_size" => f.phong_size = p.float()? as f32,
                "specular" => {
                    if p.at_word("albedo") {
                        return p.unsupported(p.offset(), "albedo", "a finish");
                    }
                    f.specular = p.float()? as f32;
                }
                "roughness" => {
                    let r = p.float()?;
                    if r == 0.0 {
                        // POV-Ray stores 1/roughness and keeps 0 for 0: the highlight is flat.
                        roughness_warning = Some(offset);
                        f.roughness = f32::INFINITY;
                    } else if r < 0.0 {
                        return p.error_at(offset, "roughness must be positive");
                    } else {
                        f.roughness = r as f32;
                    }
                }
                "metallic" => f.metallic = p.optional_float()?.unwrap_or(1.0) as f32,
                "conserve_energy" => f.conserve_energy = p.flag()?,
                "reflection_exponent" => {
                    f.reflection.exponent = p.positive_float("reflection_exponent")? as f32
                }
                "reflection" => f.reflection = p.reflection(f.reflection.clone())?,
                _ => return Ok(false),
            }
            Ok(true)
        })?;
        if let Some(offset) = roughness_warning {
            self.warn_at(
                offset,
                "zero roughness used: the Blinn exponent is 0, so the specular highlight is flat (as in POV-Ray)",
            );
        }
        Ok(f)
    }

    /// `reflection C` or `reflection { min [, max] fresnel falloff exponent metallic }`.
    fn reflection(&mut self, base: Reflection) -> Parsed<Reflection> {
        let mut r = base;
        if !self.at_symbol('{') {
            let c = rgb_of(&self.color(ColorTerms::Rgb)?);
            r.min = c;
            r.max = c;
            r.falloff = 1.0;
            r.fresnel = false;
            return Ok(r);
        }
        self.advance();
        self.enter()?;
        let first = rgb_of(&self.color(ColorTerms::Rgb)?);
        let mut fresnel_in_block = false;
        let mut second = None;
        self.optional_comma();
        if self.starts_color() {
            second = Some(rgb_of(&self.color(ColorTerms::Rgb)?));
        }
        loop {
            let token = self.advance();
            match &token.kind {
                TokenKind::Symbol('}') => break,
                TokenKind::Word(w) => match w.as_str() {
                    "fresnel" => {
                        r.fresnel = self.flag()?;
                        fresnel_in_block = r.fresnel;
                    }
                    "falloff" => r.falloff = self.positive_float("falloff")? as f32,
                    "exponent" => r.exponent = self.positive_float("exponent")? as f32,
                    "metallic" => r.metallic = self.optional_float()?.unwrap_or(1.0) as f32,
                    other => return self.unsupported(token.offset, other, "a reflection block"),
                },
                _ => {
                    return self.error_at(token.offset, "expected 'fresnel', 'falloff', 'exponent', 'metallic' or '}' in the reflection block");
                }
            }
        }
        self.leave();
        match second {
            Some(max) => {
                r.min = first;
                r.max = max;
            }
            // Only a `fresnel` in this very block clears the minimum (a declared finish's does not).
            None if fresnel_in_block => {
                r.min = Rgb::BLACK;
                r.max = first;
            }
            None => {
                r.min = first;
                r.max = first;
            }
        }
        Ok(r)
    }

    /// `interior { … }`, modifying `base`.
    pub fn interior(&mut self, base: InteriorSpec) -> Parsed<InteriorSpec> {
        let mut i = base;
        self.expect_symbol('{')?;
        if let Some(Value::Interior(declared)) = self.declared(|v| matches!(v, Value::Interior(_)))
        {
            i = declared;
        }
        self.block_body("an interior", |p, offset, word| {
            match word {
                "ior" => {
                    i.ior = p.float()?;
                    if !(i.ior > 0.0) {
                        return p.error_at(offset, "ior must be positive");
                    }
                }
                "fade_distance" => {
                    i.fade_distance = p.float()?;
                    if i.fade_distance < 0.0 {
                        return p.error_at(offset, "fade_distance must not be negative");
                    }
                }
                "fade_power" => {
                    i.fade_power = p.float()?;
                    if i.fade_power < 0.0 {
                        return p.error_at(offset, "fade_power must not be negative");
                    }
                }
                "fade_color" | "fade_colour" => i.fade_color = p.color(ColorTerms::Rgb)?,
                "dispersion" => {
                    i.dispersion = p.float()?;
                    if !(i.dispersion > 0.0) {
                        return p.error_at(offset, "dispersion must be positive");
                    }
                }
                "dispersion_samples" => {
                    i.dispersion_samples = p.float()?;
                    if !(2.0..=100.0).contains(&i.dispersion_samples) {
                        return p.error_at(offset, "dispersion_samples must lie in [2, 100]");
                    }
                }
                _ => return Ok(false),
            }
            Ok(true)
        })?;
        Ok(i)
    }

    /// `texture { … }`, modifying `base`.
    pub fn texture(&mut self, base: TextureSpec) -> Parsed<TextureSpec> {
        let mut t = base;
        self.expect_symbol('{')?;
        if let Some(Value::Texture(declared)) = self.declared(|v| matches!(v, Value::Texture(_))) {
            t = *declared;
        }
        self.block_body("a texture", |p, offset, word| {
            match word {
                "pigment" => t.pigment = p.pigment(t.pigment.clone())?,
                "finish" => t.finish = p.finish(t.finish.clone())?,
                "normal" => return p.unsupported(offset, word, "a texture (normal perturbation)"),
                w if TransformKeyword::from_word(w).is_some() => {
                    let transform = p.transform_after(offset, w)?;
                    t.pigment.world_from_pattern = transform.after(&t.pigment.world_from_pattern);
                }
                _ => return Ok(false),
            }
            Ok(true)
        })?;
        Ok(t)
    }
}

/// POV-Ray's default first checker colour.
fn blue() -> Vector {
    Vector {
        components: [0.0, 0.0, 1.0, 0.0, 0.0],
        length: 5,
    }
}

/// POV-Ray's default second checker colour.
fn green() -> Vector {
    Vector {
        components: [0.0, 1.0, 0.0, 0.0, 0.0],
        length: 5,
    }
}
