//! Relaxation zones in the tank (`tank::RelaxationGeneration`, `Absorber::Relaxation`,
//! `solver::RelaxationZone`).
//!
//! Fast: a generating zone makes the target wave at its inner edge within a few periods while
//! the paddle stays at rest; the tank refuses a zone where it cannot work. Slow tier
//! (`cargo test --release -- --ignored`): the heights along the tank past a generating zone,
//! for a regular wave and a JONSWAP sea, against the same tank's moving paddle, and an
//! absorbing zone's reflection coefficient against the damping zone's
//! (`examples/relaxation.rs`, which the slow tests run).
//!
//! Every run is deterministic; the margins are those of `tests/suite/tank_waves.rs` for this tank
//! (about twice the change the same run shows in f32, 1 % in height).

#[path = "../../examples/relaxation.rs"]
#[allow(dead_code)]
mod relaxation;

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::particles::ParticleKind;
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::solver::Solver;
use sphwave::tank::{Absorber, AwasSettings, Drive, RelaxationGeneration, WaveTank};

use crate::common::default_tank_c2::default_tank_c2;
use sphwave::wave::MotionSeries;

/// The default tank's wave (H 0.04 m, T 0.8 s) in 0.3 m at dp 0.02, coefsound 10, a damping
/// zone from 2 to 3 wavelengths (replaced by the zones under test).
pub(crate) fn tank() -> WaveTank<2> {
    WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .coefsound(10.0)
        .unwrap()
        .damping(2.0, 3.0, 10.0)
        .unwrap()
}

