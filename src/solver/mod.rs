//! The generic WCSPH solver.
//!
//! `Solver<D, K, V, I, F, T>`: dimension `D`, kernel `K`, viscosity `V`, integrator `I`,
//! density diffusion `F`, scalar `T`. Every choice is resolved at compile time; the pair loop
//! (`solver/interaction.rs`) is one fused, monomorphised function. Build one with [`SolverBuilder`];
//! [`presets`] names the common combinations.
//!
//! Conventions: the last axis is vertical (y in 2D, z in 3D); gravity is a vector.
//!
//! Particle shifting (Lind et al. 2012; [`Shifting`], off by default) is a separate
//! gather-only pass at the end of each step, after the integrator (see
//! [`Solver::apply_shifting`]); without it no shifting code runs and no buffer exists.
//!
//! Blow-up policy: after every step each particle is checked (position and velocity finite,
//! density finite and inside the band, 700-1300 kg/m^3 by default as DualSPHysics's
//! `RhopOutMin/Max`, fluid inside a bounded domain). Unlike DualSPHysics, which excludes such
//! particles and goes on, the run **stops** with [`SimulationError::BlowUp`] naming the step,
//! the time, the particle's original index and the quantity: a wave tank that silently loses
//! particles gives wrong answers, and a run that stops says so.

mod awas;
mod boundary;
mod builder;
mod busy_pool;
mod checkpoint;
mod common;
mod damping;
mod dyn_solver;
mod energy;
mod gauge_source;
mod interaction;
mod motion;
mod partition;
mod passes;
pub mod presets;
mod pressure_gradient;
mod relaxation;
mod shifting;
mod simd;
mod stats;
mod transpose;
mod velocity_filter;

pub use crate::error::{BlowUpQuantity, SimulationError};
pub use awas::{Awas, AwasState};
pub use boundary::{
    BoundaryMethod, MDBC_CONDITION_LIMIT, MDBC_DETERMINANT_LIMIT, MDBC_KERNEL_SUM_LIMIT, Slip,
};
pub use builder::{BaseBuilder, DEFAULT_SKIN, SolverBuilder};
pub use checkpoint::{CHECKPOINT_FORMAT_VERSION, CHECKPOINT_MAGIC, CheckpointError};
pub use damping::DampingZone;
pub use dyn_solver::DynSolver;
pub use energy::{Energy, EnergyRates};
pub use motion::{ACCELERATION_STEP, Motion, Rotation, SeriesTranslation, Translation};
pub use pressure_gradient::{CORRECTED_MIN_DETERMINANT, CORRECTED_MIN_SHEPARD, PressureGradient};
pub use relaxation::{RelaxationWeight, RelaxationZone};
pub use shifting::{ShiftMode, Shifting, SurfaceTreatment};
pub use simd::{SimdPath, set_baseline_simd_only, set_simd_path, simd_path};
pub use stats::{PhaseTimes, RunStats};
pub use velocity_filter::VelocityFilter;

use crate::dim::Vector;
use crate::integrator::Symplectic;
use crate::integrator::{
    Evaluation, Integrator, IntegratorState, StateArray, StateArrayMut, StepView, Stepper,
};
use crate::kernel::{Kernel, KernelContext, WendlandC2};
use crate::neighbours::{Axis, BoundaryNeighbours, NeighbourList};
use crate::particles::{ParticleKind, Particles};
use crate::physics::{Artificial, DensityDiffusion, Fourtakas, Tait, Viscosity};
use crate::real::Real;
use common::Common;
use rayon::prelude::*;
use std::time::Instant;

/// A WCSPH simulation: particles, neighbour grid, physics options, time.
pub struct Solver<
    const D: usize,
    K: Kernel = WendlandC2,
    V: Viscosity = Artificial,
    I: Integrator = Symplectic,
    F: DensityDiffusion = Fourtakas,
    T: Real = f64,
