//! The render loop: tiles in parallel with rayon, per-sample seeding so the image is bit-identical for any
//! thread count, a progress bar, and cooperative interruption that keeps every finished tile. The only
//! parallel code in prism besides the BVH build. Under a target error ([`crate::adaptive`]) each pixel
//! samples in rounds until its own estimate says stop, which keeps the images independent of threads.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use rayon::prelude::*;
use thiserror::Error;

use glam::{Vec2, Vec3};

use crate::adaptive::{self, AdaptiveSummary, StratifiedSums};
use crate::film::aov_selection::{Aov, AovSelection};
use crate::film::{FilmSample, FirstHit, FrameBuffer, FrameBufferRow, PixelSums, SpectralBins};
use crate::integrators::wavefront::Wavefront;
use crate::integrators::{CountRays, Integrator, NoRecord, RayCounts, Recorder, TraceTree};
use crate::math::Ray;
use crate::math::sampling::{
    PixelPattern, PixelStreams, StratifiedLayout, pixel_pattern, stratified_sample,
};
use crate::radiance::{Radiance, Rgb};
use crate::reconstruction_filter::ReconstructionFilter;
use crate::scene::Scene;

/// Edge length of a square tile, pixels.
pub const TILE_SIZE: u32 = 16;

/// Camera rays generated together, ahead of the samples that trace them.
const CAMERA_RAY_BATCH: usize = 16;

/// How to run a render.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Whether to draw a progress bar (it is drawn only when stderr is a terminal).
    pub progress: bool,
    /// Set to stop the render after the tiles in flight; finished tiles are kept.
    pub cancel: Option<Arc<AtomicBool>>,
    /// The AOV planes to resolve into the framebuffer (all by default); the others stay zero, so a render
    /// that writes only `R G B A` never commits their memory.
    pub aovs: AovSelection,
}

/// Facts about a finished (or interrupted) render.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderStats {
    /// Samples whose radiance was NaN or infinite; they were counted and replaced by 0.
    pub non_finite_samples: u64,
    /// Wall-clock time of the pixel loop.
    pub elapsed: Duration,
    /// Tiles finished.
    pub tiles_completed: usize,
    /// Tiles in the image.
    pub tiles_total: usize,
    /// Threads used.
    pub threads: usize,
}

impl RenderStats {
    /// Whether every tile was rendered.
    #[must_use]
    pub fn complete(&self) -> bool {
        self.tiles_completed == self.tiles_total
    }
}

/// The rendered image and its statistics.
#[derive(Clone, Debug)]
pub struct RenderResult {
    /// Resolved pixels.
    pub framebuffer: FrameBuffer,
    /// Statistics.
    pub stats: RenderStats,
    /// What adaptive sampling achieved, for a render with a target error
    /// ([`crate::scene::RenderSettings::target_error`]).
    pub adaptive: Option<AdaptiveSummary>,
}

/// Errors starting a render.
#[derive(Debug, Error)]
pub enum RenderError {
    /// The thread pool could not be created.
    #[error("cannot start {threads} render threads: {source}")]
    ThreadPool {
        /// Threads requested.
        threads: usize,
        /// Cause.
        source: rayon::ThreadPoolBuildError,
    },
}

