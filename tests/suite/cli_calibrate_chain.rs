//! `sphwave calibrate --step` and `sphwave calibrate --emit slurm DIR`: a calibration one
//! iteration per command, and as a chain of Slurm jobs. The chain is submitted by its own
//! `submit.sh` to a stand-in `sbatch` that runs each job at once and honours
//! `--dependency=afterok` (a job whose dependency failed is cancelled, as
//! `--kill-on-invalid-dep=yes` makes Slurm do); its outputs are compared with a calibration
//! run in one command, byte for byte.

#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::{ROOT, set, sphwave, stderr};

/// The files of a calibration, compared byte for byte.
const FILES: &[&str] = &[
    "calibration/state.txt",
    "calibration/errors.csv",
    "calibration/components.csv",
    "calibration/records.csv",
    "calibration/paddle.txt",
    "plots/convergence.png",
];

/// A stand-in for `sbatch`: prints `<id>;cluster` (as `--parsable` does), logs its
/// arguments, and runs the job script (its last argument) at once unless the job named by
/// `--dependency=afterok:<id>` did not end with 0, in which case the job is cancelled.
const FAKE_SBATCH: &str = r#"#!/bin/bash
set -u
n=$(( $(cat "$FAKE_SLURM/count" 2>/dev/null || echo 0) + 1 ))
echo "$n" > "$FAKE_SLURM/count"
echo "$*" >> "$FAKE_SLURM/log"
dep=
for a in "$@"; do
    case $a in --dependency=afterok:*) dep=${a#--dependency=afterok:} ;; esac
done
script=${!#}
if [ -n "$dep" ] && [ "$(cat "$FAKE_SLURM/$dep.rc")" != 0 ]; then
    echo cancelled > "$FAKE_SLURM/$n.rc"
else
    SLURM_JOB_ID=$n bash "$script" > "$FAKE_SLURM/$n.out" 2>&1
    echo $? > "$FAKE_SLURM/$n.rc"
fi
echo "$n;cluster"
"#;

fn tmp(name: &str) -> PathBuf {
    let d = crate::common::tmp_path("calchain", name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The focused-group calibration case on the linear surrogate flume (2 iterations, at most
/// `max_iterations`).
fn surrogate_case(dir: &Path, max_iterations: usize) -> PathBuf {
    let text = std::fs::read_to_string(Path::new(ROOT).join("cases/focused_calibration.toml"))
        .unwrap()
        .replace("flume = \"sph\"", "flume = \"surrogate\"");
    let text = set(
        &text,
        "calibration",
        "max_iterations",
        &max_iterations.to_string(),
    );
    let p = dir.join(format!("focused_{max_iterations}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// The stand-in `sbatch` in `dir/bin` and its folder `dir/slurm`; returns the folder and a
/// `PATH` that finds the stand-in first.
fn fake_slurm(dir: &Path) -> (PathBuf, String) {
    let slurm = dir.join("slurm");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&slurm).unwrap();
    std::fs::create_dir_all(&bin).unwrap();
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, FAKE_SBATCH).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    (slurm, path)
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}); stderr:\n{}", stderr(o)))
}

/// `summary.json` of the calibration in `out`, its paths made relative to `out`.
fn summary(out: &Path) -> String {
    std::fs::read_to_string(out.join("summary.json"))
        .unwrap()
        .replace(&format!("{}/", out.display()), "")
}

fn assert_same_calibration(a: &Path, b: &Path) {
    for f in FILES {
        let (x, y) = (std::fs::read(a.join(f)), std::fs::read(b.join(f)));
        assert!(
            x.is_ok() && x.ok() == y.ok(),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary(a), summary(b));
}

#[test]
fn a_chain_of_jobs_submitted_by_submit_sh_equals_one_command() {
    let dir = tmp("chain");
    let case = surrogate_case(&dir, 4);
    let one = dir.join("one");
    let o = sphwave(&["calibrate", s(&case), "--out", s(&one), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["status"], "converged", "{v}");
    // Measured: 2 iterations on the linear surrogate, so jobs 3 and 4 have nothing to run.
    assert_eq!(v["iterations"], 2, "{v}");

    let chain = dir.join("chain");
    let o = sphwave(&[
        "calibrate",
        s(&case),
        "--emit",
        "slurm",
        s(&chain),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["jobs"], 4, "{v}");
    for script in ["calibrate.sbatch", "submit.sh"] {
        let o = Command::new("bash")
            .arg("-n")
            .arg(chain.join(script))
            .output()
            .unwrap();
        assert!(o.status.success(), "{script}: {}", stderr(&o));
    }
    // The emitted case file is complete on its own.
    let o = sphwave(&["validate", s(&chain.join("case.toml"))]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let (slurm, path) = fake_slurm(&dir);
    let o = Command::new("bash")
        .arg(chain.join("submit.sh"))
        .arg("--time=00:10:00")
        .env("PATH", &path)
        .env("FAKE_SLURM", &slurm)
        .env_remove("SPHWAVE")
        .env_remove("SLURM_CPUS_PER_TASK")
        .output()
        .unwrap();
    assert!(o.status.success(), "submit.sh: {}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("iteration 4 of 4: job 4"), "{printed}");
    let log = std::fs::read_to_string(slurm.join("log")).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    assert_eq!(lines.len(), 4, "{log}");
    let script = chain.join("calibrate.sbatch");
    assert_eq!(
        lines[0],
        format!("--parsable --time=00:10:00 {}", script.display())
    );
    for (k, line) in lines.iter().enumerate().skip(1) {
        assert_eq!(
            *line,
            format!(
                "--parsable --dependency=afterok:{k} --kill-on-invalid-dep=yes --time=00:10:00 {}",
                script.display()
            )
        );
    }
    for j in 1..=4 {
        let rc = std::fs::read_to_string(slurm.join(format!("{j}.rc"))).unwrap();
        let out = std::fs::read_to_string(slurm.join(format!("{j}.out"))).unwrap();
        assert_eq!(rc.trim(), "0", "job {j}:\n{out}");
    }
    let last = std::fs::read_to_string(slurm.join("4.out")).unwrap();
    assert!(last.contains("nothing to run (converged after 2"), "{last}");
    assert_same_calibration(&one, &chain.join("run"));

    // Emitting again into the same folder is refused (nothing touched) unless --force.
    let o = sphwave(&["calibrate", s(&case), "--emit", "slurm", s(&chain)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert!(chain.join("run/calibration/state.txt").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failed_job_cancels_the_rest_of_the_chain_and_a_new_chain_goes_on() {
    let dir = tmp("failed");
    let case = surrogate_case(&dir, 3);
    let chain = dir.join("chain");
    let o = sphwave(&["calibrate", s(&case), "--emit", "slurm", s(&chain)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (slurm, path) = fake_slurm(&dir);
    // A node without sphwave: the first job fails, the others are cancelled.
    let o = Command::new("bash")
        .arg(chain.join("submit.sh"))
        .env("PATH", &path)
        .env("FAKE_SLURM", &slurm)
        .env("SPHWAVE", dir.join("no-such-sphwave"))
        .output()
        .unwrap();
    assert!(o.status.success(), "submit.sh: {}", stderr(&o));
    let rc = |j: usize| {
        std::fs::read_to_string(slurm.join(format!("{j}.rc")))
            .unwrap()
            .trim()
            .to_string()
    };
    assert_ne!(rc(1), "0");
    assert_eq!((rc(2), rc(3)), ("cancelled".into(), "cancelled".into()));
    assert!(!chain.join("run/calibration/state.txt").exists());
    // Submitted again with sphwave there: the calibration runs and converges.
    let o = Command::new("bash")
        .arg(chain.join("submit.sh"))
        .env("PATH", &path)
        .env("FAKE_SLURM", &slurm)
        .env_remove("SPHWAVE")
        .output()
        .unwrap();
    assert!(o.status.success(), "submit.sh: {}", stderr(&o));
    assert_eq!((rc(4), rc(5), rc(6)), ("0".into(), "0".into(), "0".into()));
    let one = dir.join("one");
    let o = sphwave(&["calibrate", s(&case), "--out", s(&one)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_calibration(&one, &chain.join("run"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn step_goes_on_only_with_its_own_calibration() {
    let dir = tmp("step");
    let case1 = surrogate_case(&dir, 1);
    let out = dir.join("out");
    // One iteration allowed: not converged, exit 1, the state kept.
    let o = sphwave(&["calibrate", s(&case1), "--out", s(&out), "--step", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["status"], "not_converged", "{v}");
    assert!(
        v["failure"]
            .as_str()
            .unwrap()
            .contains("not converged after 1 iteration"),
        "{v}"
    );
    let state = std::fs::read(out.join("calibration/state.txt")).unwrap();
    // Again: nothing more to run, the same failure, nothing written.
    let o = sphwave(&["calibrate", s(&case1), "--out", s(&out), "--step"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(out.join("calibration/state.txt")).unwrap(),
        state
    );
    // Another tolerance is another calibration: refused, the state untouched.
    let text = std::fs::read_to_string(&case1).unwrap();
    let other = dir.join("other.toml");
    std::fs::write(&other, set(&text, "calibration", "tolerance", "0.04")).unwrap();
    let o = sphwave(&["calibrate", s(&other), "--out", s(&out), "--step"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the state of another calibration"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(out.join("calibration/state.txt")).unwrap(),
        state
    );
    // So is another --end-time.
    let o = sphwave(&[
        "calibrate",
        s(&case1),
        "--out",
        s(&out),
        "--step",
        "--end-time",
        "30",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // More iterations allowed: the same calibration goes on, to the result of one command.
    let case4 = surrogate_case(&dir, 4);
    let o = sphwave(&["calibrate", s(&case4), "--out", s(&out), "--step", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json(&o)["status"], "converged");
    let one = dir.join("one");
    let o = sphwave(&["calibrate", s(&case4), "--out", s(&one)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_calibration(&one, &out);
    // A damaged state is named, and --force starts over.
    let path = out.join("calibration/state.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, &text[..text.len() / 2]).unwrap();
    let o = sphwave(&["calibrate", s(&case4), "--out", s(&out), "--step"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("truncated"), "{}", stderr(&o));
    let o = sphwave(&[
        "calibrate",
        s(&case4),
        "--out",
        s(&out),
        "--step",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["iterations"], 1, "{v}");
    let _ = std::fs::remove_dir_all(&dir);
}
