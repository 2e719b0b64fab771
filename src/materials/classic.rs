//! The classic illumination model of the lecture, with POV-Ray 3.7's `finish` and `interior` semantics so
//! that POV-Ray scenes map onto it exactly (read from POV-Ray 3.7.0.10 `source/backend/render/trace.cpp`:
//! `ComputeLightedTexture`, `ComputeDiffuseColour`, `ComputePhongColour`, `ComputeSpecularColour`,
//! `ComputeReflectivity`, `ComputeRefraction`; checked against renders of POV-Ray itself).
//!
//! For a surface with pigment colour `P`, filter `f` and transmit `t`, seen along `D` with normal `N` facing
//! the viewer, the radiance is
//! `P·(ambient·ambient_light + emission)·(1−f−t) + Σ_lights [kd·|N·L|^brilliance·(1−f−t)·P + highlights]·Lc
//!  + reflectivity·C_reflected + (P·f + t)·fade·C_transmitted`,
//! where `Lc` is the light's colour after distance fade and shadow filtering. Highlights are Phong
//! (`phong·(R·L)^phong_size`, `R` the mirrored eye ray) and Blinn (`specular·(H·N)^(1/roughness)`); they are
//! not scaled by the pigment unless `metallic`, and shadowless lights give none. Reflection is added on top
//! of the local colour; transmission has no Fresnel loss unless `conserve_energy`.

use glam::Vec3;

use super::interior::{Interior, InteriorAttenuation};
use super::texture::{SurfaceColor, Texture};
use crate::radiance::Rgb;

/// The `reflection { min max fresnel falloff exponent metallic }` block.
#[derive(Clone, Debug, PartialEq)]
pub struct Reflection {
    /// Reflectivity at normal incidence (or at Fresnel 0).
    pub min: Rgb,
    /// Reflectivity at grazing incidence (or at Fresnel 1).
    pub max: Rgb,
    /// Whether the blend between `min` and `max` follows the Fresnel reflectance of the interior's ior.
    pub fresnel: bool,
    /// Exponent of the `(1 − cos θ)` blend when not Fresnel.
    pub falloff: f32,
    /// The reflected colour is raised to `1/exponent`.
    pub exponent: f32,
    /// How much the reflection is tinted by the pigment.
    pub metallic: f32,
}

impl Default for Reflection {
    fn default() -> Self {
        Self {
            min: Rgb::BLACK,
            max: Rgb::BLACK,
            fresnel: false,
            falloff: 1.0,
            exponent: 1.0,
            metallic: 0.0,
        }
    }
}

impl Reflection {
    /// Whether there is any reflection.
    #[must_use]
    pub fn is_reflective(&self) -> bool {
        self.min.max_value() > 0.0 || self.max.max_value() > 0.0
    }
}

/// A classic-model material: POV-Ray's `pigment` + `finish` + `interior`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassicMaterial {
    /// Surface colour with filter and transmit.
    pub pigment: Texture,
    /// Ambient coefficient per channel (multiplied by the pigment and the global ambient light).
    pub ambient: Rgb,
    /// Emitted colour per channel (multiplied by the pigment).
    pub emission: Rgb,
    /// Diffuse coefficient `kd`.
    pub diffuse: f32,
    /// Exponent of the diffuse cosine.
    pub brilliance: f32,
    /// Phong highlight amount.
    pub phong: f32,
    /// Phong exponent.
    pub phong_size: f32,
    /// Blinn highlight amount.
    pub specular: f32,
    /// Blinn roughness; the exponent is `1/roughness`.
    pub roughness: f32,
    /// How much the highlights are tinted by the pigment.
    pub metallic: f32,
    /// Mirror reflection.
    pub reflection: Reflection,
    /// Whether transmitted light is reduced by the reflectivity.
    pub conserve_energy: bool,
    /// The medium inside.
    pub interior: Interior,
}

