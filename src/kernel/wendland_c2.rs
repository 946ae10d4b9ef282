//! The Wendland C2 kernel, Wendland (1995), Adv. Comput. Math. 4, in the DualSPHysics form.

use super::Kernel;
use crate::real::Real;

/// Wendland C2 (quintic Wendland): `f = (1 - q/2)^4 (2q + 1)` for `q < 2`.
///
/// Normalisation 3/4 (1D), 7/(4 pi) (2D), 21/(16 pi) (3D); support 2h. The DualSPHysics
/// default kernel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    const NAME: &'static str = "Wendland C2";
    const SUPPORT: f64 = 2.0;
    const JOINS: &'static [f64] = &[2.0];

    fn sigma(d: usize) -> Option<f64> {
        match d {
            1 => Some(3.0 / 4.0),
            2 => Some(7.0 / (4.0 * std::f64::consts::PI)),
            3 => Some(21.0 / (16.0 * std::f64::consts::PI)),
            _ => None,
        }
    }

    #[inline(always)]
    fn f<T: Real>(q: T) -> T {
        if q < T::lit(2.0) {
            let u = T::one() - T::lit(0.5) * q;
            let u2 = u * u;
            u2 * u2 * (T::lit(2.0) * q + T::one())
        } else {
            T::zero()
        }
    }

    #[inline(always)]
    fn df<T: Real>(q: T) -> T {
        q * Self::df_over_q(q)
    }

    #[inline(always)]
    fn df_over_q<T: Real>(q: T) -> T {
        if q < T::lit(2.0) {
            let u = T::one() - T::lit(0.5) * q;
            T::lit(-5.0) * u * u * u
        } else {
            T::zero()
        }
    }

    fn second_moment(d: usize) -> Option<f64> {
        match d {
            1 => Some(2.0 / 7.0),
            2 => Some(5.0 / 9.0),
            3 => Some(4.0 / 5.0),
            _ => None,
        }
    }
}
