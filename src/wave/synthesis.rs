//! Linear synthesis of irregular and focused seas from a spectrum.
//!
//! Sources: the random-phase method as written by Nunziata (2025), eqs. 3.7-3.8:
//! `a_i = sqrt(2 S(f_i) df_i)`, random phases uniform in `[0, 2 pi)`; NewWave focused group
//! (Tromans, Anaturk & Hagemeijer 1991, "A new model for the kinematics of large ocean waves",
//! ISOPE): `a_i = A S(f_i) df_i / sum_j S(f_j) df_j`, phases such that every crest meets at
//! `(x_f, t_f)`.
//!
//! Phase convention (see [`crate::wave`]): a [`Component`] at a point is
//! `a cos(2 pi f t + phi)`; a [`LinearSea`] holds its components' phases at a reference abscissa
//! `x_ref` and propagates each with its own wavenumber: `phi(x) = phi(x_ref) - k (x - x_ref)`.
//!
//! **Random phases**: `rand_pcg::Pcg64` (PCG XSL RR 128/64, O'Neill 2014) seeded with
//! `Pcg64::seed_from_u64(seed)`; each phase is `2 pi (u >> 11) 2^-53` from one `next_u64()`
//! draw `u`, in component order. Both the generator and this mapping are fixed integer
//! arithmetic, so the phases are bitwise identical on every platform; the elevation records
//! built from them are bitwise identical for the same seed on the same platform (they go
//! through the platform's `cos`).

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::ConfigError;
use crate::error::require_positive;
use crate::wave::dispersion::wavenumber;
use crate::wave::require_finite;
use crate::wave::spectrum::Spectrum;

/// One harmonic component at a point: `eta(t) = amplitude cos(2 pi frequency t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// Frequency `f` (Hz).
    pub frequency: f64,
    /// Amplitude `a` (m, or the unit of the signal), `>= 0`.
    pub amplitude: f64,
    /// Phase `phi` (rad).
    pub phase: f64,
}

impl Component {
    /// A component, validated: `frequency` finite and > 0, `amplitude` finite and >= 0,
    /// `phase` finite.
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming the offending field.
    pub fn new(frequency: f64, amplitude: f64, phase: f64) -> Result<Self, ConfigError> {
        require_positive("frequency", frequency)?;
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(ConfigError::out_of_range(
                "amplitude",
                amplitude,
                "finite and >= 0",
            ));
        }
        require_finite("phase", phase)?;
        Ok(Self {
            frequency,
            amplitude,
            phase,
        })
    }

    /// Angular frequency `omega = 2 pi f` (rad/s).
    pub fn omega(&self) -> f64 {
        TAU * self.frequency
    }

    /// Value `a cos(omega t + phi)` at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        self.amplitude * (self.omega() * t + self.phase).cos()
    }

    /// The same wave seen at `x_to` instead of `x_from` (m), for a component of wavenumber `k`
    /// (1/m) travelling towards `+x`: phase `phi + k (x_from - x_to)`.
    ///
    /// ```
    /// use sphwave::wave::Component;
    /// let c = Component::new(1.0, 0.1, 0.0).unwrap();
    /// // One wavelength upstream the phase is advanced by 2 pi.
    /// let k = 4.0;
    /// let up = c.propagated(k, 0.0, -std::f64::consts::TAU / k);
    /// assert!((up.phase - std::f64::consts::TAU).abs() < 1e-12);
    /// ```
    pub fn propagated(&self, k: f64, x_from: f64, x_to: f64) -> Self {
        Self {
            phase: self.phase + k * (x_from - x_to),
            ..*self
        }
    }
}

/// The elevation record `sum_i a_i cos(omega_i t + phi_i)` at the given times (s).
pub fn elevation_record(components: &[Component], times: &[f64]) -> Vec<f64> {
    times
        .iter()
        .map(|&t| components.iter().map(|c| c.value(t)).sum())
        .collect()
}

/// `n` uniformly spaced times `t0 + j dt` (s).
pub fn uniform_times(n: usize, dt: f64, t0: f64) -> Vec<f64> {
    (0..n).map(|j| t0 + j as f64 * dt).collect()
}

/// A frequency band `[f_lo, f_hi]` (Hz), `0 <= f_lo < f_hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lower edge (Hz).
    pub f_lo: f64,
    /// Upper edge (Hz).
    pub f_hi: f64,
}

