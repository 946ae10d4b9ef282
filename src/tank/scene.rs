//! A built wave tank: particles, domain, wavemaker motion, absorber, gauges and the design
//! wave, ready to become a solver.

use super::config::{Absorber, Drive, WaveTank};
use super::geometry::{Layout, count, generate};
use crate::error::ConfigError;
use crate::integrator::Integrator;
use crate::kernel::Kernel;
use crate::neighbours::Axis;
use crate::particles::Particles;
use crate::physics::{DensityDiffusion, Tait, Viscosity};
use crate::probe::SurfaceGauge;
use crate::real::Real;
use crate::solver::{
    Awas, BaseBuilder, BoundaryMethod, DampingZone, Motion, RelaxationZone, Rotation,
    SeriesTranslation, Slip, SolverBuilder,
};
use crate::wave::dispersion::LinearWave;
use crate::wave::motion_file::MotionSeries;
use crate::wave::paddle::{PaddleConfig, PaddleKind, PaddleOrder};

/// Most lattice sites along one axis of a tank: a larger tank is refused before it is sized,
/// so that counting its particles never runs away (no memory holds a tank that size anyway).
const MAX_SITES_PER_AXIS: f64 = 1e7;

/// A built tank. Turn it into a solver with [`TankScene::solver_builder`]; the gauges, the
/// design wave and the paddle signal stay here for the analysis.
pub struct TankScene<T: Real, const D: usize> {
    /// Fluid, bed, walls, beach and paddle particles (paddle: moving boundary, motion 0).
    pub particles: Particles<T, D>,
    /// The solver domain (x bounded from behind the paddle to past the end wall, y periodic or
    /// bounded in 3D, z from below the bed to above the walls).
    pub domain: [Axis<f64>; D],
    /// Smoothing length (m).
    pub h: f64,
    /// Particle spacing (m).
    pub dp: f64,
    /// Equation of state (`c0 = coefsound sqrt(g d)`).
    pub eos: Tait,
    /// Gravity (m/s^2), along `-z`.
    pub g: f64,
    /// Still-water depth (m).
    pub depth: f64,
    /// The design wave (period, wavenumber, wavelength).
    pub wave: LinearWave,
    /// The design height (m).
    pub height: f64,
    /// The paddle geometry and transfer (target at [`WaveTank::target_x`]).
    pub paddle: PaddleConfig,
    /// The paddle displacement signal (m against s; at the still water level for a flap).
    pub signal: MotionSeries,
    /// The damping zone, if the absorber is one.
    pub damping: Option<DampingZone>,
    /// The relaxation zones: the generating zone (if the tank generates with one) and the
    /// absorbing zone (if the absorber is one), in that order.
    pub relaxation: Vec<RelaxationZone>,
    /// Positions of the free-surface gauges (m from the paddle).
    pub gauge_x: Vec<f64>,
    /// The free-surface gauges, kernel-sum threshold [`WaveTank::gauge_threshold`]: 0.5 by
    /// default in both dimensions, not DualSPHysics's 0.4 in 2D, because for a flat surface the
    /// kernel sum of a half-space is exactly 1/2 at the surface (by the kernel's symmetry), so
    /// 0.5 reads still water without bias (`tests/suite/tank_regular.rs` measures it), while 0.4
    /// reads 0.19-0.25 dp high (`tests/suite/probe_surface_gauge.rs`).
    pub gauges: Vec<SurfaceGauge<D>>,
    /// x of the end wall (m).
    pub length: f64,
    motion: Option<Box<dyn Motion<D>>>,
    awas: Option<Awas<D>>,
}

/// Particle counts and time-step scales of a tank ([`WaveTank::size`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankSize {
    /// Fluid particles.
    pub fluid: usize,
    /// Fixed boundary particles (bed, end wall, beach, side walls).
    pub fixed: usize,
    /// Paddle (moving boundary) particles.
    pub paddle: usize,
    /// Particle spacing (m).
    pub dp: f64,
    /// Smoothing length (m).
    pub h: f64,
    /// Speed of sound (m/s).
    pub c0: f64,
    /// Still-water depth on the lattice (m).
    pub depth: f64,
    /// x of the end wall (m).
    pub length: f64,
}

