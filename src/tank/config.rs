//! The wave-tank parameters (after Nunziata 2025, Table 4.1) and their validation.

use crate::error::{ConfigError, require_positive};
use crate::probe::SurfaceGauge;
use crate::wave::dispersion::LinearWave;
use crate::wave::motion_file::MotionSeries;
use crate::wave::paddle::{PaddleKind, PaddleOrder};
use crate::wave::synthesis::Component;
use crate::wave::{G, require_finite};

/// Samples per design period of the generated paddle signal (linear interpolation between
/// samples: relative position error `(2 pi / 400)^2 / 8 = 3e-5`).
pub(super) const SIGNAL_SAMPLES_PER_PERIOD: f64 = 400.0;

/// Most samples of a generated paddle signal (two f64 arrays of this length, each copied into
/// the paddle motion): a longer [`WaveTank::duration`] is refused.
pub(super) const MAX_SIGNAL_SAMPLES: f64 = 1e7;

/// `x` (m) rounded to a whole number of spacings `dp`, at least one: every length of the tank
/// that meets the lattice.
pub(super) fn on_lattice(x: f64, dp: f64) -> f64 {
    (x / dp).round().max(1.0) * dp
}

/// The default gauge positions (wavelengths from the paddle), over the 0.5 to 3 wavelengths
/// measured by Nunziata (2025), section 4.2, with 1.25 and 1.75 added so that incident and
/// reflected waves can be separated (spacings of half a wavelength alone cannot, see
/// [`crate::tank::reflection_least_squares`]).
pub const DEFAULT_GAUGES: [f64; 8] = [0.5, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0];

/// Checks an absorbing zone's extent (wavelengths): `start > 0`, `end > start`.
fn zone_extent(start: f64, end: f64) -> Result<(), ConfigError> {
    require_positive("absorber.start", start)?;
    if !(end.is_finite() && end > start) {
        return Err(ConfigError::out_of_range(
            "absorber.end",
            end,
            format!("finite and > absorber.start = {start}"),
        ));
    }
    Ok(())
}

/// What drives the paddle.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// A regular wave of the tank's design height and period, first order (Biesel) or with
    /// Madsen's second-order correction (piston only), with phase 0 at the paddle.
    Regular(PaddleOrder),
    /// Linear target components (frequency, amplitude, phase) at the paddle's target point
    /// ([`WaveTank::target_x`]); each is converted with its own transfer function.
    Components(Vec<Component>),
    /// The same linear target components with second-order generation: the paddle adds the
    /// motion that suppresses the spurious free sum- and difference-frequency waves
    /// (Schäffer 1996; [`crate::wave::wavemaker2`]), pistons and flaps.
    SecondOrderComponents(Vec<Component>),
    /// A displacement time series (m against s; for a flap, the horizontal displacement at the
    /// still water level), e.g. read from a DualSPHysics-style motion file.
    Series(MotionSeries),
}

/// What absorbs the waves at the far end of the tank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Absorber {
    /// Nothing: a vertical end wall 5 wavelengths from the paddle reflects.
    None,
    /// Nothing: a vertical end wall at `end` wavelengths from the paddle reflects.
    Wall {
        /// The end wall (wavelengths).
        end: f64,
    },
    /// A damping zone (Nunziata 2025, eq. 4.4) from `start` to `end` (in wavelengths from the
    /// paddle), with coefficient `beta` (1/s); the end wall is at `end`.
    Damping {
        /// Start of the zone (wavelengths).
        start: f64,
        /// End of the zone and the end wall (wavelengths).
        end: f64,
        /// Strength (1/s): 10 suits a zone one wavelength long, 5 two (Nunziata 2025,
        /// section 4.3.2).
        beta: f64,
    },
    /// A relaxation zone (Jacobsen, Fuhrman & Fredsøe 2012's weight, see
    /// [`crate::solver::RelaxationZone`]) from `start` to `end` (in wavelengths from the
    /// paddle) relaxing the fluid towards rest at `rate` (1/s); the end wall is at `end`.
    Relaxation {
        /// Start of the zone (wavelengths).
        start: f64,
        /// End of the zone and the end wall (wavelengths).
        end: f64,
        /// Relaxation rate (1/s;
        /// [`crate::solver::RelaxationZone::DEFAULT_ABSORBING_RATE`] by default in case files).
        rate: f64,
    },
    /// A plane beach rising from the bed at `toe` (wavelengths from the paddle) with slope
    /// `slope` (vertical over horizontal, 0.1 for 1:10), to `freeboard` above the still water
    /// level, where the end wall stands.
    Beach {
        /// Toe of the beach (wavelengths).
        toe: f64,
        /// Slope (rise over run).
        slope: f64,
    },
}

