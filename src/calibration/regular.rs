//! Regular-wave calibration of the wave height (and optionally the phase) at the control
//! point.
//!
//! Source: Nunziata (2025), section 5.1. Each iteration runs the paddle signal of the input
//! height `H_in` ([`PaddleConfig::regular_signal`], Biesel transfer function, Nunziata 2025,
//! eqs. 3.13-3.14), takes the first-harmonic amplitude `a` of the control-point record by FFT
//! over a stationary window of whole periods (rectangular window,
//! [`crate::spectral::whole_periods`]), sets `H_out = 2 a`, and stops when
//! `|H_tgt / H_out - 1| < tolerance` (there 5 %, at most 20 iterations); otherwise
//! `H_in <- H_in H_tgt / H_out` (Nunziata 2025, section 5.1; eq. 3.16 applied to the height).
//! With [`RegularConfig::correct_phase`] the phase is corrected as well,
//! `phi_in <- phi_in + wrap(phi_tgt - phi_out)` (Nunziata 2025, eq. 3.17), and convergence also
//! needs `|wrap(phi_out - phi_tgt)| < phase_tolerance`.
//!
//! [`PaddleConfig::regular_signal`]: crate::wave::PaddleConfig::regular_signal

use std::f64::consts::PI;

use crate::ConfigError;
use crate::calibration::error::CalibrationError;
use crate::calibration::flume::Flume;
use crate::calibration::history::{ComponentState, History, Iteration};
use crate::calibration::state::{CalibrationState, Status, TargetKind, check_state, status_of};
use crate::calibration::update::{amplitude_update, phase_update};
use crate::error::require_positive;
use crate::spectral::{Window, analyse, whole_periods};
use crate::wave::synthesis::{Component, uniform_times};
use crate::wave::{MotionSeries, PaddleConfig, PaddleOrder, wrap_phase};

/// The regular wave wanted at the control point: `(H/2) cos(2 pi t / T + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularTarget {
    /// Wave height `H` (m), finite and > 0.
    pub height: f64,
    /// Period `T` (s), finite and > 0.
    pub period: f64,
    /// Phase (rad), finite.
    pub phase: f64,
}

impl RegularTarget {
    /// A validated target.
    ///
    /// # Errors
    /// [`ConfigError`] naming `height`, `period` or `phase`.
    pub fn new(height: f64, period: f64, phase: f64) -> Result<Self, ConfigError> {
        let t = Self {
            height,
            period,
            phase,
        };
        t.validate()?;
        Ok(t)
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`ConfigError`] naming `height`, `period` or `phase`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        require_positive("height", self.height)?;
        require_positive("period", self.period)?;
        if !self.phase.is_finite() {
            return Err(ConfigError::out_of_range("phase", self.phase, "finite"));
        }
        Ok(())
    }

    /// Frequency `1 / T` (Hz).
    pub fn frequency(&self) -> f64 {
        1.0 / self.period
    }
}

/// Options of a regular-wave calibration. Build with [`RegularConfig::new`] and change the
/// public fields; they are checked when the calibration starts ([`RegularConfig::validate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularConfig {
    /// Length of each run (s): the paddle signal is sampled at `0, dt, ..., duration - dt`
    /// (`round(duration / dt)` samples), so that with whole periods in `duration` and no ramp
    /// it is exactly periodic over its length.
    pub duration: f64,
    /// Paddle-signal sampling interval (s), `< period / 2` and `<= duration / 2`.
    pub dt: f64,
    /// Start of the stationary analysis window (s), in `[0, duration)`; the transient of the
    /// ramp and of the wave front must have passed the control point by then.
    pub window_start: f64,
    /// Whole periods in the analysis window; `None`: as many as the record holds after
    /// `window_start`.
    pub window_periods: Option<usize>,
    /// Height tolerance on `|H_tgt / H_out - 1|` (-), in `(0, 1)`; default 0.05 (Nunziata 2025).
    pub tolerance: f64,
    /// Most iterations (flume runs), >= 1; default 20 (Nunziata 2025).
    pub max_iterations: usize,
    /// Paddle signal order (default [`PaddleOrder::First`]).
    pub order: PaddleOrder,
    /// Also correct the phase (default false: Nunziata (2025) corrects the height only).
    pub correct_phase: bool,
    /// Phase tolerance (rad), in `(0, pi]`, used when `correct_phase`; default `pi / 18`.
    pub phase_tolerance: f64,
    /// Largest factor of one amplitude update, >= 1 (default 5): see
    /// [`crate::calibration::amplitude_update`].
    pub max_amplitude_factor: f64,
}