impl TankSize {
    /// All particles (saturating at `usize::MAX`).
    pub fn total(&self) -> usize {
        self.fluid
            .saturating_add(self.fixed)
            .saturating_add(self.paddle)
    }
}

/// Everything [`WaveTank::build`] resolves before it generates the particles.
struct Resolved<const D: usize> {
    layout: Layout,
    h: f64,
    eos: Tait,
    wave: LinearWave,
    paddle: PaddleConfig,
    signal: MotionSeries,
    damping: Option<DampingZone>,
    relaxation: Vec<RelaxationZone>,
    gauge_x: Vec<f64>,
    gauges: Vec<SurfaceGauge<D>>,
    motion: Box<dyn Motion<D>>,
    awas: Option<Awas<D>>,
}

impl<const D: usize> WaveTank<D> {
    /// Every check and quantity of [`WaveTank::build`] but the particles.
    fn resolve(&self) -> Result<Resolved<D>, ConfigError> {
        self.validate()?;
        let dp = self.resolved_dp();
        // Every length that meets the lattice is a whole number of spacings, so that fluid and
        // boundary particles are exactly dp apart at every wall; the depth is the lattice's.
        let on_lattice = |x: f64| super::config::on_lattice(x, dp);
        let depth = on_lattice(self.resolved_depth()?);
        let wave = LinearWave::from_period(self.period, depth, self.g)?;
        let lambda = wave.wavelength();
        let h = self.smoothing_length();
        let eos = Tait::from_coefsound(self.coefsound, self.g, depth, self.rho0, self.gamma)?;
        // Components are given with their phases at the target point, at either order.
        let target_x = match self.drive {
            Drive::Components(_) | Drive::SecondOrderComponents(_) => self.target_x,
            _ => 0.0,
        };
        let paddle = PaddleConfig::new(self.kind, depth, 0.0, target_x)?
            .with_gravity(self.g)?
            .with_ramp(self.ramp_periods * self.period)?;
        let paddle = match self.stop {
            Some(t) => paddle.with_stop(t)?,
            None => paddle,
        };
        let signal = self.signal(&paddle)?;
        // A generating relaxation zone holds the paddle at rest.
        let signal = match self.generation {
            Some(_) => MotionSeries::new(signal.time().to_vec(), vec![0.0; signal.time().len()])?,
            None => signal,
        };
        let stroke = signal.position().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        check_paddle_speed(&signal, eos.c0())?;
        let freeboard = self
            .freeboard
            .unwrap_or((2.0 * self.height).max(0.2 * depth));
        let mut relaxation = Vec::new();
        if let Some(g) = &self.generation {
            relaxation.push(super::relaxation::generating_zone(
                self, g, &paddle, &wave, depth,
            )?);
        }
        let (length, damping, beach) = match self.absorber {
            Absorber::None => (5.0 * lambda, None, None),
            Absorber::Wall { end } => (end * lambda, None, None),
            Absorber::Damping { start, end, beta } => (
                end * lambda,
                Some(DampingZone::new(start * lambda, end * lambda, beta)?),
                None,
            ),
            Absorber::Relaxation { start, end, rate } => {
                relaxation.push(super::relaxation::absorbing_zone(
                    start * lambda,
                    end * lambda,
                    rate,
                )?);
                (end * lambda, None, None)
            }
            Absorber::Beach { toe, slope } => {
                let x_toe = toe * lambda;
                (
                    x_toe + (depth + freeboard) / slope,
                    None,
                    Some((x_toe, slope)),
                )
            }
        };
        let gauges = self.resolved_gauges();
        for (i, &x) in gauges.iter().enumerate() {
            if x * lambda >= length {
                return Err(ConfigError::out_of_range(
                    format!("gauges[{i}]"),
                    x,
                    format!("< the end wall at {} wavelengths", length / lambda),
                ));
            }
        }
        let support = self.support * h;
        let layers = crate::scene::boundary_layers(support, dp);
        let wall = layers as f64 * dp;
        let back = self
            .back
            .unwrap_or((10.0 * self.height).max(stroke + 2.0 * wall));
        let (length, back) = (on_lattice(length), (back / dp).ceil() * dp);
        let layout = Layout {
            dp,
            layers,
            depth,
            length,
            back,
            top: on_lattice(depth + freeboard),
            width: if D == 3 { on_lattice(self.width) } else { 0.0 },
            sides: self.sides,
            beach,
            rho0: self.rho0,
            g: self.g,
        };
        let ahead = match self.absorber {
            Absorber::None => format!("5 wavelengths of {lambda:.4e} m (wave.period)"),
            Absorber::Wall { end } => format!(
                "tank.absorber.end_over_lambda = {} wavelengths of {lambda:.4e} m (wave.period)",
                crate::error::Num(end)
            ),
            Absorber::Damping { end, .. } | Absorber::Relaxation { end, .. } => format!(
                "tank.absorber.end_over_lambda = {} wavelengths of {lambda:.4e} m (wave.period)",
                crate::error::Num(end)
            ),
            Absorber::Beach { toe, slope } => format!(
                "tank.absorber.toe_over_lambda = {} wavelengths of {lambda:.4e} m (wave.period) \
                 and a beach of tank.absorber.slope = {}",
                crate::error::Num(toe),
                crate::error::Num(slope)
            ),
        };
        let extents = [
            (
                back + length + wall,
                format!(
                    "long: tank.back = {back:.4e} m (by default 10 wave.height) behind the \
                     paddle, {ahead} ahead"
                ),
            ),
            (
                layout.top + wall,
                format!(
                    "high: tank.depth = {depth:.4e} m and tank.freeboard = {freeboard:.4e} m (by \
                     default 2 wave.height or 0.2 tank.depth)"
                ),
            ),
            (layout.width, "wide (tank.width)".to_string()),
        ];
        for (extent, what) in extents {
            if (extent / dp).is_nan() || extent / dp > MAX_SITES_PER_AXIS {
                return Err(ConfigError::out_of_range(
                    "numerics.dp",
                    dp,
                    format!(
                        ">= {:.3e}: the tank is {extent:.4e} m {what}, at most \
                         {MAX_SITES_PER_AXIS:e} particles along it",
                        extent / MAX_SITES_PER_AXIS
                    ),
                ));
            }
        }
        let gauge_x: Vec<f64> = gauges.iter().map(|x| x * lambda).collect();
        let gauges = gauge_x
            .iter()
            .map(|&x| {
                let mut at = [0.0; D];
                at[0] = x;
                if D == 3 {
                    at[1] = 0.5 * layout.width;
                }
                SurfaceGauge::new(
                    at,
                    0.5 * depth,
                    depth + freeboard,
                    0.5 * dp,
                    self.gauge_threshold,
                )
            })
            .collect::<Result<_, _>>()?;
        let motion = paddle_motion::<D>(self.kind, &signal, depth)?;
        let awas = match &self.awas {
            Some(a) => Some(super::awas::resolve(
                self,
                a,
                &super::awas::AwasFrame {
                    paddle: &paddle,
                    wave: &wave,
                    dp,
                    freeboard,
                    threshold: self.gauge_threshold,
                    duration: self.duration,
                    width: layout.width,
                },
            )?),
            None => None,
        };
        Ok(Resolved {
            layout,
            h,
            eos,
            wave,
            paddle,
            signal,
            damping,
            relaxation,
            gauge_x,
            gauges,
            motion,
            awas,
        })
    }

