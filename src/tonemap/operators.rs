//! Tone-mapping operators: scene-referred linear Rec.709 in, display-referred
//! linear Rec.709 in `[0, 1]` out (before the sRGB transfer function).
//!
//! All operators are evaluated in `f64` so that very large (but finite)
//! inputs neither overflow nor turn into NaN.

use std::fmt;
use std::str::FromStr;

/// A tone-mapping operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Operator {
    /// Clip each channel to `[0, 1]`.
    Clamp,
    /// Extended Reinhard (Reinhard et al. 2002, equation 4) on luminance,
    /// with a white point.
    Reinhard,
    /// Stephen Hill's fit of the ACES RRT + sRGB ODT.
    Aces,
    /// AgX as in three.js's `AgXToneMapping` (Blender's matrices).
    #[default]
    Agx,
    /// Khronos PBR Neutral.
    Neutral,
}

impl Operator {
    /// All operators, in the order they are listed to users.
    pub const ALL: [Operator; 5] = [
        Operator::Clamp,
        Operator::Reinhard,
        Operator::Aces,
        Operator::Agx,
        Operator::Neutral,
    ];

    /// The operator's name as accepted by [`FromStr`] (`clamp`, `reinhard`,
    /// `aces`, `agx`, `neutral`).
    pub fn name(self) -> &'static str {
        match self {
            Operator::Clamp => "clamp",
            Operator::Reinhard => "reinhard",
            Operator::Aces => "aces",
            Operator::Agx => "agx",
            Operator::Neutral => "neutral",
        }
    }
}

impl fmt::Display for Operator {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(self.name())
    }
}

/// The error for an unknown operator name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown tone-mapping operator {name:?}; expected one of: clamp, reinhard, aces, agx, neutral"
)]
pub struct ParseOperatorError {
    /// The name that was not recognised.
    pub name: String,
}

impl FromStr for Operator {
    type Err = ParseOperatorError;

    /// Parses an operator name, ignoring ASCII case and surrounding spaces.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let trimmed = text.trim();
        Operator::ALL
            .into_iter()
            .find(|operator| operator.name().eq_ignore_ascii_case(trimmed))
            .ok_or_else(|| ParseOperatorError {
                name: text.to_string(),
            })
    }
}

/// Rec.709 / sRGB relative luminance of linear RGB.
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// Maps one exposed linear Rec.709 pixel to display-referred linear RGB in
/// `[0, 1]` (the sRGB transfer function is applied afterwards).
///
/// `white_luminance` is the Reinhard white point `Lw` (the smallest
/// luminance mapped to white) and is ignored by the other operators; a
/// non-positive or NaN white point is treated as infinite (plain
/// `L / (1 + L)`). NaN components are treated as 0 and infinite ones as
/// `±f32::MAX`, so the result is always finite.
pub fn map_pixel(operator: Operator, rgb: [f32; 3], white_luminance: f32) -> [f32; 3] {
    let rgb = rgb.map(|value| {
        if value.is_nan() {
            0.0
        } else {
            f64::from(value.clamp(-f32::MAX, f32::MAX))
        }
    });
    let mapped = match operator {
        Operator::Clamp => rgb,
        Operator::Reinhard => reinhard_extended(rgb, f64::from(white_luminance)),
        Operator::Aces => aces_hill(rgb),
        Operator::Agx => agx(rgb),
        Operator::Neutral => khronos_pbr_neutral(rgb),
    };
    mapped.map(|value| {
        if value.is_nan() {
            0.0
        } else {
            value.clamp(0.0, 1.0) as f32
        }
    })
}

/// A 3×3 matrix, row-major, applied as `M · v`.
type Matrix = [[f64; 3]; 3];

/// `M · v`.
fn multiply(matrix: &Matrix, vector: [f64; 3]) -> [f64; 3] {
    matrix.map(|row| row[0] * vector[0] + row[1] * vector[1] + row[2] * vector[2])
}

/// The inverse of a 3×3 matrix by the adjugate (the matrices used here are
/// well conditioned).
#[cfg(test)]
const fn invert(m: &Matrix) -> Matrix {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let determinant = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    let inverse_determinant = 1.0 / determinant;
    [
        [
            c00 * inverse_determinant,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inverse_determinant,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inverse_determinant,
        ],
        [
            c01 * inverse_determinant,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inverse_determinant,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inverse_determinant,
        ],
        [
            c02 * inverse_determinant,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inverse_determinant,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inverse_determinant,
        ],
    ]
}

