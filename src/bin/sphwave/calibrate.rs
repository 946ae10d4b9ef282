//! `sphwave calibrate`: iterative paddle-signal calibration at the case's control point
//! ([`sphwave::calibration`]), with the history CSVs, the final paddle signal and the
//! convergence plot.
//!
//! Flumes: `calibration.flume = "sph"` (the default) runs the case's SPH tank
//! ([`SphFlume`], one full simulation per iteration, with the case's kernel, viscosity,
//! diffusion, integrator, wall condition, pressure gradient, CFL number and shifting, as
//! `run` takes them);
//! `"surrogate"` uses the library's linear [`SurrogateFlume`] (known gain and phase lag;
//! seconds, for trying a target and its options).

use crate::dispatch::{Runner, Setup};
use crate::error::CliError;
use crate::output::OutDir;
use crate::run::RunOpts;
use crate::validate::{CalPlan, CalTarget, Geometry, Plan, rename};
use sphwave::Real;
use sphwave::calibration::Flume;
use sphwave::calibration::{
    CalibrationError, History, IrregularConfig, RegularConfig, RegularTarget, SurrogateFlume,
    calibrate_irregular, calibrate_regular,
};
use sphwave::integrator::Integrator;
use sphwave::kernel::Kernel;
use sphwave::physics::{DensityDiffusion, Viscosity};
use sphwave::tank::SphFlume;
use sphwave::wave::{G, MotionSeries, PaddleConfig};
use std::path::Path;

fn paddle_of(plan: &Plan, control_x: f64) -> Result<PaddleConfig, CliError> {
    let kind = match &plan.geometry {
        Geometry::Tank2(t) => t.paddle_kind(),
        Geometry::Tank3(t) => t.paddle_kind(),
        Geometry::DamBreak2(_) | Geometry::DamBreak3(_) => {
            return Err(CliError::case("calibration: not for a dam break"));
        }
    };
    PaddleConfig::new(kind, plan.depth, 0.0, control_x)
        .and_then(|p| p.with_gravity(G))
        .and_then(|p| p.with_ramp(2.0 * plan.period))
        .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))
}

/// Runs the calibration of `plan` into `out` (a folder holding a previous run's files only
/// with `force`).
pub fn calibrate(
    plan: &Plan,
    out: &Path,
    force: bool,
    json: bool,
    opts: &RunOpts,
) -> Result<(), CliError> {
    let Some(cal) = &plan.calibration else {
        return Err(CliError::case(
            "calibration: missing (`sphwave calibrate` needs a [calibration] section)",
        ));
    };
    let mut dir = OutDir::new(out);
    dir.prepare(force)?;
    let outcome = match cal.surrogate {
        Some((gain, lag)) => paddle_of(plan, cal.control_x).and_then(|paddle| {
            let mut flume = SurrogateFlume::new(paddle)
                .with_gain(gain)
                .and_then(|f| f.with_phase_lag(lag))
                .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?;
            drive(&mut flume, plan, cal)
        }),
        None => crate::dispatch::dispatch(plan, SphCalibration { opts }),
    };
    let (result, paddle_signal, history) = match outcome {
        Ok(o) => o,
        Err(e) => {
            dir.abandon();
            return Err(e);
        }
    };
    dir.write("calibration/errors.csv", |w| {
        Ok(history.write_errors_csv(w)?)
    })?;
    dir.write("calibration/components.csv", |w| {
        Ok(history.write_components_csv(w)?)
    })?;
    dir.write("calibration/records.csv", |w| {
        Ok(history.write_records_csv(w)?)
    })?;
    if let Some(s) = &paddle_signal {
        dir.write("calibration/paddle.txt", |w| {
            s.write(w).map_err(|e| CliError::Io(e.to_string()))
        })?;
    }
    if plan.plots && !history.is_empty() {
        crate::plots::convergence(
            &mut dir,
            &history.amplitude_errors(),
            &history.phase_errors(),
            (cal.tolerance, cal.phase_tolerance),
        )?;
    }
    let last = history.last();
    let result = result.map_err(|e| match e {
        CliError::Simulation(m) if json => CliError::Reported(m),
        other => other,
    });
    dir.files.push(dir.root.join("summary.json"));
    let summary = serde_json::json!({
        "case": plan.name,
        "flume": if cal.surrogate.is_some() { "surrogate" } else { "sph" },
        "precision": cal.surrogate.is_none().then(|| plan.precision.name()),
        "iterations": history.len(),
        "converged": last.is_some_and(|l| l.converged),
        "amplitude_error": last.map(|l| l.amplitude_error),
        "phase_error_rad": last.map(|l| l.phase_error),
        "amplitude_errors": history.amplitude_errors(),
        "phase_errors": history.phase_errors(),
        "files": dir.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "failure": result.as_ref().err().map(|e| e.to_string().trim_end().to_string()),
        "exit_code": if result.is_ok() { 0 } else { 1 },
    });
    dir.files.pop();
    crate::run::write_summary(&mut dir, &summary)?;
    dir.finish();
    if json {
        println!("{summary}");
    } else if opts.verbose {
        eprintln!(
            "{}: calibration on the {} flume, {} iteration(s), amplitude errors {:?}; outputs in {}",
            plan.name,
            if cal.surrogate.is_some() {
                "surrogate"
            } else {
                "SPH"
            },
            history.len(),
            history.amplitude_errors(),
            out.display()
        );
    }
    result
}

