//! Property tests of every kernel's own functions, the shape `f(q)`, `df = df/dq` and
//! `df_over_q` of the `Kernel` trait (random q and separation vectors via proptest), so that
//! nothing holds merely because `KernelContext` takes `|r|`:
//! - positivity inside the support, exactly zero (with both derivatives) outside it, monotone
//!   decrease;
//! - `df` against a central difference of `f`, and `df_over_q * q = df`;
//! - symmetry: `W(r) = sigma/h^d f(|r|/h)` is even by being radial, and that even function is
//!   smooth at `r = 0` only if `df(0) = 0` and `f(q) - f(0) = f''(0) q^2 / 2 + O(q^3)` with
//!   `f''(0) = df_over_q(0)`: checked, since a shape with a linear term would give a cusp;
//! - odd gradient: the gradient built from `df_over_q` (`grad W = sigma/h^(d+2) df_over_q(q)
//!   r_vec`, the pair loop's form) against a central difference of the scalar field
//!   `f(|r|/h)` in every Cartesian direction, at `r_vec` and `-r_vec`, so that its oddness is
//!   that of the true gradient of the kernel;
//! - continuity of `f` and `df` at the piecewise joins;
//! - the f32 evaluation (what the f32 pair loop runs) against f64;
//! - `KernelContext`'s precomputed factors against `sigma_d / h^d` times the shape functions.

use proptest::prelude::*;
use sphwave::dim::Vector;
use sphwave::kernel::{CubicSpline, Kernel, KernelContext, QuinticSpline, WendlandC2, WendlandC4};

/// The scale of `f` (its peak) and of its derivatives, for tolerances.
fn peak<K: Kernel>() -> f64 {
    K::f(0.0f64)
}

/// Pointwise checks of the shape functions at `q >= 0`.
fn check_shape<K: Kernel>(q: f64) -> Result<(), TestCaseError> {
    let (f, df, dfq) = (K::f(q), K::df(q), K::df_over_q(q));
    let s0 = peak::<K>();
    if q >= K::SUPPORT {
        prop_assert_eq!(f, 0.0, "f != 0 outside the support at q = {}", q);
        prop_assert_eq!(df, 0.0);
        prop_assert_eq!(dfq, 0.0);
        return Ok(());
    }
    prop_assert!(f > 0.0, "f = {} inside the support at q = {}", f, q);
    prop_assert!(df <= 0.0, "df/dq = {} > 0 at q = {}", df, q);
    // df against a central difference of f: truncation O(eps^2 f'''), round-off
    // O(1e-16 f(0) / eps); eps = 1e-6 puts both below 1e-9 f(0). Skip steps straddling 0.
    let eps = 1e-6;
    if q > 2.0 * eps {
        let fd = (K::f(q + eps) - K::f(q - eps)) / (2.0 * eps);
        prop_assert!(
            (fd - df).abs() <= 1e-6 * s0,
            "df/dq = {} but central difference {} at q = {}",
            df,
            fd,
            q
        );
    }
    // df_over_q is df / q (evaluated separately, in expanded form near 0 for some kernels).
    prop_assert!(
        (dfq * q - df).abs() <= 1e-12 * s0,
        "df_over_q * q = {} != df = {} at q = {}",
        dfq * q,
        df,
        q
    );
    Ok(())
}

