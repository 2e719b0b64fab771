//! The `prism` command line: `render`, `info`, `tonemap`, `trace`, `compare`, `export` and `sweep`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};

use prism::accel::Traversal;
use prism::compare::report::significant;
use prism::compare::{CompareOptions, compare, heatmap, json_report, text_report};
use prism::film::aov_selection::{Aov, AovSelection};
use prism::integrators::{Integrator, RayCounts};
use prism::output::exr_read::read_rgba;
use prism::output::exr_write::{ExrMetadata, Precision, write_exr};
use prism::plan::{Plan, integrator_name, plan_json, plan_summary_json};
use prism::radiance::WavelengthCount;
use prism::radiance::color_space::ColorSpace;
use prism::radiance_mode::RadianceMode;
use prism::reconstruction_filter::ReconstructionFilter;
use prism::render::RenderOptions;
use prism::scene::{SceneDescription, build::build, load_description};
use prism::stats::{PhaseTimes, RenderReport, stats_json, stats_text};
use prism::tonemap::png_write::write_png;
use prism::tonemap::{BitDepth, LdrImage, Operator, TonemapOptions, tonemap};

/// prism: an HDR ray tracer that renders linear radiance to OpenEXR, with a separate tonemapping stage.
#[derive(Parser)]
#[command(name = "prism", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to a linear OpenEXR file.
    Render(RenderArgs),
    /// Tonemap an OpenEXR file to PNG.
    Tonemap(TonemapArgs),
    /// Print the ray tree of one camera ray.
    Trace(TraceArgs),
    /// Compare an OpenEXR image with a reference: relMAE, RMSE, relMSE, channel ratios, largest error.
    #[command(after_help = COMPARE_HELP)]
    Compare(CompareArgs),
    /// Write a scene in another scene format (POV-Ray SDL).
    Export(ExportArgs),
    /// Print the effects a scene calls for and the render plan chosen for it, with reasons.
    Info(InfoArgs),
    /// Render a ladder of one setting, measure each render's error against a reference and its time, and
    /// write DIR/sweep.csv, DIR/sweep.md and DIR/sweep.png (error against time, log–log, Pareto front).
    Sweep(SweepArgs),
}

#[derive(Args)]
struct SweepArgs {
    /// Scene file (.toml, .pov or .xml).
    scene: PathBuf,
    /// The setting varied: spp, max-depth, cutoff or wavelengths (hero wavelengths per sample; renders in
    /// spectral radiance).
    #[arg(long, value_name = "SETTING")]
    vary: String,
    /// The ladder of values, comma-separated (e.g. 1,4,16,64).
    #[arg(long, value_name = "A,B,C", allow_negative_numbers = true)]
    values: String,
    /// Reference image (any RGB(A) OpenEXR of the render's size, e.g. from reference/).
    #[arg(
        long,
        value_name = "EXR",
        required_unless_present = "converged",
        conflicts_with = "converged"
    )]
    reference: Option<PathBuf>,
    /// Use prism's own render at SPP samples per pixel (another seed; cutoff 0 for a cutoff ladder, the
    /// ladder's largest depth for a max-depth ladder) as the reference.
    #[arg(long, value_name = "SPP")]
    converged: Option<u32>,
    /// Directory for sweep.csv, sweep.md and sweep.png (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[command(flatten)]
    overrides: Overrides,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Renders per point; each point keeps its shortest wall and CPU times.
    #[arg(long, default_value_t = 1)]
    repeats: u32,
    /// Also count each point's rays (one extra, untimed render per point).
    #[arg(long)]
    count_rays: bool,
    /// Spectral transport on or off (default: the scene decides, as for render).
    #[arg(long, value_enum, value_name = "on|off")]
    spectral: Option<Switch>,
    /// No progress lines.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Args)]
struct InfoArgs {
    /// Scene file (.toml, .pov or .xml).
    scene: PathBuf,
    /// Print the plan as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    overrides: Overrides,
}

/// Reconstruction filters selectable on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum FilterName {
    /// Per-pixel average.
    Box,
    /// Tent of radius 1 pixel.
    Tent,
    /// Truncated Gaussian, σ = 0.5 pixel, radius 2.
    Gaussian,
}

impl FilterName {
    fn filter(self) -> ReconstructionFilter {
        match self {
            Self::Box => ReconstructionFilter::Box,
            Self::Tent => ReconstructionFilter::TENT,
            Self::Gaussian => ReconstructionFilter::GAUSSIAN,
        }
    }
}

/// Integrators selectable on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum IntegratorName {
    /// The classic ray tree (Whitted; POV-Ray's model).
    Whitted,
    /// Path tracing (Mitsuba's `path`).
    Path,
}

/// Formats `prism export` writes.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum ExportFormat {
    /// POV-Ray 3.7 scene language.
    Pov,
}