    /// Builds the particles, the paddle motion, the absorber and the gauges.
    ///
    /// # Errors
    /// [`ConfigError`] naming the field that makes the tank impossible (e.g. `numerics.dp`
    /// too coarse for the depth, a gauge beyond the end wall).
    pub fn build<T: Real>(&self) -> Result<TankScene<T, D>, ConfigError> {
        let r = self.resolve()?;
        let (particles, domain) = generate::<T, D>(&r.layout, &r.eos)?;
        Ok(TankScene {
            particles,
            domain,
            h: r.h,
            dp: r.layout.dp,
            eos: r.eos,
            g: self.g,
            depth: r.layout.depth,
            wave: r.wave,
            height: self.height,
            paddle: r.paddle,
            signal: r.signal,
            damping: r.damping,
            relaxation: r.relaxation,
            gauge_x: r.gauge_x,
            gauges: r.gauges,
            length: r.layout.length,
            motion: Some(r.motion),
            awas: r.awas,
        })
    }

    /// The particle counts of [`WaveTank::build`] and the scales of its time step, from the
    /// layout alone: every check of `build` runs, but no particle is generated (the counts
    /// take a few operations per lattice column), so a tank too large to build can be sized
    /// and refused first.
    ///
    /// # Errors
    /// As [`WaveTank::build`].
    ///
    /// ```
    /// use sphwave::tank::WaveTank;
    /// let tank = WaveTank::<2>::regular(0.04, 0.8).unwrap().depth(0.3).unwrap().dp(0.02).unwrap();
    /// let size = tank.size().unwrap();
    /// let scene = tank.build::<f64>().unwrap();
    /// assert_eq!(size.fluid, scene.particles.fluid_count());
    /// assert_eq!(size.total(), scene.particles.len());
    /// ```
    pub fn size(&self) -> Result<TankSize, ConfigError> {
        let r = self.resolve()?;
        let (fluid, fixed, paddle) = count::<D>(&r.layout);
        Ok(TankSize {
            fluid,
            fixed,
            paddle,
            dp: r.layout.dp,
            h: r.h,
            c0: r.eos.c0(),
            depth: r.layout.depth,
            length: r.layout.length,
        })
    }

