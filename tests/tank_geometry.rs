//! The wave-tank builder's particles, normals, domain and gauges, without running: lattice
//! alignment (fluid and boundary exactly dp apart), mDBC normals for every boundary particle
//! a fluid particle can see (flat walls, corners, the beach slope, side walls), the paddle's
//! motion, still-water gauge readings against the known level, and configuration errors that
//! name their field.

use sphwave::Real;
use sphwave::kernel::{Kernel, WendlandC2};
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::probe::GaugeRecorder;
use sphwave::solver::presets::DualSphysics;
use sphwave::tank::{Sides, WaveTank};

fn coords<const D: usize>(p: &Particles<f64, D>, i: usize) -> [f64; D] {
    std::array::from_fn(|k| p.pos[i][k].to_f64_lossless())
}

/// Smallest fluid-boundary distance, and whether every boundary particle within `reach` of a
/// fluid particle has a normal.
fn check_layout<const D: usize>(p: &Particles<f64, D>, reach: f64) -> (f64, usize) {
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i].is_fluid()).collect();
    let mut dmin = f64::INFINITY;
    let mut missing = 0;
    for b in (0..p.len()).filter(|&i| p.kind[i].is_boundary()) {
        let xb = coords(p, b);
        let mut near = f64::INFINITY;
        for &a in &fluid {
            let xa = coords(p, a);
            let d = (0..D).map(|k| (xa[k] - xb[k]).powi(2)).sum::<f64>().sqrt();
            near = near.min(d);
        }
        dmin = dmin.min(near);
        if near < reach && p.normal[b].norm() == 0.0 {
            missing += 1;
        }
    }
    (dmin, missing)
}

#[test]
fn piston_tank_is_on_one_lattice_with_normals_everywhere() {
    let tank = WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .damping(2.0, 3.0, 10.0)
        .unwrap()
        .gauges(&[0.5, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 2.9])
        .unwrap();
    let scene = tank.build::<f64>().unwrap();
    let p = &scene.particles;
    let dp = scene.dp;
    // Depth and length are whole spacings; the fluid fills them exactly.
    let nx = (scene.length / dp).round() as usize;
    assert!((scene.length / dp - nx as f64).abs() < 1e-9);
    assert_eq!(p.fluid_count(), nx * 15);
    assert!((scene.length - 3.0 * scene.wave.wavelength()).abs() <= 0.5 * dp);
    let h = scene.h;
    let (dmin, missing) = check_layout(p, WendlandC2::SUPPORT * h);
    assert!((dmin - dp).abs() < 1e-9, "fluid-boundary gap {dmin}");
    assert_eq!(missing, 0);
    // Normals: paddle faces +x, bed +z, end wall -x, its corner diagonal; length 2 x distance.
    for i in 0..p.len() {
        let x = coords(p, i);
        let n = p.normal[i];
        match p.kind[i] {
            ParticleKind::MovingBoundary => {
                assert_eq!(p.motion[i], 0);
                assert!(x[0] < 0.0 && x[1] > 0.0);
                assert!((n[0] + 2.0 * x[0]).abs() < 1e-12 && n[1] == 0.0);
            }
            ParticleKind::FixedBoundary if x[0] > 0.0 && x[0] < scene.length && x[1] < 0.0 => {
                assert!(n[0].abs() < 1e-12 && (n[1] + 2.0 * x[1]).abs() < 1e-12);
            }
            ParticleKind::FixedBoundary if x[0] > scene.length && x[1] < 0.0 => {
                let (ex, ez) = (scene.length - x[0], -x[1]);
                let reach =
                    sphwave::scene::boundary_layers(WendlandC2::SUPPORT * h, dp) as f64 * dp;
                if (ex * ex + ez * ez).sqrt() <= reach {
                    assert!(
                        (n[0] - 2.0 * ex).abs() < 1e-9 && (n[1] - 2.0 * ez).abs() < 1e-9,
                        "corner normal {n:?} at {x:?}"
                    );
                }
            }
            _ => {}
        }
    }
    // The bed reaches 10 H behind the paddle.
    let xmin = (0..p.len()).map(|i| coords(p, i)[0]).fold(0.0, f64::min);
    assert!(xmin <= -10.0 * 0.04 + dp);
    // Gauges at the requested wavelengths.
    assert_eq!(scene.gauge_x.len(), 8);
    assert!((scene.gauge_x[3] - 1.5 * scene.wave.wavelength()).abs() < 1e-12);
    assert!(scene.damping.is_some());
}

#[test]
fn beach_normals_are_perpendicular_to_the_slope() {
    let slope = 0.1;
    let scene = WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.2)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .beach(1.0, slope)
        .unwrap()
        .build::<f64>()
        .unwrap();
    let p = &scene.particles;
    let toe = scene.wave.wavelength();
    assert!(scene.damping.is_none());
    // The beach reaches the freeboard: the end wall is past the still-water shoreline.
    assert!(scene.length > toe + scene.depth / slope);
    let (dmin, missing) = check_layout(p, WendlandC2::SUPPORT * scene.h);
    assert!(dmin >= scene.dp - 1e-9, "fluid-boundary gap {dmin}");
    assert_eq!(missing, 0);
    let mut on_slope = 0;
    for i in 0..p.len() {
        let x = coords(p, i);
        if p.kind[i].is_fluid() {
            // Fluid lies above the slope.
            assert!(x[0] < toe || x[1] > slope * (x[0] - toe));
            continue;
        }
        // Beach particles well up the slope, away from the toe and the end wall.
        if x[1] > 0.05 && x[0] < scene.length - 0.2 && x[1] < slope * (x[0] - toe) {
            let n = p.normal[i];
            let len = n.norm();
            if len > 0.0 {
                let (ux, uz) = (n[0] / len, n[1] / len);
                let s = (1.0 + slope * slope).sqrt();
                assert!((ux + slope / s).abs() < 1e-9 && (uz - 1.0 / s).abs() < 1e-9);
                // Length: twice the distance below the slope.
                let dist = (slope * (x[0] - toe) - x[1]) / s;
                assert!((len - 2.0 * dist).abs() < 1e-9);
                on_slope += 1;
            }
        }
    }
    assert!(on_slope > 100, "{on_slope} beach particles checked");
}

