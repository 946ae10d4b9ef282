//! The wave-tank builder's particles, normals, domain and gauges (without running): lattice
//! alignment (fluid and boundary exactly dp apart), mDBC normals for every boundary particle
//! a fluid particle can see (flat walls, corners, the beach slope, side walls), the paddle's
//! motion and configuration errors that name their field; and the still-water gauge readings
//! against the known level after the tank has settled (2 s run, the 3D flume in the slow tier).

use sphwave::Real;
use sphwave::kernel::{Kernel, WendlandC2};
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::solver::presets::DualSphysics;
use sphwave::tank::{Drive, Sides, WaveTank};
use sphwave::wave::MotionSeries;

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

#[test]
fn a_motion_file_in_its_own_frame_starts_where_the_paddle_was_built() {
    // Positions 0.05 m off the paddle's rest position (a file written in a flume's own
    // frame), starting at t = 0.1 s: held at 0.05 m before, then a stroke of 1 cm. As in
    // DualSPHysics, which moves an object by the differences from the file's first position,
    // the paddle starts at rest where it was built and moves by the file's differences.
    let file = MotionSeries::new(vec![0.1, 0.5, 0.9], vec![0.05, 0.06, 0.05]).unwrap();
    let scene = WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .dp(0.05)
        .unwrap()
        .duration(1.0)
        .unwrap()
        .drive(Drive::Series(file.clone()))
        .build::<f64>()
        .unwrap();
    let sig = &scene.signal;
    assert_eq!(sig.position_at(0.0), 0.0);
    assert_eq!(sig.time(), file.time());
    // The same motion otherwise: the file less 0.05 m, to one subtraction's round-off
    // (below 1e-17 m; margin to 1e-15 m).
    let worst = file
        .position()
        .iter()
        .zip(sig.position())
        .map(|(f, p)| (f - 0.05 - p).abs())
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-15, "{worst:e}");
    assert!((sig.position_at(0.5) - 0.01).abs() < 1e-15);
}

/// The still-water level read by the tank's gauges after `settle` seconds with the paddle held
/// still (its signal a displacement of zero): the largest |eta| over the gauges and the samples
/// (every 0.1 s) from `settle / 2` on, in units of dp, and the same at t = 0.
fn still_level_error<T: Real, const D: usize>(tank: WaveTank<D>, settle: f64) -> (f64, f64) {
    let still = MotionSeries::new(vec![0.0, 1e3], vec![0.0, 0.0]).unwrap();
    let mut scene = tank.drive(Drive::Series(still)).build::<T>().unwrap();
    let dp = scene.dp;
    let mut s: DualSphysics<D, T> = scene
        .solver_builder::<WendlandC2, _, _, _>()
        .unwrap()
        .build()
        .unwrap();
    let mut rec = scene.gauge_recorder(0.1).unwrap();
    s.run_until(settle, rec.interval(), |s| rec.sample(s))
        .unwrap();
    let worst = |from: f64| {
        let times = rec.times();
        (0..scene.gauges.len())
            .flat_map(|i| {
                let c = rec.column(i).unwrap();
                (0..c.len())
                    .filter(move |&k| times[k] >= from - 1e-9)
                    .map(move |k| c[k])
            })
            .fold(0.0f64, |m, e| m.max(e.abs()))
            / dp
    };
    let at_start = (0..scene.gauges.len())
        .map(|i| rec.column(i).unwrap()[0].abs())
        .fold(0.0, f64::max)
        / dp;
    (at_start, worst(0.5 * settle))
}

/// The default case's tank (`cases/default.toml`: 0.3 m deep, dp = 0.02 m, coefsound 10,
/// damping from 2 to 3 wavelengths; here the `DualSphysics` preset's viscosity and diffusion),
/// 2 s of still water.
#[test]
fn still_water_gauges_read_the_level_after_settling_2d() {
    let (e0, e) = still_level_error::<f64, 2>(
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
            .gauges(&[0.5, 1.0, 1.25, 1.5, 1.75])
            .unwrap(),
        2.0,
    );
    println!("2D still water: |eta| at t = 0 {e0:.4} dp, largest over 1-2 s {e:.4} dp");
    // Measured: 0.0021 dp at t = 0 (the lattice as built, its surface half a spacing above
    // the top row); 0.060 dp over 1-2 s (the settling slosh, largest at t = 1.7 s at the gauge
    // nearest the paddle; the f32 run reads 0.059, and perturbing the positions by +-1e-12 m
    // does not move it in four digits). Margins: 0.008 dp at t = 0, 0.02 dp (a third of the
    // value) after settling, so that the bound, 0.08 dp, stays below the tenth of a spacing a
    // still-water gauge must read.
    assert!(e0 < 0.0021 + 0.008, "t = 0: {e0} dp");
    assert!(e < 0.060 + 0.02, "largest |eta| over 1-2 s: {e} dp");
}

/// The narrow 3D flume, periodic across (11 k particles), 2 s of still water, in f32 (as the
/// 3D flume of `tank_3d.rs`; the same run in f64 reads the same level to 1e-3 dp and takes 2.2
/// times as long).
#[test]
#[ignore = "slow: 2 s of a 3D flume"]
fn still_water_gauges_read_the_level_after_settling_3d() {
    let (e0, e) = still_level_error::<f32, 3>(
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
        2.0,
    );
    println!("3D still water: |eta| at t = 0 {e0:.4} dp, largest over 1-2 s {e:.4} dp");
    // Measured: 0.0004 dp at t = 0, 0.0535 dp over 1-2 s (f64: 0.0004 and 0.054). Margins as in 2D: 0.008 dp at t = 0,
    // 0.02 dp (about a third of the value) after settling, the bound below a tenth of dp.
    assert!(e0 < 0.0004 + 0.008, "t = 0: {e0} dp");
    assert!(e < 0.0535 + 0.02, "largest |eta| over 1-2 s: {e} dp");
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
