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
    /// Whether the term has a second form, one that reads neighbour `b`'s state beyond its
    /// density ([`HydrostaticReference::Pair`]); the pair loop is then compiled for both forms.
    const HAS_PAIRED_FORM: bool = false;
    /// Whether this instance takes the second form (`drho::<_, true>`); asked only where
    /// [`DensityDiffusion::HAS_PAIRED_FORM`] holds.
    fn paired(&self) -> bool {
        false
    }
    /// Contribution of fluid neighbour `b` to `D_a` (kg/m^3/s); `z_ab = z_a - z_b` (m) along the
    /// vertical (last) axis. `PAIRED` is [`DensityDiffusion::paired`], resolved by the caller
    /// outside its loop over the neighbours: the body of each form then has no branch, and the
    /// pair loop's lanes vectorise (a per-pair choice between the forms keeps them scalar,
    /// about three times slower). A term with one form ignores it.
    fn drho<T: Real, const PAIRED: bool>(&self, p: &Pair<T>, z_ab: T, env: &PairEnv<T>) -> T;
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
    fn drho<T: Real, const PAIRED: bool>(&self, _p: &Pair<T>, _z: T, _env: &PairEnv<T>) -> T {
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
/// `z_ab = z_a - z_b`, where the hydrostatic density difference `rho_ab^H` is taken as
/// [`HydrostaticReference`] says (at the free surface by default, as in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fourtakas {
    delta: f64,
    reference: HydrostaticReference,
}

/// Where [`Fourtakas`] takes the hydrostatic density difference `rho_ab^H` it subtracts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum HydrostaticReference {
    /// At the free surface, as Fourtakas et al. (2019), Comput. Fluids 190, and DualSPHysics:
    /// `rho_ab^H = rho0 [(1 + rho0 g z_ab / B)^(1/gamma) - 1]`, the Tait density difference of
    /// the pressure difference `rho0 g z_ab` about the state `(rho0, P = 0)`.
    #[default]
    Surface,
    /// At particle a: `rho_ab^H = rho_a [(1 + rho_a g z_ab / (P_a + B))^(1/gamma) - 1]`, the
    /// same Tait inversion about a's own state `(rho_a, P_a)` (inverting
    /// `P_a + rho_a g z_ab = B [(rho_b / rho0)^gamma - 1]` for `rho_b`). The Tait fluid's
    /// hydrostatic density gradient `rho^2 g / (gamma (P + B))` falls with depth as
    /// `(rho / rho0)^(2 - gamma)`, so the surface reference overstates it at depth (by 5 % at
    /// the bed of a 0.3 m tank at coefsound 10) and the term then keeps pushing density
    /// downwards in still water; about a's own state the difference vanishes for any
    /// hydrostatic column to first order in `z_ab`. The two agree at the surface. Measured in
    /// docs/wave_decay.md ("The density diffusion in still water"). What it leaves has one
    /// sign seen from either particle of a pair: [`HydrostaticReference::Pair`] cancels it.
    Local,
    /// Half of a's local difference less half of b's: `rho_ab^H = [rho_ab^H(a) -
    /// rho_ba^H(b)] / 2`, with `rho_ab^H(a)` the [`HydrostaticReference::Local`] difference
    /// about a's state and `rho_ba^H(b)` the same about b's for `z_ba = -z_ab`. Antisymmetric
    /// in the pair by construction, as the density difference it is subtracted from. The
    /// local difference leaves the column's curvature over the pair, a residual of the same
    /// sign seen from either particle (`1.2e-3` of the pair's density step in the default
    /// tank), which the sum over neighbours turns into a density source of one sign at every
    /// particle; in the pair's mean the two curvatures cancel, and what is left is their
    /// change over the pair's height (third order in `z_ab`, and antisymmetric). One series
    /// and one division per pair more than [`HydrostaticReference::Local`].
    Pair,
}

macro_rules! delta_ctor {
    ($t:ident) => {
        impl $t {
            /// With coefficient `delta` in `[0, 1]` (0.1 by default).
            pub fn new(delta: f64) -> Result<Self, ConfigError> {
                require_in("diffusion.delta", delta, 0.0, 1.0)?;
                let mut d = Self::default();
                d.delta = delta;
                Ok(d)
            }
            /// The coefficient delta.
            pub fn delta(&self) -> f64 {
                self.delta
            }
        }
    };
}
delta_ctor!(MolteniColagrossi);
delta_ctor!(Fourtakas);

impl Default for MolteniColagrossi {
    /// `delta = 0.1`.
    fn default() -> Self {
        Self { delta: 0.1 }
    }
}

impl Default for Fourtakas {
    /// `delta = 0.1`, the hydrostatic difference at the free surface.
    fn default() -> Self {
        Self {
            delta: 0.1,
            reference: HydrostaticReference::Surface,
        }
    }
}

