//! The film: per-pixel sums of linear radiance and the first-hit AOVs, accumulated in double precision so
//! that large sample counts keep their precision, and resolved to the framebuffer written as EXR.

pub mod aov_selection;

use glam::Vec3;

use self::aov_selection::{Aov, AovSelection};

use crate::radiance::Rgb;

/// What one camera sample contributes to its pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilmSample {
    /// Linear Rec.709 radiance.
    pub radiance: Rgb,
    /// First-hit geometry, `None` when the camera ray escaped.
    pub first_hit: Option<FirstHit>,
}

/// AOVs of the surface a camera ray sees first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstHit {
    /// Base colour of the material (denoiser albedo).
    pub albedo: Rgb,
    /// World-space unit shading normal.
    pub normal: Vec3,
    /// Distance along the camera ray from its origin: the camera, or the near clip plane where the
    /// camera has one (Mitsuba's `si.t`).
    pub depth: f32,
}

/// Running sums of one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSums {
    radiance: [f64; 3],
    radiance_squared: [f64; 3],
    albedo: [f64; 3],
    normal: [f64; 3],
    depth: f64,
    hits: u32,
    samples: u32,
}

impl PixelSums {
    /// Adds one sample; its radiance must already be finite.
    #[inline]
    pub fn add(&mut self, sample: &FilmSample) {
        self.add_parts(sample.radiance, sample.first_hit.as_ref());
    }

    /// [`PixelSums::add`] of a sample given as its parts (the renderer's: it never builds the record);
    /// `radiance` must already be finite.
    #[inline]
    pub fn add_parts(&mut self, radiance: Rgb, first_hit: Option<&FirstHit>) {
        self.samples += 1;
        let r = radiance;
        self.radiance[0] += f64::from(r.r);
        self.radiance[1] += f64::from(r.g);
        self.radiance[2] += f64::from(r.b);
        self.radiance_squared[0] += f64::from(r.r) * f64::from(r.r);
        self.radiance_squared[1] += f64::from(r.g) * f64::from(r.g);
        self.radiance_squared[2] += f64::from(r.b) * f64::from(r.b);
        if let Some(hit) = first_hit {
            self.hits += 1;
            self.albedo[0] += f64::from(hit.albedo.r);
            self.albedo[1] += f64::from(hit.albedo.g);
            self.albedo[2] += f64::from(hit.albedo.b);
            self.normal[0] += f64::from(hit.normal.x);
            self.normal[1] += f64::from(hit.normal.y);
            self.normal[2] += f64::from(hit.normal.z);
            self.depth += f64::from(hit.depth);
        }
    }

    /// Number of samples added.
    #[must_use]
    pub fn sample_count(&self) -> u32 {
        self.samples
    }

    /// Per channel, the mean radiance of the samples added (0 with none).
    #[must_use]
    pub fn mean_radiance(&self) -> [f64; 3] {
        if self.samples == 0 {
            return [0.0; 3];
        }
        let n = f64::from(self.samples);
        self.radiance.map(|sum| sum / n)
    }

    /// Per channel, the unbiased estimate of the variance of the pixel's mean radiance,
    /// `(Σx² − n·x̄²) / (n(n − 1))`; 0 with fewer than two samples.
    #[must_use]
    pub fn variance_of_mean(&self) -> [f64; 3] {
        if self.samples < 2 {
            return [0.0; 3];
        }
        let n = f64::from(self.samples);
        let mut variance = [0.0; 3];
        for (c, v) in variance.iter_mut().enumerate() {
            let mean = self.radiance[c] / n;
            *v = ((self.radiance_squared[c] - n * mean * mean) / (n * (n - 1.0))).max(0.0);
        }
        variance
    }
}

