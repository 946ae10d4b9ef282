//! `sphwave study`: the cartesian product of `--vary KEY=V1,V2` over a case, one run each
//! under `--out/<variant>/`, then `study.csv` and `speed_error.png`. Every variant is
//! validated and sized (nothing built) before the first run, so a bad value writes nothing.

use crate::case::Case;
use crate::cli::Cli;
use crate::error::CliError;
use crate::load::check;
use crate::output::OutDir;
use crate::run::run_plan;
use crate::validate::Plan;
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
    "precision",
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
        "precision" => n.precision = Some(val.into()),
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

/// Runs the study.
pub fn study(
    case: &Case,
    base: &Path,
    stem: &str,
    vary: &[String],
    cli: &Cli,
    opts: &crate::run::RunOpts,
) -> Result<(), CliError> {
    let axes = parse_vary(vary)?;
    // The cartesian product, first axis slowest.
    let mut combos: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (k, vals) in &axes {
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
    let mut plans: Vec<(String, Plan)> = Vec::new();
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
            Ok((p, _)) => {
                if !cli.quiet {
                    for w in &p.warnings {
                        eprintln!("{name}: warning: {w}");
                    }
                }
                plans.push((name, p))
            }
            Err(CliError::Case(v)) => {
                problems.extend(v.into_iter().map(|m| format!("{name}: {m}")))
            }
            Err(e) => problems.push(format!("{name}: {e}")),
        }
    }
    if !problems.is_empty() {
        return Err(CliError::Case(problems));
    }
    let mut root = OutDir::new(&cli.out);
    root.prepare(cli.force)?;
    let mut rows = Vec::new();
    let mut summaries = Vec::new();
    let mut failed = None;
    for (name, plan) in &plans {
        let mut out = OutDir::new(cli.out.join(name));
        let (summary, sim) = run_plan(plan, &mut out, opts)?;
        if !cli.quiet && !cli.json {
            crate::run::print_summary(&summary, &out.root);
        }
        let rep = crate::run::analyse(plan, &sim).ok();
        let at = |x: f64| -> (f64, f64) {
            rep.as_ref()
                .and_then(|r| r.iter().find(|g| (g.x_over_lambda - x).abs() < 0.02))
                .map_or((f64::NAN, f64::NAN), |g| (g.amp_ratio, g.phase_error))
        };
        let (a15, p15) = at(1.5);
        let (a3, p3) = at(3.0);
        rows.push(format!(
            "{name},{},{},{},{},{},{},{},{},{},{},{a15},{p15},{a3},{p3},{}",
            plan.period,
            plan.height,
            plan.depth,
            plan.dp,
            plan.coefh,
            plan.coefsound,
            sim.particles,
            sim.steps,
            sim.wall_s,
            sim.pss,
            plan.precision.name()
        ));
        if failed.is_none() {
            failed = sim.failure.as_ref().map(|f| format!("{name}: {f}"));
        }
        root.files.extend(out.files);
        summaries.push((name.clone(), sim.pss, (a15 - 1.0).abs(), summary));
    }
    root.write("study.csv", |w| {
        writeln!(
            w,
            "case,T,H,depth,dp,coefh,coefsound,particles,steps,wall_s,particle_steps_per_s,amp_ratio_1_5L,phase_err_1_5L,amp_ratio_3L,phase_err_3L,precision"
        )?;
        for r in &rows {
            writeln!(w, "{r}")?;
        }
        Ok(())
    })?;
    let pts: Vec<(String, f64, f64)> = summaries
        .iter()
        .map(|(n, s, e, _)| (n.clone(), *s, *e))
        .collect();
    crate::plots::speed_error(&mut root, &pts)?;
    root.files.push(root.root.join("summary.json"));
    let summary = serde_json::json!({
        "runs": summaries.iter().map(|s| s.3.clone()).collect::<Vec<_>>(),
        "files": root.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "failure": failed,
        "exit_code": if failed.is_some() { 1 } else { 0 },
    });
    root.files.pop();
    crate::run::write_summary(&mut root, &summary)?;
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