> {
    kernel: KernelContext<T, K, D>,
    visc: V,
    diff: F,
    integrator: I,
    /// The integrator's per-particle state, indexed like the particles.
    istate: I::State<T, D>,
    /// Everything else: the particles, buffers, grid, lists, options and time.
    c: Common<T, D>,
}

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    Solver<D, K, V, I, F, T>
{
    /// Advances one time step; returns the step taken (s).
    pub fn step(&mut self) -> Result<f64, SimulationError> {
        self.step_until(f64::INFINITY)
    }

    fn step_until(&mut self, t_limit: f64) -> Result<f64, SimulationError> {
        // The step runs on a worker of the current rayon pool (the global one when called
        // from outside any pool), its parallel loops forking and joining inside the pool
        // with the other workers kept awake (`busy_pool`).
        busy_pool::run_with_helpers(|| self.step_in_pool(t_limit))
    }

    fn step_in_pool(&mut self, t_limit: f64) -> Result<f64, SimulationError> {
        let start = Instant::now();
        let rates_before = self.c.rates_s;
        let t_before = self.c.time;
        self.update_awas();
        let mut integ = self.integrator.clone();
        let dt = integ.advance(self, t_limit);
        self.integrator = integ;
        let dt = dt?;
        let shortened = t_limit - t_before <= dt * (1.0 + 1e-9);
        if dt < self.c.dt_min && !shortened {
            return Err(SimulationError::TimeStepTooSmall {
                step: self.c.stats.steps + 1,
                time: self.c.time,
                dt,
                dt_min: self.c.dt_min,
            });
        }
        let t1 = Instant::now();
        // Everything in `advance` but the rate evaluations is the integrator's.
        self.c.stats.phases.integrate +=
            (t1 - start).as_secs_f64() - (self.c.rates_s - rates_before);
        if self.c.shifting.is_some() {
            self.apply_shifting(dt);
        }
        // After every `interval`-th step (the step count is part of the checkpoint, so a
        // resumed run filters at the same steps).
        if let Some(f) = &self.c.velocity_filter
            && (self.c.stats.steps + 1).is_multiple_of(f.config.interval())
        {
            self.apply_velocity_filter(dt);
        }
        let t2 = Instant::now();
        self.c.stats.phases.shifting += (t2 - t1).as_secs_f64();
        self.apply_damping(dt);
        self.apply_relaxation(dt);
        self.wrap_periodic();
        // A decomposition's copies: the owners' state at the end of the step.
        partition::refresh_state(&mut self.c);
        self.c.time += dt;
        self.c.stats.steps += 1;
        self.c.stats.particle_steps += match self.c.dist.as_deref() {
            Some(part) => part.owned_count() as u64,
            None => self.c.particles.len() as u64,
        };
        self.c.stats.dt_min = if self.c.stats.steps == 1 {
            dt
        } else {
            self.c.stats.dt_min.min(dt)
        };
        self.c.stats.dt_max = self.c.stats.dt_max.max(dt);
        let t3 = Instant::now();
        self.c.stats.phases.damping += (t3 - t2).as_secs_f64();
        let checked = self.check();
        let end = Instant::now();
        self.c.stats.phases.check += (end - t3).as_secs_f64();
        self.c.stats.wall_s += (end - start).as_secs_f64();
        checked?;
        Ok(dt)
    }

    /// Runs until time `t_end` (s), calling `observer` at t = now and then every
    /// `output_interval` (s): steps are shortened to land exactly on the output times, so the
    /// observer sees the state at those times whatever the variable time step.
    pub fn run_until<O: FnMut(&Self)>(
        &mut self,
        t_end: f64,
        output_interval: f64,
        mut observer: O,
    ) -> Result<(), SimulationError> {
        crate::error::require_positive("output_interval", output_interval)?;
        if !t_end.is_finite() {
            return Err(crate::error::ConfigError::out_of_range("t_end", t_end, "finite").into());
        }
        observer(self);
        let t0 = self.c.time;
        self.output_loop(t_end, output_interval, t0, 1, || false, observer)
            .map(|_| ())
    }

    /// Continues a run of [`Solver::run_until`] that started at `origin` (s), for instance
    /// after [`Solver::load_state`]: runs until `t_end` (s) and calls `observer` at the output
    /// times `origin + k output_interval` after the current time, and at `t_end` (not at the
    /// current time: that output was the last one before the checkpoint). The steps are
    /// those of the uninterrupted run, so a run checkpointed at an output time and continued
    /// gives the same states bit for bit.
    ///
    /// # Errors
    /// As [`Solver::run_until`]; also `origin` not finite or after the current time.
    pub fn continue_until<O: FnMut(&Self)>(
        &mut self,
        t_end: f64,
        output_interval: f64,
        origin: f64,
        observer: O,
    ) -> Result<(), SimulationError> {
        self.continue_until_or_stop(t_end, output_interval, origin, || false, observer)
            .map(|_| ())
    }

    /// As [`Solver::continue_until`], asking `stop` before each step: when it answers true
    /// the run stops there, between two steps (after the observer if at an output time), and
    /// `Ok(false)` is returned; `Ok(true)` once `t_end` is reached. A checkpoint of the
    /// stopped state, resumed with [`Solver::continue_until`] and the same `origin`, gives
    /// the states of the uninterrupted run bit for bit.
    ///
    /// # Errors
    /// As [`Solver::continue_until`].
    pub fn continue_until_or_stop<O: FnMut(&Self), S: FnMut() -> bool>(
        &mut self,
        t_end: f64,
        output_interval: f64,
        origin: f64,
        stop: S,
        observer: O,
    ) -> Result<bool, SimulationError> {
        crate::error::require_positive("output_interval", output_interval)?;
        if !t_end.is_finite() {
            return Err(crate::error::ConfigError::out_of_range("t_end", t_end, "finite").into());
        }
        if !(origin.is_finite() && origin <= self.c.time) {
            return Err(crate::error::ConfigError::out_of_range(
                "origin",
                origin,
                format!("finite and <= the current time {} s", self.c.time),
            )
            .into());
        }
        let tol = 1e-12 * output_interval.max(t_end.abs());
        // The first output time after now (the current time is normally an output time).
        let mut k = ((self.c.time - origin) / output_interval).round().max(0.0) as u64;
        while origin + k as f64 * output_interval <= self.c.time + tol {
            k += 1;
        }
        self.output_loop(t_end, output_interval, origin, k, stop, observer)
    }

    /// The loop of [`Solver::run_until`] from output `k` on (output times `t0 + k interval`),
    /// asking `stop` before each step; false when stopped.
    fn output_loop<O: FnMut(&Self), S: FnMut() -> bool>(
        &mut self,
        t_end: f64,
        output_interval: f64,
        t0: f64,
        mut k: u64,
        mut stop: S,
        mut observer: O,
    ) -> Result<bool, SimulationError> {
        let tol = 1e-12 * output_interval.max(t_end.abs());
        while self.c.time < t_end - tol {
            let t_next = (t0 + k as f64 * output_interval).min(t_end);
            while self.c.time < t_next - tol {
                let mut stopping = stop();
                if let Some(part) = self.c.dist.as_deref_mut() {
                    // Every rank stops at the same step when any is asked to.
                    stopping =
                        crate::distributed::any(part.comm.as_ref(), stopping, &mut part.scratch);
                }
                if stopping {
                    return Ok(false);
                }
                self.step_until(t_next)?;
            }
            // Land exactly on the output time (remove round-off of the sum of steps).
            self.c.time = t_next;
            observer(self);
            k += 1;
        }
        Ok(true)
    }

    /// The particles (in the current sort order; `id` gives the original index).
    pub fn particles(&self) -> &Particles<T, D> {
        &self.c.particles
    }

    /// The integrator's per-particle state (in the particles' order).
    pub fn integrator_state(&self) -> &I::State<T, D> {
        &self.istate
    }

    /// Mutable access to the particles, e.g. to set initial velocities. Changing their number
    /// is not allowed (rate buffers are sized at build).
    pub fn particles_mut(&mut self) -> &mut Particles<T, D> {
        &mut self.c.particles
    }

    /// The domain (bounded or periodic axes, m).
    pub fn domain(&self) -> &[Axis<T>; D] {
        &self.c.domain
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.c.time
    }

    /// Run statistics.
    pub fn stats(&self) -> &RunStats {
        &self.c.stats
    }

    /// The kernel context (smoothing length, support).
    pub fn kernel(&self) -> &KernelContext<T, K, D> {
        &self.kernel
    }

    /// The equation of state.
    pub fn eos(&self) -> &Tait {
        &self.c.eos
    }

    /// Gravity (m/s^2).
    pub fn gravity(&self) -> Vector<T, D> {
        self.c.gravity
    }

    /// The interaction accelerations of the last pass (without gravity, m/s^2), per particle.
    pub fn accelerations(&self) -> &[Vector<T, D>] {
        &self.c.acc
    }

    /// The density rates of the last pass (kg/m^3/s), per particle.
    pub fn density_rates(&self) -> &[T] {
        &self.c.drho
    }

    /// Active absorption's set-up and state (`None` without it).
    pub fn awas(&self) -> Option<(&Awas<D>, &AwasState)> {
        self.c.awas.as_ref().map(|(a, s)| (a, s))
    }

    /// The free-surface elevation (m) at `gauge` for the current state (see
    /// [`crate::probe::SurfaceGauge::measure`]); rebuilds the neighbour grid on the current
    /// positions (no re-sort, no allocation).
    pub fn surface_elevation(&mut self, gauge: &crate::probe::SurfaceGauge<D>) -> Option<f64> {
        self.c.cells.build(&self.c.particles.pos);
        gauge.measure(&self.c.particles, &self.kernel, &self.c.cells)
    }

    /// Active absorption: measures the elevation in front of the paddle at the start of the
    /// step and sets the correction velocity held over it ([`AwasState::update`]).
    fn update_awas(&mut self) {
        let Some((a, s)) = &self.c.awas else {
            return;
        };
        let t = self.c.time;
        let m = a.motion() as usize;
        let mut face = Vector::<f64, D>::zeros();
        face[0] = a.face_x();
        face[D - 1] = a.swl();
        let base = self.c.motions[m].position(&face, t)[0] - a.face_x();
        let gauge = a.gauge_at(base + s.offset_at(t));
        let swl = a.swl();
        // A split run: the rank whose slab holds the gauge measures, every rank uses it.
        let x = gauge.horizontal()[0];
        let mine = crate::probe::GaugeSource::measures_at(self, x);
        let mut eta = if mine {
            self.surface_elevation(&gauge).map(|z| z - swl)
        } else {
            None
        };
        if let Some(part) = self.c.dist.as_deref_mut() {
            let local = [f64::from(u8::from(mine)), eta.unwrap_or(f64::NAN)];
            part.comm.all_gather(&local, &mut part.scratch);
            eta = part
                .scratch
                .chunks_exact(2)
                .find(|r| r[0] != 0.0)
                .map(|r| r[1])
                .filter(|v| !v.is_nan());
        }
        if let Some((a, s)) = self.c.awas.as_mut() {
            s.update(a, t, eta);
        }
    }

    /// Computes pressures and rates at the current state without advancing (re-sorts and
    /// rebuilds the neighbour lists where the particles have moved more than half the skin).
    pub fn evaluate_rates(&mut self) -> Result<(), SimulationError> {
        self.compute_rates(Evaluation::StepStart)
    }

    /// Bytes held by the solver's per-particle state and work buffers: the particle arrays,
    /// the rate buffers, the packed records, the cell grid, the particle and ghost-node
    /// neighbour lists, the mDBC, shifting and corrected-pressure-gradient buffers
    /// (capacities, not lengths).
    pub fn memory_bytes(&self) -> usize {
        fn b<X>(v: &Vec<X>) -> usize {
            v.capacity() * std::mem::size_of::<X>()
        }
        let p = &self.c.particles;
        let particles = b(&p.pos)
            + b(&p.vel)
            + b(&p.rho)
            + b(&p.press)
            + b(&p.mass)
            + b(&p.kind)
            + b(&p.id)
            + b(&p.motion)
            + b(&p.pos_ref)
            + b(&p.normal)
            + b(&p.normal_ref);
        let mut state = 0;
        self.istate.arrays(&mut |a| {
            state += match a {
                StateArray::Vectors(v) => b(v),
                StateArray::Scalars(v) => b(v),
            }
        });
        let rates = b(&self.c.acc) + b(&self.c.drho) + b(&self.c.visc_dt) + b(&self.c.pairs);
        let mdbc =
            b(&self.c.mdbc_rho) + b(&self.c.vel_int) + b(&self.c.ghost_pos) + b(&self.c.mdbc_on);
        let shifting = self.c.shifting.as_ref().map_or(0, |s| s.bytes())
            + self.c.velocity_filter.as_ref().map_or(0, |f| f.bytes());
        particles
            + state
            + rates
            + b(&self.c.rec)
            + b(&self.c.shepard)
            + mdbc
            + shifting
            + self.c.scratch.bytes()
            + self.c.cells.bytes()
            + self.c.list.bytes()
            + self.c.ghosts.bytes()
    }

    /// The Verlet neighbour lists of the pair loop (see [`NeighbourList`]).
    pub fn neighbour_list(&self) -> &NeighbourList<T, D> {
        &self.c.list
    }

    /// Re-sorts the particles by cell (neighbours contiguous in memory) and rebuilds the cell
    /// grid and the neighbour lists on the current positions.
    fn rebuild_neighbours(&mut self) {
        if let Some(part) = self.c.dist.as_deref_mut() {
            // A decomposition's re-sort: particles to their (new) owners, fresh copies.
            let cells = &self.c.cells;
            let istate = &mut self.istate;
            part.redistribute(
                &mut self.c.particles,
                &mut |f| istate.arrays_mut(f),
                &|x| cells.column_of(x),
                &self.c.pairs,
            );
            partition::resize_buffers(&mut self.c);
        }
        let p = &self.c.particles;
        self.c.cells.build_by_key(&p.pos, &p.id);
        let order = self.c.cells.order();
        self.c.particles.permute(order, &mut self.c.scratch);
        let scratch = &mut self.c.scratch;
        self.istate.arrays_mut(&mut |a| match a {
            StateArrayMut::Vectors(v) => scratch.permute_vectors(v, order),
            StateArrayMut::Scalars(v) => scratch.permute_scalars(v, order),
        });
        if let Some(part) = self.c.dist.as_deref_mut() {
            part.permute_owned(order);
            let cells = &self.c.cells;
            part.set_routes(&self.c.particles, &|x| cells.column_of(x));
        }
        self.c.cells.mark_reordered();
        let owned: &[bool] = self.c.dist.as_deref().map_or(&[], |d| &d.owned);
        let bound = if self.c.boundary == BoundaryMethod::Dbc {
            BoundaryNeighbours::FluidOnly
        } else {
            BoundaryNeighbours::None
        };
        let p = &self.c.particles;
        self.c
            .list
            .build_owned(&self.c.cells, &p.pos, &p.kind, bound, owned);
        if matches!(self.c.boundary, BoundaryMethod::Mdbc(_)) {
            boundary::ghost_positions(p, &self.c.domain, &mut self.c.ghost_pos);
            let (cells, g) = (&self.c.cells, &self.c.ghost_pos);
            self.c
                .ghosts
                .build_ghosts_owned(cells, g, &p.pos, &p.kind, owned);
        }
        self.c.stats.neighbour_builds += 1;
    }

    /// The shifting options, if shifting is on.
    pub fn shifting(&self) -> Option<&Shifting> {
        self.c.shifting.as_ref().map(|s| &s.config)
    }

    /// The displacement (m) each particle received from the last shifting pass, in the
    /// current particle order (valid until the next step re-sorts); zero for boundary
    /// particles; empty when shifting is off.
    pub fn shift_displacements(&self) -> &[Vector<T, D>] {
        self.c.shifting.as_ref().map_or(&[], |s| &s.shift)
    }

    /// The position divergence `div r_a = -sum_b (m_b/rho_b) r_ab . grad_a W_ab` of the last
    /// shifting pass (about the dimension inside the fluid, about half of it at a free
    /// surface), in the current particle order; zero for boundary particles; empty when
    /// shifting is off.
    pub fn position_divergence(&self) -> &[T] {
        self.c.shifting.as_ref().map_or(&[], |s| &s.div_r)
    }

    /// One particle-shifting pass for a step of `dt` (s) at the current state (see
    /// [`Shifting`]): computes `grad C` and `div r` of every fluid particle and displaces the
    /// fluid particles. Only positions change; no re-sort, no allocation. Does nothing when
    /// shifting is off. The sums run over the pair loop's neighbour lists, in vector lanes,
    /// while the lists still hold every neighbour (no particle has moved more than half the
    /// skin since their build); otherwise (a fresh solver, or a step at which the lists are
    /// due for a rebuild) over the neighbour grid rebuilt on the current positions. The
    /// choice is exact, so it does not depend on the thread count.
    ///
    /// Each step calls it once, after the integrator has finished (positions and
    /// velocities at `t^(n+1)`, moving boundaries at their `t^(n+1)` place) and before the
    /// damping zones. Why there, and not inside the integrators: it then works alike for
    /// every [`Integrator`] (Symplectic: after the corrector's position update, where
    /// DualSPHysics applies it; Verlet: after the step), the pair loop is left as it is, and a
    /// run without shifting pays one `Option` test per step.
    pub fn apply_shifting(&mut self, dt: f64) {
        if self.c.shifting.is_none() {
            return;
        }
        let stale = self.prepare_neighbours();
        let c = &mut self.c;
        let around = shifting::Around::of(stale, &c.cells, &c.list);
        let Some(state) = c.shifting.as_mut() else {
            return;
        };
        let dist = &mut c.dist;
        state.apply(&self.kernel, around, &mut c.particles, dt, &mut |normal| {
            if let Some(part) = dist.as_deref_mut() {
                partition::refresh_vectors(part, normal);
            }
        });
    }

    /// Readies the neighbours of a pass between steps (shifting, the velocity filter):
    /// refreshes a split run's copies with the owners' state after the integrator, wraps the
    /// positions into the periodic box (the grid needs them there: `CellList`), and returns
    /// whether the pair loop's lists are stale for the current positions, in which case the
    /// cell grid has been built on them. The check is exact, so the choice does not depend on
    /// threads, nor, decided over the ranks of a split run, on the ranks. The lists are not
    /// rebuilt here: the pair loop rebuilds them at its next evaluation.
    fn prepare_neighbours(&mut self) -> bool {
        partition::refresh_state(&mut self.c);
        let dom = self.c.domain;
        wrap_positions(&mut self.c.particles.pos, &dom);
        let mut stale = self.c.list.needs_rebuild(&self.c.particles.pos);
        if let Some(part) = self.c.dist.as_deref_mut() {
            stale = crate::distributed::any(part.comm.as_ref(), stale, &mut part.scratch);
        }
        if stale {
            self.c.cells.build(&self.c.particles.pos);
        }
        stale
    }

    /// The velocity filter's setting, if it is on.
    pub fn velocity_filter(&self) -> Option<&VelocityFilter> {
        self.c.velocity_filter.as_ref().map(|f| &f.config)
    }

    /// One pass of the velocity filter of particle noise at the current state, standing for
    /// [`VelocityFilter::interval`] steps of `dt` (s) ([`VelocityFilter`]); nothing when the
    /// filter is off. A step calls it after every `interval`-th step, after shifting and
    /// before the damping zones; its neighbours are found as
    /// [`Solver::apply_shifting`] finds them (the pair loop's lists while they hold every
    /// neighbour, else a grid on the current positions), so the result does not depend on
    /// the thread count.
    pub fn apply_velocity_filter(&mut self, dt: f64) {
        if self.c.velocity_filter.is_none() {
            return;
        }
        let stale = self.prepare_neighbours();
        let c = &mut self.c;
        let around = shifting::Around::of(stale, &c.cells, &c.list);
        let Some(state) = c.velocity_filter.as_mut() else {
            return;
        };
        let dist = &mut c.dist;
        state.apply(&self.kernel, around, &mut c.particles, dt, &mut |v| {
            if let Some(part) = dist.as_deref_mut() {
                partition::refresh_vectors(part, v);
            }
        });
    }

    /// Relaxes fluid velocities inside the damping zones after a step of `dt` (s).
    fn apply_damping(&mut self, dt: f64) {
        if self.c.damping.is_empty() {
            return;
        }
        passes::damp(&mut self.c.particles, &self.c.damping, dt);
    }

    /// Relaxes fluid velocities inside the relaxation zones after a step of `dt` (s) that
    /// ends at `self.c.time + dt` (see [`RelaxationZone`]).
    fn apply_relaxation(&mut self, dt: f64) {
        if self.c.relaxation.is_empty() {
            return;
        }
        passes::relax(
            &mut self.c.particles,
            &self.c.relaxation,
            self.c.time + dt,
            dt,
        );
    }

    fn wrap_periodic(&mut self) {
        let dom = self.c.domain;
        wrap_positions(&mut self.c.particles.pos, &dom);
    }

    /// The post-step checks; the first offending particle (lowest index) is reported. In a
    /// decomposition every rank reports the same one: the lowest id of the first offenders
    /// of the ranks.
    fn check(&mut self) -> Result<(), SimulationError> {
        let p = &self.c.particles;
        let bad = passes::first_bad(p, self.c.density_band, &self.c.domain);
        let mut bad = bad.map(|(i, q, v)| (p.id[i], p.kind[i], q, v));
        if let Some(part) = self.c.dist.as_deref_mut() {
            bad = partition::first_bad_of_all(part, bad);
        }
        match bad {
            None => Ok(()),
            Some((id, kind, quantity, value)) => Err(self.blow_up(id, kind, quantity, value)),
        }
    }

    #[cold]
    fn blow_up(
        &self,
        particle: u32,
        kind: ParticleKind,
        quantity: BlowUpQuantity,
        value: f64,
    ) -> SimulationError {
        SimulationError::BlowUp {
            step: self.c.stats.steps,
            time: self.c.time,
            particle,
            kind: match kind {
                ParticleKind::Fluid => "fluid",
                ParticleKind::FixedBoundary => "fixed boundary",
                ParticleKind::MovingBoundary => "moving boundary",
            },
            quantity,
            value,
        }
    }

    /// Splits the run over the ranks of `comm`: every rank must hold the same solver (built
    /// from the same case), and calls this once, before stepping. The tank is cut along x
    /// into slabs of whole cell columns balanced by particle count (by work, particles weighted
    /// by their pair counts, at later re-sorts); this rank keeps the
    /// particles of its slab and, from then on, copies of its neighbours' particles within
    /// one search of its slab (see [`crate::distributed`]). Every step then gives each rank's
    /// own particles the state, bit for bit, that a single process gives them; the slabs
    /// are rebalanced at a re-sort when the largest holds 10 % more work (particles weighted
    /// by their pair counts) than the mean.
    /// [`Solver::gather_particles`] collects the particles on rank 0.
    ///
    /// # Errors
    /// A periodic x axis (slabs along a periodic axis are not supported); a solver already
    /// distributed.
    pub fn distribute(
        &mut self,
        comm: Box<dyn crate::distributed::Communicator>,
    ) -> Result<(), crate::error::ConfigError> {
        use crate::error::ConfigError;
        if self.c.dist.is_some() {
            return Err(ConfigError::invalid(
                "distribute",
                "the solver is distributed already",
            ));
        }
        if matches!(self.c.domain[0], Axis::Periodic { .. }) {
            return Err(ConfigError::invalid(
                "domain.x",
                "periodic along x: slabs are cut along x, which must be bounded",
            ));
        }
        let cells = &self.c.cells;
        let column = |x: &Vector<T, D>| cells.column_of(x);
        // Each rank's halo (set at every re-sort): the columns a search reaches, plus those
        // between its boundary particles and their mDBC ghost nodes.
        let p = &self.c.particles;
        let columns = cells.cells_per_axis()[0];
        let search = cells.search_cells();
        let mut part = partition::Partition::new(comm, p, columns, &column, search);
        let istate = &mut self.istate;
        part.drop_copies(&mut self.c.particles, &mut |f| istate.arrays_mut(f));
        self.c.dist = Some(Box::new(part));
        // The halo now, so that the state before the first step is complete too (the first
        // evaluation then finds the lists fresh, sorted as it would sort them).
        self.rebuild_neighbours();
        Ok(())
    }

    /// A split run's slab on this rank: its cell columns along x (of the grid's
    /// `cells_per_axis()[0]`), the copies it holds, and how many times the slabs were
    /// rebalanced so far; `None` when the run is not split.
    pub fn slab(&self) -> Option<SlabInfo> {
        self.c.dist.as_deref().map(|d| {
            let (columns, of) = d.slab();
            SlabInfo {
                columns,
                of,
                halo_columns: d.halo_columns(),
                copies: d.copies().len(),
                rebalances: d.rebalances,
            }
        })
    }

    /// This process's rank and the number of ranks of a run split by
    /// [`Solver::distribute`] (`None` when it is not).
    pub fn rank(&self) -> Option<(usize, usize)> {
        self.c
            .dist
            .as_deref()
            .map(|d| (d.comm.rank(), d.comm.size()))
    }

    /// Every rank's own particles, collected on rank 0 in id order (positions, velocities,
    /// densities and the rest; pressures as the last evaluation left them): `Some` on rank
    /// 0, `None` on the others; every rank must call it. Without a decomposition, a copy of
    /// the particles in id order.
    pub fn gather_particles(&self) -> Option<Particles<T, D>> {
        let mut own = Particles::new();
        self.owned_particles_into(&mut own);
        self.gather(&own)
    }

    /// Copies this rank's own particles (all of them without a decomposition) into `out`,
    /// whose buffers are reused.
    pub fn owned_particles_into(&self, out: &mut Particles<T, D>) {
        let owned: &[bool] = self.c.dist.as_deref().map_or(&[], |d| &d.owned);
        partition::owned_into(&self.c.particles, owned, out);
    }

    /// Every rank's `p` (for instance its [`Solver::owned_particles_into`] at some earlier
    /// time), collected on rank 0 in id order: `Some` on rank 0, `None` on the others;
    /// every rank must call it. Without a decomposition, `p` in id order.
    pub fn gather(&self, p: &Particles<T, D>) -> Option<Particles<T, D>> {
        match self.c.dist.as_deref() {
            Some(part) => partition::gather_set(part.comm.as_ref(), p),
            None => Some(partition::sorted_by_id(p)),
        }
    }

    /// The particles of the whole run, and its fluid particles, over every rank (every rank
    /// must call it in a split run).
    pub fn particle_totals(&self) -> (usize, usize) {
        let p = &self.c.particles;
        let Some(part) = self.c.dist.as_deref() else {
            return (p.len(), p.fluid_count());
        };
        let fluid = (0..p.len())
            .filter(|&i| part.owned[i] && p.kind[i].is_fluid())
            .count();
        let mut sum = Vec::new();
        let local = [part.owned_count() as f64, fluid as f64];
        crate::distributed::all_sum(part.comm.as_ref(), &local, &mut sum);
        (sum[0] as usize, sum[1] as usize)
    }

    /// The particle-steps of the run so far over every rank (each rank counts its own
    /// particles; every rank must call it in a split run).
    pub fn particle_steps_total(&self) -> u64 {
        let own = self.c.stats.particle_steps;
        let Some(part) = self.c.dist.as_deref() else {
            return own;
        };
        let mut sum = Vec::new();
        crate::distributed::all_sum(part.comm.as_ref(), &[own as f64], &mut sum);
        sum[0] as u64
    }

    /// The run's statistics over every rank of a split run (a collective call: every rank
    /// calls it at the same point); in one process, [`Solver::stats`].
    ///
    /// Counts of work done per particle (`particle_steps`, `pair_interactions`) are summed
    /// over the ranks: each rank counts its own particles only, so the sums are the counts
    /// of the same run in one process. The decisions taken over all ranks (`steps`,
    /// `interaction_passes`, `neighbour_builds`, `dt_min`, `dt_max`) are every rank's.
    /// `wall_s` and `phases` are those of the slowest rank (the largest `wall_s`; the lowest
    /// rank of a tie), whose phases still add up to its `wall_s`.
    pub fn stats_total(&self) -> RunStats {
        let own = self.c.stats;
        let Some(part) = self.c.dist.as_deref() else {
            return own;
        };
        let p = own.phases;
        let local = [
            own.particle_steps as f64,
            own.pair_interactions as f64,
            own.wall_s,
            p.neighbours,
            p.mdbc,
            p.pack,
            p.pairs,
            p.integrate,
            p.shifting,
            p.damping,
            p.check,
        ];
        let n = local.len();
        let mut all = Vec::with_capacity(n * part.comm.size());
        part.comm.all_gather(&local, &mut all);
        let ranks = all.len() / n;
        let rank = |r: usize| &all[r * n..(r + 1) * n];
        let slowest = (1..ranks).fold(0, |m, r| if rank(r)[2] > rank(m)[2] { r } else { m });
        // Integer counts below 2^53 cross as f64 exactly.
        let sum = |k: usize| (0..ranks).map(|r| rank(r)[k] as u64).sum::<u64>();
        let w = rank(slowest);
        RunStats {
            particle_steps: sum(0),
            pair_interactions: sum(1),
            wall_s: w[2],
            phases: PhaseTimes {
                neighbours: w[3],
                mdbc: w[4],
                pack: w[5],
                pairs: w[6],
                integrate: w[7],
                shifting: w[8],
                damping: w[9],
                check: w[10],
            },
            ..own
        }
    }
}

