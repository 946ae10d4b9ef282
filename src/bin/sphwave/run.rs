//! `sphwave run`: one simulation, its gauge CSV, VTK snapshots, analysis, plots and summary.

use crate::checkpoint::{self, Counters, RunRecord, Saved};
use crate::configure::configure;
use crate::dispatch::{Runner, Setup};
use crate::error::CliError;
pub use crate::output::OutDir;
use crate::plots;
use crate::progress::Progress;
use crate::sim_output::SimOutput;
use crate::validate::{Plan, rename};
use serde_json::{Value, json};
use sphwave::Real;
use sphwave::integrator::Integrator;
use sphwave::io::write_vtk_legacy;
use sphwave::kernel::Kernel;
use sphwave::particles::Particles;
use sphwave::physics::{DensityDiffusion, Viscosity};
use sphwave::probe::GaugeRecorder;
use sphwave::solver::{BaseBuilder, DynSolver, SimulationError, Solver};
use sphwave::tank::HarmonicReport;
use std::io::Write;
use std::path::Path;

/// Run-time options from the command line.
#[derive(Debug, Clone)]
pub struct RunOpts {
    /// Show the progress bar.
    pub progress: bool,
    /// Print human-readable lines on stdout.
    pub verbose: bool,
    /// `run` and `resume`: checkpoints (and the stop on Ctrl-C / SIGTERM); `None` for the
    /// runs of `study`.
    pub checkpoint: Option<Checkpointing>,
}

/// The checkpoints of a `run` or `resume` (see [`crate::checkpoint`]).
#[derive(Debug, Clone)]
pub struct Checkpointing {
    /// The run as started, written into each checkpoint.
    pub record: RunRecord,
    /// `resume`: the checkpoint to continue from.
    pub resume: Option<Saved>,
}

/// The fields of a particle state that a VTK snapshot shows, copied at each gauge sample so
/// that a run that blows up can still write the last good state.
struct LastGood<T: Real, const D: usize> {
    particles: Particles<T, D>,
    time: f64,
}

impl<T: Real, const D: usize> LastGood<T, D> {
    fn keep(&mut self, p: &Particles<T, D>, time: f64) {
        let q = &mut self.particles;
        q.pos.clone_from(&p.pos);
        q.vel.clone_from(&p.vel);
        q.rho.clone_from(&p.rho);
        q.press.clone_from(&p.press);
        q.kind.clone_from(&p.kind);
        q.id.clone_from(&p.id);
        self.time = time;
    }
}

/// Builds the solver, runs it with gauges, VTK snapshots and progress; writes `gauges.csv`
/// and the snapshots into `out`.
pub struct Simulate<'a> {
    /// Output folder.
    pub out: &'a mut OutDir,
    /// Options.
    pub opts: &'a RunOpts,
}

fn config_err(e: sphwave::ConfigError) -> CliError {
    CliError::case(rename(e).to_string())
}

/// Writes `checkpoint.bin` (atomically): the run, the counters, the gauge records and the
/// solver state.
fn write_checkpoint<T: Real, const D: usize>(
    out: &mut OutDir,
    record: &RunRecord,
    counters: &Counters,
    rec: &GaugeRecorder<T, D>,
    s: &dyn DynSolver<T, D>,
) -> Result<(), CliError> {
    let mut state = Vec::new();
    s.save_state(&mut state)
        .map_err(|e| CliError::Io(format!("{}: {e}", checkpoint::FILE)))?;
    let cols: Vec<&[f64]> = (0..rec.labels().len())
        .map(|i| rec.column(i).unwrap_or(&[]))
        .collect();
    let bytes = checkpoint::encode(record, counters, rec.times(), &cols, &state);
    out.write(checkpoint::FILE, |w| Ok(w.write_all(&bytes)?))
}

impl Runner for Simulate<'_> {
    type Out = Result<SimOutput, CliError>;

    fn run<const D: usize, K, V, I, F, T>(
        self,
        plan: &Plan,
        setup: Setup<D>,
        v: V,
        f: F,
    ) -> Self::Out
    where
        T: Real,
        K: Kernel,
        V: Viscosity + Default,
        I: Integrator + Default,
        F: DensityDiffusion + Default,
    {
        let (base, rec, tank) = scene_builder::<D, T>(plan, setup)?;
        let mut solver: Solver<D, K, V, I, F, T> = configure(base, plan, v, f)
            .build()
            .map_err(|e| crate::preflight::solver_error(plan, e))?;
        if let Some(world) = crate::ranks::take() {
            solver.distribute(world).map_err(config_err)?;
        }
        self.drive(plan, &mut solver, rec, tank)
    }
}