/// Across the flume (3D only): side walls or a periodic axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sides {
    /// Boundary-particle side walls at `y = 0` and `y = W`.
    Walls,
    /// Periodic across the flume (an infinitely wide wave front).
    Periodic,
}

/// The parameters of a numerical wave tank (after Nunziata 2025, Table 4.1). Build with
/// [`WaveTank::regular`] or [`WaveTank::new`], adjust with the setters (each validates its
/// field), then [`WaveTank::build`] the particles.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveTank<const D: usize> {
    pub(super) kind: PaddleKind,
    pub(super) drive: Drive,
    pub(super) height: f64,
    pub(super) period: f64,
    pub(super) depth: Option<f64>,
    pub(super) dp: Option<f64>,
    pub(super) per_height: f64,
    pub(super) coefh: f64,
    pub(super) coefsound: f64,
    pub(super) gamma: f64,
    pub(super) rho0: f64,
    pub(super) g: f64,
    pub(super) absorber: Absorber,
    pub(super) gauges: Option<Vec<f64>>,
    pub(super) gauge_threshold: f64,
    pub(super) target_x: f64,
    pub(super) ramp_periods: f64,
    pub(super) duration: f64,
    pub(super) freeboard: Option<f64>,
    pub(super) back: Option<f64>,
    pub(super) width: f64,
    pub(super) sides: Sides,
    pub(super) support: f64,
    pub(super) stop: Option<f64>,
    pub(super) awas: Option<super::awas::AwasSettings>,
    pub(super) generation: Option<super::relaxation::RelaxationGeneration>,
}

impl WaveTank<2> {
    /// The tank of the `sphwave` command's built-in default case (`cases/default.toml`): regular
    /// waves H = 0.04 m, T = 0.8 s (first order, two-period ramp) from a piston in 0.3 m of
    /// water, dp = 0.02 m, coefh 1.3, coefsound 10, a damping zone from 2 to 3 wavelengths with
    /// beta 10, gauges at 0.5, 1, 1.25, 1.5 and 1.75 wavelengths, and the paddle signal of its
    /// 8 periods plus one (7.2 s; lengthen it with [`WaveTank::duration`]). The numerics the
    /// case runs it with are [`crate::solver::presets::WaveTankDefault`].
    ///
    /// ```
    /// let tank = sphwave::tank::WaveTank::default_case();
    /// let scene = tank.build::<f64>().unwrap();
    /// assert_eq!(scene.gauges.len(), 5);
    /// ```
    pub fn default_case() -> Self {
        Self::regular(0.04, 0.8)
            .and_then(|t| t.depth(0.3))
            .and_then(|t| t.dp(0.02))
            .and_then(|t| t.coefh(1.3))
            .and_then(|t| t.coefsound(10.0))
            .and_then(|t| t.damping(2.0, 3.0, 10.0))
            .and_then(|t| t.gauges(&[0.5, 1.0, 1.25, 1.5, 1.75]))
            .and_then(|t| t.duration(7.2))
            .expect("the default case's values lie within their ranges")
    }
}