type Outcome = (Result<(), CliError>, Option<MotionSeries>, History);

/// Runs the calibration driver of the target on `flume`.
fn drive<Fl: Flume + ?Sized>(
    flume: &mut Fl,
    plan: &Plan,
    cal: &CalPlan,
) -> Result<Outcome, CliError> {
    let paddle = *flume.paddle();
    let cfg_err = |e: CalibrationError| -> CliError {
        match e {
            CalibrationError::Config(c) => CliError::case(format!("calibration: {}", rename(c))),
            other => CliError::Simulation(other.to_string()),
        }
    };
    Ok(match &cal.target {
        CalTarget::Regular { height, period } => {
            let target = RegularTarget::new(*height, *period, 0.0)
                .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?;
            let mut cfg = RegularConfig::new(plan.end_time, plan.gauge_interval);
            cfg.max_iterations = cal.max_iterations;
            cfg.tolerance = cal.tolerance;
            cfg.phase_tolerance = cal.phase_tolerance;
            cfg.correct_phase = cal.correct_phase;
            match calibrate_regular(flume, &target, &cfg) {
                Ok(r) => (Ok(()), Some(r.paddle().clone()), r.history),
                Err(e) => match e.history().cloned() {
                    Some(h) => (Err(cfg_err(e)), None, h),
                    None => return Err(cfg_err(e)),
                },
            }
        }
        CalTarget::Focused(_) | CalTarget::Record(_) => {
            let record = match &cal.target {
                CalTarget::Focused(g) => g
                    .record(&paddle)
                    .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?,
                CalTarget::Record(r) => r.clone(),
                CalTarget::Regular { .. } => unreachable!("matched above"),
            };
            let Some(band) = cal.band else {
                return Err(CliError::case("calibration: no band (set wave.fp)"));
            };
            let mut cfg = IrregularConfig::new(band);
            cfg.max_iterations = cal.max_iterations;
            cfg.amplitude_tolerance = cal.tolerance;
            cfg.phase_tolerance = cal.phase_tolerance;
            match calibrate_irregular(flume, &record, &cfg) {
                Ok(r) => (Ok(()), Some(r.paddle().clone()), r.history),
                Err(e) => match e.history().cloned() {
                    Some(h) => (Err(cfg_err(e)), None, h),
                    None => return Err(cfg_err(e)),
                },
            }
        }
    })
}

/// The SPH flume with the case's types.
struct SphCalibration<'a> {
    opts: &'a RunOpts,
}

impl Runner for SphCalibration<'_> {
    type Out = Result<Outcome, CliError>;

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
        let (Setup::Tank(tank), Some(cal)) = (setup, &plan.calibration) else {
            return Err(CliError::case("calibration: needs a wave tank"));
        };
        let mut flume = SphFlume::<D, K, V, I, F, T>::new(*tank, cal.control_x, v, f)
            .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?
            .boundary(plan.boundary)
            .pressure_gradient(plan.pressure_gradient)
            .cfl(plan.cfl)
            .shifting(plan.shifting);
        if self.opts.verbose {
            eprintln!(
                "{}: calibrating on the SPH tank, at most {} runs of {} s each",
                plan.name, cal.max_iterations, plan.end_time
            );
        }
        // Through the object-safe `Flume`: the calibration drivers are compiled once, not
        // once per solver type (one virtual call per flume run).
        let flume: &mut dyn Flume<Error = sphwave::solver::SimulationError> = &mut flume;
        drive(flume, plan, cal)
    }
}
