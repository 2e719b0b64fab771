//! Tabulated spectra: values at a list of wavelengths, linear between them and zero outside them — Mitsuba
//! 3's `irregular` and `regular` spectra (src/spectra/irregular.cpp, regular.cpp), which its spectral
//! variants make of `<spectrum value="400:0.1, 500:0.5, …"/>` lists and of the measured `.spd` files of
//! its named conductors (src/render/ior.h).

use thiserror::Error;

/// Why a table cannot be a spectrum.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TabulatedSpectrumError {
    /// Fewer than two nodes.
    #[error("a tabulated spectrum needs at least two wavelengths, found {0}")]
    TooFewNodes(usize),
    /// The wavelength and value lists differ in length.
    #[error("{wavelengths} wavelengths but {values} values")]
    LengthMismatch {
        /// Number of wavelengths.
        wavelengths: usize,
        /// Number of values.
        values: usize,
    },
    /// A wavelength is not finite and positive, or not larger than the one before it.
    #[error(
        "wavelengths must be finite, positive and increasing, found {previous_nm} nm then {wavelength_nm} nm"
    )]
    NotIncreasing {
        /// The node before.
        previous_nm: f32,
        /// The offending node.
        wavelength_nm: f32,
    },
    /// A value is not finite.
    #[error("spectrum values must be finite, found {0}")]
    NonFiniteValue(f32),
}

/// A piecewise-linear spectrum over increasing wavelengths, zero outside `[first, last]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedSpectrum {
    wavelengths_nm: Box<[f32]>,
    values: Box<[f32]>,
}

impl TabulatedSpectrum {
    /// A spectrum with `values[i]` at `wavelengths_nm[i]`.
    ///
    /// # Errors
    /// Fewer than two nodes, lists of different lengths, wavelengths that are not finite, positive and
    /// strictly increasing, or non-finite values.
    pub fn new(wavelengths_nm: &[f32], values: &[f32]) -> Result<Self, TabulatedSpectrumError> {
        if wavelengths_nm.len() != values.len() {
            return Err(TabulatedSpectrumError::LengthMismatch {
                wavelengths: wavelengths_nm.len(),
                values: values.len(),
            });
        }
        if wavelengths_nm.len() < 2 {
            return Err(TabulatedSpectrumError::TooFewNodes(wavelengths_nm.len()));
        }
        let mut previous_nm = 0.0f32;
        for &wavelength_nm in wavelengths_nm {
            if !(wavelength_nm.is_finite() && wavelength_nm > previous_nm) {
                return Err(TabulatedSpectrumError::NotIncreasing {
                    previous_nm,
                    wavelength_nm,
                });
            }
            previous_nm = wavelength_nm;
        }
        if let Some(&bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(TabulatedSpectrumError::NonFiniteValue(bad));
        }
        Ok(Self {
            wavelengths_nm: wavelengths_nm.into(),
            values: values.into(),
        })
    }

    /// The nodes' wavelengths, nm.
    #[must_use]
    pub fn wavelengths_nm(&self) -> &[f32] {
        &self.wavelengths_nm
    }

    /// The nodes' values.
    #[must_use]
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// The value at `wavelength_nm`: linear between the two nodes around it, zero outside the table (at
    /// the end nodes themselves, their values).
    #[inline]
    #[must_use]
    pub fn evaluate(&self, wavelength_nm: f32) -> f32 {
        let w = &self.wavelengths_nm;
        let last = w.len() - 1;
        if !(wavelength_nm >= w[0] && wavelength_nm <= w[last]) {
            return 0.0;
        }
        // The interval [w[i], w[i + 1]] holding the wavelength (binary search; tables are short).
        let i = w.partition_point(|&x| x <= wavelength_nm).clamp(1, last) - 1;
        let t = (wavelength_nm - w[i]) / (w[i + 1] - w[i]);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_between_nodes_and_is_zero_outside() {
        let s = TabulatedSpectrum::new(&[400.0, 500.0, 700.0], &[1.0, 3.0, 2.0]).expect("valid");
        assert_eq!(s.evaluate(400.0), 1.0);
        assert_eq!(s.evaluate(450.0), 2.0);
        assert_eq!(s.evaluate(500.0), 3.0);
        assert!((s.evaluate(650.0) - 2.25).abs() < 1e-6);
        assert_eq!(s.evaluate(700.0), 2.0);
        assert_eq!(s.evaluate(399.9), 0.0);
        assert_eq!(s.evaluate(700.1), 0.0);
        assert_eq!(s.evaluate(f32::NAN), 0.0);
        // Exact at every node, and between nodes within the segment's values.
        for i in 0..=300 {
            let w = 400.0 + i as f32;
            let v = s.evaluate(w);
            assert!((1.0..=3.0).contains(&v), "{w}: {v}");
        }
    }

    #[test]
    fn rejects_malformed_tables() {
        assert_eq!(
            TabulatedSpectrum::new(&[400.0], &[1.0]),
            Err(TabulatedSpectrumError::TooFewNodes(1))
        );
        assert!(matches!(
            TabulatedSpectrum::new(&[400.0, 500.0], &[1.0]),
            Err(TabulatedSpectrumError::LengthMismatch { .. })
        ));
        assert!(matches!(
            TabulatedSpectrum::new(&[500.0, 400.0], &[1.0, 2.0]),
            Err(TabulatedSpectrumError::NotIncreasing { .. })
        ));
        assert!(matches!(
            TabulatedSpectrum::new(&[400.0, 400.0], &[1.0, 2.0]),
            Err(TabulatedSpectrumError::NotIncreasing { .. })
        ));
        assert!(matches!(
            TabulatedSpectrum::new(&[400.0, 500.0], &[1.0, f32::INFINITY]),
            Err(TabulatedSpectrumError::NonFiniteValue(_))
        ));
    }
}
