//! The path tracer's lane executor: the samples of a tile traced [`LANES`] paths at a time, each step's
//! closest-hit and shadow queries answered for all of them at once by the lane search of a small
//! triangle scene ([`TriangleLanes`]), the shading between the searches done path by path by the very
//! code [`PathTracer::sample`] runs (`PathTracer::shade`). A path that ends hands its lane to the
//! tile's next sample, so the lanes stay full until the tile's last samples.
//!
//! It computes what [`PathTracer::sample`] computes, sample for sample: the same camera rays and random
//! streams (seeded by pixel and sample index), the same vertices and weights; only the triangle test
//! differs (watertight in both, rounded differently), and the samples of a pixel are summed in the order
//! their paths end. It runs where the render loop can use it ([`Wavefront::for_scene`]): a scene of at
//! most [`MAX_TRIANGLES`](crate::accel::triangle_lanes::MAX_TRIANGLES) triangles and nothing else, rendered by the path tracer without a far clip
//! plane or `hide_emitters` (whose camera rays take their own query), RGB, box-filtered, without ray
//! counts, adaptive sampling or spectral channels.

use super::NoRecord;
use super::diffuse_lanes::{DiffuseLanes, DiffuseScene};
use super::path::{PathState, PathTracer, Visibility};
use crate::accel::triangle_lanes::{LANES, LaneHits, NO_PRIMITIVE, RayLanes, TriangleLanes};
use crate::film::{FirstHit, PixelSums};
use crate::integrators::Integrator;
use crate::math::Ray;
use crate::math::sampling::{Pcg32, PixelPattern, PixelStreams, StratifiedLayout, pixel_pattern};
use crate::radiance::{Radiance, Rgb};
use crate::scene::Scene;

/// Whether the lane search beats the BVH in this build: with AVX2 or wider (`-C target-cpu=native` on
/// a recent x86-64 CPU, as `tools/build-fast` builds) its loops over lanes become eight- or sixteen-wide
/// vector code; the portable x86-64 build has only SSE2's four lanes without blends, where the Cornell
/// box took 10.6 s against the BVH's 2.9 s (docs/performance.md). Elsewhere the render loop keeps the
/// one-path-at-a-time loop; [`Wavefront::render_tile`] itself works in every build.
pub const PAYS: bool = cfg!(any(target_feature = "avx2", target_feature = "avx512f"));

/// The camera samples of a tile, numbered pixel by pixel (row by row) and within a pixel by sample
/// index: each one's camera ray and random stream as the one-path loop makes them.
struct TileSamples<'a> {
    scene: &'a Scene,
    layout: &'a StratifiedLayout,
    /// The tile's first column and row, and its width.
    origin: (u32, u32, usize),
    samples_per_pixel: usize,
    /// The pixel whose samples were asked for last, with its pattern and streams.
    current: Option<(usize, PixelPattern, PixelStreams)>,
}

impl<'a> TileSamples<'a> {
    fn new(
        scene: &'a Scene,
        layout: &'a StratifiedLayout,
        origin: (u32, u32, usize),
        samples_per_pixel: usize,
    ) -> Self {
        Self {
            scene,
            layout,
            origin,
            samples_per_pixel,
            current: None,
        }
    }

    /// Sample `number` of the tile: its pixel (in the tile), camera ray and random stream.
    fn camera_sample(&mut self, number: usize) -> (usize, Ray, Pcg32) {
        let (x0, y0, width) = self.origin;
        let (pixel, index) = (
            number / self.samples_per_pixel,
            (number % self.samples_per_pixel) as u32,
        );
        let (x, y) = (x0 + (pixel % width) as u32, y0 + (pixel / width) as u32);
        let seed = self.scene.settings.seed;
        let (pattern, streams) = match &mut self.current {
            Some((p, pattern, streams)) if *p == pixel => (pattern, streams),
            current => {
                let (_, pattern, streams) = current.insert((
                    pixel,
                    PixelPattern::new(pixel_pattern(seed, x, y)),
                    PixelStreams::new(seed, x, y),
                ));
                (pattern, streams)
            }
        };
        let offset = self.layout.offset(index, pattern);
        let ray = self
            .scene
            .camera
            .generate_ray(x as f32 + offset.x, y as f32 + offset.y);
        (pixel, ray, streams.sample(index))
    }
}

/// The lane executor of a scene ([`Wavefront::for_scene`]).
#[derive(Clone, Debug)]
pub struct Wavefront {
    triangles: TriangleLanes,
    path: PathTracer,
    /// The tables of the specialised vertex, where every surface is diffuse and every light an area
    /// light ([`DiffuseScene::for_scene`]).
    diffuse: Option<DiffuseScene>,
}

