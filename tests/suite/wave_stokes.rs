//! Airy and Stokes-2 kinematics, second-order bound waves, validity warnings.

use sphwave::wave::bound::{
    BoundTerms, bound_components, difference_kernel, second_order_record, sum_kernel,
};
use sphwave::wave::synthesis::{Band, LinearSea, focused_group, uniform_times};
use sphwave::wave::{
    AiryWave, Component, G, JonswapNormalisation, LinearWave, Spacing, Spectrum, Stokes2Wave,
    ValidityWarning, check_regular_wave,
};
use std::f64::consts::PI;

#[test]
fn stokes2_crest_and_trough_against_closed_form() {
    for &(h, t, height) in &[
        (1.0, 1.0, 0.1),
        (0.5, 1.5, 0.05),
        (0.3, 2.0, 0.03),
        (1.56, 1.0, 0.12),
    ] {
        let lw = LinearWave::from_period(t, h, G).unwrap();
        let w = Stokes2Wave::new(height, 0.0, lw).unwrap();
        // Dean & Dalrymple (1991), section 11.2: a2 = (k H^2/16)(3 - s^2)/s^3, s = tanh(kd),
        // evaluated literally.
        let s = (lw.k() * h).tanh();
        let a2 = lw.k() * height * height / 16.0 * (3.0 - s * s) / (s * s * s);
        let crest = height / 2.0 + a2;
        let trough = -height / 2.0 + a2;
        assert!((w.crest_elevation() - crest).abs() < 1e-15);
        assert!((w.trough_elevation() - trough).abs() < 1e-15);
        // Extremes of the sampled profile (one period, through t = 0 and T/2).
        let n = 20_000;
        let (mut hi, mut lo) = (f64::MIN, f64::MAX);
        for i in 0..n {
            let e = w.elevation(0.0, t * i as f64 / n as f64);
            hi = hi.max(e);
            lo = lo.min(e);
        }
        assert!((hi - crest).abs() < 1e-15, "{h} {t}: crest {hi} vs {crest}");
        assert!(
            (lo - trough).abs() < 1e-15,
            "{h} {t}: trough {lo} vs {trough}"
        );
        // Crest-to-trough height is H; the crest is higher than the trough is deep.
        assert!((hi - lo - height).abs() < 1e-15 && crest > -trough);
        assert!(check_regular_wave(height, &lw).unwrap().is_empty());
    }
    // Deep water: crest = a + k a^2 / 2 (Stokes).
    let lw = LinearWave::from_period(1.0, 30.0, G).unwrap();
    let w = Stokes2Wave::new(0.1, 0.0, lw).unwrap();
    assert!((w.crest_elevation() - (0.05 + lw.k() * 0.0025 / 2.0)).abs() < 1e-15);
}

#[test]
fn airy_velocity_factor_is_pi_h_over_t() {
    let (h, t, height) = (1.0, 1.2, 0.1);
    let lw = LinearWave::from_period(t, h, G).unwrap();
    let w = AiryWave::new(height, 0.0, lw).unwrap();
    let kh = lw.kh();
    let (u0, w0) = w.velocity(0.0, 0.0, 0.0).unwrap();
    // u(z = 0) = (pi H / T) coth(kh) under the crest, not 2 pi H / T (as Nunziata 2025, eqs.
    // 3.5-3.6, print).
    assert!((u0 - PI * height / t / kh.tanh()).abs() < 1e-14);
    assert!(w0.abs() < 1e-15);
    // At the bed: u = (pi H / T) / sinh(kh), w = 0.
    let (ub, wb) = w.velocity(0.0, -h, 0.0).unwrap();
    assert!((ub - PI * height / t / kh.sinh()).abs() < 1e-14);
    assert!(wb.abs() < 1e-16);
    // Quarter period later at x = 0, z = 0: psi = -pi/2, w = -a omega (the surface falls from
    // the crest towards zero).
    let (_, wq) = w.velocity(0.0, 0.0, t / 4.0).unwrap();
    assert!((wq + PI * height / t).abs() < 1e-14);
    // w = d eta / dt at the surface (linear kinematic condition), by central differences.
    let dt = 1e-5;
    let deta = (w.elevation(0.3, 0.2 + dt) - w.elevation(0.3, 0.2 - dt)) / (2.0 * dt);
    let (_, ws) = w.velocity(0.3, 0.0, 0.2).unwrap();
    assert!((deta - ws).abs() < 1e-8);
    // Deep water: u = a omega e^{kz}.
    let deep = AiryWave::new(0.1, 0.0, LinearWave::from_period(1.0, 50.0, G).unwrap()).unwrap();
    let k = deep.wave().k();
    let (ud, _) = deep.velocity(0.0, -0.5, 0.0).unwrap();
    assert!((ud / (0.05 * deep.wave().omega() * (-0.5 * k).exp()) - 1.0).abs() < 1e-12);
    assert!(w.velocity(0.0, -1.5, 0.0).is_err());
    // Dynamic pressure head at z = 0 equals eta.
    assert!(
        (w.dynamic_pressure_head(0.1, 0.0, 0.3).unwrap() - w.elevation(0.1, 0.3)).abs() < 1e-15
    );
}

