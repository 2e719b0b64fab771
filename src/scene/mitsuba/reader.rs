//! From elements to the object graph: `$name` substitution with `<default>` and caller-given parameters,
//! the property elements (`integer float boolean string rgb spectrum point vector transform ref`), object
//! elements with their `type`/`id`/`name`, and `<alias>`. Follows `parse_xml_node` in Mitsuba 3's
//! src/core/parser.cpp: the same tags, the same required attributes, parameters substituted in document
//! order (a `<default>` applies to what follows it and never overrides a caller's value; the longest
//! parameter name is substituted first; `\$` is a literal dollar sign). Every unknown element or attribute
//! is an error at its place.

use std::collections::HashMap;

use glam::{DMat4, DVec3};

use super::transforms;
use super::values::{Category, Node, Property, SpectrumValue, Value};
use super::xml::{Attribute, Element, Location};

/// A problem at a place in the file.
pub type Located = (Location, String);

/// Result of the reader.
pub type Read<T> = Result<T, Located>;

/// What the reader produces: the root scene object and the objects declared with an `id`.
#[derive(Debug)]
pub struct Graph {
    /// The `<scene>` element.
    pub root: Node,
    /// `version` of the root element.
    pub version: String,
    /// Aliases (`<alias id as>`: `as` → `id`).
    pub aliases: HashMap<String, String>,
}

struct Reader {
    /// `$name` → value, longest name first.
    parameters: Vec<(String, String)>,
    /// ids declared so far, with their place (duplicates are errors).
    ids: HashMap<String, Location>,
    aliases: HashMap<String, String>,
}

/// Reads the root element. `overrides` are command-line style `name=value` parameters: they take
/// precedence over the file's `<default>`s.
pub fn read(root: &Element, overrides: &[(String, String)]) -> Read<Graph> {
    if root.name != "scene" {
        return Err((
            root.at,
            format!("the root element must be <scene>, found <{}>", root.name),
        ));
    }
    let mut reader = Reader {
        parameters: Vec::new(),
        ids: HashMap::new(),
        aliases: HashMap::new(),
    };
    for (name, value) in overrides {
        reader.add_parameter(name, value, true);
    }
    let attributes = reader.substituted(root)?;
    check_attributes(root, &attributes, &["version"], &["type", "id", "name"])?;
    let version = value_of(&attributes, "version")
        .unwrap_or_default()
        .to_owned();
    check_version(root, &attributes, &version)?;
    if let Some(plugin) = value_of(&attributes, "type")
        && plugin != "scene"
    {
        return Err((
            root.at,
            format!("the root <scene> must not have type \"{plugin}\""),
        ));
    }
    let mut node = Node {
        category: Category::Scene,
        plugin: "scene".to_owned(),
        id: value_of(&attributes, "id").map(str::to_owned),
        properties: Vec::new(),
        at: root.at,
    };
    reader.children(root, &mut node)?;
    Ok(Graph {
        root: node,
        version,
        aliases: reader.aliases,
    })
}

fn value_of<'a>(attributes: &'a [Attribute], name: &str) -> Option<&'a str> {
    attributes
        .iter()
        .find(|a| a.name == name)
        .map(|a| a.value.as_str())
}

fn check_version(root: &Element, attributes: &[Attribute], version: &str) -> Read<()> {
    let at = attributes
        .iter()
        .find(|a| a.name == "version")
        .map_or(root.at, |a| a.at);
    let parts: Vec<&str> = version.split('.').collect();
    let numbers: Option<Vec<u32>> = parts.iter().map(|p| p.trim().parse().ok()).collect();
    match numbers.as_deref() {
        Some([major, ..]) if parts.len() <= 3 && (*major == 2 || *major == 3) => Ok(()),
        Some([_, ..]) if parts.len() <= 3 => Err((
            at,
            format!(
                "scene version \"{version}\" is not supported: prism reads Mitsuba 3 scenes (version 2.x or 3.x); older files need Mitsuba's upgrade"
            ),
        )),
        _ => Err((at, format!("invalid version number \"{version}\""))),
    }
}

