//! Test: every BSDF against values Mitsuba 3 itself computed (`testdata/mitsuba_values.tsv`, written by
//! `tools/mitsuba-bsdf-values` with Mitsuba 3.9.1 `scalar_rgb`): `eval` and `pdf` on random direction
//! pairs, and `sample` (direction, weight, pdf, η, delta) on random numbers, in both transport modes, for
//! each plugin with non-default parameters; and `bitmap` (every filter and wrap mode) and `checkerboard`
//! lookups at random `uv`, inside and outside the unit square, with their `mean()`. The configurations
//! here spell out the same parameters as the script.

use std::sync::Arc;

use glam::{Affine2, Mat2, Vec2, Vec3};

use super::microfacet::{MicrofacetParameters, MicrofacetType};
use super::texture::{FilterType, RgbImage, WrapMode};
use super::{
    Bsdf, BsdfContext, Conductor, ConductorParameters, Dielectric, DielectricParameters, Diffuse,
    Plastic, PlasticParameters, RoughConductor, RoughConductorParameters, RoughDielectric,
    RoughDielectricParameters, RoughPlastic, RoughPlasticParameters, Texture2d, ThinDielectric,
    ThinDielectricParameters, TransportMode, TwoSided,
};
use crate::radiance::{Radiance, Rgb};

const TABLE: &str = include_str!("testdata/mitsuba_values.tsv");

fn metal() -> ConductorParameters {
    ConductorParameters {
        eta: Rgb::new(0.2, 0.9, 1.1).into(),
        k: Rgb::new(3.9, 2.4, 2.1).into(),
        ..Default::default()
    }
}

fn microfacet(
    distribution: MicrofacetType,
    alpha_u: f32,
    alpha_v: f32,
    visible: bool,
) -> MicrofacetParameters {
    MicrofacetParameters {
        distribution,
        alpha_u,
        alpha_v,
        sample_visible: visible,
    }
}

fn base() -> Texture2d {
    Texture2d::Constant(Rgb::new(0.1, 0.5, 0.9))
}

/// The configurations of `tools/mitsuba-bsdf-values`.
fn config(name: &str) -> Bsdf {
    use MicrofacetType::{Beckmann, Ggx};
    let rough_conductor = |m| {
        Bsdf::RoughConductor(
            RoughConductor::new(RoughConductorParameters {
                conductor: metal(),
                microfacet: m,
            })
            .expect("valid"),
        )
    };
    let rough_dielectric = |m, int_ior, ext_ior| {
        Bsdf::RoughDielectric(
            RoughDielectric::new(RoughDielectricParameters {
                dielectric: DielectricParameters {
                    int_ior,
                    ext_ior,
                    ..Default::default()
                },
                microfacet: m,
            })
            .expect("valid"),
        )
    };
    let rough_plastic = |plastic, m| {
        Bsdf::RoughPlastic(Box::new(
            RoughPlastic::new(RoughPlasticParameters {
                plastic,
                microfacet: m,
            })
            .expect("valid"),
        ))
    };
    let bk7 = super::ior::BK7;
    let air = super::ior::AIR;
    match name {
        "diffuse" => Bsdf::Diffuse(Diffuse::new(Texture2d::Constant(Rgb::new(0.2, 0.5, 0.8)))),
        "conductor" => Bsdf::Conductor(Conductor::new(metal())),
        "roughconductor_beckmann" => rough_conductor(microfacet(Beckmann, 0.1, 0.1, true)),
        "roughconductor_ggx_aniso" => rough_conductor(microfacet(Ggx, 0.3, 0.1, true)),
        "roughconductor_ggx_all" => rough_conductor(microfacet(Ggx, 0.4, 0.4, false)),
        "roughconductor_beckmann_aniso_all" => {
            rough_conductor(microfacet(Beckmann, 0.2, 0.05, false))
        }
        "dielectric" => Bsdf::Dielectric(
            Dielectric::new(DielectricParameters {
                int_ior: 1.5,
                ext_ior: 1.0,
                specular_reflectance: Texture2d::grey(0.3),
                specular_transmittance: Texture2d::grey(0.6),
            })
            .expect("valid"),
        ),
        "dielectric_default" => {
            Bsdf::Dielectric(Dielectric::new(DielectricParameters::default()).expect("valid"))
        }
        "roughdielectric_beckmann" => {
            rough_dielectric(microfacet(Beckmann, 0.3, 0.3, true), 1.5, 1.0)
        }
        "roughdielectric_ggx_aniso" => rough_dielectric(microfacet(Ggx, 0.4, 0.15, true), bk7, air),
        "roughdielectric_ggx_all" => rough_dielectric(microfacet(Ggx, 0.3, 0.3, false), bk7, air),
        "thindielectric" => Bsdf::ThinDielectric(
            ThinDielectric::new(ThinDielectricParameters {
                int_ior: 1.5,
                ext_ior: 1.0,
                ..Default::default()
            })
            .expect("valid"),
        ),
        "plastic" => Bsdf::Plastic(
            Plastic::new(PlasticParameters {
                diffuse_reflectance: base(),
                int_ior: 1.5,
                ext_ior: 1.0,
                ..Default::default()
            })
            .expect("valid"),
        ),
        "plastic_nonlinear" => Bsdf::Plastic(
            Plastic::new(PlasticParameters {
                diffuse_reflectance: base(),
                nonlinear: true,
                ..Default::default()
            })
            .expect("valid"),
        ),
        "roughplastic_beckmann" => rough_plastic(
            PlasticParameters {
                diffuse_reflectance: base(),
                ..Default::default()
            },
            microfacet(Beckmann, 0.2, 0.2, true),
        ),
        "roughplastic_ggx_nonlinear" => rough_plastic(
            PlasticParameters {
                diffuse_reflectance: base(),
                specular_reflectance: Texture2d::grey(0.7),
                nonlinear: true,
                ..Default::default()
            },
            microfacet(Ggx, 0.3, 0.3, true),
        ),
        "roughplastic_ggx_all" => rough_plastic(
            PlasticParameters {
                diffuse_reflectance: base(),
                ..Default::default()
            },
            microfacet(Ggx, 0.3, 0.3, false),
        ),
        "twosided" => Bsdf::TwoSided(Box::new(
            TwoSided::new(
                Bsdf::Diffuse(Diffuse::new(Texture2d::grey(0.3))),
                Some(rough_conductor_default_ggx()),
                false,
            )
            .expect("valid"),
        )),
        other => panic!("unknown configuration {other}"),
    }
}

