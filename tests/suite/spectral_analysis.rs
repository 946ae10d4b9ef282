//! FFT analysis: bin-exact recovery, windows, band-pass, densities, metrics.

use proptest::prelude::*;
use sphwave::spectral::{
    Window, analyse, band_pass, compare_components, periodogram, surface_similarity, welch,
    whole_periods,
};
use sphwave::wave::synthesis::{Band, elevation_record, uniform_times};
use sphwave::wave::{Component, wrap_phase};
use std::f64::consts::{PI, TAU};

fn record(comps: &[Component], n: usize, dt: f64, t0: f64) -> Vec<f64> {
    elevation_record(comps, &uniform_times(n, dt, t0))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// Components on FFT bins are analysed back to their amplitudes and phases to 1e-9.
    #[test]
    fn bin_exact_components_are_recovered(
        n in 64usize..1500,
        dt in 0.01f64..0.2,
        t0 in -50.0f64..50.0,
        picks in prop::collection::vec((0.0f64..1.0, 0.01f64..1.0, -PI..PI), 1..8),
    ) {
        let df = 1.0 / (n as f64 * dt);
        let top = (n - 1) / 2; // strictly below Nyquist
        let mut bins: Vec<usize> = picks.iter().map(|p| 1 + (p.0 * (top - 1) as f64) as usize).collect();
        bins.sort_unstable();
        bins.dedup();
        let comps: Vec<Component> = bins
            .iter()
            .zip(&picks)
            .map(|(&b, p)| Component::new(b as f64 * df, p.1, p.2).unwrap())
            .collect();
        let x = record(&comps, n, dt, t0);
        let a = analyse(&x, dt, t0, Window::Rectangular).unwrap();
        for c in &comps {
            let j = a.bin_of(c.frequency).unwrap();
            prop_assert!((a.amplitudes()[j] - c.amplitude).abs() < 1e-9);
            prop_assert!(wrap_phase(a.phases()[j] - c.phase).abs() < 1e-9);
        }
        // Every other bin is empty.
        for j in 0..a.len() {
            if !comps.iter().any(|c| a.bin_of(c.frequency) == Some(j)) {
                prop_assert!(a.amplitudes()[j] < 1e-9);
            }
        }
    }
}

#[test]
fn hann_recovers_an_isolated_bin_and_mixes_neighbours_by_half() {
    let (n, dt) = (1024, 0.05);
    let df = 1.0 / (n as f64 * dt);
    let c = Component::new(40.0 * df, 0.3, 1.1).unwrap();
    let x = record(&[c], n, dt, 3.0);
    let a = analyse(&x, dt, 3.0, Window::Hann).unwrap();
    assert!((a.amplitudes()[40] - 0.3).abs() < 1e-12);
    assert!(wrap_phase(a.phases()[40] - 1.1).abs() < 1e-12);
    // Periodic Hann: each neighbour sees half the amplitude.
    assert!((a.amplitudes()[41] - 0.15).abs() < 1e-12);
    assert!((a.amplitudes()[39] - 0.15).abs() < 1e-12);
    assert!(a.amplitudes()[42] < 1e-12);
}

#[test]
fn whole_period_window_gives_exact_regular_wave() {
    // T = 1.3 s, dt = 0.01 s: 130 samples per period; a record of 2000 samples holds 15
    // whole periods = 1950 samples.
    let dt = 0.01;
    let c = Component::new(1.0 / 1.3, 0.05, -2.0).unwrap();
    let x = record(&[c], 2000, dt, 0.0);
    let n = whole_periods(x.len(), dt, 1.3).unwrap();
    assert_eq!(n, 1950);
    let a = analyse(&x[..n], dt, 0.0, Window::Rectangular).unwrap();
    let j = a.bin_of(c.frequency).unwrap();
    assert!((a.amplitudes()[j] - 0.05).abs() < 1e-12);
    assert!(wrap_phase(a.phases()[j] + 2.0).abs() < 1e-10);
    // Over the whole (non-integer) record the rectangular window leaks: a few per cent off.
    let b = analyse(&x, dt, 0.0, Window::Rectangular).unwrap();
    let peak = b.amplitudes().iter().cloned().fold(0.0, f64::max);
    assert!((peak - 0.05).abs() > 1e-4);
    assert!(whole_periods(50, dt, 1.3).is_err());
}

