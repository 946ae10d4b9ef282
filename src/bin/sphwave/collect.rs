//! `sphwave study --collect DIR`: `study.csv`, `speed_error.png` and `summary.json` of the
//! finished rows of a study emitted with `--emit slurm` ([`crate::scheduler`]), written into
//! `DIR` as `sphwave study` writes them ([`crate::study::write_outputs`]).
//!
//! The rows are the lines of `DIR/rows.txt`. A row is finished when its `DIR/runs/<row>/`
//! holds the `summary.json` of a run that ended without a failure (exit code 0); its line of
//! `study.csv` comes from that summary (particles, steps, timings), from its
//! `analysis.csv` (the amplitude ratios and phase errors, read back exactly; none when the run
//! was too short for an analysis, as in `sphwave study`) and from the plan of
//! `DIR/rows/<row>.toml` (period, height, depth, dp, coefh, coefsound, precision). Every
//! other row is listed with why, on stderr and under `unfinished` in the summary:
//!
//! - `missing`: no `summary.json` (not run yet, still running, killed, or refused before the
//!   run: its log `DIR/logs/<i>.out` says which);
//! - `failed`: the run failed (e.g. a blow-up), or its files do not read;
//! - `interrupted`: stopped by SIGTERM (e.g. at the job's time limit) with a checkpoint:
//!   `sphwave resume DIR/runs/<row>` continues it.
//!
//! The exit code is 0 when every row finished, [`INCOMPLETE`] (3) otherwise (the files are written
//! for the rows that finished either way; collecting again after rerunning the others
//! replaces them).

use crate::cli::Cli;
use crate::error::{CliError, INCOMPLETE};
use crate::output::OutDir;
use crate::scheduler::safe_name;
use crate::study::{GaugeResult, Row, write_outputs};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A row that did not finish.
#[derive(Debug, Clone, PartialEq)]
pub struct Unfinished {
    /// `missing`, `failed` or `interrupted`.
    pub state: &'static str,
    /// Why.
    pub reason: String,
}

impl Unfinished {
    fn failed(reason: impl Into<String>) -> Self {
        Self {
            state: "failed",
            reason: reason.into(),
        }
    }
}

/// The gauges of an `analysis.csv` (columns by name, numbers read back exactly).
pub fn read_analysis(text: &str) -> Result<Vec<GaugeResult>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| format!("no column `{name}`"))
    };
    let (x, a, p) = (
        col("x_over_lambda")?,
        col("amp_ratio")?,
        col("phase_err_rad")?,
    );
    let mut out = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |j: usize| -> Result<f64, String> {
            f.get(j)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| format!("line {}: column {} is not a number", i + 2, j + 1))
        };
        out.push(GaugeResult {
            x_over_lambda: num(x)?,
            amp_ratio: num(a)?,
            phase_error: num(p)?,
        });
    }
    Ok(out)
}