fn rough_conductor_default_ggx() -> Bsdf {
    Bsdf::RoughConductor(
        RoughConductor::new(RoughConductorParameters {
            microfacet: MicrofacetParameters::isotropic(MicrofacetType::Ggx, 0.2),
            ..Default::default()
        })
        .expect("valid"),
    )
}

/// The script's `to_uv`: `scale(2, 3)·translate(0.1, 0.2)`.
fn to_uv() -> Affine2 {
    Affine2::from_mat2_translation(
        Mat2::from_diagonal(Vec2::new(2.0, 3.0)),
        Vec2::new(0.2, 0.6),
    )
}

/// The textures of `tools/mitsuba-bsdf-values`.
fn texture_config(name: &str) -> Texture2d {
    let (width, height) = (4, 3);
    let pixels = (0..height)
        .flat_map(|y| (0..width).map(move |x| Rgb::new(x as f32 / 4.0, y as f32 / 3.0, 0.25)))
        .collect();
    let image = Arc::new(RgbImage::new(width, height, pixels).expect("valid size"));
    if name == "checkerboard_to_uv" {
        return Texture2d::Checkerboard {
            color0: Rgb::new(0.9, 0.1, 0.1),
            color1: Rgb::new(0.1, 0.2, 0.8),
            to_uv: to_uv(),
        };
    }
    if name == "bitmap_bilinear_repeat_to_uv" {
        return Texture2d::Bitmap {
            image,
            filter: FilterType::Bilinear,
            wrap: WrapMode::Repeat,
            to_uv: to_uv(),
        };
    }
    let parts: Vec<&str> = name.split('_').collect();
    Texture2d::Bitmap {
        image,
        filter: FilterType::from_name(parts[1]).expect("filter"),
        wrap: WrapMode::from_name(parts[2]).expect("wrap mode"),
        to_uv: Affine2::IDENTITY,
    }
}

#[test]
fn textures_reproduce_mitsuba() {
    let mut lookups = 0;
    for line in TABLE
        .lines()
        .filter(|l| l.starts_with("texture") || l.starts_with("mean"))
    {
        let fields: Vec<&str> = line.split('\t').collect();
        let texture = texture_config(fields[1]);
        let v = numbers(&fields[2..]);
        if fields[0] == "mean" {
            assert!(
                close(texture.mean(), v[0], 1e-5, 0.0),
                "{}: mean {}",
                fields[1],
                texture.mean()
            );
            continue;
        }
        lookups += 1;
        let uv = Vec2::new(v[0], v[1]);
        let value = texture.eval(uv);
        assert!(
            close_rgb(value, [v[2], v[3], v[4]], 1e-5, 1e-6),
            "{} at {uv}: {value:?}, Mitsuba {:?}",
            fields[1],
            &v[2..5]
        );
    }
    assert!(lookups >= 100, "{lookups} lookups");
}

