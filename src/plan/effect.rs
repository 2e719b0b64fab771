//! The effects a scene can call for, and one finding: an effect, what in the scene calls for it, and which
//! integrators render it.

/// An effect of light transport or appearance that a scene may call for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Effect {
    /// Light from point lights reaching a surface that reflects it.
    PointLights,
    /// Light from directional lights reaching a surface that reflects it.
    DirectionalLights,
    /// Shadows of delta lights cast by objects.
    Shadows,
    /// Emissive objects (area lights): seen, and lighting surfaces.
    AreaLights,
    /// The penumbrae of area lights behind shadow casters.
    SoftShadows,
    /// An environment (constant or map): seen, and lighting surfaces.
    Environment,
    /// Diffuse reflection of light.
    Diffuse,
    /// Mirror (delta) reflection.
    Reflection,
    /// Refraction through an interface with a different index.
    Refraction,
    /// Transparency without deflection (index-matched surfaces, filter/transmit, thin dielectrics).
    Transparency,
    /// Total internal reflection inside a denser medium.
    TotalInternalReflection,
    /// Wavelength-dependent refraction.
    Dispersion,
    /// Absorption inside a medium (Beer–Lambert, POV-Ray's fade).
    Absorption,
    /// Glossy (rough) reflection or transmission of other objects.
    Glossy,
    /// Light reflected diffusely or glossily more than once (interreflection).
    GlobalIllumination,
    /// Spectra that RGB cannot represent.
    SpectralData,
    /// Surface colours that vary over a surface.
    Textures,
    /// Phong and specular highlights of the classic model.
    SpecularHighlights,
    /// POV-Ray's classic illumination model.
    ClassicMaterials,
}

impl Effect {
    /// The name in `prism info --json`, EXR attributes and warnings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::PointLights => "point_lights",
            Self::DirectionalLights => "directional_lights",
            Self::Shadows => "shadows",
            Self::AreaLights => "area_lights",
            Self::SoftShadows => "soft_shadows",
            Self::Environment => "environment",
            Self::Diffuse => "diffuse",
            Self::Reflection => "reflection",
            Self::Refraction => "refraction",
            Self::Transparency => "transparency",
            Self::TotalInternalReflection => "total_internal_reflection",
            Self::Dispersion => "dispersion",
            Self::Absorption => "absorption",
            Self::Glossy => "glossy",
            Self::GlobalIllumination => "global_illumination",
            Self::SpectralData => "spectral_data",
            Self::Textures => "textures",
            Self::SpecularHighlights => "specular_highlights",
            Self::ClassicMaterials => "classic_materials",
        }
    }

    /// What it means, in words (for `prism info` and warnings).
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            Self::PointLights => "light from point lights",
            Self::DirectionalLights => "light from directional lights",
            Self::Shadows => "shadows of point and directional lights",
            Self::AreaLights => "lighting from area lights",
            Self::SoftShadows => "soft shadows from area lights",
            Self::Environment => "lighting from the environment",
            Self::Diffuse => "diffuse reflection",
            Self::Reflection => "mirror reflection",
            Self::Refraction => "refraction",
            Self::Transparency => "transparency without refraction",
            Self::TotalInternalReflection => "total internal reflection",
            Self::Dispersion => "dispersion",
            Self::Absorption => "absorption inside media",
            Self::Glossy => "glossy reflection of other objects",
            Self::GlobalIllumination => "diffuse and glossy interreflection",
            Self::SpectralData => "spectral data",
            Self::Textures => "textures",
            Self::SpecularHighlights => "Phong and specular highlights",
            Self::ClassicMaterials => "POV-Ray's classic materials",
        }
    }
}

/// Which integrators render a finding exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Support {
    /// The ray tree renders it.
    pub ray_tree: bool,
    /// The path tracer renders it.
    pub path: bool,
}

impl Support {
    /// Both integrators.
    pub const BOTH: Self = Self {
        ray_tree: true,
        path: true,
    };
    /// Only the ray tree.
    pub const RAY_TREE: Self = Self {
        ray_tree: true,
        path: false,
    };
    /// Only the path tracer.
    pub const PATH: Self = Self {
        ray_tree: false,
        path: true,
    };
}

/// One thing in the scene calling for one effect.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Finding {
    /// The effect.
    pub effect: Effect,
    /// What calls for it: `material 'glass' (glass sphere)`, `point light 1`, `area light of 'lamp'`.
    pub source: String,
    /// Which integrators render it.
    pub support: Support,
}

/// An effect with every source calling for it (findings grouped by effect, in [`Effect`] order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EffectUse {
    /// The effect.
    pub effect: Effect,
    /// What calls for it, in scene order, each once.
    pub sources: Vec<String>,
}

/// Groups findings by effect, in [`Effect`] order, each source once.
#[must_use]
pub fn group(findings: &[&Finding]) -> Vec<EffectUse> {
    let mut effects: Vec<Effect> = findings.iter().map(|f| f.effect).collect();
    effects.sort();
    effects.dedup();
    effects
        .into_iter()
        .map(|effect| {
            let mut sources: Vec<String> = Vec::new();
            for finding in findings.iter().filter(|f| f.effect == effect) {
                if !sources.contains(&finding.source) {
                    sources.push(finding.source.clone());
                }
            }
            EffectUse { effect, sources }
        })
        .collect()
}
