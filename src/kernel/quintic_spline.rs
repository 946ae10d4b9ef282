//! The quintic B-spline kernel, Morris, Fox & Zhu (1997), J. Comput. Phys. 136.

use super::Kernel;
use crate::real::Real;

/// Quintic spline, support 3h: `f = (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5`, each term dropped
/// where its base is negative.
///
/// Normalisation 1/120 (1D), 7/(478 pi) (2D), 1/(120 pi) (3D; PySPH's 3/(359 pi) is 0.28 % off).
/// For `q < 1` the derivative is evaluated in expanded form,
/// `df/dq = -120 q + 120 q^3 - 50 q^4`, to avoid cancellation near `q = 0`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct QuinticSpline;

#[inline(always)]
fn pow4<T: Real>(x: T) -> T {
    let x2 = x * x;
    x2 * x2
}

impl Kernel for QuinticSpline {
    const NAME: &'static str = "quintic spline";
    const SUPPORT: f64 = 3.0;
    const JOINS: &'static [f64] = &[1.0, 2.0, 3.0];

    fn sigma(d: usize) -> Option<f64> {
        match d {
            1 => Some(1.0 / 120.0),
            2 => Some(7.0 / (478.0 * std::f64::consts::PI)),
            3 => Some(1.0 / (120.0 * std::f64::consts::PI)),
            _ => None,
        }
    }

    #[inline(always)]
    fn f<T: Real>(q: T) -> T {
        let (one, two, three) = (T::one(), T::lit(2.0), T::lit(3.0));
        if q < one {
            // 66 - 60 q^2 + 30 q^4 - 10 q^5 (the expanded sum of the three terms)
            let q2 = q * q;
            T::lit(66.0) + q2 * (T::lit(-60.0) + q2 * (T::lit(30.0) - T::lit(10.0) * q))
        } else if q < two {
            let (a, b) = (three - q, two - q);
            pow4(a) * a - T::lit(6.0) * pow4(b) * b
        } else if q < three {
            let a = three - q;
            pow4(a) * a
        } else {
            T::zero()
        }
    }

    #[inline(always)]
    fn df<T: Real>(q: T) -> T {
        let (one, two, three) = (T::one(), T::lit(2.0), T::lit(3.0));
        if q < one {
            q * Self::df_over_q(q)
        } else if q < two {
            T::lit(-5.0) * pow4(three - q) + T::lit(30.0) * pow4(two - q)
        } else if q < three {
            T::lit(-5.0) * pow4(three - q)
        } else {
            T::zero()
        }
    }

    #[inline(always)]
    fn df_over_q<T: Real>(q: T) -> T {
        if q < T::one() {
            let q2 = q * q;
            T::lit(-120.0) + q2 * (T::lit(120.0) - T::lit(50.0) * q)
        } else {
            Self::df(q) / q
        }
    }

    fn second_moment(d: usize) -> Option<f64> {
        match d {
            1 => Some(1.0 / 2.0),
            2 => Some(2771.0 / 2868.0),
            3 => Some(7.0 / 5.0),
            _ => None,
        }
    }
}
