//! Damping zone (DualSPHysics `JDsDamping.cpp`; Nunziata 2025, eq. 4.4): particles spaced further
//! apart than the kernel support (no interactions at all) moving along y in a periodic box: every
//! particle's velocity after n steps must be the initial one times the product over steps of
//! max(0, 1 - dt f(x)^2 beta), to round-off (particles do not move across x). Outside the zone it
//! is unchanged.

use sphwave::dim::Vector;
use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{NoDiffusion, NoViscosity, Tait};
use sphwave::scene::add_block;
use sphwave::solver::{DampingZone, Solver, SolverBuilder};

#[test]
fn velocities_decay_by_the_zone_factor() {
    let dp = 0.1;
    let mut p = Particles::<f64, 2>::new();
    add_block(
        &mut p,
        ParticleKind::Fluid,
        [0.0, 0.0],
        [1.0, 0.4],
        dp,
        1000.0,
    )
    .unwrap();
    let u = 0.1;
    for v in p.vel.iter_mut() {
        *v = Vector::<f64, 2>::new(0.0, u);
    }
    let eos = Tait::water(10.0).unwrap();
    let h = 0.02; // support 0.04 m < dp: no particle has a neighbour
    let axes = [
        Axis::Periodic { lo: 0.0, hi: 1.0 },
        Axis::Periodic { lo: 0.0, hi: 0.4 },
    ];
    let zone = DampingZone::new(0.5, 0.8, 10.0).unwrap();
    let mut s: Solver<2, WendlandC2, NoViscosity, Symplectic, NoDiffusion> =
        SolverBuilder::new(p, h, eos, axes)
            .damping(zone)
            .build()
            .unwrap();
    let mut dts = Vec::new();
    for _ in 0..50 {
        dts.push(s.step().unwrap());
    }
    let p = s.particles();
    let mut inside = 0;
    for i in 0..p.len() {
        let x = p.pos[i][0];
        let want: f64 = u * dts.iter().map(|&dt| zone.factor(x, dt)).product::<f64>();
        assert!(
            (p.vel[i][1] - want).abs() <= 1e-12 * u && p.vel[i][0].abs() <= 1e-12 * u,
            "x = {x}: v = {:?}, want (0, {want})",
            p.vel[i]
        );
        if x > 0.5 {
            inside += 1;
            assert!(p.vel[i][1] < u);
        } else {
            assert_eq!(p.vel[i][1], u);
        }
    }
    assert!(inside > 0);
    // Full strength beyond x1: the factor is 1 - dt beta.
    assert_eq!(zone.factor(0.9, 0.01), 1.0 - 0.01 * 10.0);
    assert_eq!(zone.factor(0.65, 0.01), 1.0 - 0.01 * 0.25 * 10.0);
    assert!(DampingZone::new(1.0, 0.5, 10.0).is_err());
    assert!(DampingZone::new(0.0, 0.5, -1.0).is_err());
}