    /// The solver builder of [`TankScene::solver_builder`] (smoothing length, equation of
    /// state, domain, gravity, paddle motion, damping zone, mDBC walls) without the particles,
    /// from the layout alone: set the options as on the real builder and call
    /// [`SolverBuilder::check`], which then runs every check of the solver that does not read
    /// the particles (e.g. a periodic width of at least three neighbour-list radii in 3D) on a
    /// tank too large to build. Its `build` fails: it holds no particles.
    ///
    /// # Errors
    /// As [`WaveTank::build`].
    ///
    /// ```
    /// use sphwave::kernel::WendlandC2;
    /// use sphwave::physics::{Fourtakas, Laminar};
    /// use sphwave::integrator::Symplectic;
    /// use sphwave::tank::{Sides, WaveTank};
    /// let tank = WaveTank::<3>::regular(0.04, 0.8).unwrap().depth(0.3).unwrap().dp(0.02).unwrap();
    /// let narrow = tank.clone().width(0.1, Sides::Periodic).unwrap();
    /// let b = narrow.empty_solver_builder::<WendlandC2, Laminar, Symplectic, Fourtakas, f64>();
    /// let e = b.unwrap().check().unwrap_err();
    /// assert!(e.to_string().contains("axis[1] period"), "{e}");
    /// let wide = tank.width(0.3, Sides::Periodic).unwrap();
    /// let b = wide.empty_solver_builder::<WendlandC2, Laminar, Symplectic, Fourtakas, f64>();
    /// assert!(b.unwrap().check().is_ok());
    /// ```
    pub fn empty_solver_builder<K, V, I, F, T>(
        &self,
    ) -> Result<SolverBuilder<D, K, V, I, F, T>, ConfigError>
    where
        T: Real,
        K: Kernel,
        V: Viscosity + Default,
        I: Integrator + Default,
        F: DensityDiffusion + Default,
    {
        self.empty_base::<T>().map(SolverBuilder::with_physics)
    }

    /// [`WaveTank::empty_solver_builder`] with the default physics types.
    fn empty_base<T: Real>(&self) -> Result<BaseBuilder<D, T>, ConfigError> {
        let r = self.resolve()?;
        let domain = r.layout.domain::<D>();
        Ok(tank_builder(
            Particles::new(),
            (r.h, r.eos, domain, self.g),
            (r.motion, r.awas),
            (r.damping, r.relaxation),
        ))
    }

