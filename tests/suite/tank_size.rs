//! `WaveTank::size` counts the particles `WaveTank::build` generates, exactly, without
//! generating them: 2D and 3D, damping zone, beach, no absorber, flap, side walls and periodic,
//! and a spacing far too fine to build.

use crate::common::alloc::allocated_bytes;
use sphwave::particles::ParticleKind;
use sphwave::tank::{Sides, WaveTank};

fn assert_counts<const D: usize>(name: &str, tank: &WaveTank<D>) {
    let size = tank.size().unwrap();
    let scene = tank.build::<f64>().unwrap();
    let p = &scene.particles;
    let of = |k: ParticleKind| p.kind.iter().filter(|&&x| x == k).count();
    assert_eq!(size.fluid, of(ParticleKind::Fluid), "{name}: fluid");
    assert_eq!(size.fixed, of(ParticleKind::FixedBoundary), "{name}: fixed");
    assert_eq!(
        size.paddle,
        of(ParticleKind::MovingBoundary),
        "{name}: paddle"
    );
    assert_eq!(size.total(), p.len(), "{name}: total");
    assert!(size.paddle > 0 && size.fixed > 0, "{name}: {size:?}");
    assert_eq!(size.h, scene.h, "{name}: h");
    assert_eq!(size.c0, scene.eos.c0(), "{name}: c0");
    assert_eq!(size.length, scene.length, "{name}: length");
}

fn coarse() -> WaveTank<2> {
    WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
}

#[test]
fn counts_match_the_built_tank_in_2d() {
    assert_counts("damping", &coarse().damping(2.0, 3.0, 10.0).unwrap());
    assert_counts(
        "no absorber",
        &coarse().absorber(sphwave::tank::Absorber::None).unwrap(),
    );
    assert_counts("beach 1:10", &coarse().beach(1.5, 0.1).unwrap());
    assert_counts("steep beach", &coarse().beach(1.0, 0.7).unwrap());
    assert_counts("flap", &coarse().flap().damping(2.0, 3.0, 10.0).unwrap());
    assert_counts(
        "fine, odd spacing",
        &coarse().dp(0.0137).unwrap().beach(1.2, 0.25).unwrap(),
    );
}

#[test]
fn counts_match_the_built_tank_in_3d() {
    let flume = |sides| {
        WaveTank::<3>::regular(0.04, 0.8)
            .unwrap()
            .depth(0.2)
            .unwrap()
            .dp(0.04)
            .unwrap()
            .damping(1.0, 1.5, 10.0)
            .unwrap()
            .gauges(&[0.5])
            .unwrap()
            .width(0.2, sides)
            .unwrap()
    };
    assert_counts("3d walls", &flume(Sides::Walls));
    assert_counts("3d periodic", &flume(Sides::Periodic));
    assert_counts(
        "3d beach walls",
        &flume(Sides::Walls).beach(0.8, 0.5).unwrap(),
    );
}

#[test]
fn a_tank_too_large_to_build_is_sized_at_once() {
    // About 9e7 particles: sized from the layout, without building them (building would
    // allocate some 10 GB).
    let before = allocated_bytes();
    let size = coarse()
        .dp(1e-4)
        .unwrap()
        .damping(2.0, 3.0, 10.0)
        .unwrap()
        .size()
        .unwrap();
    let used = allocated_bytes() - before;
    println!("sizing allocated {used} bytes");
    // Measured: 321,681 bytes. Limit 1 MiB: three times that, for changes of the layout
    // code, and four orders of magnitude below what building the particles would take.
    assert!(used < 1 << 20, "sizing allocated {used} bytes");
    // Fluid: 3000 rows over the depth by the tank length (3 wavelengths) in dp.
    let rows = (0.3f64 / 1e-4).round() as usize;
    let cols = (size.length / 1e-4).round() as usize;
    assert_eq!(size.fluid, rows * cols);
    assert!(size.total() > 80_000_000, "{size:?}");
    // The spacing of the coarse tank scales the count by (0.02 / 1e-4)^2 within the walls'
    // share.
    let coarse_size = coarse().damping(2.0, 3.0, 10.0).unwrap().size().unwrap();
    let ratio = size.fluid as f64 / coarse_size.fluid as f64;
    assert!((ratio / 40_000.0 - 1.0).abs() < 0.02, "{ratio}");
}
