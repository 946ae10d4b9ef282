//! The SPH wave tank as a calibration flume ([`crate::calibration::Flume`]).

use super::config::{Drive, WaveTank};
use crate::calibration::{Flume, Record};
use crate::error::ConfigError;
use crate::integrator::Integrator;
use crate::kernel::Kernel;
use crate::physics::{DensityDiffusion, Viscosity};
use crate::probe::GaugeRecorder;
use crate::real::Real;
use crate::solver::{
    BoundaryMethod, PressureGradient, RunStats, Shifting, SimulationError, Solver, VelocityFilter,
};
use crate::wave::{MotionSeries, PaddleConfig};
use std::marker::PhantomData;

/// A [`WaveTank`] run as a black box for the calibration drivers: each [`Flume::run`] builds
/// the tank from still water with the given paddle series, runs the solver
/// `Solver<D, K, V, I, F, T>` (scalar `T`, `f64` unless named) to the end of the series and returns the free-surface elevation at
/// the control point, sampled at the series' spacing. The tank's own drive, gauges and
/// duration are replaced; everything else (geometry, absorber, numerics) is kept.
///
/// ```no_run
/// use sphwave::kernel::WendlandC2;
/// use sphwave::integrator::Symplectic;
/// use sphwave::physics::{Fourtakas, Laminar};
/// use sphwave::tank::{SphFlume, WaveTank};
/// let tank = WaveTank::<2>::regular(0.04, 0.8).unwrap().depth(0.3).unwrap().dp(0.02).unwrap();
/// let flume = SphFlume::<2, WendlandC2, Laminar, Symplectic, Fourtakas>::new(
///     tank, 1.4, Laminar::new(1e-6).unwrap(), Fourtakas::new(0.1).unwrap()).unwrap();
/// ```
pub struct SphFlume<const D: usize, K, V, I, F, T: Real = f64> {
    tank: WaveTank<D>,
    paddle: PaddleConfig,
    viscosity: V,
    diffusion: F,
    boundary: BoundaryMethod,
    pressure_gradient: PressureGradient,
    cfl: f64,
    shifting: Option<Shifting>,
    velocity_filter: Option<VelocityFilter>,
    runs: Vec<RunStats>,
    _types: PhantomData<(K, I, T)>,
}

impl<const D: usize, K, V, I, F, T: Real> SphFlume<D, K, V, I, F, T>
where
    K: Kernel,
    V: Viscosity + Default,
    I: Integrator + Default,
    F: DensityDiffusion + Default,
{
    /// A flume over `tank` with the control point at `control_x` (m from the paddle) and the
    /// given viscosity and density diffusion; mDBC walls with the wall velocity (as
    /// [`crate::tank::TankScene::solver_builder`]) (change with
    /// [`SphFlume::boundary`]), the solver's default CFL number
    /// ([`crate::integrator::DEFAULT_CFL`]; [`SphFlume::cfl`]) and no shifting
    /// ([`SphFlume::shifting`]). The paddle ramp is the tank's ([`WaveTank::ramp_periods`]).
    ///
    /// # Errors
    /// [`ConfigError`] naming `control_x` (inside the tank, before the absorber's end) or a
    /// tank field.
    pub fn new(
        tank: WaveTank<D>,
        control_x: f64,
        viscosity: V,
        diffusion: F,
    ) -> Result<Self, ConfigError> {
        let lambda = tank.design_wave()?.wavelength();
        let tank = tank.gauges(&[control_x / lambda]).map_err(|_| {
            ConfigError::out_of_range("control_x", control_x, "> 0 (m from the paddle)")
        })?;
        // Build once to check the whole configuration and get the resolved depth.
        let scene = tank.build::<f64>()?;
        let paddle = PaddleConfig::new(tank.paddle_kind(), scene.depth, 0.0, control_x)?
            .with_gravity(tank.g)?
            .with_ramp(tank.ramp_periods * tank.period())?;
        Ok(Self {
            tank,
            paddle,
            viscosity,
            diffusion,
            boundary: BoundaryMethod::Mdbc(crate::solver::Slip::WallVelocity),
            pressure_gradient: PressureGradient::Conservative,
            cfl: crate::integrator::DEFAULT_CFL,
            shifting: None,
            velocity_filter: None,
            runs: Vec::new(),
            _types: PhantomData,
        })
    }

    /// The pressure-gradient form of every run (default conservative).
    pub fn pressure_gradient(mut self, form: PressureGradient) -> Self {
        self.pressure_gradient = form;
        self
    }

    /// The boundary method of every run.
    pub fn boundary(mut self, boundary: BoundaryMethod) -> Self {
        self.boundary = boundary;
        self
    }

    /// The CFL number of every run (checked when a run builds its solver, as
    /// [`crate::solver::SolverBuilder::cfl`] does: the error names `cfl`).
    pub fn cfl(mut self, cfl: f64) -> Self {
        self.cfl = cfl;
        self
    }

    /// Particle shifting in every run (`None`: none, the default).
    pub fn shifting(mut self, shifting: Option<Shifting>) -> Self {
        self.shifting = shifting;
        self
    }

    /// The velocity filter of particle noise in every run (`None`: none, the default).
    pub fn velocity_filter(mut self, filter: Option<VelocityFilter>) -> Self {
        self.velocity_filter = filter;
        self
    }

    /// Statistics of the runs so far (particles, steps, wall time).
    pub fn runs(&self) -> &[RunStats] {
        &self.runs
    }

    fn run_series(&mut self, series: &MotionSeries) -> Result<Record, SimulationError> {
        let t = series.time();
        let dt = match (t.first(), t.get(1)) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => {
                return Err(ConfigError::Invalid {
                    field: "paddle".into(),
                    reason: "the paddle series needs at least two increasing samples".into(),
                }
                .into());
            }
        };
        let t_end = t[t.len() - 1];
        let tank = self
            .tank
            .clone()
            .drive(Drive::Series(series.clone()))
            .duration(t_end)?;
        let mut scene = tank.build::<T>()?;
        let b = scene
            .solver_builder::<K, V, I, F>()?
            .viscosity(self.viscosity)
            .diffusion(self.diffusion)
            .boundary(self.boundary)
            .pressure_gradient(self.pressure_gradient)
            .cfl(self.cfl);
        let b = match self.shifting {
            Some(sh) => b.shifting(sh),
            None => b,
        };
        let b = match self.velocity_filter {
            Some(vf) => b.velocity_filter(vf),
            None => b,
        };
        let mut s: Solver<D, K, V, I, F, T> = b.build()?;
        let mut rec = GaugeRecorder::<T, D>::new(dt, scene.depth)?;
        rec.add_surface("control", scene.gauges[0].clone());
        s.run_until(t_end, dt, |s| rec.sample(s))?;
        self.runs.push(*s.stats());
        let eta = rec.column(0).unwrap_or(&[]).to_vec();
        Ok(Record::new(dt, 0.0, eta)?)
    }
}

impl<const D: usize, K, V, I, F, T: Real> Flume for SphFlume<D, K, V, I, F, T>
where
    K: Kernel,
    V: Viscosity + Default,
    I: Integrator + Default,
    F: DensityDiffusion + Default,
{
    type Error = SimulationError;

    fn paddle(&self) -> &PaddleConfig {
        &self.paddle
    }

    fn run(&mut self, paddle: &MotionSeries) -> Result<Record, SimulationError> {
        self.run_series(paddle)
    }
}