/// Checks an element's attributes: every `required` present, nothing outside `required` + `optional`.
fn check_attributes(
    element: &Element,
    attributes: &[Attribute],
    required: &[&str],
    optional: &[&str],
) -> Read<()> {
    for attribute in attributes {
        if !required.contains(&attribute.name.as_str())
            && !optional.contains(&attribute.name.as_str())
        {
            let mut allowed: Vec<&str> = required.iter().chain(optional).copied().collect();
            allowed.sort_unstable();
            return Err((
                attribute.at,
                format!(
                    "unexpected attribute '{}' in <{}> (allowed: {})",
                    attribute.name,
                    element.name,
                    allowed.join(", ")
                ),
            ));
        }
    }
    for name in required {
        if value_of(attributes, name).is_none() {
            return Err((
                element.at,
                format!("<{}> needs the attribute '{name}'", element.name),
            ));
        }
    }
    let mut seen: Vec<&str> = Vec::new();
    for attribute in attributes {
        if seen.contains(&attribute.name.as_str()) {
            return Err((
                attribute.at,
                format!("attribute '{}' given twice", attribute.name),
            ));
        }
        seen.push(&attribute.name);
    }
    Ok(())
}

/// Splits a list of numbers or words on whitespace and commas (Mitsuba's `string::tokenize`).
pub fn tokens(text: &str) -> Vec<&str> {
    text.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .collect()
}

/// A finite floating-point number.
pub fn number(text: &str) -> Option<f64> {
    let value: f64 = text.trim().parse().ok()?;
    value.is_finite().then_some(value)
}

impl Reader {
    fn add_parameter(&mut self, name: &str, value: &str, replace: bool) {
        let key = format!("${name}");
        if let Some(existing) = self.parameters.iter_mut().find(|(k, _)| *k == key) {
            if replace {
                existing.1 = value.to_owned();
            }
            return;
        }
        self.parameters.push((key, value.to_owned()));
        // Longest first, so that `$spp` never eats the start of `$spp_max`.
        self.parameters
            .sort_by(|a, b| b.0.len().cmp(&a.0.len()).then_with(|| a.0.cmp(&b.0)));
    }

    /// The element's attributes with `$name` replaced.
    fn substituted(&self, element: &Element) -> Read<Vec<Attribute>> {
        element
            .attributes
            .iter()
            .map(|attribute| {
                Ok(Attribute {
                    value: self.substitute(&attribute.value, attribute.at)?,
                    ..attribute.clone()
                })
            })
            .collect()
    }

