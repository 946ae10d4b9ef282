//! The wave's loss of height along the default tank, fitted across its five gauges
//! ([`decay_fit`]) instead of read from one gauge: the scene of `cases/default.toml` (H =
//! 0.04 m, T = 0.8 s, d = 0.3 m, dp = 0.02 m, coefh 1.3, coefsound 10, Fourtakas delta = 0.1,
//! Symplectic, mDBC, damping from 2 to 3 wavelengths, gauges at 0.5 / 1 / 1.25 / 1.5 / 1.75
//! wavelengths), run 12 periods and analysed over the last 6, with three set-ups: Wendland C2
//! and Wendland C4 (same h, same neighbours) with artificial viscosity alpha = 0.01, and the
//! default case's Wendland C4 with laminar viscosity nu = 1e-6 m^2/s. docs/wave_decay.md has
//! the study these runs come from.
//!
//! Measured (f64, bitwise the same on any thread count): heights over the target at the five
//! gauges 0.9519 / 0.8907 / 0.8654 / 0.8507 / 0.8178 with C2, 0.9490 / 0.9197 / 0.8965 /
//! 0.8912 / 0.8684 with C4, 0.9776 / 0.9689 / 0.9483 / 0.9534 / 0.9333 with C4 and laminar
//! viscosity; phase errors +0.02 to +0.10 rad (C2), -0.01 to -0.04 rad (C4), +0.01 to +0.02
//! rad (C4, laminar).
//!
//! Slow tier: three runs of about 22,600-22,900 steps each (about 35 s each on 2 cores); the
//! C2 run is shared with `tank_shifting` and `tank_relaxation` (`common::default_tank_c2`).

use sphwave::integrator::Symplectic;
use sphwave::kernel::{Kernel, WendlandC4};
use sphwave::physics::{Artificial, Fourtakas, Laminar, Viscosity};
use sphwave::solver::Solver;
use sphwave::tank::{DecayFit, HarmonicReport, WaveTank, decay_fit};

use crate::common::default_tank_c2::{self as shared, default_tank_c2};

/// Periods run and periods analysed at the end.
const PERIODS: f64 = 12.0;
const ANALYSED: f64 = 6.0;

fn run<K: Kernel, V: Viscosity + Default>(visc: V) -> DecayFit {
    let tank = WaveTank::<2>::default_case();
    let mut scene = tank.duration(PERIODS * 0.8 + 1.0).unwrap().build().unwrap();
    let mut s: Solver<2, K, V, Symplectic, Fourtakas> = scene
        .solver_builder()
        .unwrap()
        .viscosity(visc)
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let rep = scene
        .run_regular(&mut s, PERIODS, ANALYSED, 40.0)
        .unwrap()
        .report;
    fit(&format!("{} + {}", K::NAME, V::NAME), &rep, s.stats().steps)
}

/// The Wendland C2 run with alpha = 0.01: the run shared with `tank_shifting` and
/// `tank_relaxation` (`common::default_tank_c2`), the same scene and solver as [`run`].
fn run_c2() -> DecayFit {
    let shared = default_tank_c2();
    assert_eq!(shared::PERIODS, PERIODS);
    fit(
        "Wendland C2 + artificial (shared run)",
        &shared.report(PERIODS, ANALYSED),
        shared.steps.1,
    )
}

fn fit(name: &str, rep: &[HarmonicReport], steps: u64) -> DecayFit {
    let fit = decay_fit(rep).unwrap();
    println!(
        "{name}: heights {:?}, phases {:?}, {fit:?}, {steps} steps",
        rep.iter()
            .map(|r| (r.amp_ratio * 1e4).round() / 1e4)
            .collect::<Vec<_>>(),
        rep.iter()
            .map(|r| (r.phase_error * 1e3).round() / 1e3)
            .collect::<Vec<_>>(),
    );
    fit
}

#[test]
#[ignore = "slow: three 12-period runs of the default tank, about 35 s each"]
fn wendland_c4_and_laminar_viscosity_lose_less_height_per_wavelength() {
    let alpha = || Artificial::new(0.01, 1.0).unwrap();
    let c2 = run_c2();
    let c4 = run::<WendlandC4, _>(alpha());
    let c4_laminar = run::<WendlandC4, _>(Laminar::new(1e-6).unwrap());
    // Measured: C2 loses 0.1109 per wavelength (slope standard error 0.0065), C4 0.0671
    // (0.0054), C4 with laminar viscosity 0.0348 (0.0078). Margin 0.015: about twice the
    // fit's standard error, and about what the f32 round-off change of the heights (about 1 %
    // at single gauges) moves a fit over five gauges.
    let measured = [
        (&c2, 0.1109, "C2"),
        (&c4, 0.0671, "C4"),
        (&c4_laminar, 0.0348, "C4 laminar"),
    ];
    for (fit, loss, name) in measured {
        assert!(
            (fit.per_wavelength - loss).abs() < 0.015,
            "{name} loses {:.4} per wavelength (measured {loss})",
            fit.per_wavelength
        );
    }
    // The paddle makes the full height with every set-up: the fit puts 1.0066 (C2), 0.9832
    // (C4) and 0.9977 (C4 laminar) at x = 0; margin 0.02 (the 1 % round-off scale, twice).
    assert!((c2.at_paddle - 1.0066).abs() < 0.02, "{c2:?}");
    assert!((c4.at_paddle - 0.9832).abs() < 0.02, "{c4:?}");
    assert!(
        (c4_laminar.at_paddle - 0.9977).abs() < 0.02,
        "{c4_laminar:?}"
    );
    // C4 keeps more of the wave: measured 0.0438 less loss per wavelength than C2; asserted
    // more than 0.03 less (the difference less the two fits' standard errors, 0.012). Laminar
    // viscosity with C4 keeps more still: measured 0.0323 less than C4 with alpha = 0.01;
    // asserted more than 0.015 less (the difference less the two standard errors, 0.013).
    assert!(
        c4.per_wavelength < c2.per_wavelength - 0.03,
        "C4 {:.4} against C2 {:.4}",
        c4.per_wavelength,
        c2.per_wavelength
    );
    assert!(
        c4_laminar.per_wavelength < c4.per_wavelength - 0.015,
        "C4 laminar {:.4} against C4 {:.4}",
        c4_laminar.per_wavelength,
        c4.per_wavelength
    );
}
