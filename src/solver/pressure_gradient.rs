//! The form of the pressure gradient in the momentum equation.
//!
//! The conservative form `-sum_b m_b (P_a + P_b)/(rho_a rho_b) grad W_ab` conserves momentum
//! exactly but is not zeroth-order consistent: on a disordered particle set under a large
//! hydrostatic pressure its error is of the order of `P_a / (rho_a h)`, and it shows as
//! particle noise that drains wave energy. The corrected form (Bonet & Lok 1999, Comput.
//! Methods Appl. Mech. Engrg. 180, eq. 41, the kernel-gradient correction; as DualSPHysics 5.4
//! uses it with its advanced shifting, `JSphCpu::InteractionForcesFluid` with `ncpress`)
//!
//! `dv_a/dt = -(1/rho_a) L_a^-1 sum_b V_b (P_b - P_a) grad W_ab`,
//! `L_a = -sum_b V_b r_ab (x) grad W_ab`, `V_b = m_b / rho_b`,
//!
//! is exact for a pressure field linear in space (zeroth and first order) on any particle
//! set. It does not conserve momentum, and where the kernel support is truncated by the free
//! surface it would read a one-sided gradient with no surface pressure: a particle there
//! keeps the conservative form. Which particles take the corrected form: a fluid particle
//! whose Shepard sum `S_a = sum_b V_b W_ab` (itself included) exceeds
//! [`CORRECTED_MIN_SHEPARD`] (DualSPHysics 5.4, `poup1 > 0.95`), and all of whose neighbours
//! within the support do too, so that no neighbour has a support truncated by the surface.
//! (On a lattice at coefh 1.3 in 2D, `S <= 0.95` marks the top two particle layers, 0.70 and
//! 0.947; the third reads 1.00.) `L_a` and `S_a` sum over fluid and boundary neighbours
//! alike; the Shepard sums come from a pass before the pair loop.
//!
//! The neighbour test is stricter than DualSPHysics's (not within the kernel of a particle
//! whose position divergence `-sum_b V_b r_ab . grad W_ab` is below 1.7 in 2D), and it is so
//! on purpose, from runs of the default wave case (`docs/wave_decay.md`): with the particle's
//! own Shepard sum only (at 0.95 or 0.99) the run blows up within 1-3.5 s at the surface
//! (a particle just below it takes the corrected form while its surface neighbours keep the
//! conservative one, and the unbalanced pair forces feed the surface); with DualSPHysics's
//! divergence test, at 0.86 s at the moving paddle. With the Shepard test it runs the 12
//! periods. (DualSPHysics uses the form only together with its advanced shifting and ALE
//! terms, which sphwave does not have.) On that case the corrected form does not reduce the
//! wave's loss of height along the tank (12.2 % per wavelength against 10.2 %) and costs 1.5
//! times as much per particle-step, which is why it is not the default.

use crate::real::Real;

/// Which pressure-gradient form the momentum equation takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PressureGradient {
    /// `-sum_b m_b (P_a + P_b)/(rho_a rho_b) grad W_ab` for every particle (Monaghan 1992,
    /// Annu. Rev. Astron. Astrophys. 30, eq. 3.3): momentum-conserving.
    #[default]
    Conservative,
    /// The kernel-gradient-corrected `(P_b - P_a)` form for interior particles (not within the
    /// support of a surface particle, Shepard sum above [`CORRECTED_MIN_SHEPARD`]), the
    /// conservative form for the others.
    Corrected,
}

impl PressureGradient {
    /// The name used in case files: `conservative` or `corrected`.
    pub fn name(self) -> &'static str {
        match self {
            PressureGradient::Conservative => "conservative",
            PressureGradient::Corrected => "corrected",
        }
    }
}

/// A fluid particle takes the corrected form only when its Shepard sum exceeds this:
/// DualSPHysics 5.4, `JSphCpu::InteractionForcesFluid` (`poup1 > 0.95`).
pub const CORRECTED_MIN_SHEPARD: f64 = 0.95;

/// Below this `|det L_a|` (the matrix is the identity on a full, regular support) the
/// particle keeps the conservative form, whatever its Shepard sum.
pub const CORRECTED_MIN_DETERMINANT: f64 = 0.1;

