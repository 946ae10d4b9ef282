//! Calibration drivers against the linear surrogate flume: convergence with a known
//! gain, lag, delay and noise; a flume that cannot converge; configuration errors; exactness of
//! the updates for a linear flume (proptest).

use std::f64::consts::PI;

use proptest::prelude::*;
use sphwave::calibration::{
    CalibrationError, FocusedGroup, IrregularConfig, Record, RegularConfig, RegularTarget,
    SurrogateFlume, calibrate_irregular, calibrate_regular, dominant_components, phase_update,
    second_order_comparison,
};
use sphwave::wave::synthesis::Band;
use sphwave::wave::{JonswapNormalisation, PaddleConfig, PaddleKind, Spectrum, wrap_phase};

/// Piston in 1 m of water, control point at 3 m (about 1.9 wavelengths of a 1 s wave), 2 s ramp.
fn regular_paddle() -> PaddleConfig {
    PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0)
        .unwrap()
        .with_ramp(2.0)
        .unwrap()
}

/// Flap hinged at the bed in 1 m of water, control point at 4.2 m (1.5 peak wavelengths of
/// fp = 0.75 Hz, as in Nunziata 2025, section 5.2.1).
fn irregular_paddle() -> PaddleConfig {
    PaddleConfig::new(PaddleKind::Flap, 1.0, 0.0, 4.2).unwrap()
}

fn band() -> Band {
    Band::new(0.6, 0.9).unwrap()
}

/// A focused JONSWAP group like that of Nunziata (2025), section 5.2 (fp = 0.75 Hz, band
/// 0.6-0.9 Hz), focused at
/// t = 20 s in a 40 s record sampled at 20 Hz, with its bound waves.
fn focused_target(paddle: &PaddleConfig) -> Record {
    FocusedGroup {
        spectrum: Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap(),
        band: band(),
        crest: 0.05,
        t_focus: 20.0,
        duration: 40.0,
        dt: 0.05,
        bound_waves: true,
    }
    .record(paddle)
    .unwrap()
}

#[test]
fn regular_surrogate_converges_within_three_iterations() {
    let sigma = 1e-4;
    let mut flume = SurrogateFlume::new(regular_paddle())
        .with_gain(0.8)
        .unwrap()
        .with_phase_lag(0.6)
        .unwrap()
        .with_delay(0.15)
        .unwrap()
        .with_noise(sigma, 11)
        .unwrap();
    let target = RegularTarget::new(0.1, 1.0, 0.4).unwrap();
    let mut cfg = RegularConfig::new(30.0, 0.05);
    cfg.window_start = 10.0;
    // 1e-3 in height and phase: the noise of the first-harmonic estimate over the 400-sample
    // window is sigma sqrt(2 / N) = 7e-6 m, 1.4e-4 of a = 0.05 m (and 1.4e-4 rad), 7
    // standard deviations below 1e-3. The other residual is the ramp's transient, wrapped
    // round by the surrogate's circular FFT into the window: it leaks about 5e-4 into the
    // first-harmonic bin (first error 0.2495 instead of 0.25) and, depending on the carrier
    // phase, is not removed exactly by one update (measured second error 2e-4).
    cfg.tolerance = 1e-3;
    cfg.correct_phase = true;
    cfg.phase_tolerance = 1e-3;
    let result = calibrate_regular(&mut flume, &target, &cfg).unwrap();
    let errs = result.history.amplitude_errors();
    let phase = result.history.phase_errors();
    eprintln!(
        "regular: iterations {}, amplitude errors {errs:?}, phase errors {phase:?}",
        result.iterations()
    );
    assert!(result.iterations() <= 3);
    assert_eq!(flume.runs(), result.iterations());
    // First run: the gain 0.8 gives |H_tgt / H_out - 1| = 0.25 to within the ramp leakage
    // (5e-4, above) and the noise.
    assert!((errs[0] - 0.25).abs() < 1e-3, "{}", errs[0]);
    let last = result.last();
    assert!(last.converged);
    assert!(last.amplitude_error < 1e-3 && last.phase_error < 1e-3);
    // The calibrated height undoes the gain (1e-3: as above).
    assert!((result.input_height() / 0.1 * 0.8 - 1.0).abs() < 1e-3);
    assert!((result.output_height() / 0.1 - 1.0).abs() < 1e-3);
}

