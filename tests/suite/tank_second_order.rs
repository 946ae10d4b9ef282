//! Second-order generation of irregular waves in the SPH tank (`wave.order = "second"`,
//! `Drive::SecondOrderComponents`, `wave::wavemaker2`).
//!
//! Fast: the paddle signal of order two is the linear signal plus the pair terms, for pistons
//! and flaps; too many components are refused by name. Slow tier
//! (`cargo test --release -- --ignored`): the super- and sub-harmonic energies of a focused
//! group at its focus against second-order theory (`examples/second_order.rs`, which the slow
//! test runs).

#[path = "../../examples/second_order.rs"]
#[allow(dead_code)]
mod second_order;

use sphwave::ConfigError;
use sphwave::tank::{Drive, WaveTank};
use sphwave::wave::synthesis::{elevation_record, uniform_times};
use sphwave::wave::wavemaker2::{MAX_SECOND_ORDER_COMPONENTS, Wavemaker2, second_order_motion};
use sphwave::wave::{Component, G, PaddleConfig, PaddleKind, PaddleOrder};

#[test]
fn the_second_order_signal_is_the_linear_one_plus_the_pair_terms() {
    let target = [
        Component::new(1.0, 0.02, 0.3).unwrap(),
        Component::new(1.25, 0.015, -1.0).unwrap(),
    ];
    let times = uniform_times(2000, 0.005, 0.0);
    for kind in [PaddleKind::Piston, PaddleKind::Flap] {
        let paddle = PaddleConfig::new(kind, 0.3, 0.0, 2.0).unwrap();
        let first = paddle
            .irregular_signal_of_order(&target, PaddleOrder::First, &times)
            .unwrap();
        let second = paddle
            .irregular_signal_of_order(&target, PaddleOrder::Second, &times)
            .unwrap();
        let comps = paddle.paddle_components(&target).unwrap();
        let wm = Wavemaker2::new(kind, 0.3, G).unwrap();
        let pairs = second_order_motion(&wm, &comps).unwrap();
        // 2 f_1, f_1 + f_2, 2 f_2 and f_2 - f_1.
        assert_eq!(pairs.len(), 4, "{kind:?}");
        let extra = elevation_record(&pairs, &times);
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        for ((a, b), e) in first.position().iter().zip(second.position()).zip(&extra) {
            // No ramp: the signal is the sum of the components.
            worst = worst.max((b - a - e).abs());
            largest = largest.max(e.abs());
        }
        // Measured 0 to 1e-17 m (the same sums in another order); margin to 1e-15 m.
        assert!(worst < 1e-15, "{kind:?}: {worst:e}");
        // The pair terms move the paddle by millimetres: measured 2.2 mm (piston) and 4.4 mm
        // (flap) at most; a sanity range, 0.1-10 mm.
        eprintln!("{kind:?}: largest pair-term displacement {largest:.3e} m, worst {worst:.1e}");
        assert!(largest > 1e-4 && largest < 1e-2, "{kind:?}: {largest:e}");
    }
}

#[test]
fn too_many_components_are_refused_by_name() {
    let comps: Vec<Component> = (0..=MAX_SECOND_ORDER_COMPONENTS)
        .map(|i| Component::new(0.7 + 0.001 * i as f64, 1e-4, 0.0).unwrap())
        .collect();
    let wm = Wavemaker2::new(PaddleKind::Piston, 0.3, G).unwrap();
    match second_order_motion(&wm, &comps) {
        Err(ConfigError::OutOfRange { field, .. }) => assert_eq!(field, "components"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unramped_paddle_starts_where_it_was_built() {
    // The example's focused group at fp 0.7 Hz, synthesised over its 16 s record, has the
    // paddle 2.8 mm (first order) and 7.6 mm (second order) from its rest position at t = 0;
    // without a ramp the tank refers the signal to that value instead of jumping there.
    let s = second_order::Settings {
        fp: 0.7,
        ..Default::default()
    };
    let (sea, _, _) = second_order::target(&s).unwrap();
    let comps = sea.components_at(second_order::GAUGE_X);
    for (drive, order) in [
        (Drive::Components(comps.clone()), PaddleOrder::First),
        (
            Drive::SecondOrderComponents(comps.clone()),
            PaddleOrder::Second,
        ),
    ] {
        let scene = WaveTank::<2>::regular(0.03, 1.0 / s.fp)
            .unwrap()
            .depth(second_order::DEPTH)
            .unwrap()
            .dp(0.05)
            .unwrap()
            .target_x(second_order::GAUGE_X)
            .unwrap()
            .ramp_periods(0.0)
            .unwrap()
            .duration(4.0)
            .unwrap()
            .drive(drive)
            .build::<f64>()
            .unwrap();
        // The components' phases are at the gauge, at either order.
        assert_eq!(scene.paddle.x_target(), second_order::GAUGE_X, "{order:?}");
        let times = scene.signal.time();
        let raw = scene
            .paddle
            .irregular_signal_of_order(&comps, order, times)
            .unwrap();
        let x0 = raw.position()[0];
        // The case matters: millimetres off rest at t = 0 (2.8 and 7.6 mm measured).
        assert!(x0.abs() > 1e-3, "{order:?}: {x0:e}");
        assert_eq!(scene.signal.position()[0], 0.0, "{order:?}");
        // Otherwise the same motion: the difference is the constant x0 to round-off (one
        // subtraction, below 1e-17 m).
        let worst = raw
            .position()
            .iter()
            .zip(scene.signal.position())
            .map(|(r, p)| (r - x0 - p).abs())
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-15, "{order:?}: {worst:e}");
    }
}

#[test]
#[ignore = "slow tier: a focused group in the SPH tank, about 2.5 min on 2 cores"]
fn second_order_generation_makes_the_second_order_energies_of_theory() {
    // The example's defaults: a focused JONSWAP group at fp 0.7 Hz (kh 0.85) in 0.3 m of
    // water, dp 0.02, the damping zone 4 peak wavelengths out, the Fourtakas term's local
    // hydrostatic reference.
    let s = second_order::Settings::default();
    let o = second_order::run(&s, true).unwrap();
    println!(
        "focused group, second-order generation: super-harmonic energy {:.3} x theory (in \
         phase {:.3}), sub-harmonic {:.3} x theory (in phase {:.3}), drift {:.2e} m/s, {} steps \
         in {:.1} s",
        o.super_ratio, o.super_in_phase, o.sub_ratio, o.sub_in_phase, o.drift, o.steps, o.wall_s
    );
    // The energy of the part of the measured second-order spectrum that is in phase with the
    // theory, over the theory's: beta^2 for the least-squares amplitude ratio beta (the
    // measure that uncorrelated noise does not bias). The criterion is 20 %.
    // Measured 0.843 (super) and 1.078 (sub); with first-order generation 0.806 and 0.068,
    // its spurious free long wave cancelling three quarters of the set-down's amplitude at
    // the focus (examples/second_order.rs, docs/second_order.md).
    let (sup, sub) = (o.super_in_phase.powi(2), o.sub_in_phase.powi(2));
    assert!((sup - 1.0).abs() < 0.2, "super-harmonic {sup}");
    assert!((sub - 1.0).abs() < 0.2, "sub-harmonic {sub}");
}
