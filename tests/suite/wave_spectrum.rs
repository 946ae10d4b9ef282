//! Spectra: PM and JONSWAP zeroth moments, the variant of Nunziata (2025), eq. 3.10, numerical
//! normalisation, closed-form PM moments, bad input.

use proptest::prelude::*;
use sphwave::wave::spectrum::{JonswapNormalisation, Spectrum};

/// Independent check of m0: trapezoid rule on a fine uniform grid in f (not the library's
/// log-Simpson integrator). 200 000 intervals up to 40 fp; the f^-5 tail above adds
/// (Hs^2/16)(1 - exp(-1.25 / 40^4)) ~ 4.9e-7 m0, added analytically.
fn m0_trapezoid(s: &Spectrum) -> f64 {
    let (fp, hs) = (s.fp(), s.hs());
    let fmax = 40.0 * fp;
    let n = 200_000;
    let h = fmax / n as f64;
    let mut sum = 0.5 * s.density(fmax);
    for i in 1..n {
        sum += s.density(i as f64 * h);
    }
    let tail = s.scale() * hs * hs / 16.0 * (1.0 - (-1.25 / 40f64.powi(4)).exp());
    sum * h + tail
}

#[test]
fn pierson_moskowitz_m0_is_hs2_over_16() {
    for &(hs, fp) in &[(0.1, 0.75), (1.0, 0.1), (3.0, 0.08), (0.05, 2.0)] {
        let s = Spectrum::pierson_moskowitz(hs, fp).unwrap();
        let target = hs * hs / 16.0;
        // Issue: to 1e-4; the integrator does better than 1e-10.
        assert!(
            (s.m0() / target - 1.0).abs() < 1e-10,
            "{hs} {fp}: {}",
            s.m0() / target
        );
        assert!((m0_trapezoid(&s) / target - 1.0).abs() < 1e-4);
    }
}

#[test]
fn pierson_moskowitz_closed_form_moments() {
    // m_n = (Hs^2/16) fp^n 1.25^(n/4) Gamma(1 - n/4):  Gamma(3/4) = 1.2254167024651776,
    // Gamma(1/2) = sqrt(pi), Gamma(5/4) = 0.906_402_477_055_477; so Tm01 = 0.77177 Tp and
    // Tm02 = 0.71037 Tp (the textbook PM ratios).
    let (hs, fp) = (2.0, 0.1);
    let s = Spectrum::pierson_moskowitz(hs, fp).unwrap();
    let m0 = hs * hs / 16.0;
    let m1 = m0 * fp * 1.25f64.powf(0.25) * 1.2254167024651776;
    let m2 = m0 * fp * fp * 1.25f64.sqrt() * std::f64::consts::PI.sqrt();
    let mm1 = m0 / fp * 1.25f64.powf(-0.25) * 0.906_402_477_055_477;
    assert!((s.moment(1).unwrap() / m1 - 1.0).abs() < 1e-9);
    assert!((s.moment(2).unwrap() / m2 - 1.0).abs() < 1e-9);
    assert!((s.moment(-1).unwrap() / mm1 - 1.0).abs() < 1e-9);
    assert!(
        (s.tm01() * fp - 0.771771).abs() < 1e-6,
        "Tm01/Tp = {}",
        s.tm01() * fp
    );
    assert!(
        (s.tm02() * fp - 0.710371).abs() < 1e-6,
        "Tm02/Tp = {}",
        s.tm02() * fp
    );
    assert_eq!(s.tp(), 10.0);
}

#[test]
fn jonswap_goda_within_2_5_percent_for_gamma_1_to_7() {
    let (hs, fp) = (0.1, 0.75);
    let target = hs * hs / 16.0;
    let mut worst = 0.0f64;
    for i in 0..=24 {
        let gamma = 1.0 + 0.25 * i as f64;
        let s = Spectrum::jonswap(hs, fp, gamma, JonswapNormalisation::Goda).unwrap();
        let r = s.m0() / target;
        worst = worst.max((r - 1.0).abs());
        assert!((r - 1.0).abs() < 0.025, "gamma = {gamma}: m0 ratio {r}");
    }
    let ratio = |g: f64| {
        Spectrum::jonswap(hs, fp, g, JonswapNormalisation::Goda)
            .unwrap()
            .m0()
            / target
    };
    eprintln!(
        "JONSWAP Goda m0/(Hs^2/16): gamma 1: {:.5}, 3.3: {:.5}, 7: {:.5}; worst |r-1| {worst:.4}",
        ratio(1.0),
        ratio(3.3),
        ratio(7.0)
    );
    assert!((ratio(1.0) - 1.0).abs() < 1e-10); // C = 1: PM
    assert!((ratio(3.3) - 1.0024).abs() < 1e-4); // standard sigma, Goda factor
}

