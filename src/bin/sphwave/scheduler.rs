//! `sphwave study CASE --vary ... --emit slurm DIR`: the rows of a study as a Slurm job array,
//! one array task per row, instead of running them one after the other.
//!
//! Every variant is validated and sized exactly as `sphwave study` does it
//! ([`crate::study::variants`]), and nothing is written if any variant is invalid. Then `DIR`
//! holds:
//!
//! - `rows/<variant>.toml`: the complete case of the row, the varied values substituted,
//!   `name` the variant's, the paths of `wave.file` and `calibration.record` made absolute and
//!   `end_time` set from `--end-time` when given: `sphwave run` on this file alone runs the row
//!   that `sphwave study` would run (the file is read back and checked to give the same plan
//!   before anything is written);
//! - `rows.txt`: one variant name per line; line `i` (from 0) is array task `i`;
//! - `study.sbatch`: the job array (`#SBATCH --array=0-(N-1)`, `--job-name=sphwave-<stem>`,
//!   `--output=DIR/logs/%a.out`, `--cpus-per-task` = `--threads`, default 1). Task `i` reads
//!   `SLURM_ARRAY_TASK_ID`, takes line `i` of `rows.txt` and runs
//!   `sphwave run DIR/rows/<row>.toml --out DIR/runs/<row> --force --threads
//!   ${SLURM_CPUS_PER_TASK:-<cpus>}` (plus `--end-time` and `--max-particles` when the study
//!   was given them) with `exec`, so the task's exit status is the run's and Slurm's SIGTERM
//!   at the time limit reaches the run (which then writes a checkpoint). The command is the
//!   absolute path of the `sphwave` that emitted the script unless the environment variable
//!   `SPHWAVE` names another;
//! - `runs/` and `logs/`, empty: a task writes only in `runs/<row>/` (and Slurm in its log),
//!   so a row that fails leaves the others alone; `--force` lets a resubmitted row replace its
//!   own previous files.
//!
//! A `DIR` that holds the files of a previous emit (or of a collect) is refused unless
//! `--force`, which removes them first (`rows/`, `runs/`, `logs/` included); `--out` is not
//! used. `sphwave study --collect DIR` ([`crate::collect`]) then gathers the finished rows.
//! See docs/scheduler.md.

use crate::case::Case;
use crate::cli::Cli;
use crate::error::CliError;
use crate::output::OutDir;
use crate::study::{Design, Variant, variants};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The formats of `--emit`.
const FORMATS: &[&str] = &["slurm"];

/// The names an emit (and a collect after it) writes at the top of its folder.
const EMITTED: &[&str] = &[
    "rows.txt",
    "study.sbatch",
    "rows",
    "runs",
    "logs",
    "study.csv",
    "speed_error.png",
    "summary.json",
];

/// Whether `name` is a row name that the script, `rows.txt` and the file names carry as it
/// is: ASCII letters, digits, `.`, `_`, `+`, `-`.
pub fn safe_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._+-".contains(c))
}

/// `s` quoted for the shell (single quotes).
pub fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// `path` made absolute and written as UTF-8, or the problem named after `what`.
pub fn absolute(path: &Path, what: &str) -> Result<String, CliError> {
    let abs = std::fs::canonicalize(path)
        .or_else(|_| std::path::absolute(path))
        .map_err(|e| CliError::Usage(format!("{what} {}: {e}", path.display())))?;
    abs.to_str().map(str::to_string).ok_or_else(|| {
        CliError::Usage(format!(
            "{what} {}: the path is not UTF-8, which a case file cannot hold",
            abs.display()
        ))
    })
}

/// The case of a row: `variant`'s, with its relative file paths (relative to `base`, the
/// case file's folder) made absolute and `end_time` from the command line.
fn row_case(variant: &Variant, base: &Path, end_time: Option<f64>) -> Result<Case, CliError> {
    let mut c = variant.case.clone();
    let fix = |key: &str, p: &mut String| -> Result<(), CliError> {
        if Path::new(p.as_str()).is_relative() {
            *p = absolute(&base.join(p.as_str()), key)?;
        }
        Ok(())
    };
    if let Some(f) = c.wave.as_mut().and_then(|w| w.file.as_mut()) {
        fix("wave.file", f)?;
    }
    if let Some(f) = c.calibration.as_mut().and_then(|w| w.record.as_mut()) {
        fix("calibration.record", f)?;
    }
    if end_time.is_some() {
        c.end_time = end_time;
    }
    Ok(c)
}

