//! Scaffolding shared by the integration tests (`mod common;` in each file that uses it): running the
//! `prism` binary, a fresh scratch directory (removed when the test ends, pass or panic), and rendering a
//! built scene with default options.
//!
//! Each test file is its own crate and uses only some of these, hence the crate-wide `dead_code` allow.
#![allow(dead_code)]

use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use prism::film::FrameBuffer;
use prism::integrators::Integrator;
use prism::radiance_mode::RadianceMode;
use prism::render::RenderOptions;
use prism::scene::Scene;

/// Runs the `prism` binary with `args` and collects its output.
pub fn prism(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(args)
        .output()
        .expect("prism runs")
}

/// `prism render <scene> -o <out>`, then `flags`.
pub fn render_to(scene: &Path, out: &Path, flags: &[&str]) -> Output {
    let mut args = vec!["render", utf8(scene), "-o", utf8(out)];
    args.extend_from_slice(flags);
    prism(&args)
}

/// A path as the `&str` a command line takes.
pub fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// A command's standard error as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// An empty directory `prism-<test file>-<name>-<random>` under the system's temporary directory, removed
/// with everything in it when this guard is dropped: at the end of the test, whether it passes or panics.
/// It derefs to its path, so `dir.join(..)` and `&dir` as a `&Path` work; keep it in a named binding for
/// as long as the directory is used (`scratch(..).join(..)` alone would remove it at once).
pub struct Scratch(tempfile::TempDir);

impl Scratch {
    /// The path `name` inside this directory, as a guard that keeps the directory: for a helper that
    /// writes one file and hands back its path.
    pub fn file(self, name: impl AsRef<Path>) -> ScratchFile {
        let path = self.join(name);
        ScratchFile {
            path,
            _directory: self,
        }
    }
}

impl Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self
    }
}

/// A path inside its own [`Scratch`] directory, which is removed when this is dropped. It derefs to the
/// path.
pub struct ScratchFile {
    path: PathBuf,
    _directory: Scratch,
}

impl Deref for ScratchFile {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for ScratchFile {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

/// A fresh, empty [`Scratch`] directory for the test's `name`.
pub fn scratch(name: &str) -> Scratch {
    let directory = tempfile::Builder::new()
        .prefix(&format!("prism-{}-{name}-", env!("CARGO_CRATE_NAME")))
        .tempdir()
        .expect("scratch dir");
    Scratch(directory)
}

/// Renders a built `scene` in `mode` with its own integrator and default options (all threads, no progress,
/// no cancel), asserting that the render completed with no non-finite samples.
pub fn render_scene(scene: &Scene, mode: RadianceMode) -> FrameBuffer {
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
        aovs: prism::film::aov_selection::AovSelection::ALL,
    };
    let result = mode
        .render(scene, &Integrator::for_scene(scene), &options)
        .expect("renders");
    assert!(result.stats.complete());
    assert_eq!(result.stats.non_finite_samples, 0);
    result.framebuffer
}
