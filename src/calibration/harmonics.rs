//! The measured spectrum after calibration against second-order theory: super-harmonics
//! (sum frequencies, around `2 fp`) and sub-harmonics (difference frequencies, below the
//! linear band).
//!
//! Source: Nunziata (2025), sections 3.3 and 5.2.3 (second-order components should emerge in the
//! measured spectrum without being in the paddle signal); theory: the bound waves of
//! [`crate::wave::bound`] (Sharma & Dean 1981 in Forristall's 2000 form) for the *measured* linear
//! components of the band at the control point.
//!
//! Each bound component `(f_m +- f_n)` is added as a phasor `a exp(i phi)` to the FFT bin
//! nearest to its frequency, the linear components to their own bins; the theory amplitude
//! of a bin is the modulus of the sum. For a record whose linear components lie on the bins
//! (a window of whole periods of every component) this is the exact second-order spectrum.
//! Energies are variances `sum a^2 / 2` (m^2) over a region's bins.

use std::fmt::Write as _;

use rustfft::num_complex::Complex;

use crate::ConfigError;
use crate::spectral::{Analysis, Window, analyse};
use crate::wave::PaddleConfig;
use crate::wave::bound::{BoundTerms, bound_components};
use crate::wave::synthesis::{Band, LinearSea};

/// Which part of the spectrum a bin belongs to, for a linear band `[f_lo, f_hi]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// `0 < f < f_lo`: difference-frequency (sub-harmonic) content.
    Sub,
    /// `f_lo <= f <= f_hi`: the calibrated linear band.
    Linear,
    /// `f_hi < f <= 2 f_hi`: sum-frequency (super-harmonic) content.
    Super,
    /// `f > 2 f_hi` (third and higher orders), or the mean (`f = 0`).
    Other,
}

impl Region {
    /// The region of frequency `f` (Hz).
    pub fn of(f: f64, band: Band) -> Self {
        if f <= 0.0 {
            Region::Other
        } else if f < band.f_lo {
            Region::Sub
        } else if f <= band.f_hi {
            Region::Linear
        } else if f <= 2.0 * band.f_hi {
            Region::Super
        } else {
            Region::Other
        }
    }

    fn name(self) -> &'static str {
        match self {
            Region::Sub => "sub",
            Region::Linear => "linear",
            Region::Super => "super",
            Region::Other => "other",
        }
    }
}

/// One FFT bin of the comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumBin {
    /// Frequency (Hz).
    pub frequency: f64,
    /// Region of the bin.
    pub region: Region,
    /// Measured amplitude (m).
    pub measured: f64,
    /// Second-order theory amplitude (m): linear band plus bound waves.
    pub theory: f64,
    /// Measured phase (rad, the convention of [`crate::spectral::analyse`]).
    pub measured_phase: f64,
    /// Theory phase (rad).
    pub theory_phase: f64,
}

/// Measured and theoretical variance (m^2) of one region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionEnergy {
    /// Measured `sum a^2 / 2` (m^2).
    pub measured: f64,
    /// Second-order theory `sum a^2 / 2` (m^2).
    pub theory: f64,
    /// `sum Re(M conj(T)) / 2` (m^2) over the region's bins, `M` and `T` the measured and the
    /// theoretical phasors: the measured energy in phase with the theory. Noise that is not
    /// correlated with the theory adds to [`RegionEnergy::measured`] but averages out here.
    pub in_phase: f64,
}

impl RegionEnergy {
    /// `measured / theory` (-); infinite or NaN when the theory is zero.
    pub fn ratio(&self) -> f64 {
        self.measured / self.theory
    }

    /// The least-squares amplitude ratio of the measured spectrum to the theory over the
    /// region, `in_phase / theory` (-): the factor `beta` minimising
    /// `sum |M - beta T|^2` (1 when the measurement is the theory plus uncorrelated noise).
    pub fn in_phase_ratio(&self) -> f64 {
        self.in_phase / self.theory
    }
}

/// The measured spectrum of a control-point record against second-order theory.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderComparison {
    /// The linear band.
    pub band: Band,
    /// Every one-sided bin from `f = df` up to the Nyquist frequency.
    pub bins: Vec<SpectrumBin>,
    /// Sub-harmonic region.
    pub sub: RegionEnergy,
    /// Linear band (theory = measured by construction).
    pub linear: RegionEnergy,
    /// Super-harmonic region.
    pub super_harmonic: RegionEnergy,
}

impl SecondOrderComparison {
    /// CSV text: header `frequency [Hz],region,measured [m],theory [m]`, one line per bin.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("frequency [Hz],region,measured [m],theory [m]\n");
        for b in &self.bins {
            // Writing to a String cannot fail.
            let _ = writeln!(
                s,
                "{:?},{},{:?},{:?}",
                b.frequency,
                b.region.name(),
                b.measured,
                b.theory
            );
        }
        s
    }
}