impl<const D: usize> WaveTank<D> {
    /// A tank for regular waves of height `height` (m) and period `period` (s), first order, with
    /// every other parameter at its default: depth = wavelength, `H/dp = 10`, coefh 1.3, coefsound
    /// 20, gamma 7, a piston, damping from 3 to 5 wavelengths with beta 5 (the tank of Nunziata
    /// 2025, section 4.1 and Tables 4.1-4.2, except `H/dp`, 6.7 there), gauges at 0.5, 1, 1.25,
    /// 1.5, 1.75, 2, 2.5 and 3 wavelengths, a ramp of two periods, a signal of 20 periods.
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.height` or `wave.period`.
    pub fn regular(height: f64, period: f64) -> Result<Self, ConfigError> {
        Self::new(height, period, Drive::Regular(PaddleOrder::First))
    }

    /// A tank whose paddle is driven by `drive`; `height` (m) and `period` (s) are the design
    /// wave that sets the wavelength, the default spacing and the analysis (for irregular
    /// drives: the significant height and the peak period).
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.height` or `wave.period`.
    pub fn new(height: f64, period: f64, drive: Drive) -> Result<Self, ConfigError> {
        require_positive("wave.height", height)?;
        require_positive("wave.period", period)?;
        Ok(Self {
            kind: PaddleKind::Piston,
            drive,
            height,
            period,
            depth: None,
            dp: None,
            per_height: 10.0,
            coefh: crate::scene::DEFAULT_COEFH,
            coefsound: crate::scene::DEFAULT_COEFSOUND,
            gamma: 7.0,
            rho0: 1000.0,
            g: G,
            absorber: Absorber::Damping {
                start: 3.0,
                end: 5.0,
                beta: 5.0,
            },
            gauges: None,
            gauge_threshold: 0.5,
            target_x: 0.0,
            ramp_periods: 2.0,
            duration: 20.0 * period,
            freeboard: None,
            back: None,
            width: 0.0,
            sides: Sides::Periodic,
            support: 2.0,
            stop: None,
            awas: None,
            generation: None,
        })
    }

    /// Replaces what drives the paddle.
    pub fn drive(mut self, drive: Drive) -> Self {
        self.drive = drive;
        self
    }

    /// A flap hinged at the bed below the paddle instead of a piston.
    pub fn flap(mut self) -> Self {
        self.kind = PaddleKind::Flap;
        self
    }

    /// Builds walls thick enough for kernel `K` (`ceil(K::SUPPORT h / dp)` layers; by default
    /// for a support of `2 h`, the Wendland kernels and the cubic spline).
    pub fn for_kernel<K: crate::kernel::Kernel>(mut self) -> Self {
        self.support = K::SUPPORT;
        self
    }

    /// The wavemaker type.
    pub fn paddle_kind(&self) -> PaddleKind {
        self.kind
    }

    /// Still-water depth (m; default: the deep-water wavelength, Nunziata 2025, Table 4.1).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.depth`.
    pub fn depth(mut self, depth: f64) -> Result<Self, ConfigError> {
        require_positive("tank.depth", depth)?;
        self.depth = Some(depth);
        Ok(self)
    }

    /// Particle spacing (m); by default `H / particles_per_height`.
    ///
    /// # Errors
    /// [`ConfigError`] naming `numerics.dp`.
    pub fn dp(mut self, dp: f64) -> Result<Self, ConfigError> {
        require_positive("numerics.dp", dp)?;
        self.dp = Some(dp);
        Ok(self)
    }

    /// Chooses `dp = H / n` (used when [`WaveTank::dp`] is not given; default 10).
    ///
    /// # Errors
    /// [`ConfigError`] naming `numerics.particles_per_height` (must be in [2, 100]).
    pub fn particles_per_height(mut self, n: f64) -> Result<Self, ConfigError> {
        if !(2.0..=100.0).contains(&n) {
            return Err(ConfigError::out_of_range(
                "numerics.particles_per_height",
                n,
                "in [2, 100]",
            ));
        }
        self.per_height = n;
        self.dp = None;
        Ok(self)
    }

    /// Smoothing-length coefficient: `h = coefh sqrt(D) dp` (DualSPHysics convention; default
    /// 1.3).
    ///
    /// # Errors
    /// [`ConfigError`] naming `numerics.coefh` (must be in (0.5, 3]).
    pub fn coefh(mut self, coefh: f64) -> Result<Self, ConfigError> {
        self.coefh = crate::scene::check_coefh(coefh)?;
        Ok(self)
    }

    /// Speed-of-sound coefficient: `c0 = coefsound sqrt(g depth)` (default 20).
    ///
    /// # Errors
    /// [`ConfigError`] naming `numerics.coefsound` (must be in [5, 100]).
    pub fn coefsound(mut self, coefsound: f64) -> Result<Self, ConfigError> {
        self.coefsound = crate::scene::check_coefsound(coefsound)?;
        Ok(self)
    }