#[test]
fn a_generating_zone_makes_the_target_wave_with_the_paddle_at_rest() {
    let periods = 5.0;
    let mut scene = tank()
        .relaxation_generation(Some(RelaxationGeneration::default()))
        .unwrap()
        .gauges(&[0.5, 1.0])
        .unwrap()
        .duration(periods * 0.8 + 1.0)
        .unwrap()
        .build::<f64>()
        .unwrap();
    assert!(scene.signal.position().iter().all(|&x| x == 0.0));
    assert_eq!(scene.relaxation.len(), 1);
    let mut s: Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas> = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let paddle_face = |s: &Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas>| {
        let p = s.particles();
        p.pos
            .iter()
            .zip(&p.kind)
            .filter(|(_, k)| **k == ParticleKind::MovingBoundary)
            .map(|(x, _)| x[0])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let face_before = paddle_face(&s);
    // 40 samples a period (0.02 s), the last 2 of 5 periods analysed.
    let rep = scene
        .run_regular(&mut s, periods, 2.0, 40.0)
        .unwrap()
        .report;
    for r in &rep {
        println!(
            "x/L {:.2}: amplitude ratio {:.4}, phase error {:+.3} rad",
            r.x_over_lambda, r.amp_ratio, r.phase_error
        );
    }
    // The paddle never moved: its wall is the tank's left end.
    assert_eq!(paddle_face(&s), face_before);
    // Measured over periods 3-5: 1.0106 of the target at 0.5 L (the zone's centre), 1.0299 at
    // 1 L (its inner edge), phase errors -0.002 and -0.001 rad; margins 0.02 in height and
    // 0.06 rad in phase (twice this tank's f32 changes, tests/suite/tank_waves.rs).
    for (r, height) in rep.iter().zip([1.0106, 1.0299]) {
        assert!(
            (r.amp_ratio - height).abs() < 0.02,
            "x/L {}: {:.4}",
            r.x_over_lambda,
            r.amp_ratio
        );
        assert!(r.phase_error.abs() < 0.06, "{:.4}", r.phase_error);
    }
}

#[test]
fn zones_are_refused_where_they_cannot_work() {
    let on = Some(RelaxationGeneration::default());
    let e = tank()
        .relaxation_generation(on)
        .unwrap()
        .awas(Some(AwasSettings::new()))
        .build::<f64>()
        .err()
        .unwrap();
    assert!(e.to_string().contains("tank.awas"), "{e}");
    let series = MotionSeries::new(vec![0.0, 1.0], vec![0.0, 0.0]).unwrap();
    let e = tank()
        .drive(Drive::Series(series))
        .relaxation_generation(on)
        .unwrap()
        .build::<f64>()
        .err()
        .unwrap();
    assert!(e.to_string().contains("tank.generation"), "{e}");
    let bad = RelaxationGeneration {
        width: 0.0,
        ..RelaxationGeneration::default()
    };
    let e = tank().relaxation_generation(Some(bad)).err().unwrap();
    assert!(
        e.to_string().contains("tank.generation.width_over_lambda"),
        "{e}"
    );
    let bad = RelaxationGeneration {
        rate: -1.0,
        ..RelaxationGeneration::default()
    };
    let e = tank().relaxation_generation(Some(bad)).err().unwrap();
    assert!(e.to_string().contains("tank.generation.rate"), "{e}");
}

#[test]
#[ignore = "slow: two 12-period tank runs, about 2 min"]
fn heights_past_a_generating_zone_against_the_moving_paddle() {
    let (zone, paddle) = relaxation::generation(0.02, 1000.0, false).unwrap();
    println!("zone {zone:?}\npaddle {paddle:?}");
    // Measured at 1, 1.5, 2, 2.25, 2.5 wavelengths (the zone ends at 1), last 4 of 12
    // periods: zone 1.0283 / 0.9539 / 0.8906 / 0.8544 / 0.8419, paddle 0.8795 / 0.8342 /
    // 0.7997 / 0.7725 / 0.7559. Margin 0.02 (twice the f32 change of this tank).
    for (got, want) in zone.iter().zip([1.0283, 0.9539, 0.8906, 0.8544, 0.8419]) {
        assert!((got - want).abs() < 0.02, "zone {zone:?}");
    }
    for (got, want) in paddle.iter().zip([0.8795, 0.8342, 0.7997, 0.7725, 0.7559]) {
        assert!((got - want).abs() < 0.02, "paddle {paddle:?}");
    }
    // The zone's wave stands above the paddle's at every gauge by 0.082-0.149 (measured):
    // the zone delivers the target where the paddle loses height in its near field; past it
    // both lose the same 6-7 % per half wavelength, the tank's propagation decay
    // (docs/wave_decay.md). Asserted: at least 0.042 above (the smallest gap less the two
    // heights' margins of 0.02).
    for (z, p) in zone.iter().zip(&paddle) {
        assert!(z - p > 0.042, "zone {zone:?} paddle {paddle:?}");
    }
}

#[test]
#[ignore = "slow: an 8-period tank run, and the 12-period run shared with tank_decay"]
fn an_absorbing_zone_reflects_as_little_as_the_damping_zone() {
    let relax = relaxation::absorption_kr(
        0.02,
        Absorber::Relaxation {
            start: 2.0,
            end: 3.0,
            rate: sphwave::solver::RelaxationZone::DEFAULT_ABSORBING_RATE,
        },
    )
    .unwrap();
    // The damping zone's run is the default tank with Wendland C2 and alpha = 0.01 to 8
    // periods, the run shared with `tank_decay` and `tank_shifting`: its gauges are those of
    // the absorption runs and its damping zone `relaxation::DAMPING`.
    let shared = default_tank_c2();
    let wavelength = shared.design.wave.wavelength();
    for (x, want) in shared
        .design
        .gauge_x
        .iter()
        .zip(relaxation::ABSORPTION_GAUGES)
    {
        assert!((x / wavelength - want).abs() < 1e-12, "gauge at {x} m");
    }
    let report = shared.report(8.0, 3.0);
    let damping =
        relaxation::reflection(shared.design.wave.k(), &shared.design.gauge_x, &report).unwrap();
    println!("Kr: relaxation {relax:.4}, damping {damping:.4}");
    // Measured 0.0078 (relaxation zone, Jacobsen's weight, 10 /s) and 0.0157 (damping zone,
    // beta 10 /s), the same zone from 2 to 3 wavelengths; bounds 0.0078 + 0.007 and
    // 0.0157 + 0.007 (the margin of tests/suite/tank_waves.rs for this coefficient).
    assert!(relax < 0.0078 + 0.007, "{relax}");
    assert!(damping < 0.0157 + 0.007, "{damping}");
}

#[test]
#[ignore = "slow: two 16-period tank runs of a JONSWAP sea, about 3 min"]
fn a_sea_past_a_generating_zone_against_the_moving_paddle() {
    let zone = relaxation::sea(0.02, true).unwrap();
    let paddle = relaxation::sea(0.02, false).unwrap();
    println!("zone {zone:?}\npaddle {paddle:?}");
    // Root band energy (0.9-1.7 Hz) over the target linear sea's, 8-16 peak periods, at 1,
    // 1.5, 2, 2.25, 2.5 wavelengths: zone 1.0327 / 0.9622 / 0.9052 / 0.8510 / 0.8152, paddle
    // 0.8605 / 0.8280 / 0.7725 / 0.7355 / 0.7052. Margin 0.02, as for the regular wave.
    for (got, want) in zone.iter().zip([1.0327, 0.9622, 0.9052, 0.8510, 0.8152]) {
        assert!((got - want).abs() < 0.02, "zone {zone:?}");
    }
    for (got, want) in paddle.iter().zip([0.8605, 0.8280, 0.7725, 0.7355, 0.7052]) {
        assert!((got - want).abs() < 0.02, "paddle {paddle:?}");
    }
}