    fn substitute(&self, value: &str, at: Location) -> Read<String> {
        if !value.contains('$') {
            return Ok(value.to_owned());
        }
        let mut text = value.to_owned();
        for (key, replacement) in &self.parameters {
            let mut position = 0;
            while let Some(found) = text[position..].find(key.as_str()) {
                let start = position + found;
                if start > 0 && text.as_bytes()[start - 1] == b'\\' {
                    position = start + key.len();
                } else {
                    text.replace_range(start..start + key.len(), replacement);
                    position = start + replacement.len();
                }
            }
        }
        let bytes = text.as_bytes();
        for (i, &byte) in bytes.iter().enumerate() {
            if byte == b'$' && (i == 0 || bytes[i - 1] != b'\\') {
                let name: String = text[i + 1..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                return Err((at, format!("undefined parameter: ${name}")));
            }
        }
        Ok(text.replace("\\$", "$"))
    }

    fn children(&mut self, element: &Element, node: &mut Node) -> Read<()> {
        let mut arguments = 0usize;
        for child in &element.children {
            self.child(child, node, &mut arguments)?;
        }
        Ok(())
    }

    fn set(node: &mut Node, name: String, value: Value, at: Location) -> Read<()> {
        if let Some(previous) = node.properties.iter().find(|p| p.name == name) {
            return Err((
                at,
                format!(
                    "property '{name}' of {} was already set at {}",
                    node.describe(),
                    previous.at
                ),
            ));
        }
        node.properties.push(Property { name, value, at });
        Ok(())
    }

    #[allow(clippy::too_many_lines)]
    fn child(&mut self, element: &Element, parent: &mut Node, arguments: &mut usize) -> Read<()> {
        let attributes = self.substituted(element)?;
        let at = element.at;
        let attr = |name: &str| value_of(&attributes, name);
        let name = attr("name").map(str::to_owned);
        let tag = element.name.as_str();
        let is_spectrum_object = tag == "spectrum" && attr("type").is_some();
        let category = if is_spectrum_object {
            Some(Category::Spectrum)
        } else {
            Category::of_tag(tag)
        };
        if let Some(category) = category {
            if category == Category::Scene {
                return Err((at, "a <scene> cannot be nested".to_owned()));
            }
            check_attributes(element, &attributes, &["type"], &["id", "name"])?;
            let id = attr("id").map(str::to_owned);
            if let Some(id) = &id {
                if id.is_empty() {
                    return Err((at, "an id must not be empty".to_owned()));
                }
                if let Some(previous) = self.ids.insert(id.clone(), at) {
                    return Err((
                        at,
                        format!("duplicate id \"{id}\" (previous was at {previous})"),
                    ));
                }
            }
            let mut node = Node {
                category,
                plugin: attr("type").unwrap_or_default().to_owned(),
                id,
                properties: Vec::new(),
                at,
            };
            self.children(element, &mut node)?;
            let property = name.unwrap_or_else(|| {
                let generated = format!("_arg_{arguments}");
                *arguments += 1;
                generated
            });
            return Self::set(parent, property, Value::Object(Box::new(node)), at);
        }
        let leaf = |reader: &Self| -> Read<()> {
            let _ = reader;
            if let Some(child) = element.children.first() {
                return Err((
                    child.at,
                    format!(
                        "<{}> cannot occur inside the property <{}>",
                        child.name, element.name
                    ),
                ));
            }
            Ok(())
        };
        let property_name = || name.clone().unwrap_or_default();
        match tag {
            "integer" | "float" | "boolean" | "string" => {
                check_attributes(element, &attributes, &["name", "value"], &[])?;
                leaf(self)?;
                let text = attr("value").unwrap_or_default();
                let value = match tag {
                    "integer" => {
                        Value::Integer(text.trim().parse().map_err(|_| {
                            (at, format!("could not parse integer value \"{text}\""))
                        })?)
                    }
                    "float" => Value::Float(number(text).ok_or_else(|| {
                        (
                            at,
                            format!("could not parse floating point value \"{text}\""),
                        )
                    })?),
                    "boolean" => Value::Boolean(if text.trim().eq_ignore_ascii_case("true") {
                        true
                    } else if text.trim().eq_ignore_ascii_case("false") {
                        false
                    } else {
                        return Err((
                            at,
                            format!(
                                "could not parse boolean value \"{text}\" -- must be \"true\" or \"false\""
                            ),
                        ));
                    }),
                    _ => Value::String(text.to_owned()),
                };
                Self::set(parent, property_name(), value, at)
            }
            "rgb" => {
                check_attributes(element, &attributes, &["name", "value"], &[])?;
                leaf(self)?;
                let text = attr("value").unwrap_or_default();
                let values = numbers(text)
                    .ok_or_else(|| (at, format!("could not parse RGB value \"{text}\"")))?;
                let color = match values.as_slice() {
                    [v] => DVec3::splat(*v),
                    [r, g, b] => DVec3::new(*r, *g, *b),
                    _ => {
                        return Err((
                            at,
                            format!("<rgb> requires one or three values (got {})", values.len()),
                        ));
                    }
                };
                Self::set(parent, property_name(), Value::Rgb(color), at)
            }
            "spectrum" => {
                check_attributes(element, &attributes, &["name"], &["value", "filename"])?;
                leaf(self)?;
                if attr("filename").is_some() {
                    return Err((
                        at,
                        "not supported yet: <spectrum filename=…> (spectral data files); give the spectrum as value=\"λ:v, λ:v, …\"".to_owned(),
                    ));
                }
                let text = attr("value").ok_or_else(|| {
                    (
                        at,
                        "<spectrum> requires a \"value\" attribute (or a type such as blackbody)"
                            .to_owned(),
                    )
                })?;
                let spectrum = spectrum(text).map_err(|message| (at, message))?;
                Self::set(parent, property_name(), Value::Spectrum(spectrum), at)
            }
            "point" | "vector" => {
                let v = vector_attributes(element, &attributes, 0.0, true)?;
                leaf(self)?;
                let value = if tag == "point" {
                    Value::Point(v)
                } else {
                    Value::Vector(v)
                };
                Self::set(parent, property_name(), value, at)
            }
            "transform" => {
                check_attributes(element, &attributes, &["name"], &[])?;
                let mut matrix = DMat4::IDENTITY;
                for operation in &element.children {
                    matrix = self.transform_operation(operation)? * matrix;
                }
                Self::set(parent, property_name(), Value::Transform(matrix), at)
            }
            "ref" => {
                check_attributes(element, &attributes, &["id"], &["name"])?;
                leaf(self)?;
                let property = name.clone().unwrap_or_else(|| {
                    let generated = format!("_arg_{arguments}");
                    *arguments += 1;
                    generated
                });
                Self::set(
                    parent,
                    property,
                    Value::Reference(attr("id").unwrap_or_default().to_owned()),
                    at,
                )
            }
            "default" => {
                check_attributes(element, &attributes, &["name", "value"], &[])?;
                leaf(self)?;
                let parameter = attr("name").unwrap_or_default();
                if parameter.is_empty() {
                    return Err((at, "<default>: name must be non-empty".to_owned()));
                }
                self.add_parameter(parameter, attr("value").unwrap_or_default(), false);
                Ok(())
            }
            "alias" => {
                check_attributes(element, &attributes, &["id", "as"], &[])?;
                leaf(self)?;
                let (source, alias) = (
                    attr("id").unwrap_or_default(),
                    attr("as").unwrap_or_default(),
                );
                if !self.ids.contains_key(source) {
                    return Err((at, format!("alias source id \"{source}\" not found")));
                }
                if self.ids.insert(alias.to_owned(), at).is_some() {
                    return Err((
                        at,
                        format!("alias destination id \"{alias}\" already exists"),
                    ));
                }
                self.aliases.insert(alias.to_owned(), source.to_owned());
                Ok(())
            }
            "include" | "path" => Err((
                at,
                format!("not supported yet: <{tag}> (prism reads single-file Mitsuba scenes)"),
            )),
            "translate" | "rotate" | "scale" | "lookat" | "matrix" => Err((
                at,
                format!("transform operation <{tag}> can only appear inside a <transform> tag"),
            )),
            _ => Err((
                at,
                format!("encountered an unsupported XML element: <{tag}>"),
            )),
        }
    }

    fn transform_operation(&self, element: &Element) -> Read<DMat4> {
        let attributes = self.substituted(element)?;
        let at = element.at;
        if let Some(child) = element.children.first() {
            return Err((
                child.at,
                format!("<{}> cannot occur inside <{}>", child.name, element.name),
            ));
        }
        let attr = |name: &str| value_of(&attributes, name);
        match element.name.as_str() {
            "translate" => Ok(transforms::translate(vector_attributes(
                element,
                &attributes,
                0.0,
                false,
            )?)),
            "scale" => Ok(transforms::scale(vector_attributes(
                element,
                &attributes,
                1.0,
                false,
            )?)),
            "rotate" => {
                let mut axis_attributes: Vec<Attribute> = attributes
                    .iter()
                    .filter(|a| a.name != "angle")
                    .cloned()
                    .collect();
                if attr("angle").is_none() {
                    return Err((at, "<rotate> needs the attribute 'angle'".to_owned()));
                }
                axis_attributes.retain(|a| a.name != "angle");
                let axis = vector_attributes(element, &axis_attributes, 0.0, false)?;
                if axis == DVec3::ZERO {
                    return Err((at, "rotation axis cannot be zero".to_owned()));
                }
                let text = attr("angle").unwrap_or_default();
                let angle = number(text)
                    .ok_or_else(|| (at, format!("could not parse angle value \"{text}\"")))?;
                Ok(transforms::rotate(axis, angle))
            }
            "lookat" => {
                check_attributes(element, &attributes, &["origin", "target"], &["up"])?;
                let point = |name: &str| -> Read<DVec3> {
                    let text = attr(name).unwrap_or_default();
                    match numbers(text).as_deref() {
                        Some([x, y, z]) => Ok(DVec3::new(*x, *y, *z)),
                        _ => Err((
                            at,
                            format!("<lookat> {name} must be three numbers, found \"{text}\""),
                        )),
                    }
                };
                let origin = point("origin")?;
                let target = point("target")?;
                let up = if attr("up").is_some_and(|u| !u.trim().is_empty()) {
                    point("up")?
                } else {
                    DVec3::ZERO
                };
                transforms::look_at(origin, target, up)
                    .ok_or_else(|| (at, "invalid lookat transformation (origin equals target, or up is parallel to the view direction)".to_owned()))
            }
            "matrix" => {
                check_attributes(element, &attributes, &["value"], &[])?;
                let text = attr("value").unwrap_or_default();
                let values = numbers(text)
                    .ok_or_else(|| (at, format!("could not parse matrix value \"{text}\"")))?;
                transforms::matrix(&values).ok_or_else(|| {
                    (
                        at,
                        format!("matrix must have 9 or 16 values, got {}", values.len()),
                    )
                })
            }
            other => Err((
                at,
                format!("unexpected <{other}> element inside <transform>"),
            )),
        }
    }
}

/// Numbers separated by whitespace or commas; `None` if any is not a finite number or there is none.
fn numbers(text: &str) -> Option<Vec<f64>> {
    let values: Option<Vec<f64>> = tokens(text).into_iter().map(number).collect();
    values.filter(|v| !v.is_empty())
}

/// `x`/`y`/`z` attributes, or `value` with one or three numbers (Mitsuba's `expand_value_to_xyz`); missing
/// components default to `default`. `named`: a property (`name` required, all of x, y, z required).
fn vector_attributes(
    element: &Element,
    attributes: &[Attribute],
    default: f64,
    named: bool,
) -> Read<DVec3> {
    let required: &[&str] = if named { &["name"] } else { &[] };
    check_attributes(element, attributes, required, &["x", "y", "z", "value"])?;
    let at = element.at;
    let attr = |name: &str| value_of(attributes, name);
    if let Some(text) = attr("value") {
        if attr("x").is_some() || attr("y").is_some() || attr("z").is_some() {
            return Err((
                at,
                "cannot mix \"value\" and \"x\"/\"y\"/\"z\" attributes".to_owned(),
            ));
        }
        return match numbers(text).as_deref() {
            Some([v]) => Ok(DVec3::splat(*v)),
            Some([x, y, z]) => Ok(DVec3::new(*x, *y, *z)),
            _ => Err((
                at,
                format!("\"value\" attribute must have exactly 1 or 3 numbers, found \"{text}\""),
            )),
        };
    }
    let mut v = DVec3::splat(default);
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        match attr(axis) {
            Some(text) => {
                v[i] = number(text).ok_or_else(|| {
                    (
                        at,
                        format!("could not parse floating point value \"{text}\""),
                    )
                })?;
            }
            None if named => {
                return Err((
                    at,
                    format!("<{}> needs the attribute '{axis}'", element.name),
                ));
            }
            None => {}
        }
    }
    Ok(v)
}