#[derive(Args)]
struct ExportArgs {
    /// The scene file (.toml or .pov).
    scene: PathBuf,
    /// The format to write.
    #[arg(long, value_enum)]
    to: ExportFormat,
    /// Output file (written atomically); standard output when absent.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// The metric definitions, shown after `prism compare --help`'s options.
const COMPARE_HELP: &str = "\
Metrics, with t the test and r the reference value of one channel of one pixel, over every compared pixel
and its R, G and B channels:
  relMAE       Σ|t − r| / Σ|r|  (mean|t − r| / mean|r|)
  RMSE         sqrt(mean (t − r)²)
  relMSE       mean (t − r)² / (r² + ε), with ε = 1e-2 (0.01, in linear radiance units squared)
  mean ratio   mean t / mean r, per channel
  max |t − r|  the largest absolute difference, with its pixel and channel
  pixel error  max over R, G, B of |t − r| / (|r| + 0.01); --tolerance counts the pixels above it and
               --heatmap paints it (viridis from 0 to the maximum, magenta where a pixel was left out)
Alpha is ignored. Pixels with a non-finite R, G or B in either image are counted and left out of every
metric. Exit status: 0, or 1 on an error or when relMAE exceeds --max-relmae.";

/// Settings that override the scene file.
#[derive(Args, Clone)]
struct Overrides {
    /// Samples per pixel.
    #[arg(long)]
    spp: Option<u32>,
    /// Image width in pixels.
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels.
    #[arg(long)]
    height: Option<u32>,
    /// Maximum ray-tree depth (surface interactions along a branch).
    #[arg(long)]
    max_depth: Option<u32>,
    /// Sampler seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Pixel reconstruction filter (Mitsuba's definitions: tent radius 1, gaussian σ 0.5).
    #[arg(long, value_enum)]
    filter: Option<FilterName>,
    /// Integrator: the classic ray tree or the path tracer (default: the scene's; .xml scenes path trace).
    #[arg(long, value_enum)]
    integrator: Option<IntegratorName>,
    /// Contribution cutoff (branches with a smaller weight, or largest possible contribution with
    /// --cutoff-rule contribution, are not traced).
    #[arg(long)]
    cutoff: Option<f32>,
    /// What the ray tree compares with --cutoff: the branch weight (POV-Ray's adc_bailout, the default) or
    /// the branch's largest possible contribution (weight × a bound of the radiance it can gather), which
    /// bounds the error each pruned branch makes.
    #[arg(long, value_enum, value_name = "weight|contribution")]
    cutoff_rule: Option<CutoffRuleName>,
    /// Hero wavelengths per camera sample in spectral radiance: 1, 2, 4 (the default) or 8. Only
    /// spectral renders use it.
    #[arg(long, value_name = "N")]
    wavelengths: Option<usize>,
}

/// Cutoff rules selectable on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum CutoffRuleName {
    /// Compare the branch weight (POV-Ray's adc_bailout).
    Weight,
    /// Compare the branch weight times a bound of the radiance it can gather.
    Contribution,
}

#[derive(Args)]
struct RenderArgs {
    /// Scene file (.toml).
    scene: PathBuf,
    /// Output EXR (default: the scene's name with .exr, in the current directory).
    #[arg(short, long)]
    output: Option<PathBuf>,
    #[command(flatten)]
    overrides: Overrides,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Also write a tonemapped PNG preview (the tonemap stage run on the written EXR, default settings).
    #[arg(long)]
    preview: Option<PathBuf>,
    /// Write half-float channels (values beyond ±65504 are clamped and counted).
    #[arg(long)]
    half: bool,
    /// No progress bar or summary.
    #[arg(short, long)]
    quiet: bool,
    /// Test every primitive instead of traversing the BVH (for checking the BVH; slow).
    #[arg(long, hide = true)]
    brute_force: bool,
    /// Print rays per kind, BVH nodes visited and seconds per phase.
    #[arg(long)]
    stats: bool,
    /// Write the --stats counters and times as JSON to FILE (atomically).
    #[arg(long, value_name = "FILE")]
    stats_json: Option<PathBuf>,
    /// Spectral transport (four hero wavelengths per sample, filmed through CIE XYZ) on or off; by default
    /// the render plan decides (spectral only for scenes with dispersion or spectral data: dispersive
    /// glass, measured conductors, blackbody and tabulated emitters).
    #[arg(long, value_enum, value_name = "on|off")]
    spectral: Option<Switch>,
    /// Adaptive sampling: sample each pixel in rounds of 16 until the estimated relative error of its mean
    /// is at most E (e.g. 0.02); --spp becomes the maximum per pixel (default: the larger of the scene's spp
    /// and 1024). Writes a samples.count AOV and the achieved error into the EXR.
    #[arg(long, value_name = "E")]
    target_error: Option<f64>,
    /// Also write N spectral channels (equal bins over 360–830 nm of the mean spectral radiance, named
    /// `S0.<nm>nm` after the OpenEXR spectral layout); renders in spectral radiance.
    #[arg(long, value_name = "N")]
    spectral_channels: Option<u32>,
    /// Primaries of the EXR's colour channels: linear Rec.709 (the film's own), Rec.2020 or ACEScg
    /// (converted at the output; the EXR's `chromaticities` attribute says which).
    #[arg(long, value_name = "rec709|rec2020|acescg", default_value = "rec709", value_parser = parse_color_space)]
    color_space: ColorSpace,
    /// AOV channel groups written beside R G B A: all (the default), none, or a comma-separated list of
    /// albedo, normal, depth, variance (recorded as the prismAovs attribute).
    #[arg(long, value_name = "LIST", default_value = "all", value_parser = AovSelection::parse)]
    aovs: AovSelection,
}

/// A `--color-space` name.
fn parse_color_space(name: &str) -> Result<ColorSpace, String> {
    ColorSpace::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = ColorSpace::ALL.iter().map(|s| s.name()).collect();
        format!(
            "unknown colour space \"{name}\"; expected one of {}",
            names.join(", ")
        )
    })
}

