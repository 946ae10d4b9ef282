//! `sphwave study`: the cartesian product of `--vary KEY=V1,V2` over a case (or, with
//! `--one-at-a-time`, the case itself and each value varied alone), one run each under
//! `--out/<variant>/`, then `study.csv` and `speed_error.png`. Every variant is
//! validated and sized (nothing built) before the first run, so a bad value writes nothing.
//! The variants ([`variants`]), the rows of `study.csv` ([`Row`]) and the study's files
//! ([`write_outputs`]) are shared with `--emit slurm` ([`crate::scheduler`]) and `--collect`
//! ([`crate::collect`]).

use crate::case::Case;
use crate::cli::Cli;
use crate::error::CliError;
use crate::load::check;
use crate::output::OutDir;
use crate::run::run_plan;
use crate::validate::Plan;
use serde_json::Value;
use std::io::Write;
use std::path::Path;

const KEYS: &[&str] = &[
    "dp",
    "coefh",
    "coefsound",
    "cfl",
    "T",
    "H",
    "depth",
    "kernel",
    "viscosity",
    "diffusion",
    "integrator",
    "alpha",
    "nu",
    "delta",
    "diffusion_reference",
    "precision",
    "pressure_gradient",
    "shifting",
    "velocity_filter",
    "absorber",
];

fn parse_vary(v: &[String]) -> Result<Vec<(String, Vec<String>)>, CliError> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    let mut problems = Vec::new();
    for s in v {
        let Some((k, vals)) = s.split_once('=') else {
            problems.push(format!("--vary {s}: must be KEY=V1,V2,..."));
            continue;
        };
        let k = k.trim();
        if !KEYS.contains(&k) {
            problems.push(format!(
                "--vary {k}: unknown key, must be one of {}",
                KEYS.join(", ")
            ));
            continue;
        }
        let vals: Vec<String> = vals
            .split(',')
            .map(|x| x.trim().to_string())
            .filter(|x| !x.is_empty())
            .collect();
        if vals.is_empty() {
            problems.push(format!("--vary {k}: no values"));
            continue;
        }
        if out.iter().any(|(o, _)| o == k) {
            problems.push(format!("--vary {k}: given twice"));
            continue;
        }
        out.push((k.to_string(), vals));
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(CliError::Case(problems))
    }
}

fn set(c: &mut Case, key: &str, val: &str) -> Result<(), String> {
    let num = || {
        val.parse::<f64>()
            .map_err(|_| format!("--vary {key}={val}: not a number"))
    };
    let n = &mut c.numerics;
    match key {
        "dp" => n.dp = Some(num()?),
        "coefh" => n.coefh = num()?,
        "coefsound" => n.coefsound = num()?,
        "cfl" => n.cfl = num()?,
        "alpha" => n.alpha = Some(num()?),
        "nu" => n.nu = Some(num()?),
        "delta" => n.delta = Some(num()?),
        "kernel" => n.kernel = val.into(),
        "viscosity" => n.viscosity = val.into(),
        "diffusion" => n.diffusion = val.into(),
        "integrator" => n.integrator = val.into(),
        "diffusion_reference" => n.diffusion_reference = Some(val.into()),
        "precision" => n.precision = Some(val.into()),
        "pressure_gradient" => n.pressure_gradient = Some(val.into()),
        "shifting" => {
            n.shifting = val
                .parse::<bool>()
                .map_err(|_| format!("--vary shifting={val}: must be true or false"))?
        }
        // `0` or `none`: no filter.
        "velocity_filter" => {
            n.velocity_filter = match val {
                "none" | "0" => None,
                _ => Some(num()?),
            }
        }
        "absorber" => set_absorber(c, val)?,
        "T" | "H" => {
            let w = c.wave.get_or_insert_with(Default::default);
            if key == "T" {
                w.period = Some(num()?)
            } else {
                w.height = Some(num()?)
            }
        }
        "depth" => c.tank.get_or_insert_with(Default::default).depth = Some(num()?),
        _ => return Err(format!("--vary {key}: unknown key")),
    }
    Ok(())
}