/// Smoothness of the even extension at the origin, for `0 < q <= 1e-2`.
fn check_origin<K: Kernel>(q: f64) -> Result<(), TestCaseError> {
    prop_assert_eq!(K::df(0.0f64), 0.0, "df(0) != 0: W has a cusp at r = 0");
    let f2 = K::df_over_q(0.0f64); // f''(0)
    prop_assert!(f2 < 0.0 && f2.is_finite());
    // (f(q) - f(0)) / q^2 -> f''(0) / 2 with an error c3 q, c3 the q^3 coefficient of f at 0:
    // 5/2 (Wendland C2), 3/4 (cubic), 0 (Wendland C4, quintic), each at most |f''(0)| / 2.
    // Bound |f''(0)| q, plus the round-off of f(q) - f(0) over q^2 (1e-16 f(0) / q^2).
    let ratio = (K::f(q) - K::f(0.0)) / (q * q);
    prop_assert!(
        (ratio - 0.5 * f2).abs() <= f2.abs() * q + 1e-15 * peak::<K>() / (q * q),
        "(f(q) - f(0)) / q^2 = {} but f''(0) / 2 = {} at q = {}",
        ratio,
        0.5 * f2,
        q
    );
    // df_over_q continuous at 0, so grad W = df_over_q(q) r_vec is continuous through r = 0:
    // df_over_q(q) = f''(0) + 3 c3 q + O(q^2), 3 c3 at most 1.5 |f''(0)|; bound twice that.
    prop_assert!((K::df_over_q(q) - f2).abs() <= f2.abs() * 3.0 * q);
    Ok(())
}

/// The gradient of the scalar field `f(|x|)` (unit h) from `df_over_q`, against central
/// differences of `f` in every direction, at `x` and `-x`.
fn check_gradient<K: Kernel, const D: usize>(x: Vector<f64, D>) -> Result<(), TestCaseError> {
    let field = |y: &Vector<f64, D>| K::f(y.norm());
    let eps = 1e-6;
    let s0 = peak::<K>();
    for sign in [1.0, -1.0] {
        let v = x * sign;
        let r = v.norm();
        let analytic = v * K::df_over_q(r);
        for k in 0..D {
            let mut e = Vector::<f64, D>::zeros();
            e[k] = eps;
            let fd = (field(&(v + e)) - field(&(v - e))) / (2.0 * eps);
            prop_assert!(
                (fd - analytic[k]).abs() <= 1e-6 * s0,
                "component {}: df_over_q gives {} but the central difference {} at {:?}",
                k,
                analytic[k],
                fd,
                v
            );
        }
    }
    Ok(())
}

/// `f` and `df` continuous across each join (a jump over 2e-9 is at most O(1e-9) of the
/// scale for a C1 shape).
fn check_joins<K: Kernel>() -> Result<(), TestCaseError> {
    let s0 = peak::<K>();
    for &j in K::JOINS {
        let d = 1e-9;
        prop_assert!(
            (K::f(j - d) - K::f(j + d)).abs() <= 1e-8 * s0,
            "f jumps at q = {}",
            j
        );
        prop_assert!(
            (K::df(j - d) - K::df(j + d)).abs() <= 1e-7 * s0,
            "df/dq jumps at q = {}",
            j
        );
    }
    Ok(())
}

/// The f32 evaluation against f64: a few f32 roundings of the peak (the polynomials take up to
/// about ten operations, each rounding by 2^-24 relative).
fn check_f32<K: Kernel>(q: f64) -> Result<(), TestCaseError> {
    let q32 = q as f32;
    let qq = f64::from(q32);
    let s0 = peak::<K>();
    let tol = 32.0 * f64::from(f32::EPSILON) * s0;
    prop_assert!((f64::from(K::f(q32)) - K::f(qq)).abs() <= tol);
    prop_assert!((f64::from(K::df(q32)) - K::df(qq)).abs() <= 4.0 * tol);
    prop_assert!((f64::from(K::df_over_q(q32)) - K::df_over_q(qq)).abs() <= 4.0 * tol);
    Ok(())
}

/// `KernelContext` at `h` against `sigma_d / h^d` times the shape functions, to round-off.
fn check_context<K: Kernel, const D: usize>(h: f64, q: f64) -> Result<(), TestCaseError> {
    let k = KernelContext::<f64, K, D>::new(h).unwrap();
    let sigma = K::sigma(D).unwrap();
    let norm = sigma / h.powi(D as i32);
    let r = q * h;
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-13 * scale;
    let s0 = norm * peak::<K>();
    prop_assert!(close(k.w(r), norm * K::f(q), s0));
    prop_assert!(close(k.dw_dr(r), norm / h * K::df(q), s0 / h));
    prop_assert!(close(
        k.grad_factor(r),
        norm / (h * h) * K::df_over_q(q),
        s0 / (h * h)
    ));
    Ok(())
}