impl Default for ClassicMaterial {
    /// POV-Ray 3.7's defaults (`Create_Finish`), with a white pigment.
    fn default() -> Self {
        Self {
            pigment: Texture::Solid(SurfaceColor::opaque(Rgb::WHITE)),
            ambient: Rgb::new(0.1, 0.1, 0.1),
            emission: Rgb::BLACK,
            diffuse: 0.6,
            brilliance: 1.0,
            phong: 0.0,
            phong_size: 40.0,
            specular: 0.0,
            roughness: 0.05,
            metallic: 0.0,
            reflection: Reflection::default(),
            conserve_energy: false,
            interior: Interior::default(),
        }
    }
}

/// POV-Ray's greyscale weights (`RED/GREEN/BLUE_INTENSITY` in base/types.h).
#[must_use]
pub fn povray_greyscale(c: Rgb) -> f32 {
    0.297 * c.r + 0.589 * c.g + 0.114 * c.b
}

/// Below this power of two a power is returned as 0 without `powf`: far below half the least subnormal
/// (2⁻¹⁵⁰), so that any `powf` accurate to 0.99 ulp (glibc's is to 0.82) rounds it to 0 as well.
const UNDERFLOW_EXPONENT: f32 = -160.0;

/// `base^exponent` for `base ≥ 0`, as `powf` computes it, but 0 without calling it where
/// [`power_underflows`]: there `powf` returns 0 through its underflow path, which sets `errno` (~2.5 % of
/// scenes/whitted.toml's time, whose Phong exponents of 60–200 make every cosine below 0.6 underflow at
/// 200).
#[inline]
fn power_above_underflow(base: f32, exponent: f32) -> f32 {
    if power_underflows(base, exponent) {
        0.0
    } else {
        base.powf(exponent)
    }
}

/// Whether `base^exponent` surely lies below 2⁻¹⁶⁰ ([`UNDERFLOW_EXPONENT`]), for a positive exponent (never
/// otherwise): `log2(base)` is bounded from above by its bits, `e + (m − 1)/ln 2` for `base = m·2^e` with
/// `m ∈ [1, 2)` (the tangent of `log2 m` at 1, up to the bound's own f32 rounding, a few 10⁻⁶ at most,
/// which the margin from −150 to −160 covers; subnormals and 0, read as `e = −127`, lie below their
/// bound too, and a negative base, whose sign bit lands in `e`, never underflows here), so a non-zero
/// power is never taken for 0.
#[inline]
fn power_underflows(base: f32, exponent: f32) -> bool {
    let bits = base.to_bits();
    let binary_exponent = (bits >> 23) as i32 - 127;
    let mantissa = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let log2_bound = binary_exponent as f32 + (mantissa - 1.0) * std::f32::consts::LOG2_E;
    // Only a positive exponent keeps the bound's direction (POV-Ray files may give any phong_size).
    exponent > 0.0 && exponent * log2_bound < UNDERFLOW_EXPONENT
}

/// POV-Ray's empirical Fresnel-like term for metallic tinting, `x` the angle over π/2.
#[must_use]
fn empirical_fresnel(cos: f32) -> f32 {
    let x = cos.clamp(-1.0, 1.0).acos().abs() / std::f32::consts::FRAC_PI_2;
    (0.014_567_225 / ((x - 1.12) * (x - 1.12)) - 0.011_612_903).clamp(0.0, 1.0)
}

/// The geometry one classic shading evaluation needs.
#[derive(Clone, Copy, Debug)]
pub struct ShadingFrame {
    /// Unit ray direction, away from the eye.
    pub ray_direction: Vec3,
    /// Unit shading normal facing the viewer (`N·D ≤ 0`).
    pub normal: Vec3,
}

/// A light's contribution as `pigment·P + white` (per unit of white light); see
/// [`ClassicMaterial::direct_weights`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectWeights {
    /// Factor on the pigment colour.
    pub pigment: f32,
    /// Factor on white.
    pub white: f32,
}

impl DirectWeights {
    /// The contribution's colour for pigment `pigment`.
    #[must_use]
    pub fn apply(self, pigment: Rgb) -> Rgb {
        pigment * self.pigment + Rgb::new(self.white, self.white, self.white)
    }
}

