//! Viscosity options for the momentum equation.

use super::pair::{Pair, PairEnv};
use crate::dim::Vector;
use crate::error::{ConfigError, require_in, require_positive};
use crate::real::Real;

/// A viscous term of the momentum equation, evaluated per pair for fluid particle `a`.
pub trait Viscosity: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Name used in reports.
    const NAME: &'static str;
    /// Viscous acceleration contribution of `b` on `a` (m/s^2).
    fn acc<T: Real, const D: usize>(&self, p: &Pair<T, D>, env: &PairEnv<T>) -> Vector<T, D>;
    /// An extra time-step limit (s) the term imposes at smoothing length `h` (m), if any.
    fn dt_limit(&self, _h: f64) -> Option<f64> {
        None
    }
}

/// No viscosity: zero-sized, compiles to nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoViscosity;

impl Viscosity for NoViscosity {
    const NAME: &'static str = "none";
    #[inline(always)]
    fn acc<T: Real, const D: usize>(&self, _p: &Pair<T, D>, _env: &PairEnv<T>) -> Vector<T, D> {
        Vector::<T, D>::zeros()
    }
}

/// Artificial viscosity, Monaghan (1992), Annu. Rev. Astron. Astrophys. 30; seed eqs. 2.16-2.17:
/// `Pi_ab = -alpha c0 mu_ab / rho_mean`, `mu_ab = h v_ab.r_ab / (r_ab^2 + eta^2)` where
/// `v_ab.r_ab < 0` (approaching pairs), zero otherwise; acceleration `-m_b Pi_ab grad W_ab`.
/// Fluid-boundary pairs use `alpha * bound_factor` (DualSPHysics `ViscoBoundFactor`).
/// Effective kinematic viscosity in 2D about `alpha h c0 / 8`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Artificial {
    alpha: f64,
    bound_factor: f64,
}

impl Artificial {
    /// `alpha` in `[0, 10]` (0.01 for waves), `bound_factor` in `[0, 10]` (1 by default).
    pub fn new(alpha: f64, bound_factor: f64) -> Result<Self, ConfigError> {
        require_in("viscosity.alpha", alpha, 0.0, 10.0)?;
        require_in("viscosity.bound_factor", bound_factor, 0.0, 10.0)?;
        Ok(Self {
            alpha,
            bound_factor,
        })
    }
    /// The coefficient alpha.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

impl Default for Artificial {
    /// `alpha = 0.01`, `bound_factor = 1` (DualSPHysics wave cases).
    fn default() -> Self {
        Self {
            alpha: 0.01,
            bound_factor: 1.0,
        }
    }
}

impl Viscosity for Artificial {
    const NAME: &'static str = "artificial";
    #[inline(always)]
    fn acc<T: Real, const D: usize>(&self, p: &Pair<T, D>, env: &PairEnv<T>) -> Vector<T, D> {
        let vr = p.v_ab.dot(&p.r_ab);
        if vr < T::zero() {
            let alpha = T::lit(if p.b_is_boundary {
                self.alpha * self.bound_factor
            } else {
                self.alpha
            });
            let mu = env.h * vr / (p.r2 + env.eta2);
            let rho_mean = T::lit(0.5) * (p.rho_a + p.rho_b);
            let pi_ab = -alpha * env.c0 * mu / rho_mean;
            p.r_ab * (-p.m_b * pi_ab * p.fac)
        } else {
            Vector::<T, D>::zeros()
        }
    }
}

/// Laminar viscosity, Lo & Shao (2002), Appl. Ocean Res. 24; seed eq. 2.15:
/// `sum_b m_b 4 nu (r_ab . grad W_ab) / ((rho_a + rho_b)(r_ab^2 + eta^2)) v_ab`.
/// Time-step limit `0.125 h^2 / nu` (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, eq. 19).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laminar {
    nu: f64,
}

impl Laminar {
    /// Kinematic viscosity `nu` (m^2/s), finite and > 0 (water: 1e-6).
    pub fn new(nu: f64) -> Result<Self, ConfigError> {
        require_positive("viscosity.nu", nu)?;
        Ok(Self { nu })
    }
    /// The kinematic viscosity (m^2/s).
    pub fn nu(&self) -> f64 {
        self.nu
    }
}

impl Default for Laminar {
    /// `nu = 1e-6` m^2/s (water at about 20 C). `SolverBuilder::new` needs a default for every
    /// option; set the actual value with `.viscosity(Laminar::new(nu)?)`.
    fn default() -> Self {
        Self { nu: 1e-6 }
    }
}

impl Viscosity for Laminar {
    const NAME: &'static str = "laminar";
    #[inline(always)]
    fn acc<T: Real, const D: usize>(&self, p: &Pair<T, D>, env: &PairEnv<T>) -> Vector<T, D> {
        let rdw = p.r2 * p.fac; // r_ab . grad W_ab
        let c = p.m_b * T::lit(4.0 * self.nu) * rdw / ((p.rho_a + p.rho_b) * (p.r2 + env.eta2));
        p.v_ab * c
    }
    fn dt_limit(&self, h: f64) -> Option<f64> {
        Some(0.125 * h * h / self.nu)
    }
}
