//! White-furnace tests of the path tracer: a sphere inside a uniform white environment of radiance 1.
//!
//! A material that scatters without loss (diffuse of albedo 1, a perfect mirror, smooth glass, a thin pane)
//! leaves the sphere exactly as bright as its surroundings: every pixel's expected value is 1, so every
//! pixel must lie within its own noise of 1 and the image mean within 0.5 %. Materials that lose energy by
//! design (single-scattering microfacet models, plastic's absorbing coating interreflections) must never
//! exceed 1 beyond noise and must keep most of the light. The noise bound of each pixel comes from prism's
//! own variance AOV (the variance of that pixel's mean).

use std::path::Path;

use prism::accel::Traversal;
use prism::integrators::Integrator;
use prism::radiance::{Rgb, SampledSpectrum};
use prism::render::{RenderOptions, render};
use prism::scene::build::build;
use prism::scene::mitsuba;

/// Samples per pixel.
const SAMPLES_PER_PIXEL: u32 = 64;

/// A 24×24 view of a unit sphere with `bsdf` under a constant environment of radiance 1.
fn furnace(bsdf: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="{SAMPLES_PER_PIXEL}"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="24"/><integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere">{bsdf}</shape>
</scene>"#
    )
}

/// Per pixel `(mean, variance of the mean)` of the green channel (the environment is grey, so all three
/// channels agree), and the image mean with its standard deviation (the pixels are independent).
fn render_furnace(bsdf: &str) -> (Vec<(f64, f64)>, f64, f64) {
    let description = mitsuba::parse(&furnace(bsdf), Path::new("white-furnace.xml"))
        .unwrap_or_else(|e| panic!("{bsdf}: {e}"));
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = render::<Rgb>(&scene, &integrator, &options).expect("renders");
    assert_eq!(result.stats.non_finite_samples, 0, "{bsdf}");
    let fb = result.framebuffer;
    let count = fb.width * fb.height;
    let pixels: Vec<(f64, f64)> = (0..count)
        .map(|i| {
            let c = fb.radiance(i % fb.width, i / fb.width);
            for channel in [c.r, c.b] {
                assert!(
                    (f64::from(channel) - f64::from(c.g)).abs() < 1e-4,
                    "{bsdf}: a grey furnace renders grey"
                );
            }
            (f64::from(c.g), f64::from(fb.variance[1][i]))
        })
        .collect();
    let mean = pixels.iter().map(|p| p.0).sum::<f64>() / count as f64;
    let deviation = pixels.iter().map(|p| p.1.max(0.0)).sum::<f64>().sqrt() / count as f64;
    eprintln!("{bsdf}: image mean {mean} ± {deviation}");
    (pixels, mean, deviation)
}

/// Whether `value` is within 5 standard deviations (plus float slack) of `expected`.
fn within_noise(value: f64, variance: f64, expected: f64) -> bool {
    (value - expected).abs() <= 5.0 * variance.max(0.0).sqrt() + 1e-4
}

#[test]
fn lossless_materials_vanish_in_a_white_furnace() {
    for bsdf in [
        r#"<bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf>"#,
        r#"<bsdf type="conductor"/>"#,
        r#"<bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>"#,
        r#"<bsdf type="thindielectric"><float name="int_ior" value="1.5"/></bsdf>"#,
        r#"<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf></bsdf>"#,
    ] {
        let (pixels, mean, deviation) = render_furnace(bsdf);
        for (index, &(value, variance)) in pixels.iter().enumerate() {
            assert!(
                within_noise(value, variance, 1.0),
                "{bsdf}: pixel {index} is {value} (variance of its mean {variance}), expected 1"
            );
        }
        assert!(
            (mean - 1.0).abs() <= 5.0 * deviation + 1e-4 && (mean - 1.0).abs() < 0.005,
            "{bsdf}: image mean {mean} ± {deviation}"
        );
    }
}