/// One path in a lane: its state, the pixel of the tile it belongs to, its first hit's AOVs, and the
/// primitive its ray leaves ([`NO_PRIMITIVE`] for a camera ray).
struct Lane<R: Radiance> {
    path: PathState<R>,
    pixel: usize,
    first_hit: Option<FirstHit>,
    leaving: u32,
}

/// The primitive a ray leaving triangle `primitive` (a shadow ray, or a path's next ray) cannot meet
/// again, or [`NO_PRIMITIVE`] ([`crate::shapes::Shape::cannot_meet_again`], against the triangle's own
/// normal); [`NO_PRIMITIVE`] for a camera ray's `u32::MAX`.
#[inline]
fn leaving_skip(scene: &Scene, primitive: u32, ray: &Ray) -> u32 {
    match scene.aggregate.shapes.get(primitive as usize) {
        Some(shape @ crate::shapes::Shape::Triangle(triangle))
            if shape.cannot_meet_again(ray.direction.dot(triangle.geometric_normal())) =>
        {
            primitive
        }
        _ => NO_PRIMITIVE,
    }
}

impl Wavefront {
    /// The lane executor for `scene` rendered by `integrator`, where it computes what the path tracer's
    /// own loop does: the path tracer, without `hide_emitters` or a far clip plane, over a scene of at
    /// most [`MAX_TRIANGLES`](crate::accel::triangle_lanes::MAX_TRIANGLES) triangles and no other shape. The render loop adds its own conditions (no
    /// ray counts, box filter, RGB radiance, no adaptive sampling or spectral channels).
    #[must_use]
    pub fn for_scene(scene: &Scene, integrator: &Integrator) -> Option<Self> {
        let Integrator::Path(path) = integrator else {
            return None;
        };
        if path.hide_emitters || scene.camera.clips_far() {
            return None;
        }
        let triangles =
            TriangleLanes::new(&scene.aggregate.shapes, &scene.primitive_casts_shadows)?;
        Some(Self {
            triangles,
            path: path.clone(),
            diffuse: DiffuseScene::for_scene(scene),
        })
    }

    /// Whether the render loop should trace radiance type `R` this way: one that samples no wavelengths
    /// (RGB), in a build whose lanes are at least AVX2's eight wide ([`PAYS`]).
    #[must_use]
    pub fn renders<R: Radiance>() -> bool {
        PAYS && !R::SAMPLES_WAVELENGTHS
    }

    /// The pixel sums of the tile `[x0, x1) × [y0, y1)` (row by row), `samples_per_pixel` each laid out
    /// by `layout`, and how many samples were not finite (counted, and added as black).
    #[must_use]
    pub fn render_tile<R: Radiance>(
        &self,
        scene: &Scene,
        (x0, y0, x1, y1): (u32, u32, u32, u32),
        samples_per_pixel: u32,
        layout: &StratifiedLayout,
    ) -> (Vec<PixelSums>, u64) {
        if let Some(tables) = &self.diffuse {
            return self.render_tile_diffuse(
                scene,
                tables,
                (x0, y0, x1, y1),
                samples_per_pixel,
                layout,
            );
        }
        let width = (x1 - x0) as usize;
        let pixels = width * (y1 - y0) as usize;
        let spp = samples_per_pixel as usize;
        let mut sums = vec![PixelSums::default(); pixels];
        let total = pixels * spp;
        let wavelengths = R::sample_wavelengths(0.0);
        let mut lanes: [Option<Lane<R>>; LANES] = std::array::from_fn(|_| None);
        let mut next = 0;
        let mut non_finite = 0;
        let mut samples = TileSamples::new(scene, layout, (x0, y0, width), spp);
        let mut start = |sample: usize| -> Lane<R> {
            let (pixel, ray, rng) = samples.camera_sample(sample);
            Lane {
                path: PathState::start(ray, rng),
                pixel,
                first_hit: None,
                leaving: NO_PRIMITIVE,
            }
        };
        let mut rays = RayLanes::default();
        let mut shadow_rays = RayLanes::default();
        loop {
            for lane in &mut lanes {
                if lane.is_none() && next < total {
                    *lane = Some(start(next));
                    next += 1;
                }
            }
            if lanes.iter().all(Option::is_none) {
                break;
            }
            for (index, lane) in lanes.iter_mut().enumerate() {
                match lane {
                    Some(lane) => {
                        lane.path.draw_light_choice(scene);
                        let ray = &lane.path.ray;
                        let skip = leaving_skip(scene, lane.leaving, ray);
                        rays.set(index, ray, f32::INFINITY, skip);
                    }
                    None => rays.clear(index),
                }
            }
            let hits: LaneHits = self.triangles.closest(&rays);
            let mut pending: [Option<R>; LANES] = std::array::from_fn(|_| None);
            let mut continues = [false; LANES];
            for (index, slot) in lanes.iter_mut().enumerate() {
                shadow_rays.clear(index);
                let Some(lane) = slot else { continue };
                let hit = hits.get(index);
                let vertex = self.path.shade(
                    scene,
                    &mut lane.path,
                    hit,
                    &wavelengths,
                    &mut NoRecord,
                    &mut lane.first_hit,
                );
                match vertex.shadowed {
                    Some((Visibility::Seen, contribution)) => lane.path.result += contribution,
                    Some((Visibility::Unless(ray, t_max), contribution)) => {
                        let skip = hit.map_or(NO_PRIMITIVE, |(primitive, _)| {
                            leaving_skip(scene, primitive, &ray)
                        });
                        shadow_rays.set(index, &ray, t_max, skip);
                        pending[index] = Some(contribution);
                    }
                    Some((Visibility::Hidden, _)) | None => {}
                }
                continues[index] = vertex.continues;
                lane.leaving = hit.map_or(NO_PRIMITIVE, |(primitive, _)| primitive);
            }
            if pending.iter().any(Option::is_some) {
                let blocked = self.triangles.occluded(&shadow_rays);
                for ((lane, contribution), blocked) in
                    lanes.iter_mut().zip(&mut pending).zip(blocked)
                {
                    if let (Some(lane), Some(contribution)) = (lane, contribution.take())
                        && !blocked
                    {
                        lane.path.result += contribution;
                    }
                }
            }
            for (slot, continues) in lanes.iter_mut().zip(continues) {
                if continues {
                    continue;
                }
                if let Some(lane) = slot.take() {
                    let mut radiance = lane.path.result.to_rgb(&wavelengths);
                    if !radiance.is_finite() {
                        non_finite += 1;
                        radiance = crate::radiance::Rgb::BLACK;
                    }
                    sums[lane.pixel].add_parts(radiance, lane.first_hit.as_ref());
                }
            }
        }
        (sums, non_finite)
    }

