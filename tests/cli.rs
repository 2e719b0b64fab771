//! The `prism` binary: scene-file errors name file, line and column and exit non-zero without a panic or a
//! left-over output file; render → EXR → tonemap → PNG works end to end; `trace` prints the tree; `compare`
//! measures rendered EXRs against each other, with its exit codes, errors and heatmap; `--wavelengths`
//! sets the hero wavelengths of spectral renders, is recorded and counted, and is refused where it cannot
//! apply.

mod common;

use std::path::{Path, PathBuf};

use common::{prism, render_to, scratch, utf8};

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
        let out = render_to(&path, &output_path, &["--quiet"]);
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
fn output_names_that_would_lose_work_are_refused() {
    let dir = scratch("names");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, GOOD).expect("scene");
    let exr = dir.join("kept.exr");
    let first = render_to(&scene, &exr, &["--quiet"]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let rendered = std::fs::read(&exr).expect("the first render");
    std::fs::create_dir(dir.join("sub")).expect("a folder");
    // The preview naming the EXR itself, the EXR named as a PNG, and a tonemap onto its own input: each
    // is refused before anything is written, and the earlier render is untouched.
    let failures = [
        render_to(&scene, &exr, &["--quiet", "--preview", utf8(&exr)]),
        // The same file through a detour: into a folder and back out.
        render_to(
            &scene,
            &exr,
            &["--quiet", "--preview", utf8(&dir.join("sub/../kept.exr"))],
        ),
        render_to(&scene, &dir.join("render.png"), &["--quiet"]),
        prism(&["tonemap", utf8(&exr), "-o", utf8(&exr)]),
    ];
    for (index, (out, needle)) in failures
        .iter()
        .zip([
            "names the output EXR itself",
            "names the output EXR itself",
            "--preview",
            "names the input EXR itself",
        ])
        .enumerate()
    {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "case {index} should fail");
        assert!(stderr.contains(needle), "case {index}: {stderr}");
        assert!(!stderr.contains("panicked"), "case {index}: {stderr}");
    }
    assert!(!dir.join("render.png").exists());
    assert_eq!(std::fs::read(&exr).expect("still there"), rendered);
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
    let out = render_to(&path, &dir.join("m.exr"), &["--quiet"]);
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
    let out = render_to(
        &scene,
        &exr,
        &[
            "--preview",
            utf8(&preview),
            "--spp",
            "2",
            "--threads",
            "2",
            "--quiet",
        ],
    );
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

/// Renders `scene` (TOML text) at `width`×`height` with 2 samples per pixel into `exr`, with extra flags.
fn render_exr(dir: &Path, name: &str, scene: &str, size: (u32, u32), extra: &[&str]) -> PathBuf {
    let scene_path = dir.join(format!("{name}.toml"));
    std::fs::write(&scene_path, scene).expect("scene");
    let exr = dir.join(format!("{name}.exr"));
    let (width, height) = (size.0.to_string(), size.1.to_string());
    let mut flags = vec![
        "--width",
        &width,
        "--height",
        &height,
        "--spp",
        "2",
        "--threads",
        "2",
        "--quiet",
    ];
    flags.extend_from_slice(extra);
    let out = render_to(&scene_path, &exr, &flags);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exr
}

/// Renders the scene file `scene` at `size` with one sample per pixel into `out`, asserting success and that
/// the image was written.
fn render_file(scene: &str, out: &Path, size: (u32, u32)) {
    let (width, height) = (size.0.to_string(), size.1.to_string());
    let output = prism(&[
        "render",
        scene,
        "-o",
        out.to_str().expect("utf-8"),
        "--spp",
        "1",
        "--width",
        &width,
        "--height",
        &height,
        "-q",
    ]);
    assert!(
        output.status.success(),
        "{scene}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(out.is_file(), "{scene}");
}

/// The number after `"key": ` in `json`.
fn json_value(json: &str, key: &str) -> f64 {
    let needle = format!("\"{key}\": ");
    let start = json
        .find(&needle)
        .unwrap_or_else(|| panic!("no {key} in {json}"))
        + needle.len();
    let text: String = json[start..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | 'e' | 'E' | '+'))
        .collect();
    text.parse()
        .unwrap_or_else(|_| panic!("{key} is not a number in {json}"))
}