impl Fourtakas {
    /// The same term with the hydrostatic difference taken at `reference`.
    ///
    /// ```
    /// use sphwave::physics::{Fourtakas, HydrostaticReference};
    /// let f = Fourtakas::new(0.1).unwrap().with_reference(HydrostaticReference::Local);
    /// assert_eq!(f.reference(), HydrostaticReference::Local);
    /// assert_eq!(Fourtakas::default().reference(), HydrostaticReference::Surface);
    /// ```
    pub fn with_reference(self, reference: HydrostaticReference) -> Self {
        Self { reference, ..self }
    }
    /// Where the hydrostatic difference is taken.
    pub fn reference(&self) -> HydrostaticReference {
        self.reference
    }
}

impl DensityDiffusion for MolteniColagrossi {
    const NAME: &'static str = "Molteni-Colagrossi";
    #[inline(always)]
    fn drho<T: Real, const PAIRED: bool>(&self, p: &Pair<T>, _z: T, env: &PairEnv<T>) -> T {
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

/// The coefficients `[c2, c3, c4, c5]` of `eps^2 .. eps^5` in the binomial series of
/// `(1 + eps)^ig - 1` (`ig = 1 / gamma`): `c_k = ig (ig - 1) .. (ig - k + 1) / k!`, each from
/// the one before. [`PairEnv::new`](crate::physics::PairEnv::new) computes them once per
/// solver.
pub fn binomial_series<T: Real>(ig: T) -> [T; 4] {
    let one = T::one();
    let c2 = ig * (ig - one) * T::lit(0.5);
    let c3 = c2 * (ig - T::lit(2.0)) / T::lit(3.0);
    let c4 = c3 * (ig - T::lit(3.0)) * T::lit(0.25);
    let c5 = c4 * (ig - T::lit(4.0)) * T::lit(0.2);
    [c2, c3, c4, c5]
}

/// `(1 + eps)^(1/gamma) - 1` by its binomial series to `eps^5`, for `|eps| <=`
/// [`FOURTAKAS_MAX_EPS`], with `ig = 1 / gamma` and `c` from [`binomial_series`]. A weakly
/// compressible fluid has `eps = rho0 g z_ab / B ~ 1e-3` at `|z_ab| <= 2h`; the truncation
/// error (the `eps^6` term, coefficient 0.017 for gamma = 7) is about `0.12 eps^5` relative to
/// the result: `4e-8` at the limit, `1e-16` at `eps = 1e-3`. The series replaces a `powf` per
/// pair (a fifth of the step time, and a call that keeps the pair loop from vectorising); the
/// solver builder checks the limit.
#[inline(always)]
fn pow_inv_gamma_minus_one<T: Real>(eps: T, ig: T, c: &[T; 4]) -> T {
    let [c2, c3, c4, c5] = *c;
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
    const HAS_PAIRED_FORM: bool = true;
    fn paired(&self) -> bool {
        self.reference == HydrostaticReference::Pair
    }
    #[inline(always)]
    fn drho<T: Real, const PAIRED: bool>(&self, p: &Pair<T>, z_ab: T, env: &PairEnv<T>) -> T {
        let rdw = p.r2 * p.fac;
        let series =
            |coef: T, z: T| pow_inv_gamma_minus_one(coef * z, env.inv_gamma, &env.hydro_series);
        let rho_h = if PAIRED {
            // The local difference about the state (rho, P) over a height z.
            let about = |rho: T, p: T, z: T| rho * series(env.g * rho / (p + env.b), z);
            T::lit(0.5) * (about(p.rho_a, p.p_a, z_ab) - about(p.rho_b, p.p_b, -z_ab))
        } else {
            // The Tait law inverted about a state (rho, `d eps / d z_ab` there): a choice of
            // two values, invariant over a's neighbours, that the lanes take without a branch.
            let (rho_ref, coef) = match self.reference {
                HydrostaticReference::Surface => (env.rho0, env.hydro_coef),
                _ => (p.rho_a, env.g * p.rho_a / (p.p_a + env.b)),
            };
            rho_ref * series(coef, z_ab)
        };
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
    use super::{
        DensityDiffusion, Fourtakas, HydrostaticReference, binomial_series, pow_inv_gamma_minus_one,
    };
    use crate::physics::{Pair, PairEnv, Tait};

    /// `(rho_b - rho_a) - rho_ab^H` for a at depth `za`, b at `zb`, in the exact hydrostatic
    /// column of `eos` (the term is minus that residual times `2 delta h c0 ...`, here 1).
    fn residual(eos: &Tait, g: f64, reference: HydrostaticReference, za: f64, zb: f64) -> f64 {
        let rho = |depth: f64| eos.density(eos.hydrostatic_pressure(g, depth));
        let (rho_a, rho_b) = (rho(za), rho(zb));
        let env = PairEnv::<f64> {
            eta2: 0.0,
            ..PairEnv::new(1.0, 1.0, eos.rho0(), eos.b(), eos.gamma(), g)
        };
        let pair = Pair {
            r2: 1.0,
            vr: 0.0,
            fac: 1.0,
            rho_a,
            p_a: eos.pressure(rho_a),
            rho_b,
            p_b: eos.pressure(rho_b),
            inv_rho_b: 1.0 / rho_b,
            inv_r2_eta2: 1.0,
            m_b: rho_b,
            fluid_b: 1.0,
        };
        let f = Fourtakas::new(0.5).unwrap().with_reference(reference);
        // Depths grow downwards, z_ab = z_a - z_b = depth_b - depth_a; with fac = 1 and
        // r2 = 1 the term is minus the residual.
        -if f.paired() {
            f.drho::<f64, true>(&pair, zb - za, &env)
        } else {
            f.drho::<f64, false>(&pair, zb - za, &env)
        }
    }

    #[test]
    fn local_reference_balances_a_hydrostatic_column_at_depth() {
        // The default tank: depth 0.3 m, coefsound 10, a pair 2h = 0.074 m apart vertically.
        let g = 9.81;
        let eos = Tait::water_coefsound(10.0, g, 0.3).unwrap();
        let dz = 0.074;
        let step = |za: f64| {
            let rho = |d: f64| eos.density(eos.hydrostatic_pressure(g, d));
            rho(za + dz) - rho(za)
        };
        for za in [0.0, 0.1, 0.226] {
            let surface = residual(&eos, g, HydrostaticReference::Surface, za, za + dz);
            let local = residual(&eos, g, HydrostaticReference::Local, za, za + dz);
            let (s_rel, l_rel) = (surface / step(za), local / step(za));
            // Relative to the pair's density step: the surface reference leaves +1.2e-3 at
            // the surface (the column's curvature over the pair), -1.5e-2 at 0.1 m and
            // -3.6e-2 at 0.226 m (the overstated gradient); the local one leaves the curvature
            // alone, +1.22e-3 / +1.19e-3 / +1.17e-3 (bounded here by 1.3e-3, 7 % above the
            // largest). The surface value at depth is bounded by two thirds of the smaller one.
            assert!(l_rel.abs() < 1.3e-3, "local at {za}: {l_rel:e}");
            if za > 0.05 {
                assert!(s_rel < -1.0e-2, "surface at {za}: {s_rel:e}");
            } else {
                assert!((s_rel - l_rel).abs() < 1e-12, "{za}: {s_rel:e} {l_rel:e}");
            }
            eprintln!("depth {za}: surface {s_rel:e}, local {l_rel:e}");
        }
    }

    #[test]
    fn pair_reference_is_antisymmetric_and_leaves_a_third_order_residual() {
        // The default tank's column, as above, pairs 2h = 0.074 m and h apart vertically.
        let g = 9.81;
        let eos = Tait::water_coefsound(10.0, g, 0.3).unwrap();
        let rho = |d: f64| eos.density(eos.hydrostatic_pressure(g, d));
        let pair = HydrostaticReference::Pair;
        let local = HydrostaticReference::Local;
        for za in [0.0, 0.1, 0.226] {
            let rel = |reference, dz: f64| {
                let step = rho(za + dz) - rho(za);
                (
                    residual(&eos, g, reference, za, za + dz) / step,
                    residual(&eos, g, reference, za + dz, za) / step,
                )
            };
            let ((down, up), (half, _)) = (rel(pair, 0.074), rel(pair, 0.037));
            let (l_down, l_up) = rel(local, 0.074);
            eprintln!(
                "depth {za}: pair {down:e} / {up:e} (dz / 2: {half:e}), local {l_down:e} / \
                 {l_up:e}, of the pair's density step"
            );
            // Measured: the local reference leaves +1.17e-3 to +1.23e-3 of the step seen
            // from either particle (one sign: a density source at every particle once summed
            // over the neighbours); the pair's mean -6.5e-6 to -5.9e-6 seen from above and
            // the same with the opposite sign from below (antisymmetric to round-off: the sum
            // of the two measured 0 to 2e-21), a quarter of that at half the distance (the
            // third order of the residual over the first order of the step). Bounds: the
            // antisymmetry to 1e-15 of the step (round-off of the two series), the size 1e-5
            // (the largest measured plus half), the scaling within 0.2 to 0.3 (ideal 0.25).
            assert!(
                l_down > 1e-3 && l_up > 1e-3,
                "local at {za}: {l_down:e} {l_up:e}"
            );
            assert!((down + up).abs() < 1e-15, "pair at {za}: {down:e} + {up:e}");
            assert!(down.abs() < 1e-5, "pair at {za}: {down:e}");
            assert!(
                (0.2..0.3).contains(&(half / down)),
                "pair at {za}: {half:e} / {down:e}"
            );
        }
    }

    #[test]
    fn series_matches_powf() {
        let ig = 1.0 / 7.0;
        for &e in &[-0.05, -0.0199, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 0.0199, 0.05] {
            let want = (1.0f64 + e).powf(ig) - 1.0;
            let got = pow_inv_gamma_minus_one(e, ig, &binomial_series(ig));
            assert!(
                (got - want).abs() <= 5e-8 * want.abs() + 1e-16,
                "{e}: {got} vs {want}"
            );
        }
    }
}