impl Band {
    /// A validated band.
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming `f_lo` (finite, >= 0) or `f_hi` (finite, > `f_lo`:
    /// an empty band is an error).
    ///
    /// ```
    /// use sphwave::wave::synthesis::Band;
    /// assert!(Band::new(0.6, 0.9).is_ok());
    /// assert!(Band::new(0.9, 0.9).is_err());
    /// ```
    pub fn new(f_lo: f64, f_hi: f64) -> Result<Self, ConfigError> {
        if !(f_lo.is_finite() && f_lo >= 0.0) {
            return Err(ConfigError::out_of_range("f_lo", f_lo, "finite and >= 0"));
        }
        if !(f_hi.is_finite() && f_hi > f_lo) {
            return Err(ConfigError::out_of_range(
                "f_hi",
                f_hi,
                format!("finite and > f_lo = {f_lo} (the band must not be empty)"),
            ));
        }
        Ok(Self { f_lo, f_hi })
    }

    /// Width `f_hi - f_lo` (Hz).
    pub fn width(&self) -> f64 {
        self.f_hi - self.f_lo
    }

    /// Whether `f` lies in the closed band.
    pub fn contains(&self, f: f64) -> bool {
        f >= self.f_lo && f <= self.f_hi
    }
}

/// How the band is cut into `N` frequency bins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spacing {
    /// `N` bins of equal width `df = (f_hi - f_lo) / N`, component at each bin's midpoint.
    /// The record repeats after `1 / df` seconds.
    Equal,
    /// Stretched: bins of equal spectral energy (`m0` of the band over `N`), so that bins are
    /// narrow near the peak and wide in the tails; component at each bin's midpoint, `df_i` its
    /// width. The frequencies are incommensurate, so the record does not repeat.
    Stretched,
    /// Every FFT bin `j / duration` (Hz) inside the band, `df = 1 / duration`: the record is
    /// exactly periodic over `duration` (s) and analysed back without leakage by a
    /// rectangular window of that length. The `n` argument is ignored.
    FftBins {
        /// Record length (s) whose bins are used.
        duration: f64,
    },
}

/// The bins `(f_i, df_i)` (Hz) of a band for a spacing; `spectrum` is used only by
/// [`Spacing::Stretched`].
///
/// # Errors
/// [`ConfigError::OutOfRange`] naming `n` when it is 0, or `duration` (finite and > 0);
/// [`ConfigError::Invalid`] naming `band` when no bin falls in it.
pub fn frequency_bins(
    spectrum: &Spectrum,
    band: Band,
    n: usize,
    spacing: Spacing,
) -> Result<Vec<(f64, f64)>, ConfigError> {
    match spacing {
        Spacing::Equal => {
            if n == 0 {
                return Err(ConfigError::out_of_range("n", 0.0, ">= 1"));
            }
            let df = band.width() / n as f64;
            Ok((0..n)
                .map(|i| (band.f_lo + (i as f64 + 0.5) * df, df))
                .collect())
        }
        Spacing::Stretched => {
            if n == 0 {
                return Err(ConfigError::out_of_range("n", 0.0, ">= 1"));
            }
            stretched_bins(spectrum, band, n)
        }
        Spacing::FftBins { duration } => {
            require_positive("duration", duration)?;
            let df = 1.0 / duration;
            // A relative slack of 1e-9 keeps edges that are bins up to rounding.
            let j0 = (band.f_lo / df * (1.0 - 1e-9)).ceil().max(1.0) as u64;
            let j1 = (band.f_hi / df * (1.0 + 1e-9)).floor() as u64;
            const MAX_BINS: u64 = 10_000_000;
            if j1 >= j0 && j1 - j0 >= MAX_BINS {
                return Err(ConfigError::out_of_range(
                    "duration",
                    duration,
                    format!("small enough for at most {MAX_BINS} bins in the band"),
                ));
            }
            let bins: Vec<_> = (j0..=j1).map(|j| (j as f64 * df, df)).collect();
            if bins.is_empty() {
                return Err(ConfigError::Invalid {
                    field: "band".into(),
                    reason: format!(
                        "no FFT bin of a {duration} s record lies in [{}, {}] Hz",
                        band.f_lo, band.f_hi
                    ),
                });
            }
            Ok(bins)
        }
    }
}

