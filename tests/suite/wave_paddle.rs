//! Paddle signals (piston, flap, Madsen second order, ramp), the calibration convention, and
//! motion files.

use sphwave::spectral::{Window, analyse};
use sphwave::wave::motion_file::MotionFileError;
use sphwave::wave::paddle::flap_angle;
use sphwave::wave::synthesis::{Band, elevation_record, random_sea, uniform_times};
use sphwave::wave::transfer::{madsen_second_harmonic, piston_height_to_stroke};
use sphwave::wave::{
    Component, G, JonswapNormalisation, LinearWave, MotionSeries, PaddleConfig, PaddleKind,
    PaddleOrder, Spacing, Spectrum, wavenumber, wrap_phase,
};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Complex amplitude a e^{i phi} of the analysed bin nearest `f`.
fn bin(sig: &[f64], dt: f64, t0: f64, f: f64) -> (f64, f64) {
    let a = analyse(sig, dt, t0, Window::Rectangular).unwrap();
    let j = a.bin_of(f).unwrap();
    (a.amplitudes()[j], a.phases()[j])
}

#[test]
fn regular_piston_first_and_second_order() {
    let (h, t, height, phase) = (0.8, 1.0, 0.06, 0.7);
    let (xp, xt) = (0.0, 3.2);
    let cfg = PaddleConfig::new(PaddleKind::Piston, h, xp, xt)
        .unwrap()
        .with_ramp(3.0 * t)
        .unwrap();
    let times = uniform_times(3000, 0.01, 0.0);
    let lw = LinearWave::from_period(t, h, G).unwrap();
    let (k, kh) = (lw.k(), lw.kh());
    let s0 = height / piston_height_to_stroke(kh).unwrap();
    let phi_p = phase + k * (xt - xp) - FRAC_PI_2;

    let first = cfg
        .regular_signal(height, t, phase, PaddleOrder::First, &times)
        .unwrap();
    // Ramp: starts at rest.
    assert_eq!(first.position()[0], 0.0);
    // Window [5 s, 25 s): 20 whole periods.
    let (w0, w1) = (500, 2500);
    let (a1, p1) = bin(&first.position()[w0..w1], 0.01, 5.0, 1.0 / t);
    assert!((a1 - s0 / 2.0).abs() < 1e-12, "{a1} vs {}", s0 / 2.0);
    assert!(wrap_phase(p1 - phi_p).abs() < 1e-10);

    let second = cfg
        .regular_signal(height, t, phase, PaddleOrder::Second, &times)
        .unwrap();
    let x2 = madsen_second_harmonic(height, h, kh).unwrap();
    let (a1b, p1b) = bin(&second.position()[w0..w1], 0.01, 5.0, 1.0 / t);
    assert!((a1b - a1).abs() < 1e-12 && wrap_phase(p1b - p1).abs() < 1e-10);
    // X2 sin(2 (omega t + phi_p + pi/2)) = X2 cos(2 omega t + 2 phi_p + pi/2).
    let (a2, p2) = bin(&second.position()[w0..w1], 0.01, 5.0, 2.0 / t);
    let (re, im) = (
        x2 * (2.0 * phi_p + FRAC_PI_2).cos(),
        x2 * (2.0 * phi_p + FRAC_PI_2).sin(),
    );
    assert!((a2 * p2.cos() - re).abs() < 1e-12 && (a2 * p2.sin() - im).abs() < 1e-12);
    assert!((a2 - x2.abs()).abs() < 1e-12);
    eprintln!("Madsen: S0/2 = {:.6} m, X2 = {x2:.3e} m", s0 / 2.0);
}

#[test]
fn ramp_shape() {
    let cfg = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 0.0)
        .unwrap()
        .with_ramp(2.0)
        .unwrap();
    assert_eq!(cfg.ramp(-1.0), 0.0);
    assert_eq!(cfg.ramp(0.0), 0.0);
    assert!((cfg.ramp(1.0) - 0.5).abs() < 1e-15);
    assert_eq!(cfg.ramp(2.0), 1.0);
    assert_eq!(cfg.ramp(5.0), 1.0);
    let no = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 0.0).unwrap();
    assert_eq!(no.ramp(0.0), 1.0);
}

/// A linear "tank": each paddle component makes a gauge component with the Biesel height,
/// the forward propagation from paddle to gauge, and an unknown gain and delay standing for
/// what the SPH model gets wrong.
fn tank(cfg: &PaddleConfig, paddle: &[Component]) -> Vec<Component> {
    paddle
        .iter()
        .map(|c| {
            let k = wavenumber(c.omega(), cfg.depth(), G).unwrap();
            let tf = cfg.height_to_stroke(k * cfg.depth()).unwrap();
            let gain = 0.9 - 0.1 * c.frequency;
            let delay = 0.3;
            Component {
                frequency: c.frequency,
                amplitude: c.amplitude * tf * gain,
                phase: c.phase + FRAC_PI_2
                    - k * (cfg.x_target() - cfg.x_paddle())
                    - c.omega() * delay,
            }
        })
        .collect()
}

