//! Which radiance variant a render runs: RGB or spectral transport, the latter at the hero-wavelength
//! count of [`crate::scene::RenderSettings::wavelength_count`]. The render loop is generic over
//! [`crate::radiance::Radiance`]; this is the one place that picks the monomorphized instance at run time
//! ([`RadianceMode::dispatch`]: `Rgb`, or `HeroSpectrum<N>` for N in [`WavelengthCount::ALL`]).
//! Which mode a scene calls for is the render plan's choice (`prism::plan::Plan::radiance`, spectral
//! where the scene holds dispersion or spectral data), unless `--spectral` forces one.

use crate::film::FilmSample;
use crate::integrators::{Integrator, RayCounts, TraceTree};
use crate::plan::{Plan, RadianceKind};
use crate::radiance::{HeroSpectrum, Radiance, Rgb, WavelengthCount};
use crate::render::{
    RenderError, RenderOptions, RenderResult, render, render_counted, trace_pixel,
};
use crate::scene::Scene;

/// The radiance variant of a render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadianceMode {
    /// Linear Rec.709 triples ([`Rgb`]).
    Rgb,
    /// Hero wavelengths per sample ([`HeroSpectrum`], as many as the scene's
    /// [`crate::scene::RenderSettings::wavelength_count`]; four by default), filmed through CIE XYZ.
    Spectral,
}

/// A computation generic over the radiance variant, which [`RadianceMode::dispatch`] runs with the
/// variant a render selects (Rust has no generic closures, so the computation is a value of a type
/// implementing this).
pub trait WithRadiance {
    /// What the computation returns.
    type Output;
    /// Runs the computation with radiance variant `R`.
    fn run<R: Radiance>(self) -> Self::Output;
}

impl RadianceMode {
    /// The mode the render plan chose (spectral only where the scene holds wavelength-dependent data:
    /// dispersion, spectral data; see [`crate::plan::choose`]).
    #[must_use]
    pub fn planned(plan: &Plan) -> Self {
        match plan.radiance {
            RadianceKind::Rgb => Self::Rgb,
            RadianceKind::Spectral => Self::Spectral,
        }
    }

    /// The name recorded in the EXR's `prismRadianceMode` attribute and accepted by `--spectral`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Rgb => "rgb",
            Self::Spectral => "spectral",
        }
    }

    /// The wavelengths each camera sample carries in this mode: `wavelength_count`'s in spectral radiance,
    /// 0 in RGB (the EXR's `prismWavelengths`, and what `--stats` counts per camera sample).
    #[must_use]
    pub fn wavelengths_per_sample(self, wavelength_count: WavelengthCount) -> usize {
        match self {
            Self::Rgb => 0,
            Self::Spectral => wavelength_count.count(),
        }
    }

    /// Runs `computation` with this mode's radiance variant: [`Rgb`], or [`HeroSpectrum`] with
    /// `wavelength_count` wavelengths. The one `match` from run-time choice to monomorphized instance.
    pub fn dispatch<C: WithRadiance>(
        self,
        wavelength_count: WavelengthCount,
        computation: C,
    ) -> C::Output {
        match self {
            Self::Rgb => computation.run::<Rgb>(),
            Self::Spectral => match wavelength_count {
                WavelengthCount::One => computation.run::<HeroSpectrum<1>>(),
                WavelengthCount::Two => computation.run::<HeroSpectrum<2>>(),
                WavelengthCount::Four => computation.run::<HeroSpectrum<4>>(),
                WavelengthCount::Eight => computation.run::<HeroSpectrum<8>>(),
            },
        }
    }

    /// Renders `scene` with this mode's radiance variant (in spectral mode at the scene's
    /// [`crate::scene::RenderSettings::wavelength_count`]).
    pub fn render(
        self,
        scene: &Scene,
        integrator: &Integrator,
        options: &RenderOptions,
    ) -> Result<RenderResult, RenderError> {
        self.dispatch(
            scene.settings.wavelength_count,
            Render {
                scene,
                integrator,
                options,
            },
        )
    }

    /// [`RadianceMode::render`] counting rays per kind and BVH nodes visited (for `--stats`).
    pub fn render_counted(
        self,
        scene: &Scene,
        integrator: &Integrator,
        options: &RenderOptions,
    ) -> Result<(RenderResult, RayCounts), RenderError> {
        self.dispatch(
            scene.settings.wavelength_count,
            RenderCounted(Render {
                scene,
                integrator,
                options,
            }),
        )
    }

    /// The ray tree of one camera sample ([`trace_pixel`], for `prism trace`) in this mode's variant.
    #[must_use]
    pub fn trace_pixel(
        self,
        scene: &Scene,
        integrator: &Integrator,
        pixel: (u32, u32),
        sample_index: u32,
    ) -> (TraceTree, FilmSample) {
        self.dispatch(
            scene.settings.wavelength_count,
            TracePixel {
                scene,
                integrator,
                pixel,
                sample_index,
            },
        )
    }
}

/// [`render`] as a [`WithRadiance`] computation.
struct Render<'a> {
    scene: &'a Scene,
    integrator: &'a Integrator,
    options: &'a RenderOptions,
}

impl WithRadiance for Render<'_> {
    type Output = Result<RenderResult, RenderError>;
    fn run<R: Radiance>(self) -> Self::Output {
        render::<R>(self.scene, self.integrator, self.options)
    }
}

/// [`render_counted`] as a [`WithRadiance`] computation.
struct RenderCounted<'a>(Render<'a>);

impl WithRadiance for RenderCounted<'_> {
    type Output = Result<(RenderResult, RayCounts), RenderError>;
    fn run<R: Radiance>(self) -> Self::Output {
        render_counted::<R>(self.0.scene, self.0.integrator, self.0.options)
    }
}

/// [`trace_pixel`] as a [`WithRadiance`] computation.
struct TracePixel<'a> {
    scene: &'a Scene,
    integrator: &'a Integrator,
    pixel: (u32, u32),
    sample_index: u32,
}

impl WithRadiance for TracePixel<'_> {
    type Output = (TraceTree, FilmSample);
    fn run<R: Radiance>(self) -> Self::Output {
        trace_pixel::<R>(
            self.scene,
            self.integrator,
            self.pixel.0,
            self.pixel.1,
            self.sample_index,
        )
    }
}