#[test]
fn lossy_materials_never_create_energy_in_a_white_furnace() {
    // (BSDF, the least share of the light it must keep.) A perfect rough conductor at α 0.3 keeps, averaged
    // over the sphere's disk (∫ E(μ) 2μ dμ of the single-scattering albedo E, by independent quadrature of
    // D·G1·G1/(4 cos θo) with Smith's separable masking), 0.843 with GGX and 0.959 with Beckmann: GGX's long
    // tail loses more; the light that would scatter again between microfacets is lost by design.
    for (bsdf, least) in [
        (
            r#"<bsdf type="roughconductor"><string name="material" value="none"/><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>"#,
            0.8,
        ),
        (
            r#"<bsdf type="roughconductor"><string name="material" value="none"/><string name="distribution" value="beckmann"/><float name="alpha" value="0.3"/></bsdf>"#,
            0.9,
        ),
        (
            r#"<bsdf type="roughdielectric"><float name="alpha" value="0.2"/></bsdf>"#,
            0.85,
        ),
        (
            r#"<bsdf type="plastic"><rgb name="diffuse_reflectance" value="1"/></bsdf>"#,
            0.7,
        ),
        (
            r#"<bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="1"/><float name="alpha" value="0.2"/></bsdf>"#,
            0.7,
        ),
    ] {
        let (pixels, mean, deviation) = render_furnace(bsdf);
        for (index, &(value, variance)) in pixels.iter().enumerate() {
            assert!(
                value <= 1.0 + 5.0 * variance.max(0.0).sqrt() + 1e-4,
                "{bsdf}: pixel {index} is {value} (variance of its mean {variance}), more than the furnace's 1"
            );
        }
        let sphere_mean = {
            let lit: Vec<f64> = pixels.iter().map(|p| p.0).filter(|&v| v < 0.9999).collect();
            lit.iter().sum::<f64>() / lit.len().max(1) as f64
        };
        assert!(
            mean <= 1.0 + 5.0 * deviation + 1e-4,
            "{bsdf}: image mean {mean} ± {deviation}"
        );
        assert!(
            sphere_mean >= least,
            "{bsdf}: the sphere keeps only {sphere_mean} of the light (at least {least} expected)"
        );
    }
}

/// A render of TOML scene text with `integrator` at `samples_per_pixel`, in RGB or spectral mode: the
/// image mean per channel.
fn toml_mean(text: &str, integrator: &str, samples_per_pixel: u32, spectral: bool) -> [f64; 3] {
    let text = text.replace("INTEGRATOR", integrator);
    let mut description =
        prism::scene::toml_format::parse(&text, Path::new("absorbing-furnace.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    description.settings.samples_per_pixel = samples_per_pixel;
    let scene = build(&description, Traversal::Bvh).expect("builds");
    let integrator = Integrator::for_scene(&scene);
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let fb = if spectral {
        render::<SampledSpectrum>(&scene, &integrator, &options)
    } else {
        render::<Rgb>(&scene, &integrator, &options)
    }
    .expect("renders")
    .framebuffer;
    let count = (fb.width * fb.height) as f64;
    let mut mean = [0.0; 3];
    for y in 0..fb.height {
        for x in 0..fb.width {
            let c = fb.radiance(x, y);
            for (total, value) in mean.iter_mut().zip([c.r, c.g, c.b]) {
                *total += f64::from(value) / count;
            }
        }
    }
    mean
}

#[test]
fn absorbing_glass_darkens_the_furnace_alike_in_both_integrators() {
    // Under a constant environment with only a dielectric in view, the ray tree's deterministic
    // reflect/refract split is exact; the path tracer chooses one branch per bounce and must agree in
    // expectation, Beer–Lambert absorption inside the glass included.
    let scene = r#"
        [camera]
        position = [0.0, 0.0, 4.0]
        look_at = [0.0, 0.0, 0.0]
        fov = 32.0
        width = 24
        height = 24

        [render]
        spp = 1
        max_depth = 24
        cutoff = 0.0
        integrator = "INTEGRATOR"

        [environment]
        radiance = [1.0, 1.0, 1.0]

        [material.green_glass.dielectric]
        ior = 1.5
        absorption = [1.2, 0.15, 0.9]

        [[sphere]]
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = "green_glass"
    "#;
    let tree = toml_mean(scene, "whitted", 16, false);
    let path = toml_mean(scene, "path", 256, false);
    for channel in 0..3 {
        assert!(
            (path[channel] - tree[channel]).abs() < 0.01 * tree[channel],
            "channel {channel}: path {path:?} vs ray tree {tree:?}"
        );
    }
    // The absorption shows: red and blue darker than green, all below the clear furnace's 1.
    assert!(
        tree[0] < tree[1] && tree[2] < tree[1] && tree[1] < 1.0,
        "{tree:?}"
    );
    // Spectral transport absorbs too (the coefficient is upsampled, then exponentiated per wavelength; an
    // upsampled negative optical depth once clamped to 0 and left the glass clear, 1.0 in every channel).
    // Exponentiating a smooth spectrum is not exponentiating its RGB projection (measured: 0.491 / 0.803 /
    // 0.567 against RGB's 0.487 / 0.856 / 0.533), so the bar is 10 % and the colour ordering.
    for integrator in ["whitted", "path"] {
        let spectral = toml_mean(scene, integrator, 64, true);
        for channel in 0..3 {
            assert!(
                (spectral[channel] - tree[channel]).abs() < 0.1 * tree[channel]
                    && spectral[0] < spectral[1]
                    && spectral[2] < spectral[1],
                "{integrator} channel {channel}: spectral {spectral:?} vs RGB {tree:?}"
            );
        }
    }
}
