//! The cubic B-spline kernel, Monaghan & Lattanzio (1985), Astron. Astrophys. 149.

use super::Kernel;
use crate::real::Real;

/// Cubic spline: `f = 1 - 1.5 q^2 + 0.75 q^3` for `q < 1`, `0.25 (2 - q)^3` for `1 <= q < 2`.
///
/// Normalisation 2/3 (1D), 10/(7 pi) (2D), 1/pi (3D); support 2h.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    const NAME: &'static str = "cubic spline";
    const SUPPORT: f64 = 2.0;
    const JOINS: &'static [f64] = &[1.0, 2.0];

    fn sigma(d: usize) -> Option<f64> {
        match d {
            1 => Some(2.0 / 3.0),
            2 => Some(10.0 / (7.0 * std::f64::consts::PI)),
            3 => Some(1.0 / std::f64::consts::PI),
            _ => None,
        }
    }

    #[inline(always)]
    fn f<T: Real>(q: T) -> T {
        let one = T::one();
        let two = T::lit(2.0);
        if q < one {
            one - T::lit(1.5) * q * q + T::lit(0.75) * q * q * q
        } else if q < two {
            let u = two - q;
            T::lit(0.25) * u * u * u
        } else {
            T::zero()
        }
    }

    #[inline(always)]
    fn df<T: Real>(q: T) -> T {
        let one = T::one();
        let two = T::lit(2.0);
        if q < one {
            q * (T::lit(-3.0) + T::lit(2.25) * q)
        } else if q < two {
            let u = two - q;
            T::lit(-0.75) * u * u
        } else {
            T::zero()
        }
    }

    #[inline(always)]
    fn df_over_q<T: Real>(q: T) -> T {
        let one = T::one();
        let two = T::lit(2.0);
        if q < one {
            T::lit(-3.0) + T::lit(2.25) * q
        } else if q < two {
            let u = two - q;
            T::lit(-0.75) * u * u / q
        } else {
            T::zero()
        }
    }

    fn second_moment(d: usize) -> Option<f64> {
        match d {
            1 => Some(1.0 / 3.0),
            2 => Some(31.0 / 49.0),
            3 => Some(9.0 / 10.0),
            _ => None,
        }
    }
}
