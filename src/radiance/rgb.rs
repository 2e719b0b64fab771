//! Linear Rec.709 RGB triples: scene colours, and the RGB radiance variant.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Sub};

use super::{MeasuredSpectrum, Radiance, Spectrum};

/// A linear Rec.709 (sRGB primaries, D65) triple.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgb {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
}

impl Rgb {
    /// Black.
    pub const BLACK: Self = Self {
        r: 0.0,
        g: 0.0,
        b: 0.0,
    };
    /// White (1, 1, 1).
    pub const WHITE: Self = Self {
        r: 1.0,
        g: 1.0,
        b: 1.0,
    };

    /// A triple from its components.
    #[inline]
    #[must_use]
    pub const fn new(r: f32, g: f32, b: f32) -> Self {
        Self { r, g, b }
    }

    /// From an array `[r, g, b]`.
    #[inline]
    #[must_use]
    pub const fn from_array(c: [f32; 3]) -> Self {
        Self {
            r: c[0],
            g: c[1],
            b: c[2],
        }
    }

    /// As an array `[r, g, b]`.
    #[inline]
    #[must_use]
    pub const fn to_array(self) -> [f32; 3] {
        [self.r, self.g, self.b]
    }

    /// Component-wise map.
    #[inline]
    #[must_use]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        Self::new(f(self.r), f(self.g), f(self.b))
    }
}

impl Add for Rgb {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}

impl AddAssign for Rgb {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl Sub for Rgb {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.r - o.r, self.g - o.g, self.b - o.b)
    }
}

impl Mul for Rgb {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}

impl MulAssign for Rgb {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl Mul<f32> for Rgb {
    type Output = Self;
    #[inline]
    fn mul(self, s: f32) -> Self {
        Self::new(self.r * s, self.g * s, self.b * s)
    }
}

impl Mul<Rgb> for f32 {
    type Output = Rgb;
    #[inline]
    fn mul(self, c: Rgb) -> Rgb {
        c * self
    }
}

impl Div<f32> for Rgb {
    type Output = Self;
    #[inline]
    fn div(self, s: f32) -> Self {
        Self::new(self.r / s, self.g / s, self.b / s)
    }
}

impl Radiance for Rgb {
    type Wavelengths = ();
    const SAMPLES_WAVELENGTHS: bool = false;
    const WAVELENGTH_COUNT: usize = 0;

    #[inline]
    fn sample_wavelengths(_u: f32) {}

    #[inline]
    fn from_rgb(rgb: Rgb, _wavelengths: &()) -> Self {
        rgb
    }

    #[inline]
    fn from_rgb_illuminant(rgb: Rgb, _wavelengths: &()) -> Self {
        rgb
    }

    #[inline]
    fn from_emission<'a>(
        rgb: Rgb,
        _measured: impl FnOnce() -> Option<&'a MeasuredSpectrum>,
        _wavelengths: &(),
    ) -> Self {
        rgb
    }

    #[inline]
    fn from_spectrum_pair(
        a: &Spectrum,
        b: &Spectrum,
        f: impl Fn(f32, f32) -> f32,
        _wavelengths: &(),
    ) -> Self {
        let (a, b) = (a.rgb(), b.rgb());
        Self::new(f(a.r, b.r), f(a.g, b.g), f(a.b, b.b))
    }

    #[inline]
    fn from_measured(measured: &MeasuredSpectrum, _wavelengths: &()) -> Self {
        measured.rgb
    }

    #[inline]
    fn map_components(self, f: impl Fn(f32) -> f32) -> Self {
        self.map(f)
    }

    #[inline]
    fn to_rgb(self, _wavelengths: &()) -> Rgb {
        self
    }

    #[inline]
    fn wavelength_nm(_wavelengths: &(), _index: usize) -> Option<f32> {
        None
    }

    #[inline]
    fn single_wavelength(_index: usize, value: f32) -> Self {
        Self::splat(value)
    }

    #[inline]
    fn splat(value: f32) -> Self {
        Self::new(value, value, value)
    }

    #[inline]
    fn max_component(self) -> f32 {
        self.r.max(self.g).max(self.b)
    }

    #[inline]
    fn is_finite(self) -> bool {
        self.r.is_finite() && self.g.is_finite() && self.b.is_finite()
    }

    #[inline]
    fn is_black(self) -> bool {
        self.r == 0.0 && self.g == 0.0 && self.b == 0.0
    }

    #[inline]
    fn exp(self) -> Self {
        self.map(f32::exp)
    }

    #[inline]
    fn powf(self, exponent: f32) -> Self {
        self.map(|c| c.powf(exponent))
    }

    #[inline]
    fn clamp_non_negative(self) -> Self {
        self.map(|c| c.max(0.0))
    }
}