macro_rules! kernel_props {
    ($name:ident, $k:ty) => {
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(256))]
                #[test]
                fn shape(q in 0.0f64..4.0) { check_shape::<$k>(q)?; }
                #[test]
                fn origin(q in 1e-4f64..1e-2) { check_origin::<$k>(q)?; }
                #[test]
                fn gradient_2d(x in -3.5f64..3.5, y in -3.5f64..3.5) {
                    check_gradient::<$k, 2>(Vector::<f64, 2>::new(x, y))?;
                }
                #[test]
                fn gradient_3d(x in -2.5f64..2.5, y in -2.5f64..2.5, z in -2.5f64..2.5) {
                    check_gradient::<$k, 3>(Vector::<f64, 3>::new(x, y, z))?;
                }
                #[test]
                fn monotone(q1 in 0.0f64..3.5, q2 in 0.0f64..3.5) {
                    let (a, b) = if q1 <= q2 { (q1, q2) } else { (q2, q1) };
                    prop_assert!(<$k>::f(a) >= <$k>::f(b));
                }
                #[test]
                fn f32_matches_f64(q in 0.0f64..3.5) { check_f32::<$k>(q)?; }
                #[test]
                fn context_1d(h in 1e-4f64..10.0, q in 0.0f64..3.5) { check_context::<$k, 1>(h, q)?; }
                #[test]
                fn context_2d(h in 1e-4f64..10.0, q in 0.0f64..3.5) { check_context::<$k, 2>(h, q)?; }
                #[test]
                fn context_3d(h in 1e-4f64..10.0, q in 0.0f64..3.5) { check_context::<$k, 3>(h, q)?; }
            }
            #[test]
            fn joins() {
                check_joins::<$k>().unwrap();
            }
        }
    };
}

kernel_props!(wendland_c2, WendlandC2);
kernel_props!(wendland_c4, WendlandC4);
kernel_props!(cubic_spline, CubicSpline);
kernel_props!(quintic_spline, QuinticSpline);

#[test]
fn bad_smoothing_length_is_an_error() {
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = KernelContext::<f64, WendlandC2, 2>::new(h).unwrap_err();
        assert!(e.to_string().starts_with("h = "), "{e}");
        assert!(KernelContext::<f32, CubicSpline, 3>::new(h as f32).is_err());
    }
    // h so small that h^-(d+2) overflows f32.
    assert!(KernelContext::<f32, WendlandC2, 3>::new(1e-30).is_err());
    // A dimension without a normalisation constant.
    let e = KernelContext::<f64, WendlandC2, 4>::new(1.0).unwrap_err();
    assert!(e.to_string().contains("4 dimension"), "{e}");
}

#[test]
fn peak_values_match_the_closed_form() {
    // W(0) = sigma_d / h^d: Wendland C2 2D at h = 0.5 is 7/(4 pi) * 4.
    let k = KernelContext::<f64, WendlandC2, 2>::new(0.5).unwrap();
    assert!((k.w(0.0) - 7.0 / std::f64::consts::PI).abs() < 1e-14);
    // Cubic spline 3D at q = 1: f = 0.25, W = 0.25 / (pi h^3).
    let k = KernelContext::<f64, CubicSpline, 3>::new(2.0).unwrap();
    assert!((k.w(2.0) - 0.25 / (8.0 * std::f64::consts::PI)).abs() < 1e-15);
    // Quintic 1D at q = 0: f = 66 -> W = 66 / 120 / h.
    let k = KernelContext::<f64, QuinticSpline, 1>::new(1.0).unwrap();
    assert!((k.w(0.0) - 0.55).abs() < 1e-15);
    // Wendland C4 2D at q = 1: f = (1/2)^6 (35/12 + 4) = 83/768.
    let k = KernelContext::<f64, WendlandC4, 2>::new(1.0).unwrap();
    let want = 9.0 / (4.0 * std::f64::consts::PI) * 83.0 / 768.0;
    assert!((k.w(1.0) - want).abs() < 1e-15);
}
