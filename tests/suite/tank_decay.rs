//! The wave's loss of height along the default tank, fitted across its five gauges
//! ([`decay_fit`]) instead of read from one gauge: the scene and numerics of `cases/default.toml`
//! (H = 0.04 m, T = 0.8 s, d = 0.3 m, dp = 0.02 m, coefh 1.3, coefsound 10, artificial
//! viscosity alpha = 0.01, Fourtakas delta = 0.1, Symplectic, mDBC, damping from 2 to 3
//! wavelengths, gauges at 0.5 / 1 / 1.25 / 1.5 / 1.75 wavelengths), run 12 periods and
//! analysed over the last 6, with Wendland C2 (the default kernel) and Wendland C4 (same h,
//! same neighbours). docs/wave_decay.md has the study these runs come from.
//!
//! Measured (f64, bitwise the same on any thread count): heights over the target at the five
//! gauges 0.9519 / 0.8907 / 0.8654 / 0.8507 / 0.8178 with C2, 0.9490 / 0.9197 / 0.8965 /
//! 0.8912 / 0.8684 with C4; phase errors +0.02 to +0.10 rad (C2) and -0.01 to -0.04 rad (C4).
//!
//! Slow tier: two runs of about 22,600 steps each (about 35 s each on 2 cores).

use sphwave::integrator::Symplectic;
use sphwave::kernel::{Kernel, WendlandC2, WendlandC4};
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::solver::Solver;
use sphwave::tank::{DecayFit, WaveTank, decay_fit};

/// Periods run and periods analysed at the end.
const PERIODS: f64 = 12.0;
const ANALYSED: f64 = 6.0;

fn run<K: Kernel>() -> DecayFit {
    let tank = WaveTank::<2>::regular(0.04, 0.8)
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
        .unwrap();
    let mut scene = tank.duration(PERIODS * 0.8 + 1.0).unwrap().build().unwrap();
    let mut s: Solver<2, K, Artificial, Symplectic, Fourtakas> = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let rep = scene
        .run_regular(&mut s, PERIODS, ANALYSED, 40.0)
        .unwrap()
        .report;
    let fit = decay_fit(&rep).unwrap();
    println!(
        "{}: heights {:?}, phases {:?}, {fit:?}, {} steps",
        K::NAME,
        rep.iter()
            .map(|r| (r.amp_ratio * 1e4).round() / 1e4)
            .collect::<Vec<_>>(),
        rep.iter()
            .map(|r| (r.phase_error * 1e3).round() / 1e3)
            .collect::<Vec<_>>(),
        s.stats().steps
    );
    fit
}

#[test]
#[ignore = "slow: two 12-period runs of the default tank, about 35 s each"]
fn wendland_c4_loses_less_height_per_wavelength_than_c2() {
    let c2 = run::<WendlandC2>();
    let c4 = run::<WendlandC4>();
    // Measured: C2 loses 0.1109 per wavelength (slope standard error 0.0065), C4 0.0671
    // (0.0054). Margin 0.015: about twice the fit's standard error, and about what the f32
    // round-off change of the heights (about 1 % at single gauges) moves a fit over five
    // gauges.
    let (c2_measured, c4_measured) = (0.1109, 0.0671);
    assert!(
        (c2.per_wavelength - c2_measured).abs() < 0.015,
        "C2 loses {:.4} per wavelength (measured {c2_measured})",
        c2.per_wavelength
    );
    assert!(
        (c4.per_wavelength - c4_measured).abs() < 0.015,
        "C4 loses {:.4} per wavelength (measured {c4_measured})",
        c4.per_wavelength
    );
    // The paddle makes the full height with either kernel: the fit puts 1.0066 (C2) and
    // 0.9832 (C4) at x = 0; margin 0.02 (the 1 % round-off scale, twice).
    assert!((c2.at_paddle - 1.0066).abs() < 0.02, "{c2:?}");
    assert!((c4.at_paddle - 0.9832).abs() < 0.02, "{c4:?}");
    // C4 keeps more of the wave: measured 0.0438 less loss per wavelength than C2; asserted
    // more than 0.03 less (the difference less the two fits' standard errors, 0.012).
    assert!(
        c4.per_wavelength < c2.per_wavelength - 0.03,
        "C4 {:.4} against C2 {:.4}",
        c4.per_wavelength,
        c2.per_wavelength
    );
}
