//! `sphwave run --checkpoint-interval`, `sphwave resume` and Ctrl-C: the default case (with
//! snapshots every 0.2 s and no plots) run straight to 0.6 s, run to 0.3 s with checkpoints
//! then resumed to 0.6 s, and interrupted by SIGINT then resumed: `gauges.csv` and every VTK
//! snapshot byte-equal to the straight run's. And the refusals: no checkpoint, a corrupted
//! one, a bad interval.

#![cfg(feature = "cli")]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

use crate::common::{BIN, ROOT, sphwave, stderr};

fn tmp(name: &str) -> PathBuf {
    let d = crate::common::tmp_path("ckpt", name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The default case with VTK snapshots every 0.2 s and no plots, written into `dir`.
fn case_in(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/default.toml")).unwrap();
    let text = text
        .replace("vtk_interval = 0.8", "vtk_interval = 0.2")
        .replace("plots = true", "plots = false");
    assert!(text.contains("vtk_interval = 0.2") && text.contains("plots = false"));
    let p = dir.join("tank.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The outputs compared: gauges.csv, analysis.csv if written, the snapshots.
fn outputs(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for f in ["gauges.csv", "analysis.csv"] {
        if let Ok(b) = std::fs::read(out.join(f)) {
            v.push((f.to_string(), b));
        }
    }
    let mut snaps: Vec<PathBuf> = std::fs::read_dir(out.join("vtk"))
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    snaps.sort();
    for p in snaps {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        v.push((format!("vtk/{name}"), std::fs::read(&p).unwrap()));
    }
    v
}

fn assert_same_outputs(straight: &Path, resumed: &Path) {
    let (a, b) = (outputs(straight), outputs(resumed));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    assert!(names(&a).contains(&"gauges.csv".to_string()));
    assert_eq!(
        names(&a).len(),
        1 + 4 + usize::from(names(&a)[1] == "analysis.csv")
    );
    for ((n, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{n} differs between the straight and the resumed run"
        );
    }
}

/// The straight run to 0.6 s, once for the tests of this file.
fn straight() -> &'static PathBuf {
    static OUT: OnceLock<PathBuf> = OnceLock::new();
    OUT.get_or_init(|| {
        let dir = tmp("straight");
        let case = case_in(&dir);
        let out = dir.join("out");
        let o = sphwave(&[
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--end-time",
            "0.6",
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(!out.join("checkpoint.bin").exists());
        out
    })
}

#[test]
fn a_run_checkpointed_at_0_3_s_and_resumed_to_0_6_s_writes_the_straight_runs_files() {
    let dir = tmp("resumed");
    let case = case_in(&dir);
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.3",
        "--checkpoint-interval",
        "0.1",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("checkpoint.bin").is_file());
    // The case file is not read again: it may change or go.
    std::fs::remove_file(&case).unwrap();
    let o = sphwave(&[
        "resume",
        out.to_str().unwrap(),
        "--end-time",
        "0.6",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        (v["simulated_time"].as_f64().unwrap() - 0.6).abs() < 1e-12,
        "{v}"
    );
    // The summary lists the snapshots of both parts, and the checkpoint once.
    let files: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(
        files.iter().filter(|f| f.ends_with(".vtk")).count(),
        4,
        "{files:?}"
    );
    assert_eq!(
        files
            .iter()
            .filter(|f| f.ends_with("checkpoint.bin"))
            .count(),
        1
    );
    assert_same_outputs(straight(), &out);
}

#[test]
fn sigint_writes_a_checkpoint_exits_130_and_the_resumed_run_matches() {
    let dir = tmp("sigint");
    let case = case_in(&dir);
    let out = dir.join("out");
    let mut child = Command::new(BIN)
        .args([
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--end-time",
            "0.6",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = String::new();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    // The line printed once the solver is built (`N particles (M fluid), 2D, dp = ...`; the
    // handler is installed before it), not the size estimate printed before the handler.
    for line in lines.by_ref() {
        let line = line.unwrap();
        err.push_str(&line);
        err.push('\n');
        if line.contains(" fluid), ") && line.contains("D, dp = ") {
            let k = Command::new("kill")
                .args(["-INT", &child.id().to_string()])
                .status()
                .unwrap();
            assert!(k.success());
            break;
        }
    }
    for line in lines {
        err.push_str(&line.unwrap());
        err.push('\n');
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "stderr:\n{err}");
    assert!(err.contains("interrupted at t = "), "{err}");
    assert!(
        err.contains(&format!("sphwave resume {}", out.display())),
        "{err}"
    );
    assert!(out.join("checkpoint.bin").is_file());
    assert!(out.join("gauges.csv").is_file());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["exit_code"], 130);
    let t = summary["interrupted_at"].as_f64().unwrap();
    assert!(t < 0.6, "interrupted at {t} s");
    let o = sphwave(&["resume", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_outputs(straight(), &out);
}

#[test]
fn resume_refuses_a_missing_or_corrupted_checkpoint_and_run_a_bad_interval() {
    let dir = tmp("refused");
    let o = sphwave(&["resume", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("checkpoint.bin"), "{}", stderr(&o));
    // A short run with a checkpoint, then one byte flipped.
    let out = dir.join("out");
    let o = sphwave(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.04",
        "--checkpoint-interval",
        "1",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sphwave(&["resume", out.to_str().unwrap(), "--end-time", "0.02"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("before the time of the checkpoint"),
        "{}",
        stderr(&o)
    );
    let file = out.join("checkpoint.bin");
    let mut b = std::fs::read(&file).unwrap();
    let mid = b.len() / 2;
    b[mid] ^= 0x01;
    std::fs::write(&file, &b).unwrap();
    let o = sphwave(&["resume", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("corrupted"), "{}", stderr(&o));
    b.truncate(b.len() / 3);
    std::fs::write(&file, &b).unwrap();
    let o = sphwave(&["resume", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    for bad in ["0", "-1", "nan"] {
        let o = sphwave(&[
            "run",
            "--out",
            dir.join("x").to_str().unwrap(),
            "--checkpoint-interval",
            bad,
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&o).contains("--checkpoint-interval"),
            "{}",
            stderr(&o)
        );
        assert!(!dir.join("x").exists());
    }
}