/// The resolved image: one `f32` plane per channel, row-major, top row first. A render resolves only the
/// AOV planes its options select ([`crate::render::RenderOptions::aovs`]); the others hold zeros.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameBuffer {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Mean radiance, red.
    pub red: Vec<f32>,
    /// Mean radiance, green.
    pub green: Vec<f32>,
    /// Mean radiance, blue.
    pub blue: Vec<f32>,
    /// Fraction of samples that hit geometry (coverage).
    pub alpha: Vec<f32>,
    /// Mean first-hit albedo per channel.
    pub albedo: [Vec<f32>; 3],
    /// Mean first-hit normal, renormalised (zero where nothing was hit).
    pub normal: [Vec<f32>; 3],
    /// Mean camera distance over the samples that hit (zero where nothing was hit).
    pub depth: Vec<f32>,
    /// Per channel, the estimated variance of each pixel's mean radiance (from the per-pixel samples; with a
    /// wide reconstruction filter it describes the box-filtered estimate).
    pub variance: [Vec<f32>; 3],
    /// Samples accumulated per pixel (zero for pixels an interrupted render never reached).
    pub sample_counts: Vec<u32>,
    /// Mean spectral radiance in equal wavelength bins (`prism render --spectral-channels N`), if asked for.
    pub spectral: Option<SpectralBins>,
}

/// One row of a [`FrameBuffer`]'s planes, borrowed for writing ([`FrameBuffer::rows_mut`]).
#[derive(Debug)]
pub struct FrameBufferRow<'a> {
    /// Red, green, blue, alpha, albedo (3), normal (3), depth, variance (3), in that order.
    planes: [&'a mut [f32]; 14],
    sample_counts: &'a mut [u32],
}

impl FrameBufferRow<'_> {
    /// Stores the means of `pixel` at column `x` of this row (an empty pixel stays 0, never NaN): the
    /// radiance, alpha and sample count always, and of the AOV planes those `aovs` selects (the others
    /// keep what they hold).
    pub fn resolve_pixel(&mut self, x: usize, pixel: &PixelSums, aovs: AovSelection) {
        let [
            red,
            green,
            blue,
            alpha,
            albedo_r,
            albedo_g,
            albedo_b,
            normal_x,
            normal_y,
            normal_z,
            depth,
            variance_r,
            variance_g,
            variance_b,
        ] = &mut self.planes;
        self.sample_counts[x] = pixel.samples;
        if pixel.samples == 0 {
            return;
        }
        let inverse = 1.0 / f64::from(pixel.samples);
        red[x] = (pixel.radiance[0] * inverse) as f32;
        green[x] = (pixel.radiance[1] * inverse) as f32;
        blue[x] = (pixel.radiance[2] * inverse) as f32;
        alpha[x] = (f64::from(pixel.hits) * inverse) as f32;
        if aovs.contains(Aov::Variance) {
            // Finite samples near f32's largest value have squares beyond it: such a variance is
            // written as the largest finite f32, so no infinity reaches the file.
            let variance = pixel
                .variance_of_mean()
                .map(|v| v.min(f64::from(f32::MAX)) as f32);
            variance_r[x] = variance[0];
            variance_g[x] = variance[1];
            variance_b[x] = variance[2];
        }
        if pixel.hits == 0 {
            return;
        }
        let inverse_hits = 1.0 / f64::from(pixel.hits);
        if aovs.contains(Aov::Albedo) {
            albedo_r[x] = (pixel.albedo[0] * inverse_hits) as f32;
            albedo_g[x] = (pixel.albedo[1] * inverse_hits) as f32;
            albedo_b[x] = (pixel.albedo[2] * inverse_hits) as f32;
        }
        if aovs.contains(Aov::Normal) {
            let n = Vec3::new(
                pixel.normal[0] as f32,
                pixel.normal[1] as f32,
                pixel.normal[2] as f32,
            )
            .normalize_or_zero();
            normal_x[x] = n.x;
            normal_y[x] = n.y;
            normal_z[x] = n.z;
        }
        if aovs.contains(Aov::Depth) {
            depth[x] = (pixel.depth * inverse_hits) as f32;
        }
    }
}

