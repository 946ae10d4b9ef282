//! `numerics.precision` of the `sphwave` command: validation, and short runs and a study in
//! f32 and f64 writing the same outputs; the calibration on the SPH flume in each (the f64 one
//! the command's test of `calibrate` on the SPH flume).

#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};

use crate::common::{ROOT, sphwave, stderr, write_case};

fn tmp(name: &str) -> PathBuf {
    crate::common::tmp_path("precision", name)
}

/// The default case with `precision = value` in `[numerics]` (replacing the line if there is
/// one), the kernel f32 is built for (Wendland C2; the default case runs Wendland C4) and,
/// if given, `extra` lines added there too.
fn case_with(value: &str, extra: &[&str]) -> String {
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/default.toml")).unwrap();
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("precision") {
            continue;
        }
        if line.trim_start().starts_with("kernel") {
            out.push("kernel = \"wendland_c2\"".to_string());
            continue;
        }
        out.push(line.to_string());
        if line.trim() == "[numerics]" {
            out.push(format!("precision = {value}"));
            out.extend(extra.iter().map(|s| s.to_string()));
        }
    }
    out.join("\n") + "\n"
}

#[test]
fn unknown_precision_exits_2_naming_the_key_and_the_allowed_values() {
    let dir = tmp("f16");
    // With a second bad key: every problem is reported at once.
    let text = case_with("\"f16\"", &[]).replace("cfl = 0.2", "cfl = 2.0");
    let case = write_case(&dir, &text);
    let out = dir.join("out");
    for cmd in ["run", "validate"] {
        let mut args = vec![cmd, case.to_str().unwrap(), "--quiet"];
        if cmd == "run" {
            args.extend(["--out", out.to_str().unwrap()]);
        }
        let o = sphwave(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: exit code; stderr:\n{err}");
        for n in [
            "numerics.precision = \"f16\": must be one of \"f32\", \"f64\"",
            "numerics.cfl = 2",
        ] {
            assert!(err.contains(n), "{cmd}: stderr should name `{n}`:\n{err}");
        }
    }
    assert!(!out.exists(), "--out must not be created on a case error");
    // f32 is built with Wendland C2 + Symplectic only; the default there falls back to f64.
    let cubic = case_with("\"f32\"", &[]).replace("\"wendland_c2\"", "\"cubic_spline\"");
    let case = write_case(&dir, &cubic);
    let o = sphwave(&["validate", case.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("numerics.precision = \"f32\": built with numerics.kernel"),
        "{}",
        stderr(&o)
    );
    let lines: Vec<&str> = cubic
        .lines()
        .filter(|l| !l.starts_with("precision"))
        .collect();
    let case = write_case(&dir, &(lines.join("\n") + "\n"));
    let o = sphwave(&["validate", case.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Not a string: toml's error names the key.
    let case = write_case(&dir, &case_with("32", &[]));
    let o = sphwave(&["validate", case.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("precision"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The header and the rows of a CSV file.
fn csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn short_runs_in_f32_and_f64_write_the_same_columns() {
    let dir = tmp("runs");
    let mut results = Vec::new();
    for prec in ["f32", "f64"] {
        let case = write_case(&dir.join(prec), &case_with(&format!("\"{prec}\""), &[]));
        let out = dir.join(prec).join("out");
        let o = sphwave(&[
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--end-time",
            "0.1",
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{prec}: stderr:\n{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
        assert_eq!(v["precision"], prec, "{v}");
        let (header, rows) = csv(&out.join("gauges.csv"));
        let vtk = std::fs::read_to_string(out.join("vtk/default_0000.vtk")).unwrap();
        let vtk_header: Vec<String> = vtk
            .lines()
            .filter(|l| {
                l.starts_with("POINTS")
                    || l.starts_with("VECTORS")
                    || l.starts_with("SCALARS")
                    || l.starts_with("POINT_DATA")
            })
            .map(str::to_string)
            .collect();
        results.push((header, rows, vtk_header, v["particles"].clone()));
    }
    let (h32, r32, v32, n32) = &results[0];
    let (h64, r64, v64, n64) = &results[1];
    assert_eq!(h32, h64, "gauges.csv columns");
    assert!(h64.starts_with("time_s,eta_x"), "{h64}");
    assert_eq!(v32, v64, "VTK fields (written in double in both)");
    assert!(
        v64.iter()
            .any(|l| l.contains("POINTS") && l.contains("double"))
    );
    assert_eq!(n32, n64, "particles");
    assert_eq!(r32.len(), r64.len(), "gauge samples");
    assert!(r64.len() >= 5, "{} samples", r64.len());
    // Still water for the first 0.1 s: both read the level within a tenth of dp (0.02 m).
    for (a, b) in r32.iter().zip(r64) {
        assert_eq!(a[0], b[0], "sample times");
        for (x, y) in a[1..].iter().zip(&b[1..]) {
            assert!(
                (x - y).abs() < 0.002,
                "f32 {x} against f64 {y} at t = {}",
                a[0]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn study_varies_the_precision() {
    let dir = tmp("study");
    let case = write_case(&dir, &case_with("\"f64\"", &[]));
    let out = dir.join("out");
    let o = sphwave(&[
        "study",
        case.to_str().unwrap(),
        "--vary",
        "precision=f32,f64",
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.1",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with(",precision"), "{}", lines[0]);
    assert_eq!(lines.len(), 3, "{text}");
    assert!(
        lines[1].starts_with("case_precisionf32,") && lines[1].ends_with(",f32"),
        "{text}"
    );
    assert!(
        lines[2].starts_with("case_precisionf64,") && lines[2].ends_with(",f64"),
        "{text}"
    );
    // A bad value is refused before any run, naming the key.
    let bad = dir.join("bad");
    let o = sphwave(&[
        "study",
        case.to_str().unwrap(),
        "--vary",
        "precision=f32,f16",
        "--out",
        bad.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2), "stderr:\n{}", stderr(&o));
    assert!(
        stderr(&o).contains("numerics.precision = \"f16\""),
        "{}",
        stderr(&o)
    );
    assert!(!bad.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn calibrate_on_the_sph_flume_runs_in_either_precision() {
    let dir = tmp("calibrate");
    let mut first = Vec::new();
    // The f64 run also stands for the command's SPH-flume calibration in general (its first
    // iteration is the same tank run as f32's): two iterations, the history checked.
    for (prec, iterations) in [("f32", 1), ("f64", 2)] {
        let text = format!(
            r#"
name = "cal_{prec}"
end_time = 1.6
[tank]
depth = 0.3
[tank.absorber]
kind = "damping"
start_over_lambda = 2.0
end_over_lambda = 3.0
beta = 10.0
[wave]
kind = "regular"
height = 0.04
period = 0.8
[calibration]
control_x = 0.5
max_iterations = {iterations}
tolerance = 0.5
[numerics]
viscosity = "artificial"
dp = 0.03
coefsound = 10.0
boundary = "dbc"
precision = "{prec}"
[gauges]
x_over_lambda = [0.5]
"#
        );
        let case = write_case(&dir.join(prec), &text);
        let out = dir.join(prec).join("out");
        let o = sphwave(&[
            "calibrate",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{prec}: {}",
            stderr(&o)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
        assert_eq!(v["precision"], prec, "{v}");
        assert_eq!(v["flume"], "sph", "{v}");
        // Converged (0) or not within the runs allowed (1): either way the history.
        let n = v["iterations"].as_u64().unwrap();
        assert!((1..=iterations).contains(&n), "{v}");
        assert_eq!(v["amplitude_errors"].as_array().unwrap().len() as u64, n);
        let errors = std::fs::read_to_string(out.join("calibration/errors.csv")).unwrap();
        assert_eq!(errors.lines().count() as u64, n + 1, "{errors}");
        first.push((
            errors.lines().next().unwrap_or_default().to_string(),
            v["amplitude_errors"][0].as_f64().unwrap(),
        ));
    }
    assert_eq!(first[0].0, first[1].0, "errors.csv columns");
    // The same paddle signal in both: the first run's amplitude error nearly agrees.
    assert!(
        (first[0].1 - first[1].1).abs() < 0.01,
        "first amplitude error: f32 {}, f64 {}",
        first[0].1,
        first[1].1
    );
    let _ = std::fs::remove_dir_all(&dir);
}
