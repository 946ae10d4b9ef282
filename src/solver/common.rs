//! The solver's fields that do not depend on its physics types (kernel, viscosity,
//! diffusion, integrator): one struct per scalar and dimension, so that what only these
//! fields need (building them, dropping them, the checkpoint's particle state) is compiled
//! once per `(T, D)` rather than once per solver type.

use super::{Awas, AwasState, BoundaryMethod, DampingZone, Motion, PressureGradient};
use super::{RelaxationZone, RunStats};
use crate::dim::Vector;
use crate::neighbours::{Axis, CellList, NeighbourList};
use crate::particles::{Particles, PermuteScratch};
use crate::physics::{PairEnv, Tait};
use crate::real::Real;

/// See the module documentation; every field is the solver's of the same name.
pub(super) struct Common<T: Real, const D: usize> {
    pub(super) particles: Particles<T, D>,
    pub(super) eos: Tait,
    pub(super) env: PairEnv<T>,
    pub(super) gravity: Vector<T, D>,
    pub(super) cells: CellList<T, D>,
    pub(super) list: NeighbourList<T, D>,
    pub(super) ghosts: NeighbourList<T, D>,
    pub(super) ghost_pos: Vec<Vector<T, D>>,
    pub(super) domain: [Axis<T>; D],
    pub(super) scratch: PermuteScratch<T, D>,
    pub(super) acc: Vec<Vector<T, D>>,
    pub(super) drho: Vec<T>,
    pub(super) rec: Vec<T>,
    pub(super) visc_dt: Vec<T>,
    pub(super) pairs: Vec<u32>,
    pub(super) motions: Vec<Box<dyn Motion<D>>>,
    /// Active absorption on one of the motions, and its state.
    pub(super) awas: Option<(Awas<D>, AwasState)>,
    pub(super) damping: Vec<DampingZone>,
    pub(super) relaxation: Vec<RelaxationZone>,
    pub(super) boundary: BoundaryMethod,
    pub(super) pressure_gradient: PressureGradient,
    /// Under the corrected pressure gradient, every particle's Shepard sum (else empty).
    pub(super) shepard: Vec<T>,
    pub(super) mdbc_rho: Vec<T>,
    pub(super) vel_int: Vec<Vector<T, D>>,
    /// mDBC no-slip and free-slip: false for boundary particles switched off this pass.
    pub(super) mdbc_on: Vec<bool>,
    /// Particle spacing (m), from the fluid particles' volume `m / rho0`.
    pub(super) dp: f64,
    /// The time the boundaries were last moved to (s): the stage time of the motions.
    pub(super) motion_time: f64,
    pub(super) shifting: Option<super::shifting::ShiftState<T, D>>,
    pub(super) velocity_filter: Option<super::velocity_filter::FilterState<T, D>>,
    pub(super) cfl: f64,
    pub(super) dt_min: f64,
    pub(super) density_band: (T, T),
    pub(super) time: f64,
    pub(super) stats: RunStats,
    /// Seconds spent in `compute_rates` so far (to split a step's time by phase).
    pub(super) rates_s: f64,
    /// This rank's part of a decomposition over several processes (`None`: all particles
    /// are this process's).
    pub(super) dist: Option<Box<super::partition::Partition>>,
}
