//! Prescribed boundary motion: moving boundary particles driven by a `Translation` follow
//! `x_ref + X(t)` and carry `V(t)` at the end of every step (Symplectic and Verlet), fixed
//! boundaries stay put, and a moving boundary particle without a registered motion is a
//! configuration error naming the particle.

use sphwave::dim::Vector;
use sphwave::integrator::{Integrator, Symplectic, Verlet};
use sphwave::kernel::WendlandC2;
use sphwave::particles::ParticleKind;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::{Solver, SolverBuilder, Translation};

const A: f64 = 0.01; // stroke amplitude (m)
const W: f64 = 2.0 * std::f64::consts::PI; // rad/s

fn run<I: Integrator + Default>() {
    let dp = 0.01;
    let g = 9.81;
    let eos = Tait::water_coefsound(20.0, g, 0.1).unwrap();
    let h = 2f64.sqrt() * dp;
    let (mut p, dom) = Tank::<2>::new([0.4, 0.2], [0.3, 0.1], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    // The left wall becomes a piston: X(t) = A sin(w t).
    let mut moving = 0;
    for i in 0..p.len() {
        if p.kind[i] == ParticleKind::FixedBoundary && p.pos[i][0] < 0.0 {
            p.kind[i] = ParticleKind::MovingBoundary;
            p.motion[i] = 0;
            moving += 1;
        }
    }
    assert!(moving > 0);
    let motion = Translation::new(
        |t: f64| Vector::<f64, 2>::new(A * (W * t).sin(), 0.0),
        |t: f64| Vector::<f64, 2>::new(A * W * (W * t).cos(), 0.0),
    );
    let mut s: Solver<2, WendlandC2, Artificial, I, Fourtakas> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.05, 1.0).unwrap())
        .motion(Box::new(motion))
        .build()
        .unwrap();
    for _ in 0..200 {
        s.step().unwrap();
        let t = s.time();
        let p = s.particles();
        for i in 0..p.len() {
            match p.kind[i] {
                ParticleKind::MovingBoundary => {
                    let want = p.pos_ref[i] + Vector::<f64, 2>::new(A * (W * t).sin(), 0.0);
                    assert!(
                        (p.pos[i] - want).norm() < 1e-12,
                        "{:?} vs {want:?}",
                        p.pos[i]
                    );
                    assert!((p.vel[i][0] - A * W * (W * t).cos()).abs() < 1e-12);
                    assert_eq!(p.vel[i][1], 0.0);
                }
                ParticleKind::FixedBoundary => {
                    assert_eq!(p.pos[i], p.pos_ref[i]);
                    assert_eq!(p.vel[i], Vector::<f64, 2>::zeros());
                }
                ParticleKind::Fluid => {}
            }
        }
    }
    // The piston has pushed the fluid: some fluid particle moves with a sizeable +x speed.
    let p = s.particles();
    let umax = (0..p.len())
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| p.vel[i][0].abs())
        .fold(0.0, f64::max);
    assert!(
        umax > 0.1 * A * W,
        "fluid does not feel the piston: max |u| = {umax}"
    );
}

#[test]
fn piston_follows_its_motion_symplectic() {
    run::<Symplectic>();
}

#[test]
fn piston_follows_its_motion_verlet() {
    run::<Verlet>();
}

#[test]
fn moving_particle_without_motion_is_an_error() {
    let eos = Tait::water_coefsound(20.0, 9.81, 0.1).unwrap();
    let h = 2f64.sqrt() * 0.01;
    let (mut p, dom) = Tank::<2>::new([0.4, 0.2], [0.3, 0.1], 0.01, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, 9.81)
        .unwrap();
    let i = (0..p.len()).find(|&i| p.kind[i].is_boundary()).unwrap();
    p.kind[i] = ParticleKind::MovingBoundary;
    p.motion[i] = 0;
    let r: Result<Solver<2>, _> = SolverBuilder::new(p, h, eos, dom).build();
    let e = r.err().expect("must fail");
    assert!(
        e.to_string().contains(&format!("particles.motion[{i}]")),
        "{e}"
    );
}

/// A motion read from a sampled series: position interpolated, velocity the segment slope;
/// in a run the piston particles sit at `x_ref + X(t)` after every step.
#[test]
fn series_driven_piston() {
    use sphwave::solver::{Motion, SeriesTranslation};
    use sphwave::wave::motion_file::MotionSeries;
    let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.001).collect();
    let xs: Vec<f64> = times.iter().map(|&t| A * (W * t).sin()).collect();
    let series = MotionSeries::new(times, xs).unwrap();
    let m = SeriesTranslation::new(series.clone(), 0).unwrap();
    let x0 = Vector::<f64, 2>::new(-0.005, 0.05);
    let t = 0.1234;
    let x = Motion::<2>::position(&m, &x0, t);
    assert!((x[0] - (x0[0] + series.position_at(t))).abs() < 1e-15 && x[1] == x0[1]);
    // The segment slope is the speed at the segment's midpoint, at most dt_s/2 away from t:
    // |slope - V(t)| <= A w^2 dt_s / 2 + O(dt_s^2), with dt_s = 1 ms the sampling step.
    let v = Motion::<2>::velocity(&m, &x0, t);
    assert!(
        (v[0] - A * W * (W * t).cos()).abs() < A * W * W * 1e-3,
        "{v:?}"
    );
    assert_eq!(m.speed_at(10.0), 0.0);
    assert!(SeriesTranslation::new(series.clone(), 3).is_err());

    let dp = 0.01;
    let eos = Tait::water_coefsound(20.0, 9.81, 0.1).unwrap();
    let h = 2f64.sqrt() * dp;
    let (mut p, dom) = Tank::<2>::new([0.4, 0.2], [0.3, 0.1], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, 9.81)
        .unwrap();
    for i in 0..p.len() {
        if p.kind[i] == ParticleKind::FixedBoundary && p.pos[i][0] < 0.0 {
            p.kind[i] = ParticleKind::MovingBoundary;
            p.motion[i] = 0;
        }
    }
    let mut s: Solver<2> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -9.81])
        .motion(Box::new(m))
        .build()
        .unwrap();
    for _ in 0..100 {
        s.step().unwrap();
        let (t, p) = (s.time(), s.particles());
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::MovingBoundary {
                assert!((p.pos[i][0] - (p.pos_ref[i][0] + series.position_at(t))).abs() < 1e-12);
            }
        }
    }
}