#[test]
fn irregular_surrogate_converges_within_three_iterations() {
    let paddle = irregular_paddle();
    let target = focused_target(&paddle);
    let sigma = 2e-6;
    let mut flume = SurrogateFlume::new(paddle)
        .with_gain(0.8)
        .unwrap()
        .with_phase_lag(0.6)
        .unwrap()
        .with_delay(0.15)
        .unwrap()
        .with_noise(sigma, 5)
        .unwrap();
    let mut cfg = IrregularConfig::new(band());
    // 1e-3 in amplitude and in phase (rad) on the dominant components: their smallest
    // amplitude a_min is printed below (about 2e-3 m); the noise of a bin over N = 800
    // samples is sigma sqrt(2 / N) = 1e-7 m, 5e-5 of a_min, so 1e-3 is 20 standard
    // deviations above it.
    cfg.amplitude_tolerance = 1e-3;
    cfg.phase_tolerance = 1e-3;
    let result = calibrate_irregular(&mut flume, &target, &cfg).unwrap();
    let last = result.last();
    let a_min = result
        .dominant
        .iter()
        .map(|&i| last.components[i].target_amplitude)
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "irregular: {} components, {} dominant (a_min = {a_min:.3e} m), iterations {}, amplitude errors {:?}, phase errors {:?}",
        last.components.len(),
        result.dominant.len(),
        result.iterations(),
        result.history.amplitude_errors(),
        result.history.phase_errors()
    );
    assert!(result.iterations() <= 3);
    assert!(last.converged && last.amplitude_error < 1e-3 && last.phase_error < 1e-3);
    // The band 0.6-0.9 Hz of a 40 s record holds 13 bins (24 to 36 / 40 Hz).
    assert_eq!(last.components.len(), 13);
    // First run: amplitude error 0.2 (gain 0.8) to within the noise; the phase error is the
    // lag 0.6 rad plus 2 pi f delay (at most 0.6 + 2 pi 0.9 0.15 = 1.45 rad), wrapped.
    let first = &result.history.iterations[0];
    assert!((first.amplitude_error - 0.2).abs() < 1e-3);
    assert!(first.phase_error > 0.6);
    // The surrogate is linear: it makes no second-order content, while the theory for the
    // same linear components has it; the target (built with bound waves) matches the theory.
    let so = &result.second_order;
    assert!(so.super_harmonic.theory > 0.0 && so.sub.theory > 0.0);
    assert!(so.super_harmonic.measured < 1e-3 * so.super_harmonic.theory);
    let tgt =
        second_order_comparison(target.eta(), target.dt(), target.t0(), band(), &paddle).unwrap();
    // 1e-6: the target's own linear components give its bound waves up to round-off
    // (relative 1e-12) on the bins; loose only to be safe.
    assert!((tgt.super_harmonic.ratio() - 1.0).abs() < 1e-6);
    assert!((tgt.sub.ratio() - 1.0).abs() < 1e-6);
    // The CSV history: a header and one line per component per iteration.
    let csv = result.history.components_csv();
    assert_eq!(csv.lines().count(), 1 + 13 * result.iterations());
    assert_eq!(
        result.history.errors_csv().lines().count(),
        1 + result.iterations()
    );
}

