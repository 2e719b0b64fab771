//! `translate`, `rotate`, `scale` and `matrix` with POV-Ray's definitions (`source/backend/math/matrices.cpp`,
//! `Compute_Rotation_Transform`, `Compute_Scaling_Transform`): `rotate <a, b, c>` turns about x by `a`
//! degrees, then y by `b`, then z by `c`, with the usual rotation matrices (which look clockwise in
//! POV-Ray's left-handed frame); `matrix` lists the 4×3 row-vector matrix row by row; a zero scale
//! component is replaced by 1 with a warning, as POV-Ray does.

use glam::{DAffine3, DMat3, DVec3};

use super::parser::{Parsed, Parser};
use crate::math::Transform;

/// The transform keywords.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformKeyword {
    /// `translate V`.
    Translate,
    /// `rotate V` (degrees).
    Rotate,
    /// `scale V` (a float scales uniformly).
    Scale,
    /// `matrix <12 floats>`.
    Matrix,
}

impl TransformKeyword {
    /// The keyword for `word`, if it is one.
    #[must_use]
    pub fn from_word(word: &str) -> Option<Self> {
        match word {
            "translate" => Some(Self::Translate),
            "rotate" => Some(Self::Rotate),
            "scale" => Some(Self::Scale),
            "matrix" => Some(Self::Matrix),
            _ => None,
        }
    }
}

impl Parser<'_> {
    /// Reads the operand of the transform keyword `word` (already consumed at `offset`).
    pub fn transform_after(&mut self, offset: usize, word: &str) -> Parsed<Transform> {
        let Some(keyword) = TransformKeyword::from_word(word) else {
            return self.error_at(offset, format!("'{word}' is not a transform"));
        };
        let affine = match keyword {
            TransformKeyword::Translate => DAffine3::from_translation(self.vector3()?),
            TransformKeyword::Rotate => {
                let r = self.vector3()?;
                DAffine3::from_rotation_z(r.z.to_radians())
                    * DAffine3::from_rotation_y(r.y.to_radians())
                    * DAffine3::from_rotation_x(r.x.to_radians())
            }
            TransformKeyword::Scale => {
                let mut s = self.vector3()?;
                for (axis, name) in [(0, "x"), (1, "y"), (2, "z")] {
                    if s[axis] == 0.0 {
                        self.warn_at(
                            offset,
                            format!("scale {name} by 0 changed to 1, as POV-Ray does"),
                        );
                        s[axis] = 1.0;
                    }
                }
                DAffine3::from_scale(s)
            }
            TransformKeyword::Matrix => {
                let matrix_offset = self.offset();
                let v = self.matrix_literal()?;
                let Some(m) = v else {
                    return self.error_at(matrix_offset, "matrix needs <12 floats>");
                };
                // Row-vector convention: p' = [x y z 1]·M, so the rows of M are the images of the axes.
                DAffine3::from_mat3_translation(
                    DMat3::from_cols(
                        DVec3::new(m[0], m[1], m[2]),
                        DVec3::new(m[3], m[4], m[5]),
                        DVec3::new(m[6], m[7], m[8]),
                    ),
                    DVec3::new(m[9], m[10], m[11]),
                )
            }
        };
        match Transform::from_world_from_object(affine) {
            Some(t) => Ok(t),
            None => self.error_at(offset, format!("this {word} is singular or not finite")),
        }
    }

    /// `<m00, m01, …, m32>`: twelve floats.
    fn matrix_literal(&mut self) -> Parsed<Option<[f64; 12]>> {
        if !self.accept_symbol('<') {
            return Ok(None);
        }
        let mut m = [0.0; 12];
        for (i, entry) in m.iter_mut().enumerate() {
            if i > 0 {
                self.expect_symbol(',')?;
            }
            *entry = self.float()?;
        }
        self.expect_symbol('>')?;
        Ok(Some(m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::povray::lexer::tokenize;
    use std::path::Path;

    fn transform(text: &str) -> Transform {
        let tokens = tokenize(text).expect("lexes");
        let mut p = Parser::new(tokens, text, Path::new("t.pov"));
        let token = p.advance();
        let super::super::lexer::TokenKind::Word(word) = token.kind else {
            panic!("word")
        };
        p.transform_after(token.offset, &word).expect("parses")
    }

    #[test]
    fn rotations_follow_povray_matrices() {
        // POV-Ray: rotate 90*y takes +x to −z (x' = x cos + z sin, z' = −x sin + z cos).
        let t = transform("rotate <0, 90, 0>");
        let p = t.point_to_world(DVec3::X);
        assert!((p - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12, "{p}");
        // rotate about x takes +y to +z.
        let p = transform("rotate 90*x").point_to_world(DVec3::Y);
        assert!((p - DVec3::Z).length() < 1e-12, "{p}");
    }

    #[test]
    fn matrix_rows_are_axis_images() {
        let t = transform("matrix <1,0,0, 0,1,0, 0.5,0,1, 1,2,3>");
        let p = t.point_to_world(DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(p, DVec3::new(1.5, 2.0, 4.0));
    }

    #[test]
    fn zero_scale_becomes_one() {
        let t = transform("scale <2, 0, 1>");
        assert_eq!(t.point_to_world(DVec3::ONE), DVec3::new(2.0, 1.0, 1.0));
    }
}