impl ClassicMaterial {
    /// The interior attenuation POV-Ray's `fade_distance`/`fade_power`/`fade_color` describe: exponential
    /// (Beer–Lambert with coefficient `(1 − fade_color)/fade_distance`) when `fade_power ≥ 1000`.
    #[must_use]
    pub fn fade_attenuation(distance: f32, power: f32, color: Rgb) -> InteriorAttenuation {
        if power >= 1000.0 {
            InteriorAttenuation::Exponential {
                coefficient: color.map(|c| (1.0 - c) / distance).into(),
            }
        } else {
            InteriorAttenuation::Fade {
                distance,
                power,
                color,
            }
        }
    }

    /// Ambient and emission: `P·(ambient·ambient_light + emission)·(1 − f − t)`.
    #[must_use]
    pub fn ambient_and_emission(&self, surface: &SurfaceColor, ambient_light: Rgb) -> Rgb {
        let opacity = 1.0 - surface.filter - surface.transmit;
        surface.rgb * (self.ambient * ambient_light + self.emission) * opacity
    }

    /// One light's contribution: `light` is the light's colour after distance fade and shadow filtering,
    /// `wi` the unit direction to it. `None` when the light is behind the surface (it then contributes
    /// nothing at all). `highlights` is false for shadowless lights.
    #[must_use]
    pub fn direct(
        &self,
        surface: &SurfaceColor,
        frame: &ShadingFrame,
        wi: Vec3,
        light: Rgb,
        highlights: bool,
    ) -> Option<Rgb> {
        let weights = self.direct_weights(surface, frame, wi, highlights)?;
        Some(light * weights.apply(surface.rgb))
    }

    /// [`ClassicMaterial::direct`] for white light as weights of the pigment and of white: every term of
    /// POV-Ray's model is the pigment times a scalar (diffuse, the metallic share of highlights) or white
    /// times one (highlights), so a spectral variant needs the pigment's spectrum once per hit, not once
    /// per light.
    // In line at its calls (`RayTree::shade_classic`, once per light, and `direct`): its weights then stay in registers
    // instead of coming back through memory (scenes/whitted.toml: −1.3 % instructions, −6 % time, portable).
    #[inline(always)]
    #[must_use]
    pub fn direct_weights(
        &self,
        surface: &SurfaceColor,
        frame: &ShadingFrame,
        wi: Vec3,
        highlights: bool,
    ) -> Option<DirectWeights> {
        let cos_light = frame.normal.dot(wi);
        if cos_light < 1e-10 {
            return None;
        }
        let opacity = 1.0 - surface.filter - surface.transmit;
        let mut weights = DirectWeights {
            pigment: 0.0,
            white: 0.0,
        };
        if self.diffuse > 0.0 {
            let intensity = if self.brilliance == 1.0 {
                cos_light
            } else {
                power_above_underflow(cos_light, self.brilliance)
            };
            weights.pigment += intensity * self.diffuse * opacity;
        }
        if !highlights {
            return Some(weights);
        }
        // A highlight is white, or with `metallic` tinted toward the pigment: (P − 1)·m(1 − F) + 1.
        let metallic_share = if self.metallic > 0.0 {
            self.metallic * (1.0 - empirical_fresnel(cos_light))
        } else {
            0.0
        };
        let mut add_highlight = |intensity: f32| {
            weights.pigment += intensity * metallic_share;
            weights.white += intensity * (1.0 - metallic_share);
        };
        if self.phong > 0.0 {
            let mirrored =
                frame.ray_direction - 2.0 * frame.ray_direction.dot(frame.normal) * frame.normal;
            let cos = mirrored.dot(wi);
            // POV-Ray skips tiny cosines for large exponents.
            if cos > 0.0 && (self.phong_size < 60.0 || cos > 0.0008) {
                add_highlight(self.phong * power_above_underflow(cos, self.phong_size));
            }
        }
        if self.specular > 0.0 {
            let half = 0.5 * (wi - frame.ray_direction);
            let length = half.length();
            if length > 0.0 {
                let cos = half.dot(frame.normal) / length;
                if cos > 0.0 {
                    add_highlight(self.specular * power_above_underflow(cos, 1.0 / self.roughness));
                }
            }
        }
        Some(weights)
    }

