//! Active wave absorption at the tank's piston ([`crate::solver::Awas`]): its settings and the
//! target elevation at the gauge in front of the paddle.

use super::config::{Drive, WaveTank};
use crate::error::{ConfigError, require_positive};
use crate::probe::SurfaceGauge;
use crate::solver::Awas;
use crate::wave::bound::{BoundTerms, bound_components, bound_components_at};
use crate::wave::dispersion::LinearWave;
use crate::wave::motion_file::MotionSeries;
use crate::wave::paddle::PaddleConfig;
use crate::wave::synthesis::{Component, LinearSea, elevation_record};

/// Samples of the target elevation per period of its highest component.
const TARGET_SAMPLES_PER_PERIOD: f64 = 40.0;

/// How the absorption gain `G` is chosen ([`crate::wave::absorption`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AwasGain {
    /// The exact far-field piston gain `omega / (H/S)(kh)` at the design frequency (the peak
    /// frequency of a sea): no reflection at that frequency in linear theory.
    Design,
    /// The long-wave gain `sqrt(g / h)` of DualSPHysics: exact for `kh -> 0`, too strong by
    /// `1 / 0.82` at `kh = 2` (about 10 % reflection there).
    LongWave,
}

/// The settings of active absorption in a tank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AwasSettings {
    gain: AwasGain,
    gauge_offset_dp: f64,
    drift_periods: f64,
    mean_periods: f64,
    start: Option<f64>,
}

impl Default for AwasSettings {
    fn default() -> Self {
        Self::new()
    }
}

impl AwasSettings {
    /// The defaults: the design gain, the gauge 5 particle spacings ahead of the paddle (as
    /// DualSPHysics), the deficit's mean over 2 design periods removed, the correction
    /// leaking back to rest over 10 design periods (0.016 rad at the design frequency),
    /// starting at the end of the start ramp.
    pub fn new() -> Self {
        Self {
            gain: AwasGain::Design,
            gauge_offset_dp: 5.0,
            drift_periods: 10.0,
            mean_periods: 2.0,
            start: None,
        }
    }

    /// The deficit's moving average over `n` design periods (finite, >= 0; 0: none) is taken
    /// out of it ([`crate::solver::Awas::with_mean_window`]).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.awas.mean_periods`.
    pub fn with_mean_periods(mut self, n: f64) -> Result<Self, ConfigError> {
        if !(n.is_finite() && n >= 0.0) {
            return Err(ConfigError::out_of_range(
                "tank.awas.mean_periods",
                n,
                "finite and >= 0 (0: no mean removal)",
            ));
        }
        self.mean_periods = n;
        Ok(self)
    }

    /// The gain.
    pub fn with_gain(mut self, gain: AwasGain) -> Self {
        self.gain = gain;
        self
    }

    /// The gauge `n` particle spacings ahead of the paddle face (at least 4: a kernel-sum
    /// gauge closer than a support radius to the paddle reads low).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.awas.gauge_offset_dp`.
    pub fn with_gauge_offset_dp(mut self, n: f64) -> Result<Self, ConfigError> {
        if !(n.is_finite() && (4.0..=100.0).contains(&n)) {
            return Err(ConfigError::out_of_range(
                "tank.awas.gauge_offset_dp",
                n,
                "in [4, 100]",
            ));
        }
        self.gauge_offset_dp = n;
        Ok(self)
    }

    /// The drift-control time constant in design periods (> 0; infinity: off).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.awas.drift_periods`.
    pub fn with_drift_periods(mut self, n: f64) -> Result<Self, ConfigError> {
        if n.is_nan() || n <= 0.0 {
            return Err(ConfigError::out_of_range(
                "tank.awas.drift_periods",
                n,
                "> 0 (infinity: no drift control)",
            ));
        }
        self.drift_periods = n;
        Ok(self)
    }