    /// The absorber at the far end.
    ///
    /// # Errors
    /// [`ConfigError`] naming the absorber field out of range.
    pub fn absorber(mut self, absorber: Absorber) -> Result<Self, ConfigError> {
        match absorber {
            Absorber::None => {}
            Absorber::Wall { end } => {
                require_positive("absorber.end", end)?;
            }
            Absorber::Damping { start, end, beta } => {
                zone_extent(start, end)?;
                require_positive("absorber.beta", beta)?;
            }
            Absorber::Relaxation { start, end, rate } => {
                zone_extent(start, end)?;
                require_positive("absorber.rate", rate)?;
            }
            Absorber::Beach { toe, slope } => {
                require_positive("absorber.toe", toe)?;
                if !(slope > 0.0 && slope <= 1.0) {
                    return Err(ConfigError::out_of_range(
                        "absorber.slope",
                        slope,
                        "in (0, 1]",
                    ));
                }
            }
        }
        self.absorber = absorber;
        Ok(self)
    }

    /// A damping zone from `start` to `end` wavelengths with coefficient `beta` (1/s).
    ///
    /// # Errors
    /// As [`WaveTank::absorber`].
    pub fn damping(self, start: f64, end: f64, beta: f64) -> Result<Self, ConfigError> {
        self.absorber(Absorber::Damping { start, end, beta })
    }

    /// A plane beach with its toe at `toe` wavelengths and slope `slope` (0.1 for 1:10).
    ///
    /// # Errors
    /// As [`WaveTank::absorber`].
    pub fn beach(self, toe: f64, slope: f64) -> Result<Self, ConfigError> {
        self.absorber(Absorber::Beach { toe, slope })
    }

    /// Free-surface gauge positions, in wavelengths from the paddle (default:
    /// [`DEFAULT_GAUGES`] up to the start of the absorber).
    ///
    /// # Errors
    /// [`ConfigError`] naming `gauges[i]` (finite and > 0).
    pub fn gauges(mut self, x_over_lambda: &[f64]) -> Result<Self, ConfigError> {
        for (i, &x) in x_over_lambda.iter().enumerate() {
            require_positive(&format!("gauges[{i}]"), x)?;
        }
        self.gauges = Some(x_over_lambda.to_vec());
        Ok(self)
    }

    /// The kernel-sum threshold of the free-surface gauges (default 0.5, see
    /// [`crate::tank::TankScene::gauges`]).
    ///
    /// # Errors
    /// [`ConfigError`] naming `gauge.threshold` (in (0, 1)).
    pub fn gauge_threshold(mut self, threshold: f64) -> Result<Self, ConfigError> {
        self.gauge_threshold = SurfaceGauge::<D>::check_threshold(threshold)?;
        Ok(self)
    }

    /// The abscissa (m) where the targets of [`Drive::Components`] and
    /// [`Drive::SecondOrderComponents`] are given (default 0, the paddle).
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.target_x` (finite, >= 0).
    pub fn target_x(mut self, x: f64) -> Result<Self, ConfigError> {
        require_finite("wave.target_x", x)?;
        if x < 0.0 {
            return Err(ConfigError::out_of_range("wave.target_x", x, ">= 0"));
        }
        self.target_x = x;
        Ok(self)
    }

    /// Ramp of the paddle signal, in periods (default 2; 0 for none).
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.ramp_periods` (finite, >= 0).
    pub fn ramp_periods(mut self, n: f64) -> Result<Self, ConfigError> {
        if !(n.is_finite() && n >= 0.0) {
            return Err(ConfigError::out_of_range(
                "wave.ramp_periods",
                n,
                "finite and >= 0",
            ));
        }
        self.ramp_periods = n;
        Ok(self)
    }

    /// Stops the generation at `stop` (s; `None`, the default: at the end of the signal): the
    /// paddle signal ramps down over the ramp of [`WaveTank::ramp_periods`] ending at `stop`
    /// and the paddle rests after it ([`crate::wave::PaddleConfig::with_stop`]).
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.stop_time` (finite, > 0).
    pub fn stop_time(mut self, stop: Option<f64>) -> Result<Self, ConfigError> {
        if let Some(t) = stop {
            require_positive("wave.stop_time", t)?;
        }
        self.stop = stop;
        Ok(self)
    }

    /// Active wave absorption at the paddle (`None`, the default: off); piston only, with a
    /// generated signal (not [`Drive::Series`]), checked by [`WaveTank::build`].
    pub fn awas(mut self, awas: Option<super::awas::AwasSettings>) -> Self {
        self.awas = awas;
        self
    }

    /// Wave generation by a relaxation zone instead of the moving paddle (`None`, the default:
    /// the paddle moves). With a zone the paddle stays at rest as a wall; AWAS and motion files
    /// are refused by [`WaveTank::build`].
    ///
    /// # Errors
    /// [`ConfigError`] from [`super::RelaxationGeneration::validate`].
    pub fn relaxation_generation(
        mut self,
        generation: Option<super::relaxation::RelaxationGeneration>,
    ) -> Result<Self, ConfigError> {
        if let Some(g) = &generation {
            g.validate()?;
        }
        self.generation = generation;
        Ok(self)
    }

    /// Length of the generated paddle signal (s; default 20 periods): after it the paddle
    /// holds its last position.
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.duration`.
    pub fn duration(mut self, duration: f64) -> Result<Self, ConfigError> {
        require_positive("wave.duration", duration)?;
        self.duration = duration;
        self.signal_samples()?;
        Ok(self)
    }

