//! Writing a finished sweep into its directory: `sweep.csv`, `sweep.md` and `sweep.png`, each atomically,
//! all drawn and formatted before the first is written.

use std::io::Write as _;
use std::path::Path;

use super::error::SweepError;
use super::ladder::Sweep;
use super::plot::plot;
use super::table::{csv_text, markdown_text};
use crate::output::atomic_file::write_atomically;
use crate::tonemap::LdrImage;
use crate::tonemap::png_write::write_png;

/// The files [`write_sweep`] writes, in the order it writes them.
pub const OUTPUT_FILES: [&str; 3] = ["sweep.csv", "sweep.md", "sweep.png"];

/// Writes `sweep` into `directory` (created if missing): [`OUTPUT_FILES`]. The plot and both texts are
/// made first; each file is then replaced atomically, so none is ever half-written.
///
/// # Errors
///
/// [`SweepError::Plot`], [`SweepError::Io`] (the directory or a text file), [`SweepError::Png`].
pub fn write_sweep(directory: &Path, sweep: &Sweep) -> Result<(), SweepError> {
    let (picture, axes) = plot(sweep)?;
    let csv = csv_text(sweep);
    let markdown = markdown_text(sweep, Some(&axes));
    std::fs::create_dir_all(directory).map_err(|source| SweepError::Io {
        path: directory.to_path_buf(),
        source,
    })?;
    for (name, text) in [(OUTPUT_FILES[0], &csv), (OUTPUT_FILES[1], &markdown)] {
        let path = directory.join(name);
        write_atomically::<std::io::Error>(&path, |w| w.write_all(text.as_bytes()))
            .map_err(|source| SweepError::Io { path, source })?;
    }
    write_png(&directory.join(OUTPUT_FILES[2]), &LdrImage::Rgb8(picture))?;
    Ok(())
}