/// The text of the row file of `variant` of the case file `case_path`, checked to give the
/// same plan when read back on its own.
fn row_text(
    variant: &Variant,
    base: &Path,
    case_path: &Path,
    end_time: Option<f64>,
) -> Result<String, CliError> {
    let name = &variant.name;
    let from = absolute(case_path, "CASE").unwrap_or_else(|_| case_path.display().to_string());
    complete_case_text(
        variant,
        base,
        end_time,
        &format!(
            "# sphwave study row `{name}` of {from}, written by `sphwave study --emit slurm`.\n\
             # Complete on its own: `sphwave run {name}.toml` runs this row.\n"
        ),
    )
}

/// The text of a case file complete on its own (`header`, then `variant`'s case with its
/// relative paths made absolute and `end_time` from the command line), checked to give the
/// variant's plan when read back.
pub fn complete_case_text(
    variant: &Variant,
    base: &Path,
    end_time: Option<f64>,
    header: &str,
) -> Result<String, CliError> {
    let name = &variant.name;
    let c = row_case(variant, base, end_time)?;
    let body = toml::to_string(&c)
        .map_err(|e| CliError::Io(format!("{name}: the case cannot be written as TOML: {e}")))?;
    let text = format!("{header}{body}");
    // Read back as `sphwave run` will read it: the same plan as the study's (the warnings
    // aside, which name where the end time came from).
    let back = crate::case::parse(&text)
        .map_err(|e| CliError::Io(format!("{name}: the row file does not read back: {e}")))?;
    let plan = crate::validate::validate(&back, base, None).map_err(|v| {
        CliError::Io(format!(
            "{name}: the row file does not validate on its own: {}",
            v.join("; ")
        ))
    })?;
    let strip = |p: &crate::validate::Plan| {
        let mut p = p.clone();
        p.warnings.clear();
        format!("{p:?}")
    };
    if strip(&plan) != strip(&variant.plan) {
        return Err(CliError::Io(format!(
            "{name}: the row file does not reproduce the variant (a value that TOML does not \
             carry exactly)"
        )));
    }
    Ok(text)
}

/// What the script's configuration holds.
struct Script<'a> {
    /// The absolute folder.
    dir: &'a str,
    /// The default command.
    exe: &'a str,
    /// The case file's stem (the job name).
    stem: &'a str,
    /// The rows.
    rows: usize,
    /// `--cpus-per-task`, the default `--threads`.
    cpus: usize,
    /// `--end-time`.
    end_time: Option<f64>,
    /// `--max-particles`.
    max_particles: Option<u64>,
}

impl Script<'_> {
    /// The text of `study.sbatch`.
    fn text(&self) -> String {
        let last = self.rows - 1;
        let mut extra = String::new();
        if let Some(t) = self.end_time {
            extra.push_str(&format!(" --end-time {t}"));
        }
        if let Some(n) = self.max_particles {
            extra.push_str(&format!(" --max-particles {n}"));
        }
        let (dir, exe, stem, rows, cpus) = (self.dir, self.exe, self.stem, self.rows, self.cpus);
        let qdir = sh_quote(dir);
        let qexe = sh_quote(exe);
        format!(
            r#"#!/bin/bash
#SBATCH --job-name=sphwave-{stem}
#SBATCH --array=0-{last}
#SBATCH --output={dir}/logs/%a.out
#SBATCH --cpus-per-task={cpus}
#
# The {rows} rows of a sphwave study as a Slurm job array (written by
# `sphwave study --emit slurm`). Submit with
#   sbatch {dir}/study.sbatch
# (options on the sbatch command line override the lines above, e.g. --time, --partition,
# --mem, --array=0-{last}%10 to run at most 10 rows at once, --array=2,5 to rerun two rows).
# Task i runs the row on line i (from 0) of rows.txt and writes only in runs/<row>/; its
# exit status is the run's. Then gather the finished rows with
#   sphwave study --collect {dir}
# SPHWAVE=/path/to/sphwave (exported to the job) runs another sphwave than the one below.
set -u
dir={qdir}
default_sphwave={qexe}
sphwave=${{SPHWAVE:-$default_sphwave}}
task=${{SLURM_ARRAY_TASK_ID:-}}
case $task in
''|*[!0-9]*)
    echo "study.sbatch: SLURM_ARRAY_TASK_ID = '$task': not an array index; submit with sbatch, or set it (0 to {last}) to run one row" >&2
    exit 2
    ;;
esac
row=$(sed -n "$((10#$task + 1))p" "$dir/rows.txt")
if [ -z "$row" ]; then
    echo "study.sbatch: no row $task in $dir/rows.txt (the rows are 0 to {last})" >&2
    exit 2
fi
echo "sphwave study: task $task, row $row, on ${{SLURMD_NODENAME:-${{HOSTNAME:-this host}}}}"
exec "$sphwave" run "$dir/rows/$row.toml" --out "$dir/runs/$row" --force --threads "${{SLURM_CPUS_PER_TASK:-{cpus}}}"{extra}
"#
        )
    }
}