#[derive(Clone, Copy)]
struct Tile {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

fn tiles(width: u32, height: u32) -> Vec<Tile> {
    let mut tiles = Vec::new();
    for y0 in (0..height).step_by(TILE_SIZE as usize) {
        for x0 in (0..width).step_by(TILE_SIZE as usize) {
            tiles.push(Tile {
                x0,
                y0,
                x1: (x0 + TILE_SIZE).min(width),
                y1: (y0 + TILE_SIZE).min(height),
            });
        }
    }
    tiles
}

/// One camera sample of pixel `(x, y)`: sample `index` of `count`, deterministic in `(seed, x, y, index)`.
#[inline]
pub fn sample_pixel<R: Radiance, T: Recorder>(
    scene: &Scene,
    integrator: &Integrator,
    x: u32,
    y: u32,
    index: u32,
    count: u32,
    recorder: &mut T,
) -> FilmSample {
    let seed = scene.settings.seed;
    let offset = stratified_sample(index, count, pixel_pattern(seed, x, y));
    let streams = PixelStreams::new(seed, x, y);
    let mut first_hit = None;
    let radiance = sample_pixel_at::<R, T>(
        scene,
        integrator,
        (&streams, index),
        &camera_ray(scene, x, y, offset),
        recorder,
        &mut [],
        &mut first_hit,
    );
    FilmSample {
        radiance,
        first_hit,
    }
}

/// The camera ray of pixel `(x, y)` through `offset` inside the pixel (`[0, 1)²`, from the stratified set
/// its sample belongs to).
#[inline]
fn camera_ray(scene: &Scene, x: u32, y: u32, offset: Vec2) -> Ray {
    scene
        .camera
        .generate_ray(x as f32 + offset.x, y as f32 + offset.y)
}

/// The camera sample `index` of a pixel along its camera ray `ray` ([`camera_ray`]), its random stream
/// seeded by `(seed, x, y, index)` (`streams`, the pixel's); its spectral estimate is added to
/// `spectral_bins` when that is not empty. Returns the radiance; the first-hit AOVs go to `first_hit`
/// (see [`Integrator::sample`]).
#[inline]
fn sample_pixel_at<R: Radiance, T: Recorder>(
    scene: &Scene,
    integrator: &Integrator,
    (streams, index): (&PixelStreams, u32),
    ray: &Ray,
    recorder: &mut T,
    spectral_bins: &mut [f64],
    first_hit: &mut Option<FirstHit>,
) -> Rgb {
    let mut rng = streams.sample(index);
    let u = if R::SAMPLES_WAVELENGTHS {
        rng.next_f32()
    } else {
        0.0
    };
    let wavelengths = R::sample_wavelengths(u);
    let value = integrator.sample::<R, T>(scene, ray, &wavelengths, &mut rng, recorder, first_hit);
    if !spectral_bins.is_empty() && value.is_finite() {
        value.add_to_spectral_bins(&wavelengths, spectral_bins);
    }
    value.to_rgb(&wavelengths)
}

/// Weighted radiance sums of a tile and the border its filter reaches into (filters wider than a pixel).
struct Splats {
    /// First pixel column and row covered (may be negative at the image border; those are dropped).
    x0: i64,
    y0: i64,
    /// Columns and rows covered.
    width: usize,
    height: usize,
    /// `(Σ w·L, Σ w)` per covered pixel.
    sums: Vec<([f64; 3], f64)>,
}

impl Splats {
    fn new(tile: &Tile, radius: f32) -> Self {
        let border = radius.ceil() as i64;
        let (x0, y0) = (i64::from(tile.x0) - border, i64::from(tile.y0) - border);
        let width = (tile.x1 - tile.x0) as usize + 2 * border as usize;
        let height = (tile.y1 - tile.y0) as usize + 2 * border as usize;
        Self {
            x0,
            y0,
            width,
            height,
            sums: vec![([0.0; 3], 0.0); width * height],
        }
    }

