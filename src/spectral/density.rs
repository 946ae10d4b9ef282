//! One-sided power spectral density of a record (m^2/Hz for an elevation in m), and its
//! moments and integral wave parameters.
//!
//! Periodogram (Bendat & Piersol 2010, eq. 11.102, one-sided, window-power normalised):
//! `S_n = c_n dt |X_n|^2 / sum_m w_m^2`, `c_n = 2` for `0 < n < N/2` and 1 at `n = 0` and at
//! the Nyquist bin, `X_n` the DFT of the windowed record with its mean removed; then
//! `sum_n S_n df` is the record's variance (Parseval) for the rectangular window. Welch's
//! method (Welch 1967, IEEE Trans. Audio Electroacoust. 15) averages periodograms of segments
//! overlapping by half. `Hm0 = 4 sqrt(m0)` (IAHR 1989 list of sea-state parameters).

use crate::ConfigError;
use crate::spectral::analysis::{Window, check_record, fft_real};
use crate::wave::synthesis::Band;

/// A one-sided spectral density sampled at `n df`, `n = 0..len`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralDensity {
    df: f64,
    density: Vec<f64>,
}

impl SpectralDensity {
    /// Frequency resolution (Hz).
    pub fn df(&self) -> f64 {
        self.df
    }
    /// Density per bin (unit^2/Hz).
    pub fn density(&self) -> &[f64] {
        &self.density
    }
    /// Frequencies of the bins (Hz).
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.density.len())
            .map(|n| n as f64 * self.df)
            .collect()
    }
    /// Moment `m_k = sum_n f_n^k S_n df` over the bins with `f_n` in `band` (or all bins
    /// `n >= 1` when `band` is `None`) (unit^2 Hz^k).
    pub fn moment(&self, k: i32, band: Option<Band>) -> f64 {
        self.density
            .iter()
            .enumerate()
            .skip(1)
            .map(|(n, &s)| (n as f64 * self.df, s))
            .filter(|&(f, _)| band.is_none_or(|b| b.contains(f)))
            .map(|(f, s)| f.powi(k) * s * self.df)
            .sum()
    }
    /// `Hm0 = 4 sqrt(m0)` (unit of the record).
    pub fn hm0(&self) -> f64 {
        4.0 * self.moment(0, None).sqrt()
    }
    /// Peak period `Tp = 1 / f_peak` (s), `f_peak` the first bin of largest density
    /// (`n >= 1`); infinite when there is no such bin (a two-sample record).
    pub fn tp(&self) -> f64 {
        let (n, _) =
            self.density
                .iter()
                .enumerate()
                .skip(1)
                .fold(
                    (0, f64::NEG_INFINITY),
                    |acc, (n, &s)| if s > acc.1 { (n, s) } else { acc },
                );
        1.0 / (n as f64 * self.df)
    }
    /// `Tm01 = m0 / m1` (s).
    pub fn tm01(&self) -> f64 {
        self.moment(0, None) / self.moment(1, None)
    }
    /// `Tm02 = sqrt(m0 / m2)` (s).
    pub fn tm02(&self) -> f64 {
        (self.moment(0, None) / self.moment(2, None)).sqrt()
    }
}

fn segment_density(record: &[f64], dt: f64, window: Window) -> Vec<f64> {
    let n = record.len();
    let mean = record.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = record.iter().map(|x| x - mean).collect();
    let w = window.weights(n);
    let power: f64 = w.iter().map(|w| w * w).sum();
    let spec = fft_real(&centred, &w);
    let half = n / 2;
    spec.iter()
        .take(half + 1)
        .enumerate()
        .map(|(j, x)| {
            let edge = j == 0 || (n.is_multiple_of(2) && j == half);
            let c = if edge { 1.0 } else { 2.0 };
            c * dt * x.norm_sqr() / power
        })
        .collect()
}

/// Periodogram of the whole record (spacing `dt`, s).
///
/// # Errors
/// [`ConfigError`] naming `dt` or `record`.
pub fn periodogram(
    record: &[f64],
    dt: f64,
    window: Window,
) -> Result<SpectralDensity, ConfigError> {
    check_record(record, dt)?;
    Ok(SpectralDensity {
        df: 1.0 / (record.len() as f64 * dt),
        density: segment_density(record, dt, window),
    })
}

/// Welch estimate: mean of the periodograms of segments of `segment` samples overlapping by
/// half, each tapered by `window` (Hann is the usual choice).
///
/// # Errors
/// [`ConfigError`] naming `dt`, `record` or `segment` (at least 2 and at most the record
/// length).
pub fn welch(
    record: &[f64],
    dt: f64,
    segment: usize,
    window: Window,
) -> Result<SpectralDensity, ConfigError> {
    check_record(record, dt)?;
    if segment < 2 || segment > record.len() {
        return Err(ConfigError::out_of_range(
            "segment",
            segment as f64,
            format!("in [2, {}] (the record length)", record.len()),
        ));
    }
    let step = (segment / 2).max(1);
    let mut acc = vec![0.0; segment / 2 + 1];
    let mut count = 0usize;
    let mut start = 0;
    while start + segment <= record.len() {
        for (a, s) in
            acc.iter_mut()
                .zip(segment_density(&record[start..start + segment], dt, window))
        {
            *a += s;
        }
        count += 1;
        start += step;
    }
    for a in &mut acc {
        *a /= count as f64;
    }
    Ok(SpectralDensity {
        df: 1.0 / (segment as f64 * dt),
        density: acc,
    })
}
