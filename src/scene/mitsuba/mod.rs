//! The Mitsuba 3 scene format (`.xml`): read with Mitsuba's semantics into a format-level tree
//! ([`MitsubaScene`]) that keeps everything the file says, then converted to prism's format-neutral
//! [`SceneDescription`] where the description can hold it ([`convert`]). Layers, one idea each:
//!
//! - [`xml`]: elements and attributes with line and column (`roxmltree` parses);
//! - [`reader`]: `$name` substitution with `<default>` and caller overrides, property elements, transforms
//!   ([`transforms`]), objects, `<ref>`/`id`/`<alias>` → an object graph ([`values`]);
//! - [`plugins`]: each plugin's parameters with Mitsuba's names, types and defaults → [`scene`]'s typed
//!   tree; colours through [`spectra`] (spectrum, blackbody) and [`ior`] (named indices and conductors,
//!   [`tables`] generated from Mitsuba by tools/make-mitsuba-tables);
//! - [`convert`]: the tree → [`SceneDescription`], with [`geometry`] (rectangle, cube) and [`ply`].
//!
//! Every error names the file, line and column; what prism cannot render yet is an error saying
//! "not supported yet".

pub mod convert;
pub mod geometry;
pub mod ior;
pub mod plugins;
pub mod ply;
pub mod reader;
pub mod scene;
pub mod spectra;
pub mod tables;
pub mod transforms;
pub mod values;
pub mod xml;

use std::path::Path;

pub use scene::MitsubaScene;

use super::description::SceneDescription;
use super::error::SceneError;

/// Reads a `.xml` scene into prism's description.
pub fn load_file(path: &Path) -> Result<SceneDescription, SceneError> {
    load_file_with(path, &[])
}

/// Reads a `.xml` scene with `name=value` parameters overriding its `<default>`s (Mitsuba's `-D`).
pub fn load_file_with(
    path: &Path,
    parameters: &[(String, String)],
) -> Result<SceneDescription, SceneError> {
    convert::to_description(&load_tree(path, parameters)?)
}

/// Reads a `.xml` file into the format-level tree.
pub fn load_tree(path: &Path, parameters: &[(String, String)]) -> Result<MitsubaScene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_tree(&text, path, parameters)
}

/// Parses Mitsuba XML text read from `path` (file names in it resolve against `path`'s folder).
pub fn parse_tree(
    text: &str,
    path: &Path,
    parameters: &[(String, String)],
) -> Result<MitsubaScene, SceneError> {
    let located = |(at, message): (xml::Location, String)| SceneError::Invalid {
        path: path.to_owned(),
        line: at.line,
        column: at.column,
        message,
    };
    let root = xml::parse_document(text).map_err(located)?;
    let graph = reader::read(&root, parameters).map_err(located)?;
    plugins::build(&graph, path).map_err(located)
}

/// Parses Mitsuba XML text into prism's description.
pub fn parse(text: &str, path: &Path) -> Result<SceneDescription, SceneError> {
    convert::to_description(&parse_tree(text, path, &[])?)
}

#[cfg(test)]
mod tests;
