//! Dispersion relation: residual, reference numbers, deep and shallow limits, evanescent
//! modes, bad input.

use proptest::prelude::*;
use sphwave::ConfigError;
use sphwave::wave::dispersion::group_ratio;
use sphwave::wave::{G, LinearWave, evanescent_wavenumbers, wavenumber};
use std::f64::consts::{PI, TAU};

/// omega for a given kh in depth h (exact inverse of the relation).
fn omega_of(kh: f64, h: f64) -> f64 {
    (G * kh / h * kh.tanh()).sqrt()
}

#[test]
fn reference_h1_t1() {
    // h = 1 m, g = 9.81, T = 1 s -> k = 4.02686311, lambda = 1.560318
    // (given to 8 and 6 decimals: tolerances are half a unit of the last digit).
    let w = LinearWave::from_period(1.0, 1.0, G).unwrap();
    assert!((w.k() - 4.02686311).abs() < 5e-9, "k = {}", w.k());
    assert!(
        (w.wavelength() - 1.560318).abs() < 5e-7,
        "L = {}",
        w.wavelength()
    );
}

#[test]
fn residual_below_1e12_over_kh_1e3_to_50() {
    let n = 4000;
    let mut worst = 0.0f64;
    for i in 0..=n {
        let kh = 1e-3 * (50.0f64 / 1e-3).powf(i as f64 / n as f64);
        for h in [0.1, 1.0, 30.0] {
            let w = LinearWave::from_omega(omega_of(kh, h), h, G).unwrap();
            let r = w.dispersion_residual().abs();
            worst = worst.max(r);
            assert!(r < 1e-12, "kh = {kh}, h = {h}: residual {r}");
            // The relation is well conditioned (d ln omega^2 / d ln k in [1, 2]), so k itself
            // is recovered to the same order.
            assert!((w.kh() / kh - 1.0).abs() < 1e-12, "kh {kh} -> {}", w.kh());
        }
    }
    eprintln!("worst relative dispersion residual over kh in [1e-3, 50]: {worst:e}");
}

#[test]
fn deep_water_limit() {
    // kh = 50: tanh(kh) = 1 in f64, so k = omega^2 / g, c = g / omega, cg = c / 2 exactly.
    let h = 10.0;
    let om = omega_of(50.0, h);
    let w = LinearWave::from_omega(om, h, G).unwrap();
    assert!((w.k() / (om * om / G) - 1.0).abs() < 1e-14);
    assert!((w.phase_speed() / (G / om) - 1.0).abs() < 1e-14);
    assert!((w.group_speed() / w.phase_speed() - 0.5).abs() < 1e-14);
    // Deep water wavelength g T^2 / (2 pi) (Dean & Dalrymple 1991, ch. 4).
    let t = TAU / om;
    assert!((w.wavelength() / (G * t * t / TAU) - 1.0).abs() < 1e-14);
}

#[test]
fn shallow_water_limit() {
    // kh = 1e-3: c = sqrt(g h) (1 - (kh)^2 / 6 + ...), cg / c = 1 - (kh)^2 / 3 + ...
    let h = 0.5;
    let kh = 1e-3;
    let w = LinearWave::from_omega(omega_of(kh, h), h, G).unwrap();
    let c0 = (G * h).sqrt();
    assert!((w.phase_speed() / c0 - (1.0 - kh * kh / 6.0)).abs() < 1e-12);
    assert!((w.group_speed() / w.phase_speed() - (1.0 - kh * kh / 3.0)).abs() < 1e-12);
    assert!((group_ratio(1e-6) - 1.0).abs() < 1e-12);
    assert_eq!(group_ratio(400.0), 0.5);
}

#[test]
fn depth_equal_to_wavelength_is_consistent() {
    for t in [0.8, 1.0, 1.2, 1.5, 2.0, 2.5] {
        let w = LinearWave::depth_equal_to_wavelength(t, G).unwrap();
        assert!((w.depth() / w.wavelength() - 1.0).abs() < 1e-14);
        assert!((w.kh() - TAU).abs() < 1e-12);
        assert!(w.dispersion_residual().abs() < 1e-14);
        // Same as solving at that depth.
        let v = LinearWave::from_period(t, w.depth(), G).unwrap();
        assert!((v.k() / w.k() - 1.0).abs() < 1e-13);
    }
}

#[test]
fn evanescent_roots() {
    let h = 0.7;
    let om = TAU / 0.7;
    let k = evanescent_wavenumbers(om, h, G, 6).unwrap();
    for (j, &kn) in k.iter().enumerate() {
        let y = kn * h;
        let n = (j + 1) as f64;
        assert!(y > (n - 0.5) * PI && y < n * PI, "root {j}: {y}");
        // omega^2 = -g k tan(k h)
        let r = (om * om + G * kn * y.tan()) / (om * om);
        assert!(r.abs() < 1e-9, "root {j}: residual {r}");
    }
}

#[test]
fn bad_input_names_the_parameter() {
    let field = |e: ConfigError| match e {
        ConfigError::OutOfRange { field, .. } | ConfigError::Invalid { field, .. } => field,
        other => panic!("unexpected {other:?}"),
    };
    assert_eq!(field(wavenumber(1.0, -1.0, G).unwrap_err()), "depth");
    assert_eq!(field(wavenumber(f64::NAN, 1.0, G).unwrap_err()), "omega");
    assert_eq!(field(wavenumber(1.0, 1.0, 0.0).unwrap_err()), "g");
    assert_eq!(
        field(LinearWave::from_period(0.0, 1.0, G).unwrap_err()),
        "period"
    );
    assert_eq!(
        field(LinearWave::from_period(-1.0, 1.0, G).unwrap_err()),
        "period"
    );
    assert_eq!(
        field(LinearWave::from_frequency(f64::INFINITY, 1.0, G).unwrap_err()),
        "frequency"
    );
    assert_eq!(
        field(evanescent_wavenumbers(1.0, f64::NAN, G, 2).unwrap_err()),
        "depth"
    );
}

proptest! {
    #[test]
    fn residual_random(log_kh in -3.0f64..(50.0f64).log10(), h in 0.01f64..100.0) {
        let kh = 10f64.powf(log_kh);
        let w = LinearWave::from_omega(omega_of(kh, h), h, G).unwrap();
        prop_assert!(w.dispersion_residual().abs() < 1e-12);
        prop_assert!(w.group_speed() <= w.phase_speed() * (1.0 + 1e-15));
        prop_assert!(w.group_speed() >= 0.5 * w.phase_speed() * (1.0 - 1e-15));
    }
}
