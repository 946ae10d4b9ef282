//! Regular waves in the 2D numerical wave tank at CI resolution (H/dp = 2, kh = 2, 8 periods,
//! coefsound 10; Wendland C2, laminar 1e-6 m^2/s, Fourtakas 0.1, Symplectic, mDBC), against
//! linear (Biesel/Airy) theory:
//! - piston (fast tier): first-harmonic height and phase error at 1.5 wavelengths, reflection
//!   coefficient with the damping zone;
//! - flap driven from a motion file written to disk and read back (slow tier): height and
//!   phase at one wavelength; a motion-file piston moves exactly as the built-in signal;
//! - hard case (slow tier): H/lambda = 1/10 at H/dp = 4.8 for 10 periods without blow-up.
//!
//! Each assertion is the value this tank gives, measured and stated beside it, with a margin.
//! The runs are deterministic (bitwise the same on 1 and 2 threads and on every vector code
//! path) and barely move when the fluid positions are perturbed by +-1e-12 m (the piston's
//! height at 1.5 wavelengths by 5e-5, the flap's not in five digits); the same runs in f32
//! move them by about 1 % in height and up to 0.03 rad in phase. The margins are about twice
//! that f32 change, so that round-off of another compiler or libm passes while a change of
//! the method (kernel, boundary, time step, gauge, analysis) fails and asks for the value to
//! be measured again. The steep wave is chaotic: there the margin is set from the spread of
//! round-off-perturbed runs.
//!
//! The analysis window is the last 3 periods: the wave front (group velocity 0.69 m/s) and the
//! two-period ramp have passed 1.75 wavelengths by t = 3.7 s.

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::solver::Solver;
use sphwave::tank::{Drive, HarmonicReport, TankScene, WaveTank, reflection_least_squares};
use sphwave::wave::{MotionSeries, PaddleConfig, PaddleKind, PaddleOrder};

type Tank2 = Solver<2, WendlandC2, Laminar, Symplectic, Fourtakas>;

