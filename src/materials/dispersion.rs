//! Dispersion: how a dielectric's index of refraction varies with wavelength.
//!
//! Three models, as optical catalogues and POV-Ray state them:
//! - Sellmeier, `n(λ)² = 1 + Σᵢ Bᵢ λ²/(λ² − Cᵢ)` (λ in µm, `Cᵢ` in µm²): glass makers' form, exact to
//!   about 1e-5 over the visible range; the named presets ([`DispersionPreset`]) use it;
//! - Cauchy, `n(λ) = A + B/λ²` (λ in µm), the two-term approximation, also what an Abbe number gives
//!   ([`Dispersion::from_abbe`]);
//! - POV-Ray 3.7's `dispersion` ratio `D`: `n(λ) = ior · D^(−(λ − 555 nm)/350 nm)`, so that the index at
//!   380 nm over the index at 730 nm is `D` (`SpectralBand::GetDispersionIOR`, source/core/colour/spectral.h).
//!
//! Only spectral transport follows a dispersive index; RGB rendering refracts every channel with the
//! interior's one `ior`, which for the Sellmeier and Cauchy models is their value at the Fraunhofer d line
//! (587.56 nm), the wavelength catalogues quote `n_d` at.

use super::dispersion_presets::DISPERSION_PRESETS;

/// The helium d line, nm: where catalogues quote `n_d` and the Abbe number is centred.
pub const FRAUNHOFER_D_NM: f32 = 587.5618;
/// The hydrogen F line, nm (blue end of the Abbe number).
pub const FRAUNHOFER_F_NM: f32 = 486.1327;
/// The hydrogen C line, nm (red end of the Abbe number).
pub const FRAUNHOFER_C_NM: f32 = 656.2725;

/// POV-Ray's dispersion band: its extreme violet and red, nm (`SPECTRAL_VIOLET`, `SPECTRAL_RED`).
const POVRAY_VIOLET_NM: f32 = 380.0;
const POVRAY_RED_NM: f32 = 730.0;

/// A Sellmeier equation with up to four terms (unused terms have `B = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sellmeier {
    /// The oscillator strengths `Bᵢ` (dimensionless).
    pub b: [f32; 4],
    /// The resonance terms `Cᵢ`, µm² (squared resonance wavelengths).
    pub c_um2: [f32; 4],
}

impl Sellmeier {
    /// The index at `wavelength_nm`, evaluated in f64 (the terms nearly cancel in the infrared ones'
    /// denominators only far outside the visible range).
    #[must_use]
    pub fn ior_at(&self, wavelength_nm: f32) -> f32 {
        let lambda2 = (f64::from(wavelength_nm) * 1e-3).powi(2);
        let sum: f64 = self
            .b
            .iter()
            .zip(&self.c_um2)
            .filter(|(b, _)| **b != 0.0)
            .map(|(&b, &c)| f64::from(b) * lambda2 / (lambda2 - f64::from(c)))
            .sum();
        (1.0 + sum).max(0.0).sqrt() as f32
    }
}

/// A named dispersive medium from an optical database (see [`super::dispersion_presets`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DispersionPreset {
    /// Name used in scene files (`ior = "bk7"`).
    pub name: &'static str,
    /// Other accepted names.
    pub aliases: &'static [&'static str],
    /// What the medium is.
    pub description: &'static str,
    /// The refractiveindex.info entry (shelf/book/page) the coefficients come from.
    pub database_entry: &'static str,
    /// The publication the entry cites.
    pub reference: &'static str,
    /// Shortest wavelength the fit is valid at, nm (prism extrapolates the formula beyond its range).
    pub valid_from_nm: f32,
    /// Longest wavelength the fit is valid at, nm.
    pub valid_to_nm: f32,
    /// The coefficients.
    pub sellmeier: Sellmeier,
}

