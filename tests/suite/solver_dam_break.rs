//! 2D dam break: the surge-front position against Martin & Moyce (1952) and Koshizuka & Oka
//! (1996), then on past the impact on the far wall to T = 8 without blow-up, in f64 and f32.
//!
//! Geometry (Koshizuka & Oka): a water column a = 0.1 m wide and 2a high at the left wall of a
//! tank 4a long and 3a high, DBC walls. Resolution a/dp = 20 (dp = 5 mm; 800 fluid and about
//! 600 boundary particles), sized for CI.
//! Settings (DualSPHysics `CaseDambreak`): Wendland C2, h = coefh sqrt(2) dp with coefh = 1.0,
//! c0 = coefsound sqrt(g 2a) with coefsound = 20 (h_swl = 2a, the column height), artificial
//! viscosity alpha = 0.1 (the value of DualSPHysics's dam-break examples; 0.01 is the wave-tank
//! value, too little to damp the post-impact splash at this resolution), Fourtakas diffusion
//! delta = 0.1, Symplectic, CFL 0.2. The column starts at rest with hydrostatic densities.
//!
//! Measured: the front z = max x over fluid particles + dp/2 (the particle stands for a cell
//! of width dp, so Z(0) = 1 exactly), in Z = z/a against T = t sqrt(2g/a), sampled by
//! `run_until` every dT = 0.05 and interpolated linearly at the data times T <= 3 of each
//! dataset (`sphwave::reference`). Asserted: the largest and the rms relative error
//! |Z_sim - Z_data|/Z_data for each dataset, bounds at the assertions (measured plus margin,
//! all printed), the Ritter bound Z <= 1 + 2T, the front reaching the far wall, and no
//! blow-up (no particle lost, density inside 700-1300 kg/m^3) up to T = 8.

use sphwave::Real;
use sphwave::kernel::SmoothingLength;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::reference::{KOSHIZUKA_OKA_1996, MARTIN_MOYCE_1952};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics2d;
use std::time::Instant;

/// The data points with T <= 3 (the comparison window) of a dataset.
fn upto_t3(data: &[(f64, f64)]) -> Vec<(f64, f64)> {
    data.iter().copied().filter(|&(t, _)| t <= 3.0).collect()
}

const A: f64 = 0.1;
const A_OVER_DP: f64 = 20.0;
const G: f64 = 9.81;
const T_END: f64 = 8.0;
const DT_OUT: f64 = 0.05;
/// Error bounds, relative to the data (see the tests for the measured values).
const MM_MAX: f64 = 0.12;
const MM_RMS: f64 = 0.09;
const KO_MAX: f64 = 0.15;
const KO_RMS: f64 = 0.08;

struct DamBreak {
    /// (T, Z) at every output time.
    front: Vec<(f64, f64)>,
    particles: usize,
    steps: u64,
    wall_s: f64,
    particle_steps_per_s: f64,
}

fn run<T: Real>() -> DamBreak {
    let dp = A / A_OVER_DP;
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::water_coefsound(20.0, G, 2.0 * A).unwrap();
    let (particles, domain) = Tank::<2>::new([4.0 * A, 3.0 * A], [A, 2.0 * A], dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, G)
        .unwrap();
    let n_fluid = particles.fluid_count();
    let mut s: DualSphysics2d<T> = SolverBuilder::new(particles, h, eos, domain)
        .gravity([0.0, -G])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let t_scale = (2.0 * G / A).sqrt(); // T = t * t_scale
    let mut front = Vec::new();
    let wall = Instant::now();
    let res = s.run_until(T_END / t_scale, DT_OUT / t_scale, |s| {
        let p = s.particles();
        let xmax = (0..p.len())
            .filter(|&i| p.kind[i].is_fluid())
            .map(|i| p.pos[i][0].to_f64_lossless())
            .fold(f64::NEG_INFINITY, f64::max);
        front.push((s.time() * t_scale, (xmax + 0.5 * dp) / A));
    });
    if let Err(e) = res {
        panic!(
            "{}: dam break stopped at T = {:.3}: {e}",
            std::any::type_name::<T>(),
            s.time() * t_scale
        );
    }
    assert_eq!(s.particles().fluid_count(), n_fluid);
    DamBreak {
        front,
        particles: s.particles().len(),
        steps: s.stats().steps,
        wall_s: wall.elapsed().as_secs_f64(),
        particle_steps_per_s: s.stats().particle_steps_per_s(),
    }
}