/// The maximum samples per pixel under `--target-error` when `--spp` does not say.
const DEFAULT_ADAPTIVE_MAXIMUM_SPP: u32 = 1024;

/// An on/off command-line value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Switch {
    /// Forced on.
    On,
    /// Forced off.
    Off,
}

#[derive(Clone, Copy, ValueEnum)]
enum OperatorName {
    Clamp,
    Reinhard,
    Aces,
    Agx,
    Neutral,
}

#[derive(Clone, Copy, ValueEnum)]
enum BitDepthName {
    #[value(name = "8")]
    Eight,
    #[value(name = "16")]
    Sixteen,
}

#[derive(Args)]
struct TonemapArgs {
    /// Input OpenEXR (any RGB(A) file, half or float, any compression).
    input: PathBuf,
    /// Output PNG.
    #[arg(short, long)]
    output: PathBuf,
    /// Tonemapping operator.
    #[arg(long, value_enum, default_value = "agx")]
    operator: OperatorName,
    /// Exposure in stops (EV), applied as 2^EV (on top of auto exposure).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Choose the exposure from the image's log-average luminance.
    #[arg(long)]
    auto_exposure: bool,
    /// Luminance mapped to white by `reinhard` (default: the image's maximum).
    #[arg(long)]
    white_point: Option<f32>,
    /// Bits per channel.
    #[arg(long, value_enum, default_value = "8")]
    bit_depth: BitDepthName,
    /// Disable the triangular dither of 8-bit output.
    #[arg(long)]
    no_dither: bool,
    /// Write the EXR's alpha (coverage) into the PNG, with colour un-premultiplied.
    #[arg(long)]
    alpha: bool,
}

#[derive(Args)]
struct TraceArgs {
    /// Scene file (.toml).
    scene: PathBuf,
    /// Pixel as X,Y (0,0 is the top-left).
    #[arg(long, value_parser = parse_pixel)]
    pixel: (u32, u32),
    /// Which of the pixel's samples (0-based).
    #[arg(long, default_value_t = 0)]
    sample: u32,
    /// Trace in spectral radiance (on) or RGB (off); by default as `prism render` would (the plan).
    #[arg(long, value_enum, value_name = "on|off")]
    spectral: Option<Switch>,
    #[command(flatten)]
    overrides: Overrides,
}

#[derive(Args)]
struct CompareArgs {
    /// The image under test (any RGB(A) OpenEXR: half or float, any compression).
    test: PathBuf,
    /// The reference image (the same size).
    reference: PathBuf,
    /// Box-filter both images over K×K blocks first (partial edge blocks average the pixels they have).
    #[arg(long, value_name = "K", default_value_t = 1)]
    downsample: usize,
    /// Pixel-error threshold for the reported fraction of pixels over it.
    #[arg(long, value_name = "T", default_value_t = prism::compare::DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// Exit with status 1 when relMAE exceeds X.
    #[arg(long, value_name = "X")]
    max_relmae: Option<f64>,
    /// Write a false-colour PNG of the per-pixel error.
    #[arg(long, value_name = "PNG")]
    heatmap: Option<PathBuf>,
    /// The pixel error at the top of the heatmap's scale (default: the largest pixel error).
    #[arg(long, value_name = "E", requires = "heatmap")]
    heatmap_max: Option<f32>,
    /// Print the metrics as JSON instead of text.
    #[arg(long)]
    json: bool,
}

