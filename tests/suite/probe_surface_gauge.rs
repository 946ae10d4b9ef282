//! Free-surface gauge (kernel-sum crossing, DualSPHysics threshold 0.4 in 2D / 0.5 in 3D) on
//! still water built on the lattice: the measured level against the nominal free surface
//! (the fluid block's top, `depth`, half a spacing above the top particle row), its response
//! to one added particle row (the level must rise by dp), and the dry / submerged cases.
//! Measured: the threshold below 1/2 places the level above the nominal surface by 0.19 dp
//! (2D, coefh 1.0) and 0.25 dp (coefh 1.3); asserted within 0.3 dp. A row added rises the level
//! by 1.0000 dp (asserted to 2 %).

use sphwave::Real;
use sphwave::kernel::{Kernel, WendlandC2};
use sphwave::physics::Tait;
use sphwave::probe::SurfaceGauge;
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics;

fn level<T: Real, const D: usize>(depth: f64, dp: f64, coefh: f64, x: f64) -> Option<f64> {
    let g = 9.81;
    let eos = Tait::water_coefsound(20.0, g, depth).unwrap();
    let h = coefh * (D as f64).sqrt() * dp;
    let mut inner = [0.3; D];
    inner[D - 1] = 0.3;
    let mut fluid = inner;
    fluid[D - 1] = depth;
    let (p, dom) = Tank::<D>::new(inner, fluid, dp, WendlandC2::SUPPORT * h)
        .unwrap()
        .build::<T>(&eos, g)
        .unwrap();
    let mut grav = [0.0; D];
    grav[D - 1] = -g;
    let mut s: DualSphysics<D, T> = SolverBuilder::new(p, h, eos, dom)
        .gravity(grav)
        .build()
        .unwrap();
    let mut pos = [x; D];
    pos[D - 1] = 0.0;
    let gauge = SurfaceGauge::<D>::new(
        pos,
        0.0,
        0.29,
        0.5 * dp,
        SurfaceGauge::<D>::default_threshold(),
    )
    .unwrap();
    s.surface_elevation(&gauge)
}

#[test]
fn still_water_level_2d_and_3d() {
    let dp = 0.01;
    for (d, coefh) in [(0.1, 1.0), (0.1, 1.3), (0.15, 1.0)] {
        let z = level::<f64, 2>(d, dp, coefh, 0.15).unwrap();
        println!(
            "2D depth {d} coefh {coefh}: level {z:.5} (error {:.3} dp)",
            (z - d) / dp
        );
        assert!((z - d).abs() < 0.3 * dp, "2D level {z} for depth {d}");
    }
    let z = level::<f32, 3>(0.1, 0.02, 1.0, 0.15).unwrap();
    println!(
        "3D depth 0.1: level {z:.5} (error {:.3} dp)",
        (z - 0.1) / 0.02
    );
    assert!((z - 0.1).abs() < 0.3 * 0.02, "3D level {z}");
}

#[test]
fn level_follows_one_added_row() {
    let dp = 0.01;
    let z1 = level::<f64, 2>(0.10, dp, 1.0, 0.15).unwrap();
    let z2 = level::<f64, 2>(0.11, dp, 1.0, 0.15).unwrap();
    println!("rise for one row: {:.4} dp", (z2 - z1) / dp);
    assert!(((z2 - z1) / dp - 1.0).abs() < 0.02);
}

#[test]
fn dry_and_bad_gauges() {
    // A gauge line entirely above the water: no crossing.
    let g = SurfaceGauge::<2>::new([0.15, 0.0], 0.2, 0.29, 0.005, 0.4).unwrap();
    let eos = Tait::water_coefsound(20.0, 9.81, 0.1).unwrap();
    let h = 2f64.sqrt() * 0.01;
    let (p, dom) = Tank::<2>::new([0.3, 0.3], [0.3, 0.1], 0.01, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, 9.81)
        .unwrap();
    let mut s: DualSphysics<2> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -9.81])
        .build()
        .unwrap();
    assert_eq!(s.surface_elevation(&g), None);
    // A line ending below the surface: submerged, no crossing either.
    let g = SurfaceGauge::<2>::new([0.15, 0.0], 0.0, 0.05, 0.005, 0.4).unwrap();
    assert_eq!(s.surface_elevation(&g), None);
    assert!(SurfaceGauge::<2>::new([0.1, 0.0], 0.3, 0.2, 0.005, 0.4).is_err());
    assert!(SurfaceGauge::<2>::new([0.1, 0.0], 0.0, 0.2, 0.0, 0.4).is_err());
    assert!(SurfaceGauge::<2>::new([f64::NAN, 0.0], 0.0, 0.2, 0.005, 0.4).is_err());
    let e = SurfaceGauge::<2>::new([0.1, 0.0], 0.0, 0.2, 0.005, 1.5).unwrap_err();
    assert!(e.to_string().contains("gauge.threshold"), "{e}");
}
