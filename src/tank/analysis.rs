//! Regular-wave analysis of gauge records: first and second harmonics over a stationary
//! window against Airy and Stokes-2, and the reflection coefficient.

use crate::error::{ConfigError, require_positive};
use crate::spectral::analysis::{Window, analyse, whole_periods};
use crate::wave::dispersion::LinearWave;
use crate::wave::stokes2::second_harmonic_ratio;
use crate::wave::wrap_phase;
use rustfft::num_complex::Complex;

/// First and second harmonics of an elevation record (convention `a cos(omega t + phi)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonics {
    /// First-harmonic amplitude (m).
    pub amplitude: f64,
    /// First-harmonic phase (rad).
    pub phase: f64,
    /// Second-harmonic amplitude (m).
    pub second_amplitude: f64,
    /// Second-harmonic phase (rad).
    pub second_phase: f64,
    /// Mean over the window (m): set-down or gauge bias.
    pub mean: f64,
}

/// The harmonics of `record` (samples at `t0 + m dt`, s) at the frequencies `1/period` and
/// `2/period`, by FFT over the last `periods` whole periods of the record (a rectangular
/// window of whole periods puts both on exact bins, no leakage).
///
/// # Errors
/// [`ConfigError`] naming `record` when it is shorter than one period or holds `NaN` in the
/// window (a dry gauge), or `dt`, `period`, `periods`.
pub fn harmonic(
    record: &[f64],
    dt: f64,
    t0: f64,
    period: f64,
    periods: f64,
) -> Result<Harmonics, ConfigError> {
    require_positive("periods", periods)?;
    let want = ((periods * period / dt).round() as usize).min(record.len());
    let m = whole_periods(want, dt, period)?;
    let start = record.len() - m;
    let window = &record[start..];
    if window.iter().any(|x| !x.is_finite()) {
        return Err(ConfigError::Invalid {
            field: "record".into(),
            reason: "the analysis window holds NaN samples (a dry or submerged gauge)".into(),
        });
    }
    let an = analyse(window, dt, t0 + start as f64 * dt, Window::Rectangular)?;
    let bin = |f: f64| {
        an.bin_of(f).ok_or_else(|| ConfigError::Invalid {
            field: "record".into(),
            reason: format!("no spectral bin at {f} Hz (window too short)"),
        })
    };
    let (k1, k2) = (bin(1.0 / period)?, bin(2.0 / period)?);
    Ok(Harmonics {
        amplitude: an.amplitudes()[k1],
        phase: an.phases()[k1],
        second_amplitude: an.amplitudes()[k2],
        second_phase: an.phases()[k2],
        mean: window.iter().sum::<f64>() / m as f64,
    })
}

/// The loss of wave height along the tank, fitted across gauges: `ln(A / A_target) = c + s
/// x / lambda` by least squares over the gauges' first-harmonic ratios ([`decay_fit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecayFit {
    /// The fraction of the height lost per wavelength travelled, `1 - exp(s)`.
    pub per_wavelength: f64,
    /// The standard error of the slope `s` (per wavelength; about the standard error of
    /// [`DecayFit::per_wavelength`] for small losses).
    pub slope_std_error: f64,
    /// `exp(c)`: the height ratio the fit puts at the paddle (`x = 0`).
    pub at_paddle: f64,
}

/// The decay of the first-harmonic height along the tank from the gauges of `reports` (at
/// least 3 at distinct positions, every ratio finite and > 0): a straight line through
/// `ln(amp_ratio)` against `x_over_lambda`, so that the scatter of one gauge does not decide
/// the answer; the slope's standard error is `sqrt(SSR / ((n - 2) Sxx))` (ordinary least
/// squares).
///
/// # Errors
/// [`ConfigError::Invalid`] naming `reports` when there are fewer than 3 gauges, their
/// positions coincide, or a ratio is not finite and positive.
pub fn decay_fit(reports: &[HarmonicReport]) -> Result<DecayFit, ConfigError> {
    let bad = |reason: String| ConfigError::Invalid {
        field: "reports".into(),
        reason,
    };
    if reports.len() < 3 {
        return Err(bad(format!(
            "{} gauges; a fit needs at least 3",
            reports.len()
        )));
    }
    if let Some(r) = reports
        .iter()
        .find(|r| !(r.amp_ratio.is_finite() && r.amp_ratio > 0.0))
    {
        return Err(bad(format!(
            "height ratio {} at x / lambda = {}",
            r.amp_ratio, r.x_over_lambda
        )));
    }
    let n = reports.len() as f64;
    let x: Vec<f64> = reports.iter().map(|r| r.x_over_lambda).collect();
    let y: Vec<f64> = reports.iter().map(|r| r.amp_ratio.ln()).collect();
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|xi| (xi - mx) * (xi - mx)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return Err(bad("the gauges share one position".into()));
    }
    let slope = x
        .iter()
        .zip(&y)
        .map(|(xi, yi)| (xi - mx) * (yi - my))
        .sum::<f64>()
        / sxx;
    let c = my - slope * mx;
    let ssr: f64 = x
        .iter()
        .zip(&y)
        .map(|(xi, yi)| (yi - c - slope * xi).powi(2))
        .sum();
    Ok(DecayFit {
        per_wavelength: 1.0 - slope.exp(),
        slope_std_error: (ssr / ((n - 2.0) * sxx)).sqrt(),
        at_paddle: c.exp(),
    })
}