fn parse_pixel(text: &str) -> std::result::Result<(u32, u32), String> {
    let (x, y) = text
        .split_once(',')
        .ok_or_else(|| format!("expected X,Y, found '{text}'"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected a pixel coordinate, found '{s}'"))
    };
    Ok((parse(x)?, parse(y)?))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => run_render(args),
        Command::Tonemap(args) => run_tonemap(&args).map(|()| ExitCode::SUCCESS),
        Command::Trace(args) => run_trace(&args).map(|()| ExitCode::SUCCESS),
        Command::Compare(args) => run_compare(&args),
        Command::Export(args) => run_export(&args).map(|()| ExitCode::SUCCESS),
        Command::Info(args) => run_info(&args).map(|()| ExitCode::SUCCESS),
        Command::Sweep(args) => run_sweep(&args).map(|()| ExitCode::SUCCESS),
    };
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {}", describe(&error));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes on one line, each cause only where the text before does not already say it
/// (library errors quote their cause, and `exr`'s errors quote theirs).
fn describe(error: &anyhow::Error) -> String {
    let mut message = error.to_string();
    for cause in error.chain().skip(1) {
        let text = cause.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
    }
    message
}

fn load_scene(path: &Path, overrides: &Overrides) -> Result<SceneDescription> {
    let mut description = load_description(path)?;
    for warning in &description.warnings {
        eprintln!("warning: {warning}");
    }
    let settings = &mut description.settings;
    let check = |value: Option<u32>, name: &str| -> Result<()> {
        if value == Some(0) {
            bail!("--{name} must be at least 1");
        }
        Ok(())
    };
    check(overrides.spp, "spp")?;
    check(overrides.width, "width")?;
    check(overrides.height, "height")?;
    check(overrides.max_depth, "max-depth")?;
    if let Some(depth) = overrides.max_depth
        && depth > prism::scene::description::MAX_DEPTH_LIMIT
    {
        bail!(
            "--max-depth must be at most {} (the ray tree recurses once per level), found {depth}",
            prism::scene::description::MAX_DEPTH_LIMIT
        );
    }
    if let Some(cutoff) = overrides.cutoff {
        if !(cutoff >= 0.0 && cutoff.is_finite()) {
            bail!("--cutoff must be a finite number ≥ 0, found {cutoff}");
        }
        settings.cutoff = cutoff;
    }
    if let Some(rule) = overrides.cutoff_rule {
        settings.cutoff_rule = match rule {
            CutoffRuleName::Weight => prism::scene::description::CutoffRule::Weight,
            CutoffRuleName::Contribution => prism::scene::description::CutoffRule::Contribution,
        };
    }
    if let Some(count) = overrides.wavelengths {
        settings.wavelength_count = WavelengthCount::from_count(count).with_context(|| {
            format!(
                "--wavelengths must be one of {} (the counts prism's spectral transport is compiled for), found {count}",
                WavelengthCount::list()
            )
        })?;
    }
    settings.samples_per_pixel = overrides.spp.unwrap_or(settings.samples_per_pixel);
    settings.width = overrides.width.unwrap_or(settings.width);
    settings.height = overrides.height.unwrap_or(settings.height);
    settings.max_depth = overrides.max_depth.unwrap_or(settings.max_depth);
    settings.seed = overrides.seed.unwrap_or(settings.seed);
    if let Some(filter) = overrides.filter {
        settings.filter = filter.filter();
    }
    if let Some(integrator) = overrides.integrator {
        settings.integrator = match integrator {
            IntegratorName::Whitted => prism::scene::description::IntegratorKind::RayTree,
            IntegratorName::Path => prism::scene::description::IntegratorKind::Path,
        };
        settings.integrator_choice = prism::scene::description::IntegratorChoice::CommandLine;
    }
    if settings.integrator == prism::scene::description::IntegratorKind::Path
        && description
            .materials
            .iter()
            .any(|(_, m)| matches!(m, prism::materials::Material::Classic(_)))
    {
        eprintln!(
            "warning: the path tracer does not render classic (POV-Ray) materials: they absorb all light; use --integrator whitted"
        );
    }
    if let Some(problem) =
        prism::scene::RenderSettings::resolution_problem(settings.width, settings.height)
    {
        bail!("{}: {problem}", path.display());
    }
    Ok(description)
}

/// Installs the Ctrl-C handler: the first interrupt sets `cancel`, a second ends the process at once.
fn install_interrupt_handler(cancel: &Arc<AtomicBool>, first_message: &'static str) {
    let cancel = Arc::clone(cancel);
    let result = ctrlc::set_handler(move || {
        if cancel.swap(true, Ordering::SeqCst) {
            prism::output::atomic_file::remove_pending_temporaries();
            std::process::exit(130);
        }
        eprintln!("{first_message}");
    });
    if let Err(error) = result {
        eprintln!("warning: cannot install the interrupt handler: {error}");
    }
}

/// The most render threads `--threads` may ask for: each reserves a stack of at least 8 MiB of address
/// space, and past a few per core they only add start-up time (10 000 threads took over 30 s to start on a
/// tiny image).
const MAX_THREADS: usize = 1024;

/// Refuses a `--threads` of 0 or above [`MAX_THREADS`].
fn check_threads(threads: Option<usize>) -> Result<()> {
    match threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(n) if n > MAX_THREADS => {
            bail!("--threads {n} is more than prism starts (at most {MAX_THREADS})")
        }
        _ => Ok(()),
    }
}

