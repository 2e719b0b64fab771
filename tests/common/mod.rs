//! Scaffolding shared by the integration tests (`mod common;` in each file that uses it): running the
//! `prism` binary, a fresh scratch directory, and rendering a built scene with default options.
//!
//! Each test file is its own crate and uses only some of these, hence the crate-wide `dead_code` allow.
#![allow(dead_code)]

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

/// An empty directory `prism-<test file>-<pid>-<name>` under the system's temporary directory (whatever
/// an earlier run left there is removed first).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "prism-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Renders a built `scene` in `mode` with its own integrator and default options (all threads, no progress,
/// no cancel), asserting that the render completed with no non-finite samples.
pub fn render_scene(scene: &Scene, mode: RadianceMode) -> FrameBuffer {
    let options = RenderOptions {
        threads: None,
        progress: false,
        cancel: None,
    };
    let result = mode
        .render(scene, &Integrator::for_scene(scene), &options)
        .expect("renders");
    assert!(result.stats.complete());
    assert_eq!(result.stats.non_finite_samples, 0);
    result.framebuffer
}