/// Per-pixel mean spectral radiance in `N` equal bins over 360–830 nm, box-filtered over each pixel's own
/// samples (whatever the reconstruction filter of the colour channels). Units: relative spectral radiance
/// per nm, the scale on which white light (1, 1, 1) is D65 of luminance 1.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralBins {
    /// Lower edge of the first bin, nm.
    pub first_nm: f32,
    /// Width of each bin, nm.
    pub width_nm: f32,
    /// `channels[k][pixel]`: bin `k`'s value.
    pub channels: Vec<Vec<f32>>,
}

impl SpectralBins {
    /// Averages the per-pixel bin sums (`bins` per pixel, pixel-major) over each pixel's sample count.
    #[must_use]
    pub fn resolve(bins: usize, sums: &[f64], pixels: &[PixelSums]) -> Self {
        let (first, last) = (
            crate::radiance::spectral::cie::WAVELENGTH_MIN_NM,
            crate::radiance::spectral::cie::WAVELENGTH_MAX_NM,
        );
        let mut channels = vec![vec![0.0f32; pixels.len()]; bins];
        for (i, pixel) in pixels.iter().enumerate() {
            if pixel.samples == 0 {
                continue;
            }
            let inverse = 1.0 / f64::from(pixel.samples);
            for (k, channel) in channels.iter_mut().enumerate() {
                channel[i] = (sums[i * bins + k] * inverse) as f32;
            }
        }
        Self {
            first_nm: first,
            width_nm: (last - first) / bins as f32,
            channels,
        }
    }

    /// The centre of bin `k`, nm.
    #[must_use]
    pub fn centre_nm(&self, k: usize) -> f32 {
        self.first_nm + (k as f32 + 0.5) * self.width_nm
    }
}

impl FrameBuffer {
    /// An image of `width × height` pixels, every plane zero. The planes are zero-initialised allocations,
    /// so their pages are committed where they are first written (by the threads that resolve them).
    #[must_use]
    pub fn zeroed(width: usize, height: usize) -> Self {
        let count = width * height;
        Self {
            width,
            height,
            red: vec![0.0; count],
            green: vec![0.0; count],
            blue: vec![0.0; count],
            alpha: vec![0.0; count],
            albedo: [vec![0.0; count], vec![0.0; count], vec![0.0; count]],
            normal: [vec![0.0; count], vec![0.0; count], vec![0.0; count]],
            depth: vec![0.0; count],
            variance: [vec![0.0; count], vec![0.0; count], vec![0.0; count]],
            sample_counts: vec![0; count],
            spectral: None,
        }
    }

    /// Means of the given pixel sums (`width × height` of them); an empty pixel resolves to 0, never NaN.
    #[must_use]
    pub fn resolve(width: usize, height: usize, sums: &[PixelSums]) -> Self {
        let mut fb = Self::zeroed(width, height);
        if width > 0 {
            for (mut row, row_sums) in fb.rows_mut().into_iter().zip(sums.chunks(width)) {
                for (x, pixel) in row_sums.iter().enumerate() {
                    row.resolve_pixel(x, pixel, AovSelection::ALL);
                }
            }
        }
        fb
    }

