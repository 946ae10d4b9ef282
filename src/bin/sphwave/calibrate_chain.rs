//! `sphwave calibrate CASE --emit slurm DIR`: a calibration as a chain of Slurm jobs, one
//! iteration each, instead of one long job.
//!
//! The iterations of a calibration depend on each other, so they cannot be a job array: job
//! `k + 1` must start after job `k` has written the state. `DIR` then holds:
//!
//! - `case.toml`: the complete case (paths made absolute, `end_time` from `--end-time`), read
//!   back and checked to give the same plan before anything is written;
//! - `calibrate.sbatch`: one job, one iteration: `sphwave calibrate DIR/case.toml --out
//!   DIR/run --step`, which continues from `DIR/run/calibration/state.txt` (the first job
//!   begins it), writes the state and every output after its iteration, exits 0 when the
//!   iteration ran (converged or not, while iterations are left), 1 when it failed or was the
//!   last one allowed without converging, and ends at once, with 0, once the calibration has
//!   converged;
//! - `submit.sh`: submits `calibration.max_iterations` such jobs, each with
//!   `--dependency=afterok:<the previous one>` and `--kill-on-invalid-dep=yes` (a failed
//!   iteration cancels the rest of the chain instead of leaving it pending); its arguments go
//!   to every `sbatch` (`DIR/submit.sh --time=01:00:00 --partition=short`);
//! - `run/` and `logs/`, empty (Slurm writes job `j`'s output to `logs/j.out`).
//!
//! After a failure, `DIR/submit.sh` again continues from the state: the failed iteration runs
//! again. See docs/scheduler.md.

use crate::case::Case;
use crate::cli::Cli;
use crate::error::CliError;
use crate::output::OutDir;
use crate::scheduler::{
    complete_case_text, emit_args, executable, previous, remove_previous, safe_name, script_dir,
    sh_quote,
};
use crate::study::Variant;
use crate::validate::Plan;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The names an emit writes at the top of its folder.
const EMITTED: &[&str] = &["case.toml", "calibrate.sbatch", "submit.sh", "run", "logs"];

/// What the scripts hold.
struct Scripts<'a> {
    /// The absolute folder.
    dir: &'a str,
    /// The default command.
    exe: &'a str,
    /// The case file's stem (the job name).
    stem: &'a str,
    /// `calibration.max_iterations`: the jobs of the chain.
    jobs: usize,
    /// `--cpus-per-task`, the default `--threads`.
    cpus: usize,
    /// `--max-particles`.
    max_particles: Option<u64>,
}

impl Scripts<'_> {
    /// The text of `calibrate.sbatch`: one iteration.
    fn job(&self) -> String {
        let (dir, stem, cpus, jobs) = (self.dir, self.stem, self.cpus, self.jobs);
        let extra = self
            .max_particles
            .map(|n| format!(" --max-particles {n}"))
            .unwrap_or_default();
        let qdir = sh_quote(dir);
        let qexe = sh_quote(self.exe);
        format!(
            r#"#!/bin/bash
#SBATCH --job-name=sphwave-cal-{stem}
#SBATCH --output={dir}/logs/%j.out
#SBATCH --cpus-per-task={cpus}
#
# One iteration of a sphwave calibration (written by `sphwave calibrate --emit slurm`):
# the next one of the calibration in {dir}/run, from its calibration/state.txt (the first
# job begins it). {dir}/submit.sh submits {jobs} of these as a chain. Exit status: 0 when the
# iteration ran (more may follow) and at once when the calibration has converged; 1 when the
# iteration failed or was the last allowed without converging.
# SPHWAVE=/path/to/sphwave (exported to the job) runs another sphwave than the one below.
set -u
dir={qdir}
default_sphwave={qexe}
sphwave=${{SPHWAVE:-$default_sphwave}}
echo "sphwave calibrate: job ${{SLURM_JOB_ID:-(not under Slurm)}}, one iteration, on ${{SLURMD_NODENAME:-${{HOSTNAME:-this host}}}}"
exec "$sphwave" calibrate "$dir/case.toml" --out "$dir/run" --step --threads "${{SLURM_CPUS_PER_TASK:-{cpus}}}"{extra}
"#
        )
    }

    /// The text of `submit.sh`: the chain.
    fn submit(&self) -> String {
        let (dir, jobs) = (self.dir, self.jobs);
        let qdir = sh_quote(dir);
        format!(
            r#"#!/bin/bash
# Submits the calibration in {dir} as a chain of {jobs} Slurm jobs (calibration.max_iterations),
# one iteration each, every job after the one before has ended well
# (--dependency=afterok); a failed iteration cancels the rest (--kill-on-invalid-dep=yes).
# Jobs that start after the calibration has converged end at once. Written by
# `sphwave calibrate --emit slurm`. Usage:
#   {dir}/submit.sh [SBATCH OPTIONS...]     e.g. --time=01:00:00 --partition=short
# (the options go to every job). After a failure, run it again: the chain goes on from the
# state in run/calibration/state.txt, the failed iteration first.
set -eu
dir={qdir}
jobs={jobs}
previous=
for ((i = 1; i <= jobs; i++)); do
    if [ -z "$previous" ]; then
        id=$(sbatch --parsable "$@" "$dir/calibrate.sbatch")
    else
        id=$(sbatch --parsable --dependency="afterok:$previous" --kill-on-invalid-dep=yes "$@" "$dir/calibrate.sbatch")
    fi
    previous=${{id%%;*}}
    echo "iteration $i of $jobs: job $previous"
done
echo "outputs: $dir/run (summary.json, calibration/); logs: $dir/logs/"
"#
        )
    }
}

