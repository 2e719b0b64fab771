//! Which radiance variant a render runs: RGB or spectral transport. The render loop is generic over
//! [`crate::radiance::Radiance`]; this is the one place that picks the monomorphized instance at run time.
//! Which one a scene calls for is the render plan's choice (`prism::plan::Plan::radiance`, spectral
//! where the scene holds dispersion or spectral data), unless `--spectral` forces one.

use crate::integrators::Integrator;
use crate::integrators::RayCounts;
use crate::plan::{Plan, RadianceKind};
use crate::radiance::{Rgb, SampledSpectrum};
use crate::render::{RenderError, RenderOptions, RenderResult, render, render_counted};
use crate::scene::Scene;

/// The radiance variant of a render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadianceMode {
    /// Linear Rec.709 triples ([`Rgb`]).
    Rgb,
    /// Four hero wavelengths per sample ([`SampledSpectrum`]), filmed through CIE XYZ.
    Spectral,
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

    /// Renders `scene` with this mode's radiance variant.
    pub fn render(
        self,
        scene: &Scene,
        integrator: &Integrator,
        options: &RenderOptions,
    ) -> Result<RenderResult, RenderError> {
        match self {
            Self::Rgb => render::<Rgb>(scene, integrator, options),
            Self::Spectral => render::<SampledSpectrum>(scene, integrator, options),
        }
    }

    /// [`RadianceMode::render`] counting rays per kind and BVH nodes visited (for `--stats`).
    pub fn render_counted(
        self,
        scene: &Scene,
        integrator: &Integrator,
        options: &RenderOptions,
    ) -> Result<(RenderResult, RayCounts), RenderError> {
        match self {
            Self::Rgb => render_counted::<Rgb>(scene, integrator, options),
            Self::Spectral => render_counted::<SampledSpectrum>(scene, integrator, options),
        }
    }
}
