//! A small PLY reader for triangle meshes: `ascii` and `binary_little_endian` 1.0; a `vertex` element
//! with `x y z`, optional `nx ny nz` and optional texture coordinates (`u v`, `s t` or
//! `texture_u texture_v`); a `face` element with a list property `vertex_indices` (or `vertex_index`),
//! polygons fan-triangulated. Other properties and elements are read past. Errors say what is wrong and
//! where (header line, face or vertex number); a truncated or corrupt file never panics.

use glam::{Vec2, Vec3};

use crate::shapes::Triangle;

/// A mesh read from a PLY file, indexed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlyMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals, when the file has them.
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex texture coordinates, when the file has them.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles as vertex indices (checked to be in range).
    pub triangles: Vec<[u32; 3]>,
}

impl PlyMesh {
    /// The triangles with their attributes.
    #[must_use]
    pub fn to_triangles(&self) -> Vec<Triangle> {
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let idx = [a as usize, b as usize, c as usize];
                Triangle::new(
                    idx.map(|i| self.positions[i]),
                    self.normals.as_ref().map(|n| idx.map(|i| n[i])),
                    self.uvs.as_ref().map(|u| idx.map(|i| u[i])),
                )
            })
            .collect()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
struct PropertyDef {
    name: String,
    /// `Some(count type)` for list properties.
    list: Option<Scalar>,
    scalar: Scalar,
}

#[derive(Clone, Debug)]
struct ElementDef {
    name: String,
    count: usize,
    properties: Vec<PropertyDef>,
}

/// Where the values come from.
enum Body<'a> {
    Ascii(std::str::SplitAsciiWhitespace<'a>),
    Binary { data: &'a [u8], offset: usize },
}

impl Body<'_> {
    fn read(&mut self, scalar: Scalar) -> Result<f64, String> {
        match self {
            Self::Ascii(tokens) => {
                let token = tokens
                    .next()
                    .ok_or_else(|| "the file ends before all elements were read".to_owned())?;
                token
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("'{token}' is not a number"))
            }
            Self::Binary { data, offset } => {
                let size = scalar.size();
                let bytes = data.get(*offset..*offset + size).ok_or_else(|| {
                    format!(
                        "the file ends at byte {} before all elements were read",
                        data.len()
                    )
                })?;
                *offset += size;
                let mut b = [0u8; 8];
                b[..size].copy_from_slice(bytes);
                Ok(match scalar {
                    Scalar::I8 => f64::from(b[0] as i8),
                    Scalar::U8 => f64::from(b[0]),
                    Scalar::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
                    Scalar::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
                    Scalar::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::F64 => f64::from_le_bytes(b),
                })
            }
        }
    }
}

/// Largest element count accepted (bounds allocations for corrupt headers).
const MAX_COUNT: usize = 1 << 26;

