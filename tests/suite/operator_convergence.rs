//! h^2 convergence of the SPH operators at fixed h/dp (regular lattice) and what survives on
//! a seeded jittered lattice. See `sphwave::convergence` for the field, the box and the error.
//!
//! Regular lattice, every kernel, 2D (h = 0.04 -> 0.005 m, three halvings) and 3D
//! (0.04 -> 0.01 m, two halvings), h/dp from `RECOMMENDED_H_OVER_DP_*`: the observed orders of
//! interpolation and of the gradient (plain, difference and corrected forms) lie in
//! [1.85, 2.15]. The Brookshaw/Morris Laplacian is reported and its saturation asserted: at
//! fixed h/dp its error tends to a constant (about 1-2 % of |lap f| here).
//!
//! Jittered lattice (each coordinate moved by up to 0.1 dp, PCG64 seed 42): the symmetry that
//! cancels the discretisation error is gone. What holds, asserted:
//! - the corrected gradient (Bonet & Lok) stays close to second order (>= 1.7 over each halving);
//! - the difference-form gradient and the interpolation stall (order over the last of three
//!   halvings < 0.5, and falling), the interpolation at the level of the Shepard deviation:
//!   rms error within a factor 2 of rms(S - 1) * rms(f);
//! - the plain-form gradient diverges like 1/h (order < -0.7 over the last halving): its
//!   zeroth-order error sum_b V_b f_a grad W_ab ~ f_a * jitter / h does not cancel.

use sphwave::convergence::{
    LatticeKind, LevelErrors, RECOMMENDED_H_OVER_DP_2D, RECOMMENDED_H_OVER_DP_3D, StudyConfig,
    observed_orders, study,
};
use sphwave::kernel::{CubicSpline, Kernel, QuinticSpline, WendlandC2, WendlandC4};

fn orders(rows: &[LevelErrors], f: fn(&LevelErrors) -> f64) -> Vec<f64> {
    observed_orders(&rows.iter().map(f).collect::<Vec<_>>())
}

fn cfg(d: usize, kernel_index: usize, lattice: LatticeKind) -> StudyConfig {
    if d == 2 {
        StudyConfig {
            h0: 0.04,
            levels: 4,
            h_over_dp: RECOMMENDED_H_OVER_DP_2D[kernel_index],
            eval_half_width: 0.2,
            lattice,
        }
    } else {
        StudyConfig {
            h0: 0.04,
            levels: 3,
            h_over_dp: RECOMMENDED_H_OVER_DP_3D[kernel_index],
            eval_half_width: 0.05,
            lattice,
        }
    }
}

fn regular<K: Kernel, const D: usize>(kernel_index: usize) {
    let rows = study::<f64, K, D>(&cfg(D, kernel_index, LatticeKind::Regular)).unwrap();
    let name = format!("{} {}D", K::NAME, D);
    for (what, o) in [
        ("interpolation", orders(&rows, |r| r.interpolation)),
        ("gradient (plain)", orders(&rows, |r| r.gradient_plain)),
        (
            "gradient (difference)",
            orders(&rows, |r| r.gradient_difference),
        ),
        (
            "gradient (corrected)",
            orders(&rows, |r| r.gradient_corrected),
        ),
    ] {
        for x in &o {
            assert!((1.85..=2.15).contains(x), "{name} {what}: orders {o:?}");
        }
    }
    let lap = orders(&rows, |r| r.laplacian);
    let last = rows.last().unwrap();
    // |lap f| = (sum k^2) |f|: rms of the exact Laplacian over the box, from rms(f) ~ 1/2^(d/2).
    let k2: f64 = [4.0, 2.25, 1.0][..D].iter().sum::<f64>() * std::f64::consts::PI.powi(2);
    let rms_lap = k2 * 0.5f64.powf(D as f64 / 2.0);
    assert!(
        last.laplacian < 0.03 * rms_lap,
        "{name} Laplacian error {}",
        last.laplacian
    );
    assert!(
        *lap.last().unwrap() < 0.5,
        "{name} Laplacian orders {lap:?} (saturation expected)"
    );
    println!(
        "{name}: Laplacian errors {:?} orders {lap:?}",
        rows.iter().map(|r| r.laplacian).collect::<Vec<_>>()
    );
}

fn jittered<K: Kernel, const D: usize>(kernel_index: usize) {
    let lattice = LatticeKind::Jittered {
        amplitude: 0.1,
        seed: 42,
    };
    // One more level in 3D than the regular study (h down to 0.005 m) to reach the plateau.
    let c = cfg(D, kernel_index, lattice);
    let c = StudyConfig { levels: 4, ..c };
    let rows = study::<f64, K, D>(&c).unwrap();
    let name = format!("{} {}D jittered", K::NAME, D);
    let oc = orders(&rows, |r| r.gradient_corrected);
    assert!(
        oc.iter().all(|&o| o >= 1.7),
        "{name} corrected gradient orders {oc:?}"
    );
    let stall = 0.5;
    let od = orders(&rows, |r| r.gradient_difference);
    assert!(
        *od.last().unwrap() < stall && od.last() < od.first(),
        "{name} difference gradient orders {od:?}"
    );
    let oi = orders(&rows, |r| r.interpolation);
    assert!(
        *oi.last().unwrap() < stall && oi.last() < oi.first(),
        "{name} interpolation orders {oi:?}"
    );
    let op = orders(&rows, |r| r.gradient_plain);
    assert!(
        *op.last().unwrap() < -0.7,
        "{name} plain gradient orders {op:?}"
    );
    let last = rows.last().unwrap();
    let floor = last.shepard_deviation * 0.5f64.powf(D as f64 / 2.0);
    let ratio = last.interpolation / floor;
    assert!(
        (0.5..=2.0).contains(&ratio),
        "{name}: interpolation {} vs Shepard floor {floor}",
        last.interpolation
    );
}

#[test]
fn wendland_c2_2d() {
    regular::<WendlandC2, 2>(0);
    jittered::<WendlandC2, 2>(0);
}

#[test]
fn wendland_c4_2d() {
    regular::<WendlandC4, 2>(1);
    jittered::<WendlandC4, 2>(1);
}

#[test]
fn cubic_spline_2d() {
    regular::<CubicSpline, 2>(2);
    jittered::<CubicSpline, 2>(2);
}

#[test]
fn quintic_spline_2d() {
    regular::<QuinticSpline, 2>(3);
    jittered::<QuinticSpline, 2>(3);
}

#[test]
fn wendland_c2_3d() {
    regular::<WendlandC2, 3>(0);
    jittered::<WendlandC2, 3>(0);
}

#[test]
fn wendland_c4_3d() {
    regular::<WendlandC4, 3>(1);
}

#[test]
fn cubic_spline_3d() {
    regular::<CubicSpline, 3>(2);
}

#[test]
fn quintic_spline_3d() {
    regular::<QuinticSpline, 3>(3);
    jittered::<QuinticSpline, 3>(3);
}