#[test]
fn calibration_update_converges_on_a_linear_tank() {
    // Target components on the bins of a 40 s record, calibration through records and FFT:
    // phi_in += wrap(phi_tgt - phi_out), a_in *= a_tgt / a_out (Nunziata 2025, eqs. 3.16-3.17).
    let s = Spectrum::jonswap(0.08, 0.75, 3.3, JonswapNormalisation::Goda).unwrap();
    let band = Band::new(0.6, 0.9).unwrap();
    let target = random_sea(
        &s,
        band,
        0,
        Spacing::FftBins { duration: 40.0 },
        5,
        4.0,
        1.0,
        G,
    )
    .unwrap()
    .components()
    .to_vec();
    for kind in [PaddleKind::Piston, PaddleKind::Flap] {
        let cfg = PaddleConfig::new(kind, 1.0, 0.0, 4.0).unwrap();
        let (dt, t0) = (0.05, 100.0);
        let times = uniform_times(800, dt, t0);
        let mut input = target.clone();
        let mut errors = Vec::new();
        for _ in 0..3 {
            let out = tank(&cfg, &cfg.paddle_components(&input).unwrap());
            let rec = elevation_record(&out, &times);
            let a = analyse(&rec, dt, t0, Window::Rectangular).unwrap();
            let mut worst: f64 = 0.0;
            for (inp, tg) in input.iter_mut().zip(&target) {
                let j = a.bin_of(tg.frequency).unwrap();
                let (ao, po) = (a.amplitudes()[j], a.phases()[j]);
                worst = worst
                    .max((ao / tg.amplitude - 1.0).abs())
                    .max(wrap_phase(tg.phase - po).abs());
                inp.amplitude *= tg.amplitude / ao;
                inp.phase += wrap_phase(tg.phase - po);
            }
            errors.push(worst);
        }
        // First iteration sees the gain/delay error; after one correction it is gone.
        assert!(errors[0] > 0.1, "{kind:?}: {errors:?}");
        assert!(errors[1] < 1e-9 && errors[2] < 1e-9, "{kind:?}: {errors:?}");
    }
}

#[test]
fn irregular_signal_is_the_sum_of_paddle_components() {
    let cfg = PaddleConfig::new(PaddleKind::Flap, 0.6, 0.0, 2.0)
        .unwrap()
        .with_ramp(4.0)
        .unwrap();
    let target = [
        Component::new(0.7, 0.01, 0.2).unwrap(),
        Component::new(0.9, 0.008, -1.0).unwrap(),
    ];
    let times = uniform_times(1000, 0.02, 0.0);
    let sig = cfg.irregular_signal(&target, &times).unwrap();
    let pc = cfg.paddle_components(&target).unwrap();
    for (i, &t) in times.iter().enumerate() {
        let raw: f64 = pc.iter().map(|c| c.value(t)).sum();
        assert!((sig.position()[i] - raw * cfg.ramp(t)).abs() < 1e-15);
    }
    // Flap moves more than a piston for the same wave (smaller H/S).
    let piston = PaddleConfig::new(PaddleKind::Piston, 0.6, 0.0, 2.0).unwrap();
    let pp = piston.paddle_components(&target).unwrap();
    assert!(pc[0].amplitude > pp[0].amplitude);
    // Phase: back-propagation adds k (x_target - x_paddle), minus a quarter period.
    let k = wavenumber(TAU * 0.7, 0.6, G).unwrap();
    assert!((pc[0].phase - (0.2 + 2.0 * k - FRAC_PI_2)).abs() < 1e-12);
    assert!((flap_angle(0.06, 0.6).unwrap() - 0.1f64.atan()).abs() < 1e-15);
}

#[test]
fn bad_paddle_input() {
    let cfg = PaddleConfig::new(PaddleKind::Flap, 0.6, 0.0, 2.0).unwrap();
    let t = uniform_times(10, 0.1, 0.0);
    assert!(
        cfg.regular_signal(0.05, 1.0, 0.0, PaddleOrder::Second, &t)
            .is_err()
    );
    assert!(
        cfg.regular_signal(0.05, 0.0, 0.0, PaddleOrder::First, &t)
            .is_err()
    );
    assert!(
        cfg.regular_signal(-0.05, 1.0, 0.0, PaddleOrder::First, &t)
            .is_err()
    );
    assert!(
        cfg.regular_signal(0.05, 1.0, f64::NAN, PaddleOrder::First, &t)
            .is_err()
    );
    assert!(PaddleConfig::new(PaddleKind::Piston, -1.0, 0.0, 1.0).is_err());
    assert!(PaddleConfig::new(PaddleKind::Piston, 1.0, 2.0, 1.0).is_err());
    assert!(cfg.with_ramp(-1.0).is_err());
    assert!(cfg.with_gravity(0.0).is_err());
    let bad = [Component {
        frequency: -1.0,
        amplitude: 0.1,
        phase: 0.0,
    }];
    assert!(cfg.paddle_components(&bad).is_err());
    // Non-increasing times.
    assert!(
        cfg.regular_signal(0.05, 1.0, 0.0, PaddleOrder::First, &[0.0, 0.0])
            .is_err()
    );
}

