//! Integration tests of the `sphwave` command (built with the default `cli` feature).

#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::{BIN, ROOT, default_case, set, sphwave, stderr, write_case};

fn tmp(name: &str) -> PathBuf {
    crate::common::tmp_path("cli", name)
}

/// Runs `sphwave run CASE --out OUT` on a bad case: exit code 2, every `needles` in stderr,
/// nothing under OUT.
fn assert_rejected(name: &str, text: &str, needles: &[&str]) {
    let dir = tmp(name);
    let case = write_case(&dir, text);
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{name}: exit code; stderr:\n{err}"
    );
    for n in needles {
        assert!(err.contains(n), "{name}: stderr should name `{n}`:\n{err}");
    }
    assert!(
        !out.exists(),
        "{name}: --out must not be created on a case error"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn default_run_writes_files_and_a_json_summary() {
    let out = tmp("default-run");
    let o = sphwave(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.4",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
    let particles = v["particles"].as_u64().unwrap();
    assert!(particles > 1000, "{v}");
    assert!(v["steps"].as_u64().unwrap() > 10);
    assert!(v["wall_s"].as_f64().unwrap() > 0.0);
    assert!(v["particle_steps_per_s"].as_f64().unwrap() > 0.0);
    assert!((v["simulated_time"].as_f64().unwrap() - 0.4).abs() < 1e-9);
    // The size estimated before the run: the particles exactly, the steps from CFL h / c0.
    let est = &v["estimate"];
    assert_eq!(est["particles"].as_u64().unwrap(), particles, "{v}");
    let steps = v["steps"].as_u64().unwrap() as f64;
    let ratio = est["steps"].as_u64().unwrap() as f64 / steps;
    assert!(
        (ratio - 1.0).abs() < 0.1,
        "estimated / actual steps {ratio}"
    );
    assert_eq!(v["warnings"], serde_json::json!([]));
    // 0.4 s is shorter than the 3 analysed periods: no per-gauge result, a note instead.
    assert!(v["analysis_note"].is_string());
    let files: Vec<PathBuf> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| PathBuf::from(f.as_str().unwrap()))
        .collect();
    for want in [
        "gauges.csv",
        "vtk/default_0000.vtk",
        "plots/elevation.png",
        "plots/spectrum.png",
    ] {
        let p = out.join(want);
        assert!(files.contains(&p), "{want} listed in {files:?}");
        assert!(std::fs::metadata(&p).unwrap().len() > 0, "{want} written");
    }
    for f in &files {
        assert!(f.exists(), "{} exists", f.display());
    }
    // The gauge CSV: header plus one row per 0.02 s sample from t = 0 to 0.4 s.
    let csv = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap().split(',').count(), 6);
    assert_eq!(lines.count(), 21);
    let png = std::fs::read(out.join("plots/elevation.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_default_case_makes_the_measured_wave_along_the_tank() {
    // The whole default run as a new user starts it (8 periods, the last 3 analysed; about
    // 21 s on 2 cores). Measured heights over the target at 0.5 / 1 / 1.25 / 1.5 / 1.75
    // wavelengths: 0.9875 / 0.9814 / 0.9805 / 0.9905 / 0.9660, phase errors +0.015 / +0.017 /
    // +0.026 / +0.015 / -0.020 rad (docs/wave_decay.md, "The defaults"). Margins: 0.01 on the
    // heights (the last change of the wall treatment moved them by up to 0.0015; 0.01 is
    // several times that and a fifth of the 0.05-0.14 by which the former set-up,
    // Wendland C2 with artificial viscosity, read lower) and 0.03 rad on the phases (the same
    // change moved them by up to 0.002 rad; 0.03 is a sixth of the pi/18 target).
    let out = tmp("default-full");
    let o = sphwave(&["run", "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let measured = [
        (0.5, 0.9875, 0.015),
        (1.0, 0.9814, 0.017),
        (1.25, 0.9805, 0.026),
        (1.5, 0.9905, 0.015),
        (1.75, 0.9660, -0.020),
    ];
    let gauges = v["gauges"].as_array().unwrap();
    assert_eq!(gauges.len(), measured.len(), "{v}");
    for (g, (x, amp, phase)) in gauges.iter().zip(measured) {
        assert!(
            (g["x_over_lambda"].as_f64().unwrap() - x).abs() < 1e-9,
            "{g}"
        );
        let a = g["amp_ratio"].as_f64().unwrap();
        assert!((a - amp).abs() < 0.01, "at {x} L: {a:.4} (measured {amp})");
        let ph = g["phase_error_rad"].as_f64().unwrap();
        assert!(
            (ph - phase).abs() < 0.03,
            "at {x} L: {ph:+.3} rad (measured {phase:+.3})"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn vtk_snapshot_reads_back_with_vtkio() {
    let out = tmp("vtk");
    let o = sphwave(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.04",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = v["particles"].as_u64().unwrap() as usize;
    let vtk = vtkio::Vtk::import(out.join("vtk/default_0000.vtk")).expect("vtkio parses the file");
    let vtkio::model::DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("POLYDATA expected");
    };
    let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
        panic!("inline piece expected");
    };
    assert_eq!(piece.num_points(), n);
    assert_eq!(piece.num_verts(), n);
    let names: Vec<String> = piece
        .data
        .point
        .iter()
        .filter_map(|a| match a {
            vtkio::model::Attribute::DataArray(d) => {
                assert_eq!(d.data.len() % n, 0, "{} has a value per point", d.name);
                Some(d.name.clone())
            }
            _ => None,
        })
        .collect();
    for want in ["Velocity", "Density", "Pressure", "Kind"] {
        assert!(names.iter().any(|x| x == want), "{want} in {names:?}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn every_case_in_cases_validates_and_the_default_case_round_trips() {
    let mut cases: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.display().to_string())
        .collect();
    cases.sort();
    assert!(cases.len() >= 9, "{cases:?}");
    let mut args = vec!["validate", "--json"];
    args.extend(cases.iter().map(|s| s.as_str()));
    let o = sphwave(&args);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"].as_array().unwrap().len(), cases.len());

    let printed = sphwave(&["case", "--print"]);
    assert_eq!(printed.status.code(), Some(0));
    let dir = tmp("printed");
    let p = write_case(&dir, &String::from_utf8(printed.stdout).unwrap());
    let o = sphwave(&["validate", p.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "printed default case validates: {}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_file_and_unknown_key_exit_2_naming_the_problem() {
    assert_rejected(
        "malformed",
        &default_case().replace("[numerics]", "[numerics"),
        &["case file", "line"],
    );
    assert_rejected(
        "unknown-key",
        &set(&default_case(), "numerics", "coefhh", "1.3"),
        &["coefhh"],
    );
    assert_rejected(
        "unknown-section",
        &format!("{}\n[solver]\ncfl = 0.2\n", default_case()),
        &["solver"],
    );
    assert_rejected(
        "wrong-type",
        &set(&default_case(), "numerics", "dp", "\"fine\""),
        &["dp"],
    );
}

#[test]
fn each_out_of_range_field_exits_2_naming_field_value_and_range() {
    let base = default_case();
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "numerics",
            "coefh",
            "-1",
            &["numerics.coefh = -1: must be in (0.5, 3.0]"],
        ),
        (
            "numerics",
            "coefsound",
            "1",
            &["numerics.coefsound = 1: must be in [5, 100]"],
        ),
        (
            "numerics",
            "cfl",
            "2",
            &["numerics.cfl = 2: must be in (0, 1]"],
        ),
        ("numerics", "dp", "-0.01", &["numerics.dp = -0.01"]),
        ("numerics", "dp", "0.2", &["numerics.dp = 0.2", "depth / 4"]),
        (
            "numerics",
            "nu",
            "-1",
            &["numerics.nu = -1: must be finite and > 0"],
        ),
        (
            "numerics",
            "delta",
            "2",
            &["numerics.delta = 2: must be in [0, 1]"],
        ),
        (
            "numerics",
            "kernel",
            "\"gauss\"",
            &["numerics.kernel = \"gauss\"", "wendland_c2"],
        ),
        ("numerics", "viscosity", "\"sps\"", &["numerics.viscosity"]),
        ("numerics", "diffusion", "\"x\"", &["numerics.diffusion"]),
        (
            "numerics",
            "integrator",
            "\"euler\"",
            &["numerics.integrator"],
        ),
        ("numerics", "boundary", "\"ghost\"", &["numerics.boundary"]),
        (
            "numerics",
            "pressure_gradient",
            "\"ncpress\"",
            &["numerics.pressure_gradient = \"ncpress\"", "corrected"],
        ),
        (
            "numerics",
            "diffusion_reference",
            "\"bed\"",
            &["numerics.diffusion_reference = \"bed\"", "\"local\""],
        ),
        (
            "numerics",
            "shifting_surface",
            "\"tangential\"",
            &["numerics.shifting_surface: not used"],
        ),
        (
            "numerics",
            "shifting_coefficient",
            "3",
            &["numerics.shifting_coefficient: not used"],
        ),
        (
            "numerics",
            "velocity_filter",
            "-1",
            &["numerics.velocity_filter = -1: must be in (0, 1e6] 1/s"],
        ),
        (
            "numerics",
            "velocity_filter_interval",
            "5",
            &["numerics.velocity_filter_interval: not used"],
        ),
        ("tank", "depth", "-0.3", &["tank.depth = -0.3"]),
        ("tank", "paddle", "\"wedge\"", &["tank.paddle"]),
        (
            "tank.absorber",
            "beta",
            "-10",
            &["tank.absorber.beta = -10"],
        ),
        (
            "tank.absorber",
            "end_over_lambda",
            "1.5",
            &["tank.absorber.end_over_lambda = 1.5"],
        ),
        (
            "tank.absorber",
            "kind",
            "\"sponge\"",
            &["tank.absorber.kind"],
        ),
        ("wave", "height", "0", &["wave.height = 0"]),
        ("wave", "period", "-0.8", &["wave.period = -0.8"]),
        ("wave", "order", "\"third\"", &["wave.order"]),
        ("wave", "ramp_periods", "-1", &["wave.ramp_periods = -1"]),
        ("wave", "kind", "\"tsunami\"", &["wave.kind"]),
        ("wave", "fp", "0.75", &["wave.fp: not used"]),
        (
            "gauges",
            "x_over_lambda",
            "[0.5, -1.0]",
            &["gauges.x_over_lambda[1] = -1"],
        ),
        (
            "gauges",
            "x_over_lambda",
            "[0.5, 3.5]",
            &["gauges.x_over_lambda[1] = 3.5", "end wall"],
        ),
        ("gauges", "interval", "0", &["gauges.interval = 0"]),
        (
            "gauges",
            "threshold",
            "1.5",
            &["gauges.threshold = 1.5: must be in (0, 1)"],
        ),
        (
            "output",
            "vtk_interval",
            "-1",
            &["output.vtk_interval = -1"],
        ),
        ("", "dimension", "4", &["dimension = 4: must be 2 or 3"]),
        ("", "end_time", "-2", &["end_time = -2"]),
    ];
    for (i, (section, key, value, needles)) in cases.iter().enumerate() {
        assert_rejected(
            &format!("range-{i}"),
            &set(&base, section, key, value),
            needles,
        );
    }
    // The artificial viscosity's coefficient, on the default case switched to it.
    let artificial =
        set(&base, "numerics", "viscosity", "\"artificial\"").replace("nu = 1e-6", "alpha = 0.01");
    assert_rejected(
        "range-alpha",
        &set(&artificial, "numerics", "alpha", "20"),
        &["numerics.alpha = 20: must be in [0, 10]"],
    );
    let shift = set(
        &set(&base, "numerics", "shifting", "true"),
        "numerics",
        "shifting_coefficient",
        "-1",
    );
    assert_rejected("shift", &shift, &["numerics.shifting_coefficient = -1"]);
    let filter = set(
        &set(&base, "numerics", "velocity_filter", "1.0"),
        "numerics",
        "velocity_filter_interval",
        "0",
    );
    assert_rejected(
        "filter",
        &filter,
        &["numerics.velocity_filter_interval = 0: must be an integer in [1, 1000] (steps)"],
    );
    // Every problem is reported, not only the first.
    let two = set(
        &set(&base, "numerics", "coefh", "-1"),
        "numerics",
        "cfl",
        "2",
    );
    assert_rejected(
        "two",
        &two,
        &["numerics.coefh = -1", "numerics.cfl = 2", "2 problems"],
    );
}

#[test]
fn usage_errors_exit_2_and_write_nothing() {
    let out = tmp("usage");
    let o = sphwave(&["run", "--out", out.to_str().unwrap(), "--end-time", "-1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--end-time = -1"));
    let o = sphwave(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    let case = Path::new(ROOT).join("cases/default.toml");
    let o = sphwave(&[
        "study",
        case.to_str().unwrap(),
        "--vary",
        "colour=1,2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--vary colour"), "{}", stderr(&o));
    let o = sphwave(&[
        "study",
        case.to_str().unwrap(),
        "--vary",
        "coefh=1.2,-1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("numerics.coefh = -1"), "{}", stderr(&o));
    let o = sphwave(&[
        "run",
        "/nonexistent/case.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}

#[test]
fn calibrate_on_the_surrogate_flume_converges_and_writes_its_history() {
    let dir = tmp("calibrate");
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/focused_calibration.toml"))
        .unwrap()
        .replace("flume = \"sph\"", "flume = \"surrogate\"");
    let case = write_case(&dir, &text);
    let out = dir.join("out");
    let o = sphwave(&[
        "calibrate",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], true, "{v}");
    assert!(v["iterations"].as_u64().unwrap() >= 2);
    for f in [
        "calibration/errors.csv",
        "calibration/paddle.txt",
        "plots/convergence.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every path under `dir` (files and folders), recursively.
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(tree(&p));
        }
        out.push(p);
    }
    out.sort();
    out
}

/// No temporary file of the atomic writes (hidden `.<name>.sphwave-tmp-<pid>...`) is left
/// under `dir`.
fn assert_no_temporaries(dir: &Path) {
    for p in tree(dir) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            !name.starts_with('.') && !name.contains("sphwave-tmp"),
            "temporary file left behind: {}",
            p.display()
        );
    }
}

fn vtk_files(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out.join("vtk"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn out_holding_a_previous_run_is_refused_unless_force_which_replaces_it() {
    let dir = tmp("force");
    let case = write_case(
        &dir,
        &set(&default_case(), "output", "vtk_interval", "0.02"),
    );
    let out = dir.join("out");
    let run = |end: &str, force: bool| {
        let mut args = vec![
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--end-time",
            end,
            "--quiet",
        ];
        if force {
            args.push("--force");
        }
        sphwave(&args)
    };
    let o = run("0.06", false);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        vtk_files(&out),
        [
            "default_0000.vtk",
            "default_0001.vtk",
            "default_0002.vtk",
            "default_0003.vtk"
        ]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["exit_code"], 0);
    let listed = summary["files"].as_array().unwrap();
    assert!(
        listed
            .iter()
            .any(|f| f.as_str().unwrap().ends_with("summary.json"))
    );
    for f in listed {
        assert!(Path::new(f.as_str().unwrap()).is_file(), "{f} written");
    }
    assert_no_temporaries(&out);
    let gauges = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
    assert_eq!(gauges.lines().count(), 1 + 4);
    let before = tree(&out);

    // Again without --force: refused before any work, naming the folder and --force; the
    // previous run's files untouched.
    let o = run("0.02", false);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(out.to_str().unwrap()),
        "names the folder: {err}"
    );
    assert!(err.contains("--force"), "names --force: {err}");
    assert!(err.contains("gauges.csv"), "names what is there: {err}");
    assert_eq!(tree(&out), before);
    assert_eq!(
        std::fs::read_to_string(out.join("gauges.csv")).unwrap(),
        gauges
    );

    // With --force: replaced, and the previous run's snapshots this one does not write again
    // are gone (a shorter run: two snapshots instead of four).
    let o = run("0.02", true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(vtk_files(&out), ["default_0000.vtk", "default_0001.vtk"]);
    let gauges = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
    assert_eq!(gauges.lines().count(), 1 + 2, "{gauges}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!((summary["simulated_time"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    assert_no_temporaries(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_refusal_applies_to_study_and_calibrate() {
    let dir = tmp("force-other");
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("vtk")).unwrap();
    std::fs::write(out.join("gauges.csv"), "time_s\n").unwrap();
    let case = Path::new(ROOT).join("cases/default.toml");
    let o = sphwave(&[
        "study",
        case.to_str().unwrap(),
        "--vary",
        "coefh=1.2",
        "--end-time",
        "0.02",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/focused_calibration.toml"))
        .unwrap()
        .replace("flume = \"sph\"", "flume = \"surrogate\"");
    let cal = write_case(&dir, &text);
    let o = sphwave(&[
        "calibrate",
        cal.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("gauges.csv")).unwrap(),
        "time_s\n"
    );
    let o = sphwave(&[
        "calibrate",
        cal.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("calibration/paddle.txt").is_file());
    assert!(out.join("summary.json").is_file());
    assert_no_temporaries(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_that_blows_up_writes_the_gauges_the_last_good_snapshot_and_the_diagnostic() {
    // The dam break at CFL 1 with a slow speed of sound and neither viscosity nor diffusion
    // leaves the density band at t = 0.58 s (in well under a second of wall time).
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/dam_break.toml")).unwrap();
    let text = set(&text, "numerics", "cfl", "1.0");
    let text = set(&text, "numerics", "coefsound", "5.0");
    let text = set(&text, "numerics", "alpha", "0.0");
    let text = set(&text, "numerics", "dp", "0.02");
    let text = set(&text, "numerics", "diffusion", "\"none\"");
    let dir = tmp("blow-up");
    let case = write_case(&dir, &text);
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("numerical blow-up"), "{err}");
    assert!(err.contains("last good state"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["exit_code"], 1);
    assert!(
        summary["failure"].as_str().unwrap().contains("blow-up"),
        "{summary}"
    );
    let t_good = summary["last_good_time"].as_f64().unwrap();
    assert!(t_good > 0.0 && t_good < 1.5, "{summary}");
    // The gauges up to the last sample before the failure.
    let gauges = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
    let last: f64 = gauges
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(last, t_good);
    assert_eq!(
        gauges.lines().count(),
        1 + (t_good / 0.01).round() as usize + 1
    );
    // The last good state, every particle finite and inside the density band.
    let snap = PathBuf::from(summary["last_good_snapshot"].as_str().unwrap());
    assert_eq!(snap, out.join("vtk/dam_break_last_good.vtk"));
    let vtk = vtkio::Vtk::import(&snap).expect("vtkio parses the snapshot");
    let vtkio::model::DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("POLYDATA expected");
    };
    let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
        panic!("inline piece expected");
    };
    assert_eq!(
        piece.num_points(),
        summary["particles"].as_u64().unwrap() as usize
    );
    let density = piece
        .data
        .point
        .iter()
        .find_map(|a| match a {
            vtkio::model::Attribute::DataArray(d) if d.name == "Density" => {
                d.data.clone().cast_into::<f64>()
            }
            _ => None,
        })
        .expect("a Density array");
    assert!(
        density.iter().all(|r| (700.0..=1300.0).contains(r)),
        "the last good state is good"
    );
    assert_no_temporaries(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `sphwave ARGS` under an address-space limit of `kib` KiB (`ulimit -v`).
fn sphwave_limited(kib: u64, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(BIN)
        .args(args)
        .output()
        .expect("sh runs")
}

#[test]
fn validate_sizes_a_huge_case_without_building_it_and_refuses_it() {
    let dir = tmp("huge");
    let case = write_case(&dir, &set(&default_case(), "numerics", "dp", "1e-4"));
    let case = case.to_str().unwrap();
    // About 87 M particles (some 50 GB): under a 4 GB address-space limit, building them would
    // abort the process; sizing them takes no memory. The default limit follows the
    // address-space limit here (on any machine).
    // The address-space limit is the proof that nothing was built: exit 2 with the
    // refusal, not an aborted allocation.
    let o = sphwave_limited(4_000_000, &["validate", case, "--json"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    assert_eq!(v["valid"], serde_json::json!([]));
    let problem = v["problems"][0].as_str().unwrap();
    for needle in [
        "numerics.dp = 0.0001",
        "particles",
        "--max-particles",
        "ulimit -v",
        "must be >= ",
    ] {
        assert!(problem.contains(needle), "`{needle}` in {problem}");
    }
    let est = &v["estimates"][0];
    let n = est["particles"].as_u64().unwrap();
    assert!((80_000_000..100_000_000).contains(&n), "{est}");
    assert!(est["max_particles"].as_u64().unwrap() < n, "{est}");
    assert!(
        est["memory_bytes"].as_u64().unwrap() > 4_000_000 * 1024,
        "{est}"
    );
    assert!(est["steps"].as_u64().unwrap() > 1_000_000, "{est}");
    // The spacing the message proposes fits.
    let dp: f64 = problem
        .split("must be >= ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    let fits = write_case(
        &dir.join("fits"),
        &set(&default_case(), "numerics", "dp", &dp.to_string()),
    );
    let o = sphwave_limited(4_000_000, &["validate", fits.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "dp = {dp}: {}", stderr(&o));
    // With a limit above its size the huge case is valid, and still nothing is built.
    let o = sphwave_limited(
        4_000_000,
        &["validate", case, "--max-particles", "100000000"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("about 86.") && err.contains("steps to 6.4 s"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_refuses_a_case_above_max_particles_before_writing_anything() {
    let out = tmp("max-particles");
    let o = sphwave(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--max-particles",
        "1000",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("numerics.dp = 0.02") && err.contains("--max-particles = 1000 (given)"),
        "{err}"
    );
    assert!(
        err.contains("about 2984 particles"),
        "the estimate first: {err}"
    );
    assert!(!out.exists(), "nothing written");
    let o = sphwave(&["validate", "--max-particles", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--max-particles = 0"), "{}", stderr(&o));
}

#[test]
fn a_wave_far_past_breaking_warns_in_validate_and_run() {
    let dir = tmp("breaking");
    let case = write_case(&dir, &set(&default_case(), "wave", "height", "0.5"));
    let case = case.to_str().unwrap();
    let o = sphwave(&["validate", case]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "valid, with warnings: {err}");
    assert!(err.contains("warning: wave.height = 0.5"), "{err}");
    assert!(err.contains("McCowan") && err.contains("Miche"), "{err}");
    let o = sphwave(&["validate", case, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("H/d = 1.667") && w.contains("McCowan"))
    );
    // The default case's wave does not warn.
    let o = sphwave(&["validate", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["warnings"], serde_json::json!([]));

    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case,
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.02",
        "--json",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("McCowan"), "on stderr: {err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["warnings"].as_array().unwrap();
    assert!(
        w.iter().any(|w| w.as_str().unwrap().contains("McCowan")),
        "{v}"
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(file["warnings"], v["warnings"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A beach under the wall-velocity mDBC warns (it blew up at the shoreline in the scaled
/// study's beach row); the same beach with DBC does not.
#[test]
fn a_beach_with_mdbc_warns_in_validate() {
    let dir = tmp("beach_mdbc");
    let beach = default_case().replace(
        "kind = \"damping\"          # damping | beach | none\nstart_over_lambda = 2.0   # damping zone from 2 to 3 wavelengths (the end wall)\nend_over_lambda = 3.0\nbeta = 10.0",
        "kind = \"beach\"\ntoe_over_lambda = 2.0",
    );
    assert!(
        beach.contains("kind = \"beach\""),
        "the default case's absorber table moved"
    );
    for (boundary, warns) in [("mdbc", true), ("dbc", false), ("mdbc_freeslip", false)] {
        let text = set(&beach, "numerics", "boundary", &format!("\"{boundary}\""));
        let case = write_case(&dir, &text);
        let o = sphwave(&["validate", case.to_str().unwrap(), "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let hit = v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("shoreline"));
        assert_eq!(hit, warns, "{boundary}: {v}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_that_cannot_be_written_is_refused_before_the_run() {
    let dir = tmp("unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    let below = file.join("out");
    for (out, needle) in [(&file, "is not a folder"), (&below, "cannot create it")] {
        // Without --quiet, so that a run would show itself on stderr.
        let o = sphwave(&["run", "--out", out.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--out") && err.contains(needle), "{err}");
        // Refused before the run: neither the line a built solver prints nor the run's
        // summary ("default: 2984 particles (2160 fluid), 2D, dp = ...", "... steps in ...").
        assert!(
            !err.contains(", 2D, dp = ") && !err.contains(" steps in "),
            "{err}"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
    assert_eq!(tree(&dir), vec![file.clone()]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small 3D flume (periodic sides 0.3 m apart, three search radii of the quintic spline):
/// the default case in 3D, in shallower water, at a smaller coefh.
fn flume_3d() -> String {
    let t = set(&default_case(), "", "dimension", "3");
    let t = set(&t, "tank", "depth", "0.15");
    let t = set(&t, "tank", "width", "0.3");
    let t = set(&t, "tank", "sides", "\"periodic\"");
    let t = set(&t, "wave", "height", "0.02");
    let t = set(&t, "wave", "period", "0.6");
    let t = set(&t, "numerics", "coefh", "0.9");
    let t = set(&t, "output", "vtk_interval", "0.0");
    set(&t, "output", "plots", "false")
}

#[test]
fn every_kernel_viscosity_diffusion_and_integrator_runs_from_a_case_file_in_2d_and_3d() {
    // Combinations the command did not build before (Wendland C4 with Verlet; in 3D any
    // kernel but the Wendland ones, Verlet, diffusion other than Fourtakas): each kernel,
    // viscosity, diffusion and integrator appears in 2D and in 3D. Each runs to 0.01 s (about
    // 25 steps) and reports the solver it ran with; the steps taken are within 10 % of
    // validate's estimate from CFL h / c0 (the same bound as the default run's: in still
    // water the sound speed sets the step).
    let runs = [
        (2, "wendland_c4", "laminar", "fourtakas", "verlet"),
        (2, "quintic_spline", "artificial", "molteni", "symplectic"),
        (2, "cubic_spline", "laminar", "none", "verlet"),
        (3, "quintic_spline", "laminar", "molteni", "verlet"),
        (3, "cubic_spline", "artificial", "none", "symplectic"),
        (3, "wendland_c4", "artificial", "fourtakas", "verlet"),
        (3, "wendland_c2", "laminar", "none", "verlet"),
    ];
    let names = |k: &str| match k {
        "wendland_c2" => "Wendland C2",
        "wendland_c4" => "Wendland C4",
        "cubic_spline" => "cubic spline",
        "quintic_spline" => "quintic spline",
        "molteni" => "Molteni-Colagrossi",
        "fourtakas" => "Fourtakas",
        "symplectic" => "Symplectic",
        "verlet" => "Verlet",
        "laminar" => "laminar",
        "artificial" => "artificial",
        "none" => "none",
        other => panic!("no name for {other}"),
    };
    for (n, (dim, k, v, f, i)) in runs.into_iter().enumerate() {
        let base = if dim == 2 {
            let t = set(&default_case(), "output", "vtk_interval", "0.0");
            set(&t, "output", "plots", "false")
        } else {
            flume_3d()
        };
        let mut t = set(&base, "numerics", "kernel", &format!("\"{k}\""));
        t = set(&t, "numerics", "viscosity", &format!("\"{v}\""));
        if v == "artificial" {
            t = t.replace("nu = 1e-6", "alpha = 0.01");
        }
        t = set(&t, "numerics", "diffusion", &format!("\"{f}\""));
        if f != "fourtakas" {
            t = t.replace("diffusion_reference = \"surface\"", "");
        }
        if f == "none" {
            t = t.replace("delta = 0.1", "");
        }
        t = set(&t, "numerics", "integrator", &format!("\"{i}\""));
        let dir = tmp(&format!("combination-{n}"));
        let case = write_case(&dir, &t);
        let out = dir.join("out");
        let o = sphwave(&[
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--end-time",
            "0.01",
            "--quiet",
        ]);
        assert!(o.status.success(), "{dim}D {k} {v} {f} {i}: {}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["dimension"], dim, "{s}");
        let solver = &s["solver"];
        assert_eq!(solver["kernel"], names(k), "{s}");
        assert_eq!(solver["viscosity"], names(v), "{s}");
        assert_eq!(solver["diffusion"], names(f), "{s}");
        assert_eq!(solver["integrator"], names(i), "{s}");
        assert!(
            (s["simulated_time"].as_f64().unwrap() - 0.01).abs() < 1e-12,
            "{s}"
        );
        let steps = s["steps"].as_u64().unwrap() as f64;
        let ratio = s["estimate"]["steps"].as_u64().unwrap() as f64 / steps;
        assert!(
            (ratio - 1.0).abs() < 0.1,
            "{dim}D {k} {i}: estimate / steps {ratio}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn active_absorption_validates_and_bad_settings_name_their_field() {
    let awas = set(&default_case(), "tank.awas", "gain", "\"long_wave\"");
    let awas = set(&awas, "wave", "stop_time", "4.0");
    let dir = tmp("awas");
    let case = write_case(&dir, &awas);
    let o = sphwave(&["validate", case.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_rejected(
        "awas-gain",
        &set(&awas, "tank.awas", "gain", "\"strong\""),
        &["tank.awas.gain", "\"design\"", "\"long_wave\""],
    );
    assert_rejected(
        "awas-offset",
        &set(&awas, "tank.awas", "gauge_offset_dp", "1.0"),
        &["tank.awas.gauge_offset_dp", "[4, 100]"],
    );
    assert_rejected(
        "awas-flap",
        &set(&awas, "tank", "paddle", "\"flap\""),
        &["tank.awas", "piston paddle only"],
    );
    assert_rejected(
        "awas-stop",
        &set(&awas, "wave", "stop_time", "-1.0"),
        &["wave.stop_time", "> 0"],
    );
    // No absorber: the end wall where end_over_lambda puts it; a damping key is refused.
    let wall = set(&default_case(), "tank.absorber", "kind", "\"none\"");
    assert_rejected(
        "wall-beta",
        &wall,
        &[
            "tank.absorber.start_over_lambda",
            "not used without an absorber",
        ],
    );
}

#[test]
fn a_run_with_active_absorption_reports_the_paddle_correction() {
    // Three periods of cases/awas_wall.toml (the default tank, a wall 3 wavelengths away,
    // absorption from the end of the ramp at 1.6 s): the correction is small (the wall's
    // reflection has not come back yet) and the gauge in front of the paddle never loses the
    // surface.
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/awas_wall.toml")).unwrap();
    let text = set(&text, "", "end_time", "2.4");
    let text = set(&text, "output", "vtk_interval", "0.0");
    let text = set(&text, "output", "plots", "false");
    let dir = tmp("awas-run");
    let case = write_case(&dir, &text);
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let a = &v["active_absorption"];
    println!("{a}");
    assert_eq!(a["gauge_misses"], 0, "{a}");
    // The exact far-field piston gain at T = 0.8 s in 0.3 m (4.72 1/s).
    let gain = a["gain_per_s"].as_f64().unwrap();
    let exact = sphwave::wave::absorption::piston_gain(1.0 / 0.8, 0.3, 9.81).unwrap();
    assert!((gain / exact - 1.0).abs() < 1e-12, "{a} against {exact}");
    // Measured -6.5e-4 m after 0.8 s of absorption (it answers only the generation's own
    // error and the tank's settling so far); bound 1.3e-3 m, twice that, 5 % of the 0.024 m
    // stroke.
    let x = a["final_correction_m"].as_f64().unwrap();
    assert!(x.abs() < 1.3e-3, "{a}");
}

#[test]
fn relaxation_zones_validate_and_bad_settings_name_their_field() {
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/relaxation.toml")).unwrap();
    let dir = tmp("relaxation");
    let case = write_case(&dir, &text);
    let o = sphwave(&["validate", case.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_rejected(
        "relax-kind",
        &set(&text, "tank.generation", "kind", "\"flap\""),
        &["tank.generation.kind", "\"paddle\"", "\"relaxation\""],
    );
    assert_rejected(
        "relax-width",
        &set(&text, "tank.generation", "width_over_lambda", "0.0"),
        &["tank.generation.width_over_lambda", "(0, 10]"],
    );
    assert_rejected(
        "relax-rate",
        &set(&text, "tank.absorber", "rate", "-1.0"),
        &["absorber.rate", "> 0"],
    );
    assert_rejected(
        "relax-awas",
        &set(&text, "tank.awas", "gain", "\"design\""),
        &["tank.awas", "relaxation"],
    );
    // The absorbing zone's rate is not a damping zone's key.
    let damping = set(&text, "tank.absorber", "kind", "\"damping\"");
    assert_rejected(
        "damping-rate",
        &damping,
        &["tank.absorber.rate", "not used by a damping zone"],
    );
    // Paddle generation takes none of the zone's keys.
    let paddle = set(&text, "tank.generation", "kind", "\"paddle\"");
    assert_rejected(
        "paddle-width",
        &paddle,
        &[
            "tank.generation.width_over_lambda",
            "not used by the paddle",
        ],
    );
}

#[test]
fn a_run_with_relaxation_zones_makes_the_wave_at_the_zone_edge() {
    // Four periods of cases/relaxation.toml, the last two analysed.
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/relaxation.toml")).unwrap();
    let text = set(&text, "", "end_time", "3.2");
    let text = set(&text, "gauges", "analysis_periods", "2.0");
    let text = set(&text, "output", "plots", "false");
    let dir = tmp("relaxation-run");
    let case = write_case(&dir, &text);
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let g = &v["gauges"][0];
    println!("{g}");
    // Measured 1.0201 of the target at 1 wavelength (the zone's edge), phase error
    // -0.022 rad; margins 0.02 and 0.06 rad (tests/suite/tank_relaxation.rs).
    let a = g["amp_ratio"].as_f64().unwrap();
    assert!((a - 1.0201).abs() < 0.02, "{g}");
    let ph = g["phase_error_rad"].as_f64().unwrap();
    assert!((ph + 0.022).abs() < 0.06, "{g}");
}

#[test]
fn the_diffusion_reference_is_refused_without_the_fourtakas_term() {
    let molteni = set(&default_case(), "numerics", "diffusion", "\"molteni\"");
    assert_rejected(
        "reference-molteni",
        &set(&molteni, "numerics", "diffusion_reference", "\"local\""),
        &["numerics.diffusion_reference: not used without numerics.diffusion = \"fourtakas\""],
    );
    let local = set(
        &default_case(),
        "numerics",
        "diffusion_reference",
        "\"local\"",
    );
    let dir = tmp("reference-local");
    let p = write_case(&dir, &local);
    let o = sphwave(&["validate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn second_order_irregular_generation_validates_and_its_limits_name_their_field() {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("cases/jonswap_second_order.toml")).unwrap();
    let dir = tmp("second-order");
    let case = write_case(&dir, &text);
    let o = sphwave(&["validate", case.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_rejected(
        "second-order-count",
        &set(&text, "wave", "components", "600"),
        &["wave.components", "600 components", "at most 512"],
    );
    assert_rejected(
        "second-order-value",
        &set(&text, "wave", "order", "\"fourth\""),
        &["wave.order", "\"second\""],
    );
    // A generating relaxation zone makes the linear sea only.
    let relax = std::fs::read_to_string(Path::new(ROOT).join("cases/relaxation.toml")).unwrap();
    let relax = set(&relax, "wave", "kind", "\"spectrum\"")
        .replace("height = 0.04", "hs = 0.04")
        .replace("period = 0.8", "fp = 1.25");
    let relax = set(&relax, "wave", "order", "\"second\"");
    assert_rejected(
        "second-order-relaxation",
        &relax,
        &["wave.order", "relaxation zone"],
    );
    // An irregular calibration corrects the linear signal: a case with a calibration section
    // is refused by validate and by calibrate.
    let focused =
        std::fs::read_to_string(Path::new(ROOT).join("cases/focused_calibration.toml")).unwrap();
    let focused = set(&focused, "wave", "order", "\"second\"");
    let fcase = write_case(&dir, &focused);
    let o = sphwave(&["validate", fcase.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("wave.order") && err.contains("linear"),
        "{err}"
    );
    let out = dir.join("cal");
    let o = sphwave(&[
        "calibrate",
        fcase.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("wave.order") && err.contains("linear"),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
