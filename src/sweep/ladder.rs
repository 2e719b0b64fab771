//! Rendering the ladder: one render per value of the varied setting, each timed (wall and process CPU
//! time) and measured against the reference, which is an image given by the caller or prism's own
//! converged render.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use super::cpu_time::process_cpu_time;
use super::error::SweepError;
use super::error_metrics::{PointError, linear_image, measure};
use super::parameter::Parameter;
use super::pareto::pareto_front;
use crate::accel::Traversal;
use crate::film::FrameBuffer;
use crate::film::aov_selection::AovSelection;
use crate::integrators::Integrator;
use crate::output::exr_read::LinearImage;
use crate::radiance_mode::RadianceMode;
use crate::render::RenderOptions;
use crate::scene::build::build;
use crate::scene::description::CutoffRule;
use crate::scene::{RenderSettings, SceneDescription};

/// Seed added to the scene's for prism's converged reference of an `spp` ladder, so that its samples are
/// not the ladder's first samples (the same seed would correlate the two and understate the error).
pub const CONVERGED_SEED_OFFSET: u64 = 0x9e37_79b9_7f4a_7c15;

/// What the ladder is measured against.
#[derive(Clone, Debug)]
pub enum ReferenceSource {
    /// An image, such as POV-Ray's or Mitsuba's render in `reference/`.
    Image {
        /// The image.
        image: LinearImage,
        /// Where it came from (shown in the outputs).
        name: String,
    },
    /// prism's own render of the scene at `samples_per_pixel`. For an `spp` ladder with another seed, for a
    /// `wavelengths` ladder with another seed at the ladder's largest count; for a `cutoff` ladder with
    /// cutoff 0 (the untruncated tree) and for a `max-depth` ladder at the ladder's largest depth, both
    /// with the ladder's seed, so that at the ladder's spp the error is the truncation's alone, not
    /// sampling noise.
    Converged {
        /// Samples per pixel of the reference.
        samples_per_pixel: u32,
    },
}

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The setting varied.
    pub parameter: Parameter,
    /// Its values, in ladder order (from [`Parameter::parse_values`]).
    pub values: Vec<f64>,
    /// What the renders are measured against.
    pub reference: ReferenceSource,
    /// Render threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Renders per point; the point keeps the shortest wall and the shortest CPU time (the images are
    /// identical: renders are deterministic).
    pub repeats: u32,
    /// Radiance variant (`None`: the scene's default, as `prism render`; a `wavelengths` ladder always
    /// renders in spectral radiance, and refuses RGB).
    pub radiance_mode: Option<RadianceMode>,
    /// Whether to count the rays of each point (one extra, untimed render per point).
    pub count_rays: bool,
    /// Set to stop the sweep; it then fails with [`SweepError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
}

/// One rendered point of the ladder.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// The varied setting's value.
    pub value: f64,
    /// The settings rendered.
    pub settings: RenderSettings,
    /// The integrator the render plan chose (`ray_tree` or `path`).
    pub integrator: &'static str,
    /// Hero wavelengths each camera sample carried (0 in RGB radiance).
    pub wavelengths_per_sample: usize,
    /// Wall-clock seconds of the pixel loop (shortest of the repeats).
    pub wall_seconds: f64,
    /// Process CPU seconds (user + system, all threads) over the render call (shortest of the repeats);
    /// `None` where the platform cannot tell.
    pub cpu_seconds: Option<f64>,
    /// Rays traced, every kind (when counted).
    pub rays: Option<u64>,
    /// The ray tree's bound of the radiance any ray can return, under the contribution cutoff rule.
    pub radiance_bound: Option<f32>,
    /// The error against the reference.
    pub error: PointError,
}

impl SweepPoint {
    /// The time the Pareto front and the plot use: CPU seconds, else wall seconds.
    #[must_use]
    pub fn seconds(&self) -> f64 {
        self.cpu_seconds.unwrap_or(self.wall_seconds)
    }
}

/// A finished sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The scene's file name, as given.
    pub scene: String,
    /// The setting varied.
    pub parameter: Parameter,
    /// What the renders were measured against, in words.
    pub reference: String,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Render threads.
    pub threads: usize,
    /// Renders per point.
    pub repeats: u32,
    /// The radiance variant (`rgb` or `spectral`).
    pub radiance_mode: &'static str,
    /// The points, in ladder order.
    pub points: Vec<SweepPoint>,
    /// Per point, whether it is on the Pareto front of (seconds, relMSE).
    pub pareto: Vec<bool>,
}