/// The preset named `name` (case-insensitive; spaces, hyphens and underscores are equivalent).
#[must_use]
pub fn dispersion_preset(name: &str) -> Option<&'static DispersionPreset> {
    let canonical = |s: &str| {
        s.to_ascii_lowercase()
            .replace([' ', '_'], "-")
            .trim()
            .to_owned()
    };
    let wanted = canonical(name);
    DISPERSION_PRESETS
        .iter()
        .find(|p| canonical(p.name) == wanted || p.aliases.iter().any(|a| canonical(a) == wanted))
}

/// The names of every preset, for error messages.
#[must_use]
pub fn dispersion_preset_names() -> Vec<&'static str> {
    DISPERSION_PRESETS.iter().map(|p| p.name).collect()
}

/// How an interior's index varies with wavelength.
#[derive(Clone, Debug, PartialEq)]
pub enum Dispersion {
    /// A Sellmeier equation: the index outright.
    Sellmeier(Sellmeier),
    /// Cauchy's `n = A + B/λ²`, λ in µm: the index outright.
    Cauchy {
        /// `A`, the index at infinite wavelength.
        a: f32,
        /// `B`, µm².
        b_um2: f32,
    },
    /// POV-Ray's ratio of the index at 380 nm to the index at 730 nm, scaling the interior's `ior` (its
    /// value at 555 nm).
    PovRayRatio(f32),
}

impl Dispersion {
    /// A two-term Cauchy law through `n_d` at the d line with Abbe number `abbe = (n_d − 1)/(n_F − n_C)`:
    /// `B = (n_d − 1)/(V (1/λ_F² − 1/λ_C²))`, `A = n_d − B/λ_d²`.
    #[must_use]
    pub fn from_abbe(ior_d: f32, abbe: f32) -> Self {
        let inverse_square = |nm: f32| {
            let um = f64::from(nm) * 1e-3;
            1.0 / (um * um)
        };
        let b = (f64::from(ior_d) - 1.0)
            / (f64::from(abbe)
                * (inverse_square(FRAUNHOFER_F_NM) - inverse_square(FRAUNHOFER_C_NM)));
        let a = f64::from(ior_d) - b * inverse_square(FRAUNHOFER_D_NM);
        Self::Cauchy {
            a: a as f32,
            b_um2: b as f32,
        }
    }

    /// The index at `wavelength_nm`, for an interior whose nominal index is `nominal_ior` (used by the
    /// POV-Ray ratio only).
    #[must_use]
    pub fn ior_at(&self, nominal_ior: f32, wavelength_nm: f32) -> f32 {
        match self {
            Self::Sellmeier(sellmeier) => sellmeier.ior_at(wavelength_nm),
            Self::Cauchy { a, b_um2 } => {
                let um = wavelength_nm * 1e-3;
                a + b_um2 / (um * um)
            }
            Self::PovRayRatio(ratio) => {
                let centre = 0.5 * (POVRAY_VIOLET_NM + POVRAY_RED_NM);
                let bandwidth = POVRAY_RED_NM - POVRAY_VIOLET_NM;
                nominal_ior * ratio.powf(-(wavelength_nm - centre) / bandwidth)
            }
        }
    }

    /// The index RGB rendering uses: the value at the d line for the models that give the index outright,
    /// `nominal_ior` for POV-Ray's ratio.
    #[must_use]
    pub fn reference_ior(&self, nominal_ior: f32) -> f32 {
        match self {
            Self::PovRayRatio(_) => nominal_ior,
            _ => self.ior_at(nominal_ior, FRAUNHOFER_D_NM),
        }
    }

    /// Whether the index really varies (a ratio of 1 or a Cauchy `B` of 0 does not).
    #[must_use]
    pub fn varies(&self) -> bool {
        match self {
            Self::Sellmeier(s) => s.b.iter().any(|&b| b != 0.0),
            Self::Cauchy { b_um2, .. } => *b_um2 != 0.0,
            Self::PovRayRatio(ratio) => *ratio != 1.0,
        }
    }