/// Linear interpolation of the sampled front at time `t`.
fn interp(front: &[(f64, f64)], t: f64) -> f64 {
    let k = front
        .partition_point(|&(tk, _)| tk <= t)
        .clamp(1, front.len() - 1);
    let ((t0, z0), (t1, z1)) = (front[k - 1], front[k]);
    z0 + (z1 - z0) * (t - t0) / (t1 - t0)
}

/// (max, rms) of the relative error against a dataset, printing each point.
fn compare(name: &str, front: &[(f64, f64)], data: &[(f64, f64)]) -> (f64, f64) {
    let (mut emax, mut sum2) = (0.0f64, 0.0);
    for &(t, z) in data {
        let zs = interp(front, t);
        let e = (zs - z) / z;
        println!(
            "  {name}: T = {t:.3}: Z data {z:.3}, sim {zs:.3}, error {:+.1} %",
            100.0 * e
        );
        emax = emax.max(e.abs());
        sum2 += e * e;
    }
    let rms = (sum2 / data.len() as f64).sqrt();
    println!(
        "  {name}: max |error| {:.1} %, rms {:.1} % over {} points",
        100.0 * emax,
        100.0 * rms,
        data.len()
    );
    (emax, rms)
}

/// Runs, reports and checks one precision; returns the errors (MM max, MM rms, KO max, KO rms).
fn check<T: Real>() -> [f64; 4] {
    let r = run::<T>();
    let name = std::any::type_name::<T>();
    println!(
        "{name}: {} particles (a/dp = {A_OVER_DP}), {} steps to T = {T_END}, wall {:.1} s, \
         {:.3} M particle-steps/s",
        r.particles,
        r.steps,
        r.wall_s,
        r.particle_steps_per_s / 1e6
    );
    let last = *r.front.last().unwrap();
    assert!((last.0 - T_END).abs() < 1e-9, "run ended at T = {}", last.0);
    // Exactly 1 in f64; within the f32 rounding of the positions in f32.
    assert!((r.front[0].1 - 1.0).abs() < 1e-6, "Z(0) = {}", r.front[0].1);
    // Ritter's shallow-water front bounds the real one.
    for &(t, z) in &r.front {
        assert!(z <= 1.0 + 2.0 * t + 1e-9, "Z = {z} above Ritter at T = {t}");
    }
    // The front reaches the far wall (Z = 4, minus the DBC gap) before T = 4.
    let t_wall = r
        .front
        .iter()
        .find(|&&(_, z)| z > 4.0 - 1.5 / A_OVER_DP)
        .map(|&(t, _)| t);
    println!("{name}: front at the far wall at T = {t_wall:?}");
    assert!(
        t_wall.is_some_and(|t| t < 4.0),
        "front never reached the wall"
    );
    let (mm_max, mm_rms) = compare("Martin & Moyce", &r.front, &upto_t3(&MARTIN_MOYCE_1952));
    let (ko_max, ko_rms) = compare("Koshizuka & Oka", &r.front, &upto_t3(&KOSHIZUKA_OKA_1996));
    [mm_max, mm_rms, ko_max, ko_rms]
}

/// Asserts the front errors. Measured at a/dp = 20 in f64: Martin & Moyce max 9.2 %, rms
/// 6.9 %; Koshizuka & Oka max 11.7 % (at T = 2.72, the simulated front ahead), rms 5.6 %.
/// Bounds: those plus about 3 points. f32 reproduces the f64 errors to 0.1 % (far less than the
/// data scatter), so the same bounds apply.
fn assert_front<T: Real>() {
    let [mm_max, mm_rms, ko_max, ko_rms] = check::<T>();
    assert!(
        mm_max < MM_MAX && mm_rms < MM_RMS,
        "Martin & Moyce: {mm_max} / {mm_rms}"
    );
    assert!(
        ko_max < KO_MAX && ko_rms < KO_RMS,
        "Koshizuka & Oka: {ko_max} / {ko_rms}"
    );
}

#[test]
fn dam_break_front_f64() {
    assert_front::<f64>();
}

#[test]
fn dam_break_front_f32() {
    assert_front::<f32>();
}
