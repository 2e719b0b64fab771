//! The setting a sweep varies and the values of its ladder, parsed from `--vary` and `--values`.

use super::error::SweepError;
use crate::radiance::WavelengthCount;
use crate::scene::RenderSettings;

/// A render setting a sweep can vary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// Samples per pixel (`spp`).
    SamplesPerPixel,
    /// Surface interactions along one branch or path (`max-depth`).
    MaxDepth,
    /// The ray tree's contribution cutoff (`cutoff`).
    Cutoff,
    /// Hero wavelengths per camera sample in spectral radiance (`wavelengths`; a ladder of it renders in
    /// spectral radiance whatever the plan would choose).
    Wavelengths,
}

/// The names `--vary` accepts, in the order error messages list them.
pub const PARAMETER_NAMES: [&str; 4] = ["spp", "max-depth", "cutoff", "wavelengths"];

impl Parameter {
    /// The parameter called `name` on the command line.
    ///
    /// # Errors
    ///
    /// [`SweepError::UnknownParameter`] for a name that is not one of [`PARAMETER_NAMES`], listing them.
    pub fn from_name(name: &str) -> Result<Self, SweepError> {
        match name {
            "spp" => Ok(Self::SamplesPerPixel),
            "max-depth" => Ok(Self::MaxDepth),
            "cutoff" => Ok(Self::Cutoff),
            "wavelengths" => Ok(Self::Wavelengths),
            _ => Err(SweepError::UnknownParameter {
                name: name.to_owned(),
                can_vary: PARAMETER_NAMES.join(", "),
            }),
        }
    }

    /// The command-line name (`spp`, `max-depth`, `cutoff`, `wavelengths`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::SamplesPerPixel => "spp",
            Self::MaxDepth => "max-depth",
            Self::Cutoff => "cutoff",
            Self::Wavelengths => "wavelengths",
        }
    }

    /// Parses a comma-separated ladder such as `1,4,16`: integers ≥ 1 for `spp` and `max-depth`, finite
    /// numbers ≥ 0 for `cutoff`, counts of [`WavelengthCount::ALL`] (1, 2, 4, 8) for `wavelengths`; at
    /// least one value, none repeated.
    ///
    /// # Errors
    ///
    /// [`SweepError::BadValue`] naming the value and what was expected, [`SweepError::NoValues`] for an
    /// empty list, [`SweepError::RepeatedValue`].
    pub fn parse_values(self, text: &str) -> Result<Vec<f64>, SweepError> {
        let mut values: Vec<f64> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let value = match self {
                Self::SamplesPerPixel | Self::MaxDepth => match item.parse::<u32>() {
                    Ok(n) if n >= 1 => f64::from(n),
                    _ => {
                        return Err(SweepError::BadValue {
                            parameter: self.name(),
                            value: item.to_owned(),
                            expected: "an integer from 1 to 4294967295",
                        });
                    }
                },
                Self::Cutoff => match item.parse::<f64>() {
                    Ok(c) if c >= 0.0 && (c as f32).is_finite() => c,
                    _ => {
                        return Err(SweepError::BadValue {
                            parameter: self.name(),
                            value: item.to_owned(),
                            expected: "a finite number ≥ 0",
                        });
                    }
                },
                Self::Wavelengths => match item
                    .parse::<usize>()
                    .ok()
                    .and_then(WavelengthCount::from_count)
                {
                    Some(count) => count.count() as f64,
                    None => {
                        return Err(SweepError::BadValue {
                            parameter: self.name(),
                            value: item.to_owned(),
                            expected: "one of 1, 2, 4, 8 (the hero-wavelength counts prism is compiled for)",
                        });
                    }
                },
            };
            if values.contains(&value) {
                return Err(SweepError::RepeatedValue {
                    parameter: self.name(),
                    value: item.to_owned(),
                });
            }
            values.push(value);
        }
        if values.is_empty() {
            return Err(SweepError::NoValues {
                parameter: self.name(),
            });
        }
        Ok(values)
    }

    /// `settings` with this parameter set to `value` (one of [`Parameter::parse_values`]'s).
    #[must_use]
    pub fn apply(self, settings: &RenderSettings, value: f64) -> RenderSettings {
        let mut settings = settings.clone();
        match self {
            Self::SamplesPerPixel => settings.samples_per_pixel = value as u32,
            Self::MaxDepth => settings.max_depth = value as u32,
            Self::Cutoff => settings.cutoff = value as f32,
            Self::Wavelengths => {
                if let Some(count) = WavelengthCount::from_count(value as usize) {
                    settings.wavelength_count = count;
                }
            }
        }
        settings
    }

    /// The parameter's value in `settings`.
    #[must_use]
    pub fn value_in(self, settings: &RenderSettings) -> f64 {
        match self {
            Self::SamplesPerPixel => f64::from(settings.samples_per_pixel),
            Self::MaxDepth => f64::from(settings.max_depth),
            Self::Cutoff => f64::from(settings.cutoff),
            Self::Wavelengths => settings.wavelength_count.count() as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_values_parse_and_bad_ones_are_refused() {
        assert_eq!(
            Parameter::from_name("spp").ok(),
            Some(Parameter::SamplesPerPixel)
        );
        assert_eq!(
            Parameter::from_name("max-depth").ok(),
            Some(Parameter::MaxDepth)
        );
        assert_eq!(Parameter::from_name("cutoff").ok(), Some(Parameter::Cutoff));
        assert_eq!(
            Parameter::from_name("wavelengths").ok(),
            Some(Parameter::Wavelengths)
        );
        let message = Parameter::from_name("samples")
            .expect_err("no such setting")
            .to_string();
        assert!(
            message.contains("'samples'")
                && message.contains("spp, max-depth, cutoff, wavelengths")
        );
        let spp = Parameter::SamplesPerPixel;
        assert_eq!(spp.parse_values("1, 4,16").ok(), Some(vec![1.0, 4.0, 16.0]));
        assert!(spp.parse_values("0").is_err());
        assert!(spp.parse_values("2.5").is_err());
        assert!(spp.parse_values("").is_err());
        assert!(spp.parse_values("4,4").is_err());
        let cutoff = Parameter::Cutoff;
        assert_eq!(cutoff.parse_values("0,0.5").ok(), Some(vec![0.0, 0.5]));
        assert!(cutoff.parse_values("-1").is_err());
        assert!(cutoff.parse_values("nan").is_err());
        let wavelengths = Parameter::Wavelengths;
        assert_eq!(
            wavelengths.parse_values("1,2,4,8").ok(),
            Some(vec![1.0, 2.0, 4.0, 8.0])
        );
        for refused in ["0", "3", "16", "2.0", "-1"] {
            let message = wavelengths
                .parse_values(refused)
                .expect_err("not a compiled count")
                .to_string();
            assert!(message.contains("1, 2, 4, 8"), "{message}");
        }
    }

    #[test]
    fn apply_sets_only_the_varied_setting() {
        let base = RenderSettings::default();
        let changed = Parameter::MaxDepth.apply(&base, 3.0);
        assert_eq!(changed.max_depth, 3);
        assert_eq!(changed.samples_per_pixel, base.samples_per_pixel);
        assert_eq!(Parameter::MaxDepth.value_in(&changed), 3.0);
        assert_eq!(Parameter::Wavelengths.value_in(&base), 4.0);
        let changed = Parameter::Wavelengths.apply(&base, 8.0);
        assert_eq!(changed.wavelength_count, WavelengthCount::Eight);
        assert_eq!(changed.max_depth, base.max_depth);
    }
}
