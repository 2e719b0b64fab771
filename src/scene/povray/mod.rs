//! The POV-Ray 3.7 scene-language front-end: a subset of the language (listed in the repository's README.md) read with POV-Ray's
//! semantics into the same format-neutral [`SceneDescription`] as the TOML front-end. Anything outside the
//! subset is an error naming the construct, the file, line and column; statements that cannot change the
//! image are accepted with a warning.

pub mod convert;
pub mod export;
pub mod lexer;
pub mod objects;
pub mod parser;
pub mod statements;
pub mod textures;
pub mod transforms;
pub mod values;

use std::path::Path;

use super::description::SceneDescription;
use super::error::{SceneError, line_and_column};

/// Reads a `.pov` file.
pub fn load_file(path: &Path) -> Result<SceneDescription, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

/// Parses POV-Ray scene text read from `path`.
pub fn parse(text: &str, path: &Path) -> Result<SceneDescription, SceneError> {
    let tokens = lexer::tokenize(text).map_err(|(offset, message)| {
        let (line, column) = line_and_column(text, offset);
        SceneError::Invalid {
            path: path.to_owned(),
            line,
            column,
            message,
        }
    })?;
    let mut parser = parser::Parser::new(tokens, text, path);
    let scene = parser.scene()?;
    parser.convert(scene, path, text)
}

#[cfg(test)]
mod tests;