fn stretched_bins(
    spectrum: &Spectrum,
    band: Band,
    n: usize,
) -> Result<Vec<(f64, f64)>, ConfigError> {
    // Cumulative energy on a fine uniform grid (trapezoid), inverted by linear interpolation.
    const M: usize = 20_000;
    let h = band.width() / M as f64;
    let mut cum = Vec::with_capacity(M + 1);
    cum.push(0.0);
    let mut prev = spectrum.density(band.f_lo);
    for j in 1..=M {
        let s = spectrum.density(band.f_lo + j as f64 * h);
        let last = cum[j - 1];
        cum.push(last + 0.5 * h * (prev + s));
        prev = s;
    }
    let total = cum[M];
    if total.is_nan() || total <= 0.0 {
        return Err(ConfigError::Invalid {
            field: "band".into(),
            reason: "the spectrum has no energy in the band".into(),
        });
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(band.f_lo);
    let mut j = 0;
    for i in 1..n {
        let target = total * i as f64 / n as f64;
        while j < M && cum[j + 1] < target {
            j += 1;
        }
        let (c0, c1) = (cum[j], cum[(j + 1).min(M)]);
        let frac = if c1 > c0 {
            (target - c0) / (c1 - c0)
        } else {
            0.0
        };
        edges.push(band.f_lo + (j as f64 + frac) * h);
    }
    edges.push(band.f_hi);
    Ok(edges
        .windows(2)
        .map(|w| (0.5 * (w[0] + w[1]), w[1] - w[0]))
        .collect())
}

/// The phases `2 pi (u >> 11) 2^-53`, `u = Pcg64::seed_from_u64(seed).next_u64()`, in `[0, 2 pi)`.
pub fn random_phases(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| TAU * ((rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)))
        .collect()
}

/// The constants of one linear component's orbital velocity and mass-transport drift (Dean &
/// Dalrymple 1991, sections 4.4 and 7.7), which depend only on the component and the depth:
/// computed once per sea rather than at every particle of a relaxation zone at every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeaMode {
    /// Wavenumber `k` (1/m).
    pub k: f64,
    /// Angular frequency `omega` (rad/s).
    pub omega: f64,
    /// Phase at `x_ref` (rad).
    pub phase: f64,
    /// Velocity amplitude `a omega` (m/s).
    pub a_omega: f64,
    /// `-2k` (1/m).
    pub minus_2k: f64,
    /// `2k` (1/m).
    pub two_k: f64,
    /// `-4k` (1/m).
    pub minus_4k: f64,
    /// `1 - e^{-2kh}` (-).
    pub d: f64,
    /// `(1 - e^{-2kh})^2` (-).
    pub d2: f64,
    /// `a^2 omega k` (m/s).
    pub drift: f64,
}

impl SeaMode {
    fn new(c: &Component, k: f64, depth: f64) -> Self {
        let omega = c.omega();
        let d = -(-2.0 * k * depth).exp_m1();
        Self {
            k,
            omega,
            phase: c.phase,
            a_omega: c.amplitude * omega,
            minus_2k: -2.0 * k,
            two_k: 2.0 * k,
            minus_4k: -4.0 * k,
            d,
            d2: d * d,
            drift: c.amplitude * c.amplitude * omega * k,
        }
    }
}

/// A sea of linear components, their phases held at the reference abscissa `x_ref` (m), each
/// with its own wavenumber from the dispersion relation in depth `depth` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSea {
    components: Vec<Component>,
    wavenumbers: Vec<f64>,
    x_ref: f64,
    depth: f64,
    g: f64,
    /// Per-component constants of the velocity field and the drift (functions of the
    /// fields above), computed once for [`crate::wave::WaveKinematics`].
    modes: Vec<SeaMode>,
}

impl LinearSea {
    /// A sea from components given at `x_ref` (m), in depth `depth` (m) under gravity `g`.
    ///
    /// # Errors
    /// [`ConfigError`] naming `x_ref`, `depth`, `g` or a component's field.
    pub fn new(
        components: Vec<Component>,
        x_ref: f64,
        depth: f64,
        g: f64,
    ) -> Result<Self, ConfigError> {
        require_finite("x_ref", x_ref)?;
        require_positive("depth", depth)?;
        require_positive("g", g)?;
        let mut wavenumbers = Vec::with_capacity(components.len());
        for c in &components {
            Component::new(c.frequency, c.amplitude, c.phase)?;
            wavenumbers.push(wavenumber(c.omega(), depth, g)?);
        }
        let modes = components
            .iter()
            .zip(&wavenumbers)
            .map(|(c, &k)| SeaMode::new(c, k, depth))
            .collect();
        Ok(Self {
            components,
            wavenumbers,
            x_ref,
            depth,
            g,
            modes,
        })
    }

    /// The per-component constants of the velocity field.
    pub(crate) fn modes(&self) -> &[SeaMode] {
        &self.modes
    }

