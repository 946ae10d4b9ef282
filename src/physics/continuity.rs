//! The continuity equation, pair by pair.

use crate::real::Real;

/// One neighbour's contribution to `drho_a/dt` without density diffusion:
/// `m_b (v_ab . grad W_ab) rho_a / rho_b = mfb (v_ab . r_ab) rho_a` with
/// `mfb = m_b fac / rho_b` and `vr = v_ab . r_ab` (Dominguez et al. 2022, Comput. Part. Mech.
/// 9, eq. 9, in DualSPHysics's `JSphCpu.cpp` form).
#[inline(always)]
pub fn continuity<T: Real>(mfb: T, vr: T, rho_a: T) -> T {
    mfb * vr * rho_a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approaching_particles_compress() {
        // fac < 0 (the kernel falls with r); approaching: v_ab . r_ab < 0, so drho > 0.
        let (m, fac, rho_b, rho_a, vr): (f64, f64, f64, f64, f64) =
            (0.4, -3.0, 1000.0, 1002.0, -0.01);
        let d = continuity(m * fac / rho_b, vr, rho_a);
        assert!(d > 0.0);
        assert!((d - m * fac * vr * rho_a / rho_b).abs() <= 1e-15 * d.abs());
    }
}
