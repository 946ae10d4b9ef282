//! The command line: global options and subcommands (clap).

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// WCSPH numerical wave tank: run, study and calibrate TOML cases.
#[derive(Parser, Debug)]
#[command(name = "sphwave", version, about)]
pub struct Cli {
    /// Output folder (created only once the case is valid; one that holds a previous run's
    /// files is refused unless --force).
    #[arg(long, global = true, default_value = "out")]
    pub out: PathBuf,
    /// Replace the files of a previous run in --out.
    #[arg(long, global = true)]
    pub force: bool,
    /// Refuse a case of more particles than this (default: what 80 % of the available memory
    /// holds).
    #[arg(long, global = true)]
    pub max_particles: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// Simulated time (s), overriding the case's end_time.
    #[arg(long, global = true, allow_negative_numbers = true)]
    pub end_time: Option<f64>,
    /// No progress bar and no summary on stderr.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// A machine-readable JSON summary on stdout (implies no progress bar).
    #[arg(long, global = true)]
    pub json: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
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
    /// Run the cartesian product of parameter variations of a case; or write it as a Slurm job
    /// array (--emit slurm DIR), or gather the rows of one that ran (--collect DIR).
    Study {
        /// Case file (TOML); required unless --collect.
        case: Option<PathBuf>,
        /// `KEY=V1,V2,...` with KEY one of dp, coefh, coefsound, cfl, T (period), H (height),
        /// depth, kernel, viscosity, diffusion, integrator, alpha, nu, delta,
        /// diffusion_reference, precision, pressure_gradient, shifting (true, false), absorber
        /// (damping, beach, relaxation, none: the new absorber begins where the case's began);
        /// repeatable.
        #[arg(long)]
        vary: Vec<String>,
        /// Instead of the cartesian product: the case as it is, then each value of each
        /// --vary alone (a one-factor-at-a-time study).
        #[arg(long)]
        one_at_a_time: bool,
        /// `slurm DIR`: instead of running the rows, write DIR/rows/ROW.toml (one complete
        /// case per row), DIR/rows.txt and the job array DIR/study.sbatch (submit with
        /// `sbatch DIR/study.sbatch`); see docs/scheduler.md.
        #[arg(long, num_args = 2, value_names = ["FORMAT", "DIR"])]
        emit: Option<Vec<String>>,
        /// DIR/study.csv, speed_error.png and summary.json of the finished rows of a study
        /// written with --emit slurm DIR; exit code 3 (the rows named) if some did not finish.
        #[arg(
            long,
            value_name = "DIR",
            conflicts_with_all = ["case", "vary", "one_at_a_time", "emit"]
        )]
        collect: Option<PathBuf>,
    },
    /// Calibrate the paddle signal at the case's control point.
    Calibrate {
        /// Case file (TOML) with a [calibration] section.
        case: PathBuf,
        /// Run one iteration: the next one of the calibration in --out (its
        /// calibration/state.txt), or the first one of a new calibration; exit code 0 also
        /// when more iterations are to run, and at once when the calibration has converged.
        #[arg(long)]
        step: bool,
        /// Write the calibration as a chain of Slurm jobs, one iteration each, instead of
        /// running it: --emit slurm DIR (see docs/scheduler.md).
        #[arg(
            long,
            num_args = 2,
            value_names = ["FORMAT", "DIR"],
            conflicts_with = "step"
        )]
        emit: Option<Vec<String>>,
    },
    /// The default case file.
    Case {
        /// Print it on stdout.
        #[arg(long)]
        print: bool,
    },
}