/// Parses a PLY file's bytes.
pub fn parse(data: &[u8]) -> Result<PlyMesh, String> {
    // The header is ASCII up to and including the "end_header" line.
    let marker = b"end_header";
    let end = data
        .windows(marker.len())
        .position(|w| w == marker)
        .ok_or_else(|| "no 'end_header' line: not a PLY file".to_owned())?;
    let header_end = data[end..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(data.len(), |i| end + i + 1);
    let header = std::str::from_utf8(&data[..header_end])
        .map_err(|_| "the PLY header is not ASCII text".to_owned())?;
    let mut lines = header.lines().enumerate();
    match lines.next() {
        Some((_, first)) if first.trim() == "ply" => {}
        _ => return Err("line 1: a PLY file starts with 'ply'".to_owned()),
    }
    let mut binary = None;
    let mut elements: Vec<ElementDef> = Vec::new();
    for (index, line) in lines {
        let number = index + 1;
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            [] => {}
            ["comment" | "obj_info", ..] => {}
            ["format", format, version] => {
                if *version != "1.0" {
                    return Err(format!(
                        "line {number}: PLY version {version} is not supported (1.0)"
                    ));
                }
                binary = Some(match *format {
                    "ascii" => false,
                    "binary_little_endian" => true,
                    "binary_big_endian" => {
                        return Err(format!(
                            "line {number}: not supported yet: binary_big_endian PLY (ascii and binary_little_endian are)"
                        ));
                    }
                    other => return Err(format!("line {number}: unknown PLY format '{other}'")),
                });
            }
            ["element", name, count] => {
                let count: usize = count
                    .parse()
                    .ok()
                    .filter(|c| *c <= MAX_COUNT)
                    .ok_or_else(|| format!("line {number}: bad element count '{count}'"))?;
                elements.push(ElementDef {
                    name: (*name).to_owned(),
                    count,
                    properties: Vec::new(),
                });
            }
            ["property", "list", count_type, item_type, name] => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| format!("line {number}: a property before any element"))?;
                let list = Scalar::parse(count_type)
                    .ok_or_else(|| format!("line {number}: unknown type '{count_type}'"))?;
                let scalar = Scalar::parse(item_type)
                    .ok_or_else(|| format!("line {number}: unknown type '{item_type}'"))?;
                element.properties.push(PropertyDef {
                    name: (*name).to_owned(),
                    list: Some(list),
                    scalar,
                });
            }
            ["property", scalar, name] => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| format!("line {number}: a property before any element"))?;
                let scalar = Scalar::parse(scalar)
                    .ok_or_else(|| format!("line {number}: unknown type '{scalar}'"))?;
                element.properties.push(PropertyDef {
                    name: (*name).to_owned(),
                    list: None,
                    scalar,
                });
            }
            ["end_header"] => break,
            _ => {
                return Err(format!(
                    "line {number}: cannot read the header line '{}'",
                    line.trim()
                ));
            }
        }
    }
    let binary = binary.ok_or_else(|| "the header has no 'format' line".to_owned())?;
    let mut body = if binary {
        Body::Binary {
            data,
            offset: header_end,
        }
    } else {
        let text = std::str::from_utf8(&data[header_end..])
            .map_err(|_| "an ascii PLY body must be text".to_owned())?;
        Body::Ascii(text.split_ascii_whitespace())
    };
    let mut mesh = PlyMesh::default();
    let mut vertex_count = None;
    for element in &elements {
        match element.name.as_str() {
            "vertex" => {
                vertex_count = Some(element.count);
                read_vertices(element, &mut body, &mut mesh)?;
            }
            "face" => {
                let Some(count) = vertex_count else {
                    return Err("the face element comes before the vertex element".to_owned());
                };
                read_faces(element, &mut body, count, &mut mesh)?;
            }
            _ => {
                for _ in 0..element.count {
                    for property in &element.properties {
                        read_property(property, &mut body)?;
                    }
                }
            }
        }
    }
    if vertex_count.is_none() {
        return Err("the file has no vertex element".to_owned());
    }
    Ok(mesh)
}

fn read_property(property: &PropertyDef, body: &mut Body<'_>) -> Result<Vec<f64>, String> {
    match property.list {
        None => Ok(vec![body.read(property.scalar)?]),
        Some(count_type) => {
            let count = body.read(count_type)?;
            if !(0.0..=1024.0).contains(&count) || count.fract() != 0.0 {
                return Err(format!("a list of {count} entries in '{}'", property.name));
            }
            (0..count as usize)
                .map(|_| body.read(property.scalar))
                .collect()
        }
    }
}

