//! Discrete (particle) consistency on a regular lattice, f32 and f64: the Shepard sum tends to
//! 1 and the gradient-consistency matrix `sum_b V_b r_ab (outer) grad W_ab` to `-I` as h/dp
//! grows (Quinlan, Basa & Lastiwka 2006).

use nalgebra::SMatrix;
use sphwave::Real;
use sphwave::kernel::{CubicSpline, Kernel, QuinticSpline, WendlandC2, WendlandC4};
use sphwave::lattice;
use sphwave::operators::SphOperators;

/// (|S - 1|, max |L + I|) at the lattice site nearest the origin, lattice spacing 1.
fn deviations<T: Real, K: Kernel, const D: usize>(h_over_dp: f64) -> (f64, f64) {
    let m = (K::SUPPORT * h_over_dp).ceil() + 2.0;
    let pts = lattice::regular::<T, D>([-m; D], [m; D], 1.0).unwrap();
    let vol = vec![T::one(); pts.len()];
    let ops = SphOperators::<T, K, D>::new(&pts, &vol, T::lit(h_over_dp)).unwrap();
    let a = (0..pts.len())
        .min_by(|&i, &j| pts[i].norm().partial_cmp(&pts[j].norm()).unwrap())
        .unwrap();
    let s = (ops.shepard(a).to_f64_lossless() - 1.0).abs();
    let l = (ops.gradient_consistency(a) + SMatrix::<T, D, D>::identity())
        .map(|x| x.to_f64_lossless())
        .amax();
    (s, l)
}

/// From h/dp = 1.5 to 4 both deviations fall by a factor of at least 20 (measured in f64: 40 to
/// 1e6 depending on the kernel), and at h/dp = 4 they are below `s_tol` and `l_tol`: about twice
/// the values measured in f64, or the f32 round-off floor of sums of up to 2000 terms (1e-5).
fn check<T: Real, K: Kernel, const D: usize>(s_tol: f64, l_tol: f64) {
    let floor = if T::EPS > 1e-10 { 1e-5 } else { 0.0 };
    let (s0, l0) = deviations::<T, K, D>(1.5);
    let (s1, l1) = deviations::<T, K, D>(4.0);
    let name = format!("{} {}D {}", K::NAME, D, std::any::type_name::<T>());
    assert!(s1 < s_tol.max(floor), "{name}: |S-1| = {s1:e} at h/dp = 4");
    assert!(l1 < l_tol.max(floor), "{name}: |L+I| = {l1:e} at h/dp = 4");
    assert!(s0 > 20.0 * s1, "{name}: |S-1| {s0:e} -> {s1:e}");
    assert!(l0 > 20.0 * l1, "{name}: |L+I| {l0:e} -> {l1:e}");
}

fn all<T: Real>() {
    check::<T, WendlandC2, 2>(8e-5, 1e-5);
    check::<T, WendlandC4, 2>(7e-6, 2.5e-5);
    check::<T, CubicSpline, 2>(2.5e-6, 3e-4);
    check::<T, QuinticSpline, 2>(1e-9, 1.2e-6);
    check::<T, WendlandC2, 3>(2e-5, 4e-6);
    check::<T, WendlandC4, 3>(2.5e-6, 6e-6);
    check::<T, CubicSpline, 3>(1.5e-5, 3.5e-5);
    check::<T, QuinticSpline, 3>(4e-8, 3e-7);
}

#[test]
fn shepard_and_gradient_matrix_converge_f64() {
    all::<f64>();
}

#[test]
fn shepard_and_gradient_matrix_converge_f32() {
    all::<f32>();
}

#[test]
fn f32_and_f64_agree_to_single_precision() {
    let (s32, l32) = deviations::<f32, WendlandC2, 2>(2.0);
    let (s64, l64) = deviations::<f64, WendlandC2, 2>(2.0);
    assert!((s32 - s64).abs() < 2e-6, "{s32} vs {s64}");
    assert!((l32 - l64).abs() < 2e-6, "{l32} vs {l64}");
}
