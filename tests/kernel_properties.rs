//! Property tests of every kernel: positivity, compact support, symmetry, odd gradient,
//! derivative against a central difference, continuity at the piecewise joins, monotone
//! decrease. Random h and r via proptest.

use proptest::prelude::*;
use sphwave::dim::Vector;
use sphwave::kernel::{CubicSpline, Kernel, KernelContext, QuinticSpline, WendlandC2, WendlandC4};

fn ctx<K: Kernel, const D: usize>(h: f64) -> KernelContext<f64, K, D> {
    KernelContext::new(h).expect("valid h")
}

/// All checks for one kernel and dimension at smoothing length `h` and `q = r/h`.
fn check_point<K: Kernel, const D: usize>(h: f64, q: f64) -> Result<(), TestCaseError> {
    let k = ctx::<K, D>(h);
    let r = q * h;
    let w = k.w(r);
    prop_assert!(w >= 0.0, "W < 0 at q = {q}");
    prop_assert_eq!(w, k.w(-r), "W(r) != W(-r)");
    prop_assert_eq!(k.dw_dr(-r), -k.dw_dr(r), "dW/dr not odd");
    if q >= K::SUPPORT {
        prop_assert_eq!(w, 0.0);
        prop_assert_eq!(k.dw_dr(r), 0.0);
        prop_assert_eq!(k.grad_factor(r), 0.0);
    } else {
        prop_assert!(w > 0.0, "W = 0 inside the support at q = {q}");
        // Monotone decrease: dW/dr <= 0 inside the support.
        prop_assert!(k.dw_dr(r) <= 0.0, "dW/dr > 0 at q = {q}");
    }
    // dW/dr against a central difference (O(eps^2) truncation, round-off W/eps); step and
    // tolerance scaled by h so they are independent of the units. Skip steps straddling r = 0.
    let eps = 1e-6 * h;
    if r > 2.0 * eps {
        let fd = (k.w(r + eps) - k.w(r - eps)) / (2.0 * eps);
        let scale = k.w(0.0) / h;
        prop_assert!(
            (fd - k.dw_dr(r)).abs() <= 1e-6 * scale,
            "dW/dr = {} but central difference {} at q = {q}",
            k.dw_dr(r),
            fd
        );
    }
    // grad_factor * r = dW/dr.
    let g = k.grad_factor(r) * r;
    prop_assert!((g - k.dw_dr(r)).abs() <= 1e-12 * (k.w(0.0) / h));
    Ok(())
}

/// grad W is odd in the separation vector and points along it.
fn check_gradient<K: Kernel, const D: usize>(
    h: f64,
    v: Vector<f64, D>,
) -> Result<(), TestCaseError> {
    let k = ctx::<K, D>(h);
    let g = k.grad_w(&v);
    let gm = k.grad_w(&(-v));
    prop_assert_eq!(g, -gm);
    let r = v.norm();
    if r > 0.0 {
        // Parallel to r_ab with magnitude |dW/dr|.
        let expect = v * (k.dw_dr(r) / r);
        prop_assert!((g - expect).norm() <= 1e-12 * (k.w(0.0) / h));
    }
    let (w2, g2) = k.w_and_grad(&v);
    prop_assert_eq!(w2, k.w(r));
    prop_assert_eq!(g2, g);
    Ok(())
}

fn check_joins<K: Kernel, const D: usize>(h: f64) -> Result<(), TestCaseError> {
    let k = ctx::<K, D>(h);
    let s0 = k.w(0.0);
    for &j in K::JOINS {
        let r = j * h;
        let d = 1e-9 * h;
        // W and dW/dr continuous across the join: the jump over 2e-9 h is O(1e-9) of the scale.
        prop_assert!(
            (k.w(r - d) - k.w(r + d)).abs() <= 1e-8 * s0,
            "W jumps at q = {j}"
        );
        prop_assert!(
            (k.dw_dr(r - d) - k.dw_dr(r + d)).abs() <= 1e-7 * s0 / h,
            "dW/dr jumps at q = {j}"
        );
    }
    Ok(())
}

macro_rules! kernel_props {
    ($name:ident, $k:ty) => {
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(256))]
                #[test]
                fn pointwise_2d(h in 1e-4f64..10.0, q in 0.0f64..4.0) { check_point::<$k, 2>(h, q)?; }
                #[test]
                fn pointwise_3d(h in 1e-4f64..10.0, q in 0.0f64..4.0) { check_point::<$k, 3>(h, q)?; }
                #[test]
                fn pointwise_1d(h in 1e-4f64..10.0, q in 0.0f64..4.0) { check_point::<$k, 1>(h, q)?; }
                #[test]
                fn gradient_2d(h in 1e-3f64..10.0, x in -4.0f64..4.0, y in -4.0f64..4.0) {
                    check_gradient::<$k, 2>(h, Vector::<f64, 2>::new(x * h, y * h))?;
                }
                #[test]
                fn gradient_3d(h in 1e-3f64..10.0, x in -3.0f64..3.0, y in -3.0f64..3.0, z in -3.0f64..3.0) {
                    check_gradient::<$k, 3>(h, Vector::<f64, 3>::new(x * h, y * h, z * h))?;
                }
                #[test]
                fn joins(h in 1e-3f64..10.0) {
                    check_joins::<$k, 2>(h)?;
                    check_joins::<$k, 3>(h)?;
                }
                #[test]
                fn monotone(h in 1e-3f64..10.0, q1 in 0.0f64..3.0, q2 in 0.0f64..3.0) {
                    let k = ctx::<$k, 2>(h);
                    let (a, b) = if q1 <= q2 { (q1, q2) } else { (q2, q1) };
                    prop_assert!(k.w(a * h) >= k.w(b * h));
                }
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
    let k = ctx::<WendlandC2, 2>(0.5);
    assert!((k.w(0.0) - 7.0 / std::f64::consts::PI).abs() < 1e-14);
    // Cubic spline 3D at q = 1: f = 0.25, W = 0.25 / (pi h^3).
    let k = ctx::<CubicSpline, 3>(2.0);
    assert!((k.w(2.0) - 0.25 / (8.0 * std::f64::consts::PI)).abs() < 1e-15);
    // Quintic 1D at q = 0: f = 66 -> W = 66 / 120 / h.
    let k = ctx::<QuinticSpline, 1>(1.0);
    assert!((k.w(0.0) - 0.55).abs() < 1e-15);
    // Wendland C4 2D at q = 1: f = (1/2)^6 (35/12 + 4) = 83/768.
    let k = ctx::<WendlandC4, 2>(1.0);
    let want = 9.0 / (4.0 * std::f64::consts::PI) * 83.0 / 768.0;
    assert!((k.w(1.0) - want).abs() < 1e-15);
}
