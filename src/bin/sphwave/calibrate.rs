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
    CalibrationError, CalibrationState, IrregularCalibrator, IrregularConfig, RegularCalibrator,
    RegularConfig, RegularTarget, Status, SurrogateFlume,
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

/// How much of the calibration one command runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Every iteration, to convergence or `calibration.max_iterations`.
    All,
    /// One iteration, continuing from the state in `OUT/calibration/state.txt` when it is
    /// there (`--step`).
    Step,
}

/// Where the state between iterations is kept, relative to the output folder.
pub const STATE_FILE: &str = "calibration/state.txt";

/// The label of the state of `plan`'s calibration: the case name and a CRC-32 of the whole
/// checked plan but `calibration.max_iterations` (which may be raised to go on), so that a
/// state is continued only with the case, options and command-line values it was begun with.
pub fn fingerprint(plan: &Plan) -> String {
    let mut p = plan.clone();
    p.warnings.clear();
    if let Some(c) = p.calibration.as_mut() {
        c.max_iterations = 0;
    }
    let crc = crc32fast::hash(format!("{p:?}").as_bytes());
    format!("sphwave calibrate, case {}, plan {crc:08x}", plan.name)
}

/// Runs the calibration of `plan` into `out` (a folder holding a previous run's files only
/// with `force`): every iteration (`Mode::All`), or the next one (`Mode::Step`). The state,
/// the history CSVs, the plot and the summary are written after every iteration, so that an
/// interrupted calibration keeps the iterations it ran and `--step` can go on from them.
pub fn calibrate(
    plan: &Plan,
    out: &Path,
    force: bool,
    json: bool,
    opts: &RunOpts,
    mode: Mode,
) -> Result<(), CliError> {
    let Some(cal) = &plan.calibration else {
        return Err(CliError::case(
            "calibration: missing (`sphwave calibrate` needs a [calibration] section)",
        ));
    };
    let label = fingerprint(plan);
    let state_path = out.join(STATE_FILE);
    let mut dir = OutDir::new(out);
    let resume = if mode == Mode::Step && !force && state_path.is_file() {
        let state = read_state(&state_path, &label)?;
        dir.prepare_resume()?;
        Some(state)
    } else {
        dir.prepare(force)?;
        None
    };
    let started = resume.is_some();
    let mut writer = Writer {
        dir: &mut dir,
        plan,
        cal,
        ran: 0,
    };
    let outcome = match cal.surrogate {
        Some((gain, lag)) => paddle_of(plan, cal.control_x).and_then(|paddle| {
            let mut flume = SurrogateFlume::new(paddle)
                .with_gain(gain)
                .and_then(|f| f.with_phase_lag(lag))
                .map_err(|e| CliError::case(format!("calibration: {}", rename(e))))?;
            drive(&mut flume, plan, cal, resume, mode, &label, &mut writer)
        }),
        None => crate::dispatch::dispatch(
            plan,
            SphCalibration {
                opts,
                resume,
                mode,
                label: &label,
                writer: &mut writer,
            },
        ),
    };
    let ran = writer.ran;
    let (result, summary) = match outcome {
        Ok(o) => o,
        Err(e) => {
            if !started && ran == 0 {
                dir.abandon();
            }
            return Err(e);
        }
    };
    if ran > 0 {
        dir.finish();
    }
    let result = result.map_err(|e| match e {
        CliError::Simulation(m) if json => CliError::Reported(m),
        other => other,
    });
    if json {
        println!("{summary}");
    } else if opts.verbose {
        let g = |k: &str| summary.get(k).cloned().unwrap_or(serde_json::Value::Null);
        let what = if ran == 0 {
            format!(
                "nothing to run ({} after {} iteration(s))",
                g("status").as_str().unwrap_or(""),
                g("iterations")
            )
        } else {
            format!(
                "{} iteration(s) run, {} in all, {}, amplitude errors {}",
                ran,
                g("iterations"),
                g("status").as_str().unwrap_or(""),
                g("amplitude_errors")
            )
        };
        eprintln!(
            "{}: calibration on the {} flume: {what}; outputs in {}",
            plan.name,
            if cal.surrogate.is_some() {
                "surrogate"
            } else {
                "SPH"
            },
            out.display()
        );
    }
    result
}

/// Reads the state in `path` and checks that it is this calibration's (`label`).
fn read_state(path: &Path, label: &str) -> Result<CalibrationState, CliError> {
    let file = std::fs::File::open(path)
        .map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))?;
    let state = CalibrationState::read(std::io::BufReader::new(file)).map_err(|e| {
        CliError::Usage(format!(
            "{}: {e}; pass --force to start the calibration over",
            path.display()
        ))
    })?;
    if state.label != label {
        return Err(CliError::Usage(format!(
            "{}: the state of another calibration (`{}`; this one is `{label}`: another case, \
             other options or another --end-time); choose another --out, or pass --force to \
             start over",
            path.display(),
            state.label
        )));
    }
    Ok(state)
}

/// The outputs, written after every iteration.
struct Writer<'a> {
    dir: &'a mut OutDir,
    plan: &'a Plan,
    cal: &'a CalPlan,
    /// Iterations run by this command.
    ran: usize,
}