    /// Adds a sample at film position `(fx, fy)` to every pixel centre within the filter's radius.
    fn add(
        &mut self,
        filter: &ReconstructionFilter,
        fx: f32,
        fy: f32,
        radiance: Rgb,
        image: (u32, u32),
    ) {
        let r = filter.radius();
        let (first_x, last_x) = ((fx - 0.5 - r).ceil() as i64, (fx - 0.5 + r).floor() as i64);
        let (first_y, last_y) = ((fy - 0.5 - r).ceil() as i64, (fy - 0.5 + r).floor() as i64);
        for py in first_y.max(0)..=last_y.min(i64::from(image.1) - 1) {
            let wy = filter.weight_1d(py as f32 + 0.5 - fy);
            if wy == 0.0 {
                continue;
            }
            for px in first_x.max(0)..=last_x.min(i64::from(image.0) - 1) {
                let w = f64::from(wy * filter.weight_1d(px as f32 + 0.5 - fx));
                if w == 0.0 {
                    continue;
                }
                let (lx, ly) = ((px - self.x0) as usize, (py - self.y0) as usize);
                if lx < self.width && ly < self.height {
                    let entry = &mut self.sums[ly * self.width + lx];
                    entry.0[0] += w * f64::from(radiance.r);
                    entry.0[1] += w * f64::from(radiance.g);
                    entry.0[2] += w * f64::from(radiance.b);
                    entry.1 += w;
                }
            }
        }
    }
}

/// What a render tile's recorder contributes to the render's ray counts: nothing for [`NoRecord`].
trait TileCounts: Recorder + Default + Send + Sync {
    /// Whether it counts rays (the lane executor does not).
    const COUNTS: bool;
    fn add_to(&self, total: &mut RayCounts);
}

impl TileCounts for NoRecord {
    const COUNTS: bool = false;
    #[inline(always)]
    fn add_to(&self, _total: &mut RayCounts) {}
}

impl TileCounts for CountRays {
    const COUNTS: bool = true;
    fn add_to(&self, total: &mut RayCounts) {
        total.add(&self.counts);
    }
}

/// Renders the scene with radiance variant `R`.
pub fn render<R: Radiance>(
    scene: &Scene,
    integrator: &Integrator,
    options: &RenderOptions,
) -> Result<RenderResult, RenderError> {
    render_with::<R, NoRecord>(scene, integrator, options).map(|(result, _)| result)
}

/// [`render`] that also counts the rays of each kind and the BVH nodes tested (`prism render --stats`): each
/// tile keeps plain integers, summed when the tiles merge (tiles never share a counter). The image is the
/// same as [`render`]'s.
pub fn render_counted<R: Radiance>(
    scene: &Scene,
    integrator: &Integrator,
    options: &RenderOptions,
) -> Result<(RenderResult, RayCounts), RenderError> {
    render_with::<R, CountRays>(scene, integrator, options)
}

/// Stack reserved per render thread: the ray tree recurses once per level of depth (a few KiB of frames
/// each), so the stack grows with `max_depth` — 16 KiB per level, at least 8 MiB (four times the 2 MiB
/// threads get by default), 1 GiB at [`crate::scene::description::MAX_DEPTH_LIMIT`], the most a scene may
/// ask for. It is address space: pages are committed as they are touched (unless the system forbids
/// overcommitting memory, where a deep limit can make the threads fail to start, with an error).
#[must_use]
pub fn render_thread_stack_bytes(max_depth: u32) -> usize {
    const PER_LEVEL: usize = 16 << 10;
    (max_depth.min(crate::scene::description::MAX_DEPTH_LIMIT) as usize)
        .saturating_mul(PER_LEVEL)
        .max(8 << 20)
}

fn render_with<R: Radiance, T: TileCounts>(
    scene: &Scene,
    integrator: &Integrator,
    options: &RenderOptions,
) -> Result<(RenderResult, RayCounts), RenderError> {
    let threads = options
        .threads
        .unwrap_or_else(rayon::current_num_threads)
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(render_thread_stack_bytes(scene.settings.max_depth))
        .build()
        .map_err(|source| RenderError::ThreadPool { threads, source })?;
    let (width, height) = (scene.settings.width, scene.settings.height);
    let spp = scene.settings.samples_per_pixel.max(1);
    let tiles = tiles(width, height);
    let progress = if options.progress && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(
            Some(u64::from(width) * u64::from(height)),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% {human_pos}/{human_len} px  {rate}  ETA {eta}",
        ) {
            bar.set_style(style.with_key(
                "rate",
                |state: &ProgressState, out: &mut dyn std::fmt::Write| {
                    let _ = write!(out, "{:.0} px/s", state.per_sec());
                },
            ));
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let non_finite = AtomicU64::new(0);
    let cancelled = || {
        options
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    };
    let start = Instant::now();
    let filter = scene.settings.filter;
    let seed = scene.settings.seed;
    let target_error = scene.settings.target_error;
    let layout = StratifiedLayout::new(spp);
    type TileResult<T> = (
        Vec<PixelSums>,
        Vec<StratifiedSums>,
        Option<Splats>,
        T,
        Vec<f64>,
    );
    let bins = scene.settings.spectral_channels as usize;
    // The whole image's sums are gathered only where something reads them after the render: the adaptive
    // summary and the spectral bins. Otherwise each tile resolves its pixels into the framebuffer as it
    // finishes and its sums die with it, so their memory is reused by the next tile instead of being
    // committed afresh for the whole image (112 bytes a pixel).
    let gather = target_error.is_some() || bins > 0;
    // Small triangle scenes' paths are traced a lane's width at a time where the loop below would trace
    // them one by one to the same image (crate::integrators::wavefront).
    let wavefront = (!T::COUNTS
        && target_error.is_none()
        && bins == 0
        && filter.is_box()
        && Wavefront::renders::<R>())
    .then(|| Wavefront::for_scene(scene, integrator))
    .flatten();
    let mut framebuffer = FrameBuffer::zeroed(width as usize, height as usize);
    // One lock per row of tiles: a tile writes only its own rows' columns, and the threads rarely work
    // on the same row of tiles at once.
    let tile_rows: Vec<Mutex<Vec<FrameBufferRow<'_>>>> = {
        let mut rows = framebuffer.rows_mut().into_iter();
        (0..height.div_ceil(TILE_SIZE))
            .map(|_| Mutex::new(rows.by_ref().take(TILE_SIZE as usize).collect()))
            .collect()
    };
    let rendered: Vec<Option<TileResult<T>>> = pool.install(|| {
        tiles
            .par_iter()
            .map(|tile| {
                if cancelled() {
                    return None;
                }
                let mut sums =
                    Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
                let mut splats = (!filter.is_box()).then(|| Splats::new(tile, filter.radius()));
                let mut tile_non_finite = 0u64;
                // Non-finite samples of the lane executor's tiles.
                let mut non_finite_in_tile = 0u64;
                // Filled only under a target error.
                let mut strata = Vec::new();
                let mut recorder = T::default();
                // Spectral channel sums, `bins` per pixel of the tile (empty unless asked for).
                let tile_pixels = ((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize;
                let mut tile_bins = vec![0.0f64; tile_pixels * bins];
                let mut take_sample =
                    |pixel: &mut PixelSums,
                     slot: usize,
                     (x, y, streams): (u32, u32, &PixelStreams),
                     index: u32,
                     (offset, ray): (Vec2, &Ray)| {
                        let mut first_hit = None;
                        let mut radiance = sample_pixel_at::<R, T>(
                            scene,
                            integrator,
                            (streams, index),
                            ray,
                            &mut recorder,
                            &mut tile_bins[slot * bins..(slot + 1) * bins],
                            &mut first_hit,
                        );
                        if !radiance.is_finite() {
                            tile_non_finite += 1;
                            radiance = Rgb::BLACK;
                        }
                        if let Some(splats) = &mut splats {
                            splats.add(
                                &filter,
                                x as f32 + offset.x,
                                y as f32 + offset.y,
                                radiance,
                                (width, height),
                            );
                        }
                        pixel.add_parts(radiance, first_hit.as_ref());
                        radiance
                    };
                if let Some(wavefront) = &wavefront {
                    let (tile_sums, tile_non_finite) = wavefront.render_tile::<R>(
                        scene,
                        (tile.x0, tile.y0, tile.x1, tile.y1),
                        spp,
                        &layout,
                    );
                    sums = tile_sums;
                    non_finite_in_tile = tile_non_finite;
                }
                // The camera-ray batch of the pixel loop below, set up once per tile.
                let mut batch = [(Vec2::ZERO, Ray::new(Vec3::ZERO, Vec3::Z)); CAMERA_RAY_BATCH];
                // (Rows left empty for the lane executor's tiles.)
                let rows = if wavefront.is_some() {
                    0..0
                } else {
                    tile.y0..tile.y1
                };
                for y in rows {
                    for x in tile.x0..tile.x1 {
                        let mut pixel = PixelSums::default();
                        let slot = sums.len();
                        let pattern = pixel_pattern(seed, x, y);
                        let streams = PixelStreams::new(seed, x, y);
                        let pixel_at = (x, y, &streams);
                        match target_error {
                            None => {
                                let pixel_pattern = PixelPattern::new(pattern);
                                // The camera rays a batch at a time, ahead of the samples that trace
                                // them: each ray's normalisation (a square root and a division) then
                                // overlaps other work instead of delaying its sample's first step.
                                for first in (0..spp).step_by(CAMERA_RAY_BATCH) {
                                    let count = (spp - first).min(CAMERA_RAY_BATCH as u32);
                                    for (k, entry) in (first..first + count).zip(&mut batch) {
                                        let offset = layout.offset(k, &pixel_pattern);
                                        *entry = (offset, camera_ray(scene, x, y, offset));
                                    }
                                    for (k, (offset, ray)) in (first..first + count).zip(&batch) {
                                        take_sample(&mut pixel, slot, pixel_at, k, (*offset, ray));
                                    }
                                }
                            }
                            // Rounds of complete stratified sets until the pixel's own estimate reaches
                            // the target (crate::adaptive): nothing outside this pixel decides.
                            Some(target) => {
                                let mut pixel_strata = StratifiedSums::default();
                                let mut round = 0;
                                loop {
                                    let first = pixel.sample_count();
                                    let length = adaptive::round_length(first, spp);
                                    let mut previous = Rgb::BLACK;
                                    for k in 0..length {
                                        let offset =
                                            adaptive::round_offset(k, length, round, pattern);
                                        let ray = camera_ray(scene, x, y, offset);
                                        let radiance = take_sample(
                                            &mut pixel,
                                            slot,
                                            pixel_at,
                                            first + k,
                                            (offset, &ray),
                                        );
                                        if k % 2 == 1 {
                                            pixel_strata.add_pair(previous, radiance);
                                        }
                                        previous = radiance;
                                    }
                                    round += 1;
                                    if adaptive::pixel_done(&pixel, &pixel_strata, target, spp) {
                                        break;
                                    }
                                }
                                strata.push(pixel_strata);
                            }
                        }
                        sums.push(pixel);
                    }
                }
                {
                    let mut rows = tile_rows[(tile.y0 / TILE_SIZE) as usize]
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner);
                    let tile_width = (tile.x1 - tile.x0) as usize;
                    for (row, row_sums) in rows.iter_mut().zip(sums.chunks(tile_width)) {
                        for (k, pixel) in row_sums.iter().enumerate() {
                            row.resolve_pixel(tile.x0 as usize + k, pixel, options.aovs);
                        }
                    }
                }
                non_finite.fetch_add(tile_non_finite + non_finite_in_tile, Ordering::Relaxed);
                progress.inc(sums.len() as u64);
                if !gather {
                    sums = Vec::new();
                }
                Some((sums, strata, splats, recorder, tile_bins))
            })
            .collect()
    });
    let elapsed = start.elapsed();
    progress.finish_and_clear();
    drop(tile_rows);
    let mut all = if gather {
        vec![PixelSums::default(); (width * height) as usize]
    } else {
        Vec::new()
    };
    let mut filtered =
        (!filter.is_box()).then(|| vec![([0.0f64; 3], 0.0f64); (width * height) as usize]);
    let mut all_strata = if target_error.is_some() {
        vec![StratifiedSums::default(); (width * height) as usize]
    } else {
        Vec::new()
    };
    let mut all_bins = vec![0.0f64; (width * height) as usize * bins];
    let mut tiles_completed = 0;
    let mut counts = RayCounts::default();
    // Tiles merge in a fixed order, so filtered images are as deterministic as box-filtered ones.
    for (tile, result) in tiles.iter().zip(rendered) {
        let Some((sums, tile_strata, splats, recorder, tile_bins)) = result else {
            continue;
        };
        tiles_completed += 1;
        recorder.add_to(&mut counts);
        if gather {
            let mut k = 0;
            for y in tile.y0..tile.y1 {
                for x in tile.x0..tile.x1 {
                    let pixel = (y * width + x) as usize;
                    all[pixel] = sums[k];
                    all_bins[pixel * bins..(pixel + 1) * bins]
                        .copy_from_slice(&tile_bins[k * bins..(k + 1) * bins]);
                    if let Some(strata) = tile_strata.get(k) {
                        all_strata[pixel] = *strata;
                    }
                    k += 1;
                }
            }
        }
        if let (Some(filtered), Some(splats)) = (&mut filtered, splats) {
            for ly in 0..splats.height {
                for lx in 0..splats.width {
                    let (px, py) = (splats.x0 + lx as i64, splats.y0 + ly as i64);
                    if px < 0 || py < 0 || px >= i64::from(width) || py >= i64::from(height) {
                        continue;
                    }
                    let (sum, weight) = splats.sums[ly * splats.width + lx];
                    let entry = &mut filtered[(py * i64::from(width) + px) as usize];
                    for (total, part) in entry.0.iter_mut().zip(sum) {
                        *total += part;
                    }
                    entry.1 += weight;
                }
            }
        }
    }
    let adaptive = target_error.map(|target| AdaptiveSummary::of(&all, &all_strata, target, spp));
    // Under a target error the variance AOV is the stratified estimate the stopping rule used (where the
    // variance planes are resolved at all).
    if options.aovs.contains(Aov::Variance) {
        for (i, (pixel, strata)) in all.iter().zip(&all_strata).enumerate() {
            for (c, v) in strata.variance_of_mean(pixel).iter().enumerate() {
                framebuffer.variance[c][i] = v.min(f64::from(f32::MAX)) as f32;
            }
        }
    }
    if let Some(filtered) = filtered {
        framebuffer.replace_radiance(&filtered);
    }
    if bins > 0 {
        framebuffer.spectral = Some(SpectralBins::resolve(bins, &all_bins, &all));
    }
    // Where escaping camera rays show a background, every sample covers its pixel; pixels an
    // interrupted render never reached keep alpha 0.
    if integrator.background_is_opaque(scene) {
        for (alpha, &samples) in framebuffer.alpha.iter_mut().zip(&framebuffer.sample_counts) {
            if samples > 0 {
                *alpha = 1.0;
            }
        }
    }
    Ok((
        RenderResult {
            framebuffer,
            adaptive,
            stats: RenderStats {
                non_finite_samples: non_finite.into_inner(),
                elapsed,
                tiles_completed,
                tiles_total: tiles.len(),
                threads,
            },
        },
        counts,
    ))
}

/// The recorded ray tree of one camera sample of one pixel (for `prism trace`).
#[must_use]
pub fn trace_pixel<R: Radiance>(
    scene: &Scene,
    integrator: &Integrator,
    x: u32,
    y: u32,
    sample_index: u32,
) -> (TraceTree, FilmSample) {
    let mut tree = TraceTree::default();
    let spp = scene.settings.samples_per_pixel.max(1);
    let sample =
        sample_pixel::<R, TraceTree>(scene, integrator, x, y, sample_index, spp, &mut tree);
    (tree, sample)
}