/// One rank's slab of a split run ([`Solver::slab`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlabInfo {
    /// The rank's cell columns along x.
    pub columns: std::ops::Range<usize>,
    /// The grid's columns along x.
    pub of: usize,
    /// The columns of copies on either side of the slab: the search's, plus (for a slab
    /// with mDBC walls) those between its wall particles and their ghost nodes and one more.
    pub halo_columns: usize,
    /// The copies of other ranks' particles the rank holds (its halo).
    pub copies: usize,
    /// How many times the slabs were rebalanced.
    pub rebalances: u64,
}

/// Moves positions back into `[lo, hi)` along the periodic axes of `dom`.
fn wrap_positions<T: Real, const D: usize>(pos: &mut [Vector<T, D>], dom: &[Axis<T>; D]) {
    // No parallel loop at all without a periodic axis (most tanks): a small tank pays for
    // every fork-join of its step.
    if !dom.iter().any(|a| matches!(a, Axis::Periodic { .. })) {
        return;
    }
    pos.par_iter_mut().for_each(|x| {
        for k in 0..D {
            if let Axis::Periodic { lo, hi } = dom[k] {
                let len = hi - lo;
                while x[k] < lo {
                    x[k] += len;
                }
                while x[k] >= hi {
                    x[k] -= len;
                }
            }
        }
    });
}

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    Stepper<T, D> for Solver<D, K, V, I, F, T>
{
    type State = I::State<T, D>;

    fn compute_rates(&mut self, stage: Evaluation) -> Result<(), SimulationError> {
        let t0 = Instant::now();
        if stage == Evaluation::WithinStep {
            // A decomposition's copies: the owners' predicted state.
            partition::refresh_state(&mut self.c);
        }
        self.wrap_periodic();
        // The classic mDBC extrapolates once per step, at its start; the slip modes at every
        // evaluation (DualSPHysics 5.4, `JSphCpuSingle::MdbcBoundCorrection`: `MdbcCorrector`
        // is set for the slip modes only).
        let run_mdbc = match self.c.boundary {
            BoundaryMethod::Mdbc(Slip::WallVelocity) => stage == Evaluation::StepStart,
            BoundaryMethod::Mdbc(_) => true,
            BoundaryMethod::Dbc => false,
        };
        if run_mdbc {
            boundary::ghost_positions(&self.c.particles, &self.c.domain, &mut self.c.ghost_pos);
        }
        let mut rebuild = self.c.list.needs_rebuild(&self.c.particles.pos)
            || (run_mdbc && self.c.ghosts.needs_rebuild(&self.c.ghost_pos));
        if let Some(part) = self.c.dist.as_deref_mut() {
            // Every rank re-sorts when any must (its particles moved as in one process).
            rebuild = crate::distributed::any(part.comm.as_ref(), rebuild, &mut part.scratch);
        }
        if rebuild {
            self.rebuild_neighbours();
        }
        let t1 = Instant::now();
        // Pressures and records of every particle in one pass; under mDBC the boundary
        // particles' are then redone from the extrapolated density and velocity (the
        // extrapolation reads only fluid records).
        let eos = &self.c.eos;
        let p = &mut self.c.particles;
        interaction::pack_records(
            &mut self.c.rec,
            &mut p.press,
            eos,
            interaction::RecordSource {
                pos: &p.pos,
                vel: &p.vel,
                rho: &p.rho,
                mass: &p.mass,
                kind: &p.kind,
            },
        );
        let t2 = Instant::now();
        if let (BoundaryMethod::Mdbc(slip), true) = (self.c.boundary, run_mdbc) {
            let (motions, p, t) = (&self.c.motions, &self.c.particles, self.c.motion_time);
            let wall_acc = |b: usize| -> [f64; D] {
                match motions.get(p.motion[b] as usize) {
                    Some(mo) => {
                        let r = p.pos_ref[b].map(|c| c.to_f64_lossless());
                        mo.acceleration(&r, t).into()
                    }
                    None => [0.0; D],
                }
            };
            let env = boundary::MdbcEnv {
                eos: &self.c.eos,
                gravity: std::array::from_fn(|k| self.c.gravity[k].to_f64_lossless()),
                dp: self.c.dp,
                wall_acc: &wall_acc,
            };
            boundary::mdbc_correct(
                &self.kernel,
                &self.c.ghosts,
                &self.c.ghost_pos,
                p,
                &self.c.rec,
                slip,
                &env,
                boundary::MdbcOut {
                    rho: &mut self.c.mdbc_rho,
                    visc_vel: &mut self.c.vel_int,
                    active: &mut self.c.mdbc_on,
                },
            );
            std::mem::swap(&mut self.c.particles.rho, &mut self.c.mdbc_rho);
            partition::refresh_mdbc(&mut self.c);
            let p = &mut self.c.particles;
            passes::boundary_records::<T, D>(
                &mut self.c.rec,
                &mut p.press,
                (&p.rho, &p.kind),
                &self.c.eos,
                &self.c.mdbc_on,
            );
        }
        let p = &self.c.particles;
        let t3 = Instant::now();
        if self.c.pressure_gradient == PressureGradient::Corrected {
            // The interior test of the corrected form reads the neighbours' Shepard sums.
            interaction::shepard_sums(
                &self.kernel,
                &self.c.list,
                &self.c.rec,
                &p.kind,
                &mut self.c.shepard,
            );
            partition::refresh_shepard(&mut self.c);
        }
        let p = &self.c.particles;
        interaction::interact(
            &self.kernel,
            &self.visc,
            &self.diff,
            &self.c.env,
            &self.c.list,
            &p.kind,
            &interaction::Derived {
                rec: &self.c.rec,
                boundary_continuity: self.c.boundary == BoundaryMethod::Dbc,
                visc_vel: if self.c.boundary.extrapolates_velocity() {
                    Some(&self.c.vel_int)
                } else {
                    None
                },
                pressure_gradient: self.c.pressure_gradient,
                shepard: &self.c.shepard,
            },
            interaction::Rates {
                acc: &mut self.c.acc,
                drho: &mut self.c.drho,
                visc_dt: &mut self.c.visc_dt,
                pairs: &mut self.c.pairs,
            },
        );
        partition::zero_copy_rates(&mut self.c);
        // A sum this cheap costs less on one thread than a fork-join.
        self.c.stats.pair_interactions += self.c.pairs.iter().map(|&n| n as u64).sum::<u64>();
        self.c.stats.interaction_passes += 1;
        let t4 = Instant::now();
        let ph = &mut self.c.stats.phases;
        ph.neighbours += (t1 - t0).as_secs_f64();
        ph.pack += (t2 - t1).as_secs_f64();
        ph.mdbc += (t3 - t2).as_secs_f64();
        ph.pairs += (t4 - t3).as_secs_f64();
        self.c.rates_s += (t4 - t0).as_secs_f64();
        Ok(())
    }

    fn time_step(&mut self, t_limit: f64) -> f64 {
        let (mut amax, mut vmax, mut vdt) =
            passes::rate_maxima(&self.c.particles, &self.c.acc, &self.c.visc_dt);
        if let Some(part) = self.c.dist.as_deref_mut() {
            // The maxima over every rank (exact), so every rank takes the same step.
            let m = crate::distributed::all_max(
                part.comm.as_ref(),
                [amax, vmax, vdt],
                &mut part.scratch,
            );
            (amax, vmax, vdt) = (m[0], m[1], m[2]);
        }
        let h = self.kernel.h().to_f64_lossless();
        let c0 = self.c.eos.c0();
        // Time step as DualSPHysics implements it (Monaghan & Kos 1999; Dominguez et al. 2022;
        // Nunziata 2025, eqs. 2.24-2.25, with CFL 0.2 for the 0.25 printed there).
        let dt_f = if amax > 0.0 {
            (h / amax).sqrt()
        } else {
            f64::INFINITY
        };
        let dt_cv = h / (c0.max(10.0 * vmax) + h * vdt);
        let mut dt = self.c.cfl * dt_f.min(dt_cv);
        if let Some(l) = self.visc.dt_limit(h) {
            dt = dt.min(l);
        }
        let remaining = t_limit - self.c.time;
        if remaining > 0.0 && remaining < dt {
            dt = remaining;
        }
        dt
    }

    fn view(&mut self) -> StepView<'_, T, D, I::State<T, D>> {
        let p = &mut self.c.particles;
        StepView {
            pos: &mut p.pos,
            vel: &mut p.vel,
            rho: &mut p.rho,
            state: &mut self.istate,
            kind: &p.kind,
            acc: &self.c.acc,
            drho: &self.c.drho,
            gravity: self.c.gravity,
            rho0: self.c.env.rho0,
        }
    }

    fn move_boundaries(&mut self, t: f64) {
        self.c.motion_time = t;
        if self.c.motions.is_empty() {
            return;
        }
        passes::move_bodies(
            &mut self.c.particles,
            &self.c.motions,
            self.c.awas.as_ref(),
            t,
        );
    }

    fn time(&self) -> f64 {
        self.c.time
    }
}
