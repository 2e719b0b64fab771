//! The recursive-descent reader of POV-Ray's language: token handling, the symbol table of `#declare`d
//! values, and float/vector/colour expressions (`+ - * /`, unary minus, parentheses, `<…>`, float-to-vector
//! promotion, `.x`-style components and the common built-in functions).

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;

use super::lexer::{Token, TokenKind};
use super::values::{Value, Vector};
use crate::scene::error::{SceneError, line_and_column};

/// How deeply blocks and expressions may nest before the file is rejected (a guard against stack
/// exhaustion on hostile input).
const MAX_NESTING: usize = 200;

/// Reader state over one file's tokens.
pub struct Parser<'a> {
    /// All tokens, ending with `End`.
    tokens: Vec<Token>,
    /// Index of the next token.
    position: usize,
    /// The file's text (for line and column).
    text: &'a str,
    /// The file's path (for messages).
    path: &'a Path,
    /// `#declare`d and `#local` values.
    pub symbols: HashMap<String, Value>,
    /// Non-fatal remarks.
    pub warnings: Vec<String>,
    /// Current nesting depth.
    nesting: usize,
    /// Whether a `#version` directive was read.
    pub version_seen: bool,
}

/// Result type of the reader.
pub type Parsed<T> = Result<T, SceneError>;

impl<'a> Parser<'a> {
    /// A reader over `tokens` of `text`, read from `path`.
    #[must_use]
    pub fn new(tokens: Vec<Token>, text: &'a str, path: &'a Path) -> Self {
        Self {
            tokens,
            position: 0,
            text,
            path,
            symbols: HashMap::new(),
            warnings: Vec::new(),
            nesting: 0,
            version_seen: false,
        }
    }

    /// The next token, not consumed.
    pub fn peek(&self) -> &Token {
        &self.tokens[self.position.min(self.tokens.len() - 1)]
    }

    /// Consumes and returns the next token (the final `End` is never passed).
    pub fn advance(&mut self) -> Token {
        let token = self.peek().clone();
        if token.kind != TokenKind::End {
            self.position += 1;
        }
        token
    }

    /// Steps back over the token just consumed.
    pub fn step_back(&mut self) {
        self.position = self.position.saturating_sub(1);
    }

    /// Byte offset of the next token.
    pub fn offset(&self) -> usize {
        self.peek().offset
    }

    /// An error at byte `offset`.
    pub fn error_at<T>(&self, offset: usize, message: impl Into<String>) -> Parsed<T> {
        let (line, column) = line_and_column(self.text, offset);
        Err(SceneError::Invalid {
            path: self.path.to_owned(),
            line,
            column,
            message: message.into(),
        })
    }

    /// A warning naming the place.
    pub fn warn_at(&mut self, offset: usize, message: impl AsRef<str>) {
        let (line, column) = line_and_column(self.text, offset);
        self.warnings.push(format!(
            "{}:{line}:{column}: {}",
            self.path.display(),
            message.as_ref()
        ));
    }

    /// How the next token reads in a message.
    pub fn describe_next(&self) -> String {
        describe(&self.peek().kind)
    }

    /// An "expected X, found Y" error at the next token.
    pub fn expected<T>(&self, what: &str) -> Parsed<T> {
        self.error_at(
            self.offset(),
            format!("expected {what}, found {}", self.describe_next()),
        )
    }

    /// Whether the next token is the symbol `c`.
    pub fn at_symbol(&self, c: char) -> bool {
        self.peek().kind == TokenKind::Symbol(c)
    }

    /// Whether the next token is the word `word`.
    pub fn at_word(&self, word: &str) -> bool {
        matches!(&self.peek().kind, TokenKind::Word(w) if w == word)
    }

    /// Consumes the symbol `c` if it is next.
    pub fn accept_symbol(&mut self, c: char) -> bool {
        let found = self.at_symbol(c);
        if found {
            self.advance();
        }
        found
    }

    /// Requires the symbol `c`.
    pub fn expect_symbol(&mut self, c: char) -> Parsed<()> {
        if self.accept_symbol(c) {
            Ok(())
        } else {
            self.expected(&format!("'{c}'"))
        }
    }

    /// Consumes an optional comma (POV-Ray lets most commas be left out).
    pub fn optional_comma(&mut self) {
        self.accept_symbol(',');
    }