impl RegularConfig {
    /// Defaults for runs of `duration` (s) sampled at `dt` (s): analysis window from
    /// `duration / 2` to the end, tolerance 5 %, 20 iterations, first order, height only.
    pub fn new(duration: f64, dt: f64) -> Self {
        Self {
            duration,
            dt,
            window_start: 0.5 * duration,
            window_periods: None,
            tolerance: 0.05,
            max_iterations: 20,
            order: PaddleOrder::First,
            correct_phase: false,
            phase_tolerance: PI / 18.0,
            max_amplitude_factor: 5.0,
        }
    }

    /// Checks the options against the wave period `period` (s).
    ///
    /// # Errors
    /// [`ConfigError`] naming the field and its allowed range.
    pub fn validate(&self, period: f64) -> Result<(), ConfigError> {
        require_positive("duration", self.duration)?;
        require_positive("dt", self.dt)?;
        let below_nyquist = self.dt < 0.5 * period;
        if !below_nyquist {
            return Err(ConfigError::out_of_range(
                "dt",
                self.dt,
                format!("< period / 2 = {} (Nyquist)", 0.5 * period),
            ));
        }
        let two_samples = self.dt <= 0.5 * self.duration;
        if !two_samples {
            return Err(ConfigError::out_of_range(
                "dt",
                self.dt,
                format!("<= duration / 2 = {}", 0.5 * self.duration),
            ));
        }
        if !(self.window_start.is_finite()
            && self.window_start >= 0.0
            && self.window_start < self.duration)
        {
            return Err(ConfigError::out_of_range(
                "window_start",
                self.window_start,
                format!("in [0, duration = {})", self.duration),
            ));
        }
        let periods = self.window_periods.unwrap_or(1);
        if periods == 0 {
            return Err(ConfigError::out_of_range("window_periods", 0.0, ">= 1"));
        }
        let span = self.duration - self.window_start;
        if span * (1.0 + 1e-9) < periods as f64 * period {
            let (field, value) = match self.window_periods {
                Some(p) => ("window_periods", p as f64),
                None => ("window_start", self.window_start),
            };
            return Err(ConfigError::out_of_range(
                field,
                value,
                format!(
                    "at most {} periods of {period} s after window_start = {} s",
                    (span * (1.0 + 1e-9) / period).floor(),
                    self.window_start
                ),
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(ConfigError::out_of_range(
                "tolerance",
                self.tolerance,
                "in (0, 1)",
            ));
        }
        if self.max_iterations == 0 {
            return Err(ConfigError::out_of_range("max_iterations", 0.0, ">= 1"));
        }
        if !(self.phase_tolerance.is_finite()
            && self.phase_tolerance > 0.0
            && self.phase_tolerance <= PI)
        {
            return Err(ConfigError::out_of_range(
                "phase_tolerance",
                self.phase_tolerance,
                "in (0, pi]",
            ));
        }
        if !(self.max_amplitude_factor.is_finite() && self.max_amplitude_factor >= 1.0) {
            return Err(ConfigError::out_of_range(
                "max_amplitude_factor",
                self.max_amplitude_factor,
                "finite and >= 1",
            ));
        }
        Ok(())
    }
}

/// A converged regular-wave calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct RegularCalibration {
    /// Every iteration; the last one converged.
    pub history: History,
}

impl RegularCalibration {
    /// Number of iterations (flume runs) to convergence.
    pub fn iterations(&self) -> usize {
        self.history.len()
    }
    /// The converged iteration.
    pub fn last(&self) -> &Iteration {
        // A RegularCalibration is only built with at least one iteration.
        &self.history.iterations[self.history.len() - 1]
    }
    /// The calibrated input height `H_in` (m) (the target-point height given to the Biesel
    /// transfer function).
    pub fn input_height(&self) -> f64 {
        2.0 * self.last().components[0].input_amplitude
    }
    /// The calibrated input phase (rad).
    pub fn input_phase(&self) -> f64 {
        self.last().components[0].input_phase
    }
    /// The measured height `H_out` (m) of the converged iteration.
    pub fn output_height(&self) -> f64 {
        2.0 * self.last().components[0].output_amplitude
    }
    /// The calibrated paddle motion.
    pub fn paddle(&self) -> &MotionSeries {
        &self.last().paddle
    }
}

/// Calibrates the paddle signal of a regular wave so that the wave height at the control
/// point is `target.height` (and, with `correct_phase`, its phase `target.phase`); see the
/// [module documentation](self).
///
/// # Errors
/// [`CalibrationError::Config`] naming the bad field of `target` or `config`;
/// [`CalibrationError::Flume`] when a run fails; [`CalibrationError::Record`] when a record
/// does not cover the analysis window; [`CalibrationError::NotConverged`] with the history
/// after `max_iterations`.
///
/// ```
/// use sphwave::calibration::{calibrate_regular, RegularConfig, RegularTarget, SurrogateFlume};
/// use sphwave::wave::{PaddleConfig, PaddleKind};
/// let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0).unwrap().with_ramp(2.0).unwrap();
/// let mut flume = SurrogateFlume::new(paddle).with_gain(0.8).unwrap();
/// let target = RegularTarget::new(0.1, 1.0, 0.0).unwrap();
/// let result = calibrate_regular(&mut flume, &target, &RegularConfig::new(20.0, 0.05)).unwrap();
/// assert_eq!(result.iterations(), 2);
/// // The ramp leaks a little through the surrogate's circular FFT: 1e-3, not round-off.
/// assert!((result.input_height() - 0.1 / 0.8).abs() < 1e-3 * 0.1);
/// ```
pub fn calibrate_regular<F: Flume + ?Sized>(
    flume: &mut F,
    target: &RegularTarget,
    config: &RegularConfig,
) -> Result<RegularCalibration, CalibrationError> {
    let mut calibrator = RegularCalibrator::new(*flume.paddle(), *target, *config)?;
    while calibrator.status() == Status::Next {
        calibrator.step(flume)?;
    }
    calibrator.finish()
}

/// A regular-wave calibration one iteration at a time: the driver of [`calibrate_regular`]
/// with its state ([`CalibrationState`]) open, so that the iterations can run in separate
/// processes (a chain of batch jobs: read the state, [`RegularCalibrator::step`], write the
/// state). Continued from its state, a calibration gives bit for bit the iterations of
/// [`calibrate_regular`].
///
/// ```
/// use sphwave::calibration::{RegularCalibrator, RegularConfig, RegularTarget, Status, SurrogateFlume};
/// use sphwave::calibration::CalibrationState;
/// use sphwave::wave::{PaddleConfig, PaddleKind};
/// let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0).unwrap().with_ramp(2.0).unwrap();
/// let mut flume = SurrogateFlume::new(paddle).with_gain(0.8).unwrap();
/// let target = RegularTarget::new(0.1, 1.0, 0.0).unwrap();
/// let config = RegularConfig::new(20.0, 0.05);
/// // One process: the first iteration, then the state is written out.
/// let mut first = RegularCalibrator::new(paddle, target, config).unwrap();
/// assert_eq!(first.step(&mut flume).unwrap(), Status::Next);
/// let text = first.state().to_text();
/// // Another process: the state read back, the second iteration.
/// let state = CalibrationState::from_text(&text).unwrap();
/// let mut second = RegularCalibrator::resume(paddle, target, config, state).unwrap();
/// assert_eq!(second.step(&mut flume).unwrap(), Status::Converged);
/// assert_eq!(second.finish().unwrap().iterations(), 2);
/// ```
#[derive(Debug, Clone)]
pub struct RegularCalibrator {
    paddle: PaddleConfig,
    target: RegularTarget,
    config: RegularConfig,
    times: Vec<f64>,
    state: CalibrationState,
}

impl RegularCalibrator {
    /// A calibration of `target` on a flume with the wavemaker `paddle`, before its first
    /// iteration (the input is the target itself).
    ///
    /// # Errors
    /// [`CalibrationError::Config`] naming the bad field of `target` or `config`.
    pub fn new(
        paddle: PaddleConfig,
        target: RegularTarget,
        config: RegularConfig,
    ) -> Result<Self, CalibrationError> {
        let mut start = Self::target_component(&target)?;
        start.phase = wrap_phase(start.phase);
        let input = vec![start];
        Self::with_state(
            paddle,
            target,
            config,
            CalibrationState {
                kind: TargetKind::Regular,
                label: String::new(),
                input,
                history: History::default(),
            },
        )
    }

