//! The XML layer: the document as elements and attributes, each with the line and column it starts at.
//! Parsing is `roxmltree`'s (a well-formedness check with positions); this module keeps only what Mitsuba's
//! format uses, elements and attributes, and refuses the rest with its place: non-whitespace text,
//! namespaced names, documents nested deeper than [`MAX_DEPTH`].

use crate::scene::error::line_and_column;

/// 1-based line and column (in characters) of a place in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// One attribute, `name="value"`.
#[derive(Clone, Debug, PartialEq)]
pub struct Attribute {
    /// Its name.
    pub name: String,
    /// Its value, entities decoded (before `$name` substitution).
    pub value: String,
    /// Where the attribute's name starts.
    pub at: Location,
}

/// One element with its attributes and child elements, in document order.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// Tag name.
    pub name: String,
    /// Attributes in document order.
    pub attributes: Vec<Attribute>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// Where the element's `<` is.
    pub at: Location,
}

impl Element {
    /// The attribute called `name`, if present.
    #[must_use]
    pub fn attribute(&self, name: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.name == name)
    }
}

/// Deepest element nesting accepted (Mitsuba scenes nest a handful of levels; this bounds recursion).
pub const MAX_DEPTH: usize = 64;

/// A problem with the document at a place.
pub type XmlError = (Location, String);

/// Parses `text` into its root element.
pub fn parse_document(text: &str) -> Result<Element, XmlError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let document = roxmltree::Document::parse_with_options(text, options).map_err(|error| {
        let pos = error.pos();
        let message = error.to_string();
        // roxmltree's message ends with "at L:C"; the location is reported separately.
        let message = message
            .rsplit_once(" at ")
            .map_or(message.as_str(), |(head, _)| head)
            .to_owned();
        (
            Location {
                line: pos.row as usize,
                column: pos.col as usize,
            },
            format!("malformed XML: {message}"),
        )
    })?;
    element(text, document.root_element(), 0)
}

fn location(text: &str, offset: usize) -> Location {
    let (line, column) = line_and_column(text, offset);
    Location { line, column }
}

fn element(text: &str, node: roxmltree::Node<'_, '_>, depth: usize) -> Result<Element, XmlError> {
    let at = location(text, node.range().start);
    if depth >= MAX_DEPTH {
        return Err((
            at,
            format!("elements nested deeper than {MAX_DEPTH} levels"),
        ));
    }
    let tag = node.tag_name();
    if tag.namespace().is_some() {
        return Err((
            at,
            format!(
                "namespaced element <{}> is not part of Mitsuba's format",
                tag.name()
            ),
        ));
    }
    let mut attributes = Vec::new();
    for attribute in node.attributes() {
        let at = location(text, attribute.range_qname().start);
        if attribute.namespace().is_some() {
            return Err((
                at,
                format!(
                    "namespaced attribute '{}' is not part of Mitsuba's format",
                    attribute.name()
                ),
            ));
        }
        attributes.push(Attribute {
            name: attribute.name().to_owned(),
            value: attribute.value().to_owned(),
            at,
        });
    }
    let mut children = Vec::new();
    for child in node.children() {
        if child.is_element() {
            children.push(element(text, child, depth + 1)?);
        } else if child.is_text() {
            let content = child.text().unwrap_or("");
            if let Some(start) = content.find(|c: char| !c.is_whitespace()) {
                let snippet: String = content[start..].chars().take(20).collect();
                return Err((
                    location(text, child.range().start + start),
                    format!(
                        "unexpected text '{}' inside <{}>: Mitsuba's format keeps values in attributes",
                        snippet.trim_end(),
                        tag.name()
                    ),
                ));
            }
        }
        // Comments and processing instructions carry nothing.
    }
    Ok(Element {
        name: tag.name().to_owned(),
        attributes,
        children,
        at,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_and_attributes_have_positions() {
        let text = "<?xml version=\"1.0\"?>\n<scene version=\"3.0.0\">\n  <float name=\"x\"\n    value=\"1\"/>\n</scene>\n";
        let root = parse_document(text).expect("parses");
        assert_eq!(root.name, "scene");
        assert_eq!(root.at, Location { line: 2, column: 1 });
        assert_eq!(root.attributes[0].at, Location { line: 2, column: 8 });
        let float = &root.children[0];
        assert_eq!(float.at, Location { line: 3, column: 3 });
        assert_eq!(
            float.attribute("value").map(|a| a.at),
            Some(Location { line: 4, column: 5 })
        );
    }

    #[test]
    fn malformed_documents_are_located() {
        let (at, message) =
            parse_document("<scene>\n  <float name='x'>\n</scene>").expect_err("bad");
        assert_eq!(at.line, 3, "{message}");
        assert!(message.starts_with("malformed XML"), "{message}");
        let (at, message) = parse_document("<scene>\n hello</scene>").expect_err("text");
        assert_eq!(at, Location { line: 2, column: 2 });
        assert!(message.contains("unexpected text 'hello'"), "{message}");
    }

    #[test]
    fn deep_nesting_is_refused() {
        let text = format!(
            "{}{}",
            "<a>".repeat(MAX_DEPTH + 2),
            "</a>".repeat(MAX_DEPTH + 2)
        );
        let (_, message) = parse_document(&text).expect_err("deep");
        assert!(message.contains("nested deeper"), "{message}");
    }
}