/// The state of the row `name` in `dir`: its line of `study.csv`, or why it has none.
fn row(dir: &Path, name: &str) -> Result<Row, Unfinished> {
    let run = dir.join("runs").join(name);
    let file = run.join("summary.json");
    let text = match std::fs::read_to_string(&file) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(Unfinished {
                state: "missing",
                reason: format!(
                    "no {}: not run yet, still running, or stopped before its first output",
                    file.display()
                ),
            });
        }
        Err(e) => return Err(Unfinished::failed(format!("{}: {e}", file.display()))),
    };
    let summary: Value = serde_json::from_str(&text)
        .map_err(|e| Unfinished::failed(format!("{}: {e}", file.display())))?;
    if let Some(t) = summary.get("interrupted_at").and_then(Value::as_f64) {
        return Err(Unfinished {
            state: "interrupted",
            reason: format!(
                "stopped at t = {t} s with a checkpoint; continue with: sphwave resume {}",
                run.display()
            ),
        });
    }
    if let Some(f) = summary.get("failure").and_then(Value::as_str) {
        return Err(Unfinished::failed(f));
    }
    match summary.get("exit_code").and_then(Value::as_u64) {
        Some(0) => {}
        c => {
            return Err(Unfinished::failed(format!(
                "{}: exit code {}",
                file.display(),
                c.map_or("absent".into(), |c| c.to_string())
            )));
        }
    }
    if summary.get("case").and_then(Value::as_str) != Some(name) {
        return Err(Unfinished::failed(format!(
            "{}: the summary of case {}, not of this row",
            file.display(),
            summary.get("case").unwrap_or(&Value::Null)
        )));
    }
    let case = dir.join("rows").join(format!("{name}.toml"));
    let plan = crate::load::load(Some(&case))
        .and_then(|(c, base, _)| crate::validate::validate(&c, &base, None).map_err(CliError::Case))
        .map_err(|e| Unfinished::failed(e.to_string().trim_end().replace('\n', " ")))?;
    let count = |k: &str| {
        summary
            .get(k)
            .and_then(Value::as_u64)
            .ok_or_else(|| Unfinished::failed(format!("{}: no `{k}`", file.display())))
    };
    let time = |k: &str| {
        summary
            .get(k)
            .and_then(Value::as_f64)
            .ok_or_else(|| Unfinished::failed(format!("{}: no `{k}`", file.display())))
    };
    let counts = (
        count("particles")?,
        count("steps")?,
        time("wall_s")?,
        time("particle_steps_per_s")?,
    );
    let analysis = run.join("analysis.csv");
    let gauges = match std::fs::read_to_string(&analysis) {
        Ok(t) => read_analysis(&t)
            .map_err(|e| Unfinished::failed(format!("{}: {e}", analysis.display())))?,
        // No analysis (too short a run, or no wave tank): the columns are NaN, as in
        // `sphwave study`.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(Unfinished::failed(format!("{}: {e}", analysis.display()))),
    };
    Ok(Row::new(name, &plan, counts, &gauges, summary))
}

/// The rows of `dir/rows.txt`.
fn rows_of(dir: &Path) -> Result<Vec<String>, CliError> {
    let file = dir.join("rows.txt");
    let text = std::fs::read_to_string(&file).map_err(|e| {
        CliError::Usage(format!(
            "--collect {}: {}: {e} (not a folder written by `sphwave study --emit slurm`?)",
            dir.display(),
            file.display()
        ))
    })?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if !safe_name(line) {
            return Err(CliError::Usage(format!(
                "--collect {}: line {} of rows.txt, `{line}`: not a row name",
                dir.display(),
                i + 1
            )));
        }
        rows.push(line.to_string());
    }
    if rows.is_empty() {
        return Err(CliError::Usage(format!(
            "--collect {}: rows.txt lists no row",
            dir.display()
        )));
    }
    Ok(rows)
}

