//! A uniformly sampled free-surface elevation record at the control point.

use std::fmt::Write as _;
use std::io::{BufRead, Write};

use crate::ConfigError;
use crate::error::require_positive;
use crate::wave::MotionSeries;
use crate::wave::motion_file::MotionFileError;

/// Samples `eta[m]` (m, relative to the still water level) at times `t0 + m dt` (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    dt: f64,
    t0: f64,
    eta: Vec<f64>,
}

impl Record {
    /// A validated record: `dt` finite and > 0, `t0` finite, at least 2 samples, all finite.
    ///
    /// # Errors
    /// [`ConfigError`] naming `dt`, `t0` or `eta` (`eta[i]` for a non-finite sample).
    pub fn new(dt: f64, t0: f64, eta: Vec<f64>) -> Result<Self, ConfigError> {
        require_positive("dt", dt)?;
        if !t0.is_finite() {
            return Err(ConfigError::out_of_range("t0", t0, "finite"));
        }
        if eta.len() < 2 {
            return Err(ConfigError::Invalid {
                field: "eta".into(),
                reason: format!("{} sample(s); at least 2 are needed", eta.len()),
            });
        }
        if let Some(i) = eta.iter().position(|x| !x.is_finite()) {
            return Err(ConfigError::out_of_range(
                format!("eta[{i}]"),
                eta[i],
                "finite",
            ));
        }
        Ok(Self { dt, t0, eta })
    }

    /// A record from sample times and values; the times must be uniformly spaced to within
    /// `1e-6 dt` (as written by a gauge or read from a file).
    ///
    /// # Errors
    /// [`ConfigError`] naming `time` (fewer than 2, not uniform) or the values.
    pub fn from_samples(time: &[f64], eta: Vec<f64>) -> Result<Self, ConfigError> {
        if time.len() != eta.len() {
            return Err(ConfigError::Invalid {
                field: "eta".into(),
                reason: format!("{} values for {} times", eta.len(), time.len()),
            });
        }
        if time.len() < 2 {
            return Err(ConfigError::Invalid {
                field: "time".into(),
                reason: format!("{} sample(s); at least 2 are needed", time.len()),
            });
        }
        let n = time.len();
        let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
        require_positive("time step", dt)?;
        for (i, &t) in time.iter().enumerate() {
            let expected = time[0] + i as f64 * dt;
            let on_grid = (t - expected).abs() <= 1e-6 * dt;
            if !on_grid {
                return Err(ConfigError::out_of_range(
                    format!("time[{i}]"),
                    t,
                    format!("uniformly spaced: {expected} (dt = {dt})"),
                ));
            }
        }
        Self::new(dt, time[0], eta)
    }

    /// Reads a two-column text record `t eta` in the formats accepted by
    /// [`MotionSeries::read`] (separators `;`, `,`, tab or space; header and `#` lines
    /// skipped; further columns ignored); the times must be uniform.
    ///
    /// # Errors
    /// [`MotionFileError`].
    pub fn read<R: BufRead>(r: R) -> Result<Self, MotionFileError> {
        let s = MotionSeries::read(r)?;
        Ok(Self::from_samples(s.time(), s.position().to_vec())?)
    }

    /// Sampling interval (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Time of the first sample (s).
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// Elevations (m).
    pub fn eta(&self) -> &[f64] {
        &self.eta
    }
    /// Number of samples (at least 2).
    pub fn len(&self) -> usize {
        self.eta.len()
    }
    /// Always false (a record has at least 2 samples).
    pub fn is_empty(&self) -> bool {
        self.eta.is_empty()
    }
    /// Time of sample `m` (s).
    pub fn time(&self, m: usize) -> f64 {
        self.t0 + m as f64 * self.dt
    }
    /// Time of the last sample (s).
    pub fn end_time(&self) -> f64 {
        self.time(self.eta.len() - 1)
    }
    /// The sample times (s).
    pub fn times(&self) -> Vec<f64> {
        (0..self.eta.len()).map(|m| self.time(m)).collect()
    }

    /// Linear interpolation at `t` (s), `None` outside `[t0, end_time]` (beyond a relative
    /// `1e-9 dt` of slack).
    pub fn value_at(&self, t: f64) -> Option<f64> {
        let s = (t - self.t0) / self.dt;
        let last = (self.eta.len() - 1) as f64;
        if !(s >= -1e-9 && s <= last + 1e-9) {
            return None;
        }
        let s = s.clamp(0.0, last);
        let j = (s.floor() as usize).min(self.eta.len() - 2);
        let frac = s - j as f64;
        Some(self.eta[j] + frac * (self.eta[j + 1] - self.eta[j]))
    }

    /// The `n` samples at `t_start + m dt` (s) taken from this record: sliced when the times
    /// fall on this record's samples (to `1e-6 dt`) and the spacing is equal, linearly
    /// interpolated otherwise; `None` when the window is not covered.
    pub fn resampled(&self, t_start: f64, dt: f64, n: usize) -> Option<Vec<f64>> {
        let s0 = (t_start - self.t0) / self.dt;
        let j0 = s0.round();
        if (dt - self.dt).abs() <= 1e-9 * self.dt && (s0 - j0).abs() <= 1e-6 && j0 >= 0.0 {
            let j0 = j0 as usize;
            return self.eta.get(j0..j0 + n).map(<[f64]>::to_vec);
        }
        (0..n)
            .map(|m| self.value_at(t_start + m as f64 * dt))
            .collect()
    }

    /// The record as CSV text: header `t [s],eta [m]`, one line per sample.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.eta.len() * 40 + 16);
        s.push_str("t [s],eta [m]\n");
        for (m, e) in self.eta.iter().enumerate() {
            // Writing to a String cannot fail.
            let _ = writeln!(s, "{:?},{e:?}", self.time(m));
        }
        s
    }

    /// Writes [`Record::to_csv`].
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        w.write_all(self.to_csv().as_bytes())
    }
}
