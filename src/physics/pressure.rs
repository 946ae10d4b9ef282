//! The pressure term of the momentum equation, pair by pair.
//!
//! With `grad_a W_ab = fac r_ab` every pressure term acts along `r_ab`; the functions give its
//! coefficient, `mfb = m_b fac / rho_b` being the factor the pair loop shares between the
//! pressure and continuity terms.

use crate::real::Real;

/// The conservative (symmetric) pressure term's coefficient along `r_ab`:
/// `m_b (P_a + P_b) / (rho_a rho_b) fac`, which enters `dv_a/dt` with a minus sign (Monaghan
/// 1992, Annu. Rev. Astron. Astrophys. 30, eq. 3.3; DualSPHysics, Dominguez et al. 2022,
/// Comput. Part. Mech. 9, eq. 7).
#[inline(always)]
pub fn symmetric_pressure<T: Real>(mfb: T, p_a: T, p_b: T, inv_rho_a: T) -> T {
    mfb * (p_a + p_b) * inv_rho_a
}

/// The pressure-difference term's coefficient along `r_ab`: `V_b (P_b - P_a) / rho_a fac`
/// with `V_b = m_b / rho_b`, which enters `dv_a/dt` with a minus sign before the kernel
/// gradient correction `L_a^-1` (Bonet & Lok 1999, Comput. Methods Appl. Mech. Eng. 180,
/// section 3; DualSPHysics's `NCPress`): exact for a linear pressure field once corrected.
#[inline(always)]
pub fn difference_pressure<T: Real>(mfb: T, p_a: T, p_b: T, inv_rho_a: T) -> T {
    mfb * (p_b - p_a) * inv_rho_a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_symmetric_term_is_antisymmetric_in_the_pair_and_the_difference_vanishes_at_equal_pressure()
     {
        // Pair (a, b) with equal masses: m fac (P_a + P_b) / (rho_a rho_b), seen from a and
        // from b, is the same coefficient (the force then flips with r_ab).
        let (m, fac, ra, rb, pa, pb): (f64, f64, f64, f64, f64, f64) =
            (0.4, -3.0, 1001.0, 998.0, 2500.0, 1200.0);
        let from_a = symmetric_pressure(m * fac / rb, pa, pb, 1.0 / ra);
        let from_b = symmetric_pressure(m * fac / ra, pb, pa, 1.0 / rb);
        assert!((from_a - from_b).abs() <= 1e-15 * from_a.abs());
        assert_eq!(difference_pressure(m * fac / rb, pa, pa, 1.0 / ra), 0.0);
        assert_eq!(
            difference_pressure(1.0f64, 1.0, 3.0, 0.5),
            1.0,
            "V_b (P_b - P_a) / rho_a"
        );
    }
}