#[test]
fn band_pass_keeps_the_linear_band() {
    let (n, dt) = (2048, 0.05);
    let df = 1.0 / (n as f64 * dt);
    let inside = [
        Component::new(70.0 * df, 0.04, 0.3).unwrap(),
        Component::new(80.0 * df, 0.02, -1.0).unwrap(),
    ];
    let outside = [
        Component::new(10.0 * df, 0.01, 0.5).unwrap(),
        Component::new(150.0 * df, 0.008, 2.0).unwrap(),
    ];
    let mut all = inside.to_vec();
    all.extend(outside);
    let x: Vec<f64> = record(&all, n, dt, 0.0).iter().map(|v| v + 0.2).collect();
    let band = Band::new(60.0 * df, 90.0 * df).unwrap();
    let y = band_pass(&x, dt, band).unwrap();
    let expected = record(&inside, n, dt, 0.0);
    for (a, b) in y.iter().zip(&expected) {
        assert!((a - b).abs() < 1e-12);
    }
    // The analysis band selection gives the same two components.
    let sel = analyse(&x, dt, 0.0, Window::Rectangular)
        .unwrap()
        .band(band);
    let strong: Vec<_> = sel.iter().filter(|c| c.amplitude > 1e-9).collect();
    assert_eq!(strong.len(), 2);
}

#[test]
fn periodogram_satisfies_parseval() {
    let (n, dt) = (3000, 0.04);
    let x: Vec<f64> = (0..n)
        .map(|m| ((m * 7919) % 101) as f64 / 101.0 - 0.3)
        .collect();
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
    let s = periodogram(&x, dt, Window::Rectangular).unwrap();
    let m0: f64 = s.density().iter().map(|d| d * s.df()).sum();
    assert!((m0 / var - 1.0).abs() < 1e-12, "{m0} vs {var}");
    // Odd length too.
    let s = periodogram(&x[..2999], dt, Window::Rectangular).unwrap();
    let mean = x[..2999].iter().sum::<f64>() / 2999.0;
    let var = x[..2999]
        .iter()
        .map(|v| (v - mean) * (v - mean))
        .sum::<f64>()
        / 2999.0;
    let m0: f64 = s.density().iter().map(|d| d * s.df()).sum();
    assert!((m0 / var - 1.0).abs() < 1e-12);
}

#[test]
fn welch_of_a_sinusoid_has_the_right_variance() {
    let dt = 0.05;
    let c = Component::new(0.8, 0.1, 0.0).unwrap();
    let x = record(&[c], 8192, dt, 0.0);
    let s = welch(&x, dt, 1024, Window::Hann).unwrap();
    // Variance a^2/2 = 0.005, spread over a few bins by the window.
    assert!((s.moment(0, None) / 0.005 - 1.0).abs() < 0.01);
    assert!((s.tp() - 1.25).abs() < 0.03);
    assert!(welch(&x, dt, 1, Window::Hann).is_err());
}

#[test]
fn metrics() {
    let t = [
        Component::new(0.7, 0.02, 3.0).unwrap(),
        Component::new(0.8, 0.03, -3.0).unwrap(),
    ];
    let m = [
        Component::new(0.7, 0.021, -3.0).unwrap(),
        Component::new(0.8, 0.027, 3.1).unwrap(),
    ];
    let e = compare_components(&t, &m).unwrap();
    assert!((e[0].amplitude_error - 0.05).abs() < 1e-12);
    assert!((e[1].amplitude_ratio - 0.9).abs() < 1e-12);
    // -3 - 3 = -6 wraps to 2 pi - 6; 3.1 + 3 = 6.1 wraps to 6.1 - 2 pi.
    assert!((e[0].phase_error - (TAU - 6.0)).abs() < 1e-12);
    assert!((e[1].phase_error - (6.1 - TAU)).abs() < 1e-12);
    assert!(e.iter().all(|x| x.phase_error > -PI && x.phase_error <= PI));
    assert!(compare_components(&t, &m[..1]).is_err());
    assert!(compare_components(&t, &[m[1], m[0]]).is_err());

    let a: Vec<f64> = (0..500).map(|i| (i as f64 * 0.1).sin()).collect();
    let neg: Vec<f64> = a.iter().map(|v| -v).collect();
    let half: Vec<f64> = a.iter().map(|v| 0.5 * v).collect();
    assert_eq!(surface_similarity(&a, &a).unwrap(), 0.0);
    assert!((surface_similarity(&a, &neg).unwrap() - 1.0).abs() < 1e-12);
    assert!((surface_similarity(&a, &half).unwrap() - 1.0 / 3.0).abs() < 1e-12);
    assert!(surface_similarity(&a, &a[..10]).is_err());
    assert!(surface_similarity(&[], &[]).is_err());
}

#[test]
fn bad_records_are_errors() {
    assert!(analyse(&[1.0], 0.1, 0.0, Window::Rectangular).is_err());
    assert!(analyse(&[1.0, f64::NAN], 0.1, 0.0, Window::Rectangular).is_err());
    assert!(analyse(&[1.0, 2.0], 0.0, 0.0, Window::Rectangular).is_err());
    assert!(analyse(&[1.0, 2.0], 0.1, f64::INFINITY, Window::Hann).is_err());
    assert!(periodogram(&[], 0.1, Window::Hann).is_err());
    let e = analyse(&[1.0, f64::NAN], 0.1, 0.0, Window::Rectangular).unwrap_err();
    assert!(e.to_string().contains("record[1]"), "{e}");
}
