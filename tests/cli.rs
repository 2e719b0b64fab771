//! The `prism` binary: scene-file errors name file, line and column and exit non-zero without a panic or a
//! left-over output file; render → EXR → tonemap → PNG works end to end; `trace` prints the tree.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn prism(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(args)
        .output()
        .expect("prism runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

const GOOD: &str = "[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
width = 16
height = 12

[material.m.lambertian]
albedo = { color = 0.5 }

[[sphere]]
center = [0, 0, 0]
radius = 1
material = \"m\"

[[point_light]]
position = [0, 3, 5]
intensity = 10
";

#[test]
fn bad_scenes_report_file_line_and_column() {
    let dir = scratch("bad");
    let cases = [
        ("radius = 1", "radius = -2", 12, "positive"),
        ("radius = 1", "radius = 1\ncolour = 3", 13, "unknown field"),
        ("radius = 1", "radius = \"one\"", 12, "invalid type"),
        ("center = [0, 0, 0]", "center = [0, nan, 0]", 11, "finite"),
        (
            "look_at = [0, 0, 0]",
            "look_at = [0, 0, 0]\nup = [0, 0, 0]",
            4,
            "non-zero",
        ),
        (
            "material = \"m\"",
            "material = \"missing\"",
            13,
            "unknown material",
        ),
        ("width = 16", "width = 0", 4, "at least 1"),
        ("[[point_light]]", "[[point_light]\n", 15, ""),
    ];
    for (index, (from, to, line, needle)) in cases.iter().enumerate() {
        let path = dir.join(format!("case{index}.toml"));
        std::fs::write(&path, GOOD.replacen(from, to, 1)).expect("write scene");
        let output_path = dir.join(format!("case{index}.exr"));
        let out = prism(&[
            "render",
            path.to_str().expect("utf-8"),
            "-o",
            output_path.to_str().expect("utf-8"),
            "--quiet",
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "case {index} should fail: {stderr}");
        assert!(
            !stderr.contains("panicked"),
            "case {index} panicked: {stderr}"
        );
        let located = format!("case{index}.toml:{line}:");
        assert!(
            stderr.contains(&located),
            "case {index}: expected '{located}' in: {stderr}"
        );
        assert!(
            stderr.contains(needle),
            "case {index}: expected '{needle}' in: {stderr}"
        );
        assert!(!output_path.exists(), "case {index} left an output file");
    }
    let missing = prism(&["render", "no/such/scene.toml", "--quiet"]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no/such/scene.toml"));
    let unsupported = prism(&["render", "scene.obj", "--quiet"]);
    assert!(String::from_utf8_lossy(&unsupported.stderr).contains("unsupported scene format"));
}

#[test]
fn bad_mesh_file_names_its_own_line() {
    let dir = scratch("mesh");
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").expect("obj");
    let scene = GOOD.replacen(
        "[[sphere]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"",
        "[[mesh]]\nfile = \"bad.obj\"\nmaterial = \"m\"",
        1,
    );
    let path = dir.join("mesh.toml");
    std::fs::write(&path, scene).expect("scene");
    let out = prism(&[
        "render",
        path.to_str().expect("utf-8"),
        "-o",
        dir.join("m.exr").to_str().expect("utf-8"),
        "--quiet",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("bad.obj:4:7:") && stderr.contains("out of range"),
        "{stderr}"
    );
}

#[test]
fn render_then_tonemap_then_trace() {
    let dir = scratch("ok");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, GOOD).expect("scene");
    let exr = dir.join("out.exr");
    let preview = dir.join("preview.png");
    let out = prism(&[
        "render",
        scene.to_str().expect("utf-8"),
        "-o",
        exr.to_str().expect("utf-8"),
        "--preview",
        preview.to_str().expect("utf-8"),
        "--spp",
        "2",
        "--threads",
        "2",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(exr.exists() && preview.exists());
    let png = dir.join("tonemapped.png");
    for operator in ["clamp", "reinhard", "aces", "agx", "neutral"] {
        let out = prism(&[
            "tonemap",
            exr.to_str().expect("utf-8"),
            "-o",
            png.to_str().expect("utf-8"),
            "--operator",
            operator,
            "--exposure",
            "0.5",
        ]);
        assert!(
            out.status.success(),
            "{operator}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = prism(&[
        "tonemap",
        exr.to_str().expect("utf-8"),
        "-o",
        png.to_str().expect("utf-8"),
        "--auto-exposure",
        "--bit-depth",
        "16",
    ]);
    assert!(out.status.success());
    // No temporary files are left beside the outputs.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    let out = prism(&["trace", scene.to_str().expect("utf-8"), "--pixel", "8,6"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("primary") && stdout.contains("shadow") && stdout.contains("sphere"),
        "{stdout}"
    );
    let out = prism(&["trace", scene.to_str().expect("utf-8"), "--pixel", "99,6"]);
    assert!(!out.status.success());
    let bad = prism(&[
        "tonemap",
        Path::new("missing.exr").to_str().expect("utf-8"),
        "-o",
        png.to_str().expect("utf-8"),
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("missing.exr"));
}
