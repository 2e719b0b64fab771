//! Linear Rec.709 colours as smooth spectra, after Jakob & Hanika 2019, "A Low-Dimensional Function Space
//! for Efficient Spectral Upsampling": a reflectance is `S(c₀t² + c₁t + c₂)`, a sigmoid of a quadratic in
//! the normalised wavelength `t = (λ − 360 nm)/(470 nm)`, with coefficients interpolated from a table fitted
//! offline so that the spectrum under D65 has the colour asked for. The table,
//! `rec709_to_spectrum.bin`, is written by tools/make-rgb-to-spectrum (which documents the fit and the file
//! layout) and embedded in the binary.
//!
//! Colours with a component above 1 (bright emitters, highlight factors, absorption coefficients) are
//! upsampled at half their largest component and scaled back, since a reflectance cannot exceed 1; greys are
//! exactly constant spectra.

use std::cell::Cell;
use std::sync::LazyLock;

use super::cie::{WAVELENGTH_MAX_NM, WAVELENGTH_MIN_NM};
use crate::radiance::Rgb;

/// The fitted table (see tools/make-rgb-to-spectrum). sha256
/// `7fd325eb08a7202de6967f55521acf61c7cef2392351e89429e9af15921783e6` (1 179 788 bytes: 32 nodes per axis;
/// worst fit ΔE*ab 0.005)..
static TABLE_BYTES: &[u8] = include_bytes!("rec709_to_spectrum.bin");

/// The table's first eight bytes.
const TABLE_MAGIC: &[u8; 8] = b"PRSMR2S1";

/// The decoded coefficient table.
struct CoefficientTable {
    /// Nodes per axis.
    resolution: usize,
    /// Nodes of the largest component's value, increasing from 0 to 1.
    scale_nodes: Vec<f32>,
    /// `[channel][scale node][y node][x node][coefficient]`, flattened.
    coefficients: Vec<[f32; 3]>,
    /// For `SCALE_BUCKETS` equal slices of [0, 1], the last scale node at or below the slice's start: the
    /// search for a value's node starts there and steps up at most a few nodes (the nodes are smooth).
    scale_bucket_nodes: Vec<u16>,
}

/// Slices of [0, 1] in the scale-node index (finer than the nodes' densest spacing near 0 and 1).
const SCALE_BUCKETS: usize = 1024;

impl CoefficientTable {
    /// Decodes the embedded table; the layout is fixed by tools/make-rgb-to-spectrum.
    fn decode(bytes: &[u8]) -> Option<Self> {
        let rest = bytes.strip_prefix(TABLE_MAGIC)?;
        let (resolution_bytes, rest) = rest.split_at_checked(4)?;
        let resolution = u32::from_le_bytes(resolution_bytes.try_into().ok()?) as usize;
        if resolution < 2 {
            return None;
        }
        let floats: Vec<f32> = rest
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let cells = 3 * resolution * resolution * resolution;
        if floats.len() != resolution + 3 * cells {
            return None;
        }
        let (scale_nodes, coefficients) = floats.split_at(resolution);
        if scale_nodes.windows(2).any(|w| !(w[0] < w[1])) {
            return None;
        }
        let scale_bucket_nodes = (0..SCALE_BUCKETS)
            .map(|bucket| {
                let start = bucket as f32 / SCALE_BUCKETS as f32;
                let node = scale_nodes
                    .partition_point(|&node| node <= start)
                    .saturating_sub(1)
                    .min(resolution - 2);
                node as u16
            })
            .collect();
        Some(Self {
            resolution,
            scale_bucket_nodes,
            scale_nodes: scale_nodes.to_vec(),
            coefficients: coefficients
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect(),
        })
    }

    /// The last scale node at or below `scale` (at most the second-to-last node): from the first candidate
    /// of its slice, stepping up.
    #[inline]
    fn scale_node(&self, scale: f32) -> usize {
        let last = self.resolution - 1;
        let bucket =
            ((scale.clamp(0.0, 1.0) * SCALE_BUCKETS as f32) as usize).min(SCALE_BUCKETS - 1);
        let mut node = usize::from(self.scale_bucket_nodes[bucket]);
        while node + 1 < last && self.scale_nodes[node + 1] <= scale {
            node += 1;
        }
        node
    }