#[test]
fn motion_file_round_trip_is_bitwise() {
    let cfg = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0)
        .unwrap()
        .with_ramp(2.0)
        .unwrap();
    let m = cfg
        .regular_signal(
            0.1,
            1.3,
            0.4,
            PaddleOrder::Second,
            &uniform_times(500, 0.01, 0.0),
        )
        .unwrap();
    let path = std::env::temp_dir().join(format!("sphwave_motion_{}.csv", std::process::id()));
    m.write_file(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("time [s];x [m]\n0.0;0.0\n"));
    let back = MotionSeries::read_file(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(back.len(), 500);
    assert!(
        back.time()
            .iter()
            .zip(m.time())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    assert!(
        back.position()
            .iter()
            .zip(m.position())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    // Interpolation.
    let mid = 0.5 * (m.position()[100] + m.position()[101]);
    assert!((back.position_at(1.005) - mid).abs() < 1e-15);
}

#[test]
fn motion_file_formats_and_errors() {
    let semicolon = "time;x;y;z\n0;0;0;0\n0.5;0.01;0;0\n1;-0.02;0;0\n";
    let comma = "# comment\n0,0\n0.5, 0.01\n\n1,-0.02\n";
    let spaces = "t x\n0 0\n0.5\t0.01\n   1   -0.02  \n";
    let a = MotionSeries::read(semicolon.as_bytes()).unwrap();
    assert_eq!(a, MotionSeries::read(comma.as_bytes()).unwrap());
    assert_eq!(a, MotionSeries::read(spaces.as_bytes()).unwrap());
    assert_eq!(a.position(), &[0.0, 0.01, -0.02]);

    match MotionSeries::read("0;0\n0.1;abc\n".as_bytes()) {
        Err(MotionFileError::Parse { line, .. }) => assert_eq!(line, 2),
        other => panic!("{other:?}"),
    }
    match MotionSeries::read("0;0\nfoo;1\n".as_bytes()) {
        Err(MotionFileError::Parse { line, .. }) => assert_eq!(line, 2),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        MotionSeries::read("0;0\n0.2\n".as_bytes()),
        Err(MotionFileError::Parse { line: 2, .. })
    ));
    assert!(matches!(
        MotionSeries::read("0;0\n0;1\n".as_bytes()),
        Err(MotionFileError::Config(_))
    ));
    assert!(matches!(
        MotionSeries::read("header only\n".as_bytes()),
        Err(MotionFileError::Config(_))
    ));
    assert!(matches!(
        MotionSeries::read("0;nan\n".as_bytes()),
        Err(MotionFileError::Config(_))
    ));
    assert!(matches!(
        MotionSeries::read_file("/nonexistent/dir/motion.csv"),
        Err(MotionFileError::Io(_))
    ));
    assert!(MotionSeries::new(vec![0.0, 1.0], vec![0.0]).is_err());
}

#[test]
fn paddle_phase_agrees_with_the_spatial_convention() {
    // The paddle phase is the elevation phase *at the paddle* of the target sea (propagated
    // with eta = a cos(omega t - k x + phi0), a wave travelling to +x: its crest at x = c t)
    // minus a quarter period.
    use sphwave::wave::synthesis::LinearSea;
    let target = vec![
        Component::new(0.6, 0.01, 0.3).unwrap(),
        Component::new(1.1, 0.004, -2.0).unwrap(),
    ];
    let (xp, xt, h) = (-1.0, 6.0, 0.9);
    let sea = LinearSea::new(target.clone(), xt, h, G).unwrap();
    let at_paddle = sea.components_at(xp);
    let cfg = PaddleConfig::new(PaddleKind::Piston, h, xp, xt).unwrap();
    let pc = cfg.paddle_components(&target).unwrap();
    for (p, e) in pc.iter().zip(&at_paddle) {
        assert!(wrap_phase(p.phase - (e.phase - FRAC_PI_2)).abs() < 1e-12);
    }
    // And the crest of a single component moves towards +x at the phase speed.
    let lw = LinearWave::from_frequency(0.6, h, G).unwrap();
    let one = LinearSea::new(vec![Component::new(0.6, 0.01, 0.0).unwrap()], 0.0, h, G).unwrap();
    let dt = 0.1;
    assert!((one.elevation(lw.phase_speed() * dt, dt) - 0.01).abs() < 1e-15);
}