    /// The calibration continued from `state` (written by an earlier process), with the same
    /// paddle, target and options (`config.max_iterations` may be larger, to go on after a
    /// calibration that did not converge).
    ///
    /// # Errors
    /// [`CalibrationError::Config`] as [`RegularCalibrator::new`];
    /// [`CalibrationError::State`] when `state` is not of this target (its kind, its
    /// component's frequency, or an iteration's target amplitude or phase differ).
    pub fn resume(
        paddle: PaddleConfig,
        target: RegularTarget,
        config: RegularConfig,
        state: CalibrationState,
    ) -> Result<Self, CalibrationError> {
        let t = Self::target_component(&target)?;
        check_state(&state, TargetKind::Regular, &[(t, true)])?;
        Self::with_state(paddle, target, config, state)
    }

    /// The target as the history records it (the phase as given, not wrapped).
    fn target_component(target: &RegularTarget) -> Result<Component, CalibrationError> {
        target.validate()?;
        Ok(Component {
            frequency: target.frequency(),
            amplitude: 0.5 * target.height,
            phase: target.phase,
        })
    }

    fn with_state(
        paddle: PaddleConfig,
        target: RegularTarget,
        config: RegularConfig,
        state: CalibrationState,
    ) -> Result<Self, CalibrationError> {
        target.validate()?;
        config.validate(target.period)?;
        let n = (config.duration / config.dt).round().max(2.0) as usize;
        Ok(Self {
            paddle,
            target,
            config,
            times: uniform_times(n, config.dt, 0.0),
            state,
        })
    }