    /// The paddle's displacement against time, referred to its value at `t = 0`, so that the
    /// paddle starts where it was built: without a ramp a generated signal need not start at
    /// zero (a sea or a focused group synthesised over its record, or a regular wave of
    /// nonzero phase), and a motion file may hold positions in its own frame (a flume's
    /// paddle positions, say); the paddle would otherwise jump by that much in the first step.
    /// DualSPHysics moves an object by the differences of its file's positions from the first
    /// one (`JMotionMovActive::DfConfig` starts from `DfPos[0]`), which is the same motion. A
    /// signal that starts at zero (every ramped one) is unchanged.
    fn signal(&self, paddle: &PaddleConfig) -> Result<MotionSeries, ConfigError> {
        let signal = self.generated_signal(paddle)?;
        match signal.position_at(0.0) {
            0.0 => Ok(signal),
            x0 => MotionSeries::new(
                signal.time().to_vec(),
                signal.position().iter().map(|x| x - x0).collect(),
            ),
        }
    }

    fn generated_signal(&self, paddle: &PaddleConfig) -> Result<MotionSeries, ConfigError> {
        let (dt, n) = self.signal_samples()?;
        let times = || (0..=n).map(|i| i as f64 * dt).collect::<Vec<f64>>();
        match &self.drive {
            Drive::Regular(order) => {
                paddle.regular_signal(self.height, self.period, 0.0, *order, &times())
            }
            Drive::Components(c) => paddle.irregular_signal(c, &times()),
            Drive::SecondOrderComponents(c) => {
                paddle.irregular_signal_of_order(c, PaddleOrder::Second, &times())
            }
            Drive::Series(s) => Ok(s.clone()),
        }
    }
}

/// Checks that the paddle (at the still water level) moves at less than a tenth of the speed
/// of sound, the weakly compressible regime (`c0 >= 10 max |v|`, density variations within
/// about 1 %: Monaghan 1994); beyond it the run blows up within a few steps.
fn check_paddle_speed(signal: &MotionSeries, c0: f64) -> Result<(), ConfigError> {
    let (t, x) = (signal.time(), signal.position());
    let speed = t
        .windows(2)
        .zip(x.windows(2))
        .map(|(t, x)| ((x[1] - x[0]) / (t[1] - t[0])).abs())
        .fold(
            0.0f64,
            |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v) },
        );
    if speed.is_nan() || speed >= 0.1 * c0 {
        return Err(ConfigError::out_of_range(
            "paddle speed",
            speed,
            format!(
                "< 0.1 c0 = {:.4} m/s (weakly compressible flow: lower wave.height or wave.hs, \
                 raise wave.period, scale the motion of wave.file, or raise numerics.coefsound)",
                0.1 * c0
            ),
        ));
    }
    Ok(())
}

/// The solver builder of a tank: the particles, smoothing length, equation of state, domain
/// and gravity (m/s^2, along `-z`), the paddle motion, the damping zone, mDBC walls with the
/// wall velocity.
/// The tank's solver builder with the solver's default physics types (built once per scalar
/// and dimension; [`SolverBuilder::with_physics`] hands it to each combination).
fn tank_builder<const D: usize, T: Real>(
    particles: Particles<T, D>,
    (h, eos, domain, g): (f64, Tait, [Axis<f64>; D], f64),
    (motion, awas): (Box<dyn Motion<D>>, Option<Awas<D>>),
    (damping, relaxation): (Option<DampingZone>, Vec<RelaxationZone>),
) -> BaseBuilder<D, T> {
    let mut gravity = [0.0; D];
    gravity[D - 1] = -g;
    let mut b = SolverBuilder::new(particles, h, eos, domain)
        .gravity(gravity)
        .motion(motion)
        .boundary(BoundaryMethod::Mdbc(Slip::WallVelocity));
    if let Some(z) = damping {
        b = b.damping(z);
    }
    if let Some(a) = awas {
        b = b.awas(a);
    }
    for z in relaxation {
        b = b.relaxation(z);
    }
    b
}