fn status_name(s: Status) -> &'static str {
    match s {
        Status::Next => "next",
        Status::Converged => "converged",
        Status::NotConverged => "not_converged",
    }
}

impl Writer<'_> {
    /// The summary of the calibration as `state` and `status` leave it, with `failure` (the
    /// files are those written so far, the summary's own included).
    fn summary(
        &self,
        state: &CalibrationState,
        status: Status,
        failure: Option<&CliError>,
    ) -> serde_json::Value {
        let (plan, cal, history) = (self.plan, self.cal, &state.history);
        let last = history.last();
        // In the order first written, the summary last: the same list whether the
        // iterations ran in one command or one command each.
        let own = self.dir.root.join("summary.json");
        let mut files: Vec<String> = self
            .dir
            .files
            .iter()
            .filter(|p| **p != own)
            .map(|p| p.display().to_string())
            .collect();
        files.push(own.display().to_string());
        serde_json::json!({
            "case": plan.name,
            "flume": if cal.surrogate.is_some() { "surrogate" } else { "sph" },
            "precision": cal.surrogate.is_none().then(|| plan.precision.name()),
            "iterations": history.len(),
            "max_iterations": cal.max_iterations,
            "status": status_name(status),
            "converged": status == Status::Converged,
            "amplitude_error": last.map(|l| l.amplitude_error),
            "phase_error_rad": last.map(|l| l.phase_error),
            "amplitude_errors": history.amplitude_errors(),
            "phase_errors": history.phase_errors(),
            "state": self.dir.root.join(STATE_FILE).display().to_string(),
            "files": files,
            "failure": failure.map(|e| e.to_string().trim_end().to_string()),
            "exit_code": if failure.is_none() { 0 } else { 1 },
        })
    }

    /// Writes the state, the history CSVs, the calibrated paddle signal (once converged), the
    /// convergence plot and the summary.
    fn write(
        &mut self,
        state: &CalibrationState,
        status: Status,
        paddle: Option<&MotionSeries>,
        failure: Option<&CliError>,
    ) -> Result<serde_json::Value, CliError> {
        let dir = &mut *self.dir;
        let history = &state.history;
        dir.write(STATE_FILE, |w| Ok(state.write(w)?))?;
        dir.write("calibration/errors.csv", |w| {
            Ok(history.write_errors_csv(w)?)
        })?;
        dir.write("calibration/components.csv", |w| {
            Ok(history.write_components_csv(w)?)
        })?;
        dir.write("calibration/records.csv", |w| {
            Ok(history.write_records_csv(w)?)
        })?;
        if let Some(s) = paddle {
            dir.write("calibration/paddle.txt", |w| {
                s.write(w).map_err(|e| CliError::Io(e.to_string()))
            })?;
        }
        if self.plan.plots && !history.is_empty() {
            crate::plots::convergence(
                dir,
                &history.amplitude_errors(),
                &history.phase_errors(),
                (self.cal.tolerance, self.cal.phase_tolerance),
            )?;
        }
        let summary = self.summary(state, status, failure);
        crate::run::write_summary(self.dir, &summary)?;
        Ok(summary)
    }
}

/// What a calibration command ends with: its result and its summary.
type Outcome = (Result<(), CliError>, serde_json::Value);

/// The two calibrators behind one face.
enum Calibrator {
    Regular(RegularCalibrator),
    Irregular(IrregularCalibrator),
}

impl Calibrator {
    fn status(&self) -> Status {
        match self {
            Calibrator::Regular(c) => c.status(),
            Calibrator::Irregular(c) => c.status(),
        }
    }
    fn state(&self) -> &CalibrationState {
        match self {
            Calibrator::Regular(c) => c.state(),
            Calibrator::Irregular(c) => c.state(),
        }
    }
    fn step<Fl: Flume + ?Sized>(&mut self, flume: &mut Fl) -> Result<Status, CalibrationError> {
        match self {
            Calibrator::Regular(c) => c.step(flume),
            Calibrator::Irregular(c) => c.step(flume),
        }
    }
    /// The paddle signal of the last iteration, once converged.
    fn paddle(&self) -> Option<&MotionSeries> {
        let last = self.state().history.last()?;
        last.converged.then_some(&last.paddle)
    }
}