/// Flap kinematics: the rotation keeps distances to the hinge, its velocity matches a central
/// difference of the position (O(dt^2)), and is perpendicular to the hinge arm.
#[test]
fn rotation_about_a_hinge() {
    use sphwave::solver::{Motion, Rotation};
    let th = |t: f64| 0.1 * (W * t).sin();
    let rate = |t: f64| 0.1 * W * (W * t).cos();
    let m = Rotation::new(0.0, -0.3, th, rate);
    let x0 = Vector::<f64, 3>::new(-0.01, 0.05, 0.2);
    let hinge = Vector::<f64, 3>::new(0.0, 0.05, -0.3);
    for &t in &[0.0, 0.1, 0.37, 0.8] {
        let x = Motion::<3>::position(&m, &x0, t);
        assert!(((x - hinge).norm() - (x0 - hinge).norm()).abs() < 1e-14);
        assert_eq!(x[1], x0[1]);
        let e = 1e-6;
        let fd = (Motion::<3>::position(&m, &x0, t + e) - Motion::<3>::position(&m, &x0, t - e))
            / (2.0 * e);
        let v = Motion::<3>::velocity(&m, &x0, t);
        assert!((v - fd).norm() < 1e-8, "t = {t}: {v:?} vs {fd:?}");
        assert!(v.dot(&(x - hinge)).abs() < 1e-12);
    }
    // Angle zero: the particle is at its reference position.
    let x = Motion::<2>::position(&m, &Vector::<f64, 2>::new(-0.01, 0.2), 0.0);
    assert!((x - Vector::<f64, 2>::new(-0.01, 0.2)).norm() < 1e-15);
}

/// The wall accelerations the no-slip mDBC's pressure cloning reads: the default central
/// difference of a translation's velocity, a rotation's (centripetal and tangential) and the
/// second divided difference of a sampled series, against their analytic values.
#[test]
fn motion_accelerations_match_the_analytic_ones() {
    use sphwave::solver::{Motion, Rotation, SeriesTranslation};
    use sphwave::wave::MotionSeries;
    let w = 2.0 * std::f64::consts::PI / 0.8;
    let a0 = 0.03;
    let piston = Translation::new(
        move |t: f64| Vector::<f64, 2>::new(a0 * (w * t).sin(), 0.0),
        move |t: f64| Vector::<f64, 2>::new(a0 * w * (w * t).cos(), 0.0),
    );
    let x = Vector::<f64, 2>::new(0.0, 0.1);
    let mut worst = 0.0f64;
    for i in 0..50 {
        let t = 0.037 * i as f64;
        let exact = -a0 * w * w * (w * t).sin();
        worst = worst.max((Motion::<2>::acceleration(&piston, &x, t)[0] - exact).abs());
    }
    // Central difference over e = 1e-4 s: truncation error (w e)^2/6 of a w^2 = 1.85 m/s^2,
    // 1.90e-7 m/s^2; measured 1.90e-7 (round-off is 1e-12). Bound: that plus 10 %.
    println!("translation: max acceleration error {worst:.2e} m/s^2");
    assert!(worst < 2.1e-7, "{worst}");

    // Rotation at rate w0 constant: centripetal -w0^2 (x - hinge), here at radius 0.2 m.
    let w0 = 0.5;
    let flap = Rotation::new(0.0, 0.0, move |t: f64| w0 * t, move |_t: f64| w0);
    let r = Vector::<f64, 2>::new(0.2, 0.0);
    let acc = Motion::<2>::acceleration(&flap, &r, 0.0);
    let err = (acc - Vector::<f64, 2>::new(-w0 * w0 * 0.2, 0.0)).amax();
    // Truncation error (w0 e)^2/6 of 0.05 m/s^2, 2e-11 m/s^2, below the round-off of the
    // difference quotient (5e-14); measured 2.08e-11. Bound 1e-10 (five times that).
    println!("rotation: acceleration {acc:?}, error {err:.2e} m/s^2");
    assert!(err < 1e-10, "{err}");

    // x = t^2 sampled every 0.1 s: the second divided difference is exactly 2 m/s^2 at the
    // inner samples, and zero at the end samples.
    let ts: Vec<f64> = (0..=10).map(|i| 0.1 * i as f64).collect();
    let xs: Vec<f64> = ts.iter().map(|t| t * t).collect();
    let series = SeriesTranslation::new(MotionSeries::new(ts, xs).unwrap(), 0).unwrap();
    for t in [0.15, 0.3, 0.55, 0.85] {
        let a = series.acceleration_at(t);
        assert!((a - 2.0).abs() < 1e-9, "t = {t}: {a}");
    }
    assert!((series.acceleration_at(0.05) - 1.0).abs() < 1e-9);
    assert_eq!(series.acceleration_at(-1.0), 0.0);
    assert_eq!(series.acceleration_at(2.0), 0.0);
}
