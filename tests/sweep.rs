//! `prism sweep` end to end through the binary: a tiny path-traced ladder writes the three files with the
//! documented CSV columns, one row per value, and its error falls as samples grow; a wavelengths ladder
//! renders spectrally and its colour noise falls as samples carry more wavelengths; bad requests fail with
//! a clear message, a non-zero status and no files.

mod common;

use std::path::{Path, PathBuf};

use common::{prism, scratch, stderr, utf8};

/// A diffuse floor and sphere under a spherical area light: path traced, so each pixel's estimate is
/// noisy and its error falls with the samples.
const SCENE: &str = "[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
width = 48
height = 32

[render]
integrator = \"path\"
max_depth = 3

[material.grey.lambertian]
albedo = { color = 0.6 }

[material.lamp.lambertian]
albedo = { color = 0.0 }

[[plane]]
normal = [0, 1, 0]
material = \"grey\"

[[sphere]]
center = [0, 0.5, 0]
radius = 0.5
material = \"grey\"

[[sphere]]
center = [1.2, 2.0, 0.5]
radius = 0.4
material = \"lamp\"
emission = [4, 4, 4]
";

fn write_scene(dir: &Path) -> PathBuf {
    let path = dir.join("scene.toml");
    std::fs::write(&path, SCENE).expect("write scene");
    path
}

/// A scene file under tests/data.
fn test_data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Runs `prism sweep <scene> <settings> --out <out> --quiet`, asserts that it succeeded, and returns the
/// sweep.csv it wrote.
fn sweep(scene: &Path, settings: &[&str], out: &Path) -> String {
    let mut args = vec!["sweep", utf8(scene)];
    args.extend_from_slice(settings);
    args.extend_from_slice(&["--out", utf8(out), "--quiet"]);
    let output = prism(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv")
}

#[test]
fn an_spp_ladder_writes_csv_markdown_and_plot_and_error_falls_with_samples() {
    let dir = scratch("spp");
    let scene = write_scene(&dir);
    let out = dir.join("out");
    let csv = sweep(
        &scene,
        &["--vary", "spp", "--values", "1,4,32", "--converged", "512"],
        &out,
    );
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header, prism::sweep::table::CSV_COLUMNS);
    let column = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .expect("column present")
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "one row per value:\n{csv}");
    let spp: Vec<&str> = rows.iter().map(|r| r[column("spp")]).collect();
    assert_eq!(spp, ["1", "4", "32"]);
    let number = |row: &Vec<&str>, name: &str| -> f64 {
        row[column(name)].parse().expect("a number in the column")
    };
    let relmse: Vec<f64> = rows.iter().map(|r| number(r, "relmse")).collect();
    let relmae: Vec<f64> = rows.iter().map(|r| number(r, "relmae")).collect();
    // relMAE falls steadily (about as 1/√spp); relMSE, a mean of squares, is heavy-tailed on so few
    // pixels (one firefly moves it), so only its fall over the whole ladder is held.
    assert!(
        relmae[0] > 1.5 * relmae[1] && relmae[1] > 1.5 * relmae[2],
        "relMAE must fall with spp: {relmae:?}"
    );
    assert!(
        relmse[0] > 4.0 * relmse[2],
        "relMSE must fall from 1 to 32 spp: {relmse:?}"
    );
    for row in &rows {
        assert!(number(row, "wall_seconds") > 0.0);
        assert!(number(row, "cpu_seconds") >= 0.0);
        assert_eq!(row[column("integrator")], "path");
        assert!(["true", "false"].contains(&row[column("pareto")]));
    }
    // More samples cost more and err less here, so the most accurate point is on the front.
    assert_eq!(rows[2][column("pareto")], "true");
    assert!(csv.contains("converged render (512 spp"));
    let markdown = std::fs::read_to_string(out.join("sweep.md")).expect("sweep.md");
    assert!(markdown.contains("| spp | integrator |"), "{markdown}");
    assert!(markdown.contains("Reference: prism's converged render"));
    let png = std::fs::read(out.join("sweep.png")).expect("sweep.png");
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn a_cutoff_ladder_saves_rays_against_the_untruncated_tree_within_its_bound() {
    let dir = scratch("cutoff");
    let scene = test_data("mirror-corridor.toml");
    let out = dir.join("out");
    let csv = sweep(
        &scene,
        &[
            "--vary",
            "cutoff",
            "--values",
            "0,0.01,0.1",
            "--cutoff-rule",
            "contribution",
            "--converged",
            "1",
            "--count-rays",
        ],
        &out,
    );
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).expect("column");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let rays: Vec<u64> = rows
        .iter()
        .map(|r| r[column("rays")].parse().expect("rays counted"))
        .collect();
    let relmae: Vec<f64> = rows
        .iter()
        .map(|r| r[column("relmae")].parse().expect("a number"))
        .collect();
    // Cutoff 0 is the reference itself (the untruncated tree, same seed and spp).
    assert_eq!(relmae[0], 0.0, "{csv}");
    assert!(
        rays[0] > rays[1] && rays[1] > rays[2],
        "rays must fall: {rays:?}"
    );
    assert!(
        relmae[2] > 0.0,
        "cutoff 0.1 must prune something visible: {relmae:?}"
    );
    assert!(
        rows.iter()
            .all(|r| r[column("cutoff_rule")] == "contribution")
    );
    assert!(rows.iter().all(|r| r[column("integrator")] == "ray_tree"));
    let markdown = std::fs::read_to_string(out.join("sweep.md")).expect("sweep.md");
    assert!(
        markdown.contains("bound of the radiance any ray can return"),
        "{markdown}"
    );
}

