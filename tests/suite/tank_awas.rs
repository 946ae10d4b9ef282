//! Active wave absorption at the piston (`tank::AwasSettings`, `solver::Awas`).
//!
//! Fast: in still water the absorption leaves the paddle at rest (its gauge reads the still
//! water level); the tank refuses it where it cannot work. Slow tier
//! (`cargo test --release -- --ignored`): the paddle's reflection coefficient in a tank closed
//! by a reflecting wall, with and without absorption (`examples/absorption.rs`, which the
//! slow test runs).

#[path = "../../examples/absorption.rs"]
#[allow(dead_code)]
mod absorption;

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::solver::Solver;
use sphwave::tank::{Absorber, AwasSettings, Drive, WaveTank};
use sphwave::wave::MotionSeries;

fn tank(height: f64) -> WaveTank<2> {
    WaveTank::<2>::regular(height, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .absorber(Absorber::Wall { end: 1.5 })
        .unwrap()
}

#[test]
fn still_water_leaves_the_paddle_at_rest() {
    // A wave height too small to matter (1e-6 m) stands for still water; absorption from t = 0.
    let settings = AwasSettings::new().with_start(Some(0.0)).unwrap();
    let mut scene = tank(1e-6).awas(Some(settings)).build::<f64>().unwrap();
    let mut s: Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas> = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let (mut max_offset, mut max_eta) = (0.0f64, 0.0f64);
    s.run_until(1.0, 0.02, |s| {
        let (_, st) = s.awas().unwrap();
        max_offset = max_offset.max(st.offset.abs());
        if st.measured.is_finite() {
            max_eta = max_eta.max(st.measured.abs());
        }
    })
    .unwrap();
    let (_, st) = s.awas().unwrap();
    println!(
        "1 s of still water: largest |eta| at the paddle gauge {max_eta:.3e} m, largest \
         correction {max_offset:.3e} m, {} misses",
        st.misses
    );
    assert_eq!(
        st.misses, 0,
        "the gauge in front of the paddle lost the surface"
    );
    // Measured: |eta| <= 2.1e-3 m (the tank settling), offset <= 7.5e-4 m; bounds twice
    // that, against a stroke of 2.4e-2 m for the design wave of this tank.
    assert!(max_eta < 4.2e-3, "{max_eta}");
    assert!(max_offset < 1.5e-3, "{max_offset}");
}

#[test]
fn absorption_is_refused_where_it_cannot_work() {
    let on = Some(AwasSettings::new());
    let e = tank(0.04).flap().awas(on).build::<f64>().err().unwrap();
    assert!(e.to_string().contains("tank.awas"), "{e}");
    let series = MotionSeries::new(vec![0.0, 1.0], vec![0.0, 0.0]).unwrap();
    let e = tank(0.04)
        .drive(Drive::Series(series))
        .awas(on)
        .build::<f64>()
        .err()
        .unwrap();
    assert!(e.to_string().contains("motion file"), "{e}");
    let e = AwasSettings::new().with_gauge_offset_dp(2.0).unwrap_err();
    assert!(e.to_string().contains("tank.awas.gauge_offset_dp"), "{e}");
}

#[test]
#[ignore = "slow: two 20-period tank runs, about 2 min"]
fn absorption_takes_the_paddle_reflection_below_a_tenth() {
    let s = absorption::Settings::default();
    let without = absorption::run(&s, false).unwrap();
    let with = absorption::run(&s, true).unwrap();
    println!("without: {without:?}\nwith: {with:?}");
    // Measured (dp 0.02, window 14.5-18.5 periods): without 0.856 (a paddle at rest: full
    // reflection less the losses over 1.2 wavelengths there and back), bound 0.8; with
    // 0.068, bound 0.1 (the target of a useful absorber).
    assert!(without.kr > 0.8, "{without:?}");
    assert!(with.kr < 0.1, "{with:?}");
    // No drift: the mean correction over the window measured -2.6 mm (the stroke of the
    // design wave is 24 mm); bound 5 mm.
    assert!(with.mean_offset.abs() < 0.005, "{with:?}");
}
