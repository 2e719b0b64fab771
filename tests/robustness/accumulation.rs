//! Accumulation: the film keeps per-pixel sums in f64 (pbrt-v4's `RGBFilm` pixels do too), so 10⁶ samples
//! of wildly different magnitudes average to the correctly rounded mean, and an empty pixel resolves to 0
//! (never the 0/0 NaN: Mitsuba's test06_empty_film accepts either; prism is stricter).

use glam::Vec3;
use prism::film::{FilmSample, FirstHit, FrameBuffer, PixelSums};
use prism::radiance::Rgb;

use crate::support::render_toml;

#[test]
fn a_million_samples_average_to_the_correctly_rounded_mean() {
    let n = 1_000_000u32;
    // Red alternates 10⁴ and 10⁻⁴; green is a ramp; blue is one outlier of 10⁶ among 10⁻³s.
    let sample = |i: u32| {
        Rgb::new(
            if i.is_multiple_of(2) { 1e4 } else { 1e-4 },
            i as f32 * 1e-6,
            if i == 0 { 1e6 } else { 1e-3 },
        )
    };
    let mut pixel = PixelSums::default();
    let mut exact = [0.0f64; 3];
    let mut naive = [0.0f32; 3];
    for i in 0..n {
        let r = sample(i);
        pixel.add(&FilmSample {
            radiance: r,
            first_hit: None,
        });
        for (c, v) in [r.r, r.g, r.b].into_iter().enumerate() {
            exact[c] += f64::from(v);
            naive[c] += v;
        }
    }
    assert_eq!(pixel.sample_count(), n);
    let fb = FrameBuffer::resolve(1, 1, &[pixel]);
    let mean = |c: usize| (exact[c] / f64::from(n)) as f32;
    assert_eq!(
        [fb.red[0], fb.green[0], fb.blue[0]],
        [mean(0), mean(1), mean(2)]
    );
    // The same sums in f32 would be visibly wrong: the outlier swallows every 10⁻³ that follows it.
    assert!((naive[2] / n as f32 - mean(2)).abs() > 5e-4);
}

#[test]
fn empty_pixels_resolve_to_zero() {
    let mut sums = vec![PixelSums::default(); 3];
    // Pixel 1: samples that all escaped (no first hit); pixel 2: one hit.
    for _ in 0..4 {
        sums[1].add(&FilmSample {
            radiance: Rgb::new(0.5, 0.5, 0.5),
            first_hit: None,
        });
    }
    sums[2].add(&FilmSample {
        radiance: Rgb::WHITE,
        first_hit: Some(FirstHit {
            albedo: Rgb::WHITE,
            normal: Vec3::ZERO,
            depth: 1.0,
        }),
    });
    let fb = FrameBuffer::resolve(3, 1, &sums);
    let channels = |i: usize| {
        [
            fb.red[i],
            fb.green[i],
            fb.blue[i],
            fb.alpha[i],
            fb.albedo[0][i],
            fb.normal[0][i],
            fb.normal[1][i],
            fb.normal[2][i],
            fb.depth[i],
        ]
    };
    assert_eq!(channels(0), [0.0; 9], "a pixel without samples");
    assert_eq!(fb.sample_counts[0], 0);
    assert_eq!(
        &channels(1)[3..],
        &[0.0; 6],
        "AOVs of a pixel whose rays all escaped"
    );
    // A zero normal sum renormalises to zero, not NaN.
    assert_eq!(&channels(2)[5..8], &[0.0; 3]);
    // A rendered scene with nothing in it: black, transparent, zero AOVs.
    let empty =
        render_toml("[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nwidth = 8\nheight = 8\n");
    for plane in [&empty.red, &empty.alpha, &empty.depth, &empty.normal[1]] {
        assert!(plane.iter().all(|&v| v == 0.0));
    }
}
