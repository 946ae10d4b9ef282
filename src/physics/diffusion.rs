//! Density diffusion options for the continuity equation.
//!
//! Both non-null terms are summed over **fluid neighbours only**, for fluid particles only
//! (DualSPHysics's "full" mode): a boundary neighbour contributes neither to a fluid particle's
//! diffusion term nor receives one; boundary particles get their density from the continuity
//! equation alone. Notation `r_ab = x_a - x_b`, `grad W_ab = grad_a W`, so
//! `r_ab . grad W_ab = r dW/dr < 0` and each term lowers rho_a where it exceeds its neighbours.

use super::pair::{Pair, PairEnv};
use crate::error::{ConfigError, require_in};
use crate::real::Real;

/// A density-diffusion term `D_a` added to `drho_a/dt` for fluid-fluid pairs.
pub trait DensityDiffusion: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Name used in reports.
    const NAME: &'static str;
    /// Contribution of fluid neighbour `b` to `D_a` (kg/m^3/s); `z_ab = z_a - z_b` (m) along the
    /// vertical (last) axis.
    fn drho<T: Real>(&self, p: &Pair<T>, z_ab: T, env: &PairEnv<T>) -> T;
    /// Checks that the term is valid for a scene with these constants and kernel support (m).
    fn validate(&self, _env: &PairEnv<f64>, _support: f64) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// No density diffusion: zero-sized, compiles to nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoDiffusion;

impl DensityDiffusion for NoDiffusion {
    const NAME: &'static str = "none";
    #[inline(always)]
    fn drho<T: Real>(&self, _p: &Pair<T>, _z: T, _env: &PairEnv<T>) -> T {
        T::zero()
    }
}

/// Molteni & Colagrossi (2009), Comput. Phys. Commun. 180:
/// `D_a = 2 h delta c0 sum_b (rho_a/rho_b - 1) m_b (r_ab . grad W_ab) / (r_ab^2 + eta^2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MolteniColagrossi {
    delta: f64,
}

/// Fourtakas et al. (2019), Comput. Fluids 190, with the hydrostatic correction:
/// `D_a = -2 h delta c0 sum_b [(rho_b - rho_a) - rho_ab^H] (r_ab . grad W_ab)/(r_ab^2 + eta^2) m_b/rho_b`,
/// `rho_ab^H = rho0 [(1 + rho0 g z_ab / B)^(1/gamma) - 1]`, `z_ab = z_a - z_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fourtakas {
    delta: f64,
}

macro_rules! delta_ctor {
    ($t:ident) => {
        impl $t {
            /// With coefficient `delta` in `[0, 1]` (0.1 by default).
            pub fn new(delta: f64) -> Result<Self, ConfigError> {
                require_in("diffusion.delta", delta, 0.0, 1.0)?;
                Ok(Self { delta })
            }
            /// The coefficient delta.
            pub fn delta(&self) -> f64 {
                self.delta
            }
        }
        impl Default for $t {
            /// `delta = 0.1`.
            fn default() -> Self {
                Self { delta: 0.1 }
            }
        }
    };
}
delta_ctor!(MolteniColagrossi);
delta_ctor!(Fourtakas);

impl DensityDiffusion for MolteniColagrossi {
    const NAME: &'static str = "Molteni-Colagrossi";
    #[inline(always)]
    fn drho<T: Real>(&self, p: &Pair<T>, _z: T, env: &PairEnv<T>) -> T {
        let rdw = p.r2 * p.fac;
        T::lit(2.0 * self.delta)
            * env.h
            * env.c0
            * (p.rho_a * p.inv_rho_b - T::one())
            * p.m_b
            * rdw
            * p.inv_r2_eta2
    }
}

/// Largest `|eps| = rho0 g |z_ab| / B` the hydrostatic series of [`Fourtakas`] accepts.
pub const FOURTAKAS_MAX_EPS: f64 = 0.05;

/// The field that [`Fourtakas`]'s check names when `eps = rho0 g (2h) / B` exceeds
/// [`FOURTAKAS_MAX_EPS`] (the error's value is `eps`; since `B = rho0 c0^2 / gamma`, `eps`
/// falls as `1 / c0^2`).
pub const FOURTAKAS_EPS_FIELD: &str = "diffusion (Fourtakas): rho0 g (2h) / B";

/// `(1 + eps)^(1/gamma) - 1` by its binomial series to `eps^5`, for `|eps| <=`
/// [`FOURTAKAS_MAX_EPS`]. A weakly compressible fluid has `eps = rho0 g z_ab / B ~ 1e-3` at
/// `|z_ab| <= 2h`; the truncation error (the `eps^6` term, coefficient 0.017 for gamma = 7) is
/// about `0.12 eps^5` relative to the result: `4e-8` at the limit, `1e-16` at `eps = 1e-3`.
/// The series replaces a `powf` per pair (a fifth of the step time, and a call that keeps the
/// pair loop from vectorising); the solver builder checks the limit.
#[inline(always)]
fn pow_inv_gamma_minus_one<T: Real>(eps: T, ig: T) -> T {
    let one = T::one();
    let c2 = ig * (ig - one) * T::lit(0.5);
    let c3 = c2 * (ig - T::lit(2.0)) / T::lit(3.0);
    let c4 = c3 * (ig - T::lit(3.0)) * T::lit(0.25);
    let c5 = c4 * (ig - T::lit(4.0)) * T::lit(0.2);
    eps * (ig + eps * (c2 + eps * (c3 + eps * (c4 + eps * c5))))
}

impl DensityDiffusion for Fourtakas {
    const NAME: &'static str = "Fourtakas";
    fn validate(&self, env: &PairEnv<f64>, support: f64) -> Result<(), ConfigError> {
        let eps = env.hydro_coef * support;
        if eps.is_nan() || eps > FOURTAKAS_MAX_EPS {
            return Err(ConfigError::out_of_range(
                FOURTAKAS_EPS_FIELD,
                eps,
                format!(
                    "<= {FOURTAKAS_MAX_EPS}: the fluid is too compressible for this hydrostatic \
                     correction (raise c0, e.g. coefsound)"
                ),
            ));
        }
        Ok(())
    }
    #[inline(always)]
    fn drho<T: Real>(&self, p: &Pair<T>, z_ab: T, env: &PairEnv<T>) -> T {
        let rdw = p.r2 * p.fac;
        let eps = env.hydro_coef * z_ab;
        let rho_h = env.rho0 * pow_inv_gamma_minus_one(eps, env.inv_gamma);
        -T::lit(2.0 * self.delta)
            * env.h
            * env.c0
            * ((p.rho_b - p.rho_a) - rho_h)
            * rdw
            * p.inv_r2_eta2
            * p.m_b
            * p.inv_rho_b
    }
}

#[cfg(test)]
mod tests {
    use super::pow_inv_gamma_minus_one;

    #[test]
    fn series_matches_powf() {
        let ig = 1.0 / 7.0;
        for &e in &[-0.05, -0.0199, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 0.0199, 0.05] {
            let want = (1.0f64 + e).powf(ig) - 1.0;
            let got = pow_inv_gamma_minus_one(e, ig);
            assert!(
                (got - want).abs() <= 5e-8 * want.abs() + 1e-16,
                "{e}: {got} vs {want}"
            );
        }
    }
}