#[test]
fn zero_gain_in_band_stops_after_max_iterations_with_history() {
    let paddle = irregular_paddle();
    let target = focused_target(&paddle);
    let mut flume = SurrogateFlume::new(paddle)
        .with_gain_fn(|f| if (0.6..=0.9).contains(&f) { 0.0 } else { 1.0 })
        .with_noise(1e-6, 3)
        .unwrap();
    let mut cfg = IrregularConfig::new(band());
    cfg.max_iterations = 4;
    let err = calibrate_irregular(&mut flume, &target, &cfg).unwrap_err();
    let msg = err.to_string();
    match err {
        CalibrationError::NotConverged {
            iterations,
            history,
            ..
        } => {
            assert_eq!(iterations, 4);
            assert_eq!(history.len(), 4);
            assert!(history.iterations.iter().all(|i| !i.converged));
            // Nothing comes out in the band: the error stays about -100 % (noise only) ...
            assert!(history.amplitude_errors().iter().all(|&e| e > 0.99));
            // ... and every update grows the input by the largest factor (5) only.
            let peak = |i: usize| {
                history.iterations[i]
                    .components
                    .iter()
                    .map(|c| c.input_amplitude / c.target_amplitude)
                    .fold(0.0, f64::max)
            };
            assert!((peak(3) / peak(0) - 125.0).abs() < 1e-9);
            assert_eq!(history.iterations[3].record.len(), 800);
        }
        e => panic!("expected NotConverged, got {e}"),
    }
    assert!(msg.contains("not converged after 4"), "{msg}");

    // Regular: zero gain everywhere, default 20 iterations.
    let mut flume = SurrogateFlume::new(regular_paddle())
        .with_gain(0.0)
        .unwrap();
    let target = RegularTarget::new(0.1, 1.0, 0.0).unwrap();
    let err = calibrate_regular(&mut flume, &target, &RegularConfig::new(20.0, 0.05)).unwrap_err();
    let h = err.history().expect("history kept");
    assert_eq!(h.len(), 20);
    assert!(h.amplitude_errors().iter().all(|e| e.is_infinite()));
}