    /// Reflectivity toward the mirror direction and the scalar weight POV-Ray compares with `adc_bailout`.
    /// `cos_incidence = −D·N ≥ 0`; `relative_ior` is `η_beyond/η_here` (POV-Ray's `ComputeRelativeIOR`).
    #[must_use]
    pub fn reflectivity(
        &self,
        surface: &SurfaceColor,
        cos_incidence: f32,
        relative_ior: f32,
    ) -> (Rgb, f32) {
        let r = &self.reflection;
        let c = cos_incidence.clamp(0.0, 1.0);
        let (mut reflectivity, weight) = if r.fresnel {
            let s = relative_ior * relative_ior + c * c - 1.0;
            let reflectivity = if s > 0.0 {
                // Exact unpolarised Fresnel in Cook–Torrance's g-form.
                let g = s.sqrt();
                let a = (g - c) / (g + c);
                let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
                let f = (0.5 * a * a * (1.0 + b * b)).clamp(0.0, 1.0);
                r.max * f + r.min * (1.0 - f)
            } else {
                r.max
            };
            (reflectivity, reflectivity.max_value())
        } else {
            let fraction = if r.falloff == 1.0 {
                1.0 - c
            } else {
                (1.0 - c).powf(r.falloff)
            };
            (
                r.max * fraction + r.min * (1.0 - fraction),
                r.max.max_value().max(r.min.max_value()),
            )
        };
        if r.metallic > 0.0 {
            let f = empirical_fresnel(c);
            reflectivity *= (surface.rgb - Rgb::WHITE) * (r.metallic * (1.0 - f)) + Rgb::WHITE;
        }
        (reflectivity, weight)
    }

    /// The filter colour transmitted light keeps: `P·f + t`, reduced by `1 − reflectivity` when
    /// `conserve_energy`.
    #[must_use]
    pub fn transmission_filter(&self, surface: &SurfaceColor, reflectivity: Rgb) -> Rgb {
        let filter = surface.transmitted();
        if self.conserve_energy {
            filter * reflectivity.map(|r| (1.0 - r).clamp(0.0, 1.0))
        } else {
            filter
        }
    }
}

