//! The data of one particle pair, computed once in the pair loop and handed to every term.

use crate::dim::Vector;
use crate::real::Real;

/// One interacting pair `(a, b)`: `r_ab = x_a - x_b`, `v_ab = v_a - v_b`,
/// `grad W_ab = fac * r_ab` (`fac = (1/r) dW/dr`).
#[derive(Debug, Clone, Copy)]
pub struct Pair<T: Real, const D: usize> {
    /// Separation `x_a - x_b` (m, minimum image on periodic axes).
    pub r_ab: Vector<T, D>,
    /// `|r_ab|^2` (m^2).
    pub r2: T,
    /// Velocity difference `v_a - v_b` (m/s).
    pub v_ab: Vector<T, D>,
    /// `(1/r) dW/dr`, so that `grad_a W_ab = fac * r_ab` (1/m^(d+2)).
    pub fac: T,
    /// Densities of a and b (kg/m^3).
    pub rho_a: T,
    /// Density of b (kg/m^3).
    pub rho_b: T,
    /// Mass of b (kg).
    pub m_b: T,
    /// True when b is a boundary particle.
    pub b_is_boundary: bool,
}

/// Constants shared by all pairs of one interaction pass.
#[derive(Debug, Clone, Copy)]
pub struct PairEnv<T: Real> {
    /// Smoothing length h (m).
    pub h: T,
    /// `eta^2 = 0.01 h^2` (m^2).
    pub eta2: T,
    /// Speed of sound c0 (m/s).
    pub c0: T,
    /// Reference density rho0 (kg/m^3).
    pub rho0: T,
    /// Tait stiffness B (Pa).
    pub b: T,
    /// Tait exponent gamma.
    pub gamma: T,
    /// `1 / gamma`.
    pub inv_gamma: T,
    /// `|g|` (m/s^2), gravity acting along `-e_(D-1)` (the last axis is vertical).
    pub g: T,
}
