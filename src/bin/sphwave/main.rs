//! `sphwave`: the numerical wave tank from the command line.
//!
//! ```text
//! sphwave run [CASE]            # no CASE: the built-in small 2D regular-wave tank
//! sphwave run CASE --checkpoint-interval 1.0   # OUT/checkpoint.bin every simulated second
//! sphwave resume OUT [--end-time T]            # continue the run in OUT
//! sphwave validate CASE...      # check case files, write nothing
//! sphwave study CASE --vary dp=0.02,0.015 --vary coefh=1.2,1.5
//! sphwave calibrate CASE
//! sphwave case --print          # the default case, to start one's own
//! ```
//! Global options: `--out DIR` (default `out/`; a folder that holds a previous run's files is
//! refused unless `--force`), `--threads N`, `--end-time T`, `--max-particles N`, `--quiet`,
//! `--json`. Every case is sized before any work (particles, memory, steps; nothing built) and
//! refused above `--max-particles`; a design wave that breaks is warned about. Every output
//! file is written atomically (a temporary file in the same folder, synced, then renamed).
//! Ctrl-C or SIGTERM during `run` or `resume` stops after the current step, writes a
//! checkpoint and the outputs so far, and says how to resume.
//! Exit codes: 0 success, 2 case/validation/usage error (nothing written), 1 a simulation
//! failure or an output error, 130 interrupted (a checkpoint written).

mod calibrate;
mod case;
mod checkpoint;
mod dispatch;
mod error;
mod estimate;
mod interrupt;
mod output;
mod plots;
mod preflight;
mod progress;
mod run;
mod study;
mod validate;

use clap::{Parser, Subcommand};
use error::CliError;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// WCSPH numerical wave tank: run, study and calibrate TOML cases.
#[derive(Parser, Debug)]
#[command(name = "sphwave", version, about)]
pub struct Cli {
    /// Output folder (created only once the case is valid; one that holds a previous run's
    /// files is refused unless --force).
    #[arg(long, global = true, default_value = "out")]
    out: PathBuf,
    /// Replace the files of a previous run in --out.
    #[arg(long, global = true)]
    force: bool,
    /// Refuse a case of more particles than this (default: what 80 % of the available memory
    /// holds).
    #[arg(long, global = true)]
    max_particles: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    /// Simulated time (s), overriding the case's end_time.
    #[arg(long, global = true, allow_negative_numbers = true)]
    end_time: Option<f64>,
    /// No progress bar and no summary on stderr.
    #[arg(long, global = true)]
    quiet: bool,
    /// A machine-readable JSON summary on stdout (implies no progress bar).
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a case (no CASE: the built-in default case).
    Run {
        /// Case file (TOML).
        case: Option<PathBuf>,
        /// Write OUT/checkpoint.bin every this many simulated seconds (at the first gauge
        /// sample from then on) and at the end, for `sphwave resume OUT`.
        #[arg(long, allow_negative_numbers = true)]
        checkpoint_interval: Option<f64>,
    },
    /// Continue the run in a folder from its checkpoint.bin (to the run's end time, or
    /// --end-time), writing the same outputs as `run`.
    Resume {
        /// The output folder of the run.
        dir: PathBuf,
    },
    /// Validate case files (every problem is listed) and size them (particles, memory, steps;
    /// nothing is built); writes nothing.
    Validate {
        /// Case files (TOML); none: the built-in default case.
        cases: Vec<PathBuf>,
    },
    /// Run the cartesian product of parameter variations of a case.
    Study {
        /// Case file (TOML).
        case: PathBuf,
        /// `KEY=V1,V2,...` with KEY one of dp, coefh, coefsound, cfl, T (period), H (height),
        /// depth, kernel, viscosity, diffusion, integrator, alpha, nu, delta, precision;
        /// repeatable.
        #[arg(long)]
        vary: Vec<String>,
    },
    /// Calibrate the paddle signal at the case's control point.
    Calibrate {
        /// Case file (TOML) with a [calibration] section.
        case: PathBuf,
    },
    /// The default case file.
    Case {
        /// Print it on stdout.
        #[arg(long)]
        print: bool,
    },
}

/// Reads and parses a case file (`None`: the built-in default case).
pub fn load(path: Option<&Path>) -> Result<(case::Case, PathBuf, String), CliError> {
    let text = match path {
        None => case::DEFAULT_CASE.to_string(),
        Some(p) => std::fs::read_to_string(p)
            .map_err(|e| CliError::case(format!("{}: {e}", p.display())))?,
    };
    parse_case(&text, path)
}

/// Parses the text of a case file read from `path` (`None`: the built-in default case).
fn parse_case(text: &str, path: Option<&Path>) -> Result<(case::Case, PathBuf, String), CliError> {
    match path {
        None => Ok((
            case::parse(text).map_err(CliError::case)?,
            PathBuf::from("."),
            "default".into(),
        )),
        Some(p) => {
            let mut c =
                case::parse(text).map_err(|e| CliError::case(format!("{}: {e}", p.display())))?;
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into());
            if c.name.is_none() {
                c.name = Some(stem.clone());
            }
            let base = p.parent().map(Path::to_path_buf).unwrap_or_default();
            Ok((c, base, stem))
        }
    }
}

/// Validates and sizes a case (nothing is built): every problem of the case, then its size
/// against `--max-particles`, then the checks of the solver before its first step
/// ([`preflight`]). `validate`, `run`, `study` and `calibrate` all pass here, so a case that
/// validates runs.
pub fn check(
    c: &case::Case,
    base: &Path,
    cli: &Cli,
) -> Result<(validate::Plan, estimate::Estimate), CliError> {
    check_until(c, base, cli, cli.end_time)
}