/// The CI tank: T = 0.8 s in 0.3 m (lambda = 0.96 m, kh = 1.96), dp = 0.02 m, damping from
/// 2 to 3 wavelengths.
fn ci_tank(height: f64) -> WaveTank<2> {
    WaveTank::<2>::regular(height, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .coefsound(10.0)
        .unwrap()
        .damping(2.0, 3.0, 10.0)
        .unwrap()
        .gauges(&[0.5, 1.0, 1.25, 1.5, 1.75])
        .unwrap()
}

fn solver(scene: &mut TankScene<f64, 2>) -> Tank2 {
    scene
        .solver_builder()
        .unwrap()
        .viscosity(Laminar::new(1e-6).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap()
}

/// Runs `periods` periods and returns the per-gauge report over the last 3 periods.
fn run(tank: WaveTank<2>, periods: f64) -> (TankScene<f64, 2>, Vec<HarmonicReport>) {
    let period = tank.period();
    let mut scene = tank
        .duration(periods * period + 1.0)
        .unwrap()
        .build()
        .unwrap();
    let mut s = solver(&mut scene);
    let rep = scene
        .run_regular(&mut s, periods, 3.0, 40.0)
        .unwrap()
        .report;
    let st = s.stats();
    println!(
        "particles {} steps {} wall {:.1} s, {:.3e} particle-steps/s",
        s.particles().len(),
        st.steps,
        st.wall_s,
        st.particle_steps_per_s()
    );
    for r in &rep {
        println!(
            "x/L {:.2}: amplitude ratio {:.4}, phase error {:+.3} rad, second harmonic / Stokes-2 {:.2}",
            r.x_over_lambda, r.amp_ratio, r.phase_error, r.second_ratio
        );
    }
    (scene, rep)
}

fn at(rep: &[HarmonicReport], x_over_lambda: f64) -> HarmonicReport {
    *rep.iter()
        .find(|r| (r.x_over_lambda - x_over_lambda).abs() < 1e-9)
        .unwrap()
}

#[test]
fn piston_height_phase_and_reflection() {
    let (scene, rep) = run(ci_tank(0.04), 8.0);
    let r = at(&rep, 1.5);
    // Measured 0.9178 of the target (f32: 0.9281); margin 0.021, twice the f32 change, so
    // [0.897, 0.939]: the 8 % shortfall of this coarse tank (H/dp = 2) is what is asserted.
    assert!(
        (r.amp_ratio - 0.9178).abs() < 0.021,
        "height at 1.5 wavelengths: {:.4} of the target",
        r.amp_ratio
    );
    // Measured +0.039 rad (f32: +0.037; along the tank f32 moves the phase by up to 0.029 rad,
    // at 1.75 wavelengths); margin 0.06 rad, twice the largest f32 change.
    assert!(
        (r.phase_error - 0.039).abs() < 0.06,
        "phase error {:.4} rad",
        r.phase_error
    );
    // Incident/reflected separation over the gauges from 1 to 1.75 wavelengths.
    let h: Vec<_> = rep[1..].iter().map(|r| r.harmonics).collect();
    let refl = reflection_least_squares(scene.wave.k(), &scene.gauge_x[1..], &h).unwrap();
    println!(
        "reflection: incident {:.4} m, reflected {:.4} m, Kr = {:.4}",
        refl.incident, refl.reflected, refl.coefficient
    );
    // Measured Kr = 0.0028 (f32: 0.0062); margin 0.007, twice the f32 change.
    assert!(
        refl.coefficient < 0.0028 + 0.007,
        "Kr = {:.4}",
        refl.coefficient
    );
}

#[test]
#[ignore = "slow: 7 periods of the 2D tank"]
fn flap_from_a_motion_file() {
    // The flap's Biesel signal, written as a DualSPHysics-style motion file and read back.
    let depth = ci_tank(0.04).build::<f64>().unwrap().depth;
    let cfg = PaddleConfig::new(PaddleKind::Flap, depth, 0.0, 0.0)
        .unwrap()
        .with_ramp(1.6)
        .unwrap();
    let times: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.004).collect();
    let signal = cfg
        .regular_signal(0.04, 0.8, 0.0, PaddleOrder::First, &times)
        .unwrap();
    let path = std::env::temp_dir().join(format!("sphwave_flap_{}.txt", std::process::id()));
    signal.write_file(&path).unwrap();
    let read = MotionSeries::read_file(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let tank = ci_tank(0.04)
        .flap()
        .drive(Drive::Series(read))
        .gauges(&[0.5, 1.0])
        .unwrap();
    let (_, rep) = run(tank, 7.0);
    let r = at(&rep, 1.0);
    // Measured 0.9733 of the target (f32, when f64 read 0.9705: 0.9613); margin 0.019, twice
    // the f32 change.
    assert!(
        (r.amp_ratio - 0.9733).abs() < 0.019,
        "flap height at one wavelength: {:.4} of the target",
        r.amp_ratio
    );
    // Measured +0.077 rad (f32, when f64 read +0.075: +0.041); margin 0.07 rad, twice the f32
    // change.
    assert!(
        (r.phase_error - 0.077).abs() < 0.07,
        "flap phase error at one wavelength: {:.4} rad",
        r.phase_error
    );
}

#[test]
fn motion_file_piston_moves_as_the_built_in_signal() {
    let built_in = ci_tank(0.04).duration(2.0).unwrap();
    let mut a = built_in.build::<f64>().unwrap();
    let series = a.signal.clone();
    let mut b = built_in
        .drive(Drive::Series(series))
        .build::<f64>()
        .unwrap();
    let (mut sa, mut sb) = (solver(&mut a), solver(&mut b));
    for _ in 0..30 {
        sa.step().unwrap();
        sb.step().unwrap();
    }
    assert_eq!(sa.particles().pos, sb.particles().pos);
}

#[test]
#[ignore = "slow: 10 periods of a steep wave"]
fn steep_wave_runs_ten_periods_without_blow_up() {
    // H / lambda = 1/10 (lambda = 0.961 m), H/dp = 4.8; shorter tank, one gauge.
    let tank = WaveTank::<2>::regular(0.0961, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .coefsound(10.0)
        .unwrap()
        .damping(1.5, 2.5, 10.0)
        .unwrap()
        .gauges(&[1.0])
        .unwrap();
    let (_, rep) = run(tank, 10.0);
    // It ran (no blow-up error). Measured 0.8606 of the linear target at one wavelength; when
    // it read 0.8525, runs perturbed by round-off (fluid positions +-1e-12 m; the
    // neighbour-list skin at 0.05 and 0.2, which changes only the summation order) gave
    // 0.8584, 0.8597 and 0.8518, a spread of 0.008: margin 0.02, two and a half times that
    // spread.
    let r = at(&rep, 1.0);
    assert!(
        (r.amp_ratio - 0.8606).abs() < 0.02,
        "steep wave height at one wavelength: {:.4} of the target",
        r.amp_ratio
    );
}