/// [`second_order_comparison`] of `eta` with a straight line (a drift of the mean level)
/// fitted and removed jointly with the waves; also returns the line's slope (m/s).
///
/// Removing a record's own least-squares line first would also remove the part of its waves
/// that correlates with a line: most of all the lowest difference-frequency bins (a component
/// of one period per window correlates strongly with a ramp), which the comparison would then
/// count as missing. Here the record is modelled, in the least-squares sense over the
/// window, as its linear components (free, one per bin of the band), the theory's
/// sub-harmonic and super-harmonic waves scaled by one factor each, and a line. The
/// slope is solved for together with the two factors over every bin outside the linear band
/// (the linear components take their bins whole), and the bound waves are recomputed from the
/// linear components of the record less the line until the slope settles. The comparison is
/// then [`second_order_comparison`] of the record less that line, so its in-phase ratios are
/// the joint least-squares factors (Frisch & Waugh 1933, Econometrica 1, 387; Lovell 1963,
/// J. Am. Stat. Assoc. 58, 993) and a linear drift of any size leaves them unchanged.
///
/// # Errors
/// As [`second_order_comparison`].
///
/// ```
/// use sphwave::calibration::second_order_comparison_detrended;
/// use sphwave::wave::bound::{second_order_record, BoundTerms};
/// use sphwave::wave::synthesis::{uniform_times, Band, LinearSea};
/// use sphwave::wave::{Component, PaddleConfig, PaddleKind};
/// let paddle = PaddleConfig::new(PaddleKind::Piston, 0.5, 0.0, 2.0).unwrap();
/// // Two components 0.05 Hz apart: their difference wave has one period in the 20 s record.
/// let comps = vec![Component::new(0.70, 0.02, 0.3).unwrap(), Component::new(0.75, 0.03, -1.0).unwrap()];
/// let sea = LinearSea::new(comps, 2.0, 0.5, paddle.g()).unwrap();
/// let times = uniform_times(400, 0.05, 0.0);
/// // The second-order record on a mean level rising by 1 mm/s.
/// let eta: Vec<f64> = second_order_record(&sea, BoundTerms::Both, 2.0, &times)
///     .iter().zip(&times).map(|(e, t)| e + 1e-3 * t).collect();
/// let band = Band::new(0.6, 0.9).unwrap();
/// let (c, slope) = second_order_comparison_detrended(&eta, 0.05, 0.0, band, &paddle).unwrap();
/// assert!((slope - 1e-3).abs() < 1e-9);
/// assert!((c.sub.in_phase_ratio() - 1.0).abs() < 1e-6);
/// assert!((c.super_harmonic.in_phase_ratio() - 1.0).abs() < 1e-6);
/// ```
pub fn second_order_comparison_detrended(
    eta: &[f64],
    dt: f64,
    t0: f64,
    band: Band,
    paddle: &PaddleConfig,
) -> Result<(SecondOrderComparison, f64), ConfigError> {
    let raw = analyse(eta, dt, t0, Window::Rectangular)?;
    let tm = 0.5 * (eta.len() as f64 - 1.0) * dt;
    let ramp: Vec<f64> = (0..eta.len()).map(|j| j as f64 * dt - tm).collect();
    let r = analyse(&ramp, dt, t0, Window::Rectangular)?;
    let phasor = |a: &Analysis, n: usize| Complex::from_polar(a.amplitudes()[n], a.phases()[n]);
    let less_line =
        |slope: f64| -> Vec<f64> { eta.iter().zip(&ramp).map(|(e, t)| e - slope * t).collect() };
    let mut slope = 0.0;
    for _ in 0..MAX_TREND_ITERATIONS {
        let c = second_order_comparison(&less_line(slope), dt, t0, band, paddle)?;
        // Normal equations of the fit over the bins outside the band, unknowns
        // (beta_sub, beta_super, slope).
        let mut gram = [[0.0; 3]; 3];
        let mut rhs = [0.0; 3];
        for (n, bin) in c.bins.iter().enumerate().map(|(k, b)| (k + 1, b)) {
            let b = Complex::from_polar(bin.theory, bin.theory_phase);
            let zero = Complex::new(0.0, 0.0);
            let u = match bin.region {
                Region::Linear => continue,
                Region::Sub => [b, zero, phasor(&r, n)],
                Region::Super => [zero, b, phasor(&r, n)],
                Region::Other => [zero, zero, phasor(&r, n)],
            };
            let m = phasor(&raw, n);
            for i in 0..3 {
                rhs[i] += (m * u[i].conj()).re;
                for j in 0..3 {
                    gram[i][j] += (u[i] * u[j].conj()).re;
                }
            }
        }
        let next = solve3(gram, rhs).map_or(slope, |x| x[2]);
        let settled = (next - slope).abs() <= 1e-12 * next.abs().max(f64::MIN_POSITIVE);
        slope = next;
        if settled {
            break;
        }
    }
    let c = second_order_comparison(&less_line(slope), dt, t0, band, paddle)?;
    Ok((c, slope))
}

/// Iterations of the slope in [`second_order_comparison_detrended`] (each a comparison; the
/// bound waves depend on the slope only through the line's leak into the linear bins, so
/// the slope settles to round-off in a few).
const MAX_TREND_ITERATIONS: usize = 8;