    /// Every row of every plane, top row first, each as its own mutable view (so rows can be resolved
    /// in parallel).
    pub fn rows_mut(&mut self) -> Vec<FrameBufferRow<'_>> {
        let width = self.width.max(1);
        let [albedo_r, albedo_g, albedo_b] = &mut self.albedo;
        let [normal_x, normal_y, normal_z] = &mut self.normal;
        let [variance_r, variance_g, variance_b] = &mut self.variance;
        let mut planes = [
            &mut self.red,
            &mut self.green,
            &mut self.blue,
            &mut self.alpha,
            albedo_r,
            albedo_g,
            albedo_b,
            normal_x,
            normal_y,
            normal_z,
            &mut self.depth,
            variance_r,
            variance_g,
            variance_b,
        ]
        .map(|plane| plane.chunks_mut(width));
        let mut counts = self.sample_counts.chunks_mut(width);
        (0..self.height)
            .map(|_| FrameBufferRow {
                planes: std::array::from_fn(|i| planes[i].next().unwrap_or_default()),
                sample_counts: counts.next().unwrap_or_default(),
            })
            .collect()
    }

    /// Replaces the radiance planes by filter-weighted means `Σ w·L / Σ w` (pixels with no weight keep 0).
    pub fn replace_radiance(&mut self, weighted: &[([f64; 3], f64)]) {
        for (i, (sum, weight)) in weighted.iter().enumerate().take(self.red.len()) {
            let value = |c: f64| {
                if *weight > 0.0 {
                    (c / weight) as f32
                } else {
                    0.0
                }
            };
            self.red[i] = value(sum[0]);
            self.green[i] = value(sum[1]);
            self.blue[i] = value(sum[2]);
        }
    }

    /// Mean radiance at `(x, y)`.
    #[must_use]
    pub fn radiance(&self, x: usize, y: usize) -> Rgb {
        let i = y * self.width + x;
        Rgb::new(self.red[i], self.green[i], self.blue[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_pixel_is_zero_and_means_are_exact() {
        let mut sums = vec![PixelSums::default(); 2];
        for _ in 0..4 {
            sums[1].add(&FilmSample {
                radiance: Rgb::new(1.0, 2.0, 3.0),
                first_hit: Some(FirstHit {
                    albedo: Rgb::WHITE,
                    normal: Vec3::Y,
                    depth: 2.0,
                }),
            });
        }
        let fb = FrameBuffer::resolve(2, 1, &sums);
        assert_eq!(fb.radiance(0, 0), Rgb::BLACK);
        assert_eq!(fb.alpha[0], 0.0);
        assert_eq!(fb.radiance(1, 0), Rgb::new(1.0, 2.0, 3.0));
        assert_eq!(fb.normal[1][1], 1.0);
        assert_eq!(fb.depth[1], 2.0);
        assert_eq!(fb.alpha[1], 1.0);
    }

    #[test]
    fn variance_of_the_mean_is_unbiased() {
        let mut pixel = PixelSums::default();
        for value in [1.0f32, 2.0, 3.0, 4.0] {
            pixel.add(&FilmSample {
                radiance: Rgb::new(value, 5.0, 0.0),
                first_hit: None,
            });
        }
        // Sample variance of 1..4 is 5/3; of the mean, 5/12. Constant channels have none.
        let v = pixel.variance_of_mean();
        assert!((v[0] - 5.0 / 12.0).abs() < 1e-12);
        assert_eq!((v[1], v[2]), (0.0, 0.0));
        let fb = FrameBuffer::resolve(1, 1, &[pixel]);
        assert!((fb.variance[0][0] - 5.0 / 12.0).abs() < 1e-7);
    }

    #[test]
    fn variance_beyond_f32_is_written_finite() {
        // Two finite samples whose spread squared overflows f32: the variance plane holds the largest
        // finite value, not infinity.
        let mut pixel = PixelSums::default();
        for value in [0.0f32, 3e38] {
            pixel.add(&FilmSample {
                radiance: Rgb::new(value, 0.0, 0.0),
                first_hit: None,
            });
        }
        assert!(pixel.variance_of_mean()[0] > f64::from(f32::MAX));
        let fb = FrameBuffer::resolve(1, 1, &[pixel]);
        assert_eq!(fb.variance[0][0], f32::MAX);
        assert!(fb.red[0].is_finite());
    }

    #[test]
    fn million_sample_sums_keep_precision() {
        let mut pixel = PixelSums::default();
        let value = 0.1f32;
        for _ in 0..1_000_000 {
            pixel.add(&FilmSample {
                radiance: Rgb::new(value, 1e-8, 1e4),
                first_hit: None,
            });
        }
        let fb = FrameBuffer::resolve(1, 1, &[pixel]);
        assert_eq!(fb.red[0], value);
        assert!((fb.green[0] - 1e-8).abs() < 1e-14);
        assert_eq!(fb.blue[0], 1e4);
    }
}