/// The scene's particles on a solver builder of the default physics types, its gauges and
/// (for a tank) its design: everything of a run's set-up that does not depend on the
/// physics types, compiled once per scalar and dimension.
#[allow(clippy::type_complexity)]
fn scene_builder<const D: usize, T: Real>(
    plan: &Plan,
    setup: Setup<D>,
) -> Result<
    (
        BaseBuilder<D, T>,
        GaugeRecorder<T, D>,
        Option<sphwave::tank::TankDesign>,
    ),
    CliError,
> {
    Ok(match setup {
        Setup::Tank(t) => {
            let mut scene = t.build::<T>().map_err(config_err)?;
            let b = scene.solver_builder().map_err(config_err)?;
            let rec = scene
                .gauge_recorder(plan.gauge_interval)
                .map_err(config_err)?;
            (b, rec, Some(scene.design()))
        }
        Setup::DamBreak(d) => {
            let mut scene = d.build::<T>().map_err(config_err)?;
            let mut rec =
                GaugeRecorder::<T, D>::new(plan.gauge_interval, 0.0).map_err(config_err)?;
            for (x, g) in &scene.gauges {
                rec.add_surface(format!("h_x{x:.3}"), g.clone());
            }
            (scene.solver_builder(), rec, None)
        }
    })
}

impl Simulate<'_> {
    /// Runs a built solver with gauges, snapshots, checkpoints and progress (compiled once
    /// per scalar and dimension: the solver is seen through [`DynSolver`]).
    fn drive<T: Real, const D: usize>(
        self,
        plan: &Plan,
        solver: &mut dyn DynSolver<T, D>,
        mut rec: GaugeRecorder<T, D>,
        tank: Option<sphwave::tank::TankDesign>,
    ) -> Result<SimOutput, CliError> {
        // Everything is valid: from here on files are written.
        let (n, fluid) = solver.particle_totals();
        let split = solver.rank().is_some();
        if self.opts.verbose {
            eprintln!(
                "{}: {n} particles ({fluid} fluid), {}D, dp = {} m, {}, end time {} s",
                plan.name,
                D,
                plan.dp,
                plan.precision.name(),
                plan.end_time
            );
        }
        let ck = self.opts.checkpoint.as_ref();
        let interval = ck.and_then(|c| c.record.interval);
        let mut counters = Counters {
            origin: 0.0,
            next_vtk: 0.0,
            vtk_index: 0,
            next_checkpoint: interval.unwrap_or(f64::INFINITY),
        };
        let resumed = ck.and_then(|c| c.resume.as_ref());
        if let Some(saved) = resumed {
            let file = self.out.root.join(checkpoint::FILE);
            solver
                .load_state(&mut saved.solver.as_slice())
                .map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
            rec.restore(saved.times.clone(), saved.columns.clone())
                .map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
            counters = saved.counters;
            if plan.end_time < solver.time() - 1e-9 * plan.gauge_interval {
                return Err(CliError::Usage(format!(
                    "--end-time {} s: before the time of the checkpoint in {}, {} s",
                    plan.end_time,
                    file.display(),
                    solver.time()
                )));
            }
        }
        let origin = counters.origin;
        let mut last_checkpoint = resumed.map(|_| solver.time());
        let progress = Progress::new(self.opts.progress, plan.end_time, &plan.name);
        let mut io_error: Option<CliError> = None;
        let mut last_good = LastGood {
            particles: Particles::new(),
            time: 0.0,
        };
        let out = &mut *self.out;
        let tol = 1e-9 * plan.gauge_interval;
        let mut observe = |s: &dyn DynSolver<T, D>| {
            s.sample(&mut rec);
            if split {
                // This rank's own particles (gathered on rank 0 for a snapshot).
                s.owned_particles_into(&mut last_good.particles);
                last_good.time = s.time();
            } else {
                last_good.keep(s.particles(), s.time());
            }
            if let Some(dt_vtk) = plan.vtk_interval
                && s.time() >= counters.next_vtk - tol
                && io_error.is_none()
            {
                let rel = format!("vtk/{}_{:04}.vtk", plan.name, counters.vtk_index);
                let title = format!("sphwave {} t = {} s", plan.name, s.time());
                // In id order (whatever the sort, and however many ranks ran it): on
                // rank 0, every rank's particles.
                let snapshot = if split {
                    s.gather(&last_good.particles)
                } else {
                    s.gather(s.particles())
                };
                let written = match &snapshot {
                    Some(p) => out.write(&rel, |w| Ok(write_vtk_legacy(w, p, &title)?)),
                    None => Ok(()),
                };
                if let Err(e) = written {
                    io_error = Some(e);
                }
                counters.vtk_index += 1;
                counters.next_vtk += dt_vtk;
            }
            if let (Some(dt_ck), Some(c)) = (interval, ck)
                && s.time() >= counters.next_checkpoint - tol
                && io_error.is_none()
            {
                while counters.next_checkpoint <= s.time() + tol {
                    counters.next_checkpoint += dt_ck;
                }
                if let Err(e) = write_checkpoint(out, &c.record, &counters, &rec, s) {
                    io_error = Some(e);
                }
                last_checkpoint = Some(s.time());
            }
            progress.update(s.time(), plan.end_time, s.stats().particle_steps_per_s());
        };
        if resumed.is_none() {
            observe(&*solver);
        }
        // Stopped by Ctrl-C or SIGTERM (only `run` and `resume` install the handler) between
        // two steps; the state then goes into a checkpoint.
        let result = solver.continue_until_or_stop(
            plan.end_time,
            plan.gauge_interval,
            origin,
            &mut crate::interrupt::requested,
            &mut observe,
        );
        progress.finish();
        let (failure, interrupted) = match result {
            Ok(done) => (None, (!done).then(|| solver.time())),
            Err(SimulationError::Config(e)) => return Err(config_err(e)),
            Err(e) => (Some(e.to_string()), None),
        };
        // The last state, for `resume`: when interrupted, and at the end of a run with
        // checkpoints.
        if let Some(c) = ck {
            let at_end = interval.is_some() && last_checkpoint != Some(solver.time());
            if failure.is_none() && io_error.is_none() && (interrupted.is_some() || at_end) {
                write_checkpoint(out, &c.record, &counters, &rec, &*solver)?;
            }
        }
        // The gauges so far, also after a failure.
        out.write("gauges.csv", |w| Ok(rec.write_csv(w)?))?;
        if split && failure.is_some() {
            // Rank 0 writes every rank's last good particles.
            if let Some(all) = solver.gather(&last_good.particles) {
                last_good.particles = all;
            }
        }
        let last_good = match &failure {
            Some(f) if !last_good.particles.pos.is_empty() => {
                let rel = format!("vtk/{}_last_good.vtk", plan.name);
                let title = format!(
                    "sphwave {} t = {} s, the last good state before: {f}",
                    plan.name, last_good.time
                );
                out.write(&rel, |w| {
                    Ok(write_vtk_legacy(w, &last_good.particles, &title)?)
                })?;
                Some((last_good.time, out.root.join(&rel).display().to_string()))
            }
            _ => None,
        };
        if let Some(e) = io_error {
            return Err(e);
        }
        // Over every rank of a split run: the work summed, the slowest rank's wall time.
        let st = solver.stats_total();
        let pss = st.particle_steps_per_s();
        let labels: Vec<String> = rec.labels().iter().map(|s| s.to_string()).collect();
        let columns = (0..labels.len())
            .map(|i| rec.column(i).unwrap_or(&[]).to_vec())
            .collect();
        Ok(SimOutput {
            particles: n,
            fluid,
            steps: st.steps,
            wall_s: st.wall_s,
            pss,
            pair_interactions: st.pair_interactions,
            times: rec.times().to_vec(),
            labels,
            columns,
            tank,
            failure,
            last_good,
            interrupted,
            awas: solver
                .awas()
                .map(|(a, st)| (st.offset_at(solver.time()), st.misses, a.gain())),
            physics: solver.physics(),
        })
    }
}