    /// The sampling interval (s) and the number of samples of the generated paddle signal
    /// (none for [`Drive::Series`], used as it is): 400 a period of the design wave, or of the
    /// highest component; at most [`MAX_SIGNAL_SAMPLES`].
    ///
    /// # Errors
    /// [`ConfigError`] naming `wave.duration` when the signal would be longer.
    pub(super) fn signal_samples(&self) -> Result<(f64, usize), ConfigError> {
        let dt = match &self.drive {
            Drive::Series(_) => return Ok((0.0, 0)),
            Drive::Components(c) | Drive::SecondOrderComponents(c) => {
                // At second order the sum frequencies reach twice the highest component.
                let order = match self.drive {
                    Drive::SecondOrderComponents(_) => 2.0,
                    _ => 1.0,
                };
                let f_max = c.iter().fold(1.0 / self.period, |m, c| m.max(c.frequency));
                1.0 / (order * f_max * SIGNAL_SAMPLES_PER_PERIOD)
            }
            Drive::Regular(_) => self.period / SIGNAL_SAMPLES_PER_PERIOD,
        };
        let n = (self.duration / dt).ceil();
        if n.is_nan() || n > MAX_SIGNAL_SAMPLES {
            return Err(ConfigError::out_of_range(
                "wave.duration",
                self.duration,
                format!(
                    "<= {:.4e} s: the paddle signal is sampled every {dt:.3e} s, at most \
                     {MAX_SIGNAL_SAMPLES:e} samples",
                    MAX_SIGNAL_SAMPLES * dt
                ),
            ));
        }
        Ok((dt, n as usize))
    }

    /// Height of the walls and the paddle above the still water level (m; default
    /// `max(2 H, 0.2 depth)`).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.freeboard`.
    pub fn freeboard(mut self, freeboard: f64) -> Result<Self, ConfigError> {
        require_positive("tank.freeboard", freeboard)?;
        self.freeboard = Some(freeboard);
        Ok(self)
    }

    /// Length of bed behind the paddle (m; default `max(10 H, stroke + wall)`, after Nunziata
    /// (2025), Table 4.1: the bed extends to `x = -10 H`).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.back`.
    pub fn back(mut self, back: f64) -> Result<Self, ConfigError> {
        require_positive("tank.back", back)?;
        self.back = Some(back);
        Ok(self)
    }

    /// Width (m) of a 3D flume and what bounds it across (ignored in 2D).
    ///
    /// # Errors
    /// [`ConfigError`] naming `tank.width`.
    pub fn width(mut self, width: f64, sides: Sides) -> Result<Self, ConfigError> {
        require_positive("tank.width", width)?;
        self.width = width;
        self.sides = sides;
        Ok(self)
    }

    /// Gravity (m/s^2, default [`G`]).
    ///
    /// # Errors
    /// [`ConfigError`] naming `g`.
    pub fn gravity(mut self, g: f64) -> Result<Self, ConfigError> {
        require_positive("g", g)?;
        self.g = g;
        Ok(self)
    }

    /// The gauge positions (wavelengths): given, or the defaults before the absorber.
    pub fn resolved_gauges(&self) -> Vec<f64> {
        match &self.gauges {
            Some(g) => g.clone(),
            None => {
                let before = |x: f64| match self.absorber {
                    Absorber::None => x <= 5.0,
                    // Not on the end wall itself.
                    Absorber::Wall { end } => x < end,
                    Absorber::Damping { start, .. } | Absorber::Relaxation { start, .. } => {
                        x <= start
                    }
                    Absorber::Beach { toe, .. } => x <= toe,
                };
                DEFAULT_GAUGES.into_iter().filter(|&x| before(x)).collect()
            }
        }
    }