/// The previous emit's (or collect's) files at the top of `dir`: those of `names` there.
pub fn previous(dir: &Path, names: &[&str]) -> Vec<String> {
    names
        .iter()
        .filter(|n| dir.join(n).exists())
        .map(|n| n.to_string())
        .collect()
}

/// Removes the previous emit's files from `dir` (`--force`).
pub fn remove_previous(dir: &Path, found: &[String]) -> Result<(), CliError> {
    for n in found {
        let p = dir.join(n);
        let r = if p.is_dir() {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        r.map_err(|e| CliError::Io(format!("{}: {e}", p.display())))?;
    }
    Ok(())
}

/// Makes the script `path` executable (on Unix).
pub fn executable(path: &Path) -> Result<(), CliError> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| CliError::Io(format!("{}: {e}", path.display())))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}

/// The format of `--emit FORMAT DIR`, checked (`slurm`), and `DIR`.
pub fn emit_args(emit: &[String]) -> Result<(&str, &str), CliError> {
    let [format, dir] = emit else {
        return Err(CliError::Usage(
            "--emit: must be FORMAT DIR (e.g. --emit slurm study_dir)".into(),
        ));
    };
    if !FORMATS.contains(&format.as_str()) {
        return Err(CliError::Usage(format!(
            "--emit {format}: unknown format, must be one of {}",
            FORMATS.join(", ")
        )));
    }
    Ok((format, dir))
}

/// `dir` made absolute, refused when it holds what `#SBATCH` lines cannot carry.
pub fn script_dir(dir: &Path) -> Result<String, CliError> {
    let abs_dir = absolute(dir, "--emit slurm")?;
    if abs_dir
        .chars()
        .any(|c| c.is_whitespace() || c.is_control() || "%\"'\\".contains(c))
    {
        return Err(CliError::Usage(format!(
            "--emit slurm {abs_dir}: the path holds a space, a quote, a backslash or a `%`, \
             which #SBATCH lines do not carry; choose another folder"
        )));
    }
    Ok(abs_dir)
}

