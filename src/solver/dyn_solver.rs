//! The solver behind one object-safe interface, [`DynSolver`], for drivers that serve many
//! physics combinations: a driver written against `&mut dyn DynSolver<T, D>` is compiled once
//! per scalar and dimension instead of once per solver type, and pays one virtual call per
//! step (and per output), none per particle or pair.

use super::{Awas, AwasState, CheckpointError, RunStats, SimulationError, Solver};
use crate::integrator::Integrator;
use crate::kernel::Kernel;
use crate::particles::Particles;
use crate::physics::{DensityDiffusion, Viscosity};
use crate::probe::GaugeRecorder;
use crate::real::Real;
use std::io::{Read, Write};

/// A [`Solver`] of any kernel, viscosity, integrator and diffusion with scalar `T` in `D`
/// dimensions. Each method is the solver's own of the same name.
pub trait DynSolver<T: Real, const D: usize> {
    /// The names of the solver's kernel, viscosity, density diffusion and integrator
    /// ([`Kernel::NAME`], [`Viscosity::NAME`], [`DensityDiffusion::NAME`],
    /// [`Integrator::NAME`]), in that order.
    fn physics(&self) -> [&'static str; 4];
    /// [`Solver::particles`].
    fn particles(&self) -> &Particles<T, D>;
    /// [`Solver::time`].
    fn time(&self) -> f64;
    /// [`Solver::stats`].
    fn stats(&self) -> &RunStats;
    /// [`Solver::awas`].
    fn awas(&self) -> Option<(&Awas<D>, &AwasState)>;
    /// [`Solver::rank`].
    fn rank(&self) -> Option<(usize, usize)>;
    /// [`Solver::owned_particles_into`].
    fn owned_particles_into(&self, out: &mut Particles<T, D>);
    /// [`Solver::gather`].
    fn gather(&self, p: &Particles<T, D>) -> Option<Particles<T, D>>;
    /// [`Solver::particle_totals`].
    fn particle_totals(&self) -> (usize, usize);
    /// [`Solver::particle_steps_total`].
    fn particle_steps_total(&self) -> u64;
    /// [`Solver::stats_total`].
    fn stats_total(&self) -> RunStats;
    /// Samples every gauge of `rec` at the current state ([`GaugeRecorder::sample`]).
    fn sample(&self, rec: &mut GaugeRecorder<T, D>);
    /// [`Solver::save_state`].
    ///
    /// # Errors
    /// As [`Solver::save_state`].
    fn save_state(&self, w: &mut dyn Write) -> Result<(), CheckpointError>;
    /// [`Solver::load_state`].
    ///
    /// # Errors
    /// As [`Solver::load_state`].
    fn load_state(&mut self, r: &mut dyn Read) -> Result<(), CheckpointError>;
    /// [`Solver::continue_until_or_stop`], the observer seeing the solver through this
    /// interface.
    ///
    /// # Errors
    /// As [`Solver::continue_until_or_stop`].
    fn continue_until_or_stop(
        &mut self,
        t_end: f64,
        output_interval: f64,
        origin: f64,
        stop: &mut dyn FnMut() -> bool,
        observer: &mut dyn FnMut(&dyn DynSolver<T, D>),
    ) -> Result<bool, SimulationError>;
}

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    DynSolver<T, D> for Solver<D, K, V, I, F, T>
{
    fn physics(&self) -> [&'static str; 4] {
        [K::NAME, V::NAME, F::NAME, I::NAME]
    }

    fn particles(&self) -> &Particles<T, D> {
        Solver::particles(self)
    }

    fn time(&self) -> f64 {
        Solver::time(self)
    }

    fn stats(&self) -> &RunStats {
        Solver::stats(self)
    }

    fn awas(&self) -> Option<(&Awas<D>, &AwasState)> {
        Solver::awas(self)
    }

    fn rank(&self) -> Option<(usize, usize)> {
        Solver::rank(self)
    }

    fn owned_particles_into(&self, out: &mut Particles<T, D>) {
        Solver::owned_particles_into(self, out);
    }

    fn gather(&self, p: &Particles<T, D>) -> Option<Particles<T, D>> {
        Solver::gather(self, p)
    }

    fn particle_totals(&self) -> (usize, usize) {
        Solver::particle_totals(self)
    }

    fn particle_steps_total(&self) -> u64 {
        Solver::particle_steps_total(self)
    }

    fn stats_total(&self) -> RunStats {
        Solver::stats_total(self)
    }

    fn sample(&self, rec: &mut GaugeRecorder<T, D>) {
        rec.sample(self);
    }

    fn save_state(&self, mut w: &mut dyn Write) -> Result<(), CheckpointError> {
        Solver::save_state(self, &mut w)
    }

    fn load_state(&mut self, mut r: &mut dyn Read) -> Result<(), CheckpointError> {
        Solver::load_state(self, &mut r)
    }

    fn continue_until_or_stop(
        &mut self,
        t_end: f64,
        output_interval: f64,
        origin: f64,
        stop: &mut dyn FnMut() -> bool,
        observer: &mut dyn FnMut(&dyn DynSolver<T, D>),
    ) -> Result<bool, SimulationError> {
        Solver::continue_until_or_stop(self, t_end, output_interval, origin, stop, |s| observer(s))
    }
}