/// `sphwave calibrate CASE --emit FORMAT DIR`: see the [module documentation](self).
pub fn emit(
    case: &Case,
    plan: &Plan,
    case_path: &Path,
    base: &Path,
    stem: &str,
    emit: &[String],
    cli: &Cli,
) -> Result<(), CliError> {
    let (_, dir) = emit_args(emit)?;
    let Some(cal) = &plan.calibration else {
        return Err(CliError::case(
            "calibration: missing (`sphwave calibrate` needs a [calibration] section)",
        ));
    };
    let dir_arg = PathBuf::from(dir);
    let abs_dir = script_dir(&dir_arg)?;
    if !safe_name(stem) {
        return Err(CliError::Usage(format!(
            "--emit slurm: the case file's stem `{stem}` names the jobs and must be ASCII \
             letters, digits, `.`, `_`, `+` or `-`; rename the case file"
        )));
    }
    let from = crate::scheduler::absolute(case_path, "CASE")
        .unwrap_or_else(|_| case_path.display().to_string());
    let variant = Variant {
        name: plan.name.clone(),
        case: case.clone(),
        plan: plan.clone(),
    };
    let text = complete_case_text(
        &variant,
        base,
        cli.end_time,
        &format!(
            "# The case of the calibration emitted from {from} by `sphwave calibrate --emit \
             slurm`.\n# Complete on its own; calibrate.sbatch runs one iteration of it.\n"
        ),
    )?;
    let exe = std::env::current_exe()
        .map_err(|e| CliError::Io(format!("the path of this sphwave: {e}")))
        .and_then(|p| crate::scheduler::absolute(&p, "the path of this sphwave"))?;
    let scripts = Scripts {
        dir: &abs_dir,
        exe: &exe,
        stem,
        jobs: cal.max_iterations,
        cpus: cli.threads.unwrap_or(1),
        max_particles: cli.max_particles,
    };
    // Everything is valid: from here on files are written.
    let root_path = PathBuf::from(&abs_dir);
    let found = previous(&root_path, EMITTED);
    if !found.is_empty() {
        if !cli.force {
            return Err(CliError::Usage(format!(
                "--emit slurm {}: the folder holds a previous calibration's files ({}); choose \
                 another folder, or pass --force to replace them (run/ included)",
                dir_arg.display(),
                found.join(", ")
            )));
        }
        remove_previous(&root_path, &found)?;
    }
    let mut root = OutDir::new(&root_path);
    root.prepare(cli.force)?;
    root.write("case.toml", |w| Ok(w.write_all(text.as_bytes())?))?;
    root.write("calibrate.sbatch", |w| {
        Ok(w.write_all(scripts.job().as_bytes())?)
    })?;
    root.write("submit.sh", |w| {
        Ok(w.write_all(scripts.submit().as_bytes())?)
    })?;
    let job = root_path.join("calibrate.sbatch");
    let submit = root_path.join("submit.sh");
    executable(&job)?;
    executable(&submit)?;
    for d in ["run", "logs"] {
        let p = root_path.join(d);
        std::fs::create_dir_all(&p).map_err(|e| CliError::Io(format!("{}: {e}", p.display())))?;
    }
    let outputs = root_path.join("run");
    if cli.json {
        println!(
            "{}",
            serde_json::json!({
                "dir": abs_dir,
                "case": root_path.join("case.toml").display().to_string(),
                "jobs": cal.max_iterations,
                "script": job.display().to_string(),
                "files": root.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                "submit": submit.display().to_string(),
                "outputs": outputs.display().to_string(),
                "exit_code": 0,
            })
        );
    } else if !cli.quiet {
        eprintln!(
            "calibrate: a chain of {} jobs written to {abs_dir}; submit with: {}; outputs in {}",
            cal.max_iterations,
            submit.display(),
            outputs.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scripts() -> Scripts<'static> {
        Scripts {
            dir: "/d",
            exe: "/bin/sphwave",
            stem: "focused",
            jobs: 4,
            cpus: 2,
            max_particles: Some(5000),
        }
    }

    #[test]
    fn the_job_runs_one_step_of_the_calibration_in_run() {
        let s = scripts().job();
        assert!(
            s.starts_with("#!/bin/bash\n#SBATCH --job-name=sphwave-cal-focused\n"),
            "{s}"
        );
        assert!(s.contains("#SBATCH --output=/d/logs/%j.out\n"), "{s}");
        assert!(s.contains("#SBATCH --cpus-per-task=2\n"), "{s}");
        assert!(
            s.contains(
                "exec \"$sphwave\" calibrate \"$dir/case.toml\" --out \"$dir/run\" --step \
                 --threads \"${SLURM_CPUS_PER_TASK:-2}\" --max-particles 5000\n"
            ),
            "{s}"
        );
    }

    #[test]
    fn the_chain_depends_on_the_job_before() {
        let s = scripts().submit();
        assert!(s.contains("jobs=4\n"), "{s}");
        assert!(
            s.contains(
                "--dependency=\"afterok:$previous\" --kill-on-invalid-dep=yes \"$@\" \
                 \"$dir/calibrate.sbatch\""
            ),
            "{s}"
        );
    }
}
