//! The solver as the source a gauge recorder samples.

use super::Solver;
use crate::dim::Vector;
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

    fn measures_at(&self, x: f64) -> bool {
        match self.c.dist.as_deref() {
            Some(part) => {
                let mut at = Vector::<T, D>::zeros();
                at[0] = T::lit(x);
                part.owns_column(self.c.cells.column_of(&at))
            }
            None => true,
        }
    }

    fn share_row(&self, row: &mut [f64], mine: &[bool]) {
        if let Some(part) = self.c.dist.as_deref() {
            super::partition::share_row(part.comm.as_ref(), row, mine);
        }
    }
}