/// The solution of the symmetric positive semi-definite 3 x 3 system `a x = b` (Cramer's
/// rule). An unknown whose row is empty (a region without theory) gets 0; `None` when the
/// rest is singular to round-off (relative to the product of the diagonal, which bounds the
/// determinant of such a matrix).
fn solve3(mut a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    for (i, row) in a.iter_mut().enumerate() {
        if row[i] == 0.0 {
            row[i] = 1.0;
        }
    }
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let diagonal = a[0][0] * a[1][1] * a[2][2];
    if !d.is_finite() || d <= 1e-12 * diagonal {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for (i, row) in m.iter_mut().enumerate() {
            row[k] = b[i];
        }
        *xk = det(m) / d;
    }
    Some(x)
}

/// Compares the spectrum of `eta` (samples at `t0 + m dt`, rectangular window) with
/// second-order theory for its own linear components in `band`, at the control point of
/// `paddle` (depth and gravity from it).
///
/// # Errors
/// [`ConfigError`] naming `dt`, `t0`, `eta` or `band` (no bin in the band).
///
/// ```
/// use sphwave::calibration::second_order_comparison;
/// use sphwave::wave::bound::{second_order_record, BoundTerms};
/// use sphwave::wave::synthesis::{uniform_times, Band, LinearSea};
/// use sphwave::wave::{Component, PaddleConfig, PaddleKind};
/// let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 4.0).unwrap();
/// // Two on-bin components of a 20 s record and their bound waves.
/// let comps = vec![Component::new(0.7, 0.02, 0.3).unwrap(), Component::new(0.8, 0.03, -1.0).unwrap()];
/// let sea = LinearSea::new(comps, 4.0, 1.0, paddle.g()).unwrap();
/// let times = uniform_times(400, 0.05, 0.0);
/// let eta = second_order_record(&sea, BoundTerms::Both, 4.0, &times);
/// let band = Band::new(0.6, 0.9).unwrap();
/// let c = second_order_comparison(&eta, 0.05, 0.0, band, &paddle).unwrap();
/// assert!((c.super_harmonic.ratio() - 1.0).abs() < 1e-9);
/// assert!((c.sub.ratio() - 1.0).abs() < 1e-9);
/// // In phase with the theory, bin by bin.
/// assert!((c.super_harmonic.in_phase_ratio() - 1.0).abs() < 1e-9);
/// assert!((c.sub.in_phase_ratio() - 1.0).abs() < 1e-9);
/// ```
pub fn second_order_comparison(
    eta: &[f64],
    dt: f64,
    t0: f64,
    band: Band,
    paddle: &PaddleConfig,
) -> Result<SecondOrderComparison, ConfigError> {
    let analysis = analyse(eta, dt, t0, Window::Rectangular)?;
    let linear = analysis.band(band);
    if linear.is_empty() {
        return Err(ConfigError::Invalid {
            field: "band".into(),
            reason: format!(
                "no FFT bin of the record (df = {} Hz) lies in [{}, {}] Hz",
                analysis.df(),
                band.f_lo,
                band.f_hi
            ),
        });
    }
    let sea = LinearSea::new(
        linear.clone(),
        paddle.x_target(),
        paddle.depth(),
        paddle.g(),
    )?;
    let mut theory = vec![Complex::new(0.0, 0.0); analysis.len()];
    let mut add = |f: f64, a: f64, phi: f64| {
        if let Some(n) = analysis.bin_of(f) {
            theory[n] += Complex::from_polar(a, phi);
        }
    };
    for c in &linear {
        add(c.frequency, c.amplitude, c.phase);
    }
    for b in bound_components(&sea, BoundTerms::Both) {
        add(
            b.component.frequency,
            b.component.amplitude,
            b.component.phase,
        );
    }
    let mut out = SecondOrderComparison {
        band,
        bins: Vec::with_capacity(analysis.len()),
        sub: RegionEnergy {
            measured: 0.0,
            theory: 0.0,
            in_phase: 0.0,
        },
        linear: RegionEnergy {
            measured: 0.0,
            theory: 0.0,
            in_phase: 0.0,
        },
        super_harmonic: RegionEnergy {
            measured: 0.0,
            theory: 0.0,
            in_phase: 0.0,
        },
    };
    let phases = analysis.phases();
    for (n, (th, &measured)) in theory.iter().zip(analysis.amplitudes()).enumerate().skip(1) {
        let f = analysis.frequency(n);
        let region = Region::of(f, band);
        let bin = SpectrumBin {
            frequency: f,
            region,
            measured,
            theory: th.norm(),
            measured_phase: phases[n],
            theory_phase: th.arg(),
        };
        let e = match region {
            Region::Sub => Some(&mut out.sub),
            Region::Linear => Some(&mut out.linear),
            Region::Super => Some(&mut out.super_harmonic),
            Region::Other => None,
        };
        if let Some(e) = e {
            e.measured += 0.5 * bin.measured * bin.measured;
            e.theory += 0.5 * bin.theory * bin.theory;
            e.in_phase += 0.5 * (Complex::from_polar(measured, phases[n]) * th.conj()).re;
        }
        out.bins.push(bin);
    }
    Ok(out)
}