#[test]
fn stokes2_velocity_second_order_term() {
    // At the bed under the crest: u = (H/2) omega / sinh(kh) + (3/16) H^2 omega k / sinh^4(kh).
    let (h, t, height) = (0.5, 1.5, 0.05);
    let lw = LinearWave::from_period(t, h, G).unwrap();
    let w = Stokes2Wave::new(height, 0.0, lw).unwrap();
    let (k, om, kh) = (lw.k(), lw.omega(), lw.kh());
    let expected =
        0.5 * height * om / kh.sinh() + 3.0 / 16.0 * height * height * om * k / kh.sinh().powi(4);
    let (u, wv) = w.velocity(0.0, -h, 0.0).unwrap();
    assert!((u / expected - 1.0).abs() < 1e-13);
    assert!(wv.abs() < 1e-16);
    // At z = 0: (3/16) H^2 omega k cosh(2kh) / sinh^4(kh) for the second-order part.
    let a = AiryWave::new(height, 0.0, lw).unwrap();
    let (u1, _) = a.velocity(0.0, 0.0, 0.0).unwrap();
    let (u2, _) = w.velocity(0.0, 0.0, 0.0).unwrap();
    let second = 3.0 / 16.0 * height * height * om * k * (2.0 * kh).cosh() / kh.sinh().powi(4);
    assert!(((u2 - u1) / second - 1.0).abs() < 1e-12);
}

#[test]
fn bound_waves_reduce_to_stokes2_for_one_component() {
    for &(h, f) in &[(1.0, 1.0), (0.4, 0.6), (0.2, 0.5)] {
        let lw = LinearWave::from_frequency(f, h, G).unwrap();
        let sea = LinearSea::new(vec![Component::new(f, 0.02, 0.4).unwrap()], 0.0, h, G).unwrap();
        let s2 = Stokes2Wave::new(0.04, 0.4, lw).unwrap();
        let t = uniform_times(200, 0.013, 0.0);
        let x = 0.7;
        let rec = second_order_record(&sea, BoundTerms::Both, x, &t);
        for (ti, r) in t.iter().zip(&rec) {
            assert!((r - s2.elevation(x, *ti)).abs() < 1e-15);
        }
    }
}

#[test]
fn bound_kernels_deep_water_limits_and_symmetry() {
    // Deep water (Longuet-Higgins 1963): K+ = k_m + k_n, K- = -|k_m - k_n|.
    let h = 100.0;
    for &(km, kn) in &[(1.0, 2.0), (3.0, 3.5), (0.5, 4.0)] {
        assert!((sum_kernel(km, kn, h) - (km + kn)).abs() < 1e-12);
        assert!((difference_kernel(km, kn, h) + (km - kn).abs()).abs() < 1e-12);
    }
    // Finite depth: symmetric in (m, n).
    for &(km, kn, h) in &[(1.0, 2.0, 0.5), (3.0, 3.5, 0.3), (0.5, 4.0, 1.0)] {
        assert!((sum_kernel(km, kn, h) / sum_kernel(kn, km, h) - 1.0).abs() < 1e-13);
        assert!((difference_kernel(km, kn, h) / difference_kernel(kn, km, h) - 1.0).abs() < 1e-12);
        // Shallower water makes the difference (set-down) term more negative.
        assert!(difference_kernel(km, kn, h) < difference_kernel(km, kn, 100.0));
    }
}