#[test]
fn seed_variant_at_gamma_3_3() {
    let s = Spectrum::jonswap_seed(0.1, 0.75, 3.3).unwrap();
    let r = s.m0() / (0.1f64 * 0.1 / 16.0);
    eprintln!("seed JONSWAP m0/(Hs^2/16) at gamma 3.3: {r:.5}");
    assert!((r - 1.0).abs() < 0.01);
    assert!(
        (r - 0.9988).abs() < 1e-4,
        "m0/(Hs^2/16) = 0.9988 by quadrature of the variant of Nunziata (2025), eq. 3.10 (docs/references.md), got {r}"
    );
}

#[test]
fn mixing_seed_factor_with_standard_sigma_gives_0_647() {
    // 1.4/gamma with sigma 0.07/0.09 gives m0 = 0.647 Hs^2/16. With the
    // numerically normalised standard shape (C_num gives exactly Hs^2/16), that m0 ratio is
    // (1.4/gamma) / C_num.
    let s = Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Numerical).unwrap();
    let r = 1.4 / 3.3 / s.scale();
    assert!((r - 0.647).abs() < 5e-4, "{r}");
}

#[test]
fn numerical_normalisation_is_exact() {
    for gamma in [1.0, 2.0, 3.3, 5.0, 7.0, 15.0] {
        let s = Spectrum::jonswap(0.12, 0.6, gamma, JonswapNormalisation::Numerical).unwrap();
        assert!(
            (s.hm0() / 0.12 - 1.0).abs() < 1e-12,
            "gamma {gamma}: {}",
            s.hm0()
        );
        // Against the independent trapezoid integration.
        let r = m0_trapezoid(&s) / (0.12f64 * 0.12 / 16.0);
        assert!((r - 1.0).abs() < 1e-6, "gamma {gamma}: trapezoid ratio {r}");
    }
}

#[test]
fn band_moments_add_up() {
    let s = Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap();
    let a = s.band_moment(0, 0.0, 0.75).unwrap();
    let b = s.band_moment(0, 0.75, 2.0).unwrap();
    let c = s.band_moment(0, 2.0, f64::INFINITY).unwrap();
    assert!(((a + b + c) / s.m0() - 1.0).abs() < 1e-10);
}

#[test]
fn bad_input_is_an_error() {
    use JonswapNormalisation::*;
    assert!(Spectrum::jonswap(0.1, 0.75, 0.99, Goda).is_err());
    assert!(Spectrum::jonswap(0.1, 0.75, f64::NAN, Numerical).is_err());
    assert!(Spectrum::jonswap_seed(0.1, 0.75, 0.5).is_err());
    assert!(Spectrum::pierson_moskowitz(-0.1, 0.75).is_err());
    assert!(Spectrum::pierson_moskowitz(0.1, 0.0).is_err());
    assert!(Spectrum::pierson_moskowitz(f64::NAN, 0.75).is_err());
    let s = Spectrum::pierson_moskowitz(0.1, 0.75).unwrap();
    assert!(s.moment(4).is_err());
    assert!(s.band_moment(0, 1.0, 0.5).is_err());
    assert!(s.band_moment(0, f64::NAN, 0.5).is_err());
    let e = Spectrum::jonswap(0.1, 0.75, 0.5, Goda).unwrap_err();
    assert!(e.to_string().starts_with("gamma = 0.5"), "{e}");
    assert_eq!(s.density(-1.0), 0.0);
    assert_eq!(s.density(f64::NAN), 0.0);
    assert_eq!(s.density(1e-300), 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn jonswap_properties(hs in 0.01f64..10.0, tp in 0.5f64..20.0, gamma in 1.0f64..7.0) {
        let fp = 1.0 / tp;
        let target = hs * hs / 16.0;
        let num = Spectrum::jonswap(hs, fp, gamma, JonswapNormalisation::Numerical).unwrap();
        prop_assert!((num.m0() / target - 1.0).abs() < 1e-10);
        let goda = Spectrum::jonswap(hs, fp, gamma, JonswapNormalisation::Goda).unwrap();
        prop_assert!((goda.m0() / target - 1.0).abs() < 0.025);
        // Peak at fp, positive and finite everywhere.
        let sp = num.density(fp);
        prop_assert!(sp > num.density(fp * 0.99) && sp > num.density(fp * 1.01));
        for i in 1..200 {
            let d = num.density(fp * 0.05 * i as f64);
            prop_assert!(d.is_finite() && d >= 0.0);
        }
        // Tm02 < Tm01 < Tp, and the period ratios move towards Tp as gamma grows.
        prop_assert!(num.tm02() < num.tm01() && num.tm01() < tp);
    }
}