    /// Enters a nested block or expression, refusing absurd depths.
    pub fn enter(&mut self) -> Parsed<()> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return self.error_at(
                self.offset(),
                format!("nesting deeper than {MAX_NESTING} levels"),
            );
        }
        Ok(())
    }

    /// Leaves a nested block or expression.
    pub fn leave(&mut self) {
        self.nesting = self.nesting.saturating_sub(1);
    }

    /// Reads `{`, then calls `body` with each keyword (its offset and name) until the closing `}`.
    /// `body` returns `false` for a keyword it does not know, which becomes an "unsupported" error.
    pub fn block(
        &mut self,
        construct: &str,
        body: impl FnMut(&mut Self, usize, &str) -> Parsed<bool>,
    ) -> Parsed<()> {
        self.expect_symbol('{')?;
        self.block_body(construct, body)
    }

    /// [`Parser::block`] after its `{` has been read.
    pub fn block_body(
        &mut self,
        construct: &str,
        mut body: impl FnMut(&mut Self, usize, &str) -> Parsed<bool>,
    ) -> Parsed<()> {
        self.enter()?;
        loop {
            let token = self.peek().clone();
            match &token.kind {
                TokenKind::Symbol('}') => {
                    self.advance();
                    break;
                }
                TokenKind::End => {
                    return self.error_at(
                        token.offset,
                        format!("expected '}}' to close {construct}, found the end of the file"),
                    );
                }
                TokenKind::Word(word) => {
                    self.advance();
                    if !body(self, token.offset, word)? {
                        return self.unsupported(token.offset, word, construct);
                    }
                }
                _ => {
                    return self.error_at(
                        token.offset,
                        format!(
                            "expected a keyword or '}}' in {construct}, found {}",
                            describe(&token.kind)
                        ),
                    );
                }
            }
        }
        self.leave();
        Ok(())
    }

    /// The error for a construct outside prism's subset.
    pub fn unsupported<T>(&self, offset: usize, word: &str, context: &str) -> Parsed<T> {
        self.error_at(
            offset,
            format!("'{word}' is not supported in {context} (outside prism's POV-Ray subset)"),
        )
    }

    /// A float expression.
    pub fn float(&mut self) -> Parsed<f64> {
        let offset = self.offset();
        let value = self.expression()?;
        if value.length != 1 {
            return self.error_at(offset, "expected a float, found a vector");
        }
        Ok(value.components[0])
    }

    /// A vector expression of three components (a float is promoted).
    pub fn vector3(&mut self) -> Parsed<DVec3> {
        let value = self.expression()?;
        Ok(value.dvec3())
    }

    /// A float if one follows (a number, a boolean word, a declared float or a parenthesis), else `None`.
    pub fn optional_float(&mut self) -> Parsed<Option<f64>> {
        let starts = match &self.peek().kind {
            TokenKind::Number(_) => true,
            TokenKind::Symbol('(' | '-' | '+') => true,
            TokenKind::Word(w) => {
                matches!(
                    w.as_str(),
                    "true" | "false" | "on" | "off" | "yes" | "no" | "pi"
                ) || matches!(self.symbols.get(w), Some(Value::Vector(v)) if v.length == 1)
            }
            _ => false,
        };
        if starts {
            self.float().map(Some)
        } else {
            Ok(None)
        }
    }

    /// An optional boolean after a flag keyword (`hollow`, `hollow on`, `open off`…): true when absent.
    pub fn flag(&mut self) -> Parsed<bool> {
        Ok(self.optional_float()?.is_none_or(|v| v != 0.0))
    }

    /// A full expression: sums of products.
    pub fn expression(&mut self) -> Parsed<Vector> {
        let offset = self.offset();
        self.enter()?;
        let mut value = self.term()?;
        loop {
            if self.accept_symbol('+') {
                let rhs = self.term()?;
                value = value.combine(&rhs, |a, b| a + b);
            } else if self.accept_symbol('-') {
                let rhs = self.term()?;
                value = value.combine(&rhs, |a, b| a - b);
            } else {
                break;
            }
        }
        self.leave();
        let finite_f32 = value.components[..value.length]
            .iter()
            .all(|c| c.is_finite() && c.abs() <= f64::from(f32::MAX));
        if !finite_f32 {
            return self.error_at(
                offset,
                "this value is not finite or exceeds single precision",
            );
        }
        Ok(value)
    }

    fn term(&mut self) -> Parsed<Vector> {
        let mut value = self.unary()?;
        loop {
            if self.accept_symbol('*') {
                let rhs = self.unary()?;
                value = value.combine(&rhs, |a, b| a * b);
            } else if self.at_symbol('/') {
                let offset = self.offset();
                self.advance();
                let rhs = self.unary()?;
                if rhs.components[..rhs.length].contains(&0.0) {
                    return self.error_at(offset, "division by zero");
                }
                value = value.combine(&rhs, |a, b| a / b);
            } else {
                break;
            }
        }
        Ok(value)
    }

    fn unary(&mut self) -> Parsed<Vector> {
        if self.accept_symbol('-') {
            self.enter()?;
            let v = self.unary()?;
            self.leave();
            return Ok(v.combine(&Vector::float(0.0), |a, _| -a).promoted(v.length));
        }
        if self.accept_symbol('+') {
            self.enter()?;
            let v = self.unary();
            self.leave();
            return v;
        }
        let value = self.primary()?;
        self.components(value)
    }

    /// `.x`, `.y`, `.z`, `.red`, … after a value.
    fn components(&mut self, value: Vector) -> Parsed<Vector> {
        if !self.at_symbol('.') {
            return Ok(value);
        }
        self.advance();
        let offset = self.offset();
        let TokenKind::Word(name) = self.advance().kind else {
            return self.error_at(
                offset,
                "expected a component name (x, y, z, red, green, blue, filter, transmit) after '.'",
            );
        };
        let index = match name.as_str() {
            "x" | "u" | "red" => 0,
            "y" | "v" | "green" => 1,
            "z" | "blue" => 2,
            "t" | "filter" => 3,
            "transmit" => 4,
            _ => return self.error_at(offset, format!("unknown component '.{name}'")),
        };
        if index >= value.length {
            return self.error_at(
                offset,
                format!("'.{name}' of a value with {} components", value.length),
            );
        }
        Ok(Vector::float(value.components[index]))
    }

    fn primary(&mut self) -> Parsed<Vector> {
        let token = self.advance();
        match token.kind {
            TokenKind::Number(v) => Ok(Vector::float(v)),
            TokenKind::Symbol('(') => {
                let v = self.expression()?;
                self.expect_symbol(')')?;
                Ok(v)
            }
            TokenKind::Symbol('<') => {
                let mut components = [0.0; 5];
                let mut length = 0;
                loop {
                    let offset = self.offset();
                    let c = self.expression()?;
                    if c.length != 1 {
                        return self.error_at(offset, "vector components must be floats");
                    }
                    if length == 5 {
                        return self.error_at(offset, "vectors have at most 5 components");
                    }
                    components[length] = c.components[0];
                    length += 1;
                    if self.accept_symbol('>') {
                        break;
                    }
                    self.expect_symbol(',')?;
                }
                if length < 2 {
                    return self.error_at(token.offset, "a vector needs at least 2 components");
                }
                Ok(Vector { components, length })
            }
            TokenKind::Word(word) => self.word_value(token.offset, &word),
            other => self.error_at(
                token.offset,
                format!(
                    "expected a float or vector expression, found {}",
                    describe(&other)
                ),
            ),
        }
    }

    fn word_value(&mut self, offset: usize, word: &str) -> Parsed<Vector> {
        let constant = match word {
            "pi" => Some(Vector::float(std::f64::consts::PI)),
            "true" | "on" | "yes" => Some(Vector::float(1.0)),
            "false" | "off" | "no" => Some(Vector::float(0.0)),
            "clock" => Some(Vector::float(0.0)),
            "x" => Some(Vector::from_dvec3(DVec3::X)),
            "y" => Some(Vector::from_dvec3(DVec3::Y)),
            "z" => Some(Vector::from_dvec3(DVec3::Z)),
            "t" => Some(Vector {
                components: [0.0, 0.0, 0.0, 1.0, 0.0],
                length: 4,
            }),
            _ => None,
        };
        if let Some(c) = constant {
            return Ok(c);
        }
        if let Some(value) = self.symbols.get(word) {
            return match value {
                Value::Vector(v) => Ok(*v),
                other => self.error_at(
                    offset,
                    format!("'{word}' is {}, not a float or vector", other.kind_name()),
                ),
            };
        }
        if is_color_keyword(word) {
            return self.color_after(word, ColorTerms::Rgb);
        }
        self.function(offset, word)
    }

    fn function(&mut self, offset: usize, name: &str) -> Parsed<Vector> {
        let arity = match name {
            "abs" | "sqrt" | "sin" | "cos" | "tan" | "asin" | "acos" | "atan" | "exp" | "ln"
            | "log" | "floor" | "ceil" | "int" | "radians" | "degrees" | "vlength"
            | "vnormalize" => 1,
            "pow" | "atan2" | "mod" | "vdot" | "vcross" | "min" | "max" => 2,
            _ => {
                return self.error_at(
                    offset,
                    format!("unknown identifier '{name}' (not declared, and not a function or keyword of prism's POV-Ray subset)"),
                );
            }
        };
        self.expect_symbol('(')?;
        let mut args = Vec::with_capacity(arity);
        for i in 0..arity {
            if i > 0 {
                self.expect_symbol(',')?;
            }
            args.push(self.expression()?);
        }
        self.expect_symbol(')')?;
        let f = |v: &Vector| v.components[0];
        let scalar = |v: f64| Ok(Vector::float(v));
        let domain = |ok: bool, value: f64| -> Parsed<Vector> {
            if ok && value.is_finite() {
                Ok(Vector::float(value))
            } else {
                self.error_at(offset, format!("{name}() is undefined for these arguments"))
            }
        };
        match name {
            "abs" => scalar(f(&args[0]).abs()),
            "sqrt" => domain(f(&args[0]) >= 0.0, f(&args[0]).sqrt()),
            "sin" => scalar(f(&args[0]).sin()),
            "cos" => scalar(f(&args[0]).cos()),
            "tan" => scalar(f(&args[0]).tan()),
            "asin" => domain(f(&args[0]).abs() <= 1.0, f(&args[0]).asin()),
            "acos" => domain(f(&args[0]).abs() <= 1.0, f(&args[0]).acos()),
            "atan" => scalar(f(&args[0]).atan()),
            "exp" => scalar(f(&args[0]).exp()),
            "ln" => domain(f(&args[0]) > 0.0, f(&args[0]).ln()),
            "log" => domain(f(&args[0]) > 0.0, f(&args[0]).log10()),
            "floor" => scalar(f(&args[0]).floor()),
            "ceil" => scalar(f(&args[0]).ceil()),
            "int" => scalar(f(&args[0]).trunc()),
            "radians" => scalar(f(&args[0]).to_radians()),
            "degrees" => scalar(f(&args[0]).to_degrees()),
            "vlength" => scalar(args[0].dvec3().length()),
            "vnormalize" => {
                let v = args[0].dvec3();
                match v.try_normalize() {
                    Some(n) => Ok(Vector::from_dvec3(n)),
                    None => self.error_at(offset, "vnormalize() of a zero vector"),
                }
            }
            "pow" => domain(true, f(&args[0]).powf(f(&args[1]))),
            "atan2" => scalar(f(&args[0]).atan2(f(&args[1]))),
            "mod" => domain(f(&args[1]) != 0.0, f(&args[0]) % f(&args[1])),
            "vdot" => scalar(args[0].dvec3().dot(args[1].dvec3())),
            "vcross" => Ok(Vector::from_dvec3(args[0].dvec3().cross(args[1].dvec3()))),
            "min" => scalar(f(&args[0]).min(f(&args[1]))),
            _ => scalar(f(&args[0]).max(f(&args[1]))),
        }
    }

    /// A colour: `[color] rgb|rgbf|rgbt|rgbft EXPR | [color] EXPR`, followed by any `red green blue filter
    /// transmit F` component overrides; always five components. As POV-Ray's `Parse_Colour`
    /// (`source/backend/parser/express.cpp`): a bare float fills every term the context takes (`terms`:
    /// five for pigments, checkers and backgrounds, so `color 0.5` is half transparent there; three
    /// elsewhere), and every term a vector carries is kept (`rgb <1, 0, 0, 0.5>` has filter 0.5).
    pub fn color(&mut self, terms: ColorTerms) -> Parsed<Vector> {
        let word = match &self.peek().kind {
            TokenKind::Word(w) if is_color_keyword(w) => Some(w.clone()),
            _ => None,
        };
        match word {
            Some(w) => {
                self.advance();
                self.color_after(&w, terms)
            }
            None => {
                let v = self.expression()?;
                self.color_overrides(bare_color(&v, terms))
            }
        }
    }

    fn color_after(&mut self, word: &str, terms: ColorTerms) -> Parsed<Vector> {
        let mut word = word.to_owned();
        if word == "color" || word == "colour" {
            match &self.peek().kind {
                TokenKind::Word(w) if matches!(w.as_str(), "rgb" | "rgbf" | "rgbt" | "rgbft") => {
                    word = w.clone();
                    self.advance();
                }
                TokenKind::Word(w)
                    if matches!(w.as_str(), "red" | "green" | "blue" | "filter" | "transmit") =>
                {
                    return self.color_overrides(Vector::float(0.0).promoted(5));
                }
                _ => {
                    let v = self.expression()?;
                    return self.color_overrides(bare_color(&v, terms));
                }
            }
        }
        let expression_offset = self.offset();
        let v = self.expression()?;
        let mut c = [0.0; 5];
        if v.length == 1 {
            // A float fills the terms the keyword names.
            let value = v.components[0];
            c[..3].fill(value);
            match word.as_str() {
                "rgbf" => c[3] = value,
                "rgbt" => c[4] = value,
                "rgbft" => c[3..].fill(value),
                _ => {}
            }
        } else {
            if v.length < 3 {
                return self.error_at(
                    expression_offset,
                    format!("'{word}' needs at least 3 components, found {}", v.length),
                );
            }
            c[..3].copy_from_slice(&v.components[..3]);
            let needed = match word.as_str() {
                "rgbf" | "rgbt" => 4,
                "rgbft" => 5,
                _ => 3,
            };
            if v.length < needed {
                self.warn_at(
                    expression_offset,
                    format!(
                        "suspicious expression after {word}: {} components, the missing ones are 0",
                        v.length
                    ),
                );
            }
            if word == "rgbt" {
                c[4] = v.components[3];
            } else {
                // rgb, rgbf and rgbft keep whatever further terms the vector has.
                c[3..].copy_from_slice(&v.components[3..]);
            }
        }
        self.color_overrides(Vector {
            components: c,
            length: 5,
        })
    }

    fn color_overrides(&mut self, mut color: Vector) -> Parsed<Vector> {
        while let TokenKind::Word(w) = &self.peek().kind {
            let index = match w.as_str() {
                "red" => 0,
                "green" => 1,
                "blue" => 2,
                "filter" => 3,
                "transmit" => 4,
                _ => break,
            };
            self.advance();
            color.components[index] = self.float()?;
        }
        Ok(color)
    }

    /// An identifier being declared.
    pub fn identifier(&mut self) -> Parsed<(usize, String)> {
        let token = self.advance();
        match token.kind {
            TokenKind::Word(w) => Ok((token.offset, w)),
            other => self.error_at(
                token.offset,
                format!("expected an identifier, found {}", describe(&other)),
            ),
        }
    }
}

/// How many terms a colour context takes: a bare float fills all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorTerms {
    /// Red, green, blue (finish colours, light colours, fade_color, ambient_light).
    Rgb,
    /// Red, green, blue, filter, transmit (pigment colours, checker colours, the background).
    Rgbft,
}

/// Whether `word` begins a colour.
#[must_use]
pub fn is_color_keyword(word: &str) -> bool {
    matches!(word, "rgb" | "rgbf" | "rgbt" | "rgbft" | "color" | "colour")
}

/// A colour written as a plain expression.
fn bare_color(v: &Vector, terms: ColorTerms) -> Vector {
    if v.length == 1 && terms == ColorTerms::Rgbft {
        v.promoted(5)
    } else {
        v.promoted(3).promoted(5)
    }
}

/// How a token reads in a message.
#[must_use]
pub fn describe(kind: &TokenKind) -> String {
    match kind {
        TokenKind::Number(v) => format!("the number {v}"),
        TokenKind::Word(w) => format!("'{w}'"),
        TokenKind::Directive(d) => format!("'#{d}'"),
        TokenKind::Text(_) => "a string".to_owned(),
        TokenKind::Symbol(c) => format!("'{c}'"),
        TokenKind::End => "the end of the file".to_owned(),
    }
}