/// The regular-wave analysis of a run, or why there is none.
pub fn analyse(plan: &Plan, sim: &SimOutput) -> Result<Vec<HarmonicReport>, String> {
    let Some(t) = &sim.tank else {
        return Err("no wave tank".into());
    };
    if !plan.regular {
        return Err("irregular drive: see the spectrum plot".into());
    }
    let cols: Vec<&[f64]> = sim.columns.iter().map(|c| c.as_slice()).collect();
    t.report(&cols, plan.gauge_interval, plan.analysis_periods)
        .map_err(|e| e.to_string())
}

/// Runs a plan into `out`: simulation, analysis CSV, plots; returns the JSON summary.
pub fn run_plan(
    plan: &Plan,
    out: &mut OutDir,
    opts: &RunOpts,
) -> Result<(Value, SimOutput), CliError> {
    let sim = crate::dispatch::dispatch(
        plan,
        Simulate {
            out: &mut *out,
            opts,
        },
    )?;
    let analysis = if sim.failure.is_some() {
        Err("the run failed".into())
    } else if let Some(t) = sim.interrupted {
        Err(format!("the run was interrupted at t = {t} s"))
    } else {
        analyse(plan, &sim)
    };
    if let Ok(rep) = &analysis {
        out.write("analysis.csv", |w| {
            writeln!(
                w,
                "x_m,x_over_lambda,amp_ratio,phase_err_rad,second_ratio,mean_m"
            )?;
            for r in rep {
                writeln!(
                    w,
                    "{},{},{},{},{},{}",
                    r.x,
                    r.x_over_lambda,
                    r.amp_ratio,
                    r.phase_error,
                    r.second_ratio,
                    r.harmonics.mean
                )?;
            }
            Ok(())
        })?;
    }
    if plan.plots && !sim.times.is_empty() && sim.interrupted.is_none() {
        plots::run_plots(
            plan,
            &sim,
            analysis.as_ref().ok().map(|v| v.as_slice()),
            out,
        )?;
    }
    let gauges: Vec<Value> = match &analysis {
        Ok(rep) => rep
            .iter()
            .zip(&sim.labels)
            .map(|(r, l)| {
                json!({"label": l, "x_m": r.x, "x_over_lambda": r.x_over_lambda,
                       "amp_ratio": r.amp_ratio, "phase_error_rad": r.phase_error})
            })
            .collect(),
        Err(_) => Vec::new(),
    };
    out.files.push(out.root.join("summary.json"));
    let summary = json!({
        "case": plan.name,
        "dimension": plan.dim,
        "precision": plan.precision.name(),
        "solver": {
            "kernel": sim.physics[0],
            "viscosity": sim.physics[1],
            "diffusion": sim.physics[2],
            "integrator": sim.physics[3],
        },
        "particles": sim.particles,
        "fluid_particles": sim.fluid,
        "steps": sim.steps,
        "wall_s": sim.wall_s,
        "particle_steps_per_s": sim.pss,
        "pair_interactions": sim.pair_interactions,
        "pair_interactions_per_s": if sim.wall_s > 0.0 { sim.pair_interactions as f64 / sim.wall_s } else { 0.0 },
        "end_time": plan.end_time,
        "simulated_time": sim.times.last().copied().unwrap_or(0.0),
        "files": out.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "gauges": gauges,
        "analysis_note": analysis.as_ref().err(),
        "failure": sim.failure,
        "last_good_snapshot": sim.last_good.as_ref().map(|l| &l.1),
        "last_good_time": sim.last_good.as_ref().map(|l| l.0),
        "interrupted_at": sim.interrupted,
        "active_absorption": sim.awas.map(|(x, misses, gain)| json!({
            "final_correction_m": x, "gauge_misses": misses, "gain_per_s": gain})),
        "exit_code": match (&sim.failure, sim.interrupted) {
            (Some(_), _) => 1,
            (None, Some(_)) => crate::interrupt::EXIT_CODE,
            (None, None) => 0,
        },
        "warnings": plan.warnings,
        "estimate": crate::estimate::estimate(plan).ok().map(|e| e.to_json()),
    });
    out.files.pop();
    write_summary(out, &summary)?;
    Ok((summary, sim))
}