/// `--vary absorber=KIND`: the case's absorber becomes a `KIND` (damping, beach, relaxation,
/// none) where the case's one began: a beach's toe at a zone's start and the other way round,
/// the fields the new kind does not use dropped and the rest left to their defaults.
fn set_absorber(c: &mut Case, kind: &str) -> Result<(), String> {
    let tank = c.tank.get_or_insert_with(Default::default);
    let a = tank.absorber.get_or_insert_with(Default::default);
    let old = a.kind.clone().unwrap_or_else(|| "damping".into());
    let begin = if old == "beach" {
        a.toe_over_lambda
    } else {
        a.start_over_lambda
    };
    let zone = |a: &mut crate::case::AbsorberSection| {
        a.toe_over_lambda = None;
        a.slope = None;
        if old == "beach" {
            a.start_over_lambda = begin;
            a.end_over_lambda = None;
        }
    };
    match kind {
        "damping" => {
            zone(a);
            a.rate = None;
        }
        "relaxation" => {
            zone(a);
            a.beta = None;
        }
        "beach" => {
            if old != "beach" {
                a.toe_over_lambda = begin;
                a.slope = None;
            }
            a.start_over_lambda = None;
            a.end_over_lambda = None;
            a.beta = None;
            a.rate = None;
        }
        "none" => {
            *a = Default::default();
        }
        _ => {
            return Err(format!(
                "--vary absorber={kind}: must be one of damping, beach, relaxation, none"
            ));
        }
    }
    a.kind = Some(kind.into());
    Ok(())
}

/// Which variants a study runs.
#[derive(Debug, Clone, Copy)]
pub struct Design<'a> {
    /// The `--vary KEY=V1,V2,...` arguments.
    pub vary: &'a [String],
    /// `false`: the cartesian product of the axes (first axis slowest); `true`: the case as
    /// it is (named after the case file's stem), then each value of each axis alone, in the
    /// order given.
    pub one_at_a_time: bool,
}

/// One variant of a study: the case with the varied values set, checked and sized.
pub struct Variant {
    /// `<stem>_<key><value>...`: the run folder and the `case` column of `study.csv`.
    pub name: String,
    /// The case with the varied values substituted and `name` set to the variant's.
    pub case: Case,
    /// The checked plan.
    pub plan: Plan,
}

/// The variants of `vary` over `case`, each validated and sized as a run of it would be;
/// every problem of every variant at once.
pub fn variants(
    case: &Case,
    base: &Path,
    stem: &str,
    design: Design,
    cli: &Cli,
) -> Result<Vec<Variant>, CliError> {
    let one_at_a_time = design.one_at_a_time;
    let axes = parse_vary(design.vary)?;
    let mut combos: Vec<Vec<(String, String)>> = vec![Vec::new()];
    if one_at_a_time {
        for (k, vals) in &axes {
            combos.extend(vals.iter().map(|v| vec![(k.clone(), v.clone())]));
        }
    }
    for (k, vals) in axes.iter().filter(|_| !one_at_a_time) {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                vals.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((k.clone(), v.clone()));
                    c
                })
            })
            .collect();
    }
    let mut out = Vec::new();
    let mut problems = Vec::new();
    for combo in &combos {
        let mut c = case.clone();
        let mut name = stem.to_string();
        for (k, v) in combo {
            if let Err(e) = set(&mut c, k, v) {
                problems.push(e);
            }
            name.push_str(&format!("_{k}{v}"));
        }
        c.name = Some(name.clone());
        match check(&c, base, cli) {
            Ok((plan, _)) => {
                if !cli.quiet {
                    for w in &plan.warnings {
                        eprintln!("{name}: warning: {w}");
                    }
                }
                out.push(Variant {
                    name,
                    case: c,
                    plan,
                })
            }
            Err(CliError::Case(v)) => {
                problems.extend(v.into_iter().map(|m| format!("{name}: {m}")))
            }
            Err(e) => problems.push(format!("{name}: {e}")),
        }
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(CliError::Case(problems))
    }
}

/// The analysis of one gauge, as `analysis.csv` has it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeResult {
    /// Position (design wavelengths from the paddle).
    pub x_over_lambda: f64,
    /// First-harmonic amplitude over the Airy target.
    pub amp_ratio: f64,
    /// Phase error (rad).
    pub phase_error: f64,
}

/// One row of `study.csv` and its point of the speed-against-error plot.
pub struct Row {
    /// The variant's name.
    pub name: String,
    /// The line of `study.csv` (without the newline).
    pub line: String,
    /// Particle-steps per second.
    pub pss: f64,
    /// `|amplitude ratio - 1|` at 1.5 wavelengths (NaN without an analysis).
    pub error: f64,
    /// The run's JSON summary.
    pub summary: Value,
}

/// The header of `study.csv`; `wall_s` and `particle_steps_per_s` are the run's timings, the
/// other columns are the case's and the run's numbers.
pub const CSV_HEADER: &str = "case,T,H,depth,dp,coefh,coefsound,particles,steps,wall_s,particle_steps_per_s,amp_ratio_1_5L,phase_err_1_5L,amp_ratio_3L,phase_err_3L,precision";