#[test]
fn narrow_3d_flume_with_walls_or_periodic() {
    for sides in [Sides::Walls, Sides::Periodic] {
        let scene = WaveTank::<3>::regular(0.04, 0.8)
            .unwrap()
            .depth(0.2)
            .unwrap()
            .dp(0.025)
            .unwrap()
            .coefh(1.0)
            .unwrap()
            .width(0.275, sides)
            .unwrap()
            .damping(1.0, 2.0, 10.0)
            .unwrap()
            .gauges(&[0.5])
            .unwrap()
            .build::<f64>()
            .unwrap();
        let p = &scene.particles;
        let per_slice = ((scene.length / 0.025).round() * 8.0) as usize;
        assert_eq!(p.fluid_count(), per_slice * 11);
        match sides {
            Sides::Periodic => {
                assert!(matches!(scene.domain[1], Axis::Periodic { .. }));
                assert!((0..p.len()).all(|i| p.pos[i][1] > 0.0 && p.pos[i][1] < 0.275));
            }
            Sides::Walls => {
                assert!(matches!(scene.domain[1], Axis::Bounded { .. }));
                // A side-wall particle facing the middle of the bed has a +y normal.
                let i = (0..p.len())
                    .find(|&i| {
                        let x = coords(p, i);
                        x[1] < 0.0 && x[1] > -0.025 && x[2] > 0.1 && x[0] > 0.5 && x[0] < 0.6
                    })
                    .unwrap();
                let n = p.normal[i];
                assert!(n[0].abs() < 1e-12 && n[2].abs() < 1e-12 && (n[1] - 0.025).abs() < 1e-12);
            }
        }
    }
}

/// The still-water level read by the tank's gauges at t = 0, against the lattice's free
/// surface (half a spacing above the top fluid row): the issue asks for an error below 0.1 dp.
fn still_level_error<const D: usize>(tank: WaveTank<D>) -> f64 {
    let mut scene = tank.build::<f64>().unwrap();
    let dp = scene.dp;
    let s: DualSphysics<D> = scene
        .solver_builder::<WendlandC2, _, _, _>()
        .unwrap()
        .build()
        .unwrap();
    let mut rec = GaugeRecorder::<f64, D>::new(0.1, scene.depth).unwrap();
    for (i, g) in scene.gauges.iter().enumerate() {
        rec.add_surface(format!("g{i}"), g.clone());
    }
    rec.sample(&s);
    let worst = (0..scene.gauges.len())
        .map(|i| rec.column(i).unwrap()[0].abs())
        .fold(0.0, f64::max);
    worst / dp
}

#[test]
fn still_water_gauges_read_the_level_within_a_tenth_of_dp() {
    let e2 = still_level_error(
        WaveTank::<2>::regular(0.04, 0.8)
            .unwrap()
            .depth(0.3)
            .unwrap()
            .dp(0.02)
            .unwrap(),
    );
    let e3 = still_level_error(
        WaveTank::<3>::regular(0.04, 0.8)
            .unwrap()
            .depth(0.2)
            .unwrap()
            .dp(0.025)
            .unwrap()
            .coefh(1.0)
            .unwrap()
            .width(0.275, Sides::Periodic)
            .unwrap()
            .damping(1.0, 2.0, 10.0)
            .unwrap()
            .gauges(&[0.5, 1.0])
            .unwrap(),
    );
    println!("still-water gauge error: 2D {e2:.4} dp, 3D {e3:.4} dp");
    assert!(e2 < 0.1 && e3 < 0.1, "2D {e2} dp, 3D {e3} dp");
}

#[test]
fn configuration_errors_name_their_field() {
    let t = || WaveTank::<2>::regular(0.04, 0.8).unwrap();
    let msg = |e: sphwave::ConfigError| e.to_string();
    assert!(msg(t().coefh(-1.0).unwrap_err()).contains("numerics.coefh"));
    assert!(msg(t().coefsound(1.0).unwrap_err()).contains("numerics.coefsound"));
    assert!(msg(t().depth(0.0).unwrap_err()).contains("tank.depth"));
    assert!(msg(t().damping(3.0, 2.0, 5.0).unwrap_err()).contains("absorber.end"));
    assert!(msg(t().beach(1.0, 2.0).unwrap_err()).contains("absorber.slope"));
    assert!(msg(t().gauges(&[1.0, -1.0]).unwrap_err()).contains("gauges[1]"));
    assert!(msg(WaveTank::<2>::regular(-0.1, 0.8).unwrap_err()).contains("wave.height"));
    // Combinations checked at build.
    let coarse = t().depth(0.1).unwrap().dp(0.05).unwrap().build::<f64>();
    assert!(msg(coarse.err().unwrap()).contains("numerics.dp"));
    let far = t()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .damping(2.0, 3.0, 10.0)
        .unwrap()
        .gauges(&[3.5])
        .unwrap()
        .build::<f64>();
    assert!(msg(far.err().unwrap()).contains("gauges[0]"));
    let no_width = WaveTank::<3>::regular(0.04, 0.8).unwrap().build::<f64>();
    assert!(msg(no_width.err().unwrap()).contains("tank.width"));
}