    /// Where the calibration stands.
    pub fn status(&self) -> Status {
        status_of(&self.state.history, self.config.max_iterations)
    }

    /// The state: the next run's input and every iteration so far. Set its `label` with
    /// [`RegularCalibrator::set_label`] before writing it, to recognise it when it is read back.
    pub fn state(&self) -> &CalibrationState {
        &self.state
    }

    /// Sets the state's label.
    pub fn set_label(&mut self, label: impl Into<String>) {
        self.state.label = label.into();
    }

    /// Every iteration so far.
    pub fn history(&self) -> &History {
        &self.state.history
    }

    /// The next iteration: runs the paddle signal of the current input on `flume`, analyses the
    /// record, and (when it misses the tolerances) corrects the input. Returns the new status.
    /// On an error the state is left as it was. A calibration that has converged, or has run
    /// `max_iterations` iterations, runs nothing and returns its status.
    ///
    /// # Errors
    /// [`CalibrationError::Flume`] when the run fails; [`CalibrationError::Record`] when its
    /// record does not cover the analysis window; [`CalibrationError::Config`] when the
    /// paddle signal cannot be built.
    pub fn step<F: Flume + ?Sized>(&mut self, flume: &mut F) -> Result<Status, CalibrationError> {
        if self.status() != Status::Next {
            return Ok(self.status());
        }
        let (target, config) = (&self.target, &self.config);
        let index = self.state.history.len() + 1;
        let a_tgt = 0.5 * target.height;
        let (a_in, phi_in) = (self.state.input[0].amplitude, self.state.input[0].phase);
        let motion = self.paddle.regular_signal(
            2.0 * a_in,
            target.period,
            phi_in,
            config.order,
            &self.times,
        )?;
        let record = flume
            .run(&motion)
            .map_err(|e| CalibrationError::flume(index, e))?;
        let (a_out, phi_out) = first_harmonic(&record, target, config, index)?;
        let amplitude_error = if a_out > 0.0 {
            (a_tgt / a_out - 1.0).abs()
        } else {
            f64::INFINITY
        };
        let phase_err = wrap_phase(phi_out - target.phase);
        let converged = amplitude_error < config.tolerance
            && (!config.correct_phase || phase_err.abs() < config.phase_tolerance);
        self.state.history.iterations.push(Iteration {
            index,
            paddle: motion,
            record,
            components: vec![ComponentState {
                frequency: target.frequency(),
                target_amplitude: a_tgt,
                target_phase: target.phase,
                input_amplitude: a_in,
                input_phase: phi_in,
                output_amplitude: a_out,
                output_phase: phi_out,
                amplitude_error: a_out / a_tgt - 1.0,
                phase_error: phase_err,
                dominant: true,
            }],
            amplitude_error,
            phase_error: phase_err.abs(),
            converged,
        });
        if !converged {
            let input = &mut self.state.input[0];
            input.amplitude = amplitude_update(a_in, a_tgt, a_out, config.max_amplitude_factor);
            if config.correct_phase {
                input.phase = phase_update(phi_in, target.phase, phi_out);
            }
        }
        Ok(self.status())
    }