fn read_vertices(
    element: &ElementDef,
    body: &mut Body<'_>,
    mesh: &mut PlyMesh,
) -> Result<(), String> {
    let find = |names: &[&str]| {
        element
            .properties
            .iter()
            .position(|p| names.contains(&p.name.as_str()) && p.list.is_none())
    };
    let (Some(x), Some(y), Some(z)) = (find(&["x"]), find(&["y"]), find(&["z"])) else {
        return Err("the vertex element needs x, y and z".to_owned());
    };
    let normal = match (find(&["nx"]), find(&["ny"]), find(&["nz"])) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        (None, None, None) => None,
        _ => return Err("vertex normals need all of nx, ny and nz".to_owned()),
    };
    let uv = match (
        find(&["u", "s", "texture_u", "texture_s"]),
        find(&["v", "t", "texture_v", "texture_t"]),
    ) {
        (Some(a), Some(b)) => Some([a, b]),
        (None, None) => None,
        _ => return Err("texture coordinates need both u and v".to_owned()),
    };
    mesh.positions.reserve(element.count.min(1 << 20));
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let mut values = vec![0.0f64; element.properties.len()];
    for index in 0..element.count {
        for (slot, property) in element.properties.iter().enumerate() {
            let read = read_property(property, body).map_err(|e| format!("vertex {index}: {e}"))?;
            values[slot] = read.first().copied().unwrap_or(0.0);
        }
        let v = |i: usize| values[i] as f32;
        mesh.positions.push(Vec3::new(v(x), v(y), v(z)));
        if let Some([a, b, c]) = normal {
            normals.push(Vec3::new(v(a), v(b), v(c)).normalize_or_zero());
        }
        if let Some([a, b]) = uv {
            uvs.push(Vec2::new(v(a), v(b)));
        }
    }
    mesh.normals = normal.map(|_| normals);
    mesh.uvs = uv.map(|_| uvs);
    Ok(())
}

fn read_faces(
    element: &ElementDef,
    body: &mut Body<'_>,
    vertex_count: usize,
    mesh: &mut PlyMesh,
) -> Result<(), String> {
    let Some(indices) = element
        .properties
        .iter()
        .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"))
    else {
        return Err("the face element needs a list property vertex_indices".to_owned());
    };
    for index in 0..element.count {
        for (slot, property) in element.properties.iter().enumerate() {
            let values = read_property(property, body).map_err(|e| format!("face {index}: {e}"))?;
            if slot != indices {
                continue;
            }
            if values.len() < 3 {
                return Err(format!(
                    "face {index} has {} vertices; at least 3 are needed",
                    values.len()
                ));
            }
            let mut corner = Vec::with_capacity(values.len());
            for value in values {
                if !(value >= 0.0 && value < vertex_count as f64) || value.fract() != 0.0 {
                    return Err(format!(
                        "face {index} refers to vertex {value}, but there are {vertex_count}"
                    ));
                }
                corner.push(value as u32);
            }
            for i in 1..corner.len() - 1 {
                mesh.triangles.push([corner[0], corner[i], corner[i + 1]]);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = "ply\nformat ascii 1.0\ncomment a quad\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n";

    #[test]
    fn ascii_quads_are_fan_triangulated() {
        let mesh = parse(ASCII.as_bytes()).expect("valid");
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(mesh.normals.is_none());
        assert_eq!(mesh.uvs.as_ref().map(|u| u[2]), Some(Vec2::new(1.0, 1.0)));
        assert_eq!(mesh.to_triangles().len(), 2);
    }

    #[test]
    fn binary_little_endian_with_normals() {
        let mut data = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n".to_vec();
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for v in p.iter().chain(&[0.0, 0.0, 2.0]) {
                data.extend_from_slice(&v.to_le_bytes());
            }
            data.push(255);
        }
        data.push(3);
        for i in [0u32, 1, 2] {
            data.extend_from_slice(&i.to_le_bytes());
        }
        let mesh = parse(&data).expect("valid");
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
        assert_eq!(mesh.normals.as_ref().map(|n| n[1]), Some(Vec3::Z));
        // Truncation anywhere is an error, never a panic.
        for cut in 0..data.len() {
            let _ = parse(&data[..cut]);
        }
        assert!(
            parse(&data[..data.len() - 1])
                .expect_err("truncated")
                .contains("ends")
        );
    }

    #[test]
    fn bad_files_are_explained() {
        assert!(
            parse(b"hello")
                .expect_err("no header")
                .contains("end_header")
        );
        let big_endian = ASCII.replace("ascii", "binary_big_endian");
        assert!(
            parse(big_endian.as_bytes())
                .expect_err("be")
                .contains("not supported yet")
        );
        let out_of_range = ASCII.replace("4 0 1 2 3", "3 0 1 9");
        assert!(
            parse(out_of_range.as_bytes())
                .expect_err("index")
                .contains("vertex 9")
        );
        let no_z = ASCII.replace("property float z\n", "");
        assert!(parse(no_z.as_bytes()).is_err());
    }
}
