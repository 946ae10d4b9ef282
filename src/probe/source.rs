//! What a gauge reads from a running simulation, so that the probes do not depend on the solver.

use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::Axis;
use crate::particles::Particles;
use crate::physics::Tait;
use crate::real::Real;

/// The state a [`GaugeRecorder`](super::GaugeRecorder) samples: the particles, the kernel
/// context, the domain, the equation of state and the simulated time.
/// [`Solver`](crate::solver::Solver) implements it, so that
/// [`GaugeRecorder::sample`](super::GaugeRecorder::sample) takes a solver as it is.
pub trait GaugeSource<T: Real, const D: usize> {
    /// The smoothing kernel.
    type Kernel: Kernel;

    /// The particles (in any order).
    fn particles(&self) -> &Particles<T, D>;

    /// The kernel context (smoothing length, support).
    fn kernel(&self) -> &KernelContext<T, Self::Kernel, D>;

    /// The domain (bounded or periodic axes, m).
    fn domain(&self) -> &[Axis<T>; D];

    /// The equation of state (pressure gauges).
    fn eos(&self) -> &Tait;

    /// Simulated time (s).
    fn time(&self) -> f64;

    /// For a run split over processes ([`crate::solver::Solver::distribute`]): whether this
    /// process measures at `x` (m, along the first axis), i.e. holds every particle that a
    /// gauge there reads. Exactly one process of a split run measures at any `x`; a
    /// single process, at every `x` (the default).
    fn measures_at(&self, x: f64) -> bool {
        let _ = x;
        true
    }

    /// For a run split over processes: replaces, on every process, each value `row[j]` by
    /// the one of the process that measures it (`mine[j]` says whether this process does).
    /// Every process must call it. A single process has nothing to share (the default).
    fn share_row(&self, row: &mut [f64], mine: &[bool]) {
        let _ = (row, mine);
    }
}
