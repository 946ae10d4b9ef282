//! The solver as the source a gauge recorder samples.

use super::Solver;
use crate::integrator::Integrator;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::Axis;
use crate::particles::Particles;
use crate::physics::{DensityDiffusion, Tait, Viscosity};
use crate::probe::GaugeSource;
use crate::real::Real;

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    GaugeSource<T, D> for Solver<D, K, V, I, F, T>
{
    type Kernel = K;

    fn particles(&self) -> &Particles<T, D> {
        Solver::particles(self)
    }

    fn kernel(&self) -> &KernelContext<T, K, D> {
        Solver::kernel(self)
    }

    fn domain(&self) -> &[Axis<T>; D] {
        Solver::domain(self)
    }

    fn eos(&self) -> &Tait {
        Solver::eos(self)
    }

    fn time(&self) -> f64 {
        Solver::time(self)
    }
}