/// One gauge's regular-wave result against the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicReport {
    /// Gauge position (m from the paddle).
    pub x: f64,
    /// Gauge position in wavelengths.
    pub x_over_lambda: f64,
    /// The measured harmonics.
    pub harmonics: Harmonics,
    /// First-harmonic amplitude over the Airy target `H/2`.
    pub amp_ratio: f64,
    /// First-harmonic phase minus the Airy target phase `-k (x - x_target)`, wrapped (rad).
    pub phase_error: f64,
    /// Second-harmonic amplitude over the Stokes-2 bound amplitude of the target wave.
    pub second_ratio: f64,
}

/// The [`HarmonicReport`] of each record (`records[i]` measured at `xs[i]`, m), analysed over
/// the last `periods` whole periods, against the target wave of height `height` (m) with
/// `wave`'s period and wavenumber and phase 0 at `x_target` (m).
///
/// # Errors
/// As [`harmonic`]; [`ConfigError::Invalid`] naming `records` when the lengths differ.
pub fn regular_report(
    wave: &LinearWave,
    height: f64,
    x_target: f64,
    xs: &[f64],
    records: &[&[f64]],
    dt: f64,
    t0: f64,
    periods: f64,
) -> Result<Vec<HarmonicReport>, ConfigError> {
    if xs.len() != records.len() {
        return Err(ConfigError::Invalid {
            field: "records".into(),
            reason: format!("{} records for {} gauge positions", records.len(), xs.len()),
        });
    }
    let a = 0.5 * height;
    let a2 = a * second_harmonic_ratio(height, wave);
    xs.iter()
        .zip(records)
        .map(|(&x, r)| {
            let h = harmonic(r, dt, t0, wave.period(), periods)?;
            Ok(HarmonicReport {
                x,
                x_over_lambda: x / wave.wavelength(),
                harmonics: h,
                amp_ratio: h.amplitude / a,
                phase_error: wrap_phase(h.phase + wave.k() * (x - x_target)),
                second_ratio: h.second_amplitude / a2,
            })
        })
        .collect()
}

/// Incident and reflected first-harmonic waves separated from several gauges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    /// Incident amplitude (m).
    pub incident: f64,
    /// Reflected amplitude (m).
    pub reflected: f64,
    /// Reflection coefficient `reflected / incident`.
    pub coefficient: f64,
}