#[test]
fn focused_group_bound_waves_raise_the_crest() {
    let s = Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap();
    let band = Band::new(0.4, 1.6).unwrap();
    let (a, xf, tf, h) = (0.06, 5.0, 30.0, 0.7);
    let g = focused_group(&s, band, 40, Spacing::Equal, a, xf, tf, h, G).unwrap();
    let b = bound_components(&g, BoundTerms::Both);
    assert_eq!(b.len(), 40 * 41 / 2 + 40 * 39 / 2);
    let t = [tf - 1.0 / 1.5, tf, tf + 1.0 / 1.5];
    let rec = second_order_record(&g, BoundTerms::Sum, xf, &t);
    let sum_only = rec[1] - a;
    // At the focus every linear phase is zero, so the sum terms add up to the plain double
    // sum (1/4) sum_m sum_n a_m a_n K+_mn (independent of the component assembly).
    let (c, k) = (g.components(), g.wavenumbers());
    let mut expected = 0.0;
    for m in 0..c.len() {
        for n in 0..c.len() {
            expected += 0.25 * c[m].amplitude * c[n].amplitude * sum_kernel(k[m], k[n], h);
        }
    }
    assert!((sum_only - expected).abs() < 1e-14);
    assert!(sum_only > 0.0);
    // Crest raised by roughly the deep-water Stokes estimate k_p A^2 / 2 (within a factor 2).
    let kp = LinearWave::from_frequency(0.75, h, G).unwrap().k();
    let est = kp * a * a / 2.0;
    assert!(
        sum_only > 0.5 * est && sum_only < 2.0 * est,
        "{sum_only} vs {est}"
    );
    // Difference terms at the focus: a set-down (negative).
    let diff = second_order_record(&g, BoundTerms::Difference, xf, &[tf])[0] - a;
    assert!(diff < 0.0);
    eprintln!(
        "focused group A = {a}: sum terms +{sum_only:.5} m, difference terms {diff:.5} m, k_p A^2/2 = {est:.5}"
    );
}

#[test]
fn validity_warnings() {
    let lw = LinearWave::from_period(0.8, 1.0, G).unwrap();
    let w = check_regular_wave(0.16, &lw).unwrap();
    assert!(
        w.iter()
            .any(|x| matches!(x, ValidityWarning::MicheBreaking { .. }))
    );
    // Shallow: H/d > 0.78 and a large Ursell number.
    let sh = LinearWave::from_period(5.0, 0.2, G).unwrap();
    let w = check_regular_wave(0.17, &sh).unwrap();
    assert!(
        w.iter()
            .any(|x| matches!(x, ValidityWarning::McCowanBreaking { .. }))
    );
    assert!(
        w.iter()
            .any(|x| matches!(x, ValidityWarning::MadsenUrsell { .. }))
    );
    assert!(w.iter().all(|x| !x.to_string().is_empty()));
    // Just below the Madsen limit: H L^2 / d^3 < 8 pi^2 / 3.
    let m = LinearWave::from_period(2.0, 0.5, G).unwrap();
    let l = m.wavelength();
    let limit_h = 8.0 * PI * PI / 3.0 * 0.125 / (l * l);
    assert!(
        !check_regular_wave(0.99 * limit_h, &m)
            .unwrap()
            .iter()
            .any(|x| matches!(x, ValidityWarning::MadsenUrsell { .. }))
    );
    assert!(
        check_regular_wave(1.01 * limit_h, &m)
            .unwrap()
            .iter()
            .any(|x| matches!(x, ValidityWarning::MadsenUrsell { .. }))
    );
    assert!(check_regular_wave(-0.1, &lw).is_err());
    assert!(check_regular_wave(f64::NAN, &lw).is_err());
}
