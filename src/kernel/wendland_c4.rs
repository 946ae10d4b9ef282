//! The Wendland C4 kernel, Wendland (1995), Adv. Comput. Math. 4; constants as in
//! Dehnen & Aly (2012), MNRAS 425.

use super::Kernel;
use crate::real::Real;

/// Wendland C4: `f = (1 - q/2)^6 (35/12 q^2 + 3 q + 1)` for `q < 2`.
///
/// Normalisation 27/32 (1D, derived by exact integration of this shape), 9/(4 pi) (2D),
/// 495/(256 pi) (3D); support 2h. `df/dq = -(14/3) q (1 + 5q/2) (1 - q/2)^5`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WendlandC4;

impl Kernel for WendlandC4 {
    const NAME: &'static str = "Wendland C4";
    const SUPPORT: f64 = 2.0;
    const JOINS: &'static [f64] = &[2.0];

    fn sigma(d: usize) -> Option<f64> {
        match d {
            1 => Some(27.0 / 32.0),
            2 => Some(9.0 / (4.0 * std::f64::consts::PI)),
            3 => Some(495.0 / (256.0 * std::f64::consts::PI)),
            _ => None,
        }
    }

    #[inline(always)]
    fn f<T: Real>(q: T) -> T {
        if q < T::lit(2.0) {
            let u = T::one() - T::lit(0.5) * q;
            let u3 = u * u * u;
            u3 * u3 * ((T::lit(35.0 / 12.0) * q + T::lit(3.0)) * q + T::one())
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
            let u2 = u * u;
            T::lit(-14.0 / 3.0) * (T::one() + T::lit(2.5) * q) * u2 * u2 * u
        } else {
            T::zero()
        }
    }

    fn second_moment(d: usize) -> Option<f64> {
        match d {
            1 => Some(12.0 / 55.0),
            2 => Some(14.0 / 33.0),
            3 => Some(8.0 / 13.0),
            _ => None,
        }
    }
}
