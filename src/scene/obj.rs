//! A Wavefront OBJ reader for triangle meshes: `v`, `vn`, `vt` and `f` (polygons are fan-triangulated,
//! negative indices count from the end). Grouping and material statements are ignored; anything else is an
//! error naming the file, line and column.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::error::SceneError;
use crate::shapes::Triangle;

/// Reads an OBJ file into object-space triangles; degenerate faces are dropped.
pub fn load_file(path: &Path) -> Result<Vec<Triangle>, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

/// Parses OBJ text; `path` names the file in errors.
pub fn parse(text: &str, path: &Path) -> Result<Vec<Triangle>, SceneError> {
    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Vec<Vec3> = Vec::new();
    let mut uvs: Vec<Vec2> = Vec::new();
    let mut triangles = Vec::new();
    for (line_index, raw_line) in text.lines().enumerate() {
        let line_number = line_index + 1;
        let line = raw_line.split('#').next().unwrap_or("");
        let error = |column: usize, message: String| SceneError::Invalid {
            path: path.to_owned(),
            line: line_number,
            column,
            message,
        };
        // Tokens with their 1-based columns.
        let tokens: Vec<(usize, &str)> = line
            .char_indices()
            .filter(|&(i, c)| {
                !c.is_whitespace() && (i == 0 || line[..i].ends_with(char::is_whitespace))
            })
            .map(|(i, _)| {
                let rest = &line[i..];
                let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
                (line[..i].chars().count() + 1, &rest[..end])
            })
            .collect();
        let Some(&(keyword_column, keyword)) = tokens.first() else {
            continue;
        };
        let numbers = |count: usize| -> Result<Vec<f32>, SceneError> {
            let values = &tokens[1..];
            if values.len() < count {
                return Err(error(
                    keyword_column,
                    format!("'{keyword}' needs {count} numbers, found {}", values.len()),
                ));
            }
            values
                .iter()
                .take(count)
                .map(|&(column, token)| match token.parse::<f32>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(error(
                        column,
                        format!("expected a finite number, found '{token}'"),
                    )),
                })
                .collect()
        };
        match keyword {
            "v" => {
                let v = numbers(3)?;
                positions.push(Vec3::new(v[0], v[1], v[2]));
            }
            "vn" => {
                let v = numbers(3)?;
                normals.push(Vec3::new(v[0], v[1], v[2]).normalize_or_zero());
            }
            "vt" => {
                let v = numbers(1)?;
                let second = tokens
                    .get(2)
                    .and_then(|(_, t)| t.parse::<f32>().ok())
                    .unwrap_or(0.0);
                uvs.push(Vec2::new(v[0], second));
            }
            "f" => {
                if tokens.len() < 4 {
                    return Err(error(
                        keyword_column,
                        format!(
                            "a face needs at least 3 vertices, found {}",
                            tokens.len() - 1
                        ),
                    ));
                }
                let mut corners = Vec::with_capacity(tokens.len() - 1);
                for &(column, token) in &tokens[1..] {
                    let mut parts = token.split('/');
                    let resolve = |part: Option<&str>,
                                   count: usize,
                                   what: &str|
                     -> Result<Option<usize>, SceneError> {
                        match part {
                            None | Some("") => Ok(None),
                            Some(p) => {
                                let index: i64 = p.parse().map_err(|_| {
                                    error(column, format!("expected a {what} index, found '{p}'"))
                                })?;
                                let resolved = if index > 0 {
                                    index - 1
                                } else {
                                    count as i64 + index
                                };
                                if index == 0 || resolved < 0 || resolved >= count as i64 {
                                    return Err(error(
                                        column,
                                        format!(
                                            "{what} index {index} is out of range (1..={count})"
                                        ),
                                    ));
                                }
                                Ok(Some(resolved as usize))
                            }
                        }
                    };
                    let position = resolve(parts.next(), positions.len(), "vertex")?
                        .ok_or_else(|| error(column, "expected a vertex index".to_owned()))?;
                    let uv = resolve(parts.next(), uvs.len(), "texture coordinate")?;
                    let normal = resolve(parts.next(), normals.len(), "normal")?;
                    corners.push((position, uv, normal));
                }
                for k in 1..corners.len() - 1 {
                    let face = [corners[0], corners[k], corners[k + 1]];
                    let triangle = Triangle::new(
                        face.map(|c| positions[c.0]),
                        if face
                            .iter()
                            .all(|c| c.2.is_some_and(|n| normals[n] != Vec3::ZERO))
                        {
                            Some(face.map(|c| c.2.map_or(Vec3::Z, |n| normals[n])))
                        } else {
                            None
                        },
                        if face.iter().all(|c| c.1.is_some()) {
                            Some(face.map(|c| c.1.map_or(Vec2::ZERO, |t| uvs[t])))
                        } else {
                            None
                        },
                    );
                    if !triangle.is_degenerate() {
                        triangles.push(triangle);
                    }
                }
            }
            "o" | "g" | "s" | "usemtl" | "mtllib" => {}
            other => {
                return Err(error(
                    keyword_column,
                    format!(
                        "unsupported OBJ statement '{other}' (supported: v, vn, vt, f, o, g, s, usemtl, mtllib)"
                    ),
                ));
            }
        }
    }
    Ok(triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_with_normals_and_negative_indices() {
        let text =
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\nf -4 -3 -2\n";
        let triangles = parse(text, Path::new("quad.obj")).expect("valid");
        assert_eq!(triangles.len(), 3);
        assert!(triangles[0].normals().is_some());
        assert!(triangles[2].normals().is_none());
    }

    #[test]
    fn errors_name_line_and_column() {
        let err = parse("v 0 0 0\nv 1 x 0\n", Path::new("bad.obj")).expect_err("bad number");
        let message = err.to_string();
        assert!(message.starts_with("bad.obj:2:5:"), "{message}");
        let err = parse("v 0 0 0\nf 1 2 3\n", Path::new("bad.obj")).expect_err("bad index");
        assert!(err.to_string().starts_with("bad.obj:2:5:"), "{err}");
        let err = parse("curv 0 1\n", Path::new("bad.obj")).expect_err("unsupported");
        assert!(
            err.to_string().contains("unsupported OBJ statement"),
            "{err}"
        );
    }
}