impl Sweep {
    /// Whether the times are CPU times (else wall times).
    #[must_use]
    pub fn times_are_cpu(&self) -> bool {
        self.points.iter().all(|p| p.cpu_seconds.is_some())
    }
}

/// One render of `settings`: the image, wall and CPU seconds, the integrator's name and the mode's.
struct Rendered {
    framebuffer: FrameBuffer,
    wall_seconds: f64,
    cpu_seconds: Option<f64>,
    integrator: &'static str,
    radiance_mode: &'static str,
    wavelengths_per_sample: usize,
    threads: usize,
    rays: Option<u64>,
    radiance_bound: Option<f32>,
}

fn render_settings(
    description: &SceneDescription,
    settings: &RenderSettings,
    options: &SweepOptions,
    repeats: u32,
    count_rays: bool,
) -> Result<Rendered, SweepError> {
    let mut description = description.clone();
    description.settings = settings.clone();
    let mut scene = build(&description, Traversal::Bvh)?;
    let plan = crate::plan::apply(&mut scene);
    let integrator = Integrator::for_scene(&scene);
    let radiance_bound = match &integrator {
        Integrator::RayTree(tree) if tree.cutoff_rule == CutoffRule::Contribution => {
            Some(tree.radiance_bounds.below(tree.max_depth))
        }
        _ => None,
    };
    let mode = match (options.parameter, options.radiance_mode) {
        (Parameter::Wavelengths, Some(RadianceMode::Rgb)) => {
            return Err(SweepError::WavelengthsNeedSpectral);
        }
        (Parameter::Wavelengths, _) => RadianceMode::Spectral,
        (_, Some(mode)) => mode,
        (_, None) => RadianceMode::planned(&plan),
    };
    let render_options = RenderOptions {
        threads: options.threads,
        progress: false,
        cancel: options.cancel.clone(),
        aovs: AovSelection::NONE,
    };
    let mut best: Option<Rendered> = None;
    for _ in 0..repeats.max(1) {
        let cpu_before = process_cpu_time();
        let started = Instant::now();
        let result = mode.render(&scene, &integrator, &render_options)?;
        let wall_seconds = started.elapsed().as_secs_f64();
        let cpu_seconds = match (cpu_before, process_cpu_time()) {
            (Some(before), Some(after)) => Some(after.saturating_sub(before).as_secs_f64()),
            _ => None,
        };
        if !result.stats.complete() {
            return Err(SweepError::Interrupted);
        }
        best = Some(match best {
            None => Rendered {
                framebuffer: result.framebuffer,
                wall_seconds,
                cpu_seconds,
                integrator: integrator.name(),
                radiance_mode: mode.name(),
                wavelengths_per_sample: mode.wavelengths_per_sample(settings.wavelength_count),
                threads: result.stats.threads,
                rays: None,
                radiance_bound,
            },
            Some(mut kept) => {
                kept.wall_seconds = kept.wall_seconds.min(wall_seconds);
                kept.cpu_seconds = match (kept.cpu_seconds, cpu_seconds) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    _ => None,
                };
                kept
            }
        });
    }
    let mut rendered = best.ok_or(SweepError::ZeroCount { what: "--repeats" })?;
    if count_rays {
        let (result, counts) = mode.render_counted(&scene, &integrator, &render_options)?;
        if !result.stats.complete() {
            return Err(SweepError::Interrupted);
        }
        rendered.rays = Some(counts.total());
    }
    Ok(rendered)
}