    /// The Abbe number `(n_d − 1)/(n_F − n_C)` of this law (infinite for no dispersion).
    #[must_use]
    pub fn abbe_number(&self, nominal_ior: f32) -> f32 {
        let n = |nm| f64::from(self.ior_at(nominal_ior, nm));
        ((n(FRAUNHOFER_D_NM) - 1.0) / (n(FRAUNHOFER_F_NM) - n(FRAUNHOFER_C_NM))) as f32
    }

    /// POV-Ray's ratio that matches this law at POV-Ray's band ends (380 and 730 nm), for exporting a
    /// scene to POV-Ray (an approximation for Sellmeier and Cauchy laws: POV-Ray's law is a power of the
    /// wavelength offset).
    #[must_use]
    pub fn povray_ratio(&self, nominal_ior: f32) -> f32 {
        self.ior_at(nominal_ior, POVRAY_VIOLET_NM) / self.ior_at(nominal_ior, POVRAY_RED_NM)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bk7_matches_its_catalogue_values() {
        // SCHOTT's N-BK7 data sheet: n_d = 1.51680, n_F = 1.52238, n_C = 1.51432, v_d = 64.17.
        let bk7 = Dispersion::Sellmeier(dispersion_preset("BK7").expect("bk7").sellmeier);
        assert!((bk7.ior_at(1.0, FRAUNHOFER_D_NM) - 1.51680).abs() < 2e-5);
        assert!((bk7.ior_at(1.0, FRAUNHOFER_F_NM) - 1.52238).abs() < 2e-5);
        assert!((bk7.ior_at(1.0, FRAUNHOFER_C_NM) - 1.51432).abs() < 2e-5);
        assert!((bk7.abbe_number(1.0) - 64.17).abs() < 0.1);
    }

    #[test]
    fn other_presets_have_their_known_indices() {
        // n_d of fused silica 1.4585, F2 1.6200, SF11 1.7847, diamond ~2.417, water 1.3330 (handbook value;
        // Daimon and Masumura's fit gives 1.3334 at the d line).
        for (name, n_d, tolerance) in [
            ("fused silica", 1.4585, 2e-4),
            ("flint", 1.6200, 2e-4),
            ("sf11", 1.7847, 2e-4),
            ("diamond", 2.417, 3e-3),
            ("water", 1.3330, 6e-4),
        ] {
            let preset = dispersion_preset(name).unwrap_or_else(|| panic!("{name}"));
            let n = preset.sellmeier.ior_at(FRAUNHOFER_D_NM);
            assert!((n - n_d).abs() < tolerance, "{name}: {n}");
            // Normal dispersion: the index falls with wavelength over the visible range.
            assert!(preset.sellmeier.ior_at(400.0) > preset.sellmeier.ior_at(700.0));
        }
        assert!(dispersion_preset("unobtainium").is_none());
    }

    #[test]
    fn an_abbe_number_gives_a_law_with_that_abbe_number() {
        let law = Dispersion::from_abbe(1.5168, 64.17);
        assert!((law.ior_at(1.0, FRAUNHOFER_D_NM) - 1.5168).abs() < 1e-6);
        assert!((law.abbe_number(1.0) - 64.17).abs() < 1e-2);
        assert!(law.varies());
    }

    #[test]
    fn the_povray_ratio_is_the_index_ratio_across_its_band() {
        let law = Dispersion::PovRayRatio(1.035);
        let ratio = law.ior_at(1.65, 380.0) / law.ior_at(1.65, 730.0);
        assert!((ratio - 1.035).abs() < 1e-6);
        assert!((law.ior_at(1.65, 555.0) - 1.65).abs() < 1e-6);
        assert!((law.povray_ratio(1.65) - 1.035).abs() < 1e-6);
        assert_eq!(law.reference_ior(1.65), 1.65);
        assert!(!Dispersion::PovRayRatio(1.0).varies());
    }
}
