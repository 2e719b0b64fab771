//! Which AOV (arbitrary output variable) channel groups an EXR holds beside the beauty `R G B A`:
//! `prism render --aovs all|none|albedo,normal,depth,variance`.

use std::fmt;

/// One group of AOV channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    /// `albedo.R/G/B`: the first hit's reflectance.
    Albedo,
    /// `N.X/Y/Z`: the first hit's world-space shading normal.
    Normal,
    /// `depth.Z`: the camera distance of the first hit.
    Depth,
    /// `variance.R/G/B`: the variance of each pixel's mean.
    Variance,
}

impl Aov {
    /// Every group, in the order the option lists them.
    pub const ALL: [Self; 4] = [Self::Albedo, Self::Normal, Self::Depth, Self::Variance];

    /// The name on the command line and in the `prismAovs` attribute.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Albedo => "albedo",
            Self::Normal => "normal",
            Self::Depth => "depth",
            Self::Variance => "variance",
        }
    }
}

/// The AOV groups to write (all of them by default: the passes compositors and denoisers expect).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AovSelection {
    albedo: bool,
    normal: bool,
    depth: bool,
    variance: bool,
}

impl Default for AovSelection {
    fn default() -> Self {
        Self::ALL
    }
}

impl AovSelection {
    /// Every AOV group.
    pub const ALL: Self = Self {
        albedo: true,
        normal: true,
        depth: true,
        variance: true,
    };

    /// The beauty channels alone.
    pub const NONE: Self = Self {
        albedo: false,
        normal: false,
        depth: false,
        variance: false,
    };

    /// Whether `aov` is written.
    #[must_use]
    pub fn contains(self, aov: Aov) -> bool {
        match aov {
            Aov::Albedo => self.albedo,
            Aov::Normal => self.normal,
            Aov::Depth => self.depth,
            Aov::Variance => self.variance,
        }
    }

    /// This selection with `aov` added.
    #[must_use]
    pub fn with(mut self, aov: Aov) -> Self {
        match aov {
            Aov::Albedo => self.albedo = true,
            Aov::Normal => self.normal = true,
            Aov::Depth => self.depth = true,
            Aov::Variance => self.variance = true,
        }
        self
    }

    /// Parses `all`, `none` or a comma-separated list of group names (`albedo,depth`); the error names
    /// the unknown word and what was expected.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "all" => return Ok(Self::ALL),
            "none" => return Ok(Self::NONE),
            _ => {}
        }
        let mut selection = Self::NONE;
        for word in text.split(',').map(str::trim) {
            let aov = Aov::ALL
                .into_iter()
                .find(|aov| aov.name() == word)
                .ok_or_else(|| {
                    format!(
                        "unknown AOV '{word}': expected all, none, or a comma-separated list of {}",
                        Aov::ALL.map(Aov::name).join(", ")
                    )
                })?;
            selection = selection.with(aov);
        }
        Ok(selection)
    }
}

impl fmt::Display for AovSelection {
    /// The groups written, comma-separated, or `none`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = Aov::ALL
            .into_iter()
            .filter(|&aov| self.contains(aov))
            .map(Aov::name)
            .collect();
        if names.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&names.join(","))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_all_none_and_lists() {
        assert_eq!(AovSelection::parse("all"), Ok(AovSelection::ALL));
        assert_eq!(AovSelection::parse("none"), Ok(AovSelection::NONE));
        let some = AovSelection::parse("depth, albedo").expect("a list");
        assert!(some.contains(Aov::Albedo) && some.contains(Aov::Depth));
        assert!(!some.contains(Aov::Normal) && !some.contains(Aov::Variance));
        assert_eq!(some.to_string(), "albedo,depth");
        assert_eq!(AovSelection::NONE.to_string(), "none");
        assert_eq!(
            AovSelection::ALL.to_string(),
            "albedo,normal,depth,variance"
        );
    }

    #[test]
    fn an_unknown_name_is_an_error_naming_it_and_the_choices() {
        let error = AovSelection::parse("albedo,normals").expect_err("normals is not a group");
        assert!(error.contains("'normals'"), "{error}");
        assert!(error.contains("albedo, normal, depth, variance"), "{error}");
    }
}