    /// Trilinearly interpolated coefficients for a colour with components in [0, 1], not all equal.
    fn lookup(&self, rgb: [f32; 3]) -> [f32; 3] {
        // Step 1: the largest component picks the sub-table; the others, relative to it, are x and y
        // (the paper's section 5 parameterisation).
        let channel = if rgb[0] >= rgb[1] && rgb[0] >= rgb[2] {
            0
        } else if rgb[1] >= rgb[2] {
            1
        } else {
            2
        };
        let scale = rgb[channel];
        let x = rgb[(channel + 1) % 3] / scale;
        let y = rgb[(channel + 2) % 3] / scale;
        // Step 2: cells and weights along each axis (x and y uniform, the scale on its own nodes).
        let last = self.resolution - 1;
        let uniform = |v: f32| {
            let f = v.clamp(0.0, 1.0) * last as f32;
            let i = (f as usize).min(last - 1);
            (i, f - i as f32)
        };
        let (xi, xt) = uniform(x);
        let (yi, yt) = uniform(y);
        let zi = self.scale_node(scale);
        let (z0, z1) = (self.scale_nodes[zi], self.scale_nodes[zi + 1]);
        let zt = ((scale - z0) / (z1 - z0)).clamp(0.0, 1.0);
        // Step 3: trilinear interpolation of the coefficients.
        let r = self.resolution;
        let base = ((channel * r + zi) * r + yi) * r + xi;
        let mut result = [0.0f32; 3];
        for (z_offset, wz) in [(0, 1.0 - zt), (r * r, zt)] {
            for (y_offset, wy) in [(0, 1.0 - yt), (r, yt)] {
                let row = &self.coefficients[base + z_offset + y_offset..][..2];
                let (w0, w1) = (wz * wy * (1.0 - xt), wz * wy * xt);
                for k in 0..3 {
                    result[k] += w0 * row[0][k] + w1 * row[1][k];
                }
            }
        }
        result
    }
}

static TABLE: LazyLock<CoefficientTable> = LazyLock::new(|| {
    CoefficientTable::decode(TABLE_BYTES).expect(
        "the embedded table is written by tools/make-rgb-to-spectrum in the layout decoded here",
    )
});

/// The sigmoid `S(x) = 1/2 + x / (2√(1 + x²))` mapping the real line onto (0, 1) (Jakob & Hanika eq. 3);
/// its limits 0 and 1 beyond `|x| = 10⁹`, for infinities, and 0 for NaN.
///
/// Branch-free: the formula is evaluated whatever `x` is and the limit chosen after, so that a spectrum's
/// values at a sample's wavelengths are computed together in vector registers (the same operations lane
/// by lane, so the same bits as one at a time).
#[inline(always)]
fn sigmoid(x: f32) -> f32 {
    let value = 0.5 + 0.5 * x / (1.0 + x * x).sqrt();
    let limit = if x > 0.0 { 1.0 } else { 0.0 };
    // False for NaN and the infinities too.
    if x.abs() <= 1e9 { value } else { limit }
}

/// How many recently upsampled colours each thread remembers.
const RECENT_COLOURS: usize = 16;

/// A key no colour has: `new` clamps components to ≥ 0, so no key is NaN.
const NO_COLOUR: [u32; 3] = [u32::MAX; 3];

thread_local! {
    /// The spectra of the colours this thread upsampled last, direct-mapped by the colour's bits. A scene
    /// has few distinct colours (a Cornell box has five) but a render upsamples them millions of times
    /// (every BSDF evaluation and light sample in spectral mode); a hit here skips the table's
    /// interpolation, and returns exactly what the lookup would (it is a pure function of the colour).
    /// One `Cell` per entry: a hit is one copy out, with no borrow flag to set and clear.
    static RECENT: [Cell<([u32; 3], RgbSpectrum)>; RECENT_COLOURS] = const {
        [const { Cell::new((NO_COLOUR, RgbSpectrum::constant(0.0))) };
            RECENT_COLOURS]
    };
}

/// The cache slot of a colour's bits.
#[inline]
fn recent_slot(key: [u32; 3]) -> usize {
    let mixed = key[0]
        .wrapping_mul(0x9E37_79B1)
        .wrapping_add(key[1].wrapping_mul(0x85EB_CA77))
        .wrapping_add(key[2].wrapping_mul(0xC2B2_AE3D));
    (mixed >> 28) as usize % RECENT_COLOURS
}