    /// The components, phases at [`LinearSea::x_ref`].
    pub fn components(&self) -> &[Component] {
        &self.components
    }
    /// Each component's wavenumber (1/m).
    pub fn wavenumbers(&self) -> &[f64] {
        &self.wavenumbers
    }
    /// Reference abscissa of the phases (m).
    pub fn x_ref(&self) -> f64 {
        self.x_ref
    }
    /// Still water depth (m).
    pub fn depth(&self) -> f64 {
        self.depth
    }
    /// Gravity (m/s^2).
    pub fn g(&self) -> f64 {
        self.g
    }

    /// The components as seen at `x` (m): phase `phi - k (x - x_ref)`.
    pub fn components_at(&self, x: f64) -> Vec<Component> {
        self.components
            .iter()
            .zip(&self.wavenumbers)
            .map(|(c, &k)| c.propagated(k, self.x_ref, x))
            .collect()
    }

    /// Linear elevation `eta(x, t)` (m).
    pub fn elevation(&self, x: f64, t: f64) -> f64 {
        self.components
            .iter()
            .zip(&self.wavenumbers)
            .map(|(c, &k)| c.amplitude * (c.omega() * t + c.phase - k * (x - self.x_ref)).cos())
            .sum()
    }

    /// Linear elevation record at `x` (m) for the given times (s): the target record at a
    /// gauge.
    pub fn record(&self, x: f64, times: &[f64]) -> Vec<f64> {
        elevation_record(&self.components_at(x), times)
    }
}

/// A random-phase sea: bins from [`frequency_bins`], `a_i = sqrt(2 S(f_i) df_i)`, phases
/// [`random_phases`]`(n, seed)` at `x_ref` (m).
///
/// # Errors
/// [`ConfigError`] naming the offending parameter.
///
/// ```
/// use sphwave::wave::synthesis::{random_sea, Band};
/// use sphwave::wave::{JonswapNormalisation, Spacing, Spectrum, G};
/// let s = Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap();
/// let band = Band::new(0.375, 3.0).unwrap();
/// let a = random_sea(&s, band, 64, Spacing::Equal, 7, 0.0, 1.0, G).unwrap();
/// let b = random_sea(&s, band, 64, Spacing::Equal, 7, 0.0, 1.0, G).unwrap();
/// assert_eq!(a, b);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn random_sea(
    spectrum: &Spectrum,
    band: Band,
    n: usize,
    spacing: Spacing,
    seed: u64,
    x_ref: f64,
    depth: f64,
    g: f64,
) -> Result<LinearSea, ConfigError> {
    let bins = frequency_bins(spectrum, band, n, spacing)?;
    let phases = random_phases(bins.len(), seed);
    let comps = bins
        .iter()
        .zip(phases)
        .map(|(&(f, df), phase)| Component {
            frequency: f,
            amplitude: (2.0 * spectrum.density(f) * df).sqrt(),
            phase,
        })
        .collect();
    LinearSea::new(comps, x_ref, depth, g)
}

/// A focused (NewWave) group of linear crest amplitude `crest` (m) at `(x_focus, t_focus)`
/// (m, s): `a_i = A S(f_i) df_i / sum_j S(f_j) df_j`, phase at `x_focus` equal to
/// `-omega_i t_focus`, so that `eta(x_focus, t_focus) = sum a_i = A`. The returned sea has
/// `x_ref = x_focus`.
///
/// # Errors
/// [`ConfigError`] naming the offending parameter (`crest` finite and > 0, `t_focus` and
/// `x_focus` finite).
#[allow(clippy::too_many_arguments)]
pub fn focused_group(
    spectrum: &Spectrum,
    band: Band,
    n: usize,
    spacing: Spacing,
    crest: f64,
    x_focus: f64,
    t_focus: f64,
    depth: f64,
    g: f64,
) -> Result<LinearSea, ConfigError> {
    require_positive("crest", crest)?;
    require_finite("t_focus", t_focus)?;
    require_finite("x_focus", x_focus)?;
    let bins = frequency_bins(spectrum, band, n, spacing)?;
    let total: f64 = bins.iter().map(|&(f, df)| spectrum.density(f) * df).sum();
    if total.is_nan() || total <= 0.0 {
        return Err(ConfigError::Invalid {
            field: "band".into(),
            reason: "the spectrum has no energy in the band".into(),
        });
    }
    let comps = bins
        .iter()
        .map(|&(f, df)| Component {
            frequency: f,
            amplitude: crest * spectrum.density(f) * df / total,
            phase: -TAU * f * t_focus,
        })
        .collect();
    LinearSea::new(comps, x_focus, depth, g)
}