    /// [`Wavefront::render_tile`] with the specialised diffuse vertex ([`DiffuseLanes::shade`]).
    fn render_tile_diffuse(
        &self,
        scene: &Scene,
        tables: &DiffuseScene,
        (x0, y0, x1, y1): (u32, u32, u32, u32),
        samples_per_pixel: u32,
        layout: &StratifiedLayout,
    ) -> (Vec<PixelSums>, u64) {
        let width = (x1 - x0) as usize;
        let pixels = width * (y1 - y0) as usize;
        let spp = samples_per_pixel as usize;
        let mut sums = vec![PixelSums::default(); pixels];
        let total = pixels * spp;
        let mut lanes = DiffuseLanes::new();
        let mut next = 0;
        let mut non_finite = 0;
        let mut samples = TileSamples::new(scene, layout, (x0, y0, width), spp);
        let mut rays = RayLanes::default();
        let mut shadow_rays = RayLanes::default();
        loop {
            for lane in 0..LANES {
                if lanes.active[lane] || next >= total {
                    continue;
                }
                let (pixel, ray, rng) = samples.camera_sample(next);
                next += 1;
                lanes.start(lane, ray, rng, pixel);
            }
            if !lanes.active.iter().any(|&a| a) {
                break;
            }
            lanes.draw_light_choices(scene, tables);
            for lane in 0..LANES {
                if lanes.active[lane] {
                    let ray = lanes.ray[lane];
                    let skip = leaving_skip(scene, lanes.leaving[lane], &ray);
                    rays.set(lane, &ray, f32::INFINITY, skip);
                } else {
                    rays.clear(lane);
                }
            }
            let hits = self.triangles.closest(&rays);
            let mut pending = [Rgb::BLACK; LANES];
            let mut any_pending = false;
            let mut continues = [false; LANES];
            for lane in 0..LANES {
                shadow_rays.clear(lane);
                if !lanes.active[lane] {
                    continue;
                }
                let (shadowed, goes_on) =
                    lanes.shade(lane, scene, tables, &self.path, hits.get(lane));
                if let Some((ray, t_max, primitive, contribution)) = shadowed {
                    let skip = leaving_skip(scene, primitive, &ray);
                    shadow_rays.set(lane, &ray, t_max, skip);
                    pending[lane] = contribution;
                    any_pending = true;
                }
                continues[lane] = goes_on;
            }
            if any_pending {
                let blocked = self.triangles.occluded(&shadow_rays);
                for lane in 0..LANES {
                    if shadow_rays.is_set(lane) && !blocked[lane] {
                        lanes.result[lane] += pending[lane];
                    }
                }
            }
            for lane in 0..LANES {
                if !lanes.active[lane] || continues[lane] {
                    continue;
                }
                lanes.active[lane] = false;
                let mut radiance = lanes.result[lane];
                if !radiance.is_finite() {
                    non_finite += 1;
                    radiance = Rgb::BLACK;
                }
                sums[lanes.pixel[lane]].add_parts(radiance, lanes.first_hit[lane].as_ref());
            }
        }
        (sums, non_finite)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::FilmSample;
    use crate::radiance::Rgb;

    /// The Cornell box, `width` pixels square at 16 samples a pixel; with `glossy`, its white walls and
    /// blocks are a rough plastic instead of diffuse (so the general vertex shades them).
    fn cornell_box(width: u32, glossy: bool) -> Scene {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba/cornell-box.xml");
        let mut text = std::fs::read_to_string(&path).expect("scene");
        if glossy {
            let white = r#"<bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.725, 0.71, 0.68"/>"#;
            assert!(text.contains(white));
            text = text.replace(
                white,
                r#"<bsdf type="roughplastic" id="white">
        <rgb name="diffuse_reflectance" value="0.725, 0.71, 0.68"/>
        <float name="alpha" value="0.2"/>"#,
            );
        }
        let mut description = crate::scene::mitsuba::parse(&text, &path).expect("parses");
        description.settings.width = width;
        description.settings.height = width;
        description.settings.samples_per_pixel = 16;
        crate::scene::build::build(&description, crate::accel::Traversal::Bvh).expect("builds")
    }

    #[test]
    fn the_lanes_compute_what_the_path_tracer_computes_sample_for_sample() {
        // The diffuse vertex (the Cornell box as it is) and the general one (glossy walls).
        for glossy in [false, true] {
            lanes_match_the_path_tracer(&cornell_box(24, glossy), !glossy);
        }
    }

    fn lanes_match_the_path_tracer(scene: &Scene, diffuse: bool) {
        let integrator = Integrator::for_scene(scene);
        let wavefront = Wavefront::for_scene(scene, &integrator).expect("a small triangle scene");
        assert_eq!(wavefront.diffuse.is_some(), diffuse);
        let spp = scene.settings.samples_per_pixel;
        let layout = StratifiedLayout::new(spp);
        // Two tiles, one not square, so that lanes end and restart across pixels and rows.
        for tile in [(0, 0, 16, 16), (16, 8, 24, 19)] {
            let (sums, non_finite) = wavefront.render_tile::<Rgb>(scene, tile, spp, &layout);
            assert_eq!(non_finite, 0);
            let (x0, y0, x1, _) = tile;
            let mut differing = 0;
            for (k, lanes) in sums.iter().enumerate() {
                let (x, y) = (x0 + k as u32 % (x1 - x0), y0 + k as u32 / (x1 - x0));
                let mut scalar = PixelSums::default();
                for index in 0..spp {
                    let sample: FilmSample = crate::render::sample_pixel::<Rgb, NoRecord>(
                        scene,
                        &integrator,
                        x,
                        y,
                        index,
                        spp,
                        &mut NoRecord,
                    );
                    scalar.add(&sample);
                }
                assert_eq!(lanes.sample_count(), spp);
                let (a, b) = (lanes.mean_radiance(), scalar.mean_radiance());
                for c in 0..3 {
                    // Summed in another order, and hit points rounded differently by the two
                    // triangle tests: equal but for the last bits, unless a path took another turn.
                    if (a[c] - b[c]).abs() > 1e-5 * (1.0 + b[c].abs()) {
                        differing += 1;
                    }
                }
            }
            // A path whose hit point moved by a rounding error can take another turn at a later vertex
            // (a Russian roulette draw on the edge): a handful of pixels at most.
            assert!(
                differing <= sums.len() * 3 / 50,
                "{differing} channels differ in tile {tile:?}"
            );
        }
    }

    #[test]
    fn only_small_triangle_scenes_traced_by_the_path_tracer_take_the_lanes() {
        let scene = cornell_box(8, false);
        assert!(Wavefront::for_scene(&scene, &Integrator::for_scene(&scene)).is_some());
        // The ray tree, and a scene with spheres, keep their own loops.
        let mut tree = Integrator::for_scene(&scene);
        if let Integrator::Path(_) = tree {
            tree = Integrator::RayTree(crate::integrators::ray_tree::RayTree::for_scene(&scene));
        }
        assert!(Wavefront::for_scene(&scene, &tree).is_none());
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes/mitsuba/inward-spheres.xml");
        let description = crate::scene::load_description(&path).expect("scene");
        let spheres =
            crate::scene::build::build(&description, crate::accel::Traversal::Bvh).expect("builds");
        assert!(Wavefront::for_scene(&spheres, &Integrator::for_scene(&spheres)).is_none());
    }
}
