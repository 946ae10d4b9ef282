//! `sphwave`: the numerical wave tank from the command line.
//!
//! ```text
//! sphwave run [CASE]            # no CASE: the built-in small 2D regular-wave tank
//! sphwave run CASE --checkpoint-interval 1.0   # OUT/checkpoint.bin every simulated second
//! sphwave resume OUT [--end-time T]            # continue the run in OUT
//! sphwave validate CASE...      # check case files, write nothing
//! sphwave study CASE --vary dp=0.02,0.015 --vary coefh=1.2,1.5
//! sphwave study CASE --vary dp=0.02,0.015 --emit slurm DIR   # a Slurm job array, one task a row
//! sphwave study --collect DIR   # study.csv of the rows that ran
//! sphwave calibrate CASE
//! sphwave calibrate CASE --step --out DIR       # the next iteration of the calibration in DIR
//! sphwave calibrate CASE --emit slurm DIR       # a chain of Slurm jobs, one iteration each
//! sphwave case --print          # the default case, to start one's own
//! ```
//! Global options: `--out DIR` (default `out/`; a folder that holds a previous run's files is
//! refused unless `--force`), `--threads N`, `--end-time T`, `--max-particles N`, `--quiet`,
//! `--json`. Every case is sized before any work (particles, memory, steps; nothing built) and
//! refused above `--max-particles`; a design wave that breaks is warned about. Every output
//! file is written atomically (a temporary file in the same folder, synced, then renamed).
//! Ctrl-C or SIGTERM during `run` or `resume` stops after the current step, writes a
//! checkpoint and the outputs so far, and says how to resume.
//! `mpirun -np N sphwave run CASE` (built with the feature `mpi`) splits the run over N
//! processes, rank 0 writing the outputs.
//! Exit codes: 0 success, 2 case/validation/usage error (nothing written), 1 a simulation
//! failure or an output error, 3 `study --collect` found rows not finished (the others
//! collected), 130 interrupted (a checkpoint written).

mod calibrate;
mod calibrate_chain;
mod case;
mod checkpoint;
mod cli;
mod collect;
mod commands;
mod configure;
mod dispatch;
mod error;
mod estimate;
mod interrupt;
mod load;
mod output;
mod plots;
mod preflight;
mod progress;
mod ranks;
mod run;
mod scheduler;
mod sim_output;
mod study;
mod validate;

use clap::Parser;
use cli::{Cli, Command};
use error::CliError;
use load::{check, load, report};
use std::process::ExitCode;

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
        Command::Validate { cases } => commands::validate_cases(cli, cases),
        Command::Run {
            case,
            checkpoint_interval,
        } => commands::run_case(cli, case.as_deref(), *checkpoint_interval, opts),
        Command::Resume { dir } => commands::resume_run(cli, dir, opts),
        Command::Study {
            collect: Some(dir), ..
        } => collect::collect(dir, cli),
        Command::Study {
            case: Some(case),
            vary,
            one_at_a_time,
            emit,
            collect: None,
        } => {
            let (c, base, stem) = load(Some(case))?;
            let design = study::Design {
                vary,
                one_at_a_time: *one_at_a_time,
            };
            match emit {
                Some(e) => scheduler::emit(&c, case, &base, &stem, design, e, cli),
                None => study::study(&c, &base, &stem, design, cli, &opts),
            }
        }
        Command::Study { case: None, .. } => Err(CliError::Usage(
            "study: no CASE: `sphwave study CASE --vary KEY=V1,V2 [--emit slurm DIR]` runs (or \
             emits) a study, `sphwave study --collect DIR` gathers an emitted one"
                .into(),
        )),
        Command::Calibrate { case, step, emit } => {
            let (c, base, stem) = load(Some(case))?;
            let (plan, est) = check(&c, &base, cli)?;
            report(cli, &plan.name, &plan, &est);
            if let Some(e) = emit {
                return calibrate_chain::emit(&c, &plan, case, &base, &stem, e, cli);
            }
            let mode = if *step {
                calibrate::Mode::Step
            } else {
                calibrate::Mode::All
            };
            calibrate::calibrate(&plan, &cli.out, cli.force, cli.json, &opts, mode)
        }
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
    let mut cli = cli;
    if let Err(e) = ranks::init() {
        eprint!("sphwave: {e}");
        return ExitCode::from(e.code());
    }
    if ranks::size() > 1 && !matches!(cli.command, Command::Run { .. }) {
        ranks::finish();
        if ranks::rank() == 0 {
            eprintln!("sphwave: only `run` runs over MPI ranks: start the others without mpirun");
        }
        return ExitCode::from(2);
    }
    if ranks::rank() > 0 {
        // Rank 0 writes the outputs and speaks; the others run the same command into a
        // private folder, removed at the end.
        cli.out = ranks::scratch_out();
        cli.force = true;
        cli.quiet = true;
        cli.json = false;
    }
    let result = main_inner(&cli);
    ranks::finish();
    if ranks::rank() > 0 {
        let _ = std::fs::remove_dir_all(&cli.out);
        return match result {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => ExitCode::from(e.code()),
        };
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprint!("sphwave: {e}");
            // `validate --json` has printed its problems in its own summary.
            let reported = matches!(
                e,
                CliError::Reported(_) | CliError::Interrupted(_) | CliError::Incomplete(_)
            ) || matches!(cli.command, Command::Validate { .. });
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