/// `sphwave study --collect DIR`: see the [module documentation](self).
pub fn collect(dir: &Path, cli: &Cli) -> Result<(), CliError> {
    if !dir.is_dir() {
        return Err(CliError::Usage(format!(
            "--collect {}: not a folder",
            dir.display()
        )));
    }
    let names = rows_of(dir)?;
    let mut rows = Vec::new();
    let mut unfinished: Vec<(usize, &str, Unfinished)> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        match row(dir, name) {
            Ok(r) => rows.push(r),
            Err(u) => unfinished.push((i, name, u)),
        }
    }
    let log = |i: usize| dir.join("logs").join(format!("{i}.out"));
    let mut root = OutDir::new(dir);
    for r in &rows {
        if let Some(files) = r.summary.get("files").and_then(Value::as_array) {
            root.files
                .extend(files.iter().filter_map(|f| f.as_str().map(PathBuf::from)));
        }
    }
    let indices = unfinished
        .iter()
        .map(|u| u.0.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let rerun = format!(
        "sbatch --array={indices} {}",
        dir.join("study.sbatch").display()
    );
    let mut fields = serde_json::Map::new();
    fields.insert("rows".into(), json!(names.len()));
    fields.insert(
        "finished".into(),
        json!(rows.iter().map(|r| &r.name).collect::<Vec<_>>()),
    );
    fields.insert(
        "unfinished".into(),
        json!(
            unfinished
                .iter()
                .map(|(i, n, u)| json!({"row": n, "index": i, "state": u.state,
                                       "reason": u.reason, "log": log(*i).display().to_string()}))
                .collect::<Vec<_>>()
        ),
    );
    fields.insert(
        "failure".into(),
        json!(
            unfinished
                .first()
                .map(|(_, n, u)| format!("{n}: {}: {}", u.state, u.reason))
        ),
    );
    fields.insert(
        "rerun".into(),
        json!((!unfinished.is_empty()).then_some(&rerun)),
    );
    fields.insert(
        "exit_code".into(),
        json!(if unfinished.is_empty() { 0 } else { INCOMPLETE }),
    );
    let summary = write_outputs(&mut root, &rows, fields)?;
    if cli.json {
        println!("{summary}");
    } else if !cli.quiet {
        eprintln!(
            "study --collect: {} of {} rows finished; {}",
            rows.len(),
            names.len(),
            dir.join("study.csv").display()
        );
    }
    if unfinished.is_empty() {
        return Ok(());
    }
    if !cli.quiet {
        for (i, n, u) in &unfinished {
            eprintln!(
                "  {n} (task {i}): {}: {}; log {}",
                u.state,
                u.reason,
                log(*i).display()
            );
        }
    }
    Err(CliError::Incomplete(format!(
        "{} of {} rows not finished: {}; rerun them with: {rerun}",
        unfinished.len(),
        names.len(),
        unfinished
            .iter()
            .map(|u| u.1)
            .collect::<Vec<_>>()
            .join(", ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analysis_reads_back_exactly_and_names_a_bad_column() {
        let a = 0.1f64 + 0.2;
        let text = format!(
            "x_m,x_over_lambda,amp_ratio,phase_err_rad,second_ratio,mean_m\n1,1.5,{a},-0.25,0,0\n"
        );
        let g = read_analysis(&text).unwrap();
        assert_eq!(g.len(), 1);
        assert_eq!(g[0].amp_ratio.to_bits(), a.to_bits());
        assert_eq!(g[0].x_over_lambda, 1.5);
        assert_eq!(g[0].phase_error, -0.25);
        let e = read_analysis("x_m,amp_ratio\n").unwrap_err();
        assert!(e.contains("x_over_lambda"), "{e}");
        let e = read_analysis("x_over_lambda,amp_ratio,phase_err_rad\n1.5,x,0\n").unwrap_err();
        assert!(e.contains("line 2"), "{e}");
    }

    #[test]
    fn a_row_is_missing_failed_or_interrupted_by_its_summary() {
        let dir = std::env::temp_dir().join(format!("sphwave-collect-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let run = |n: &str| dir.join("runs").join(n);
        assert_eq!(row(&dir, "a").err().map(|u| u.state), Some("missing"));
        std::fs::create_dir_all(run("b")).unwrap();
        std::fs::write(
            run("b").join("summary.json"),
            r#"{"case": "b", "failure": "numerical blow-up at t = 0.5 s", "exit_code": 1}"#,
        )
        .unwrap();
        let u = row(&dir, "b").err().unwrap();
        assert_eq!(u.state, "failed");
        assert!(u.reason.contains("blow-up"), "{u:?}");
        std::fs::create_dir_all(run("c")).unwrap();
        std::fs::write(
            run("c").join("summary.json"),
            r#"{"case": "c", "failure": null, "interrupted_at": 1.25, "exit_code": 130}"#,
        )
        .unwrap();
        let u = row(&dir, "c").err().unwrap();
        assert_eq!(u.state, "interrupted");
        assert!(u.reason.contains("sphwave resume"), "{u:?}");
        std::fs::create_dir_all(run("d")).unwrap();
        std::fs::write(run("d").join("summary.json"), "{").unwrap();
        assert_eq!(row(&dir, "d").err().map(|u| u.state), Some("failed"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
