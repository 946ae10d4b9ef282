//! Irregular and focused synthesis: Hm0 of a long random record, reproducibility, focusing,
//! spacings, bad input.

use sphwave::spectral::{Window, analyse, periodogram, welch};
use sphwave::wave::synthesis::{
    Band, focused_group, frequency_bins, random_phases, random_sea, uniform_times,
};
use sphwave::wave::{G, JonswapNormalisation, Spacing, Spectrum};

fn jonswap() -> Spectrum {
    Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap()
}

#[test]
fn hm0_of_long_random_record_within_3_percent() {
    // 400 components over [0.3, 3] Hz (0.4 fp to 4 fp: the band holds 99.5 % of m0), a
    // 1200 s record at 10 Hz, analysed by periodogram and by Welch.
    let s = jonswap();
    let band = Band::new(0.3, 3.0).unwrap();
    let sea = random_sea(&s, band, 400, Spacing::Equal, 42, 0.0, 1.0, G).unwrap();
    let x = sea.record(0.0, &uniform_times(12_000, 0.1, 0.0));
    let p = periodogram(&x, 0.1, Window::Rectangular).unwrap();
    let w = welch(&x, 0.1, 2048, Window::Hann).unwrap();
    eprintln!(
        "random record Hm0: periodogram {:.5} m, Welch {:.5} m (Hs 0.1); Tp (Welch) {:.3} s",
        p.hm0(),
        w.hm0(),
        w.tp()
    );
    assert!((p.hm0() / 0.1 - 1.0).abs() < 0.03);
    assert!((w.hm0() / 0.1 - 1.0).abs() < 0.03);
    // Peak period within a couple of Welch bins (df = 1/204.8 Hz) of Tp = 1.333 s.
    assert!((w.tp() - 1.0 / 0.75).abs() < 0.1, "Tp {}", w.tp());
}

#[test]
fn same_seed_same_record_bitwise() {
    let s = jonswap();
    let band = Band::new(0.5, 1.5).unwrap();
    let t = uniform_times(4000, 0.02, 0.0);
    let a = random_sea(&s, band, 100, Spacing::Stretched, 2024, 3.0, 1.0, G)
        .unwrap()
        .record(5.0, &t);
    let b = random_sea(&s, band, 100, Spacing::Stretched, 2024, 3.0, 1.0, G)
        .unwrap()
        .record(5.0, &t);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    let c = random_sea(&s, band, 100, Spacing::Stretched, 2025, 3.0, 1.0, G)
        .unwrap()
        .record(5.0, &t);
    assert!(a.iter().zip(&c).any(|(x, y)| x != y));
}

#[test]
fn random_phases_are_pinned() {
    // Pcg64::seed_from_u64(0), first draw mapped to [0, 2 pi): the value below is pinned so
    // that a change of generator or mapping is caught.
    let p = random_phases(1000, 0);
    assert!(p.iter().all(|&x| (0.0..std::f64::consts::TAU).contains(&x)));
    let mean = p.iter().sum::<f64>() / 1000.0;
    assert!((mean - std::f64::consts::PI).abs() < 0.2, "mean {mean}");
    assert_eq!(p[0], 0.802_094_381_358_432_7);
    assert_eq!(p[1], 2.183_738_827_154_602_5);
    let again = random_phases(3, 0);
    assert_eq!(&p[..3], &again[..]);
    eprintln!("first phases for seed 0: {:?}", &p[..3]);
}

