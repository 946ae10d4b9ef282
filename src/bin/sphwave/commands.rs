//! The bodies of `validate`, `run` and `resume`.

use crate::cli::Cli;
use crate::error::CliError;
use crate::load::{check, check_until, load, parse_case, report};
use crate::{case, checkpoint, estimate, interrupt, output, preflight, run, validate};
use std::path::{Path, PathBuf};

/// `sphwave validate CASES...`: every problem of every case (none: the built-in default
/// case), with the sizes; writes nothing.
pub fn validate_cases(cli: &Cli, cases: &[PathBuf]) -> Result<(), CliError> {
    let list: Vec<Option<&Path>> = if cases.is_empty() {
        vec![None]
    } else {
        cases.iter().map(|p| Some(p.as_path())).collect()
    };
    let mut problems = Vec::new();
    let mut ok = Vec::new();
    let mut warnings = Vec::new();
    let mut estimates = Vec::new();
    for p in list {
        let name = p.map_or("default".to_string(), |p| p.display().to_string());
        // The size is reported even when it is what refuses the case.
        let r = load(p).and_then(|(c, base, _)| {
            let plan = validate::validate(&c, &base, cli.end_time).map_err(CliError::Case)?;
            let est = estimate::estimate(&plan)?;
            report(cli, &name, &plan, &est);
            warnings.extend(plan.warnings.iter().map(|w| format!("{name}: {w}")));
            let mut e = est.to_json();
            e["case"] = serde_json::json!(name);
            e["max_particles"] = serde_json::json!(estimate::limit(&est, cli.max_particles).0);
            estimates.push(e);
            estimate::check_limit(&plan, &est, cli.max_particles)?;
            preflight::preflight(&plan)
        });
        match r {
            Ok(_) => ok.push(name),
            // Each problem names its file once (a file that does not load names
            // itself).
            Err(CliError::Case(v)) => problems.extend(v.into_iter().map(|m| {
                if m.starts_with(&format!("{name}: ")) {
                    m
                } else {
                    format!("{name}: {m}")
                }
            })),
            Err(e) => problems.push(format!("{name}: {e}")),
        }
    }
    if cli.json {
        println!(
            "{}",
            serde_json::json!({"valid": ok, "problems": problems,
                               "warnings": warnings, "estimates": estimates})
        );
    } else if !cli.quiet {
        for n in &ok {
            eprintln!("{n}: valid");
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(CliError::Case(problems))
    }
}

/// `sphwave run [CASE]`: checks the case (none: the built-in default case), prepares the
/// output folder and runs it, with a checkpoint every `checkpoint_interval` simulated seconds.
pub fn run_case(
    cli: &Cli,
    case: Option<&Path>,
    checkpoint_interval: Option<f64>,
    opts: run::RunOpts,
) -> Result<(), CliError> {
    if let Some(dt) = checkpoint_interval
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(CliError::Usage(format!(
            "--checkpoint-interval {dt}: must be finite and > 0 (s)"
        )));
    }
    let text = match case {
        None => case::DEFAULT_CASE.to_string(),
        Some(p) => std::fs::read_to_string(p)
            .map_err(|e| CliError::case(format!("{}: {e}", p.display())))?,
    };
    let (c, base, _) = parse_case(&text, case)?;
    let (mut plan, est) = check(&c, &base, cli)?;
    report(cli, &plan.name, &plan, &est);
    if crate::ranks::rank() > 0 {
        // The other ranks' outputs go to a private folder removed at the end: no plots to
        // draw there (drawing takes no part in the run's collective steps).
        plan.plots = false;
    }
    if checkpoint_interval.is_some() && crate::ranks::size() > 1 {
        return Err(CliError::Usage(
            "--checkpoint-interval: a run split over MPI ranks cannot be checkpointed yet".into(),
        ));
    }
    let mut out = output::OutDir::new(&cli.out);
    let prepared = out.prepare(cli.force);
    if !crate::ranks::agree(prepared.is_ok()) {
        prepared?;
        return Err(CliError::Usage(
            "rank 0 could not prepare the output folder (its message says why)".into(),
        ));
    }
    let split = crate::ranks::size() > 1;
    let record = checkpoint::RunRecord {
        case_text: text,
        case_path: case.map_or(String::new(), |p| p.display().to_string()),
        base: std::fs::canonicalize(&base).unwrap_or(base),
        end_time: cli.end_time,
        interval: checkpoint_interval,
    };
    let opts = run::RunOpts {
        // A split run stops on Ctrl-C too, with the outputs so far but no checkpoint.
        checkpoint: (!split).then_some(run::Checkpointing {
            record,
            resume: None,
        }),
        ..opts
    };
    simulate(cli, &plan, out, &cli.out, &opts, false)
}

/// `sphwave resume DIR`: continues the run in `dir` from its checkpoint.
pub fn resume_run(cli: &Cli, dir: &Path, opts: run::RunOpts) -> Result<(), CliError> {
    let file = dir.join(checkpoint::FILE);
    let bytes =
        std::fs::read(&file).map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
    let saved = checkpoint::decode(&bytes)
        .map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
    let r = &saved.run;
    let path = (!r.case_path.is_empty()).then(|| PathBuf::from(&r.case_path));
    let (mut c, _, _) = parse_case(&r.case_text, path.as_deref())?;
    if let Some(p) = &path {
        // The stem of the file as it was run, wherever it is now.
        if c.name.is_none() {
            c.name = p.file_stem().map(|s| s.to_string_lossy().into_owned());
        }
    }
    let end_time = cli.end_time.or(r.end_time);
    let (plan, est) = check_until(&c, &r.base, cli, end_time)?;
    report(cli, &plan.name, &plan, &est);
    let mut out = output::OutDir::new(dir);
    out.prepare_resume()?;
    let mut record = saved.run.clone();
    record.end_time = end_time;
    let opts = run::RunOpts {
        checkpoint: Some(run::Checkpointing {
            record,
            resume: Some(saved),
        }),
        ..opts
    };
    simulate(cli, &plan, out, dir, &opts, true)
}

/// `run` and `resume`: runs the plan into `out` (shown as `shown`) with Ctrl-C / SIGTERM
/// handled, prints the summary, and turns a failure or an interruption into the error that
/// gives the exit code.
fn simulate(
    cli: &Cli,
    plan: &validate::Plan,
    mut out: output::OutDir,
    shown: &Path,
    opts: &run::RunOpts,
    resuming: bool,
) -> Result<(), CliError> {
    interrupt::install().map_err(CliError::Io)?;
    let (summary, sim) = match run::run_plan(plan, &mut out, opts) {
        Ok(r) => r,
        Err(e) => {
            if !resuming {
                out.abandon();
            }
            return Err(e);
        }
    };
    if !resuming {
        out.finish();
    }
    if cli.json {
        println!("{summary}");
    } else if !cli.quiet {
        run::print_summary(&summary, shown);
    }
    match (sim.failure, sim.interrupted) {
        (Some(f), _) if cli.json => Err(CliError::Reported(f)),
        (Some(f), _) => Err(CliError::Simulation(f)),
        (None, Some(t)) if crate::ranks::size() > 1 => Err(CliError::Interrupted(format!(
            "interrupted at t = {t} s: the outputs so far are in {} (a run split over MPI \
             ranks writes no checkpoint yet)",
            shown.display()
        ))),
        (None, Some(t)) => Err(CliError::Interrupted(format!(
            "interrupted at t = {t} s: the checkpoint and the outputs so far are in {}; \
             continue with: sphwave resume {}",
            shown.display(),
            shown.display()
        ))),
        (None, None) => Ok(()),
    }
}
