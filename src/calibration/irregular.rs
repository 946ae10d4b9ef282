//! Irregular-wave calibration of the linear band, component by component, amplitude and
//! phase (Nunziata 2025, sections 3.3.2 and 5.2).
//!
//! 1. The target record at the control point (a measured record, or a [`FocusedGroup`]) is analysed
//!    by FFT over its whole length (rectangular window); the components of the linear band
//!    (Nunziata 2025: 0.60-0.90 Hz around `fp = 0.75 Hz`) are the targets `(a_tgt, phi_tgt)`; the
//!    sub- and super-harmonics outside the band are left to the flume to generate.
//! 2. The input components start at the targets; the paddle signal is built from them
//!    ([`PaddleConfig::irregular_signal`]: phases propagated back to the paddle with each
//!    component's wavenumber, amplitudes through the Biesel transfer function, Nunziata
//!    2025, eqs. 3.13-3.15), sampled from `t = 0` to the end of the target record.
//! 3. The flume's record is taken at the target's sample times and analysed the same way:
//!    `(a_out, phi_out)` on the same bins.
//! 4. Converged when, on the dominant components (those holding `dominant_share`, default 90 %,
//!    of the band's target energy, [`dominant_components`]), every `|a_out / a_tgt - 1|` is
//!    below `amplitude_tolerance` (default 5 %) and every `|wrap(phi_out - phi_tgt)|` below
//!    `phase_tolerance` (default `pi / 18`) (Nunziata 2025, section 5.2.2).
//! 5. Otherwise every component is corrected, Nunziata (2025), eqs. 3.16-3.17
//!    ([`amplitude_update`], [`phase_update`]), and the loop goes back to 2, at most
//!    `max_iterations` times.
//!
//! After convergence the full measured spectrum is compared with second-order theory
//! ([`second_order_comparison`]).
//!
//! [`FocusedGroup`]: crate::calibration::FocusedGroup
//! [`PaddleConfig::irregular_signal`]: crate::wave::PaddleConfig::irregular_signal

use std::f64::consts::PI;

use crate::ConfigError;
use crate::calibration::error::CalibrationError;
use crate::calibration::flume::Flume;
use crate::calibration::harmonics::{SecondOrderComparison, second_order_comparison};
use crate::calibration::history::{ComponentState, History, Iteration};
use crate::calibration::record::Record;
use crate::calibration::regular::not_converged;
use crate::calibration::state::{CalibrationState, Status, TargetKind, check_state, status_of};
use crate::calibration::update::{amplitude_update, dominant_components, phase_update};
use crate::spectral::{Window, analyse};
use crate::wave::synthesis::{Band, Component, uniform_times};
use crate::wave::{MotionSeries, PaddleConfig, wrap_phase};

/// Options of an irregular-wave calibration. Build with [`IrregularConfig::new`] and change
/// the public fields; they are checked when the calibration starts
/// ([`IrregularConfig::validate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrregularConfig {
    /// The linear band `[f_lo, f_hi]` (Hz) that is calibrated.
    pub band: Band,
    /// Amplitude tolerance on `|a_out / a_tgt - 1|` (-), in `(0, 1)`; default 0.05 (Nunziata
    /// 2025).
    pub amplitude_tolerance: f64,
    /// Phase tolerance on `|wrap(phi_out - phi_tgt)|` (rad), in `(0, pi]`; default `pi / 18`
    /// (Nunziata 2025).
    pub phase_tolerance: f64,
    /// Share of the band's target energy held by the dominant components, in `(0, 1]`;
    /// default 0.9.
    pub dominant_share: f64,
    /// Most iterations (flume runs), >= 1; default 20.
    pub max_iterations: usize,
    /// Paddle-signal sampling interval (s); `None`: the target record's.
    pub paddle_dt: Option<f64>,
    /// Largest factor of one amplitude update, >= 1 (default 5): see [`amplitude_update`].
    pub max_amplitude_factor: f64,
}

impl IrregularConfig {
    /// Defaults for the linear band `band`: 5 %, `pi / 18`, 90 % of the energy, 20
    /// iterations, the target's sampling.
    pub fn new(band: Band) -> Self {
        Self {
            band,
            amplitude_tolerance: 0.05,
            phase_tolerance: PI / 18.0,
            dominant_share: 0.9,
            max_iterations: 20,
            paddle_dt: None,
            max_amplitude_factor: 5.0,
        }
    }