/// Rec.709 luminance in `f64`.
fn luminance_f64(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// Extended Reinhard on luminance: `Ld = L (1 + L / Lw²) / (1 + L)`, RGB
/// scaled by `Ld / L` (black for `L <= 0`). Not yet clamped.
fn reinhard_extended(rgb: [f64; 3], white_luminance: f64) -> [f64; 3] {
    let white = if white_luminance > 0.0 {
        white_luminance
    } else {
        f64::INFINITY
    };
    let luminance = luminance_f64(rgb);
    if luminance <= 0.0 || luminance.is_nan() {
        return [0.0; 3];
    }
    let scale = (1.0 + luminance / (white * white)) / (1.0 + luminance);
    rgb.map(|value| value * scale)
}

/// ACES input matrix of Stephen Hill's fit (sRGB → XYZ → D65→D60 → AP1 →
/// RRT_SAT), row-major.
const ACES_INPUT: Matrix = [
    [0.59719, 0.35458, 0.04823],
    [0.07600, 0.90834, 0.01566],
    [0.02840, 0.13383, 0.83777],
];

/// ACES output matrix of Stephen Hill's fit (ODT_SAT → XYZ → D60→D65 →
/// sRGB), row-major.
const ACES_OUTPUT: Matrix = [
    [1.60475, -0.53108, -0.07367],
    [-0.10208, 1.10813, -0.00605],
    [-0.00327, -0.07276, 1.07602],
];

/// Hill's rational fit of the RRT and ODT, per channel.
fn rrt_and_odt_fit(value: f64) -> f64 {
    let numerator = value * (value + 0.0245786) - 0.000090537;
    let denominator = value * (0.983729 * value + 0.4329510) + 0.238081;
    numerator / denominator
}

/// Stephen Hill's ACES fit: `Mout · RRTODT(Min · v)`. Unlike three.js's
/// `ACESFilmicToneMapping` there is no extra `1 / 0.6` exposure factor.
/// Not yet clamped.
fn aces_hill(rgb: [f64; 3]) -> [f64; 3] {
    multiply(
        &ACES_OUTPUT,
        multiply(&ACES_INPUT, rgb).map(rrt_and_odt_fit),
    )
}

// AgX, following three.js's `AgXToneMapping`
// (src/renderers/shaders/ShaderChunk/tonemapping_pars_fragment.glsl.js).
//
// Matrix orientation: GLSL's `mat3(vec3 a, vec3 b, vec3 c)` takes *columns*,
// and three.js applies every matrix as `M * v`. Its `AgXInsetMatrix` is built
// from the columns (0.8566, 0.1373, 0.1119), (0.0951, 0.7612, 0.0768),
// (0.0483, 0.1014, 0.8113), so as a row-major matrix applied as `M · v` its
// first row is (0.8566, 0.0951, 0.0483) — the rows below. Each row sums to 1,
// so neutral greys stay neutral. three.js computes the outset matrix as
// `inverse(AgXOutsetMatrixInv)`; the row-major outset below is that inverse
// (checked by a unit test against the three.js columns). The Rec.2020 →
// sRGB matrix is written row-major inside `transpose(...)` in three.js, i.e.
// it is also applied as `M · v` with the rows below.

/// Linear Rec.2020 → linear sRGB (ITU-R BT.2407), row-major.
const REC2020_TO_SRGB: Matrix = [
    [1.6605, -0.5876, -0.0728],
    [-0.1246, 1.1329, -0.0083],
    [-0.0182, -0.1006, 1.1187],
];

/// Linear sRGB → linear Rec.2020 as three.js writes it (`LINEAR_SRGB_TO_LINEAR_REC2020`, GLSL columns
/// (0.6274, 0.0691, 0.0164), (0.3293, 0.9195, 0.0880), (0.0433, 0.0113, 0.8956)), row-major: the
/// four-digit BT.2087 matrix, not the exact inverse of [`REC2020_TO_SRGB`] (they differ by ~1e-4).
const SRGB_TO_REC2020: Matrix = [
    [0.6274, 0.3293, 0.0433],
    [0.0691, 0.9195, 0.0113],
    [0.0164, 0.0880, 0.8956],
];

/// AgX inset matrix (Rec.2020 → AgX working space), row-major.
const AGX_INSET: Matrix = [
    [0.856627153315983, 0.0951212405381588, 0.0482516061458583],
    [0.137318972929847, 0.761241990602591, 0.101439036467562],
    [0.11189821299995, 0.0767994186031903, 0.811302368396859],
];

/// AgX outset matrix (AgX working space → Rec.2020), row-major.
const AGX_OUTSET: Matrix = [
    [1.127100581814, -0.110606643097, -0.016493938718],
    [-0.141329763498, 1.157823702216, -0.016493938718],
    [-0.141329763498, -0.110606643097, 1.251936406595],
];

/// Lower end of the AgX log2 encoding in stops (three.js's `AgxMinEv`, `log2(2^-10 · 0.18)`).
const AGX_MINIMUM_EV: f64 = -12.47393;
/// Upper end of the AgX log2 encoding in stops (three.js's `AgxMaxEv`).
const AGX_MAXIMUM_EV: f64 = 4.026069;

/// The polynomial approximation of AgX's default-contrast sigmoid.
fn agx_sigmoid(t: f64) -> f64 {
    let t2 = t * t;
    let t4 = t2 * t2;
    15.5 * t4 * t2 - 40.14 * t4 * t + 31.96 * t4 - 6.868 * t2 * t + 0.4298 * t2 + 0.1191 * t
        - 0.00232
}

/// AgX (three.js's `AgXToneMapping`, step for step). Not yet clamped.
fn agx(rgb: [f64; 3]) -> [f64; 3] {
    let rec2020 = multiply(&SRGB_TO_REC2020, rgb);
    let inset = multiply(&AGX_INSET, rec2020);
    let curved = inset.map(|value| {
        let encoded =
            (value.max(1e-10).log2() - AGX_MINIMUM_EV) / (AGX_MAXIMUM_EV - AGX_MINIMUM_EV);
        agx_sigmoid(encoded.clamp(0.0, 1.0))
    });
    let outset = multiply(&AGX_OUTSET, curved).map(|value| value.max(0.0).powf(2.2));
    multiply(&REC2020_TO_SRGB, outset)
}

/// Khronos PBR Neutral. Not yet clamped.
fn khronos_pbr_neutral(rgb: [f64; 3]) -> [f64; 3] {
    const START_COMPRESSION: f64 = 0.8 - 0.04;
    const DESATURATION: f64 = 0.15;
    let minimum = rgb[0].min(rgb[1]).min(rgb[2]);
    let offset = if minimum < 0.08 {
        minimum - 6.25 * minimum * minimum
    } else {
        0.04
    };
    let colour = rgb.map(|value| value - offset);
    let peak = colour[0].max(colour[1]).max(colour[2]);
    if peak < START_COMPRESSION {
        return colour;
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    let colour = colour.map(|value| value * new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    colour.map(|value| value * (1.0 - g) + new_peak * g)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(operator: Operator, value: f32) -> [f32; 3] {
        map_pixel(operator, [value; 3], f32::INFINITY)
    }

    fn assert_close(actual: f32, expected: f32, tolerance: f32) {
        assert!(
            (actual - expected).abs() <= tolerance,
            "{actual} is not within {tolerance} of {expected}"
        );
    }

    #[test]
    fn names_round_trip() {
        for operator in Operator::ALL {
            let parsed: Operator = operator.to_string().parse().expect("parse own name");
            assert_eq!(parsed, operator);
        }
        assert_eq!("AgX".parse::<Operator>(), Ok(Operator::Agx));
        let error = "filmic".parse::<Operator>().expect_err("unknown name");
        assert!(error.to_string().contains("filmic"));
        assert_eq!(Operator::default(), Operator::Agx);
    }

    #[test]
    fn clamp_clips_each_channel() {
        assert_eq!(
            map_pixel(Operator::Clamp, [2.0, 0.5, -1.0], 1.0),
            [1.0, 0.5, 0.0]
        );
        assert_eq!(grey(Operator::Clamp, 0.25), [0.25; 3]);
    }

    #[test]
    fn reinhard_known_values() {
        // Lw → ∞: L / (1 + L).
        for luminance in [0.1_f32, 0.5, 1.0, 3.0] {
            let mapped = map_pixel(Operator::Reinhard, [luminance; 3], 1e30);
            for channel in mapped {
                assert_close(channel, luminance / (1.0 + luminance), 1e-6);
            }
        }
        // L = Lw maps to exactly 1.
        let mapped = map_pixel(Operator::Reinhard, [4.0; 3], 4.0);
        for channel in mapped {
            assert_close(channel, 1.0, 1e-6);
        }
        // Extended formula at L = 1, Lw = 2: 1 · (1 + 1/4) / 2 = 0.625.
        assert_close(map_pixel(Operator::Reinhard, [1.0; 3], 2.0)[0], 0.625, 1e-6);
        // Hue is preserved below white: channel ratios stay the same.
        let mapped = map_pixel(Operator::Reinhard, [0.2, 0.1, 0.05], 10.0);
        assert_close(mapped[0] / mapped[1], 2.0, 1e-5);
        assert_close(mapped[1] / mapped[2], 2.0, 1e-5);
        // Black and negative luminance give black; a bad white point is ∞.
        assert_eq!(map_pixel(Operator::Reinhard, [0.0; 3], 1.0), [0.0; 3]);
        assert_eq!(map_pixel(Operator::Reinhard, [-1.0; 3], 1.0), [0.0; 3]);
        assert_close(map_pixel(Operator::Reinhard, [1.0; 3], 0.0)[0], 0.5, 1e-6);
        assert_close(
            map_pixel(Operator::Reinhard, [1.0; 3], f32::NAN)[0],
            0.5,
            1e-6,
        );
    }

    #[test]
    fn aces_known_values() {
        // RRTODT(0) = -0.000090537 / 0.238081 < 0, clamped to 0.
        assert!(rrt_and_odt_fit(0.0) < 0.0);
        assert_close(rrt_and_odt_fit(0.0) as f32, -0.000090537 / 0.238081, 1e-9);
        assert_eq!(grey(Operator::Aces, 0.0), [0.0; 3]);
        // RRTODT(∞) = 1 / 0.983729 > 1, clamped to 1.
        for channel in grey(Operator::Aces, 1e6) {
            assert_close(channel, 1.0, 1e-6);
        }
        // Mid grey, straight from the formula (both matrices have unit row
        // sums, so grey stays grey).
        let expected = rrt_and_odt_fit(0.18) as f32;
        for channel in grey(Operator::Aces, 0.18) {
            assert_close(channel, expected, 1e-4);
        }
        assert!((0.1..0.3).contains(&expected), "{expected}");
        let mut previous = -1.0;
        for step in 0..200 {
            let value = grey(Operator::Aces, step as f32 * 0.05)[1];
            assert!(value >= previous);
            previous = value;
        }
    }

    /// `(input, output)` pairs of ACES (Hill) and AgX (three.js) printed by tools/tonemap-known-values.py,
    /// which computes them with numpy from the published constants and conventions (BakingLab's HLSL
    /// `mul(M, v)`, three.js's column-major GLSL matrices), independently of this file.
    const ACES_KNOWN: [([f32; 3], [f64; 3]); 4] = [
        ([0.18, 0.18, 0.18], [0.105591247, 0.105591247, 0.105590191]),
        ([1.0, 1.0, 1.0], [0.619115427, 0.619115427, 0.619109236]),
        ([1.0, 0.1, 0.01], [0.685807843, 0.057676291, 0.006636843]),
        ([0.05, 0.4, 2.0], [0.081366053, 0.305875782, 0.808629795]),
    ];
    const AGX_KNOWN: [([f32; 3], [f64; 3]); 4] = [
        ([0.18, 0.18, 0.18], [0.214548629, 0.214502356, 0.214499165]),
        ([1.0, 1.0, 1.0], [0.590229442, 0.590136120, 0.590102344]),
        ([1.0, 0.1, 0.01], [0.684324033, 0.192295334, 0.088216424]),
        ([0.05, 0.4, 2.0], [0.218736720, 0.457308683, 0.825293731]),
    ];

    #[test]
    fn aces_and_agx_match_an_independent_computation() {
        for (operator, known) in [(Operator::Aces, ACES_KNOWN), (Operator::Agx, AGX_KNOWN)] {
            for (input, expected) in known {
                let mapped = map_pixel(operator, input, f32::INFINITY);
                for channel in 0..3 {
                    // f32 input and output; the reference is f64 throughout.
                    let error = (f64::from(mapped[channel]) - expected[channel]).abs();
                    assert!(
                        error < 2e-6,
                        "{operator:?} {input:?} channel {channel}: {} against {}",
                        mapped[channel],
                        expected[channel]
                    );
                }
            }
        }
    }

    #[test]
    fn agx_matrices_match_three_js() {
        // three.js's AgXOutsetMatrixInv, given there as GLSL columns.
        let columns = [
            [0.899796955911611, 0.11142098895748, 0.11142098895748],
            [0.0871996192028351, 0.875575586156966, 0.0871996192028349],
            [0.013003424885555, 0.0130034248855548, 0.801379391839686],
        ];
        let row_major: Matrix =
            std::array::from_fn(|row| std::array::from_fn(|column| columns[column][row]));
        let outset = invert(&row_major);
        for row in 0..3 {
            for column in 0..3 {
                assert!(
                    (outset[row][column] - AGX_OUTSET[row][column]).abs() < 1e-9,
                    "outset[{row}][{column}]: {} vs {}",
                    outset[row][column],
                    AGX_OUTSET[row][column]
                );
            }
        }
        // three.js's sRGB → Rec.2020 matrix is the inverse of its Rec.2020 → sRGB one to its four digits.
        let inverse = invert(&REC2020_TO_SRGB);
        for row in 0..3 {
            for column in 0..3 {
                assert!((SRGB_TO_REC2020[row][column] - inverse[row][column]).abs() < 2e-4);
            }
        }
        // Inset rows sum to 1 (greys stay grey).
        for row in AGX_INSET {
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn agx_mid_grey_and_monotone() {
        let mid = grey(Operator::Agx, 0.18);
        for channel in mid {
            assert!(channel > 0.2 && channel < 0.6, "{channel}");
        }
        // Greys stay (nearly) neutral.
        assert_close(mid[0], mid[1], 2e-3);
        assert_close(mid[1], mid[2], 2e-3);
        let mut previous = grey(Operator::Agx, 0.0);
        for step in 1..=400 {
            let value = 1e-4_f32 * 1.05_f32.powi(step);
            let current = grey(Operator::Agx, value);
            for channel in 0..3 {
                assert!(
                    current[channel] >= previous[channel] - 1e-6,
                    "not monotone at {value}"
                );
            }
            previous = current;
        }
        for channel in grey(Operator::Agx, 1e6) {
            assert!(channel > 0.95 && channel <= 1.0, "{channel}");
        }
        for channel in grey(Operator::Agx, 0.0) {
            assert!((0.0..0.01).contains(&channel), "{channel}");
        }
    }

    #[test]
    fn neutral_known_values() {
        // Below the compression start the result is the input minus the
        // offset: here min = 0.1 ≥ 0.08, so offset = 0.04.
        let mapped = map_pixel(Operator::Neutral, [0.5, 0.3, 0.1], 1.0);
        assert_close(mapped[0], 0.46, 1e-6);
        assert_close(mapped[1], 0.26, 1e-6);
        assert_close(mapped[2], 0.06, 1e-6);
        // Small minimum: offset = x − 6.25x².
        let x = 0.04_f32;
        let offset = x - 6.25 * x * x;
        let mapped = map_pixel(Operator::Neutral, [0.5, 0.3, x], 1.0);
        assert_close(mapped[0], 0.5 - offset, 1e-6);
        assert_close(mapped[2], x - offset, 1e-6);
        // Huge input stays within [0, 1] and approaches white.
        for channel in map_pixel(Operator::Neutral, [1e8, 1e8, 1e8], 1.0) {
            assert!(channel <= 1.0 && channel > 0.99, "{channel}");
        }
        for channel in map_pixel(Operator::Neutral, [1e8, 2.0, 0.5], 1.0) {
            assert!((0.0..=1.0).contains(&channel), "{channel}");
        }
        assert_eq!(grey(Operator::Neutral, 0.0), [0.0; 3]);
    }

    #[test]
    fn every_operator_is_finite_and_in_range() {
        let inputs = [
            [0.0, 0.0, 0.0],
            [f32::MAX, f32::MAX, f32::MAX],
            [f32::INFINITY, 1.0, 0.0],
            [f32::NAN, 0.5, -f32::INFINITY],
            [-5.0, 100.0, 1e-30],
            [1e30, 1e-30, 0.3],
        ];
        for operator in Operator::ALL {
            for input in inputs {
                for white in [0.0, 1.0, 1e30, f32::INFINITY, f32::NAN] {
                    for channel in map_pixel(operator, input, white) {
                        assert!(
                            (0.0..=1.0).contains(&channel),
                            "{operator} {input:?} {white}: {channel}"
                        );
                    }
                }
            }
        }
    }
}