    /// The result: the calibration when the last iteration converged.
    ///
    /// # Errors
    /// [`CalibrationError::NotConverged`] with the history otherwise (also before the first
    /// iteration, with an empty history).
    pub fn finish(self) -> Result<RegularCalibration, CalibrationError> {
        let history = self.state.history;
        if history.last().is_some_and(|l| l.converged) {
            return Ok(RegularCalibration { history });
        }
        Err(not_converged(history))
    }
}

/// The error of a calibration that ended without converging, with its history.
pub(crate) fn not_converged(history: History) -> CalibrationError {
    let last = history
        .last()
        .map_or((f64::NAN, f64::NAN), |i| (i.amplitude_error, i.phase_error));
    CalibrationError::NotConverged {
        iterations: history.len(),
        amplitude_error: last.0,
        phase_error: last.1,
        history: Box::new(history),
    }
}

/// First-harmonic amplitude and phase of the record over the stationary window.
fn first_harmonic(
    record: &crate::calibration::Record,
    target: &RegularTarget,
    config: &RegularConfig,
    index: usize,
) -> Result<(f64, f64), CalibrationError> {
    let dt = record.dt();
    let bad = |reason: String| CalibrationError::Record {
        iteration: index,
        reason,
    };
    let m0 = ((config.window_start - record.t0()) / dt - 1e-9)
        .ceil()
        .max(0.0) as usize;
    if m0 + 1 >= record.len() {
        return Err(bad(format!(
            "the record ends at {} s, before the analysis window starts at {} s",
            record.end_time(),
            config.window_start
        )));
    }
    let available = record.len() - m0;
    let n = match config.window_periods {
        None => whole_periods(available, dt, target.period)
            .map_err(|e| bad(format!("analysis window: {e}")))?,
        Some(p) => {
            let n = (p as f64 * target.period / dt).round() as usize;
            if n > available {
                return Err(bad(format!(
                    "{p} periods need {n} samples after {} s; the record has {available}",
                    config.window_start
                )));
            }
            n
        }
    };
    let window = &record.eta()[m0..m0 + n];
    let analysis = analyse(window, dt, record.time(m0), Window::Rectangular)?;
    let bin = analysis
        .bin_of(target.frequency())
        .filter(|&b| b > 0)
        .ok_or_else(|| {
            bad(format!(
                "the wave frequency {} Hz is outside the analysed range (record dt = {dt} s)",
                target.frequency()
            ))
        })?;
    Ok((analysis.amplitudes()[bin], analysis.phases()[bin]))
}