fn run_sweep(args: &SweepArgs) -> Result<()> {
    use prism::sweep::{Parameter, ReferenceSource, SweepOptions};
    let parameter = Parameter::from_name(&args.vary)?;
    let values = parameter.parse_values(&args.values)?;
    check_threads(args.threads)?;
    if args.repeats == 0 {
        bail!("--repeats must be at least 1");
    }
    if args.out.exists() && !args.out.is_dir() {
        bail!("--out {} exists and is not a directory", args.out.display());
    }
    let description = load_scene(&args.scene, &args.overrides)?;
    refuse_wavelengths_in_rgb(args.spectral, &args.overrides)?;
    let reference = match (&args.reference, args.converged) {
        (Some(path), _) => ReferenceSource::Image {
            image: read_rgba(path)?,
            name: path.display().to_string(),
        },
        (None, Some(samples_per_pixel)) => {
            if samples_per_pixel == 0 {
                bail!("--converged must be at least 1");
            }
            ReferenceSource::Converged { samples_per_pixel }
        }
        (None, None) => bail!("give --reference EXR or --converged SPP"),
    };
    let cancel = Arc::new(AtomicBool::new(false));
    install_interrupt_handler(
        &cancel,
        "\ninterrupted: stopping the sweep; nothing will be written (interrupt again to abort)",
    );
    let options = SweepOptions {
        parameter,
        values,
        reference,
        threads: args.threads,
        repeats: args.repeats,
        radiance_mode: args.spectral.map(|s| match s {
            Switch::On => RadianceMode::Spectral,
            Switch::Off => RadianceMode::Rgb,
        }),
        count_rays: args.count_rays,
        cancel: Some(cancel),
    };
    let scene_name = args.scene.display().to_string();
    if !args.quiet {
        let settings = &description.settings;
        eprintln!(
            "sweeping {} of {scene_name} at {}×{} ({} spp, max depth {}, cutoff {} ({} rule) otherwise)",
            parameter.name(),
            settings.width,
            settings.height,
            settings.samples_per_pixel,
            settings.max_depth,
            settings.cutoff,
            settings.cutoff_rule.name()
        );
    }
    let quiet = args.quiet;
    let sweep = prism::sweep::run_sweep(&scene_name, &description, &options, &mut |point| {
        if !quiet {
            eprintln!(
                "  {} {}: {:.3} s wall, {} CPU, relMSE {:.3e}, relMAE {:.3e}",
                parameter.name(),
                point.value,
                point.wall_seconds,
                point
                    .cpu_seconds
                    .map_or_else(|| "–".to_owned(), |s| format!("{s:.3} s")),
                point.error.relative_mean_square_error,
                point.error.relative_mean_absolute_error
            );
        }
    })?;
    prism::sweep::write_sweep(&args.out, &sweep)?;
    if !quiet {
        eprintln!("reference: {}", sweep.reference);
        eprintln!(
            "wrote {}",
            prism::sweep::OUTPUT_FILES
                .iter()
                .map(|name| args.out.join(name).display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// `--wavelengths` with `--spectral off`: an error (RGB radiance carries no wavelengths).
fn refuse_wavelengths_in_rgb(spectral: Option<Switch>, overrides: &Overrides) -> Result<()> {
    if spectral == Some(Switch::Off) && overrides.wavelengths.is_some() {
        bail!(
            "--wavelengths sets the hero wavelengths of spectral radiance: leave out --spectral off"
        );
    }
    Ok(())
}

/// The one check of `--wavelengths` against the radiance chosen (render, trace and sweep): an error with
/// `--spectral off`, a warning when the render plan chose RGB radiance.
fn check_wavelength_flag(
    spectral: Option<Switch>,
    mode: RadianceMode,
    overrides: &Overrides,
) -> Result<()> {
    refuse_wavelengths_in_rgb(spectral, overrides)?;
    let Some(count) = overrides.wavelengths else {
        return Ok(());
    };
    if mode == RadianceMode::Rgb {
        eprintln!(
            "warning: --wavelengths {count} has no effect: the render plan chose RGB radiance (the scene holds no dispersion or spectral data); add --spectral on to render spectrally"
        );
    }
    Ok(())
}

/// Applies `--target-error` to the settings: checks `E`, and makes `--spp` (or the default maximum) the
/// largest sample count of a pixel.
fn apply_target_error(
    settings: &mut prism::scene::RenderSettings,
    target_error: Option<f64>,
    spp: Option<u32>,
) -> Result<()> {
    let Some(target) = target_error else {
        return Ok(());
    };
    if !(target > 0.0 && target.is_finite()) {
        bail!("--target-error must be a finite number > 0, found {target}");
    }
    let maximum =
        spp.unwrap_or_else(|| settings.samples_per_pixel.max(DEFAULT_ADAPTIVE_MAXIMUM_SPP));
    if maximum < prism::adaptive::ROUND_SAMPLES {
        bail!(
            "--spp is the maximum per pixel under --target-error and must be at least {} (one round), found {maximum}",
            prism::adaptive::ROUND_SAMPLES
        );
    }
    settings.samples_per_pixel = maximum;
    settings.target_error = Some(target);
    Ok(())
}

/// Whether `a` and `b` name the same file: their canonical paths where both exist, otherwise their
/// absolute paths compared as written.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => match (std::path::absolute(a), std::path::absolute(b)) {
            (Ok(a), Ok(b)) => a == b,
            _ => a == b,
        },
    }
}

/// Refuses an EXR output whose name ends like an 8- or 16-bit image format: prism would write an EXR
/// under that name (the tonemapped PNG is `--preview`'s).
fn check_exr_output_name(output: &Path) -> Result<()> {
    let extension = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(extension @ ("png" | "jpg" | "jpeg" | "tif" | "tiff")) = extension.as_deref() {
        bail!(
            "-o/--output writes an OpenEXR file, but {} ends in .{extension}: name the EXR with -o and \
             the tonemapped image with --preview (e.g. -o render.exr --preview render.png)",
            output.display()
        );
    }
    Ok(())
}

fn run_render(args: RenderArgs) -> Result<ExitCode> {
    let output = args.output.clone().unwrap_or_else(|| {
        PathBuf::from(
            args.scene
                .file_stem()
                .map_or_else(|| "render".into(), |s| s.to_owned()),
        )
        .with_extension("exr")
    });
    check_exr_output_name(&output)?;
    if let Some(preview) = &args.preview
        && same_file(preview, &output)
    {
        bail!(
            "--preview {} names the output EXR itself: the PNG would replace the render",
            preview.display()
        );
    }
    if same_file(&args.scene, &output) {
        bail!(
            "-o/--output {} names the scene file itself",
            output.display()
        );
    }
    let started = Instant::now();
    let mut description = load_scene(&args.scene, &args.overrides)?;
    apply_target_error(
        &mut description.settings,
        args.target_error,
        args.overrides.spp,
    )?;
    let load_time = started.elapsed();
    let started = Instant::now();
    let traversal = if args.brute_force {
        Traversal::BruteForce
    } else {
        Traversal::Bvh
    };
    let mut scene = build(&description, traversal)?;
    let plan = prism::plan::apply(&mut scene);
    for warning in plan.warnings() {
        eprintln!("warning: {warning}");
    }
    let mut integrator = Integrator::for_scene(&scene);
    // The albedo AOV costs a BSDF evaluation per camera ray: skipped when it is not written.
    integrator.set_first_hit_albedo(args.aovs.contains(Aov::Albedo));
    let build_time = started.elapsed();
    let mode = match (args.spectral, args.spectral_channels) {
        (Some(Switch::Off), Some(_)) => {
            bail!("--spectral-channels needs spectral radiance: leave out --spectral off")
        }
        (_, Some(channels)) => {
            if !(1..=470).contains(&channels) {
                bail!(
                    "--spectral-channels must be between 1 and 470 (bins of at least 1 nm), found {channels}"
                );
            }
            scene.settings.spectral_channels = channels;
            RadianceMode::Spectral
        }
        (Some(Switch::On), None) => RadianceMode::Spectral,
        (Some(Switch::Off), None) => RadianceMode::Rgb,
        (None, None) => RadianceMode::planned(&plan),
    };
    if mode == RadianceMode::Rgb {
        for warning in plan.rgb_warnings() {
            eprintln!("warning: {warning}");
        }
    }
    check_wavelength_flag(args.spectral, mode, &args.overrides)?;
    check_threads(args.threads)?;
    let cancel = Arc::new(AtomicBool::new(false));
    install_interrupt_handler(
        &cancel,
        "\ninterrupted: finishing the tiles in flight and writing what is done (interrupt again to abort)",
    );
    let settings = &scene.settings;
    if !args.quiet {
        let sampling = match settings.target_error {
            None => format!("{} spp", settings.samples_per_pixel),
            Some(target) => format!(
                "target error {target}, {} to {} spp",
                prism::adaptive::ROUND_SAMPLES,
                settings.samples_per_pixel
            ),
        };
        let radiance = match mode {
            RadianceMode::Rgb => "rgb radiance".to_owned(),
            RadianceMode::Spectral => match settings.wavelength_count.count() {
                1 => "spectral radiance (1 wavelength per sample)".to_owned(),
                n => format!("spectral radiance ({n} wavelengths per sample)"),
            },
        };
        let counted = |count: usize, noun: &str| {
            format!("{count} {noun}{}", if count == 1 { "" } else { "s" })
        };
        let search = match scene.aggregate.bounding_spheres() {
            Some(spheres) => counted(spheres.len(), "bounding sphere"),
            None => counted(scene.aggregate.bvh().node_count(), "BVH node"),
        };
        eprintln!(
            "rendering {} at {}×{}, {sampling}, max depth {}, {} ({search}), {radiance}",
            args.scene.display(),
            settings.width,
            settings.height,
            settings.max_depth,
            counted(scene.aggregate.shapes.len(), "primitive"),
        );
    }
    let options = RenderOptions {
        threads: args.threads,
        progress: !args.quiet,
        cancel: Some(Arc::clone(&cancel)),
        aovs: args.aovs,
    };
    let counting = args.stats || args.stats_json.is_some();
    let (result, counts) = if counting {
        mode.render_counted(&scene, &integrator, &options)?
    } else {
        (
            mode.render(&scene, &integrator, &options)?,
            RayCounts::default(),
        )
    };
    let stats = &result.stats;
    let camera = &scene.camera;
    let metadata = ExrMetadata {
        scene_file: args.scene.display().to_string(),
        samples_per_pixel: settings.samples_per_pixel,
        max_depth: settings.max_depth,
        cutoff: settings.cutoff,
        seed: settings.seed,
        filter: settings.filter.name().to_owned(),
        integrator: integrator.name().to_owned(),
        radiance_mode: mode.name().to_owned(),
        color_space: args.color_space,
        render_time_seconds: stats.elapsed.as_secs_f64(),
        threads: stats.threads,
        complete: stats.complete(),
        non_finite_samples: stats.non_finite_samples,
        world_to_camera: camera.world_to_camera(),
        world_to_ndc: camera.world_to_ndc(),
        vertical_fov_degrees: 2.0 * camera.tan_half_height.atan().to_degrees(),
        horizontal_fov_degrees: 2.0 * camera.tan_half_width.atan().to_degrees(),
        adaptive: result.adaptive.clone(),
        text_attributes: vec![
            ("prismPlan".to_owned(), plan_summary_json(&plan)),
            ("prismEffects".to_owned(), plan.effect_names().join(",")),
            (
                "prismCutoffRule".to_owned(),
                settings.cutoff_rule.name().to_owned(),
            ),
            (
                "prismWavelengths".to_owned(),
                mode.wavelengths_per_sample(settings.wavelength_count)
                    .to_string(),
            ),
            (
                "prismAlpha".to_owned(),
                if integrator.background_is_opaque(&scene) {
                    "opaque (escaping camera rays show a background)"
                } else {
                    "coverage (premultiplied colour)"
                }
                .to_owned(),
            ),
        ],
        aovs: args.aovs,
    };
    let precision = if args.half {
        Precision::Half
    } else {
        Precision::Float
    };
    let started = Instant::now();
    let report = write_exr(&output, &result.framebuffer, &metadata, precision)?;
    let write_time = started.elapsed();
    if counting {
        let run = RenderReport {
            counts,
            times: PhaseTimes {
                load: load_time,
                build: build_time,
                render: stats.elapsed,
                write: write_time,
            },
            integrator: integrator_name(scene.settings.integrator).to_owned(),
            plan_json: plan_summary_json(&plan),
        };
        if args.stats {
            eprint!("{}", stats_text(&run));
        }
        if let Some(path) = &args.stats_json {
            let text = stats_json(&run);
            prism::output::atomic_file::write_atomically::<std::io::Error>(path, |w| {
                std::io::Write::write_all(w, text.as_bytes())
            })
            .with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    if !args.quiet {
        eprintln!(
            "wrote {} in {:.3} s ({} threads){}",
            output.display(),
            stats.elapsed.as_secs_f64(),
            stats.threads,
            if stats.complete() {
                String::new()
            } else {
                format!(", {} of {} tiles", stats.tiles_completed, stats.tiles_total)
            }
        );
    }
    if let Some(summary) = &result.adaptive
        && !args.quiet
    {
        eprint!("{}", adaptive_report(summary, stats.elapsed.as_secs_f64()));
    }
    if stats.non_finite_samples > 0 {
        eprintln!(
            "warning: {} non-finite samples were zeroed",
            stats.non_finite_samples
        );
    }
    if report.clamped_to_half > 0 {
        eprintln!(
            "warning: {} values exceeded the half-float range and were clamped to ±65504",
            report.clamped_to_half
        );
    }
    if !stats.complete() {
        eprintln!(
            "render interrupted: {} keeps the {} finished tiles (EXR attribute prismComplete = 0)",
            output.display(),
            stats.tiles_completed
        );
        return Ok(ExitCode::from(130));
    }
    if let Some(preview) = &args.preview {
        let image =
            read_rgba(&output).with_context(|| format!("reading back {}", output.display()))?;
        let mapped = tonemap(&image, &TonemapOptions::default());
        write_png(preview, &mapped.image)?;
        if !args.quiet {
            eprintln!("wrote preview {}", preview.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The stderr summary of an adaptive render: achieved error against the target, samples against a uniform
/// render at the maximum, time.
fn adaptive_report(summary: &prism::adaptive::AdaptiveSummary, seconds: f64) -> String {
    let share = summary.samples_taken as f64 / summary.uniform_samples().max(1) as f64;
    let mut text = format!(
        "adaptive: target error {}; achieved per-pixel error mean {}, {}th percentile {}, max {} \
         (predicted relMSE {})\n\
         adaptive: {} samples, {:.1} per pixel, {:.1} % of uniform {} spp ({} samples), in {seconds:.3} s\n",
        significant(summary.target_error),
        significant(summary.mean_error),
        prism::adaptive::REPORTED_PERCENTILE,
        significant(summary.percentile_error),
        significant(summary.maximum_error),
        significant(summary.predicted_relative_mse),
        summary.samples_taken,
        summary.mean_samples_per_pixel(),
        100.0 * share,
        summary.maximum_samples_per_pixel,
        summary.uniform_samples(),
    );
    if summary.pixels_at_maximum_above_target > 0 {
        text.push_str(&format!(
            "adaptive: {} pixels reached {} spp above the target (raise --spp to let them converge)\n",
            summary.pixels_at_maximum_above_target, summary.maximum_samples_per_pixel
        ));
    }
    text
}

fn run_tonemap(args: &TonemapArgs) -> Result<()> {
    if !args.exposure.is_finite() {
        bail!("--exposure must be finite");
    }
    if let Some(white) = args.white_point
        && !(white > 0.0 && white.is_finite())
    {
        bail!("--white-point must be a positive number, found {white}");
    }
    if same_file(&args.input, &args.output) {
        bail!(
            "-o/--output {} names the input EXR itself: the PNG would replace it",
            args.output.display()
        );
    }
    let image = read_rgba(&args.input)?;
    let options = TonemapOptions {
        operator: match args.operator {
            OperatorName::Clamp => Operator::Clamp,
            OperatorName::Reinhard => Operator::Reinhard,
            OperatorName::Aces => Operator::Aces,
            OperatorName::Agx => Operator::Agx,
            OperatorName::Neutral => Operator::Neutral,
        },
        exposure_ev: args.exposure,
        auto_exposure: args.auto_exposure,
        white_point: args.white_point,
        bit_depth: match args.bit_depth {
            BitDepthName::Eight => BitDepth::Eight,
            BitDepthName::Sixteen => BitDepth::Sixteen,
        },
        dither: !args.no_dither,
        keep_alpha: args.alpha,
    };
    let mapped = tonemap(&image, &options);
    if mapped.non_finite_count > 0 {
        eprintln!(
            "warning: {} non-finite input values were replaced by 0",
            mapped.non_finite_count
        );
    }
    write_png(&args.output, &mapped.image)?;
    Ok(())
}

fn run_trace(args: &TraceArgs) -> Result<()> {
    let description = load_scene(&args.scene, &args.overrides)?;
    let mut scene = build(&description, Traversal::Bvh)?;
    let plan = prism::plan::apply(&mut scene);
    let (x, y) = args.pixel;
    if x >= scene.settings.width || y >= scene.settings.height {
        bail!(
            "pixel {x},{y} is outside the {}×{} image",
            scene.settings.width,
            scene.settings.height
        );
    }
    if args.sample >= scene.settings.samples_per_pixel {
        bail!(
            "--sample {} is out of range: the scene takes {} samples per pixel",
            args.sample,
            scene.settings.samples_per_pixel
        );
    }
    let integrator = Integrator::for_scene(&scene);
    let mode = match args.spectral {
        Some(Switch::On) => RadianceMode::Spectral,
        Some(Switch::Off) => RadianceMode::Rgb,
        None => RadianceMode::planned(&plan),
    };
    check_wavelength_flag(args.spectral, mode, &args.overrides)?;
    // The tree recurses once per level: trace on a thread whose stack grows with the depth limit, as the
    // render threads' do.
    let (tree, sample) = std::thread::scope(|scope| {
        std::thread::Builder::new()
            .stack_size(prism::render::render_thread_stack_bytes(
                scene.settings.max_depth,
            ))
            .spawn_scoped(scope, || {
                mode.trace_pixel(&scene, &integrator, (x, y), args.sample)
            })
            .context("cannot start the tracing thread")?
            .join()
            .map_err(|_| anyhow::anyhow!("the tracing thread panicked"))
    })?;
    println!(
        "pixel {x},{y} sample {} of {} (max depth {}, cutoff {}, {} radiance)",
        args.sample,
        scene.settings.samples_per_pixel,
        scene.settings.max_depth,
        scene.settings.cutoff,
        mode.name()
    );
    print!("{}", tree.render_text());
    let r = sample.radiance;
    println!("sample radiance ({:.6}, {:.6}, {:.6})", r.r, r.g, r.b);
    Ok(())
}

fn run_info(args: &InfoArgs) -> Result<()> {
    let description = load_scene(&args.scene, &args.overrides)?;
    let scene = build(&description, Traversal::Bvh)?;
    let plan = Plan::for_scene(&scene);
    if args.json {
        print!("{}", plan_json(&plan));
        return Ok(());
    }
    println!("{}", args.scene.display());
    println!("effects:");
    if plan.effects.is_empty() {
        println!("  (none)");
    }
    for effect in &plan.effects {
        println!("  {}: {}", effect.effect.name(), effect.sources.join("; "));
    }
    println!("plan:");
    println!(
        "  integrator: {} (chosen by the {})",
        integrator_name(plan.integrator),
        prism::plan::choose::choice_name(plan.chosen_by)
    );
    println!("  radiance: {}", plan.radiance.name());
    let rays: Vec<&str> = plan.rays.iter().map(|k| k.name()).collect();
    println!("  rays: {}", rays.join(", "));
    println!("reasons:");
    for reason in &plan.reasons {
        println!("  - {reason}");
    }
    for warning in plan.warnings() {
        println!("warning: {warning}");
    }
    Ok(())
}

fn run_export(args: &ExportArgs) -> Result<()> {
    let description = load_description(&args.scene)?;
    let text = match args.to {
        ExportFormat::Pov => prism::scene::povray::export::to_povray(&description)
            .with_context(|| format!("{}", args.scene.display()))?,
    };
    match &args.output {
        None => print!("{text}"),
        Some(path) => {
            prism::output::atomic_file::write_atomically::<std::io::Error>(path, |w| {
                std::io::Write::write_all(w, text.as_bytes())
            })
            .with_context(|| format!("cannot write {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn run_compare(args: &CompareArgs) -> Result<ExitCode> {
    if args.downsample == 0 {
        bail!("--downsample must be at least 1");
    }
    if !(args.tolerance >= 0.0 && args.tolerance.is_finite()) {
        bail!(
            "--tolerance must be a finite number ≥ 0, found {}",
            args.tolerance
        );
    }
    if let Some(limit) = args.max_relmae
        && !(limit >= 0.0 && limit.is_finite())
    {
        bail!("--max-relmae must be a finite number ≥ 0, found {limit}");
    }
    if let Some(maximum) = args.heatmap_max
        && !(maximum > 0.0 && maximum.is_finite())
    {
        bail!("--heatmap-max must be a positive number, found {maximum}");
    }
    let test = read_rgba(&args.test)?;
    let reference = read_rgba(&args.reference)?;
    let (test_name, reference_name) = (
        args.test.display().to_string(),
        args.reference.display().to_string(),
    );
    let options = CompareOptions {
        downsample: args.downsample,
        tolerance: args.tolerance,
    };
    let comparison = compare(&test, &reference, &options)
        .with_context(|| format!("cannot compare {test_name} with {reference_name}"))?;
    if args.json {
        print!("{}", json_report(&comparison, &test_name, &reference_name));
    } else {
        print!("{}", text_report(&comparison, &test_name, &reference_name));
    }

    if let Some(path) = &args.heatmap {
        let scale = args
            .heatmap_max
            .unwrap_or_else(|| comparison.pixel_errors.maximum());
        let picture = heatmap(&comparison.pixel_errors, scale)?;
        write_png(path, &LdrImage::Rgb8(picture))?;
        let note = format!(
            "wrote heatmap {}: pixel error 0 (dark purple) to {} (yellow) and above, viridis; \
             magenta = left out",
            path.display(),
            significant(f64::from(scale))
        );
        if args.json {
            eprintln!("{note}");
        } else {
            println!("{note}");
        }
    }

    if let Some(limit) = args.max_relmae
        && !(comparison.relative_mean_absolute_error <= limit)
    {
        eprintln!(
            "relMAE {} exceeds --max-relmae {limit}",
            significant(comparison.relative_mean_absolute_error)
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
