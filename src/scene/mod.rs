//! Scene builders: fluid blocks on a lattice, tanks walled by boundary particles, and the
//! boundary interface that defines the mDBC normals.

mod interface;
mod tank;

pub use interface::{ConvexRegion, HalfSpace, assign_normals, assign_normals_in};
pub use tank::Tank;

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::lattice;
use crate::particles::{ParticleKind, Particles};
use crate::real::Real;

/// Number of boundary-particle layers a kernel support of `support` (m) needs at spacing `dp`
/// (m): `ceil(support / dp)`, so that a fluid particle at the wall sees a full support of
/// boundary particles (DualSPHysics case generators use the same rule).
pub fn boundary_layers(support: f64, dp: f64) -> usize {
    ((support / dp) - 1e-9).ceil().max(1.0) as usize
}

/// Appends a block of particles of `kind` on the cell-centred lattice of spacing `dp` (m)
/// filling `[lo, hi]` (m), with density `rho` (kg/m^3) and mass `rho0 * dp^d`.
pub fn add_block<T: Real, const D: usize>(
    particles: &mut Particles<T, D>,
    kind: ParticleKind,
    lo: [f64; D],
    hi: [f64; D],
    dp: f64,
    rho0: f64,
) -> Result<usize, ConfigError> {
    let pts = lattice::regular::<T, D>(lo, hi, dp)?;
    let mass = T::lit(rho0 * dp.powi(D as i32));
    for x in &pts {
        particles.push(kind, *x, Vector::<T, D>::zeros(), T::lit(rho0), mass);
    }
    Ok(pts.len())
}