/// [`check`] with the end time `end_time` instead of the command line's.
fn check_until(
    c: &case::Case,
    base: &Path,
    cli: &Cli,
    end_time: Option<f64>,
) -> Result<(validate::Plan, estimate::Estimate), CliError> {
    let plan = validate::validate(c, base, end_time).map_err(CliError::Case)?;
    let est = estimate::estimate(&plan)?;
    estimate::check_limit(&plan, &est, cli.max_particles)?;
    preflight::preflight(&plan)?;
    Ok((plan, est))
}

/// The warnings and the size of a checked case on stderr (warnings unless `--quiet`, the size
/// unless `--quiet` or `--json`).
fn report(cli: &Cli, label: &str, plan: &validate::Plan, est: &estimate::Estimate) {
    if !cli.quiet {
        for w in &plan.warnings {
            eprintln!("{label}: warning: {w}");
        }
        if !cli.json {
            eprintln!("{}", est.line(label, plan.end_time));
        }
    }
}

fn main_inner(cli: &Cli) -> Result<(), CliError> {
    if cli.max_particles == Some(0) {
        return Err(CliError::Usage("--max-particles = 0: must be >= 1".into()));
    }
    if cli.threads == Some(0) {
        return Err(CliError::case("--threads = 0: must be >= 1"));
    }
    // The command runs on a worker of its pool: every parallel loop of a step is then a
    // fork-join inside the pool, not a job sent in from outside it and waited for (which
    // costs the small tanks a large share of their step).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cli.threads.unwrap_or(0))
        .build()
        .map_err(|e| CliError::case(format!("--threads: {e}")))?;
    pool.install(|| command(cli))
}

/// The command of `cli`, run on a worker of the thread pool.
fn command(cli: &Cli) -> Result<(), CliError> {
    let opts = run::RunOpts {
        progress: !cli.quiet && !cli.json,
        verbose: !cli.quiet && !cli.json,
        checkpoint: None,
    };
    match &cli.command {
        Command::Case { print } => {
            if *print {
                print!("{}", case::DEFAULT_CASE);
            } else {
                eprintln!("use `sphwave case --print > my_case.toml` to start a case of your own");
            }
            Ok(())
        }
        Command::Validate { cases } => {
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
                    let plan =
                        validate::validate(&c, &base, cli.end_time).map_err(CliError::Case)?;
                    let est = estimate::estimate(&plan)?;
                    report(cli, &name, &plan, &est);
                    warnings.extend(plan.warnings.iter().map(|w| format!("{name}: {w}")));
                    let mut e = est.to_json();
                    e["case"] = serde_json::json!(name);
                    e["max_particles"] =
                        serde_json::json!(estimate::limit(&est, cli.max_particles).0);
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
        Command::Run {
            case,
            checkpoint_interval,
        } => {
            if let Some(dt) = *checkpoint_interval {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(CliError::Usage(format!(
                        "--checkpoint-interval {dt}: must be finite and > 0 (s)"
                    )));
                }
            }
            let text = match case {
                None => case::DEFAULT_CASE.to_string(),
                Some(p) => std::fs::read_to_string(p)
                    .map_err(|e| CliError::case(format!("{}: {e}", p.display())))?,
            };
            let (c, base, _) = parse_case(&text, case.as_deref())?;
            let (plan, est) = check(&c, &base, cli)?;
            report(cli, &plan.name, &plan, &est);
            let mut out = output::OutDir::new(&cli.out);
            out.prepare(cli.force)?;
            let record = checkpoint::RunRecord {
                case_text: text,
                case_path: case
                    .as_ref()
                    .map_or(String::new(), |p| p.display().to_string()),
                base: std::fs::canonicalize(&base).unwrap_or(base),
                end_time: cli.end_time,
                interval: *checkpoint_interval,
            };
            let opts = run::RunOpts {
                checkpoint: Some(run::Checkpointing {
                    record,
                    resume: None,
                }),
                ..opts
            };
            simulate(cli, &plan, out, &cli.out, &opts, false)
        }
        Command::Resume { dir } => {
            let file = dir.join(checkpoint::FILE);
            let bytes = std::fs::read(&file)
                .map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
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
        Command::Study { case, vary } => {
            let (c, base, stem) = load(Some(case))?;
            study::study(&c, &base, &stem, vary, cli, &opts)
        }
        Command::Calibrate { case } => {
            let (c, base, _) = load(Some(case))?;
            let (plan, est) = check(&c, &base, cli)?;
            report(cli, &plan.name, &plan, &est);
            calibrate::calibrate(&plan, &cli.out, cli.force, cli.json, &opts)
        }
    }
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
        (None, Some(t)) => Err(CliError::Interrupted(format!(
            "interrupted at t = {t} s: the checkpoint and the outputs so far are in {}; \
             continue with: sphwave resume {}",
            shown.display(),
            shown.display()
        ))),
        (None, None) => Ok(()),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match main_inner(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprint!("sphwave: {e}");
            // `validate --json` has printed its problems in its own summary.
            let reported = matches!(e, CliError::Reported(_) | CliError::Interrupted(_))
                || matches!(cli.command, Command::Validate { .. });
            if cli.json && !reported {
                let msgs = match &e {
                    CliError::Case(v) => v.clone(),
                    other => vec![other.to_string().trim_end().to_string()],
                };
                println!(
                    "{}",
                    serde_json::json!({"error": msgs, "exit_code": e.code()})
                );
            }
            ExitCode::from(e.code())
        }
    }
}
