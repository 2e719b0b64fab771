//! Loading an equirectangular environment map from an OpenEXR file, for every front-end (the TOML
//! `[environment] file`, Mitsuba's `envmap` `filename`). The scene layer reads the file (with
//! [`crate::output::exr_read`], the one EXR reader) so that lights stay free of I/O.

use std::path::Path;

use crate::lights::EnvironmentMap;
use crate::math::Transform;
use crate::output::exr_read::read_rgba;
use crate::radiance::Rgb;

/// The environment map in the EXR file `path` (its RGB channels; alpha is ignored), scaled by `scale`, with
/// emitter space mapped to world space by `to_world`; the error message names the file.
pub fn load_environment_map(
    path: &Path,
    scale: f32,
    to_world: Transform,
) -> Result<EnvironmentMap, String> {
    let image = read_rgba(path).map_err(|e| e.to_string())?;
    let pixels = image
        .pixels
        .iter()
        .map(|&[r, g, b, _]| Rgb::new(r, g, b))
        .collect();
    EnvironmentMap::new(image.width, image.height, pixels, scale, to_world)
        .map_err(|e| format!("{}: {e}", path.display()))
}