/// A colour as a spectrum: `scale · S(c₀t² + c₁t + c₂)`, or the constant `scale` for greys.
// Four floats in one aligned 16-byte block, the constant case marked by c₂ = +∞ rather than an `Option`:
// copied out of the cache, the `Option`'s tag and floats were stored in pieces and the coefficients read
// back with a 16-byte load spanning two of those stores (a store-forwarding stall, a quarter of
// `from_rgb`'s time in a spectral render of the Cornell box).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct RgbSpectrum {
    /// `c₀, c₁, c₂` in the normalised wavelength `t`, then `scale`, the factor on the sigmoid (1 for
    /// reflectances, twice the largest component for brighter colours). A constant spectrum has
    /// `c₂ = +∞` (a fitted coefficient is finite) and is `scale` everywhere.
    terms: [f32; 4],
}

impl RgbSpectrum {
    /// The spectrum of constant value `value`.
    const fn constant(value: f32) -> Self {
        Self {
            terms: [0.0, 0.0, f32::INFINITY, value],
        }
    }

    /// Whether the spectrum is constant.
    #[inline(always)]
    fn is_constant(&self) -> bool {
        self.terms[2] == f32::INFINITY
    }

    /// The spectrum of a linear Rec.709 colour; negative components are taken as 0.
    #[inline]
    #[must_use]
    pub fn new(rgb: Rgb) -> Self {
        let rgb = rgb.to_array().map(|c| c.max(0.0));
        // Greys (white and black included) are flat: exact, and no table lookup.
        if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
            return Self::constant(rgb[0]);
        }
        let key = rgb.map(f32::to_bits);
        RECENT.with(|recent| {
            let entry = &recent[recent_slot(key)];
            let (entry_key, spectrum) = entry.get();
            if entry_key == key {
                spectrum
            } else {
                Self::fit_and_remember(rgb, key, entry)
            }
        })
    }

    /// [`RgbSpectrum::fit`] of a colour not in [`RECENT`], remembered in its slot there. Out of line, so
    /// that the cache hit of `new` stays small enough to inline: returned from a call, the spectrum came
    /// back through memory written with narrow stores and read with a wider load (a store-forwarding
    /// stall, 20 % of `from_rgb_illuminant`'s time in a spectral render of scenes/whitted.toml).
    #[inline(never)]
    #[cold]
    fn fit_and_remember(
        rgb: [f32; 3],
        key: [u32; 3],
        entry: &Cell<([u32; 3], RgbSpectrum)>,
    ) -> Self {
        let spectrum = Self::fit(rgb);
        entry.set((key, spectrum));
        spectrum
    }

    /// The table lookup for a non-grey, non-negative colour.
    fn fit(rgb: [f32; 3]) -> Self {
        let largest = rgb[0].max(rgb[1]).max(rgb[2]);
        // A colour brighter than any reflectance is fitted at half its largest component (well inside the
        // reflectance gamut) and scaled back up.
        let scale = if largest <= 1.0 { 1.0 } else { 2.0 * largest };
        let [c0, c1, c2] = TABLE.lookup(rgb.map(|c| c / scale));
        Self {
            terms: [c0, c1, c2, scale],
        }
    }

    /// The spectrum's value at `wavelength_nm`.
    #[inline]
    #[must_use]
    pub fn evaluate(&self, wavelength_nm: f32) -> f32 {
        self.evaluate_normalised(
            (wavelength_nm - WAVELENGTH_MIN_NM) / (WAVELENGTH_MAX_NM - WAVELENGTH_MIN_NM),
        )
    }

    /// The spectrum's value at normalised wavelength `t = (λ − 360 nm)/(470 nm)`.
    #[inline]
    #[must_use]
    pub fn evaluate_normalised(&self, t: f32) -> f32 {
        self.evaluate_normalised_at(&[t])[0]
    }

    /// The spectrum's values at several normalised wavelengths (a sample's hero wavelengths): what
    /// [`RgbSpectrum::evaluate_normalised`] gives at each, computed side by side.
    #[inline]
    #[must_use]
    pub fn evaluate_normalised_at<const N: usize>(&self, t: &[f32; N]) -> [f32; N] {
        let [c0, c1, c2, scale] = self.terms;
        if self.is_constant() {
            [scale; N]
        } else {
            std::array::from_fn(|i| scale * sigmoid((c0 * t[i] + c1) * t[i] + c2))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remembered_colours_are_exactly_the_lookup() {
        // Many colours, revisited in an order that makes them evict one another from the cache.
        let colours: Vec<Rgb> = (0..200)
            .map(|i| {
                let f = i as f32;
                Rgb::new(
                    (f * 0.37).fract(),
                    (f * 0.61).fract(),
                    (f * 0.13).fract() * 3.0,
                )
            })
            .collect();
        for _ in 0..3 {
            for &c in colours.iter().chain(colours.iter().rev().step_by(7)) {
                let rgb = c.to_array().map(|v| v.max(0.0));
                if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
                    continue;
                }
                assert_eq!(RgbSpectrum::new(c), RgbSpectrum::fit(rgb), "{c:?}");
            }
        }
    }

    #[test]
    fn the_sigmoid_keeps_its_limits_and_lanes_match_single_values() {
        assert_eq!(sigmoid(0.0), 0.5);
        assert_eq!(sigmoid(f32::INFINITY), 1.0);
        assert_eq!(sigmoid(f32::NEG_INFINITY), 0.0);
        assert_eq!(sigmoid(f32::NAN), 0.0);
        assert_eq!(sigmoid(2e9), 1.0);
        assert_eq!(sigmoid(-2e9), 0.0);
        assert!((sigmoid(1.0) - (0.5 + 0.5 / 2f32.sqrt())).abs() < 1e-7);
        assert!((sigmoid(-3.0) - (0.5 - 1.5 / 10f32.sqrt())).abs() < 1e-7);
        for rgb in [
            Rgb::new(0.9, 0.1, 0.2),
            Rgb::new(0.05, 0.4, 0.95),
            Rgb::new(3.0, 0.5, 0.0),
            Rgb::new(0.3, 0.3, 0.3),
        ] {
            let spectrum = RgbSpectrum::new(rgb);
            let t = [-0.1, 0.0, 0.123, 0.5, 0.77, 1.0, 1.2, 0.999];
            let lanes = spectrum.evaluate_normalised_at(&t);
            for (value, t) in lanes.into_iter().zip(t) {
                assert_eq!(value.to_bits(), spectrum.evaluate_normalised(t).to_bits());
            }
        }
    }

    #[test]
    fn the_embedded_table_decodes() {
        let table = CoefficientTable::decode(TABLE_BYTES).expect("valid table");
        assert!(table.resolution >= 16);
        assert_eq!(table.scale_nodes.first(), Some(&0.0));
        assert_eq!(table.scale_nodes.last(), Some(&1.0));
        assert!(table.scale_nodes.windows(2).all(|w| w[0] < w[1]));
        assert!(table.coefficients.iter().flatten().all(|c| c.is_finite()));
    }

    #[test]
    fn the_scale_node_search_finds_the_node_below() {
        let table = CoefficientTable::decode(TABLE_BYTES).expect("valid table");
        let last = table.resolution - 1;
        for i in 0..=20_000 {
            let scale = i as f32 / 20_000.0;
            let expected = table
                .scale_nodes
                .partition_point(|&node| node <= scale)
                .saturating_sub(1)
                .min(last - 1);
            assert_eq!(table.scale_node(scale), expected, "scale {scale}");
        }
    }

    #[test]
    fn a_truncated_table_is_rejected() {
        assert!(CoefficientTable::decode(&TABLE_BYTES[..TABLE_BYTES.len() - 4]).is_none());
        assert!(CoefficientTable::decode(b"PRSMR2S0").is_none());
    }

    #[test]
    fn greys_are_flat_and_reflectances_stay_in_range() {
        let grey = RgbSpectrum::new(Rgb::new(0.4, 0.4, 0.4));
        assert_eq!(grey.evaluate(400.0), 0.4);
        assert_eq!(grey.evaluate(700.0), 0.4);
        let red = RgbSpectrum::new(Rgb::new(0.9, 0.1, 0.05));
        for w in (360..=830).step_by(10) {
            let v = red.evaluate(w as f32);
            assert!((0.0..=1.0).contains(&v), "{w} nm: {v}");
        }
        // Red reflects long wavelengths, not short ones.
        assert!(red.evaluate(650.0) > 0.8 && red.evaluate(450.0) < 0.2);
    }

    #[test]
    fn bright_colours_scale_back_up() {
        let bright = RgbSpectrum::new(Rgb::new(4.0, 2.0, 1.0));
        let dim = RgbSpectrum::new(Rgb::new(0.5, 0.25, 0.125));
        for w in [450.0, 550.0, 650.0] {
            assert!((bright.evaluate(w) - 8.0 * dim.evaluate(w)).abs() < 1e-3 * bright.evaluate(w));
        }
    }
}
