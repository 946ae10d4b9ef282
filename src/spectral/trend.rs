//! The least-squares straight line of a uniformly sampled record, and the record without it.
//!
//! A slow drift of the measured mean level (the weakly-compressible fluid settling, or the
//! density diffusion's hydrostatic reference moving mass about) puts a ramp under a gauge
//! record. Its spectrum falls as `1/f` and fills the lowest bins, where the difference-frequency
//! (sub-harmonic) waves of an irregular sea are measured. Removing the record's own fitted
//! line also removes the part of those waves that correlates with a line, most of all in the
//! lowest bin; to compare with theory, fit the line jointly with the waves instead
//! ([`crate::calibration::second_order_comparison_detrended`]).

/// The least-squares line `mean + slope (t - t_mid)` of `record` (samples every `dt`,
/// `t_mid` the record's mid-time): `(mean, slope)`, slope per second. An empty or
/// one-sample record has slope 0.
///
/// ```
/// use sphwave::spectral::linear_trend;
/// let dt = 0.1;
/// let x: Vec<f64> = (0..50).map(|m| 2.0 + 0.3 * m as f64 * dt).collect();
/// let (mean, slope) = linear_trend(&x, dt);
/// assert!((slope - 0.3).abs() < 1e-12);
/// assert!((mean - (2.0 + 0.3 * 2.45)).abs() < 1e-12);
/// ```
pub fn linear_trend(record: &[f64], dt: f64) -> (f64, f64) {
    if record.is_empty() {
        return (0.0, 0.0);
    }
    let n = record.len() as f64;
    let tm = 0.5 * (n - 1.0) * dt;
    let mean = record.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, &e) in record.iter().enumerate() {
        let t = i as f64 * dt - tm;
        sxy += t * (e - mean);
        sxx += t * t;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    (mean, slope)
}

/// `record` less its least-squares line ([`linear_trend`]), and the line's slope.
///
/// ```
/// use sphwave::spectral::detrend;
/// let dt = 0.5;
/// let x: Vec<f64> = (0..8).map(|m| (m as f64).powi(2)).collect();
/// let (r, _) = detrend(&x, dt);
/// // What is left has no mean and no slope.
/// assert!(r.iter().sum::<f64>().abs() < 1e-12);
/// assert!(sphwave::spectral::linear_trend(&r, dt).1.abs() < 1e-12);
/// ```
pub fn detrend(record: &[f64], dt: f64) -> (Vec<f64>, f64) {
    let (mean, slope) = linear_trend(record, dt);
    let tm = 0.5 * (record.len() as f64 - 1.0) * dt;
    let out = record
        .iter()
        .enumerate()
        .map(|(i, &e)| e - mean - slope * (i as f64 * dt - tm))
        .collect();
    (out, slope)
}