/// Index of the entry `(j, k)`, `j <= k`, of a symmetric `D x D` matrix stored by rows of its
/// upper triangle: `(0,0) (0,1) (1,1)` in 2D, `(0,0) (0,1) (0,2) (1,1) (1,2) (2,2)` in 3D.
#[inline(always)]
pub(crate) const fn sym_index(d: usize, j: usize, k: usize) -> usize {
    // Rows 0..j hold d + (d-1) + ... entries; then the offset within row j.
    j * d - j * (j.saturating_sub(1)) / 2 - j + k
}

/// Entries of a symmetric `D x D` matrix's upper triangle.
pub(crate) const fn sym_len(d: usize) -> usize {
    d * (d + 1) / 2
}

/// `L^-1 g` for the symmetric `L` stored by [`sym_index`], or `None` when
/// `|det L| < CORRECTED_MIN_DETERMINANT` (or `D` is not 1, 2 or 3). Cramer's rule, in a fixed
/// order of operations (bitwise reproducible).
#[inline(always)]
pub(crate) fn solve_sym<T: Real, const D: usize>(l: &[T; 6], g: &[T; D]) -> Option<[T; D]> {
    let e = |j: usize, k: usize| {
        let (j, k) = if j <= k { (j, k) } else { (k, j) };
        l[sym_index(D, j, k)]
    };
    let lim = T::lit(CORRECTED_MIN_DETERMINANT);
    let mut out = [T::zero(); D];
    match D {
        1 => {
            let det = e(0, 0);
            if det.abs() < lim {
                return None;
            }
            out[0] = g[0] / det;
        }
        2 => {
            let (a, b, d) = (e(0, 0), e(0, 1), e(1, 1));
            let det = a * d - b * b;
            if det.abs() < lim {
                return None;
            }
            let inv = T::one() / det;
            out[0] = (d * g[0] - b * g[1]) * inv;
            out[1] = (a * g[1] - b * g[0]) * inv;
        }
        3 => {
            let (a, b, c) = (e(0, 0), e(0, 1), e(0, 2));
            let (d, f, i) = (e(1, 1), e(1, 2), e(2, 2));
            // Cofactors of the symmetric matrix [[a b c] [b d f] [c f i]].
            let c00 = d * i - f * f;
            let c01 = c * f - b * i;
            let c02 = b * f - c * d;
            let c11 = a * i - c * c;
            let c12 = b * c - a * f;
            let c22 = a * d - b * b;
            let det = a * c00 + b * c01 + c * c02;
            if det.abs() < lim {
                return None;
            }
            let inv = T::one() / det;
            out[0] = (c00 * g[0] + c01 * g[1] + c02 * g[2]) * inv;
            out[1] = (c01 * g[0] + c11 * g[1] + c12 * g[2]) * inv;
            out[2] = (c02 * g[0] + c12 * g[1] + c22 * g[2]) * inv;
        }
        _ => return None,
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sym_index_covers_the_upper_triangle_once() {
        for d in 1..=3 {
            let mut seen = vec![false; sym_len(d)];
            for j in 0..d {
                for k in j..d {
                    let i = sym_index(d, j, k);
                    assert!(!seen[i], "d {d}: ({j},{k}) -> {i} twice");
                    seen[i] = true;
                }
            }
            assert!(seen.iter().all(|&s| s), "d {d}");
        }
    }

    #[test]
    fn solve_sym_inverts_2d_and_3d() {
        // L = [[2 0.5] [0.5 1]], g = L x with x = (1, -2).
        let l2 = [2.0, 0.5, 1.0, 0.0, 0.0, 0.0];
        let x = solve_sym::<f64, 2>(&l2, &[1.0, -1.5]).unwrap();
        assert!(
            (x[0] - 1.0).abs() < 1e-14 && (x[1] + 2.0).abs() < 1e-14,
            "{x:?}"
        );
        // L = [[2 0.5 0.1] [0.5 1.5 0.2] [0.1 0.2 1]], x = (1, 2, 3).
        let l3 = [2.0, 0.5, 0.1, 1.5, 0.2, 1.0];
        let g = [2.0 + 1.0 + 0.3, 0.5 + 3.0 + 0.6, 0.1 + 0.4 + 3.0];
        let x = solve_sym::<f64, 3>(&l3, &g).unwrap();
        for (xi, want) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((xi - want).abs() < 1e-13, "{x:?}");
        }
        // Singular: refused.
        assert!(solve_sym::<f64, 2>(&[1.0, 1.0, 1.0, 0.0, 0.0, 0.0], &[1.0, 0.0]).is_none());
    }
}