/// The settings of prism's converged reference for a ladder over `base`.
fn converged_settings(
    base: &RenderSettings,
    options: &SweepOptions,
    samples_per_pixel: u32,
) -> RenderSettings {
    let mut settings = base.clone();
    settings.samples_per_pixel = samples_per_pixel;
    match options.parameter {
        Parameter::Cutoff => settings.cutoff = 0.0,
        Parameter::MaxDepth => {
            let deepest = options.values.iter().copied().fold(0.0, f64::max);
            settings.max_depth = settings.max_depth.max(deepest as u32);
        }
        Parameter::SamplesPerPixel => {
            settings.seed = base.seed.wrapping_add(CONVERGED_SEED_OFFSET);
        }
        Parameter::Wavelengths => {
            let most = options.values.iter().copied().fold(0.0, f64::max);
            settings = Parameter::Wavelengths.apply(&settings, most);
            settings.seed = base.seed.wrapping_add(CONVERGED_SEED_OFFSET);
        }
    }
    settings
}

/// Renders the ladder of `options.values` over the scene `description` (whose settings, overrides applied,
/// are the base every point changes one setting of), measures each render against the reference and
/// marks the Pareto front. `on_point` sees each point as it finishes (for progress output).
///
/// Times cover the render call alone (the pixel loop and film resolve), not loading or building the scene.
///
/// # Errors
///
/// [`SweepError::ZeroCount`] for zero repeats or a zero-spp converged reference,
/// [`SweepError::ReferenceSize`] when a reference image's size is not the render's (checked before
/// anything renders), [`SweepError::Scene`], [`SweepError::Render`], [`SweepError::Interrupted`],
/// [`SweepError::Compare`].
pub fn run_sweep(
    scene_name: &str,
    description: &SceneDescription,
    options: &SweepOptions,
    on_point: &mut dyn FnMut(&SweepPoint),
) -> Result<Sweep, SweepError> {
    if options.repeats == 0 {
        return Err(SweepError::ZeroCount { what: "--repeats" });
    }
    if options.values.is_empty() {
        return Err(SweepError::NoValues {
            parameter: options.parameter.name(),
        });
    }
    let base = &description.settings;
    let (reference, reference_name) = match &options.reference {
        ReferenceSource::Image { image, name } => {
            if (image.width, image.height) != (base.width as usize, base.height as usize) {
                return Err(SweepError::ReferenceSize {
                    name: name.clone(),
                    reference_width: image.width,
                    reference_height: image.height,
                    width: base.width,
                    height: base.height,
                });
            }
            (image.clone(), format!("the image {name}"))
        }
        ReferenceSource::Converged { samples_per_pixel } => {
            if *samples_per_pixel == 0 {
                return Err(SweepError::ZeroCount {
                    what: "--converged",
                });
            }
            let settings = converged_settings(base, options, *samples_per_pixel);
            let rendered = render_settings(description, &settings, options, 1, false)?;
            let wavelengths = match rendered.wavelengths_per_sample {
                0 => String::new(),
                n => format!(", {n} wavelengths per sample"),
            };
            let name = format!(
                "prism's converged render ({} spp, max depth {}, cutoff {}, seed {}, {}, {} radiance{wavelengths})",
                settings.samples_per_pixel,
                settings.max_depth,
                settings.cutoff,
                settings.seed,
                rendered.integrator,
                rendered.radiance_mode
            );
            (linear_image(&rendered.framebuffer), name)
        }
    };
    let mut points = Vec::with_capacity(options.values.len());
    let mut threads = 0;
    let mut radiance_mode = "rgb";
    for &value in &options.values {
        let settings = options.parameter.apply(base, value);
        let rendered = render_settings(
            description,
            &settings,
            options,
            options.repeats,
            options.count_rays,
        )?;
        threads = rendered.threads;
        radiance_mode = rendered.radiance_mode;
        let error = measure(&linear_image(&rendered.framebuffer), &reference)?;
        let point = SweepPoint {
            value,
            settings,
            integrator: rendered.integrator,
            wavelengths_per_sample: rendered.wavelengths_per_sample,
            wall_seconds: rendered.wall_seconds,
            cpu_seconds: rendered.cpu_seconds,
            rays: rendered.rays,
            radiance_bound: rendered.radiance_bound,
            error,
        };
        on_point(&point);
        points.push(point);
    }
    let coordinates: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.seconds(), p.error.relative_mean_square_error))
        .collect();
    Ok(Sweep {
        scene: scene_name.to_owned(),
        parameter: options.parameter,
        reference: reference_name,
        width: base.width,
        height: base.height,
        threads,
        repeats: options.repeats,
        radiance_mode,
        pareto: pareto_front(&coordinates),
        points,
    })
}
