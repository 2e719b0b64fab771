//! Mitsuba's table of named indices of refraction (`include/mitsuba/render/ior.h`: Hecht, Optics, 4th
//! edition; 0–20 °C at about 589 nm), for `int_ior`/`ext_ior` given by name.

/// `bk7` glass: the default interior of `dielectric`, `roughdielectric` and `thindielectric`.
pub const BK7: f32 = 1.5046;
/// `air`: the default exterior everywhere.
pub const AIR: f32 = 1.000_277;
/// `polypropylene`: the default interior of `plastic` and `roughplastic`.
pub const POLYPROPYLENE: f32 = 1.49;

/// The table, in Mitsuba's order.
pub const NAMED_IORS: [(&str, f32); 23] = [
    ("vacuum", 1.0),
    ("helium", 1.000_036),
    ("hydrogen", 1.000_132),
    ("air", AIR),
    ("carbon dioxide", 1.000_45),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.520_45),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", POLYPROPYLENE),
    ("bk7", BK7),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of a named material (case-insensitive, as Mitsuba's `lookup_ior`).
#[must_use]
pub fn named_ior(name: &str) -> Option<f32> {
    let name = name.to_ascii_lowercase();
    NAMED_IORS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, ior)| *ior)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_is_case_insensitive() {
        assert_eq!(named_ior("BK7"), Some(1.5046));
        assert_eq!(named_ior("Water Ice"), Some(1.31));
        assert_eq!(named_ior("unobtainium"), None);
    }
}
