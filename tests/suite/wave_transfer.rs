//! Biesel transfer functions and the Madsen second-order correction.

use sphwave::wave::transfer::{
    flap_height_to_stroke, flap_height_to_stroke_seed, madsen_second_harmonic,
    piston_height_to_stroke, piston_height_to_stroke_double_angle,
};

fn kh_grid(n: usize, lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| lo * (hi / lo).powf(i as f64 / n as f64))
}

#[test]
fn piston_two_forms_agree_to_1e12() {
    let mut worst = 0.0f64;
    for kh in kh_grid(2000, 1e-3, 50.0) {
        let a = piston_height_to_stroke(kh).unwrap();
        let b = piston_height_to_stroke_double_angle(kh).unwrap();
        let r = (a / b - 1.0).abs();
        worst = worst.max(r);
        assert!(r < 1e-12, "kh = {kh}: {a} vs {b}");
    }
    eprintln!("piston forms: worst relative difference {worst:e}");
}

#[test]
fn flap_matches_seed_form() {
    // Nunziata (2025), eq. 3.15, evaluated literally loses digits to the cancellation in
    // 1 - cosh + kh sinh ~ kh^2 / 2: about 1e-16 / (kh^2 / 2) relative; 1e-12 from kh = 0.05.
    for kh in kh_grid(2000, 0.05, 50.0) {
        let a = flap_height_to_stroke(kh).unwrap();
        let b = flap_height_to_stroke_seed(kh).unwrap();
        assert!((a / b - 1.0).abs() < 1e-12, "kh = {kh}: {a} vs {b}");
    }
}

#[test]
fn shallow_limits() {
    // Piston: H/S = kh (1 + O(kh^4)); flap: H/S = kh / 2 (1 + O(kh^2)).
    for kh in [1e-4, 1e-3] {
        let p = piston_height_to_stroke(kh).unwrap();
        assert!((p / kh - 1.0).abs() < kh * kh, "piston {kh}: {p}");
        let f = flap_height_to_stroke(kh).unwrap();
        assert!((f / (0.5 * kh) - 1.0).abs() < kh, "flap {kh}: {f}");
    }
}

#[test]
fn deep_limits() {
    // Piston: 2 - O(kh e^{-2kh}); flap: 2 (kh - 1) / kh + O(e^{-kh}).
    assert!((piston_height_to_stroke(30.0).unwrap() - 2.0).abs() < 1e-14);
    assert!((piston_height_to_stroke(1e4).unwrap() - 2.0).abs() < 1e-15);
    let kh = 40.0;
    assert!((flap_height_to_stroke(kh).unwrap() - 2.0 * (kh - 1.0) / kh).abs() < 1e-14);
    assert!((flap_height_to_stroke(1e7).unwrap() - 2.0).abs() < 1e-6);
}

#[test]
fn transfer_is_increasing_and_flap_below_piston() {
    let mut prev = (0.0, 0.0);
    for kh in kh_grid(500, 1e-3, 50.0) {
        let p = piston_height_to_stroke(kh).unwrap();
        let f = flap_height_to_stroke(kh).unwrap();
        // The piston reaches 2.0 exactly in f64 near kh = 21: non-decreasing there.
        assert!(p >= prev.0 && f > prev.1, "not increasing at {kh}");
        assert!(p > prev.0 || p == 2.0, "piston stalls below 2 at {kh}");
        assert!(f < p, "flap {f} >= piston {p} at kh = {kh}");
        prev = (p, f);
    }
}

#[test]
fn madsen_matches_formula() {
    // X2 = H^2/(32 h) (3 cosh(kh)/sinh^3(kh) - 2/m1), m1 = 2 sinh^2/(sinh cosh + kh),
    // evaluated here literally, independently of the library's overflow-free form.
    for &(height, depth, kh) in &[
        (0.1, 1.0, 0.5),
        (0.05, 0.6, 1.0),
        (0.2, 3.0, 2.5),
        (0.1, 1.5, 6.0),
    ] {
        let (s, c) = (f64::sinh(kh), f64::cosh(kh));
        let m1 = 2.0 * s * s / (s * c + kh);
        let expected = height * height / (32.0 * depth) * (3.0 * c / (s * s * s) - 2.0 / m1);
        let got = madsen_second_harmonic(height, depth, kh).unwrap();
        assert!(
            (got / expected - 1.0).abs() < 1e-13,
            "{height} {depth} {kh}: {got} vs {expected}"
        );
    }
    // Deep water: -H^2 / (32 h).
    let got = madsen_second_harmonic(0.1, 2.0, 40.0).unwrap();
    assert!((got + 0.01 / 64.0).abs() < 1e-15);
}

#[test]
fn bad_kh_is_an_error() {
    for kh in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(piston_height_to_stroke(kh).is_err());
        assert!(flap_height_to_stroke(kh).is_err());
    }
    assert!(madsen_second_harmonic(-0.1, 1.0, 1.0).is_err());
    assert!(madsen_second_harmonic(0.1, 0.0, 1.0).is_err());
}
