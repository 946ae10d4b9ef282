//! Loading a case, checking it before any work and reporting its warnings and size: the steps
//! that `validate`, `run`, `resume`, `study` and `calibrate` share.

use crate::cli::Cli;
use crate::error::CliError;
use crate::{case, estimate, preflight, validate};
use std::path::{Path, PathBuf};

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
pub fn parse_case(
    text: &str,
    path: Option<&Path>,
) -> Result<(case::Case, PathBuf, String), CliError> {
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
pub fn check_until(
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
pub fn report(cli: &Cli, label: &str, plan: &validate::Plan, est: &estimate::Estimate) {
    if !cli.quiet {
        for w in &plan.warnings {
            eprintln!("{label}: warning: {w}");
        }
        if !cli.json {
            eprintln!("{}", est.line(label, plan.end_time));
        }
    }
}