    /// When the correction starts (s, finite and >= 0; `None`: at the end of the start ramp).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.awas.start`.
    pub fn with_start(mut self, start: Option<f64>) -> Result<Self, ConfigError> {
        if let Some(t) = start
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(ConfigError::out_of_range(
                "tank.awas.start",
                t,
                "finite and >= 0",
            ));
        }
        self.start = start;
        Ok(self)
    }

    /// The gain choice.
    pub fn gain(&self) -> AwasGain {
        self.gain
    }
}

/// What [`resolve`] needs of the built tank.
pub(super) struct AwasFrame<'a> {
    pub paddle: &'a PaddleConfig,
    pub wave: &'a LinearWave,
    pub dp: f64,
    pub freeboard: f64,
    pub threshold: f64,
    pub duration: f64,
    pub width: f64,
}

/// The solver's absorption for `tank` (motion 0, the paddle face at `x = 0`, still water at
/// `z = depth`): gauge, gain, delay `x_g / c`, drift control, start and the target elevation
/// at the gauge.
///
/// The target is the linear wave the paddle signal is made for plus its second-order bound
/// waves (the Stokes-2 harmonic of a regular wave, [`crate::wave::bound`] for a sea), since
/// the gauge measures those whatever the order of generation. The linear part is multiplied by
/// the signal's ramp and the bound part by its square, both delayed by the group travel time
/// `x_g / c_g` of the design wave to the gauge.
pub(super) fn resolve<const D: usize>(
    tank: &WaveTank<D>,
    settings: &AwasSettings,
    f: &AwasFrame<'_>,
) -> Result<Awas<D>, ConfigError> {
    let depth = f.paddle.depth();
    let g = f.paddle.g();
    let x_g = settings.gauge_offset_dp * f.dp;
    let (linear, f_max) = match &tank.drive {
        Drive::Regular(_) => (
            vec![Component::new(f.wave.frequency(), 0.5 * tank.height, 0.0)?],
            f.wave.frequency(),
        ),
        Drive::Components(c) | Drive::SecondOrderComponents(c) => (
            c.clone(),
            c.iter().fold(f.wave.frequency(), |m, c| m.max(c.frequency)),
        ),
        Drive::Series(_) => {
            return Err(ConfigError::Invalid {
                field: "tank.awas".into(),
                reason: "active absorption needs the target elevation, which a motion file \
                         does not give"
                    .into(),
            });
        }
    };
    let sea = LinearSea::new(linear, f.paddle.x_target(), depth, g)?;
    let bound = bound_components(&sea, BoundTerms::Both);
    let dt = 1.0 / (2.0 * f_max * TARGET_SAMPLES_PER_PERIOD);
    let n = (f.duration / dt).ceil() as usize;
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
    let lin = elevation_record(&sea.components_at(x_g), &times);
    let bnd = elevation_record(&bound_components_at(&bound, sea.x_ref(), x_g), &times);
    let lag = x_g / f.wave.group_speed();
    let target = times
        .iter()
        .zip(lin.iter().zip(&bnd))
        .map(|(&t, (&l, &b))| {
            let r = f.paddle.ramp(t - lag);
            l * r + b * r * r
        })
        .collect();
    let target = MotionSeries::new(times, target)?;
    let mut at = [0.0; D];
    at[0] = x_g;
    if D == 3 {
        at[1] = 0.5 * f.width;
    }
    let gauge = SurfaceGauge::new(
        at,
        0.5 * depth,
        depth + f.freeboard,
        0.5 * f.dp,
        f.threshold,
    )?;
    let gain = match settings.gain {
        AwasGain::Design => crate::wave::absorption::piston_gain(f.wave.frequency(), depth, g)?,
        AwasGain::LongWave => crate::wave::absorption::long_wave_gain(depth, g)?,
    };
    require_positive("wave.period", f.wave.period())?;
    Awas::new(0, 0.0, gauge, x_g, depth, gain, target)?
        .with_delay(x_g / f.wave.phase_speed())?
        .with_drift_time(settings.drift_periods * f.wave.period())?
        .with_mean_window(settings.mean_periods * f.wave.period())?
        .with_start(settings.start.unwrap_or_else(|| f.paddle.ramp_duration()))
}
