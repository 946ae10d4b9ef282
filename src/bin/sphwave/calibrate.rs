//! `sphwave calibrate`: iterative paddle-signal calibration at the case's control point
//! ([`sphwave::calibration`]), with the history CSVs, the final paddle signal and the
//! convergence plot.
//!
//! Flumes: `calibration.flume = "surrogate"` uses the library's linear
//! [`SurrogateFlume`] (known gain and phase lag; seconds, for trying a target). The SPH
//! flume (`"sph"`, the default) needs `sphwave::tank::SphFlume`, which this build does not
//! have yet: such a case is rejected with exit code 2 before anything is written.

use crate::error::CliError;
use crate::run::{OutDir, RunOpts};
use crate::validate::{CalTarget, Geometry, Plan, rename};
use sphwave::calibration::{
    CalibrationError, History, IrregularConfig, RegularConfig, RegularTarget, SurrogateFlume,
    calibrate_irregular, calibrate_regular,
};
use sphwave::wave::{G, MotionSeries, PaddleConfig};
use std::io::Write;
use std::path::Path;

/// Builds the particles of a plan (and drops them) to check what only the whole tank can tell
/// (spacing against depth, gauges beyond the end wall...).
pub fn check_build(plan: &Plan) -> Result<(), CliError> {
    let r = match &plan.geometry {
        Geometry::Tank2(t) => t.build::<f64>().map(|_| ()),
        Geometry::Tank3(t) => t.build::<f64>().map(|_| ()),
        Geometry::DamBreak { .. } => Ok(()),
    };
    r.map_err(|e| CliError::case(rename(e).to_string()))
}

fn paddle_of(plan: &Plan, control_x: f64) -> Result<PaddleConfig, CliError> {
    let kind = match &plan.geometry {
        Geometry::Tank2(t) => t.paddle_kind(),
        Geometry::Tank3(t) => t.paddle_kind(),
        Geometry::DamBreak { .. } => {
            return Err(CliError::case("calibration: not for a dam break"));
        }
    };
    PaddleConfig::new(kind, plan.depth, 0.0, control_x)
        .and_then(|p| p.with_gravity(G))
        .and_then(|p| p.with_ramp(2.0 * plan.period))
        .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))
}

/// Runs the calibration of `plan` into `out`.
pub fn calibrate(plan: &Plan, out: &Path, json: bool, opts: &RunOpts) -> Result<(), CliError> {
    let Some(cal) = &plan.calibration else {
        return Err(CliError::case(
            "calibration: missing (`sphwave calibrate` needs a [calibration] section)",
        ));
    };
    let Some((gain, lag)) = cal.surrogate else {
        return Err(CliError::case(
            "calibration.flume = \"sph\": the SPH flume (sphwave::tank::SphFlume) is not in this \
             build yet; use calibration.flume = \"surrogate\" to try the target on the linear \
             surrogate flume",
        ));
    };
    check_build(plan)?;
    let paddle = paddle_of(plan, cal.control_x)?;
    let mut flume = SurrogateFlume::new(paddle)
        .with_gain(gain)
        .and_then(|f| f.with_phase_lag(lag))
        .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?;
    let cfg_err = |e: CalibrationError| -> CliError {
        match e {
            CalibrationError::Config(c) => CliError::case(format!("calibration: {}", rename(c))),
            other => CliError::Simulation(other.to_string()),
        }
    };
    let (result, paddle_signal, history): (Result<(), CliError>, Option<MotionSeries>, History) =
        match &cal.target {
            CalTarget::Regular { height, period } => {
                let target = RegularTarget::new(*height, *period, 0.0)
                    .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?;
                let mut cfg = RegularConfig::new(plan.end_time, plan.gauge_interval);
                cfg.max_iterations = cal.max_iterations;
                cfg.tolerance = cal.tolerance;
                cfg.phase_tolerance = cal.phase_tolerance;
                cfg.correct_phase = cal.correct_phase;
                match calibrate_regular(&mut flume, &target, &cfg) {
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
                match calibrate_irregular(&mut flume, &record, &cfg) {
                    Ok(r) => (Ok(()), Some(r.paddle().clone()), r.history),
                    Err(e) => match e.history().cloned() {
                        Some(h) => (Err(cfg_err(e)), None, h),
                        None => return Err(cfg_err(e)),
                    },
                }
            }
        };
    let mut dir = OutDir::new(out);
    let mut w = dir.create("calibration/errors.csv")?;
    history.write_errors_csv(&mut w)?;
    w.flush()?;
    let mut w = dir.create("calibration/components.csv")?;
    history.write_components_csv(&mut w)?;
    w.flush()?;
    let mut w = dir.create("calibration/records.csv")?;
    history.write_records_csv(&mut w)?;
    w.flush()?;
    if let Some(s) = &paddle_signal {
        let mut w = dir.create("calibration/paddle.txt")?;
        s.write(&mut w).map_err(|e| CliError::Io(e.to_string()))?;
        w.flush()?;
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
    let summary = serde_json::json!({
        "case": plan.name,
        "flume": "surrogate",
        "iterations": history.len(),
        "converged": last.is_some_and(|l| l.converged),
        "amplitude_error": last.map(|l| l.amplitude_error),
        "phase_error_rad": last.map(|l| l.phase_error),
        "amplitude_errors": history.amplitude_errors(),
        "phase_errors": history.phase_errors(),
        "files": dir.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
    });
    if json {
        println!("{summary}");
    } else if opts.verbose {
        eprintln!(
            "{}: calibration on the surrogate flume, {} iteration(s), amplitude errors {:?}; outputs in {}",
            plan.name,
            history.len(),
            history.amplitude_errors(),
            out.display()
        );
    }
    result
}