fn numbers(fields: &[&str]) -> Vec<f32> {
    fields
        .iter()
        .map(|f| f.parse::<f32>().expect("a number"))
        .collect()
}

/// `|a − b| ≤ relative·max(|a|, |b|) + absolute`.
fn close(a: f32, b: f32, relative: f32, absolute: f32) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs()) + absolute
}

fn close_rgb(a: Rgb, b: [f32; 3], relative: f32, absolute: f32) -> bool {
    close(a.r, b[0], relative, absolute)
        && close(a.g, b[1], relative, absolute)
        && close(a.b, b[2], relative, absolute)
}

#[test]
fn every_bsdf_reproduces_mitsuba() {
    let uv = Vec2::new(0.5, 0.5);
    let mut cache: Vec<(String, Bsdf)> = Vec::new();
    let (mut evals, mut samples) = (0, 0);
    for line in TABLE
        .lines()
        .filter(|l| l.starts_with("eval") || l.starts_with("sample"))
    {
        let fields: Vec<&str> = line.split('\t').collect();
        let (kind, name, mode) = (fields[0], fields[1], fields[2]);
        if !cache.iter().any(|(n, _)| n == name) {
            cache.push((name.to_owned(), config(name)));
        }
        let bsdf = &cache.iter().find(|(n, _)| n == name).expect("cached").1;
        let ctx = BsdfContext::new(match mode {
            "radiance" => TransportMode::Radiance,
            _ => TransportMode::Importance,
        });
        let v = numbers(&fields[3..]);
        let wo = Vec3::new(v[0], v[1], v[2]);
        if kind == "eval" {
            evals += 1;
            let wi = Vec3::new(v[3], v[4], v[5]);
            let (value, pdf) = bsdf.eval_pdf::<Rgb>(&ctx, wo, wi, uv, &());
            assert!(
                close_rgb(value, [v[6], v[7], v[8]], 2e-4, 1e-6),
                "{name} {mode} eval({wo}, {wi}) = {value:?}, Mitsuba {:?}",
                &v[6..9]
            );
            assert!(
                close(pdf, v[9], 2e-4, 1e-6),
                "{name} {mode} pdf({wo}, {wi}) = {pdf}, Mitsuba {}",
                v[9]
            );
        } else {
            samples += 1;
            let (u_lobe, u) = (v[3], Vec2::new(v[4], v[5]));
            let expected_wi = Vec3::new(v[6], v[7], v[8]);
            let (weight, pdf, eta, delta) = ([v[9], v[10], v[11]], v[12], v[13], fields[17] == "1");
            let sample = bsdf.sample::<Rgb>(&ctx, wo, uv, u_lobe, u, &());
            if pdf == 0.0 {
                assert!(
                    sample.is_none_or(|s| s.weight.is_black()),
                    "{name} {mode}: Mitsuba has no sample for {wo}, {u_lobe}, {u}; prism {sample:?}"
                );
                continue;
            }
            let s = sample.unwrap_or_else(|| {
                panic!("{name} {mode}: no sample for {wo}, {u_lobe}, {u}; Mitsuba {expected_wi}")
            });
            assert!(
                (s.wi - expected_wi).length() < 2e-4,
                "{name} {mode}: sampled {} for {wo}, Mitsuba {expected_wi}",
                s.wi
            );
            assert_eq!(s.delta, delta, "{name} {mode}: delta flag");
            assert!(
                close(s.pdf, pdf, 1e-3, 1e-6),
                "{name} {mode}: pdf {} vs {pdf}",
                s.pdf
            );
            assert!(
                close(s.eta, eta, 1e-6, 0.0),
                "{name} {mode}: eta {} vs {eta}",
                s.eta
            );
            // Mitsuba's weight for roughdielectric without visible normals omits D/D_sampling (see
            // dielectric.rs); there prism's weight is eval/pdf instead.
            if name != "roughdielectric_ggx_all" {
                assert!(
                    close_rgb(s.weight, weight, 1e-3, 1e-6),
                    "{name} {mode}: weight {:?} for {wo} → {}, Mitsuba {weight:?}",
                    s.weight,
                    s.wi
                );
            }
        }
    }
    assert!(
        evals > 300 && samples > 300,
        "{evals} evals, {samples} samples"
    );
}
