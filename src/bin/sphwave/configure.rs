//! The case's solver options on the library's builder, shared by `run` and the checks before it.

use crate::validate::Plan;
use sphwave::Real;
use sphwave::integrator::Integrator;
use sphwave::kernel::Kernel;
use sphwave::physics::{DensityDiffusion, Viscosity};
use sphwave::solver::{BaseBuilder, SolverBuilder};

/// The case's solver options on a builder (the run's, and the check's of
/// [`crate::preflight`]): viscosity, diffusion, CFL, wall condition, pressure gradient, shifting.
/// Everything but the viscosity and the diffusion is set on the scene's builder of the default
/// physics types, once per scalar and dimension; the builder is then retyped.
pub fn configure<const D: usize, K, V, I, F, T>(
    base: BaseBuilder<D, T>,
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
    configure_shared(base, plan)
        .with_physics()
        .viscosity(v)
        .diffusion(f)
}

/// The options of [`configure`] that do not depend on the physics types.
fn configure_shared<const D: usize, T: Real>(
    b: BaseBuilder<D, T>,
    plan: &Plan,
) -> BaseBuilder<D, T> {
    let b = b
        .cfl(plan.cfl)
        .boundary(plan.boundary)
        .pressure_gradient(plan.pressure_gradient);
    let b = match plan.shifting {
        Some(s) => b.shifting(s),
        None => b,
    };
    match plan.velocity_filter {
        Some(f) => b.velocity_filter(f),
        None => b,
    }
}