/// `value="0.5"` or `value="400:0.1, 500:0.5, …"` (Mitsuba's `Properties::Spectrum(string)`).
fn spectrum(text: &str) -> Result<SpectrumValue, String> {
    let parts = tokens(text);
    if let [single] = parts.as_slice()
        && !single.contains(':')
    {
        return number(single)
            .map(SpectrumValue::Uniform)
            .ok_or_else(|| format!("could not parse uniform spectrum value \"{single}\""));
    }
    let mut wavelengths = Vec::new();
    let mut values = Vec::new();
    for part in parts {
        let pair: Vec<&str> = part.split(':').collect();
        let [w, v] = pair.as_slice() else {
            return Err(format!(
                "invalid spectrum value \"{part}\" (expected wavelength:value pairs)"
            ));
        };
        match (number(w), number(v)) {
            (Some(w), Some(v)) => {
                wavelengths.push(w);
                values.push(v);
            }
            _ => return Err(format!("could not parse wavelength:value pair \"{part}\"")),
        }
    }
    if wavelengths.len() < 2 {
        return Err("a spectrum needs one value or at least two wavelength:value pairs".to_owned());
    }
    if wavelengths.windows(2).any(|w| w[1] <= w[0]) {
        return Err("wavelengths must be specified in increasing order".to_owned());
    }
    Ok(SpectrumValue::Sampled {
        wavelengths,
        values,
    })
}