/// Least-squares separation of incident and reflected waves (Mansard & Funke 1980, Proc. 17th
/// ICCE; Goda & Suzuki 1976 for two gauges): the complex first-harmonic amplitudes
/// `Z_j = a_j e^{i phi_j}` at `x_j` are fitted by `I e^{-i k x_j} + R e^{i k x_j}`, the
/// incident wave `|I| cos(omega t - k x + ...)` travelling to `+x`.
///
/// # Errors
/// [`ConfigError::Invalid`] naming `gauges` when fewer than two are given or their spacing
/// cannot separate the waves (all spacings multiples of half a wavelength: the system is
/// singular; Goda & Suzuki recommend spacings between 0.05 and 0.45 wavelengths).
pub fn reflection_least_squares(
    k: f64,
    xs: &[f64],
    harmonics: &[Harmonics],
) -> Result<Reflection, ConfigError> {
    let n = xs.len().min(harmonics.len());
    if n < 2 {
        return Err(ConfigError::Invalid {
            field: "gauges".into(),
            reason: "reflection analysis needs at least two gauges".into(),
        });
    }
    let nn = n as f64;
    let (mut s2, mut za, mut zb) = (
        Complex::new(0.0, 0.0),
        Complex::new(0.0, 0.0),
        Complex::new(0.0, 0.0),
    );
    for (x, h) in xs.iter().zip(harmonics) {
        let z = Complex::from_polar(h.amplitude, h.phase);
        let e = Complex::from_polar(1.0, k * x); // e^{ikx} = b_j = conj(a_j)
        s2 += e * e;
        za += e * z; // conj(a_j) Z_j
        zb += e.conj() * z; // conj(b_j) Z_j
    }
    // N I + s2 R = za ; conj(s2) I + N R = zb
    let det = nn * nn - s2.norm_sqr();
    if det < 1e-6 * nn * nn {
        return Err(ConfigError::Invalid {
            field: "gauges".into(),
            reason: "gauge spacings are multiples of half a wavelength: incident and reflected \
                     waves cannot be separated"
                .into(),
        });
    }
    let inc = (za * nn - s2 * zb) / det;
    let refl = (zb * nn - s2.conj() * za) / det;
    Ok(Reflection {
        incident: inc.norm(),
        reflected: refl.norm(),
        coefficient: refl.norm() / inc.norm(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauge(x_over_lambda: f64, amp_ratio: f64) -> HarmonicReport {
        HarmonicReport {
            x: x_over_lambda,
            x_over_lambda,
            harmonics: Harmonics {
                amplitude: amp_ratio,
                phase: 0.0,
                second_amplitude: 0.0,
                second_phase: 0.0,
                mean: 0.0,
            },
            amp_ratio,
            phase_error: 0.0,
            second_ratio: 0.0,
        }
    }

    #[test]
    fn decay_fit_recovers_an_exponential_loss_and_its_scatter() {
        // 0.98 at the paddle, 10 % lost per wavelength, exactly: zero residual.
        let exact: Vec<_> = [0.5, 1.0, 1.25, 1.5, 1.75]
            .iter()
            .map(|&x| gauge(x, 0.98 * 0.9f64.powf(x)))
            .collect();
        let f = decay_fit(&exact).unwrap();
        assert!((f.per_wavelength - 0.1).abs() < 1e-14, "{f:?}");
        assert!((f.at_paddle - 0.98).abs() < 1e-14, "{f:?}");
        assert!(f.slope_std_error < 1e-14, "{f:?}");
        // Three gauges, the middle one off the line by e^0.03: the fitted slope is unchanged
        // (symmetric residuals), SSR = 0.03^2 (2/3)^2 + 2 (0.03/3)^2 = 6e-4, Sxx = 0.5.
        let y = |x: f64| (0.9f64.ln() * x).exp();
        let three = [
            gauge(0.5, y(0.5)),
            gauge(1.0, y(1.0) * 0.03f64.exp()),
            gauge(1.5, y(1.5)),
        ];
        let f = decay_fit(&three).unwrap();
        assert!((f.per_wavelength - 0.1).abs() < 1e-14, "{f:?}");
        assert!(
            (f.slope_std_error - (6e-4f64 / 0.5).sqrt()).abs() < 1e-14,
            "{f:?}"
        );
        assert!(decay_fit(&three[..2]).is_err());
        assert!(decay_fit(&[gauge(1.0, 0.9), gauge(1.0, 0.8), gauge(1.0, 0.7)]).is_err());
        assert!(decay_fit(&[gauge(0.5, 0.9), gauge(1.0, f64::NAN), gauge(1.5, 0.7)]).is_err());
    }

    fn h_of(z: Complex<f64>) -> Harmonics {
        Harmonics {
            amplitude: z.norm(),
            phase: z.arg(),
            second_amplitude: 0.0,
            second_phase: 0.0,
            mean: 0.0,
        }
    }

    #[test]
    fn separates_a_known_standing_pattern() {
        let k = 2.0;
        let (i, r) = (
            Complex::from_polar(0.05, 0.3),
            Complex::from_polar(0.01, -1.1),
        );
        let xs = [1.0, 1.3, 1.55, 2.0];
        let hs: Vec<_> = xs
            .iter()
            .map(|&x| {
                h_of(i * Complex::from_polar(1.0, -k * x) + r * Complex::from_polar(1.0, k * x))
            })
            .collect();
        let refl = reflection_least_squares(k, &xs, &hs).unwrap();
        assert!((refl.incident - 0.05).abs() < 1e-12);
        assert!((refl.reflected - 0.01).abs() < 1e-12);
        assert!((refl.coefficient - 0.2).abs() < 1e-10);
        // Half-wavelength spacing is singular.
        let pi = std::f64::consts::PI;
        let xs = [1.0, 1.0 + pi / k];
        assert!(reflection_least_squares(k, &xs, &hs[..2]).is_err());
    }

    #[test]
    fn harmonic_of_a_stokes_like_record() {
        let (dt, t_end, period) = (0.01, 10.0, 0.8);
        let w = std::f64::consts::TAU / period;
        let rec: Vec<f64> = (0..(t_end / dt) as usize)
            .map(|m| {
                let t = m as f64 * dt;
                0.02 * (w * t + 0.4).cos() + 0.003 * (2.0 * w * t - 0.2).cos() + 0.001
            })
            .collect();
        let h = harmonic(&rec, dt, 0.0, period, 4.0).unwrap();
        assert!((h.amplitude - 0.02).abs() < 1e-9);
        assert!((h.phase - 0.4).abs() < 1e-9);
        assert!((h.second_amplitude - 0.003).abs() < 1e-9);
        assert!((h.second_phase + 0.2).abs() < 1e-9);
        assert!((h.mean - 0.001).abs() < 1e-9);
    }
}