/// Writes `summary` as `summary.json` (atomically, as every output) and records it.
pub fn write_summary(out: &mut OutDir, summary: &Value) -> Result<(), CliError> {
    out.write("summary.json", |w| {
        serde_json::to_writer_pretty(&mut *w, summary).map_err(|e| CliError::Io(e.to_string()))?;
        Ok(writeln!(w)?)
    })
}

/// Prints the human summary of a run to stderr.
pub fn print_summary(summary: &Value, out: &Path) {
    let g = |k: &str| summary.get(k).cloned().unwrap_or(Value::Null);
    eprintln!(
        "{}: {} particles, {} steps in {:.1} s ({:.3e} particle-steps/s); outputs in {}",
        g("case").as_str().unwrap_or(""),
        g("particles"),
        g("steps"),
        g("wall_s").as_f64().unwrap_or(0.0),
        g("particle_steps_per_s").as_f64().unwrap_or(0.0),
        out.display()
    );
    if let Some(gs) = summary.get("gauges").and_then(|v| v.as_array()) {
        if !gs.is_empty() {
            eprintln!("  x/lambda  amp_ratio  phase_err(rad)");
        }
        for r in gs {
            eprintln!(
                "  {:8.2}  {:9.3}  {:14.3}",
                r["x_over_lambda"].as_f64().unwrap_or(f64::NAN),
                r["amp_ratio"].as_f64().unwrap_or(f64::NAN),
                r["phase_error_rad"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    if let Some(a) = summary.get("active_absorption").filter(|v| !v.is_null()) {
        eprintln!(
            "  active absorption: gain {:.3} 1/s, paddle correction at the end {:.4} m, {} steps \
             without a surface at its gauge",
            a["gain_per_s"].as_f64().unwrap_or(f64::NAN),
            a["final_correction_m"].as_f64().unwrap_or(f64::NAN),
            a["gauge_misses"]
        );
    }
    if let Some(n) = summary.get("analysis_note").and_then(|v| v.as_str()) {
        eprintln!("  analysis: {n}");
    }
    if let Some(f) = summary.get("last_good_snapshot").and_then(|v| v.as_str()) {
        eprintln!(
            "  the gauges up to the failure are in {}, the last good state (t = {} s) in {f}",
            out.join("gauges.csv").display(),
            g("last_good_time")
        );
    }
}