#[test]
fn focused_group_has_its_crest_at_focus() {
    let s = jonswap();
    let band = Band::new(0.4, 1.6).unwrap();
    let (a, xf, tf) = (0.06, 7.5, 40.0);
    let g = focused_group(&s, band, 80, Spacing::Equal, a, xf, tf, 1.0, G).unwrap();
    let sum: f64 = g.components().iter().map(|c| c.amplitude).sum();
    assert!((sum - a).abs() < 1e-15);
    assert!((g.elevation(xf, tf) - a).abs() < 1e-13);
    // It is the maximum in time at x_f and in space at t_f.
    for i in -2000..=2000 {
        let dt = i as f64 * 0.005;
        if i != 0 {
            assert!(g.elevation(xf, tf + dt) < a);
            assert!(g.elevation(xf + dt, tf) < a);
        }
    }
    // Elsewhere (one group length before) the group is dispersed.
    assert!(g.elevation(xf, tf - 30.0).abs() < 0.3 * a);
    // The phases at the paddle come from each component's own k: the record at x = 0
    // analysed on the sea's bins gives phi(x_f) + k x_f.
    let t = uniform_times(1000, 0.01, 0.0);
    let _ = g.record(0.0, &t);
    let at0 = g.components_at(0.0);
    for ((c0, cf), k) in at0.iter().zip(g.components()).zip(g.wavenumbers()) {
        assert!((c0.phase - (cf.phase + k * xf)).abs() < 1e-12);
    }
}

#[test]
fn spacings() {
    let s = jonswap();
    let band = Band::new(0.5, 1.5).unwrap();
    let eq = frequency_bins(&s, band, 10, Spacing::Equal).unwrap();
    assert!((eq[0].0 - 0.55).abs() < 1e-15 && (eq[9].0 - 1.45).abs() < 1e-15);
    assert!(eq.iter().all(|b| (b.1 - 0.1).abs() < 1e-15));
    // Stretched: equal energy per bin, bins cover the band, narrowest near the peak.
    let st = frequency_bins(&s, band, 20, Spacing::Stretched).unwrap();
    let width: f64 = st.iter().map(|b| b.1).sum();
    assert!((width - 1.0).abs() < 1e-12);
    let m_band = s.band_moment(0, 0.5, 1.5).unwrap();
    let mut lo = 0.5;
    for &(f, df) in &st {
        let e = s.band_moment(0, lo, lo + df).unwrap();
        assert!((e / (m_band / 20.0) - 1.0).abs() < 1e-3, "bin at {f}: {e}");
        lo += df;
    }
    let narrowest = st.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert!((narrowest.0 - 0.75).abs() < 0.05);
    // FFT bins: exactly periodic, analysed back without leakage.
    let bins = frequency_bins(&s, band, 0, Spacing::FftBins { duration: 100.0 }).unwrap();
    assert_eq!(bins.len(), 101); // 0.50, 0.51, ..., 1.50 Hz
    let sea = random_sea(
        &s,
        band,
        0,
        Spacing::FftBins { duration: 100.0 },
        1,
        0.0,
        1.0,
        G,
    )
    .unwrap();
    let x = sea.record(0.0, &uniform_times(2000, 0.05, 0.0));
    let a = analyse(&x, 0.05, 0.0, Window::Rectangular).unwrap();
    for c in sea.components() {
        let j = a.bin_of(c.frequency).unwrap();
        assert!((a.amplitudes()[j] - c.amplitude).abs() < 1e-12);
        assert!((c.amplitude - (2.0 * s.density(c.frequency) * 0.01).sqrt()).abs() < 1e-15);
    }
}

#[test]
fn bad_input_is_an_error() {
    let s = jonswap();
    assert!(Band::new(1.0, 0.5).is_err());
    assert!(Band::new(f64::NAN, 0.5).is_err());
    let band = Band::new(0.5, 1.5).unwrap();
    assert!(frequency_bins(&s, band, 0, Spacing::Equal).is_err());
    assert!(frequency_bins(&s, band, 0, Spacing::FftBins { duration: -1.0 }).is_err());
    assert!(
        frequency_bins(
            &s,
            Band::new(0.51, 0.59).unwrap(),
            0,
            Spacing::FftBins { duration: 10.0 }
        )
        .is_err()
    );
    assert!(random_sea(&s, band, 10, Spacing::Equal, 0, 0.0, -1.0, G).is_err());
    assert!(focused_group(&s, band, 10, Spacing::Equal, 0.0, 0.0, 0.0, 1.0, G).is_err());
    assert!(focused_group(&s, band, 10, Spacing::Equal, 0.1, 0.0, f64::NAN, 1.0, G).is_err());
    // No energy in a band far below the peak: stretched spacing cannot be built.
    assert!(frequency_bins(&s, Band::new(0.001, 0.01).unwrap(), 5, Spacing::Stretched).is_err());
}