impl Row {
    /// The row of the run `name` of `plan`: `particles`, `steps`, `wall_s`, `pss` from the run,
    /// `gauges` its analysis (empty: none), `summary` its JSON summary.
    pub fn new(
        name: &str,
        plan: &Plan,
        (particles, steps, wall_s, pss): (u64, u64, f64, f64),
        gauges: &[GaugeResult],
        summary: Value,
    ) -> Self {
        let at = |x: f64| -> (f64, f64) {
            gauges
                .iter()
                .find(|g| (g.x_over_lambda - x).abs() < 0.02)
                .map_or((f64::NAN, f64::NAN), |g| (g.amp_ratio, g.phase_error))
        };
        let (a15, p15) = at(1.5);
        let (a3, p3) = at(3.0);
        let line = format!(
            "{name},{},{},{},{},{},{},{particles},{steps},{wall_s},{pss},{a15},{p15},{a3},{p3},{}",
            plan.period,
            plan.height,
            plan.depth,
            plan.dp,
            plan.coefh,
            plan.coefsound,
            plan.precision.name()
        );
        Self {
            name: name.to_string(),
            line,
            pss,
            error: (a15 - 1.0).abs(),
            summary,
        }
    }
}

/// Writes `study.csv`, `speed_error.png` and `summary.json` of `rows` into `root`; `fields`
/// go into the summary besides `runs` and `files` (which also lists `root.files` as they are
/// on entry). Returns the summary.
pub fn write_outputs(
    root: &mut OutDir,
    rows: &[Row],
    fields: serde_json::Map<String, Value>,
) -> Result<Value, CliError> {
    root.write("study.csv", |w| {
        writeln!(w, "{CSV_HEADER}")?;
        for r in rows {
            writeln!(w, "{}", r.line)?;
        }
        Ok(())
    })?;
    let pts: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| (r.name.clone(), r.pss, r.error))
        .collect();
    crate::plots::speed_error(root, &pts)?;
    root.files.push(root.root.join("summary.json"));
    let mut summary = serde_json::json!({
        "runs": rows.iter().map(|r| r.summary.clone()).collect::<Vec<_>>(),
        "files": root.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
    });
    summary
        .as_object_mut()
        .expect("a JSON object")
        .extend(fields);
    root.files.pop();
    crate::run::write_summary(root, &summary)?;
    Ok(summary)
}

/// Runs the study.
pub fn study(
    case: &Case,
    base: &Path,
    stem: &str,
    design: Design,
    cli: &Cli,
    opts: &crate::run::RunOpts,
) -> Result<(), CliError> {
    let variants = variants(case, base, stem, design, cli)?;
    let mut root = OutDir::new(&cli.out);
    root.prepare(cli.force)?;
    let mut rows = Vec::new();
    let mut failed = None;
    for Variant { name, plan, .. } in &variants {
        let mut out = OutDir::new(cli.out.join(name));
        let (summary, sim) = run_plan(plan, &mut out, opts)?;
        if !cli.quiet && !cli.json {
            crate::run::print_summary(&summary, &out.root);
        }
        // A run that failed or was interrupted has no analysis: its row's error columns stay
        // empty (NaN) rather than an analysis of the record up to the failure.
        let finished = sim.failure.is_none() && sim.interrupted.is_none();
        let analysis = finished
            .then(|| crate::run::analyse(plan, &sim).ok())
            .flatten();
        let gauges: Vec<GaugeResult> = analysis
            .map(|rep| {
                rep.iter()
                    .map(|g| GaugeResult {
                        x_over_lambda: g.x_over_lambda,
                        amp_ratio: g.amp_ratio,
                        phase_error: g.phase_error,
                    })
                    .collect()
            })
            .unwrap_or_default();
        let counts = (sim.particles as u64, sim.steps, sim.wall_s, sim.pss);
        rows.push(Row::new(name, plan, counts, &gauges, summary));
        if failed.is_none() {
            failed = sim.failure.as_ref().map(|f| format!("{name}: {f}"));
        }
        root.files.extend(out.files);
    }
    let mut fields = serde_json::Map::new();
    fields.insert("failure".into(), serde_json::json!(failed));
    fields.insert(
        "exit_code".into(),
        serde_json::json!(if failed.is_some() { 1 } else { 0 }),
    );
    let summary = write_outputs(&mut root, &rows, fields)?;
    root.finish();
    if cli.json {
        println!("{summary}");
    } else if !cli.quiet {
        eprintln!(
            "study: {} runs; {}",
            rows.len(),
            cli.out.join("study.csv").display()
        );
    }
    match failed {
        Some(f) => Err(CliError::Simulation(f)),
        None => Ok(()),
    }
}