/// A field name and a change of a configuration that makes that field invalid.
type Case<C> = (&'static str, Box<dyn Fn(&mut C)>);

fn config_error_of(e: CalibrationError) -> String {
    match e {
        CalibrationError::Config(c) => c.to_string(),
        e => panic!("expected a configuration error, got {e}"),
    }
}

#[test]
fn bad_configuration_names_the_field() {
    let mut flume = SurrogateFlume::new(regular_paddle());
    let target = RegularTarget::new(0.1, 1.0, 0.0).unwrap();
    let cases: Vec<Case<RegularConfig>> = vec![
        ("tolerance", Box::new(|c| c.tolerance = -0.05)),
        ("tolerance", Box::new(|c| c.tolerance = f64::NAN)),
        ("max_iterations", Box::new(|c| c.max_iterations = 0)),
        ("window_start", Box::new(|c| c.window_start = 25.0)),
        ("window_start", Box::new(|c| c.window_start = 19.5)),
        ("window_periods", Box::new(|c| c.window_periods = Some(11))),
        ("dt", Box::new(|c| c.dt = 0.6)),
        ("duration", Box::new(|c| c.duration = -1.0)),
        ("phase_tolerance", Box::new(|c| c.phase_tolerance = 0.0)),
        (
            "max_amplitude_factor",
            Box::new(|c| c.max_amplitude_factor = 0.5),
        ),
    ];
    for (field, change) in cases {
        let mut cfg = RegularConfig::new(20.0, 0.05);
        change(&mut cfg);
        let msg = config_error_of(calibrate_regular(&mut flume, &target, &cfg).unwrap_err());
        assert!(msg.starts_with(field), "{field}: {msg}");
    }
    let bad_target = RegularTarget {
        height: -0.1,
        period: 1.0,
        phase: 0.0,
    };
    let msg = config_error_of(
        calibrate_regular(&mut flume, &bad_target, &RegularConfig::new(20.0, 0.05)).unwrap_err(),
    );
    assert!(msg.starts_with("height"), "{msg}");
    assert_eq!(flume.runs(), 0, "no run with a bad configuration");

    let paddle = irregular_paddle();
    let target = focused_target(&paddle);
    let mut flume = SurrogateFlume::new(paddle);
    let cases: Vec<Case<IrregularConfig>> = vec![
        // An empty band (a `Band` built by hand, bypassing `Band::new`).
        (
            "band",
            Box::new(|c| {
                c.band = Band {
                    f_lo: 0.9,
                    f_hi: 0.9,
                }
            }),
        ),
        (
            "band",
            Box::new(|c| {
                c.band = Band {
                    f_lo: 0.8,
                    f_hi: 0.6,
                }
            }),
        ),
        // A band between two bins of the 40 s record (bins every 0.025 Hz).
        (
            "band",
            Box::new(|c| {
                c.band = Band {
                    f_lo: 0.701,
                    f_hi: 0.724,
                }
            }),
        ),
        // A band above the Nyquist frequency (10 Hz).
        (
            "band",
            Box::new(|c| {
                c.band = Band {
                    f_lo: 11.0,
                    f_hi: 12.0,
                }
            }),
        ),
        (
            "amplitude_tolerance",
            Box::new(|c| c.amplitude_tolerance = -0.05),
        ),
        ("phase_tolerance", Box::new(|c| c.phase_tolerance = 4.0)),
        ("dominant_share", Box::new(|c| c.dominant_share = 0.0)),
        ("dominant_share", Box::new(|c| c.dominant_share = 1.5)),
        ("max_iterations", Box::new(|c| c.max_iterations = 0)),
        ("paddle_dt", Box::new(|c| c.paddle_dt = Some(-0.05))),
    ];
    for (field, change) in cases {
        let mut cfg = IrregularConfig::new(band());
        change(&mut cfg);
        let msg = config_error_of(calibrate_irregular(&mut flume, &target, &cfg).unwrap_err());
        assert!(msg.starts_with(field), "{field}: {msg}");
    }
    // A target with nothing in the band.
    let flat = Record::new(0.05, 0.0, vec![0.0; 800]).unwrap();
    let msg = config_error_of(
        calibrate_irregular(&mut flume, &flat, &IrregularConfig::new(band())).unwrap_err(),
    );
    assert!(msg.starts_with("target"), "{msg}");
    assert_eq!(flume.runs(), 0, "no run with a bad configuration");

    // The surrogate's and the record's own checks.
    let e = SurrogateFlume::new(paddle).with_gain(-1.0).unwrap_err();
    assert!(e.to_string().starts_with("gain"), "{e}");
    let e = SurrogateFlume::new(paddle).with_noise(-1.0, 0).unwrap_err();
    assert!(e.to_string().starts_with("sigma"), "{e}");
    let e = Record::new(0.05, 0.0, vec![0.0, f64::NAN]).unwrap_err();
    assert!(e.to_string().starts_with("eta[1]"), "{e}");
    let e = Record::new(0.0, 0.0, vec![0.0, 0.0]).unwrap_err();
    assert!(e.to_string().starts_with("dt"), "{e}");
    // A group whose dt does not divide the duration.
    let mut group = FocusedGroup {
        spectrum: Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap(),
        band: band(),
        crest: 0.05,
        t_focus: 20.0,
        duration: 40.0,
        dt: 0.07,
        bound_waves: true,
    };
    let e = group.record(&paddle).unwrap_err();
    assert!(e.to_string().starts_with("dt"), "{e}");
    group.dt = 0.05;
    group.t_focus = 50.0;
    let e = group.record(&paddle).unwrap_err();
    assert!(e.to_string().starts_with("t_focus"), "{e}");
}

#[test]
fn records_read_and_resample() {
    let text = "t [s];eta [m]\n0.0;0.0\n0.1;0.01\n0.2;0.03\n0.3;0.02\n";
    let r = Record::read(text.as_bytes()).unwrap();
    assert_eq!(r.len(), 4);
    assert!((r.dt() - 0.1).abs() < 1e-15);
    // On the samples: sliced exactly; between them: linear interpolation.
    assert_eq!(r.resampled(0.1, 0.1, 3).unwrap(), vec![0.01, 0.03, 0.02]);
    let mid = r.resampled(0.05, 0.1, 2).unwrap();
    assert!((mid[0] - 0.005).abs() < 1e-15 && (mid[1] - 0.02).abs() < 1e-15);
    assert!(r.resampled(0.2, 0.1, 3).is_none());
    let e = Record::read("0 0\n0.1 0\n0.3 0\n".as_bytes()).unwrap_err();
    assert!(e.to_string().contains("time[1]"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Nunziata (2025), eq. 3.17, with the wrap: the result lies in (-pi, pi] and, for a flume that
    /// adds a fixed phase, the next output phase equals the target modulo 2 pi (1e-12: round-off of
    /// a few additions of numbers below 20).
    #[test]
    fn phase_update_is_exact_for_a_fixed_lag(
        phi_in in -10.0f64..10.0, phi_tgt in -10.0f64..10.0, lag in -10.0f64..10.0,
    ) {
        let next = phase_update(phi_in, phi_tgt, phi_in - lag);
        prop_assert!(next > -PI && next <= PI);
        prop_assert!(wrap_phase(next - lag - phi_tgt).abs() < 1e-12);
        let w = wrap_phase(phi_in);
        prop_assert!(w > -PI && w <= PI && wrap_phase(w) == w);
    }

    /// The dominant components hold at least the asked share, and dropping the smallest of
    /// them would fall below it.
    #[test]
    fn dominant_components_are_minimal(
        a in proptest::collection::vec(0.0f64..1.0, 1..40), share in 0.05f64..1.0,
    ) {
        let d = dominant_components(&a, share);
        let total: f64 = a.iter().map(|x| x * x).sum();
        prop_assume!(total > 0.0);
        let held: f64 = d.iter().map(|&i| a[i] * a[i]).sum();
        prop_assert!(held >= share * total * (1.0 - 1e-9));
        let smallest = d.iter().map(|&i| a[i] * a[i]).fold(f64::INFINITY, f64::min);
        prop_assert!(held - smallest < share * total * (1.0 + 1e-9));
    }

    /// A noise-free linear flume of random gain, lag and delay with a periodic paddle signal
    /// (no ramp, whole periods in the run): one correction reaches the target to round-off
    /// (1e-9: the FFTs of 400-800 samples are exact to about 1e-13).
    #[test]
    fn one_update_is_exact_for_a_linear_flume(
        gain in 0.25f64..4.0, lag in -3.0f64..3.0, delay in 0.0f64..1.0,
        period_index in 0usize..4, slope in -0.5f64..0.5,
    ) {
        let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0).unwrap();
        let mut flume = SurrogateFlume::new(paddle)
            .with_gain(gain).unwrap()
            .with_phase_lag(lag).unwrap()
            .with_delay(delay).unwrap();
        // Periods dividing the 20 s run and multiples of dt = 0.05 s.
        let period = [0.8, 1.0, 1.25, 2.0][period_index];
        let target = RegularTarget::new(0.08, period, 1.0).unwrap();
        let mut cfg = RegularConfig::new(20.0, 0.05);
        cfg.window_start = 0.0;
        cfg.tolerance = 1e-9;
        cfg.correct_phase = true;
        cfg.phase_tolerance = 1e-9;
        let r = calibrate_regular(&mut flume, &target, &cfg).unwrap();
        prop_assert_eq!(r.iterations(), 2);

        // Irregular, with a gain that varies linearly over the band as well.
        let paddle = irregular_paddle();
        let target = focused_target(&paddle);
        let mut flume = SurrogateFlume::new(paddle)
            .with_gain(gain).unwrap()
            .with_gain_fn(move |f| 1.0 + slope * (f - 0.75).clamp(-0.5, 0.5))
            .with_phase_lag(lag).unwrap()
            .with_delay(delay).unwrap();
        let mut cfg = IrregularConfig::new(band());
        cfg.amplitude_tolerance = 1e-9;
        cfg.phase_tolerance = 1e-9;
        cfg.dominant_share = 1.0;
        let r = calibrate_irregular(&mut flume, &target, &cfg).unwrap();
        prop_assert_eq!(r.iterations(), 2);
    }
}
