//! The case's solver options on the library's builder, shared by `run` and the checks before it.

use crate::validate::Plan;
use sphwave::Real;
use sphwave::integrator::Integrator;
use sphwave::kernel::Kernel;
use sphwave::physics::{DensityDiffusion, Viscosity};
use sphwave::solver::SolverBuilder;

/// The case's solver options on a builder (the run's, and the check's of
/// [`crate::preflight`]): viscosity, diffusion, CFL, wall condition, pressure gradient, shifting.
pub fn configure<const D: usize, K, V, I, F, T>(
    builder: SolverBuilder<D, K, V, I, F, T>,
    plan: &Plan,
    v: V,
    f: F,
) -> SolverBuilder<D, K, V, I, F, T>
where
    T: Real,
    K: Kernel,
    V: Viscosity + Default,
    I: Integrator + Default,
    F: DensityDiffusion + Default,
{
    let builder = builder
        .viscosity(v)
        .diffusion(f)
        .cfl(plan.cfl)
        .boundary(plan.boundary)
        .pressure_gradient(plan.pressure_gradient);
    match plan.shifting {
        Some(s) => builder.shifting(s),
        None => builder,
    }
}