/// The calibrator of the case's target, new or continued from `resume`.
fn calibrator(
    paddle: PaddleConfig,
    plan: &Plan,
    cal: &CalPlan,
    resume: Option<CalibrationState>,
    label: &str,
) -> Result<Calibrator, CalibrationError> {
    let mut c = match &cal.target {
        CalTarget::Regular { height, period } => {
            let target = RegularTarget::new(*height, *period, 0.0)?;
            let mut cfg = RegularConfig::new(plan.end_time, plan.gauge_interval);
            cfg.max_iterations = cal.max_iterations;
            cfg.tolerance = cal.tolerance;
            cfg.phase_tolerance = cal.phase_tolerance;
            cfg.correct_phase = cal.correct_phase;
            Calibrator::Regular(match resume {
                Some(s) => RegularCalibrator::resume(paddle, target, cfg, s)?,
                None => RegularCalibrator::new(paddle, target, cfg)?,
            })
        }
        CalTarget::Focused(_) | CalTarget::Record(_) => {
            let record = match &cal.target {
                CalTarget::Focused(g) => g.record(&paddle)?,
                CalTarget::Record(r) => r.clone(),
                CalTarget::Regular { .. } => unreachable!("matched above"),
            };
            let Some(band) = cal.band else {
                return Err(sphwave::ConfigError::invalid("band", "no band (set wave.fp)").into());
            };
            let mut cfg = IrregularConfig::new(band);
            cfg.max_iterations = cal.max_iterations;
            cfg.amplitude_tolerance = cal.tolerance;
            cfg.phase_tolerance = cal.phase_tolerance;
            Calibrator::Irregular(match resume {
                Some(s) => IrregularCalibrator::resume(paddle, &record, cfg, s)?,
                None => IrregularCalibrator::new(paddle, &record, cfg)?,
            })
        }
    };
    match &mut c {
        Calibrator::Regular(r) => r.set_label(label),
        Calibrator::Irregular(r) => r.set_label(label),
    }
    Ok(c)
}

/// Runs the calibration of the target on `flume` (every iteration, or one), writing the
/// outputs after each.
fn drive<Fl: Flume + ?Sized>(
    flume: &mut Fl,
    plan: &Plan,
    cal: &CalPlan,
    resume: Option<CalibrationState>,
    mode: Mode,
    label: &str,
    writer: &mut Writer<'_>,
) -> Result<Outcome, CliError> {
    let state_file = writer.dir.root.join(STATE_FILE);
    let cfg_err = |e: CalibrationError| -> CliError {
        match e {
            CalibrationError::Config(c) => CliError::case(format!("calibration: {}", rename(c))),
            CalibrationError::State(s) => CliError::Usage(format!(
                "{}: {s}; pass --force to start over",
                state_file.display()
            )),
            other => CliError::Simulation(other.to_string()),
        }
    };
    let mut c = calibrator(*flume.paddle(), plan, cal, resume, label).map_err(cfg_err)?;
    if c.status() != Status::Next {
        // `--step` after the last iteration: nothing runs, nothing is written.
        let r = not_converged(c.status(), c.state());
        let summary = writer.summary(c.state(), c.status(), r.as_ref().err());
        return Ok((r, summary));
    }
    loop {
        match c.step(flume) {
            Ok(status) => {
                writer.ran += 1;
                let r = not_converged(status, c.state());
                let summary = writer.write(c.state(), status, c.paddle(), r.as_ref().err())?;
                if status != Status::Next || mode == Mode::Step {
                    return Ok((r, summary));
                }
            }
            Err(e @ CalibrationError::Config(_)) if writer.ran == 0 => return Err(cfg_err(e)),
            Err(e) => {
                // A failed run: the iterations before it are kept (and the state, from which
                // `--step` runs the failed iteration again).
                let e = cfg_err(e);
                let summary = if c.state().history.is_empty() && writer.ran == 0 {
                    return Err(e);
                } else {
                    writer.write(c.state(), c.status(), c.paddle(), Some(&e))?
                };
                return Ok((Err(e), summary));
            }
        }
    }
}

/// The error of a calibration that ended without converging (as the library's
/// [`CalibrationError::NotConverged`] says it), `Ok` otherwise.
fn not_converged(status: Status, state: &CalibrationState) -> Result<(), CliError> {
    if status != Status::NotConverged {
        return Ok(());
    }
    let last = state
        .history
        .last()
        .map_or((f64::NAN, f64::NAN), |i| (i.amplitude_error, i.phase_error));
    Err(CliError::Simulation(
        CalibrationError::NotConverged {
            iterations: state.history.len(),
            amplitude_error: last.0,
            phase_error: last.1,
            history: Box::default(),
        }
        .to_string(),
    ))
}

/// The SPH flume with the case's types.
struct SphCalibration<'a, 'w> {
    opts: &'a RunOpts,
    resume: Option<CalibrationState>,
    mode: Mode,
    label: &'a str,
    writer: &'a mut Writer<'w>,
}

impl Runner for SphCalibration<'_, '_> {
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
            .shifting(plan.shifting)
            .velocity_filter(plan.velocity_filter);
        if self.opts.verbose {
            let done = self.resume.as_ref().map_or(0, |s| s.history.len());
            let runs = match self.mode {
                Mode::All => format!(
                    "at most {} runs",
                    cal.max_iterations - done.min(cal.max_iterations)
                ),
                Mode::Step => "one run".to_string(),
            };
            eprintln!(
                "{}: calibrating on the SPH tank, {runs} of {} s each ({done} iteration(s) before)",
                plan.name, plan.end_time
            );
        }
        // Through the object-safe `Flume`: the calibration drivers are compiled once, not
        // once per solver type (one virtual call per flume run).
        let flume: &mut dyn Flume<Error = sphwave::solver::SimulationError> = &mut flume;
        drive(
            flume,
            plan,
            cal,
            self.resume,
            self.mode,
            self.label,
            self.writer,
        )
    }
}
