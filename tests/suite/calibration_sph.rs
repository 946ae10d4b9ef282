//! Calibration against the SPH wave tank itself (`tank::SphFlume`) at CI resolution
//! (T = 0.8 s in 0.3 m, dp = 0.02 m, coefsound 10, mDBC, damping from 2 to 3 wavelengths):
//! - regular waves, H = 4 cm at one wavelength: converges to 5 % within 4 iterations (Nunziata
//!   2025, section 5.1, reports 2-3);
//! - a short, coarse focused group (band 1.0-1.6 Hz, crest 3 cm at t = 8 s of a 16 s record at
//!   one peak wavelength, dp = 0.025 m): the amplitude and phase errors of the dominant
//!   components fall over the first three iterations.
//!
//! - the flume takes the CFL number and the shifting of a run (fast tier).
//!
//! The two calibrations are in the slow tier (`cargo test --release -- --ignored`); the fast tier runs the SPH
//! flume through `sphwave calibrate` in `tests/suite/cli.rs` and `tests/suite/cli_precision.rs`.

use sphwave::calibration::{
    CalibrationError, Flume, FocusedGroup, IrregularConfig, RegularConfig, RegularTarget,
    calibrate_irregular, calibrate_regular,
};
use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::solver::Shifting;
use sphwave::tank::{SphFlume, WaveTank};
use sphwave::wave::MotionSeries;
use sphwave::wave::synthesis::Band;
use sphwave::wave::{JonswapNormalisation, Spectrum};

type Flume2 = SphFlume<2, WendlandC2, Laminar, Symplectic, Fourtakas>;

fn flume(control_over_lambda: f64, dp: f64, damping: (f64, f64)) -> Flume2 {
    let tank = WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(dp)
        .unwrap()
        .coefsound(10.0)
        .unwrap()
        .damping(damping.0, damping.1, 10.0)
        .unwrap();
    let lambda = tank.build::<f64>().unwrap().wave.wavelength();
    SphFlume::new(
        tank,
        control_over_lambda * lambda,
        Laminar::new(1e-6).unwrap(),
        Fourtakas::new(0.1).unwrap(),
    )
    .unwrap()
}

#[test]
fn the_flume_takes_the_cfl_number_and_shifting_of_a_run() {
    // 0.15 s of still water (the paddle held at rest) in the regular-wave flume.
    let t: Vec<f64> = (0..=3).map(|i| 0.05 * i as f64).collect();
    let series = MotionSeries::new(t, vec![0.0; 4]).unwrap();
    let run = |mut f: Flume2| {
        let rec = f.run(&series).unwrap();
        (f.runs()[0].steps, rec.eta().to_vec())
    };
    let (steps, eta) = run(flume(1.0, 0.02, (2.0, 3.0)));
    let (steps_again, eta_again) = run(flume(1.0, 0.02, (2.0, 3.0)));
    let (steps_half, _) = run(flume(1.0, 0.02, (2.0, 3.0)).cfl(0.1));
    let shifting = Some(Shifting::new(0.02).unwrap());
    let (steps_shifted, eta_shifted) = run(flume(1.0, 0.02, (2.0, 3.0)).shifting(shifting));
    println!(
        "0.15 s: {steps} steps at the default CFL, {steps_half} at 0.1, {steps_shifted} with \
         shifting; control-point records: {eta:?} / shifted {eta_shifted:?}"
    );
    // Deterministic: the same flume twice gives the same run, bit for bit.
    assert_eq!((steps, &eta), (steps_again, &eta_again));
    // The time step is CFL h / (c0 + ...): half the CFL number, twice the steps (measured
    // 354 -> 707; the last step of each output interval is shortened to land on it).
    let ratio = steps_half as f64 / steps as f64;
    assert!((ratio - 2.0).abs() < 0.02, "{steps_half} / {steps} steps");
    // Shifting moves the particles, so the kernel-sum gauge reads otherwise.
    assert_ne!(eta, eta_shifted, "shifting must change the run");
    // A CFL number out of range is refused when the run builds its solver, naming `cfl`.
    let mut bad = flume(1.0, 0.02, (2.0, 3.0)).cfl(5.0);
    let e = bad.run(&series).unwrap_err().to_string();
    assert!(e.contains("cfl"), "{e}");
}

#[test]
#[ignore = "slow: up to 4 SPH tank runs of 7 periods"]
fn regular_wave_converges_to_five_percent_within_four_iterations() {
    let mut f = flume(1.0, 0.02, (2.0, 3.0));
    let target = RegularTarget::new(0.04, 0.8, 0.0).unwrap();
    // 7 periods; the stationary window is the last 3 (front and ramp past the control point
    // by t = 3 s).
    let mut cfg = RegularConfig::new(5.6, 0.02);
    cfg.window_start = 3.2;
    cfg.max_iterations = 4;
    let result = calibrate_regular(&mut f, &target, &cfg).unwrap();
    let errors = result.history.amplitude_errors();
    println!(
        "regular: {} iterations, height errors {errors:?}, input height {:.4} m for a 0.04 m target",
        result.iterations(),
        result.input_height()
    );
    for r in f.runs() {
        println!(
            "  run: {} steps, {:.1} s, {:.3e} particle-steps/s",
            r.steps,
            r.wall_s,
            r.particle_steps_per_s()
        );
    }
    // Measured: 2 iterations, height errors 0.053 then 0.0007 (input height 0.0421 m). The
    // requirement itself is asserted: within 5 % in at most 4 iterations.
    assert!(result.iterations() <= 4);
    assert!(result.last().amplitude_error < 0.05);
}

#[test]
#[ignore = "slow: 3 SPH tank runs of a 16 s record"]
fn focused_group_errors_fall_over_the_first_iterations() {
    // A 16 s record (ten components in the band, 1/16 Hz apart) focused at its middle: with
    // fewer, longer-spaced components (an 8 s record, five components) the periodic target's
    // side lobes fill the first seconds, where the tank is still at rest, and the components
    // next to the peak cannot converge (measured: their errors grew from 0.21 to 0.27).
    let mut f = flume(1.0, 0.025, (1.5, 2.5));
    let group = FocusedGroup {
        spectrum: Spectrum::jonswap(0.04, 1.25, 3.3, JonswapNormalisation::Goda).unwrap(),
        band: Band::new(1.0, 1.6).unwrap(),
        crest: 0.03,
        t_focus: 8.0,
        duration: 16.0,
        dt: 0.02,
        bound_waves: true,
    };
    let target = group
        .record(sphwave::calibration::Flume::paddle(&f))
        .unwrap();
    let mut cfg = IrregularConfig::new(Band::new(1.0, 1.6).unwrap());
    cfg.max_iterations = 3;
    let history = match calibrate_irregular(&mut f, &target, &cfg) {
        Ok(r) => r.history,
        Err(CalibrationError::NotConverged { history, .. }) => *history,
        Err(e) => panic!("{e}"),
    };
    let (a, p) = (history.amplitude_errors(), history.phase_errors());
    println!("irregular: amplitude errors {a:?}, phase errors {p:?} rad");
    // Measured over 3 iterations: amplitude errors 0.236, 0.052, 0.049; phase errors 0.165,
    // 0.066, 0.023 rad. Asserted: both fall from the first iteration to the last (or the
    // phase ends within 10 degrees).
    assert!(a.len() >= 2);
    let last = a.len() - 1;
    assert!(a[last] < a[0], "amplitude errors {a:?}");
    assert!(
        p[last] < p[0] || p[last] < std::f64::consts::PI / 18.0,
        "phase errors {p:?}"
    );
}