/// `sphwave study CASE --vary ... --emit FORMAT DIR`: see the [module documentation](self).
/// `case_path` is the case file, `base` its folder, `stem` its stem; `emit` the two values
/// of `--emit`.
pub fn emit(
    case: &Case,
    case_path: &Path,
    base: &Path,
    stem: &str,
    design: Design,
    emit: &[String],
    cli: &Cli,
) -> Result<(), CliError> {
    let (_, dir) = emit_args(emit)?;
    let dir_arg = PathBuf::from(dir);
    let abs_dir = script_dir(&dir_arg)?;
    let variants = variants(case, base, stem, design, cli)?;
    let mut problems = Vec::new();
    for (i, v) in variants.iter().enumerate() {
        if !safe_name(&v.name) {
            problems.push(format!(
                "--emit slurm: row `{}`: a row name must be ASCII letters, digits, `.`, `_`, `+` \
                 or `-` (it is the case file's stem and the varied values; rename the case \
                 file)",
                v.name
            ));
        } else if variants[..i].iter().any(|w| w.name == v.name) {
            problems.push(format!(
                "--emit slurm: row `{}` twice (a value given twice in --vary?)",
                v.name
            ));
        }
    }
    if !problems.is_empty() {
        return Err(CliError::Case(problems));
    }
    let texts = variants
        .iter()
        .map(|v| row_text(v, base, case_path, cli.end_time))
        .collect::<Result<Vec<_>, _>>()?;
    let exe = std::env::current_exe()
        .map_err(|e| CliError::Io(format!("the path of this sphwave: {e}")))
        .and_then(|p| absolute(&p, "the path of this sphwave"))?;
    let script = Script {
        dir: &abs_dir,
        exe: &exe,
        stem,
        rows: variants.len(),
        cpus: cli.threads.unwrap_or(1),
        end_time: cli.end_time,
        max_particles: cli.max_particles,
    }
    .text();
    // Everything is valid: from here on files are written.
    let root_path = PathBuf::from(&abs_dir);
    let found = previous(&root_path, EMITTED);
    if !found.is_empty() {
        if !cli.force {
            return Err(CliError::Usage(format!(
                "--emit slurm {}: the folder holds a previous study's files ({}); choose another \
                 folder, or pass --force to replace them (runs/ included)",
                dir_arg.display(),
                found.join(", ")
            )));
        }
        remove_previous(&root_path, &found)?;
    }
    let mut root = OutDir::new(&root_path);
    root.prepare(cli.force)?;
    for (v, text) in variants.iter().zip(&texts) {
        root.write(&format!("rows/{}.toml", v.name), |w| {
            Ok(w.write_all(text.as_bytes())?)
        })?;
    }
    root.write("rows.txt", |w| {
        for v in &variants {
            writeln!(w, "{}", v.name)?;
        }
        Ok(())
    })?;
    root.write("study.sbatch", |w| Ok(w.write_all(script.as_bytes())?))?;
    let sbatch = root_path.join("study.sbatch");
    executable(&sbatch)?;
    for d in ["runs", "logs"] {
        let p = root_path.join(d);
        std::fs::create_dir_all(&p).map_err(|e| CliError::Io(format!("{}: {e}", p.display())))?;
    }
    let submit = format!("sbatch {}", sbatch.display());
    let collect = format!("sphwave study --collect {abs_dir}");
    if cli.json {
        println!(
            "{}",
            serde_json::json!({
                "dir": abs_dir,
                "rows": variants.iter().map(|v| &v.name).collect::<Vec<_>>(),
                "script": sbatch.display().to_string(),
                "files": root.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                "submit": submit,
                "collect": collect,
                "exit_code": 0,
            })
        );
    } else if !cli.quiet {
        eprintln!(
            "study: {} rows written to {abs_dir}; submit with: {submit}; then: {collect}",
            variants.len()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_quotes() {
        assert!(safe_name("default_dp0.02_coefh1.3"));
        assert!(safe_name("a+b-c_1e-6"));
        assert!(!safe_name("my case_dp0.02"));
        assert!(!safe_name(".hidden"));
        assert!(!safe_name("a/b"));
        assert!(!safe_name(""));
        assert_eq!(sh_quote("/a b/it's"), r"'/a b/it'\''s'");
    }

    #[test]
    fn the_script_runs_the_row_of_the_task() {
        let s = Script {
            dir: "/d",
            exe: "/bin/sphwave",
            stem: "tank",
            rows: 4,
            cpus: 2,
            end_time: Some(0.25),
            max_particles: None,
        }
        .text();
        assert!(
            s.starts_with("#!/bin/bash\n#SBATCH --job-name=sphwave-tank\n"),
            "{s}"
        );
        assert!(s.contains("#SBATCH --array=0-3\n"), "{s}");
        assert!(s.contains("#SBATCH --output=/d/logs/%a.out\n"), "{s}");
        assert!(s.contains("#SBATCH --cpus-per-task=2\n"), "{s}");
        assert!(
            s.contains(
                "exec \"$sphwave\" run \"$dir/rows/$row.toml\" --out \"$dir/runs/$row\" \
                 --force --threads \"${SLURM_CPUS_PER_TASK:-2}\" --end-time 0.25\n"
            ),
            "{s}"
        );
        assert!(s.contains("default_sphwave='/bin/sphwave'\n"), "{s}");
    }
}