#[test]
fn compare_rendered_images() {
    let dir = scratch("compare");
    let reference = render_exr(&dir, "reference", GOOD, (16, 12), &[]);
    // Ten percent more light: every pixel (black background, one light) scales by 1.1.
    let brighter = GOOD.replacen("intensity = 10", "intensity = 11", 1);
    let test = render_exr(&dir, "brighter", &brighter, (16, 12), &[]);
    let half = render_exr(&dir, "half", GOOD, (16, 12), &["--half"]);
    let small = render_exr(&dir, "small", GOOD, (8, 6), &[]);
    let path = |p: &PathBuf| p.to_str().expect("utf-8").to_owned();
    let (reference, test, half, small) = (path(&reference), path(&test), path(&half), path(&small));

    // An image against itself: all zero, exit 0 even with --max-relmae 0.
    let out = prism(&["compare", &reference, &reference, "--max-relmae", "0"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("relMAE       0 "), "{stdout}");
    assert!(stdout.contains("ε = 1e-2"), "{stdout}");

    // The brighter render: relMAE 0.1 and channel ratios 1.1, as JSON.
    let out = prism(&["compare", &test, &reference, "--json"]);
    let json = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{json}");
    assert!((json_value(&json, "relmae") - 0.1).abs() < 1e-5, "{json}");
    for channel in ["R", "G", "B"] {
        assert!((json_value(&json, channel) - 1.1).abs() < 1e-5, "{json}");
    }
    assert_eq!(json_value(&json, "compared_pixels"), 192.0);
    assert_eq!(json_value(&json, "relmse_epsilon"), 0.01);

    // --max-relmae: over the limit exits 1 with a message, under it exits 0.
    let out = prism(&["compare", &test, &reference, "--max-relmae", "0.05"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("exceeds --max-relmae 0.05"), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("relMAE"));
    let out = prism(&["compare", &test, &reference, "--max-relmae", "0.2"]);
    assert_eq!(out.status.code(), Some(0));

    // A half-float file reads and compares against the float one (half rounding only).
    let out = prism(&[
        "compare",
        &half,
        &reference,
        "--json",
        "--max-relmae",
        "1e-3",
    ]);
    let json = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{json}");
    assert!(json_value(&json, "relmae") > 0.0, "{json}");

    // Different sizes: both sizes named, non-zero exit, no panic.
    let out = prism(&["compare", &small, &reference]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("8×6") && stderr.contains("16×12") && !stderr.contains("panicked"),
        "{stderr}"
    );

    // A missing file is named.
    let missing = dir.join("missing.exr");
    let out = prism(&["compare", &reference, missing.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.exr"));

    // --heatmap writes a PNG at the compared resolution and prints its scale.
    let heatmap = dir.join("heatmap.png");
    let out = prism(&[
        "compare",
        &test,
        &reference,
        "--downsample",
        "2",
        "--heatmap",
        heatmap.to_str().expect("utf-8"),
        "--heatmap-max",
        "0.2",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("8×6 pixels, 2×2 box-filtered from 16×12"),
        "{stdout}"
    );
    assert!(stdout.contains("to 0.2 (yellow)"), "{stdout}");
    let picture = image::open(&heatmap).expect("heatmap is a PNG");
    assert_eq!((picture.width(), picture.height()), (8, 6));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());

    // Bad flags are errors, and --help states the relMSE ε.
    let out = prism(&["compare", &test, &reference, "--downsample", "0"]);
    assert!(!out.status.success());
    let out = prism(&["compare", &test, &reference, "--tolerance=-1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tolerance must be"));
    let out = prism(&["compare", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("ε = 1e-2") && help.contains("--max-relmae"),
        "{help}"
    );
}

#[test]
fn povray_scenes_render_and_export() {
    let dir = scratch("povray");
    // A .pov scene renders directly.
    let scene = dir.join("ball.pov");
    std::fs::write(
        &scene,
        "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\ncamera { location <0, 0, -5> look_at 0 }\n\
         light_source { <2, 4, -5> color rgb 1 }\nsphere { 0, 1 pigment { color rgb <1, 0.5, 0.2> } }\n",
    )
    .expect("write scene");
    let exr = dir.join("ball.exr");
    let out = render_to(
        &scene,
        &exr,
        &["--width", "32", "--height", "24", "--spp", "1", "--quiet"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(exr.exists());
    // Bad SDL: a located error, non-zero exit, no output, no panic.
    let bad = dir.join("bad.pov");
    std::fs::write(
        &bad,
        "sphere { 0, 1 }\nsphere { 0, 1 normal { bumps 0.5 } }\n",
    )
    .expect("write");
    let bad_exr = dir.join("bad.exr");
    let out = render_to(&bad, &bad_exr, &["--quiet"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("bad.pov:2:15") && stderr.contains("normal"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!bad_exr.exists());
    // Export a TOML scene to POV-Ray, then render the export.
    let toml_scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted.toml");
    let exported = dir.join("whitted.pov");
    let out = prism(&[
        "export",
        toml_scene.to_str().expect("utf-8 path"),
        "--to",
        "pov",
        "-o",
        exported.to_str().expect("utf-8 path"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&exported).expect("exported");
    assert!(
        text.contains("#version 3.7;") && text.contains("camera {"),
        "{text}"
    );
    let out = render_to(
        &exported,
        &exr,
        &["--width", "32", "--height", "24", "--spp", "1", "--quiet"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A scene POV-Ray cannot express is refused and nothing is written.
    let physical = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/physical.toml");
    let refused = dir.join("physical.pov");
    let out = prism(&[
        "export",
        physical.to_str().expect("utf-8 path"),
        "--to",
        "pov",
        "-o",
        refused.to_str().expect("utf-8 path"),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot export to POV-Ray"));
    assert!(!refused.exists());
}

#[test]
fn mitsuba_scenes_render_or_name_what_is_not_supported() {
    let dir = scratch("mitsuba");
    let out = dir.join("exact.exr");
    render_file("scenes/mitsuba/ray-tree-exact.xml", &out, (40, 30));
    // The Cornell box (area light) renders with the path tracer.
    let out = dir.join("cornell.exr");
    render_file("scenes/mitsuba/cornell-box.xml", &out, (32, 32));
    // Glass (thindielectric, twosided) and textures render.
    for name in ["glass", "textures"] {
        let out = dir.join(format!("{name}.exr"));
        let scene = format!("scenes/mitsuba/{name}.xml");
        render_file(&scene, &out, (32, 24));
    }
    // What the importer does not convert yet is named with its place, and nothing is written.
    let rough = dir.join("rough.xml");
    std::fs::write(
        &rough,
        "<scene version=\"3.0.0\">\n  <sensor type=\"perspective\"/>\n  <shape type=\"cube\"><bsdf type=\"roughconductor\">\n    <texture name=\"alpha\" type=\"checkerboard\"/></bsdf></shape>\n</scene>\n",
    )
    .expect("write");
    let out = dir.join("rough.exr");
    let output = render_to(&rough, &out, &[]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("rough.xml:4:5: not supported yet: a texture as alpha_u (at 3:22)"),
        "{stderr}"
    );
    assert!(!out.exists());
    let bad = dir.join("bad.xml");
    std::fs::write(
        &bad,
        "<scene version=\"3.0.0\">\n  <shape type=\"cube\" size=\"2\"/>\n</scene>\n",
    )
    .expect("write");
    let output = prism(&["render", bad.to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("bad.xml:2:22: unexpected attribute 'size' in <shape>"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn aovs_none_writes_the_same_beauty_and_a_bad_list_fails_without_output() {
    let dir = scratch("aovs");
    let full = render_exr(&dir, "full", GOOD, (16, 12), &[]);
    let beauty = render_exr(&dir, "beauty", GOOD, (16, 12), &["--aovs", "none"]);
    let read = |path: &Path| prism::output::exr_read::read_rgba(path).expect("readable");
    assert_eq!(read(&full).pixels, read(&beauty).pixels);
    let (full_size, beauty_size) = (
        std::fs::metadata(&full).expect("full").len(),
        std::fs::metadata(&beauty).expect("beauty").len(),
    );
    assert!(
        beauty_size < full_size,
        "{beauty_size} vs {full_size} bytes"
    );
    let scene = dir.join("full.toml");
    let missing = dir.join("never.exr");
    let out = render_to(&scene, &missing, &["--aovs", "albedo,normals", "--quiet"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unknown AOV 'normals'"), "{stderr}");
    assert!(!missing.exists());
}

/// `prism trace` follows a tree twenty thousand levels deep (two facing emitting mirrors) without running out of
/// stack, and prints every level.
#[test]
fn trace_prints_a_tree_thousands_of_levels_deep() {
    let dir = scratch("deep-trace");
    let scene = dir.join("mirrors.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov = 0.01\nwidth = 2\nheight = 2\n\
         [render]\nspp = 1\nmax_depth = 20000\ncutoff = 0\n\
         [material.m.classic]\npigment = { color = 1 }\nambient = 0\ndiffuse = 0\nemission = 0.01\n\
         reflection = { max = 0.999 }\n\
         [[plane]]\nnormal = [0, 0, 1]\noffset = -1\nmaterial = \"m\"\n\
         [[plane]]\nnormal = [0, 0, -1]\noffset = -1\nmaterial = \"m\"\n",
    )
    .expect("scene");
    let out = prism(&["trace", scene.to_str().expect("utf-8"), "--pixel", "0,0"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(" depth 5000 "),
        "the deepest level is printed"
    );
    assert!(stdout.contains(" depth 4999 "));
}

/// The text value of the EXR attribute `name` in the file at `path`, read from its bytes (`name\0`,
/// `string\0`, the size as a little-endian i32, then the value).
fn text_attribute(path: &Path, name: &str) -> String {
    let bytes = std::fs::read(path).expect("EXR written");
    let key = format!("{name}\0string\0");
    let at = bytes
        .windows(key.len())
        .position(|w| w == key.as_bytes())
        .unwrap_or_else(|| panic!("no {name} attribute"))
        + key.len();
    let size = i32::from_le_bytes(bytes[at..at + 4].try_into().expect("four bytes")) as usize;
    String::from_utf8_lossy(&bytes[at + 4..at + 4 + size]).into_owned()
}

#[test]
fn the_wavelengths_flag_sets_records_and_counts_the_hero_wavelengths() {
    let dir = scratch("wavelengths");
    let gold = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/gold-colour-noise.toml"
    );
    let whitted = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/whitted.toml");
    let exr = dir.join("out.exr");
    let exr_text = exr.to_str().expect("utf-8 path");
    let stats = dir.join("stats.json");
    let stats_text = stats.to_str().expect("utf-8 path");
    let small = ["--width", "8", "--height", "6", "--spp", "1", "--quiet"];
    for count in ["1", "2", "4", "8"] {
        let mut args = vec!["render", gold, "-o", exr_text, "--stats-json", stats_text];
        args.extend_from_slice(&small);
        args.extend_from_slice(&["--wavelengths", count]);
        let output = prism(&args);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert_eq!(text_attribute(&exr, "prismWavelengths"), count);
        assert_eq!(text_attribute(&exr, "prismRadianceMode"), "spectral");
        // One primary ray per camera sample, each carrying `count` wavelengths.
        let json = std::fs::read_to_string(&stats).expect("stats written");
        let expected: f64 = count.parse::<f64>().expect("a count") * 48.0;
        assert_eq!(json_value(&json, "traced"), expected, "{json}");
    }
    // The default is four; an RGB render carries none and says so.
    let mut args = vec!["render", gold, "-o", exr_text];
    args.extend_from_slice(&small);
    assert!(prism(&args).status.success());
    assert_eq!(text_attribute(&exr, "prismWavelengths"), "4");
    let mut args = vec!["render", whitted, "-o", exr_text, "--wavelengths", "8"];
    args.extend_from_slice(&small);
    let output = prism(&args);
    assert!(output.status.success());
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("--wavelengths 8 has no effect"),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(text_attribute(&exr, "prismWavelengths"), "0");
    assert_eq!(text_attribute(&exr, "prismRadianceMode"), "rgb");
    // whitted's blue background is part of the image: its alpha is 1 throughout, and the file says so.
    assert!(text_attribute(&exr, "prismAlpha").starts_with("opaque"));
    // Counts prism is not compiled for, and RGB forced with a count, are errors that write nothing.
    let refused = dir.join("refused.exr");
    let refused_text = refused.to_str().expect("utf-8 path");
    for (extra, message) in [
        (
            &["--wavelengths", "3"][..],
            "--wavelengths must be one of 1, 2, 4, 8",
        ),
        (
            &["--wavelengths", "0"][..],
            "--wavelengths must be one of 1, 2, 4, 8",
        ),
        (
            &["--wavelengths", "2", "--spectral", "off"][..],
            "leave out --spectral off",
        ),
    ] {
        let mut args = vec!["render", gold, "-o", refused_text];
        args.extend_from_slice(&small);
        args.extend_from_slice(extra);
        let output = prism(&args);
        assert!(!output.status.success(), "{extra:?} must fail");
        assert!(
            String::from_utf8_lossy(&output.stderr).contains(message),
            "{extra:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(!refused.exists());
    }
    // `trace` follows the count too.
    let output = prism(&["trace", gold, "--pixel", "16,12", "--wavelengths", "1"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn thread_counts_of_zero_or_past_the_limit_are_refused_without_output() {
    let dir = scratch("threads");
    let out = dir.join("never.exr");
    let out_text = utf8(&out);
    for (threads, message) in [
        ("0", "--threads must be at least 1"),
        (
            "1025",
            "--threads 1025 is more than prism starts (at most 1024)",
        ),
    ] {
        let output = prism(&[
            "render",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/whitted.toml"),
            "-o",
            out_text,
            "--width",
            "8",
            "--height",
            "6",
            "--threads",
            threads,
        ]);
        assert!(!output.status.success(), "--threads {threads} must fail");
        assert!(
            String::from_utf8_lossy(&output.stderr).contains(message),
            "--threads {threads}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(!out.exists());
    }
}
