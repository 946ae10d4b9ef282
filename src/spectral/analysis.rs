//! Amplitude and phase of each Fourier component of a uniformly sampled record.
//!
//! For `N` samples `x_m = x(t0 + m dt)` and the DFT `X_n = sum_m w_m x_m exp(-2 pi i n m / N)`
//! (window `w`), the one-sided amplitudes are `a_0 = |X_0| / W`, `a_n = 2 |X_n| / W` for
//! `0 < n < N/2`, `a_{N/2} = |X_{N/2}| / W` (`N` even), with `W = sum_m w_m` (the coherent
//! gain: `N` for the rectangular window, `N/2` for Hann), and the phases
//! `phi_n = arg(X_n) - 2 pi f_n t0`, wrapped to `(-pi, pi]`, `f_n = n / (N dt)`
//! (Bendat & Piersol 2010, ch. 11; Harris 1978, "On the use of windows for harmonic analysis
//! with the DFT", Proc. IEEE 66).
//!
//! A component exactly on a bin (an integer number of periods in the window) is recovered
//! exactly by the rectangular window; choose the window length with [`whole_periods`]. The
//! (periodic) Hann window `w_m = (1 - cos(2 pi m / N)) / 2` also recovers an isolated on-bin
//! component exactly, but mixes each bin with its two neighbours (by `-1/2` of their
//! amplitude), so use it for leakage-prone records and spectral densities, not for bin-exact
//! calibration.

use std::f64::consts::TAU;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use crate::ConfigError;
use crate::error::require_positive;
use crate::wave::synthesis::{Band, Component};
use crate::wave::{require_finite, wrap_phase};

/// Window applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// No taper: exact for components on bins (whole periods in the window).
    Rectangular,
    /// Periodic Hann window `(1 - cos(2 pi m / N)) / 2`.
    Hann,
}

impl Window {
    /// The window weights for `n` samples.
    pub fn weights(&self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|m| 0.5 * (1.0 - (TAU * m as f64 / n as f64).cos()))
                .collect(),
        }
    }
}

/// Checks a record: at least 2 samples, all finite; `dt` finite and > 0.
pub(crate) fn check_record(record: &[f64], dt: f64) -> Result<(), ConfigError> {
    require_positive("dt", dt)?;
    if record.len() < 2 {
        return Err(ConfigError::Invalid {
            field: "record".into(),
            reason: format!("{} sample(s); at least 2 are needed", record.len()),
        });
    }
    if let Some(i) = record.iter().position(|x| !x.is_finite()) {
        return Err(ConfigError::out_of_range(
            format!("record[{i}]"),
            record[i],
            "finite",
        ));
    }
    Ok(())
}

/// Forward FFT of a real record times a window.
pub(crate) fn fft_real(record: &[f64], weights: &[f64]) -> Vec<Complex<f64>> {
    let mut buf: Vec<Complex<f64>> = record
        .iter()
        .zip(weights)
        .map(|(&x, &w)| Complex::new(x * w, 0.0))
        .collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(buf.len()).process(&mut buf);
    buf
}

/// The one-sided amplitudes and phases of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    df: f64,
    amplitudes: Vec<f64>,
    phases: Vec<f64>,
}

impl Analysis {
    /// Frequency resolution `df = 1 / (N dt)` (Hz).
    pub fn df(&self) -> f64 {
        self.df
    }
    /// Number of one-sided bins (`N/2 + 1`), bin `n` at `n df`.
    pub fn len(&self) -> usize {
        self.amplitudes.len()
    }
    /// True when there is no bin (never for a valid analysis).
    pub fn is_empty(&self) -> bool {
        self.amplitudes.is_empty()
    }
    /// Frequency of bin `n` (Hz).
    pub fn frequency(&self, n: usize) -> f64 {
        n as f64 * self.df
    }
    /// Amplitudes per bin (unit of the record); bin 0 is the mean.
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }
    /// Phases per bin (rad, `(-pi, pi]`, referred to `t = 0`).
    pub fn phases(&self) -> &[f64] {
        &self.phases
    }
    /// Index of the bin nearest to `f` (Hz), if inside the one-sided range.
    pub fn bin_of(&self, f: f64) -> Option<usize> {
        let n = (f / self.df).round();
        if n.is_finite() && n >= 0.0 && (n as usize) < self.len() {
            Some(n as usize)
        } else {
            None
        }
    }
    /// The component of bin `n`.
    pub fn component(&self, n: usize) -> Option<Component> {
        Some(Component {
            frequency: self.frequency(n),
            amplitude: *self.amplitudes.get(n)?,
            phase: self.phases[n],
        })
    }
    /// The components of every bin `n >= 1` whose frequency lies in `band` (the linear band
    /// of a calibration).
    pub fn band(&self, band: Band) -> Vec<Component> {
        (1..self.len())
            .filter(|&n| band.contains(self.frequency(n)))
            .filter_map(|n| self.component(n))
            .collect()
    }
}