/// The wavemaker motion: a translation along x (piston) or a rotation about the hinge at the
/// bed below the paddle (flap, angle `-atan(X / depth)`, positive displacement into the
/// tank).
fn paddle_motion<const D: usize>(
    kind: PaddleKind,
    signal: &MotionSeries,
    depth: f64,
) -> Result<Box<dyn Motion<D>>, ConfigError> {
    let series = SeriesTranslation::new(signal.clone(), 0)?;
    Ok(match kind {
        PaddleKind::Piston => Box::new(series),
        PaddleKind::Flap => {
            let s2 = series.clone();
            let angle = move |t: f64| -(s2.displacement_at(t) / depth).atan();
            let rate = move |t: f64| {
                let q = series.displacement_at(t) / depth;
                -series.speed_at(t) / depth / (1.0 + q * q)
            };
            Box::new(Rotation::new(0.0, 0.0, angle, rate))
        }
    })
}

impl<T: Real, const D: usize> TankScene<T, D> {
    /// A solver builder holding the particles, gravity, the paddle motion, the damping zone
    /// and mDBC walls with the wall velocity (English et al. 2022's formulation, DualSPHysics's
    /// default `SlipMode = 1`; Nunziata (2025), Table 4.2, uses no-slip, which at this crate's
    /// coarse resolutions drives the density at the paddle-bed corner out of its allowed band
    /// within a few periods, see the note in `cases/default.toml`); choose kernel, viscosity,
    /// diffusion and integrator by the solver type, and adjust the rest on the builder. Takes the
    /// particles and the motion out of the scene (call once; a second call is an error).
    ///
    /// # Errors
    /// [`ConfigError::Invalid`] naming `scene` when called twice.
    pub fn solver_builder<K, V, I, F>(
        &mut self,
    ) -> Result<SolverBuilder<D, K, V, I, F, T>, ConfigError>
    where
        K: Kernel,
        V: Viscosity + Default,
        I: Integrator + Default,
        F: DensityDiffusion + Default,
    {
        self.base_builder().map(SolverBuilder::with_physics)
    }

    /// [`TankScene::solver_builder`] with the default physics types.
    fn base_builder(&mut self) -> Result<BaseBuilder<D, T>, ConfigError> {
        let motion = self.motion.take().ok_or_else(|| ConfigError::Invalid {
            field: "scene".into(),
            reason: "the particles were already handed to a solver".into(),
        })?;
        let particles = std::mem::take(&mut self.particles);
        Ok(tank_builder(
            particles,
            (self.h, self.eos, self.domain, self.g),
            (motion, self.awas.take()),
            (self.damping, self.relaxation.clone()),
        ))
    }

    /// Particle shifting at this tank's spacing with the DualSPHysics defaults (Nunziata
    /// (2025), Table 4.2, runs "shifting full"): pass it to `SolverBuilder::shifting`. Off unless asked
    /// for: it costs about a fifth of a step, and in the scaled study (docs/speed_vs_error.md)
    /// it lowered the wave height at 1.5 wavelengths from 0.91 to 0.76 of the target (the
    /// free-surface treatment zeroes the shift at the surface but not its normal part just
    /// below it).
    ///
    /// # Errors
    /// [`ConfigError`] from [`crate::solver::Shifting::new`].
    pub fn shifting(&self) -> Result<crate::solver::Shifting, ConfigError> {
        crate::solver::Shifting::new(self.dp)
    }

    /// The Airy target elevation phase (rad, convention `a cos(omega t + phi)`) of the design
    /// wave at `x` (m): the paddle signal puts phase 0 at the paddle's target point, so
    /// `phi(x) = -k (x - x_target)`.
    pub fn target_phase(&self, x: f64) -> f64 {
        crate::wave::wrap_phase(-self.wave.k() * (x - self.paddle.x_target()))
    }
}