/// The CSV's rows as fields, and the index of each named column.
/// A CSV line's fields, a quoted field (the reference's description may hold commas) kept whole with
/// its quotes.
fn csv_fields(line: &str) -> Vec<&str> {
    let (mut fields, mut start, mut quoted) = (Vec::new(), 0, false);
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                fields.push(&line[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    fields.push(&line[start..]);
    fields
}

fn csv_rows(csv: &str) -> (Vec<Vec<&str>>, impl Fn(&str) -> usize + '_) {
    let mut lines = csv.lines();
    let header: Vec<&str> = csv_fields(lines.next().expect("header"));
    let rows = lines.map(csv_fields).collect();
    let column = move |name: &str| header.iter().position(|c| *c == name).expect("column");
    (rows, column)
}

#[test]
fn a_wavelengths_ladder_renders_spectrally_and_colour_noise_falls_with_more_wavelengths() {
    let dir = scratch("wavelengths");
    // A gold sphere (measured Au: the plan renders it spectrally) on a saturated red floor before a blue
    // sky, with the ray tree: deterministic per wavelength, so its only noise is the colour noise of the
    // wavelengths each sample draws.
    let scene = test_data("gold-colour-noise.toml");
    let out = dir.join("out");
    let csv = sweep(
        &scene,
        &[
            "--vary",
            "wavelengths",
            "--values",
            "1,2,4,8",
            "--converged",
            "64",
        ],
        &out,
    );
    let (rows, column) = csv_rows(&csv);
    assert_eq!(rows.len(), 4, "one row per value:\n{csv}");
    let wavelengths: Vec<&str> = rows.iter().map(|r| r[column("wavelengths")]).collect();
    assert_eq!(wavelengths, ["1", "2", "4", "8"]);
    assert!(rows.iter().all(|r| r[column("radiance")] == "spectral"));
    assert!(rows.iter().all(|r| r[column("spp")] == "4"));
    let relmse: Vec<f64> = rows
        .iter()
        .map(|r| r[column("relmse")].parse().expect("a number"))
        .collect();
    // At equal spp, each doubling of the wavelengths per sample cuts the colour noise by more than half
    // (measured: relMSE 0.96, 0.34, 0.028, 0.0066; stratified wavelengths do better than 1/N).
    for pair in relmse.windows(2) {
        assert!(pair[0] > 2.0 * pair[1], "relMSE must fall: {relmse:?}");
    }
    assert!(csv.contains("8 wavelengths per sample"), "{csv}");
    let markdown = std::fs::read_to_string(out.join("sweep.md")).expect("sweep.md");
    assert!(
        markdown.contains("| wavelengths | integrator |"),
        "{markdown}"
    );

    // A scene the plan renders in RGB (grey diffuse surfaces) is swept in spectral radiance all the same.
    let rgb_scene = write_scene(&dir);
    let out = dir.join("out-rgb");
    let csv = sweep(
        &rgb_scene,
        &[
            "--vary",
            "wavelengths",
            "--values",
            "1,8",
            "--spp",
            "1",
            "--converged",
            "2",
        ],
        &out,
    );
    let (rows, column) = csv_rows(&csv);
    assert!(
        rows.iter().all(|r| r[column("radiance")] == "spectral"),
        "{csv}"
    );
}

#[test]
fn bad_requests_fail_clearly_and_write_nothing() {
    let dir = scratch("errors");
    let scene = write_scene(&dir);
    let scene = utf8(&scene);
    let out = dir.join("out");
    let out_text = utf8(&out);
    let run = |extra: &[&str]| {
        let mut args = vec!["sweep", scene, "--out", out_text];
        args.extend_from_slice(extra);
        prism(&args)
    };
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "--vary",
                "wavelengths",
                "--values",
                "1,3",
                "--converged",
                "4",
            ],
            "'3' is not a valid wavelengths: expected one of 1, 2, 4, 8",
        ),
        (
            &[
                "--vary",
                "wavelengths",
                "--values",
                "1,2",
                "--converged",
                "4",
                "--spectral",
                "off",
            ],
            "cannot vary wavelengths in RGB radiance",
        ),
        (
            &["--vary", "colour", "--values", "1", "--converged", "4"],
            "unknown setting; can vary: spp, max-depth, cutoff, wavelengths",
        ),
        (
            &["--vary", "spp", "--values", "1,0", "--converged", "4"],
            "'0' is not a valid spp",
        ),
        (
            &["--vary", "cutoff", "--values", "-0.5", "--converged", "4"],
            "'-0.5' is not a valid cutoff",
        ),
        // The reference is 320×240; the scene renders 48×32.
        (
            &[
                "--vary",
                "spp",
                "--values",
                "1",
                "--reference",
                concat!(env!("CARGO_MANIFEST_DIR"), "/reference/povray/whitted.exr"),
            ],
            "is 320×240 pixels but the sweep renders 48×32",
        ),
    ];
    for (extra, message) in cases {
        let output = run(extra);
        assert!(!output.status.success(), "{extra:?} must fail");
        assert!(
            stderr(&output).contains(message),
            "{extra:?}: expected '{message}' in: {}",
            stderr(&output)
        );
        assert!(!out.exists(), "{extra:?} must write nothing");
    }
}
