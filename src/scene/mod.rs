//! Scene builders: fluid blocks on a lattice, tanks walled by boundary particles, and the
//! boundary interface that defines the mDBC normals.

mod dam_break;
mod interface;
mod tank;

pub use dam_break::{COLUMN_PARTICLES, DamBreak, DamBreakScene, DamBreakSize};
pub use interface::{ConvexRegion, HalfSpace, assign_normals, assign_normals_in};
pub use tank::Tank;

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::lattice;
use crate::particles::{ParticleKind, Particles};
use crate::real::Real;

/// `coefh` when none is given (DualSPHysics wave cases; Nunziata 2025, Table 4.2).
pub const DEFAULT_COEFH: f64 = 1.3;

/// `coefsound` when none is given (Nunziata 2025, Table 4.2).
pub const DEFAULT_COEFSOUND: f64 = 20.0;

/// Checks the smoothing-length coefficient `coefh` of `h = coefh sqrt(d) dp` (DualSPHysics
/// convention): in (0.5, 3]. Below, a kernel support holds too few particles; above, the
/// neighbour count (and the cost) grows as `coefh^d` for no gain in accuracy at fixed `dp`.
///
/// # Errors
/// [`ConfigError`] naming `numerics.coefh`.
pub fn check_coefh(coefh: f64) -> Result<f64, ConfigError> {
    if coefh > 0.5 && coefh <= 3.0 {
        Ok(coefh)
    } else {
        Err(ConfigError::out_of_range(
            "numerics.coefh",
            coefh,
            "in (0.5, 3.0]",
        ))
    }
}

/// Checks the speed-of-sound coefficient `coefsound` of `c0 = coefsound sqrt(g depth)`
/// (DualSPHysics convention): in [5, 100] (below 5 the density varies by more than the
/// weakly-compressible 1 %; above 100 the time step shrinks for nothing).
///
/// # Errors
/// [`ConfigError`] naming `numerics.coefsound`.
pub fn check_coefsound(coefsound: f64) -> Result<f64, ConfigError> {
    if (5.0..=100.0).contains(&coefsound) {
        Ok(coefsound)
    } else {
        Err(ConfigError::out_of_range(
            "numerics.coefsound",
            coefsound,
            "in [5, 100]",
        ))
    }
}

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