    /// The design height (m).
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The design period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The still-water depth (m): given, or the wavelength of the design period in water that
    /// deep (Nunziata 2025, Table 4.1).
    ///
    /// # Errors
    /// [`ConfigError`] from the dispersion relation.
    pub fn resolved_depth(&self) -> Result<f64, ConfigError> {
        match self.depth {
            Some(d) => Ok(d),
            None => Ok(LinearWave::depth_equal_to_wavelength(self.period, self.g)?.depth()),
        }
    }

    /// The design wave (period and wavenumber in the resolved depth).
    ///
    /// # Errors
    /// [`ConfigError`] from the dispersion relation.
    pub fn design_wave(&self) -> Result<LinearWave, ConfigError> {
        LinearWave::from_period(self.period, self.resolved_depth()?, self.g)
    }

    /// The particle spacing (m): given, or `H / particles_per_height`.
    pub fn resolved_dp(&self) -> f64 {
        self.dp.unwrap_or(self.height / self.per_height)
    }

    /// The smoothing length `h = coefh sqrt(D) dp` (m).
    pub fn smoothing_length(&self) -> f64 {
        self.coefh * (D as f64).sqrt() * self.resolved_dp()
    }

    /// The speed of sound `c0 = coefsound sqrt(g depth)` (m/s).
    ///
    /// # Errors
    /// [`ConfigError`] from the dispersion relation.
    pub fn sound_speed(&self) -> Result<f64, ConfigError> {
        Ok(self.coefsound * (self.g * self.resolved_depth()?).sqrt())
    }

    /// Checks the combination of fields (each setter checked its own).
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        if D == 3 && self.width <= 0.0 {
            return Err(ConfigError::out_of_range(
                "tank.width",
                self.width,
                "> 0 for a 3D flume (call .width())",
            ));
        }
        let d = self.resolved_depth()?;
        let dp = self.resolved_dp();
        if d / dp < 4.0 {
            return Err(ConfigError::out_of_range(
                "numerics.dp",
                dp,
                format!("<= tank.depth / 4 = {}", d / 4.0),
            ));
        }
        if self.awas.is_some() {
            if self.kind != PaddleKind::Piston {
                return Err(ConfigError::Invalid {
                    field: "tank.awas".into(),
                    reason: "active absorption is implemented for a piston paddle only (tank.paddle = \"piston\")"
                        .into(),
                });
            }
            if matches!(self.drive, Drive::Series(_)) {
                return Err(ConfigError::Invalid {
                    field: "tank.awas".into(),
                    reason: "active absorption needs the target elevation, which a motion file does not give (wave.kind = \"motion_file\")"
                        .into(),
                });
            }
        }
        if self.generation.is_some() {
            if matches!(self.drive, Drive::SecondOrderComponents(_)) {
                return Err(second_order_refused());
            }
            if self.awas.is_some() {
                return Err(ConfigError::Invalid {
                    field: "tank.awas".into(),
                    reason: "active absorption moves the paddle, which a generating relaxation \
                             zone holds at rest (tank.generation.kind = \"relaxation\")"
                        .into(),
                });
            }
            if matches!(self.drive, Drive::Series(_)) {
                return Err(motion_file_refused());
            }
        }
        if self.kind == PaddleKind::Flap && self.drive == Drive::Regular(PaddleOrder::Second) {
            return Err(ConfigError::Invalid {
                field: "wave.order".into(),
                reason: "the Madsen second-order correction is implemented for pistons only".into(),
            });
        }
        Ok(())
    }
}

/// The error for a generating zone asked to follow second-order irregular generation, which
/// is a paddle signal (the zone generates the linear sea).
pub(super) fn second_order_refused() -> ConfigError {
    ConfigError::Invalid {
        field: "wave.order".into(),
        reason: "second-order generation of irregular waves is a paddle signal; a relaxation \
                 zone generates the linear sea (use wave.order = \"first\")"
            .into(),
    }
}

/// The error for a generating zone driven by a motion file, which gives no target wave.
pub(super) fn motion_file_refused() -> ConfigError {
    ConfigError::Invalid {
        field: "tank.generation".into(),
        reason: "a relaxation zone needs the target wave, which a motion file does not give \
                 (wave.kind = \"motion_file\")"
            .into(),
    }
}