/// Analyses `record` (samples at `t0 + m dt`, `t0` and `dt` in s) with `window`.
///
/// # Errors
/// [`ConfigError`] naming `dt`, `t0` or `record` (fewer than 2 samples, or a non-finite one).
///
/// ```
/// use sphwave::spectral::{analyse, Window};
/// let dt = 0.05;
/// let x: Vec<f64> = (0..200).map(|m| 0.1 * (std::f64::consts::TAU * 0.5 * m as f64 * dt + 0.3).cos()).collect();
/// let a = analyse(&x, dt, 0.0, Window::Rectangular).unwrap();
/// let n = a.bin_of(0.5).unwrap();
/// assert!((a.amplitudes()[n] - 0.1).abs() < 1e-12);
/// assert!((a.phases()[n] - 0.3).abs() < 1e-12);
/// ```
pub fn analyse(record: &[f64], dt: f64, t0: f64, window: Window) -> Result<Analysis, ConfigError> {
    check_record(record, dt)?;
    require_finite("t0", t0)?;
    let n = record.len();
    let w = window.weights(n);
    let gain: f64 = w.iter().sum();
    let spec = fft_real(record, &w);
    let half = n / 2;
    let df = 1.0 / (n as f64 * dt);
    let mut amplitudes = Vec::with_capacity(half + 1);
    let mut phases = Vec::with_capacity(half + 1);
    for (j, x) in spec.iter().take(half + 1).enumerate() {
        let edge = j == 0 || (n.is_multiple_of(2) && j == half);
        let scale = if edge { 1.0 } else { 2.0 };
        amplitudes.push(scale * x.norm() / gain);
        let f = j as f64 * df;
        phases.push(wrap_phase(x.arg() - TAU * f * t0));
    }
    Ok(Analysis {
        df,
        amplitudes,
        phases,
    })
}

/// The number of samples (`<= n_samples`) spanning the largest whole number of periods
/// `period` (s) at spacing `dt` (s): `round(m T / dt)` with `m = floor(n_samples dt / T)`.
/// When `T / dt` is not an integer the window holds `m` periods only to within `dt / 2`.
///
/// # Errors
/// [`ConfigError`] naming `dt` or `period`, or `n_samples` when the record is shorter than
/// one period.
pub fn whole_periods(n_samples: usize, dt: f64, period: f64) -> Result<usize, ConfigError> {
    require_positive("dt", dt)?;
    require_positive("period", period)?;
    let m = (n_samples as f64 * dt / period * (1.0 + 1e-12)).floor();
    if m < 1.0 {
        return Err(ConfigError::out_of_range(
            "n_samples",
            n_samples as f64,
            format!("at least one period ({} samples)", (period / dt).ceil()),
        ));
    }
    Ok(((m * period / dt).round() as usize).min(n_samples))
}

/// The part of `record` (spacing `dt`, s) whose frequencies lie in `band` (the mean removed):
/// FFT, zero every bin outside the band, inverse FFT (rectangular window; exact for on-bin
/// components). The linear part of a gauge record when `band` is the linear band.
///
/// # Errors
/// [`ConfigError`] naming `dt` or `record`.
pub fn band_pass(record: &[f64], dt: f64, band: Band) -> Result<Vec<f64>, ConfigError> {
    check_record(record, dt)?;
    let n = record.len();
    let mut spec = fft_real(record, &vec![1.0; n]);
    let df = 1.0 / (n as f64 * dt);
    for (j, x) in spec.iter_mut().enumerate() {
        // Bin j and its mirror N - j stand for the frequency min(j, N - j) df.
        let f = j.min(n - j) as f64 * df;
        if j == 0 || !band.contains(f) {
            *x = Complex::new(0.0, 0.0);
        }
    }
    let mut planner = FftPlanner::new();
    planner.plan_fft_inverse(n).process(&mut spec);
    Ok(spec.iter().map(|c| c.re / n as f64).collect())
}