impl Rgb {
    /// Largest component (as a plain value, also for non-radiance uses).
    #[inline]
    #[must_use]
    pub fn max_value(self) -> f32 {
        self.r.max(self.g).max(self.b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_head_on() -> ShadingFrame {
        ShadingFrame {
            ray_direction: -Vec3::Z,
            normal: Vec3::Z,
        }
    }

    #[test]
    fn povray_defaults_head_on_light() {
        // POV-Ray renders 0.7 for a white default-finish surface lit head-on by a white light: 0.1 + 0.6.
        let m = ClassicMaterial::default();
        let s = SurfaceColor::opaque(Rgb::WHITE);
        let total = m.ambient_and_emission(&s, Rgb::WHITE)
            + m.direct(&s, &frame_head_on(), Vec3::Z, Rgb::WHITE, true)
                .expect("lit");
        assert!((total.r - 0.7).abs() < 1e-6);
    }

    #[test]
    fn brilliance_phong_and_specular_match_povray() {
        let s = SurfaceColor::opaque(Rgb::WHITE);
        // Brilliance 2 at cos 0.94868: 0.6 · 0.9 = 0.54 (checked against POV-Ray).
        let m = ClassicMaterial {
            ambient: Rgb::BLACK,
            brilliance: 2.0,
            ..ClassicMaterial::default()
        };
        let wi = Vec3::new(0.0, 1.0, 3.0).normalize();
        let c = m
            .direct(&s, &frame_head_on(), wi, Rgb::WHITE, true)
            .expect("lit");
        assert!((c.r - 0.54).abs() < 1e-5, "{c:?}");
        // Blinn, roughness 0.05, L = (0,1,3)/√10 (POV-Ray: 0.77110).
        let m = ClassicMaterial {
            ambient: Rgb::BLACK,
            diffuse: 0.0,
            specular: 1.0,
            ..ClassicMaterial::default()
        };
        let c = m
            .direct(&s, &frame_head_on(), wi, Rgb::WHITE, true)
            .expect("lit");
        assert!((c.r - 0.77110).abs() < 1e-4, "{c:?}");
        // Shadowless lights: no highlight.
        assert_eq!(
            m.direct(&s, &frame_head_on(), wi, Rgb::WHITE, false),
            Some(Rgb::BLACK)
        );
        // Light behind: nothing.
        assert_eq!(m.direct(&s, &frame_head_on(), -wi, Rgb::WHITE, true), None);
    }

    #[test]
    fn reflectivity_blends_and_fresnel() {
        let s = SurfaceColor::opaque(Rgb::WHITE);
        let mut m = ClassicMaterial {
            reflection: Reflection {
                min: Rgb::new(0.1, 0.1, 0.1),
                max: Rgb::new(0.9, 0.9, 0.9),
                falloff: 2.0,
                ..Reflection::default()
            },
            ..ClassicMaterial::default()
        };
        // At 45°: (1 − cos)^2 blend (POV-Ray: 0.16863).
        let (r, w) = m.reflectivity(&s, std::f32::consts::FRAC_1_SQRT_2, 1.0);
        assert!((r.r - 0.16863).abs() < 1e-4, "{r:?}");
        assert_eq!(w, 0.9);
        m.reflection = Reflection {
            min: Rgb::BLACK,
            max: Rgb::WHITE,
            fresnel: true,
            ..Reflection::default()
        };
        let (r, _) = m.reflectivity(&s, 1.0, 1.5);
        assert!((r.r - 0.04).abs() < 1e-6);
        // Leaving glass beyond the critical angle: total reflection.
        let (r, _) = m.reflectivity(&s, 0.5, 1.0 / 1.5);
        assert_eq!(r, Rgb::WHITE);
    }

    #[test]
    fn fade_power_1000_is_exponential() {
        assert!(matches!(
            ClassicMaterial::fade_attenuation(1.0, 1001.0, Rgb::BLACK),
            InteriorAttenuation::Exponential { .. }
        ));
        assert!(matches!(
            ClassicMaterial::fade_attenuation(1.0, 2.0, Rgb::BLACK),
            InteriorAttenuation::Fade { .. }
        ));
    }

    #[test]
    fn powers_skip_powf_only_where_it_returns_zero() {
        // Bases from 0 through subnormals to 1 (every 997th float below 1, so all exponents and many
        // mantissas), exponents from the square root to beyond POV-Ray's largest phong_size.
        let exponents = [0.5f32, 1.0, 2.5, 20.0, 60.0, 120.0, 200.0, 1000.0, 1e4];
        // Negative exponents (a POV-Ray phong_size may be one) and bases above 1 never take the shortcut:
        // 0.99^−400 and 1.99^−113 are far from 0.
        for (base, exponent) in [
            (0.99f32, -400.0f32),
            (1.99, -113.0),
            (0.5, -300.0),
            (3.0, -200.0),
        ] {
            assert!(!power_underflows(base, exponent), "{base}^{exponent}");
            assert_eq!(
                power_above_underflow(base, exponent).to_bits(),
                base.powf(exponent).to_bits()
            );
        }
        let mut skipped = 0;
        for exponent in exponents {
            let mut zeros = 0;
            for bits in (0..0x3f80_0000u32).step_by(997).chain([0x3f80_0000]) {
                let base = f32::from_bits(bits);
                let expected = base.powf(exponent);
                assert_eq!(
                    power_above_underflow(base, exponent).to_bits(),
                    expected.to_bits(),
                    "{base}^{exponent}"
                );
                zeros += usize::from(expected == 0.0);
                skipped += usize::from(power_underflows(base, exponent));
            }
            assert!(zeros > 0 || exponent < 20.0, "{exponent}");
        }
        assert!(skipped > 0);
        // At whitted.toml's glass exponent the shortcut covers most cosines below about 0.57 (powf
        // returns 0 below 0.595; the bound is loosest just below each power of two, so [0.458, 0.5) is
        // left to powf), and not where the power is representable.
        assert!(power_underflows(0.55, 200.0));
        assert!(!power_underflows(0.6, 200.0) && 0.6f32.powf(200.0) > 0.0);
        // A negative base keeps powf's NaN.
        assert!(power_above_underflow(-1e-30, 200.5).is_nan());
    }
}