    /// Checks the options.
    ///
    /// # Errors
    /// [`ConfigError`] naming the field and its allowed range (an empty band names `band`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        Band::new(self.band.f_lo, self.band.f_hi).map_err(|e| ConfigError::Invalid {
            field: "band".into(),
            reason: e.to_string(),
        })?;
        let in_open_unit = |x: f64| x.is_finite() && x > 0.0 && x < 1.0;
        if !in_open_unit(self.amplitude_tolerance) {
            return Err(ConfigError::out_of_range(
                "amplitude_tolerance",
                self.amplitude_tolerance,
                "in (0, 1)",
            ));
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
        if !(self.dominant_share.is_finite()
            && self.dominant_share > 0.0
            && self.dominant_share <= 1.0)
        {
            return Err(ConfigError::out_of_range(
                "dominant_share",
                self.dominant_share,
                "in (0, 1]",
            ));
        }
        if self.max_iterations == 0 {
            return Err(ConfigError::out_of_range("max_iterations", 0.0, ">= 1"));
        }
        if let Some(dt) = self.paddle_dt {
            crate::error::require_positive("paddle_dt", dt)?;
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

/// The linear-band components of a target record (FFT over the whole record, rectangular
/// window, phases referred to `t = 0`), every bin with `f_lo <= f <= f_hi`.
///
/// # Errors
/// [`ConfigError::Invalid`] naming `band` when no bin lies in it, or `target` when the band
/// holds no energy.
pub fn target_components(target: &Record, band: Band) -> Result<Vec<Component>, ConfigError> {
    let analysis = analyse(target.eta(), target.dt(), target.t0(), Window::Rectangular)?;
    let comps = analysis.band(band);
    if comps.is_empty() {
        return Err(ConfigError::Invalid {
            field: "band".into(),
            reason: format!(
                "no FFT bin of the target record (df = {} Hz, up to {} Hz) lies in [{}, {}] Hz",
                analysis.df(),
                analysis.frequency(analysis.len() - 1),
                band.f_lo,
                band.f_hi
            ),
        });
    }
    if comps.iter().all(|c| c.amplitude == 0.0) {
        return Err(ConfigError::Invalid {
            field: "target".into(),
            reason: "the target record has no energy in the band".into(),
        });
    }
    Ok(comps)
}

/// A converged irregular-wave calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularCalibration {
    /// Every iteration; the last one converged.
    pub history: History,
    /// Indices (into each iteration's `components`) of the dominant components.
    pub dominant: Vec<usize>,
    /// The converged record's spectrum against second-order theory.
    pub second_order: SecondOrderComparison,
}

impl IrregularCalibration {
    /// Number of iterations (flume runs) to convergence.
    pub fn iterations(&self) -> usize {
        self.history.len()
    }
    /// The converged iteration.
    pub fn last(&self) -> &Iteration {
        // An IrregularCalibration is only built with at least one iteration.
        &self.history.iterations[self.history.len() - 1]
    }
    /// The calibrated input components (at the control point).
    pub fn input(&self) -> Vec<Component> {
        self.last()
            .components
            .iter()
            .map(|c| Component {
                frequency: c.frequency,
                amplitude: c.input_amplitude,
                phase: c.input_phase,
            })
            .collect()
    }
    /// The calibrated paddle motion.
    pub fn paddle(&self) -> &MotionSeries {
        &self.last().paddle
    }
}

/// Calibrates the linear band of the paddle signal so that the elevation at the control point
/// reproduces `target` there; see the [module documentation](self).
///
/// The target record must start at `t0 >= 0`; the paddle runs from `t = 0` to its end, and
/// each record returned by the flume must cover the target's sample times.
///
/// # Errors
/// [`CalibrationError::Config`] naming the bad field (of `config`, `band`, or `target`);
/// [`CalibrationError::Flume`] when a run fails; [`CalibrationError::Record`] when a record
/// does not cover the target's times; [`CalibrationError::NotConverged`] with the history
/// after `max_iterations`.
///
/// ```
/// use sphwave::calibration::{calibrate_irregular, FocusedGroup, IrregularConfig, SurrogateFlume};
/// use sphwave::wave::synthesis::Band;
/// use sphwave::wave::{JonswapNormalisation, PaddleConfig, PaddleKind, Spectrum};
/// let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 4.2).unwrap();
/// let band = Band::new(0.6, 0.9).unwrap();
/// let group = FocusedGroup {
///     spectrum: Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap(),
///     band, crest: 0.05, t_focus: 20.0, duration: 40.0, dt: 0.05, bound_waves: true,
/// };
/// let target = group.record(&paddle).unwrap();
/// let mut flume = SurrogateFlume::new(paddle).with_gain(0.8).unwrap().with_phase_lag(0.5).unwrap();
/// let result = calibrate_irregular(&mut flume, &target, &IrregularConfig::new(band)).unwrap();
/// assert_eq!(result.iterations(), 2);
/// assert!(result.last().amplitude_error < 1e-9);
/// ```
pub fn calibrate_irregular<F: Flume + ?Sized>(
    flume: &mut F,
    target: &Record,
    config: &IrregularConfig,
) -> Result<IrregularCalibration, CalibrationError> {
    let mut calibrator = IrregularCalibrator::new(*flume.paddle(), target, *config)?;
    while calibrator.status() == Status::Next {
        calibrator.step(flume)?;
    }
    calibrator.finish()
}

/// An irregular-wave calibration one iteration at a time: the driver of
/// [`calibrate_irregular`] with its state ([`CalibrationState`]) open, so that the iterations
/// can run in separate processes (read the state, [`IrregularCalibrator::step`], write the
/// state). Continued from its state, a calibration gives bit for bit the iterations of
/// [`calibrate_irregular`].
#[derive(Debug, Clone)]
pub struct IrregularCalibrator {
    paddle: PaddleConfig,
    config: IrregularConfig,
    /// The target components of the band.
    targets: Vec<Component>,
    /// Indices of the dominant ones.
    dominant: Vec<usize>,
    is_dominant: Vec<bool>,
    /// Samples, spacing and start of the target record.
    n: usize,
    dt: f64,
    t0: f64,
    end_time: f64,
    /// The paddle signal's sample times.
    times: Vec<f64>,
    state: CalibrationState,
}

impl IrregularCalibrator {
    /// A calibration of the linear band of `target` on a flume with the wavemaker `paddle`,
    /// before its first iteration (the input components are the targets).
    ///
    /// # Errors
    /// [`CalibrationError::Config`] naming the bad field (of `config`, `band`, or `target`).
    pub fn new(
        paddle: PaddleConfig,
        target: &Record,
        config: IrregularConfig,
    ) -> Result<Self, CalibrationError> {
        let mut c = Self::with_state(
            paddle,
            target,
            config,
            CalibrationState {
                kind: TargetKind::Irregular,
                label: String::new(),
                input: Vec::new(),
                history: History::default(),
            },
        )?;
        c.state.input = c.targets.clone();
        Ok(c)
    }

    /// The calibration continued from `state` (written by an earlier process), with the same
    /// paddle, target and options (`config.max_iterations` may be larger).
    ///
    /// # Errors
    /// As [`IrregularCalibrator::new`]; [`CalibrationError::State`] when `state` is not of
    /// this target (its kind, its components' frequencies, an iteration's targets or dominant
    /// set differ).
    pub fn resume(
        paddle: PaddleConfig,
        target: &Record,
        config: IrregularConfig,
        state: CalibrationState,
    ) -> Result<Self, CalibrationError> {
        let c = Self::with_state(paddle, target, config, state)?;
        let targets: Vec<(Component, bool)> = c
            .targets
            .iter()
            .copied()
            .zip(c.is_dominant.iter().copied())
            .collect();
        check_state(&c.state, TargetKind::Irregular, &targets)?;
        Ok(c)
    }

    fn with_state(
        paddle: PaddleConfig,
        target: &Record,
        config: IrregularConfig,
        state: CalibrationState,
    ) -> Result<Self, CalibrationError> {
        config.validate()?;
        if target.t0() < 0.0 {
            return Err(ConfigError::out_of_range("target.t0", target.t0(), ">= 0").into());
        }
        let targets = target_components(target, config.band)?;
        let amplitudes: Vec<f64> = targets.iter().map(|c| c.amplitude).collect();
        let dominant = dominant_components(&amplitudes, config.dominant_share);
        let mut is_dominant = vec![false; targets.len()];
        for &i in &dominant {
            is_dominant[i] = true;
        }
        let dt_p = config.paddle_dt.unwrap_or(target.dt());
        // Paddle samples 0, dt_p, ... up to (at least) the last target time.
        let n_p = ((target.end_time() / dt_p) * (1.0 - 1e-12)).ceil() as usize + 1;
        Ok(Self {
            paddle,
            config,
            targets,
            dominant,
            is_dominant,
            n: target.len(),
            dt: target.dt(),
            t0: target.t0(),
            end_time: target.end_time(),
            times: uniform_times(n_p.max(2), dt_p, 0.0),
            state,
        })
    }

    /// Where the calibration stands.
    pub fn status(&self) -> Status {
        status_of(&self.state.history, self.config.max_iterations)
    }

    /// The state: the next run's input and every iteration so far.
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

    /// Indices of the dominant components.
    pub fn dominant(&self) -> &[usize] {
        &self.dominant
    }

    /// The record of the last iteration at the target's sample times.
    fn window(&self, record: &Record, index: usize) -> Result<Vec<f64>, CalibrationError> {
        record
            .resampled(self.t0, self.dt, self.n)
            .ok_or_else(|| CalibrationError::Record {
                iteration: index,
                reason: format!(
                    "the record ({} to {} s) does not cover the target's times ({} to {} s)",
                    record.t0(),
                    record.end_time(),
                    self.t0,
                    self.end_time
                ),
            })
    }

    /// The next iteration: runs the paddle signal of the current input components on
    /// `flume`, analyses the record on the target's bins, and (when it misses the tolerances)
    /// corrects every component. Returns the new status. On an error the state is left as it
    /// was. A calibration that has converged, or has run `max_iterations` iterations, runs
    /// nothing and returns its status.
    ///
    /// # Errors
    /// [`CalibrationError::Flume`] when the run fails; [`CalibrationError::Record`] when its
    /// record does not cover the target's times.
    pub fn step<F: Flume + ?Sized>(&mut self, flume: &mut F) -> Result<Status, CalibrationError> {
        if self.status() != Status::Next {
            return Ok(self.status());
        }
        let index = self.state.history.len() + 1;
        let motion = self
            .paddle
            .irregular_signal(&self.state.input, &self.times)?;
        let record = flume
            .run(&motion)
            .map_err(|e| CalibrationError::flume(index, e))?;
        let window = self.window(&record, index)?;
        let analysis = analyse(&window, self.dt, self.t0, Window::Rectangular)?;
        let output = analysis.band(self.config.band);
        let mut components = Vec::with_capacity(self.targets.len());
        let (mut amp_err, mut phase_err) = (0.0f64, 0.0f64);
        let rows = self.targets.iter().zip(&self.state.input).zip(&output);
        for (i, ((t, inp), out)) in rows.enumerate() {
            let amplitude_error = if t.amplitude > 0.0 {
                out.amplitude / t.amplitude - 1.0
            } else if out.amplitude == 0.0 {
                0.0
            } else {
                f64::INFINITY
            };
            let phase_error = wrap_phase(out.phase - t.phase);
            if self.is_dominant[i] {
                amp_err = amp_err.max(amplitude_error.abs());
                phase_err = phase_err.max(phase_error.abs());
            }
            components.push(ComponentState {
                frequency: t.frequency,
                target_amplitude: t.amplitude,
                target_phase: t.phase,
                input_amplitude: inp.amplitude,
                input_phase: inp.phase,
                output_amplitude: out.amplitude,
                output_phase: out.phase,
                amplitude_error,
                phase_error,
                dominant: self.is_dominant[i],
            });
        }
        let converged =
            amp_err < self.config.amplitude_tolerance && phase_err < self.config.phase_tolerance;
        if !converged {
            let rows = self.state.input.iter_mut().zip(&self.targets).zip(&output);
            for ((inp, t), out) in rows {
                inp.amplitude = amplitude_update(
                    inp.amplitude,
                    t.amplitude,
                    out.amplitude,
                    self.config.max_amplitude_factor,
                );
                inp.phase = phase_update(inp.phase, t.phase, out.phase);
            }
        }
        self.state.history.iterations.push(Iteration {
            index,
            paddle: motion,
            record,
            components,
            amplitude_error: amp_err,
            phase_error: phase_err,
            converged,
        });
        Ok(self.status())
    }

    /// The result when the last iteration converged, with its spectrum compared with
    /// second-order theory.
    ///
    /// # Errors
    /// [`CalibrationError::NotConverged`] with the history otherwise;
    /// [`CalibrationError::Config`] when the comparison cannot be made.
    pub fn finish(self) -> Result<IrregularCalibration, CalibrationError> {
        let Some(last) = self.state.history.last().filter(|l| l.converged) else {
            return Err(not_converged(self.state.history));
        };
        let window = self.window(&last.record, last.index)?;
        let second_order =
            second_order_comparison(&window, self.dt, self.t0, self.config.band, &self.paddle)?;
        Ok(IrregularCalibration {
            history: self.state.history,
            dominant: self.dominant,
            second_order,
        })
    }
}
