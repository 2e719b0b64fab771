//! Interrupting a render keeps what it computed: after SIGINT, `prism render` finishes the tiles in flight,
//! writes them to the EXR (marked incomplete) and exits with status 130.

#[cfg(unix)]
#[test]
fn sigint_writes_the_finished_tiles_and_exits_130() {
    // Far more samples than can finish before the interrupt.
    interrupt_render("uniform", &["--spp", "5000"]);
}

/// The same under adaptive sampling (a target no edge pixel reaches before its 4096 samples), which
/// also keeps its sample counts: zero where no tile ran.
#[cfg(unix)]
#[test]
fn sigint_during_an_adaptive_render_keeps_the_finished_tiles() {
    use exr::prelude::*;
    let image = interrupt_render("adaptive", &["--target-error", "1e-4", "--spp", "4096"]);
    let counts = image.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "samples.count")
        .expect("samples.count channel");
    let FlatSamples::U32(counts) = &counts.sample_data else {
        panic!("unsigned sample counts expected")
    };
    assert!(counts.contains(&0) && counts.iter().any(|&n| n >= 16));
}

/// Renders scenes/whitted.toml with `extra` arguments, interrupts it after 1.5 s and checks the partial
/// EXR; returns it.
#[cfg(unix)]
fn interrupt_render(
    name: &str,
    extra: &[&str],
) -> exr::prelude::Image<exr::prelude::Layers<exr::prelude::AnyChannels<exr::prelude::FlatSamples>>>
{
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    use exr::meta::attribute::{AttributeValue, Text};
    use exr::prelude::*;

    // Removed when dropped, on return or on a failed assertion.
    let dir = tempfile::Builder::new()
        .prefix(&format!("prism-interrupt-{name}-"))
        .tempdir()
        .expect("dir");
    let output = dir.path().join("partial.exr");
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted.toml");
    let child = Command::new(env!("CARGO_BIN_EXE_prism"))
        .args([
            "render",
            scene.to_str().expect("utf-8"),
            "-o",
            output.to_str().expect("utf-8"),
        ])
        .args([
            "--width",
            "320",
            "--height",
            "240",
            "--threads",
            "2",
            "--quiet",
        ])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("prism starts");
    std::thread::sleep(Duration::from_millis(1500));
    let interrupted_at = Instant::now();
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
    let result = child.wait_with_output().expect("prism exits");
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(130), "{stderr}");
    assert!(
        interrupted_at.elapsed() < Duration::from_secs(60),
        "the render did not stop promptly"
    );
    assert!(stderr.contains("interrupted"), "{stderr}");
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(&output)
        .expect("the partial EXR is complete and readable");
    let layer = &image.layer_data[0];
    assert_eq!(
        layer.attributes.other.get(&Text::from("prismComplete")),
        Some(&AttributeValue::I32(0))
    );
    // The tiles that were in flight when the signal came finished and were kept.
    let red = layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "R")
        .expect("R channel");
    let FlatSamples::F32(values) = &red.sample_data else {
        panic!("float R expected")
    };
    assert!(
        values.iter().any(|&v| v > 0.0),
        "no finished tile was written"
    );
    assert!(
        values.contains(&0.0),
        "the whole image finished; the interrupt came too late to test anything"
    );
    image
}
