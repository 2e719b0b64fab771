//! Which radiance variant a render runs: RGB or spectral transport. The render loop is generic over
//! [`crate::radiance::Radiance`]; this is the one place that picks the monomorphized instance at run time.

use crate::integrators::Integrator;
use crate::integrators::RayCounts;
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
    /// The mode a scene calls for when the user forces none: spectral only where the scene holds
    /// wavelength-dependent data (dispersion, measured or tabulated spectra, blackbodies).
    ///
    /// No scene front end produces spectral data yet, so this is RGB for every scene today. The planner
    /// (issue 7) decides here once scenes can hold such data.
    #[must_use]
    pub fn scene_default(_scene: &Scene) -> Self {
        Self::Rgb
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
